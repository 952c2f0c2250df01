#!/bin/sh
# t_daq_sim_seq.sh - a run start that comes while the run before is ended
# but its opening not yet stored (a second client; a slow writer) does not
# give two runs one number's noise.
#
# The writer sleeps 2.5 s after every close ([debug] writer_delay_ms), so
# run B's opening waits behind run A's close; B's 3 s duration (0.3 s at
# time scale 10) ends it meanwhile (state closing).  B is seen opening
# before the test waits for closing: A's close says closing too, so a B
# start slower than a fixed sleep (a loaded machine, ASan) let C in first
# and B was refused.  A run C started then,
# from another client, got the next number from tankd's count, and B's
# late opening set the count back to C's number: D, the run after, drew
# C's noise, 200 of 200 drag counts equal, and the log said "the sim gave
# it the noise of number 3" for runs 2 and 4.  Now C is refused ("try
# again") until B's opening is stored, and every run's noise is its own.
# Zero records at rest with 0.05 N of noise on a 16-bit count of 0.0031 N:
# two independent runs match at about 1 in 58 of their counts (see
# t_daq_sim_noise.sh), so equal streams cannot come by chance.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_sim_seq
cp "$TOP/tests/data/response.csv" "$tmp/"
cd "$tmp"
{
	rig_sim_conf buffer_s=600 database=A.db socket=A.sock && rig_channels speed drag &&
		printf 'sim_noise = 0.05\n[debug]\nwriter_delay_ms = 2500\n'
} > A.conf
T="$BIN/tank"
start() { $T run start --zero --duration 1 --socket A.sock; }
rig_tankd_start A.conf A.log A.sock
$T session new --tank t --model m --socket A.sock > /dev/null
# until_state STATE WHAT: opening (started, not yet stored) or closing
# (ended, the writer not yet done with it)
until_state() {
	rig_until 500 0.02 rig_state_is "$1" --socket A.sock ||
		{ echo "$2 never $1 before the writer stored it"; exit 1; }
}
start > /dev/null			# A: its close holds the writer 2.5 s
until_state closing A
$T run start --zero --duration 3 --socket A.sock > b.out & b=$!	# B: opened behind it
until_state opening B			# B has reached tankd
until_state closing B			# B ended too, its opening not stored
start > c.out 2>&1 & cp=$!		# C, from another client
wait $b
start > /dev/null			# D, C's opening (old code) not stored yet
if wait $cp; then c=accepted; else c=refused; fi
$T run wait --socket A.sock > /dev/null
rig_tankd_stop
if [ $c = refused ]; then
	grep -q "still being opened by the writer; try again" c.out || { cat c.out; exit 1; }
fi
# B (run 2) is 3 s of 200 Hz, every other 1 s
n=$(sqlite3 A.db "SELECT count(*) FROM runs WHERE status = 'ok'
    AND scan_count = CASE id WHEN 2 THEN 600 ELSE 200 END")
[ "$n" = "$(sqlite3 A.db 'SELECT count(*) FROM runs')" ] || { sqlite3 A.db "SELECT * FROM runs"; exit 1; }
for r in $(sqlite3 A.db "SELECT id FROM runs"); do
	sqlite3 A.db "SELECT hex(raw) FROM blocks WHERE run_id = $r AND channel_idx = 1
	    ORDER BY first_scan" | md5sum
done > sums
[ "$(sort -u sums | wc -l)" = "$n" ] || { echo "two of $n runs drew the same noise"; exit 1; }
if grep "noise of number" A.log; then echo "a run got another number's noise"; exit 1; fi
echo "$n runs, C $c, each with its own noise"
