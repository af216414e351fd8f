#!/bin/sh
# SPDX-License-Identifier: MIT
# motion_report.sh - tools/motion_report (`make motion-report`): it replays traces given as
# arguments and prints one row each and an overall row, the same figures on every run and
# whatever the user's glovepup.conf says; bad traces and bad usage exit 2 with the file
# and line named.  (What the metrics compute is tests/core/test_motion_quality.c.)
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 1
mr=$(dirname "$GLOVEPUP")/tools/motion_report
T=$TESTS_TMP/motion_report
mkdir -p "$T/xdg/glovepup"
GLOVEPUP_DATADIR=$top/data
XDG_CONFIG_HOME=$T/none
export GLOVEPUP_DATADIR XDG_CONFIG_HOME

check() { # description command...
	d=$1
	shift
	if "$@" > /dev/null 2>&1; then echo "ok - $d"; else echo "not ok - $d"; fi
}

if [ ! -x "$mr" ]; then
	echo "not ok - motion_report is built beside the program ($mr)"
	exit 0
fi
"$mr" traces/motion-step-right.trace traces/one-leg.trace > "$T/a.out" 2> "$T/a.err"
rc=$?
check "motion_report: two traces replay (exit 0, nothing on stderr)" \
    sh -c "[ $rc -eq 0 ] && [ ! -s '$T/a.err' ]"
check "motion_report: one row per trace, then the overall row" \
    sh -c "grep -q '^motion-step-right.trace  *360 ' '$T/a.out' &&
        grep -q '^one-leg.trace  *180 ' '$T/a.out' && grep -q '^all (2 traces)  *540 ' '$T/a.out'"
check "motion_report: the header defines every metric" \
    sh -c "for w in slide lowest step com; do grep -q \"^  \$w  \" '$T/a.out' || exit 1; done"
"$mr" traces/motion-step-right.trace traces/one-leg.trace > "$T/b.out" 2>&1
check "motion_report: the same figures on a second run" cmp -s "$T/a.out" "$T/b.out"

# a user's configuration is read as `glovepup replay --headless` reads it: the make target
# points XDG_CONFIG_HOME at an empty directory so its figures are the defaults'
printf 'ik.leg_soften = 0.5\n' > "$T/xdg/glovepup/glovepup.conf"
XDG_CONFIG_HOME=$T/xdg "$mr" traces/motion-step-right.trace > "$T/c.out" 2>&1
check "motion_report: the header names the configuration file read" \
    grep -q "^configuration: $T/xdg/glovepup/glovepup.conf" "$T/c.out"
check "motion_report: without one, the built-in defaults" \
    grep -q '^configuration: built-in defaults' "$T/a.out"

"$mr" traces/one-leg.trace tests/traces/bad/nan.trace > "$T/d.out" 2> "$T/d.err"
rc=$?
check "motion_report: a bad trace exits 2" sh -c "[ $rc -eq 2 ]"
check "motion_report: ... naming its file and line on stderr" \
    grep -q 'tests/traces/bad/nan.trace:2' "$T/d.err"
check "motion_report: ... and the good traces are still reported, the bad one marked" \
    sh -c "grep -q '^one-leg.trace  *180 ' '$T/d.out' && grep -q '^nan.trace  *not replayed' '$T/d.out'"
"$mr" "$T/missing.trace" > /dev/null 2> "$T/e.err"
rc=$?
check "motion_report: a missing trace exits 2, named" \
    sh -c "[ $rc -eq 2 ] && grep -q 'missing.trace' '$T/e.err'"
"$mr" > /dev/null 2> "$T/f.err"
rc=$?
check "motion_report: no trace is a usage error (exit 2)" \
    sh -c "[ $rc -eq 2 ] && grep -q '^usage: motion_report' '$T/f.err'"
