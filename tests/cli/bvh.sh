#!/bin/sh
# SPDX-License-Identifier: MIT
# tests/cli/bvh.sh - `glovepup bvh info` and `glovepup bvh convert`: output, --help,
# conversion, and malformed files failing with FILE:LINE:COL and exit status 2.
set -u
G=${GLOVEPUP:?GLOVEPUP is not set}
T=${TESTS_TMP:?TESTS_TMP is not set}/bvh
mkdir -p "$T"

ok() { echo "ok - $1"; }
nok() { echo "not ok - $1"; }
# check DESC COMMAND...: ok when the command succeeds
check() { d=$1; shift; if "$@"; then ok "$d"; else nok "$d"; fi; }
has() { grep -q -- "$2" "$1"; }

# run EXPECTED-STATUS ARGS...: runs glovepup, output in $T/out and $T/err
run() {
	want=$1; shift
	"$G" "$@" > "$T/out" 2> "$T/err"
	got=$?
	[ "$got" -eq "$want" ] || { echo "# glovepup $*: status $got, wanted $want"; sed 's/^/# /' "$T/err"; return 1; }
}

cat > "$T/small.bvh" <<'EOF'
HIERARCHY
ROOT Hips
{
	OFFSET 0 90 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Left Leg
	{
		OFFSET 10 -45 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		End Site
		{
			OFFSET 0 -45 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.04
0 90 0 0 0 0 10 20 30
5 91 1 0 90 0 -10 0 45
EOF

# --- help and usage -----------------------------------------------------------------
check "bvh --help exits 0 and names both subcommands" sh -c \
    '"$1" bvh --help > "$2/h" && grep -q "bvh info" "$2/h" && grep -q "bvh convert" "$2/h"' \
    sh "$G" "$T"
check "bvh info --help" sh -c '"$1" bvh info --help | grep -q "^usage: glovepup bvh info"' sh "$G"
check "bvh convert --help" sh -c '"$1" bvh convert --help | grep -q "^usage: glovepup bvh convert"' sh "$G"
check "bvh without a subcommand is a usage error" run 2 bvh
check "unknown bvh subcommand is a usage error" run 2 bvh frob
check "bvh info without FILE is a usage error" run 2 bvh info
check "--scale must be > 0" run 2 bvh info --scale -1 "$T/small.bvh"
check "--up must be y or z" run 2 bvh info --up x "$T/small.bvh"
check "convert needs -o" run 2 bvh convert "$T/small.bvh"

# --- info -------------------------------------------------------------------------
if run 0 bvh info "$T/small.bvh"; then
	check "info text: joints" has "$T/out" "^joints *2 (ROOT and JOINT"
	check "info text: end sites" has "$T/out" "^end sites *1$"
	check "info text: channels" has "$T/out" "^channels *9 per frame"
	check "info text: frames" has "$T/out" "^frames *2$"
	check "info text: frame time and fps" has "$T/out" "^frame time *0.04 s (25.0000 fps)"
	check "info text: rotation order" has "$T/out" "ZXY (2 joints)"
	check "info text: automatic centimetres and height" sh -c \
	    'grep -q "automatic: centimetres" "$1" && grep -q "^height *0.9000 m" "$1"' sh "$T/out"
else
	nok "bvh info on a small file"
fi

if run 0 bvh info --json "$T/small.bvh"; then
	for kv in '"joints": 2' '"end_sites": 1' '"channels": 9' '"frames": 2' \
	    '"frame_time": 0.04' '"rotation_orders": \["ZXY"\]' '"height": 0.9,' \
	    '"scale": 0.01' '"up": "y"' '"warning": null'; do
		check "info --json has $kv" has "$T/out" "$kv"
	done
	if command -v python3 > /dev/null 2>&1; then
		check "info --json is valid JSON" python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$T/out"
	else
		ok "info --json is valid JSON # SKIP python3 absent"
	fi
else
	nok "bvh info --json"
fi
check "--scale 1 keeps file units" sh -c \
    '"$1" bvh info --json --scale 1 "$2" | grep -q "\"height\": 90,"' sh "$G" "$T/small.bvh"
check "--up z measures height along z" sh -c \
    '"$1" bvh info --json --up z --scale 1 "$2" | grep -q "\"height\": 0,"' sh "$G" "$T/small.bvh"

# --- convert ----------------------------------------------------------------------
if run 0 bvh convert -o "$T/m.bvh" "$T/small.bvh"; then
	check "convert writes metres with each joint's order" sh -c \
	    'grep -q "OFFSET 0.000000 0.900000 0.000000" "$1" &&
	     grep -q "CHANNELS 3 Zrotation Xrotation Yrotation" "$1"' sh "$T/m.bvh"
	check "converted file reads back with the same structure" sh -c \
	    '"$1" bvh info --json "$2" | grep -q "\"joints\": 2, \"end_sites\": 1, \"roots\": 1, \"channels\": 9, \"frames\": 2"' \
	    sh "$G" "$T/m.bvh"
	check "converted file is in metres (auto scale 1)" sh -c \
	    '"$1" bvh info --json "$2" | grep -q "\"height\": 0.9, \"scale\": 1,"' sh "$G" "$T/m.bvh"
	check "no temporary file left beside the output" sh -c \
	    '[ "$(ls "$1" | grep -c "^m\.bvh")" -eq 1 ]' sh "$T"
else
	nok "bvh convert"
fi
check "convert --out-scale 100 writes centimetres" sh -c \
    '"$1" bvh convert --out-scale 100 -o "$2/cm.bvh" "$2/small.bvh" &&
     grep -q "OFFSET 0.000000 90.000000 0.000000" "$2/cm.bvh"' sh "$G" "$T"
check "a failed write exits 1" run 1 bvh convert -o "$T/no/such/dir.bvh" "$T/small.bvh"

# --- malformed input: FILE:LINE:COL: message, exit 2 ------------------------------------
# bad NAME WHERE: writes $T/NAME.bvh from stdin, expects exit 2 and "FILE:WHERE: " first
bad() {
	f="$T/$1.bvh"
	cat > "$f"
	if run 2 bvh info "$f" && head -n 1 "$T/err" | grep -q "^glovepup bvh: $f:$2: ."; then
		ok "malformed ($1) fails at $2"
	else
		nok "malformed ($1) fails at $2"
		sed 's/^/# /' "$T/err"
	fi
}
printf 'HIERARCHY\nROOT r\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xrotation' | bad truncated 5:22
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 1\n' | bad truncated-motion 8:9
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 7 Xrotation\n}\n' | bad channel-count 5:10
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1,5\n' | bad bad-number 10:1
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 1,5\n}\n' | bad bad-offset 4:12
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nJOINT a\n{\nOFFSET 0 0 0\n}\nMOTION\n' | bad unbalanced-open 9:1
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\n}\nMOTION\n' | bad unbalanced-close 6:1
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0\n' | bad frame-time 8:13
printf '\177ELF\002\001\001\000\000\000\000\000\000\000\000\000\003\000>\000' | bad binary 1:1
awk 'BEGIN { print "HIERARCHY"; for (i = 0; i < 100; i++) print "JOINT" (i ? "" : "") " j" i " {OFFSET 0 0 0" }' |
    sed '2s/^JOINT/ROOT/' | bad depth 66:1
# wrong Frames count: a warning by default, an error with --strict
printf 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 3\nFrame Time: 1\n1\n2\n' > "$T/count.bvh"
check "Frames/values mismatch is a warning" sh -c \
    '"$1" bvh info --json "$2" 2> "$3/w" | grep -q "\"frames\": 2" && grep -q "warning: .*Frames: 3" "$3/w"' \
    sh "$G" "$T/count.bvh" "$T"
check "Frames/values mismatch with --strict fails at the count" sh -c \
    '"$1" bvh info --strict "$2" 2> "$3/w"; [ $? -eq 2 ] && grep -q "^glovepup bvh: $2:8:9: Frames: 3 needs 3 values" "$3/w"' \
    sh "$G" "$T/count.bvh" "$T"
check "a missing file exits 2 naming it" sh -c \
    '"$1" bvh info "$2/nope.bvh" 2> "$2/w"; [ $? -eq 2 ] && grep -q "^glovepup bvh: $2/nope.bvh: No such file" "$2/w"' \
    sh "$G" "$T"
cp "$T/m.bvh" "$T/keep.bvh" 2>/dev/null
check "convert of a bad file leaves OUT alone" sh -c \
    '"$1" bvh convert -o "$2/keep.bvh" "$2/binary.bvh" 2>/dev/null; [ $? -eq 2 ] && cmp -s "$2/keep.bvh" "$2/m.bvh"' \
    sh "$G" "$T"

# --- the shared fixtures ------------------------------------------------------------
# bvh joints: what glovepup reads in a file, frame by frame, as replay prints a replay
"$G" export -o "$T/ww.bvh" traces/walk-wave.trace > /dev/null 2>&1
"$G" bvh joints "$T/ww.bvh" > "$T/ww-joints.jsonl"; rc=$?
"$G" replay --headless --joints all traces/walk-wave.trace > "$T/ww-replay.jsonl"
check "bvh joints prints one line per frame, frame numbers from 1" sh -c \
    '[ $0 -eq 0 ] && [ "$(wc -l < "$1")" -eq "$(wc -l < "$2")" ] &&
     head -n 1 "$1" | grep -q "^{\"frame\":1,\"joints\":{\"Hips\":\[" &&
     [ "$(head -n 1 "$1" | grep -o "\"[A-Za-z0-9_]*\":\[" | wc -l)" -eq 50 ]' \
    "$rc" "$T/ww-joints.jsonl" "$T/ww-replay.jsonl"
nums() { sed 's/.*"joints"://' "$1" | tr -c '0-9.e\n-' ' '; }
nums "$T/ww-joints.jsonl" > "$T/a.num"
nums "$T/ww-replay.jsonl" > "$T/b.num"
check "bvh joints of an export equals the replay's joints to 1e-5 m, every frame" sh -c \
    'paste -d "|" "$1" "$2" | awk -F "|" "{ n = split(\$1, a, \" \"); m = split(\$2, b, \" \");
	if (n != m || n < 150) bad = 1;
	for (i = 1; i <= n; i++) { d = a[i] - b[i]; if (d > 1e-5 || d < -1e-5) bad = 1 } }
	END { exit bad }"' sh "$T/a.num" "$T/b.num"
"$G" bvh joints "$T/nope.bvh" > /dev/null 2> "$T/err"; rc=$?
check "bvh joints on a missing file: exit 2, naming it" sh -c \
    '[ $0 -eq 2 ] && grep -q "nope.bvh" "$1"' "$rc" "$T/err"

if [ -z "${SHARED:-}" ]; then
	ok "shared BVH fixtures load # SKIP ../shared is absent"
else
	for f in "$SHARED"/fixtures/bvh/*.bvh; do
		check "fixture $(basename "$f") loads without warning" sh -c \
		    '"$1" bvh info --json "$2" | grep -q "\"warning\": null"' sh "$G" "$f"
	done
	check "bnr1_walk_normal_002 counts" sh -c \
	    '"$1" bvh info --json "$2" | grep -q "\"joints\": 22, \"end_sites\": 5, \"roots\": 1, \"channels\": 132, \"frames\": 31, \"frame_time\": 0.0333333"' \
	    sh "$G" "$SHARED/fixtures/bvh/bnr1_walk_normal_002.bvh"
	check "fixture converts and reads back" sh -c \
	    '"$1" bvh convert -o "$3/f.bvh" "$2" && "$1" bvh info --json "$3/f.bvh" | grep -q "\"joints\": 31, \"end_sites\": 7, \"roots\": 1, \"channels\": 96, \"frames\": 125"' \
	    sh "$G" "$SHARED/fixtures/bvh/ad_cmu1_jumping_jacks.bvh" "$T"
	# joints, info and convert agree on the unit: the joints of a file are those of its
	# converted copy (metres, read at scale 1), and the standing height info reports
	# (CMU units, 0.0564 m each) is the height joints' rest-like first frame spans
	for f in ad_cmu1_jumping_jacks bnr1_walk_normal_002; do
		F=$SHARED/fixtures/bvh/$f.bvh
		"$G" bvh convert -o "$T/u-$f.bvh" "$F" 2>/dev/null
		"$G" bvh joints "$F" 2>/dev/null | nums /dev/stdin > "$T/u1.num"
		"$G" bvh joints --scale 1 "$T/u-$f.bvh" 2>/dev/null | nums /dev/stdin > "$T/u2.num"
		check "$f: bvh joints reads the unit info and convert detect (to 1e-5 m, every frame)" sh -c \
		    'paste -d "|" "$1" "$2" | awk -F "|" "{ n = split(\$1, a, \" \"); m = split(\$2, b, \" \");
			if (n != m || n < 60) bad = 1;
			for (i = 1; i <= n; i++) { d = a[i] - b[i]; if (d > 1e-5 || d < -1e-5) bad = 1 } }
			END { exit bad + (NR < 30) }"' sh "$T/u1.num" "$T/u2.num"
	done
	F=$SHARED/fixtures/bvh/ad_cmu1_jumping_jacks.bvh
	check "CMU skeleton: bvh joints' first frame is a standing figure in metres (hips 0.8 to 1.2 m up)" sh -c \
	    '"$1" bvh joints "$2" | head -n 1 | grep -o "\"Hips\":\[[-0-9.]*,[-0-9.]*" |
	     awk -F , "{ exit !(\$2 > 0.8 && \$2 < 1.2) }"' sh "$G" "$F"
fi
exit 0
