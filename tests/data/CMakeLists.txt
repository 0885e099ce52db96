vqg_add_test(test_data SOURCES test_rectangle_file.cpp test_cornell.cpp test_crop.cpp test_inputs.cpp test_splits.cpp LIBS vqgrasp::vqgrasp)
