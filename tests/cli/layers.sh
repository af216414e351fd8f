#!/bin/sh
# SPDX-License-Identifier: MIT
# layers.sh - the layering the README's Layout promises, read off the sources: src/core
# (every room) includes no curses, hidapi, liblo or libevdev and neither prints nor exits;
# only src/tui includes curses; only src/input includes hidapi or libevdev; core's rooms
# hold every core file.
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 2
check() { # what, then a command that must succeed
	c_what=$1; shift
	if "$@" >/dev/null 2>&1; then echo "ok - $c_what"; else echo "not ok - $c_what"; fi
}
core=$(find src/core -name '*.[ch]')
check "src/core holds its files in its rooms (model, step, format, base) only" \
    sh -c '[ -z "$(find src/core -maxdepth 1 -name "*.[ch]")" ] && [ -n "$1" ]' - "$core"
check "src/core includes no curses, hidapi, liblo or libevdev" \
    sh -c '! grep -n "#include <\(n\)\{0,1\}curses\|#include <hidapi\|#include <lo/\|#include <libevdev" $1' - "$core"
# (a writer given a FILE, as the BVH writer is, writes where its caller says)
check "src/core prints nothing to the terminal and never exits" \
    sh -c '! grep -nE "(^|[^a-z_])(printf|puts|perror|exit|_exit|abort)[[:space:]]*\(|stdout|stderr" $1' - "$core"
check "only src/tui includes curses" \
    sh -c '! grep -rln "#include <\(n\)\{0,1\}curses" src | grep -v "^src/tui/"'
check "only src/input includes hidapi or libevdev" \
    sh -c '! grep -rln "#include <hidapi\|#include <libevdev" src | grep -v "^src/input/"'
