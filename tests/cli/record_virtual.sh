#!/bin/sh
# SPDX-License-Identifier: MIT
# record_virtual.sh - `glovepup record --source virtual`: the virtual glove played in the
# terminal UI (through tmux, as a person would) and every sample written as a trace that
# the replayer accepts; a clean stop on q and on SIGTERM; a write failure (a file size
# limit standing in for a full disk) stops with a clear error and leaves the file valid.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/record_virtual
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
S=gp-recv-$$
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}

"$G" record --source virtual -o "$T/notty.trace" </dev/null >"$T/notty.out" 2>&1
check "record --source virtual without a terminal: exit 2" [ $? -eq 2 ]
check "without a terminal: says why" grep -q 'terminal' "$T/notty.out"
check "without a terminal: no file left behind" [ ! -e "$T/notty.trace" ]
"$G" record --source virtual -o - >/dev/null 2>&1
check "record --source virtual -o -: bad usage (exit 2)" [ $? -eq 2 ]

if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - record the virtual glove through tmux # SKIP tmux is not installed"
	exit 0
fi
. "$(dirname "$0")/tmux.inc"
# Every wait below is for an event (the status file, a count of samples, a sample in the
# trace, which record flushes line by line), polled with a deadline of 30 s at least that
# only a failure reaches: a loaded machine makes this slower, never red.
exited() {
	i=0
	while [ $i -lt 300 ] && [ ! -s "$T/rc" ]; do sleep 0.1; i=$((i + 1)); done
	[ -s "$T/rc" ]
}
# until_in FILE AWK-PROGRAM: until awk, run over the take (FILE.part while it records,
# then FILE), exits 0
until_in() {
	i=0
	while [ $i -lt 300 ]; do
		for f in "$1.part" "$1"; do
			[ -f "$f" ] && awk "$2" "$f" 2>/dev/null && return 0
		done
		sleep 0.1
		i=$((i + 1))
	done
	echo "# not seen in $1 within the deadline: $2" >&3
	return 1
}
# start PREFIX ARGS...: PREFIX runs in the pane's shell before glovepup (a ulimit, or :)
start() {
	pre=$1; shift
	rm -f "$T/rc" "$T/pid" "$T/err"
	tmux kill-session -t "$S" 2>/dev/null
	tmux new-session -d -s "$S" -x 80 -y 24 \
	    "env LANG=C.UTF-8 TERM=xterm-256color sh -c '$pre; echo \$\$ > $T/pid; exec \"$G\" $*' 2>$T/err; echo \$? > $T/rc; sleep 60"
	wait_for "q quit"
}

# --- play, quit, replay what was recorded ------------------------------------------------
check "record --source virtual shows the virtual glove's screen" \
    start : record --source virtual -o "$T/v.trace"
check "the status line says it is recording" wait_for "recording"
# the right hand, 15 cm forward, the index finger bent: keys taken in order, so one go
tmux send-keys -t "$S" Tab Up Up Up 2
check "the keys reach the trace: the right hand 15 cm forward, index bent" \
    until_in "$T/v.trace" '$2 == "R" && $5 > -0.51 && $5 < -0.49 && $10 > 0.99 { f = 1 } END { exit !f }'
# 200 samples or more before q (at 60 Hz a hand, about 1.7 s)
until_in "$T/v.trace" '/^[0-9]/ { n++ } END { exit !(n >= 200) }'
tmux send-keys -t "$S" q
check "q stops the recording: exit 0" sh -c 'i=0; while [ $i -lt 300 ] && [ ! -s "$1" ]; do sleep 0.1; i=$((i + 1)); done; [ "$(cat "$1")" = 0 ]' - "$T/rc"
check "the recording says how many samples" grep -q 'samples' "$T/err"
check "the file is a trace from the virtual source" sh -c \
    "head -n 1 '$T/v.trace' | grep -q '^glovepup-trace 1' && grep -q '@meta source=virtual' '$T/v.trace'"
check "glovepup test accepts it" "$G" test "$T/v.trace"
"$G" replay --headless "$T/v.trace" > "$T/v.jsonl" 2>"$T/v.herr"
check "replay --headless accepts it" [ $? -eq 0 ] && [ -s "$T/v.jsonl" ]
last_r=$(awk '$2 == "R" { z = $5; b = $10 } END { print z, b }' "$T/v.trace")
check "the keys are in it: the right hand 15 cm forward, index bent ($last_r)" \
    awk -v z="${last_r% *}" -v b="${last_r#* }" 'BEGIN { exit !(z > -0.51 && z < -0.49 && b > 0.99) }'
n=$(grep -c '^[0-9]' "$T/v.trace")
check "both hands sampled while it ran ($n samples, 200 waited for before q)" sh -c \
    '[ "$1" -ge 200 ] && [ "$(grep -c "^[0-9.]* L " "$2")" -gt 0 ] && [ "$(grep -c "^[0-9.]* R " "$2")" -gt 0 ]' \
    - "$n" "$T/v.trace"

# --- SIGTERM: a clean stop, a valid file -------------------------------------------------
start : record --source virtual -o "$T/term.trace" >/dev/null
# a few samples in the file first
until_in "$T/term.trace" '/^[0-9]/ { n++ } END { exit !(n >= 10) }'
kill -TERM "$(cat "$T/pid")"
check "SIGTERM: exit 0" sh -c 'i=0; while [ $i -lt 300 ] && [ ! -s "$1" ]; do sleep 0.1; i=$((i + 1)); done; [ "$(cat "$1")" = 0 ]' - "$T/rc"
check "SIGTERM: the terminal is restored" [ "$(tmux display -p -t "$S" '#{alternate_on}')" = 0 ]
check "SIGTERM: the file is a valid trace" "$G" test "$T/term.trace"

# --- a write failure mid-recording (the file size limit, as a full disk would) ----------
start "ulimit -f 8" record --source virtual -o "$T/full.trace" >/dev/null
check "a failed write stops the session by itself" exited
check "a failed write: exit 1" [ "$(cat "$T/rc")" = 1 ]
check "a failed write: the error names the file and the cause" grep -q "full.trace: File too large" "$T/err"
check "a failed write: the terminal is restored" [ "$(tmux display -p -t "$S" '#{alternate_on}')" = 0 ]
check "a failed write: the file holds only whole lines and is a valid trace" sh -c \
    "[ \"\$(tail -c 1 '$T/full.trace' | od -An -c | tr -d ' ')\" = '\\n' ] && '$G' test '$T/full.trace'"
