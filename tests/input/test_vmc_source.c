/* SPDX-License-Identifier: MIT */
/* test_vmc_source.c - the VMC source's reading (src/input/vmc_source.c), on datagrams
 * written by liblo as senders write them: a bone stream with bones left out, bundles
 * and single messages in any order, ALVR-style direct hands, device trackers and their
 * buttons, VRM 0 and VRM 1 thumbs, a sender that loses tracking or goes silent, zeros for
 * a rotation, and garbage.  Plus the socket, on loopback. */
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

#include <lo/lo.h>

#include "input/vmc_source.h"

static unsigned char dgram[65536];

/* One /VMC/Ext/Bone/Pos-shaped message. */
static lo_message
pose_msg(const char *name, float x, float y, float z, float qx, float qy, float qz, float qw)
{
	lo_message m = lo_message_new();

	lo_message_add_string(m, name);
	lo_message_add_float(m, x), lo_message_add_float(m, y), lo_message_add_float(m, z);
	lo_message_add_float(m, qx), lo_message_add_float(m, qy), lo_message_add_float(m, qz);
	lo_message_add_float(m, qw);
	return m;
}

static int
feed_msg(struct vmc_state *v, const char *path, lo_message m, double now)
{
	size_t len = sizeof(dgram);
	int used;

	assert_non_null(lo_message_serialise(m, path, dgram, &len));
	used = vmc_feed(v, dgram, len, now);
	lo_message_free(m);
	return used;
}

static void
init(struct vmc_state *v, int mode)
{
	struct gp_config c;

	config_defaults(&c);
	c.vmc_mode = mode;
	memset(c.vmc_offset, 0, sizeof(c.vmc_offset)); /* positions as computed */
	vmc_state_init(v, &c);
}

/* A skeleton as glovepup and XR Animator send it, in one bundle: Hips, Spine, the left
 * arm (no Chest, no UpperChest), two index phalanges bent. */
static size_t
skeleton_bundle(float hips_yaw, float index_angle)
{
	lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
	lo_message ms[12];
	int n = 0;
	size_t len = sizeof(dgram);
	float s = sinf(0.5f * hips_yaw), c = cosf(0.5f * hips_yaw);
	float si = sinf(0.5f * index_angle), ci = cosf(0.5f * index_angle);

	ms[n] = lo_message_new();
	lo_message_add_int32(ms[n], 1);
	lo_bundle_add_message(b, "/VMC/Ext/OK", ms[n++]);
	ms[n] = pose_msg("root", 5, 0, 7, 0, 0.7071068f, 0, 0.7071068f);
	lo_bundle_add_message(b, "/VMC/Ext/Root/Pos", ms[n++]);
	ms[n] = pose_msg("Hips", 0, 1.0f, 0, 0, s, 0, c);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("Spine", 0, 0.2f, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftShoulder", -0.05f, 0.25f, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftUpperArm", -0.1f, 0, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftLowerArm", -0.3f, 0, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftHand", -0.25f, 0, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftIndexProximal", -0.05f, 0, 0, 0, 0, si, ci);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftIndexIntermediate", -0.03f, 0, 0, 0, 0, si, ci);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	ms[n] = pose_msg("LeftLittleDistal", -0.02f, 0, 0, 0, 0, 0, 1);
	lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", ms[n++]);
	assert_non_null(lo_bundle_serialise(b, dgram, &len));
	lo_bundle_free_recursive(b);
	return len;
}

static void
test_bones(void **state)
{
	struct vmc_state v;
	struct glove_sample s;
	size_t len;
	float curl = 80.0f * (float)(M_PI / 180.0);

	(void)state;
	init(&v, CFG_VMC_BONES);
	assert_int_equal(vmc_hand(&v, 0, 0.0, &s), 0); /* nothing yet: the glove is absent */
	len = skeleton_bundle(0.0f, curl);
	assert_true(vmc_feed(&v, dgram, len, 1.0) >= 7);
	assert_int_equal(vmc_hand(&v, 0, 1.0, &s), 1);
	/* the hand from the hips: spine 0.2 + shoulder 0.25 up, 0.05 + 0.1 + 0.3 + 0.25 left;
	 * the root (standing at 5, 0, 7, turned) does not move it */
	assert_float_equal(s.pos[0], -0.70f, 1e-5);
	assert_float_equal(s.pos[1], 0.45f, 1e-5);
	assert_float_equal(s.pos[2], 0.0f, 1e-5);
	assert_int_equal(s.flags, GLOVE_TRACKED);
	/* two of the index's three joints at fingers.curl: a bend of 2/3 */
	assert_float_equal(s.bend[1], 2.0f / 3.0f, 1e-4);
	assert_float_equal(s.bend[4], 0.0f, 1e-6);
	/* a T-pose left hand points its fingers left: yaw -90 */
	assert_float_equal(s.ypr[0], -(float)M_PI / 2, 1e-4);
	/* the right hand gets nothing: only the common bones came for it */
	assert_int_equal(vmc_hand(&v, 1, 1.0, &s), 0);
	/* no new datagram: nothing new to deliver (sample-and-hold is the caller's) */
	assert_int_equal(vmc_hand(&v, 0, 1.01, &s), 0);

	/* the hips turned 90 degrees to the left: the hand, taken in their heading, is
	 * where it was */
	len = skeleton_bundle((float)M_PI / 2, 0.0f);
	vmc_feed(&v, dgram, len, 1.1);
	assert_int_equal(vmc_hand(&v, 0, 1.1, &s), 1);
	assert_float_equal(s.pos[0], -0.70f, 1e-5);
	assert_float_equal(s.pos[2], 0.0f, 1e-5);
	assert_float_equal(s.bend[1], 0.0f, 1e-6);
}

/* The same bones one message per datagram and in reverse order: the same hand. */
static void
test_single_messages_any_order(void **state)
{
	static const char *const names[] = { "LeftHand", "LeftLowerArm", "LeftUpperArm",
		"LeftShoulder", "Spine", "Hips" };
	static const float off[][3] = { { -0.25f, 0, 0 }, { -0.3f, 0, 0 }, { -0.1f, 0, 0 },
		{ -0.05f, 0.25f, 0 }, { 0, 0.2f, 0 }, { 0, 1.0f, 0 } };
	struct vmc_state v;
	struct glove_sample s;

	(void)state;
	init(&v, CFG_VMC_BONES);
	for (int i = 0; i < 6; i++)
		feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg(names[i], off[i][0], off[i][1], off[i][2],
		    0, 0, 0, 1), 2.0);
	assert_int_equal(vmc_hand(&v, 0, 2.0, &s), 1);
	assert_float_equal(s.pos[0], -0.70f, 1e-5);
	assert_float_equal(s.pos[1], 0.45f, 1e-5);
}

/* ALVR: LeftHand and RightHand in tracking space, one message per datagram, no OK. */
static void
test_direct(void **state)
{
	struct vmc_state v;
	struct glove_sample s;

	(void)state;
	init(&v, CFG_VMC_DIRECT);
	feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("RightHand", 0.3f, 1.2f, 0.25f, 0, 0, 0, 1), 0.5);
	assert_int_equal(vmc_hand(&v, 1, 0.5, &s), 1);
	/* no Hips: relative to a standing person's, 0.95 m up at the origin */
	assert_float_equal(s.pos[0], 0.3f, 1e-5);
	assert_float_equal(s.pos[1], 1.2f - 0.95f, 1e-5);
	assert_float_equal(s.pos[2], 0.25f, 1e-5);
	/* with the Hips: relative to them */
	feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("Hips", 1.0f, 1.0f, 2.0f, 0, 0, 0, 1), 0.6);
	feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("RightHand", 1.3f, 1.3f, 2.4f, 0, 0, 0, 1), 0.6);
	assert_int_equal(vmc_hand(&v, 1, 0.6, &s), 1);
	assert_float_equal(s.pos[0], 0.3f, 1e-5);
	assert_float_equal(s.pos[1], 0.3f, 1e-5);
	assert_float_equal(s.pos[2], 0.4f, 1e-5);
	/* a lower arm in tracking space is no parent-local bone: it does not move a hand */
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("RightLowerArm", 9, 9, 9,
	    0, 0, 0, 1), 0.7), 0);
}

/* Device trackers mapped by serial, and controller buttons as finger switches. */
static void
test_devices_and_buttons(void **state)
{
	struct gp_config c;
	struct vmc_state v;
	struct glove_sample s;
	lo_message m;

	(void)state;
	config_defaults(&c);
	c.vmc_mode = CFG_VMC_DEVICES;
	memset(c.vmc_offset, 0, sizeof(c.vmc_offset));
	snprintf(c.vmc_serial[1], sizeof(c.vmc_serial[1]), "LHR-00AA");
	vmc_state_init(&v, &c);
	feed_msg(&v, "/VMC/Ext/Con/Pos", pose_msg("LHR-00AA", 0.2f, 1.1f, 0.3f, 0, 0, 0, 1), 1.0);
	/* no serial set for the left: a name that says "left" is taken */
	feed_msg(&v, "/VMC/Ext/Tra/Pos", pose_msg("controller_left", -0.2f, 1.0f, 0.3f, 0, 0, 0, 1),
	    1.0);
	feed_msg(&v, "/VMC/Ext/Con/Pos", pose_msg("someone-else", 9, 9, 9, 0, 0, 0, 1), 1.0);
	assert_int_equal(vmc_hand(&v, 1, 1.0, &s), 1);
	assert_float_equal(s.pos[0], 0.2f, 1e-5);
	assert_float_equal(s.pos[1], 1.1f - 0.95f, 1e-5);
	assert_int_equal(vmc_hand(&v, 0, 1.0, &s), 1);
	assert_float_equal(s.pos[0], -0.2f, 1e-5);
	/* /VMC/Ext/Con active name IsLeft IsTouch IsAxis x y z: the right trigger pressed */
	m = lo_message_new();
	lo_message_add_int32(m, 1), lo_message_add_string(m, "ClickTrigger");
	lo_message_add_int32(m, 0), lo_message_add_int32(m, 0), lo_message_add_int32(m, 0);
	lo_message_add_float(m, 0), lo_message_add_float(m, 0), lo_message_add_float(m, 0);
	feed_msg(&v, "/VMC/Ext/Con", m, 1.1);
	assert_int_equal(vmc_hand(&v, 1, 1.1, &s), 1);
	assert_float_equal(s.bend[1], 1.0f, 1e-6);
	/* a touch is no press */
	m = lo_message_new();
	lo_message_add_int32(m, 1), lo_message_add_string(m, "TouchThumbstick");
	lo_message_add_int32(m, 0), lo_message_add_int32(m, 1), lo_message_add_int32(m, 0);
	feed_msg(&v, "/VMC/Ext/Con", m, 1.2);
	assert_int_equal(vmc_hand(&v, 1, 1.2, &s), 0);
}

/* VRM 0 thumbs are Proximal/Intermediate/Distal, VRM 1 thumbs Metacarpal/Proximal/Distal:
 * either way three joints at thumb_curl make a full bend. */
static void
test_thumbs(void **state)
{
	static const char *const vrm0[] = { "LeftThumbProximal", "LeftThumbIntermediate",
		"LeftThumbDistal" };
	static const char *const vrm1[] = { "leftThumbMetacarpal", "leftThumbProximal",
		"leftThumbDistal" };
	float a = 45.0f * (float)(M_PI / 180.0);

	(void)state;
	for (int k = 0; k < 2; k++) {
		struct vmc_state v;
		struct glove_sample s;

		init(&v, CFG_VMC_BONES);
		feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("Hips", 0, 1, 0, 0, 0, 0, 1), 1.0);
		feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("LeftHand", -0.7f, 0.4f, 0, 0, 0, 0, 1), 1.0);
		for (int i = 0; i < 3; i++)
			feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg(k ? vrm1[i] : vrm0[i], 0, 0, 0,
			    sinf(0.5f * a), 0, 0, cosf(0.5f * a)), 1.0);
		assert_int_equal(vmc_hand(&v, 0, 1.0, &s), 1);
		assert_float_equal(s.bend[0], 1.0f, 1e-4);
	}
}

/* Lost tracking: /VMC/Ext/OK's status, XR Animator's avatar under the floor, silence. */
static void
test_lost(void **state)
{
	struct vmc_state v;
	struct glove_sample s;
	lo_message m;
	size_t len;

	(void)state;
	init(&v, CFG_VMC_BONES);
	len = skeleton_bundle(0.0f, 0.0f);
	vmc_feed(&v, dgram, len, 1.0);
	assert_int_equal(vmc_hand(&v, 0, 1.0, &s), 1);
	/* silence past vmc.timeout (0.5 s): one lost sample, then nothing */
	assert_int_equal(vmc_hand(&v, 0, 1.4, &s), 0);
	assert_int_equal(vmc_hand(&v, 0, 1.6, &s), 2);
	/* not tracked, as the core reads it, and holding the last pose rather than zeros */
	assert_int_equal(s.flags, GLOVE_POS_LOST | GLOVE_ORI_LOST);
	assert_float_equal(s.pos[0], -0.70f, 1e-5);
	assert_int_equal(vmc_hand(&v, 0, 1.7, &s), 0);
	/* the sender comes back */
	vmc_feed(&v, dgram, len, 2.0);
	assert_int_equal(vmc_hand(&v, 0, 2.0, &s), 1);
	/* /VMC/Ext/OK 1 3 0 0: loaded, calibrated, not tracking */
	m = lo_message_new();
	for (int i = 0; i < 4; i++)
		lo_message_add_int32(m, i == 0 ? 1 : i == 1 ? 3 : 0);
	feed_msg(&v, "/VMC/Ext/OK", m, 2.1);
	len = skeleton_bundle(0.0f, 0.0f); /* feed_msg wrote over the datagram buffer */
	vmc_feed(&v, dgram, len, 2.1);
	assert_int_equal(vmc_hand(&v, 0, 2.1, &s), 2);
	/* tracking again, then XR Animator hides the avatar 999 m down */
	m = lo_message_new();
	for (int i = 0; i < 4; i++)
		lo_message_add_int32(m, 1);
	feed_msg(&v, "/VMC/Ext/OK", m, 2.2);
	len = skeleton_bundle(0.0f, 0.0f);
	vmc_feed(&v, dgram, len, 2.2);
	assert_int_equal(vmc_hand(&v, 0, 2.2, &s), 1);
	feed_msg(&v, "/VMC/Ext/Root/Pos", pose_msg("root", 0, -999, 0, 0, 0, 0, 1), 2.3);
	assert_int_equal(vmc_hand(&v, 0, 2.3, &s), 2);
}

/* Wrong types, zeros for a rotation, extra arguments, unknown addresses, garbage: never a
 * crash, never a wrong hand, always counted. */
static void
test_bad_input(void **state)
{
	struct vmc_state v;
	struct glove_sample s;
	lo_message m;
	size_t len;
	unsigned seed = 12345;

	(void)state;
	init(&v, CFG_VMC_BONES);
	/* zeros for position and rotation (iFacialMocap's way): the rotation is refused */
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("Hips", 0, 0, 0, 0, 0, 0, 0),
	    1.0), 0);
	/* wrong types */
	m = lo_message_new();
	lo_message_add_string(m, "Hips");
	for (int i = 0; i < 7; i++)
		lo_message_add_int32(m, 1);
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", m, 1.0), 0);
	/* extra arguments are ignored, the message is used */
	m = pose_msg("Hips", 0, 1, 0, 0, 0, 0, 1);
	lo_message_add_string(m, "extra"), lo_message_add_double(m, 2.0);
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", m, 1.0), 1);
	/* a position 10 km away is refused, so no sum of bones overflows */
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("Spine", 3e38f, 0, 0, 0, 0, 0,
	    1), 1.0), 0);
	/* unknown address and bone */
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Blend/Val", pose_msg("A", 0, 0, 0, 0, 0, 0, 1), 1.0), 0);
	assert_int_equal(feed_msg(&v, "/VMC/Ext/Bone/Pos", pose_msg("LeftEye", 0, 0, 0, 0, 0, 0, 1),
	    1.0), 0);
	assert_true(v.ignored >= 3);
	/* truncated datagrams and random bytes */
	len = skeleton_bundle(0.0f, 0.0f);
	for (size_t cut = 0; cut < len; cut += 3)
		vmc_feed(&v, dgram, cut, 1.5);
	for (int k = 0; k < 2000; k++) {
		size_t n = (size_t)(rand_r(&seed) % 200);

		for (size_t i = 0; i < n; i++)
			dgram[i] = (unsigned char)rand_r(&seed);
		if (k % 3 == 0 && n >= 16)
			memcpy(dgram, "#bundle", 8);
		vmc_feed(&v, dgram, n, 1.5);
	}
	assert_true(v.malformed > 0);
	/* a whole, valid frame still gives the right hand position afterwards */
	len = skeleton_bundle(0.0f, 0.0f);
	vmc_feed(&v, dgram, len, 2.0);
	assert_int_equal(vmc_hand(&v, 0, 2.0, &s), 1);
	assert_float_equal(s.pos[0], -0.70f, 1e-5);
	assert_true(isfinite(s.ypr[0]) && isfinite(s.bend[0]));
}

static void
test_addr(void **state)
{
	char h[64], p[8];
	struct gp_error e;

	(void)state;
	assert_int_equal(vmc_parse_addr("", h, sizeof(h), p, sizeof(p), &e), 0);
	assert_string_equal(h, "");
	assert_string_equal(p, "39540");
	assert_int_equal(vmc_parse_addr("39600", h, sizeof(h), p, sizeof(p), &e), 0);
	assert_string_equal(p, "39600");
	assert_int_equal(vmc_parse_addr("127.0.0.1:39601", h, sizeof(h), p, sizeof(p), &e), 0);
	assert_string_equal(h, "127.0.0.1");
	assert_int_equal(vmc_parse_addr("0", h, sizeof(h), p, sizeof(p), &e), GP_EINVAL);
	assert_int_equal(vmc_parse_addr("host:", h, sizeof(h), p, sizeof(p), &e), GP_EINVAL);
	assert_int_equal(vmc_parse_addr("70000", h, sizeof(h), p, sizeof(p), &e), GP_EINVAL);
	assert_non_null(strstr(e.msg, "[HOST:]PORT"));
}

static struct glove_sample got[2];
static int ngot;

static void
grab(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)raw;
	got[s->side] = *s;
	ngot++;
}

/* The socket on loopback: a datagram sent with liblo arrives through poll, and a port in
 * use is refused with a clear message. */
static void
test_socket(void **state)
{
	struct gp_config c;
	struct glove_source src, src2;
	struct gp_error e;
	lo_address to;
	char spec[32];
	int port = 0, rc = -1;

	(void)state;
	config_defaults(&c);
	for (port = 39700 + (int)(getpid() % 200); port < 39990; port++) {
		snprintf(spec, sizeof(spec), "127.0.0.1:%d", port);
		if ((rc = vmc_source_open(&src, spec, &c, &e)) == 0)
			break;
	}
	assert_int_equal(rc, 0);
	assert_string_equal(src.kind, "vmc");
	assert_int_not_equal(vmc_source_open(&src2, spec, &c, &e), 0);
	assert_non_null(strstr(e.msg, "cannot receive VMC"));
	snprintf(spec, sizeof(spec), "%d", port);
	to = lo_address_new("127.0.0.1", spec);
	{
		lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
		lo_message m = pose_msg("Hips", 0, 1, 0, 0, 0, 0, 1), m2 = pose_msg("LeftHand", -0.5f,
		    0.2f, 0.1f, 0, 0, 0, 1);

		lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", m);
		lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", m2);
		assert_true(lo_send_bundle(to, b) > 0);
		lo_bundle_free_recursive(b);
	}
	ngot = 0;
	for (int i = 0; i < 3000 && ngot == 0; i++) { /* a deadline of 30 s */
		src.poll(&src, 3.0 + i * 0.001, grab, NULL);
		if (ngot == 0)
			usleep(10000);
	}
	assert_int_equal(ngot, 1);
	assert_float_equal(got[0].pos[0], -0.5f + c.vmc_offset[0][0], 1e-5);
	assert_non_null(strstr(src.status(&src, 0), "tracked"));
	assert_non_null(strstr(src.status(&src, 1), "nothing maps"));
	lo_address_free(to);
	src.close(&src);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_bones),
		cmocka_unit_test(test_single_messages_any_order),
		cmocka_unit_test(test_direct),
		cmocka_unit_test(test_devices_and_buttons),
		cmocka_unit_test(test_thumbs),
		cmocka_unit_test(test_lost),
		cmocka_unit_test(test_bad_input),
		cmocka_unit_test(test_addr),
		cmocka_unit_test(test_socket),
	};

	return cmocka_run_group_tests_name("vmc_source", tests, NULL, NULL);
}
