vqg_add_test(test_nn SOURCES test_module.cpp test_init.cpp test_layers.cpp
             test_vector_quantizer.cpp LIBS vqgrasp::vqgrasp)
