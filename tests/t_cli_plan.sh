#!/bin/sh
# t_cli_plan.sh - tank plan's CSV reader: what spreadsheets write (a UTF-8
# byte-order mark, CRLF, blanks around fields, trailing ",,," rows,
# quoted fields with "" and commas) is read, what is malformed is refused
# before anything is sent, naming file, line and field; and a real tankd
# (sim source) records a plan whose long note fits a control line, with
# the notes stored exactly as written, a tab included (tank note too).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_cli_plan
fails=0
T="$BIN/tank"

# Without a daemon a plan that reads well gets as far as the socket.
nosock="--socket $tmp/none.sock"
expect_read() {
	# shellcheck disable=SC2086
	if "$T" plan $nosock "$tmp/$1" > /dev/null 2> "$tmp/err"; then
		echo "$1: plan ran without a daemon"; fails=$((fails + 1)); return
	fi
	grep -q "cannot reach tankd" "$tmp/err" ||
		{ echo "$1: refused: $(cat "$tmp/err")"; fails=$((fails + 1)); }
}
expect_refused() {
	# shellcheck disable=SC2086
	if "$T" plan $nosock "$tmp/$1" > /dev/null 2> "$tmp/err"; then
		echo "$1: accepted"; fails=$((fails + 1)); return
	fi
	grep -qF -- "$2" "$tmp/err" ||
		{ echo "$1: wanted '$2', got: $(cat "$tmp/err")"; fails=$((fails + 1)); }
}

# Excel's "CSV UTF-8": a byte-order mark, CRLF, and ,,, rows below the data
printf '\357\273\277run,speed_mps,wait_s,note\r\n1,2.5,10,a\r\n,,,\r\n \r\n,,,\r\n' > "$tmp/excel.csv"
expect_read excel.csv
printf 'run, speed_mps, wait_s\n 1 , 2.5 , 10\n' > "$tmp/blanks.csv"
expect_read blanks.csv
printf '"run","speed_mps","wait_s","note"\n"1","2.5","10","say ""hi"", then go"\n' > "$tmp/quoted.csv"
expect_read quoted.csv

printf 'run,speed_mps,wait_s,note\n1,2.5,10,"a"b\n' > "$tmp/junk.csv"
expect_refused junk.csv "junk.csv:2: field 4: text after the closing quote"
printf 'run,speed_mps,wait_s,note\n1,2.5,10,"open\n' > "$tmp/open.csv"
expect_refused open.csv "open.csv:2: field 4: unterminated quote"
printf 'run,speed_mps,wait_s,run\n1,2.5,10,7\n' > "$tmp/twice.csv"
expect_refused twice.csv "twice.csv:1: run: column given twice"
# a note of 500 quotes (under the 511 a note may hold) takes 1000 bytes
# escaped on the control line: refused at load, so no row can stop a plan
# half recorded
q=$(printf '%0500d' 0 | tr 0 '"' | sed 's/"/""/g')
printf 'run,speed_mps,wait_s,note\n1,2.5,0,ok\n2,2.5,0,"%s"\n' "$q" > "$tmp/quotes.csv"
expect_refused quotes.csv "quotes.csv:3: note: too long for a control message"
printf 'run,speed_mps,wait_s\n1,2.5\n' > "$tmp/short.csv"
expect_refused short.csv "short.csv:2: wait_s: missing"
# an unquoted ',' in the note: its rest was dropped without a word; the
# empty fields of a spreadsheet's padding are still read
printf 'run,speed_mps,wait_s,note\n1,2.5,0,tow at 1, then stop\n' > "$tmp/comma.csv"
expect_refused comma.csv "comma.csv:2: field 5: 'then stop' past the header's 4 columns"
printf 'run,speed_mps,wait_s,note\n1,2.5,0,a,,\n' > "$tmp/padded.csv"
expect_read padded.csv
# a CR alone joined the run below a comment to the comment: run 1 was lost
printf 'run,speed_mps,wait_s\n# warm-up\r1,2.5,0\n2,2.5,0\n' > "$tmp/lonecr.csv"
expect_refused lonecr.csv "lonecr.csv:2: a carriage return that ends no line"
# a quoted field may hold a line break (RFC 4180 2.6; read as an
# unterminated quote before): the lines after it are still counted right
printf 'run,speed_mps,wait_s,comment\n1,2.5,0,"two\nlines"\n2,x,0,c\n' > "$tmp/multi.csv"
expect_refused multi.csv "multi.csv:4: speed_mps: not a speed in m/s: 'x'"
# a note tankd cannot take whole is refused, never sent with bytes dropped
printf 'run,speed_mps,wait_s,note\n1,2.5,0,"two\nlines"\n' > "$tmp/lf.csv"
expect_refused lf.csv "lf.csv:2: note: control character 0x0a"

# a run number names its row (--from RUN, "stopped at run N"): on two rows,
# going on from the second started at the first and recorded the rows
# between twice, so it is refused at load
printf 'run,speed_mps,wait_s\n1,2.0,0\n2,2.0,0\n1,0.3,0\n3,2.0,0\n' > "$tmp/dup.csv"
expect_refused dup.csv "dup.csv:4: run: run 1 is on line 2 too"

# --from a run no row has: the work failed (exit 1), as tank export --run 99
# of a database without run 99 is, said before the socket is tried; a
# --from that is no run number is a usage error (exit 2)
printf 'run,speed_mps,wait_s\n1,2.0,0\n2,2.5,0\n' > "$tmp/two.csv"
plan_status() {
	st=0
	# shellcheck disable=SC2086
	"$T" plan $nosock "$@" > /dev/null 2> "$tmp/err" || st=$?
}
plan_status --from 9 "$tmp/two.csv"
[ $st -eq 1 ] || { echo "--from 9: exit $st, not 1"; fails=$((fails + 1)); }
grep -qxF "tank plan: $tmp/two.csv: --from 9: no row has run 9" "$tmp/err" ||
	{ echo "--from 9: $(cat "$tmp/err")"; fails=$((fails + 1)); }
plan_status --from x "$tmp/two.csv"
[ $st -eq 2 ] || { echo "--from x: exit $st, not 2"; fails=$((fails + 1)); }
grep -qF "tank plan: --from: expected a run number >= 0 of the plan, got 'x'" "$tmp/err" ||
	{ echo "--from x: $(cat "$tmp/err")"; fails=$((fails + 1)); }

# A real daemon: the plan above as a spreadsheet writes it, with a 500-byte
# note (fits one control line of 1023 bytes; refused mid-plan before).
cp "$TOP/tests/data/response.csv" "$tmp/"
{
	rig_sim_conf rate_hz=100 commit_interval_s=1 buffer_s=300 zero_s=0.5 time_scale=200 &&
		rig_channels
} > "$tmp/tankd.conf"
cd "$tmp"
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
"$T" session new --socket "$tmp/tankd.sock" > /dev/null
long=$(printf '%0500d' 0 | tr 0 n)
printf '\357\273\277run,speed_mps,wait_s,note\r\n1,2.0,0,"say ""hi"", then go"\r\n2,2.5,0,%s\r\n,,,\r\n' "$long" > "$tmp/plan.csv"
if ! "$T" plan --socket "$tmp/tankd.sock" "$tmp/plan.csv" > "$tmp/plan.out" 2> "$tmp/plan.err"; then
	echo "plan failed: $(cat "$tmp/plan.err")"; fails=$((fails + 1))
fi
[ "$(grep -c " ok, " "$tmp/plan.out")" = 2 ] ||
	{ echo "plan runs: $(cat "$tmp/plan.out")"; fails=$((fails + 1)); }
[ "$(sqlite3 tank.db "SELECT note FROM runs WHERE kind = 'run' AND seq = 2")" = 'say "hi", then go' ] ||
	{ echo "note 1: $(sqlite3 tank.db "SELECT seq, note FROM runs")"; fails=$((fails + 1)); }
[ "$(sqlite3 tank.db "SELECT note FROM runs WHERE kind = 'run' AND seq = 4")" = "$long" ] ||
	{ echo "note 2 not stored whole"; fails=$((fails + 1)); }
# A tab in a note is stored as typed (it was dropped: "heel<TAB>5" stored
# "heel5"), by tank note and by a plan; a line break is refused.
tab=$(printf 'heel\t5 deg')
"$T" note --socket "$tmp/tankd.sock" "$tab" ||
	{ echo "note with a tab refused"; fails=$((fails + 1)); }
printf 'run,speed_mps,wait_s,note\n3,2.0,0,"%s"\n' "$tab" > "$tmp/tab.csv"
"$T" plan --no-zero --socket "$tmp/tankd.sock" "$tmp/tab.csv" > /dev/null 2> "$tmp/plan.err" ||
	{ echo "plan with a tab: $(cat "$tmp/plan.err")"; fails=$((fails + 1)); }
# run 0 is a run number a row may hold, so --from takes it (it was refused,
# and a plan cut at run 0 said to go on with a --from 0 that did not work)
printf 'run,speed_mps,wait_s\n5,2.0,0\n0,2.0,0\n' > "$tmp/zero.csv"
"$T" plan --no-zero --from 0 --socket "$tmp/tankd.sock" "$tmp/zero.csv" > "$tmp/zero.out" \
    2> "$tmp/plan.err" || { echo "plan --from 0: $(cat "$tmp/plan.err")"; fails=$((fails + 1)); }
[ "$(cut -d: -f1 "$tmp/zero.out" | paste -sd' ' -)" = "run 0" ] ||
	{ echo "plan --from 0 ran: $(cat "$tmp/zero.out")"; fails=$((fails + 1)); }
# and with a daemon, a --from no row has records nothing
nruns=$(sqlite3 tank.db "SELECT count(*) FROM runs")
st=0
"$T" plan --no-zero --from 9 --socket "$tmp/tankd.sock" "$tmp/zero.csv" > /dev/null 2>&1 || st=$?
[ $st -eq 1 ] || { echo "plan --from 9 with tankd: exit $st, not 1"; fails=$((fails + 1)); }
[ "$(sqlite3 tank.db "SELECT count(*) FROM runs")" = "$nruns" ] ||
	{ echo "plan --from 9 recorded a run"; fails=$((fails + 1)); }
if "$T" note --socket "$tmp/tankd.sock" "$(printf 'two\nlines')" 2> "$tmp/note.err"; then
	echo "note with a line break accepted"; fails=$((fails + 1))
fi
grep -q "control character 0x0a" "$tmp/note.err" ||
	{ echo "note with a line break: $(cat "$tmp/note.err")"; fails=$((fails + 1)); }
# tankd quotes a refused value back: the tab comes back as a blank, so the
# reply is still one readable line
"$T" session new --socket "$tmp/tankd.sock" --water "$(printf 'se\ta')" 2> "$tmp/water.err" &&
	{ echo "water with a tab accepted"; fails=$((fails + 1)); }
grep -qF "water: 'se a' is neither fresh nor sea" "$tmp/water.err" ||
	{ echo "water with a tab: $(cat "$tmp/water.err")"; fails=$((fails + 1)); }
noted() { [ "$(sqlite3 tank.db "SELECT count(*) FROM events WHERE kind = 'note'")" -gt 0 ]; }
rig_until 100 0.1 noted || :
[ "$(sqlite3 tank.db "SELECT count(*) FROM events WHERE kind = 'note' AND detail = '$tab'")" = 1 ] ||
	{ echo "tab note: $(sqlite3 tank.db "SELECT detail FROM events WHERE kind = 'note'" | od -c)"
	  fails=$((fails + 1)); }
[ "$(sqlite3 tank.db "SELECT count(*) FROM runs WHERE kind = 'run' AND note = '$tab'")" = 1 ] ||
	{ echo "tab plan note: $(sqlite3 tank.db "SELECT seq, note FROM runs" | od -c | head)"
	  fails=$((fails + 1)); }
# A run aborted by another client while the plan goes on to its end: the
# plan exits 1 and says so on stderr (it said it only in the run's stdout
# line, and exited 1 with nothing on stderr).  Row 7 at 0.3 m/s is long
# enough for the watcher to see it recording; row 8 then runs to its end.
printf 'run,speed_mps,wait_s\n7,0.3,0\n8,2.0,0\n' > "$tmp/ab.csv"
recording() { "$T" status --socket "$tmp/tankd.sock" 2>/dev/null | grep -qx 'state: recording'; }
( rig_until 1000 0.01 recording && "$T" run stop --abort --socket "$tmp/tankd.sock" > /dev/null ) &
watcher=$!
st=0
"$T" plan --no-zero --socket "$tmp/tankd.sock" "$tmp/ab.csv" > "$tmp/ab.out" 2> "$tmp/ab.err" || st=$?
wait "$watcher" || { echo "the abort of row 7 did not happen"; fails=$((fails + 1)); }
[ $st -eq 1 ] || { echo "plan with row 7 aborted: exit $st, not 1"; fails=$((fails + 1)); }
[ "$(cut -d' ' -f1-2,7 "$tmp/ab.out" | paste -sd';' -)" = "run 7: aborted,;run 8: ok," ] ||
	{ echo "plan with row 7 aborted: $(cat "$tmp/ab.out")"; fails=$((fails + 1)); }
[ "$(cat "$tmp/ab.err")" = "tank plan: 1 of 2 runs did not end ok (plan run and status): 7 (aborted)" ] ||
	{ echo "plan with row 7 aborted said: $(cat "$tmp/ab.err")"; fails=$((fails + 1)); }
rig_tankd_stop || { echo "tankd exit $?"; fails=$((fails + 1)); }

[ $fails -eq 0 ] || { echo "t_cli_plan: $fails failures"; exit 1; }
echo "t_cli_plan: ok"
