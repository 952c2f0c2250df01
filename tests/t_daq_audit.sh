#!/bin/sh
# t_daq_audit.sh - what a lab does with a recording that the README's
# acquisition section covers and that went wrong (the 2026-12-14 README
# audit):
# 1. `tank export` of a run while tankd records it: every channel is read
#    from one snapshot of the database.  Each channel was read in a
#    transaction of its own, so blocks committed between two channels'
#    reads made the export refuse the run ("channel drag has other scans
#    than channel speed", as for a damaged recording); it did so in about
#    half the exports of a run being recorded at 10,000 scans a second of
#    wall time.  30 exports here: the old code passes them all with a
#    probability far below 1e-6 (measured: 3 of 6 failed).
# 2. `tank replay --from X --to Y` with X and Y one file by two names
#    (./X, a symbolic link): refused with exit 2 and the file unchanged.
#    Only the same spelling was refused; the copy was appended to the
#    recording as a new session, which `tank report` takes as the newest.
# 3. `tank plan` with a speed the carriage cannot reach on a later row:
#    refused with file, line and field before anything is recorded, as the
#    README says of a bad row.  The speed was only checked by tankd's run
#    start, so the rows before it were recorded and the plan then stopped.
# 4. `tankd --help` and `-h` print the usage on stdout and exit 0, as every
#    tank command does (it said "invalid option -- '-'" and exited 2); an
#    unknown option is still a usage error.
# 5. `tank monitor --interval abc` names the value it refused, as --count
#    does (it said only "--interval: 0.05..60 seconds").
set -u
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
TOP=$(cd "$TOP" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_audit
fail() { echo "FAIL: $*"; exit 1; }

# 4 and 2 first: no daemon needed
for h in --help -h; do
	"$BIN/tankd" $h >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 0 ] || fail "tankd $h: exit $rc, want 0: $(cat "$tmp/err")"
	grep -q '^usage: tankd \[-dnv\] \[-f file\]' "$tmp/out" || fail "tankd $h: no usage on stdout"
done
"$BIN/tankd" -x >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "tankd -x: exit $rc, want 2"
"$BIN/tank" monitor --interval abc --socket "$tmp/none.sock" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "monitor --interval abc: exit $rc, want 2"
grep -qF "tank monitor: --interval: expected 0.05..60 seconds, got 'abc'" "$tmp/err" ||
	fail "monitor --interval abc said: $(cat "$tmp/err")"

cp "$TOP/tests/data/session.db" "$tmp/rec.db"
sum=$(sha256sum < "$tmp/rec.db")
ln -s rec.db "$tmp/link.db"
for to in "$tmp/./rec.db" "$tmp/link.db"; do
	"$BIN/tank" replay --from "$tmp/rec.db" --to "$to" >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] || fail "replay --to $to (the source): exit $rc, want 2: $(cat "$tmp/err")"
	grep -qF "are the same file" "$tmp/err" || fail "replay --to $to said: $(cat "$tmp/err")"
	[ "$(sha256sum < "$tmp/rec.db")" = "$sum" ] || fail "replay --to $to changed the recording"
done
# a real copy still works
"$BIN/tank" replay --from "$tmp/rec.db" --to "$tmp/copy.db" >/dev/null 2>"$tmp/err" ||
	fail "replay to a new file: $(cat "$tmp/err")"

# 1. export while recording
printf 'speed_mps,r_total_n,trim_deg\n0,0,0\n5,10,2\n' > "$tmp/response.csv"
{ printf '[daq]\nsource = sim\nrate_hz = 200\ncommit_interval_s = 0.5\nbuffer_s = 300\n'
  printf '[storage]\ndatabase = tank.db\ncalib_dir = %s/calib\ncalib_max_age_days = 0\n' "$TOP"
  printf '[control]\nsocket = tankd.sock\n[sim]\nresponse = response.csv\ntime_scale = 50\n'
  rig_channels; } > "$tmp/tankd.conf"
rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
t="$BIN/tank"
$t session new --socket "$tmp/tankd.sock" >/dev/null || fail "session new"
printf 'run,speed_mps,wait_s\n1,0.5,0\n2,9,0\n' > "$tmp/plan.csv"
$t plan "$tmp/plan.csv" --socket "$tmp/tankd.sock" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "plan with 9 m/s on line 3: exit $rc, want 1"
grep -qF "$tmp/plan.csv:3: speed_mps: 9 m/s is above the carriage's 6 m/s" "$tmp/err" ||
	fail "plan with 9 m/s on line 3 said: $(cat "$tmp/err")"
[ "$($t runs --db "$tmp/tank.db" --csv | wc -l)" -eq 1 ] ||
	fail "plan with 9 m/s on line 3 recorded: $($t runs --db "$tmp/tank.db")"
$t run start --speed 1 --socket "$tmp/tankd.sock" >/dev/null || fail "run start"
sleep 0.3
i=0 prev=0
while [ $i -lt 30 ]; do
	"$t" export --db "$tmp/tank.db" --run 1 --csv >"$tmp/x.csv" 2>"$tmp/err" ||
		fail "export $i of the run being recorded: $(cat "$tmp/err")"
	# every row whole, the scans 0..n-1 in order
	awk -F, 'NR == 1 { nf = NF; next } NF != nf || $2 != NR - 2 { bad = NR } END { exit bad ? 1 : 0 }' \
		"$tmp/x.csv" || fail "export $i: a row not whole or out of order"
	n=$(($(wc -l < "$tmp/x.csv") - 1))
	[ "$n" -ge "$prev" ] || fail "export $i: $n scans, fewer than the $prev before"
	prev=$n
	i=$((i + 1))
done
[ "$prev" -gt 0 ] || fail "the exports held no scan"
$t run stop --socket "$tmp/tankd.sock" >/dev/null || fail "run stop"
echo "t_daq_audit: ok"
