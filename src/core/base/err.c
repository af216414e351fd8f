/* SPDX-License-Identifier: MIT */
/* err.c - filling and formatting struct gp_error, and the escaping of input quoted in
 * messages (shared by every reader, so a hostile file cannot drive the terminal). */
#include "core/base/err.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

int
gp_error_no_quote(const struct gp_error *e)
{
	return e != NULL && e->no_quote == GP_NO_QUOTE;
}

void
gp_error_clear(struct gp_error *e)
{
	if (e != NULL) {
		int keep = gp_error_no_quote(e);

		memset(e, 0, sizeof(*e));
		e->no_quote = keep ? GP_NO_QUOTE : 0;
	}
}

int
gp_error_set(struct gp_error *e, int code, const char *file, int line, int col,
    const char *fmt, ...)
{
	va_list ap;

	if (e == NULL)
		return code;
	e->code = code;
	snprintf(e->file, sizeof(e->file), "%s", file != NULL ? file : "");
	e->line = line;
	e->col = col;
	va_start(ap, fmt);
	vsnprintf(e->msg, sizeof(e->msg), fmt, ap);
	va_end(ap);
	return code;
}

int
gp_utf8_len(const unsigned char *s, size_t left)
{
	unsigned c = s[0];
	int n;
	uint32_t cp;

	if (c < 0xc2 || c > 0xf4)
		return 0;
	n = c < 0xe0 ? 2 : c < 0xf0 ? 3 : 4;
	if ((size_t)n > left)
		return 0;
	cp = c & (0x7f >> n);
	for (int i = 1; i < n; i++) {
		if ((s[i] & 0xc0) != 0x80)
			return 0;
		cp = cp << 6 | (s[i] & 0x3f);
	}
	if ((n == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) ||
	    (n == 4 && (cp < 0x10000 || cp > 0x10ffff)))
		return 0;
	return n;
}

char *
gp_quote_cut(char *dst, size_t n, const char *src, size_t max)
{
	const unsigned char *u = (const unsigned char *)src;
	size_t i = 0, lim = max < n ? max : n - 1;

	if (n == 0)
		return dst;
	while (i < lim && u[i] != '\0') {
		int l = u[i] >= 0x20 && u[i] < 0x7f ? 1 : u[i] >= 0x80 ?
		    gp_utf8_len(u + i, lim - i) : 0;

		if (l == 0 || (l == 3 && memcmp(u + i, "\xef\xbb\xbf", 3) == 0))
			break;
		i += (size_t)l;
	}
	memcpy(dst, src, i);
	dst[i] = '\0';
	return dst;
}

char *
gp_escape(char *dst, size_t n, const char *src, size_t len, size_t max)
{
	const unsigned char *u = (const unsigned char *)src;
	size_t o = 0, i = 0, lim = len < max ? len : max;

	if (n == 0)
		return dst;
	while (i < lim) {
		char one[8];
		size_t k;
		int l = 1;

		if (u[i] >= 0x20 && u[i] < 0x7f) {
			one[0] = (char)u[i], k = 1;
		} else if (u[i] == '\n' || u[i] == '\r' || u[i] == '\t') {
			one[0] = '\\', one[1] = u[i] == '\n' ? 'n' : u[i] == '\r' ? 'r' : 't', k = 2;
		} else if (u[i] < 0x80) {
			snprintf(one, sizeof(one), "\\x%02x", u[i]), k = 4;
		} else if ((l = gp_utf8_len(u + i, lim - i)) > 0) {
			memcpy(one, u + i, (size_t)l), k = (size_t)l;
		} else {
			one[0] = '?', k = 1, l = 1;
		}
		if (o + k + 3 >= n)
			break;
		memcpy(dst + o, one, k);
		o += k;
		i += (size_t)l;
	}
	if (i < len && o + 3 < n) {
		memcpy(dst + o, "...", 3);
		o += 3;
	}
	dst[o] = '\0';
	return dst;
}

int
gp_error_format(const struct gp_error *e, char *buf, size_t n)
{
	/* a file name is shown whole; its worst case (every byte a 4-byte escape) is cut */
	char file[GP_ERR_FILE_MAX * 2], msg[GP_ERR_MSG_MAX * 2];

	gp_escape(file, sizeof(file), e->file, strlen(e->file), sizeof(e->file));
	gp_escape(msg, sizeof(msg), e->msg, strlen(e->msg), sizeof(e->msg));
	if (file[0] == '\0')
		return snprintf(buf, n, "%s", msg);
	if (e->line <= 0)
		return snprintf(buf, n, "%s: %s", file, msg);
	if (e->col <= 0)
		return snprintf(buf, n, "%s:%d: %s", file, e->line, msg);
	return snprintf(buf, n, "%s:%d:%d: %s", file, e->line, e->col, msg);
}
