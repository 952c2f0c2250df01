#!/bin/sh
# t_demo_conf.sh - make demo's tankd configuration (daq/demo/tankd.conf)
# as it will be run long after its calibration records were made: the
# records re-dated to 2000-01-01, one zero record and one short run.
# The demo's simulated instruments do not age, so its runs carry no
# "calibration" event however old the records are; the same config with
# the age check left at its default records one such event a channel, so
# this test sees the difference (it would have failed for every demo run
# a week after 2026-12-12 before the demo disabled the check).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_demo_conf
mkdir "$tmp/calib"
for f in "$TOP"/calib/*.cal; do
	sed 's/^date = .*/date = 2000-01-01/' "$f" > "$tmp/calib/${f##*/}"
done
grep -q "^date = 2000-01-01" "$tmp/calib/lc50n-2026-12-12.cal"
cp "$TOP/tests/data/response.csv" "$tmp/"

# one session of one zero record, with config $2 in directory $1; the
# number of calibration events stored is left in $1/n (not printed: in a
# command substitution a failure would leave tankd running)
session() {
	dir=$1
	mkdir "$dir"
	cp "$2" "$dir/tankd.conf"
	cp "$tmp/response.csv" "$dir/"
	"$BIN/tankd" -n -f "$dir/tankd.conf" 2> "$dir/n.out" || { cat "$dir/n.out" >&2; exit 1; }
	rig_tankd_start "$dir/tankd.conf" "$dir/tankd.log" "$dir/tankd.sock"
	export TANK_SOCKET="$dir/tankd.sock"
	"$BIN/tank" session new --tank t --model m --water-temp 18 > /dev/null
	"$BIN/tank" run start --zero --duration 1 > /dev/null
	"$BIN/tank" run wait | grep -q "ok: 200 scans, 0 lost" || { cat "$dir/tankd.log" >&2; exit 1; }
	rig_tankd_stop
	sqlite3 "$dir/tank.db" "SELECT count(*) FROM events WHERE kind = 'calibration'" > "$dir/n"
}

# the demo's config with only its calibration directory moved
sed "s|^calib_dir = .*|calib_dir = $tmp/calib|" "$TOP/daq/demo/tankd.conf" > "$tmp/demo.conf"
grep -q "^calib_dir = $tmp/calib$" "$tmp/demo.conf"
session "$tmp/demo" "$tmp/demo.conf"
n=$(cat "$tmp/demo/n")
[ "$n" = 0 ] || { echo "the demo's config recorded $n calibration events"; exit 1; }

# the control: the same with the age check at its default (7 days)
grep -v "^calib_max_age_days" "$tmp/demo.conf" > "$tmp/lab.conf"
session "$tmp/lab" "$tmp/lab.conf"
n=$(cat "$tmp/lab/n")
[ "$n" = 3 ] || { echo "with the default age check: $n calibration events, not 3"; exit 1; }
