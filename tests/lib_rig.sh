# tests/lib_rig.sh - sourced by the tankd shell tests: their scratch directory, starting tankd and
# waiting for its socket, and the demo rig's three standard inputs, so
# every test does both, and names the calibration records, the same way.
#
# rig_channels: speed on input 0, drag on 1, trim on 2, each with the
# committed calibration record of calib/ (tests set calib_dir to it).
rig_channels() {
	cat <<RIG
[channel speed]
channel = 0
quantity = speed
calib = speed6-2026-12-12
[channel drag]
channel = 1
quantity = drag
calib = lc50n-2026-12-12
[channel trim]
channel = 2
quantity = trim
calib = incl15-2026-12-12
RIG
}

# rig_tmp NAME: a scratch directory /tmp/NAME.XXXXXX in $tmp, and $pid
# (the tankd rig_tankd_start starts) cleared; at exit that tankd gets
# SIGTERM and $tmp is removed.  The prologue of the tankd tests.
rig_tmp() {
	tmp=$(mktemp -d "/tmp/$1.XXXXXX")
	pid=
	trap rig_cleanup EXIT
}
rig_cleanup() {
	[ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null
	rm -rf "$tmp"
}

# rig_tankd_start CONF LOG SOCKET: tankd -d -f CONF in the background (its
# pid in $pid, stderr in LOG), back once it answers `tank status` on SOCKET
# (not once SOCKET exists: a killed tankd leaves its socket behind); if
# tankd exits or 10 s pass first, LOG goes to stderr and the test fails.
rig_tankd_start() {
	"$BIN/tankd" -d -f "$1" > /dev/null 2> "$2" &
	pid=$!
	i=0
	while ! "$BIN/tank" status --socket "$3" > /dev/null 2>&1; do
		i=$((i + 1))
		[ $i -lt 100 ] && kill -0 "$pid" 2>/dev/null || { cat "$2" >&2; exit 1; }
		sleep 0.1
	done
}

# rig_sim_tankd: in $tmp (rig_tmp's), the sim at 200 Hz and time scale 10
# with the rig's channels into tank.db, tankd started on tankd.sock
# (TANK_SOCKET exported, its log tankd.log); $T is tank.  The daemon of
# the tests that drive runs and look at what tankd says of them.
rig_sim_tankd() {
	cp "$TOP/tests/data/response.csv" "$tmp/"
	cat > "$tmp/tankd.conf" <<CONF
[daq]
source = sim
rate_hz = 200
buffer_s = 300
[storage]
database = tank.db
calib_dir = $TOP/calib
[control]
socket = tankd.sock
[sim]
response = response.csv
time_scale = 10
$(rig_channels)
CONF
	rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
	export TANK_SOCKET="$tmp/tankd.sock"
	T="$BIN/tank"
}

# rig_channels_max: the most a config may hold, DAQ_MAX_CHANNELS (16)
# channels named at the longest a name may be (31 characters), inputs 0..15;
# the first three are the rig's speed, drag and trim with their records, the
# rest strain in volts.  rig_channel_name I prints channel I's name.
rig_channel_name() {
	printf 'ch%02d_strain_gauge_full_bridge_x' "$1"
}
rig_channels_max() {
	set -- speed:speed6-2026-12-12 drag:lc50n-2026-12-12 trim:incl15-2026-12-12
	_rig_i=0
	while [ $_rig_i -lt 16 ]; do
		echo "[channel $(rig_channel_name $_rig_i)]"
		echo "channel = $_rig_i"
		if [ $# -gt 0 ]; then
			echo "quantity = ${1%%:*}"
			echo "calib = ${1#*:}"
			shift
		else
			echo "quantity = strain"
		fi
		_rig_i=$((_rig_i + 1))
	done
}
