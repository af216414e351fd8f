#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/retarget.sh - mocap files as clips: `glovepup bvh info` judging up axis, units
# and height of every shared fixture, `glovepup bvh retarget` writing the character, map
# files and bad input failing with FILE:LINE and exit status 2, and a retargeted clip in
# the motion table played headless.
set -u
G=${GLOVEPUP:?GLOVEPUP is not set}
T=${TESTS_TMP:?TESTS_TMP is not set}/retarget
mkdir -p "$T"
F=${SHARED:+$SHARED/fixtures/bvh}

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
check() { d=$1; shift; if "$@"; then ok "$d"; else nok "$d"; fi; }
skip() { echo "ok - $1 # SKIP ../shared/fixtures/bvh is absent"; }

# run EXPECTED-STATUS ARGS...: runs glovepup, output in $T/out and $T/err
run() {
	want=$1; shift
	"$G" "$@" > "$T/out" 2> "$T/err"
	got=$?
	[ "$got" -eq "$want" ] || { echo "# glovepup $*: status $got, wanted $want"; sed 's/^/# /' "$T/err"; return 1; }
}

# --- usage ------------------------------------------------------------------------
check "bvh retarget --help" sh -c '"$1" bvh retarget --help | grep -q "^usage: glovepup bvh retarget"' sh "$G"
check "bvh --help names retarget" sh -c '"$1" bvh --help | grep -q "bvh retarget"' sh "$G"
check "retarget needs -o" run 2 bvh retarget "$T/none.bvh"
check "retarget takes one IN" run 2 bvh retarget -o "$T/o.bvh"

# --- a file with no legs is refused, naming it ---------------------------------------
cat > "$T/bust.bvh" <<'EOF'
HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Head
	{
		OFFSET 0 50 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		End Site
		{
			OFFSET 0 10 0
		}
	}
}
MOTION
Frames: 1
Frame Time: 0.1
0 100 0 0 0 0 0 0 0
EOF
rm -f "$T/bust-out.bvh"
if run 2 bvh retarget -o "$T/bust-out.bvh" "$T/bust.bvh"; then
	check "no legs: refused naming the file" grep -q "^glovepup bvh retarget: $T/bust.bvh: no legs to retarget" "$T/err"
	check "no legs: no output written" test ! -e "$T/bust-out.bvh"
else
	nok "a file with no legs is refused with status 2"
fi

if [ -z "$F" ] || [ ! -d "$F" ]; then
	skip "bvh info judges every fixture"
	skip "bvh retarget writes every fixture on the character"
	skip "map files"
	skip "a retargeted clip plays in the motion table"
	exit 0
fi

# --- bvh info: up axis, units, height of every fixture ---------------------------------
for f in "$F"/*.bvh; do
	b=$(basename "$f")
	case $b in ad_fair1_*) up=+z ;; *) up=+y ;; esac
	if run 0 bvh info --json "$f"; then
		h=$(sed 's/.*"height": \([0-9.e+-]*\),.*/\1/' "$T/out")
		check "$b: up axis $up" grep -q "\"up_axis\": \"$up\", \"up_how\": \"detected" "$T/out"
		check "$b: height $h m is 1.4 to 2.0" awk -v h="$h" 'BEGIN { exit !(h >= 1.4 && h <= 2.0) }'
		check "$b: the scale says how it was decided" grep -q '"scale_how": "\(detected\|assumed\)' "$T/out"
	else
		nok "$b: bvh info"
	fi
done
check "text info says the up axis and how" sh -c \
    '"$1" bvh info "$2" | grep -q "^up axis     +z (detected: feet to head"' sh "$G" "$F/ad_fair1_zombie.bvh"
check "CMU units are recognised" sh -c \
    '"$1" bvh info "$2" | grep -q "^scale .*CMU units"' sh "$G" "$F/ad_cmu1_jumping_jacks.bvh"
check "--scale overrides the detected unit" sh -c \
    '"$1" bvh info --json --scale 0.01 "$2" | grep -q "\"height\": 0.258.*\"scale_how\": \"given"' \
    sh "$G" "$F/ad_cmu1_jumping_jacks.bvh"
check "--up overrides the detected axis" sh -c \
    '"$1" bvh info --json --up z "$2" | grep -q "\"up_how\": \"given"' sh "$G" "$F/ad_fair1_dab.bvh"

# --- bvh retarget ----------------------------------------------------------------------
for f in "$F"/*.bvh; do
	b=$(basename "$f" .bvh)
	if run 0 bvh retarget -o "$T/$b.bvh" "$f"; then
		check "$b: the retargeted file reads back with the character's 50 joints" sh -c \
		    '"$1" bvh info "$2" | grep -q "^joints      50 "' sh "$G" "$T/$b.bvh"
		check "$b: as many frames as the source" sh -c \
		    'a=$("$1" bvh info --json "$2" | sed "s/.*\"frames\": \([0-9]*\),.*/\1/")
		     b=$("$1" bvh info --json "$3" | sed "s/.*\"frames\": \([0-9]*\),.*/\1/")
		     [ "$a" = "$b" ]' sh "$G" "$f" "$T/$b.bvh"
	else
		nok "$b: bvh retarget"
	fi
done
check "the mocapbank file warns once about its missing toes" sh -c \
    '"$1" bvh retarget -o "$2/m.bvh" "$3" 2>&1 | grep -c "no left toe, right toe found" | grep -qx 1' \
    sh "$G" "$T" "$F/bvhpython_test_mocapbank.bvh"

# --- map files ---------------------------------------------------------------------------
printf '# CMU biped-friendly names\nLeftUpLeg = LeftHip\nLeftLeg = NoSuchJoint\n' > "$T/bad.map"
if run 2 bvh retarget --map "$T/bad.map" -o "$T/o.bvh" "$F/ad_cmu1_jumping_jacks.bvh"; then
	check "a map file's unknown joint is refused with FILE:LINE" \
	    grep -q "^glovepup bvh retarget: $T/bad.map:3: the motion file has no joint 'NoSuchJoint'" "$T/err"
else
	nok "a map file's unknown joint is refused with status 2"
fi
printf 'Tail = Hips\n' > "$T/bad2.map"
check "a map file's unknown character joint is refused" sh -c \
    '"$1" bvh retarget --map "$2" -o "$3/o.bvh" "$4" 2>&1 | grep -q "bad2.map:1: the character has no joint"' \
    sh "$G" "$T/bad2.map" "$T" "$F/ad_cmu1_jumping_jacks.bvh"
printf 'LeftToeBase = LeftToe\nRightToeBase = RightToe\n' > "$T/good.map"
check "a good map file retargets" run 0 bvh retarget --map "$T/good.map" -o "$T/o.bvh" \
    "$F/ad_cmu1_jumping_jacks.bvh"

# --- the motion table --------------------------------------------------------------------
cat > "$T/jj.conf" <<EOF
[motion.jump]
clip = $F/ad_cmu1_jumping_jacks.bvh
EOF
if run 0 replay --headless --joints LeftToeBase,RightToeBase,LeftHand --config "$T/jj.conf" \
    traces/motion-jump.trace; then
	# jumping jacks: the hands go above the head and the feet apart, and no toe ever
	# sinks into the floor or floats off it while the other is planted
	check "jumping jacks from CMU: hands above the head" awk '/"motion":"jump"/ {
	    sub(/.*"LeftHand":\[[^,]*,/, ""); sub(/,.*/, ""); if ($0 + 0 > 1.6) up = 1 }
	    END { exit !up }' "$T/out"
	check "jumping jacks from CMU: feet apart" awk '/"motion":"jump"/ {
	    s = $0; sub(/.*"LeftToeBase":\[/, "", s); sub(/,.*/, "", s);
	    if (s + 0 < -0.25) apart = 1 } END { exit !apart }' "$T/out"
	check "jumping jacks from CMU: a foot on the floor, none below it" awk '/"motion":"jump"/ {
	    l = $0; sub(/.*"LeftToeBase":\[[^,]*,/, "", l); sub(/,.*/, "", l);
	    r = $0; sub(/.*"RightToeBase":\[[^,]*,/, "", r); sub(/,.*/, "", r);
	    if (l + 0 < -0.02 || r + 0 < -0.02) bad = 1; if (l + 0 < 0.03 || r + 0 < 0.03) on++ }
	    END { exit bad || !on }' "$T/out"
else
	nok "a CMU clip in the motion table plays headless"
fi
printf '[motion.jump]\nclip = %s\nmap = bad.map\n' "$F/ad_cmu1_jumping_jacks.bvh" > "$T/jjbad.conf"
check "glovepup config shows motion.jump.map" sh -c \
    '"$1" config --config "$2" | grep -A4 "^\[motion.jump\]" | grep -qx "map = bad.map"' \
    sh "$G" "$T/jjbad.conf"
if run 2 replay --headless --config "$T/jjbad.conf" traces/motion-jump.trace; then
	check "motion.jump.map with an unknown joint: FILE:LINE, status 2" \
	    grep -q "bad.map:3: the motion file has no joint" "$T/err"
else
	nok "motion.jump.map with an unknown joint fails with status 2"
fi
