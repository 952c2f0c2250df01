#!/bin/sh
# t_calib_apply_race.sh - calib apply --session works the speeds out before
# it takes the write lock; a speed must still be the one tankd's rule gives
# once the lock is held: the first speed channel with a record.
#
# A run with two tachometers: speedA (input 0, no record) and speedB
# (input 1, speed6).  `calib apply --session 1 --channel speedB --calib
# speed6-new` (speed6 fitted again with 1 % more volts) checks the run,
# worked out speedB's speed under speed6-new, then waits for the lock that
# another writer holds; that one gives speedA the speed6 record (what
# `tank calib apply --run 1 --channel speedA` does) and commits.  speedA
# is then the run's speed channel: its speed is what the same apply stores
# after that change done first (serial.db), exactly (the same code on the
# same counts).  Before, the apply stored speedB's speed from before the
# lock: 1.97988 m/s against 1.99474 (0.75 % off).
set -eu
: "${BIN:=bin}" "${TOP:=.}"
BIN=$(cd "$BIN" && pwd)
. "$TOP/tests/lib_rig.sh"
rig_tmp t_calib_apply_race
cd "$tmp"
T="$BIN/tank"
rig_calib_speed6_new
cp "$TOP/tests/data/response.csv" .
{ rig_sim_conf rate_hz=1000 socket=rec.sock && cat; } > rec.conf <<CONF
[channel speedA]
channel = 0
quantity = speed
sim_noise = 0.05
[channel speedB]
channel = 1
quantity = speed
calib = speed6-2026-12-12
CONF
rig_tankd_start rec.conf rec.log rec.sock
$T session new --tank t --model m --socket rec.sock > /dev/null
$T run start --speed 2 --duration auto --socket rec.sock > /dev/null
$T run wait --socket rec.sock | grep -q "ok: 15500 scans, 0 lost"
rig_tankd_stop
GIVE="UPDATE channels SET calib_id = 'speed6-2026-12-12', unit = 'm/s' WHERE name = 'speedA';"
cp tank.db serial.db
sqlite3 serial.db "$GIVE"
$T calib apply --session 1 --channel speedB --calib speed6-new --db serial.db > /dev/null
# the other writer: the lock first (then 'locked'), the change 2 s later
printf 'BEGIN IMMEDIATE;\n.shell touch locked\n.shell sleep 2\n%s\nCOMMIT;\n' "$GIVE" |
    sqlite3 tank.db > other.out 2>&1 &
other=$!
rig_until 200 0.01 test -e locked || { cat other.out; exit 1; }
$T calib apply --session 1 --channel speedB --calib speed6-new --db tank.db > apply.out
wait $other
[ "$(sqlite3 tank.db "SELECT calib_id FROM channels WHERE name = 'speedA'")" = speed6-2026-12-12 ] ||
    { echo "the other writer's change is not in"; exit 1; }
want=$(sqlite3 serial.db "SELECT measured_speed_mps FROM runs WHERE id = 1")
got=$(sqlite3 tank.db "SELECT measured_speed_mps FROM runs WHERE id = 1")
[ -n "$want" ] && [ "$got" = "$want" ] ||
    { echo "measured speed $got m/s, tankd's rule gives $want (speedA's)"; exit 1; }
echo "measured speed $got m/s: speedA's, given its record while the apply waited"
