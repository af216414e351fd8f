/* SPDX-License-Identifier: MIT */
/* test_retarget.c - retargeting (src/core/model/retarget.c, rt_names.c): the shared fixtures
 * onto data/character.bvh (limb directions, feet on the floor, sides, no NaN, detected
 * up axis and height), rest-pose alignment on synthetic skeletons, and bad input. */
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
#include "core/base/err.h"
#include "core/model/retarget.h"

#define FIXTURES "../shared/fixtures/bvh"
#define CHARACTER "data/character.bvh"

/* The limb joints of each fixture family, named here independently of the code's
 * tables: upper arm, forearm, hand, upper leg, lower leg, foot; left then right. */
struct family {
	const char *prefix;
	char up;
	const char *joint[12];
};

static const struct family families[] = {
	{ "ad_cmu1_", 'y', { "LeftShoulder", "LeftElbow", "LeftWrist", "LeftHip", "LeftKnee",
	    "LeftAnkle", "RightShoulder", "RightElbow", "RightWrist", "RightHip", "RightKnee",
	    "RightAnkle" } },
	{ "ad_fair1_", 'z', { "LeftArm", "LeftForeArm", "LeftHand", "LeftUpLeg", "LeftLeg",
	    "LeftFoot", "RightArm", "RightForeArm", "RightHand", "RightUpLeg", "RightLeg",
	    "RightFoot" } },
	{ "bnr1_", 'y', { "UpperArm_L", "LowerArm_L", "Hand_L", "UpperLeg_L", "LowerLeg_L",
	    "Foot_L", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_R", "LowerLeg_R",
	    "Foot_R" } },
	{ "bvhpython_", 'y', { "LeftShoulder", "LeftElbow", "LeftWrist", "LeftHip", "LeftKnee",
	    "LeftAnkle", "RightShoulder", "RightElbow", "RightWrist", "RightHip", "RightKnee",
	    "RightAnkle" } },
};

static const char *const chr_joint[12] = { "LeftArm", "LeftForeArm", "LeftHand",
	"LeftUpLeg", "LeftLeg", "LeftFoot", "RightArm", "RightForeArm", "RightHand",
	"RightUpLeg", "RightLeg", "RightFoot" };

static const char *const fixture_files[] = {
	"ad_cmu1_jumping_jacks.bvh", "ad_fair1_dab.bvh", "ad_fair1_jumping.bvh",
	"ad_fair1_zombie.bvh", "bnr1_walk-left_active_001.bvh", "bnr1_walk_normal_002.bvh",
	"bvhpython_test_mocapbank.bvh",
};
#define NFIX ((int)(sizeof(fixture_files) / sizeof(fixture_files[0])))

static int
have_fixtures(void)
{
	FILE *f = fopen(FIXTURES "/SOURCES.md", "r");

	if (f == NULL)
		return 0;
	fclose(f);
	return 1;
}

static void
load_character(struct bvh *chr)
{
	struct gp_error e;

	assert_int_equal(bvh_load(CHARACTER, NULL, chr, &e), GP_OK);
}

static float
yaw_of(const vec3 l, const vec3 r)
{
	/* heading of a left-to-right line on the floor */
	return atan2f(r[2] - l[2], r[0] - l[0]);
}

static void
turn_y(vec3 v, float a)
{
	float c = cosf(a), s = sinf(a), x = v[0], z = v[2];

	v[0] = c * x - s * z;
	v[2] = s * x + c * z;
}

static float
lowest_below(const struct skel *s, int j, vec3 *w)
{
	float lo = w[j][1];

	for (int i = j + 1; i < s->n; i++) {
		int p = s->parent[i];

		while (p > j)
			p = s->parent[p];
		if (p != j)
			break;
		if (w[i][1] < lo)
			lo = w[i][1];
	}
	return lo;
}

static int
cmp_float(const void *a, const void *b)
{
	float x = *(const float *)a, y = *(const float *)b;

	return x < y ? -1 : x > y;
}

/* Retarget one fixture and measure it against the source. */
static void
check_fixture(const char *file, const struct bvh *chr)
{
	const struct family *fam = NULL;
	char path[512];
	struct bvh src, out;
	struct bvh_units u;
	struct rt_report rep;
	struct gp_error e;
	int sj[12], cj[12], n, nerr = 0, floor_frames = 0, floor_ok = 0, side_ok = 0, planted = 0;
	float slide = 0.0f, prev_sl[2] = { 1.0f, 1.0f };
	vec3 prev_s[2], prev_c[2];
	float *errs, sfloor = 1e9f, mean = 0.0f, p90;
	vec3 *sw, *cw;
	versor *sr, *cr;

	for (size_t k = 0; k < sizeof(families) / sizeof(families[0]); k++)
		if (strncmp(file, families[k].prefix, strlen(families[k].prefix)) == 0)
			fam = &families[k];
	assert_non_null(fam);
	snprintf(path, sizeof(path), FIXTURES "/%s", file);
	assert_int_equal(bvh_load(path, NULL, &src, &e), GP_OK);
	bvh_units_detect(&src, 0, 0.0, &u);
	assert_int_equal(u.up[1], fam->up);
	assert_int_equal(u.up[0], '+');
	assert_true(u.height >= 1.4 && u.height <= 2.0);
	assert_int_equal(rt_retarget(&src, &chr->skel, NULL, path, &out, NULL, &rep, &e), GP_OK);
	assert_int_equal(out.nframes, src.nframes);
	for (int k = 0; k < 12; k++) {
		sj[k] = skel_find(&src.skel, fam->joint[k]);
		cj[k] = skel_find(&out.skel, chr_joint[k]);
		assert_true(sj[k] >= 0 && cj[k] >= 0);
	}
	sw = calloc((size_t)src.skel.n, sizeof(*sw));
	sr = calloc((size_t)src.skel.n, sizeof(*sr));
	cw = calloc((size_t)out.skel.n, sizeof(*cw));
	cr = calloc((size_t)out.skel.n, sizeof(*cr));
	errs = calloc((size_t)src.nframes * 8, sizeof(*errs));
	assert_true(sw && sr && cw && cr && errs);
	/* the source's floor: its lowest foot point over the clip (metres) */
	for (int f = 0; f < src.nframes; f++) {
		skel_fk(&src.skel, 0, src.rot + (size_t)f * src.skel.n,
		    src.pos + (size_t)f * src.skel.n, sr, sw);
		for (int s = 0; s < 2; s++)
			sfloor = fminf(sfloor, lowest_below(&src.skel, sj[6 * s + 5], sw));
	}
	for (int f = 0; f < src.nframes; f++) {
		float ys, yc, cl[2], sl[2];

		skel_fk(&src.skel, 0, src.rot + (size_t)f * src.skel.n,
		    src.pos + (size_t)f * src.skel.n, sr, sw);
		skel_fk(&out.skel, 0, out.rot + (size_t)f * out.skel.n,
		    out.pos + (size_t)f * out.skel.n, cr, cw);
		for (int j = 0; j < out.skel.n; j++)
			for (int a = 0; a < 3; a++)
				assert_true(isfinite(cw[j][a]));
		/* heading alignment from the hips line (left to right upper leg) */
		ys = yaw_of(sw[sj[3]], sw[sj[9]]);
		yc = yaw_of(cw[cj[3]], cw[cj[9]]);
		for (int s = 0; s < 2; s++) {
			for (int b = 0; b < 4; b++) {
				/* bones: upper arm, forearm, upper leg, lower leg */
				int a0 = 6 * s + (b < 2 ? b : b + 1), a1 = a0 + 1;
				vec3 ds, dc;

				glm_vec3_sub(sw[sj[a1]], sw[sj[a0]], ds);
				glm_vec3_sub(cw[cj[a1]], cw[cj[a0]], dc);
				glm_vec3_normalize(ds);
				glm_vec3_normalize(dc);
				turn_y(ds, yc - ys);
				errs[nerr++] = acosf(fminf(1.0f, fmaxf(-1.0f, glm_vec3_dot(ds, dc)))) *
				    (float)(180.0 / GLM_PI);
			}
			sl[s] = lowest_below(&src.skel, sj[6 * s + 5], sw) - sfloor;
			cl[s] = lowest_below(&out.skel, cj[6 * s + 5], cw);
			assert_true(cl[s] > -0.02f);
			/* sliding: a source foot on its floor and still (under 3 mm a frame) for
			 * two frames; the character's ankle must not move more on the floor plane */
			if (f > 0 && sl[s] < 0.02f && prev_sl[s] < 0.02f) {
				float ds = hypotf(sw[sj[6 * s + 5]][0] - prev_s[s][0],
				    sw[sj[6 * s + 5]][2] - prev_s[s][2]);
				float dc = hypotf(cw[cj[6 * s + 5]][0] - prev_c[s][0],
				    cw[cj[6 * s + 5]][2] - prev_c[s][2]);

				if (ds < 0.003f) {
					planted++;
					slide = fmaxf(slide, dc - ds);
				}
			}
			prev_sl[s] = sl[s];
			glm_vec3_copy(sw[sj[6 * s + 5]], prev_s[s]);
			glm_vec3_copy(cw[cj[6 * s + 5]], prev_c[s]);
		}
		if (fminf(sl[0], sl[1]) < 0.02f) {
			floor_frames++;
			floor_ok += fminf(cl[0], cl[1]) <= 0.02f;
			if (getenv("RT_DEBUG") != NULL && fminf(cl[0], cl[1]) > 0.02f)
				print_message("frame %d: source %.3f %.3f character %.3f %.3f\n", f,
				    (double)sl[0], (double)sl[1], (double)cl[0], (double)cl[1]);
		}
		/* sides: each character hand and foot, relative to the hips, is nearer the
		 * source's one of the same side than the other side's */
		{
			int hs = skel_find(&src.skel, "Hips"), hc = 0, good = 1;

			for (int t = 2; t <= 5; t += 3) {
				vec3 c, s0, s1;

				glm_vec3_sub(cw[cj[t]], cw[hc], c);
				glm_vec3_sub(sw[sj[t]], sw[hs], s0);
				glm_vec3_sub(sw[sj[t + 6]], sw[hs], s1);
				turn_y(s0, yc - ys);
				turn_y(s1, yc - ys);
				good &= glm_vec3_distance(c, s0) <= glm_vec3_distance(c, s1);
			}
			side_ok += good;
		}
	}
	for (int i = 0; i < nerr; i++)
		mean += errs[i] / (float)nerr;
	if (getenv("RT_DEBUG") != NULL) {
		float bm[8] = {0};

		for (int i = 0; i < nerr; i++)
			bm[i % 8] += errs[i];
		for (int b = 0; b < 8; b++)
			print_message(" %.1f", (double)(bm[b] / (float)(nerr / 8)));
		print_message("\n");
	}
	qsort(errs, (size_t)nerr, sizeof(*errs), cmp_float);
	p90 = errs[(int)(0.9f * (float)(nerr - 1))];
	n = src.nframes;
	print_message("%-30s up %s %.2f m  limb error mean %.2f p90 %.2f deg  floor %d/%d  "
	    "sides %d/%d  planted %d, slide %.1f mm\n", file, u.up, u.height, (double)mean,
	    (double)p90, floor_ok, floor_frames, side_ok, n, planted, (double)slide * 1e3);
	assert_true(slide <= 0.002f);
	assert_true(mean <= 10.0f);
	assert_true(p90 <= 20.0f);
	assert_int_equal(floor_ok, floor_frames);
	assert_true(side_ok >= (9 * n + 9) / 10);
	free(sw);
	free(sr);
	free(cw);
	free(cr);
	free(errs);
	bvh_free(&out);
	bvh_free(&src);
}

static void
test_fixtures(void **state)
{
	struct bvh chr;

	(void)state;
	if (!have_fixtures()) {
		print_message("SKIP: " FIXTURES " is absent (no ../shared beside the repo)\n");
		skip();
	}
	load_character(&chr);
	for (int i = 0; i < NFIX; i++)
		check_fixture(fixture_files[i], &chr);
	bvh_free(&chr);
}

/* ---- synthetic skeletons ---------------------------------------------------------- */

/* A source with the character's joints, its rest pose turned by q (offsets q o), posed
 * with local rotations pose[] on the character's rest (so, in the source's own terms,
 * root L q^-1 and q L q^-1 below) at root position rp: the same world pose whatever q. */
static void
make_source(struct bvh *b, const struct skel *chr, const versor q, versor *pose,
    const vec3 rp, int nframes)
{
	versor qi;

	memset(b, 0, sizeof(*b));
	assert_int_equal(skel_copy(&b->skel, chr), GP_OK);
	for (int i = 0; i < chr->n; i++)
		glm_quat_rotatev((float *)q, chr->offset[i], b->skel.offset[i]);
	glm_quat_conjugate((float *)q, qi);
	b->nframes = nframes;
	b->frame_time = 1.0 / 30.0;
	b->scale = 1.0;
	b->up = 'y';
	b->rot = calloc((size_t)nframes * chr->n, sizeof(*b->rot));
	b->pos = calloc((size_t)nframes * chr->n, sizeof(*b->pos));
	assert_true(b->rot != NULL && b->pos != NULL);
	for (int f = 0; f < nframes; f++) {
		versor *r = b->rot + (size_t)f * chr->n;
		vec3 *p = b->pos + (size_t)f * chr->n;

		for (int i = 0; i < chr->n; i++) {
			if (chr->parent[i] < 0)
				glm_quat_mul(pose[i], qi, r[i]);
			else {
				glm_quat_mul((float *)q, pose[i], r[i]);
				glm_quat_mul(r[i], qi, r[i]);
			}
			glm_vec3_copy(b->skel.offset[i], p[i]);
		}
		glm_vec3_copy((float *)rp, p[0]);
	}
}

static void
rot_about(versor q, float deg, float x, float y, float z)
{
	glm_quatv(q, deg * (float)(GLM_PI / 180.0), (vec3){ x, y, z });
}

/* Arms and spine moved, the right leg lifted with a bent knee, the left leg straight with
 * its foot flat on the floor, turned 30 degrees. */
static void
test_pose(const struct skel *chr, versor *pose)
{
	for (int i = 0; i < chr->n; i++)
		glm_quat_identity(pose[i]);
	rot_about(pose[0], 30.0f, 0, 1, 0);
	rot_about(pose[skel_find(chr, "Spine")], 10.0f, 1, 0, 0);
	rot_about(pose[skel_find(chr, "LeftArm")], 30.0f, 0, 0, 1);
	rot_about(pose[skel_find(chr, "LeftForeArm")], -50.0f, 1, 0, 0);
	rot_about(pose[skel_find(chr, "RightForeArm")], 40.0f, 0, 1, 0);
	rot_about(pose[skel_find(chr, "RightUpLeg")], -40.0f, 1, 0, 0);
	rot_about(pose[skel_find(chr, "RightLeg")], 60.0f, 1, 0, 0);
}

static void
world_of(const struct bvh *b, int f, vec3 *w)
{
	versor *wr = calloc((size_t)b->skel.n, sizeof(*wr));

	assert_non_null(wr);
	skel_fk(&b->skel, 0, b->rot + (size_t)f * b->skel.n, b->pos + (size_t)f * b->skel.n,
	    wr, w);
	free(wr);
}

/* World positions of src retargeted onto chr, frame 1. */
static void
retarget_world(const struct bvh *src, const struct skel *chr, vec3 *w)
{
	struct bvh out;
	struct rt_report rep;
	struct gp_error e;

	assert_int_equal(rt_retarget(src, chr, NULL, "turned.bvh", &out, NULL, &rep, &e), GP_OK);
	world_of(&out, out.nframes - 1, w);
	bvh_free(&out);
}

static float
worst_distance(vec3 *a, vec3 *b, const struct skel *s, int legs)
{
	float worst = 0.0f;

	for (int i = 0; i < s->n; i++) {
		int leg = strstr(s->name[i], "Leg") != NULL || strstr(s->name[i], "Foot") != NULL ||
		    strstr(s->name[i], "Toe") != NULL;
		int foot = strstr(s->name[i], "Foot") != NULL || strstr(s->name[i], "Toe") != NULL;

		/* legs: the feet; the knees bend a little where the softening acts */
		if (legs ? foot : !leg)
			worst = fmaxf(worst, glm_vec3_distance(a[i], b[i]));
	}
	return worst;
}

/* Retargeting a source turned by q at rest gives the same world pose as the unturned
 * one, and that is the source's own: exactly above the legs, and for the feet within
 * the leg IK's softening (a straight leg ends up to 1 cm short, its knee a little bent). */
static void
check_same_world(const struct skel *chr, const versor q)
{
	struct bvh src, flat;
	versor pose[SKEL_MAX_NODES], id = { 0, 0, 0, 1 };
	vec3 ws[SKEL_MAX_NODES], w0[SKEL_MAX_NODES], wq[SKEL_MAX_NODES];
	float turned, body, legs;

	test_pose(chr, pose);
	make_source(&flat, chr, id, pose, (vec3){ 0.1f, 0.95f, 0.2f }, 2);
	make_source(&src, chr, q, pose, (vec3){ 0.1f, 0.95f, 0.2f }, 2);
	world_of(&flat, 1, ws);
	retarget_world(&flat, chr, w0);
	retarget_world(&src, chr, wq);
	turned = fmaxf(worst_distance(w0, wq, chr, 0), worst_distance(w0, wq, chr, 1));
	body = worst_distance(ws, w0, chr, 0);
	legs = worst_distance(ws, w0, chr, 1);
	print_message("rest turned (%.2f %.2f %.2f %.2f): %.2g m from the unturned, source "
	    "pose within %.2g m (feet %.2g m)\n", (double)q[0], (double)q[1], (double)q[2],
	    (double)q[3], (double)turned, (double)body, (double)legs);
	assert_true(turned < 1e-3f);
	assert_true(body < 1e-3f);
	assert_true(legs < 0.01f);
	bvh_free(&flat);
	bvh_free(&src);
}

static void
test_rest_alignment(void **state)
{
	struct bvh chr;
	versor q;

	(void)state;
	load_character(&chr);
	glm_quat_identity(q);
	check_same_world(&chr.skel, q);
	rot_about(q, 90.0f, 0, 0, 1);   /* lying on its side, as the Bandai rest pose */
	check_same_world(&chr.skel, q);
	rot_about(q, 90.0f, 1, 0, 0);   /* lying on its back */
	check_same_world(&chr.skel, q);
	rot_about(q, 90.0f, 0, 1, 0);   /* facing x */
	check_same_world(&chr.skel, q);
	bvh_free(&chr);
}

/* A T-pose source whose arms come down to the character's A-pose angle leaves the
 * A-pose character's arms at rest. */
static void
test_t_pose_drives_a_pose(void **state)
{
	struct bvh chr, src, out;
	struct rt_report rep;
	struct gp_error e;
	versor pose[SKEL_MAX_NODES], id = { 0, 0, 0, 1 };
	vec3 wc[SKEL_MAX_NODES], rest[SKEL_MAX_NODES];
	const char *arm[2][2] = { { "LeftArm", "LeftForeArm" }, { "RightArm", "RightForeArm" } };

	(void)state;
	load_character(&chr);
	for (int i = 0; i < chr.skel.n; i++)
		glm_quat_identity(pose[i]);
	make_source(&src, &chr.skel, id, pose, (vec3){ 0.0f, 0.95f, 0.0f }, 1);
	for (int s = 0; s < 2; s++) {
		int a = skel_find(&src.skel, arm[s][0]);
		vec3 dir, t;
		versor down;

		/* straighten the source's arm sideways at rest (T), then bring it down */
		glm_vec3_copy(src.skel.offset[a + 1], dir);
		glm_vec3_normalize(dir);
		for (int i = a + 1; i < src.skel.n && src.skel.parent[i] >= a; i++) {
			float l = glm_vec3_norm(src.skel.offset[i]);

			if (src.skel.parent[i] == a || i == a + 2) {
				t[0] = s == 0 ? -l : l, t[1] = 0.0f, t[2] = 0.0f;
				glm_vec3_copy(t, src.skel.offset[i]);
				glm_vec3_copy(t, src.pos[i]);
			}
		}
		glm_vec3_normalize_to(src.skel.offset[a + 1], t);
		glm_quat_from_vecs(t, dir, down);
		glm_quat_copy(down, src.rot[a]);
	}
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "t-pose.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	world_of(&out, 0, wc);
	skel_rest_positions(&chr.skel, rest);
	for (int s = 0; s < 2; s++) {
		int a = skel_find(&chr.skel, arm[s][0]), b = skel_find(&chr.skel, arm[s][1]);
		vec3 dc, dr;

		glm_vec3_sub(wc[b], wc[a], dc);
		glm_vec3_sub(rest[b], rest[a], dr);
		glm_vec3_normalize(dc);
		glm_vec3_normalize(dr);
		assert_true(glm_vec3_dot(dc, dr) > cosf(1.0f * (float)(GLM_PI / 180.0)));
	}
	bvh_free(&out);
	bvh_free(&src);
	bvh_free(&chr);
}

static void parse(const char *text, const char *name, struct bvh *b);

/* ---- spine chains ------------------------------------------------------------------ */

/* BVH text of a plain humanoid (Y up, facing +z, left +x, units of `unit` m) with nspine
 * spine joints bent about x by `bend` degrees in all, over two frames. */
static void
humanoid(char *buf, size_t n, int nspine, double unit, double bend)
{
	static const char *const rot = "CHANNELS 3 Zrotation Xrotation Yrotation\n";
	size_t o = 0;
	int nj = 0;

#define PUT(...) (o += (size_t)snprintf(buf + o, n - o, __VA_ARGS__))
	PUT("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition "
	    "Zposition Zrotation Xrotation Yrotation\n");
	for (int k = 0; k < nspine; k++)
		PUT("JOINT Spine%.0d\n{\nOFFSET 0 %g 0\n%s", k, 0.5 / nspine / unit, rot);
	PUT("JOINT Neck\n{\nOFFSET 0 %g 0\n%sJOINT Head\n{\nOFFSET 0 %g 0\n%s"
	    "End Site\n{\nOFFSET 0 %g 0\n}\n}\n}\n", 0.05 / unit, rot, 0.1 / unit, rot,
	    0.12 / unit);
	nj += 2;
	for (int s = 0; s < 2; s++, nj += 4) {
		double x = s == 0 ? 1.0 : -1.0;
		const char *side = s == 0 ? "Left" : "Right";

		PUT("JOINT %sShoulder\n{\nOFFSET %g %g 0\n%sJOINT %sArm\n{\nOFFSET %g 0 0\n%s"
		    "JOINT %sForeArm\n{\nOFFSET %g 0 0\n%sJOINT %sHand\n{\nOFFSET %g 0 0\n%s"
		    "End Site\n{\nOFFSET %g 0 0\n}\n}\n}\n}\n}\n", side, x * 0.03 / unit,
		    0.03 / unit, rot, side, x * 0.15 / unit, rot, side, x * 0.28 / unit, rot, side,
		    x * 0.25 / unit, rot, x * 0.08 / unit);
	}
	for (int k = 0; k < nspine; k++)
		PUT("}\n");
	for (int s = 0; s < 2; s++, nj += 4) {
		double x = s == 0 ? 1.0 : -1.0;
		const char *side = s == 0 ? "Left" : "Right";

		PUT("JOINT %sUpLeg\n{\nOFFSET %g %g 0\n%sJOINT %sLeg\n{\nOFFSET 0 %g 0\n%s"
		    "JOINT %sFoot\n{\nOFFSET 0 %g 0\n%sJOINT %sToeBase\n{\nOFFSET 0 %g %g\n%s"
		    "End Site\n{\nOFFSET 0 %g %g\n}\n}\n}\n}\n}\n", side, x * 0.1 / unit,
		    -0.05 / unit, rot, side, -0.42 / unit, rot, side, -0.4 / unit, rot, side,
		    -0.06 / unit, 0.12 / unit, rot, -0.02 / unit, 0.05 / unit);
	}
	PUT("}\nMOTION\nFrames: 2\nFrame Time: 0.1\n");
	for (int f = 0; f < 2; f++) {
		PUT("0 %g 0 0 0 0", 0.95 / unit);
		for (int k = 0; k < nspine; k++)
			PUT(" 0 %g 0", bend / nspine);
		for (int j = 0; j < nj; j++)
			PUT(" 0 0 0");
		PUT("\n");
	}
#undef PUT
	assert_true(o < n);
}

/* Source spines of 1 to 4 bones bent 40 degrees in all onto a character spine of 3:
 * the character's spine joints turn by a third of it each, its chest as the source's. */
static void
test_spine_chains(void **state)
{
	static char text[32768];
	struct bvh chr, src, out;
	struct rt_report rep;
	struct gp_error e;
	struct bvh_units uu;
	vec3 w[SKEL_MAX_NODES];
	versor *wr = calloc(SKEL_MAX_NODES, sizeof(*wr));

	(void)state;
	assert_non_null(wr);
	humanoid(text, sizeof(text), 3, 1.0, 0.0);
	parse(text, "character3.bvh", &chr);
	for (int m = 1; m <= 4; m++) {
		humanoid(text, sizeof(text), m, 0.01, 40.0);
		parse(text, "spine.bvh", &src);
		bvh_units_detect(&src, 0, 0.0, &uu);
		assert_string_equal(uu.up, "+y");
		assert_true(fabs(src.scale - 0.01) < 1e-9);
		assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "spine.bvh", &out, NULL, &rep,
		    &e), GP_OK);
		skel_fk(&out.skel, 0, out.rot, out.pos, wr, w);
		for (int k = 0; k < 3; k++) {
			versor want;
			int j = k == 0 ? skel_find(&out.skel, "Spine") : k == 1 ?
			    skel_find(&out.skel, "Spine1") : skel_find(&out.skel, "Spine2");

			rot_about(want, 40.0f * (float)(k + 1) / 3.0f, 1, 0, 0);
			assert_true(fabsf(glm_quat_dot(want, wr[j])) > cosf(0.5f *
			    (float)(GLM_PI / 180.0) / 2.0f));
		}
		bvh_free(&out);
		bvh_free(&src);
	}
	free(wr);
	bvh_free(&chr);
}

/* ---- cyclic clips ------------------------------------------------------------------- */

/* The largest angle (degrees) between a clip's first and last frame over driven joints,
 * and the root height difference: a seamless cycle has both near 0. */
static void
seam(const struct clip *c, float *deg, float *dh)
{
	const versor *a = (const versor *)c->rot, *b = a + (size_t)(c->nframes - 1) * c->nmap;

	*deg = 0.0f;
	for (int k = 1; k < c->nmap; k++) {
		float d = fminf(1.0f, fabsf(glm_quat_dot((float *)a[k], (float *)b[k])));

		if (getenv("RT_DEBUG") != NULL && 2.0f * acosf(d) * (float)(180.0 / GLM_PI) > 1.0f)
			print_message("  seam: node %d %.2f deg\n", c->node[k],
			    (double)(2.0f * acosf(d) * (float)(180.0 / GLM_PI)));
		*deg = fmaxf(*deg, 2.0f * acosf(d) * (float)(180.0 / GLM_PI));
	}
	*dh = fabsf(c->root_pos[0][1] - c->root_pos[c->nframes - 1][1]);
}

/* The project's walk cycle, renamed and with its rest pose turned on its side, goes
 * through retargeting and stays as seamless as it was. */
static void
test_cyclic_seamless(void **state)
{
	struct bvh chr, walk, src, out;
	struct clip c0, c1;
	struct rt_report rep;
	struct gp_error e;
	versor q, qi;
	float d0, h0, d1, h1;

	(void)state;
	load_character(&chr);
	assert_int_equal(bvh_load("data/motions/walk.bvh", NULL, &walk, &e), GP_OK);
	assert_int_equal(clip_from_bvh(&c0, &walk, &chr.skel, 1, "walk.bvh", &e), GP_OK);
	seam(&c0, &d0, &h0);
	rot_about(q, 90.0f, 0, 0, 1);
	glm_quat_conjugate(q, qi);
	memset(&src, 0, sizeof(src));
	assert_int_equal(skel_copy(&src.skel, &walk.skel), GP_OK);
	src.nframes = walk.nframes;
	src.frame_time = walk.frame_time;
	src.scale = 1.0;
	src.rot = calloc((size_t)walk.nframes * walk.skel.n, sizeof(*src.rot));
	src.pos = calloc((size_t)walk.nframes * walk.skel.n, sizeof(*src.pos));
	assert_true(src.rot != NULL && src.pos != NULL);
	for (int i = 0; i < walk.skel.n; i++) {
		glm_quat_rotatev(q, walk.skel.offset[i], src.skel.offset[i]);
		if (!walk.skel.is_end[i])
			snprintf(src.skel.name[i], SKEL_NAME_MAX, "mixamorig:%.50s", walk.skel.name[i]);
	}
	for (size_t f = 0; f < (size_t)walk.nframes; f++)
		for (int i = 0; i < walk.skel.n; i++) {
			size_t x = f * walk.skel.n + i;

			if (walk.skel.parent[i] < 0) {
				glm_quat_mul(walk.rot[x], qi, src.rot[x]);
				glm_vec3_copy(walk.pos[x], src.pos[x]);
			} else {
				glm_quat_mul(q, walk.rot[x], src.rot[x]);
				glm_quat_mul(src.rot[x], qi, src.rot[x]);
				glm_quat_rotatev(q, walk.pos[x], src.pos[x]);
			}
		}
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "walk.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	assert_int_equal(clip_from_bvh(&c1, &out, &chr.skel, 1, "walk.bvh", &e), GP_OK);
	seam(&c1, &d1, &h1);
	print_message("walk seam: own %.3f deg %.4f m, retargeted %.3f deg %.4f m\n",
	    (double)d0, (double)h0, (double)d1, (double)h1);
	assert_true(d1 <= d0 + 0.5f);
	assert_true(h1 <= h0 + 0.002f);
	clip_free(&c0);
	clip_free(&c1);
	bvh_free(&out);
	bvh_free(&src);
	bvh_free(&walk);
	bvh_free(&chr);
}

/* ---- names, topology and map files ---------------------------------------------- */

static void
rename_all(struct bvh *b)
{
	for (int i = 0; i < b->skel.n; i++)
		if (!b->skel.is_end[i])
			snprintf(b->skel.name[i], SKEL_NAME_MAX, "j%d", i);
}

/* out is the retargeted pose of src, as retargeting by the names gives it. */
static void
check_world(const struct bvh *src, const struct bvh *out, float tol)
{
	vec3 ws[SKEL_MAX_NODES], wc[SKEL_MAX_NODES];
	struct bvh named;

	memset(&named, 0, sizeof(named));
	named = *src;
	assert_int_equal(skel_copy(&named.skel, &out->skel), GP_OK);
	retarget_world(&named, &out->skel, ws);
	skel_free(&named.skel);
	world_of(out, out->nframes - 1, wc);
	for (int i = 0; i < out->skel.n; i++)
		assert_true(glm_vec3_distance(ws[i], wc[i]) < tol);
}

static void
test_roles(void **state)
{
	static const char *const mixamo[] = { "mixamorig:Hips", "mixamorig:LeftArm",
		"mixamorig:LeftForeArm", "mixamorig:LeftUpLeg", NULL };
	struct bvh chr, src, out;
	struct rt_roles r;
	struct rt_report rep;
	struct gp_error e;
	versor pose[SKEL_MAX_NODES], id = { 0, 0, 0, 1 };

	(void)state;
	load_character(&chr);
	assert_true(rt_find_roles(&chr.skel, &r) >= 17);
	assert_int_equal(r.node[RT_L_UPPER_ARM], skel_find(&chr.skel, "LeftArm"));
	assert_int_equal(r.node[RT_R_TOE], skel_find(&chr.skel, "RightToeBase"));
	/* the mixamorig: prefix is no part of the name */
	test_pose(&chr.skel, pose);
	make_source(&src, &chr.skel, id, pose, (vec3){ 0.0f, 0.95f, 0.0f }, 1);
	for (int k = 0; mixamo[k] != NULL; k++)
		snprintf(src.skel.name[skel_find(&src.skel, mixamo[k] + 10)], SKEL_NAME_MAX, "%s",
		    mixamo[k]);
	assert_true(rt_find_roles(&src.skel, &r) >= 17);
	assert_int_equal(r.node[RT_L_UPPER_LEG], skel_find(&src.skel, "mixamorig:LeftUpLeg"));
	/* no name known: topology finds the same bones */
	rename_all(&src);
	assert_true(rt_find_roles(&src.skel, &r) >= 17);
	assert_string_equal(r.how, "topology");
	assert_int_equal(r.node[RT_L_FOREARM], skel_find(&chr.skel, "LeftForeArm"));
	assert_int_equal(r.node[RT_R_LOWER_LEG], skel_find(&chr.skel, "RightLeg"));
	assert_int_equal(r.node[RT_NECK], skel_find(&chr.skel, "Neck"));
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "anon.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	check_world(&src, &out, 2e-3f);
	bvh_free(&out);
	bvh_free(&src);
	bvh_free(&chr);
}

static void
write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	assert_non_null(f);
	fputs(text, f);
	fclose(f);
}

/* A map's byte order mark, NUL bytes, quoting and size (issue 29). */
static void
test_map_hostile(void **state)
{
	struct bvh chr;
	struct gp_error e;
	int src_of[SKEL_MAX_NODES];
	static const char bom[] = "\xef\xbb\xbfHips = Hips\n";
	static const char nul[] = "Hips = Hips\n# ok\nHips = Hips\0garbage\n";
	static const char secret[] = "https://alice:ghp_SECRET@github.com\n";
	static const char bad_name[] = "Hips = Hips\nSECRETjoint = Hips\n";

	(void)state;
	load_character(&chr);
	for (int i = 0; i < chr.skel.n; i++)
		src_of[i] = -1;
	assert_int_equal(rt_map_parse(bom, sizeof(bom) - 1, "m.map", &chr.skel, &chr.skel,
	    src_of, &e), GP_OK);
	assert_int_equal(src_of[skel_find(&chr.skel, "Hips")], skel_find(&chr.skel, "Hips"));
	/* a NUL byte is refused at its line, not taken as the end of it */
	assert_int_equal(rt_map_parse(nul, sizeof(nul) - 1, "m.map", &chr.skel, &chr.skel,
	    src_of, &e), GP_EPARSE);
	assert_int_equal(e.line, 3);
	assert_non_null(strstr(e.msg, "NUL byte"));
	/* the user's own map is quoted; one a trace named (no_quote) never */
	memset(&e, 0, sizeof(e));
	assert_int_equal(rt_map_parse(secret, sizeof(secret) - 1, "m.map", &chr.skel,
	    &chr.skel, src_of, &e), GP_EPARSE);
	assert_non_null(strstr(e.msg, "SECRET"));
	e.no_quote = GP_NO_QUOTE;
	assert_int_equal(rt_map_parse(secret, sizeof(secret) - 1, "m.map", &chr.skel,
	    &chr.skel, src_of, &e), GP_EPARSE);
	assert_int_equal(e.line, 1);
	assert_null(strstr(e.msg, "SECRET"));
	assert_non_null(strstr(e.msg, "expected 'character_joint = source_joint'"));
	assert_int_equal(rt_map_parse(bad_name, sizeof(bad_name) - 1, "m.map", &chr.skel,
	    &chr.skel, src_of, &e), GP_ENOENT);
	assert_int_equal(e.line, 2);
	assert_null(strstr(e.msg, "SECRET"));
	/* a device is refused without a read */
	assert_int_equal(rt_map_read("/dev/zero", &chr.skel, &chr.skel, src_of, &e),
	    GP_EINVAL);
	bvh_free(&chr);
}

static void
test_map_file(void **state)
{
	struct bvh chr, src, out;
	struct rt_report rep;
	struct gp_error e;
	versor pose[SKEL_MAX_NODES], id = { 0, 0, 0, 1 };
	char dir[] = "/tmp/test_retarget.XXXXXX", path[64], text[4096];
	int o = 0;

	(void)state;
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof(path), "%s/map", dir);
	load_character(&chr);
	test_pose(&chr.skel, pose);
	make_source(&src, &chr.skel, id, pose, (vec3){ 0.0f, 0.95f, 0.0f }, 1);
	rename_all(&src);
	/* the hips joint has four children here, so topology needs no help; a map file
	 * naming every joint must give the same pose */
	o += snprintf(text + o, sizeof(text) - o, "# character = source\n\n");
	for (int i = 0; i < chr.skel.n; i++)
		if (!chr.skel.is_end[i])
			o += snprintf(text + o, sizeof(text) - o, "%s = j%d   # joint %d\n",
			    chr.skel.name[i], i, i);
	write_file(path, text);
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	check_world(&src, &out, 2e-3f);
	bvh_free(&out);
	/* unknown joints and bad lines: FILE:LINE */
	write_file(path, "# map\nLeftUpLeg = j1\nLeftLeg = NoSuchJoint\n");
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_ENOENT);
	assert_string_equal(e.file, path);
	assert_int_equal(e.line, 3);
	assert_non_null(strstr(e.msg, "NoSuchJoint"));
	write_file(path, "Tail = j1\n");
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_ENOENT);
	assert_int_equal(e.line, 1);
	assert_non_null(strstr(e.msg, "character has no joint 'Tail'"));
	write_file(path, "\nLeftLeg j2\n");
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_EPARSE);
	assert_int_equal(e.line, 2);
	write_file(path, "LeftLeg = j2\nLeftLeg = j3\n");
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_EPARSE);
	assert_int_equal(e.line, 2);
	remove(path);
	assert_int_equal(rt_retarget(&src, &chr.skel, path, "anon.bvh", &out, NULL, &rep, &e),
	    GP_EINPUT);
	assert_string_equal(e.file, path);
	rmdir(dir);
	bvh_free(&src);
	bvh_free(&chr);
}

/* ---- bad input --------------------------------------------------------------------- */

static void
parse(const char *text, const char *name, struct bvh *b)
{
	struct gp_error e;

	assert_int_equal(bvh_parse(text, strlen(text), name, NULL, b, &e), GP_OK);
}

static void
test_refused(void **state)
{
	struct bvh chr, src, out;
	struct rt_report rep;
	struct gp_error e;

	(void)state;
	load_character(&chr);
	parse("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition "
	    "Zposition Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\n"
	    "MOTION\nFrames: 2\nFrame Time: 0.1\n0 90 0 0 0 0\n0 91 0 0 0 0\n", "one.bvh", &src);
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "one.bvh", &out, NULL, &rep, &e),
	    GP_EINVAL);
	assert_string_equal(e.file, "one.bvh");
	assert_non_null(strstr(e.msg, "single joint"));
	assert_null(out.rot);
	bvh_free(&src);
	parse("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition "
	    "Zposition Zrotation Xrotation Yrotation\nJOINT Spine\n{\nOFFSET 0 20 0\n"
	    "CHANNELS 3 Zrotation Xrotation Yrotation\nJOINT Head\n{\nOFFSET 0 40 0\n"
	    "CHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\n}\n}\n"
	    "MOTION\nFrames: 1\nFrame Time: 0.1\n0 90 0 0 0 0 0 0 0 0 0 0\n", "bust.bvh", &src);
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "bust.bvh", &out, NULL, &rep, &e),
	    GP_EINVAL);
	assert_string_equal(e.file, "bust.bvh");
	assert_non_null(strstr(e.msg, "no legs"));
	bvh_free(&src);
	bvh_free(&chr);
}

static int
all_finite(const struct bvh *b)
{
	for (size_t i = 0; i < (size_t)b->nframes * b->skel.n; i++)
		if (!isfinite(b->rot[i][0] + b->rot[i][1] + b->rot[i][2] + b->rot[i][3]) ||
		    !isfinite(b->pos[i][0] + b->pos[i][1] + b->pos[i][2]))
			return 0;
	return 1;
}

static void
test_warned(void **state)
{
	struct bvh chr, src, out;
	struct rt_report rep;
	struct gp_error e;
	versor pose[SKEL_MAX_NODES], id = { 0, 0, 0, 1 };
	int fa, ll;

	(void)state;
	load_character(&chr);
	test_pose(&chr.skel, pose);
	/* an elbow on its shoulder: a zero-length upper arm */
	make_source(&src, &chr.skel, id, pose, (vec3){ 0.0f, 0.95f, 0.0f }, 3);
	fa = skel_find(&src.skel, "LeftForeArm");
	glm_vec3_zero(src.skel.offset[fa]);
	for (int f = 0; f < 3; f++)
		glm_vec3_zero(src.pos[(size_t)f * src.skel.n + fa]);
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "zero.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	assert_non_null(strstr(rep.warning, "zero.bvh: 1 zero-length bone (first 'LeftArm')"));
	assert_true(all_finite(&out));
	bvh_free(&out);
	bvh_free(&src);
	/* a left leg half as long again as the right */
	make_source(&src, &chr.skel, id, pose, (vec3){ 0.0f, 0.95f, 0.0f }, 1);
	ll = skel_find(&src.skel, "LeftLeg");
	glm_vec3_scale(src.skel.offset[ll], 1.5f, src.skel.offset[ll]);
	glm_vec3_copy(src.skel.offset[ll], src.pos[ll]);
	glm_vec3_scale(src.skel.offset[ll + 1], 1.5f, src.skel.offset[ll + 1]);
	glm_vec3_copy(src.skel.offset[ll + 1], src.pos[ll + 1]);
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "odd.bvh", &out, NULL, &rep, &e),
	    GP_OK);
	assert_non_null(strstr(rep.warning, "odd.bvh: mismatched sides"));
	assert_true(all_finite(&out));
	bvh_free(&out);
	/* every rotation of a frame not a number: refused, never NaN out */
	for (int i = 0; i < src.skel.n; i++)
		src.rot[i][3] = NAN;
	assert_int_equal(rt_retarget(&src, &chr.skel, NULL, "nan.bvh", &out, NULL, &rep, &e),
	    GP_EINVAL);
	assert_non_null(strstr(e.msg, "finite"));
	bvh_free(&src);
	bvh_free(&chr);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fixtures),
		cmocka_unit_test(test_rest_alignment),
		cmocka_unit_test(test_t_pose_drives_a_pose),
		cmocka_unit_test(test_spine_chains),
		cmocka_unit_test(test_cyclic_seamless),
		cmocka_unit_test(test_roles),
		cmocka_unit_test(test_map_file),
		cmocka_unit_test(test_map_hostile),
		cmocka_unit_test(test_refused),
		cmocka_unit_test(test_warned),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
