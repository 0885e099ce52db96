# Cornell data: reading, depth, crops and augmentation, splits, batches, the synthetic set.
target_sources(vqgrasp PRIVATE text_lines.cpp rectangle_file.cpp depth.cpp cornell.cpp crop.cpp
                               inputs.cpp sample_prep.cpp splits.cpp)
