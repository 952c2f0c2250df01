#!/bin/sh
# t_daq_sim_noise.sh - the sim's noise is the run's own: keyed by the seed,
# the session and the run's number, so a run after a tankd restart meets new
# noise, and the same run recorded again (same seed, session and number, in
# another database) meets the same noise whatever came before it.
#
# Database A: session 1, zero record 1, tankd restarted, zero record 2.
# Database B: session 1, zero records 1 and 2 in one start.  Zero records
# at rest: the drag's truth is constant from the first scan (the lag starts
# at rest), so a count differs from another only by the noise.
#   - A's run 2 against A's run 1 at every shift of up to 400 scans: no
#     shift may match more than 1/4 of the counts.  Independent noise of
#     0.05 N on a 16-bit count of 0.0031 N (20 V / 65535 at 10 N/V) matches
#     by chance about 1 in 58 (the count's width over the spread of a
#     difference of two draws, 0.05 sqrt(4 pi), for a width far under the
#     spread; 0.04 at the best of 801 shifts in practice); before the
#     noise was keyed, one stream from the seed at each start gave run 2 run
#     1's counts shifted by the scans before the run: 100 % at that shift.
#   - B's run 2 equals A's run 2 count for count; before, its noise was the
#     start's stream at wherever run 2 began, unequal at the same index.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_sim_noise
cp "$TOP/tests/data/response.csv" "$tmp/"
conf() {
	rig_sim_conf database="$1.db" socket="$1.sock" && rig_channels speed drag &&
		echo "sim_noise = 0.05"
}
cd "$tmp"
conf A > A.conf
conf B > B.conf
T="$BIN/tank"
zero() {
	$T run start --zero --duration 4 --socket "$1.sock" > /dev/null
	$T run wait --socket "$1.sock" | grep -q "ok: 800 scans, 0 lost"
}
rig_tankd_start A.conf A1.log A.sock
$T session new --tank t --model m --socket A.sock | grep -q "^session 1$"
zero A
rig_tankd_stop
rig_tankd_start A.conf A2.log A.sock
zero A
rig_tankd_stop
rig_tankd_start B.conf B.log B.sock
$T session new --tank t --model m --socket B.sock | grep -q "^session 1$"
zero B
zero B
rig_tankd_stop
# the drag channel's counts of a run, one a line, in scan order
counts() {
	sqlite3 "$1.db" "SELECT hex(raw) FROM blocks WHERE run_id = $2 AND channel_idx = 1
	    ORDER BY first_scan" | tr -d "\n" | fold -w 4 | awk 1
}
counts A 1 > a1
counts A 2 > a2
counts B 2 > b2
[ "$(wc -l < a1)" = 800 ] && [ "$(wc -l < a2)" = 800 ] || { echo "counts: $(wc -l < a1) $(wc -l < a2)"; exit 1; }
# the counts vary (a stream of equal counts would match at every shift)
[ "$(sort -u a1 | wc -l)" -gt 20 ] || { echo "drag without noise"; exit 1; }
awk 'NR == FNR { a[FNR] = $1; n = FNR; next } { b[FNR] = $1; m = FNR }
    END { best = 0
	for (k = -400; k <= 400; k++) { eq = 0; ov = 0
		for (i = 1; i <= n; i++) if (i + k >= 1 && i + k <= m) { ov++; if (a[i] == b[i + k]) eq++ }
		if (eq / ov > best) { best = eq / ov; at = k } }
	printf "restart: best match of run 2 with run 1 %.3f at shift %d\n", best, at
	exit !(best < 0.25) }' a1 a2 || { echo "run 2 after the restart repeats run 1's noise"; exit 1; }
cmp -s a2 b2 || { echo "run 2 of session 1 with seed 1 differs from database to database"; exit 1; }
echo "run 2 of session 1: the same 800 counts in both databases"
