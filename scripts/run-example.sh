#!/usr/bin/env bash
# The main job: a single P wave at 10 m/s through a small compact bed of the
# seed paper's channel (10 cm x 2 cm x 5 cm, about 7,600 spheres, bundled in
# data/beds/), recorded by the in-situ sensors until the bed is at rest again
# and analysed: wave speeds per depth, peak overlap and velocity, surface
# dilation, with the theory beside them. Results, report and plots land in
# out/shock (or the folder given as the first argument).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out}"
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target shock -j "$(nproc)"
mkdir -p "$out/bed"
cmake -E chdir "$out/bed" cmake -E tar xf "$root/data/beds/compact_10cm.tar.xz"
"$root/build/examples/shock" --bed "$out/bed/bed.gdck" --wave P --speed 10 --duration 0.4 \
    --threads "$(nproc)" --out "$out/shock"
echo "  report: $out/shock/report.txt; plot: $out/shock/shock.png; every file is described in docs/sensors.md"
