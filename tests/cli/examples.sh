#!/bin/sh
# SPDX-License-Identifier: MIT
# examples.sh - every command of README.md's command blocks and of the EXAMPLES sections
# of man/glovepup.1 and man/glovepup-trace.5 runs as written and exits as documented; the
# configuration blocks of README.md and of glovepup.conf(5) EXAMPLES load.
#
# The commands are read from the documents themselves: README.md's indented lines that
# start with ./glovepup, glovepup, make, sh or sudo (a trailing "# comment" dropped), and
# the man pages' ".Dl $ " lines.  Each must have a row in the table below, which says how
# it runs and the exit status it must give; a command without a row fails, and so does a
# row whose command no longer appears.  The commands of one document run in its order in
# a scratch directory of their own (later ones read what earlier ones wrote), which holds
# traces/, data/ and tests/ as links to the checkout's; README.md's runs as ./glovepup,
# a link to $GLOVEPUP, the man pages' as glovepup from a PATH directory holding that link.
#
# How a row runs (MODE):
#   run   bash -c 'COMMAND' with standard input /dev/null, under a 120 s timeout
#   tui   in an 80x24 tmux pane; once the pane shows PATTERN (or the command has already
#         exited: PATTERN "-") the test presses q, then waits for the exit status.  The
#         interactive commands: live, demo, virtual, replay, the calibration wizard and
#         record --source virtual.
#   p5    as tui, for the P5 calibration wizard, which without a glove exits at once with
#         status 1 ("no P5 glove for the wizard", glovepup(1) EXIT STATUS); SKIP when
#         `glovepup devices --json` sees a P5, as the wizard would then start.
#   int   in the background; once FILE (PATTERN) exists, SIGINT, as Ctrl-C does.  record
#         from a P5 glove or a VMC tracker that is not there waits for one to appear,
#         having opened FILE.part, and ends its take on SIGINT with status 0.
#   make  make -n with the same arguments in the checkout: the goal exists and parses.
#         Not run for real: they build, install, fuzz or recurse into `make check`.
#   skip  not run, with the reason: it installs packages (scripts/deps, apt) or needs sudo.
# The rows with --source vmc receive on UDP port 39540, as written; when another program
# holds that port at the time (a VMC receiver, another test run on this machine), they
# SKIP, naming the error `glovepup devices --json` gives.
# Every wait has a deadline of 30 s (tmux.inc's wait_for), reached only by a failure.
# Commands that name 13_29.bvh (a CMU download, not part of glovepup) run on a CMU
# jumping-jacks fixture copied under that name from $SHARED/fixtures/bvh, and SKIP
# without it.  The Blender console line is checked to be Python (python3 -c, SKIP
# without python3).  The man pages' `less` is the real one when installed (it copies
# when its output is not a terminal), else a `cat` in the PATH directory.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}
. "$top/tests/cli/tmux.inc"
unset MAKEFLAGS MFLAGS MAKELEVEL

# DOC MODE STATUS PATTERN COMMAND (PATTERN "-" when the mode needs none)
table() {
	cat <<'EOF'
README run 0 - ./glovepup devices
README run 0 - ./glovepup devices --json
README tui 0 view ./glovepup
README p5 1 - ./glovepup calibrate
README run 0 - ./glovepup calibrate --show
README run 0 - ./glovepup calibrate --show --json
README run 0 - ./glovepup calibrate --headless --trace traces/calibration-session.trace -o calib.conf
README run 0 - ./glovepup config
README run 0 - ./glovepup help calibrate
README run 0 - ./glovepup cal --help
README tui 0 view ./glovepup virtual
README tui 0 view ./glovepup live --source vmc
README run 0 - ./glovepup devices
README tui 1 review ./glovepup calibrate --source vmc
README int 0 hands.trace.part ./glovepup record --source vmc -o hands.trace
README tui 0 view ./glovepup live --source gamepad
README int 0 take.trace.part ./glovepup record -o take.trace
README tui 0 view ./glovepup record -o take.trace --force --source virtual
README tui 0 view ./glovepup replay take.trace
README run 0 - ./glovepup replay --headless --joints all take.trace
README run 0 - ./glovepup test --defaults traces/
README run 0 - ./glovepup test --defaults -j 1 traces/*.trace
README run 0 - ./glovepup export -o take.bvh take.trace
README run 0 - ./glovepup bvh info 13_29.bvh
README run 0 - ./glovepup bvh retarget -o check.bvh 13_29.bvh
README tui 0 view ./glovepup demo --vmc
README tui 0 view ./glovepup virtual --vmc=192.0.2.20:39539
README run 0 - ./glovepup replay --headless --output none --vmc take.trace
README make 0 - make
README make 0 - make check
README make 0 - make check SANITIZE=1
README make 0 - make bench
README make 0 - make motion-report
README make 0 - make docs
README make 0 - make long-trace
README make 0 - make fuzz FUZZ_SECONDS=600
README make 0 - make install PREFIX=/usr/local DESTDIR=/tmp/stage
README make 0 - make uninstall
README make 0 - make uninstall-udev
README make 0 - make interop
README make 0 - make demo
README skip 0 - sh scripts/deps --deb
README make 0 - make deb
README skip 0 - sudo apt install ./build/deb/glovepup_0.1.0_amd64.deb
glovepup.1 run 0 - glovepup config | less
glovepup.1 run 1 - glovepup config traces/wrist-follow.trace | diff <(glovepup config) -
glovepup.1 run 0 - glovepup test --defaults traces/*.trace
glovepup.1 run 0 - glovepup replay --headless --joints RightHand,Hips traces/motion-walk.trace
glovepup.1 run 0 - glovepup replay --headless --raw ignore tests/traces/p5-raw.trace
glovepup.1 run 0 - glovepup record -o copy.trace --source trace:traces/one-leg.trace --speed 0
glovepup.1 tui 0 view glovepup record --source virtual -o take.trace
glovepup.1 run 0 - glovepup test take.trace
glovepup.1 run 0 - glovepup export --fps 30 -o walk.bvh traces/motion-walk.trace
glovepup.1 run 0 - glovepup bvh info walk.bvh
glovepup.1 run 0 - glovepup bvh info --json --up y walk.bvh
glovepup.1 run 0 - glovepup bvh convert --out-scale 100 -o walk_cm.bvh walk.bvh
glovepup.1 run 0 - glovepup bvh convert --scale 0.0564444 -o jacks_m.bvh 13_29.bvh
glovepup.1 run 0 - glovepup bvh retarget -o jacks_on_character.bvh 13_29.bvh
glovepup.1 make 0 - make motions
glovepup.1 run 0 - glovepup devices
glovepup.1 run 0 - glovepup config > stage.conf
glovepup.1 run 0 - glovepup devices --config stage.conf
glovepup.1 run 0 - glovepup p5 decode --json 06ededb31d4f 090403
glovepup.1 run 0 - printf '06ededb31d4f\n090403\n' | glovepup p5 decode
glovepup.1 tui 0 view glovepup demo
glovepup.1 tui 0 view glovepup virtual
glovepup.1 tui 0 view glovepup replay --paused --ascii traces/motion-walk.trace
glovepup.1 tui 0 view glovepup live --fps 15 --log glovepup.log
glovepup.1 tui 1 review glovepup calibrate --source virtual --record calib.trace
glovepup.1 run 0 - glovepup calibrate --headless --trace traces/calibration-session.trace -o test.conf
glovepup.1 p5 1 - glovepup calibrate --step fingers
glovepup.1 run 0 - glovepup calibrate --show
glovepup.1 tui 0 view glovepup demo --vmc
glovepup.1 run 0 - glovepup replay --headless --output none --vmc=192.0.2.20:39539 take.trace
glovepup-trace.5 run 0 - glovepup test example.trace
glovepup-trace.5 run 0 - glovepup replay --headless --joints RightHand,Hips example.trace
glovepup-trace.5 run 0 - glovepup record -o session.trace --source trace:example.trace --speed 0
glovepup-trace.5 run 0 - glovepup replay --headless --raw ignore session.trace
glovepup-trace.5 run 0 - glovepup replay --headless --output none traces/motion-walk.trace
EOF
}
skip_reason_for() {
	case "$1" in
	"sh scripts/deps --deb") echo "it installs the packaging tools with apt-get" ;;
	sudo*) echo "it needs sudo and the package make deb builds" ;;
	esac
}

# --- the commands as the documents have them ---------------------------------------
readme_cmds() {
	sed -n 's/^    \(\(\.\/glovepup\|glovepup\|make\|sh\|sudo\)\( .*\)\{0,1\}\)$/\1/p' "$top/README.md" |
	    sed 's/ \{1,\}# .*$//; s/ *$//'
}
man_cmds() {
	awk '/^\.Sh EXAMPLES/ { p = 1; next } /^\.Sh / { p = 0 } p && /^\.Dl \$ / { sub(/^\.Dl \$ /, ""); print }' \
	    "$top/man/$1" | sed 's/\\-/-/g; s/\\e/\\/g'
}
# the Nth literal display of a man page's EXAMPLES
man_block() { # page N
	awk -v n="$2" '/^\.Sh EXAMPLES/ { p = 1; next } /^\.Sh / { p = 0 }
	    p && /^\.Bd -literal/ { k++; if (k == n) { b = 1; next } }
	    b && /^\.Ed/ { b = 0 } b { print }' "$top/man/$1" | sed 's/\\-/-/g; s/\\e/\\/g'
}
docs_of() { case "$1" in README) readme_cmds ;; *) man_cmds "$1" ;; esac; }

for doc in README glovepup.1 glovepup-trace.5; do
	docs_of "$doc" > "$T/doc.$doc"
	table | awk -v d="$doc" '$1 == d' | cut -d ' ' -f 5- > "$T/tab.$doc"
	if [ ! -s "$T/doc.$doc" ]; then
		echo "not ok - $doc: no example command found (has the block format changed?)"
		continue
	fi
	while IFS= read -r c; do
		grep -qxF -- "$c" "$T/tab.$doc" ||
		    echo "not ok - $doc: \`$c\` has no row in tests/cli/examples.sh (say how it runs and exits)"
	done < "$T/doc.$doc"
	while IFS= read -r c; do
		grep -qxF -- "$c" "$T/doc.$doc" ||
		    echo "not ok - $doc: the row \`$c\` of tests/cli/examples.sh is no longer an example"
	done < "$T/tab.$doc"
done
bare=$(grep -c '^    glovepup\( \|$\)' "$top/README.md")
if [ "$bare" -eq 0 ]; then
	echo "ok - no README block runs a bare glovepup (the quick start leaves ./glovepup)"
else
	echo "not ok - $bare README block lines run a bare glovepup, which the quick start does not install"
fi

# --- scratch directories ----------------------------------------------------------------
fix=""
for f in "${SHARED:-/nonexistent}/fixtures/bvh/ad_cmu1_jumping_jacks.bvh"; do [ -f "$f" ] && fix=$f; done
mkdir -p "$T/ex/bin" "$T/ex/README/mocap" "$T/ex/man" || exit 2
ln -s "$G" "$T/ex/bin/glovepup"
command -v less >/dev/null 2>&1 || { printf '#!/bin/sh\nexec cat "$@"\n' > "$T/ex/bin/less"; chmod +x "$T/ex/bin/less"; }
for d in README man; do
	for l in traces data tests; do ln -s "$top/$l" "$T/ex/$d/$l"; done
	[ -n "$fix" ] && cp "$fix" "$T/ex/$d/13_29.bvh"
done
ln -s "$G" "$T/ex/README/glovepup"
[ -n "$fix" ] && cp "$fix" "$T/ex/README/mocap/13_29.bvh"
man_block glovepup-trace.5 1 > "$T/ex/man/example.trace"

# --- running -----------------------------------------------------------------------------
p5_here=no
"$G" devices --json 2>/dev/null | grep -q '"usb":\[\]' || p5_here=yes
n=0
status_of() { # the status written by a tui run, once there
	[ -s "$1" ] && cat "$1"
}
drawn_or_done() { # pattern rcfile: the pane shows the pattern, or the command has ended
	[ -s "$2" ] || cap | grep -q -- "$1"
}
run_row() { # doc mode want pattern cmd
	doc=$1 mode=$2 want=$3 pat=$4 cmd=$5
	case $doc in README) dir=$T/ex/README ;; *) dir=$T/ex/man ;; esac
	n=$((n + 1))
	case $cmd in *13_29.bvh*)
		[ -z "$fix" ] && { echo "ok - $doc: $cmd # SKIP needs \$SHARED/fixtures/bvh (a CMU file)"; return; } ;;
	esac
	got=""
	case $cmd in *"--source vmc"*)
		busy=$("$G" devices --json 2>/dev/null | sed -n 's/.*"vmc":{[^}]*"error":\("[^"]*"\).*/\1/p')
		[ -n "$busy" ] && { printf "%s\n" "ok - $doc: $cmd # SKIP UDP 39540 is taken: $busy"; return; } ;;
	esac
	if [ "$mode" = p5 ]; then
		[ $p5_here = yes ] && { printf "%s\n" "ok - $doc: $cmd # SKIP a P5 glove is plugged in"; return; }
		mode=tui pat=-
	fi
	case $mode in
	skip)
		printf "%s\n" "ok - $doc: $cmd # SKIP $(skip_reason_for "$cmd")"
		return ;;
	make)
		set -- ${cmd#make}
		(cd "$top" && make -n --no-print-directory "$@") > "$T/out.$n" 2>&1
		got=$? ;;
	run)
		(cd "$dir" && PATH=$T/ex/bin:$PATH timeout 120 bash -c "$cmd") \
		    < /dev/null > "$T/out.$n" 2>&1
		got=$? ;;
	int)
		rm -f "$dir/$pat"
		(cd "$dir" && PATH=$T/ex/bin:$PATH exec bash -c "exec $cmd") \
		    < /dev/null > "$T/out.$n" 2>&1 &
		pid=$!
		if S=none wait_until test -e "$dir/$pat"; then
			kill -INT "$pid" 2>/dev/null
			wait "$pid"
			got=$?
		else
			kill -INT "$pid" 2>/dev/null
			wait "$pid"
			got="status $? without ever opening $pat"
		fi ;;
	tui)
		S=ex$n
		rcf=$T/rc.$n
		printf '%s\n' "cd '$dir' || exit" "PATH='$T/ex/bin':\$PATH LANG=C.UTF-8 TERM=xterm-256color" \
		    "export PATH LANG TERM" "$cmd 2>'$T/out.$n'" "echo \$? > '$rcf'" "sleep 86400" \
		    > "$T/tui.$n"
		tmux new-session -d -s "$S" -x 80 -y 24 "bash '$T/tui.$n'"
		shown=yes
		if [ "$pat" = - ]; then
			wait_until status_of "$rcf"
		elif wait_until drawn_or_done "$pat" "$rcf" && cap | grep -q -- "$pat"; then
			tmux send-keys -t "$S" q
			wait_until status_of "$rcf"
		else
			shown=no
		fi
		got=$(status_of "$rcf")
		[ -n "$got" ] || { got=none; cap >> "$T/out.$n"; }
		[ $shown = yes ] || got="status $got without ever showing '$pat'"
		tmux kill-session -t "$S" 2>/dev/null ;;
	esac
	if [ "$got" = "$want" ]; then
		printf "%s\n" "ok - $doc ($mode): $cmd exits $want"
	else
		printf "%s\n" "not ok - $doc ($mode): $cmd exits $got, not $want:"
		tail -n 15 "$T/out.$n" | sed 's/^/    /'
	fi
}
table > "$T/table"
while read -r doc mode want pat cmd; do
	run_row "$doc" "$mode" "$want" "$pat" "$cmd" < /dev/null
done < "$T/table"

# --- configuration blocks --------------------------------------------------------------
# README's [motion.jump] block, as a glovepup.conf beside mocap/13_29.bvh
awk '/^    \[motion\.jump\]/ { b = 1 } b && /^$/ { exit } b { sub(/^    /, ""); print }' \
    "$top/README.md" > "$T/ex/README/glovepup.conf"
if [ ! -s "$T/ex/README/glovepup.conf" ]; then
	echo "not ok - README: the [motion.jump] block is gone (update tests/cli/examples.sh)"
elif [ -z "$fix" ]; then
	echo "ok - README: the [motion.jump] block loads # SKIP needs \$SHARED/fixtures/bvh (a CMU file)"
elif out=$(cd "$T/ex/README" && "$G" config --config glovepup.conf 2>&1 >/dev/null); then
	echo "ok - README: the [motion.jump] block loads, its clip mocap/13_29.bvh with it"
else
	echo "not ok - README: the [motion.jump] block does not load: $out"
fi
# glovepup.conf(5) EXAMPLES: each block, in a directory whose clips/ holds "a clip of
# your own" (a copy of a built-in clip) for the rows that name one
mkdir -p "$T/ex/conf/clips"
cp "$top/data/motions/punch_right.bvh" "$T/ex/conf/clips/punch.bvh"
cp "$top/data/motions/punch_right.bvh" "$T/ex/conf/clips/uppercut.bvh"
k=1
while man_block glovepup.conf.5 $k > "$T/ex/conf/ex$k.conf" && [ -s "$T/ex/conf/ex$k.conf" ]; do
	if out=$(cd "$T/ex/conf" && "$G" config --config "ex$k.conf" 2>&1 >/dev/null); then
		echo "ok - glovepup.conf.5: EXAMPLES block $k loads"
	else
		echo "not ok - glovepup.conf.5: EXAMPLES block $k does not load: $out"
	fi
	k=$((k + 1))
done
[ $k -gt 1 ] || echo "not ok - glovepup.conf.5: no EXAMPLES block found"
# the Blender console line is Python
py=$(sed -n 's/^    \(import builtins.*\)$/\1/p' "$top/README.md")
if [ -z "$py" ]; then
	echo "not ok - README: the Blender console line is gone (update tests/cli/examples.sh)"
elif ! command -v python3 >/dev/null 2>&1; then
	echo "ok - README: the Blender console line is Python # SKIP no python3"
elif printf '%s\n' "$py" | python3 -c 'import ast, sys; ast.parse(sys.stdin.read())' 2>/dev/null; then
	echo "ok - README: the Blender console line is Python"
else
	echo "not ok - README: the Blender console line does not parse as Python"
fi
