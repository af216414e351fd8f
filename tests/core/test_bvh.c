/* SPDX-License-Identifier: MIT */
/* test_bvh.c - BVH reading and writing (src/core/format/bvh.c): grammar and quirks of
 * docs/bvh-format.md, every error class with its position, rotation order and mirror
 * against hand-computed matrices, limits, round trips, and the shared fixtures; and the
 * fast reader against the plain one it replaced (bvh_ref.c), error for error and bit for
 * bit, on the built-in data, the fixtures, and hand-made and mutated texts. */
#include <dirent.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/bvh.h"
#include "core/base/file.h"
#include "core/base/num.h"
#include "bvh_ref.h"

#define FIXTURES "../shared/fixtures/bvh"

static const struct bvh_opts metres = { 1.0, 'y', 0 };

static int
parse(const char *text, const struct bvh_opts *o, struct bvh *b, struct gp_error *e)
{
	return bvh_parse(text, strlen(text), "t.bvh", o, b, e);
}

static void
parse_ok(const char *text, const struct bvh_opts *o, struct bvh *b)
{
	struct gp_error e;
	int rc = parse(text, o, b, &e);

	if (rc != 0)
		print_message("unexpected error %d: %d:%d: %s\n", rc, e.line, e.col, e.msg);
	assert_int_equal(rc, 0);
}

/* World positions of frame f (or the rest pose for f < 0) into w[b->skel.n]. */
static void
world(const struct bvh *b, int f, vec3 *w)
{
	static versor lr[SKEL_MAX_NODES], wr[SKEL_MAX_NODES];
	static vec3 lp[SKEL_MAX_NODES];

	if (f < 0) {
		skel_rest_positions(&b->skel, w);
		return;
	}
	memcpy(lr, b->rot + (size_t)f * b->skel.n, sizeof(versor) * b->skel.n);
	memcpy(lp, b->pos + (size_t)f * b->skel.n, sizeof(vec3) * b->skel.n);
	skel_fk(&b->skel, 0, lr, lp, wr, w);
}

static void
assert_vec(const float *v, double x, double y, double z, double tol)
{
	if (fabs(v[0] - x) > tol || fabs(v[1] - y) > tol || fabs(v[2] - z) > tol) {
		print_message("got (%g %g %g), want (%g %g %g)\n", v[0], v[1], v[2], x, y, z);
		fail();
	}
}

static const char *small =
    "HIERARCHY\n"
    "ROOT Hips\n{\n\tOFFSET 1 2 3\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Leg\n\t{\n\t\tOFFSET 0 -1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -1 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.5\n"
    "1 2 3 0 0 0 0 0 0\n"
    "4 5 6 0 0 0 90 0 0\n";

/* ---- validity ----------------------------------------------------------------------- */

static void
test_structure(void **state)
{
	struct bvh b;

	(void)state;
	parse_ok(small, &metres, &b);
	assert_int_equal(b.skel.n, 3);
	assert_int_equal(skel_joint_count(&b.skel), 2);
	assert_string_equal(b.skel.name[0], "Hips");
	assert_string_equal(b.skel.name[2], "Leg_End");
	assert_int_equal(b.skel.parent[0], -1);
	assert_int_equal(b.skel.parent[2], 1);
	assert_true(b.skel.is_end[2] && !b.skel.is_end[1]);
	assert_int_equal(b.nchannels, 9);
	assert_int_equal(b.nchan[0], 6);
	assert_int_equal(b.nchan[2], 0);
	assert_int_equal(b.chan_first[1], 6);
	assert_int_equal(b.chan[1][0], BVH_ZROT);
	assert_int_equal(b.nframes, 2);
	assert_true(b.frame_time == 0.5);
	assert_true(b.scale == 1.0 && b.up == 'y');
	assert_string_equal(b.warning, "");
	assert_int_equal(b.nrotation_orders, 1);
	assert_string_equal(b.rotation_orders[0], "ZXY");
	assert_int_equal(b.rotation_order_joints[0], 2);
	/* control frame: x mirrored */
	assert_vec(b.skel.offset[0], -1, 2, 3, 0);
	assert_vec(b.pos[b.skel.n + 0], -4, 5, 6, 0);
	assert_true(fabsf(bvh_rest_height(&b) - 2.0f) < 1e-6f);
	bvh_free(&b);
	assert_null(b.rot);
}

/* ---- rotation order and mirror -------------------------------------------------------- */

static void
mat_axis(int axis, double deg, double m[3][3])
{
	double t = deg * GLM_PI / 180.0, c = cos(t), s = sin(t);

	memset(m, 0, sizeof(double[3][3]));
	/* Rx = [[1,0,0],[0,c,-s],[0,s,c]], Ry = [[c,0,s],[0,1,0],[-s,0,c]], Rz = [[c,-s,0],[s,c,0],[0,0,1]] */
	if (axis == 0) {
		m[0][0] = 1; m[1][1] = c; m[1][2] = -s; m[2][1] = s; m[2][2] = c;
	} else if (axis == 1) {
		m[0][0] = c; m[0][2] = s; m[1][1] = 1; m[2][0] = -s; m[2][2] = c;
	} else {
		m[0][0] = c; m[0][1] = -s; m[1][0] = s; m[1][1] = c; m[2][2] = 1;
	}
}

static void
mat_mul(double a[3][3], double b[3][3], double out[3][3])
{
	double r[3][3];

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
	memcpy(out, r, sizeof(r));
}

/* Every order: a child at OFFSET v under a root rotated by (a, b, c) in listed order
 * lands at M R_A R_B R_C v, M the x mirror. */
static void
test_rotation_orders(void **state)
{
	static const char *orders[6] = { "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX" };
	static const double ang[3] = { 30, -50, 70 }, v[3] = { 0.3, 0.5, -0.7 };

	(void)state;
	for (int o = 0; o < 6; o++) {
		char text[512];
		double r[3][3], m[3][3], w[3];
		struct bvh b;
		vec3 wp[3];

		snprintf(text, sizeof(text), "HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 3 "
		    "%crotation %crotation %crotation JOINT c { OFFSET %g %g %g } } "
		    "MOTION Frames: 1 Frame Time: 1 %g %g %g", orders[o][0], orders[o][1],
		    orders[o][2], v[0], v[1], v[2], ang[0], ang[1], ang[2]);
		parse_ok(text, &metres, &b);
		assert_string_equal(b.rotation_orders[0], orders[o]);
		mat_axis(orders[o][0] - 'X', ang[0], r);
		mat_axis(orders[o][1] - 'X', ang[1], m);
		mat_mul(r, m, r);
		mat_axis(orders[o][2] - 'X', ang[2], m);
		mat_mul(r, m, r);
		for (int i = 0; i < 3; i++)
			w[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
		world(&b, 0, wp);
		assert_vec(wp[1], -w[0], w[1], w[2], 1e-6);
		bvh_free(&b);
	}
}

/* By hand: Rz(90) Rx(90) = [[0,0,1],[1,0,0],[0,1,0]], so e_x -> e_y and e_y -> e_z; the
 * reversed product Rx(90) Rz(90) would send e_x to e_z. */
static void
test_listed_order_by_hand(void **state)
{
	struct bvh b;
	vec3 w[3];

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 3 Zrotation Xrotation Yrotation "
	    "JOINT a { OFFSET 1 0 0 } JOINT b { OFFSET 0 1 0 } } "
	    "MOTION Frames: 1 Frame Time: 1 90 90 0", &metres, &b);
	world(&b, 0, w);
	assert_vec(w[1], 0, 1, 0, 1e-6);
	assert_vec(w[2], 0, 0, 1, 1e-6);
	bvh_free(&b);
}

/* Mirror: x positions flip; a quaternion (x, y, z, w) becomes (x, -y, -z, w). */
static void
test_mirror(void **state)
{
	struct bvh b;
	vec3 w[2];
	double h = 0.5 * 40.0 * GLM_PI / 180.0;

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 2 0 0 CHANNELS 1 Yrotation "
	    "JOINT c { OFFSET 0 0 1 } } MOTION Frames: 2 Frame Time: 1 90 40", &metres, &b);
	assert_vec(b.skel.offset[0], -2, 0, 0, 0);
	world(&b, 0, w);
	/* file: Ry(90) (0,0,1) = (1,0,0), plus root (2,0,0) = (3,0,1)... mirrored */
	assert_vec(w[1], -3, 0, 0, 1e-6);
	assert_true(fabs(b.rot[2][1] - -sin(h)) < 1e-6 && fabs(b.rot[2][3] - cos(h)) < 1e-6);
	bvh_free(&b);
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 1 Xrotation "
	    "JOINT c { OFFSET 0 0 1 } } MOTION Frames: 1 Frame Time: 1 40", &metres, &b);
	assert_true(fabs(b.rot[0][0] - sin(h)) < 1e-6);
	bvh_free(&b);
}

/* up 'z': (x, y, z) -> (x, z, -y), then the mirror; a turn about file z (up) becomes
 * one about control y. */
static void
test_up_z(void **state)
{
	struct bvh_opts o = { 1.0, 'z', 0 };
	struct bvh b;
	vec3 w[3];

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 1 2 3 CHANNELS 1 Zrotation "
	    "JOINT up { OFFSET 0 0 1 } JOINT side { OFFSET 1 0 0 } } "
	    "MOTION Frames: 1 Frame Time: 1 90", &o, &b);
	assert_int_equal(b.up, 'z');
	assert_vec(b.skel.offset[0], -1, 3, -2, 0);
	world(&b, 0, w);
	assert_vec(w[1], -1, 4, -2, 1e-6);
	/* file: Rz(90) (1,0,0) = (0,1,0); + (1,2,3) = (1,3,3) -> (x,z,-y) = (1,3,-3) -> (-1,3,-3) */
	assert_vec(w[2], -1, 3, -3, 1e-6);
	bvh_free(&b);
}

static void
test_auto_scale(void **state)
{
	struct bvh b;

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 0 100 0 JOINT c { OFFSET 0 -90 0 "
	    "End Site { OFFSET 0 -10 0 } } } MOTION Frames: 0 Frame Time: 1", NULL, &b);
	assert_true(b.scale == 0.01);
	assert_true(fabsf(bvh_rest_height(&b) - 1.0f) < 1e-6f);
	assert_vec(b.skel.offset[0], 0, 1, 0, 1e-7);
	bvh_free(&b);
	parse_ok("HIERARCHY ROOT r { OFFSET 0 1 0 JOINT c { OFFSET 0 -1.7 0 } } "
	    "MOTION Frames: 0 Frame Time: 1", NULL, &b);
	assert_true(b.scale == 1.0);
	bvh_free(&b);
}

/* ---- the quirks of docs/bvh-format.md -------------------------------------------------- */

static void
test_position_channels_replace(void **state)
{
	struct bvh b;
	vec3 w[3];

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 5 5 5 CHANNELS 6 Xposition Yposition Zposition "
	    "Zrotation Xrotation Yrotation JOINT c { OFFSET 10 0 0 CHANNELS 6 Xposition "
	    "Yposition Zposition Zrotation Xrotation Yrotation JOINT d { OFFSET 0 0 0 "
	    "CHANNELS 2 Yposition Zrotation } } } MOTION Frames: 1 Frame Time: 1 "
	    "0 1 0 0 0 0  2 0 0 0 0 0  7 0", &metres, &b);
	world(&b, 0, w);
	assert_vec(w[0], 0, 1, 0, 1e-6);
	assert_vec(w[1], -2, 1, 0, 1e-6);
	/* a partial set replaces only its own axes */
	assert_vec(w[2], -2, 8, 0, 1e-6);
	bvh_free(&b);
}

static void
test_formats(void **state)
{
	/* BOM, CRLF, a lone CR, tabs, lower case keywords, "End site", glued braces and
	 * labels, E-notation, leading dots, -0, names with spaces and colons */
	static const char text[] =
	    "\xEF\xBB\xBFhierarchy\r\nroot mixamorig:Hips\r\n{\r\n\toffset\t0 0 0\r"
	    "\tchannels 6 xposition YPOSITION ZPosition zrotation xrotation yrotation\n"
	    "  JOINT Left Up Leg{ OFFSET .5 -1e+00 -0\n  End site{OFFSET 0 -1E-1 0}}\r\n}\n"
	    "MOTION\r\nFrames:\t3\r\nFrame Time:\t.0333\r\n"
	    "1.5e-06 2.36234e-013 -0.000000 0 0 0 \r\n"
	    "1 2 3 4 5 6\t\n7 8 9 10 11 12";
	struct bvh b;

	(void)state;
	parse_ok(text, &metres, &b);
	assert_int_equal(b.skel.n, 3);
	assert_string_equal(b.skel.name[0], "mixamorig:Hips");
	assert_string_equal(b.skel.name[1], "Left Up Leg");
	assert_vec(b.skel.offset[1], -0.5, -1, 0, 0);
	assert_vec(b.skel.offset[2], 0, -0.1f, 0, 0);
	assert_int_equal(b.nframes, 3);
	assert_true(b.frame_time == 0.0333);
	assert_vec(b.pos[2 * 3], -7, 8, 9, 0);
	assert_string_equal(b.warning, "");
	bvh_free(&b);
	/* label spellings */
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 } MOTION Frames:0 Frame Time :2", NULL, &b);
	assert_true(b.frame_time == 2.0);
	bvh_free(&b);
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 } MOTION FRAMES : 0 FrameTime:2", NULL, &b);
	bvh_free(&b);
	/* a repeated joint name loads, with a warning naming the second one's line */
	parse_ok("HIERARCHY\nROOT a\n{ OFFSET 0 0 0\nJOINT a\n{ OFFSET 0 0 0 } }\n"
	    "MOTION Frames: 0 Frame Time: 1", NULL, &b);
	assert_non_null(strstr(b.warning, "'a' is used more than once (line 4)"));
	bvh_free(&b);
}

static void
test_line_numbers_mixed_endings(void **state)
{
	struct bvh b;
	struct gp_error e;

	(void)state;
	/* lines: 1 CRLF, 2 LF, 3 lone CR, 4 */
	assert_int_equal(parse("HIERARCHY\r\nROOT a\n{\rOFFSET 0 0 q", NULL, &b, &e), GP_EPARSE);
	assert_int_equal(e.line, 4);
	assert_int_equal(e.col, 12);
	assert_string_equal(e.file, "t.bvh");
}

static void
test_forest(void **state)
{
	struct bvh b;

	(void)state;
	parse_ok("HIERARCHY ROOT a { OFFSET 0 0 0 CHANNELS 1 Xposition } "
	    "ROOT b { OFFSET 0 0 0 CHANNELS 2 Yposition Zrotation } "
	    "MOTION Frames: 1 Frame Time: 1 1 2 90", &metres, &b);
	assert_int_equal(b.skel.n, 2);
	assert_int_equal(b.skel.parent[1], -1);
	assert_int_equal(b.chan_first[1], 1);
	assert_vec(b.pos[0], -1, 0, 0, 0);
	assert_vec(b.pos[1], 0, 2, 0, 0);
	bvh_free(&b);
}

static void
test_channel_counts(void **state)
{
	struct bvh b;

	(void)state;
	/* root without positions, CHANNELS 0, no CHANNELS line, a leaf JOINT without an
	 * End Site, and a JOINT with no children at all */
	parse_ok("HIERARCHY ROOT r { OFFSET 0 1 0 CHANNELS 3 Zrotation Yrotation Xrotation "
	    "JOINT z { OFFSET 0 0 1 CHANNELS 0 JOINT n { OFFSET 0 0 1 } } JOINT leaf "
	    "{ OFFSET 1 0 0 CHANNELS 1 Xrotation } } MOTION Frames: 2 Frame Time: 1 "
	    "0 0 0 5 1 2 3 6", &metres, &b);
	assert_int_equal(b.skel.n, 4);
	assert_int_equal(b.nchannels, 4);
	assert_int_equal(b.nchan[1], 0);
	assert_int_equal(b.nchan[2], 0);
	assert_int_equal(b.chan_first[3], 3);
	assert_int_equal(b.nrotation_orders, 2);
	assert_string_equal(b.rotation_orders[1], "X");
	assert_vec(b.pos[4], 0, 1, 0, 0); /* the root keeps its OFFSET */
	assert_true(b.rot[5][3] == 1.0f);
	bvh_free(&b);
}

static void
test_frames_zero(void **state)
{
	struct bvh b;

	(void)state;
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 3 Xrotation Yrotation Zrotation }"
	    " MOTION Frames: 0 Frame Time: 0.01\n", NULL, &b);
	assert_int_equal(b.nframes, 0);
	assert_null(b.rot);
	assert_null(b.pos);
	assert_string_equal(b.warning, "");
	bvh_free(&b);
}

static void
test_frames_mismatch(void **state)
{
	static const char *head = "HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 2 Xposition "
	    "Yposition }\nMOTION\nFrames: 3\nFrame Time: 1\n";
	struct bvh_opts strict = { 1.0, 'y', 1 };
	char text[256];
	struct gp_error e;
	struct bvh b;

	(void)state;
	/* a partial last frame is dropped, never read */
	snprintf(text, sizeof(text), "%s1 2\n3 4\n5", head);
	parse_ok(text, &metres, &b);
	assert_int_equal(b.nframes, 2);
	assert_non_null(strstr(b.warning, "Frames: 3"));
	bvh_free(&b);
	assert_int_equal(parse(text, &strict, &b, &e), GP_EPARSE);
	assert_int_equal(e.line, 3);
	assert_int_equal(e.col, 9);
	/* more data than Frames: keep Frames */
	snprintf(text, sizeof(text), "%s1 2\n3 4\n5 6\n7 8\n", head);
	parse_ok(text, &metres, &b);
	assert_int_equal(b.nframes, 3);
	assert_non_null(strstr(b.warning, "8 values"));
	bvh_free(&b);
	/* no complete frame at all */
	snprintf(text, sizeof(text), "%s1", head);
	assert_int_equal(parse(text, &metres, &b, &e), GP_EPARSE);
	assert_null(b.skel.name);
	/* Frames: 0 with data, and data without channels, are warnings */
	parse_ok("HIERARCHY ROOT r { OFFSET 0 0 0 } MOTION Frames: 2 Frame Time: 1 1", &metres,
	    &b);
	assert_int_equal(b.nframes, 2);
	assert_true(b.warning[0] != '\0');
	bvh_free(&b);
}

/* ---- errors: class, position, message -------------------------------------------- */

struct bad {
	const char *text;
	int code, line, col;
	const char *msg;
};

static const char H[] = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";

static void
test_errors(void **state)
{
	struct bad cases[] = {
		{ "", GP_EPARSE, 1, 1, "expected HIERARCHY, found end of file" },
		{ "\x7f" "ELF\x01\x02\x03", GP_EPARSE, 1, 1, "expected HIERARCHY" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0", GP_EPARSE, 4, 11, "expected a number" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 1.2.3", GP_EPARSE, 4, 12, "bad number '1.2.3'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 1e999", GP_ERANGE, 4, 12, "out of range" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n", GP_EPARSE, 5, 1, "is not closed" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\n}\n", GP_EPARSE, 6, 1,
		  "expected ROOT or MOTION, found '}'" },
		{ "HIERARCHY\nROOT r\nOFFSET 0 0 0", GP_EPARSE, 3, 1, "expected '{'" },
		{ "HIERARCHY\nROOT\n{", GP_EPARSE, 3, 1, "expected a ROOT name" },
		{ "HIERARCHY\nMOTION", GP_EPARSE, 2, 1, "expected ROOT, found 'MOTION'" },
		{ "HIERARCHY\nROOT r\n{\nCHANNELS 7", GP_EPARSE, 4, 10, "channel count must be 0 to 6" },
		{ "HIERARCHY\nROOT r\n{\nCHANNELS 2 Xrotation Wrotation", GP_EPARSE, 4, 22,
		  "expected a channel name (2 of 2), found 'Wrotation'" },
		{ "HIERARCHY\nROOT r\n{\nCHANNELS 2 Xrotation Xrotation", GP_EPARSE, 4, 22,
		  "listed twice" },
		{ "HIERARCHY\nROOT r\n{\nJOINT a { OFFSET 0 0 0 }\nCHANNELS 0", GP_EPARSE, 5, 1,
		  "after its first child" },
		{ "HIERARCHY\nROOT r\n{\n}", GP_EPARSE, 4, 1, "'r' has no OFFSET" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nEnd Sight", GP_EPARSE, 5, 5,
		  "expected 'Site' after 'End'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nEnd Site { CHANNELS 1 Xrotation", GP_EPARSE,
		  5, 12, "unexpected 'CHANNELS' in an End Site" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nROOT s", GP_EPARSE, 5, 1, "ROOT inside 'r'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nOFFSET 0 0 0", GP_EPARSE, 5, 1,
		  "second OFFSET" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\n", GP_EPARSE, 6, 1,
		  "expected ROOT or MOTION, found end of file" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrame: 1", GP_EPARSE, 7, 1,
		  "expected 'Frames:'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: -1", GP_ERANGE, 7, 9,
		  "must not be negative" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1.5", GP_EPARSE, 7, 9,
		  "whole number" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 3000000", GP_ELIMIT, 7, 9,
		  "more than" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0",
		  GP_ERANGE, 8, 13, "Frame Time must be > 0" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: -0.1",
		  GP_ERANGE, 8, 13, "Frame Time must be > 0" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: nan",
		  GP_EPARSE, 8, 13, "bad number 'nan'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Rate: 1",
		  GP_EPARSE, 8, 7, "expected 'Time:' after 'Frame'" },
		{ "HIERARCHY\nROOT r\n{\nOFFSET 1e7 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 1",
		  GP_ERANGE, 4, 1, "OFFSET of 'r' is beyond" },
		{ NULL, 0, 0, 0, NULL }, /* the motion cases below are built from H */
	};
	struct bad motion[] = {
		{ "}\nMOTION\nFrames: 2\nFrame Time: 1\n1\n2x\n", GP_EPARSE, 11, 1, "bad number '2x'" },
		{ "}\nMOTION\nFrames: 1\nFrame Time: 1\n1 {\n", GP_EPARSE, 10, 3, "bad number '{'" },
		/* a NaN or infinite channel (a rotation here) never reaches a clip */
		{ "}\nMOTION\nFrames: 2\nFrame Time: 1\n1\nnan\n", GP_EPARSE, 11, 1, "bad number 'nan'" },
		{ "}\nMOTION\nFrames: 2\nFrame Time: 1\n1\n-NaN\n", GP_EPARSE, 11, 1, "bad number '-NaN'" },
		{ "}\nMOTION\nFrames: 1\nFrame Time: 1\n  inf\n", GP_EPARSE, 10, 3, "bad number 'inf'" },
		{ "}\nMOTION\nFrames: 1\nFrame Time: 1\n-Infinity\n", GP_EPARSE, 10, 1,
		  "bad number '-Infinity'" },
		{ "}\nMOTION\nFrames: 1\nFrame Time: 1\n1e999\n", GP_ERANGE, 10, 1, "out of range" },
	};
	struct bvh b;
	struct gp_error e;
	char text[512];

	(void)state;
	for (int i = 0; cases[i].text != NULL; i++) {
		int rc = parse(cases[i].text, &metres, &b, &e);

		if (rc != cases[i].code || e.line != cases[i].line || e.col != cases[i].col ||
		    strstr(e.msg, cases[i].msg) == NULL) {
			print_message("case %d: got %d %d:%d: %s\n", i, rc, e.line, e.col, e.msg);
			fail();
		}
		assert_null(b.skel.name);
	}
	for (size_t i = 0; i < sizeof(motion) / sizeof(motion[0]); i++) {
		snprintf(text, sizeof(text), "%s%s", H, motion[i].text);
		assert_int_equal(parse(text, &metres, &b, &e), motion[i].code);
		assert_int_equal(e.line, motion[i].line);
		assert_int_equal(e.col, motion[i].col);
		assert_non_null(strstr(e.msg, motion[i].msg));
	}
	/* a position value beyond the range is found at its token */
	assert_int_equal(parse("HIERARCHY ROOT r { OFFSET 0 0 0 CHANNELS 1 Xposition } MOTION "
	    "Frames: 1 Frame Time: 1\n  2e6", &metres, &b, &e), GP_ERANGE);
	assert_int_equal(e.line, 2);
	assert_int_equal(e.col, 3);
}

static void
test_every_truncation(void **state)
{
	/* every prefix of a valid file either parses or fails with a position, never worse */
	size_t len = strlen(small);
	struct gp_error e;
	struct bvh b;

	(void)state;
	for (size_t n = 0; n < len; n++) {
		int rc = bvh_parse(small, n, "t.bvh", &metres, &b, &e);

		if (rc == 0) {
			assert_true(b.nframes >= 1);
			bvh_free(&b);
		} else {
			assert_true(e.line >= 1 && e.col >= 1);
			assert_null(b.skel.name);
		}
	}
}

/* ---- limits ---------------------------------------------------------------------- */

static void
test_limits(void **state)
{
	size_t cap = 64 * 1100 + 256, o;
	char *t = malloc(cap);
	struct gp_error e;
	struct bvh b;

	(void)state;
	assert_non_null(t);
	/* nesting: 64 levels load, 65 do not */
	for (int levels = 64; levels <= 65; levels++) {
		o = (size_t)snprintf(t, cap, "HIERARCHY\nROOT r {OFFSET 0 0 0\n");
		for (int d = 1; d < levels; d++)
			o += (size_t)snprintf(t + o, cap - o, "JOINT j%d {OFFSET 0 0 0\n", d);
		for (int d = 0; d < levels; d++)
			o += (size_t)snprintf(t + o, cap - o, "}");
		snprintf(t + o, cap - o, " MOTION Frames: 0 Frame Time: 1");
		if (levels == 64) {
			parse_ok(t, NULL, &b);
			bvh_free(&b);
		} else {
			assert_int_equal(parse(t, NULL, &b, &e), GP_ELIMIT);
			assert_int_equal(e.line, 66);
			assert_non_null(strstr(e.msg, "nesting deeper than 64"));
		}
	}
	/* nodes: SKEL_MAX_NODES load, one more does not */
	for (int nodes = SKEL_MAX_NODES; nodes <= SKEL_MAX_NODES + 1; nodes++) {
		o = (size_t)snprintf(t, cap, "HIERARCHY\nROOT r {OFFSET 0 0 0\n");
		for (int k = 1; k < nodes; k++)
			o += (size_t)snprintf(t + o, cap - o, "JOINT j%d {OFFSET 0 0 0}\n", k);
		snprintf(t + o, cap - o, "} MOTION Frames: 0 Frame Time: 1");
		if (nodes == SKEL_MAX_NODES) {
			parse_ok(t, NULL, &b);
			assert_int_equal(b.skel.n, SKEL_MAX_NODES);
			bvh_free(&b);
		} else {
			assert_int_equal(parse(t, NULL, &b, &e), GP_ELIMIT);
			assert_int_equal(e.line, 1 + nodes);
		}
	}
	/* many stored poses for very few values */
	o = (size_t)snprintf(t, cap, "HIERARCHY\nROOT r {OFFSET 0 0 0\n");
	for (int k = 1; k < 1000; k++)
		o += (size_t)snprintf(t + o, cap - o, "End Site {OFFSET 0 0 0}\n");
	snprintf(t + o, cap - o, "} MOTION Frames: 1000000 Frame Time: 1\n");
	assert_int_equal(parse(t, NULL, &b, &e), GP_ELIMIT);
	/* a name that does not fit */
	memset(t, 'n', 200);
	memcpy(t, "HIERARCHY ROOT ", 15);
	snprintf(t + 100, cap - 100, " { OFFSET 0 0 0 } MOTION Frames: 0 Frame Time: 1");
	assert_int_equal(parse(t, NULL, &b, &e), GP_ELIMIT);
	assert_int_equal(e.col, 16);
	free(t);
}

/* A long frame line (far over any fixed line buffer). */
static void
test_long_line(void **state)
{
	size_t joints = 1000, cap = joints * 120 + 256, o;
	char *t = malloc(cap);
	struct bvh b;

	(void)state;
	assert_non_null(t);
	o = (size_t)snprintf(t, cap, "HIERARCHY ROOT r {OFFSET 0 0 0 CHANNELS 3 Xrotation "
	    "Yrotation Zrotation\n");
	for (size_t k = 1; k < joints; k++)
		o += (size_t)snprintf(t + o, cap - o, "JOINT j%zu {OFFSET 0 0 0 CHANNELS 3 "
		    "Zrotation Xrotation Yrotation}\n", k);
	o += (size_t)snprintf(t + o, cap - o, "} MOTION Frames: 1 Frame Time: 1\n");
	for (size_t k = 0; k < joints * 3; k++)
		o += (size_t)snprintf(t + o, cap - o, "-12.345678 ");
	parse_ok(t, &metres, &b);
	assert_int_equal(b.nframes, 1);
	assert_int_equal(b.nchannels, 3000);
	bvh_free(&b);
	free(t);
}

/* ---- writer and round trips -------------------------------------------------------- */

/* Write b to memory and parse it back in metres. */
static void
round_trip(const struct bvh *b, double scale, struct bvh *back)
{
	struct gp_error e;
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	struct bvh_opts o = { 1.0 / scale, 'y', 1 };
	int rc;

	assert_non_null(f);
	rc = bvh_write(f, b, scale, &e);
	if (rc != 0)
		print_message("write: %s\n", e.msg);
	assert_int_equal(rc, 0);
	fclose(f);
	rc = bvh_parse(buf, len, "rt.bvh", &o, back, &e);
	if (rc != 0)
		print_message("reparse: %d:%d: %s\n", e.line, e.col, e.msg);
	assert_int_equal(rc, 0);
	free(buf);
}

/* Max distance between the joint world positions of a and b over all frames. */
static double
pose_distance(const struct bvh *a, const struct bvh *b)
{
	static vec3 wa[SKEL_MAX_NODES], wb[SKEL_MAX_NODES];
	double worst = 0;

	assert_int_equal(a->skel.n, b->skel.n);
	assert_int_equal(a->nframes, b->nframes);
	for (int f = -1; f < a->nframes; f++) {
		world(a, f, wa);
		world(b, f, wb);
		for (int i = 0; i < a->skel.n; i++) {
			double d = glm_vec3_distance(wa[i], wb[i]);

			if (!(d <= worst))
				worst = d;
		}
	}
	return worst;
}

static void
test_round_trip_orders_and_gimbal(void **state)
{
	static const char *orders[6] = { "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX" };
	/* frames include b = +-90 (gimbal lock) and large angles */
	static const char *frames = "10 20 30 40 50 60  0 90 0 15 -90 25  170 89.9999 -170 "
	    "-30 90 45  359 -720 1000 0 0 0  90 -90 90 -90 90 -90";
	char text[1024];
	struct bvh b, back;

	(void)state;
	for (int o = 0; o < 6; o++) {
		snprintf(text, sizeof(text), "HIERARCHY ROOT r { OFFSET 0 1 0 CHANNELS 3 "
		    "%crotation %crotation %crotation JOINT c { OFFSET 0.3 0.2 -0.5 CHANNELS 3 "
		    "Zrotation Yrotation Xrotation End Site { OFFSET 1 0.5 0.25 } } } MOTION "
		    "Frames: 5 Frame Time: 0.0083333 %s", orders[o][0], orders[o][1], orders[o][2],
		    frames);
		parse_ok(text, &metres, &b);
		round_trip(&b, 1.0, &back);
		assert_true(pose_distance(&b, &back) < 1e-5);
		/* the root was given its position channels, the order was kept */
		assert_int_equal(back.nchan[0], 6);
		assert_string_equal(back.rotation_orders[0], orders[o]);
		assert_true(back.frame_time == 0.0083333);
		bvh_free(&back);
		round_trip(&b, 100.0, &back);
		assert_true(pose_distance(&b, &back) < 1e-5);
		bvh_free(&back);
		bvh_free(&b);
	}
}

/* A struct built in memory, the way the motion generator fills one: channels NULL,
 * random rotations; the writer must add channels rather than drop motion. */
static void
test_write_built_in_memory(void **state)
{
	struct bvh b, back;
	uint32_t seed = 12345;

	(void)state;
	memset(&b, 0, sizeof(b));
	assert_int_equal(skel_alloc(&b.skel, 4), 0);
	for (int i = 0; i < 4; i++) {
		snprintf(b.skel.name[i], SKEL_NAME_MAX, "j%d", i);
		b.skel.parent[i] = i - 1;
		glm_vec3_copy((vec3){ 0.1f * i, 0.3f, -0.2f }, b.skel.offset[i]);
	}
	b.skel.is_end[3] = 1;
	b.nframes = 20;
	b.frame_time = 1.0 / 30;
	b.rot = calloc(80, sizeof(*b.rot));
	b.pos = calloc(80, sizeof(*b.pos));
	assert_non_null(b.rot);
	assert_non_null(b.pos);
	for (int k = 0; k < 80; k++) {
		versor q;

		for (int a = 0; a < 4; a++) {
			seed = seed * 1664525u + 1013904223u;
			q[a] = (float)((seed >> 8) / 16777216.0 - 0.5);
		}
		glm_quat_normalize(q);
		if (k % 4 == 3)
			glm_quat_identity(q);
		glm_quat_copy(q, b.rot[k]);
		glm_vec3_copy(b.skel.offset[k % 4], b.pos[k]);
		if (k % 4 == 0)
			b.pos[k][2] += 0.01f * k;
	}
	round_trip(&b, 1.0, &back);
	assert_true(pose_distance(&b, &back) < 1e-4);
	assert_int_equal(back.nchan[0], 6);
	assert_int_equal(back.nchan[1], 3);
	assert_int_equal(back.nchan[3], 0);
	bvh_free(&back);
	/* bad structures are refused, not written */
	b.frame_time = 0;
	assert_int_equal(bvh_write(stdout, &b, 1.0, NULL), GP_EINVAL);
	b.frame_time = 0.1;
	b.rot[5][0] = NAN;
	{
		FILE *f = fopen("/dev/null", "w");
		struct gp_error e;

		assert_non_null(f);
		assert_int_equal(bvh_write(f, &b, 1.0, &e), GP_EINVAL);
		assert_non_null(strstr(e.msg, "frame 1"));
		fclose(f);
	}
	bvh_free(&b);
}

/* Under a comma-decimal LC_NUMERIC both directions still use '.'; the large-value
 * fallback of the writer (printf) included. */
static void
test_comma_locale(void **state)
{
	struct bvh b, back;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	(void)state;
	if (setlocale(LC_NUMERIC, "de_DE.UTF-8") == NULL &&
	    setlocale(LC_NUMERIC, "fr_FR.UTF-8") == NULL) {
		print_message("SKIP: no comma-decimal locale installed\n");
		skip();
	}
	parse_ok(small, &metres, &b);
	assert_true(b.frame_time == 0.5);
	f = open_memstream(&buf, &len);
	assert_non_null(f);
	assert_int_equal(bvh_write(f, &b, 1.0, NULL), 0);
	assert_int_equal(bvh_write(f, &b, 1e9, NULL), 0);
	fclose(f);
	assert_null(strchr(buf, ','));
	assert_non_null(strstr(buf, "Frame Time: 0.5\n"));
	assert_non_null(strstr(buf, "OFFSET 1.0000000000e+09 2.0000000000e+09 3.0000000000e+09"));
	*strstr(buf + 1, "HIERARCHY") = '\0';
	parse_ok(buf, &metres, &back);
	assert_true(pose_distance(&b, &back) < 1e-5);
	setlocale(LC_NUMERIC, "C");
	bvh_free(&back);
	free(buf);
	bvh_free(&b);
}

static void
test_save_atomic(void **state)
{
	char dir[] = "/tmp/test_bvh.XXXXXX", path[64];
	struct gp_error e;
	struct bvh b, back;
	DIR *d;
	struct dirent *de;
	int files = 0;

	(void)state;
	assert_non_null(mkdtemp(dir));
	parse_ok(small, &metres, &b);
	snprintf(path, sizeof(path), "%s/out.bvh", dir);
	assert_int_equal(bvh_save(path, &b, 1.0, &e), 0);
	assert_int_equal(bvh_save(path, &b, 1.0, &e), 0); /* replaces */
	assert_int_equal(bvh_load(path, &metres, &back, &e), 0);
	assert_true(pose_distance(&b, &back) < 1e-5);
	bvh_free(&back);
	assert_non_null(d = opendir(dir));
	while ((de = readdir(d)) != NULL)
		files += de->d_name[0] != '.';
	closedir(d);
	assert_int_equal(files, 1); /* no temporary left behind */
	unlink(path);
	rmdir(dir);
	snprintf(path, sizeof(path), "%s/no/such/dir.bvh", dir);
	assert_int_equal(bvh_save(path, &b, 1.0, &e), GP_EIO);
	assert_string_equal(e.file, path);
	assert_int_equal(bvh_load(path, NULL, &back, &e), GP_EINPUT);
	bvh_free(&b);
}

/* ---- the shared fixtures ---------------------------------------------------------- */

struct fixture {
	char file[96];
	int frames, joints, ends, channels;
	double frame_time;
};

/* Rows of SOURCES.md's summary table:
 * | `file` | bytes | motion | Frames | `ft` (fps) | joints + End Sites | channels | ... */
static int
read_sources(struct fixture *fx, int max)
{
	FILE *f = fopen(FIXTURES "/SOURCES.md", "r");
	char line[2048];
	int n = 0;

	if (f == NULL)
		return -1;
	while (n < max && fgets(line, sizeof(line), f) != NULL) {
		char *col[9], *p = line;
		int k = 0;

		if (strncmp(line, "| `", 3) != 0)
			continue;
		for (char *bar; k < 9 && (bar = strchr(p, '|')) != NULL; p = bar + 1)
			col[k++] = bar + 1;
		if (k < 8)
			continue;
		if (sscanf(col[0], " `%95[^`]`", fx[n].file) != 1 ||
		    sscanf(col[3], " %d", &fx[n].frames) != 1 ||
		    sscanf(col[5], " %d + %d", &fx[n].joints, &fx[n].ends) != 2 ||
		    sscanf(col[6], " %d", &fx[n].channels) != 1)
			continue;
		p = strchr(col[4], '`');
		*strchr(p + 1, '`') = '\0';
		assert_int_equal(num_parse_str(p + 1, &fx[n].frame_time), NUM_OK);
		n++;
	}
	fclose(f);
	return n;
}

static int
fixtures_or_skip(struct fixture *fx, int max)
{
	int n = read_sources(fx, max);

	if (n < 0) {
		print_message("SKIP: " FIXTURES " is absent (no ../shared beside the repo)\n");
		skip();
	}
	assert_int_equal(n, 7);
	return n;
}

static void
test_fixture_counts(void **state)
{
	struct fixture fx[16];
	int n = fixtures_or_skip(fx, 16), seen = 0;
	char path[sizeof(((struct fixture *)0)->file) + 2048];
	DIR *d;
	struct dirent *de;

	(void)state;
	for (int i = 0; i < n; i++) {
		struct gp_error e;
		struct bvh b;

		snprintf(path, sizeof(path), FIXTURES "/%s", fx[i].file);
		if (bvh_load(path, NULL, &b, &e) != 0)
			print_message("%s:%d:%d: %s\n", e.file, e.line, e.col, e.msg);
		assert_int_equal(e.code, 0);
		assert_int_equal(skel_joint_count(&b.skel), fx[i].joints);
		assert_int_equal(b.skel.n - skel_joint_count(&b.skel), fx[i].ends);
		assert_int_equal(b.nchannels, fx[i].channels);
		assert_int_equal(b.nframes, fx[i].frames);
		assert_true(b.frame_time == fx[i].frame_time);
		assert_string_equal(b.warning, "");
		if (strstr(fx[i].file, "cmu1") != NULL) {
			assert_string_equal(b.rotation_orders[0], "ZYX");
			assert_int_equal(b.rotation_order_joints[0], 19);
			assert_int_equal(b.rotation_order_joints[1], 12);
		}
		bvh_free(&b);
	}
	/* and every .bvh in the folder is one of the rows */
	assert_non_null(d = opendir(FIXTURES));
	while ((de = readdir(d)) != NULL) {
		size_t l = strlen(de->d_name);
		int found = 0;

		if (l < 4 || strcmp(de->d_name + l - 4, ".bvh") != 0)
			continue;
		for (int i = 0; i < n; i++)
			found |= strcmp(fx[i].file, de->d_name) == 0;
		assert_true(found);
		seen++;
	}
	closedir(d);
	assert_int_equal(seen, n);
}

static void
test_fixture_round_trip(void **state)
{
	struct fixture fx[16];
	int n = fixtures_or_skip(fx, 16);
	char path[sizeof(((struct fixture *)0)->file) + 2048];

	(void)state;
	for (int i = 0; i < n; i++) {
		struct gp_error e;
		struct bvh b, back;
		double d;

		snprintf(path, sizeof(path), FIXTURES "/%s", fx[i].file);
		assert_int_equal(bvh_load(path, NULL, &b, &e), 0);
		round_trip(&b, 1.0, &back);
		d = pose_distance(&b, &back);
		if (!(d < 1e-4))
			print_message("%s: round trip moved a joint by %g m\n", fx[i].file, d);
		assert_true(d < 1e-4);
		bvh_free(&back);
		bvh_free(&b);
	}
}

/* An independent sanity check of FK with the listed-order convention: in walk clips the
 * lowest point of the body (a foot) stays on one floor.  With the reversed product the
 * spread is 6 to 14 cm on these clips (docs/bvh-format.md 4.2). */
static void
test_fixture_floor(void **state)
{
	static const char *walks[3] = {
		"bnr1_walk_normal_002.bvh", "bnr1_walk-left_active_001.bvh",
		"bvhpython_test_mocapbank.bvh"
	};
	static vec3 w[SKEL_MAX_NODES];
	struct fixture fx[16];

	(void)state;
	fixtures_or_skip(fx, 16);
	for (int k = 0; k < 3; k++) {
		char path[sizeof(((struct fixture *)0)->file) + 2048];
		struct gp_error e;
		struct bvh b;
		double sum = 0, sum2 = 0, mean, sd;

		snprintf(path, sizeof(path), FIXTURES "/%s", walks[k]);
		assert_int_equal(bvh_load(path, NULL, &b, &e), 0);
		for (int f = 0; f < b.nframes; f++) {
			float lo;

			world(&b, f, w);
			/* below the ROOT: bnr1's joint_Root sits on y = 0 whatever the feet do */
			lo = INFINITY;
			for (int i = 0; i < b.skel.n; i++)
				if (b.skel.parent[i] >= 0)
					lo = w[i][1] < lo ? w[i][1] : lo;
			sum += lo;
			sum2 += (double)lo * lo;
		}
		mean = sum / b.nframes;
		sd = sqrt(fmax(0.0, sum2 / b.nframes - mean * mean));
		print_message("# %s: lowest point %.4f +- %.4f m\n", walks[k], mean, sd);
		assert_true(sd < 0.015);
		assert_true(fabs(mean) < 0.1);
		bvh_free(&b);
	}
}


/* ---- against the reference reader (bvh_ref.c) ------------------------------------------ */

/* Both readers on text[0..len) under opts; they must agree in everything. */
static void
same_as_reference(const char *text, size_t len, const struct bvh_opts *o, const char *what)
{
	struct gp_error ea, eb;
	struct bvh a, b;
	char why[512];
	int rca = bvh_parse(text, len, "t.bvh", o, &a, &ea);
	int rcb = bvh_ref_parse(text, len, "t.bvh", o, &b, &eb);

	if (bvh_ref_differ(rca, &ea, &a, rcb, &eb, &b, why, sizeof(why)))
		fail_msg("%s: fast and reference readers differ: %s", what, why);
	bvh_free(&a);
	bvh_free(&b);
}

static const struct bvh_opts ref_opts[4] = {
	{ 0.0, 0, 0 }, { 1.0, 'y', 1 }, { 0.01, 'z', 0 }, { 2.5, 'y', 0 }
};

static void
same_file_as_reference(const char *path)
{
	char *text = NULL;
	size_t len = 0;
	struct gp_error e;

	assert_int_equal(gp_file_read(path, BVH_MAX_FILE_BYTES, &text, &len, &e), 0);
	for (int k = 0; k < 4; k++)
		same_as_reference(text, len, &ref_opts[k], path);
	same_as_reference(text, len, NULL, path);
	/* cut inside the MOTION data: partial frames, numbers cut short, no final newline */
	for (size_t cut = 1; cut < 64 && cut < len; cut += 7)
		same_as_reference(text, len - cut, NULL, path);
	free(text);
}

static void
same_dir_as_reference(const char *dir)
{
	char path[4096];
	struct dirent *de;
	DIR *d = opendir(dir);
	int n = 0;

	if (d == NULL) {
		print_message("SKIP: %s is absent\n", dir);
		return;
	}
	while ((de = readdir(d)) != NULL) {
		size_t l = strlen(de->d_name);

		if (l < 4 || strcmp(de->d_name + l - 4, ".bvh") != 0)
			continue;
		snprintf(path, sizeof(path), "%s/%s", dir, de->d_name);
		same_file_as_reference(path);
		n++;
	}
	closedir(d);
	print_message("# %s: %d files read alike by both readers\n", dir, n);
}

static void
test_reference_files(void **state)
{
	(void)state;
	same_dir_as_reference("data");
	same_dir_as_reference("data/motions");
	same_dir_as_reference("data/postures");
	same_dir_as_reference(FIXTURES);
}

/* MOTION data of every kind the fast loop treats apart: short and long numbers, exponents,
 * signs, leading dots, braces and junk, CR, CRLF and lone-CR line ends, range errors, a
 * number right at the end of the text, and angles past 360 degrees. */
static void
test_reference_motion(void **state)
{
	static const char *const data[] = {
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 0\n",
		"1 2 3 10 20 30 40 50 60\n1 2 3 10 20 30 40 50 60",
		"-0 -0.0 +1 .5 -.5 5. 1e2 1E-013 2.36234e-013\n9.27476E-16 1 2 3 4 5\n",
		"12345678.5 1.123456789012345678 0.00000001 -1234567.1234567 1 2 3 4 5\n",
		"1 2 3 359.999999 360 -360 720.5 -1e6 1e300\n",
		/* half angles past pi/2, where the first fast sine went wrong (a fuzz find) */
		"1 2 3 359.9999 222222222222222222000890 280 -279 300.123 -181\n"
		"1 2 3 180.0001 -180.0001 359.99999999 -359.99999999 270 -270\n",
		"1 2 3 0 0 0 0 0 0\r\n4 5 6 0 0 0 90 0 0\r\n",
		"1 2 3 0 0 0 0 0 0\r4 5 6 0 0 0 90 0 0\r",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 x\n",
		"1 2 3 0 0 0 0 0 0\r\n\r\n\n4 5 6 0 0 0 90 0 1.5x\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 }\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0{0\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 1e999\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6e9 6 0 0 0 90 0 0\n",
		/* a position out of range, then a bad token in the same frame: range first */
		"1 2 3 0 0 0 0 0 0\n1e9 2 3 0 x 0 0 0 0\n",
		"1 2 3 0 0 0 0 0 0\n1 2e9 3e9 0 0 0 0 0 }\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 0 1e9 x\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0\n",
		"1 2 3 0 0 0 0 0 0 4 5 6 0 0 0 90 0 0 7 8 9 1 1 1 1 1 1\n",
		"1\t2\v3\f0 0 0 0 0 0\n\t 4 5 6 0 0 0 90 0 0\n\n\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 00000000000000000000000000000000001\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 -\n",
		"1 2 3 0 0 0 0 0 0\n4 5 6 0 0 0 90 0 nan\n",
		"",
	};
	static const char *const head[] = {
		"MOTION\nFrames: 2\nFrame Time: 0.5\n",
		"MOTION\nFrames:\t1\nFrame Time:\t.5",
		"MOTION\r\nFrames: 3\r\nFrame Time: 0.5\r\n",
	};
	const char *hier = strstr(small, "MOTION");
	char text[1024];

	(void)state;
	for (size_t h = 0; h < sizeof(head) / sizeof(head[0]); h++) {
		for (size_t d = 0; d < sizeof(data) / sizeof(data[0]); d++) {
			int n = snprintf(text, sizeof(text), "%.*s%s%s", (int)(hier - small), small,
			    head[h], data[d]);

			for (int k = 0; k < 4; k++)
				same_as_reference(text, (size_t)n, &ref_opts[k], data[d]);
			for (int cut = 0; cut < n; cut++)
				same_as_reference(text, (size_t)cut, NULL, data[d]);
		}
	}
}

/* Mutated copies of a real clip's opening, repeatably random: a byte replaced by one of
 * the characters that matter to the reader, deleted or doubled. */
static void
test_reference_mutations(void **state)
{
	static const char alphabet[] = " \t\r\n{}.-+eE0123456789x\0";
	char *text = NULL, *m;
	size_t len = 0;
	struct gp_error e;
	unsigned long long r = 0x2545F4914F6CDD1Dull;

	(void)state;
	if (gp_file_read("data/motions/walk.bvh", BVH_MAX_FILE_BYTES, &text, &len, &e) != 0) {
		print_message("SKIP: no data/motions/walk.bvh\n");
		skip();
	}
	if (len > 24000)
		len = 24000;
	assert_non_null(m = malloc(len + 1));
	for (int round = 0; round < 600; round++) {
		size_t n = len, at;

		memcpy(m, text, len);
		for (int k = 0; k < 1 + round % 4; k++) {
			r ^= r << 13;
			r ^= r >> 7;
			r ^= r << 17;
			/* half the changes fall in the hierarchy, half in the data */
			at = (round & 1) ? (size_t)(r >> 8) % 3000 : (size_t)(r >> 8) % n;
			switch ((r >> 3) % 3) {
			case 0:
				m[at] = alphabet[(r >> 40) % (sizeof(alphabet) - 1)];
				break;
			case 1:
				memmove(m + at, m + at + 1, n - at - 1);
				n--;
				break;
			default:
				memmove(m + at + 1, m + at, n - at - 1);
				break;
			}
		}
		same_as_reference(m, n, &ref_opts[round % 4], "a mutation of walk.bvh");
	}
	free(m);
	free(text);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_structure),
		cmocka_unit_test(test_rotation_orders),
		cmocka_unit_test(test_listed_order_by_hand),
		cmocka_unit_test(test_mirror),
		cmocka_unit_test(test_up_z),
		cmocka_unit_test(test_auto_scale),
		cmocka_unit_test(test_position_channels_replace),
		cmocka_unit_test(test_formats),
		cmocka_unit_test(test_line_numbers_mixed_endings),
		cmocka_unit_test(test_forest),
		cmocka_unit_test(test_channel_counts),
		cmocka_unit_test(test_frames_zero),
		cmocka_unit_test(test_frames_mismatch),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_every_truncation),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_long_line),
		cmocka_unit_test(test_round_trip_orders_and_gimbal),
		cmocka_unit_test(test_write_built_in_memory),
		cmocka_unit_test(test_comma_locale),
		cmocka_unit_test(test_save_atomic),
		cmocka_unit_test(test_fixture_counts),
		cmocka_unit_test(test_fixture_round_trip),
		cmocka_unit_test(test_fixture_floor),
		cmocka_unit_test(test_reference_files),
		cmocka_unit_test(test_reference_motion),
		cmocka_unit_test(test_reference_mutations),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
