#!/usr/bin/env bash
# A table that cannot be written is an error naming it, not a short file: the
# smoke run's record analysed into a folder whose summary.csv is /dev/full
# (every write fails: no space left) must stop with status 1, the file
# named, and its run.log must say the run stopped.
# usage: write_errors.sh ANALYZE RECORD WORK
set -euo pipefail
analyze="$1"; record="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work/full"
ln -s /dev/full "$work/full/summary.csv"
set +e
"$analyze" --record "$record" --margin 0.01 --no-plot --out "$work/full" > "$work/full.log" 2>&1
status=$?
set -e
[ "$status" -eq 1 ] || { echo "status $status writing onto /dev/full"; cat "$work/full.log"; exit 1; }
grep -q "writing '$work/full/summary.csv' failed" "$work/full.log" || { cat "$work/full.log"; exit 1; }
grep -q "stopped by an error" "$work/full/run.log" || { echo "run.log does not say the run stopped"; cat "$work/full/run.log"; exit 1; }
echo "a full disk: status 1, the file named, the log says the run stopped"
