/* SPDX-License-Identifier: MIT */
/* ctl.c - the control step (docs/design.md §2-4): gloves -> hand modes -> control family
 * (position, waist, motion) -> pose, and the loading of the character, postures and clips.
 *
 * The step is a straight line over fixed arrays: read the gloves, decide the family, build
 * the base pose (posture blend or clip), curl the fingers, run FK once, solve the limbs,
 * describe the result.  Everything it keeps lives in struct ctl_state; nothing is
 * allocated, no clock is read, so the same inputs always give the same bits. */
#include "core/step/ctl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/model/blend.h"
#include "core/format/bvh.h"
#include "core/step/ctl_int.h"
#include "core/base/file.h"
#include "core/base/paths.h"
#include "core/model/bake.h"
#include "core/base/qmath.h"
#include "core/model/retarget.h"

static const char *const posture_file[POSTURE_COUNT] = {
	"neutral", "bend_front", "bend_back", "tilt_right", "tilt_left"
};

/* The data directory, found when a file from it is first needed: a start from the
 * built-in data needs none. */
struct datadir {
	const char *dir;
	char buf[CFG_PATH_MAX];
};

static int
need_datadir(struct datadir *d, struct gp_error *err)
{
	if (d->dir != NULL)
		return GP_OK;
	if (gp_datadir(d->buf, sizeof(d->buf)) != GP_OK)
		return gp_error_set(err, GP_ENOENT, d->buf, 0, 0, "no character data here (set "
		    "GLOVEPUP_DATADIR to the directory holding character.bvh)");
	d->dir = d->buf;
	return GP_OK;
}

static int
load_character(struct ctl_model *m, struct datadir *dd, struct gp_error *err)
{
	struct bvh_opts o = {0};
	struct bvh b;
	char path[1024];
	int rc = need_datadir(dd, err);

	if (rc != GP_OK)
		return rc;
	if (gp_join_path(dd->dir, "character.bvh", path, sizeof(path)) != GP_OK)
		return gp_error_set(err, GP_ELIMIT, dd->dir, 0, 0, "the path is too long");
	rc = bvh_load(path, &o, &b, err);
	if (rc != GP_OK)
		return rc;
	/* 64 nodes fit the per-limb node masks of the step. */
	if (b.skel.n > CTL_MAX_NODES) {
		bvh_free(&b);
		return gp_error_set(err, GP_ELIMIT, path, 0, 0,
		    "the character has %d nodes; at most %d are supported", b.skel.n,
		    CTL_MAX_NODES);
	}
	rc = skel_copy(&m->skel, &b.skel);
	if (rc == GP_OK) {
		m->n = b.skel.n;
		for (int i = 0; i < m->n; i++)
			glm_vec3_copy(b.skel.offset[i], m->rest_lpos[i]);
		/* The root's rest translation is its first frame's, when it has one: a BVH
		 * root OFFSET is often 0 with the height in the position channels. */
		if (b.nframes > 0)
			glm_vec3_copy(b.pos[0], m->rest_lpos[0]);
	}
	bvh_free(&b);
	if (rc != GP_OK)
		return gp_error_set(err, rc, path, 0, 0, "out of memory");
	return GP_OK;
}


/* A walk's graceful stop leaves a trailing foot this close to beside the planted one where
 * it is (m, along the floor). */
#define STOP_BESIDE 0.05f
/* A key posture: frame 0 of its file, remapped by joint name onto the character; joints
 * the file does not name stay at rest; the heading is removed from the root. */
static int
posture_from_bvh(struct ctl_model *m, int k, const struct bvh *b, const char *path,
    struct gp_error *err)
{
	struct clip c;
	vec3 lpos[CTL_MAX_NODES];
	versor yaw, inv;
	int rc;

	rc = clip_from_bvh(&c, b, &m->skel, 0, path, err);
	if (rc != GP_OK)
		return rc;
	for (int i = 0; i < m->n; i++)
		glm_quat_identity(m->posture[k][i]);
	memcpy(lpos, m->rest_lpos, sizeof(lpos));
	clip_sample(&c, 0.0, m->posture[k], lpos);
	clip_free(&c);
	map_yaw_quat(m->posture[k][m->hips], yaw);
	glm_quat_inv(yaw, inv);
	glm_quat_mul(inv, m->posture[k][m->hips], m->posture[k][m->hips]);
	glm_quat_normalize(m->posture[k][m->hips]);
	return GP_OK;
}

static int
load_posture(struct ctl_model *m, int k, struct datadir *dd, struct gp_error *err)
{
	struct bvh_opts o = {0};
	struct bvh b;
	char path[1024], rel[64];
	int rc = need_datadir(dd, err);

	if (rc != GP_OK)
		return rc;
	snprintf(rel, sizeof(rel), "postures/%s.bvh", posture_file[k]);
	if (gp_join_path(dd->dir, rel, path, sizeof(path)) != GP_OK)
		return gp_error_set(err, GP_ELIMIT, dd->dir, 0, 0, "the path is too long");
	rc = bvh_load(path, &o, &b, err);
	if (rc == GP_OK) {
		rc = posture_from_bvh(m, k, &b, path, err);
		bvh_free(&b);
	}
	return rc;
}

/* --- the built-in data (bake.h) ------------------------------------------------------ */

_Static_assert(BAKE_POSTURES == POSTURE_COUNT, "a baked posture per key posture");

/* The built-in character and postures into m; anything but data of this program's format
 * is refused (a stale gen/baked.o linked against newer code). */
static int
baked_character(struct ctl_model *m, const struct bake *bk, struct gp_error *err)
{
	size_t n;

	if (bk->format != BAKE_FORMAT || bk->size != sizeof(*bk) ||
	    bk->clip_size != sizeof(*bk->clip))
		return gp_error_set(err, GP_EINVAL, "", 0, 0, "the built-in character data are "
		    "of format %u (%u bytes), this program reads format %u (%zu bytes): they "
		    "are stale; rebuild the program", (unsigned)bk->format, (unsigned)bk->size,
		    BAKE_FORMAT, sizeof(*bk));
	if (bk->n < 1 || bk->n > CTL_MAX_NODES)
		return gp_error_set(err, GP_EINVAL, "", 0, 0, "the built-in character has %d "
		    "nodes; 1 to %d are supported", bk->n, CTL_MAX_NODES);
	if (skel_alloc(&m->skel, bk->n) != GP_OK)
		return gp_error_set(err, GP_ENOMEM, "", 0, 0, "out of memory");
	n = (size_t)bk->n;
	memcpy(m->skel.parent, bk->parent, n * sizeof(*m->skel.parent));
	memcpy(m->skel.is_end, bk->is_end, n * sizeof(*m->skel.is_end));
	memcpy(m->skel.name, bk->name, n * sizeof(*m->skel.name));
	memcpy(m->skel.offset, bk->offset, n * sizeof(*m->skel.offset));
	memcpy(m->rest_lpos, bk->rest_lpos, n * sizeof(*m->rest_lpos));
	m->n = bk->n;
	return GP_OK;
}

/* The baked clip for a row of the built-in table left as it was built (its own clip,
 * no map, the same cyclic flag), or NULL: any row a user set is loaded from its file. */
static const struct bake_clip *
baked_clip(const struct bake *bk, const struct cfg_motion *row, int n)
{
	char want[CFG_NAME_MAX + 16];

	if (bk == NULL || row->clip_from[0] != '\0' || row->clip_base[0] != '\0' ||
	    row->map[0] != '\0' || row->confined)
		return NULL;
	snprintf(want, sizeof(want), "motions/%s.bvh", row->name);
	if (strcmp(row->clip, want) != 0)
		return NULL;
	for (int i = 0; i < bk->nclips; i++) {
		const struct bake_clip *b = &bk->clip[i];

		if (strcmp(b->name, row->name) == 0 && b->cyclic == row->cyclic && b->n == n)
			return b;
	}
	return NULL;
}

/* The clip reads the built-in arrays in place: nothing writes a loaded clip, and lent
 * keeps clip_free off them. */
static void
clip_of_bake(struct clip *c, const struct bake_clip *b)
{
	memset(c, 0, sizeof(*c));
	c->nframes = b->nframes;
	c->nmap = b->nmap;
	c->n = b->n;
	c->root = b->root;
	c->frame_time = b->frame_time;
	c->length = b->length;
	c->cyclic = b->cyclic;
	c->node = (int *)b->node;
	c->rot = (versor *)b->rot;
	c->root_pos = (vec3 *)b->root_pos;
	glm_vec3_copy((float *)b->root0, c->root0);
	glm_vec4_copy((float *)b->yaw0, c->yaw0);
	glm_vec4_copy((float *)b->cycle_rot, c->cycle_rot);
	glm_vec3_copy((float *)b->cycle_pos, c->cycle_pos);
	c->lent = 1;
}

/* --- clips ---------------------------------------------------------------------------- */

/* Append " (motion.NAME.clip, FILE:LINE)" to err's message, cut to fit: the key that
 * brought the file in, and the line that set it. */
static void
note_origin(struct gp_error *err, const struct cfg_motion *row, int map_err)
{
	size_t len = strlen(err->msg);
	const char *from = map_err ? row->map_from : row->clip_from;
	int line = map_err ? row->map_line : row->clip_line;

	if (line > 0)
		snprintf(err->msg + len, sizeof(err->msg) - len, " (%s, %s:%d)", err->key, from,
		    line);
	else
		snprintf(err->msg + len, sizeof(err->msg) - len, " (%s)", err->key);
}

/* A trace's row may name only files of its world (gp_trace_file): a *.bvh clip and a
 * *.map map, not hidden, below the trace's directory or in the data directory. */
static int
check_world(const struct ctl_model *m, const struct cfg_motion *row, const char *path,
    const char *map, const char *datadir, int *map_err, struct gp_error *err)
{
	enum gp_world w = gp_trace_file(path, m->cfg.confine, datadir, ".bvh");
	int bad_map = 0;

	if (w == GP_WORLD_OK && map[0] != '\0')
		bad_map = (w = gp_trace_file(map, m->cfg.confine, datadir, ".map")) != GP_WORLD_OK;
	*map_err = bad_map;
	if (w == GP_WORLD_OK)
		return GP_OK;
	if (w == GP_WORLD_KIND)
		return gp_error_set(err, GP_EINVAL, bad_map ? row->map_from : row->clip_from,
		    bad_map ? row->map_line : row->clip_line, 0, "motion.%s.%s: '%.60s' is not "
		    "a %s file (a trace may name only those as a %s)", row->name,
		    bad_map ? "map" : "clip", bad_map ? row->map : row->clip,
		    bad_map ? "*.map" : "*.bvh", bad_map ? "joint map" : "clip");
	return gp_error_set(err, GP_EINVAL, bad_map ? row->map_from : row->clip_from,
	    bad_map ? row->map_line : row->clip_line, 0, "motion.%s.%s: '%.60s' %s", row->name,
	    bad_map ? "map" : "clip", bad_map ? row->map : row->clip, gp_world_why(w));
}

/* A map that cannot be read at all (missing, a FIFO, a device, over replay.max_map_bytes)
 * is the fault of the line that named it: checked before the clip is read. */
static int
check_map(const struct ctl_model *m, const struct cfg_motion *row, const char *map,
    struct gp_error *err)
{
	char why[GP_ERR_MSG_MAX];
	size_t size, max = (size_t)m->cfg.replay_max_map_bytes;
	int fd, rc = gp_file_open(map, max, &fd, &size, err);

	if (rc == GP_OK) {
		close(fd);
		return GP_OK;
	}
	if (rc == GP_ENOMEM || err == NULL)
		return rc;
	snprintf(why, sizeof(why), "%s", err->msg);
	if (rc == GP_ELIMIT)
		return gp_error_set(err, GP_ELIMIT, row->map_from, row->map_line, 0, "motion.%s."
		    "map: %.200s is larger than replay.max_map_bytes (%zu bytes; a configuration "
		    "file can raise it)", row->name, map, max);
	return gp_error_set(err, rc == GP_EIO ? GP_EIO : GP_ENOENT, row->map_from,
	    row->map_line, 0, "motion.%s.map: %.200s: %.80s", row->name, map, why);
}

/* What a loaded clip was made from, so that a file named again (another spelling, a
 * link) is not loaded again: the file, its flag, and its map's file. */
struct clip_id {
	unsigned long long dev, ino, map_dev, map_ino;
	int cyclic, has_map;
};

/* The map's identity for clip_id (none: has_map 0).  A map that cannot be stat'ed is
 * left to the retargeting to report. */
static void
map_identity(const char *map, struct clip_id *id)
{
	struct stat st;

	id->has_map = map[0] != '\0';
	id->map_dev = id->map_ino = 0;
	if (id->has_map && stat(map, &st) == 0) {
		id->map_dev = (unsigned long long)st.st_dev;
		id->map_ino = (unsigned long long)st.st_ino;
	} else if (id->has_map) {
		id->has_map = 2; /* never the same as another */
	}
}

/* A row's clip from its file: opened once, safely (gp_file_open_stat); a file an earlier row
 * already loaded (the same device and inode, flag and map) is shared, not loaded again;
 * and the files' bytes together may not pass motion.max_clip_bytes. */
static int
load_clip_file(struct ctl_model *m, int i, const char *path, const char *map,
    struct clip_id *ids, unsigned long long *total, struct rt_report *rep,
    struct gp_error *err)
{
	const struct cfg_motion *row = &m->cfg.motion[i];
	struct clip_id *id = &ids[i];
	struct stat st;
	char *text = NULL;
	size_t len = 0;
	int fd, rc;

	memset(rep, 0, sizeof(*rep));
	memset(id, 0, sizeof(*id));
	rc = gp_file_open_stat(path, &fd, &st, err);
	if (rc != GP_OK)
		return rc;
	id->dev = (unsigned long long)st.st_dev;
	id->ino = (unsigned long long)st.st_ino;
	id->cyclic = row->cyclic;
	map_identity(map, id);
	for (int k = 0; k < i; k++) {
		const struct clip_id *o = &ids[k];

		if (o->ino == id->ino && o->dev == id->dev && o->cyclic == id->cyclic &&
		    o->has_map != 2 && o->has_map == id->has_map &&
		    o->map_dev == id->map_dev && o->map_ino == id->map_ino) {
			close(fd);
			m->clip[i] = m->clip[k];
			m->clip[i].lent = 1;
			return GP_OK;
		}
	}
	if ((double)st.st_size + (double)*total > m->cfg.max_clip_bytes) {
		close(fd);
		rc = gp_error_set(err, GP_ELIMIT, row->clip_from[0] != '\0' ? row->clip_from :
		    path, row->clip_line, 0, "motion.%s.clip: %.200s: %lld bytes would take the "
		    "clips past motion.max_clip_bytes (%.0f bytes; %llu loaded before it)",
		    row->name, path, (long long)st.st_size, m->cfg.max_clip_bytes, *total);
		if (err != NULL)
			snprintf(err->key, sizeof(err->key), "motion.max_clip_bytes");
		return rc;
	}
	rc = gp_file_read_fd(fd, path, &st, BVH_MAX_FILE_BYTES, &text, &len, err);
	close(fd);
	if (rc != GP_OK)
		return rc;
	*total += (unsigned long long)len;
	/* any mocap file: a clip on another skeleton is retargeted (retarget.h) */
	rc = rt_clip_from_text(&m->clip[i], text, len, path, NULL, map[0] != '\0' ? map : NULL,
	    &m->skel, row->cyclic, rep, err);
	free(text);
	return rc;
}

static int
load_clips(struct ctl_model *m, struct datadir *dd, const struct bake *bk,
    struct gp_error *err)
{
	struct clip_id ids[CFG_MAX_MOTIONS];
	unsigned long long total = 0;

	for (int i = 0; i < m->cfg.nmotions; i++) {
		const struct cfg_motion *row = &m->cfg.motion[i];
		const struct bake_clip *b = baked_clip(bk, row, m->n);
		struct rt_report rep;
		char path[1024], map[1024];
		const char *dir;
		int rc, map_err = 0;

		if (b != NULL) {
			/* never the same file as a row loaded from one */
			memset(&ids[i], 0, sizeof(ids[i]));
			ids[i].has_map = 2;
			clip_of_bake(&m->clip[i], b);
			if (b->warning[0] != '\0' && m->warning[0] == '\0')
				snprintf(m->warning, sizeof(m->warning), "motion %.31s: %s",
				    row->name, b->warning);
			m->nclips = i + 1;
			continue;
		}
		/* the data directory only for a path that is relative to it, or to confine */
		if ((row->clip_base[0] == '\0' && row->clip[0] != '/') || (row->map[0] != '\0' &&
		    row->map_base[0] == '\0' && row->map[0] != '/')) {
			if ((rc = need_datadir(dd, err)) != GP_OK)
				return rc;
		} else if (row->confined && dd->dir == NULL) {
			need_datadir(dd, NULL);
		}
		dir = dd->dir != NULL ? dd->dir : "";
		rc = config_clip_path(&m->cfg, i, dir, path, sizeof(path));
		if (rc == GP_OK)
			rc = config_map_path(&m->cfg, i, dir, map, sizeof(map));
		if (rc != GP_OK) {
			gp_error_set(err, rc, "", 0, 0, "motion %s: clip or map path too long",
			    row->name);
			if (err != NULL)
				snprintf(err->key, sizeof(err->key), "motion.%s.clip", row->name);
			return rc;
		}
		if (row->confined)
			rc = check_world(m, row, path, map, dir, &map_err, err);
		if (rc == GP_OK && map[0] != '\0')
			map_err = (rc = check_map(m, row, map, err)) != GP_OK;
		if (rc == GP_OK) {
			/* files a trace named are never quoted in messages (err.h) */
			if (err != NULL)
				err->no_quote = row->confined ? GP_NO_QUOTE : 0;
			rc = load_clip_file(m, i, path, map, ids, &total, &rep, err);
			if (err != NULL)
				err->no_quote = 0;
			if (rc != GP_OK && rc != GP_ENOMEM && row->clip_line > 0 && err != NULL &&
			    err->line == 0 && strcmp(err->file, path) == 0) {
				/* not readable at all (missing, a device, too large): the line that
				 * named it is what the user has to fix */
				char why[GP_ERR_MSG_MAX];

				snprintf(why, sizeof(why), "%s", err->msg);
				rc = gp_error_set(err, GP_ENOENT, row->clip_from, row->clip_line, 0,
				    "motion.%s.clip: %.200s: %.80s", row->name, path, why);
			}
		}
		if (rc != GP_OK) {
			if (err != NULL && strcmp(err->key, "motion.max_clip_bytes") == 0)
				return rc;
			if (err != NULL && map[0] != '\0' && strcmp(err->file, map) == 0)
				map_err = 1;
			if (err != NULL)
				snprintf(err->key, sizeof(err->key), "motion.%s.%s", row->name,
				    map_err ? "map" : "clip");
			/* an error inside the BVH or map names that file's line; say which key
			 * brought the file in, and where, so a user with several tables knows
			 * what to edit */
			if (err != NULL && err->line > 0 && (strcmp(err->file, map) == 0 ||
			    strcmp(err->file, path) == 0))
				note_origin(err, row, map_err);
			return rc;
		}
		if (rep.warning[0] != '\0' && m->warning[0] == '\0')
			snprintf(m->warning, sizeof(m->warning), "motion %.31s: %s", row->name,
			    rep.warning);
		m->nclips = i + 1;
	}
	return GP_OK;
}

const char *
ctl_model_warning(const struct ctl_model *m)
{
	return m->warning;
}

int
ctl_model_load(struct ctl_model **out, const struct gp_config *cfg, const char *datadir,
    struct gp_error *err)
{
	return ctl_model_load_baked(out, cfg, datadir, NULL, err);
}

int
ctl_model_load_baked(struct ctl_model **out, const struct gp_config *cfg,
    const char *datadir, const struct bake *bk, struct gp_error *err)
{
	struct gp_arena arena = {0};
	struct datadir dd;
	struct ctl_model *m;
	int rc;

	*out = NULL;
	gp_error_clear(err);
	memset(&dd, 0, sizeof(dd));
	dd.dir = datadir;
	m = gp_arena_alloc(&arena, sizeof(*m));
	if (m == NULL)
		return gp_error_set(err, GP_ENOMEM, "", 0, 0, "out of memory");
	m->arena = arena;
	m->cfg = *cfg;
	if (m->cfg.nmotions > CFG_MAX_MOTIONS)
		m->cfg.nmotions = CFG_MAX_MOTIONS;
	rc = bk != NULL ? baked_character(m, bk, err) : load_character(m, &dd, err);
	if (rc == GP_OK)
		rc = ctl_model_setup(m, err);
	for (int k = 0; rc == GP_OK && k < POSTURE_COUNT; k++) {
		if (bk != NULL)
			memcpy(m->posture[k], bk->posture[k], (size_t)m->n * sizeof(versor));
		else
			rc = load_posture(m, k, &dd, err);
	}
	if (rc == GP_OK) {
		ctl_model_postures_done(m);
		rc = load_clips(m, &dd, bk, err);
	}
	if (rc != GP_OK) {
		ctl_model_free(m);
		return rc;
	}
	*out = m;
	return GP_OK;
}

int
ctl_model_load_default(struct ctl_model **out, const struct gp_config *cfg,
    const struct bake *bk, struct gp_error *err)
{
	const char *env = gp_env_path("GLOVEPUP_DATADIR");

	return ctl_model_load_baked(out, cfg, NULL, env != NULL && env[0] != '\0' ? NULL : bk,
	    err);
}

void
ctl_model_free(struct ctl_model *m)
{
	if (m == NULL)
		return;
	for (int i = 0; i < m->nclips; i++)
		clip_free(&m->clip[i]);
	skel_free(&m->skel);
	gp_arena_free(&m->arena); /* m with it */
}

const struct skel *
ctl_model_skel(const struct ctl_model *m)
{
	return &m->skel;
}

const struct gp_config *
ctl_model_config(const struct ctl_model *m)
{
	return &m->cfg;
}

/* Only the values a calibration measures change, and what is derived from them: the
 * rest waist point (the centre of range.waist) and the key postures' waist positions
 * that follow it unless posture.*.at set them.  The character, the postures and the
 * clips stay loaded.  The next step maps every glove through the new boxes; a waist
 * displacement is measured from the new rest point from then on. */
void
ctl_model_recalibrate(struct ctl_model *m, const struct gp_config *cfg)
{
	memcpy(m->cfg.workspace, cfg->workspace, sizeof(m->cfg.workspace));
	memcpy(m->cfg.finger_min, cfg->finger_min, sizeof(m->cfg.finger_min));
	memcpy(m->cfg.finger_max, cfg->finger_max, sizeof(m->cfg.finger_max));
	memcpy(m->cfg.range_hand, cfg->range_hand, sizeof(m->cfg.range_hand));
	memcpy(m->cfg.range_foot, cfg->range_foot, sizeof(m->cfg.range_foot));
	m->cfg.range_waist = cfg->range_waist;
	map_box_centre(&m->cfg.range_waist, m->rest_waist);
	for (int k = 0; k < POSTURE_COUNT; k++)
		config_posture_at(&m->cfg, k, m->posture_q[k]);
}

struct ctl_state *
ctl_state_new(const struct ctl_model *m)
{
	struct ctl_state *s = malloc(sizeof(*s));

	if (s != NULL)
		ctl_state_reset(m, s);
	return s;
}

void
ctl_state_free(struct ctl_state *s)
{
	free(s);
}

/* The feet start planted where the neutral pose puts them, the pelvis over the origin. */
void
ctl_state_reset(const struct ctl_model *m, struct ctl_state *s)
{
	struct ctl_pose p;
	vec3 zero = {0.0f, 0.0f, 0.0f};

	memset(s, 0, sizeof(*s));
	s->family = CTL_POSITION;
	s->active_leg = -1;
	s->motion = -1;
	s->last_motion = -1;
	for (int h = 0; h < 2; h++) {
		ctl_latch_reset(&s->latch[h]);
		ctl_vel_reset(&s->vel[h]);
		s->mode[h] = HAND_LEG;
		for (int f = 0; f < 5; f++)
			s->fbend[h][f] = -1.0f;
	}
	ctl_legpick_reset(&s->legs);
	ctl_waistdet_reset(&s->wd);
	map_body_set(&s->body, zero, 0.0f);
	glm_vec3_copy((float *)m->rest_waist, s->waist);
	glm_vec3_copy((float *)m->rest_waist, s->run_start);
	s->apart_for = 1e9f;
	/* Nothing has crossed anything yet: every row armed unless the rest point already
	 * satisfies it (a user-edited table could). */
	for (int i = 0; i < m->cfg.nmotions; i++)
		s->armed[i] = !(ctl_motion_margin(&m->cfg.motion[i], m->rest_waist) > 0.0f);
	/* The feet where the neutral posture puts them standing at full height; then the
	 * stance over them, its legs solved as every frame's are. */
	memcpy(p.lrot, m->posture[POSTURE_NEUTRAL], (size_t)m->n * sizeof(versor));
	memcpy(p.lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
	skel_fk(&m->skel, 0, p.lrot, p.lpos, p.wrot, p.wpos);
	for (int l = 0; l < LIMB_COUNT; l++) {
		struct ctl_limb_st *ls = &s->limb[l];

		ls->src = l >= LIMB_LEFT_LEG ? LSRC_PLANT : LSRC_POSE;
		ls->ramp = 1.0f;
		glm_vec3_copy(p.wpos[m->limb[l][2]], ls->eff);
		if (l >= LIMB_LEFT_LEG)
			ls->eff[1] = m->ankle_h;
		glm_vec3_copy(ls->eff, ls->from);
		glm_vec3_copy(ls->eff, ls->plant);
	}
	{
		struct ctl_view v;

		ctl_pose_position(m, s, &p);
		ctl_pose_fk(m, s, &p);
		ctl_pose_limbs(m, s, &p, &s->body, 0.0f, &v);
	}
	memcpy(s->prev_rot, p.lrot, sizeof(s->prev_rot));
	glm_vec3_copy(p.wpos[m->hips], s->prev_root);
}

static float
calibrate_bend(const struct gp_config *c, int h, int f, float raw)
{
	float lo = c->finger_min[h][f], hi = c->finger_max[h][f], v = raw;

	if (hi > lo)
		v = (raw - lo) / (hi - lo);
	if (!(v > 0.0f))
		return 0.0f;
	return v > 1.0f ? 1.0f : v;
}

/* One glove: presence, tracking, workspace position, bends with hysteresis, the fingers'
 * mode and the velocity.  A lost glove keeps its last position, bends and mode latch. */
static void
glove_read(const struct ctl_model *m, struct ctl_state *s, int h,
    const struct glove_sample *g)
{
	const struct gp_config *c = &m->cfg;
	int tracked;

	s->present[h] = g != NULL;
	tracked = g != NULL && !(g->flags & (GLOVE_POS_LOST | GLOVE_DISCONNECTED));
	s->tracked[h] = tracked;
	if (g == NULL) {
		ctl_vel_reset(&s->vel[h]);
		return;
	}
	if (tracked)
		s->clamped[h] = map_normalize(&c->workspace[h], g->pos, s->norm[h]);
	if (!(g->flags & (GLOVE_ORI_LOST | GLOVE_DISCONNECTED)))
		memcpy(s->ypr[h], g->ypr, sizeof(s->ypr[h]));
	if (!(g->flags & GLOVE_DISCONNECTED)) {
		for (int f = 0; f < 5; f++) {
			s->bend[h][f] = calibrate_bend(c, h, f, g->bend[f]);
			s->bent[h][f] = ctl_finger_bent(s->bent[h][f], s->bend[h][f], c->bend_on,
			    c->bend_off);
		}
	}
	s->mode[h] = ctl_latch_mode(&s->latch[h], s->bent[h], c->finger_switch);
	ctl_vel_update(&s->vel[h], c, g->pos, g->t, tracked, s->t);
}

/* Where the current "hands moving together" run began: the waist point at the first frame
 * of a run that follows a pause of at least engage_time, so a flicker of the condition
 * mid-gesture does not move it.  Cancellation returns to this point. */
static void
track_run(const struct ctl_model *m, struct ctl_state *s, float dt)
{
	int tog = s->tracked[0] && s->tracked[1] && ctl_waist_together(&m->cfg, &s->pair);

	if (tog && !s->together && s->apart_for >= m->cfg.engage_time)
		glm_vec3_copy(s->waist, s->run_start);
	s->apart_for = tog ? 0.0f : s->apart_for + dt;
	s->together = tog;
}

/* The clip's entry (docs/design.md §4.3, ctl_pose.c clip_entry): the pose on screen as an
 * offset from the clip's first frame per node, how long it takes to fade (long enough
 * that no point of the body moves faster than motion.fade_speed on average), and how long
 * the pelvis height is held: while the clip's own root moves toward it without passing
 * it.  The fingers keep no offset (their curl is laid on every frame). */
static void
entry_offsets(const struct ctl_model *m, struct ctl_state *s, int row)
{
	const struct clip *c = &m->clip[row];
	versor lrot[CTL_MAX_NODES], wrot[CTL_MAX_NODES], wrot0[CTL_MAX_NODES], inv;
	vec3 lpos[CTL_MAX_NODES], wpos[CTL_MAX_NODES], wpos0[CTL_MAX_NODES];
	uint64_t fingers = m->below_end[LIMB_LEFT_ARM] | m->below_end[LIMB_RIGHT_ARM];
	float shift = 0.0f, off, y0, bt = m->cfg.blend_time;
	int dir;

	/* The clip starts under the feet: its frame-0 ankles' midpoint moves onto the
	 * planted feet's, and the pelvis's difference is an offset like the others.  A clip
	 * that starts on one foot, the other in the air (the walk, in mid-swing), puts that
	 * foot on its own plant instead, so the foot that carries the weight never slides
	 * along the floor to where the clip has it. */
	{
		vec3 ank[2], ank1[2], mid, at;
		versor ar[2];
		struct clip_cursor next = s->cur;
		float mv[2];

		ctl_clip_pure(m, &s->cur, row, lrot, lpos);
		ctl_pose_ankles(m, lrot, lpos, ank, ar);
		/* which foot the clip moves in its first frame: the stance foot stays */
		next.t = c->frame_time;
		ctl_clip_pure(m, &next, row, lrot, lpos);
		ctl_pose_ankles(m, lrot, lpos, ank1, ar);
		for (int g = 0; g < 2; g++)
			mv[g] = hypotf(ank1[g][0] - ank[g][0], ank1[g][2] - ank[g][2]);
		glm_vec3_lerp(s->limb[LIMB_LEFT_LEG].plant, s->limb[LIMB_RIGHT_LEG].plant, 0.5f,
		    mid);
		glm_vec3_lerp(ank[0], ank[1], 0.5f, at);
		for (int g = 0; g < 2; g++)
			if (mv[g] < 1e-3f && mv[1 - g] > 0.01f && ank[g][1] < m->ankle_h + 0.02f) {
				glm_vec3_copy(s->limb[LIMB_LEFT_LEG + g].plant, mid);
				glm_vec3_copy(ank[g], at);
			}
		s->cur.basis.pos[0] += mid[0] - at[0];
		s->cur.basis.pos[2] += mid[2] - at[2];
	}
	ctl_clip_pure(m, &s->cur, row, lrot, lpos);
	y0 = lpos[m->hips][1];
	/* the feet's own entry offsets: height and rotation only (a foot that must move
	 * along the floor to the clip's stance steps there, ctl_pose.c limb_ease_pos) */
	{
		vec3 ank[2], pank[2], plpos[CTL_MAX_NODES];
		versor ar[2], par[2], arinv;

		ctl_pose_ankles(m, lrot, lpos, ank, ar);
		memcpy(plpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
		glm_vec3_copy(s->prev_root, plpos[m->hips]);
		ctl_pose_ankles(m, s->prev_rot, plpos, pank, par);
		for (int g = 0; g < 2; g++) {
			vec3 rolled;

			glm_quat_conjugate(ar[g], arinv);
			glm_quat_mul(par[g], arinv, s->entry_foot_rot[g]);
			glm_quat_normalize(s->entry_foot_rot[g]);
			ctl_foot_roll(m, g, s->entry_foot_rot[g], 1.0f, ank[g], ar[g], rolled);
			s->entry_foot_dy[g] = pank[g][1] - rolled[1];
		}
	}
	s->entry_root_off[0] = s->prev_root[0] - lpos[m->hips][0];
	s->entry_root_off[1] = 0.0f;
	s->entry_root_off[2] = s->prev_root[2] - lpos[m->hips][2];
	for (int i = 0; i < m->n; i++) {
		if (fingers >> i & 1u) {
			glm_quat_identity(s->entry_off[i]);
			continue;
		}
		glm_quat_conjugate(lrot[i], inv);
		glm_quat_mul(s->prev_rot[i], inv, s->entry_off[i]);
		glm_quat_normalize(s->entry_off[i]);
	}
	glm_quat_copy(s->prev_rot[m->limb[LIMB_LEFT_ARM][1]], s->entry_elbow[0]);
	glm_quat_copy(s->prev_rot[m->limb[LIMB_RIGHT_ARM][1]], s->entry_elbow[1]);
	/* How far the offsets carry the body, pelvis height aside (it is held). */
	skel_fk(&m->skel, 0, lrot, lpos, wrot0, wpos0);
	memcpy(lrot, s->prev_rot, (size_t)m->n * sizeof(versor));
	lpos[m->hips][1] = s->prev_root[1];
	skel_fk(&m->skel, 0, lrot, lpos, wrot, wpos);
	for (int i = 0; i < m->n; i++) {
		float d = glm_vec3_distance(wpos[i], wpos0[i]) -
		    fabsf(s->prev_root[1] - y0);

		if (!(fingers >> i & 1u) && d > shift)
			shift = d;
	}
	s->entry_fade = bt;
	if (m->cfg.fade_speed > 0.0f && shift / m->cfg.fade_speed > bt)
		s->entry_fade = shift / m->cfg.fade_speed;
	/* the height hold: scan the clip's root track from frame 0 */
	s->hold_y = s->prev_root[1];
	off = s->hold_y - y0;
	dir = off < -1e-3f ? -1 : off > 1e-3f ? 1 : 0;
	s->hold_t = 0.0f;
	s->hold_off = off;
	if (dir != 0) {
		const float tol = 1e-4f;
		float prev = c->root_pos[0][1];

		/* held while the clip approaches (or, within its first blend_time, is still),
		 * until it moves away or reaches the held height */
		for (int f = 1; f < c->nframes; f++) {
			float y = c->root_pos[f][1], step = (float)dir * (y - prev);
			float tf = (float)(f * c->frame_time);

			if (!(step > tol || (tf <= bt && step >= -tol)) ||
			    (float)dir * (y - s->hold_y) >= 0.0f)
				break;
			s->hold_t = tf;
			prev = y;
		}
		/* what remains to fade from the hold's end: where the hold meets the clip */
		{
			float yt = c->root_pos[0][1];

			for (int f = 0; f < c->nframes && (float)(f * c->frame_time) <= s->hold_t;
			    f++)
				yt = c->root_pos[f][1];
			s->hold_off = s->hold_y - yt;
		}
	}
}

/* Foot contacts, read from the clip itself (motion.cancel_mode = commit).  A foot is off
 * the floor when both its ankle and its ball are more than CONTACT_LIFT above their rest
 * heights (a heel rising about a planted ball, or toes lifting about a planted heel, is
 * still on the floor); it has moved when its ankle is more than CONTACT_MOVE from where
 * it stood at frame 0. */
#define CONTACT_LIFT 0.02f
#define CONTACT_MOVE 0.05f

void
ctl_clip_feet(const struct ctl_model *m, const struct clip_cursor *cur, int motion, double t,
    float lift[2], vec3 ankle[2], vec3 pelvis)
{
	struct clip_cursor at = *cur;
	versor lrot[CTL_MAX_NODES], rot[2];
	vec3 lpos[CTL_MAX_NODES];

	at.t = t;
	ctl_clip_pure(m, &at, motion, lrot, lpos);
	ctl_pose_ankles(m, lrot, lpos, ankle, rot);
	glm_vec3_copy(lpos[m->hips], pelvis);
	for (int g = 0; g < 2; g++) {
		float up = ankle[g][1] - m->ankle_h;

		if (m->ball[g] >= 0) {
			vec3 b;

			ctl_foot_ball(m, g, ankle[g], rot[g], b);
			if (b[1] - m->ball_h < up)
				up = b[1] - m->ball_h;
		}
		lift[g] = up;
	}
}

/* The commit point of a one-shot clip: the first frame from which cancelling would no
 * longer look like changing one's mind, found from the clip's feet.  Either both feet
 * have left the floor (a jump's take-off), or a foot that lifted has come down somewhere
 * new and the pelvis is at least halfway over it from the other foot (the weight is on
 * the new support: a step's foot may be in the air and still go back).  A clip with
 * neither (a duck: the feet never leave the floor) stays cancellable for its first half
 * (behaviour.md §4.3, revised 2026-12-25).  Clip time of that frame; the scan runs once,
 * when the clip starts. */
static double
clip_commit(const struct ctl_model *m, const struct ctl_state *s, int row)
{
	const struct clip *c = &m->clip[row];
	float lift[2];
	vec3 a0[2], a[2], pel;
	int left[2] = {0, 0};

	ctl_clip_feet(m, &s->cur, row, 0.0, lift, a0, pel);
	for (int f = 1; f < c->nframes; f++) {
		double t = f * c->frame_time;

		ctl_clip_feet(m, &s->cur, row, t, lift, a, pel);
		if (lift[0] > CONTACT_LIFT && lift[1] > CONTACT_LIFT)
			return t;
		for (int g = 0; g < 2; g++) {
			float dx = a[g][0] - a0[g][0], dz = a[g][2] - a0[g][2];

			if (lift[g] > CONTACT_LIFT) {
				left[g] = 1;
			} else if (left[g] && dx * dx + dz * dz > CONTACT_MOVE * CONTACT_MOVE) {
				const float *o = a[1 - g];
				float ux = a[g][0] - o[0], uz = a[g][2] - o[2];
				float uu = ux * ux + uz * uz;

				if (uu > 1e-6f &&
				    ((pel[0] - o[0]) * ux + (pel[2] - o[2]) * uz) / uu >= 0.5f)
					return t;
			}
		}
	}
	return 0.5 * c->length;
}

/* The first foot plant at or after clip time `from` in this cycle: a foot that was off the
 * floor comes down, and the plant is the frame where it has settled (its lowest, as a
 * heel strike rolls onto the sole).  -1 when none is left before the cycle ends; the leg
 * that plants goes to *leg. */
static double
next_plant(const struct ctl_model *m, const struct ctl_state *s, int row, double from,
    int *leg)
{
	const struct clip *c = &m->clip[row];
	float lift[2], prev[2];
	vec3 a[2], pel;
	int f = (int)ceil(from / c->frame_time);

	if (f < 1)
		f = 1;
	if (f >= c->nframes)
		return -1.0;
	ctl_clip_feet(m, &s->cur, row, (f - 1) * c->frame_time, prev, a, pel);
	for (; f < c->nframes; f++) {
		double t = f * c->frame_time;

		ctl_clip_feet(m, &s->cur, row, t, lift, a, pel);
		for (int g = 0; g < 2; g++) {
			if (prev[g] > CONTACT_LIFT && lift[g] <= CONTACT_LIFT) {
				float low = lift[g];

				for (f++; f < c->nframes; f++) {
					ctl_clip_feet(m, &s->cur, row, f * c->frame_time, lift, a, pel);
					if (!(lift[g] < low))
						break;
					low = lift[g];
					t = f * c->frame_time;
				}
				*leg = g;
				return t;
			}
		}
		prev[0] = lift[0];
		prev[1] = lift[1];
	}
	return -1.0;
}

static void
motion_start(const struct ctl_model *m, struct ctl_state *s, int row)
{
	const struct clip *c = &m->clip[row];

	s->family = CTL_MOTION;
	s->motion = row;
	ctl_play_start(&s->play, c->length);
	versor face;

	/* The clip's frame-0 root yaw (a walk's pelvis twist) is not its facing: clips face
	 * +z, so their axes map onto the body frame and the walk goes where the character
	 * faces. */
	glm_quat_mul(s->body.rot, (float *)c->yaw0, face);
	clip_cursor_init(&s->cur, c, s->prev_root, face);
	entry_offsets(m, s, row);
	glm_vec3_copy(s->waist, s->entry_waist);
	s->entry_wamt = s->wamt;
	glm_vec3_copy(s->run_start, s->gesture_start);
	s->left_start = 0;
	s->wd.engaged = 0;
	s->fading = 0;
	s->stopping = 0;
	s->stop_foot = -1;
	s->lean_on = 1.0f;
	s->heading = s->body.heading;
	/* With commit points a one-shot clip stays cancellable until its own; a cyclic one
	 * is never played backward, it stops at a foot plant (step_motion).  A gesture's
	 * clip keeps its row's time: the hand coming back is part of a punch. */
	s->play.turn = m->cfg.reverse_time;
	if (m->cfg.cancel_mode == CFG_CANCEL_COMMIT && !m->cfg.motion[row].gesture)
		s->play.window = m->cfg.motion[row].cyclic ? 0.0 : clip_commit(m, s, row);
}

/* Back to position control after a clip.  Done: the body frame moves to where the clip
 * left the pelvis.  Cancelled: the body frame never moved; the waist posture the clip
 * started from eases back to neutral as after a release. */
static void
motion_end(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, int cancelled)
{
	s->last_motion = s->motion;
	s->last_end = cancelled ? 2 : 1;
	s->end_t = s->t;
	s->family = CTL_POSITION;
	ctl_waistdet_reset(&s->wd);
	if (cancelled) {
		s->wamt = s->entry_wamt;
		s->fading = s->wamt > 0.0f;
		glm_vec3_copy(s->entry_waist, s->wfrozen);
	} else {
		const struct clip *c = &m->clip[s->motion];

		memcpy(p->lrot, m->posture[POSTURE_NEUTRAL], sizeof(p->lrot));
		memcpy(p->lpos, m->rest_lpos, sizeof(p->lpos));
		s->cur.t = s->play.stop >= 0.0 ? s->play.stop : c->length;
		clip_cursor_sample(&s->cur, c, p->lrot, p->lpos);
		versor face;

		ctl_clip_facing(m, s->motion, p->lrot[m->hips], face);
		map_body_set_rot(&s->body, p->lpos[m->hips], face);
		s->wamt = 0.0f;
		s->fading = 0;
	}
	/* Done, the feet stand where the clip left them; cancelled, where they stood before
	 * it (the plants the clip never moved: the waist posture rolls them onto the balls
	 * from there again as it eases out). */
	for (int l = LIMB_LEFT_LEG; l <= LIMB_RIGHT_LEG; l++) {
		if (!cancelled) {
			glm_vec3_copy(s->limb[l].eff, s->limb[l].plant);
			continue;
		}
		/* time 0 of the clip is the pose it started from, feet included: the legs go
		 * back to their plants with no ease to restart */
		s->limb[l].src = LSRC_PLANT;
		s->limb[l].ramp = 1.0f;
	}
	/* A walk that stopped at a foot plant brings the trailing foot up beside the one
	 * that planted, at the rest stance's width: it steps there (the ease's arc) while
	 * the pelvis settles over both. */
	if (!cancelled && s->stop_foot >= 0) {
		int g = s->stop_foot, o = 1 - g;
		vec3 side, d;

		qmath_rotate(s->body.rot, (vec3){m->hip_off[o][0] - m->hip_off[g][0], 0.0f,
		    0.0f}, side);
		glm_vec3_add(s->limb[LIMB_LEFT_LEG + g].plant, side, d);
		/* a foot already beside it (within STOP_BESIDE) stays: a step that short
		 * would be a shuffle along the floor */
		if (hypotf(d[0] - s->limb[LIMB_LEFT_LEG + o].plant[0],
		    d[2] - s->limb[LIMB_LEFT_LEG + o].plant[2]) > STOP_BESIDE)
			glm_vec3_copy(d, s->limb[LIMB_LEFT_LEG + o].plant);
	}
	s->stopping = 0;
	s->stop_foot = -1;
	s->motion = -1;
	s->play.dir = PLAY_NONE;
}

/* Steering a cyclic clip (the paper's future work: moving around a scene): a sideways
 * lean of the waist point past motion.turn_deadzone turns the heading at motion.turn_rate
 * per metre of lean beyond it, right for a lean right.  The clip's basis turns about the
 * ball of the foot the clip has lower (the stance foot), so that foot pivots where it
 * stands and the root curves; the basis stays a unit quaternion, so hours of circling
 * cannot drift into NaN. */
/* The clip's heading turned by a radians, kept in (-pi, pi] however long it circles. */
static void
turn_heading(struct ctl_state *s, float a)
{
	s->heading += a;
	if (s->heading > (float)GLM_PI)
		s->heading -= 2.0f * (float)GLM_PI;
	else if (s->heading <= -(float)GLM_PI)
		s->heading += 2.0f * (float)GLM_PI;
}

static void
steer(const struct ctl_model *m, struct ctl_state *s, double dt)
{
	float x = s->waist[0], dz = m->cfg.turn_deadzone, rate, a;
	struct clip_basis *b = &s->cur.basis;
	versor q;
	vec3 piv, d;

	if (!(m->cfg.turn_rate > 0.0f) || fabsf(x) <= dz)
		return;
	rate = m->cfg.turn_rate * (x > 0.0f ? x - dz : x + dz);
	a = (float)(rate * dt);
	if (!isfinite(a))
		return;
	s->turn = rate;
	{
		/* the stance foot (the lower ball) turns on its ball, as a foot does */
		vec3 ball[2];

		for (int g = 0; g < 2; g++)
			ctl_foot_ball(m, g, s->clip_foot[g], s->clip_foot_rot[g], ball[g]);
		glm_vec3_copy(ball[ball[0][1] <= ball[1][1] ? 0 : 1], piv);
	}
	turn_heading(s, a);
	glm_quatv(q, a, (vec3){0.0f, 1.0f, 0.0f});
	glm_vec3_sub(b->pos, piv, d);
	d[1] = 0.0f;
	qmath_rotate(q, d, d);
	b->pos[0] = piv[0] + d[0];
	b->pos[2] = piv[2] + d[2];
	glm_quat_mul(q, b->rot, b->rot);
	glm_quat_normalize(b->rot);
}

static void
step_motion(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, double dt)
{
	const struct cfg_motion *row = &m->cfg.motion[s->motion];
	const struct clip *c = &m->clip[s->motion];
	/* A cyclic clip goes on while the waist point stays within motion.hold_margin of
	 * its threshold (hysteresis): a hand drifting a few centimetres back does not stop a
	 * walk, only coming back does. */
	int cond = ctl_motion_margin(row, s->waist) > (row->cyclic ? -m->cfg.hold_margin : 0.0f);
	int near = glm_vec3_distance(s->waist, s->gesture_start) <= m->cfg.cancel_radius;
	int ev;

	/* Cancelling is moving the waist point back: a clip that starts with the point still
	 * near where the gesture began (waist control engaged late, close to a threshold) is
	 * not cancelled until the point has been away. */
	if (!near)
		s->left_start = 1;
	if (row->cyclic) {
		/* The graceful stop, in both cancel modes (behaviour.md §4.3): once the
		 * condition goes (or the point comes back), the clip plays on to the first foot
		 * plant that leaves a whole blend_time to settle, cycle after cycle until one is
		 * found, and ends there; the blend-out never starts late, however near the end
		 * of a cycle the hands come back.  With cancel_mode = time the row's window
		 * still cancels (cycle 0, the point back near where the gesture began). */
		if (!cond || (near && s->left_start))
			s->stopping = 1;
		if (s->stopping && s->play.stop < 0.0)
			s->play.stop = next_plant(m, s, s->motion, s->play.time + m->cfg.blend_time,
			    &s->stop_foot);
		ev = ctl_play_step(&s->play, row, dt, 1, m->cfg.cancel_mode != CFG_CANCEL_COMMIT &&
		    near && s->left_start, m->cfg.blend_time);
	} else {
		ev = ctl_play_step(&s->play, row, dt, cond, near && s->left_start,
		    m->cfg.blend_time);
	}

	if (ev == PLAY_EV_WRAP) {
		/* The cursor moves its basis on by one cycle of root motion as it wraps. */
		s->cur.t = c->length - 1e-9;
		clip_cursor_advance(&s->cur, c, 2e-9);
		/* the basis took the cycle's own yaw too: so does the heading (once a cycle) */
		turn_heading(s, 2.0f * atan2f(c->cycle_rot[1], c->cycle_rot[3]));
	}
	s->cur.t = s->play.time;
	if (row->cyclic && s->play.dir == PLAY_FORWARD)
		steer(m, s, dt);
	if (ev == PLAY_EV_DONE || ev == PLAY_EV_CANCELLED)
		motion_end(m, s, p, ev == PLAY_EV_CANCELLED);
}

static void
step_family(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p, double dt)
{
	int valid = s->tracked[0] && s->tracked[1];
	int ev, row;

	if (s->family == CTL_MOTION) {
		step_motion(m, s, p, dt);
		ctl_motion_trigger(&m->cfg, s->armed, s->waist, 0);
		ctl_gesture_step(m, s, (float)dt, 0);
		return;
	}
	/* Out of a clip the feet settle first: while a foot still eases from the clip (a
	 * walk's trailing foot stepping up beside the planted one) waist control does not
	 * engage, so the hands still coming back from stopping a walk do not take the pelvis
	 * over a foot in the air. */
	for (int l = LIMB_LEFT_LEG; l <= LIMB_RIGHT_LEG; l++)
		if (s->limb[l].rot_ease && s->limb[l].ramp < 1.0f)
			valid = 0;
	ev = ctl_waistdet_step(&s->wd, &m->cfg, &s->pair, valid, (float)dt);
	if (ev == WAIST_ENGAGE) {
		s->family = CTL_WAIST;
		s->fading = 0;
		s->wamt = 0.0f;
	} else if (ev == WAIST_RELEASE) {
		s->family = CTL_POSITION;
		s->fading = 1;
		glm_vec3_copy(s->waist, s->wfrozen);
	}
	row = ctl_motion_trigger(&m->cfg, s->armed, s->waist, s->family == CTL_WAIST);
	if (row < 0)
		row = ctl_gesture_step(m, s, (float)dt, s->family == CTL_POSITION);
	if (row >= 0 && row < m->nclips) {
		motion_start(m, s, row);
		/* a gesture is cancelled by moving back from where it was seen */
		if (m->cfg.motion[row].gesture)
			glm_vec3_copy(s->waist, s->gesture_start);
	}
}

/* The waist posture eases in over blend_time after engaging and out over release_time. */
static void
step_amount(const struct ctl_model *m, struct ctl_state *s, float dt)
{
	if (s->family == CTL_WAIST) {
		float bt = m->cfg.blend_time;

		s->wamt = bt > 0.0f ? s->wamt + dt / bt : 1.0f;
		if (s->wamt > 1.0f)
			s->wamt = 1.0f;
	} else if (s->family == CTL_POSITION && s->fading) {
		float rt = m->cfg.release_time;

		s->wamt = rt > 0.0f ? s->wamt - dt / rt : 0.0f;
		if (s->wamt <= 0.0f) {
			s->wamt = 0.0f;
			s->fading = 0;
		}
	}
}

/* Which hand drives which limb (docs/design.md §4.1, §4.3).  Position control: arm and
 * sync drive the hand's arm, leg and sync a leg, one leg at a time; the other foot stays
 * planted.  Waist control: both feet planted, arms from the posture.  A clip: the clip
 * drives everything except an arm its table row lets an index-bent hand drive. */
static void
plan_limbs(const struct ctl_model *m, struct ctl_state *s, float dt)
{
	int leg[2] = {-1, -1};
	float ft[2][3] = {{0}};

	for (int h = 0; h < 2; h++) {
		int arm = 0;

		if (s->tracked[h]) {
			if (s->family == CTL_POSITION)
				arm = s->mode[h] == HAND_ARM || s->mode[h] == HAND_SYNC;
			else if (s->family == CTL_MOTION)
				arm = m->cfg.motion[s->motion].arms && s->bent[h][FINGER_INDEX];
		}
		ctl_limb_source(s, LIMB_LEFT_ARM + h, arm ? LSRC_HAND : LSRC_POSE, h);
		if (s->tracked[h] && s->family == CTL_POSITION)
			leg[h] = ctl_hand_leg(h, s->mode[h]);
		if (leg[h] >= 0) {
			vec3 t;

			ctl_foot_target(m, s, h, leg[h], &s->body, t);
			memcpy(ft[h], t, sizeof(ft[h]));
		}
	}
	s->active_leg = ctl_legpick_step(&s->legs, leg, ft, dt, m->cfg.leg_window,
	    m->cfg.leg_hysteresis);
	for (int l = 0; l < 2; l++) {
		int src = s->family == CTL_MOTION ? LSRC_CLIP : LSRC_PLANT, h;

		if (s->family == CTL_POSITION && l == s->active_leg)
			src = LSRC_HAND;

		ctl_limb_source(s, LIMB_LEFT_LEG + l, src, s->legs.active);
		/* the foot target legpick saw is the one the takeover maps (same hand, leg,
		 * norm and body this frame): computed once */
		h = s->limb[LIMB_LEFT_LEG + l].hand;
		ctl_leg_takeover(m, s, LIMB_LEFT_LEG + l, dt,
		    h >= 0 && h < 2 && leg[h] == l ? ft[h] : NULL);
	}
}

/* The body frame hand targets and the knees' and elbows' poles map through: the
 * character's during position and waist control; during a clip, the frame under the
 * moving pelvis with the clip's facing, so a waving hand walks along with the character
 * and the knees bend the way a turning walk faces. */
static void
limb_body(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p,
    struct map_body *b)
{
	versor face;

	if (s->family != CTL_MOTION) {
		*b = s->body;
		return;
	}
	ctl_clip_facing(m, s->motion, p->wrot[m->hips], face);
	b->heading = s->heading;  /* where the clip goes; the frame's own yaw is face's */
	map_body_place(b, p->wpos[m->hips], face);
}

void
ctl_step(const struct ctl_model *m, struct ctl_state *s,
    const struct glove_sample *const glove[2], double dt, struct ctl_pose *pose,
    struct ctl_view *view)
{
	struct map_body lb;

	/* dt > 0 is the contract; anything else (0, negative, NaN) stands still, and one
	 * frame never spans more than a second. */
	if (!(dt > 0.0))
		dt = 0.0;
	else if (dt > 1.0)
		dt = 1.0;
	s->t += dt;
	for (int h = 0; h < 2; h++)
		glove_read(m, s, h, glove[h]);
	map_waist(&m->cfg.range_waist, s->norm[0], s->norm[1], s->waist);
	ctl_pair_measure(s->vel[0].v, s->vel[1].v, &s->pair);
	track_run(m, s, (float)dt);
	s->turn = 0.0f;  /* steer() sets it in the frames it turns */
	step_family(m, s, pose, dt);
	step_amount(m, s, (float)dt);
	plan_limbs(m, s, (float)dt);
	if (s->family == CTL_MOTION)
		ctl_pose_clip(m, s, pose, (float)dt);
	else if (s->family == CTL_WAIST)
		ctl_pose_waist(m, s, pose, s->waist, s->wamt);
	else if (s->fading)
		ctl_pose_waist(m, s, pose, s->wfrozen, s->wamt);
	else
		ctl_pose_position(m, s, pose);
	ctl_pose_fingers(m, s, pose);
	ctl_pose_fk(m, s, pose);
	limb_body(m, s, pose, &lb);
	ctl_pose_limbs(m, s, pose, &lb, (float)dt, view);
	memcpy(s->prev_rot, pose->lrot, (size_t)m->n * sizeof(versor));
	glm_vec3_copy(pose->wpos[m->hips], s->prev_root);
	ctl_view_fill(m, s, pose, view);
}
