/* SPDX-License-Identifier: MIT */
/* fuzz_bvh.c - libFuzzer harness for the BVH parser and writer (src/core/format/bvh.c).
 * Any input must parse or fail with a positioned error; whatever parses must hold its
 * invariants, write, and read back with the same shape. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/format/bvh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_loaded(const struct bvh *b)
{
	if (b->skel.n < 1 || b->skel.n > SKEL_MAX_NODES || b->nframes < 0 ||
	    !(b->frame_time > 0) || !(b->scale > 0))
		abort();
	for (int i = 0; i < b->skel.n; i++) {
		if (b->skel.parent[i] >= i || b->skel.parent[i] < -1 || b->nchan[i] < 0 ||
		    b->nchan[i] > 6 || b->chan_first[i] + b->nchan[i] > b->nchannels)
			abort();
	}
	for (size_t k = 0; k < (size_t)b->nframes * (size_t)b->skel.n; k++) {
		float l = b->rot[k][0] * b->rot[k][0] + b->rot[k][1] * b->rot[k][1] +
		    b->rot[k][2] * b->rot[k][2] + b->rot[k][3] * b->rot[k][3];

		if (!(fabsf(l - 1.0f) < 1e-3f) || !isfinite(b->pos[k][0] + b->pos[k][1] +
		    b->pos[k][2]))
			abort();
	}
}

/* Writing in metres and reading back (scale 1, strict) must keep the structure. */
static void
check_round_trip(const struct bvh *b)
{
	struct bvh_opts o = { 1.0, 'y', 1 };
	struct gp_error e;
	struct bvh back;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	if ((size_t)b->nframes * (size_t)b->skel.n > 200000)
		return;
	if ((f = open_memstream(&buf, &len)) == NULL)
		return;
	if (bvh_write(f, b, 1.0, &e) != 0)
		abort();
	fclose(f);
	if (bvh_parse(buf, len, "rt.bvh", &o, &back, &e) != 0) {
		fprintf(stderr, "reparse: %d:%d: %s\n", e.line, e.col, e.msg);
		abort();
	}
	if (back.skel.n != b->skel.n || back.nframes != b->nframes)
		abort();
	bvh_free(&back);
	free(buf);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	/* the options vary with the length, so the text itself stays the file */
	struct bvh_opts o = { 0.0, size % 3 == 1 ? 'z' : 'y', size % 5 == 2 };
	struct gp_error e;
	struct bvh b;
	int rc = bvh_parse((const char *)data, size, "fuzz.bvh", &o, &b, &e);

	if (rc == 0) {
		check_loaded(&b);
		check_round_trip(&b);
		bvh_free(&b);
	} else if (rc != GP_ENOMEM && (e.line < 1 || e.col < 1 || b.skel.name != NULL)) {
		abort();
	}
	return 0;
}
