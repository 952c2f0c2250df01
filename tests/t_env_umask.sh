#!/bin/sh
# t_env_umask.sh - what tank and tankd create under umask 000 and 077.
#
# Under 000 nothing that is stored is writable by others: a calibration
# record (tank calib fit) is 0644, as the database and its -wal and -shm
# are (SQLite's mode; tankd's lock makes the file with it), and the control
# socket has its socket_mode (0660 by default), not 0777; a calibration
# record was 0666 (fopen's mode), writable by anyone, though tankd trusts
# it.  Under 077 all of them are the owner's alone (0600; the socket its
# socket_mode less nothing: tankd sets it, as tankd.conf(5) says).  The
# report's files follow the umask, as any program's output does (0666
# less the umask), and are said here so that a change is seen.
set -u
: "${BIN:=bin}" "${TOP:=$(pwd)}"
. "$TOP/tests/lib_cli.sh"
cli_tmp t_env_umask
cli_session_copy
. "$TOP/tests/lib_rig.sh"
pid=
trap '[ -z "$pid" ] || kill -TERM "$pid" 2>/dev/null; rm -rf "$tmp"' EXIT
cp tests/data/response.csv "$tmp/"
case $BIN in /*) tankd=$BIN/tankd ;; *) tankd=$TOP/$BIN/tankd ;; esac

mode() { stat -c %a "$1"; }
want() { [ "$(mode "$2")" = "$1" ] || fail "umask $m: $2 is $(mode "$2"), not $1"; }

for m in 000 077; do
	d=$tmp/u$m
	mkdir "$d"
	(
		umask $m
		$tank calib fit calib/points/speed6-2026-12-12.csv --instrument speed6 \
		    --date 2026-12-12 --out "$d/speed6.cal" > /dev/null || exit 1
		$tank report --db "$db" --session 1 --out "$d/report" --quiet > /dev/null || exit 1
	) || fail "umask $m: calib fit or report failed"
	{ rig_sim_conf database="$d/tank.db" socket="$d/tankd.sock" && rig_channels; } > "$d/tankd.conf"
	sed -i "s|^response = response.csv|response = $tmp/response.csv|" "$d/tankd.conf"
	(umask $m && exec "$tankd" -d -f "$d/tankd.conf" > /dev/null 2> "$d/log") &
	pid=$!
	rig_until 100 0.1 "$BIN/tank" status --socket "$d/tankd.sock" > /dev/null 2>&1 ||
		fail "umask $m: tankd did not answer: $(cat "$d/log")"
	if [ $m = 000 ]; then
		want 644 "$d/speed6.cal"
		for f in tank.db tank.db-wal tank.db-shm; do want 644 "$d/$f"; done
		want 660 "$d/tankd.sock"
		want 777 "$d/report"
		want 666 "$d/report/report.html"
	else
		want 600 "$d/speed6.cal"
		for f in tank.db tank.db-wal tank.db-shm; do want 600 "$d/$f"; done
		want 660 "$d/tankd.sock"
		want 700 "$d/report"
		want 600 "$d/report/report.html"
	fi
	kill -TERM "$pid"
	wait "$pid" || fail "umask $m: tankd did not stop cleanly: $(cat "$d/log")"
	pid=
done
echo "t_env_umask: ok"
