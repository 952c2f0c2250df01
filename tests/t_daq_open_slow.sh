#!/bin/sh
# t_daq_open_slow.sh - tank run start, when tankd's writer takes longer
# than tank's reply timeout to store the run's opening (the close of the
# run before still being written: a slow disk), asks tankd's status and,
# tankd still opening the run, says so and waits for the reply: it said
# "no reply from tankd" after 30 s and exited 1 while tankd went on to
# record the run.
#
# The writer sleeps 3 s after every close ([debug] writer_delay_ms), tank
# waits 1 s for a reply ($TANK_REPLY_TIMEOUT_S, standing in for the 30 s a
# disk slower than that exceeds): run 2, started while run 1's close is
# being written, is answered after about 3 s, with the note on stderr.
#
# So do tank run stop (answered once the close is stored) and tank session
# new (queued behind a close being written), which said "no reply from
# tankd" and exited 1 while tankd closed run 3 and made session 2: run 3's
# stop and a session new behind run 4's close are answered, the note once.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_open_slow
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
{
	rig_sim_conf buffer_s=600 && rig_channels && printf '[debug]\nwriter_delay_ms = 3000\n'
} > tankd.conf
export TANK_SOCKET="$tmp/tankd.sock"
T="$BIN/tank"
rig_tankd_start tankd.conf tankd.log tankd.sock
$T session new --tank t --model m > /dev/null
$T run start --zero --duration 1 > /dev/null	# run 1: its close holds the writer 3 s
rig_until 500 0.02 rig_state_is closing || { echo "run 1 never closing"; exit 1; }
if ! TANK_REPLY_TIMEOUT_S=1 $T run start --zero --duration 1 > out 2> err; then
	echo "run start failed:"; cat err; exit 1
fi
grep -q '^run 2 (seq 2, zero) started$' out || { cat out err; exit 1; }
grep -q "run start: no reply in 1 s, but tankd took the request and its writer is still storing" err ||
	{ echo "no note of the wait:"; cat err; exit 1; }
[ "$(wc -l < err)" = 1 ] || { echo "the note more than once:"; cat err; exit 1; }
$T run wait --run 2 | grep -q '^run 2 ok: 200 scans, 0 lost$'
note="no reply in 1 s, but tankd took the request and its writer is still storing (state closing"

$T run start --speed 1 | grep -q '^run 3 ' || { echo "run 3 not started"; exit 1; }
if ! TANK_REPLY_TIMEOUT_S=1 $T run stop > out 2> err; then
	echo "run stop failed:"; cat err; exit 1
fi
grep -q '^run 3 ok: ' out || { cat out err; exit 1; }
grep -qF "run stop: $note" err && [ "$(wc -l < err)" = 1 ] || { echo "run stop:"; cat err; exit 1; }

$T run start --zero --duration 0.2 > /dev/null	# run 4: closes itself, its close holds the writer 3 s
rig_until 500 0.02 rig_state_is closing || { echo "run 4 never closing"; exit 1; }
if ! TANK_REPLY_TIMEOUT_S=1 $T session new --tank t2 > out 2> err; then
	echo "session new failed:"; cat err; exit 1
fi
grep -q '^session 2$' out || { cat out err; exit 1; }
grep -qF "session new: $note" err && [ "$(wc -l < err)" = 1 ] || { echo "session new:"; cat err; exit 1; }
echo "ok: run start, run stop and session new waited behind 3 s closes"
