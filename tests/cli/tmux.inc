# SPDX-License-Identifier: MIT
# tmux.inc - sourced by the tests that drive the terminal UI through tmux (S names the
# session).  A private tmux server, its socket under TMUX_TMPDIR (which subshells inherit
# too): the tests never touch the user's own sessions, and the server, with the
# environment of this run, goes away with the test.
unset TMUX
TMUX_TMPDIR=$(mktemp -d "${TMPDIR:-/tmp}/gp-tmux.XXXXXX")
export TMUX_TMPDIR
cleanup() { tmux kill-server 2>/dev/null; rm -rf "$TMUX_TMPDIR"; }
trap cleanup EXIT
# One session that lives as long as the test: killing a test's session then never takes
# the server down, so the next new-session never races a server on its way out.
tmux new-session -d -s gp-keepalive -x 20 -y 5 "sleep 86400" 2>/dev/null
# fd 3 is the test's own output: diagnostics reach the log even from inside a `check`,
# which silences its command (tests/run shows them when the test fails).
exec 3>&1
cap() { tmux capture-pane -p -t "$S" 2>/dev/null; }
# wait_for PATTERN: until the pane shows PATTERN, polled every tenth of a second up to
# $WAIT_TENTHS times (default 300: a deadline of 30 s at least, which only a failure
# reaches, so a loaded machine is slow, never a failure); on a time-out the screen goes to $WAIT_DUMP when that is set, and to the
# log as "# " lines with what tmux knows of the pane
wait_for() {
	i=0
	while [ $i -lt "${WAIT_TENTHS:-300}" ]; do
		cap | grep -q -- "$1" && return 0
		sleep 0.1
		i=$((i + 1))
	done
	[ -n "${WAIT_DUMP:-}" ] && cap > "$WAIT_DUMP"
	{
		echo "# wait_for '$1': not seen in $((i / 10)).$((i % 10)) s; session $S:"
		tmux display -p -t "$S" \
		    '##  pane pid #{pane_pid}, dead #{pane_dead} (status #{pane_dead_status}), #{pane_width}x#{pane_height}, alternate screen #{alternate_on}' 2>&1
		cap | sed 's/^/#  | /'
	} >&3
	return 1
}
# wait_until CMD...: until CMD succeeds (its output discarded), polled as wait_for polls;
# for a screen condition wait_for cannot say in one pattern (a count, an absence)
wait_until() {
	i=0
	while [ $i -lt "${WAIT_TENTHS:-300}" ]; do
		"$@" >/dev/null 2>&1 && return 0
		sleep 0.1
		i=$((i + 1))
	done
	echo "# wait_until $*: not so in $((i / 10)).$((i % 10)) s" >&3
	return 1
}
