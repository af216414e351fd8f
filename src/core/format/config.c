/* SPDX-License-Identifier: MIT */
/* config.c - the configuration: built-in defaults (docs/design.md §3, §6, Table 1), the key
 * table, value parsing, INI reading through inih, validation and the search order. */
#include "core/format/config.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ini.h>

#include "core/base/ascii.h"
#include "core/base/editdist.h"
#include "core/base/err.h"
#include "core/base/file.h"
#include "core/base/invoker.h"
#include "core/base/num.h"
#include "core/base/numfmt.h"
#include "core/base/paths.h"
#include "core/model/retarget.h"

#define DEG (3.14159265358979323846 / 180.0)
#define FILE_MAX (1024 * 1024)  /* a configuration file larger than this is a mistake */
#define RECORD_MAX 1024         /* assignments in one file (motion table included) */
#define SECTION_MAX 49          /* inih copies section names into 50 bytes */
#define PATH_VALUE_MAX 190      /* a file name that still fits "clip = NAME" on one line */

enum kind { K_VEC3, K_VEC5, K_NUM, K_ANGLE, K_ENUM, K_PATH, K_POSTURE, K_DOUBLE, K_STRING };

static const char *const switch_names[] = { "hold", "toggle", NULL };
static const char *const wrist_names[] = { "zero", "follow", NULL };
static const char *const mouse_names[] = { "off", "keep", NULL };
static const char *const cancel_names[] = { "time", "commit", NULL };
static const char *const heads_names[] = { "lower_first", "upper_first", NULL };
/* a gamepad.* key: an evdev code name, checked when the gamepad opens */
#define PAD_KEY(n, side, k) \
	{ n, K_STRING, 0, 0, OFF(pad_code[side][k]), 0, CFG_PAD_CODE_MAX - 1, "", NULL }
static const char *const vmc_mode_names[] = { "bones", "direct", "devices", NULL };

/* One fixed key: where it lives in struct gp_config and what values it takes.  lo/hi
 * bound every component (K_STRING: hi is the longest length); the *_open flags make a
 * bound exclusive; K_ENUM takes one of names (stored as its index). */
struct keydef {
	const char *name;
	unsigned char kind, lo_open, hi_open;
	size_t off;
	double lo, hi;
	const char *unit;
	const char *const *names;
};

#define OFF(m) offsetof(struct gp_config, m)
#define BOX(n, m) \
	{ n ".min", K_VEC3, 0, 0, OFF(m.min), -10, 10, "m", NULL }, \
	{ n ".max", K_VEC3, 0, 0, OFF(m.max), -10, 10, "m", NULL }

static const struct keydef keys[] = {
	BOX("workspace.left", workspace[0]),
	BOX("workspace.right", workspace[1]),
	BOX("range.left_hand", range_hand[0]),
	BOX("range.right_hand", range_hand[1]),
	BOX("range.left_foot", range_foot[0]),
	BOX("range.right_foot", range_foot[1]),
	BOX("range.waist", range_waist),
	{ "fingers.bend_on", K_NUM, 1, 0, OFF(bend_on), 0, 1, "", NULL },
	{ "fingers.bend_off", K_NUM, 0, 1, OFF(bend_off), 0, 1, "", NULL },
	{ "fingers.switch", K_ENUM, 0, 0, OFF(finger_switch), 0, 0, "", switch_names },
	{ "fingers.left.min", K_VEC5, 0, 0, OFF(finger_min[0]), 0, 1, "", NULL },
	{ "fingers.left.max", K_VEC5, 0, 0, OFF(finger_max[0]), 0, 1, "", NULL },
	{ "fingers.right.min", K_VEC5, 0, 0, OFF(finger_min[1]), 0, 1, "", NULL },
	{ "fingers.right.max", K_VEC5, 0, 0, OFF(finger_max[1]), 0, 1, "", NULL },
	{ "fingers.curl", K_NUM, 0, 0, OFF(finger_curl_deg), 0, 180, "degrees", NULL },
	{ "fingers.thumb_curl", K_NUM, 0, 0, OFF(thumb_curl_deg), 0, 180, "degrees", NULL },
	{ "waist.engage_speed", K_NUM, 1, 0, OFF(engage_speed), 0, 100, "m/s", NULL },
	{ "waist.engage_angle", K_ANGLE, 1, 0, OFF(engage_angle), 0, 180, "degrees", NULL },
	{ "waist.engage_time", K_NUM, 0, 0, OFF(engage_time), 0, 60, "s", NULL },
	{ "waist.release_time", K_NUM, 0, 0, OFF(release_time), 0, 60, "s", NULL },
	{ "waist.release_angle", K_ANGLE, 1, 0, OFF(release_angle), 0, 180, "degrees", NULL },
	{ "waist.release_still_speed", K_NUM, 0, 0, OFF(release_still_speed), 0, 100, "m/s",
	    NULL },
	{ "waist.release_hold", K_NUM, 0, 0, OFF(release_hold), 0, 60, "s", NULL },
	{ "waist.min_pelvis", K_NUM, 0, 0, OFF(min_pelvis), 0, 1, "", NULL },
	{ "waist.leg_reach", K_NUM, 1, 0, OFF(leg_reach), 0, 1, "", NULL },
	{ "posture.neutral.at", K_POSTURE, 0, 0, OFF(posture_at[0]), -10, 10, "m", NULL },
	{ "posture.bend_front.at", K_POSTURE, 0, 0, OFF(posture_at[1]), -10, 10, "m", NULL },
	{ "posture.bend_back.at", K_POSTURE, 0, 0, OFF(posture_at[2]), -10, 10, "m", NULL },
	{ "posture.tilt_right.at", K_POSTURE, 0, 0, OFF(posture_at[3]), -10, 10, "m", NULL },
	{ "posture.tilt_left.at", K_POSTURE, 0, 0, OFF(posture_at[4]), -10, 10, "m", NULL },
	{ "motion.cancel_radius", K_NUM, 1, 0, OFF(cancel_radius), 0, 10, "m", NULL },
	{ "motion.cancel_mode", K_ENUM, 0, 0, OFF(cancel_mode), 0, 0, "", cancel_names },
	{ "motion.reverse_time", K_NUM, 0, 0, OFF(reverse_time), 0, 10, "s", NULL },
	{ "motion.lean", K_NUM, 0, 0, OFF(clip_lean), 0, 1, "", NULL },
	{ "motion.turn_rate", K_ANGLE, 0, 0, OFF(turn_rate), 0, 3600, "degrees/s per m", NULL },
	{ "motion.turn_deadzone", K_NUM, 0, 0, OFF(turn_deadzone), 0, 10, "m", NULL },
	{ "motion.hold_margin", K_NUM, 0, 0, OFF(hold_margin), 0, 10, "m", NULL },
	{ "motion.gesture_time", K_NUM, 0, 0, OFF(gesture_time), 0, 1, "s", NULL },
	{ "motion.blend_time", K_NUM, 0, 0, OFF(blend_time), 0, 10, "s", NULL },
	{ "motion.table", K_PATH, 0, 0, OFF(motion_table), 0, 0, "", NULL },
	{ "motion.max_clip_bytes", K_DOUBLE, 0, 0, OFF(max_clip_bytes), 0, 1e12, "", NULL },
	{ "legs.window", K_NUM, 1, 0, OFF(leg_window), 0, 60, "s", NULL },
	{ "legs.hysteresis", K_NUM, 0, 0, OFF(leg_hysteresis), 0, 10, "m", NULL },
	{ "ik.wrist", K_ENUM, 0, 0, OFF(wrist), 0, 0, "", wrist_names },
	{ "ik.arm_soften", K_NUM, 1, 0, OFF(arm_soften), 0, 1, "", NULL },
	{ "ik.leg_soften", K_NUM, 1, 0, OFF(leg_soften), 0, 1, "", NULL },
	{ "ik.foot", K_ENUM, 0, 0, OFF(foot), 0, 0, "", wrist_names },
	{ "ik.ankle_dorsiflexion", K_ANGLE, 0, 0, OFF(ankle_limit[0]), 0, 90, "degrees", NULL },
	{ "ik.ankle_plantarflexion", K_ANGLE, 0, 0, OFF(ankle_limit[1]), 0, 90, "degrees",
	    NULL },
	{ "ik.ankle_inversion", K_ANGLE, 0, 0, OFF(ankle_limit[2]), 0, 90, "degrees", NULL },
	{ "ik.ankle_eversion", K_ANGLE, 0, 0, OFF(ankle_limit[3]), 0, 90, "degrees", NULL },
	{ "ik.wrist_flex", K_ANGLE, 0, 0, OFF(wrist_flex), 0, 180, "degrees", NULL },
	{ "ik.wrist_side", K_ANGLE, 0, 0, OFF(wrist_side), 0, 180, "degrees", NULL },
	{ "ik.elbow_min", K_ANGLE, 0, 0, OFF(elbow_min), 0, 90, "degrees", NULL },
	{ "ik.knee_min", K_ANGLE, 0, 0, OFF(knee_min), 0, 90, "degrees", NULL },
	{ "ik.swivel_speed", K_ANGLE, 1, 0, OFF(swivel_speed), 0, 36000, "degrees/s", NULL },
	{ "body.knee_flex", K_ANGLE, 0, 0, OFF(knee_flex), 0, 60, "degrees", NULL },
	{ "body.follow", K_VEC3, 0, 0, OFF(follow), 0, 2, "", NULL },
	{ "body.heel_lift", K_ANGLE, 0, 0, OFF(heel_lift), 0, 60, "degrees", NULL },
	{ "body.squat_lean", K_ANGLE, 0, 0, OFF(squat_lean), 0, 90, "degrees", NULL },
	{ "body.balance", K_NUM, 0, 0, OFF(balance), 0, 1, "", NULL },
	{ "body.com_margin", K_NUM, 0, 0, OFF(com_margin), 0, 1, "m", NULL },
	{ "body.follow_min", K_NUM, 0, 0, OFF(follow_min), 0, 1, "", NULL },
	{ "body.trunk_max", K_ANGLE, 0, 0, OFF(trunk_max), 0, 90, "degrees", NULL },
	{ "body.weight_shift", K_NUM, 1, 0, OFF(weight_shift), 0, 2, "m", NULL },
	{ "body.foot_gap", K_NUM, 0, 0, OFF(foot_gap), 0, 0.5, "m", NULL },
	{ "body.ease_speed", K_NUM, 1, 0, OFF(ease_speed), 0, 100, "m/s", NULL },
	{ "motion.fade_speed", K_NUM, 1, 0, OFF(fade_speed), 0, 100, "m/s", NULL },
	{ "glove.still_time", K_DOUBLE, 1, 0, OFF(still_time), 0, 10, "s", NULL },
	{ "glove.velocity_window", K_NUM, 0, 0, OFF(velocity_window), 0, 1, "s", NULL },
	{ "glove.velocity_noise", K_NUM, 1, 0, OFF(velocity_noise), 0, 10, "m/s", NULL },
	{ "replay.rate", K_NUM, 0, 0, OFF(replay_rate), 1, 10000, "Hz", NULL },
	{ "replay.max_duration", K_NUM, 0, 0, OFF(replay_max_duration), 1, 86400, "s", NULL },
	{ "replay.max_frames", K_NUM, 0, 0, OFF(replay_max_frames), 1, 1e9, "", NULL },
	{ "replay.max_expect_gap", K_NUM, 0, 0, OFF(replay_max_expect_gap), 0, 86400, "s", NULL },
	{ "replay.max_map_bytes", K_NUM, 0, 0, OFF(replay_max_map_bytes), 1, RT_MAP_MAX_FILE,
	    "bytes", NULL },
	{ "filter.mincutoff", K_NUM, 1, 0, OFF(filter_mincutoff), 0, 1000, "Hz", NULL },
	{ "filter.beta", K_NUM, 0, 0, OFF(filter_beta), 0, 1000, "s/m", NULL },
	{ "filter.dcutoff", K_NUM, 1, 0, OFF(filter_dcutoff), 0, 1000, "Hz", NULL },
	{ "p5.left.path", K_STRING, 0, 0, OFF(p5_path[0]), 0, PATH_VALUE_MAX, "", NULL },
	{ "p5.right.path", K_STRING, 0, 0, OFF(p5_path[1]), 0, PATH_VALUE_MAX, "",
	    NULL },
	{ "p5.mouse_mode", K_ENUM, 0, 0, OFF(p5_mouse_mode), 0, 0, "", mouse_names },
	{ "p5.rescan", K_NUM, 1, 0, OFF(p5_rescan), 0, 3600, "s", NULL },
	{ "p5.outlier", K_NUM, 1, 0, OFF(p5_outlier), 0, 1, "", NULL },
	{ "p5.head_order", K_ENUM, 0, 0, OFF(p5_head_order), 0, 0, "", heads_names },
	{ "vmc.mode", K_ENUM, 0, 0, OFF(vmc_mode), 0, 0, "", vmc_mode_names },
	{ "vmc.timeout", K_NUM, 1, 0, OFF(vmc_timeout), 0, 60, "s", NULL },
	{ "vmc.left.offset", K_VEC3, 0, 0, OFF(vmc_offset[0]), -10, 10, "m", NULL },
	{ "vmc.right.offset", K_VEC3, 0, 0, OFF(vmc_offset[1]), -10, 10, "m", NULL },
	{ "vmc.left.serial", K_STRING, 0, 0, OFF(vmc_serial[0]), 0, CFG_VMC_SERIAL_MAX - 1, "",
	    NULL },
	{ "vmc.right.serial", K_STRING, 0, 0, OFF(vmc_serial[1]), 0, CFG_VMC_SERIAL_MAX - 1, "",
	    NULL },
	PAD_KEY("gamepad.left.x", 0, 0),
	PAD_KEY("gamepad.left.y", 0, 1),
	PAD_KEY("gamepad.left.z", 0, 2),
	PAD_KEY("gamepad.left.index", 0, 3),
	PAD_KEY("gamepad.left.thumb", 0, 4),
	PAD_KEY("gamepad.right.x", 1, 0),
	PAD_KEY("gamepad.right.y", 1, 1),
	PAD_KEY("gamepad.right.z", 1, 2),
	PAD_KEY("gamepad.right.index", 1, 3),
	PAD_KEY("gamepad.right.thumb", 1, 4),
	/* calibration wizard step durations (glovepup-calibrate in glovepup(1)) */
	{ "calibrate.rest_time", K_NUM, 1, 0, OFF(calib_time[0]), 0, 600, "s", NULL },
	{ "calibrate.sweep_time", K_NUM, 1, 0, OFF(calib_time[1]), 0, 600, "s", NULL },
	{ "calibrate.fingers_time", K_NUM, 1, 0, OFF(calib_time[2]), 0, 600, "s", NULL },
};
#define NKEYS ((int)(sizeof(keys) / sizeof(keys[0])))

/* The fields of a motion row, motion.<name>.<field>. */
static const char *const motion_fields[] = { "when", "clip", "cancel", "cyclic", "arms",
	"enabled", "map" };
#define NFIELDS ((int)(sizeof(motion_fields) / sizeof(motion_fields[0])))

static const char *const builtin_names[] = { "step_right", "step_left", "step_back",
	"jump", "walk", "duck", "punch_right", "punch_left", "kick_right", "kick_left", NULL };

/* Where each assignment of the file being read stood: duplicate keys are errors, and a
 * failed cross-key check names the line of the key it blames. */
struct record {
	char key[GP_ERR_KEY_MAX];
	int line;
	int file;  /* 0 the file being loaded, 1 its motion table */
};

struct records {
	struct record *r;
	int n, cap;
};

struct load_ctx {
	struct gp_config *c;
	const char *file;
	int line;
	int depth;               /* 0 a configuration file, 1 a motion table it names */
	int fileno;              /* index into files[] for records */
	struct gp_error *err;
	int failed;
	int fail_line;           /* the line of the first failure */
	struct records *recs;    /* shared with a nested motion-table read; NULL: none kept */
	const char *files[2];
	/* the line reader over the text */
	const char *pos, *end;
};

static int apply(struct load_ctx *x, const char *key, const char *value);
static int load_file(struct load_ctx *x, const char *path);
static int check_motions(const struct gp_config *c, int thresholds, struct gp_error *err);
static void blame(const struct load_ctx *x);

/* --- defaults ------------------------------------------------------------------------ */

static void
set_box(struct cfg_box *b, float x0, float y0, float z0, float x1, float y1, float z1)
{
	b->min[0] = x0, b->min[1] = y0, b->min[2] = z0;
	b->max[0] = x1, b->max[1] = y1, b->max[2] = z1;
}

static void
add_builtin(struct gp_config *c, const char *name, int axis, int op, float value,
    float cancel, int cyclic, int arms)
{
	struct cfg_motion *m = &c->motion[c->nmotions++];

	memset(m, 0, sizeof(*m));
	snprintf(m->name, sizeof(m->name), "%s", name);
	snprintf(m->clip, sizeof(m->clip), "motions/%s.bvh", name);
	m->axis = axis;
	m->op = op;
	m->value = value;
	m->cancel = cancel;
	m->cyclic = cyclic;
	m->arms = arms;
}

/* The gesture rows of the default table: a forward thrust of the hand driving the limb
 * faster than 1.5 m/s (glovepup.conf(5) says why), not cancellable, the clip drives the
 * whole body. */
static void
add_gesture(struct gp_config *c, const char *name, int limb)
{
	add_builtin(c, name, 2, CFG_OP_GT, 1.5f, 0.0f, 0, 0);
	c->motion[c->nmotions - 1].gesture = 1;
	c->motion[c->nmotions - 1].limb = limb;
	c->motion[c->nmotions - 1].sign = 1;
}

/* The boxes are chosen so that every hand at the centre of its workspace gives the rest
 * pose (glovepup.conf(5) explains each number): workspace centres are where a hand
 * naturally hovers over its own tower, hand ranges centre on a relaxed hanging hand, foot
 * ranges centre on the planted foot (the lower half of the hand's travel keeps the foot on
 * the floor, since a foot target below the floor is clamped), and the waist box centres on
 * the rest waist point (0, 0.7, 0) with Table 1 well inside it. */
static void
default_boxes(struct gp_config *c)
{
	set_box(&c->workspace[0], -0.20f, -0.15f, -0.85f, 0.20f, 0.25f, -0.45f);
	set_box(&c->workspace[1], -0.20f, -0.15f, -0.85f, 0.20f, 0.25f, -0.45f);
	set_box(&c->range_hand[0], -0.70f, 0.20f, -0.40f, 0.25f, 1.60f, 0.50f);
	set_box(&c->range_hand[1], -0.25f, 0.20f, -0.40f, 0.70f, 1.60f, 0.50f);
	set_box(&c->range_foot[0], -0.45f, -0.40f, -0.50f, 0.25f, 0.40f, 0.50f);
	set_box(&c->range_foot[1], -0.25f, -0.40f, -0.50f, 0.45f, 0.40f, 0.50f);
	set_box(&c->range_waist, -0.45f, 0.15f, -0.45f, 0.45f, 1.25f, 0.45f);
}

void
config_defaults(struct gp_config *c)
{
	memset(c, 0, sizeof(*c));
	default_boxes(c);
	c->bend_on = 0.6f;
	c->bend_off = 0.4f;
	c->finger_switch = CFG_SWITCH_HOLD;
	for (int g = 0; g < 2; g++)
		for (int f = 0; f < 5; f++)
			c->finger_min[g][f] = 0.0f, c->finger_max[g][f] = 1.0f;
	c->engage_speed = 0.10f;
	c->engage_angle = (float)(30 * DEG);
	c->engage_time = 0.10f;
	c->release_time = 0.30f;
	c->release_angle = (float)(60 * DEG);
	c->release_still_speed = 0.03f;
	c->release_hold = 0.15f;
	c->cancel_radius = 0.10f;
	c->cancel_mode = CFG_CANCEL_COMMIT;
	c->reverse_time = 0.16f;
	c->clip_lean = 0.6f;
	c->hold_margin = 0.10f;
	c->gesture_time = 0.05f;
	c->turn_rate = (float)(180 * DEG);
	c->turn_deadzone = 0.05f;
	c->blend_time = 0.20f;
	c->leg_window = 0.30f;
	c->leg_hysteresis = 0.02f;
	c->wrist = CFG_WRIST_ZERO;
	c->posture_set = 0;
	for (int k = 0; k < CFG_POSTURES; k++)
		config_posture_at(c, k, c->posture_at[k]);
	c->min_pelvis = 0.45f;
	c->leg_reach = 0.995f;
	c->arm_soften = 0.97f;
	c->leg_soften = 0.995f;
	c->foot = CFG_WRIST_ZERO;
	c->ankle_limit[0] = (float)(20 * DEG);
	c->ankle_limit[1] = (float)(50 * DEG);
	c->ankle_limit[2] = (float)(35 * DEG);
	c->ankle_limit[3] = (float)(15 * DEG);
	c->wrist_flex = (float)(70 * DEG);
	c->wrist_side = (float)(25 * DEG);
	c->elbow_min = (float)(30 * DEG);
	c->knee_min = (float)(30 * DEG);
	c->swivel_speed = (float)(300 * DEG);
	c->knee_flex = (float)(20 * DEG);
	c->follow[0] = 0.8f;
	c->follow[1] = 1.0f;
	c->follow[2] = 1.0f;
	c->heel_lift = (float)(35 * DEG);
	c->squat_lean = (float)(40 * DEG);
	c->balance = 1.0f;
	c->com_margin = 0.03f;
	c->follow_min = 0.34f;
	c->trunk_max = (float)(60 * DEG);
	c->weight_shift = 0.10f;
	c->foot_gap = 0.06f;
	c->ease_speed = 1.0f;
	c->fade_speed = 0.6f;
	c->finger_curl_deg = 80.0f;
	c->thumb_curl_deg = 45.0f;
	c->still_time = 0.1;
	c->velocity_window = 0.25f;
	c->velocity_noise = 0.01f;
	c->p5_mouse_mode = CFG_MOUSE_OFF;
	c->p5_rescan = 1.5f;
	c->p5_outlier = 0.2f;
	{
		static const char *const pad[2][5] = {
			{ "ABS_X", "ABS_Y", "ABS_Z", "BTN_TL", "BTN_THUMBL" },
			{ "ABS_RX", "ABS_RY", "ABS_RZ", "BTN_TR", "BTN_THUMBR" },
		};

		for (int side = 0; side < 2; side++)
			for (int k = 0; k < 5; k++)
				snprintf(c->pad_code[side][k], sizeof(c->pad_code[side][k]), "%s",
				    pad[side][k]);
	}
	c->vmc_mode = CFG_VMC_BONES;
	c->vmc_timeout = 0.5f;
	/* a person's hands held forward at lower-chest height, 0.2 m each side of the hips,
	 * 0.25 m up and 0.3 m forward, land on the centre of the default workspace boxes
	 * (which are the P5's) */
	c->vmc_offset[0][0] = 0.2f, c->vmc_offset[0][1] = -0.2f, c->vmc_offset[0][2] = -0.95f;
	c->vmc_offset[1][0] = -0.2f, c->vmc_offset[1][1] = -0.2f, c->vmc_offset[1][2] = -0.95f;
	c->p5_head_order = CFG_HEADS_LOWER_FIRST;
	c->replay_rate = 60.0f;
	c->max_clip_bytes = 268435456.0;
	c->replay_max_duration = 3600.0f;
	c->replay_max_frames = 1e6f;
	c->replay_max_expect_gap = 10.0f;
	c->replay_max_map_bytes = 1048576.0f;
	c->filter_mincutoff = 1.0f;
	c->filter_beta = 5.0f;
	c->filter_dcutoff = 1.0f;
	c->calib_time[0] = 3.0f;
	c->calib_time[1] = 10.0f;
	c->calib_time[2] = 6.0f;
	add_builtin(c, "step_right", 0, CFG_OP_GT, 0.3f, 0.3f, 0, 0);
	add_builtin(c, "step_left", 0, CFG_OP_LT, -0.3f, 0.3f, 0, 0);
	add_builtin(c, "step_back", 2, CFG_OP_LT, -0.3f, 0.3f, 0, 0);
	add_builtin(c, "jump", 1, CFG_OP_GT, 1.1f, 0.1f, 0, 0);
	add_builtin(c, "walk", 2, CFG_OP_GT, 0.3f, 0.1f, 1, 1);
	add_builtin(c, "duck", 1, CFG_OP_LT, 0.3f, 0.1f, 0, 0);
	add_gesture(c, "punch_right", CFG_LIMB_RIGHT_HAND);
	add_gesture(c, "punch_left", CFG_LIMB_LEFT_HAND);
	add_gesture(c, "kick_right", CFG_LIMB_RIGHT_FOOT);
	add_gesture(c, "kick_left", CFG_LIMB_LEFT_FOOT);
	snprintf(c->source, sizeof(c->source), "built-in defaults");
}

/* The Table 1 thresholds, so a posture is fully reached where its motion would
 * trigger: bend_front/back along z, tilt right/left along x. */
void
config_posture_at(const struct gp_config *c, int k, float out[3])
{
	static const int axis[CFG_POSTURES] = { 0, 2, 2, 0, 0 };
	static const float sign[CFG_POSTURES] = { 0.0f, 1.0f, -1.0f, 1.0f, -1.0f };
	const float off = 0.3f;

	if (k < 0 || k >= CFG_POSTURES)
		k = 0;
	if (c->posture_set >> k & 1u) {
		memcpy(out, c->posture_at[k], 3 * sizeof(float));
		return;
	}
	for (int a = 0; a < 3; a++)
		out[a] = 0.5f * (c->range_waist.min[a] + c->range_waist.max[a]);
	if (sign[k] > 0.0f)
		out[axis[k]] += off;
	else if (sign[k] < 0.0f)
		out[axis[k]] -= off;
}

const char *
config_key_name(int i)
{
	return i >= 0 && i < NKEYS ? keys[i].name : NULL;
}

/* --- errors and suggestions ---------------------------------------------------------- */

static int
fail(struct load_ctx *x, int code, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int
fail(struct load_ctx *x, int code, const char *key, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	/* a table a trace named may be any file of its folder: its content, keys and
	 * section names included, is never quoted (err.h) */
	if (x->depth > 0 && x->c->confine[0] != '\0' && code != GP_ENOMEM) {
		snprintf(msg, sizeof(msg), "not a valid line of a motion table (expected "
		    "[motion.NAME] sections of when, clip, cancel, cyclic, arms, enabled or map keys; "
		    "see glovepup.conf(5))");
		key = "motion.table";
	}
	gp_error_set(x->err, code, x->file, x->line, 0, "%s", msg);
	if (x->err != NULL)
		snprintf(x->err->key, sizeof(x->err->key), "%s", key);
	x->failed = 1;
	x->fail_line = x->line;
	return code;
}

/* Only candidates within 3 edits are ever suggested, and the distance is at least the
 * difference in length: skip the rest without the quadratic work. */
static void
consider(const char *key, const char *cand, int *best, char *out, size_t n)
{
	int dl = (int)strlen(key) - (int)strlen(cand), d;

	if (dl > 3 || dl < -3)
		return;
	d = gp_edit_distance(key, cand);

	if (d < *best) {
		*best = d;
		snprintf(out, n, "%s", cand);
	}
}

/* The nearest known key: the fixed keys, every field of the rows in the table, and the
 * fields of the row the key names (motion.punch.whn -> motion.punch.when).  A suggestion
 * is made only when it is close relative to the key's length. */
static int
suggest(const struct gp_config *c, const char *key, char *out, size_t n)
{
	char cand[GP_ERR_KEY_MAX + 8], name[GP_ERR_KEY_MAX];
	int best = GP_ERR_KEY_MAX + 1, len = (int)strlen(key);
	const char *dot;

	for (int i = 0; i < NKEYS; i++)
		consider(key, keys[i].name, &best, out, n);
	for (int m = 0; m < c->nmotions; m++)
		for (int f = 0; f < NFIELDS; f++) {
			snprintf(cand, sizeof(cand), "motion.%s.%s", c->motion[m].name,
			    motion_fields[f]);
			consider(key, cand, &best, out, n);
		}
	if (strncmp(key, "motion.", 7) == 0 && (dot = strrchr(key + 7, '.')) != NULL &&
	    (size_t)(dot - key) < sizeof(name)) {
		snprintf(name, sizeof(name), "%.*s", (int)(dot - key), key);
		for (int f = 0; f < NFIELDS; f++) {
			snprintf(cand, sizeof(cand), "%s.%s", name, motion_fields[f]);
			consider(key, cand, &best, out, n);
		}
	}
	return best <= 3 && best * 3 <= len;
}

static int
unknown_key(struct load_ctx *x, const char *key)
{
	char s[GP_ERR_KEY_MAX + 8];

	if (suggest(x->c, key, s, sizeof(s)))
		return fail(x, GP_ENOENT, key, "unknown key '%s' (did you mean '%s'?)", key, s);
	return fail(x, GP_ENOENT, key, "unknown key '%s'", key);
}

/* --- values ---------------------------------------------------------------------------- */

/* Up to want numbers separated by blanks and/or one comma: "0.1 0.2 0.3", "0.1, 0.2,0.3".
 * Returns how many were read, or -1 on anything that is not that. */
static int
parse_numbers(const char *s, double *v, int want)
{
	const char *end = s + strlen(s), *stop;
	int n = 0;

	while (*s == ' ' || *s == '\t')
		s++;
	while (*s != '\0') {
		if (n == want || num_parse(s, end, &v[n], &stop) != NUM_OK)
			return -1;
		n++;
		s = stop;
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == ',') {
			s++;
			while (*s == ' ' || *s == '\t')
				s++;
			if (*s == '\0')
				return -1;
		} else if (*s != '\0' && s == stop) {
			return -1;
		}
	}
	return n;
}

static int
in_range(const struct keydef *k, double v)
{
	if (!isfinite(v))
		return 0;
	if (k->lo_open ? v <= k->lo : v < k->lo)
		return 0;
	return k->hi_open ? v < k->hi : v <= k->hi;
}

static int
range_error(struct load_ctx *x, const struct keydef *k, const char *value)
{
	return fail(x, GP_ERANGE, k->name, "%s must be %s %g and %s %g%s%s, got '%.60s'",
	    k->name, k->lo_open ? "greater than" : "at least", k->lo, k->hi_open ?
	    "less than" : "at most", k->hi, *k->unit ? " " : "", k->unit, value);
}

static int
set_numbers(struct load_ctx *x, const struct keydef *k, const char *value)
{
	int want = k->kind == K_VEC3 || k->kind == K_POSTURE ? 3 : k->kind == K_VEC5 ? 5 : 1;
	float *dst = (float *)(void *)((char *)x->c + k->off);
	double v[5];
	char form[96];

	if (parse_numbers(value, v, want) != want) {
		snprintf(form, sizeof(form), "%s", want == 3 ? "three numbers 'x y z'" :
		    want == 5 ? "five numbers 'thumb index middle ring pinky'" : "a number");
		return fail(x, GP_EPARSE, k->name, "%s: expected %s, got '%.60s'", k->name,
		    form, value);
	}
	for (int i = 0; i < want; i++)
		if (!in_range(k, v[i]))
			return range_error(x, k, value);
	if (k->kind == K_DOUBLE) {
		*(double *)(void *)dst = v[0];
		return GP_OK;
	}
	for (int i = 0; i < want; i++)
		dst[i] = (float)(k->kind == K_ANGLE ? v[i] * DEG : v[i]);
	if (k->kind == K_POSTURE)
		x->c->posture_set |= 1u << ((k->off - OFF(posture_at)) /
		    sizeof(x->c->posture_at[0]));
	return GP_OK;
}

/* "'a', 'b' or 'c'" from a name list. */
static void
word_list(const char *const *names, char *buf, size_t n)
{
	size_t len = 0;

	buf[0] = '\0';
	for (int i = 0; names[i] != NULL && len < n; i++) {
		int w = snprintf(buf + len, n - len, "%s'%s'", i == 0 ? "" : names[i + 1] == NULL ?
		    " or " : ", ", names[i]);

		if (w < 0)
			break;
		len += (size_t)w;
	}
}

/* A string value, stored as given; `""` is the empty string (how the default is
 * written). */
static int
set_string(struct load_ctx *x, const struct keydef *k, const char *value)
{
	char *dst = (char *)x->c + k->off;
	size_t len = strlen(value);

	if (strcmp(value, "\"\"") == 0)
		value = "", len = 0;
	if (len > (size_t)k->hi)
		return fail(x, GP_ELIMIT, k->name, "%s: longer than %g characters", k->name,
		    k->hi);
	for (const char *p = value; *p != '\0'; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			return fail(x, GP_EPARSE, k->name, "%s: control character in the value",
			    k->name);
	if (strchr(value, ';') != NULL)
		return fail(x, GP_EPARSE, k->name, "%s: ';' cannot be part of a value (after a "
		    "blank it starts a comment, so the file would not read back)", k->name);
	memcpy(dst, value, len + 1);
	return GP_OK;
}

/* ASCII case-insensitive equality (strcasecmp would follow the locale). */
static int
same_word(const char *a, const char *b)
{
	for (; *a != '\0' && *b != '\0'; a++, b++)
		if ((*a | 0x20) != *b && !(*a == *b))
			return 0;
	return *a == *b;
}

static int
match_word(const char *value, const char *const *names)
{
	for (int i = 0; names[i] != NULL; i++)
		if (same_word(value, names[i]))
			return i;
	return -1;
}

/* yes/no, true/false, on/off, 1/0 in any case; -1 for anything else. */
static int
parse_bool(const char *value)
{
	static const char *const yes[] = { "yes", "true", "on", "1", NULL };
	static const char *const no[] = { "no", "false", "off", "0", NULL };

	if (match_word(value, yes) >= 0)
		return 1;
	return match_word(value, no) >= 0 ? 0 : -1;
}

static int
check_path(struct load_ctx *x, const char *key, const char *value)
{
	if (*value == '\0')
		return fail(x, GP_EPARSE, key, "%s: expected a file name", key);
	if (strlen(value) > PATH_VALUE_MAX)
		return fail(x, GP_ELIMIT, key, "%s: the file name is longer than %d characters",
		    key, PATH_VALUE_MAX);
	for (const char *p = value; *p != '\0'; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			return fail(x, GP_EPARSE, key, "%s: control character in file name",
			    key);
	if (strchr(value, ';') != NULL)
		return fail(x, GP_EPARSE, key, "%s: ';' cannot be part of a file name here (after "
		    "a blank it starts a comment, so the file would not read back)", key);
	return GP_OK;
}

/* The directory part of file ("" for a bare name, "/" for "/x"), for relative paths. */
static void
dir_of(const char *file, char *buf, size_t n)
{
	const char *slash = file != NULL ? strrchr(file, '/') : NULL;

	if (slash == NULL)
		snprintf(buf, n, ".");
	else if (slash == file)
		snprintf(buf, n, "/");
	else
		snprintf(buf, n, "%.*s", (int)(slash - file), file);
}

/* motion.table: the named file replaces the whole motion table at this point. */
static int
set_table(struct load_ctx *x, const struct keydef *k, const char *value)
{
	char dir[CFG_PATH_MAX], path[CFG_PATH_MAX];
	int rc;

	if ((rc = check_path(x, k->name, value)) != GP_OK)
		return rc;
	if (x->depth > 0)
		return fail(x, GP_EINVAL, k->name, "%s: a motion table cannot name another",
		    k->name);
	for (int i = 0; x->recs != NULL && i < x->recs->n; i++)
		if (x->recs->r[i].file == x->fileno &&
		    strncmp(x->recs->r[i].key, "motion.", 7) == 0 &&
		    strchr(x->recs->r[i].key + 7, '.') != NULL)
			return fail(x, GP_EINVAL, k->name, "%s must come before any [motion.NAME] "
			    "section (it replaces the whole table)", k->name);
	dir_of(x->file, dir, sizeof(dir));
	if (gp_join_path(dir, value, path, sizeof(path)) != GP_OK)
		return fail(x, GP_ELIMIT, k->name, "%s: the file name is too long", k->name);
	if (x->c->confine[0] != '\0') {
		enum gp_world w = gp_trace_file(path, x->c->confine, gp_datadir(dir,
		    sizeof(dir)) == GP_OK ? dir : NULL, ".conf|.motions");

		if (w == GP_WORLD_KIND)
			return fail(x, GP_EINVAL, k->name, "%s: '%.60s' is not a *.conf or "
			    "*.motions file (a trace may name only those as a motion table)",
			    k->name, value);
		if (w != GP_WORLD_OK)
			return fail(x, GP_EINVAL, k->name, "%s: '%.60s' %s", k->name, value,
			    gp_world_why(w));
	}
	x->c->nmotions = 0;
	snprintf(x->c->motion_table, sizeof(x->c->motion_table), "%s", path);
	/* the copy in *c outlives this call: later errors about table rows name it */
	x->files[1] = x->c->motion_table;
	return load_file(x, x->c->motion_table);
}

static int
set_fixed(struct load_ctx *x, const struct keydef *k, const char *value)
{
	int *dst = (int *)(void *)((char *)x->c + k->off);
	char words[96];
	int v;

	switch (k->kind) {
	case K_ENUM:
		if ((v = match_word(value, k->names)) < 0) {
			word_list(k->names, words, sizeof(words));
			return fail(x, GP_EPARSE, k->name, "%s: expected %s", k->name, words);
		}
		*dst = v;
		return GP_OK;
	case K_PATH:
		return set_table(x, k, value);
	case K_STRING:
		return set_string(x, k, value);
	default:
		return set_numbers(x, k, value);
	}
}

/* --- motion rows --------------------------------------------------------------------- */

static int
valid_motion_name(const char *s, size_t len)
{
	if (len == 0 || len >= CFG_NAME_MAX)
		return 0;
	for (size_t i = 0; i < len; i++)
		if (!(gp_lower(s[i]) >= 'a' && gp_lower(s[i]) <= 'z') && !(s[i] >= '0' && s[i] <= '9') &&
		    s[i] != '_' && s[i] != '-')
			return 0;
	return 1;
}

static int
find_motion(const struct gp_config *c, const char *name)
{
	for (int i = 0; i < c->nmotions; i++)
		if (strcmp(c->motion[i].name, name) == 0)
			return i;
	return -1;
}

/* A new row has no condition (axis -1) and no clip until the file gives them; validation
 * says so when it never does. */
static int
new_motion(struct load_ctx *x, const char *key, const char *name)
{
	struct cfg_motion *m;
	if (x->c->nmotions >= CFG_MAX_MOTIONS)
		return fail(x, GP_ELIMIT, key, "too many motions (at most %d): '%s'",
		    CFG_MAX_MOTIONS, name);
	m = &x->c->motion[x->c->nmotions];
	memset(m, 0, sizeof(*m));
	snprintf(m->name, sizeof(m->name), "%s", name);
	m->axis = -1;
	m->cancel = 0.1f;
	return x->c->nmotions++;
}

static void
remove_motion(struct gp_config *c, int i)
{
	memmove(&c->motion[i], &c->motion[i + 1],
	    (size_t)(c->nmotions - i - 1) * sizeof(c->motion[0]));
	c->nmotions--;
}

static const char *const limb_names[CFG_LIMB_COUNT] = { "left_hand", "right_hand",
	"left_foot", "right_foot" };
/* index = 2 * axis + (sign < 0) */
static const char *const dir_names[6] = { "right", "left", "up", "down", "forward",
	"back" };

const char *
config_limb_name(int limb)
{
	return limb >= 0 && limb < CFG_LIMB_COUNT ? limb_names[limb] : "?";
}

const char *
config_direction_name(int axis, int sign)
{
	return axis >= 0 && axis <= 2 ? dir_names[2 * axis + (sign < 0)] : "?";
}

static const char *
skip_blanks(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return s;
}

/* The word at s (letters, digits, '_') into w; returns the text after it. */
static const char *
read_word(const char *s, char *w, size_t n)
{
	size_t k = 0;

	for (; (gp_lower(*s) >= 'a' && gp_lower(*s) <= 'z') || (*s >= '0' && *s <= '9') || *s == '_';
	    s++)
		if (k + 1 < n)
			w[k++] = *s;
	w[k] = '\0';
	return s;
}

/* The entry of names (n of them) a word is, or -1; *near gets the closest within two
 * edits ("" when none), for a "did you mean". */
static int
word_index(const char *w, const char *const *names, int n, const char **near)
{
	int best = 3;

	*near = "";
	for (int i = 0; i < n; i++) {
		int d = gp_edit_distance(w, names[i]);

		if (d == 0)
			return i;
		if (d < best && 2 * (size_t)d <= strlen(w))
			best = d, *near = names[i];
	}
	return -1;
}

/* "<axis> <op> <value>": axis x|y|z, op > or <, value in metres (blanks optional); or a
 * gesture, "<limb> <direction> > <speed> [m/s]".  Returns 0, or a gp_code with why set. */
static int
parse_when(const char *s, struct cfg_motion *m, char *why, size_t n)
{
	const char *end = s + strlen(s), *stop, *near;
	char limb[24], dir[24];
	double v;
	int axis, op, li, di;

	s = skip_blanks(s);
	stop = read_word(s, limb, sizeof(limb));
	if (stop - s > 1) {
		/* a gesture: every word is checked, so the message names the wrong one */
		if ((li = word_index(limb, limb_names, CFG_LIMB_COUNT, &near)) < 0) {
			snprintf(why, n, "unknown limb '%s'%s%s%s (left_hand, right_hand, left_foot "
			    "or right_foot)", limb, *near ? ", did you mean '" : "", near,
			    *near ? "'?" : "");
			return GP_EPARSE;
		}
		s = skip_blanks(stop);
		stop = read_word(s, dir, sizeof(dir));
		if ((di = word_index(dir, dir_names, 6, &near)) < 0) {
			snprintf(why, n, "unknown direction '%s'%s%s%s (forward, back, left, right, "
			    "up or down)", dir, *near ? ", did you mean '" : "", near,
			    *near ? "'?" : "");
			return GP_EPARSE;
		}
		s = skip_blanks(stop);
		if (*s != '>') {
			snprintf(why, n, "a gesture triggers above a speed: expected '%s %s > "
			    "<m/s>' (e.g. 'right_hand forward > 1.5 m/s')", limb, dir);
			return GP_EPARSE;
		}
		s = skip_blanks(s + 1);
		if (num_parse(s, end, &v, &stop) != NUM_OK) {
			snprintf(why, n, "expected a speed in m/s after '>'");
			return GP_EPARSE;
		}
		s = skip_blanks(stop);
		if (strncmp(s, "m/s", 3) == 0)
			s = skip_blanks(s + 3);
		if (*s != '\0') {
			snprintf(why, n, "unexpected '%.40s' after the speed (only 'm/s' may follow)",
			    s);
			return GP_EPARSE;
		}
		if (!(v > 0.0 && v <= 10.0)) {
			snprintf(why, n, "a gesture speed must be above 0 and at most 10 m/s");
			return GP_ERANGE;
		}
		m->gesture = 1, m->limb = li, m->axis = di / 2, m->sign = di % 2 ? -1 : 1;
		m->op = CFG_OP_GT, m->value = (float)v;
		return 0;
	}
	snprintf(why, n, "expected '<axis> <op> <metres>' with axis x, y or z and op > or < "
	    "(e.g. 'z > 0.3'), or a gesture '<limb> <direction> > <m/s>' (e.g. 'right_hand "
	    "forward > 1.5 m/s')");
	if (*s < 'x' || *s > 'z')
		return GP_EPARSE;
	axis = *s++ - 'x';
	s = skip_blanks(s);
	if (*s != '>' && *s != '<')
		return GP_EPARSE;
	op = *s++ == '>' ? CFG_OP_GT : CFG_OP_LT;
	s = skip_blanks(s);
	if (num_parse(s, end, &v, &stop) != NUM_OK || fabs(v) > 10)
		return GP_EPARSE;
	if (*skip_blanks(stop) != '\0')
		return GP_EPARSE;
	m->gesture = 0, m->limb = 0, m->sign = 0;
	m->axis = axis, m->op = op, m->value = (float)v;
	return 0;
}

static int
set_motion_field(struct load_ctx *x, const char *key, int mi, int field, const char *value)
{
	struct cfg_motion *m = &x->c->motion[mi];
	double v;
	int b;

	switch (field) {
	case 0: {
		char why[200];

		if ((b = parse_when(value, m, why, sizeof(why))) != 0)
			return fail(x, b, key, "%s: %s, got '%.60s'", key, why, value);
		return GP_OK;
	}
	case 1:
		if ((b = check_path(x, key, value)) != GP_OK)
			return b;
		snprintf(m->clip, sizeof(m->clip), "%s", value);
		dir_of(x->file, m->clip_base, sizeof(m->clip_base));
		snprintf(m->clip_from, sizeof(m->clip_from), "%s", x->file);
		m->clip_line = x->line;
		m->confined = x->c->confine[0] != '\0';
		return GP_OK;
	case 6:
		if ((b = check_path(x, key, value)) != GP_OK)
			return b;
		snprintf(m->map, sizeof(m->map), "%s", value);
		dir_of(x->file, m->map_base, sizeof(m->map_base));
		snprintf(m->map_from, sizeof(m->map_from), "%s", x->file);
		m->map_line = x->line;
		/* a trace's map file is confined as its clips are, and blamed on its line */
		if (x->c->confine[0] != '\0') {
			m->confined = 1;
			snprintf(m->clip_from, sizeof(m->clip_from), "%s", x->file);
			m->clip_line = x->line;
		}
		return GP_OK;
	case 2:
		if (num_parse_str(value, &v) != NUM_OK)
			return fail(x, GP_EPARSE, key, "%s: expected seconds, got '%.60s'", key,
			    value);
		if (!(v >= 0 && v <= 60))
			return fail(x, GP_ERANGE, key, "%s must be from 0 to 60 s, got '%.60s'",
			    key, value);
		m->cancel = (float)v;
		return GP_OK;
	default:
		if ((b = parse_bool(value)) < 0)
			return fail(x, GP_EPARSE, key, "%s: expected yes or no, got '%.60s'", key,
			    value);
		if (field == 3)
			m->cyclic = b;
		else if (field == 4)
			m->arms = b;
		else if (!b)
			remove_motion(x->c, mi);
		return GP_OK;
	}
}

/* motion.<name>.<field>; returns 1 when key is not of that shape (so it is unknown). */
static int
set_motion(struct load_ctx *x, const char *key, const char *value, int *rc)
{
	const char *name, *dot;
	char nm[CFG_NAME_MAX];
	int field = -1, mi;

	if (strncmp(key, "motion.", 7) != 0 || (dot = strrchr(name = key + 7, '.')) == NULL)
		return 1;
	for (int f = 0; f < NFIELDS; f++)
		if (strcmp(dot + 1, motion_fields[f]) == 0)
			field = f;
	if (field < 0)
		return 1;
	if (!valid_motion_name(name, (size_t)(dot - name))) {
		*rc = fail(x, GP_EPARSE, key, "%s: a motion name is 1 to 31 letters, digits, "
		    "'_' or '-'", key);
		return 0;
	}
	snprintf(nm, sizeof(nm), "%.*s", (int)(dot - name), name);
	mi = find_motion(x->c, nm);
	if (mi < 0 && field == 5 && parse_bool(value) == 0) {
		*rc = GP_OK;  /* removing a row that is not there: already so */
		return 0;
	}
	if (mi < 0 && (mi = new_motion(x, key, nm)) < 0) {
		*rc = mi;
		return 0;
	}
	*rc = set_motion_field(x, key, mi, field, value);
	return 0;
}

static int
apply(struct load_ctx *x, const char *key, const char *value)
{
	int rc;

	for (int i = 0; i < NKEYS; i++)
		if (strcmp(key, keys[i].name) == 0)
			return set_fixed(x, &keys[i], value);
	if (set_motion(x, key, value, &rc) == 0)
		return rc;
	return unknown_key(x, key);
}

int
config_set(struct gp_config *c, const char *key, const char *value, const char *file,
    int line, struct gp_error *err)
{
	struct load_ctx x;

	memset(&x, 0, sizeof(x));
	x.c = c;
	x.file = file != NULL ? file : "";
	x.line = line;
	x.err = err;
	gp_error_clear(err);
	if (key == NULL || value == NULL)
		return fail(&x, GP_EINVAL, "", "config_set: no key or no value");
	if (strlen(key) >= GP_ERR_KEY_MAX)
		return fail(&x, GP_ELIMIT, "", "key too long: '%.60s...'", key);
	return apply(&x, key, value);
}

/* --- reading INI text through inih ----------------------------------------------------- */

static int
is_blank(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

/* A section some key lies in: a dotted prefix of a fixed key, or motion.<name>. */
static int
section_known(const char *name, int depth)
{
	size_t n = strlen(name);

	if (strncmp(name, "motion.", 7) == 0 && valid_motion_name(name + 7, n - 7))
		return 1;
	for (int i = 0; depth == 0 && n > 0 && i < NKEYS; i++)
		if (strncmp(keys[i].name, name, n) == 0 && keys[i].name[n] == '.')
			return 1;
	return 0;
}

static int
is_fixed_prefix(const char *name)
{
	return section_known(name, 0) && !(strncmp(name, "motion.", 7) == 0 &&
	    valid_motion_name(name + 7, strlen(name) - 7));
}

static int
suggest_section(const struct gp_config *c, const char *name, char *out, size_t n)
{
	char cand[GP_ERR_KEY_MAX];
	int best = GP_ERR_KEY_MAX + 1;

	for (int i = 0; i < NKEYS; i++)
		for (const char *d = strchr(keys[i].name, '.'); d != NULL; d = strchr(d + 1, '.')) {
			snprintf(cand, sizeof(cand), "%.*s", (int)(d - keys[i].name), keys[i].name);
			consider(name, cand, &best, out, n);
		}
	for (int m = 0; m < c->nmotions; m++) {
		snprintf(cand, sizeof(cand), "motion.%s", c->motion[m].name);
		consider(name, cand, &best, out, n);
	}
	return best <= 3 && best * 3 <= (int)strlen(name);
}

/* inih would silently take an empty unknown section, and text after ']': both are
 * errors here, as is a name inih would truncate. */
static void
check_section(struct load_ctx *x, const char *p, size_t len)
{
	const char *rb = memchr(p, ']', len), *q;
	char name[SECTION_MAX + 1], s[GP_ERR_KEY_MAX + 8];
	size_t b = 1, e;

	if (rb == NULL)
		return;  /* inih reports the missing ']' */
	for (q = rb + 1; q < p + len && is_blank(*q); q++)
		;
	if (q < p + len && *q != ';' && *q != '#') {
		fail(x, GP_EPARSE, "", "unexpected text after ']'");
		return;
	}
	if ((e = (size_t)(rb - p)) - 1 > SECTION_MAX) {
		fail(x, GP_ELIMIT, "", "section name longer than %d characters", SECTION_MAX);
		return;
	}
	while (b < e && is_blank(p[b]))
		b++;
	while (e > b && is_blank(p[e - 1]))
		e--;
	snprintf(name, sizeof(name), "%.*s", (int)(e - b), p + b);
	if (section_known(name, x->depth))
		return;
	if (strncmp(name, "motion.", 7) == 0 && name[7] != '\0' && !is_fixed_prefix(name))
		fail(x, GP_EPARSE, name, "[%s]: a motion name is 1 to 31 letters, digits, '_' "
		    "or '-'", name);
	else if (x->depth > 0)
		fail(x, GP_EINVAL, name, "'[%s]' does not belong in a motion table (only "
		    "[motion.NAME] sections do)", name);
	else if (suggest_section(x->c, name, s, sizeof(s)))
		fail(x, GP_ENOENT, name, "unknown section '[%s]' (did you mean '[%s]'?)", name, s);
	else
		fail(x, GP_ENOENT, name, "unknown section '[%s]'", name);
}

/* inih's fgets-style reader over the text in memory.  It counts lines (inih does not pass
 * them to the handler), and strips leading blanks, which turns off inih's multi-line
 * continuation: an indented `key = value` is an ordinary key, never a continuation of the
 * previous value.  Lines inih would split or truncate are errors here instead. */
static char *
read_line(char *str, int num, void *stream)
{
	struct load_ctx *x = stream;
	const char *p = x->pos, *nl;
	size_t len;

	if (p >= x->end || num < 3)
		return NULL;
	nl = memchr(p, '\n', (size_t)(x->end - p));
	len = nl != NULL ? (size_t)(nl - p) : (size_t)(x->end - p);
	x->pos = nl != NULL ? nl + 1 : x->end;
	if (x->line++ == 0 && len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0)
		p += 3, len -= 3;  /* a UTF-8 byte order mark */
	while (len > 0 && (*p == ' ' || *p == '\t'))
		p++, len--;
	str[0] = '\n', str[1] = '\0';
	if (x->failed)
		return str;
	if (memchr(p, '\0', len) != NULL)
		fail(x, GP_EPARSE, "", "NUL byte in the line");
	else if (len > (size_t)num - 2)
		fail(x, GP_ELIMIT, "", "line longer than %d characters", num - 2);
	else if (len > 0 && *p == '[')
		check_section(x, p, len);
	if (!x->failed) {
		memcpy(str, p, len);
		str[len] = '\n', str[len + 1] = '\0';
	}
	return str;
}

static struct record *
find_record(const struct load_ctx *x, const char *key, int file)
{
	for (int i = x->recs->n - 1; i >= 0; i--)
		if (strcmp(x->recs->r[i].key, key) == 0 &&
		    (file < 0 || x->recs->r[i].file == file))
			return &x->recs->r[i];
	return NULL;
}

static int
record(struct load_ctx *x, const char *key)
{
	struct record *r;

	struct records *rs = x->recs;

	if (rs == NULL)
		return GP_OK;
	if ((r = find_record(x, key, x->fileno)) != NULL)
		return fail(x, GP_EINVAL, key, "'%s' is set twice (first on line %d)", key,
		    r->line);
	if (rs->n >= RECORD_MAX)
		return fail(x, GP_ELIMIT, key, "more than %d settings", RECORD_MAX);
	if (rs->n == rs->cap) {
		int cap = rs->cap ? 2 * rs->cap : 64;
		void *nw = realloc(rs->r, (size_t)cap * sizeof(*rs->r));

		if (nw == NULL)
			return fail(x, GP_ENOMEM, key, "out of memory");
		rs->r = nw, rs->cap = cap;
	}
	r = &rs->r[rs->n++];
	snprintf(r->key, sizeof(r->key), "%s", key);
	r->line = x->line;
	r->file = x->fileno;
	return GP_OK;
}

static int
is_fixed_key(const char *key)
{
	for (int i = 0; i < NKEYS; i++)
		if (strcmp(key, keys[i].name) == 0)
			return 1;
	return 0;
}

/* inih's callback: [section] + name gives the key section.name; a dotted name before any
 * section is the whole key. */
static int
on_pair(void *user, const char *section, const char *name, const char *value)
{
	struct load_ctx *x = user;
	char key[GP_ERR_KEY_MAX];
	size_t sl;
	int len;

	if (x->failed)
		return 0;
	while (*section == ' ' || *section == '\t')
		section++;
	for (sl = strlen(section); sl > 0 && (section[sl - 1] == ' ' || section[sl - 1] == '\t');)
		sl--;
	if (*name == '\0')
		return !fail(x, GP_EPARSE, "", "missing key name before '='");
	len = sl > 0 ? snprintf(key, sizeof(key), "%.*s.%s", (int)sl, section, name) :
	    snprintf(key, sizeof(key), "%s", name);
	if (len < 0 || (size_t)len >= sizeof(key))
		return !fail(x, GP_ELIMIT, "", "key longer than %d characters",
		    GP_ERR_KEY_MAX - 1);
	if (x->depth > 0 && (strncmp(key, "motion.", 7) != 0 || is_fixed_key(key)))
		return !fail(x, GP_EINVAL, key, "'%s' does not belong in a motion table (only "
		    "[motion.NAME] sections do)", key);
	if (record(x, key) != GP_OK)
		return 0;
	return apply(x, key, value) == GP_OK;
}

static int
parse_text(struct load_ctx *x, const char *text, size_t len)
{
	int rc;

	x->pos = text;
	x->end = text + len;
	x->line = 0;
	rc = ini_parse_stream(read_line, x, on_pair, x);
	/* inih reports its first error line, ours included: a syntax error before our first
	 * failure is the one to show */
	if (rc > 0 && (!x->failed || rc < x->fail_line)) {
		x->line = rc;
		return fail(x, GP_EPARSE, "", "expected '[section]' or 'key = value'");
	}
	if (x->failed)
		return x->err != NULL ? x->err->code : GP_EPARSE;
	if (rc < 0) {
		x->line = 0;
		return fail(x, GP_ENOMEM, "", "out of memory");
	}
	return GP_OK;
}

/* The whole file in memory, NUL-terminated (gp_file_read: only regular files, so a FIFO
 * or a device named by mistake cannot hang or flood the reader). */
static int
read_whole(struct load_ctx *x, const char *path, char **text, size_t *len)
{
	int rc;

	x->line = 0;
	if ((rc = gp_file_read(path, FILE_MAX, text, len, x->err)) != GP_OK) {
		if (x->err != NULL)
			x->err->key[0] = '\0';
		x->failed = 1;
		x->fail_line = 0;
	}
	return rc;
}

/* A motion table named by motion.table, read into the same configuration.  Its rows are
 * checked for completeness here, so an error names the table file. */
static int
load_file(struct load_ctx *parent, const char *path)
{
	struct load_ctx x = *parent;
	struct records own = { NULL, 0, 0 };
	int rc;
	char *text;
	size_t len;

	x.file = path;
	x.depth = parent->depth + 1;
	x.fileno = 1;
	x.files[1] = path;
	if (x.recs == NULL)
		x.recs = &own;
	if ((rc = read_whole(&x, path, &text, &len)) == GP_OK) {
		rc = parse_text(&x, text, len);
		free(text);
	} else if (parent->line > 0 && x.err != NULL) {
		/* the table cannot be read at all: that is the fault of the line naming it */
		char why[GP_ERR_MSG_MAX];

		snprintf(why, sizeof(why), "%s", x.err->msg);
		x.file = parent->file;
		x.line = parent->line;
		x.depth = parent->depth;  /* a line of the file naming the table: as it is */
		rc = fail(&x, rc == GP_ENOMEM ? rc : GP_ENOENT, "motion.table", "motion.table: "
		    "%.200s: %.100s", path, why);
	}
	if (rc == GP_OK && (rc = check_motions(x.c, 0, x.err)) != GP_OK) {
		blame(&x);
		/* its rows' names are the table's content: not quoted when a trace named it */
		if (x.c->confine[0] != '\0' && x.err != NULL && rc != GP_ENOMEM)
			snprintf(x.err->msg, sizeof(x.err->msg), "a motion table row that cannot "
			    "work (each [motion.NAME] section needs a clip and a when that can "
			    "hold; see glovepup.conf(5))");
	}
	free(own.r);
	if (rc != GP_OK)
		parent->failed = 1, parent->fail_line = parent->line;
	return rc;
}

/* The other key of a cross-key check, for blaming the line that was set in this file. */
static void
partner(const char *key, char *out, size_t n)
{
	static const char *const pairs[][2] = {
		{ "fingers.bend_on", "fingers.bend_off" },
		{ "waist.engage_speed", "waist.release_still_speed" },
		{ "waist.engage_angle", "waist.release_angle" },
	};
	size_t l = strlen(key);

	snprintf(out, n, "%s", key);
	for (size_t i = 0; i < sizeof(pairs) / sizeof(pairs[0]); i++)
		for (int j = 0; j < 2; j++)
			if (strcmp(key, pairs[i][j]) == 0)
				snprintf(out, n, "%s", pairs[i][!j]);
	if (l > 4 && strcmp(key + l - 4, ".min") == 0)
		snprintf(out, n, "%.*s.max", (int)(l - 4), key);
	else if (l > 4 && strcmp(key + l - 4, ".max") == 0)
		snprintf(out, n, "%.*s.min", (int)(l - 4), key);
}

static int
last_of(const char *key, int n, const char *(*key_at)(const void *, int), const void *ctx)
{
	for (int i = n - 1; i >= 0; i--)
		if (strcmp(key_at(ctx, i), key) == 0)
			return i;
	return -1;
}

int
config_blame(const char *errkey, int n, const char *(*key_at)(const void *ctx, int i),
    const void *ctx)
{
	char other[GP_ERR_KEY_MAX];
	const char *dot;
	size_t l;
	int i;

	if (errkey == NULL || errkey[0] == '\0')
		return -1;
	partner(errkey, other, sizeof(other));
	if ((i = last_of(errkey, n, key_at, ctx)) < 0)
		i = last_of(other, n, key_at, ctx);
	/* a threshold outside the waist box: the box may be what changed */
	l = strlen(errkey);
	if (i < 0 && l > 5 && strcmp(errkey + l - 5, ".when") == 0 &&
	    (i = last_of("range.waist.max", n, key_at, ctx)) < 0)
		i = last_of("range.waist.min", n, key_at, ctx);
	dot = strrchr(errkey, '.');
	for (int j = 0; i < 0 && dot != NULL && strncmp(errkey, "motion.", 7) == 0 && j < n;
	    j++)
		if (strncmp(key_at(ctx, j), errkey, (size_t)(dot - errkey + 1)) == 0)
			i = j;
	return i;
}

static const char *
record_key(const void *ctx, int i)
{
	return ((const struct records *)ctx)->r[i].key;
}

/* Give a validation error (which names a key) the file and line that set that key, its
 * partner, or another field of the same motion row. */
static void
blame(const struct load_ctx *x)
{
	struct gp_error *e = x->err;
	const struct record *r = NULL;
	int i;

	if (e == NULL)
		return;
	if (x->recs != NULL && (i = config_blame(e->key, x->recs->n, record_key, x->recs)) >= 0)
		r = &x->recs->r[i];
	snprintf(e->file, sizeof(e->file), "%s", r != NULL ? x->files[r->file] : x->file);
	e->line = r != NULL ? r->line : 0;
	e->col = 0;
}

void
config_confine(struct gp_config *c, const char *file)
{
	dir_of(file, c->confine, sizeof(c->confine));
}

/* Parse text as the file `name` into a copy of *c, which replaces *c only on success. */
static int
load_text(struct gp_config *c, const char *text, size_t len, const char *name,
    struct gp_error *err)
{
	struct gp_config *tmp = malloc(sizeof(*tmp));
	struct records recs = { NULL, 0, 0 };
	struct load_ctx x;
	int rc;

	memset(&x, 0, sizeof(x));
	x.file = x.files[0] = x.files[1] = name;
	x.err = err;
	if (tmp == NULL)
		return fail(&x, GP_ENOMEM, "", "out of memory");
	*tmp = *c;
	x.c = tmp, x.recs = &recs;
	rc = parse_text(&x, text, len);
	if (rc == GP_OK && (rc = config_validate(tmp, err)) != GP_OK)
		blame(&x);
	if (rc == GP_OK) {
		snprintf(tmp->source, sizeof(tmp->source), "%s", name);
		*c = *tmp;
	}
	free(tmp);
	free(recs.r);
	return rc;
}

int
config_parse_string(struct gp_config *c, const char *text, const char *name,
    struct gp_error *err)
{
	gp_error_clear(err);
	return load_text(c, text, strlen(text), name != NULL ? name : "", err);
}

int
config_load(struct gp_config *c, const char *path, struct gp_error *err)
{
	struct load_ctx x;
	char *text;
	size_t len;
	int rc;

	gp_error_clear(err);
	memset(&x, 0, sizeof(x));
	x.file = path;
	x.err = err;
	if ((rc = read_whole(&x, path, &text, &len)) != GP_OK)
		return rc;
	rc = load_text(c, text, len, path, err);
	free(text);
	return rc;
}

/* --- validation ---------------------------------------------------------------------- */

static int
vfail(struct gp_error *err, int code, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int
vfail(struct gp_error *err, int code, const char *key, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	gp_error_set(err, code, "", 0, 0, "%s", msg);
	if (err != NULL)
		snprintf(err->key, sizeof(err->key), "%s", key);
	return code;
}

/* min < max on every axis, or the normalisation 2 (p - min) / (max - min) - 1 divides by
 * zero (or flips).  A workspace also needs 1 cm per axis: a smaller one would turn sensor
 * noise into full-range jumps. */
static int
check_box(const struct cfg_box *b, const char *name, float least, struct gp_error *err)
{
	char key[64];

	for (int i = 0; i < 3; i++) {
		if (b->min[i] < b->max[i] && b->max[i] - b->min[i] >= least)
			continue;
		snprintf(key, sizeof(key), "%s.max", name);
		if (!(b->min[i] < b->max[i]))
			return vfail(err, GP_ERANGE, key, "%s is degenerate: min %c = %g is not "
			    "below max %c = %g (every axis needs min < max)", name, 'x' + i,
			    (double)b->min[i], 'x' + i, (double)b->max[i]);
		return vfail(err, GP_ERANGE, key, "%s is only %g m wide on %c (a workspace "
		    "needs at least %g m)", name, (double)(b->max[i] - b->min[i]), 'x' + i,
		    (double)least);
	}
	return GP_OK;
}

static int
check_boxes(const struct gp_config *c, struct gp_error *err)
{
	static const char *const names[] = { "workspace.left", "workspace.right",
		"range.left_hand", "range.right_hand", "range.left_foot", "range.right_foot",
		"range.waist" };
	const struct cfg_box *boxes[] = { &c->workspace[0], &c->workspace[1],
		&c->range_hand[0], &c->range_hand[1], &c->range_foot[0], &c->range_foot[1],
		&c->range_waist };
	int rc;

	for (int i = 0; i < 7; i++)
		if ((rc = check_box(boxes[i], names[i], i < 2 ? 0.01f : 0.0f, err)) != GP_OK)
			return rc;
	return GP_OK;
}

static int
check_fingers(const struct gp_config *c, struct gp_error *err)
{
	static const char *const finger[] = { "thumb", "index", "middle", "ring", "pinky" };

	if (!(c->bend_off < c->bend_on))
		return vfail(err, GP_ERANGE, "fingers.bend_off", "fingers.bend_off (%g) must be "
		    "below fingers.bend_on (%g): the gap is the hysteresis",
		    (double)c->bend_off, (double)c->bend_on);
	for (int g = 0; g < 2; g++)
		for (int f = 0; f < 5; f++)
			if (!(c->finger_min[g][f] < c->finger_max[g][f]))
				return vfail(err, GP_ERANGE, g ? "fingers.right.max" :
				    "fingers.left.max", "fingers.%s: the %s's min (%g) must be "
				    "below its max (%g)", g ? "right" : "left", finger[f],
				    (double)c->finger_min[g][f], (double)c->finger_max[g][f]);
	return GP_OK;
}

/* Engage and release need a gap between them, or waist control would flicker on and off
 * for hands moving at the threshold. */
static int
check_waist(const struct gp_config *c, struct gp_error *err)
{
	if (!(c->release_still_speed < c->engage_speed))
		return vfail(err, GP_ERANGE, "waist.release_still_speed",
		    "waist.release_still_speed (%g m/s) must be below waist.engage_speed "
		    "(%g m/s)", (double)c->release_still_speed, (double)c->engage_speed);
	if (!(c->release_angle >= c->engage_angle))
		return vfail(err, GP_ERANGE, "waist.release_angle", "waist.release_angle "
		    "(%g degrees) must not be below waist.engage_angle (%g degrees)",
		    (double)c->release_angle / DEG, (double)c->engage_angle / DEG);
	return GP_OK;
}

/* Two key postures at (nearly) one waist position would share their weight wherever the
 * waist point is: neither could ever be reached on its own.  1 cm apart at least. */
static int
check_postures(const struct gp_config *c, struct gp_error *err)
{
	static const char *const names[CFG_POSTURES] = { "neutral", "bend_front", "bend_back",
		"tilt_right", "tilt_left" };
	float q[CFG_POSTURES][3];
	char key[GP_ERR_KEY_MAX];

	for (int k = 0; k < CFG_POSTURES; k++)
		config_posture_at(c, k, q[k]);
	for (int j = 1; j < CFG_POSTURES; j++)
		for (int i = 0; i < j; i++) {
			double d2 = 0;

			for (int a = 0; a < 3; a++)
				d2 += ((double)q[j][a] - q[i][a]) * ((double)q[j][a] - q[i][a]);
			if (d2 >= 0.01 * 0.01)
				continue;
			/* blame the one the file set */
			snprintf(key, sizeof(key), "posture.%s.at",
			    names[(c->posture_set >> j & 1u) ? j : i]);
			return vfail(err, GP_ERANGE, key, "posture.%s.at and posture.%s.at are "
			    "less than 0.01 m apart: each key posture needs its own waist position",
			    names[i], names[j]);
		}
	return GP_OK;
}

/* Every row needs a condition and a clip; with thresholds, its condition must be able to
 * hold: the waist point never leaves the waist box (the hands are clamped to their
 * workspaces), so a threshold beyond the box could never trigger. */
static int
check_motions(const struct gp_config *c, int thresholds, struct gp_error *err)
{
	char key[GP_ERR_KEY_MAX];

	for (int i = 0; i < c->nmotions; i++) {
		const struct cfg_motion *m = &c->motion[i];
		int a = m->axis;

		snprintf(key, sizeof(key), "motion.%s.%s", m->name, a < 0 ? "when" : "clip");
		if (a < 0 || m->clip[0] == '\0')
			return vfail(err, GP_EINVAL, key, "motion '%s' has no %s (set %s)",
			    m->name, a < 0 ? "condition" : "clip", key);
		if (m->gesture && m->cyclic) {
			snprintf(key, sizeof(key), "motion.%s.cyclic", m->name);
			return vfail(err, GP_EINVAL, key, "%s: a gesture row plays once per "
			    "gesture; only a waist condition can hold a clip repeating", key);
		}
		if (m->gesture)
			continue;  /* a speed: no box bounds it */
		if (!thresholds || (m->op == CFG_OP_GT ? m->value < c->range_waist.max[a] :
		    m->value > c->range_waist.min[a]))
			continue;
		snprintf(key, sizeof(key), "motion.%s.when", m->name);
		return vfail(err, GP_ERANGE, key, "%s: waist %c %s %g can never hold: "
		    "range.waist spans %g to %g on %c", key, 'x' + a, m->op == CFG_OP_GT ?
		    ">" : "<", (double)m->value, (double)c->range_waist.min[a],
		    (double)c->range_waist.max[a], 'x' + a);
	}
	return GP_OK;
}

int
config_validate(const struct gp_config *c, struct gp_error *err)
{
	int rc;

	gp_error_clear(err);
	if ((rc = check_boxes(c, err)) != GP_OK || (rc = check_fingers(c, err)) != GP_OK ||
	    (rc = check_waist(c, err)) != GP_OK || (rc = check_postures(c, err)) != GP_OK ||
	    (rc = check_motions(c, 1, err)) != GP_OK)
		return rc;
	return GP_OK;
}

/* --- search order, paths ------------------------------------------------------------- */

/* $XDG_CONFIG_HOME/glovepup/glovepup.conf, or ~/.config/... when XDG_CONFIG_HOME is unset
 * or empty; a relative XDG_CONFIG_HOME is ignored, as the XDG spec asks. */
static int
xdg_path(char *buf, size_t n)
{
	const char *xdg = gp_env_path("XDG_CONFIG_HOME"), *home = gp_env_path("HOME");
	struct gp_invoker iv;
	struct stat st;
	int len;

	/* under sudo, the user's file (invoker.h): HOME is root's after Debian's env_reset,
	 * so the home is the passwd entry's, and XDG_CONFIG_HOME counts only when it is a
	 * directory the user owns */
	if (gp_invoker(&iv)) {
		home = iv.home;
		if (xdg != NULL && (xdg[0] != '/' || stat(xdg, &st) != 0 ||
		    !S_ISDIR(st.st_mode) || st.st_uid != iv.uid))
			xdg = NULL;
	}

	if (xdg != NULL && xdg[0] == '/')
		len = snprintf(buf, n, "%s/glovepup/glovepup.conf", xdg);
	else if (home != NULL && home[0] != '\0')
		len = snprintf(buf, n, "%s/.config/glovepup/glovepup.conf", home);
	else
		return GP_ENOENT;
	return len >= 0 && (size_t)len < n ? GP_OK : GP_ELIMIT;
}

int
config_save_path(const char *explicit_path, char *buf, size_t n)
{
	int len;

	if (n > 0)
		buf[0] = '\0';
	if (explicit_path != NULL) {
		len = snprintf(buf, n, "%s", explicit_path);
		return len >= 0 && (size_t)len < n ? GP_OK : GP_ELIMIT;
	}
	return xdg_path(buf, n);
}

int
config_find(const char *explicit_path, char *buf, size_t n)
{
	int rc = config_save_path(explicit_path, buf, n);

	if (explicit_path != NULL) {
		if (rc != GP_OK)
			return rc;
		/* errno stays access()'s for config_resolve's message */
		return access(buf, R_OK) == 0 ? GP_OK : errno == ENOENT ? GP_ENOENT : GP_EINPUT;
	}
	if (rc != GP_OK || access(buf, F_OK) != 0)
		buf[0] = '\0';
	return rc == GP_ELIMIT ? GP_ELIMIT : GP_OK;
}

/* Under sudo, the user's file is read as the user (invoker.h), so a link they planted
 * reaches only what they could read themselves. */
static int
load_as_owner(struct gp_config *c, const char *path, struct gp_error *err)
{
	struct gp_invoker iv;
	struct gp_creds creds = { 0 };
	int rc;

	if (gp_invoker_owns(path, &iv) && gp_as_user(&iv, &creds) != 0)
		return gp_error_set(err, GP_EIO, path, 0, 0, "cannot act as the user sudo runs "
		    "for (uid %u): %s", (unsigned)iv.uid, strerror(errno));
	rc = config_load(c, path, err);
	gp_as_root(&creds);
	return rc;
}

int
config_resolve(struct gp_config *c, const char *explicit_path, char *path, size_t n,
    struct gp_error *err)
{
	int rc;

	gp_error_clear(err);
	config_defaults(c);
	rc = config_find(explicit_path, path, n);
	if (rc != GP_OK) {
		int e = errno;

		if (n > 0)
			path[0] = '\0';
		/* an unreadable file is bad input like a missing one, with the reason */
		return gp_error_set(err, rc, explicit_path != NULL ? explicit_path : "", 0, 0,
		    "%s", rc == GP_ENOENT ? "no such configuration file" : rc == GP_ELIMIT ?
		    "the configuration file's name is too long" : strerror(e));
	}
	if (path[0] == '\0')
		return GP_OK;
	return load_as_owner(c, path, err);
}

/* A motion row's file (its clip, or its map) as a path to open. */
static int
motion_path(const struct gp_config *c, int motion, int map, const char *datadir, char *buf,
    size_t n)
{
	const struct cfg_motion *m;
	const char *base, *rel;

	if (motion < 0 || motion >= c->nmotions)
		return GP_EINVAL;
	m = &c->motion[motion];
	base = map ? m->map_base : m->clip_base;
	rel = map ? m->map : m->clip;
	if (map && rel[0] == '\0') {
		if (n > 0)
			buf[0] = '\0';
		return GP_OK;
	}
	return gp_join_path(base[0] != '\0' ? base : datadir, rel, buf, n);
}

int
config_map_path(const struct gp_config *c, int motion, const char *datadir, char *buf,
    size_t n)
{
	return motion_path(c, motion, 1, datadir, buf, n);
}

int
config_clip_path(const struct gp_config *c, int motion, const char *datadir, char *buf,
    size_t n)
{
	return motion_path(c, motion, 0, datadir, buf, n);
}

/* --- writing the effective configuration ----------------------------------------------- */

struct out { char *buf; size_t n, len; };

static void
out_str_n(struct out *o, const char *s, size_t l)
{
	if (o->len + 1 < o->n) {
		size_t room = o->n - o->len - 1;

		memcpy(o->buf + o->len, s, l < room ? l : room);
		o->buf[o->len + (l < room ? l : room)] = '\0';
	}
	o->len += l;
}

static void
out_str(struct out *o, const char *s)
{
	out_str_n(o, s, strlen(s));
}

/* Numbers through numfmt, '.' whatever the locale (printf's %g follows LC_NUMERIC, and
 * the file must read back anywhere): the shortest text that reads back as the same
 * float (or double), so a saved or printed configuration loses nothing; degrees with at
 * most 4 decimals, since they come back from radians in float. */
static void
out_num(struct out *o, double v, int as_float)
{
	char s[NUMFMT_MAX + 1];

	s[numfmt_shortest(s, v, as_float)] = '\0';
	out_str(o, s);
}

static void
out_degrees(struct out *o, double rad)
{
	char s[NUMFMT_MAX + 1];

	s[numfmt_fixed(s, rad / DEG, 4)] = '\0';
	out_str(o, s);
}

static void
out_value(struct out *o, const struct gp_config *c, const struct keydef *k)
{
	const void *p = (const char *)c + k->off;
	int n = k->kind == K_VEC3 || k->kind == K_POSTURE ? 3 : k->kind == K_VEC5 ? 5 : 1;
	float at[3];

	if (k->kind == K_ENUM) {
		out_str(o, k->names[*(const int *)p]);
		return;
	}
	if (k->kind == K_STRING) {
		out_str(o, *(const char *)p != '\0' ? (const char *)p : "\"\"");
		return;
	}
	if (k->kind == K_DOUBLE) {
		out_num(o, *(const double *)p, 0);
		return;
	}
	if (k->kind == K_POSTURE) {
		config_posture_at(c, (int)((k->off - OFF(posture_at)) / sizeof(at)), at);
		p = at;
	}
	for (int i = 0; i < n; i++) {
		double v = ((const float *)p)[i];

		if (i > 0)
			out_str(o, " ");
		if (k->kind == K_ANGLE)
			out_degrees(o, v);
		else
			out_num(o, v, 1);
	}
}

/* The section part of key i ("waist" of "waist.leg_reach"), as a length. */
static int
section_len(int i)
{
	return (int)(strrchr(keys[i].name, '.') - keys[i].name);
}

/* Sections in the order the key table first names them, one header each with all of its
 * keys, even where the table names a section again later ([fingers]). */
static void
out_fixed(struct out *o, const struct gp_config *c)
{
	int first = 1;

	for (int i = 0; i < NKEYS; i++) {
		int len = section_len(i), seen = 0;

		for (int k = 0; k < i && !seen; k++)
			seen = section_len(k) == len && strncmp(keys[k].name, keys[i].name,
			    (size_t)len) == 0;
		if (seen)
			continue;
		out_str(o, first ? "[" : "\n[");
		first = 0;
		out_str_n(o, keys[i].name, (size_t)len);
		out_str(o, "]\n");
		for (int k = i; k < NKEYS; k++) {
			if (keys[k].kind == K_PATH || section_len(k) != len ||
			    strncmp(keys[k].name, keys[i].name, (size_t)len) != 0)
				continue;
			out_str(o, keys[k].name + len + 1);
			out_str(o, " = ");
			out_value(o, c, &keys[k]);
			out_str(o, "\n");
		}
	}
}

static void
out_motion(struct out *o, const struct cfg_motion *m)
{
	char axis[2] = { (char)('x' + (m->axis >= 0 ? m->axis : 0)), '\0' };

	out_str(o, "\n[motion.");
	out_str(o, m->name);
	out_str(o, "]\nwhen = ");
	if (m->gesture) {
		out_str(o, config_limb_name(m->limb));
		out_str(o, " ");
		out_str(o, config_direction_name(m->axis, m->sign));
		out_str(o, " > ");
		out_num(o, m->value, 1);
		out_str(o, " m/s");
	} else {
		out_str(o, axis);
		out_str(o, m->op == CFG_OP_GT ? " > " : " < ");
		out_num(o, m->value, 1);
	}
	out_str(o, "\nclip = ");
	out_str(o, m->clip);
	out_str(o, "\ncancel = ");
	out_num(o, m->cancel, 1);
	if (m->map[0] != '\0') {
		out_str(o, "\nmap = ");
		out_str(o, m->map);
	}
	out_str(o, m->cyclic ? "\ncyclic = yes" : "\ncyclic = no");
	out_str(o, m->arms ? "\narms = yes\n" : "\narms = no\n");
}

/* A comment line naming a file, shortened from the left to stay within inih's line
 * limit (the output must read back). */
static void
out_comment(struct out *o, const char *what, const char *path)
{
	size_t room = PATH_VALUE_MAX - strlen(what), l = strlen(path);

	out_str(o, what);
	if (l > room) {
		out_str(o, "...");
		path += l - (room - 3);
	}
	out_str(o, path);
	out_str(o, "\n");
}

int
config_format(const struct gp_config *c, char *buf, size_t n)
{
	struct out o = { buf, n, 0 };

	if (n > 0)
		buf[0] = '\0';
	out_comment(&o, "# glovepup.conf(5): the effective configuration, from ", c->source);
	if (c->motion_table[0] != '\0')
		out_comment(&o, "# the motion table was read from ", c->motion_table);
	out_str(&o, "# clips are as written: relative to the file that named them, or for\n"
	    "# built-in rows to the data directory\n\n");
	out_fixed(&o, c);
	for (int i = 0; i < c->nmotions; i++)
		out_motion(&o, &c->motion[i]);
	for (int i = 0; builtin_names[i] != NULL; i++)
		if (find_motion(c, builtin_names[i]) < 0) {
			out_str(&o, "\n[motion.");
			out_str(&o, builtin_names[i]);
			out_str(&o, "]\nenabled = no\n");
		}
	return o.len > (size_t)INT_MAX ? INT_MAX : (int)o.len;
}
