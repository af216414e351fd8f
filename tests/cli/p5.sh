#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/p5.sh - `glovepup p5 decode` and `glovepup devices` from the command line:
# real captured feature bytes, the synthetic report, JSON shape, errors and exit status.
G=${GLOVEPUP:?}
T=${TESTS_TMP:?}
F12=0c00ff01000c00adff0dffe5ffe4ff50001effcfffdc0066fff600a9ffefffa500cc000300d6feeaffc1009b00c6ffb800d9000000000000000000000000
R1=012947A8C853FFF1939C7FC0000000000000000000000000

check() { # what, then a command that must succeed
	what=$1; shift
	if "$@"; then echo "ok - $what"; else echo "not ok - $what"; fi
}

out=$("$G" p5 decode --json "$R1")
check "report 1 as JSON" [ "$out" = '{"report":1,"fingers_raw":[50,10,20,30,40],"buttons":5,"slots":[{"led":3,"v2":100,"v1":-100,"h":511},{"led":null,"v2":0,"v1":0,"h":0},{"led":null,"v2":0,"v1":0,"h":0},{"led":null,"v2":0,"v1":0,"h":0}]}' ]

out=$("$G" p5 decode --json "$F12")
check "real feature 12 as JSON" [ "$out" = '{"report":12,"glove_type":0,"leds_raw":[[-255,12,173],[-243,-27,-28],[-176,30,-49],[-36,102,-10],[169,-17,-91],[204,3,214],[-278,-63,155],[198,-72,217],[0,0,0],[0,0,0]]}' ]

out=$("$G" p5 decode --json 06ededb31d4f 09:04:03)
check "real features 6 and 9, one object each" [ "$out" = '{"report":6,"corrections_raw":[-19,-19,-77,29],"separation_raw":79}
{"report":9,"firmware":[4,3]}' ]

out=$("$G" p5 decode --json 06 ed ed b3 1d 4f)
check "single-byte arguments form one report" [ "$out" = '{"report":6,"corrections_raw":[-19,-19,-77,29],"separation_raw":79}' ]

printf '# capture\n\n090403\n  06 ed ed b3 1d 4f\n' > "$T/p5.hex"
out=$("$G" p5 decode --json < "$T/p5.hex")
check "hex lines on stdin, comments and blanks skipped" [ "$(echo "$out" | wc -l)" -eq 2 ]

out=$("$G" p5 decode "$R1")
check "text output names the fingers" sh -c 'echo "$1" | grep -q "thumb 50  *index 10"' - "$out"
check "text output shows an empty slot" sh -c 'echo "$1" | grep -q "slot 1   empty (15)"' - "$out"

for bad in 0129 0x01 020304 "0c00" 06ededb31d4 zz; do
	"$G" p5 decode --json "$bad" > "$T/p5.out" 2> "$T/p5.err"
	rc=$?
	check "'$bad' is an error with status 2" [ "$rc" -eq 2 ]
	check "'$bad' prints nothing on stdout and a message on stderr" \
	    sh -c '[ ! -s "$1" ] && grep -q "glovepup p5: argument 1" "$2"' - "$T/p5.out" "$T/p5.err"
done

printf '090403\n06ed\n' | "$G" p5 decode > /dev/null 2> "$T/p5.err"
check "a bad stdin line is status 2 naming the line" \
    sh -c '[ $1 -eq 2 ] && grep -q "<stdin>:2" "$2"' - $? "$T/p5.err"

"$G" p5 --help > "$T/p5.out"
check "p5 --help exits 0 with usage" grep -q "usage: glovepup p5 decode" "$T/p5.out"
"$G" p5 frobnicate > /dev/null 2>&1
check "an unknown action is status 2" [ $? -eq 2 ]

"$G" devices --help > "$T/p5.out"
check "devices --help exits 0" grep -q "usage: glovepup devices" "$T/p5.out"
"$G" devices > "$T/p5.out" 2>&1
rc=$?
if grep -q "^PATH" "$T/p5.out"; then
	echo "ok - devices lists a glove on this machine # SKIP a P5 is attached"
else
	check "devices without a glove says so and exits 0" sh -c \
	    '[ $1 -eq 0 ] && grep -q "no P5 glove found" "$2"' - $rc "$T/p5.out"
	check "devices explains hidraw and the udev rule" sh -c \
	    'grep -q "hidraw" "$1" && grep -q "udev" "$1"' - "$T/p5.out"
fi
"$G" devices extra > /dev/null 2>&1
check "devices rejects arguments with status 2" [ $? -eq 2 ]

# devices reads the configuration: a bad file is status 2 naming file and line; a good
# one is named on the first line (with or without a glove attached)
printf '[p5.left]\npath = 1-9:1.1\n[p5]\nrescan = -1\n' > "$T/dev-bad.conf"
"$G" devices --config "$T/dev-bad.conf" > "$T/p5.out" 2> "$T/p5.err"
check "devices with a bad configuration is status 2 naming file:line and key" sh -c \
    '[ $1 -eq 2 ] && grep -q "dev-bad.conf:4: p5.rescan must be greater than 0" "$2"' \
    - $? "$T/p5.err"
printf '[p5.left]\npath = 1-9:1.1\n' > "$T/dev-ok.conf"
"$G" devices --config "$T/dev-ok.conf" --right 1-8:1.1 > "$T/p5.out" 2>&1
check "devices names the configuration it read" \
    grep -q "^configuration: $T/dev-ok.conf\$" "$T/p5.out"
"$G" devices --json --config "$T/dev-ok.conf" > "$T/dev.json" 2>&1
rc=$?
if grep -q "^PATH" "$T/p5.out"; then
	echo "ok - devices --json without a glove # SKIP a P5 is attached"
else
	check "devices --json without a glove: one object, no interfaces, the problem, exit 0" sh -c \
	    '[ $1 -eq 0 ] && [ $(wc -l < "$2") -eq 1 ] &&
	    grep -q "^{\"configuration\":\"$3\",\"interfaces\":\[\],\"usb\":\[\],\"problem\":\"no P5 glove is plugged in\",\"vmc\":{.*},\"gamepads\":\[.*\],\"event_nodes_unreadable\":[0-9]*}\$" "$2"' \
	    - $rc "$T/dev.json" "$T/dev-ok.conf"
fi
"$G" devices --json > "$T/dev.json" 2>&1
check "devices --json with the built-in defaults: configuration null" \
    grep -q '^{"configuration":null,' "$T/dev.json"
"$G" devices --config "$T/no-such.conf" > /dev/null 2> "$T/p5.err"
check "devices with a missing --config file is status 2" sh -c \
    '[ $1 -eq 2 ] && grep -q "no-such.conf" "$2"' - $? "$T/p5.err"
