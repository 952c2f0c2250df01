# tests/vm/tankd.sh - scenario "tankd": towtank's comedi source on the
# real comedi_test board, as at a tank.  Needs the board configured (the
# "kernel" scenario runs board.sh first) and the data disk /dev/vda (ext4,
# made by the host) for the database.
#
# One tankd (config /vm/tankd.conf, on_overrun = restart, database
# /data/tank.db) and three runs driven with the tank command over the
# control socket:
#   1. "steady": run start --duration RUN_S, run wait;
#   2. "overrun": a run whose reader is held back (SIGSTOP of tankd for
#      STOP_S, longer than the kernel buffer lasts at this rate), so the
#      board overruns; tankd must close the run as overrun and restart the
#      command (the status after shows data flowing again);
#   3. "sigterm": a run ended by SIGTERM after TERM_S; tankd must flush and
#      exit 0, and keep every scan it had acknowledged ("committed" in
#      tank status just before the signal).
# Then a second tankd on the same database with /vm/tankd-stop.conf (the
# same but on_overrun = stop):
#   4. "overrun-stop": the same stall; tankd must close the run as overrun
#      and leave the command stopped: idle, answering, no scans arriving;
#   5. "after-stop": run start --duration 1 must start the command again
#      and record; then SIGTERM, exit 0.
# The host checks the database afterwards; this script reports what it saw
# (VMRESULT lines) and the tankd log.  Exit 0 when every step ran.
. /vm/guest.sh
. /vm/params
export TANK_SOCKET=/run/tankd.sock

vm_mount_disk /dev/vda /data
# die: the daemon's log first, so a failure here shows what tankd said.
tankd_log=/tmp/tankd.log
die() {
	sed 's/^/tankd-log: /' "$tankd_log"
	vm_fail "$@"
}
# start_tankd CONF LOG: tankd in the background ($pid), answering
start_tankd() {
	tankd_log=$2
	tankd -d -v -f "$1" 2>"$2" &
	pid=$!
	i=0
	until tank status >/dev/null 2>&1; do
		kill -0 $pid 2>/dev/null || die "tankd died at start ($1)"
		i=$((i + 1))
		[ $i -lt 400 ] || die "tankd did not answer on $TANK_SOCKET within 40 s"
		sleep 0.1
	done
}
# 0. tankd -n against the real driver: the test's config passes, and the
# board's refusals name the line of the key that asked (a channel's range
# the board lacks; a subdevice that is not an analogue input)
tankd -n -f /vm/tankd.conf 2>/tmp/n.out
vm_result n_ok_exit "$?"
vm_result n_ok_said "$(grep -c ': configuration OK (3 channels, source comedi)$' /tmp/n.out)"
sed '/^\[channel flat\]$/,$ s/^range = 0$/range = 99/' /vm/tankd.conf >/tmp/n-range.conf
tankd -n -f /tmp/n-range.conf 2>/tmp/n.out
vm_result n_range_exit "$?"
vm_result n_range_line "$(sed -n 's|^tankd: /tmp/n-range\.conf:\([0-9]*\): range: \[channel flat\]: input 2 range 99 does not exist on /dev/comedi0: .*|\1|p' /tmp/n.out)"
sed 's/^subdevice = 0$/subdevice = 1/' /vm/tankd.conf >/tmp/n-subdev.conf
tankd -n -f /tmp/n-subdev.conf 2>/tmp/n.out
vm_result n_subdev_exit "$?"
vm_result n_subdev_line "$(sed -n 's|^tankd: /tmp/n-subdev\.conf:\([0-9]*\): daq\.subdevice: /dev/comedi0 subdevice 1 is not an analogue input$|\1|p' /tmp/n.out)"

start_tankd /vm/tankd.conf /tmp/tankd.log
vm_result tankd_up_s "$(vm_uptime)"
say() { echo "tankd-scenario: $*"; }
st() { tank status | sed -n "s/^$1: //p"; }
# stall: hold the reader back longer than the kernel buffer lasts
stall() {
	sleep 1
	kill -STOP $pid
	sleep "$STOP_S"
	kill -CONT $pid
}

tank session new --tank vm --model comedi_test --operator vmtest \
	--note "kernel-driver test: comedi_test ${AMPLITUDE_UV} uV, ${PERIOD_US} us" ||
	die "tank session new"

# 1. steady run of a stated duration
t0=$(vm_uptime)
tank run start --speed 1 --duration "$RUN_S" --note steady >/tmp/r1 || die "run 1 start"
say "$(cat /tmp/r1)"
timeout $((${RUN_S%.*} + 20)) tank run wait >/tmp/r1w || die "run 1 did not end within 20 s of its duration"
say "$(cat /tmp/r1w)"
vm_result run1_id "$(sed -n 's/^run \([0-9]*\) .*/\1/p' /tmp/r1)"
vm_result run1_wall_s "$(echo "$t0 $(vm_uptime)" | awk '{printf "%.2f", $2 - $1}')"
vm_result achieved_hz "$(st achieved_hz)"

# 2. overrun: hold the reader back longer than the kernel buffer lasts
tank run start --speed 1 --note overrun >/tmp/r2 || die "run 2 start"
say "$(cat /tmp/r2)"
vm_result run2_id "$(sed -n 's/^run \([0-9]*\) .*/\1/p' /tmp/r2)"
stall
timeout 15 tank run wait >/tmp/r2w || { tank run stop >/dev/null 2>&1; die "run 2 still open 15 s after the overrun"; }
say "$(cat /tmp/r2w)"
vm_result run2_status "$(sed -n 's/^run [0-9]* \([a-z_]*\): .*/\1/p' /tmp/r2w)"
# The command must have been restarted: data flows again.
vm_result run2_acquisition_after "$(st acquisition)"
s0=$(st stream_s)
sleep 1.5
s1=$(st stream_s)
vm_result restart_stream_gain_s "$(echo "$s0 $s1" | awk '{printf "%.3f", $2 - $1}')"

# 3. SIGTERM during a run
tank run start --speed 1 --note sigterm >/tmp/r3 || die "run 3 start"
say "$(cat /tmp/r3)"
vm_result run3_id "$(sed -n 's/^run \([0-9]*\) .*/\1/p' /tmp/r3)"
sleep "$TERM_S"
committed=$(st committed)
vm_result run3_committed_before_term "$committed"
kill -TERM $pid
wait $pid
rc=$?
vm_result tankd_term_exit "$rc"
if [ -S "$TANK_SOCKET" ]; then vm_result socket_left_behind yes; else vm_result socket_left_behind no; fi
vm_send tankd.log /tmp/tankd.log

# 4. overrun under on_overrun = stop: the command stays stopped
vm_result stop_part_start_s "$(vm_uptime)"
start_tankd /vm/tankd-stop.conf /tmp/tankd-stop.log
tank run start --speed 1 --note overrun-stop >/tmp/r4 || die "run 4 start"
say "$(cat /tmp/r4)"
vm_result run4_id "$(sed -n 's/^run \([0-9]*\) .*/\1/p' /tmp/r4)"
stall
timeout 15 tank run wait >/tmp/r4w || { tank run stop >/dev/null 2>&1; die "run 4 still open 15 s after the overrun"; }
say "$(cat /tmp/r4w)"
vm_result run4_status "$(sed -n 's/^run [0-9]* \([a-z_]*\): .*/\1/p' /tmp/r4w)"
vm_result run4_state_after "$(st state)"
vm_result run4_acquisition_after "$(st acquisition)"
s0=$(st stream_s)
sleep 1
s1=$(st stream_s)
vm_result stop_stream_gain_s "$(echo "$s0 $s1" | awk '{printf "%.3f", $2 - $1}')"

# 5. the next run starts the command again
tank run start --speed 1 --duration 1 --note after-stop >/tmp/r5 || die "run 5 start"
say "$(cat /tmp/r5)"
vm_result run5_id "$(sed -n 's/^run \([0-9]*\) .*/\1/p' /tmp/r5)"
timeout 20 tank run wait >/tmp/r5w || die "run 5 did not end within 20 s of its 1 s"
say "$(cat /tmp/r5w)"
vm_result run5_acquisition_after "$(st acquisition)"
kill -TERM $pid
wait $pid
vm_result tankd2_term_exit "$?"
vm_send tankd-stop.log /tmp/tankd-stop.log
sync
umount /data || vm_fail "cannot unmount /data"
vm_result tankd_done_s "$(vm_uptime)"
exit 0
