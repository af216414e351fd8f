#!/bin/sh
# SPDX-License-Identifier: MIT
# sudo.sh - glovepup under sudo(8) (glovepup(1) ENVIRONMENT): with SUDO_UID, SUDO_GID and
# SUDO_USER set by root, the configuration read by default and saved by calibrate is the
# invoking user's (its passwd home, not HOME), XDG_CONFIG_HOME counts only when it is the
# user's, and what is created in the user's home belongs to the user, never to root.
#
# No real sudo and no useradd: as root, in a private mount namespace (unshare -m), a copy
# of /etc/passwd with one scratch user whose home is under TESTS_TMP is bound over
# /etc/passwd, so glovepup finds the user through the real getpwuid.  SKIPs when not root
# or when the namespace or the bind mount is not allowed (a container without
# CAP_SYS_ADMIN).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/sudo
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
skip_all() { echo "ok - glovepup under sudo # SKIP $1"; exit 0; }

[ "$(id -u)" -eq 0 ] || skip_all "not running as root (the test plays root under sudo)"
command -v unshare >/dev/null 2>&1 || skip_all "unshare(1) is missing"
command -v setpriv >/dev/null 2>&1 || skip_all "setpriv(1) is missing"
U=64123                    # a uid no one has: the scratch user's
getent passwd "$U" >/dev/null 2>&1 && skip_all "uid $U exists here"
# the user must be able to search its way home: TESTS_TMP is mktemp's 0700
chmod a+x "$TESTS_TMP" && mkdir -p "$T" && chmod 0711 "$T"
H=$T/home/gpsudo
mkdir -p "$H" "$T/roothome"
chmod 0755 "$T/home" && chown "$U:$U" "$H" && chmod 0755 "$H"
{ cat /etc/passwd; echo "gpsudo:x:$U:$U:glovepup sudo test:$H:/bin/sh"; } >"$T/passwd"
# the user must reach its home through TESTS_TMP's directories
setpriv --reuid="$U" --regid="$U" --clear-groups test -x "$H" 2>/dev/null ||
	skip_all "uid $U cannot reach $H (a TESTS_TMP ancestor is not searchable)"
# --- set-user-ID: no variable naming a file or directory is obeyed (secure_getenv) --
mkdir -p "$T/suid/xdg/glovepup" && chmod -R 0755 "$T/suid"
echo 'not a configuration line' >"$T/suid/xdg/glovepup/glovepup.conf"
chmod 0644 "$T/suid/xdg/glovepup/glovepup.conf"
cp "$G" "$T/suid/glovepup" && chmod 4755 "$T/suid/glovepup"
if findmnt -n -o OPTIONS --target "$T" 2>/dev/null | grep -q nosuid; then
	echo "ok - set-user-ID copy ignores GLOVEPUP_DATADIR and XDG_CONFIG_HOME # SKIP $T is nosuid"
else
	setpriv --reuid=65534 --regid=65534 --clear-groups env XDG_CONFIG_HOME="$T/suid/xdg" \
	    GLOVEPUP_DATADIR="$T/suid/nodata" "$G" config >/dev/null 2>"$T/suid/plain.err"
	rc=$?
	setpriv --reuid=65534 --regid=65534 --clear-groups env XDG_CONFIG_HOME="$T/suid/xdg" \
	    GLOVEPUP_DATADIR="$T/suid/nodata" "$T/suid/glovepup" config >/dev/null 2>&1
	rc2=$?
	check "without set-user-ID, XDG_CONFIG_HOME's bad file is read (exit 2)" [ $rc -eq 2 ]
	check "a set-user-ID copy run by nobody ignores XDG_CONFIG_HOME and GLOVEPUP_DATADIR" \
	    [ $rc2 -eq 0 ]
fi
rm -f "$T/suid/glovepup"

unshare -m sh -c 'mount --bind "$1" /etc/passwd' sh "$T/passwd" 2>"$T/ns.err" ||
	skip_all "no private mount namespace here: $(head -n 1 "$T/ns.err")"

# as_sudo [VAR=VALUE...] -- ARGS: glovepup as root under sudo for gpsudo, in the namespace
# where gpsudo exists; HOME is root's own (Debian's env_reset) unless a VAR sets it.
as_sudo() {
	unshare -m sh -c 'mount --bind "$1" /etc/passwd && shift && exec "$@"' sh "$T/passwd" \
	    env -u XDG_CONFIG_HOME HOME="$T/roothome" SUDO_UID="$U" SUDO_GID="$U" \
	    SUDO_USER=gpsudo "$@"
}
# nothing under DIR belongs to anyone but the user
all_users() { [ -z "$(find "$1" ! -uid "$U" -print -quit)" ]; }
# OWNER:GROUP MODE of a file
who() { stat -c '%u:%g %a' "$1"; }

awk -v meta=1 -f "$top/tests/cli/calib_sweep.awk" >"$T/meta.trace"
conf=$H/.config/glovepup/glovepup.conf

# --- where it reads and saves -----------------------------------------------------------
as_sudo "$G" calibrate --show >"$T/show.out" 2>"$T/show.err"
check "calibrate --show under sudo says it saves into the user's file, not root's" \
    grep -qF "saves into $conf" "$T/show.out"
as_sudo "$G" calibrate --show --json >"$T/show.json" 2>&1
check "calibrate --show --json under sudo: saves_into is the user's file" \
    grep -qF "\"saves_into\":\"$conf\"" "$T/show.json"
env -u XDG_CONFIG_HOME -u SUDO_UID -u SUDO_GID -u SUDO_USER HOME="$T/roothome" \
    "$G" calibrate --show >"$T/plain.out" 2>&1
check "plain root (no SUDO_*): saves into HOME's file as before" \
    grep -qF "saves into $T/roothome/.config/glovepup/glovepup.conf" "$T/plain.out"

# --- saving: a missing ~/.config is created as the user ------------------------------
as_sudo "$G" calibrate --headless --trace "$T/meta.trace" -o "$conf" >"$T/save.out" 2>"$T/save.err"
rc=$?
check "calibrate under sudo saves into the user's file (exit 0)" [ $rc -eq 0 -a -s "$conf" ]
check "the saved file is the user's (uid:gid $U:$U)" [ "$(who "$conf")" = "$U:$U 644" ]
check "~/.config and ~/.config/glovepup were created as the user" \
    sh -c "[ \"\$(stat -c %u '$H/.config')\" = $U ] && [ \"\$(stat -c %u '$H/.config/glovepup')\" = $U ]"
check "nothing in the user's home belongs to root (or anyone else)" all_users "$H"
check "nothing was written into root's HOME" sh -c "[ -z \"\$(ls -A '$T/roothome')\" ]"
as_sudo "$G" calibrate --show >"$T/show2.out" 2>&1
check "calibrate --show under sudo reads the user's saved file" \
    grep -qF "# calibration: $conf" "$T/show2.out"
as_sudo "$G" config >"$T/config.out" 2>&1
check "every command reads the user's file by default under sudo (glovepup config)" \
    grep -q '^ *\(left\.\)*min *= *-0\.[34]' "$T/config.out"

# a second save keeps the file and makes the backup, both the user's
as_sudo "$G" calibrate --headless --trace "$T/meta.trace" -o "$conf" >/dev/null 2>&1
check "a second save under sudo leaves file and .bak the user's" \
    [ "$(who "$conf")" = "$U:$U 644" -a "$(who "$conf.bak")" = "$U:$U 644" ]
check "still nothing in the user's home belongs to root" all_users "$H"

# --- sudo -E: HOME is the user's; same result ---------------------------------------
rm -rf "$H/.config"
as_sudo HOME="$H" "$G" calibrate --headless --trace "$T/meta.trace" -o "$conf" >/dev/null 2>&1
check "sudo -E (HOME kept): the save and ~/.config are the user's, nothing root's" \
    sh -c "[ -s '$conf' ] && [ -z \"\$(find '$H' ! -uid $U -print -quit)\" ]"
as_sudo HOME="$H" "$G" replay --headless "$top/traces/motion-walk.trace" >/dev/null 2>&1
check "sudo -E: replay creates nothing in the user's home (no ~/.cache)" \
    sh -c "[ ! -e '$H/.cache' ] && [ -z \"\$(find '$H' ! -uid $U -print -quit)\" ]"

# --- XDG_CONFIG_HOME: the user's is used, root's is not ----------------------------
mkdir -p "$T/rootxdg" "$T/userxdg" && chown "$U:$U" "$T/userxdg"
as_sudo XDG_CONFIG_HOME="$T/rootxdg" "$G" calibrate --show >"$T/xr.out" 2>&1
check "a root-owned XDG_CONFIG_HOME is ignored under sudo (the user's ~/.config)" \
    grep -qF "# calibration: $conf" "$T/xr.out"
as_sudo XDG_CONFIG_HOME="$T/userxdg" "$G" calibrate --show >"$T/xu.out" 2>&1
check "the user's own XDG_CONFIG_HOME is used under sudo" \
    grep -qF "saves into $T/userxdg/glovepup/glovepup.conf" "$T/xu.out"
as_sudo XDG_CONFIG_HOME="$T/userxdg" "$G" calibrate --headless --trace "$T/meta.trace" \
    -o "$T/userxdg/glovepup/glovepup.conf" >/dev/null 2>&1
check "a save into the user's XDG_CONFIG_HOME outside the home is the user's too" \
    all_users "$T/userxdg"

# --- the user's permissions decide: a link to root's file is not followed as root --
mkdir -p "$T/rootonly" && chmod 0755 "$T/rootonly"
printf '[workspace]\n' >"$T/rootonly/glovepup.conf" && chmod 0644 "$T/rootonly/glovepup.conf"
cp "$T/rootonly/glovepup.conf" "$T/rootonly.orig"
rm -f "$conf" "$conf.bak"
setpriv --reuid="$U" --regid="$U" --clear-groups ln -s "$T/rootonly/glovepup.conf" "$conf"
as_sudo "$G" calibrate --headless --trace "$T/meta.trace" -o "$conf" >/dev/null 2>"$T/link.err"
rc=$?
check "the user's link to a root file in its home: the save is refused (exit 2)" [ $rc -eq 2 ]
check "... the message names root's file and refuses it" \
    grep -qF "$T/rootonly/glovepup.conf: the file is read-only" "$T/link.err"
check "... and root's file is unchanged" cmp -s "$T/rootonly/glovepup.conf" "$T/rootonly.orig"
check "... with nothing left beside it" sh -c "[ \"\$(ls '$T/rootonly')\" = glovepup.conf ]"

# --- SUDO_* that do not agree with the passwd entry change nothing ------------------
unshare -m sh -c 'mount --bind "$1" /etc/passwd && shift && exec "$@"' sh "$T/passwd" \
    env -u XDG_CONFIG_HOME HOME="$T/roothome" SUDO_UID="$U" SUDO_GID="$U" SUDO_USER=someone \
    "$G" calibrate --show >"$T/bad.out" 2>&1
check "SUDO_USER not matching SUDO_UID's entry: root's own HOME, as without sudo" \
    grep -qF "saves into $T/roothome/.config/glovepup/glovepup.conf" "$T/bad.out"
