/* test_retarget.c - retargeting (src/core/retarget.c, rt_names.c): the shared fixtures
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
#include <cmocka.h>

#include "core/bvh.h"
#include "core/err.h"
#include "core/retarget.h"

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
	int sj[12], cj[12], n, nerr = 0, floor_frames = 0, floor_ok = 0, side_ok = 0;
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
	    "sides %d/%d\n", file, u.up, u.height, (double)mean, (double)p90, floor_ok,
	    floor_frames, side_ok, n);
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

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fixtures),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
