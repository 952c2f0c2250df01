#!/bin/sh
# t_readme_examples.sh - the manual's examples run as written (T62).  The
# commands and outputs are read from README.md and the manual pages,
# never copied into this test, so an example a change breaks fails here:
#  - README transcripts: an indented line "$ tank ..." and the lines after
#    it up to a blank line are a command and its exact standard output
#    (run from the tree's top, exit 0);
#  - README synopses: every --option of an indented "tank CMD ..." line
#    (and its continuation lines) is one that `tank CMD --help` lists, and
#    the "-X  text" lines under "tankd [-dnv] [-f file]" are tankd -h's;
#  - README, section predict, "What it reproduces": the take-off Fn_vol,
#    speed and R/W, the maximum trim with its Fn_vol and the maximum R/W
#    up to Fn_vol 4 of the headline table are what tank predict prints, at
#    the table's decimals;
#  - the CSV headers README quotes of tank predict --csv, --roots --csv,
#    tank aero --csv and tank calib fit --csv are their first lines;
#  - the EXAMPLES of every manual page: tank.1's commands, each exit 0,
#    against a sim tankd (PREFIX/share/towtank made the tree's, a plan with
#    a run 7, the points of towtank-calib.5's example as lc50n.csv), and
#    the apply at the end must have re-pointed run 12 (a re-fit of the id
#    the run was on re-pointed nothing); tankd.8's `tankd -n -f FILE` on
#    tankd.conf.5's example, its paths and group made the test's (the
#    records of calib/), which must say "configuration OK (2 channels,
#    source sim)"; towtank-vehicle.5's file through tank predict, exit 0
#    with a take-off line or "no take-off"; towtank-calib.5's points file
#    through tank calib fit, exit 0.
# tankd.8's `tankd -d -v` (the installed default configuration, in the
# foreground until stopped) is not run.  The demo's figures quoted in the
# README (section report) need make demo's 30 s and are not checked here.
set -eu
: "${TOP:=.}" "${BIN:=bin}"
TOP=$(cd "$TOP" && pwd -P)
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
. "$TOP/tests/lib_rig.sh"
rig_tmp t_readme_examples
bad=0
fail() { echo "FAIL: $*"; bad=1; }
PATH=$BIN:$PATH
export PATH
cd "$TOP"
n_tr=0 n_syn=0 n_man=0

# ---- README transcripts ----
awk -v dir="$tmp" '
	/^    \$ / { n++; f = dir "/tr" n; sub(/^    \$ /, ""); print > (f ".cmd"); printf "" > (f ".want"); on = 1; next }
	on && /^    / { sub(/^    /, ""); print >> (f ".want"); next }
	{ on = 0 }' README.md
for c in "$tmp"/tr*.cmd; do
	[ -e "$c" ] || break
	n_tr=$((n_tr + 1))
	w=${c%.cmd}.want
	if sh "$c" > "$tmp/got" 2> "$tmp/err"; then
		cmp -s "$tmp/got" "$w" || fail "README: \$ $(cat "$c"): printed
$(diff "$w" "$tmp/got")"
	else
		fail "README: \$ $(cat "$c"): exit $?: $(cat "$tmp/err")"
	fi
done
[ "$n_tr" -ge 1 ] || fail "README: no '\$ tank ...' transcript found"

# ---- README synopses ----
# one line "CMD<TAB>SYNOPSIS" for each indented tank synopsis, its
# continuation lines (indented further, starting with [ or --) joined, a
# trailing # comment dropped
awk '
	function flush() { if (cmd != "") print cmd "\t" syn; cmd = "" }
	/^    tank [a-z]/ {
		flush(); l = $0; sub(/ +#.*/, "", l); syn = l
		split(l, w, " "); cmd = w[2]; next
	}
	cmd != "" && /^      +(\[|--|\()/ { l = $0; sub(/ +#.*/, "", l); syn = syn " " l; next }
	{ flush() }
	END { flush() }' README.md > "$tmp/syn"
while IFS='	' read -r cmd syn; do
	n_syn=$((n_syn + 1))
	tank "$cmd" --help > "$tmp/help" 2>&1 || { fail "tank $cmd --help exited $?"; continue; }
	for o in $(printf '%s\n' "$syn" | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
		grep -q -- "$o\([^a-z0-9-]\|$\)" "$tmp/help" ||
			fail "README synopsis '$syn': $o is not an option tank $cmd --help lists"
	done
done < "$tmp/syn"
[ "$n_syn" -ge 15 ] || fail "README: read only $n_syn tank synopses"
tankd -h > "$tmp/tankd.h" 2>&1 || fail "tankd -h exited $?"
awk '/^    tankd \[-dnv\] \[-f file\]/ { on = 1; next } on && /^      -[a-z]  / { sub(/^ +/, ""); print; next } { on = 0 }' \
    README.md > "$tmp/tankd.readme"
[ "$(wc -l < "$tmp/tankd.readme")" -ge 3 ] || fail "README: no tankd option lines under 'tankd [-dnv] [-f file]'"
head -1 "$tmp/tankd.h" | grep -qF 'tankd [-dnv] [-f file]' || fail "tankd -h: $(head -1 "$tmp/tankd.h")"
while IFS= read -r l; do
	sed 's/^ *//' "$tmp/tankd.h" | grep -qxF -- "$l" || fail "README's tankd option line '$l' is not tankd -h's"
done < "$tmp/tankd.readme"

# ---- README: what the default vehicle reproduces ----
# row FIRST-CELL-PREFIX: the third cell ("this model") of that table row
row() { awk -F '|' -v k="$1" 'index($2, " " k) == 1 { print $4; exit }' README.md; }
r_to=$(row "take-off Fn_vol") r_rw=$(row "R/W at take-off") r_trim=$(row "maximum trim") r_max=$(row "maximum R/W")
[ -n "$r_to" ] && [ -n "$r_rw" ] && [ -n "$r_trim" ] && [ -n "$r_max" ] ||
	fail "README: the headline table's rows not found"
tank predict > "$tmp/pred" 2>&1 || fail "tank predict exited $?"
# "take-off at 37.748 m/s (Fn_vol 8.836), trim 6.99 deg, R/W 0.1250 ..."
got=$(awk '/^take-off at/ { v = $3; f = $6; sub(/\),?/, "", f); r = $11; sub(/,/, "", r);
	printf "%.2f (%.1f m/s) %.3f\n", f, v, r }' "$tmp/pred")
want=$(printf '%s %s' "$(echo $r_to)" "$(echo $r_rw)")
[ "$got" = "$want" ] || fail "README headline table: take-off '$want', tank predict: '$got' ($(grep '^take-off' "$tmp/pred"))"
tank predict --fn 0.5:4:0.05 --csv > "$tmp/pred.csv" 2>&1 || fail "tank predict --fn 0.5:4:0.05 exited $?"
got=$(awk -F , 'NR > 1 && $4 > t { t = $4; f = $1 } NR > 1 && $13 > r { r = $13 }
	END { printf "%.2f deg at Fn_vol %.1f; R/W %.3f\n", t, f, r }' "$tmp/pred.csv")
at=$(awk -F '|' 'index($2, " maximum trim") == 1 { s = $2; sub(/.*Fn_vol /, "", s); sub(/\).*/, "", s); print s; exit }' README.md)
want="$(echo $r_trim) at Fn_vol $at; R/W $(echo "$r_max" | awk '{ print $1 }')"
[ "$got" = "$want" ] || fail "README headline table: '$want', tank predict: '$got'"

# ---- the CSV headers the README quotes are the programs' ----
for c in "predict --speed 3 --csv" "predict --roots --speed 30 --csv" "aero --alpha 2:2:1 --csv" \
    "calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --out $tmp/h.cal --csv"; do
	# shellcheck disable=SC2086
	h=$(tank $c 2> "$tmp/err" | head -1) || fail "tank $c: $(cat "$tmp/err")"
	grep -qF "\`$h\`" README.md || fail "README quotes no header '$h' (tank $c prints it)"
done

# ---- the manual pages' EXAMPLES ----
# examples PAGE: the lines of its EXAMPLES' .nf blocks, roff undone,
# continued lines joined
examples() {
	sed -n '/^\.SH EXAMPLES/,/^\.SH /p' "$1" | sed -n '/^\.nf/,/^\.fi/p' | sed -e '/^\.nf/d' -e '/^\.fi/d' \
	    -e 's/\\-/-/g' -e 's/\\e/\\/g' -e 's/\\(lq/"/g' -e 's/\\(rq/"/g' -e 's/\\&//g'
}
# towtank-calib.5: its points file, fitted
mkdir "$tmp/ex" "$tmp/ex/calib"
examples calib/towtank-calib.5 > "$tmp/ex/lc50n.csv"
if (cd "$tmp/ex" && tank calib fit lc50n.csv --instrument lc50n --out "$tmp/c5.cal") > "$tmp/out" 2>&1; then
	n_man=$((n_man + 1))
else
	fail "towtank-calib.5's example: tank calib fit: $(cat "$tmp/out")"
fi
# towtank-vehicle.5: its vehicle, predicted
examples model/towtank-vehicle.5 > "$tmp/veh.ini"
if tank predict --vehicle "$tmp/veh.ini" > "$tmp/out" 2>&1 && grep -q '^take-off at\|^no take-off' "$tmp/out"; then
	n_man=$((n_man + 1))
else
	fail "towtank-vehicle.5's example: tank predict: $(cat "$tmp/out")"
fi
# tankd.conf.5's config, checked as tankd.8's example does
grp=$(id -gn)
examples daq/tankd.conf.5 | sed -e "s|^database = .*|database = $tmp/c5.db\\
calib_dir = $TOP/calib|" -e "s|^socket = .*|socket = $tmp/c5.sock|" -e "s|^group = .*|group = $grp|" \
    -e "s|^response = .*|response = $TOP/tests/data/response.csv|" > "$tmp/tankd.conf"
grep -q "^calib_dir = $TOP/calib" "$tmp/tankd.conf" || fail "tankd.conf.5's example: no database line to make the test's"
examples daq/tankd.8 | grep '^tankd -n -f ' > "$tmp/t8" || fail "tankd.8's example: no 'tankd -n -f FILE'"
while read -r _ _ _ _; do
	if tankd -n -f "$tmp/tankd.conf" > "$tmp/out" 2>&1 &&
	    grep -qF 'configuration OK (2 channels, source sim)' "$tmp/out"; then
		n_man=$((n_man + 1))
	else
		fail "tankd.8's 'tankd -n -f' on tankd.conf.5's example: $(cat "$tmp/out")"
	fi
done < "$tmp/t8"
# tank.1, against a sim tankd in $tmp/ex
cd "$tmp/ex"
cp "$TOP/tests/data/response.csv" .
{ rig_sim_conf time_scale=100 && rig_channels; } > tankd.conf
rig_tankd_start tankd.conf tankd.log tankd.sock
# a tank outside the tree's bin/ (make SANITIZE=...: build/sanitize/bin)
# finds no default vehicle next to it from $tmp/ex: the variable tank.1
# gives for that
export TANK_SOCKET="$tmp/ex/tankd.sock" TOWTANK_VEHICLES="$TOP/model/vehicles"
printf 'run,speed_mps,wait_s\n6,1.5,1\n7,2,1\n8,2.5,1\n' > plan.csv
examples "$TOP/cli/tank.1" | sed "s|PREFIX/share/towtank/vehicles|$TOP/model/vehicles|g" |
    awk '/\\$/ { sub(/\\$/, ""); l = l $0; next } { print l $0; l = "" }' > ex1
[ "$(wc -l < ex1)" -ge 8 ] || fail "tank.1: read only $(wc -l < ex1) example commands"
while IFS= read -r c; do
	n_man=$((n_man + 1))
	sh -c "$c" > out 2> err < /dev/null || fail "tank.1's example '$c': exit $?: $(cat err)"
done < ex1
# the example's apply re-pointed run 12's drag to the record it fitted
id=$(sed -n 's/.*apply .*--calib \([^ ]*\).*/\1/p' ex1)
tank calib history --run 12 --db tank.db > out 2>&1 || fail "tank calib history --run 12: $(cat out)"
awk -v id="$id" '$3 == "drag" && $5 == id { f = 1 } END { exit !f }' out ||
	fail "tank.1's example apply left run 12 as it was ($id): $(cat out)"
rig_tankd_stop || fail "tankd did not stop cleanly: $(cat tankd.log)"
[ "$bad" -eq 0 ] || exit 1
echo "t_readme_examples: ok ($n_tr transcripts, $n_syn synopses, $n_man manual examples)"
