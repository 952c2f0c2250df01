#!/bin/sh
# t_aero.sh - `tank aero` from the outside: the CSV header and columns, the
# method column, the flat-plate channel lift against its closed form
# (aerodynamics.md sec. 1), the free-air limit, and that bad input exits
# non-zero with a message naming what was wrong.
set -u
: "${BIN:=bin}" "${SHARED:=../shared}"
tank="${TANK_VALGRIND:-} $BIN/tank"
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

$tank aero --csv --airfoil flat --method amiri2014 --h-over-c 0.167 --alpha 2:8:2 \
	--aspect-ratio 4 >"$tmp/out.csv" 2>"$tmp/err" || fail "flat plate run: $(cat "$tmp/err")"
head -n 1 "$tmp/out.csv" | grep -qx 'alpha_deg,cl,cd,cdi,cm,cl_inf,cl_channel,sigma,method,status' ||
	fail "header: $(head -n 1 "$tmp/out.csv")"
[ "$(wc -l <"$tmp/out.csv")" -eq 5 ] || fail "expected 4 rows"
awk -F, 'NR > 1 && ($9 != "amiri2014" || $10 != "ok" || NF != 10) { exit 1 }' "$tmp/out.csv" ||
	fail "method/status columns"
# cl_channel column against cos a sin a / (0.167 + sin a), to 1e-5
awk -F, 'NR > 1 { a = $1 * 3.14159265358979 / 180; e = cos(a) * sin(a) / (0.167 + sin(a));
	d = $7 - e; if (d < 0) d = -d; if (d > 1e-5) { print "row " NR ": " $7 " vs " e; exit 1 } }' \
	"$tmp/out.csv" || fail "flat-plate channel lift"
# cl = cl_inf + cl_channel on every row
awk -F, 'NR > 1 { d = $2 - $6 - $7; if (d < 0) d = -d; if (d > 2e-6) exit 1 }' "$tmp/out.csv" ||
	fail "cl is not cl_inf + cl_channel"

# consistent is the default; the method column says so
$tank aero --csv --alpha 0:4:2 >"$tmp/c.csv" || fail "default run"
awk -F, 'NR > 1 && $9 != "consistent" { exit 1 }' "$tmp/c.csv" || fail "default method"

# free air: no channel lift, sigma 1
$tank aero --csv --h-over-c inf --alpha 4:4:1 >"$tmp/f.csv" || fail "free air"
awk -F, 'NR == 2 && ($7 != "0.000000" || $8 != "1.000000") { exit 1 }' "$tmp/f.csv" ||
	fail "free air: $(sed -n 2p "$tmp/f.csv")"

# a coordinate file from the references
if [ -r "$SHARED/references/airfoils/clarky.dat" ]; then
	$tank aero --csv --airfoil "$SHARED/references/airfoils/clarky.dat" --alpha 0:4:4 \
		>"$tmp/k.csv" || fail "clark y"
	awk -F, 'NR == 3 { d = $7 / 0.67635 - 0.1736; if (d < 0) d = -d; if (d > 1e-3) exit 1 }' \
		"$tmp/k.csv" || fail "clark y channel lift: $(cat "$tmp/k.csv")"
fi

# a measured polar: cl_inf from its line (slope 0.1/deg, zero lift at -4 deg,
# Helmbold at AR 4: 3.68465 /rad), profile drag from its cd column
printf 'alpha_deg cl cd\n-6 -0.2 0.010\n0 0.4 0.006\n8 1.2 0.012\n' >"$tmp/p.txt"
$tank aero --csv --polar "$tmp/p.txt" --h-over-c inf --alpha 0:0:1 >"$tmp/p.csv" || fail "polar run"
awk -F, 'NR == 2 { d = $6 - 3.68465 * 4 * 3.14159265358979 / 180; if (d < 0) d = -d;
	if (d > 1e-5) exit 1; e = $3 - $4 - 0.006; if (e < 0) e = -e; if (e > 1e-6) exit 1 }' \
	"$tmp/p.csv" || fail "polar: $(sed -n 2p "$tmp/p.csv")"

# a sweep near the water on Glenn Martin 3 above 15 deg: GSL's quadrature
# ends some of these in round-off (GSL_EROUND).  Every row is printed, exit
# 0: the estimate kept with quad_roundoff where its error estimate is within
# 1e-8, else the exact panel sum with exact_sum (the old code stopped at
# 16.9 deg, exit 1).
if [ -r "$SHARED/references/airfoils/glennmartin3.dat" ]; then
	for h in 0.004 0.002; do
		$tank aero --csv --airfoil "$SHARED/references/airfoils/glennmartin3.dat" \
			--h-over-c $h --alpha 15:20:0.1 >"$tmp/g.csv" 2>"$tmp/e" ||
			fail "glenn martin 3 sweep at h/c $h: exit $?: $(cat "$tmp/e")"
		[ "$(wc -l <"$tmp/g.csv")" -eq 52 ] || fail "glenn martin 3 at h/c $h: rows lost"
		awk -F, 'NR > 1 && NF != 10 { exit 1 }' "$tmp/g.csv" || fail "glenn martin 3 columns"
	done
	$tank aero --csv --airfoil "$SHARED/references/airfoils/glennmartin3.dat" \
		--h-over-c 0.0040551999668446553 --alpha 16.9:16.9:1 >"$tmp/g.csv" ||
		fail "glenn martin 3 at 16.9 deg"
	sed -n 2p "$tmp/g.csv" | grep -q ',out_of_range:quad_roundoff$' ||
		fail "round-off not reported: $(sed -n 2p "$tmp/g.csv")"
fi

# the 2-D section has no induced drag and no ground factor of it: sigma '-',
# never nan (free air) or 0 (near the water)
for h in inf 0.167; do
	$tank aero --csv --aspect-ratio inf --h-over-c $h --alpha 2:2:1 >"$tmp/s.csv" ||
		fail "2-D section at h/c $h"
	awk -F, 'NR == 2 && ($8 != "-" || $4 != "0.000000") { exit 1 }' "$tmp/s.csv" ||
		fail "2-D sigma at h/c $h: $(sed -n 2p "$tmp/s.csv")"
done
$tank aero --aspect-ratio inf --h-over-c 0.167 --alpha 2:2:1 >"$tmp/s.txt" || fail "2-D table"
tail -n 1 "$tmp/s.txt" | awk '$8 != "-" { exit 1 }' || fail "2-D sigma: $(tail -n 1 "$tmp/s.txt")"

# negative incidence near the water: the gap narrows to under half its
# trailing-edge value ahead of it, flagged (C_L -27 at -8 deg was "ok")
$tank aero --csv --h-over-c 0.167 --alpha -8:4:12 >"$tmp/n.csv" || fail "negative incidence"
sed -n 2p "$tmp/n.csv" | grep -q ',out_of_range:converging_gap$' ||
	fail "-8 deg not flagged: $(sed -n 2p "$tmp/n.csv")"
sed -n 3p "$tmp/n.csv" | grep -q ',ok$' || fail "4 deg: $(sed -n 3p "$tmp/n.csv")"

# errors: non-zero exit, a message on stderr, nothing half-written on stdout
expect_fail() {
	if $tank aero "$@" >"$tmp/o" 2>"$tmp/e"; then fail "accepted: $*"; fi
	[ -s "$tmp/e" ] || fail "no message for: $*"
}
expect_fail --method best
expect_fail --alpha 4:0:1
expect_fail --alpha 0:80:1
# (B - A) / STEP up to 100000 is taken, 100001 angles (tank.1): the refusal
# past it said "more than 100000 angles"
expect_fail --alpha 0:1:0.000009
grep -qF -- "--alpha: (B - A) / STEP is above 100000 (at most 100001 angles)" "$tmp/e" ||
	fail "--alpha past 100000 steps: $(cat "$tmp/e")"
expect_fail --alpha 0:40:0.0000001
expect_fail --h-over-c -1
expect_fail --aspect-ratio 0
expect_fail --reynolds x
expect_fail --reynolds 1e-300
expect_fail --aspect-ratio 1e-300
# a built-in name refused is a malformed option value: usage, exit 2 (it
# exited 1, as for a file that cannot be read, which stays 1)
for name in naca44 naca99999; do
	$tank aero --airfoil $name >"$tmp/o" 2>"$tmp/e"; rc=$?
	[ $rc -eq 2 ] || fail "--airfoil $name: exit $rc, want 2: $(cat "$tmp/e")"
	grep -q "'$name' is not a NACA 4-digit code" "$tmp/e" || fail "--airfoil $name said: $(cat "$tmp/e")"
done
$tank aero --airfoil "$tmp/missing.dat" >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 1 ] || fail "--airfoil missing.dat: exit $rc, want 1"
grep -q "missing.dat" "$tmp/e" || fail "missing file not named"
printf 'BAD\n1.0 0.0\n0.5 zz\n0.0 0.0\n' >"$tmp/bad.dat"
expect_fail --airfoil "$tmp/bad.dat"
grep -q "bad.dat:3" "$tmp/e" || fail "bad section line not named: $(cat "$tmp/e")"
[ ! -s "$tmp/o" ] || fail "output written for a bad section"
printf '0 0.4 0.01\n2 abc 0.01\n4 0.8 0.01\n' >"$tmp/badp.txt"
expect_fail --polar "$tmp/badp.txt"
grep -q "badp.txt:2: cl" "$tmp/e" || fail "bad polar line not named: $(cat "$tmp/e")"
# T51's mutants of cmd_aero.c that went through the checks above:
# the defaults of --help (naca4412, AR 4, h/c 0.167, 0:10:1, consistent,
# Re 1e6) are what runs without options, byte for byte, and the table's
# header says them
$tank aero --csv >"$tmp/d.csv" || fail "no options"
$tank aero --csv --airfoil naca4412 --aspect-ratio 4 --h-over-c 0.167 --alpha 0:10:1 \
	--method consistent --reynolds 1e6 >"$tmp/e.csv" || fail "the defaults given"
cmp -s "$tmp/d.csv" "$tmp/e.csv" && [ "$(wc -l <"$tmp/d.csv")" -eq 12 ] || fail "defaults: $(cat "$tmp/d.csv")"
# the header's section and wing: a0 = 2 pi; Helmbold's slope at AR 4,
# 2 pi AR / (2 + sqrt(AR^2 + 4)) = 3.8832; t/c 0.12 (the code's 12); NACA
# 4412's thin-airfoil alpha_L0 and C_m,ac, here by the midpoint rule on
# 200000 steps of theta (Anderson, Fundamentals of Aerodynamics, eqs.
# 4.61, 4.64: -4.1545 deg, -0.10624; twice ex. 4.6's NACA 2412, -2.08
# deg), to the line's 3 and 4 decimals
$tank aero --alpha 4:4:1 >"$tmp/t.txt" || fail "table"
sed -n 1p "$tmp/t.txt" | grep -qx '# NACA 4412, AR 4, h/c 0.167 (trailing edge), Re 1e+06, method consistent' ||
	fail "table header: $(sed -n 1p "$tmp/t.txt")"
sed -n 2p "$tmp/t.txt" | awk '{ gsub(/,/, ""); a = 3.14159265358979; m = 0.04; p = 0.4; n = 200000
	for (i = 0; i < n; i++) { t = (i + 0.5) * a / n; x = (1 - cos(t)) / 2
	    d = x < p ? 2 * m / (p * p) * (p - x) : 2 * m / ((1 - p) * (1 - p)) * (p - x)
	    s0 += d * (cos(t) - 1); s1 += d * cos(t); s2 += d * cos(2 * t) }
	al0 = -s0 / n * 180 / a; cm = a / 4 * 2 / n * (s2 - s1); d1 = $3 - al0; d2 = $13 - cm
	exit !(d1 * d1 <= 0.00051 * 0.00051 && d2 * d2 <= 0.000051 * 0.000051 &&
	    $6 == sprintf("%.4f", 2 * a) && $10 == sprintf("%.4f", 2 * a * 4 / (2 + sqrt(20))) && $15 == "0.1200") }' ||
	fail "table section line: $(sed -n 2p "$tmp/t.txt")"
# F(AR) of that line is the consistent method's side-edge factor: on the
# flat plate (no camber, so the two methods' gaps agree) cl_channel is
# F(AR) times amiri2014's, which is cos a sin a / (h + sin a) (above)
$tank aero --airfoil flat --alpha 4:4:1 >"$tmp/f.txt" || fail "flat table"
f=$(sed -n 2p "$tmp/f.txt" | sed 's/.*F(AR) //')
$tank aero --csv --airfoil flat --alpha 4:4:1 | awk -F, -v f="$f" 'NR == 2 {
	a = 4 * 3.14159265358979 / 180; e = f * cos(a) * sin(a) / (0.167 + sin(a)); d = $7 - e
	exit !(d < 1e-4 && d > -1e-4) }' || fail "F(AR) $f against the channel lift"
# the table row has the CSV's numbers (to the table's decimals)
$tank aero --csv --alpha 4:4:1 | sed -n 2p | awk -F, -v t="$(sed -n 4p "$tmp/t.txt")" '{
	split(t, r, " "); for (i = 2; i <= 7; i++) { d = $i - r[i]; if (d > 5e-4 || d < -5e-4) exit 1 }
	d = $8 - r[8]; exit !(r[1] == "4.000" && d < 5e-5 && d > -5e-5) }' ||
	fail "table row: $(sed -n 4p "$tmp/t.txt")"
# A:B:STEP takes B when the steps reach it but for rounding: 0:0.3:0.1,
# 0.3 / 0.1 = 2.9999999999999996 in doubles, is 4 angles
[ "$($tank aero --csv --alpha 0:0.3:0.1 | sed 1d | cut -d, -f1 | tr '\n' ' ')" = "0 0.1 0.2 0.3 " ] ||
	fail "--alpha 0:0.3:0.1: $($tank aero --csv --alpha 0:0.3:0.1)"
# --reynolds reaches the profile drag: the 2-D flat plate in free air at
# Re 1e4 is all laminar skin friction on both sides, 2 x 1.328 / sqrt(Re)
# = 0.02656 (Blasius; Schlichting, Boundary-Layer Theory), no form drag
$tank aero --csv --airfoil flat --aspect-ratio inf --h-over-c inf --alpha 0:0:1 --reynolds 1e4 |
	sed -n 2p | grep -q '^0,0\.000000,0\.026560,0\.000000,' || fail "Re 1e4 flat plate"
# h/c is positive (usage): 0 is refused, exit 2
$tank aero --h-over-c 0 >"$tmp/o" 2>"$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--h-over-c: '0' is not a positive number" "$tmp/e" || fail "--h-over-c 0: exit $rc: $(cat "$tmp/e")"
# the ranges' ends of --help are taken, just past them refused (exit 2):
# --aspect-ratio up to 1e4, --reynolds up to 1e10, (B - A) / STEP up to
# 100000 (STEP 2^-14 and B 100000 of it, both exact in binary: 100001 angles)
for ok in "--aspect-ratio 1e4" "--reynolds 1e10" "--reynolds 1e2"; do
	# shellcheck disable=SC2086
	$tank aero --csv --alpha 0:0:1 $ok >/dev/null 2>"$tmp/e" || fail "$ok refused: $(cat "$tmp/e")"
done
for bad in "--aspect-ratio 1.0001e4" "--reynolds 1.0001e10" "--reynolds 99.99"; do
	# shellcheck disable=SC2086
	$tank aero --csv --alpha 0:0:1 $bad >"$tmp/o" 2>"$tmp/e"; rc=$?
	[ $rc -eq 2 ] && [ -s "$tmp/e" ] || fail "$bad: exit $rc"
done
# (the flat plate in free air: the limit is the range's, whatever the
# wing, and the default wing's 100001 angles took 10 s of make test)
[ "$($tank aero --csv --airfoil flat --h-over-c inf --alpha 0:6.103515625:0.00006103515625 | wc -l)" -eq 100002 ] ||
	fail "--alpha 0:6.103515625:0.00006103515625: not 100001 angles"
# the gap closes where the wing meets the water: the flat plate with its
# trailing edge 0.05 c up has its leading edge 0.05 - sin 5 deg = -0.037 c,
# under the water, at -5 deg, and 0.05 + sin 5 deg up at +5 deg
$tank aero --csv --airfoil flat --h-over-c 0.05 --alpha -5:5:10 >"$tmp/g.csv" || fail "flat plate at h/c 0.05"
sed -n 2p "$tmp/g.csv" | grep -q ',out_of_range:gap_closed$' || fail "-5 deg: $(sed -n 2p "$tmp/g.csv")"
sed -n 3p "$tmp/g.csv" | grep -q ',ok$' || fail "+5 deg: $(sed -n 3p "$tmp/g.csv")"
# exact_sum is the row's own: a row whose quadrature did answer, after one
# that fell back to the panel sum, says nothing of it (at h/c 0.002 on
# Glenn Martin 3 the quadrature fails at some angles only: a sweep of
# exact_sum rows from the first on was a flag left set)
if [ -r "$SHARED/references/airfoils/glennmartin3.dat" ]; then
	$tank aero --csv --airfoil "$SHARED/references/airfoils/glennmartin3.dat" \
		--h-over-c 0.002 --alpha 15:20:0.1 2>/dev/null | awk -F, '
		$10 ~ /:exact_sum$/ { seen = 1; next } seen && NR > 1 { after = 1 }
		END { exit !(seen && after) }' || fail "exact_sum of one row carried on to the next"
fi
# free air, no camber: cl is Helmbold's slope times alpha alone,
# 2 pi AR / (2 + sqrt(AR^2 + 4)) x 40 deg = 2.711015 at AR 4, to the CSV's
# 6 decimals (the degrees of alpha in full: pi to 5 figures is 6e-6 off)
$tank aero --csv --airfoil flat --h-over-c inf --alpha 40:40:1 | awk -F, 'NR == 2 {
	a = 3.14159265358979; e = 2 * a * 4 / (2 + sqrt(20)) * 40 * a / 180; d = $2 - e
	exit !(d < 1e-6 && d > -1e-6 && $2 == $6) }' || fail "flat plate at 40 deg in free air"
# a write that fails is said, exit 1 (a full disk under a script's > file)
if [ -w /dev/full ]; then
	$tank aero --csv >/dev/full 2>"$tmp/e"; rc=$?
	[ $rc -eq 1 ] && grep -q 'tank aero: write error' "$tmp/e" || fail "/dev/full: exit $rc: $(cat "$tmp/e")"
fi
echo "t_aero: ok"
