/* test_virtual.c - the keyboard/mouse glove (src/input/virtual.c): start at the workspace
 * centres, speed-limited movement toward key targets, selection, fingers, limits. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "input/virtual.h"

static struct glove_sample last[2];
static int emitted;

static void
grab(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)raw;
	last[s->side] = *s;
	emitted++;
}

static void
cfg_boxes(struct gp_config *c)
{
	memset(c, 0, sizeof *c);
	for (int i = 0; i < 2; i++)
		for (int k = 0; k < 3; k++) {
			c->workspace[i].min[k] = (i ? 0.0f : -0.4f) + (k == 1 ? 0.8f : 0.0f);
			c->workspace[i].max[k] = c->workspace[i].min[k] + 0.4f;
		}
}

static void
test_centre_and_move(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	assert_non_null(v);
	src = virtual_source(v);
	assert_string_equal(src->kind, "virtual");
	emitted = 0;
	assert_int_equal(src->poll(src, 0.0, grab, NULL), 2);
	assert_true(fabsf(last[0].pos[0] + 0.2f) < 1e-6f);  /* left workspace centre */
	assert_true(fabsf(last[1].pos[1] - 1.0f) < 1e-6f);
	assert_int_equal(last[0].flags, GLOVE_TRACKED);
	assert_int_equal(src->poll(src, 0.001, grab, NULL), 0); /* at most 60 Hz */
	virtual_nudge(v, 0, VIRTUAL_STEP);                       /* left hand, +x */
	src->poll(src, 0.05, grab, NULL);
	/* 50 ms at the speed limit: 2.5 cm of the 5 cm step */
	assert_true(fabsf(last[0].pos[0] - (-0.2f + VIRTUAL_SPEED * 0.05f)) < 1e-5f);
	assert_true(fabsf(last[1].pos[0] - 0.2f) < 1e-6f);      /* right hand did not move */
	src->poll(src, 0.5, grab, NULL);
	assert_true(fabsf(last[0].pos[0] - (-0.15f)) < 1e-5f);   /* arrived, no overshoot */
	virtual_free(v);
}

static void
test_select_fingers_limits(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	src = virtual_source(v);
	src->poll(src, 0.0, grab, NULL);
	assert_int_equal(virtual_selected(v), VIRTUAL_LEFT);
	virtual_select_next(v);
	virtual_select_next(v);
	assert_int_equal(virtual_selected(v), VIRTUAL_BOTH);
	virtual_finger_toggle(v, FINGER_INDEX);
	virtual_finger_toggle(v, 99);             /* ignored */
	for (int i = 0; i < 40; i++)
		virtual_nudge(v, 2, VIRTUAL_STEP);   /* far forward: held at 1.5 half-sizes */
	src->poll(src, 2.0, grab, NULL);
	/* a single late poll moves at most 0.1 s worth (no jump after a stall) */
	assert_true(fabsf(last[0].bend[FINGER_INDEX] - 0.5f) < 1e-5f);
	for (int i = 1; i <= 120; i++)
		src->poll(src, 2.0 + i / 60.0, grab, NULL);
	assert_true(fabsf(last[0].bend[FINGER_INDEX] - 1.0f) < 1e-6f);
	assert_true(fabsf(last[1].bend[FINGER_INDEX] - 1.0f) < 1e-6f);
	assert_true(fabsf(last[0].pos[2] - (-0.2f + 0.3f)) < 1e-5f);
	assert_true(fabsf(last[1].pos[2] - (0.2f + 0.3f)) < 1e-5f);
	virtual_centre(v);
	src->poll(src, 4.1, grab, NULL);
	assert_true(fabsf(last[0].pos[2] + 0.2f) < 1e-6f);
	assert_true(last[0].bend[FINGER_INDEX] == 0.0f);
	virtual_free(v);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_centre_and_move),
		cmocka_unit_test(test_select_fingers_limits),
	};

	return cmocka_run_group_tests_name("virtual", tests, NULL, NULL);
}
