#!/usr/bin/env bash
# The main job: a single P wave at v_p = 0.1 m/s through a small compact bed
# of the seed paper's channel (10 cm x 2 cm x 5 cm, 7,414 spheres, bundled in
# data/beds/), recorded by the in-situ sensors until the bed is at rest again
# (0.3 s) and analysed: wave speeds per depth, peak overlap and velocity,
# surface dilation, with the theory beside them and the paper's row for
# this v_p in its compact bed. The shock runs at dt = 5e-6 s, where its
# results equal those at the paper's 1e-6 s to 0.6 % (docs/metre.md).
# Results, report, plot and table land in out/shock (or the folder given as
# the first argument). The 10 m/s lofting run of docs/shock.md does not come
# to rest in so short a bed; it is an example there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out}"
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target shock -j "$(nproc)"
mkdir -p "$out/bed"
cmake -E chdir "$out/bed" cmake -E tar xf "$root/data/beds/compact_10cm.tar.xz"
"$root/build/examples/shock" --bed "$out/bed/bed.gdck" --wave P --speed 0.1 --duration 0.3 --dt 5e-6 \
    --threads "$(nproc)" --out "$out/shock"
python3 "$root/scripts/paper/compare_sweep.py" "$out/shock/summary.csv" "$root/data/paper/wave_sweep.csv" C \
    --title "this run (5 cm deep) against the paper's compact 2 m x 20 cm bed" | tee "$out/shock/comparison.md"
echo "  report: $out/shock/report.txt; plot: $out/shock/shock.png; every file is described in docs/sensors.md"
