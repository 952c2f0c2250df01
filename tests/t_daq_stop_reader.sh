#!/bin/sh
# t_daq_stop_reader.sh - tankd stopped (SIGTERM) while readers have its
# database open: the .db copied alone, without its -wal (a day's recording
# taken on a USB stick), must hold every run and every sample (README
# section schema, the stop's checkpoint).  Two read-only sqlite3 readers
# hold the file as tankd stops: one has read and holds no transaction, one
# is inside a read transaction begun after the last run's close (as a
# tank report reading).  Before, tankd was not the last connection to
# close, so SQLite's checkpoint at the last close did not run: both runs
# stayed in the -wal and the copy held neither.  Sim source at 200 Hz,
# time scale 10.
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_daq_stop_reader
rig_sim_tankd
fail() { echo "$1"; cat "$tmp/tankd.log"; exit 1; }

$T session new --tank t --model m > /dev/null
for n in 1 2; do
	$T run start --speed 1 --duration 0.5 > /dev/null
	$T run wait | grep -qx "run $n ok: 100 scans, 0 lost" || fail "run $n"
done

# reader_start N SQL: sqlite3 -readonly on tank.db reading from a fifo
# (held open on descriptor 3 + N), SQL run at once; back once its result
# is in reader N.out (.once closes the file after the statement)
reader_start() {
	mkfifo "$tmp/r$1.in"
	sqlite3 -readonly "$tmp/tank.db" < "$tmp/r$1.in" > /dev/null 2>&1 &
	eval "exec $((3 + $1))> \"\$tmp/r$1.in\""
	printf '.once %s\n%s\n' "$tmp/r$1.out" "$2" >&$((3 + $1))
	i=0
	until [ -s "$tmp/r$1.out" ]; do
		i=$((i + 1))
		[ $i -lt 100 ] || fail "reader $1 never read"
		sleep 0.05
	done
	[ "$(cat "$tmp/r$1.out")" = 2 ] || fail "reader $1 read '$(cat "$tmp/r$1.out")'"
}
reader_start 1 "SELECT count(*) FROM runs;"
reader_start 2 "BEGIN; SELECT count(*) FROM runs;"

rig_tankd_stop || fail "tankd exited $?"
mkdir "$tmp/stick"
cp "$tmp/tank.db" "$tmp/stick/tank.db"
[ ! -e "$tmp/stick/tank.db-wal" ] || fail "the copy has a -wal"
[ "$(sqlite3 "$tmp/stick/tank.db" "SELECT count(*) FROM runs WHERE status = 'ok'")" = 2 ] ||
	fail "the copy alone holds $(sqlite3 "$tmp/stick/tank.db" "SELECT count(*) FROM runs" 2>&1) runs, not 2"
for n in 1 2; do
	"$BIN/tank" export --db "$tmp/stick/tank.db" --run $n --csv > "$tmp/copy$n.csv" ||
		fail "tank export of run $n from the copy"
	"$BIN/tank" export --db "$tmp/tank.db" --run $n --csv > "$tmp/orig$n.csv" ||
		fail "tank export of run $n from tankd's file"
	[ "$(wc -l < "$tmp/copy$n.csv")" -eq 101 ] || fail "run $n: $(wc -l < "$tmp/copy$n.csv") lines in the copy's export, not 100 scans and a header"
	cmp -s "$tmp/copy$n.csv" "$tmp/orig$n.csv" || fail "run $n's samples differ in the copy"
done
! grep -q 'copy the two together' "$tmp/tankd.log" || fail "tankd said the file lacks commits"
exec 4>&- 5>&-
wait
echo "ok: the .db copied alone after a stop behind two readers holds both runs, every scan"
