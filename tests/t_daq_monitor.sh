#!/bin/sh
# t_daq_monitor.sh - tank status and tank monitor against a tankd at the
# config's limits: 16 channels (the most allowed) of 31-character names
# (the longest), three of them calibrated, and a database path of over
# 460 characters, 430 of them quotes (each sent escaped).  The status
# reply is then about 2 KiB; every field of it arrives whole: all
# 16 names, units and values, the database path, the rate, lag and run
# fields, and monitor prints each name whole and no "(null)".  One
# channel more, or a name one character longer, is refused by tankd -n
# naming the file and the section.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_monitor
q() { i=0; while [ $i -lt "$1" ]; do printf '"'; i=$((i + 1)); done; }
# the config sits two directories of 150 quotes down; the database, relative
# to it, one more of 130 (a config line holds at most 199 characters)
dir="$tmp/$(q 150)/$(q 150)"
mkdir -p "$dir/$(q 130)"
cp "$TOP/tests/data/response.csv" "$dir/"
conf() {
	cat <<CONF
[daq]
source = sim
rate_hz = 200
buffer_s = 300
[storage]
database = $(q 130)/tank.db
calib_dir = $TOP/calib
[control]
socket = $tmp/tankd.sock
[tank]
zero_s = 0.2
[sim]
response = response.csv
time_scale = 20
CONF
	rig_channels_max
}
conf > "$dir/tankd.conf"
db="$dir/$(q 130)/tank.db"
[ ${#db} -ge 460 ] || { echo "database path only ${#db} characters"; exit 1; }

# the limits themselves: one channel more, one character more, refused
# (in $tmp: a message names the file, and a path of 300 quotes would not show whole)
{ conf; printf '[channel extra]\nchannel = 16\nquantity = strain\n'; } > "$tmp/c17.conf"
if "$BIN/tankd" -n -f "$tmp/c17.conf" 2> "$tmp/err"; then echo "17 channels accepted"; exit 1; fi
grep -q "c17.conf:[0-9]*: channel extra: more than 16 channels" "$tmp/err" || { cat "$tmp/err"; exit 1; }
conf | sed 's/^\[channel ch15_strain_gauge_full_bridge_x\]/[channel ch15_strain_gauge_full_bridge_xy]/' \
	> "$tmp/c32.conf"
if "$BIN/tankd" -n -f "$tmp/c32.conf" 2> "$tmp/err"; then echo "32-character name accepted"; exit 1; fi
grep -q "c32.conf:[0-9]*: channel ch15_strain_gauge_full_bridge_xy: .*at most 31" "$tmp/err" ||
	{ cat "$tmp/err"; exit 1; }

"$BIN/tankd" -n -f "$dir/tankd.conf" 2> "$tmp/n.out"
grep -q "configuration OK (16 channels" "$tmp/n.out" || { cat "$tmp/n.out"; exit 1; }
rig_tankd_start "$dir/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
export TANK_SOCKET="$tmp/tankd.sock"
T="$BIN/tank"

names=$(i=0; while [ $i -lt 16 ]; do [ $i -gt 0 ] && printf ,; rig_channel_name $i; i=$((i + 1)); done)
# every field whole; values come once the first scan is in
check_status() {
	$T status > "$tmp/status"
	grep -qx "names: $names" "$tmp/status" || { echo "names cut:"; grep names "$tmp/status"; exit 1; }
	grep -qx "units: m/s,N,deg,V,V,V,V,V,V,V,V,V,V,V,V,V" "$tmp/status" ||
		{ echo "units:"; grep units "$tmp/status"; exit 1; }
	grep -qx "database: $db" "$tmp/status" || { echo "database missing or cut"; exit 1; }
	grep -q "^values: \([^,]*,\)\{15\}[^,]*$" "$tmp/status" || { echo "values:"; cat "$tmp/status"; exit 1; }
	grep -q "^commit_lag_s: [0-9]" "$tmp/status" || { echo "commit_lag_s missing"; exit 1; }
}
check_monitor() {
	$T monitor --once > "$tmp/mon"
	if grep -q "(null)" "$tmp/mon"; then echo "monitor prints (null):"; cat "$tmp/mon"; exit 1; fi
	i=0
	while [ $i -lt 16 ]; do
		grep -q "^  $(rig_channel_name $i) " "$tmp/mon" ||
			{ echo "monitor lacks channel $i whole:"; cat "$tmp/mon"; exit 1; }
		i=$((i + 1))
	done
	[ "$(grep -c "^  ch[0-9][0-9]_" "$tmp/mon")" = 16 ] || { cat "$tmp/mon"; exit 1; }
	grep -q "commit lag [0-9.]* s" "$tmp/mon" || { echo "monitor lag:"; cat "$tmp/mon"; exit 1; }
}
sleep 0.3
check_status
check_monitor
# with a run open the run's seven fields join the reply, still whole
$T session new --tank t > /dev/null
# (open-ended: it is still open when status and monitor ask, however slow the machine)
$T run start --zero > /dev/null
check_status
grep -q "^kind: zero$" "$tmp/status" && grep -q "^max_scans: 0$" "$tmp/status" ||
	{ echo "run fields:"; cat "$tmp/status"; exit 1; }
check_monitor
grep -q "  run 1 (seq 1, zero) [0-9]* scans, 0 lost" "$tmp/mon" || { cat "$tmp/mon"; exit 1; }
$T run stop | grep -q "^run 1 ok: [0-9]* scans, 0 lost"
check_status
grep -q "^last_status: ok$" "$tmp/status"
# achieved_hz is in stream time, beside rate_hz: 200 Hz at time_scale 20, where
# scans per wall second said 4000 (within a factor 2 either way: the window is
# a wall second of a loaded machine's loop; the old figure is 20 times over)
i=0
while a=$(sed -n 's/^achieved_hz: //p' "$tmp/status"); [ -z "$a" ] || [ "$a" = 0 ]; do
	i=$((i + 1))
	[ $i -lt 100 ] || { echo "achieved_hz still '$a'"; exit 1; }
	sleep 0.1
	$T status > "$tmp/status"
done
awk -v a="$a" 'BEGIN { exit !(a >= 100 && a <= 400) }' ||
	{ echo "achieved_hz $a for a 200 Hz stream at time_scale 20"; exit 1; }
$T monitor --once | grep -q "^rate 200 Hz (achieved [0-9.e+]* in stream time), time scale 20," ||
	{ echo "monitor's rate line:"; $T monitor --once; exit 1; }
echo "ok: 16 channels of 31 characters, every status field whole ($(wc -c < "$tmp/status") bytes shown)"
