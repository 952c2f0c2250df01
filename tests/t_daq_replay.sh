#!/bin/sh
# t_daq_replay.sh - the recorded session in tests/data replays bit-exactly:
# through `tank replay` (no daemon) and through tankd with the replay
# source, the raw blocks of every run equal the original's (same block
# boundaries, bytes and CRCs), the run and channel records match, the
# operator note comes along, and `tank export` of every run is
# byte-identical.  A replay is a copy: the session's vehicle text, the
# calibration history (rows added here as `tank calib apply` writes them)
# and the recorded times (runs' started_utc and ended_utc, events' t_utc)
# come along too, and a run event without a scan keeps none (before: the
# vehicle and the history were dropped, the times were the replay's, and
# such an event got scan 0).  tankd's paced replay reports its rate as its
# time_scale, and achieved_hz in the recording's time (part 3).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_replay
cp "$TOP/tests/data/session.db" "$tmp/orig.db"
sqlite3 "$tmp/orig.db" "
UPDATE sessions SET vehicle_ini = '[hull]' || char(10) || 'length_m = 2.5' || char(10);
INSERT INTO calib_history(run_id, channel_idx, old_calib_id, new_calib_id, applied_utc)
    VALUES (2, 1, NULL, 'lc50n-2026-12-12', '2026-12-13T03:00:00.000Z'),
           (4, 2, 'incl15-gone', 'incl15-2026-12-12', '2026-12-13T03:00:01.000Z');
INSERT INTO events(session_id, run_id, t_utc, scan, channel_idx, kind, detail)
    VALUES (1, 2, '2026-12-13T03:00:00.000Z', NULL, 1, 'calib_apply',
            'channel drag: calibration (none) -> lc50n-2026-12-12'),
           (1, 4, '2026-12-13T01:22:19.500Z', 300, NULL, 'note', 'a wave at scan 300');"

blocks() {
	sqlite3 "$1" "SELECT r.seq, b.channel_idx, b.first_scan, b.n, hex(b.raw), b.crc32
	    FROM blocks b JOIN runs r ON r.id = b.run_id ORDER BY 1, 2, 3"
}
runs() {
	sqlite3 "$1" "SELECT seq, kind, status, scan_count, nominal_speed_mps, measured_speed_mps,
	    scan_period_ns, timing, wait_s, note, (zero_run_id IS NOT NULL) FROM runs ORDER BY seq;
	    SELECT r.seq, c.idx, c.name, c.quantity, c.unit, c.maxdata, c.sample_bytes, c.converter,
	    c.calib_id, quote(c.zero_volts), c.range_min, c.range_max
	    FROM channels c JOIN runs r ON r.id = c.run_id ORDER BY 1, 2;
	    SELECT id, record FROM calibrations ORDER BY id;
	    SELECT tank, model, operator, water_temperature_c, scale, created_utc,
	    quote(vehicle_ini) FROM sessions;
	    SELECT seq, started_utc, ended_utc FROM runs ORDER BY seq;
	    SELECT r.seq, h.channel_idx, quote(h.old_calib_id), quote(h.new_calib_id), h.applied_utc
	    FROM calib_history h JOIN runs r ON r.id = h.run_id ORDER BY 1, 2, 5"
}
# every event but clipping (found again from the counts), with its time and scan
notes() {
	sqlite3 "$1" "SELECT coalesce(r.seq, 0), e.t_utc, quote(e.scan), quote(e.channel_idx),
	    e.kind, e.detail FROM events e LEFT JOIN runs r ON r.id = e.run_id
	    WHERE e.kind != 'clip' ORDER BY 1, 2, 3, 5, 6"
}
exports() {
	for id in $(sqlite3 "$1" "SELECT id FROM runs ORDER BY seq"); do
		"$BIN/tank" export --db "$1" --run "$id" --csv
	done
}
compare() {
	blocks "$tmp/orig.db" > "$tmp/b0"
	blocks "$2" > "$tmp/b1"
	[ -s "$tmp/b0" ] || { echo "no blocks in the original"; exit 1; }
	cmp "$tmp/b0" "$tmp/b1" || { echo "$1: raw blocks differ"; diff "$tmp/b0" "$tmp/b1" | head -5; exit 1; }
	runs "$tmp/orig.db" > "$tmp/r0"
	runs "$2" > "$tmp/r1"
	cmp "$tmp/r0" "$tmp/r1" || { echo "$1: run records differ"; diff "$tmp/r0" "$tmp/r1"; exit 1; }
	notes "$tmp/orig.db" > "$tmp/n0"
	notes "$2" > "$tmp/n1"
	[ -s "$tmp/n0" ] && cmp "$tmp/n0" "$tmp/n1" || { echo "$1: notes differ"; exit 1; }
	exports "$tmp/orig.db" > "$tmp/e0"
	exports "$2" > "$tmp/e1"
	[ "$(wc -l < "$tmp/e0")" -gt 1000 ] || { echo "export too short"; exit 1; }
	cmp "$tmp/e0" "$tmp/e1" || { echo "$1: exports differ"; exit 1; }
	echo "$1: $(wc -l < "$tmp/b0") blocks and $(wc -l < "$tmp/e0") exported rows identical"
}

# 1. tank replay, as fast as possible, no daemon
"$BIN/tank" replay --from "$tmp/orig.db" --to "$tmp/replay.db" --rate max
sqlite3 "$tmp/replay.db" "PRAGMA integrity_check" | grep -qx ok
compare "tank replay" "$tmp/replay.db"

# replaying into the same file, or with a bad rate, is refused and harms nothing
if "$BIN/tank" replay --from "$tmp/orig.db" --to "$tmp/orig.db" 2>/dev/null; then
	echo "replay onto itself accepted"; exit 1
fi
if "$BIN/tank" replay --from "$tmp/orig.db" --to "$tmp/x.db" --rate fast 2>"$tmp/err"; then
	echo "bad rate accepted"; exit 1
fi
grep -q "rate" "$tmp/err"
compare "after refusals" "$tmp/replay.db"

# 2. tankd with the replay source, at 50 times the recorded pace
cat > "$tmp/replay.conf" <<CONF
[daq]
source = replay
[storage]
database = tankd.db
[control]
socket = tankd.sock
[replay]
from = orig.db
rate = 50
[channel speed]
channel = 0
quantity = speed
[channel drag]
channel = 1
quantity = drag
[channel trim]
channel = 2
quantity = trim
CONF
"$BIN/tankd" -d -f "$tmp/replay.conf" 2> "$tmp/tankd.log" &
pid=$!
want=$(sqlite3 "$tmp/orig.db" "SELECT count(*) FROM runs")
i=0
while :; do
	got=$(sqlite3 "$tmp/tankd.db" "SELECT count(*) FROM runs WHERE status != 'open'" 2>/dev/null || echo 0)
	[ "$got" = "$want" ] && break
	i=$((i + 1))
	if [ $i -gt 300 ]; then echo "tankd replay did not finish"; cat "$tmp/tankd.log"; exit 1; fi
	sleep 0.1
done
grep -q "replay finished" "$tmp/tankd.log" || sleep 0.5
rig_tankd_stop
compare "tankd replay source" "$tmp/tankd.db"

# 3. tankd's replay at 4 times the recorded pace (100 Hz) says so: its
# time_scale is 4 and achieved_hz is scans per second of the recording's
# time, about its rate_hz (half to double: a wall second's window may take
# in a wait between runs or the pace's catch-up), as the sim's is.  Before,
# time_scale was 1 and achieved_hz 4 times rate_hz (399.4).
sed 's/^rate = 50$/rate = 4/; s/^database = tankd.db$/database = paced.db/' \
    "$tmp/replay.conf" > "$tmp/paced.conf"
grep -qx "rate = 4" "$tmp/paced.conf"
rig_tankd_start "$tmp/paced.conf" "$tmp/paced.log" "$tmp/tankd.sock"
i=0
while :; do
	"$BIN/tank" status --socket "$tmp/tankd.sock" > "$tmp/st"
	a=$(sed -n 's/^achieved_hz: //p' "$tmp/st")
	# 0 in the first wall second, and once the replay has finished
	[ "$(sed -n 's/^acquisition: //p' "$tmp/st")" = running ] && [ "$a" != 0 ] && break
	i=$((i + 1))
	[ $i -lt 100 ] || { echo "no achieved_hz while replaying"; cat "$tmp/st"; exit 1; }
	sleep 0.1
done
rig_tankd_stop
grep -qx "rate_hz: 100" "$tmp/st"
grep -qx "time_scale: 4" "$tmp/st" || { echo "paced replay's time_scale:"; grep time_scale "$tmp/st"; exit 1; }
awk -v a="$a" 'BEGIN { exit !(a >= 50 && a <= 200) }' ||
	{ echo "paced replay's achieved_hz $a is not about its rate_hz 100"; exit 1; }
echo "tankd replay at rate 4: time_scale 4, achieved_hz $a"
