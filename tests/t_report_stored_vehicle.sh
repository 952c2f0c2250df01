#!/bin/sh
# t_report_stored_vehicle.sh - a session whose stored vehicle text today's
# INI reader refuses (an older towtank accepted a key given twice) cannot
# be reduced from that copy, but its runs are intact: tank reduce, window
# and report must say that the text is the copy stored with session N and
# that --vehicle FILE uses another file, store nothing, and --vehicle FILE
# must then work.
#
# On copies of tests/data/session.db (one session: zero, run, zero, run),
# sessions.vehicle_ini set with sqlite3 to model/vehicles/aamv.ini plus
#  - a second [wing  main] (two blanks: the reader refuses it by name), and
#  - a repeated hull key (length_m given twice).
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_report_stored_vehicle.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to write the session"

good=model/vehicles/aamv.ini
# the [wing main] section again, under the header an older reader took for it
{ cat "$good"; echo; sed -n '/^\[wing main\]/,/^\[wing tail\]/p' "$good" | sed '$d' |
    sed 's/^\[wing main\]/[wing  main]/'; } >"$tmp/wing2.ini"
grep -q '^\[wing  main\]' "$tmp/wing2.ini" || fail "could not write the two-blank section"
sed 's/^\(length_m = .*\)$/\1\nlength_m = 11.0/' "$good" >"$tmp/key2.ini"
[ "$(grep -c '^length_m = ' "$tmp/key2.ini")" -ge 2 ] || fail "could not repeat the key"

# the line today's reader stops at, for the message check: the section's
# first key (role), the line after its header
wline=$(grep -n '^\[wing  main\]' "$tmp/wing2.ini" | cut -d: -f1)
wline=$((wline + 1))
sed -n "${wline}p" "$tmp/wing2.ini" | grep -q '^role' || fail "[wing  main] is not followed by role"

for bad in wing2 key2; do
	db=$tmp/$bad.db
	cp tests/data/session.db "$db" || fail "copy of tests/data/session.db"
	chmod u+w "$db"
	sqlite3 "$db" "UPDATE sessions SET vehicle_ini = CAST(readfile('$tmp/$bad.ini') AS TEXT) WHERE id = 1" ||
		fail "sqlite3 could not store the vehicle text"
	sqlite3 "$db" .dump >"$tmp/before.sql" || fail "dump"
	for cmd in report reduce window; do
		case $cmd in
		report) set -- report --db "$db" --session 1 --out "$tmp/rep_$bad" --quiet ;;
		reduce) set -- reduce --db "$db" --session 1 --quiet ;;
		window) set -- window --db "$db" --run 2 --from 1 --to 2 ;;
		esac
		$tank "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
		[ $rc -eq 1 ] || fail "$bad: tank $cmd exited $rc, want 1: $(cat "$tmp/err")"
		grep -q "session 1's stored vehicle copy:[0-9]" "$tmp/err" ||
			fail "$bad: tank $cmd does not name the stored copy and line: $(cat "$tmp/err")"
		grep -q "stored with session 1 when it was recorded" "$tmp/err" ||
			fail "$bad: tank $cmd does not say what the text is: $(cat "$tmp/err")"
		grep -q "runs are intact: give --vehicle FILE to use another file" "$tmp/err" ||
			fail "$bad: tank $cmd does not say what to do: $(cat "$tmp/err")"
		sqlite3 "$db" .dump >"$tmp/after.sql" || fail "dump"
		cmp -s "$tmp/before.sql" "$tmp/after.sql" || fail "$bad: tank $cmd changed the database"
	done
	[ ! -e "$tmp/rep_$bad/report.html" ] || fail "$bad: a report was written from a refused vehicle"
	if [ $bad = wing2 ]; then
		grep -q "session 1's stored vehicle copy:$wline: \[wing  main\]" "$tmp/err" ||
			fail "the line of the two-blank section's role ($wline) not named: $(cat "$tmp/err")"
	fi
	# what the message says to do works, and the stored text is kept as it was
	$tank report --db "$db" --session 1 --out "$tmp/ok_$bad" --vehicle "$good" --quiet \
	    >/dev/null 2>"$tmp/err" || fail "$bad: report --vehicle $good: $(cat "$tmp/err")"
	[ -s "$tmp/ok_$bad/report.html" ] || fail "$bad: no report with --vehicle"
	sqlite3 "$db" "SELECT vehicle_ini FROM sessions WHERE id = 1" >"$tmp/stored"
	printf '\n' >>"$tmp/$bad.ini"	# the shell's output ends in a newline
	cmp -s "$tmp/stored" "$tmp/$bad.ini" || fail "$bad: the stored vehicle text changed"
done
echo "ok t_report_stored_vehicle"
