/* SPDX-License-Identifier: MIT */
/* rig.h - a character driven by two synthetic gloves through ctl_step at 60 Hz, for the
 * control core's tests (test_ctl.c, test_body.c).  Include after cmocka.h. */
#ifndef GP_TEST_RIG_H
#define GP_TEST_RIG_H

#include <math.h>
#include <stdlib.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/model/skel.h"

#define DT (1.0 / 60.0)

struct rig {
	struct gp_config cfg;
	struct ctl_model *m;
	struct ctl_state *s;
	struct ctl_pose pose;
	struct ctl_view v;
	struct glove_sample g[2];
	int present[2];
	double t;
};

static inline struct rig *
rig_new(void (*tweak)(struct gp_config *))
{
	struct rig *r = calloc(1, sizeof(*r));
	struct gp_error err;
	int rc;

	assert_non_null(r);
	config_defaults(&r->cfg);
	if (tweak != NULL)
		tweak(&r->cfg);
	rc = ctl_model_load(&r->m, &r->cfg, "data", &err);
	if (rc != GP_OK) {
		char buf[512];

		gp_error_format(&err, buf, sizeof(buf));
		fail_msg("ctl_model_load: %s", buf);
	}
	r->s = ctl_state_new(r->m);
	assert_non_null(r->s);
	for (int h = 0; h < 2; h++) {
		r->g[h].side = h;
		r->g[h].flags = GLOVE_TRACKED;
		r->present[h] = 1;
		for (int a = 0; a < 3; a++)
			r->g[h].pos[a] = 0.5f * (r->cfg.workspace[h].min[a] +
			    r->cfg.workspace[h].max[a]);
	}
	return r;
}

static inline void
rig_free(struct rig *r)
{
	ctl_state_free(r->s);
	ctl_model_free(r->m);
	free(r);
}

/* n frames; every frame carries a new sample of each present glove */
static inline void
run(struct rig *r, int n)
{
	for (int i = 0; i < n; i++) {
		const struct glove_sample *g[2];

		r->t += DT;
		for (int h = 0; h < 2; h++) {
			r->g[h].t = r->t;
			g[h] = r->present[h] ? &r->g[h] : NULL;
		}
		ctl_step(r->m, r->s, g, DT, &r->pose, &r->v);
	}
}

/* Both hands (mask bit h) move at velocity vel (m/s, raw) for n frames. */
static inline void
move(struct rig *r, int mask, float vx, float vy, float vz, int n)
{
	for (int i = 0; i < n; i++) {
		for (int h = 0; h < 2; h++) {
			if (!(mask & (1 << h)))
				continue;
			r->g[h].pos[0] += vx * (float)DT;
			r->g[h].pos[1] += vy * (float)DT;
			r->g[h].pos[2] += vz * (float)DT;
		}
		run(r, 1);
	}
}

static inline void
fingers(struct rig *r, int h, float thumb, float index)
{
	r->g[h].bend[FINGER_THUMB] = thumb;
	r->g[h].bend[FINGER_INDEX] = index;
}

static inline int
joint(const struct rig *r, const char *name)
{
	int j = skel_find(ctl_model_skel(r->m), name);

	assert_true(j >= 0);
	return j;
}

static inline float
dist(const float *a, const float *b)
{
	float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];

	return sqrtf(dx * dx + dy * dy + dz * dz);
}

/* Line `which` of a view's reasons in its long form, as the mode panel shows it when it
 * fits (ctl_view_why, then ctl_reason_text); RIG_REASON_MAX holds any.  Returns buf. */
#define RIG_REASON_MAX 96
static inline const char *
rig_reason(const struct ctl_view *v, int which, char *buf, size_t n)
{
	struct ctl_reason why;

	ctl_view_why(v, which, &why);
	ctl_reason_text(&why, CTL_TEXT_LONG, buf, n);
	return buf;
}

static inline void
expect_modes(const struct rig *r, int family, int l, int rr)
{
	char why[3][RIG_REASON_MAX];

	if (r->v.family == family && r->v.hand[0] == l && r->v.hand[1] == rr)
		return;
	for (int k = 0; k < 3; k++)
		rig_reason(&r->v, k, why[k], sizeof(why[k]));
	fail_msg("t=%.3f: expected %s L=%s R=%s, got %s L=%s R=%s (%s | %s | %s)",
	    r->v.t, ctl_family_name(family), ctl_hand_name(l), ctl_hand_name(rr),
	    ctl_family_name(r->v.family), ctl_hand_name(r->v.hand[0]),
	    ctl_hand_name(r->v.hand[1]), why[0], why[1], why[2]);
}

/* Run until a clip plays, both hands pushing the waist point along (dx, dy, dz) at
 * 0.3 m/s (at most 200 frames). */
static inline void
push_to_clip(struct rig *r, float dx, float dy, float dz)
{
	for (int i = 0; i < 200 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.3f * dx, 0.3f * dy, 0.3f * dz, 1);
	assert_int_equal(r->v.family, CTL_MOTION);
}

/* Engage waist control: both hands move along (dx, dy, dz) at 0.3 m/s. */
static inline void
engage(struct rig *r, float dx, float dy, float dz)
{
	for (int i = 0; i < 30 && r->v.family != CTL_WAIST; i++)
		move(r, 3, 0.3f * dx, 0.3f * dy, 0.3f * dz, 1);
	expect_modes(r, CTL_WAIST, HAND_NONE, HAND_NONE);
}

#endif
