#!/usr/bin/env bash
# Runs in.freeze_velocity with Debian's liggghts (3.8.0) and prints each
# dumped sphere's y position and y velocity.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
command -v liggghts > /dev/null || { apt-get update && apt-get install -y liggghts; }
liggghts -in in.freeze_velocity -log freeze_velocity.log -screen none
awk '/ITEM: TIMESTEP/{getline; t=$1} /^[12] 1 /{printf "step %6d  sphere %d  y = %.6f m  vy = %.4f m/s\n", t, $1, $6, $9}' freeze_velocity.dump
