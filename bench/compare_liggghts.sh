#!/usr/bin/env bash
# Whole-run throughput of graindem and LIGGGHTS on the same bed, in one
# invocation: graindem with 1 and 2 threads and, when `liggghts` is installed,
# LIGGGHTS 3.8.0 with 1 and 2 MPI processes, each on the seed paper's channel
# setup (bench_run.cpp, liggghts/in.bench_data). Prints the throughputs in
# million particle-steps per second and the ratios.
#
# The machine this was written on is shared: a single run of either program
# can be slowed by a quarter from outside, and its two cores need not be
# equally fast. So every comparison is made of REPEATS (default 3) pairs of
# runs back to back, the pair's order alternating, and the table gives the
# medians of the runs and of the pairs' ratios:
#   graindem 1 thread against LIGGGHTS 1 process, both pinned to core 0;
#   graindem 2 threads against LIGGGHTS `mpirun -np 2`;
#   graindem 2 threads against graindem 1 thread (both unpinned);
#   with MPI, graindem's MPI slabs (bench_mpi_run) with 2 processes against 1.
# Every run's figure is printed, and so is one thread pinned to each core in
# turn: two threads can give at most their sum.
#
# usage: bench/compare_liggghts.sh [STEPS] [BED.dump or BED.dump.xz] [REPEATS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps="${1:-10000}"
bed="${2:-$root/bench/beds/paper_bed_28973.dump.xz}"
repeats="${3:-3}"
# Debian's LIGGGHTS 3.8.0 too, where it can be installed (without it only graindem runs)
"$root/scripts/setup.sh" liggghts || "$root/scripts/setup.sh"
build="$root/build-bench"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRAINDEM_BUILD_TESTS=OFF \
      -DGRAINDEM_BUILD_EXAMPLES=OFF -DGRAINDEM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target bench_run dump_to_data -j "$(nproc)" >/dev/null
have_mpi=0
if cmake --build "$build" --target help | grep bench_mpi_run >/dev/null && command -v mpirun >/dev/null; then
  have_mpi=1
  cmake --build "$build" --target bench_mpi_run -j "$(nproc)" >/dev/null
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
case "$bed" in
  *.xz) xz -dc "$bed" > "$work/bed.dump" ;;
  *) cp "$bed" "$work/bed.dump" ;;
esac
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
echo "bed: $bed, $steps steps, dt 1e-6 s, 10 m/s piston"
throughput() { sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p' | head -1; }
graindem() {  # threads
  "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads "$1" | tee -a "$work/graindem.log" | throughput
}
graindem_pinned() {  # (one thread on core 0)
  $pin "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads 1 | tee -a "$work/graindem.log" | throughput
}
graindem_mpi() {  # processes
  mpirun --allow-run-as-root --oversubscribe -np "$1" "$build/bench/bench_mpi_run" "$work/bed.dump" "$steps" |
    tee -a "$work/graindem.log" | throughput
}
liggghts_run() {  # processes
  local log="$work/liggghts_$1.log"
  if [ "$1" = 1 ]; then
    (cd "$work" && $pin liggghts -in "$root/bench/liggghts/in.bench_data" -var data bed.data -var steps "$steps" \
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
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-" || b == "-" || b == 0) print "-"; else printf "%.2f", a / b }'; }
# REPEATS pairs of runs of the commands "$1" and "$2", back to back, the
# first of each pair alternating: runs_a, runs_b, their ratios (a over b) and
# the medians med_a, med_b, med_ratio
pairs() {
  runs_a="" runs_b="" ratios=""
  local a b
  for ((r = 0; r < repeats; ++r)); do
    if ((r % 2 == 0)); then a=$($1); b=$($2); else b=$($2); a=$($1); fi
    runs_a="$runs_a $a" runs_b="$runs_b $b" ratios="$ratios $(ratio "$a" "$b")"
  done
  med_a=$(echo "$runs_a" | median) med_b=$(echo "$runs_b" | median)
  med_ratio=$(printf "%.2f" "$(echo "$ratios" | median)")
}

# graindem against itself: 2 threads over 1
pairs "graindem 2" "graindem 1"
g2=$med_a g1=$med_b g21=$med_ratio
g_runs="1 thread:$runs_b; 2 threads:$runs_a; ratios:$ratios"
# graindem against LIGGGHTS, 1 and 2
l1=- l2=- r1=- r2=- p1=- l_runs=""
if [ $have_liggghts = 1 ]; then
  pairs graindem_pinned "liggghts_run 1"
  p1=$med_a l1=$med_b r1=$med_ratio
  l_runs="graindem 1 thread on core 0:$runs_a; LIGGGHTS 1 process on core 0:$runs_b; ratios:$ratios"
  if command -v mpirun >/dev/null; then
    pairs "graindem 2" "liggghts_run 2"
    l2=$med_b r2=$med_ratio
    l_runs="$l_runs
  graindem 2 threads:$runs_a; LIGGGHTS mpirun -np 2:$runs_b; ratios:$ratios"
  fi
fi
m1=- m2=- m21=- m_runs=""
if [ $have_mpi = 1 ]; then
  pairs "graindem_mpi 2" "graindem_mpi 1"
  m2=$med_a m1=$med_b m21=$med_ratio
  m_runs="1 process:$runs_b; 2 processes:$runs_a; ratios:$ratios"
fi
# what each core gives alone at this moment: one thread pinned to each
percpu=""
if [ -n "$pin" ]; then
  for ((c = 0; c < $(nproc); ++c)); do
    percpu="$percpu $(taskset -c "$c" "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads 1 | throughput)"
  done
fi

echo "graindem, $g_runs"
[ -n "$l_runs" ] && echo "against LIGGGHTS, $l_runs"
[ $have_mpi = 1 ] && echo "graindem MPI slabs, $m_runs"
[ -n "$percpu" ] && echo "1 thread pinned to each core in turn:$percpu (together $(echo "$percpu" | awk '{ s = 0; for (i = 1; i <= NF; ++i) s += $i; printf "%.3f", s }'): the most two threads could give now)"

echo
echo "medians of the runs, and of the ratios of the pairs of runs (which need not equal the ratio of the medians)"
printf "%-34s %12s %12s %10s\n" "million particle-steps/s" "graindem" "LIGGGHTS" "ratio"
printf "%-34s %12s %12s %10s\n" "1 thread / 1 process, on core 0" "$p1" "$l1" "$r1"
printf "%-34s %12s %12s %10s\n" "2 threads / 2 processes" "$g2" "$l2" "$r2"
printf "%-34s %12s %12s %10s\n" "graindem 1 thread, unpinned" "$g1" "" ""
printf "%-34s %12s %12s\n" "2 over 1" "$g21" "$(ratio "$l2" "$l1")"
if [ $have_mpi = 1 ]; then
  printf "%-34s %12s %12s %10s\n" "MPI, 1 process" "$m1" "$l1" "$(ratio "$m1" "$l1")"
  printf "%-34s %12s %12s %10s\n" "MPI, 2 processes" "$m2" "$l2" "$(ratio "$m2" "$l2")"
  printf "%-34s %12s %12s\n" "MPI, 2 over 1" "$m21" "$(ratio "$l2" "$l1")"
fi
echo
sed 's/^/  /' "$work/graindem.log"
