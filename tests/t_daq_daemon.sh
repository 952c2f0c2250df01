#!/bin/sh
# t_daq_daemon.sh - tankd without -d says whether it started.
#
# Before the fix daemon(3) returned at once: a start-up refusal (a foreign
# database, the file held by another tankd) went to syslog alone and tankd
# exited 0, as if it were recording.  Now the parent waits for the daemon's
# word: on a foreign database it exits 1 with the refusal on stderr; on a
# good one it exits 0 once the socket answers (no wait loop: tank status
# right after it must answer); a second one on that file exits 1 naming the
# lock.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_daemon
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
conf() {
	cat <<CONF
[daq]
source = sim
rate_hz = 200
commit_interval_s = 0.2
[storage]
database = $tmp/$1
calib_dir = $TOP/calib
[control]
socket = $tmp/$2
[sim]
response = $tmp/response.csv
time_scale = 10
$(rig_channels)
CONF
}
fail() { echo "FAIL: $*"; exit 1; }
# the daemon's pid: the process whose command line names this test's config
daemon_pid() {
	for d in /proc/[0-9]*; do
		if tr '\0' ' ' < "$d/cmdline" 2>/dev/null | grep -qF -- "-f $tmp/$1 "; then
			echo "${d#/proc/}"
			return 0
		fi
	done
	return 1
}
daemon_gone() { ! kill -0 "$pid" 2>/dev/null; }

# ---- a foreign SQLite file: refused, said on stderr, exit 1
sqlite3 foreign.db 'CREATE TABLE notes(x); INSERT INTO notes VALUES (1);'
sum0=$(cksum < foreign.db)
conf foreign.db f.sock > foreign.conf
rc=0
"$BIN/tankd" -f "$tmp/foreign.conf" > out 2> err || rc=$?
[ $rc -eq 1 ] || fail "tankd on a foreign database exited $rc, not 1: $(cat err)"
grep -q "foreign.db: an SQLite file that is not a towtank database" err ||
    fail "tankd's stderr on a foreign database: $(cat err)"
[ "$(cksum < foreign.db)" = "$sum0" ] || fail "the foreign file was written to"
[ ! -e f.sock ] || fail "a socket left by the refused start"

# ---- a good one: exit 0 once it answers
conf tank.db tankd.sock > good.conf
rc=0
"$BIN/tankd" -f "$tmp/good.conf" > out 2> err || rc=$?
pid=$(daemon_pid good.conf) || fail "no daemon after tankd exited $rc: $(cat err)"
[ $rc -eq 0 ] || fail "tankd on a good database exited $rc: $(cat err)"
[ ! -s err ] || fail "tankd said on stderr: $(cat err)"
"$BIN/tank" status --socket "$tmp/tankd.sock" > st 2>&1 || fail "status right after start: $(cat st)"

# ---- a second one on the same file: the lock's refusal, exit 1
conf tank.db tankd2.sock > second.conf
rc=0
"$BIN/tankd" -f "$tmp/second.conf" > out 2> err || rc=$?
[ $rc -eq 1 ] || fail "a second tankd on a held database exited $rc, not 1: $(cat err)"
grep -q "tank.db: another tankd or tank replay is recording into this database" err ||
    fail "the second tankd's stderr: $(cat err)"
"$BIN/tank" status --socket "$tmp/tankd.sock" > st 2>&1 || fail "the first tankd after the second: $(cat st)"

# not this shell's child (daemon(3) forked it): gone is kill -0 failing
kill -TERM "$pid"
rig_until 100 0.1 daemon_gone || fail "the daemon does not stop on SIGTERM"
pid=
echo "ok: t_daq_daemon"
