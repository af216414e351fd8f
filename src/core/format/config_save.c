/* SPDX-License-Identifier: MIT */
/* config_save.c - rewriting keys of an INI file in place, atomically, keeping every other
 * byte (comments, blank lines, other keys, inline comments, line endings): calibration. */
#define _XOPEN_SOURCE 700  /* realpath(): POSIX.1-2008 with XSI */
#include "core/format/config.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/base/err.h"
#include "core/base/file.h"
#include "core/base/invoker.h"

#define SAVE_FILE_MAX (1024 * 1024)
#define SAVE_KEYS_MAX 64

/* One line of the old file as inih reads it.  For a key line, [vbeg, vend) is the value
 * without blanks and inline comment: the bytes a new value replaces. */
struct line {
	size_t beg, end, next;  /* [beg, end) without the line ending; next line at next */
	int is_key;
	size_t vbeg, vend;
	char key[GP_ERR_KEY_MAX];
	int section;            /* index of the header line of its section, -1 global */
};

struct save {
	const char *path;
	struct gp_error *err;
	char *old;
	size_t oldlen;
	int existed;
	mode_t mode;
	uid_t uid;
	gid_t gid;
	struct line *lines;
	int nlines;
	const char *eol;
	char *out;
	size_t outlen, outcap;
	int nomem;
};

static int
save_fail(struct save *s, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int
save_fail(struct save *s, int code, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return gp_error_set(s->err, code, s->path, 0, 0, "%s", msg);
}

static int
blank(char c)
{
	return c == ' ' || c == '\t' || c == '\r';
}

/* --- checking what is to be written ---------------------------------------------------- */

/* A value must survive being read back by inih unchanged: one line, no surrounding
 * blanks, and no ';' after a blank (an inline comment). */
static int
check_value(struct save *s, const char *key, const char *v)
{
	size_t n = strlen(v);

	for (size_t i = 0; i < n; i++)
		if ((unsigned char)v[i] < 0x20 || v[i] == 0x7f || (v[i] == ';' && i > 0 &&
		    blank(v[i - 1])))
			return save_fail(s, GP_EINVAL, "%s: the value cannot be written to an INI "
			    "line (control character or ' ;')", key);
	if (n > 0 && (blank(v[0]) || blank(v[n - 1]) || v[0] == ';' || v[0] == '#'))
		return save_fail(s, GP_EINVAL, "%s: the value cannot start or end with a blank "
		    "or start with a comment character", key);
	return GP_OK;
}

/* Each key and value as config_set() takes them (motion.table is checked by name only:
 * setting it would read the table). */
static int
check_pairs(struct save *s, const char *const *keys, const char *const *values, int n)
{
	struct gp_config *c = malloc(sizeof(*c));
	int rc = GP_OK;

	if (c == NULL)
		return save_fail(s, GP_ENOMEM, "out of memory");
	config_defaults(c);
	for (int i = 0; i < n && rc == GP_OK; i++) {
		for (int j = 0; j < i && rc == GP_OK; j++)
			if (strcmp(keys[i], keys[j]) == 0)
				rc = save_fail(s, GP_EINVAL, "%s is given twice", keys[i]);
		if (rc == GP_OK)
			rc = check_value(s, keys[i], values[i]);
		if (rc == GP_OK && strcmp(keys[i], "motion.table") != 0 &&
		    (rc = config_set(c, keys[i], values[i], NULL, 0, s->err)) != GP_OK &&
		    s->err != NULL)
			snprintf(s->err->file, sizeof(s->err->file), "%s", s->path);
	}
	free(c);
	return rc;
}

/* --- the old file ---------------------------------------------------------------------- */

/* The old file, and who owns it: the new file and the backup get the same owner, group
 * and mode, so `sudo glovepup calibrate` leaves the user's file theirs. */
static int
read_old(struct save *s)
{
	struct stat st;

	s->mode = 0644;
	if (stat(s->path, &st) != 0 && errno == ENOENT)
		return GP_OK;
	if (gp_file_read(s->path, SAVE_FILE_MAX, &s->old, &s->oldlen, s->err) != GP_OK)
		return s->err != NULL ? s->err->code : GP_EIO;
	if (stat(s->path, &st) != 0)
		return save_fail(s, GP_EIO, "cannot stat: %s", strerror(errno));
	s->existed = 1;
	s->mode = st.st_mode & 07777;
	s->uid = st.st_uid;
	s->gid = st.st_gid;
	/* replacing by rename needs no write permission on the file itself: ask for it */
	if ((st.st_mode & 0222) == 0 || (geteuid() != 0 &&
	    faccessat(AT_FDCWD, s->path, W_OK, AT_EACCESS) != 0))
		return save_fail(s, GP_EINVAL, "the file is read-only (mode %04o): not replacing "
		    "it (make it writable to save into it)", (unsigned)s->mode);
	return GP_OK;
}

/* Classify one line the way inih does: leading blanks, ';' or '#' comments, "[section]",
 * "name = value" or "name: value" with an inline comment after " ;". */
static void
scan_key(struct save *s, struct line *l, const char *section)
{
	const char *t = s->old, *eq = NULL;
	size_t p = l->beg, nb, ne;

	while (p < l->end && blank(t[p]))
		p++;
	for (size_t i = p; i < l->end && eq == NULL; i++)
		if (t[i] == '=' || t[i] == ':')
			eq = t + i;
	if (p == l->end || t[p] == ';' || t[p] == '#' || eq == NULL)
		return;
	nb = p;
	for (ne = (size_t)(eq - t); ne > nb && blank(t[ne - 1]);)
		ne--;
	if (ne == nb || ne - nb + strlen(section) + 2 > GP_ERR_KEY_MAX)
		return;
	l->is_key = 1;
	snprintf(l->key, sizeof(l->key), "%s%s%.*s", section, *section ? "." : "",
	    (int)(ne - nb), t + nb);
	for (l->vbeg = (size_t)(eq - t) + 1; l->vbeg < l->end && blank(t[l->vbeg]);)
		l->vbeg++;
	for (l->vend = l->vbeg; l->vend < l->end; l->vend++)
		if (t[l->vend] == ';' && blank(t[l->vend - 1]))
			break;
	while (l->vend > l->vbeg && blank(t[l->vend - 1]))
		l->vend--;
}

/* The section a "[name]" line opens (blanks trimmed), or -1 when it is no header. */
static int
scan_section(const struct save *s, const struct line *l, char *sec, size_t n)
{
	const char *t = s->old, *rb;
	size_t p = l->beg, e;

	while (p < l->end && blank(t[p]))
		p++;
	if (p == l->end || t[p] != '[' || (rb = memchr(t + p, ']', l->end - p)) == NULL)
		return -1;
	for (p++; blank(t[p]); p++)
		;
	for (e = (size_t)(rb - t); e > p && blank(t[e - 1]);)
		e--;
	snprintf(sec, n, "%.*s", (int)(e - p), t + p);
	return 0;
}

static int
split_lines(struct save *s)
{
	char sec[GP_ERR_KEY_MAX] = "";
	int cur = -1, cap = 0;

	s->eol = "\n";
	for (size_t p = 0; p < s->oldlen;) {
		const char *nl = memchr(s->old + p, '\n', s->oldlen - p);
		struct line *l;

		if (s->nlines == cap) {
			void *nw = realloc(s->lines, (size_t)(cap = cap ? 2 * cap : 64) *
			    sizeof(*s->lines));

			if (nw == NULL)
				return save_fail(s, GP_ENOMEM, "out of memory");
			s->lines = nw;
		}
		l = &s->lines[s->nlines];
		memset(l, 0, sizeof(*l));
		l->beg = p;
		l->end = nl != NULL ? (size_t)(nl - s->old) : s->oldlen;
		l->next = nl != NULL ? l->end + 1 : s->oldlen;
		if (s->nlines == 0 && l->end > l->beg && s->old[l->end - 1] == '\r' && nl != NULL)
			s->eol = "\r\n";
		if (l->end > l->beg && s->old[l->end - 1] == '\r')
			l->end--;
		if (scan_section(s, l, sec, sizeof(sec)) == 0)
			cur = s->nlines;
		else
			scan_key(s, l, sec);
		l->section = cur;
		p = l->next;
		s->nlines++;
	}
	return GP_OK;
}

/* --- the new text ---------------------------------------------------------------------- */

static void
emit(struct save *s, const char *p, size_t n)
{
	if (s->nomem)
		return;
	if (s->outlen + n + 1 > s->outcap) {
		size_t cap = (s->outlen + n + 1) * 2;
		char *nw = realloc(s->out, cap);

		if (nw == NULL) {
			s->nomem = 1;
			return;
		}
		s->out = nw, s->outcap = cap;
	}
	memcpy(s->out + s->outlen, p, n);
	s->outlen += n;
	s->out[s->outlen] = '\0';
}

static void
emit_str(struct save *s, const char *p)
{
	emit(s, p, strlen(p));
}

/* The longest section of the file that key lies in ("fingers.left" for
 * fingers.left.min), as the index of its last header line; -1 when none. */
static int
home_section(const struct save *s, const char *key, size_t *prefix)
{
	char sec[GP_ERR_KEY_MAX];
	size_t best = 0;
	int at = -1;

	for (int i = 0; i < s->nlines; i++) {
		size_t n;

		if (scan_section(s, &s->lines[i], sec, sizeof(sec)) != 0)
			continue;
		n = strlen(sec);
		if (n > 0 && n >= best && strncmp(key, sec, n) == 0 && key[n] == '.' &&
		    key[n + 1] != '\0')
			best = n, at = i;
	}
	*prefix = best;
	return at;
}

/* The line after which a new key of the section headed at h goes: its last key line. */
static int
insert_after(const struct save *s, int h)
{
	int last = h;

	for (int i = h + 1; i < s->nlines && s->lines[i].section == h; i++)
		if (s->lines[i].is_key)
			last = i;
	return last;
}

static void
emit_key(struct save *s, const char *key, size_t skip, const char *value)
{
	emit_str(s, key + skip);
	emit_str(s, " = ");
	emit_str(s, value);
	emit_str(s, s->eol);
}

static int
ends_blank(const struct save *s)
{
	const char *o = s->out;
	size_t n = s->outlen;

	return n == 0 || (n >= 2 && o[n - 1] == '\n' && (o[n - 2] == '\n' ||
	    (n >= 3 && o[n - 2] == '\r' && o[n - 3] == '\n')));
}

/* Keys whose section the file lacks (after[j] == -1) go into new sections at the end,
 * one header per section, in the order the keys were given. */
static void
append_sections(struct save *s, const char *const *keys, const char *const *values, int n,
    int *after)
{
	for (int j = 0; j < n; j++) {
		size_t sl = (size_t)(strrchr(keys[j], '.') - keys[j]);

		if (after[j] != -1)
			continue;
		if (!ends_blank(s))
			emit_str(s, s->eol);
		emit_str(s, "[");
		emit(s, keys[j], sl);
		emit_str(s, "]");
		emit_str(s, s->eol);
		for (int m = j; m < n; m++)
			if (after[m] == -1 && strrchr(keys[m], '.') - keys[m] == (ptrdiff_t)sl &&
			    strncmp(keys[m], keys[j], sl) == 0) {
				emit_key(s, keys[m], sl + 1, values[m]);
				after[m] = -3;
			}
	}
}

/* Old lines, with new values in place (after[j] == -2) and new keys after the line
 * after[j] >= 0, the last key of their section. */
static void
build(struct save *s, const char *const *keys, const char *const *values, int n,
    int *after, const size_t *skip)
{
	const char *t = s->old;
	int more = 0;

	for (int j = 0; j < n; j++)
		more |= after[j] != -2;
	for (int i = 0; i < s->nlines; i++) {
		const struct line *l = &s->lines[i];
		int k = -1;

		for (int j = 0; l->is_key && j < n; j++)
			if (strcmp(l->key, keys[j]) == 0)
				k = j;
		if (k >= 0) {
			emit(s, t + l->beg, l->vbeg - l->beg);
			emit_str(s, values[k]);
			emit(s, t + l->vend, l->end - l->vend);
		} else {
			emit(s, t + l->beg, l->end - l->beg);
		}
		if (l->next > l->end)
			emit(s, t + l->end, l->next - l->end);
		else if (more)
			emit_str(s, s->eol);  /* the last line had no newline, and more follows */
		for (int j = 0; j < n; j++)
			if (after[j] == i)
				emit_key(s, keys[j], skip[j], values[j]);
	}
	append_sections(s, keys, values, n, after);
}

/* Where each key goes: -2 its own line(s), >= 0 after that line, -1 a new section. */
static void
plan(const struct save *s, const char *const *keys, int n, int *after, size_t *skip)
{
	for (int j = 0; j < n; j++) {
		int h;

		after[j] = -1;
		skip[j] = 0;
		for (int i = 0; i < s->nlines; i++)
			if (s->lines[i].is_key && strcmp(s->lines[i].key, keys[j]) == 0)
				after[j] = -2;
		if (after[j] == -2)
			continue;
		if ((h = home_section(s, keys[j], &skip[j])) >= 0) {
			after[j] = insert_after(s, h);
			skip[j]++;
		}
	}
}

/* --- writing ----------------------------------------------------------------------------- */

static int
make_dirs(struct save *s)
{
	char dir[PATH_MAX];
	char *slash;

	if (snprintf(dir, sizeof(dir), "%s", s->path) >= (int)sizeof(dir))
		return save_fail(s, GP_ELIMIT, "path too long");
	if ((slash = strrchr(dir, '/')) == NULL || slash == dir)
		return GP_OK;
	*slash = '\0';
	for (char *p = dir + 1; ; p++) {
		char c = *p;

		if (c != '/' && c != '\0')
			continue;
		*p = '\0';
		if (mkdir(dir, 0777) != 0 && errno != EEXIST)
			return save_fail(s, GP_EIO, "cannot create directory %s: %s", dir,
			    strerror(errno));
		*p = c;
		if (c == '\0')
			return GP_OK;
	}
}

/* The temporary file lives beside the target, so rename() is atomic (same file system);
 * fsync before rename, so a crash leaves the old file or the new one, never a torn one. */
static int
write_atomic(struct save *s, const char *path, const char *text, size_t len)
{
	char tmp[PATH_MAX + 16], dir[PATH_MAX + 16];
	char *slash;
	int fd, dfd;

	if (snprintf(tmp, sizeof(tmp), "%s.XXXXXX", path) >= (int)sizeof(tmp))
		return save_fail(s, GP_ELIMIT, "path too long");
	if ((fd = mkstemp(tmp)) < 0)
		return save_fail(s, GP_EIO, "cannot create a temporary file beside %s: %s", path,
		    strerror(errno));
	/* the owner first: a chown clears set-id bits, which the fchmod then restores */
	if (s->existed && (fchown(fd, s->uid, s->gid) != 0 && geteuid() == 0)) {
		int e = errno;

		close(fd);
		unlink(tmp);
		return save_fail(s, GP_EIO, "cannot give %s its owner back: %s", tmp, strerror(e));
	}
	if (gp_write_all(fd, text, len, NULL) != 0 || fchmod(fd, s->mode) != 0 || fsync(fd) != 0) {
		int e = errno;

		close(fd);
		unlink(tmp);
		return save_fail(s, GP_EIO, "cannot write %s: %s", tmp, strerror(e));
	}
	if (close(fd) != 0 || rename(tmp, path) != 0) {
		int e = errno;

		unlink(tmp);
		return save_fail(s, GP_EIO, "cannot replace %s: %s", path, strerror(e));
	}
	snprintf(dir, sizeof(dir), "%s", path);
	slash = strrchr(dir, '/');
	if (slash != NULL)
		slash[slash == dir] = '\0';
	if ((dfd = open(slash != NULL ? dir : ".", O_RDONLY | O_CLOEXEC)) >= 0) {
		fsync(dfd);  /* the rename itself is durable once the directory is */
		close(dfd);
	}
	return GP_OK;
}

/* The new text must load, or calibration would leave a file glovepup then rejects. */
static int
verify(struct save *s)
{
	struct gp_config *c = malloc(sizeof(*c));
	int rc;

	if (c == NULL)
		return save_fail(s, GP_ENOMEM, "out of memory");
	config_defaults(c);
	rc = config_parse_string(c, s->out != NULL ? s->out : "", s->path, s->err);
	free(c);
	return rc;
}

static int
save(struct save *s, const char *const *keys, const char *const *values, int n, int flags)
{
	int after[SAVE_KEYS_MAX];
	size_t skip[SAVE_KEYS_MAX];
	char bak[PATH_MAX + 8];
	int rc;

	if ((rc = check_pairs(s, keys, values, n)) != GP_OK || (rc = read_old(s)) != GP_OK ||
	    (rc = split_lines(s)) != GP_OK)
		return rc;
	plan(s, keys, n, after, skip);
	build(s, keys, values, n, after, skip);
	emit(s, "", 0);
	if (s->nomem)
		return save_fail(s, GP_ENOMEM, "out of memory");
	if ((rc = verify(s)) != GP_OK || (rc = make_dirs(s)) != GP_OK)
		return rc;
	if ((flags & CFG_SAVE_BACKUP) && s->existed) {
		if (snprintf(bak, sizeof(bak), "%s.bak", s->path) >= (int)sizeof(bak))
			return save_fail(s, GP_ELIMIT, "path too long");
		if ((rc = write_atomic(s, bak, s->old, s->oldlen)) != GP_OK)
			return rc;
	}
	return write_atomic(s, s->path, s->out, s->outlen);
}

int
config_save_keys(const char *path, const char *const *keys, const char *const *values,
    int n, int flags, struct gp_error *err)
{
	struct save s;
	struct gp_invoker iv;
	struct gp_creds creds = { 0 };
	char real[PATH_MAX];
	int rc;

	gp_error_clear(err);
	memset(&s, 0, sizeof(s));
	s.path = path;
	s.err = err;
	if (path == NULL || path[0] == '\0' || n < 0 || n > SAVE_KEYS_MAX ||
	    (n > 0 && (keys == NULL || values == NULL)))
		return save_fail(&s, GP_EINVAL, "config_save_keys: bad arguments");
	/* under sudo, a file of the user's is written as the user (invoker.h): what is
	 * created is theirs, and their permissions, not root's, decide what may be replaced */
	if (gp_invoker_owns(path, &iv) && gp_as_user(&iv, &creds) != 0)
		return save_fail(&s, GP_EIO, "cannot act as the user sudo runs for (uid %u): %s",
		    (unsigned)iv.uid, strerror(errno));
	/* a symbolic link (a dotfile manager's) stays a link: its target is replaced */
	if (realpath(path, real) != NULL)
		s.path = real;
	rc = save(&s, keys, values, n, flags);
	gp_as_root(&creds);
	free(s.old);
	free(s.lines);
	free(s.out);
	return rc;
}
