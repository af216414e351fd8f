/* prepcache.c - entries of the prepared-data cache: keys, the build identity, reading an
 * entry back only when it is intact and holds the very key asked for, atomic writes, and
 * keeping the directory bounded.  Pure apart from getenv, file I/O, the clock (entry
 * ages) and dl_iterate_phdr (the build identity). */
#define _GNU_SOURCE /* dl_iterate_phdr */
#include "core/prepcache.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#if defined(__GLIBC__) || defined(__linux__)
#include <elf.h>
#include <link.h>
#define PC_HAVE_BUILD_ID 1
#endif

#include "core/bigmem.h"
#include "core/err.h"

#define PC_MAGIC "GPPREP1\n"
#define PC_HEAD (8 + 4 * 8) /* magic, key length, payload length, payload hash, 0 */
#define PC_MAX_ENTRY ((size_t)1 << 28)
#define PC_TOUCH_AGE 86400      /* s: how stale an entry's mtime may get before a hit renews it */
#define PC_TMP_AGE 3600         /* s: a temporary file this old is a killed writer's */

void
pc_add(struct pc_buf *b, const void *p, size_t n)
{
	if (b->failed || n == 0)
		return;
	if (b->len + n > b->cap || b->p == NULL) {
		size_t cap = b->cap > 0 ? b->cap : 4096;
		unsigned char *q;

		while (cap < b->len + n && cap < PC_MAX_ENTRY)
			cap *= 2;
		if (cap < b->len + n || (q = realloc(b->p, cap)) == NULL) {
			b->failed = 1;
			return;
		}
		b->p = q;
		b->cap = cap;
	}
	memcpy(b->p + b->len, p, n);
	b->len += n;
}

void
pc_add_field(struct pc_buf *b, const void *p, size_t n)
{
	uint64_t n64 = n;

	pc_add(b, &n64, sizeof(n64));
	pc_add(b, p, n);
}

void
pc_add_str(struct pc_buf *b, const char *s)
{
	pc_add_field(b, s, strlen(s));
}

void
pc_buf_free(struct pc_buf *b)
{
	if (b->tail_file)
		close(b->tail_fd);
	free(b->p);
	memset(b, 0, sizeof(*b));
}


/* Four words at a time, each lane h = (h + w) * odd: a step is a bijection of h, so a
 * change to any one word always changes the result; about half an instruction per byte,
 * which keeps checking a payload far cheaper than rebuilding it.  Not cryptographic:
 * entries are accepted by comparing the whole key, the hash only names and checks. */
unsigned long long
pc_hash(const void *p, size_t n, unsigned long long seed)
{
	static const uint64_t k[4] = {
		0x9e3779b97f4a7c15u, 0xff51afd7ed558ccdu, 0xc4ceb9fe1a85ec53u, 0xd6e8feb86659fd93u
	};
	const unsigned char *s = p;
	uint64_t h[4] = { seed, seed ^ n, ~seed, seed + n }, w[4], r;
	size_t i = 0;

	for (; i + 32 <= n; i += 32) {
		memcpy(w, s + i, 32);
		h[0] = (h[0] + w[0]) * k[0];
		h[1] = (h[1] + w[1]) * k[1];
		h[2] = (h[2] + w[2]) * k[2];
		h[3] = (h[3] + w[3]) * k[3];
	}
	memset(w, 0, sizeof(w));
	memcpy(w, s + i, n - i);
	r = (uint64_t)n;
	for (int j = 0; j < 4; j++) {
		r = (r ^ ((h[j] + w[j]) * k[j])) * k[(j + 1) & 3];
		r ^= r >> 31;
	}
	return r;
}

int
pc_default_dir(char *buf, size_t n)
{
	const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
	int len;

	if (xdg != NULL && xdg[0] == '/')
		len = snprintf(buf, n, "%s/glovepup", xdg);
	else if (home != NULL && home[0] != '\0')
		len = snprintf(buf, n, "%s/.cache/glovepup", home);
	else
		return GP_ENOENT;
	return len >= 0 && (size_t)len < n ? GP_OK : GP_ELIMIT;
}

#ifdef PC_HAVE_BUILD_ID
struct build_walk {
	struct pc_buf *key;
	int ids;       /* 0: the objects' names; 1: their build IDs */
	int missing;
};

/* The GNU build ID of one loaded object, from its PT_NOTE segments; 0 when it has none. */
static int
note_build_id(struct dl_phdr_info *info, struct pc_buf *key)
{
	for (int i = 0; i < info->dlpi_phnum; i++) {
		const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
		const unsigned char *p, *end;

		if (ph->p_type != PT_NOTE)
			continue;
		p = (const unsigned char *)(info->dlpi_addr + ph->p_vaddr);
		end = p + ph->p_memsz;
		while (p + sizeof(ElfW(Nhdr)) <= end) {
			ElfW(Nhdr) nh;
			size_t name_sz, desc_sz;

			memcpy(&nh, p, sizeof(nh));
			name_sz = (nh.n_namesz + 3u) & ~(size_t)3;
			desc_sz = (nh.n_descsz + 3u) & ~(size_t)3;
			if (p + sizeof(nh) + name_sz + desc_sz > end)
				break;
			if (nh.n_type == NT_GNU_BUILD_ID && nh.n_namesz == 4 &&
			    memcmp(p + sizeof(nh), "GNU", 4) == 0 && nh.n_descsz > 0) {
				pc_add_field(key, p + sizeof(nh) + name_sz, nh.n_descsz);
				return 1;
			}
			p += sizeof(nh) + name_sz + desc_sz;
		}
	}
	return 0;
}

/* Every object that computes anything (the program, libm, libcglm, libc, ...): by name in
 * the first pass, by build ID in the second.  The program has no name here; the vDSO has
 * no path and is left out. */
static int
walk_object(struct dl_phdr_info *info, size_t size, void *ctx)
{
	struct build_walk *w = ctx;
	const char *name = info->dlpi_name != NULL ? info->dlpi_name : "";

	(void)size;
	if (name[0] != '\0' && name[0] != '/')
		return 0;
	if (!w->ids)
		pc_add_str(w->key, name);
	else if (!note_build_id(info, w->key))
		w->missing = 1;
	return 0;
}
#endif

void
pc_key_begin(struct pc_buf *key, const char *kind)
{
	memset(key, 0, sizeof(*key));
	pc_add_str(key, PC_MAGIC);
	pc_add_str(key, kind);
}

/* The loaded objects' names are part of the slot, their build IDs only compared: a
 * rebuild replaces its entries, while two programs that load different libraries (the
 * lean glovepup and glovepup-full) keep entries of their own instead of replacing each
 * other's at every start. */
int
pc_key_slot(struct pc_buf *key)
{
#ifdef PC_HAVE_BUILD_ID
	{
		struct build_walk w = {key, 0, 0};

		dl_iterate_phdr(walk_object, &w);
		key->slot = key->len;
		w.ids = 1;
		dl_iterate_phdr(walk_object, &w);
		if (!w.missing && !key->failed)
			return 0;
	}
#else
	key->slot = key->len;
#endif
	pc_buf_free(key);
	return -1;
}

/* The tail's length is not in the key: it is what the entry's key length leaves. */
void
pc_key_tail(struct pc_buf *key, const void *p, size_t n)
{
	if (key->tail_file)
		close(key->tail_fd);
	key->tail_file = 0;
	key->tail = p;
	key->tail_len = n;
}

int
pc_key_tail_file(struct pc_buf *key, const char *path, size_t max)
{
	struct stat st;
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);

	if (fd < 0)
		return -1;
	if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < 0 ||
	    (uint64_t)st.st_size > max) {
		close(fd);
		return -1;
	}
	pc_key_tail(key, NULL, (size_t)st.st_size);
	key->tail_fd = fd;
	key->tail_file = 1;
	return 0;
}

static int
entry_path(const char *dir, const struct pc_buf *key, char *buf, size_t n)
{
	unsigned long long a = pc_hash(key->p, key->slot, 1), b = pc_hash(key->p, key->slot, 2);
	int len = snprintf(buf, n, "%s/%016llx%016llx", dir, a, b);

	return len >= 0 && (size_t)len < n - 16 ? 0 : -1;
}

static int
read_all(int fd, unsigned char *p, size_t n)
{
	while (n > 0) {
		ssize_t k = read(fd, p, n);

		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			return -1;
		p += k;
		n -= (size_t)k;
	}
	return 0;
}

/* The pieces compared are read into scratch memory of 2 * PC_PIECE bytes that pc_get takes
 * where the payload goes next: not the stack, whose pages this deep are still fresh. */
#define PC_PIECE ((size_t)16384)

/* Whether the next n bytes of fd are p's, read a piece at a time: the stored copy of a key
 * is as large as the files it holds, and need not be in memory all at once. */
static int
same_bytes(int fd, const void *p, size_t n, unsigned char *piece)
{
	const unsigned char *q = p;

	while (n > 0) {
		size_t k = n < PC_PIECE ? n : PC_PIECE;

		if (read_all(fd, piece, k) != 0 || memcmp(piece, q, k) != 0)
			return 0;
		q += k;
		n -= k;
	}
	return 1;
}

/* The same for two files, the second (the key's file) ending there too. */
static int
same_file_bytes(int fd, int src, size_t n, unsigned char *a)
{
	unsigned char *b = a + PC_PIECE;

	while (n > 0) {
		size_t k = n < PC_PIECE ? n : PC_PIECE;

		if (read_all(fd, a, k) != 0 || read_all(src, b, k) != 0 || memcmp(a, b, k) != 0)
			return 0;
		n -= k;
	}
	/* a file that grew since fstat is not the file the entry was made from */
	return read(src, a, 1) == 0;
}

static unsigned char *
take(struct gp_arena *arena, size_t n)
{
	return arena != NULL ? gp_arena_alloc(arena, n) : malloc(n);
}

static void
give_back(struct gp_arena *arena, unsigned char *p)
{
	if (arena != NULL)
		gp_arena_undo(arena, p);
	else
		free(p);
}

static int
same_key(int fd, const struct pc_buf *key, struct gp_arena *arena)
{
	unsigned char *scratch = take(arena, 2 * PC_PIECE);
	int same = scratch != NULL && same_bytes(fd, key->p, key->len, scratch) &&
	    (key->tail_file ? same_file_bytes(fd, key->tail_fd, key->tail_len, scratch) :
	    same_bytes(fd, key->tail, key->tail_len, scratch));

	if (scratch != NULL)
		give_back(arena, scratch);
	return same;
}

int
pc_get(const char *dir, const struct pc_buf *key, struct gp_arena *arena,
    unsigned char **payload, size_t *len)
{
	char path[1200];
	unsigned char head[PC_HEAD];
	uint64_t klen, plen, phash, zero;
	struct stat st;
	int fd, ok = 0;

	*payload = NULL;
	*len = 0;
	if (dir == NULL || key->failed || key->p == NULL || entry_path(dir, key, path,
	    sizeof(path)) != 0)
		return 0;
	fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0)
		return 0;
	if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < PC_HEAD ||
	    (uint64_t)st.st_size > PC_MAX_ENTRY || read_all(fd, head, PC_HEAD) != 0)
		goto out;
	memcpy(&klen, head + 8, 8);
	memcpy(&plen, head + 16, 8);
	memcpy(&phash, head + 24, 8);
	memcpy(&zero, head + 32, 8);
	/* the sizes must add up to the file exactly: a truncated or padded entry is refused */
	if (memcmp(head, PC_MAGIC, 8) != 0 || zero != 0 || klen != key->len + key->tail_len ||
	    plen > PC_MAX_ENTRY || (uint64_t)st.st_size != PC_HEAD + klen + plen)
		goto out;
	if (!same_key(fd, key, arena) || (*payload = take(arena, plen + 1)) == NULL)
		goto out;
	if (read_all(fd, *payload, plen) != 0 || pc_hash(*payload, plen, 4) != phash) {
		give_back(arena, *payload);
		*payload = NULL;
		goto out;
	}
	*len = plen;
	ok = 1;
	/* an entry in use stays young for pc_trim, which removes the oldest first: touched
	 * at most once a day, so a start rarely writes anything */
	if (st.st_mtime < time(NULL) - PC_TOUCH_AGE)
		(void)futimens(fd, NULL);
out:
	close(fd);
	return ok;
}

static int
write_all(int fd, const void *p, size_t n)
{
	const unsigned char *s = p;

	while (n > 0) {
		ssize_t k = write(fd, s, n);

		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			return -1;
		s += k;
		n -= (size_t)k;
	}
	return 0;
}

void
pc_put(const char *dir, const struct pc_buf *key, const void *payload, size_t len)
{
	char path[1200], tmp[1300];
	unsigned char head[PC_HEAD];
	uint64_t v[4] = {key->len + key->tail_len, len, 0, 0};
	int fd = -1, rc;

	if (dir == NULL || key->failed || key->p == NULL || key->tail_file ||
	    entry_path(dir, key, path, sizeof(path)) != 0)
		return;
	v[2] = pc_hash(payload, len, 4); /* v[3] is reserved, 0 */
	memcpy(head, PC_MAGIC, 8);
	memcpy(head + 8, v, sizeof(v));
	if (mkdir(dir, 0700) != 0 && errno == ENOENT) {
		/* ~/.cache itself may not exist yet; nothing further up is created */
		char parent[1200];
		char *slash;

		snprintf(parent, sizeof(parent), "%s", dir);
		if ((slash = strrchr(parent, '/')) != NULL && slash != parent) {
			*slash = '\0';
			if (mkdir(parent, 0700) == 0)
				(void)mkdir(dir, 0700);
		}
	}
	for (int k = 0; k < 100 && fd < 0; k++) {
		snprintf(tmp, sizeof(tmp), "%s.%ld.%d.tmp", path, (long)getpid(), k);
		fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
		if (fd < 0 && errno != EEXIST)
			return;
	}
	if (fd < 0)
		return;
	rc = write_all(fd, head, sizeof(head));
	if (rc == 0)
		rc = write_all(fd, key->p, key->len);
	if (rc == 0)
		rc = write_all(fd, key->tail, key->tail_len);
	if (rc == 0)
		rc = write_all(fd, payload, len);
	if (close(fd) != 0)
		rc = -1;
	if (rc != 0 || rename(tmp, path) != 0) {
		(void)unlink(tmp);
		return;
	}
	pc_trim(dir, PC_CACHE_MAX, time(NULL));
}

/* Whether name is one this cache writes: an entry (32 hex digits), or *tmp set, a
 * temporary file (an entry's name, ".PID.K.tmp"). */
static int
cache_name(const char *name, int *tmp)
{
	size_t n = strspn(name, "0123456789abcdef");
	const char *r = name + n;

	if (n != 32)
		return 0;
	*tmp = 0;
	if (*r == '\0')
		return 1;
	if (*r++ != '.' || strspn(r, "0123456789") == 0)
		return 0;
	r += strspn(r, "0123456789");
	if (*r++ != '.' || strspn(r, "0123456789") == 0)
		return 0;
	r += strspn(r, "0123456789");
	*tmp = 1;
	return strcmp(r, ".tmp") == 0;
}

struct old_entry {
	struct timespec mtime;
	unsigned long long size;
	char name[40];
};

static int
older_first(const void *a, const void *b)
{
	const struct old_entry *x = a, *y = b;

	if (x->mtime.tv_sec != y->mtime.tv_sec)
		return x->mtime.tv_sec < y->mtime.tv_sec ? -1 : 1;
	if (x->mtime.tv_nsec != y->mtime.tv_nsec)
		return x->mtime.tv_nsec < y->mtime.tv_nsec ? -1 : 1;
	return strcmp(x->name, y->name);
}

void
pc_trim(const char *dir, unsigned long long max, time_t now)
{
	DIR *d = opendir(dir);
	struct old_entry *e = NULL;
	struct dirent *de;
	size_t n = 0, cap = 0;
	unsigned long long total = 0;
	int dfd;

	if (d == NULL)
		return;
	dfd = dirfd(d);
	while ((de = readdir(d)) != NULL) {
		struct stat st;
		int tmp;

		if (!cache_name(de->d_name, &tmp) ||
		    fstatat(dfd, de->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 ||
		    !S_ISREG(st.st_mode))
			continue;
		if (tmp) {
			/* a writer finishes in well under a second: this one was killed */
			if (st.st_mtime < now - PC_TMP_AGE)
				(void)unlinkat(dfd, de->d_name, 0);
			continue;
		}
		total += (unsigned long long)st.st_size;
		if (n == cap) {
			size_t c = cap > 0 ? 2 * cap : 64;
			struct old_entry *q = realloc(e, c * sizeof(*q));

			if (q == NULL)
				break;  /* trimmed next time */
			e = q;
			cap = c;
		}
		e[n].mtime = st.st_mtim;
		e[n].size = (unsigned long long)st.st_size;
		memcpy(e[n].name, de->d_name, 33); /* an entry's name is 32 digits */
		n++;
	}
	if (total > max && e != NULL) {
		/* down to three quarters, so that the next few writes do not trim again */
		qsort(e, n, sizeof(*e), older_first);
		for (size_t i = 0; i < n && total > max / 4 * 3; i++)
			if (unlinkat(dfd, e[i].name, 0) == 0)
				total -= e[i].size;
	}
	free(e);
	closedir(d);
}
