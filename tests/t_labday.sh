#!/bin/sh
# t_labday.sh - a lab's day end to end with the sim source: fresh
# calibrations of the three instruments from points files, tankd -f conf,
# a session, a plan of 10 runs recorded in three goes (an operator's
# abort, a SIGTERM and a SIGKILL of tankd in the middle of runs, a note,
# the session resumed after each restart and the plan gone on with
# tank plan --from as the cut plan says), a re-calibration of the load cell
# applied to every run of the session, operator windows on two runs,
# reduce, report, export, a replay of the day into a second database and
# the report of that.  At each step what is stored is checked against what
# happened (runs, statuses, events, the calibration each run used, the
# report's left-out runs and reasons), and the two reports must agree
# number for number (runs.csv and comparison.csv byte for byte).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
tmp=$(mktemp -d /tmp/t_labday.XXXXXX)
pid= watcher=
cleanup() {
	[ -n "$watcher" ] && kill "$watcher" 2>/dev/null
	[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null
	[ "${KEEP:-0}" = 1 ] && echo "kept $tmp" >&2 && return
	rm -rf "$tmp"
}
trap cleanup EXIT
. "$TOP/tests/lib_rig.sh"
fail() { echo "t_labday: $*" >&2; exit 1; }
# q SQL EXPECTED: the query's output (rows joined by ';') must be EXPECTED
q() {
	got=$(sqlite3 "$db" "$1" | paste -sd';' -)
	[ "$got" = "$2" ] || fail "$1: got '$got', want '$2'"
}
# wait_status LINE: poll tank status until it prints LINE (10 s at most)
wait_status() {
	i=0
	until "$BIN/tank" status 2>/dev/null | grep -qx "$1"; do
		i=$((i + 1)); [ $i -lt 1000 ] || fail "tank status never said '$1'"
		sleep 0.01
	done
}
today=$(date -u +%Y-%m-%d)
cd "$tmp"
db=$tmp/tank.db
export TANK_SOCKET=$tmp/tankd.sock TANK_DB=$db TANK_CALIB_DIR=$tmp/cal

# --- morning: calibrate each instrument from its points file ---
mkdir cal
for i in speed6:1 lc50n:1 incl15:3; do
	"$BIN/tank" calib fit "$TOP/calib/points/${i%:*}-2026-12-12.csv" --instrument "${i%:*}" \
	    --order "${i#*:}" --date "$today" --out "cal/${i%:*}-day.cal" > /dev/null
done
"$BIN/tank" calib list | grep -q lc50n-day || fail "calib list does not show lc50n-day"

"$BIN/tank" predict --vehicle "$TOP/model/vehicles/aamv.ini" --scale model --speeds 0.05:4.5:0.05 --csv > response.csv
cat > tankd.conf <<CONF
[daq]
source = sim
rate_hz = 200
commit_interval_s = 1
buffer_s = 600
[storage]
database = tank.db
calib_dir = cal
[control]
socket = tankd.sock
[tank]
zero_s = 3
[sim]
response = response.csv
time_scale = 50
lag_s = 0.2
static_trim_deg = 0.45
water_temperature_c = 15
seed = 2026
[channel speed]
channel = 0
quantity = speed
calib = speed6-day
sim_noise = 0.004
[channel drag]
channel = 1
quantity = drag
calib = lc50n-day
sim_noise = 0.03
sim_offset_v = 0.015
[channel trim]
channel = 2
quantity = trim
calib = incl15-day
sim_noise = 0.02
CONF
"$BIN/tankd" -n -f tankd.conf 2> /dev/null || fail "tankd -n refuses the day's config"
start() {
	# a SIGKILLed tankd leaves its socket behind: rig_tankd_start waits for an answer
	rig_tankd_start tankd.conf tankd.log tankd.sock
	wait_status 'state: idle'
}
# The day's plan: ten rows.  The rows the test cuts (2, 5, 8) are slow,
# so their runs last over 1 s of the test's time even on a loaded machine
# (0.4, 0.55 and 0.45 m/s: 25 m at 50x; row 8 was 1.0 m/s, a 0.5 s run that
# under ASan ended between 'committed' and the SIGKILL in 2 of 4 tries).
echo 'run,speed_mps,wait_s,note' > day.csv
for r in 1 2 3 4 5 6 7 8 9 10; do
	echo "$r,$(echo 0.7 0.4 1.3 1.6 0.55 2.2 2.5 0.45 3.1 3.4 | cut -d' ' -f"$r"),30,row $r" >> day.csv
done
start
"$BIN/tank" session new --tank "sim tank 25 m" --model "AAMV 1:15.28 (sim)" --operator day \
    --water fresh --water-temp 15 --scale 15.28 --vehicle "$TOP/model/vehicles/aamv.ini" > /dev/null
"$BIN/tank" run start --zero --duration auto > /dev/null
"$BIN/tank" run wait > /dev/null
# after that zero record (id 1), row R's zero record is id 2R and its run 2R + 1

# --- the plan, first go: the operator aborts row 2's run (id 5), tankd is
# stopped (SIGTERM) during row 5's (id 11) ---
( wait_status 'run: 5'; "$BIN/tank" run stop --abort > /dev/null ) &
watcher=$!
rc=0; "$BIN/tank" plan day.csv > plan_1.out 2> plan_1.err & planpid=$!
wait "$watcher" || fail "the abort of row 2 did not happen"
watcher=
wait_status 'run: 11'
rig_tankd_stop || fail "tankd exited $? on SIGTERM"
wait "$planpid" || rc=$?
[ $rc = 1 ] || fail "tank plan whose tankd stopped exited $rc, not 1"
grep -q '^run 2: .* aborted' plan_1.out || fail "tank plan did not say row 2 was aborted"
grep -qx 'tank plan: stopped at run 5; to go on from it: tank plan day.csv --from 5' plan_1.err ||
    fail "the cut plan did not say how to go on: $(cat plan_1.err)"
# row 2's abort is said where errors go, not only in its stdout line (a
# plan with a run aborted exited 1 with nothing on stderr for it)
grep -qx 'tank plan: 1 of 4 runs did not end ok (plan run and status): 2 (aborted)' plan_1.err ||
    fail "the cut plan did not say row 2 was aborted: $(cat plan_1.err)"
q "SELECT status FROM runs WHERE id = 11" aborted
q "SELECT count(*) FROM runs WHERE id > 11" 0
start
q "SELECT count(*) FROM events WHERE kind = 'restart'" 1
"$BIN/tank" status | grep -qx 'session: 1' || fail "the restarted tankd did not resume session 1"
"$BIN/tank" note "wave maker left on during row 2"
rc=0; "$BIN/tank" plan day.csv --from 11 2> from.err || rc=$?
[ $rc = 1 ] && grep -q 'day.csv: --from 11: no row has run 11' from.err ||
    fail "tank plan --from a run not in the plan: exit $rc, $(cat from.err)"

# --- second go, from row 5: tankd is killed (SIGKILL) during row 8's run (id 19) ---
rc=0; "$BIN/tank" plan day.csv --from 5 > plan_2.out 2> plan_2.err & planpid=$!
wait_status 'run: 19'
wait_status 'committed: [1-9][0-9]*'
kill -KILL "$pid"; wait "$pid" 2>/dev/null || true
pid=
wait "$planpid" || rc=$?
[ $rc = 1 ] || fail "tank plan whose tankd was killed exited $rc, not 1"
grep -q '^run 5: ' plan_2.out || fail "tank plan --from 5 did not begin at row 5"
grep -qx 'tank plan: stopped at run 8; to go on from it: tank plan day.csv --from 8' plan_2.err ||
    fail "the killed plan did not say how to go on: $(cat plan_2.err)"
q "SELECT status FROM runs WHERE id = 19" open
start
q "SELECT status FROM runs WHERE id = 19" interrupted
q "SELECT count(*) FROM events WHERE kind = 'restart'" 2
q "SELECT count(*) FROM events WHERE run_id = 19 AND kind = 'interrupted'" 1

# --- last go, from row 8 ---
"$BIN/tank" plan day.csv --from 8 > plan_3.out || fail "the last plan failed"
rig_tankd_stop || fail "tankd exited $? on SIGTERM"

# --- what the day stored: 13 zero records and 12 runs, ids in order ---
q "SELECT count(*) FROM sessions" 1
q "SELECT kind, count(*) FROM runs GROUP BY kind ORDER BY kind" "run|12;zero|13"
q "SELECT id FROM runs WHERE kind = 'run' AND status != 'ok' ORDER BY id" "5;11;19"
q "SELECT id, status FROM runs WHERE status != 'ok' ORDER BY id" "5|aborted;11|aborted;19|interrupted"
q "SELECT count(*) FROM runs WHERE kind = 'zero' AND status = 'ok'" 13
q "SELECT count(*) FROM runs WHERE kind = 'run' AND (zero_run_id IS NOT id - 1)" 0
q "SELECT group_concat(note, ',') FROM runs WHERE kind = 'run' ORDER BY id" \
    "row 1,row 2,row 3,row 4,row 5,row 5,row 6,row 7,row 8,row 8,row 9,row 10"
# every abort (by the operator, by the SIGTERM), restart and crash is an event
q "SELECT coalesce(run_id, 0), kind FROM events ORDER BY id" \
    "5|abort;11|stop;0|restart;0|note;19|interrupted;0|restart"
q "SELECT count(*) FROM events WHERE session_id IS NOT 1 AND run_id IS NULL" 0
# each channel of every record used the morning's calibration
q "SELECT DISTINCT name || '=' || calib_id FROM channels ORDER BY idx" \
    "speed=speed6-day;drag=lc50n-day;trim=incl15-day"
q "SELECT count(*) FROM calibrations" 3
q "SELECT count(*) FROM channels" 75

# --- after the runs the load cell is calibrated again (2 % more volts per N)
# and the new record applied to every record of the session, in one command
# and one transaction ---
awk -F, 'BEGIN { OFS = "," } /^#/ || $1 == "applied" { print; next }
    { $2 = sprintf("%.5f", $2 * 1.02); print }' \
    "$TOP/calib/points/lc50n-2026-12-12.csv" > lc50n-pm.csv
"$BIN/tank" calib fit lc50n-pm.csv --instrument lc50n --date "$today" \
    --out cal/lc50n-day-pm.cal > /dev/null
"$BIN/tank" calib apply --session 1 --calib lc50n-day-pm > apply.out ||
    fail "tank calib apply --session 1 failed"
grep -qx "session 1: 25 channels of 25 runs on calibration lc50n-day-pm" apply.out ||
    fail "tank calib apply --session 1 said: $(tail -n 2 apply.out)"
q "SELECT DISTINCT calib_id FROM channels WHERE name = 'drag'" lc50n-day-pm
q "SELECT count(*) FROM calib_history WHERE old_calib_id = 'lc50n-day' AND
    new_calib_id = 'lc50n-day-pm' AND channel_idx = 1" 25
q "SELECT count(*) FROM events WHERE kind = 'calib_apply'" 25
"$BIN/tank" calib history --run 7 | grep -q 'lc50n-day .*lc50n-day-pm' ||
    fail "tank calib history does not show run 7's re-calibration"

# --- reduce, the operator's windows on two runs, report, export ---
"$BIN/tank" reduce --quiet > reduce.out 2>&1 || fail "tank reduce failed: $(cat reduce.out)"
"$BIN/tank" window --run 7 --from 4 --to 18 > /dev/null
"$BIN/tank" window --run 15 --from 4 --to 11 > /dev/null
q "SELECT run_id, t1_s, t2_s, source FROM windows WHERE source = 'operator' ORDER BY 1" \
    "7|4.0|18.0|operator;15|4.0|11.0|operator"
"$BIN/tank" report --out rep1 --quiet > /dev/null || fail "tank report failed"
# the left-out runs and their reasons.  Run 19, cut by the SIGKILL, is
# reduced on what was stored: left out (not moving yet, or less than 1 s
# of plateau: how far it got depends on the machine's load), or usable
# with its window inside the stored scans.
awk -F, '$4 == 0 && $1 != 19 { print $1 "|" $3 "|" $5 }' rep1/runs.csv > left.out
printf '%s\n' "5|aborted|run is aborted" "11|aborted|run is aborted" | cmp -s - left.out ||
    fail "the report's left-out runs: $(cat left.out)"
awk -F, '$1 == 19 { print $3 }' rep1/runs.csv | grep -qx interrupted || fail "run 19 is not interrupted"
usable=$(awk -F, '$1 == 19 { print $4 }' rep1/runs.csv)
if [ "$usable" = 1 ]; then
	awk -F, -v n="$(sqlite3 "$db" "SELECT scan_count / 200.0 FROM runs WHERE id = 19")" \
	    '$1 == 19 && !($8 <= n + 0) { exit 1 }' rep1/runs.csv ||
	    fail "run 19's window is not inside its stored scans"
fi
[ "$(awk -F, 'NR > 1 && $4 == 1' rep1/runs.csv | wc -l)" = $((9 + usable)) ] ||
    fail "not $((9 + usable)) usable runs"
awk -F, '$1 == 7 || $1 == 15 { print $1, $7, $8, $9 }' rep1/runs.csv | paste -sd';' - |
    grep -qx '7 4 18 operator;15 4 11 operator' || fail "runs.csv does not show the operator windows"
# provenance: the calibrations the runs use, the recorded events
grep -q '| lc50n-day-pm | lc50n | drag | N |' rep1/report.md || fail "report does not name lc50n-day-pm"
grep -q '| 5 | abort |' rep1/report.md || fail "report does not show run 5's abort"
"$BIN/tank" export --run 7 --csv > export1.csv
[ "$(wc -l < export1.csv)" = "$(($(sqlite3 "$db" "SELECT scan_count FROM runs WHERE id = 7") + 1))" ] ||
    fail "tank export of run 7 is not one row a scan"

# --- the day replayed into a second database, and its report ---
"$BIN/tank" replay --from "$db" --to "$tmp/copy.db" > /dev/null 2>&1 || fail "tank replay failed"
db2=$tmp/copy.db
for s in "SELECT id, seq, kind, status, scan_count, zero_run_id, note FROM runs ORDER BY id" \
    "SELECT coalesce(run_id, 0), kind, t_utc, detail FROM events ORDER BY t_utc, kind" \
    "SELECT run_id, channel_idx, old_calib_id, new_calib_id, applied_utc FROM calib_history ORDER BY 1, 2" \
    "SELECT run_id, idx, calib_id FROM channels ORDER BY 1, 2" \
    "SELECT run_id, t1_s, t2_s, set_utc FROM windows WHERE source = 'operator' ORDER BY 1"; do
	[ "$(sqlite3 "$db" "$s")" = "$(sqlite3 "$db2" "$s")" ] || fail "the copy differs: $s"
done
"$BIN/tank" export --db "$db2" --run 7 --csv | cmp -s - export1.csv || fail "the copy exports run 7 otherwise"
"$BIN/tank" reduce --db "$db2" --quiet > reduce2.out 2>&1 || fail "tank reduce of the copy failed"
"$BIN/tank" report --db "$db2" --out rep2 --quiet > /dev/null || fail "tank report of the copy failed"
for f in runs.csv comparison.csv; do
	cmp -s rep1/$f rep2/$f || fail "the copy's $f differs: $(diff rep1/$f rep2/$f | head -4)"
done
# report.md: the same but for when it was made and the database's path
sed -e '/generated 20/d' -e '/^| database file |/d' rep1/report.md > md1
sed -e '/generated 20/d' -e '/^| database file |/d' rep2/report.md > md2
cmp -s md1 md2 || fail "the reports differ: $(diff md1 md2 | head -6)"
