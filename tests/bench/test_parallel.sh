#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/bench/test_parallel.sh BUILDDIR - wall time of `glovepup test` with -j 1 and -j 2
# over 200 trace files, each a copy of a committed trace (traces/*.trace taken in turn, so
# long-session.trace is among them about 8 times), put in a temporary directory: the
# median of RUNS runs each, and the speedup.  The outputs of every run must be byte-identical
# (and are compared), so the figure is for the same work.  Issue 18 asks for the figures,
# not a limit, so no target line is printed.
#   BENCH_PAR_COPIES  trace files (200)        BENCH_PAR_RUNS  runs per -j (5)
set -u
B=${1:-build/rel}
top=$(cd "$(dirname "$0")/../.." && pwd)
G=$top/$B/glovepup
COPIES=${BENCH_PAR_COPIES:-200}
RUNS=${BENCH_PAR_RUNS:-5}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-parbench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM
export GLOVEPUP_DATADIR="$top/data"

set -- "$top"/traces/*.trace
if [ ! -f "$1" ]; then
	echo "test_parallel: no traces in $top/traces"
	exit 1
fi
mkdir "$tmp/t"
i=0
while [ $i -lt "$COPIES" ]; do
	[ $# -eq 0 ] && set -- "$top"/traces/*.trace
	cp "$1" "$tmp/t/$(printf '%04d' $i)-$(basename "$1")"
	shift
	i=$((i + 1))
done

# the CPU seconds (user + system) the shell's children have used so far, from `times`
# (run here, not in a subshell, whose children are not these), into $tmp/cpu
cpu() {
	times > "$tmp/times"
	tail -n 1 "$tmp/times" | awk '{ s = 0; for (i = 1; i <= 2; i++) { split($i, a, "m")
		s += a[1] * 60 + substr(a[2], 1, length(a[2]) - 1) } printf "%.3f\n", s }' > "$tmp/cpu"
}
# secs J RUN: one timed run with -j J: wall seconds, then CPU seconds, appended to $tmp/jJ
# and $tmp/cJ; its output in $tmp/out.J.RUN
secs() {
	cpu; c0=$(cat "$tmp/cpu") t0=$(date +%s.%N)
	"$G" test -j "$1" "$tmp"/t/*.trace > "$tmp/out.$1.$2" 2>&1
	echo $? >> "$tmp/out.$1.$2"
	t1=$(date +%s.%N)
	cpu; c1=$(cat "$tmp/cpu")
	echo "$t0 $t1" | awk '{ printf "%.3f\n", $2 - $1 }' >> "$tmp/j$1"
	echo "$c0 $c1" | awk '{ printf "%.3f\n", $2 - $1 }' >> "$tmp/c$1"
}

echo "== glovepup test over $COPIES copies of the committed traces, median of $RUNS runs ($(getconf _NPROCESSORS_ONLN 2>/dev/null || echo "?") processors online, load average $(cut -d' ' -f1 /proc/loadavg 2>/dev/null))"
r=1
: > "$tmp/j1" && : > "$tmp/j2" && : > "$tmp/c1" && : > "$tmp/c2"
while [ $r -le "$RUNS" ]; do
	# interleaved, so a change in the machine's load falls on both
	secs 1 $r
	secs 2 $r
	r=$((r + 1))
done
status=0
for f in "$tmp"/out.*; do
	if ! cmp -s "$tmp/out.1.1" "$f"; then
		echo "  test_parallel: the output of $(basename "$f") differs from -j 1's"
		status=1
	fi
done
median() {
	sort -n "$1" | awk '{ v[NR] = $1 } END { printf "%.3f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
m1=$(median "$tmp/j1") m2=$(median "$tmp/j2")
echo "$m1 $m2 $(median "$tmp/c1") $(median "$tmp/c2")" | awk '{
	printf "  -j 1 %8.3f s wall (%.3f s CPU)\n  -j 2 %8.3f s wall (%.3f s CPU)\n", $1, $3, $2, $4
	printf "  speedup %.2fx (a machine busy with other work gives less than its processors)\n", $1 / $2 }'
echo "  (wall times of the runs, -j 1: $(tr '\n' ' ' < "$tmp/j1")- -j 2: $(tr '\n' ' ' < "$tmp/j2" | sed 's/ $//'))"
exit $status
