vqg_add_test(test_data SOURCES test_rectangle_file.cpp test_cornell.cpp LIBS vqgrasp::vqgrasp)
