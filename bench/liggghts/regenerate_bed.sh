#!/usr/bin/env bash
# Remakes bench/beds/paper_bed_28973.dump.xz with Debian's liggghts 3.8.0:
# in.prep pours and settles 28,973 spheres of the seed paper's material in a
# 2 cm (periodic) x 20 cm channel (about 10 minutes on one core), and
# in.dump_bed writes the settled state with full precision and spins.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command -v liggghts >/dev/null || { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y liggghts; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here"/in.prep "$here"/in.dump_bed "$work"/
cd "$work"
liggghts -in in.prep -echo none -screen none -log prep.log
liggghts -in in.dump_bed -echo none -screen none -log dump.log
xz -9 -T1 -c bed_full.dump > "$here/../beds/paper_bed_28973.dump.xz"
echo "wrote $here/../beds/paper_bed_28973.dump.xz"
