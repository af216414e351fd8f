/* SPDX-License-Identifier: MIT */
/* p5_pipe.c - one glove's report-to-sample pipeline (see p5_pipe.h) and raw-line replay.
 * Lost tracking holds the last filtered pose and says so in the flags: the control core
 * never sees a jump to zero. */
#include "input/p5_pipe.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void
p5_options_default(struct p5_options *o, const struct gp_config *cfg)
{
	struct one_euro_param f = { 1.0f, 0.5f, 1.0f };

	memset(o, 0, sizeof(*o));
	o->mouse_mode = P5_MOUSE_OFF;
	o->rescan = 1.5f;
	o->pipe.head_order = P5_HEADS_LOWER_FIRST;
	o->pipe.outlier_rel = P5_OUTLIER_REL;
	if (cfg != NULL) {
		snprintf(o->left_path, sizeof(o->left_path), "%s", cfg->p5_path[GLOVE_L]);
		snprintf(o->right_path, sizeof(o->right_path), "%s", cfg->p5_path[GLOVE_R]);
		o->mouse_mode = cfg->p5_mouse_mode == CFG_MOUSE_KEEP ? P5_MOUSE_KEEP :
		    P5_MOUSE_OFF;
		o->rescan = cfg->p5_rescan;
		o->pipe.outlier_rel = cfg->p5_outlier;
		o->pipe.head_order = cfg->p5_head_order == CFG_HEADS_UPPER_FIRST ?
		    P5_HEADS_UPPER_FIRST : P5_HEADS_LOWER_FIRST;
		f.mincutoff = cfg->filter_mincutoff;
		f.beta = cfg->filter_beta;
		f.dcutoff = cfg->filter_dcutoff;
	}
	o->pipe.pos = o->pipe.ori = o->pipe.bend = f;
}

void
p5_pipe_init(struct p5_pipe *p, const struct p5_pipe_param *par)
{
	memset(p, 0, sizeof(*p));
	p->par = *par;
	p5_calib_default(&p->calib);
	p->fw_major = p->fw_minor = -1;
	glm_quat_identity(p->q_hold);
	glm_quat_identity(p->out_q);
	for (int i = 0; i < 3; i++)
		one_euro_reset(&p->fpos[i]);
	for (int i = 0; i < 4; i++)
		one_euro_reset(&p->fori[i]);
	for (int i = 0; i < FINGER_COUNT; i++)
		one_euro_reset(&p->fbend[i]);
}

int
p5_pipe_feature(struct p5_pipe *p, const uint8_t *b, size_t n, struct gp_error *err)
{
	struct p5_report r;
	int rc = p5_decode(b, n, &r, err);

	if (rc != GP_OK)
		return rc;
	switch (r.id) {
	case P5_ID_F6:
		p5_calib_apply_f6(&p->calib, &r.u.f6, p->par.head_order);
		return GP_OK;
	case P5_ID_F9:
		p->fw_major = r.u.f9.major;
		p->fw_minor = r.u.f9.minor;
		return GP_OK;
	case P5_ID_F12:
		p5_calib_apply_f12(&p->calib, &r.u.f12);
		return GP_OK;
	default:
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0,
		    "report %d is not a feature report (6, 9 or 12)", r.id);
	}
}

static void
pipe_unwrap(struct p5_pipe *p, const struct p5_report1 *r, int led[P5_SLOTS],
    int raw[P5_SLOTS][3])
{
	for (int s = 0; s < P5_SLOTS; s++) {
		const struct p5_slot *sl = &r->slot[s];
		int l = sl->led, v[3] = { sl->v2, sl->v1, sl->h };
		/* a value seen long ago says nothing about the wrap now */
		int fresh = l >= 0 && p->prev_seq[l] != 0 && p->seq + 1 - p->prev_seq[l] <= P5_UNWRAP_AGE;

		led[s] = l;
		for (int a = 0; a < 3; a++) {
			raw[s][a] = fresh ? p5_unwrap(p->prev[l][a], v[a]) : v[a];
			if (l >= 0)
				p->prev[l][a] = raw[s][a];
		}
		if (l >= 0)
			p->prev_seq[l] = p->seq + 1;
	}
}

/* dt for the filters: reports drained in one poll share a timestamp, so a zero step
 * stands for one report period. */
static double
pipe_dt(struct p5_pipe *p, double t)
{
	double period = 1.0 / (p->rate > 0 ? p->rate : P5_NOMINAL_HZ);
	double dt = p->have_t ? t - p->t_prev : period;

	if (dt < 0.25 * period)
		dt = period;
	if (!p->have_t || t > p->t_prev)
		p->t_prev = t;
	p->have_t = 1;
	return dt;
}

static void
pipe_rate(struct p5_pipe *p, double t)
{
	if (p->win_n == 0)
		p->win_t0 = t;
	p->win_n++;
	if (t - p->win_t0 >= 1.0) {
		p->rate = (float)((double)(p->win_n - 1) / (t - p->win_t0));
		p->win_t0 = t;
		p->win_n = 1;
	}
}

static void
pipe_filter_pose(struct p5_pipe *p, const struct p5_pose *po, double dt)
{
	const struct p5_pipe_param *k = &p->par;

	if (po->have_pos)
		for (int a = 0; a < 3; a++)
			p->out_pos[a] = (float)one_euro_step(&p->fpos[a], &k->pos, po->pos[a], dt);
	if (po->have_ori) {
		versor q;

		/* q and -q are one rotation: stay in the filtered value's hemisphere so the
		 * components move continuously */
		glm_vec4_copy((float *)po->q, q);
		if (glm_vec4_dot(q, p->out_q) < 0)
			glm_vec4_negate(q);
		for (int a = 0; a < 4; a++)
			p->out_q[a] = (float)one_euro_step(&p->fori[a], &k->ori, q[a], dt);
		glm_quat_normalize(p->out_q);
		p5_ypr_from_quat(p->out_q, p->out_ypr);
	}
}

int
p5_pipe_report(struct p5_pipe *p, double t, int side, const uint8_t *b, size_t n,
    struct p5_sample *out, struct gp_error *err)
{
	int led[P5_SLOTS], raw[P5_SLOTS][3];
	double dt;
	int rc;

	memset(out, 0, sizeof(*out));
	rc = p5_decode_report1(b, n, &out->rep, err);
	if (rc != GP_OK)
		return rc;
	pipe_unwrap(p, &out->rep, led, raw);
	memcpy(out->unwrapped, raw, sizeof(raw));
	p5_solve(&p->calib, led, raw, p->have_q ? p->q_hold : NULL, p->par.outlier_rel,
	    &out->pose);
	if (out->pose.have_ori) {
		glm_vec4_copy(out->pose.q_t, p->q_hold);
		p->have_q = 1;
	}
	pipe_rate(p, t);
	dt = pipe_dt(p, t);
	pipe_filter_pose(p, &out->pose, dt);
	for (int f = 0; f < FINGER_COUNT; f++) {
		out->bend_raw[f] = (float)out->rep.finger[f] / 63.0f;
		out->s.bend[f] = (float)one_euro_step(&p->fbend[f], &p->par.bend,
		    out->bend_raw[f], dt);
		out->s.bend[f] = fminf(1.0f, fmaxf(0.0f, out->s.bend[f]));
	}
	glm_vec3_copy(out->pose.pos, out->pos_raw);
	memcpy(out->ypr_raw, out->pose.ypr, sizeof(out->ypr_raw));
	memcpy(out->s.pos, p->out_pos, sizeof(out->s.pos));
	memcpy(out->s.ypr, p->out_ypr, sizeof(out->s.ypr));
	out->s.side = side;
	out->s.t = t;
	out->s.buttons = out->rep.buttons & 7u;
	out->s.flags = !out->pose.have_pos ? GLOVE_POS_LOST | GLOVE_ORI_LOST
	    : !out->pose.have_ori ? GLOVE_ORI_LOST : GLOVE_TRACKED;
	out->seq = ++p->seq;
	out->rate = p->rate;
	return GP_OK;
}

void
p5_replay_init(struct p5_replay *r, const struct p5_pipe_param *par)
{
	p5_pipe_init(&r->pipe[0], par);
	p5_pipe_init(&r->pipe[1], par);
}

int
p5_replay_raw(struct p5_replay *r, double t, int side, const char *text, size_t len,
    struct p5_sample *out, struct gp_error *err)
{
	uint8_t b[P5_MAX_REPORT];
	size_t i = 0, n;
	int got = 0, ntok = 0;

	if (side != GLOVE_L && side != GLOVE_R)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "side must be L or R");
	while (i < len) {
		size_t start, end;
		int rc;

		while (i < len && (text[i] == ' ' || text[i] == '\t'))
			i++;
		if (i == len)
			break;
		start = i;
		while (i < len && text[i] != ' ' && text[i] != '\t')
			i++;
		end = i;
		ntok++;
		rc = p5_hex_parse(text + start, end - start, b, sizeof(b), &n, err);
		if (rc == GP_OK)
			rc = b[0] == P5_ID_INPUT && n == P5_REPORT_LEN
			    ? p5_pipe_report(&r->pipe[side], t, side, b, n, out, err)
			    : p5_pipe_feature(&r->pipe[side], b, n, err);
		if (rc != GP_OK) {
			if (err != NULL)
				err->col = (int)start + (err->col > 0 ? err->col : 1);
			return GP_EPARSE;
		}
		got |= b[0] == P5_ID_INPUT;
	}
	if (ntok == 0)
		return gp_error_set(err, GP_EPARSE, NULL, 0, 1, "no P5 report on the line");
	return got;
}
