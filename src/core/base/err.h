/* SPDX-License-Identifier: MIT */
/* err.h - errors as values: a code, and where (file, line, column, key) and why.
 * The core never prints; callers format a gp_error with gp_error_format(). */
#ifndef GP_ERR_H
#define GP_ERR_H

#include <stddef.h>
#include <stdio.h>

enum gp_code {
	GP_OK = 0,
	GP_ENOMEM = -1,  /* allocation failed */
	GP_EIO = -2,     /* open, read or write failed; msg carries strerror */
	GP_EPARSE = -3,  /* malformed input */
	GP_ERANGE = -4,  /* a value outside its allowed range */
	GP_ELIMIT = -5,  /* input exceeds a hard limit (depth, joints, line length) */
	GP_EINVAL = -6,  /* a caller passed something invalid */
	GP_ENOENT = -7,  /* a named thing (joint, clip, key) does not exist */
	GP_EINPUT = -8   /* an input file cannot be opened: missing, a directory, no access */
};

#define GP_ERR_FILE_MAX 256
#define GP_ERR_KEY_MAX 96
#define GP_ERR_MSG_MAX 320

struct gp_error {
	int code;                    /* enum gp_code; GP_OK when nothing failed */
	char file[GP_ERR_FILE_MAX];  /* "" when not about a file */
	int line;                    /* 1-based; 0 = unknown */
	int col;                     /* 1-based; 0 = unknown */
	char key[GP_ERR_KEY_MAX];    /* configuration key or directive, "" if none */
	char msg[GP_ERR_MSG_MAX];
	/* Set by the caller before a read, kept by gp_error_clear and gp_error_set: the file
	 * being read was named by a trace, not by the user, so its readers name the line and
	 * what they expected and never quote the file's content (a trace shared in a bug
	 * report must not make glovepup print a file from its folder).  It counts only when
	 * it is GP_NO_QUOTE, so an uncleared error on the stack cannot turn it on. */
	int no_quote;
};

#define GP_NO_QUOTE 0x4e6f5174

/* Does e ask its readers not to quote the file (no_quote above)? */
int gp_error_no_quote(const struct gp_error *e);

/* Fill *e (when e is not NULL) and return code, so callers can `return gp_error_set(...)`. */
int gp_error_set(struct gp_error *e, int code, const char *file, int line, int col,
    const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Reset *e to "no error" (no_quote stays as the caller set it). */
void gp_error_clear(struct gp_error *e);

/* "FILE:LINE:COL: msg", leaving out the parts that are unknown, with the file name and
 * the message passed through gp_escape (so input quoted in either cannot reach a
 * terminal raw).  Returns snprintf's count. */
int gp_error_format(const struct gp_error *e, char *buf, size_t n);

/* Length of the valid UTF-8 sequence at s (at most `left` bytes, left > 0), or 0 when it
 * is not one (overlong forms, surrogates and code points past U+10FFFF included). */
int gp_utf8_len(const unsigned char *s, size_t left);

/* Input text made safe to quote in a message: printable ASCII and valid UTF-8 as they are,
 * '\n', '\r' and '\t' as those two-character escapes, other control bytes (ESC, BEL, DEL)
 * as "\xNN", each byte of invalid UTF-8 as '?'.  At most max bytes of src[0 .. len) are
 * shown ("..." follows when more were left out); dst (n > 0) is always NUL-terminated and
 * never ends in a cut escape or sequence.  Returns dst. */
char *gp_escape(char *dst, size_t n, const char *src, size_t len, size_t max);

/* Input text quoted from a file the user named: src up to its first byte that is not
 * printable (a control byte, invalid UTF-8, or a byte order mark), at most max bytes and
 * n - 1, so a binary file shows nothing past its first odd byte.  Returns dst. */
char *gp_quote_cut(char *dst, size_t n, const char *src, size_t max);

#endif
