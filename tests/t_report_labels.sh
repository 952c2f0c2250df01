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
#    in the full-scale section.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
tmp=$(mktemp -d /tmp/t_report_labels.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$TOP" || exit 1
command -v sqlite3 >/dev/null 2>&1 || fail "sqlite3 (the command) is needed to read the session"

db=$tmp/s.db
cp tests/data/session.db "$db" || fail "copy of tests/data/session.db"
chmod u+w "$db"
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
exit 0
