#!/usr/bin/env bash
# The authors' piston (--floor-in-piston): the floor particles of the piston
# sheet plough on at v_p, leave through the far wall and are removed there,
# counted apart from lost particles. The run stopped and resumed across the
# removal equals the unbroken run bit for bit.
# usage: test_ploughs.sh SHOCK BED.gdck OUT
set -euo pipefail
shock="$1"; bed="$2"; out="$3"
rm -rf "$out"; mkdir -p "$out"
# 5 m/s carries the ploughs over the 6 cm bed and 2R past its end in 12.6 ms;
# the guard's limit is raised as in docs/metre_runs: the infinitely massive
# ploughs squeeze the grains ahead of them to overlaps near R
run=(--bed "$bed" --dt 4e-6 --speed 5 --duration 0.016 --floor-in-piston --max-overlap 10 --threads 1 --no-plot)
"$shock" "${run[@]}" --out "$out/whole" > /dev/null
report="$out/whole/report.txt"
line=$(grep "floor particles of the sheet plough on" "$report") || { cat "$report"; exit 1; }
ploughs=$(sed -E 's/.*; ([0-9]+) floor particles of the sheet plough on.*/\1/' <<< "$line")
left=$(sed -E 's/.*, ([0-9]+) of them left through the far wall.*/\1/' <<< "$line")
removed=$(sed -E 's/.*far wall \(([0-9]+) removed 2R past it\).*/\1/' <<< "$line")
lost=$(sed -E 's/.* ([0-9]+) particles lost$/\1/' <<< "$line")
[ "$ploughs" -gt 0 ] || { echo "no floor particle in the piston sheet: $line"; exit 1; }
[ "$left" -eq "$ploughs" ] || { echo "$ploughs ploughs, $left left through the far wall: $line"; exit 1; }
[ "$removed" -eq "$ploughs" ] || { echo "$ploughs ploughs, $removed removed past the far wall: $line"; exit 1; }
[ "$lost" -eq 0 ] || { echo "$lost particles lost besides the ploughs: $line"; exit 1; }
echo "ploughs: $ploughs of $ploughs left through the far wall and were removed, none lost"

# stopped every millisecond, the removal falls inside a resumed piece
pieces=0
until [ -f "$out/pieces/report.txt" ]; do
  again=(); [ -f "$out/pieces/resume.gdck" ] && again=(--resume)
  "$shock" "${run[@]}" --out "$out/pieces" --stop-after 0.001 "${again[@]}" > /dev/null
  pieces=$((pieces + 1))
  [ "$pieces" -le 100 ] || { echo "the run did not finish in 100 pieces"; exit 1; }
done
[ "$pieces" -ge 3 ] || { echo "the run finished in $pieces pieces: it was not stopped and resumed"; exit 1; }
for f in sensors.gdsn final.gdck summary.csv dilation.csv; do
  cmp "$out/whole/$f" "$out/pieces/$f"
done
diff <(grep "plough on" "$out/whole/report.txt" | sed -E 's/in [0-9]+ s of wall time.*samples//') \
     <(grep "plough on" "$out/pieces/report.txt" | sed -E 's/in [0-9]+ s of wall time.*samples//')
echo "ploughs: $pieces pieces, equal to the unbroken run"
