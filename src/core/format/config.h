/* SPDX-License-Identifier: MIT */
/* config.h - glovepup's configuration (docs/design.md §6, glovepup.conf(5)): every number of
 * the control model, with the built-in defaults, read from INI files with inih.
 *
 * Keys are `section.key`; in the INI file `[waist]` then `engage_speed = 0.1`, and
 * `[motion.walk]` then `when = z > 0.3`.  Angles are degrees in the file and radians here. */
#ifndef GP_CONFIG_H
#define GP_CONFIG_H

#include <stddef.h>

#include "core/base/err.h"

#define CFG_MAX_MOTIONS 32
#define CFG_NAME_MAX 32
#define CFG_PATH_MAX 512
#define CFG_P5_PATH_MAX 256  /* a USB port path (p5.left.path), NUL included */
#define CFG_POSTURES 5       /* neutral, bend_front, bend_back, tilt_right, tilt_left */

struct cfg_box { float min[3], max[3]; };

enum cfg_switch { CFG_SWITCH_HOLD, CFG_SWITCH_TOGGLE };
enum cfg_wrist { CFG_WRIST_ZERO, CFG_WRIST_FOLLOW };
/* How long a clip stays cancellable: the table's time (the paper), or until the clip's
 * commit point (ctl.c clip_commit). */
enum cfg_cancel { CFG_CANCEL_TIME, CFG_CANCEL_COMMIT };
enum cfg_op { CFG_OP_GT, CFG_OP_LT };
enum cfg_mouse { CFG_MOUSE_OFF, CFG_MOUSE_KEEP };
enum cfg_vmc_mode { CFG_VMC_BONES, CFG_VMC_DIRECT, CFG_VMC_DEVICES };
#define CFG_VMC_SERIAL_MAX 64
#define CFG_PAD_CODE_MAX 32
enum cfg_heads { CFG_HEADS_LOWER_FIRST, CFG_HEADS_UPPER_FIRST };
/* The limb a gesture row watches (the order of enum ctl_limb): the hand that drives it
 * must make the gesture. */
enum cfg_limb { CFG_LIMB_LEFT_HAND, CFG_LIMB_RIGHT_HAND, CFG_LIMB_LEFT_FOOT,
	CFG_LIMB_RIGHT_FOOT, CFG_LIMB_COUNT };

/* One row of the motion table (docs/design.md §4.3, Table 1 by default). */
struct cfg_motion {
	char name[CFG_NAME_MAX];   /* "walk" */
	char clip[CFG_PATH_MAX];   /* BVH file; relative paths resolve against the data dir */
	int axis;                  /* condition: waist[axis] op value; 0 x, 1 y, 2 z */
	int op;                    /* enum cfg_op */
	float value;               /* metres, body frame; m/s for a gesture */
	/* A gesture row ("right_hand forward > 1.5 m/s"): the hand driving `limb` moves
	 * along body axis `axis`, toward `sign` (+1 or -1), faster than `value`; op is
	 * CFG_OP_GT.  0 (a waist row) for every row whose `when` names an axis. */
	int gesture;
	int limb;                  /* gesture: enum cfg_limb */
	int sign;                  /* gesture: +1 or -1 */
	float cancel;              /* seconds of the cancellation window */
	int cyclic;                /* repeats while the condition holds */
	int arms;                  /* a hand with its index bent may drive its arm over the clip */
	char clip_base[CFG_PATH_MAX]; /* directory a relative clip is relative to: the directory
	                            * of the file that set `clip`; "" = the data dir (built-in
	                            * rows).  config_clip_path() joins them. */
	char map[CFG_PATH_MAX];    /* joint map file for retargeting the clip, "" = none */
	char map_base[CFG_PATH_MAX]; /* directory a relative map is relative to, as clip_base */
	char map_from[CFG_PATH_MAX]; /* the file and line that set `map`, so a map that cannot */
	int map_line;              /* be read or is malformed is blamed on that line too */
	char clip_from[CFG_PATH_MAX]; /* the file and line that set `clip` ("", 0: built in), */
	int clip_line;             /* so a clip that cannot be read is blamed on that line */
	int confined;              /* set by a trace's @config: the clip must lie within
	                            * gp_config.confine or the data directory */
};

struct gp_config {
	struct cfg_box workspace[2];   /* per glove (0 left, 1 right), raw user frame */
	/* range boxes, body frame (origin on the floor under the pelvis): a hand's y is the
	 * wrist's height above the floor; a foot's y is the foot's height above its planted
	 * height, 0 = planted (negative targets clamp to the floor); the waist box's centre
	 * is the rest waist point. */
	struct cfg_box range_hand[2];  /* left_hand, right_hand */
	struct cfg_box range_foot[2];  /* left_foot, right_foot */
	struct cfg_box range_waist;
	float bend_on, bend_off;       /* finger hysteresis */
	int finger_switch;             /* enum cfg_switch */
	float finger_min[2][5], finger_max[2][5]; /* per glove raw bend calibration (0..1 -> 0..1) */
	float engage_speed;            /* m/s */
	float engage_angle;            /* radians */
	float engage_time;             /* s */
	float release_time;            /* s: ease back to neutral */
	float release_angle;           /* radians: hands "clearly different" past this */
	float release_still_speed;     /* m/s: a hand slower than this counts as still */
	float release_hold;            /* s: a release condition must hold this long */
	float cancel_radius;           /* m */
	int cancel_mode;               /* enum cfg_cancel */
	float reverse_time;            /* s: a cancelled clip's playback turns from +1 to -1 */
	float clip_lean;               /* 0..1: weight of the waist lean layered over a clip */
	float hold_margin;             /* m: a cyclic clip repeats while its condition holds
	                                * within this of its threshold */
	float gesture_time;            /* s: a gesture's speed must hold this long */
	float turn_rate;               /* radians/s per metre of sideways lean: steering a walk */
	float turn_deadzone;           /* m of sideways lean that does not turn */
	float blend_time;              /* s: clip blend in/out */
	float leg_window;              /* s: displacement window for the one-leg rule */
	float leg_hysteresis;          /* m: the other leg must lead by this much to take over */
	int wrist;                     /* enum cfg_wrist */
	int foot;                      /* enum cfg_wrist: a driven foot follows the glove */
	float ankle_limit[4];          /* radians: dorsiflexion, plantar flexion, inversion,
	                                * eversion, with ik.foot = follow */
	/* the waist posture: q_i of each key posture (body frame, metres, index as
	 * CFG_POSTURES); bit k of posture_set says posture_at[k] was given, otherwise q_k
	 * follows the rest waist point (config_posture_at) */
	float posture_at[CFG_POSTURES][3];
	unsigned posture_set;
	float min_pelvis;              /* fraction of the rest pelvis height: deepest squat */
	float leg_reach;               /* fraction of a leg's length the pelvis may pull to */
	float leg_soften, arm_soften;  /* IK softening ratios, (0, 1] */
	float wrist_flex, wrist_side;  /* radians: the hand's limits against the forearm with
	                                * ik.wrist = follow (flexion/extension, sideways) */
	float elbow_min, knee_min;     /* radians: the least angle at an elbow and a knee */
	float swivel_speed;            /* radians/s: the fastest an elbow or knee swings
	                                * about its limb's line */
	/* how the body stands and moves (ctl_body.c) */
	float knee_flex;               /* radians: knee flexion of the natural stance */
	float follow[3];               /* share of the waist displacement the pelvis takes */
	float heel_lift;               /* radians: the most a heel rises, rolling on the ball */
	float squat_lean;              /* radians: trunk lean forward at the deepest squat */
	float balance;                 /* 0..1: share of the upper body's lean the hips offset */
	float com_margin;              /* m: the centre of mass may stand this far outside the
	                                * feet (approached softly); past it, posture */
	float follow_min;              /* share of the waist displacement the pelvis keeps
	                                * whatever the balance takes back */
	float trunk_max;               /* radians the trunk turns at most to keep balance */
	float weight_shift;            /* m: a foot lifted this high puts the pelvis over the
	                                * support foot */
	float foot_gap;                /* m: closest the ankles come side by side */
	float ease_speed;              /* m/s: a limb eases to a new target no faster */
	float fade_speed;              /* m/s: a clip's entry offset moves the body no faster */
	/* Degrees, not radians like the other angles: the curl is b * degrees * (pi / 180)
	 * in float, computed exactly as before these were keys. */
	float finger_curl_deg, thumb_curl_deg;
	double still_time;             /* s: no new sample for this long = a still hand */
	double max_clip_bytes;         /* bytes the clip loads of a model read together
	                                * (a shared load once; built-in clips count 0) */
	float velocity_window;         /* s: the longest span a hand velocity is fitted over */
	float velocity_noise;          /* m/s: tremor allowed in a hand velocity (ctl_modes.h) */
	/* the P5 driver */
	char p5_path[2][CFG_P5_PATH_MAX]; /* USB port path per side, "" = learn by button */
	int p5_mouse_mode;             /* enum cfg_mouse */
	float p5_rescan;               /* s between enumerations while a glove is missing */
	float p5_outlier;              /* relative LED distance tolerance */
	int p5_head_order;             /* enum cfg_heads */
	/* the VMC source (src/input/vmc_source.h) */
	int vmc_mode;                  /* enum cfg_vmc_mode */
	float vmc_timeout;             /* s: a sender silent this long loses its hands */
	float vmc_offset[2][3];        /* m: added to each hand's position from the hips */
	char vmc_serial[2][CFG_VMC_SERIAL_MAX]; /* devices: tracker serial per side, "" = by name */
	/* the gamepad source: evdev code names per hand of x, y, z, index, thumb */
	char pad_code[2][5][CFG_PAD_CODE_MAX];
	float replay_rate;             /* Hz */
	float replay_max_duration;     /* s: the longest replay a trace may ask for */
	float replay_max_frames;       /* frames (duration x rate) a replay may take */
	float replay_max_expect_gap;   /* s an @expect may lie past the last sample */
	float replay_max_map_bytes;    /* bytes a joint map file may hold (any command) */
	float filter_mincutoff, filter_beta, filter_dcutoff; /* 1-euro filter (P5) */
	float calib_time[3];           /* s: calibrate wizard rest, sweep, fingers steps */
	int nmotions;
	struct cfg_motion motion[CFG_MAX_MOTIONS];
	char motion_table[CFG_PATH_MAX]; /* the motion.table file read, "" = built-in Table 1 */
	char source[CFG_PATH_MAX];     /* the file the values came from, or "built-in defaults" */
	/* While not "": the directory of the trace whose @config lines are being applied.
	 * Files those lines name (motion.table, motion.<name>.clip) must lie in it, or below
	 * it, or in the data directory (config_confine, glovepup-trace(5)). */
	char confine[CFG_PATH_MAX];
};

/* Flags of config_save_keys(). */
#define CFG_SAVE_BACKUP 1  /* keep the previous file as PATH.bak (replacing an older one) */

/* Built-in defaults (documented in glovepup.conf(5)). */
void config_defaults(struct gp_config *c);

/* Apply one `section.key = value` assignment; file/line name it in errors (which include a
 * "did you mean" suggestion for a near-miss key).  Used by the INI reader and by trace
 * `@config` lines.  Checks the value's own syntax and range only: cross-key invariants
 * (boxes, bend_off < bend_on, motion rows complete) need config_validate() once every
 * assignment is made.  `motion.table = FILE` reads FILE (relative to file's directory)
 * at once, replacing the whole motion table; `motion.<name>.enabled = no` removes a row;
 * a `motion.<name>.*` key of an unknown name appends a row (it then needs `when` and
 * `clip`); `clip` records file's directory in clip_base.  file may be NULL.  On error
 * *c may be partly changed (a motion table half read): discard it. */
int config_set(struct gp_config *c, const char *key, const char *value, const char *file,
    int line, struct gp_error *err);

/* Read an INI file on top of *c.  Unknown keys, malformed and out-of-range values are
 * errors naming the file, line and key.  Ends with config_validate().  *c is changed only
 * on success (c->source then names the file). */
int config_load(struct gp_config *c, const char *path, struct gp_error *err);

/* The same from memory: text (NUL-terminated) is read as if it were the file `name`, which
 * errors name and relative `motion.table` paths resolve against.  *c changes only on
 * success. */
int config_parse_string(struct gp_config *c, const char *text, const char *name,
    struct gp_error *err);

/* From now on, files named through config_set() must lie in the directory of file (a
 * trace) or below it, or in the data directory (paths.h): motion.table is checked when it
 * is set, each clip it or a motion.<name>.clip sets when ctl_model_load() opens it. */
void config_confine(struct gp_config *c, const char *file);

/* Which of n assignments (key_at(ctx, i) gives the key of the i-th, in file order) a
 * failed config_validate() should blame: the key it names, its partner (.min/.max,
 * bend_on/bend_off, ...), the waist box for a threshold, another field of the same
 * motion row.  Returns the index, or -1 when none of them was assigned. */
int config_blame(const char *errkey, int n, const char *(*key_at)(const void *ctx, int i),
    const void *ctx);

/* Check cross-key invariants (degenerate boxes, bend_off < bend_on, ...). */
int config_validate(const struct gp_config *c, struct gp_error *err);

/* The search order of docs/design.md §6: explicit path, else $XDG_CONFIG_HOME/glovepup/
 * glovepup.conf (or ~/.config/...), else defaults.  Writes the chosen path into buf ("" for
 * defaults).  Returns 0, or an error when an explicit path cannot be read. */
int config_find(const char *explicit_path, char *buf, size_t n);

/* The configuration a command runs with: the defaults, then the file config_find picks.
 * path gets that file ("" for the defaults alone).  Returns 0, or a gp_code with *err
 * naming the explicit file that cannot be read, or the first bad line of the file. */
int config_resolve(struct gp_config *c, const char *explicit_path, char *path, size_t n,
    struct gp_error *err);

/* Where calibration is saved: explicit_path, else the XDG path above whether or not it
 * exists.  GP_ENOENT when neither XDG_CONFIG_HOME nor HOME is set, GP_ELIMIT when n is too
 * small. */
int config_save_path(const char *explicit_path, char *buf, size_t n);

/* Set keys[i] = values[i] (i < n) in the INI file at path, atomically: the new text goes
 * to a temporary file in the same directory, is fsync'ed and renamed over path.  Lines
 * naming those keys get the new value in place; keys not in the file are added at the end
 * of their section (or in a new section at the end).  Everything else (comments, blank
 * lines, other keys, inline comments, line endings) is kept byte for byte.  Creates the
 * file and its directory when missing.  Symbolic links are followed (the target is
 * replaced).  The new file and the backup keep the old one's owner, group and mode; a
 * read-only file (no write bit, or not writable by this user) is refused (GP_EINVAL).  Every key and value is checked as config_set() would first; nothing is
 * written on error.  flags: CFG_SAVE_BACKUP. */
int config_save_keys(const char *path, const char *const *keys, const char *const *values,
    int n, int flags, struct gp_error *err);

/* The full effective configuration as INI text (angles in degrees), e.g. for
 * `calibrate --show`.  Like snprintf: returns the length it needs, writes at most n bytes
 * (NUL-terminated when n > 0). */
int config_format(const struct gp_config *c, char *buf, size_t n);

/* A motion's clip as a path to open: clip itself when absolute, else joined to clip_base,
 * or to datadir when clip_base is "".  GP_ELIMIT when n is too small. */
int config_clip_path(const struct gp_config *c, int motion, const char *datadir, char *buf,
    size_t n);
/* The same for a motion's map file; buf is "" when the row has none. */
int config_map_path(const struct gp_config *c, int motion, const char *datadir, char *buf,
    size_t n);

/* q_k of key posture k (< CFG_POSTURES), body frame: posture_at[k] when the file gave
 * it, else the centre of range.waist moved 0.3 m (+z bend_front, -z bend_back, +x
 * tilt_right, -x tilt_left; neutral at the centre). */
void config_posture_at(const struct gp_config *c, int k, float out[3]);

/* The words of a gesture row's `when`: limb names (left_hand ... right_foot, enum
 * cfg_limb) and direction names (forward back right left up down) of a body axis and
 * sign; "?" out of range. */
const char *config_limb_name(int limb);
const char *config_direction_name(int axis, int sign);

/* Every fixed key name (motion.<name>.* rows excepted), in file order; NULL past the end. */
const char *config_key_name(int i);

#endif
