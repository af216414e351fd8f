/* SPDX-License-Identifier: MIT */
/* ctl.h - the control core: one deterministic step
 *   (model, previous state, latest sample of each glove, dt) -> (new state, pose, view)
 * implementing docs/design.md §2-4.  The TUI, headless replay, export and every test run
 * this same step; every consumer reads the same ctl_pose and ctl_view.  Allocates nothing. */
#ifndef GP_CTL_H
#define GP_CTL_H

#include "core/format/config.h"
#include "core/base/err.h"
#include "core/step/glove.h"
#include "core/model/skel.h"

#define CTL_MAX_NODES 64 /* the character's joints and End Sites */

enum ctl_family { CTL_POSITION, CTL_WAIST, CTL_MOTION };
enum ctl_hand { HAND_NONE, HAND_LEG, HAND_ARM, HAND_SYNC };
enum ctl_playback { PLAY_NONE, PLAY_FORWARD, PLAY_BACKWARD };
enum ctl_limb { LIMB_LEFT_ARM, LIMB_RIGHT_ARM, LIMB_LEFT_LEG, LIMB_RIGHT_LEG, LIMB_COUNT };

/* Printed names (docs/trace-format.md §3): "position" "waist" "motion"; "none" "leg" "arm" "sync";
 * "none" "forward" "backward". */
const char *ctl_family_name(int family);
const char *ctl_hand_name(int hand);
const char *ctl_playback_name(int playback);

/* The pose of the character: local and world transforms of every node (control frame,
 * metres), skeleton order. */
struct ctl_pose {
	int n;
	versor lrot[CTL_MAX_NODES];
	vec3 lpos[CTL_MAX_NODES];
	versor wrot[CTL_MAX_NODES];
	vec3 wpos[CTL_MAX_NODES];
};

/* What the control core decided this frame and why: what headless output prints and the
 * TUI draws.  Strings point into the model and live as long as it. */
struct ctl_view {
	double t;                 /* seconds since ctl_init */
	int family;               /* enum ctl_family */
	int hand[2];              /* enum ctl_hand, per glove (0 L, 1 R) */
	int active_leg;           /* -1 none, 0 L, 1 R */
	int motion;               /* index into cfg.motion, -1 none */
	const char *motion_name;  /* "none" or the table's name */
	int playback;             /* enum ctl_playback */
	double motion_time;       /* seconds into the clip */
	double motion_length;     /* seconds: the clip's length, 0 with no clip */
	double cancel_left;       /* seconds left in the cancellation window, 0 when closed */
	int commit;               /* motion.cancel_mode = commit: the window ends at the clip's
	                           * commit point, and a cyclic clip stops at a foot plant */
	int stopping;             /* a cyclic clip is playing on to the foot plant it ends at */
	float heading;            /* radians: the character's facing, about +y from +z toward
	                           * +x, in (-pi, pi]; during a clip, where the clip goes */
	float turn;               /* radians/s the steering turns the walk this frame (+ right) */
	vec3 waist;               /* waist control point in the body frame (control-frame axes
	                           * turned with the heading, origin on the floor under the
	                           * pelvis): what the motion table tests; (0, 0.7, 0) at rest */
	vec3 waist_world;         /* the same point in world (control frame) coordinates */
	vec3 root;                /* Hips world position */
	int cycle;                /* completed cycles of a cyclic clip */
	float release_progress;   /* 0..1 of waist.release_hold while a release condition holds */
	float waist_amount;       /* 0..1 influence of the waist posture (eases in and out) */
	/* per glove diagnostics */
	int present[2];           /* a sample has been seen */
	int tracked[2];           /* the latest sample is tracked */
	float norm[2][3];         /* workspace-normalised position, [-1, 1] */
	int clamped[2];           /* bit per axis: the raw position lay outside the workspace */
	float bend[2][5];         /* calibrated bends 0..1 */
	int bent[2][5];           /* the hysteresis state of each finger */
	float speed[2];           /* hand speed, m/s */
	float hands_angle;        /* radians between the two hand velocities */
	float engage_progress;    /* 0..1 of waist.engage_time while the hands move together */
	/* per limb */
	vec3 target[LIMB_COUNT];  /* IK targets, world */
	int reached[LIMB_COUNT];
	int driven[LIMB_COUNT];   /* the limb followed a hand this frame */
	/* what ctl_view_why finds the reasons from, beyond the fields above */
	struct ctl_why {
		const struct gp_config *cfg; /* the model's; NULL: no reasons */
		int ended;                /* a clip ended less than 1 s ago: 1 done, 2 cancelled */
		int last_motion;          /* that clip's row */
		int fading;               /* the waist posture easing back to neutral */
		int engaging;             /* the hands have been moving together a while */
		int release_why;          /* waist control releasing: 1 hands apart, 2 one hand */
		int together;             /* the hands move together */
		int leg_hand;             /* the hand whose leg may follow, -1 none */
		float gesture_speed;      /* the speed of the gesture that started the clip */
	} why;
};

/* Why the modes are what they are, for a person.  A line of reasons is its name (the
 * control family, or for a hand line the hand's mode) and a few clauses, each a code and
 * the values its text shows; every code has a long text and a short one (the same words
 * cut down, the same values in the same order), in one table in ctl_view.c.
 *   "waist: hands moving together, 12 deg, 0.31 m/s"   long (with the line's name)
 *   "hands moving together, 12 deg, 0.31 m/s"          bare (long without the name)
 *   "together 12 deg, 0.31 m/s"                        short */
enum ctl_why_code {
	CTL_WHY_NONE,
	/* position: */
	CTL_WHY_GLOVE_LOST_OFF,   /* "@ glove lost, waist control off" (@ left or right) */
	CTL_WHY_GLOVE_ABSENT_OFF, /* "@ glove absent, waist control off" */
	CTL_WHY_DONE,             /* "@ done": a clip (@) ended less than 1 s ago */
	CTL_WHY_CANCELLED,        /* "@ cancelled, back where it started" */
	CTL_WHY_FADING,           /* "waist released, easing to neutral" */
	CTL_WHY_ENGAGING,         /* "hands moving together, DEG deg, M/S m/s, engaging" */
	CTL_WHY_NOT_TOGETHER,     /* "hands not moving together, L and R m/s, DEG deg" */
	/* waist: */
	CTL_WHY_RELEASE_APART,    /* "hands apart, DEG deg, releasing" */
	CTL_WHY_RELEASE_ALONE,    /* "one hand moving alone, releasing" */
	CTL_WHY_TOGETHER,         /* "hands moving together, DEG deg, M/S m/s" */
	CTL_WHY_ENGAGED,          /* "engaged, waist X Y Z" */
	/* motion: */
	CTL_WHY_BACKWARD,         /* "@ cancelled, waist back within R m, playing backward" */
	CTL_WHY_GESTURE,          /* "@, LIMB DIRECTION M/S > LIMIT m/s" */
	CTL_WHY_WAIST_TEST,       /* "@, waist AXIS VALUE[ not] >|< LIMIT" */
	CTL_WHY_CYCLE,            /* ", cycle N" */
	CTL_WHY_CANCELLABLE,      /* ", cancellable S s" */
	/* a hand: */
	CTL_WHY_HAND_ABSENT,      /* "glove absent" */
	CTL_WHY_HAND_LOST,        /* "glove lost, its limbs hold their last target" */
	CTL_WHY_WAIST_DRIVES,     /* "waist control drives the body" */
	CTL_WHY_CLIP_PLAYS,       /* "@ plays, index bent drives the arm" */
	CTL_WHY_CLIP_DRIVES_ARMS, /* "@ drives the body (bend index for the arm)" */
	CTL_WHY_CLIP_DRIVES,      /* "@ drives the body" */
	CTL_WHY_SYNC,             /* "thumb bent B" */
	CTL_WHY_ARM,              /* "index bent B" */
	CTL_WHY_LEG,              /* "index B and thumb B straight" */
	CTL_WHY_TOGGLE,           /* " (toggle)": fingers.switch = toggle */
	CTL_WHY_LEG_FOLLOWS,      /* ", @ leg follows" (@ L or R) */
	CTL_WHY_LEG_WAITS,        /* ", planted: @ leg waits for the other hand to rest" */
	CTL_WHY_COUNT
};

#define CTL_CLAUSES 3      /* clauses in a line at most */
#define CTL_WHY_NAMES 4    /* names in a clause at most */
#define CTL_WHY_NUMBERS 3  /* numbers in a clause at most */

struct ctl_clause {
	int code;                           /* enum ctl_why_code */
	const char *s[CTL_WHY_NAMES];       /* the names its text shows, in order */
	float v[CTL_WHY_NUMBERS];           /* the numbers, in order */
	unsigned long u;                    /* a count (CTL_WHY_CYCLE) */
};

struct ctl_reason {
	const char *name;  /* the line's name; NULL: no reasons (a view never filled) */
	int n;             /* clauses */
	struct ctl_clause c[CTL_CLAUSES];
};

enum ctl_text { CTL_TEXT_LONG, CTL_TEXT_BARE, CTL_TEXT_SHORT };

/* Line `which` (0 control family, 1 left hand, 2 right hand) of the view's reasons, found
 * only when asked (no cost to a step).  The names point into the view's configuration. */
void ctl_view_why(const struct ctl_view *v, int which, struct ctl_reason *r);
/* The text of r in form (enum ctl_text) into buf of n bytes, cut to fit; returns its
 * length.  A reason with no name gives "". */
size_t ctl_reason_text(const struct ctl_reason *r, int form, char *buf, size_t n);
/* The template of one code in form (enum ctl_text; bare is long): '@' a name, '#' and a
 * digit a number with that many decimals, '%' the count.  "" for an unknown code. */
const char *ctl_why_text(int code, int form);

/* Everything loaded once and read-only while stepping: configuration, character, key
 * postures and clips.  Opaque; allocated at load, never per frame. */
struct ctl_model;
/* The state carried from step to step.  Opaque; allocated once per run. */
struct ctl_state;

/* Load the character, key postures and every clip of cfg's motion table from their files.
 * Relative clip paths resolve against datadir (see paths.h; NULL: gp_datadir's, found
 * when first needed).  Rows naming one file (by device and inode, after a safe open)
 * with the same cyclic flag and map share one load, and the loads together may read at
 * most cfg->max_clip_bytes.  Returns 0 or a gp_code with *err naming the file. */
int ctl_model_load(struct ctl_model **out, const struct gp_config *cfg, const char *datadir,
    struct gp_error *err);
/* The same with the built-in data bk (bake.h; NULL: none): the character and key
 * postures are bk's, and so is the clip of every row of the built-in table that is as
 * built (its own clip, no map, the same cyclic flag); a row a user set is loaded from
 * its file.  Data of another format are refused (GP_EINVAL). */
struct bake;
int ctl_model_load_baked(struct ctl_model **out, const struct gp_config *cfg,
    const char *datadir, const struct bake *bk, struct gp_error *err);
/* What a program loads: bk, unless $GLOVEPUP_DATADIR names a data directory, whose files
 * then stand for all of it (a user's own character or clips). */
int ctl_model_load_default(struct ctl_model **out, const struct gp_config *cfg,
    const struct bake *bk, struct gp_error *err);
void ctl_model_free(struct ctl_model *m);
const struct skel *ctl_model_skel(const struct ctl_model *m);
const struct gp_config *ctl_model_config(const struct ctl_model *m);
/* A load warning to show once (a retargeted clip that leaves joints undriven, say), or "". */
const char *ctl_model_warning(const struct ctl_model *m);
/* Take a new calibration from cfg into a loaded model: the workspace boxes, the finger
 * ranges and the ranges of motion (the keys `glovepup calibrate` writes); every other key
 * stays as loaded.  Call it between steps, never during one; the state carries on. */
void ctl_model_recalibrate(struct ctl_model *m, const struct gp_config *cfg);

/* A state at rest: position control, neutral pose, t = 0.  NULL when out of memory. */
struct ctl_state *ctl_state_new(const struct ctl_model *m);
void ctl_state_reset(const struct ctl_model *m, struct ctl_state *s);
void ctl_state_free(struct ctl_state *s);

/* Advance by dt seconds (> 0) with the latest sample of each glove; glove[i] is NULL while
 * that glove has never been seen.  Writes the new pose and view.  Deterministic: the same
 * inputs give bit-identical outputs.  Allocates nothing. */
void ctl_step(const struct ctl_model *m, struct ctl_state *s,
    const struct glove_sample *const glove[2], double dt, struct ctl_pose *pose,
    struct ctl_view *view);

/* The view of the state as it stands, without a step: what frame 0 shows (a reset state:
 * position control, the rest waist point, no active leg, the reasons at rest).  pose is
 * the pose on screen (the root is its hips). */
void ctl_view_now(const struct ctl_model *m, const struct ctl_state *s,
    const struct ctl_pose *pose, struct ctl_view *view);

#endif
