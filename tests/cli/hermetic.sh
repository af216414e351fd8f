#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/hermetic.sh - the tests never read the user's files: tests/run gives every test
# a home, configuration, cache, data and runtime directory of its own under TESTS_TMP, and
# runs the traces with `glovepup test --defaults`.  A user's calibrated glovepup.conf is
# planted where the search finds it, to show that it would fail the shipped traces and
# that neither tests/run nor --defaults lets it in; and that tests/run fails a test that
# leaves a process running.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/hermetic
top=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$T"

check() { # what, then a shell command that must succeed
	if sh -c "$2"; then echo "ok - $1"; else echo "not ok - $1"; fi
}

# --- the environment tests/run gives -------------------------------------------------------
for v in HOME XDG_CONFIG_HOME XDG_CACHE_HOME XDG_DATA_HOME XDG_STATE_HOME XDG_RUNTIME_DIR; do
	eval "val=\${$v:-}"
	case $val in
	"$TESTS_TMP"/*) [ -d "$val" ] && echo "ok - $v is this run's own directory" ||
	    echo "not ok - $v is this run's own directory ($val is missing)" ;;
	*) echo "not ok - $v is this run's own directory (it is '$val', outside $TESTS_TMP)" ;;
	esac
done
check "XDG_RUNTIME_DIR is private (mode 0700)" \
    '[ "$(stat -c %a "$XDG_RUNTIME_DIR")" = 700 ]'
check "no glovepup.conf where the search looks" \
    '[ ! -e "$XDG_CONFIG_HOME/glovepup/glovepup.conf" ] && [ ! -e "$HOME/.config/glovepup/glovepup.conf" ]'

# --- a user's calibration --------------------------------------------------------------
# What `glovepup calibrate` saved after a session with the virtual glove: a small box
# about the rest point and narrowed finger ranges (ux.md §2).  The shipped traces are
# written against the defaults, so under it their assertions fail.
U=$T/user
mkdir -p "$U/xdg/glovepup" "$U/home/.config/glovepup"
cat > "$U/xdg/glovepup/glovepup.conf" <<'CONF'
# saved by glovepup calibrate
[workspace.left]
min = -0.135 0.036 -0.65
max = 0.15 0.173 -0.5
[workspace.right]
min = -0.135 0.036 -0.65
max = 0.15 0.173 -0.5
[fingers.left]
min = 0.1 0.1 0.1 0.1 0.1
max = 0.8 0.8 0.8 0.8 0.8
[fingers.right]
min = 0.1 0.1 0.1 0.1 0.1
max = 0.8 0.8 0.8 0.8 0.8
CONF
cp "$U/xdg/glovepup/glovepup.conf" "$U/home/.config/glovepup/glovepup.conf"
TR=$top/traces/key-postures.trace

# the user's own environment, as a `glovepup test` without isolation sees it
XDG_CONFIG_HOME=$U/xdg HOME=$U/home "$G" test -j 1 "$TR" > "$T/user.out" 2> "$T/user.err"
rc=$?
check "the planted calibration fails the shipped trace under a plain 'glovepup test' (exit 1)" \
    '[ '$rc' -eq 1 ] && tail -n 1 "'"$T"'/user.out" | grep -Eq "^[0-9]+ passed, [1-9][0-9]* failed$"'
grep -qxF "glovepup test: configuration: $U/xdg/glovepup/glovepup.conf (use --defaults for the built-in ones)" \
    "$T/user.err" && echo "ok - ... and names that file on standard error" ||
    echo "not ok - ... and names that file on standard error ($(cat "$T/user.err"))"
env -u XDG_CONFIG_HOME HOME="$U/home" "$G" test -j 1 "$TR" > /dev/null 2> "$T/home.err"
rc=$?
check "the one under HOME (no XDG_CONFIG_HOME) fails it too, and is named" \
    '[ '$rc' -eq 1 ] && grep -qF "'"$U"'/home/.config/glovepup/glovepup.conf" "'"$T"'/home.err"'

XDG_CONFIG_HOME=$U/xdg HOME=$U/home "$G" test -j 1 --defaults "$TR" > "$T/def.out" 2> "$T/def.err"
rc=$?
check "--defaults: the same trace passes with the calibration in place (exit 0)" \
    '[ '$rc' -eq 0 ] && tail -n 1 "'"$T"'/def.out" | grep -Eq "^[1-9][0-9]* passed, 0 failed$"'
check "--defaults: says so, and reads no file" \
    'grep -qxF "glovepup test: configuration: the built-in defaults (--defaults), no file read" "'"$T"'/def.err"'
mkdir -p "$U/bad/glovepup"
printf 'this is not\n[a config\n' > "$U/bad/glovepup/glovepup.conf"
XDG_CONFIG_HOME=$U/bad "$G" test "$TR" > /dev/null 2>&1
rc1=$?
XDG_CONFIG_HOME=$U/bad "$G" test --defaults "$TR" > /dev/null 2>&1
rc=$?
check "--defaults never reads the file (a malformed one, exit 2 without it, changes nothing)" \
    '[ '$rc1' -eq 2 ] && [ '$rc' -eq 0 ]'
"$G" test --defaults --config "$U/xdg/glovepup/glovepup.conf" "$TR" > /dev/null 2> "$T/both.err"
rc=$?
check "--defaults with --config is bad usage (exit 2), said in one line" \
    '[ '$rc' -eq 2 ] && grep -q "defaults and --config exclude each other" "'"$T"'/both.err"'
"$G" test --config "$U/xdg/glovepup/glovepup.conf" "$TR" > /dev/null 2> "$T/cfg.err"
check "--config FILE is named as the configuration used" \
    'grep -qxF "glovepup test: configuration: '"$U"'/xdg/glovepup/glovepup.conf (--config)" "'"$T"'/cfg.err"'

# --- tests/run itself, in the user's environment ---------------------------------------
# Its trace step alone, on the trace above, started with the calibration where the search
# finds it: it passes only while tests/run keeps the user's configuration out (its own
# XDG_CONFIG_HOME and HOME, and --defaults).
(cd "$top" && XDG_CONFIG_HOME=$U/xdg HOME=$U/home TMPDIR=$T TESTS_ONLY=traces TESTS_TRACES=$TR \
    sh tests/run "$(dirname "$G")") > "$T/run.out" 2>&1
rc=$?
if [ $rc -eq 0 ] && tail -n 1 "$T/run.out" | grep -Eq '^[1-9][0-9]* passed, 0 failed, 0 skipped$'; then
	echo "ok - tests/run, started with a calibrated glovepup.conf in reach, passes the trace ($(tail -n 1 "$T/run.out"))"
else
	echo "not ok - tests/run, started with a calibrated glovepup.conf in reach, passes the trace (exit $rc)"
	sed 's/^/#   /' "$T/run.out"
fi

# --- no test leaves a process behind ---------------------------------------------------
# A shell test that leaves a sleep running: tests/run fails it, names the process and
# ends it by its PID (found by the marker this run's processes carry in their environment).
printf '#!/bin/sh\nsleep 600 &\necho $! > "%s"\necho "ok - a test that leaves a process behind"\n' \
    "$T/leak.pid" > "$T/leak.sh"
(cd "$top" && TMPDIR=$T TESTS_ONLY=cli TESTS_CLI=$T/leak.sh sh tests/run "$(dirname "$G")") \
    > "$T/leak.out" 2>&1
rc=$?
lp=$(cat "$T/leak.pid" 2>/dev/null)
if [ $rc -ne 0 ] && [ -n "$lp" ] && grep -q "not ok - .*leak.sh left process $lp running: sleep 600" "$T/leak.out" &&
    tail -n 1 "$T/leak.out" | grep -q '^1 passed, 1 failed, 0 skipped$'; then
	echo "ok - tests/run fails a test that leaves a process running, and names it"
else
	echo "not ok - tests/run fails a test that leaves a process running, and names it (exit $rc)"
	sed 's/^/#   /' "$T/leak.out"
fi
# (ended: gone, or a zombie its new parent has yet to reap)
if [ -n "$lp" ] && { [ ! -d "/proc/$lp" ] || grep -q '^State:.*Z' "/proc/$lp/status" 2>/dev/null; }; then
	echo "ok - ... and ends that process by its PID"
else
	echo "not ok - ... and ends that process by its PID ($lp still runs)"
	[ -n "$lp" ] && kill "$lp" 2>/dev/null
fi
