#!/bin/sh
# t_runtests.sh - scripts/runtests names what a test did to tests/data.
# It is run here in a scratch tree of its own (runtests reads tests/data
# from the directory it runs in), on three shell tests: one that leaves
# the data alone passes; one that removes a file, one that rewrites a
# file's bytes under the same name and size, and one that adds a file
# each count one more failure, and the message names the file removed,
# changed or added.  Before, only a change of names was seen, and the
# message named added files only: "tests/data has changed; new there:"
# and nothing, for a file removed; a file rewritten passed.  And the
# tests run in C.UTF-8, whatever locale the caller's shell has.
set -eu
: "${TOP:=.}"
TOP=$(cd "$TOP" && pwd -P)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_runtests
fail() { echo "FAIL: $*"; exit 1; }

mkdir -p "$tmp/top/tests/data"
cd "$tmp/top"
printf 'one\n' > tests/data/a.csv
printf 'two\n' > tests/data/b.csv
printf 'abc\n' > tests/data/c.db
printf 'exit 0\n' > t_clean.sh
printf 'rm tests/data/b.csv\n' > t_removes.sh
# the same size: only the bytes tell
printf 'printf "abd\\n" > tests/data/c.db\n' > t_changes.sh
printf 'touch tests/data/d.db-wal\n' > t_adds.sh

# run TEST: runtests on TEST alone, its output in $tmp/out, its status in $rc
run() {
	rc=0
	BUILD="$tmp/top/build" BIN=bin SHARED=. sh "$TOP/scripts/runtests" "$1" > "$tmp/out" 2>&1 || rc=$?
}
run t_clean.sh
[ "$rc" -eq 0 ] || fail "a test that leaves tests/data alone failed: $(cat "$tmp/out")"
grep -q 'tests/data' "$tmp/out" && fail "a test that leaves tests/data alone: $(cat "$tmp/out")"

# expect TEST MESSAGE: TEST passes itself, and fails once, on MESSAGE
expect() {
	run "$1"
	[ "$rc" -ne 0 ] || fail "$1 dirtied tests/data and runtests passed: $(cat "$tmp/out")"
	grep -qxF "FAILED  $1: tests/data has changed: $2" "$tmp/out" ||
		fail "$1: want 'tests/data has changed: $2': $(cat "$tmp/out")"
	grep -qx '1 passed, 1 failed' "$tmp/out" || fail "$1: not one pass and one failure: $(cat "$tmp/out")"
}
expect t_removes.sh "removed b.csv"
expect t_changes.sh "changed c.db"
expect t_adds.sh "added d.db-wal"

# The tests run in C.UTF-8 whatever the caller's locale (under de_DE.UTF-8
# their awk read 0.0015 as 0): a test that needs a point passes under
# LC_ALL and LANG of a comma locale.
printf '[ "$LC_ALL" = C.UTF-8 ] || { echo "LC_ALL is $LC_ALL"; exit 1; }\n' > t_locale.sh
LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8 run t_locale.sh
[ "$rc" -eq 0 ] || fail "runtests under LC_ALL=de_DE.UTF-8 gave its test another locale: $(cat "$tmp/out")"

# TSAN=1 (make test-tsan): a ThreadSanitizer report fails the test whose
# program made it, though the test ignores that program's exit (as one
# that kills tankd, or expects it to fail, does), and only that test; a
# threaded program without a race passes.  racer's two threads add to n,
# with the mutex when given an argument, else without (a data race).
cat > racer.c <<'C'
#include <pthread.h>
static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
static int n, locked;
static void *bump(void *arg)
{
	if (locked)
		pthread_mutex_lock(&mu);
	n++;
	if (locked)
		pthread_mutex_unlock(&mu);
	return arg;
}
int main(int argc, char **argv)
{
	pthread_t t;
	locked = argc > 1 && argv[1][0] != '\0';
	if (pthread_create(&t, NULL, bump, NULL) != 0)
		return 2;
	bump(NULL);
	pthread_join(t, NULL);
	return n == 2 ? 0 : 1;
}
C
cc -fsanitize=thread -g -o racer racer.c -lpthread || fail "cc -fsanitize=thread (gcc's libtsan2) did not build racer.c"
printf './racer || :\n' > t_races.sh
printf './racer locked\n' > t_locks.sh
rc=0
TSAN=1 BUILD="$tmp/top/build" BIN=bin SHARED=. sh "$TOP/scripts/runtests" t_races.sh t_locks.sh \
    > "$tmp/out" 2>&1 || rc=$?
[ "$rc" -ne 0 ] || fail "a data race under TSAN=1 passed: $(cat "$tmp/out")"
grep -q '^FAILED  t_races.sh: ThreadSanitizer: 1 report(s) in ' "$tmp/out" ||
	fail "the race's failure does not say its report: $(cat "$tmp/out")"
grep -q '^    WARNING: ThreadSanitizer: data race' "$tmp/out" ||
	fail "the report is not shown: $(cat "$tmp/out")"
grep -q 'FAILED  t_locks.sh' "$tmp/out" && fail "the locked program failed too: $(cat "$tmp/out")"
grep -qx '2 passed, 1 failed' "$tmp/out" || fail "not two passes and one failure: $(cat "$tmp/out")"
grep -q 'data race' build/test-logs/t_races.sh.tsan || fail "t_races.sh.tsan does not keep the report"
echo "t_runtests: ok"
