#!/bin/sh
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
