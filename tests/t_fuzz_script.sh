#!/bin/sh
# t_fuzz_script.sh - scripts/fuzz refuses a FUZZ_ONLY that names no harness
# (it used to build, run nothing and exit 0, so `FUZZ_ONLY=fuzz_vary`, the
# file's name, looked like a clean run), and takes the harness's file name
# as well as its short name.  Only the check before any build is run here.
set -u
: "${TOP:=.}"
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cd "$TOP" || fail "no $TOP"
FUZZ_ONLY=nosuch scripts/fuzz >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "FUZZ_ONLY=nosuch exited $rc, want 2"
grep -q "FUZZ_ONLY=nosuch: no harness tests/fuzz/fuzz_nosuch.c" "$tmp/err" ||
	fail "message: $(cat "$tmp/err")"
grep -q " vary " "$tmp/err" || fail "the message does not list the harnesses: $(cat "$tmp/err")"
[ -s "$tmp/out" ] && fail "printed on stdout: $(cat "$tmp/out")"
# the file's name is the harness's (checked without running it: a harness
# that exists passes the check, so only the refusal is looked for)
FUZZ_ONLY=fuzz_nosuch scripts/fuzz >/dev/null 2>"$tmp/err2"
grep -q "FUZZ_ONLY=nosuch:" "$tmp/err2" || fail "fuzz_ prefix not taken off: $(cat "$tmp/err2")"
exit 0
