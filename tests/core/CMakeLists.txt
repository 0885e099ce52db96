vqg_add_test(test_core
  SOURCES test_allocator.cpp test_tensor.cpp test_random.cpp test_autograd.cpp test_gradcheck_ops.cpp
          test_conv_kernels.cpp test_profiler.cpp test_pytorch_parity.cpp
  LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
# conv_kernels.hpp is private to the library (src/core); the kernel tests reach it from src/.
target_include_directories(test_core PRIVATE "${PROJECT_SOURCE_DIR}/src")
