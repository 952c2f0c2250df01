#!/bin/sh
# t_lib_rig.sh - lib_rig.sh's stop and poll helpers keep the checks of the
# code the tankd tests wrote out before they shared them (T41/T42), shown
# on stand-in children (no tankd: the helpers only signal and wait):
#
#  1. rig_tankd_stop of a child already gone, one that left with 0 before
#     its SIGTERM, ends the caller with exit 1 even where it is called as
#     `rig_tankd_stop || ...` (set -e off inside it): the bare `kill -TERM`
#     under set -e the tests had failed there, while wait alone gives the
#     child's 0, a clean stop (89d6cbf's helper; checked);
#  2. a child that answers SIGTERM with exit 3: rig_tankd_stop returns 3,
#     $pid cleared (no non-zero exit swallowed);
#  3. rig_until runs its command TRIES times at most, returns 1 when it
#     never succeeded and 0 at the first success;
#  4. rig_tmp's exit trap removes $tmp when the tankd in $pid is already
#     gone under set -e (its kill's failure ended the trap before the rm,
#     leaving /tmp/NAME.* after each such failure; checked);
#  5. rig_sim_conf's unknown key and rig_channels' unknown name end a set -e
#     test inside '{ ... && ...; } > FILE' (they returned 1 there, which
#     set -e does not act on: the test went on with a short file; checked).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_lib_rig
fail() { echo "FAIL: $*"; exit 1; }

# 1. A child gone before its stop.  The test's shell reaps an exited child
# on its own (dash does); where it keeps it as a zombie its kill cannot
# fail, nothing the helper could miss.
true &
pid=$!
reaped() { ! kill -0 "$pid" 2>/dev/null; }
rig_until 100 0.05 reaped ||
	{ echo "this shell keeps an exited child (a zombie kill reaches): nothing to check"; exit 77; }
rc=0
(rig_tankd_stop 2> "$tmp/err" || :) || rc=$?
[ $rc -eq 1 ] || fail "rig_tankd_stop of a child gone with 0, called with ||: exit $rc, want 1"
grep -q "was gone before its SIGTERM" "$tmp/err" || fail "rig_tankd_stop said: $(cat "$tmp/err")"
pid=

# 2. A child answering SIGTERM with 3, its trap set before the signal.
sh -c 'trap "exit 3" TERM; touch "$1"; while :; do sleep 0.05; done' sh "$tmp/ready" &
pid=$!
rig_until 100 0.05 test -e "$tmp/ready" || fail "the stand-in child never set its trap"
rc=0
rig_tankd_stop || rc=$?
[ $rc -eq 3 ] || fail "rig_tankd_stop of a child exiting 3: returned $rc"
[ -z "$pid" ] || fail "rig_tankd_stop left pid $pid"

# 3. rig_until's tries.
n=0
never() { n=$((n + 1)); return 1; }
rc=0
rig_until 4 0 never || rc=$?
[ $rc -eq 1 ] && [ $n -eq 4 ] || fail "rig_until 4 of a command never true: returned $rc after $n tries"
n=0
third() { n=$((n + 1)); [ $n -ge 3 ]; }
rig_until 4 0 third || fail "rig_until 4 of a command true at its third try returned $?"
[ $n -eq 3 ] || fail "rig_until ran a command true at its third try $n times"

# 4. rig_tmp's cleanup at exit removes the scratch directory when its
# tankd is already gone, a test under set -e ending on that failure.
left=$(TOP=$TOP sh -c 'set -e; . "$TOP/tests/lib_rig.sh"; rig_tmp t_lib_rig_inner
	true & pid=$!; wait "$pid"; echo "$tmp"; exit 1') || :
[ -n "$left" ] || fail "the inner test gave no scratch directory"
[ ! -e "$left" ] || { rm -rf "$left"; fail "rig_cleanup left $left (its tankd gone, set -e)"; }

# 5. A key or channel the helpers do not know ends a set -e test where
# the tests write their configuration, in a brace group's && list (set -e
# acts on its last command's failure alone).
for bad in 'rig_sim_conf buffer=5 && rig_channels' 'rig_sim_conf && rig_channels speed drga && echo sim_noise = 0.05'; do
	rc=0
	TOP=$TOP sh -c 'set -e; . "$TOP/tests/lib_rig.sh"; { '"$bad"'; } > /dev/null; echo went on' \
	    > "$tmp/out" 2> "$tmp/err" || rc=$?
	[ $rc -eq 1 ] && [ ! -s "$tmp/out" ] && grep -q "no" "$tmp/err" ||
		fail "'$bad': exit $rc, said '$(cat "$tmp/out" "$tmp/err")'"
done
echo "ok: t_lib_rig"
