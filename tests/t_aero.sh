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
echo "t_aero: ok"
