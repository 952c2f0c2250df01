#!/bin/sh
# t_predict_roots.sh - `tank predict --roots` end to end: one row per root
# of the planing pitch balance (table and CSV), the layout with an unstable
# root and a fold (main wing at x_m -1.3 m), a speed without a root, the
# option with --scale, --speed/--speeds/--fn, --vehicle and --vary, and
# usage errors refused with a message and exit 2.
set -u
: "${BIN:=bin}"
tank="${TANK_VALGRIND:-} $BIN/tank"
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

hdr='fn_vol,speed_mps,root,trim_deg,stable,lambda,hydro_load_n,aero_lift_n,aero_drag_n,friction_n,spray_n,r_hydro_n,r_total_n,r_over_w,stiffness_nm_per_rad,status,range_note'

$tank predict --help | grep -q -- '--roots' || fail "--help does not name --roots"

# x_m -1.3 at Fn_vol 8, 8.5, 9: two roots (stable below, unstable above),
# two again, then none: a header and 2 + 2 + 1 rows, the vary key first
$tank predict --roots --csv --fn 8:9:0.5 --vary wing.main.x_m=-1.3 >"$tmp/a.csv" ||
	fail "--roots --csv exited $?"
[ "$(head -n 1 "$tmp/a.csv")" = "wing.main.x_m,$hdr" ] || fail "header: $(head -n 1 "$tmp/a.csv")"
[ "$(wc -l <"$tmp/a.csv")" -eq 6 ] || fail "rows: $(cat "$tmp/a.csv")"
# the columns by name: root, stable, the stiffness's sign, status
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	{ fn = $c["fn_vol"]; r = $c["root"]; s = $c["stable"]; k = $c["stiffness_nm_per_rad"] }
	fn == 8 && r == 1 { ok += (s == 1 && k < 0 && $c["trim_deg"] < 2) }
	fn == 8 && r == 2 { ok += (s == 0 && k > 0 && $c["trim_deg"] > 4 && $c["hydro_load_n"] > 0) }
	fn == 8.5 && r == 1 { ok += (s == 1 && k < 0) }
	fn == 8.5 && r == 2 { ok += (s == 0 && k > 0) }
	fn == 9 { ok += (r == 0 && $c["status"] == "no_equilibrium" && $c["trim_deg"] == "nan") }
	END { exit ok != 5 }' "$tmp/a.csv" || fail "rows: $(cat "$tmp/a.csv")"
grep -q 'no trim in 0.2 .. 20 deg balances pitch' "$tmp/a.csv" || fail "no-root note"

# the table: a line per root, one for the speed without, and the fold
$tank predict --roots --fn 8:9:0.5 --vary wing.main.x_m=-1.3 >"$tmp/a.txt" || fail "--roots table"
[ "$(grep -Ec ' [0-9.]+ stable +[0-9.]+ ' "$tmp/a.txt")" -eq 2 ] || fail "stable lines: $(cat "$tmp/a.txt")"
[ "$(grep -Ec ' [0-9.]+ unstable +[0-9.]+ ' "$tmp/a.txt")" -eq 2 ] || fail "unstable lines: $(cat "$tmp/a.txt")"
grep -Eq '^-1\.3 +9\.000 +[0-9.]+ +- +no root: no trim in 0\.2 \.\. 20 deg balances pitch$' "$tmp/a.txt" ||
	fail "no-root line: $(cat "$tmp/a.txt")"
grep -Eq '^wing\.main\.x_m=-1\.3:   Fn_vol 8\.500 -> 9\.000: no water-borne stable root any more .*a fold, the craft jumps$' "$tmp/a.txt" ||
	fail "fold line: $(cat "$tmp/a.txt")"

# --speed in m/s and --vehicle: the default vehicle's one root at 30 m/s
vehicle=${TOP:-.}/model/vehicles/aamv.ini
$tank predict --roots --csv --vehicle "$vehicle" --speed 30 >"$tmp/b.csv" || fail "--speed"
[ "$(wc -l <"$tmp/b.csv")" -eq 2 ] || fail "--speed rows: $(cat "$tmp/b.csv")"
sed -n 2p "$tmp/b.csv" | grep -q '^[0-9.]*,30.0000,1,[0-9.]*,1,' || fail "--speed row: $(cat "$tmp/b.csv")"
# --speeds: a row or more per speed
$tank predict --roots --csv --speeds 20:30:5 >"$tmp/c.csv" || fail "--speeds"
[ "$(cut -d, -f2 "$tmp/c.csv" | sed 1d | sort -u | wc -l)" -eq 3 ] || fail "--speeds: $(cat "$tmp/c.csv")"

# model scale, Fn_vol 8.545: the unstable root on the water just below the
# airborne one (the hull leaves the water between them)
$tank predict --roots --csv --scale model --fn 8.545:8.545:1 >"$tmp/m.csv" || fail "--scale model"
[ "$(wc -l <"$tmp/m.csv")" -eq 3 ] || fail "model rows: $(cat "$tmp/m.csv")"
sed -n 2p "$tmp/m.csv" | grep -q ',1,[0-9.]*,0,.*,out_of_range,' || fail "model root 1: $(cat "$tmp/m.csv")"
sed -n 3p "$tmp/m.csv" | grep -q ',2,[0-9.]*,1,0,0,.*,airborne,' || fail "model root 2: $(cat "$tmp/m.csv")"

# the forces of a root, as a point has them: at model scale Fn_vol 3 and 6
# the one root is the table's trim (to 2 trim tolerances, 2e-5 rad of a
# trim >= 1.4 deg, test_planing_is_lowest_stable_root), so friction, spray,
# R_hyd and R_tot agree with the point's CSV to 1e-3 of each; the roots'
# table gives them as the point's table does, 4 decimals at model scale
# (17.6 N) and 1 at full scale (64.7 kN), and to the CSV's value within
# the two roundings (0.5e-4 each: %.6g keeps 4 decimals below 100 N).
# Before, --roots had no friction, spray or R_hyd, and the table no force.
$tank predict --roots --csv --scale model --fn 3:6:3 >"$tmp/f.csv" || fail "--roots forces csv"
$tank predict --csv --scale model --fn 3:6:3 >"$tmp/p.csv" || fail "point forces csv"
$tank predict --roots --scale model --fn 3:6:3 >"$tmp/f.txt" || fail "--roots forces table"
awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) c[FILENAME, $i] = i; next }
	function v(k) { return $c[FILENAME, k] + 0 }
	function near(a, b) { return a - b <= 1e-3 * b && b - a <= 1e-3 * b }
	FILENAME == ARGV[1] { f[v("fn_vol")] = v("friction_n"); s[v("fn_vol")] = v("spray_n")
	    h[v("fn_vol")] = v("r_hydro_n"); t[v("fn_vol")] = v("r_total_n"); next }
	{ fn = v("fn_vol"); ok += (f[fn] > 0 && s[fn] > 0 && near(f[fn], v("friction_n")) &&
	    near(s[fn], v("spray_n")) && near(h[fn], v("r_hydro_n")) && near(t[fn], v("r_total_n"))) }
	END { exit ok != 2 }' "$tmp/p.csv" "$tmp/f.csv" || fail "root forces: $(cat "$tmp/f.csv" "$tmp/p.csv")"
head -n 1 "$tmp/f.txt" | grep -q 'water % Delta_h N  L_aero N D_aero N    R_f N  D_ws N  R_hyd N  R_tot N    R/W dM/dtau' ||
	fail "roots table header: $(head -n 1 "$tmp/f.txt")"
awk -F, 'NR == FNR { if (FNR > 1) for (i = 7; i <= 13; i++) x[FNR - 1, i] = $i; next }
	FNR > 1 { for (i = 8; i <= 14; i++) {
		d = $i - x[FNR - 1, i - 1]
		ok += ($i ~ /^[0-9]+\.[0-9][0-9][0-9][0-9]$/ && d <= 1.0001e-4 && -d <= 1.0001e-4) } }
	END { exit ok != 14 }' "$tmp/f.csv" FS=' ' "$tmp/f.txt" || fail "roots table forces: $(cat "$tmp/f.txt" "$tmp/f.csv")"
$tank predict --roots --fn 3:3:1 | sed -n 2p |
	grep -Eq '^ 3\.000 +[0-9.]+ +1 +[0-9.]+ stable +[0-9.]+ +[0-9.]+( +[0-9]+\.[0-9]){7} +0\.[0-9]{4} ' ||
	fail "full-scale roots table: $($tank predict --roots --fn 3:3:1)"

# at or below Fn_vol 2 the roots come with the note that predict does not use them
$tank predict --roots --csv --fn 1.5:1.5:1 | sed -n 2p | grep -q 'below planing (Fn_vol <= 2)' ||
	fail "below-planing note"

# a speed whose roots cannot be found gets a row saying why and the sweep
# goes on, as the table's not_converged rows do (exit 0 both): with
# --max-iter 3 Brent leaves a root's bracket open at Fn_vol 5 only; before,
# --roots stopped at such a speed (exit 1) or, not converged, took the
# status 4 for four roots and printed stale rows
$tank predict --roots --csv --fn 3:6:1 --max-iter 3 >"$tmp/n.csv" 2>"$tmp/err" ||
	fail "--roots --max-iter 3 exited $?: $(cat "$tmp/err")"
$tank predict --csv --fn 3:6:1 --max-iter 3 >/dev/null || fail "table --max-iter 3 exited $?"
[ "$(wc -l <"$tmp/n.csv")" -eq 5 ] || fail "--max-iter 3 rows: $(cat "$tmp/n.csv")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	$c["fn_vol"] == 5 { ok += ($c["root"] == 0 && $c["trim_deg"] == "nan" &&
	    $c["status"] == "not_converged" && $c["range_note"] ~ /max_iter 3 used/) }
	$c["fn_vol"] != 5 { ok += ($c["root"] == 1 && $c["stable"] == 1) }
	END { exit ok != 4 }' "$tmp/n.csv" || fail "--max-iter 3 rows: $(cat "$tmp/n.csv")"
$tank predict --roots --fn 3:6:1 --max-iter 3 >"$tmp/n.txt" || fail "--roots table --max-iter 3"
grep -Eq '^ 5\.000 +21\.360 +- +not_converged: trim not converged: max_iter 3 used' "$tmp/n.txt" ||
	fail "not-converged line: $(cat "$tmp/n.txt")"
grep -Eq '^ 6\.000 .* stable ' "$tmp/n.txt" || fail "no row after the failed speed: $(cat "$tmp/n.txt")"
# the table at max_iter 1: every point not_converged, exit 0; --roots the same
$tank predict --csv --fn 3:5:1 --max-iter 1 | grep -c ',not_converged,' | grep -qx 3 ||
	fail "table --max-iter 1"
$tank predict --roots --csv --fn 3:5:1 --max-iter 1 | grep -c ',0,nan,,.*,not_converged,' |
	grep -qx 3 || fail "--roots --max-iter 1"
# the take-off line when a point of its search did not converge: that
# point may be airborne, so take-off is not found there (exit 0, as the
# table); before, "no take-off up to Fn_vol 20" (the default vehicle takes
# off at Fn_vol 8.836 with the default max_iter)
$tank predict --fn 9:9:1 --max-iter 2 >"$tmp/t.txt" || fail "take-off --max-iter 2 exited $?"
grep -q 'no take-off' "$tmp/t.txt" && fail "take-off --max-iter 2: $(cat "$tmp/t.txt")"
grep -Eq '^take-off not found: trim not converged at [0-9.]+ m/s \(Fn_vol [0-9.]+\), max_iter 2 used$' \
	"$tmp/t.txt" || fail "take-off --max-iter 2: $(cat "$tmp/t.txt")"
$tank predict --fn 9:9:1 | grep -q '^take-off at 37\.748 m/s (Fn_vol 8\.836)' ||
	fail "take-off at the default max_iter"
$tank predict --max-iter 0 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "--max-iter 0 exit"
grep -q -- "--max-iter: '0'" "$tmp/err" || fail "--max-iter 0 message: $(cat "$tmp/err")"

# errors: a speed at rest (usage, 2), a bad vehicle file (1), a stray argument (2)
$tank predict --roots --speed 0 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "--roots --speed 0 exit"
grep -q -- '--roots: speed 0 is at rest' "$tmp/err" || fail "speed 0 message: $(cat "$tmp/err")"
$tank predict --roots --fn 0:2:1 >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] || fail "--roots --fn 0 exit"
grep -q -- '--roots: Fn_vol 0 is at rest' "$tmp/err" || fail "Fn 0 message: $(cat "$tmp/err")"
[ -s "$tmp/out" ] && fail "output before the usage error: $(cat "$tmp/out")"
printf '[hull]\nlength_m = 11\nbeam_m = 2,4\n' >"$tmp/bad.ini"
$tank predict --roots --vehicle "$tmp/bad.ini" --speed 10 >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "bad vehicle exit"
grep -q "bad.ini:3: hull.beam_m" "$tmp/err" || fail "bad vehicle message: $(cat "$tmp/err")"
$tank predict --roots 8 >/dev/null 2>&1; [ $? -eq 2 ] || fail "stray argument"
$tank predict --roots --vary wing.main.x_m= --speed 30 >/dev/null 2>&1
[ $? -ne 0 ] || fail "--roots --vary with an empty value"

# the roots table's water % is the share of aamv.ini's weight (6600 kg x
# 9.81 m/s^2) that the CSV's hydro_load_n is: 56040.8 N of 64746 N at
# Fn_vol 3, 86.6 %, to the table's 0.05 and the CSV's 5e-6
$tank predict --roots --csv --fn 3:6:3 | awk -F, 'NR > 1 { print 100 * $7 / (6600 * 9.81) }' >"$tmp/w.csv"
$tank predict --roots --fn 3:6:3 | awk 'NR > 1 { print $7 }' >"$tmp/w.txt"
paste "$tmp/w.csv" "$tmp/w.txt" | awk '{ d = $1 - $2; n++; if (d * d > 0.0501 * 0.0501) exit 1 } END { exit n != 2 }' ||
	fail "water %: $(paste "$tmp/w.csv" "$tmp/w.txt")"
# families in the table are set apart by one blank line, none after the last
$tank predict --roots --fn 3:3:1 --vary hull.mass_kg=6600,7000 >"$tmp/fam.txt" || fail "family table"
[ "$(grep -c '^$' "$tmp/fam.txt")" -eq 1 ] && [ -n "$(tail -n 1 "$tmp/fam.txt")" ] ||
	fail "family blank lines: $(cat -A "$tmp/fam.txt")"
# the default vehicle at full scale: at Fn_vol 8.85 the stable root left is
# airborne (root 2), so the water-borne one of 8.8 is gone, said once; an
# unstable root stays on the water, so no fold.  The line has 8.8's
# water-borne stable root's trim, water share and R/W, as its row gives them
$tank predict --roots --fn 8.8:8.9:0.05 >"$tmp/gone.txt" || fail "--roots 8.8:8.9"
[ "$(grep -c 'no water-borne stable root any more' "$tmp/gone.txt")" -eq 1 ] ||
	fail "water-borne root gone: $(cat "$tmp/gone.txt")"
grep 'no water-borne stable root any more' "$tmp/gone.txt" | grep -q '^  Fn_vol 8\.800 -> 8\.850: ' ||
	fail "water-borne root gone at: $(cat "$tmp/gone.txt")"
grep -q 'a fold' "$tmp/gone.txt" && fail "a fold with an unstable root on the water: $(cat "$tmp/gone.txt")"
row=$(awk '$1 == "8.800" && $3 == 1 && $5 == "stable" { print $4, $7, $15 }' "$tmp/gone.txt")
grep 'no water-borne stable root any more' "$tmp/gone.txt" |
	sed 's/.*(last: trim \([0-9.]*\) deg, \([0-9.]*\) % of the weight on the water, R\/W \([0-9.]*\)).*/\1 \2 \3/' |
	grep -qx "$row" || fail "last water-borne root $row: $(cat "$tmp/gone.txt")"
echo "t_predict_roots: ok"
