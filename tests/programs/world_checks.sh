#!/usr/bin/env bash
# The material and the world as options, end to end on tiny beds:
#   world_checks.sh PREPARE SHOCK ANALYZE CONFIG_DIR WORKDIR
# - examples/configs/paper.toml holds prepare's defaults (the same effective
#   options written with and without it);
# - each shipped config (paper, earth, polydisperse, simulant) prepares a bed
#   whose report gives that material, and shock on the bed restores it from
#   the bed and says so;
# - a bed under Earth gravity with E = 2e7 Pa: shock's theory uses that
#   material (analyze on the record gives the same c0), and analyze with
#   --youngs-modulus 5e6 gives c0 half as large (c0 ~ sqrt(E) at a given
#   delta0), naming the option it applied over the record's material;
# - the Coulomb limit (--coulomb) is recorded by the bed, restored by shock
#   and overridden on its command line, and the two limits differ;
# - a time step above the guard's limit for the material given is refused,
#   naming --dt and the limit.
set -u
prepare="$1"; shock="$2"; analyze="$3"; configs="$4"; work="$5"
mkdir -p "$work"; cd "$work" || exit 1
failed=0
fail() { echo "FAIL: $*"; failed=1; }
tiny=(--length 0.06 --height 0.015 --dt 4e-6 --settle-limit 0.02 --no-plot --threads 1)

# paper.toml is the default
"$prepare" --config "$configs/paper.toml" "${tiny[@]}" --out paper_cfg --write-config with.toml > /dev/null 2>&1 ||
  fail "prepare --config paper.toml failed"
"$prepare" "${tiny[@]}" --out paper_cfg --write-config without.toml > /dev/null 2>&1 || fail "prepare failed"
# (as numbers: the file's 5e6 is the default's 5e+06; gravity-direction has
# no written default, [0, 0, -1])
python3 - with.toml without.toml > paper.diff <<'PY' || fail "paper.toml differs from prepare's defaults: $(head -6 paper.diff)"
import sys
def read(path):
    d = {"gravity-direction": "[0, 0, -1]"}
    for line in open(path):
        line = line.split("#")[0].strip()
        if "=" in line:
            k, v = line.split("=", 1)
            d[k.strip()] = v.strip()
    d.pop("config", None)
    return d
def value(v):
    v = v.strip('"')
    if v.startswith("["):
        return [float(x) for x in v.strip("[]").split(",")]
    try:
        return float(v)
    except ValueError:
        return v
a, b = read(sys.argv[1]), read(sys.argv[2])
bad = [k for k in sorted(set(a) | set(b)) if value(a.get(k, "?")) != value(b.get(k, "?"))]
for k in bad:
    print(k, "paper.toml:", a.get(k), "default:", b.get(k))
sys.exit(1 if bad else 0)
PY

# each config's material, in the bed's report and restored by shock
declare -A material=(
  [paper]="R = 1.25 mm, rho = 2500 kg/m\^3, E = 5e\+06 Pa, nu = 0.2, e = 0.5, mu = 1, mu_r = 0.8, eta_r = 2, k_c = 1000 J/m\^3; gravity 1.625 m/s\^2"
  [earth]="R = 1.25 mm, rho = 2500 kg/m\^3, E = 5e\+06 Pa.*gravity 9.81 m/s\^2"
  [polydisperse]="discrete radii 1 mm \(1 by mass\), 1.25 mm \(1 by mass\), 1.5 mm \(1 by mass\)"
  [simulant]="R = 1 mm, rho = 2900 kg/m\^3, E = 2e\+07 Pa, nu = 0.25, e = 0.3, mu = 0.7, mu_r = 0.3, eta_r = 0.3, k_c = 300 J/m\^3"
)
for c in paper earth polydisperse simulant; do
  "$prepare" --config "$configs/$c.toml" "${tiny[@]}" --out "bed_$c" > "bed_$c.txt" 2>&1 || fail "prepare --config $c.toml failed: $(tail -2 "bed_$c.txt")"
  grep -Eq "^material and world \(.*\): grains ${material[$c]}" "bed_$c.txt" ||
    fail "$c: the bed's report gives $(grep '^material' "bed_$c.txt")"
  "$shock" --bed "bed_$c/bed.gdck" --dt 4e-6 --speed 1 --duration 0.004 --no-plot --threads 1 --out "shock_$c" \
    > "shock_$c.txt" 2>&1 || fail "shock on the $c bed failed: $(tail -2 "shock_$c.txt")"
  grep -Eq "^  material and world \(from bed_$c/bed.gdck\): grains ${material[$c]}" "shock_$c.txt" ||
    fail "$c: shock's report gives $(grep 'material' "shock_$c.txt")"
  [ -s "shock_$c/run.toml" ] && head -1 "shock_$c/run.toml" | grep -q '^# shock (graindem' || fail "$c: shock wrote no run.toml"
done
# the polydisperse bed holds three radii
awk 'NR > 9 { r[$3] = 1 } END { exit length(r) == 3 ? 0 : 1 }' bed_polydisperse/bed.dump ||
  fail "the polydisperse bed does not hold three radii"

# a non-paper material end to end: the theory follows it
"$prepare" --config "$configs/earth.toml" --youngs-modulus 2e7 "${tiny[@]}" --out bed_stiff > bed_stiff.txt 2>&1 ||
  fail "prepare with Earth gravity and E = 2e7 failed"
"$shock" --bed bed_stiff/bed.gdck --dt 4e-6 --speed 1 --duration 0.004 --no-plot --threads 1 --out shock_stiff \
  > shock_stiff.txt 2>&1 || fail "shock on the stiff bed failed"
grep -Eq "E = 2e\+07 Pa.*gravity 9.81 m/s\^2" shock_stiff.txt || fail "shock's report: $(grep material shock_stiff.txt)"
"$analyze" --record shock_stiff/sensors.gdsn --out analyze_stiff --no-plot > analyze_stiff.txt 2>&1 || fail "analyze failed"
"$analyze" --record shock_stiff/sensors.gdsn --out analyze_soft --youngs-modulus 5e6 --no-plot > analyze_soft.txt 2>&1 ||
  fail "analyze --youngs-modulus 5e6 failed"
grep -q "material and world (from the record, with --youngs-modulus as given): .*E = 5e+06 Pa" analyze_soft.txt ||
  fail "analyze does not name the option over the record's material: $(grep material analyze_soft.txt)"
c0() { sed -n 's/.*c0(delta0) = \([0-9.]*\) m\/s.*/\1/p' "$1"; }
shock_c0=$(c0 shock_stiff.txt); stiff_c0=$(c0 analyze_stiff.txt); soft_c0=$(c0 analyze_soft.txt)
[ -n "$shock_c0" ] && [ "$shock_c0" = "$stiff_c0" ] || fail "c0: shock $shock_c0 m/s, analyze of its record $stiff_c0 m/s"
awk -v a="$stiff_c0" -v b="$soft_c0" 'BEGIN { r = a / b; exit (r > 1.995 && r < 2.005) ? 0 : 1 }' ||
  fail "c0 at E = 2e7 Pa ($stiff_c0 m/s) is not twice that at 5e6 Pa ($soft_c0 m/s)"

# the Coulomb limit: the bed records it, shock restores it, --coulomb overrides
# it, and the two limits make different runs
"$prepare" --coulomb total_force "${tiny[@]}" --out bed_total > bed_total.txt 2>&1 || fail "prepare --coulomb total_force failed"
grep -q "^Coulomb limit: .*(total_force" bed_total.txt || fail "the bed's report: $(grep Coulomb bed_total.txt)"
"$shock" --bed bed_total/bed.gdck --dt 4e-6 --speed 1 --duration 0.004 --no-plot --threads 1 --out shock_total \
  > shock_total.txt 2>&1 || fail "shock on the total_force bed failed"
grep -q "^  Coulomb limit: .*(total_force" shock_total.txt || fail "shock did not restore the bed's limit: $(grep Coulomb shock_total.txt)"
"$shock" --bed bed_total/bed.gdck --dt 4e-6 --speed 1 --duration 0.004 --no-plot --threads 1 --out shock_spring \
  --coulomb liggghts > shock_spring.txt 2>&1 || fail "shock --coulomb liggghts failed"
grep -q "^  Coulomb limit: .*(liggghts" shock_spring.txt || fail "--coulomb liggghts: $(grep Coulomb shock_spring.txt)"
cmp -s shock_total/final.gdck shock_spring/final.gdck && fail "the two Coulomb limits gave the same run"

# the time-step guard on the material given
"$prepare" --config "$configs/simulant.toml" --length 0.06 --height 0.015 --dt 2e-5 --no-plot --out bed_dt > bed_dt.txt 2>&1
rc=$?
[ $rc -ne 0 ] || fail "a time step of 2e-5 s for the simulant (E = 2e7 Pa, R = 1 mm) was not refused"
grep -q -- "--dt 2e-05 s exceeds 0.2 of the Rayleigh time" bed_dt.txt || fail "the refusal: $(tail -2 bed_dt.txt)"

[ $failed -eq 0 ] && echo "material and world options: all checks passed"
exit $failed
