#!/usr/bin/env bash
# The test command of the README: set-up, build, and the whole test suite under ctest. The build
# has MPI on, so the data-parallel and distributed-sweep tests (mpi.*) run too; the single-process
# communicator of a build without MPI is tested there as well (test_communicator_serial). ROS is
# on too: the grasp node's tests run against a roscore of their own (docs/ros.md); and so is the
# Python module, whose pytest suite ctest runs (docs/python.md).
# With --sanitize: the libraries, tools and tests built by clang with ASan + UBSan in
# build-sanitize/ (no benchmarks; the libFuzzer targets of scripts/fuzz.sh too), every finding
# fatal (-O2 without NDEBUG, so Eigen's bounds assertions are on), and the suite run there but for
# the tests labelled sanitize_skip (listed first; see docs/reliability.md).
# With --avx2: the core library and its tests built for AVX2 + FMA only in build-avx2/ (no
# -march=native), so that the kernels' 16-register variants are tested on a machine with
# AVX-512 too (docs/performance.md, "The roofline on both instruction sets"); oneDNN, which picks
# its kernels at run time, is capped at AVX2 there too (ONEDNN_MAX_CPU_ISA).
set -euo pipefail
cd "$(dirname "$0")/.."
export VQG_FOR_TESTS=1  # the set-up adds what only the tests use (python3-onnx)
if [ "${1:-}" = --avx2 ]; then
  if ! grep -qw avx2 /proc/cpuinfo || ! grep -qw fma /proc/cpuinfo; then
    echo "avx2: this processor has no AVX2 + FMA; the AVX2 build is not run"
    exit
  fi
  VQG_BUILD_DIR=build-avx2 VQG_BUILD_TARGETS=test_core bash scripts/build.sh -DVQG_NATIVE=OFF \
    -DCMAKE_CXX_FLAGS="-mavx2 -mfma -mf16c" -DVQG_BUILD_BENCHMARKS=OFF
  ONEDNN_MAX_CPU_ISA=AVX2 build-avx2/tests/test_core
  exit
fi
if [ "${1:-}" != --sanitize ]; then
  VQG_WITH_ROS=1 VQG_WITH_PYTHON=1 bash scripts/build.sh -DVQG_WITH_MPI=ON -DVQG_WITH_ROS=ON \
    -DVQG_WITH_PYTHON=ON
  cd build
  ctest --output-on-failure -j "${VQG_TEST_JOBS:-$(nproc)}" --timeout 1200
  # The tested Python module into Debian's interpreter's site-packages under /usr/local, so that
  # `/usr/bin/python3 -c "import vqgrasp"` works from anywhere (docs/python.md).
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" cmake --install . --component python >&2
  (cd / && /usr/bin/python3 -c "import vqgrasp; print('python: vqgrasp', vqgrasp.__version__, 'installed in', vqgrasp.__file__)")
  exit
fi
VQG_WITH_CLANG=1 VQG_BUILD_DIR=build-sanitize bash scripts/build.sh \
  -DCMAKE_CXX_COMPILER=clang++-14 -DVQG_SANITIZE=address,undefined -DVQG_FUZZ=ON \
  -DVQG_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS_RELEASE=-O2
cd build-sanitize
echo "sanitize: skipped (label sanitize_skip):"
ctest -N -L sanitize_skip | grep 'Test *#' || echo "  none"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/../scripts/lsan_suppressions.txt
ctest --output-on-failure -j "${VQG_TEST_JOBS:-$(nproc)}" --timeout 1200 -LE sanitize_skip
