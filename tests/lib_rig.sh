# tests/lib_rig.sh - sourced by the tankd shell tests: their scratch directory, starting tankd and
# waiting for its socket, stopping it, the sim configuration and the demo
# rig's three standard inputs, and polling tankd for a state, so every test
# does these, and names the calibration records, the same way.
#
# rig_channels [NAME...]: speed on input 0, drag on 1, trim on 2, each with
# the committed calibration record of calib/ (tests set calib_dir to it);
# with NAMEs, only those (in the order given), so a test that records
# speed and drag alone still writes them as every other test does.  A
# name it does not know ends the test (exit 1), not the function: the
# tests call it in '{ rig_sim_conf ... && rig_channels; } > FILE', where
# set -e does not act on a failure, so a typo left a short configuration
# and the test went on; so does rig_sim_conf's unknown KEY.
rig_channels() {
	[ $# -gt 0 ] || set -- speed drag trim
	for _rig_ch; do
		case $_rig_ch in
		speed) printf '[channel speed]\nchannel = 0\nquantity = speed\ncalib = speed6-2026-12-12\n' ;;
		drag) printf '[channel drag]\nchannel = 1\nquantity = drag\ncalib = lc50n-2026-12-12\n' ;;
		trim) printf '[channel trim]\nchannel = 2\nquantity = trim\ncalib = incl15-2026-12-12\n' ;;
		*) echo "rig_channels: no rig channel '$_rig_ch'" >&2; exit 1 ;;
		esac
	done
}

# rig_sim_conf [KEY=VALUE...]: the [daq] to [sim] sections of a sim
# source's configuration on stdout (the channels and any [debug] are the
# caller's to append).  rate_hz 200, database tank.db, socket tankd.sock and
# time_scale 10 unless a KEY=VALUE says otherwise; buffer_s,
# commit_interval_s, calib_max_age_days and zero_s (section [tank]) only
# where given, so a test that leaves tankd's default leaves it still
# (time_scale= with no value leaves the sim's).  The sim reads
# response.csv from the directory tankd starts in.
rig_sim_conf() {
	_rig_daq="rate_hz = 200" _rig_db=tank.db _rig_age='' _rig_sock=tankd.sock
	_rig_tank='' _rig_scale="
time_scale = 10"
	for _rig_kv; do
		_rig_v=${_rig_kv#*=}
		case $_rig_kv in
		rate_hz=*) _rig_daq="rate_hz = $_rig_v" ;;
		commit_interval_s=* | buffer_s=*) _rig_daq="$_rig_daq
${_rig_kv%%=*} = $_rig_v" ;;
		database=*) _rig_db=$_rig_v ;;
		calib_max_age_days=*) _rig_age="
calib_max_age_days = $_rig_v" ;;
		socket=*) _rig_sock=$_rig_v ;;
		zero_s=*) _rig_tank="
[tank]
zero_s = $_rig_v" ;;
		time_scale=*) _rig_scale=${_rig_v:+"
time_scale = $_rig_v"} ;;
		*) echo "rig_sim_conf: '$_rig_kv' is no key it writes" >&2; exit 1 ;;
		esac
	done
	cat <<CONF
[daq]
source = sim
$_rig_daq
[storage]
database = $_rig_db
calib_dir = $TOP/calib$_rig_age
[control]
socket = $_rig_sock$_rig_tank
[sim]
response = response.csv$_rig_scale
CONF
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
	# a tankd already gone (the failure the test is ending on, often): the
	# kill's failure must not end the trap under set -e before the rm
	[ -z "$pid" ] || kill -TERM "$pid" 2>/dev/null || :
	rm -rf "$tmp"
}

# rig_tankd_start CONF LOG SOCKET [OPTION...]: tankd -d [OPTION...] -f
# CONF in the background (its pid in $pid, stderr in LOG), back once it
# answers `tank status` on SOCKET (not once SOCKET exists: a killed tankd
# leaves its socket behind); if tankd exits or 10 s pass first, LOG goes
# to stderr and the test fails.
rig_tankd_start() {
	_rig_conf=$1 _rig_log=$2 _rig_sock=$3
	shift 3
	"$BIN/tankd" -d "$@" -f "$_rig_conf" > /dev/null 2> "$_rig_log" &
	pid=$!
	i=0
	while ! "$BIN/tank" status --socket "$_rig_sock" > /dev/null 2>&1; do
		i=$((i + 1))
		[ $i -lt 100 ] && kill -0 "$pid" 2>/dev/null || { cat "$_rig_log" >&2; exit 1; }
		sleep 0.1
	done
}

# rig_tankd_stop: SIGTERM to the tankd rig_tankd_start started, waited
# for, $pid cleared; returns tankd's exit status (0 from a clean stop).  A
# tankd already gone (it exited on its own, whatever its status) ends the
# test, exit 1: called as `rig_tankd_stop || fail ...`, set -e is off in
# here, and wait alone would take a tankd that left with 0 before it was
# told to for a clean stop (the shell has reaped it: kill fails, wait
# still gives its status), where the bare kill under set -e that the
# tests wrote out failed.
rig_tankd_stop() {
	kill -TERM "$pid" || {
		echo "rig_tankd_stop: tankd (pid $pid) was gone before its SIGTERM" >&2
		exit 1
	}
	_rig_st=0
	wait "$pid" || _rig_st=$?
	pid=
	return $_rig_st
}

# rig_until TRIES PAUSE_S COMMAND...: COMMAND run until it succeeds, at
# most TRIES times with PAUSE_S between; returns 1 if it never did, the
# caller saying what did not come (and what it saw).
rig_until() {
	_rig_tries=$1 _rig_pause=$2
	shift 2
	_rig_n=0
	until "$@"; do
		_rig_n=$((_rig_n + 1))
		[ $_rig_n -lt "$_rig_tries" ] || return 1
		sleep "$_rig_pause"
	done
}

# rig_state: tankd's state as `tank status` says it (idle, opening,
# recording, closing), on $TANK_SOCKET or on the --socket given after it.
rig_state() {
	"$BIN/tank" status "$@" | sed -n "s/^state: //p"
}

# rig_state_is STATE [--socket S]: whether tankd is in STATE now, for
# rig_until.
rig_state_is() {
	_rig_want=$1
	shift
	[ "$(rig_state "$@")" = "$_rig_want" ]
}

# rig_sim_tankd: in $tmp (rig_tmp's), the sim at 200 Hz and time scale 10
# with the rig's channels into tank.db, tankd started on tankd.sock
# (TANK_SOCKET exported, its log tankd.log); $T is tank.  The daemon of
# the tests that drive runs and look at what tankd says of them.
rig_sim_tankd() {
	cp "$TOP/tests/data/response.csv" "$tmp/"
	{ rig_sim_conf buffer_s=300 && rig_channels; } > "$tmp/tankd.conf"
	rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
	export TANK_SOCKET="$tmp/tankd.sock"
	T="$BIN/tank"
}

# rig_calib_speed6_new: in the current directory, cal/ holding calib/'s
# records and speed6-new, the tachometer speed6 fitted again from its
# points with 1 % more volts, and TANK_CALIB_DIR exported to it: a record
# that gives every run another measured speed, for the calib apply tests.
rig_calib_speed6_new() {
	mkdir cal
	cp "$TOP"/calib/*.cal cal/
	awk -F, 'BEGIN { OFS = "," } /^#/ || $1 == "applied" { print; next }
	    { $2 = sprintf("%.5f", $2 * 1.01); print }' "$TOP/calib/points/speed6-2026-12-12.csv" > sp.csv
	"$BIN/tank" calib fit sp.csv --instrument speed6 --date 2026-12-12 --out cal/speed6-new.cal > /dev/null
	export TANK_CALIB_DIR="$PWD/cal"
}

# rig_private_mounts FLAG: the test ($0) run again in a private mount
# namespace (unshare -m as root, unshare -rm where user namespaces are
# allowed), FLAG=1 in its environment telling that run it is inside, so it
# may mount a small file system of its own; back at once where FLAG is 1
# already, and exit 77 (skipped) where no such namespace is to be had.
rig_private_mounts() {
	eval "_rig_inner=\${$1:-}"
	[ "$_rig_inner" != 1 ] || return 0
	export "$1=1" BIN TOP
	if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
		exec unshare -m sh "$0"
	elif unshare -rm true 2>/dev/null; then
		exec unshare -rm sh "$0"
	fi
	echo "no private mount namespace here (unshare -m / -rm refused): cannot make a small file system"
	exit 77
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
