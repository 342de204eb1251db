#!/usr/bin/env bash
# The seed paper's tables where the paper measured them: its loose
# 2 m x 2 cm x 20 cm bed (536,180 spheres poured at 600,000 per second,
# seed 1, settled under lunar gravity in stages of 0.5 s) and the P waves of
# its tables on it, each run resumable, each analysed both by graindem's
# measurement and by the authors' MATLAB rules (analyze --choices), then the
# comparison table (scripts/paper/compare_runs.py).
#
# usage: scripts/paper/campaign.sh OUT [THREADS]
# Environment:
#   WALL_BUDGET   seconds of wall time for this call (default 10800): a run
#                 still going then stops with its resume.gdck; call again to go on
#   BED_LEVEL     the settling level [N] the runs start from (default 1e-11,
#                 the paper's); the stages go on to it first
#   BED           a bed to run on instead (e.g. an earlier stage, OUT/bed/stage3/bed.gdck)
#   BED_COULOMB   the bed's Coulomb limit in the pour and the settling:
#                 liggghts (default: LIGGGHTS 3.8.0's own, the spring alone
#                 capped, with which the bed has the paper's phi_0, 54.76 +-
#                 1.73 % against 54.72 +- 1.67 %; the text's corrected limit,
#                 total_force, gives 55.63: docs/paper_scale.md "phi_0") or
#                 total_force
#   RUNS          the runs to make, by name (default: all, in the order below)
#   DURATION      simulated time of each run [s] (default 1.5, the paper's)
#   PAUSE_AT      stop each run at this simulated time [s] and analyse what it
#                 has recorded (shock --pause-at); a larger PAUSE_AT, or none,
#                 goes on from there
#   CHECKPOINT_EVERY_WALL  a run also writes its resume.gdck every so many
#                 seconds of wall time (default 900), so a machine lost mid-run
#                 loses at most that much; SIGTERM or SIGINT stop a run with it
#   GRAINDEM_BIN  folder of prepare, shock and analyze (default build-native/examples)
# The bed's stages are OUT/bed/stage*, its settled stage OUT/bed/bed; each run
# OUT/runs/NAME with its command.txt. docs/paper_scale.md has what was run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:?usage: scripts/paper/campaign.sh OUT [THREADS]}"
threads="${2:-$(nproc)}"
bin="${GRAINDEM_BIN:-$root/build-native/examples}"
budget="${WALL_BUDGET:-10800}"
level="${BED_LEVEL:-1e-11}"
duration="${DURATION:-1.5}"
start=$(date +%s)
left() { echo $((budget - ($(date +%s) - start))); }
if [ ! -x "$bin/shock" ] || [ ! -x "$bin/prepare" ] || [ ! -x "$bin/analyze" ]; then
  "$root/scripts/setup.sh"
  cmake -S "$root" -B "$root/build-native" -DCMAKE_BUILD_TYPE=Release -DGRAINDEM_EXAMPLES_NATIVE=ON > /dev/null
  cmake --build "$root/build-native" --target prepare shock analyze -j "$(nproc)"
fi
mkdir -p "$out/runs"

# The bed: poured and settled with LIGGGHTS' own Coulomb limit, as the
# paper's packing fraction shows its beds were (the runs keep the text's
# corrected limit, which at 10 m/s changes the wave by a fifth of a sigma).
if [ -z "${BED:-}" ]; then
  PREPARE="$bin/prepare" PREPARE_OPTIONS="--coulomb ${BED_COULOMB:-liggghts}" STOP_AFTER="$(left)" \
    "$root/scripts/metre/prepare_bed.sh" "$out/bed" loose 2 0.2 1 "$level" "$threads"
  [ -e "$out/bed/bed/bed.gdck" ] || { echo "the bed is not settled to $level N yet: run the same command again"; exit 0; }
fi
bed="${BED:-$out/bed/bed/bed.gdck}"

# name | v_p | Coulomb limit | the procedure's options. ploughs: the December 2023 script
# (SID_sensitivity piston_impacts/base/in.shock: the frozen floor z <= 2 mm,
# its grains inside the piston sheet given v_p too); reset: the 2024 script
# (SID_runout input_scripts/decay_velocity/in.decay: the floor z < 2R, set
# back to rest after the sheet gets v_p). Both zero every velocity and take
# one step first, as both scripts do. The limit: total_force, the corrected
# one the paper's text names; the plough run again with LIGGGHTS' own, and
# again with the sensor rows counted down from the grain line as the
# authors' MATLAB bins (shock --bins-from grain-line). The
# sweep's other speeds (v_p = 10^n, n = 0.5, 0, -1, -2) with the procedure
# and limit the 10 m/s runs showed closer (docs/paper_scale.md).
ploughs="--floor-in-piston --frozen-floor-height 0.002 --zero-velocities"
reset="--zero-velocities"
all_runs=(
  "vp10_ploughs|10|total_force|$ploughs"
  "vp10_reset|10|total_force|$reset"
  "vp10_ploughs_liggghts|10|liggghts|$ploughs"
  "vp10_ploughs_grainline|10|total_force|$ploughs --bins-from grain-line"
  "vp3.16_ploughs|3.16227766016838|total_force|$ploughs"
  "vp1_ploughs|1|total_force|$ploughs"
  "vp0.1_ploughs|0.1|total_force|$ploughs"
  "vp0.01_ploughs|0.01|total_force|$ploughs"
)
common=(--wave P --dt 5e-6 --threads "$threads" --max-overlap 10
        --cw-window 0,0.15 --cp-window 0.30,0.50 --margin 0.5 --no-plot --duration "$duration"
        --checkpoint-every-wall "${CHECKPOINT_EVERY_WALL:-900}")
pause=(); [ -n "${PAUSE_AT:-}" ] && pause=(--pause-at "$PAUSE_AT")
# the run in DIR has been paused at PAUSE_AT or later (and analysed there)
paused_there() {
  [ -n "${PAUSE_AT:-}" ] && [ -f "$1/paused_at" ] && [ ! -f "$1/summary.csv" ] &&
    awk -v a="$(cat "$1/paused_at")" -v b="$PAUSE_AT" 'BEGIN { exit !(a >= b) }'
}
for entry in "${all_runs[@]}"; do
  IFS='|' read -r name speed coulomb options <<< "$entry"
  if [ -n "${RUNS:-}" ] && [[ " $RUNS " != *" $name "* ]]; then continue; fi
  dir="$out/runs/$name"
  mkdir -p "$dir"
  # paused already at PAUSE_AT (or later): nothing to run
  if [ ! -f "$dir/summary.csv" ] && ! paused_there "$dir"; then
    [ "$(left)" -gt 60 ] || { echo "the wall budget is spent: run the same command again"; exit 0; }
    again=(); [ -f "$dir/resume.gdck" ] && again=(--resume)
    # shellcheck disable=SC2086
    cmd=("$bin/shock" --bed "$bed" --speed "$speed" $options --coulomb "$coulomb" "${common[@]}" --out "$dir"
         --stop-after "$(left)" "${pause[@]}")
    echo "${cmd[*]} ${again[*]}" >> "$dir/command.txt"
    "${cmd[@]}" "${again[@]}" > "$dir/shock.log" 2>&1 || { tail -3 "$dir/shock.log"; exit 1; }
    if grep -q -- "--pause-at" "$dir/shock.log"; then echo "$PAUSE_AT" > "$dir/paused_at"; fi
  fi
  # both measurements, on the whole record or on what the run has recorded so far
  "$bin/analyze" --record "$dir/sensors.gdsn" --keep-complete --choices --no-plot \
      --cw-window 0,0.15 --cp-window 0.30,0.50 --margin 0.5 --out "$dir/analysis" > "$dir/analysis.log" 2>&1 ||
    { tail -3 "$dir/analysis.log"; exit 1; }
  if paused_there "$dir"; then
    echo "$name paused at t = $PAUSE_AT s and analysed (RUN/analysis); a larger PAUSE_AT, or none, goes on"
    continue
  fi
  [ -f "$dir/summary.csv" ] || { echo "$name stopped at the wall budget: run the same command again"; exit 0; }
done
if [ -n "${PAUSE_AT:-}" ]; then
  echo "campaign: every run is done or paused at t = $PAUSE_AT s (OUT/runs/*/analysis/choices.md)"
else
  echo "campaign: every run is done (OUT/runs/*/summary.csv, analysis/choices.md)"
fi
