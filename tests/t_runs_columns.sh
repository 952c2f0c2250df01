#!/bin/sh
# t_runs_columns.sh - `tank runs` keeps its columns aligned for runs of
# hours: the scans and dur_s columns were 8 wide, so a 3 h run at 10 kHz
# (108,000,000 scans, 10800.000 s) pushed every column after it right.
#
# On a copy of tests/data/session.db (one session: zero, run, zero, run,
# 10 ms scans) with run 2 made 3 h at 10 kHz and run 4 5 h 25 min at
# 100 Hz (1,950,000 scans, 19500.000 s) with sqlite3: every row's scans and
# dur_s end in the header's column and its note starts under "note"; the
# usual session prints as before (8 wide); --csv is unchanged.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_runs_columns.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to write the session"

# aligned FILE: every row's scans and dur_s right-aligned under the header's, notes under "note"
aligned() {
	awk '
	NR == 1 { s_end = index($0, "scans") + 4; d_end = index($0, "dur_s") + 4
		n_col = index($0, "note"); next }
	{
		if (substr($0, s_end, 1) !~ /[0-9]/ || substr($0, s_end + 1, 1) != " ")
			{ print "row " NR - 1 ": scans do not end in column " s_end ": " $0; bad = 1 }
		if (substr($0, d_end, 1) !~ /[0-9]/ || substr($0, d_end + 1, 2) != "  ")
			{ print "row " NR - 1 ": dur_s does not end in column " d_end ": " $0; bad = 1 }
		if (n_col != d_end + 3 || substr($0, n_col - 1, 1) != " " ||
		    (length($0) >= n_col && substr($0, n_col, 1) == " "))
			{ print "row " NR - 1 ": note not in column " n_col ": " $0; bad = 1 }
	}
	END { exit bad }' "$1"
}

db=$tmp/s.db
cp tests/data/session.db "$db" && chmod u+w "$db" || fail "copy of tests/data/session.db"
$tank runs --db "$db" >"$tmp/short" || fail "tank runs on the usual session"
aligned "$tmp/short" || fail "the usual session is not aligned: $(cat "$tmp/short")"
# the usual session as before: scans and dur_s 8 wide
grep -q '^    2    1    2 run     1.500    1.500 ok               975    9.750  first run, calm water$' \
    "$tmp/short" || fail "the usual rows changed: $(cat "$tmp/short")"
$tank runs --db "$db" --csv >"$tmp/csv_before" || fail "tank runs --csv"

sqlite3 "$db" "UPDATE runs SET scan_count = 108000000, scan_period_ns = 100000 WHERE id = 2;
    UPDATE runs SET scan_count = 1950000 WHERE id = 4" || fail "sqlite3 could not lengthen the runs"
$tank runs --db "$db" >"$tmp/long" || fail "tank runs on the long runs"
grep -q ' 108000000 10800.000  first run, calm water$' "$tmp/long" ||
	fail "run 2 (3 h at 10 kHz) not shown: $(cat "$tmp/long")"
grep -q ' 1950000 19500.000  second run$' "$tmp/long" ||
	fail "run 4 (19500 s) not shown: $(cat "$tmp/long")"
aligned "$tmp/long" >"$tmp/why" || fail "long runs are not aligned: $(cat "$tmp/why"; cat "$tmp/long")"

# --csv: the same fields as before but for the two changed runs' scans, duration and period
$tank runs --db "$db" --csv >"$tmp/csv_after" || fail "tank runs --csv on the long runs"
head -1 "$tmp/csv_before" >"$tmp/h1"; head -1 "$tmp/csv_after" >"$tmp/h2"
cmp -s "$tmp/h1" "$tmp/h2" || fail "--csv header changed"
grep -q '^2,1,2,run,1.5,[0-9.]*,ok,108000000,10800,100000,' "$tmp/csv_after" ||
	fail "--csv run 2: $(grep '^2,' "$tmp/csv_after")"
grep -q '^4,1,4,run,3,[0-9.]*,ok,1950000,19500,10000000,' "$tmp/csv_after" ||
	fail "--csv run 4: $(grep '^4,' "$tmp/csv_after")"
grep -v '^[24],' "$tmp/csv_before" >"$tmp/c1"; grep -v '^[24],' "$tmp/csv_after" >"$tmp/c2"
cmp -s "$tmp/c1" "$tmp/c2" || fail "--csv rows of unchanged runs changed"
echo "ok t_runs_columns"
