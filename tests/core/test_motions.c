/* SPDX-License-Identifier: MIT */
/* test_motions.c - the shipped character, key postures and clips (data/, docs/design.md §5):
 * every quality criterion is measured by forward kinematics on the files as loaded. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/format/bvh.h"
#include "core/base/num.h"
#include "core/model/skel.h"

#define FLOOR_TOL 0.01f       /* a foot may dip this far below y = 0 */
#define MAX_STEP_DEG 30.0f    /* per joint, between consecutive frames */
#define CONTACT_Y 0.03f       /* ToeBase this low counts as on the floor (flat: 0.02) */

/* A loaded file with world positions for every frame. */
struct clip {
	struct bvh b;
	int n;                       /* nodes */
	vec3 *w;                     /* w[f * n + i] */
};

static const char *clips[] = {
	"data/motions/step_right.bvh", "data/motions/step_left.bvh",
	"data/motions/step_back.bvh", "data/motions/walk.bvh", "data/motions/jump.bvh",
	"data/motions/duck.bvh", "data/motions/punch_right.bvh", "data/motions/punch_left.bvh",
	"data/motions/kick_right.bvh", "data/motions/kick_left.bvh",
};
#define NCLIPS ((int)(sizeof(clips) / sizeof(clips[0])))
static const char *postures[] = {
	"data/postures/neutral.bvh", "data/postures/bend_front.bvh",
	"data/postures/bend_back.bvh", "data/postures/tilt_right.bvh",
	"data/postures/tilt_left.bvh",
};
#define NALL (NCLIPS + (int)(sizeof(postures) / sizeof(postures[0])))

static void
clip_load(struct clip *c, const char *path)
{
	struct gp_error err;
	versor *wrot;
	int rc = bvh_load(path, NULL, &c->b, &err);

	if (rc != GP_OK) {
		char msg[512];

		gp_error_format(&err, msg, sizeof(msg));
		fail_msg("%s: %s", path, msg);
	}
	c->n = c->b.skel.n;
	assert_true(c->b.nframes >= 1);
	c->w = calloc((size_t)c->n * (size_t)c->b.nframes, sizeof(*c->w));
	wrot = calloc((size_t)c->n, sizeof(*wrot));
	assert_non_null(c->w);
	assert_non_null(wrot);
	for (int f = 0; f < c->b.nframes; f++)
		skel_fk(&c->b.skel, 0, c->b.rot + (size_t)f * c->n, c->b.pos + (size_t)f * c->n,
		    wrot, c->w + (size_t)f * c->n);
	free(wrot);
}

static void
clip_free(struct clip *c)
{
	free(c->w);
	bvh_free(&c->b);
}

/* Node index by name, End Sites included ("RightToeBase_End"). */
static int
node(const struct clip *c, const char *name)
{
	for (int i = 0; i < c->n; i++)
		if (strcmp(c->b.skel.name[i], name) == 0)
			return i;
	fail_msg("no node %s", name);
	return -1;
}

static float *
at(const struct clip *c, int f, int i)
{
	return c->w[(size_t)f * c->n + i];
}

static float
dist_xz(const float *a, const float *b)
{
	return hypotf(a[0] - b[0], a[2] - b[2]);
}

/* Lowest of a foot's ankle, ball and toe tip. */
static float
foot_low(const struct clip *c, int f, const char *side)
{
	char name[64];
	float lo = 1e9f;
	const char *parts[3] = { "Foot", "ToeBase", "ToeBase_End" };

	for (int k = 0; k < 3; k++) {
		snprintf(name, sizeof(name), "%s%s", side, parts[k]);
		lo = fminf(lo, at(c, f, node(c, name))[1]);
	}
	return lo;
}

/* Largest displacement of a foot's joints from frame 0 over the clip. */
static float
foot_moved(const struct clip *c, const char *side)
{
	char name[64];
	float worst = 0.0f;
	const char *parts[3] = { "Foot", "ToeBase", "ToeBase_End" };

	for (int k = 0; k < 3; k++) {
		snprintf(name, sizeof(name), "%s%s", side, parts[k]);
		int i = node(c, name);

		for (int f = 1; f < c->b.nframes; f++)
			worst = fmaxf(worst, glm_vec3_distance(at(c, f, i), at(c, 0, i)));
	}
	return worst;
}

static float
quat_angle_deg(const float *a, const float *b)
{
	float d = fabsf(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);

	return 2.0f * acosf(fminf(d, 1.0f)) * 180.0f / (float)GLM_PI;
}

/* Largest joint rotation change between frames f and g. */
static float
pose_step(const struct clip *c, int f, int g)
{
	float worst = 0.0f;

	for (int i = 0; i < c->n; i++)
		worst = fmaxf(worst, quat_angle_deg(c->b.rot[(size_t)f * c->n + i],
		    c->b.rot[(size_t)g * c->n + i]));
	return worst;
}

/* --- the files as any viewer reads them -------------------------------------------------- */

/* An independent reading of our own well-formed files: standard BVH, right-handed, Y-up,
 * rotations in listed order (R = R1 R2 R3, column vectors), no mirroring.  It checks what
 * a viewer shows, whatever our loader and writer agree on between themselves. */
#define RAW_MAX 80

struct raw {
	int n, nframes, nchan;
	int parent[RAW_MAX];
	char name[RAW_MAX][64];
	double off[RAW_MAX][3];
	int nc[RAW_MAX];
	char ch[RAW_MAX][6][2];      /* axis 'X'/'Y'/'Z', then 'p'osition or 'r'otation */
	double *v;                   /* nframes * nchan */
};

static char *
raw_text(const char *path)
{
	FILE *f = fopen(path, "rb");
	long len;
	char *t;

	assert_non_null(f);
	assert_int_equal(fseek(f, 0, SEEK_END), 0);
	len = ftell(f);
	rewind(f);
	t = malloc((size_t)len + 1);
	assert_non_null(t);
	assert_int_equal(fread(t, 1, (size_t)len, f), (size_t)len);
	t[len] = '\0';
	fclose(f);
	return t;
}

static double
raw_num(char **save)
{
	double v;

	assert_int_equal(num_parse_str(strtok_r(NULL, " \t\r\n", save), &v), NUM_OK);
	return v;
}

static void
raw_load(struct raw *r, const char *path)
{
	char *text = raw_text(path), *save, *tok;
	int stack[RAW_MAX], depth = 0, k = 0;

	memset(r, 0, sizeof(*r));
	for (tok = strtok_r(text, " \t\r\n", &save); tok && strcmp(tok, "MOTION") != 0;
	    tok = strtok_r(NULL, " \t\r\n", &save)) {
		int cur = depth > 0 ? stack[depth - 1] : -1;

		if (strcmp(tok, "ROOT") == 0 || strcmp(tok, "JOINT") == 0 || strcmp(tok, "End") == 0) {
			assert_true(r->n < RAW_MAX);
			r->parent[r->n] = cur;
			tok = strtok_r(NULL, " \t\r\n", &save);
			snprintf(r->name[r->n], 64, "%s", strcmp(tok, "Site") ? tok : "_End");
			r->n++;
		} else if (strcmp(tok, "{") == 0) {
			stack[depth++] = r->n - 1;
		} else if (strcmp(tok, "}") == 0) {
			depth--;
		} else if (strcmp(tok, "OFFSET") == 0) {
			for (int a = 0; a < 3; a++)
				r->off[cur][a] = raw_num(&save);
		} else if (strcmp(tok, "CHANNELS") == 0) {
			r->nc[cur] = (int)raw_num(&save);
			for (int c = 0; c < r->nc[cur]; c++) {
				tok = strtok_r(NULL, " \t\r\n", &save);
				r->ch[cur][c][0] = tok[0];
				r->ch[cur][c][1] = strstr(tok, "position") ? 'p' : 'r';
			}
			r->nchan += r->nc[cur];
		}
	}
	assert_non_null(tok);
	strtok_r(NULL, " \t\r\n", &save);   /* Frames: */
	r->nframes = (int)raw_num(&save);
	strtok_r(NULL, " \t\r\n", &save);   /* Frame */
	strtok_r(NULL, " \t\r\n", &save);   /* Time: */
	raw_num(&save);
	r->v = malloc(sizeof(double) * (size_t)r->nframes * (size_t)r->nchan);
	assert_non_null(r->v);
	for (k = 0; k < r->nframes * r->nchan; k++)
		r->v[k] = raw_num(&save);
	free(text);
}

static void
mat_mul(double a[3][3], double b[3][3], double out[3][3])
{
	double t[3][3];

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			t[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
	memcpy(out, t, sizeof(t));
}

/* Rotation by deg degrees about axis ('X', 'Y' or 'Z'), right-handed. */
static void
mat_axis(char axis, double deg, double m[3][3])
{
	double c = cos(deg * GLM_PI / 180.0), s = sin(deg * GLM_PI / 180.0);
	int a = axis - 'X', b = (a + 1) % 3, d = (a + 2) % 3;

	memset(m, 0, 9 * sizeof(double));
	m[a][a] = 1.0;
	m[b][b] = c;
	m[b][d] = -s;
	m[d][b] = s;
	m[d][d] = c;
}

static void
raw_fk(const struct raw *r, int f, double (*wpos)[3])
{
	double wrot[RAW_MAX][3][3];
	const double *v = r->v + (size_t)f * r->nchan;

	for (int i = 0; i < r->n; i++) {
		double rot[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, m[3][3], t[3];
		int p = r->parent[i];

		memcpy(t, r->off[i], sizeof(t));
		for (int c = 0; c < r->nc[i]; c++, v++) {
			if (r->ch[i][c][1] == 'p') {
				t[r->ch[i][c][0] - 'X'] = *v;
			} else {
				mat_axis(r->ch[i][c][0], *v, m);
				mat_mul(rot, m, rot);
			}
		}
		if (p < 0) {
			memcpy(wrot[i], rot, sizeof(rot));
			memcpy(wpos[i], t, sizeof(t));
			continue;
		}
		mat_mul(wrot[p], rot, wrot[i]);
		for (int a = 0; a < 3; a++)
			wpos[i][a] = wpos[p][a] + wrot[p][a][0] * t[0] + wrot[p][a][1] * t[1] +
			    wrot[p][a][2] * t[2];
	}
}

static int
raw_node(const struct raw *r, const char *name)
{
	for (int i = 0; i < r->n; i++)
		if (strcmp(r->name[i], name) == 0)
			return i;
	fail_msg("no joint %s", name);
	return -1;
}

/* How far a joint moves along BVH axis a from the first frame to the last, and where it is
 * relative to Hips in the first frame. */
static double
raw_moved(const char *path, const char *joint, int a)
{
	struct raw r;
	double w0[RAW_MAX][3], w1[RAW_MAX][3];
	int j;

	raw_load(&r, path);
	j = raw_node(&r, joint);
	raw_fk(&r, 0, w0);
	raw_fk(&r, r.nframes - 1, w1);
	free(r.v);
	return w1[j][a] - w0[j][a];
}

static double
raw_from_hips(const char *path, const char *joint, int a)
{
	struct raw r;
	double w[RAW_MAX][3];
	int j;

	raw_load(&r, path);
	j = raw_node(&r, joint);
	raw_fk(&r, 0, w);
	free(r.v);
	return w[j][a] - w[raw_node(&r, "Hips")][a];
}

/* The character's right is BVH -x, forward is +z, up is +y: a viewer shows the right foot
 * stepping right in step_right, the walk going forward, the tilts to their sides. */
static void
test_viewer_frame(void **state)
{
	(void)state;
	assert_true(raw_from_hips("data/character.bvh", "RightArm", 0) < -0.1);
	assert_true(raw_from_hips("data/character.bvh", "Head", 1) > 0.4);
	assert_true(raw_from_hips("data/character.bvh", "RightToeBase", 2) > 0.05);
	assert_true(raw_moved("data/motions/step_right.bvh", "RightFoot", 0) < -0.25);
	assert_true(raw_moved("data/motions/step_right.bvh", "LeftFoot", 0) < -0.25);
	assert_true(raw_moved("data/motions/step_left.bvh", "LeftFoot", 0) > 0.25);
	assert_true(raw_moved("data/motions/step_back.bvh", "RightFoot", 2) < -0.25);
	assert_true(raw_moved("data/motions/walk.bvh", "Hips", 2) > 0.9);
	assert_true(raw_moved("data/motions/jump.bvh", "Hips", 1) > -0.02);
	assert_true(raw_from_hips("data/postures/tilt_right.bvh", "Head", 0) < -0.2);
	assert_true(raw_from_hips("data/postures/tilt_left.bvh", "Head", 0) > 0.2);
	assert_true(raw_from_hips("data/postures/bend_front.bvh", "Head", 2) > 0.25);
	assert_true(raw_from_hips("data/postures/bend_back.bvh", "Head", 2) < -0.15);
}

/* Our loader agrees with the standard reading up to its documented x mirror, every frame
 * of every file. */
static void
test_loader_matches_viewer(void **state)
{
	const char *all[NALL];
	double (*w)[3] = malloc(sizeof(double[RAW_MAX][3]));

	(void)state;
	assert_non_null(w);
	memcpy(all, clips, sizeof(clips));
	memcpy(all + NCLIPS, postures, sizeof(postures));
	for (int k = 0; k < NALL; k++) {
		struct raw r;
		struct clip c;

		raw_load(&r, all[k]);
		clip_load(&c, all[k]);
		assert_int_equal(r.n, c.n);
		assert_int_equal(r.nframes, c.b.nframes);
		for (int f = 0; f < r.nframes; f++) {
			raw_fk(&r, f, w);
			for (int i = 0; i < r.n; i++) {
				float *q = at(&c, f, i);

				if (fabs(-w[i][0] - q[0]) > 1e-4 || fabs(w[i][1] - q[1]) > 1e-4 ||
				    fabs(w[i][2] - q[2]) > 1e-4)
					fail_msg("%s frame %d node %d differs", all[k], f, i);
			}
		}
		free(r.v);
		clip_free(&c);
	}
	free(w);
}

/* --- the character -------------------------------------------------------------------- */

static void
test_character(void **state)
{
	static const char *body[] = { "Hips", "Spine", "Neck", "Head", "LeftShoulder",
		"LeftArm", "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm",
		"RightHand", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg",
		"RightLeg", "RightFoot", "RightToeBase" };
	static const char *fingers[] = { "Thumb", "Index", "Middle", "Ring", "Pinky" };
	struct clip c;
	char name[64];
	float lo = 1e9f, hi = -1e9f;

	(void)state;
	clip_load(&c, "data/character.bvh");
	assert_int_equal(skel_joint_count(&c.b.skel), 50);
	for (size_t k = 0; k < sizeof(body) / sizeof(body[0]); k++)
		assert_true(skel_find(&c.b.skel, body[k]) >= 0);
	for (int s = 0; s < 2; s++)
		for (int f = 0; f < 5; f++)
			for (int j = 1; j <= 3; j++) {
				snprintf(name, sizeof(name), "%sHand%s%d", s ? "Right" : "Left",
				    fingers[f], j);
				assert_true(skel_find(&c.b.skel, name) >= 0);
			}
	for (int i = 0; i < c.n; i++) {
		lo = fminf(lo, at(&c, 0, i)[1]);
		hi = fmaxf(hi, at(&c, 0, i)[1]);
	}
	/* standing on the floor, about 1.70 m, adult proportions */
	assert_true(fabsf(lo) < FLOOR_TOL);
	assert_true(hi - lo > 1.65f && hi - lo < 1.75f);
	assert_true(fabsf(bvh_rest_height(&c.b) - (hi - lo)) < 0.01f);
	assert_true(at(&c, 0, node(&c, "Hips"))[1] > 0.90f && at(&c, 0, node(&c, "Hips"))[1] < 1.0f);
	float shoulders = glm_vec3_distance(at(&c, 0, node(&c, "LeftArm")),
	    at(&c, 0, node(&c, "RightArm")));
	assert_true(shoulders > 0.34f && shoulders < 0.42f);
	float arm = glm_vec3_distance(at(&c, 0, node(&c, "RightArm")),
	    at(&c, 0, node(&c, "RightHand")));
	assert_true(arm > 0.5f && arm < 0.65f);
	float leg = at(&c, 0, node(&c, "RightUpLeg"))[1];
	assert_true(leg > 0.83f && leg < 0.93f);
	/* control frame after the loader's mirror: the right side is +x, the toes point +z */
	assert_true(at(&c, 0, node(&c, "RightArm"))[0] > 0.1f);
	assert_true(at(&c, 0, node(&c, "RightUpLeg"))[0] > 0.05f);
	assert_true(at(&c, 0, node(&c, "RightToeBase"))[2] > at(&c, 0, node(&c, "RightFoot"))[2]);
	/* an A-pose: hands below and outside the shoulders */
	assert_true(at(&c, 0, node(&c, "RightHand"))[1] < at(&c, 0, node(&c, "RightArm"))[1] - 0.4f);
	assert_true(at(&c, 0, node(&c, "RightHand"))[0] > at(&c, 0, node(&c, "RightArm"))[0]);
	clip_free(&c);
}

/* Same joints, order, offsets and channels in every file; ZXY rotations; 60 fps. */
static void
test_same_skeleton(void **state)
{
	struct clip ref, c;
	const char *all[NALL];

	(void)state;
	memcpy(all, clips, sizeof(clips));
	memcpy(all + NCLIPS, postures, sizeof(postures));
	clip_load(&ref, "data/character.bvh");
	for (int k = 0; k < NALL; k++) {
		clip_load(&c, all[k]);
		assert_int_equal(c.n, ref.n);
		assert_int_equal(c.b.nchannels, 6 + 3 * 49);
		assert_true(fabs(c.b.frame_time - 1.0 / 60.0) < 1e-6);
		assert_true(fabs(c.b.scale - 1.0) < 1e-9);
		for (int i = 0; i < c.n; i++) {
			assert_string_equal(c.b.skel.name[i], ref.b.skel.name[i]);
			assert_int_equal(c.b.skel.parent[i], ref.b.skel.parent[i]);
			assert_true(glm_vec3_distance(c.b.skel.offset[i], ref.b.skel.offset[i]) < 1e-6f);
			assert_int_equal(c.b.nchan[i], ref.b.nchan[i]);
			assert_memory_equal(c.b.chan[i], ref.b.chan[i], (size_t)c.b.nchan[i]);
		}
		clip_free(&c);
	}
	assert_int_equal(ref.b.nchan[0], 6);
	assert_int_equal(ref.b.nrotation_orders, 1);
	assert_string_equal(ref.b.rotation_orders[0], "ZXY");
	clip_free(&ref);
}

/* Every clip and posture: feet never below the floor, no joint turns more than 30 degrees
 * between frames (for the cyclic walk, from the last frame to the first as well). */
static void
test_floor_and_smoothness(void **state)
{
	const char *all[NALL];
	struct clip c;

	(void)state;
	memcpy(all, clips, sizeof(clips));
	memcpy(all + NCLIPS, postures, sizeof(postures));
	for (int k = 0; k < NALL; k++) {
		clip_load(&c, all[k]);
		for (int f = 0; f < c.b.nframes; f++) {
			if (foot_low(&c, f, "Left") < -FLOOR_TOL || foot_low(&c, f, "Right") < -FLOOR_TOL)
				fail_msg("%s frame %d: a foot is below the floor", all[k], f);
			if (f > 0 && pose_step(&c, f - 1, f) > MAX_STEP_DEG)
				fail_msg("%s frame %d: a joint turns %.1f degrees", all[k], f,
				    pose_step(&c, f - 1, f));
		}
		if (strstr(all[k], "walk") != NULL)
			assert_true(pose_step(&c, c.b.nframes - 1, 0) <= MAX_STEP_DEG);
		clip_free(&c);
	}
}

/* --- walk ---------------------------------------------------------------------------------- */

/* The walk unrolled over cycles the way clip.c loops it: a cycle is the clip's frames but
 * the last, which is the first moved on by one cycle's root advance; frame f >= N (N =
 * frames - 1) is frame f mod N moved by f / N advances. */
struct walk {
	struct clip c;
	int nf;                      /* frames in a cycle: the clip's, less the closing one */
	vec3 adv;                    /* root advance per cycle: last frame's minus first's */
};

static void
walk_unrolled(const struct walk *w, int f, int i, vec3 out)
{
	int n = w->nf;

	glm_vec3_copy(at(&w->c, f % n, i), out);
	glm_vec3_muladds((float *)w->adv, (float)(f / n), out);
}

/* Stances of a foot: runs of frames with its ball on the floor, in the unrolled walk;
 * returns how many start inside the first cycle, their start frames, the ball slide
 * within each, and the ball's mean place per stance. */
static int
walk_stances(const struct walk *w, const char *side, int *start, float *slide, vec3 *mean)
{
	char name[64];
	int ball, count = 0, n = w->nf;

	snprintf(name, sizeof(name), "%sToeBase", side);
	ball = node(&w->c, name);
	for (int f = 1; f < 2 * n && count < 4; f++) {
		vec3 p, q, first;
		int g, len = 0;

		walk_unrolled(w, f - 1, ball, p);
		walk_unrolled(w, f, ball, q);
		if (!(q[1] < CONTACT_Y && p[1] >= CONTACT_Y))
			continue;
		glm_vec3_copy(q, first);
		start[count] = f;
		slide[count] = 0.0f;
		glm_vec3_zero(mean[count]);
		for (g = f; g < 3 * n; g++) {
			walk_unrolled(w, g, ball, q);
			if (q[1] >= CONTACT_Y)
				break;
			slide[count] = fmaxf(slide[count], dist_xz(q, first));
			glm_vec3_add(mean[count], q, mean[count]);
			len++;
		}
		glm_vec3_scale(mean[count], 1.0f / (float)len, mean[count]);
		count++;
	}
	return count;
}

/* Correlation of two signals over the cycle. */
static float
correlation(const float *a, const float *b, int n)
{
	float ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;

	for (int i = 0; i < n; i++) {
		ma += a[i] / (float)n;
		mb += b[i] / (float)n;
	}
	for (int i = 0; i < n; i++) {
		sab += (a[i] - ma) * (b[i] - mb);
		saa += (a[i] - ma) * (a[i] - ma);
		sbb += (b[i] - mb) * (b[i] - mb);
	}
	return sab / sqrtf(saa * sbb + 1e-12f);
}

static void
walk_load(struct walk *w)
{
	int root, n;

	clip_load(&w->c, "data/motions/walk.bvh");
	n = w->nf = w->c.b.nframes - 1;
	assert_true(n >= 20);
	root = node(&w->c, "Hips");
	glm_vec3_sub(at(&w->c, n, root), at(&w->c, 0, root), w->adv);
}

static void
test_walk_speed_and_loop(void **state)
{
	struct walk w;
	float speed, jump, typical = 0.0f;
	int n;

	(void)state;
	walk_load(&w);
	n = w.nf;
	speed = hypotf(w.adv[0], w.adv[2]) / (float)(n * w.c.b.frame_time);
	assert_true(speed >= 1.0f && speed <= 1.4f);
	assert_true(w.adv[2] > 0.9f * hypotf(w.adv[0], w.adv[2])); /* forward, +z */
	assert_true(fabsf(w.adv[1]) < 0.005f);
	/* seamless: the closing frame is the first's pose (the loop steps from the frame
	 * before it to frame 1 as from any frame to the next) ... */
	for (int f = 1; f <= n; f++)
		typical += pose_step(&w.c, f - 1, f) / (float)n;
	jump = pose_step(&w.c, n, 0);
	assert_true(jump < 0.05f * typical);
	/* ... moved on by the advance: every joint lands where frame 0's moved one is, and
	 * the step over the wrap is a step like the others */
	for (int i = 0; i < w.c.n; i++) {
		vec3 a, b;
		float worst = 0.0f;

		for (int f = 1; f <= n; f++)
			worst = fmaxf(worst, glm_vec3_distance(at(&w.c, f - 1, i), at(&w.c, f, i)));
		walk_unrolled(&w, n, i, a);
		assert_true(glm_vec3_distance(a, at(&w.c, n, i)) < 1e-3f);
		walk_unrolled(&w, n + 1, i, b);
		assert_true(glm_vec3_distance(a, b) <= 1.2f * worst + 1e-4f);
	}
	clip_free(&w.c);
}

static void
test_walk_gait(void **state)
{
	struct walk w;
	int sl[4], sr[4], nl, nr, n;
	float slide_l[4], slide_r[4], stride = 0.0f, phase;
	vec3 ml[4], mr[4];

	(void)state;
	walk_load(&w);
	n = w.nf;
	nl = walk_stances(&w, "Left", sl, slide_l, ml);
	nr = walk_stances(&w, "Right", sr, slide_r, mr);
	/* one stance per foot per cycle, half a cycle apart: the legs alternate */
	assert_true(nl >= 2 && nr >= 2);
	assert_int_equal(sl[1] - sl[0], n);
	assert_int_equal(sr[1] - sr[0], n);
	phase = (float)(((sl[0] - sr[0]) % n + n) % n) / (float)n;
	assert_true(phase > 0.4f && phase < 0.6f);
	for (int k = 0; k < 2; k++) {
		assert_true(slide_l[k] < 0.02f);
		assert_true(slide_r[k] < 0.02f);
	}
	/* the root advances by one stride: where a foot is planted moves by the root advance */
	stride = dist_xz(ml[1], ml[0]);
	assert_true(fabsf(stride - hypotf(w.adv[0], w.adv[2])) < 0.02f);
	stride = dist_xz(mr[1], mr[0]);
	assert_true(fabsf(stride - hypotf(w.adv[0], w.adv[2])) < 0.02f);
	clip_free(&w.c);
}

/* Arms counter-swing: a hand goes forward with the opposite foot. */
static void
test_walk_arms(void **state)
{
	struct walk w;
	float hand[2][120], foot[2][120];
	int root, n;

	(void)state;
	walk_load(&w);
	n = w.nf;
	assert_true(n <= 120);
	root = node(&w.c, "Hips");
	for (int s = 0; s < 2; s++) {
		int h = node(&w.c, s ? "RightHand" : "LeftHand");
		int f = node(&w.c, s ? "RightFoot" : "LeftFoot");

		for (int i = 0; i < n; i++) {
			hand[s][i] = at(&w.c, i, h)[2] - at(&w.c, i, root)[2];
			foot[s][i] = at(&w.c, i, f)[2] - at(&w.c, i, root)[2];
		}
	}
	for (int s = 0; s < 2; s++) {
		assert_true(correlation(hand[s], foot[1 - s], n) > 0.6f);
		assert_true(correlation(hand[s], foot[s], n) < -0.6f);
	}
	assert_true(correlation(foot[0], foot[1], n) < -0.6f);
	clip_free(&w.c);
}

/* --- jump and duck ------------------------------------------------------------------------- */

static void
test_jump(void **state)
{
	struct clip c;
	int root, apex = 0, down[2] = { -1, -1 }, last;
	float y0, low_after = 1e9f;

	(void)state;
	clip_load(&c, "data/motions/jump.bvh");
	root = node(&c, "Hips");
	last = c.b.nframes - 1;
	y0 = at(&c, 0, root)[1];
	for (int f = 0; f < c.b.nframes; f++)
		if (at(&c, f, root)[1] > at(&c, apex, root)[1])
			apex = f;
	/* both feet at least 10 cm off the floor at the apex */
	assert_true(foot_low(&c, apex, "Left") >= 0.10f);
	assert_true(foot_low(&c, apex, "Right") >= 0.10f);
	/* both land together (within 2 frames), the knees give, and it ends standing */
	for (int f = apex; f <= last; f++) {
		for (int s = 0; s < 2; s++)
			if (down[s] < 0 && foot_low(&c, f, s ? "Right" : "Left") < FLOOR_TOL)
				down[s] = f;
		low_after = fminf(low_after, at(&c, f, root)[1]);
	}
	assert_true(down[0] >= 0 && down[1] >= 0);
	assert_true(abs(down[0] - down[1]) <= 2);
	assert_true(low_after < y0 - 0.10f);
	assert_true(fabsf(at(&c, last, root)[1] - y0) < 0.02f);
	assert_true(foot_low(&c, last, "Left") < FLOOR_TOL && foot_low(&c, last, "Right") < FLOOR_TOL);
	for (int s = 0; s < 2; s++) {
		int toe = node(&c, s ? "RightToeBase" : "LeftToeBase");

		assert_true(glm_vec3_distance(at(&c, last, toe), at(&c, 0, toe)) < 0.03f);
	}
	clip_free(&c);
}

static void
test_duck(void **state)
{
	struct clip c;
	int root, last;
	float y0, lo = 1e9f;

	(void)state;
	clip_load(&c, "data/motions/duck.bvh");
	root = node(&c, "Hips");
	last = c.b.nframes - 1;
	y0 = at(&c, 0, root)[1];
	for (int f = 0; f < c.b.nframes; f++)
		lo = fminf(lo, at(&c, f, root)[1]);
	assert_true(y0 - lo >= 0.30f);
	assert_true(glm_vec3_distance(at(&c, last, root), at(&c, 0, root)) < 0.02f);
	assert_true(foot_moved(&c, "Left") < 0.01f);
	assert_true(foot_moved(&c, "Right") < 0.01f);
	clip_free(&c);
}

/* --- steps ---------------------------------------------------------------------------------- */

static void
check_step(const char *path, const char *mover, const char *planted, float dx, float dz)
{
	struct clip c;
	int root, last, ankle, fl, fr;
	float t, d, side, moved;
	float *p0, *p1;

	clip_load(&c, path);
	root = node(&c, "Hips");
	last = c.b.nframes - 1;
	t = (float)(c.b.nframes * c.b.frame_time);
	assert_true(t >= 0.5f && t <= 1.5f);
	/* the character moves 0.25-0.6 m in the named direction, not sideways to it */
	p0 = at(&c, 0, root);
	p1 = at(&c, last, root);
	d = (p1[0] - p0[0]) * dx + (p1[2] - p0[2]) * dz;
	side = fabsf((p1[0] - p0[0]) * dz - (p1[2] - p0[2]) * dx);
	assert_true(d >= 0.25f && d <= 0.6f);
	assert_true(side < 0.05f);
	/* the leading foot steps first while the other stays planted; then the trailing
	 * foot follows by the same step, so the clip ends in the stance it began with */
	{
		char name[64];
		int half = (int)(0.55 / c.b.frame_time), tr;
		float lead, trail;

		snprintf(name, sizeof(name), "%sFoot", mover);
		ankle = node(&c, name);
		snprintf(name, sizeof(name), "%sFoot", planted);
		tr = node(&c, name);
		lead = (at(&c, half, ankle)[0] - at(&c, 0, ankle)[0]) * dx +
		    (at(&c, half, ankle)[2] - at(&c, 0, ankle)[2]) * dz;
		trail = glm_vec3_distance(at(&c, half, tr), at(&c, 0, tr));
		assert_true(lead >= 0.25f && lead <= 0.6f);
		assert_true(trail < 0.01f);
		moved = (at(&c, last, ankle)[0] - at(&c, 0, ankle)[0]) * dx +
		    (at(&c, last, ankle)[2] - at(&c, 0, ankle)[2]) * dz;
		assert_true(moved >= 0.25f && moved <= 0.6f);
		moved = (at(&c, last, tr)[0] - at(&c, 0, tr)[0]) * dx +
		    (at(&c, last, tr)[2] - at(&c, 0, tr)[2]) * dz;
		assert_true(moved >= 0.25f && moved <= 0.6f);
		assert_true(fabsf(glm_vec3_distance(at(&c, last, ankle), at(&c, last, tr)) -
		    glm_vec3_distance(at(&c, 0, ankle), at(&c, 0, tr))) < 0.02f);
	}
	/* ends balanced and standing: both feet down, the pelvis over the span between them
	 * with margin, upright, and at rest */
	assert_true(foot_low(&c, last, "Left") < FLOOR_TOL && foot_low(&c, last, "Right") < FLOOR_TOL);
	fl = node(&c, "LeftFoot");
	fr = node(&c, "RightFoot");
	{
		/* side by side, hip width apart, with the pelvis between them */
		float a = at(&c, last, fl)[0], b = at(&c, last, fr)[0];
		float zm = 0.5f * (at(&c, last, fl)[2] + at(&c, last, fr)[2]);

		assert_true(p1[0] > fminf(a, b) + 0.05f && p1[0] < fmaxf(a, b) - 0.05f);
		assert_true(fabsf(p1[2] - zm) < 0.05f);
	}
	assert_true(p1[1] > 0.8f);
	assert_true(fabsf(at(&c, last, node(&c, "Head"))[0] - p1[0]) < 0.08f);
	assert_true(fabsf(at(&c, last, node(&c, "Head"))[2] - p1[2]) < 0.08f);
	assert_true(glm_vec3_distance(at(&c, last, root), at(&c, last - 1, root)) < 0.001f);
	assert_true(pose_step(&c, last - 1, last) < 0.5f);
	clip_free(&c);
}

static void
test_steps(void **state)
{
	(void)state;
	check_step("data/motions/step_right.bvh", "Right", "Left", 1.0f, 0.0f);
	check_step("data/motions/step_left.bvh", "Left", "Right", -1.0f, 0.0f);
	check_step("data/motions/step_back.bvh", "Right", "Left", 0.0f, -1.0f);
}

/* --- punches and kicks (the gesture rows, glovepup.conf(5)) ---------------------------------- */

/* A clip done in place ends standing where it began, at rest. */
static void
ends_where_it_began(const struct clip *c)
{
	int root = node(c, "Hips"), last = c->b.nframes - 1;

	assert_true(glm_vec3_distance(at(c, last, root), at(c, 0, root)) < 0.02f);
	assert_true(pose_step(c, last - 1, last) < 0.5f);
}

/* The fist drives at least 0.45 m ahead of its shoulder, level with it and fast, while the
 * other fist stays back in the guard; both feet stay planted (the duck's 1 cm), and the
 * clip ends standing where it began. */
static void
check_punch(const char *path, const char *side, const char *other)
{
	struct clip c;
	char name[64];
	int fist, sh, guard, best = 0;
	float ahead = -1e9f, speed = 0.0f;

	clip_load(&c, path);
	snprintf(name, sizeof(name), "%sHand", side);
	fist = node(&c, name);
	snprintf(name, sizeof(name), "%sArm", side);
	sh = node(&c, name);
	snprintf(name, sizeof(name), "%sHand", other);
	guard = node(&c, name);
	for (int f = 0; f < c.b.nframes; f++) {
		float d = at(&c, f, fist)[2] - at(&c, f, sh)[2];

		if (d > ahead)
			ahead = d, best = f;
		if (f > 0)
			speed = fmaxf(speed, glm_vec3_distance(at(&c, f, fist), at(&c, f - 1, fist)) /
			    (float)c.b.frame_time);
	}
	assert_true(ahead >= 0.45f);
	assert_true(fabsf(at(&c, best, fist)[1] - at(&c, best, sh)[1]) < 0.15f);
	assert_true(fabsf(at(&c, best, fist)[0]) < 0.15f);  /* aimed at the midline */
	assert_true(speed >= 3.0f);
	assert_true(at(&c, best, guard)[2] < at(&c, best, fist)[2] - 0.3f);
	assert_true(at(&c, best, guard)[1] > at(&c, best, node(&c, "Spine"))[1] + 0.15f);
	assert_true(foot_moved(&c, "Left") < 0.01f);
	assert_true(foot_moved(&c, "Right") < 0.01f);
	ends_where_it_began(&c);
	clip_free(&c);
}

static void
test_punch(void **state)
{
	(void)state;
	check_punch("data/motions/punch_right.bvh", "Right", "Left");
	check_punch("data/motions/punch_left.bvh", "Left", "Right");
}

/* The kicking foot's ball reaches at least the height of its hip joint, well ahead of it,
 * with the knee bending the natural way (above the hip-ankle line); the support foot
 * stays planted (1 cm) with the pelvis over it; the kicking foot comes back to where it
 * started and the clip ends standing. */
static void
check_kick(const char *path, const char *side, const char *support)
{
	struct clip c;
	char name[64];
	int ball, ankle, knee, hip, sup, root, last, best = 0;
	float high = -1e9f;

	clip_load(&c, path);
	snprintf(name, sizeof(name), "%sToeBase", side);
	ball = node(&c, name);
	snprintf(name, sizeof(name), "%sFoot", side);
	ankle = node(&c, name);
	snprintf(name, sizeof(name), "%sLeg", side);
	knee = node(&c, name);
	snprintf(name, sizeof(name), "%sUpLeg", side);
	hip = node(&c, name);
	snprintf(name, sizeof(name), "%sFoot", support);
	sup = node(&c, name);
	root = node(&c, "Hips");
	last = c.b.nframes - 1;
	for (int f = 0; f < c.b.nframes; f++) {
		float h = at(&c, f, ball)[1] - at(&c, f, hip)[1];

		if (h > high)
			high = h, best = f;
	}
	assert_true(high >= 0.0f);
	assert_true(at(&c, best, ball)[2] - at(&c, best, hip)[2] >= 0.5f);
	assert_true(at(&c, best, knee)[1] > 0.5f * (at(&c, best, hip)[1] + at(&c, best, ankle)[1]));
	assert_true(fabsf(at(&c, best, root)[0] - at(&c, best, sup)[0]) < 0.04f);
	assert_true(foot_moved(&c, support) < 0.01f);
	assert_true(glm_vec3_distance(at(&c, last, ankle), at(&c, 0, ankle)) < 0.01f);
	assert_true(foot_low(&c, last, side) < FLOOR_TOL);
	ends_where_it_began(&c);
	clip_free(&c);
}

static void
test_kick(void **state)
{
	(void)state;
	check_kick("data/motions/kick_right.bvh", "Right", "Left");
	check_kick("data/motions/kick_left.bvh", "Left", "Right");
}

/* --- key postures --------------------------------------------------------------------------- */

/* Head relative to the pelvis in a single-frame posture whose feet are where the rest pose
 * has them. */
static void
posture_head(const char *path, const struct clip *rest, vec3 rel)
{
	struct clip c;
	static const char *feet[] = { "LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase" };

	clip_load(&c, path);
	assert_int_equal(c.b.nframes, 1);
	for (int k = 0; k < 4; k++)
		assert_true(glm_vec3_distance(at(&c, 0, node(&c, feet[k])),
		    at(rest, 0, node(rest, feet[k]))) < 0.01f);
	glm_vec3_sub(at(&c, 0, node(&c, "Head")), at(&c, 0, node(&c, "Hips")), rel);
	clip_free(&c);
}

static void
test_postures(void **state)
{
	struct clip rest;
	vec3 h;

	(void)state;
	clip_load(&rest, "data/character.bvh");
	posture_head("data/postures/neutral.bvh", &rest, h);
	assert_true(fabsf(h[0]) < 0.05f && fabsf(h[2]) < 0.05f);
	posture_head("data/postures/bend_front.bvh", &rest, h);
	assert_true(h[2] >= 0.25f);
	posture_head("data/postures/bend_back.bvh", &rest, h);
	assert_true(h[2] <= -0.15f);
	posture_head("data/postures/tilt_right.bvh", &rest, h);
	assert_true(h[0] >= 0.20f);
	posture_head("data/postures/tilt_left.bvh", &rest, h);
	assert_true(h[0] <= -0.20f);
	clip_free(&rest);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_character),
		cmocka_unit_test(test_same_skeleton),
		cmocka_unit_test(test_floor_and_smoothness),
		cmocka_unit_test(test_walk_speed_and_loop),
		cmocka_unit_test(test_walk_gait),
		cmocka_unit_test(test_walk_arms),
		cmocka_unit_test(test_jump),
		cmocka_unit_test(test_duck),
		cmocka_unit_test(test_steps),
		cmocka_unit_test(test_punch),
		cmocka_unit_test(test_kick),
		cmocka_unit_test(test_postures),
		cmocka_unit_test(test_viewer_frame),
		cmocka_unit_test(test_loader_matches_viewer),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
