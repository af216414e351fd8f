/* SPDX-License-Identifier: MIT */
/* ctl_view.c - what the control step tells its consumers: the printed names and the
 * per-frame view, with the reasons a person reads ("waist: hands moving together, 12 deg,
 * 0.31 m/s") as codes and values (ctl_view_why), found from the view only when a reader
 * asks (the TUI; headless output never does), and their long and short texts in one table
 * here.  A tiny fixed-point formatter keeps them cheap and locale-free. */
#include <math.h>
#include <string.h>

#include "core/step/ctl_int.h"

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

/* The text of each reason code: the long form, what a person reads with room to spare,
 * and the short form, the same words cut down for a narrow panel, showing the same values
 * in the same order.  In both, '@' is the clause's next name (s[]), '#' and a digit its
 * next number (v[]) with that many decimals, and '%' its count (u). */
static const char *const why_text[CTL_WHY_COUNT][2] = {
	[CTL_WHY_NONE] = { "", "" },
	[CTL_WHY_GLOVE_LOST_OFF] = { "@ glove lost, waist control off", "@ glove lost" },
	[CTL_WHY_GLOVE_ABSENT_OFF] = { "@ glove absent, waist control off", "@ glove absent" },
	[CTL_WHY_DONE] = { "@ done", "@ done" },
	[CTL_WHY_CANCELLED] = { "@ cancelled, back where it started", "@ cancelled" },
	[CTL_WHY_FADING] = { "waist released, easing to neutral", "released, easing" },
	[CTL_WHY_ENGAGING] = { "hands moving together, #0 deg, #2 m/s, engaging",
		"together #0 deg, #2 m/s engaging" },
	[CTL_WHY_NOT_TOGETHER] = { "hands not moving together, #2 and #2 m/s, #0 deg",
		"not together #2 #2 m/s, #0 deg" },
	[CTL_WHY_RELEASE_APART] = { "hands apart, #0 deg, releasing",
		"hands apart, #0 deg, releasing" },
	[CTL_WHY_RELEASE_ALONE] = { "one hand moving alone, releasing",
		"one hand alone, releasing" },
	[CTL_WHY_TOGETHER] = { "hands moving together, #0 deg, #2 m/s", "together #0 deg, #2 m/s" },
	[CTL_WHY_ENGAGED] = { "engaged, waist #2 #2 #2", "engaged, waist #2 #2 #2" },
	[CTL_WHY_BACKWARD] = { "@ cancelled, waist back within #2 m, playing backward",
		"@ cancelled, back in #2 m, backward" },
	[CTL_WHY_GESTURE] = { "@, @ @ #2 > #2 m/s", "@, @ @ #2 > #2 m/s" },
	[CTL_WHY_WAIST_TEST] = { "@, waist @ #2@ @ #2", "@, waist @ #2@ @ #2" },
	[CTL_WHY_CYCLE] = { ", cycle %", " cycle %" },
	[CTL_WHY_CANCELLABLE] = { ", cancellable #2 s", ", cancel #2 s" },
	[CTL_WHY_HAND_ABSENT] = { "glove absent", "glove absent" },
	[CTL_WHY_HAND_LOST] = { "glove lost, its limbs hold their last target",
		"glove lost, limbs hold" },
	[CTL_WHY_WAIST_DRIVES] = { "waist control drives the body", "waist drives the body" },
	[CTL_WHY_CLIP_PLAYS] = { "@ plays, index bent drives the arm", "@ plays, index: arm" },
	[CTL_WHY_CLIP_DRIVES_ARMS] = { "@ drives the body (bend index for the arm)",
		"@ drives, index: arm" },
	[CTL_WHY_CLIP_DRIVES] = { "@ drives the body", "@ drives the body" },
	[CTL_WHY_SYNC] = { "thumb bent #2", "thumb #2" },
	[CTL_WHY_ARM] = { "index bent #2", "index #2" },
	[CTL_WHY_LEG] = { "index #2 and thumb #2 straight", "index #2 thumb #2" },
	[CTL_WHY_TOGGLE] = { " (toggle)", " (toggle)" },
	[CTL_WHY_LEG_FOLLOWS] = { ", @ leg follows", ", @ leg follows" },
	[CTL_WHY_LEG_WAITS] = { ", planted: @ leg waits for the other hand to rest",
		", @ leg waits" },
};

const char *
ctl_why_text(int code, int form)
{
	if (code < 0 || code >= CTL_WHY_COUNT || why_text[code][0] == NULL)
		return "";
	return why_text[code][form == CTL_TEXT_SHORT];
}

struct sb {
	char *p;
	size_t len, cap;
};

static void
sb_mem(struct sb *b, const char *s, size_t n)
{
	if (b->len + n + 1 > b->cap)
		n = b->cap - b->len - 1;
	memcpy(b->p + b->len, s, n);
	b->len += n;
	b->p[b->len] = '\0';
}

static void
sb_str(struct sb *b, const char *s)
{
	sb_mem(b, s, strlen(s));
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

size_t
ctl_reason_text(const struct ctl_reason *r, int form, char *buf, size_t n)
{
	struct sb b = { buf, 0, n };

	if (buf == NULL || n == 0)
		return 0;
	buf[0] = '\0';
	if (r->name == NULL)
		return 0;
	if (form == CTL_TEXT_LONG) {
		sb_str(&b, r->name);
		sb_str(&b, ": ");
	}
	for (int i = 0; i < r->n && i < CTL_CLAUSES; i++) {
		const struct ctl_clause *c = &r->c[i];
		const char *t = ctl_why_text(c->code, form);
		int ks = 0, kv = 0;

		while (*t != '\0') {
			size_t lit = strcspn(t, "@#%");

			sb_mem(&b, t, lit);
			t += lit;
			if (*t == '@') {
				const char *name = ks < CTL_WHY_NAMES ? c->s[ks++] : NULL;

				sb_str(&b, name != NULL ? name : "");
				t++;
			} else if (*t == '#') {
				int dec = t[1] >= '0' && t[1] <= '9' ? t[1] - '0' : 0;

				sb_fix(&b, kv < CTL_WHY_NUMBERS ? c->v[kv++] : NAN, dec);
				t += t[1] != '\0' ? 2 : 1;
			} else if (*t == '%') {
				sb_uint(&b, c->u);
				t++;
			}
		}
	}
	return b.len;
}

static const char *const axis_name[3] = {"x", "y", "z"};

static struct ctl_clause *
clause(struct ctl_reason *r, int code)
{
	struct ctl_clause *c = &r->c[r->n < CTL_CLAUSES ? r->n++ : CTL_CLAUSES - 1];

	memset(c, 0, sizeof(*c));
	c->code = code;
	return c;
}

static void
why_position(const struct ctl_view *v, struct ctl_reason *r)
{
	const struct ctl_why *w = &v->why;
	float deg = v->hands_angle * 57.2957795f;
	struct ctl_clause *c;

	if (!v->tracked[0] || !v->tracked[1]) {
		int h = !v->tracked[0] ? 0 : 1;

		c = clause(r, v->present[h] ? CTL_WHY_GLOVE_LOST_OFF : CTL_WHY_GLOVE_ABSENT_OFF);
		c->s[0] = h == 0 ? "left" : "right";
	} else if (w->ended != 0) {
		c = clause(r, w->ended == 2 ? CTL_WHY_CANCELLED : CTL_WHY_DONE);
		c->s[0] = w->cfg->motion[w->last_motion].name;
	} else if (w->fading) {
		clause(r, CTL_WHY_FADING);
	} else if (w->engaging) {
		c = clause(r, CTL_WHY_ENGAGING);
		c->v[0] = deg;
		c->v[1] = fminf(v->speed[0], v->speed[1]);
	} else {
		c = clause(r, CTL_WHY_NOT_TOGETHER);
		c->v[0] = v->speed[0];
		c->v[1] = v->speed[1];
		c->v[2] = deg;
	}
}

static void
why_waist(const struct ctl_view *v, struct ctl_reason *r)
{
	struct ctl_clause *c;

	if (v->why.release_why == 1) {
		c = clause(r, CTL_WHY_RELEASE_APART);
		c->v[0] = v->hands_angle * 57.2957795f;
	} else if (v->why.release_why == 2) {
		clause(r, CTL_WHY_RELEASE_ALONE);
	} else if (v->why.together) {
		c = clause(r, CTL_WHY_TOGETHER);
		c->v[0] = v->hands_angle * 57.2957795f;
		c->v[1] = fminf(v->speed[0], v->speed[1]);
	} else {
		c = clause(r, CTL_WHY_ENGAGED);
		memcpy(c->v, v->waist, sizeof(v->waist));
	}
}

static void
why_motion(const struct ctl_view *v, struct ctl_reason *r)
{
	const struct cfg_motion *row = &v->why.cfg->motion[v->motion];
	struct ctl_clause *c;

	if (v->playback == PLAY_BACKWARD) {
		c = clause(r, CTL_WHY_BACKWARD);
		c->s[0] = row->name;
		c->v[0] = v->why.cfg->cancel_radius;
		return;
	}
	if (row->gesture) {
		/* the gesture that started it: "right_hand forward 2.10 > 1.50 m/s" */
		c = clause(r, CTL_WHY_GESTURE);
		c->s[0] = row->name;
		c->s[1] = config_limb_name(row->limb);
		c->s[2] = config_direction_name(row->axis, row->sign);
		c->v[0] = v->why.gesture_speed;
		c->v[1] = row->value;
	} else {
		c = clause(r, CTL_WHY_WAIST_TEST);
		c->s[0] = row->name;
		c->s[1] = axis_name[row->axis % 3];
		c->s[2] = !(ctl_motion_margin(row, v->waist) > 0.0f) ? " not" : "";
		c->s[3] = row->op == CFG_OP_GT ? ">" : "<";
		c->v[0] = v->waist[row->axis % 3];
		c->v[1] = row->value;
	}
	if (v->cycle > 0)
		clause(r, CTL_WHY_CYCLE)->u = (unsigned long)v->cycle + 1;
	if (v->cancel_left > 0.0)
		clause(r, CTL_WHY_CANCELLABLE)->v[0] = (float)v->cancel_left;
}

static void
why_hand(const struct ctl_view *v, int h, struct ctl_reason *r)
{
	static const char *const side[2] = {"L", "R"};
	const struct gp_config *cfg = v->why.cfg;
	struct ctl_clause *c;
	int leg;

	if (!v->present[h]) {
		clause(r, CTL_WHY_HAND_ABSENT);
		return;
	}
	if (!v->tracked[h]) {
		clause(r, CTL_WHY_HAND_LOST);
		return;
	}
	if (v->family == CTL_WAIST) {
		clause(r, CTL_WHY_WAIST_DRIVES);
		return;
	}
	if (v->family == CTL_MOTION) {
		c = clause(r, v->hand[h] == HAND_ARM ? CTL_WHY_CLIP_PLAYS :
		    cfg->motion[v->motion].arms ? CTL_WHY_CLIP_DRIVES_ARMS : CTL_WHY_CLIP_DRIVES);
		c->s[0] = cfg->motion[v->motion].name;
		return;
	}
	if (v->hand[h] == HAND_SYNC) {
		clause(r, CTL_WHY_SYNC)->v[0] = v->bend[h][FINGER_THUMB];
	} else if (v->hand[h] == HAND_ARM) {
		clause(r, CTL_WHY_ARM)->v[0] = v->bend[h][FINGER_INDEX];
	} else {
		c = clause(r, CTL_WHY_LEG);
		c->v[0] = v->bend[h][FINGER_INDEX];
		c->v[1] = v->bend[h][FINGER_THUMB];
	}
	if (cfg->finger_switch == CFG_SWITCH_TOGGLE)
		clause(r, CTL_WHY_TOGGLE);
	leg = ctl_hand_leg(h, v->hand[h]);
	if (leg >= 0) {
		int follows = v->active_leg == leg && v->why.leg_hand == h;

		clause(r, follows ? CTL_WHY_LEG_FOLLOWS : CTL_WHY_LEG_WAITS)->s[0] = side[leg];
	}
}

void
ctl_view_why(const struct ctl_view *v, int which, struct ctl_reason *r)
{
	r->name = NULL;
	r->n = 0;
	if (v->why.cfg == NULL || which < 0 || which > 2)
		return;
	if (which > 0) {
		r->name = ctl_hand_name(v->hand[which - 1]);
		why_hand(v, which - 1, r);
	} else {
		r->name = ctl_family_name(v->family);
		if (v->family == CTL_MOTION)
			why_motion(v, r);
		else if (v->family == CTL_WAIST)
			why_waist(v, r);
		else
			why_position(v, r);
	}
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
	/* what the reasons need beyond the fields above; ctl_view_why reads them */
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
