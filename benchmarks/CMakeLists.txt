# Benchmarks: Google Benchmark micro-benchmarks of kernels, and the vqgrasp_bench executable.
find_package(benchmark REQUIRED)

add_executable(bench_conv_layers bench_conv_layers.cpp)
target_link_libraries(bench_conv_layers PRIVATE vqgrasp::vqgrasp benchmark::benchmark)
target_include_directories(bench_conv_layers PRIVATE "${PROJECT_SOURCE_DIR}/src")  # conv_kernels
vqg_configure_executable(bench_conv_layers)

# vqgrasp_bench shares the tools' command-line handling and image reading, so it needs
# VQG_BUILD_TOOLS.
if(NOT TARGET vqgrasp_tool_detection)
  return()
endif()
add_executable(vqgrasp_bench vqgrasp_bench.cpp cpu_peak.cpp)
target_link_libraries(vqgrasp_bench PRIVATE vqgrasp::vqgrasp vqgrasp_tool_detection
                                            nlohmann_json::nlohmann_json)
vqg_configure_executable(vqgrasp_bench)
install(TARGETS vqgrasp_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# vqgrasp_bench --json as the peer runner reads it: one workload in-process and every model
# through child processes, at a tiny size; the keys each record must carry.
if(VQG_BUILD_TESTS)
  add_test(NAME benchmarks.vqgrasp_bench_json
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:vqgrasp_bench>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake)
  set_tests_properties(benchmarks.vqgrasp_bench_json PROPERTIES TIMEOUT 300)
endif()
