#!/bin/sh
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
exited() {
	i=0
	while [ $i -lt 80 ] && [ ! -s "$T/rc" ]; do sleep 0.1; i=$((i + 1)); done
	[ -s "$T/rc" ]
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
tmux send-keys -t "$S" Tab; sleep 0.2          # the right hand
tmux send-keys -t "$S" Up Up Up; sleep 0.8     # 15 cm forward
tmux send-keys -t "$S" 2; sleep 1.0            # bend the index finger (2 s in all: at
                                               # 60 Hz a hand, 240 samples or more)
tmux send-keys -t "$S" q
check "q stops the recording: exit 0" sh -c "sleep 0.1; [ -s '$T/rc' ] || sleep 2; [ \"\$(cat '$T/rc')\" = 0 ]"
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
check "both hands sampled at 60 Hz while it ran ($n samples)" [ "$n" -ge 200 ]

# --- SIGTERM: a clean stop, a valid file -------------------------------------------------
start : record --source virtual -o "$T/term.trace" >/dev/null
sleep 0.5
kill -TERM "$(cat "$T/pid")"
check "SIGTERM: exit 0" sh -c "i=0; while [ \$i -lt 30 ] && [ ! -s '$T/rc' ]; do sleep 0.1; i=\$((i+1)); done; [ \"\$(cat '$T/rc')\" = 0 ]"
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
