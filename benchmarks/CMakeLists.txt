# Benchmarks: Google Benchmark micro-benchmarks of kernels, and the vqgrasp_bench executable.
find_package(benchmark REQUIRED)

add_executable(bench_conv_layers bench_conv_layers.cpp)
target_link_libraries(bench_conv_layers PRIVATE vqgrasp::vqgrasp benchmark::benchmark)
vqg_configure_executable(bench_conv_layers)
