#!/bin/sh
# t_calib.sh - `tank calib fit/list/show` from the command line.
#
# The committed example records (calib/*.cal) must be exactly what
# `tank calib fit` makes of the committed points (calib/points/*.csv):
# each is re-fitted here and compared line by line (all but fitted_by,
# which names the software version).  Then the --csv row, the refusals
# with their exit codes and messages (file, line, field), list and show.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_calib.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1

# 1. the examples are reproduced by the fit
for rec in calib/*.cal; do
	id=$(basename "$rec" .cal)
	pts=$(sed -n 's/^points_file = //p' "$rec")
	inst=$(sed -n 's/^instrument = //p' "$rec")
	order=$(sed -n 's/^order = //p' "$rec")
	[ -f "$pts" ] || fail "$rec names points $pts, which is missing"
	$tank calib fit "$pts" --instrument "$inst" --order "$order" --out "$tmp/$id.cal" \
	    >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "fit of $pts"; }
	grep -v '^fitted_by' "$rec" >"$tmp/a"
	grep -v '^fitted_by' "$tmp/$id.cal" >"$tmp/b"
	cmp -s "$tmp/a" "$tmp/b" || { diff "$tmp/a" "$tmp/b"; fail "$rec is not what fit makes of $pts"; }
done
n=$(ls calib/*.cal | wc -l)
[ "$n" -ge 3 ] || fail "expected the three example records, found $n"
# ... and so is a spreadsheet's export of the same points: a BOM, CRLF,
# every field quoted, the header comments padded with ',' to the widest
# row and rows of empty cells (what opening and saving the file gives)
mkdir "$tmp/x"
for rec in calib/*.cal; do
	id=$(basename "$rec" .cal)
	pts=$(sed -n 's/^points_file = //p' "$rec")
	inst=$(sed -n 's/^instrument = //p' "$rec")
	order=$(sed -n 's/^order = //p' "$rec")
	{ printf '\357\273\277'; sed '/^#/s/$/,,/; /^#/!s/[^,]*/"&"/g; $a\
,,' "$pts" | sed 's/$/\r/'; } >"$tmp/$id.csv"
	$tank calib fit "$tmp/$id.csv" --instrument "$inst" --order "$order" --out "$tmp/x/$id.cal" \
	    >"$tmp/out" 2>&1 || { cat "$tmp/out"; fail "fit of the spreadsheet export of $pts"; }
	grep -v '^fitted_by\|^points_file' "$rec" >"$tmp/a"
	grep -v '^fitted_by\|^points_file' "$tmp/x/$id.cal" >"$tmp/b"
	cmp -s "$tmp/a" "$tmp/b" || { diff "$tmp/a" "$tmp/b"; fail "the spreadsheet export of $pts fits to another record"; }
done

# 2. --csv: a header and one row of nine fields
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --out "$tmp/x.cal" --csv \
    >"$tmp/csv" || fail "csv fit"
head -n 1 "$tmp/csv" | grep -qx 'slope,offset,slope_sd,offset_sd,cov,residual_sd,max_error,hysteresis,u_k2' ||
    fail "csv header: $(head -n 1 "$tmp/csv")"
[ "$(wc -l <"$tmp/csv")" -eq 2 ] || fail "csv: not one row"
[ "$(sed -n 2p "$tmp/csv" | awk -F, '{print NF}')" -eq 9 ] || fail "csv: not nine fields"
# slope of a 0.1 V/N cell is 10 N/V within 0.1 %
sed -n 2p "$tmp/csv" | awk -F, '{ exit !($1 > 9.99 && $1 < 10.01) }' || fail "slope $(sed -n 2p "$tmp/csv")"

# ... for order > 1 the slope is the mean slope over the fitted inputs
# (README calib): 10 x - 1.5 x^2 on 1..3 V, exactly, is (16.5 - 8.5) / 2 = 4
# N/V (by hand), its sd and cov fields empty; no level both ways, no hysteresis
printf '# quantity = drag\n# unit = N\napplied,input\n8.5,1\n11.625,1.5\n14,2\n15.625,2.5\n16.5,3\n' \
    >"$tmp/curve.csv"
$tank calib fit "$tmp/curve.csv" --instrument c2 --order 2 --out "$tmp/c2.cal" --csv >"$tmp/csv" ||
    fail "order 2 csv fit"
sed -n 2p "$tmp/csv" | awk -F, '{ exit !($1 > 4 - 1e-9 && $1 < 4 + 1e-9 && $3 == "" && $5 == "" &&
    $8 == "") }' || fail "order 2 csv row: $(sed -n 2p "$tmp/csv")"

# 3. an existing record is never overwritten without --force
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --out "$tmp/x.cal" \
    >/dev/null 2>"$tmp/err" && fail "overwrote an existing record"
grep -q 'exists' "$tmp/err" || fail "overwrite message: $(cat "$tmp/err")"

# 3b. tank.1's example (EXAMPLES) in a fresh directory: --out calib/ID.cal
# with no ./calib is refused naming the directory as missing (it said
# "calib/ID.cal: cannot create: No such file or directory"), exit 1, no
# directory made (a mistyped --out must not grow a tree), nothing on
# stdout; with the example's mkdir first it writes the record, which
# tank calib show then finds in ./calib (as the example's apply does).  A file where the directory
# should be keeps its message.
mkdir "$tmp/fresh"
cp calib/points/lc50n-2026-12-12.csv "$tmp/fresh/lc50n.csv"
(
	cd "$tmp/fresh" || exit 1
	for d in calib calbi/sub; do
		$tank calib fit lc50n.csv --instrument lc50n --out "$d/lc50n-2026-12-12.cal" \
		    >out 2>err; rc=$?
		[ $rc -eq 1 ] || fail "fit into a missing $d: exit status $rc"
		[ "$(cat err)" = "tank calib fit: $d/lc50n-2026-12-12.cal: cannot create: directory '$d' does not exist (none is made: create it first)" ] ||
			fail "fit into a missing $d said: $(cat err)"
		[ -s out ] && fail "fit into a missing $d printed: $(cat out)"
		[ -e "${d%%/*}" ] && fail "fit into a missing $d made ${d%%/*}"
	done
	: >afile
	$tank calib fit lc50n.csv --instrument lc50n --out afile/lc50n-2026-12-12.cal >out 2>err &&
		fail "fit into a file as directory"
	[ "$(cat err)" = "tank calib fit: afile/lc50n-2026-12-12.cal: cannot create: Not a directory" ] ||
		fail "fit into a file as directory said: $(cat err)"
	# A dangling symbolic link as DIR exists (ls shows it): "does not exist
	# (create it first)" sent the operator to a mkdir that fails; it is
	# named as a link, its target not made.
	ln -s calib-moved calib-link
	$tank calib fit lc50n.csv --instrument lc50n --out calib-link/lc50n-2026-12-12.cal \
	    >out 2>err; rc=$?
	[ $rc -eq 1 ] || fail "fit into a dangling link: exit status $rc"
	[ "$(cat err)" = "tank calib fit: calib-link/lc50n-2026-12-12.cal: cannot create: directory 'calib-link' is a symbolic link to 'calib-moved', which leads to no directory (none is made)" ] ||
		fail "fit into a dangling link said: $(cat err)"
	[ -e calib-moved ] && fail "fit into a dangling link made its target"
	rm calib-link
	mkdir -p calib
	$tank calib fit lc50n.csv --instrument lc50n --out calib/lc50n-2026-12-12.cal >out 2>err ||
		fail "tank.1's example after mkdir -p calib: $(cat err)"
	# ./calib's record, not the installed example of the same id (its points_file differs)
	unset TANK_CALIB_DIR
	$tank calib show lc50n-2026-12-12 >out 2>err || fail "show of the example's record: $(cat err)"
	grep -qx 'points_file = lc50n.csv' out || fail "show found another record: $(grep points_file out)"
	# A --out of 600 characters in a directory that exists is written: the
	# temporary name (--out, ".tmp" and the pid) had 600 bytes, so one of
	# 590-595 was "path too long" or not by the pid's digits, this one always.
	long=d$(printf '%0199d' 0)/$(printf '%0200d' 0)/$(printf '%0177d' 0)
	mkdir -p "$long"
	out600=$long/lc50n-2026-12-12.cal
	[ ${#out600} -eq 600 ] || fail "the long --out has ${#out600} characters, not 600"
	$tank calib fit lc50n.csv --instrument lc50n --out "$out600" >out 2>err ||
		fail "fit to a --out of 600 characters: $(cat err)"
	$tank calib show lc50n-2026-12-12 --dir "$long" >/dev/null 2>err ||
		fail "show of the record at 600 characters: $(cat err)"
) || exit 1

# 4. a residual above the stated limit is refused with the reason and the line
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --out "$tmp/y.cal" \
    --max-residual 0.001 >/dev/null 2>"$tmp/err" && fail "accepted a residual above the limit"
grep -q 'lc50n-2026-12-12.csv:[0-9][0-9]*: applied: residual .* exceeds the limit 0.001' "$tmp/err" ||
    fail "residual message: $(cat "$tmp/err")"
[ -e "$tmp/y.cal" ] && fail "a refused fit left a record"

# 5. a malformed points file: file, line and field
printf 'applied,input,direction\n0,0.01,up\n10,1.0x,up\n' >"$tmp/bad.csv"
$tank calib fit "$tmp/bad.csv" --instrument lc50n --quantity drag --unit N --out "$tmp/z.cal" \
    >/dev/null 2>"$tmp/err"
[ $? -eq 1 ] || fail "bad points: exit status"
grep -q "bad.csv:3: input: not a number: '1.0x'" "$tmp/err" || fail "bad points message: $(cat "$tmp/err")"
# a date that is no calendar day, in the header (file, line, key) or in --date
sed 's/^# date = 2026-12-12/# date = 2026-02-30/' calib/points/lc50n-2026-12-12.csv >"$tmp/baddate.csv"
$tank calib fit "$tmp/baddate.csv" --instrument lc50n --out "$tmp/d.cal" >/dev/null 2>"$tmp/err" &&
    fail "accepted 2026-02-30"
grep -q "baddate.csv:5: date: expected a date YYYY-MM-DD, got '2026-02-30'" "$tmp/err" ||
    fail "bad header date: $(cat "$tmp/err")"
$tank calib fit calib/points/lc50n-2026-12-12.csv --instrument lc50n --out "$tmp/d.cal" \
    --date 12/12/2026 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] || fail "bad --date: exit status"
grep -q -- "--date: expected YYYY-MM-DD, got '12/12/2026'" "$tmp/err" || fail "bad --date: $(cat "$tmp/err")"
[ -e "$tmp/d.cal" ] && fail "a refused date left a record"

# 6. list and show, and a malformed record in the directory
mkdir "$tmp/dir"
cp calib/*.cal "$tmp/dir/"
$tank calib list --dir "$tmp/dir" >"$tmp/list" || fail "list"
grep -q '^lc50n-2026-12-12 .* drag .* N ' "$tmp/list" || fail "list: $(cat "$tmp/list")"
grep -q '^incl15-2026-12-12 ' "$tmp/list" || fail "list lacks incl15"
# the U(k=2) column is each record's u_k2 (2 u_b), as %.3g prints it
for rec in calib/*.cal; do
	id=$(basename "$rec" .cal)
	want=$(awk -F' = ' '$1 == "u_k2" { printf "%.3g", $2 }' "$rec")
	got=$(awk -v id="$id" '$1 == id { print $NF }' "$tmp/list")
	[ -n "$want" ] && [ "$got" = "$want" ] || fail "list: $id U(k=2) '$got', want u_k2 '$want'"
done
$tank calib show speed6-2026-12-12 --dir "$tmp/dir" >"$tmp/show" || fail "show"
grep -q '^quantity    speed \[m/s\]' "$tmp/show" || fail "show: $(head -5 "$tmp/show")"
sed 's/^order = 1/order = 9/' calib/lc50n-2026-12-12.cal >"$tmp/dir/broken.cal"
$tank calib list --dir "$tmp/dir" >"$tmp/list" 2>"$tmp/err" && fail "list ignored a broken record"
grep -q 'broken.cal:[0-9][0-9]*: order: order 9 outside 1..5' "$tmp/err" || fail "broken record: $(cat "$tmp/err")"
grep -q '^speed6-2026-12-12 ' "$tmp/list" || fail "list stopped at the broken record"
# whole-record checks name a line too: a missing key its section's header,
# a contradiction the key it is about
mkdir "$tmp/d2" "$tmp/d3"
grep -v '^dof' calib/lc50n-2026-12-12.cal >"$tmp/d2/lc50n-2026-12-12.cal"
$tank calib show lc50n-2026-12-12 --dir "$tmp/d2" >/dev/null 2>"$tmp/err" &&
    fail "showed a record without dof"
grep -q "lc50n-2026-12-12.cal:17: dof: missing in \\[model\\]" "$tmp/err" ||
    fail "missing dof: $(cat "$tmp/err")"
sed 's/^u_k2 = .*/u_k2 = 1/' calib/lc50n-2026-12-12.cal >"$tmp/d3/lc50n-2026-12-12.cal"
ln=$(grep -n '^u_k2' "$tmp/d3/lc50n-2026-12-12.cal" | cut -d: -f1)
$tank calib show lc50n-2026-12-12 --dir "$tmp/d3" >/dev/null 2>"$tmp/err" &&
    fail "showed a record with u_k2 != 2 u_b"
grep -q "lc50n-2026-12-12.cal:$ln: u_k2: is not 2 u_b" "$tmp/err" || fail "u_k2: $(cat "$tmp/err")"
# a record whose id does not match its file name is refused
cp calib/lc50n-2026-12-12.cal "$tmp/dir/renamed.cal"
$tank calib show renamed --dir "$tmp/dir" >/dev/null 2>"$tmp/err" && fail "showed a renamed record"
grep -q "record says id 'lc50n-2026-12-12'" "$tmp/err" || fail "renamed: $(cat "$tmp/err")"
# a run start time the database holds damaged is an age nobody knows, said
# as such, not one timegm makes up from month 13 (68 days before the fix)
cp tests/data/session.db "$tmp/s.db"
sqlite3 "$tmp/s.db" "UPDATE runs SET started_utc = '2026-13-45T99:99:99Z' WHERE id = 1" ||
    fail "sqlite3 could not damage the copy"
$tank calib check --db "$tmp/s.db" >"$tmp/out" 2>"$tmp/err" || fail "calib check: $(cat "$tmp/err")"
grep -q "run 1 (seq 1) channel drag: the run's start time '2026-13-45T99:99:99Z' is not a time" \
    "$tmp/err" || fail "damaged start time: $(cat "$tmp/err")"
# ... and its age column is "-" (as tank runs prints what is not known), not "nan"
[ "$(awk '$2 == 1 && $6 == "drag" { print $9 ":" $NF }' "$tmp/out")" = "-:OLD" ] ||
    fail "damaged start time row: $(cat "$tmp/out")"
grep -qi 'nan' "$tmp/out" && fail "a nan in calib check's table: $(cat "$tmp/out")"
grep -q 'days old' "$tmp/err" && fail "an age made up from a damaged start time: $(cat "$tmp/err")"
# ... and with the age check off (--max-age-days 0) nothing is said of it
$tank calib check --db "$tmp/s.db" --max-age-days 0 >"$tmp/out" 2>"$tmp/err" ||
    fail "calib check --max-age-days 0: $(cat "$tmp/err")"
[ -s "$tmp/err" ] && fail "damaged start time, no age check: $(cat "$tmp/err")"
[ "$(awk '$2 == 1 && $6 == "drag" { print $9 ":" $NF }' "$tmp/out")" = "-:ok" ] ||
    fail "damaged start time row, no age check: $(cat "$tmp/out")"
# readings outside the stored record's range: lc50n's range_hi 50.01391 N
# made 1.01391 in a copy, so the drag of runs 2 and 4 (up to 4.946 and
# 10.15 N) leave it; the zero runs (0.33 N at most) do not.  Warnings are
# counted and exit 0; with the age too (--max-age-days 0.5, the records
# are 1.1 days old at the runs) both are said, OLD,RANGE
cp tests/data/session.db "$tmp/r.db"
sqlite3 "$tmp/r.db" "UPDATE calibrations SET record = replace(record, 'range_hi = 50.01391', \
    'range_hi = 1.01391') WHERE id = 'lc50n-2026-12-12'" || fail "sqlite3 could not edit the copy"
$tank calib check --db "$tmp/r.db" --session 1 >"$tmp/out" 2>"$tmp/err" ||
    fail "calib check, range: $(cat "$tmp/err")"
[ "$(awk '$6 == "drag" { printf "%s:%s ", $2, $NF }' "$tmp/out")" = "1:ok 2:RANGE 3:ok 4:RANGE " ] ||
    fail "calib check, range: $(cat "$tmp/out")"
[ "$(tail -n 1 "$tmp/out")" = "4 runs, 12 calibrated channels checked, 2 warnings" ] ||
    fail "calib check, range: $(tail -n 1 "$tmp/out")"
[ "$(grep -c 'leave the valid range 0..1.014 N of lc50n-2026-12-12' "$tmp/err")" -eq 2 ] ||
    fail "calib check, range: $(cat "$tmp/err")"
$tank calib check --db "$tmp/r.db" --session 1 --max-age-days 0.5 >"$tmp/out" 2>"$tmp/err" ||
    fail "calib check, range and age: $(cat "$tmp/err")"
[ "$(awk '$6 == "drag" { printf "%s:%s ", $2, $NF }' "$tmp/out")" = "1:OLD 2:OLD,RANGE 3:OLD 4:OLD,RANGE " ] ||
    fail "calib check, range and age: $(cat "$tmp/out")"
[ "$(tail -n 1 "$tmp/out")" = "4 runs, 12 calibrated channels checked, 12 warnings" ] ||
    fail "calib check, range and age: $(tail -n 1 "$tmp/out")"
# inih takes "key: value" as "key = value" (README calib, towtank-calib(5)):
# each example record written so reads as the same calibration (show's
# summary, every number the parser took), the ", g = 9.80665" in a note
# value included; so that a change of INI reader keeps it deliberately
mkdir "$tmp/colon"
for rec in calib/*.cal; do
	id=$(basename "$rec" .cal)
	sed 's/^\([A-Za-z_0-9]*\) = /\1: /' "$rec" >"$tmp/colon/$id.cal"
	grep -q '^[A-Za-z_0-9]* = ' "$tmp/colon/$id.cal" && fail "$id: a key line left with '='"
	grep -q '^[A-Za-z_0-9]*: ' "$tmp/colon/$id.cal" || fail "$id: no key line with ':'"
	$tank calib show "$id" --dir calib | sed '/^$/q' >"$tmp/a" || fail "show $id"
	$tank calib show "$id" --dir "$tmp/colon" >"$tmp/out" 2>"$tmp/err" ||
		fail "$id with 'key: value' lines refused: $(cat "$tmp/err")"
	sed '/^$/q' "$tmp/out" >"$tmp/b"
	[ "$(wc -l <"$tmp/a")" -ge 8 ] || fail "show $id: no summary: $(cat "$tmp/a")"
	cmp -s "$tmp/a" "$tmp/b" || { diff "$tmp/a" "$tmp/b"; fail "$id read otherwise with ':'"; }
done
echo "t_calib: ok"
