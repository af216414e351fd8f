#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/bench/p5_usb.sh BUILDDIR - latency of the real P5 path: an emulated tower
# (tests/usb/p5emu) streams a hand circling at 0.3 m/s at the glove's rate (41.7 Hz, 8-byte
# packets 8 ms apart); bench_p5 --usb runs the P5 source over hidapi-libusb, the control
# step and a VMC stream, driven by the reports.  From the emulator's reaped URB that
# completes each report to: the source emitting it, the pose leaving ctl_step, the VMC
# datagram sent.  Median and p99 in ms.  Then the same stream through the real binary,
# `glovepup live --vmc` in tmux: from the reaped URB to the first VMC datagram received
# after it (live steps the core on each report as it arrives: docs/clock.md), printed as
# "latency report-to-vmc" with wall lines (a loaded machine is slower; they never fail).
# Last, VMC in and out: `glovepup live --source vmc --vmc`, from each datagram sent to the
# next VMC datagram received ("latency vmc-to-vmc").
set -u
B=${1:-build/rel}
E=$B/tests/usb/p5emu
P=$B/bench/bench_p5
if [ ! -x "$E" ] || [ ! -x "$P" ] || ! command -v umockdev-wrapper >/dev/null 2>&1; then
	echo "p5 usb latency: SKIP (needs $E, $P and umockdev-wrapper)"
	exit 0
fi
if [ -z "${GLOVEPUP_DATADIR:-}" ] && [ -f data/character.bvh ]; then
	GLOVEPUP_DATADIR=$(pwd)/data
	export GLOVEPUP_DATADIR
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-p5usb.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
SECS=${P5_BENCH_SECONDS:-8}
awk -v secs="$SECS" 'BEGIN {
	for (t = 0; t <= secs + 1; t += 0.05)
		printf "%.2f %.4f %.4f 0.65 %.2f 0 0 5 10 20 30 40\n", t, 0.1 * cos(3 * t),
		    0.05 + 0.1 * sin(3 * t), 10 * sin(t)
}' > "$tmp/circle.poses"
"$E" gen "$tmp/circle.poses" > "$tmp/circle.stream" || exit 1
KEEP=${P5_BENCH_KEEP:-}
[ -n "$KEEP" ] && trap - EXIT && echo "  (files kept in $tmp)"
umockdev-wrapper "$E" run --log "$tmp/emu.log" --tower "$tmp/circle.stream" -- \
    "$P" --usb "$SECS" "$tmp/lat.txt" || { echo "p5 usb latency: the run failed"; exit 1; }
# each report's arrival: the reap of its third 8-byte packet
awk '$3 == "reap" && $4 == 0 && $5 == 8 {
	if (substr($6, 1, 2) == "01") { r = $6; k = 1 } else if (k > 0) { r = r $6; k++ }
	if (k == 3) { print r, $1; k = 0 }
}' "$tmp/emu.log" > "$tmp/arrive.txt"
awk 'NR == FNR { n[$1]++; at[$1] = $2; next } /^#/ { next }
	n[$1] == 1 && ($1 in at) {
	    print ($2 - at[$1]) * 1000, ($3 - at[$1]) * 1000, ($4 - at[$1]) * 1000,
	        ($5 > 0 ? ($5 - at[$1]) * 1000 : -1)
	}' "$tmp/arrive.txt" "$tmp/lat.txt" > "$tmp/ms.txt"
n=$(wc -l < "$tmp/ms.txt")
if [ "$n" -lt 50 ]; then
	echo "p5 usb latency: only $n reports matched"
	exit 1
fi
echo "  $n reports over $SECS s; ms from the reaped URB that completes a report:"
printf "  %-34s %8s %8s\n" "" median p99
for col in 1 2 3 4; do
	name=$(echo "source emits the sample|pose leaves the core (ctl_step)|VMC datagram sent|VMC datagram received (loopback)" |
	    cut -d'|' -f$col)
	sort -g -k$col,$col "$tmp/ms.txt" | awk -v c=$col -v name="$name" '
	    $c >= 0 { v[++m] = $c }
	    END { p = int(m * 0.99); if (p < 1) p = 1
	        printf "  %-34s %8.2f %8.2f\n", name, v[int((m + 1) / 2)], v[p] }'
done
sed -n 's/^# /  /p' "$tmp/lat.txt"

# --- the real binary: glovepup live --vmc ----------------------------------------------
G=$B/glovepup
if ! command -v tmux >/dev/null 2>&1 || [ ! -x "$G" ]; then
	echo "  live --vmc: SKIP (needs tmux and $G)"
	exit 0
fi
printf '[p5]\nright.path = 1-2:1.1\n' > "$tmp/p5.conf"
"$P" --recv $((SECS + 6)) "$tmp/recv.txt" "$tmp/port" &
rpid=$!
i=0
while [ ! -s "$tmp/port" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
TMUX_TMPDIR=$tmp/tmux
mkdir -p "$TMUX_TMPDIR"
export TMUX_TMPDIR
unset TMUX
tmux new-session -d -s p5lat -x 120 -y 40 \
    "umockdev-wrapper '$E' run --log '$tmp/emu2.log' --tower '$tmp/circle.stream' -- '$G' live --config '$tmp/p5.conf' --vmc=127.0.0.1:$(cat "$tmp/port"); echo \$? > '$tmp/live.rc'"
# until the emulator has played the whole stream (SECS s from live's first URB; a loaded
# machine starts live later), then q, and until live has quit: events, each with a deadline
i=0
while ! grep -q 'stream played' "$tmp/emu2.log" 2>/dev/null && [ $i -lt $((10 * SECS + 600)) ]; do
	sleep 0.1; i=$((i + 1))
done
tmux send-keys -t p5lat q
i=0
while [ ! -s "$tmp/live.rc" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
tmux kill-server 2>/dev/null
wait $rpid
# each report's arrival (the reap of its third 8-byte packet), and the reap of the packet
# after it (the next report's first, which the reassembler waits for to release it:
# src/input/p5_chunk.h)
awk '$3 == "reap" && $4 == 0 && $5 == 8 {
	if (want) { print at, $1; want = 0 }
	if (substr($6, 1, 2) == "01") { k = 1 } else if (k > 0) k++
	if (k == 3) { at = $1; want = 1; k = 0 }
}' "$tmp/emu2.log" > "$tmp/arrive2.txt"
sort -g "$tmp/recv.txt" > "$tmp/recv.sorted"
# COLUMN of arrive2.txt: the ms from it to the next VMC datagram received
next_dgram() {
	awk -v c="$1" 'NR == FNR { r[++n] = $1; next }
	{ while (j < n && r[j + 1] < $c) j++; if (j < n) print (r[j + 1] - $c) * 1000 }' \
	    "$tmp/recv.sorted" "$tmp/arrive2.txt" | sort -g
}
next_dgram 1 > "$tmp/ms2.txt"
next_dgram 2 > "$tmp/ms3.txt"
m=$(wc -l < "$tmp/ms2.txt")
if [ "$m" -lt 50 ]; then
	echo "  live --vmc: only $m reports matched a datagram"
	exit 1
fi
# FILE: "median p99" of its sorted values
stats() {
	awk '{ v[NR] = $1 } END { p = int(NR * 0.99); if (p < 1) p = 1
		printf "%.2f %.2f\n", v[int((NR + 1) / 2)], v[p] }' "$1"
}
set -- $(stats "$tmp/ms2.txt")
echo "  live --vmc (--fps 30): $m reports; reaped URB that completes a report to the next VMC datagram:"
echo "latency report-to-vmc: median $1 ms, p99 $2 ms"
echo "wall latency.report_to_vmc.median $1 <= 1 ms"
echo "wall latency.report_to_vmc.p99 $2 <= 3 ms"
set -- $(stats "$tmp/ms3.txt")
echo "  of which the reassembler's wait for the next report's first packet is most: from that"
echo "  packet's reaped URB to the VMC datagram: median $1 ms, p99 $2 ms"
echo "wall latency.release_to_vmc.median $1 <= 1 ms"

# --- VMC in, VMC out: glovepup live --source vmc --vmc ----------------------------------
printf '[vmc]\nmode = direct\n' > "$tmp/vmc.conf"
vport=$((47000 + $$ % 5000))
"$P" --vmc "$SECS" $vport "$tmp/vport" "$tmp/vmc_ms.txt" &
vpid=$!
i=0
while [ ! -s "$tmp/vport" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
tmux new-session -d -s vmclat -x 120 -y 40 \
    "'$G' live --source vmc:127.0.0.1:$vport --config '$tmp/vmc.conf' --vmc=127.0.0.1:$(cat "$tmp/vport"); echo \$? > '$tmp/vlive.rc'"
wait $vpid
vst=$?
tmux send-keys -t vmclat q
i=0
while [ ! -s "$tmp/vlive.rc" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i + 1)); done
tmux kill-server 2>/dev/null
sort -g "$tmp/vmc_ms.txt" > "$tmp/vmc_sorted.txt" 2>/dev/null
m=$(wc -l < "$tmp/vmc_sorted.txt")
if [ $vst -ne 0 ] || [ "$m" -lt 50 ]; then
	echo "  live --source vmc: the run failed ($m datagrams answered)"
	exit 1
fi
set -- $(stats "$tmp/vmc_sorted.txt")
echo "  live --source vmc --vmc: $m datagrams at 60 Hz; sent to the next VMC datagram received:"
echo "latency vmc-to-vmc: median $1 ms, p99 $2 ms"
echo "wall latency.vmc_to_vmc.median $1 <= 1 ms"
echo "wall latency.vmc_to_vmc.p99 $2 <= 3 ms"
