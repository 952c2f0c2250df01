#!/bin/sh
# t_demo_close.sh - the closing lines of `make demo` (daq/demo/closeness.awk):
# how closely the chain gave its truth back, against the prediction and
# against the table the sim actually towed.  Before, the demo printed only
# the first figure, which holds the table's print rounding (r_total_n to
# 0.01 N: up to 0.00026 of the 0.0004 the demo reported) as if it were the
# chain's error.  The numbers below are worked by hand from the inputs.
set -eu
: "${TOP:=.}"
TOP=$(cd "$TOP" && pwd)
tmp=$(mktemp -d /tmp/t_demo_close.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "t_demo_close: $*" >&2; exit 1; }

# table: 1 N at 1 m/s, 3 N at 2 m/s, a row the model did not solve between
cat > "$tmp/response.csv" <<'T'
fn_vol,speed_mps,trim_deg,r_total_n,status
0.9,1.0000,1.0,1.00,ok
1.2,1.5000,nan,nan,not_converged
1.8,2.0000,2.0,3.00,out_of_range
T
# run 2: 1.5 m/s, 2.1 N, W = 2.1 / 0.21 = 10 N; the table gives 2.0 N there
#        (linear between 1 and 2 m/s): |2.1 - 2.0| / 10 = 0.0100
# run 4: 0.5 m/s, below the table: from rest, 0.5 / 1 * 1.00 = 0.5 N: 0
# run 6: drag 0, r_over_w 0: no weight, left out of the second figure
# (run 2's quoted "why", commas and all, comes before the numbers read)
cat > "$tmp/runs.csv" <<'T'
run,seq,why,speed_mps,drag_n,r_over_w,note
2,2,"a ""why"", with a comma",1.5,2.1,0.21,"a, note"
4,4,,0.5,0.5,0.05,
6,6,,0.01,0,0,
T
# |test - pred|: run 2 0.005 (u 0.01: within 2u), run 4 0.0001 (u 0.0001:
# within), run 6 0.0003 (u 0.0001: not within)
cat > "$tmp/comparison.csv" <<'T'
run,seq,speed_mps,r_over_w_test,r_over_w_pred,u_r_over_w
2,2,1.5,0.21,0.205,0.01
4,4,0.5,0.05,0.0501,0.0001
6,6,0.01,0,0.0003,0.0001
T
out=$(awk -f "$TOP/daq/demo/closeness.awk" "$tmp/response.csv" "$tmp/runs.csv" \
	"$tmp/comparison.csv") || fail "closeness.awk failed"
echo "$out" | grep -qx "demo: 3 runs compared; largest |R/W test - prediction| 0.0050; 2 of 3 within twice u_r_over_w" ||
	fail "first line: $out"
echo "$out" | grep -q "^demo: largest |R/W test - the sim's table| 0.0100 over 2 runs " ||
	fail "second line: $out"

# a table without its drag column is an error naming the file, not a figure
sed 's/r_total_n/r_hydro_n/' "$tmp/response.csv" > "$tmp/bad.csv"
if awk -f "$TOP/daq/demo/closeness.awk" "$tmp/bad.csv" "$tmp/runs.csv" \
	"$tmp/comparison.csv" > "$tmp/out" 2> "$tmp/err"; then
	fail "a table without r_total_n was accepted"
fi
grep -q "bad.csv: no speed_mps or r_total_n column" "$tmp/err" || fail "error: $(cat "$tmp/err")"
[ ! -s "$tmp/out" ] || fail "figures printed for a bad table: $(cat "$tmp/out")"

# scripts/demo prints both figures through this script
grep -q 'daq/demo/closeness.awk' "$TOP/scripts/demo" || fail "scripts/demo does not use closeness.awk"

# ... in the C locale, whatever the caller's: under de_DE.UTF-8 awk read
# 0.21 as 0 and printed commas (mawk: "largest ... 0,0000; 3 of 3 within",
# the second line missing), a perfect agreement that was none.  Where a
# comma locale is generated, the figures above come back under it as
# scripts/demo sets it; scripts/demo exports LC_ALL=C before its first awk.
first_awk=$(grep -n 'awk ' "$TOP/scripts/demo" | grep -v '^[0-9]*:#' | head -n 1 | cut -d: -f1)
lc=$(grep -n '^export LC_ALL=C$' "$TOP/scripts/demo" | head -n 1 | cut -d: -f1)
[ -n "$lc" ] && [ "$lc" -lt "$first_awk" ] ||
	fail "scripts/demo runs awk (line $first_awk) before export LC_ALL=C"
for L in de_DE.UTF-8 fr_FR.UTF-8; do
	locale -a 2>/dev/null | grep -qix "$(echo "$L" | sed 's/UTF-8/utf-\{0,1\}8/')" || continue
	out=$(LANG=$L LC_ALL=$L sh -c 'export LC_ALL=C; exec awk -f "$1" "$2" "$3" "$4"' sh \
	    "$TOP/daq/demo/closeness.awk" "$tmp/response.csv" "$tmp/runs.csv" "$tmp/comparison.csv")
	echo "$out" | grep -q "prediction| 0.0050; 2 of 3 within" || fail "under $L: $out"
done
echo "t_demo_close: ok"
