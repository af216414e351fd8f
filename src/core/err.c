/* err.c - filling and formatting struct gp_error. */
#include "core/err.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

FILE *
gp_input_open(const char *path, struct gp_error *e)
{
	FILE *f = fopen(path, "rb");
	struct stat st;

	if (f == NULL) {
		gp_error_set(e, GP_EINPUT, path, 0, 0, "%s", strerror(errno));
		return NULL;
	}
	if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
		fclose(f);
		gp_error_set(e, GP_EINPUT, path, 0, 0, "%s", strerror(EISDIR));
		return NULL;
	}
	return f;
}

void
gp_error_clear(struct gp_error *e)
{
	if (e != NULL)
		memset(e, 0, sizeof(*e));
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
gp_error_format(const struct gp_error *e, char *buf, size_t n)
{
	if (e->file[0] == '\0')
		return snprintf(buf, n, "%s", e->msg);
	if (e->line <= 0)
		return snprintf(buf, n, "%s: %s", e->file, e->msg);
	if (e->col <= 0)
		return snprintf(buf, n, "%s:%d: %s", e->file, e->line, e->msg);
	return snprintf(buf, n, "%s:%d:%d: %s", e->file, e->line, e->col, e->msg);
}
