/* SPDX-License-Identifier: MIT */
/* ctl_pose.c - the pose side of the control step: the character's joints and limbs found
 * at load, the base pose per family (posture blend, clip with blend in/out), finger curl,
 * and the four limbs solved by two-bone IK with eased targets. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/model/blend.h"
#include "core/step/ctl_int.h"
#include "core/base/qmath.h"

static const char *const limb_names[LIMB_COUNT][3] = {
	{"LeftArm", "LeftForeArm", "LeftHand"},
	{"RightArm", "RightForeArm", "RightHand"},
	{"LeftUpLeg", "LeftLeg", "LeftFoot"},
	{"RightUpLeg", "RightLeg", "RightFoot"},
};
static const char *const finger_names[5] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};

static int
find_joint(const struct ctl_model *m, const char *name, int *out, struct gp_error *err)
{
	*out = skel_find(&m->skel, name);
	if (*out >= 0)
		return GP_OK;
	return gp_error_set(err, GP_ENOENT, "character.bvh", 0, 0,
	    "the character has no joint named %s", name);
}

static void
rest_pose(const struct ctl_model *m, versor *lrot, vec3 *lpos, versor *wrot, vec3 *wpos)
{
	for (int i = 0; i < m->n; i++)
		glm_quat_identity(lrot[i]);
	memcpy(lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	skel_fk(&m->skel, 0, lrot, lpos, wrot, wpos);
}

/* The curl axis of a finger joint: perpendicular to the bone and to up, signed so a
 * positive angle turns the bone downward, toward the palm of a palm-down hand (and
 * toward the body for a hanging hand); a bone along up falls back to forward. */
static void
finger_axis(const struct ctl_model *m, vec3 *wpos, int j, vec3 out)
{
	vec3 d = {0.0f, 0.0f, 0.0f}, up = {0.0f, 1.0f, 0.0f}, fw = {0.0f, 0.0f, 1.0f};

	for (int c = j + 1; c < m->n; c++) {
		if (m->skel.parent[c] == j) {
			glm_vec3_sub(wpos[c], wpos[j], d);
			break;
		}
	}
	glm_vec3_cross(up, d, out);
	if (glm_vec3_norm(out) < 1e-6f)
		glm_vec3_cross(fw, d, out);
	if (glm_vec3_norm(out) < 1e-6f)
		glm_vec3_copy((vec3){1.0f, 0.0f, 0.0f}, out);
	glm_vec3_normalize(out);
}

static void
setup_fingers(struct ctl_model *m, vec3 *wpos)
{
	static const char *const side[2] = {"Left", "Right"};

	for (int h = 0; h < 2; h++) {
		for (int f = 0; f < 5; f++) {
			for (int k = 0; k < 3; k++) {
				char name[SKEL_NAME_MAX];
				int j;

				snprintf(name, sizeof(name), "%sHand%s%d", side[h], finger_names[f],
				    k + 1);
				j = skel_find(&m->skel, name);
				m->finger[h][f][k] = j;
				if (j >= 0)
					finger_axis(m, wpos, j, m->finger_axis[h][f][k]);
			}
		}
	}
}

/* The fold limit's aim zone (fold_aim), in reaches of the limb folded to its least
 * angle: the solver's own soft zone.  Wider would sweep the aim round more gently but
 * miss reachable targets (1.6 put a hand 6 cm off in lost-tracking.trace). */
#define FOLD_AIM (1.0f + IK_FOLD_SOFT)

static int
setup_limbs(struct ctl_model *m, versor *wrot, vec3 *wpos, struct gp_error *err)
{
	versor id;

	glm_quat_identity(id);
	for (int l = 0; l < LIMB_COUNT; l++) {
		int kind = l >= LIMB_LEFT_LEG ? IK_LEG : IK_ARM, rc;

		for (int k = 0; k < 3; k++) {
			rc = find_joint(m, limb_names[l][k], &m->limb[l][k], err);
			if (rc != GP_OK)
				return rc;
		}
		rc = ik_two_bone_init(&m->ik[l], &m->skel, m->limb[l][0], m->limb[l][1],
		    m->limb[l][2], kind, wrot, wpos, id);
		if (rc != GP_OK)
			return gp_error_set(err, rc, "character.bvh", 0, 0,
			    "%s, %s, %s do not form a limb", limb_names[l][0], limb_names[l][1],
			    limb_names[l][2]);
		m->ik[l].min_cos = cosf(kind == IK_LEG ? m->cfg.knee_min : m->cfg.elbow_min);
		/* every solve follows ctl_pose_fk, which placed the limb's start */
		m->ik[l].start_pos_fk = 1;
		if (kind == IK_LEG) {
			m->ik[l].soften = m->cfg.leg_soften;
			glm_vec3_copy((vec3){0.0f, 0.0f, 1.0f}, m->pole_bs[l]);
		} else {
			m->ik[l].soften = m->cfg.arm_soften;
			m->ik[l].wrist = m->cfg.wrist == CFG_WRIST_FOLLOW ? IK_WRIST_WORLD :
			    IK_WRIST_ZERO;
			glm_vec3_copy((vec3){0.0f, -0.70710678f, -0.70710678f}, m->pole_bs[l]);
		}
	}
	for (int l = 0; l < LIMB_COUNT; l++) {
		m->below_end[l] = 0;
		for (int i = m->limb[l][2] + 1; i < m->n; i++) {
			int p = m->skel.parent[i];

			if (p == m->limb[l][2] || (p >= 0 && (m->below_end[l] >> p & 1u)))
				m->below_end[l] |= (uint64_t)1 << i;
		}
	}
	for (int l = 0; l < LIMB_COUNT; l++) {
		float la = glm_vec3_distance(wpos[m->limb[l][0]], wpos[m->limb[l][1]]);
		float lb = glm_vec3_distance(wpos[m->limb[l][1]], wpos[m->limb[l][2]]);
		float lo2 = la * la + lb * lb - 2.0f * la * lb * m->ik[l].min_cos;

		/* arms only: a foot is never aimed at the hip, and an aim pushed down could
		 * pass the floor */
		m->fold_db[l] = l < LIMB_LEFT_LEG && m->ik[l].min_cos < 1.0f && lo2 > 0.0f ?
		    FOLD_AIM * sqrtf(lo2) : 0.0f;
	}
	for (int g = 0; g < 2; g++) {
		const int *lb = m->limb[LIMB_LEFT_LEG + g];

		m->leg_len[g] = glm_vec3_distance(wpos[lb[0]], wpos[lb[1]]) +
		    glm_vec3_distance(wpos[lb[1]], wpos[lb[2]]);
	}
	m->ankle_h = 0.5f * (wpos[m->limb[LIMB_LEFT_LEG][2]][1] +
	    wpos[m->limb[LIMB_RIGHT_LEG][2]][1]);
	if (m->ankle_h < 0.0f)
		m->ankle_h = 0.0f;
	return GP_OK;
}

int
ctl_model_setup(struct ctl_model *m, struct gp_error *err)
{
	versor lrot[CTL_MAX_NODES], wrot[CTL_MAX_NODES];
	vec3 lpos[CTL_MAX_NODES], wpos[CTL_MAX_NODES];
	int rc;

	m->hips = 0;
	/* Origin on the floor under the rest pelvis. */
	m->rest_lpos[0][0] = 0.0f;
	m->rest_lpos[0][2] = 0.0f;
	m->pelvis_h = m->rest_lpos[0][1];
	rest_pose(m, lrot, lpos, wrot, wpos);
	rc = setup_limbs(m, wrot, wpos, err);
	if (rc != GP_OK)
		return rc;
	setup_fingers(m, wpos);
	ctl_body_setup(m, wpos, wrot);
	for (int k = 0; k < POSTURE_COUNT; k++)
		for (int i = 0; i < m->n; i++)
			glm_quat_identity(m->posture[k][i]);
	map_box_centre(&m->cfg.range_waist, m->rest_waist);
	/* enum ctl_posture follows the order of the posture.*.at keys */
	for (int k = 0; k < POSTURE_COUNT; k++)
		config_posture_at(&m->cfg, k, m->posture_q[k]);
	return GP_OK;
}

void
ctl_model_postures_done(struct ctl_model *m)
{
	m->nvar = 0;
	for (int i = 0; i < m->n; i++) {
		int differs = i == m->hips;

		for (int k = 1; k < POSTURE_COUNT && !differs; k++)
			for (int q = 0; q < 4; q++)
				if (fabsf(m->posture[k][i][q] - m->posture[0][i][q]) > 1e-6f)
					differs = 1;
		if (!differs)
			continue;
		for (int k = 0; k < POSTURE_COUNT; k++)
			glm_quat_copy(m->posture[k][i], m->pvar[k][m->nvar]);
		m->var[m->nvar++] = i;
	}
	{
		versor *pv[POSTURE_COUNT];

		for (int k = 0; k < POSTURE_COUNT; k++)
			pv[k] = m->pvar[k];
		blend_pack(pv, POSTURE_COUNT, m->nvar, m->pvar_packed);
	}
	ctl_body_postures(m);
}

/* The ankles the pelvis stands on: a planted foot's plant on the floor, a foot a hand
 * drives where its eased target is this frame (the target does not depend on the pelvis,
 * so nothing feeds back). */
static inline void limb_ease_pos(const struct ctl_model *m, const struct ctl_limb_st *ls,
    int l, const vec3 want, vec3 out);

static void
stance_feet(const struct ctl_model *m, const struct ctl_state *s, vec3 foot[2],
    int planted[2], int *lifted, float *lift)
{
	float h[2] = {-1.0f, -1.0f}; /* each foot's lift, -1 on the floor */

	for (int g = 0; g < 2; g++) {
		const struct ctl_limb_st *ls = &s->limb[LIMB_LEFT_LEG + g];

		planted[g] = ls->src != LSRC_HAND;
		if (ls->src == LSRC_HAND) {
			ctl_limb_target(m, s, &s->body, LIMB_LEFT_LEG + g, foot[g]);
			h[g] = fmaxf(foot[g][1] - m->ankle_h, ls->shift);
			continue;
		}
		/* a foot stepping to its plant (a walk's graceful stop) carries the support
		 * with it; otherwise from == plant and this is the plant */
		if (ls->ramp < 1.0f)
			ctl_limb_target(m, s, &s->body, LIMB_LEFT_LEG + g, foot[g]);
		else
			glm_vec3_copy((float *)ls->plant, foot[g]);
		if (ls->ramp < 1.0f && ls->from_src == LSRC_HAND && ls->src == LSRC_PLANT) {
			vec3 want = {ls->plant[0], m->ankle_h, ls->plant[2]};

			/* the plant is where the hand let go; the foot comes down from there to
			 * the floor (limb_want), with the weight still over the other foot,
			 * shifting back as it lands (not in one frame) */
			limb_ease_pos(m, ls, LIMB_LEFT_LEG + g, want, foot[g]);
			if (foot[g][1] > m->ankle_h + 1e-3f) {
				/* the lift the weight answered as the hand let go (its target's:
				 * an ankle raised only by the foot's pitch, ik.foot = follow, a
				 * foot on its toes, bore weight) comes down with the foot */
				float was = ls->hand_want[1] - m->ankle_h;

				if (was > foot[g][1] - m->ankle_h)
					was = foot[g][1] - m->ankle_h;
				planted[g] = 0;
				h[g] = fmaxf(was * (1.0f - blend_ease(ls->ramp)), ls->shift);
				continue;
			}
		}
		foot[g][1] = m->ankle_h;
		if (ls->shift > 0.0f)
			h[g] = ls->shift; /* down, the weight still coming back */
	}
	/* The weight goes over the lower foot by the difference: with one foot lifted that
	 * is its lift; as a hand takes the other leg while the first foot comes down, the
	 * shift passes through the middle instead of jumping across. */
	*lifted = h[0] < 0.0f && h[1] < 0.0f ? -1 : h[1] > h[0] ? 1 : 0;
	*lift = *lifted < 0 ? 0.0f : fabsf((h[0] > 0.0f ? h[0] : 0.0f) - (h[1] > 0.0f ? h[1] : 0.0f));
}

/* The key postures blended for waist point x (body frame) into out[nvar], with their
 * weights: the kernel runs on the floor plane, up and down move the pelvis, not the
 * posture.  Waist control and the lean layer over clips both pose from it. */
static void
posture_blend(const struct ctl_model *m, const float x[3], float w[POSTURE_COUNT],
    versor *out)
{
	vec3 q[POSTURE_COUNT], xf = {x[0], m->rest_waist[1], x[2]};

	for (int k = 0; k < POSTURE_COUNT; k++)
		glm_vec3_copy((float *)m->posture_q[k], q[k]);
	blend_weights(q, POSTURE_COUNT, xf, w);
	blend_poses_packed(m->pvar_packed, w, POSTURE_COUNT, m->nvar, out);
}

void
ctl_pose_waist(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const float waist[3], float amount)
{
	float e = blend_ease(amount), lift;
	vec3 com, d_bs, foot[2];
	int planted[2], lifted;

	glm_vec3_copy((float *)m->com_up[POSTURE_NEUTRAL], com);
	p->n = m->n;
	memcpy(p->lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	memcpy(p->lrot, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	if (e > 0.0f) {
		versor out[CTL_MAX_NODES];
		float w[POSTURE_COUNT];

		posture_blend(m, waist, w, out);
		if (e < 1.0f)
			blend_pair((versor *)m->pvar[POSTURE_NEUTRAL], out, e, m->nvar, out);
		for (int i = 0; i < m->nvar; i++)
			glm_quat_copy(out[i], p->lrot[m->var[i]]);
		/* the upper body's centre of mass blends as the postures do */
		glm_vec3_scale(com, 1.0f - e, com);
		for (int k = 0; k < POSTURE_COUNT; k++)
			glm_vec3_muladds((float *)m->com_up[k], e * w[k], com);
	}
	for (int a = 0; a < 3; a++)
		d_bs[a] = (waist[a] - m->rest_waist[a]) * e;
	/* A squat leans the trunk forward with its depth (body.squat_lean at the deepest)
	 * and the head back up by half that; the balance below then takes the hips back. */
	{
		float floor_y = m->cfg.min_pelvis * m->pelvis_h, room = m->stance_h - floor_y;
		float y = m->stance_h + m->cfg.follow[1] * d_bs[1], k;

		if (y < m->stance_h && room > 1e-3f && m->cfg.squat_lean > 0.0f) {
			versor q;

			k = (m->stance_h - (y < floor_y ? floor_y : y)) / room;
			glm_quatv(q, k * m->cfg.squat_lean, (vec3){1.0f, 0.0f, 0.0f});
			glm_quat_mul(p->lrot[m->hips], q, p->lrot[m->hips]);
			qmath_rotate(q, com, com);
			if (m->neck >= 0) {
				glm_quatv(q, -0.5f * k * m->cfg.squat_lean, (vec3){1.0f, 0.0f, 0.0f});
				glm_quat_mul(p->lrot[m->neck], q, p->lrot[m->neck]);
			}
		}
	}
	qmath_mul(s->body.rot, p->lrot[m->hips], p->lrot[m->hips]);
	stance_feet(m, s, foot, planted, &lifted, &lift);
	{
		versor trunk;

		ctl_body_pelvis(m, &s->body, p->lrot[m->hips], foot, planted, d_bs, com, lifted,
		    lift, p->lpos[m->hips], trunk);
		ctl_body_trunk(m, p->lrot, trunk);
	}
}

void
ctl_pose_position(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p)
{
	ctl_pose_waist(m, s, p, m->rest_waist, 0.0f);
}

void
ctl_clip_facing(const struct ctl_model *m, int motion, versor root_ws, versor out)
{
	versor inv;

	map_yaw_quat(root_ws, out);
	glm_quat_conjugate((float *)m->clip[motion].yaw0, inv);
	qmath_mul(out, inv, out);
	glm_quat_normalize(out);
}

/* The clip blends out toward the neutral posture standing over the feet where the clip
 * leaves them, at the stance height, with the clip's heading: the pose position control
 * resumes with, so the feet stay where they are. */
static void
clip_blend_out(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p,
    float w)
{
	static const int both[2] = {1, 1};
	versor target[CTL_MAX_NODES], yaw;
	struct map_body body;
	vec3 root, foot[2], zero = {0.0f, 0.0f, 0.0f};

	memcpy(target, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	ctl_clip_facing(m, s->motion, p->lrot[m->hips], yaw);
	glm_quat_mul(yaw, target[m->hips], target[m->hips]);
	body.heading = s->heading;
	map_body_place(&body, p->lpos[m->hips], yaw);
	for (int g = 0; g < 2; g++) {
		glm_vec3_copy((float *)s->clip_foot[g], foot[g]);
		foot[g][1] = m->ankle_h;
	}
	ctl_body_pelvis(m, &body, target[m->hips], foot, both, zero,
	    m->com_up[POSTURE_NEUTRAL], -1, 0.0f, root, NULL);
	blend_pair(target, p->lrot, w, m->n, p->lrot);
	blend_pair_positions(&root, &p->lpos[m->hips], w, 1, &p->lpos[m->hips]);
}

/* World position and rotation of the ankles in a local pose, by walking each leg's chain
 * from the root (a handful of nodes, no full FK). */
void
ctl_pose_ankles(const struct ctl_model *m, versor *lrot, vec3 *lpos, vec3 pos[2],
    versor rot[2])
{
	for (int g = 0; g < 2; g++) {
		int chain[CTL_MAX_NODES], n = 0;

		for (int j = m->limb[LIMB_LEFT_LEG + g][2]; j >= 0 && n < CTL_MAX_NODES;
		    j = m->skel.parent[j])
			chain[n++] = j;
		qmath_fk_chain(lrot, lpos, chain, n, rot[g], pos[g]);
	}
}

void
ctl_clip_pure(const struct ctl_model *m, const struct clip_cursor *cur, int motion,
    versor *lrot, vec3 *lpos)
{
	memcpy(lrot, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	memcpy(lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	clip_cursor_sample(cur, &m->clip[motion], lrot, lpos);
}

/* Entering a clip continues from the pose on screen (inertialization, after Bollo, GDC
 * 2018): each node's offset from the clip's first frame fades out over entry_fade of clip
 * time, so the pose starts exactly where it was and becomes the clip's; playing back to
 * time 0 after a cancellation returns to it exactly.  The pelvis height is held while the
 * clip itself moves toward it (a duck entered from a squat stays down until the clip
 * reaches that depth), then what is left fades the same way. */
static void
clip_entry(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p)
{
	float t = (float)s->play.time, T = s->entry_fade;

	if (T > 0.0f && t < T) {
		float w = 1.0f - blend_ease(t / T);
		versor id = {0.0f, 0.0f, 0.0f, 1.0f}, q;
		int e0 = m->limb[LIMB_LEFT_ARM][1], e1 = m->limb[LIMB_RIGHT_ARM][1];

		for (int i = 0; i < m->n; i++) {
			if (i == e0 || i == e1)
				continue;
			blend_nlerp(id, s->entry_off[i], w, q);
			qmath_mul(q, p->lrot[i], p->lrot[i]);
		}
		/* An elbow's offset composed with the clip's own fold could fold it past
		 * ik.elbow_min (a punch thrown with the other arm raised: 13 degrees for its
		 * guard): it turns straight from its rotation on screen to the clip's, so
		 * its angle stays between those two, both inside the limit. */
		blend_nlerp(p->lrot[e0], s->entry_elbow[0], w, p->lrot[e0]);
		blend_nlerp(p->lrot[e1], s->entry_elbow[1], w, p->lrot[e1]);
		p->lpos[m->hips][0] += s->entry_root_off[0] * w;
		p->lpos[m->hips][2] += s->entry_root_off[2] * w;
	}
	if (t < s->hold_t)
		p->lpos[m->hips][1] = s->hold_y;
	else if (T > 0.0f && t < s->hold_t + T)
		p->lpos[m->hips][1] += s->hold_off * (1.0f - blend_ease((t - s->hold_t) / T));
}

/* The lean layer (the paper's future work: posture changes that follow the user during
 * motion control).  The waist point's lean since the clip began picks a key posture as in
 * waist control, and its difference from neutral, delta = N^-1 P per varying node, is laid
 * on the clip in each joint's own frame (clip * delta), scaled by motion.lean, so a walk
 * leans forward and a duck looks sideways; the legs still solve to the clip's ankles, so
 * the feet stay where the clip puts them.  Along the row's own axis only a push further
 * past the threshold leans (coming back is cancelling or stopping, not leaning); up and
 * down never do (they move the pelvis in waist control, not the posture).  An arm driven
 * over the clip moves the waist point too, so the layer eases out (over blend_time)
 * while a hand drives one, and back in after.  It grows with the entry fade, so a clip
 * played back to time 0 after a cancellation returns exactly to where it began, and
 * still hands since the trigger lay nothing: a clip plays as recorded. */
static void
clip_lean(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, float dt)
{
	const struct cfg_motion *row = &m->cfg.motion[s->motion];
	float k = m->cfg.clip_lean, d[3], bt = m->cfg.blend_time, on;
	versor out[CTL_MAX_NODES], id = {0.0f, 0.0f, 0.0f, 1.0f};
	float w[POSTURE_COUNT], x[3];

	on = s->limb[LIMB_LEFT_ARM].src == LSRC_HAND || s->limb[LIMB_RIGHT_ARM].src == LSRC_HAND
	    ? 0.0f : 1.0f;
	if (bt > 0.0f && fabsf(on - s->lean_on) > dt / bt)
		on = s->lean_on + (on > s->lean_on ? dt / bt : -dt / bt);
	s->lean_on = on;
	if (s->play.cycle == 0 && s->entry_fade > 0.0f)
		k *= blend_ease((float)s->play.time / s->entry_fade);
	k *= blend_ease(on);
	if (!(k > 0.0f))
		return;
	for (int a = 0; a < 3; a++)
		d[a] = s->waist[a] - s->entry_waist[a];
	d[1] = 0.0f;
	if (row->axis >= 0 && row->axis <= 2 && row->axis != 1) {
		float sg = row->op == CFG_OP_GT ? 1.0f : -1.0f;

		if (sg * d[row->axis] < 0.0f)
			d[row->axis] = 0.0f;
	}
	if (d[0] * d[0] + d[2] * d[2] < 1e-8f)
		return;
	x[0] = m->rest_waist[0] + d[0];
	x[1] = m->rest_waist[1];
	x[2] = m->rest_waist[2] + d[2];
	posture_blend(m, x, w, out);
	for (int i = 0; i < m->nvar; i++) {
		versor inv, delta;
		int n = m->var[i];

		glm_quat_conjugate((float *)m->pvar[POSTURE_NEUTRAL][i], inv);
		qmath_mul(inv, out[i], delta);
		blend_nlerp(id, delta, k, delta);
		qmath_mul(p->lrot[n], delta, p->lrot[n]);
	}
}

void
ctl_foot_ball(const struct ctl_model *m, int g, const vec3 ankle, const versor rot, vec3 out)
{
	vec3 b = {0.0f, 0.0f, 0.0f};

	if (m->ball[g] >= 0)
		qmath_rotate(rot, m->rest_lpos[m->ball[g]], b);
	glm_vec3_add(b, (float *)ankle, out);
}

void
ctl_foot_roll(const struct ctl_model *m, int g, const versor off, float w, vec3 ankle,
    versor rot, vec3 out)
{
	versor id = {0.0f, 0.0f, 0.0f, 1.0f}, q;
	vec3 ball, d;

	blend_nlerp(id, off, w, q);
	ctl_foot_ball(m, g, ankle, rot, ball);
	glm_vec3_sub(ankle, ball, d);
	qmath_rotate(q, d, d);
	glm_vec3_add(ball, d, out);
	qmath_mul(q, rot, rot);
}

void
ctl_pose_clip(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, float dt)
{
	const struct clip *c = &m->clip[s->motion];
	const struct cfg_motion *row = &m->cfg.motion[s->motion];
	double bt = m->cfg.blend_time;
	/* where the clip ends: its length, or the foot plant a graceful stop ends at */
	double end = s->play.stop >= 0.0 ? s->play.stop : c->length;

	p->n = m->n;
	ctl_clip_pure(m, &s->cur, s->motion, p->lrot, p->lpos);
	/* The feet go where the clip puts them, whatever the entry offset or the blend out
	 * does to the rest of the body: the legs solve to them. */
	ctl_pose_ankles(m, p->lrot, p->lpos, s->clip_foot, s->clip_foot_rot);
	if (s->play.cycle == 0 && s->entry_fade > 0.0f && s->play.time < s->entry_fade) {
		float w = 1.0f - blend_ease((float)s->play.time / s->entry_fade);

		for (int g = 0; g < 2; g++) {
			ctl_foot_roll(m, g, s->entry_foot_rot[g], w, s->clip_foot[g],
			    s->clip_foot_rot[g], s->clip_foot[g]);
			s->clip_foot[g][1] += s->entry_foot_dy[g] * w;
		}
	}
	if (s->play.cycle == 0)
		clip_entry(m, s, p);
	clip_lean(m, s, p, dt);
	if (s->play.dir == PLAY_FORWARD && (!row->cyclic || s->play.ending ||
	    s->play.stop >= 0.0) && bt > 0.0 && end - s->play.time < bt)
		clip_blend_out(m, s, p, blend_ease((float)((end - s->play.time) / bt)));
}

void
ctl_pose_fingers(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p)
{
	const float deg = 3.14159265f / 180.0f;

	for (int h = 0; h < 2; h++) {
		for (int f = 0; f < 5; f++) {
			float b = s->bend[h][f];

			/* A straight finger leaves the pose as it is. */
			if (b == 0.0f)
				continue;
			/* One sin/cos per finger, and only when its bend changed. */
			if (b != s->fbend[h][f]) {
				float a = b * (f == FINGER_THUMB ? m->cfg.thumb_curl_deg :
				    m->cfg.finger_curl_deg) * deg * 0.5f;
				float sn = sinf(a), cs = cosf(a);

				for (int k = 0; k < 3; k++) {
					const float *ax = m->finger_axis[h][f][k];

					s->fq[h][f][k][0] = ax[0] * sn;
					s->fq[h][f][k][1] = ax[1] * sn;
					s->fq[h][f][k][2] = ax[2] * sn;
					s->fq[h][f][k][3] = cs;
				}
				s->fbend[h][f] = b;
			}
			for (int k = 0; k < 3; k++) {
				int j = m->finger[h][f][k];

				/* A straight base (the usual case) needs no product. */
				if (j < 0)
					continue;
				if (p->lrot[j][3] == 1.0f)
					glm_quat_copy(s->fq[h][f][k], p->lrot[j]);
				else
					qmath_mul(p->lrot[j], s->fq[h][f][k], p->lrot[j]);
			}
		}
	}
}

/* Whether the limb's IK runs this frame: it follows a hand or a planted foot, or it is
 * still easing back to the pose. */
static int
limb_runs_ik(const struct ctl_limb_st *ls)
{
	return ls->src != LSRC_POSE || ls->ramp < 1.0f;
}

void
ctl_pose_fk(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p)
{
	uint64_t skip = 0;
	/* locals: a vector store may alias the model, whose fields would be reloaded */
	const int *parent = m->skel.parent, n = m->n;

	for (int l = 0; l < LIMB_COUNT; l++)
		if (limb_runs_ik(&s->limb[l]))
			skip |= m->below_end[l];
	for (int i = 0; i < n; i++) {
		int par = parent[i];

		if (skip >> i & 1u)
			continue;
		if (par < 0) {
			glm_quat_copy(p->lrot[i], p->wrot[i]);
			glm_vec3_copy(p->lpos[i], p->wpos[i]);
			continue;
		}
		qmath_fk(p->wrot[par], p->wpos[par], p->lrot[i], p->lpos[i], p->wrot[i],
		    p->wpos[i]);
	}
}

void
ctl_limb_source(struct ctl_state *s, int limb, int src, int hand)
{
	struct ctl_limb_st *ls = &s->limb[limb];
	int was = ls->src;

	if (ls->src == src && (src != LSRC_HAND || ls->hand == hand))
		return;
	ls->src = src;
	ls->hand = hand;
	ls->ramp = 0.0f;
	ls->dur = 0.0f;
	ls->from_src = was;
	glm_vec3_copy(ls->eff, ls->from);
	glm_quat_copy(ls->end_rot, ls->from_rot);
	/* a foot leaving a clip turns from the clip's rotation to flat over the ease, as it
	 * moves, instead of in one frame (a walk's end: the heel up 35 degrees) */
	ls->rot_ease = limb >= LIMB_LEFT_LEG && was == LSRC_CLIP && src != LSRC_CLIP;
	if (ls->rot_ease)
		glm_quat_copy(s->clip_foot_rot[limb - LIMB_LEFT_LEG], ls->from_rot);
	/* out of a clip the plant is motion_end's: where the foot is, or where a walk's
	 * graceful stop steps it */
	if (src == LSRC_PLANT && was != LSRC_CLIP)
		glm_vec3_copy(ls->eff, ls->plant);
}

void
ctl_hand_target(const struct ctl_model *m, const struct ctl_state *s, int hand,
    const struct map_body *body, vec3 out)
{
	vec3 bs;

	map_range(&m->cfg.range_hand[hand], s->norm[hand], bs);
	map_body_to_world(body, bs, out);
}

void
ctl_foot_target(const struct ctl_model *m, const struct ctl_state *s, int hand,
    int leg, const struct map_body *body, vec3 out)
{
	float n[3] = {s->norm[hand][0], s->norm[hand][1], s->norm[hand][2]};
	vec3 bs;

	/* Sync: the opposite leg does not copy the arm (the paper found that unnatural).  A
	 * puppet's leg hangs from a string at the knee: the hand's height lifts the foot as
	 * before, but the foot swings outward only half as far as the hand (mirrored, so both
	 * limbs still go outward together), follows the hand's depth half as much, and comes
	 * forward as it rises (0.6 of its forward range times the square of the lift), so
	 * the knee leads on a curved path: a marching step, not a copy of the arm. */
	if (leg != hand) {
		float up = n[1] > 0.0f ? n[1] : 0.0f;

		n[0] = -0.5f * n[0];
		n[2] = 0.5f * n[2] + 0.6f * up * up;
		if (n[2] > 1.0f)
			n[2] = 1.0f;
	}
	map_range(&m->cfg.range_foot[leg], n, bs);
	if (bs[1] < m->ankle_h)
		bs[1] = m->ankle_h;
	map_body_to_world(body, bs, out);
}

/* A hand's foot target, offset as ctl_leg_takeover set it and kept clear of the other
 * foot (not yet stepped). */
static void
leg_hand_target(const struct ctl_model *m, const struct ctl_state *s,
    const struct ctl_limb_st *ls, int g, const struct map_body *body, const vec3 ft,
    vec3 out)
{
	glm_vec3_copy((float *)ft, out);  /* ctl_foot_target(m, s, ls->hand, g, body) */
	if (ls->rel_on) {
		glm_vec3_add(out, (float *)ls->rel, out);
		if (out[1] < m->ankle_h)
			out[1] = m->ankle_h;
	}
	ctl_body_gap(m, body, g, s->limb[LIMB_LEFT_LEG + 1 - g].plant, out);
}

/* How far a foot on the floor may be off its stand before it steps (under the 2 cm a
 * planted foot may shift, with room for the ball's own small moves as the leg turns),
 * how high a step's arc rises (a quarter of its length within these: a ball 2 cm up is
 * off the floor for motion_quality.h), and the share of the step at each end that only
 * lifts or lands. */
#define STEP_DEAD 0.018f
#define STEP_H_MIN 0.035f
#define STEP_H_MAX 0.08f
#define STEP_EDGE 0.2f
/* s: the weight shift a lifted foot caused comes back no faster than over this */
#define SHIFT_BACK 0.25f

/* A foot a hand drives along the floor (its target within 2 STEP_DEAD of the floor) does
 * not skate: it follows the target within STEP_DEAD of where it landed, and when the
 * target goes further it lifts, goes and lands there on an arc (a target that moves on
 * lengthens the step; where it comes down is fixed as it comes down).  Lifted higher,
 * it follows the target with its stand. */
/* The share of a step's way covered at u: none while it lifts, all once it comes down. */
static float
step_share(float u)
{
	float e = (u - STEP_EDGE) / (1.0f - 2.0f * STEP_EDGE);

	return blend_ease(e < 0.0f ? 0.0f : e > 1.0f ? 1.0f : e);
}

static void
leg_step(const struct ctl_model *m, struct ctl_limb_st *ls, float dt, vec3 t)
{
	float lift = t[1] - m->ankle_h, w, dx, dz, d;

	if (ls->step_u >= 0.0f) {
		float u0 = ls->step_u, u, e0, e, h, far;

		/* a target that moves on lengthens the step (until it comes down): the foot
		 * goes no faster than body.ease_speed on average */
		dx = t[0] - ls->step_from[0];
		dz = t[2] - ls->step_from[2];
		far = sqrtf(dx * dx + dz * dz) / (m->cfg.ease_speed > 0.0f ? m->cfg.ease_speed : 1.0f);
		if (far > ls->step_dur && !ls->step_land)
			ls->step_dur = far;
		if (ls->step_dur > 0.0f)
			ls->step_u += dt / ls->step_dur;
		u = ls->step_u < 1.0f ? ls->step_u : 1.0f;
		e0 = step_share(u0);
		e = step_share(u);
		h = m->ankle_h + 4.0f * ls->step_h * u * (1.0f - u);
		if (!ls->step_land) {
			/* the share of the way left that the schedule covers this frame, toward
			 * the target as it is now: a moving (or juddering) target is followed
			 * smoothly, a still one along the eased path */
			float k = e0 < 1.0f ? (e - e0) / (1.0f - e0) : 1.0f;

			ls->step_at[0] += k * (t[0] - ls->step_at[0]);
			ls->step_at[2] += k * (t[2] - ls->step_at[2]);
			if (u >= 1.0f - STEP_EDGE) {
				/* coming down: the landing place stays put, whatever the target does */
				ls->step_land = 1;
				glm_vec3_copy(ls->step_at, ls->step_to);
			}
		}
		t[0] = ls->step_land ? ls->step_to[0] : ls->step_at[0];
		t[2] = ls->step_land ? ls->step_to[2] : ls->step_at[2];
		if (t[1] < h)
			t[1] = h;
		if (ls->step_u >= 1.0f) {
			ls->step_u = -1.0f;
			glm_vec3_copy(t, ls->stand);
		}
		return;
	}
	w = (lift - STEP_DEAD) / STEP_DEAD;
	w = w < 0.0f ? 0.0f : w > 1.0f ? 1.0f : w;
	dx = t[0] - ls->stand[0];
	dz = t[2] - ls->stand[2];
	d = sqrtf(dx * dx + dz * dz);
	if (w < 1.0f && d > STEP_DEAD) {
		/* off the floor only by less than STEP_DEAD: a step, from the edge of where
		 * it may stand (toward the target as it rises) */
		float k = STEP_DEAD / d;

		ls->step_from[0] = ls->stand[0] + (k + w * (1.0f - k)) * dx;
		ls->step_from[2] = ls->stand[2] + (k + w * (1.0f - k)) * dz;
		ls->step_u = 0.0f;
		ls->step_land = 0;
		ls->step_dur = d / (m->cfg.ease_speed > 0.0f ? m->cfg.ease_speed : 1.0f);
		if (ls->step_dur < m->cfg.blend_time)
			ls->step_dur = m->cfg.blend_time;
		if (ls->step_dur < 4.0f * dt)
			ls->step_dur = 4.0f * dt;
		ls->step_h = 0.25f * d < STEP_H_MIN ? STEP_H_MIN : 0.25f * d > STEP_H_MAX ?
		    STEP_H_MAX : 0.25f * d;
		glm_vec3_copy(ls->step_from, ls->step_at);
		t[0] = ls->step_from[0];
		t[2] = ls->step_from[2];
		return;
	}
	/* within STEP_DEAD of where it landed the foot follows the target (a foot on the
	 * floor may shift that much); lifted, it takes its stand along */
	if (w >= 1.0f)
		glm_vec3_copy(t, ls->stand);
}

void
ctl_leg_takeover(const struct ctl_model *m, struct ctl_state *s, int l, float dt,
    const float *ft)
{
	struct ctl_limb_st *ls = &s->limb[l];
	int took = ls->src == LSRC_HAND && ls->ramp <= 0.0f && ls->dur <= 0.0f;
	vec3 t;

	/* the weight comes back over both feet at most this fast */
	ls->shift -= dt * m->cfg.weight_shift / SHIFT_BACK;
	if (ls->shift < 0.0f)
		ls->shift = 0.0f;
	if (s->family != CTL_POSITION) {
		ls->fresh = 1;
		ls->rel_on = 0;
		ls->shift = 0.0f;
		return;
	}
	if (ls->src != LSRC_HAND) {
		ls->rel_on = 0;
		return;
	}
	if (ft != NULL)
		glm_vec3_copy((float *)ft, t);
	else
		ctl_foot_target(m, s, ls->hand, l - LIMB_LEFT_LEG, &s->body, t);
	if (ls->rel_on) {
		/* the part of the hand's move toward the foot (along rel) takes rel up
		 * instead of moving the foot */
		float r = glm_vec3_norm(ls->rel), c;
		vec3 dm;

		glm_vec3_sub(t, ls->rel_map, dm);
		c = r > 1e-6f ? glm_vec3_dot(dm, ls->rel) / r : 0.0f;
		if (c >= r)
			ls->rel_on = 0;
		else if (c > 0.0f)
			glm_vec3_scale(ls->rel, 1.0f - c / r, ls->rel);
		glm_vec3_copy(t, ls->rel_map);
	} else if (took && ls->fresh) {
		/* the frame the hand took it (ctl_limb_source restarted the ease) */
		glm_vec3_sub(ls->from, t, ls->rel);
		glm_vec3_copy(t, ls->rel_map);
		ls->rel_on = 1;
	}
	if (took) {
		ls->fresh = 0;
		glm_vec3_copy(ls->from, ls->stand);
		ls->step_u = -1.0f;
	}
	leg_hand_target(m, s, ls, l - LIMB_LEFT_LEG, &s->body, t, ls->hand_want);
	leg_step(m, ls, dt, ls->hand_want);
	/* where the foot is headed this frame, eased from where the hand took it */
	ctl_limb_target(m, s, &s->body, l, t);
	if (t[1] - m->ankle_h > ls->shift)
		ls->shift = t[1] - m->ankle_h;
}

static void
limb_want(const struct ctl_model *m, const struct ctl_state *s, const struct ctl_pose *p,
    const struct map_body *body, int l, vec3 want)
{
	const struct ctl_limb_st *ls = &s->limb[l];

	if (ls->src == LSRC_HAND && l < LIMB_LEFT_LEG) {
		ctl_hand_target(m, s, ls->hand, body, want);
	} else if (ls->src == LSRC_HAND) {
		glm_vec3_copy((float *)ls->hand_want, want);
	} else if (ls->src == LSRC_PLANT) {
		glm_vec3_copy((float *)ls->plant, want);
		want[1] = m->ankle_h;
	} else if (ls->src == LSRC_CLIP) {
		glm_vec3_copy((float *)s->clip_foot[l - LIMB_LEFT_LEG], want);
	} else {
		glm_vec3_copy((float *)p->wpos[m->limb[l][2]], want);
	}
	/* A planted or free foot never goes below the floor. */
	if (l >= LIMB_LEFT_LEG && ls->src != LSRC_CLIP && want[1] < m->ankle_h)
		want[1] = m->ankle_h;
}

/* The ease from where the limb was when its source changed: over blend_time, or longer
 * when the way is long, so the end joint never travels faster than body.ease_speed on
 * average (the smoothstep peaks at 1.5 times that). */
static float
limb_ease_time(const struct ctl_model *m, const struct ctl_limb_st *ls, const vec3 want)
{
	float bt = m->cfg.blend_time, d = glm_vec3_distance((float *)ls->from, (float *)want);

	if (m->cfg.ease_speed > 0.0f && d / m->cfg.ease_speed > bt)
		return d / m->cfg.ease_speed;
	return bt;
}

/* Where an easing limb is: from `from` toward want on the smoothstep; a foot that moves
 * along the floor (both ends low: the ankle within 6 cm of its rest height, which a heel
 * rolled onto the ball stays within) steps there instead of sliding, on an arc as high as
 * a quarter of the way (at most 8 cm). */
static inline __attribute__((always_inline)) void
limb_ease_pos(const struct ctl_model *m, const struct ctl_limb_st *ls, int l,
    const vec3 want, vec3 out)
{
	float u = ls->ramp;
	vec3 w;

	glm_vec3_copy((float *)want, w);  /* out may alias want */
	glm_vec3_lerp((float *)ls->from, w, blend_ease(u), out);
	if (l >= LIMB_LEFT_LEG && u < 1.0f && ls->from[1] < m->ankle_h + 0.06f &&
	    w[1] < m->ankle_h + 0.06f) {
		float dx = ls->from[0] - w[0], dz = ls->from[2] - w[2];
		float h = 0.25f * sqrtf(dx * dx + dz * dz);

		if (h > 0.005f) {
			if (h > 0.08f)
				h = 0.08f;
			out[1] += 4.0f * h * u * (1.0f - u);
		}
	}
}

void
ctl_limb_target(const struct ctl_model *m, const struct ctl_state *s,
    const struct map_body *body, int l, vec3 out)
{
	const struct ctl_limb_st *ls = &s->limb[l];

	(void)body;
	if (ls->src == LSRC_HAND && l >= LIMB_LEFT_LEG) {
		glm_vec3_copy((float *)ls->hand_want, out);
	} else {
		glm_vec3_copy((float *)ls->plant, out);
	}
	if (ls->ramp < 1.0f)
		limb_ease_pos(m, ls, l, out, out);
}

/* Below the floor nothing goes: the ankle, the ball and the toe tip of a foot turned by
 * rot (world) with its ankle at target stay at y >= 0 (target is raised). */
static void
foot_above_floor(const struct ctl_model *m, int g, const versor rot, const versor toe_lrot,
    vec3 target)
{
	float low = target[1];
	vec3 b;

	if (m->ball[g] >= 0) {
		qmath_rotate((float *)rot, (float *)m->ball_off[g], b);
		if (target[1] + b[1] < low)
			low = target[1] + b[1];
		if (m->toe[g] >= 0) {
			versor tr;
			vec3 t;

			qmath_mul((float *)rot, (float *)toe_lrot, tr);
			qmath_rotate(tr, m->rest_lpos[m->toe[g]], t);
			if (target[1] + b[1] + t[1] < low)
				low = target[1] + b[1] + t[1];
		}
	}
	if (low < 0.0f)
		target[1] -= low;
}

/* ik.foot = follow: a foot a hand drives takes the glove's pitch and roll (its yaw stays
 * the body's heading), within the ankle's range: pitch from dorsiflexion (toes up) to
 * plantar flexion (toes down), roll from inversion (sole inward) to eversion.  A positive
 * roll lifts the foot's +x edge, the outer edge of the right foot and the inner edge of
 * the left, so the limits swap sides. */
static void
foot_follow(const struct ctl_model *m, const struct ctl_state *s, const struct map_body *body,
    int g, versor out)
{
	const float *lim = m->cfg.ankle_limit, *ypr = s->ypr[s->limb[LIMB_LEFT_LEG + g].hand];
	float pitch = ypr[1], roll = ypr[2];
	float rmin = g == 1 ? -lim[2] : -lim[3], rmax = g == 1 ? lim[3] : lim[2];
	versor q;

	pitch = pitch < -lim[0] ? -lim[0] : pitch > lim[1] ? lim[1] : pitch;
	roll = roll < rmin ? rmin : roll > rmax ? rmax : roll;
	glm_quatv(out, pitch, (vec3){1.0f, 0.0f, 0.0f});
	glm_quatv(q, roll, (vec3){0.0f, 0.0f, 1.0f});
	glm_quat_mul(out, q, out);
	glm_quat_mul((float *)body->rot, out, out);
}

/* The swivel is chosen continuously: the elbow (knee) turns about the shoulder-target
 * line toward where the pole puts it at most ik.swivel_speed, from where it pointed last
 * frame.  A fixed pole cannot serve every direction (some target line is always parallel
 * to it, where its projection flips side in a frame: the elbow swinging across with the
 * hand by the shoulder); remembering the swivel makes that flip a swing.  job->pole
 * becomes the direction to use, across the line. */
/* job->pole_fallback in the world (it holds the body frame's until then): the solve and
 * ik_pole_dir read it only when the pole nears the line, so it is turned only then */
static void
fallback_world(const struct ctl_model *m, const struct map_body *body, int l,
    struct ik_two_bone *job, int *done)
{
	if (*done)
		return;
	map_body_dir_to_world(body, m->ik[l].pole_fallback, job->pole_fallback);
	*done = 1;
}

static void
swivel_pole(const struct ctl_model *m, const struct ctl_limb_st *ls, const struct ctl_pose *p,
    const struct map_body *body, int l, const vec3 target, float dt,
    struct ik_two_bone *job, int *fb_done)
{
	const float *sp = p->wpos[m->limb[l][0]];
	float d, q2, p2, c, sn, step = m->cfg.swivel_speed * dt, cs;
	vec3 u, q, pp, cr;

	glm_vec3_sub((float *)target, (float *)sp, u);
	d = glm_vec3_norm(u);
	if (!(d > 1e-4f) || !(step > 0.0f))
		return;
	glm_vec3_scale(u, 1.0f / d, u);
	glm_vec3_copy((float *)ls->swivel, q);
	glm_vec3_muladds(u, -glm_vec3_dot(q, u), q);
	q2 = glm_vec3_norm2(q);
	/* no memory (a straight limb), or it lies along the new line: the pole as it is */
	if (q2 < 0.04f)
		return;
	if (!ik_pole_dir_alone(job, sp, u, pp)) {
		fallback_world(m, body, l, job, fb_done);
		if (!ik_pole_dir(job, sp, u, pp))
			return;
	}
	p2 = glm_vec3_norm2(pp);
	c = glm_vec3_dot(q, pp);
	/* within this frame's step (cos step by its series: the step is small) */
	cs = 1.0f - 0.5f * step * step * (1.0f - step * step / 12.0f);
	if (step >= 3.14159265f || c >= cs * sqrtf(q2 * p2)) {
		/* the pole stays: the solve's own pole_dir would be this one (the same s,
		 * the same u, bit for bit) */
		glm_vec3_copy(pp, job->pole_dir_ws);
		job->pole_dir_set = 1;
		return;
	}
	glm_vec3_cross(q, pp, cr);
	sn = glm_vec3_dot(u, cr) < 0.0f ? -sinf(step) : sinf(step);
	glm_vec3_scale(q, 1.0f / sqrtf(q2), q);
	glm_vec3_cross(u, q, cr);
	glm_vec3_scale(q, cosf(step), job->pole);
	glm_vec3_muladds(cr, sn, job->pole);
	job->pole_is_point = 0;
}

/* A target inside the fold limit's aim zone (nearer the shoulder or hip than db =
 * FOLD_AIM x the folded reach) cannot be reached, or only just, and its direction from
 * the joint turns fast as it passes by, which would swing the hand around with it.  The
 * aim moves out of the zone instead, by db - d, forward and 30 degrees down (the hand
 * before the chest, below the shoulder, as a person touches it; straight forward swung a
 * hand raised past the shoulder round in front of it, its elbow 4 cm a frame in
 * sync-march.trace).  That is continuous but at one point, up and behind the shoulder
 * (inside the back): no map from the ball onto its surface is continuous everywhere.
 * Arms only (fold_db is 0 for legs). */
static void
fold_aim(const struct ctl_model *m, const struct map_body *body, const struct ctl_pose *p,
    int l, vec3 target)
{
	const float *sp = p->wpos[m->limb[l][0]];
	float in;
	vec3 dir;

	/* no zone (the legs): in would be at most 0 whatever the distance */
	if (!(m->fold_db[l] > 0.0f))
		return;
	in = m->fold_db[l] - glm_vec3_distance((float *)target, (float *)sp);
	if (!(in > 0.0f))
		return;
	map_body_dir_to_world(body, (vec3){0.0f, -0.5f, 0.8660254f}, dir);
	glm_vec3_muladds(dir, in, target);
}

/* Where the mid joint points across the start-end line, for the next frame's swivel. */
static void
swivel_keep(const struct ctl_model *m, struct ctl_limb_st *ls, const struct ctl_pose *p, int l)
{
	const int *c = m->limb[l];
	vec3 u, w;
	float u2, w2;

	glm_vec3_sub((float *)p->wpos[c[2]], (float *)p->wpos[c[0]], u);
	glm_vec3_sub((float *)p->wpos[c[1]], (float *)p->wpos[c[0]], w);
	u2 = glm_vec3_norm2(u);
	if (u2 > 1e-10f)
		glm_vec3_muladds(u, -glm_vec3_dot(w, u) / u2, w);
	w2 = glm_vec3_norm2(w);
	if (w2 > 1e-8f)
		glm_vec3_scale(w, 1.0f / sqrtf(w2), ls->swivel);
	else
		glm_vec3_zero(ls->swivel);
}

/* The weight of the rule that turns the limb's end joint now, against from_rot, while
 * the limb eases after its source changed: the smoothstep of the position's ease, so a
 * hand (ik.wrist = follow) or a foot (ik.foot = follow) turns with the limb instead of
 * snapping to or from the glove's orientation.  1 when there is nothing to ease: no
 * rotation kept yet, or a clip on either side (the clip's entry and end fade their own
 * feet). */
static float
end_ease(const struct ctl_limb_st *ls)
{
	const float *q = ls->from_rot;

	if (!(ls->ramp < 1.0f) || ls->src == LSRC_CLIP || ls->from_src == LSRC_CLIP ||
	    q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] < 0.5f)
		return 1.0f;
	return blend_ease(ls->ramp);
}

/* out = from_rot toward rule by w (nlerp on rule's hemisphere); out may alias rule. */
static void
end_blend(const struct ctl_limb_st *ls, float w, const versor rule, versor out)
{
	float dot = glm_vec4_dot((float *)ls->from_rot, (float *)rule), sgn = dot < 0.0f ? -1.0f :
	    1.0f;

	for (int i = 0; i < 4; i++)
		out[i] = (1.0f - w) * sgn * ls->from_rot[i] + w * rule[i];
	qmath_normalize(out);
}

static void
limb_solve(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const struct map_body *body, int l, vec3 target, float dt, struct ik_result *r)
{
	struct ik_two_bone job = m->ik[l];
	float ew = end_ease(&s->limb[l]);
	int fb_done = 0;  /* job.pole_fallback is the world's (fallback_world) */

	map_body_dir_to_world(body, m->pole_bs[l], job.pole);
	if (l >= LIMB_LEFT_LEG) {
		int g = l - LIMB_LEFT_LEG;

		/* The foot: as the clip turns it, or flat on the floor, rolling onto the
		 * ball when a planted foot is out of the hip's reach; the toes stay flat. */
		if (s->limb[l].src == LSRC_CLIP) {
			glm_quat_copy(s->clip_foot_rot[g], job.wrist_ws);
			foot_above_floor(m, g, job.wrist_ws, m->ball[g] >= 0 ?
			    p->lrot[m->ball[g]] : (versor){0.0f, 0.0f, 0.0f, 1.0f}, target);
		} else if (s->limb[l].src == LSRC_HAND && m->cfg.foot == CFG_WRIST_FOLLOW) {
			foot_follow(m, s, body, g, job.wrist_ws);
			if (ew < 1.0f)
				end_blend(&s->limb[l], ew, job.wrist_ws, job.wrist_ws);
			if (m->ball[g] >= 0)
				glm_quat_identity(p->lrot[m->ball[g]]);
			foot_above_floor(m, g, job.wrist_ws, (versor){0.0f, 0.0f, 0.0f, 1.0f},
			    target);
		} else {
			float phi = 0.0f;

			if (s->limb[l].src == LSRC_PLANT)
				phi = ctl_body_heel(m, g, p->wpos[m->limb[l][0]], target,
				    body->rot, m->cfg.leg_reach * m->leg_len[g], target);
			qmath_quatv(job.wrist_ws, phi, (vec3){1.0f, 0.0f, 0.0f});
			qmath_mul(body->rot, job.wrist_ws, job.wrist_ws);
			if (m->ball[g] >= 0)
				qmath_quatv(p->lrot[m->ball[g]], -phi,
				    (vec3){1.0f, 0.0f, 0.0f});
			if ((s->limb[l].rot_ease && s->limb[l].ramp < 1.0f) || ew < 1.0f) {
				if (s->limb[l].rot_ease && s->limb[l].ramp < 1.0f)
					glm_quat_slerp(s->limb[l].from_rot, job.wrist_ws,
					    blend_ease(s->limb[l].ramp), job.wrist_ws);
				else
					/* a foot coming down from ik.foot = follow flattens as
					 * it comes */
					end_blend(&s->limb[l], ew, job.wrist_ws, job.wrist_ws);
				foot_above_floor(m, g, job.wrist_ws, m->ball[g] >= 0 ?
				    p->lrot[m->ball[g]] : (versor){0.0f, 0.0f, 0.0f, 1.0f}, target);
			}
		}
		job.wrist = IK_WRIST_WORLD;
	} else if (s->limb[l].src != LSRC_HAND) {
		job.wrist = IK_WRIST_KEEP;
	} else if (job.wrist == IK_WRIST_WORLD) {
		versor g;

		/* The glove's orientation turns the hand from its neutral, palm-down pose. */
		map_quat_from_ypr(s->ypr[s->limb[l].hand], g);
		glm_quat_mul((float *)body->rot, g, job.wrist_ws);
		glm_quat_mul(job.wrist_ws, (float *)m->posture[POSTURE_NEUTRAL][m->limb[l][2]],
		    job.wrist_ws);
	}
	glm_vec3_copy(target, job.target);
	fold_aim(m, body, p, l, job.target);
	swivel_pole(m, &s->limb[l], p, body, l, job.target, dt, &job, &fb_done);
	/* a solve that works its pole out may need the fallback */
	if (!job.pole_dir_set)
		fallback_world(m, body, l, &job, &fb_done);
	ik_two_bone_run(&job, &m->skel, p->lrot, p->lpos, p->wrot, p->wpos, r);
	if (l < LIMB_LEFT_LEG && job.wrist == IK_WRIST_WORLD) {
		ctl_body_wrist(m, l, p->lrot, m->limb[l][1], m->limb[l][2]);
		ik_subtree_fk(&m->skel, m->limb[l][1], p->lrot, p->lpos, p->wrot, p->wpos);
	}
	if (l < LIMB_LEFT_LEG && ew < 1.0f) {
		/* the hand's world rotation, from where it was toward the rule's (world, since
		 * ik.wrist = follow gives the hand's twist to the forearm, which snaps back) */
		int end = m->limb[l][2], par = m->skel.parent[end];
		versor w, inv;

		end_blend(&s->limb[l], ew, p->wrot[end], w);
		glm_quat_conjugate(p->wrot[par], inv);
		qmath_mul(inv, w, p->lrot[end]);
		qmath_normalize(p->lrot[end]);
		ik_subtree_fk(&m->skel, end, p->lrot, p->lpos, p->wrot, p->wpos);
	}
}

/* An arm easing back to the pose: its chain's local rotations from where they were when
 * the hand let go (last frame's, on the first frame) toward the pose's, on the ease's
 * smoothstep; then its sub-tree's world transforms. */
static void
arm_to_pose(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, int l,
    int first)
{
	struct ctl_limb_st *ls = &s->limb[l];
	float w = blend_ease(ls->ramp);

	for (int k = 0; k < 3; k++) {
		int j = m->limb[l][k];
		float *q = p->lrot[j], dot, sg;

		if (first)
			glm_quat_copy(s->prev_rot[j], ls->pose_from[k]);
		dot = glm_vec4_dot(ls->pose_from[k], q);
		sg = dot < 0.0f ? -1.0f : 1.0f;
		for (int i = 0; i < 4; i++)
			q[i] = (1.0f - w) * sg * ls->pose_from[k][i] + w * q[i];
		qmath_normalize(q);
	}
	ik_subtree_fk(&m->skel, m->limb[l][0], p->lrot, p->lpos, p->wrot, p->wpos);
}

void
ctl_pose_limbs(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const struct map_body *body, float dt, struct ctl_view *v)
{
	for (int l = 0; l < LIMB_COUNT; l++) {
		struct ctl_limb_st *ls = &s->limb[l];
		int end = m->limb[l][2];
		struct ik_result r = {0, 0.0f};
		vec3 want, target;

		int ik = limb_runs_ik(ls), first;

		limb_want(m, s, p, body, l, want);
		/* ik was decided before the advance, as ctl_pose_fk decided it. */
		first = ls->ramp < 1.0f && ls->dur <= 0.0f;
		if (first && ls->src == LSRC_POSE && s->family == CTL_MOTION && s->play.time <= 0.0) {
			/* a clip took the arm: its entry offset already starts it from the
			 * pose on screen (clip_entry), nothing more to ease */
			ls->ramp = 1.0f;
			ik = 0;
		}
		if (ls->ramp < 1.0f) {
			if (ls->dur <= 0.0f)
				ls->dur = limb_ease_time(m, ls, want);
			ls->ramp = ls->dur > 0.0f ? ls->ramp + dt / ls->dur : 1.0f;
			if (ls->ramp > 1.0f)
				ls->ramp = 1.0f;
		}
		if (!ik) {
			glm_vec3_copy(p->wpos[end], target);
			r.reached = 1;
		} else if (ls->src == LSRC_POSE) {
			/* an arm let go turns back into the pose joint by joint (the pose may
			 * be a clip's that starts from the screen's), not by IK toward the
			 * pose's hand, whose elbow would jump to the pose's as the ease ends */
			arm_to_pose(m, s, p, l, first);
			glm_vec3_copy(p->wpos[end], target);
			r.reached = 1;
		} else {
			limb_ease_pos(m, ls, l, want, target);
			limb_solve(m, s, p, body, l, target, dt, &r);
		}
		swivel_keep(m, ls, p, l);
		glm_quat_copy(p->wrot[end], ls->end_rot);
		glm_vec3_copy(p->wpos[end], ls->eff);
		if (ls->src == LSRC_HAND && l >= LIMB_LEFT_LEG)
			glm_vec3_copy(ls->eff, ls->plant);
		glm_vec3_copy(target, v->target[l]);
		v->reached[l] = r.reached;
		v->driven[l] = ls->src == LSRC_HAND;
	}
}
