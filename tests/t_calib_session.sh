#!/bin/sh
# t_calib_session.sh - `tank calib apply --session S`: a new record applied
# to every run and zero record of a session in one transaction.
#
# On copies of tests/data/session.db (one session: zero, run, zero, run):
# a --session apply stores exactly what --run applies one run at a time
# store (the whole database dumped and compared, times aside), for a load
# cell record and a speed record (which re-derives runs.measured_speed_mps);
# a refusal on run 3 leaves the database byte for byte as it was; --run
# with --session is refused; only the named session's runs change; a run
# without the channel is left alone and said; and reduce and report then
# use the new record: each run's drag changes by the ratio of the
# sensitivities.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib_session.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1
# q DB SQL EXPECTED: the query's rows joined by ';' must be EXPECTED
q() {
	got=$(sqlite3 "$1" "$2" | paste -sd';' -)
	[ "$got" = "$3" ] || fail "$2: got '$got', want '$3'"
}
# dump DB: the whole database as SQL, the times of re-calibration blanked
# (a --session apply stamps one time, --run applies one each)
dump() {
	cp "$1" "$tmp/norm.db"
	sqlite3 "$tmp/norm.db" "UPDATE calib_history SET applied_utc = 'T';
	    UPDATE events SET t_utc = 'T' WHERE kind = 'calib_apply'" || fail "normalising $1"
	sqlite3 "$tmp/norm.db" .dump
}

# the records: the committed ones, the load cell and the tachometer fitted
# again from their points with 2 % and 1 % more volts, and a second load
# cell (another instrument, same points)
cal=$tmp/cal
mkdir "$cal"
cp calib/*.cal "$cal/"
for i in lc50n:1.02 speed6:1.01; do
	awk -F, -v k="${i#*:}" 'BEGIN { OFS = "," } /^#/ || $1 == "applied" { print; next }
	    { $2 = sprintf("%.5f", $2 * k); print }' "calib/points/${i%:*}-2026-12-12.csv" \
	    >"$tmp/${i%:*}.csv"
	$tank calib fit "$tmp/${i%:*}.csv" --instrument "${i%:*}" --date 2026-12-12 \
	    --out "$cal/${i%:*}-new.cal" >/dev/null || fail "fit of ${i%:*}-new"
done
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n-b \
    --out "$cal/lc50n-b-2026-12-12.cal" >/dev/null || fail "fit of lc50n-b"
export TANK_CALIB_DIR="$cal"

cp tests/data/session.db "$tmp/orig.db"
$tank reduce --db "$tmp/orig.db" --quiet >/dev/null 2>&1 || fail "reduce of the original"
q "$tmp/orig.db" "SELECT count(*) FROM run_results" 2
cp "$tmp/orig.db" "$tmp/s.db"
cp "$tmp/orig.db" "$tmp/r.db"

# 1. --session re-points all four records, zero records too, and says so
$tank calib apply --session 1 --calib lc50n-new --db "$tmp/s.db" >"$tmp/out" 2>"$tmp/err" ||
    fail "apply --session: $(cat "$tmp/err")"
printf '%s\n' "run 1 channel drag: calibration lc50n-2026-12-12 -> lc50n-new" \
    "run 2 channel drag: calibration lc50n-2026-12-12 -> lc50n-new" \
    "run 3 channel drag: calibration lc50n-2026-12-12 -> lc50n-new" \
    "run 4 channel drag: calibration lc50n-2026-12-12 -> lc50n-new" \
    "session 1: 4 channels of 4 runs on calibration lc50n-new" \
    "raw counts unchanged; results derived with the old calibration were removed (run tank reduce again)" |
    cmp -s - "$tmp/out" || fail "apply --session said: $(cat "$tmp/out")"
q "$tmp/s.db" "SELECT run_id || ':' || calib_id FROM channels WHERE name = 'drag' ORDER BY run_id" \
    "1:lc50n-new;2:lc50n-new;3:lc50n-new;4:lc50n-new"
q "$tmp/s.db" "SELECT count(DISTINCT applied_utc), count(*) FROM calib_history" "1|4"
q "$tmp/s.db" "SELECT run_id, session_id, detail FROM events WHERE kind = 'calib_apply' ORDER BY id" \
    "1|1|channel drag: calibration lc50n-2026-12-12 -> lc50n-new;2|1|channel drag: calibration lc50n-2026-12-12 -> lc50n-new;3|1|channel drag: calibration lc50n-2026-12-12 -> lc50n-new;4|1|channel drag: calibration lc50n-2026-12-12 -> lc50n-new"
q "$tmp/s.db" "SELECT (SELECT count(*) FROM run_results) + (SELECT count(*) FROM channel_stats) +
    (SELECT count(*) FROM comparisons)" 0
# ... then the tachometer: the measured speeds are worked out again
$tank calib apply --session 1 --calib speed6-new --db "$tmp/s.db" >/dev/null 2>"$tmp/err" ||
    fail "apply --session of speed6-new: $(cat "$tmp/err")"
sqlite3 "$tmp/s.db" "ATTACH '$tmp/orig.db' AS o; SELECT count(*) FROM runs r JOIN o.runs p USING (id)
    WHERE r.kind = 'run' AND abs(r.measured_speed_mps / p.measured_speed_mps - 1) > 0.005" |
    grep -qx 2 || fail "the measured speeds did not follow the speed record"

# 2. the same as --run one record at a time: every stored row equal
for r in 1 2 3 4; do
	$tank calib apply --run $r --calib lc50n-new --db "$tmp/r.db" >/dev/null 2>&1 ||
	    fail "apply --run $r"
done
for r in 1 2 3 4; do
	$tank calib apply --run $r --calib speed6-new --db "$tmp/r.db" >/dev/null 2>&1 ||
	    fail "apply --run $r of speed6-new"
done
dump "$tmp/s.db" >"$tmp/s.sql"
dump "$tmp/r.db" >"$tmp/r.sql"
cmp -s "$tmp/s.sql" "$tmp/r.sql" ||
    fail "--session and --run one by one store different rows: $(diff "$tmp/s.sql" "$tmp/r.sql" | head -6)"
grep -q "INSERT INTO calib_history" "$tmp/s.sql" || fail "the dump has no calib_history rows"

# 3. once more: nothing to change, nothing written
sqlite3 "$tmp/s.db" .dump >"$tmp/before.sql"
$tank calib apply --session 1 --calib lc50n-new --db "$tmp/s.db" >"$tmp/out" 2>&1 ||
    fail "a second apply --session: $(cat "$tmp/out")"
grep -qx "session 1: already on calibration lc50n-new, nothing changed" "$tmp/out" ||
    fail "a second apply said: $(cat "$tmp/out")"
sqlite3 "$tmp/s.db" .dump | cmp -s - "$tmp/before.sql" || fail "a second apply changed the database"

# 4. reduce and report use the new record.  Drag is the calibration's
# value at the window's volts minus its value at the zero's volts, c1 (V -
# V0) for a line, so each run's drag changes by c1_new / c1_old (rounding
# only: 1e-9 relative allowed); the calibrations used are the new ones only.
c1() { sed -n 's/^coef = .*, //p' "$cal/$1.cal"; }
ratio=$(awk -v a="$(c1 lc50n-new)" -v b="$(c1 lc50n-2026-12-12)" 'BEGIN { printf "%.17g", a / b }')
awk -v r="$ratio" 'BEGIN { exit !(r < 0.985 && r > 0.975) }' || fail "c1 ratio $ratio is not 1/1.02"
$tank reduce --db "$tmp/s.db" --quiet >/dev/null 2>&1 || fail "reduce after the apply"
sqlite3 "$tmp/s.db" "ATTACH '$tmp/orig.db' AS o; SELECT n.run_id, n.drag_n / p.drag_n FROM run_results n
    JOIN o.run_results p USING (run_id) ORDER BY 1" >"$tmp/ratios"
[ "$(wc -l <"$tmp/ratios")" -eq 2 ] || fail "not two reduced runs: $(cat "$tmp/ratios")"
awk -F'|' -v r="$ratio" '{ d = $2 / r - 1; if (d < 0) d = -d; if (d > 1e-9) bad = 1 }
    END { exit bad }' "$tmp/ratios" ||
    fail "drag did not change by c1_new/c1_old = $ratio: $(cat "$tmp/ratios")"
$tank report --db "$tmp/s.db" --out "$tmp/rep" --quiet >/dev/null 2>&1 || fail "report after the apply"
grep -q '^| lc50n-new | lc50n | drag | N |' "$tmp/rep/report.md" || fail "the report does not name lc50n-new"
grep -q '^| speed6-new | speed6 | speed |' "$tmp/rep/report.md" || fail "the report does not name speed6-new"
grep -q '^| lc50n-2026-12-12 |' "$tmp/rep/report.md" && fail "the report still names lc50n-2026-12-12"

# 5. a refusal on run 3 (its drag channel on a second load cell) refuses the
# whole session: the message names run 3 and why, the database is unchanged
cp "$tmp/orig.db" "$tmp/x.db"
$tank calib apply --run 3 --channel drag --calib lc50n-b-2026-12-12 --db "$tmp/x.db" >/dev/null 2>&1 ||
    fail "apply of lc50n-b to run 3"
sqlite3 "$tmp/x.db" .dump >"$tmp/before.sql"
$tank calib apply --session 1 --calib lc50n-new --db "$tmp/x.db" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] || fail "refusal on run 3: exit status"
grep -q "x.db: channel: run 3: calibration lc50n-new is for instrument lc50n, but drag channel drag (lc50n-b-2026-12-12) is not on one of its records: name the channel with --channel; no run of session 1 was changed" \
    "$tmp/err" || fail "refusal on run 3 said: $(cat "$tmp/err")"
[ -s "$tmp/out" ] && fail "a refused apply printed changes: $(cat "$tmp/out")"
sqlite3 "$tmp/x.db" .dump | cmp -s - "$tmp/before.sql" || fail "a refused apply changed the database"

# 6. --run and --session together, or neither: refused, nothing written
$tank calib apply --run 2 --session 1 --calib lc50n-new --db "$tmp/x.db" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "--run with --session: exit status"
grep -q -- "--run and --session together" "$tmp/err" || fail "--run with --session said: $(cat "$tmp/err")"
$tank calib apply --calib lc50n-new --db "$tmp/x.db" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "neither --run nor --session: exit status"
grep -q -- "needs --run or --session, and --calib" "$tmp/err" || fail "neither said: $(cat "$tmp/err")"
$tank calib apply --session 7 --calib lc50n-new --db "$tmp/x.db" >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "--session 7: exit status"
grep -q "x.db: no session 7" "$tmp/err" || fail "--session 7 said: $(cat "$tmp/err")"
sqlite3 "$tmp/x.db" .dump | cmp -s - "$tmp/before.sql" || fail "a refused command changed the database"

# 7. only the named session: runs 3 and 4 moved to a session 2 of their own
cp "$tmp/orig.db" "$tmp/two.db"
sqlite3 "$tmp/two.db" "INSERT INTO sessions(id, created_utc, tank, model, operator, water_kind,
    water_temperature_c, scale, software_version, note) SELECT 2, created_utc, tank, model,
    operator, water_kind, water_temperature_c, scale, software_version, 'second'
    FROM sessions WHERE id = 1; UPDATE runs SET session_id = 2 WHERE id IN (3, 4)" ||
    fail "could not make a second session"
$tank calib apply --session 2 --calib lc50n-new --db "$tmp/two.db" >/dev/null 2>"$tmp/err" ||
    fail "apply --session 2: $(cat "$tmp/err")"
q "$tmp/two.db" "SELECT run_id || ':' || calib_id FROM channels WHERE name = 'drag' ORDER BY run_id" \
    "1:lc50n-2026-12-12;2:lc50n-2026-12-12;3:lc50n-new;4:lc50n-new"
q "$tmp/two.db" "SELECT run_id FROM calib_history ORDER BY id" "3;4"

# 8. a run without the channel is left alone, and said
cp "$tmp/orig.db" "$tmp/ren.db"
sqlite3 "$tmp/ren.db" "UPDATE channels SET name = 'drag_fwd' WHERE run_id = 1 AND idx = 1" ||
    fail "could not rename run 1's drag channel"
$tank calib apply --session 1 --channel drag --calib lc50n-new --db "$tmp/ren.db" >"$tmp/out" 2>"$tmp/err" ||
    fail "apply --session --channel drag: $(cat "$tmp/err")"
grep -qx "run 1: no channel 'drag', left alone" "$tmp/out" || fail "the run left alone: $(cat "$tmp/out")"
grep -qx "session 1: 3 channels of 3 runs on calibration lc50n-new" "$tmp/out" ||
    fail "apply --channel said: $(cat "$tmp/out")"
q "$tmp/ren.db" "SELECT run_id || ':' || calib_id FROM channels WHERE idx = 1 ORDER BY run_id" \
    "1:lc50n-2026-12-12;2:lc50n-new;3:lc50n-new;4:lc50n-new"
$tank calib apply --session 1 --channel heave --calib lc50n-new --db "$tmp/ren.db" >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "--channel heave: exit status"
grep -q "session 1 has no run with a channel 'heave'" "$tmp/err" || fail "--channel heave said: $(cat "$tmp/err")"

# 9. a speed record in km/h: runs.measured_speed_mps is re-derived in m/s.
# The tachometer's points with the applied speed x 3.6 fit the same line
# x 3.6 (least squares is linear in the values; the points have 4
# decimals, x 3.6 is exact in 6), so each run's figure is the recorded
# one (m/s record, tankd) to 1e-6 relative. The old code compared the
# km/h readings with the nominal m/s and averaged the ramp's 1.5 km/h
# (1.4944 stored for 1.4998 m/s).
awk -F, 'BEGIN { OFS = "," } /^# unit/ { next } /^#/ || $1 == "applied" { print; next }
    { $1 = sprintf("%.6f", $1 * 3.6); print }' calib/points/speed6-2026-12-12.csv >"$tmp/kmh.csv"
$tank calib fit "$tmp/kmh.csv" --instrument speed6 --unit km/h --date 2026-12-12 \
    --out "$cal/speed6-kmh.cal" >/dev/null || fail "fit of speed6-kmh"
cp tests/data/session.db "$tmp/kmh.db"
$tank calib apply --session 1 --calib speed6-kmh --db "$tmp/kmh.db" >/dev/null 2>"$tmp/err" ||
    fail "apply of the km/h record: $(cat "$tmp/err")"
got=$(sqlite3 "$tmp/kmh.db" "ATTACH '$TOP/tests/data/session.db' AS o;
    SELECT r.id || ':' || (abs(r.measured_speed_mps / s.measured_speed_mps - 1) < 1e-6)
    FROM runs r JOIN o.runs s ON s.id = r.id WHERE r.kind = 'run' ORDER BY r.id" | paste -sd';' -)
[ "$got" = "2:1;4:1" ] || fail "measured speed with the km/h record: $got ($(sqlite3 "$tmp/kmh.db" \
    "SELECT id || '=' || ifnull(measured_speed_mps, 'NULL') FROM runs WHERE kind = 'run'" | paste -sd' ' -))"
# ... and tankd's own figure, as a replay of that copy recomputes it
# through the writer (daq/pipeline.c compared the km/h readings with the
# nominal m/s the same way: 2:0;4:0 before).
rm -f "$tmp/kmh2.db"
$tank replay --from "$tmp/kmh.db" --to "$tmp/kmh2.db" >/dev/null 2>"$tmp/err" ||
    fail "replay of the km/h copy: $(cat "$tmp/err")"
got=$(sqlite3 "$tmp/kmh2.db" "ATTACH '$TOP/tests/data/session.db' AS o;
    SELECT r.seq || ':' || (abs(r.measured_speed_mps / s.measured_speed_mps - 1) < 1e-6)
    FROM runs r JOIN o.runs s ON s.seq = r.seq WHERE r.kind = 'run' ORDER BY r.seq" | paste -sd';' -)
[ "$got" = "2:1;4:1" ] || fail "tankd's measured speed with the km/h record: $got ($(sqlite3 "$tmp/kmh2.db" \
    "SELECT seq || '=' || ifnull(measured_speed_mps, 'NULL') FROM runs WHERE kind = 'run'" | paste -sd' ' -))"
# 10. tank calib history --session S: the re-calibrations of every run of
# S, in run (seq) order whatever order they were made in, with the seq;
# only S's runs; a session that is not there refused. On two.db (7.):
# session 2 holds runs 3 and 4; runs 2 then 1 of session 1 re-pointed now.
for r in 2 1; do
	$tank calib apply --run $r --calib lc50n-new --db "$tmp/two.db" >/dev/null 2>"$tmp/err" ||
	    fail "apply --run $r on two.db: $(cat "$tmp/err")"
done
$tank calib history --session 1 --db "$tmp/two.db" >"$tmp/out" 2>"$tmp/err" ||
    fail "history --session 1: $(cat "$tmp/err")"
got=$(awk 'NR == 1 { print $2 "," $3; next } { print $2 "," $3 "," $4 "," $5 "," $6 }' "$tmp/out" |
    paste -sd';' -)
[ "$got" = "run,seq;1,1,drag,lc50n-2026-12-12,lc50n-new;2,2,drag,lc50n-2026-12-12,lc50n-new" ] ||
    fail "history --session 1: $got"
got=$($tank calib history --session 2 --db "$tmp/two.db" | awk 'NR > 1 { print $2 ":" $3 }' |
    paste -sd';' -)
[ "$got" = "3:3;4:4" ] || fail "history --session 2: $got"
$tank calib history --session 9 --db "$tmp/two.db" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] || fail "history --session 9: exit status"
grep -q "two.db: no session 9" "$tmp/err" || fail "history --session 9 said: $(cat "$tmp/err")"
[ -s "$tmp/out" ] && fail "history --session 9 printed: $(cat "$tmp/out")"
$tank calib history --run 1 --session 1 --db "$tmp/two.db" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "history --run with --session: exit status"
grep -q -- "--run and --session together" "$tmp/err" || fail "history --run --session said: $(cat "$tmp/err")"
# check says so too (it printed the usage alone)
$tank calib check --run 1 --session 1 --db "$tmp/two.db" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "check --run with --session: exit status"
grep -q -- "tank calib check: --run and --session together" "$tmp/err" ||
	fail "check --run --session said: $(cat "$tmp/err")"
echo "t_calib_session: ok"
