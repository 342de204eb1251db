#!/usr/bin/env bash
# shock --gzip-dumps writes its --dump-at dumps as dump_T.dump.gz: a valid
# gzip stream whose text is byte for byte the uncompressed dump of the same
# run, read back by compare_dumps and continued by continue_dump.
# usage: gzip_dumps.sh SHOCK COMPARE_DUMPS CONTINUE_DUMP BED.gdck WORK
set -euo pipefail
shock="$1"; compare="$2"; continue_dump="$3"; bed="$4"; work="$5"
rm -rf "$work"; mkdir -p "$work"
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.002 --dump-at 0.001 --threads 1 --quiet --no-plot)
"$shock" "${run[@]}" --out "$work/plain" > "$work/plain.log"
"$shock" "${run[@]}" --out "$work/gz" --gzip-dumps > "$work/gz.log"
gz="$work/gz/dump_0.001000.dump.gz"; plain="$work/plain/dump_0.001000.dump"
[ -s "$gz" ] || { echo "no $gz"; ls "$work/gz"; exit 1; }
[ ! -e "$work/gz/dump_0.001000.dump" ] || { echo "an uncompressed dump beside the .gz"; exit 1; }
gzip -t "$gz"
cmp <(gzip -dc "$gz") "$plain" || { echo "the .gz text differs from the plain dump"; exit 1; }
"$compare" "$gz" "$plain" > "$work/compare.log" || { cat "$work/compare.log"; exit 1; }
"$continue_dump" --dump "$gz" --steps 1 --output "$work/continued.dump" > "$work/continue.log" ||
  { cat "$work/continue.log"; exit 1; }
echo "gzip dumps: the .gz holds the plain dump's text exactly ($(stat -c %s "$gz") against $(stat -c %s "$plain") bytes)"
