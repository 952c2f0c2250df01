#!/bin/sh
# t_calib_fit_zero.sh - `tank calib fit` prints no "-0": a figure that is
# zero computed from opposite signs is -0.0, which %g printed as "-0".
#
#  - inputs -1, -0.5, 0, 0.5, 1 V (mean exactly 0): cov(offset, slope) =
#    -s^2 * mean(x) / Sxx (Montgomery & Runger, Applied Statistics and
#    Probability for Engineers, ch. 11, the covariance of the least-squares
#    intercept and slope) is exactly 0; it printed "-0" in the text and the
#    --csv output;
#  - applied loads written "-0.0" and "-0.000" (a lab's zero load): the
#    valid range printed "valid -0..10 N".
# The figures must be 0 (exact, no tolerance: a zero) and no figure of
# either output may read -0.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib_fit_zero.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1

head='# instrument = t
# quantity = drag
# unit = N
# input = volts
applied,input,direction'
printf '%s\n-10.1,-1,up\n-5.0,-0.5,up\n0.05,0,up\n5.02,0.5,up\n9.98,1,up\n' "$head" >"$tmp/sym.csv"
printf '%s\n-0.0,0,up\n5,0.5,up\n10,1,up\n5,0.5,down\n-0.000,0,down\n' "$head" >"$tmp/org.csv"

# minus0 FILE: true when a figure of the output is a negative zero (-0, -0.0, -0e+00 ...)
minus0() {
	grep -En '(^|[ ,=(])-0(\.0*)?([eE][-+]?[0-9]+)?($|[ ,;)]|\.\.)' "$1"
}

for p in sym org; do
	$tank calib fit "$tmp/$p.csv" --instrument t --out "$tmp/$p.cal" >"$tmp/$p.txt" 2>"$tmp/err" ||
		fail "$p: fit: $(cat "$tmp/err")"
	$tank calib fit "$tmp/$p.csv" --instrument t --out "$tmp/$p.cal" --force --csv \
	    >"$tmp/$p.csvout" 2>"$tmp/err" || fail "$p: fit --csv: $(cat "$tmp/err")"
	minus0 "$tmp/$p.txt" && fail "$p: a -0 in the text: $(cat "$tmp/$p.txt")"
	minus0 "$tmp/$p.csvout" && fail "$p: a -0 in --csv: $(cat "$tmp/$p.csvout")"
done
grep -q 'cov(offset,slope) 0$' "$tmp/sym.txt" || fail "centred inputs: cov not 0: $(cat "$tmp/sym.txt")"
[ "$(sed -n 2p "$tmp/sym.csvout" | cut -d, -f5)" = 0 ] ||
	fail "centred inputs: --csv cov not 0: $(cat "$tmp/sym.csvout")"
grep -q 'valid 0\.\.10 N' "$tmp/org.txt" || fail "zero load: range not 0..10: $(cat "$tmp/org.txt")"
# the rest of the fit printed as before: the slope of the centred points,
# Sxy/Sxx = 25.09/2.5 = 10.036 N/V by hand
grep -q 'slope 10.036 N/V' "$tmp/sym.txt" || fail "centred inputs: slope: $(cat "$tmp/sym.txt")"
echo "ok t_calib_fit_zero"
