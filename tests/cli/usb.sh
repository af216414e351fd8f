#!/bin/sh
# tests/cli/usb.sh - the real binary, through hidapi-libusb and libusb, against emulated P5
# towers (tests/usb/p5emu under umockdev): devices, record against scripted poses and raw
# bytes, live in tmux, unplug and replug, two towers, permission denied, a wrong report
# ID, garbage packets and a stalled endpoint.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/usb
E=$(dirname "$G")/tests/usb/p5emu
mkdir -p "$T"
F12=0c00ff01000c00adff0dffe5ffe4ff50001effcfffdc0066fff600a9ffefffa500cc000300d6feeaffc1009b00c6ffb800d9000000000000000000000000

check() { # what, then a command that must succeed
	what=$1; shift
	if "$@"; then echo "ok - $what"; else echo "not ok - $what"; fi
}
skip_all() { echo "ok - P5 at the USB level # SKIP $1"; exit 0; }

[ -x "$E" ] || skip_all "$E is not built (make check builds it)"
command -v umockdev-wrapper >/dev/null 2>&1 ||
	skip_all "umockdev-wrapper is missing (scripts/deps installs umockdev)"
# a sanitizer build must not insist on coming first in the preload list
ASAN_OPTIONS=verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export ASAN_OPTIONS
emu() { timeout 60 umockdev-wrapper "$E" run --log "$T/emu.log" "$@"; }
gen() { "$E" gen "$1" > "$2" || echo "not ok - p5emu gen $1"; }

printf '0 0 0.05 0.65 0 0 0 0 0 0 0 0\n' > "$T/probe.poses"
gen "$T/probe.poses" "$T/probe.stream"
emu --tower "$T/probe.stream" -- sh -c '[ -n "$UMOCKDEV_DIR" ] && [ -d "$UMOCKDEV_DIR/sys" ]' \
    2> "$T/probe.err" || skip_all "umockdev cannot preload here: $(head -n 1 "$T/probe.err")"

printf '[p5]\nright.path = 1-2:1.1\nleft.path = 1-3:1.1\n' > "$T/p5.conf"
CONF=$T/p5.conf
# rec NAME SECONDS TOWER...: record the towers for SECONDS into $T/NAME.trace (stderr in
# $T/NAME.err) with configuration $CONF; rc is record's status
rec() {
	name=$1 dur=$2
	shift 2
	set -- $(for s in "$@"; do printf -- '--tower %s ' "$s"; done)
	emu "$@" -- "$G" record --config "$CONF" -o "$T/$name.trace" --duration "$dur" \
	    2> "$T/$name.err"
	rc=$?
}
# the 24-byte reports of a stream: a packet starting with 01 and the two after it, 8 and
# 16 ms later (how gen writes them; hand-made packets stand between reports)
reports_of() {
	awk '$2 == "chunk" { t[NR] = $1; b[NR] = $3 }
	    END { for (i = 1; i + 2 <= NR; i++)
	        if (substr(b[i], 1, 2) == "01" && t[i + 1] - t[i] > 0.0079 && t[i + 1] - t[i] < 0.0081 &&
	            t[i + 2] - t[i] > 0.0159 && t[i + 2] - t[i] < 0.0161)
	            print b[i] b[i + 1] b[i + 2] }' "$1"
}

# Times below are from a trace's first sample, which is about the stream's own time (two
# reports after the tower's first packet): how long the program takes to open the glove
# (longer under a sanitizer or a loaded machine) then does not matter.
# near T X Y Z TOL FILE HAND T0 T1: every sample of HAND in [T0, T1] is within TOL of
# (X, Y, Z) in each axis, and there are at least T samples
near() {
	awk -v n="$1" -v x="$2" -v y="$3" -v z="$4" -v tol="$5" -v h="$7" -v t0="$8" -v t1="$9" '
	    function abs(v) { return v < 0 ? -v : v }
	    $1 ~ /^[0-9]/ && $3 != "p5" && $3 != "lost" && first == "" { first = $1 }
	    $2 == h && $3 != "p5" && $3 != "lost" && $1 - first >= t0 && $1 - first <= t1 {
	        c++
	        if (abs($3 - x) > tol || abs($4 - y) > tol || abs($5 - z) > tol) {
	            bad++; if (bad < 4) printf "# t=%s got %s %s %s want %s %s %s tol %s\n", $1, $3, $4, $5, x, y, z, tol
	        }
	    }
	    END { if (c < n) printf "# %d samples in [%s, %s], want %d\n", c, t0, t1, n; exit !(c >= n && bad == 0) }' "$6" >&2
}
# the solver's quantisation bound at depth z (tests/input/test_p5_solve.c)
tol_at() { awk -v z="$1" 'BEGIN { printf "%.4f", 1.5 * z * z / (0.2007 * 512) + 0.001 }'; }

# --- devices ------------------------------------------------------------------------
emu --tower "$T/probe.stream" -- "$G" devices --config "$T/p5.conf" > "$T/dev.out" 2>&1
rc=$?
check "devices exits 0 with a glove" [ "$rc" -eq 0 ]
check "devices lists the data interface, firmware 4.3, type 0 (right), side from the config" \
    grep -q '^1-2:1\.1  *1 (data)  *4\.3  *0 (right)  *right (p5\.right\.path)' "$T/dev.out"
check "devices lists the mouse interface as unused" grep -q '^1-2:1\.0  *0  *(mouse mode' "$T/dev.out"
emu --tower "$T/probe.stream,left" -- "$G" devices > "$T/dev.out" 2>&1
check "a left-hand unit reads as type 1 (left), unassigned" \
    grep -q '^1-2:1\.1 .* 4\.3  *1 (left)  *unassigned' "$T/dev.out"
emu --tower "$T/probe.stream,nof9" -- "$G" devices > "$T/dev.out" 2>&1
rc=$?
check "feature 9 stalling: the firmware reads '?', the glove is still usable (exit 0)" \
    sh -c '[ "$1" -eq 0 ] && grep -q "^1-2:1\.1  *1 (data)  *?  *0 (right)" "$2"' - "$rc" "$T/dev.out"

# --- record against scripted poses and bytes ------------------------------------------
cat > "$T/move.poses" <<'EOF'
# t  x y z (m, tower frame)  yaw pitch roll (deg)  thumb index middle ring pinky
0    0.00 0.05 0.65   0 0 0    5 10 20 30 40
1.0  0.00 0.05 0.65   0 0 0    5 10 20 30 40
1.3  0.08 0.15 0.55   10 -5 5  30 50 40 20 10
3.6  0.08 0.15 0.55   10 -5 5  30 50 40 20 10
EOF
gen "$T/move.poses" "$T/move.stream"
rec move 4 "$T/move.stream"
check "record --source p5 exits 0" [ "$rc" -eq 0 ]
check "the first pose: (0, 0.05, -0.65) in the user frame within the solver's tolerance" \
    near 15 0 0.05 -0.65 "$(tol_at 0.65)" "$T/move.trace" R 0.5 0.95
check "the second pose: (0.08, 0.15, -0.55) within the solver's tolerance" \
    near 20 0.08 0.15 -0.55 "$(tol_at 0.55)" "$T/move.trace" R 2.0 2.65
check "the second pose's orientation (yaw -10, pitch 5, roll 5 in the user frame) and bends" \
    awk 'function abs(v) { return v < 0 ? -v : v }
	$3 != "p5" && first == "" { first = $1 }
	$2 == "R" && $3 != "p5" && $1 - first >= 2.0 && $1 - first <= 2.65 { c++
	    if (abs($6 + 10) > 2 || abs($7 - 5) > 2 || abs($8 - 5) > 2 ||
	        abs($9 - 30/63) > 0.02 || abs($10 - 50/63) > 0.02 || abs($13 - 10/63) > 0.02) bad++ }
	END { exit !(c > 20 && bad == 0) }' "$T/move.trace"
reports_of "$T/move.stream" > "$T/move.reports"
awk '$3 == "p5" { print $NF }' "$T/move.trace" > "$T/move.raw"
check "every raw report line is a report the tower sent, byte for byte" \
    sh -c '[ -s "$1" ] && ! grep -vxFf "$2" "$1"' - "$T/move.raw" "$T/move.reports"
check "raw lines hold nearly all the reports sent (at most 4 lost at the open)" \
    [ "$(wc -l < "$T/move.raw")" -ge $(($(wc -l < "$T/move.reports") - 4)) ]
check "the first raw line carries the features read at open: 9, 12 and 6 as sent" \
    sh -c 'awk '\''$3 == "p5" { print $4, $5, $6; exit }'\'' "$1" | grep -qx "090403 $2 06ededb31d4f"' \
    - "$T/move.trace" "$F12"
check "the emulated glove saw mouse mode turned off (SET_REPORT 05 ff)" \
    grep -q 'set_report 773 05ff' "$T/emu.log"
check "record sums up the right glove: reports, no bad packets, no stalls" \
    grep -q 'right glove (1-2:1.1): [0-9]* reports, 0 bad packets, 0 stalls; connected' "$T/move.err"

# --- unplug and replug mid-record ------------------------------------------------------
cat > "$T/plug.poses" <<'EOF'
0    0.00 0.05 0.65   0 0 0    5 10 20 30 40
7.0  0.00 0.05 0.65   0 0 0    5 10 20 30 40
1.5 unplug
3.0 replug
EOF
gen "$T/plug.poses" "$T/plug.stream"
rec plug 7.5 "$T/plug.stream"
check "record survives an unplug and exits 0" [ "$rc" -eq 0 ]
check "the trace marks the glove lost at the unplug" \
    awk '$2 == "R" && first == "" { first = $1 }
	$2 == "R" && $3 == "lost" { n++; if ($1 - first < 1.35 || $1 - first > 1.9) bad++ }
	END { exit !(n == 1 && !bad) }' \
    "$T/plug.trace"
check "the samples before the unplug are all there (1.5 s at ~41.7 Hz)" \
    awk '$2 == "R" && $3 == "lost" { exit } $2 == "R" && $3 != "p5" { n++ } END { exit !(n >= 58) }' \
    "$T/plug.trace"
check "after the replug the features are read again (9, 12, 6 twice) and mouse mode set again" \
    sh -c '[ "$(grep -c "get_feature 12 -> 62" "$1")" -eq 2 ] &&
	[ "$(grep -c "get_feature 6 -> 6" "$1")" -eq 2 ] && [ "$(grep -c "get_feature 9 -> 3" "$1")" -eq 2 ] &&
	[ "$(grep -c "set_report 773 05ff" "$1")" -eq 2 ]' - "$T/emu.log"
check "the raw line after the replug carries the features again" \
    [ "$(grep -c ' R p5 090403 ' "$T/plug.trace")" -eq 2 ]
check "after the replug the glove is tracked again, with its calibration (positions right)" \
    near 20 0 0.05 -0.65 "$(tol_at 0.65)" "$T/plug.trace" R 5.2 6.9

# --- two towers -------------------------------------------------------------------------
cat > "$T/right.poses" <<'EOF'
0    0.05 0.05 0.65   0 0 0    5 10 20 30 40
3.0  0.05 0.05 0.65   0 0 0    5 10 20 30 40
EOF
cat > "$T/left.poses" <<'EOF'
0    -0.05 0.10 0.60   0 0 0   40 30 20 10 5
0.5  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
0.5  -0.05 0.10 0.60   0 0 0   40 30 20 10 5  1
0.7  -0.05 0.10 0.60   0 0 0   40 30 20 10 5  1
0.7  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
3.0  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
EOF
gen "$T/right.poses" "$T/right.stream"
gen "$T/left.poses" "$T/left.stream"
: > "$T/none.conf"
CONF=$T/none.conf rec two 3.6 "$T/right.stream" "$T/left.stream,left"
check "two towers: record exits 0" [ "$rc" -eq 0 ]
check "two towers: pressing A names the left glove, which is at its own position" \
    near 20 -0.05 0.10 -0.60 "$(tol_at 0.60)" "$T/two.trace" L 1.0 2.3
check "two towers: the other glove takes the right side, at its own position" \
    near 20 0.05 0.05 -0.65 "$(tol_at 0.65)" "$T/two.trace" R 1.0 2.3
reports_of "$T/left.stream" > "$T/two.l"
awk '$2 == "L" && $3 == "p5" { print $NF }' "$T/two.trace" > "$T/two.lr"
check "two towers: each side's raw lines are its own tower's bytes" \
    sh -c '[ -s "$2" ] && ! grep -vxFf "$1" "$2"' - "$T/two.l" "$T/two.lr"

# --- permission denied, wrong report ID ---------------------------------------------------
emu --tower "$T/probe.stream,eacces" -- "$G" devices > "$T/acc.out" 2> "$T/acc.err"
rc=$?
check "permission denied: devices exits 1" [ "$rc" -eq 1 ]
# as devices documents it: the rule installed (then how to apply it) or where to put it
check "permission denied: devices names the node, the udev rule and what to do" \
    sh -c 'grep -q "cannot open" "$1" &&
	grep -q "^/dev/bus/usb/001/002 is not readable and writable by you\.$" "$1" &&
	{ { grep -q "^udev rule: .*/70-glovepup-p5.rules is installed\.$" "$1" &&
	    grep -q "replug the tower, or as root run" "$1"; } ||
	  { grep -q "^udev rule: 70-glovepup-p5.rules is in none of udev.s directories" "$1" &&
	    grep -q "^  install -m 644 .*70-glovepup-p5.rules /etc/udev/rules.d/70-glovepup-p5.rules$" "$1"; }; } &&
	grep -q "udevadm control --reload-rules" "$1"' - "$T/acc.out"
# -o -: the command runs as nobody, who cannot write inside TESTS_TMP
emu --tower "$T/probe.stream,eacces" -- "$G" record -o - --duration 1 > "$T/acc.trace" \
    2> "$T/acc.err"
rc=$?
check "permission denied: record keeps running, exits 0 and says to see devices" \
    sh -c '[ "$1" -eq 0 ] && grep -q "cannot open 1-2:1.1: .*(see glovepup devices)" "$2"' - "$rc" "$T/acc.err"
emu --tower "$T/probe.stream,wrongid" -- "$G" devices > "$T/id.out" 2>&1
rc=$?
check "a reply with the wrong report ID: devices exits 1 and says which report came back" \
    sh -c '[ "$1" -eq 1 ] && grep -q "^1-2:1.1: feature report 12 (LED positions) failed: report ID 6 is not" "$2"' \
    - "$rc" "$T/id.out"

# --- garbage, short packets, wrong input ID, a stalled endpoint ---------------------------
cat > "$T/bad.poses" <<'EOF'
# the bends change all the time, so every report differs
0    0.00 0.05 0.65   0 0 0    0 63 20 30 40
4.6  0.00 0.05 0.65   0 0 0    63 0 20 30 40
0.8 chunk 0102030405
1.0 chunk deadbeefdeadbeef
1.2 chunk 02aabbccddeeff00
1.6 stall 0.8
EOF
gen "$T/bad.poses" "$T/bad.stream"
rec bad 4.3 "$T/bad.stream"
check "garbage and a stall: record exits 0, no crash, no hang" [ "$rc" -eq 0 ]
check "garbage and a stall: the bad packets and the stall are counted and shown" \
    grep -q 'right glove (1-2:1.1): [0-9]* reports, [3-9] bad packets, 1 stalls; .*replug the tower' "$T/bad.err"
check "garbage and a stall: the glove is tracked again after both" \
    near 20 0 0.05 -0.65 "$(tol_at 0.65)" "$T/bad.trace" R 2.9 3.9
reports_of "$T/bad.stream" > "$T/bad.reports"
awk '$3 == "p5" { print $NF }' "$T/bad.trace" > "$T/bad.raw"
check "garbage and a stall: nothing but the tower's own reports was decoded" \
    sh -c '[ -s "$2" ] && ! grep -vxFf "$1" "$2"' - "$T/bad.reports" "$T/bad.raw"

# --- scripts/p5-capture: a capture is a stream the emulator replays ----------------------
# (the tower streams from its first packet on, which `devices` already asks for)
printf '0 0.00 0.05 0.65 0 0 0 0 63 20 30 40\n6 0.00 0.05 0.65 0 0 0 63 0 20 30 40\n' \
    > "$T/hold.poses"
gen "$T/hold.poses" "$T/hold.stream"
emu --tower "$T/hold.stream" -- sh "$(dirname "$0")/../../scripts/p5-capture" -s 2 -g "$G" \
    -c "$T/p5.conf" "$T/cap" > "$T/cap.out" 2>&1
rc=$?
check "p5-capture exits 0 and measures the report rate and the LED geometry" \
    sh -c '[ "$1" -eq 0 ] && grep -q "^# report rate: [0-9]* reports in .* = 4[0-6]\.[0-9]* Hz" "$2" &&
	grep -q "^#   LED 0:  -255 (ref  -255)" "$2"' - "$rc" "$T/cap/report-R.stream"
rec cap 2 "$T/cap/report-R.stream"
check "p5-capture's report replays through the emulator: the same pose" \
    near 20 0 0.05 -0.65 "$(tol_at 0.65)" "$T/cap.trace" R 0.3 1.5
reports_of "$T/hold.stream" > "$T/hold.reports"
awk '$3 == "p5" { print $NF }' "$T/cap.trace" > "$T/cap.raw"
check "p5-capture's report replays byte for byte" \
    sh -c '[ "$(wc -l < "$2")" -ge 40 ] && ! grep -vxFf "$1" "$2"' - "$T/hold.reports" "$T/cap.raw"

# --- live in tmux ----------------------------------------------------------------------
if command -v tmux >/dev/null 2>&1; then
	. "$(dirname "$0")/tmux.inc"
	printf '0 0.00 0.05 0.65 0 0 0 5 10 20 30 40\n40 0.00 0.05 0.65 0 0 0 5 10 20 30 40\n%s\n' \
	    '5 stall 3' > "$T/live.poses"
	gen "$T/live.poses" "$T/live.stream"
	S=gp-usb-live
	tmux new-session -d -s "$S" -x 120 -y 40 \
	    "umockdev-wrapper '$E' run --log '$T/live.log' --tower '$T/live.stream' -- '$G' live --config '$T/p5.conf'; sleep 30"
	live_tracked() { wait_for "tracked" && wait_for "raw  *[+]0\.00  *[+]0\.05  *-0\.65"; }
	check "live shows the right glove tracked at the scripted position" live_tracked
	check "live shows the right glove connected at the tower's rate" wait_for "R connected, 4[0-3] Hz"
	check "live shows a stalled glove as 'no data for N s'" wait_for "R no data for [0-9.]* s"
	# (the packets cut off mid-report by the stall count as bad: "42 Hz, 1 bad pkts")
	check "live shows the glove back after the stall" wait_for "R \(connected, \)*4[0-3] Hz"
	tmux send-keys -t "$S" q
	tmux kill-session -t "$S" 2>/dev/null
else
	echo "ok - live in tmux # SKIP tmux is not installed"
fi
