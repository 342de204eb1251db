#!/usr/bin/env bash
# Does the settling level matter? One small loose bed (20 cm x 2 cm x 5 cm,
# seed 1, poured at dt = 1e-5 s) settled on to 1e-9, 1e-10 and 1e-11 N (each
# level continues the one before), then the same P waves through each:
# v_p = 1 and 10 m/s for 0.3 s and 0.01 m/s for 0.05 s, at dt = 5e-6 s.
# usage: scripts/metre/settle_levels.sh OUT [THREADS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$1"; threads="${2:-1}"
bin="${BIN:-$root/build-native/examples}"
common=(--length 0.2 --height 0.05 --preset loose --dt 1e-5 --threads "$threads" --no-plot)
[ -f "$out/poured/bed.gdck" ] || "$bin/prepare" --out "$out/poured" "${common[@]}" --settle-limit 0.5
from="$out/poured/poured.gdck"
for level in 1e-9 1e-10 1e-11; do
  [ -f "$out/settle_$level/bed.gdck" ] ||
    "$bin/prepare" --out "$out/settle_$level" "${common[@]}" --from "$from" --threshold "$level" --settle-limit 4
  from="$out/settle_$level/bed.gdck"
done
for level in 1e-9 1e-10 1e-11; do
  bed="$out/settle_$level/bed.gdck"
  [ -f "$out/sweep_$level/sweep.csv" ] ||
    "$bin/sweep" --beds "$bed" --speeds 1,10 --dt 5e-6 --duration 0.3 --threads "$threads" --label "$level" \
        --out "$out/sweep_$level" --no-plot
  [ -f "$out/weak_$level/report.txt" ] ||
    "$bin/shock" --bed "$bed" --speed 0.01 --dt 5e-6 --duration 0.05 --threads "$threads" --out "$out/weak_$level" \
        --no-plot > /dev/null
done
