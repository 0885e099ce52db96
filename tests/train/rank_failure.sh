#!/usr/bin/env bash
# A rank of a data-parallel train_rggcnn2 killed after the first checkpoint: mpirun must end the
# launch within 60 s with a non-zero exit and name the dead rank (no rank left waiting in a
# collective); --resume under mpirun then finishes the run from its last checkpoint.
# Usage: rank_failure.sh MPIEXEC TRAIN_RGGCNN2 MAKE_SYNTHETIC_CORNELL WORK_DIR
set -euo pipefail
mpirun=$1 train=$2 make_data=$3 work=$4
fail() { echo "rank_failure: $*" >&2; [ -f "$work/err.txt" ] && cat "$work/err.txt" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$make_data" --out "$work/data" --count 8 --seed 2 > /dev/null
launch=("$mpirun" -np 2 --oversubscribe --bind-to none)
epochs=40
"${launch[@]}" "$train" --data "$work/data" --split all --model ggcnn2 --epochs $epochs \
  --batch 4 --crop 240 --size 64 --workers 1 --val-share 0 --threads 1 --out "$work/run" \
  > "$work/out.txt" 2> "$work/err.txt" &
launcher=$!
for _ in $(seq 1200); do  # the first epoch's checkpoint, within 10 minutes
  [ -f "$work/run/last.safetensors" ] && break
  kill -0 $launcher 2> /dev/null || fail "the run ended before its first checkpoint"
  sleep 0.5
done
[ -f "$work/run/last.safetensors" ] || fail "no checkpoint after 10 minutes"
victim=""
for child in $(pgrep -P $launcher); do
  if tr '\0' '\n' < /proc/$child/environ 2> /dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then
    victim=$child
  fi
done
[ -n "$victim" ] || fail "rank 1 is not a child of mpirun $launcher"
kill -KILL "$victim"
for _ in $(seq 120); do  # bounded: 60 s
  kill -0 $launcher 2> /dev/null || break
  sleep 0.5
done
if kill -0 $launcher 2> /dev/null; then
  kill -KILL $launcher
  fail "mpirun still runs 60 s after rank 1 died"
fi
status=0
wait $launcher || status=$?
[ $status -ne 0 ] || fail "mpirun exited 0 after rank 1 died"
grep -q "rank 1" "$work/err.txt" || fail "mpirun's error does not name the dead rank"
echo "rank_failure: mpirun ended with status $status after rank 1 was killed" >&2

"${launch[@]}" "$train" --resume "$work/run" --threads 1 > "$work/out.txt" 2> "$work/err.txt" ||
  fail "--resume failed"
done_epochs=$(grep -o '"epoch": *[0-9]*' "$work/run/history.json" | wc -l)
[ "$done_epochs" -eq $epochs ] || fail "history.json has $done_epochs epochs after --resume, not $epochs"
echo "rank_failure: resumed to all $epochs epochs" >&2
