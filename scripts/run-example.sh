#!/usr/bin/env bash
# The main job: builds graindem's quick-start program and runs a small slice
# of the seed paper's channel settling under lunar gravity; results and a
# plot land in out/ (or the folder given as the first argument).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out}"
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --target settle_channel -j "$(nproc)"
"$root/build/examples/settle_channel" "$out"
gnuplot -e "dir='$out'" "$root/examples/settle_channel/plot.gp"
echo "  plot: $out/settle.png"
