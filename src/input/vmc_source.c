/* SPDX-License-Identifier: MIT */
/* vmc_source.c - hands from a VMC sender (see vmc_source.h): an OSC reader for the
 * messages VMC uses, the sender quirks, forward kinematics to the hands, and the UDP
 * socket.
 *
 * OSC is read here rather than through liblo's server: liblo deserialises each message
 * into a fresh allocation (53 a frame for a full skeleton) and its server binds every
 * address, where --source vmc:HOST:PORT must bind one.  The reader is small because VMC
 * needs only int, float and string arguments; every other OSC type is skipped by its size,
 * and anything that does not parse is counted and dropped, never guessed at.  The tests
 * check it against datagrams liblo writes.
 *
 * Hands: in bones mode (XR Animator, SlimeVR, another glovepup) each bone's position and
 * rotation are local to its parent, and forward kinematics down Unity's humanoid chain
 * (a bone the sender leaves out, such as Chest, is skipped) gives each hand relative to
 * the hips, turned by the hips' heading: where the sender's avatar stands and faces
 * (/VMC/Ext/Root/Pos) does not move the hands.  In direct mode (ALVR) the hand bones carry
 * tracking-space poses; in devices mode the controllers and trackers do.  A finger's bend
 * is the sum of its phalanges' rotation angles over three joints at fingers.curl
 * (fingers.thumb_curl for the thumb), which is how glovepup's own VMC output curls them. */
#include <errno.h>
#include <math.h>
#include <netdb.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include "core/base/qmath.h"
#include "input/vmc_source.h"

#define OSC_MAX_ARGS 16
#define OSC_MAX_DEPTH 4   /* bundles within bundles */
#define NOMINAL_HIPS_Y 0.95f /* m: where a standing person's hips are when no Hips bone came */
#define VMC_MAX_METRES 1e4f  /* a position component beyond this is refused */

/* --- OSC ------------------------------------------------------------------------------ */

struct osc_msg {
	const char *path;
	const char *types;     /* without the leading ',' */
	int argc;              /* int, float and string arguments kept, up to OSC_MAX_ARGS */
	struct { char type; int32_t i; float f; const char *s; } arg[OSC_MAX_ARGS];
};

static uint32_t
be32(const unsigned char *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* A NUL-terminated string padded to 4 bytes at d[*at..n): its start, or NULL. */
static const char *
osc_string(const unsigned char *d, size_t n, size_t *at)
{
	const unsigned char *nul;
	size_t len;

	if (*at >= n || (nul = memchr(d + *at, '\0', n - *at)) == NULL)
		return NULL;
	len = (size_t)(nul - (d + *at)) + 1;
	len = (len + 3) & ~(size_t)3;
	if (len > n - *at)
		return NULL;
	*at += len;
	return (const char *)d + (*at - len);
}

/* One message; 0, or -1 when it is malformed. */
static int
osc_message(const unsigned char *d, size_t n, struct osc_msg *m)
{
	size_t at = 0;

	memset(m, 0, sizeof(*m));
	/* any address is read (as liblo reads it); only VMC's are used */
	if ((n & 3) != 0 || (m->path = osc_string(d, n, &at)) == NULL)
		return -1;
	if (at == n || d[at] != ',') {
		/* no type tag string: an old sender's message, read (as liblo reads it) as one
		 * without arguments, which VMC has no use for */
		m->types = "";
		return 0;
	}
	if ((m->types = osc_string(d, n, &at)) == NULL)
		return -1;
	m->types++;
	for (const char *t = m->types; *t != '\0'; t++) {
		uint32_t u;

		switch (*t) {
		case 'i': case 'f': case 'c': case 'r': case 'm':
			if (n - at < 4)
				return -1;
			u = be32(d + at);
			at += 4;
			if (m->argc < OSC_MAX_ARGS && (*t == 'i' || *t == 'f')) {
				m->arg[m->argc].type = *t;
				memcpy(*t == 'i' ? (void *)&m->arg[m->argc].i : (void *)&m->arg[m->argc].f,
				    &u, 4);
				m->argc++;
			}
			break;
		case 's': case 'S': {
			const char *s = osc_string(d, n, &at);

			if (s == NULL)
				return -1;
			if (m->argc < OSC_MAX_ARGS) {
				m->arg[m->argc].type = 's';
				m->arg[m->argc++].s = s;
			}
			break;
		}
		case 'b':
			if (n - at < 4 || (u = be32(d + at)) > n - at - 4 ||
			    ((u + 3) & ~3u) > n - at - 4)
				return -1;
			at += 4 + ((u + 3) & ~3u);
			break;
		case 'h': case 't': case 'd':
			if (n - at < 8)
				return -1;
			at += 8;
			break;
		case 'T': case 'F': case 'N': case 'I': case '[': case ']':
			break;
		default:
			return -1;  /* a type of unknown size: the rest cannot be read */
		}
	}
	return 0;
}

typedef void (*osc_fn)(void *ctx, const struct osc_msg *m);

/* Every message of a datagram (a message or a bundle); returns the malformed elements. */
static int
osc_walk(const unsigned char *d, size_t n, int depth, osc_fn fn, void *ctx)
{
	struct osc_msg m;
	int bad = 0;

	if (n >= 8 && memcmp(d, "#bundle", 8) == 0) {
		size_t at = 16; /* "#bundle\0" and the time tag: a frame is used when it arrives */

		if (n < 16 || depth >= OSC_MAX_DEPTH)
			return 1;
		while (at < n) {
			uint32_t len;

			if (n - at < 4 || (len = be32(d + at)) > n - at - 4)
				return bad + 1;
			bad += osc_walk(d + at + 4, len, depth + 1, fn, ctx);
			at += 4 + len;
		}
		return bad;
	}
	if (osc_message(d, n, &m) != 0)
		return 1;
	fn(ctx, &m);
	return 0;
}

/* --- names ------------------------------------------------------------------------------ */

/* ASCII case-insensitive prefix match; the length matched or 0. */
static size_t
prefix(const char *s, const char *p)
{
	size_t i = 0;

	for (; p[i] != '\0'; i++)
		if (s[i] == '\0' || (s[i] | 0x20) != (p[i] | 0x20))
			return 0;
	return i;
}

static int
same(const char *s, const char *p)
{
	size_t k = prefix(s, p);

	return k > 0 && s[k] == '\0';
}

/* A Unity humanoid bone name (either case of the first letter, as VRM 1 writes it) ->
 * enum vmc_bone, or -1.  The thumb's phalanges keep their names: VRM 0 avatars send
 * Proximal, Intermediate, Distal and VRM 1 avatars Metacarpal, Proximal, Distal, and the
 * bend sums whichever came. */
static int
bone_index(const char *name)
{
	static const char *const common[] = { "Hips", "Spine", "Chest", "UpperChest" };
	static const char *const arm[] = { "Shoulder", "UpperArm", "LowerArm", "Hand" };
	static const char *const finger[] = { "Thumb", "Index", "Middle", "Ring", "Little" };
	static const char *const phal[] = { "Metacarpal", "Proximal", "Intermediate", "Distal" };
	int side;
	size_t k;

	for (int i = 0; i < 4; i++)
		if (same(name, common[i]))
			return VB_HIPS + i;
	if ((k = prefix(name, "Left")) != 0)
		side = 0;
	else if ((k = prefix(name, "Right")) != 0)
		side = 1;
	else
		return -1;
	name += k;
	for (int i = 0; i < 4; i++)
		if (same(name, arm[i]))
			return VB_SHOULDER + side * VB_SIDE + i;
	for (int f = 0; f < 5; f++) {
		if ((k = prefix(name, finger[f])) == 0)
			continue;
		for (int p = 0; p < 4; p++)
			if (same(name + k, phal[p]))
				return VB_FINGER + side * VB_SIDE + f * 4 + p;
	}
	return -1;
}

static int
bone_side(int b)
{
	return b < VB_SHOULDER ? -1 : b >= VB_SHOULDER + VB_SIDE;
}

/* Whether a name holds word, any case. */
static int
holds(const char *s, const char *word)
{
	for (; *s != '\0'; s++)
		if (prefix(s, word))
			return 1;
	return 0;
}

/* --- the messages ------------------------------------------------------------------------ */

static int
pose_args(const struct osc_msg *m, float p[3], float q[4])
{
	if (m->argc < 8 || m->arg[0].type != 's')
		return 0;
	for (int i = 1; i < 8; i++)
		if (m->arg[i].type != 'f' || !isfinite(m->arg[i].f))
			return 0;
	/* a position 10 km away is no tracker's; refusing it keeps every sum of the arm's
	 * bones finite */
	for (int i = 1; i < 4; i++)
		if (fabsf(m->arg[i].f) > VMC_MAX_METRES)
			return 0;
	for (int i = 0; i < 3; i++)
		p[i] = m->arg[1 + i].f;
	for (int i = 0; i < 4; i++)
		q[i] = m->arg[4 + i].f;
	float len = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);

	if (!(len > 1e-6f) || !isfinite(len))
		return 0;  /* zeros for a rotation: nothing to turn by */
	for (int i = 0; i < 4; i++)
		q[i] /= len;
	return 1;
}

struct feed {
	struct vmc_state *v;
	double now;
	int used;
};

static void
set_xform(struct vmc_xform *x, const float p[3], const float q[4], double now)
{
	memcpy(x->p, p, sizeof(x->p));
	memcpy(x->q, q, sizeof(x->q));
	x->t = now;
}

static int
serial_side(const struct vmc_state *v, const char *serial)
{
	for (int s = 0; s < 2; s++)
		if (v->serial[s][0] != '\0' && strcmp(serial, v->serial[s]) == 0)
			return s;
	for (int s = 0; s < 2; s++)
		if (v->serial[s][0] == '\0' && holds(serial, s ? "right" : "left"))
			return s;
	return -1;
}

static void
on_bone(struct feed *f, const struct osc_msg *m)
{
	struct vmc_state *v = f->v;
	float p[3], q[4];
	int b, side, is_hand, is_finger;

	if (!pose_args(m, p, q) || (b = bone_index(m->arg[0].s)) < 0) {
		v->ignored++;
		return;
	}
	set_xform(&v->bone[b], p, q, f->now);
	side = bone_side(b);
	is_hand = side >= 0 && b == VB_HAND + side * VB_SIDE;
	is_finger = side >= 0 && b >= VB_FINGER + side * VB_SIDE;
	/* what moves a hand: in bones mode the whole chain; in direct mode the hand poses and
	 * the hips they are taken from; in devices mode the trackers do, bones only bend */
	if (v->mode == CFG_VMC_DIRECT && !(b == VB_HIPS || is_hand || is_finger))
		return;
	if (v->mode == CFG_VMC_DEVICES && !is_finger)
		return;
	/* a bone both hands hang on (the hips, the spine) moves only a hand the sender gives */
	for (int s = 0; s < 2; s++)
		if (side == s || (side < 0 && v->bone[VB_HAND + s * VB_SIDE].t >= 0.0))
			v->mapped[s] = f->now;
	f->used++;
}

static void
on_device(struct feed *f, const struct osc_msg *m)
{
	struct vmc_state *v = f->v;
	float p[3], q[4];
	int s;

	if (!pose_args(m, p, q)) {
		v->ignored++;
		return;
	}
	if (v->mode != CFG_VMC_DEVICES || (s = serial_side(v, m->arg[0].s)) < 0)
		return;
	set_xform(&v->dev[s], p, q, f->now);
	v->mapped[s] = f->now;
	f->used++;
}

/* /VMC/Ext/Con active name IsLeft IsTouch IsAxis x y z: a press or release of a
 * controller button becomes a finger switch (a trigger the index, a grip the other
 * three fingers, a stick or pad click the thumb). */
static void
on_button(struct feed *f, const struct osc_msg *m)
{
	struct vmc_state *v = f->v;
	int side, active;
	float bend;

	if (m->argc < 5 || m->arg[0].type != 'i' || m->arg[1].type != 's' ||
	    m->arg[2].type != 'i' || m->arg[3].type != 'i') {
		v->ignored++;
		return;
	}
	active = m->arg[0].i;
	if ((active != 0 && active != 1) || m->arg[3].i != 0)
		return; /* an axis change or a touch, not a press */
	side = m->arg[2].i ? 0 : 1;
	bend = active ? 1.0f : 0.0f;
	if (holds(m->arg[1].s, "Trigger"))
		v->button_bend[side][1] = bend;
	else if (holds(m->arg[1].s, "Grip"))
		v->button_bend[side][2] = v->button_bend[side][3] = v->button_bend[side][4] = bend;
	else if (holds(m->arg[1].s, "Thumbstick") || holds(m->arg[1].s, "Trackpad") ||
	    holds(m->arg[1].s, "Joystick"))
		v->button_bend[side][0] = bend;
	else
		return;
	v->mapped[side] = f->now;
	f->used++;
}

static void
on_message(void *ctx, const struct osc_msg *m)
{
	struct feed *f = ctx;
	struct vmc_state *v = f->v;

	v->messages++;
	if (strcmp(m->path, "/VMC/Ext/Bone/Pos") == 0) {
		on_bone(f, m);
	} else if (strcmp(m->path, "/VMC/Ext/Con/Pos") == 0 ||
	    strcmp(m->path, "/VMC/Ext/Tra/Pos") == 0) {
		on_device(f, m);
	} else if (strcmp(m->path, "/VMC/Ext/Con") == 0) {
		on_button(f, m);
	} else if (strcmp(m->path, "/VMC/Ext/OK") == 0 && m->argc >= 1 && m->arg[0].type == 'i') {
		/* loaded, and from VMC 2.7 on the tracking status fourth */
		v->loaded = m->arg[0].i != 0;
		if (m->argc >= 4 && m->arg[3].type == 'i')
			v->tracking = m->arg[3].i != 0;
	} else if (strcmp(m->path, "/VMC/Ext/Root/Pos") == 0) {
		float p[3], q[4];

		/* XR Animator hides a lost avatar 999 m under the floor */
		if (pose_args(m, p, q))
			v->hidden = p[1] < -900.0f;
	} else if (strcmp(m->path, "/VMC/Ext/T") != 0) {
		v->ignored++;
	}
}

void
vmc_state_init(struct vmc_state *v, const struct gp_config *cfg)
{
	memset(v, 0, sizeof(*v));
	v->mode = cfg->vmc_mode;
	v->timeout = cfg->vmc_timeout;
	memcpy(v->offset, cfg->vmc_offset, sizeof(v->offset));
	memcpy(v->serial, cfg->vmc_serial, sizeof(v->serial));
	v->curl[0] = cfg->finger_curl_deg * (float)(3.14159265358979323846 / 180.0);
	v->curl[1] = cfg->thumb_curl_deg * (float)(3.14159265358979323846 / 180.0);
	for (int b = 0; b < VB_COUNT; b++)
		v->bone[b].t = -1.0;
	v->dev[0].t = v->dev[1].t = -1.0;
	v->tracking = v->loaded = -1;
	v->heard = -1.0;
	for (int s = 0; s < 2; s++)
		v->mapped[s] = v->emitted[s] = -1.0;
}

int
vmc_feed(struct vmc_state *v, const void *data, size_t len, double now)
{
	struct feed f = { v, now, 0 };
	unsigned long before = v->messages;
	int bad;

	v->datagrams++;
	bad = osc_walk(data, len, 0, on_message, &f);
	v->malformed += (unsigned long)bad;
	if (v->messages > before)
		v->heard = now;  /* a sender is there, whether or not it maps to a hand */
	return f.used;
}

/* --- the hands ----------------------------------------------------------------------------- */

/* The rotation about +y that turns +z onto q's forward (its heading), as a quaternion. */
static void
heading_of(const float q[4], float h[4])
{
	float fx = 2.0f * (q[0] * q[2] + q[3] * q[1]);
	float fz = 1.0f - 2.0f * (q[0] * q[0] + q[1] * q[1]);
	float a = (fx == 0.0f && fz == 0.0f) ? 0.0f : atan2f(fx, fz);

	h[0] = 0.0f, h[1] = sinf(0.5f * a), h[2] = 0.0f, h[3] = cosf(0.5f * a);
}

/* yaw about y, pitch about x, roll about z, applied in that order: q = qy qx qz. */
static void
ypr_of(const float q[4], float ypr[3])
{
	float x = q[0], y = q[1], z = q[2], w = q[3];
	float r02 = 2.0f * (x * z + w * y), r22 = 1.0f - 2.0f * (x * x + y * y);
	float r12 = 2.0f * (y * z - w * x), r10 = 2.0f * (x * y + w * z);
	float r11 = 1.0f - 2.0f * (x * x + z * z);

	r12 = r12 > 1.0f ? 1.0f : r12 < -1.0f ? -1.0f : r12;
	ypr[0] = atan2f(r02, r22);
	ypr[1] = asinf(-r12);
	ypr[2] = atan2f(r10, r11);
}

static int
fresh(const struct vmc_state *v, const struct vmc_xform *x, double now)
{
	return x->t >= 0.0 && now - x->t <= v->timeout;
}

/* The hand's world pose and the hips' (the reference): 0 when the sender gave too little. */
static int
hand_pose(const struct vmc_state *v, int side, double now, float hp[3], float hq[4],
    float rp[3], float rq[4])
{
	static const float id[4] = { 0, 0, 0, 1 };
	const struct vmc_xform *hand;

	if (v->mode == CFG_VMC_BONES) {
		static const int chain[] = { VB_HIPS, VB_SPINE, VB_CHEST, VB_UPPER_CHEST,
			VB_SHOULDER, VB_UPPER_ARM, VB_LOWER_ARM, VB_HAND };
		float p[3] = { 0, 0, 0 }, q[4] = { 0, 0, 0, 1 };

		if (!fresh(v, &v->bone[VB_HIPS], now) ||
		    !fresh(v, &v->bone[VB_HAND + side * VB_SIDE], now))
			return 0;
		for (size_t i = 0; i < sizeof(chain) / sizeof(chain[0]); i++) {
			const struct vmc_xform *b = &v->bone[chain[i] + (chain[i] >= VB_SHOULDER ?
			    side * VB_SIDE : 0)];
			float d[3];

			if (!fresh(v, b, now))
				continue;  /* a bone this sender leaves out: the next hangs on the last */
			qmath_rotate(q, b->p, d);
			for (int k = 0; k < 3; k++)
				p[k] += d[k];
			qmath_mul(q, b->q, q);
			if (i == 0)
				memcpy(rp, p, 3 * sizeof(float)), memcpy(rq, q, 4 * sizeof(float));
		}
		memcpy(hp, p, 3 * sizeof(float));
		memcpy(hq, q, 4 * sizeof(float));
		return 1;
	}
	hand = v->mode == CFG_VMC_DIRECT ? &v->bone[VB_HAND + side * VB_SIDE] : &v->dev[side];
	if (!fresh(v, hand, now))
		return 0;
	memcpy(hp, hand->p, 3 * sizeof(float));
	memcpy(hq, hand->q, 4 * sizeof(float));
	if (fresh(v, &v->bone[VB_HIPS], now)) {
		memcpy(rp, v->bone[VB_HIPS].p, 3 * sizeof(float));
		memcpy(rq, v->bone[VB_HIPS].q, 4 * sizeof(float));
	} else {
		rp[0] = rp[2] = 0.0f, rp[1] = NOMINAL_HIPS_Y;
		memcpy(rq, id, sizeof(id));
	}
	return 1;
}

static float
angle_of(const float q[4])
{
	float w = fabsf(q[3]);

	return 2.0f * acosf(w > 1.0f ? 1.0f : w);
}

int
vmc_hand(struct vmc_state *v, int side, double now, struct glove_sample *s)
{
	float hp[3], hq[4], rp[3], rq[4], h[4], hi[4], d[3], g[4];
	int lost;

	if (side < 0 || side > 1 || v->mapped[side] < 0.0)
		return 0; /* nothing for this hand yet: the glove is absent */
	lost = now - v->mapped[side] > v->timeout || v->tracking == 0 || v->loaded == 0 ||
	    v->hidden;
	if (!lost && v->mapped[side] <= v->emitted[side])
		return 0;
	/* a lost hand keeps its last pose and bends, marked not tracked, as a trace's
	 * "lost" line does: the character holds, nothing jumps to zero */
	*s = v->last[side];
	s->side = side;
	s->t = now;
	if (!lost && !hand_pose(v, side, now, hp, hq, rp, rq)) {
		if (v->emitted[side] < 0.0)
			return 0;  /* the bones that place this hand never came */
		lost = 1;      /* they stopped coming while others go on */
	}
	if (lost) {
		if (v->lost_sent[side])
			return 0;
		v->lost_sent[side] = 1;
		s->flags = GLOVE_POS_LOST | GLOVE_ORI_LOST;
		return 2;
	}
	v->lost_sent[side] = 0;
	v->emitted[side] = v->mapped[side];
	/* relative to the hips, in the hips' heading */
	heading_of(rq, h);
	hi[0] = -h[0], hi[1] = -h[1], hi[2] = -h[2], hi[3] = h[3];
	for (int k = 0; k < 3; k++)
		d[k] = hp[k] - rp[k];
	qmath_rotate(hi, d, d);
	for (int k = 0; k < 3; k++)
		s->pos[k] = d[k] + v->offset[side][k];
	qmath_mul(hi, hq, g);
	if (v->mode == CFG_VMC_BONES) {
		/* a T-pose hand points its fingers along -x (left) or +x (right); a glove at
		 * zero points them forward */
		const float c = 0.70710678f;
		const float rest[2][4] = { { 0, -c, 0, c }, { 0, c, 0, c } };

		qmath_mul(g, rest[side], g);
	}
	ypr_of(g, s->ypr);
	for (int f = 0; f < 5; f++) {
		float sum = 0.0f, bend;

		for (int p = 0; p < 4; p++) {
			const struct vmc_xform *b = &v->bone[VB_FINGER + side * VB_SIDE + f * 4 + p];

			if (fresh(v, b, now))
				sum += angle_of(b->q);
		}
		bend = sum / (3.0f * v->curl[f == 0]);
		if (!(bend > 0.0f))
			bend = 0.0f;
		if (bend > 1.0f)
			bend = 1.0f;
		if (v->button_bend[side][f] > bend)
			bend = v->button_bend[side][f];
		s->bend[f] = bend;
	}
	s->flags = GLOVE_TRACKED;
	v->last[side] = *s;
	return 1;
}

const char *
vmc_describe(const struct vmc_state *v, int side, double now, char *buf, size_t n)
{
	if (v->heard < 0.0)
		snprintf(buf, n, "waiting for a sender");
	else if (v->mapped[side] < 0.0)
		snprintf(buf, n, "heard, but nothing maps to this hand (bone names? vmc.mode?)");
	else if (v->tracking == 0 || v->loaded == 0 || v->hidden)
		snprintf(buf, n, "the sender lost tracking");
	else if (now - v->mapped[side] > v->timeout)
		snprintf(buf, n, "silent for %.1f s", now - v->mapped[side]);
	else
		snprintf(buf, n, "tracked");
	return buf;
}

/* --- the socket ------------------------------------------------------------------------------ */

struct vmc_src {
	struct vmc_state st;
	int fd;
	double now;             /* the last poll's clock, for the status lines */
	double last_at;         /* the last datagram's time: times never go back */
	char where[80];
	char status[2][224];
	unsigned char buf[65536];
};

int
vmc_parse_addr(const char *spec, char *host, size_t hn, char *port, size_t pn,
    struct gp_error *err)
{
	const char *colon = strrchr(spec, ':');
	const char *p = colon != NULL ? colon + 1 : spec;
	char *end;
	long v;

	if (*spec == '\0')
		p = VMC_DEFAULT_PORT;
	errno = 0;
	v = strtol(p, &end, 10);
	if (*p == '\0' || *end != '\0' || errno != 0 || v < 1 || v > 65535)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0,
		    "vmc:%s: expected [HOST:]PORT with a port from 1 to 65535", spec);
	if (colon != NULL && (size_t)(colon - spec) >= hn)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "vmc:%s: host name too long", spec);
	snprintf(host, hn, "%.*s", colon != NULL ? (int)(colon - spec) : 0, spec);
	snprintf(port, pn, "%ld", v);
	return GP_OK;
}

static void
vs_emit_hands(struct vmc_src *vs, double now, glove_emit_fn emit, void *ctx, int *n)
{
	for (int side = 0; side < 2; side++) {
		struct glove_sample s;

		if (vmc_hand(&vs->st, side, now, &s) != 0) {
			emit(ctx, &s, NULL);
			(*n)++;
		}
	}
}

static double
clock_s(clockid_t id)
{
	struct timespec ts;

	clock_gettime(id, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* One datagram into vs->buf: its length (> sizeof buf: truncated), or -1 when none is
 * waiting.  *at is when the kernel received it, on the caller's clock (now is that clock
 * at this poll, real the system's), or now when the kernel gave no time. */
static ssize_t
vs_recv(struct vmc_src *vs, double now, double real, double *at)
{
	union {
		char b[CMSG_SPACE(sizeof(struct timespec))];
		struct cmsghdr align;
	} cb;
	struct iovec iov = { vs->buf, sizeof(vs->buf) };
	struct msghdr mh;
	ssize_t got;

	memset(&mh, 0, sizeof(mh));
	mh.msg_iov = &iov;
	mh.msg_iovlen = 1;
	mh.msg_control = cb.b;
	mh.msg_controllen = sizeof(cb.b);
	*at = now;
	if ((got = recvmsg(vs->fd, &mh, MSG_DONTWAIT | MSG_TRUNC)) < 0)
		return -1;
#ifdef SO_TIMESTAMPNS
	for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh); c != NULL; c = CMSG_NXTHDR(&mh, c)) {
		if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
			struct timespec ts;
			double ago;

			memcpy(&ts, CMSG_DATA(c), sizeof(ts));
			ago = real - ((double)ts.tv_sec + (double)ts.tv_nsec * 1e-9);
			/* a clock set back or forth meanwhile: the time of the poll */
			if (ago >= 0.0 && ago < 1.0)
				*at = now - ago;
		}
	}
#endif
	/* a time of its own, after the last one: each datagram is a sample of its own */
	if (*at <= vs->last_at)
		*at = vs->last_at + 1e-6;
	vs->last_at = *at;
	return got;
}

/* Each datagram is a sample of the hands it moves, at the time it came: a live loop that
 * steps on each sample steps once per datagram, however many waited (docs/clock.md). */
static int
vs_poll(struct glove_source *src, double now, glove_emit_fn emit, void *ctx)
{
	struct vmc_src *vs = src->impl;
	double real = clock_s(CLOCK_REALTIME), at;
	int n = 0;

	vs->now = now;
	if (vs->last_at > now + 1.0)
		vs->last_at = -1e9;  /* a new clock, which started again (a new session) */
	for (int k = 0; k < VMC_MAX_DATAGRAMS; k++) {
		ssize_t got = vs_recv(vs, now, real, &at);

		if (got < 0)
			break; /* EAGAIN: all read; anything else: try again next poll */
		if ((size_t)got > sizeof(vs->buf)) {
			vs->st.dropped++;
			continue;
		}
		vmc_feed(&vs->st, vs->buf, (size_t)got, at);
		/* a flood: past VMC_EMIT_MAX samples a poll, the rest of the read is one */
		if (n < VMC_EMIT_MAX)
			vs_emit_hands(vs, at, emit, ctx, &n);
	}
	/* a sender gone silent: the hands it left are lost now */
	vs_emit_hands(vs, now, emit, ctx, &n);
	return n;
}

static int
vs_wait_fd(struct glove_source *src)
{
	return ((struct vmc_src *)src->impl)->fd;
}

static const char *
vs_status(struct glove_source *src, int side)
{
	struct vmc_src *vs = src->impl;
	char what[120];

	if (side < 0 || side > 1)
		return "";
	vmc_describe(&vs->st, side, vs->now, what, sizeof(what));
	snprintf(vs->status[side], sizeof(vs->status[side]), "vmc %s, %s", vs->where, what);
	return vs->status[side];
}

static void
vs_close(struct glove_source *src)
{
	struct vmc_src *vs = src->impl;

	if (vs == NULL)
		return;
	close(vs->fd);
	free(vs);
	src->impl = NULL;
}

int
vmc_source_open(struct glove_source *src, const char *spec, const struct gp_config *cfg,
    struct gp_error *err)
{
	struct addrinfo hints, *res = NULL, *ai;
	struct vmc_src *vs;
	char host[64], port[8];
	int rc, fd = -1, saved = 0;

	memset(src, 0, sizeof(*src));
	if ((rc = vmc_parse_addr(spec, host, sizeof(host), port, sizeof(port), err)) != GP_OK)
		return rc;
	memset(&hints, 0, sizeof(hints));
	hints.ai_family = AF_UNSPEC;
	hints.ai_socktype = SOCK_DGRAM;
	hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
	if ((rc = getaddrinfo(host[0] != '\0' ? host : NULL, port, &hints, &res)) != 0)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "vmc:%s: %s", spec,
		    gai_strerror(rc));
	for (ai = res; ai != NULL; ai = ai->ai_next) {
		fd = socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
		    ai->ai_protocol);
		if (fd < 0) {
			saved = errno;
			continue;
		}
		if (bind(fd, ai->ai_addr, ai->ai_addrlen) == 0)
			break;
		saved = errno;
		close(fd);
		fd = -1;
	}
	freeaddrinfo(res);
	if (fd < 0)
		return gp_error_set(err, GP_EIO, NULL, 0, 0, "cannot receive VMC on UDP %s%s%s: %s%s",
		    host, host[0] != '\0' ? ":" : "port ", port, strerror(saved),
		    saved == EADDRINUSE ? " (another program receives there: a VMC receiver "
		    "listens on 39539, senders send to 39540)" : "");
	if ((vs = calloc(1, sizeof(*vs))) == NULL) {
		close(fd);
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	}
	vmc_state_init(&vs->st, cfg);
	vs->fd = fd;
	vs->last_at = -1e9;
#ifdef SO_TIMESTAMPNS
	/* each datagram's time of arrival, not the time a poll got round to it */
	{
		int on = 1;

		(void)setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
	}
#endif
	snprintf(vs->where, sizeof(vs->where), "%s:%s", host, port);
	src->kind = "vmc";
	src->impl = vs;
	src->poll = vs_poll;
	src->wait_fd = vs_wait_fd;
	src->status = vs_status;
	src->close = vs_close;
	return GP_OK;
}

const struct vmc_state *
vmc_source_state(const struct glove_source *src)
{
	return src->kind != NULL && strcmp(src->kind, "vmc") == 0 ?
	    &((const struct vmc_src *)src->impl)->st : NULL;
}
