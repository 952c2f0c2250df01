#!/bin/sh
# t_report_labels.sh - what the report's labels say is what applies.
#
# On copies of tests/data/session.db (recorded at towtank 0.1.0, its
# sessions.software_version '0.1.0 (cebbcaf)', read back with sqlite3):
#  - the two software cells of the Test conditions have one form,
#    "towtank VERSION (COMMIT)": the recorded one was the bare version;
#  - with the session's scale set to 20 (the vehicle file's is 15.28), the
#    lambda warning stands in the Test conditions and in the model-scale
#    comparison (R/W there divides by the vehicle file's mass), not only
#    in the full-scale section;
#  - each comparison figure is followed by what its error bars show: the
#    largest U = 2u (comparison.csv's 2 u_r_over_w, printed %.2g) and, the
#    file's U of R/W being 0.0015 against a span of 0.55, that every bar
#    hides behind its symbol (radius 0.7 % of the span, measured on the
#    PNG: 7 px across of a 485 px plot); with the drag record's hysteresis
#    made 2.73 N (sqlite3; U of R/W 0.089) the R/W sentences say no such
#    thing.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_report_labels
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to read the session"

cli_session_copy
rec=$(sqlite3 "$db" "SELECT software_version FROM sessions WHERE id = 1")
case "$rec" in towtank*|'') fail "expected a bare recorded version, got '$rec'" ;; esac

$tank report --db "$db" --session 1 --out "$tmp/r1" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report: $(cat "$tmp/err")"
grep -qF "| software that recorded the session | towtank $rec |" "$tmp/r1/report.md" ||
	fail "recorded version: $(grep -F 'software that recorded' "$tmp/r1/report.md")"
grep -qF "<tr><td>software that recorded the session</td><td>towtank $rec</td></tr>" \
    "$tmp/r1/report.html" || fail "recorded version (html)"
grep -q "| software that wrote this report | towtank [0-9]" "$tmp/r1/report.md" ||
	fail "reporting version: $(grep -F 'software that wrote' "$tmp/r1/report.md")"

# section NAME FILE: the lines of report.md's section "## NAME" up to the next "## ".
section() { awk -v h="## $1" '$0 == h { on = 1; next } on && /^## / { exit } on' "$2"; }

sqlite3 "$db" "UPDATE sessions SET scale = 20" || fail "sqlite3"
$tank report --db "$db" --session 1 --out "$tmp/r2" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report (scale 20): $(cat "$tmp/err")"
for s in "Test conditions" "Comparison with the prediction (model scale)" \
    "Full scale (2-D extrapolation, ITTC)"; do
	section "$s" "$tmp/r2/report.md" | grep -q "Warning: the session records lambda = 20, which differs from the vehicle file's 15.28" ||
		fail "no lambda warning in section '$s'"
done
section "Comparison with the prediction (model scale)" "$tmp/r2/report.md" |
    grep -q "mass 1.803 kg in R/W" || fail "the model-scale warning does not name the mass used"
# ... and none where the scales agree.
grep -q "Warning: the session records lambda" "$tmp/r1/report.md" && fail "warning at equal scales"

# bars N FILE: the Nth "Error bars" sentence of report.md (1 resistance, 2 trim, 3 and 4 full scale).
bars() { grep '^Error bars: U = 2u of each test point' "$2" | sed -n "$1p"; }
# umax DIR: the largest 2 u_r_over_w of comparison.csv (column 9), as the report prints it.
umax() { awk -F, 'NR > 1 && 2 * $9 > m { m = 2 * $9 } END { printf "%.2g", m }' "$1/comparison.csv"; }
for n in 1 2 3 4; do
	bars $n "$tmp/r1/report.md" | grep -q 'hidden behind it\.$' ||
		fail "figure $n: bars not said hidden: $(bars $n "$tmp/r1/report.md")"
done
u=$(umax "$tmp/r1")
bars 1 "$tmp/r1/report.md" | grep -qF "at most $u (run " || fail "largest U $u: $(bars 1 "$tmp/r1/report.md")"
cp tests/data/session.db "$tmp/h.db" && chmod u+w "$tmp/h.db" || fail "copy"
sqlite3 "$tmp/h.db" "UPDATE calibrations SET record = replace(record, 'hysteresis = 0.02729967101',
    'hysteresis = 2.729967101') WHERE id = 'lc50n-2026-12-12'" || fail "sqlite3"
$tank report --db "$tmp/h.db" --session 1 --out "$tmp/r3" --quiet >/dev/null 2>"$tmp/err" ||
	fail "tank report (large hysteresis): $(cat "$tmp/err")"
u=$(umax "$tmp/r3")
[ "$u" = 0.089 ] || fail "large hysteresis: U of R/W $u, expected 0.089"
for n in 1 3; do
	bars $n "$tmp/r3/report.md" | grep -qF "at most $u (run " ||
		fail "figure $n: $(bars $n "$tmp/r3/report.md")"
	bars $n "$tmp/r3/report.md" | grep -q 'hidden' && fail "figure $n: U $u said hidden"
done
bars 2 "$tmp/r3/report.md" | grep -q 'hidden behind it\.$' || fail "trim bars (unchanged) not hidden"
exit 0
