/* SPDX-License-Identifier: MIT */
/* osc.c - VMC and raw OSC streams over UDP.
 *
 * Every message is built once with liblo when the stream opens; a frame only rewrites the
 * numbers in place (lo_message_get_argv points into each message's own storage) and asks
 * liblo to serialise into a buffer sized at open.  The datagram goes out through a
 * non-blocking socket that is never bound or listening: when no one listens, or the host
 * is unreachable, sendto fails at once and the frame counts as dropped.  So a frame never
 * blocks and never allocates; the one exception is /glovepup/state, rebuilt when one of its
 * strings changes (a mode switch), not per frame.
 *
 * Coordinates: VMC receivers use Unity's frame, x right, y up, z forward, left-handed,
 * metres.  That is exactly glovepup's control frame, so positions and quaternions need no
 * axis change: a quaternion's matrix is a function of coordinates, not of handedness.
 *
 * Root: /VMC/Ext/Root/Pos is the model's root, the floor under the hips turned with the
 * heading, and the Hips Bone/Pos is local to it, so a receiver that applies both (the Unity
 * receiver's default) and one that ignores the root both see the character right.
 *
 * Rest pose: a receiver applies Bone/Pos rotations to a humanoid whose identity pose is
 * the T-pose (arms along -x and +x, palms down, index fingers forward), while identity in
 * glovepup is the character's A-pose (arms hanging 20 degrees out, palms toward the
 * thighs).  Each bone i therefore has a constant rest correction C_i, the rotation taking
 * the T-pose bone frame onto ours (identity where the two agree: spine, legs), and goes
 * out as the local rotation of a T-pose rig that puts every bone where ours is:
 *   W'_i = W_i C_i   =>   L'_i = C_p^-1 L_i C_i,   t'_i = C_p^-1 t_i
 * Fingers keep their hand's correction, so their curl is sent as it is. */
#include "output/osc.h"

#include "core/base/qmath.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netdb.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

#include <lo/lo.h>

#define OSC_MAX_BONES CTL_MAX_NODES

struct udp {
	int fd;
	struct sockaddr_storage addr;
	socklen_t addrlen;
};

struct osc_vmc {
	struct udp udp;
	int bundle;
	int nbones;
	int joint[OSC_MAX_BONES];     /* skeleton index of each bone message */
	versor corr[CTL_MAX_NODES];   /* rest correction C_i per skeleton node */
	int parent[CTL_MAX_NODES];
	lo_message ok, time, root;
	lo_message bone[OSC_MAX_BONES];
	lo_arg **ok_a, **time_a, **root_a;
	lo_arg **bone_a[OSC_MAX_BONES];
	lo_bundle b;
	unsigned char *buf;
	size_t bufsize;
	int root_joint;
	struct osc_stats st;
};

struct osc_raw {
	struct udp udp;
	lo_message glove[2];
	lo_arg **glove_a[2];
	lo_message state;
	lo_arg **state_a;
	const char *state_s[6];      /* the strings the current state message carries */
	unsigned char *buf;
	size_t bufsize;
	struct osc_stats st;
};

static const char *const finger_u[5] = { "Thumb", "Index", "Middle", "Ring", "Little" };
static const char *const finger_o[5] = { "Thumb", "Index", "Middle", "Ring", "Pinky" };
static const char *const phalanx[3] = { "Proximal", "Intermediate", "Distal" };

static const struct { const char *ours, *unity; } body_map[] = {
	{ "Hips", "Hips" }, { "Spine", "Spine" }, { "Neck", "Neck" }, { "Head", "Head" },
	{ "LeftShoulder", "LeftShoulder" }, { "LeftArm", "LeftUpperArm" },
	{ "LeftForeArm", "LeftLowerArm" }, { "LeftHand", "LeftHand" },
	{ "RightShoulder", "RightShoulder" }, { "RightArm", "RightUpperArm" },
	{ "RightForeArm", "RightLowerArm" }, { "RightHand", "RightHand" },
	{ "LeftUpLeg", "LeftUpperLeg" }, { "LeftLeg", "LeftLowerLeg" },
	{ "LeftFoot", "LeftFoot" }, { "LeftToeBase", "LeftToes" },
	{ "RightUpLeg", "RightUpperLeg" }, { "RightLeg", "RightLowerLeg" },
	{ "RightFoot", "RightFoot" }, { "RightToeBase", "RightToes" },
};

const char *
osc_vmc_bone_name(const char *joint)
{
	/* 2 sides x 5 fingers x 3 phalanges, built on first use into a constant table */
	static char finger_names[2][5][3][40];
	static int built;

	for (size_t i = 0; i < sizeof(body_map) / sizeof(body_map[0]); i++)
		if (strcmp(joint, body_map[i].ours) == 0)
			return body_map[i].unity;
	if (!built) {
		for (int s = 0; s < 2; s++)
			for (int f = 0; f < 5; f++)
				for (int p = 0; p < 3; p++)
					snprintf(finger_names[s][f][p], sizeof(finger_names[s][f][p]),
					    "%s%s%s", s ? "Right" : "Left", finger_u[f], phalanx[p]);
		built = 1;
	}
	for (int s = 0; s < 2; s++) {
		const char *side = s ? "Right" : "Left";
		size_t sl = strlen(side);

		if (strncmp(joint, side, sl) != 0 || strncmp(joint + sl, "Hand", 4) != 0)
			continue;
		for (int f = 0; f < 5; f++) {
			const char *rest = joint + sl + 4;
			size_t fl = strlen(finger_o[f]);

			if (strncmp(rest, finger_o[f], fl) == 0 && rest[fl] >= '1' && rest[fl] <= '3' &&
			    rest[fl + 1] == '\0')
				return finger_names[s][f][rest[fl] - '1'];
		}
	}
	return NULL;
}

static int
udp_open(struct udp *u, const char *hostport, struct gp_error *err)
{
	char host[256], port[16];
	struct addrinfo hints, *res = NULL;
	int rc;

	u->fd = -1;
	rc = osc_parse_hostport(hostport, host, sizeof(host), port, sizeof(port), err);
	if (rc != GP_OK)
		return rc;
	memset(&hints, 0, sizeof(hints));
	hints.ai_family = AF_UNSPEC;
	hints.ai_socktype = SOCK_DGRAM;
	hints.ai_flags = AI_NUMERICSERV;
	/* resolved once, here: a frame never waits on DNS */
	rc = getaddrinfo(host, port, &hints, &res);
	if (rc != 0 || res == NULL)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "%s: cannot resolve host: %s",
		    hostport, gai_strerror(rc));
	u->fd = socket(res->ai_family, SOCK_DGRAM, 0);
	if (u->fd < 0 || fcntl(u->fd, F_SETFL, fcntl(u->fd, F_GETFL) | O_NONBLOCK) < 0 ||
	    fcntl(u->fd, F_SETFD, FD_CLOEXEC) < 0) {
		rc = gp_error_set(err, GP_EIO, NULL, 0, 0, "%s: socket: %s", hostport,
		    strerror(errno));
		if (u->fd >= 0)
			close(u->fd);
		u->fd = -1;
		freeaddrinfo(res);
		return rc;
	}
	memcpy(&u->addr, res->ai_addr, res->ai_addrlen);
	u->addrlen = (socklen_t)res->ai_addrlen;
	freeaddrinfo(res);
	return GP_OK;
}

static void
udp_send(struct udp *u, const void *buf, size_t len, struct osc_stats *st)
{
	ssize_t n = sendto(u->fd, buf, len, 0, (const struct sockaddr *)&u->addr, u->addrlen);

	if (n == (ssize_t)len) {
		st->packets++;
		st->bytes += len;
	} else {
		st->dropped++;
	}
}

static void
udp_close(struct udp *u)
{
	if (u->fd >= 0)
		close(u->fd);
	u->fd = -1;
}

/* A message of type "sfffffff" (name, position, quaternion) with zeroed numbers. */
static lo_message
pos_message(const char *name)
{
	lo_message m = lo_message_new();

	if (m == NULL)
		return NULL;
	lo_message_add_string(m, name);
	for (int i = 0; i < 7; i++)
		lo_message_add_float(m, i == 6 ? 1.0f : 0.0f);
	return m;
}

static size_t
grow(size_t a, size_t b)
{
	return a > b ? a : b;
}

/* The rotation R with R a_T = a and R b_T = b' (b' = b made orthogonal to a): the frame of
 * a T-pose bone (direction a_T, forward b_T) onto ours.  Degenerate input gives identity. */
static void
frame_rot(const vec3 aT, const vec3 bT, const vec3 a_in, const vec3 b_in, versor out)
{
	vec3 a, b, c, cT;
	mat3 F, FT, R;

	glm_vec3_normalize_to((float *)a_in, a);
	glm_vec3_copy((float *)b_in, b);
	{
		vec3 along;

		glm_vec3_scale(a, glm_vec3_dot(a, b), along);
		glm_vec3_sub(b, along, b);
	}
	if (glm_vec3_norm(a) < 1e-6f || glm_vec3_norm(b) < 1e-6f) {
		glm_quat_identity(out);
		return;
	}
	glm_vec3_normalize(b);
	glm_vec3_cross(a, b, c);
	glm_vec3_cross((float *)aT, (float *)bT, cT);
	for (int k = 0; k < 3; k++) {
		F[0][k] = a[k], F[1][k] = b[k], F[2][k] = c[k];
		FT[0][k] = aT[k], FT[1][k] = bT[k], FT[2][k] = cT[k];
	}
	glm_mat3_transpose(FT);
	glm_mat3_mul(F, FT, R);
	glm_mat3_quat(R, out);
	glm_quat_normalize(out);
}

static int
name_is(const struct skel *sk, int i, const char *side, const char *part)
{
	size_t sl = strlen(side);

	return strncmp(sk->name[i], side, sl) == 0 && strcmp(sk->name[i] + sl, part) == 0;
}

/* First child joint of i (or End Site), -1 when none. */
static int
first_child(const struct skel *sk, int i)
{
	for (int k = i + 1; k < sk->n; k++)
		if (sk->parent[k] == i)
			return k;
	return -1;
}

/* C_i for the arm chains (shoulder, upper arm, forearm, hand); fingers inherit the hand's,
 * everything else is identity. */
static void
vmc_rest_corrections(struct osc_vmc *v, const struct skel *sk)
{
	static const char *const side[2] = { "Left", "Right" };
	static const char *const chain[4] = { "Shoulder", "Arm", "ForeArm", "Hand" };
	vec3 rest[CTL_MAX_NODES];
	const vec3 fwd = { 0.0f, 0.0f, 1.0f };

	skel_rest_positions(sk, rest);
	for (int i = 0; i < sk->n; i++) {
		int p = sk->parent[i];

		v->parent[i] = p;
		if (p >= 0)
			glm_quat_copy(v->corr[p], v->corr[i]); /* fingers, end sites: inherit */
		else
			glm_quat_identity(v->corr[i]);
		for (int s = 0; s < 2; s++) {
			for (int c = 0; c < 4; c++) {
				vec3 aT = { s == 0 ? -1.0f : 1.0f, 0.0f, 0.0f }, d;
				int k = first_child(sk, i);

				if (!name_is(sk, i, side[s], chain[c]) || k < 0)
					continue;
				if (c == 3) {
					/* the hand points at its middle finger's base when it has one */
					for (int m = i + 1; m < sk->n; m++)
						if (sk->parent[m] == i && strstr(sk->name[m], "Middle1") != NULL)
							k = m;
				}
				glm_vec3_sub(rest[k], rest[i], d);
				frame_rot(aT, fwd, d, fwd, v->corr[i]);
			}
		}
	}
}

static int
vmc_build(struct osc_vmc *v, const struct skel *sk)
{
	v->ok = lo_message_new();
	v->time = lo_message_new();
	v->root = pos_message("root");
	if (v->ok == NULL || v->time == NULL || v->root == NULL)
		return GP_ENOMEM;
	/* loaded, calibration state (0..3), calibration mode, tracking status (VMC 2.5) */
	lo_message_add_int32(v->ok, 1);
	lo_message_add_int32(v->ok, 0);
	lo_message_add_int32(v->ok, 0);
	lo_message_add_int32(v->ok, 0);
	lo_message_add_float(v->time, 0.0f);
	v->root_joint = -1;
	if (sk->n > CTL_MAX_NODES)
		return GP_EINVAL;
	vmc_rest_corrections(v, sk);
	for (int i = 0; i < sk->n && v->nbones < OSC_MAX_BONES; i++) {
		const char *u;

		if (sk->is_end[i])
			continue;
		if (v->root_joint < 0 && sk->parent[i] < 0)
			v->root_joint = i;
		u = osc_vmc_bone_name(sk->name[i]);
		if (u == NULL)
			continue;
		v->bone[v->nbones] = pos_message(u);
		if (v->bone[v->nbones] == NULL)
			return GP_ENOMEM;
		v->joint[v->nbones++] = i;
	}
	v->ok_a = lo_message_get_argv(v->ok);
	v->time_a = lo_message_get_argv(v->time);
	v->root_a = lo_message_get_argv(v->root);
	for (int i = 0; i < v->nbones; i++)
		v->bone_a[i] = lo_message_get_argv(v->bone[i]);
	if (v->bundle) {
		v->b = lo_bundle_new(LO_TT_IMMEDIATE);
		if (v->b == NULL)
			return GP_ENOMEM;
		lo_bundle_add_message(v->b, "/VMC/Ext/OK", v->ok);
		lo_bundle_add_message(v->b, "/VMC/Ext/T", v->time);
		lo_bundle_add_message(v->b, "/VMC/Ext/Root/Pos", v->root);
		for (int i = 0; i < v->nbones; i++)
			lo_bundle_add_message(v->b, "/VMC/Ext/Bone/Pos", v->bone[i]);
		v->bufsize = lo_bundle_length(v->b);
	} else {
		v->bufsize = grow(lo_message_length(v->ok, "/VMC/Ext/OK"),
		    lo_message_length(v->root, "/VMC/Ext/Root/Pos"));
		for (int i = 0; i < v->nbones; i++)
			v->bufsize = grow(v->bufsize, lo_message_length(v->bone[i], "/VMC/Ext/Bone/Pos"));
	}
	v->buf = malloc(v->bufsize + 64);
	return v->buf != NULL ? GP_OK : GP_ENOMEM;
}

int
osc_vmc_open(struct osc_vmc **out, const char *hostport, int bundle, const struct skel *sk,
    struct gp_error *err)
{
	struct osc_vmc *v = calloc(1, sizeof(*v));
	int rc;

	*out = NULL;
	if (v == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	v->bundle = bundle;
	rc = udp_open(&v->udp, hostport, err);
	if (rc == GP_OK && (rc = vmc_build(v, sk)) != GP_OK)
		gp_error_set(err, rc, NULL, 0, 0, "out of memory building VMC messages");
	if (rc != GP_OK) {
		osc_vmc_close(v);
		return rc;
	}
	*out = v;
	return GP_OK;
}

/* liblo packs arguments at 4-byte offsets while union lo_arg has 8-byte alignment, so
 * an argument is written through memcpy, never through a member access. */
static void
arg_f(lo_arg *a, float v)
{
	memcpy((void *)a, &v, sizeof(v));
}

static void
arg_i(lo_arg *a, int32_t v)
{
	memcpy((void *)a, &v, sizeof(v));
}

static void
set_pos(lo_arg **a, const float *p, const float *q)
{
	for (int i = 0; i < 3; i++)
		arg_f(a[1 + i], p[i]);
	for (int i = 0; i < 4; i++)
		arg_f(a[4 + i], q[i]);
}

static void
vmc_send_one(struct osc_vmc *v, lo_message m, const char *path)
{
	size_t len = v->bufsize;

	lo_message_serialise(m, path, v->buf, &len);
	udp_send(&v->udp, v->buf, len, &v->st);
}

void
osc_vmc_send(struct osc_vmc *v, const struct ctl_pose *pose, const struct ctl_view *view,
    double t, int calibrated)
{
	int tracked = view->tracked[0] || view->tracked[1];
	/* The model's root: on the floor under the hips, turned with the heading about +y
	 * (+z toward +x, the view's convention). */
	float h = view->heading;
	versor rq = { 0.0f, sinf(0.5f * h), 0.0f, cosf(0.5f * h) }, rqc;
	vec3 rp = { 0.0f, 0.0f, 0.0f };

	arg_i(v->ok_a[1], calibrated ? 3 : 0);
	arg_i(v->ok_a[3], tracked);
	arg_f(v->time_a[0], (float)t);
	if (v->root_joint >= 0) {
		rp[0] = pose->wpos[v->root_joint][0];
		rp[2] = pose->wpos[v->root_joint][2];
	}
	set_pos(v->root_a, rp, rq);
	glm_quat_conjugate(rq, rqc);
	for (int i = 0; i < v->nbones; i++) {
		int j = v->joint[i], p = v->parent[j];
		versor cp, q, cl;
		vec3 pos;

		if (p < 0) {
			/* a skeleton root (the Hips): its world transform relative to the model's
			 * root, so that Root then Bone composes back to the world pose */
			vec3 d;

			for (int k = 0; k < 3; k++)
				d[k] = pose->wpos[j][k] - rp[k];
			qmath_rotate(rqc, d, pos);
			qmath_mul(rqc, pose->wrot[j], cl);
			qmath_mul(cl, v->corr[j], q);
			set_pos(v->bone_a[i], pos, q);
			continue;
		}
		glm_quat_conjugate(v->corr[p], cp);
		qmath_mul(cp, pose->lrot[j], cl);
		qmath_mul(cl, v->corr[j], q);
		qmath_rotate(cp, pose->lpos[j], pos);
		set_pos(v->bone_a[i], pos, q);
	}
	v->st.frames++;
	if (v->bundle) {
		size_t len = v->bufsize;

		lo_bundle_serialise(v->b, v->buf, &len);
		udp_send(&v->udp, v->buf, len, &v->st);
		return;
	}
	vmc_send_one(v, v->ok, "/VMC/Ext/OK");
	vmc_send_one(v, v->time, "/VMC/Ext/T");
	vmc_send_one(v, v->root, "/VMC/Ext/Root/Pos");
	for (int i = 0; i < v->nbones; i++)
		vmc_send_one(v, v->bone[i], "/VMC/Ext/Bone/Pos");
}

const struct osc_stats *
osc_vmc_stats(const struct osc_vmc *v)
{
	return &v->st;
}

int
osc_vmc_bone_count(const struct osc_vmc *v)
{
	return v->nbones;
}

void
osc_vmc_close(struct osc_vmc *v)
{
	if (v == NULL)
		return;
	udp_close(&v->udp);
	/* lo_bundle_free_recursive frees the bundle's path copies and its messages too */
	if (v->b != NULL) {
		lo_bundle_free_recursive(v->b);
	} else {
		if (v->ok != NULL)
			lo_message_free(v->ok);
		if (v->time != NULL)
			lo_message_free(v->time);
		if (v->root != NULL)
			lo_message_free(v->root);
		for (int i = 0; i < v->nbones; i++)
			lo_message_free(v->bone[i]);
	}
	free(v->buf);
	free(v);
}

/* --- the raw glove and state stream --------------------------------------------------- */

#define RAW_GLOVE_TYPES "ifffffffffffii"

static lo_message
glove_message(void)
{
	lo_message m = lo_message_new();

	if (m == NULL)
		return NULL;
	lo_message_add_int32(m, 0);          /* tracked */
	for (int i = 0; i < 11; i++)         /* x y z, yaw pitch roll, 5 bends */
		lo_message_add_float(m, 0.0f);
	lo_message_add_int32(m, 0);          /* buttons */
	lo_message_add_int32(m, GLOVE_DISCONNECTED); /* flags */
	return m;
}

static int
state_build(struct osc_raw *r, const char *const s[6], float motion_time)
{
	lo_message m = lo_message_new();

	if (m == NULL)
		return GP_ENOMEM;
	for (int i = 0; i < 6; i++)
		lo_message_add_string(m, s[i]);
	lo_message_add_float(m, motion_time);
	if (r->state != NULL)
		lo_message_free(r->state);
	r->state = m;
	r->state_a = lo_message_get_argv(m);
	memcpy(r->state_s, s, sizeof(r->state_s));
	return GP_OK;
}

int
osc_raw_open(struct osc_raw **out, const char *hostport, struct gp_error *err)
{
	struct osc_raw *r = calloc(1, sizeof(*r));
	static const char *const none[6] = { "position", "none", "none", "none", "none", "none" };
	int rc;

	*out = NULL;
	if (r == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	rc = udp_open(&r->udp, hostport, err);
	if (rc == GP_OK) {
		for (int s = 0; s < 2 && rc == GP_OK; s++) {
			r->glove[s] = glove_message();
			if (r->glove[s] == NULL)
				rc = GP_ENOMEM;
			else
				r->glove_a[s] = lo_message_get_argv(r->glove[s]);
		}
		if (rc == GP_OK)
			rc = state_build(r, none, 0.0f);
		/* the longest state strings are well under 64 bytes each */
		r->bufsize = 1024;
		if (rc == GP_OK && (r->buf = malloc(r->bufsize)) == NULL)
			rc = GP_ENOMEM;
		if (rc != GP_OK)
			gp_error_set(err, rc, NULL, 0, 0, "out of memory building OSC messages");
	}
	if (rc != GP_OK) {
		osc_raw_close(r);
		return rc;
	}
	*out = r;
	return GP_OK;
}

static void
raw_send_one(struct osc_raw *r, lo_message m, const char *path)
{
	size_t len = lo_message_length(m, path);

	if (len > r->bufsize) {
		r->st.dropped++;
		return;
	}
	lo_message_serialise(m, path, r->buf, &len);
	udp_send(&r->udp, r->buf, len, &r->st);
}

static const char *
leg_name(int leg)
{
	return leg == 0 ? "L" : leg == 1 ? "R" : "none";
}

void
osc_raw_send(struct osc_raw *r, const struct glove_sample *const glove[2],
    const struct ctl_view *view)
{
	static const char *const path[2] = { "/glovepup/glove/L", "/glovepup/glove/R" };
	const char *s[6];

	r->st.frames++;
	for (int side = 0; side < 2; side++) {
		lo_arg **a = r->glove_a[side];
		const struct glove_sample *g = glove[side];

		if (g == NULL) {
			arg_i(a[0], 0);
			arg_i(a[13], GLOVE_DISCONNECTED);
		} else {
			arg_i(a[0], !(g->flags & (GLOVE_POS_LOST | GLOVE_ORI_LOST | GLOVE_DISCONNECTED)));
			for (int i = 0; i < 3; i++) {
				arg_f(a[1 + i], g->pos[i]);
				arg_f(a[4 + i], (float)(g->ypr[i] * (180.0 / GLM_PI)));
			}
			for (int i = 0; i < FINGER_COUNT; i++)
				arg_f(a[7 + i], g->bend[i]);
			arg_i(a[12], (int32_t)g->buttons);
			arg_i(a[13], (int32_t)g->flags);
		}
		raw_send_one(r, r->glove[side], path[side]);
	}
	s[0] = ctl_family_name(view->family);
	s[1] = ctl_hand_name(view->hand[0]);
	s[2] = ctl_hand_name(view->hand[1]);
	s[3] = leg_name(view->active_leg);
	s[4] = view->motion_name != NULL ? view->motion_name : "none";
	s[5] = ctl_playback_name(view->playback);
	for (int i = 0; i < 6; i++) {
		/* names come from constant tables, so pointer equality is string equality;
		 * strcmp keeps that true for names from the motion table too */
		if (s[i] != r->state_s[i] && strcmp(s[i], r->state_s[i]) != 0) {
			if (state_build(r, s, (float)view->motion_time) != GP_OK) {
				r->st.dropped++;
				return;
			}
			break;
		}
	}
	arg_f(r->state_a[6], (float)view->motion_time);
	raw_send_one(r, r->state, "/glovepup/state");
}

void
osc_raw_close(struct osc_raw *r)
{
	if (r == NULL)
		return;
	udp_close(&r->udp);
	for (int s = 0; s < 2; s++)
		if (r->glove[s] != NULL)
			lo_message_free(r->glove[s]);
	if (r->state != NULL)
		lo_message_free(r->state);
	free(r->buf);
	free(r);
}
