#!/bin/sh
# SPDX-License-Identifier: MIT
# virtual_keys.sh - the virtual glove reaches the features a real glove does, driven
# through tmux as a person would: the thrust key fires the default punch (arm mode) and
# kick (leg mode) gesture rows, and the orientation keys turn a glove (its panel shows the
# angles), here with ik.wrist = follow in use.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/virtual_keys
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
S=gp-vk-$$
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}

if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - virtual glove keys # SKIP tmux is not installed"
	exit 0
fi
. "$(dirname "$0")/tmux.inc"
# generous: a loaded machine may take seconds to show a frame
WAIT_TENTHS=300
keys() { tmux send-keys -t "$S" "$@"; }

# start [glovepup.conf text]: the virtual view with a configuration of its own
start() {
	printf '%s\n' "$1" > "$T/glovepup.conf"
	tmux kill-session -t "$S" 2>/dev/null
	tmux new-session -d -s "$S" -x 80 -y 24 \
	    "env LANG=C.UTF-8 TERM=xterm-256color '$G' virtual -c '$T/glovepup.conf'; sleep 60"
	wait_for "q quit"
}

check "virtual starts" start ""
keys Tab 2
check "Tab 2: the right hand's index bends into arm mode" wait_for "R arm"
keys f
check "f in arm mode: the thrust punches with the right arm (default gesture row)" \
    wait_for "MOTION punch_right"
check "the mode panel gives the row's reason" \
    sh -c "tmux capture-pane -p -t '$S' | grep -q 'right_hand forward [0-9.]* > 1.50'"

check "virtual starts again" start ""
keys f
check "f in leg mode: the thrust kicks with the left leg" wait_for "MOTION kick_left"

check "virtual with ik.wrist = follow" start "[ik]
wrist = follow"
keys y
check "y turns the selected glove's yaw by 15 degrees" wait_for "ypr   +15    +0    +0"
keys P P
check "P P turn its pitch by -30 degrees" wait_for "ypr   +15   -30    +0"
keys 0
check "0 centres the orientation too" wait_for "ypr    +0    +0    +0 ypr"
keys q
tmux kill-session -t "$S" 2>/dev/null
exit 0
