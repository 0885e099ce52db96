#!/usr/bin/env bash
# The test command of the README: set-up, build, and the whole test suite under ctest. The build
# has MPI on, so the data-parallel and distributed-sweep tests (mpi.*) run too; the single-process
# communicator of a build without MPI is tested there as well (test_communicator_serial).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DVQG_WITH_MPI=ON
cd build
ctest --output-on-failure -j "${VQG_TEST_JOBS:-$(nproc)}" --timeout 1200
