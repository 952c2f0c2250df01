#!/bin/sh
# t_predict.sh - `tank predict` end to end: the CSV columns of the issue,
# the speed options, --vary families, model scale, the default vehicle file
# found without ../shared, and errors that name file, line and key with a
# non-zero exit.
set -u
: "${BIN:=bin}"
tank="${TANK_VALGRIND:-} $BIN/tank"
TANK_VALGRIND_PREFIX=${TANK_VALGRIND:-}
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cols='fn_vol,speed_mps,phase,trim_deg,lambda,hydro_load_n,aero_lift_n,aero_drag_n,friction_n,spray_n,r_hydro_n,r_total_n,r_over_w,status'

# CSV header and one row per point (Fn 0.5 .. 4 step 0.5: 8 points)
$tank predict --csv --fn 0.5:4:0.5 >"$tmp/a.csv" || fail "predict --csv exited $?"
head -n 1 "$tmp/a.csv" | grep -q "^$cols" || fail "header: $(head -n 1 "$tmp/a.csv")"
[ "$(wc -l <"$tmp/a.csv")" -eq 9 ] || fail "rows: $(wc -l <"$tmp/a.csv")"
grep -q ',displacement,' "$tmp/a.csv" || fail "no displacement row"
grep -q ',pre-planing,' "$tmp/a.csv" || fail "no pre-planing row"
grep -q ',planing,' "$tmp/a.csv" || fail "no planing row"
grep -qi 'nan' "$tmp/a.csv" && fail "NaN in a row without a status saying why"

# --speed (repeatable) and --speeds in m/s
$tank predict --csv --speed 14 --speed 20 >"$tmp/b.csv" || fail "--speed"
[ "$(wc -l <"$tmp/b.csv")" -eq 3 ] || fail "--speed rows"
sed -n 2p "$tmp/b.csv" | cut -d, -f2 | grep -q '^14.0000$' || fail "speed column"
$tank predict --csv --speeds 2:10:2 >"$tmp/c.csv" || fail "--speeds"
[ "$(wc -l <"$tmp/c.csv")" -eq 6 ] || fail "--speeds rows"

# model scale: the same Fn, a 1.8 kg model
$tank predict --csv --scale model --fn 3:3:1 >"$tmp/m.csv" || fail "--scale model"
v=$(sed -n 2p "$tmp/m.csv" | cut -d, -f2)
awk -v v="$v" 'BEGIN { exit !(v > 3.2 && v < 3.4) }' || fail "model speed at Fn 3: $v"

# --vary adds the key as a first column, one family per value
$tank predict --csv --fn 3:4:1 --vary hull.deadrise_deg=10,20,30 >"$tmp/v.csv" || fail "--vary"
head -n 1 "$tmp/v.csv" | grep -q "^hull.deadrise_deg,$cols" || fail "vary header"
[ "$(wc -l <"$tmp/v.csv")" -eq 7 ] || fail "vary rows"
[ "$(cut -d, -f1 "$tmp/v.csv" | sort -u | wc -l)" -eq 4 ] || fail "vary values"
# the readable table ends each family with its take-off line, the value first
$tank predict --fn 3:4:1 --vary hull.mass_kg=4500,6600 >"$tmp/v.txt" || fail "--vary table"
grep -Eq '^hull.mass_kg=4500: (take-off at [0-9.]+ m/s|no take-off)' "$tmp/v.txt" || fail "vary take-off line"
grep -Eq '^hull.mass_kg=6600: (take-off at [0-9.]+ m/s|no take-off)' "$tmp/v.txt" || fail "vary take-off line"
# and under it the water-borne point just below take-off
grep -Eq '^hull.mass_kg=6600:   just below, on the water: trim [0-9.]+ deg, [0-9.]+ % of the weight on the water, R/W [0-9.]+$' "$tmp/v.txt" ||
    fail "vary water-borne line: $(cat "$tmp/v.txt")"
# a key longer than the first column's 12 characters widens it: heading and
# values line up (hull.deadrise_deg, 17, had pushed the heading 5 out), in
# the points table and in --roots; the Fn_vol column starts at the same place
for extra in "" --roots; do
    $tank predict $extra --fn 3:3:1 --vary hull.deadrise_deg=10,20 >"$tmp/w.txt" || fail "wide vary $extra"
    hpos=$(head -n 1 "$tmp/w.txt" | awk '{print index($0, "Fn_vol")}')
    for v in 10 20; do
        vpos=$(grep "^$v " "$tmp/w.txt" | head -n 1 | awk '{print index($0, "3.000") + 5 - 6}')
        [ "$hpos" = 19 ] && [ "$vpos" = "$hpos" ] ||
            fail "wide vary column $extra: heading Fn_vol at $hpos, value $v's at $vpos: $(cat "$tmp/w.txt")"
    done
done
# a value longer than the key (and 12) widens the column too: with
# hull.mass_kg=6600.0000000001 (15 characters; 0e7c4ba sized the column by
# the key's 12 alone) both values' Fn_vol lines up with the heading's, in
# the points table and in --roots
for extra in "" --roots; do
    $tank predict $extra --fn 3:3:1 --vary hull.mass_kg=6600.0000000001,6600 >"$tmp/w.txt" ||
        fail "long vary value $extra"
    hpos=$(head -n 1 "$tmp/w.txt" | awk '{print index($0, "Fn_vol")}')
    for v in 6600.0000000001 6600; do
        vpos=$(grep "^$v " "$tmp/w.txt" | head -n 1 | awk '{print index($0, "3.000") + 5 - 6}')
        [ "$hpos" = 17 ] && [ "$vpos" = "$hpos" ] ||
            fail "long vary value $extra: heading Fn_vol at $hpos, value $v's at $vpos: $(cat "$tmp/w.txt")"
    done
done
# the longest value counts wherever it stands (here last), and below 12
# characters the column is README's 12 (hull.lcg_m, 10: Fn_vol at 14), in
# the points table and in --roots
for extra in "" --roots; do
    for c in "hull.mass_kg=6600,6600.0000000001 17" "hull.lcg_m=3.6,3.8 14"; do
        kv=${c% *} want=${c##* }
        $tank predict $extra --fn 3:3:1 --vary "$kv" >"$tmp/w.txt" || fail "vary $kv $extra"
        hpos=$(head -n 1 "$tmp/w.txt" | awk '{print index($0, "Fn_vol")}')
        for v in $(echo "${kv#*=}" | tr , ' '); do
            vpos=$(grep "^$v " "$tmp/w.txt" | head -n 1 | awk '{print index($0, "3.000") + 5 - 6}')
            [ "$hpos" = "$want" ] && [ "$vpos" = "$hpos" ] ||
                fail "vary $kv $extra: heading Fn_vol at $hpos (want $want), value $v's at $vpos: $(cat "$tmp/w.txt")"
        done
    done
done
# at model scale the default vehicle's branch ends in a gap before take-off
$tank predict --scale model --fn 8:8:1 >"$tmp/m.txt" || fail "model take-off"
grep -Eq '^  last on the water: trim [0-9.]+ deg, [0-9.]+ % of the weight on the water, R/W [0-9.]+ at Fn_vol [0-9.]+; beyond it no trim balances pitch$' "$tmp/m.txt" ||
    fail "model branch end: $(tail -2 "$tmp/m.txt")"
# airborne rows and the take-off line keep the wings' range note (the main
# wing trims the default vehicle at 18.0 deg, past its -10..15 deg), after
# the lift in weights (their trim balances pitch, not heave)
grep -Eq '^take-off at [0-9.]+ m/s .*\(air drag only\): lift [01]\.[0-9][0-9] W( \(heave not balanced: \+0\.[0-9]{3} W\))?; aero: main alpha 18\.0 deg$' "$tmp/m.txt" ||
    fail "take-off range note: $(grep take-off "$tmp/m.txt")"
$tank predict --fn 8.9:9:0.05 --csv >"$tmp/air.csv" || fail "airborne csv"
[ "$(grep -c ',[0-9.]*,airborne,[0-9]*,lift 1\.0[0-9] W (heave not balanced: +0\.[0-9]\{3\} W); aero: main alpha 18\.0 deg$' "$tmp/air.csv")" -eq 3 ] ||
    fail "airborne range_note: $(cat "$tmp/air.csv")"

# readable table by default, with the take-off line
$tank predict --fn 2:3:0.5 >"$tmp/t.txt" || fail "table"
grep -q 'Fn_vol' "$tmp/t.txt" || fail "table header"
grep -Eq 'take-off|no take-off' "$tmp/t.txt" || fail "take-off line"

# the default vehicle is found from elsewhere (next to the binary), no ../shared
# (only where the binary sits in the source tree's bin/, not in build/sanitize/bin)
absbin=$(cd "$BIN" && pwd)
if [ -f "$absbin/../model/vehicles/aamv.ini" ]; then
	(cd "$tmp" && $TANK_VALGRIND_PREFIX "$absbin/tank" predict --csv --speed 14 >/dev/null) ||
		fail "default vehicle from another cwd"
fi
mkdir "$tmp/veh" && cp "$TOP/model/vehicles/aamv.ini" "$tmp/veh/" &&
	sed -i 's/^mass_kg = 6600.*/mass_kg = 5000/' "$tmp/veh/aamv.ini"
TOWTANK_VEHICLES="$tmp/veh" $tank predict --csv --speed 14 >"$tmp/e.csv" || fail "TOWTANK_VEHICLES"
# against the default vehicle at the same one speed (b.csv, two speeds,
# differed from it whatever vehicle was read: the check could not fail)
$tank predict --csv --speed 14 >"$tmp/b14.csv" || fail "--speed 14"
cmp -s "$tmp/e.csv" "$tmp/b14.csv" && fail "TOWTANK_VEHICLES ignored"

# at rest: --speed -0 is the speed 0 (x < 0 does not refuse it), printed
# as 0, not as -0.0000 in the speed and Fn_vol columns of CSV and table
$tank predict --csv --speed -0 >"$tmp/z.csv" || fail "--speed -0"
sed -n 2p "$tmp/z.csv" | grep -q '^0\.0000,0\.0000,displacement,' || fail "--speed -0: $(sed -n 2p "$tmp/z.csv")"
$tank predict --speed=-0 --fn 0:0:1 >"$tmp/z.txt" || fail "--speed=-0 table"
grep -q -- '-0\.000' "$tmp/z.txt" && fail "--speed=-0 table: $(sed -n 2p "$tmp/z.txt")"
[ "$(grep -c '^ 0\.000   0\.000 displacement' "$tmp/z.txt")" -eq 2 ] || fail "at-rest rows: $(cat "$tmp/z.txt")"

# an out-of-range point says which wing left which range: the default main
# wing (trailing edge 0.3 m above the keel) is under the water at Fn_vol 2
$tank predict --fn 2:2:1 --csv >"$tmp/n.csv" || fail "predict at Fn_vol 2"
tail -1 "$tmp/n.csv" | grep -q '^.*,out_of_range,[0-9]*,"aero: main in the water (TE 0\.[0-9][0-9] m below)' ||
	fail "range note: $(tail -1 "$tmp/n.csv")"

# bad vehicle file: file, line and key, exit 1
printf '[hull]\nlength_m = 11\nbeam_m = 2,4\n' >"$tmp/bad.ini"
$tank predict --vehicle "$tmp/bad.ini" --speed 10 >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "bad file exit"
grep -q "bad.ini:3: hull.beam_m" "$tmp/err" || fail "bad file message: $(cat "$tmp/err")"
$tank predict --vehicle "$tmp/none.ini" --speed 10 >/dev/null 2>&1 && fail "missing file accepted"
# usage errors exit 2
$tank predict --scale half >/dev/null 2>&1; [ $? -eq 2 ] || fail "--scale half"
$tank predict --fn 4:1:1 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--fn backwards"
$tank predict --vary nonsense >/dev/null 2>&1; [ $? -eq 2 ] || fail "--vary without ="
$tank predict --vary hull.colour=red --speed 10 >/dev/null 2>"$tmp/err2"; [ $? -eq 1 ] || fail "--vary unknown key"
grep -q 'hull.colour' "$tmp/err2" || fail "vary message"

# the table's forces keep about five significant figures at either scale: as
# many decimals as give the weight six (0.1 N at full scale, 64.7 kN; 0.0001
# N at model scale, 17.6 N, where 0.1 N showed the air drag as 0.0)
$tank predict --fn 5:5:1 >"$tmp/dfull.txt" || fail "full table"
$tank predict --scale model --fn 5:5:1 >"$tmp/dmodel.txt" || fail "model table"
for f in dfull:1 dmodel:4; do
	awk -v d="${f#*:}" 'NR == 2 { for (i = 6; i <= 12; i++) { n = split($i, p, "."); if (n != 2 || length(p[2]) != d) exit 1 } ok = 1 }
	    END { exit !ok }' "$tmp/${f%:*}.txt" || fail "${f%:*} decimals: $(sed -n 2p "$tmp/${f%:*}.txt")"
done
awk 'NR == 2 && $8 + 0 > 0 { ok = 1 } END { exit !ok }' "$tmp/dmodel.txt" || fail "model D_aero: $(sed -n 2p "$tmp/dmodel.txt")"

# the aerodynamics is incompressible: above Mach 0.3 (102 m/s at the 340 m/s
# of aero.h) a row is out of its range and says so; above the speed of sound
# the speed is refused, its option named, exit 2, nothing printed (2000 m/s
# had read "airborne" with no note, 1e300 m/s "no trim balances pitch")
$tank predict --csv --scale model --speed 101 --speed 103 --speed 150 >"$tmp/mach.csv" || fail "Mach rows"
sed -n 2p "$tmp/mach.csv" | grep -q 'Mach' && fail "Mach 0.297 noted: $(sed -n 2p "$tmp/mach.csv")"
sed -n 3p "$tmp/mach.csv" | grep -q ',airborne,[0-9]*,lift [0-9.]* W (heave not balanced: +[0-9.]* W); aero: Mach 0\.303 > 0\.3 (incompressible model); main alpha' ||
	fail "Mach 0.303: $(sed -n 3p "$tmp/mach.csv")"
sed -n 4p "$tmp/mach.csv" | grep -q ',airborne,[0-9]*,lift [0-9.]* W (heave not balanced: +[0-9.]* W); aero: Mach 0\.441 > 0\.3 (incompressible model); main alpha' ||
	fail "Mach 0.441: $(sed -n 4p "$tmp/mach.csv")"
for a in "--speed 2000" "--speed 1e300" "--speeds 100:400:100" "--fn 80:80:1" "--speed 341"; do
	$tank predict $a >"$tmp/fast.out" 2>"$tmp/fast.err"; rc=$?
	[ $rc -eq 2 ] || fail "$a: exit $rc"
	[ -s "$tmp/fast.out" ] && fail "$a printed: $(cat "$tmp/fast.out")"
	grep -q "^tank predict: $a: .* m/s is above 340 m/s, the speed of sound" "$tmp/fast.err" ||
		fail "$a: $(cat "$tmp/fast.err")"
done
$tank predict --csv --speed 340 >/dev/null || fail "--speed 340 (Mach 1) refused"
# the refused speed is printed with the figures that put it above 340 m/s
# ('340 m/s is above 340 m/s' with %g's six)
$tank predict --speed 340.0000001 2>"$tmp/fast.err" >/dev/null
grep -q "^tank predict: --speed 340.0000001: 340.0000001 m/s is above 340 m/s" "$tmp/fast.err" ||
	fail "just above 340: $(cat "$tmp/fast.err")"

# inih takes "key: value" as "key = value" (towtank-vehicle(5)): the default
# vehicle written so predicts the same, byte for byte, at both scales
mkdir "$tmp/colon"
sed 's/^\([A-Za-z_0-9]*\) = /\1: /' "$TOP/model/vehicles/aamv.ini" >"$tmp/colon/aamv.ini"
grep -q '^[A-Za-z_0-9]* = ' "$tmp/colon/aamv.ini" && fail "aamv.ini: a key line left with '='"
for scale in full model; do
	$tank predict --csv --scale $scale --fn 0.5:4:0.25 --vehicle "$TOP/model/vehicles/aamv.ini" \
	    >"$tmp/eq.csv" || fail "predict --scale $scale"
	$tank predict --csv --scale $scale --fn 0.5:4:0.25 --vehicle "$tmp/colon/aamv.ini" \
	    >"$tmp/colon.csv" 2>"$tmp/err" || fail "aamv.ini with 'key: value' lines: $(cat "$tmp/err")"
	cmp -s "$tmp/eq.csv" "$tmp/colon.csv" || fail "aamv.ini read otherwise with ':' ($scale scale)"
done

# The columns a lab's script reads, checked by relations that do not go
# through the printer (T51's mutants of cmd_predict.c: a column swapped,
# the degrees of trim_deg, a CSV header cut short went unseen).  The
# weight is aamv.ini's 6600 kg times its g 9.81 m/s^2, 64746 N; the
# volume 6600 / 1025 m^3 (its sea water), so Fn_vol = V / sqrt(g vol^(1/3)).
# The header in full: iterations and range_note too (README, section predict)
$tank predict --csv --speed 0 >"$tmp/h.csv" || fail "--speed 0"
[ "$(head -n 1 "$tmp/h.csv")" = "$cols,iterations,range_note" ] || fail "header: $(head -n 1 "$tmp/h.csv")"
# at rest: the file's static trim 0.45 deg, the whole weight on the water, no resistance
sed -n 2p "$tmp/h.csv" | grep -qx '0\.0000,0\.0000,displacement,0\.45,[0-9.]*,64746,0,0,0,0,0,0,0,ok,0,' ||
	fail "at rest: $(sed -n 2p "$tmp/h.csv")"
# under way, every row the model balances (not airborne, which says its
# heave is not): hydro_load_n + aero_lift_n = W, r_total_n = r_hydro_n +
# aero_drag_n, r_over_w = r_total_n / W, to the %.6g roundings (5e-6 of
# each term, so 1e-5 and 1.5e-5 of the sum); fn_vol from speed_mps to the
# two %.4f roundings (5e-5 each, 1e-4)
$tank predict --csv --fn 0.5:8.5:0.5 >"$tmp/id.csv" || fail "identities csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	function v(k) { return $c[k] + 0 }
	function abs(x) { return x < 0 ? -x : x }
	{ w = 6600 * 9.81; fn = v("speed_mps") / sqrt(9.81 * (6600 / 1025) ^ (1 / 3))
	  if (abs(fn - v("fn_vol")) > 1e-4) { print "fn_vol " NR; exit 1 }
	  if (abs(v("r_over_w") - v("r_total_n") / w) > 1e-5 * v("r_over_w") + 1e-9) { print "r_over_w " NR; exit 1 }
	  if (abs(v("r_total_n") - v("r_hydro_n") - v("aero_drag_n")) > 1.5e-5 * v("r_total_n")) { print "r_total " NR; exit 1 }
	  if ($c["phase"] == "airborne") next
	  if (abs(v("hydro_load_n") + v("aero_lift_n") - w) > 1e-5 * w) { print "heave " NR; exit 1 }
	  n++ }
	END { exit n < 15 }' "$tmp/id.csv" || fail "CSV identities: $(cat "$tmp/id.csv")"
# the table has the CSV's numbers, each to its own rounding (and the
# CSV's, 5e-6 of the value): trim 0.005 deg, lambda 0.0005, forces 0.05 N
# (one decimal at 64.7 kN), R/W 0.00005
$tank predict --fn 0.5:8.5:0.5 >"$tmp/id.txt" || fail "identities table"
awk -F, 'NR == FNR { if (FNR > 1) for (i = 1; i <= 13; i++) x[FNR, i] = $i; next }
	function abs(a) { return a < 0 ? -a : a }
	function near(a, b, r) { return abs(a - b) <= r + 5e-6 * abs(b) }
	FNR > 1 && FNR <= 18 { ok += near($1, x[FNR, 1], 5e-4) && near($2, x[FNR, 2], 5e-4) &&
	    $3 == x[FNR, 3] && near($4, x[FNR, 4], 5e-3) && near($5, x[FNR, 5], 5e-4) &&
	    near($6, x[FNR, 6], 0.05) && near($7, x[FNR, 7], 0.05) && near($8, x[FNR, 8], 0.05) &&
	    near($9, x[FNR, 9], 0.05) && near($10, x[FNR, 10], 0.05) && near($11, x[FNR, 11], 0.05) &&
	    near($12, x[FNR, 12], 0.05) && near($13, x[FNR, 13], 5e-5) }
	END { exit ok != 17 }' "$tmp/id.csv" FS=' ' "$tmp/id.txt" ||
	fail "table against CSV: $(cat "$tmp/id.txt" "$tmp/id.csv")"
# and each table line ends in the CSV's status and range note ("status: note")
sed 1d "$tmp/id.csv" | awk -F, '{ n = $0; for (i = 0; i < 15; i++) n = substr(n, index(n, ",") + 1); gsub(/"/, "", n)
	print $14 (n != "" ? ": " n : "") }' >"$tmp/st.csv"
sed -n '2,18p' "$tmp/id.txt" | sed 's/^ *\([^ ]* *\)\{13\} //' >"$tmp/st.txt"
cmp -s "$tmp/st.csv" "$tmp/st.txt" && grep -q ': aero: main in the water' "$tmp/st.txt" ||
	fail "table status and notes: $(paste -d '|' "$tmp/st.csv" "$tmp/st.txt")"
# no speed option: README's default, --fn 0.5:10:0.5 (20 points)
$tank predict --csv >"$tmp/def.csv" || fail "no speed option"
$tank predict --csv --fn 0.5:10:0.5 >"$tmp/fn.csv" || fail "--fn 0.5:10:0.5"
cmp -s "$tmp/def.csv" "$tmp/fn.csv" && [ "$(wc -l <"$tmp/def.csv")" -eq 21 ] ||
	fail "default speeds: $(cut -d, -f1 "$tmp/def.csv" | tr '\n' ' ')"
# a family's value is written as given when it is a number, a negative one
# too (util_csv_field would quote "-0.75" as text); -0.75 is aamv.ini's own
# thrust.offset_m, so the rest of the row is the default vehicle's
$tank predict --csv --speed 0 --speed 20 --vary thrust.offset_m=-0.75 >"$tmp/neg.csv" || fail "--vary -0.75"
$tank predict --csv --speed 0 --speed 20 >"$tmp/pos.csv" || fail "--speed 0 20"
[ "$(sed 1d "$tmp/neg.csv" | cut -d, -f1 | sort -u)" = "-0.75" ] || fail "negative vary value: $(cat "$tmp/neg.csv")"
[ "$(sed 1d "$tmp/neg.csv" | cut -d, -f2-)" = "$(sed 1d "$tmp/pos.csv")" ] || fail "vary -0.75 rows: $(cat "$tmp/neg.csv")"
# the table's decimals at the rule's ends: none from a weight of 1e5 N
# (11000 kg: 107910 N), at most 9 (model scale 1000: 6.6e-6 kg, 6.3e-5 N,
# which would take 10)
$tank predict --speed 0 --vary hull.mass_kg=11000 | sed -n 2p >"$tmp/d0.txt" || fail "11000 kg"
awk '{ for (i = 7; i <= 13; i++) if ($i !~ /^[0-9]+$/) exit 1; exit $7 != 107910 }' "$tmp/d0.txt" ||
	fail "whole newtons: $(cat "$tmp/d0.txt")"
$tank predict --speed 0 --scale model --vary model.scale=1000 | sed -n 2p >"$tmp/d9.txt" || fail "scale 1000"
awk '{ for (i = 7; i <= 13; i++) if (split($i, p, ".") != 2 || p[1] != "0" || length(p[2]) != 9) exit 1 }' "$tmp/d9.txt" ||
	fail "9 decimals: $(cat "$tmp/d9.txt")"
# the line under the take-off line has the water-borne point's values, not
# the take-off's: at full scale the branch ends within 1e-3 m/s below
# 37.748 m/s; the CSV at 37.747 m/s has trim 0.200 deg, 16.8 %, R/W 1.1685,
# and along the branch there R/W changes by 1.1e-3 per 1e-3 m/s (0.0005 m/s
# steps), so within 0.01 (trim 0.01 deg, 0.5 %) of that point
$tank predict --fn 9:9:1 | grep 'just below, on the water' >"$tmp/below.txt" || fail "no just-below line"
$tank predict --csv --speed 37.747 | sed -n 2p >"$tmp/below.csv"
awk -F, 'NR == FNR { t = $4; h = 100 * $6 / (6600 * 9.81); r = $13; next }
	{ sub(/.*trim /, ""); split($0, a, /[ ,%]+/)
	  d1 = a[1] - t; d2 = a[3] - h; sub(/.*R\/W /, ""); d3 = $0 - r
	  exit !(d1 * d1 < 1e-4 && d2 * d2 < 0.25 && d3 * d3 < 1e-4) }' "$tmp/below.csv" "$tmp/below.txt" ||
	fail "just below: $(cat "$tmp/below.txt") against $(cat "$tmp/below.csv")"
# and the take-off line the airborne point's: at 37.748 m/s (as printed,
# to 5e-4 m/s, where airborne R/W changes by 3e-6) trim 6.993 deg, R/W 0.12495
$tank predict --fn 9:9:1 | grep '^take-off at 37\.748 m/s' >"$tmp/to.txt" || fail "no take-off line"
$tank predict --csv --speed 37.748 | sed -n 2p >"$tmp/to.csv"
awk -F, 'NR == FNR { t = $4; r = $13; next }
	{ sub(/.*trim /, ""); split($0, a, " "); sub(/.*R\/W /, ""); split($0, b, " ")
	  d1 = a[1] - t; d2 = b[1] - r; exit !(d1 * d1 <= 0.0051 * 0.0051 && d2 * d2 <= 1e-8) }' \
	"$tmp/to.csv" "$tmp/to.txt" || fail "take-off line: $(cat "$tmp/to.txt") against $(cat "$tmp/to.csv")"
# --max-iter's ends, 1..1000000 (tank.1)
$tank predict --csv --speed 0 --max-iter 1000000 >/dev/null || fail "--max-iter 1000000 refused"
$tank predict --csv --speed 0 --max-iter 1000001 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--max-iter: '1000001'" "$tmp/err" || fail "--max-iter 1000001: exit $rc: $(cat "$tmp/err")"
# families in the table are set apart by one blank line, none after the last
$tank predict --fn 3:3:1 --vary hull.mass_kg=6600,7000 >"$tmp/fam.txt" || fail "family table"
[ "$(grep -c '^$' "$tmp/fam.txt")" -eq 1 ] && [ -n "$(tail -n 1 "$tmp/fam.txt")" ] ||
	fail "family blank lines: $(cat -A "$tmp/fam.txt")"
# no default vehicle anywhere (a tank binary alone in a directory, run from
# there, no $TOWTANK_VEHICLES, none installed): said, exit 1 (tank.1), as
# for a vehicle file that cannot be read, not 2
mkdir "$tmp/alone" && cp "$BIN/tank" "$tmp/alone/tank"
if [ ! -e /usr/local/share/towtank/vehicles/aamv.ini ] && [ ! -e /usr/share/towtank/vehicles/aamv.ini ]; then
	(cd "$tmp/alone" && env -u TOWTANK_VEHICLES $TANK_VALGRIND_PREFIX ./tank predict --speed 10 >/dev/null 2>"$tmp/err"); rc=$?
	[ $rc -eq 1 ] && grep -q 'no default vehicle file found' "$tmp/err" || fail "no default vehicle: exit $rc: $(cat "$tmp/err")"
fi
# at most 10000 points in all (tank.1): the 10001st is refused as one too
# many, exit 2, before anything is printed (it was "bad speed '0'")
many=$(awk 'BEGIN { while (n++ < 10000) printf "--speed 0 " }')
# shellcheck disable=SC2086
[ "$($tank predict --csv $many | wc -l)" -eq 10001 ] || fail "10000 points not taken"
# shellcheck disable=SC2086
$tank predict --csv $many --speed 0.5 >"$tmp/o" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && [ ! -s "$tmp/o" ] &&
	grep -qx 'tank predict: --speed 0.5: more than 10000 points in all (--speed, --speeds and --fn together)' "$tmp/err" ||
	fail "10001 points: exit $rc: $(cat "$tmp/err")"
# ... and a good range that passes the limit with the points before it is
# one too many, not "'0:1:1' is not A:B:STEP": after 9999 --speed, --speeds
# 0:0:1 (one point) is taken and 0:1:1 (two) refused, as is --fn 0:1:1;
# a range of 10001 points alone too (0:100:0.01)
many=$(awk 'BEGIN { while (n++ < 9999) printf "--speed 0 " }')
# shellcheck disable=SC2086
[ "$($tank predict --csv $many --speeds 0:0:1 | wc -l)" -eq 10001 ] || fail "9999 + 1 points not taken"
for r in "speeds 0:1:1" "fn 0:1:1"; do
	# shellcheck disable=SC2086
	$tank predict --csv $many --$r >"$tmp/o" 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] && [ ! -s "$tmp/o" ] &&
		grep -qx "tank predict: --$r: more than 10000 points in all (--speed, --speeds and --fn together)" "$tmp/err" ||
		fail "9999 + --$r: exit $rc: $(cat "$tmp/err")"
done
$tank predict --csv --speeds 0:100:0.01 >"$tmp/o" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qx 'tank predict: --speeds 0:100:0.01: more than 10000 points in all (--speed, --speeds and --fn together)' "$tmp/err" ||
	fail "--speeds of 10001 points: exit $rc: $(cat "$tmp/err")"
echo "t_predict: ok"
