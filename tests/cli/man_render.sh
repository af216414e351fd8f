#!/bin/sh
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
