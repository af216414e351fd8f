/* SPDX-License-Identifier: MIT */
/* export.c - the BVH clip a performance is baked into.  The file itself is written by
 * bvh_write/bvh_save, which mirror the control frame back to right-handed Y-up, so the
 * file plays in Blender and other viewers as it played in glovepup. */
#include "output/export.h"

#include <stdlib.h>
#include <string.h>

int
export_init(struct bvh *b, const struct skel *chr, double frame_time, long nframes,
    struct gp_error *err)
{
	static const unsigned char root_ch[6] = { BVH_XPOS, BVH_YPOS, BVH_ZPOS,
		BVH_ZROT, BVH_XROT, BVH_YROT };
	static const unsigned char joint_ch[3] = { BVH_ZROT, BVH_XROT, BVH_YROT };
	size_t n, cells;
	int first = 0;

	memset(b, 0, sizeof(*b));
	if (!(frame_time > 0.0) || nframes < 1 || nframes > BVH_MAX_FRAMES || chr->n < 1)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0,
		    "cannot export %ld frames at %g s per frame", nframes, frame_time);
	if (skel_copy(&b->skel, chr) != GP_OK)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	n = (size_t)chr->n;
	cells = n * (size_t)nframes;
	b->nchan = calloc(n, sizeof(*b->nchan));
	b->chan = calloc(n, sizeof(*b->chan));
	b->chan_first = calloc(n, sizeof(*b->chan_first));
	b->rot = malloc(cells * sizeof(*b->rot));
	b->pos = malloc(cells * sizeof(*b->pos));
	if (b->nchan == NULL || b->chan == NULL || b->chan_first == NULL || b->rot == NULL ||
	    b->pos == NULL) {
		bvh_free(b);
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0,
		    "out of memory for %ld frames", nframes);
	}
	for (size_t i = 0; i < n; i++) {
		b->chan_first[i] = first;
		if (chr->is_end[i])
			continue;
		if (chr->parent[i] < 0) {
			b->nchan[i] = 6;
			memcpy(b->chan[i], root_ch, 6);
		} else {
			b->nchan[i] = 3;
			memcpy(b->chan[i], joint_ch, 3);
		}
		first += b->nchan[i];
	}
	b->nchannels = first;
	b->nframes = (int)nframes;
	b->frame_time = frame_time;
	b->scale = 1.0;
	b->up = 'y';
	/* frames not stored yet hold the rest pose rather than garbage */
	for (size_t c = 0; c < cells; c++) {
		glm_quat_identity(b->rot[c]);
		glm_vec3_copy(chr->offset[c % n], b->pos[c]);
	}
	return GP_OK;
}

void
export_frame(struct bvh *b, long f, const struct ctl_pose *pose)
{
	size_t n = (size_t)b->skel.n, base = (size_t)f * n;

	if (f < 0 || f >= b->nframes || pose->n != b->skel.n)
		return;
	memcpy(b->rot + base, pose->lrot, n * sizeof(*b->rot));
	memcpy(b->pos + base, pose->lpos, n * sizeof(*b->pos));
}

void
export_truncate(struct bvh *b, long nframes)
{
	if (nframes >= 0 && nframes < b->nframes)
		b->nframes = (int)nframes;
}
