#!/bin/sh
# t_db_readonly_dir.sh - a recording in a directory the user cannot write
# (a read-only medium, another user's directory, tankd's once it stopped)
# is refused by a reading command with what is wrong and what to do.
#
# Every towtank database is a WAL file; SQLite reads one through a -shm
# beside it, and with the directory unwritable and no -shm there it
# cannot make one: `tank runs` said "reading the schema version: attempt
# to write a readonly database", naming a write a listing never asks for.
# As root every directory is writable, so the command runs as nobody
# (setpriv), as in t_db_readonly_link.sh; skipped where it cannot.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_cli.sh"
cli_as_nobody "$BIN/tank"
S=$(mktemp -d /tmp/t_db_readonly_dir.XXXXXX)
trap 'chmod -R u+w "$S"; rm -rf "$S"' EXIT
chmod 755 "$S"
mkdir "$S/ro"
cp "$TOP/tests/data/session.db" "$S/ro/s.db"
chmod 444 "$S/ro/s.db"
chmod 555 "$S/ro"	# root's, and no one's to write
for args in "runs" "export --run 2 --csv" "calib history"; do
	# shellcheck disable=SC2086 # $as is a command and its options, $args the command's words
	rc=0
	$as "$BIN/tank" $args --db "$S/ro/s.db" >"$S/out" 2>"$S/err" || rc=$?
	[ $rc -eq 1 ] || { echo "FAIL: tank $args of a file in a read-only directory exited $rc (expected 1)"; exit 1; }
	grep -q "^tank [a-z ]*: $S/ro/s.db: cannot be read here: SQLite reads a WAL database through a -shm file beside it, and this user cannot make one in its directory" "$S/err" || {
		echo "FAIL: tank $args: $(cat "$S/err")"; exit 1; }
done
[ "$(ls "$S/ro")" = s.db ] || { echo "FAIL: left beside the file: $(ls "$S/ro")"; exit 1; }
exit 0
