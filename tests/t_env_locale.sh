#!/bin/sh
# t_env_locale.sh - tank and tankd in a comma-decimal locale (de_DE.UTF-8,
# fr_FR.UTF-8, each where it is generated; `scripts/deps locales` makes
# them; skipped, saying so, where neither is): with LANG and LC_ALL set,
# every number reads and prints with a point, byte for byte as in the C
# locale: tank predict --csv, tank export, tank runs, tank calib fit (its
# record and its summary), calib show and list, tankd -n on a
# configuration of fractional values, and tank report's tables and
# figures, also under a ~/.gnuplot that says "set decimalsign locale" (the
# user's init file is not read: before, gnuplot read the data blocks'
# 0.0023 as 0 and drew R/W flat at zero on comma ticks).  The figures
# compared are the PNG and SVG ones (the PDFs carry their creation time).
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
locs=
for l in de_DE fr_FR; do
	locale -a 2>/dev/null | grep -qix "$l.utf-\{0,1\}8" && locs="$locs $l.UTF-8"
done
[ -n "$locs" ] || {
	echo "no de_DE.UTF-8 nor fr_FR.UTF-8 locale (scripts/deps locales makes them): skipped"
	exit 77
}
cli_tmp t_env_locale
cli_session_copy
case $BIN in /*) tankd=$BIN/tankd ;; *) tankd=$TOP/$BIN/tankd ;; esac
figs='resistance.png resistance.svg trim.png trim.svg resistance_ship.png resistance_ship.svg trim_ship.png trim_ship.svg run_002.png run_004.png'
tables='runs.csv comparison.csv'

# outputs DIR LOCALE: every output above into DIR, under LANG=LC_ALL=LOCALE.
outputs() {
	d=$1 L=$2
	mkdir -p "$d/home" "$d/cal"
	printf 'set decimalsign locale\n' > "$d/home/.gnuplot"
	cp "$db" "$d/s.db"
	run() {
		_out=$1
		shift
		env HOME="$d/home" LANG="$L" LC_ALL="$L" "$@" > "$d/$_out.raw" 2> "$d/$_out.err" ||
			fail "$L: $* exited $?: $(cat "$d/$_out.err")"
		# the directory is each locale's own: DIR in what is compared
		sed "s|$d|DIR|g" "$d/$_out.raw" > "$d/$_out"
	}
	run predict.csv $tank predict --csv --fn 0.5:4:0.25
	run predict.txt $tank predict --speeds 0.5:6:0.5
	run export.csv $tank export --run 4 --csv --db "$d/s.db"
	run runs.txt $tank runs --db "$d/s.db"
	run fit.txt $tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n \
	    --date 2026-12-12 --operator t --max-residual 0.05 --out "$d/cal/lc50n.cal"
	grep -v '^fitted_by' "$d/cal/lc50n.cal" > "$d/lc50n.cal"
	run show.txt $tank calib show lc50n --dir "$d/cal"
	run list.txt $tank calib list --dir "$d/cal"
	run tankd.txt "$tankd" -n -f "$tmp/tankd.conf"
	run report.txt $tank report --db "$d/s.db" --session 1 --out "$d/report" --quiet
}

# a configuration of fractional values, each read with a point
cp tests/data/response.csv "$tmp/"
. "$TOP/tests/lib_rig.sh"
{ rig_sim_conf rate_hz=312.5 commit_interval_s=0.25 buffer_s=2.5 time_scale=12.5 \
    database="$tmp/tank.db" socket="$tmp/tankd.sock" zero_s=0.75 && rig_channels; } > "$tmp/tankd.conf"
sed -i "s|^response = response.csv|response = $tmp/response.csv|" "$tmp/tankd.conf"

outputs "$tmp/C" C
for f in predict.csv export.csv fit.txt lc50n.cal; do
	grep -q '[0-9]\.[0-9]' "$tmp/C/$f" || fail "C: $f holds no decimal point"
done
for L in $locs; do
	outputs "$tmp/$L" "$L"
	for f in predict.csv predict.txt export.csv runs.txt fit.txt lc50n.cal show.txt list.txt \
	    tankd.txt.err; do
		cmp -s "$tmp/C/$f" "$tmp/$L/$f" || fail "$L: $f differs from C's:
$(diff "$tmp/C/$f" "$tmp/$L/$f" | head -n 6)"
	done
	grep -q 'configuration OK' "$tmp/$L/tankd.txt.err" || fail "$L: tankd -n: $(cat "$tmp/$L/tankd.txt.err")"
	[ ! -s "$tmp/$L/report.txt.err" ] || fail "$L: report said: $(cat "$tmp/$L/report.txt.err")"
	for f in $tables $figs; do
		cmp -s "$tmp/C/report/$f" "$tmp/$L/report/$f" ||
			fail "$L (and a ~/.gnuplot with set decimalsign locale): report's $f differs from C's"
	done
done
echo "t_env_locale: ok ($locs)"
