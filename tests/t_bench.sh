#!/bin/sh
# t_bench.sh - make bench's own programs measure what they say they
# measure.  No time is asserted here (speed is checked by make bench,
# never by a test); what is checked is that each tool counts the right
# things:
#   - bench_exec runs the command without a shell, passes its exit status
#     through, and prints five fields;
#   - bench_rtmon drives a real tankd (sim source) over the control socket
#     and reports the daemon's scans and losses of the run it watched, and
#     commits it saw;
#   - bench_rawwrite writes exactly the bytes of the stored blocks (the
#     file equals the blobs in (run, scan, channel) order) with one
#     durable write per commit of tank replay (1 s of scans; the
#     recording is at 40 kHz so that a block is shorter than that:
#     4 channels x 2 bytes x 40,000 scans exceed DAQ_BLOCK_ROW_MAX);
#   - bench_model prints every figure make bench reads.
set -u
: "${BIN:=bin}" "${BUILD:=build}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_rig.sh"
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
case $BUILD in /*) ;; *) BUILD=$TOP/$BUILD ;; esac
BP=$BUILD/tests/bench
vg=${TANK_VALGRIND:-}
fail=0
T=$(mktemp -d "${TMPDIR:-/tmp}/t_bench.XXXXXX")
PID=
cleanup() {
	[ -n "$PID" ] && kill -TERM "$PID" 2>/dev/null && wait "$PID" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT INT TERM

bad() {
	echo "FAIL: $*"
	fail=1
}
# check NAME GOT WANT
check() {
	if [ "$2" = "$3" ]; then echo "ok: $1 = $2"; else bad "$1: got '$2', want '$3'"; fi
}

for p in bench_exec bench_rtmon bench_rawwrite bench_model; do
	[ -x "$BP/$p" ] || { echo "FAIL: $BP/$p not built"; exit 1; }
done
if "$BIN/tankd" -n -f /dev/null 2>&1 | grep -q 'not built yet'; then
	echo "skip: tankd not built yet"
	exit 77
fi

# ---- bench_exec ------------------------------------------------------------
line=$($vg "$BP/bench_exec" -- sh -c 'exit 3')
check "bench_exec exit status" "$?" 3
check "bench_exec fields" "$(echo "$line" | wc -w)" 5
check "bench_exec reported status" "$(echo "$line" | cut -d' ' -f5)" 3
$vg "$BP/bench_exec" -o "$T/echo.out" -- echo 'a;b $x' >/dev/null
check "bench_exec argv untouched by a shell" "$(cat "$T/echo.out")" 'a;b $x'

# ---- a recorded session from tankd's sim source ----------------------------
"$BIN/tank" predict --vehicle "$TOP/model/vehicles/aamv.ini" --scale model \
    --speeds 0.1:6:0.1 --csv >"$T/response.csv" || { echo "FAIL: tank predict"; exit 1; }
cat >"$T/t.conf" <<EOF
[daq]
source = sim
rate_hz = 40000
commit_interval_s = 1
buffer_s = 2
[storage]
database = $T/t.db
calib_dir = $TOP/calib
[control]
socket = $T/sock
[sim]
response = $T/response.csv
$(rig_channels)
[channel heave]
channel = 3
quantity = heave
EOF
"$BIN/tankd" -d -f "$T/t.conf" 2>"$T/tankd.log" &
PID=$!
i=0
while [ ! -S "$T/sock" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
[ -S "$T/sock" ] || { echo "FAIL: tankd did not start"; cat "$T/tankd.log"; exit 1; }

# ---- bench_rtmon -----------------------------------------------------------
$vg "$BP/bench_rtmon" "$T/sock" "$PID" 30 20 "$T/samples" "hello" "session new tank=t" \
    "run start kind=zero duration=1" "run wait" \
    "run start kind=run speed=1 duration=3" >"$T/mon" 2>"$T/mon.err" ||
    { echo "FAIL: bench_rtmon"; cat "$T/mon.err"; exit 1; }
kill -TERM "$PID"
wait "$PID"
check "tankd exit after SIGTERM" "$?" 0
PID=
g() { awk -v k="$1" '$1 == k { print $2 }' "$T/mon"; }
check "rtmon run status" "$(g run_status)" ok
check "rtmon run scans (40 kHz x 3 s)" "$(g run_scans)" 120000
check "rtmon run lost" "$(g run_lost)" 0
check "rtmon scans = database" "$(g run_scans)" \
    "$(sqlite3 "$T/t.db" "SELECT scan_count FROM runs WHERE kind = 'run'")"
[ "$(g commits_seen)" -ge 2 ] && echo "ok: commits seen $(g commits_seen)" ||
    bad "rtmon saw $(g commits_seen) commits of a 3 s run with 1 s commits"
awk -v l="$(g lag_median_s)" -v p="$(g lag_p99_s)" -v m="$(g lag_max_s)" \
    'BEGIN { exit !(l >= 0 && l <= p && p <= m) }' && echo "ok: lags ordered" ||
    bad "lags not 0 <= median <= p99 <= max: $(g lag_median_s) $(g lag_p99_s) $(g lag_max_s)"
awk -v h="$(g hwm_mb)" -v r="$(g rss_max_mb)" 'BEGIN { exit !(h > 0 && r > 0 && h >= r) }' &&
    echo "ok: peak RSS >= sampled RSS" || bad "hwm $(g hwm_mb) < rss max $(g rss_max_mb)"
check "rtmon samples file lines" "$(wc -l <"$T/samples" | tr -d ' ')" "$(g samples)"

# ---- bench_rawwrite --------------------------------------------------------
out=$($vg "$BP/bench_rawwrite" "$T/t.db" 1 "$T/raw.bin") || { echo "FAIL: bench_rawwrite"; exit 1; }
set -- $out
check "rawwrite bytes = stored blobs" "$1" "$(sqlite3 "$T/t.db" "SELECT sum(length(raw)) FROM blocks")"
check "rawwrite samples = stored" "$2" "$(sqlite3 "$T/t.db" "SELECT sum(n) FROM blocks")"
# A block belongs to the commit numbered by how many multiples of the
# commit interval's scans C lie at or before its first scan (the pipeline
# commits after the first block that reaches one; blocks are at most C).
check "blocks shorter than a commit interval" \
    "$(sqlite3 "$T/t.db" "SELECT max(n) < 40000 FROM blocks")" 1
check "rawwrite durable writes = commits" "$3" \
    "$(sqlite3 "$T/t.db" "SELECT count(*) FROM (SELECT DISTINCT b.run_id,
        b.first_scan / (1000000000 / r.scan_period_ns) FROM blocks b JOIN runs r ON r.id = b.run_id)")"
check "rawwrite file size" "$(wc -c <"$T/raw.bin" | tr -d ' ')" "$1"
sqlite3 "$T/t.db" "SELECT hex(raw) FROM blocks ORDER BY run_id, first_scan, channel_idx" |
    tr -d '\n' >"$T/want.hex"
od -An -v -tx1 "$T/raw.bin" | tr -d ' \n' | tr a-f A-F >"$T/got.hex"
if cmp -s "$T/want.hex" "$T/got.hex"; then echo "ok: rawwrite file = the blobs"; else
	bad "rawwrite file differs from the stored blobs"; fi
$vg "$BP/bench_rawwrite" "$T/t.db" 99 "$T/raw2.bin" 2>"$T/rw.err" && bad "session 99 accepted"
grep -q 'no sample blocks in session 99' "$T/rw.err" && echo "ok: empty session refused" ||
    bad "empty session: $(cat "$T/rw.err")"

# ---- bench_model -----------------------------------------------------------
$vg "$BP/bench_model" "$TOP/model/vehicles/aamv.ini" 1 50 >"$T/model" 2>"$T/model.err" ||
    { echo "FAIL: bench_model"; cat "$T/model.err"; exit 1; }
for k in model_point_us sweep100_ms sweep_point_us param_sweep_points_per_s; do
	awk -v k="$k" '$1 == k && NF == 6 && $2 > 0 && $3 <= $2 && $2 <= $4 { f = 1 } END { exit !f }' \
	    "$T/model" && echo "ok: bench_model $k" || bad "bench_model $k: $(grep "^$k " "$T/model")"
done
check "bench_model point calls" "$(awk '$1 == "model_point_us" { print $5 }' "$T/model")" 50

[ $fail = 0 ] && echo "t_bench: all passed"
exit $fail
