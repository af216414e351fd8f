#!/bin/sh
# SPDX-License-Identifier: MIT
# p5_raw.sh - raw P5 trace lines replayed through the P5 pipeline (glovepup-trace(5), "Raw
# device lines"; glovepup(1), "RAW P5 TRACE LINES"): tools/p5rawgen writes the simulator's
# reports for a known right-hand pose beside deliberately wrong decoded lines; replay must
# follow the reports (within the quantisation error), --raw ignore the decoded lines, and
# a bad report must be FILE:LINE:COLUMN with exit 2.
set -u
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/p5raw
top=$(cd "$(dirname "$0")/../.." && pwd)
tool=$(dirname "$G")/tools/p5rawgen
mkdir -p "$T"
cd "$top" || exit 2
export GLOVEPUP_DATADIR="$top/data"

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { if eval "$2"; then ok "$1"; else nok "$1"; fi; }

tr=tests/traces/p5-raw.trace
if [ ! -x "$tool" ]; then
	ok "raw P5 replay against the simulator # SKIP $tool was not built"
	exit 0
fi
"$tool" raw > "$T/raw.trace"
"$tool" truth > "$T/truth.trace"
check "$tr is tools/p5rawgen's output (regenerate it with 'p5rawgen raw')" \
    'cmp -s "$T/raw.trace" "$tr"'
check "the generated trace has a raw p5 line per report (6 s at 40 Hz)" '[ "$(grep -c "^[0-9.]* R p5 " "$tr")" -eq 240 ]'

"$G" replay --headless --joints all "$tr" > "$T/dec.jsonl"; rc=$?
"$G" replay --headless --joints all "$tr" > "$T/dec2.jsonl"
"$G" replay --headless --joints all "$T/truth.trace" > "$T/truth.jsonl"
check "replay of raw lines exits 0" '[ $rc -eq 0 ]'
check "replay of raw lines is byte-identical run to run" 'cmp -s "$T/dec.jsonl" "$T/dec2.jsonl"'
check "as many frames as the pose trace" \
    '[ "$(wc -l < "$T/dec.jsonl")" -eq "$(wc -l < "$T/truth.jsonl")" ]'

# The last 0.2 s of each 1 s hold (the 1-euro filter has settled): every joint, the waist
# and the root of the decoded reports within 1 cm of the pose trace's, the hands' modes
# the same.
paste -d '\n' "$T/dec.jsonl" "$T/truth.jsonl" | awk '
	function nums(s, a,   n, i, m, t) {
		n = 0
		while (match(s, /-?[0-9]+(\.[0-9]+)?/)) {
			a[++n] = substr(s, RSTART, RLENGTH) + 0
			s = substr(s, RSTART + RLENGTH)
		}
		return n
	}
	function hands(s) { sub(/,"active_leg".*/, "", s); sub(/.*"control"/, "", s); return s }
	NR % 2 == 1 { d = $0; next }
	{
		split(d, tt, /[:,]/); t = tt[2] + 0
		if (t - int(t) < 0.8) next
		frames++
		if (hands(d) != hands($0)) { bad++; if (!msg) msg = "t=" t ": " hands(d) " vs " hands($0) }
		n = nums(d, a); m = nums($0, b)
		if (n != m) { bad++; next }
		for (i = 1; i <= n; i++) {
			e = a[i] - b[i]; if (e < 0) e = -e
			if (e > worst) worst = e
		}
	}
	END {
		printf "%d frames, worst %.4f m %s\n", frames, worst, msg
		exit !(frames >= 40 && bad == 0 && worst <= 0.01)
	}' > "$T/cmp" 2>&1
check "the character follows the decoded reports within 1 cm ($(cat "$T/cmp"))" '[ $? -eq 0 ]'

grep -v '^[0-9.]* [LR] p5 ' "$tr" > "$T/decoded.trace"
"$G" replay --headless --joints all --raw ignore "$tr" > "$T/ign.jsonl"; rc=$?
"$G" replay --headless --joints all "$T/decoded.trace" > "$T/nolines.jsonl"
check "--raw ignore exits 0" '[ $rc -eq 0 ]'
check "--raw ignore replays the decoded lines (as the trace without its raw lines)" \
    'cmp -s "$T/ign.jsonl" "$T/nolines.jsonl"'
check "... which here differ from the decoded reports" '! cmp -s "$T/ign.jsonl" "$T/dec.jsonl"'
"$G" replay --headless --joints all --raw decode "$tr" > "$T/dec3.jsonl"
check "--raw decode is the default" 'cmp -s "$T/dec3.jsonl" "$T/dec.jsonl"'

"$G" export --raw ignore -o "$T/ign.bvh" "$tr" && "$G" export -o "$T/nolines.bvh" "$T/decoded.trace"
check "export --raw ignore bakes the decoded lines (as the trace without its raw lines)" \
    'cmp -s "$T/ign.bvh" "$T/nolines.bvh"'
"$G" export -o "$T/dec.bvh" "$tr" && "$G" export --raw decode -o "$T/dec2.bvh" "$tr"
check "export decodes raw lines by default, unlike --raw ignore" \
    'cmp -s "$T/dec.bvh" "$T/dec2.bvh" && ! cmp -s "$T/dec.bvh" "$T/ign.bvh"'
"$G" export --raw nonsense -o "$T/x.bvh" "$tr" > /dev/null 2> "$T/err"; rc=$?
check "export --raw nonsense: usage error (exit 2), nothing written" \
    '[ $rc -eq 2 ] && grep -q "decode or ignore" "$T/err" && [ ! -e "$T/x.bvh" ]'

"$G" test "$tr" "$T/truth.trace" > "$T/out" 2>&1; rc=$?
check "test: the @expect lines hold for the raw lines and the pose trace" \
    '[ $rc -eq 0 ] && tail -n 1 "$T/out" | grep -qx "18 passed, 0 failed"'
"$G" test --raw ignore "$tr" > "$T/out" 2>&1; rc=$?
check "test --raw ignore: the recorded decoded lines fail them (exit 1)" \
    '[ $rc -eq 1 ] && grep -q "^$tr:5: t=1.500: expected R=arm, got leg$" "$T/out"'
"$G" test --raw nonsense "$tr" > /dev/null 2> "$T/err"; rc=$?
check "test --raw nonsense: usage error (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "decode or ignore" "$T/err"'
"$G" replay --headless --raw nonsense "$tr" > /dev/null 2> "$T/err"; rc=$?
check "replay --raw nonsense: usage error (exit 2)" \
    '[ $rc -eq 2 ] && grep -q "decode or ignore" "$T/err"'

# --- a report the pipeline refuses: the column is the token's inside the line ---------
while IFS='|' read -r name want; do
	[ -n "$name" ] || continue
	f=tests/traces/bad/$name.trace
	"$G" test "$f" > /dev/null 2> "$T/err"; rc=$?
	check "malformed raw: $name is $f:$want, exit 2" '[ $rc -eq 2 ] && grep -qF "$f:$want" "$T/err"'
	"$G" replay --headless "$f" > /dev/null 2> "$T/err"; rc=$?
	check "malformed raw: $name also fails replay --headless with exit 2" \
	    '[ $rc -eq 2 ] && grep -qF "$f:$want" "$T/err"'
	"$G" replay --headless --raw ignore "$f" > /dev/null 2>&1; rc=$?
	check "malformed raw: $name replays with --raw ignore (reports not decoded)" '[ $rc -eq 0 ]'
done <<'LIST'
raw-report|3:15: raw p5 report: unknown report ID 2
raw-short|5:12: raw p5 report: input report 1 is 24 bytes including the ID, got 23
LIST
# the interactive player decodes the raw lines too: its modes, frame by frame, are the
# decoded headless replay's and not the recorded lines' (script(1) gives it a terminal)
modes() {
	sed 's/.*"control":"\([a-z]*\)","L":"\([a-z]*\)","R":"\([a-z]*\)","active_leg":"\([A-Za-z]*\)","motion":"\([a-z_]*\)","playback":"\([a-z]*\)".*/\1 \2 \3 \4 \5 \6/'
}
if command -v script >/dev/null 2>&1; then
	TERM=xterm-256color script -qec "'$G' replay --no-clock --dump-state '$T/tui.dump' $tr" /dev/null \
	    > /dev/null 2>&1 < /dev/null
	cut -d' ' -f3- "$T/tui.dump" > "$T/tui.modes" 2>/dev/null
	"$G" replay --headless "$tr" | modes > "$T/dec.modes"
	"$G" replay --headless --raw ignore "$tr" | modes > "$T/ign.modes"
	check "the TUI player decodes raw lines: its modes equal the decoded headless replay's" \
	    '[ -s "$T/tui.modes" ] && cmp -s "$T/tui.modes" "$T/dec.modes"'
	check "and they differ from the recorded decoded lines' (so the check can fail)" \
	    '! cmp -s "$T/dec.modes" "$T/ign.modes"'
else
	echo "ok - TUI player decodes raw lines # SKIP script(1) is not installed"
fi
exit 0
