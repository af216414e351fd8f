#!/bin/sh
# SPDX-License-Identifier: MIT
# calibrate.sh - `glovepup calibrate`: headless calibration of synthetic sweeps (noise,
# lost samples, outliers) within 1 cm of the intended boxes, the step windows (@meta,
# options, defaults), a refused degenerate finger range, saving into a commented file
# (comments kept, .bak), --show, and the wizard driven through tmux on a trace source.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/calibrate
mkdir -p "$T"
GEN=$top/tests/cli/calib_sweep.awk
S=gp-calib-$$
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
# boxes FILE: every workspace corner within 1 cm of the generator's intended boxes
boxes() {
	awk -F'=' '
	function near(v, w) { return v - w < 0.01 && w - v < 0.01 }
	{ sub(/#.*/, "", $2); gsub(/^[ \t]+|[ \t]+$/, "", $1); k[$1] = $2 }
	END {
		want["workspace.left.min"] = "-0.40 -0.10 -0.20"
		want["workspace.left.max"] = "-0.05 0.25 0.15"
		want["workspace.right.min"] = "0.05 -0.10 -0.20"
		want["workspace.right.max"] = "0.40 0.25 0.15"
		for (key in want) {
			if (!(key in k)) exit 1
			n = split(k[key], v, " "); split(want[key], w, " ")
			if (n != 3) exit 1
			for (i = 1; i <= 3; i++) if (!near(v[i], w[i])) exit 1
		}
	}' "$1"
}

awk -v meta=1 -f "$GEN" >"$T/meta.trace"
awk -f "$GEN" >"$T/plain.trace"
awk -v meta=1 -v flat=1 -f "$GEN" >"$T/flat.trace"

# --- headless ---------------------------------------------------------------------------
"$G" calibrate --headless --trace "$T/meta.trace" >"$T/meta.out" 2>"$T/meta.err"
check "headless with @meta windows exits 0" [ $? -eq 0 ]
check "headless with @meta windows: boxes within 1 cm despite noise and outliers" boxes "$T/meta.out"
check "headless prints finger ranges" grep -q '^fingers.right.max = ' "$T/meta.out"
"$G" calibrate --headless --trace "$T/plain.trace" >"$T/plain.out" 2>&1
check "headless with the default windows (3 s, 10 s, 6 s back to back): boxes within 1 cm" boxes "$T/plain.out"
"$G" calibrate --headless --trace "$T/plain.trace" --rest 0..2.5 --sweep 3.5..12.5 \
    --fingers 13.5..18.5 >"$T/opt.out" 2>&1
check "headless with --rest/--sweep/--fingers: boxes within 1 cm" boxes "$T/opt.out"
"$G" calibrate --headless --trace "$T/plain.trace" --sweep 0..3 >"$T/still.out" 2>"$T/still.err"
check "a sweep window over the rest gives a too-small warning, exit 0" sh -c \
    "[ $? -eq 0 ] && grep -q 'workspace too small' '$T/still.err'"
check "the finger-range check counts bends: no bend_on warning for a real fist" \
    sh -c "! grep -q 'never reaches bend_on' '$T/meta.err'"
"$G" calibrate --headless --trace "$T/flat.trace" >"$T/flat.out" 2>"$T/flat.err"
check "a degenerate finger range is refused with exit 1" [ $? -eq 1 ]
check "the refusal names the glove and finger" grep -q 'left thumb finger' "$T/flat.err"
"$G" calibrate --headless --trace "$T/plain.trace" --sweep 5..2 >/dev/null 2>"$T/bad.err"
check "a backwards window is bad usage (exit 2)" [ $? -eq 2 ]
check "  ...naming the option" grep -q -- '--sweep' "$T/bad.err"
"$G" calibrate --headless >/dev/null 2>&1
check "--headless without --trace is bad usage" [ $? -eq 2 ]
check "calibrate --help exits 0" sh -c "'$G' calibrate --help | grep -q 'usage: glovepup calibrate'"

# --- saving into a file with comments ---------------------------------------------------
cat >"$T/my.conf" <<'CONF'
# my glovepup settings: keep this comment
[fingers]
bend_on = 0.6   ; and this inline one

[workspace.left]
# old calibration below
min = -1 -1 -1
max = 1 1 1
CONF
cp "$T/my.conf" "$T/orig.conf"
"$G" calibrate --headless --trace "$T/meta.trace" -o "$T/my.conf" >/dev/null 2>&1
check "headless -o FILE exits 0" [ $? -eq 0 ]
check "the saved file keeps its comments" sh -c "grep -q 'keep this comment' '$T/my.conf' && \
    grep -q 'and this inline one' '$T/my.conf' && grep -q 'old calibration below' '$T/my.conf'"
check "the previous file is kept as .bak" cmp -s "$T/orig.conf" "$T/my.conf.bak"
"$G" calibrate --show --config "$T/my.conf" >"$T/show.out" 2>&1
check "--show reads the saved file back (exit 0)" [ $? -eq 0 ]
check "the saved boxes round-trip within 1 cm" boxes "$T/show.out"
n=$(grep -n '^min = ' "$T/my.conf" | head -n 1 | cut -d: -f1)
check "--show names the file and line of a saved key" \
    grep -q "^workspace.left.min .*# $T/my.conf, line $n\$" "$T/show.out"
check "--show marks keys not in the file as built-in defaults" \
    grep -q '^range.waist.max .*= -*0.45 1.25 0.45 .*# built-in default' "$T/show.out"
check "--show names the backup" grep -q "previous calibration: $T/my.conf.bak" "$T/show.out"
"$G" calibrate --show --json --config "$T/my.conf" >"$T/show.json" 2>&1
check "--show --json: one object naming the file and its backup" sh -c \
    "head -n 1 '$T/show.json' | grep -q '^{\"file\":\"$T/my.conf\",\"backup\":\"$T/my.conf.bak\",\"saves_into\":\"$T/my.conf\",\"keys\":\\[' &&
    tail -n 1 '$T/show.json' | grep -q '}\\]}\$'"
v=$(sed -n 's/^workspace.left.min *= \([-0-9. ]*[0-9]\) .*/\1/p' "$T/show.out")
check "--show --json: each key as --show gives it, with its file and line" \
    grep -q "{\"key\":\"workspace.left.min\",\"value\":\"$v\",\"file\":\"$T/my.conf\",\"line\":$n}" "$T/show.json"
check "--show --json: a key not in the file has no file and line" \
    grep -q '{"key":"range.waist.max","value":"0.45 1.25 0.45","file":null,"line":null}' "$T/show.json"
check "--show --json: as many keys as --show" sh -c \
    "[ \$(grep -c '\"key\":' '$T/show.json') -eq \$(grep -c '^[a-z_.]* *= ' '$T/show.out') ]"
check "--json without --show is bad usage (exit 2)" sh -c "'$G' calibrate --json 2>/dev/null; [ \$? -eq 2 ]"
XDG_CONFIG_HOME=$T/xdg "$G" calibrate --show >"$T/show0.out" 2>&1
check "--show without a file: built-in defaults and where calibrate saves" sh -c \
    "grep -q 'built-in defaults' '$T/show0.out' && grep -q '$T/xdg/glovepup/glovepup.conf' '$T/show0.out'"
printf '[calibrate]\nsweep_time = 0\n' >"$T/badtime.conf"
"$G" calibrate --show --config "$T/badtime.conf" >/dev/null 2>"$T/badtime.err"
check "calibrate.sweep_time = 0 is refused naming the key (exit 2)" sh -c \
    "[ $? -eq 2 ] && grep -q 'calibrate.sweep_time' '$T/badtime.err'"

# --- the wizard through tmux -----------------------------------------------------------
if ! command -v tmux >/dev/null 2>&1; then
	echo "ok - the wizard through tmux # SKIP tmux is not installed"
	exit 0
fi
. "$(dirname "$0")/tmux.inc"
WAIT_DUMP=$T/screen.txt
# (calibration steps take their time: wait_for's deadline, 30 s, is for each)
awk -v cont=1 -f "$GEN" >"$T/cont.trace"
cp "$T/orig.conf" "$T/wiz.conf"
tmux new-session -d -s "$S" -x 100 -y 32 "'$G' calibrate --source 'trace:$T/cont.trace' \
    --config '$T/wiz.conf' --countdown 0.2 --rest-time 0.5 --sweep-time 2 --fingers-time 2 \
    --record '$T/wiz.trace' 2>'$T/wiz.err'; echo rc=\$? >>'$T/wiz.err'; sleep 60"
check "wizard: the rest step shows its instructions before any countdown" wait_for 'Rest: hold both hands'
check "wizard: ... and waits for Enter" sh -c "tmux capture-pane -p -t '$S' | grep -q 'Enter: start'"
tmux send-keys -t "$S" Enter
check "wizard: rest recorded" wait_for 'rest recorded'
tmux send-keys -t "$S" Enter
check "wizard: on to the sweep" wait_for 'Sweep: move each hand'
tmux send-keys -t "$S" b
check "wizard: b goes back one step" wait_for 'Rest: hold both hands'
tmux send-keys -t "$S" Enter
check "wizard: the rest step again" wait_for 'rest recorded'
tmux send-keys -t "$S" Enter
wait_for 'Sweep: move' >/dev/null
tmux send-keys -t "$S" Enter
check "wizard: sweep recorded, boxes shown" wait_for 'left  box'
tmux send-keys -t "$S" Enter
wait_for 'Fingers: open' >/dev/null
tmux send-keys -t "$S" Enter
check "wizard: fingers recorded" wait_for 'left  fingers'
tmux send-keys -t "$S" Enter
check "wizard: the ranges step lists thresholds against the waist box" wait_for 'walk .*waist'
tmux send-keys -t "$S" p y +
check "wizard: + widens the chosen range" wait_for 'max +0.70 +1.62 +0.50'
tmux send-keys -t "$S" Enter
check "wizard: review lists the keys" wait_for 'workspace.right.max = '
tmux resize-window -t "$S" -x 100 -y 30
check "wizard: review at 100x30 shows every key it saves, the first and the last" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | grep -q '^workspace.left.min = ' &&
    tmux capture-pane -p -t '$S' | grep -q '^range.waist.max = '"
tmux resize-window -t "$S" -x 80 -y 24
check "wizard: review at 80x24 says how many keys there are and scrolls" wait_for 'keys 1-.* of 18 (all are saved)'
for i in 1 2 3 4 5 6 7 8 9; do tmux send-keys -t "$S" Down; done
check "wizard: Down scrolls to the last key" wait_for '^range.waist.max = '
tmux resize-window -t "$S" -x 100 -y 32
tmux send-keys -t "$S" s
check "wizard: saving ends it with exit 0" wait_until grep -q '^rc=0' "$T/wiz.err"
check "wizard: the configuration file has the boxes" grep -q '^max = 0.4' "$T/wiz.conf"
check "wizard: the range edit is saved" sh -c "grep -A2 'range.right_hand' '$T/wiz.conf' | grep -q '^max = 0.7 1.62 0.5'"
check "wizard: comments kept and .bak written" sh -c "grep -q 'keep this comment' '$T/wiz.conf' && \
    cmp -s '$T/orig.conf' '$T/wiz.conf.bak'"
"$G" calibrate --headless --trace "$T/wiz.trace" >"$T/wiz.head" 2>/dev/null
check "wizard --record: headless on the recording gives the saved boxes" sh -c "
    for k in workspace.left.min workspace.left.max workspace.right.min workspace.right.max; do
	a=\$(grep \"^\$k = \" '$T/wiz.head' | sed 's/.* = //')
	b=\$(GLOVEPUP_X=1 '$G' calibrate --show --config '$T/wiz.conf' | grep \"^\$k \" | sed 's/.*= *//; s/ *#.*//')
	[ \"\$a\" = \"\$b\" ] || exit 1
    done"
tmux kill-session -t "$S" 2>/dev/null

# A hand a tenth of a millimetre left of zero: no number on the wizard's screen shows as
# "-0.000" (printf keeps the sign of a negative that rounds to zero).
printf 'glovepup-trace 1\n0 L -0.00004 0.05 -0.00001 0 0 0 0 0 0 0 0\n0 R 0.00002 -0.00003 -0.65 0 0 0 0 0 0 0 0\n' \
    >"$T/tiny.trace"
tmux new-session -d -s "$S" -x 100 -y 30 "XDG_CONFIG_HOME='$T/xdg0' '$G' calibrate --source 'trace:$T/tiny.trace'; sleep 60"
wait_for 'left  +0.000' >/dev/null
check "wizard: a tiny negative shows as +0.000, never -0.000" sh -c \
    "tmux capture-pane -p -t '$S' | grep -q 'left  +0.000 +0.050 +0.000' &&
    ! tmux capture-pane -p -t '$S' | grep -q -- '-0\.0*[^0-9.]'"
tmux kill-session -t "$S" 2>/dev/null

# --- the wizard at 80x24, the documented minimum ----------------------------------------
tmux new-session -d -s "$S" -x 80 -y 24 "'$G' calibrate --source 'trace:$T/cont.trace' \
    --config '$T/w80.conf' --countdown 0.2 --rest-time 0.5 --sweep-time 2 --fingers-time 2 \
    2>'$T/w80.err'; echo rc=\$? >>'$T/w80.err'; sleep 60"
wait_for 'Enter: start' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'rest recorded' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'Sweep: move' >/dev/null
tmux send-keys -t "$S" Enter
check "80x24: the sweep is recorded" wait_for 'sweep recorded'
cap >"$T/w80.txt"
check "80x24: each hand's live line fits, with all five bends" sh -c \
    "[ \$(grep -c '^\(left \|right\) [-+][0-9.]* [-+][0-9.]* [-+][0-9.]* m box .* bend [0-9.]* [0-9.]* [0-9.]* [0-9.]* [0-9.]*\$' '$T/w80.txt') -eq 2 ]"
check "80x24: the rest point keeps its last digit" sh -c \
    "[ \$(grep -c '^\(left \|right\) box .*  rest [-+][0-9]\.[0-9][0-9][0-9] [-+][0-9]\.[0-9][0-9][0-9] [-+][0-9]\.[0-9][0-9][0-9]\$' '$T/w80.txt') -eq 2 ]"
check "80x24: no line is the tail of a wrapped one (numbers alone)" sh -c \
    "! grep -qx '[0-9. ]*[0-9][0-9. ]*' '$T/w80.txt'"
tmux resize-window -t "$S" -x 60 -y 20
check "60x20: the wizard says to make the terminal bigger" wait_for 'make the terminal bigger'
check "60x20: ... and names the size it needs" wait_for '60x20, the wizard needs 80x24'
tmux resize-window -t "$S" -x 80 -y 24
check "80x24 again: the wizard is back" wait_for 'Sweep: move each hand'
for k in Enter Enter; do tmux send-keys -t "$S" "$k"; done
wait_for 'Fingers: open' >/dev/null
wait_for 'fingers recorded' >/dev/null
tmux send-keys -t "$S" Enter
check "80x24: the ranges step lists every motion row, the last one too" wait_for '^  kick_left '
tmux send-keys -t "$S" Enter
wait_for 'Review:' >/dev/null
cap >"$T/w80r.txt"
tmux send-keys -t "$S" s
wait_until grep -q '^rc=' "$T/w80.err"
# each warning on screen, its wrapped lines joined, is one the wizard prints in full
awk '/^! and [0-9]* more/ { next } /^! / { if (w != "") print w; w = substr($0, 3); next }
    /^  [^ ]/ && w != "" { w = w " " substr($0, 3); next } { if (w != "") print w; w = "" }
    END { if (w != "") print w }' "$T/w80r.txt" >"$T/w80.shown"
sed -n 's/^glovepup calibrate: warning: //p' "$T/w80.err" >"$T/w80.all"
check "80x24: warnings wrap between words (each, joined again, is a whole warning)" sh -c \
    "[ -s '$T/w80.shown' ] && ! grep -v -x -F -f '$T/w80.all' '$T/w80.shown'"
tmux kill-session -t "$S" 2>/dev/null

# A sweep that never moves (a hand held still) is refused at the sweep step, not at Review.
tmux new-session -d -s "$S" -x 80 -y 24 "'$G' calibrate --source 'trace:$T/tiny.trace' \
    --config '$T/still.conf' --countdown 0.2 --rest-time 0.3 --sweep-time 0.5; sleep 60"
wait_for 'Enter: start' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'rest recorded' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'Sweep: move' >/dev/null
tmux send-keys -t "$S" Enter
check "a still sweep is refused at once, saying why" wait_for 'refused: workspace.left is degenerate'
check "... and asks for the sweep again" wait_for 'Refused: redo this step (r)'
tmux send-keys -t "$S" Enter
# (an absence: some time must pass, which no event marks)
check "... Enter does not go on to the fingers" sh -c "sleep 0.5; ! tmux capture-pane -p -t '$S' | grep -q 'Fingers: open'"
tmux kill-session -t "$S" 2>/dev/null

# --- the main TUI: clip percentage, K redoes one step in place -----------------------------
mkdir -p "$T/xdg/glovepup"
# (recording windows long enough for the key sequences below however slowly they go: each
# waits for the hand to arrive)
printf '# keep me\n[calibrate]\nfingers_time = 3\nsweep_time = 10\n' >"$T/xdg/glovepup/glovepup.conf"
tmux new-session -d -s "$S" -x 100 -y 30 "GLOVEPUP_DATADIR='$top/data' XDG_CONFIG_HOME='$T/xdg' \
    '$G' virtual 2>'$T/virt.err'; sleep 60"
wait_for 'virtual glove' >/dev/null
tmux send-keys -t "$S" Right Right Right Right Right Right Tab Tab
check "main TUI: the glove panel shows how often the hand clipped" wait_for '+- *[1-9][0-9]*%--+'
tmux send-keys -t "$S" K
check "main TUI: K opens the wizard at the sweep step" wait_for 'Sweep: move each hand'
tmux send-keys -t "$S" n
check "main TUI: n chooses the fingers step" wait_for 'Fingers: open both hands'
tmux send-keys -t "$S" Enter
wait_for 'Recording' >/dev/null
# f toggles every finger, which then bends at the virtual glove's own speed: each toggle
# waits until the bends have got there
for b in 1.00 0.00 1.00; do tmux send-keys -t "$S" f; wait_for "bend $b $b $b $b $b" >/dev/null; done
check "main TUI: the fingers step records with the virtual glove" wait_for 'left  fingers'
tmux send-keys -t "$S" Enter
wait_for 'fingers.left.max = ' >/dev/null
tmux send-keys -t "$S" s
check "main TUI: after saving the view is back and says so" wait_for 'saved 4 keys into'
check "main TUI: the finger keys are in the XDG file, its comment kept" sh -c \
    "XDG_CONFIG_HOME='$T/xdg' '$G' calibrate --show | grep -q '^fingers.left.max .*glovepup.conf, line' && \
    grep -q 'keep me' '$T/xdg/glovepup/glovepup.conf'"
# A sweep redone in place is in use at once: both hands (selected) sweep a 0.2 m cube
# whose corner is where they end, so they map to that corner, unclipped.
tmux send-keys -t "$S" K
wait_for 'Sweep: move each hand' >/dev/null
tmux send-keys -t "$S" Enter
wait_for 'Recording' >/dev/null
# the left hand's position on the wizard's live line, "+X +Y +Z"
left_at() { cap | sed -n 's/^left  \([-+][0-9.]*\) \([-+][0-9.]*\) \([-+][0-9.]*\) m .*/\1 \2 \3/p' | head -n 1; }
at=$(left_at)
for k in Left Up PPage Right Down NPage; do
	# four steps of 5 cm on the key's axis (Left/Right x, PgUp/PgDn y, Up/Down z), then
	# until the hand (moving at the virtual glove's own speed) is there
	at=$(echo "$at" | awk -v k="$k" '{ d = (k == "Left" || k == "Down" || k == "NPage") ? -0.2 : 0.2
	    i = (k == "Left" || k == "Right") ? 1 : (k == "PPage" || k == "NPage") ? 2 : 3
	    $i = sprintf("%+.3f", $i + d); print }')
	tmux send-keys -t "$S" "$k" "$k" "$k" "$k"
	wait_until sh -c '[ "$(tmux capture-pane -p -t "$1" | sed -n "s/^left  \([-+][0-9.]*\) \([-+][0-9.]*\) \([-+][0-9.]*\) m .*/\1 \2 \3/p" | head -n 1)" = "$2" ]' - "$S" "$at"
done
check "main TUI: the sweep redone in place is recorded" wait_for 'sweep recorded'
tmux send-keys -t "$S" Enter
wait_for 'workspace.right.max = ' >/dev/null
tmux send-keys -t "$S" s
check "main TUI: the saved sweep is in use now" wait_for 'calibration in use; saved 4 keys into'
check "main TUI: the hands map through the new boxes at once" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | grep -q 'cal +1.00 -1.00 -1.00 *cal +1.00 -1.00 -1.00'"
check "main TUI: the clip counts start again, nothing clipped" wait_until sh -c \
    "tmux capture-pane -p -t '$S' | grep -q '+-  0%--+.*+-  0%--+'"
tmux send-keys -t "$S" q
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -x 100 -y 30 "GLOVEPUP_DATADIR='$top/data' XDG_CONFIG_HOME='$T/xdg' \
    '$G' virtual --log '$T/hup.log'"
wait_for 'virtual glove' >/dev/null
tmux send-keys -t "$S" K
wait_for 'Sweep: move each hand' >/dev/null
tmux kill-session -t "$S" 2>/dev/null
i=0
while [ $i -lt 300 ] && ! grep -q 'stopped by signal' "$T/hup.log" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
check "main TUI: a hang-up inside K's wizard still ends the program" grep -q 'stopped by signal' "$T/hup.log"
