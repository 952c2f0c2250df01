#!/bin/sh
# t_db_readonly_link.sh - a read-only command given a symlink to a
# recording leaves nothing beside the recording.
#
# SQLite follows the link and makes the -wal and -shm beside the file it
# names.  db_open judged by the link's own directory whether it could
# remove them at its close: a link in a directory the user cannot write,
# to a recording in one the user can, opened read-only, and `tank runs`
# left both beside the recording.  Now the directory judged is the
# recording's.  As root every directory is writable (access() says so),
# so the commands run as nobody there (setpriv); skipped without it, and
# where setpriv cannot make tank run as nobody (a container whose root
# cannot take uid 65534, a tree nobody cannot reach): that failed the
# test, as if tank had.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_cli.sh"
cli_as_nobody "$BIN/tank"
S=$(mktemp -d /tmp/t_db_readonly_link.XXXXXX)
trap 'chmod -R u+w "$S"; rm -rf "$S"' EXIT
chmod 755 "$S"
mkdir "$S/rec" "$S/links"
cp "$TOP/tests/data/session.db" "$S/rec/s.db"
ln -s ../rec/s.db "$S/links/s.db"
if [ -n "$as" ]; then
	chown -R 65534 "$S/rec"	# the recording's directory nobody's, the link's root's
else
	chmod 555 "$S/links"
fi

# shellcheck disable=SC2086 # $as is a command and its options
$as "$BIN/tank" runs --db "$S/links/s.db" >"$S/out" 2>"$S/err" || {
	cat "$S/err"; echo "tank runs through the link failed"; exit 1; }
grep -q 'first run, calm water' "$S/out" || { cat "$S/out"; echo "tank runs: no run listed"; exit 1; }
left=$(ls -A "$S/rec")
[ "$left" = "s.db" ] || { echo "beside the recording after tank runs through a link: $left"; exit 1; }
echo "tank runs through a link from a read-only directory: nothing left beside the recording"
