#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/udev.sh - the udev rule: its syntax (udevadm verify where systemd has it, else
# udev_rules.awk), where `make install-udev` and `make uninstall-udev` put it for each PREFIX,
# udev.pc, UDEVDIR and DESTDIR, udev told after a real install, and what `glovepup devices`
# says about the rule.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/udev
top=$(cd "$(dirname "$0")/../.." && pwd)
NAME=70-glovepup-p5.rules
RULE=$top/udev/$NAME
READER=$top/tests/cli/udev_rules.awk
mkdir -p "$T/empty" "$T/pc" "$T/bin"
rm -f "$T/udevadm.log"
# make check's own variables, and a caller's install ones, must not leak into these makes
unset MAKEFLAGS MFLAGS MAKELEVEL DESTDIR UDEVDIR PREFIX

check() { # what, then a command that must succeed
	c_what=$1; shift
	if "$@"; then echo "ok - $c_what"; else echo "not ok - $c_what"; fi
}

# --- syntax ------------------------------------------------------------------------------
if command -v udevadm >/dev/null 2>&1 && udevadm verify --help >/dev/null 2>&1; then
	check "udevadm verify accepts $NAME" udevadm verify "$RULE"
else
	echo "ok - udevadm verify accepts $NAME # SKIP no udevadm verify here (systemd < 254)"
fi
check "$NAME reads as udev(7) rules (only ==, = and += on documented keys)" \
    awk -f "$READER" "$RULE"
# the reader must be able to fail: each of these lines is one fault it has to name
printf '%s\n' 'SUBSYSTEM="usb", TAG+="uaccess"' 'SUBSYSTEM=="usb" TAG+="uaccess"' \
    'ATTR{idVendor}=="0d7f, TAG+="uaccess"' 'ATRS{idVendor}=="0d7f"' 'ATTRS=="0d7f"' \
    'KERNEL!="x"' 'TAG+="uaccess",' 'MODE=="0660"' 'SUBSYSTEM==usb' > "$T/bad.rules"
awk -f "$READER" "$T/bad.rules" > "$T/bad.out" 2>&1
check "the reader refuses each bad line, naming file and line" sh -c \
    '[ $1 -ne 0 ] && [ $(grep -c "^$2:[1-9]: " "$3") -eq 9 ]' - $? "$T/bad.rules" "$T/bad.out"
check "a match written as an assignment is named" \
    grep -q "bad.rules:1: SUBSYSTEM cannot be used with =" "$T/bad.out"
printf 'SUBSYSTEM=="usb", \\\n  TAG+="uaccess"\n# comment\n\n' > "$T/cont.rules"
check "a continued line and comments are accepted" awk -f "$READER" "$T/cont.rules"
check "the rule matches the P5's USB device and tags it uaccess" sh -c \
    'grep "ENV{DEVTYPE}==\"usb_device\"" "$1" | grep "ATTR{idVendor}==\"0d7f\"" |
     grep "ATTR{idProduct}==\"0100\"" | grep -q "TAG+=\"uaccess\""' - "$RULE"
check "the rule sorts before 73-seat-late.rules (uaccess is applied there)" \
    [ "$(printf '%s\n' 73-seat-late.rules "$NAME" | LC_ALL=C sort | head -n 1)" = "$NAME" ]

# --- where make puts it ------------------------------------------------------------------
mk() { make -s -C "$top" GP_DEPS_TRIED=1 "$@" > "$T/make.out" 2>&1; }
# a fake udevadm records what it is asked; a DESTDIR install must never call it
printf '#!/bin/sh\necho "udevadm $*" >> "%s/udevadm.log"\n' "$T" > "$T/bin/udevadm"
chmod +x "$T/bin/udevadm"
PATH=$T/bin:$PATH
export PATH
printf 'prefix=/usr\nudevdir=/lib/udev\n\nName: udev\nDescription: udev\nVersion: 252\n' \
    > "$T/pc/udev.pc"
nopc="PKG_CONFIG_LIBDIR=$T/empty PKG_CONFIG_PATH="
withpc="PKG_CONFIG_LIBDIR=$T/pc PKG_CONFIG_PATH="

place() { # what, env, make variables, where under DESTDIR
	what=$1 env=$2 vars=$3 where=$4 d=$T/dest
	rm -rf "$d"
	# shellcheck disable=SC2086
	env $env sh -c 'make -s -C "$1" GP_DEPS_TRIED=1 install-udev DESTDIR="$2" '"$vars" \
	    - "$top" "$d" > "$T/make.out" 2>&1
	check "install-udev $what puts the rule in $where" cmp -s "$RULE" "$d$where/$NAME"
	check "install-udev $what puts nothing else there" \
	    [ "$(find "$d" -type f | wc -l | tr -d ' ')" -eq 1 ]
	# shellcheck disable=SC2086
	env $env sh -c 'make -s -C "$1" GP_DEPS_TRIED=1 uninstall-udev DESTDIR="$2" '"$vars" \
	    - "$top" "$d" > "$T/make.out" 2>&1
	check "uninstall-udev $what removes it from $where" [ ! -e "$d$where/$NAME" ]
}
place "with no udev.pc, PREFIX=/usr/local" "$nopc" "" /etc/udev/rules.d
place "with no udev.pc, PREFIX=/opt/gp" "$nopc" "PREFIX=/opt/gp" /etc/udev/rules.d
place "with no udev.pc, PREFIX=/usr" "$nopc" "PREFIX=/usr" /usr/lib/udev/rules.d
place "with udev.pc's udevdir=/lib/udev" "$withpc" "PREFIX=/usr/local" /lib/udev/rules.d
place "with UDEVDIR=/srv/rules" "$withpc" "UDEVDIR=/srv/rules" /srv/rules
check "a DESTDIR install never calls udevadm" [ ! -e "$T/udevadm.log" ]

# A real install (no DESTDIR), into a scratch UDEVDIR so that the system is not touched.
mk install-udev UDEVDIR="$T/real"
check "install-udev without DESTDIR installs the rule" cmp -s "$RULE" "$T/real/$NAME"
if [ "$(id -u)" = 0 ]; then
	check "as root it reloads udev's rules and re-triggers the P5, in that order" sh -c \
	    '[ "$(cat "$1")" = "udevadm control --reload-rules
udevadm trigger --subsystem-match=usb --attr-match=idVendor=0d7f" ]' - "$T/udevadm.log"
	check "and says so" grep -q "reloading udev's rules and re-triggering" "$T/make.out"
else
	check "not root, it leaves udev alone" [ ! -e "$T/udevadm.log" ]
	check "and says what root must run" sh -c \
	    'grep -q "not root" "$1" && grep -q "udevadm control --reload-rules" "$1"' - "$T/make.out"
fi
mk uninstall-udev UDEVDIR="$T/real"
check "uninstall-udev without DESTDIR removes it" [ ! -e "$T/real/$NAME" ]

# --- what glovepup devices says ------------------------------------------------------------
# udev's four directories, emptied in a private mount namespace when this may make one
# (root, or a container that allows it); else the machine's own directories as they are.
DIRS="/etc/udev/rules.d /run/udev/rules.d /usr/lib/udev/rules.d /lib/udev/rules.d"
ns() { # shell commands run with udev's directories empty
	unshare -m sh -c 'mount -t tmpfs gp /run || exit 97
	    for d in /etc/udev/rules.d /usr/lib/udev/rules.d /lib/udev/rules.d; do
		[ ! -d "$d" ] || mount -t tmpfs gp "$d" || exit 97; done
	    mkdir -p /run/udev/rules.d && '"$1" - "$G" "$RULE" "$top" > "$T/dev.out" 2>&1
}
missing="udev rule: $NAME is in none of udev's directories"
hint="  install -m 644 $RULE /etc/udev/rules.d/$NAME"
ns true 2>/dev/null
if [ $? -eq 0 ]; then
	ns '"$1" devices'
	if grep -q "^PATH" "$T/dev.out"; then
		echo "ok - devices explains a missing rule # SKIP a P5 is attached and open"
	else
		check "devices, no rule installed: says so" grep -qF "$missing" "$T/dev.out"
		check "devices names the source tree's rule and /etc/udev/rules.d" \
		    grep -qxF "$hint" "$T/dev.out"
		check "devices gives the udevadm commands that apply it" grep -qF \
		    "udevadm control --reload-rules && udevadm trigger --subsystem-match=usb --attr-match=idVendor=0d7f" \
		    "$T/dev.out"
		ns 'GLOVEPUP_DATADIR=$3/data "$1" devices'
		check "devices names the rule from the data directory's source tree" \
		    grep -qxF "$hint" "$T/dev.out"
		mkdir -p "$T/elsewhere"
		ns 'GLOVEPUP_DATADIR='"$T"'/elsewhere "$1" devices'
		check "devices outside a source tree points to udev/ of the source" \
		    grep -qF "install -m 644 udev/$NAME /etc/udev/rules.d/$NAME   (udev/ of the glovepup source)" \
		    "$T/dev.out"
		for d in /run/udev/rules.d /etc/udev/rules.d; do
			ns 'mkdir -p '"$d"' && cp "$2" '"$d"'/ && "$1" devices'
			check "devices finds the rule in $d" sh -c \
			    'grep -qxF "udev rule: $2/$3 is installed." "$1" &&
			     ! grep -q "install -m 644" "$1"' - "$T/dev.out" "$d" "$NAME"
		done
	fi
else
	"$G" devices > "$T/dev.out" 2>&1
	found=""
	for d in $DIRS; do
		[ -e "$d/$NAME" ] && { found=$d/$NAME; break; }
	done
	if grep -q "^PATH" "$T/dev.out"; then
		echo "ok - devices explains the rule # SKIP a P5 is attached and open"
	elif [ -n "$found" ]; then
		check "devices finds this machine's rule at $found" \
		    grep -qxF "udev rule: $found is installed." "$T/dev.out"
	else
		check "devices says this machine has no rule and where to install which file" sh -c \
		    'grep -qF "$2" "$1" && grep -qxF "$3" "$1"' - "$T/dev.out" "$missing" "$hint"
	fi
	echo "ok - devices with each of udev's directories # SKIP no private mount namespace here"
fi
