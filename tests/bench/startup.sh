#!/bin/sh
# startup.sh BUILDDIR - issue 18's start-up and trace-reading counts (make bench), by
# callgrind, which counts instructions the same on a busy machine as on an idle one:
#   the model load (character, key postures, every clip of the motion table) with the
#   prepared-data cache warm (the target) and without a cache (for comparison), and
#   the instructions per frame of reading the long trace.
# The cache is a directory of its own, warmed under valgrind first (the libraries
# valgrind loads are part of an entry's key).  Whole-process times: bench_start.
set -u
B=${1:-build/rel}
G=$B/glovepup
top=$(cd "$(dirname "$0")/../.." && pwd)
LONG=${GLOVEPUP_BENCH_TRACE:-$top/traces/long-session.trace}
if ! command -v valgrind >/dev/null 2>&1; then
	echo "startup: SKIP (valgrind is not installed)"
	exit 0
fi
if [ ! -x "$G" ]; then
	echo "startup: no $G"
	exit 1
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-startup.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
# under valgrind /proc/self/exe names valgrind: name the data directory outright
GLOVEPUP_DATADIR=${GLOVEPUP_DATADIR:-$top/data}
export GLOVEPUP_DATADIR
printf 'glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n0 R 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' \
    > "$tmp/one.trace"
: > "$tmp/nocache"

# instructions inside FUNCTION (and what it calls) for one replay of TRACE
count() { # FUNCTION TRACE XDG_CACHE_HOME
	XDG_CACHE_HOME=$3 valgrind --tool=callgrind --toggle-collect="$1" \
	    --callgrind-out-file="$tmp/cg" "$G" replay --headless --output none "$2" \
	    >/dev/null 2>"$tmp/log" || { cat "$tmp/log" >&2; echo 0; return; }
	sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg" | head -n 1
}

count ctl_model_load_cached "$tmp/one.trace" "$tmp/cache" >/dev/null  # warm it
warm=$(count ctl_model_load_cached "$tmp/one.trace" "$tmp/cache")
cold=$(count ctl_model_load_cached "$tmp/one.trace" "$tmp/nocache")
whole=$(XDG_CACHE_HOME=$tmp/cache valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" \
    "$G" replay --headless --output none "$tmp/one.trace" >/dev/null 2>&1 &&
    sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg" | head -n 1)
parse=$(count trace_load "$LONG" "$tmp/cache")
frames=$(awk '/^[0-9]/ { if ($1 != last) n++; last = $1 } END { print n + 0 }' "$LONG")
echo "model load (character, postures, $(ls "$tmp/cache/glovepup" | wc -l | tr -d ' ') cache" \
    "entries): $warm instructions with the cache warm, $cold without a cache"
echo "replay of a one-frame trace, whole process: ${whole:-?} instructions (cache warm)"
echo "reading $(basename "$LONG"): $parse instructions, $frames frames"
echo "target startup.model_load $warm <= 3000000 instructions"
# the trace reader's share of target 3 (400k frames/s as a whole process): 2.5k a frame
awk -v p="$parse" -v f="$frames" 'BEGIN { if (f > 0 && p > 0) printf "replay.trace_parse " \
    "%.0f instructions/frame (10.4k before issue 18)\ntarget replay.trace_parse %.0f <= " \
    "2500 instructions/frame\n", p / f, p / f
    else print "target replay.trace_parse - <= 2500 instructions/frame" }'
[ "$warm" -gt 0 ] && [ "$cold" -gt 0 ]
