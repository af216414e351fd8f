#!/bin/sh
# SPDX-License-Identifier: MIT
# vmc.sh - the --vmc and --osc streams against a real receiver (liblo's oscdump on
# loopback): addresses, argument types, bone count, values equal to the headless
# replay's frame by frame, and no harm when nobody listens.  (That nothing is lost over
# 10,000 frames is tests/output/test_stream.c, whose receiver drains after every frame;
# oscdump prints every message and, on a loaded machine, can fall behind a long burst.)
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}/vmc
mkdir -p "$T"
ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { if [ "$2" = "$3" ]; then ok "$1"; else nok "$1 (got '$2', want '$3')"; fi; }

if ! command -v oscdump >/dev/null 2>&1; then
	echo "ok - VMC receiver tests # SKIP oscdump (liblo-tools) is not installed"
	exit 0
fi

# 1,200 frames at 60 Hz: frame 1200 is the first at or past t = 19.99.  Both index
# fingers bent, so both arms follow the hands; the hands move every 2 s.
{
	echo "glovepup-trace 1"
	for k in 0 1 2 3 4 5 6 7 8; do
		t=$((k * 2)); x=$((k % 3))
		echo "$t L -0.0$x 0.05 -0.6$x 0 0 0 0 0.8 0 0 0"
		echo "$t R 0.0$x 0.0$x -0.65 0 0 0 0 0.8 0.3 0 0"
	done
	echo "@expect 19.99 control=position"
} > "$T/long.trace"

# A UDP port nothing has bound (/proc/net/udp and udp6 list the bound ones in hex), picked
# from this run's pid: liblo binds with SO_REUSEADDR, so two runs on one machine (make
# check beside make check SANITIZE=1) sharing a fixed port would receive each other's
# frames.  Then the first of those oscdump manages to bind.
bound() { # port: whether a UDP socket is bound to it
	h=$(printf '%04X' "$1")
	cat /proc/net/udp /proc/net/udp6 2>/dev/null | awk -v h="$h" '
		NR > 1 { split($2, a, ":"); if (a[2] == h) f = 1 } END { exit !f }'
}
port=""
i=0
while [ $i -lt 20 ] && [ -z "$port" ]; do
	p=$((20000 + ($$ * 7919 + i * 104729) % 30000))
	i=$((i + 1))
	bound "$p" && continue
	oscdump -L "$p" > "$T/dump.txt" 2>"$T/dump.err" &
	pid=$!
	# until it has bound the port, or died trying (another program took it)
	j=0
	while kill -0 "$pid" 2>/dev/null && ! bound "$p" && [ $j -lt 300 ]; do
		sleep 0.1; j=$((j + 1))
	done
	if kill -0 "$pid" 2>/dev/null && bound "$p"; then port=$p; else kill "$pid" 2>/dev/null; fi
done
if [ -z "$port" ]; then
	nok "oscdump could not bind a port: $(cat "$T/dump.err")"
	exit 1
fi

"$G" replay --headless --vmc=127.0.0.1:$port --osc=127.0.0.1:$port --stream-rate 400 \
	"$T/long.trace" > "$T/json.txt"
rc=$?
# until the last frame's messages are in (oscdump -L writes each line as it comes), or a
# deadline: a datagram lost on the way is what the counts below then say
j=0
while [ "$(grep -c ' /VMC/Ext/OK ' "$T/dump.txt")" -lt 1200 ] && [ $j -lt 300 ]; do
	sleep 0.1; j=$((j + 1))
done
kill "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
check "replay --headless --vmc --osc exits 0" "$rc" 0

frames=$(wc -l < "$T/json.txt" | tr -d ' ')
check "the replay has 1200 frames" "$frames" 1200
check "every frame's /VMC/Ext/T arrived" "$(grep -c ' /VMC/Ext/T f ' "$T/dump.txt")" 1200
check "every frame's /VMC/Ext/OK arrived (iiii)" "$(grep -c ' /VMC/Ext/OK iiii 1 0 0 1$' "$T/dump.txt")" 1200
check "every frame's /VMC/Ext/Root/Pos arrived (sfffffff)" \
	"$(grep -c ' /VMC/Ext/Root/Pos sfffffff "root" ' "$T/dump.txt")" 1200
check "50 /VMC/Ext/Bone/Pos per frame, all sfffffff" \
	"$(grep -c ' /VMC/Ext/Bone/Pos sfffffff "' "$T/dump.txt")" 60000
check "50 distinct Unity humanoid bone names" \
	"$(grep ' /VMC/Ext/Bone/Pos ' "$T/dump.txt" | awk '{print $4}' | sort -u | wc -l | tr -d ' ')" 50
for b in Hips LeftUpperArm RightLowerLeg LeftToes RightLittleDistal LeftThumbProximal; do
	if grep -q " /VMC/Ext/Bone/Pos sfffffff \"$b\" " "$T/dump.txt"; then ok "bone $b is sent"
	else nok "bone $b is sent"; fi
done
check "every frame's /glovepup/glove/L arrived" \
	"$(grep -c ' /glovepup/glove/L ifffffffffffii ' "$T/dump.txt")" 1200
check "every frame's /glovepup/glove/R arrived" \
	"$(grep -c ' /glovepup/glove/R ifffffffffffii ' "$T/dump.txt")" 1200
check "every frame's /glovepup/state arrived" \
	"$(grep -c ' /glovepup/state ssssssf "position" "arm" "arm" ' "$T/dump.txt")" 1200

# values: the VMC time of every frame is the headless replay's; the model's root is the
# floor under its pelvis (x and z, y = 0), and the Hips are local to it, straight above
grep ' /VMC/Ext/T f ' "$T/dump.txt" | awk '{print $4}' > "$T/t.vmc"
grep ' /VMC/Ext/Root/Pos ' "$T/dump.txt" | awk '{print $5, $6, $7}' > "$T/root.vmc"
grep ' /VMC/Ext/Bone/Pos sfffffff "Hips" ' "$T/dump.txt" | awk '{print $5, $6, $7}' > "$T/hips.vmc"
sed 's/.*"t":\([^,]*\),.*"root":\[\([^]]*\)\].*/\1 \2/; s/,/ /g' "$T/json.txt" > "$T/json.cols"
bad=$(paste -d ' ' "$T/json.cols" "$T/t.vmc" "$T/root.vmc" "$T/hips.vmc" | awk '
	function d(a, b) { return a > b ? a - b : b - a }
	{ if (d($1, $5) > 1e-5 || d($2, $6) > 1e-5 || $7 != 0 || d($4, $8) > 1e-5 ||
	      d($9, 0) > 1e-5 || d($3, $10) > 1e-5 || d($11, 0) > 1e-5) n++ }
	END { print n + 0 }')
check "VMC time, root and Hips match the headless replay's at all 1200 frames" "$bad" 0
bad=$(grep ' /glovepup/glove/L ' "$T/dump.txt" | awk '$4 != 1 || $12 < 0.799 || $12 > 0.801 { n++ } END { print n + 0 }')
check "the raw stream carries the tracked left glove and its index bend" "$bad" 0

# nobody listening, and an unreachable address: the replay still runs to its end
"$G" replay --headless --output none --vmc=127.0.0.1:$port --stream-rate 0 "$T/long.trace"
check "replay keeps running when nothing listens" "$?" 0
"$G" replay --headless --output none --vmc=192.0.2.1:39539 --vmc-no-bundle --stream-rate 0 \
	"$T/long.trace" 2>/dev/null
check "replay keeps running when the host cannot be reached" "$?" 0

# bad options are usage errors
"$G" replay --headless --vmc=nohostport "$T/long.trace" >/dev/null 2>&1
check "--vmc without a port is a usage error" "$?" 2
"$G" replay --headless --vmc=127.0.0.1:0 "$T/long.trace" >/dev/null 2>&1
check "--vmc with port 0 is a usage error" "$?" 2
"$G" demo --vmc=127.0.0.1:99999 >/dev/null 2>&1
check "demo --vmc with a bad port is a usage error" "$?" 2
exit 0
