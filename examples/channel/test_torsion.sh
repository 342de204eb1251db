#!/usr/bin/env bash
# shock --torsion-torque (LIGGGHTS `torsionTorque on` in the pair style, as
# the authors' scripts): the option reaches the contact law (the run differs
# from the one without it; test_liggghts checks the law itself bit for bit
# against LIGGGHTS), the report says which, and a stopped run is not resumed
# with the other setting.
# usage: test_torsion.sh SHOCK BED.gdck OUT
set -euo pipefail
shock="$1"; bed="$2"; out="$3"
rm -rf "$out"; mkdir -p "$out"
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.002 --threads 1 --no-plot)
"$shock" "${run[@]}" --out "$out/free" > /dev/null 2>&1
"$shock" "${run[@]}" --torsion-torque --out "$out/resisted" > /dev/null 2>&1
grep -q "twisting about the contact normal: free (LIGGGHTS' default" "$out/free/report.txt" \
  || { cat "$out/free/report.txt"; echo "the report does not say the twist is free"; exit 1; }
grep -q "twisting about the contact normal: resisted between grains, not at the walls (--torsion-torque" \
  "$out/resisted/report.txt" || { cat "$out/resisted/report.txt"; echo "the report does not say the twist is resisted"; exit 1; }
grep -q "the bed was prepared with it free" "$out/resisted/report.txt" \
  || { echo "the report does not give the bed's setting"; exit 1; }
if cmp -s "$out/free/final.gdck" "$out/resisted/final.gdck"; then
  echo "the run with --torsion-torque ends in the same state as the one without"; exit 1
fi
# a run stopped with it is continued only with it
"$shock" "${run[@]}" --torsion-torque --duration 0.01 --stop-after 1e-9 --out "$out/stopped" > /dev/null 2>&1
[ -f "$out/stopped/resume.gdck" ] || { echo "the run did not stop"; exit 1; }
if "$shock" "${run[@]}" --duration 0.01 --resume --out "$out/stopped" > "$out/refused.txt" 2>&1; then
  echo "a run stopped with --torsion-torque was resumed without it"; exit 1
fi
grep -q "torsion_torque: started with '1', now ''" "$out/refused.txt" \
  || { cat "$out/refused.txt"; echo "the refusal does not name the option"; exit 1; }
echo "torsion torque: reported, reaches the law, kept across a resume"
