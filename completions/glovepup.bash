# glovepup.bash - bash completion for glovepup(1): commands, each command's options and
# the files they take.  The commands and options are read from the program itself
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
			[ "$cmd" = bvh ] && words="info convert" || words=decode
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
	--fps|--frames|-d|--duration|--speed|--scale|--out-scale|--stream-rate|-l|--left|-r|--right)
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
