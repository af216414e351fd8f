/* fuzz_trace.c - libFuzzer harness for the trace reader (src/core/trace.c).
 * Any input must give either a trace or an error with a line; a parsed sample, written back
 * by the trace writer, must parse again (the writer never emits what the reader refuses). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/trace.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_roundtrip(const struct trace *t)
{
	char buf[512];
	struct trace back;
	struct gp_error err;

	for (size_t i = 0; i < t->nrec && i < 64; i++) {
		int h = trace_format_header(buf, sizeof(buf));
		int n = trace_format_sample(buf + h, sizeof(buf) - (size_t)h, &t->rec[i].s);

		if (n < 0)
			abort();
		if (trace_parse(buf, (size_t)(h + n), "roundtrip", &back, &err) != 0 ||
		    back.nrec != 1)
			abort();
		trace_free(&back);
	}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct trace t;
	struct gp_error err;

	if (trace_parse((const char *)data, size, "fuzz", &t, &err) == 0) {
		check_roundtrip(&t);
		trace_free(&t);
	} else if (err.line <= 0 || err.msg[0] == '\0') {
		abort();
	}
	return 0;
}
