#!/bin/sh
# SPDX-License-Identifier: MIT
# help_man.sh - every option each command's --help prints is in glovepup(1) for that
# command, and every option glovepup(1) gives a command is in its --help: long and short
# forms, both ways.  The man page's options of a command are those of its entries in
# COMMANDS (and, for bvh and the interactive commands, their shared option lists).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/help_man
mkdir -p "$T"
MAN=$top/man/glovepup.1
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }

# The man page's entries for command $1: from each ".It" of the COMMANDS list whose
# command is $1 to the next ".It" of that list, plus the shared list named by $2 ("" none).
man_text() {
	awk -v cmd="$1" -v shared="$2" '
	/^\.Sh / { sec = $2 }
	sec == "COMMANDS" && /^\.Bl / { if (depth++ == 0 && !seen) { list = 1; seen = 1 } }
	sec == "COMMANDS" && /^\.El/ { if (--depth == 0) { inc = 0; list = 0 } }
	list && depth == 1 && /^\.It/ {
		line = $0
		if (line ~ /^\.It Xo/) { getline; line = ".It " $0 }
		split(line, w, " "); name = w[2] == ".Cm" ? w[3] : w[3]
		inc = (name == cmd)
		if (inc) print line
		next
	}
	inc { print }
	# the shared option lists follow the COMMANDS list: "Options of the ... commands"
	sec == "COMMANDS" && depth == 0 && /^Options of the/ { want = 1; grab = 0 }
	want && /^\.Cm / { if (index($0, shared) > 0 && shared != "") grab = 1 }
	want && /^\.Bl / { want = 0; if (grab) { inlist = 1 } }
	inlist { print; if (/^\.El/) inlist = 0 }
	' "$MAN"
}
# options in man text: "Fl \-word" is --word and "Fl X" is -X (Fl writes one dash), and
# "Fl X | \-word" both; a
# flag right after another command's name ("as for Cm replay Fl \-headless") is that
# command's, except on an entry's own .It line
man_opts() {
	sed '/^\.It/!s/Cm [a-z][a-z]* Fl [^ ]*//g; s/\\-/-/g; s/Fl \([a-zA-Z]\) | -/Fl \1 Fl -/g' |
	    grep -o 'Fl -[-a-z0-9]*\|Fl [a-zA-Z]\b' | sed 's/^Fl /-/' | sort -u
}
# options in --help text: --word anywhere, -X before a space, comma, bracket, '=' or end
help_opts() {
	grep -o -- '--[a-z][-a-z0-9]*\|\(^\|[][ ]\)-[a-zA-Z]\([], =]\|$\)' |
	    sed 's/^[][ ]//; s/[], =]$//' | sort -u
}

compare() { # name, man options file, help options file
	if cmp -s "$2" "$3"; then
		ok "$1: --help and glovepup(1) list the same options ($(tr '\n' ' ' < "$2"))"
	else
		nok "$1: --help and glovepup(1) differ: only in the man page: $(comm -23 "$2" "$3" | tr '\n' ' ')- only in --help: $(comm -13 "$2" "$3" | tr '\n' ' ')"
	fi
}

for c in bvh calibrate config demo devices export live p5 record replay test virtual; do
	shared=""
	case $c in
	bvh) shared=bvh ;;
	demo|live|replay|virtual) shared=demo ;;
	esac
	man_text "$c" "$shared" | man_opts > "$T/$c.man"
	case $c in
	bvh) { "$G" bvh --help; "$G" bvh info --help; "$G" bvh convert --help; } ;;
	p5) "$G" p5 decode --help ;;
	*) "$G" "$c" --help ;;
	esac 2>&1 | help_opts > "$T/$c.help"
	# --help and -h are everywhere: the man page says so once, under SYNOPSIS
	grep -v -- '^--help$\|^-h$' "$T/$c.help" > "$T/$c.h"
	grep -v -- '^--help$\|^-h$' "$T/$c.man" > "$T/$c.m"
	compare "$c" "$T/$c.m" "$T/$c.h"
done
# glovepup itself: SYNOPSIS against glovepup --help
sed -n '/^\.Sh SYNOPSIS/,/^\.Sh /p' "$MAN" | man_opts > "$T/top.man"
"$G" --help | sed -n '1p' | help_opts > "$T/top.help"
compare "glovepup" "$T/top.man" "$T/top.help"
