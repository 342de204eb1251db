#!/usr/bin/env bash
# shock --zero-velocities (the authors' `velocity all set 0 0 0` and `run 1`
# before the shock): the bed's velocities at the wave start are those of one
# step from rest, far below the smoke bed's own, and the report says so.
# usage: test_zero_velocities.sh SHOCK BED.gdck OUT
set -euo pipefail
shock="$1"; bed="$2"; out="$3"
rm -rf "$out"; mkdir -p "$out"
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.001 --dump-at 0 --threads 1 --no-plot)
"$shock" "${run[@]}" --out "$out/as_is" > /dev/null 2>&1
"$shock" "${run[@]}" --zero-velocities --out "$out/zeroed" > /dev/null 2>&1
grep -q "every velocity set to zero, then one step, before the wave (--zero-velocities" "$out/zeroed/report.txt" \
  || { cat "$out/zeroed/report.txt"; echo "the report does not say the velocities were zeroed"; exit 1; }
if grep -q "zero-velocities" "$out/as_is/report.txt"; then echo "a run without it reports it"; exit 1; fi
# the largest speed in the t = 0 dump (columns from its ITEM: ATOMS header)
top_speed() {
  awk '/^ITEM: ATOMS/ { for (k = 3; k <= NF; ++k) c[$k] = k - 2; atoms = 1; next }
       /^ITEM:/ { atoms = 0; next }
       atoms { v = sqrt($c["vx"]^2 + $c["vy"]^2 + $c["vz"]^2); if (v > m) m = v }
       END { printf "%.6g\n", m }' "$1"
}
as_is=$(top_speed "$out/as_is/dump_0.000000.dump")
zeroed=$(top_speed "$out/zeroed/dump_0.000000.dump")
echo "largest speed at the wave start: $as_is m/s as prepared, $zeroed m/s zeroed"
# one step of 4 us from rest: lunar gravity and the bed's residual forces give
# speeds of order 1e-5 m/s at most
awk -v z="$zeroed" -v a="$as_is" 'BEGIN { exit !(z < 1e-4 && z < a / 10) }' \
  || { echo "zeroed velocities are not those of one step from rest"; exit 1; }
