#!/bin/sh
# SPDX-License-Identifier: MIT
# vmc_in.sh - `--source vmc`: glovepup's own VMC output of a committed trace, sent over
# loopback into `record --source vmc`, gives the hands the character has (relative to its
# hips, plus vmc.*.offset) within 1 mm and the glove's bends within 0.02; sender quirks
# crafted with liblo-tools' oscsend (one message per datagram, ALVR's direct hands, zeros
# for a rotation, garbage); `devices` hearing a sender; bad addresses.  Waits are on
# events with a deadline, never on timing.
G=${GLOVEPUP:?}
top=$(cd "$(dirname "$0")/../.." && pwd)
T=${TESTS_TMP:?}/vmc_in
mkdir -p "$T"
export GLOVEPUP_DATADIR="$top/data"
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { # description, then a command
	d=$1; shift
	if "$@" >/dev/null 2>&1; then ok "$d"; else nok "$d"; fi
}
pids=""
cleanup() { for p in $pids; do kill "$p" 2>/dev/null; done; }
trap cleanup EXIT

# a free UDP port: the source itself tells (it refuses a port in use)
port=$((41000 + $$ % 5000))
TRACE=$top/traces/hand-modes.trace

# --- the round trip ---------------------------------------------------------------------
"$G" replay --headless --joints LeftHand,RightHand "$TRACE" > "$T/want.jsonl"
"$G" record --source vmc:127.0.0.1:$port -o "$T/rt.trace" > "$T/rec.out" 2>&1 &
rec=$!
pids="$pids $rec"
# record opens its source before its file: once the file has its header, the socket is
# there; then stream the whole trace at real time
ready() { # FILE: the header is written, within a deadline of 30 s
	i=0
	while [ $i -lt 300 ] && ! grep -q "^@meta" "$1" 2>/dev/null; do
		sleep 0.1; i=$((i + 1))
	done
}
ready "$T/rt.trace.part"
"$G" replay --headless --output none --vmc=127.0.0.1:$port --stream-rate 60 "$TRACE"
check "replay --vmc into record --source vmc ran" [ $? -eq 0 ]
kill -INT $rec 2>/dev/null
wait $rec
check "record --source vmc ends cleanly on SIGINT" [ $? -eq 0 ]
check "the recording is a trace with samples of both hands" \
    sh -c "grep -q '^[0-9.]* L ' '$T/rt.trace' && grep -q '^[0-9.]* R ' '$T/rt.trace' &&
    '$G' test '$T/rt.trace' >/dev/null"
# each recorded position, less the default offsets, is the character's hand less its hips
# at some frame; the recording has most of the trace's frames
worst=$(awk -v ox=0.2 -v oy=-0.2 -v oz=-0.95 '
	FNR == NR {
		if (match($0, /"root":\[[^]]*\]/)) { split(substr($0, RSTART + 8, RLENGTH - 9), r, ",") }
		if (match($0, /"LeftHand":\[[^]]*\]/)) { split(substr($0, RSTART + 12, RLENGTH - 13), a, ",")
			n++; lx[n] = a[1] - r[1]; ly[n] = a[2] - r[2]; lz[n] = a[3] - r[3] }
		if (match($0, /"RightHand":\[[^]]*\]/)) { split(substr($0, RSTART + 13, RLENGTH - 14), a, ",")
			rx[n] = a[1] - r[1]; ry[n] = a[2] - r[2]; rz[n] = a[3] - r[3] }
		next
	}
	$2 == "L" || $2 == "R" {
		if (NF < 8) next
		x = $3 - ($2 == "L" ? ox : -ox); y = $4 - oy; z = $5 - oz; best = 1e9
		for (k = 1; k <= n; k++) {
			if ($2 == "L") d = (x-lx[k])^2 + (y-ly[k])^2 + (z-lz[k])^2
			else d = (x-rx[k])^2 + (y-ry[k])^2 + (z-rz[k])^2
			if (d < best) best = d
		}
		if (sqrt(best) > w) w = sqrt(best)
		m++
	}
	END { printf "%d %.6f\n", m, w }' "$T/want.jsonl" "$T/rt.trace")
samples=${worst% *} worst=${worst#* }
frames=$(wc -l < "$T/want.jsonl")
echo "# round trip: $samples samples for $frames frames, worst hand distance $worst m"
check "the hands come back within 1 mm of the character's (relative to the hips)" \
    awk -v w="$worst" 'BEGIN { exit !(w <= 0.001) }'
check "most frames came back (at least half of $frames per hand: a generous floor)" \
    awk -v s="$samples" -v f="$frames" 'BEGIN { exit !(s >= 2 * 0.5 * f) }'
# bends: the thumb as the glove had it; the other fingers carry the character's relaxed
# curl (what they read with the glove straight) on top, up to a full bend
bad=$(awk '
	FNR == NR { if ($0 !~ /^[#@]/ && NF >= 13) { th[$9] = 1; ix[$10] = 1 } next }
	($2 == "L" || $2 == "R") && NF >= 13 { rt[++n] = $9; ri[n] = $10 }
	END {
		rest = 1
		for (k = 1; k <= n; k++) if (ri[k] < rest) rest = ri[k]
		for (k = 1; k <= n; k++) {
			okt = 0; oki = 0
			for (b in th) if ((rt[k] - b)^2 <= 0.0004) okt = 1
			for (b in ix) { e = b + rest; if (e > 1) e = 1; if ((ri[k] - e)^2 <= 0.0004) oki = 1 }
			if (!okt || !oki) bad++
		}
		print bad + 0
	}' "$TRACE" "$T/rt.trace")
check "the bends come back within 0.02" [ "$bad" -eq 0 ]

# --- quirks with oscsend ------------------------------------------------------------------
if ! command -v oscsend >/dev/null 2>&1; then
	echo "ok - sender quirks with oscsend # SKIP liblo-tools is not installed"
else
	# ALVR: direct hand poses, one message per datagram, no OK; then zeros for a rotation
	# and a wrong type, which must not move it; then silence, which loses it
	printf '[vmc]\nmode = direct\ntimeout = 0.3\n' > "$T/direct.conf"
	"$G" record --source vmc:127.0.0.1:$port --config "$T/direct.conf" -o "$T/alvr.trace" \
	    > "$T/alvr.out" 2>&1 &
	rec=$!
	pids="$pids $rec"
	ready "$T/alvr.trace.part"
	i=0
	while [ $i -lt 300 ] && ! grep -q ' L ' "$T/alvr.trace.part" 2>/dev/null; do
		oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos sfffffff LeftHand -0.3 1.2 0.25 0 0 0 1
		sleep 0.1; i=$((i + 1))
	done
	oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos sfffffff LeftHand 5 5 5 0 0 0 0
	oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos siiiiiii LeftHand 5 5 5 0 0 0 1
	oscsend 127.0.0.1 $port /VMC/Ext/Nonsense s x
	# silence: wait until the recording marks the hand lost
	i=0
	while [ $i -lt 300 ] && ! grep -q ' L lost' "$T/alvr.trace.part" 2>/dev/null; do
		sleep 0.1; i=$((i + 1))
	done
	kill -INT $rec 2>/dev/null
	wait $rec
	check "ALVR-style direct hands: the hand relative to a standing person's hips, plus the offset" \
	    awk '$2 == "L" && NF >= 13 { n++; if (($3 - (-0.3 + 0.2))^2 + ($4 - (0.25 - 0.2))^2 + ($5 - (0.25 - 0.95))^2 > 1e-8) bad++ }
	        END { exit !(n > 0 && bad == 0) }' "$T/alvr.trace"
	check "zeros for a rotation, wrong types and garbage move nothing" \
	    sh -c "! grep -q ' L 5\\.\\| L 4\\.' '$T/alvr.trace'"
	check "a sender gone silent for vmc.timeout leaves the hand lost" grep -q ' L lost' "$T/alvr.trace"

	# devices hears a sender: what reaches each hand
	"$G" devices --vmc 127.0.0.1:$port > "$T/dev.out" 2>&1 &
	dev=$!
	pids="$pids $dev"
	i=0
	while [ $i -lt 20 ] && kill -0 $dev 2>/dev/null; do
		oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos sfffffff Hips 0 1 0 0 0 0 1
		oscsend 127.0.0.1 $port /VMC/Ext/Bone/Pos sfffffff RightHand 0.7 0.4 0 0 0 0 1
		sleep 0.05; i=$((i + 1))
	done
	wait $dev
	check "devices --vmc: the sender is heard, the right hand tracked, the left given nothing" \
	    sh -c "grep -q 'VMC: a sender is heard on UDP 127.0.0.1:$port' '$T/dev.out' &&
	    grep -q 'right hand tracked' '$T/dev.out' && grep -q 'left hand heard, but nothing maps' '$T/dev.out'"
fi

# --- bad addresses and busy ports ---------------------------------------------------------------
"$G" record --source vmc:0 -o "$T/x.trace" > "$T/bad.out" 2>&1
check "vmc:0 is refused with exit 2 and the form expected" \
    sh -c "[ $? -eq 2 ] && grep -q 'HOST:\]PORT' '$T/bad.out'"
"$G" record --source vmc:host: -o "$T/x.trace" > "$T/bad2.out" 2>&1
check "vmc:host: (no port) is refused (exit 2)" [ $? -eq 2 ]
"$G" live --source joystick > "$T/bad3.out" 2>&1 </dev/null
check "live --source with an unknown kind names the kinds (exit 2)" \
    sh -c "[ $? -eq 2 ] && grep -q 'vmc\[:\[HOST:\]PORT\]' '$T/bad3.out'"
"$G" devices --vmc nonsense > "$T/bad4.out" 2>&1
check "devices --vmc nonsense is refused (exit 2)" [ $? -eq 2 ]
exit 0
