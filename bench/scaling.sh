#!/usr/bin/env bash
# The cost per particle-step against the bed's size: bench_run on the
# benchmark bed tiled K times along the channel (--replicate K: 28,973 K
# spheres, K x 0.2 m, the piston's wave in the first tile), 1 and 2 threads,
# the same number of steps at every size, and its peak memory per particle.
# Prints a markdown table (BENCHMARKS.md, "Scale").
#
# usage: bench/scaling.sh [STEPS] [K ...]     (default 2000 steps, K = 1 3 10 35: 29k to 1.01M)
# BUILD: a build folder with bench_run (default build-bench, made as
# bench/compare_liggghts.sh makes it, -march=native).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps="${1:-2000}"
shift || true
tiles=("$@")
[ ${#tiles[@]} -gt 0 ] || tiles=(1 3 10 35)
build="${BUILD:-$root/build-bench}"
if [ ! -x "$build/bench/bench_run" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRAINDEM_BUILD_TESTS=OFF \
        -DGRAINDEM_BUILD_EXAMPLES=OFF -DGRAINDEM_BUILD_BENCH=ON >/dev/null
  cmake --build "$build" --target bench_run -j "$(nproc)" >/dev/null
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
xz -dc "$root/bench/beds/paper_bed_28973.dump.xz" > "$work/bed.dump"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores; $(date -u +%F)"
echo "$steps steps, dt 1e-6 s, 10 m/s piston, bench_run --replicate K"
echo
echo "| particles | threads | million particle-steps/s | ns per particle-step (thread time) | rebuilds | listed pairs per particle | bytes per particle (peak RSS) |"
echo "|---|---|---|---|---|---|---|"
for k in "${tiles[@]}"; do
  for t in 1 2; do
    out="$("$build/bench/bench_run" "$work/bed.dump" "$steps" --threads "$t" --replicate "$k")"
    echo "$out" >> "$work/runs.log"
    n=$(sed -n 's/^bench_run: \([0-9]*\) particles.*/\1/p' <<< "$out")
    rate=$(sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p' <<< "$out" | head -1)
    builds=$(sed -n 's/.*, \([0-9]*\) neighbour builds.*/\1/p' <<< "$out")
    pairs=$(sed -n 's/^ *\([0-9]*\) neighbour pairs listed.*/\1/p' <<< "$out")
    bytes=$(sed -n 's/.*, \([0-9]*\) bytes per particle.*/\1/p' <<< "$out")
    awk -v n="$n" -v t="$t" -v r="$rate" -v b="$builds" -v p="$pairs" -v m="$bytes" 'BEGIN {
      printf "| %d | %d | %.2f | %.1f | %d | %.2f | %d |\n", n, t, r, 1e3 * t / r, b, p / n, m }'
  done
done
