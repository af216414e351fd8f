#!/bin/sh
# SPDX-License-Identifier: MIT
# hostile.sh - hostile input, round three (issue 29): a shared trace shows nothing of its
# folder, nothing blocks on a special file, the work and memory a trace demands stay in
# proportion, and map errors are positioned like clip errors.  Each check fails on main
# 525efdc.  Hangs are guarded by `timeout` (a hang fails the check; nothing is timed) and
# the bombs by CPU-time and address-space limits far above what the fixed code needs.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/hostile
rm -rf "$T"
mkdir -p "$T/in/sub" "$T/in/.git" "$T/xdg"
cd "$top" || exit 2
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
skip() { echo "ok - $1 # SKIP $2"; }
check() { # description, then a shell condition
	if eval "$2" >/dev/null 2>&1; then ok "$1"; else nok "$1"; fi
}
export XDG_CONFIG_HOME="$T/xdg"
S0='0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0'
trace() { # FILE, then @config lines
	f=$1; shift
	{ echo "glovepup-trace 1"; for l in "$@"; do echo "$l"; done; echo "$S0"; } > "$f"
}
run() { # test|replay FILE...: status in $rc, messages in $T/err; a hang is rc 124
	c=$1; shift
	if [ "$c" = replay ]; then
		timeout 60 "$G" replay --headless "$@" > /dev/null 2> "$T/err" < /dev/null
	else
		timeout 60 "$G" test "$@" > /dev/null 2> "$T/err" < /dev/null
	fi
	rc=$?
}
leaks() { grep -q 'ghp_SECRET\|hunter2\|BEGIN' "$T/err"; }

# --- 1. a shared trace prints nothing of its folder --------------------------------------
printf 'https://alice:ghp_SECRETTOKEN123@github.com\n' > "$T/in/.git-credentials"
printf 'machine github.com login alice password hunter2\n' > "$T/in/.netrc"
printf -- '-----BEGIN OPENSSH PRIVATE KEY-----\n' > "$T/in/.git/id"
trace "$T/in/t.trace" "@config motion.walk.map = .git-credentials"
run test "$T/in/t.trace"
check "a trace's map may not be a hidden file (exit 2, its line, no content)" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .*hidden" "$T/err" && ! leaks'
trace "$T/in/t.trace" "@config motion.table = .netrc"
run test "$T/in/t.trace"
check "a trace's table may not be a hidden file" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2:9: motion.table: .*hidden" "$T/err" && ! leaks'
trace "$T/in/t.trace" "@config motion.walk.clip = .git/id"
run test "$T/in/t.trace"
check "a trace's clip may not lie in a hidden folder" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.clip: .*hidden" "$T/err" && ! leaks'
ln -s .git-credentials "$T/in/cred.map"
trace "$T/in/t.trace" "@config motion.walk.map = cred.map"
run test "$T/in/t.trace"
check "... nor reach one through a link" \
    '[ $rc -eq 2 ] && grep -q "hidden" "$T/err" && ! leaks'
cp "$T/in/.netrc" "$T/in/netrc.txt"
trace "$T/in/t.trace" "@config motion.walk.map = netrc.txt"
run test "$T/in/t.trace"
check "a trace's map must be a *.map file" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .netrc.txt. is not a \*.map file" "$T/err" && ! leaks'
trace "$T/in/t.trace" "@config motion.table = netrc.txt"
run test "$T/in/t.trace"
check "a trace's table must be a *.conf or *.motions file" \
    '[ $rc -eq 2 ] && grep -q "is not a \*.conf or \*.motions file" "$T/err" && ! leaks'
cp "$T/in/.git-credentials" "$T/in/notes.map"
trace "$T/in/t.trace" "@config motion.walk.map = notes.map"
run test "$T/in/t.trace"
check "a *.map a trace named that is no map: its line, what was expected, no content" \
    '[ $rc -eq 2 ] && grep -q "notes.map:1: expected .character_joint = source_joint. (not a joint map) (motion.walk.map, .*t.trace:2)" "$T/err" && ! leaks'
cp "$T/in/.git/id" "$T/in/notes.bvh"
trace "$T/in/t.trace" "@config motion.walk.clip = notes.bvh"
run test "$T/in/t.trace"
check "a *.bvh a trace named that is no clip: not quoted" \
    '[ $rc -eq 2 ] && grep -q "notes.bvh:1:1: expected HIERARCHY, found (not shown)" "$T/err" && ! leaks'
cp "$T/in/.netrc" "$T/in/notes.conf"
trace "$T/in/t.trace" "@config motion.table = notes.conf"
run test "$T/in/t.trace"
check "a *.conf a trace named that is no table: not quoted" \
    '[ $rc -eq 2 ] && grep -q "notes.conf:1: not a valid line of a motion table" "$T/err" && ! leaks'
printf '[motion.walk]\npassword = hunter2\n' > "$T/in/keys.conf"
trace "$T/in/t.trace" "@config motion.table = keys.conf"
run test "$T/in/t.trace"
check "... not even its key names" '[ $rc -eq 2 ] && ! grep -q password "$T/err" && ! leaks'
printf 'Hips = Hips\nbad line\001here\n' > "$T/own.map"
printf '[motion.walk]\nmap = %s\n' "$T/own.map" > "$T/own.conf"
run test --config "$T/own.conf" traces/motion-walk.trace
check "the user's own map is quoted, cut at its first byte that is not printable" \
    '[ $rc -eq 2 ] && grep -q "own.map:2: expected .character_joint = source_joint., got .bad line. (motion.walk.map, .*own.conf:2)" "$T/err"'

# --- 7. nothing blocks on a special file -------------------------------------------------
mkfifo "$T/in/fifo.map" "$T/in/sub/f.trace" 2>/dev/null
trace "$T/in/t.trace" "@config motion.walk.map = fifo.map"
run test "$T/in/t.trace"
check "a FIFO as a trace's map: refused at once, at its line (test)" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .*fifo.map: is a FIFO" "$T/err"'
run replay "$T/in/t.trace"
check "... and in replay --headless, exit 2" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .*is a FIFO" "$T/err"'
cp "$T/in/t.trace" "$T/in/sub/a.trace"
run test "$T/in/sub"
check "a FIFO *.trace under test DIR: refused, the rest tested" \
    '[ $rc -eq 2 ] && grep -q "sub/f.trace: is a FIFO (named pipe), not a regular file" "$T/err"'
run test "$T/in/sub/f.trace"
check "a FIFO given as the trace: refused" '[ $rc -eq 2 ] && grep -q "is a FIFO" "$T/err"'
printf '[motion.walk]\nmap = /dev/zero\n' > "$T/zero.conf"
run test --config "$T/zero.conf" traces/motion-walk.trace
check "map = /dev/zero in the user's configuration: refused at its line" \
    '[ $rc -eq 2 ] && grep -q "zero.conf:2: motion.walk.map: /dev/zero: is a character device" "$T/err"'

# record -o FIFO with no reader: says it waits (main blocked in open with no word), then
# writes the whole take once a reader comes
mkfifo "$T/rec.fifo"
(timeout 60 "$G" record --source trace:traces/motion-walk.trace --speed 0 -o "$T/rec.fifo" \
    2> "$T/rec.err" < /dev/null; echo $? > "$T/rec.rc") &
i=0  # the message is the event waited for, with a 30 s deadline
while [ $i -lt 300 ] && ! grep -q "waiting for one" "$T/rec.err" 2>/dev/null; do
	sleep 0.1; i=$((i + 1))
done
check "record -o FIFO with no reader: says it waits for one" \
    'grep -q "rec.fifo is a FIFO with no reader: waiting for one" "$T/rec.err"'
timeout 30 cat "$T/rec.fifo" > "$T/rec.out"
wait
check "... and writes the take to the reader that comes" \
    '[ "$(cat "$T/rec.rc")" = 0 ] && head -1 "$T/rec.out" | grep -q "^glovepup-trace 1" && [ $(wc -l < "$T/rec.out") -gt 900 ]'

# --- 8. work and memory in proportion ----------------------------------------------------
if truncate -s 4G "$T/big.map" 2>/dev/null; then
	printf '[motion.walk]\nmap = %s\n' "$T/big.map" > "$T/big.conf"
	run test --config "$T/big.conf" traces/motion-walk.trace
	check "a 4 GiB map: refused before a byte is read, naming replay.max_map_bytes" \
	    '[ $rc -eq 2 ] && grep -q "big.conf:2: motion.walk.map: .*larger than replay.max_map_bytes (1048576 bytes" "$T/err"'
	printf '[replay]\nmax_map_bytes = 1e9\n' > "$T/huge.conf"
	run test --config "$T/huge.conf" traces/motion-walk.trace
	check "replay.max_map_bytes has a ceiling" \
	    '[ $rc -eq 2 ] && grep -q "huge.conf:2: replay.max_map_bytes" "$T/err"'
	rm -f "$T/big.map"
else
	skip "a 4 GiB map is refused" "no sparse file here"
fi
trace "$T/in/m.trace" "@config replay.max_map_bytes = 10"
run test "$T/in/m.trace"
check "a trace cannot raise replay.max_map_bytes" \
    '[ $rc -eq 2 ] && grep -q "replay.max_map_bytes cannot be set by a trace" "$T/err"'
# 100,000 @expect lines of one range: 95 s of CPU on main (every frame looped over every
# line); indexed, well under a second.  The limit is CPU time, 30 times what is needed.
awk -v s="$S0" 'BEGIN { print "glovepup-trace 1"; print s
	for (i = 0; i < 100000; i++) print "@expect 0..1000 L=leg"
	sub(/^0 /, "1000 ", s); print s }' > "$T/expect.trace"
(ulimit -t 30; exec "$G" test "$T/expect.trace") > "$T/out" 2>&1 < /dev/null
rc=$?
check "100,000 @expect lines of one range check in proportion (CPU-time limit 30 s)" \
    '[ $rc -eq 0 ] && grep -q "^100000 passed, 0 failed" "$T/out"'
# 50,000 @expect lines of 30 assertions (9.5 MB): 672 MB on main, ~180 MB now
awk -v s="$S0" 'BEGIN { print "glovepup-trace 1"; print s
	a = "L=leg"; for (i = 1; i < 30; i++) a = a " L=leg"
	for (i = 0; i < 50000; i++) print "@expect 0 " a
	sub(/^0 /, "1 ", s); print s }' > "$T/mem.trace"
if (ulimit -v 400000; exec "$G" --version) > /dev/null 2>&1; then
	(ulimit -v 400000; exec "$G" test "$T/mem.trace") > "$T/out" 2>&1 < /dev/null
	rc=$?
	check "a 9.5 MB trace fits in 400 MB of address space" \
	    '[ $rc -eq 0 ] && grep -q "^1500000 passed, 0 failed" "$T/out"'
else
	skip "a 9.5 MB trace fits in 400 MB" "this build cannot run under ulimit -v (a sanitizer)"
fi
rm -f "$T/expect.trace" "$T/mem.trace"
# 32 spellings of one clip (./w.bvh, ././w.bvh ... ../c/w.bvh) are one file: loaded once and
# counted once against motion.max_clip_bytes, set here between one and two copies of it
# (on main each spelling loaded the file again: 2.85 GB RSS for a 142 MB clip)
mkdir -p "$T/c"
cp data/motions/walk.bvh "$T/c/w.bvh"
: > "$T/c/t.motions"
i=0
while [ $i -lt 32 ]; do
	p=w.bvh; j=0
	while [ $j -lt $i ]; do p=./$p; j=$((j + 1)); done
	[ $i -eq 31 ] && p=../c/w.bvh
	printf '[motion.m%02d]\nwhen = x > 0.3\nclip = %s\n\n' $i "$p" >> "$T/c/t.motions"
	i=$((i + 1))
done
sz=$(wc -c < "$T/c/w.bvh")
printf '[motion]\ntable = %s\nmax_clip_bytes = %d\n' "$T/c/t.motions" \
    $((sz * 3 / 2)) > "$T/c/u.conf"
trace "$T/c/p.trace"
run replay --config "$T/c/u.conf" "$T/c/p.trace"
check "32 spellings of one clip load once (within motion.max_clip_bytes of 1.5 copies)" \
    '[ $rc -eq 0 ]'
cp "$T/c/w.bvh" "$T/c/w2.bvh"
sed 's|^clip = \.\./c/w\.bvh$|clip = w2.bvh|' "$T/c/t.motions" > "$T/c/t2.motions"
mv "$T/c/t2.motions" "$T/c/t.motions"
run replay --config "$T/c/u.conf" "$T/c/p.trace"
check "... and a second file is counted: the row's line, naming motion.max_clip_bytes" \
    '[ $rc -eq 2 ] && grep -q "t.motions:[0-9]*: motion.m31.clip: .*w2.bvh: $sz bytes would take the clips past motion.max_clip_bytes" "$T/err"'

# --- 10. map errors are positioned, BOM and NUL ------------------------------------------
trace "$T/in/t.trace" "@config motion.walk.map = missing.map"
run replay "$T/in/t.trace"
check "a missing map: the trace's FILE:LINE, exit 2 from replay" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .*missing.map: No such file" "$T/err"'
mkdir -p "$T/in/dir.map"
trace "$T/in/t.trace" "@config motion.walk.map = dir.map"
run replay "$T/in/t.trace"
check "a directory as a map: the trace's FILE:LINE, exit 2" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2: motion.walk.map: .*is a directory" "$T/err"'
printf 'Hips = Nope\n' > "$T/in/bad.map"
trace "$T/in/t.trace" "@config motion.walk.map = bad.map"
run replay "$T/in/t.trace"
check "an error inside a map names the map's line and the trace's" \
    '[ $rc -eq 2 ] && grep -q "bad.map:1: .*(motion.walk.map, .*t.trace:2)" "$T/err"'
printf '\357\273\277Hipz = Hips\n' > "$T/bom.map"
printf '[motion.walk]\nmap = %s\n' "$T/bom.map" > "$T/bom.conf"
run test --config "$T/bom.conf" traces/motion-walk.trace
check "a byte order mark is no part of a map's first joint name" \
    '[ $rc -eq 2 ] && grep -q "bom.map:1: the character has no joint .Hipz. (motion" "$T/err"'
printf '\357\273\277Hips = Hips\n' > "$T/bom.map"
run test --config "$T/bom.conf" traces/motion-walk.trace
check "... and a map with one reads" '[ $rc -eq 0 ]'
printf 'Hips = Hips\000garbage\n' > "$T/nul.map"
printf '[motion.walk]\nmap = %s\n' "$T/nul.map" > "$T/nul.conf"
run test --config "$T/nul.conf" traces/motion-walk.trace
check "a NUL byte in a map is refused at its line" \
    '[ $rc -eq 2 ] && grep -q "nul.map:1: a NUL byte in the line" "$T/err"'
