#!/usr/bin/env bash
# A metre-scale bed of the seed paper's channel, made in stages that each
# leave a checkpoint (so a session can stop between them and the next one
# goes on): pour at dt = 1e-5 s (docs/metre.md shows the preparation is
# converged in dt there) and trim (stage 0, which also settles 0.5 s),
# then settle in stages of 0.5 s of simulated time, velocities zeroed every
# 25 ms, until the mean net force per particle is below THRESHOLD.
#
# usage: scripts/metre/prepare_bed.sh OUT [PRESET] [LENGTH] [HEIGHT] [SEED] [THRESHOLD] [THREADS]
#   defaults: loose, 1 m, 0.1 m, seed 1, 1e-9 N, 1 thread
# Stages: OUT/stage0 (poured, trimmed, 0.5 s settled), OUT/stage1, ...; the
# last stage whose report says "reached" is the bed (OUT/bed -> that stage).
# The programs are those of build-native (cmake -DGRAINDEM_EXAMPLES_NATIVE=ON),
# or PREPARE; PREPARE_OPTIONS adds options to every stage (e.g.
# "--coulomb total_force"); STOP_AFTER ends the call after that many seconds
# of wall time, the stage it is in with a checkpoint (STAGE/partial.gdck)
# that the next call resumes;
# each stage also writes that checkpoint every CHECKPOINT_EVERY_WALL seconds
# of wall time (900 by default; 0: none), so a stage killed outright loses at
# most that much, and SIGTERM, SIGINT or SIGUSR1 stop it with its checkpoint
# (the script then ends with the stage's status, 128 + N).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$1"; preset="${2:-loose}"; length="${3:-1}"; height="${4:-0.1}"; seed="${5:-1}"
threshold="${6:-1e-9}"; threads="${7:-1}"
prepare="${PREPARE:-$root/build-native/examples/prepare}"
common=(--length "$length" --height "$height" --preset "$preset" --seed "$seed" --dt 1e-5
        --threshold "$threshold" --threads "$threads" --no-plot)
# shellcheck disable=SC2206
[ -n "${PREPARE_OPTIONS:-}" ] && common+=(${PREPARE_OPTIONS})
mkdir -p "$out"
started=$(date +%s)
every="${CHECKPOINT_EVERY_WALL:-900}"
periodic=(); [ "$every" != 0 ] && periodic=(--checkpoint-every-wall "$every")
# One stage into DIR: continued from its checkpoint where it has one, else
# started with the given options; ends the script where the stage stopped.
stage() {
  local dir="$1"; shift
  # STOP_AFTER is the whole call's budget: what is left of it is this stage's
  local budget=()
  if [ -n "${STOP_AFTER:-}" ]; then
    local left=$(( ${STOP_AFTER%.*} - ($(date +%s) - started) ))
    [ "$left" -gt 0 ] || { echo "the budget is spent before $dir: run the same command again to go on"; exit 0; }
    budget=(--stop-after "$left")
  fi
  if [ -f "$dir/partial.gdck" ]; then
    "$prepare" --out "$dir" "${common[@]}" --settle-limit 0.5 --resume "$dir/partial.gdck" "${budget[@]}" "${periodic[@]}"
  else
    "$prepare" --out "$dir" "${common[@]}" --settle-limit 0.5 "$@" "${budget[@]}" "${periodic[@]}"
  fi
  [ -f "$dir/bed.gdck" ] || { echo "$dir stopped at its budget: run the same command again to go on"; exit 0; }
}
if [ ! -f "$out/stage0/bed.gdck" ]; then
  if [ -f "$out/stage0/poured.gdck" ] && [ ! -f "$out/stage0/partial.gdck" ]; then
    stage "$out/stage0" --from "$out/stage0/poured.gdck"
  else
    stage "$out/stage0"
  fi
fi
k=0
while ! grep -q "^settling: reached" "$out/stage$k/report.txt"; do
  next=$((k + 1))
  [ -f "$out/stage$next/bed.gdck" ] || stage "$out/stage$next" --from "$out/stage$k/bed.gdck"
  k=$next
done
ln -sfn "stage$k" "$out/bed"
echo "bed: $out/bed ($(grep '^settling' "$out/stage$k/report.txt"))"
