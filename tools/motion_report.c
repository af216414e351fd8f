/* SPDX-License-Identifier: MIT */
/* motion_report.c - the motion-quality report (`make motion-report`, also the end of `make
 * bench`): replays each trace in-process through the path of `glovepup replay --headless`
 * (cmd/run.c) and prints, per trace and overall, the metrics of core/motion_quality.h.
 *   usage: motion_report TRACE...
 * Exit status 0, or 2 when a trace could not be replayed (its error is on stderr, naming the
 * file and line) or on a usage error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/run.h"
#include "core/format/bvh.h"
#include "motion_quality.h"

/* The limb metrics of one trace (motion_quality.h, "limb metrics"). */
struct limb_row {
	struct mq_limb_body body;
	struct mq_limb_acc acc;
	char jump_j[SKEL_NAME_MAX], pop_j[SKEL_NAME_MAX], turn_j[SKEL_NAME_MAX];
};
/* Gait figures of the steady walk in a replay: frames of a cyclic clip after its first
 * cycle (the start's blend left out), at most GAIT_MAX of them. */
#define GAIT_MAX 3600

struct row {
	const char *path;
	int ok;
	struct mq_stats st;
	int com;                     /* the mass table resolved */
	int gait;                    /* the gait figures were measured */
	struct mq_gait g;
	char slide_j[SKEL_NAME_MAX], lowest_j[SKEL_NAME_MAX], step_j[SKEL_NAME_MAX];
	struct limb_row limb;
};

static const char *
base(const char *path)
{
	const char *s = strrchr(path, '/');

	return s != NULL ? s + 1 : path;
}

static void
joint_name(const struct skel *sk, int j, char *out)
{
	snprintf(out, SKEL_NAME_MAX, "%s", j >= 0 && j < sk->n ? sk->name[j] : "-");
}

static void
limb_names(struct limb_row *l, const struct skel *sk)
{
	joint_name(sk, l->acc.st.jump.joint, l->jump_j);
	joint_name(sk, l->acc.st.pop.joint, l->pop_j);
	joint_name(sk, l->acc.st.turn.joint, l->turn_j);
}

/* Replay one trace into *w.  0, or 2 after printing the error. */
static int
measure(const char *path, struct row *w, char *config, size_t nconfig)
{
	static struct run r; /* the pose and view are large: keep them off the stack */
	struct gp_error err;
	struct mq_body body;
	struct mq_acc acc;
	char msg[600];
	const struct skel *sk;

	memset(w, 0, sizeof(*w));
	w->path = path;
	if (run_open(&r, path, NULL, 0, 0, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motion_report: %s\n", msg);
		return 2;
	}
	sk = ctl_model_skel(r.model);
	if (mq_body_init(&body, sk, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motion_report: %s: %s\n", path, msg);
		run_close(&r);
		return 2;
	}
	if (config[0] == '\0')
		snprintf(config, nconfig, "%s", r.cfg.source[0] != '\0' ? r.cfg.source :
		    "built-in defaults");
	if (mq_limb_init(&w->limb.body, sk, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motion_report: %s: %s\n", path, msg);
		run_close(&r);
		return 2;
	}
	mq_begin(&acc);
	mq_limb_begin(&w->limb.acc);
	{
		static vec3 walk[GAIT_MAX * CTL_MAX_NODES];
		int nw = 0, done = 0;

		while (run_frame(&r)) {
			mq_frame(&acc, &body, run_time(&r), r.rp.dt, r.rp.glove, &r.pose, &r.view);
			mq_limb_frame(&w->limb.acc, &body, &w->limb.body, run_time(&r), r.rp.glove,
			    &r.pose, &r.view);
			if (r.view.family == CTL_MOTION && r.view.motion >= 0 &&
			    r.cfg.motion[r.view.motion].cyclic && r.view.cycle >= 1 &&
			    !r.view.stopping && !r.view.turn && nw < GAIT_MAX && !done)
				memcpy(walk[nw++ * sk->n], r.pose.wpos, (size_t)sk->n * sizeof(vec3));
			else if (nw > 0)
				done = 1; /* the first steady stretch only */
		}
		w->gait = nw > 0 && mq_gait(sk, (const vec3 *)walk, nw, r.rp.dt, &w->g, &err) == 0;
	}
	limb_names(&w->limb, sk);
	w->ok = 1;
	w->st = acc.st;
	w->com = body.nseg > 0;
	if (!w->com)
		fprintf(stderr, "motion_report: %s: no centre of mass (the character has no joint "
		    "named %s)\n", path, body.com_missing);
	joint_name(sk, acc.st.slide.joint, w->slide_j);
	joint_name(sk, acc.st.lowest.joint, w->lowest_j);
	joint_name(sk, acc.st.step.joint, w->step_j);
	run_close(&r);
	return 0;
}

static void
header(int ntraces, const char *config)
{
	printf("motion-quality report: %d trace%s, replayed as by `glovepup replay --headless`\n"
	    "configuration: %s, then each trace's @config lines\n"
	    "  a foot point (ankle, ball *ToeBase, toe tip) is low within %.3f m of its rest\n"
	    "  height.  A foot is planted from a frame where its ball or ankle is low and that\n"
	    "  point (the ball if low) moves slower than %.2f m/s horizontally, until neither is\n"
	    "  low.  Its ball is anchored from the first planted frame on which the ball is low\n"
	    "  and no hand drives the leg (again after each release or touch-down).\n"
	    "  slide   largest horizontal distance of a ball from its anchor, both feet\n"
	    "  lowest  smallest y of either foot's ankle, ball and toe tip (End Site), any frame\n"
	    "  step    largest move of any joint between two frames while both gloves' samples\n"
	    "          are unchanged (time stamps aside; an absent glove stays absent); frames\n"
	    "          where a clip plays (control=motion) are left out; still = frames measured\n"
	    "  com     share of frames whose centre of mass (Winter's segment table) is within\n"
	    "          %.2f m horizontally of the support polygon, the convex hull of the\n"
	    "          planted feet's low points; frames with no planted foot are excluded\n"
	    "          (no-foot column)\n\n", ntraces, ntraces == 1 ? "" : "s", config,
	    MQ_PLANT_DH, MQ_PLANT_V, MQ_COM_NEAR);
	printf("%-28s %6s  %7s %6s  %7s %6s %-16s %5s %7s %6s %-16s %6s %7s\n", "trace",
	    "frames", "slide m", "at s", "lowest", "at s", "point", "still", "step m", "at s",
	    "joint", "com", "no-foot");
}

/* The balance and walk table (issue 27): waist control's centre of mass, flight in walks. */
static void
body_header(void)
{
	printf("\n  waist   control=waist frames: share whose centre of mass is within %.2f m of\n"
	    "          the support polygon, and the largest distance outside it (at s)\n"
	    "  flight  cyclic-clip (walk) frames on which no foot point of either foot is\n"
	    "          low: the longest run, in seconds, and the frames in all\n\n", MQ_COM_NEAR);
	printf("%-28s %6s %6s %7s %6s  %6s %7s %6s %6s\n", "trace", "waist", "near",
	    "worst m", "at s", "walk", "fl s", "at s", "fl fr");
}

static void
body_row(const char *name, const struct mq_stats *st, int com)
{
	printf("%-28s %6ld ", name, st->waist_frames);
	if (com && st->waist_frames > 0)
		printf("%5.1f%% %7.3f %6.2f  ", 100.0 * (double)st->waist_near /
		    (double)st->waist_frames, st->waist_com.v, st->waist_com.t);
	else
		printf("%6s %7s %6s  ", "-", "-", "-");
	printf("%6ld ", st->walk_frames);
	if (st->walk_frames > 0)
		printf("%7.3f %6.2f %6ld\n", st->flight.v, st->flight.t, st->flight_frames);
	else
		printf("%7s %6s %6s\n", "-", "-", "-");
}

/* The gait table: issue 27 item 10, each figure beside the motion capture's. */
static void
gait_header(void)
{
	printf("\n  gait    the steady walk (a cyclic clip after its first cycle, straight on, its\n"
	    "          first such stretch), measured like motion capture (core/motion_quality.h\n"
	    "          mq_gait): least knee flexion in stance (deg), double support (%%), toe\n"
	    "          clearance mid-swing (m), stride (leg lengths), cadence (steps/min)\n"
	    "  targets issue 27's motion-capture figures, each within 25%%: knee 13, double\n"
	    "          support 12, toe 0.015, stride 1.48, cadence 107\n\n");
	printf("%-28s %5s %6s %7s %7s %7s %5s\n", "trace", "knee", "dbl %", "toe m", "stride",
	    "cadence", "steps");
}

static void
gait_row(const char *name, const struct mq_gait *g)
{
	printf("%-28s %5.1f %6.1f %7.3f %7.2f %7.1f %5d\n", name, g->knee_min, g->double_pct,
	    g->toe_clear, g->stride_legs, g->cadence, g->strikes);
}

/* One motion-capture walk's gait figures: 0, or 2 with a message on stderr. */
static int
gait_file(const char *path, struct mq_gait *g)
{
	struct bvh b;
	struct gp_error err;
	char msg[600];
	vec3 *w;
	versor lrot[CTL_MAX_NODES], wr[CTL_MAX_NODES];
	vec3 lpos[CTL_MAX_NODES], wp[CTL_MAX_NODES];
	int rc;

	if (bvh_load(path, NULL, &b, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motion_report: %s\n", msg);
		return 2;
	}
	if (b.skel.n > CTL_MAX_NODES || (w = calloc((size_t)b.nframes * (size_t)b.skel.n,
	    sizeof(vec3))) == NULL) {
		fprintf(stderr, "motion_report: %s: too large\n", path);
		bvh_free(&b);
		return 2;
	}
	for (int f = 0; f < b.nframes; f++) {
		memcpy(lrot, &b.rot[(size_t)f * b.skel.n], (size_t)b.skel.n * sizeof(versor));
		memcpy(lpos, &b.pos[(size_t)f * b.skel.n], (size_t)b.skel.n * sizeof(vec3));
		skel_fk(&b.skel, 0, lrot, lpos, wr, wp);
		memcpy(w[(size_t)f * b.skel.n], wp, (size_t)b.skel.n * sizeof(vec3));
	}
	rc = mq_gait(&b.skel, (const vec3 *)w, b.nframes, b.frame_time, g, &err);
	if (rc != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "motion_report: %s: %s\n", path, msg);
	}
	free(w);
	bvh_free(&b);
	return rc != 0 ? 2 : 0;
}

/* --gait FILE.bvh...: the same figures for motion capture alone. */
static int
gait_files(int n, char **paths)
{
	int status = 0;

	gait_header();
	for (int i = 0; i < n; i++) {
		struct mq_gait g;

		if (gait_file(paths[i], &g) != 0)
			status = 2;
		else
			gait_row(base(paths[i]), &g);
	}
	return status;
}

static void
print_row(const char *name, const struct mq_stats *st, int com, const char *lj,
    const char *tj)
{
	printf("%-28s %6ld  ", name, st->frames);
	if (st->slide.joint >= 0)
		printf("%7.3f %6.2f  ", st->slide.v, st->slide.t);
	else
		printf("%7s %6s  ", "-", "-");
	printf("%7.3f %6.2f %-16s %5ld ", st->lowest.v, st->lowest.t, lj, st->still);
	if (st->still > 0)
		printf("%7.3f %6.2f %-16s ", st->step.v, st->step.t, tj);
	else
		printf("%7s %6s %-16s ", "-", "-", "-");
	if (com && st->planted_frames > 0)
		printf("%5.1f%% %7ld\n", 100.0 * (double)st->com_near / (double)st->planted_frames,
		    st->com_excluded);
	else
		printf("%6s %7ld\n", "-", st->com_excluded);
}

static void
limb_header(void)
{
	printf("\nlimbs (issue 27)\n"
	    "  jump    largest move of any joint between two frames while every tracked glove\n"
	    "          moves at most %.3f m a frame and no clip plays; slow = frames measured\n"
	    "  pop     largest change of a joint's per-frame move, |p - 2 p' + p''|, any frame\n"
	    "  elbow, knee  smallest angle at the elbow and the knee, degrees (180 straight)\n"
	    "  turn    largest per-frame rotation of a hand or a foot on a slow frame (as for\n"
	    "          jump) within %.1f s after a mode switch (a hand's mode, the control\n"
	    "          family, active_leg, or a limb's being driven by a hand)\n"
	    "  skate   largest horizontal travel of a ball while it stays low (within %.3f m of\n"
	    "          its rest height), whatever drives the foot\n\n",
	    MQ_SLOW_HAND, MQ_SWITCH_WINDOW, MQ_PLANT_DH);
	printf("%-28s %5s %7s %6s %-14s %7s %6s %-14s %6s %6s %6s %6s %6s %-12s %6s %6s\n",
	    "trace", "slow", "jump m", "at s", "joint", "pop m", "at s", "joint", "elbow", "at s",
	    "knee", "at s", "turn", "joint", "at s", "skate");
}

static void
limb_print(const char *name, const struct mq_limb_stats *st, const char *jj,
    const char *pj, const char *tj)
{
	printf("%-28s %5ld ", name, st->slow);
	if (st->jump.joint >= 0)
		printf("%7.3f %6.2f %-14s ", st->jump.v, st->jump.t, jj);
	else
		printf("%7s %6s %-14s ", "-", "-", "-");
	if (st->pop.joint >= 0)
		printf("%7.3f %6.2f %-14s ", st->pop.v, st->pop.t, pj);
	else
		printf("%7s %6s %-14s ", "-", "-", "-");
	printf("%6.1f %6.2f %6.1f %6.2f ", st->elbow.v, st->elbow.t, st->knee.v, st->knee.t);
	if (st->turn.joint >= 0)
		printf("%6.1f %-12s %6.2f ", st->turn.v, tj, st->turn.t);
	else
		printf("%6s %-12s %6s ", "-", "-", "-");
	if (st->skate.joint >= 0)
		printf("%6.3f\n", st->skate.v);
	else
		printf("%6s\n", "-");
}

/* The limb table: one row per trace and the worst over all. */
static void
limb_table(const struct row *rows, int n)
{
	struct mq_limb_stats total;
	int good = 0;

	limb_header();
	memset(&total, 0, sizeof(total));
	for (int i = 0; i < n; i++) {
		const struct row *w = &rows[i];

		if (!w->ok)
			continue;
		limb_print(base(w->path), &w->limb.acc.st, w->limb.jump_j, w->limb.pop_j,
		    w->limb.turn_j);
		mq_limb_merge(&total, &w->limb.acc.st, i);
		good++;
	}
	if (good > 0) {
		char label[64];

		snprintf(label, sizeof(label), "all (%d trace%s)", good, good == 1 ? "" : "s");
		printf("\n");
		limb_print(label, &total, rows[total.jump.joint >= 0 ? total.jump.tag : 0].limb.jump_j,
		    rows[total.pop.joint >= 0 ? total.pop.tag : 0].limb.pop_j,
		    rows[total.turn.joint >= 0 ? total.turn.tag : 0].limb.turn_j);
		if (total.jump.joint >= 0)
			printf("  largest jump    %.3f m  %s at %.2f s (%s)\n", total.jump.v,
			    base(rows[total.jump.tag].path), total.jump.t,
			    rows[total.jump.tag].limb.jump_j);
		printf("  smallest elbow  %.1f deg  %s at %.2f s\n", total.elbow.v,
		    base(rows[total.elbow.tag].path), total.elbow.t);
		printf("  smallest knee   %.1f deg  %s at %.2f s\n", total.knee.v,
		    base(rows[total.knee.tag].path), total.knee.t);
		if (total.turn.joint >= 0)
			printf("  largest turn    %.1f deg  %s at %.2f s (%s)\n", total.turn.v,
			    base(rows[total.turn.tag].path), total.turn.t,
			    rows[total.turn.tag].limb.turn_j);
		if (total.skate.joint >= 0)
			printf("  largest skate   %.3f m  %s at %.2f s\n", total.skate.v,
			    base(rows[total.skate.tag].path), total.skate.t);
	}
}

int
main(int argc, char **argv)
{
	struct row *rows;
	struct mq_stats total;
	struct mq_gait ref;
	char config[CFG_PATH_MAX + 32] = "";
	const char *ref_path = NULL;
	int n, status = 0, good = 0, com = 1, ref_ok = 0;
	char label[64];

	if (argc < 2 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
		fprintf(argc < 2 ? stderr : stdout, "usage: motion_report [--gait-ref FILE.bvh] "
		    "TRACE...\n"
		    "       motion_report --gait FILE.bvh...\n"
		    "Replay each trace (glovepup-trace(5)) and print its motion-quality metrics,\n"
		    "the gait figures of its walk beside those of the motion-capture walk given\n"
		    "with --gait-ref; with --gait, the gait figures of motion-capture walks.\n");
		return argc < 2 ? 2 : 0;
	}
	if (strcmp(argv[1], "--gait") == 0)
		return gait_files(argc - 2, argv + 2);
	if (strcmp(argv[1], "--gait-ref") == 0) {
		if (argc < 4) {
			fprintf(stderr, "motion_report: --gait-ref needs a file and a trace\n");
			return 2;
		}
		ref_path = argv[2];
		argv += 2;
		argc -= 2;
		if (gait_file(ref_path, &ref) != 0)
			status = 2;
		else
			ref_ok = 1;
	}
	n = argc - 1;
	rows = calloc((size_t)n, sizeof(*rows));
	if (rows == NULL) {
		fprintf(stderr, "motion_report: out of memory\n");
		return 1;
	}
	for (int i = 0; i < n; i++)
		if (measure(argv[i + 1], &rows[i], config, sizeof(config)) != 0)
			status = 2;
	header(n, config[0] != '\0' ? config : "none read");
	memset(&total, 0, sizeof(total));
	for (int i = 0; i < n; i++) {
		struct row *w = &rows[i];

		if (!w->ok) {
			printf("%-28s  not replayed (see the error above)\n", base(w->path));
			continue;
		}
		print_row(base(w->path), &w->st, w->com, w->lowest_j, w->step_j);
		mq_merge(&total, &w->st, i);
		com &= w->com;
		good++;
	}
	if (good > 0) {
		const struct row *s = &rows[total.slide.tag], *l = &rows[total.lowest.tag];
		const struct row *t = &rows[total.step.tag];

		snprintf(label, sizeof(label), "all (%d trace%s)", good, good == 1 ? "" : "s");
		printf("\n");
		print_row(label, &total, com, l->lowest_j, t->step_j);
		if (total.slide.joint >= 0)
			printf("  largest slide   %.3f m  %s at %.2f s (%s)\n", total.slide.v,
			    base(s->path), total.slide.t, s->slide_j);
		printf("  lowest point    %.3f m  %s at %.2f s (%s)\n", total.lowest.v,
		    base(l->path), total.lowest.t, l->lowest_j);
		if (total.still > 0)
			printf("  largest step    %.3f m  %s at %.2f s (%s)\n", total.step.v,
			    base(t->path), total.step.t, t->step_j);
		if (com && total.planted_frames > 0)
			printf("  com near        %.1f%% of %ld frames with a planted foot; %ld "
			    "frames with none excluded\n",
			    100.0 * (double)total.com_near / (double)total.planted_frames,
			    total.planted_frames, total.com_excluded);
		body_header();
		for (int i = 0; i < n; i++)
			if (rows[i].ok)
				body_row(base(rows[i].path), &rows[i].st, rows[i].com);
		printf("\n");
		body_row(label, &total, com);
		if (com && total.waist_frames > 0)
			printf("  waist com worst %.3f m  %s at %.2f s\n", total.waist_com.v,
			    base(rows[total.waist_com.tag].path), total.waist_com.t);
		if (total.walk_frames > 0)
			printf("  longest flight  %.3f s  %s at %.2f s\n", total.flight.v,
			    base(rows[total.flight.tag].path), total.flight.t);
		gait_header();
		for (int i = 0; i < n; i++)
			if (rows[i].ok && rows[i].gait)
				gait_row(base(rows[i].path), &rows[i].g);
		if (ref_ok) {
			printf("\n");
			gait_row(base(ref_path), &ref);
		} else if (ref_path == NULL) {
			printf("\n  (no motion capture to compare: make motion-report measures\n"
			    "  ../shared/fixtures/bvh/bnr1_walk_normal_002.bvh when it is there)\n");
		}
	}
	limb_table(rows, n);
	free(rows);
	return status;
}
