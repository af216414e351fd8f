/* SPDX-License-Identifier: MIT */
/* retarget.c - a mocap BVH onto the character, once at load (retarget.h): up axis and
 * unit detection, rest-pose alignment in world space, root scaled by leg length, feet on
 * the source's floor through the leg IK of ik.c.
 *
 * Alignment: G turns the character's rest body frame (right, up, forward from the hips,
 * the legs and the neck) into the source's.  A character bone j driven by source joint s
 * gets the world rotation W_c[j] = W_s[s] R_j with R_j = arc(G d_c -> d_s) G, where d_c
 * and d_s are the bone's rest directions on both skeletons: whatever either rest pose is
 * (T, A, lying on its side), the bone then points where the source bone points, and its
 * twist follows the source's. */
#include "core/model/retarget.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/file.h"
#include "core/model/ik.h"
#include "core/base/qmath.h"

#define RT_SAMPLE_FRAMES 30   /* frames the up axis is judged over */
#define RT_REACH 1.0f         /* of a leg's length: a target farther lowers the hips */
#define RT_CONTACT 0.03f      /* m: a foot this near its floor is on it */
#define RT_SOFTEN 0.98f       /* of a leg's length: where the leg IK starts softening */

static void
add_warning(char *w, size_t n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void
add_warning(char *w, size_t n, const char *fmt, ...)
{
	size_t o = strlen(w);
	va_list ap;

	if (o + 3 >= n)
		return;
	if (o > 0) {
		memcpy(w + o, "; ", 3);
		o += 2;
	}
	va_start(ap, fmt);
	vsnprintf(w + o, n - o, fmt, ap);
	va_end(ap);
}

/* The shortest rotation taking unit a onto unit b; opposite vectors turn half a turn
 * about an axis perpendicular to a. */
static void
arc(const vec3 a, const vec3 b, versor q)
{
	float d = glm_vec3_dot((float *)a, (float *)b);
	vec3 c;

	if (d < -0.99999f) {
		vec3 t = { 1.0f, 0.0f, 0.0f };

		if (fabsf(a[0]) > 0.9f)
			t[0] = 0.0f, t[1] = 1.0f;
		glm_vec3_cross((float *)a, t, c);
		glm_vec3_normalize(c);
		q[0] = c[0], q[1] = c[1], q[2] = c[2], q[3] = 0.0f;
		return;
	}
	glm_vec3_cross((float *)a, (float *)b, c);
	q[0] = c[0], q[1] = c[1], q[2] = c[2], q[3] = 1.0f + d;
	qmath_normalize(q);
}

/* v minus its component along unit u. */
static void
reject(vec3 v, vec3 u)
{
	float d = glm_vec3_dot(v, u);

	for (int a = 0; a < 3; a++)
		v[a] -= d * u[a];
}

/* ---- up axis and units ----------------------------------------------------------- */

/* Turn every offset, position and rotation of b by q and scale lengths by k: the same
 * as reading the file in the turned axes and other units. */
static void
bvh_transform(struct bvh *b, const versor q, float k)
{
	versor qi;
	size_t np = (size_t)b->nframes * (size_t)b->skel.n;

	glm_quat_conjugate((float *)q, qi);
	for (int i = 0; i < b->skel.n; i++) {
		qmath_rotate(q, b->skel.offset[i], b->skel.offset[i]);
		glm_vec3_scale(b->skel.offset[i], k, b->skel.offset[i]);
	}
	for (size_t i = 0; i < np; i++) {
		qmath_rotate(q, b->pos[i], b->pos[i]);
		glm_vec3_scale(b->pos[i], k, b->pos[i]);
		qmath_mul(q, b->rot[i], b->rot[i]);
		qmath_mul(b->rot[i], qi, b->rot[i]);
		qmath_normalize(b->rot[i]);
	}
}

/* Lowest point of a foot: the joint and everything below it. */
static float
foot_low(const struct skel *s, int foot, vec3 *w)
{
	float lo = w[foot][1];

	for (int i = foot + 1, end = skel_subtree_end(s, foot); i < end; i++)
		if (w[i][1] < lo)
			lo = w[i][1];
	return lo;
}

static int
top_role(const struct rt_roles *r)
{
	return r->node[RT_HEAD] >= 0 ? r->node[RT_HEAD] : r->node[RT_NECK];
}

/* 1 when i is j or below it. */
static int
is_below(const struct skel *s, int i, int j)
{
	return i >= j && i < skel_subtree_end(s, j);
}

/* Standing height: the rest pose of the body (the hips and everything below them)
 * along its own up, the hips-to-head direction, so a rest pose lying down still counts. */
static double
standing_height(const struct bvh *b, const struct rt_roles *r)
{
	vec3 w[SKEL_MAX_NODES], up;
	int hips = r->node[RT_HIPS], top = top_role(r);
	float lo = 0.0f, hi = 0.0f;

	skel_rest_positions(&b->skel, w);
	glm_vec3_sub(w[top], w[hips], up);
	if (!(glm_vec3_norm(up) > 0.0f))
		return 0.0;
	glm_vec3_normalize(up);
	for (int i = hips; i < b->skel.n; i++) {
		float h;

		if (!is_below(&b->skel, i, hips))
			continue;
		h = glm_vec3_dot(w[i], up);
		if (i == hips || h < lo)
			lo = h;
		if (i == hips || h > hi)
			hi = h;
	}
	return hi - lo;
}

static void
set_up_name(struct bvh_units *u, int axis, int sign)
{
	u->up[0] = sign > 0 ? '+' : '-';
	u->up[1] = (char)('x' + axis);
	u->up[2] = '\0';
}

/* The rotation that takes control axis `axis` with `sign` onto +y. */
static void
up_rotation(int axis, int sign, versor q)
{
	float h = (float)(GLM_PI / 4.0);

	glm_quat_identity(q);
	if (axis == 1 && sign < 0)
		q[0] = 1.0f, q[3] = 0.0f;
	else if (axis == 2)
		q[0] = -sign * sinf(h), q[3] = cosf(h);
	else if (axis == 0)
		q[2] = sign * sinf(h), q[3] = cosf(h);
}


/* The feet-to-head direction summed over the first frames (the rest pose when there are
 * none); its dominant control axis, or -1 when no axis dominates. */
static int
find_up(const struct bvh *b, const struct rt_roles *r, int *sign)
{
	int n = b->skel.n, nf = b->nframes < RT_SAMPLE_FRAMES ? b->nframes : RT_SAMPLE_FRAMES;
	int top = top_role(r), lf = r->node[RT_L_FOOT], rf = r->node[RT_R_FOOT], axis = -1;
	vec3 v = {0.0f, 0.0f, 0.0f}, wpos[SKEL_MAX_NODES];
	versor wrot[SKEL_MAX_NODES];
	float best = 0.0f;

	for (int f = 0; f < (nf > 0 ? nf : 1); f++) {
		vec3 d, mid;

		if (nf > 0)
			skel_fk(&b->skel, 0, b->rot + (size_t)f * (size_t)n,
			    b->pos + (size_t)f * (size_t)n, wrot, wpos);
		else
			skel_rest_positions(&b->skel, wpos);
		glm_vec3_center(wpos[lf], wpos[rf], mid);
		glm_vec3_sub(wpos[top], mid, d);
		glm_vec3_add(v, d, v);
	}
	for (int a = 0; a < 3; a++)
		if (fabsf(v[a]) > best)
			best = fabsf(v[a]), axis = a;
	if (axis < 0 || !(best >= 0.7f * glm_vec3_norm(v)))
		return -1;
	*sign = v[axis] > 0.0f ? 1 : -1;
	return axis;
}

void
bvh_units_detect(struct bvh *b, char up_given, double scale_given, struct bvh_units *u)
{
	static const struct { const char *name; double m; } units[] = {
		{ "centimetres", 0.01 }, { "metres", 1.0 }, { "millimetres", 0.001 },
		{ "inches", 0.0254 }, { "CMU units (1/0.45 in)", 0.0254 / 0.45 },
	};
	struct rt_roles r;
	int axis = 1, sign = 1;
	double h, hu, s = 0.0;
	versor q;

	memset(u, 0, sizeof(*u));
	set_up_name(u, up_given == 'z' ? 2 : 1, 1);
	u->scale = b->scale;
	rt_find_roles(&b->skel, &r);
	if (b->skel.n < 2 || r.node[RT_HIPS] < 0 || top_role(&r) < 0 ||
	    r.node[RT_L_FOOT] < 0 || r.node[RT_R_FOOT] < 0) {
		snprintf(u->up_how, sizeof(u->up_how), "%s", up_given ? "given (--up)" :
		    "as read: no head and feet to judge by");
		snprintf(u->scale_how, sizeof(u->scale_how), "%s", scale_given > 0 ?
		    "given (--scale)" : b->scale == 1.0 ? "automatic: metres (rest height "
		    "under 3 units; no legs and head to judge by)" : "automatic: centimetres "
		    "(rest height 3 units or more; no legs and head to judge by)");
		u->height = bvh_rest_height(b);
		u->standing = 0;
		return;
	}
	if (up_given) {
		snprintf(u->up_how, sizeof(u->up_how), "given (--up)");
	} else if ((axis = find_up(b, &r, &sign)) < 0) {
		snprintf(u->up_how, sizeof(u->up_how), "as read: feet to head is along no axis");
	} else {
		/* the loader mirrored x: control -x is the file's +x */
		set_up_name(u, axis, axis == 0 ? -sign : sign);
		snprintf(u->up_how, sizeof(u->up_how), "detected: feet to head over the first "
		    "%d frames", b->nframes < RT_SAMPLE_FRAMES ? (b->nframes > 0 ? b->nframes : 1) :
		    RT_SAMPLE_FRAMES);
		if (axis != 1 || sign < 0) {
			up_rotation(axis, sign, q);
			bvh_transform(b, q, 1.0f);
			b->up = axis == 2 && sign > 0 ? 'z' : b->up;
		}
	}
	h = standing_height(b, &r);
	u->standing = 1;
	hu = h / b->scale;
	if (scale_given > 0) {
		snprintf(u->scale_how, sizeof(u->scale_how), "given (--scale)");
		u->height = h;
		return;
	}
	for (size_t k = 0; k < sizeof(units) / sizeof(units[0]) && s == 0.0; k++) {
		if (hu * units[k].m >= 1.4 && hu * units[k].m <= 2.0) {
			s = units[k].m;
			snprintf(u->scale_how, sizeof(u->scale_how), "detected: %s (standing "
			    "height %.4g units)", units[k].name, hu);
		}
	}
	if (s == 0.0 && hu > 0.0) {
		s = 1.70 / hu;
		snprintf(u->scale_how, sizeof(u->scale_how), "assumed 1.70 m tall: no unit of "
		    "m, cm, mm, inches or CMU makes %.4g units a person", hu);
	} else if (s == 0.0) {
		s = b->scale;
		snprintf(u->scale_how, sizeof(u->scale_how), "as read: zero standing height");
	}
	glm_quat_identity(q);
	if (s != b->scale)
		bvh_transform(b, q, (float)(s / b->scale));
	b->scale = s;
	u->scale = s;
	u->height = hu * s;
}

/* ---- retargeting ------------------------------------------------------------------ */

/* Everything one job keeps: the pairing, the alignments and per-frame scratch. */
struct job {
	const struct bvh *src;
	const struct skel *chr;
	const char *name;
	struct rt_roles rs, rc;      /* roles on the source and on the character */
	int src_of[SKEL_MAX_NODES];  /* source joint driving each character joint, or -1 */
	unsigned char spine[SKEL_MAX_NODES]; /* character joints spread over the source spine */
	int cspine[SKEL_MAX_NODES], ncspine; /* character spine joints, hips first excluded */
	int sspine[SKEL_MAX_NODES], nsspine; /* source spine joints, the same way */
	versor align[SKEL_MAX_NODES];/* R_j per character node */
	versor g;                    /* character rest body frame -> source rest body frame */
	float k;                     /* character leg length / source leg length */
	vec3 hip_mid;                /* character: root to the middle of the hip joints, rest */
	float lift;                  /* m the character's root is raised over the scaled
	                              * source's: its ankle height over its soles, less the
	                              * source's (scaled) ankle height with the foot planted */
	float floor;                 /* source floor height (lowest foot over the clip) */
	vec3 crest[SKEL_MAX_NODES], srest[SKEL_MAX_NODES];
	struct ik_two_bone leg[2];
	char *warning;
	size_t wn;
};

static int
rt_fail(struct gp_error *err, int code, const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int
rt_fail(struct gp_error *err, int code, const char *name, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return gp_error_set(err, code, name, 0, 0, "%s", msg);
}

/* Rest body frame as a rotation: columns right (left hip to right hip, or the upper arms
 * when the hips coincide), up (hips to neck or head) and forward = right x up. */
static int
body_frame(const struct rt_roles *r, vec3 *rest, versor q)
{
	vec3 up, right, fwd;
	mat3 m;
	int top = top_role(r), pairs[2][2] = {
		{ r->node[RT_L_UPPER_LEG], r->node[RT_R_UPPER_LEG] },
		{ r->node[RT_L_UPPER_ARM], r->node[RT_R_UPPER_ARM] } };

	if (top < 0)
		return -1;
	glm_vec3_sub(rest[top], rest[r->node[RT_HIPS]], up);
	if (!(glm_vec3_norm(up) > 1e-6f))
		return -1;
	glm_vec3_normalize(up);
	for (int p = 0; p < 2; p++) {
		if (pairs[p][0] < 0 || pairs[p][1] < 0)
			continue;
		glm_vec3_sub(rest[pairs[p][1]], rest[pairs[p][0]], right);
		reject(right, up);
		if (glm_vec3_norm(right) > 1e-6f * glm_vec3_norm(up) &&
		    glm_vec3_norm(right) > 1e-6f) {
			glm_vec3_normalize(right);
			glm_vec3_cross(right, up, fwd);
			glm_vec3_copy(right, m[0]);
			glm_vec3_copy(up, m[1]);
			glm_vec3_copy(fwd, m[2]);
			glm_mat3_quat(m, q);
			qmath_normalize(q);
			return 0;
		}
	}
	return -1;
}

/* Path from hips (excluded) to top (excluded), hips first; -1 when top is not below. */
static int
spine_path(const struct skel *s, int hips, int top, int *out)
{
	int n = 0, tmp[SKEL_MAX_NODES];

	if (hips < 0 || top < 0 || !is_below(s, top, hips) || top == hips)
		return -1;
	for (int i = s->parent[top]; i > hips; i = s->parent[i])
		tmp[n++] = i;
	for (int i = 0; i < n; i++)
		out[i] = tmp[n - 1 - i];
	return n;
}

static float
leg_length(vec3 *rest, const struct rt_roles *r, int side)
{
	int u = r->node[side ? RT_R_UPPER_LEG : RT_L_UPPER_LEG];
	int l = r->node[side ? RT_R_LOWER_LEG : RT_L_LOWER_LEG];
	int f = r->node[side ? RT_R_FOOT : RT_L_FOOT];

	return glm_vec3_distance((float *)rest[u], (float *)rest[l]) +
	    glm_vec3_distance((float *)rest[l], (float *)rest[f]);
}

/* Pair character joints with source joints: roles, then the map file. */
static int
pair_joints(struct job *J, const char *map_path, struct gp_error *err)
{
	const struct skel *chr = J->chr, *src = &J->src->skel;
	int rc;

	for (int i = 0; i < chr->n; i++)
		J->src_of[i] = -1;
	for (int k = 0; k < RT_NROLES; k++)
		if (J->rc.node[k] >= 0 && J->rs.node[k] >= 0)
			J->src_of[J->rc.node[k]] = J->rs.node[k];
	if (map_path != NULL && (rc = rt_map_read(map_path, chr, src, J->src_of, err)) != 0)
		return rc;
	/* the source's roles are what the pairing says they are */
	for (int k = 0; k < RT_NROLES; k++)
		J->rs.node[k] = J->rc.node[k] >= 0 ? J->src_of[J->rc.node[k]] : -1;
	return GP_OK;
}

static int
check_source(struct job *J, struct gp_error *err)
{
	const struct skel *src = &J->src->skel;
	static const int legs[] = { RT_HIPS, RT_L_UPPER_LEG, RT_L_LOWER_LEG, RT_L_FOOT,
		RT_R_UPPER_LEG, RT_R_LOWER_LEG, RT_R_FOOT };
	char missing[160] = "";
	float ll, lr;

	if (skel_joint_count(src) < 2)
		return rt_fail(err, GP_EINVAL, J->name, "a single joint is no body to retarget");
	for (size_t k = 0; k < sizeof(legs) / sizeof(legs[0]); k++)
		if (J->rs.node[legs[k]] < 0)
			add_warning(missing, sizeof(missing), "%s", rt_role_name(legs[k]));
	if (missing[0] != '\0')
		return rt_fail(err, GP_EINVAL, J->name, "no legs to retarget: no %s found by "
		    "name (%s) or by topology; name them in a map file (glovepup.conf(5))",
		    missing, J->rs.how != NULL ? J->rs.how : "no convention");
	ll = leg_length(J->srest, &J->rs, 0);
	lr = leg_length(J->srest, &J->rs, 1);
	if (!(ll > 0.0f) || !(lr > 0.0f))
		return rt_fail(err, GP_EINVAL, J->name, "a leg has zero length at rest");
	if (fabsf(ll - lr) > 0.1f * (ll + lr) / 2.0f)
		add_warning(J->warning, J->wn, "%s: mismatched sides: the left leg is %.0f%% of "
		    "the right", J->name, 100.0 * ll / lr);
	return GP_OK;
}

/* Whether arms and legs agree on which side is left (rest pose, body right axis). */
static void
check_sides(struct job *J)
{
	const struct rt_roles *r = &J->rs;
	int la = r->node[RT_L_UPPER_ARM], ra = r->node[RT_R_UPPER_ARM];
	vec3 a, l;

	if (la < 0 || ra < 0)
		return;
	glm_vec3_sub(J->srest[ra], J->srest[la], a);
	glm_vec3_sub(J->srest[r->node[RT_R_UPPER_LEG]], J->srest[r->node[RT_L_UPPER_LEG]], l);
	if (glm_vec3_dot(a, l) < 0.0f)
		add_warning(J->warning, J->wn, "%s: mismatched sides: the left arm is on the "
		    "right leg's side", J->name);
}

/* The nearest driven descendant of character joint j when there is exactly one. */
static int
next_driven(const struct job *J, int j)
{
	const struct skel *c = J->chr;
	int found = -1;

	for (int i = j + 1; i < c->n && is_below(c, i, j); i++) {
		int p, blocked = 0;

		if (c->is_end[i] || (J->src_of[i] < 0 && !J->spine[i]))
			continue;
		for (p = c->parent[i]; p > j; p = c->parent[p])
			if (J->src_of[p] >= 0 || J->spine[p])
				blocked = 1;
		if (blocked)
			continue;
		if (found >= 0)
			return -1;
		found = i;
	}
	return found;
}

/* R = arc(G d_c -> d_s) G for rest directions d_c (character) and d_s (source). */
static int
align_dirs(const struct job *J, const vec3 dc, const vec3 ds, versor out)
{
	vec3 a, b;
	versor q;

	if (!(glm_vec3_norm((float *)dc) > 1e-6f) || !(glm_vec3_norm((float *)ds) > 1e-6f))
		return -1;
	qmath_rotate(J->g, dc, a);
	glm_vec3_normalize(a);
	glm_vec3_copy((float *)ds, b);
	glm_vec3_normalize(b);
	arc(a, b, q);
	qmath_mul(q, J->g, out);
	qmath_normalize(out);
	return 0;
}

static void
alignments(struct job *J)
{
	const struct skel *c = J->chr;
	int hips = J->rc.node[RT_HIPS], zero = 0;
	char first[SKEL_NAME_MAX] = "";

	for (int j = 0; j < c->n; j++) {
		int p = c->parent[j], k;
		vec3 dc, ds;

		glm_quat_copy(p >= 0 ? J->align[p] : J->g, J->align[j]);
		if (j == hips || c->is_end[j] || J->spine[j] || J->src_of[j] < 0)
			continue;
		if ((k = next_driven(J, j)) < 0 || J->src_of[k] < 0)
			continue;
		glm_vec3_sub(J->crest[k], J->crest[j], dc);
		glm_vec3_sub(J->srest[J->src_of[k]], J->srest[J->src_of[j]], ds);
		if (align_dirs(J, dc, ds, J->align[j]) != 0 && zero++ == 0)
			snprintf(first, sizeof(first), "%s", J->src->skel.name[J->src_of[j]]);
	}
	glm_quat_copy(J->g, J->align[hips]);
	if (J->ncspine > 0) {
		vec3 dc, ds;
		versor q;
		int ctop = J->cspine[J->ncspine - 1], stop;

		/* the whole chain's direction: hips to the neck on both */
		glm_vec3_sub(J->crest[J->rc.node[RT_NECK] >= 0 ? J->rc.node[RT_NECK] :
		    top_role(&J->rc)], J->crest[hips], dc);
		stop = J->rs.node[RT_NECK] >= 0 ? J->rs.node[RT_NECK] : top_role(&J->rs);
		glm_vec3_sub(J->srest[stop], J->srest[J->rs.node[RT_HIPS]], ds);
		if (align_dirs(J, dc, ds, q) != 0)
			glm_quat_copy(J->g, q);
		for (int i = 0; i < J->ncspine; i++)
			glm_quat_copy(q, J->align[J->cspine[i]]);
		/* joints below the spine that inherit take the spine's alignment */
		for (int j = ctop + 1; j < c->n; j++)
			if (J->src_of[j] < 0 && !J->spine[j] && c->parent[j] >= 0 &&
			    J->spine[c->parent[j]])
				glm_quat_copy(q, J->align[j]);
	}
	if (zero > 0)
		add_warning(J->warning, J->wn, "%s: %d zero-length bone%s (first '%s'): "
		    "aligned with %s parent", J->name, zero, zero == 1 ? "" : "s", first,
		    zero == 1 ? "its" : "their");
}

/* Per-frame scratch, allocated once per job. */
struct scratch {
	versor swrot[SKEL_MAX_NODES], cw[SKEL_MAX_NODES], lrot[SKEL_MAX_NODES],
	    wrot[SKEL_MAX_NODES];
	vec3 swpos[SKEL_MAX_NODES], lpos[SKEL_MAX_NODES], wpos[SKEL_MAX_NODES];
};

static void
source_fk(const struct job *J, int f, struct scratch *S)
{
	size_t base = (size_t)f * (size_t)J->src->skel.n;

	skel_fk(&J->src->skel, 0, J->src->rot + base, J->src->pos + base, S->swrot, S->swpos);
}

/* The source spine's world rotation at u in [0, nsspine] along its bones: bone 0 is the
 * hips, bone i the i-th spine joint. */
static void
spine_sample(const struct job *J, const struct scratch *S, float u, versor out)
{
	int m = J->nsspine, i0 = (int)floorf(u);
	const float *a, *b;
	versor bb;
	float t;

	if (i0 >= m) {
		glm_quat_copy((float *)S->swrot[m > 0 ? J->sspine[m - 1] : J->rs.node[RT_HIPS]], out);
		return;
	}
	if (i0 < 0)
		i0 = 0;
	t = u - (float)i0;
	a = S->swrot[i0 == 0 ? J->rs.node[RT_HIPS] : J->sspine[i0 - 1]];
	b = S->swrot[J->sspine[i0]];
	glm_quat_copy((float *)b, bb);
	if (glm_quat_dot((float *)a, bb) < 0.0f)
		glm_vec4_negate(bb);
	glm_quat_slerp((float *)a, bb, t, out);
	qmath_normalize(out);
}

/* World rotations of the character from the source's, then local ones. */
static void
character_rotations(const struct job *J, struct scratch *S)
{
	const struct skel *c = J->chr;
	int sp = 0;

	for (int j = 0; j < c->n; j++) {
		int p = c->parent[j];

		if (J->src_of[j] >= 0 && !c->is_end[j]) {
			qmath_mul(S->swrot[J->src_of[j]], J->align[j], S->cw[j]);
		} else if (J->spine[j]) {
			versor w;

			while (sp < J->ncspine && J->cspine[sp] != j)
				sp++;
			spine_sample(J, S, (float)(sp + 1) * (float)J->nsspine /
			    (float)J->ncspine, w);
			qmath_mul(w, J->align[j], S->cw[j]);
		} else {
			glm_quat_copy(p >= 0 ? S->cw[p] : S->swrot[J->rs.node[RT_HIPS]], S->cw[j]);
		}
		qmath_normalize(S->cw[j]);
		if (p < 0) {
			glm_quat_copy(S->cw[j], S->lrot[j]);
		} else {
			versor inv;

			glm_quat_conjugate(S->cw[p], inv);
			qmath_mul(inv, S->cw[j], S->lrot[j]);
			qmath_normalize(S->lrot[j]);
		}
		glm_vec3_copy(c->offset[j], S->lpos[j]);
	}
}

/* Where a character ankle goes.  In the air: where the copied rotations put it, so the
 * leg points as the source's.  On the floor (the source foot within RT_CONTACT of its
 * floor): the source's ankle scaled on the floor plane, so a planted foot stays planted,
 * with the foot's lowest point on the floor.  From RT_CONTACT to twice that a smoothstep
 * goes from one to the other; a foot never goes below the floor. */
static void
foot_target(const struct job *J, const struct scratch *S, int side, vec3 t)
{
	int sf = J->rs.node[side ? RT_R_FOOT : RT_L_FOOT];
	int cf = J->rc.node[side ? RT_R_FOOT : RT_L_FOOT];
	float sh = J->k * (foot_low(&J->src->skel, sf, (vec3 *)S->swpos) - J->floor);
	float sole = S->wpos[cf][1] - foot_low(J->chr, cf, (vec3 *)S->wpos);
	float w = (sh - RT_CONTACT) / RT_CONTACT;
	vec3 abs;

	w = w < 0.0f ? 0.0f : w > 1.0f ? 1.0f : w * w * (3.0f - 2.0f * w);
	abs[0] = J->k * S->swpos[sf][0];
	abs[1] = sole + w * sh;
	abs[2] = J->k * S->swpos[sf][2];
	glm_vec3_lerp(abs, (float *)S->wpos[cf], w, t);
	if (t[1] < sole)
		t[1] = sole;
}

/* How far the hips must come down for an ankle target to be within reach. */
static float
reach_drop(struct job *J, const struct scratch *S, int side, const vec3 t)
{
	int u = J->rc.node[side ? RT_R_UPPER_LEG : RT_L_UPPER_LEG];
	float l = RT_REACH * leg_length(J->crest, &J->rc, side), d2, disc;
	vec3 h;

	glm_vec3_sub((float *)t, (float *)S->wpos[u], h);
	d2 = glm_vec3_norm2(h);
	if (d2 <= l * l)
		return 0.0f;
	/* |h + drop y| = l, the smaller root, with h[1] < 0 when the target is below */
	disc = h[1] * h[1] - d2 + l * l;
	if (disc < 0.0f)
		return h[1] < 0.0f ? -h[1] : 0.0f;
	return -h[1] - sqrtf(disc) > 0.0f ? -h[1] - sqrtf(disc) : 0.0f;
}

static void
solve_leg(struct job *J, struct scratch *S, int side, const vec3 t)
{
	struct ik_two_bone *ik = &J->leg[side];
	int hips = J->rc.node[RT_HIPS];
	vec3 u, v, fwd = { 0.0f, 0.0f, 1.0f };

	glm_vec3_copy((float *)t, ik->target);
	qmath_rotate(S->wrot[hips], fwd, fwd);
	glm_vec3_copy(fwd, ik->pole_fallback);
	/* keep the knee's swivel: the pole is where the knee points off the hip-ankle line */
	glm_vec3_sub((float *)t, S->wpos[ik->start], u);
	glm_vec3_sub(S->wpos[ik->mid], S->wpos[ik->start], v);
	if (glm_vec3_norm(u) > 1e-6f) {
		glm_vec3_normalize(u);
		reject(v, u);
	}
	if (glm_vec3_norm(v) > 1e-4f)
		glm_vec3_normalize_to(v, ik->pole);
	else
		glm_vec3_copy(fwd, ik->pole);
	ik->pole_is_point = 0;
	ik->wrist = IK_WRIST_WORLD;
	glm_quat_copy(S->wrot[ik->end], ik->wrist_ws);
	ik_two_bone_run(ik, J->chr, S->lrot, S->lpos, S->wrot, S->wpos, NULL);
}

static void
retarget_frame(struct job *J, int f, struct scratch *S, versor *orot, vec3 *opos)
{
	const struct skel *c = J->chr;
	int hips = J->rc.node[RT_HIPS];
	vec3 t[2];
	float drop;

	source_fk(J, f, S);
	character_rotations(J, S);
	/* the hip joints go where the source's are, scaled: pelvis shapes differ */
	{
		vec3 ms, mc;

		glm_vec3_center(S->swpos[J->rs.node[RT_L_UPPER_LEG]],
		    S->swpos[J->rs.node[RT_R_UPPER_LEG]], ms);
		qmath_rotate(S->cw[hips], J->hip_mid, mc);
		S->lpos[hips][0] = J->k * ms[0] - mc[0];
		S->lpos[hips][1] = J->k * (ms[1] - J->floor) + J->lift - mc[1];
		S->lpos[hips][2] = J->k * ms[2] - mc[2];
	}
	skel_fk(c, 0, S->lrot, S->lpos, S->wrot, S->wpos);
	foot_target(J, S, 0, t[0]);
	foot_target(J, S, 1, t[1]);
	drop = fmaxf(reach_drop(J, S, 0, t[0]), reach_drop(J, S, 1, t[1]));
	if (drop > 0.0f) {
		S->lpos[hips][1] -= drop;
		skel_fk(c, 0, S->lrot, S->lpos, S->wrot, S->wpos);
	}
	solve_leg(J, S, 0, t[0]);
	solve_leg(J, S, 1, t[1]);
	for (int j = 0; j < c->n; j++) {
		glm_quat_copy(S->lrot[j], orot[j]);
		glm_vec3_copy(S->lpos[j], opos[j]);
	}
}

static int
finite_frame(versor *r, vec3 *p, int n)
{
	for (int j = 0; j < n; j++)
		if (!isfinite(r[j][0] + r[j][1] + r[j][2] + r[j][3]) ||
		    !isfinite(p[j][0] + p[j][1] + p[j][2]))
			return 0;
	return 1;
}

/* The source floor: the lowest foot point over the clip; and the lift, from the lowest
 * the source's ankles come over it (a planted foot) and the character's rest ankles. */
static void
find_floor(struct job *J, struct scratch *S)
{
	float ankle = 0.0f, sole = 0.0f;

	for (int pass = 0; pass < 2; pass++) {
		for (int f = 0; f < J->src->nframes; f++) {
			source_fk(J, f, S);
			for (int side = 0; side < 2; side++) {
				int foot = J->rs.node[side ? RT_R_FOOT : RT_L_FOOT];
				float h = pass == 0 ? foot_low(&J->src->skel, foot, S->swpos) :
				    S->swpos[foot][1] - J->floor;
				float *m = pass == 0 ? &J->floor : &ankle;

				if ((f == 0 && side == 0) || h < *m)
					*m = h;
			}
		}
	}
	skel_rest_positions(J->chr, S->wpos);
	for (int side = 0; side < 2; side++) {
		int foot = J->rc.node[side ? RT_R_FOOT : RT_L_FOOT];

		sole += 0.5f * (S->wpos[foot][1] - foot_low(J->chr, foot, S->wpos));
	}
	J->lift = sole - J->k * ankle;
}

static int
setup_ik(struct job *J, struct scratch *S)
{
	versor id = { 0.0f, 0.0f, 0.0f, 1.0f };

	for (int j = 0; j < J->chr->n; j++)
		glm_quat_identity(S->wrot[j]);
	skel_rest_positions(J->chr, S->wpos);
	for (int side = 0; side < 2; side++) {
		int base = side ? RT_R_UPPER_LEG : RT_L_UPPER_LEG;

		if (ik_two_bone_init(&J->leg[side], J->chr, J->rc.node[base],
		    J->rc.node[base + 1], J->rc.node[base + 2], IK_LEG, S->wrot, S->wpos, id) != 0)
			return -1;
		/* ik.c's softening: near full extension a straight knee would turn by many
		 * degrees for a millimetre of target, which a cycle's seam would show */
		J->leg[side].soften = RT_SOFTEN;
	}
	return 0;
}

static void
note_unmapped(struct job *J)
{
	char list[200] = "";
	int n = 0;

	for (int k = 0; k < RT_NROLES; k++) {
		size_t o = strlen(list);

		if (J->rc.node[k] >= 0 && J->rs.node[k] < 0 && n++ < 8)
			snprintf(list + o, sizeof(list) - o, "%s%s", o > 0 ? ", " : "",
			    rt_role_name(k));
	}
	if (n > 0)
		add_warning(J->warning, J->wn, "%s: no %s%s found (%s): %s joints keep the "
		    "character's pose", J->name, list, n > 8 ? ", ..." : "",
		    J->rs.how != NULL ? J->rs.how : "no convention",
		    n == 1 ? "that" : "those");
}

static int
setup(struct job *J, const char *map_path, struct gp_error *err)
{
	const struct skel *chr = J->chr, *src = &J->src->skel;
	versor qc, qs;
	int rc, top;

	rt_find_roles(chr, &J->rc);
	if (J->rc.node[RT_HIPS] != 0 || J->rc.node[RT_L_FOOT] < 0 || J->rc.node[RT_R_FOOT] < 0 ||
	    top_role(&J->rc) < 0)
		return rt_fail(err, GP_EINVAL, J->name, "the character needs hips at its root, "
		    "legs and a neck or head to retarget onto");
	rt_find_roles(src, &J->rs);
	skel_rest_positions(chr, J->crest);
	skel_rest_positions(src, J->srest);
	if ((rc = pair_joints(J, map_path, err)) != 0 || (rc = check_source(J, err)) != 0)
		return rc;
	J->ncspine = spine_path(chr, J->rc.node[RT_HIPS], J->rc.node[RT_NECK] >= 0 ?
	    J->rc.node[RT_NECK] : top_role(&J->rc), J->cspine);
	top = J->rs.node[RT_NECK] >= 0 ? J->rs.node[RT_NECK] : top_role(&J->rs);
	J->nsspine = spine_path(src, J->rs.node[RT_HIPS], top, J->sspine);
	if (J->ncspine < 0 || J->nsspine < 0)
		J->ncspine = J->nsspine = 0;
	for (int i = 0; i < J->ncspine; i++)
		J->spine[J->cspine[i]] = J->src_of[J->cspine[i]] < 0;
	if (body_frame(&J->rc, J->crest, qc) != 0 || body_frame(&J->rs, J->srest, qs) != 0) {
		glm_quat_identity(J->g);
		add_warning(J->warning, J->wn, "%s: no rest body frame (hips, head and two legs "
		    "apart): rest poses taken as facing alike", J->name);
	} else {
		glm_quat_conjugate(qc, qc);
		qmath_mul(qs, qc, J->g);
		qmath_normalize(J->g);
	}
	check_sides(J);
	alignments(J);
	J->k = (leg_length(J->crest, &J->rc, 0) + leg_length(J->crest, &J->rc, 1)) /
	    (leg_length(J->srest, &J->rs, 0) + leg_length(J->srest, &J->rs, 1));
	glm_vec3_center(J->crest[J->rc.node[RT_L_UPPER_LEG]], J->crest[J->rc.node[RT_R_UPPER_LEG]],
	    J->hip_mid);
	glm_vec3_sub(J->hip_mid, J->crest[J->rc.node[RT_HIPS]], J->hip_mid);
	note_unmapped(J);
	return GP_OK;
}

int
rt_retarget(const struct bvh *src, const struct skel *chr, const char *map_path,
    const char *name, struct bvh *out, unsigned char *driven, struct rt_report *rep,
    struct gp_error *err)
{
	struct job *J = calloc(1, sizeof(*J));
	struct scratch *S = calloc(1, sizeof(*S));
	size_t np;
	int rc = GP_OK;

	memset(out, 0, sizeof(*out));
	memset(rep, 0, sizeof(*rep));
	gp_error_clear(err);
	name = name != NULL ? name : "";
	if (J == NULL || S == NULL) {
		rc = rt_fail(err, GP_ENOMEM, name, "out of memory");
		goto done;
	}
	J->src = src;
	J->chr = chr;
	J->name = name;
	J->warning = rep->warning;
	J->wn = sizeof(rep->warning);
	if (src->nframes < 1 || src->skel.n < 1 || chr->n < 1) {
		rc = rt_fail(err, GP_EINVAL, name, "no frames to retarget");
		goto done;
	}
	if (src->nframes > RT_MAX_FRAMES) {
		rc = rt_fail(err, GP_ELIMIT, name, "%d frames: a clip may have at most %d",
		    src->nframes, RT_MAX_FRAMES);
		goto done;
	}
	if ((rc = setup(J, map_path, err)) != 0)
		goto done;
	find_floor(J, S);
	if (setup_ik(J, S) != 0) {
		rc = rt_fail(err, GP_EINVAL, name, "the character's legs are not joint chains");
		goto done;
	}
	np = (size_t)src->nframes * (size_t)chr->n;
	if (skel_copy(&out->skel, chr) != GP_OK || (out->rot = malloc(np * sizeof(*out->rot)))
	    == NULL || (out->pos = malloc(np * sizeof(*out->pos))) == NULL) {
		rc = rt_fail(err, GP_ENOMEM, name, "out of memory");
		goto done;
	}
	out->nframes = src->nframes;
	out->frame_time = src->frame_time;
	out->scale = 1.0;
	out->up = 'y';
	for (int f = 0; f < src->nframes; f++) {
		versor *r = out->rot + (size_t)f * (size_t)chr->n;
		vec3 *p = out->pos + (size_t)f * (size_t)chr->n;

		retarget_frame(J, f, S, r, p);
		if (!finite_frame(r, p, chr->n)) {
			rc = rt_fail(err, GP_EINVAL, name, "frame %d does not retarget to a finite "
			    "pose", f);
			goto done;
		}
	}
	for (int j = 0; j < chr->n; j++) {
		int d = !chr->is_end[j] && (J->src_of[j] >= 0 || J->spine[j]);

		rep->mapped += d;
		if (driven != NULL)
			driven[j] = (unsigned char)d;
	}
done:
	if (rc != GP_OK)
		bvh_free(out);
	free(J);
	free(S);
	return rc;
}

int
rt_same_skeleton(const struct bvh *b, const struct skel *chr)
{
	for (int j = 0; j < chr->n; j++) {
		int k;

		if (chr->is_end[j])
			continue;
		if ((k = skel_find(&b->skel, chr->name[j])) < 0)
			return 0;
		if (chr->parent[j] >= 0 &&
		    glm_vec3_distance(b->skel.offset[k], chr->offset[j]) > 1e-3f)
			return 0;
	}
	return 1;
}

int
rt_load_clip(struct clip *c, const char *path, const struct bvh_opts *opts,
    const char *map_path, const struct skel *chr, int cyclic, struct rt_report *rep,
    struct gp_error *err)
{
	char *text = NULL;
	size_t len = 0;
	int rc;

	memset(c, 0, sizeof(*c));
	memset(rep, 0, sizeof(*rep));
	gp_error_clear(err);
	if ((rc = gp_file_read(path, BVH_MAX_FILE_BYTES, &text, &len, err)) != GP_OK)
		return rc;
	rc = rt_clip_from_text(c, text, len, path, opts, map_path, chr, cyclic, rep, err);
	free(text);
	return rc;
}

int
rt_clip_from_text(struct clip *c, const char *text, size_t len, const char *path,
    const struct bvh_opts *opts, const char *map_path, const struct skel *chr, int cyclic,
    struct rt_report *rep, struct gp_error *err)
{
	struct bvh_opts o = {0};
	struct bvh b, out;
	struct bvh_units u;
	unsigned char driven[SKEL_MAX_NODES];
	int rc;
	char loadw[GP_ERR_MSG_MAX];

	memset(c, 0, sizeof(*c));
	memset(rep, 0, sizeof(*rep));
	if (opts != NULL)
		o = *opts;
	if ((rc = bvh_parse(text, len, path, &o, &b, err)) != GP_OK)
		return rc;
	if (map_path == NULL && rt_same_skeleton(&b, chr)) {
		if (b.warning[0] != '\0')
			add_warning(rep->warning, sizeof(rep->warning), "%s: %s", path, b.warning);
		rc = clip_from_bvh(c, &b, chr, cyclic, path, err);
		bvh_free(&b);
		return rc;
	}
	snprintf(loadw, sizeof(loadw), "%s", b.warning);
	bvh_units_detect(&b, o.up, o.scale, &u);
	rc = rt_retarget(&b, chr, map_path, path, &out, driven, rep, err);
	bvh_free(&b);
	if (rc != GP_OK)
		return rc;
	if (loadw[0] != '\0')
		add_warning(rep->warning, sizeof(rep->warning), "%s: %s", path, loadw);
	rc = clip_from_bvh(c, &out, chr, cyclic, path, err);
	bvh_free(&out);
	if (rc == GP_OK)
		clip_keep(c, driven);
	return rc;
}
