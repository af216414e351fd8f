#!/bin/sh
# SPDX-License-Identifier: MIT
# bvh_parse.sh BUILDDIR - instructions per byte of bvh_parse (issue 25 item 5: at most 25,
# about 80 before), counted by callgrind on bench_bvh, which parses texts already in memory:
#   the built-in clips (every data/**/*.bvh, together) and the largest BVH fixture in
#   ../shared/fixtures/bvh (skipped, said so, when absent).
# Instructions per byte = (Ir(3 parses) - Ir(1 parse)) / (2 x bytes): reading the files
# and the process's start cancel out.  Instruction counts only, never time.
set -u
B=${1:-build/rel}
X=$B/bench/bench_bvh
top=$(cd "$(dirname "$0")/../.." && pwd)
FIX=${GLOVEPUP_BVH_FIXTURES:-$top/../shared/fixtures/bvh}
if ! command -v valgrind >/dev/null 2>&1; then
	echo "bvh_parse: SKIP (valgrind is not installed)"
	echo "target bvh_parse.clips - <= 25 instructions/byte"
	echo "target bvh_parse.fixture - <= 25 instructions/byte"
	exit 0
fi
if [ ! -x "$X" ]; then
	echo "bvh_parse: no $X"
	exit 1
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-bvhparse.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# per_byte NAME FILE...: prints "BVH parse: N instructions/byte" and its target line
per_byte() {
	name=$1
	shift
	bytes=$(cat "$@" | wc -c | tr -d ' ')
	for n in 1 3; do
		valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$n" "$X" --parse "$n" "$@" \
		    >/dev/null 2>"$tmp/log" || { cat "$tmp/log"; echo "target bvh_parse.$name - <= 25 instructions/byte"; return 1; }
	done
	i1=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg.1" | head -n 1)
	i3=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg.3" | head -n 1)
	awk -v a="$i1" -v b="$i3" -v n="$bytes" -v name="$name" -v what="$WHAT" 'BEGIN {
		ipb = (b - a) / (2 * n)
		printf "BVH parse: %.1f instructions/byte (%s, %d bytes)\n", ipb, what, n
		printf "target bvh_parse.%s %.1f <= 25 instructions/byte\n", name, ipb }'
}

st=0
clips=$(find "$top/data" -name '*.bvh' | sort)
WHAT="the built-in clips, $(echo "$clips" | wc -l | tr -d ' ') files"
# shellcheck disable=SC2086 # the paths hold no blanks (data/ is the project's own)
per_byte clips $clips || st=1
big=$(ls -S "$FIX"/*.bvh 2>/dev/null | head -n 1)
if [ -z "$big" ]; then
	echo "bvh_parse: largest fixture SKIP (no BVH in $FIX)"
	echo "target bvh_parse.fixture - <= 25 instructions/byte"
else
	WHAT=$(basename "$big")
	per_byte fixture "$big" || st=1
fi
exit $st
