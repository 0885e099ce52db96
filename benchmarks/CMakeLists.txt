# Benchmarks: Google Benchmark micro-benchmarks of kernels, and the vqgrasp_bench executable.
find_package(benchmark REQUIRED)
