#!/usr/bin/env bash
# Fuzzes the file readers with libFuzzer (Clang, with AddressSanitizer and
# UndefinedBehaviorSanitizer): the checkpoint reader and state loaders, the
# dump reader, the data-file reader and the --config file reader, each for SECONDS (default 600)
# starting from the committed corpus (as many targets at a time as there are
# cores), then merges what was found into the
# corpus (keeping only inputs that add coverage). A defect is reported with
# libFuzzer's report, the input that caused it in build-fuzz/findings/ and a
# failing exit status.
#
# usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: checkpoint dump data_file config model_words sensor_record)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(checkpoint dump data_file config model_words sensor_record)
"$root/scripts/setup.sh" clang libclang-rt-14-dev
build="$root/build-fuzz"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DGRAINDEM_BUILD_FUZZERS=ON -DGRAINDEM_BUILD_EXAMPLES=OFF -DGRAINDEM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target make_fuzz_seeds $(printf 'fuzz_%s ' "${targets[@]}") -j "$(nproc)" >/dev/null
corpus="$root/tests/fuzz/corpus"
"$build/tests/fuzz/make_fuzz_seeds" "$corpus" >/dev/null
mkdir -p "$build/findings"
# the targets run side by side, as many at a time as there are cores
run_one() {  # target
  local t="$1" work="$build/work/$1"
  rm -rf "$work" && mkdir -p "$work"
  local rc=0
  (cd "$build/findings" && "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=16384 -timeout=10 \
     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/findings/$t-" "$work" "$corpus/$t" \
     >"$build/findings/fuzz_$t.log" 2>&1) || rc=$?
  echo "$rc" > "$build/findings/fuzz_$t.status"
}
echo "fuzzing ${targets[*]} for $seconds s each, $(nproc) at a time"
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$(nproc)" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true
status=0
for t in "${targets[@]}"; do
  log="$build/findings/fuzz_$t.log"
  echo "== fuzz_$t"
  if [ "$(cat "$build/findings/fuzz_$t.status")" != 0 ]; then
    grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -5
    echo "fuzz_$t found a defect: $log, the input in $build/findings"
    status=1
    continue
  fi
  grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added)" "$log" | tr '\n' ' '
  echo
  # keep only the inputs that add coverage (the committed corpus is replaced
  # only if the merge succeeded)
  merged="$build/work/$t.merged"
  rm -rf "$merged" && mkdir -p "$merged"
  if (cd "$build/findings" && "$build/tests/fuzz/fuzz_$t" -merge=1 -max_len=16384 "$merged" "$corpus/$t" \
        "$build/work/$t" >"$build/findings/merge_$t.log" 2>&1) && [ -n "$(ls -A "$merged")" ]; then
    rm -rf "${corpus:?}/$t" && mv "$merged" "$corpus/$t"
  else
    echo "merging the corpus of fuzz_$t failed ($build/findings/merge_$t.log); the corpus is left as it was"
    status=1
  fi
  echo "   corpus: $(ls "$corpus/$t" | wc -l) inputs"
done
exit $status
