#!/bin/sh
# build.sh - the build's user-facing contract: --help/--version, install and uninstall
# under DESTDIR, and unknown commands.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
t() { if "$@" >/dev/null 2>&1; then echo "ok - $desc"; else echo "not ok - $desc"; fi; }

desc="--version prints the version"; t sh -c "'$G' --version | grep -q '^glovepup [0-9]'"
desc="--help lists the commands"; t sh -c "'$G' --help | grep -q 'commands:'"
desc="an unknown command exits 2"; t sh -c "'$G' no-such-command; [ \$? -eq 2 ]"
desc="an unknown option exits 2"; t sh -c "'$G' --no-such-option; [ \$? -eq 2 ]"
dest=$TESTS_TMP/dest
# make check's own variables (SANITIZE=1, -j, ...) must not leak into these makes
unset MAKEFLAGS MFLAGS MAKELEVEL
desc="make install DESTDIR puts the program and man page under DESTDIR/PREFIX"
t sh -c "make -s -C '$top' install DESTDIR='$dest' PREFIX=/opt/gp >/dev/null &&
	[ -x '$dest/opt/gp/bin/glovepup' ] && [ -f '$dest/opt/gp/share/man/man1/glovepup.1' ]"
desc="make install DESTDIR installs one program, nothing in PREFIX/libexec"
t sh -c "[ ! -e '$dest/opt/gp/libexec' ] && [ \$(ls '$dest/opt/gp/bin' | wc -l) -eq 1 ]"
# udev never reads rules under a PREFIX: udev.pc's directory, else /etc's (tests/cli/udev.sh)
udevdir=$(pkg-config --variable=udevdir udev 2>/dev/null)
udevdir=${udevdir:+$udevdir/rules.d}
rule=$dest${udevdir:-/etc/udev/rules.d}/70-glovepup-p5.rules
desc="make install DESTDIR puts the udev rule in udev's directory, not under PREFIX"
t sh -c "[ -f '$rule' ] && [ ! -e '$dest/opt/gp/lib/udev' ]"
desc="make install puts the bash and zsh completions where those shells look"
t sh -c "[ -f '$dest/opt/gp/share/bash-completion/completions/glovepup' ] &&
	[ -f '$dest/opt/gp/share/zsh/site-functions/_glovepup' ]"
desc="make uninstall removes what install put there"
t sh -c "make -s -C '$top' uninstall DESTDIR='$dest' PREFIX=/opt/gp >/dev/null &&
	[ ! -e '$dest/opt/gp/bin/glovepup' ] && [ ! -e '$dest/opt/gp/share/man/man1/glovepup.1' ] &&
	[ ! -e '$dest/opt/gp/share/bash-completion/completions/glovepup' ] && [ ! -e '$rule' ]"
