#!/bin/sh
# t_daq_badinput.sh - bad input to tankd and the acquisition commands:
# each refusal names the file, the line and the key (or the field), exits
# non-zero, and leaves stored data alone.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_badinput
cp "$TOP/tests/data/response.csv" "$TOP/tests/data/session.db" "$tmp/"
fails=0

# expect_fail WANT CMD...: CMD must exit non-zero and print WANT on stderr
# (its exit status left in $st)
expect_fail() {
	want=$1; shift
	st=0
	"$@" > "$tmp/out" 2> "$tmp/err" || st=$?
	if [ $st -eq 0 ]; then
		echo "accepted: $*"; fails=$((fails + 1)); return
	fi
	if ! grep -qF -- "$want" "$tmp/err"; then
		echo "for: $*"; echo "  wanted: $want"; echo "  got:    $(cat "$tmp/err")"
		fails=$((fails + 1))
	fi
}
# exit_is N WHAT: expect_fail's command exited N (1: the work failed, 2 usage)
exit_is() {
	[ "$st" -eq "$1" ] || { echo "$2 exited $st, not $1"; fails=$((fails + 1)); }
}

base='[sim]
response = response.csv
[channel drag]
channel = 1
quantity = drag'
conf() { printf '%s\n' "$1" > "$tmp/c.conf"; }
# where tankd -n's directory checks pass, for the cases past them
dirs="[storage]
database = $tmp/n.db
[control]
socket = $tmp/n.sock"
# a replay source: [replay] from line 4, its next key line 5
replay_conf() { conf "[daq]
source = replay
[replay]
$1
$dirs
[channel drag]
channel = 1
quantity = drag"; }

conf "$base
range = two"
expect_fail "c.conf:6: channel drag.range: not an integer: 'two'" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "$base
colour = red"
expect_fail "c.conf:6: channel drag.colour: unknown key" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[daq]
rate_hz = 1e9
$base"
expect_fail "c.conf:2: daq.rate_hz: 1e+09 is outside" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[daq]
on_overrun = pause
$base"
expect_fail "c.conf:2: daq.on_overrun: 'pause' is neither restart nor stop" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[control]
mode = 0777
$base"
expect_fail "c.conf:2: control.mode: 0777 gives other users access" "$BIN/tankd" -n -f "$tmp/c.conf"
# a socket group this machine does not have: -n refuses what start-up would
conf "[control]
mode = 0660
group = towtank-no-such-group
$base"
expect_fail "c.conf:3: control.group: no group 'towtank-no-such-group'" "$BIN/tankd" -n -f "$tmp/c.conf"
# a channel's calibration refused: the line of its calib (or unit) key,
# not of the [channel] header (they named line 3, calib = is on 6)
conf "$base
calib = no-such-cal"
expect_fail "c.conf:6: channel drag.calib: " "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[storage]
calib_dir = $TOP/calib
$base
calib = incl15-2026-12-12"
expect_fail "c.conf:8: channel drag.calib: [channel drag] measures drag but calibration incl15-2026-12-12 is for trim" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[storage]
calib_dir = $TOP/calib
$base
calib = lc50n-2026-12-12
unit = kgf"
expect_fail "c.conf:9: channel drag.unit: [channel drag] says kgf but calibration lc50n-2026-12-12 gives N" "$BIN/tankd" -n -f "$tmp/c.conf"
# a header the parser takes with other blanks than one ([channel  drag],
# [channeldrag]): its keys' lines and its own are still named (they were
# looked up as "[channel drag]", found nowhere: no line at all)
conf "[sim]
response = response.csv
[channel  drag]
channel = 1
quantity = drag
calib = no-such-cal"
expect_fail "c.conf:6: channel drag.calib: " "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[sim]
response = response.csv
[channeldrag]
quantity = drag"
expect_fail "c.conf:3: channel: [channel drag] needs channel = N" "$BIN/tankd" -n -f "$tmp/c.conf"
# one key weighed against another: the line of the key at fault (they
# named none), or that its value is the default
conf "[daq]
commit_interval_s = 2
buffer_s = 3
$base"
expect_fail "c.conf:3: daq.buffer_s: 3 s must hold at least two commit intervals (4 s)" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[daq]
commit_interval_s = 20
$base"
expect_fail "c.conf: daq.buffer_s: 30 s (the default) must hold at least two commit intervals (40 s)" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[daq]
rate_hz = 10
commit_interval_s = 0.05
$base"
expect_fail "c.conf:3: daq.commit_interval_s: 0.05 s is shorter than one scan at 10 Hz" "$BIN/tankd" -n -f "$tmp/c.conf"
# the directories tankd makes its files in: -n refuses what start-up would
conf "[storage]
database = $tmp/no-such-dir/tank.db
$base"
expect_fail "c.conf:2: storage.database: directory '$tmp/no-such-dir' of '$tmp/no-such-dir/tank.db': No such file or directory" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[storage]
database = $tmp/tank.db
[control]
socket = $tmp/response.csv/s.sock
$base"
expect_fail "c.conf:4: control.socket: '$tmp/response.csv' of '$tmp/response.csv/s.sock' is not a directory" "$BIN/tankd" -n -f "$tmp/c.conf"
# a unit with a ',' split the status reply's unit list one item too many:
# tank monitor refused every reply (shown one off before that)
mkdir "$tmp/cal"
sed 's/^unit = N$/unit = N,m/' "$TOP/calib/lc50n-2026-12-12.cal" > "$tmp/cal/lc50n-2026-12-12.cal"
conf "[storage]
calib_dir = $tmp/cal
$base
calib = lc50n-2026-12-12"
expect_fail "c.conf:8: channel drag.calib: calibration lc50n-2026-12-12 gives the unit 'N,m', and a unit holds no ','" \
    "$BIN/tankd" -n -f "$tmp/c.conf"
conf "$dirs
[sim]
response = missing.csv
[channel drag]
channel = 1
quantity = drag"
# the table the config names: the refusal names sim.response's line too
# (it gave the table's path alone)
expect_fail "c.conf:6: sim.response: $tmp/missing.csv: cannot open" "$BIN/tankd" -n -f "$tmp/c.conf"
printf 'speed_mps,r_total_n,trim_deg\n1,2,3\n2,abc,4\n' > "$tmp/response.csv"
conf "$dirs
$base"
expect_fail "c.conf:6: sim.response: $tmp/response.csv:3: r_total_n: not a number: 'abc'" "$BIN/tankd" -n -f "$tmp/c.conf"
expect_fail "nonexistent.conf: cannot open" "$BIN/tankd" -n -f "$tmp/nonexistent.conf"
expect_fail "usage: tankd" "$BIN/tankd" -x

# plans
printf 'run,speed_mps,wait_s\n1,fast,10\n' > "$tmp/p.csv"
expect_fail "p.csv:2: speed_mps: not a speed in m/s: 'fast'" "$BIN/tank" plan "$tmp/p.csv"
printf 'run,speed\n1,2\n' > "$tmp/p.csv"
expect_fail "p.csv:1: speed_mps: the header needs" "$BIN/tank" plan "$tmp/p.csv"
printf 'run,speed_mps,wait_s\n1,2,-5\n' > "$tmp/p.csv"
expect_fail "p.csv:2: wait_s" "$BIN/tank" plan "$tmp/p.csv"

# stored data: missing things are named, nothing is changed
sum0=$(sqlite3 "$tmp/session.db" "SELECT count(*), sum(crc32) FROM blocks")
expect_fail "no run 99" "$BIN/tank" export --db "$tmp/session.db" --run 99 --csv
expect_fail "usage: tank export" "$BIN/tank" export --db "$tmp/session.db" --run 2
expect_fail "missing.db: cannot open database" "$BIN/tank" runs --db "$tmp/missing.db"
[ ! -e "$tmp/missing.db" ] || { echo "runs created a database"; fails=$((fails + 1)); }
cp "$tmp/session.db" "$tmp/newer.db"
sqlite3 "$tmp/newer.db" "PRAGMA user_version = 99"
expect_fail "schema version 99 is newer" "$BIN/tank" runs --db "$tmp/newer.db"
# a damaged block is found on read, named by run, channel and scan
cp "$tmp/session.db" "$tmp/damaged.db"
sqlite3 "$tmp/damaged.db" "UPDATE blocks SET raw = x'0000' || substr(raw, 3) WHERE run_id = 2 AND channel_idx = 1 AND first_scan = 200"
expect_fail "run 2 channel 1 block at scan 200: CRC mismatch" "$BIN/tank" export --db "$tmp/damaged.db" --run 2 --csv
# and tank replay refuses the recording in its check pass, before the
# destination exists
expect_fail "run 2 channel 1 block at scan 200: CRC mismatch" "$BIN/tank" replay \
    --from "$tmp/damaged.db" --to "$tmp/replayed.db" --rate max
if [ -e "$tmp/replayed.db" ]; then echo "tank replay of a damaged recording created its destination"; fails=$((fails + 1)); fi
# tankd -n opens the source as tankd would: the recording to replay is
# checked block by block, and a board that is not there is named with
# the line of its key (it passed with no board at all before)
replay_conf "from = damaged.db"
expect_fail "c.conf:4: replay.from: $tmp/damaged.db: run 2 channel 1 block at scan 200: CRC mismatch" "$BIN/tankd" -n -f "$tmp/c.conf"
replay_conf "from = missing.db"
expect_fail "c.conf:4: replay.from: $tmp/missing.db: cannot open database" "$BIN/tankd" -n -f "$tmp/c.conf"
# a session the recording does not hold is replay.session's fault, not
# replay.from's (f9d6405 named from's line 4 for it)
replay_conf "from = session.db
session = 9"
expect_fail "c.conf:5: replay.session: $tmp/session.db: no session 9" "$BIN/tankd" -n -f "$tmp/c.conf"
# a session with no runs (made as a lab makes one: tank session new, then
# tankd stopped before a run) is replay.session's fault when named, and
# tank replay refuses it with nothing stored (no message had a test)
cp "$TOP/tests/data/response.csv" "$tmp/e-response.csv"	# response.csv is broken above
conf "[daq]
source = sim
[storage]
database = $tmp/empty.db
[control]
socket = $tmp/e.sock
[sim]
response = e-response.csv
[channel drag]
channel = 1
quantity = drag"
rig_tankd_start "$tmp/c.conf" "$tmp/e.log" "$tmp/e.sock"
"$BIN/tank" session new --socket "$tmp/e.sock" --tank t --model m > /dev/null
rig_tankd_stop || { echo "tankd exited $? at SIGTERM"; cat "$tmp/e.log"; exit 1; }
[ "$(sqlite3 "$tmp/empty.db" "SELECT count(*) FROM sessions; SELECT count(*) FROM runs")" = "1
0" ] || { echo "tank session new did not leave one session without runs"; exit 1; }
sum_empty=$(cksum < "$tmp/empty.db")
replay_conf "from = empty.db
session = 1"
expect_fail "c.conf:5: replay.session: $tmp/empty.db: session 1 has no runs" \
    "$BIN/tankd" -n -f "$tmp/c.conf"
exit_is 1 "tankd -n of a session without runs"
rm -f "$tmp/replayed.db"
expect_fail "$tmp/empty.db: session 1 has no runs" "$BIN/tank" replay --from "$tmp/empty.db" \
    --session 1 --to "$tmp/replayed.db" --rate max
exit_is 1 "tank replay of a session without runs"
if [ -e "$tmp/replayed.db" ] && [ "$(sqlite3 "$tmp/replayed.db" "SELECT count(*) FROM sessions")" != 0 ]; then
	echo "tank replay of a session without runs stored a session"; fails=$((fails + 1))
fi
[ "$(cksum < "$tmp/empty.db")" = "$sum_empty" ] ||
	{ echo "the recording without runs changed"; fails=$((fails + 1)); }
replay_conf "from = damaged.db
rate = 2e6"
expect_fail "c.conf:5: replay.rate: '2e6' is not realtime, max or a positive multiple up to 1e6" "$BIN/tankd" -n -f "$tmp/c.conf"
# a recording replayed into itself (by another name too) would be appended
# to itself as a new session; tank replay refuses it, tankd did not
conf "[daq]
source = replay
[storage]
database = $tmp/session.db
[control]
socket = $tmp/n.sock
[replay]
from = ./session.db
[channel drag]
channel = 1
quantity = drag"
expect_fail "c.conf:8: replay.from: '$tmp/./session.db' is [storage] database" "$BIN/tankd" -n -f "$tmp/c.conf"
conf "[daq]
source = comedi
device = $tmp/no-such-comedi
$dirs
[channel drag]
channel = 1
quantity = drag"
expect_fail "c.conf:3: daq.device: $tmp/no-such-comedi: comedi_open:" "$BIN/tankd" -n -f "$tmp/c.conf"
# the tankd socket: no daemon is a clear message
expect_fail "cannot reach tankd at $tmp/none.sock" "$BIN/tank" status --socket "$tmp/none.sock"
[ "$(sqlite3 "$tmp/session.db" "SELECT count(*), sum(crc32) FROM blocks")" = "$sum0" ]
sqlite3 "$tmp/session.db" "PRAGMA integrity_check" | grep -qx ok

[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
echo "ok"
