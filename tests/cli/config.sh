#!/bin/sh
# SPDX-License-Identifier: MIT
# config.sh - `glovepup config`: the effective configuration from the defaults, a file and
# a trace's @config lines; its text reads back as the same configuration; bad files,
# bad usage and a full disk.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/config
mkdir -p "$T/xdg/glovepup"
cd "$top" || exit 2
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a shell condition
	if eval "$2" >/dev/null 2>&1; then ok "$1"; else nok "$1"; fi
}
# no user file unless a test writes one
export XDG_CONFIG_HOME="$T/xdg"

"$G" config > "$T/defaults.conf"; rc=$?
check "config: exit 0" '[ $rc -eq 0 ]'
check "config: says it holds the built-in defaults" \
    'head -n 1 "$T/defaults.conf" | grep -q "from built-in defaults$"'
check "config: every default of glovepup.conf(5) is there (workspace, waist, motion table)" \
    'grep -q "^\[workspace.left\]$" "$T/defaults.conf" && grep -q "^engage_speed = 0.1$" "$T/defaults.conf" &&
     grep -q "^\[motion.walk\]$" "$T/defaults.conf" && grep -q "^when = z > 0.3$" "$T/defaults.conf"'

"$G" config --config "$T/defaults.conf" > "$T/again.conf"; rc=$?
check "config --config: its own output reads back as the same configuration" \
    '[ $rc -eq 0 ] && [ "$(tail -n +2 "$T/defaults.conf")" = "$(tail -n +2 "$T/again.conf")" ]'
check "config --config: the first line names the file" \
    'head -n 1 "$T/again.conf" | grep -qF "from $T/defaults.conf"'

printf '# mine\n[waist]\nleg_reach = 0.0000001\nengage_speed = 0.25\n' > "$T/xdg/glovepup/glovepup.conf"
"$G" config > "$T/user.conf"
check "config: the XDG file is found, and its values shown exactly" \
    'grep -q "^leg_reach = 0.0000001$" "$T/user.conf" && grep -q "^engage_speed = 0.25$" "$T/user.conf"'
rm -f "$T/xdg/glovepup/glovepup.conf"

"$G" config tests/traces/config-rate.trace > "$T/trace.conf"; rc=$?
check "config TRACE: the trace's @config lines apply on top (replay.rate, fingers.bend_on)" \
    '[ $rc -eq 0 ] && grep -q "^rate = 20$" "$T/trace.conf" && grep -q "^bend_on = 0.65$" "$T/trace.conf"'
check "config TRACE: nothing else changes" \
    '[ "$(diff "$T/defaults.conf" "$T/trace.conf" | grep -c "^[<>]")" -eq 4 ]'

printf '[waist]\nleg_reech = 1\n' > "$T/typo.conf"
"$G" config -c "$T/typo.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: a bad key is FILE:LINE with a suggestion, exit 2, nothing on stdout" \
    '[ $rc -eq 2 ] && grep -qF "$T/typo.conf:2: unknown key '"'"'waist.leg_reech'"'"' (did you mean '"'"'waist.leg_reach'"'"'?)" "$T/err" && [ ! -s "$T/out" ]'
"$G" config -c "$T/missing.conf" > /dev/null 2> "$T/err"; rc=$?
check "config: a missing --config file is exit 2 and named" \
    '[ $rc -eq 2 ] && grep -qF "$T/missing.conf" "$T/err"'
# gesture rows: an unknown limb or direction, and a row with no clip, are FILE:LINE and
# the key, exit 2, in a file and in a trace's @config alike
printf '[motion.hit]\nclip = h.bvh\nwhen = rigt_hand forward > 1.5 m/s\n' > "$T/limb.conf"
printf '[motion.hit]\nwhen = left_foot sideways > 1\nclip = h.bvh\n' > "$T/dir.conf"
printf '[waist]\nengage_time = 0.2\n[motion.hit]\nwhen = right_hand up > 2 m/s\n' > "$T/noclip.conf"
"$G" config -c "$T/limb.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: an unknown gesture limb is FILE:LINE and the key, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "$T/limb.conf:3: motion.hit.when: unknown limb '"'"'rigt_hand'"'"', did you mean '"'"'right_hand'"'"'?" "$T/err" && [ ! -s "$T/out" ]'
"$G" config -c "$T/dir.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: an unknown gesture direction is FILE:LINE and the key, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "$T/dir.conf:2: motion.hit.when: unknown direction '"'"'sideways'"'"'" "$T/err"'
"$G" config -c "$T/noclip.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: a gesture row with no clip is FILE:LINE and the key, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "$T/noclip.conf:4: motion '"'"'hit'"'"' has no clip (set motion.hit.clip)" "$T/err"'
# the glovepup.conf(5) uppercut example with no clips/uppercut.bvh beside it: config says
# so as replay does (the line, the key, the path, why), exit 2; and what config prints
# runs replay from any directory (the built-in clips by absolute path)
mkdir -p "$T/upper"
printf '[motion.uppercut]\nwhen = right_hand up > 1.2 m/s\nclip = clips/uppercut.bvh\n' > "$T/upper/upper.conf"
"$G" config -c "$T/upper/upper.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: a configured clip that is missing is FILE:LINE, the key and why, exit 2" \
    '[ $rc -eq 2 ] && [ ! -s "$T/out" ] && grep -qxF "glovepup config: $T/upper/upper.conf:3: motion.uppercut.clip: $T/upper/clips/uppercut.bvh: No such file or directory" "$T/err"'
"$G" replay --headless -c "$T/upper/upper.conf" traces/walk-turn.trace > /dev/null 2> "$T/err2"
check "config and replay blame the missing clip alike" \
    'sed "s/^glovepup config: //" "$T/err" | cmp -s - "$(sed "s/^glovepup replay: //" "$T/err2" > "$T/err3"; echo "$T/err3")"'
mkdir -p "$T/elsewhere"
"$G" config > "$T/elsewhere/printed.conf"
"$G" replay --headless --output none -c "$T/elsewhere/printed.conf" traces/walk-turn.trace 2> "$T/err4"; rc=$?
check "config's output, saved anywhere, runs replay as the defaults do (clips by absolute path)" \
    '[ $rc -eq 0 ] && [ ! -s "$T/err4" ] && grep -q "^clip = /.*/motions/walk.bvh$" "$T/elsewhere/printed.conf"'
printf '[motion.uppercut]\nwhen = right_hand up > 1.2 m/s\nclip = %s\nmap = nosuch.map\n' \
    "$top/data/motions/jump.bvh" > "$T/upper/map.conf"
"$G" config -c "$T/upper/map.conf" > "$T/out" 2> "$T/err"; rc=$?
check "config: a missing map file is named with its key, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "motion.uppercut.map: $T/upper/nosuch.map: No such file or directory" "$T/err"'
printf 'glovepup-trace 1\n@config motion.hit.when = head forward > 1.5\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' > "$T/glimb.trace"
"$G" replay --headless "$T/glimb.trace" > "$T/out" 2> "$T/err"; rc=$?
check "replay: a trace's @config gesture with an unknown limb is FILE:LINE, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "$T/glimb.trace:2:" "$T/err" && grep -qF "unknown limb '"'"'head'"'"'" "$T/err" && [ ! -s "$T/out" ]'
printf 'glovepup-trace 1\n@config motion.hit.when = left_hand forward > 1.5\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' > "$T/gclip.trace"
"$G" test "$T/gclip.trace" > "$T/out" 2> "$T/err"; rc=$?
check "test: a trace's gesture row with no clip is FILE:LINE, exit 2" \
    '[ $rc -eq 2 ] && grep -qF "$T/gclip.trace:2:" "$T/err" && grep -qF "has no clip" "$T/err"'
"$G" config > "$T/out"
check "config: the default gesture rows are printed in their own syntax" \
    'grep -q "^\[motion.punch_right\]$" "$T/out" && grep -q "^when = right_hand forward > 1.5 m/s$" "$T/out" &&
     grep -q "^when = left_foot forward > 1.5 m/s$" "$T/out"'

printf 'glovepup-trace 1\n0.0 L 0 0 0\n' > "$T/bad.trace"
"$G" config "$T/bad.trace" > /dev/null 2> "$T/err"; rc=$?
check "config: a malformed trace is exit 2 and named with its line" \
    '[ $rc -eq 2 ] && grep -q "bad.trace:[12]:" "$T/err"'
"$G" config a b > /dev/null 2>&1; rc=$?
check "config: two traces are bad usage (exit 2)" '[ $rc -eq 2 ]'
"$G" config --help | grep -q "usage: glovepup config"
check "config --help: usage on stdout, exit 0" '[ $? -eq 0 ]'
if [ -w /dev/full ]; then
	"$G" config > /dev/full 2> "$T/err"; rc=$?
	check "config > /dev/full: exit 1 with the reason" \
	    '[ $rc -eq 1 ] && grep -q "No space left on device" "$T/err"'
else
	echo "ok - config > /dev/full # SKIP /dev/full is not writable here"
fi
