/* compose.c - layout, the text-run list, the frame hash and the painter: the only code
 * that turns a composed frame into curses calls. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "tui/hash.h"
#include "tui/tui_curses.h"

void
tui_text(struct tui *T, int y, int x, int w, int style, const char *fmt, ...)
{
	struct tui_run *r;
	va_list ap;

	if (T->nruns >= TUI_MAX_RUNS || y < 0 || x < 0)
		return;
	r = &T->runs[T->nruns++];
	r->y = (short)y, r->x = (short)x, r->w = (short)(w < TUI_RUN_MAX ? w : TUI_RUN_MAX - 1);
	r->style = (unsigned char)style;
	va_start(ap, fmt);
	vsnprintf(r->s, sizeof r->s, fmt, ap);
	va_end(ap);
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

/* Compose the frame and return its hash: the figure canvas, every text run, and the
 * terminal size, so the loop can skip painting an unchanged frame. */
uint64_t
tui_compose(struct tui *T)
{
	uint64_t h = HASH_SEED;

	T->nruns = 0;
	canvas_clear(&T->cv);
	if (T->L.too_small) {
		compose_small(T);
	} else {
		figure_panel_draw(T);
		glove_panel_draw(T, 0);
		glove_panel_draw(T, 1);
		mode_panel_draw(T);
		motion_panel_draw(T);
		bar_panel_draw(T);
		h = canvas_hash(&T->cv, h);
	}
	h = hash_int(h, T->L.cols);
	h = hash_int(h, T->L.rows);
	for (int i = 0; i < T->nruns; i++) {
		const struct tui_run *r = &T->runs[i];

		h = hash_int(h, (long)r->y << 32 | (long)r->x << 16 | (long)r->w << 4 | r->style);
		h = hash_bytes(h, r->s, strlen(r->s));
	}
	return h;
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

static void
paint_cell(struct tui *T, int col, int row)
{
	const struct tui_rect *f = &T->L.fig;
	uint32_t wc;
	int ink;

	if (col < 0 || row < 0 || col >= f->w || row >= f->h)
		return;
	if (!canvas_cell(&T->cv, col, row, &wc, &ink)) {
		mvaddch(f->y + row, f->x + col, ' ');
		return;
	}
	attr_t a = style_attr(T, ink_style(ink));

	if (T->cv.mode == CANVAS_BRAILLE) {
		wchar_t w[2] = { (wchar_t)wc, 0 };
		cchar_t cc;

		setcchar(&cc, w, a, (short)PAIR_NUMBER(a), NULL);
		mvadd_wch(f->y + row, f->x + col, &cc);
	} else {
		mvaddch(f->y + row, f->x + col, (chtype)wc | a);
	}
}

/* Repaint only the union of the cells the figure lit last time and lights now: the cost
 * follows the drawing, not the screen (docs/performance.md §3.2). */
static void
paint_figure(struct tui *T)
{
	const struct canvas *c = &T->cv;
	int x0 = c->x0, y0 = c->y0, x1 = c->x1, y1 = c->y1;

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
	for (int r = y0; r <= y1; r++)
		for (int k = x0; k <= x1; k++)
			paint_cell(T, k, r);
	T->prev_x0 = c->x0, T->prev_y0 = c->y0, T->prev_x1 = c->x1, T->prev_y1 = c->y1;
}

void
tui_paint(struct tui *T)
{
	if (T->force) {
		erase();  /* never clear(): that forces a full repaint of the terminal */
		T->prev_x0 = 0, T->prev_x1 = -1;
		T->force = 0;
	}
	if (!T->L.too_small)
		paint_figure(T);
	for (int i = 0; i < T->nruns; i++) {
		const struct tui_run *r = &T->runs[i];
		int w = r->w;

		if (r->y >= T->L.rows || r->x >= T->L.cols)
			continue;
		if (r->x + w > T->L.cols)
			w = T->L.cols - r->x;
		attrset(style_attr(T, r->style));
		if (w > 0)
			mvprintw(r->y, r->x, "%-*.*s", w, w, r->s);
		else
			mvaddnstr(r->y, r->x, r->s, T->L.cols - r->x);
	}
	attrset(A_NORMAL);
	move(T->L.rows - 1, T->L.cols - 1);
	wnoutrefresh(stdscr);
	doupdate();
	T->paints++;
}
