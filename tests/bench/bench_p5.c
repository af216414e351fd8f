/* SPDX-License-Identifier: MIT */
/* bench_p5.c - the P5 driver's lag and latency.
 *   bench_p5                  the 1-euro filter's lag behind a hand moving at 1 m/s, with
 *                             the configuration's default filter.* keys (the simulator of
 *                             tests/input/p5_sim.h feeds the pipeline; no USB)
 *   bench_p5 --usb S OUT      under tests/usb/p5emu (tests/bench/p5_usb.sh runs it): S
 *                             seconds of the real P5 source over hidapi-libusb, the control
 *                             step and a VMC stream to a local socket, driven by the reports
 *                             (polled every 0.2 ms); one line per report to OUT: its hex,
 *                             then CLOCK_MONOTONIC seconds when the source emitted it, the
 *                             pose left ctl_step, the VMC datagram was sent and received
 *   bench_p5 --recv S OUT PORTFILE   receive UDP datagrams on 127.0.0.1 for S seconds
 *                             (the port goes to PORTFILE) and write each one's CLOCK_MONOTONIC
 *                             arrival to OUT: the VMC receiver for `glovepup live --vmc`
 *   bench_p5 --vmc S PORT PORTFILE OUT   the VMC sender and receiver for `glovepup live
 *                             --source vmc:127.0.0.1:PORT --vmc=127.0.0.1:<PORTFILE's port>`
 *                             (tests/bench/p5_usb.sh): once live's stream is heard, S
 *                             seconds of a left hand circling in ALVR-style datagrams
 *                             (vmc.mode = direct) at 60 Hz; for each, the ms from its send
 *                             to the next VMC datagram received, one a line to OUT
 *   bench_p5 --modes          "pipeline", for tests/bench/run's callgrind count
 *   bench_p5 --count N pipeline   N reports through the pipeline, silently */
#include <arpa/inet.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"
#include "input/p5_pipe.h"
#include "input/p5_source.h"
#include "output/stream.h"
#include "input/p5_sim.h"

#define RATE 41.7
#define RING 128

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
report_at(double x, double y, double z, long r, uint8_t b[24])
{
	static const int order[8] = { 0, 3, 5, 1, 4, 2, 6, 7 };
	struct sim s;
	int leds[4];

	sim_init(&s, 1);
	sim_pose(&s, 0, 0, 0, x, y, z);
	for (int i = 0; i < 4; i++)
		leds[i] = order[(r + i) % 8];
	sim_report(&s, leds, NULL, b);
}

static void
pipe_default(struct p5_pipe *p)
{
	static struct gp_config cfg;
	struct p5_options opt;
	static const char f6[] = { 6, (char)0xed, (char)0xed, (char)0xb3, 0x1d, 0x4f };
	uint8_t f12[62];

	config_defaults(&cfg);
	p5_options_default(&opt, &cfg);
	p5_pipe_init(p, &opt.pipe);
	for (int i = 0; i < 62; i++) {
		unsigned v;

		sscanf(f12_hex + 2 * i, "%2x", &v);
		f12[i] = (uint8_t)v;
	}
	p5_pipe_feature(p, f12, sizeof(f12), NULL);
	p5_pipe_feature(p, (const uint8_t *)f6, sizeof(f6), NULL);
}

/* Lag of the filtered position behind the raw one while x moves at 1 m/s. */
static void
filter_lag(void)
{
	static struct p5_pipe p;
	struct p5_sample out;
	double lag = 0, raw_err = 0;
	int n = 0;

	pipe_default(&p);
	for (long r = 0; r < (long)(1.5 * RATE); r++) {
		double t = (double)r / RATE;
		double x = t < 0.5 ? -0.25 : -0.25 + (t - 0.5);  /* still, then 1 m/s */
		uint8_t b[24];

		report_at(x, 0.05, 0.65, r, b);
		if (p5_pipe_report(&p, t, GLOVE_R, b, 24, &out, NULL) != GP_OK)
			continue;
		/* steady state: the last 0.5 s of the ramp */
		if (t >= 1.0) {
			lag += out.pos_raw[0] - out.s.pos[0];
			raw_err += out.pos_raw[0] - x;
			n++;
		}
	}
	if (n == 0) {
		printf("  filter lag: no samples\n");
		return;
	}
	printf("  1-euro filter (filter.* defaults: mincutoff 1 Hz, beta 5 s/m, dcutoff 1 Hz), "
	    "hand at 1 m/s, %.1f Hz reports:\n"
	    "    filtered position lags the raw one by %.1f mm = %.1f ms (raw vs truth %.1f mm)\n",
	    RATE, 1000 * lag / n, 1000 * lag / n, 1000 * raw_err / n);
}

static int
count_pipeline(long n)
{
	static struct p5_pipe p;
	static uint8_t ring[RING][24];
	struct p5_sample out;

	pipe_default(&p);
	for (long r = 0; r < RING; r++) {
		double a = 2 * 3.14159265358979 * (double)r / RING;

		report_at(0.1 * cos(a), 0.05 + 0.1 * sin(a), 0.65, r, ring[r]);
	}
	for (long i = 0; i < n; i++)
		p5_pipe_report(&p, (double)i / RATE, GLOVE_R, ring[i % RING], 24, &out, NULL);
	return 0;
}

/* --- the real source over hidapi-libusb ------------------------------------------------ */

struct usb_run {
	struct glove_sample g[2];
	int got[2];
	int n;                  /* reports this poll */
	char hex[8][49];
	double t_emit[8];
};

static void
on_emit(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct usb_run *u = ctx;
	size_t len;

	if (s->flags & GLOVE_DISCONNECTED)
		return;
	u->g[s->side] = *s;
	u->got[s->side] = 1;
	if (raw == NULL || (len = strlen(raw)) < 48 || u->n == 8)
		return;
	memcpy(u->hex[u->n], raw + len - 48, 48);
	u->hex[u->n][48] = '\0';
	u->t_emit[u->n++] = now_s();
}

static int
run_usb(double secs, const char *outpath)
{
	static struct gp_config cfg;
	struct p5_options opt;
	struct glove_source src;
	struct ctl_model *m;
	struct ctl_state *st;
	struct ctl_pose pose;
	struct ctl_view view;
	struct out_stream os;
	struct stream_opts so = { NULL, 1, NULL };
	struct gp_error err;
	struct usb_run u;
	struct sockaddr_in sa;
	socklen_t sl = sizeof(sa);
	char dir[1024], hostport[64];
	const struct timespec pause = { 0, 200000 };
	double t0, last, worst = 0;
	long slow = 0;          /* polls over 5 ms after the first (which opens the glove) */
	FILE *out = fopen(outpath, "w");
	int fd = socket(AF_INET, SOCK_DGRAM, 0);

	if (out == NULL || fd < 0)
		return 1;
	memset(&sa, 0, sizeof(sa));
	sa.sin_family = AF_INET;
	sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
	if (bind(fd, (struct sockaddr *)&sa, sizeof(sa)) != 0 ||
	    getsockname(fd, (struct sockaddr *)&sa, &sl) != 0)
		return 1;
	snprintf(hostport, sizeof(hostport), "127.0.0.1:%d", ntohs(sa.sin_port));
	so.vmc = hostport;
	config_defaults(&cfg);
	snprintf(cfg.p5_path[GLOVE_R], sizeof(cfg.p5_path[GLOVE_R]), "1-2:1.1");
	if (gp_datadir(dir, sizeof(dir)) != 0 || ctl_model_load(&m, &cfg, dir, &err) != GP_OK) {
		fprintf(stderr, "bench_p5: cannot load the character from the data directory\n");
		return 1;
	}
	st = ctl_state_new(m);
	p5_options_default(&opt, &cfg);
	if (p5_source_open_hid(&src, &opt, &err) != GP_OK ||
	    out_stream_open(&os, &so, ctl_model_skel(m), 0, &err) != GP_OK) {
		fprintf(stderr, "bench_p5: %s\n", err.msg);
		return 1;
	}
	memset(&u, 0, sizeof(u));
	t0 = last = now_s();
	while (now_s() - t0 < secs) {
		double t = now_s(), t_pose, t_sent, t_recv = 0;
		const struct glove_sample *g[2];
		char buf[65536];
		struct pollfd pf = { fd, POLLIN, 0 };

		u.n = 0;
		src.poll(&src, t - t0, on_emit, &u);
		if (now_s() - t > worst)
			worst = now_s() - t;
		if (now_s() - t > 0.005 && t > t0)
			slow++;
		if (u.n == 0) {
			nanosleep(&pause, NULL);
			continue;
		}
		g[0] = u.got[0] ? &u.g[0] : NULL;
		g[1] = u.got[1] ? &u.g[1] : NULL;
		ctl_step(m, st, g, t - last > 0.1 ? 0.1 : t - last, &pose, &view);
		t_pose = now_s();
		out_stream_frame(&os, t - t0, g, &pose, &view);
		t_sent = now_s();
		if (poll(&pf, 1, 20) == 1 && recv(fd, buf, sizeof(buf), 0) > 0)
			t_recv = now_s();
		while (recv(fd, buf, sizeof(buf), MSG_DONTWAIT) > 0)
			;
		last = t;
		for (int i = 0; i < u.n; i++)
			fprintf(out, "%s %.6f %.6f %.6f %.6f\n", u.hex[i], u.t_emit[i], t_pose, t_sent,
			    t_recv);
	}
	fprintf(out, "# polls over 5 ms after the first: %ld; longest poll %.1f ms\n", slow,
	    1000 * worst);
	out_stream_close(&os);
	src.close(&src);
	ctl_state_free(st);
	ctl_model_free(m);
	close(fd);
	return fclose(out) != 0;
}

static int
run_recv(double secs, const char *outpath, const char *portpath)
{
	struct sockaddr_in sa;
	socklen_t sl = sizeof(sa);
	int fd = socket(AF_INET, SOCK_DGRAM, 0);
	FILE *out = fopen(outpath, "w"), *pf;
	double t0 = now_s();
	char buf[65536];

	memset(&sa, 0, sizeof(sa));
	sa.sin_family = AF_INET;
	sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
	if (fd < 0 || out == NULL || bind(fd, (struct sockaddr *)&sa, sizeof(sa)) != 0 ||
	    getsockname(fd, (struct sockaddr *)&sa, &sl) != 0 || (pf = fopen(portpath, "w")) == NULL)
		return 1;
	fprintf(pf, "%d\n", ntohs(sa.sin_port));
	if (fclose(pf) != 0)
		return 1;
	while (now_s() - t0 < secs) {
		struct pollfd p = { fd, POLLIN, 0 };

		if (poll(&p, 1, 100) == 1 && recv(fd, buf, sizeof(buf), 0) > 0)
			fprintf(out, "%.6f\n", now_s());
	}
	close(fd);
	return fclose(out) != 0;
}

/* OSC: a string padded to 4 bytes, a big-endian float */
static size_t
osc_str(uint8_t *b, size_t at, const char *s)
{
	size_t n = strlen(s) + 1;

	memcpy(b + at, s, n);
	while (n % 4)
		b[at + n++] = 0;
	return at + n;
}

static size_t
osc_float(uint8_t *b, size_t at, float f)
{
	uint32_t u;

	memcpy(&u, &f, 4);
	b[at] = (uint8_t)(u >> 24), b[at + 1] = (uint8_t)(u >> 16);
	b[at + 2] = (uint8_t)(u >> 8), b[at + 3] = (uint8_t)u;
	return at + 4;
}

static int
run_vmc(double secs, int port, const char *portpath, const char *outpath)
{
	struct sockaddr_in sa, to;
	socklen_t sl = sizeof(sa);
	int fd = socket(AF_INET, SOCK_DGRAM, 0), tx = socket(AF_INET, SOCK_DGRAM, 0);
	FILE *out = fopen(outpath, "w"), *pf;
	char buf[65536];
	double t0, next;
	long k = 0;

	memset(&sa, 0, sizeof(sa));
	sa.sin_family = AF_INET;
	sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
	to = sa;
	to.sin_port = htons((uint16_t)port);
	if (fd < 0 || tx < 0 || out == NULL || bind(fd, (struct sockaddr *)&sa, sizeof(sa)) != 0 ||
	    getsockname(fd, (struct sockaddr *)&sa, &sl) != 0 || (pf = fopen(portpath, "w")) == NULL)
		return 1;
	fprintf(pf, "%d\n", ntohs(sa.sin_port));
	if (fclose(pf) != 0)
		return 1;
	/* live is up once its stream (idle steps) is heard: within 60 s, or fail */
	{
		struct pollfd p = { fd, POLLIN, 0 };

		if (poll(&p, 1, 60000) != 1)
			return 1;
	}
	t0 = next = now_s();
	while (now_s() - t0 < secs) {
		struct pollfd p = { fd, POLLIN, 0 };
		struct timespec ts;
		uint8_t m[128];
		size_t n = 0;
		double t = (double)k / 60.0, ts_send, wait;

		while (recv(fd, buf, sizeof(buf), MSG_DONTWAIT) > 0)
			;  /* what came before this send is not its answer */
		n = osc_str(m, n, "/VMC/Ext/Bone/Pos");
		n = osc_str(m, n, ",sfffffff");
		n = osc_str(m, n, "LeftHand");
		n = osc_float(m, n, (float)(-0.3 + 0.1 * cos(3 * t)));
		n = osc_float(m, n, (float)(1.2 + 0.1 * sin(3 * t)));
		n = osc_float(m, n, 0.25f);
		n = osc_float(m, n, 0), n = osc_float(m, n, 0), n = osc_float(m, n, 0);
		n = osc_float(m, n, 1);
		ts_send = now_s();
		if (sendto(tx, m, n, 0, (struct sockaddr *)&to, sizeof(to)) < 0)
			return 1;
		if (poll(&p, 1, 50) == 1 && recv(fd, buf, sizeof(buf), 0) > 0 && k >= 10)
			fprintf(out, "%.4f\n", (now_s() - ts_send) * 1000);
		k++;
		next += 1.0 / 60.0;
		wait = next - now_s();
		if (wait > 0) {
			ts.tv_sec = 0;
			ts.tv_nsec = (long)(wait * 1e9);
			nanosleep(&ts, NULL);
		}
	}
	close(fd);
	close(tx);
	return fclose(out) != 0;
}

int
main(int argc, char **argv)
{
	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		printf("pipeline\n");
		return 0;
	}
	if (argc == 4 && strcmp(argv[1], "--count") == 0 && strcmp(argv[3], "pipeline") == 0)
		return count_pipeline(atol(argv[2]));
	if (argc == 4 && strcmp(argv[1], "--usb") == 0)
		return run_usb(atof(argv[2]), argv[3]);
	if (argc == 5 && strcmp(argv[1], "--recv") == 0)
		return run_recv(atof(argv[2]), argv[3], argv[4]);
	if (argc == 6 && strcmp(argv[1], "--vmc") == 0)
		return run_vmc(atof(argv[2]), atoi(argv[3]), argv[4], argv[5]);
	if (argc != 1) {
		fprintf(stderr, "usage: bench_p5 [--usb SECONDS OUT | --recv SECONDS OUT PORTFILE | "
		    "--vmc SECONDS PORT PORTFILE OUT | --modes | --count N pipeline]\n");
		return 2;
	}
	filter_lag();
	return 0;
}
