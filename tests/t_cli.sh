#!/bin/sh
# t_cli.sh - the tank command's front door: --version, --help, unknown
# commands and missing arguments exit with the documented statuses.
set -u
: "${BIN:=bin}"
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

out=$("$BIN/tank" --version) || fail "--version exited $?"
echo "$out" | grep -Eq '^towtank [0-9]+\.[0-9]+\.[0-9]+ ' || fail "--version printed '$out'"

"$BIN/tank" --help | grep -q 'predict' || fail "--help does not list predict"

"$BIN/tank" frobnicate >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "unknown command exited $rc, want 2"
grep -q "unknown command 'frobnicate'" "$tmp/err" || fail "unknown command message: $(cat "$tmp/err")"

"$BIN/tank" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "no command exited $rc, want 2"
# --socket=PATH reaches PATH (tank note once sent "--socket=PATH ..." as the
# note's text to the default daemon; tank status refused it as usage)
"$BIN/tank" note --socket="$tmp/none.sock" calm water >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "note --socket=: exited $rc, want 1"
grep -qF "cannot reach tankd at $tmp/none.sock" "$tmp/err" || fail "note --socket=: $(cat "$tmp/err")"
"$BIN/tank" status --socket="$tmp/none.sock" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] || fail "status --socket=: exited $rc, want 1"
grep -qF "cannot reach tankd at $tmp/none.sock" "$tmp/err" || fail "status --socket=: $(cat "$tmp/err")"

# A required option left out is a usage error, as tank export without --run
# is: tank run start with neither --speed nor --zero exited 1 (tankd's "a
# run needs speed=V", or no tankd to ask); it asks nothing now.
"$BIN/tank" run start --socket "$tmp/none.sock" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "run start without --speed exited $rc, want 2"
grep -q '^usage: tank run start --speed V|--zero ' "$tmp/err" ||
	fail "run start without --speed: no usage line: $(cat "$tmp/err")"
# Each of tank run's options is one sub-command's (tank.1 lists it under
# it): given to another it is a usage error, before the socket is tried.
# 'run wait --abort' exited 1 on tankd's "unknown key 'status'" (here: on
# no tankd), 'run stop --speed 3' and 'run start --abort' dropped theirs.
for c in "wait --abort|--abort is run stop's" "start --zero --abort|--abort is run stop's" \
    "stop --speed 3|--speed is run start's" "wait --zero|--zero is run start's" \
    "stop --duration 5|--duration is run start's" "wait --note x|--note is run start's" \
    "start --zero --run 1|--run is run wait's" "stop --run 1|--run is run wait's"; do
	# shellcheck disable=SC2086
	"$BIN/tank" run ${c%%|*} --socket "$tmp/none.sock" >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] || fail "run ${c%%|*} exited $rc, want 2: $(cat "$tmp/err")"
	grep -qF "tank run ${c%% *}: ${c#*|}" "$tmp/err" || fail "run ${c%%|*}: $(cat "$tmp/err")"
done
# A value tank cannot send is named as it was given, not by the control
# message's key: 'tank note' said "--text is too long", an option it has
# not, and --water-temp, --zero and --abort were named --water_temp_c,
# --kind and --status.  A note of 1000 quotes fits DB_TEXT_NOTE but, each
# quote escaped, not a 1023-byte line.
long=$(awk 'BEGIN { while (n++ < 1000) printf "\"" }')
"$BIN/tank" note --socket "$tmp/none.sock" "$long" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "note of 1000 quotes exited $rc, want 2: $(cat "$tmp/err")"
grep -qF "tank: note: the text is too long for a control message" "$tmp/err" ||
	fail "note of 1000 quotes: $(cat "$tmp/err")"
ctl=$(printf '1\001')
"$BIN/tank" session new --socket "$tmp/none.sock" --water-temp "$ctl" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "session new --water-temp with 0x01 exited $rc, want 2: $(cat "$tmp/err")"
grep -qF "tank: session new: --water-temp: control character 0x01" "$tmp/err" ||
	fail "session new --water-temp with 0x01: $(cat "$tmp/err")"
"$BIN/tank" export --db "$tmp/none.db" --csv >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "export without --run exited $rc, want 2"
# a --rate past the bound says the bound: 2e6 is a positive multiple, and
# the refusal said only that it was not one
"$BIN/tank" replay --from "$tmp/none.db" --to "$tmp/none2.db" --rate 2e6 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "replay --rate 2e6 exited $rc, want 2"
grep -qF -- "--rate: '2e6' is not realtime, max or a positive multiple up to 1e6" "$tmp/err" ||
	fail "replay --rate 2e6 said: $(cat "$tmp/err")"
# tank note "" (an empty variable in a lab's script) is no note: a usage
# error asked of no tankd, as tank note with no words is (it sent the empty
# text and exited 1 on tankd's "note: needs text=")
for words in '""' '"" ""'; do
	eval "\"\$BIN/tank\" note --socket \"\$tmp/none.sock\" $words" >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] || fail "note $words exited $rc, want 2: $(cat "$tmp/err")"
	grep -q '^usage: tank note ' "$tmp/err" || fail "note $words: no usage line: $(cat "$tmp/err")"
done

# Every command of `tank help` answers --help on stdout with exit 0 (tank
# status printed its usage on stderr and exited 2, as for a usage error).
cmds=$("$BIN/tank" help | awk '/^  [a-z]+ / && $1 != "--version" { print $1 }')
[ -n "$cmds" ] || fail "tank help lists no commands"
for c in $cmds; do
	"$BIN/tank" "$c" --help >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 0 ] || fail "tank $c --help exited $rc, want 0: $(cat "$tmp/err")"
	grep -q "^usage: tank $c" "$tmp/out" || fail "tank $c --help: no usage on stdout"
done
# the units and defaults a lab types are in the help: tank run's --speed
# in m/s and what --duration takes (the help named neither), monitor's
# interval and replay's session and rate defaults (README, section daq)
"$BIN/tank" run --help | grep -q -- '--speed V: .* in m/s' || fail "tank run --help: no unit of --speed"
"$BIN/tank" run --help | grep -q -- 'until tank run stop' || fail "tank run --help: no run without --duration"
"$BIN/tank" monitor --help | grep -q 'default 0.5' || fail "tank monitor --help: no default interval"
"$BIN/tank" replay --help | grep -q 'default: the newest' || fail "tank replay --help: no default session"
"$BIN/tank" replay --help | grep -q 'max, the default' || fail "tank replay --help: no default rate"
# the live commands take --socket PATH, and each says so (tank run did not)
for c in session run note status plan monitor; do
	"$BIN/tank" "$c" --help | grep -q -- '--socket PATH' || fail "tank $c --help: no --socket"
done

# The README's synopses and the usage texts name the same options: every
# option in a README synopsis line ("    tank CMD ..." and its continuation
# lines, sections daq to report) is in `tank CMD --help`, and every option
# of `tank CMD --help` is in the README's synopses of CMD, but for
# --socket, --db and --help, which the README gives once for all commands
# (`tank report --quiet` was in the README, not in its usage; its
# `--session N` is optional, the newest session, and read as required).
readme=${TOP:-.}/README.md
if [ -r "$readme" ]; then
	awk '
	/<!-- section:(daq|calib|predict|aero|report) -->/ { on = 1 }
	/<!-- \/section:/ { on = 0 }
	!on { cmd = ""; next }
	/^    (\$ )?tank [a-z]+/ {
		line = $0; sub(/^    (\$ )?tank /, "", line); split(line, w, " ")
		cmd = w[1]; sub(/#.*/, "", line); emit(line); next
	}
	cmd != "" && /^     +[[-]/ { line = $0; sub(/#.*/, "", line); emit(line); next }
	{ cmd = "" }
	function emit(s) {
		while (match(s, /--[a-z][a-z0-9-]*/)) {
			print cmd, substr(s, RSTART, RLENGTH); s = substr(s, RSTART + RLENGTH)
		}
	}' "$readme" | sort -u > "$tmp/readme_opts"
	[ -s "$tmp/readme_opts" ] || fail "no synopsis found in $readme"
	for c in $(awk '{ print $1 }' "$tmp/readme_opts" | sort -u); do
		"$BIN/tank" "$c" --help 2>/dev/null | grep -o -- '--[a-z][a-z0-9-]*' |
			sed "s/^/$c /"
	done | sort -u > "$tmp/help_opts"
	missing=$(comm -23 "$tmp/readme_opts" "$tmp/help_opts" | tr '\n' ';')
	[ -z "$missing" ] || fail "in the README's synopses, not in tank CMD --help: $missing"
	missing=$(comm -13 "$tmp/readme_opts" "$tmp/help_opts" |
		grep -v -- ' --socket$\| --db$\| --help$' | tr '\n' ';')
	[ -z "$missing" ] || fail "in tank CMD --help, not in the README's synopses: $missing"
	"$BIN/tank" report --help | grep -q '^usage: tank report \[--session N\]' ||
		fail "tank report --help: --session N shown as required"
fi
"$BIN/tank" calib --help | grep -q -- ' --db FILE' &&
	fail "tank calib --help: --db FILE shown as required (it defaults to \$TANK_DB)"

# tankd's refusals name the command; tank says it once ("tank: run start:
# run start: no session; ..." before).  A sim tankd without a session.
top=$(cd "${TOP:-.}" && pwd)
if [ -r "$top/tests/lib_rig.sh" ]; then
	. "$top/tests/lib_rig.sh"
	printf 'speed_mps,r_total_n,trim_deg\n0,0,0\n5,10,2\n' > "$tmp/response.csv"
	{ printf '[daq]\nsource = sim\nrate_hz = 100\n[storage]\ndatabase = tank.db\n'
	  printf 'calib_dir = %s/calib\n[control]\nsocket = tankd.sock\n' "$top"
	  printf '[sim]\nresponse = response.csv\n'; rig_channels; } > "$tmp/tankd.conf"
	pid=
	trap '[ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
	rig_tankd_start "$tmp/tankd.conf" "$tmp/tankd.log" "$tmp/tankd.sock"
	for req in "run start --speed 1|run start: no session" "note calm|note: no session" \
	    "run stop|run stop: no run is being recorded"; do
		args=${req%%|*}
		# shellcheck disable=SC2086
		"$BIN/tank" ${args%% *} --socket "$tmp/tankd.sock" ${args#* } >/dev/null \
			2>"$tmp/err"; rc=$?
		[ $rc -eq 1 ] || fail "tank ${req%%|*} without a session exited $rc, want 1"
		grep -q "^tank: ${req#*|}" "$tmp/err" ||
			fail "tank ${req%%|*}: want 'tank: ${req#*|}', got: $(cat "$tmp/err")"
	done
	# tank runs --session of a session that is not there says so (it printed
	# an empty table and exited 0, like a session without runs)
	"$BIN/tank" session new --socket "$tmp/tankd.sock" >/dev/null || fail "session new failed"
	"$BIN/tank" runs --db "$tmp/tank.db" --session 1 >/dev/null 2>"$tmp/err" ||
		fail "runs --session 1 (no runs yet) exited $?: $(cat "$tmp/err")"
	"$BIN/tank" runs --db "$tmp/tank.db" --session 2 >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 1 ] || fail "runs --session 2 (no such session) exited $rc, want 1"
	grep -qF "tank runs: $tmp/tank.db: no session 2" "$tmp/err" ||
		fail "runs --session 2: $(cat "$tmp/err")"
	rig_tankd_stop 2>/dev/null
fi

# TANK_VERBOSE: unset, empty and 0 are off, any other value on (README,
# section top; tank.1).  Any value was on, 0 and empty too.  The debug
# messages are the pipeline's commits, which tank replay of the recorded
# session gives.
for v in - "" 0 1 yes; do
	rm -f "$tmp/verbose.db"
	if [ "$v" = - ]; then
		env -u TANK_VERBOSE "$BIN/tank" replay --from "${TOP:-.}/tests/data/session.db" \
		    --to "$tmp/verbose.db" > /dev/null 2> "$tmp/err" || fail "tank replay: $(cat "$tmp/err")"
		v=unset
	else
		TANK_VERBOSE=$v "$BIN/tank" replay --from "${TOP:-.}/tests/data/session.db" \
		    --to "$tmp/verbose.db" > /dev/null 2> "$tmp/err" || fail "tank replay: $(cat "$tmp/err")"
	fi
	n=$(grep -c '^tank: ack: run ' "$tmp/err" || true)
	case $v in
	unset | "" | 0) [ "$n" -eq 0 ] || fail "TANK_VERBOSE '$v' is off, and tank replay said $n commits" ;;
	*) [ "$n" -gt 0 ] || fail "TANK_VERBOSE '$v' is on, and tank replay said no commit: $(cat "$tmp/err")" ;;
	esac
done
# TANK_REPLY_TIMEOUT_S outside 0.1-3600 s is said once, and 30 s used (it
# was used silently).  No tankd listens: the command fails at once either way.
TANK_REPLY_TIMEOUT_S=0.05 "$BIN/tank" status --socket "$tmp/none.sock" > /dev/null 2> "$tmp/err"
[ "$(grep -c 'TANK_REPLY_TIMEOUT_S=0.05 is not a number of seconds from 0.1 to 3600; waiting 30 s' "$tmp/err")" -eq 1 ] ||
	fail "TANK_REPLY_TIMEOUT_S=0.05 not said once: $(cat "$tmp/err")"
TANK_REPLY_TIMEOUT_S=2 "$BIN/tank" status --socket "$tmp/none.sock" > /dev/null 2> "$tmp/err"
grep -q TANK_REPLY_TIMEOUT_S "$tmp/err" && fail "TANK_REPLY_TIMEOUT_S=2 refused: $(cat "$tmp/err")"
# T51's mutants of tank_main.c that went through: 'tank version' is
# --version (tank.1: help | --help | version | --version); an empty
# TANK_DB or --db "" is no database name, the default is used (tank.1,
# FILES), as for an unset one
[ "$("$BIN/tank" version)" = "$("$BIN/tank" --version)" ] || fail "tank version: $("$BIN/tank" version 2>&1)"
for how in env opt; do
	if [ $how = env ]; then
		TANK_DB= "$BIN/tank" runs >/dev/null 2>"$tmp/err"; rc=$?
	else
		env -u TANK_DB "$BIN/tank" runs --db "" >/dev/null 2>"$tmp/err"; rc=$?
	fi
	if [ ! -e /var/lib/towtank/tank.db ]; then
		[ $rc -eq 1 ] && grep -q '^tank runs: /var/lib/towtank/tank.db: ' "$tmp/err" ||
			fail "empty database name ($how): exit $rc: $(cat "$tmp/err")"
	fi
done
# TANK_REPLY_TIMEOUT_S's ends, 0.1 and 3600 s, are taken (not said)
for s in 0.1 3600; do
	TANK_REPLY_TIMEOUT_S=$s "$BIN/tank" status --socket "$tmp/none.sock" > /dev/null 2> "$tmp/err"
	grep -q TANK_REPLY_TIMEOUT_S "$tmp/err" && fail "TANK_REPLY_TIMEOUT_S=$s refused: $(cat "$tmp/err")"
done
# a socket path of 108 bytes has no room for its NUL in sun_path (108):
# said, exit 1; one of 107 is tried
p108=$(printf '/tmp/%0103d' 0) p107=$(printf '/tmp/%0102d' 0)
"$BIN/tank" status --socket "$p108" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -qxF "tank: socket path too long: $p108" "$tmp/err" || fail "108-byte socket path: exit $rc: $(cat "$tmp/err")"
"$BIN/tank" status --socket "$p107" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -qF "tank: cannot reach tankd at $p107" "$tmp/err" || fail "107-byte socket path: exit $rc: $(cat "$tmp/err")"
# tank session takes new alone: another word is usage, exit 2, no tankd asked
"$BIN/tank" session old --socket "$tmp/none.sock" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q '^usage: tank session new ' "$tmp/err" || fail "session old: exit $rc: $(cat "$tmp/err")"
# ids are >= 1: --session 0 is no 'newest session' (exit 2, before any database)
for c in "report --session 0 --out $tmp/r" "reduce --session 0" "window --run 0 --clear"; do
	# shellcheck disable=SC2086
	"$BIN/tank" $c --db "$tmp/none.db" >/dev/null 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] && grep -q "expected a positive integer, got '0'" "$tmp/err" || fail "tank $c: exit $rc: $(cat "$tmp/err")"
done
[ ! -e "$tmp/none.db" ] || fail "a database made for a refused id"
# --out "" is no directory: usage, exit 2 (tank report needs --out DIR)
"$BIN/tank" report --out "" --db "$tmp/none.db" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q '^tank report: needs --out DIR' "$tmp/err" || fail "report --out '': exit $rc: $(cat "$tmp/err")"
# tank export's t_s is scan x the run's period to the nanosecond: run 2 of
# the committed session has 975 scans in 9.750 s (tank runs), 10 ms each
"$BIN/tank" export --db "${TOP:-.}/tests/data/session.db" --run 2 --csv >"$tmp/x.csv" || fail "export run 2"
[ "$(sed -n 3p "$tmp/x.csv" | cut -d, -f1,2)" = "0.010000000,1" ] &&
	[ "$(tail -n 1 "$tmp/x.csv" | cut -d, -f1,2)" = "9.740000000,974" ] && [ "$(wc -l <"$tmp/x.csv")" -eq 976 ] ||
	fail "export t_s: $(sed -n 3p "$tmp/x.csv"), $(tail -n 1 "$tmp/x.csv")"
# tank replay refuses one name for --from and --to (usage, exit 2), whether
# or not the file is there yet
"$BIN/tank" replay --from "$tmp/same.db" --to "$tmp/same.db" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qx 'tank replay: --from and --to name the same file' "$tmp/err" ||
	fail "replay --from X --to X: exit $rc: $(cat "$tmp/err")"
# tank window: an empty window (T1 = T2) is usage (exit 2); one past the
# run's end refused (exit 1), the window left as it was: run 2 of the
# committed session lasts 975 x 10 ms = 9.750 s, so --to 10 is past it
cp "${TOP:-.}/tests/data/session.db" "$tmp/w.db" && chmod u+w "$tmp/w.db"
"$BIN/tank" window --db "$tmp/w.db" --run 2 --from 1 --to 1 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qx 'tank window: --from 1 --to 1: need 0 <= T1 < T2' "$tmp/err" || fail "window 1..1: exit $rc: $(cat "$tmp/err")"
"$BIN/tank" window --db "$tmp/w.db" --run 2 --from 1 --to 10 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -qx 'tank window: run 2 lasts 9.750 s; --to 10 is beyond its end' "$tmp/err" ||
	fail "window past the end: exit $rc: $(cat "$tmp/err")"
cmp -s "$tmp/w.db" "${TOP:-.}/tests/data/session.db" || fail "a refused window changed the database"
# run 1 of the committed session is a zero record: no window of its own (exit 1)
"$BIN/tank" window --db "$tmp/w.db" --run 1 --from 0 --to 0.5 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -qx 'tank window: run 1 is a zero record, not a run' "$tmp/err" || fail "window of a zero record: exit $rc: $(cat "$tmp/err")"
cmp -s "$tmp/w.db" "${TOP:-.}/tests/data/session.db" || fail "a refused window changed the database"
echo "t_cli: ok"
