#!/bin/sh
# completion.sh - the bash and zsh completions (completions/): commands, a command's
# options as its --help gives them, bvh's subcommands, and trace files for replay.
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
	# every option replay --help prints is offered, and nothing else
	"$G" replay --help | grep -o -- '--[a-z][-a-z0-9]*' | sort -u | tr '\n' ' ' > "$T/want"
	check_comp "replay --: every option of replay --help" "$(cat "$T/want")" replay --
fi

if ! command -v zsh >/dev/null 2>&1; then
	echo "ok - zsh completion # SKIP zsh is not installed (the file is only checked for syntax by zsh)"
else
	if zsh -n "$top/completions/_glovepup"; then ok "zsh: the completion parses"; else nok "zsh: the completion parses"; fi
fi
