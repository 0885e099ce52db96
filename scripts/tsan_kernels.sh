#!/usr/bin/env bash
# ThreadSanitizer over the OpenMP convolution kernels (tests/core/test_conv_kernels.cpp with the
# kernels and the thread policy, no more of the library), built twice into build-tsan/:
#   clang + LLVM's libomp, run with the Archer OMPT tool, which tells TSan about OpenMP's
#   barriers and tasks: the meaningful run (exit status is the verdict);
#   g++ + libgomp, whose runtime is not instrumented: TSan sees its barriers as plain memory
#   traffic (reported for reference: docs/reliability.md).
#   scripts/tsan_kernels.sh [clang|gcc]   (default: clang)
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build-tsan
sources=(tests/core/test_conv_kernels.cpp src/core/conv_kernels.cpp src/core/conv_reference.cpp
         src/core/random.cpp src/support/threads.cpp src/support/error.cpp)
flags=(-std=c++17 -O1 -g -fsanitize=thread -fopenmp -march=native -DEIGEN_MAX_ALIGN_BYTES=64
       -Iinclude -Isrc -isystem /usr/include/eigen3)
case "${1:-clang}" in
  clang)
    clang++-14 "${flags[@]}" "${sources[@]}" -lgtest -lgtest_main -o build-tsan/conv_kernels_clang
    OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so TSAN_OPTIONS=halt_on_error=1:ignore_noninstrumented_modules=1 \
      build-tsan/conv_kernels_clang --gtest_filter='ConvKernels.*' ;;
  gcc)
    g++ "${flags[@]}" "${sources[@]}" -lgtest -lgtest_main -o build-tsan/conv_kernels_gcc
    build-tsan/conv_kernels_gcc --gtest_filter='ConvKernels.*' ;;
esac
