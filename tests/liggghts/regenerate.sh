#!/usr/bin/env bash
# Regenerates the LIGGGHTS reference data in reference/ with Debian's
# liggghts 3.8.0 package (installed if missing). Each case is an input script
# in this folder; `e`, `every` and `name` are passed as variables. The
# packing case starts from packing.data, written by make_packing_data.py, and
# so does the pairs case (the authors' dumps: 6-digit frames and a dump local
# of the contacts' overlaps, beside 17-digit frames).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if ! command -v liggghts >/dev/null; then
  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y liggghts
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here"/in.* "$here"/common.in "$here"/dump.in "$here"/make_packing_data.py "$work"/
cd "$work"
run() {  # name input e every [more -var pairs]
  local name=$1 input=$2 e=$3 every=$4
  shift 4
  liggghts -in "$input" -var name "$name" -var e "$e" -var every "$every" "$@" -log "$name.log" -echo none -screen none
  cp "$name.dump" "$here/reference/"
}
for e in 0.1 0.5 0.9; do run "headon_e$e" in.headon "$e" 10; done
run oblique_spin in.oblique_spin 0.5 20
run plane_roll in.plane_roll 0.5 200
run bounce_fixed in.bounce_fixed 0.7 250
run periodic_pair in.periodic_pair 0.5 20
run twist in.twist 0.5 20 -var wall_torsion off
run twist_wall in.twist 0.5 20 -var wall_torsion on
run unintegrated in.unintegrated 0.5 250
run hooke in.hooke 0.5 250
python3 make_packing_data.py
cp packing.data "$here/reference/"
liggghts -in in.packing -var name packing -var e 0.5 -var every 2000 -log packing.log -echo none -screen none
cp packing.dump packing.thermo "$here/reference/"
liggghts -in in.pairs -var e 0.5 -log pairs.log -echo none -screen none
cp pairs_exact.dump pairs_frames.dump pairs_local.dump "$here/reference/"
echo "reference data written to $here/reference"
