#!/bin/sh
# t_man_ranges.sh - the ranges the manual pages give are the programs'.
# t_man.sh checks that every option and key has an item; this checks what
# the item says of its numbers.  Ranges are read from the code or from the
# program's own refusal, never written into this test:
#  - tank's options (and the values tankd checks for session new and run
#    start): an out-of-range value is refused with exit 2 (tank.1, EXIT
#    STATUS), the range the refusal names ("A..B", "between A and B",
#    "above A m/s", "at most N values") is in the option's item of tank.1
#    as "A to B" (the others as the refusal says them), and A and B
#    themselves are not refused as usage errors.  tank.1 said no range for
#    --max-iter, --alpha, --vary, --water-temp, --scale or --duration, nor
#    the speed of sound, and "1 (a line, the default) to 5" for --order.
#  - every numeric key of daq/config.c (get_real, get_int), of
#    model/vehicle.c's key table and of model/aero_vehicle.c (num) has
#    "LO to HI" in its item of tankd.conf.5 or towtank-vehicle.5, the
#    bounds as written in the C source (1.0 as 1, 1L << 30 as 1073741824;
#    a LONG_MAX bound is "from LO").
# A range is found in its item as a whole: "0 to 1" is not said by "0 to
# 10", nor "0 to 255" by "10 to 255" (a bound changed by a digit passed).
# The parse of the C source cannot go blind unseen: it must read one range
# for each range check the file has (calls of get_real/get_int, KK_NUM rows,
# calls of num, counted apart from the parse), each bound a number and each
# key once (a call split over lines left a bound empty, "0 to " found in
# any item; a format change dropped keys while 15 were still read).
set -eu
: "${TOP:=.}" "${BIN:=bin}"
TOP=$(cd "$TOP" && pwd -P)
case $BIN in /*) ;; *) BIN=$TOP/$BIN ;; esac
. "$TOP/tests/lib_rig.sh"
rig_tmp t_man_ranges
bad=0
fail() { echo "FAIL: $*"; bad=1; }
cd "$tmp"

# item PAGE SS OPT: the text of the item whose tag has the word OPT (after
# a heading SS, or one starting with SS and a blank), its macros, font
# escapes and \- undone, on one line; the tags of a .TQ group share the
# text after the last of them
item() {
	sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\&//g' -e 's/\\(lq//g' -e 's/\\(rq//g' "$1" |
	    awk -v ss="$2" -v opt="$3" '
		function words(l,    n, w, i) {
			sub(/^\.[A-Za-z]+ */, "", l)
			gsub(/["|,]/, " ", l)
			n = split(l, w, " ")
			for (i = 1; i <= n; i++)
				if (w[i] == opt)
					return 1
			return 0
		}
		/^\.SS / { cur = substr($0, 5); gsub(/"/, "", cur); on = 0; next }
		/^\.SH / { cur = ""; on = 0; next }
		/^\.(TP|TQ)/ { tag = 1; if ($0 ~ /^\.TP/) on = 0; next }
		tag { tag = 0; if ((cur == ss || index(cur, ss " ") == 1) && words($0)) on = 1; next }
		on {
			l = $0
			sub(/^\.[A-Za-z]+ */, "", l)
			gsub(/"/, "", l)
			text = text " " l
		}
		END { gsub(/  +/, " ", text); print text }'
}

# says TEXT SAID: SAID is in TEXT, not as part of a longer number (no digit,
# point, sign or exponent right before it; no digit, exponent or decimals
# right after it)
says() {
	printf '%s\n' "$1" | awk -v s="$2" '
		{
			t = $0
			off = 0
			while ((i = index(substr(t, off + 1), s)) > 0) {
				p = off + i
				b = p > 1 ? substr(t, p - 1, 1) : " "
				a = substr(t, p + length(s), 2)
				if (b !~ /[0-9.e+-]/ && a !~ /^([0-9e]|\.[0-9])/) {
					found = 1
					exit
				}
				off = p
			}
		}
		END { exit !found }'
}

# ---- tank.1: each option's refusal, its range said in its item ----
cp "$TOP/tests/data/response.csv" .
cp "$TOP/calib/points/lc50n-2026-12-12.csv" pts.csv
{ rig_sim_conf && rig_channels; } > tankd.conf
rig_tankd_start tankd.conf tankd.log tankd.sock
export TANK_SOCKET="$tmp/tankd.sock" TOWTANK_VEHICLES="$TOP/model/vehicles"
"$BIN/tank" session new > /dev/null
n=0
# SUBSECTION|OPTION|ARGUMENTS with @ for the value|a value out of range
while IFS='|' read -r ss opt args badval; do
	n=$((n + 1))
	# shellcheck disable=SC2086
	set -- $args
	cmd=$(for a; do [ "$a" = @ ] && printf '%s ' "$badval" || printf '%s ' "$a"; done)
	# shellcheck disable=SC2086
	if "$BIN/tank" $cmd > out 2> err; then rc=0; else rc=$?; fi
	[ "$rc" -eq 2 ] || { fail "tank $cmd: exited $rc, want 2 (usage): $(cat err)"; continue; }
	num='-*[0-9][0-9.e+-]*'
	if r=$(grep -o -- "$num\.\.$num" err | head -1) && [ -n "$r" ]; then
		lo=${r%%..*} hi=${r#*..} said="$lo to $hi"
	elif r=$(grep -o -- "between $num and $num" err | head -1) && [ -n "$r" ]; then
		lo= hi= said=$r
	elif r=$(grep -o -- "above $num m/s" err | head -1) && [ -n "$r" ]; then
		lo= hi= said=$r
	elif r=$(grep -o -- "at most $num values" err | head -1) && [ -n "$r" ]; then
		lo= hi= said=$r
	else
		fail "tank $cmd: the refusal names no range: $(cat err)"; continue
	fi
	text=$(item "$TOP/cli/tank.1" "$ss" "$opt")
	[ -n "$text" ] || { fail "tank.1: no item $opt under '$ss'"; continue; }
	says "$text" "$said" ||
		fail "tank.1: $ss $opt does not say '$said' (tank $cmd: $(cat err)); it says:$text"
	# the bounds themselves are taken (not a usage error)
	for v in $lo $hi; do
		# shellcheck disable=SC2086
		set -- $args
		cmd=$(for a; do [ "$a" = @ ] && printf '%s ' "$v" || printf '%s ' "$a"; done)
		# shellcheck disable=SC2086
		if "$BIN/tank" $cmd > out 2> err; then rc=0; else rc=$?; fi
		[ "$rc" -ne 2 ] || fail "tank $cmd: the bound $v refused as a usage error: $(cat err)"
		# a run started at a bound ends before the next probe
		case $cmd in "run start"*) [ "$rc" -ne 0 ] || "$BIN/tank" run stop > /dev/null 2>&1 || : ;; esac
	done
done <<EOF
tank monitor|--interval|monitor --once --interval @|0.049
tank aero|--aspect-ratio|aero --aspect-ratio @|0.01
tank aero|--reynolds|aero --reynolds @|99
tank aero|--alpha|aero --alpha @|0:45:1
tank predict|--max-iter|predict --speed 3 --max-iter @|0
tank predict|--fn|predict --speed @|341
tank predict|--vary|predict --speed 3 --vary @|hull.mass_kg=1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33
tank calib fit|--order|calib fit pts.csv --instrument lc50n --out x.cal --force --order @|0
tank session new|--water-temp|session new --water-temp @|41
tank session new|--scale|session new --scale @|0
tank run start|--duration|run start --zero --duration @|0
EOF
[ "$n" -eq 11 ] || fail "read $n probes, not 11"
rig_tankd_stop

# ---- section 5: a key's range in the code is its item's ----
# norm N: a C literal as the page writes it
norm() {
	case $1 in
	"1L << 30") echo 1073741824 ;;
	*.0) echo "${1%.0}" ;;
	*) echo "$1" ;;
	esac
}
# check PAGE SITES: lines "SECTION<TAB>KEY<TAB>LO<TAB>HI" on stdin, one for
# each of the SITES range checks the source has
check() {
	k=0 seen='|'
	while IFS='	' read -r s key lo hi; do
		k=$((k + 1))
		lo=$(norm "$lo") hi=$(norm "$hi")
		case $lo in '' | *[!0-9.e+-]*) fail "$1: [$s] $key: low bound '$lo' read from the code is no number"; continue ;; esac
		case $hi in LONG_MAX) ;; '' | *[!0-9.e+-]*) fail "$1: [$s] $key: high bound '$hi' read from the code is no number"; continue ;; esac
		case $s$key in '' | *[!a-zA-Z0-9_\ ]*) fail "$1: section '$s' key '$key' read from the code"; continue ;; esac
		case $seen in *"|[$s] $key|"*) fail "$1: [$s] $key read twice from the code (a key's test not seen)"; continue ;; esac
		seen="${seen}[$s] $key|"
		text=$(item "$TOP/$1" "[$s]" "$key")
		[ -n "$text" ] || { fail "$1: no item $key in [$s]"; continue; }
		if [ "$hi" = LONG_MAX ]; then said="from $lo"; else said="$lo to $hi"; fi
		says "$text" "$said" ||
			fail "$1: [$s] $key does not say '$said' (the parser's range); it says:$text"
	done
	if [ "$2" -eq 0 ] || [ "$k" -ne "$2" ]; then
		fail "$1: read $k ranges from the code, which has $2 range checks: the parse no longer sees them all"
	fi
}
# daq/config.c: in SECTION_key(), strcmp(k, "KEY") then get_real/get_int(v, NAME, LO, HI, ...)
awk '
	/^[a-z]+_key\(/ { s = $0; sub(/_key\(.*/, "", s); if (s == "channel") s = "channel NAME" }
	/strcmp\(k, "/ { k = $0; sub(/.*strcmp\(k, "/, "", k); sub(/".*/, "", k) }
	/get_(real|int)\(v, / {
		l = $0; sub(/.*get_(real|int)\(v, [^,]*, /, "", l)
		split(l, a, /, */)
		print s "\t" k "\t" a[1] "\t" a[2]
		# its name is "SECTION.KEY" where it is a literal: a key read stale says so
		n = $0; sub(/.*get_(real|int)\(v, /, "", n); sub(/,.*/, "", n)
		if (n ~ /^"/ && n != "\"" s "." k "\"") print "name " n " under " s "." k > "/dev/stderr"
	}' "$TOP/daq/config.c" > conf.ranges 2> conf.stale
[ ! -s conf.stale ] || fail "daq/config.c: the key read is not the call's: $(cat conf.stale)"
# a call of get_real/get_int (not the definitions at the line's start, nor "get_int()")
check daq/tankd.conf.5 "$(grep -cE '[^[:alnum:]_]get_(real|int)\([^)]' "$TOP/daq/config.c" || :)" \
    < conf.ranges
# model/vehicle.c's table and model/aero_vehicle.c's num(key, value, LO, HI, ...)
{
	sed -n 's/.*= { "\([a-z]*\)", "\([a-z0-9_]*\)", KK_NUM, \([^,]*\), \([^ ]*\) }.*/\1	\2	\3	\4/p' \
	    "$TOP/model/vehicle.c"
	awk '
		/^aero_vehicle_wing_key\(/ { s = "wing NAME" }
		/^aero_vehicle_aero_key\(/ { s = "aero" }
		/^}/ { s = "" }
		s != "" && /strcmp\(key, "/ { k = $0; sub(/.*strcmp\(key, "/, "", k); sub(/".*/, "", k) }
		s != "" && /num\(key, value, / {
			l = $0; sub(/.*num\(key, value, /, "", l)
			split(l, a, /, */)
			print s "\t" k "\t" a[1] "\t" a[2]
		}' "$TOP/model/aero_vehicle.c"
} > vehicle.ranges
# vehicle.c: KK_NUM but in its enum's definition; aero_vehicle.c: a call of num (not "num()")
sites=$(($(grep -E '[^[:alnum:]_]KK_NUM([^[:alnum:]_]|$)' "$TOP/model/vehicle.c" |
    grep -vc '^enum key_kind' || :) + $(grep -cE '[^[:alnum:]_]num\([^)]' "$TOP/model/aero_vehicle.c" || :)))
check model/towtank-vehicle.5 "$sites" < vehicle.ranges
[ "$bad" -eq 0 ] || exit 1
echo "t_man_ranges: ok ($n tank options, $(cat conf.ranges vehicle.ranges | wc -l) file keys)"
