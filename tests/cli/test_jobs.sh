#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/test_jobs.sh - `glovepup test -j N`: the output (standard output, standard
# error, both into one file) and the exit status are those of -j 1 for any N, over passing,
# failing, unchecked and malformed traces; bad -j values; a worker that crashes costs only
# its own trace; SIGINT, SIGTERM and SIGHUP leave no worker behind; many more traces than
# workers.
set -u
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/test_jobs
top=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$T"
mkdir -p "$T/t"
cd "$top" || exit 2

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { if eval "$2"; then ok "$1"; else nok "$1"; fi; }

# Traces that fail: an assertion changed, one moved past the end (checked on the last
# frame, where it fails), one with no @expect at all.
sed 's/^@expect 0.3 control=position/@expect 0.3 control=waist/' traces/hand-modes.trace \
    > "$T/t/hand-modes-fails.trace"
awk '!d && /^@expect / { $2 = "15"; d = 1 } { print }' traces/walk-turn.trace \
    > "$T/t/never.trace"
grep -v '^@expect' traces/one-leg.trace > "$T/t/unchecked.trace"
check "the failing copies differ from their originals" \
    '! cmp -s traces/hand-modes.trace "$T/t/hand-modes-fails.trace" &&
     ! cmp -s traces/walk-turn.trace "$T/t/never.trace"'
set -- traces/*.trace "$T/t/hand-modes-fails.trace" tests/traces/*.trace \
    tests/traces/bad/*.trace "$T/t/never.trace" "$T/t/missing.trace" "$T/t/unchecked.trace" \
    traces/hand-modes.trace

# run NAME ARGS...: stdout, stderr, both together and the status of `glovepup test ARGS`
run() {
	name=$1; shift
	"$G" test "$@" > "$T/$name.out" 2> "$T/$name.err"
	echo $? > "$T/$name.rc"
	"$G" test "$@" > "$T/$name.both" 2>&1
	echo $? >> "$T/$name.rc"
}
same() { # NAME1 NAME2: every output and status equal
	for x in out err both rc; do
		cmp -s "$T/$1.$x" "$T/$2.$x" || return 1
	done
}

run j1 -j 1 "$@"
check "-j 1: exit status 2 (a malformed trace), printed twice alike" \
    '[ "$(tr "\n" " " < "$T/j1.rc")" = "2 2 " ]'
check "-j 1: failures, errors and the summary are all there" \
    'grep -q "^$T/t/hand-modes-fails.trace:[0-9]*: t=[0-9.]*: expected control=waist" "$T/j1.out" &&
     grep -q "^$T/t/never.trace:[0-9]*: t=15.000: expected" "$T/j1.out" &&
     grep -q "nothing checked" "$T/j1.out" &&
     grep -q "^tests/traces/bad/nan.trace: error$" "$T/j1.out" &&
     grep -q "missing.trace" "$T/j1.err" &&
     tail -n 1 "$T/j1.out" | grep -Eq "^[0-9]+ passed, [1-9][0-9]* failed$"'
for j in 2 4 16; do
	run "j$j" -j "$j" "$@"
	check "-j $j: standard output, standard error, both in one file and the status are -j 1's" \
	    'same j1 j$j'
done
run jdef "$@"
check "no -j (one worker per processor): the same as -j 1" 'same j1 jdef'
run jlong --jobs=2 "$@"
check "--jobs=2: the same as -j 1" 'same j1 jlong'

# only failing assertions: status 1 both ways
run f1 -j 1 "$T/t/hand-modes-fails.trace" traces/walk-turn.trace "$T/t/never.trace"
run f2 -j 2 "$T/t/hand-modes-fails.trace" traces/walk-turn.trace "$T/t/never.trace"
check "failing assertions: status 1 with -j 1 and -j 2, same output" \
    '[ "$(head -n 1 "$T/f1.rc")" = 1 ] && same f1 f2'

# the model's warnings, on standard error, stay with their trace
cp -R data "$T/data"
n=$(sed -n 's/^Frames: *//p' "$T/data/motions/duck.bvh")
sed "s/^Frames: .*/Frames: $((n + 1))/" data/motions/duck.bvh > "$T/data/motions/duck.bvh"
GLOVEPUP_DATADIR=$T/data run w1 -j 1 traces/hand-modes.trace tests/traces/bad/nan.trace \
    traces/one-leg.trace
GLOVEPUP_DATADIR=$T/data run w3 -j 3 traces/hand-modes.trace tests/traces/bad/nan.trace \
    traces/one-leg.trace
check "a model warning per trace, the same with -j 3 as with -j 1" \
    '[ "$(grep -c "warning: motion duck" "$T/w1.err")" -eq 2 ] && same w1 w3'

# bad -j values: a clear message, status 2, nothing tested
for v in 0 -1 abc 2x "" 257 99999999999999999999 1.5 nan 0x2; do
	"$G" test -j "$v" traces/hand-modes.trace > "$T/bad.out" 2> "$T/bad.err"; rc=$?
	check "-j '$v' is refused with status 2 and a message naming -j" \
	    '[ $rc -eq 2 ] && [ ! -s "$T/bad.out" ] &&
	     grep -q "^glovepup test: -j must be a whole number of processes from 1 to 256, not '"'$v'"'$" "$T/bad.err"'
done
"$G" test traces/hand-modes.trace -j > /dev/null 2> "$T/bad.err"; rc=$?
check "-j without a value: status 2, one line: -j (--jobs) needs a value" '[ $rc -eq 2 ] && [ "$(wc -l < "$T/bad.err")" -eq 1 ] && grep -q "^glovepup test: -j (--jobs) needs a value; see '"'"'glovepup help test'"'"'$" "$T/bad.err"'
"$G" test -j 256 traces/hand-modes.trace > /dev/null; rc=$?
check "-j 256 (the most) is taken" '[ $rc -eq 0 ]'

# children PID: the processes whose parent is PID
children() {
	# cat goes on past a process that ended meanwhile (awk would stop at it)
	cat /proc/[0-9]*/stat 2>/dev/null | awk -v p="$1" '$4 == p { print $1 }'
}
NL=16
i=0
while [ $i -lt $NL ]; do
	cp traces/long-session.trace "$T/t/long$i.trace"
	i=$((i + 1))
done

# A worker killed by a signal while it tests a trace: that trace is an error with a message
# saying so, a new worker takes over, the others are reported as usual.  SIGABRT stands for
# a crash: AddressSanitizer (make check SANITIZE=1) turns a SIGSEGV into an exit status.  Which trace is hit
# depends on timing, so only the counts are checked; a kill that lands between two traces
# costs none, and the run is tried again.
attempt=0
hit=""
while [ $attempt -lt 3 ]; do
	"$G" test -j 2 "$T"/t/long*.trace > "$T/crash.out" 2> "$T/crash.err" &
	P=$!
	hit=""
	tries=0
	while [ -z "$hit" ] && [ $tries -lt 400 ] && kill -0 $P 2>/dev/null; do
		for c in $(children $P); do
			kill -ABRT "$c" 2>/dev/null && { hit=$c; break; }
		done
		[ -n "$hit" ] || sleep 0.01
		tries=$((tries + 1))
	done
	wait $P; rc=$?
	[ -n "$hit" ] && grep -q ": error$" "$T/crash.out" && break
	attempt=$((attempt + 1))
done
if [ -z "$hit" ]; then
	ok "a crashed worker # SKIP no worker was caught running to kill"
else
	check "a crashed worker: status 1, one trace an error, the other $((NL - 1)) ok" \
	    '[ $rc -eq 1 ] && [ "$(grep -c ": error$" "$T/crash.out")" -eq 1 ] &&
	     [ "$(grep -c ": ok, 400 assertions$" "$T/crash.out")" -eq $((NL - 1)) ] &&
	     tail -n 1 "$T/crash.out" | grep -q "^$((400 * (NL - 1))) passed, 0 failed$"'
	check "a crashed worker: the message names the trace and the signal" \
	    'grep -Eq "^glovepup test: $T/t/long[0-9]+.trace: the process testing it was killed by signal 6 \(.*\); nothing of it is counted$" "$T/crash.err"'
	check "a crashed worker: the other lines are -j 1's" \
	    'grep -v ": error$" "$T/crash.out" | sed "\$d" > "$T/crash.rest" &&
	     "$G" test -j 1 "$T"/t/long*.trace | grep -v "^$(sed -n "s/: error$//p" "$T/crash.out"):" |
	         sed "\$d" | cmp -s - "$T/crash.rest"'
fi

# A signal to glovepup test: the workers are stopped and reaped before it dies of the
# signal, and what it printed is the start of -j 1's output.  stdbuf (coreutils) lets the
# test see the reports as they are printed, so the signal comes after two of the 16 (its
# preloaded library is not the first, which AddressSanitizer must be told to accept).
ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0
export ASAN_OPTIONS
"$G" test -j 1 "$T"/t/long*.trace > "$T/full.out"
sed '$d' "$T/full.out" > "$T/reports"
for s in INT TERM HUP; do
	: > "$T/sig.out"
	# an asynchronous command of sh ignores SIGINT; perl (essential in Debian) restores it
	if [ $s = INT ]; then
		if ! command -v perl > /dev/null 2>&1; then
			ok "SIGINT # SKIP perl is absent"
			continue
		fi
		perl -e '$SIG{INT} = "DEFAULT"; exec @ARGV or exit 127' \
		    stdbuf -oL "$G" test -j 2 "$T"/t/long*.trace > "$T/sig.out" 2> "$T/sig.err" &
	else
		stdbuf -oL "$G" test -j 2 "$T"/t/long*.trace > "$T/sig.out" 2> "$T/sig.err" &
	fi
	P=$!
	# wait until some reports are out (stdbuf makes standard output line-buffered, so
	# they show), then take the workers' list
	tries=0
	while [ $tries -lt 3000 ] && kill -0 $P 2>/dev/null &&
	    [ "$(wc -l < "$T/sig.out" | tr -d ' ')" -lt 2 ]; do
		sleep 0.02
		tries=$((tries + 1))
	done
	kids=$(children $P | tr '\n' ' ')
	kill -$s $P
	wait $P; rc=$?
	left=""
	for c in $kids; do
		kill -0 "$c" 2>/dev/null && left="$left $c"
	done
	n=$(wc -l < "$T/sig.out" | tr -d ' ')
	check "SIG$s: glovepup test dies of it, leaving no worker (had: $kids; left:$left)" \
	    '[ -n "$kids" ] && [ $rc -gt 128 ] && [ "$(kill -l $rc)" = $s ] && [ -z "$left" ]'
	check "SIG$s: the $n lines printed (2 or more) are the start of -j 1's reports" \
	    '[ $n -ge 2 ] && head -n "$n" "$T/reports" | cmp -s - "$T/sig.out"'
done
rm -rf "$T"
