/* SPDX-License-Identifier: MIT */
/* test_ik.c - two-bone IK (src/core/model/ik.c): validity, then oracles (FK of the result
 * reaches the target; unreachable targets give a straight limb toward them), one-way
 * bending, soften continuity, the reached flag, the wrist rules, degenerate input. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/err.h"
#include "core/model/ik.h"
#include "core/model/skel.h"

/* Nodes: 0 Hips, 1 UpLeg, 2 Leg, 3 Foot, 4 Toe(end site), 5 Arm, 6 ForeArm, 7 Hand,
 * 8 Finger (child of hand). */
enum { HIPS, UPLEG, LEG, FOOT, TOE, ARM, FOREARM, HAND, FINGER, NNODES };

struct rig {
	struct skel s;
	versor lrot[NNODES], wrot[NNODES];
	vec3 lpos[NNODES], wpos[NNODES];
};

static const float rig_off[NNODES][3] = {
	{0.0f, 1.0f, 0.0f}, {0.1f, -0.05f, 0.0f}, {0.0f, -0.45f, 0.0f}, {0.0f, -0.42f, 0.0f},
	{0.0f, -0.05f, 0.12f}, {-0.2f, 0.45f, 0.0f}, {-0.3f, 0.0f, 0.0f}, {-0.25f, 0.0f, 0.0f},
	{-0.08f, 0.0f, 0.0f},
};
static const int rig_parent[NNODES] = {-1, 0, 1, 2, 3, 0, 5, 6, 7};

static void
rig_make(struct rig *r)
{
	assert_int_equal(skel_alloc(&r->s, NNODES), GP_OK);
	for (int i = 0; i < NNODES; i++) {
		r->s.parent[i] = rig_parent[i];
		glm_vec3_copy((float *)rig_off[i], r->s.offset[i]);
		glm_vec3_copy((float *)rig_off[i], r->lpos[i]);
		glm_quat_identity(r->lrot[i]);
	}
	r->s.is_end[TOE] = 1;
	skel_fk(&r->s, 0, r->lrot, r->lpos, r->wrot, r->wpos);
}

static void
leg_job(struct rig *r, struct ik_two_bone *job)
{
	versor id;

	glm_quat_identity(id);
	assert_int_equal(ik_two_bone_init(job, &r->s, UPLEG, LEG, FOOT, IK_LEG, r->wrot,
	    r->wpos, id), GP_OK);
	assert_int_equal(ik_two_bone_validate(job, &r->s), GP_OK);
}

static void
arm_job(struct rig *r, struct ik_two_bone *job)
{
	versor id;

	glm_quat_identity(id);
	assert_int_equal(ik_two_bone_init(job, &r->s, ARM, FOREARM, HAND, IK_ARM, r->wrot,
	    r->wpos, id), GP_OK);
	assert_int_equal(ik_two_bone_validate(job, &r->s), GP_OK);
}

/* Independent oracle: full FK (skel.c) of the local pose the solver wrote. */
static void
refk(struct rig *r, vec3 *wpos)
{
	versor wrot[NNODES];

	skel_fk(&r->s, 0, r->lrot, r->lpos, wrot, wpos);
}

static int
all_finite(const struct rig *r)
{
	for (int i = 0; i < NNODES; i++)
		for (int k = 0; k < 4; k++)
			if (!isfinite(r->lrot[i][k]) || !isfinite(r->wrot[i][k]) ||
			    (k < 3 && !isfinite(r->wpos[i][k])))
				return 0;
	return 1;
}

/* Deterministic pseudo-random floats in [0, 1). */
static float
rnd(uint32_t *st)
{
	*st = *st * 1664525u + 1013904223u;
	return (float)(*st >> 8) / 16777216.0f;
}

static void
test_validity(void **state)
{
	struct rig r;
	struct ik_two_bone job;
	versor id;

	(void)state;
	rig_make(&r);
	glm_quat_identity(id);
	assert_int_equal(ik_two_bone_init(&job, &r.s, LEG, UPLEG, FOOT, IK_LEG, r.wrot,
	    r.wpos, id), GP_EINVAL);
	assert_int_equal(ik_two_bone_init(&job, &r.s, UPLEG, LEG, 99, IK_LEG, r.wrot,
	    r.wpos, id), GP_EINVAL);
	assert_int_equal(ik_two_bone_init(&job, &r.s, UPLEG, ARM, HAND, IK_ARM, r.wrot,
	    r.wpos, id), GP_EINVAL);
	leg_job(&r, &job);
	job.mid_axis[0] = 2.0f;
	assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_EINVAL);
	leg_job(&r, &job);
	job.soften = 1.5f;
	assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_EINVAL);
	leg_job(&r, &job);
	job.weight = -0.1f;
	assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_EINVAL);
	/* the default hinge of a straight leg with the knee pole forward is +x */
	leg_job(&r, &job);
	assert_float_equal(job.mid_axis[0], 1.0f, 1e-6);
	skel_free(&r.s);
}

/* Reachable targets (inside the annulus, before softening) are met within 1 mm. */
static void
check_reach(int arm, float soften)
{
	uint32_t st = 12345u;

	for (int it = 0; it < 400; it++) {
		struct rig r;
		struct ik_two_bone job;
		struct ik_result res;
		vec3 dir, w[NNODES];
		float l1, l2, d;

		rig_make(&r);
		arm ? arm_job(&r, &job) : leg_job(&r, &job);
		job.soften = soften;
		l1 = glm_vec3_distance(r.wpos[job.start], r.wpos[job.mid]);
		l2 = glm_vec3_distance(r.wpos[job.mid], r.wpos[job.end]);
		do {
			dir[0] = 2.0f * rnd(&st) - 1.0f;
			dir[1] = 2.0f * rnd(&st) - 1.0f;
			dir[2] = 2.0f * rnd(&st) - 1.0f;
		} while (glm_vec3_norm(dir) < 0.1f);
		glm_vec3_normalize(dir);
		d = fabsf(l1 - l2) + 0.01f + rnd(&st) * (soften * (l1 + l2) - fabsf(l1 - l2) - 0.02f);
		glm_vec3_scale(dir, d, dir);
		glm_vec3_add(r.wpos[job.start], dir, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
		refk(&r, w);
		assert_true(glm_vec3_distance(w[job.end], job.target) < 1e-3f);
		assert_true(glm_vec3_distance(r.wpos[job.end], job.target) < 1e-3f);
		assert_true(glm_vec3_distance(w[FINGER], r.wpos[FINGER]) < 1e-5f);
		assert_int_equal(res.reached, 1);
		/* bone lengths are untouched */
		assert_float_equal(glm_vec3_distance(w[job.start], w[job.mid]), l1, 1e-4);
		assert_float_equal(glm_vec3_distance(w[job.mid], w[job.end]), l2, 1e-4);
		skel_free(&r.s);
	}
}

static void
test_reach_leg(void **state)
{
	(void)state;
	check_reach(0, 1.0f);
	check_reach(0, 0.97f);
}

static void
test_reach_arm(void **state)
{
	(void)state;
	check_reach(1, 1.0f);
	check_reach(1, 0.9f);
}

/* Unreachable: the limb points straight at the target (soften 1: fully straight). */
static void
test_unreachable(void **state)
{
	static const float dirs[][3] = {{0, -1, 0}, {0.3f, -0.8f, 0.5f}, {1, 0, 0}, {0, 1, 0},
		{-0.2f, 0.1f, -1}};

	(void)state;
	for (size_t i = 0; i < sizeof(dirs) / sizeof(dirs[0]); i++) {
		for (int soft = 0; soft < 2; soft++) {
			struct rig r;
			struct ik_two_bone job;
			struct ik_result res;
			vec3 u, v, w[NNODES];
			float l;

			rig_make(&r);
			leg_job(&r, &job);
			job.soften = soft ? 0.9f : 1.0f;
			l = 0.87f;
			glm_vec3_copy((float *)dirs[i], u);
			glm_vec3_normalize(u);
			glm_vec3_scale(u, 3.0f * l, job.target);
			glm_vec3_add(job.target, r.wpos[UPLEG], job.target);
			ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
			refk(&r, w);
			glm_vec3_sub(w[FOOT], w[UPLEG], v);
			assert_int_equal(res.reached, 0);
			assert_true(res.reach > 2.9f);
			/* pointing at the target within 0.05 degrees */
			assert_true(glm_vec3_dot(v, u) / glm_vec3_norm(v) > cosf(0.05f * (float)M_PI / 180.0f));
			if (!soft)
				assert_float_equal(glm_vec3_norm(v), l, 1e-4);
			else
				assert_true(glm_vec3_norm(v) < l && glm_vec3_norm(v) > 0.95f * l);
			skel_free(&r.s);
		}
	}
}

/* Signed bend about the world hinge: <= 0 means bent the natural way (or straight). */
static float
bend_sign(const struct rig *r, const struct ik_two_bone *job)
{
	vec3 k, a, b, c;

	glm_quat_rotatev((float *)r->wrot[job->mid], (float *)job->mid_axis, k);
	glm_vec3_sub((float *)r->wpos[job->start], (float *)r->wpos[job->mid], a);
	glm_vec3_sub((float *)r->wpos[job->end], (float *)r->wpos[job->mid], b);
	glm_vec3_cross(a, b, c);
	return glm_vec3_dot(k, c);
}

static void
test_one_way(void **state)
{
	(void)state;
	/* arms: the elbow never bends backwards either, from rest or from a pose */
	for (int ix = -4; ix <= 4; ix++)
		for (int iy = -4; iy <= 4; iy++)
			for (int iz = -4; iz <= 4; iz++) {
				struct rig r;
				struct ik_two_bone job;

				rig_make(&r);
				arm_job(&r, &job);
				glm_quatv(r.lrot[ARM], 0.05f * (float)(ix + iy), (vec3){0, 0, 1});
				skel_fk(&r.s, 0, r.lrot, r.lpos, r.wrot, r.wpos);
				job.target[0] = r.wpos[ARM][0] + 0.15f * (float)ix;
				job.target[1] = r.wpos[ARM][1] + 0.15f * (float)iy;
				job.target[2] = r.wpos[ARM][2] + 0.15f * (float)iz;
				ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
				assert_true(all_finite(&r));
				assert_true(bend_sign(&r, &job) <= 1e-5f);
				skel_free(&r.s);
			}
	for (int backward = 0; backward < 2; backward++) {
		for (int ix = -4; ix <= 4; ix++)
			for (int iy = -6; iy <= 6; iy++)
				for (int iz = -4; iz <= 4; iz++) {
					struct rig r;
					struct ik_two_bone job;

					rig_make(&r);
					leg_job(&r, &job);
					if (backward) {
						/* start from a knee bent the wrong way */
						glm_quatv(r.lrot[LEG], -0.6f, (vec3){1, 0, 0});
						skel_fk(&r.s, 0, r.lrot, r.lpos, r.wrot, r.wpos);
						assert_true(bend_sign(&r, &job) > 0.0f);
					}
					job.target[0] = r.wpos[UPLEG][0] + 0.12f * (float)ix;
					job.target[1] = r.wpos[UPLEG][1] + 0.16f * (float)iy;
					job.target[2] = r.wpos[UPLEG][2] + 0.12f * (float)iz;
					ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot,
					    r.wpos, NULL);
					assert_true(all_finite(&r));
					assert_true(bend_sign(&r, &job) <= 1e-5f);
					skel_free(&r.s);
				}
	}
}

/* The mid joint lies on the pole's side of the start-target line. */
static void
test_pole(void **state)
{
	static const float poles[][3] = {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {-1, 0, 1}};

	(void)state;
	for (size_t i = 0; i < sizeof(poles) / sizeof(poles[0]); i++) {
		struct rig r;
		struct ik_two_bone job;
		vec3 u, m;

		rig_make(&r);
		leg_job(&r, &job);
		glm_vec3_copy((float *)poles[i], job.pole);
		glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.6f, 0.1f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
		glm_vec3_sub(job.target, r.wpos[UPLEG], u);
		glm_vec3_normalize(u);
		glm_vec3_sub(r.wpos[LEG], r.wpos[UPLEG], m);
		glm_vec3_scale(u, glm_vec3_dot(m, u), u);
		glm_vec3_sub(m, u, m);
		glm_vec3_normalize(m);
		glm_vec3_normalize(job.pole);
		assert_true(glm_vec3_dot(m, job.pole) > 0.9f);
		assert_true(glm_vec3_distance(r.wpos[FOOT], job.target) < 1e-3f);
		skel_free(&r.s);
	}
	/* a pole point: the knee points at it */
	{
		struct rig r;
		struct ik_two_bone job;
		vec3 m;

		rig_make(&r);
		leg_job(&r, &job);
		job.pole_is_point = 1;
		glm_vec3_add(r.wpos[UPLEG], (vec3){1.0f, -0.4f, 0.0f}, job.pole);
		glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.7f, 0.0f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
		glm_vec3_sub(r.wpos[LEG], r.wpos[UPLEG], m);
		assert_true(m[0] > 0.1f && fabsf(m[2]) < 1e-3f);
		skel_free(&r.s);
	}
}

/* Moving the target across full reach moves the knee continuously. */
static void
test_soften_continuity(void **state)
{
	(void)state;
	for (int soft = 0; soft < 3; soft++) {
		float soften = soft == 0 ? 0.97f : soft == 1 ? 0.8f : 0.999f;
		vec3 prev;
		float step = 0.0005f, worst = 0.0f;

		for (int i = 0; i <= 800; i++) {
			struct rig r;
			struct ik_two_bone job;
			float d = 0.6f + step * (float)i; /* chain length is 0.87 */

			rig_make(&r);
			leg_job(&r, &job);
			job.soften = soften;
			glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -d * 0.8f, d * 0.6f}, job.target);
			ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
			if (i > 0) {
				float j = glm_vec3_distance(prev, r.wpos[LEG]);

				worst = j > worst ? j : worst;
			}
			glm_vec3_copy(r.wpos[LEG], prev);
			skel_free(&r.s);
		}
		/* the knee moves at most a few times the target step per step */
		assert_true(worst < 10.0f * step);
	}
	/* the curve itself: continuous, slope <= 1, asymptotic */
	assert_float_equal(ik_soften(0.5f, 1.0f, 0.9f), 0.5f, 1e-7);
	assert_float_equal(ik_soften(0.9f, 1.0f, 0.9f), 0.9f, 1e-6);
	assert_float_equal(ik_soften(1.0f, 1.0f, 0.9f), 0.95f, 1e-6);
	assert_true(ik_soften(100.0f, 1.0f, 0.9f) < 1.0f);
	assert_true(ik_soften(100.0f, 1.0f, 0.9f) > 0.999f);
	assert_float_equal(ik_soften(2.0f, 1.0f, 1.0f), 1.0f, 1e-7);
	for (float d = 0.0f; d < 3.0f; d += 0.001f)
		assert_true(ik_soften(d + 0.001f, 1.0f, 0.9f) - ik_soften(d, 1.0f, 0.9f) <= 0.0010001f);
}

static void
test_reached_flag(void **state)
{
	struct rig r;
	struct ik_two_bone job;
	struct ik_result res;

	(void)state;
	/* too close: inside |l1 - l2| (0.03) */
	rig_make(&r);
	leg_job(&r, &job);
	glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.01f, 0.0f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_int_equal(res.reached, 0);
	assert_true(all_finite(&r));
	skel_free(&r.s);
	/* in the softened zone (0.97 * 0.87 < 0.86) */
	rig_make(&r);
	leg_job(&r, &job);
	glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.86f, 0.0f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_int_equal(res.reached, 0);
	assert_true(glm_vec3_distance(r.wpos[FOOT], job.target) > 1e-3f);
	skel_free(&r.s);
	/* reachable but weight < 1 */
	rig_make(&r);
	leg_job(&r, &job);
	job.weight = 0.5f;
	glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.5f, 0.3f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_int_equal(res.reached, 0);
	skel_free(&r.s);
	/* weight 0 leaves the pose */
	rig_make(&r);
	leg_job(&r, &job);
	job.weight = 0.0f;
	glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.5f, 0.3f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_float_equal(r.wpos[FOOT][1], 1.0f - 0.05f - 0.87f, 1e-6);
	assert_float_equal(r.lrot[LEG][3], 1.0f, 1e-6);
	skel_free(&r.s);
}

static void
test_wrist(void **state)
{
	struct rig r;
	struct ik_two_bone job;
	versor q, d;

	(void)state;
	rig_make(&r);
	arm_job(&r, &job);
	glm_quatv(r.lrot[HAND], 0.7f, (vec3){0, 0, 1});
	skel_fk(&r.s, 0, r.lrot, r.lpos, r.wrot, r.wpos);
	job.wrist = IK_WRIST_ZERO;
	glm_vec3_add(r.wpos[ARM], (vec3){-0.3f, -0.2f, 0.2f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
	assert_float_equal(r.lrot[HAND][3], 1.0f, 1e-7);
	assert_true(glm_quat_dot(r.wrot[HAND], r.wrot[FOREARM]) > 1.0f - 1e-6f);
	skel_free(&r.s);

	rig_make(&r);
	arm_job(&r, &job);
	job.wrist = IK_WRIST_WORLD;
	glm_quatv(job.wrist_ws, 1.1f, (vec3){0.3f, 0.9f, -0.3f});
	glm_quat_normalize(job.wrist_ws);
	glm_vec3_add(r.wpos[ARM], (vec3){-0.25f, -0.3f, 0.25f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
	glm_quat_copy(r.wrot[HAND], q);
	glm_quat_copy(job.wrist_ws, d);
	assert_true(fabsf(glm_quat_dot(q, d)) > 1.0f - 1e-5f);
	assert_true(glm_vec3_distance(r.wpos[HAND], job.target) < 1e-3f);
	skel_free(&r.s);

	/* a joint between mid and end (the hand between forearm and finger) keeps its local
	 * rotation, and the end still gets the world rotation asked for */
	rig_make(&r);
	glm_quatv(r.lrot[HAND], 0.4f, (vec3){0, 1, 0});
	skel_fk(&r.s, 0, r.lrot, r.lpos, r.wrot, r.wpos);
	{
		versor id;

		glm_quat_identity(id);
		assert_int_equal(ik_two_bone_init(&job, &r.s, ARM, FOREARM, FINGER, IK_ARM,
		    r.wrot, r.wpos, id), GP_OK);
	}
	job.wrist = IK_WRIST_WORLD;
	glm_quatv(job.wrist_ws, -0.9f, (vec3){1, 0, 0});
	glm_vec3_add(r.wpos[ARM], (vec3){-0.3f, -0.35f, 0.3f}, job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
	assert_true(fabsf(glm_quat_dot(r.wrot[FINGER], job.wrist_ws)) > 1.0f - 1e-5f);
	assert_true(glm_vec3_distance(r.wpos[FINGER], job.target) < 1e-3f);
	assert_true(fabsf(glm_quat_dot(r.lrot[HAND], (versor){0.0f, sinf(0.2f), 0.0f,
	    cosf(0.2f)})) > 1.0f - 1e-6f);
	skel_free(&r.s);
}

static void
test_degenerate(void **state)
{
	struct rig r;
	struct ik_two_bone job;
	struct ik_result res;

	(void)state;
	/* target exactly at the start joint */
	rig_make(&r);
	leg_job(&r, &job);
	glm_vec3_copy(r.wpos[UPLEG], job.target);
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_true(all_finite(&r));
	assert_int_equal(res.reached, 0);
	skel_free(&r.s);
	/* pole parallel to the target line, with and without a usable fallback */
	for (int fb = 0; fb < 2; fb++) {
		rig_make(&r);
		leg_job(&r, &job);
		glm_vec3_copy((vec3){0.0f, -1.0f, 0.0f}, job.pole);
		if (fb)
			glm_vec3_copy((vec3){0.0f, -1.0f, 0.0f}, job.pole_fallback);
		glm_vec3_add(r.wpos[UPLEG], (vec3){0.0f, -0.6f, 0.0f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
		assert_true(all_finite(&r));
		assert_true(glm_vec3_distance(r.wpos[FOOT], job.target) < 1e-3f);
		assert_true(bend_sign(&r, &job) <= 1e-5f);
		if (!fb)
			assert_true(r.wpos[LEG][2] > 0.1f); /* fallback: knee forward */
		skel_free(&r.s);
	}
	/* zero-length bones: upper, lower, both */
	for (int z = 1; z <= 3; z++) {
		rig_make(&r);
		if (z & 1)
			glm_vec3_zero(r.lpos[LEG]);
		if (z & 2)
			glm_vec3_zero(r.lpos[FOOT]);
		skel_fk(&r.s, 0, r.lrot, r.lpos, r.wrot, r.wpos);
		leg_job(&r, &job);
		glm_vec3_add(r.wpos[UPLEG], (vec3){0.1f, -0.3f, 0.2f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
		assert_true(all_finite(&r));
		if (z != 3) {
			vec3 v, u;

			/* the one remaining bone points at the target */
			glm_vec3_sub(r.wpos[FOOT], r.wpos[UPLEG], v);
			glm_vec3_sub(job.target, r.wpos[UPLEG], u);
			assert_true(glm_vec3_dot(v, u) / (glm_vec3_norm(v) * glm_vec3_norm(u)) > 0.9999f);
		}
		skel_free(&r.s);
	}
	/* a NaN target gives no NaN pose */
	rig_make(&r);
	leg_job(&r, &job);
	job.target[0] = NAN;
	ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
	assert_true(all_finite(&r));
	skel_free(&r.s);
}

/* A target sweeping across the pole's line: the elbow swings over continuously (the
 * fallback fades in), never flips from one side to the other in one step. */
static void
test_pole_crossing(void **state)
{
	vec3 prev;
	float worst = 0.0f;

	(void)state;
	for (int i = 0; i <= 400; i++) {
		struct rig r;
		struct ik_two_bone job;
		float x = -0.2f + 0.001f * (float)i;

		rig_make(&r);
		arm_job(&r, &job);
		glm_vec3_add(r.wpos[ARM], (vec3){x, -0.3f, -0.3f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
		assert_true(all_finite(&r));
		assert_true(glm_vec3_distance(r.wpos[HAND], job.target) < 1e-3f);
		if (i > 0) {
			float j = glm_vec3_distance(prev, r.wpos[FOREARM]);

			worst = j > worst ? j : worst;
		}
		glm_vec3_copy(r.wpos[FOREARM], prev);
		skel_free(&r.s);
	}
	assert_true(worst < 0.03f);
}

/* The angle at the mid joint, degrees (180 straight). */
static float
mid_deg(const struct rig *r, int a, int m, int e)
{
	vec3 u, v;

	glm_vec3_sub((float *)r->wpos[a], (float *)r->wpos[m], u);
	glm_vec3_sub((float *)r->wpos[e], (float *)r->wpos[m], v);
	return glm_vec3_angle(u, v) * (180.0f / 3.14159265f);
}

/* min_cos: the elbow never folds past its least angle, whatever the target (at the
 * shoulder itself too), and a target swept through the shoulder moves the hand without
 * a jump; targets beyond the soft zone are met exactly as without the limit. */
static void
test_fold_limit(void **state)
{
	const float lim = 35.0f, la = 0.3f, lb = 0.25f;
	float lo = sqrtf(la * la + lb * lb - 2.0f * la * lb * cosf(lim * 3.14159265f / 180.0f));
	vec3 prev;
	float worst = 0.0f;

	(void)state;
	/* the curve: d itself from (1 + IK_FOLD_SOFT) lo, above lo below it, slope <= 1 */
	assert_float_equal(ik_fold_reach(0.3f, 0.1f), 0.3f, 0);
	assert_float_equal(ik_fold_reach(0.125f, 0.1f), 0.125f, 1e-7);
	assert_true(ik_fold_reach(0.0f, 0.1f) > 0.1f);
	assert_true(ik_fold_reach(0.0f, 0.1f) < 0.105f);
	for (float d = 0.0f; d < 0.2f; d += 0.0005f) {
		float a = ik_fold_reach(d, 0.1f), b = ik_fold_reach(d + 0.0005f, 0.1f);

		assert_true(a > 0.1f);
		assert_true(b >= a);
		assert_true(b - a <= 0.00050001f);
	}
	/* a target from 0.2 m on one side of the shoulder through it to the other */
	for (int i = 0; i <= 400; i++) {
		struct rig r;
		struct ik_two_bone job;
		struct ik_result res;
		float x = -0.2f + 0.001f * (float)i;

		rig_make(&r);
		arm_job(&r, &job);
		job.min_cos = cosf(lim * 3.14159265f / 180.0f);
		assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_OK);
		glm_vec3_add(r.wpos[ARM], (vec3){x, 0.0f, 0.01f}, job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, &res);
		assert_true(all_finite(&r));
		assert_true(mid_deg(&r, ARM, FOREARM, HAND) > lim - 0.01f);
		assert_true(glm_vec3_distance(r.wpos[ARM], r.wpos[HAND]) > lo - 1e-4f);
		if (fabsf(x) > (1.0f + IK_FOLD_SOFT) * lo + 0.01f) {
			assert_true(glm_vec3_distance(r.wpos[HAND], job.target) < 1e-3f);
			assert_int_equal(res.reached, 1);
		} else if (fabsf(x) < lo) {
			assert_int_equal(res.reached, 0);
		}
		if (i > 0 && fabsf(x) > lo && fabsf(x - 0.001f) > lo) {
			float j = glm_vec3_distance(prev, r.wpos[HAND]);

			worst = j > worst ? j : worst;
		}
		glm_vec3_copy(r.wpos[HAND], prev);
		skel_free(&r.s);
	}
	/* outside the folded reach the hand moves no more than the target (steps of 1 mm);
	 * inside it, where the target's direction from the shoulder turns half a turn in a
	 * few steps, the hand goes round the sphere of radius lo with it: the caller aims
	 * such targets out of the way (ctl_pose.c, fold_aim) */
	assert_true(worst < 0.00101f);
	/* the target at the shoulder itself: no NaN, the arm folded to its limit */
	{
		struct rig r;
		struct ik_two_bone job;

		rig_make(&r);
		arm_job(&r, &job);
		job.min_cos = cosf(lim * 3.14159265f / 180.0f);
		glm_vec3_copy(r.wpos[ARM], job.target);
		ik_two_bone_run(&job, &r.s, r.lrot, r.lpos, r.wrot, r.wpos, NULL);
		assert_true(all_finite(&r));
		skel_free(&r.s);
	}
	/* out of range */
	{
		struct rig r;
		struct ik_two_bone job;

		rig_make(&r);
		arm_job(&r, &job);
		job.min_cos = 1.5f;
		assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_EINVAL);
		job.min_cos = NAN;
		assert_int_equal(ik_two_bone_validate(&job, &r.s), GP_EINVAL);
		skel_free(&r.s);
	}
}

/* ik_pose_fk + running every job gives the same pose as full FK + the jobs. */
static void
test_pose_fk(void **state)
{
	struct rig a, b;
	struct ik_two_bone ja[2], jb[2];

	(void)state;
	rig_make(&a);
	rig_make(&b);
	for (int i = 0; i < NNODES; i++) {
		glm_quatv(a.lrot[i], 0.1f * (float)i, (vec3){0.3f, 1.0f, -0.2f});
		glm_quat_normalize(a.lrot[i]);
		glm_quat_copy(a.lrot[i], b.lrot[i]);
	}
	skel_fk(&a.s, 0, a.lrot, a.lpos, a.wrot, a.wpos);
	leg_job(&a, &ja[0]);
	arm_job(&a, &ja[1]);
	memcpy(jb, ja, sizeof(ja));
	glm_vec3_add(a.wpos[UPLEG], (vec3){0.1f, -0.6f, 0.2f}, ja[0].target);
	glm_vec3_add(a.wpos[ARM], (vec3){-0.3f, -0.3f, 0.2f}, ja[1].target);
	ja[1].weight = 0.0f;
	memcpy(jb, ja, sizeof(ja));
	/* b starts from stale world transforms: ik_pose_fk must fill what the jobs read */
	for (int i = 0; i < NNODES; i++) {
		glm_vec3_zero(b.wpos[i]);
		glm_quat_identity(b.wrot[i]);
	}
	ik_pose_fk(&b.s, jb, 2, b.lrot, b.lpos, b.wrot, b.wpos);
	for (int k = 0; k < 2; k++) {
		ik_two_bone_run(&ja[k], &a.s, a.lrot, a.lpos, a.wrot, a.wpos, NULL);
		ik_two_bone_run(&jb[k], &b.s, b.lrot, b.lpos, b.wrot, b.wpos, NULL);
	}
	for (int i = 0; i < NNODES; i++) {
		assert_true(glm_vec3_distance(a.wpos[i], b.wpos[i]) < 1e-5f);
		assert_true(fabsf(glm_quat_dot(a.wrot[i], b.wrot[i])) > 1.0f - 1e-6f);
	}
	skel_free(&a.s);
	skel_free(&b.s);
}

/* start_pos_fk: after an FK of qmath_fk's (ik_pose_fk with no job does every node), the
 * solve that keeps start's position gives the bits of the one that works it out again,
 * for legs and arms, every wrist rule, random poses and targets. */
static void
test_start_pos_fk(void **state)
{
	uint32_t st = 5u;

	(void)state;
	for (int k = 0; k < 300; k++) {
		struct rig a, b;
		struct ik_two_bone ja, jb;

		rig_make(&a);
		for (int i = 0; i < NNODES; i++) {
			glm_quatv(a.lrot[i], 2.0f * rnd(&st) - 1.0f,
			    (vec3){rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f});
			glm_quat_normalize(a.lrot[i]);
		}
		ik_pose_fk(&a.s, NULL, 0, a.lrot, a.lpos, a.wrot, a.wpos);
		if (k % 2)
			arm_job(&a, &ja);
		else
			leg_job(&a, &ja);
		ja.wrist = k % 3;
		glm_vec3_add(a.wpos[ja.start], (vec3){rnd(&st) - 0.5f, rnd(&st) - 0.7f,
		    rnd(&st) - 0.5f}, ja.target);
		b = a;
		jb = ja;
		jb.start_pos_fk = 1;
		ik_two_bone_run(&ja, &a.s, a.lrot, a.lpos, a.wrot, a.wpos, NULL);
		ik_two_bone_run(&jb, &b.s, b.lrot, b.lpos, b.wrot, b.wpos, NULL);
		assert_memory_equal(a.wrot, b.wrot, sizeof(a.wrot));
		assert_memory_equal(a.wpos, b.wpos, sizeof(a.wpos));
		assert_memory_equal(a.lrot, b.lrot, sizeof(a.lrot));
		skel_free(&a.s);
	}
}

/* pole_dir_set: a solve given ik_pole_dir's result for its start and unit direction to
 * the target (as ctl's swivel works it out) gives the bits of one that works it out
 * itself: poles as directions and as points, some nearly along the line (the fallback). */
static void
test_pole_dir_set(void **state)
{
	uint32_t st = 9u;
	int given = 0;

	(void)state;
	for (int k = 0; k < 400; k++) {
		struct rig a, b;
		struct ik_two_bone ja, jb;
		vec3 u;
		float d;

		rig_make(&a);
		for (int i = 0; i < NNODES; i++) {
			glm_quatv(a.lrot[i], 2.0f * rnd(&st) - 1.0f,
			    (vec3){rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f});
			glm_quat_normalize(a.lrot[i]);
		}
		ik_pose_fk(&a.s, NULL, 0, a.lrot, a.lpos, a.wrot, a.wpos);
		if (k % 2)
			arm_job(&a, &ja);
		else
			leg_job(&a, &ja);
		glm_vec3_add(a.wpos[ja.start], (vec3){rnd(&st) - 0.5f, rnd(&st) - 0.7f,
		    rnd(&st) - 0.5f}, ja.target);
		ja.pole_is_point = k % 3 == 0;
		if (ja.pole_is_point)
			glm_vec3_add(a.wpos[ja.mid], (vec3){0.0f, 0.0f, 0.3f}, ja.pole);
		glm_vec3_sub(ja.target, a.wpos[ja.start], u);
		if (k % 5 == 0 && !ja.pole_is_point)
			glm_vec3_add(u, (vec3){0.0f, 0.01f * rnd(&st), 0.0f}, ja.pole);
		d = glm_vec3_norm(u);
		glm_vec3_scale(u, 1.0f / d, u);
		b = a;
		jb = ja;
		if (ik_pole_dir(&jb, a.wpos[jb.start], u, jb.pole_dir_ws)) {
			jb.pole_dir_set = 1;
			given++;
		}
		ik_two_bone_run(&ja, &a.s, a.lrot, a.lpos, a.wrot, a.wpos, NULL);
		ik_two_bone_run(&jb, &b.s, b.lrot, b.lpos, b.wrot, b.wpos, NULL);
		assert_memory_equal(a.wrot, b.wrot, sizeof(a.wrot));
		assert_memory_equal(a.wpos, b.wpos, sizeof(a.wpos));
		assert_memory_equal(a.lrot, b.lrot, sizeof(a.lrot));
		skel_free(&a.s);
	}
	assert_true(given > 300);
}

/* ik_pole_dir_alone: where it says the pole suffices, ik_pole_dir gives its bits whatever
 * pole_fallback holds; where it says not, ik_pole_dir fades the fallback in (its result
 * moves with it).  Both kinds of case occur. */
static void
test_pole_dir_alone(void **state)
{
	uint32_t st = 13u;
	int alone = 0, not_alone = 0;

	(void)state;
	for (int k = 0; k < 2000; k++) {
		struct ik_two_bone job;
		vec3 s = {rnd(&st), rnd(&st), rnd(&st)}, u, a, b, c;
		float n;

		memset(&job, 0, sizeof(job));
		job.pole_is_point = k % 2;
		glm_vec3_copy((vec3){rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f}, u);
		n = glm_vec3_norm(u);
		glm_vec3_scale(u, 1.0f / n, u);
		/* a pole near the line one time in three */
		glm_vec3_copy((vec3){rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f}, job.pole);
		if (k % 3 == 0)
			glm_vec3_muladds(u, 20.0f, job.pole);
		if (job.pole_is_point)
			glm_vec3_add(job.pole, s, job.pole);
		glm_vec3_copy((vec3){0.0f, -1.0f, 0.0f}, job.pole_fallback);
		ik_pole_dir(&job, s, u, b);
		if (ik_pole_dir_alone(&job, s, u, a)) {
			alone++;
			assert_memory_equal(a, b, sizeof(a));
			glm_vec3_copy((vec3){NAN, 5.0f, NAN}, job.pole_fallback);
			ik_pole_dir(&job, s, u, c);
			assert_memory_equal(b, c, sizeof(b));
		} else {
			not_alone++;
			glm_vec3_copy((vec3){1.0f, 0.0f, 0.0f}, job.pole_fallback);
			ik_pole_dir(&job, s, u, c);
			if (fabsf(u[0]) < 0.9f)
				assert_true(memcmp(b, c, sizeof(b)) != 0);
		}
	}
	assert_true(alone > 100 && not_alone > 100);
}

/* The solve's FK over the run of nodes init found (sub_end) gives the bits of the node by
 * node search; a sub-tree that is not one run (a skeleton not in depth-first order) is
 * found node by node, and validate refuses a sub_end that does not match. */
static void
test_subtree_run(void **state)
{
	uint32_t st = 3u;

	(void)state;
	for (int k = 0; k < 200; k++) {
		struct rig a, b;
		struct ik_two_bone ja, jb;
		vec3 t;

		rig_make(&a);
		rig_make(&b);
		if (k % 2) {
			arm_job(&a, &ja);
			assert_int_equal(ja.sub_end, FINGER + 1);
		} else {
			leg_job(&a, &ja);
			assert_int_equal(ja.sub_end, TOE + 1);
		}
		jb = ja;
		jb.sub_end = 0;
		assert_int_equal(ik_two_bone_validate(&jb, &a.s), GP_OK);
		glm_vec3_copy((vec3){rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f}, t);
		glm_vec3_add(a.wpos[ja.start], t, ja.target);
		glm_vec3_copy(ja.target, jb.target);
		ik_two_bone_run(&ja, &a.s, a.lrot, a.lpos, a.wrot, a.wpos, NULL);
		ik_two_bone_run(&jb, &b.s, b.lrot, b.lpos, b.wrot, b.wpos, NULL);
		assert_memory_equal(a.wrot, b.wrot, sizeof(a.wrot));
		assert_memory_equal(a.wpos, b.wpos, sizeof(a.wpos));
		assert_memory_equal(a.lrot, b.lrot, sizeof(a.lrot));
		ja.sub_end--;
		assert_int_equal(ik_two_bone_validate(&ja, &a.s), GP_EINVAL);
		skel_free(&a.s);
		skel_free(&b.s);
	}
	{
		/* 0 root, 1 upleg, 2 arm (root's), 3 leg (upleg's), 4 foot, 5 toe: the leg's
		 * sub-tree {1, 3, 4, 5} is split by the arm */
		static const int par[6] = {-1, 0, 0, 1, 3, 4};
		static const float off[6][3] = {
			{0.0f, 1.0f, 0.0f}, {0.1f, -0.05f, 0.0f}, {-0.2f, 0.45f, 0.0f},
			{0.0f, -0.45f, 0.0f}, {0.0f, -0.42f, 0.0f}, {0.0f, -0.05f, 0.12f},
		};
		struct skel s;
		versor lrot[6], wrot[6], wrot2[6], id;
		vec3 lpos[6], wpos[6], wpos2[6];
		struct ik_two_bone job;

		assert_int_equal(skel_alloc(&s, 6), GP_OK);
		for (int i = 0; i < 6; i++) {
			s.parent[i] = par[i];
			glm_vec3_copy((float *)off[i], s.offset[i]);
			glm_vec3_copy((float *)off[i], lpos[i]);
			glm_quat_identity(lrot[i]);
		}
		skel_fk(&s, 0, lrot, lpos, wrot, wpos);
		glm_quat_identity(id);
		assert_int_equal(ik_two_bone_init(&job, &s, 1, 3, 4, IK_LEG, wrot, wpos, id),
		    GP_OK);
		assert_int_equal(job.sub_end, 0);
		assert_int_equal(ik_two_bone_validate(&job, &s), GP_OK);
		glm_vec3_add(wpos[4], (vec3){0.05f, 0.2f, 0.1f}, job.target);
		ik_two_bone_run(&job, &s, lrot, lpos, wrot, wpos, NULL);
		skel_fk(&s, 0, lrot, lpos, wrot2, wpos2);
		for (int i = 0; i < 6; i++)
			assert_true(glm_vec3_distance(wpos[i], wpos2[i]) < 1e-5f);
		assert_true(glm_vec3_distance(wpos[4], job.target) < 1e-4f);
		skel_free(&s);
	}
}

/* The same bits in n floats, any NaN equal to any NaN (which NaN comes out depends on
 * the order a compiler gives commutative operands). */
static void
assert_same(const float *a, const float *b, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!(isnan(a[i]) && isnan(b[i])))
			assert_memory_equal(&a[i], &b[i], sizeof(float));
}

/* The SSE2 solve against the plain one, bit for bit in every output: random poses and
 * targets (inside, beyond and short of reach, at the start joint, NaN), poles as
 * directions and points (along the line too, for the fallback), weights, wrist rules. */
static void
test_run_matches_reference(void **state)
{
	uint32_t st = 21u;

	(void)state;
	for (int k = 0; k < 20000; k++) {
		struct rig a, b;
		struct ik_two_bone job;
		struct ik_result ra, rb;
		float sc = k % 7 == 0 ? 0.02f : k % 7 == 1 ? 3.0f : 1.0f;

		rig_make(&a);
		for (int i = 0; i < NNODES; i++) {
			vec3 ax = {rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f};

			glm_vec3_normalize(ax);
			glm_quatv(a.lrot[i], 2.0f * (rnd(&st) - 0.5f), ax);
		}
		skel_fk(&a.s, 0, a.lrot, a.lpos, a.wrot, a.wpos);
		if (k % 2)
			arm_job(&a, &job);
		else
			leg_job(&a, &job);
		if (k % 10 == 4) {
			versor id;

			/* the end joint's parent is not the mid joint: the toe on the leg */
			glm_quat_identity(id);
			assert_int_equal(ik_two_bone_init(&job, &a.s, UPLEG, LEG, TOE, IK_LEG,
			    a.wrot, a.wpos, id), GP_OK);
		}
		glm_vec3_copy((vec3){sc * (rnd(&st) - 0.5f), sc * (rnd(&st) - 0.5f),
		    sc * (rnd(&st) - 0.5f)}, job.target);
		glm_vec3_add(a.wpos[job.start], job.target, job.target);
		if (k % 11 == 0)
			glm_vec3_copy(a.wpos[job.start], job.target);
		if (k % 97 == 0)
			job.target[1] = NAN;
		if (k % 5 == 0) {
			job.pole_is_point = 1;
			glm_vec3_copy((vec3){rnd(&st), rnd(&st), rnd(&st)}, job.pole);
		} else if (k % 5 == 1) {
			/* the pole along the start-target line: the fallback fades in */
			glm_vec3_sub(job.target, a.wpos[job.start], job.pole);
			job.pole[0] += 0.05f * (rnd(&st) - 0.5f);
		}
		job.weight = k % 4 == 0 ? rnd(&st) : 1.0f;
		job.soften = k % 3 == 0 ? 1.0f : 0.9f;
		job.min_cos = k % 4 == 1 ? 0.8f : k % 4 == 2 ? 0.95f : 1.0f;
		job.wrist = k % 3;
		glm_quatv(job.wrist_ws, rnd(&st), (vec3){0.0f, 1.0f, 0.0f});
		b = a;
		ik_two_bone_run(&job, &a.s, a.lrot, a.lpos, a.wrot, a.wpos, &ra);
		ik_two_bone_run_ref(&job, &b.s, b.lrot, b.lpos, b.wrot, b.wpos, &rb);
		assert_same(a.lrot[0], b.lrot[0], sizeof(a.lrot) / sizeof(float));
		assert_same(a.wrot[0], b.wrot[0], sizeof(a.wrot) / sizeof(float));
		assert_same(a.wpos[0], b.wpos[0], sizeof(a.wpos) / sizeof(float));
		assert_int_equal(ra.reached, rb.reached);
		assert_same(&ra.reach, &rb.reach, 1);
		skel_free(&a.s);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_validity),
		cmocka_unit_test(test_reach_leg),
		cmocka_unit_test(test_reach_arm),
		cmocka_unit_test(test_unreachable),
		cmocka_unit_test(test_one_way),
		cmocka_unit_test(test_pole),
		cmocka_unit_test(test_soften_continuity),
		cmocka_unit_test(test_reached_flag),
		cmocka_unit_test(test_wrist),
		cmocka_unit_test(test_degenerate),
		cmocka_unit_test(test_pose_fk),
		cmocka_unit_test(test_pole_crossing),
		cmocka_unit_test(test_fold_limit),
		cmocka_unit_test(test_subtree_run),
		cmocka_unit_test(test_start_pos_fk),
		cmocka_unit_test(test_pole_dir_set),
		cmocka_unit_test(test_pole_dir_alone),
		cmocka_unit_test(test_run_matches_reference),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
