/* SPDX-License-Identifier: MIT */
/* skel.c - skeleton storage and forward kinematics.
 *
 * FK is one forward loop because parents precede children:
 *   R_w[i] = R_w[p] * R_l[i],   t_w[i] = t_w[p] + R_w[p] (t_l[i])
 * A joint's own rotation moves only its descendants, never the joint itself. */
#include "core/model/skel.h"

#include <stdlib.h>
#include <string.h>

#include "core/base/err.h"

int
skel_alloc(struct skel *s, int n)
{
	memset(s, 0, sizeof(*s));
	if (n < 0 || n > SKEL_MAX_NODES)
		return GP_EINVAL;
	s->parent = calloc((size_t)n + 1, sizeof(*s->parent));
	s->is_end = calloc((size_t)n + 1, sizeof(*s->is_end));
	s->name = calloc((size_t)n + 1, sizeof(*s->name));
	s->offset = calloc((size_t)n + 1, sizeof(*s->offset));
	if (s->parent == NULL || s->is_end == NULL || s->name == NULL || s->offset == NULL) {
		skel_free(s);
		return GP_ENOMEM;
	}
	s->n = n;
	return GP_OK;
}

int
skel_copy(struct skel *dst, const struct skel *src)
{
	int rc = skel_alloc(dst, src->n);

	if (rc != GP_OK)
		return rc;
	memcpy(dst->parent, src->parent, (size_t)src->n * sizeof(*src->parent));
	memcpy(dst->is_end, src->is_end, (size_t)src->n * sizeof(*src->is_end));
	memcpy(dst->name, src->name, (size_t)src->n * sizeof(*src->name));
	memcpy(dst->offset, src->offset, (size_t)src->n * sizeof(*src->offset));
	return GP_OK;
}

void
skel_free(struct skel *s)
{
	free(s->parent);
	free(s->is_end);
	free(s->name);
	free(s->offset);
	memset(s, 0, sizeof(*s));
}

int
skel_find(const struct skel *s, const char *name)
{
	for (int i = 0; i < s->n; i++)
		if (!s->is_end[i] && strcmp(s->name[i], name) == 0)
			return i;
	return -1;
}

int
skel_subtree_end(const struct skel *s, int j)
{
	int i = j + 1;

	for (; i < s->n; i++) {
		int p = s->parent[i];

		while (p > j)
			p = s->parent[p];
		if (p != j)
			break;
	}
	return i;
}

int
skel_joint_count(const struct skel *s)
{
	int c = 0;

	for (int i = 0; i < s->n; i++)
		c += !s->is_end[i];
	return c;
}

void
skel_fk(const struct skel *s, int from, versor *lrot, vec3 *lpos,
    versor *wrot, vec3 *wpos)
{
	for (int i = from < 0 ? 0 : from; i < s->n; i++) {
		int p = s->parent[i];

		if (p < 0) {
			glm_quat_copy(lrot[i], wrot[i]);
			glm_vec3_copy(lpos[i], wpos[i]);
		} else {
			vec3 t;

			glm_quat_mul(wrot[p], lrot[i], wrot[i]);
			glm_quat_rotatev(wrot[p], lpos[i], t);
			glm_vec3_add(wpos[p], t, wpos[i]);
		}
	}
}

void
skel_rest_positions(const struct skel *s, vec3 *wpos)
{
	for (int i = 0; i < s->n; i++) {
		int p = s->parent[i];

		if (p < 0)
			glm_vec3_copy(s->offset[i], wpos[i]);
		else
			glm_vec3_add(wpos[p], s->offset[i], wpos[i]);
	}
}

float
skel_height(const vec3 *wpos, int n)
{
	float lo, hi;

	if (n <= 0)
		return 0.0f;
	lo = hi = wpos[0][1];
	for (int i = 1; i < n; i++) {
		if (wpos[i][1] < lo)
			lo = wpos[i][1];
		if (wpos[i][1] > hi)
			hi = wpos[i][1];
	}
	return hi - lo;
}
