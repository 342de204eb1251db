#!/usr/bin/env bash
# Fuzzes the file readers with libFuzzer (Clang, with AddressSanitizer and
# UndefinedBehaviorSanitizer): the checkpoint reader and state loaders, the
# dump reader and the data-file reader, each for SECONDS (default 600)
# starting from the committed corpus, then merges what was found into the
# corpus (keeping only inputs that add coverage). A defect stops the run with
# libFuzzer's report and the input that caused it (crash-*, leak-*, ...) in
# build-fuzz/findings/.
#
# usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: checkpoint dump data_file)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(checkpoint dump data_file)
"$root/scripts/setup.sh" clang libclang-rt-14-dev
build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DGRAINDEM_BUILD_FUZZERS=ON -DGRAINDEM_BUILD_EXAMPLES=OFF -DGRAINDEM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target make_fuzz_seeds $(printf 'fuzz_%s ' "${targets[@]}") -j "$(nproc)" >/dev/null
corpus="$root/tests/fuzz/corpus"
"$build/tests/fuzz/make_fuzz_seeds" "$corpus" >/dev/null
mkdir -p "$build/findings"
for t in "${targets[@]}"; do
  work="$build/work/$t"
  rm -rf "$work" && mkdir -p "$work"
  echo "== fuzz_$t: $seconds s"
  (cd "$build/findings" && "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
     -rss_limit_mb=2048 -print_final_stats=1 "$work" "$corpus/$t" 2>&1 | grep -E "^#[0-9]+ *DONE|^stat::|ERROR|SUMMARY|Done" || true)
  if ls "$build/findings"/crash-* "$build/findings"/leak-* "$build/findings"/timeout-* "$build/findings"/oom-* >/dev/null 2>&1; then
    echo "fuzz_$t found a defect; inputs in $build/findings"
    exit 1
  fi
  # keep only the inputs that add coverage
  merged="$build/work/$t.merged"
  rm -rf "$merged" && mkdir -p "$merged"
  "$build/tests/fuzz/fuzz_$t" -merge=1 -max_len=16384 "$merged" "$corpus/$t" "$work" >/dev/null 2>&1
  rm -rf "${corpus:?}/$t" && mv "$merged" "$corpus/$t"
  echo "   corpus: $(ls "$corpus/$t" | wc -l) inputs"
done
