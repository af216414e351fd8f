#!/bin/sh
# SPDX-License-Identifier: MIT
# startup.sh BUILDDIR - issue 18's and 25's start-up and trace-reading counts (make bench),
# by callgrind, which counts instructions the same on a busy machine as on an idle one:
#   the one-frame start, `glovepup replay --headless --output none` of a one-frame trace
#   as a whole process, with an empty $XDG_CACHE_HOME (cold) and again after it (warm):
#   the model comes from the built-in data, so the two must be equal (target: 2M);
#   the model load alone within it; and the instructions per frame of reading the long
#   trace.  Whole-process times: bench_start.
set -u
B=${1:-build/rel}
G=$B/glovepup
top=$(cd "$(dirname "$0")/../.." && pwd)
LONG=${GLOVEPUP_BENCH_TRACE:-$top/traces/long-session.trace}
if ! command -v valgrind >/dev/null 2>&1; then
	echo "startup: SKIP (valgrind is not installed)"
	echo "target startup.one_frame - <= 2000000 instructions"
	exit 0
fi
if [ ! -x "$G" ]; then
	echo "startup: no $G"
	exit 1
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-startup.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
# the built-in data, not a data directory's files (GLOVEPUP_DATADIR would stand for them)
unset GLOVEPUP_DATADIR
mkdir "$tmp/cache"
printf 'glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n0 R 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' \
    > "$tmp/one.trace"

# instructions of one replay of TRACE (inside FUNCTION and what it calls when given)
count() { # TRACE [FUNCTION]
	XDG_CACHE_HOME=$tmp/cache valgrind --tool=callgrind ${2:+--toggle-collect="$2"} \
	    --callgrind-out-file="$tmp/cg" "$G" replay --headless --output none "$1" \
	    >/dev/null 2>"$tmp/log" || { cat "$tmp/log" >&2; echo 0; return; }
	sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg" | head -n 1
}

cold=$(count "$tmp/one.trace")
warm=$(count "$tmp/one.trace")
written=$(find "$tmp/cache" -mindepth 1 | wc -l | tr -d ' ')
model=$(count "$tmp/one.trace" ctl_model_load_default)
parse=$(count "$LONG" trace_load)
frames=$(awk '/^[0-9]/ { if ($1 != last) n++; last = $1 } END { print n + 0 }' "$LONG")
same=$([ "$cold" = "$warm" ] && echo "cold = warm" || echo "cold $cold, warm $warm: NOT equal")
echo "one-frame start, whole process: $cold instructions ($same; $written files written" \
    "under XDG_CACHE_HOME)"
echo "model load (character, postures, every clip from the built-in data): $model instructions"
echo "reading $(basename "$LONG"): $parse instructions, $frames frames"
echo "target startup.one_frame $cold <= 2000000 instructions"
# the trace reader's share of target 3 (400k frames/s as a whole process): 2.5k a frame
awk -v p="$parse" -v f="$frames" 'BEGIN { if (f > 0 && p > 0) printf "replay.trace_parse " \
    "%.0f instructions/frame (10.4k before issue 18)\ntarget replay.trace_parse %.0f <= " \
    "2500 instructions/frame\n", p / f, p / f
    else print "target replay.trace_parse - <= 2500 instructions/frame" }'
[ "$cold" -gt 0 ] && [ "$cold" = "$warm" ] && [ "$written" -eq 0 ]
