#!/bin/sh
# tests/data/make-session.sh - how tests/data/session.db was made (once;
# the tests replay the committed file and never run this).
#
# The sim source (sim.conf: 100 Hz, 3 channels with the calibrations of
# calib/, the synthetic response.csv, a 12 m tank, seed 42) records a
# session of two runs from plan.csv, each after a zero record at rest,
# and an operator note at the end: 4 runs, 1 825 scans in all.
#
#   cd tests/data && sh make-session.sh ../../bin
set -eu
bin=${1:-../../bin}
rm -f session.db session.db-wal session.db-shm make-session.sock
"$bin/tankd" -d -f sim.conf 2> make-session.log &
pid=$!
export TANK_SOCKET=make-session.sock
# Until tankd answers: the socket file is there from its bind, before it
# listens, and a client in between was refused (under qemu, where that
# takes long enough: scripts/foreign-arch).
until "$bin/tank" status >/dev/null 2>&1; do
	kill -0 $pid 2>/dev/null || { cat make-session.log >&2; exit 1; }
	sleep 0.1
done
"$bin/tank" session new --tank "test tank 12 m" --model "synthetic" --operator tests \
	--water-temp 18.5 --scale 15.28
"$bin/tank" plan plan.csv
"$bin/tank" note "end of the test session"
kill -TERM $pid
wait $pid
rm -f make-session.log
sqlite3 session.db 'PRAGMA integrity_check; SELECT count(*) FROM runs; SELECT sum(n) FROM blocks;'
