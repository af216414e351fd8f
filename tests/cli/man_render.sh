#!/bin/sh
# SPDX-License-Identifier: MIT
# man_render.sh - the man pages as mandoc renders them: every quote closes before the
# next one opens.  Nested quoting macros (".Ql a , Ql b" on one line: the first Ql takes
# the rest of the line) render as ‘a, ‘b’’ and mandoc -Tlint does not see it.
top=$(cd "$(dirname "$0")/../.." && pwd)
if ! command -v mandoc >/dev/null 2>&1; then
	echo "ok - man page rendering # SKIP mandoc is not installed"
	exit 0
fi
for m in "$top"/man/*.[1-9]; do
	name=$(basename "$m")
	# the text as one stream; report each quote that opens inside an open one or closes
	# none, with the words around it
	bad=$(mandoc -Tutf8 "$m" 2>/dev/null | col -b | tr '\n' ' ' | tr -s ' ' |
	    sed 's/‘/{1/g; s/’/}1/g; s/“/{2/g; s/”/}2/g' | awk '
	{
		n = length($0)
		for (i = 1; i < n; i++) {
			c = substr($0, i, 1)
			if (c != "{" && c != "}")
				continue
			k = substr($0, i + 1, 1)
			if (k != "1" && k != "2")
				continue
			if ((c == "{" && open[k]) || (c == "}" && !open[k])) {
				printf "...%s... ", substr($0, i > 30 ? i - 30 : 1, 60)
				nbad++
			}
			open[k] = c == "{"
		}
	}' | sed 's/{1/‘/g; s/}1/’/g; s/{2/“/g; s/}2/”/g')
	if [ -z "$bad" ]; then
		echo "ok - $name: every quote closes before the next opens"
	else
		echo "not ok - $name: nested or stray quotes: $bad"
	fi
done

# As man-db renders them (groff, not mandoc): no "can't break line" or other warning at
# 80 columns, the documented minimum, where a too-wide table comes apart; and as both
# render them, an escaped backslash stays next to its letter (‘\n’, never ‘\ n’).
if ! command -v man >/dev/null 2>&1 || ! command -v groff >/dev/null 2>&1; then
	echo "ok - man --warnings at 80 columns # SKIP man-db or groff is not installed"
	exit 0
fi
for m in "$top"/man/*.[1-9]; do
	name=$(basename "$m")
	for w in 80 120; do
		warn=$(MANWIDTH=$w MAN_KEEP_FORMATTING= man --warnings -l "$m" 2>&1 >/dev/null)
		if [ -z "$warn" ]; then
			echo "ok - $name: MANWIDTH=$w man --warnings -l gives no warning"
		else
			echo "not ok - $name: MANWIDTH=$w man --warnings -l: $(echo "$warn" | head -n 3 | tr '\n' ' ')"
		fi
	done
	wide=$(MANWIDTH=80 man -l "$m" 2>/dev/null | col -bx | perl -CS -ne 'print if length > 81' | head -n 2)
	if [ -z "$wide" ]; then
		echo "ok - $name: every line fits 80 columns"
	else
		echo "not ok - $name: lines wider than 80 columns: $wide"
	fi
	sp=$( { MANWIDTH=80 man -l "$m" 2>/dev/null; mandoc -Tutf8 "$m" 2>/dev/null; } | col -b |
	    grep -o '‘\\ [a-z]' | head -n 1)
	if [ -z "$sp" ]; then
		echo "ok - $name: no quoted backslash is cut from its letter"
	else
		echo "not ok - $name: '$sp' renders with a space after the backslash"
	fi
done
