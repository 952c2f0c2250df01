#!/bin/sh
# t_daq_session.sh - tankd end to end with the sim source (time scale 50):
# tankd -n, a session, a zero record and a run of exact durations (exactly
# T x f scans each, indices 0..N-1 in the export, time = scan x period),
# the export header, a plan of two runs, a note, SIGHUP (logs reopened,
# acquisition goes on), monitor, and SIGTERM during a run: the daemon
# flushes, closes the run aborted with every scan it read stored, and
# exits 0 leaving an intact database.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_session
cp "$TOP/tests/data/response.csv" "$tmp/"
# buffer_s: 6 s of wall time at time scale 50, a loaded machine must not
# overrun; calib_max_age_days: every record is older than 15 min, so each
# run start warns (an event a channel); the trim on input 4, range 1
{
	rig_sim_conf commit_interval_s=1 buffer_s=300 calib_max_age_days=0.01 zero_s=0.5 \
	    time_scale=50 && rig_channels speed drag &&
		printf 'sim_noise = 0.05\n[channel trim]\nchannel = 4\nrange = 1\nquantity = trim\ncalib = incl15-2026-12-12\n'
} > "$tmp/tankd.conf"
"$BIN/tankd" -n -f "$tmp/tankd.conf" 2> "$tmp/n.out"
grep -q "configuration OK" "$tmp/n.out"
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
[ "$(stat -c %a "$tmp/tankd.sock")" = 660 ] || { echo "socket mode"; exit 1; }
# SIGHUP, SIGINT and SIGTERM (bits 0, 1, 14 of /proc's masks: 0x4003) reach
# the poll loop only: the main thread leaves them open, every other thread
# (the writer, inside SQLite) has them blocked
others=0
for task in /proc/"$pid"/task/*; do
	blk=$(awk '$1 == "SigBlk:" { print $2 }' "$task/status")
	if [ "${task##*/}" = "$pid" ]; then
		[ $((0x$blk & 0x4003)) = 0 ] || { echo "main thread blocks $blk"; exit 1; }
	else
		others=$((others + 1))
		[ $((0x$blk & 0x4003)) = $((0x4003)) ] ||
			{ echo "thread ${task##*/} leaves signals open: SigBlk $blk"; exit 1; }
	fi
done
[ "$others" -ge 1 ] || { echo "no writer thread seen"; exit 1; }
export TANK_SOCKET="$tmp/tankd.sock" TANK_DB="$tmp/tank.db"
T="$BIN/tank"

# no session yet: a run is refused
if $T run start --speed 1 2> "$tmp/err"; then echo "run without session"; exit 1; fi
grep -q "no session" "$tmp/err"
# a bad vehicle file is refused before a session starts
printf '[hull]\nmass_kg = heavy\n' > "$tmp/bad.ini"
if $T session new --vehicle "$tmp/bad.ini" 2> "$tmp/err"; then echo "bad vehicle accepted"; exit 1; fi
grep -q "bad.ini" "$tmp/err"
$T session new --tank "t" --model "m" --water-temp 17 --vehicle "$TOP/model/vehicles/aamv.ini" |
	grep -q "^session 1$"
sqlite3 "$tmp/tank.db" "SELECT vehicle_ini FROM sessions WHERE id = 1" > "$tmp/veh"
cmp -s "$tmp/veh" "$TOP/model/vehicles/aamv.ini" || [ "$(wc -c < "$tmp/veh")" -gt 100 ] ||
	{ echo "vehicle not stored"; exit 1; }

# exact durations: 0.5 s zero record and a 3 s run at 200 Hz
$T run start --zero --duration 0.5 > /dev/null
$T run wait | grep -q "ok: 100 scans, 0 lost"
$T run start --speed 2 --duration 3 --note "three seconds" > /dev/null
$T run wait | grep -q "ok: 600 scans, 0 lost"
$T export --run 2 --csv > "$tmp/r2.csv"
[ "$(head -1 "$tmp/r2.csv")" = "t_s,scan,speed_mps,drag_n,trim_deg" ] || { head -1 "$tmp/r2.csv"; exit 1; }
awk -F, 'NR > 1 { if ($2 != NR - 2) { print "scan", $2, "at row", NR; exit 1 }
    if (sprintf("%.9f", $2 * 0.005) != $1) { print "time", $1, "of scan", $2; exit 1 } }
    END { if (NR != 601) { print NR - 1, "rows"; exit 1 } }' "$tmp/r2.csv"
sqlite3 "$tmp/tank.db" "SELECT status, scan_count, zero_run_id, note FROM runs WHERE id = 2" |
	grep -qx "ok|600|1|three seconds"
# every channel holds exactly the scans the run counts
[ "$(sqlite3 "$tmp/tank.db" "SELECT group_concat(s) FROM (SELECT sum(n) s FROM blocks WHERE run_id = 2 GROUP BY channel_idx)")" = "600,600,600" ]
# the zero of the drag channel was taken from the zero record; trim is not zeroed
sqlite3 "$tmp/tank.db" "SELECT idx, zero_volts IS NOT NULL FROM channels WHERE run_id = 2" |
	tr '\n' ' ' | grep -q "0|1 1|1 2|0"

# a speed above the carriage is refused, nothing recorded
if $T run start --speed 7 2> "$tmp/err"; then echo "speed above the carriage accepted"; exit 1; fi
grep -q "above the carriage" "$tmp/err"

# a plan of two runs: zero record, run, calm water
printf 'run,speed_mps,wait_s,note\n1,3.0,10,"plan, first"\n2,4.0,0,plan second\n' > "$tmp/plan.csv"
$T plan "$tmp/plan.csv" > "$tmp/plan.out"
[ "$(grep -c " ok, " "$tmp/plan.out")" = 2 ] || { cat "$tmp/plan.out"; exit 1; }
sqlite3 "$tmp/tank.db" "SELECT count(*) FROM runs WHERE status = 'ok'" | grep -qx 6
# the calm-water wait before the next zero record was observed (10 s of tank time)
w=$(sqlite3 "$tmp/tank.db" "SELECT wait_s FROM runs WHERE seq = 5")
# (at least the 10 s asked; the round trips of a loaded machine add to it)
awk -v w="$w" 'BEGIN { exit !(w >= 9.5 && w < 60) }' || { echo "wait_s $w"; exit 1; }

$T note "water calm again" 
sqlite3 "$tmp/tank.db" "SELECT detail FROM events WHERE kind = 'note'" | grep -qx "water calm again"
# a stale calibration: the run is recorded, and carries one event a channel
[ "$(sqlite3 "$tmp/tank.db" "SELECT count(*) FROM events WHERE kind = 'calibration' AND run_id = 1")" = 3 ] ||
	{ echo "calibration events"; sqlite3 "$tmp/tank.db" "SELECT * FROM events"; exit 1; }
sqlite3 "$tmp/tank.db" "SELECT detail FROM events WHERE kind = 'calibration' AND run_id = 1" |
	grep -q "calibration lc50n-2026-12-12 (2026-12-12) is .* days old at the run, more than 0.01 days" ||
	{ echo "calibration event text"; exit 1; }
grep -q "run start: channel drag: calibration lc50n-2026-12-12" "$tmp/tankd.log" ||
	{ echo "calibration warning not logged"; exit 1; }
$T monitor --once > "$tmp/mon"
grep -q "drag" "$tmp/mon" && grep -q "achieved" "$tmp/mon"
$T runs --csv | head -1 | grep -q "^run,session,seq,kind"

# the vehicle text stored is the one checked: a FIFO hands its first reader
# the file and every later one another mass (read twice, the session
# stored a text that was never checked)
mkfifo "$tmp/veh.fifo"
sed 's/^mass_kg = 6600.*/mass_kg = 7100.5/' "$TOP/model/vehicles/aamv.ini" > "$tmp/veh.b"
perl -e 'use Fcntl; $SIG{PIPE} = "IGNORE"; my ($f, $a, $b) = @ARGV;
	for (my $k = 0;; $k++) {
		open(my $h, ">", $f) or exit 1; print $h ($k ? $b : $a); close $h;
		# the next text for the next open only: wait until this reader closes
		while (sysopen(my $p, $f, O_WRONLY | O_NONBLOCK)) { close $p; select(undef, undef, undef, 0.001) }
	}' "$tmp/veh.fifo" "$(cat "$TOP/model/vehicles/aamv.ini")" "$(cat "$tmp/veh.b")" &
fifo_pid=$!
$T session new --vehicle "$tmp/veh.fifo" | grep -q "^session 2$"
kill "$fifo_pid"; wait "$fifo_pid" 2>/dev/null || :
sqlite3 "$tmp/tank.db" "SELECT vehicle_ini FROM sessions WHERE id = 2" | grep -q "^mass_kg = 6600" ||
	{ echo "session 2 stored a vehicle text other than the one checked"; exit 1; }

# SIGHUP: logs reopened, acquisition goes on
kill -HUP "$pid"
sleep 0.3
$T status | grep -q "^state: idle"
grep -q "SIGHUP" "$tmp/tankd.log"

# SIGTERM during an open-ended run: flushed, closed aborted, clean exit
$T run start --speed 1 > /dev/null
sleep 0.5
rig_tankd_stop
sqlite3 "$tmp/tank.db" "PRAGMA integrity_check" | grep -qx ok
row=$(sqlite3 "$tmp/tank.db" "SELECT status, scan_count, (SELECT sum(n) FROM blocks b WHERE b.run_id = r.id AND channel_idx = 0) FROM runs r ORDER BY id DESC LIMIT 1")
case "$row" in
aborted\|*) ;;
*) echo "last run: $row"; exit 1 ;;
esac
n1=$(echo "$row" | cut -d'|' -f2); n2=$(echo "$row" | cut -d'|' -f3)
[ "$n1" = "$n2" ] && [ "$n1" -gt 100 ] || { echo "last run: $row"; exit 1; }
sqlite3 "$tmp/tank.db" "SELECT count(*) FROM events WHERE kind = 'stop'" | grep -qx 1
[ ! -e "$tmp/tankd.sock" ]
echo "ok: session of $(sqlite3 "$tmp/tank.db" "SELECT count(*) FROM runs") runs"
