#!/bin/sh
# SPDX-License-Identifier: MIT
# tui.sh - the terminal program driven as a person would, through tmux (send-keys,
# capture-pane): panels, the keys of the help line, resizing, the ASCII fallback, a
# replay paused on the right frame, one truth with headless replay, signals and
# terminal restoration, TERM=dumb.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/tui
mkdir -p "$T"
DATA=$top/data
DEMO=$DATA/demo.trace
export GLOVEPUP_DATADIR="$DATA"
S=gp-tui-$$
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}

# --- without tmux --------------------------------------------------------------------
TERM=dumb "$G" demo >"$T/dumb.out" 2>&1 </dev/null
rc=$?
check "TERM=dumb is refused with exit 2" [ "$rc" -eq 2 ]
check "TERM=dumb: the message says why" grep -q 'TERM=dumb' "$T/dumb.out"
TERM=xterm "$G" demo </dev/null >"$T/notty.out" 2>&1
check "not a terminal: exit 2" [ $? -eq 2 ]
check "demo --help prints usage and exits 0" sh -c "'$G' demo --help | grep -q 'usage: glovepup demo'"
check "virtual --help and live --help" sh -c "'$G' virtual --help >/dev/null && '$G' live --help >/dev/null"
"$G" demo --fps 0 >/dev/null 2>&1
check "--fps 0 is bad usage (exit 2)" [ $? -eq 2 ]

if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - tmux tests # SKIP tmux is not installed"
	exit 0
fi

. "$(dirname "$0")/tmux.inc"
# Each key is followed by a wait for what it should show (wait_for, wait_until: a deadline
# of 30 s only a failure reaches), never by a sleep standing in for one.
keys() { tmux send-keys -t "$S" "$@"; }
steps() { # N: step N frames of a paused replay, in one burst of keys
	tmux send-keys -t "$S" $(awk -v n="$1" 'BEGIN { while (n-- > 0) printf ". " }')
}
frame_no() { cap | sed -n 's/.*frame \([0-9][0-9]*\).*/\1/p' | tail -n 1; }
# start: $1 = locale, rest = glovepup arguments; the pid goes to $T/pid, the exit to $T/rc
start() {
	loc=$1; shift
	rm -f "$T/rc" "$T/pid"
	tmux kill-session -t "$S" 2>/dev/null
	tmux new-session -d -s "$S" -x 80 -y 24 \
	    "env LANG=$loc LC_ALL=$loc TERM=xterm-256color sh -c 'echo \$\$ > $T/pid; exec \"$G\" $*'; echo \$? > $T/rc; sleep 60"
	wait_for "q quit"
}
exited() { # wait for the program's exit status file
	i=0
	while [ $i -lt 300 ] && [ ! -s "$T/rc" ]; do sleep 0.1; i=$((i + 1)); done
	[ -s "$T/rc" ]
}

# --- the demo and its panels -----------------------------------------------------------
check "the demo starts in an 80x24 tmux pane" start C.UTF-8 demo --log "$T/log"
cap > "$T/screen.txt"
for p in "back view" "L trace" "R trace" "raw" "cal" "ypr" "T I M R P" "MODE" \
    "active leg" "MOTION" "clip \[" "waist" "top|side" "q quit" "demo.trace  t "; do
	check "the demo shows '$p'" grep -q -- "$p" "$T/screen.txt"
done
sleep 1.5  # a steady state over many frames: time must pass, no event marks it
check "the glove panels say 'tracked' once each, not twice" sh -c \
    "[ \$(tmux capture-pane -p -t '$S' | sed -n 1,2p | grep -o tracked | wc -l) -eq 2 ]"
check "UTF-8 locale: the figure is drawn in braille" sh -c \
    "LC_ALL=C grep -q \"\$(printf '\342[\240-\243]')\" '$T/screen.txt'"

# --- keys from the help line -----------------------------------------------------------
keys Space
check "space pauses" wait_for "paused"
f0=$(frame_no)
keys .
check ". steps exactly one frame ($f0 -> $((f0 + 1)))" wait_for "frame $((f0 + 1)) "
f1=$(frame_no)
# (an absence: some time must pass, which no event marks)
sleep 0.5
check "paused: the frame does not move" [ "$(frame_no)" -eq "$f1" ]
keys +
check "+ doubles the speed" wait_for " x2 "
keys - - -
check "- down to a quarter" wait_for " x1/4 "
keys v
check "v: front view" wait_for "front view"
keys v
check "v: side view" wait_for "side view"
keys v
check "v: top view" wait_for "top view"
keys v ]
check "] orbits the view" wait_for "back view (orbited)"
keys o
check "o resets the orbit" wait_until sh -c "tmux capture-pane -p -t '$S' | grep 'back view' | grep -vq orbited"
keys l
check "l toggles loop off" wait_until sh -c "! tmux capture-pane -p -t '$S' | tail -n 1 | grep -q ' loop'"
keys l
check "l toggles loop on again" wait_until sh -c "tmux capture-pane -p -t '$S' | tail -n 1 | grep -q ' loop'"
keys r
check "r goes back to the start" wait_for "frame 0 "
keys Space
check "space resumes playing" wait_for "playing"

# --- the help overlay ----------------------------------------------------------------
check "the help line names ? (help)" sh -c "tmux capture-pane -p -t '$S' | sed -n 23p | grep -q '? help'"
keys ?
check "?: the help overlay opens" wait_for "HELP: the keys of demo and replay"
check "help: the camera keys, pause and speed" sh -c "tmux capture-pane -p -t '$S' | grep -q 'orbit the view' &&
    tmux capture-pane -p -t '$S' | grep -q 'pause or resume' && tmux capture-pane -p -t '$S' | grep -q 'faster, slower'"
check "help: how to reach waist control and the motions, the gauge letters" sh -c \
    "tmux capture-pane -p -t '$S' | grep -q 'Waist control:' && tmux capture-pane -p -t '$S' | grep -q 'j jump'"
check "help: the figure and panels are hidden" sh -c "! tmux capture-pane -p -t '$S' | grep -q 'MOTION'"
keys Escape
check "Esc closes the help" wait_for "MOTION"
keys F1
check "F1 opens it too" wait_for "HELP: the keys"
keys v
check "any key closes it, and does its own work (v: front view)" wait_for "front view"
keys V

# --- resizing ------------------------------------------------------------------------
tmux resize-window -t "$S" -x 100 -y 30 2>/dev/null || tmux resize-pane -t "$S" -x 100 -y 30
check "100x30: the status line is on row 30" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | sed -n 30p | grep -q 'demo.trace'"
check "100x30: every panel still shows" sh -c "tmux capture-pane -p -t '$S' | grep -q MOTION"
tmux resize-window -t "$S" -x 40 -y 10 2>/dev/null || tmux resize-pane -t "$S" -x 40 -y 10
check "40x10: 'make me bigger'" wait_for "make me bigger"
check "40x10: no panels drawn" sh -c "! tmux capture-pane -p -t '$S' | grep -q MOTION"
tmux resize-window -t "$S" -x 80 -y 24 2>/dev/null || tmux resize-pane -t "$S" -x 80 -y 24
check "back to 80x24: the panels return" wait_for "MOTION"

# After a resize the screen equals a fresh start at the new size: nothing of the old
# figure, ground line or panels stays behind (a width and height shrink, a height-only
# shrink), for the main screen, the calibration wizard and the wizard inside `K`.
# same_after_resize NAME W1 H1 W2 H2 KEYS ARGS...: two sessions, one started at W1xH1,
# sent KEYS and resized, one started at W2xH2 and sent KEYS; their captures must match.
same_after_resize() {
	n=$1 w1=$2 h1=$3 w2=$4 h2=$5 k=$6; shift 6
	for at in a b; do
		if [ $at = a ]; then w=$w1 h=$h1; else w=$w2 h=$h2; fi
		tmux kill-session -t "$S-$at" 2>/dev/null
		tmux new-session -d -s "$S-$at" -x "$w" -y "$h" "env LANG=C.UTF-8 LC_ALL=C.UTF-8 \
		    TERM=xterm-256color XDG_CONFIG_HOME='$T/rz-xdg' '$G' $*; sleep 60"
		S0=$S S=$S-$at
		wait_for "${WAIT_SEEN:-q quit}" >/dev/null
		for key in $k; do tmux send-keys -t "$S" "$key"; done
		S=$S0
	done
	tmux resize-window -t "$S-a" -x "$w2" -y "$h2"
	[ -z "${JUNK:-}" ] || junk "$S-a"
	# the two screens must come to match: each redraw takes what it takes
	j=0
	while :; do
		tmux capture-pane -p -t "$S-a" > "$T/rz-$n.a"
		tmux capture-pane -p -t "$S-b" > "$T/rz-$n.b"
		cmp -s "$T/rz-$n.a" "$T/rz-$n.b" && break
		[ $j -ge 300 ] && break
		sleep 0.1
		j=$((j + 1))
	done
	tmux kill-session -t "$S-a"; tmux kill-session -t "$S-b"
	cmp -s "$T/rz-$n.a" "$T/rz-$n.b" && return 0
	diff "$T/rz-$n.a" "$T/rz-$n.b" | sed 's/^/# /' >&3
	return 1
}
check "replay --paused at 130x40 resized to 100x30 equals a fresh start at 100x30" \
    same_after_resize paused 130 40 100 30 "" replay --paused "$DEMO"
check "a height-only shrink, 100x40 to 100x30, equals a fresh start" \
    same_after_resize tall 100 40 100 30 "" replay --paused "$DEMO"
check "widening, 80x24 to 160x50, equals a fresh start" \
    same_after_resize wide 80 24 160 50 "" replay --paused "$DEMO"
# junk SESSION: text written to the pane's terminal behind curses' back, then Ctrl-L
junk() {
	printf '\033[HJUNK JUNK JUNK\033[12;30HJUNK\n' > "$(tmux display -p -t "$1" '#{pane_tty}')"
	wait_until sh -c "tmux capture-pane -p -t '$1' | grep -q 'JUNK JUNK'" || echo "# junk did not show" >&3
	tmux send-keys -t "$1" C-l
}
JUNK=1 check "Ctrl-L redraws everything: junk written behind curses' back is gone" \
    same_after_resize ctrl-l 100 30 100 30 "" replay --paused "$DEMO"
JUNK=1 WAIT_SEEN="Enter: review" check "Ctrl-L in the calibration wizard redraws everything" \
    same_after_resize wizard-l 100 30 100 30 "" calibrate --source virtual --step ranges
WAIT_SEEN="Enter: review" check "the calibration wizard (ranges) at 130x40 resized to 100x30 equals a fresh start" \
    same_after_resize wizard 130 40 100 30 "" calibrate --source virtual --step ranges
WAIT_SEEN="q quit" check "the wizard inside virtual's K at 130x40 resized to 100x30 equals a fresh start" \
    same_after_resize inline 130 40 100 30 "K" virtual

# --- signals and terminal restoration ------------------------------------------------
pid=$(cat "$T/pid")
kill -TERM "$pid"
check "SIGTERM: the program exits" exited
check "SIGTERM: exit status 0 after a clean stop" [ "$(cat "$T/rc")" = 0 ]
check "SIGTERM: the terminal is restored" [ "$(tmux display -p -t "$S" '#{alternate_on}')" = 0 ]
check "--log takes the diagnostics" grep -q 'stopped by signal 15' "$T/log"
for sig in INT HUP; do
	start C.UTF-8 demo >/dev/null
	kill -"$sig" "$(cat "$T/pid")"
	exited
	check "SIG$sig: exits with the terminal restored" sh -c \
	    "[ -s '$T/rc' ] && [ \"\$(tmux display -p -t '$S' '#{alternate_on}')\" = 0 ]"
done
start C.UTF-8 demo >/dev/null
keys q
exited
check "q quits with status 0" sh -c "[ \"\$(cat '$T/rc')\" = 0 ]"

# A terminal type with no terminfo entry: a clear message, exit 1, nothing half set up.
rm -f "$T/rc"
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -x 80 -y 24 \
    "env TERM=no-such-terminal-type '$G' demo 2>'$T/noterm.err'; echo \$? > $T/rc; sleep 60"
exited
check "TERM with no terminfo entry: exit 1" [ "$(cat "$T/rc")" = 1 ]
check "TERM with no terminfo entry: the message names it" grep -q 'TERM=no-such-terminal-type' "$T/noterm.err"

# Suspend and resume need job control: an interactive shell, Ctrl-Z and fg, as a person
# would (a stop signal to an orphaned process group is discarded by the kernel).
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -x 80 -y 24 "env -i PATH=/usr/bin:/bin HOME=$T TERM=xterm-256color LANG=C.UTF-8 GLOVEPUP_DATADIR=$DATA PS1='gp-shell\$ ' bash --norc --noprofile -i"
wait_for "gp-shell" >/dev/null
tmux send-keys -t "$S" "'$G' demo" Enter
wait_for "q quit" >/dev/null
bpid=$(tmux display -p -t "$S" '#{pane_pid}')
gpid=$(ps -o pid= --ppid "$bpid" | tr -d ' ' | head -n 1)
tmux send-keys -t "$S" C-z
check "Ctrl-Z (SIGTSTP): the program is stopped" wait_until sh -c "grep -q '^State:.*T' /proc/$gpid/status"
check "Ctrl-Z (SIGTSTP): the terminal is restored (alternate screen off)" \
    wait_until sh -c "[ \"\$(tmux display -p -t '$S' '#{alternate_on}')\" = 0 ]"
tmux send-keys -t "$S" "fg" Enter
check "fg (SIGCONT): the program resumes and redraws" wait_for "MOTION"
check "fg (SIGCONT): the alternate screen is back" \
    wait_until sh -c "[ \"\$(tmux display -p -t '$S' '#{alternate_on}')\" = 1 ]"
check "fg (SIGCONT): still running" sh -c "grep -q '^State:.*[RS]' /proc/$gpid/status"
tmux send-keys -t "$S" q
check "q after resuming: the program exits" wait_until sh -c "[ ! -d /proc/$gpid ] || grep -q '^State:.*Z' /proc/$gpid/status"

# --- help in the other views ----------------------------------------------------------
check "virtual starts" start C.UTF-8 virtual
keys ?
check "virtual ?: its keys: Tab cycling to both hands, z, K, the mouse" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | grep -q 'Tab .*cycle left, right, both' &&
    tmux capture-pane -p -t '$S' | grep -q ' z  *reset character' && tmux capture-pane -p -t '$S' | grep -q ' K  *redo the calibration' &&
    tmux capture-pane -p -t '$S' | grep -q 'mouse drag'"
keys q
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -x 80 -y 24 "env LANG=C.UTF-8 XDG_CONFIG_HOME='$T/help-xdg' TERM=xterm-256color '$G' calibrate --source virtual; sleep 60"
wait_for "Enter: start" >/dev/null
check "the calibration wizard names ?" sh -c "tmux capture-pane -p -t '$S' | grep -q '?: help'"
keys ?
check "the wizard's ? lists its keys and the virtual glove's" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | grep -q \"The wizard's keys\" && tmux capture-pane -p -t '$S' | grep -q 'f bends'"
keys Escape
check "Esc closes the wizard's help" wait_for "Enter: start"
tmux kill-session -t "$S" 2>/dev/null

# --- ASCII fallback ------------------------------------------------------------------
check "LANG=C: the demo starts" start C demo
# the figure drawn: its ground line in ASCII
wait_until sh -c "tmux capture-pane -p -t '$S' | cut -c1-36 | grep -q '^ *O *\$'"
cap > "$T/ascii.txt"
check "LANG=C: no braille (no UTF-8 bytes at all)" sh -c "! LC_ALL=C grep -q \"\$(printf '\342')\" '$T/ascii.txt'"
check "LANG=C: the figure is drawn in ASCII lines" grep -q '[|/\\]' "$T/ascii.txt"
check "LANG=C at 80x24: the head is an O, not a tangle of slashes" sh -c \
    "cut -c1-36 '$T/ascii.txt' | grep -q '^ *O *\$'"
check "--ascii forces ASCII in a UTF-8 locale" start C.UTF-8 demo --ascii
wait_until sh -c "tmux capture-pane -p -t '$S' | cut -c1-36 | grep -q '^ *O *\$'"
check "--ascii: no braille" sh -c "! tmux capture-pane -p -t '$S' | LC_ALL=C grep -q \"\$(printf '\342[\240-\243]')\""

# --- a terminal without an alternate screen (vt100): the last frame is wiped at exit ----
rm -f "$T/rc"
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -x 80 -y 24 \
    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=vt100 '$G' replay --no-clock --frames 30 '$DEMO'; echo \$? > $T/rc; echo DONE; sleep 60"
exited
check "TERM=vt100: the replay ends with exit 0" sh -c "[ \"\$(cat '$T/rc')\" = 0 ]"
wait_for DONE >/dev/null
check "TERM=vt100: no last frame left on the screen" sh -c \
    "! tmux capture-pane -p -t '$S' | grep -q 'q quit\\|MOTION\\|demo.trace'"

# --- live without a glove plays the demo, and K says so -----------------------------------
if "$G" devices 2>/dev/null | grep -q '^no P5 glove found'; then
	check "live without a glove: the demo starts" start C.UTF-8 live
	keys K
	check "live without a glove: K says there is no glove to calibrate, not 'not a replay'" \
	    wait_for "K: no P5 glove to calibrate"
	keys q
else
	echo "ok - live without a glove: K # SKIP a P5 glove is plugged in"
fi

# --- a replay pauses on the right frame ----------------------------------------------
"$G" replay --headless "$DEMO" > "$T/headless.jsonl"
check "replay --paused starts on frame 0" start C.UTF-8 replay --paused "$DEMO"
check "replay --paused: paused" wait_for "frame 0 .*paused"
cap > "$T/frame0.txt"
check "frame 0: the rest state, one consistent whole (no active leg, the rest waist point, a reason)" sh -c \
    "grep -q 'MODE position  active leg -' '$T/frame0.txt' && grep -q 'y +0.70' '$T/frame0.txt' &&
    grep -q 'at rest: the first step reads the gloves' '$T/frame0.txt'"
keys Space
# played a second or more, however long that takes ("t 1.23/48.8 s" while playing)
wait_until sh -c "[ \"\$(tmux capture-pane -p -t '$S' | sed -n 's/.* t \([0-9][0-9]*\)\.[0-9]*\/.*/\1/p' | tail -n 1)\" -ge 1 ]"
keys Space
wait_for paused
cap > "$T/paused.txt"
n=$(sed -n 's/.*frame \([0-9][0-9]*\).*/\1/p' "$T/paused.txt" | tail -n 1)
shown=$(sed -n 's/.*MODE \([a-z]*\).*/\1/p' "$T/paused.txt")
want=$(sed -n "${n}p" "$T/headless.jsonl" | sed 's/.*"control":"\([a-z]*\)".*/\1/')
t_shown=$(sed -n 's/.*frame [0-9]* *t \([0-9.]*\)\/.*/\1/p' "$T/paused.txt")
t_want=$(sed -n "${n}p" "$T/headless.jsonl" | sed 's/^{"t":\([0-9.]*\),.*/\1/')
check "paused on frame $n: the time shown ($t_shown) is headless frame $n's ($t_want)" \
    awk "BEGIN { exit !($n > 0 && ($t_shown - $t_want) < 1e-3 && ($t_want - $t_shown) < 1e-3) }"
check "paused on frame $n: the mode shown ($shown) is headless frame $n's ($want)" \
    [ -n "$want" ] && [ "$shown" = "$want" ]
for i in 1 2 3 4 5; do keys .; done
check "five steps later: frame $((n + 5))" wait_for "frame $((n + 5)) "

# --- replay navigation: seeking shows what playing there shows ---------------------------
panels() { cap | sed '$d'; }  # the screen without the status line
# a trace with samples at t = 0: the glove panels show them at frame 0
start C.UTF-8 replay --paused "$top/traces/motion-walk.trace"
wait_for "frame 0 .*paused" >/dev/null
cap > "$T/frame0-walk.txt"
check "frame 0: the mode panel never says 'glove absent' beside the glove panels' 'tracked'" sh -c \
    "grep -q 'tracked .*tracked' '$T/frame0-walk.txt' && ! grep -q 'absent' '$T/frame0-walk.txt'"
start C.UTF-8 replay --paused "$DEMO"
wait_for "frame 0 .*paused" >/dev/null
steps 90
wait_for "frame 90 " >/dev/null
panels > "$T/played90.txt"
keys g 1 . 5 Enter
check "g 1.5 Enter: frame 90 (t 1.500)" wait_for "frame 90  t 1.500/"
keys Right
check "Right: one second on (frame 150)" wait_for "frame 150  t 2.500/"
keys NPage
check "PgDn: ten seconds on (frame 750)" wait_for "frame 750  t 12.500/"
keys PPage
check "PgUp: ten seconds back (frame 150)" wait_for "frame 150  t 2.500/"
keys Left
check "Left: one second back (frame 90)" wait_for "frame 90  t 1.500/"
panels > "$T/sought90.txt"
check "frame 90 reached by seeking back is the frame 90 played to, panel for panel" \
    cmp -s "$T/played90.txt" "$T/sought90.txt"
keys ,
check ", steps back one frame (89)" wait_for "frame 89  t 1.483/"
keys .
wait_for "frame 90 " >/dev/null
panels > "$T/stepped90.txt"
check "and . on again: frame 90 as played" cmp -s "$T/played90.txt" "$T/stepped90.txt"
keys g 0 : 3 0 Enter
check "g 0:30: minutes and seconds (frame 1800)" wait_for "frame 1800  t 30.000/"
keys g 1 : 7 Enter
check "g refuses a time that is not one, and stays" wait_for "not a time: '1:7'.*frame 1800 "
keys g 9 9 9 Enter
check "g past the end goes to the end" wait_for "t 48.8[0-9]*/48.8 s  x1  end"
keys Space
check "Space at the end plays again from the start" wait_for "t 0\.[0-9]*/48.8 s  x1  playing"
keys ?
check "? lists the seek keys" wait_for "Left Right.*1 s"
cap > "$T/help-replay.txt"
check "? lists PgUp PgDn, g and ," sh -c "grep -q 'PgUp PgDn' '$T/help-replay.txt' && \
    grep -q '^ g  ' '$T/help-replay.txt' && grep -q '^ , \\.  ' '$T/help-replay.txt'"
keys q

# --- the motion panel: the commit point's countdown, a graceful stop, the turn ----------
start C.UTF-8 replay --paused "$top/traces/cancel-commit-step.trace"
wait_for "frame 0 .*paused" >/dev/null
steps 60
check "cancel_mode = commit: the panel counts down to the step's commit point" \
    wait_for "MOTION step_right forward  until commit"
check "the countdown is the rest of the window (0.57 s in, 0.17 s played)" \
    wait_for "clip \\[.*0.17/1.2.* 0.40 s"
start C.UTF-8 replay --paused "$top/traces/walk-stop.trace"
wait_for "frame 0 .*paused" >/dev/null
steps 214
check "a walk headed for its foot plant says it is stopping" wait_for "MOTION walk .*stopping"
start C.UTF-8 replay --paused "$top/traces/walk-turn.trace"
wait_for "frame 0 .*paused" >/dev/null
steps 300
check "steering: the panel shows the turn rate" wait_for "MOTION walk .*turn R 2[0-9] deg/s"
check "steering: and the heading headless replay gives at frame 300" wait_for "hdg *+$(
    "$G" replay --headless --heading "$top/traces/walk-turn.trace" |
    sed -n '300s/.*"heading":\([-0-9.]*\).*/\1/p' | awk '{ printf "%.0f", $1 }')"

# --- one truth: what the TUI drew, frame by frame, against replay --headless ----------
rm -f "$T/dump.txt"
start C.UTF-8 replay --no-clock --dump-state "$T/dump.txt" "$DEMO" >/dev/null
exited
check "--no-clock replay runs to the end and exits 0" [ "$(cat "$T/rc" 2>/dev/null)" = 0 ]
sed 's/.*"control":"\([^"]*\)","L":"\([^"]*\)","R":"\([^"]*\)","active_leg":"\([^"]*\)","motion":"\([^"]*\)","playback":"\([^"]*\)".*/\1 \2 \3 \4 \5 \6/' \
    "$T/headless.jsonl" > "$T/h.txt"
cut -d' ' -f3- "$T/dump.txt" > "$T/d.txt"
check "one truth: the TUI and headless replay agree on every frame ($(wc -l < "$T/h.txt") frames)" \
    cmp "$T/h.txt" "$T/d.txt"
check "one truth: the frame times agree" sh -c "cut -d' ' -f2 '$T/dump.txt' | awk '{printf \"%g\\n\", \$1}' > '$T/dt' &&
    sed 's/^{\"t\":\([0-9.]*\),.*/\1/' '$T/headless.jsonl' | awk '{printf \"%g\\n\", \$1}' > '$T/ht' && cmp '$T/dt' '$T/ht'"

# --- over SSH: at most one write(2) to the terminal per frame, none when nothing changed --
# strace counts the write calls to fd 1 (the pane's terminal); the program's log says how
# many frames it painted.  Set-up and teardown are one write each.
if ! command -v strace >/dev/null 2>&1; then
	echo "ok - one write per frame # SKIP strace is not installed"
	exit 0
fi
awk 'BEGIN { print "glovepup-trace 1"
	for (k = 1; k <= 600; k++) { t = k / 60
		printf "%.4f L 0.000 0.050 %.4f 0 0 0 0 0 0 0 0\n", t, -0.65 + (t < 0.85 ? 0.17 * t / 0.85 : 0.17)
		printf "%.4f R 0.000 0.050 %.4f 0 0 0 0 0 0 0 0\n", t, -0.65 + (t < 0.85 ? 0.17 * t / 0.85 : 0.17) } }' \
    > "$T/walk.trace"
writes_case() { # name, then glovepup arguments; leaves "writes painted" in $T/NAME.n
	n=$1; shift
	rm -f "$T/rc" "$T/$n.st" "$T/$n.log"
	tmux kill-session -t "$S" 2>/dev/null
	tmux new-session -d -s "$S" -x 80 -y 24 \
	    "env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=xterm-256color strace -f -e trace=write -o '$T/$n.st' '$G' $* --no-clock --frames 120 --log '$T/$n.log'; echo \$? > $T/rc; sleep 60"
	exited
	w=$(grep -c 'write(1,' "$T/$n.st" 2>/dev/null)
	p=$(sed -n 's/.*painted \([0-9]*\).*/\1/p' "$T/$n.log" 2>/dev/null)
	echo "${w:-x} ${p:-x}" > "$T/$n.n"
}
writes_case moving replay "'$T/walk.trace'"
read w p < "$T/moving.n"
check "a moving figure: $p frames painted" [ "$p" != x ] && [ "$p" -ge 60 ]
check "a moving figure: at most one write per painted frame ($w writes, $p frames + set-up and exit)" \
    [ "$w" != x ] && [ "$w" -le $((p + 2)) ]
writes_case still virtual
read w p < "$T/still.n"
# untouched, only the rate readout changes: at t = 1 s and 2 s of the 2 s run
check "a still screen: 120 frames, $p painted (the first, and the rate each second)" \
    [ "$p" != x ] && [ "$p" -le 3 ]
check "a still screen: nothing sent for unchanged frames ($w writes for $p painted + 2)" \
    [ "$w" != x ] && [ "$w" -le $((p + 2)) ]
