/* compose.c - layout, the text-run list, the frame hash and the painter: the only code
 * that turns a composed frame into curses calls. */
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

void
tui_text(struct tui *T, int y, int x, int w, int style, const char *fmt, ...)
{
	struct tui_run *r = new_run(T, y, x, w, style);
	va_list ap;

	if (r == NULL)
		return;
	va_start(ap, fmt);
	vsnprintf(r->s, sizeof r->s, fmt, ap);
	va_end(ap);
}

void
tui_char(struct tui *T, int y, int x, int style, char ch)
{
	struct tui_run *r = new_run(T, y, x, 1, style);

	if (r != NULL)
		r->s[0] = ch, r->s[1] = '\0';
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

/* What a figure cell shows, as one number: code point | ink << 24, or 0 when blank. */
static inline uint32_t
cell_key(const struct canvas *c, int row, int col)
{
	if (c->mode == CANVAS_BRAILLE)
		return c->bits[row][col] ? (0x2800u + c->bits[row][col]) |
		    (uint32_t)c->ink[row][col] << 24 : 0;
	return c->glyph[row][col] ? (uint32_t)(unsigned char)c->glyph[row][col] |
	    (uint32_t)c->ink[row][col] << 24 : 0;
}

/* Send one figure cell; the caller has checked that it differs from what is shown
 * (most cells of a moving figure stay as they were, and each curses call costs a few
 * hundred instructions). */
static void
paint_cell(struct tui *T, int col, int row, uint32_t key)
{
	const struct tui_rect *f = &T->L.fig;

	T->shown[row][col] = key;
	if (key == 0) {
		mvaddch(f->y + row, f->x + col, ' ');
		return;
	}
	attr_t a = style_attr(T, ink_style((int)(key >> 24)));

	if (T->cv.mode == CANVAS_BRAILLE) {
		wchar_t w[2] = { (wchar_t)(key & 0xffffffu), 0 };
		cchar_t cc;

		setcchar(&cc, w, a, (short)PAIR_NUMBER(a), NULL);
		mvadd_wch(f->y + row, f->x + col, &cc);
	} else {
		mvaddch(f->y + row, f->x + col, (chtype)(key & 0xffu) | a);
	}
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
		int painted = 0;

		for (int k = x0; k <= x1; k++) {
			uint32_t key = cell_key(c, r, k);

			if (T->shown[r][k] != key) {
				paint_cell(T, k, r, key);
				painted = 1;
			}
		}
		if (painted && r >= 0 && r + T->L.fig.y < CANVAS_MAX_ROWS)
			rows[r + T->L.fig.y] = 1;
		any |= painted;
	}
	T->prev_x0 = c->x0, T->prev_y0 = c->y0, T->prev_x1 = c->x1, T->prev_y1 = c->y1;
	return any;
}

static int
run_same(const struct tui_run *a, const struct tui_run *b)
{
	return a->y == b->y && a->x == b->x && a->w == b->w && a->style == b->style &&
	    strcmp(a->s, b->s) == 0;
}

/* Which runs to repaint: those that changed since the last paint, and every run that
 * shares cells with a changed or vanished one (runs overlay others: a marker on a box
 * line), repainted in order so the overlay stays on top.  Repainting only these keeps the
 * curses calls, and doupdate's comparisons, proportional to what changed. */
struct span { short y, x0, x1; };

static int
run_end(const struct tui_run *r)
{
	int w = r->w > 0 ? r->w : (int)strlen(r->s);

	return r->x + (w > 0 ? w : 1) - 1;
}

static int
changed_spans(const struct tui *T, struct span *sp, int max)
{
	int n = 0;

	for (int i = 0; i < T->nruns && n < max; i++)
		if (i >= T->prev_nruns || !run_same(&T->runs[i], &T->prev_runs[i]))
			sp[n++] = (struct span){ T->runs[i].y, T->runs[i].x,
			    (short)run_end(&T->runs[i]) };
	for (int i = 0; i < T->prev_nruns && n < max; i++)
		if (i >= T->nruns || !run_same(&T->runs[i], &T->prev_runs[i]))
			sp[n++] = (struct span){ T->prev_runs[i].y, T->prev_runs[i].x,
			    (short)run_end(&T->prev_runs[i]) };
	return n;
}

static int
overlaps(const struct tui_run *r, const struct span *sp, int n)
{
	int x1 = run_end(r);

	for (int i = 0; i < n; i++)
		if (sp[i].y == r->y && sp[i].x0 <= x1 && r->x <= sp[i].x1)
			return 1;
	return 0;
}

static void
paint_run(const struct tui *T, const struct tui_run *r)
{
	char buf[TUI_RUN_MAX];
	int w = r->w, n = (int)strlen(r->s);

	if (r->y >= T->L.rows || r->x >= T->L.cols)
		return;
	if (w <= 0)
		w = n;
	if (r->x + w > T->L.cols)
		w = T->L.cols - r->x;
	if (w <= 0)
		return;
	/* pad with spaces to the run's width: that erases what a longer text left there */
	memcpy(buf, r->s, (size_t)(n < w ? n : w));
	if (n < w)
		memset(buf + n, ' ', (size_t)(w - n));
	attrset(style_attr(T, r->style));
	mvaddnstr(r->y, r->x, buf, w);
}

int
tui_paint(struct tui *T)
{
	unsigned char figrows[CANVAS_MAX_ROWS];
	struct span sp[2 * TUI_MAX_RUNS];
	struct tui_run *swap;
	int all = T->force, nsp, fig = 0;

	memset(figrows, 0, sizeof figrows);
	if (T->force) {
		erase();  /* never clear(): that forces a full repaint of the terminal */
		T->prev_x0 = 0, T->prev_x1 = -1;
		memset(T->shown, 0, sizeof T->shown);
		T->force = 0;
	}
	if (!T->L.too_small)
		fig = paint_figure(T, figrows);
	nsp = all ? 0 : changed_spans(T, sp, 2 * TUI_MAX_RUNS);
	if (!all && !fig && nsp == 0)
		return 0;  /* the same frame: no curses work, nothing sent */
	for (int i = 0; i < T->nruns; i++) {
		const struct tui_run *r = &T->runs[i];
		int y = r->y < CANVAS_MAX_ROWS ? r->y : 0;

		/* a run over the figure (its title) is repainted when the figure touched its row */
		if (all || overlaps(r, sp, nsp) || (figrows[y] && r->x < T->L.fig.x + T->L.fig.w))
			paint_run(T, r);
	}
	swap = T->prev_runs, T->prev_runs = T->runs, T->runs = swap;
	T->prev_nruns = T->nruns;
	attrset(A_NORMAL);
	move(T->L.rows - 1, T->L.cols - 1);
	wnoutrefresh(stdscr);
	doupdate();
	T->paints++;
	return 1;
}
