/* SPDX-License-Identifier: MIT */
/* bvh_ref.h - the reference BVH reader (tests/core/bvh_ref.c): main 525efdc's bvh_parse,
 * kept to check the fast one against. */
#ifndef GP_BVH_REF_H
#define GP_BVH_REF_H

#include "core/format/bvh.h"

/* bvh_parse as it was: same arguments, same results; free *out with bvh_free. */
int bvh_ref_parse(const char *text, size_t len, const char *name,
    const struct bvh_opts *opts, struct bvh *out, struct gp_error *err);

/* Whether two readings differ (rca, ea, a from one reader; rcb, eb, b from the other): the
 * return code, the whole error, and on success every field and every bit of every pose.
 * Returns 0 when they agree, else 1 with what differs first in why[n]. */
int bvh_ref_differ(int rca, const struct gp_error *ea, const struct bvh *a, int rcb,
    const struct gp_error *eb, const struct bvh *b, char *why, size_t n);

#endif
