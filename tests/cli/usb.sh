#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/usb.sh - the real binary, through hidapi-libusb and libusb, against emulated P5
# towers (tests/usb/p5emu under umockdev): devices, record against scripted poses and raw
# bytes, live in tmux, unplug and replug, two towers, permission denied, a wrong report
# ID, garbage packets and a stalled endpoint.
#
# Nothing here races a clock, so a loaded machine or a sanitizer makes it slower, never
# red: the emulator runs with --hold (a packet waits for the program's URB however late,
# and the stream's clock with it) and `record` runs until the emulator's --stop says the
# stream is over; samples are placed on the stream's own time line by the raw report
# they decode (stamp), not by when the program happened to read them; rates are counts
# with a generous floor; live waits for each screen for up to 30 s.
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
# (a deadline only: every run ends on an event long before it)
emu() { timeout 120 umockdev-wrapper "$E" run --hold --log "$T/emu.log" "$@"; }
gen() { "$E" gen "$1" > "$2" || echo "not ok - p5emu gen $1"; }

printf '0 0 0.05 0.65 0 0 0 0 0 0 0 0\n' > "$T/probe.poses"
gen "$T/probe.poses" "$T/probe.stream"
emu --tower "$T/probe.stream" -- sh -c '[ -n "$UMOCKDEV_DIR" ] && [ -d "$UMOCKDEV_DIR/sys" ]' \
    2> "$T/probe.err" || skip_all "umockdev cannot preload here: $(head -n 1 "$T/probe.err")"

printf '[p5]\nright.path = 1-2:1.1\nleft.path = 1-3:1.1\n' > "$T/p5.conf"
CONF=$T/p5.conf
# rec NAME TOWER...: record the towers into $T/NAME.trace (stderr in $T/NAME.err) with
# configuration $CONF until the emulator has played every stream (--stop: SIGINT, which
# record takes as the end of the take); rc is record's status
rec() {
	name=$1
	shift
	set -- $(for s in "$@"; do printf -- '--tower %s ' "$s"; done)
	emu --stop "$@" -- "$G" record --config "$CONF" -o "$T/$name.trace" 2> "$T/$name.err"
	rc=$?
}
# the 24-byte reports of a stream, "TIME HEX" (TIME of its first packet, in the stream's
# time): a packet starting with 01 and the two after it, 8 and 16 ms later (how gen writes
# them; hand-made packets stand between reports)
reports_at() {
	awk '$2 == "chunk" { t[NR] = $1; b[NR] = $3 }
	    END { for (i = 1; i + 2 <= NR; i++)
	        if (substr(b[i], 1, 2) == "01" && t[i + 1] - t[i] > 0.0079 && t[i + 1] - t[i] < 0.0081 &&
	            t[i + 2] - t[i] > 0.0159 && t[i + 2] - t[i] < 0.0161)
	            print t[i], b[i] b[i + 1] b[i + 2] }' "$1"
}
reports_of() { reports_at "$1" | cut -d' ' -f2; }

# stamp STREAM TRACE HAND > OUT: the samples of HAND on the stream's own time line.  Each
# raw line (which follows the sample it decoded) is matched, in order, to the next report
# of STREAM with its bytes; the sample gets that report's stream time: "ST T HAND x y z
# ...".  A lost marker becomes "lost ST" with the stream time of the report before it.
# Fails (saying which) when a raw line is no report of STREAM in order: bytes the tower
# never sent, or reports out of order.  Where a still hand repeats a report (the LEDs
# cycle through eight), the earliest is taken: the same pose either way, but a test of
# where a sample falls needs a stream whose reports all differ (bends that keep moving).
stamp() {
	reports_at "$1" | awk -v h="$3" '
	    NR == FNR { rt[++n] = $1; rh[n] = $2; next }
	    $2 != h { next }
	    $3 == "lost" { print "lost", (k ? rt[k] : -1); next }
	    $3 == "p5" {
	        for (j = k + 1; j <= n && rh[j] != $NF; j++)
	            ;
	        if (j > n) { printf "# %s:%d: raw line not a report of the stream (in order): %s\n", FILENAME, FNR, $NF > "/dev/stderr"; bad++; next }
	        k = j
	        if (prev != "") print rt[j], prev
	        prev = ""
	        next
	    }
	    $1 ~ /^[0-9]/ { prev = $0 }
	    END { exit bad > 0 }' - "$2"
}

# stamp_to OUT STREAM TRACE HAND: stamp into OUT (for check)
stamp_to() { o=$1; shift; stamp "$@" > "$o"; }
# near N X Y Z TOL STAMPED T0 T1: every sample of a stamp output with its stream time in
# [T0, T1] is within TOL of (X, Y, Z) in each axis, and there are at least N of them
near() {
	awk -v n="$1" -v x="$2" -v y="$3" -v z="$4" -v tol="$5" -v t0="$7" -v t1="$8" '
	    function abs(v) { return v < 0 ? -v : v }
	    $1 != "lost" && $1 >= t0 && $1 <= t1 {
	        c++
	        if (abs($4 - x) > tol || abs($5 - y) > tol || abs($6 - z) > tol) {
	            bad++; if (bad < 4) printf "# st=%s t=%s got %s %s %s want %s %s %s tol %s\n", $1, $2, $4, $5, $6, x, y, z, tol
	        }
	    }
	    END { if (c < n) printf "# %d samples in [%s, %s], want %d\n", c, t0, t1, n; exit !(c >= n && bad == 0) }' "$6" >&2
}
# count_in STAMPED T0 T1: how many samples have their stream time in [T0, T1]
count_in() { awk -v t0="$2" -v t1="$3" '$1 != "lost" && $1 >= t0 && $1 <= t1 { c++ } END { print c + 0 }' "$1"; }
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
rec move "$T/move.stream"
check "record --source p5 exits 0" [ "$rc" -eq 0 ]
# (times are the stream's: the hand holds still to 1.0 s, moves to 1.3 s, holds to 3.6 s)
check "every raw report line is a report the tower sent, byte for byte and in order" \
    stamp_to "$T/move.st" "$T/move.stream" "$T/move.trace" R
check "the first pose: (0, 0.05, -0.65) in the user frame within the solver's tolerance" \
    near 10 0 0.05 -0.65 "$(tol_at 0.65)" "$T/move.st" 0.2 0.95
check "the second pose: (0.08, 0.15, -0.55) within the solver's tolerance" \
    near 20 0.08 0.15 -0.55 "$(tol_at 0.55)" "$T/move.st" 1.45 3.5
check "the second pose's orientation (yaw -10, pitch 5, roll 5 in the user frame) and bends" \
    awk 'function abs(v) { return v < 0 ? -v : v }
	$1 != "lost" && $1 >= 1.45 && $1 <= 3.5 { c++
	    if (abs($7 + 10) > 2 || abs($8 - 5) > 2 || abs($9 - 5) > 2 ||
	        abs($10 - 30/63) > 0.02 || abs($11 - 50/63) > 0.02 || abs($14 - 10/63) > 0.02) bad++ }
	END { exit !(c >= 20 && bad == 0) }' "$T/move.st"
reports_of "$T/move.stream" > "$T/move.reports"
awk '$3 == "p5" { print $NF }' "$T/move.trace" > "$T/move.raw"
check "raw lines hold at least half the reports sent" \
    [ "$(wc -l < "$T/move.raw")" -ge $(($(wc -l < "$T/move.reports") / 2)) ]
check "the first raw line carries the features read at open: 9, 12 and 6 as sent" \
    sh -c 'awk '\''$3 == "p5" { print $4, $5, $6; exit }'\'' "$1" | grep -qx "090403 $2 06ededb31d4f"' \
    - "$T/move.trace" "$F12"
check "the emulated glove saw mouse mode turned off (SET_REPORT 05 ff)" \
    grep -q 'set_report 773 05ff' "$T/emu.log"
# (stalls are not counted here: a program kept off the CPU for 0.5 s sees one)
check "record sums up the right glove: reports, no bad packets; connected" \
    grep -q 'right glove (1-2:1.1): [0-9]* reports, 0 bad packets, [0-9]* stalls; connected' "$T/move.err"

# --- unplug and replug mid-record ------------------------------------------------------
cat > "$T/plug.poses" <<'POSES'
# the bends change all the time, so every report differs and stamp places each one
0    0.00 0.05 0.65   0 0 0    0 63 20 30 40
7.0  0.00 0.05 0.65   0 0 0    63 0 20 30 40
1.5 unplug
3.0 replug
POSES
gen "$T/plug.poses" "$T/plug.stream"
rec plug "$T/plug.stream"
check "record survives an unplug and exits 0" [ "$rc" -eq 0 ]
stamp "$T/plug.stream" "$T/plug.trace" R > "$T/plug.st"
check "the glove is marked lost once, after the last report before the unplug and before the first after the replug" \
    awk '$1 == "lost" { n++; if ($2 < 1.3 || $2 > 1.5) bad++; after = 1; next }
	after == 1 { if ($1 < 3.0) bad++; after = 2 }
	END { exit !(n == 1 && !bad && after == 2) }' "$T/plug.st"
check "the samples before the unplug are there (at least half of 1.5 s at 41.7 Hz)" \
    awk '$1 == "lost" { exit } { n++ } END { exit !(n >= 31) }' "$T/plug.st"
check "after the replug the features are read again (9, 12, 6 twice) and mouse mode set again" \
    sh -c '[ "$(grep -c "get_feature 12 -> 62" "$1")" -eq 2 ] &&
	[ "$(grep -c "get_feature 6 -> 6" "$1")" -eq 2 ] && [ "$(grep -c "get_feature 9 -> 3" "$1")" -eq 2 ] &&
	[ "$(grep -c "set_report 773 05ff" "$1")" -eq 2 ]' - "$T/emu.log"
check "the raw line after the replug carries the features again" \
    [ "$(grep -c ' R p5 090403 ' "$T/plug.trace")" -eq 2 ]
check "after the replug the glove is tracked again, with its calibration (positions right)" \
    near 20 0 0.05 -0.65 "$(tol_at 0.65)" "$T/plug.st" 3.3 6.9

# --- two towers -------------------------------------------------------------------------
cat > "$T/right.poses" <<'POSES'
0    0.05 0.05 0.65   0 0 0    5 10 20 30 40
3.0  0.05 0.05 0.65   0 0 0    5 10 20 30 40
POSES
cat > "$T/left.poses" <<'POSES'
0    -0.05 0.10 0.60   0 0 0   40 30 20 10 5
0.5  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
0.5  -0.05 0.10 0.60   0 0 0   40 30 20 10 5  1
0.7  -0.05 0.10 0.60   0 0 0   40 30 20 10 5  1
0.7  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
3.0  -0.05 0.10 0.60   0 0 0   40 30 20 10 5
POSES
gen "$T/right.poses" "$T/right.stream"
gen "$T/left.poses" "$T/left.stream"
: > "$T/none.conf"
CONF=$T/none.conf rec two "$T/right.stream" "$T/left.stream,left"
check "two towers: record exits 0" [ "$rc" -eq 0 ]
check "two towers: each side's raw lines are its own tower's bytes, in order" \
    eval 'stamp_to "$T/two.st.l" "$T/left.stream" "$T/two.trace" L &&
	stamp_to "$T/two.st.r" "$T/right.stream" "$T/two.trace" R'
check "two towers: pressing A names the left glove, which is at its own position" \
    near 20 -0.05 0.10 -0.60 "$(tol_at 0.60)" "$T/two.st.l" 1.0 2.8
check "two towers: the other glove takes the right side, at its own position" \
    near 20 0.05 0.05 -0.65 "$(tol_at 0.65)" "$T/two.st.r" 1.0 2.8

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
rec bad "$T/bad.stream"
check "garbage and a stall: record exits 0, no crash, no hang" [ "$rc" -eq 0 ]
check "garbage and a stall: the bad packets and the stall are counted and shown" \
    grep -q 'right glove (1-2:1.1): [0-9]* reports, [3-9][0-9]* bad packets, [1-9][0-9]* stalls; .*replug the tower' "$T/bad.err"
check "garbage and a stall: nothing but the tower's own reports was decoded, in order" \
    stamp_to "$T/bad.st" "$T/bad.stream" "$T/bad.trace" R
check "garbage and a stall: the glove is tracked again after both" \
    near 20 0 0.05 -0.65 "$(tol_at 0.65)" "$T/bad.st" 2.9 4.4

# --- scripts/p5-capture: a capture is a stream the emulator replays ----------------------
# (the tower streams from its first packet on, which `devices` already asks for; with
# --hold the packets wait for record's URBs)
printf '0 0.00 0.05 0.65 0 0 0 0 63 20 30 40\n6 0.00 0.05 0.65 0 0 0 63 0 20 30 40\n' \
    > "$T/hold.poses"
gen "$T/hold.poses" "$T/hold.stream"
emu --tower "$T/hold.stream" -- sh "$(dirname "$0")/../../scripts/p5-capture" -s 2 -g "$G" \
    -c "$T/p5.conf" "$T/cap" > "$T/cap.out" 2>&1
rc=$?
# the rate is the program's own clock, so only its form is checked, and a floor on the
# reports (2 s at 41.7 Hz is 83)
check "p5-capture exits 0 and measures the report rate and the LED geometry" \
    sh -c '[ "$1" -eq 0 ] && grep -q "^#   LED 0:  -255 (ref  -255)" "$2" &&
	n=$(sed -n "s/^# report rate: \([0-9]*\) reports in .* = [0-9.]* Hz.*/\1/p" "$2") &&
	[ "${n:-0}" -ge 10 ]' - "$rc" "$T/cap/report-R.stream"
rec cap "$T/cap/report-R.stream"
check "p5-capture's report replays byte for byte, in order, at least 10 reports" \
    eval 'stamp_to "$T/cap.st" "$T/hold.stream" "$T/cap.trace" R && [ "$(wc -l < "$T/cap.st")" -ge 10 ]'
check "p5-capture's report replays through the emulator: the same pose" \
    near 10 0 0.05 -0.65 "$(tol_at 0.65)" "$T/cap.st" 0 100

# --- live in tmux ----------------------------------------------------------------------
if command -v tmux >/dev/null 2>&1; then
	. "$(dirname "$0")/tmux.inc"
	# a 6 s stall: the screen shows it for 5.5 s, however slowly the screen is polled
	printf '0 0.00 0.05 0.65 0 0 0 5 10 20 30 40\n40 0.00 0.05 0.65 0 0 0 5 10 20 30 40\n%s\n' \
	    '5 stall 6' > "$T/live.poses"
	gen "$T/live.poses" "$T/live.stream"
	# live's PID and its status, so that it
	# is waited for, or ended by PID, and never left behind
	rm -f "$T/live.pid" "$T/live.rc"
	printf '#!/bin/sh\necho $$ > "%s"\nexec "%s" live --config "%s"\n' "$T/live.pid" "$G" \
	    "$T/p5.conf" > "$T/live.sh"
	S=gp-usb-live
	tmux new-session -d -s "$S" -x 120 -y 40 \
	    "umockdev-wrapper '$E' run --hold --log '$T/live.log' --tower '$T/live.stream' -- sh '$T/live.sh'; echo \$? > '$T/live.rc'"
	live_tracked() { wait_for "tracked" && wait_for "raw  *[+]0\.00  *[+]0\.05  *-0\.65"; }
	# wait_rate MIN: until the pane shows "R connected, N Hz" with N >= MIN (30 s at least)
	wait_rate() {
		j=0
		while [ $j -lt 300 ]; do
			hz=$(cap | sed -n 's/.*R connected, \([0-9][0-9]*\) Hz.*/\1/p' | head -n 1)
			[ -n "$hz" ] && [ "$hz" -ge "$1" ] && return 0
			sleep 0.1
			j=$((j + 1))
		done
		WAIT_TENTHS=1 wait_for "R connected, at least $1 Hz"
	}
	check "live shows the right glove tracked at the scripted position" live_tracked
	check "live shows the right glove connected, at 20 Hz or more (the tower sends 41.7)" wait_rate 20
	check "live shows a stalled glove as 'no data for N s'" wait_for "R no data for [0-9.]* s"
	# (the packets cut off mid-report by the stall count as bad: "42 Hz, 1 bad pkts")
	check "live shows the glove back after the stall" wait_for "R \(connected, \)*[0-9][0-9]* Hz"
	tmux send-keys -t "$S" q
	j=0
	while [ ! -s "$T/live.rc" ] && [ $j -lt 300 ]; do sleep 0.1; j=$((j + 1)); done
	check "live quits on q, with status 0" sh -c '[ "$(cat "$1" 2>/dev/null)" = 0 ]' - "$T/live.rc"
	# a live that did not quit is ended by its PID, never left spinning
	p=$(cat "$T/live.pid" 2>/dev/null)
	if [ -n "$p" ] && kill -0 "$p" 2>/dev/null; then
		echo "# live (PID $p) still runs after q: ended by its PID" >&3
		kill -TERM "$p" 2>/dev/null
		j=0
		while kill -0 "$p" 2>/dev/null && [ $j -lt 50 ]; do sleep 0.1; j=$((j + 1)); done
		kill -KILL "$p" 2>/dev/null
	fi
	# (gone already when live quit: the pane, and so its session, ended with it)
	tmux kill-session -t "$S" 2>/dev/null || :
else
	echo "ok - live in tmux # SKIP tmux is not installed"
fi
