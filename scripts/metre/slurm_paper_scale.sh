#!/usr/bin/env bash
#SBATCH --job-name=graindem-paper
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=128
#SBATCH --time=06:00:00
#SBATCH --output=graindem-paper-%j.log
# The seed paper's loose 2 m x 2 cm x 20 cm bed and its P-wave sweep on one
# node with MPI (mpi_prepare, mpi_sweep: the channel cut into slabs along y).
# Submit from a checkout: sbatch scripts/metre/slurm_paper_scale.sh [OUT]
# The job stops itself before the wall time and is resumed by submitting it
# again: the preparation's pouring and every shock leave checkpoints.
# Build first (once): cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release \
#   -DGRAINDEM_EXAMPLES_NATIVE=ON && cmake --build build-native -j
set -euo pipefail
root="${SLURM_SUBMIT_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
out="${1:-$root/out/paper_scale}"
bin="$root/build-native/examples"
np="${SLURM_NTASKS:-128}"
budget=$((5 * 3600))  # of the 6 h: leave time to write the checkpoints
start=$(date +%s)
left() { echo $((budget - ($(date +%s) - start))); }
mkdir -p "$out"
common=(--length 2 --height 0.2 --preset loose --seed 1 --dt 1e-5 --threshold 1e-9 --threads 1 --no-plot)
if [ ! -f "$out/bed/bed.gdck" ]; then
  if [ -f "$out/bed/partial.gdck" ]; then
    srun -n "$np" "$bin/mpi_prepare" --out "$out/bed" "${common[@]}" --settle-limit 4 \
        --resume "$out/bed/partial.gdck" --stop-after "$(left)"
  else
    srun -n "$np" "$bin/mpi_prepare" --out "$out/bed" "${common[@]}" --settle-limit 4 --stop-after "$(left)"
  fi
  [ -f "$out/bed/bed.gdck" ] || { echo "pouring stopped at the budget: submit again"; exit 0; }
fi
again=(); [ -f "$out/sweep/runs.csv" ] && again=(--resume)
srun -n "$np" "$bin/mpi_sweep" --beds "$out/bed/bed.gdck" --speeds 0.01,0.1,1,3.1623,10 --dt 5e-6 --duration 1.5 \
    --threads 1 --label L --out "$out/sweep" --stop-after "$(left)" "${again[@]}" --no-plot | tee "$out/sweep.log"
grep -q "^files:" "$out/sweep.log" || { echo "the sweep stopped at the budget: submit again"; exit 0; }
python3 "$root/scripts/paper/compare_sweep.py" "$out/sweep/sweep.csv" "$root/data/paper/wave_sweep.csv" L \
    --title "graindem at the paper's scale against its loose bed" > "$out/comparison.md"
