/* test_mode.c - the mode panel's reasons fitted to the panel (src/tui/panel_mode.c): the
 * long form when it fits, else a short form that fits, never cut inside a word. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tui/tui_curses.h"

/* Reasons as src/core/ctl_view.c writes them, the longest of each kind. */
static const char *const reasons[] = {
	"position: hands not moving together, 0.00 and 0.13 m/s, 180 deg",
	"position: hands moving together, 12 deg, 0.31 m/s, engaging",
	"position: right glove absent, waist control off",
	"position: step_right cancelled, back where it started",
	"position: waist released, easing to neutral",
	"waist: hands apart, 180 deg, releasing",
	"waist: one hand moving alone, releasing",
	"waist: hands moving together, 12 deg, 0.31 m/s",
	"waist: engaged, waist -0.12 0.70 0.31",
	"motion: step_right cancelled, waist back within 0.10 m, playing backward",
	"motion: walk, waist z 0.09 not > 0.30, cycle 12, cancellable 0.45 s",
	"glove lost, its limbs hold their last target",
	"waist control drives the body",
	"step_right drives the body (bend index for the arm)",
	"step_right plays, index bent drives the arm",
	"index 0.10 and thumb 0.05 straight (toggle), planted: R leg waits for the other hand to rest",
	"index 0.10 and thumb 0.05 straight, L leg follows",
	"thumb bent 0.90 (toggle), planted: L leg waits for the other hand to rest",
	"glove absent",
};

/* Is fitted the start of the short form, ending where a word ends? */
static int
whole_words(const char *fitted, const char *full)
{
	const char *p = strncmp(full, fitted, strlen(fitted)) == 0 ? full : NULL;

	if (p == NULL)
		return 0;
	return p[strlen(fitted)] == '\0' || p[strlen(fitted)] == ' ' || p[strlen(fitted)] == ',';
}

static void
test_fits(void **state)
{
	char out[TUI_RUN_MAX], full[TUI_RUN_MAX];

	(void)state;
	for (size_t i = 0; i < sizeof reasons / sizeof reasons[0]; i++) {
		const char *r = reasons[i];

		/* the whole short form: one cell less than the long form needs */
		mode_reason_fit(full, sizeof full, r, (int)strlen(r) - 1);
		assert_int_equal(mode_reason_fit(out, sizeof out, r, 0), 0);
		for (int w = 12; w <= 70; w++) {
			size_t n = mode_reason_fit(out, sizeof out, r, w);

			assert_int_equal(n, strlen(out));
			assert_true(n <= (size_t)w);
			if (strlen(r) <= (size_t)w) {
				assert_string_equal(out, r);  /* the long form when there is room */
				continue;
			}
			if (!whole_words(out, full))
				fail_msg("'%s' at %d: '%s' is not whole words of '%s'", r, w, out, full);
			assert_true(n == 0 || (out[n - 1] != ' ' && out[n - 1] != ','));
		}
	}
}

/* At the panel's widths (80 and 100 columns: 43 and 49 cells, the hand lines 7 less) the
 * short form keeps what matters. */
static void
test_short_forms(void **state)
{
	char out[TUI_RUN_MAX];

	(void)state;
	mode_reason_fit(out, sizeof out, reasons[0], 43);
	assert_string_equal(out, "not together 0.00 0.13 m/s, 180 deg");
	mode_reason_fit(out, sizeof out, reasons[15], 36);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle)");
	mode_reason_fit(out, sizeof out, reasons[15], 43);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle), R leg waits");
	mode_reason_fit(out, sizeof out, reasons[10], 43);
	assert_string_equal(out, "walk, waist z 0.09 not > 0.30 cycle 12");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fits),
		cmocka_unit_test(test_short_forms),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
