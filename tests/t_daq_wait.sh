#!/bin/sh
# t_daq_wait.sh - runs.wait_s, the calm-water wait tankd stores with a run,
# counts from the close of the run before it, whoever closed it: a run
# stopped by hand (tank run stop) counts as much as one that closed itself
# (--duration).  Sim source at 200 Hz, time scale 10.
#
# Two checks, each a run of about 10 s of stream time stopped by hand and
# the next run started at once (a few round trips, well under 5 s of
# stream time even on a loaded machine):
#  1. a session whose every run is stopped by hand: the second run has a
#     wait (it had none: only closes tankd made itself were counted);
#  2. after a self-closed zero record: the wait of the run after the
#     stopped one is shorter than half of it (it was counted from the
#     zero record, so it held the stopped run's length and its wait too).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_wait
cp "$TOP/tests/data/response.csv" "$tmp/"
{
	rig_sim_conf commit_interval_s=1 buffer_s=300 zero_s=0.5 && rig_channels speed drag
} > "$tmp/tankd.conf"
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
export TANK_SOCKET="$tmp/tankd.sock" TANK_DB="$tmp/tank.db"
T="$BIN/tank"
q() { sqlite3 "$tmp/tank.db" "$1"; }
# run id's wait_s, or NULL
wait_of() { q "SELECT coalesce(wait_s, 'NULL') FROM runs WHERE id = $1"; }
# run id's length in stream seconds
len_of() { q "SELECT scan_count * scan_period_ns * 1e-9 FROM runs WHERE id = $1"; }
fail() { echo "$1"; q "SELECT id, kind, status, scan_count, wait_s FROM runs"; exit 1; }

$T session new --tank t --model m --water-temp 17 > /dev/null

# 1: every run stopped by hand
$T run start --speed 1 > /dev/null
sleep 1
$T run stop > /dev/null
$T run start --speed 1 > /dev/null
sleep 0.3
$T run stop > /dev/null
w=$(wait_of 2); l=$(len_of 1)
[ "$w" != NULL ] || fail "run 2 after run 1 stopped by hand: no wait_s"
awk -v w="$w" -v l="$l" 'BEGIN { exit !(w >= 0 && l > 5 && w < l / 2) }' ||
	fail "run 2: wait_s $w after a run of $l s"

# 2: a self-closed zero record, a run stopped by hand, the next at once
$T run start --zero --duration 0.5 > /dev/null
$T run wait | grep -q "ok: 100 scans, 0 lost"
$T run start --speed 1 > /dev/null
sleep 1
$T run stop > /dev/null
$T run start --zero --duration 0.5 > /dev/null
$T run wait | grep -q "ok: 100 scans, 0 lost"
w=$(wait_of 5); l=$(len_of 4)
[ "$w" != NULL ] || fail "run 5: no wait_s"
awk -v w="$w" -v l="$l" 'BEGIN { exit !(w >= 0 && l > 5 && w < l / 2) }' ||
	fail "run 5: wait_s $w after a run of $l s stopped by hand"
echo "ok: waits $(wait_of 2) s and $w s after runs of $(len_of 1) s and $l s stopped by hand"
