#!/bin/sh
# t_crashloop.sh - kill -9 of tankd at random moments of a replay session
# at full speed, many times over one database, and after every kill:
#
#   - PRAGMA integrity_check is ok;
#   - every scan tankd acknowledged before the kill is stored: tankd -v
#     prints "ack: run R scans S committed" once a commit has returned, and
#     "run R closed: STATUS, S scans" once a close has; for each run the
#     blocks of every channel must hold at least the last S acknowledged,
#     and a run acknowledged closed must be stored closed with that count;
#   - after the restart (the next round), every run the kill left open is
#     "interrupted", with its scan count equal to the scans stored and an
#     "interrupted" event, and no closed run was touched.
# A last clean round replays the whole session and stops with SIGTERM: the
# database ends with no open run, and the replayed session's blocks are
# byte-identical to the recording's.
#
# The recording is tests/data/session.db (4 runs, 1 825 scans of 3
# channels); replayed with a commit every 5 scans (commit_interval_s 0.05
# at 100 Hz), a round takes a fraction of a second, and the kill moment is
# uniform over the measured length of an uninterrupted replay, so kills
# land in start-up, session and run opening, the block stream and the
# closes alike.  CRASHLOOP_N rounds (default 20; 4 under valgrind);
# CRASHLOOP_SEED makes the moments reproducible.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_rig.sh"
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
vg=${TANK_VALGRIND:-}
if [ -n "$vg" ]; then N=${CRASHLOOP_N:-4}; else N=${CRASHLOOP_N:-20}; fi
SEED=${CRASHLOOP_SEED:-$(($(date +%s) % 100000))}
REC=$TOP/tests/data/session.db
[ -f "$REC" ] || { echo "no recorded session $REC"; exit 77; }

T=$(mktemp -d "${TMPDIR:-/tmp}/crashloop.XXXXXX")
pid=
cleanup() {
	[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT INT TERM
# A copy: SQLite (and the replay source) may leave -wal/-shm files beside
# what they open, and the source tree must stay as committed.
SRC=$T/recorded.db
cp "$REC" "$SRC"
fail() {
	echo "FAIL (round $round, seed $SEED): $*"
	[ -f "$T/log" ] && sed 's/^/    tankd: /' "$T/log" | tail -n 15
	exit 1
}
DB=$T/tank.db
q() { sqlite3 -batch -noheader "$DB" "$@"; }

cat >"$T/tankd.conf" <<EOF
[daq]
source = replay
commit_interval_s = 0.05
[storage]
database = $DB
calib_dir = $TOP/calib
[control]
socket = $T/tankd.sock
[replay]
from = $SRC
rate = max
$(rig_channels)
EOF

now_ms() { date +%s%3N; }
start() {
	: >"$T/log"
	# shellcheck disable=SC2086
	$vg "$BIN/tankd" -d -v -f "$T/tankd.conf" 2>"$T/log" >/dev/null </dev/null &
	pid=$!
}
wait_log() {	# PATTERN SECONDS
	end=$(($(now_ms) + $2 * 1000))
	while [ "$(now_ms)" -lt $end ]; do
		grep -q -- "$1" "$T/log" && return 0
		kill -0 "$pid" 2>/dev/null || return 1
		sleep 0.02
	done
	return 1
}
stop_clean() {
	rig_tankd_stop || fail "tankd exited $? on SIGTERM"
}

# Runs the kill left open, by id: checked after the next restart.
open_before=

# One query each for what the checks compare: scans stored per run and
# channel, the runs, and the interrupted events (the sqlite3 shell costs
# more than the queries).
snapshot() {
	q "PRAGMA integrity_check;
	    SELECT 'T', count(*) FROM sqlite_master WHERE name = 'blocks';" >"$T/snap" 2>&1
	ic=$(grep -v '^T|' "$T/snap")
	: >"$T/stored"; : >"$T/runs"; : >"$T/ievents"
	# killed before the schema was made: an empty file is all there is
	grep -qx 'T|1' "$T/snap" || return 0
	q "SELECT 'S', run_id, channel_idx, sum(n) FROM blocks GROUP BY 2, 3;
	    SELECT 'R', id, status, scan_count FROM runs ORDER BY id;
	    SELECT 'E', run_id, count(*) FROM events WHERE kind = 'interrupted' GROUP BY 2" >"$T/snap"
	sed -n 's/^S|//p' "$T/snap" >"$T/stored"
	sed -n 's/^R|//p' "$T/snap" >"$T/runs"
	sed -n 's/^E|//p' "$T/snap" >"$T/ievents"
}

check_after_kill() {
	snapshot
	[ "$ic" = ok ] || fail "integrity_check: $(echo "$ic" | head -n 3)"
	# the last acknowledged count of every run, against every channel's blocks
	sed -n 's/^tankd: ack: run \([0-9]*\) scans \([0-9]*\) committed$/\1 \2/p' "$T/log" |
	    awk '{ if ($2 > m[$1]) m[$1] = $2 } END { for (r in m) print r, m[r] }' >"$T/acked"
	bad=$(awk -F'[ |]' 'FILENAME == ARGV[1] { got[$1 " " $2] = $3; next }
	    { for (c = 0; c < 3; c++) if (got[$1 " " c] + 0 < $2 + 0)
		print "run " $1 " channel " c ": " $2 " scans acknowledged, " got[$1 " " c] + 0 " stored" }' \
	    "$T/stored" "$T/acked")
	[ -z "$bad" ] || fail "$bad"
	acks=$((acks + $(wc -l <"$T/acked")))
	sed -n 's/^tankd: run \([0-9]*\) closed: \([a-z_]*\), \([0-9]*\) scans.*/\1 \2 \3/p' "$T/log" >"$T/closed"
	bad=$(awk -F'[ |]' 'FILENAME == ARGV[1] { st[$1] = $2 " " $3; next }
	    { if (st[$1] != $2 " " $3) print "run " $1 " acknowledged closed \x27" $2 " " $3 "\x27, stored \x27" st[$1] "\x27" }' \
	    "$T/runs" "$T/closed")
	[ -z "$bad" ] || fail "$bad"
	closes=$((closes + $(wc -l <"$T/closed")))
	open_before=$(awk -F'|' '$2 == "open" { printf "%s ", $1 }' "$T/runs")
	grep -v '|open|' "$T/runs" >"$T/closed_runs" || true
}

check_recovered() {
	snapshot
	[ "$ic" = ok ] || fail "integrity_check after restart: $(echo "$ic" | head -n 3)"
	for run in $open_before; do
		got=$(awk -F'|' -v r="$run" '$1 == r { print $2 "|" $3 }' "$T/runs")
		stored=$(awk -F'|' -v r="$run" '$1 == r && $2 == 0 { print $3 }' "$T/stored")
		[ "${got%%|*}" = interrupted ] || fail "run $run was open at the kill, is '${got%%|*}' after restart"
		[ "${got#*|}" = "${stored:-0}" ] ||
		    fail "run $run: interrupted with scan count ${got#*|}, ${stored:-0} scans stored"
		grep -q "^$run|" "$T/ievents" || fail "run $run: no 'interrupted' event"
		interrupted=$((interrupted + 1))
	done
	# what was closed before the kill is untouched by the recovery
	grep -Fxf "$T/closed_runs" "$T/runs" >"$T/still" || true
	cmp -s "$T/closed_runs" "$T/still" || fail "a run closed before the kill changed on restart"
}

# Round 0: one uninterrupted replay, to know how long one takes.
round=0
t0=$(now_ms)
start
# "replay finished" is the source's end; the writer drains after it, so
# the length of a round is until the last run of the recording is closed.
nruns=$(sqlite3 -batch "$SRC" "SELECT count(*) FROM runs")
end=$(($(now_ms) + 60000))
while [ "$(grep -c ' closed: ' "$T/log")" -lt "$nruns" ]; do
	[ "$(now_ms)" -lt $end ] && kill -0 "$pid" 2>/dev/null || fail "the replay did not finish"
	sleep 0.005
done
D=$(($(now_ms) - t0))
L0=$(wc -l <"$T/log")
stop_clean
[ "$(q "SELECT count(*) FROM runs WHERE status = 'open'")" = 0 ] || fail "open runs after a clean stop"
rm -f "$DB" "$DB-wal" "$DB-shm"

acks=0 closes=0 interrupted=0 early=0
round=1
while [ $round -le $N ]; do
	# The moment: after a random line k of the uninterrupted round's log
	# (start-up, session, each run's opening, acknowledgements and closes),
	# plus up to 20 ms, so kills spread over the session's phases.
	set -- $(awk -v s="$SEED" -v r="$round" -v l="$L0" 'BEGIN { srand(s + 7919 * r);
	    printf "%d %.3f", rand() * l, rand() * 0.02 }')
	k=$1 extra=$2
	start
	if [ -n "$open_before" ]; then
		# recovery runs before the daemon says it started
		wait_log "started: source" 20 || fail "tankd did not restart"
		check_recovered
	fi
	# A shell polling loop is slower than a replay at full speed (and awk
	# buffers its input): the shell's read takes the log line by line as
	# tail -f hands it over, and the kill follows line k at once.
	timeout 30 tail -n +1 -f -s 0.002 --pid="$pid" "$T/log" | {
		n=0
		while [ $n -lt "$k" ] && IFS= read -r _line; do n=$((n + 1)); done
		sleep "$extra"
		kill -KILL "$pid" 2>/dev/null && echo killed
	} >"$T/killed"
	grep -q killed "$T/killed" || fail "tankd died by itself before the kill"
	wait "$pid" 2>/dev/null
	pid=
	grep -q "session [0-9]* started" "$T/log" || early=$((early + 1))
	check_after_kill
	round=$((round + 1))
done

# Last round: restart, recover, replay to the end, stop cleanly.
start
wait_log "started: source" 20 || fail "tankd did not restart"
check_recovered
wait_log "replay finished" 60 || fail "the last replay did not finish"
stop_clean
[ "$(q 'PRAGMA integrity_check')" = ok ] || fail "integrity_check at the end"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'open'")" = 0 ] || fail "open runs at the end"
# the last session replayed whole: its blocks equal the recording's
last=$(q "SELECT max(id) FROM sessions")
sqlite3 -batch "$SRC" "SELECT r.seq, b.channel_idx, b.first_scan, b.n, hex(b.raw) FROM blocks b
    JOIN runs r ON r.id = b.run_id ORDER BY 1, 2, 3" >"$T/src_blocks"
q "SELECT r.seq, b.channel_idx, b.first_scan, b.n, hex(b.raw) FROM blocks b
    JOIN runs r ON r.id = b.run_id WHERE r.session_id = $last ORDER BY 1, 2, 3" >"$T/dst_blocks"
cmp -s "$T/src_blocks" "$T/dst_blocks" || fail "the last replay's blocks differ from the recording's"

echo "crash loop: $N kill -9 survived (seed $SEED, replay $D ms / $L0 log lines, $early before the session opened);" \
    "$acks acknowledged run counts and $closes acknowledged closes found stored;" \
    "$interrupted open runs marked interrupted on restart; $(q 'SELECT count(*) FROM sessions') sessions in one database"
