#!/bin/sh
# t_report_budget.sh - the uncertainty budget of the report's channel table
# and what its k = 2 covers, by hand from what the report and the database
# show.
#
# On a copy of tests/data/session.db (its calibration records read with
# sqlite3):
#  - u_hyst of every channel row is the record's hysteresis h as a
#    rectangular distribution of half-width h/2, h / (2 sqrt 3) (ISO GUM
#    4.3.7), "-" where the record has none (speed6: hysteresis = n/a);
#    tolerance 0.1 %, the table's 3 significant digits rounding by at most
#    0.07 % here;
#  - U = 2 sqrt(u_A^2 + u_B^2 + u_zero^2 + u_hyst^2) from the row's own
#    columns, within 1 % (four values rounded to 3 digits);
#  - the coverage sentence: the drag's effective degrees of freedom at the
#    run it names is u^4 / (u_B^4 / dof_fit + u_A^4 / (N_eff - 1) +
#    u_hyst^4 / nu_h) (Welch-Satterthwaite, GUM G.4.1) from that run's row,
#    nu_h = h^2 / (4 s_fit^2) from the record's hysteresis and residual_sd
#    (GUM G.4.2 with du/u = sqrt(2) s_fit / h), within 5 %
#    (fourth powers of 3-digit values, then rounded to an integer); the k
#    for 95 % it gives speed and trim is the Student t quantile t(0.975, nu)
#    of a printed table (NIST/SEMATECH e-Handbook 1.3.6.7.2: nu 12 2.179,
#    14 2.145), to the report's 2 decimals;
#  - the error summary's "RMS of (test - pred) / U" of R/W and trim, model
#    scale, is sqrt(mean(((test - pred) / (2 u))^2)) over comparison.csv's
#    rows (its columns r_over_w_test, r_over_w_pred, u_r_over_w and the
#    trim's), to the table's 2 decimals (within 0.006);
#  - comparison.csv's header as it was, u_r_over_w_pred_speed added last,
#    and the report's sentence on it.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_report_budget
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to read the session"
# tank report stores its comparison: on a copy.
cli_session_copy

$tank report --db "$db" --session 1 --out "$tmp/r" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report: $(cat "$tmp/err")"
md=$tmp/r/report.md
# key = value of calibration ID's record
rec() { sqlite3 "$db" "SELECT record FROM calibrations WHERE id = '$1'" |
    awk -F' = ' -v k="$2" '$1 == k { print $2; exit }'; }

hdr='| run | channel | quantity | unit | calibration | n | mean | sd | steadiness | N_eff | u_A | u_B | u_zero | u_hyst | U = 2u |'
grep -qxF "$hdr" "$md" || fail "channel table header: $(grep -F '| run | channel' "$md")"
awk -v h="$hdr" '$0 == h { on = 1; getline; next } on && !/^\|/ { exit } on' "$md" > "$tmp/rows"
[ "$(wc -l < "$tmp/rows")" -ge 6 ] || fail "channel table has $(wc -l < "$tmp/rows") rows"
for id in $(awk -F' \\| ' '{ print $5 }' "$tmp/rows" | sort -u); do
	h=$(rec "$id" hysteresis)
	[ -n "$h" ] || fail "$id: no hysteresis key"
	awk -F' \\| ' -v id="$id" -v h="$h" '
	function sq(v) { return v == "-" ? 0 : v * v }
	$5 == id {
		n++
		if (h == "n/a") { if ($14 != "-") { print "u_hyst " $14 " where " id " has none"; bad = 1 } }
		else {
			want = h / (2 * sqrt(3))
			if ($14 == "-" || ($14 - want) / want > 1e-3 || (want - $14) / want > 1e-3) {
				print id ": u_hyst " $14 ", h/(2 sqrt 3) " want; bad = 1
			}
		}
		u = sqrt(sq($11) + sq($12) + sq($13) + sq($14))
		U = $15 + 0
		if (U <= 0 || (2 * u - U) / U > 0.01 || (U - 2 * u) / U > 0.01) {
			print id " run " $1 ": U " U ", 2 sqrt(sum) " 2 * u; bad = 1
		}
	}
	END { if (!n) { print "no row of " id; bad = 1 } exit bad }' "$tmp/rows" || fail "budget of $id"
done

cov=$(grep '^Coverage: k = 2 is about 95 % for large degrees of freedom only' "$md") ||
	fail "no coverage sentence: $(grep -i 'k = 2' "$md")"
dnu=$(echo "$cov" | sed -n 's/.* drag \([0-9]*\) (run \([0-9]*\)).*/\1 \2/p')
[ -n "$dnu" ] || fail "coverage sentence names no drag dof: $cov"
set -- $dnu
dof=$(rec lc50n-2026-12-12 dof)
hy=$(rec lc50n-2026-12-12 hysteresis)
sf=$(rec lc50n-2026-12-12 residual_sd)
awk -F' \\| ' -v nu="$1" -v run="$2" -v dof="$dof" -v h="$hy" -v sf="$sf" '
$1 == "| " run && $3 == "drag" {
	u = $15 / 2
	nu_h = h * h / (4 * sf * sf)
	hand = u ^ 4 / ($12 ^ 4 / dof + $11 ^ 4 / ($10 - 1) + $14 ^ 4 / nu_h)
	ok = (nu - hand) / hand < 0.05 && (hand - nu) / hand < 0.05
	if (!ok) print "drag nu " nu ", by hand " hand
	found = 1
}
END { exit !(found && ok) }' "$tmp/rows" || fail "drag's effective dof: $cov"
echo "$cov" | grep -qF "speed 12 (run 4), k = 2 covering" || fail "speed's dof: $cov"
echo "$cov" | grep -qF "(95 % needs k = 2.18); drag" || fail "speed's k for 95 %: $cov"
echo "$cov" | grep -qE "trim 14 \(run [0-9]+\), k = 2 covering [0-9.]+ % \(95 % needs k = 2.15\)" ||
	fail "trim's k for 95 %: $cov"

# rms_u T P U: from comparison.csv, by column name.
rms_u() {
	awk -F, -v t="$1" -v p="$2" -v u="$3" '
	NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	$c[u] > 0 { z = ($c[t] - $c[p]) / (2 * $c[u]); s += z * z; n++ }
	END { if (n) printf "%.6f", sqrt(s / n) }' "$tmp/r/comparison.csv"
}
# summary ROW: the last cell of the error summary's row named ROW.
summary() { grep -F "| $1 |" "$md" | head -1 | awk -F' \\| ' '{ sub(/ \|$/, "", $NF); print $NF }'; }
for q in "R/W, model scale:r_over_w_test:r_over_w_pred:u_r_over_w" \
    "trim (deg), model scale:trim_deg_test:trim_deg_pred:u_trim_deg"; do
	name=${q%%:*} cols=${q#*:}
	want=$(rms_u $(echo "$cols" | tr : ' '))
	got=$(summary "$name")
	[ -n "$want" ] && [ -n "$got" ] || fail "$name: report '$got', by hand '$want'"
	awk -v a="$got" -v b="$want" 'BEGIN { exit !(a - b < 0.006 && b - a < 0.006) }' ||
		fail "$name: RMS of (test - pred) / U '$got', by hand $want"
done
# comparison.csv: the speed's part added at the end, the columns before it as they were.
head -1 "$tmp/r/comparison.csv" | grep -q '^run,seq,speed_mps,fn_vol,r_over_w_test,r_over_w_pred,trim_deg_test,trim_deg_pred,u_r_over_w,u_trim_deg,.*,wetted_reference,wetted_area_m2,wetted_length_m,ship_why,u_r_over_w_pred_speed$' ||
	fail "comparison.csv header: $(head -1 "$tmp/r/comparison.csv")"
grep -q '^The prediction is taken at the measured speed, whose u(V) reaches the comparison' "$md" ||
	fail "no sentence on the speed's part"
grep -qF "| mean abs. relative error | RMS of (test - pred) / U |" "$md" ||
	fail "error summary header: $(grep -F '| quantity | n |' "$md")"
exit 0
