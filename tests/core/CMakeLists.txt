set(VQG_CORE_TEST_SOURCES test_allocator.cpp test_tensor.cpp test_random.cpp test_autograd.cpp
    test_gradcheck_ops.cpp test_conv_kernels.cpp test_layout_twin.cpp test_profiler.cpp test_pytorch_parity.cpp)
if(VQG_WITH_ONEDNN)
  list(APPEND VQG_CORE_TEST_SOURCES test_conv_onednn.cpp test_conv_bf16.cpp)
endif()
vqg_add_test(test_core
  SOURCES ${VQG_CORE_TEST_SOURCES}
  LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# conv_kernels.hpp is private to the library (src/core); the kernel tests reach it from src/.
target_include_directories(test_core PRIVATE "${PROJECT_SOURCE_DIR}/src")
# The kernels again with OpenMP free to give smaller teams than asked for.
add_test(NAME core.conv_kernels_small_teams COMMAND test_core --gtest_filter=ConvKernels.*)
set_tests_properties(core.conv_kernels_small_teams PROPERTIES
                     ENVIRONMENT "OMP_THREAD_LIMIT=1;OMP_DYNAMIC=true")
# The convolution gradchecks and PyTorch fixtures on oneDNN too (the own kernels are the default
# engine).
if(VQG_WITH_ONEDNN)
  add_test(NAME core.onednn_conv_engine
           COMMAND test_core --gtest_filter=Gradcheck.Conv*:PytorchParity.*:ConvOneDnn.*)
  set_tests_properties(core.onednn_conv_engine PROPERTIES ENVIRONMENT "VQG_CONV_ENGINE=onednn")
endif()
# bf16 on a CPU without AVX-512 BF16 (oneDNN held below it): fp32 in one line, the bf16 checks
# skipped; and the precision VQG_PRECISION starts with.
if(VQG_WITH_ONEDNN)
  add_test(NAME core.bf16_fallback COMMAND test_core --gtest_filter=ConvBf16.*)
  set_tests_properties(core.bf16_fallback PROPERTIES ENVIRONMENT "DNNL_MAX_CPU_ISA=AVX512_CORE")
  add_test(NAME core.bf16_environment COMMAND test_core --gtest_filter=ConvBf16.StartsAs*)
  set_tests_properties(core.bf16_environment PROPERTIES ENVIRONMENT "VQG_PRECISION=bf16")
endif()
