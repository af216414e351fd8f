/* SPDX-License-Identifier: MIT */
/* bench_retarget.c - what loading a mocap clip costs: rt_retarget of a synthetic clip on
 * the character's skeleton, its joints renamed "mixamorig:..." and its rest pose lying on
 * its side, every joint swinging, onto data/character.bvh.
 *
 *   bench_retarget                 time clips of 2000 frames; print ms per clip, us per frame
 *   bench_retarget --modes         list the modes callgrind can count (tests/bench/run)
 *   bench_retarget --count N MODE  retarget one clip of N frames (instructions per frame) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/format/bvh.h"
#include "core/base/err.h"
#include "core/model/retarget.h"

static int
load_character(struct bvh *chr)
{
	const char *dir = getenv("GLOVEPUP_DATADIR");
	char path[1024];
	struct gp_error e;

	snprintf(path, sizeof(path), "%s/character.bvh", dir != NULL && dir[0] ? dir : "data");
	if (bvh_load(path, NULL, chr, &e) != 0) {
		fprintf(stderr, "bench_retarget: %s: %s\n", path, e.msg);
		return -1;
	}
	return 0;
}

/* The source: chr turned 90 degrees about z at rest, renamed, nframes of motion. */
static int
make_source(struct bvh *b, const struct skel *chr, int nframes)
{
	versor q, qi;

	memset(b, 0, sizeof(*b));
	if (skel_copy(&b->skel, chr) != 0)
		return -1;
	glm_quatv(q, (float)(GLM_PI / 2.0), (vec3){ 0.0f, 0.0f, 1.0f });
	glm_quat_conjugate(q, qi);
	for (int i = 0; i < chr->n; i++) {
		glm_quat_rotatev(q, chr->offset[i], b->skel.offset[i]);
		if (!chr->is_end[i])
			snprintf(b->skel.name[i], SKEL_NAME_MAX, "mixamorig:%.50s", chr->name[i]);
	}
	b->nframes = nframes;
	b->frame_time = 1.0 / 120.0;
	b->scale = 1.0;
	b->up = 'y';
	b->rot = malloc((size_t)nframes * (size_t)chr->n * sizeof(*b->rot));
	b->pos = malloc((size_t)nframes * (size_t)chr->n * sizeof(*b->pos));
	if (b->rot == NULL || b->pos == NULL)
		return -1;
	for (int f = 0; f < nframes; f++) {
		versor *r = b->rot + (size_t)f * (size_t)chr->n;
		vec3 *p = b->pos + (size_t)f * (size_t)chr->n;
		float t = (float)f / 120.0f;

		for (int i = 0; i < chr->n; i++) {
			versor l;

			glm_quatv(l, 0.3f * sinf(2.0f * t + (float)i),
			    (vec3){ 1.0f, 0.3f * (float)(i % 3), 0.2f });
			if (chr->parent[i] < 0) {
				glm_quat_mul(l, qi, r[i]);
			} else {
				glm_quat_mul(q, l, r[i]);
				glm_quat_mul(r[i], qi, r[i]);
			}
			glm_vec3_copy(b->skel.offset[i], p[i]);
		}
		p[0][0] = 0.0f;
		p[0][1] = 0.95f;
		p[0][2] = 1.2f * t;
	}
	return 0;
}

static int
run(const struct bvh *chr, int nframes, double *seconds)
{
	struct bvh src, out;
	struct rt_report rep;
	struct gp_error e;
	struct timespec a, b;
	int rc;

	if (make_source(&src, &chr->skel, nframes) != 0) {
		fprintf(stderr, "bench_retarget: out of memory\n");
		return -1;
	}
	clock_gettime(CLOCK_MONOTONIC, &a);
	rc = rt_retarget(&src, &chr->skel, NULL, "bench", &out, NULL, &rep, &e);
	clock_gettime(CLOCK_MONOTONIC, &b);
	if (rc != 0)
		fprintf(stderr, "bench_retarget: %s\n", e.msg);
	*seconds = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
	bvh_free(&out);
	bvh_free(&src);
	return rc;
}

int
main(int argc, char **argv)
{
	struct bvh chr;
	double s, best = 1e9;

	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		printf("retarget\n");
		return 0;
	}
	if (load_character(&chr) != 0)
		return 1;
	if (argc == 4 && strcmp(argv[1], "--count") == 0 && strcmp(argv[3], "retarget") == 0) {
		long n = strtol(argv[2], NULL, 10);

		return n > 0 && n <= RT_MAX_FRAMES && run(&chr, (int)n, &s) == 0 ? 0 : 2;
	}
	if (argc != 1) {
		fprintf(stderr, "usage: bench_retarget [--modes | --count N retarget]\n");
		return 2;
	}
	for (int k = 0; k < 5; k++) {
		if (run(&chr, 2000, &s) != 0)
			return 1;
		if (s < best)
			best = s;
	}
	printf("bench_retarget: a %d-joint source onto the %d-node character, 2000 frames: "
	    "%.1f ms per clip, %.2f us per frame (best of 5); the cap of %d frames costs "
	    "about %.2f s\n", skel_joint_count(&chr.skel), chr.skel.n, best * 1e3,
	    best * 1e6 / 2000.0, RT_MAX_FRAMES, best / 2000.0 * RT_MAX_FRAMES);
	bvh_free(&chr);
	return 0;
}
