#!/usr/bin/env bash
# Installed programs are relocatable and quote what they hand to gnuplot:
# the programs are installed (cmake --install), the whole prefix moved to a
# folder whose name holds a space, and shock and analyze run there with an
# output folder named with quotes, `;` and `$`; both figures must be made
# from the moved share/graindem/plots. A program with no share folder beside
# it says where it looked and still writes its files; --plot-scripts finds
# the scripts anywhere.
# usage: relocatable.sh BUILD_DIR BED.gdck WORK
set -euo pipefail
build="$1"; bed="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" --component programs > "$work/install.log"
moved="$work/moved prefix"
mv "$work/prefix" "$moved"
out="$work/it's a \"run\"; \$HOME"
run=(--bed "$bed" --dt 4e-6 --speed 1 --duration 0.004 --threads 1 --quiet)
"$moved/bin/shock" "${run[@]}" --out "$out" > "$work/shock.log" 2>&1 || { cat "$work/shock.log"; exit 1; }
[ -s "$out/shock.png" ] || { echo "no shock.png in $out"; cat "$work/shock.log"; exit 1; }
"$moved/bin/analyze" --record "$out/sensors.gdsn" --out "$out/analysis" > "$work/analyze.log" 2>&1 ||
  { cat "$work/analyze.log"; exit 1; }
[ -s "$out/analysis/shock.png" ] || { echo "no analysis/shock.png"; cat "$work/analyze.log"; exit 1; }
echo "moved prefix: shock.png and analysis/shock.png made in '$out'"

mkdir -p "$work/alone/bin"
cp "$moved/bin/shock" "$work/alone/bin/"
"$work/alone/bin/shock" "${run[@]}" --out "$work/alone/run" > "$work/alone.log" 2>&1 || { cat "$work/alone.log"; exit 1; }
grep -q "plot_shock.gp was not found (looked in .*alone/share/graindem/plots/plot_shock.gp" "$work/alone.log" ||
  { echo "no message naming where the script was looked for:"; cat "$work/alone.log"; exit 1; }
[ -s "$work/alone/run/summary.csv" ] || { echo "no summary.csv without the share folder"; exit 1; }
[ ! -e "$work/alone/run/shock.png" ] || { echo "a figure without a script?"; exit 1; }
echo "alone: the missing script is reported with where it was looked for, the CSV files are written"

"$work/alone/bin/shock" "${run[@]}" --out "$work/alone/run2" --plot-scripts "$moved/share/graindem/plots" \
  > "$work/alone2.log" 2>&1 || { cat "$work/alone2.log"; exit 1; }
[ -s "$work/alone/run2/shock.png" ] || { echo "--plot-scripts: no figure"; cat "$work/alone2.log"; exit 1; }
echo "--plot-scripts: the figure is made from the folder given"
