#!/bin/sh
# t_report_env.sh - tank report's figures do not depend on who runs it:
# the caller's ~/.gnuplot, the C locale, HOME unset, TMPDIR missing; and
# a PATH without gnuplot is said as gnuplot missing; a gnuplot named
# relative to the working directory is found there.
#
# gnuplot reads ~/.gnuplot (and the system gnuplotrc) before the script: a
# lab user's "set decimalsign ','" or "set grid" changed every figure
# (and "set decimalsign locale" under de_DE read the data as zeros: that
# case is t_env_locale.sh's, it needs the locale); tank runs gnuplot -d.
# Under LC_ALL=C gnuplot warned, once per figure, "iconv failed to convert
# degree sign" (the scripts are UTF-8); tank gives it LC_ALL=C.UTF-8.
# The figures compared are the PNG and SVG ones (the PDFs carry their
# creation time).
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_report_env
cli_session_copy
figs='resistance.png resistance.svg trim.png trim.svg resistance_ship.png trim_ship.svg run_002.png'

# report NAME [ENV...]: tank report of $db into $tmp/NAME with ENV, its
# stderr in $tmp/NAME.err; fails the test if it fails.
report() {
	name=$1
	shift
	env "$@" $tank report --db "$db" --session 1 --out "$tmp/$name" --quiet \
	    > /dev/null 2> "$tmp/$name.err" || fail "report $name ($*): $(cat "$tmp/$name.err")"
}
same_figures() {
	for f in $figs; do
		cmp -s "$tmp/plain/$f" "$tmp/$1/$f" || fail "$1: $f differs from the plain run's"
	done
}

mkdir "$tmp/home"
report plain HOME="$tmp/home" LC_ALL=C.UTF-8

# The C locale: no warning from gnuplot, the same figures.
report c HOME="$tmp/home" LC_ALL=C
grep -q 'gnuplot' "$tmp/c.err" && fail "LC_ALL=C: gnuplot said: $(cat "$tmp/c.err")"
same_figures c

# A user's ~/.gnuplot is not read.
printf 'set decimalsign ","\nset grid\nset key off\n' > "$tmp/home/.gnuplot"
report rc HOME="$tmp/home" LC_ALL=C.UTF-8
same_figures rc

# HOME unset, TMPDIR a directory that is not there.
report nohome -u HOME TMPDIR="$tmp/none"
same_figures nohome

# No gnuplot in PATH: said as such, non-zero, no report directory.
rc=0
env PATH=/nonexistent $tank report --db "$db" --session 1 --out "$tmp/nogp" --quiet \
    > /dev/null 2> "$tmp/nogp.err" || rc=$?
[ "$rc" -ne 0 ] || fail "no gnuplot in PATH: exit 0"
grep -q "gnuplot is missing, no 'gnuplot' in PATH (/nonexistent)" "$tmp/nogp.err" ||
	fail "no gnuplot in PATH said: $(cat "$tmp/nogp.err")"
[ ! -e "$tmp/nogp" ] || fail "no gnuplot in PATH left $tmp/nogp"
# A gnuplot named relative to where tank is run, by TANK_GNUPLOT or by a
# relative PATH entry, is that one: gnuplot runs inside the report's
# directory, and the name was looked up from there, so TANK_GNUPLOT=
# tools/gp failed ('cannot run tools/gp (exit 127): is gnuplot
# installed?', though it was there) and PATH=tools:... silently ran
# another gnuplot.  The wrapper notes that it ran, then is gnuplot.
mkdir "$tmp/rel" "$tmp/rel/tools"
gp=$(command -v gnuplot) || fail "no gnuplot"
printf '#!/bin/sh\necho ran >> "%s/rel/ran"\nexec "%s" "$@"\n' "$tmp" "$gp" > "$tmp/rel/tools/gnuplot"
chmod +x "$tmp/rel/tools/gnuplot"
# the default vehicle as from the tree (a tank outside bin/, ASan's, finds
# none from $tmp/rel, and its figures lack the model's curves)
veh=TOWTANK_VEHICLES=$(cd "$TOP" && pwd)/model/vehicles
(cd "$tmp/rel" && env TANK_GNUPLOT=tools/gnuplot HOME="$tmp/home" "$veh" $tank report --db "$db" \
    --session 1 --out "$tmp/relgp" --quiet > /dev/null 2> "$tmp/relgp.err") ||
	fail "TANK_GNUPLOT=tools/gnuplot: $(cat "$tmp/relgp.err")"
[ -s "$tmp/rel/ran" ] || fail "TANK_GNUPLOT=tools/gnuplot: the wrapper did not run"
same_figures relgp
rm -f "$tmp/rel/ran"
(cd "$tmp/rel" && env PATH="tools:$PATH" HOME="$tmp/home" "$veh" $tank report --db "$db" \
    --session 1 --out "$tmp/relpath" --quiet > /dev/null 2> "$tmp/relpath.err") ||
	fail "PATH=tools:...: $(cat "$tmp/relpath.err")"
[ -s "$tmp/rel/ran" ] || fail "PATH=tools:...: another gnuplot than tools/gnuplot ran"
same_figures relpath
echo "t_report_env: ok"
