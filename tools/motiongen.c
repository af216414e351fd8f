/* SPDX-License-Identifier: MIT */
/* motiongen.c - makes the default character, its five key postures, its six clips
 * (docs/design.md §5) and the punches and kicks of the gesture rows (glovepup.conf(5)) from
 * the readable descriptions below.  `make motions` runs it into data/.
 *
 * Everything is described in the control frame (x right, y up, z forward, metres) as a
 * few body parameters per frame: pelvis position and orientation, spine, neck and head
 * angles, where each foot is and how far its heel is raised, and arm angles.  pose_solve
 * turns them into joint rotations; the legs are solved by analytic two-bone IK, so a
 * planted foot stays exactly where the description puts it.  bvh_save writes standard
 * right-handed Y-up BVH (it mirrors x back, so the character's right is BVH -x).
 * The output depends only on this file: no clock, no randomness, fixed formatting. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cglm/cglm.h>

#include "core/format/bvh.h"
#include "core/base/err.h"
#include "core/model/skel.h"

#define FPS 60.0              /* frames per second of every clip */
#define MAX_DEFS 80
#define LEFT 0
#define RIGHT 1

/* Skeleton proportions (metres) for a 1.70 m adult; the rest pose is an A-pose with the
 * arms ARM_OUT from vertical, straight legs, feet flat and parallel, facing +z. */
#define HIP_Y 0.95f           /* pelvis (Hips) above the floor */
#define HIP_HALF 0.09f        /* hip joint to the body's midline */
#define HIP_DROP 0.07f        /* hip joint below the pelvis */
#define THIGH 0.42f
#define SHIN 0.39f
#define ANKLE_Y (HIP_Y - HIP_DROP - THIGH - SHIN) /* 0.07 */
#define BALL_FWD 0.13f        /* ankle to the ball of the foot (ToeBase), forward */
#define BALL_Y 0.02f          /* ToeBase above the floor when the foot is flat */
#define HEEL_BACK 0.05f       /* heel behind the ankle, on the floor */
#define UPPER_ARM 0.29f
#define FOREARM 0.25f
#define ARM_OUT 20.0f         /* degrees: A-pose arm angle from vertical */

static double
deg(double d)
{
	return d * GLM_PI / 180.0;
}

/* --- curves ------------------------------------------------------------------------ */

/* Minimum-jerk ease 0 -> 1: zero velocity and acceleration at both ends. */
static float
ease(float t)
{
	if (t <= 0.0f)
		return 0.0f;
	if (t >= 1.0f)
		return 1.0f;
	return t * t * t * (10.0f + t * (-15.0f + 6.0f * t));
}

/* Half a sine over [0, 1]: 0 at both ends, leaving and arriving with speed (a foot that
 * leaves the floor or lands on it), 1 in the middle, 0 outside. */
static float
arc(float s)
{
	return s <= 0.0f || s >= 1.0f ? 0.0f : sinf((float)GLM_PI * s);
}

/* Eased value from a to b while t goes from t0 to t1 (constant outside). */
static float
ramp(float a, float b, float t0, float t1, float t)
{
	return a + (b - a) * ease((t - t0) / (t1 - t0));
}

/* A keyframed channel: values at times, eased between keys (so the curve is C2 and rests
 * at every key).  Before the first key and after the last it holds. */
struct key {
	float t, v;
};

static float
track(const struct key *k, int n, float t)
{
	if (t <= k[0].t)
		return k[0].v;
	for (int i = 1; i < n; i++)
		if (t < k[i].t)
			return ramp(k[i - 1].v, k[i].v, k[i - 1].t, k[i].t, t);
	return k[n - 1].v;
}
#define TRACK(k, t) track((k), (int)(sizeof(k) / sizeof((k)[0])), (t))

/* sin^2 bump over [0, 1]: 0 with zero slope at both ends, 1 in the middle. */
static float
bump(float s)
{
	float v;

	if (s <= 0.0f || s >= 1.0f)
		return 0.0f;
	v = sinf((float)GLM_PI * s);
	return v * v;
}

/* --- skeleton ------------------------------------------------------------------------ */

struct def {
	char name[SKEL_NAME_MAX];
	int parent;
	vec3 off;
	int end;
};

struct rig {
	struct skel sk;
	int hips, spine, neck, head;
	int clav[2], arm[2], fore[2], hand[2];
	int upleg[2], leg[2], foot[2], toe[2];
	int finger[2][5];            /* first phalanx of thumb .. pinky */
	float worst_reach;           /* largest IK miss over everything generated, metres */
};

static int
def_add(struct def *d, int *n, const char *name, int parent, float x, float y, float z)
{
	struct def *e = &d[*n];

	snprintf(e->name, sizeof(e->name), "%s", name);
	e->parent = parent;
	e->off[0] = x;
	e->off[1] = y;
	e->off[2] = z;
	e->end = 0;
	return (*n)++;
}

static void
def_end(struct def *d, int *n, int parent, vec3 off)
{
	char name[SKEL_NAME_MAX];
	int i;

	snprintf(name, sizeof(name), "%.*s_End", SKEL_NAME_MAX - 5, d[parent].name);
	i = def_add(d, n, name, parent, off[0], off[1], off[2]);
	d[i].end = 1;
}

/* A chain of three phalanges from a base offset, each along dir, plus a tip End Site. */
static int
def_finger(struct def *d, int *n, const char *side, const char *finger, int hand,
    vec3 base, vec3 dir, const float len[4])
{
	char name[SKEL_NAME_MAX];
	int first = -1, p = hand;
	vec3 off;

	glm_vec3_copy(base, off);
	for (int k = 0; k < 3; k++) {
		snprintf(name, sizeof(name), "%sHand%s%d", side, finger, k + 1);
		p = def_add(d, n, name, p, off[0], off[1], off[2]);
		if (first < 0)
			first = p;
		glm_vec3_scale(dir, len[k], off);
	}
	glm_vec3_scale(dir, len[3], off);
	def_end(d, n, p, off);
	return first;
}

/* Hand geometry: fingers continue the arm's direction d, spread along z (forward), the
 * palm facing the thigh; the thumb sits forward and points forward-down. */
static void
def_hand(struct def *d, int *n, struct rig *r, int s, const char *side, vec3 dir)
{
	static const char *names[5] = { "Thumb", "Index", "Middle", "Ring", "Pinky" };
	static const float along[5] = { 0.025f, 0.085f, 0.088f, 0.084f, 0.078f };
	static const float spread[5] = { 0.024f, 0.032f, 0.011f, -0.010f, -0.029f };
	static const float len[5][4] = {
		{ 0.040f, 0.032f, 0.026f, 0.022f }, { 0.040f, 0.024f, 0.020f, 0.018f },
		{ 0.044f, 0.027f, 0.021f, 0.019f }, { 0.041f, 0.026f, 0.020f, 0.018f },
		{ 0.032f, 0.020f, 0.017f, 0.016f },
	};
	float sx = s == RIGHT ? 1.0f : -1.0f;
	vec3 palm = { -sx * cosf((float)deg(ARM_OUT)), -sinf((float)deg(ARM_OUT)), 0.0f };
	vec3 thumb_dir = { 0.0f, 0.0f, 0.8f };

	glm_vec3_muladds(dir, 0.6f, thumb_dir);
	glm_vec3_normalize(thumb_dir);
	for (int f = 0; f < 5; f++) {
		vec3 base = { 0.0f, 0.0f, spread[f] };

		glm_vec3_muladds(dir, along[f], base);
		if (f == 0)
			glm_vec3_muladds(palm, 0.012f, base);
		r->finger[s][f] = def_finger(d, n, side, names[f], r->hand[s], base,
		    f == 0 ? thumb_dir : dir, len[f]);
	}
}

static void
def_side(struct def *d, int *n, struct rig *r, int s)
{
	const char *side = s == RIGHT ? "Right" : "Left";
	float sx = s == RIGHT ? 1.0f : -1.0f;
	vec3 dir = { sx * sinf((float)deg(ARM_OUT)), -cosf((float)deg(ARM_OUT)), 0.0f };
	char name[SKEL_NAME_MAX];

	snprintf(name, sizeof(name), "%sShoulder", side);
	r->clav[s] = def_add(d, n, name, r->spine, sx * 0.02f, 0.33f, 0.0f);
	snprintf(name, sizeof(name), "%sArm", side);
	r->arm[s] = def_add(d, n, name, r->clav[s], sx * 0.17f, 0.02f, 0.0f);
	snprintf(name, sizeof(name), "%sForeArm", side);
	r->fore[s] = def_add(d, n, name, r->arm[s], dir[0] * UPPER_ARM, dir[1] * UPPER_ARM, 0.0f);
	snprintf(name, sizeof(name), "%sHand", side);
	r->hand[s] = def_add(d, n, name, r->fore[s], dir[0] * FOREARM, dir[1] * FOREARM, 0.0f);
	def_hand(d, n, r, s, side, dir);
}

static void
def_leg(struct def *d, int *n, struct rig *r, int s)
{
	const char *side = s == RIGHT ? "Right" : "Left";
	float sx = s == RIGHT ? 1.0f : -1.0f;
	char name[SKEL_NAME_MAX];
	vec3 tip = { 0.0f, -BALL_Y, 0.06f };

	snprintf(name, sizeof(name), "%sUpLeg", side);
	r->upleg[s] = def_add(d, n, name, r->hips, sx * HIP_HALF, -HIP_DROP, 0.0f);
	snprintf(name, sizeof(name), "%sLeg", side);
	r->leg[s] = def_add(d, n, name, r->upleg[s], 0.0f, -THIGH, 0.0f);
	snprintf(name, sizeof(name), "%sFoot", side);
	r->foot[s] = def_add(d, n, name, r->leg[s], 0.0f, -SHIN, 0.0f);
	snprintf(name, sizeof(name), "%sToeBase", side);
	r->toe[s] = def_add(d, n, name, r->foot[s], 0.0f, BALL_Y - ANKLE_Y, BALL_FWD);
	def_end(d, n, r->toe[s], tip);
}

/* 50 joints: 20 body joints and 15 finger joints per hand; End Sites at the head top, the
 * toe tips and the finger tips.  Parents precede children (depth-first file order). */
static int
rig_build(struct rig *r)
{
	struct def d[MAX_DEFS];
	vec3 head_top = { 0.0f, 0.13f, 0.0f };
	int n = 0, rc;

	memset(r, 0, sizeof(*r));
	r->hips = def_add(d, &n, "Hips", -1, 0.0f, HIP_Y, 0.0f);
	r->spine = def_add(d, &n, "Spine", r->hips, 0.0f, 0.12f, 0.0f);
	r->neck = def_add(d, &n, "Neck", r->spine, 0.0f, 0.40f, 0.0f);
	r->head = def_add(d, &n, "Head", r->neck, 0.0f, 0.10f, 0.01f);
	def_end(d, &n, r->head, head_top);
	def_side(d, &n, r, LEFT);
	def_side(d, &n, r, RIGHT);
	def_leg(d, &n, r, LEFT);
	def_leg(d, &n, r, RIGHT);
	rc = skel_alloc(&r->sk, n);
	if (rc != GP_OK)
		return rc;
	for (int i = 0; i < n; i++) {
		r->sk.parent[i] = d[i].parent;
		r->sk.is_end[i] = (unsigned char)d[i].end;
		memcpy(r->sk.name[i], d[i].name, SKEL_NAME_MAX);
		glm_vec3_copy(d[i].off, r->sk.offset[i]);
	}
	return GP_OK;
}

/* --- pose description and solving ---------------------------------------------------- */

/* A foot: where the ball of the foot would be with the foot flat (x, y, z) and how far the
 * heel is raised (pitch, degrees).  pitch > 0 rolls the foot about the ball (toes stay on
 * the ball's level); pitch < 0 lifts the toes, rolling about the heel.  A planted foot
 * keeps x, y, z fixed. */
struct foot_pose {
	float x, y, z, pitch;
};

/* An arm in the torso's frame, degrees: swing forward, spread out from the A-pose (negative
 * brings the arm in), elbow flexion, shoulder shrug. */
struct arm_pose {
	float swing, spread, elbow, shrug;
};

/* Angles in degrees: turn = to the right, bend = forward, lean = to the right. */
struct orient {
	float turn, bend, lean;
};

struct pose {
	vec3 pelvis;                 /* Hips position */
	struct orient hips, spine, neck, head;
	struct foot_pose foot[2];
	struct arm_pose arm[2];
	float curl;                  /* relaxed finger curl per joint, degrees */
	float knee_up[2];            /* per leg: how far the knee's pole turns from forward
	                              * toward up (a leg kicked out level keeps its knee up) */
};

static void
quat_axis(versor q, double angle_deg, float x, float y, float z)
{
	vec3 a = { x, y, z };

	glm_quatv(q, (float)deg(angle_deg), a);
}

/* turn about +y, then bend about +x (which tips +y toward +z), then lean about -z (which
 * tips +y toward +x): R = Ry(turn) Rx(bend) Rz(-lean). */
static void
orient_quat(const struct orient *o, versor q)
{
	versor a, b, c, t;

	quat_axis(a, o->turn, 0, 1, 0);
	quat_axis(b, o->bend, 1, 0, 0);
	quat_axis(c, -o->lean, 0, 0, 1);
	glm_quat_mul(a, b, t);
	glm_quat_mul(t, c, q);
}

/* World ankle position and foot/toe world rotations from a foot description. */
static void
foot_place(const struct foot_pose *f, vec3 ankle, versor qfoot, versor qtoe)
{
	vec3 pivot = { f->x, f->y, f->z }, arm;

	quat_axis(qfoot, f->pitch, 1, 0, 0);
	if (f->pitch >= 0.0f) {
		/* about the ball: the ankle sits behind and above it */
		glm_vec3_copy((vec3){ 0.0f, ANKLE_Y - BALL_Y, -BALL_FWD }, arm);
		glm_quat_identity(qtoe);
	} else {
		/* about the heel, which is on the ball's flat level minus BALL_Y */
		pivot[1] -= BALL_Y;
		pivot[2] -= BALL_FWD + HEEL_BACK;
		glm_vec3_copy((vec3){ 0.0f, ANKLE_Y, HEEL_BACK }, arm);
		glm_quat_copy(qfoot, qtoe);
	}
	glm_quat_rotatev(qfoot, arm, arm);
	glm_vec3_add(pivot, arm, ankle);
}

/* Two-bone leg IK.  The knee lies in the plane of hip->ankle and the pole (forward, a little
 * outward), so knees bend forward.  Both bones share the plane normal as their x axis, so
 * the knee is a pure hinge.  An out-of-reach ankle is recorded in r->worst_reach (the
 * generator refuses such descriptions) and the leg is straightened toward it. */
static void
leg_solve(struct rig *r, const vec3 hip, const vec3 ankle, const vec3 pole,
    versor qthigh, versor qshin)
{
	vec3 d, dn, p, k, b1, b2, nrm, z1, z2;
	float len, cosa, sina, reach = THIGH + SHIN;
	mat3 m;

	glm_vec3_sub((float *)ankle, (float *)hip, d);
	len = glm_vec3_norm(d);
	glm_vec3_scale(d, 1.0f / len, dn);
	if (len > reach) {
		if (len - reach > r->worst_reach)
			r->worst_reach = len - reach;
		len = reach;
	}
	/* law of cosines: angle at the hip between hip->ankle and the thigh */
	cosa = (THIGH * THIGH + len * len - SHIN * SHIN) / (2.0f * THIGH * len);
	cosa = glm_clamp(cosa, -1.0f, 1.0f);
	sina = sqrtf(1.0f - cosa * cosa);
	glm_vec3_copy((float *)pole, p);
	glm_vec3_muladds(dn, -glm_vec3_dot(p, dn), p);
	glm_vec3_normalize(p);
	glm_vec3_scale(dn, THIGH * cosa, k);
	glm_vec3_muladds(p, THIGH * sina, k);
	glm_vec3_scale(k, 1.0f / THIGH, b1);
	glm_vec3_scale(dn, len, b2);
	glm_vec3_sub(b2, k, b2);
	glm_vec3_normalize(b2);
	glm_vec3_cross(p, dn, nrm);
	glm_vec3_normalize(nrm);
	/* columns: images of the rest axes x (hinge), y (= -bone), z */
	glm_vec3_negate(b1);
	glm_vec3_negate(b2);
	glm_vec3_cross(nrm, b1, z1);
	glm_vec3_cross(nrm, b2, z2);
	glm_vec3_copy(nrm, m[0]);
	glm_vec3_copy(b1, m[1]);
	glm_vec3_copy(z1, m[2]);
	glm_mat3_quat(m, qthigh);
	glm_vec3_copy(b2, m[1]);
	glm_vec3_copy(z2, m[2]);
	glm_mat3_quat(m, qshin);
}

/* local = inverse(parent world) * world */
static void
quat_local(versor parent, versor world, versor local)
{
	versor inv;

	glm_quat_conjugate(parent, inv);
	glm_quat_mul(inv, world, local);
	glm_quat_normalize(local);
}

static void
legs_solve(struct rig *r, const struct pose *p, versor qhips, versor *lrot)
{
	for (int s = 0; s < 2; s++) {
		float sx = s == RIGHT ? 1.0f : -1.0f;
		vec3 hip, ankle, pole = { 0.12f * sx, 0.0f + p->knee_up[s], 1.0f };
		versor qfoot, qtoe, qthigh, qshin, turn;

		glm_quat_rotatev(qhips, r->sk.offset[r->upleg[s]], hip);
		glm_vec3_add(hip, (float *)p->pelvis, hip);
		foot_place(&p->foot[s], ankle, qfoot, qtoe);
		/* knees follow the pelvis heading */
		quat_axis(turn, p->hips.turn, 0, 1, 0);
		glm_quat_rotatev(turn, pole, pole);
		leg_solve(r, hip, ankle, pole, qthigh, qshin);
		quat_local(qhips, qthigh, lrot[r->upleg[s]]);
		quat_local(qthigh, qshin, lrot[r->leg[s]]);
		quat_local(qshin, qfoot, lrot[r->foot[s]]);
		quat_local(qfoot, qtoe, lrot[r->toe[s]]);
	}
}

/* Arm angles act in the clavicle's frame on the A-pose direction: spread about z first
 * (frontal plane), then swing about x (sagittal plane); the elbow flexes the forearm toward
 * the upper arm's forward side, about d x z where d is the rest arm direction. */
static void
arms_solve(const struct rig *r, const struct pose *p, versor *lrot)
{
	for (int s = 0; s < 2; s++) {
		const struct arm_pose *a = &p->arm[s];
		float sx = s == RIGHT ? 1.0f : -1.0f;
		vec3 dir = { sx * sinf((float)deg(ARM_OUT)), -cosf((float)deg(ARM_OUT)), 0.0f };
		vec3 hinge, fwd = { 0.0f, 0.0f, 1.0f };
		versor sw, sp;

		quat_axis(lrot[r->clav[s]], sx * a->shrug, 0, 0, 1);
		quat_axis(sw, -a->swing, 1, 0, 0);
		quat_axis(sp, sx * a->spread, 0, 0, 1);
		glm_quat_mul(sw, sp, lrot[r->arm[s]]);
		glm_vec3_cross(dir, fwd, hinge);
		glm_quatv(lrot[r->fore[s]], (float)deg(a->elbow), hinge);
		/* fingers curl toward the palm, which faces the body: about -sx z */
		for (int f = 1; f < 5; f++)
			for (int k = 0; k < 3; k++)
				quat_axis(lrot[r->finger[s][f] + k], -sx * p->curl, 0, 0, 1);
	}
}

/* Local rotations (lrot) and translations (lpos) for every node from a description. */
static void
pose_solve(struct rig *r, const struct pose *p, versor *lrot, vec3 *lpos)
{
	versor qhips;

	for (int i = 0; i < r->sk.n; i++) {
		glm_quat_identity(lrot[i]);
		glm_vec3_copy(r->sk.offset[i], lpos[i]);
	}
	glm_vec3_copy((float *)p->pelvis, lpos[r->hips]);
	orient_quat(&p->hips, qhips);
	glm_quat_copy(qhips, lrot[r->hips]);
	orient_quat(&p->spine, lrot[r->spine]);
	orient_quat(&p->neck, lrot[r->neck]);
	orient_quat(&p->head, lrot[r->head]);
	legs_solve(r, p, qhips, lrot);
	arms_solve(r, p, lrot);
}

/* --- descriptions ---------------------------------------------------------------------- */

/* Flat foot on the floor at its rest place, shifted by (dx, dz). */
static void
foot_rest(struct foot_pose *f, int s, float dx, float dz)
{
	f->x = (s == RIGHT ? HIP_HALF : -HIP_HALF) + dx;
	f->y = BALL_Y;
	f->z = BALL_FWD + dz;
	f->pitch = 0.0f;
}

/* Relaxed standing: soft knees, arms hanging close to the body, elbows and fingers
 * slightly bent.  Every clip starts and ends here; it is also the neutral posture. */
static void
pose_stand(struct pose *p)
{
	memset(p, 0, sizeof(*p));
	p->pelvis[1] = HIP_Y - 0.005f;
	for (int s = 0; s < 2; s++) {
		foot_rest(&p->foot[s], s, 0.0f, 0.0f);
		p->arm[s].spread = -12.0f;
		p->arm[s].elbow = 12.0f;
	}
	p->curl = 10.0f;
}

static void
posture_neutral(struct pose *p)
{
	pose_stand(p);
}

/* Bend forward from the hips and the spine; the pelvis goes back to keep the weight over
 * the feet, and the neck lifts the face. */
static void
posture_bend_front(struct pose *p)
{
	pose_stand(p);
	p->pelvis[1] = HIP_Y - 0.03f;
	p->pelvis[2] = -0.08f;
	p->hips.bend = 25.0f;
	p->spine.bend = 25.0f;
	p->neck.bend = -15.0f;
	p->head.bend = -5.0f;
	for (int s = 0; s < 2; s++) {
		p->arm[s].swing = 45.0f;   /* hanging nearly straight down from the bent chest */
		p->arm[s].elbow = 20.0f;
	}
}

static void
posture_bend_back(struct pose *p)
{
	pose_stand(p);
	p->pelvis[1] = HIP_Y - 0.02f;
	p->pelvis[2] = 0.06f;
	p->hips.bend = -10.0f;
	p->spine.bend = -22.0f;
	p->neck.bend = -8.0f;
	p->head.bend = 5.0f;
	for (int s = 0; s < 2; s++) {
		p->arm[s].swing = -25.0f;
		p->arm[s].spread = -5.0f;
	}
}

/* Side bend toward side s; the pelvis shifts the other way for balance, the head stays
 * nearly upright. */
static void
posture_tilt(struct pose *p, int s)
{
	float sx = s == RIGHT ? 1.0f : -1.0f;

	pose_stand(p);
	p->pelvis[0] = -sx * 0.05f;
	p->pelvis[1] = HIP_Y - 0.015f;
	p->hips.lean = sx * 6.0f;
	p->spine.lean = sx * 28.0f;
	p->neck.lean = -sx * 10.0f;
	/* the arms keep hanging: spread turns them back by most of the torso's lean */
	p->arm[s].spread = -12.0f + 0.9f * (p->hips.lean + p->spine.lean) * sx;
	p->arm[1 - s].spread = -12.0f - 0.9f * (p->hips.lean + p->spine.lean) * sx;
}

static void
posture_tilt_right(struct pose *p)
{
	posture_tilt(p, RIGHT);
}

static void
posture_tilt_left(struct pose *p)
{
	posture_tilt(p, LEFT);
}

/* Walk, one cycle.  Gait phase phi in [0, 1): the right heel strikes at 0, the left at 0.5;
 * each foot is on the floor for 51% of the cycle (heel pivot, flat, heel rise about the
 * ball) and swings for 49% (a cubic travel of one stride from still to landing at
 * WALK_LAND; the ball leaves and lands on half-sine arcs, 1.4 cm up at mid-swing).  The
 * figures are issue 27's gait of motion capture (make motion-report measures them on
 * the replayed walk): the least knee flexion in stance 12 degrees (the pelvis high at
 * mid-stance), double support 12%, toe clearance 1.4 cm, stride 1.47 leg lengths, 107
 * steps a minute.  The pelvis advances at constant speed, bobs twice per cycle (5 cm,
 * lowest at each heel strike, as in the capture's 4.4 cm), sways over
 * the stance foot, turns with the swinging leg; the chest counter-turns, the head faces
 * forward, the arms swing against the legs.  Frames cover phi in [PHI0, PHI0 + 1], so
 * both swings lie inside the clip and the last frame is frame 0 moved one stride forward:
 * the loop is seamless (before, the clip ended a frame short and the planted foot slid
 * back 1.8 cm at every wrap). */
#define WALK_FRAMES 67        /* one cycle: 1.117 s, 107 steps a minute */
#define WALK_PERIOD ((float)(WALK_FRAMES / FPS))
#define WALK_STRIDE 1.32f     /* m per cycle, 1.18 m/s */
#define WALK_PHI0 0.78f       /* frame 0: the right foot in mid-swing beside the left */
#define WALK_STANCE 0.51f
#define WALK_LIFT 0.014f      /* m the ball rises over mid-swing */
#define WALK_LIFT_EARLY 0.03f /* and more in the first half: the knee folds as the toes leave */
#define WALK_LIFT_LATE 0.02f  /* and the heel comes down onto the floor, not skimming it */
#define WALK_LAND 0.4f        /* forward speed at heel strike, in strides per swing time */
#define WALK_HIP_Y 0.9235f    /* mean pelvis height */
#define WALK_BOB 0.025f       /* half the bob: lowest at heel strike, highest at mid-stance */

static void
walk_foot(struct foot_pose *f, int s, float phi)
{
	float off = s == RIGHT ? 0.0f : 0.5f, psi = phi - off;
	float k = floorf(psi), u = psi - k;
	/* ball of the planted foot, cycle k: the ankle is 4 cm behind the pelvis at mid-stance */
	float plant = WALK_STRIDE * (k + off + 0.5f * WALK_STANCE - WALK_PHI0) - 0.04f + BALL_FWD;

	foot_rest(f, s, s == RIGHT ? -0.005f : 0.005f, 0.0f);
	if (u < WALK_STANCE) {
		float v = u / WALK_STANCE;

		f->z = plant;
		if (v < 0.15f)
			f->pitch = -12.0f * (1.0f - ease(v / 0.15f));
		else if (v > 0.55f)
			f->pitch = 35.0f * powf((v - 0.55f) / 0.45f, 2.0f);
	} else {
		float sw = (u - WALK_STANCE) / (1.0f - WALK_STANCE);

		/* off the floor briskly, lowest over mid-swing, no lingering above the landing */
		f->z = plant + WALK_STRIDE * sw * sw * (3.0f - WALK_LAND + (WALK_LAND - 2.0f) * sw);
		f->y = BALL_Y + WALK_LIFT * powf(bump(sw), 0.3f) + WALK_LIFT_EARLY * arc(sw / 0.5f) +
		    WALK_LIFT_LATE * arc((sw - 0.6f) / 0.4f);
		f->pitch = 35.0f + (-12.0f - 35.0f) * ease(sw);
	}
}

static void
walk_pose(struct pose *p, float phi)
{
	float c1 = cosf(2.0f * (float)GLM_PI * phi);
	float sway = sinf(2.0f * (float)GLM_PI * (phi - 0.05f));
	float bob = cosf(4.0f * (float)GLM_PI * phi);
	float arm = cosf(2.0f * (float)GLM_PI * (phi - 0.04f));

	pose_stand(p);
	p->pelvis[0] = 0.02f * sway;
	p->pelvis[1] = WALK_HIP_Y - WALK_BOB * bob;
	p->pelvis[2] = WALK_STRIDE * (phi - WALK_PHI0);
	p->hips.turn = -5.0f * c1;        /* the right hip leads at right heel strike */
	p->hips.lean = 3.0f * sway;       /* the swing side drops */
	p->hips.bend = 3.0f;
	p->spine.turn = 8.0f * c1;        /* shoulders turn against the hips */
	p->spine.lean = -3.0f * sway;
	p->spine.bend = 3.0f;
	p->neck.turn = -3.0f * c1;
	p->neck.bend = -5.0f;
	/* right arm forward when the left leg is (phi 0.5), with a small lag */
	p->arm[RIGHT].swing = -18.0f * arm;
	p->arm[LEFT].swing = 18.0f * arm;
	for (int s = 0; s < 2; s++) {
		p->arm[s].spread = -11.0f;
		p->arm[s].elbow = 20.0f + 0.5f * p->arm[s].swing;
		walk_foot(&p->foot[s], s, phi);
	}
}

/* Jump in place: crouch with arms back, push off with constant acceleration onto the toes,
 * ballistic flight (g = 9.81) with the legs tucked, land on the toes of both feet,
 * absorb with bent knees, stand up.  The pelvis height is continuous in position and
 * velocity through take-off and landing. */
#define G 9.81f
#define JUMP_CROUCH_Y 0.74f
#define JUMP_TAKEOFF_Y 0.98f
#define JUMP_LAND_Y 0.95f
#define JUMP_RISE 0.20f       /* pelvis rise above take-off, m */
#define JUMP_T_PUSH 0.40f     /* end of the crouch */
#define JUMP_T_ABSORB 0.20f   /* s from touch-down to the lowest point */

struct jump_times {
	float v0, t_off, t_land, v_land, y_low, t_low;
};

static void
jump_times(struct jump_times *j)
{
	float a, b, c;

	j->v0 = sqrtf(2.0f * G * JUMP_RISE);
	/* push: from rest at the crouch to v0 at take-off, constant acceleration */
	j->t_off = JUMP_T_PUSH + 2.0f * (JUMP_TAKEOFF_Y - JUMP_CROUCH_Y) / j->v0;
	/* flight: y = takeoff + v0 t - g t^2 / 2 reaches the landing height */
	a = 0.5f * G;
	b = -j->v0;
	c = JUMP_LAND_Y - JUMP_TAKEOFF_Y;
	j->t_land = j->t_off + (-b + sqrtf(b * b - 4.0f * a * c)) / (2.0f * a);
	j->v_land = j->v0 - G * (j->t_land - j->t_off);
	/* absorb: constant deceleration to rest */
	j->y_low = JUMP_LAND_Y + 0.5f * j->v_land * JUMP_T_ABSORB;
	j->t_low = j->t_land + JUMP_T_ABSORB;
}

static float
jump_height(const struct jump_times *j, float t)
{
	float d;

	if (t < JUMP_T_PUSH)
		return ramp(HIP_Y - 0.005f, JUMP_CROUCH_Y, 0.0f, JUMP_T_PUSH, t);
	if (t < j->t_off) {
		d = t - JUMP_T_PUSH;
		return JUMP_CROUCH_Y + 0.5f * (j->v0 / (j->t_off - JUMP_T_PUSH)) * d * d;
	}
	if (t < j->t_land) {
		d = t - j->t_off;
		return JUMP_TAKEOFF_Y + j->v0 * d - 0.5f * G * d * d;
	}
	if (t < j->t_low) {
		d = j->t_low - t;  /* mirror of a push: at rest at t_low */
		return j->y_low - 0.5f * (j->v_land / JUMP_T_ABSORB) * d * d;
	}
	return ramp(j->y_low, HIP_Y - 0.005f, j->t_low, j->t_low + 0.6f, t);
}

static void
jump_pose(struct pose *p, float t)
{
	static const struct key bend[] = { { 0.0f, 0.0f }, { 0.40f, 28.0f }, { 0.62f, 0.0f },
		{ 0.95f, 2.0f }, { 1.22f, 24.0f }, { 1.75f, 0.0f } };
	static const struct key swing[] = { { 0.0f, 0.0f }, { 0.38f, -28.0f }, { 0.75f, 60.0f },
		{ 1.05f, 30.0f }, { 1.30f, 15.0f }, { 1.85f, 0.0f } };
	static const struct key back[] = { { 0.0f, 0.0f }, { 0.40f, -0.05f }, { 0.62f, 0.0f },
		{ 1.0f, 0.0f }, { 1.22f, -0.05f }, { 1.75f, 0.0f } };
	struct jump_times j;

	jump_times(&j);
	pose_stand(p);
	p->pelvis[1] = jump_height(&j, t);
	p->pelvis[2] = TRACK(back, t);
	p->hips.bend = TRACK(bend, t);
	p->spine.bend = 0.5f * TRACK(bend, t);
	p->neck.bend = -0.6f * TRACK(bend, t);
	for (int s = 0; s < 2; s++) {
		struct foot_pose *f = &p->foot[s];
		float fl = (t - j.t_off) / (j.t_land - j.t_off);

		p->arm[s].swing = TRACK(swing, t);
		p->arm[s].elbow = 15.0f + 0.25f * fabsf(p->arm[s].swing);
		p->arm[s].spread = -8.0f;
		if (t < JUMP_T_PUSH)
			continue;
		if (t < j.t_off) {
			/* heel rises about the planted ball during the push */
			float u = (t - JUMP_T_PUSH) / (j.t_off - JUMP_T_PUSH);

			f->pitch = 45.0f * u * u;
		} else if (t < j.t_land) {
			/* airborne: the feet follow the pelvis, tucked up by 10 cm at the apex */
			f->y = BALL_Y + p->pelvis[1] - JUMP_TAKEOFF_Y + 0.10f * bump(fl);
			f->pitch = 45.0f + (25.0f - 45.0f) * ease(fl);
		} else {
			f->pitch = ramp(25.0f, 0.0f, j.t_land, j.t_land + 0.12f, t);
		}
	}
}

/* Duck: drop the pelvis by 37 cm into a squat, hips back, chest forward, head tucked, arms
 * forward for balance; hold; stand up.  Feet stay flat. */
static void
duck_pose(struct pose *p, float t)
{
	static const struct key y[] = { { 0.0f, HIP_Y - 0.005f }, { 0.10f, HIP_Y - 0.005f },
		{ 0.55f, 0.575f }, { 0.85f, 0.575f }, { 1.45f, HIP_Y - 0.005f } };
	static const struct key k[] = { { 0.0f, 0.0f }, { 0.10f, 0.0f }, { 0.55f, 1.0f },
		{ 0.85f, 1.0f }, { 1.45f, 0.0f } };
	float w;

	pose_stand(p);
	p->pelvis[1] = TRACK(y, t);
	w = TRACK(k, t);
	p->pelvis[2] = -0.12f * w;
	p->hips.bend = 32.0f * w;
	p->spine.bend = 22.0f * w;
	p->neck.bend = -18.0f * w;
	p->head.bend = 10.0f * w;
	for (int s = 0; s < 2; s++) {
		p->arm[s].swing = 40.0f * w;
		p->arm[s].elbow = 12.0f + 60.0f * w;
		p->arm[s].spread = -12.0f + 8.0f * w;
	}
}

/* One step by (dx, dz), leading with foot s: weight onto the other foot, lift the leading
 * foot, carry it, put it down; weight onto it; then the trailing foot follows by the same
 * step and the pelvis settles between the feet, so the clip ends in the stance it began
 * with, one step on (the next step starts from a normal stance, and nothing is left for a
 * blend to slide). */
#define STEP_DIST 0.30f
#define STEP_TIME 1.2f

static void
step_pose(struct pose *p, float t, int s, float dx, float dz)
{
	float sx = s == RIGHT ? 1.0f : -1.0f;
	/* the pelvis sideways: over the trailing foot, then over the leading one, then
	 * between them one step on; and along the step with the leading foot */
	const struct key shift[] = { { 0.0f, 0.0f }, { 0.15f, -sx * 0.05f },
		{ 0.40f, -sx * 0.05f }, { 0.65f, sx * 0.05f }, { 0.90f, sx * 0.05f },
		{ 1.15f, 0.0f } };
	const struct key go[] = { { 0.0f, 0.0f }, { 0.30f, 0.0f }, { 0.70f, 0.55f },
		{ 0.92f, 0.90f }, { 1.15f, 1.0f } };
	float s1 = (t - 0.15f) / 0.30f, s2 = (t - 0.62f) / 0.30f;
	float lift1 = bump(s1), lift2 = bump(s2), lift = lift1 + lift2;
	float back = dz < 0.0f ? 1.0f : 0.0f;
	int o = 1 - s;

	pose_stand(p);
	p->pelvis[0] = TRACK(shift, t) + dx * TRACK(go, t);
	p->pelvis[2] = dz * TRACK(go, t);
	/* the knees give a little under each swing, and more while the stance is a step wide
	 * (between the two feet landing) */
	p->pelvis[1] = HIP_Y - 0.005f - 0.015f * lift - (back > 0.0f ? 0.09f : 0.08f) * (ease(s1) - ease(s2));
	/* hike the swinging hip */
	p->hips.lean = 3.0f * (sx * lift1 - sx * lift2) * (1.0f - back);
	p->spine.lean = -4.0f * (sx * lift1 - sx * lift2) * (1.0f - back);
	p->hips.bend = 5.0f * lift * back;
	p->spine.bend = 3.0f * lift * back;
	/* each foot leaves the floor before it travels and lands before it stops */
	p->foot[s].x += dx * ease((s1 - 0.12f) / 0.76f);
	p->foot[s].z += dz * ease((s1 - 0.12f) / 0.76f);
	p->foot[s].y += 0.06f * lift1;
	p->foot[o].x += dx * ease((s2 - 0.12f) / 0.76f);
	p->foot[o].z += dz * ease((s2 - 0.12f) / 0.76f);
	p->foot[o].y += 0.05f * lift2;
	/* stepping back the ball lands first; sideways the feet stay nearly flat */
	if (back > 0.0f) {
		p->foot[s].pitch = ramp(0.0f, 12.0f, 0.15f, 0.30f, t) -
		    ramp(0.0f, 12.0f, 0.35f, 0.48f, t);
		p->foot[o].pitch = ramp(0.0f, 12.0f, 0.62f, 0.77f, t) -
		    ramp(0.0f, 12.0f, 0.82f, 0.95f, t);
	} else {
		p->foot[s].pitch = 8.0f * lift1;
		p->foot[o].pitch = 8.0f * lift2;
	}
	for (int a = 0; a < 2; a++) {
		p->arm[a].spread = -12.0f + 8.0f * lift;
		p->arm[a].swing = back > 0.0f ? 8.0f * lift : 0.0f;
	}
}

static void
step_right(struct pose *p, float t)
{
	step_pose(p, t, RIGHT, STEP_DIST, 0.0f);
}

static void
step_left(struct pose *p, float t)
{
	step_pose(p, t, LEFT, -STEP_DIST, 0.0f);
}

static void
step_back(struct pose *p, float t)
{
	step_pose(p, t, RIGHT, 0.0f, -STEP_DIST);
}

/* A foot whose ankle is at `ankle` with the given pitch: the inverse of foot_place, for a
 * foot in the air, which is easier to describe by its ankle than by its ball. */
static void
foot_ankle(struct foot_pose *f, const vec3 ankle, float pitch)
{
	vec3 got, fix;
	versor qf, qt;

	f->x = ankle[0];
	f->y = ankle[1];
	f->z = ankle[2];
	f->pitch = pitch;
	foot_place(f, got, qf, qt);
	glm_vec3_sub((float *)ankle, got, fix);
	f->x += fix[0];
	f->y += fix[1];
	f->z += fix[2];
}

/* Punch with arm s, about 1.2 s: both fists come up into a guard, then the punching fist
 * drives straight ahead at shoulder height in 0.15 s while the chest and hips turn the
 * punching shoulder forward and the other fist stays at the chin; a short hold, the fist
 * comes back to the guard, the guard drops.  The feet stay planted; the knees give a
 * little and the pelvis moves forward with the punch, so the weight follows it. */
#define PUNCH_TIME 1.2f

static void
punch_pose(struct pose *p, float t, int s)
{
	static const struct key guard[] = { { 0.0f, 0.0f }, { 0.18f, 1.0f }, { 0.80f, 1.0f },
		{ 1.15f, 0.0f } };
	static const struct key thrust[] = { { 0.0f, 0.0f }, { 0.20f, 0.0f }, { 0.35f, 1.0f },
		{ 0.47f, 1.0f }, { 0.75f, 0.0f } };
	float sx = s == RIGHT ? 1.0f : -1.0f, g = TRACK(guard, t), e = TRACK(thrust, t);
	int o = 1 - s;

	pose_stand(p);
	p->pelvis[1] = HIP_Y - 0.005f - 0.02f * g;
	p->pelvis[2] = 0.03f * e;
	/* the punching shoulder turns forward: a turn to the other side */
	p->hips.turn = -sx * 8.0f * e;
	p->spine.turn = -sx * 16.0f * e;
	p->neck.turn = sx * 20.0f * e;          /* the eyes stay on the target */
	p->spine.bend = 4.0f * g;
	p->neck.bend = -4.0f * g;
	for (int a = 0; a < 2; a++) {
		/* the guard: upper arms forward and in, forearms up, fists by the chin */
		p->arm[a].swing = 35.0f * g;
		p->arm[a].spread = -12.0f - 6.0f * g;
		p->arm[a].elbow = 12.0f + 118.0f * g;
	}
	/* the punching arm straightens level, aimed back across the turn onto the midline */
	p->arm[s].swing += (88.0f - 35.0f) * e;
	p->arm[s].spread += 14.0f * e;
	p->arm[s].elbow -= 124.0f * e;
	p->arm[s].shrug = 6.0f * e;
	p->arm[o].swing -= 8.0f * e;
	p->curl = 10.0f + 70.0f * g;
}

static void
punch_right(struct pose *p, float t)
{
	punch_pose(p, t, RIGHT);
}

static void
punch_left(struct pose *p, float t)
{
	punch_pose(p, t, LEFT);
}

/* Front kick with leg s, about 1.9 s: the weight moves over the other foot, the kicking
 * knee comes up (chamber), the leg snaps out level at hip height with the toes pulled
 * back, holds, comes back to the chamber and is put down where it started; the weight
 * returns between the feet.  The torso leans back and over the support side for balance,
 * the fists stay in a low guard.  The support foot never moves. */
#define KICK_TIME 1.9f

static void
kick_pose(struct pose *p, float t, int s)
{
	static const struct key weight[] = { { 0.0f, 0.0f }, { 0.32f, 1.0f }, { 1.45f, 1.0f },
		{ 1.85f, 0.0f } };
	static const struct key ay[] = { { 0.0f, ANKLE_Y }, { 0.30f, ANKLE_Y }, { 0.58f, 0.42f },
		{ 0.78f, 0.86f }, { 0.92f, 0.86f }, { 1.12f, 0.42f }, { 1.45f, ANKLE_Y } };
	static const struct key az[] = { { 0.0f, 0.0f }, { 0.30f, 0.0f }, { 0.58f, 0.30f },
		{ 0.78f, 0.72f }, { 0.92f, 0.72f }, { 1.12f, 0.30f }, { 1.45f, 0.0f } };
	static const struct key pitch[] = { { 0.0f, 0.0f }, { 0.30f, 0.0f }, { 0.58f, 30.0f },
		{ 0.78f, -70.0f }, { 0.92f, -70.0f }, { 1.12f, 30.0f }, { 1.45f, 0.0f } };
	static const struct key out[] = { { 0.0f, 0.0f }, { 0.58f, 0.0f }, { 0.78f, 1.0f },
		{ 0.92f, 1.0f }, { 1.12f, 0.0f } };
	float sx = s == RIGHT ? 1.0f : -1.0f, w = TRACK(weight, t), e = TRACK(out, t);
	vec3 ankle = { sx * HIP_HALF, TRACK(ay, t), TRACK(az, t) };

	pose_stand(p);
	p->pelvis[0] = -sx * 0.07f * w;
	p->pelvis[1] = HIP_Y - 0.005f - 0.03f * w;
	p->pelvis[2] = -0.04f * e;
	p->hips.bend = -12.0f * e;
	p->spine.bend = -6.0f * e + 4.0f * w;
	p->neck.bend = 10.0f * e;
	p->hips.lean = -sx * 3.0f * w;
	p->spine.lean = -sx * 4.0f * w;
	foot_ankle(&p->foot[s], ankle, TRACK(pitch, t));
	p->knee_up[s] = 1.5f * e;
	for (int a = 0; a < 2; a++) {
		p->arm[a].swing = 30.0f * w;
		p->arm[a].spread = -12.0f + 4.0f * w;
		p->arm[a].elbow = 12.0f + 88.0f * w;
	}
	/* the arm on the kicking side swings back against the leg */
	p->arm[s].swing -= 40.0f * e;
	p->curl = 10.0f + 60.0f * w;
}

static void
kick_right(struct pose *p, float t)
{
	kick_pose(p, t, RIGHT);
}

static void
kick_left(struct pose *p, float t)
{
	kick_pose(p, t, LEFT);
}

static void
walk_time(struct pose *p, float t)
{
	walk_pose(p, WALK_PHI0 + t / WALK_PERIOD);
}

/* --- output ----------------------------------------------------------------------------- */

struct item {
	const char *path;            /* relative to the output directory */
	void (*at)(struct pose *, float);  /* a clip: the pose at time t */
	void (*still)(struct pose *);      /* or a single-frame posture */
	int frames;
};

static const struct item items[] = {
	/* the rest pose: no description, identity rotations (item_build) */
	{ "character.bvh", NULL, NULL, 1 },
	{ "postures/neutral.bvh", NULL, posture_neutral, 1 },
	{ "postures/bend_front.bvh", NULL, posture_bend_front, 1 },
	{ "postures/bend_back.bvh", NULL, posture_bend_back, 1 },
	{ "postures/tilt_right.bvh", NULL, posture_tilt_right, 1 },
	{ "postures/tilt_left.bvh", NULL, posture_tilt_left, 1 },
	{ "motions/step_right.bvh", step_right, NULL, (int)(STEP_TIME * FPS) + 1 },
	{ "motions/step_left.bvh", step_left, NULL, (int)(STEP_TIME * FPS) + 1 },
	{ "motions/step_back.bvh", step_back, NULL, (int)(STEP_TIME * FPS) + 1 },
	/* a cyclic clip holds one period and its end: the last frame is the first moved one
	 * cycle on (clip.c loops over (frames - 1) frame times, like motion capture loops) */
	{ "motions/walk.bvh", walk_time, NULL, WALK_FRAMES + 1 },
	{ "motions/jump.bvh", jump_pose, NULL, (int)(2.05 * FPS) + 1 },
	{ "motions/duck.bvh", duck_pose, NULL, (int)(1.55 * FPS) + 1 },
	{ "motions/punch_right.bvh", punch_right, NULL, (int)(PUNCH_TIME * FPS) + 1 },
	{ "motions/punch_left.bvh", punch_left, NULL, (int)(PUNCH_TIME * FPS) + 1 },
	{ "motions/kick_right.bvh", kick_right, NULL, (int)(KICK_TIME * FPS) + 1 },
	{ "motions/kick_left.bvh", kick_left, NULL, (int)(KICK_TIME * FPS) + 1 },
};

/* Fill *b with one item's frames; ZXY rotation channels on every joint, 6 on the root. */
static int
item_build(struct rig *r, const struct item *it, struct bvh *b)
{
	int n = r->sk.n, c = 0;
	struct pose p;

	memset(b, 0, sizeof(*b));
	r->worst_reach = 0.0f;
	if (skel_copy(&b->skel, &r->sk) != GP_OK)
		return GP_ENOMEM;
	b->nchan = calloc((size_t)n, sizeof(*b->nchan));
	b->chan = calloc((size_t)n, sizeof(*b->chan));
	b->chan_first = calloc((size_t)n, sizeof(*b->chan_first));
	b->rot = calloc((size_t)n * (size_t)it->frames, sizeof(*b->rot));
	b->pos = calloc((size_t)n * (size_t)it->frames, sizeof(*b->pos));
	if (!b->nchan || !b->chan || !b->chan_first || !b->rot || !b->pos)
		return GP_ENOMEM;
	for (int i = 0; i < n; i++) {
		static const unsigned char root[6] = { BVH_XPOS, BVH_YPOS, BVH_ZPOS,
			BVH_ZROT, BVH_XROT, BVH_YROT };

		if (r->sk.is_end[i])
			continue;
		b->nchan[i] = r->sk.parent[i] < 0 ? 6 : 3;
		memcpy(b->chan[i], r->sk.parent[i] < 0 ? root : root + 3, (size_t)b->nchan[i]);
		b->chan_first[i] = c;
		c += b->nchan[i];
	}
	b->nchannels = c;
	b->nframes = it->frames;
	b->frame_time = 1.0 / FPS;
	b->scale = 1.0;
	b->up = 'y';
	memcpy(b->rotation_orders[0], "ZXY", 4);
	b->nrotation_orders = 1;
	for (int f = 0; f < it->frames; f++) {
		versor *rot = b->rot + (size_t)f * (size_t)n;
		vec3 *pos = b->pos + (size_t)f * (size_t)n;

		if (it->at == NULL && it->still == NULL) {
			for (int i = 0; i < n; i++) {
				glm_quat_identity(rot[i]);
				glm_vec3_copy(r->sk.offset[i], pos[i]);
			}
			continue;
		}
		if (it->at != NULL)
			it->at(&p, (float)(f / FPS));
		else
			it->still(&p);
		pose_solve(r, &p, rot, pos);
	}
	return GP_OK;
}

static int
mkdir_p(const char *dir, const char *sub)
{
	char path[4096];

	snprintf(path, sizeof(path), "%s%s%s", dir, *sub ? "/" : "", sub);
	if (mkdir(path, 0777) != 0 && errno != EEXIST) {
		fprintf(stderr, "motiongen: %s: %s\n", path, strerror(errno));
		return -1;
	}
	return 0;
}

static int
item_write(struct rig *r, const struct item *it, const char *dir)
{
	struct bvh b;
	struct gp_error err;
	char path[4096], msg[512];
	int rc;

	snprintf(path, sizeof(path), "%s/%s", dir, it->path);
	rc = item_build(r, it, &b);
	if (rc != GP_OK)
		gp_error_set(&err, rc, path, 0, 0, "out of memory");
	else if (r->worst_reach > 0.001f)
		rc = gp_error_set(&err, GP_ERANGE, path, 0, 0,
		    "a foot target is %.1f mm out of the leg's reach", r->worst_reach * 1000.0f);
	else
		rc = bvh_save(path, &b, 1.0, &err);
	bvh_free(&b);
	if (rc != GP_OK) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motiongen: %s\n", msg);
		return -1;
	}
	return 0;
}

int
main(int argc, char **argv)
{
	struct rig r;
	size_t nitems = sizeof(items) / sizeof(items[0]);

	if (argc != 2 || argv[1][0] == '-') {
		int help = argc == 2 && strcmp(argv[1], "--help") == 0;

		fprintf(help ? stdout : stderr, "usage: motiongen OUTDIR\n"
		    "Write the default character, key postures and clips into OUTDIR.\n");
		return help ? 0 : 2;
	}
	if (rig_build(&r) != GP_OK) {
		fprintf(stderr, "motiongen: out of memory\n");
		return 1;
	}
	if (mkdir_p(argv[1], "") || mkdir_p(argv[1], "postures") || mkdir_p(argv[1], "motions"))
		return 1;
	for (size_t i = 0; i < nitems; i++) {
		if (item_write(&r, &items[i], argv[1]) != 0) {
			skel_free(&r.sk);
			return 1;
		}
	}
	skel_free(&r.sk);
	return 0;
}
