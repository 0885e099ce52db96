#!/usr/bin/env bash
# Configures and builds vqgrasp in build/ (Release), after installing what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_debian.sh
jobs=${VQG_BUILD_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >&2
cmake --build build -j "$jobs" >&2
