vqg_add_test(test_grasp SOURCES test_rectangle.cpp test_target_maps.cpp LIBS vqgrasp::vqgrasp)
