/* SPDX-License-Identifier: MIT */
/* p5_solve.c - P5 pose from LED angles: triangulation, outlier rejection, Horn's rigid fit.
 *
 * Sensor model (docs/p5-protocol.md §3.1, with Fischman's horizontal unwarp made exact): each
 * head is a 1-D sensor whose value/512 is the tangent of the angle inside its own plane.
 * The lower head sits at y = -d/2 tilted up by tilt_lower, the upper at y = +d/2 tilted by
 * tilt_upper; the vertical sensors see elevations e1, e2 in the y-z plane:
 *   tan e1 = (y + d/2) / z,  tan e2 = (y - d/2) / z   =>  z = d / (tan e1 - tan e2).
 * The horizontal sensor lives in the tilted upper head, so its depth is
 *   z_h = rho cos(e2 - tilt_upper) = z cos(a2) / cos(e2),  a2 = atan(v2 / 512),
 * and x = -tan(h) z_h (sign of libp5glove: +x is the user's right). */
#include "input/p5_solve.h"

#include <math.h>
#include <string.h>

/* The reference unit's feature 12 (docs/p5-protocol.md appendix), 0.01 in, x not yet negated. */
static const short ref_model[P5_LEDS][3] = {
	{ -255, 12, 173 }, { -243, -27, -28 }, { -176, 30, -49 }, { -36, 102, -10 },
	{ 169, -17, -91 }, { 204, 3, 214 }, { -278, -63, 155 }, { 198, -72, 217 },
};

static void
model_from_raw(struct p5_calib *c, int (*raw)[3])
{
	for (int i = 0; i < P5_LEDS; i++) {
		/* libp5glove negates axis 0: the model is then in the tower's handedness */
		c->model[i][0] = (float)(-raw[i][0] * 0.01 * P5_INCH);
		c->model[i][1] = (float)(raw[i][1] * 0.01 * P5_INCH);
		c->model[i][2] = (float)(raw[i][2] * 0.01 * P5_INCH);
	}
}

void
p5_calib_default(struct p5_calib *c)
{
	int raw[P5_LEDS][3];

	memset(c, 0, sizeof(*c));
	c->sep = (float)P5_DEFAULT_SEP_M;
	c->tilt_lower = (float)(P5_LOWER_TILT_DEG * P5_DEG2RAD);
	c->tilt_upper = (float)(P5_UPPER_TILT_DEG * P5_DEG2RAD);
	for (int i = 0; i < P5_LEDS; i++)
		for (int a = 0; a < 3; a++)
			raw[i][a] = ref_model[i][a];
	model_from_raw(c, raw);
	c->have_model = 0;
	c->glove_type = -1;
}

void
p5_calib_apply_f6(struct p5_calib *c, const struct p5_feature6 *f6, int head_order)
{
	/* pairs are (vertical, horizontal) per head: libp5glove's worked numbers use bytes 1
	 * and 3 as the vertical corrections of its head[0] and head[1] */
	int lo = head_order == P5_HEADS_UPPER_FIRST ? 2 : 0;
	int up = head_order == P5_HEADS_UPPER_FIRST ? 0 : 2;
	double unit = P5_DEG2RAD / 32.0;

	c->tilt_lower = (float)((P5_LOWER_TILT_DEG + f6->corr_raw[lo] / 32.0) * P5_DEG2RAD);
	c->tilt_upper = (float)((P5_UPPER_TILT_DEG + f6->corr_raw[up] / 32.0) * P5_DEG2RAD);
	c->hcorr = (float)(f6->corr_raw[up + 1] * unit);
	/* a zero separation would make every depth zero: keep the nominal one */
	if (f6->separation_raw > 0)
		c->sep = (float)(f6->separation_raw * 0.1 * P5_INCH);
}

void
p5_calib_apply_f12(struct p5_calib *c, const struct p5_feature12 *f12)
{
	model_from_raw(c, (int (*)[3])f12->led_raw);
	c->have_model = 1;
	c->glove_type = f12->glove_type;
}

int
p5_triangulate(const struct p5_calib *c, int v2, int v1, int h, vec3 out_t)
{
	double a2 = atan(v2 / 512.0);
	double e1 = atan(v1 / 512.0) + c->tilt_lower;
	double e2 = a2 + c->tilt_upper;
	double den = tan(e1) - tan(e2);
	double z, zh;

	/* parallel or diverging rays: the LED would be behind the tower or at infinity */
	if (!(den > 1e-4))
		return GP_ERANGE;
	z = c->sep / den;
	if (!(z < 10.0))
		return GP_ERANGE;
	zh = z * cos(a2) / cos(e2);
	out_t[0] = (float)(-tan(atan(h / 512.0) + c->hcorr) * zh);
	out_t[1] = (float)(z * tan(e1) - c->sep / 2.0);
	out_t[2] = (float)z;
	return GP_OK;
}

static int
led_disagrees(const struct p5_calib *c, int li, int lj, const vec3 pi, const vec3 pj,
    float max_rel)
{
	float dm = glm_vec3_distance((float *)pi, (float *)pj);
	float dr = glm_vec3_distance((float *)c->model[li], (float *)c->model[lj]);

	if (dr < 1e-4f)
		return dm > 0.01f;
	return fabsf(dm - dr) / dr > max_rel;
}

int
p5_reject_outliers(const struct p5_calib *c, const int *led, vec3 *p, int n,
    float max_rel, int *keep)
{
	int bad[P5_SLOTS][P5_SLOTS] = { { 0 } };
	int kept = 0;

	if (n > P5_SLOTS)
		n = P5_SLOTS;
	for (int i = 0; i < n; i++) {
		kept += keep[i] != 0;
		for (int j = 0; j < i; j++)
			bad[i][j] = bad[j][i] = led_disagrees(c, led[i], led[j], p[i], p[j], max_rel);
	}
	while (kept >= 2) {
		int worst = -1, worst_n = 0;

		for (int i = 0; i < n; i++) {
			int cnt = 0;

			if (!keep[i])
				continue;
			for (int j = 0; j < n; j++)
				cnt += j != i && keep[j] && bad[i][j];
			/* >= : among equals the later (dimmer) slot goes first */
			if (cnt > 0 && cnt >= worst_n) {
				worst = i;
				worst_n = cnt;
			}
		}
		/* drop an LED at odds with most of the others.  libp5glove asks for all of
		 * them, but a wrong LED can agree with one other by chance (the 20 % band is
		 * wide), and the good LEDs disagree only with the wrong one, which is never
		 * most of them once three or more are seen */
		if (worst < 0 || 2 * worst_n <= kept - 1)
			break;
		keep[worst] = 0;
		kept--;
	}
	return kept;
}

/* Cyclic Jacobi on a symmetric 4x4: a converges to diagonal, v collects the eigenvectors
 * as columns.  Twenty sweeps are far more than a 4x4 needs (it converges quadratically). */
static void
jacobi4(double a[4][4], double v[4][4])
{
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			v[i][j] = i == j;
	for (int sweep = 0; sweep < 20; sweep++) {
		double off = 0;

		for (int p = 0; p < 4; p++)
			for (int q = p + 1; q < 4; q++)
				off += a[p][q] * a[p][q];
		if (off < 1e-30)
			return;
		for (int p = 0; p < 4; p++) {
			for (int q = p + 1; q < 4; q++) {
				double th, t, cs, sn;

				if (fabs(a[p][q]) < 1e-300)
					continue;
				th = (a[q][q] - a[p][p]) / (2 * a[p][q]);
				t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
				cs = 1 / sqrt(t * t + 1);
				sn = t * cs;
				for (int k = 0; k < 4; k++) {
					double akp = a[k][p], akq = a[k][q];

					a[k][p] = cs * akp - sn * akq;
					a[k][q] = sn * akp + cs * akq;
				}
				for (int k = 0; k < 4; k++) {
					double apk = a[p][k], aqk = a[q][k];

					a[p][k] = cs * apk - sn * aqk;
					a[q][k] = sn * apk + cs * aqk;
				}
				for (int k = 0; k < 4; k++) {
					double vkp = v[k][p], vkq = v[k][q];

					v[k][p] = cs * vkp - sn * vkq;
					v[k][q] = sn * vkp + cs * vkq;
				}
			}
		}
	}
}

/* Horn's N matrix from the cross-covariance S[a][b] = sum m'_a p'_b. */
static void
horn_matrix(double s[3][3], double n[4][4])
{
	double xx = s[0][0], xy = s[0][1], xz = s[0][2];
	double yx = s[1][0], yy = s[1][1], yz = s[1][2];
	double zx = s[2][0], zy = s[2][1], zz = s[2][2];
	double m[4][4] = {
		{ xx + yy + zz, yz - zy, zx - xz, xy - yx },
		{ yz - zy, xx - yy - zz, xy + yx, zx + xz },
		{ zx - xz, xy + yx, -xx + yy - zz, yz + zy },
		{ xy - yx, zx + xz, yz + zy, -xx - yy + zz },
	};

	memcpy(n, m, sizeof(m));
}

int
p5_fit_rigid(vec3 *m, vec3 *p, int n, versor q, vec3 t, float *rms)
{
	double mc[3] = { 0 }, pc[3] = { 0 }, s[3][3] = { { 0 } }, nm[4][4], v[4][4];
	double err = 0;
	int best = 0;
	vec3 rm;

	if (n < 3)
		return GP_ERANGE;
	for (int i = 0; i < n; i++)
		for (int a = 0; a < 3; a++) {
			mc[a] += m[i][a] / n;
			pc[a] += p[i][a] / n;
		}
	for (int i = 0; i < n; i++)
		for (int a = 0; a < 3; a++)
			for (int b = 0; b < 3; b++)
				s[a][b] += (m[i][a] - mc[a]) * (p[i][b] - pc[b]);
	horn_matrix(s, nm);
	jacobi4(nm, v);
	for (int i = 1; i < 4; i++)
		if (nm[i][i] > nm[best][best])
			best = i;
	/* collinear points leave the top two eigenvalues equal: rotation about the line is
	 * free.  Compare the gap with the trace of S'S-like scale sum |m'|^2. */
	{
		double scale = 0, second = -1e300;

		for (int i = 0; i < n; i++)
			for (int a = 0; a < 3; a++)
				scale += (m[i][a] - mc[a]) * (m[i][a] - mc[a]);
		for (int i = 0; i < 4; i++)
			if (i != best && nm[i][i] > second)
				second = nm[i][i];
		if (!(scale > 1e-10) || nm[best][best] - second < 1e-3 * scale)
			return GP_ERANGE;
	}
	/* eigenvector (w, x, y, z); cglm versors are {x, y, z, w} */
	q[0] = (float)v[1][best];
	q[1] = (float)v[2][best];
	q[2] = (float)v[3][best];
	q[3] = (float)v[0][best];
	glm_quat_normalize(q);
	if (q[3] < 0)
		glm_vec4_negate(q);
	{
		vec3 mcf = { (float)mc[0], (float)mc[1], (float)mc[2] };

		glm_quat_rotatev(q, mcf, rm);
		for (int a = 0; a < 3; a++)
			t[a] = (float)pc[a] - rm[a];
	}
	for (int i = 0; i < n; i++) {
		vec3 mi = { m[i][0], m[i][1], m[i][2] };

		glm_quat_rotatev(q, mi, rm);
		glm_vec3_add(rm, t, rm);
		err += glm_vec3_distance2(rm, (float *)p[i]);
	}
	if (rms != NULL)
		*rms = (float)sqrt(err / n);
	return GP_OK;
}

/* Reflect a tower-frame rotation into the user frame: S R S with S = diag(1, 1, -1) is
 * the rotation by the same angle about -S a, i.e. quaternion (-x, -y, z, w). */
static void
quat_to_user(const versor qt, versor qu)
{
	qu[0] = -qt[0];
	qu[1] = -qt[1];
	qu[2] = qt[2];
	qu[3] = qt[3];
}

void
p5_ypr_from_quat(const versor q, float ypr[3])
{
	mat3 m;
	versor qq;
	float s;

	glm_vec4_copy((float *)q, qq);
	glm_quat_mat3(qq, m);
	/* cglm is column-major, m[col][row]; R = Ry Rx Rz gives R12 = -sin(pitch),
	 * R02 / R22 = tan(yaw), R10 / R11 = tan(roll) */
	s = -m[2][1];
	if (s > 1)
		s = 1;
	if (s < -1)
		s = -1;
	ypr[1] = asinf(s);
	if (fabsf(s) > 0.99999f) {
		/* gimbal lock: yaw and roll turn about the same axis; give it all to yaw */
		ypr[0] = atan2f(-m[0][2], m[0][0]);
		ypr[2] = 0;
	} else {
		ypr[0] = atan2f(m[2][0], m[2][2]);
		ypr[2] = atan2f(m[0][1], m[1][1]);
	}
}

static void
pose_position_only(const struct p5_calib *c, const int *led, vec3 *p, int n,
    const versor q_hold, struct p5_pose *out)
{
	versor q = { 0, 0, 0, 1 };
	vec3 acc = { 0, 0, 0 };

	if (q_hold != NULL)
		glm_vec4_copy((float *)q_hold, q);
	/* the origin each LED implies under the held orientation, averaged */
	for (int i = 0; i < n; i++) {
		vec3 rm, o;

		glm_quat_rotatev(q, (float *)c->model[led[i]], rm);
		glm_vec3_sub((float *)p[i], rm, o);
		glm_vec3_muladds(o, 1.0f / (float)n, acc);
	}
	glm_vec3_copy(acc, out->pos_t);
	glm_vec4_copy(q, out->q_t);
	out->have_pos = 1;
}

void
p5_solve(const struct p5_calib *c, const int led[P5_SLOTS], int raw[P5_SLOTS][3],
    const versor q_hold, float max_rel, struct p5_pose *out)
{
	int lnum[P5_SLOTS], keep[P5_SLOTS], slot_of[P5_SLOTS], n = 0, seen = 0;
	vec3 pts[P5_SLOTS], mod[P5_SLOTS], pk[P5_SLOTS];
	int lk[P5_SLOTS], nk = 0;

	memset(out, 0, sizeof(*out));
	glm_quat_identity(out->q_t);
	glm_quat_identity(out->q);
	for (int s = 0; s < P5_SLOTS; s++) {
		int l = led[s], dup = 0;

		if (l < 0 || l >= P5_LEDS)
			continue;
		for (int j = 0; j < n; j++)
			dup |= lnum[j] == l;
		seen++;
		/* a repeated LED number is corrupt data; the brighter slot wins */
		if (dup || p5_triangulate(c, raw[s][0], raw[s][1], raw[s][2], pts[n]) != GP_OK)
			continue;
		glm_vec3_copy(pts[n], out->led_t[s]);
		lnum[n] = l;
		slot_of[n] = s;
		keep[n] = 1;
		n++;
	}
	out->nseen = seen;
	p5_reject_outliers(c, lnum, pts, n, max_rel, keep);
	for (int i = 0; i < n; i++) {
		if (!keep[i])
			continue;
		out->led_ok[slot_of[i]] = 1;
		glm_vec3_copy(pts[i], pk[nk]);
		glm_vec3_copy((float *)c->model[lnum[i]], mod[nk]);
		lk[nk++] = lnum[i];
	}
	out->nused = nk;
	if (nk >= 3 && p5_fit_rigid(mod, pk, nk, out->q_t, out->pos_t, &out->rms) == GP_OK) {
		out->have_pos = out->have_ori = 1;
	} else if (nk >= 1) {
		pose_position_only(c, lk, pk, nk < 3 ? nk : 2, q_hold, out);
	}
	if (!out->have_pos)
		return;
	out->pos[0] = out->pos_t[0];
	out->pos[1] = out->pos_t[1];
	out->pos[2] = -out->pos_t[2];
	quat_to_user(out->q_t, out->q);
	p5_ypr_from_quat(out->q, out->ypr);
}
