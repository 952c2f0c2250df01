#!/bin/sh
# t_install.sh - a lab's towtank as `make install` leaves it, run away from
# the source tree.  make install PREFIX=$tmp/p (with the binaries already
# built: -o all) puts exactly the programs, the example config, the
# default vehicle, the calibration records with their points and the
# manual pages in PREFIX/share/man/manN, where man -M finds them; the
# example's calib_dir names the records as installed under that PREFIX (it
# said /usr/local's whatever the PREFIX, so tankd -n refused the example
# of a PREFIX=/usr install), and it documents every key tankd.conf takes;
# the installed tank finds its default vehicle and gives the tree's
# prediction; the installed tankd, on the example turned to the sim,
# records a run that the installed tank reports on, and the installed tank
# calib finds the installed records as it finds the vehicle, next to the
# binary (it looked only under the PREFIX compiled in); with strace on the
# machine, nothing of the source tree or of SHARED is opened.  make
# uninstall then removes what it installed and keeps a lab's own
# calibration record in the installed calib/ (tankd's default calib_dir):
# it removed the whole share/towtank directory.  A lab's own record of a
# shipped id (its fit, --force) is kept by make install (which put the
# demo's over it) and by make uninstall (which removed it).  It removes the
# directories make install made once they are empty (it left PREFIX/bin
# and PREFIX/share), and none that was there before.  The installed
# manual pages name this install's paths (they said PREFIX/...).  A
# DESTDIR stage holds no list of directories (it held an empty one, which
# replaced a plain install's).  The PREFIX has a space and a '&' (both
# broke make install).
set -eu
: "${TOP:=.}" "${BIN:=bin}" "${SHARED:=../shared}"
TOP=$(cd "$TOP" && pwd -P)
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
src_bin=$BIN
. "$TOP/tests/lib_rig.sh"
rig_tmp t_install
fail() { echo "FAIL: $*"; exit 1; }
# make as a lab runs it: not with the options of the make that runs this
# test (make SANITIZE=... test passes them down in MAKEFLAGS).
unset MAKEFLAGS MFLAGS MAKEOVERRIDES MAKELEVEL BUILD SANITIZE OPT TOWTANK_VEHICLES TANK_CALIB_DIR \
	TANK_DB TANK_SOCKET
# a PREFIX with a space and sed's '&': install -d made a directory of the
# second word in the source tree and the example's calib_dir took the
# match for the '&'; every path below is quoted
P="$tmp/lab p&q"
S=$P/share/towtank
make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install: $(cat "$tmp/make.out")"

# exactly these files
{
	echo bin/tank
	echo bin/tankd
	echo share/towtank/installed-dirs
	echo share/towtank/tankd.conf.example
	for f in "$TOP"/model/vehicles/*.ini; do echo "share/towtank/vehicles/${f##*/}"; done
	for f in "$TOP"/calib/*.cal; do echo "share/towtank/calib/${f##*/}"; done
	for f in "$TOP"/calib/points/*.csv; do echo "share/towtank/calib/points/${f##*/}"; done
	for f in "$TOP"/cli/*.[1-9] "$TOP"/common/*.[1-9] "$TOP"/model/*.[1-9] "$TOP"/db/*.[1-9] \
	    "$TOP"/calib/*.[1-9] "$TOP"/daq/*.[1-9] "$TOP"/report/*.[1-9]; do
		[ -f "$f" ] && echo "share/man/man${f##*.}/${f##*/}"
	done
} | LC_ALL=C sort > "$tmp/want"
(cd "$P" && find . -type f | sed 's|^\./||' | LC_ALL=C sort) > "$tmp/got"
cmp -s "$tmp/want" "$tmp/got" || fail "installed files differ from the list: $(diff "$tmp/want" "$tmp/got")"
# the manual pages, where man looks for them under this PREFIX
for p in tank.1 tankd.8 tankd.conf.5 towtank-vehicle.5 towtank-calib.5; do
	[ -f "$P/share/man/man${p##*.}/$p" ] || fail "make install did not install the manual page $p"
	if command -v man > /dev/null 2>&1; then
		man -M "$P/share/man" -w "${p##*.}" "${p%.*}" > "$tmp/man.out" 2>&1 ||
			fail "man -M PREFIX/share/man does not find $p: $(cat "$tmp/man.out")"
	fi
done
# the pages name this install's paths: the source pages' PREFIX/share/towtank
# and ".I PREFIX" placeholders (t_man.sh) made $S and $P, as roff text that
# renders without a warning and reads as the path (the blank and the '&'
# of this PREFIX too; .IR joins its arguments without blanks).  They said
# PREFIX literally.
M=$P/share/man
if grep -n PREFIX "$M"/man*/*; then
	fail "an installed manual page names PREFIX (above), not this install's paths"
fi
# page PAGE x|in TEXT: PAGE as man shows it (a paragraph one long line, an
# item's tag a line of its own) has the line TEXT (x) or TEXT in a line (in)
page() {
	LC_ALL=C.UTF-8 groff -man -ww -Tutf8 -P-cbou -rLL=400n -rHY=0 "$M/$1" 2> "$tmp/groff.err" |
		sed -e 's/^ *//' -e 's/ *$//' > "$tmp/page.txt"
	[ ! -s "$tmp/groff.err" ] || fail "installed $1: groff -man -ww: $(cat "$tmp/groff.err")"
	grep -q${2%in}F -- "$3" "$tmp/page.txt" ||
		fail "installed $1 does not say '$3': $(grep -F 'towtank' "$tmp/page.txt")"
}
if command -v groff > /dev/null 2>&1; then
	page man1/tank.1 in "$P is where make install put towtank"
	page man1/tank.1 x "$S/vehicles/aamv.ini"
	page man1/tank.1 x "--vehicle $S/vehicles/aamv.ini"
	page man1/tank.1 x "$S/calib/ID.cal"
	page man8/tankd.8 in "installed as $S/tankd.conf.example."
	page man8/tankd.8 x "$S/calib/ID.cal"
	page man5/tankd.conf.5 in "default $S/calib (the directory compiled in)"
	page man5/tankd.conf.5 x "$S/tankd.conf.example"
	page man5/towtank-vehicle.5 x "$S/vehicles/aamv.ini"
	page man5/towtank-calib.5 in "default $S/calib)."
	page man5/towtank-calib.5 x "$S/calib/points/"
fi
# the directories it made, PREFIX too ($tmp was there), for make uninstall
printf '%s\n' "$P" "$P/bin" "$P/share" "$S" "$S/calib" "$S/calib/points" "$S/vehicles" \
	"$P/share/man" "$P/share/man/man1" "$P/share/man/man5" "$P/share/man/man8" |
	LC_ALL=C sort > "$tmp/want"
cmp -s "$tmp/want" "$S/installed-dirs" || fail "installed-dirs: $(diff "$tmp/want" "$S/installed-dirs")"

# the example's calib_dir is this install's, and the example names every key
ex=$S/tankd.conf.example
grep -qx "calib_dir = $S/calib" "$ex" || fail "installed example: $(grep -n '^calib_dir' "$ex")"
for k in $(sed -n 's/.*strcmp(k, "\([a-z0-9_]*\)").*/\1/p' "$TOP/daq/config.c" | sort -u); do
	grep -q "^$k = " "$ex" || fail "the example config does not document key $k (daq/config.c takes it)"
done

# run from elsewhere, with the installed programs only
mkdir -p "$tmp/run" "$tmp/db" "$tmp/sock" "$tmp/etc"
cd "$tmp/run"
BIN=$P/bin
sed -e "s|^database = .*|database = $tmp/db/tank.db|" -e "s|^socket = .*|socket = $tmp/sock/tankd.sock|" \
	-e 's|^group = .*|group =|' "$ex" > "$tmp/etc/comedi.conf"
# tankd -n opens the board last: with no board here, the one refusal
# left is the device's, at its line
if "$BIN/tankd" -n -f "$tmp/etc/comedi.conf" 2> "$tmp/n.err" && [ ! -e /dev/comedi0 ]; then
	fail "tankd -n on the installed example passed with no /dev/comedi0"
fi
[ -e /dev/comedi0 ] || grep -qx "tankd: $tmp/etc/comedi.conf:$(grep -n '^device = ' "$ex" | cut -d: -f1): daq.device: /dev/comedi0: comedi_open: No such file or directory" "$tmp/n.err" ||
	fail "tankd -n on the installed example (database, socket and group moved): $(cat "$tmp/n.err")"

trace() { "$@"; }
# LeakSanitizer cannot run under ptrace ("LeakSanitizer has encountered a
# fatal error" and exit 1 in the sanitizer suite), so a traced program is
# run without it; the same programs run untraced elsewhere in the suite
if command -v strace > /dev/null 2>&1; then
	trace() {
		ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
		    strace -f -qq -e trace=open,openat,execve -o "$tmp/strace.$$.$(date +%s%N)" "$@"
	}
fi
trace "$BIN/tank" predict --scale model --csv > "$tmp/etc/response.csv" 2> "$tmp/p.err" ||
	fail "installed tank predict: $(cat "$tmp/p.err")"
"$src_bin/tank" predict --vehicle "$TOP/model/vehicles/aamv.ini" --scale model --csv > "$tmp/tree.csv"
cmp -s "$tmp/etc/response.csv" "$tmp/tree.csv" ||
	fail "installed tank predict's default vehicle gives another prediction than the tree's aamv.ini"

# the example turned to the sim: a zero record and a run, then the report
sed -e 's|^source = .*|source = sim|' -e 's|^time_scale = .*|time_scale = 200|' \
	-e 's|^calib_max_age_days = .*|calib_max_age_days = 0|' "$tmp/etc/comedi.conf" > "$tmp/etc/tankd.conf"
sock=$tmp/sock/tankd.sock
rig_tankd_start "$tmp/etc/tankd.conf" "$tmp/tankd.log" "$sock"
"$BIN/tank" session new --socket "$sock" --vehicle "$S/vehicles/aamv.ini" > /dev/null
"$BIN/tank" run start --socket "$sock" --zero --duration auto > /dev/null
"$BIN/tank" run wait --socket "$sock" > /dev/null
"$BIN/tank" run start --socket "$sock" --speed 3 --duration auto > /dev/null
"$BIN/tank" run wait --socket "$sock" > "$tmp/wait.out"
grep -q '^run 2 ok' "$tmp/wait.out" || fail "the installed tankd's run: $(cat "$tmp/wait.out")"
rig_tankd_stop || true
trace "$BIN/tank" report --db "$tmp/db/tank.db" --out "$tmp/rep" --quiet > /dev/null 2> "$tmp/r.err" ||
	fail "installed tank report: $(cat "$tmp/r.err")"
[ -s "$tmp/rep/report.html" ] && [ "$(wc -l < "$tmp/rep/comparison.csv")" -eq 2 ] ||
	fail "installed tank report: $(ls "$tmp/rep")"
for f in "$tmp"/strace.*; do
	[ -e "$f" ] || continue
	sh_top=$(cd "$TOP" && pwd -P)
	sh_shared=$(cd "$TOP" && cd "$SHARED" 2>/dev/null && pwd -P || echo "$SHARED")
	if grep -v ENOENT "$f" | grep -F -e "\"$sh_top/" -e "\"$sh_shared/"; then
		fail "an installed program opened the source tree or SHARED (above)"
	fi
done

# the installed tank calib finds the installed records next to it, as it
# finds the default vehicle (these binaries were built for another PREFIX,
# as a staged or moved tree is): a record only there must be listed
cp "$TOP/calib/lc50n-2026-12-12.cal" "$S/calib/lab-2026-12-14.cal"
sed -i 's/^id = .*/id = lab-2026-12-14/' "$S/calib/lab-2026-12-14.cal"
"$BIN/tank" calib list > "$tmp/list" 2> "$tmp/list.err" || fail "installed tank calib list: $(cat "$tmp/list.err")"
grep -q '^lab-2026-12-14 ' "$tmp/list" || fail "installed tank calib list, not the installed records: $(cat "$tmp/list")"
"$BIN/tank" calib show lab-2026-12-14 > /dev/null 2> "$tmp/list.err" ||
	fail "installed tank calib show: $(cat "$tmp/list.err")"

# a lab's own fit of a shipped id (its --force is the lab's to give): make
# install again keeps it, saying so, where it put the demo's record over
# it, and installs the others, the same, without a word
lc=$S/calib/lc50n-2026-12-12.cal
"$BIN/tank" calib fit "$S/calib/points/lc50n-2026-12-12.csv" --instrument lc50n --out "$lc" \
	--operator "our lab" --force > /dev/null 2> "$tmp/fit.err" || fail "installed tank calib fit: $(cat "$tmp/fit.err")"
cmp -s "$lc" "$TOP/calib/lc50n-2026-12-12.cal" && fail "the lab's fit is the shipped record: no test"
cp "$lc" "$tmp/lab.cal"
make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install again: $(cat "$tmp/make.out")"
cmp -s "$lc" "$tmp/lab.cal" || fail "make install again overwrote the lab's record $lc"
grep -qF "make install: kept $lc: it differs from the shipped calib/lc50n-2026-12-12.cal" "$tmp/make.out" ||
	fail "make install again did not say it kept $lc: $(cat "$tmp/make.out")"
[ "$(grep -c 'kept' "$tmp/make.out")" -eq 1 ] || fail "make install again kept more: $(cat "$tmp/make.out")"
for f in "$TOP"/calib/*.cal "$TOP"/calib/points/*.csv; do
	case $f in */lc50n-2026-12-12.cal) continue ;; esac
	cmp -s "$f" "$S/${f#"$TOP"/}" || fail "make install again: $S/${f#"$TOP"/} is not the shipped one"
done

# uninstall keeps a lab's own records, its fit of a shipped id too (and
# removes the manual pages with the rest)
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
[ -f "$S/calib/lab-2026-12-14.cal" ] || fail "make uninstall removed a lab's record in $S/calib"
grep -q "kept $S/calib" "$tmp/un.out" || fail "make uninstall did not say it kept $S/calib: $(cat "$tmp/un.out")"
cmp -s "$lc" "$tmp/lab.cal" || fail "make uninstall removed the lab's record $lc"
grep -qF "make uninstall: kept $lc: it differs from the shipped calib/lc50n-2026-12-12.cal" "$tmp/un.out" ||
	fail "make uninstall did not say it kept $lc: $(cat "$tmp/un.out")"
left=$(cd "$P" && find . -type f | sed 's|^\./||' | LC_ALL=C sort | tr '\n' ' ')
[ "$left" = "share/towtank/calib/lab-2026-12-14.cal share/towtank/calib/lc50n-2026-12-12.cal share/towtank/installed-dirs " ] ||
	fail "after make uninstall: $left"
# and the directories it made that are empty now (it left bin/ and share/
# behind); those kept stay listed, and go once the lab's record has gone
left=$(cd "$P" && find . -type d | sed 's|^\./||' | LC_ALL=C sort | tr '\n' ' ')
[ "$left" = ". share share/towtank share/towtank/calib " ] || fail "directories after make uninstall: $left"
rm "$S/calib/lab-2026-12-14.cal" "$lc"
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
[ ! -e "$P" ] || fail "make uninstall, the lab's record gone, left: $(cd "$P" && find .)"

# a lab's records as symlinks (its own store, maybe a share) are the
# lab's: make install replaced a link to a copy of the shipped record by
# a file (its cmp followed the link and found them the same), and make
# uninstall removed a link whose target was away (the share not mounted:
# -e was false), which make install had kept
P="$tmp/lab links"
S=$P/share/towtank
make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install (links): $(cat "$tmp/make.out")"
mkdir "$tmp/store"
cp "$TOP/calib/lc50n-2026-12-12.cal" "$tmp/store/same.cal"
ln -sf "$tmp/store/same.cal" "$S/calib/lc50n-2026-12-12.cal"
ln -sf "$tmp/store/away.cal" "$S/calib/incl15-2026-12-12.cal"
for m in install uninstall; do
	make -s -C "$TOP" -o all $m PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
		fail "make $m (links): $(cat "$tmp/make.out")"
	[ "$(readlink "$S/calib/lc50n-2026-12-12.cal")" = "$tmp/store/same.cal" ] ||
		fail "make $m replaced or removed the lab's link to a copy of the shipped record: $(ls -l "$S/calib")"
	[ "$(readlink "$S/calib/incl15-2026-12-12.cal")" = "$tmp/store/away.cal" ] ||
		fail "make $m removed the lab's link whose target is away: $(ls -l "$S/calib" 2>&1)"
	[ "$(grep -c "make $m: kept $S/calib/.*: a symlink, the lab's" "$tmp/make.out")" -eq 2 ] ||
		fail "make $m did not say it kept both links: $(cat "$tmp/make.out")"
done
cmp -s "$tmp/store/same.cal" "$TOP/calib/lc50n-2026-12-12.cal" || fail "make install wrote through the lab's link"
rm "$S/calib/lc50n-2026-12-12.cal" "$S/calib/incl15-2026-12-12.cal"
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
[ ! -e "$P" ] || fail "make uninstall, the lab's links gone, left: $(cd "$P" && find .)"

# a PREFIX that was there keeps what was there: an empty bin/ and a share/
# with a lab's file; make uninstall takes only what make install made
P=$tmp/pre
mkdir -p "$P/bin" "$P/share/doc"
echo lab > "$P/share/doc/lab.txt"
make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install (PREFIX there): $(cat "$tmp/make.out")"
printf '%s\n' "$P/share/man" "$P/share/man/man1" "$P/share/man/man5" "$P/share/man/man8" \
	"$P/share/towtank" "$P/share/towtank/calib" "$P/share/towtank/calib/points" \
	"$P/share/towtank/vehicles" > "$tmp/want"
cmp -s "$tmp/want" "$P/share/towtank/installed-dirs" ||
	fail "installed-dirs (PREFIX there): $(diff "$tmp/want" "$P/share/towtank/installed-dirs")"
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
left=$(cd "$P" && find . | sed 's|^\./||' | LC_ALL=C sort | tr '\n' ' ')
[ "$left" = ". bin share share/doc share/doc/lab.txt " ] || fail "make uninstall (PREFIX there) left: $left"
# A package's stage (DESTDIR) lists no directories and holds no
# installed-dirs: its directories say nothing of the system the package
# is installed on, whose package manager owns those it makes.  The stage
# had an empty list, which the package put over the list of an earlier
# plain make install on that system, so make uninstall there left that
# install's directories.  Here: a plain install makes all of $P, the
# package staged for the same PREFIX is copied over it (as a package
# manager does), and make uninstall still removes all of $P.  Without the
# plain install, uninstall after the package removes its files and
# share/towtank, and leaves the other directories to the package manager.
P=$tmp/pkg
S=$P/share/towtank
make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install (then a package): $(cat "$tmp/make.out")"
(cd "$P" && find . -type f | sed 's|^\./||' | grep -v '^share/towtank/installed-dirs$' | LC_ALL=C sort) > "$tmp/want"
make -s -C "$TOP" -o all install PREFIX="$P" DESTDIR="$tmp/stage" BIN="$src_bin" > "$tmp/make.out" 2>&1 ||
	fail "make install DESTDIR: $(cat "$tmp/make.out")"
(cd "$tmp/stage$P" && find . -type f | sed 's|^\./||' | LC_ALL=C sort) > "$tmp/got"
cmp -s "$tmp/want" "$tmp/got" ||
	fail "make install DESTDIR: the stage's files are not a plain install's but installed-dirs: $(diff "$tmp/want" "$tmp/got")"
# the staged pages name where the package runs, not the stage
grep -nF "$tmp/stage" "$tmp/stage$P"/share/man/man*/* && fail "a staged manual page names the stage (above)"
grep -q "^\.I $tmp/pkg$" "$tmp/stage$P/share/man/man1/tank.1" ||
	fail "the staged tank.1 does not name PREFIX $P: $(grep -n '^\.I /' "$tmp/stage$P/share/man/man1/tank.1")"
cp -R "$tmp/stage$P/." "$P/"
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
[ ! -e "$P" ] || fail "make uninstall after a package over a plain install left: $(cd "$P" && find . | tr '\n' ' ')"
mkdir "$P"
cp -R "$tmp/stage$P/." "$P/"
make -s -C "$TOP" -o all uninstall PREFIX="$P" > "$tmp/un.out" 2>&1 || fail "make uninstall: $(cat "$tmp/un.out")"
left=$(cd "$P" && find . | sed 's|^\./||' | LC_ALL=C sort | tr '\n' ' ')
[ "$left" = ". bin share share/man share/man/man1 share/man/man5 share/man/man8 " ] ||
	fail "make uninstall after a package alone left: $left"
# a PREFIX with a tab: roff has no text for it (the installed pages named
# it, with groff's "tab character in unquoted macro argument"), so make
# install refuses it, naming PREFIX, before it installs anything
P=$(printf '%s/tab\tp' "$tmp")
if make -s -C "$TOP" -o all install PREFIX="$P" BIN="$src_bin" > "$tmp/make.out" 2>&1; then
	fail "make install took a PREFIX with a tab"
fi
grep -q 'make install: PREFIX holds a tab or a newline' "$tmp/make.out" ||
	fail "make install (a tab in PREFIX) did not say why: $(cat "$tmp/make.out")"
[ ! -e "$P" ] || fail "make install (a tab in PREFIX) installed: $(cd "$P" && find . | tr '\n' ' ')"
echo "t_install: ok"
