/* SPDX-License-Identifier: MIT */
/* ctl_view.c - what the control step tells its consumers: the printed names and the
 * per-frame view, with the reasons a person reads ("waist: hands moving together, 12 deg,
 * 0.31 m/s"), formatted from the view only when a reader asks (the TUI; headless output
 * never does).  A tiny fixed-point formatter keeps them cheap and locale-free. */
#include <math.h>
#include <string.h>

#include "core/ctl_int.h"

const char *
ctl_family_name(int family)
{
	static const char *const n[] = {"position", "waist", "motion"};

	return family >= 0 && family <= CTL_MOTION ? n[family] : "position";
}

const char *
ctl_hand_name(int hand)
{
	static const char *const n[] = {"none", "leg", "arm", "sync"};

	return hand >= 0 && hand <= HAND_SYNC ? n[hand] : "none";
}

const char *
ctl_playback_name(int playback)
{
	static const char *const n[] = {"none", "forward", "backward"};

	return playback >= 0 && playback <= PLAY_BACKWARD ? n[playback] : "none";
}

struct sb {
	char *p;
	size_t len, cap;
};

static void
sb_str(struct sb *b, const char *s)
{
	size_t n = strlen(s);

	if (b->len + n + 1 > b->cap)
		n = b->cap - b->len - 1;
	memcpy(b->p + b->len, s, n);
	b->len += n;
	b->p[b->len] = '\0';
}

static void
sb_uint(struct sb *b, unsigned long v)
{
	char t[24];
	int n = 0;

	do {
		t[n++] = (char)('0' + v % 10);
		v /= 10;
	} while (v != 0 && n < (int)sizeof(t));
	while (n > 0 && b->len + 1 < b->cap)
		b->p[b->len++] = t[--n];
	b->p[b->len] = '\0';
}

/* v with `dec` decimals, rounded half away from zero; non-finite prints "?". */
static void
sb_fix(struct sb *b, float v, int dec)
{
	unsigned long scale = 1, whole, frac;
	double a;

	if (!isfinite(v)) {
		sb_str(b, "?");
		return;
	}
	for (int i = 0; i < dec; i++)
		scale *= 10;
	a = fabs((double)v) * (double)scale + 0.5;
	if (a > 1e15)
		a = 1e15;
	if (v < 0.0f && (unsigned long)a != 0)
		sb_str(b, "-");
	whole = (unsigned long)a / scale;
	frac = (unsigned long)a % scale;
	sb_uint(b, whole);
	if (dec > 0) {
		sb_str(b, ".");
		for (unsigned long d = scale / 10; d > 1 && frac < d; d /= 10)
			sb_str(b, "0");
		sb_uint(b, frac);
	}
}

static void
sb_init(struct sb *b, char *buf, size_t cap)
{
	b->p = buf;
	b->len = 0;
	b->cap = cap;
	buf[0] = '\0';
}

static const char *const axis_name[3] = {"x", "y", "z"};

static void
reason_position(const struct ctl_view *v, struct sb *b)
{
	const struct ctl_why *w = &v->why;
	float deg = v->hands_angle * 57.2957795f;

	sb_str(b, "position: ");
	if (!v->tracked[0] || !v->tracked[1]) {
		sb_str(b, !v->tracked[0] ? "left" : "right");
		sb_str(b, v->present[!v->tracked[0] ? 0 : 1] ? " glove lost" : " glove absent");
		sb_str(b, ", waist control off");
		return;
	}
	if (w->ended != 0) {
		sb_str(b, w->cfg->motion[w->last_motion].name);
		sb_str(b, w->ended == 2 ? " cancelled, back where it started" : " done");
		return;
	}
	if (w->fading) {
		sb_str(b, "waist released, easing to neutral");
		return;
	}
	if (w->engaging) {
		sb_str(b, "hands moving together, ");
		sb_fix(b, deg, 0);
		sb_str(b, " deg, ");
		sb_fix(b, fminf(v->speed[0], v->speed[1]), 2);
		sb_str(b, " m/s, engaging");
		return;
	}
	sb_str(b, "hands not moving together, ");
	sb_fix(b, v->speed[0], 2);
	sb_str(b, " and ");
	sb_fix(b, v->speed[1], 2);
	sb_str(b, " m/s, ");
	sb_fix(b, deg, 0);
	sb_str(b, " deg");
}

static void
reason_waist(const struct ctl_view *v, struct sb *b)
{
	sb_str(b, "waist: ");
	if (v->why.release_why == 1) {
		sb_str(b, "hands apart, ");
		sb_fix(b, v->hands_angle * 57.2957795f, 0);
		sb_str(b, " deg, releasing");
	} else if (v->why.release_why == 2) {
		sb_str(b, "one hand moving alone, releasing");
	} else if (v->why.together) {
		sb_str(b, "hands moving together, ");
		sb_fix(b, v->hands_angle * 57.2957795f, 0);
		sb_str(b, " deg, ");
		sb_fix(b, fminf(v->speed[0], v->speed[1]), 2);
		sb_str(b, " m/s");
	} else {
		sb_str(b, "engaged, waist ");
		for (int a = 0; a < 3; a++) {
			sb_fix(b, v->waist[a], 2);
			sb_str(b, a < 2 ? " " : "");
		}
	}
}

static void
reason_motion(const struct ctl_view *v, struct sb *b)
{
	const struct cfg_motion *row = &v->why.cfg->motion[v->motion];

	sb_str(b, "motion: ");
	sb_str(b, row->name);
	if (v->playback == PLAY_BACKWARD) {
		sb_str(b, " cancelled, waist back within ");
		sb_fix(b, v->why.cfg->cancel_radius, 2);
		sb_str(b, " m, playing backward");
		return;
	}
	if (row->gesture) {
		/* the gesture that started it: "right_hand forward 2.10 > 1.50 m/s" */
		sb_str(b, ", ");
		sb_str(b, config_limb_name(row->limb));
		sb_str(b, " ");
		sb_str(b, config_direction_name(row->axis, row->sign));
		sb_str(b, " ");
		sb_fix(b, v->why.gesture_speed, 2);
		sb_str(b, " > ");
		sb_fix(b, row->value, 2);
		sb_str(b, " m/s");
	} else {
		sb_str(b, ", waist ");
		sb_str(b, axis_name[row->axis % 3]);
		sb_str(b, " ");
		sb_fix(b, v->waist[row->axis % 3], 2);
		if (!(ctl_motion_margin(row, v->waist) > 0.0f))
			sb_str(b, " not");
		sb_str(b, row->op == CFG_OP_GT ? " > " : " < ");
		sb_fix(b, row->value, 2);
	}
	if (v->cycle > 0) {
		sb_str(b, ", cycle ");
		sb_uint(b, (unsigned long)v->cycle + 1);
	}
	if (v->cancel_left > 0.0) {
		sb_str(b, ", cancellable ");
		sb_fix(b, (float)v->cancel_left, 2);
		sb_str(b, " s");
	}
}

static void
reason_hand(const struct ctl_view *v, int h, struct sb *b)
{
	static const char *const side[2] = {"L", "R"};
	const struct gp_config *cfg = v->why.cfg;

	sb_str(b, ctl_hand_name(v->hand[h]));
	sb_str(b, ": ");
	if (!v->present[h]) {
		sb_str(b, "glove absent");
		return;
	}
	if (!v->tracked[h]) {
		sb_str(b, "glove lost, its limbs hold their last target");
		return;
	}
	if (v->family == CTL_WAIST) {
		sb_str(b, "waist control drives the body");
		return;
	}
	if (v->family == CTL_MOTION) {
		sb_str(b, cfg->motion[v->motion].name);
		if (v->hand[h] == HAND_ARM)
			sb_str(b, " plays, index bent drives the arm");
		else
			sb_str(b, cfg->motion[v->motion].arms ?
			    " drives the body (bend index for the arm)" : " drives the body");
		return;
	}
	if (v->hand[h] == HAND_SYNC) {
		sb_str(b, "thumb bent ");
		sb_fix(b, v->bend[h][FINGER_THUMB], 2);
	} else if (v->hand[h] == HAND_ARM) {
		sb_str(b, "index bent ");
		sb_fix(b, v->bend[h][FINGER_INDEX], 2);
	} else {
		sb_str(b, "index ");
		sb_fix(b, v->bend[h][FINGER_INDEX], 2);
		sb_str(b, " and thumb ");
		sb_fix(b, v->bend[h][FINGER_THUMB], 2);
		sb_str(b, " straight");
	}
	if (cfg->finger_switch == CFG_SWITCH_TOGGLE)
		sb_str(b, " (toggle)");
	int leg = ctl_hand_leg(h, v->hand[h]);

	if (leg >= 0) {
		int follows = v->active_leg == leg && v->why.leg_hand == h;

		sb_str(b, follows ? ", " : ", planted: ");
		sb_str(b, side[leg]);
		sb_str(b, follows ? " leg follows" : " leg waits for the other hand to rest");
	}
}

const char *
ctl_view_reason(const struct ctl_view *v, int which, char *buf, size_t n)
{
	struct sb b;

	if (buf == NULL || n == 0)
		return buf;
	sb_init(&b, buf, n);
	if (v->why.cfg == NULL || which < 0 || which > 2)
		return buf;
	if (which > 0)
		reason_hand(v, which - 1, &b);
	else if (v->family == CTL_MOTION)
		reason_motion(v, &b);
	else if (v->family == CTL_WAIST)
		reason_waist(v, &b);
	else
		reason_position(v, &b);
	return buf;
}

static int
view_hand(const struct ctl_state *s, int h)
{
	if (!s->tracked[h] || s->family == CTL_WAIST)
		return HAND_NONE;
	if (s->family == CTL_MOTION)
		return s->limb[LIMB_LEFT_ARM + h].src == LSRC_HAND ? HAND_ARM : HAND_NONE;
	return s->mode[h];
}

static void
view_motion(const struct ctl_model *m, const struct ctl_state *s, struct ctl_view *v)
{
	if (s->family != CTL_MOTION) {
		v->motion = -1;
		v->motion_name = "none";
		v->playback = PLAY_NONE;
		v->motion_time = 0.0;
		v->motion_length = 0.0;
		v->cancel_left = 0.0;
		v->cycle = 0;
		v->stopping = 0;
		return;
	}
	v->motion = s->motion;
	v->motion_name = m->cfg.motion[s->motion].name;
	v->playback = s->play.dir;
	v->motion_time = s->play.time;
	v->motion_length = m->clip[s->motion].length;
	v->cancel_left = ctl_play_cancel_left(&s->play, &m->cfg.motion[s->motion]);
	v->cycle = s->play.cycle;
	v->stopping = s->stopping;
}

void
ctl_view_fill(const struct ctl_model *m, const struct ctl_state *s,
    const struct ctl_pose *p, struct ctl_view *v)
{
	v->t = s->t;
	v->family = s->family;
	for (int h = 0; h < 2; h++)
		v->hand[h] = view_hand(s, h);
	v->active_leg = s->family == CTL_POSITION ? s->active_leg : -1;
	view_motion(m, s, v);
	v->commit = m->cfg.cancel_mode == CFG_CANCEL_COMMIT;
	/* The heading: the body frame's, or during a clip where the clip goes (its basis
	 * starts at the body frame's heading and steering turns it; the pelvis's own twist
	 * in a walk is not a change of heading).  Wrapped into (-pi, pi]. */
	{
		float a = s->family == CTL_MOTION ? s->heading : s->body.heading;
		const float pi = 3.14159265f;

		if (a > pi)
			a -= 2.0f * pi;
		else if (a <= -pi)
			a += 2.0f * pi;
		v->heading = isfinite(a) ? a : 0.0f;
	}
	v->turn = s->turn;
	glm_vec3_copy((float *)s->waist, v->waist);
	map_body_to_world(&s->body, v->waist, v->waist_world);
	glm_vec3_copy((float *)p->wpos[m->hips], v->root);
	for (int h = 0; h < 2; h++) {
		v->present[h] = s->present[h];
		v->tracked[h] = s->tracked[h];
		memcpy(v->norm[h], s->norm[h], sizeof(v->norm[h]));
		v->clamped[h] = s->tracked[h] ? s->clamped[h] : 0;
		memcpy(v->bend[h], s->bend[h], sizeof(v->bend[h]));
		memcpy(v->bent[h], s->bent[h], sizeof(v->bent[h]));
		v->speed[h] = s->pair.speed[h];
	}
	v->hands_angle = s->pair.angle;
	v->engage_progress = m->cfg.engage_time > 0.0f ?
	    fminf(1.0f, s->wd.engage_timer / m->cfg.engage_time) : 0.0f;
	v->release_progress = m->cfg.release_hold > 0.0f ?
	    fminf(1.0f, s->wd.release_timer / m->cfg.release_hold) : 0.0f;
	v->waist_amount = s->wamt;
	/* what the reasons need beyond the fields above; ctl_view_reason formats them */
	v->why.cfg = &m->cfg;
	v->why.ended = s->last_end != 0 && s->t - s->end_t < 1.0 ? s->last_end : 0;
	v->why.last_motion = s->last_motion;
	v->why.fading = s->fading;
	v->why.engaging = s->wd.engage_timer > 0.0f;
	v->why.release_why = s->wd.release_why;
	v->why.together = s->together;
	v->why.leg_hand = s->legs.active;
	v->why.gesture_speed = s->gest.speed;
}

void
ctl_view_now(const struct ctl_model *m, const struct ctl_state *s,
    const struct ctl_pose *pose, struct ctl_view *view)
{
	ctl_view_fill(m, s, pose, view);
}
