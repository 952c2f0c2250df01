#!/bin/sh
# t_db_large.sh - tank reads a database file larger than 2 GiB.
#
# 16 channels of 2-byte counts at 50 kHz fill 2 GiB in 22 minutes.  On a
# 32-bit board (Debian's i386 or armhf ABI) a program built without a
# 64-bit off_t gets EOVERFLOW from stat() of a file that size: db_open's
# check that the file exists said "cannot open database: Value too large
# for defined data type" and `tank runs` and `tank export` refused the
# recording (scripts/foreign-arch i386 showed it).  config.mk's CSTD now
# asks glibc for the 64-bit interfaces.  The file here is the committed
# session grown to 3 GiB with a hole (no disk is used for it): SQLite
# reads the page count from the header and never looks past it.  On
# x86_64 off_t is 64 bits anyway; the test holds the fix on 32-bit builds.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_db_large
cli_session_copy
$tank export --db "$db" --run 2 --csv >"$tmp/small.csv" || fail "export of the copy"
truncate -s 3G "$db" || fail "truncate -s 3G"
[ "$(wc -c <"$db")" -eq 3221225472 ] || fail "the copy is not 3 GiB"

$tank runs --db "$db" >"$tmp/runs" 2>"$tmp/err" || { cat "$tmp/err"; fail "tank runs of a 3 GiB file"; }
grep -q 'first run, calm water' "$tmp/runs" || { cat "$tmp/runs"; fail "tank runs: no run listed"; }
$tank export --db "$db" --run 2 --csv >"$tmp/big.csv" 2>"$tmp/err" || {
	cat "$tmp/err"; fail "tank export of a 3 GiB file"; }
cmp -s "$tmp/small.csv" "$tmp/big.csv" || fail "run 2 exported from the 3 GiB file differs"
echo "a 3 GiB database: listed and run 2 exported as from the 2 MB one"
