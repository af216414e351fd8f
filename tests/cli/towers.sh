#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/towers.sh - what a take survives: one tower's unplug never costs the other
# glove its samples, dropped and garbage packets never become a pose (both through the
# emulated towers of tests/usb/p5emu under umockdev), a full disk never replaces a
# complete take, a left-over FILE.part is never deleted, and a FIFO with no reader says so.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/towers
E=$(dirname "$G")/tests/usb/p5emu
mkdir -p "$T"
pids=""

check() { # what, then a command that must succeed
	what=$1; shift
	if "$@"; then echo "ok - $what"; else echo "not ok - $what"; fi
}
# every process this script started is gone when it ends, whatever happened
cleanup() {
	for p in $pids; do kill "$p" 2>/dev/null; done
	for p in $pids; do wait "$p" 2>/dev/null; done
	[ -n "${small:-}" ] && umount "$small" 2>/dev/null
}
trap cleanup EXIT
# wait_for FILE PATTERN: up to 30 s for a line matching PATTERN in FILE (an event, not a
# time: the loop ends as soon as it is there)
wait_for() {
	i=0
	while [ $i -lt 300 ]; do
		grep -q "$2" "$1" 2>/dev/null && return 0
		sleep 0.1
		i=$((i + 1))
	done
	return 1
}

# --- record --force on a full disk: the old take stays, the new one is FILE.part -------
small=$T/small
mkdir -p "$small"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs "$small" 2>/dev/null; then
	"$G" record -o "$small/take.trace" --source trace:traces/hand-modes.trace --speed 0 \
	    2> "$T/full0.err"
	old=$(cksum < "$small/take.trace")
	"$G" record -o "$small/take.trace" --force --source trace:traces/long-session.trace \
	    --speed 0 2> "$T/full.err"
	rc=$?
	check "full disk under --force: exit 1" [ "$rc" -eq 1 ]
	check "full disk under --force: the complete old take is still FILE, byte for byte" \
	    [ "$(cksum < "$small/take.trace")" = "$old" ]
	check "full disk under --force: the cut-off new take is FILE.part, whole lines, readable" \
	    sh -c '[ "$(tail -c 1 "$1" | od -An -c | tr -d " ")" = "\\n" ] &&
		[ "$(grep -c "^[0-9]" "$1")" -gt 100 ] && "$2" replay --headless --output none "$1"' \
	    - "$small/take.trace.part" "$G"
	check "full disk under --force: the error names both files" \
	    sh -c 'grep -q "take.trace.part: No space left on device" "$1" &&
		grep -q "take.trace.part holds the [0-9]* samples written before the error; .*take.trace (the previous take) is left as it was" "$1"' \
	    - "$T/full.err"
	umount "$small" && small=""
else
	echo "ok - record --force on a full disk # SKIP cannot mount a 64 KiB tmpfs here (needs root)"
	small=""
fi

# --- a left-over FILE.part is a take: never deleted, not even by --force ----------------
R=$T/rec
mkdir -p "$R"
echo "an old take" > "$R/take.trace"
printf 'glovepup-trace 1\n0.000000 R 0 0 0 0 0 0 0 0 0 0 0\n' > "$R/take.trace.part"
part=$(cksum < "$R/take.trace.part")
"$G" record -o "$R/take.trace" --force --source trace:traces/hand-modes.trace --speed 0 \
    > /dev/null 2> "$T/part.err"
rc=$?
check "record --force refuses while FILE.part holds a cut-off take (exit 2), both kept" \
    sh -c '[ "$1" -eq 2 ] && [ "$(cksum < "$2.part")" = "$3" ] && [ "$(cat "$2")" = "an old take" ]' \
    - "$rc" "$R/take.trace" "$part"
check "... and says what it is and what to do" \
    grep -q "take.trace.part exists (left by a take that was cut off?): move it away or delete it first; --force never deletes it" "$T/part.err"
rm -f "$R/take.trace.part"
"$G" record -o "$R/take.trace" --force --source trace:traces/hand-modes.trace --speed 0 \
    > /dev/null 2>&1
rc=$?
check "once it is moved away, --force replaces the take" \
    sh -c '[ "$1" -eq 0 ] && "$2" test "$3" > /dev/null && [ ! -e "$3.part" ]' - "$rc" "$G" "$R/take.trace"

# --- record -o FIFO: says it waits for a reader, then writes the whole take ---------------
if mkfifo "$R/fifo"; then
	"$G" record -o "$R/fifo" --source trace:traces/hand-modes.trace --speed 0 2> "$T/fifo.err" &
	rp=$!
	pids="$pids $rp"
	check "record -o FIFO with no reader says it waits for one" \
	    wait_for "$T/fifo.err" "fifo is a FIFO with no reader: waiting for one to open it"
	cat "$R/fifo" > "$R/fifo.out" &
	cp=$!
	pids="$pids $cp"
	wait "$rp"
	rc=$?
	wait "$cp"
	check "... then, once a reader opens it, writes the whole take (exit 0)" \
	    sh -c '[ "$1" -eq 0 ] && "$2" test "$3" > /dev/null &&
		[ "$(grep -c "^[0-9]" "$3")" -eq "$(grep -c "^[0-9]" "$4")" ]' \
	    - "$rc" "$G" "$R/fifo.out" traces/hand-modes.trace
fi

# --- the emulated towers ------------------------------------------------------------------
if [ ! -x "$E" ]; then
	echo "ok - emulated towers # SKIP $E is not built (make check builds it)"
	exit 0
fi
if ! command -v umockdev-wrapper >/dev/null 2>&1; then
	echo "ok - emulated towers # SKIP umockdev-wrapper is missing (scripts/deps installs umockdev)"
	exit 0
fi
# a sanitizer build must not insist on coming first in the preload list
ASAN_OPTIONS=verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export ASAN_OPTIONS
emu() { timeout 60 umockdev-wrapper "$E" run "$@"; }
gen() { "$E" gen "$1" > "$2" || echo "not ok - p5emu gen $1"; }
printf '0 0 0.05 0.65 0 0 0 0 0 0 0 0\n' > "$T/probe.poses"
gen "$T/probe.poses" "$T/probe.stream"
if ! emu --tower "$T/probe.stream" -- sh -c '[ -n "$UMOCKDEV_DIR" ]' 2> "$T/probe.err"; then
	echo "ok - emulated towers # SKIP umockdev cannot preload here: $(head -n 1 "$T/probe.err")"
	exit 0
fi
# the 24-byte reports of a stream as gen writes them: a packet starting with 01 and the two
# after it, 8 and 16 ms later
reports_of() {
	awk '$2 == "chunk" { t[NR] = $1; b[NR] = $3 }
	    END { for (i = 1; i + 2 <= NR; i++)
	        if (substr(b[i], 1, 2) == "01" && t[i + 1] - t[i] > 0.0079 && t[i + 1] - t[i] < 0.0081 &&
	            t[i + 2] - t[i] > 0.0159 && t[i + 2] - t[i] < 0.0161)
	            print b[i] b[i + 1] b[i + 2] }' "$1" | sort -u
}
# sent LOG TOWER FIRSTCHUNKS: how many of a tower's reports reached the program, counted by
# their first packets as the emulator's log has them reaped
sent() {
	awk -v tw="tower$2" 'NR == FNR { first[$1] = 1; next }
	    $2 == tw && $3 == "reap" && $4 == 0 && ($6 in first) { n++ } END { print n + 0 }' "$3" "$1"
}
# samples TRACE HAND: the hand's sample lines (not raw lines nor lost markers)
samples() { awk -v h="$2" '$2 == h && $3 != "p5" && $3 != "lost" { n++ } END { print n + 0 }' "$1"; }

# --- a still glove under dropped and garbage packets: no spliced report, no false pose ----
cat > "$T/still.poses" <<'POSES'
0    0.00 0.05 0.65   0 0 0    5 10 20 30 40
14   0.00 0.05 0.65   0 0 0    5 10 20 30 40
POSES
gen "$T/still.poses" "$T/still.stream"
# The tower holds each packet until a URB takes it (hold), so the only faults are these,
# whatever the machine's load.  From 2 s on, a fault at most every three reports: a packet dropped, or a garbage packet
# (random, never starting with 01; 0xe0s; zeros; a short one; ...) put before one; at 8 s a
# storm of 20 garbage packets between two reports.  Seeded, so every run is the same.
awk -v seed=11 'BEGIN { srand(seed); split("e0e0e0e0e0e0e0e0 0000000000000000 02aabbccddeeff00 0102030405 ffffffffffffffffff", fixed, " ") }
	function rnd8(   s, i) { s = sprintf("%02x", 2 + int(rand() * 254)); for (i = 1; i < 8; i++) s = s sprintf("%02x", int(rand() * 256)); return s }
	$2 != "chunk" || $1 < 2 { print; next }
	{ since++
	  if ($1 >= 8 && substr($3, 1, 2) == "01" && !storm) { for (i = 0; i < 20; i++) print $1, "chunk", (i % 3 == 0 ? fixed[1 + i % 5] : rnd8()); storm = 1 }
	  if (since >= 9 && rand() < 0.15) { since = 0
	    if (rand() < 0.5) next
	    print $1, "chunk", (rand() < 0.5 ? rnd8() : fixed[1 + int(rand() * 5)]) }
	  print }' "$T/still.stream" > "$T/faulty.stream"
printf '[p5]\nright.path = 1-2:1.1\nleft.path = 1-3:1.1\n' > "$T/p5.conf"
emu --log "$T/faulty.log" --tower "$T/faulty.stream,hold" -- "$G" record --config "$T/p5.conf" \
    -o "$T/faulty.trace" --duration 14 2> "$T/faulty.err"
rc=$?
reports_of "$T/still.stream" > "$T/still.reports"
awk '$3 == "p5" { print $NF }' "$T/faulty.trace" > "$T/faulty.raw"
check "drops and garbage: record exits 0" [ "$rc" -eq 0 ]
check "drops and garbage: every raw line is a report the tower sent, byte for byte (none spliced)" \
    sh -c '[ -s "$1" ] && ! grep -vxFf "$2" "$1" > "$3"' - "$T/faulty.raw" "$T/still.reports" \
    "$T/spliced"
check "drops and garbage: the still glove never records a pose 2 cm or 5 degrees from its own" \
    awk 'function abs(v) { return v < 0 ? -v : v }
	$2 == "R" && $3 != "p5" && $3 != "lost" { n++
	    d = sqrt($3 ^ 2 + ($4 - 0.05) ^ 2 + ($5 + 0.65) ^ 2)
	    if (d > 0.02 || abs($6) > 5 || abs($7) > 5 || abs($8) > 5) {
	        bad++; if (bad < 4) printf "# t=%s: %s %s %s, %s %s %s\n", $1, $3, $4, $5, $6, $7, $8 > "/dev/stderr" } }
	END { exit !(n > 300 && bad == 0) }' "$T/faulty.trace"
check "drops and garbage: the packets thrown away are counted" \
    grep -q 'right glove (1-2:1.1): [0-9]* reports, [1-9][0-9]* bad packets' "$T/faulty.err"

# --- two towers: one unplugged and replugged, the other's samples all there ----------------
cat > "$T/right.poses" <<'POSES'
0    0.05 0.05 0.65   0 0 0    5 10 20 30 40
12   0.05 0.05 0.65   0 0 0    5 10 20 30 40
POSES
cat > "$T/left.poses" <<'POSES'
0    -0.05 0.10 0.60   0 0 0   40 30 20 10 5
12   -0.05 0.10 0.60   0 0 0   40 30 20 10 5
POSES
{ cat "$T/left.poses"; printf '1.5 unplug\n2.5 replug\n4 unplug\n5 replug\n6.5 unplug\n7.5 replug\n9 stall 0.5\n'; } \
    > "$T/leftplug.poses"
for s in right left leftplug; do gen "$T/$s.poses" "$T/$s.stream"; done
# the right tower holds its packets for a late URB (hold): what it sends does not depend
# on the machine's load, so its count is the program's alone
awk '$2 == "chunk" && substr($3, 1, 2) == "01" { print $3 }' "$T/right.stream" | sort -u \
    > "$T/right.first"
for run in calm plug; do
	l=left
	[ "$run" = plug ] && l=leftplug
	emu --log "$T/$run.log" --tower "$T/right.stream,hold" --tower "$T/$l.stream,left" -- \
	    "$G" record --config "$T/p5.conf" -o "$T/$run.trace" --duration 11 2> "$T/$run.err"
	eval "rc_$run=\$?"
	eval "got_$run=\$(samples \"\$T/\$run.trace\" R)"
	eval "sent_$run=\$(sent \"\$T/\$run.log\" 0 \"\$T/right.first\")"
done
echo "# right glove: calm run $got_calm of $sent_calm reports sent; left replugged: $got_plug of $sent_plug"
check "two towers, the left one unplugged three times and stalled: record exits 0 both times" \
    [ "$rc_calm$rc_plug" = 00 ]
# (on a loaded machine the program may reopen it too late to see every unplug)
check "the left glove really went away and came back (lost markers, samples after)" \
    awk '$2 == "L" && $3 == "lost" { n++ } $2 == "L" && $3 != "lost" && $3 != "p5" && n > 0 { after++ }
	END { exit !(n >= 1 && after > 20) }' "$T/plug.trace"
# the right glove loses no more of what its tower sent than in the calm run, within 1 %
check "the right glove's samples are unchanged within 1 % of a run with no unplug" \
    awk -v gc="$got_calm" -v sc="$sent_calm" -v gp="$got_plug" -v sp="$sent_plug" \
	'BEGIN { exit !(sc > 300 && sp > 300 && (sp - gp) <= (sc - gc) + 0.01 * sc) }'
check "the right glove recorded every report it was sent, but for the open (at most 4)" \
    [ "$got_plug" -ge $((sent_plug - 4)) ]
check "the right glove has no lost marker and no bad packet while the left one is replugged" \
    sh -c '! grep -q " R lost" "$1" && grep -q "right glove (1-2:1.1): [0-9]* reports, 0 bad packets," "$2"' \
    - "$T/plug.trace" "$T/plug.err"

# --- an unplugged tower says "unplugged", not "cannot open" --------------------------------
{ cat "$T/right.poses"; printf '1.5 unplug\n'; } > "$T/unplug.poses"
gen "$T/unplug.poses" "$T/unplug.stream"
emu --log "$T/unplug.log" --tower "$T/unplug.stream" -- "$G" record --config "$T/p5.conf" \
    -o "$T/unplug.trace" --duration 4 2> "$T/unplug.err"
rc=$?
check "a tower unplugged for good: record exits 0 and says the right glove is unplugged" \
    sh -c '[ "$1" -eq 0 ] && grep -q "^glovepup record: right glove: [0-9]* reports, .*; unplugged" "$2" &&
	! grep -q "cannot open" "$2"' - "$rc" "$T/unplug.err"
check "... and nothing of it is put on the left glove" \
    grep -q "^glovepup record: left glove: no glove, rescanning" "$T/unplug.err"
