/* SPDX-License-Identifier: MIT */
/* watchdog.h - a hang detector for the harnesses whose inputs reach open(2): libFuzzer's
 * -timeout rides on SIGALRM, and a signal that interrupts an open blocked on a FIFO makes
 * it fail with EINTR (or restarts it), so a hang there went unreported.  A thread watches
 * the time each input started and aborts the process when one runs too long; libFuzzer
 * reports the abort as a crash and saves the input.  GLOVEPUP_FUZZ_HANG_MS sets the limit
 * (default 5000). */
#ifndef GP_FUZZ_WATCHDOG_H
#define GP_FUZZ_WATCHDOG_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static atomic_long wd_started;  /* ms (CLOCK_MONOTONIC) the running input started; 0 idle */
static long wd_limit_ms = 5000;

static long
wd_now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000 + 1;
}

static void *
wd_loop(void *arg)
{
	struct timespec tick = { 0, 50 * 1000000L };

	(void)arg;
	for (;;) {
		long s = atomic_load(&wd_started);

		if (s != 0 && wd_now_ms() - s > wd_limit_ms) {
			fprintf(stderr, "watchdog: one input has run for over %ld ms: a hang\n",
			    wd_limit_ms);
			abort();
		}
		nanosleep(&tick, NULL);
	}
	return NULL;
}

/* Call at the start of each input (the first call starts the thread). */
static void
wd_begin(void)
{
	static int started;

	if (!started) {
		pthread_t t;
		const char *e = getenv("GLOVEPUP_FUZZ_HANG_MS");

		if (e != NULL && atol(e) > 0)
			wd_limit_ms = atol(e);
		if (pthread_create(&t, NULL, wd_loop, NULL) != 0)
			abort();
		pthread_detach(t);
		started = 1;
	}
	atomic_store(&wd_started, wd_now_ms());
}

/* Call when the input is done. */
static void
wd_end(void)
{
	atomic_store(&wd_started, 0);
}

#endif
