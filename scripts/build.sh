#!/usr/bin/env bash
# Configures and builds vqgrasp in build/ (Release; VQG_BUILD_DIR names another folder), after
# installing what is missing. Extra arguments go to cmake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_debian.sh
jobs=${VQG_BUILD_JOBS:-$(nproc)}
dir=${VQG_BUILD_DIR:-build}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >&2
cmake --build "$dir" -j "$jobs" >&2
