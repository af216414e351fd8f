/* SPDX-License-Identifier: MIT */
/* test_ctl_alloc.c - the per-frame path allocates nothing: ctl_step through every control
 * family, with malloc/calloc/realloc/free counted.
 *
 * Counting: in a plain build this file defines malloc, calloc, realloc and free itself
 * (they take precedence over libc's at link time) and forwards to glibc's __libc_*
 * entry points.  Under AddressSanitizer, which owns the allocator, it installs the
 * sanitizer's malloc/free hooks instead.  Either way any allocation by ctl_step is
 * counted, and the test fails. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/format/config.h"
#include "core/step/ctl.h"

static volatile int counting;
static volatile long nalloc, nfree;

#if defined(__SANITIZE_ADDRESS__)
#define COUNT_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COUNT_HOOKS 1
#endif
#endif

#ifdef COUNT_HOOKS
/* From the sanitizer runtime (sanitizer/allocator_interface.h, not always installed). */
int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void *, size_t),
    void (*)(const volatile void *));

static void
on_malloc(const volatile void *p, size_t n)
{
	(void)p;
	(void)n;
	if (counting)
		nalloc++;
}

static void
on_free(const volatile void *p)
{
	(void)p;
	if (counting)
		nfree++;
}

static void
count_setup(void)
{
	__sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}
#else
void *__libc_malloc(size_t);
void *__libc_calloc(size_t, size_t);
void *__libc_realloc(void *, size_t);
void __libc_free(void *);
void *malloc(size_t n);
void *calloc(size_t k, size_t n);
void *realloc(void *p, size_t n);
void free(void *p);

void *
malloc(size_t n)
{
	if (counting)
		nalloc++;
	return __libc_malloc(n);
}

void *
calloc(size_t k, size_t n)
{
	if (counting)
		nalloc++;
	return __libc_calloc(k, n);
}

void *
realloc(void *p, size_t n)
{
	if (counting)
		nalloc++;
	return __libc_realloc(p, n);
}

void
free(void *p)
{
	if (counting && p != NULL)
		nfree++;
	__libc_free(p);
}

static void
count_setup(void)
{
}
#endif

/* The counter itself works: an allocation inside the window is seen. */
static void
test_counter_sees_malloc(void **state)
{
	void *volatile p;

	(void)state;
	count_setup();
	nalloc = nfree = 0;
	counting = 1;
	p = malloc(64);
	free(p);
	counting = 0;
	assert_int_equal(nalloc, 1);
	assert_int_equal(nfree, 1);
}

struct drive {
	struct glove_sample g[2];
	double t;
};

static void
frame(const struct ctl_model *m, struct ctl_state *s, struct drive *d, struct ctl_pose *p,
    struct ctl_view *v, float vx, float vy, float vz, float index)
{
	const struct glove_sample *gp[2] = {&d->g[0], &d->g[1]};

	d->t += 1.0 / 60.0;
	for (int h = 0; h < 2; h++) {
		d->g[h].t = d->t;
		d->g[h].pos[0] += vx / 60.0f;
		d->g[h].pos[1] += vy / 60.0f;
		d->g[h].pos[2] += vz / 60.0f;
	}
	d->g[1].bend[FINGER_INDEX] = index;
	ctl_step(m, s, gp, 1.0 / 60.0, p, v);
}

static void
test_step_allocates_nothing(void **state)
{
	struct gp_config c;
	struct ctl_model *m;
	struct ctl_state *s;
	struct ctl_pose *p = malloc(sizeof(*p));
	struct ctl_view v;
	struct drive d;
	struct gp_error err;
	int seen[3] = {0, 0, 0};

	(void)state;
	count_setup();
	assert_non_null(p);
	config_defaults(&c);
	assert_int_equal(ctl_model_load(&m, &c, "data", &err), GP_OK);
	s = ctl_state_new(m);
	assert_non_null(s);
	memset(&d, 0, sizeof(d));
	for (int h = 0; h < 2; h++) {
		d.g[h].side = h;
		d.g[h].flags = GLOVE_TRACKED;
		for (int a = 0; a < 3; a++)
			d.g[h].pos[a] = 0.5f * (c.workspace[h].min[a] + c.workspace[h].max[a]);
	}
	nalloc = nfree = 0;
	counting = 1;
	/* position (an arm and a leg), waist, walk with an arm over it, back to position */
	for (int i = 0; i < 30; i++)
		frame(m, s, &d, p, &v, 0.0f, 0.1f * (float)(i % 7 - 3), 0.0f, i > 10 ? 0.9f : 0.0f);
	for (int i = 0; i < 240; i++) {
		frame(m, s, &d, p, &v, 0.0f, 0.0f, i < 40 ? 0.3f : 0.0f, i > 100 ? 0.9f : 0.0f);
		seen[v.family] = 1;
	}
	for (int i = 0; i < 200; i++) {
		frame(m, s, &d, p, &v, 0.0f, 0.0f, i < 30 ? -0.5f : 0.0f, 0.0f);
		seen[v.family] = 1;
	}
	counting = 0;
	assert_int_equal(nalloc, 0);
	assert_int_equal(nfree, 0);
	assert_true(seen[CTL_WAIST] && seen[CTL_MOTION] && seen[CTL_POSITION]);
	ctl_state_free(s);
	ctl_model_free(m);
	free(p);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_counter_sees_malloc),
		cmocka_unit_test(test_step_allocates_nothing),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
