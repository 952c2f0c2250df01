# tests/lib_cli.sh - sourced by the shell tests that run tank alone (no
# tankd) on a copy of the committed session: the prologue they share, so
# each finds tank, makes and removes its scratch directory and says a
# failure the same way.
#
# cli_tmp NAME: $tank, tank from $BIN (under $TOP unless absolute) behind
# $TANK_VALGRIND; a scratch directory /tmp/NAME.XXXXXX in $tmp, removed at
# exit; the working directory $TOP (the tests name tests/data/ from there).
cli_tmp() {
	tank="${TANK_VALGRIND:-} $TOP/$BIN/tank"
	case "$BIN" in /*) tank="${TANK_VALGRIND:-} $BIN/tank" ;; esac
	tmp=$(mktemp -d "/tmp/$1.XXXXXX")
	trap 'rm -rf "$tmp"' EXIT
	cd "$TOP" || exit 1
}

# fail WHAT...: says FAIL: WHAT and ends the test with exit 1.
fail() { echo "FAIL: $*"; exit 1; }

# cli_session_copy: $db, a copy of tests/data/session.db in $tmp that the
# test may write (the file in the tree stays as it is).
cli_session_copy() {
	db=$tmp/s.db
	cp tests/data/session.db "$db" || fail "copy of tests/data/session.db"
	chmod u+w "$db"
}

# cli_as_nobody PROGRAM: $as, the words that run a command as nobody
# (setpriv) when the test runs as root, where access() says every file is
# writable and a read-only path cannot be tried; empty for any other
# user.  Ends the test as skipped (77) where root has no setpriv or no
# user nobody, or where nobody cannot run PROGRAM (a container whose root
# cannot take uid 65534, a tree nobody cannot reach): that is not tank's
# failure.
cli_as_nobody() {
	as=
	[ "$(id -u)" -eq 0 ] || return 0
	command -v setpriv >/dev/null 2>&1 && getent passwd nobody >/dev/null || {
		echo "root without setpriv or user nobody: skipped"; exit 77; }
	as="setpriv --reuid=65534 --regid=65534 --clear-groups"
	# shellcheck disable=SC2086 # $as is a command and its options
	$as "$1" --help >/dev/null 2>&1 || {
		echo "root, and setpriv cannot run $1 as nobody here: skipped"; exit 77; }
}
