#!/bin/sh
# t_daq_close_kept.sh - what tankd says of a run whose close could not be
# stored (kept and retried, README section daq) before and after the
# retry stores it.  A trigger refuses closing a run while ctl.full = 1,
# as a full disk refuses the close's transaction (test_daq.c does the
# same to the pipeline alone).  Sim source at 200 Hz, time scale 10.
#
#  1. run 2's close is refused: run wait says so; then tank status names
#     run 2 as the last run, "not_closed", and a second bare run wait
#     answers run 2's failure.  Before, both answered run 1 ("ok"), so an
#     operator asking after the failure was told the run before was fine;
#  2. the "disk" takes the close again: the retry stores run 2 disk_full,
#     and run wait (bare and --run 2) and tank status say disk_full;
#     writer_error still names the failure and says when storing went on.
#     Before, run wait --run 2 answered the failure for as long as tankd
#     ran, and writer_error said the failure as if it still held.  Its 100
#     scans are stored while the close is kept, and the retry closes it
#     with them: before, the close's rollback took them (0 scans);
#  3. run 3's close is refused and another program then closes run 3
#     (interrupted): the dropped close's run answers as stored.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_close_kept
rig_sim_tankd
fail() { echo "$1"; cat "$tmp/tankd.log"; exit 1; }
q() { sqlite3 "$tmp/tank.db" "$1"; }
# until_status KEY VALUE: tank status says KEY: VALUE within 5 s
until_status() {
	i=0
	until $T status | grep -qx "$1: $2"; do
		i=$((i + 1))
		[ $i -lt 100 ] || fail "tank status never said $1: $2 ($($T status | grep '^last_'))"
		sleep 0.05
	done
}

$T session new --tank t --model m > /dev/null
$T run start --speed 1 --duration 0.5 > /dev/null
$T run wait | grep -qx 'run 1 ok: 100 scans, 0 lost' || fail "run 1"
q "CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1);
   CREATE TRIGGER tfull BEFORE UPDATE OF status ON runs
   WHEN NEW.status <> 'open' AND (SELECT full FROM ctl) = 1
   BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;"

# 1
$T run start --speed 1 --duration 0.5 | grep -q '^run 2 ' || fail "run 2 start"
if $T run wait > "$tmp/w" 2>&1; then fail "run 2's close was refused, run wait said: $(cat "$tmp/w")"; fi
grep -q 'disk full (test).*retried meanwhile' "$tmp/w" || fail "run 2 wait: $(cat "$tmp/w")"
[ "$(q "SELECT status FROM runs WHERE id = 2")" = open ] || fail "run 2 closed through the trigger?"
# its scans committed before the close was tried (before, the close's rollback took them: 0)
[ "$(q "SELECT scan_count FROM runs WHERE id = 2")" = 100 ] &&
	[ "$(q "SELECT coalesce(sum(n), 0) FROM blocks WHERE run_id = 2 AND channel_idx = 0")" = 100 ] ||
	fail "run 2's scans while its close is kept: $(q "SELECT scan_count FROM runs WHERE id = 2")"
$T status > "$tmp/st"
grep -qx 'last_run: 2' "$tmp/st" && grep -qx 'last_status: not_closed' "$tmp/st" ||
	fail "tank status after run 2's failed close: $(grep '^last_' "$tmp/st")"
if $T run wait > "$tmp/w2" 2>&1; then fail "bare run wait after the failure said: $(cat "$tmp/w2")"; fi
grep -q '^writer_error: .*disk full (test)' "$tmp/st" && ! grep -q 'storing went on' "$tmp/st" ||
	fail "writer_error after the failed close: $(grep '^writer_error' "$tmp/st")"
cmp -s "$tmp/w" "$tmp/w2" || fail "bare run wait after the failure: '$(cat "$tmp/w2")', not run 2's '$(cat "$tmp/w")'"

# 2
q "UPDATE ctl SET full = 0"
until_status last_status disk_full
$T status | grep -qx 'last_run: 2' || fail "last run after the retry: $($T status | grep '^last_run')"
# the failure is still said, and since when it no longer holds
$T status | grep -q '^writer_error: .*disk full (test).*; storing went on at 20[0-9-]*T[0-9:.]*Z$' ||
	fail "writer_error after the retry: $($T status | grep '^writer_error')"
scans2=$(q "SELECT scan_count FROM runs WHERE id = 2")
[ "$(q "SELECT status FROM runs WHERE id = 2")" = disk_full ] || fail "run 2 stored as $(q "SELECT status FROM runs WHERE id = 2")"
[ "$scans2" = 100 ] || fail "run 2 stored with $scans2 of its 100 scans"
want2="run 2 disk_full: $scans2 scans, 0 lost"
[ "$($T run wait --run 2)" = "$want2" ] || fail "run wait --run 2 after the retry: '$($T run wait --run 2 2>&1)'"
[ "$($T run wait)" = "$want2" ] || fail "bare run wait after the retry: '$($T run wait 2>&1)'"
[ "$($T run wait --run 1)" = 'run 1 ok: 100 scans, 0 lost' ] || fail "run 1's end was replaced: '$($T run wait --run 1 2>&1)'"

# 3
q "UPDATE ctl SET full = 1"
$T run start --speed 1 --duration 0.5 | grep -q '^run 3 ' || fail "run 3 start"
if $T run wait > "$tmp/w" 2>&1; then fail "run 3's close was refused, run wait said: $(cat "$tmp/w")"; fi
q "BEGIN; UPDATE ctl SET full = 0; UPDATE runs SET status = 'interrupted' WHERE id = 3;
   UPDATE ctl SET full = 1; COMMIT;"
until_status last_status interrupted
scans3=$(q "SELECT scan_count FROM runs WHERE id = 3")
[ "$($T run wait --run 3)" = "run 3 interrupted: $scans3 scans, 0 lost" ] ||
	fail "run wait --run 3, closed by another program: '$($T run wait --run 3 2>&1)'"
grep -q 'run 3 was closed interrupted by another program' "$tmp/tankd.log" || fail "the dropped close is not logged"
q "UPDATE ctl SET full = 0"
$T run start --speed 1 --duration 0.5 | grep -q '^run 4 ' || fail "run 4 start"
$T run wait | grep -qx 'run 4 ok: 100 scans, 0 lost' || fail "run 4"
echo "ok: run 2 not_closed, then disk_full ($scans2 scans) on retry; run 3 interrupted by another program"
