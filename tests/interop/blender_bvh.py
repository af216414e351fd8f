# SPDX-License-Identifier: MIT
# blender_bvh.py - run inside Blender (tests/interop/run): import a `glovepup export` BVH
# file with Blender's own importer and its default settings, then check that the character
# stands upright with its left on its left, and that every bone head at the given frames
# is within 1 mm of the reference JSON Lines: `replay --headless --joints all` of the
# trace exported, or `glovepup bvh joints` of a `bvh retarget` output.  Prints "ok - ..."
# and "not ok - ..." lines.
#
#   blender -b --factory-startup --python blender_bvh.py -- FILE.bvh REPLAY.jsonl F1,F2,...
import builtins
import json
import sys

import bpy
from mathutils import Vector

TOLERANCE = 0.001  # metres

bvh_path, replay_path, frames_arg = sys.argv[sys.argv.index("--") + 1:][:3]
frames = [int(f) for f in frames_arg.split(",")]
failed = 0


def report(ok, what):
    global failed
    print(("ok - " if ok else "not ok - ") + what, flush=True)
    failed += not ok


# Blender 3.4's importer opens the file with mode 'rU', which Python 3.11 refuses
# ("invalid mode"); 'U' has meant nothing since Python 3, so it is dropped.
_open = builtins.open


def open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "") or "r"
    return _open(file, mode, *args, **kwargs)


builtins.open = open_without_u


def import_bvh(**settings):
    before = set(bpy.data.objects)
    result = bpy.ops.import_anim.bvh(filepath=bvh_path, **settings)
    new = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"]
    return result, (new[0] if new else None)


scene = bpy.context.scene
fps_before = (scene.render.fps, scene.render.fps_base, scene.frame_end)
result, arm = import_bvh()
report(result == {"FINISHED"} and arm is not None,
       "Blender %s imports the file with its default settings" % bpy.app.version_string)
if arm is None:
    sys.exit(1)

# The replay's frames, line k being BVH frame k, which the importer keys at scene frame k.
replay = []
with _open(replay_path) as f:
    for line in f:
        replay.append(json.loads(line)["joints"])
nframes = len(arm.animation_data.action.fcurves[0].keyframe_points)
report(nframes == len(replay),
       "one keyframe per replay frame (%d keyframes, %d frames)" % (nframes, len(replay)))


def heads(frame):
    scene.frame_set(frame)
    return {pb.name: arm.matrix_world @ pb.head for pb in arm.pose.bones}


# Upright and left on the left, from the skeleton alone: up is Blender's +Z, forward is
# where the toes point from the ankles, and the character's left is up x forward.
h = heads(frames[0])
up = Vector((0, 0, 1))
spine = h["Head"] - h["Hips"]
report(spine.length > 0 and spine.normalized().dot(up) > 0.95 and h["Hips"].z > h["LeftFoot"].z,
       "upright: head above hips above feet along Blender's Z (frame %d)" % frames[0])
fwd = (h["LeftToeBase"] - h["LeftFoot"]) + (h["RightToeBase"] - h["RightFoot"])
fwd.z = 0
left = up.cross(fwd.normalized())
side = (h["LeftArm"] - h["RightArm"]).dot(left)
report(side > 0.2 and (h["LeftUpLeg"] - h["RightUpLeg"]).dot(left) > 0.05,
       "the left on the left: LeftArm is %.3f m to the character's left of RightArm, "
       "facing (%.2f, %.2f)" % (side, fwd.normalized().x, fwd.normalized().y))

# Every bone head against the replay.  BVH is Y up, facing +z, the character's right at
# -x (glovepup(1), BVH EXPORT), which is the replay's frame with x mirrored; Blender's
# default import (forward -Z, up Y) turns BVH (x, y, z) into (x, -z, y).
worst, where = 0.0, ""
missing = set()
for f in frames:
    h = heads(f)
    for name, p in replay[f - 1].items():
        if name not in h:
            missing.add(name)
            continue
        want = Vector((-p[0], -p[2], p[1]))
        d = (h[name] - want).length
        if d > worst:
            worst, where = d, "%s at frame %d" % (name, f)
report(not missing, "every replay joint is a Blender bone%s" %
       (" (missing: %s)" % ", ".join(sorted(missing)) if missing else ""))
report(worst <= TOLERANCE,
       "every bone head at frames %s within 1 mm of glovepup's positions (worst %.6f m, %s)"
       % (frames_arg, worst, where or "-"))

# The second catch: the default import leaves the scene's rate and length alone.  With
# "Update Scene FPS" and "Update Scene Duration" ticked they follow the file.
frame_time = 1.0 / 60
with _open(bvh_path) as f:
    for line in f:
        if line.startswith("Frame Time:"):
            frame_time = float(line.split(":")[1])
print("# default import: scene %d fps (base %g), frames to %d; the file is %g fps, %d frames"
      % (scene.render.fps, scene.render.fps_base, scene.frame_end, 1 / frame_time, nframes))
report((scene.render.fps, scene.render.fps_base, scene.frame_end) == fps_before,
       "the default import leaves the scene at %d fps, frames to %d (README says what to tick)"
       % (fps_before[0], fps_before[2]))
bpy.ops.scene.new(type="EMPTY")
scene = bpy.context.scene
result, arm2 = import_bvh(update_scene_fps=True, update_scene_duration=True)
fps = scene.render.fps / scene.render.fps_base
report(result == {"FINISHED"} and abs(fps - 1 / frame_time) < 1e-3 and
       scene.frame_end >= nframes,
       "with Update Scene FPS and Duration the scene is %g fps, frames %d to %d"
       % (fps, scene.frame_start, scene.frame_end))

sys.exit(1 if failed else 0)
