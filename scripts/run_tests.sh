#!/usr/bin/env bash
# The test command of the README: set-up, build, and the whole test suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${VQG_TEST_JOBS:-$(nproc)}" --timeout 1200
