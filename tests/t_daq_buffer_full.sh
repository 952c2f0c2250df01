#!/bin/sh
# t_daq_buffer_full.sh - what tankd's bounded buffer holds, and what
# `tank status` says of it, when the writer stops (the sim at 1 kHz, a
# 5 s buffer, a writer that sleeps a minute after its first commit,
# [debug] writer_delay_ms).
#
# Once scans are being lost:
#   - the buffer held its 5 s: at least 5,000 scans taken beyond those
#     committed.  Before, each of the sim's reads (about 12 scans) took a
#     slot of 256 of its own, and 242 scans were held (0.24 s);
#   - buffer_fill is 1.0000.  Before, it counted the slots kept for
#     operations too, and a full buffer read 0.28.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_buffer_full
# tankd would sleep out the writer's minute on SIGTERM
trap '[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
{
	rig_sim_conf rate_hz=1000 commit_interval_s=0.2 buffer_s=5 time_scale=1 && rig_channels &&
		printf '[debug]\nwriter_delay_ms = 60000\n'
} > tankd.conf
export TANK_SOCKET="$tmp/tankd.sock"
T="$BIN/tank"
rig_tankd_start tankd.conf tankd.log tankd.sock
$T session new --tank t > /dev/null
$T run start --speed 1 > /dev/null
field() { sed -n "s/^$1: //p" st; }
losing() { $T status > st && [ "$(field lost)" -gt 0 ] 2>/dev/null; }
rig_until 400 0.05 losing || { echo "FAIL: no scan lost in 20 s"; cat st; exit 1; }
$T status > st
held=$(($(field scans) - $(field lost) - $(field committed)))
echo "buffer full: $held scans held beyond the $(field committed) committed; buffer_fill $(field buffer_fill)"
[ "$held" -ge 5000 ] || { echo "FAIL: a 5 s buffer at 1 kHz held $held scans"; cat st; exit 1; }
[ "$(field buffer_fill)" = 1.0000 ] || { echo "FAIL: buffer_fill $(field buffer_fill) while scans are lost"; exit 1; }
