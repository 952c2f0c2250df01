#!/bin/sh
# t_daq_replay_clip.sh - a recording with a clip storm replays bit-exactly,
# at --rate max, through `tank replay` and through tankd's replay source.
#
# The recording is made here by the sim: 16 channels at 20 kHz, each
# sitting on the top rail (sim_offset_v = 10 V on the +-10 V range) with
# 0.3 V of noise, so every channel starts a clip episode every few scans
# and the first chunk of every run brings its 16 x 10 episode events.
# Live, with an empty 60 s buffer, nothing is lost (checked).  A replay
# runs ahead of its writer and finds the buffer nearly full when the next
# run's storm comes: before, the reader took all the room for data, the
# events took the slots its later chunks needed, and scans were dropped
# (a run stored "overrun" with fewer scans) and events not queued, yet
# `tank replay` said "replayed" and exited 0.  Now the room a replay reads
# into leaves space for the events the run can still raise, so the copy
# must have the recording's blocks (bytes, CRCs), run records and clip
# events.  tankd's part, at max rate and at 50 times the recorded pace,
# slows its writer ([debug] writer_delay_ms) behind a 1 s buffer, so the
# buffer is full at every storm whatever the machine's speed (before:
# every run of its copy overrun, a third of some runs' scans missing).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_replay_clip
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
NRUNS=4
{
	cat <<CONF
[daq]
source = sim
rate_hz = 20000
commit_interval_s = 0.5
buffer_s = 60
[storage]
database = storm.db
[control]
socket = rec.sock
[sim]
response = response.csv
CONF
	for c in $(seq 0 15); do
		printf '[channel c%d]\nchannel = %d\nquantity = heave\nsim_offset_v = 10\nsim_noise = 0.3\n' \
		    "$c" "$c"
	done
} > rec.conf
rig_tankd_start rec.conf rec.log rec.sock
export TANK_SOCKET=rec.sock
"$BIN/tank" session new --tank "clip tank" --model storm --operator tests --water-temp 18 \
    --scale 1 > /dev/null
i=0
while [ $i -lt $NRUNS ]; do
	"$BIN/tank" run start --speed 0.5 > /dev/null
	sleep 0.5
	"$BIN/tank" run stop > /dev/null
	i=$((i + 1))
done
rig_tankd_stop
unset TANK_SOCKET

# the recording: every run ok, nothing lost, 160 episode events and 16 summaries a run
rec=$(sqlite3 storm.db "SELECT count(*), sum(status = 'ok') FROM runs;
    SELECT count(*) FROM events WHERE kind IN ('overrun', 'events_lost');
    SELECT min(k), max(k) FROM (SELECT count(*) AS k FROM events WHERE kind = 'clip' GROUP BY run_id)")
[ "$rec" = "$(printf '%s|%s\n0\n176|176' $NRUNS $NRUNS)" ] ||
	{ echo "the recording is not the clip storm meant: $rec"; exit 1; }

blocks() {
	sqlite3 "$1" "SELECT r.seq, b.channel_idx, b.first_scan, b.n, hex(b.raw), b.crc32
	    FROM blocks b JOIN runs r ON r.id = b.run_id ORDER BY 1, 2, 3"
}
runs() {
	sqlite3 "$1" "SELECT seq, kind, status, scan_count, scan_period_ns FROM runs ORDER BY seq"
}
# events found again from the counts, and any other (overrun, events_lost)
events() {
	sqlite3 "$1" "SELECT r.seq, quote(e.scan), quote(e.channel_idx), e.kind, e.detail
	    FROM events e LEFT JOIN runs r ON r.id = e.run_id ORDER BY 1, 2, 3, 4, 5"
}
blocks storm.db > b0
runs storm.db > r0
events storm.db > e0
compare() {
	blocks "$2" > b1
	cmp -s b0 b1 || { echo "$1: raw blocks differ"; runs "$2" | diff r0 - ; exit 1; }
	runs "$2" > r1
	cmp r0 r1 || { echo "$1: run records differ"; diff r0 r1; exit 1; }
	events "$2" > e1
	cmp -s e0 e1 || { echo "$1: events differ"; diff e0 e1 | grep -v '|clip|' | head -5; exit 1; }
	echo "$1: $(wc -l < b0) blocks, $(wc -l < e0) events identical"
}

# 1. tank replay as fast as possible
"$BIN/tank" replay --from storm.db --to replay.db --rate max 2> err ||
	{ cat err; echo "tank replay failed"; exit 1; }
grep -q "could not be queued\|lost" err && { cat err; exit 1; }
compare "tank replay" replay.db

# 2. tankd's replay source at max rate and at 50 times the recorded pace
# (a paced replay waits too, behind the clock, and catches up), its writer
# slow behind a 1 s buffer
for rate in max 50; do
	rm -f tankd.db tankd.db-wal tankd.db-shm rep.log
	cat > replay.conf <<CONF
[daq]
source = replay
commit_interval_s = 0.5
buffer_s = 1
[storage]
database = tankd.db
[control]
socket = rep.sock
[replay]
from = storm.db
rate = $rate
[debug]
writer_delay_ms = 40
CONF
	for c in $(seq 0 15); do printf '[channel c%d]\nchannel = %d\nquantity = heave\n' "$c" "$c"; done \
	    >> replay.conf
	rig_tankd_start replay.conf rep.log rep.sock
	i=0
	until grep -q "replay finished" rep.log; do
		i=$((i + 1))
		if [ $i -gt 300 ]; then echo "tankd replay did not finish"; cat rep.log; exit 1; fi
		sleep 0.1
	done
	rig_tankd_stop
	compare "tankd replay source, rate $rate" tankd.db
done
