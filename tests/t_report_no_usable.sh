#!/bin/sh
# t_report_no_usable.sh - a session none of whose runs can be reduced is an
# error, and the error must say why each run was left out, --quiet or not:
# the progress lines that said it are what --quiet drops, and the summary
# alone ("none with a steady window") hid a missing calibration.
#
# On a copy of tests/data/session.db (one session: zero, run 2, zero,
# run 4), sqlite3 takes the calibration off run 2's drag channel and off
# run 4's trim channel (each then reads volts, which the reduction refuses,
# README section report: "an uncalibrated channel's V ... leaves the run
# out with the channel and unit named").  tank report and tank reduce, both
# with --quiet, must exit 1 naming both runs, their channels and "no
# calibration", and tank report must write no DIR.
#
# A session without a run says what it holds: an empty one (session 2, a
# copy of session 1's row with no runs) holds nothing, where it was said
# to hold "no run but zero records"; with runs 2 and 4 made zero records,
# session 1 holds only its 4 zero records.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_report_no_usable
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to edit the session"

cli_session_copy
sqlite3 "$db" "UPDATE channels SET calib_id = NULL WHERE (run_id = 2 AND name = 'drag')
    OR (run_id = 4 AND name = 'trim'); SELECT changes();" >"$tmp/n" || fail "sqlite3"
[ "$(cat "$tmp/n")" = 2 ] || fail "expected 2 channel rows changed, got $(cat "$tmp/n")"

for cmd in report reduce; do
	case $cmd in
	report) set -- report --db "$db" --session 1 --out "$tmp/rep" --quiet ;;
	reduce) set -- reduce --db "$db" --session 1 --quiet ;;
	esac
	$tank "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 1 ] || fail "tank $cmd exited $rc, want 1: $(cat "$tmp/err")"
	grep -q "session 1 has no usable runs" "$tmp/err" || fail "tank $cmd: $(cat "$tmp/err")"
	grep -q "run 2 (id 2): channel drag: no calibration" "$tmp/err" ||
		fail "tank $cmd --quiet does not say why run 2 is out: $(cat "$tmp/err")"
	grep -q "run 4 (id 4): channel trim: no calibration" "$tmp/err" ||
		fail "tank $cmd --quiet does not say why run 4 is out: $(cat "$tmp/err")"
done
[ -e "$tmp/rep" ] && fail "tank report wrote $tmp/rep without a usable run"
# every session, here the one: its summary line in the singular ("has"),
# as the two sessions' below is in the plural
$tank reduce --db "$db" --quiet >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "tank reduce of the one session exited $rc, want 1: $(cat "$tmp/err")"
[ "$(tail -n 1 "$tmp/err")" = "tank reduce: 1 of 1 session has no usable run: 1" ] ||
	fail "tank reduce of the one session ended: $(tail -n 1 "$tmp/err")"

cols="created_utc, tank, model, operator, water_kind, water_temperature_c, scale, vehicle_ini, software_version"
sqlite3 "$db" "INSERT INTO sessions ($cols) SELECT $cols FROM sessions WHERE id = 1;
    SELECT MAX(id) FROM sessions;" >"$tmp/n" || fail "sqlite3 (session 2)"
[ "$(cat "$tmp/n")" = 2 ] || fail "expected session 2, got $(cat "$tmp/n")"
sqlite3 "$db" "UPDATE runs SET kind = 'zero' WHERE id IN (2, 4); SELECT changes();" >"$tmp/n" ||
	fail "sqlite3 (zero records)"
[ "$(cat "$tmp/n")" = 2 ] || fail "expected 2 run rows changed, got $(cat "$tmp/n")"
for s in 2 1; do
	case $s in
	2) want="session 2 has no usable runs (it holds no runs nor zero records)" ;;
	1) want="session 1 has no usable runs (it holds only 4 zero records)" ;;
	esac
	for cmd in report reduce; do
		case $cmd in
		report) set -- report --db "$db" --session $s --out "$tmp/rep" --quiet ;;
		reduce) set -- reduce --db "$db" --session $s --quiet ;;
		esac
		$tank "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
		[ $rc -eq 1 ] || fail "tank $cmd --session $s exited $rc, want 1: $(cat "$tmp/err")"
		grep -qF "$want" "$tmp/err" || fail "tank $cmd --session $s: $(cat "$tmp/err")"
	done
done
[ -e "$tmp/rep" ] && fail "tank report wrote $tmp/rep without a run"
# every session: those with no usable run are listed at the end, as the
# sessions that could not be reduced are (exit 1 was said only among the
# sessions' tables, which a file of many sessions scrolls away)
$tank reduce --db "$db" --quiet >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "tank reduce of every session exited $rc, want 1: $(cat "$tmp/err")"
[ "$(tail -n 1 "$tmp/err")" = "tank reduce: 2 of 2 sessions have no usable run: 1, 2" ] ||
	fail "tank reduce of every session ended: $(tail -n 1 "$tmp/err")"
exit 0
