#!/bin/sh
# SPDX-License-Identifier: MIT
# gamepad.sh - `--source gamepad`: an emulated gamepad under umockdev (tests/usb/gamepad.*)
# recorded as two gloves: the left stick moves the left hand across its workspace box, the
# right trigger pulls the right hand forward, L1 bends the left index, R3 the right thumb,
# and released controls bring the hands back to the centres.  Plus a bad mapping key, a
# missing device, and an unplug and replug under tests/usb/padplug: both gloves lost, then
# tracked again and moved by the pad's events.  Waits are on what the recording holds,
# with a deadline of 30 s.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/gamepad
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
U=$top/tests/usb
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
pids=""
trap 'for p in $pids; do kill "$p" 2>/dev/null; done' EXIT

printf '[gamepad.left]\nx = ABS_Q\n' > "$T/bad.conf"
"$G" record --source gamepad -c "$T/bad.conf" -o "$T/bad.trace" > "$T/bad.out" 2>&1
check "a mapping key that names no evdev code: exit 2, the key named" \
    sh -c "[ $? -eq 2 ] && grep -q \"gamepad.left.x: 'ABS_Q' is no evdev axis code\" '$T/bad.out'"
"$G" live --source gamepad:/nonexistent/event9 --no-clock --frames 1 < /dev/null > "$T/miss.out" 2>&1
check "live --source gamepad without a terminal: exit 2" [ $? -eq 2 ]

if ! command -v umockdev-run >/dev/null 2>&1; then
	echo "ok - the emulated gamepad # SKIP umockdev is not installed"
	exit 0
fi
# a sanitizer build must not insist on coming first in the preload list
ASAN_OPTIONS=verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export ASAN_OPTIONS
devs=$(umockdev-run -d "$U/gamepad.umockdev" -i /dev/input/event7="$U/gamepad.ioctl" -- \
    "$G" devices --json 2>/dev/null)
check "devices --json lists the emulated gamepad by node and name" \
    sh -c "echo '$devs' | grep -q '\"gamepads\":\\[{\"node\":\"/dev/input/event7\",\"name\":\"glovepup test pad\"}\\]'"
umockdev-run -d "$U/gamepad.umockdev" -i /dev/input/event7="$U/gamepad.ioctl" -- \
    "$G" devices > "$T/devices.out" 2>&1
check "devices says which gamepad --source gamepad takes" \
    sh -c "grep -A1 'gamepads (--source gamepad takes the first)' '$T/devices.out' | grep -q '/dev/input/event7  glovepup test pad'"
run() { # record ARGS under the emulated pad, until the recording holds its last frame
	out=$1; shift
	umockdev-run -d "$U/gamepad.umockdev" \
	    -i /dev/input/event7="$U/gamepad.ioctl" -e /dev/input/event7="$U/gamepad.events" -- \
	    "$G" record "$@" -o "$out" > "$out.log" 2>&1 &
	rec=$!
	pids="$pids $rec"
	# the last events release everything: both hands back at the centres, nothing bent,
	# after the right thumb was seen bent
	i=0
	while [ $i -lt 300 ] && ! awk '$2 == "R" && $9 == 1 { b = 1 }
	    b && $2 == "R" && $5 == -0.65 && $9 == 0 { r = 1 } END { exit !r }' "$out.part" 2>/dev/null; do
		sleep 0.1; i=$((i + 1))
	done
	kill -INT $rec 2>/dev/null
	wait $rec
}
run "$T/pad.trace" --source gamepad
check "record --source gamepad finds the pad and records both hands" \
    sh -c "grep -q '^@meta source=gamepad' '$T/pad.trace' && grep -q ' L 0 0.05 -0.65' '$T/pad.trace'"
check "the left stick full right: the left hand at its box's right edge (x 0.2)" \
    grep -q ' L 0.2 0.05 -0.65 0 0 0 0 0 ' "$T/pad.trace"
check "the right trigger fully pulled: the right hand at its box's front (z -0.45)" \
    grep -q ' R 0 0.05 -0.45 0 0 0 0 0 ' "$T/pad.trace"
check "L1 bends the left index (arm mode)" grep -q ' L 0.2 0.05 -0.65 0 0 0 0 1 0 0 0' "$T/pad.trace"
check "R3 bends the right thumb (sync mode)" grep -q ' R 0 0.05 -0.45 0 0 0 1 0 0 0 0' "$T/pad.trace"
check "released, both hands come back to the centres (self-centring sticks)" \
    sh -c "tail -n 2 '$T/pad.trace' | grep -q ' L 0 0.05 -0.65 0 0 0 0 0 0 0 0' &&
    tail -n 2 '$T/pad.trace' | grep -q ' R 0 0.05 -0.65 0 0 0 0 0 0 0 0'"
check "the recording replays" "$G" test "$T/pad.trace"
check "no glove is lost while the pad stays plugged in" sh -c "! grep -q ' lost' '$T/pad.trace'"

# the node named, and a mapping of the config: the sticks swapped
printf '[gamepad.left]\nx = ABS_RX\ny = ABS_RY\n[gamepad.right]\nx = ABS_X\ny = ABS_Y\n' > "$T/swap.conf"
run "$T/swap.trace" --source gamepad:/dev/input/event7 -c "$T/swap.conf"
check "gamepad:/dev/input/event7 with the sticks swapped by gamepad.*.x/y: the left stick moves the right hand" \
    grep -q ' R 0.2 0.05 -0.65' "$T/swap.trace"

# --- unplug and replug (tests/usb/padplug) ---------------------------------------------
# padplug adds the same pad, takes one command a line from the FIFO (an event into the
# node, unplug, plug, stop), and runs record under it.  Each step waits on the recording:
# the lines the previous step must have caused, with a deadline of 30 s.
E=$(dirname "$G")/tests/usb/padplug
if [ ! -x "$E" ] || ! command -v umockdev-wrapper >/dev/null 2>&1; then
	echo "ok - unplug and replug of the gamepad # SKIP $E or umockdev-wrapper is missing"
	exit 0
fi
P=$T/plug
rm -f "$P.ctl" "$P.trace" "$P.trace.part"
mkfifo "$P.ctl"
timeout 120 umockdev-wrapper "$E" --log "$P.log" "$U" -- \
    "$G" record --source gamepad -o "$P.trace" < "$P.ctl" > "$P.out" 2>&1 &
emu=$!
pids="$pids $emu"
exec 3> "$P.ctl"
# upto PROGRAM: wait until awk PROGRAM (its END exits 0 when the state is reached) holds
# for the recording so far; 1 after 30 s
upto() {
	i=0
	while ! awk "$1" "$P.trace.part" 2>/dev/null; do
		[ $i -ge 300 ] && return 1
		sleep 0.1; i=$((i + 1))
	done
}
# the phases, as awk keeps them: 1 both hands tracked; 2 the left stick full right seen;
# 3 both gloves lost after it; 4 both tracked again; 5 the left stick full left after it
PH='$2 == "L" || $2 == "R" {
	tracked = $3 != "lost"
	if (ph == 0) { if (tracked) seen[$2] = 1; if (seen["L"] && seen["R"]) { ph = 1; delete seen } }
	else if (ph == 1) { if ($2 == "L" && $3 == 0.2) ph = 2 }
	else if (ph == 2) { if (!tracked) seen[$2] = 1; if (seen["L"] && seen["R"]) { ph = 3; delete seen } }
	else if (ph == 3) { if (tracked) seen[$2] = 1; if (seen["L"] && seen["R"]) { ph = 4; delete seen } }
	else if (ph == 4) { if ($2 == "L" && $3 == -0.2) ph = 5 }
}
END { exit !(ph >= want) }'
phase() { upto "$(printf '%s' "$PH" | sed "s/want)/$1)/")"; }
phase 1; check "record --source gamepad under padplug: both hands tracked" [ $? -eq 0 ]
printf 'event 3 0 32767\nevent 0 0 0\n' >&3
phase 2; check "padplug's event into the node: the left hand at its box's right edge" [ $? -eq 0 ]
echo unplug >&3
phase 3; check "unplugged: both gloves recorded as lost (disconnected)" [ $? -eq 0 ]
echo plug >&3
phase 4; check "plugged in again (as event8): both hands tracked again within the rescan" [ $? -eq 0 ]
printf 'event 3 0 -32768\nevent 0 0 0\n' >&3
phase 5; check "after the replug the pad's events move the hand again (left edge, x -0.2)" [ $? -eq 0 ]
echo stop >&3
exec 3>&-
wait $emu
rc=$?
check "record ends on SIGINT with exit 0 and keeps the take" sh -c "[ $rc -eq 0 ] && [ -s '$P.trace' ]"
check "the take with the unplug replays (test exit 0)" "$G" test "$P.trace"
check "padplug saw it all: plugged event7, unplugged, plugged event8" \
    sh -c "grep -q 'plugged /dev/input/event7' '$P.log' && grep -q 'unplugged /dev/input/event7' '$P.log' && grep -q 'plugged /dev/input/event8' '$P.log'"
exit 0
