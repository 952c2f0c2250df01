#!/bin/sh
# t_env_output.sh - tank and tankd where their standard streams are not a
# terminal or a file: standard output full (/dev/full) or closed (>&-), a
# reader that goes away (| head -1), standard input and output closed for
# tankd.
#
# A command whose output was lost must say so and exit non-zero: tank runs,
# predict, calib show and --help exited 0 with nothing written, because the
# buffered output only failed at exit, where nobody looked (only export and
# aero checked their flush).  A closed stdout must not be handed to the
# next file opened (a calibration record, a report file), where the
# command's summary would have landed.  `tank export | head -1` ends as
# cat does, killed quietly by SIGPIPE.  tankd started as a daemon with
# stdin and stdout closed (a service manager, cron) took fds 0 and 1 for
# its start-up pipe and closed the write end with its dup2 of /dev/null:
# the starter waited for ever for a daemon that was up.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_env_output
cli_session_copy
[ -w /dev/full ] || { echo "no /dev/full: skipped"; exit 77; }

# out_full WHAT CMD...: CMD (tank's arguments) with stdout on /dev/full and
# then closed: non-zero, and a message on stderr naming standard output.
out_lost() {
	what=$1
	shift
	rc=0
	$tank "$@" > /dev/full 2> "$tmp/err" || rc=$?
	[ "$rc" -ne 0 ] || fail "$what >/dev/full exited 0"
	grep -q 'No space left on device' "$tmp/err" ||
		fail "$what >/dev/full: no ENOSPC message: $(cat "$tmp/err")"
	rc=0
	$tank "$@" >&- 2> "$tmp/err" || rc=$?
	[ "$rc" -ne 0 ] || fail "$what >&- exited 0"
	grep -q 'Bad file descriptor' "$tmp/err" ||
		fail "$what >&-: no EBADF message: $(cat "$tmp/err")"
}
out_lost "runs" runs --db "$db"
out_lost "export" export --run 2 --csv --db "$db"
out_lost "predict --csv" predict --csv
out_lost "predict" predict
out_lost "calib list" calib list --dir calib
out_lost "calib show" calib show speed6-2026-12-12 --dir calib
out_lost "reduce" reduce --db "$db"
out_lost "--help" --help
out_lost "--version" --version
grep -q '^tank: writing standard output: ' "$tmp/err" ||
	fail "--version >&-: the message says not what: $(cat "$tmp/err")"

# The message is one, the command's own where it had one (export).
$tank export --run 2 --csv --db "$db" > /dev/full 2> "$tmp/err"
[ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "export >/dev/full said: $(cat "$tmp/err")"

# A closed stdout is not the record's descriptor: the record written is
# the one written with stdout open.
mkdir "$tmp/a" "$tmp/b"
$tank calib fit calib/points/speed6-2026-12-12.csv --instrument speed6 --date 2026-12-12 \
    --operator t --out "$tmp/a/s.cal" > /dev/null || fail "calib fit"
rc=0
$tank calib fit calib/points/speed6-2026-12-12.csv --instrument speed6 --date 2026-12-12 \
    --operator t --out "$tmp/b/s.cal" >&- 2> "$tmp/err" || rc=$?
[ "$rc" -ne 0 ] || fail "calib fit >&- exited 0 (its summary went nowhere)"
grep -v '^fitted_by' "$tmp/a/s.cal" > "$tmp/open.txt"
grep -v '^fitted_by' "$tmp/b/s.cal" > "$tmp/closed.txt"
cmp -s "$tmp/open.txt" "$tmp/closed.txt" || fail "calib fit >&- wrote another record:
$(diff "$tmp/open.txt" "$tmp/closed.txt" | head)"

# A reader that leaves: SIGPIPE, quietly (141 from the shell, as cat).
# head takes the first line of more than a pipe holds (predict, 750 kB);
# export writes to a pipe whose reader is gone before it starts.
st=$( { $tank predict --csv --speeds 0.01:50:0.01 2> "$tmp/err"; echo $? > "$tmp/st"; } |
    head -n 1 > "$tmp/head"; cat "$tmp/st")
[ "$st" -eq 141 ] || fail "predict --csv | head -1: exit $st, not SIGPIPE's 141"
[ ! -s "$tmp/err" ] || fail "predict --csv | head -1 said: $(cat "$tmp/err")"
grep -q '^fn_vol,speed_mps,' "$tmp/head" || fail "predict | head -1: $(cat "$tmp/head")"
st=$( { sleep 0.5; $tank export --run 2 --csv --db "$db" 2> "$tmp/err"; echo $? > "$tmp/st"; } |
    true; cat "$tmp/st")
[ "$st" -eq 141 ] || fail "export into a closed pipe: exit $st, not SIGPIPE's 141"
[ ! -s "$tmp/err" ] || fail "export into a closed pipe said: $(cat "$tmp/err")"

# tankd with its standard input and output closed, in the foreground and as
# a daemon: it starts, answers, and its starter returns 0 at once.
cp tests/data/response.csv "$tmp/"
. "$TOP/tests/lib_rig.sh"
{ rig_sim_conf database="$tmp/tank.db" socket="$tmp/tankd.sock" && rig_channels; } > "$tmp/tankd.conf"
sed -i "s|^response = response.csv|response = $tmp/response.csv|" "$tmp/tankd.conf"
case $BIN in /*) tankd=$BIN/tankd ;; *) tankd=$TOP/$BIN/tankd ;; esac
rc=0
timeout 20 "$tankd" -f "$tmp/tankd.conf" <&- >&- 2> "$tmp/d.err" || rc=$?
[ "$rc" -eq 0 ] || fail "tankd <&- >&- as a daemon: exit $rc (124: its starter hung): $(cat "$tmp/d.err")"
$tank status --socket "$tmp/tankd.sock" > "$tmp/st.out" 2>&1 ||
	fail "the daemon started with stdin and stdout closed does not answer: $(cat "$tmp/st.out")"
dpid=$(pgrep -f "tankd -f $tmp/tankd.conf" | head -n 1)
[ -n "$dpid" ] || fail "no daemon"
kill -TERM "$dpid"
i=0
while kill -0 "$dpid" 2>/dev/null; do
	i=$((i + 1))
	[ $i -lt 100 ] || fail "the daemon did not stop on SIGTERM"
	sleep 0.1
done
"$tankd" -d -f "$tmp/tankd.conf" <&- > /dev/null 2> "$tmp/fg.err" &
pid=$!
trap 'kill -TERM $pid 2>/dev/null; rm -rf "$tmp"' EXIT
rig_until 100 0.1 "$BIN/tank" status --socket "$tmp/tankd.sock" > /dev/null 2>&1 ||
	fail "tankd -d <&- does not answer: $(cat "$tmp/fg.err")"
# a monitor whose view cannot be written stops, saying so (it ran for ever)
for out in /dev/full -; do
	rc=0
	if [ "$out" = - ]; then
		timeout 10 $tank monitor --interval 0.05 --socket "$tmp/tankd.sock" >&- 2> "$tmp/err" || rc=$?
	else
		timeout 10 $tank monitor --interval 0.05 --socket "$tmp/tankd.sock" > "$out" 2> "$tmp/err" || rc=$?
	fi
	[ "$rc" -eq 1 ] || fail "monitor >${out#-}&: exit $rc (124: it ran on): $(cat "$tmp/err")"
	grep -q '^tank monitor: writing standard output: ' "$tmp/err" ||
		fail "monitor >$out said: $(cat "$tmp/err")"
done
# fd 0 is /dev/null, not the database's lock (a stray close of stdin dropped it)
[ "$(readlink "/proc/$pid/fd/0")" = /dev/null ] ||
	fail "tankd -d <&-: fd 0 is $(readlink "/proc/$pid/fd/0")"
kill -TERM "$pid"
wait "$pid" || fail "tankd -d <&- did not stop cleanly: $(cat "$tmp/fg.err")"
echo "t_env_output: ok"
