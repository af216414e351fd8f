#!/bin/sh
# SPDX-License-Identifier: MIT
# demo_trace.sh - the generated traces.  The demo trace `glovepup demo` loops: it is
# tools/demotrace.c's output, it parses, and its @expect lines (every control family, hand
# mode, active leg, motion, backward playback and arm-over-walk) hold with the default
# configuration.  The long trace traces/long-session.trace is tools/tracegen.c's output
# (make long-trace), twice in a row, and expects something of every 20 s repeat
# (tests/run checks its @expect lines with the other traces).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}
tool=$(dirname "$G")/tools/demotrace
export GLOVEPUP_DATADIR="$top/data"
if [ -x "$tool" ]; then
	"$tool" > "$T/demo.trace"
	if cmp -s "$T/demo.trace" "$top/data/demo.trace"; then
		echo "ok - data/demo.trace is tools/demotrace.c's output"
	else
		echo "not ok - data/demo.trace differs from tools/demotrace.c's output (regenerate it)"
	fi
else
	echo "ok - demo trace regeneration # SKIP $tool was not built"
fi
out=$("$G" test "$top/data/demo.trace" 2>&1)
rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q ' 0 failed'; then
	echo "ok - the demo reaches every mode and motion ($(echo "$out" | tail -n 1))"
else
	echo "not ok - the demo no longer reaches every mode and motion:"
	echo "$out" | sed 's/^/    /'
fi
for m in step_right step_left step_back jump duck walk; do
	if grep -q "^@expect .*motion=$m" "$top/data/demo.trace"; then
		echo "ok - the demo expects motion $m"
	else
		echo "not ok - the demo does not expect motion $m"
	fi
done

gen=$(dirname "$G")/tools/tracegen
long=$top/traces/long-session.trace
if [ -x "$gen" ]; then
	"$gen" 320 > "$T/long.1" && "$gen" 320 > "$T/long.2"
	if cmp -s "$T/long.1" "$long" && cmp -s "$T/long.1" "$T/long.2"; then
		echo "ok - traces/long-session.trace regenerates byte-identically"
	else
		echo "not ok - traces/long-session.trace differs from tools/tracegen's output (make long-trace, then commit)"
	fi
else
	echo "ok - long trace regeneration # SKIP $gen was not built"
fi
# 16 repeats of the routine, each with a walk and a jump expected
for m in walk jump; do
	n=$(grep -c "^@expect .*motion=$m" "$long")
	if [ "$n" -eq 16 ]; then
		echo "ok - the long trace expects motion $m in each of its 16 repeats"
	else
		echo "not ok - the long trace expects motion $m in $n repeats, not 16"
	fi
done
