#!/bin/sh
# t_man.sh - the manual pages say what the programs take.  Each list below
# is read from the code, never copied into this test: the subcommands of
# tank (tank_main.c's table) each have a heading in tank.1; every option
# of cli/*.c's getopt_long tables, and every option each subcommand's
# --help prints, is an item (.TP tag) under its subcommand's headings;
# every getenv() of tank's modules is an item under ENVIRONMENT; tankd's
# getopt letters are items under OPTIONS of tankd.8 and the signals
# daemon.c handles items under SIGNALS; every key daq/config.c, the
# vehicle loader (model/vehicle.c's key table, model/aero_vehicle.c) and
# the calibration record parser (calib/calib.c, and the points file's
# "# key = value" headers of calib/calib_fit.c) compare is an item of its
# section in tankd.conf.5, towtank-vehicle.5 and towtank-calib.5, and
# every item there is a key the parser takes (a key removed from the code
# leaves no stale entry).  Then every page renders without a warning
# (groff -man -ww, on the PostScript and the terminal devices; mandoc -T lint and
# lexgrog too where they are installed), has a NAME line whatis can read,
# and says this towtank's VERSION and MAN_DATE (config.mk) in its .TH
# line.  A path make install puts is written PREFIX/share/towtank/... and
# PREFIX explained on a line ".I PREFIX", the placeholders
# scripts/manpaths.awk replaces with the install's paths: any other
# PREFIX, or an installed path written out (/usr/local/share/towtank),
# would be installed as it stands.
set -eu
: "${TOP:=.}" "${BIN:=bin}"
TOP=$(cd "$TOP" && pwd -P)
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
. "$TOP/tests/lib_rig.sh"
rig_tmp t_man
bad=0
fail() { echo "FAIL: $*"; bad=1; }

cd "$TOP"
pages=$(ls cli/*.[1-9] common/*.[1-9] model/*.[1-9] db/*.[1-9] calib/*.[1-9] daq/*.[1-9] \
	report/*.[1-9] 2> /dev/null || true)
for p in cli/tank.1 daq/tankd.8 daq/tankd.conf.5 model/towtank-vehicle.5 calib/towtank-calib.5; do
	[ -f "$p" ] || { echo "FAIL: no manual page $p"; exit 1; }
done

# tags PAGE: one line "SH<TAB>SS<TAB>WORD" for every word of every item
# tag (the line after .TP or .TQ), the page's font escapes and \- undone,
# quotes, commas and '|' taken as blanks
tags() {
	sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\(lq//g' -e 's/\\(rq//g' "$1" | awk '
		/^\.SH / { sh = substr($0, 5); gsub(/"/, "", sh); ss = ""; next }
		/^\.SS / { ss = substr($0, 5); gsub(/"/, "", ss); next }
		/^\.(TP|TQ)/ { tag = 1; next }
		tag && /^\./ {
			tag = 0
			line = $0
			sub(/^\.[A-Z]+ */, "", line)
			gsub(/["|,]/, " ", line)
			n = split(line, w, " ")
			for (i = 1; i <= n; i++)
				print sh "\t" ss "\t" w[i]
			next
		}
		{ tag = 0 }'
}
for p in $pages; do tags "$p" > "$tmp/$(basename "$p").tags"; done

# has_tag TAGS SH SS-PREFIX WORD: WORD is a tag word under section SH (any
# when empty) and a subsection whose heading is SS-PREFIX or starts with
# it and a blank (any when empty)
has_tag() {
	awk -F '\t' -v sh="$2" -v ss="$3" -v w="$4" '
		(sh == "" || $1 == sh) && (ss == "" || $2 == ss || index($2, ss " ") == 1) &&
		    $3 == w { found = 1 }
		END { exit !found }' "$1"
}

# ---- tank(1) ----
t1=$tmp/tank.1.tags
heads=$(sed -n 's/^\.SS "*\([^"]*\)"*$/\1/p' cli/tank.1)
for c in $(sed -n 's/^	{ "\([a-z]*\)", cmd_.*/\1/p' cli/tank_main.c); do
	printf '%s\n' "$heads" | grep -q "^tank $c\( \|$\)" ||
		fail "tank.1 has no heading for the subcommand '$c' (cli/tank_main.c)"
done
# the option tables, by the function they are in: cmd_X is tank X, X_main
# in cmd_calib.c is tank calib X
awk '
	/^[a-z_]+\(/ { fn = $0; sub(/\(.*/, "", fn) }
	/static const struct option/ { inopt = 1; next }
	inopt && /};/ { inopt = 0 }
	inopt && /\{ "/ {
		o = $0; sub(/^[^"]*"/, "", o); sub(/".*/, "", o)
		c = fn
		if (c ~ /^cmd_/) { sub(/^cmd_/, "", c); c = "tank " c }
		else if (c ~ /_main$/ && FILENAME ~ /cmd_calib/) { sub(/_main$/, "", c); c = "tank calib " c }
		else c = "?" fn
		print c "\t" o
	}' cli/*.c > "$tmp/opts"
[ "$(wc -l < "$tmp/opts")" -ge 60 ] || fail "read only $(wc -l < "$tmp/opts") options from cli/*.c"
while IFS='	' read -r c o; do
	[ "$o" = help ] && continue
	case $c in \?*) fail "option --$o is in a table of ${c#?}, which names no subcommand"; continue ;; esac
	has_tag "$t1" COMMANDS "$c" "--$o" ||
		fail "tank.1: --$o is not an item under '$c' (cli/*.c takes it)"
done < "$tmp/opts"
# what each subcommand's --help prints (note and status parse theirs by hand)
for c in $(sed -n 's/^	{ "\([a-z]*\)", cmd_.*/\1/p' cli/tank_main.c); do
	"$BIN/tank" "$c" --help > "$tmp/help" 2>&1 || fail "tank $c --help exited $?"
	for o in $(grep -o -- '--[a-z][a-z0-9-]*' "$tmp/help" | sort -u); do
		[ "$o" = --help ] && continue
		has_tag "$t1" COMMANDS "tank $c" "$o" ||
			fail "tank.1: $o is not an item under 'tank $c' (tank $c --help lists it)"
	done
done
for o in $("$BIN/tank" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u) --help; do
	sed 's/\\-/-/g' cli/tank.1 | grep -q -- "$o" || fail "tank.1 does not mention $o (tank --help)"
done
for v in $(cat cli/*.c common/*.c db/*.c report/*.c calib/*.c model/*.c |
    sed -n 's/.*getenv("\([A-Z_0-9]*\)").*/\1/p' | sort -u); do
	has_tag "$t1" ENVIRONMENT "" "$v" || fail "tank.1: $v is not under ENVIRONMENT (getenv)"
done
for s in 0 1 2; do
	has_tag "$t1" "EXIT STATUS" "" "$s" || fail "tank.1: exit status $s is not under EXIT STATUS"
done

# ---- tankd(8) ----
t8=$tmp/tankd.8.tags
letters=$(sed -n 's/.*getopt(argc, argv, "\([^"]*\)").*/\1/p' daq/tankd_main.c | tr -d ':')
[ -n "$letters" ] || fail "no getopt string in daq/tankd_main.c"
for l in $(printf '%s' "$letters" | sed 's/./& /g'); do
	has_tag "$t8" OPTIONS "" "-$l" || fail "tankd.8: -$l is not an item under OPTIONS (daq/tankd_main.c)"
done
has_tag "$t8" OPTIONS "" --help || fail "tankd.8: --help is not an item under OPTIONS"
for sig in $(sed -n 's/.*\(sigaction\|signal\)(\(SIG[A-Z]*\),.*/\2/p' daq/daemon.c | sort -u); do
	has_tag "$t8" SIGNALS "" "$sig" || fail "tankd.8: $sig is not under SIGNALS (daq/daemon.c handles it)"
done
for v in $(cat daq/*.c db/*.c common/*.c | sed -n 's/.*getenv("\([A-Z_0-9]*\)").*/\1/p' | sort -u); do
	has_tag "$t8" ENVIRONMENT "" "$v" || fail "tankd.8: $v is not under ENVIRONMENT (getenv)"
done
for s in 0 1 2; do
	has_tag "$t8" "EXIT STATUS" "" "$s" || fail "tankd.8: exit status $s is not under EXIT STATUS"
done

# ---- section 5: every key the parser takes is an item of its section ----
# keys_check PAGE.tags SH KEYFILE PAGE: KEYFILE holds "SECTION<TAB>KEY"
# lines; each KEY is a tag word under the subsection [SECTION] of SH, and
# the first word of every tag under SH of PAGE is a KEY of its section
keys_check() {
	[ "$(wc -l < "$3")" -ge 5 ] || fail "$3: read only $(wc -l < "$3") keys from the parser"
	while IFS='	' read -r s k; do
		has_tag "$1" "$2" "[$s]" "$k" || fail "$(basename "$1" .tags): $k is not an item of [$s] (the parser takes it)"
	done < "$3"
	# the first word of each tag line, in its section
	sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' "$4" | awk -v sh="$2" '
		/^\.SH / { cur = substr($0, 5); gsub(/"/, "", cur); ss = ""; next }
		/^\.SS / { ss = substr($0, 5); gsub(/"/, "", ss); next }
		/^\.(TP|TQ)/ { tag = 1; next }
		tag && /^\./ && cur == sh { l = $0; sub(/^\.[A-Z]+ */, "", l); split(l, w, /[ "]/); print ss "\t" w[1] }
		{ tag = 0 }' > "$tmp/doc.keys"
	while IFS='	' read -r ss k; do
		awk -F '\t' -v ss="$ss" -v k="$k" '"[" $1 "]" == ss && $2 == k { f = 1 } END { exit !f }' "$3" ||
			fail "$(basename "$4"): $ss $k is documented but no parser key of that section"
	done < "$tmp/doc.keys"
}

# daq/config.c: SECTION_key() compares strcmp(k, "KEY"); channel_key's are [channel NAME]
awk '
	/^[a-z]+_key\(/ { s = $0; sub(/_key\(.*/, "", s); if (s == "channel") s = "channel NAME" }
	/strcmp\(k, "/ { k = $0; sub(/.*strcmp\(k, "/, "", k); sub(/".*/, "", k); print s "\t" k }
	' daq/config.c | sort -u > "$tmp/conf.keys"
keys_check "$tmp/tankd.conf.5.tags" SECTIONS "$tmp/conf.keys" daq/tankd.conf.5

# model/vehicle.c's key table { "SECTION", "KEY", KK_... }; aero_vehicle.c's
# [wing NAME] and [aero] compare strcmp(key, "KEY")
{
	sed -n 's/.*= { "\([a-z]*\)", "\([a-z0-9_]*\)", KK_.*/\1	\2/p' model/vehicle.c
	awk '
		/^aero_vehicle_wing_key\(/ { s = "wing NAME" }
		/^aero_vehicle_aero_key\(/ { s = "aero" }
		/^}/ { s = "" }
		s != "" && /strcmp\(key, "/ { k = $0; sub(/.*strcmp\(key, "/, "", k); sub(/".*/, "", k); print s "\t" k }
		' model/aero_vehicle.c
} | sort -u > "$tmp/vehicle.keys"
keys_check "$tmp/towtank-vehicle.5.tags" SECTIONS "$tmp/vehicle.keys" model/towtank-vehicle.5

# calib/calib.c rec_handler: [calibration]'s keys before the "[model]"
# comment, [model]'s after it (strcmp and its table of numbers); a cov
# row is any "covN" (its tag cov0 stands for them)
awk '
	/^rec_handler\(/ { s = "calibration" }
	s != "" && /\/\* \[model\] \*\// { s = "model" }
	s != "" && /^}/ { s = "" }
	s != "" && /strcmp\(key, "/ { k = $0; sub(/.*strcmp\(key, "/, "", k); sub(/".*/, "", k); print s "\t" k }
	s == "model" && /\{ "[a-z_0-9]*", offsetof/ { k = $0; sub(/^[^"]*"/, "", k); sub(/".*/, "", k); print s "\t" k }
	s == "model" && /strncmp\(key, "cov", 3\)/ { print s "\tcov0" }
	' calib/calib.c | sort -u > "$tmp/calib.keys"
keys_check "$tmp/towtank-calib.5.tags" "RECORD FORMAT" "$tmp/calib.keys" calib/towtank-calib.5
# the points file's header comments: points_meta's table and input
{
	awk '/^points_meta\(/ { p = 1 } p && /^}/ { p = 0 }
		p && /\{ "[a-z]*", pts->/ { k = $0; sub(/^[^"]*"/, "", k); sub(/".*/, "", k); print k }' calib/calib_fit.c
	echo input
} | sort -u > "$tmp/points.keys"
[ "$(wc -l < "$tmp/points.keys")" -ge 5 ] || fail "read only $(wc -l < "$tmp/points.keys") points-file keys"
for k in $(cat "$tmp/points.keys"); do
	has_tag "$tmp/towtank-calib.5.tags" "POINTS FILE" "" "$k" ||
		fail "towtank-calib.5: '# $k = ' is not an item under POINTS FILE (calib/calib_fit.c takes it)"
done

# ---- every page renders cleanly ----
command -v groff > /dev/null 2>&1 || { echo "FAIL: no groff (Debian package groff-base, scripts/deps)"; exit 1; }
version=$(sed -n 's/^VERSION *= *//p' config.mk)
man_date=$(sed -n 's/^MAN_DATE *= *//p' config.mk)
printf '%s\n' "$man_date" | grep -qx '[0-9]\{4\}-[0-9][0-9]-[0-9][0-9]' ||
	fail "config.mk: MAN_DATE '$man_date' is not YYYY-MM-DD"
for p in $pages; do
	# the typesetter's device knows its fonts (a \fQ passes on the
	# terminal's); the terminal's is what man renders on
	for dev in ps utf8; do
		if ! LC_ALL=C.UTF-8 groff -man -ww -z -T$dev "$p" > "$tmp/groff.err" 2>&1 ||
		    [ -s "$tmp/groff.err" ]; then
			fail "$p: groff -man -ww -T$dev: $(cat "$tmp/groff.err")"
		fi
	done
	if command -v mandoc > /dev/null 2>&1; then
		mandoc -T lint -W warning "$p" > "$tmp/mandoc.err" 2>&1 || fail "$p: mandoc -T lint: $(cat "$tmp/mandoc.err")"
	fi
	if command -v lexgrog > /dev/null 2>&1; then
		lexgrog "$p" > /dev/null 2>&1 || fail "$p: lexgrog cannot read its NAME section"
	fi
	name=$(basename "$p"); sec=${name##*.}; name=${name%.*}
	awk -v n="$name" '/^\.SH NAME/ { getline; sub(/\\-/, "-"); gsub(/\\/, ""); if (index($0, n " - ") == 1) f = 1 } END { exit !f }' "$p" ||
		fail "$p: the line after .SH NAME is not '$name \\- ...'"
	grep -q "^\.TH [A-Z.-]* $sec $man_date \"towtank $version\"" "$p" ||
		fail "$p: its .TH line does not say section $sec, $man_date and towtank $version (config.mk): $(grep '^\.TH' "$p")"
	# the placeholders, and nothing install would leave as it stands
	if grep -n PREFIX "$p" | grep -v '^[0-9]*:\.I PREFIX$' | sed 's|PREFIX/share/towtank||g' | grep PREFIX; then
		fail "$p: PREFIX above is not PREFIX/share/towtank nor a line '.I PREFIX' (scripts/manpaths.awk replaces those only)"
	fi
	if grep -n '/usr/local/share\|/usr/share/towtank' "$p"; then
		fail "$p: an installed path above written out; PREFIX/share/towtank is made the install's"
	fi
done
command -v mandoc > /dev/null 2>&1 || echo "t_man: mandoc not installed: groff's warnings only"
[ "$bad" -eq 0 ] || exit 1
echo "t_man: ok ($(wc -l < "$tmp/opts") tank options, $(cat "$tmp/conf.keys" "$tmp/vehicle.keys" "$tmp/calib.keys" | wc -l) file keys, $(echo $pages | wc -w) pages)"
