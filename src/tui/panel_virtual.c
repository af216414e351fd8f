/* SPDX-License-Identifier: MIT */
/* panel_virtual.c - keys and mouse for the virtual glove (key map in glovepup(1)):
 * Tab selects the left hand, the right hand or both; arrows move across (x) and forward
 * (z), PgUp/PgDn up and down (y); f thrusts forward fast (a punch or a kick); y p r and
 * Y P R turn yaw, pitch and roll by +-15 degrees; 1-5 toggle thumb..pinky; 0 centres both
 * hands; a mouse drag moves the selected hand in the screen plane. */
#include "input/virtual.h"
#include "tui/tui_curses.h"

/* metres per terminal cell of mouse drag */
#define DRAG_SCALE 0.02f

static int drag_x = -1, drag_y = -1;

static int
mouse_key(struct tui *T, const MEVENT *m)
{
	struct virtual_glove *vg = T->o->vg;

	if (m->bstate & BUTTON1_PRESSED) {
		drag_x = m->x, drag_y = m->y;
		return TUI_KEY_HANDLED;
	}
	if (drag_x < 0)
		return TUI_KEY_HANDLED;
	virtual_nudge(vg, 0, (float)(m->x - drag_x) * DRAG_SCALE);
	virtual_nudge(vg, 1, (float)(drag_y - m->y) * DRAG_SCALE * 2.0f);
	drag_x = m->x, drag_y = m->y;
	if (m->bstate & BUTTON1_RELEASED)
		drag_x = drag_y = -1;
	return TUI_KEY_HANDLED;
}

int
virtual_panel_key(struct tui *T, int ch, const MEVENT *mev)
{
	struct virtual_glove *vg = T->o->vg;

	if (vg == NULL)
		return 0;
	if (ch == KEY_MOUSE && mev != NULL)
		return mouse_key(T, mev);
	switch (ch) {
	case '\t':
		virtual_select_next(vg);
		break;
	case KEY_LEFT:
		virtual_nudge(vg, 0, -VIRTUAL_STEP);
		break;
	case KEY_RIGHT:
		virtual_nudge(vg, 0, VIRTUAL_STEP);
		break;
	case KEY_UP:
		virtual_nudge(vg, 2, VIRTUAL_STEP);
		break;
	case KEY_DOWN:
		virtual_nudge(vg, 2, -VIRTUAL_STEP);
		break;
	case KEY_PPAGE:
		virtual_nudge(vg, 1, VIRTUAL_STEP);
		break;
	case KEY_NPAGE:
		virtual_nudge(vg, 1, -VIRTUAL_STEP);
		break;
	case 'f':
		virtual_thrust(vg);
		break;
	case 'y': case 'Y': case 'p': case 'P': case 'r': case 'R': {
		int axis = (ch | 0x20) == 'y' ? 0 : (ch | 0x20) == 'p' ? 1 : 2;

		virtual_turn(vg, axis, ch >= 'a' ? VIRTUAL_TURN_STEP : -VIRTUAL_TURN_STEP);
		break;
	}
	case '1': case '2': case '3': case '4': case '5':
		virtual_finger_toggle(vg, ch - '1');
		break;
	case '0':
		virtual_centre(vg);
		break;
	default:
		return 0;
	}
	return TUI_KEY_HANDLED;
}
