/* num.h - decimal number parsing that ignores the C locale, shared by every text parser
 * (BVH, traces, configuration).  Fast for the short numbers real files hold. */
#ifndef GP_NUM_H
#define GP_NUM_H

enum num_status {
	NUM_OK = 0,
	NUM_NOT_NUMBER, /* no number starts at s (this includes "nan", "inf", hex) */
	NUM_RANGE,      /* overflows a double; underflow quietly gives 0 or a subnormal */
	NUM_TOO_LONG    /* a token longer than NUM_TOKEN_MAX characters */
};

#define NUM_TOKEN_MAX 400

/* Parse [+-]digits[.digits][(e|E)[+-]digits] (".5", "5.", "-0", "1e-013" included) from s,
 * reading no further than end.  On NUM_OK, *out is the correctly rounded value and *stop
 * points just past the number; the caller decides whether what follows is acceptable. */
int num_parse(const char *s, const char *end, double *out, const char **stop);

/* Parse a whole NUL-terminated string (leading/trailing blanks allowed) as one number. */
int num_parse_str(const char *s, double *out);

#endif
