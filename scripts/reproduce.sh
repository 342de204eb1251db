#!/usr/bin/env bash
# The seed paper's loose-bed wave sweep, end to end, at a chosen scale:
# prepare a bed, run the P-wave sweep, and write the table beside the
# paper's (scripts/paper/compare_sweep.py) with a plot.
#
# usage: scripts/reproduce.sh SCALE [OUT] [THREADS]
#   smoke   6 cm x 2 cm x 1.5 cm, dt 4e-6 s, v_p = 0.1, 1 m/s for 10 ms: a
#           test of the pipeline (minutes); its numbers are not the paper's
#   small   20 cm x 2 cm x 5 cm, settled to 1e-9 N, v_p = 0.01 to 10 m/s,
#           0.3 s each at dt 5e-6 s (about an hour on two cores)
#   metre   1 m x 2 cm x 10 cm, settled to the paper's 1e-11 N (scripts/metre/prepare_bed.sh;
#           the weak waves' c_p needs it at this length, docs/metre.md),
#           the same speeds, strongest first (10, 1, 0.1, 0.01, 3.16 m/s), for
#           0.75 s each (the paper's 1.5 s for 2 m, scaled with the length; the
#           report's at-rest check says whether it sufficed), in pieces of
#           --stop-after STOP_AFTER seconds (default 3 h): run the command again
#           to go on
#   paper   2 m x 2 cm x 20 cm, the paper's scale: scripts/paper/campaign.sh OUT THREADS
#           (the bed in stages, the 10 m/s runs of both of the authors'
#           procedures, both measurements; docs/paper_scale.md)
# OUT defaults to out/reproduce_SCALE. Programs come from GRAINDEM_BIN, or
# build/ (build-native/ when GRAINDEM_NATIVE=1), built when missing.
# docs/metre.md gives the measured cost of each scale.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scale="${1:?usage: scripts/reproduce.sh smoke|small|metre|paper [OUT] [THREADS]}"
out="${2:-$root/out/reproduce_$scale}"
threads="${3:-$(nproc)}"
if [ "$scale" = paper ]; then
  exec "$root/scripts/paper/campaign.sh" "$out" "$threads"
fi
build="$root/build"
[ "${GRAINDEM_NATIVE:-0}" = 1 ] && build="$root/build-native"
if [ -n "${GRAINDEM_BIN:-}" ]; then
  bin="$GRAINDEM_BIN"
elif [ ! -x "$build/examples/sweep" ] || [ ! -x "$build/examples/prepare" ]; then
  "$root/scripts/setup.sh"
  extra=(); [ "${GRAINDEM_NATIVE:-0}" = 1 ] && extra=(-DGRAINDEM_EXAMPLES_NATIVE=ON)
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${extra[@]}" > /dev/null
  cmake --build "$build" --target prepare sweep -j "$(nproc)"
fi
bin="${bin:-$build/examples}"
mkdir -p "$out"
speeds=0.01,0.1,1,3.1623,10
case "$scale" in
  smoke)
    [ -f "$out/bed/bed.gdck" ] || "$bin/prepare" --out "$out/bed" --length 0.06 --height 0.015 --dt 4e-6 \
        --settle-limit 0.05 --threads "$threads" --no-plot > "$out/prepare.log"
    sweep=(--beds "$out/bed/bed.gdck" --speeds 0.1,1 --dt 4e-6 --duration 0.01) ;;
  small)
    [ -f "$out/bed/bed.gdck" ] || "$bin/prepare" --out "$out/bed" --length 0.2 --height 0.05 --preset loose \
        --dt 1e-5 --threshold 1e-9 --settle-limit 4 --threads "$threads" --no-plot > "$out/prepare.log"
    sweep=(--beds "$out/bed/bed.gdck" --speeds "$speeds" --dt 5e-6 --duration 0.3) ;;
  metre)
    dims=(1 0.1)
    PREPARE="$bin/prepare" "$root/scripts/metre/prepare_bed.sh" "$out/bed_stages" loose "${dims[@]}" 1 1e-11 "$threads"
    [ -e "$out/bed_stages/bed/bed.gdck" ] || { echo "the bed is not settled yet: run the same command again"; exit 0; }
    duration=0.75
    sweep=(--beds "$out/bed_stages/bed/bed.gdck" --speeds 10,1,0.1,0.01,3.1623 --dt 5e-6 --duration "$duration"
           --stop-after "${STOP_AFTER:-10800}") ;;
  *) echo "reproduce: the scale is smoke, small, metre or paper, not '$scale'" >&2; exit 2 ;;
esac
again=(); [ -f "$out/sweep/runs.csv" ] && again=(--resume)
"$bin/sweep" "${sweep[@]}" --threads "$threads" --label L --out "$out/sweep" "${again[@]}" > "$out/sweep.log" 2>&1
if ! grep -q "^files:" "$out/sweep.log"; then
  tail -1 "$out/sweep.log"; exit 0
fi
python3 "$root/scripts/paper/compare_sweep.py" "$out/sweep/sweep.csv" "$root/data/paper/wave_sweep.csv" L \
    --title "graindem ($scale scale) against the paper's loose 2 m x 20 cm bed" > "$out/comparison.md"
cat "$out/comparison.md"
echo "files: $out/{comparison.md,sweep/sweep.csv,sweep/sweep.png} and the runs under $out/sweep/"
