/* numfmt.h - fixed-point number text that is the same on every machine and in every
 * locale: the trace writer and the headless JSON output both print numbers through it. */
#ifndef GP_NUMFMT_H
#define GP_NUMFMT_H

#define NUMFMT_MAX 32 /* bytes numfmt_fixed may write */

/* Write v rounded to `decimals` (0..9) places with trailing zeros and a trailing point
 * dropped ("0.5", "2", "-0.25"); a value that rounds to zero prints "0", never "-0".
 * No NUL is written; returns the length (<= NUMFMT_MAX).  The rounding is v * 10^decimals
 * rounded half away from zero in double precision, so it is bit-for-bit reproducible on
 * IEEE-754 machines.  Magnitudes whose scaled value passes 2^62 print as integers (their
 * fraction is below a double's resolution at that size anyway).  A NaN or infinity prints
 * "null" (the JSON spelling; the trace writer refuses such values before formatting). */
int numfmt_fixed(char *buf, double v, int decimals);

/* The text of numfmt_fixed(buf, v, 6), byte for byte, in a tenth of the time: the headless
 * JSON prints every number through it.  numfmt_fixed stays the plain reference, and the
 * tests and tests/fuzz/fuzz_numfmt.c compare the two.  It may leave scratch digits past the returned
 * length, never past NUMFMT_MAX bytes; no NUL. */
int numfmt_fixed6(char *buf, double v);

/* Write the shortest text that num_parse() reads back as exactly v: as a float when
 * as_float (9 significant digits always suffice), else as a double.  Fixed point with up
 * to 9 decimals when that is exact ("0.1", "-2.5", "1000"), else d.ddde[-]N ("1e-07",
 * "3.0000001e+20"); a double that needs more than 10 significant digits gets 10, so it
 * reads back within a relative 1e-9.  Same on every machine and locale; "null" for a NaN or infinity.  No
 * NUL is written; returns the length (<= NUMFMT_MAX). */
int numfmt_shortest(char *buf, double v, int as_float);

#endif
