#!/bin/sh
# t_daq_replay_full.sh - `tank replay` of a high-rate recording into a file
# system that fills up in the middle of the run (a 2 MiB tmpfs in a
# private mount namespace, as t_diskfull.sh makes it; skipped where none
# can be made).
#
# The recording is the README's high-rate case: 16 channels at 50 kHz,
# 4 s (200,000 scans), built from tests/data/session.db with sqlite3 (run
# 4's first blocks repeated; their CRCs stay valid).  A 1 s commit is then
# 1.6 MB, more than the writer's 256 KiB page cache, so SQLite spills to
# the full disk while a block is being stored (not at the COMMIT, where
# t_diskfull.sh's 1 kHz run fails).  It must hold that:
#   - tank replay does not crash (before: the writer's block buffer stayed
#     full after the failed block and the next chunk was copied past its
#     end: a segfault or a malloc abort) and exits 1, saying the copy
#     failed and is incomplete (before: "1 runs ... replayed", exit 0);
#   - the copied run is disk_full, not the recorded ok (before: ok), its
#     scan count is the scans stored, and a disk_full event says why;
#   - the destination passes integrity_check.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_rig.sh"
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac

rig_private_mounts REPLAYFULL_INNER

T=$(mktemp -d "${TMPDIR:-/tmp}/replayfull.XXXXXX")
cleanup() {
	umount "$T/fs" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT INT TERM
fail() {
	echo "FAIL: $*"
	sed 's/^/    replay: /' "$T/err" 2>/dev/null | tail -n 10
	exit 1
}

# The recording: session 1 with run 4 only, 16 channels (channel c a copy
# of the stored channel c % 3), 50 kHz, 1000 blocks of 200 scans.
src=$T/src.db
cp "$TOP/tests/data/session.db" "$src"
sqlite3 "$src" "
PRAGMA foreign_keys = OFF;
DELETE FROM events;
DELETE FROM blocks WHERE run_id != 4 OR first_scan != 0;
DELETE FROM channels WHERE run_id != 4;
DELETE FROM runs WHERE id != 4;
UPDATE runs SET zero_run_id = NULL, scan_period_ns = 20000, scan_count = 200000, status = 'ok';
CREATE TEMP TABLE ch(c);
WITH RECURSIVE k(c) AS (SELECT 3 UNION ALL SELECT c + 1 FROM k WHERE c < 15)
    INSERT INTO ch SELECT c FROM k;
INSERT INTO channels SELECT run_id, ch.c, name || '_' || ch.c, quantity, unit, comedi_channel,
    comedi_range, aref, range_min, range_max, range_unit, maxdata, sample_bytes, converter,
    calib_id, zero_volts FROM channels, ch WHERE run_id = 4 AND idx = ch.c % 3;
INSERT INTO blocks(run_id, channel_idx, first_scan, n, raw, crc32)
    SELECT 4, ch.c, 0, n, raw, crc32 FROM blocks, ch WHERE run_id = 4 AND channel_idx = ch.c % 3;
CREATE TEMP TABLE kk(k);
WITH RECURSIVE k(k) AS (SELECT 1 UNION ALL SELECT k + 1 FROM k WHERE k < 999)
    INSERT INTO kk SELECT k FROM k;
INSERT INTO blocks(run_id, channel_idx, first_scan, n, raw, crc32)
    SELECT 4, channel_idx, 200 * kk.k, n, raw, crc32 FROM blocks, kk WHERE run_id = 4;
" || fail "building the recording"
[ "$(sqlite3 "$src" "SELECT count(*), sum(n) FROM blocks WHERE channel_idx = 15")" = "1000|200000" ] ||
    fail "the recording is not 1000 blocks of 200 scans a channel"
# the recording itself is sound: it replays whole where there is room
"$BIN/tank" replay --from "$src" --to "$T/whole.db" 2>"$T/err" || fail "replay with room"
grep -qxF "tank replay: 1 run of $src replayed into $T/whole.db" "$T/err" ||
    fail "replay with room said: $(cat "$T/err")"
[ "$(sqlite3 "$T/whole.db" "SELECT status, scan_count FROM runs")" = "ok|200000" ] ||
    fail "replay with room: $(sqlite3 "$T/whole.db" "SELECT status, scan_count FROM runs")"

mkdir -p "$T/fs"
mount -t tmpfs -o size=2048k tmpfs "$T/fs" || { echo "cannot mount a tmpfs"; exit 77; }
DB=$T/fs/copy.db
q() { sqlite3 -batch -noheader "$DB" "$@"; }
"$BIN/tank" replay --from "$src" --to "$DB" 2>"$T/err"
rc=$?
[ $rc -lt 128 ] || fail "tank replay died (exit $rc)"
[ $rc -eq 1 ] || fail "tank replay exited $rc on a full disk, not 1"
grep -q 'disk is full' "$T/err" || fail "no word of the full disk"
grep -q 'storing the copy failed: .*the copy is incomplete' "$T/err" ||
    fail "tank replay does not say the copy is incomplete"
if grep -Eq 'runs? of .* replayed into' "$T/err"; then fail "tank replay says it replayed"; fi

[ "$(q 'PRAGMA integrity_check')" = ok ] || fail "integrity_check of the copy"
st=$(q "SELECT status FROM runs")
[ "$st" = disk_full ] || fail "the truncated copy is '$st', not disk_full"
sc=$(q "SELECT scan_count FROM runs")
stored=$(q "SELECT coalesce(sum(n), 0) FROM blocks WHERE channel_idx = 0")
[ "$sc" = "$stored" ] || fail "scan_count $sc, but $stored scans stored"
[ "$stored" -lt 200000 ] || fail "all 200000 scans stored on a 2 MiB file system?"
q "SELECT detail FROM events WHERE kind = 'disk_full'" | grep -q "storage failed after $stored scans" ||
    fail "no disk_full event: $(q "SELECT kind, detail FROM events")"
echo "ok: a 16 ch x 50 kHz replay filled the disk after $stored of 200000 scans: disk_full, exit 1"
