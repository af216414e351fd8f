#!/bin/sh
# SPDX-License-Identifier: MIT
# messages.sh - messages that say what to do: --vmc HOST:PORT written with a space, a
# mistyped command, `help [COMMAND]` and `version`, a trace with no @expect, no P5 glove
# for record and calibrate, calibrate --config NEWFILE, one error style
# "glovepup COMMAND: FILE:LINE:COL: message", and usage errors on one line with a
# "did you mean" (options and commands, unique prefixes of commands run them).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/messages
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
DEMO=$top/data/demo.trace
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
# run WANT_STATUS ARGS...: stdout to $T/out, stderr to $T/err; true when the status is WANT
run() {
	want=$1; shift
	"$G" "$@" >"$T/out" 2>"$T/err" </dev/null
	[ $? -eq "$want" ]
}

# --- an optional value written with a space ------------------------------------------
for c in "demo" "virtual" "live" "replay $DEMO" "replay --headless $DEMO"; do
	for o in vmc osc; do
		# shellcheck disable=SC2086
		check "$c --$o 127.0.0.1:9000: exit 2 and 'write --$o=127.0.0.1:9000'" sh -c \
		    "'$G' $c --$o 127.0.0.1:9000 2>'$T/err' >/dev/null </dev/null; [ \$? -eq 2 ] &&
		    grep -q -- \"write --$o=127.0.0.1:9000\" '$T/err'"
	done
done
check "an operand that is no address still gets the plain message" sh -c \
    "'$G' demo --vmc extra 2>&1 | grep -q 'takes no operands'"

# --- commands: did you mean, help, version ---------------------------------------------
check "a mistyped command: exit 2 and 'did you mean replay?'" sh -c \
    "'$G' replya 2>'$T/err'; [ \$? -eq 2 ] && grep -q 'did you mean replay?' '$T/err'"
check "'exprot': did you mean export?" sh -c "'$G' exprot 2>&1 | grep -q 'did you mean export?'"
check "nothing near: no suggestion, the way to the list" sh -c \
    "'$G' xyzzy 2>&1 | grep -qx \"glovepup: unknown command 'xyzzy'; see 'glovepup help'\""
check "glovepup help: the command list, exit 0" sh -c \
    "'$G' help | grep -q '^  replay ' && '$G' help | grep -q '^  version '"
check "glovepup help replay is replay --help" sh -c \
    "'$G' help replay > '$T/h1' && '$G' replay --help > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup help bvh is bvh --help" sh -c \
    "'$G' help bvh > '$T/h1' && '$G' bvh --help > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup help nosuch: exit 2" run 2 help nosuch
check "glovepup help replya: did you mean" sh -c "'$G' help replya 2>&1 | grep -q 'did you mean replay?'"
check "glovepup version: the version, as --version" sh -c \
    "[ \"\$('$G' version)\" = \"\$('$G' --version)\" ] && '$G' version | grep -q '^glovepup [0-9]'"
check "glovepup version x: exit 2" run 2 version x

# --- test: a trace with no @expect -----------------------------------------------------
printf 'glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' >"$T/noexp.trace"
run 0 test "$T/noexp.trace"
check "test on a trace with no @expect says nothing was checked" sh -c \
    "grep -q 'noexp.trace: nothing checked: the trace has no @expect lines' '$T/out' &&
    grep -q '^0 passed, 0 failed (nothing was checked' '$T/out'"
run 0 test "$DEMO"
check "test on a trace with @expect lines says nothing of the kind" sh -c \
    "! grep -q 'nothing' '$T/out'"
run 2 test "$T/no-such.trace"; rc=$?
check "test on a missing file: exit 2, and not 'no @expect lines'" sh -c \
    "[ $rc -eq 0 ] && grep -q '^0 passed, 0 failed (nothing was checked: see the errors above)' '$T/out' &&
    ! grep -q 'no @expect' '$T/out'"

# --- one error style -----------------------------------------------------------------
printf 'glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n0.1 L x 0 0\n' >"$T/bad.trace"
printf '[waist]\nengage_sped = 1\n' >"$T/bad.conf"
B=$T/bad.trace
for c in "replay:replay --headless $B" "test:test $B" "export:export -o $T/o.bvh $B" \
    "calibrate:calibrate --headless --trace $B" "config:config --config $T/bad.conf" \
    "calibrate:calibrate --show --config $T/bad.conf"; do
	name=${c%%:*} args=${c#*:}
	# shellcheck disable=SC2086
	"$G" $args >/dev/null 2>"$T/err" </dev/null
	rc=$?
	check "$args: exit 2, 'glovepup $name: FILE:LINE' first" sh -c \
	    "[ $rc -eq 2 ] && head -n 1 '$T/err' | grep -q '^glovepup $name: $T/bad\.[a-z]*:[0-9][0-9]*[:]'"
done
for c in "config:config" "replay --headless:replay" "demo:demo" "bvh info:bvh info" \
    "calibrate:calibrate" "p5:p5"; do
	args=${c%%:*} name=${c#*:}
	# shellcheck disable=SC2086
	"$G" $args --no-such-option >/dev/null 2>"$T/err" </dev/null
	check "$args --no-such-option: exit 2, one line 'glovepup $name: unknown option', see help" sh -c \
	    "[ $? -eq 2 ] && [ \$(wc -l < '$T/err') -eq 1 ] && grep -qx \"glovepup $name: unknown option '--no-such-option'; see 'glovepup help ${name%% *}'\" '$T/err'"
done

# --- usage errors: one line, "did you mean", see 'glovepup help CMD', exit 2 ----------------
# line WANT ARGS...: exit 2 and stderr is the one line WANT (nothing on stdout)
line() {
	want=$1; shift
	"$G" "$@" >"$T/out" 2>"$T/err" </dev/null
	[ $? -eq 2 ] && [ ! -s "$T/out" ] && [ "$(wc -l < "$T/err")" -eq 1 ] &&
	    [ "$(cat "$T/err")" = "$want" ]
}
W=$top/traces/walk-turn.trace
check "replay --headles: did you mean --headless" line \
    "glovepup replay: unknown option '--headles' (did you mean '--headless'?); see 'glovepup help replay'" \
    replay --headles "$W"
check "replay --headless --jionts: did you mean --joints" line \
    "glovepup replay: unknown option '--jionts' (did you mean '--joints'?); see 'glovepup help replay'" \
    replay --headless --jionts all "$W"
check "replay --joints without --headless: an option of replay --headless" line \
    "glovepup replay: --joints is an option of replay --headless; see 'glovepup help replay'" \
    replay --joints all "$W"
check "replay --headless --ascii: an option of replay without --headless" line \
    "glovepup replay: --ascii is an option of replay without --headless; see 'glovepup help replay'" \
    replay --headless --ascii "$W"
check "replay --head: both options it begins are named" line \
    "glovepup replay: unknown option '--head' (did you mean '--headless' or '--heading'?); see 'glovepup help replay'" \
    replay --head "$W"
check "an abbreviated option is not taken: --headl, did you mean --headless" line \
    "glovepup replay: unknown option '--headl' (did you mean '--headless'?); see 'glovepup help replay'" \
    replay --headless --headl "$W"
check "demo --fsp 10: did you mean --fps" line \
    "glovepup demo: unknown option '--fsp' (did you mean '--fps'?); see 'glovepup help demo'" demo --fsp 10
check "virtual --acsii: did you mean --ascii" line \
    "glovepup virtual: unknown option '--acsii' (did you mean '--ascii'?); see 'glovepup help virtual'" \
    virtual --acsii
check "bvh info --jsno: did you mean --json" line \
    "glovepup bvh info: unknown option '--jsno' (did you mean '--json'?); see 'glovepup help bvh'" \
    bvh info --jsno x.bvh
check "bvh joints --json: not an option of joints" line \
    "glovepup bvh joints: unknown option '--json'; see 'glovepup help bvh'" bvh joints --json x.bvh
check "glovepup --versoin: did you mean --version, 'glovepup:' not argv[0]" line \
    "glovepup: unknown option '--versoin' (did you mean '--version'?); see 'glovepup help'" --versoin
check "glovepup -v: an unknown short option" line "glovepup: unknown option '-v'; see 'glovepup help'" -v
check "a missing option value: --fps needs a value" line \
    "glovepup demo: --fps needs a value; see 'glovepup help demo'" demo --fps
check "a missing short option value: -c (--config) needs a value" line \
    "glovepup replay: -c (--config) needs a value; see 'glovepup help replay'" replay --headless "$W" -c
check "a value given to a flag: --ascii takes no value" line \
    "glovepup demo: --ascii takes no value; see 'glovepup help demo'" demo --ascii=yes
check "a missing operand: replay, a trace file is needed" line \
    "glovepup replay: a trace file is needed; see 'glovepup help replay'" replay
check "a missing operand: replay --headless" line \
    "glovepup replay: a trace file is needed; see 'glovepup help replay'" replay --headless
check "a missing operand: test" line \
    "glovepup test: a trace file or directory is needed; see 'glovepup help test'" test
check "a missing operand: export" line "glovepup export: -o OUT.bvh is needed; see 'glovepup help export'" export
check "a missing operand: bvh info" line \
    "glovepup bvh info: needs exactly one FILE; see 'glovepup help bvh'" bvh info
check "a missing operand: bvh" line \
    "glovepup bvh: a subcommand is needed: info, convert, joints or retarget; see 'glovepup help bvh'" bvh
check "an extra operand: demo x" line "glovepup demo: takes no operands ('x'); see 'glovepup help demo'" demo x
# glovepup under another name still says glovepup
ln -sf "$G" "$T/gp"
check "run as gp: messages start 'glovepup:'" sh -c \
    "'$T/gp' --bogus 2>&1 | grep -q \"^glovepup: unknown option '--bogus'\""

# --- commands by unique prefix; ambiguous and near ones suggested --------------------------
check "glovepup cal --help is calibrate --help" sh -c \
    "'$G' cal --help > '$T/h1' && '$G' calibrate --help > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup conf prints the configuration, as config" sh -c \
    "'$G' conf > '$T/h1' && '$G' config > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup dev --help is devices --help" sh -c \
    "'$G' dev --help > '$T/h1' && '$G' devices --help > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup vers is version" sh -c "[ \"\$('$G' vers)\" = \"\$('$G' --version)\" ]"
check "glovepup re: ambiguous, record or replay" line \
    "glovepup: ambiguous command 're' (did you mean record or replay?); see 'glovepup help'" re
check "glovepup d: ambiguous, demo or devices" line \
    "glovepup: ambiguous command 'd' (did you mean demo or devices?); see 'glovepup help'" d
check "glovepup calibration: did you mean calibrate" line \
    "glovepup: unknown command 'calibration' (did you mean calibrate?); see 'glovepup help'" calibration
check "glovepup configure: did you mean config" line \
    "glovepup: unknown command 'configure' (did you mean config?); see 'glovepup help'" configure
check "glovepup p6: did you mean p5" line "glovepup: unknown command 'p6' (did you mean p5?); see 'glovepup help'" p6
check "glovepup help cal is calibrate --help" sh -c \
    "'$G' help cal > '$T/h1' && '$G' calibrate --help > '$T/h2' && cmp -s '$T/h1' '$T/h2'"
check "glovepup help --help and help -h: help's own usage, exit 0" sh -c \
    "'$G' help --help | grep -q '^usage: glovepup help \\[COMMAND\\]' && '$G' help -h | grep -q '^usage: glovepup help'"
check "glovepup version --help: version's own usage, exit 0" sh -c \
    "'$G' version --help | grep -q '^usage: glovepup version'"
printf 'HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 7\n' >"$T/bad.bvh"
"$G" bvh info "$T/bad.bvh" >/dev/null 2>"$T/err"
check "bvh info: 'glovepup bvh: FILE:LINE:COL: message'" sh -c \
    "head -n 1 '$T/err' | grep -q '^glovepup bvh: $T/bad.bvh:5:[0-9]*: '"
# a clip named by a configuration: the BVH's own line, then the key and line that named it
printf '[motion.walk]\nclip = %s\n' "$T/bad.bvh" >"$T/badclip.conf"
"$G" replay --headless -c "$T/badclip.conf" traces/motion-walk.trace >"$T/out" 2>"$T/err"
rc=$?
check "broken clip: exit 2, the BVH's FILE:LINE:COL, then (motion.walk.clip, CONF:2)" sh -c \
    "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && head -n 1 '$T/err' | grep -q \
    '^glovepup replay: $T/bad.bvh:5:[0-9]*: .* (motion.walk.clip, $T/badclip.conf:2)\$'"

# --- no P5 glove: record and calibrate say so ---------------------------------------------
if "$G" devices 2>/dev/null | grep -q '^no P5 glove found'; then
	"$G" record -o "$T/r.trace" -d 0.3 >/dev/null 2>"$T/err" </dev/null
	check "record without a glove: says no P5 was found and suggests --source virtual" sh -c \
	    "grep -q 'no P5 glove found' '$T/err' && grep -q -- '--source virtual' '$T/err'"
	# p5-capture: before recording anything (a 600 s take would be a hang), exit 1, and no
	# p5-capture-DATE directory in the directory it ran in
	mkdir -p "$T/cap"
	(cd "$T/cap" && timeout 120 sh "$top/scripts/p5-capture" -s 600 -g "$G" > "$T/cap.out" 2> "$T/cap.err"); rc=$?
	check "p5-capture without a glove: exit 1 at once, saying so, and nothing left behind" sh -c \
	    "[ $rc -eq 1 ] && grep -q 'p5-capture: no P5 glove found, so nothing was recorded' '$T/cap.err' &&
	    ! grep -q 'recording' '$T/cap.out' && [ -z \"\$(ls -A '$T/cap')\" ]"
else
	echo "ok - record without a glove # SKIP a P5 glove is plugged in"
fi

if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - calibrate through tmux # SKIP tmux is not installed"
	exit 0
fi
. "$(dirname "$0")/tmux.inc"
S=gp-msg-$$
if "$G" devices 2>/dev/null | grep -q '^no P5 glove found'; then
	tmux new-session -d -s "$S" -x 100 -y 30 "XDG_CONFIG_HOME='$T/xdg' '$G' calibrate \
	    2>'$T/cal.err'; echo rc=\$? >>'$T/cal.err'; sleep 30"
	i=0
	while [ $i -lt 300 ] && ! grep -q '^rc=' "$T/cal.err" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
	check "calibrate without a glove: exit 1, no P5 found, try --source virtual" sh -c \
	    "grep -q '^rc=1' '$T/cal.err' && grep -q 'no P5 glove found' '$T/cal.err' &&
	    grep -q -- '--source virtual' '$T/cal.err'"
	tmux kill-session -t "$S" 2>/dev/null
else
	echo "ok - calibrate without a glove # SKIP a P5 glove is plugged in"
fi

# calibrate --config NEWFILE: the wizard starts from the defaults and creates the file
rm -f "$T/new.conf"
tmux new-session -d -s "$S" -x 100 -y 30 "'$G' calibrate --source virtual --step fingers \
    --config '$T/new.conf' --countdown 0.2 --fingers-time 3 2>'$T/new.err'; \
    echo rc=\$? >>'$T/new.err'; sleep 30"
wait_for 'Enter: start' >/dev/null
tmux send-keys -t "$S" Tab Tab Enter
wait_for 'Recording' >/dev/null
# f toggles every finger, which then bends at the virtual glove's own speed: each toggle
# waits until the bends have got there
for b in 1.00 0.00 1.00; do tmux send-keys -t "$S" f; wait_for "bend $b $b $b $b $b" >/dev/null; done
wait_for 'fingers recorded' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'fingers.left.max = ' >/dev/null
tmux send-keys -t "$S" s
i=0
while [ $i -lt 300 ] && ! grep -q '^rc=' "$T/new.err" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
check "calibrate --config NEWFILE: the wizard saves, creating the file" sh -c \
    "grep -q '^rc=0' '$T/new.err' && grep -q '^\[fingers.left\]' '$T/new.conf'"
check "calibrate --show --config NEWFILE reads it back" sh -c \
    "'$G' calibrate --show --config '$T/new.conf' | grep -q '^fingers.left.max .*new.conf, line'"
tmux kill-session -t "$S" 2>/dev/null
