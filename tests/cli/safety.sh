#!/bin/sh
# SPDX-License-Identifier: MIT
# safety.sh - hostile input and file safety (issue 17): a trace's @config reaches only its
# own directory and the data directory; clips and tables are bounded regular files; the
# work a trace demands is capped; saves keep the owner and mode and refuse read-only
# files; record never destroys a take; messages escape what they quote; errors name the
# line that refers to a file.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/safety
rm -rf "$T"
mkdir -p "$T/in/clips" "$T/in/sub" "$T/out" "$T/xdg"
cd "$top" || exit 2
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a shell condition
	if eval "$2" >/dev/null 2>&1; then ok "$1"; else nok "$1"; fi
}
export XDG_CONFIG_HOME="$T/xdg"
ESC=$(printf '\033')
BEL=$(printf '\007')
S0='0 R 0 0 0 0 0 0 0 0 0 0 0'
trace() { # FILE, then @config lines
	f=$1; shift
	{ echo "glovepup-trace 1"; for l in "$@"; do echo "$l"; done; echo "$S0"; } > "$f"
}
raw() { # true when FILE holds a raw ESC, BEL or CR byte
	LC_ALL=C grep -q "[$ESC$BEL]" "$1"
}

# --- 1. a trace reaches only its own world ------------------------------------------------
printf 'SECRET-CONTENT root:x:0:0\nSECRET-CONTENT\n' > "$T/out/secret.bvh"
cp data/motions/walk.bvh "$T/in/clips/walk.bvh"
cp data/motions/walk.bvh "$T/out/walk.bvh"
ln -s ../out/secret.bvh "$T/in/link.bvh"
for v in ../out/secret.bvh "$T/out/secret.bvh" link.bvh /etc/shadow; do
	trace "$T/in/t.trace" "# hostile" "@config motion.walk.clip = $v"
	"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
	check "a trace's clip '$v' outside its directory is refused at its line (exit 2)" \
	    '[ $rc -eq 2 ] && grep -q "t.trace:3: motion.walk.clip: .* is outside the trace.s directory" "$T/err"'
	check "... and nothing of the file is shown" '! grep -q SECRET "$T/err" && ! grep -q "root:" "$T/err"'
done
trace "$T/in/t.trace" "# hostile" "@config motion.walk.map = /etc/shadow"
"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "a trace's joint map file outside its directory is refused at its line, unread" \
    '[ $rc -eq 2 ] && grep -q "t.trace:3: motion.walk.map: .* is outside the trace.s directory" "$T/err" && ! grep -q "root:" "$T/err"'
trace "$T/in/t.trace" "@config motion.table = ../out/secret.bvh"
"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "a trace's motion.table outside its directory is refused at its line, unread" \
    '[ $rc -eq 2 ] && grep -q "t.trace:2:9: motion.table: .* is outside" "$T/err" && ! grep -q SECRET "$T/err"'
printf '[motion.walk]\nwhen = z > 0.3\nclip = ../../out/secret.bvh\n' > "$T/in/sub/t.conf"
trace "$T/in/t.trace" "@config motion.table = sub/t.conf"
"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "a clip of a table the trace names must be inside too (named at the table's line)" \
    '[ $rc -eq 2 ] && grep -q "sub/t.conf:3: motion.walk.clip: .* is outside" "$T/err" && ! grep -q SECRET "$T/err"'
trace "$T/in/t.trace" "@config motion.walk.clip = clips/walk.bvh"
"$G" test "$T/in/t.trace" > "$T/out.txt" 2>&1
check "a clip below the trace's directory is fine" '[ $? -eq 0 ]'
# a clip whose motion holds a NaN or infinite rotation is refused at its token
for v in nan -inf; do
	awk -v v="$v" '/^MOTION/ { m = 1 } m && /^[-0-9]/ && !done { $4 = v; done = 1 } { print }' \
	    data/motions/walk.bvh > "$T/in/clips/bad.bvh"
	trace "$T/in/t.trace" "@config motion.walk.clip = clips/bad.bvh"
	"$G" test "$T/in/t.trace" > "$T/out.txt" 2>&1; rc=$?
	n=$(grep -n "^[-0-9]" "$T/in/clips/bad.bvh" | grep -m 1 -e "$v" | cut -d: -f1)
	check "a clip with a $v rotation: clip FILE:LINE, the trace's line, exit 2" \
	    '[ $rc -eq 2 ] && grep -q "clips/bad.bvh:$n:[0-9]*: bad number (not shown) (motion.walk.clip, .*t.trace:2)" "$T/out.txt"'
	"$G" replay --headless "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
	check "replay refuses the $v rotation the same way (exit 2)" \
	    '[ $rc -eq 2 ] && grep -q "clips/bad.bvh:$n:[0-9]*: bad number" "$T/err"'
done
trace "$T/in/t.trace" "@config motion.walk.clip = $top/data/motions/walk.bvh"
"$G" test "$T/in/t.trace" > "$T/out.txt" 2>&1
check "a clip in the data directory is fine" '[ $? -eq 0 ]'
printf '[motion.walk]\nclip = walk.bvh\n' > "$T/out/user.conf"
trace "$T/in/t.trace"
"$G" test --config "$T/out/user.conf" "$T/in/t.trace" > "$T/out.txt" 2>&1
check "the user's own configuration may name a clip anywhere" '[ $? -eq 0 ]'
printf '%s]0;pwned%sHIERARCHY-NOT-THIS-IS-A-LONG-SECRET-LINE-OF-TEXT\n' "$ESC" "$BEL" > "$T/in/clips/bad.bvh"
trace "$T/in/t.trace" "@config motion.walk.clip = clips/bad.bvh"
"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "a clip a trace named that is not BVH: exit 2, nothing of it quoted" \
    '[ $rc -eq 2 ] && grep -qF "expected HIERARCHY, found (not shown)" "$T/err" && ! grep -q "pwned\|SECRET" "$T/err" && ! raw "$T/err"'

# clips and tables are regular files of bounded size
trace "$T/in/t.trace"
printf '[motion.walk]\nclip = /dev/zero\n' > "$T/zero.conf"
timeout 20 "$G" test --config "$T/zero.conf" "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "/dev/zero as a clip is refused at once, naming the line (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "zero.conf:2: motion.walk.clip: /dev/zero: is a character device, not a regular file" "$T/err"'
if mkfifo "$T/fifo.bvh" 2>/dev/null; then
	printf '[motion.walk]\nclip = fifo.bvh\n' > "$T/fifo.conf"
	timeout 20 "$G" test --config "$T/fifo.conf" "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
	check "a FIFO as a clip does not hang: refused (exit 2)" \
	    '[ $rc -eq 2 ] && grep -q "fifo.bvh: is a FIFO" "$T/err"'
	printf 'motion.table = fifo.bvh\n' > "$T/fifot.conf"
	timeout 20 "$G" test --config "$T/fifot.conf" "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
	check "a FIFO as a motion table does not hang: refused at its line (exit 2)" \
	    '[ $rc -eq 2 ] && grep -q "fifot.conf:1: motion.table: .*fifo.bvh: is a FIFO" "$T/err"'
else
	ok "a FIFO as a clip # SKIP mkfifo failed"
fi
if truncate -s 300M "$T/in/clips/big.bvh" 2>/dev/null; then
	trace "$T/in/t.trace" "@config motion.walk.clip = clips/big.bvh"
	"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
	check "a clip over 256 MiB is refused with the limit (exit 2)" \
	    '[ $rc -eq 2 ] && grep -q "past motion.max_clip_bytes (268435456 bytes" "$T/err"'
	rm -f "$T/in/clips/big.bvh"
else
	ok "a clip over the size limit # SKIP truncate failed"
fi

# --- 2. work bounded by the input -------------------------------------------------------
printf 'glovepup-trace 1\n@config replay.rate = 10000\n86400 R 0 0 0 0 0 0 0 0 0 0 0\n' > "$T/long.trace"
timeout 20 "$G" test "$T/long.trace" > /dev/null 2> "$T/err"; rc=$?
check "864 million frames are refused at once, naming the line (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "long.trace:3: the replay would last 86400.0 s, longer than replay.max_duration" "$T/err"'
printf 'glovepup-trace 1\n%s\n@expect 86400 control=position\n' "$S0" > "$T/expect.trace"
timeout 20 "$G" test "$T/expect.trace" > /dev/null 2> "$T/err"; rc=$?
check "an @expect a day past the samples is refused at its line (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "expect.trace:3: @expect at 86400 s is 86400.0 s past the last sample" "$T/err"'
printf 'glovepup-trace 1\n%s\n@expect 12 control=position\n' "$S0" > "$T/gap.trace"
"$G" test "$T/gap.trace" > /dev/null 2> "$T/err"; rc=$?
printf '[replay]\nmax_expect_gap = 20\n' > "$T/gap.conf"
"$G" test --config "$T/gap.conf" "$T/gap.trace" > /dev/null 2>&1; rc2=$?
check "an @expect 12 s past the last sample is refused; replay.max_expect_gap lets it" \
    '[ $rc -eq 2 ] && grep -q "gap.trace:3: @expect at 12 s" "$T/err" && [ $rc2 -eq 0 ]'
printf 'glovepup-trace 1\n@config replay.max_duration = 86400\n%s\n' "$S0" > "$T/lift.trace"
"$G" test "$T/lift.trace" > /dev/null 2> "$T/err"; rc=$?
check "a trace cannot raise its own limit (exit 2, its line)" \
    '[ $rc -eq 2 ] && grep -q "lift.trace:2:9: replay.max_duration cannot be set by a trace" "$T/err"'
printf '[replay]\nmax_duration = 86400\nmax_frames = 1e7\n' > "$T/more.conf"
printf 'glovepup-trace 1\n7200 R 0 0 0 0 0 0 0 0 0 0 0\n' > "$T/2h.trace"
"$G" test "$T/2h.trace" > /dev/null 2>&1; rc1=$?
"$G" test --config "$T/more.conf" "$T/2h.trace" > /dev/null 2>&1; rc2=$?
check "a two-hour trace needs replay.max_duration raised in a configuration file" \
    '[ $rc1 -eq 2 ] && [ $rc2 -eq 0 ]'

# --- 3. sudo does not take a user's files ---------------------------------------------
awk -v meta=1 -f tests/cli/calib_sweep.awk > "$T/cal.trace"
if [ "$(id -u)" -eq 0 ]; then
	printf '# mine\n[fingers]\nbend_on = 0.6\n' > "$T/user.conf"
	chown 4321:4322 "$T/user.conf" && chmod 0640 "$T/user.conf"
	"$G" calibrate --headless --trace "$T/cal.trace" -o "$T/user.conf" > /dev/null 2>&1; rc=$?
	check "calibrate as root keeps a user's file theirs: owner, group and mode" \
	    '[ $rc -eq 0 ] && [ "$(stat -c %u:%g:%a "$T/user.conf")" = 4321:4322:640 ] && grep -q "^\[workspace.left\]" "$T/user.conf"'
	check "... and its backup's" '[ "$(stat -c %u:%g:%a "$T/user.conf.bak")" = 4321:4322:640 ]'
else
	ok "calibrate as root keeps the owner # SKIP not root"
fi
printf '[fingers]\nbend_on = 0.6\n' > "$T/ro.conf"
chmod 0444 "$T/ro.conf"
"$G" calibrate --headless --trace "$T/cal.trace" -o "$T/ro.conf" > /dev/null 2> "$T/err"; rc=$?
check "a read-only file is not replaced: refused naming it (exit 2), unchanged" \
    '[ $rc -eq 2 ] && grep -q "ro.conf: the file is read-only (mode 0444)" "$T/err" && [ "$(cat "$T/ro.conf")" = "$(printf "[fingers]\nbend_on = 0.6")" ] && [ ! -e "$T/ro.conf.bak" ]'

# --- 4. record -o never destroys a take -------------------------------------------------
R="$T/rec"
mkdir -p "$R"
echo "an old take" > "$R/take.trace"
"$G" record -o "$R/take.trace" --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2> "$T/err"; rc=$?
check "record refuses an existing output without --force (exit 2), leaving it" \
    '[ $rc -eq 2 ] && grep -q "take.trace already exists" "$T/err" && [ "$(cat "$R/take.trace")" = "an old take" ] && [ ! -e "$R/take.trace.part" ]'
"$G" record -o "$R/take.trace" --force --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2>&1; rc=$?
check "record --force replaces it" '[ $rc -eq 0 ] && "$G" test "$R/take.trace" && [ ! -e "$R/take.trace.part" ]'
ln -s "$R/target" "$R/dangling.trace"
"$G" record -o "$R/dangling.trace" --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2>&1; rc=$?
check "record refuses a dangling symbolic link and does not create its target" \
    '[ $rc -eq 2 ] && [ ! -e "$R/target" ]'
"$G" record -o "$R/dangling.trace" --force --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2>&1; rc=$?
check "record --force replaces the link itself, never writing through it" \
    '[ $rc -eq 0 ] && [ ! -L "$R/dangling.trace" ] && [ -f "$R/dangling.trace" ] && [ ! -e "$R/target" ]'
ln -s "$R/target2" "$R/take2.trace.part"
echo "old" > "$R/take2.trace"
"$G" record -o "$R/take2.trace" --force --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2>&1
check "a planted FILE.part link is not written through" '[ ! -e "$R/target2" ] && "$G" test "$R/take2.trace"'
printf 'glovepup-trace 1\n' > "$R/empty.trace"
echo "keep me" > "$R/keep.trace"
"$G" record -o "$R/keep.trace" --force --source trace:"$R/empty.trace" --speed 0 > /dev/null 2> "$T/err"; rc=$?
check "a take with no sample does not replace an existing one (exit 1)" \
    '[ $rc -eq 1 ] && [ "$(cat "$R/keep.trace")" = "keep me" ] && grep -q "nothing was recorded" "$T/err"'
# a crash in the middle of a take: the old take and the partial new one are both there
"$G" record -o "$R/take.trace" --force --source trace:traces/motion-walk.trace > /dev/null 2>&1 &
pid=$!
# until the partial take holds 11 samples or more, however long that takes
j=0
while [ "$(cat "$R/take.trace.part" 2>/dev/null | grep -c '^[0-9]')" -le 10 ] && kill -0 $pid 2>/dev/null &&
    [ $j -lt 300 ]; do
	sleep 0.1; j=$((j + 1))
done
kill -KILL $pid
wait $pid 2>/dev/null
check "killed mid-take: the old take is intact" '"$G" test "$R/take.trace" && [ "$(grep -c "^[0-9]" "$R/take.trace")" -gt 600 ]'
check "... and the partial new one is readable in take.trace.part" \
    '[ "$(grep -c "^[0-9]" "$R/take.trace.part")" -gt 10 ] && "$G" replay --headless --output none "$R/take.trace.part"'
echo x > "$R/left.trace.part"
"$G" record -o "$R/left.trace" --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2> "$T/err"; rc=$?
check "a leftover FILE.part is not overwritten without --force (exit 2)" \
    '[ $rc -eq 2 ] && [ "$(cat "$R/left.trace.part")" = x ] && grep -q "left.trace.part exists" "$T/err"'

# --- 5. messages that cannot hurt a terminal --------------------------------------------
printf '[wa%sist%s]\nengage_speed = 0.1\n' "$ESC" "$BEL" > "$T/esc.conf"
"$G" config --config "$T/esc.conf" > /dev/null 2> "$T/err"; rc=$?
check "a section name with ESC and BEL: exit 2, escaped as \\x1b and \\x07" \
    '[ $rc -eq 2 ] && ! raw "$T/err" && grep -qF "[wa\\x1bist\\x07]" "$T/err"'
printf '[waist]\nengage_speed = fast%s[2J\377\376\n' "$ESC" > "$T/val.conf"
"$G" config --config "$T/val.conf" > /dev/null 2> "$T/err"; rc=$?
check "a value with ESC and invalid UTF-8: escaped, '?' for the bad bytes" \
    '[ $rc -eq 2 ] && ! raw "$T/err" && grep -qF "fast\\x1b[2J??" "$T/err"'
"$G" config --config "$T/no
such$ESC.conf" > /dev/null 2> "$T/err"; rc=$?
check "a file name with a newline and ESC is printed escaped, on one line" \
    '[ $rc -ne 0 ] && ! raw "$T/err" && [ "$(wc -l < "$T/err" | tr -d " ")" -eq 1 ] && grep -qF "no\\nsuch\\x1b.conf" "$T/err"'
trace "$T/in/e${ESC}[2J.trace"
"$G" test "$T/in/e${ESC}[2J.trace" > "$T/out.txt" 2>&1; rc=$?
check "glovepup test prints a file name with ESC escaped" \
    '[ $rc -eq 0 ] && ! raw "$T/out.txt" && grep -qF "e\\x1b[2J.trace: nothing checked" "$T/out.txt"'
cp data/motions/jump.bvh "$T/in/j${ESC}[2J.bvh"
"$G" bvh info "$T/in/j${ESC}[2J.bvh" > "$T/out.txt" 2>&1; rc=$?
check "bvh info prints a file name with ESC escaped" \
    '[ $rc -eq 0 ] && ! raw "$T/out.txt" && grep -qF "j\\x1b[2J.bvh" "$T/out.txt"'
"$G" record -o "$R/r${ESC}.trace" --source trace:traces/hand-modes.trace --speed 0 > /dev/null 2> "$T/err"
check "record's closing line escapes the file name" '! raw "$T/err" && grep -qF "r\\x1b.trace" "$T/err"'
trace "$T/in/t.trace" "@config fingers.switch = ho${ESC}ld"
"$G" test "$T/in/t.trace" > /dev/null 2> "$T/err"; rc=$?
check "a control byte in a trace is reported as a code, not echoed" '[ $rc -eq 2 ] && ! raw "$T/err"'

# --- 6. errors that point at the line ---------------------------------------------------
trace "$T/in/x.trace" "# bend" "@config fingers.bend_on = 0.6" "@config fingers.bend_off = 0.8"
"$G" test "$T/in/x.trace" > /dev/null 2> "$T/err"; rc=$?
check "a cross-key check of @config lines names the line (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "x.trace:4:9: fingers.bend_off (0.8) must be below" "$T/err"'
trace "$T/in/x.trace" "@config workspace.left.min = 0 0 0" "@config workspace.left.max = 0 1 1"
"$G" test "$T/in/x.trace" > /dev/null 2> "$T/err"; rc=$?
check "a degenerate workspace box from @config lines names a line" \
    '[ $rc -eq 2 ] && grep -q "x.trace:[23]:9: " "$T/err"'
trace "$T/in/x.trace" "" "@config motion.walk.clip = clips/missing.bvh"
"$G" test "$T/in/x.trace" > /dev/null 2> "$T/err"; rc=$?
check "a missing clip names the line that refers to it, exit 2" \
    '[ $rc -eq 2 ] && grep -q "x.trace:3: motion.walk.clip: .*clips/missing.bvh: No such file or directory" "$T/err"'
"$G" replay --headless "$T/in/x.trace" > /dev/null 2> "$T/err"; rc=$?
check "... in replay --headless too" '[ $rc -eq 2 ] && grep -q "x.trace:3: motion.walk.clip" "$T/err"'
trace "$T/in/x.trace" "@config motion.table = sub/missing.conf"
"$G" test "$T/in/x.trace" > /dev/null 2> "$T/err"; rc=$?
check "a missing motion table names the line that refers to it, exit 2" \
    '[ $rc -eq 2 ] && grep -q "x.trace:2:9: motion.table: .*sub/missing.conf: No such file" "$T/err"'
"$G" config --config /dev/null > /dev/null 2> "$T/err"; rc=$?
check "/dev/null as a configuration: a human message (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "/dev/null: is a character device, not a regular file" "$T/err"'
printf '\357\273\277glovepup-trace 1\n%s\n@expect 0 control=position\n' "$S0" > "$T/bom.trace"
"$G" test "$T/bom.trace" > /dev/null 2>&1
check "a UTF-8 byte order mark at the start of a trace is accepted" '[ $? -eq 0 ]'

# --- 7. record --duration counts trace time ------------------------------------------------
"$G" record -o "$R/d.trace" --source trace:traces/motion-walk.trace --speed 0 --duration 1.5 > /dev/null 2>&1; rc=$?
last=$(awk '/^[0-9]/ { t = $1 } END { print t }' "$R/d.trace")
check "record --duration at --speed 0 stops at that trace time ($last)" \
    '[ $rc -eq 0 ] && awk -v t="$last" "BEGIN { exit !(t > 1.4 && t <= 1.5) }"'
"$G" record -o "$R/z.trace" --source trace:traces/motion-walk.trace --duration 0 > /dev/null 2> "$T/err"; rc=$?
check "record --duration 0 is refused (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "duration wants a number > 0" "$T/err" && [ ! -e "$R/z.trace" ]'
