#!/usr/bin/env bash
# Runs the libFuzzer targets of build-sanitize/ (made by run_tests.sh --sanitize, which builds
# them): seeds from make_seed_corpora, then each target for --runs N executions or --seconds S
# (default 30 s), one after the other; prints each target's execution count and exits non-zero
# on the first finding (the crashing input is left in build-sanitize/fuzz/findings/).
#   scripts/fuzz.sh [--runs N | --seconds S] [target ...]   (targets: safetensors, camera, ...)
set -euo pipefail
cd "$(dirname "$0")/../build-sanitize/fuzz"
limit=(-max_total_time=30)
case "${1:-}" in
  --runs) limit=(-runs="$2"); shift 2 ;;
  --seconds) limit=(-max_total_time="$2"); shift 2 ;;
esac
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz_*; do targets+=("${f#fuzz_}"); done
fi
rm -rf seeds && ./make_kinematics_seed_corpora seeds
[ -x make_seed_corpora ] && ./make_seed_corpora seeds
mkdir -p corpus findings tmp
export TMPDIR=$PWD/tmp
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  start=$(date +%s)
  ./"fuzz_$t" "${limit[@]}" -rss_limit_mb=2048 -timeout=10 -max_len=16384 \
    -artifact_prefix="findings/$t-" "corpus/$t" "seeds/$t" > "$t.log" 2>&1 || {
      tail -n 60 "$t.log"; echo "fuzz: $t: FINDING (log: $PWD/$t.log)"; exit 1; }
  echo "fuzz: $t: $(grep -o 'Done [0-9]* runs' "$t.log" | tail -1 | cut -d' ' -f2) executions in" \
       "$(( $(date +%s) - start )) s, no finding"
done
echo "fuzz: ${#targets[@]} passed, 0 failed"
