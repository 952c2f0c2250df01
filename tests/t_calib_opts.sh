#!/bin/sh
# t_calib_opts.sh - the options of `tank calib apply`, `check`, `history`,
# `list` and `show`, each as it is read: which sub-command takes which
# option, the message and exit status of a value refused, of --run with
# --session, of an argument too many, and that an option taken reaches
# what it sets (apply's --dir, --channel, --max-age-days and --db).
#
# The expected texts are what they printed at 512de47, before their option
# reading became one (cmd_calib.c): a malformed value is exit 2 with one
# line naming the sub-command and the option; --run with --session and a
# missing option or argument add the usage; an option the sub-command does
# not take is getopt's line ("check: unrecognized option '--calib'") with
# the usage; --help is the usage on stdout, exit 0.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib_opts.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1

$tank calib --help >"$tmp/usage" || fail "tank calib --help"
grep -q '^usage: tank calib fit' "$tmp/usage" || fail "tank calib --help: $(head -1 "$tmp/usage")"

# want RC FIRST USAGE ARGS...: tank calib ARGS exits RC, its stderr is the
# line FIRST (none when empty) followed by the usage when USAGE is 1, and
# its stdout is empty
want() {
	rc=$1 first=$2 usage=$3
	shift 3
	$tank calib "$@" >"$tmp/out" 2>"$tmp/err"
	got=$?
	[ "$got" = "$rc" ] || fail "calib $*: exit $got, want $rc: $(head -1 "$tmp/err")"
	[ -s "$tmp/out" ] && fail "calib $*: printed on stdout: $(head -1 "$tmp/out")"
	: >"$tmp/want"
	[ -n "$first" ] && printf '%s\n' "$first" >>"$tmp/want"
	[ "$usage" = 1 ] && cat "$tmp/usage" >>"$tmp/want"
	cmp -s "$tmp/err" "$tmp/want" || fail "calib $*: stderr:
$(diff "$tmp/want" "$tmp/err")"
}

for c in apply check history; do
	$tank calib $c --help >"$tmp/out" 2>"$tmp/err" || fail "calib $c --help: exit $?"
	cmp -s "$tmp/out" "$tmp/usage" || fail "calib $c --help: not the usage"
	[ -s "$tmp/err" ] && fail "calib $c --help: stderr: $(cat "$tmp/err")"
	want 2 "tank calib $c: --run and --session together: give one (a run, or every run of a session)" 1 \
	    $c --run 1 --session 2
	want 2 "tank calib $c: --run: expected a whole number >= 1, got '0'" 0 $c --run 0
	want 2 "tank calib $c: --session: expected a whole number >= 1, got 'x'" 0 $c --session x
	want 2 "$c: unrecognized option '--bogus'" 1 $c --bogus
done

# apply: --calib is needed, and an id no record can have is the option's
want 2 "tank calib apply: needs --run or --session, and --calib" 1 apply --run 1
want 2 "tank calib apply: needs --run or --session, and --calib" 1 apply --run 1 --calib x extra
want 2 "tank calib apply: --max-age-days: expected days >= 0 (0: no check), got '-1'" 0 \
    apply --run 1 --calib x --max-age-days -1
want 2 "tank calib apply: --calib: 'a b' is not a calibration id (letters, digits, '.', '_', '-', not beginning with '.'; at most 63)" 0 \
    apply --run 1 --calib 'a b'
want 1 "tank calib apply: $tmp/none/x.cal: cannot open: No such file or directory" 0 \
    apply --run 1 --calib x --dir "$tmp/none"
# check takes --max-age-days but not apply's own options; history neither
want 2 "tank calib check: --max-age-days: expected days >= 0 (0: no check), got 'x'" 0 \
    check --max-age-days x
for o in calib channel dir; do
	want 2 "check: unrecognized option '--$o'" 1 check --$o x
	want 2 "history: unrecognized option '--$o'" 1 history --$o x
done
want 2 "history: unrecognized option '--max-age-days'" 1 history --max-age-days 1
want 2 "" 1 check extra
want 2 "" 1 history extra
want 1 "tank calib check: $tmp/none.db: cannot open database: No such file or directory" 0 \
    check --db "$tmp/none.db" --run 3 --max-age-days 2
want 1 "tank calib history: $tmp/none.db: cannot open database: No such file or directory" 0 \
    history --db "$tmp/none.db" --session 2

# list and show: --dir alone
for c in list show; do
	$tank calib $c --help >"$tmp/out" 2>"$tmp/err" || fail "calib $c --help: exit $?"
	cmp -s "$tmp/out" "$tmp/usage" || fail "calib $c --help: not the usage"
	[ -s "$tmp/err" ] && fail "calib $c --help: stderr: $(cat "$tmp/err")"
	want 2 "$c: unrecognized option '--bogus'" 1 $c --bogus
	for o in run session db calib channel max-age-days; do
		want 2 "$c: unrecognized option '--$o'" 1 $c x --$o 1
	done
done
want 2 "" 1 list extra
want 2 "" 1 show
want 2 "" 1 show a b
want 2 "tank calib show: ID: 'a b' is not a calibration id (letters, digits, '.', '_', '-', not beginning with '.'; at most 63)" 0 \
    show 'a b'
want 1 "tank calib list: $tmp/none: No such file or directory" 0 list --dir "$tmp/none"
want 1 "tank calib show: $tmp/none/x.cal: cannot open: No such file or directory" 0 \
    show x --dir "$tmp/none"

# What apply's options set reaches the apply: --dir finds the record,
# --channel names the channel, --max-age-days the warnings (tests/data/
# session.db's runs are 1.1 days after the records' date), --db the file.
mkdir "$tmp/cal" && cp calib/*.cal "$tmp/cal/" || fail "copy of calib/*.cal"
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n-b \
    --out "$tmp/cal/lc50n-b-2026-12-12.cal" >/dev/null || fail "fit of lc50n-b"
cp tests/data/session.db "$tmp/s.db" && chmod u+w "$tmp/s.db" || fail "copy of tests/data/session.db"
want 1 "tank calib apply: $tmp/s.db: channel: run 2 has no channel 'nosuch'" 0 \
    apply --db "$tmp/s.db" --run 2 --calib lc50n-b-2026-12-12 --dir "$tmp/cal" --channel nosuch
$tank calib apply --db "$tmp/s.db" --run 2 --calib lc50n-b-2026-12-12 --dir "$tmp/cal" \
    --channel drag --max-age-days 0.5 >"$tmp/out" 2>"$tmp/err" || fail "apply: $(cat "$tmp/err")"
grep -q '^run 2 channel drag: calibration lc50n-2026-12-12 -> lc50n-b-2026-12-12$' "$tmp/out" ||
	fail "apply --channel drag said: $(cat "$tmp/out")"
grep -q '^tank calib apply: warning: run 2 channel drag: .* more than 0.5 days' "$tmp/err" ||
	fail "apply --max-age-days 0.5 warned: $(cat "$tmp/err")"
cp tests/data/session.db "$tmp/s.db" && chmod u+w "$tmp/s.db" || fail "copy of tests/data/session.db"
$tank calib apply --db "$tmp/s.db" --run 2 --calib lc50n-b-2026-12-12 --dir "$tmp/cal" \
    --channel drag --max-age-days 0 >"$tmp/out" 2>"$tmp/err" || fail "apply: $(cat "$tmp/err")"
[ -s "$tmp/err" ] && fail "apply --max-age-days 0 (no check) warned: $(cat "$tmp/err")"
# history and check read --db and --run
$tank calib history --db "$tmp/s.db" --run 2 >"$tmp/out" 2>"$tmp/err" || fail "history: $(cat "$tmp/err")"
[ "$(grep -c ' 2 .*drag .*lc50n-2026-12-12 .*lc50n-b-2026-12-12$' "$tmp/out")" = 1 ] ||
	fail "history --run 2: $(cat "$tmp/out")"
$tank calib check --db "$tmp/s.db" --run 2 --max-age-days 0 >"$tmp/out" 2>"$tmp/err" ||
	fail "check: $(cat "$tmp/err")"
tail -1 "$tmp/out" | grep -qx '1 run, 3 calibrated channels checked, 0 warnings' ||
	fail "check --run 2 --max-age-days 0: $(tail -1 "$tmp/out")"
exit 0
