/* SPDX-License-Identifier: MIT */
/* clip.c - clips in the character's terms: built once from a BVH (name remapping, sign
 * continuity, size scaling), then sampled per frame with nlerp and lerp only, re-based
 * onto the character and carried from cycle to cycle without trigonometry. */
#include "core/model/clip.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/step/map.h"
#include "core/base/qmath.h"

#define CLIP_MAX_WRAPS 64 /* wraps handled one by one per advance; past this the time is
                           * folded into the cycle and the root motion of the skipped
                           * cycles is dropped (only a hostile dt gets here) */

void
clip_free(struct clip *c)
{
	if (!c->lent) {
		free(c->node);
		free(c->rot);
		free(c->root_pos);
	}
	memset(c, 0, sizeof(*c));
}

void
clip_keep(struct clip *c, const unsigned char *keep)
{
	int n = 0;
	int *map = malloc((size_t)(c->nmap > 0 ? c->nmap : 1) * sizeof(*map));

	if (map == NULL)
		return; /* keeping every node driven is the safe side */
	for (int k = 0; k < c->nmap; k++)
		if (k == 0 || keep[c->node[k]])
			map[n++] = k;
	for (int f = 0; f < c->nframes; f++)
		for (int k = 0; k < n; k++)
			glm_quat_copy(c->rot[(size_t)f * (size_t)c->nmap + (size_t)map[k]],
			    c->rot[(size_t)f * (size_t)n + (size_t)k]);
	for (int k = 0; k < n; k++)
		c->node[k] = c->node[map[k]];
	c->nmap = n;
	free(map);
}

/* Character node -> BVH node by joint name.  The character's root takes the BVH node of
 * the same name when there is one (files often put a "Root" above the Hips), else the
 * BVH root.  Returns how many were matched by name; map_to[0] is the root. */
static int
clip_match(const struct bvh *b, const struct skel *chr, int *map_to, int *nmap)
{
	int named = 0, k0 = skel_find(&b->skel, chr->name[0]);

	if (k0 >= 0)
		named++;
	map_to[0] = 0;
	map_to[chr->n] = k0 >= 0 ? k0 : 0;
	*nmap = 1;
	for (int j = 1; j < chr->n; j++) {
		int k;

		if (chr->is_end[j])
			continue;
		k = skel_find(&b->skel, chr->name[j]);
		if (k < 0 || k == map_to[chr->n])
			continue;
		named++;
		map_to[*nmap] = j;
		map_to[chr->n + *nmap] = k;
		(*nmap)++;
	}
	return named;
}

/* Rest heights of both skeletons give the factor for the root translation. */
static int
clip_scale(const struct bvh *b, const struct skel *chr, float *scale)
{
	int n = b->skel.n > chr->n ? b->skel.n : chr->n;
	vec3 *w = malloc((size_t)(n > 0 ? n : 1) * sizeof(*w));
	float hc, hb;

	if (w == NULL)
		return GP_ENOMEM;
	skel_rest_positions(chr, w);
	hc = skel_height((const vec3 *)w, chr->n);
	skel_rest_positions(&b->skel, w);
	hb = skel_height((const vec3 *)w, b->skel.n);
	free(w);
	*scale = hc > 0.01f && hb > 0.01f ? hc / hb : 1.0f;
	return GP_OK;
}

/* The clip-space transform of BVH node k at frame f: FK down the path from the BVH root
 * (a root that is not the BVH root carries its ancestors' motion). */
static void
clip_root_at(const struct bvh *b, int f, int k, versor rot, vec3 pos)
{
	int path[SKEL_MAX_NODES], np = 0;
	size_t base = (size_t)f * (size_t)b->skel.n;

	for (int i = k; i >= 0 && np < SKEL_MAX_NODES; i = b->skel.parent[i])
		path[np++] = i;
	glm_quat_identity(rot);
	glm_vec3_zero(pos);
	while (np-- > 0) {
		vec3 t;

		qmath_rotate(rot, b->pos[base + (size_t)path[np]], t);
		glm_vec3_add(pos, t, pos);
		qmath_mul(rot, b->rot[base + (size_t)path[np]], rot);
		qmath_normalize(rot);
	}
}

/* Copy rotations frame by frame, each on the hemisphere of the previous frame, so that
 * sampling can nlerp neighbours without a sign test; and the scaled root path. */
static void
clip_fill(struct clip *c, const struct bvh *b, const int *bnode, float scale)
{
	int bn = b->skel.n;

	for (int f = 0; f < c->nframes; f++) {
		for (int k = 0; k < c->nmap; k++) {
			float *q = c->rot[(size_t)f * (size_t)c->nmap + (size_t)k];

			if (k == 0)
				clip_root_at(b, f, bnode[0], q, c->root_pos[f]);
			else
				glm_quat_copy(b->rot[(size_t)f * (size_t)bn + (size_t)bnode[k]], q);
			qmath_normalize(q);
			if (f > 0 && glm_quat_dot(q, c->rot[(size_t)(f - 1) * (size_t)c->nmap +
			    (size_t)k]) < 0.0f)
				glm_vec4_negate(q);
		}
		glm_vec3_scale(c->root_pos[f], scale, c->root_pos[f]);
	}
}

/* Frame 0's floor position and heading, and the root motion of one cycle: the last
 * frame's yaw relative to frame 0's, and its x/z displacement (clip space). */
static void
clip_cycle(struct clip *c)
{
	int last = c->nframes - 1;
	versor inv, yl;

	glm_vec3_copy(c->root_pos[0], c->root0);
	map_yaw_quat(c->rot[0], c->yaw0);
	map_yaw_quat(c->rot[(size_t)last * (size_t)c->nmap], yl);
	glm_quat_conjugate(c->yaw0, inv);
	qmath_mul(yl, inv, c->cycle_rot);
	qmath_normalize(c->cycle_rot);
	glm_vec3_sub(c->root_pos[last], c->root0, c->cycle_pos);
	c->cycle_pos[1] = 0.0f;
}

int
clip_from_bvh(struct clip *c, const struct bvh *b, const struct skel *chr, int cyclic,
    const char *name, struct gp_error *err)
{
	int *map_to = NULL, rc;
	float scale = 1.0f;

	memset(c, 0, sizeof(*c));
	if (b->nframes < 1 || !(b->frame_time > 0.0) || b->skel.n < 1 || chr->n < 1)
		return gp_error_set(err, GP_EINVAL, name, 0, 0, "clip has no frames or joints");
	map_to = malloc(2 * (size_t)chr->n * sizeof(*map_to));
	if (map_to == NULL)
		return gp_error_set(err, GP_ENOMEM, name, 0, 0, "out of memory");
	if (clip_match(b, chr, map_to, &c->nmap) == 0) {
		free(map_to);
		return gp_error_set(err, GP_EINVAL, name, 0, 0,
		    "clip shares no joint name with the character (its root is \"%s\")",
		    b->skel.name[0]);
	}
	rc = clip_scale(b, chr, &scale);
	c->nframes = b->nframes;
	c->n = chr->n;
	c->node = malloc((size_t)c->nmap * sizeof(*c->node));
	c->rot = malloc((size_t)b->nframes * (size_t)c->nmap * sizeof(*c->rot));
	c->root_pos = malloc((size_t)b->nframes * sizeof(*c->root_pos));
	if (rc != GP_OK || c->node == NULL || c->rot == NULL || c->root_pos == NULL) {
		free(map_to);
		clip_free(c);
		return gp_error_set(err, GP_ENOMEM, name, 0, 0, "out of memory");
	}
	memcpy(c->node, map_to, (size_t)c->nmap * sizeof(*c->node));
	c->root = c->node[0];
	c->frame_time = b->frame_time;
	c->length = (double)(b->nframes - 1) * b->frame_time;
	c->cyclic = cyclic != 0;
	clip_fill(c, b, map_to + chr->n, scale);
	free(map_to);
	clip_cycle(c);
	return GP_OK;
}

void
clip_sample(const struct clip *c, double t, versor *lrot, vec3 *lpos)
{
	double x;
	int f;
	float a, b;
	const versor *q0, *q1;

	if (!(t > 0.0))
		t = 0.0;
	if (t > c->length)
		t = c->length;
	x = t / c->frame_time;
	f = (int)x;
	if (f >= c->nframes - 1) {
		f = c->nframes - 1;
		x = (double)f;
	}
	a = (float)(x - (double)f);
	q0 = (const versor *)(c->rot + (size_t)f * (size_t)c->nmap);
	q1 = f + 1 < c->nframes ? q0 + c->nmap : q0;
	b = 1.0f - a;
	/* frames were put on one hemisphere at load: a plain weighted sum is the nlerp */
#if defined(QMATH_SSE)
	{
		/* locals: a vector store may alias c's fields, which would be reloaded */
		const int *node = c->node, nmap = c->nmap;
		__m128 va = _mm_set1_ps(a), vb = _mm_set1_ps(b);

		for (int k = 0; k < nmap; k++) {
			__m128 q = _mm_add_ps(_mm_mul_ps(vb, _mm_loadu_ps(q0[k])),
			    _mm_mul_ps(va, _mm_loadu_ps(q1[k])));

			_mm_storeu_ps(lrot[node[k]], qmath_normalize_sse(q));
		}
	}
#else
	for (int k = 0; k < c->nmap; k++) {
		float *o = lrot[c->node[k]];

		o[0] = b * q0[k][0] + a * q1[k][0];
		o[1] = b * q0[k][1] + a * q1[k][1];
		o[2] = b * q0[k][2] + a * q1[k][2];
		o[3] = b * q0[k][3] + a * q1[k][3];
		qmath_normalize(o);
	}
#endif
	{
		const float *p0 = c->root_pos[f], *p1 = c->root_pos[f + 1 < c->nframes ? f + 1 : f];
		float *o = lpos[c->root];

		o[0] = b * p0[0] + a * p1[0];
		o[1] = b * p0[1] + a * p1[1];
		o[2] = b * p0[2] + a * p1[2];
	}
}

void
clip_basis_init(struct clip_basis *b, const struct clip *c, const vec3 pelvis_ws,
    const versor pelvis_rot_ws)
{
	versor yc, inv;

	/* the paper's transformation matrix restricted to the floor: T(pelvis) R_y(h - h0)
	 * T(-root0), with the height left to the clip (a jump must leave the ground from
	 * the clip's own standing height, not from a squat the waist control left) */
	map_yaw_quat(pelvis_rot_ws, yc);
	glm_quat_conjugate((float *)c->yaw0, inv);
	qmath_mul(yc, inv, b->rot);
	qmath_normalize(b->rot);
	b->pos[0] = pelvis_ws[0];
	b->pos[1] = 0.0f;
	b->pos[2] = pelvis_ws[2];
}

void
clip_rebase(const struct clip_basis *b, const struct clip *c, versor root_rot,
    vec3 root_pos)
{
	vec3 d = {root_pos[0] - c->root0[0], 0.0f, root_pos[2] - c->root0[2]};

	qmath_rotate(b->rot, d, d);
	root_pos[0] = b->pos[0] + d[0];
	root_pos[2] = b->pos[2] + d[2];
	qmath_mul(b->rot, root_rot, root_rot);
}

void
clip_cursor_init(struct clip_cursor *cur, const struct clip *c, const vec3 pelvis_ws,
    const versor pelvis_rot_ws)
{
	cur->t = 0.0;
	cur->cycle = 0;
	clip_basis_init(&cur->basis, c, pelvis_ws, pelvis_rot_ws);
}

/* One cycle on: the new frame 0 lands where the last frame was,
 *   P' = P + R cycle_pos,  R' = R cycle_rot;  back: R = R' cycle_rot^-1, P = P' - R cycle_pos. */
static void
basis_wrap(struct clip_basis *b, const struct clip *c, int forward)
{
	vec3 d;
	versor inv;

	if (forward) {
		qmath_rotate(b->rot, c->cycle_pos, d);
		glm_vec3_add(b->pos, d, b->pos);
		qmath_mul(b->rot, c->cycle_rot, b->rot);
	} else {
		glm_quat_conjugate((float *)c->cycle_rot, inv);
		qmath_mul(b->rot, inv, b->rot);
		qmath_rotate(b->rot, c->cycle_pos, d);
		glm_vec3_sub(b->pos, d, b->pos);
	}
	qmath_normalize(b->rot);
	b->pos[1] = 0.0f;
}

int
clip_cursor_advance(struct clip_cursor *cur, const struct clip *c, double dt)
{
	int wraps = 0;

	if (!(dt == dt))
		dt = 0.0;
	cur->t += dt;
	if (!c->cyclic || !(c->length > 0.0)) {
		if (cur->t >= c->length) {
			cur->t = c->length;
			return dt > 0.0;
		}
		if (cur->t <= 0.0) {
			cur->t = 0.0;
			return dt < 0.0;
		}
		return 0;
	}
	while (cur->t >= c->length && wraps++ < CLIP_MAX_WRAPS) {
		cur->t -= c->length;
		cur->cycle++;
		basis_wrap(&cur->basis, c, 1);
	}
	while (cur->t < 0.0 && wraps++ < CLIP_MAX_WRAPS) {
		cur->t += c->length;
		cur->cycle--;
		basis_wrap(&cur->basis, c, 0);
	}
	if (cur->t >= c->length || cur->t < 0.0) {
		cur->t = fmod(cur->t, c->length);
		if (cur->t < 0.0)
			cur->t += c->length;
	}
	return 0;
}

void
clip_cursor_sample(const struct clip_cursor *cur, const struct clip *c, versor *lrot,
    vec3 *lpos)
{
	clip_sample(c, cur->t, lrot, lpos);
	clip_rebase(&cur->basis, c, lrot[c->root], lpos[c->root]);
}
