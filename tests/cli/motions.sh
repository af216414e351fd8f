#!/bin/sh
# SPDX-License-Identifier: MIT
# motions.sh - the committed character, postures and clips (data/) are exactly what
# tools/motiongen makes, are right-handed Y-up with the right side at BVH -x, are read by
# `glovepup bvh info`, and data/motions.conf names them.
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 1
gen=$(dirname "$GLOVEPUP")/tools/motiongen
out=$TESTS_TMP/motions
files="character.bvh postures/neutral.bvh postures/bend_front.bvh postures/bend_back.bvh
postures/tilt_right.bvh postures/tilt_left.bvh motions/step_right.bvh motions/step_left.bvh
motions/step_back.bvh motions/walk.bvh motions/jump.bvh motions/duck.bvh
motions/punch_right.bvh motions/punch_left.bvh motions/kick_right.bvh motions/kick_left.bvh"

if [ ! -x "$gen" ]; then
	echo "not ok - motiongen is built beside the program ($gen)"
	exit 0
fi
if "$gen" "$out" 2> "$TESTS_TMP/gen.err"; then
	echo "ok - motiongen runs"
else
	echo "not ok - motiongen runs: $(cat "$TESTS_TMP/gen.err")"
fi

# regeneration is byte-identical, and twice in a row too (no clock, no randomness)
"$gen" "$out.2" 2> /dev/null
for f in $files; do
	if cmp -s "$out/$f" "data/$f" && cmp -s "$out/$f" "$out.2/$f"; then
		echo "ok - data/$f regenerates byte-identically"
	else
		echo "not ok - data/$f regenerates byte-identically (make motions, then commit)"
	fi
done
made=$(cd "$out" && find . -name '*.bvh' | sort)
have=$(cd data && find . -name '*.bvh' | sort)
if [ "$made" = "$have" ]; then
	echo "ok - data/ holds exactly the generated BVH files"
else
	echo "not ok - data/ holds exactly the generated BVH files"
fi

# the file itself (not our loader) puts the character's right arm and leg at -x: a
# standard viewer shows the right side where the character's right is
for j in RightArm RightUpLeg; do
	x=$(awk -v j="$j" '$1 == "JOINT" && $2 == j { f = 1; next }
	    f && $1 == "OFFSET" { print $2; exit }' data/character.bvh)
	case $x in
	-0.0*|-0.1*|-0.2*) echo "ok - $j is at BVH -x ($x)" ;;
	*) echo "not ok - $j is at BVH -x (OFFSET x = '$x')" ;;
	esac
done
# the walk advances along BVH +z (forward): last root z > first root z
z=$(awk '/^Frame Time/ { m = 1; next } m && NF > 6 { if (!n++) a = $3; b = $3 }
    END { print (b > a + 0.5) ? "yes" : "no" }' data/motions/walk.bvh)
[ "$z" = yes ] && echo "ok - walk moves toward +z" || echo "not ok - walk moves toward +z"

for f in $files; do
	if "$GLOVEPUP" bvh info "data/$f" > "$TESTS_TMP/info" 2>&1 && grep -q 50 "$TESTS_TMP/info"; then
		echo "ok - glovepup bvh info reads data/$f"
	else
		echo "not ok - glovepup bvh info reads data/$f: $(head -n 3 "$TESTS_TMP/info")"
	fi
done

# the motion table names every clip, and every clip it names exists
for m in step_right step_left step_back walk jump duck punch_right punch_left kick_right \
    kick_left; do
	clip=$(awk -v s="[motion.$m]" '$0 == s { f = 1; next } /^\[/ { f = 0 }
	    f && $1 == "clip" { print $3 }' data/motions.conf)
	if [ "$clip" = "motions/$m.bvh" ] && [ -f "data/$clip" ]; then
		echo "ok - motions.conf plays data/$clip for $m"
	else
		echo "not ok - motions.conf plays data/motions/$m.bvh for $m (clip = '$clip')"
	fi
done
