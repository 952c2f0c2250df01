#!/bin/sh
# t_daq_kill.sh - kill -9 of tankd during a run: the database passes
# PRAGMA integrity_check, every block committed before the kill is there
# unchanged, and after a restart the run is "interrupted" (with an event,
# its scan count the scans actually stored) while nothing committed is
# touched.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
tmp=$(mktemp -d /tmp/t_daq_kill.XXXXXX)
pid=
cleanup() {
	[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null
	rm -rf "$tmp"
}
trap cleanup EXIT
cp "$TOP/tests/data/response.csv" "$tmp/"
cat > "$tmp/tankd.conf" <<CONF
[daq]
source = sim
rate_hz = 500
commit_interval_s = 0.5
buffer_s = 300
[storage]
database = tank.db
[control]
socket = tankd.sock
[sim]
response = response.csv
time_scale = 10
[channel speed]
channel = 0
quantity = speed
[channel drag]
channel = 1
quantity = drag
CONF
# start N: tankd's Nth start (its log tankd.N.log)
start() { rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.$1.log" "$tmp/tankd.sock"; }
blocks() {
	sqlite3 "$tmp/tank.db" "SELECT run_id, channel_idx, first_scan, n, crc32, hex(raw) FROM blocks ORDER BY 1, 2, 3"
}
export TANK_SOCKET="$tmp/tankd.sock"
start 1
"$BIN/tank" session new > /dev/null
"$BIN/tank" run start --zero --duration 0.2 > /dev/null
"$BIN/tank" run wait > /dev/null
"$BIN/tank" run start --speed 2 > /dev/null
sleep 1.5
blocks > "$tmp/before"
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
pid=
[ "$(wc -l < "$tmp/before")" -gt 10 ] || { echo "too few blocks committed"; exit 1; }
sqlite3 "$tmp/tank.db" "PRAGMA integrity_check" | grep -qx ok
blocks > "$tmp/after"
# every block seen committed before the kill is there, byte for byte
# (comm wants both lists in its own collation's order; the query's is
# numeric, first_scan 1000 before 200, and an unsorted input can hide a
# missing line)
LC_ALL=C sort "$tmp/before" > "$tmp/before.sorted"
LC_ALL=C sort "$tmp/after" > "$tmp/after.sorted"
if [ -n "$(LC_ALL=C comm -23 "$tmp/before.sorted" "$tmp/after.sorted")" ]; then
	echo "committed blocks lost"; exit 1
fi
sqlite3 "$tmp/tank.db" "SELECT status FROM runs WHERE id = 2" | grep -qx open

start 2
sqlite3 "$tmp/tank.db" "SELECT status FROM runs WHERE id = 2" | grep -qx interrupted
sqlite3 "$tmp/tank.db" "SELECT status FROM runs WHERE id = 1" | grep -qx ok
sqlite3 "$tmp/tank.db" "SELECT scan_count = (SELECT sum(n) FROM blocks WHERE run_id = 2 AND channel_idx = 0) FROM runs WHERE id = 2" | grep -qx 1
sqlite3 "$tmp/tank.db" "SELECT count(*) FROM events WHERE run_id = 2 AND kind = 'interrupted'" | grep -qx 1
blocks > "$tmp/restarted"
cmp "$tmp/after" "$tmp/restarted"
# the restarted daemon records on
"$BIN/tank" run start --speed 1 --duration 1 > /dev/null
"$BIN/tank" run wait | grep -q "ok: 500 scans"
kill -TERM "$pid"
wait "$pid"
pid=
sqlite3 "$tmp/tank.db" "PRAGMA integrity_check" | grep -qx ok
echo "ok: $(wc -l < "$tmp/before") blocks committed before kill -9 survived"
