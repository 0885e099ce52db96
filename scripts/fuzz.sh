#!/usr/bin/env bash
# Runs the libFuzzer targets of build-sanitize/ (made by run_tests.sh --sanitize, which builds
# them): seeds from make_seed_corpora, then each target for --runs N executions or --seconds S
# (default 30 s), one after the other, or on J cores at once with --jobs J (a target per core);
# prints each target's execution count and exits non-zero on a finding (the crashing input is
# left in build-sanitize/fuzz/findings/, the target's log in build-sanitize/fuzz/TARGET.log).
#   scripts/fuzz.sh [--runs N | --seconds S] [--jobs J] [target ...]   (targets: safetensors, ...)
set -euo pipefail
cd "$(dirname "$0")/../build-sanitize/fuzz"
limit=(-max_total_time=30)
jobs=1
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) limit=(-runs="$2"); shift 2 ;;
    --seconds) limit=(-max_total_time="$2"); shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) break ;;
  esac
done
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz_*; do targets+=("${f#fuzz_}"); done
fi
# Seeds and scratch files of this invocation's own, so that invocations can run side by side;
# scratch files in memory where there is a /dev/shm (each input is written to a file).
seeds=$(mktemp -d "$PWD/seeds.XXXXXX")
scratch=$(mktemp -d "$([ -d /dev/shm ] && echo /dev/shm || echo "$PWD")/vqgrasp_fuzz.XXXXXX")
trap 'rm -rf "$seeds" "$scratch"' EXIT
./make_kinematics_seed_corpora "$seeds"
[ -x make_seed_corpora ] && ./make_seed_corpora "$seeds"
mkdir -p "$seeds/torch_checkpoint"
cp ../../tests/fixtures/torch/*.pt "$seeds/torch_checkpoint/"
mkdir -p corpus findings
export TMPDIR=$scratch
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$(cd ../.. && pwd)/scripts/lsan_suppressions.txt

# Runs the targets numbered lane, lane + jobs, ... one after the other.
run_lane() {
  local lane=$1 k t start
  for ((k = lane; k < ${#targets[@]}; k += jobs)); do
    t=${targets[k]}
    mkdir -p "corpus/$t"
    start=$(date +%s)
    ./"fuzz_$t" "${limit[@]}" -rss_limit_mb=2048 -timeout=10 -max_len=16384 \
      -artifact_prefix="findings/$t-" "corpus/$t" "$seeds/$t" > "$t.log" 2>&1 || {
        tail -n 60 "$t.log"; echo "fuzz: $t: FINDING (log: $PWD/$t.log)"; return 1; }
    echo "fuzz: $t: $(grep -o 'Done [0-9]* runs' "$t.log" | tail -1 | cut -d' ' -f2) executions in" \
         "$(( $(date +%s) - start )) s, no finding"
  done
}
lanes=()
for ((lane = 0; lane < jobs; ++lane)); do
  run_lane "$lane" &
  lanes+=($!)
done
failed=0
for pid in "${lanes[@]}"; do wait "$pid" || failed=1; done
[ "$failed" -eq 0 ] || { echo "fuzz: a target found an input that fails (above)"; exit 1; }
echo "fuzz: ${#targets[@]} passed, 0 failed"
