#!/usr/bin/env bash
# Regenerates the LAMMPS reference dumps in reference/ with Debian's lammps
# 20220106 package (installed if missing). Each case is an input script in
# this folder (in.NAME); run.in reads `name`, `every` and `steps`. The dumps are
# kept gzip-compressed (-n: the same bytes every time; graindem reads .gz).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if ! command -v lmp >/dev/null; then
  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y lammps
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here"/*.in "$here"/in.* "$here"/make_cluster.py "$here"/make_packing.py "$work"/
cd "$work"
python3 make_cluster.py
cmp cluster_setup.in "$here/cluster_setup.in"
python3 make_packing.py
cmp packing_setup.in "$here/packing_setup.in"
run() {  # name every steps
  lmp -in "in.$1" -var name "$1" -var every "$2" -var steps "$3" -log "$1.log" -screen none
  gzip -9 -n -c "$1.dump" > "$here/reference/$1.dump.gz"
}
for c in hertz_material_mindlin hooke_linear_history hertz_mindlin_rescale dmt_headon \
         hertz_material_nohistory hertz_material_rescale_force jkr_rescale_force jkr_linear_history headon \
         hertz_material_mindlin_force; do
  run "$c" 10 3000
done
run cluster 100 6000
run packing 1000 100000
for c in wall_hertz_material_mindlin wall_hooke_nohistory wall_dmt_drop wall_hertz_linear_history wall_jkr_rescale; do
  run "$c" 20 6000
done
