#!/usr/bin/env bash
# Configures and builds vqgrasp in build/ (Release; VQG_BUILD_DIR names another folder), after
# installing what is missing. Extra arguments go to cmake's configure step; VQG_BUILD_TARGETS
# (space-separated) builds only those targets.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_debian.sh
jobs=${VQG_BUILD_JOBS:-$(nproc)}
dir=${VQG_BUILD_DIR:-build}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >&2
# shellcheck disable=SC2086  # the targets are meant to split
cmake --build "$dir" -j "$jobs" ${VQG_BUILD_TARGETS:+--target $VQG_BUILD_TARGETS} >&2
