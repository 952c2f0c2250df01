#!/bin/sh
# t_calib_apply_live.sh - `tank calib apply --session` while tankd records:
# the apply holds the write lock for its updates only, so the live run
# loses nothing; and a failure while writing still changes no run.
#
# 1. A session of 200 runs of 400,000 speed scans (2 s recorded with the
#    sim at 50 kHz, its blocks laid end to end four times a run and the run
#    copied with SQL: 80 M counts, 160 MB, the apply reads to work out each
#    run's measured speed again) gets a new tachometer record while tankd
#    records a run into session 2 behind a 2 s buffer.  Before, the
#    apply held the lock while it read them (about 1 s here, growing with
#    the counts; a probe waited 0.94 s for 240 runs of 300,000), tankd's
#    writer waited on it and behind a 0.5 s buffer the live run was
#    flagged overrun with scans lost; now the speeds are worked out before
#    the transaction and the lock is held for the updates alone.  The
#    check that fails on the old code is the apply's statement trace
#    (TANK_DB_TRACE): no read of the blocks between BEGIN and COMMIT.
#    The live run must then be ok, 0 lost, no overrun event, and every run
#    of session 1 on the record; its buffer is 2 s, not 0.5, because the
#    updates alone took 0.6 s under ASan on a loaded machine (1,233 scans
#    lost behind 0.5 s): a loss check is a timing check, so it gets room.
# 2. On tests/data/session.db a trigger refuses run 3's update (standing in
#    for a full disk), after runs 1 and 2 were written: exit 1, saying no
#    run was changed, and the database is as it was; without the trigger
#    the same command stores what a --session apply does (times aside).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_calib_apply_live
cd "$tmp"
T="$BIN/tank"
rig_calib_speed6_new
cp "$TOP/tests/data/response.csv" .

# --- 1. the live run ---------------------------------------------------
{ rig_sim_conf rate_hz=50000 socket=rec.sock time_scale=2 && rig_channels speed; } > rec.conf
rig_tankd_start rec.conf rec.log rec.sock
export TANK_SOCKET="$tmp/rec.sock"
$T session new --tank t --model m | grep -q "^session 1$"
$T run start --speed 2 --duration 2 > /dev/null
$T run wait | grep -q "ok: 100000 scans, 0 lost"
rig_tankd_stop
N=200
sqlite3 tank.db "INSERT INTO blocks(run_id, channel_idx, first_scan, n, raw, crc32)
    SELECT run_id, channel_idx, first_scan + j * 100000, n, raw, crc32 FROM blocks,
	(SELECT 1 AS j UNION ALL SELECT 2 UNION ALL SELECT 3) WHERE run_id = 1;
    UPDATE runs SET scan_count = 400000 WHERE id = 1;
    WITH RECURSIVE k(i) AS (SELECT 2 UNION ALL SELECT i + 1 FROM k WHERE i < $N)
    INSERT INTO runs(id, session_id, seq, kind, zero_run_id, nominal_speed_mps,
	measured_speed_mps, started_utc, ended_utc, status, source, scan_period_ns,
	convert_period_ns, timing, scan_count, wait_s, note)
    SELECT i, session_id, i, kind, zero_run_id, nominal_speed_mps, measured_speed_mps,
	started_utc, ended_utc, status, source, scan_period_ns, convert_period_ns, timing,
	scan_count, wait_s, note FROM runs, k WHERE id = 1;
    INSERT INTO channels SELECT r.id, c.idx, c.name, c.quantity, c.unit, c.comedi_channel,
	c.comedi_range, c.aref, c.range_min, c.range_max, c.range_unit, c.maxdata,
	c.sample_bytes, c.converter, c.calib_id, c.zero_volts
    FROM channels c, runs r WHERE c.run_id = 1 AND r.id > 1;
    INSERT INTO blocks(run_id, channel_idx, first_scan, n, raw, crc32)
    SELECT r.id, b.channel_idx, b.first_scan, b.n, b.raw, b.crc32
    FROM blocks b, runs r WHERE b.run_id = 1 AND r.id > 1;
    PRAGMA wal_checkpoint(TRUNCATE);" > /dev/null
[ "$(sqlite3 tank.db "SELECT count(*), sum(scan_count) FROM runs")" = "$N|$((N * 400000))" ]

{
	rig_sim_conf rate_hz=10000 commit_interval_s=0.2 buffer_s=2 socket=live.sock time_scale= &&
		rig_channels
} > live.conf
rig_tankd_start live.conf live.log live.sock
export TANK_SOCKET="$tmp/live.sock"
$T session new --tank t --model m | grep -q "^session 2$"
$T run start --speed 2 --duration 3 > /dev/null
sleep 0.5
TANK_DB_TRACE=1 $T calib apply --session 1 --calib speed6-new --db tank.db > apply.out \
    2> apply.trace
$T run wait > wait.out || :
rig_tankd_stop
grep -qx "session 1: $N channels of $N runs on calibration speed6-new" apply.out ||
	{ tail -3 apply.out; exit 1; }
# What holds the lock, without timing it: between BEGIN IMMEDIATE and its
# COMMIT no statement reads the sample blocks (the old apply read every
# run's speed counts there: a read of blocks for each of the 200 runs).
under=$(awk '/^db trace: BEGIN IMMEDIATE/ { on = 1; next }
    /^db trace: (COMMIT|ROLLBACK)/ { on = 0; next }
    on && /FROM blocks/ { n++ } END { print n + 0 }' apply.trace)
[ "$(grep -c '^db trace: BEGIN IMMEDIATE' apply.trace)" -ge 1 ] ||
	{ echo "no transaction in the apply's trace"; head -3 apply.trace; exit 1; }
[ "$under" = 0 ] || { echo "the apply read $under blocks under the write lock"; exit 1; }
live=$(sqlite3 tank.db "SELECT status, scan_count FROM runs WHERE session_id = 2;
    SELECT count(*) FROM events WHERE session_id = 2 AND kind IN ('overrun', 'events_lost')")
[ "$live" = "$(printf 'ok|30000\n0')" ] ||
	{ echo "the live run lost scans to the apply's lock:"; cat wait.out; echo "$live"; exit 1; }
[ "$(sqlite3 tank.db "SELECT count(*) FROM channels c JOIN runs r ON r.id = c.run_id
    WHERE r.session_id = 1 AND c.calib_id = 'speed6-new'")" = $N ]
[ "$(sqlite3 tank.db "SELECT count(*) FROM calib_history")" = $N ]
# every copy's speed worked out again, the same (the same counts)
[ "$(sqlite3 tank.db "SELECT count(DISTINCT measured_speed_mps), count(measured_speed_mps)
    FROM runs WHERE session_id = 1")" = "1|$N" ]
echo "live run: ok, 30000 scans, 0 lost while $N runs were re-pointed"

# --- 2. a failure while writing: still every run or none ---------------
cp "$TOP/tests/data/session.db" ref.db
cp "$TOP/tests/data/session.db" mid.db
$T calib apply --session 1 --calib speed6-new --db ref.db > /dev/null
sqlite3 mid.db "CREATE TRIGGER stop3 BEFORE UPDATE ON channels WHEN NEW.run_id = 3
    BEGIN SELECT RAISE(ABORT, 'no room left'); END;"
# the database as it was, times of application aside
dump() {
	cp "$1" norm.db
	sqlite3 norm.db "UPDATE calib_history SET applied_utc = 'T';
	    UPDATE events SET t_utc = 'T' WHERE kind = 'calib_apply'"
	sqlite3 norm.db .dump
}
dump mid.db > before.sql
if $T calib apply --session 1 --calib speed6-new --db mid.db > mid.out 2> mid.err; then
	echo "the apply went through the trigger"; exit 1
fi
grep -q "no room left; no run of session 1 was changed" mid.err || { cat mid.err; exit 1; }
dump mid.db > after.sql
cmp -s before.sql after.sql || { echo "a failed apply changed:"; diff before.sql after.sql | head; exit 1; }
sqlite3 mid.db "DROP TRIGGER stop3"
$T calib apply --session 1 --calib speed6-new --db mid.db > again.out
dump ref.db > ref.sql
dump mid.db > mid.sql
cmp -s ref.sql mid.sql || { echo "the apply after the failure differs:"; diff ref.sql mid.sql | head; exit 1; }
echo "failure at run 3: nothing changed; the same command then stores what one apply does"
