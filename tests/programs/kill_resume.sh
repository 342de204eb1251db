#!/usr/bin/env bash
# Runs stopped at random moments and resumed equal the unbroken runs bit for
# bit. For shock (on BED) and prepare (a small pour and settling), RUNS
# times each: the run is started with periodic checkpoints, sent a signal at
# a random moment of its unbroken wall time (SIGTERM, SIGINT, SIGUSR1 and
# SIGKILL in turn), and then continued with --resume from what it left
# (started again where a SIGKILL came before its first checkpoint) until it
# finishes; its outputs must equal the unbroken run's byte for byte. A
# caught signal must end the run with 128 + N, its checkpoint and
# "stopped by signal N" as run.log's last line; after a SIGKILL the newest
# checkpoint must still be whole (the resume reads it, checksums verified).
# A second signal ends a run at once.
# usage: kill_resume.sh PREPARE SHOCK BED.gdck OUT [RUNS] [SEED]
set -euo pipefail
prepare="$1"; shock="$2"; bed="$3"; out="$4"; runs="${5:-4}"; RANDOM="${6:-1}"
rm -rf "$out"; mkdir -p "$out"
signals=(TERM INT USR1 KILL)
declare -A number=([TERM]=15 [INT]=2 [USR1]=10 [KILL]=9)
now() { date +%s.%N; }
calc() { awk "BEGIN { printf \"%.3f\", $1 }"; }
fail() { echo "FAIL: $*"; exit 1; }

# Runs "$@" in the background, sends signal $1 after $2 seconds; sets
# `status` to the exit status.
stop_at() {
  local sig="$1" after="$2"; shift 2
  "$@" > /dev/null 2>&1 &
  local pid=$!
  sleep "$after"
  kill -s "$sig" "$pid" 2> /dev/null || true
  status=0; wait "$pid" || status=$?
}

check_stopped() {  # NAME DIR SIG STATUS CHECKPOINT
  local name="$1" dir="$2" sig="$3" st="$4" ck="$5"
  if [ "$st" -eq 0 ]; then return 0; fi  # finished before the signal came
  if [ "$sig" = KILL ]; then
    [ "$st" -eq 137 ] || fail "$name: SIGKILL gave status $st"
    return 0
  fi
  [ "$st" -eq $((128 + ${number[$sig]})) ] || fail "$name: SIG$sig gave status $st, not $((128 + ${number[$sig]}))"
  [ -f "$dir/$ck" ] || fail "$name: SIG$sig left no $ck"
  tail -n 1 "$dir/run.log" | grep -q "stopped by signal ${number[$sig]} (SIG$sig), exit status $st" ||
    { tail -n 3 "$dir/run.log"; fail "$name: run.log does not end with the signal"; }
}

# ---- shock ----------------------------------------------------------------
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.012 --dump-at 0.005 --threads 1 --no-plot)
t0=$(now)
"$shock" "${run[@]}" --out "$out/shock_whole" > /dev/null
wall=$(calc "$(now) - $t0")
echo "shock: the unbroken run took $(printf %.2f "$wall") s"
for ((k = 0; k < runs; ++k)); do
  sig=${signals[$((k % 4))]}
  dir="$out/shock_$k"
  at=$(calc "$wall * (0.15 + 0.7 * $RANDOM / 32767)")
  stop_at "$sig" "$at" "$shock" "${run[@]}" --out "$dir" --checkpoint-every 0.001
  check_stopped "shock run $k" "$dir" "$sig" "$status" resume.gdck
  first=$status
  pieces=1
  until [ -f "$dir/report.txt" ]; do
    again=(); [ -f "$dir/resume.gdck" ] && again=(--resume)
    "$shock" "${run[@]}" --out "$dir" --checkpoint-every 0.001 "${again[@]}" > "$dir/resumed.txt" 2>&1 ||
      { cat "$dir/resumed.txt"; fail "shock run $k: the resume failed"; }
    pieces=$((pieces + 1))
  done
  for f in sensors.gdsn final.gdck summary.csv depth.csv arrivals.csv dilation.csv dump_0.005000.dump; do
    cmp -s "$out/shock_whole/$f" "$dir/$f" || fail "shock run $k (SIG$sig at $at s, status $first): $f differs"
  done
  [ ! -e "$dir/resume.gdck" ] && [ ! -e "$dir/resume.previous.gdck" ] ||
    fail "shock run $k: checkpoints left behind after the run finished"
  printf 'shock run %d: SIG%s at %.2f s, status %d, %d pieces, equal to the unbroken run\n' "$k" "$sig" "$at" "$first" "$pieces"
done

# a second signal ends a run at once (the default action, no checkpoint):
# the process is held (SIGSTOP) while it is sent SIGINT and SIGTERM (two
# different signals, which are not merged), so both arrive together when it
# goes on; the first (SIGINT, the lower number) is caught, the second ends it
"$shock" "${run[@]}" --out "$out/shock_twice" --duration 1 > /dev/null 2>&1 &
pid=$!
sleep "$(calc "$wall * 0.5")"
kill -s STOP "$pid"
kill -s INT "$pid"
kill -s TERM "$pid"
kill -s CONT "$pid"
status=0; wait "$pid" || status=$?
[ "$status" -eq 143 ] || fail "SIGINT and SIGTERM together gave status $status, not 143"
[ ! -e "$out/shock_twice/resume.gdck" ] || fail "a second signal: the run waited to write its checkpoint"
! tail -n 1 "$out/shock_twice/run.log" | grep -q '^ended: ' || fail "a second signal: the run ended as if stopped once"
echo "shock: a second signal ends the run at once (status $status)"

# ---- prepare --------------------------------------------------------------
prep=(--length 0.05 --height 0.012 --dt 4e-6 --settle-limit 0.1 --threads 1 --no-plot --quiet)
t0=$(now)
"$prepare" --out "$out/prepare_whole" "${prep[@]}" > /dev/null
wall=$(calc "$(now) - $t0")
echo "prepare: the unbroken preparation took $(printf %.2f "$wall") s"
for ((k = 0; k < runs; ++k)); do
  sig=${signals[$(((k + 1) % 4))]}
  dir="$out/prepare_$k"
  at=$(calc "$wall * (0.1 + 0.85 * $RANDOM / 32767)")
  stop_at "$sig" "$at" "$prepare" --out "$dir" "${prep[@]}" --checkpoint-every 0.002
  check_stopped "prepare run $k" "$dir" "$sig" "$status" partial.gdck
  first=$status
  pieces=1
  until [ -f "$dir/report.txt" ]; do
    again=(); [ -f "$dir/partial.gdck" ] && again=(--resume "$dir/partial.gdck")
    "$prepare" --out "$dir" "${prep[@]}" --checkpoint-every 0.002 "${again[@]}" > "$dir/resumed.txt" 2>&1 ||
      { cat "$dir/resumed.txt"; fail "prepare run $k: the resume failed"; }
    pieces=$((pieces + 1))
  done
  for f in bed.gdck bed.dump settle.csv packing.csv; do
    cmp -s "$out/prepare_whole/$f" "$dir/$f" || fail "prepare run $k (SIG$sig at $at s, status $first): $f differs"
  done
  [ ! -e "$dir/partial.gdck" ] && [ ! -e "$dir/partial.previous.gdck" ] ||
    fail "prepare run $k: checkpoints left behind after the preparation finished"
  printf 'prepare run %d: SIG%s at %.2f s, status %d, %d pieces, equal to the unbroken preparation\n' "$k" "$sig" "$at" "$first" "$pieces"
done
# the settling alone (from the poured bed), stopped by SIGTERM part-way and
# resumed: the settling's own resumable point, whatever the moments above hit
"$prepare" --out "$out/settle_whole" "${prep[@]}" --from "$out/prepare_whole/poured.gdck" > /dev/null
# (the signal sent once its first periodic checkpoint shows it is settling, not after a guessed time)
"$prepare" --out "$out/settle_stopped" "${prep[@]}" --from "$out/prepare_whole/poured.gdck" --checkpoint-every 0.01 \
    > /dev/null 2>&1 &
pid=$!
for ((i = 0; i < 600; ++i)); do [ -e "$out/settle_stopped/partial.gdck" ] && break; sleep 0.1; done
kill -s TERM "$pid" 2> /dev/null || true
status=0; wait "$pid" || status=$?
check_stopped "the settling" "$out/settle_stopped" TERM "$status" partial.gdck
[ "$status" -eq 143 ] || fail "the settling was not stopped by SIGTERM (status $status)"
"$prepare" --out "$out/settle_stopped" "${prep[@]}" --checkpoint-every 0.01 --resume "$out/settle_stopped/partial.gdck" > /dev/null
grep -q "^resumed settling from" "$out/settle_stopped/report.txt" || fail "the settling did not resume part-way"
for f in bed.gdck bed.dump settle.csv packing.csv; do
  cmp -s "$out/settle_whole/$f" "$out/settle_stopped/$f" || fail "the settling stopped and resumed: $f differs"
done
echo "prepare: a settling stopped by SIGTERM and resumed equals the unbroken one"
echo "kill and resume: all $runs shock and $runs prepare runs equal the unbroken ones"
