/* err.c - filling and formatting struct gp_error. */
#include "core/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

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
