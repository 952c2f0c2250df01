#!/bin/sh
# t_daq_dbfile.sh - what others do to the database file under a running
# tankd (sim source).
#
# A second tankd on the same file (its own config and socket): before
# the fix it marked the first one's run being recorded `interrupted`
# ("crash or power loss", with the scans stored so far) and the first
# one's `run stop` was then refused ("run 1 is not open").  Now it exits 1
# naming the file, and so does a `tank replay --to` the file; the run
# stays open and closes `ok`.
#
# The file replaced (a copy moved over it) or deleted while tankd has it
# open: SQLite writes on into the open file, so before the fix every run
# after it was acknowledged `ok` and was nowhere once tankd stopped.  Now
# `run start` and `session new` are refused saying the file was deleted or
# replaced, `tank status` says so (writer_error), and a run being
# recorded when the file goes does not close `ok`.
#
# A file whose lock another holds is not written to by the refused tankd or
# replay: before the fix the lock was taken after db_open, which had
# switched a rollback-mode file to WAL and made an empty file a towtank
# database by then.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_dbfile
pid2=
trap 'rig_cleanup; [ -n "$pid2" ] && kill -TERM "$pid2" 2>/dev/null; true' EXIT
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
conf() {
	cat <<CONF
[daq]
source = sim
rate_hz = 1000
commit_interval_s = 0.2
buffer_s = 600
[storage]
database = $tmp/tank.db
calib_dir = $TOP/calib
[control]
socket = $1
[sim]
response = response.csv
time_scale = 10
$(rig_channels)
CONF
}
conf tankd.sock > tankd.conf
conf tankd2.sock > tankd2.conf
export TANK_SOCKET="$tmp/tankd.sock"
T="$BIN/tank"
q() { sqlite3 -batch -noheader tank.db "$@"; }
fail() { echo "FAIL: $*"; sed 's/^/    tankd: /' tankd.log | tail -n 8; exit 1; }
rig_tankd_start tankd.conf tankd.log tankd.sock

# ---- a second tankd, and a replay, on the file of a run being recorded
$T session new --tank t > /dev/null
$T run start --speed 2 > /dev/null
i=0
until $T status | grep -q '^committed: [1-9]'; do
	i=$((i + 1)); [ $i -lt 200 ] || fail "run 1: nothing committed"
	sleep 0.05
done
"$BIN/tankd" -d -f tankd2.conf > /dev/null 2> tankd2.log &
pid2=$!
# it must give up before it listens; one that answers on its socket is up
i=0
while kill -0 "$pid2" 2>/dev/null; do
	if $T status --socket "$tmp/tankd2.sock" > /dev/null 2>&1; then
		fail "a second tankd runs on the database; run 1: $(q 'SELECT status FROM runs WHERE id = 1')"
	fi
	i=$((i + 1)); [ $i -lt 200 ] || fail "the second tankd neither exits nor listens"
	sleep 0.05
done
rc=0
wait "$pid2" || rc=$?
pid2=
[ $rc -eq 1 ] || fail "the second tankd exited $rc, not 1: $(cat tankd2.log)"
grep -q "tank.db: another tankd or tank replay is recording into this database" tankd2.log ||
    fail "the second tankd's message: $(cat tankd2.log)"
if $T replay --from "$TOP/tests/data/session.db" --to tank.db > out 2> err; then
	fail "tank replay into the database of a run being recorded: $(cat out)"
fi
grep -q "tank.db: another tankd or tank replay is recording" err || fail "tank replay's message: $(cat err)"
[ "$(q 'SELECT status FROM runs WHERE id = 1')" = open ] ||
    fail "run 1 is $(q 'SELECT status FROM runs WHERE id = 1') while being recorded"
[ "$(q "SELECT count(*) FROM events WHERE kind = 'interrupted'")" = 0 ] || fail "an interrupted event"
$T run stop > out 2>&1 || fail "run stop: $(cat out)"
grep -q '^run 1 ok: ' out || fail "run 1: $(cat out)"
[ "$(q 'SELECT status FROM runs WHERE id = 1')" = ok ] || fail "run 1 is not stored ok"

# ---- the file replaced by a copy of itself (a backup put back)
cp tank.db copy.db
mv copy.db tank.db
if $T run start --speed 1 --duration 0.5 > out 2> err; then
	fail "a run opened into a file replaced under tankd: $(cat out)"
fi
grep -q 'tank.db: the database file was deleted or replaced while tankd had it open' err ||
    fail "run start's refusal: $(cat err)"
$T status > st || fail "status: $(cat st)"
grep -q '^writer_error: .*tank.db: the database file was deleted or replaced' st ||
    fail "status does not say the file went: $(grep writer_error st || echo none)"
if $T session new --tank t2 > out 2> err; then
	fail "a session made in a file replaced under tankd: $(cat out)"
fi
grep -q 'deleted or replaced' err || fail "session new's refusal: $(cat err)"
[ "$(q 'SELECT count(*) FROM runs')" = 1 ] || fail "runs in the copy: $(q 'SELECT count(*) FROM runs')"

# ---- a tankd of its own for the copy; the file deleted during a run
rig_tankd_stop || fail "tankd exited $? on SIGTERM"
rig_tankd_start tankd.conf tankd.log tankd.sock
$T run start --speed 2 > /dev/null || fail "run 2 start"
i=0
until $T status | grep -q '^committed: [1-9]'; do
	i=$((i + 1)); [ $i -lt 200 ] || fail "run 2: nothing committed"
	sleep 0.05
done
rm tank.db
# the writer's next commit finds it (one every 0.02 s of wall time here)
i=0
until $T status | grep -q '^writer_error: .*deleted or replaced'; do
	i=$((i + 1)); [ $i -lt 200 ] || fail "10 s after the file was deleted, status says nothing"
	sleep 0.05
done
if $T run stop > out 2>&1; then
	fail "run 2 closed into a deleted file: $(cat out)"
fi
grep -q 'deleted or replaced' out || fail "run stop's error: $(cat out)"
grep -q ' ok: ' out && fail "run 2 said ok: $(cat out)"

# ---- the lock before the first write: a file another holds is not touched
# The lock is held by this shell (flock(1) on fd 9, the flock tankd takes),
# so the file's bytes are known to be the holder's.
rig_tankd_stop || true
conf_db() { conf tankd3.sock | sed "s|^database = .*|database = $tmp/$1|"; }
cp "$TOP/tests/data/session.db" rollback.db
sqlite3 rollback.db 'PRAGMA journal_mode=DELETE;' > /dev/null
: > empty.db
for f in rollback.db empty.db; do
	conf_db "$f" > held.conf
	sum0=$(cksum < "$f")
	exec 9< "$f"
	flock -n 9 || fail "cannot lock $f"
	rc=0
	"$BIN/tankd" -d -f held.conf > /dev/null 2> held.log || rc=$?
	[ $rc -eq 1 ] || fail "tankd on the held $f exited $rc, not 1: $(cat held.log)"
	grep -q "$f: another tankd or tank replay is recording into this database" held.log ||
	    fail "tankd's message on the held $f: $(cat held.log)"
	[ "$(cksum < "$f")" = "$sum0" ] || fail "tankd refused by the lock wrote to $f"
	if $T replay --from "$TOP/tests/data/session.db" --to "$f" > out 2> err; then
		fail "tank replay into the held $f: $(cat out)"
	fi
	grep -q "$f: another tankd or tank replay is recording" err || fail "tank replay's message: $(cat err)"
	[ "$(cksum < "$f")" = "$sum0" ] || fail "tank replay refused by the lock wrote to $f"
	[ ! -e "$f-wal" ] || fail "a -wal beside the held $f"
	exec 9<&-
done
# a file not there yet: made by the lock, then a towtank database as before
conf_db new.db > new.conf
rig_tankd_start new.conf new.log tankd3.sock
[ "$(sqlite3 new.db 'PRAGMA application_id')" = 1417106539 ] || fail "new.db is not a towtank database"
rig_tankd_stop || fail "tankd on new.db exited $? on SIGTERM"
echo "second tankd and replay refused with run 1 open (closed ok); a replaced and a deleted file refused; a held file untouched"
