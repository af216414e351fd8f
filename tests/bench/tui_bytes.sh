#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/bench/tui_bytes.sh BUILDDIR - what the TUI sends to the terminal, measured through
# a pty with script(1), and the instructions it spends rendering (callgrind), at 80x24.
#
# Cases (each runs the real program with the hidden --no-clock --frames N: every frame is
# stepped and composed back to back, painted only when it changed):
#   figure   only the figure moves: the hands hold still in the walk zone and the walk
#            clip cycles (the clip-progress text changes too)
#   demo     the demo trace: hands, panels and figure all moving
#   still    the virtual glove, untouched: nothing moves
# Bytes come from script's timing log; write() calls to the terminal are counted with
# strace when it is installed (curses draws into a memory file and each frame is sent
# with one write, src/tui/term.c).  Targets (docs/performance.md §7): mean <= 120 B per
# frame when only the figure moves, <= 8 KB/s at 60 fps, 0 B and 0 writes when nothing
# moves, <= 1 write per frame, <= 300,000 instructions per rendered frame (the render
# cost includes term_flush, the frame's write).  Each target is also printed as a line
# "target NAME VALUE OP LIMIT UNIT" for tests/bench/run's table; without strace the write
# counts are only a lower bound, so their targets are reported as not measured ("-").
set -u
B=${1:-build/rel}
top=$(cd "$(dirname "$0")/../.." && pwd)
G=$top/$B/glovepup
N=${TUI_BENCH_FRAMES:-600}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-tuibench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
export GLOVEPUP_DATADIR="$top/data" TERM=xterm-256color LANG=C.UTF-8 LC_ALL=C.UTF-8
status=0

# the target lines of figures not measured here: NAME UNIT OP LIMIT, one a line
not_measured() {
	awk '{ printf "target %s - %s %s %s\n", $1, $3, $4, $2 }'
}
render_targets="tui.figure.render_instructions instructions/frame <= 300000
tui.demo.render_instructions instructions/frame <= 300000"

if ! command -v script >/dev/null 2>&1; then
	echo "tui_bytes: SKIP (script(1) is not installed)"
	not_measured <<-EOF
	tui.figure.bytes_per_frame B/frame <= 120
	tui.figure.kb_per_s_at_60fps KB/s <= 8
	tui.figure.writes_per_frame writes/frame <= 1
	tui.demo.writes_per_frame writes/frame <= 1
	tui.still.bytes_per_frame B/frame <= 0
	tui.still.writes_per_frame writes/frame <= 0
	$render_targets
	EOF
	exit 0
fi

# The figure case: both hands forward past walk's threshold, then held still for the run.
awk 'BEGIN {
	print "glovepup-trace 1"
	for (k = 1; k <= 60 * 40; k++) {
		t = k / 60; d = t < 0.85 ? 0.17 * t / 0.85 : 0.17
		printf "%.4f L 0.000 0.050 %.4f 0 0 0 0 0 0 0 0\n", t, -0.65 + d
		printf "%.4f R 0.000 0.050 %.4f 0 0 0 0 0 0 0 0\n", t, -0.65 + d
	}
}' > "$tmp/walk.trace"

# bytes NAME FRAMES ARGS...: total bytes through a pty and write() calls to the terminal
# (strace, when present; else script's read chunks, a lower bound); frame counts in NAME.log
tracer=""
command -v strace >/dev/null 2>&1 && tracer="strace -e trace=write -o"
bytes() {
	name=$1 frames=$2; shift 2
	st=""
	[ -n "$tracer" ] && st="$tracer '$tmp/$name.st'"
	script -q -e -c "stty cols 80 rows 24; $st '$G' $* --no-clock --frames $frames --log '$tmp/$name.log'" \
	    --log-out /dev/null --log-timing "$tmp/$name.tm" </dev/null >/dev/null 2>&1
	w=$(awk 'END { print NR }' "$tmp/$name.tm")
	[ -n "$tracer" ] && w=$(grep -c '^write(1,' "$tmp/$name.st")
	awk -v w="$w" '{ b += $2 } END { printf "%d %d\n", b, w }' "$tmp/$name.tm"
}

# run NAME TARGETS ARGS...: steady bytes per frame = (bytes of N frames - bytes of W frames) /
# (N - W), which leaves out the terminal set-up and the first full paint (W = 1).  TARGETS:
# which of this case's figures have a target: bytes (B/frame and KB/s, "moving") or zero
# (0 B and 0 writes, "still"), and writes (<= 1 a frame) always.
# The still case's target is for frames with no change (performance.md §6).  Its first
# second holds one real change, the sample rate's first measured value (the rate is counted
# over one-second windows, src/tui/loop.c), so the still figures start after W = 90 frames
# (1.5 s): nothing on screen can change after that.  The same case from frame 1 is printed
# too, with the number of frames it painted, so the one change stays visible.
run() {
	name=$1 targets=$2; shift 2
	W=1
	[ "$targets" = still ] && W=90
	base=$(bytes "$name.w" "$W" "$@")
	all=$(bytes "$name" "$N" "$@")
	first=""
	[ "$targets" = still ] && first=$(bytes "$name.1" 1 "$@")
	painted=$(sed -n 's/.*painted \([0-9]*\).*/\1/p' "$tmp/$name.log")
	painted_w=$(sed -n 's/.*painted \([0-9]*\).*/\1/p' "$tmp/$name.w.log")
	if [ -z "$painted" ] || [ -z "$painted_w" ]; then
		echo "  $name: the program did not run"; status=1
		return
	fi
	if [ -n "$first" ]; then
		echo "$N $painted $first $all" | awk '{ printf "  still   frames 1-%d: %d painted, %.2f B/frame after " \
		    "the first\n", $1, $2, ($5 - $3) / ($1 - 1) }'
	fi
	echo "$name $N $painted $base $all $W $painted_w" | awk -v targets="$targets" \
	    -v strace="$tracer" '{
		steady = ($6 - $4) / ($2 - $8); writes = ($7 - $5) / ($2 - $8)
		if ($8 > 1)
			printf "  %-7s frames %d-%d, %5d painted: %6.1f B/frame, %.2f writes/frame\n",
			    $1, $8 + 1, $2, $3 - $9, steady, writes
		else
			printf "  %-7s %5d frames, %5d painted: first frame %5d B, then %6.1f B/frame, " \
			    "%5.2f KB/s at 60 fps, %.2f writes/frame\n", $1, $2, $3, $4, steady,
			    steady * 60 / 1000, writes
		w = strace != "" ? sprintf("%.4f", writes) : "-"
		if (targets == "moving") {
			printf "target tui.%s.bytes_per_frame %.2f <= 120 B/frame\n", $1, steady
			printf "target tui.%s.kb_per_s_at_60fps %.3f <= 8 KB/s\n", $1, steady * 60 / 1000
			printf "target tui.%s.writes_per_frame %s <= 1 writes/frame\n", $1, w
		} else if (targets == "still") {
			printf "target tui.%s.bytes_per_frame %.4f <= 0 B/frame\n", $1, steady
			printf "target tui.%s.writes_per_frame %s <= 0 writes/frame\n", $1, w
		} else {
			printf "target tui.%s.writes_per_frame %s <= 1 writes/frame\n", $1, w
		}
	}'
}

echo "== terminal bytes at 80x24 through a pty (script(1)), $N frames each"
run figure moving replay "'$tmp/walk.trace'"
run demo writes demo
run still still virtual

if ! command -v valgrind >/dev/null 2>&1; then
	echo "callgrind: SKIP (valgrind is not installed)"
	echo "$render_targets" | not_measured
	exit $status
fi
echo "== render instructions per composed frame (callgrind: tui_compose + tui_paint + term_flush)"
for c in figure demo; do
	case $c in
	figure) args="replay '$tmp/walk.trace'" ;;
	demo) args="demo" ;;
	esac
	script -q -e -c "stty cols 80 rows 24; valgrind --tool=callgrind \
	    --callgrind-out-file='$tmp/cg.$c' --toggle-collect=tui_compose \
	    --toggle-collect=tui_paint --toggle-collect=term_flush '$G' $args --no-clock --frames $N --log '$tmp/cg.$c.log'" \
	    --log-out /dev/null </dev/null >/dev/null 2>&1
	ir=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg.$c" 2>/dev/null | head -n 1)
	painted=$(sed -n 's/.*painted \([0-9]*\).*/\1/p' "$tmp/cg.$c.log" 2>/dev/null)
	if [ -z "$ir" ] || [ -z "$painted" ]; then
		echo "  $c: callgrind gave no totals"; status=1; continue
	fi
	echo "$c $ir $N $painted" | awk '{ printf "  %-7s %9.0f instructions/frame (%d frames, %d painted)\n",
	    $1, $2 / $3, $3, $4
	    printf "target tui.%s.render_instructions %.0f <= 300000 instructions/frame\n", $1, $2 / $3 }'
done
exit $status
