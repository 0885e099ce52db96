#!/usr/bin/env bash
# The main job of the README. Training is not built yet: until it is, this builds everything and
# runs the most complete thing that exists, the build report, writing results under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
build/bin/vqgrasp_build_info | tee out/build_info.txt
