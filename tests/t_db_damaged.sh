#!/bin/sh
# t_db_damaged.sh - a number stored as text, as a real where an integer
# belongs, out of its range or infinite (a database edited with the
# sqlite3 shell, or damaged) is refused where it is read, naming the file,
# TABLE.COLUMN and the row; it is never read as a plausible number.
#
# SQLite's column readers turn text ('abc', '') into 0 and a real into its
# truncation, and the rows were read with them: on a copy of
# tests/data/session.db (zero 1, run 2 at 1.5 m/s, zero 3, run 4), run 2's
# speed channel with range_min 'abc' was reduced at 5.7447 m/s, a session
# water temperature 'abc' reduced both runs in water at 0 C (density
# 999.8428 where 18.5 C gives 998.50315), an infinite one as if none were
# measured (the vehicle file's water), `tank runs` printed a measured
# speed '' as 0.000 and a scan count 975.5 as 975, `tank window` called a
# run of scan period 'abc' 0 s long, and a maxdata of 1e308 read as
# 4294967295 (its speed about 0: "the carriage did not move").  A run
# named as its own zero record was reduced with its whole run's scatter
# as the zero's uncertainty (U of its speed 0.2818 m/s where 0.0042),
# and one naming a zero record not stored with none.  A table dropped or
# a column renamed is said as the file is opened.  Each
# damage is made here on a fresh copy; the undamaged copy passes every
# command first, so the refusals are the damage's.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_db_damaged
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to damage the copy"

# damage SQL: $db, a fresh copy of the session with SQL applied to it (one row changed)
damage() {
	cli_session_copy
	sqlite3 "$db" "$1; SELECT changes();" >"$tmp/n" || fail "sqlite3: $1"
	[ "$(cat "$tmp/n")" = 1 ] || fail "$1: expected 1 row changed, got $(cat "$tmp/n")"
}

# refused WANT tank ARGS...: tank exits 1 and its stderr's first line is WANT
refused() {
	want=$1
	shift
	$tank "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 1 ] || fail "tank $* exited $rc, want 1: $(cat "$tmp/err")"
	[ "$(head -n 1 "$tmp/err")" = "$want" ] ||
		fail "tank $*: said '$(head -n 1 "$tmp/err")', want '$want'"
}

said="(the database was edited or is damaged)"

cli_session_copy
for args in "runs" "runs --csv" "export --run 2 --csv" "reduce --quiet" \
    "window --run 2 --from 2 --to 5" "calib check"; do
	# shellcheck disable=SC2086 # $args is the command's words
	$tank $args --db "$db" >"$tmp/out" 2>"$tmp/err" || fail "tank $args of the undamaged copy: $(cat "$tmp/err")"
done

damage "UPDATE channels SET range_min = 'abc' WHERE run_id = 2 AND idx = 0"
refused "tank export: $db: channels.range_min of run id 2 channel 0: 'abc' is not a number $said" \
    export --run 2 --csv --db "$db"
# the reduction leaves run 2 out (README section report: a run that cannot be
# reduced is said with its reason) and stores nothing for it
$tank reduce --db "$db" --quiet >"$tmp/out" 2>"$tmp/err" || fail "tank reduce: $(cat "$tmp/err")"
grep -q "^   2      2 left out: channels.range_min of run id 2 channel 0: 'abc' is not a number" \
    "$tmp/out" || fail "tank reduce did not leave run 2 out: $(cat "$tmp/out")"
[ "$(sqlite3 "$db" "SELECT count(*) FROM run_results WHERE run_id = 2")" = 0 ] ||
	fail "tank reduce stored results for run 2: $(sqlite3 "$db" "SELECT speed_mps FROM run_results WHERE run_id = 2")"

damage "UPDATE sessions SET water_temperature_c = 'abc' WHERE id = 1"
refused "tank reduce: $db: sessions.water_temperature_c of session 1: 'abc' is not a number $said" \
    reduce --db "$db" --quiet
[ "$(sqlite3 "$db" "SELECT count(*) FROM run_results")" = 0 ] || fail "tank reduce stored results"

damage "UPDATE sessions SET water_temperature_c = 1e999 WHERE id = 1"
refused "tank report: $db: sessions.water_temperature_c of session 1: inf is not a finite number $said" \
    report --db "$db" --out "$tmp/rep" --quiet
[ -e "$tmp/rep" ] && fail "tank report wrote $tmp/rep from an infinite water temperature"

damage "UPDATE runs SET measured_speed_mps = '' WHERE id = 2"
refused "tank runs: $db: runs.measured_speed_mps of run id 2: '' is not a number $said" runs --db "$db"

damage "UPDATE runs SET scan_count = 975.5 WHERE id = 2"
refused "tank runs: $db: runs.scan_count of run id 2: 975.5 is not an integer $said" runs --csv --db "$db"

# the count's cap is where count x period, the run's end in ns, leaves 64
# bits, at the run's own period: at 1 MHz (1000 ns) 1e10 scans (2.8 hours)
# are a recording, INT64_MAX / 1000 + 1 scans are not
damage "UPDATE runs SET scan_period_ns = 1000, scan_count = 10000000000 WHERE id = 2"
$tank runs --csv --db "$db" >"$tmp/out" 2>"$tmp/err" || fail "tank runs of 1e10 scans at 1 MHz: $(cat "$tmp/err")"
grep -q ',10000000000,' "$tmp/out" || fail "tank runs did not list 1e10 scans: $(cat "$tmp/out")"
damage "UPDATE runs SET scan_period_ns = 1000, scan_count = 9223372036854776 WHERE id = 2"
refused "tank runs: $db: runs.scan_count of run id 2: 9223372036854776 is outside 0..9223372036854775 $said" \
    runs --csv --db "$db"

# a kind or status past the schema's CHECKs (a file edited with them off):
# 'weird' was taken for a closed run and reduced
damage "PRAGMA ignore_check_constraints = ON; UPDATE runs SET status = 'weird' WHERE id = 2"
refused "tank reduce: session 1 not reduced: $db: runs.status of run id 2: 'weird' is not a run's status (open, ok, aborted, interrupted, overrun, disk_full) $said" \
    reduce --db "$db" --quiet
[ "$(sqlite3 "$db" "SELECT count(*) FROM run_results")" = 0 ] || fail "tank reduce stored results"
damage "PRAGMA ignore_check_constraints = ON; UPDATE runs SET kind = 'zro' WHERE id = 1"
refused "tank runs: $db: runs.kind of run id 1: 'zro' is not 'run' or 'zero' $said" runs --db "$db"

damage "UPDATE runs SET scan_period_ns = 'abc' WHERE id = 2"
refused "tank window: $db: runs.scan_period_ns of run id 2: 'abc' is not an integer $said" \
    window --run 2 --from 2 --to 5 --db "$db"
[ "$(sqlite3 "$db" "SELECT count(*) FROM windows")" = 0 ] || fail "tank window stored a window"

damage "UPDATE channels SET maxdata = 1e308 WHERE run_id = 2 AND idx = 0"
refused "tank calib check: $db: channels.maxdata of run id 2 channel 0: 1e+308 is not an integer $said" \
    calib check --db "$db"
damage "UPDATE channels SET maxdata = -1 WHERE run_id = 2 AND idx = 0"
refused "tank export: $db: channels.maxdata of run id 2 channel 0: -1 is outside 1..4294967295 $said" \
    export --run 2 --csv --db "$db"
# what db_channel_add refuses is refused as a channel row is read (found by
# tests/fuzz/fuzz_rows.c): 3-byte samples got past the range 2..4 (refused
# later by the block reader, "sample_bytes: run 2 channel 1: 3-byte
# samples"), a 2-byte speed channel of maxdata 131071 was exported at
# -5.006 m/s where the run was at 1.5, and a range_max not above range_min
# was refused by the converter naming neither file nor row
damage "PRAGMA ignore_check_constraints = ON; UPDATE channels SET sample_bytes = 3 WHERE run_id = 2 AND idx = 1"
refused "tank export: $db: channels.sample_bytes of run id 2 channel 1: 3 is neither 2 nor 4 $said" \
    export --run 2 --csv --db "$db"
damage "UPDATE channels SET maxdata = 131071 WHERE run_id = 2 AND idx = 0"
refused "tank export: $db: channels.maxdata of run id 2 channel 0: 131071 does not fit 2-byte samples $said" \
    export --run 2 --csv --db "$db"
damage "UPDATE channels SET range_max = -10 WHERE run_id = 2 AND idx = 0"
refused "tank export: $db: channels.range_max of run id 2 channel 0: -10 is not above range_min -10 $said" \
    export --run 2 --csv --db "$db"
# ids start at 1: a session id -5 (a rowid is any integer) was taken by
# db_run_list for "every run", so its reduction took every session's runs
# ("session -5: 2 runs, 2 usable"), and a run id 0 was listed
damage "UPDATE sessions SET id = -5 WHERE id = 1"
refused "tank reduce: $db: sessions.id of a session row: -5 is outside 1..9223372036854775807 $said" \
    reduce --db "$db" --quiet
damage "UPDATE runs SET id = 0 WHERE id = 4"
refused "tank runs: $db: runs.id of a run row: 0 is outside 1..9223372036854775807 $said" runs --db "$db"

# a table dropped or a column renamed: refused as the file is opened,
# by every command (here one that reads neither: tank runs listed the runs
# and tankd started on such a file, to fail at its first commit or run)
cli_session_copy
sqlite3 "$db" "DROP TABLE events" || fail "sqlite3: DROP TABLE events"
refused "tank runs: $db: table events is missing (schema version 1 has it): the database was edited or is damaged" \
    runs --db "$db"
cli_session_copy
sqlite3 "$db" "ALTER TABLE runs RENAME COLUMN note TO remark" || fail "sqlite3: RENAME COLUMN"
refused "tank calib history: $db: column runs.note is missing (schema version 1 has it; dropped or renamed?): the database was edited or is damaged" \
    calib history --db "$db"

# the zero record a run names must be one (README section report)
for z in 2 99; do
	damage "UPDATE runs SET zero_run_id = $z WHERE id = 2"
	case $z in
	2) why="runs.zero_run_id 2: a 'run', not a zero record $said" ;;
	99) why="runs.zero_run_id 99: no run 99" ;;
	esac
	$tank reduce --db "$db" --quiet >"$tmp/out" 2>"$tmp/err" || fail "tank reduce: $(cat "$tmp/err")"
	grep -qF "   2      2 left out: $why" "$tmp/out" ||
		fail "zero record $z: tank reduce did not leave run 2 out: $(cat "$tmp/out")"
	[ "$(sqlite3 "$db" "SELECT count(*) FROM run_results WHERE run_id = 2")" = 0 ] ||
		fail "zero record $z: tank reduce stored results for run 2"
done
exit 0
