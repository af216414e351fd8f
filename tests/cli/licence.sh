#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/licence.sh - the licence: LICENSE holds the MIT text with the project's
# copyright line, the README names it, and debian/copyright is machine-readable (DEP-5):
# a Format line, every Files paragraph with Copyright and License, and every licence it
# names given in full in a stand-alone License paragraph.
top=$(cd "$(dirname "$0")/../.." && pwd)

check() { # what, then a command that must succeed
	c_what=$1; shift
	if "$@"; then echo "ok - $c_what"; else echo "not ok - $c_what"; fi
}

check "LICENSE is the MIT licence" grep -q '^Permission is hereby granted, free of charge' \
    "$top/LICENSE"
check "LICENSE: Copyright (c) 2026 the glovepup authors" \
    grep -qx 'Copyright (c) 2026 the glovepup authors' "$top/LICENSE"
check "README.md names LICENSE and the MIT licence" \
    sh -c 'grep -q "MIT licence" "$1" && grep -q "(LICENSE)" "$1"' - "$top/README.md"
check "debian/copyright starts with the DEP-5 Format line" sh -c \
    'head -n 1 "$1" | grep -qx "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/"' \
    - "$top/debian/copyright"

# paragraphs are separated by empty lines; continuation lines start with a space
out=$(awk '
	function flush() {
		if (files != "" && (copy == "" || lic == ""))
			print "Files: " files " lacks Copyright or License"
		if (files != "" && lic != "") used[lic] = 1
		if (files == "" && lic != "" && text > 0) full[lic] = 1
		if (files == "" && lic != "" && text == 0 && !header) print "License: " lic " has no text"
		files = copy = lic = ""; text = 0; header = 0; field = ""
	}
	/^$/ { flush(); next }
	/^[ \t]/ { if (field == "License") text++; next }
	{
		field = $1; sub(/:$/, "", field)
		v = $0; sub(/^[^:]*:[ \t]*/, "", v)
		if (field == "Format" || field == "Upstream-Name") header = 1
		else if (field == "Files") files = v
		else if (field == "Copyright") copy = v
		else if (field == "License") lic = v
		else if (field != "Comment" && field != "Source" && field != "Upstream-Contact" && field != "Disclaimer")
			print "unknown field " field
	}
	END {
		flush()
		for (l in used) if (!(l in full)) print "License " l " is never given in full"
	}' "$top/debian/copyright")
check "debian/copyright: every Files paragraph complete, every licence in full${out:+ ($out)}" \
    test -z "$out"
check "debian/copyright: Files: * is Expat (MIT), the authors'" sh -c \
    'grep -A2 "^Files: \*$" "$1" | grep -q "^License: Expat$" && grep -A2 "^Files: \*$" "$1" | grep -q "^Copyright: 2026 the glovepup authors$"' \
    - "$top/debian/copyright"

# every source file says its licence: C, shell, make, awk, man pages, completions, udev
missing=$(cd "$top" && git ls-files 2>/dev/null | grep -E '\.(c|h|sh|awk|inc|js|bash|rules|[1-9])$|(^|/)(Makefile|run|rules|_glovepup)$|^scripts/' |
    while IFS= read -r f; do
	case "$f" in tests/fuzz/seeds/*|traces/*|tests/traces/*|data/*) continue ;; esac
	grep -q 'SPDX-License-Identifier: MIT' "$f" || echo "$f"
    done)
if ! git -C "$top" rev-parse --git-dir >/dev/null 2>&1; then
	echo "ok - every source file carries SPDX-License-Identifier: MIT # SKIP not a git checkout"
else
	check "every source file carries SPDX-License-Identifier: MIT${missing:+ (not: $(echo $missing | cut -c1-200))}" \
	    [ -z "$missing" ]
fi
