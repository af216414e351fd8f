# tmux.inc - sourced by the tests that drive the terminal UI through tmux (S names the
# session).  A private tmux server, its socket under TMUX_TMPDIR (which subshells inherit
# too): the tests never touch the user's own sessions, and the server, with the
# environment of this run, goes away with the test.
unset TMUX
TMUX_TMPDIR=$(mktemp -d "${TMPDIR:-/tmp}/gp-tmux.XXXXXX")
export TMUX_TMPDIR
cleanup() { tmux kill-server 2>/dev/null; rm -rf "$TMUX_TMPDIR"; }
trap cleanup EXIT
cap() { tmux capture-pane -p -t "$S" 2>/dev/null; }
# wait_for PATTERN: until the pane shows PATTERN, up to $WAIT_TENTHS tenths of a second
# (default 50); on a time-out the screen goes to $WAIT_DUMP when that is set
wait_for() {
	i=0
	while [ $i -lt "${WAIT_TENTHS:-50}" ]; do
		cap | grep -q -- "$1" && return 0
		sleep 0.1
		i=$((i + 1))
	done
	[ -n "${WAIT_DUMP:-}" ] && cap > "$WAIT_DUMP"
	return 1
}
