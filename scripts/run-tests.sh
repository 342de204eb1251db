#!/usr/bin/env bash
# Builds everything (library checks, tests, examples, benchmarks) and runs the
# default test suite: every test except those labelled `slow`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" -j "$(nproc)"
ctest --test-dir "$root/build" --label-exclude slow --output-on-failure -j "$(nproc)"
