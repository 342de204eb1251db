#!/usr/bin/env bash
# The default test suite (every test except those labelled `slow`) built
# with AddressSanitizer and UndefinedBehaviorSanitizer (CMake preset `asan`,
# in build-asan/). Any memory error, leak or undefined behaviour fails the
# test that met it. Run before each release; on a 2-core machine the build
# takes several times a release build, and the examples run several times
# slower than in release (example_shock_acoustic about 20 minutes).
#
# usage: scripts/run-sanitizers.sh [ctest arguments, e.g. -R test_io]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root"
cmake --preset asan
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan -j "$(nproc)" "$@"
