#!/bin/sh
# SPDX-License-Identifier: MIT
# build.sh - the build's user-facing contract: --help/--version, install and uninstall
# under DESTDIR (by its manifest, never a udev rule it did not put there; a user's ~/.local
# install as uid 65534), and unknown commands.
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
desc="make install writes install-manifest listing every file it put under DESTDIR"
t sh -c "make -s -C '$top' install DESTDIR='$dest' PREFIX=/opt/gp >/dev/null &&
	m='$dest/opt/gp/share/glovepup/install-manifest' && [ -f \"\$m\" ] &&
	(cd '$dest' && find . -type f | sed 's|^\\.||' | sort) > '$TESTS_TMP/found' &&
	sort \"\$m\" | cmp -s - '$TESTS_TMP/found'"
desc="the installed man pages name PREFIX's paths, not /usr/local's"
t sh -c "grep -q '^\\.It Pa /opt/gp/share/glovepup/\$' '$dest/opt/gp/share/man/man1/glovepup.1' &&
	! grep -q '/usr/local/share\\|/usr/local/libexec' '$dest/opt/gp/share/man/man1/glovepup.1' \
	    '$dest/opt/gp/share/man/man5/glovepup.conf.5'"
# an uninstall run with another UDEVDIR still removes only the manifest's files
mkdir -p "$dest/run/rules"
echo '# not this install'"'"'s' > "$dest/run/rules/70-glovepup-p5.rules"
desc="make uninstall removes the manifest's files and never a udev rule it did not install"
t sh -c "make -s -C '$top' uninstall DESTDIR='$dest' PREFIX=/opt/gp UDEVDIR=/run/rules >/dev/null &&
	[ -f '$dest/run/rules/70-glovepup-p5.rules' ] && [ ! -e '$rule' ] &&
	[ -z \"\$(find '$dest/opt' -type f)\" ] && [ ! -e '$dest/opt/gp/share/glovepup' ]"

# As a user (uid 65534) into their own ~/.local, with a system rule root owns in UDEVDIR:
# the install cannot write the rule, says what root must run, and uninstall leaves it.
# The user's own copy of the source (PREFIX is compiled in), built at -O0 to be quick.
if [ "$(id -u)" != 0 ] || ! command -v setpriv >/dev/null 2>&1; then
	echo "ok - a user's install and uninstall in ~/.local # SKIP needs root and setpriv"
	exit 0
fi
user="setpriv --reuid=65534 --regid=65534 --clear-groups"
u=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-user.XXXXXX") || exit 1
trap 'rm -rf "$u"' EXIT
mkdir -p "$u/home" "$u/sys" "$u/src"
(cd "$top" && tar cf - --exclude=./build --exclude=./.git --exclude=./glovepup \
    --exclude=./glovepup-full .) | (cd "$u/src" && tar xf -)
chmod 755 "$u" "$u/sys"
chown -R 65534:65534 "$u/home" "$u/src"
echo '# the system rule' > "$u/sys/70-glovepup-p5.rules"
as_user() { # make target, output file
	$user env HOME="$u/home" make -s -C "$u/src" GP_DEPS_TRIED=1 CFLAGS=-O0 "$1" \
	    PREFIX="$u/home/.local" UDEVDIR="$u/sys" > "$2" 2>&1
}
as_user install "$u/install.out"; rc=$?
desc="a user's make install PREFIX=~/.local works and leaves the system rule as it was"
t sh -c "[ $rc -eq 0 ] && [ -x '$u/home/.local/bin/glovepup' ] &&
	grep -qx '# the system rule' '$u/sys/70-glovepup-p5.rules'"
desc="and tells root the rule's absolute path"
t grep -q "install -D -m 644 $u/src/udev/70-glovepup-p5.rules $u/sys/" "$u/install.out"
as_user uninstall "$u/uninstall.out"; rc=$?
desc="a user's make uninstall PREFIX=~/.local succeeds, leaves no file and keeps the system rule"
t sh -c "[ $rc -eq 0 ] && [ -z \"\$(find '$u/home/.local' -type f)\" ] &&
	grep -qx '# the system rule' '$u/sys/70-glovepup-p5.rules'"
[ $rc -eq 0 ] || sed 's/^/# /' "$u/install.out" "$u/uninstall.out"
