#!/bin/sh
# SPDX-License-Identifier: MIT
# baked.sh - the start from built-in data (glovepup(1) FILES): a default replay opens no
# BVH file and writes nothing under XDG_CACHE_HOME or HOME (strace -f -e trace=file),
# GLOVEPUP_DATADIR makes its files stand for the built-in data, a clip a trace names is
# read from its file, and motion.max_clip_bytes refuses with its key, exit 2.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/baked
mkdir -p "$T/home" "$T/cache"
unset GLOVEPUP_DATADIR
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
printf 'glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n0 R 0 0.05 -0.65 0 0 0 0 0 0 0 0\n' \
    > "$T/one.trace"
# a trace beside its own copy of a clip, which it names twice
cp "$top/data/motions/duck.bvh" "$T/mine.bvh"
{
	echo 'glovepup-trace 1'
	echo '@config motion.step_left.clip = mine.bvh'
	echo '@config motion.step_right.clip = ./././mine.bvh'
	echo '0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0'
} > "$T/named.trace"

if command -v strace >/dev/null 2>&1; then
	# LeakSanitizer cannot run under ptrace: a sanitizer build traced here checks no leaks
	ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
	export ASAN_OPTIONS
	HOME=$T/home XDG_CACHE_HOME=$T/cache XDG_CONFIG_HOME=$T/home/.config \
	    strace -f -e trace=file -o "$T/strace" "$G" replay --headless "$T/one.trace" \
	    > "$T/one.out" 2> "$T/one.err"
	rc=$?
	check "a one-frame replay from the built-in data exits 0" [ "$rc" -eq 0 ] 
	check "it opens no BVH file, not even to look (strace -e trace=file)" \
	    sh -c '[ -s "$1" ] && ! grep -q "\.bvh" "$1"' - "$T/strace"
	check "it writes nothing under XDG_CACHE_HOME or HOME" \
	    sh -c '[ -z "$(find "$1" "$2" -mindepth 1 | head -n 1)" ]' - "$T/cache" "$T/home"
	HOME=$T/home XDG_CACHE_HOME=$T/cache XDG_CONFIG_HOME=$T/home/.config \
	    strace -f -e trace=openat,open -o "$T/strace2" "$G" replay --headless \
	    "$T/named.trace" > "$T/named.out" 2> "$T/named.err"
	check "a clip a trace names is read from its file, the others stay built in" \
	    sh -c 'grep -q "mine.bvh" "$1" && [ "$(grep -c "\.bvh" "$1")" -eq 2 ] &&
	    ! grep -q "data/motions" "$1"' - "$T/strace2"
	GLOVEPUP_DATADIR=$top/data HOME=$T/home XDG_CACHE_HOME=$T/cache \
	    strace -f -e trace=openat,open -o "$T/strace3" "$G" replay --headless "$T/one.trace" \
	    > "$T/datadir.out" 2> /dev/null
	check "with GLOVEPUP_DATADIR its character, postures and clips are read instead" \
	    sh -c 'grep -q "character.bvh" "$1" && grep -q "postures/neutral.bvh" "$1" &&
	    grep -q "motions/walk.bvh" "$1"' - "$T/strace3"
	check "... and give the same output, byte for byte" cmp -s "$T/one.out" "$T/datadir.out"
else
	echo "ok - the start reads no BVH # SKIP strace is not installed"
fi

printf '[motion]\nmax_clip_bytes = 1000\n' > "$T/small.conf"
"$G" replay --headless --config "$T/small.conf" "$T/named.trace" > /dev/null 2> "$T/limit.err"
rc=$?
check "clips past motion.max_clip_bytes: exit 2, the key and the trace's line named" \
    sh -c '[ "$1" -eq 2 ] && grep -q "^glovepup replay: $2:3: motion.step_right.clip: .*motion.max_clip_bytes (1000 bytes" "$3"' \
    - "$rc" "$T/named.trace" "$T/limit.err"
# room for the one file: named twice, loaded and counted once
size=$(wc -c < "$T/mine.bvh" | tr -d ' ')
printf '[motion]\nmax_clip_bytes = %s\n' "$((size + 100))" > "$T/one.conf"
check "one file named twice counts once against motion.max_clip_bytes" \
    "$G" replay --headless --config "$T/one.conf" "$T/named.trace"
