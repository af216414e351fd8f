#!/bin/sh
# SPDX-License-Identifier: MIT
# live_clock.sh - the live clock (docs/clock.md): `live --source vmc` steps the core once
# per datagram, however the datagrams bunch up, and on no fixed rate: N datagrams sent in
# a burst give N steps made by samples (--dump-state tags each live step "sample DT" or
# "idle DT"), each with its own time.  Then `live` on an emulated P5 tower steps once per
# report the source decodes.  Waits are on events with a deadline, never on timing.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/live_clock
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
if ! command -v tmux >/dev/null 2>&1 || ! command -v oscsend >/dev/null 2>&1; then
	echo "ok - live clock # SKIP needs tmux and oscsend (liblo-tools)"
	exit 0
fi
. "$top/tests/cli/tmux.inc"
S=gp-live-clock
port=$((46000 + $$ % 5000))
N=25
# direct hands (one message a datagram); a timeout longer than the test, so no "lost"
# sample adds a step of its own
printf '[vmc]\nmode = direct\ntimeout = 60\n' > "$T/c.conf"
tmux new-session -d -s "$S" -x 100 -y 30 \
    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color '$G' live --source vmc:127.0.0.1:$port --config '$T/c.conf' --dump-state '$T/dump.txt' --log '$T/log.txt'; echo \$? > '$T/rc'; sleep 60"
# the screen is up once the source's socket is there (it is opened before the screen)
wait_for "vmc" || nok "live --source vmc shows its screen"
# idle steps (no sample yet) are tagged as such
wait_until grep -q ' idle ' "$T/dump.txt"
check "with no sample, live steps on its own (idle) at the fixed rate" grep -q ' idle 0\.' "$T/dump.txt"
i=1
while [ $i -le $N ]; do
	oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos sfffffff LeftHand "-0.$i" 1.2 0.25 0 0 0 1
	i=$((i + 1))
done
n_samples() { grep -c ' sample ' "$T/dump.txt" 2>/dev/null; }
wait_until sh -c "[ \"\$(grep -c ' sample ' '$T/dump.txt')\" -ge $N ]"
tmux send-keys -t "$S" q
wait_until test -s "$T/rc"
check "live --source vmc exits 0" [ "$(cat "$T/rc" 2>/dev/null)" = 0 ]
ns=$(n_samples)
check "$N datagrams give $N steps made by samples (got $ns)" [ "$ns" = "$N" ]
check "the log counts them" grep -q "steps: $N on samples" "$T/log.txt"
# each sample step at its own time: the core's clock (field 2) rises at every one
check "every sample step moves the clock on (dt > 0)" \
    awk '$9 == "sample" { n++; if (!($10 > 0) || (n > 1 && !($2 > last))) bad++; last = $2 }
        END { exit !(n > 0 && bad == 0) }' "$T/dump.txt"

# --- a P5 tower (tests/usb/p5emu under umockdev): a step on each report ------------------
# The emulator holds each packet for the program's URB (--hold), so nothing is dropped
# however loaded the machine; live's --log, at the quit, counts the reports the source
# decoded and the steps samples made: one each, the reader thread's pipe waking the loop.
E=$(dirname "$G")/tests/usb/p5emu
if [ ! -x "$E" ] || ! command -v umockdev-wrapper >/dev/null 2>&1; then
	echo "ok - live steps on each P5 report # SKIP needs $E (make check builds it) and umockdev-wrapper"
	exit 0
fi
# a sanitizer build must not insist on coming first in the preload list (passed on the
# command line: the tmux server keeps the environment it started with)
ASAN_OPTIONS=verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export ASAN_OPTIONS
awk 'BEGIN { for (t = 0; t <= 1.5; t += 0.05)
	printf "%.2f %.4f %.4f 0.65 0 0 0 %d 10 20 30 40\n", t, 0.1 * cos(3 * t),
	    0.05 + 0.1 * sin(3 * t), int(t * 40) % 60 }' > "$T/circle.poses"
"$E" gen "$T/circle.poses" > "$T/circle.stream"
printf '[p5]\nright.path = 1-2:1.1\n' > "$T/p5.conf"
S=gp-live-p5
rm -f "$T/p5.rc"
tmux new-session -d -s "$S" -x 100 -y 30 \
    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color ASAN_OPTIONS=$ASAN_OPTIONS umockdev-wrapper '$E' run --hold --log '$T/emu.log' --tower '$T/circle.stream' -- '$G' live --config '$T/p5.conf' --dump-state '$T/p5.dump' --log '$T/p5.log'; echo \$? > '$T/p5.rc'; sleep 60"
wait_until grep -q 'stream played' "$T/emu.log"
tmux send-keys -t "$S" q
wait_until test -s "$T/p5.rc"
check "live under the emulated tower exits 0" [ "$(cat "$T/p5.rc" 2>/dev/null)" = 0 ]
reports=$(sed -n 's/.*right glove: \([0-9]*\) reports.*/\1/p' "$T/p5.log")
steps=$(sed -n 's/.*steps: \([0-9]*\) on samples.*/\1/p' "$T/p5.log")
check "one step per P5 report ($reports reports, $steps sample steps)" \
    sh -c "[ '${reports:-0}' -ge 50 ] && [ '$reports' = '$steps' ]"
dumped=$(grep -c ' sample ' "$T/p5.dump" 2>/dev/null)
check "--dump-state tags as many sample steps ($dumped)" \
    sh -c "[ -n '$steps' ] && [ '$dumped' = '$steps' ]"
