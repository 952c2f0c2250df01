#!/bin/sh
# t_daq_session_slow.sh - tank session new, when tankd's writer takes
# longer than tank's reply timeout to store the session with no run
# before it (tankd otherwise idle), waits for the reply: status said only
# "state idle", so tank said "no reply from tankd" and exited 1 while
# tankd made the session, and --vehicle's text was not stored.  Status
# now says sessions_pending=N while the writer has sessions to store.
#
# The writer sleeps 3 s storing a session ([debug] session_delay_ms), tank
# waits 1 s for a reply ($TANK_REPLY_TIMEOUT_S, standing in for the 30 s).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_session_slow
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
{
	rig_sim_conf buffer_s=600 && rig_channels && printf '[debug]\nsession_delay_ms = 3000\n'
} > tankd.conf
export TANK_SOCKET="$tmp/tankd.sock"
T="$BIN/tank"
rig_tankd_start tankd.conf tankd.log tankd.sock
TANK_REPLY_TIMEOUT_S=1 $T session new --tank t --vehicle "$TOP/model/vehicles/aamv.ini" \
    > out 2> err &
bg=$!
pending() { $T status > st && grep -q '^sessions_pending: 1$' st; }
rig_until 100 0.02 pending || { echo "no sessions_pending in status"; cat st; exit 1; }
grep -q '^state: idle$' st || { echo "tankd not idle:"; cat st; exit 1; }
if ! wait $bg; then
	echo "session new failed:"; cat err; exit 1
fi
grep -q '^session 1$' out || { cat out err; exit 1; }
grep -qF "session new: no reply in 1 s, but tankd took the request and its writer is still storing (state idle, sessions pending 1" err &&
    [ "$(wc -l < err)" = 1 ] || { echo "session new's note:"; cat err; exit 1; }
sqlite3 tank.db "SELECT vehicle_ini FROM sessions WHERE id = 1" > veh
[ "$(wc -c < veh)" -gt 100 ] && grep -q '^mass_kg' veh || { echo "vehicle not stored"; exit 1; }
$T status > st
! grep -q '^sessions_pending' st || { echo "sessions_pending after the store:"; cat st; exit 1; }
echo "ok: session new waited behind a 3 s session store with tankd idle"
