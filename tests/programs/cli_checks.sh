#!/usr/bin/env bash
# The command line every graindem program shares (examples/common/command_line.hpp),
# checked on one program:
#   cli_checks.sh PROGRAM WORKDIR BAD_OPTION BAD_VALUE OVERRIDE_OPTION OVERRIDE_VALUE [RUN_ARGS...]
# --help exits 0 with the usage on stdout; --version names graindem and the
# commit; an unknown option and BAD_OPTION BAD_VALUE are refused with exit
# status 2, naming the option (the unknown one given with RUN_ARGS, so that
# nothing required is missing); with RUN_ARGS (a short run) the options written
# by --write-config read back by --config give the same file, and an option
# on the command line overrides the file's. A --config file with a misspelt or
# doubled key, a value of the wrong kind or a syntax error is refused, naming
# the file, the line and the key.
set -u
prog="$1"; work="$2"; bad_opt="$3"; bad_val="$4"; ovr_opt="$5"; ovr_val="$6"; shift 6
name="$(basename "$prog")"
mkdir -p "$work"; cd "$work" || exit 1
failed=0
fail() { echo "FAIL: $*"; failed=1; }

"$prog" --help > help.txt 2> help.err; rc=$?
[ $rc -eq 0 ] || fail "--help exits $rc"
grep -q "^Usage: $name " help.txt || fail "--help prints no usage on stdout"

"$prog" --version > version.txt; rc=$?
[ $rc -eq 0 ] || fail "--version exits $rc"
grep -Eq "^$name \(graindem [0-9]+\.[0-9]+\.[0-9]+, commit [^)]+\)$" version.txt || fail "--version prints '$(cat version.txt)'"

"$prog" "$@" --no-such-option > /dev/null 2> unknown.err; rc=$?
[ $rc -eq 2 ] || fail "an unknown option exits $rc"
grep -q -- "--no-such-option" unknown.err || fail "an unknown option is not named: $(cat unknown.err)"

# (alone: a refused value is reported before a missing required option)
"$prog" "$bad_opt" "$bad_val" > /dev/null 2> bad.err; rc=$?
[ $rc -eq 2 ] || fail "$bad_opt $bad_val exits $rc"
grep -q -- "$bad_opt" bad.err || fail "$bad_opt $bad_val is refused without naming it: $(cat bad.err)"

if [ $# -gt 0 ]; then
  "$prog" "$@" --write-config a.toml > run_a.txt 2>&1 || fail "the run with --write-config failed: $(tail -3 run_a.txt)"
  "$prog" --config a.toml --write-config b.toml > run_b.txt 2>&1 || fail "the run from a.toml failed: $(tail -3 run_b.txt)"
  cmp -s a.toml b.toml || fail "--config a.toml --write-config b.toml: the files differ: $(diff a.toml b.toml | head -5)"
  "$prog" --config a.toml "$ovr_opt" "$ovr_val" --write-config c.toml > run_c.txt 2>&1 || fail "the run with an override failed"
  key="${ovr_opt#--}"
  grep -Eq "^$key=\"?$ovr_val\"?$" c.toml || fail "$ovr_opt $ovr_val on the command line did not override the file: $(grep "^$key=" c.toml)"
fi
# A --config file that would mislead is refused with exit status 2, naming
# the file, the line and the key: a misspelt key (with the nearest option), a
# key given twice, an unterminated string, a line without `=`, text for a
# number, a word for a flag.
config_refused() {  # FILE-CONTENT EXPECTED-TEXT WHAT
  printf '%s\n' "$1" > bad.toml
  "$prog" --config bad.toml > /dev/null 2> config.err; rc=$?
  [ $rc -eq 2 ] || fail "$3: --config exits $rc"
  grep -qF -- "$2" config.err || fail "$3: the message does not say '$2': $(cat config.err)"
}
key="${ovr_opt#--}"
config_refused "$(printf '# a run\n%sx = %s' "$key" "$ovr_val")" "bad.toml:2: '${key}x' is not an option of $name; did you mean '$key'?" "a misspelt key"
config_refused "$(printf '%s = %s\n%s = %s' "$key" "$ovr_val" "$key" "$ovr_val")" "bad.toml:2: '$key' is given twice (first on line 1)" "a duplicate key"
config_refused "$key = \"$ovr_val" "bad.toml:1: the string of '$key' is not closed" "an unterminated string"
config_refused "$key $ovr_val" "bad.toml:1: '$key $ovr_val' is not \`key = value\`" "a line without ="
config_refused "$(printf '[section]\n%s = %s' "$key" "$ovr_val")" "bad.toml:1: '[section]': sections are not options of $name" "a section"
if grep -q -- "--threads" help.txt; then
  config_refused 'threads = "two"' "bad.toml:1: 'threads' takes a number, unquoted, not '\"two\"'" "text for a number"
  config_refused 'threads = 1.5' "bad.toml:1: 'threads' takes a whole number >= 0" "a fraction for a count"
fi
if grep -q -- "--no-plot" help.txt; then
  config_refused 'no-plot = yes' "bad.toml:1: 'no-plot' takes true or false, not 'yes'" "a word for a flag"
fi

[ $failed -eq 0 ] && echo "command line of $name: all checks passed"
exit $failed
