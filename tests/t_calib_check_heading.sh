#!/bin/sh
# t_calib_check_heading.sh - every column `tank calib check` prints has a
# heading: the unit and status columns had none (the heading stopped at
# "max"), so a lab reading the table had to guess what "ok" or "OLD" was.
#
# On a copy of tests/data/session.db (4 runs, 3 calibrated channels each):
# the heading names 11 columns ending "unit status", every row's unit and
# status start under theirs, and a warned row (--max-age-days 0.5: the
# records are dated before the session) shows OLD there too.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib_check_heading.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1

cp tests/data/session.db "$tmp/s.db" && chmod u+w "$tmp/s.db" || fail "copy of tests/data/session.db"

# columns FILE STATUS: heading and rows (all but the summary line) agree, every status STATUS
columns() {
	awk -v want="$2" '
	NR == 1 {
		if (NF != 11 || $10 != "unit" || $11 != "status")
			{ print "heading: " NF " names, want 11 ending unit status: " $0; bad = 1 }
		u = index($0, " unit ") + 1; s = index($0, " status") + 1; next
	}
	/ runs?, .* calibrated channels? checked/ { next }
	{
		rows++
		if (substr($0, u - 1, 1) != " " || substr($0, u, 1) !~ /[^ ]/)
			{ print "row " rows ": unit not in column " u ": " $0; bad = 1 }
		if (substr($0, s - 1, 1) != " " || substr($0, s) != want)
			{ print "row " rows ": status not \"" want "\" in column " s ": " $0; bad = 1 }
		if ($(NF - 1) !~ /^(m\/s|N|deg)$/)
			{ print "row " rows ": unit \"" $(NF - 1) "\": " $0; bad = 1 }
	}
	END { if (rows != 12) { print rows " rows, want 12"; bad = 1 }; exit bad }' "$1"
}

$tank calib check --db "$tmp/s.db" --session 1 >"$tmp/out" 2>"$tmp/err" ||
	fail "calib check: $(cat "$tmp/err")"
columns "$tmp/out" ok >"$tmp/why" || fail "$(cat "$tmp/why"; cat "$tmp/out")"
$tank calib check --db "$tmp/s.db" --session 1 --max-age-days 0.5 >"$tmp/old" 2>"$tmp/err" ||
	fail "calib check --max-age-days 0.5: $(cat "$tmp/err")"
grep -q 'warning: run 1 (seq 1) channel speed' "$tmp/err" || fail "no OLD warning: $(cat "$tmp/err")"
columns "$tmp/old" OLD >"$tmp/why" || fail "$(cat "$tmp/why"; cat "$tmp/old")"
echo "ok t_calib_check_heading"
