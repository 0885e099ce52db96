vqg_add_test(test_optim SOURCES test_optimizers.cpp LIBS vqgrasp::vqgrasp)
