# SPDX-License-Identifier: MIT
# glovepup.bash - bash completion for glovepup(1): commands, each command's options and
# the files and fixed values they take.  The commands and options are read from the program itself
# (`glovepup help`, `glovepup COMMAND --help`) when completing, so they never fall out of
# step with it.  Installed by `make install` as bash-completion/completions/glovepup.
_glovepup()
{
	local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
	local prog=${COMP_WORDS[0]} cmd=${COMP_WORDS[1]} words

	if [ "$COMP_CWORD" -eq 1 ]; then
		if [[ $cur == -* ]]; then
			words="-h --help -V --version"
		else
			words=$("$prog" help 2>/dev/null | awk '/^  [a-z]/ { print $1 }')
		fi
		COMPREPLY=($(compgen -W "$words" -- "$cur"))
		return
	fi
	case $cmd in
	bvh|p5)
		if [ "$COMP_CWORD" -eq 2 ]; then
			[ "$cmd" = bvh ] && words="info convert joints retarget" || words=decode
			COMPREPLY=($(compgen -W "$words" -- "$cur"))
			return
		fi
		;;
	help)
		words=$("$prog" help 2>/dev/null | awk '/^  [a-z]/ { print $1 }')
		COMPREPLY=($(compgen -W "$words" -- "$cur"))
		return
		;;
	esac
	# bash splits "trace:FILE" at the colon (COMP_WORDBREAKS): join it back
	if [ "$cur" = : ] && [ "$prev" = trace ]; then
		cur=trace: prev=${COMP_WORDS[COMP_CWORD-2]}
	elif [ "$prev" = : ] && [ "${COMP_WORDS[COMP_CWORD-2]}" = trace ]; then
		cur=trace:$cur prev=${COMP_WORDS[COMP_CWORD-3]}
	fi
	case $prev in
	-s|--source)
		if [[ $cur == trace:* ]]; then
			local f=${cur#trace:} pre=trace:
			# what bash replaces is the part after the colon when it split there
			[[ $COMP_WORDBREAKS == *:* && ${COMP_WORDS[COMP_CWORD]} != trace:* ]] && pre=
			COMPREPLY=($(compgen -f -X '!*.trace' -- "$f") $(compgen -d -- "$f"))
			COMPREPLY=("${COMPREPLY[@]/#/$pre}")
		else
			COMPREPLY=($(compgen -W "p5 virtual vmc gamepad trace:" -- "$cur"))
			compopt -o nospace 2>/dev/null
		fi
		return
		;;
	--step) COMPREPLY=($(compgen -W "rest sweep fingers ranges" -- "$cur")); return ;;
	--raw) COMPREPLY=($(compgen -W "decode ignore" -- "$cur")); return ;;
	--joints) COMPREPLY=($(compgen -W "all none" -- "$cur")); return ;;
	--up) COMPREPLY=($(compgen -W "y z" -- "$cur")); return ;;
	-r|--right|-l|--left)
		if [ "$cmd" = devices ]; then
			COMPREPLY=()  # a USB path (devices --json lists them): no files
			return
		fi
		;;
	--output)
		if [ "$cmd" = replay ]; then
			COMPREPLY=($(compgen -W "json none" -- "$cur"))
			return
		fi
		;;
	esac
	case $prev in
	-c|--config)
		COMPREPLY=($(compgen -f -X '!*.conf' -- "$cur") $(compgen -d -- "$cur"))
		return
		;;
	-o|--output|-r|--record|--log|--dump-state)
		COMPREPLY=($(compgen -f -- "$cur"))
		return
		;;
	-j|--jobs)
		if [ "$cmd" = test ]; then
			COMPREPLY=()  # a number of processes (devices' -j is --json, no value)
			return
		fi
		;;
	--fps|--frames|-d|--duration|--speed|--scale|--out-scale|--stream-rate|--countdown)
		COMPREPLY=()  # a number or a USB path: nothing to offer
		return
		;;
	esac
	if [[ $cur == -* ]]; then
		words=$("$prog" "$cmd" --help 2>/dev/null | grep -o -- '--[a-z][-a-z0-9]*' | sort -u)
		COMPREPLY=($(compgen -W "$words" -- "$cur"))
		return
	fi
	case $cmd in
	bvh) COMPREPLY=($(compgen -f -X '!*.[bB][vV][hH]' -- "$cur") $(compgen -d -- "$cur")) ;;
	replay|test|export|config|calibrate)
		COMPREPLY=($(compgen -f -X '!*.trace' -- "$cur") $(compgen -d -- "$cur")) ;;
	*) COMPREPLY=($(compgen -f -- "$cur")) ;;
	esac
}
complete -o filenames -F _glovepup glovepup
