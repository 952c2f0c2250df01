#!/bin/sh
# t_daq_wait_run.sh - "run wait run=ID" (tank run wait --run ID) answers
# the end of that run, whatever another client started since: a bare
# "run wait" answers the next close, so a client whose run (a zero record
# of tank plan) had closed just before another client's run started took
# that run's end for its own.  Sim source at 200 Hz, time scale 10.
#
#  1. run 1, a zero record of 0.5 s (100 scans), has closed; another
#     client starts run 2 and leaves it recording: the wait for run 1
#     answers at once with run 1's end (the bare wait would wait for run 2);
#  2. a wait for run 2, the run being recorded, answers its end once it is
#     stopped, and the bare wait keeps its meaning (none recording: the
#     last run's end, at once);
#  3. a run never started, a bad id and a run closed before the last 16
#     are errors naming the run, exit 1;
#  4. after a restart, a run the tankd before stored is one tank runs
#     shows (the new tankd said it had not been started: the last run it
#     started was 0), and the next id is still one not started.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_wait_run
rig_sim_tankd
fail() { echo "$1"; cat "$tmp/tankd.log"; exit 1; }

$T session new --tank t --model m > /dev/null
$T run start --zero --duration 0.5 | grep -q '^run 1 (seq 1, zero) started$' || fail "run 1"
$T run wait > /dev/null				# run 1 has closed
$T run start --speed 1 | grep -q '^run 2 ' || fail "run 2"	# another client's

# 1: run 1's end, not run 2's (run 2 records until stopped: the bare wait would never answer)
out=$($T run wait --run 1) || fail "run wait --run 1 failed"
[ "$out" = "run 1 ok: 100 scans, 0 lost" ] || fail "run wait --run 1: '$out'"

# 2: run 2's end once it is stopped; then the bare wait, at once, the last run's
# (the wait may reach tankd before the stop or after it: run 2 is recording, closing or one of
# the runs closed, and the answer is its end either way)
$T run wait --run 2 > "$tmp/w2" & w=$!
$T run stop > /dev/null
wait $w || fail "run wait --run 2 failed"
grep -q '^run 2 ok: ' "$tmp/w2" || fail "run wait --run 2: '$(cat "$tmp/w2")'"
$T run wait | grep -q '^run 2 ok: ' || fail "bare run wait after run 2"
out=$($T run wait --run 1) || fail "run wait --run 1, later"
[ "$out" = "run 1 ok: 100 scans, 0 lost" ] || fail "run wait --run 1, later: '$out'"

# 3: errors, and a run older than the last 16 closed (CLOSED_KEPT in daq/daemon.c)
n=3
while [ $n -le 18 ]; do
	$T run start --zero --duration 0.05 > /dev/null
	$T run wait --run $n | grep -q "^run $n ok: 10 scans" || fail "run $n"
	n=$((n + 1))
done
$T run wait --run 3 | grep -q "^run 3 ok: 10 scans" || fail "run 3 not kept"
for a in 19 0 x1 2; do
	if $T run wait --run $a > /dev/null 2> "$tmp/err"; then fail "run wait --run $a: exit 0"; fi
	case $a in
	19) want="run wait: run 19: tankd has not started it (the last run it started is 18)" ;;
	2) want="run wait: run 2 is not being recorded nor one of the last 16 runs" ;;
	*) want="run wait: run: '$a' is not a run id" ;;
	esac
	grep -qF "$want" "$tmp/err" || fail "run wait --run $a: '$(cat "$tmp/err")'"
done

# 4: restarted, tankd knows the ids the one before handed out (the database's)
rig_tankd_stop || fail "tankd exit"
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
for a in 18 19; do
	if $T run wait --run $a > /dev/null 2> "$tmp/err"; then fail "restarted: run wait --run $a: exit 0"; fi
	case $a in
	18) want="run wait: run 18 is not being recorded nor one of the last 16 runs" ;;
	19) want="run wait: run 19: tankd has not started it (the last run it started is 18)" ;;
	esac
	grep -qF "$want" "$tmp/err" || fail "restarted: run wait --run $a: '$(cat "$tmp/err")'"
done
$T run start --zero --duration 0.05 | grep -q '^run 19 ' || fail "restarted: run 19"
$T run wait --run 19 | grep -q "^run 19 ok: 10 scans" || fail "restarted: run wait --run 19"
echo "ok: run 1's end while run 2 recorded, run 2's at its stop, errors for 19, 0, x1, 2; after a restart"
