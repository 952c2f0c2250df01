#!/bin/sh
# t_report_acquisition.sh - the report says how its runs were acquired:
# each run's recorded source and timing (runs.source, runs.timing), so a
# simulated session ("sim") or a replayed copy ("replay") is named as such
# in the Test conditions, not only where an operator typed it into the
# model's name.
#
# On copies of tests/data/session.db (made with the sim source: zero, run,
# zero, run, all with one timing text):
#  - report.html holds the row with "sim (TIMING)", TIMING read back from
#    the database with sqlite3 (HTML-escaped as the report escapes it);
#  - with run 4 marked 'replay' (sqlite3), both sources are listed with
#    the number of runs and zero records of each: 3 of 4 and 1 of 4;
#  - with runs 1 and 2 recorded at 50 Hz (scan_period_ns 20 ms, sqlite3)
#    and run 4 at the file's 100 Hz, the sampling rate reads "50 - 100
#    (differs between runs)", not their mean, 75 Hz, which no run had.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_report_acquisition
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to read the session"

cli_session_copy
[ "$(sqlite3 "$db" "SELECT COUNT(DISTINCT source || '|' || timing) FROM runs")" = 1 ] ||
	fail "tests/data/session.db: expected one source and timing"
[ "$(sqlite3 "$db" "SELECT source FROM runs LIMIT 1")" = sim ] || fail "expected the sim source"
timing=$(sqlite3 "$db" "SELECT timing FROM runs LIMIT 1")
[ -n "$timing" ] || fail "no timing recorded"
label='acquisition (source and timing as each run recorded them)'

$tank report --db "$db" --session 1 --out "$tmp/r1" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report: $(cat "$tmp/err")"
grep -qF "<tr><td>$label</td><td>sim ($timing)</td></tr>" "$tmp/r1/report.html" ||
	fail "report.html does not name the acquisition: $(grep -F acquisition "$tmp/r1/report.html")"
grep -qF "| $label |" "$tmp/r1/report.md" || fail "report.md has no acquisition row"

sqlite3 "$db" "UPDATE runs SET source = 'replay' WHERE id = 4" || fail "sqlite3"
$tank report --db "$db" --session 1 --out "$tmp/r2" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report (mixed): $(cat "$tmp/err")"
want="sim ($timing): 3 of the 4 runs and zero records; replay ($timing): 1 of the 4 runs and zero records"
grep -qF "<tr><td>$label</td><td>$want</td></tr>" "$tmp/r2/report.html" ||
	fail "mixed sources: $(grep -F acquisition "$tmp/r2/report.html")"

sqlite3 "$db" "UPDATE runs SET scan_period_ns = 20000000 WHERE id IN (1, 2)" || fail "sqlite3"
[ "$(sqlite3 "$db" "SELECT scan_period_ns FROM runs WHERE id = 4")" = 10000000 ] ||
	fail "run 4 is not at 100 Hz"
$tank report --db "$db" --session 1 --out "$tmp/r3" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report (two rates): $(cat "$tmp/err")"
grep -qF "<tr><td>sampling rate (Hz)</td><td>50 - 100 (differs between runs)</td></tr>" \
    "$tmp/r3/report.html" || fail "two rates: $(grep -F 'sampling rate' "$tmp/r3/report.html")"
exit 0
