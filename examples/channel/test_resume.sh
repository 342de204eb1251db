#!/usr/bin/env bash
# A shock run and a sweep stopped after every millisecond of simulated time
# (a tiny wall-time budget) and resumed until done must equal the unbroken
# runs bit for bit: the sensor record, the final checkpoint, the dumps and
# the tables. A resume with other run options is refused.
# usage: test_resume.sh SHOCK SWEEP BED.gdck OUT
set -euo pipefail
shock="$1"; sweep="$2"; bed="$3"; out="$4"
rm -rf "$out"; mkdir -p "$out"
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.008 --dump-at 0.003 --threads 1 --no-plot)
"$shock" "${run[@]}" --out "$out/whole" > /dev/null
pieces=0
until [ -f "$out/pieces/report.txt" ]; do
  again=(); [ -f "$out/pieces/resume.gdck" ] && again=(--resume)
  "$shock" "${run[@]}" --out "$out/pieces" --stop-after 0.001 "${again[@]}" > /dev/null
  pieces=$((pieces + 1))
  [ "$pieces" -le 100 ] || { echo "the shock run did not finish in 100 pieces"; exit 1; }
  if [ "$pieces" -eq 2 ]; then
    # a resume with another speed is refused, and the stopped run is left as it was
    if "$shock" "${run[@]}" --speed 2 --out "$out/pieces" --resume > "$out/refused.txt" 2>&1; then
      echo "a resume with another speed was accepted"; exit 1
    fi
    grep -q "speed: started with '1', now '2'" "$out/refused.txt" || { cat "$out/refused.txt"; exit 1; }
  fi
done
[ "$pieces" -ge 3 ] || { echo "the run finished in $pieces pieces: it was not stopped and resumed"; exit 1; }
[ ! -e "$out/pieces/resume.gdck" ] || { echo "resume.gdck left behind after the run finished"; exit 1; }
for f in sensors.gdsn final.gdck summary.csv depth.csv arrivals.csv dilation.csv dump_0.003000.dump; do
  cmp "$out/whole/$f" "$out/pieces/$f"
done
echo "shock: $pieces pieces, equal to the unbroken run"
# one run.log tells every piece: each command, the refused resume as stopped
# by an error, the others' exit status, the stops at the budget
log="$out/pieces/run.log"
count() { grep -c -- "$1" "$log" || true; }
[ "$(count '^command: ')" -eq $((pieces + 1)) ] || { echo "run.log: not one command line per piece"; cat "$log"; exit 1; }
[ "$(count '^# the same run, resumed')" -eq "$pieces" ] || { echo "run.log: the resumed pieces are not marked"; cat "$log"; exit 1; }
[ "$(count '^ended: .*exit status 0; wall ')" -eq "$pieces" ] || { echo "run.log: not one end per piece"; cat "$log"; exit 1; }
[ "$(count '^ended: .*stopped by an error')" -eq 1 ] || { echo "run.log: the refused resume is not logged"; cat "$log"; exit 1; }
[ "$(count 'stopped at the wall-time budget')" -eq $((pieces - 1)) ] || { echo "run.log: the stops are not logged"; cat "$log"; exit 1; }
grep -q -- "--speed 2 --out $out/pieces --resume\$" "$log" || { echo "run.log: the command is not as typed"; cat "$log"; exit 1; }
grep -q "stepping: .* million particle-steps/s" "$log" || { echo "run.log: no throughput"; cat "$log"; exit 1; }
echo "shock: run.log tells the $pieces pieces and the refused resume"

sweep_run=(--beds "$bed" --speeds 0.5,2 --dt 4e-6 --duration 0.004 --threads 1 --no-plot)
"$sweep" "${sweep_run[@]}" --out "$out/sweep_whole" > /dev/null 2>&1
pieces=0
"$sweep" "${sweep_run[@]}" --out "$out/sweep_pieces" --stop-after 0.001 > "$out/sweep_piece.txt" 2>&1
until grep -q "^files:" "$out/sweep_piece.txt"; do
  grep -q "stopped" "$out/sweep_piece.txt" || { cat "$out/sweep_piece.txt"; exit 1; }
  "$sweep" "${sweep_run[@]}" --out "$out/sweep_pieces" --stop-after 0.001 --resume > "$out/sweep_piece.txt" 2>&1
  pieces=$((pieces + 1))
  [ "$pieces" -le 100 ] || { echo "the sweep did not finish in 100 pieces"; exit 1; }
done
[ "$pieces" -ge 2 ] || { echo "the sweep finished in $pieces resumed pieces"; exit 1; }
for f in runs.csv sweep.csv bed0_vp0.5/sensors.gdsn bed0_vp2/sensors.gdsn bed0_vp2/final.gdck; do
  cmp "$out/sweep_whole/$f" "$out/sweep_pieces/$f"
done
echo "sweep: $pieces resumed pieces, equal to the unbroken sweep"
