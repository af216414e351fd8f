/* SPDX-License-Identifier: MIT */
/* test_json.c - the headless frame format (src/output/json.c): field order, number rules,
 * joint selection, escaping and the buffer limit. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "output/json.h"

static struct skel sk;
static struct ctl_pose pose;
static struct ctl_view view;

static int
setup(void **state)
{
	(void)state;
	assert_int_equal(skel_alloc(&sk, 4), 0);
	strcpy(sk.name[0], "Hips");
	strcpy(sk.name[1], "RightHand");
	strcpy(sk.name[2], "RightHand_End");
	strcpy(sk.name[3], "Odd\"Name");
	sk.parent[0] = -1, sk.parent[1] = 0, sk.parent[2] = 1, sk.parent[3] = 0;
	sk.is_end[2] = 1;
	memset(&pose, 0, sizeof(pose));
	pose.n = 4;
	pose.wpos[0][1] = 0.95f;
	pose.wpos[1][0] = 0.31f, pose.wpos[1][1] = 1.02f, pose.wpos[1][2] = -0.0000001f;
	memset(&view, 0, sizeof(view));
	view.family = CTL_POSITION;
	view.hand[0] = HAND_LEG;
	view.hand[1] = HAND_ARM;
	view.active_leg = 0;
	view.motion = -1;
	view.motion_name = "none";
	view.playback = PLAY_NONE;
	view.waist[1] = 0.7f;
	view.root[1] = 0.95f;
	return 0;
}

static int
teardown(void **state)
{
	(void)state;
	skel_free(&sk);
	return 0;
}

static void
test_frame_bytes(void **state)
{
	char buf[JSON_FRAME_MAX];
	struct json_sel sel;
	struct gp_error err;
	int n;

	(void)state;
	assert_int_equal(json_select(&sk, "RightHand", &sel, &err), 0);
	n = json_frame(buf, sizeof(buf), 1.0 / 60, &view, &pose, &sel);
	assert_true(n > 0);
	buf[n] = '\0';
	assert_string_equal(buf, "{\"t\":0.016667,\"control\":\"position\",\"L\":\"leg\","
	    "\"R\":\"arm\",\"active_leg\":\"L\",\"motion\":\"none\",\"playback\":\"none\","
	    "\"motion_time\":0,\"waist\":[0,0.7,0],\"root\":[0,0.95,0],"
	    "\"joints\":{\"RightHand\":[0.31,1.02,0]}}\n");
	view.family = CTL_MOTION;
	view.motion_name = "walk";
	view.playback = PLAY_BACKWARD;
	view.motion_time = 0.25;
	view.active_leg = -1;
	view.hand[0] = HAND_NONE;
	view.heading = -1.57079632679f;  /* the nearest float is 2.5e-6 degrees past -90 */
	assert_int_equal(json_select(&sk, "none", &sel, &err), 0);
	sel.heading = 1;
	n = json_frame(buf, sizeof(buf), 2.5, &view, &pose, &sel);
	buf[n] = '\0';
	assert_string_equal(buf, "{\"t\":2.5,\"control\":\"motion\",\"L\":\"none\","
	    "\"R\":\"arm\",\"active_leg\":\"none\",\"motion\":\"walk\",\"playback\":\"backward\","
	    "\"motion_time\":0.25,\"waist\":[0,0.7,0],\"root\":[0,0.95,0],\"joints\":{},"
	    "\"heading\":-90.000003}\n");
	/* too small a buffer is refused, never overrun */
	assert_int_equal(json_frame(buf, 100, 2.5, &view, &pose, &sel), -1);
}

static void
test_select(void **state)
{
	char buf[JSON_FRAME_MAX];
	struct json_sel sel;
	struct gp_error err;
	int n;

	(void)state;
	assert_int_equal(json_select(&sk, "all", &sel, &err), 0);
	assert_int_equal(sel.n, 3);              /* End Sites are not joints */
	assert_int_equal(sel.idx[2], 3);
	n = json_frame(buf, sizeof(buf), 0, &view, &pose, &sel);
	buf[n] = '\0';
	assert_non_null(strstr(buf, "\"Odd\\\"Name\":[0,0,0]}}\n"));
	assert_int_equal(json_select(&sk, "Hips,RightHand,Hips", &sel, &err), 0);
	assert_int_equal(sel.n, 3);
	assert_int_equal(sel.idx[1], 1);
	assert_true(json_select(&sk, "Hips,Tail", &sel, &err) < 0);
	assert_non_null(strstr(err.msg, "unknown joint name 'Tail'"));
	assert_true(json_select(&sk, "Hips,", &sel, &err) < 0);
	assert_true(json_select(&sk, "RightHand_End", &sel, &err) < 0);
}

/* Names at the limit, every byte escaped, on every joint a frame can hold: the keys are
 * escaped once by json_select, copied whole (past the 32-byte fast copy), and the frame
 * still fits JSON_FRAME_MAX. */
static void
test_long_names(void **state)
{
	static char buf[JSON_FRAME_MAX];
	static struct json_sel sel;
	static struct ctl_pose big;
	struct skel ls;
	struct gp_error err;
	char want[8 * SKEL_NAME_MAX];
	int n;

	(void)state;
	assert_int_equal(skel_alloc(&ls, CTL_MAX_NODES), 0);
	for (int i = 0; i < CTL_MAX_NODES; i++) {
		memset(ls.name[i], '\x01', SKEL_NAME_MAX - 1);
		ls.name[i][0] = (char)('A' + i % 26); /* distinct enough: only the order matters */
		ls.name[i][1] = (char)('A' + i / 26);
		ls.name[i][SKEL_NAME_MAX - 1] = '\0';
		ls.parent[i] = i - 1;
	}
	memset(&big, 0, sizeof(big));
	big.n = CTL_MAX_NODES;
	for (int i = 0; i < CTL_MAX_NODES; i++)
		big.wpos[i][0] = -1234567.875f, big.wpos[i][1] = 0.000001f, big.wpos[i][2] = -5.5f;
	assert_int_equal(json_select(&ls, "all", &sel, &err), 0);
	assert_int_equal(sel.n, CTL_MAX_NODES);
	n = json_frame(buf, sizeof(buf) - 1, 1e6, &view, &big, &sel);
	assert_true(n > 0);
	buf[n] = '\0';
	strcpy(want, ",\"BC");
	for (int i = 2; i < SKEL_NAME_MAX - 1; i++)
		strcat(want, "\\u0001");
	strcat(want, "\":[-1234567.875,0.000001,-5.5]");
	assert_non_null(strstr(buf, want));
	assert_int_equal(strncmp(buf, "{\"t\":1000000,\"", 14), 0);
	assert_int_equal(strcmp(buf + n - 4, "]}}\n"), 0);
	skel_free(&ls);
}

/* json_out: the file gets exactly the frames, in order, across chunk boundaries; a write
 * that fails is reported by json_out_flush. */
static void
test_out(void **state)
{
	static struct json_out out;
	static char one[JSON_FRAME_MAX], back[JSON_FRAME_MAX];
	struct json_sel sel;
	struct gp_error err;
	FILE *f = tmpfile(), *full;
	long frames = 0, total = 0;
	int n;

	(void)state;
	assert_non_null(f);
	assert_int_equal(json_select(&sk, "all", &sel, &err), 0);
	json_out_init(&out, f);
	while (total < 3L * JSON_CHUNK) { /* past three chunks, the last one partly full */
		pose.wpos[0][0] = (float)frames * 0.001f;
		assert_int_equal(json_out_frame(&out, frames / 60.0, &view, &pose, &sel), 0);
		frames++;
		total = ftell(f) + (long)out.len;
	}
	assert_true(ftell(f) >= 2L * JSON_CHUNK); /* chunks went out on the way */
	assert_int_equal(json_out_flush(&out), 0);
	rewind(f);
	for (long k = 0; k < frames; k++) {
		pose.wpos[0][0] = (float)k * 0.001f;
		n = json_frame(one, sizeof(one), k / 60.0, &view, &pose, &sel);
		assert_true(n > 0);
		assert_int_equal(fread(back, 1, (size_t)n, f), (size_t)n);
		assert_memory_equal(back, one, (size_t)n);
	}
	assert_int_equal(fgetc(f), EOF);
	fclose(f);
	pose.wpos[0][0] = 0;

	full = fopen("/dev/full", "w");
	if (full == NULL)
		return; /* no /dev/full here: tests/cli/trace.sh says SKIP for the same case */
	json_out_init(&out, full);
	assert_int_equal(json_out_frame(&out, 0, &view, &pose, &sel), 0); /* gathered only */
	assert_int_equal(json_out_flush(&out), -1);
	fclose(full);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_frame_bytes),
		cmocka_unit_test(test_select),
		cmocka_unit_test(test_long_names),
		cmocka_unit_test(test_out),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
