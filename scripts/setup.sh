#!/usr/bin/env bash
# Installs the Debian 12 packages graindem builds with, if any are missing,
# and any further packages named as arguments (e.g. clang for fuzzing).
set -euo pipefail
packages=(g++ cmake make libeigen3-dev libxsimd-dev xtl-dev libnanoflann-dev doctest-dev
          libbenchmark-dev libcli11-dev gnuplot-nox xz-utils python3 python3-numpy
          python3-matplotlib python3-h5py python3-pip python3-setuptools
          libopenmpi-dev openmpi-bin "$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends "${missing[@]}"
fi
