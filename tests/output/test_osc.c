/* SPDX-License-Identifier: MIT */
/* test_osc.c - the VMC and raw OSC streams (src/output/osc.c), received by a real liblo
 * server on loopback. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <lo/lo.h>

#include "core/format/bvh.h"
#include "output/osc.h"

#define MAXREC 256

struct rec {
	char path[64];
	char types[32];
	char name[48];
	float f[16];
	int i[16];
	char s[6][32];
};

struct inbox {
	int n;
	struct rec r[MAXREC];
};

static int
on_any(const char *path, const char *types, lo_arg **argv, int argc, lo_message m, void *ud)
{
	struct inbox *in = ud;
	struct rec *r;
	int nf = 0, ni = 0, ns = 0;

	(void)m;
	if (in->n >= MAXREC)
		return 0;
	r = &in->r[in->n++];
	memset(r, 0, sizeof(*r));
	snprintf(r->path, sizeof(r->path), "%s", path);
	snprintf(r->types, sizeof(r->types), "%s", types);
	for (int k = 0; k < argc; k++) {
		/* liblo's arguments sit at 4-byte offsets: read them by memcpy */
		if (types[k] == 'f' && nf < 16)
			memcpy(&r->f[nf++], (void *)argv[k], sizeof(float));
		else if (types[k] == 'i' && ni < 16)
			memcpy(&r->i[ni++], (void *)argv[k], sizeof(int));
		else if (types[k] == 's' && ns < 6) {
			if (ns == 0)
				snprintf(r->name, sizeof(r->name), "%s", (const char *)(void *)argv[k]);
			snprintf(r->s[ns++], sizeof(r->s[0]), "%s", (const char *)(void *)argv[k]);
		}
	}
	return 0;
}

static lo_server
server(struct inbox *in, char *hostport, size_t n)
{
	lo_server s = lo_server_new_with_proto(NULL, LO_UDP, NULL);

	assert_non_null(s);
	lo_server_add_method(s, NULL, NULL, on_any, in);
	snprintf(hostport, n, "127.0.0.1:%d", lo_server_get_port(s));
	return s;
}

static void
drain(lo_server s)
{
	while (lo_server_recv_noblock(s, 50) > 0)
		;
}

/* A 5-joint chain: Hips, Spine, LeftArm, LeftHandIndex2, an unmapped joint, and an End Site. */
static void
make_skel(struct skel *sk)
{
	static const char *names[] = { "Hips", "Spine", "LeftArm", "LeftHandIndex2", "Tail", "Tail_End" };

	assert_int_equal(skel_alloc(sk, 6), GP_OK);
	for (int i = 0; i < 6; i++) {
		snprintf(sk->name[i], sizeof(sk->name[i]), "%s", names[i]);
		sk->parent[i] = i - 1;
		sk->offset[i][1] = 0.1f * (float)i;
	}
	sk->is_end[5] = 1;
}

static void
make_pose(struct ctl_pose *p, struct ctl_view *v)
{
	memset(p, 0, sizeof(*p));
	memset(v, 0, sizeof(*v));
	p->n = 6;
	for (int i = 0; i < 6; i++) {
		p->lrot[i][3] = 1.0f;
		p->wrot[i][3] = 1.0f;
		p->lpos[i][0] = (float)i;
		p->lpos[i][1] = 0.5f;
	}
	p->wpos[0][0] = 1.25f;
	p->wpos[0][1] = 0.95f;
	p->wpos[0][2] = -2.0f;
	p->lrot[2][0] = 0.6f; /* a non-identity local rotation on LeftArm */
	p->lrot[2][3] = 0.8f;
	v->tracked[1] = 1;
	v->heading = 0.5f;
	v->motion = -1;
	v->motion_name = "none";
}

static void
test_bone_names(void **state)
{
	(void)state;
	assert_string_equal(osc_vmc_bone_name("LeftArm"), "LeftUpperArm");
	assert_string_equal(osc_vmc_bone_name("RightForeArm"), "RightLowerArm");
	assert_string_equal(osc_vmc_bone_name("LeftToeBase"), "LeftToes");
	assert_string_equal(osc_vmc_bone_name("RightHandPinky3"), "RightLittleDistal");
	assert_string_equal(osc_vmc_bone_name("LeftHandThumb1"), "LeftThumbProximal");
	assert_string_equal(osc_vmc_bone_name("LeftHandIndex2"), "LeftIndexIntermediate");
	assert_null(osc_vmc_bone_name("LeftHandIndex4"));
	assert_null(osc_vmc_bone_name("Tail"));
}

static void
test_hostport(void **state)
{
	char h[64], p[16];
	struct gp_error e;

	(void)state;
	assert_int_equal(osc_parse_hostport("127.0.0.1:39539", h, 64, p, 16, &e), GP_OK);
	assert_string_equal(h, "127.0.0.1");
	assert_string_equal(p, "39539");
	assert_int_equal(osc_parse_hostport("[::1]:9000", h, 64, p, 16, &e), GP_OK);
	assert_string_equal(h, "::1");
	assert_int_not_equal(osc_parse_hostport("localhost", h, 64, p, 16, &e), GP_OK);
	assert_int_not_equal(osc_parse_hostport("host:0", h, 64, p, 16, &e), GP_OK);
	assert_int_not_equal(osc_parse_hostport("host:99999", h, 64, p, 16, &e), GP_OK);
	assert_int_not_equal(osc_parse_hostport(":80", h, 64, p, 16, &e), GP_OK);
}

static void
check_vmc(struct inbox *in, int expect_messages)
{
	int bones = 0, ok = 0, t = 0, root = 0;

	assert_int_equal(in->n, expect_messages);
	for (int k = 0; k < in->n; k++) {
		struct rec *r = &in->r[k];

		if (strcmp(r->path, "/VMC/Ext/OK") == 0) {
			ok++;
			assert_string_equal(r->types, "iiii");
			assert_int_equal(r->i[0], 1);
			assert_int_equal(r->i[1], 3);
			assert_int_equal(r->i[3], 1);
		} else if (strcmp(r->path, "/VMC/Ext/T") == 0) {
			t++;
			assert_string_equal(r->types, "f");
			assert_float_equal(r->f[0], 2.5f, 1e-6);
		} else if (strcmp(r->path, "/VMC/Ext/Root/Pos") == 0) {
			root++;
			assert_string_equal(r->types, "sfffffff");
			/* the model's root: on the floor under the hips, turned with the heading */
			assert_string_equal(r->name, "root");
			assert_float_equal(r->f[0], 1.25f, 1e-6);
			assert_float_equal(r->f[1], 0.0f, 1e-6);
			assert_float_equal(r->f[2], -2.0f, 1e-6);
			assert_float_equal(r->f[3], 0.0f, 1e-6);
			assert_float_equal(r->f[4], sinf(0.25f), 1e-6);
			assert_float_equal(r->f[5], 0.0f, 1e-6);
			assert_float_equal(r->f[6], cosf(0.25f), 1e-6);
		} else if (strcmp(r->path, "/VMC/Ext/Bone/Pos") == 0) {
			bones++;
			assert_string_equal(r->types, "sfffffff");
			if (strcmp(r->name, "Hips") == 0) {
				/* relative to the root: the height above it, the heading taken out */
				assert_float_equal(r->f[0], 0.0f, 1e-6);
				assert_float_equal(r->f[1], 0.95f, 1e-6);
				assert_float_equal(r->f[2], 0.0f, 1e-6);
				assert_float_equal(r->f[4], -sinf(0.25f), 1e-6);
				assert_float_equal(r->f[6], cosf(0.25f), 1e-6);
			}
			if (strcmp(r->name, "Spine") == 0) {
				/* no rest correction on the spine: the local transform goes out as is */
				assert_float_equal(r->f[0], 1.0f, 1e-6);
				assert_float_equal(r->f[6], 1.0f, 1e-6);
			}
		} else {
			fail_msg("unexpected address %s", r->path);
		}
	}
	assert_int_equal(ok, 1);
	assert_int_equal(t, 1);
	assert_int_equal(root, 1);
	assert_int_equal(bones, 4);
}

static void
vmc_roundtrip(int bundle)
{
	struct inbox *in = calloc(1, sizeof(*in));
	char hp[64];
	lo_server s = server(in, hp, sizeof(hp));
	struct skel sk;
	struct ctl_pose pose;
	struct ctl_view view;
	struct osc_vmc *v;
	struct gp_error e;

	make_skel(&sk);
	make_pose(&pose, &view);
	assert_int_equal(osc_vmc_open(&v, hp, bundle, &sk, &e), GP_OK);
	assert_int_equal(osc_vmc_bone_count(v), 4);
	osc_vmc_send(v, &pose, &view, 2.5, 1);
	drain(s);
	check_vmc(in, 7);
	assert_int_equal(osc_vmc_stats(v)->packets, bundle ? 1 : 7);
	assert_int_equal(osc_vmc_stats(v)->dropped, 0);
	osc_vmc_close(v);
	lo_server_free(s);
	skel_free(&sk);
	free(in);
}

static void
test_vmc_bundle(void **state)
{
	(void)state;
	vmc_roundtrip(1);
}

static void
test_vmc_separate(void **state)
{
	(void)state;
	vmc_roundtrip(0);
}

/* A T-pose rig driven by the sent local rotations puts each arm bone where ours is. */
static void
check_arm(struct inbox *in, const struct skel *sk, vec3 *wpos, const char *bone,
    const char *child, float tx)
{
	int i = skel_find(sk, bone), c = skel_find(sk, child);
	versor w;
	vec3 t = { tx, 0.0f, 0.0f }, got, want;

	assert_true(i >= 0 && c >= 0);
	glm_quat_identity(w);
	for (int m = 0; m < in->n; m++)
		if (strcmp(in->r[m].path, "/VMC/Ext/Root/Pos") == 0)
			glm_quat_init(w, in->r[m].f[3], in->r[m].f[4], in->r[m].f[5], in->r[m].f[6]);
	/* the avatar's world rotation: the root's, then the received locals from the Hips
	 * down */
	{
		int chain[CTL_MAX_NODES], nchain = 0;

		for (int k = i; k >= 0; k = sk->parent[k])
			chain[nchain++] = k;
		while (nchain-- > 0) {
			const char *u = osc_vmc_bone_name(sk->name[chain[nchain]]);
			int found = 0;

			for (int m = 0; m < in->n; m++) {
				if (strcmp(in->r[m].path, "/VMC/Ext/Bone/Pos") == 0 &&
				    strcmp(in->r[m].name, u) == 0) {
					versor l = { in->r[m].f[3], in->r[m].f[4], in->r[m].f[5], in->r[m].f[6] };

					glm_quat_mul(w, l, w);
					found = 1;
				}
			}
			assert_true(found);
		}
	}
	glm_quat_rotatev(w, t, got);
	glm_vec3_sub(wpos[c], wpos[i], want);
	glm_vec3_normalize(want);
	print_message("%s: avatar %.3f %.3f %.3f, ours %.3f %.3f %.3f\n", bone, got[0], got[1],
	    got[2], want[0], want[1], want[2]);
	assert_true(glm_vec3_distance(got, want) < 1e-3);
}

/* What a receiver that honours Root/Pos does (the Unity receiver's defaults): the root's
 * transform, then each bone's local position and rotation from the Hips down.  It
 * reproduces the world position of every joint: what a receiver rebuilds is the pose
 * headless replay prints. */
static void
check_fk(struct inbox *in, const struct skel *sk, const struct ctl_pose *pose)
{
	static versor w[CTL_MAX_NODES];
	static vec3 p[CTL_MAX_NODES];
	double worst = 0.0;
	versor rq = { 0, 0, 0, 1 };
	vec3 rp = { 0, 0, 0 };
	int roots = 0;

	for (int m = 0; m < in->n; m++)
		if (strcmp(in->r[m].path, "/VMC/Ext/Root/Pos") == 0) {
			glm_vec3_copy((vec3){ in->r[m].f[0], in->r[m].f[1], in->r[m].f[2] }, rp);
			glm_quat_init(rq, in->r[m].f[3], in->r[m].f[4], in->r[m].f[5], in->r[m].f[6]);
			roots++;
		}
	assert_int_equal(roots, 1);

	for (int i = 0; i < sk->n; i++) {
		const char *u;
		versor l = { 0, 0, 0, 1 };
		vec3 t = { 0, 0, 0 };
		int found = 0;

		if (sk->is_end[i])
			continue;
		u = osc_vmc_bone_name(sk->name[i]);
		for (int m = 0; m < in->n && !found; m++) {
			if (strcmp(in->r[m].path, "/VMC/Ext/Bone/Pos") != 0 ||
			    strcmp(in->r[m].name, u) != 0)
				continue;
			glm_vec3_copy((vec3){ in->r[m].f[0], in->r[m].f[1], in->r[m].f[2] }, t);
			glm_quat_init(l, in->r[m].f[3], in->r[m].f[4], in->r[m].f[5], in->r[m].f[6]);
			found = 1;
		}
		assert_true(found);
		if (sk->parent[i] < 0) {
			vec3 d;

			glm_quat_mul(rq, l, w[i]);
			glm_quat_rotatev(rq, t, d);
			glm_vec3_add(rp, d, p[i]);
		} else {
			vec3 d;

			glm_quat_mul(w[sk->parent[i]], l, w[i]);
			glm_quat_rotatev(w[sk->parent[i]], t, d);
			glm_vec3_add(p[sk->parent[i]], d, p[i]);
		}
		if (glm_vec3_distance(p[i], (float *)pose->wpos[i]) > worst)
			worst = glm_vec3_distance(p[i], (float *)pose->wpos[i]);
	}
	print_message("FK of the received bones: worst joint error %.7f m\n", worst);
	assert_true(worst < 1e-4);
}

static void
test_vmc_tpose_correction(void **state)
{
	struct inbox *in = calloc(1, sizeof(*in));
	char hp[64];
	lo_server s = server(in, hp, sizeof(hp));
	struct bvh b;
	struct gp_error e;
	static struct ctl_pose pose;
	struct ctl_view view;
	struct osc_vmc *v;
	const struct skel *sk;

	(void)state;
	assert_int_equal(bvh_load("data/character.bvh", NULL, &b, &e), 0);
	sk = &b.skel;
	memset(&view, 0, sizeof(view));
	view.motion_name = "none";
	view.heading = 2.4f; /* walked away and turned: the root must carry both */
	pose.n = sk->n;
	for (int i = 0; i < sk->n; i++) {
		glm_quat_identity(pose.lrot[i]);
		glm_vec3_copy(sk->offset[i], pose.lpos[i]);
	}
	glm_vec3_add(pose.lpos[0], (vec3){ 3.2f, -0.1f, -5.4f }, pose.lpos[0]);
	glm_quatv(pose.lrot[0], 2.3f, (vec3){ 0.1f, 1, 0.05f });
	/* a pose away from rest: spine bent, left arm raised forward, elbow bent, right arm
	 * twisted */
	glm_quatv(pose.lrot[skel_find(sk, "Spine")], 0.3f, (vec3){ 1, 0, 0 });
	glm_quatv(pose.lrot[skel_find(sk, "LeftArm")], 1.1f, (vec3){ 0.3f, 0.2f, 1 });
	glm_quatv(pose.lrot[skel_find(sk, "LeftForeArm")], 0.9f, (vec3){ 0, 1, 0 });
	glm_quatv(pose.lrot[skel_find(sk, "RightArm")], -0.7f, (vec3){ 0, 1, 0.4f });
	for (int i = 0; i < sk->n; i++)
		glm_quat_normalize(pose.lrot[i]);
	skel_fk(sk, 0, pose.lrot, pose.lpos, pose.wrot, pose.wpos);
	assert_int_equal(osc_vmc_open(&v, hp, 1, sk, &e), GP_OK);
	assert_int_equal(osc_vmc_bone_count(v), 50);
	osc_vmc_send(v, &pose, &view, 0.0, 0);
	drain(s);
	check_arm(in, sk, pose.wpos, "LeftArm", "LeftForeArm", -1.0f);
	check_arm(in, sk, pose.wpos, "LeftForeArm", "LeftHand", -1.0f);
	check_arm(in, sk, pose.wpos, "RightArm", "RightForeArm", 1.0f);
	check_arm(in, sk, pose.wpos, "RightShoulder", "RightArm", 1.0f);
	check_fk(in, sk, &pose);
	osc_vmc_close(v);
	lo_server_free(s);
	bvh_free(&b);
	free(in);
}

static void
test_nobody_listens(void **state)
{
	lo_server s;
	char hp[64];
	struct inbox *in = calloc(1, sizeof(*in));
	struct skel sk;
	struct ctl_pose pose;
	struct ctl_view view;
	struct osc_vmc *v;
	struct gp_error e;

	(void)state;
	/* take a free port, then close it so that nothing listens there */
	s = server(in, hp, sizeof(hp));
	lo_server_free(s);
	make_skel(&sk);
	make_pose(&pose, &view);
	assert_int_equal(osc_vmc_open(&v, hp, 1, &sk, &e), GP_OK);
	for (int k = 0; k < 1000; k++)
		osc_vmc_send(v, &pose, &view, k / 60.0, 0);
	assert_int_equal(osc_vmc_stats(v)->frames, 1000);
	assert_int_equal(osc_vmc_stats(v)->packets + osc_vmc_stats(v)->dropped, 1000);
	osc_vmc_close(v);
	skel_free(&sk);
	free(in);
}

static void
test_raw_stream(void **state)
{
	struct inbox *in = calloc(1, sizeof(*in));
	char hp[64];
	lo_server s = server(in, hp, sizeof(hp));
	struct osc_raw *r;
	struct gp_error e;
	struct ctl_view view;
	struct glove_sample g;
	const struct glove_sample *gl[2];

	(void)state;
	memset(&view, 0, sizeof(view));
	memset(&g, 0, sizeof(g));
	g.side = GLOVE_R;
	g.pos[0] = 0.1f;
	g.ypr[0] = (float)(GLM_PI / 2);
	g.bend[1] = 0.75f;
	g.buttons = GLOVE_BTN_A | GLOVE_BTN_C;
	g.flags = GLOVE_TRACKED;
	gl[0] = NULL;
	gl[1] = &g;
	view.family = CTL_MOTION;
	view.hand[1] = HAND_ARM;
	view.active_leg = -1;
	view.motion_name = "walk";
	view.playback = PLAY_FORWARD;
	view.motion_time = 0.5;
	assert_int_equal(osc_raw_open(&r, hp, &e), GP_OK);
	osc_raw_send(r, gl, &view);
	drain(s);
	assert_int_equal(in->n, 3);
	assert_string_equal(in->r[0].path, "/glovepup/glove/L");
	assert_string_equal(in->r[0].types, "ifffffffffffii");
	assert_int_equal(in->r[0].i[0], 0);
	assert_int_equal(in->r[0].i[2], GLOVE_DISCONNECTED);
	assert_string_equal(in->r[1].path, "/glovepup/glove/R");
	assert_int_equal(in->r[1].i[0], 1);
	assert_float_equal(in->r[1].f[0], 0.1f, 1e-6);
	assert_float_equal(in->r[1].f[3], 90.0f, 1e-4);
	assert_float_equal(in->r[1].f[7], 0.75f, 1e-6);
	assert_int_equal(in->r[1].i[1], 5);
	assert_string_equal(in->r[2].path, "/glovepup/state");
	assert_string_equal(in->r[2].types, "ssssssf");
	assert_string_equal(in->r[2].s[0], "motion");
	assert_string_equal(in->r[2].s[2], "arm");
	assert_string_equal(in->r[2].s[4], "walk");
	assert_string_equal(in->r[2].s[5], "forward");
	assert_float_equal(in->r[2].f[0], 0.5f, 1e-6);
	osc_raw_close(r);
	lo_server_free(s);
	free(in);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_bone_names),
		cmocka_unit_test(test_hostport),
		cmocka_unit_test(test_vmc_bundle),
		cmocka_unit_test(test_vmc_separate),
		cmocka_unit_test(test_vmc_tpose_correction),
		cmocka_unit_test(test_nobody_listens),
		cmocka_unit_test(test_raw_stream),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
