#!/usr/bin/env bash
# LIGGGHTS 3.8.0 and graindem on the same paper-scale bed, the same state and
# the same procedure (issue 37, item 6): whether a remaining difference from
# the paper's tables is graindem's or the setup's.
#
#   1. BED.dump (a prepare stage's bed.dump: positions, velocities, spins, no
#      contact history) -> OUT/liggghts/bed.data (bench/dump_to_data, 17 digits).
#   2. LIGGGHTS (`mpirun -np NP liggghts`, scripts/paper/in.shock_ploughs): the
#      authors' December 2023 plough procedure at SPEED (10 m/s), dt 5e-6 s,
#      LIGGGHTS' own Coulomb limit (the spring capped, the only one it has);
#      frames of id type radius mass x y z vx vy vz fx fy fz at %.17g every
#      EVERY steps (default 200: graindem's 1 ms sampling of a 2 m channel)
#      for DURATION s (default 0.113: the wave's passage along the
#      measurement region, as campaign.sh's runs paused there).
#   3. graindem `shock --bed BED.dump` from the same dump with campaign.sh's
#      `ploughs` and `common` options (--floor-in-piston --frozen-floor-height
#      0.002 --zero-velocities --wave P --dt 5e-6 --max-overlap 10) and
#      `--coulomb liggghts`, sensors sampled every EVERY steps.
#   No history on either side: both first run SETTLE s untouched (default
#   0.005, as examples/channel/liggghts/compare_shock.sh; graindem's
#   `--resettle SETTLE --resettle-dt 0`, which stops before any zeroing), then
#   zero every velocity and take one step (the authors' script), then the wave.
#   4. `analyze` on each (graindem's record, LIGGGHTS' frames) with campaign.sh's
#      options (--cw-window 0,0.15 --cp-window 0.30,0.50 --margin 0.5 --choices);
#      prints the summaries side by side (graindem's measurement and the
#      authors' MATLAB rules), the per-bin arrivals (fraction equal, histogram
#      of the differences in samples), delta_m and v_m, and both wall times;
#      OUT/comparison.txt keeps it. The frames are deleted after their
#      analysis unless KEEP_DUMPS=1.
#
# usage: scripts/paper/liggghts_at_scale.sh BED.dump OUT [DURATION] [EVERY]
#   e.g. scripts/paper/liggghts_at_scale.sh /work/runs/paper_loose/stage3/bed.dump /work/runs/liggghts_at_scale
# Environment:
#   SPEED (10), SETTLE (0.005 s, at most 0.025), DT (5e-6), NP (2 LIGGGHTS
#   processes), THREADS (2 graindem threads), TORSION (0; 1: torsionTorque on
#   and --torsion-torque, as the authors' script), KEEP_DUMPS (0),
#   ANALYSIS (the analysis options, default campaign.sh's; a short test
#   channel needs its own windows), NICE (the runs' niceness, default 0),
#   GRAINDEM_BIN (build-native/examples), DUMP_TO_DATA (build/bench/dump_to_data).
#   A side whose analysis/summary.csv exists is not run again.
#
# Cost on the 2-core development machine for the paper's loose bed (542,123
# spheres), defaults: (0.005 + 0.113) s / 5e-6 s = 23,600 steps = 1.28e10
# particle-steps. LIGGGHTS at about 5 million particle-steps/s on 2 processes:
# about 43 min, plus formatting 114 frames (6.5 million numbers at %.17g each,
# 1 to 3 s a frame on one core), about 48 min; graindem at about 13 million
# on 2 threads: about 17 min; the analyses a few minutes (the frames are read
# at about 100 MB/s); about 1.2 h in all, the two runs one after the other
# (each takes both cores). Disk: a frame is about 240 bytes per sphere
# (237 measured on a 2,821-sphere cut), 130 MB, so the 114 frames take about
# 15 GB until their analysis (the script checks the free space first,
# at 270 bytes per sphere), plus 131 MB of data file, about 180 MB of
# graindem's sensor record and 240 MB of its final checkpoint: about 0.6 GB
# after (the frames deleted). Memory: about 1.6 GB for graindem (LIGGGHTS'
# not measured at this size).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
usage="usage: scripts/paper/liggghts_at_scale.sh BED.dump OUT [DURATION] [EVERY]"
bed="$(realpath "${1:?$usage}")"
out="${2:?$usage}"
duration="${3:-0.113}"
every="${4:-200}"
speed="${SPEED:-10}"
settle="${SETTLE:-0.005}"
dt="${DT:-5e-6}"
np="${NP:-2}"
threads="${THREADS:-2}"
bin="${GRAINDEM_BIN:-$root/build-native/examples}"
dump_to_data="${DUMP_TO_DATA:-$root/build/bench/dump_to_data}"
nice_n="${NICE:-0}"
read -r -a analysis <<< "${ANALYSIS:---cw-window 0,0.15 --cp-window 0.30,0.50 --margin 0.5}"
torsion=off; torsion_opt=()
[ "${TORSION:-0}" = 1 ] && { torsion=on; torsion_opt=(--torsion-torque); }
for tool in "$bin/shock" "$bin/analyze" "$dump_to_data"; do
  [ -x "$tool" ] || { echo "liggghts_at_scale: $tool is missing (build shock, analyze and dump_to_data)"; exit 2; }
done
command -v liggghts > /dev/null || { echo "liggghts_at_scale: liggghts is not installed (apt-get install liggghts)"; exit 2; }
command -v mpirun > /dev/null || { echo "liggghts_at_scale: mpirun is not installed"; exit 2; }
awk -v s="$settle" 'BEGIN { exit !(s >= 0 && s <= 0.025) }' ||
  { echo "liggghts_at_scale: SETTLE $settle s: graindem's re-settling zeroes every 25 ms, LIGGGHTS' does not; give at most 0.025"; exit 2; }
steps=$(awk -v d="$duration" -v t="$dt" 'BEGIN { printf "%d", d / t + 0.5 }')
settle_steps=$(awk -v d="$settle" -v t="$dt" 'BEGIN { n = int(d / t + 0.5); printf "%d", n < 1 ? 1 : n }')
sample=$(awk -v e="$every" -v t="$dt" 'BEGIN { printf "%.9g", e * t }')
frames=$((steps / every + 1))
particles=$(awk '/ITEM: NUMBER OF ATOMS/ { getline; print $1; exit }' "$bed")
length=$(awk '/ITEM: BOX BOUNDS/ { getline; getline; printf "%.17g", $2; exit }' "$bed")
run_nice=(nice -n "$nice_n")
mkdir -p "$out"
out="$(realpath "$out")"
lig="$out/liggghts"; gdm="$out/graindem"
mkdir -p "$lig/post" "$gdm"
now() { date +%s.%N; }
wall() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# LIGGGHTS
if [ ! -f "$lig/analysis/summary.csv" ]; then
  need=$((particles * 270 * frames / 1000000))
  free=$(df -Pm "$lig" | awk 'NR == 2 { print $4 }')
  [ "$free" -gt $((need + need / 10)) ] ||
    { echo "liggghts_at_scale: $frames frames of $particles spheres need about $need MB; $free MB free under $lig"; exit 1; }
  "$dump_to_data" "$bed" "$lig/bed.data" > "$lig/dump_to_data.log"
  rm -f "$lig"/post/dump*.post
  cmd=("${run_nice[@]}" mpirun --allow-run-as-root --oversubscribe -np "$np" liggghts -in "$root/scripts/paper/in.shock_ploughs"
       -var data bed.data -var length "$length" -var speed "$speed" -var settle "$settle_steps" -var steps "$steps"
       -var every "$every" -var dt "$dt" -var torsion "$torsion" -log liggghts.log -echo none -screen none)
  echo "${cmd[*]}" > "$lig/command.txt"
  t0=$(now)
  (cd "$lig" && "${cmd[@]}") || { tail -5 "$lig/liggghts.log"; exit 1; }
  t1=$(now)
  echo "$(wall "$t0" "$t1")" > "$lig/wall_s"
  du -sm "$lig/post" | awk '{ print $1 }' > "$lig/frames_mb"
  files=$(ls "$lig"/post/dump*.post | sort | paste -sd,)
  [ "$(ls "$lig"/post/dump*.post | wc -l)" -eq "$frames" ] ||
    { echo "liggghts_at_scale: $(ls "$lig"/post/dump*.post | wc -l) frames written, $frames expected"; exit 1; }
  t2=$(now)
  "${run_nice[@]}" "$bin/analyze" --dumps "$files" --dt "$dt" --wave P --speed "$speed" --choices --no-plot \
      "${analysis[@]}" --out "$lig/analysis" > "$lig/analysis.log" 2>&1 || { tail -3 "$lig/analysis.log"; exit 1; }
  echo "$(wall "$t2" "$(now)")" > "$lig/analysis_wall_s"
  [ "${KEEP_DUMPS:-0}" = 1 ] || rm -f "$lig"/post/dump*.post
fi

# graindem, from the same dump
if [ ! -f "$gdm/analysis/summary.csv" ]; then
  cmd=("${run_nice[@]}" "$bin/shock" --bed "$bed" --resettle "$settle" --resettle-dt 0 --resettle-threshold 1e-300
       --speed "$speed" --floor-in-piston --frozen-floor-height 0.002 --zero-velocities --coulomb liggghts
       "${torsion_opt[@]}" --wave P --dt "$dt" --threads "$threads" --max-overlap 10 "${analysis[@]}" --no-plot
       --duration "$duration" --fine-every "$sample" --fine-until "$duration" --coarse-every "$sample" --out "$gdm")
  echo "${cmd[*]}" > "$gdm/command.txt"
  t0=$(now)
  "${cmd[@]}" > "$gdm/shock.log" 2>&1 || { tail -3 "$gdm/shock.log"; exit 1; }
  echo "$(wall "$t0" "$(now)")" > "$gdm/wall_s"
  t2=$(now)
  "${run_nice[@]}" "$bin/analyze" --record "$gdm/sensors.gdsn" --choices --no-plot "${analysis[@]}" \
      --out "$gdm/analysis" > "$gdm/analysis.log" 2>&1 || { tail -3 "$gdm/analysis.log"; exit 1; }
  echo "$(wall "$t2" "$(now)")" > "$gdm/analysis_wall_s"
fi

# the comparison
python3 - "$gdm" "$lig" "$sample" "$particles" "$steps" "$settle_steps" "$bed" "$speed" "$duration" \
  > "$out/comparison.txt" << 'EOF'
import csv, math, sys
from collections import Counter
gdm, lig, sample, particles, steps, settle_steps, bed, speed, duration = sys.argv[1:]
sample = float(sample); particles = int(particles); steps = int(steps); settle_steps = int(settle_steps)

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))

def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan

def fmt(x, digits=4):
    return "nan" if math.isnan(x) else f"{x:.{digits}g}"

side = {"graindem": gdm, "LIGGGHTS": lig}
summary = {k: rows(f"{d}/analysis/summary.csv")[-1] for k, d in side.items()}
choices = {k: {r["definition"]: r for r in rows(f"{d}/analysis/choices.csv")} for k, d in side.items()}
wall = {k: num(open(f"{d}/wall_s").read()) for k, d in side.items()}
awall = {k: num(open(f"{d}/analysis_wall_s").read()) for k, d in side.items()}

print(f"v_p = {speed} m/s, the authors' ploughs, {settle_steps} untouched step(s), then zeroing and one step, "
      f"then {steps} steps ({duration} s), sampled every {sample:g} s; bed {bed} ({particles} spheres)")
print()
print("graindem's measurement (summary.csv):")
cols = [("c_w [m/s]", "cw_mean", "cw_sigma"), ("c_p [m/s]", "cp_mean", "cp_sigma"),
        ("v_m [mm/s]", "vm_mm_s", "vm_sigma"), ("delta_m [um]", "delta_m_um", "delta_m_sigma"),
        ("delta0 [um]", "delta0_um", None), ("Delta z [mm]", "dz_mm", "dz_sigma_mm"),
        ("c_w depths", "cw_depths", None), ("c_p depths", "cp_depths", None), ("lost", "lost", None)]
print(f"  {'':14s} {'graindem':>22s} {'LIGGGHTS':>22s} {'difference':>11s}")
for label, m, s in cols:
    cells = []
    for k in side:
        v = num(summary[k].get(m))
        cells.append(fmt(v, 5) + (f" +- {fmt(num(summary[k].get(s)), 3)}" if s else ""))
    a, b = num(summary["graindem"].get(m)), num(summary["LIGGGHTS"].get(m))
    rel = f"{100 * (b - a) / a:+.2f} %" if a and not math.isnan(a) and not math.isnan(b) and m not in ("lost",) else ""
    print(f"  {label:14s} {cells[0]:>22s} {cells[1]:>22s} {rel:>11s}")
authors = next((d for d in choices["graindem"] if d.startswith("the authors' MATLAB")), None)
if authors and authors not in choices["LIGGGHTS"]:
    # analyze --dumps builds a record whose meta has no speed, and its choices
    # table adds the authors' row only where the record's meta gives one
    print()
    print("the authors' MATLAB rules: no row for the LIGGGHTS frames (analyze --dumps --choices leaves it out: "
          "the record it builds from dumps has no speed in its meta); graindem's:")
    r = choices["graindem"][authors]
    print("  " + ", ".join(f"{n} {fmt(num(r[m]), 5)} +- {fmt(num(r[e]), 3)}" for n, m, e in
          [("c_w", "cw_mean", "cw_sigma"), ("c_p", "cp_mean", "cp_sigma"), ("v_m", "vm_mm_s", "vm_sigma_mm_s"),
           ("delta_m", "delta_m_um", "delta_m_sigma_um")]))
if authors and authors in choices["LIGGGHTS"]:
    print()
    print(f"the authors' MATLAB rules ({authors}):")
    for label, m, s in [("c_w [m/s]", "cw_mean", "cw_sigma"), ("c_p [m/s]", "cp_mean", "cp_sigma"),
                        ("v_m [mm/s]", "vm_mm_s", "vm_sigma_mm_s"), ("delta_m [um]", "delta_m_um", "delta_m_sigma_um"),
                        ("delta0 [um]", "delta0_um", None), ("Delta z [mm]", "dz_mm", "dz_sigma_mm")]:
        cells = [fmt(num(choices[k][authors].get(m)), 5) + (f" +- {fmt(num(choices[k][authors].get(s)), 3)}" if s else "")
                 for k in side]
        a, b = (num(choices[k][authors].get(m)) for k in side)
        rel = f"{100 * (b - a) / a:+.2f} %" if a and not math.isnan(a) and not math.isnan(b) else ""
        print(f"  {label:14s} {cells[0]:>22s} {cells[1]:>22s} {rel:>11s}")

# the groups: LIGGGHTS' log counts its groups, graindem's report the source's
import re
groups = {}
for line in open(f"{lig}/liggghts.log"):
    m = re.match(r"\s*(\d+) atoms in group (\w+)", line)
    if m: groups[m.group(2)] = int(m.group(1))
report = open(f"{gdm}/report.txt").read()
m = re.search(r"source: (\d+) particles \(floor sheet of (\d+) frozen.*?; (\d+) floor particles of the sheet plough on", report)
if m:
    sheet, floor, ploughs = (int(x) for x in m.groups())
    print()
    print(f"groups: piston sheet (ploughs included) graindem {sheet + ploughs}, LIGGGHTS {groups.get('pistons')}; "
          f"frozen floor z <= 2 mm (ploughs included) graindem {floor + ploughs}, LIGGGHTS {groups.get('floorFreeze')}; "
          f"ploughs graindem {ploughs}, LIGGGHTS {groups.get('ploughs')}")

# per-bin arrivals, delta_m and v_m
def bin_key(r):  # y_m (Y_m in older analyses), z_m
    return (r.get("y_m", r.get("Y_m")), r["z_m"])
arr = {k: {bin_key(r): r for r in rows(f"{d}/analysis/arrivals.csv")} for k, d in side.items()}
keys = sorted(set(arr["graindem"]) & set(arr["LIGGGHTS"]), key=lambda k: (float(k[1]), float(k[0])))
only = {k: len(set(arr[k]) - set(arr["LIGGGHTS" if k == "graindem" else "graindem"])) for k in side}
both, one, none = [], Counter(), 0
for key in keys:
    a, b = num(arr["graindem"][key]["arrival_s"]), num(arr["LIGGGHTS"][key]["arrival_s"])
    if math.isnan(a) and math.isnan(b): none += 1
    elif math.isnan(a): one["LIGGGHTS only"] += 1
    elif math.isnan(b): one["graindem only"] += 1
    else: both.append((key, round((b - a) / sample)))
print()
print(f"per-bin arrivals: {len(keys)} bins on both grids (graindem's alone {only['graindem']}, LIGGGHTS' alone "
      f"{only['LIGGGHTS']}); an arrival on both sides in {len(both)}, on neither in {none}, "
      f"graindem's only in {one['graindem only']}, LIGGGHTS' only in {one['LIGGGHTS only']}")
def agreement(selected, label):
    if not selected:
        print(f"  {label}: no bin with an arrival on both sides"); return
    hist = Counter(d for _, d in selected)
    equal = hist.get(0, 0)
    print(f"  {label}: equal in {equal} of {len(selected)} bins ({100 * equal / len(selected):.2f} %), "
          f"within one sample in {100 * sum(hist.get(i, 0) for i in (-1, 0, 1)) / len(selected):.2f} %")
    print("    LIGGGHTS - graindem [samples]: " +
          ", ".join(f"{d:+d}: {n}" for d, n in sorted(hist.items())))
agreement(both, "all bins")
above = [(k, d) for k, d in both if float(k[1]) > 0.005]
agreement(above, "above the floor row (bin centre z > 5 mm)")

def region_stats(m):
    out = {}
    for k in side:
        vals = [num(arr[k][key][m]) for key in keys if float(key[1]) > 0.005]
        vals = [v for v in vals if not math.isnan(v)]
        out[k] = (sum(vals) / len(vals) if vals else math.nan, len(vals))
    return out
print()
print("per bin, above the floor row (mean of the arrivals.csv values, every bin with one):")
for label, m, scale in [("delta_m [um]", "delta_m_m", 1e6), ("v_m [mm/s]", "v_m_m_s", 1e3), ("delta0 [um]", "delta0_m", 1e6)]:
    s = region_stats(m)
    pair = []
    for key in keys:
        if float(key[1]) <= 0.005: continue
        a, b = num(arr["graindem"][key][m]), num(arr["LIGGGHTS"][key][m])
        if not (math.isnan(a) or math.isnan(b)): pair.append(abs(b - a) / max(abs(a), 1e-300))
    pair.sort()
    med = pair[len(pair) // 2] if pair else math.nan
    print(f"  {label:14s} graindem {fmt(s['graindem'][0] * scale, 5):>10s} ({s['graindem'][1]} bins)   "
          f"LIGGGHTS {fmt(s['LIGGGHTS'][0] * scale, 5):>10s} ({s['LIGGGHTS'][1]} bins)   "
          f"median per-bin |difference| {fmt(100 * med, 3)} %")
print()
for k in side:
    rate = particles * (steps + settle_steps + 1) / wall[k] / 1e6 if wall[k] > 0 else math.nan
    print(f"wall time, {k:8s}: {wall[k]:8.1f} s for the run ({fmt(rate, 3)} million particle-steps/s), "
          f"{awall[k]:.1f} s for its analysis")
EOF
cat "$out/comparison.txt"
