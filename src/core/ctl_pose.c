/* ctl_pose.c - the pose side of the control step: the character's joints and limbs found
 * at load, the base pose per family (posture blend, clip with blend in/out), finger curl,
 * and the four limbs solved by two-bone IK with eased targets. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/blend.h"
#include "core/ctl_int.h"
#include "core/qmath.h"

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
}

/* Largest s in [0, 1] such that the pelvis displaced by s d keeps both hips within reach
 * of their planted feet; hip[] are the hip positions for s = 1.  The reach test is
 * monotone enough along one segment for a short bisection. */
static float
pelvis_reach(const struct ctl_model *m, struct ctl_state *s, vec3 hip[2], vec3 d)
{
	float lo = 0.0f, hi = 1.0f;

	for (int it = 0; it < 12; it++) {
		float mid = it == 0 ? 1.0f : 0.5f * (lo + hi);
		int ok = 1;

		for (int g = 0; g < 2; g++) {
			vec3 h;

			glm_vec3_scale(d, mid - 1.0f, h);
			glm_vec3_add(hip[g], h, h);
			if (glm_vec3_distance(h, s->limb[LIMB_LEFT_LEG + g].eff) >
			    m->cfg.leg_reach * m->leg_len[g])
				ok = 0;
		}
		if (it == 0 && ok)
			return 1.0f;
		if (ok)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

/* Pelvis for waist control: the rest pelvis moved by the waist point's displacement
 * (scaled by the posture's amount), no lower than a deep squat, then pulled back along
 * the displacement until both planted feet are within reach. */
static void
waist_pelvis(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const float waist[3], float amount)
{
	vec3 base_bs = {0.0f, m->pelvis_h, 0.0f}, d_bs, d, base, hip[2];
	float floor_y = m->cfg.min_pelvis * m->pelvis_h, k;

	for (int a = 0; a < 3; a++)
		d_bs[a] = (waist[a] - m->rest_waist[a]) * amount;
	if (base_bs[1] + d_bs[1] < floor_y)
		d_bs[1] = floor_y - base_bs[1];
	map_body_to_world(&s->body, base_bs, base);
	map_body_dir_to_world(&s->body, d_bs, d);
	glm_vec3_add(base, d, p->lpos[m->hips]);
	for (int g = 0; g < 2; g++) {
		int j = m->limb[LIMB_LEFT_LEG + g][0];
		vec3 o;

		/* The thigh hangs off the pelvis (or a chain of rest-posed joints under it). */
		glm_vec3_zero(o);
		for (int c = j; c > m->hips && c >= 0; c = m->skel.parent[c])
			glm_vec3_add(o, p->lpos[c], o);
		glm_quat_rotatev(p->lrot[m->hips], o, o);
		glm_vec3_add(p->lpos[m->hips], o, hip[g]);
	}
	k = pelvis_reach(m, s, hip, d);
	glm_vec3_scale(d, k, d);
	glm_vec3_add(base, d, p->lpos[m->hips]);
}

void
ctl_pose_waist(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const float waist[3], float amount)
{
	float e = blend_ease(amount);

	p->n = m->n;
	memcpy(p->lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	memcpy(p->lrot, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	if (e > 0.0f) {
		versor *pose[POSTURE_COUNT], out[CTL_MAX_NODES];
		float w[POSTURE_COUNT];
		vec3 q[POSTURE_COUNT], x = {waist[0], waist[1], waist[2]};

		for (int k = 0; k < POSTURE_COUNT; k++) {
			pose[k] = (versor *)m->pvar[k];
			glm_vec3_copy((float *)m->posture_q[k], q[k]);
		}
		/* The kernel runs on the floor plane: up/down moves the pelvis, not the
		 * posture. */
		x[1] = m->rest_waist[1];
		blend_weights(q, POSTURE_COUNT, x, w);
		blend_poses(pose, w, POSTURE_COUNT, m->nvar, out);
		if (e < 1.0f)
			blend_pair(pose[POSTURE_NEUTRAL], out, e, m->nvar, out);
		for (int i = 0; i < m->nvar; i++)
			glm_quat_copy(out[i], p->lrot[m->var[i]]);
	}
	glm_quat_mul(s->body.rot, p->lrot[m->hips], p->lrot[m->hips]);
	if (e > 0.0f) {
		waist_pelvis(m, s, p, waist, e);
	} else {
		vec3 base_bs = {0.0f, m->pelvis_h, 0.0f};

		map_body_to_world(&s->body, base_bs, p->lpos[m->hips]);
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
	glm_quat_mul(out, inv, out);
	glm_quat_normalize(out);
}

/* The clip blends out toward the neutral posture standing where the clip's pelvis is:
 * same x/z and heading, rest height.  That is the pose position control resumes with. */
static void
clip_blend_out(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p,
    float w)
{
	versor target[CTL_MAX_NODES], yaw;
	vec3 root;

	memcpy(target, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	ctl_clip_facing(m, s->motion, p->lrot[m->hips], yaw);
	glm_quat_mul(yaw, target[m->hips], target[m->hips]);
	glm_vec3_copy(p->lpos[m->hips], root);
	root[1] = m->pelvis_h;
	blend_pair(target, p->lrot, w, m->n, p->lrot);
	blend_pair_positions(&root, &p->lpos[m->hips], w, 1, &p->lpos[m->hips]);
}

void
ctl_pose_clip(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p)
{
	const struct clip *c = &m->clip[s->motion];
	const struct cfg_motion *row = &m->cfg.motion[s->motion];
	double bt = m->cfg.blend_time;

	p->n = m->n;
	memcpy(p->lrot, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	memcpy(p->lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	clip_cursor_sample(&s->cur, c, p->lrot, p->lpos);
	/* Blend in from the pose the clip started from; playing backward after a
	 * cancellation returns to it exactly at time 0. */
	if (s->play.cycle == 0 && bt > 0.0 && s->play.time < bt) {
		float w = blend_ease((float)(s->play.time / bt));

		blend_pair((versor *)s->entry_rot, p->lrot, w, m->n, p->lrot);
		blend_pair_positions(&s->entry_root, &p->lpos[m->hips], w, 1,
		    &p->lpos[m->hips]);
	}
	if (s->play.dir == PLAY_FORWARD && (!row->cyclic || s->play.ending) && bt > 0.0 &&
	    c->length - s->play.time < bt)
		clip_blend_out(m, s, p, blend_ease((float)((c->length - s->play.time) / bt)));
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
					glm_quat_mul(p->lrot[j], s->fq[h][f][k], p->lrot[j]);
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

	for (int l = 0; l < LIMB_COUNT; l++)
		if (limb_runs_ik(&s->limb[l]))
			skip |= m->below_end[l];
	for (int i = 0; i < m->n; i++) {
		int par = m->skel.parent[i];
		vec3 t;

		if (skip >> i & 1u)
			continue;
		if (par < 0) {
			glm_quat_copy(p->lrot[i], p->wrot[i]);
			glm_vec3_copy(p->lpos[i], p->wpos[i]);
			continue;
		}
		qmath_mul(p->wrot[par], p->lrot[i], p->wrot[i]);
		qmath_rotate(p->wrot[par], p->lpos[i], t);
		glm_vec3_add(p->wpos[par], t, p->wpos[i]);
	}
}

void
ctl_limb_source(struct ctl_state *s, int limb, int src, int hand)
{
	struct ctl_limb_st *ls = &s->limb[limb];

	if (ls->src == src && (src != LSRC_HAND || ls->hand == hand))
		return;
	ls->src = src;
	ls->hand = hand;
	ls->ramp = 0.0f;
	glm_vec3_copy(ls->eff, ls->from);
	if (src == LSRC_PLANT)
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

	/* Sync: the opposite leg mirrors x, so arm and leg move outward together. */
	if (leg != hand)
		n[0] = -n[0];
	map_range(&m->cfg.range_foot[leg], n, bs);
	if (bs[1] < m->ankle_h)
		bs[1] = m->ankle_h;
	map_body_to_world(body, bs, out);
}

static void
limb_want(const struct ctl_model *m, const struct ctl_state *s, const struct ctl_pose *p,
    const struct map_body *body, int l, vec3 want)
{
	const struct ctl_limb_st *ls = &s->limb[l];

	if (ls->src == LSRC_HAND && l < LIMB_LEFT_LEG) {
		ctl_hand_target(m, s, ls->hand, body, want);
	} else if (ls->src == LSRC_HAND) {
		ctl_foot_target(m, s, ls->hand, l - LIMB_LEFT_LEG, body, want);
	} else if (ls->src == LSRC_PLANT) {
		glm_vec3_copy((float *)ls->plant, want);
		want[1] = m->ankle_h;
	} else {
		glm_vec3_copy((float *)p->wpos[m->limb[l][2]], want);
	}
	/* A planted or free foot never goes below the floor. */
	if (l >= LIMB_LEFT_LEG && want[1] < m->ankle_h)
		want[1] = m->ankle_h;
}

static void
limb_solve(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const struct map_body *body, int l, const vec3 target, struct ik_result *r)
{
	struct ik_two_bone job = m->ik[l];

	glm_vec3_copy((float *)target, job.target);
	map_body_dir_to_world(body, m->pole_bs[l], job.pole);
	map_body_dir_to_world(body, m->ik[l].pole_fallback, job.pole_fallback);
	if (l < LIMB_LEFT_LEG && s->limb[l].src != LSRC_HAND) {
		job.wrist = IK_WRIST_KEEP;
	} else if (job.wrist == IK_WRIST_WORLD) {
		versor g;

		/* The glove's orientation turns the hand from its neutral, palm-down pose. */
		map_quat_from_ypr(s->ypr[s->limb[l].hand], g);
		glm_quat_mul((float *)body->rot, g, job.wrist_ws);
		glm_quat_mul(job.wrist_ws, (float *)m->posture[POSTURE_NEUTRAL][m->limb[l][2]],
		    job.wrist_ws);
	}
	ik_two_bone_run(&job, &m->skel, p->lrot, p->lpos, p->wrot, p->wpos, r);
}

void
ctl_pose_limbs(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const struct map_body *body, float dt, struct ctl_view *v)
{
	float bt = m->cfg.blend_time;

	for (int l = 0; l < LIMB_COUNT; l++) {
		struct ctl_limb_st *ls = &s->limb[l];
		int end = m->limb[l][2];
		struct ik_result r = {0, 0.0f};
		vec3 want, target;

		int ik = limb_runs_ik(ls);

		/* ik was decided before the advance, as ctl_pose_fk decided it. */
		ls->ramp = bt > 0.0f ? ls->ramp + dt / bt : 1.0f;
		if (ls->ramp > 1.0f)
			ls->ramp = 1.0f;
		limb_want(m, s, p, body, l, want);
		if (!ik) {
			glm_vec3_copy(p->wpos[end], target);
			r.reached = 1;
		} else {
			glm_vec3_lerp(ls->from, want, blend_ease(ls->ramp), target);
			limb_solve(m, s, p, body, l, target, &r);
		}
		glm_vec3_copy(p->wpos[end], ls->eff);
		if (ls->src == LSRC_HAND && l >= LIMB_LEFT_LEG)
			glm_vec3_copy(ls->eff, ls->plant);
		glm_vec3_copy(target, v->target[l]);
		v->reached[l] = r.reached;
		v->driven[l] = ls->src == LSRC_HAND;
	}
}
