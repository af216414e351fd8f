/* prepcache.h - the cache of prepared model data (key postures, clips in the character's
 * terms) under $XDG_CACHE_HOME/glovepup, so a start does not parse and retarget every
 * BVH file again.  An entry is accepted only when it holds an exact copy of every input
 * byte it was made from (the file's content, the character, the parameters and the build
 * of the program and its libraries): it can be missing, never stale. */
#ifndef GP_PREPCACHE_H
#define GP_PREPCACHE_H

#include <stddef.h>
#include <time.h>

/* A growable byte buffer: a key being built, or a payload.  After an allocation failure
 * `failed` is set and further additions are ignored (such a key is never looked up). */
struct pc_buf {
	unsigned char *p;
	size_t len, cap;
	size_t slot;   /* a key's first `slot` bytes name its file (pc_key_slot) */
	const void *tail; /* a key's last bytes, not copied (pc_key_tail) */
	size_t tail_len;
	int tail_fd;      /* or a file's bytes, read as they are compared (pc_key_tail_file) */
	int tail_file;
	int failed;
};

void pc_add(struct pc_buf *b, const void *p, size_t n);
/* n, then n bytes: so that two fields can never run into each other. */
void pc_add_field(struct pc_buf *b, const void *p, size_t n);
void pc_add_str(struct pc_buf *b, const char *s);
void pc_buf_free(struct pc_buf *b);

/* $XDG_CACHE_HOME/glovepup, or ~/.cache/glovepup when XDG_CACHE_HOME is unset, empty or
 * relative (the XDG rule).  0, GP_ENOENT when neither is set, GP_ELIMIT when too long. */
int pc_default_dir(char *buf, size_t n);

/* Start a key for an entry of this kind ("clip", "posture"). */
void pc_key_begin(struct pc_buf *key, const char *kind);

/* Adds the names of the libraries loaded, and with the key so far they name the entry's
 * file (its slot); what follows is only compared: the build identity, added here (the
 * program and every library it loaded, by GNU build ID), then the files' contents.  So a
 * rebuild or an edited file replaces its entry instead of adding one, and two programs
 * that load different libraries keep one each.  Returns 0, or -1 with *key freed when the
 * build cannot be identified (then nothing is cached). */
int pc_key_slot(struct pc_buf *key);

/* The key ends with these n bytes, which must stay valid while the key is used. */
void pc_key_tail(struct pc_buf *key, const void *p, size_t n);
/* The key ends with the bytes of the regular file path (at most max), compared with an
 * entry's a piece at a time as they are read, so that a hit never holds the file in
 * memory.  0, or -1 when it is not such a file (then the caller reads it its own way and
 * reports what is wrong).  To store, give the bytes that were used with pc_key_tail. */
int pc_key_tail_file(struct pc_buf *key, const char *path, size_t max);

/* The payload stored under key in dir: 1 with *payload and *len when an intact entry holds
 * exactly this key, else 0 (absent, unreadable, another key in the same slot, truncated or
 * corrupt: the caller rebuilds and stores).  The payload is read into memory of its own,
 * never mapped from the entry (a file truncated under a mapping would fault on access):
 * from arena when it is not NULL (its latest allocation, which gp_arena_undo can give
 * back; on 0 nothing is left allocated), else malloc'd for the caller to free. */
struct gp_arena;
int pc_get(const char *dir, const struct pc_buf *key, struct gp_arena *arena,
    unsigned char **payload, size_t *len);

/* Store payload under key: a temporary file renamed into place, so a reader sees the old
 * entry or the new one, never half of one.  Failures are silent (no cache).  The
 * directory is created (mode 0700), and its parent (~/.cache) when that is missing. */
void pc_put(const char *dir, const struct pc_buf *key, const void *payload, size_t len);

/* The entries' bytes at most, before pc_put removes the least recently used. */
#define PC_CACHE_MAX ((unsigned long long)256 << 20)

/* Tidy dir (pc_put does, after each entry it stores): remove temporary files over an
 * hour old (a writer killed mid-entry) and, when the entries hold more than max bytes,
 * entries by age of their mtime, oldest first, down to three quarters of max (a hit
 * renews an entry's mtime once a day, so that is least recently used first).  Only names
 * this cache writes are touched: anything else in dir is left alone.  Removing an entry
 * another process is reading is harmless (it reads what it opened). */
void pc_trim(const char *dir, unsigned long long max, time_t now);

/* The 64-bit hash the entries use (slot names, payload check), exposed for the tests. */
unsigned long long pc_hash(const void *p, size_t n, unsigned long long seed);

#endif
