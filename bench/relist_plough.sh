#!/usr/bin/env bash
# The plough run of the paper (the authors' December 2023 shock: the frozen
# floor grains of the piston sheet driven on at 10 m/s) on a prepared bed,
# its first SIM_TIME seconds, with every neighbour rebuild a full one
# (--relist-share 0) and with the rebuilds listing again only what moved
# (the default), PAIRS times each in ABBA order, in one invocation. Prints
# each run's throughput and the state checksum of where it stopped, which
# must be the same for all.
#
#   bench/relist_plough.sh BED.gdck [THREADS] [SIM_TIME] [PAIRS] [SHOCK]
#
# BED.gdck a prepare checkpoint (the paper-scale loose bed of
# docs/paper_scale.md, or any other); THREADS 2; SIM_TIME 0.002 s (400 steps
# of 5 us); PAIRS 2; SHOCK build-native/examples/shock.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bed="${1:?usage: bench/relist_plough.sh BED.gdck [THREADS] [SIM_TIME] [PAIRS] [SHOCK]}"
threads="${2:-2}"
sim_time="${3:-0.002}"
pairs="${4:-2}"
shock="${5:-$root/build-native/examples/shock}"
[[ -x "$shock" ]] || { echo "relist_plough: no shock program at $shock (build it: cmake --build build-native --target shock)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

run() {  # share label
  local out="$work/run_$2"
  rm -rf "$out"
  "$shock" --bed "$bed" --speed 10 --floor-in-piston --frozen-floor-height 0.002 --zero-velocities \
    --coulomb total_force --wave P --dt 5e-6 --threads "$threads" --max-overlap 10 --cw-window 0,0.15 \
    --cp-window 0.30,0.50 --margin 0.5 --no-plot --quiet --duration 1.5 --out "$out" \
    --pause-at "$sim_time" --relist-share "$1" > "$out.log" 2>&1 || { cat "$out.log" >&2; exit 1; }
  local rate rebuilds sum
  rate="$(grep -o '[0-9.]* million particle-steps/s' "$out/run.log" | head -1)"
  rebuilds="$(grep -o 'neighbour lists: .*' "$out/run.log" | head -1)"
  sum="$(/usr/bin/python3 "$root/scripts/metre/state_checksum.py" "$out/resume.gdck" | cut -c1-16)"
  printf '%-22s %-32s state %s  %s\n' "$2" "$rate" "$sum" "$rebuilds"
}

echo "relist_plough: $bed, $threads thread(s), $sim_time s of the 10 m/s plough run, $(date -u +%FT%TZ), $(nproc) cores"
for ((k = 1; k <= pairs; ++k)); do
  if ((k % 2)); then
    run 0 "full_rebuilds_$k"; run 0.0625 "relisting_$k"
  else
    run 0.0625 "relisting_$k"; run 0 "full_rebuilds_$k"
  fi
done
