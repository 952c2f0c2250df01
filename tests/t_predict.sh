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
cmp -s "$tmp/e.csv" "$tmp/b.csv" && fail "TOWTANK_VEHICLES ignored"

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
echo "t_predict: ok"
