#!/usr/bin/env bash
# pip installs the package from a copy of the checkout's python/ (offline,
# with Debian's setuptools) and the installed copy imports.
# usage: install_check.sh PYTHON SOURCE_DIR WORK_DIR
set -euo pipefail
python="$1"; source="$2"; work="$3"
rm -rf "$work"
mkdir -p "$work"
cp -r "$source" "$work/src"
rm -rf "$work/src/build" "$work/src"/*.egg-info
"$python" -m pip install --quiet --no-build-isolation --no-deps --target "$work/site" "$work/src" 2>&1 | grep -v "Running pip as the 'root' user" || true
cd /
PYTHONPATH="$work/site" "$python" -c '
import sys
import graindem
assert graindem.__file__.startswith(sys.argv[1]), graindem.__file__
from graindem import read_record, read_checkpoint, read_dump, read_table
print("installed:", graindem.__file__)
' "$work/site"
