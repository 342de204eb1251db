#!/usr/bin/env bash
# LAMMPS' granular models chosen at run time in the channel programs, end to
# end on a tiny bed:
#   lammps_models.sh PREPARE SHOCK SMOKE_BED WORKDIR
# - prepare --pair-granular pours and settles a bed with LAMMPS' JKR +
#   mindlin + sds + marshall stack; its report names the models;
# - shock on that bed goes on with the models the bed recorded (its report
#   says so) and reaches the end of its run;
# - the bed's options file (run.toml, read back by --config) holds the words;
# - a different --pair-granular on that bed, LAMMPS' words on a bed of the
#   paper's stack, --torsion-torque with LAMMPS' models and a wall style in
#   the grains' words are each refused with the reason.
set -u
prepare="$1"; shock="$2"; smoke="$3"; work="$4"
mkdir -p "$work"; cd "$work" || exit 1
failed=0
fail() { echo "FAIL: $*"; failed=1; }
words="jkr 5e6 0.5 0.2 1e-3 damping tsuji tangential mindlin NULL 1.0 1.0 rolling sds 100 1e-3 0.8 twisting marshall"
tiny=(--length 0.05 --height 0.01 --dt 4e-6 --settle-limit 0.02 --no-plot --threads 1 --quiet)

"$prepare" "${tiny[@]}" --out bed --pair-granular "$words" > prepare.log 2>&1 || fail "prepare with LAMMPS' models failed: $(tail -3 prepare.log)"
grep -q "contact model: LAMMPS pair_style granular: pair_coeff \* \* $words" bed/report.txt ||
  fail "the bed's report does not name the models: $(grep 'contact model' bed/report.txt)"

"$shock" --bed bed/bed.gdck --dt 4e-6 --speed 1 --duration 0.005 --out shock --no-plot --threads 1 > shock.log 2>&1 ||
  fail "shock on the LAMMPS bed failed: $(tail -3 shock.log)"
grep -q "contact model: LAMMPS pair_style granular: pair_coeff \* \* $words" shock/report.txt ||
  fail "shock did not go on with the bed's models: $(grep 'contact model' shock/report.txt)"
[ -s shock/summary.csv ] || fail "shock wrote no summary"

# the options as a config file (--config reads run.toml back) hold the words
grep -qF "pair-granular=\"$words\"" bed/run.toml || fail "the bed's run.toml lacks --pair-granular: $(grep granular bed/run.toml)"

refused() {  # expected-words command...
  local expect="$1"; shift
  local out; out="$("$@" 2>&1)" && fail "accepted: $*"
  grep -qF -- "$expect" <<< "$out" || fail "'$*' did not say '$expect': $(tail -2 <<< "$out")"
}
refused "differs from the models bed/bed.gdck was made with (pair_coeff * * $words)" \
  "$shock" --bed bed/bed.gdck --dt 4e-6 --speed 1 --duration 0.002 --out x1 --no-plot \
  --pair-granular "hertz/material 5e6 0.5 0.2 tangential mindlin NULL 1.0 1.0"
refused "made with (the paper's stack)" \
  "$shock" --bed "$smoke" --dt 4e-6 --speed 1 --duration 0.002 --out x2 --no-plot --pair-granular "$words"
refused "--torsion-torque is the paper's stack's" \
  "$prepare" "${tiny[@]}" --out x3 --pair-granular "$words" --torsion-torque
refused "'zplane' is a wall style" "$prepare" "${tiny[@]}" --out x4 --pair-granular "$words zplane 0 NULL"
refused "unknown tangential model 'mindlinn'" \
  "$prepare" "${tiny[@]}" --out x5 --pair-granular "hertz/material 5e6 0.5 0.2 tangential mindlinn NULL 1 1"

[ "$failed" = 0 ] && echo "LAMMPS models in the channel programs: all checks passed"
exit "$failed"
