#!/bin/sh
# t_longpath.sh - files deep in a tree (a network share's, ~430 characters
# of directories): each tool opens them, and every message names the whole
# path.  Before: struct util_err cut a file name at 255 characters, and a
# "key = value" line longer than inih's 199 characters was a syntax error,
# so a tankd config could not name such a database, and tank calib fit
# wrote a record naming its points file that it then refused to read back.
# The control socket stays bounded by sun_path (108 bytes): a longer one is
# refused, naming the key, not cut; so are a config's paths past 511 bytes.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_longpath
D=$tmp
for i in 1 2 3 4 5 6 7 8 9 10 11 12; do
	D=$D/segment_of_a_network_share_path_$i
done
mkdir -p "$D"
[ ${#D} -gt 400 ] || { echo "tree only ${#D} characters deep"; exit 1; }
T="$BIN/tank"
fail() { echo "$1"; [ -f "$tmp/err" ] && cat "$tmp/err"; exit 1; }
# names_whole FILE: stderr ($tmp/err) names FILE, whole, before a ':'
names_whole() { grep -qF "$1:" "$tmp/err" || fail "$1 not named whole"; }

# a vehicle file: loads, and its error names it whole (with both lines)
cp "$TOP/model/vehicles/aamv.ini" "$D/v.ini"
$T predict --vehicle "$D/v.ini" --speed 5 > /dev/null 2> "$tmp/err" || fail "vehicle refused"
sed 's/^mass_kg = 6600/mass_kg = 6600\nmass_kg = 7000/' "$TOP/model/vehicles/aamv.ini" > "$D/v2.ini"
if $T predict --vehicle "$D/v2.ini" --speed 5 > /dev/null 2> "$tmp/err"; then fail "key twice taken"; fi
names_whole "$D/v2.ini"
grep -qF "$D/v2.ini:22: mass_kg: given twice in [hull] (line 21 too)" "$tmp/err" || fail "vehicle message"

# calibration points: the fit works (its record names the points file on one
# long line), the record reads back, and a bad points file is named whole
cp "$TOP/calib/points/lc50n-2026-12-12.csv" "$D/p.csv"
mkdir -p "$tmp/cal"
$T calib fit "$D/p.csv" --instrument lc50n --date 2026-12-12 --out "$tmp/cal/lc50n-long.cal" \
    > /dev/null 2> "$tmp/err" || fail "fit of a deep points file refused"
grep -qxF "points_file = $D/p.csv" "$tmp/cal/lc50n-long.cal" || fail "points_file not whole"
$T calib show lc50n-long --dir "$tmp/cal" > /dev/null 2> "$tmp/err" || fail "record not read back"
sed '3a # unit = kN' "$TOP/calib/points/lc50n-2026-12-12.csv" > "$D/p2.csv"
if $T calib fit "$D/p2.csv" --instrument lc50n --out "$tmp/cal/x.cal" 2> "$tmp/err"; then
	fail "points meta twice taken"
fi
names_whole "$D/p2.csv"

# a database: read through the long path; a broken one is named whole
cp "$TOP/tests/data/session.db" "$D/rec.db"
$T runs --db "$D/rec.db" > "$tmp/runs" 2> "$tmp/err" || fail "database refused"
grep -q "first run, calm water" "$tmp/runs" || fail "runs not listed"
printf 'not a database\n%01000d\n' 0 > "$D/bad.db"
if $T runs --db "$D/bad.db" 2> "$tmp/err"; then fail "bad database taken"; fi
names_whole "$D/bad.db"

# tankd: a config in the tree, its database there too (a line of 430+
# characters), recording a run; a bad key names the config whole
cp "$TOP/tests/data/response.csv" "$tmp/"
cat > "$D/tankd.conf" <<CONF
[daq]
source = sim
rate_hz = 200
commit_interval_s = 1
buffer_s = 300
[storage]
database = $D/tank.db
calib_dir = $TOP/calib
[control]
socket = $tmp/tankd.sock
[sim]
response = $tmp/response.csv
time_scale = 50
$(rig_channels)
CONF
"$BIN/tankd" -n -f "$D/tankd.conf" 2> "$tmp/err" || fail "deep config refused"
grep -q "configuration OK" "$tmp/err" || fail "config not OK"
rig_tankd_start "$D/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
export TANK_SOCKET="$tmp/tankd.sock"
$T session new --tank t --model m --water-temp 17 > /dev/null
$T run start --zero --duration 0.5 > /dev/null
$T run wait | grep -q "ok: 100 scans, 0 lost" || fail "zero record"
rig_tankd_stop || fail "tankd exit"
[ "$(sqlite3 "$D/tank.db" "SELECT count(*) FROM runs WHERE status = 'ok'")" = 1 ] ||
	fail "run not stored in the deep database"
sed 's/^rate_hz = 200/rate_hz = fast/' "$D/tankd.conf" > "$D/bad.conf"
if "$BIN/tankd" -n -f "$D/bad.conf" 2> "$tmp/err"; then fail "bad config taken"; fi
grep -qF "$D/bad.conf:3: daq.rate_hz:" "$tmp/err" || fail "config message"

# the socket: sun_path holds 107 bytes; a longer path is refused, not cut
sed "s|^socket = .*|socket = $D/tankd.sock|" "$D/tankd.conf" > "$D/sock.conf"
if "$BIN/tankd" -n -f "$D/sock.conf" 2> "$tmp/err"; then fail "long socket taken"; fi
grep -qF "$D/sock.conf:10: control.socket: longer than a UNIX socket path may be" "$tmp/err" ||
	fail "socket message"
if $T status --socket "$D/tankd.sock" 2> "$tmp/err"; then fail "client took a long socket"; fi
grep -qF "socket path too long: $D/tankd.sock" "$tmp/err" || fail "client socket message"
# relative paths in a config read from a working directory past 511 bytes:
# the config's directory stayed relative ("tank.db"), and tankd, once
# daemon(3) had gone to /, opened /tank.db; now the whole name is made or
# the path refused, naming the key
E=$D
for i in 1 2 3 4 5; do E=$E/and_deeper_still_$i; done
[ ${#E} -gt 512 ] || fail "working directory only ${#E} bytes"
mkdir -p "$E"
sed "s|^database = .*|database = tank.db|" "$D/tankd.conf" > "$E/rel.conf"
(cd "$E" && "$BIN/tankd" -n -f rel.conf) 2> "$tmp/err" && fail "relative database taken"
grep -qF "rel.conf:7: storage.database: path too long" "$tmp/err" || fail "relative path message"
echo "ok: files ${#D}+ characters deep opened and named whole"
