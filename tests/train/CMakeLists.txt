vqg_add_test(test_train SOURCES test_losses.cpp test_two_phase.cpp LIBS vqgrasp::vqgrasp)
