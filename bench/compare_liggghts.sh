#!/usr/bin/env bash
# Whole-run throughput of graindem and LIGGGHTS on the same bed, in one
# invocation: graindem with 1 and 2 threads and, when `liggghts` is installed,
# LIGGGHTS 3.8.0 with 1 and 2 MPI processes, each on the seed paper's channel
# setup (bench_run.cpp, liggghts/in.bench_data). Prints the throughputs in
# million particle-steps per second and the ratios.
#
# usage: bench/compare_liggghts.sh [STEPS] [BED.dump or BED.dump.xz]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps="${1:-10000}"
bed="${2:-$root/bench/beds/paper_bed_28973.dump.xz}"
"$root/scripts/setup.sh"
build="$root/build-bench"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRAINDEM_BUILD_TESTS=OFF \
      -DGRAINDEM_BUILD_EXAMPLES=OFF -DGRAINDEM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target bench_run dump_to_data -j "$(nproc)" >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
case "$bed" in
  *.xz) xz -dc "$bed" > "$work/bed.dump" ;;
  *) cp "$bed" "$work/bed.dump" ;;
esac

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
echo "bed: $bed, $steps steps, dt 1e-6 s, 10 m/s piston"
graindem() {  # threads
  "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads "$1" | tee -a "$work/graindem.log" |
    sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p' | head -1
}
liggghts_run() {  # processes
  local log="$work/liggghts_$1.log"
  if [ "$1" = 1 ]; then
    (cd "$work" && liggghts -in "$root/bench/liggghts/in.bench_data" -var data bed.data -var steps "$steps" \
       -log "$log" -echo none -screen none)
  else
    (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$1" liggghts -in "$root/bench/liggghts/in.bench_data" \
       -var data bed.data -var steps "$steps" -log "$log" -echo none -screen none)
  fi
  awk '/^Loop time of/ {printf "%.3f\n", $9 * $12 / $4 / 1e6}' "$log"
}

have_liggghts=0
if command -v liggghts >/dev/null; then
  have_liggghts=1
  "$build/bench/dump_to_data" "$work/bed.dump" "$work/bed.data" >/dev/null
fi
g1=$(graindem 1)
l1=-
[ $have_liggghts = 1 ] && l1=$(liggghts_run 1)
g2=$(graindem 2)
l2=-
[ $have_liggghts = 1 ] && command -v mpirun >/dev/null && l2=$(liggghts_run 2)

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == "-" || b == 0) print "-"; else printf "%.2f", a / b }'; }
printf "\n%-28s %12s %12s %10s\n" "million particle-steps/s" "graindem" "LIGGGHTS" "ratio"
printf "%-28s %12s %12s %10s\n" "1 thread / 1 process" "$g1" "$l1" "$(ratio "$g1" "$l1")"
printf "%-28s %12s %12s %10s\n" "2 threads / 2 processes" "$g2" "$l2" "$(ratio "$g2" "$l2")"
printf "%-28s %12s %12s\n" "2 over 1" "$(ratio "$g2" "$g1")" "$(ratio "$l2" "$l1")"
echo
sed 's/^/  /' "$work/graindem.log"
