/* SPDX-License-Identifier: MIT */
/* p5_source.c - struct glove_source for P5 gloves: enumeration every opt.rescan seconds
 * while a glove slot is free, open by path (interface 1), calibration from features 12, 6
 * and 9, reassembly, the pipeline, left/right assignment, and disconnects (read -1). */
#include "input/p5_source.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input/p5_chunk.h"

struct p5_glove {
	int open;
	void *dev;
	char path[P5_DEVPATH_MAX];
	int side;                        /* -1 until known */
	struct p5_pipe pipe;
	struct p5_chunk chunk;
	char feat[P5_RAW_TEXT_MAX];      /* feature reports read at open, hex, for recording */
	int feat_pending;                /* prefix them to the next raw text */
	unsigned prev_buttons;
	double last_t;                   /* time of the last report (or of the open) */
	int stalled;                     /* no report for P5_STALL_S since last_t */
	struct p5_counts n;
};

struct p5_src {
	struct p5_transport tr;
	struct p5_options opt;
	struct p5_glove g[P5_MAX_GLOVES];
	struct p5_sample last[2];
	int have_last[2];
	int lost[2];                     /* that side's glove went away: 1, or 2 when its
	                                  * tower is known to be unplugged */
	char remembered[2][P5_DEVPATH_MAX];  /* sides learned this session */
	double next_scan;
	int scanned;
	long presence;                   /* the towers' fingerprint at the last enumeration */
	struct p5_counts done[2];        /* counts of that side's gloves closed so far */
	double now;                      /* the last poll's clock, for status() */
	char note[192];                  /* the last open failure, for status() */
	int note_side;                   /* the side its path is for, -1 either */
	char note_path[P5_DEVPATH_MAX];  /* and the path */
	char status[2][256];
};

static int
other(int side)
{
	return side == GLOVE_L ? GLOVE_R : GLOVE_L;
}

static struct p5_glove *
glove_on_side(struct p5_src *s, int side)
{
	for (int i = 0; i < P5_MAX_GLOVES; i++)
		if (s->g[i].open && s->g[i].side == side)
			return &s->g[i];
	return NULL;
}

static void
glove_assign(struct p5_src *s, struct p5_glove *g, int side, int learned)
{
	g->side = side;
	s->lost[side] = 0;
	snprintf(s->remembered[side], sizeof(s->remembered[side]), "%s", g->path);
	if (learned && s->opt.on_side != NULL)
		s->opt.on_side(s->opt.on_side_ctx, side, g->path);
	/* two gloves: knowing one side names the other */
	for (int i = 0; i < P5_MAX_GLOVES; i++)
		if (s->g[i].open && &s->g[i] != g && s->g[i].side < 0)
			glove_assign(s, &s->g[i], other(side), 1);
}

/* Configured paths first, then what this session learned; a side already taken by
 * another open glove is not given twice. */
static int
side_for_path(struct p5_src *s, const char *path)
{
	const char *cand[4] = { s->opt.left_path, s->opt.right_path, s->remembered[0],
		s->remembered[1] };

	for (int i = 0; i < 4; i++) {
		int side = i % 2 == 0 ? GLOVE_L : GLOVE_R;

		if (cand[i][0] != '\0' && strcmp(cand[i], path) == 0 && glove_on_side(s, side) == NULL)
			return side;
	}
	return -1;
}

/* Read feature `id` into the pipeline; returns 0 or -1.  Longer replies are cut to the
 * documented length (padding), shorter ones rejected by the decoder. */
static int
glove_feature(struct p5_src *s, struct p5_glove *g, int id, size_t want)
{
	uint8_t buf[256];
	int n;
	size_t len;

	memset(buf, 0, sizeof(buf));
	buf[0] = (uint8_t)id;
	n = s->tr.get_feature(s->tr.ctx, g->dev, buf, sizeof(buf));
	if (n <= 0)
		return -1;
	len = (size_t)n > want ? want : (size_t)n;
	if (p5_pipe_feature(&g->pipe, buf, len, NULL) != GP_OK)
		return -1;
	len = strlen(g->feat);
	if (len + 2 * want + 2 < sizeof(g->feat)) {
		p5_hex_format(buf, want, g->feat + len);
		strcat(g->feat, " ");
	}
	return 0;
}

static void
glove_open(struct p5_src *s, struct p5_glove *g, const char *path, double now)
{
	static const uint8_t mouse_off[2] = { 5, 0xff };

	memset(g, 0, sizeof(*g));
	g->dev = s->tr.open(s->tr.ctx, path);
	if (g->dev == NULL) {
		/* libusb can list a tower a little after it is unplugged */
		s->note_side = side_for_path(s, path);
		snprintf(s->note_path, sizeof(s->note_path), "%.*s", (int)sizeof(s->note_path) - 1,
		    path);
		if (s->tr.present != NULL && s->tr.present(s->tr.ctx, path) == 0)
			snprintf(s->note, sizeof(s->note), "unplugged (%.60s)", path);
		else
			snprintf(s->note, sizeof(s->note), "cannot open %.60s: %.80s (see glovepup "
			    "devices)", path, s->tr.error(s->tr.ctx, NULL));
		return;
	}
	snprintf(g->path, sizeof(g->path), "%.*s", (int)sizeof(g->path) - 1, path);
	p5_pipe_init(&g->pipe, &s->opt.pipe);
	p5_chunk_init(&g->chunk);
	/* firmware is informative; feature 12 is the check that this is the data interface */
	(void)glove_feature(s, g, P5_ID_F9, P5_F9_LEN);
	if (glove_feature(s, g, P5_ID_F12, P5_F12_LEN) != 0) {
		s->note_side = side_for_path(s, path);
		snprintf(s->note, sizeof(s->note), "%.60s: feature report 12 failed: %.80s", path,
		    s->tr.error(s->tr.ctx, g->dev));
		s->tr.close(s->tr.ctx, g->dev);
		memset(g, 0, sizeof(*g));
		return;
	}
	/* without feature 6 the nominal head geometry stands */
	(void)glove_feature(s, g, P5_ID_F6, P5_F6_LEN);
	if (s->opt.mouse_mode == P5_MOUSE_OFF)
		(void)s->tr.send_feature(s->tr.ctx, g->dev, mouse_off, sizeof(mouse_off));
	g->feat_pending = 1;
	g->last_t = now;
	g->open = 1;
	g->side = -1;
	s->note[0] = '\0';
	{
		int side = side_for_path(s, path);

		if (side >= 0)
			glove_assign(s, g, side, 0);
		else
			for (int i = 0; i < P5_MAX_GLOVES; i++)
				if (&s->g[i] != g && s->g[i].open && s->g[i].side >= 0)
					glove_assign(s, g, other(s->g[i].side), 1);
	}
}

static void
src_scan(struct p5_src *s, double now)
{
	struct p5_devinfo list[P5_ENUM_MAX];
	int n = s->tr.enumerate(s->tr.ctx, list, P5_ENUM_MAX);

	for (int i = 0; i < n; i++) {
		int seen = 0, slot = -1;

		if (list[i].interface != P5_DATA_INTERFACE)
			continue;
		for (int j = 0; j < P5_MAX_GLOVES; j++) {
			seen |= s->g[j].open && strcmp(s->g[j].path, list[i].path) == 0;
			if (!s->g[j].open && slot < 0)
				slot = j;
		}
		if (!seen && slot >= 0)
			glove_open(s, &s->g[slot], list[i].path, now);
	}
}

/* Packets the reassembler threw away plus reports the decoder refused. */
static void
glove_count(struct p5_glove *g, struct p5_counts *c)
{
	*c = g->n;
	c->bad += g->chunk.rejected + g->chunk.resyncs;
}

static void
glove_retire(struct p5_src *s, struct p5_glove *g)
{
	struct p5_counts c;

	if (g->side < 0)
		return;
	glove_count(g, &c);
	s->done[g->side].reports += c.reports;
	s->done[g->side].bad += c.bad;
	s->done[g->side].stalls += c.stalls;
}

static int
glove_lost(struct p5_src *s, struct p5_glove *g, double now, glove_emit_fn emit, void *ctx)
{
	struct glove_sample gs;
	int side = g->side;

	glove_retire(s, g);
	s->tr.close(s->tr.ctx, g->dev);
	g->open = 0;
	g->dev = NULL;
	if (side < 0)
		return 0;
	s->lost[side] = 1;
	memset(&gs, 0, sizeof(gs));
	gs.side = side;
	gs.t = now;
	gs.flags = GLOVE_DISCONNECTED;
	emit(ctx, &gs, NULL);
	return 1;
}

/* A press (not a hold) of A names the left glove, B the right (when that side is free). */
static void
glove_learn_side(struct p5_src *s, struct p5_glove *g, unsigned buttons)
{
	unsigned pressed = buttons & ~g->prev_buttons;

	g->prev_buttons = buttons;
	if ((pressed & GLOVE_BTN_A) && glove_on_side(s, GLOVE_L) == NULL)
		glove_assign(s, g, GLOVE_L, 1);
	else if ((pressed & GLOVE_BTN_B) && glove_on_side(s, GLOVE_R) == NULL)
		glove_assign(s, g, GLOVE_R, 1);
}

static int
glove_report(struct p5_src *s, struct p5_glove *g, const uint8_t rep[P5_REPORT_LEN],
    double now, glove_emit_fn emit, void *ctx)
{
	char raw[P5_RAW_TEXT_MAX + 2 * P5_REPORT_LEN + 1];
	struct p5_sample smp;
	size_t len = 0;

	g->last_t = now;
	g->stalled = 0;
	if (p5_pipe_report(&g->pipe, now, g->side < 0 ? 0 : g->side, rep, P5_REPORT_LEN, &smp,
	    NULL) != GP_OK) {
		g->n.bad++;
		return 0;
	}
	g->n.reports++;
	if (g->side < 0) {
		glove_learn_side(s, g, smp.rep.buttons);
		if (g->side < 0)
			return 0;
		smp.s.side = g->side;
	}
	if (g->feat_pending) {
		len = strlen(g->feat);
		memcpy(raw, g->feat, len);
		g->feat_pending = 0;
	}
	p5_hex_format(rep, P5_REPORT_LEN, raw + len);
	s->last[g->side] = smp;
	s->have_last[g->side] = 1;
	emit(ctx, &smp.s, raw);
	return 1;
}

static int
glove_drain(struct p5_src *s, struct p5_glove *g, double now, glove_emit_fn emit, void *ctx)
{
	uint8_t buf[P5_MAX_REPORT], rep[P5_REPORT_LEN];
	int n = 0;

	for (int i = 0; i < P5_MAX_READS && g->open; i++) {
		int r = s->tr.read(s->tr.ctx, g->dev, buf, sizeof(buf));

		if (r == 0)
			break;
		if (r < 0)
			return n + glove_lost(s, g, now, emit, ctx);
		if (p5_chunk_feed(&g->chunk, buf, (size_t)r, rep)) {
			/* a report's time is its last packet's arrival, never before the glove's
			 * previous report nor after now */
			double at = s->tr.age != NULL ? now - s->tr.age(s->tr.ctx, g->dev) : now;

			if (!(at >= g->last_t))
				at = g->last_t;
			if (at > now)
				at = now;
			n += glove_report(s, g, rep, at, emit, ctx);
		}
	}
	/* an open glove that says nothing: a stalled endpoint or a glove switched off */
	if (g->open && !g->stalled && now - g->last_t >= P5_STALL_S) {
		g->stalled = 1;
		g->n.stalls++;
	}
	return n;
}

/* A glove lost by a failed read, or a tower that failed to open: unplugged when sysfs no
 * longer lists its tower (asked at the scans a change of the towers brings, never per
 * status call; the open may have failed just before sysfs let go of it). */
static void
src_check_lost(struct p5_src *s)
{
	if (s->note[0] != '\0' && s->note_path[0] != '\0' && s->tr.present != NULL &&
	    strncmp(s->note, "unplugged", 9) != 0 && s->tr.present(s->tr.ctx, s->note_path) == 0)
		snprintf(s->note, sizeof(s->note), "unplugged (%.60s)", s->note_path);
	for (int side = GLOVE_L; side <= GLOVE_R; side++) {
		int p;

		if (!s->lost[side] || s->remembered[side][0] == '\0' || s->tr.present == NULL)
			continue;
		p = s->tr.present(s->tr.ctx, s->remembered[side]);
		if (p >= 0)
			s->lost[side] = p == 0 ? 2 : 1;
	}
}

static int
src_poll(struct glove_source *src, double now, glove_emit_fn emit, void *ctx)
{
	struct p5_src *s = src->impl;
	int n = 0, free_slot = 0;

	s->now = now;
	/* before the rings are read: a packet that comes after this wakes the caller again */
	if (s->tr.wait_clear != NULL)
		s->tr.wait_clear(s->tr.ctx);
	for (int i = 0; i < P5_MAX_GLOVES; i++) {
		if (s->g[i].open)
			n += glove_drain(s, &s->g[i], now, emit, ctx);
		free_slot |= !s->g[i].open;
	}
	if (free_slot && (!s->scanned || now >= s->next_scan)) {
		int present = 0, open = 0;
		long fp = s->tr.presence != NULL ? s->tr.presence(s->tr.ctx, &present) : -1;

		for (int i = 0; i < P5_MAX_GLOVES; i++)
			open += s->g[i].open;
		/* hid_enumerate opens every tower to read its strings, which stalls this poll
		 * for milliseconds to seconds: only when something changed or failed */
		if (fp < 0 || !s->scanned || fp != s->presence || present > open) {
			src_scan(s, now);
			src_check_lost(s);
		}
		s->presence = fp;
		s->scanned = 1;
		s->next_scan = now + s->opt.rescan;
	}
	return n;
}

static const char *
src_status(struct glove_source *src, int side)
{
	struct p5_src *s = src->impl;
	struct p5_glove *g;
	char *buf;

	if (side != GLOVE_L && side != GLOVE_R)
		return "no such glove";
	buf = s->status[side];
	if ((g = glove_on_side(s, side)) != NULL) {
		struct p5_counts c;

		glove_count(g, &c);
		/* short: the TUI's glove header shows 19 characters */
		if (g->stalled)
			snprintf(buf, sizeof(s->status[0]), "no data for %.1f s", s->now - g->last_t);
		else if (c.bad > 0)
			snprintf(buf, sizeof(s->status[0]), "%.0f Hz, %lu bad pkts",
			    (double)g->pipe.rate, c.bad);
		else if (g->pipe.rate > 0)
			snprintf(buf, sizeof(s->status[0]), "connected, %.0f Hz", (double)g->pipe.rate);
		else
			snprintf(buf, sizeof(s->status[0]), "connected, measuring rate");
		return buf;
	}
	for (int i = 0; i < P5_MAX_GLOVES; i++)
		if (s->g[i].open && s->g[i].side < 0) {
			char tmp[sizeof(s->status[0])];

			snprintf(tmp, sizeof(tmp),
			    "glove at %.180s: press A on the left glove (B: right)", s->g[i].path);
			memcpy(buf, tmp, sizeof(tmp));
			return buf;
		}
	if (s->note[0] != '\0' && (s->note_side < 0 || s->note_side == side))
		snprintf(buf, sizeof(s->status[0]), "%.200s; rescanning", s->note);
	else
		snprintf(buf, sizeof(s->status[0]), "%s", s->lost[side] == 2 ?
		    "unplugged, rescanning" : s->lost[side] ? "disconnected, rescanning" :
		    "no glove, rescanning");
	return buf;
}

static void
src_close(struct glove_source *src)
{
	struct p5_src *s = src->impl;

	if (s == NULL)
		return;
	for (int i = 0; i < P5_MAX_GLOVES; i++)
		if (s->g[i].open)
			s->tr.close(s->tr.ctx, s->g[i].dev);
	if (s->tr.fini != NULL)
		s->tr.fini(s->tr.ctx);
	free(s);
	src->impl = NULL;
}

static int
src_wait_fd(struct glove_source *src)
{
	struct p5_src *s = src->impl;

	return s->tr.wait_fd != NULL ? s->tr.wait_fd(s->tr.ctx) : -1;
}

int
p5_source_open(struct glove_source *src, const struct p5_transport *tr,
    const struct p5_options *opt, struct gp_error *err)
{
	struct p5_src *s = calloc(1, sizeof(*s));

	memset(src, 0, sizeof(*src));
	if (s == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	s->tr = *tr;
	s->opt = *opt;
	if (!(s->opt.rescan > 0))
		s->opt.rescan = 1.5f;
	src->kind = "p5";
	src->impl = s;
	src->poll = src_poll;
	src->wait_fd = src_wait_fd;
	src->status = src_status;
	src->close = src_close;
	return GP_OK;
}

int
p5_source_last(struct glove_source *src, int side, struct p5_sample *out)
{
	struct p5_src *s = src->impl;

	if ((side != GLOVE_L && side != GLOVE_R) || !s->have_last[side])
		return 0;
	*out = s->last[side];
	return 1;
}

int
p5_source_counts(struct glove_source *src, int side, struct p5_counts *out)
{
	struct p5_src *s = src->impl;
	struct p5_glove *g;

	if (side != GLOVE_L && side != GLOVE_R)
		return 0;
	*out = s->done[side];
	if ((g = glove_on_side(s, side)) != NULL) {
		struct p5_counts c;

		glove_count(g, &c);
		out->reports += c.reports;
		out->bad += c.bad;
		out->stalls += c.stalls;
	}
	return out->reports > 0 || out->bad > 0 || out->stalls > 0 || g != NULL;
}

int
p5_source_glove(struct glove_source *src, int i, const char **path, int *side)
{
	struct p5_src *s = src->impl;

	if (i < 0 || i >= P5_MAX_GLOVES || !s->g[i].open)
		return 0;
	*path = s->g[i].path;
	*side = s->g[i].side;
	return 1;
}

int
p5_source_count(struct glove_source *src)
{
	const char *path;
	int side, n = 0;

	for (int i = 0; i < P5_MAX_GLOVES; i++)
		n += p5_source_glove(src, i, &path, &side);
	return n;
}
