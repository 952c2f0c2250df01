#!/bin/sh
# t_report_checks_tmp.sh - test_report_checks leaves nothing in /tmp, its
# cases passed or failed.  Each case that writes figures makes a directory
# /tmp/test_report_checks.PID.db.SUFFIX and removed it at its own end, so
# a failed assertion, which jumps past that end, left it behind (dozens
# collected on a machine that had run failing builds).  Here a gnuplot
# that refuses every script (first in PATH: the capture wrapper and the
# report run the gnuplot PATH finds) fails every case that draws, after
# its directory is made; the program must fail those cases and leave no
# /tmp/test_report_checks.PID.* at all.  The passing run is the suite's
# own test_report_checks.
set -eu
: "${TOP:=.}" "${BUILD:=build}"
TOP=$(cd "$TOP" && pwd -P)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_report_checks_tmp
fail() { echo "FAIL: $*"; exit 1; }
prog=$TOP/$BUILD/tests/test_report_checks
case $BUILD in /*) prog=$BUILD/tests/test_report_checks ;; esac
[ -x "$prog" ] || fail "$prog not built"

mkdir "$tmp/path"
printf '#!/bin/sh\ncat > /dev/null\necho "gnuplot: refused (t_report_checks_tmp)" >&2\nexit 1\n' > "$tmp/path/gnuplot"
chmod +x "$tmp/path/gnuplot"
rc=0
PATH="$tmp/path:$PATH" CMOCKA_MESSAGE_OUTPUT=TAP \
    sh -c 'echo $$ > "$1"; exec "$2"' sh "$tmp/pid" "$prog" > "$tmp/out" 2>&1 || rc=$?
p=$(cat "$tmp/pid")
[ "$rc" -ne 0 ] || fail "test_report_checks passed with a gnuplot that refuses every script"
n=$(grep -c '^not ok ' "$tmp/out" || true)
[ "$n" -ge 5 ] || fail "only $n cases failed with a gnuplot that refuses: $(tail -n 20 "$tmp/out")"
left=$(ls -d "/tmp/test_report_checks.$p."* "/tmp/test_report_checks.$p.db" 2> /dev/null || true)
if [ -n "$left" ]; then
	rm -rf $left
	fail "test_report_checks ($n cases failed) left in /tmp: $left"
fi
echo "t_report_checks_tmp: ok ($n cases failed, nothing left)"
