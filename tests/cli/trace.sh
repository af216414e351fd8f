#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/trace.sh - traces end to end (docs/trace-format.md, glovepup-trace(5)): headless replay
# output, glovepup test messages and exit codes, the malformed traces of tests/traces/bad,
# and glovepup record's promises (a full disk, a file size limit, SIGINT/SIGTERM/SIGHUP).
set -u
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/trace
top=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$T"
cd "$top" || exit 2

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { if eval "$2"; then ok "$1"; else nok "$1"; fi; }

# --- replay --headless ---------------------------------------------------------------
tr=traces/motion-walk.trace
"$G" replay --headless --joints all "$tr" > "$T/a.jsonl"; rc=$?
"$G" replay --headless --joints all "$tr" > "$T/b.jsonl"
check "replay --headless exits 0" '[ $rc -eq 0 ]'
check "replay --headless is byte-identical run to run" 'cmp -s "$T/a.jsonl" "$T/b.jsonl"'
check "replay prints one line per frame (7.5 s at 60 Hz = 450)" \
    '[ "$(wc -l < "$T/a.jsonl" | tr -d " ")" -eq 450 ]'
first=$(head -n 1 "$T/a.jsonl")
check "first frame is at t=0.016667 with the fields in contract order" \
    'echo "$first" | grep -q "^{\"t\":0.016667,\"control\":\"position\",\"L\":\"leg\",\"R\":\"leg\",\"active_leg\":\"none\",\"motion\":\"none\",\"playback\":\"none\",\"motion_time\":0,\"waist\":\[0,0.7,0\],\"root\":\[0,0.937711,0\],\"joints\":{\"Hips\":\[0,0.937711,0\],"'
check "--joints all lists 50 joints" \
    '[ "$(echo "$first" | grep -o "\"[A-Za-z0-9_]*\":\[" | wc -l | tr -d " ")" -eq 52 ]'
check "numbers have at most 6 decimals and no -0" \
    '! grep -Eq "[0-9]\.[0-9]{7}|[^0-9]-0[],]|e[+-]" "$T/a.jsonl"'
# a short trace fits one chunk of output (written at the end), the long one spans many
if [ -w /dev/full ]; then
	for ft in traces/hand-modes.trace traces/long-session.trace; do
		"$G" replay --headless --joints all "$ft" > /dev/full 2> "$T/err"; rc=$?
		check "replay --headless $ft > /dev/full: exit 1, 'write failed'" \
		    '[ $rc -eq 1 ] && grep -qx "glovepup replay: standard output: write failed" "$T/err"'
	done
else
	echo "ok - replay --headless > /dev/full # SKIP /dev/full is not writable here"
fi
LC_ALL=de_DE.UTF-8 "$G" replay --headless --joints all "$tr" > "$T/c.jsonl" 2>/dev/null
check "output does not depend on the locale" 'cmp -s "$T/a.jsonl" "$T/c.jsonl"'
"$G" replay --headless --joints RightHand,Hips "$tr" | head -n 1 > "$T/j.jsonl"
check "--joints NAME,... selects joints in the given order" \
    'grep -q "\"joints\":{\"RightHand\":\[[-0-9.,]*\],\"Hips\":\[0,0.937711,0\]}}$" "$T/j.jsonl"'
check "--joints defaults to none" \
    '"$G" replay --headless "$tr" | head -n 1 | grep -q "\"joints\":{}}$"'
check "--heading ends every frame with the heading in degrees, after joints" \
    '"$G" replay --headless --heading --joints Hips "$top/traces/walk-turn.trace" |
     sed -n "300p" | grep -q "\"joints\":{\"Hips\":\[[-0-9.,]*\]},\"heading\":83.5[0-9]*}$"'
out=$("$G" replay --headless --output none "$tr"); rc=$?
check "--output none prints nothing and exits 0" '[ $rc -eq 0 ] && [ -z "$out" ]'
"$G" replay --headless --joints Tail "$tr" > /dev/null 2> "$T/err"; rc=$?
check "--joints with an unknown joint: exit 2 and its name" \
    '[ $rc -eq 2 ] && grep -q "unknown joint name .Tail." "$T/err"'
"$G" replay --headless --output xml "$tr" > /dev/null 2>&1; rc=$?
check "--output xml is a usage error" '[ $rc -eq 2 ]'
"$G" replay --help > "$T/help"; rc=$?
check "replay --help" '[ $rc -eq 0 ] && grep -q "^usage: glovepup replay" "$T/help"'

# --- test ---------------------------------------------------------------------------
"$G" test traces/hand-modes.trace > "$T/out" 2>&1; rc=$?
check "test: passing trace exits 0 with 'N passed, 0 failed'" \
    '[ $rc -eq 0 ] && tail -n 1 "$T/out" | grep -Eq "^[0-9]+ passed, 0 failed$"'
check "test: one line per file" 'grep -q "^traces/hand-modes.trace: ok, 16 assertions$" "$T/out"'
{
	sed -n '1p' traces/motion-step-right.trace
	echo "@expect 1.5 control=waist"
	echo "@expect 1.5 joint.RightHand=0,0,0~0.01 L=none"
	grep -v '^@\|^#\|^glovepup' traces/motion-step-right.trace
} > "$T/fail.trace"
"$G" test "$T/fail.trace" > "$T/out" 2>&1; rc=$?
check "test: a failed assertion exits 1" '[ $rc -eq 1 ]'
check "test: failure message 'FILE:LINE: t=1.500: expected control=waist, got motion'" \
    'grep -qx "$T/fail.trace:2: t=1.500: expected control=waist, got motion" "$T/out"'
check "test: position failure gives the actual vector and the distance" \
    'grep -Eq "^$T/fail.trace:3: t=1.500: expected joint.RightHand=0,0,0~0.01, got -?[0-9.]+,-?[0-9.]+,-?[0-9.]+ \(distance [0-9.]+\)$" "$T/out"'
check "test: summary counts assertions" 'tail -n 1 "$T/out" | grep -qx "1 passed, 2 failed"'
"$G" test traces/hand-modes.trace "$T/fail.trace" tests/traces/bad/unknown-hand.trace \
    > "$T/out" 2> "$T/err"; rc=$?
check "test: an unreadable trace among others exits 2" '[ $rc -eq 2 ]'
check "test: ... and still reports the others" \
    'grep -q "^traces/hand-modes.trace: ok" "$T/out" && grep -q "fail.trace: FAILED, 2 of 3" "$T/out"'
"$G" test "$T/missing.trace" > /dev/null 2> "$T/err"; rc=$?
check "test: a missing file exits 2 naming it" \
    '[ $rc -eq 2 ] && grep -q "missing.trace: No such file or directory" "$T/err"'

# a directory operand: its *.trace files in name order, not its subdirectories
mkdir -p "$T/dir/sub.trace" "$T/dir/deeper" "$T/empty"
cp traces/hand-modes.trace "$T/dir/b.trace"
cp traces/motion-walk.trace "$T/dir/a.trace"
cp traces/motion-jump.trace "$T/dir/deeper/c.trace"
echo "not a trace" > "$T/dir/notes.txt"
"$G" test -j 1 "$T/dir" > "$T/dir.out" 2>&1; rc=$?
"$G" test -j 1 "$T/dir/a.trace" "$T/dir/b.trace" > "$T/files.out" 2>&1
check "test DIR: exit 0, the same output as its *.trace files named in order" \
    '[ $rc -eq 0 ] && cmp -s "$T/dir.out" "$T/files.out" && grep -q "^$T/dir/a.trace: ok" "$T/dir.out"'
"$G" test -j 2 "$T/dir/" > "$T/dir2.out" 2>&1
check "test DIR/ with -j 2: the same paths and output" 'cmp -s "$T/dir2.out" "$T/files.out"'
"$G" test "$T/empty" traces/hand-modes.trace > "$T/out" 2> "$T/err"; rc=$?
check "test on a directory with no *.trace: exit 2 before testing anything, naming it" \
    '[ $rc -eq 2 ] && [ ! -s "$T/out" ] && grep -qx "glovepup test: $T/empty: a directory with no \*.trace file in it" "$T/err"'

# --- malformed traces: every error of docs/trace-format.md §6, FILE:LINE:COLUMN: message, exit 2 ----
while IFS='|' read -r name want; do
	[ -n "$name" ] || continue
	f=tests/traces/bad/$name.trace
	"$G" test "$f" > /dev/null 2> "$T/err"; rc=$?
	if [ $rc -eq 2 ] && grep -qF "$f:$want" "$T/err"; then
		ok "malformed: $name"
	else
		nok "malformed: $name (exit $rc: $(head -c 300 "$T/err"))"
	fi
	"$G" replay --headless "$f" > /dev/null 2>&1
	check "malformed: $name also fails replay with exit 2" '[ $? -eq 2 ]'
done <<'LIST'
field-count|2:31: wrong field count: 12 fields
unknown-hand|2:3: unknown hand 'X' (expected L or R)
bend-range|2:26: index bend 1.2 outside [0, 1]
time-backwards|3:1: time going backwards: 0.5 is before the previous sample's 1 (line 2)
unknown-directive|2:1: unknown directive '@expext'
unknown-config-key|2:9: unknown key 'fingers.bend_onn' (did you mean 'fingers.bend_on'?)
malformed-assertion|3:21: malformed assertion 'control=wiast'
unknown-joint|3:19: unknown joint name 'RightHnad' (did you mean 'RightHand'?)
overlong-line|2:4097: line too long (the limit is 4096 bytes)
version-2|1:16: trace version 2 is newer than this glovepup (reads version 1)
missing-first-line|1:1: not a glovepup trace: the first line must be exactly 'glovepup-trace 1'
truncated|3:23: truncated file: the last line ends without a newline
binary-nul|2:11: binary data: NUL byte
binary-utf8|2:6: binary data: invalid UTF-8 byte 0xe9
nan|2:7: y: NaN and infinity are not allowed
LIST
# a program given as a trace: its first "line" is longer than the limit, but it is binary
{ printf '\177ELF\002\001\001'; head -c 6000 /dev/zero; } > "$T/prog.bin"
"$G" replay --headless "$T/prog.bin" > /dev/null 2> "$T/err"; rc=$?
check "a binary file as a trace: exit 2, 'binary data' at 1:1, not 'line too long'" \
    '[ $rc -eq 2 ] && grep -qx "glovepup replay: $T/prog.bin:1:1: binary data: control character 0x7f (a trace is UTF-8 text)" "$T/err"'
{ printf 'glovepup-trace 1\n#'; head -c 5000 /dev/zero | tr '\0' 'x'; echo; } > "$T/long.trace"
"$G" replay --headless "$T/long.trace" > /dev/null 2> "$T/err"; rc=$?
check "an overlong text line is still 'line too long'" \
    '[ $rc -eq 2 ] && grep -q "long.trace:2:4097: line too long" "$T/err"'

# --- record -----------------------------------------------------------------------------
"$G" record -o "$T/rec.trace" --source trace:traces/hand-modes.trace --speed 0 2> "$T/err"
rc=$?
check "record --source trace: re-records a trace (exit 0)" '[ $rc -eq 0 ]'
grep -v '^@\|^#\|^$' traces/hand-modes.trace | sed 1d > "$T/want"
grep -v '^@\|^#' "$T/rec.trace" | sed 1d > "$T/got"
check "record writes the same samples back" 'cmp -s "$T/want" "$T/got"'
check "the recording starts with the header and a @meta line" \
    '[ "$(sed -n 1p "$T/rec.trace")" = "glovepup-trace 1" ] && sed -n 2p "$T/rec.trace" | grep -q "^@meta source=trace "'

"$G" record -o /dev/full --source trace:traces/hand-modes.trace --speed 0 2> "$T/err"; rc=$?
check "record to /dev/full: exit 1 and 'No space left on device'" \
    '[ $rc -eq 1 ] && grep -qx "glovepup record: /dev/full: No space left on device" "$T/err"'

# a file size limit stands in for a full disk: writes past 8 KiB fail with EFBIG
( ulimit -f 16; exec "$G" record -o "$T/full.trace" --source trace:traces/one-leg.trace \
    --speed 0 ) 2> "$T/err"; rc=$?
size=$(wc -c < "$T/full.trace" | tr -d ' ')
check "record hitting a size limit: exit 1 with a clear error" \
    '[ $rc -eq 1 ] && grep -q "glovepup record: $T/full.trace: File too large" "$T/err"'
check "... the file is cut at the last complete line and stays valid" \
    '[ "$size" -le 8192 ] && [ "$size" -gt 1000 ] && [ "$(tail -c 1 "$T/full.trace" | od -An -c | tr -d " ")" = "\n" ] && "$G" replay --headless --output none "$T/full.trace"'

# a small tmpfs is a real full disk (needs mount rights; skipped otherwise)
mkdir -p "$T/mnt"
if mount -t tmpfs -o size=12k tmpfs "$T/mnt" 2>/dev/null; then
	"$G" record -o "$T/mnt/r.trace" --source trace:traces/one-leg.trace --speed 0 2> "$T/err"
	rc=$?
	check "record on a full tmpfs: exit 1, ENOSPC, a valid file" \
	    '[ $rc -eq 1 ] && grep -q "No space left on device" "$T/err" && "$G" replay --headless --output none "$T/mnt/r.trace"'
	umount "$T/mnt"
else
	ok "record on a full tmpfs # SKIP cannot mount a tmpfs here"
fi

for sig in INT TERM HUP; do
	rm -f "$T/sig.trace"
	"$G" record -o "$T/sig.trace" --source trace:traces/motion-walk.trace 2> "$T/err" &
	pid=$!
	# until 21 samples are in the take (FILE.part while it records), however long that takes
	j=0
	while [ "$(cat "$T/sig.trace.part" "$T/sig.trace" 2>/dev/null | grep -c '^[0-9]')" -le 20 ] &&
	    kill -0 $pid 2>/dev/null && [ $j -lt 300 ]; do
		sleep 0.1; j=$((j + 1))
	done
	kill -$sig $pid
	wait $pid; rc=$?
	n=$(grep -c '^[0-9]' "$T/sig.trace")
	check "record stops cleanly on SIG$sig (exit 0, valid file, samples kept)" \
	    '[ $rc -eq 0 ] && [ "$n" -gt 20 ] && grep -q "stopped by a signal" "$T/err" && "$G" replay --headless --output none "$T/sig.trace"'
done

# the P5 source with no glove plugged in: a valid, empty recording
if "$G" record -o "$T/p5.trace" --source p5 --duration 0.3 2> "$T/err"; then
	check "record --source p5 without a glove leaves a valid trace" \
	    '"$G" replay --headless --output none "$T/p5.trace" && sed -n 2p "$T/p5.trace" | grep -q "^@meta source=p5 "'
else
	ok "record --source p5 # SKIP the P5 source cannot open here: $(head -c 200 "$T/err")"
fi

"$G" record --source trace:traces/one-leg.trace > /dev/null 2>&1
check "record without -o is a usage error" '[ $? -eq 2 ]'
"$G" record -o "$T/x.trace" --source kinect > /dev/null 2>&1
check "record with an unknown source is a usage error" '[ $? -eq 2 ]'

# --- the man page's examples ---------------------------------------------------------
man=man/glovepup-trace.5
sed -n '/^\.Sh EXAMPLES/,/^\.Sh /p' "$man" | sed -n 's/^\.Dl \$ //p' > "$T/examples"
check "the man page has examples" '[ "$(wc -l < "$T/examples" | tr -d " ")" -ge 3 ]'
sed -n '/^\.Sh EXAMPLES/,/^\.Sh /p' "$man" | sed -n '/^\.Bd -literal/,/^\.Ed/p' | \
    sed '/^\.Bd/d; /^\.Ed/d; s/\\e/\\/g; s/^\\&//' > "$T/example.trace"
(cd "$T" && "$G" test example.trace > ex.out 2>&1); rc=$?
check "the man page's example trace passes glovepup test" '[ $rc -eq 0 ]'
i=0
while read -r cmd; do
	i=$((i + 1))
	(cd "$top" && GLOVEPUP_BIN=$G sh -c "$(echo "$cmd" | sed "s|^glovepup |\"\$GLOVEPUP_BIN\" |; s|example.trace|$T/example.trace|g; s|session.trace|$T/session.trace|g")" \
	    > "$T/ex$i.out" 2>&1 < /dev/null)
	rc=$?
	check "man page example $i runs: $cmd" '[ $rc -eq 0 ]'
done < "$T/examples"
