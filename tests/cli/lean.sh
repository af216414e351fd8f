#!/bin/sh
# lean.sh - the two programs (Makefile, src/cmd/handoff.c): glovepup links none of the
# terminal, USB and OSC libraries and runs the headless commands itself; every other
# command, and replay in the TUI or with streams, is glovepup-full's, exec'd in the same
# process with the command line as given; without glovepup-full, one line and exit 2.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/lean
top=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
TR=$top/traces/walk-wave.trace
FULL=$(dirname "$G")/glovepup-full
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}

# --- what each program links ---------------------------------------------------------
needed() { # the NEEDED entries of an ELF file, one a line
	if command -v readelf >/dev/null 2>&1; then
		readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'
	else
		ldd "$1" | awk '{ print $1 }'
	fi
}
if command -v readelf >/dev/null 2>&1 || command -v ldd >/dev/null 2>&1; then
	needed "$G" > "$T/lean.needed"
	needed "$FULL" > "$T/full.needed"
	check "glovepup needs libc, libm and libinih" sh -c "grep -q '^libc\.so' '$T/lean.needed' &&
	    grep -q '^libm\.so' '$T/lean.needed' && grep -q '^libinih\.so' '$T/lean.needed'"
	for l in ncursesw tinfo hidapi usb lo udev; do
		check "glovepup does not link lib$l" sh -c "! grep -q '^lib$l[-.]' '$T/lean.needed'"
	done
	for l in ncursesw hidapi-libusb lo; do
		check "glovepup-full links lib$l" grep -q "^lib$l\\." "$T/full.needed"
	done
else
	echo "ok - NEEDED libraries # SKIP neither readelf nor ldd is installed"
fi

# --- the headless commands never hand over --------------------------------------------
# A stand-in for glovepup-full that says it ran, with its arguments, and exits 99.
cat > "$T/fake-full" <<EOF
#!/bin/sh
for a in "\$@"; do printf '%s\n' "\$a"; done > '$T/handed'
exit 99
EOF
chmod +x "$T/fake-full"
lean() { # description, then glovepup's arguments: runs with the fake, never hands over
	d=$1; shift
	rm -f "$T/handed"
	GLOVEPUP_FULL=$T/fake-full "$G" "$@" > "$T/out" 2> "$T/err"
	rc=$?
	if [ $rc -eq 0 ] && [ ! -e "$T/handed" ]; then ok "$d"; else nok "$d (exit $rc)"; fi
}
lean "--version runs in glovepup" --version
lean "--help runs in glovepup" --help
lean "help replay runs in glovepup" help replay
lean "replay --help runs in glovepup" replay --help
lean "replay --headless runs in glovepup" replay --headless --joints all "$TR"
lean "replay --headless --output none runs in glovepup" replay --headless --output none "$TR"
lean "replay --headless --vmc-no-bundle (no stream) runs in glovepup" replay --headless \
    --vmc-no-bundle --output none "$TR"
lean "test runs in glovepup" test "$TR"
lean "config runs in glovepup" config "$TR"
lean "bvh info runs in glovepup" bvh info "$top/data/character.bvh"
lean "export runs in glovepup" export -o "$T/out.bvh" "$TR"
lean "p5 decode runs in glovepup" p5 decode 090403
rm -f "$T/handed"
GLOVEPUP_FULL=$T/fake-full "$G" replay --headless --vmc=nohost "$TR" 2> "$T/err"
check "a bad --vmc value is refused by glovepup itself (exit 2, no hand-over)" sh -c \
    "[ $? -eq 2 ] && [ ! -e '$T/handed' ] && grep -q 'expected HOST:PORT' '$T/err'"

# --- the others are glovepup-full's, with the command line unchanged -------------------
full() { # description, then glovepup's arguments: exit 99 and the same arguments handed over
	d=$1; shift
	rm -f "$T/handed"
	GLOVEPUP_FULL=$T/fake-full "$G" "$@" > "$T/out" 2> "$T/err" < /dev/null
	rc=$?
	for a in "$@"; do printf '%s\n' "$a"; done > "$T/want"
	if [ $rc -eq 99 ] && cmp -s "$T/want" "$T/handed" && [ ! -s "$T/err" ]; then
		ok "$d"
	else
		nok "$d (exit $rc)"
	fi
}
full "plain glovepup is glovepup-full's (live, or the demo)"
full "live is glovepup-full's" live --fps 20
full "demo is glovepup-full's" demo --ascii
full "virtual is glovepup-full's" virtual
full "record is glovepup-full's" record -o "$T/r.trace"
full "devices is glovepup-full's" devices --json
full "calibrate is glovepup-full's" calibrate --show
full "demo --help is glovepup-full's" demo --help
full "help demo is glovepup-full's" help demo
full "replay in the TUI is glovepup-full's, options as given" replay --paused --fps 9 "$TR" --ascii
full "replay --headless --vmc is glovepup-full's" replay --headless --vmc "$TR" --output none
full "replay --headless --osc=HOST:PORT is glovepup-full's" replay --headless \
    --osc=127.0.0.1:9 -- "$TR"

# --- glovepup-full missing --------------------------------------------------------------
GLOVEPUP_FULL=$T/none "$G" demo > "$T/out" 2> "$T/err" < /dev/null
rc=$?
check "no glovepup-full: exit 2" [ $rc -eq 2 ]
check "no glovepup-full: one line on stderr, nothing on stdout" sh -c \
    "[ \$(wc -l < '$T/err') -eq 1 ] && [ ! -s '$T/out' ]"
check "no glovepup-full: the message names the path looked for" grep -qx \
    "glovepup demo: cannot run $T/none: No such file or directory (the terminal UI, the gloves and OSC are glovepup-full's; GLOVEPUP_FULL names it)" \
    "$T/err"
GLOVEPUP_FULL=$T/none "$G" < /dev/null > /dev/null 2> "$T/err"
check "no glovepup-full, plain glovepup: exit 2, named as live" sh -c \
    "[ $? -eq 2 ] && grep -q '^glovepup live: cannot run $T/none: ' '$T/err'"
# A lean program alone in a directory looks beside itself, then in the installed place.
mkdir -p "$T/alone"
cp "$G" "$T/alone/glovepup"
(unset GLOVEPUP_FULL; "$T/alone/glovepup" virtual < /dev/null > /dev/null 2> "$T/err")
rc=$?
libexec=$(sed -n 's/^glovepup virtual: cannot run \(.*\)\/glovepup-full: .*/\1/p' "$T/err")
if [ -n "$libexec" ] && [ -e "$libexec/glovepup-full" ]; then
	echo "ok - alone, the installed glovepup-full is named # SKIP one is installed in $libexec"
else
	check "alone, without glovepup-full: exit 2, naming the installed .../libexec/glovepup/glovepup-full" \
	    sh -c "[ $rc -eq 2 ] && echo '$libexec' | grep -q '/libexec/glovepup\$'"
fi
cp "$FULL" "$T/alone/glovepup-full"
(unset GLOVEPUP_FULL; "$T/alone/glovepup" demo --help > "$T/out" 2>&1)
check "alone, with glovepup-full beside it: that one runs" grep -q '^usage: glovepup demo' "$T/out"

# --- a TUI command through the exec, as a person runs it --------------------------------
if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - the demo through glovepup-full # SKIP tmux is not installed"
	exit 0
fi
S=gp-lean-$$
. "$(dirname "$0")/tmux.inc"
rm -f "$T/pid" "$T/rc"
tmux new-session -d -s "$S" -x 80 -y 24 \
    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color sh -c 'echo \$\$ > $T/pid; exec \"$G\" demo'; echo \$? > $T/rc; sleep 60"
check "the demo starts through glovepup" wait_for "q quit"
pid=$(cat "$T/pid" 2>/dev/null)
exe=$(readlink "/proc/$pid/exe" 2>/dev/null)
check "it runs as glovepup-full in glovepup's own process ($exe)" sh -c \
    "[ '$exe' = \"\$(readlink -f '$FULL')\" ]"
tmux send-keys -t "$S" q
i=0
while [ $i -lt 300 ] && [ ! -s "$T/rc" ]; do sleep 0.1; i=$((i + 1)); done
check "q quits with exit 0" [ "$(cat "$T/rc" 2>/dev/null)" = 0 ]
tmux kill-session -t "$S" 2>/dev/null

# Plain glovepup without a glove plugged in: the demo, as before the split.
if "$G" devices 2>/dev/null | grep -q '^no P5 glove found'; then
	tmux new-session -d -s "$S" -x 80 -y 24 \
	    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color '$G'; sleep 60"
	check "plain glovepup without a glove plays the demo, through glovepup-full" \
	    wait_for "playing the demo"
	tmux kill-session -t "$S" 2>/dev/null
else
	echo "ok - plain glovepup without a glove plays the demo # SKIP a P5 is plugged in"
fi
