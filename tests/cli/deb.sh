#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/deb.sh - the Debian package: scripts/deb (make deb) builds it with
# dpkg-buildpackage from debian/ and lintian passes it; its contents are the programs
# (one, glovepup), the three man pages, the data, the udev rule and the docs; extracted into a scratch root,
# the program runs from that layout and passes `glovepup test` on the packaged examples.
# About 45 s (a -O2 build of the program); SKIP where the packaging tools are absent.
T=${TESTS_TMP:?}/deb
top=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$T"
unset MAKEFLAGS MFLAGS MAKELEVEL DESTDIR UDEVDIR PREFIX SANITIZE WERROR

check() { # what, then a command that must succeed
	c_what=$1; shift
	if "$@"; then echo "ok - $c_what"; else echo "not ok - $c_what"; fi
}

if ! command -v dpkg-deb >/dev/null 2>&1; then
	echo "ok - Debian package # SKIP dpkg-deb is not installed (not a Debian system)"
	exit 0
fi
for c in dpkg-buildpackage dh; do
	if ! command -v $c >/dev/null 2>&1; then
		echo "ok - Debian package # SKIP $c is not installed: sh scripts/deps --deb"
		exit 0
	fi
done
lint=--no-lintian
command -v lintian >/dev/null 2>&1 && lint=""

# shellcheck disable=SC2086
sh "$top/scripts/deb" $lint "$T/out" > "$T/deb.out" 2>&1
rc=$?
version=$(sed -n 's/^VERSION *= *//p' "$top/Makefile")
arch=$(dpkg-architecture -qDEB_HOST_ARCH)
deb=$T/out/glovepup_${version}_$arch.deb
check "scripts/deb builds glovepup_${version}_$arch.deb" sh -c '[ $1 -eq 0 ] && [ -f "$2" ]' \
    - $rc "$deb"
if [ ! -f "$deb" ]; then
	sed 's/^/# /' "$T/deb.out"
	exit 1
fi
if [ -z "$lint" ]; then
	check "lintian reports no error or warning" grep -q "lintian: no errors or warnings" \
	    "$T/deb.out"
else
	echo "ok - lintian reports no error or warning # SKIP lintian is not installed"
fi

dpkg-deb -c "$deb" | awk '{ print $6 }' | sed 's|^\./|/|' > "$T/list"
has() { grep -qxF "$1" "$T/list"; }
check "the package holds /usr/bin/glovepup" has /usr/bin/glovepup
check "the package holds one program, nothing in /usr/libexec" sh -c \
    '! grep -q "^/usr/libexec" "$1" && [ "$(grep -c "^/usr/bin/." "$1")" -eq 1 ]' - "$T/list"
for m in "$top"/man/*.[1-9]; do
	n=${m##*/}
	check "the package holds man page $n" has "/usr/share/man/man${n##*.}/$n.gz"
done
missing=""
for f in $(cd "$top/data" && find . -type f | sed 's|^\./||'); do
	has "/usr/share/glovepup/$f" || missing="$missing $f"
done
check "the package holds every file of data/ under /usr/share/glovepup${missing:+ (missing:$missing)}" \
    [ -z "$missing" ]
check "the package holds the udev rule under /usr/lib/udev/rules.d" \
    has /usr/lib/udev/rules.d/70-glovepup-p5.rules
check "the package holds the README under /usr/share/doc/glovepup" \
    has /usr/share/doc/glovepup/README.md.gz
missing=""
for f in "$top"/traces/*.trace; do
	has "/usr/share/doc/glovepup/examples/${f##*/}" || missing="$missing ${f##*/}"
done
check "the package holds every example trace, uncompressed${missing:+ (missing:$missing)}" \
    [ -z "$missing" ]
check "nothing is installed under /usr/local" sh -c '! grep -q "^/usr/local" "$1"' - "$T/list"

dep=$(dpkg-deb -f "$deb" Depends)
check "Depends comes from the libraries the program links (shlibs), no sanitizer's" sh -c \
    'for l in libc6 libhidapi-libusb0 liblo7 libncursesw6 libinih1; do
	echo "$1" | grep -q "$l" || exit 1; done
     ! echo "$1" | grep -q "libasan\|libubsan"' - "$dep"
dpkg-deb -I "$deb" postinst > "$T/postinst" 2>/dev/null
check "the postinst reloads udev and triggers the P5 after installing" sh -c \
    'sh -n "$1" && grep -q "udevadm control --reload-rules" "$1" &&
     grep -q "udevadm trigger --subsystem-match=usb --attr-match=idVendor=0d7f" "$1"' - "$T/postinst"

# The installed layout, in a scratch root
R=$T/root
dpkg-deb -x "$deb" "$R"
G=$R/usr/bin/glovepup
check "the packaged rule is udev/70-glovepup-p5.rules" \
    cmp -s "$top/udev/70-glovepup-p5.rules" "$R/usr/lib/udev/rules.d/70-glovepup-p5.rules"
check "the packaged man pages are mandoc -Tlint clean" sh -c \
    'for m in "$1"/usr/share/man/man?/*.gz; do
	[ -z "$(gzip -dc "$m" | mandoc -Tlint -W warning 2>&1)" ] || exit 1; done' - "$R"
check "glovepup --version from the package is $version" \
    [ "$("$G" --version 2>&1)" = "glovepup $version" ]
# The built-in data are compiled in: an example replays with no data directory at all.
# Its compiled-in data directory, /usr/share/glovepup, is looked for only when a file
# from it is needed: a built-in row made non-cyclic must read motions/walk.bvh there.
if [ -e /usr/share/glovepup/character.bvh ]; then
	echo "ok - the packaged program looks for its data in /usr/share/glovepup # SKIP glovepup is installed here"
else
	GLOVEPUP_DATADIR='' "$G" replay --headless \
	    "$R/usr/share/doc/glovepup/examples/walk-wave.trace" > "$T/baked.out" 2> "$T/baked.err"
	check "the packaged program replays from its built-in data with no data directory" \
	    sh -c '[ $1 -eq 0 ] && [ -s "$2" ] && [ ! -s "$3" ]' - $? "$T/baked.out" "$T/baked.err"
	printf 'glovepup-trace 1\n@config motion.walk.cyclic = no\n0 L 0 0 0 0 0 0 0 0 0 0 0\n' \
	    > "$T/nodata.trace"
	GLOVEPUP_DATADIR='' "$G" replay --headless "$T/nodata.trace" > /dev/null 2> "$T/nodata.err"
	check "the packaged program looks for its data in /usr/share/glovepup" \
	    grep -q "^glovepup replay: /usr/share/glovepup: no character data" "$T/nodata.err"
fi
if command -v readelf >/dev/null 2>&1; then
	check "the packaged glovepup links ncursesw, hidapi-libusb and liblo itself" sh -c \
	    'n=$(readelf -d "$1" | grep "(NEEDED)" | grep -c "libncursesw\|libhidapi\|liblo\."); [ "$n" -eq 3 ]' \
	    - "$G"
fi
"$G" demo --help > "$T/demo.help" 2>&1
check "the packaged glovepup runs demo --help itself" \
    grep -q "^usage: glovepup demo" "$T/demo.help"
GLOVEPUP_DATADIR=$R/usr/share/glovepup "$G" test "$R"/usr/share/doc/glovepup/examples/*.trace \
    > "$T/test.out" 2>&1
rc=$?
line=$(grep -E '^[0-9]+ passed, 0 failed' "$T/test.out")
check "glovepup test passes every packaged example trace (${line:-see below})" \
    sh -c '[ $1 -eq 0 ] && [ -n "$2" ]' - $rc "$line"
[ -n "$line" ] || sed 's/^/# /' "$T/test.out" | tail -n 20
