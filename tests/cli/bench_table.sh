#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/bench_table.sh - tests/bench/run's table of targets: the "target NAME VALUE OP
# LIMIT UNIT" lines of benchmark binaries and scripts (fakes here) are collected, each
# figure listed beside its target, shortfalls and malformed lines flagged, the callgrind
# targets without a count listed as not measured, and the status is 1 when anything falls
# short, 0 when all is met.  "wall" lines (wall-clock figures) are listed beside their
# references and never change the status; a target on a wall-clock unit is malformed.
set -u
T=${TESTS_TMP:?}/bench_table
top=$(cd "$(dirname "$0")/../.." && pwd)
[ -n "${KEEP:-}" ] || rm -rf "$T"
mkdir -p "$T/pass/bench" "$T/short/bench" "$T/sh"
cd "$top" || exit 2

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { if eval "$2"; then ok "$1"; else nok "$1"; fi; }

# fake BUILDDIR/bench/NAME printing LINES (no --modes: nothing for callgrind to count)
fake() { # builddir name lines
	printf '#!/bin/sh\n[ "${1:-}" = --modes ] && exit 1\ncat <<"END"\n%s\nEND\n' "$3" \
	    > "$1/bench/$2"
	chmod +x "$1/bench/$2"
}
fake "$T/pass" bench_a 'a table line of its own
target startup.model_load 2700000 <= 3000000 instructions
  wall replay.process 410000.5 >= 400000 frames/s'
fake "$T/pass" bench_b 'target tui.still.bytes_per_frame 0 <= 0 B/frame
target odd.strict 9 < 10 things
target odd.above 11 > 10 things
target tui.kb_per_s_at_60fps 7.5 <= 8 KB/s
wall core.fk50 2500 <= 1000 ns'
cp "$T/pass/bench/bench_a" "$T/short/bench/bench_a"
fake "$T/short" bench_b 'target tui.figure.bytes_per_frame 121 <= 120 B/frame
target ratio.json 0.99 >= 1 x
target garbled 5 =< 6 x
target tui.demo.writes_per_frame - <= 1 writes/frame
target replay.json 310000 >= 300000 frames/s'
printf 'echo "target script.figure 3 <= 4 things"\n' > "$T/sh/fig.sh"

BENCH_SH_DIR=$T/sh sh tests/bench/run "$T/pass" > "$T/pass.out" 2>&1; rc=$?
table=$(sed -n '/^== targets/,$p' "$T/pass.out")
check "all met: status 0 (got $rc)" '[ $rc -eq 0 ]'
check "the table comes last, after every benchmark's own output" \
    '[ -n "$table" ] && grep -q "a table line of its own" "$T/pass.out" &&
     ! echo "$table" | grep -q "a table line of its own"'
check "each figure beside its target, from binaries and scripts, any name" \
    'echo "$table" | grep -Eq "^  ok +startup.model_load +2700000  <= 3000000 +instructions$" &&
     echo "$table" | grep -Eq "^  ok +tui.still.bytes_per_frame +0  <= 0 +B/frame$" &&
     echo "$table" | grep -Eq "^  ok +odd.strict +9  < +10 +things$" &&
     echo "$table" | grep -Eq "^  ok +odd.above +11  > +10 +things$" &&
     echo "$table" | grep -Eq "^  ok +tui.kb_per_s_at_60fps +7.5  <= 8 +KB/s$" &&
     echo "$table" | grep -Eq "^  ok +script.figure +3  <= 4 +things$"'
check "callgrind targets with no count are listed as not measured" \
    'for m in bench_step.position bench_step.waist bench_step.walk bench_core.core; do
         echo "$table" | grep -Eq "^  SKIP +$m +-  <= 13500 +instructions/frame$" || exit 1
     done &&
     for m in bench_panel.80x24 bench_panel.120x40; do
         echo "$table" | grep -Eq "^  SKIP +$m +-  <= 10000 +instructions/frame$" || exit 1
     done &&
     echo "$table" | grep -Eq "^  SKIP +bench_step.long +-  <= 19000 +instructions/frame$"'
check "wall-clock figures are listed beside their references, a slow one too, status 0" \
    'echo "$table" | grep -Eq "^  wall +replay.process +410000.5  >= 400000 +frames/s$" &&
     echo "$table" | grep -Eq "^  slow +core.fk50 +2500  <= 1000 +ns$" &&
     echo "$table" | grep -q "never failing; load average "'
check "the count line" \
    'echo "$table" | tail -n 1 | grep -q "^13 figures: 6 meet their targets, 0 fall short, 7 not measured; 2 wall-clock figures, 1 within their references, 1 slower$"'

BENCH_SH_DIR=$T/sh sh tests/bench/run "$T/short" > "$T/short.out" 2>&1; rc=$?
table=$(sed -n '/^== targets/,$p' "$T/short.out")
check "a figure short of its target: status 1 (got $rc)" '[ $rc -eq 1 ]'
check "shortfalls flagged SHORT, both ways, one bit past the limit" \
    'echo "$table" | grep -Eq "^  SHORT +tui.figure.bytes_per_frame +121  <= 120 +B/frame$" &&
     echo "$table" | grep -Eq "^  SHORT +ratio.json +0.99  >= 1 +x$" &&
     echo "$table" | grep -Eq "^  ok +startup.model_load "'
check "a target on a wall-clock unit is malformed, even when met: make it a wall line" \
    'echo "$table" | grep -q "^  BAD   malformed target line: target replay.json 310000 >= 300000 frames/s (a wall-clock unit: make it a wall line)$"'
check "a malformed target line is flagged, and a figure not measured is SKIP" \
    'echo "$table" | grep -q "^  BAD   malformed target line: target garbled 5 =< 6 x$" &&
     echo "$table" | grep -Eq "^  SKIP +tui.demo.writes_per_frame +-  <= 1 +writes/frame$"'
check "the count line" \
    'echo "$table" | tail -n 1 | grep -q "^14 figures: 2 meet their targets, 2 fall short, 8 not measured, 2 malformed target lines; 1 wall-clock figures, 1 within their references, 0 slower$"'

# a malformed line alone makes the status 1
fake "$T/short" bench_b 'target x y <= 1 u'
BENCH_SH_DIR=$T/sh sh tests/bench/run "$T/short" > /dev/null 2>&1; rc=$?
check "a malformed target line alone: status 1" '[ $rc -eq 1 ]'
[ -n "${KEEP:-}" ] || rm -rf "$T"
