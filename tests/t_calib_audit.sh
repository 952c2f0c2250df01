#!/bin/sh
# t_calib_audit.sh - what the README promises of tank calib check, history
# and fit, tried as a lab engineer would (the 2026-12-14 README audit):
# a run or session that is not in the database is refused (exit 1, naming
# the database and the id; check --session and history --run printed an
# empty table and exited 0, as if it had been looked at and found sound);
# history's channel column names the channel, as apply and check do (it
# showed the channel's index in the scan); a record tankd would refuse
# (a unit holding ',') is not written by fit; and a record that cannot be
# created is named by the path the operator gave (fit named its own
# temporary file).  On a copy of tests/data/session.db (zero, run, zero,
# run; drag on channel index 1).
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib_audit.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1
db=$tmp/s.db
cp tests/data/session.db "$db" || fail "no tests/data/session.db"

# expect_refused WHAT PATTERN CMD...: exit 1, PATTERN on stderr, nothing on stdout
expect_refused() {
	what=$1 pat=$2
	shift 2
	"$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 1 ] || fail "$what: exit status $rc, want 1 (stdout: $(cat "$tmp/out"))"
	grep -qF -- "$pat" "$tmp/err" || fail "$what: stderr '$(cat "$tmp/err")', want '$pat'"
	[ -s "$tmp/out" ] && fail "$what printed: $(cat "$tmp/out")"
	return 0
}

# 1. ids that are not there, said under the sub-command's name as every
# other message of it is (they began "tank calib:", T35)
expect_refused "calib check --session 9" "tank calib check: $db: no session 9" \
	$tank calib check --session 9 --db "$db"
expect_refused "calib history --run 99" "tank calib history: $db: no run 99" \
	$tank calib history --run 99 --db "$db"
expect_refused "calib apply --run 99" "tank calib apply: $db: no run 99" \
	$tank calib apply --run 99 --calib lc50n-2026-12-12 --db "$db" --dir calib
# the ones that are there still answer, empty history included
$tank calib check --session 1 --db "$db" >"$tmp/out" 2>"$tmp/err" ||
	fail "calib check --session 1: $(cat "$tmp/err")"
grep -q '^4 runs, 12 calibrated channels checked' "$tmp/out" ||
	fail "calib check --session 1: $(tail -1 "$tmp/out")"
# one run is "1 run" (it said "1 runs", T35); 3 channels, 0 warnings
$tank calib check --run 2 --db "$db" >"$tmp/out" 2>"$tmp/err" ||
	fail "calib check --run 2: $(cat "$tmp/err")"
[ "$(tail -1 "$tmp/out")" = "1 run, 3 calibrated channels checked, 0 warnings" ] ||
	fail "calib check --run 2: $(tail -1 "$tmp/out")"
$tank calib history --run 2 --db "$db" >"$tmp/out" 2>"$tmp/err" ||
	fail "calib history --run 2 (none yet): $(cat "$tmp/err")"
[ "$(wc -l < "$tmp/out")" -eq 1 ] || fail "calib history --run 2 (none yet): $(cat "$tmp/out")"

# 2. history names the channel apply re-pointed (drag, index 1)
mkdir "$tmp/cal"
cp calib/*.cal "$tmp/cal/"
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --date 2026-12-13 \
	--out "$tmp/cal/lc50n-new.cal" >/dev/null 2>"$tmp/err" || fail "fit: $(cat "$tmp/err")"
$tank calib apply --run 2 --calib lc50n-new --db "$db" --dir "$tmp/cal" >"$tmp/out" 2>"$tmp/err" ||
	fail "apply --run 2: $(cat "$tmp/err")"
grep -q 'channel drag:' "$tmp/out" || fail "apply --run 2 said: $(cat "$tmp/out")"
for how in "" "--run 2" "--session 1"; do
	# shellcheck disable=SC2086
	$tank calib history $how --db "$db" >"$tmp/out" 2>"$tmp/err" ||
		fail "calib history $how: $(cat "$tmp/err")"
	col=$(awk 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "channel") c = i; next }
		{ print $c }' "$tmp/out")
	[ "$col" = "drag" ] || fail "calib history $how: channel column '$col', want drag: $(cat "$tmp/out")"
done

# 2b. a record fitted again under the id a run is on (another date: other
# text) is refused, exit 1, naming the run and channel, as a change to it
# would be (db_calibration_put: a changed calibration needs a new id); it
# was "already on calibration lc50n-2026-12-12, nothing changed", exit 0,
# the run left on the stored text (T62, tank.1's example re-fitting a
# shipped id).  The shipped record itself is still "already on", exit 0.
mkdir "$tmp/same"
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --date 2026-12-20 \
	--out "$tmp/same/lc50n-2026-12-12.cal" >/dev/null 2>"$tmp/err" || fail "fit again: $(cat "$tmp/err")"
sqlite3 "$db" .dump > "$tmp/before.sql" || fail "sqlite3 .dump"
for how in "--run 4" "--session 1"; do
	# shellcheck disable=SC2086
	expect_refused "calib apply $how of another text under the stored id" \
		"channel drag is on calibration lc50n-2026-12-12 as stored, whose text differs" \
		$tank calib apply $how --calib lc50n-2026-12-12 --db "$db" --dir "$tmp/same"
done
sqlite3 "$db" .dump | cmp -s - "$tmp/before.sql" || fail "the refused apply changed the database"
$tank calib apply --run 4 --calib lc50n-2026-12-12 --db "$db" --dir calib >"$tmp/out" 2>"$tmp/err" ||
	fail "apply --run 4 of the shipped record: $(cat "$tmp/err")"
grep -qx 'run 4: already on calibration lc50n-2026-12-12, nothing changed' "$tmp/out" ||
	fail "apply --run 4 of the shipped record said: $(cat "$tmp/out")"

# 3. fit: a unit tankd refuses is refused here, before a record exists
printf 'applied,input\n0,0.01\n1,1.02\n2,2.01\n3,3\n' > "$tmp/p.csv"
$tank calib fit "$tmp/p.csv" --instrument x --quantity drag --unit 'N,kg' \
	--out "$tmp/u.cal" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "fit --unit 'N,kg': exit status $rc, want 2"
grep -qF -- "--unit: 'N,kg'" "$tmp/err" || fail "fit --unit 'N,kg' said: $(cat "$tmp/err")"
[ -e "$tmp/u.cal" ] && fail "fit --unit 'N,kg' wrote a record"
{ printf '# unit = N,kg\n'; cat "$tmp/p.csv"; } > "$tmp/pu.csv"
expect_refused "fit with '# unit = N,kg'" "$tmp/pu.csv:1: unit: 'N,kg'" \
	$tank calib fit "$tmp/pu.csv" --instrument x --quantity drag --out "$tmp/u.cal"
[ -e "$tmp/u.cal" ] && fail "fit with '# unit = N,kg' wrote a record"
# the ',' padding a spreadsheet adds to a comment line is still dropped
{ printf '# unit = N,,\n'; cat "$tmp/p.csv"; } > "$tmp/pp.csv"
$tank calib fit "$tmp/pp.csv" --instrument x --quantity drag --out "$tmp/pp.cal" \
	>/dev/null 2>"$tmp/err" || fail "fit with '# unit = N,,': $(cat "$tmp/err")"
grep -q '^unit = N$' "$tmp/pp.cal" || fail "fit with '# unit = N,,': $(grep unit "$tmp/pp.cal")"

# an --out whose file name is no id is the option's fault, said before the
# fit: exit 2 naming --out (it was exit 1, "bad id.cal:6: id: ...", a
# line of the record it never wrote), and nothing written
for name in "bad id" ".hidden"; do
	$tank calib fit "$tmp/p.csv" --instrument x --quantity drag --unit N \
		--out "$tmp/$name.cal" >"$tmp/out" 2>"$tmp/err"; rc=$?
	[ $rc -eq 2 ] || fail "fit --out '$name.cal': exit status $rc, want 2: $(cat "$tmp/err")"
	grep -qF -- "--out: '$name' is not a usable id" "$tmp/err" ||
		fail "fit --out '$name.cal' said: $(cat "$tmp/err")"
	[ -e "$tmp/$name.cal" ] && fail "fit --out '$name.cal' wrote a record"
done

# the record's fields given as options are checked as the record holds
# them, before the points are read: exit 2 naming the option.  An
# --operator of 80 characters was stored cut to 63, exit 0; --instrument
# 'a b' was refused after the fit as the points file's ("p.csv:
# instrument: ...", exit 1)
long=$(printf 'x%.0s' $(seq 1 80))
for o in "--operator|$long|longer than 63 characters" "--instrument|a b|one word, no spaces" \
    "--quantity|a b|one word, no spaces" "--unit|N;m|no ';'"; do
	opt=${o%%|*}; rest=${o#*|}; val=${rest%%|*}; want=${rest#*|}
	if [ "$opt" = --instrument ]; then
		$tank calib fit "$tmp/p.csv" --instrument "$val" --quantity drag --unit N \
			--out "$tmp/o.cal" >"$tmp/out" 2>"$tmp/err"; rc=$?
	else
		$tank calib fit "$tmp/p.csv" --instrument x --quantity drag --unit N "$opt" "$val" \
			--out "$tmp/o.cal" >"$tmp/out" 2>"$tmp/err"; rc=$?
	fi
	[ $rc -eq 2 ] || fail "fit $opt '$val': exit status $rc, want 2: $(cat "$tmp/err")"
	grep -qF -- "tank calib fit: $opt: " "$tmp/err" && grep -qF -- "$want" "$tmp/err" ||
		fail "fit $opt '$val' said: $(cat "$tmp/err")"
	[ -e "$tmp/o.cal" ] && fail "fit $opt '$val' wrote a record"
done

# a header value the record cannot hold, replaced by its option, is not
# the record's: taken (the option's value is written, the line forgotten)
sed 's/^# quantity = .*/# quantity = drag force/; s/^# operator = .*/# operator = a;b/' \
    calib/points/lc50n-2026-12-12.csv >"$tmp/q.csv"
$tank calib fit "$tmp/q.csv" --instrument x --quantity drag --operator me --out "$tmp/x.cal" \
    >"$tmp/out" 2>"$tmp/err" || fail "fit with --quantity and --operator over the header's: $(cat "$tmp/err")"
grep -qx 'quantity = drag' "$tmp/x.cal" && grep -qx 'operator = me' "$tmp/x.cal" ||
	fail "fit over the header's: $(grep -E '^(quantity|operator) =' "$tmp/x.cal")"
rm -f "$tmp/x.cal"

# an id no record can have, given to show or apply, is a malformed option
# value: exit 2 naming the option (calib_find's "calib_id: ...", exit 1)
$tank calib show ../x >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "calib show ../x: exit status $rc, want 2: $(cat "$tmp/err")"
grep -qF "tank calib show: ID: '../x' is not a calibration id" "$tmp/err" ||
	fail "calib show ../x said: $(cat "$tmp/err")"
$tank calib apply --run 2 --calib 'a b' --db "$db" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "calib apply --calib 'a b': exit status $rc, want 2: $(cat "$tmp/err")"
grep -qF "tank calib apply: --calib: 'a b' is not a calibration id" "$tmp/err" ||
	fail "calib apply --calib 'a b' said: $(cat "$tmp/err")"

# 4. fit into a directory that is not there names the record asked for
expect_refused "fit --out nodir/x.cal" "$tmp/nodir/x.cal: cannot create" \
	$tank calib fit "$tmp/p.csv" --instrument x --quantity drag --unit N --out "$tmp/nodir/x.cal"
grep -q '\.tmp[0-9]' "$tmp/err" && fail "fit --out nodir/x.cal names its temporary file: $(cat "$tmp/err")"
echo "t_calib_audit: ok"
