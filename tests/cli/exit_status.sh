#!/bin/sh
# SPDX-License-Identifier: MIT
# exit_status.sh - every row of the EXIT STATUS table of glovepup(1), run: each command
# that reads a file named on its command line, given a missing file, a directory, an
# unreadable file and a malformed one, exits with the status the table gives.  The rows
# are read from the man page, so the table and the program cannot drift apart; an
# unreadable file's message says why (Permission denied).  Commands
# with a screen run in a tmux pane (without a terminal they would refuse first).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/exit_status
mkdir -p "$T/dir"
export GLOVEPUP_DATADIR="$top/data" XDG_CONFIG_HOME="$T/xdg"
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }

# the table: ".It Li COMMAND Ta S Ta S Ta S Ta S" lines of the EXIT STATUS section
sed -n '/^\.Sh EXIT STATUS/,/^\.Sh /p' "$top/man/glovepup.1" | sed -n 's/^\.It Li //p' |
    sed 's/\\-/-/g; s/ Ta /|/g' > "$T/rows"
n=$(wc -l < "$T/rows" | tr -d ' ')
if [ "$n" -ge 10 ]; then ok "the EXIT STATUS table has $n rows"; else nok "the EXIT STATUS table has $n rows"; fi
# every command that takes a file is in it
for c in "replay --headless" "replay FILE" "export" "calibrate --headless" "calibrate --show" \
    "test" "bvh info" "bvh convert" "config --config" "devices --config" "record"; do
	if grep -q "^$c" "$T/rows"; then ok "the table has a row for $c"; else nok "the table has a row for $c"; fi
done

printf '\001 not a file of any kind [\n' > "$T/bad"
# Root reads any file: as root, the unreadable cases run as uid 65534 (setpriv), with the
# file in a directory that user can search, so that only the file itself is refused.
U=$(mktemp -d "${TMPDIR:-/tmp}/glovepup-exit.XXXXXX") || exit 1
trap 'rm -rf "$U"' EXIT
chmod 755 "$U"
printf 'glovepup-trace 1\n' > "$U/unreadable"
chmod 000 "$U/unreadable"
root=0 asuser=""
if cat "$U/unreadable" >/dev/null 2>&1; then
	root=1
	command -v setpriv >/dev/null 2>&1 &&
	    asuser="setpriv --reuid=65534 --regid=65534 --clear-groups" && root=0
fi

have_tmux=0
if command -v tmux >/dev/null 2>&1; then
	have_tmux=1
	. "$(dirname "$0")/tmux.inc"
fi
S=gp-exit-$$

# status CMD [AS]: run CMD (FILE and OUT substituted), as AS when given ("setpriv ...");
# print its exit status
status() {
	run="${2:+$2 }$G"
	case $1 in
	demo*|virtual*|live*|"replay "[!-]*)
		[ $have_tmux = 1 ] || { echo skip; return; }
		rm -f "$T/rc"
		tmux new-session -d -s "$S" -x 80 -y 24 "TERM=xterm-256color $run $1 2>'$T/err'; echo \$? > '$T/rc'"
		i=0
		while [ $i -lt 300 ] && [ ! -s "$T/rc" ]; do sleep 0.1; i=$((i + 1)); done
		tmux kill-session -t "$S" 2>/dev/null
		cat "$T/rc" 2>/dev/null || echo none
		;;
	*)
		# shellcheck disable=SC2086
		$run $1 >/dev/null 2>"$T/err" </dev/null
		echo $?
		;;
	esac
}

while IFS='|' read -r cmd s_missing s_dir s_unread s_bad; do
	for kind in missing directory unreadable malformed; do
		case $kind in
		missing) f=$T/no-such-file want=$s_missing label="a missing file" ;;
		directory) f=$T/dir want=$s_dir label="a directory" ;;
		unreadable) f=$U/unreadable want=$s_unread label="an unreadable file" ;;
		malformed) f=$T/bad want=$s_bad label="a malformed file" ;;
		esac
		if [ $kind = unreadable ] && [ $root = 1 ]; then
			echo "ok - $cmd, $label # SKIP running as root without setpriv, every file is readable"
			continue
		fi
		c=$(echo "$cmd" | sed "s|FILE|$f|; s|OUT|$T/out.x|")
		if [ $kind = unreadable ]; then got=$(status "$c" "$asuser"); else got=$(status "$c"); fi
		if [ "$got" = skip ]; then
			echo "ok - $cmd, $label # SKIP tmux is not installed"
		elif [ "$got" = "$want" ] && grep -q "^glovepup [a-z0-9]*: .*$(basename "$f")" "$T/err" &&
		    { [ $kind != unreadable ] || grep -q "Permission denied" "$T/err"; }; then
			ok "$cmd, $label: exit $want, the message names the file$([ $kind = unreadable ] && [ -n "$asuser" ] && echo " (as uid 65534)")"
		else
			nok "$cmd, $label: exit $got, want $want; stderr: $(head -c 200 "$T/err")"
		fi
	done
done < "$T/rows"
