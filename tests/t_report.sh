#!/bin/sh
# t_report.sh - tank reduce, tank window and tank report on a stored
# session, through the command line as a lab uses them:
#
#  - the session: a recorded one from tests/data/ when the acquisition
#    issue has committed it (every file checked valid), and always the
#    synthetic session test_report_session writes through the db API
#    (known truth, hostile notes and names);
#  - every report file exists and is valid: PNG signature, SVG well-formed
#    (xmllint), PDF header and trailer, self-contained HTML;
#  - comparison.csv equals `tank predict --scale model` at the same speeds
#    (to the digits tank predict prints: r_over_w 5 decimals, trim 4);
#  - an operator's window is kept and shown;
#  - hostile strings run nothing and appear escaped;
#  - no usable runs, a missing session, a failing gnuplot: non-zero exit
#    and a clear message, no report.html left behind.
set -u
: "${BIN:=bin}" "${BUILD:=build}" "${TOP:=$(pwd)}"
cd "$TOP" || exit 1
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
tank() { ${TANK_VALGRIND:-} "$BIN/tank" "$@"; }
marker=/tmp/towtank_pwned_session
rm -f "$marker"

gen=$BUILD/tests/test_report_session
[ -x "$gen" ] || fail "$gen not built"
db=$tmp/s.db
"$gen" --make-db "$db" || fail "could not write the synthetic session"

# --- tank reduce
tank reduce --db "$db" >"$tmp/reduce.out" 2>"$tmp/reduce.err" || {
	cat "$tmp/reduce.err"; fail "tank reduce exited $?"; }
grep -q '7 runs, 6 usable' "$tmp/reduce.out" || fail "reduce summary: $(head -1 "$tmp/reduce.out")"
grep -q 'did not move' "$tmp/reduce.out" || fail "reduce does not say why run 7 is out"
grep -q 'run 3 (id 3, 3 of 7): reduced' "$tmp/reduce.err" || fail "no progress on stderr"

# --- tank window: operator's window kept and shown
tank window --db "$db" --run 5 --from 3 --to 5.5 >"$tmp/win.out" 2>&1 || {
	cat "$tmp/win.out"; fail "tank window exited"; }
grep -q 'window 3.000-5.500 s (operator; detected' "$tmp/win.out" || fail "window: $(cat "$tmp/win.out")"
tank window --db "$db" --run 5 --from 3 --to 900 >/dev/null 2>"$tmp/err" && fail "window beyond the run accepted"
grep -q 'beyond its end' "$tmp/err" || fail "window beyond end message: $(cat "$tmp/err")"
tank window --db "$db" --run 5 --from 4 >/dev/null 2>&1; [ $? -eq 2 ] || fail "window without --to: want exit 2"

# --- tank report
out=$tmp/rep
tank report --db "$db" --session 1 --out "$out" >"$tmp/rep.out" 2>"$tmp/rep.err" || {
	cat "$tmp/rep.err"; fail "tank report exited"; }
[ "$(cat "$tmp/rep.out")" = "$out/report.html" ] || fail "report printed '$(cat "$tmp/rep.out")'"
# tank reduce's table shows U = 2u after V, drag and R/W (its header, README
# report: "the tables and error bars show U = 2u"): each usable run's row
# against runs.csv's u_speed_mps, u_drag_n, u_r_over_w (columns 13, 15, 27;
# no field before 29, the note, holds a comma) doubled, to the table's 4
# decimals; run 5, whose window tank window changed since, is skipped.
awk -F, 'NR == FNR { if (FNR > 1 && $4 == 1) { v[$1] = $12; u[$1] = 2 * $13; r[$1] = $14;
		ur[$1] = 2 * $15; w[$1] = $26; uw[$1] = 2 * $27 }; next }
	$2 in v && $2 != 5 { split($0, f, " ")
		got = f[5] " " f[6] " " f[7] " " f[8] " " f[10] " " f[11]
		want = sprintf("%.4f %.4f %.4f %.4f %.4f %.4f", v[$2], u[$2], r[$2], ur[$2], w[$2], uw[$2])
		if (got != want) { print "run " $2 ": " got ", runs.csv " want; bad = 1 }
		n++ }
	END { if (n != 5) { print n " rows compared, want 5"; bad = 1 }; exit bad }' \
	"$out/runs.csv" FS=' ' "$tmp/reduce.out" >"$tmp/u2" || fail "reduce's U columns: $(cat "$tmp/u2")"

check_files() {	# dir
	d=$1
	for b in resistance trim resistance_ship trim_ship; do
		[ "$(head -c 8 "$d/$b.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
			fail "$d/$b.png is not a PNG"
		if command -v xmllint >/dev/null 2>&1; then
			xmllint --noout "$d/$b.svg" || fail "$d/$b.svg is not well-formed"
		else
			grep -q '</svg>' "$d/$b.svg" || fail "$d/$b.svg incomplete"
		fi
		[ "$(head -c 5 "$d/$b.pdf")" = "%PDF-" ] || fail "$d/$b.pdf has no PDF header"
		tail -c 64 "$d/$b.pdf" | grep -q '%%EOF' || fail "$d/$b.pdf has no trailer"
	done
	for f in report.html report.md runs.csv comparison.csv; do
		[ -s "$d/$f" ] || fail "$d/$f missing"
	done
	grep -q '^<!DOCTYPE html>' "$d/report.html" || fail "report.html doctype"
	grep -q '</html>' "$d/report.html" || fail "report.html incomplete"
	grep -q 'src="data:image/png;base64,iVBORw0KGgo' "$d/report.html" || fail "figures not inlined"
	grep -q 'src="[a-z_]*\.png' "$d/report.html" && fail "report.html refers to files"
	head -1 "$d/comparison.csv" | grep -q \
	    '^run,seq,speed_mps,fn_vol,r_over_w_test,r_over_w_pred,trim_deg_test,trim_deg_pred,u_r_over_w,u_trim_deg' ||
		fail "comparison.csv header: $(head -1 "$d/comparison.csv")"
	# The first release's columns in their order, then the ones added since
	# (outputs.md #7: appended, so readers by position keep working).
	[ "$(head -1 "$d/runs.csv")" = "run,seq,status,usable,why,nominal_speed_mps,t1_s,t2_s,window_source,auto_t1_s,auto_t2_s,speed_mps,u_speed_mps,drag_n,u_drag_n,trim_deg,u_trim_deg,water_temperature_c,density_kgpm3,viscosity_m2ps,fn_vol,fn_l,re,c_t,c_f,r_over_w,u_r_over_w,repeat_group,note,wetted_reference,wetted_area_m2,wetted_length_m" ] ||
		fail "runs.csv header: $(head -1 "$d/runs.csv")"
	[ "$(head -1 "$d/comparison.csv")" = "run,seq,speed_mps,fn_vol,r_over_w_test,r_over_w_pred,trim_deg_test,trim_deg_pred,u_r_over_w,u_trim_deg,d_r_over_w,rel_r_over_w,d_trim_deg,pred_status,phase,density_kgpm3,viscosity_m2ps,ship_speed_mps,ship_fn_vol,ship_r_over_w_test,ship_u_r_over_w,ship_r_over_w_pred,ship_trim_deg_pred,c_tm,c_fm,c_fs,delta_cf,c_ts,wetted_reference,wetted_area_m2,wetted_length_m,ship_why,u_r_over_w_pred_speed" ] ||
		fail "comparison.csv header: $(head -1 "$d/comparison.csv")"
	for p in "$d"/run_*.png; do
		[ "$(head -c 4 "$p" | od -An -tx1 | tr -d ' \n')" = 89504e47 ] || fail "$p not a PNG"
	done
}
check_files "$out"
ls "$out"/run_00[1-7].png >/dev/null || fail "a time history per run"

# The operator's window is shown in the report and in runs.csv.
awk -F, 'NR > 1 && $1 == 5 && $9 == "operator" && $7 == 3 && $8 == 5.5 { ok = 1 } END { exit !ok }' \
    "$out/runs.csv" || fail "runs.csv does not show run 5's operator window"
grep -q '3.000 - 5.500 (operator; auto' "$out/report.html" || fail "report.html does not show the override"

# comparison.csv = tank predict at the same speeds, for every run in the
# vehicle file's tank water (fresh, 15 C: 999.1026 kg/m^3); run 5 has its
# own thermometer (14 C), which tank predict cannot be told.
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
cs=$(col "$out/comparison.csv" speed_mps)
cd_=$(col "$out/comparison.csv" density_kgpm3)
cr=$(col "$out/comparison.csv" r_over_w_pred)
ct=$(col "$out/comparison.csv" trim_deg_pred)
n=0
tail -n +2 "$out/comparison.csv" | while IFS= read -r line; do
	v=$(echo "$line" | cut -d, -f"$cs")
	[ "$(echo "$line" | cut -d, -f"$cd_")" = 999.1026 ] || continue
	rw=$(echo "$line" | cut -d, -f"$cr")
	tr=$(echo "$line" | cut -d, -f"$ct")
	tank predict --scale model --speed "$v" --csv >"$tmp/p.csv" || fail "tank predict --speed $v"
	pr=$(col "$tmp/p.csv" r_over_w)
	pt=$(col "$tmp/p.csv" trim_deg)
	prw=$(sed -n 2p "$tmp/p.csv" | cut -d, -f"$pr")
	ptr=$(sed -n 2p "$tmp/p.csv" | cut -d, -f"$pt")
	awk -v a="$rw" -v b="$prw" -v c="$tr" -v d="$ptr" 'BEGIN {
		da = a - b; if (da < 0) da = -da; dc = c - d; if (dc < 0) dc = -dc
		exit !(da <= 0.5e-5 + 1e-12 && dc <= 0.5e-4 + 1e-12) }' ||
		fail "speed $v: report R/W $rw trim $tr, tank predict $prw $ptr"
	n=$((n + 1))
	echo "$n" >"$tmp/n"
done || exit 1
[ "$(cat "$tmp/n")" -eq 5 ] || fail "compared $(cat "$tmp/n") rows, want 5"
# Run 5 is compared in its own 14 C water: a density between the ITTC
# table's 15 C and 13 C values (999.1026 and 999.3801 kg/m^3).
awk -F, -v c="$cd_" 'NR > 1 && $1 == 5 && $c > 999.2 && $c < 999.3 { ok = 1 } END { exit !ok }' \
    "$out/comparison.csv" || fail "run 5 not compared in its own water"

# Hostile strings: nothing ran, everything escaped.
[ -e "$marker" ] && fail "a hostile note ran a command"
grep -q '<script>' "$out/report.html" && fail "raw <script> in report.html"
grep -q '<img src=x' "$out/report.html" && fail "raw <img> in report.html"
grep -q '&lt;script&gt;x&lt;/script&gt;' "$out/report.html" || fail "model name not escaped as text"
grep -q 'system(&quot;touch /tmp/towtank_pwned_session&quot;)' "$out/report.html" ||
	fail "hostile note not shown as text"
grep -q '<script>' "$out/report.md" && fail "raw <script> in report.md"
grep -q 'operator: &lt;script&gt;ev()&lt;/script&gt; `touch' "$out/report.html" ||
	fail "the session's events are not in the report"

# --- failures
"$gen" --make-db "$tmp/e.db" || fail "second session"
tank reduce --db "$tmp/e.db" --session 99 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing session: exit $rc"
grep -q '99' "$tmp/err" || fail "missing session message: $(cat "$tmp/err")"
# tank window refuses a window no run can be reduced on (and keeps the old one).
tank window --db "$tmp/e.db" --run 1 --from 0 --to 0.01 >/dev/null 2>&1 &&
	fail "tank window accepted a window run 1 cannot use"
# Every run's window stored outside what it can use (as an older tank window
# left them): no usable runs.
if command -v sqlite3 >/dev/null 2>&1; then
	sqlite3 "$tmp/e.db" "INSERT OR REPLACE INTO windows (run_id, auto_t1_s, auto_t2_s, t1_s,
	    t2_s, source, set_utc) SELECT id, NULL, NULL, 0, 0.01, 'operator',
	    '2026-12-13T00:00:00.000Z' FROM runs" || fail "sqlite3"
	tank report --db "$tmp/e.db" --session 1 --out "$tmp/none" >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 1 ] || fail "no usable runs: exit $rc"
	grep -q 'no usable runs' "$tmp/err" || fail "no usable runs message: $(cat "$tmp/err")"
	[ -e "$tmp/none/report.html" ] && fail "report written without usable runs"
fi
# gnuplot failing: reported, non-zero.
TANK_GNUPLOT=false tank report --db "$db" --session 1 --out "$tmp/gp" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "failing gnuplot: exit $rc"
grep -qxF "tank report: $tmp/gp: resistance: false failed (exit 1)" "$tmp/err" ||
	fail "gnuplot failure message: $(cat "$tmp/err")"
# TANK_GNUPLOT set but empty is gnuplot itself (tank.1: the default), as an
# empty TANK_DB is the default database: the report is written.
TANK_GNUPLOT= tank report --db "$db" --session 1 --out "$tmp/gpempty" --quiet >/dev/null 2>"$tmp/err" ||
	fail "an empty TANK_GNUPLOT: $(cat "$tmp/err")"
[ -s "$tmp/gpempty/resistance.png" ] || fail "an empty TANK_GNUPLOT drew no figure"
# The message names DIR as given, not the staging directory the figure was
# drawn in (README report, Writing DIR), a new DIR and an existing one alike.
TANK_GNUPLOT=false tank report --db "$db" --session 1 --out "$out" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "failing gnuplot into an existing DIR: exit $rc"
grep -qxF "tank report: $out: resistance: false failed (exit 1)" "$tmp/err" ||
	fail "gnuplot failure message, existing DIR: $(cat "$tmp/err")"
# --out an existing file, or under a link to nothing: refused as not a
# directory, exit 1, the file as it was and nothing made beside it.
echo "mine" >"$tmp/afile"
tank report --db "$db" --session 1 --out "$tmp/afile" --quiet >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "--out a file: exit $rc"
[ "$(cat "$tmp/err")" = "tank report: $tmp/afile: --out: not a directory" ] ||
	fail "--out a file: $(cat "$tmp/err")"
[ "$(cat "$tmp/afile")" = mine ] || fail "--out a file changed it"
ln -s "$tmp/nowhere" "$tmp/dangling"
tank report --db "$db" --session 1 --out "$tmp/dangling/r" --quiet >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "--out under a dangling link: exit $rc"
[ "$(cat "$tmp/err")" = "tank report: $tmp/dangling: --out: not a directory" ] ||
	fail "--out under a dangling link: $(cat "$tmp/err")"
ls -a "$tmp" | grep -q '\.tmp-' && fail "staging directory left behind"
[ ! -e "$tmp/nowhere" ] || fail "--out under a dangling link made its target"
tank report --db "$db" >/dev/null 2>&1; [ $? -eq 2 ] || fail "report without --out: want exit 2"
tank report --db "$db" --out "$tmp/bv" --vehicle "$tmp/nonexistent.ini" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "missing vehicle file: exit $rc"
grep -q 'nonexistent.ini' "$tmp/err" || fail "missing vehicle message: $(cat "$tmp/err")"
printf '[hull]\nlength_m = banana\n' >"$tmp/bad.ini"
tank report --db "$db" --out "$tmp/bv" --vehicle "$tmp/bad.ini" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "bad vehicle file: exit $rc"
grep -q 'bad.ini:2' "$tmp/err" || fail "bad vehicle file message lacks file:line: $(cat "$tmp/err")"
# A read-only archive still reports, without storing.
cp "$db" "$tmp/ro.db"
chmod a-w "$tmp/ro.db"
if [ ! -w "$tmp/ro.db" ]; then	# root can write anyway: then there is nothing to test
	tank report --db "$tmp/ro.db" --out "$tmp/ro" >/dev/null 2>"$tmp/err" || {
		cat "$tmp/err"; fail "report of a read-only database"; }
	grep -q 'read-only' "$tmp/err" || fail "read-only not said"
	[ -s "$tmp/ro/report.html" ] || fail "no report from the read-only database"
fi

# No vehicle anywhere (none stored, none found from this directory): the
# tests alone, valid files, Fn and R/W left empty, and said.
"$gen" --make-db "$tmp/nv.db" --no-vehicle || fail "session without vehicle"
# (a copy of tank, so no vehicle is found next to the binary either)
mkdir -p "$tmp/bin" && cp "$BIN/tank" "$tmp/bin/tank"
# --out with a trailing slash: the path printed is DIR/report.html (it was
# DIR//report.html).
(cd "$tmp" && TOWTANK_VEHICLES= "$tmp/bin/tank" report --db "$tmp/nv.db" --out "$tmp/nv//") \
    >"$tmp/nv.out" 2>"$tmp/err" || { cat "$tmp/err"; fail "report without a vehicle"; }
check_files "$tmp/nv"
[ "$(cat "$tmp/nv.out")" = "$tmp/nv/report.html" ] || fail "--out DIR// printed '$(cat "$tmp/nv.out")'"
[ -e /usr/local/share/towtank/vehicles/aamv.ini ] ||
	grep -q 'no vehicle to compare with' "$tmp/err" || fail "no vehicle not said: $(cat "$tmp/err")"

# --- a recorded session from the acquisition issue, when there is one
for rec in tests/data/*.db; do
	[ -f "$rec" ] || continue
	cp "$rec" "$tmp/rec.db"
	tank report --db "$tmp/rec.db" --out "$tmp/rec" >/dev/null 2>"$tmp/err" || {
		cat "$tmp/err"; fail "report of $rec"; }
	check_files "$tmp/rec"
	echo "recorded session $rec: ok"
done
echo "t_report: ok"
