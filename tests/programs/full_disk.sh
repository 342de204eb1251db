#!/usr/bin/env bash
# A full disk and a read-only folder, on size-limited tmpfs mounts the test
# makes (root on Linux; skipped with the reason, status 77, elsewhere):
# 1. shock's sensor record fills the disk mid-run: status 1, the record
#    named, no results written as if the run had finished;
# 2. prepare's periodic checkpoint fills the disk: status 1, the checkpoint
#    named, no partial file left taking the space, and the checkpoint before
#    it whole: resumed elsewhere, the preparation ends in the unbroken one's
#    bed bit for bit;
# 3. an output folder on a read-only file system: status 1 and the folder
#    named, before any work.
# usage: full_disk.sh PREPARE SHOCK BED.gdck WORK
set -uo pipefail
prepare="$1"; shock="$2"; bed="$3"; work="$4"
for m in "$work"/*/; do umount "$m" 2> /dev/null; done
rm -rf "$work"; mkdir -p "$work"
mounts=()
cleanup() { for m in "${mounts[@]}"; do umount "$m" 2> /dev/null; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
small() {  # DIR OPTIONS
  mkdir -p "$1"
  if ! mount -t tmpfs -o "$2" tmpfs "$1" 2> "$work/mount.err"; then
    echo "skipped: cannot mount a size-limited tmpfs here ($(tr '\n' ' ' < "$work/mount.err")); the test needs root on Linux"
    exit 77
  fi
  mounts+=("$1")
}

# 1. the sensor record (1.5 MB for this run) onto 900 kB
small "$work/record" size=900k
"$shock" --bed "$bed" --dt 4e-6 --speed 1 --duration 0.012 --threads 1 --no-plot --quiet --out "$work/record/run" \
    > "$work/record.log" 2>&1
status=$?
[ "$status" -eq 1 ] || { cat "$work/record.log"; fail "a full disk under the sensor record: status $status"; }
grep -q "writing sensor record '$work/record/run/sensors.gdsn' failed" "$work/record.log" ||
  { cat "$work/record.log"; fail "a full disk under the sensor record: the record is not named"; }
for f in summary.csv report.txt final.gdck; do
  [ ! -e "$work/record/run/$f" ] || fail "a full disk under the sensor record: $f written as if the run had finished"
done
echo "a full disk under shock's sensor record: status 1, the record named, no results"

# 2. prepare's checkpoints (up to 0.47 MB each) onto 1.2 MB
prep=(--length 0.05 --height 0.012 --dt 4e-6 --settle-limit 0.02 --threads 1 --no-plot --quiet)
"$prepare" --out "$work/whole" "${prep[@]}" > /dev/null 2>&1 || fail "the unbroken preparation failed"
small "$work/ck" size=1200k
"$prepare" --out "$work/ck/run" "${prep[@]}" --checkpoint-every 0.01 > "$work/ck.log" 2>&1
status=$?
[ "$status" -eq 1 ] || { cat "$work/ck.log"; fail "a full disk under a checkpoint: status $status"; }
grep -q "writing checkpoint file $work/ck/run/.*\.partial failed (disk full?)" "$work/ck.log" ||
  { cat "$work/ck.log"; fail "a full disk under a checkpoint: the file is not named"; }
ls "$work/ck/run/"*.partial > /dev/null 2>&1 && fail "a full disk under a checkpoint: the partial file is left"
[ -f "$work/ck/run/partial.gdck" ] || fail "a full disk under a checkpoint: no checkpoint before it (the disk filled too soon)"
mkdir -p "$work/resumed"
cp "$work/ck/run/partial.gdck" "$work/resumed/from.gdck"
"$prepare" --out "$work/resumed" "${prep[@]}" --resume "$work/resumed/from.gdck" > "$work/resumed.log" 2>&1 ||
  { cat "$work/resumed.log"; fail "the checkpoint left by the full disk does not resume"; }
for f in bed.gdck settle.csv; do
  cmp -s "$work/whole/$f" "$work/resumed/$f" || fail "resumed from the checkpoint before the full disk: $f differs"
done
echo "a full disk under prepare's checkpoint: status 1, the file named, no partial file, the one before it resumes to the same bed"

# 3. a read-only output folder
small "$work/ro" size=64k,ro
"$shock" --bed "$bed" --dt 4e-6 --speed 1 --duration 0.001 --threads 1 --no-plot --quiet --out "$work/ro/run" \
    > "$work/ro_shock.log" 2>&1
status=$?
[ "$status" -eq 1 ] && grep -q "$work/ro/run" "$work/ro_shock.log" ||
  { cat "$work/ro_shock.log"; fail "shock into a read-only folder: status $status"; }
"$prepare" --out "$work/ro/run" "${prep[@]}" > "$work/ro_prepare.log" 2>&1
status=$?
[ "$status" -eq 1 ] && grep -q "$work/ro/run" "$work/ro_prepare.log" ||
  { cat "$work/ro_prepare.log"; fail "prepare into a read-only folder: status $status"; }
echo "a read-only output folder: status 1 and the folder named (shock: $(head -c 120 "$work/ro_shock.log"))"
echo "full disk and read-only folder: all checks passed"
