#!/usr/bin/env bash
# ThreadSanitizer probes of the two places where vqgrasp runs threads of its own, each built into
# build-tsan/ from the sources that hold the threads, no more (a whole TSan library would be one
# more full build on a 2-core machine):
#   kernels [clang|gcc]  the OpenMP convolution kernels (tests/core/test_conv_kernels.cpp with the
#                        kernels and the thread policy):
#                        clang + LLVM's libomp, run with the Archer OMPT tool, which tells TSan
#                        about OpenMP's barriers and tasks: the meaningful run (default);
#                        g++ + libgomp, whose runtime is not instrumented, so TSan sees its
#                        barriers as plain memory traffic (for reference: docs/reliability.md).
#   loader               the batch loader's std::thread workers (tests/data/test_loader.cpp and
#                        test_jacquard_loader.cpp) with every source of src/data and src/grasp
#                        instrumented (the loader, the datasets, cropping, target drawing: all that
#                        runs in a worker), linked against the Release libraries of build/ for
#                        the rest (made first by scripts/build.sh).
# The exit status is the verdict (every report is fatal).
#   scripts/tsan.sh kernels [clang|gcc] | scripts/tsan.sh loader
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build-tsan
flags=(-std=c++17 -O1 -g -fsanitize=thread -march=native -DEIGEN_MAX_ALIGN_BYTES=64
       -Iinclude -Isrc -isystem /usr/include/eigen3)
export TSAN_OPTIONS=halt_on_error=1:ignore_noninstrumented_modules=1
case "${1:-}" in
  kernels)
    sources=(tests/core/test_conv_kernels.cpp src/core/conv_kernels.cpp src/core/conv_reference.cpp
             src/core/random.cpp src/support/threads.cpp src/support/error.cpp)
    case "${2:-clang}" in
      clang)
        clang++-14 "${flags[@]}" -fopenmp "${sources[@]}" -lgtest -lgtest_main \
          -o build-tsan/conv_kernels_clang
        OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so \
          build-tsan/conv_kernels_clang --gtest_filter='ConvKernels.*' ;;
      gcc)
        g++ "${flags[@]}" -fopenmp "${sources[@]}" -lgtest -lgtest_main -o build-tsan/conv_kernels_gcc
        env -u TSAN_OPTIONS build-tsan/conv_kernels_gcc --gtest_filter='ConvKernels.*' ;;
      *) echo "usage: scripts/tsan.sh kernels [clang|gcc]" >&2; exit 2 ;;
    esac ;;
  loader)
    [ -f build/lib/libvqgrasp.a ] || { echo "tsan: build/ has no Release libraries (scripts/build.sh)" >&2; exit 1; }
    objects=()
    for src in src/data/*.cpp src/grasp/*.cpp tests/data/test_loader.cpp tests/data/test_jacquard_loader.cpp; do
      obj=build-tsan/loader/${src//\//_}.o
      mkdir -p build-tsan/loader
      [ "$obj" -nt "$src" ] || clang++-14 "${flags[@]}" -DNDEBUG -Ibuild/include -Itests \
        -isystem /usr/include/opencv4 -DVQG_SHARED_DATA_DIR="\"$PWD/../shared/data\"" -DVQG_BINARY_DIR="\"$PWD/build-tsan\"" -c "$src" -o "$obj"
      objects+=("$obj")
    done
    # The instrumented objects come first, so the archive's copies of them are never pulled in.
    clang++-14 -fsanitize=thread "${objects[@]}" -o build-tsan/loader_tests \
      -lgtest -lgtest_main build/lib/libvqgrasp.a build/lib/libvqgrasp_kinematics.a \
      build/lib/libvqgrasp_support.a -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi_cxx -lmpi \
      -lspqr -lcholmod -lsuitesparseconfig -lopencv_imgcodecs -lopencv_photo -lopencv_imgproc \
      -lopencv_core -lgomp -lpthread
    # Resident memory is not what it measures under TSan's shadow memory, so that test is left out.
    VQG_DATA_DIR=$PWD/data build-tsan/loader_tests \
      --gtest_filter='Loader.*:JacquardLoader.*:-JacquardLoader.MemoryStaysFlat*' ;;
  *) echo "usage: scripts/tsan.sh kernels [clang|gcc] | scripts/tsan.sh loader" >&2; exit 2 ;;
esac
