#!/bin/sh
# cache.sh - the prepared-data cache under $XDG_CACHE_HOME/glovepup (glovepup(1) FILES):
# replay gives the same bytes with no cache, a cold one, a warm one and a damaged one; an
# edited clip is read again; a broken clip is reported as without a cache; a cache that
# cannot be written is no cache; a link put in place of an entry is not followed; glovepup
# and glovepup-full keep entries of their own.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/cache
rm -rf "$T"
mkdir -p "$T/in/clips" "$T/xdg"
cd "$top" || exit 2
check() { # description, then a shell condition
	if eval "$2" >/dev/null 2>&1; then echo "ok - $1"; else echo "not ok - $1"; fi
}
C=$T/xdg/glovepup
tr=traces/motion-walk.trace
replay() { # OUT, then XDG_CACHE_HOME's value (empty: unset, with HOME unset too)
	out=$1
	if [ -n "$2" ]; then
		XDG_CACHE_HOME=$2 "$G" replay --headless --joints all "$tr" > "$out" 2>&1
	else
		env -u XDG_CACHE_HOME -u HOME "$G" replay --headless --joints all "$tr" > "$out" 2>&1
	fi
	echo "exit $?" >> "$out"
}

replay "$T/none" ""
check "without a cache directory (no XDG_CACHE_HOME, no HOME) replay works" \
    'grep -q "^exit 0" "$T/none" && [ ! -e "$C" ]'
replay "$T/cold" "$T/xdg"
check "a cold cache gives the same output, byte for byte" 'cmp -s "$T/none" "$T/cold"'
n=$(ls "$C" 2>/dev/null | wc -l)
want=$(( $(ls data/postures/*.bvh | wc -l) + $(grep -c '^\[motion\.' data/motions.conf) ))
check "it stores one entry per key posture and clip ($want), mode 0700 directory" \
    '[ "$n" -eq "$want" ] && [ "$(stat -c %a "$C")" = 700 ]'
check "and leaves no temporary files" '! ls "$C" | grep -q tmp'
replay "$T/warm" "$T/xdg"
check "a warm cache gives the same output" 'cmp -s "$T/none" "$T/warm"'
for f in "$C"/*; do
	size=$(stat -c %s "$f")
	printf 'X' | dd of="$f" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
done
replay "$T/damaged" "$T/xdg"
check "damaged entries are refused and rebuilt: the same output" 'cmp -s "$T/none" "$T/damaged"'
for f in "$C"/*; do
	head -c 100 "$f" > "$f.cut" && mv "$f.cut" "$f"
done
replay "$T/cut" "$T/xdg"
check "truncated entries are refused: the same output" 'cmp -s "$T/none" "$T/cut"'
replay "$T/again" "$T/xdg"
check "... and they were written again whole" \
    'cmp -s "$T/none" "$T/again" && [ "$(find "$C" -size -1k | wc -l)" -eq 0 ]'

# a clip of the trace's own, edited between runs: the new bytes are read, not the entry
S0='0 R 0 0 0 0 0 0 0 0 0 0 0'
cp data/motions/walk.bvh "$T/in/clips/walk.bvh"
{ echo "glovepup-trace 1"; echo "@config motion.walk.clip = clips/walk.bvh"
  sed -n '/^[0-9]/p' "$tr"; } > "$T/in/t.trace"
tr=$T/in/t.trace
replay "$T/own1" "$T/xdg"
replay "$T/own2" "$T/xdg"
check "a trace's own clip goes through the cache too, the same both times" \
    'grep -q "^exit 0" "$T/own1" && cmp -s "$T/own1" "$T/own2"'
awk '/^Frame Time/ { print; getline; $2 = $2 + 5; print; next } { print }' \
    data/motions/walk.bvh > "$T/in/clips/walk.bvh"
replay "$T/edited" "$T/xdg"
replay "$T/edited-plain" ""
check "an edited clip is read again (the output follows the edit, as without a cache)" \
    '! cmp -s "$T/own1" "$T/edited" && cmp -s "$T/edited" "$T/edited-plain"'
printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 zero\n' > "$T/in/clips/walk.bvh"
replay "$T/broken" "$T/xdg"
replay "$T/broken-plain" ""
check "a broken clip is reported as without a cache: file, line, column, exit 2" \
    'cmp -s "$T/broken" "$T/broken-plain" && grep -q "^exit 2" "$T/broken" &&
     grep -q "clips/walk.bvh:4:13: bad number" "$T/broken"'
replay "$T/broken2" "$T/xdg"
check "... every time (a broken clip leaves no entry to be served)" 'cmp -s "$T/broken" "$T/broken2"'
tr=traces/motion-walk.trace

# an entry replaced by a link to another entry's file: not followed, rebuilt
set -- "$C"/*
a=$1 b=$2
rm -f "$a" && ln -s "$b" "$a"
replay "$T/link" "$T/xdg"
check "a link in place of an entry is not followed: the same output" \
    'cmp -s "$T/none" "$T/link"'

# a cache that cannot be written: no cache, no message
mkdir -p "$T/ro"
printf 'not a directory' > "$T/ro/glovepup"
replay "$T/ro-out" "$T/ro"
check "a file where the cache directory goes: silently no cache" 'cmp -s "$T/none" "$T/ro-out"'
if [ "$(id -u)" -ne 0 ]; then
	mkdir -p "$T/ro2" && chmod 500 "$T/ro2"
	replay "$T/ro2-out" "$T/ro2"
	check "an unwritable cache directory: silently no cache" 'cmp -s "$T/none" "$T/ro2-out"'
	chmod 700 "$T/ro2"
else
	echo "ok - an unwritable cache directory: silently no cache # SKIP root writes anywhere"
fi
replay "$T/rel" "relative/dir"
check "a relative XDG_CACHE_HOME is ignored (the XDG rule)" \
    'cmp -s "$T/none" "$T/rel" && [ ! -e relative ]'

# glovepup and glovepup-full load different libraries: each keeps entries of its own, so
# running one does not make the other rebuild (and rewrite) every entry at its next start
F=$(dirname "$G")/glovepup-full
if [ -x "$F" ]; then
	X=$T/two
	XDG_CACHE_HOME=$X "$G" replay --headless --output none "$tr" >/dev/null 2>&1
	n1=$(ls "$X/glovepup" | wc -l)
	XDG_CACHE_HOME=$X "$F" replay --headless --output none "$tr" >/dev/null 2>&1
	n2=$(ls "$X/glovepup" | wc -l)
	snap() { ls -li --time-style=+%s.%N "$X/glovepup"; }
	snap > "$T/snap1"
	XDG_CACHE_HOME=$X "$G" replay --headless --output none "$tr" >/dev/null 2>&1
	XDG_CACHE_HOME=$X "$F" replay --headless --output none "$tr" >/dev/null 2>&1
	snap > "$T/snap2"
	check "glovepup and glovepup-full keep entries of their own ($n1 + $n1), rewriting none" \
	    '[ "$n1" -eq "$want" ] && [ "$n2" -eq $((2 * n1)) ] && cmp -s "$T/snap1" "$T/snap2"'
else
	echo "ok - glovepup and glovepup-full keep entries of their own # SKIP no $F"
fi
