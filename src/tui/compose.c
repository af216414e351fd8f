/* SPDX-License-Identifier: MIT */
/* compose.c - layout, the text-run list and the painter, which compares a frame's runs
 * with the last paint's: the only code that turns a composed frame into curses calls. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "tui/tui_curses.h"

/* The fast paths: most runs are one character or a fixed string, and vsnprintf would be
 * most of the composition's cost. */
static struct tui_run *
new_run(struct tui *T, int y, int x, int w, int style)
{
	struct tui_run *r;

	if (T->nruns >= TUI_MAX_RUNS || y < 0 || x < 0)
		return NULL;
	r = &T->runs[T->nruns++];
	r->y = (short)y, r->x = (short)x, r->w = (short)(w < TUI_RUN_MAX ? w : TUI_RUN_MAX - 1);
	r->style = (unsigned char)style;
	return r;
}

/* The formats the panels use, without printf: %s %c %d %ld %f with the '-' flag, a width
 * and a precision.  Output is byte for byte what vsnprintf gives (test_compose.c checks).
 * Returns 0 when the format needs more than this, or a number lies within a hair of a
 * rounding tie or is huge or not finite: the caller then uses vsnprintf, which rounds the
 * exact binary value. */
struct outbuf { char *p, *end; };

static void
out_put(struct outbuf *o, const char *s, size_t n, int width, int left)
{
	int pad = width > (int)n ? width - (int)n : 0;

	for (; !left && pad > 0 && o->p < o->end; pad--)
		*o->p++ = ' ';
	if (n > (size_t)(o->end - o->p))
		n = (size_t)(o->end - o->p);
	memcpy(o->p, s, n);
	o->p += n;
	for (; left && pad > 0 && o->p < o->end; pad--)
		*o->p++ = ' ';
}

/* Digits of |v| rounded to prec decimals into d (reversed); returns the count, or 0 when
 * printf must decide (a near tie, a huge value, not finite).  Below 1e9 the product's
 * rounding error is under 1e-7, so away from a tie the nearest integer is printf's. */
static int
fixed_digits(char *d, double v, int prec)
{
	static const double scale[4] = { 1.0, 10.0, 100.0, 1000.0 };
	double a = fabs(v) * scale[prec], fl, fr;
	long q;
	int n = 0;

	if (!(a < 1e9))
		return 0;
	fl = floor(a);
	fr = a - fl;
	if (fabs(fr - 0.5) < 1e-6)
		return 0;
	q = (long)fl + (fr > 0.5);
	for (int i = 0; i < prec; i++, q /= 10)
		d[n++] = (char)('0' + q % 10);
	if (prec > 0)
		d[n++] = '.';
	do
		d[n++] = (char)('0' + q % 10);
	while ((q /= 10) > 0);
	return n;
}

static int
out_double(struct outbuf *o, double v, int width, int prec, int left)
{
	char d[40], t[40];
	int n = prec <= 3 ? fixed_digits(d, v, prec) : 0, k = 0;

	if (n == 0)
		return 0;
	if (signbit(v))
		t[k++] = '-';  /* printf keeps the sign of a negative that rounds to zero */
	while (n > 0)
		t[k++] = d[--n];
	out_put(o, t, (size_t)k, width, left);
	return 1;
}

static void
out_long(struct outbuf *o, long v, int width, int left)
{
	char t[24];
	unsigned long u = v < 0 ? 0UL - (unsigned long)v : (unsigned long)v;
	int n = sizeof t;

	do
		t[--n] = (char)('0' + u % 10);
	while ((u /= 10) > 0);
	if (v < 0)
		t[--n] = '-';
	out_put(o, t + n, sizeof t - (size_t)n, width, left);
}

static int
read_int(const char **f)
{
	int v = 0;

	while (**f >= '0' && **f <= '9')
		v = v * 10 + (*(*f)++ - '0');
	return v;
}

static int
format_run(char *buf, size_t size, const char *f, va_list ap, size_t *len)
{
	struct outbuf o = { buf, buf + size - 1 };

	for (; *f != '\0'; f++) {
		int left = 0, width, prec = -1, lng = 0;

		if (*f != '%') {
			if (o.p < o.end)
				*o.p++ = *f;
			continue;
		}
		if (*++f == '-')
			left = 1, f++;
		width = read_int(&f);
		if (*f == '.')
			f++, prec = read_int(&f);
		if (*f == 'l')
			lng = 1, f++;
		switch (*f) {
		case 's': {
			const char *a = va_arg(ap, const char *);
			size_t n = strlen(a);

			out_put(&o, a, prec >= 0 && (size_t)prec < n ? (size_t)prec : n, width, left);
			break;
		}
		case 'c': {
			char ch = (char)va_arg(ap, int);

			out_put(&o, &ch, 1, width, left);
			break;
		}
		case 'd':
			if (prec >= 0)
				return 0;
			out_long(&o, lng ? va_arg(ap, long) : va_arg(ap, int), width, left);
			break;
		case 'f':
			if (!out_double(&o, va_arg(ap, double), width, prec < 0 ? 6 : prec, left))
				return 0;
			break;
		case '%':
			if (o.p < o.end)
				*o.p++ = '%';
			break;
		default:
			return 0;
		}
	}
	*o.p = '\0';
	*len = (size_t)(o.p - buf);
	return 1;
}

/* Length and whether every byte is printable ASCII (0x20..0x7e), once, for the painter;
 * eight bytes at a time: a byte is outside the range when it has its top bit, when
 * subtracting 0x20 borrows, or when it equals 0x7f (x ^ 0x7f is zero). */
#define ONES 0x0101010101010101ULL
#define HIGHS 0x8080808080808080ULL

static void
finish_run(struct tui_run *r, size_t n)
{
	uint64_t bad = 0, w, z;
	size_t i = 0;

	for (; i + 8 <= n; i += 8) {
		memcpy(&w, r->s + i, 8);
		z = w ^ (0x7f * ONES);
		bad |= w | ((w - 0x20 * ONES) & ~w) | ((z - ONES) & ~z);
	}
	for (; i < n; i++) {
		unsigned char c = (unsigned char)r->s[i];

		bad |= c < 0x20 || c >= 0x7f ? HIGHS : 0;
	}
	r->len = (short)n;
	r->ascii = (bad & HIGHS) == 0;
}

void
tui_text(struct tui *T, int y, int x, int w, int style, const char *fmt, ...)
{
	struct tui_run *r = new_run(T, y, x, w, style);
	va_list ap, aq;
	size_t n;

	if (r == NULL)
		return;
	va_start(ap, fmt);
	va_copy(aq, ap);
	if (!format_run(r->s, sizeof r->s, fmt, ap, &n)) {
		vsnprintf(r->s, sizeof r->s, fmt, aq);
		n = strlen(r->s);
	}
	va_end(aq);
	va_end(ap);
	finish_run(r, n);
}

void
tui_char(struct tui *T, int y, int x, int style, char ch)
{
	struct tui_run *r = new_run(T, y, x, 1, style);

	if (r != NULL) {
		r->s[0] = ch, r->s[1] = '\0';
		r->len = ch != '\0';
		r->ascii = (unsigned char)ch >= 0x20 && (unsigned char)ch < 0x7f;
	}
}

void
tui_str(struct tui *T, int y, int x, int w, int style, const char *s)
{
	struct tui_run *r = new_run(T, y, x, w, style);
	size_t n = strlen(s);

	if (r == NULL)
		return;
	if (n >= sizeof r->s)
		n = sizeof r->s - 1;
	memcpy(r->s, s, n);
	r->s[n] = '\0';
	finish_run(r, n);
}

/* Right-align v with dec decimals and a sign in width characters at p; returns the end.
 * printf's %+6.2f costs thousands of instructions, and a frame prints a few dozen numbers.
 * NaN prints "nan"; magnitudes are clamped to 999999 (a display, not a record). */
char *
tui_fmt_num(char *p, double v, int width, int dec)
{
	static const double scale[4] = { 1.0, 10.0, 100.0, 1000.0 };
	char tmp[24];
	int n = 0, neg;
	long q;

	if (dec < 0)
		dec = 0;
	if (dec > 3)
		dec = 3;
	if (v != v) {
		memcpy(tmp, "nan", 3);
		n = 3;
	} else {
		neg = v < 0.0;
		if (v > 999999.0 || v < -999999.0)
			v = neg ? -999999.0 : 999999.0;
		q = lrint((neg ? -v : v) * scale[dec]);
		if (q == 0)
			neg = 0;  /* no "-0.00" */
		for (int d = 0; d < dec || q > 0 || d <= dec; d++) {
			tmp[n++] = (char)('0' + q % 10);
			q /= 10;
			if (d + 1 == dec)
				tmp[n++] = '.';
			if (d >= dec && q == 0)
				break;
		}
		tmp[n++] = neg ? '-' : '+';
		for (int i = 0; i < n / 2; i++) {
			char c = tmp[i];

			tmp[i] = tmp[n - 1 - i];
			tmp[n - 1 - i] = c;
		}
	}
	for (int i = n; i < width; i++)
		*p++ = ' ';
	memcpy(p, tmp, (size_t)n);
	return p + n;
}

void
tui_layout_compute(struct tui_layout *L, int cols, int rows)
{
	/* the panel column grows with wide terminals (longer reasons), up to 64 cells; the
	 * figure keeps the rest */
	int side = TUI_SIDE_COLS + (cols > TUI_MIN_COLS ? (cols - TUI_MIN_COLS) / 3 : 0);
	int fw, gw;

	if (side > 64)
		side = 64;
	fw = cols - side;
	gw = side / 2;
	memset(L, 0, sizeof *L);
	L->cols = cols, L->rows = rows;
	L->too_small = cols < TUI_MIN_COLS || rows < TUI_MIN_ROWS;
	if (L->too_small)
		return;
	L->fig = (struct tui_rect){ 0, 0, fw, rows - 2 };
	L->glove[0] = (struct tui_rect){ fw, 0, gw, TUI_GLOVE_ROWS };
	L->glove[1] = (struct tui_rect){ fw + gw, 0, gw, TUI_GLOVE_ROWS };
	L->mode = (struct tui_rect){ fw, TUI_GLOVE_ROWS, side, TUI_MODE_ROWS };
	L->motion = (struct tui_rect){ fw, TUI_GLOVE_ROWS + TUI_MODE_ROWS, side,
	    rows - 2 - TUI_GLOVE_ROWS - TUI_MODE_ROWS };
	L->help_row = rows - 2;
	L->status_row = rows - 1;
}

static void
compose_small(struct tui *T)
{
	int y = T->L.rows / 2 - 1;

	tui_text(T, y > 0 ? y : 0, 0, 0, ST_WARN, "make me bigger");
	tui_text(T, y + 1, 0, 0, ST_NORMAL, "%dx%d, need %dx%d", T->L.cols, T->L.rows,
	    TUI_MIN_COLS, TUI_MIN_ROWS);
	tui_text(T, y + 2, 0, 0, ST_DIM, "q quits");
}

/* Compose the frame: the figure canvas and every text run. */
void
tui_compose(struct tui *T)
{
	T->nruns = 0;
	canvas_clear(&T->cv);
	if (T->L.too_small) {
		compose_small(T);
		return;
	}
	if (T->help) {
		help_panel_draw(T);
		bar_panel_draw(T);
		return;
	}
	figure_panel_draw(T);
	glove_panel_draw(T, 0);
	glove_panel_draw(T, 1);
	mode_panel_draw(T);
	motion_panel_draw(T);
	bar_panel_draw(T);
}

static attr_t
style_attr(const struct tui *T, int st)
{
	/* colour pairs 1.. follow enum tui_style; without colour, attributes carry meaning */
	static const attr_t mono[ST_COUNT] = {
		[ST_DIM] = A_DIM, [ST_BOLD] = A_BOLD, [ST_TITLE] = A_BOLD, [ST_OK] = A_BOLD,
		[ST_WARN] = A_REVERSE | A_BOLD, [ST_MARK] = A_BOLD, [ST_REVERSE] = A_REVERSE,
	};
	attr_t a = mono[st];

	if (T->colour && st > ST_NORMAL && st != ST_REVERSE && st != ST_BOLD)
		a = (a & (A_BOLD | A_REVERSE)) | COLOR_PAIR(st);
	if (T->colour && st == ST_DIM)
		a = COLOR_PAIR(st);
	return a;
}

static int
ink_style(int ink)
{
	static const int map[INK_COUNT] = { ST_NORMAL, ST_DIM, ST_DIM, ST_NORMAL, ST_LEFT,
		ST_RIGHT, ST_MARK };

	return ink >= 0 && ink < INK_COUNT ? map[ink] : ST_NORMAL;
}

/* Send one figure cell (dot bits or glyph, and ink); the caller has checked that it
 * differs from what is shown (most cells of a moving figure stay as they were, and each
 * curses call costs a few hundred instructions). */
static void
paint_cell(struct tui *T, int col, int row, uint8_t dot, uint8_t ink)
{
	const struct tui_rect *f = &T->L.fig;

	T->shown_dot[row][col] = dot;
	T->shown_ink[row][col] = dot != 0 ? ink : 0;
	if (dot == 0) {
		mvaddch(f->y + row, f->x + col, ' ');
		return;
	}
	attr_t a = style_attr(T, ink_style(ink));

	if (T->cv.mode == CANVAS_BRAILLE) {
		wchar_t w[2] = { (wchar_t)(0x2800 + dot), 0 };
		cchar_t cc;

		setcchar(&cc, w, a, (short)PAIR_NUMBER(a), NULL);
		mvadd_wch(f->y + row, f->x + col, &cc);
	} else {
		mvaddch(f->y + row, f->x + col, (chtype)dot | a);
	}
}

/* Repaint one canvas row's cells [x0, x1] that differ from the screen; 1 if any did.  A
 * row the same as shown (the common case) costs two memcmp. */
static int
paint_figure_row(struct tui *T, int r, int x0, int x1)
{
	const struct canvas *c = &T->cv;
	const uint8_t *dot = c->mode == CANVAS_BRAILLE ? c->bits[r] : (const uint8_t *)c->glyph[r];
	const uint8_t *ink = c->ink[r];
	size_t n = (size_t)(x1 - x0 + 1);
	int painted = 0;

	if (memcmp(dot + x0, T->shown_dot[r] + x0, n) == 0 &&
	    memcmp(ink + x0, T->shown_ink[r] + x0, n) == 0)
		return 0;
	for (int k = x0; k <= x1; k++) {
		uint8_t d = dot[k], sd = T->shown_dot[r][k];

		/* blank shows blank whatever its ink; a lit cell, its dots and its ink */
		if (d == sd && (d == 0 || ink[k] == T->shown_ink[r][k]))
			continue;
		paint_cell(T, k, r, d, ink[k]);
		painted = 1;
	}
	return painted;
}

/* Repaint only the union of the cells the figure lit last time and lights now: the cost
 * follows the drawing, not the screen (docs/performance.md §3.2).  Marks the screen rows
 * it touched in rows[]. */
static int
paint_figure(struct tui *T, unsigned char *rows)
{
	const struct canvas *c = &T->cv;
	int x0 = c->x0, y0 = c->y0, x1 = c->x1, y1 = c->y1, any = 0;

	if (T->prev_x0 <= T->prev_x1) {
		if (x0 > x1) {
			x0 = T->prev_x0, y0 = T->prev_y0, x1 = T->prev_x1, y1 = T->prev_y1;
		} else {
			x0 = x0 < T->prev_x0 ? x0 : T->prev_x0;
			y0 = y0 < T->prev_y0 ? y0 : T->prev_y0;
			x1 = x1 > T->prev_x1 ? x1 : T->prev_x1;
			y1 = y1 > T->prev_y1 ? y1 : T->prev_y1;
		}
	}
	/* both boxes lie inside the canvas, which the layout keeps inside the figure panel */
	for (int r = y0; r <= y1; r++) {
		if (!paint_figure_row(T, r, x0, x1))
			continue;
		if (r >= 0 && r + T->L.fig.y < CANVAS_MAX_ROWS)
			rows[r + T->L.fig.y] = 1;
		any = 1;
	}
	T->prev_x0 = c->x0, T->prev_y0 = c->y0, T->prev_x1 = c->x1, T->prev_y1 = c->y1;
	return any;
}

/* The painter repaints cells, not runs.  A span is a stretch of one screen row whose
 * content may differ from what is shown: the cells where a run changed (only those, when
 * it kept its place, width and style), the whole old and new places of a run that moved,
 * appeared or vanished, and the figure rows the figure repainted.  Inside the spans every
 * run is repainted in list order, so an overlay (a marker on a box line) stays on top;
 * outside them every run shows what it showed, and nothing is sent.  Repainting only these
 * keeps the curses calls, and doupdate's comparisons, proportional to what changed. */
struct span { short y, x0, x1; };

#define TUI_SPAN_ROWS 512   /* rows with a span index; a taller screen scans every span */
#define TUI_MAX_SPANS (3 * TUI_MAX_RUNS + CANVAS_MAX_ROWS)

struct spans {
	int n, rows;          /* rows indexed: the screen's, at most TUI_SPAN_ROWS */
	struct span sp[TUI_MAX_SPANS];
	short first[TUI_SPAN_ROWS + 1];  /* spans of row y: sorted[first[y] .. first[y + 1]) */
	short sorted[TUI_MAX_SPANS];
	unsigned char whole[TUI_MAX_RUNS]; /* this run's whole place is already a span */
};

static int
run_width(const struct tui_run *r)
{
	int w = r->w > 0 ? r->w : r->len;

	return w > 0 ? w : 1;
}

static void
add_span(struct spans *S, int y, int x0, int x1)
{
	if (S->n < TUI_MAX_SPANS && y >= 0)
		S->sp[S->n++] = (struct span){ (short)y, (short)x0, (short)x1 };
}

static void
add_whole(struct spans *S, const struct tui_run *r)
{
	add_span(S, r->y, r->x, r->x + run_width(r) - 1);
}

static char
cell_at(const struct tui_run *r, int i)
{
	return i < r->len ? r->s[i] : ' ';
}

/* Run i against the last paint's run i. */
static void
diff_run(struct spans *S, const struct tui_run *a, const struct tui_run *b, int i)
{
	int w, lo, hi;

	if (a->y == b->y && a->x == b->x && a->w == b->w && a->style == b->style &&
	    a->len == b->len && memcmp(a->s, b->s, (size_t)a->len) == 0)
		return;
	if (a->y != b->y || a->x != b->x || a->w != b->w || a->style != b->style ||
	    (a->w <= 0 && a->len != b->len) || !a->ascii || !b->ascii) {
		/* moved, restyled, resized, or a byte is not a cell: both places whole */
		add_whole(S, a), add_whole(S, b);
		S->whole[i] = 1;
		return;
	}
	w = run_width(a);
	for (lo = 0; lo < w && cell_at(a, lo) == cell_at(b, lo); lo++)
		;
	if (lo == w)
		return;  /* differs only past its width, which is not shown */
	for (hi = w - 1; cell_at(a, hi) == cell_at(b, hi); hi--)
		;
	add_span(S, a->y, a->x + lo, a->x + hi);
}

static void
index_spans(struct spans *S)
{
	short count[TUI_SPAN_ROWS];

	memset(count, 0, sizeof(short) * (size_t)S->rows);
	for (int i = 0; i < S->n; i++)
		if (S->sp[i].y < S->rows)
			count[S->sp[i].y]++;
	S->first[0] = 0;
	for (int y = 0; y < S->rows; y++)
		S->first[y + 1] = (short)(S->first[y] + count[y]);
	memset(count, 0, sizeof(short) * (size_t)S->rows);
	for (int i = 0; i < S->n; i++) {
		int y = S->sp[i].y;

		if (y < S->rows)
			S->sorted[S->first[y] + count[y]++] = (short)i;
	}
}

/* The spans of r's row: indices lo..hi into sorted, or (a row past the index) every span. */
static const struct span *
row_span(const struct spans *S, const struct tui_run *r, int k)
{
	return &S->sp[r->y < S->rows ? S->sorted[k] : k];
}

static void
row_range(const struct spans *S, const struct tui_run *r, int *lo, int *hi)
{
	*lo = 0, *hi = S->n;
	if (r->y < S->rows)
		*lo = S->first[r->y], *hi = S->first[r->y + 1];
}

static int
touches(const struct spans *S, const struct tui_run *r)
{
	int lo, hi, x1 = r->x + run_width(r) - 1;

	row_range(S, r, &lo, &hi);
	for (int k = lo; k < hi; k++) {
		const struct span *s = row_span(S, r, k);

		if (s->y == r->y && s->x0 <= x1 && r->x <= s->x1)
			return 1;
	}
	return 0;
}

static void
find_spans(const struct tui *T, struct spans *S, const unsigned char *figrows)
{
	int hi = T->nruns > T->prev_nruns ? T->nruns : T->prev_nruns, grew;

	S->n = 0;
	S->rows = T->L.rows < TUI_SPAN_ROWS ? T->L.rows : TUI_SPAN_ROWS;
	memset(S->whole, 0, sizeof S->whole);
	for (int i = 0; i < hi; i++) {
		if (i >= T->prev_nruns)
			add_whole(S, &T->runs[i]), S->whole[i] = 1;
		else if (i >= T->nruns)
			add_whole(S, &T->prev_runs[i]);
		else
			diff_run(S, &T->runs[i], &T->prev_runs[i], i);
	}
	for (int y = 0; y < T->L.rows && y < CANVAS_MAX_ROWS; y++)
		if (figrows[y])
			add_span(S, y, T->L.fig.x, T->L.fig.x + T->L.fig.w - 1);
	index_spans(S);
	/* a run that is not plain ASCII is repainted whole (its cells are not its bytes), so
	 * its whole place becomes a span too, until no such run is left half covered */
	do {
		grew = 0;
		for (int i = 0; i < T->nruns; i++) {
			if (T->runs[i].ascii || S->whole[i] || !touches(S, &T->runs[i]))
				continue;
			add_whole(S, &T->runs[i]);
			S->whole[i] = 1;
			grew = 1;
		}
		if (grew)
			index_spans(S);
	} while (grew);
}

/* Paint cells [c0, c1] of run r (clipped to the screen).  Printable ASCII (nearly every
 * run) goes in as ready-made cells: waddnstr decodes each byte as a multibyte character,
 * a few hundred instructions a cell.  Anything else (a UTF-8 file name in the status line)
 * takes the decoding path, whole. */
static void
paint_cells(const struct tui *T, const struct tui_run *r, int c0, int c1)
{
	chtype cells[TUI_RUN_MAX];
	char buf[TUI_RUN_MAX];
	int w = run_width(r), n = r->len;
	attr_t a = style_attr(T, r->style);

	if (r->y >= T->L.rows || r->x >= T->L.cols)
		return;
	if (r->x + w > T->L.cols)
		w = T->L.cols - r->x;
	c0 = c0 < 0 ? 0 : c0;
	c1 = c1 >= w ? w - 1 : c1;
	if (c0 > c1)
		return;
	if (r->ascii) {
		/* padded with spaces to the run's width: that erases what a longer text left */
		for (int i = c0; i <= c1; i++)
			cells[i - c0] = (chtype)(unsigned char)cell_at(r, i) | a;
		mvaddchnstr(r->y, r->x + c0, cells, c1 - c0 + 1);
		return;
	}
	memcpy(buf, r->s, (size_t)(n < w ? n : w));
	if (n < w)
		memset(buf + n, ' ', (size_t)(w - n));
	attrset(a);
	mvaddnstr(r->y, r->x, buf, w);
	attrset(A_NORMAL);
}

/* Repaint run r where it meets a span (all of it when everything is repainted). */
static void
paint_run(const struct tui *T, const struct spans *S, const struct tui_run *r, int all)
{
	int x1 = r->x + run_width(r) - 1, lo, hi;

	if (all || (!r->ascii && touches(S, r))) {
		paint_cells(T, r, 0, x1 - r->x);  /* whole (its place is a span) */
		return;
	}
	row_range(S, r, &lo, &hi);
	for (int k = lo; k < hi; k++) {
		const struct span *s = row_span(S, r, k);

		if (s->y == r->y && s->x0 <= x1 && r->x <= s->x1)
			paint_cells(T, r, (s->x0 > r->x ? s->x0 : r->x) - r->x,
			    (s->x1 < x1 ? s->x1 : x1) - r->x);
	}
}

int
tui_paint(struct tui *T)
{
	static struct spans S;  /* per-frame scratch, too big for the stack; one painter */
	unsigned char figrows[CANVAS_MAX_ROWS];
	struct tui_run *swap;
	int all = T->force, fig = 0;

	memset(figrows, 0, sizeof figrows);
	if (T->force) {
		/* erase(), not clear(): a clear resends every cell.  Only when the terminal may
		 * show something curses does not know (after a resize the terminal reflowed or
		 * scrolled the old screen; Ctrl-L; back from a suspend) is it cleared. */
		erase();
		if (T->clear)
			clearok(curscr, TRUE);
		T->clear = 0;
		T->prev_x0 = 0, T->prev_x1 = -1;
		memset(T->shown_dot, 0, sizeof T->shown_dot);
		memset(T->shown_ink, 0, sizeof T->shown_ink);
		T->force = 0;
	}
	if (!T->L.too_small)
		fig = paint_figure(T, figrows);
	S.n = 0, S.rows = 0;
	if (!all)
		find_spans(T, &S, figrows);
	if (!all && !fig && S.n == 0)
		return 0;  /* the same frame: no curses work, nothing sent */
	for (int i = 0; i < T->nruns; i++)
		paint_run(T, &S, &T->runs[i], all);
	swap = T->prev_runs, T->prev_runs = T->runs, T->runs = swap;
	T->prev_nruns = T->nruns;
	attrset(A_NORMAL);
	move(T->L.rows - 1, T->L.cols - 1);
	wnoutrefresh(stdscr);
	doupdate();
	T->paints++;
	return 1;
}
