#!/bin/sh
# t_daq_pages.sh - what keeps tankd's start-up pages out of its resident
# set during acquisition (README section daq, resident memory): its
# symbols are bound at start-up (BIND_NOW, so no first call in a run goes
# through the dynamic linker's lookup and maps every library's hash tables
# again), and once it answers, it has released the clean read-only pages
# of its libraries and binary and says how much (-v).  That the release
# keeps every byte a process wrote is test_pages's; here, that tankd does
# it, and records and answers afterwards as before.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_pages
cd "$tmp"
fail() { echo "FAIL: $*"; exit 1; }

# ---- bound at start-up
readelf -d "$BIN/tankd" > dyn.txt 2>&1 || fail "readelf -d $BIN/tankd: $(cat dyn.txt)"
grep -Eq '\(FLAGS\).*BIND_NOW|\(FLAGS_1\).*NOW' dyn.txt ||
    fail "tankd is not linked -z now: $(grep FLAGS dyn.txt)"

# ---- released once it answers, said with -v; a run afterwards is stored
cp "$TOP/tests/data/response.csv" "$tmp/"
cat > "$tmp/tankd.conf" <<CONF
[daq]
source = sim
rate_hz = 200
[storage]
database = $tmp/tank.db
calib_dir = $TOP/calib
[control]
socket = $tmp/tankd.sock
[sim]
response = $tmp/response.csv
time_scale = 10
$(rig_channels)
CONF
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock" -v
grep -Eq 'start-up pages released: [1-9][0-9]* kB' "$tmp/tankd.log" ||
    fail "tankd did not say it released its start-up pages: $(cat "$tmp/tankd.log")"
export TANK_SOCKET="$tmp/tankd.sock"
"$BIN/tank" session new --tank t --model m > /dev/null
"$BIN/tank" run start --speed 1 --duration 2 > /dev/null
"$BIN/tank" run wait > wait.txt || fail "run wait: $(cat wait.txt)"
n=$(sqlite3 "$tmp/tank.db" "SELECT scan_count FROM runs WHERE kind = 'run'")
[ "$n" = 400 ] || fail "the run after the release stored $n scans, not 400 (2 s at 200 Hz)"
echo "ok: tankd bound at start-up, start-up pages released, a run stored after"
