# tests/lib_rig.sh - sourced by the tankd shell tests: the demo rig's three
# standard inputs, so every test wires them, and names their calibration
# records, the same way.
#
# rig_channels: speed on input 0, drag on 1, trim on 2, each with the
# committed calibration record of calib/ (tests set calib_dir to it).
rig_channels() {
	cat <<RIG
[channel speed]
channel = 0
quantity = speed
calib = speed6-2026-12-12
[channel drag]
channel = 1
quantity = drag
calib = lc50n-2026-12-12
[channel trim]
channel = 2
quantity = trim
calib = incl15-2026-12-12
RIG
}
