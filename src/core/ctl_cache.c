/* ctl_cache.c - the key postures and clips of a model through the prepared-data cache
 * (prepcache.h): what each one's key holds, and a clip's entry.  A posture or clip is a
 * function of its file's bytes, the character it is fitted to and the program's build;
 * its key holds all of them, so an entry is never used for anything else. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctl_int.h"
#include "core/file.h"
#include "core/prepcache.h"
#include "core/retarget.h"

int
ctl_cache_key(struct pc_buf *key, const char *kind, const struct ctl_model *m,
    const char *path, int param)
{
	const struct skel *s = &m->skel;
	int32_t v[3] = {s->n, m->hips, param};
	size_t n = (size_t)s->n;

	pc_key_begin(key, kind);
	pc_add_str(key, path);
	pc_add_field(key, v, sizeof(v));
	pc_add_field(key, s->parent, n * sizeof(*s->parent));
	pc_add_field(key, s->is_end, n * sizeof(*s->is_end));
	pc_add_field(key, s->name, n * sizeof(*s->name));
	pc_add_field(key, s->offset, n * sizeof(*s->offset));
	pc_add_field(key, m->rest_lpos, n * sizeof(*m->rest_lpos));
	if (pc_key_slot(key) != 0)
		return -1;
	if (key->failed || pc_key_tail_file(key, path, BVH_MAX_FILE_BYTES) != 0) {
		pc_buf_free(key);
		return -1;
	}
	return 0;
}

/* A clip entry: the clip (clip_pack), then the load report in a fixed size. */
struct entry_report {
	int32_t mapped;
	uint32_t wlen;
	char warning[sizeof(((struct rt_report *)0)->warning)];
};

/* On success the clip's rotations are p, in the model's arena. */
static int
clip_from_entry(struct clip *c, struct rt_report *rep, unsigned char *p, size_t len,
    const struct skel *chr)
{
	struct entry_report r;

	if (len < sizeof(r))
		return 0;
	memcpy(&r, p + len - sizeof(r), sizeof(r));
	if (r.wlen >= sizeof(r.warning) || r.warning[r.wlen] != '\0' ||
	    !clip_unpack(c, p, len - sizeof(r), chr))
		return 0;
	c->rot_lent = 1;
	rep->mapped = r.mapped;
	memcpy(rep->warning, r.warning, (size_t)r.wlen + 1);
	return 1;
}

int
ctl_load_clip(struct ctl_model *m, struct clip *c, const char *path,
    const char *map_path, int cyclic, struct rt_report *rep, const char *cache,
    struct gp_error *err)
{
	struct pc_buf key, entry;
	unsigned char *p = NULL;
	char *text = NULL;
	size_t len = 0, plen = 0;
	int rc, keyed;

	/* a map file is read by the retargeting itself, so its bytes are not in a key */
	if (cache == NULL || map_path != NULL)
		return rt_load_clip(c, path, NULL, map_path, &m->skel, cyclic, rep, err);
	memset(c, 0, sizeof(*c));
	memset(rep, 0, sizeof(*rep));
	gp_error_clear(err);
	keyed = ctl_cache_key(&key, "clip", m, path, cyclic) == 0;
	if (keyed && pc_get(cache, &key, &m->arena, &p, &plen) &&
	    clip_from_entry(c, rep, p, plen, &m->skel)) {
		pc_buf_free(&key);
		return GP_OK;
	}
	if (p != NULL)
		gp_arena_undo(&m->arena, p);
	if ((rc = gp_file_read(path, BVH_MAX_FILE_BYTES, &text, &len, err)) != GP_OK) {
		if (keyed)
			pc_buf_free(&key);
		return rc;
	}
	/* built from the very bytes the stored key will hold: an edit meanwhile cannot
	 * slip in */
	rc = rt_clip_from_text(c, text, len, path, NULL, NULL, &m->skel, cyclic, rep, err);
	if (keyed)
		pc_key_tail(&key, text, len);
	if (rc == GP_OK && keyed) {
		struct entry_report r;

		memset(&r, 0, sizeof(r));
		r.mapped = rep->mapped;
		r.wlen = (uint32_t)strnlen(rep->warning, sizeof(r.warning) - 1);
		memcpy(r.warning, rep->warning, r.wlen);
		memset(&entry, 0, sizeof(entry));
		clip_pack(c, &entry);
		pc_add(&entry, &r, sizeof(r));
		if (!entry.failed)
			pc_put(cache, &key, entry.p, entry.len);
		pc_buf_free(&entry);
	}
	if (keyed)
		pc_buf_free(&key);
	free(text);
	return rc;
}
