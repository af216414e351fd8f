/* test_json.c - the headless frame format (src/out/json.c): field order, number rules,
 * joint selection, escaping and the buffer limit. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "out/json.h"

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
	assert_int_equal(json_select(&sk, "none", &sel, &err), 0);
	n = json_frame(buf, sizeof(buf), 2.5, &view, &pose, &sel);
	buf[n] = '\0';
	assert_string_equal(buf, "{\"t\":2.5,\"control\":\"motion\",\"L\":\"none\","
	    "\"R\":\"arm\",\"active_leg\":\"none\",\"motion\":\"walk\",\"playback\":\"backward\","
	    "\"motion_time\":0.25,\"waist\":[0,0.7,0],\"root\":[0,0.95,0],\"joints\":{}}\n");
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

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_frame_bytes),
		cmocka_unit_test(test_select),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
