#!/usr/bin/env bash
# The same shock in LIGGGHTS 3.8.0 and in graindem, analysed by the same
# code: LIGGGHTS runs in.shock on the bed and dumps every EVERY steps; the
# dump series goes through graindem's `analyze --dumps`; graindem's `shock`
# runs the same bed with sensors sampled at the same interval. Neither side
# has the bed's contact history, so both first run it untouched for SETTLE
# seconds (graindem: shock --resettle, which ends before zeroing any
# velocity); then the floor sheet freezes and the piston starts. Prints both
# summary rows (docs/sensors.md, summary.csv).
#
# usage: examples/channel/liggghts/compare_shock.sh BED.dump [SPEED] [DURATION] [EVERY] [OUT] [SETTLE]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
bed="$1"
speed="${2:-1}"
duration="${3:-0.025}"
every="${4:-250}"
out="${5:-$root/out/compare_shock}"
settle="${6:-0.005}"
command -v liggghts >/dev/null || { echo "compare_shock: liggghts is not installed (apt-get install liggghts)"; exit 2; }
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DGRAINDEM_BUILD_BENCH=ON >/dev/null
cmake --build "$root/build" --target shock analyze dump_to_data -j "$(nproc)" >/dev/null
mkdir -p "$out/liggghts_run"
"$root/build/bench/dump_to_data" "$bed" "$out/liggghts_run/bed.data" >/dev/null
length=$(awk '/ITEM: BOX BOUNDS/ {getline; getline; print $2; exit}' "$bed")
steps=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 1e-6 + 0.5 }')
settle_steps=$(awk -v d="$settle" 'BEGIN { printf "%d", d / 1e-6 + 0.5 }')
(cd "$out/liggghts_run" && rm -f shock_*.dump &&
 liggghts -in "$root/examples/channel/liggghts/in.shock" -var data bed.data -var length "$length" \
   -var speed "$speed" -var settle "$settle_steps" -var steps "$steps" -var every "$every" -log liggghts.log -echo none -screen none)
files=$(ls "$out"/liggghts_run/shock_*.dump | paste -sd,)
sample=$(awk -v e="$every" 'BEGIN { printf "%.9g", e * 1e-6 }')
"$root/build/examples/analyze" --dumps "$files" --dt 1e-6 --wave P --speed "$speed" --out "$out/liggghts" --no-plot >/dev/null
"$root/build/examples/shock" --bed "$bed" --resettle "$settle" --speed "$speed" --duration "$duration" \
  --fine-every "$sample" --fine-until "$duration" --coarse-every "$sample" --out "$out/graindem" --no-plot 2>/dev/null >/dev/null
echo "shock at v_p = $speed m/s for $duration s after $settle s untouched, sampled every $sample s, bed $bed"
printf "%-9s %s\n" "" "$(head -1 "$out/graindem/summary.csv")"
printf "%-9s %s\n" "graindem" "$(tail -1 "$out/graindem/summary.csv")"
printf "%-9s %s\n" "LIGGGHTS" "$(tail -1 "$out/liggghts/summary.csv")"
rm -f "$out"/liggghts_run/shock_*.dump
