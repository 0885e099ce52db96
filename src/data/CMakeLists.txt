# Grasping datasets (Cornell, Jacquard): reading, depth, crops and augmentation, splits, batches, the synthetic set.
target_sources(vqgrasp PRIVATE text_lines.cpp rectangle_file.cpp depth.cpp sample.cpp cornell.cpp
                               jacquard_grasp_file.cpp jacquard.cpp dataset.cpp crop.cpp
                               inputs.cpp preprocessing.cpp sample_prep.cpp splits.cpp split_spec.cpp
                               synthetic_scene.cpp synthetic_dataset.cpp summary.cpp
                               contact_sheet.cpp loader.cpp)
