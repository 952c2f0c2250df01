#!/bin/sh
# t_diskfull.sh - the database's file system fills up in the middle of a
# run.  A real small file system (a 1 MiB tmpfs, in a private mount
# namespace: unshare -m as root, unshare -rm as anyone where user
# namespaces are allowed; skipped otherwise) holds the database and a
# ballast file, so SQLite meets ENOSPC exactly as it would on a full disk.
#
# tankd (sim source, 1000 Hz, 3 channels) records until a commit fails.
# Then, while the disk is still full:
#   - tankd is alive and says so: a "disk is full" line on stderr and the
#     writer_error of `tank status` (what the operator sees);
#   - every scan acknowledged so far ("ack: ... committed", tankd -v) is in
#     the database, which passes integrity_check.
# The operator frees space (the ballast goes) and stops the run:
#   - the run is closed with status disk_full and its scan count equal to
#     the scans stored; a disk_full event says after how many scans and why;
#   - the next run records normally.
# Then a run that closes itself (--duration) while the disk is full again:
#   - once its scans have met the full disk, notes go in until one is
#     refused: the commit that failed left part of its frames' room
#     allocated at the WAL's end, where a smaller transaction (a note, or
#     the close) is stored without a new block; the notes take it, so the
#     close, a note's pages and the run's, needs a block the disk has not;
#   - its close cannot be stored: run wait says so, the run is still open;
#   - once space is freed, tankd stores the close it kept (retried while
#     idle): status disk_full, scan count = scans stored, a disk_full event
#     (it stayed open until the next start called it a crash);
#   - the next run records normally, and tankd stops cleanly on SIGTERM.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_rig.sh"
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac

rig_private_mounts DISKFULL_INNER

vg=${TANK_VALGRIND:-}
T=$(mktemp -d "${TMPDIR:-/tmp}/diskfull.XXXXXX")
pid=
cleanup() {
	[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
	umount "$T/fs" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT INT TERM
fail() {
	echo "FAIL: $*"
	sed 's/^/    tankd: /' "$T/log" 2>/dev/null | grep -v ' ack: ' | tail -n 15
	exit 1
}
mkdir -p "$T/fs"
mount -t tmpfs -o size=1024k tmpfs "$T/fs" || { echo "cannot mount a tmpfs"; exit 77; }
# 600 KiB of ballast: a few seconds of recording fill the rest.
dd if=/dev/zero of="$T/fs/ballast" bs=1k count=600 2>/dev/null
DB=$T/fs/tank.db
q() { sqlite3 -batch -noheader "$DB" "$@"; }

cat >"$T/tankd.conf" <<EOF
[daq]
source = sim
rate_hz = 1000
commit_interval_s = 0.2
buffer_s = 5
[storage]
database = $DB
calib_dir = $TOP/calib
[control]
socket = $T/tankd.sock
[tank]
zero_s = 0.5
[sim]
response = $TOP/tests/data/response.csv
time_scale = 10
$(rig_channels)
EOF
export TANK_SOCKET=$T/tankd.sock
# shellcheck disable=SC2086
$vg "$BIN/tankd" -d -v -f "$T/tankd.conf" 2>"$T/log" >/dev/null </dev/null &
pid=$!
i=0
while [ ! -S "$T/tankd.sock" ]; do
	i=$((i + 1))
	[ $i -lt 400 ] && kill -0 "$pid" 2>/dev/null || fail "tankd did not start"
	sleep 0.05
done
"$BIN/tank" session new --tank fulldisk >/dev/null || fail "session new"
"$BIN/tank" run start --speed 2 >/dev/null || fail "run start"

i=0
until grep -q 'disk is full' "$T/log"; do
	i=$((i + 1))
	[ $i -lt 600 ] || fail "the disk never filled ($(df -k "$T/fs" | tail -n 1))"
	kill -0 "$pid" 2>/dev/null || fail "tankd died while the disk filled"
	sleep 0.05
done
sleep 0.5	# a few more commits against the full disk
kill -0 "$pid" 2>/dev/null || fail "tankd died on the full disk"
"$BIN/tank" status >"$T/status" 2>&1 || fail "tank status on a full disk: $(cat "$T/status")"
grep -q '^writer_error: .*disk is full' "$T/status" ||
    fail "tank status does not tell the operator: $(cat "$T/status")"

# Acknowledged before and during the failure: all stored, file sound.
[ "$(q 'PRAGMA integrity_check')" = ok ] || fail "integrity_check on the full disk"
acked=$(sed -n 's/^tankd: ack: run 1 scans \([0-9]*\) committed$/\1/p' "$T/log" | sort -n | tail -n 1)
[ -n "$acked" ] && [ "$acked" -gt 0 ] || fail "nothing was acknowledged before the disk filled"
for c in 0 1 2; do
	got=$(q "SELECT coalesce(sum(n), 0) FROM blocks WHERE run_id = 1 AND channel_idx = $c")
	[ "$got" -ge "$acked" ] || fail "channel $c: $acked scans acknowledged, $got stored"
done

# The operator makes room and stops the run.
rm -f "$T/fs/ballast"
"$BIN/tank" run stop >"$T/stop" 2>&1 || fail "run stop after freeing space: $(cat "$T/stop")"
grep -q 'disk_full' "$T/stop" || fail "run stop does not say disk_full: $(cat "$T/stop")"
[ "$(q "SELECT status FROM runs WHERE id = 1")" = disk_full ] || fail "run 1 is not flagged disk_full"
stored=$(q "SELECT coalesce(sum(n), 0) FROM blocks WHERE run_id = 1 AND channel_idx = 0")
[ "$(q "SELECT scan_count FROM runs WHERE id = 1")" = "$stored" ] ||
    fail "run 1: scan count $(q "SELECT scan_count FROM runs WHERE id = 1"), $stored scans stored"
[ "$stored" -ge "$acked" ] || fail "run 1: $stored scans stored, $acked acknowledged"
q "SELECT detail FROM events WHERE run_id = 1 AND kind = 'disk_full'" >"$T/event"
grep -q 'full' "$T/event" || fail "no disk_full event for run 1"

"$BIN/tank" run start --speed 1 --duration 0.5 >/dev/null || fail "a run after the disk was freed"
"$BIN/tank" run wait >"$T/wait" 2>&1 || fail "run wait: $(cat "$T/wait")"
grep -q 'ok: 500 scans' "$T/wait" || fail "the next run: $(cat "$T/wait")"

# The disk full again (150 KiB left: a few seconds), and a run that ends by itself.
avail=$(df -k "$T/fs" | tail -n 1 | awk '{ print $4 }')
dd if=/dev/zero of="$T/fs/ballast" bs=1k count=$((avail - 150)) 2>/dev/null
full0=$(grep -c 'disk is full' "$T/log")
"$BIN/tank" run start --speed 2 --duration 100 >/dev/null || fail "run 3 start"
# 100 s at time_scale 10 is 10 s: its scans meet the full disk in the first.
i=0
until [ "$(grep -c 'disk is full' "$T/log")" -gt "$full0" ]; do
	i=$((i + 1))
	[ $i -lt 100 ] || fail "run 3's scans did not meet the full disk in 5 s"
	sleep 0.05
done
# The data commit that met the full disk had its first frames written
# before ENOSPC: that room stays allocated at the WAL's end, and a smaller
# transaction is stored in it with no new block.  The close is 3 frames
# (the runs page, the events leaf and index) and a data commit 3 or 6 (6
# when it takes a new page), so a close fitted when a 6-frame commit met
# the full disk 3 frames or more from the end (4 runs in 10, then 1 in 8,
# here with the buffer of 317a942).  Notes, 2
# frames each, take that room until one is refused (each stored or refused
# before the next is sent); then the close needs a block the disk has not.
n=0
while :; do
	[ $n -lt 20 ] || fail "20 notes stored on a full disk"
	full=$(grep -c 'disk is full' "$T/log")
	notes=$(q "SELECT count(*) FROM events WHERE kind = 'note'")
	"$BIN/tank" note "taking the WAL's room left on the full disk" >/dev/null || fail "tank note"
	i=0
	while [ "$(q "SELECT count(*) FROM events WHERE kind = 'note'")" = "$notes" ] &&
	    [ "$(grep -c 'disk is full' "$T/log")" = "$full" ]; do
		i=$((i + 1))
		[ $i -lt 100 ] || fail "note $((n + 1)) neither stored nor refused in 5 s"
		sleep 0.05
	done
	[ "$(q "SELECT count(*) FROM events WHERE kind = 'note'")" = "$notes" ] && break
	n=$((n + 1))
done
[ "$(q "SELECT status FROM runs WHERE id = 3")" = open ] || fail "run 3 closed before the notes were in"
if "$BIN/tank" run wait >"$T/wait3" 2>&1; then
	fail "run 3 closed although the disk was full: $(cat "$T/wait3")"
fi
grep -q 'retried' "$T/wait3" || fail "run wait does not say the close is kept: $(cat "$T/wait3")"
[ "$(q "SELECT status FROM runs WHERE id = 3")" = open ] || fail "run 3 closed on a full disk?"
rm -f "$T/fs/ballast"
i=0
while [ "$(q "SELECT status FROM runs WHERE id = 3")" = open ]; do
	i=$((i + 1))
	[ $i -lt 100 ] || fail "run 3 still open 5 s after space was freed"
	sleep 0.05
done
[ "$(q "SELECT status FROM runs WHERE id = 3")" = disk_full ] || fail "run 3: $(q "SELECT status FROM runs WHERE id = 3")"
stored3=$(q "SELECT coalesce(sum(n), 0) FROM blocks WHERE run_id = 3 AND channel_idx = 0")
[ "$(q "SELECT scan_count FROM runs WHERE id = 3")" = "$stored3" ] && [ "$stored3" -gt 0 ] ||
    fail "run 3: scan count $(q "SELECT scan_count FROM runs WHERE id = 3"), $stored3 scans stored"
q "SELECT detail FROM events WHERE run_id = 3 AND kind = 'disk_full'" | grep -q "after $stored3 scans" ||
    fail "no disk_full event for run 3: $(q "SELECT kind, detail FROM events WHERE run_id = 3")"
grep -q 'run 3 closed on retry: disk_full' "$T/log" || fail "the retried close is not logged"
"$BIN/tank" run start --speed 1 --duration 0.5 >/dev/null || fail "run 4 after the disk was freed"
"$BIN/tank" run wait >"$T/wait" 2>&1 || fail "run 4 wait: $(cat "$T/wait")"
grep -q 'ok: 500 scans' "$T/wait" || fail "run 4: $(cat "$T/wait")"
rig_tankd_stop || fail "tankd exited $? on SIGTERM"
[ "$(q 'PRAGMA integrity_check')" = ok ] || fail "integrity_check at the end"
echo "disk full: run 1 flagged disk_full with $stored scans stored ($acked acknowledged" \
    "before and during the failure, all present); event: $(cat "$T/event");" \
    "run 3, closed on a full disk, disk_full with $stored3 scans once space was freed" \
    "($n notes took the room its last commit left)"
