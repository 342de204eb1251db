#!/usr/bin/env bash
# Whole-run throughput of graindem and LIGGGHTS on the same bed, in one
# invocation: graindem with 1 and 2 threads and, when `liggghts` is installed,
# LIGGGHTS 3.8.0 with 1 and 2 MPI processes, each on the seed paper's channel
# setup (bench_run.cpp, liggghts/in.bench_data). Prints the throughputs in
# million particle-steps per second and the ratios.
#
# graindem's 1- and 2-thread runs alternate REPEATS times (default 3) and the
# medians are compared: the machine this was written on is shared, and a
# single run of either can be slowed by a quarter from outside. Every run's
# figure is printed, and so is one thread pinned to each core in turn: on
# a shared virtual machine the cores can differ in speed, and two threads
# can give at most their sum.
#
# When MPI is found, graindem's MPI slabs (bench_mpi_run) with 1 and 2
# processes alternate REPEATS times as well, and their medians stand next to
# LIGGGHTS' `mpirun -np 2`.
#
# usage: bench/compare_liggghts.sh [STEPS] [BED.dump or BED.dump.xz] [REPEATS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps="${1:-10000}"
bed="${2:-$root/bench/beds/paper_bed_28973.dump.xz}"
repeats="${3:-3}"
"$root/scripts/setup.sh"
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

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
echo "bed: $bed, $steps steps, dt 1e-6 s, 10 m/s piston"
graindem() {  # threads
  "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads "$1" | tee -a "$work/graindem.log" |
    sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p' | head -1
}
graindem_mpi() {  # processes
  mpirun --allow-run-as-root --oversubscribe -np "$1" "$build/bench/bench_mpi_run" "$work/bed.dump" "$steps" |
    tee -a "$work/graindem.log" | sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p' | head -1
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
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# REPEATS alternated runs of `$1 1` and `$1 2` into runs_a and runs_b
alternate() {
  runs_a=""
  runs_b=""
  for ((r = 0; r < repeats; ++r)); do
    runs_a="$runs_a $("$1" 1)"
    runs_b="$runs_b $("$1" 2)"
  done
}
alternate graindem
runs1=$runs_a runs2=$runs_b
g1=$(echo "$runs1" | median)
g2=$(echo "$runs2" | median)
mruns1=""
mruns2=""
m1=-
m2=-
if [ $have_mpi = 1 ]; then
  alternate graindem_mpi
  mruns1=$runs_a mruns2=$runs_b
  m1=$(echo "$mruns1" | median)
  m2=$(echo "$mruns2" | median)
fi
# what each core gives alone at this moment (the cores of a shared virtual
# machine need not be equally fast): one thread pinned to each
percpu=""
if command -v taskset >/dev/null; then
  for ((c = 0; c < $(nproc); ++c)); do
    percpu="$percpu $(taskset -c "$c" "$build/bench/bench_run" "$work/bed.dump" "$steps" --threads 1 |
                      sed -n 's/.* \([0-9.]*\) million particle-steps\/s.*/\1/p')"
  done
fi
l1=-
[ $have_liggghts = 1 ] && l1=$(liggghts_run 1)
l2=-
[ $have_liggghts = 1 ] && command -v mpirun >/dev/null && l2=$(liggghts_run 2)
echo "graindem runs, 1 thread:$runs1; 2 threads:$runs2 (alternated; the table takes the medians)"
[ $have_mpi = 1 ] && echo "graindem MPI slabs, 1 process:$mruns1; 2 processes:$mruns2 (alternated, medians below)"
[ -n "$percpu" ] && echo "1 thread pinned to each core in turn:$percpu (together $(echo "$percpu" | awk '{ s = 0; for (i = 1; i <= NF; ++i) s += $i; printf "%.3f", s }'): the most two threads could give now)"

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == "-" || b == 0) print "-"; else printf "%.2f", a / b }'; }
printf "\n%-28s %12s %12s %10s\n" "million particle-steps/s" "graindem" "LIGGGHTS" "ratio"
printf "%-28s %12s %12s %10s\n" "1 thread / 1 process" "$g1" "$l1" "$(ratio "$g1" "$l1")"
printf "%-28s %12s %12s %10s\n" "2 threads / 2 processes" "$g2" "$l2" "$(ratio "$g2" "$l2")"
printf "%-28s %12s %12s\n" "2 over 1" "$(ratio "$g2" "$g1")" "$(ratio "$l2" "$l1")"
if [ $have_mpi = 1 ]; then
  printf "%-28s %12s %12s %10s\n" "MPI, 1 process" "$m1" "$l1" "$(ratio "$m1" "$l1")"
  printf "%-28s %12s %12s %10s\n" "MPI, 2 processes" "$m2" "$l2" "$(ratio "$m2" "$l2")"
  printf "%-28s %12s %12s\n" "MPI, 2 over 1" "$(ratio "$m2" "$m1")" "$(ratio "$l2" "$l1")"
fi
echo
sed 's/^/  /' "$work/graindem.log"
