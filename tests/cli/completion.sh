#!/bin/sh
# SPDX-License-Identifier: MIT
# completion.sh - the bash and zsh completions (completions/): commands, a command's
# options as its --help gives them, bvh's four subcommands, trace files for replay, the
# fixed values of --source (trace:FILE), --step, --raw, --joints, --up and replay --output,
# and no files for devices -r.  zsh's runs in Debian's zsh with the completion system's
# builtins stood in for (see zcomp).
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/completion
mkdir -p "$T/d"
export GLOVEPUP_DATADIR="$top/data"
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
: > "$T/d/take.trace"
: > "$T/d/other.txt"
: > "$T/d/walk.bvh"

if ! command -v bash >/dev/null 2>&1; then
	echo "ok - bash completion # SKIP bash is not installed"
else
	# comp WORD...: what bash completes for the last word, sorted, on one line
	comp() {
		(cd "$T/d" && bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
		    _glovepup; printf "%s\n" "${COMPREPLY[@]}" | sort | tr "\n" " "' \
		    sh "$top/completions/glovepup.bash" "$G" "$@")
	}
	check_comp() { # description, expected, words...
		d=$1 want=$2; shift 2
		got=$(comp "$@")
		if [ "$got" = "$want" ]; then ok "bash: $d"; else nok "bash: $d: got '$got', want '$want'"; fi
	}
	check_comp "a command from its start" "replay " rep
	check_comp "commands from the program's own list" "demo devices " de
	check_comp "help and version are commands too" "help " hel
	check_comp "global options" "--help --version " --
	check_comp "replay's options from replay --help" "--heading --headless --help " replay --he
	check_comp "calibrate --sh: --show" "--show " calibrate --sh
	check_comp "bvh's subcommands" "convert " bvh c
	check_comp "replay completes trace files" "take.trace " replay ""
	check_comp "test completes trace files" "take.trace " test ""
	check_comp "test -j takes a number: no files" " " test -j ""
	check_comp "test --jobs takes a number: no files" " " test --jobs ""
	check_comp "test --de: --defaults" "--defaults " test --de
	check_comp "devices -j is --json: files as before" "other.txt take.trace walk.bvh " devices -j ""
	check_comp "bvh info completes BVH files" "walk.bvh " bvh info ""
	check_comp "help completes commands" "export " help exp
	check_comp "bvh offers all four subcommands" "convert info joints retarget " bvh ""
	check_comp "record --source: its fixed values" "p5 trace: virtual " record --source ""
	check_comp "calibrate -s v: virtual" "virtual " calibrate -s v
	check_comp "record -s trace:: trace files" "trace:take.trace " record -s trace:
	check_comp "record -s trace: as bash splits it at the colon" "take.trace " record -s trace : ""
	check_comp "calibrate --step: the steps" "fingers ranges rest sweep " calibrate --step ""
	check_comp "replay --raw: decode or ignore" "decode ignore " replay --headless --raw ""
	check_comp "export --raw d: decode" "decode " export --raw d
	check_comp "replay --joints: all or none" "all none " replay --headless --joints ""
	check_comp "bvh info --up: y or z" "y z " bvh info --up ""
	check_comp "replay --output: json or none" "json none " replay --headless --output ""
	check_comp "export -o: files" "other.txt take.trace walk.bvh " export -o ""
	check_comp "devices -r is --right, a USB path: no files" " " devices -r ""
	check_comp "devices --left: no files" " " devices --left ""
	check_comp "calibrate -r is --record: files" "other.txt take.trace walk.bvh " calibrate -r ""
	# every option replay --help prints is offered, and nothing else
	"$G" replay --help | grep -o -- '--[a-z][-a-z0-9]*' | sort -u | tr '\n' ' ' > "$T/want"
	check_comp "replay --: every option of replay --help" "$(cat "$T/want")" replay --
fi

if ! command -v zsh >/dev/null 2>&1; then
	echo "ok - zsh completion # SKIP zsh is not installed (the file is only checked for syntax by zsh)"
else
	if zsh -n "$top/completions/_glovepup"; then ok "zsh: the completion parses"; else nok "zsh: the completion parses"; fi
	# zcomp WORD...: run the completion function in zsh with words and CURRENT set, and
	# compadd (matching against PREFIX as it does), compset and _files standing in for the
	# completion system's builtins, which only exist inside a completion widget; what it
	# offers, sorted, on one line
	zcomp() {
		(cd "$T/d" && zsh -f -c '
		    f=$1; shift
		    compadd() {
			local suf="" a
			while [[ $1 == -* ]]; do
				case $1 in
				-a) shift; for a in ${(P)1}; do [[ $a == ${PREFIX}* ]] && print -r -- "$a"; done; return ;;
				-S) shift; suf=$1 ;;
				esac
				shift
			done
			for a in "$@"; do [[ $a == ${PREFIX}* ]] && print -r -- "$a$suf"; done
		    }
		    compset() { [[ $1 == -P && $PREFIX == ${~2}* ]] && PREFIX=${PREFIX#${~2}} }
		    _files() {
			local g="*"
			[[ $1 == -g ]] && g=$2
			for a in ${PREFIX}${~g}(N); do print -r -- "file:$a"; done
		    }
		    words=("$@"); CURRENT=$#; PREFIX=${words[CURRENT]}
		    . "$f"' zsh "$top/completions/_glovepup" "$G" "$@" | sort | tr "\n" " ")
	}
	zcheck() { # description, expected, words...
		d=$1 want=$2; shift 2
		got=$(zcomp "$@")
		if [ "$got" = "$want" ]; then ok "zsh: $d"; else nok "zsh: $d: got '$got', want '$want'"; fi
	}
	zcheck "a command from its start" "record replay " re
	zcheck "bvh offers all four subcommands" "convert info joints retarget " bvh ""
	zcheck "record --source: its fixed values" "p5 trace: virtual " record --source ""
	zcheck "record -s trace:: trace files" "file:take.trace " record -s trace:
	zcheck "calibrate --step: the steps" "fingers ranges rest sweep " calibrate --step ""
	zcheck "replay --raw, --joints, --output: fixed values" "decode ignore " replay --raw ""
	zcheck "replay --joints: all or none" "all none " replay --headless --joints ""
	zcheck "replay --output: json or none" "json none " replay --headless --output ""
	zcheck "bvh info --up: y or z" "y z " bvh info --up ""
	zcheck "devices -r: no files" "" devices -r ""
	zcheck "replay completes trace files" "file:take.trace " replay ""

	# and in an interactive zsh with compinit, through tmux: what a person sees on Tab
	if command -v tmux >/dev/null 2>&1; then
		. "$(dirname "$0")/tmux.inc"
		S=gp-zsh-$$
		mkdir -p "$T/zd" "$T/bin"
		ln -sf "$G" "$T/bin/glovepup"
		printf '%s\n' "fpath=($top/completions \$fpath)" 'autoload -U compinit && compinit -u -D' \
		    "path=($T/bin \$path)" 'PS1="%% "' > "$T/zd/.zshrc"
		tmux new-session -d -s "$S" -x 120 -y 30 "cd '$T/d' && ZDOTDIR='$T/zd' zsh -i"
		wait_for '^%' >/dev/null
		# Keys typed while zsh is still redrawing after C-c can be dropped by ZLE on a
		# loaded machine: each try waits for the fresh prompt first, and a second try
		# types the line again; each wait has the 30 s deadline of tmux.inc.
		ztab() { # description, pattern on the screen, words typed before Tab
			seen=0
			for try in 1 2; do
				tmux send-keys -t "$S" C-c
				tmux send-keys -t "$S" C-l
				wait_for '^% *$' >/dev/null
				tmux send-keys -t "$S" "$3" Tab
				if wait_for "$2" >/dev/null; then seen=1; break; fi
			done
			if [ $seen -eq 1 ]; then ok "zsh, interactive: $1"
			else nok "zsh, interactive: $1: '$2' not seen: $(cap | grep -v '^$' | tail -n 2 | tr '\n' ' ')"; fi
		}
		ztab "bvh offers all four subcommands" 'convert *info *joints *retarget' 'glovepup bvh '
		ztab "record -s trace: completes trace files" 'take\.trace' 'glovepup record -s trace:'
		ztab "calibrate --step offers the steps" 'fingers *ranges *rest *sweep' 'glovepup calibrate --step '
		ztab "replay --output offers json and none" 'json *none' 'glovepup replay --headless --output '
		tmux kill-session -t "$S" 2>/dev/null
	else
		echo "ok - zsh, interactive # SKIP tmux is not installed"
	fi
fi
