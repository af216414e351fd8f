/* SPDX-License-Identifier: MIT */
/* rt_names.c - which joint of a mocap skeleton is which bone: the built-in naming
 * conventions, a fallback by topology, and user map files (retarget.h). */
#include "core/model/retarget.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/ascii.h"
#include "core/base/err.h"
#include "core/base/file.h"

const char *
rt_role_name(int role)
{
	static const char *const names[RT_NROLES] = {
		"hips", "neck", "head",
		"left clavicle", "left upper arm", "left forearm", "left hand",
		"right clavicle", "right upper arm", "right forearm", "right hand",
		"left upper leg", "left lower leg", "left foot", "left toe",
		"right upper leg", "right lower leg", "right foot", "right toe"
	};

	return role >= 0 && role < RT_NROLES ? names[role] : "?";
}

/* A convention: per role, '|'-separated names; markers are joints that only this
 * convention has, which break ties between conventions that name the bones alike. */
struct convention {
	const char *name;
	const char *const *role;   /* [RT_NROLES] */
	const char *markers;
};

/* Left and right rows are written once with '<' for "Left"/"L"-style side words:
 * '<' expands to the side word of the row, '>' to its one-letter form; the right-side
 * entries are NULL and take the left ones (see apply_convention). */
static const char *const humanik[RT_NROLES] = {
	"Hips", "Neck", "Head",
	"<Shoulder", "<Arm", "<ForeArm", "<Hand", NULL, NULL, NULL, NULL,
	"<UpLeg", "<Leg", "<Foot", "<ToeBase|<Toe", NULL, NULL, NULL, NULL
};
static const char *const biped_friendly[RT_NROLES] = {
	"Hips", "Neck", "Head",
	"<Collar", "<Shoulder", "<Elbow", "<Wrist", NULL, NULL, NULL, NULL,
	"<Hip", "<Knee", "<Ankle", "<Toe", NULL, NULL, NULL, NULL
};
static const char *const unity[RT_NROLES] = {
	"Hips", "Neck", "Head",
	"Shoulder_>|<Shoulder", "UpperArm_>|<UpperArm", "LowerArm_>|<LowerArm",
	"Hand_>|<Hand", NULL, NULL, NULL, NULL,
	"UpperLeg_>|<UpperLeg", "LowerLeg_>|<LowerLeg", "Foot_>|<Foot", "Toes_>|<Toes",
	NULL, NULL, NULL, NULL
};

/* Mixamo, CMU's cgspeed conversion and MotionBuilder all use HumanIK's bone names. */
static const struct convention conventions[] = {
	{ "Mixamo/AnimatedDrawings", humanik,
	  "Spine1|Spine2|Spine3|HeadTop_End|LeftHandEnd|RightHandEnd" },
	{ "CMU (cgspeed)", humanik,
	  "LHipJoint|RHipJoint|LowerBack|Neck1|LeftFingerBase|RightFingerBase|LThumb|RThumb" },
	{ "3ds Max biped-friendly (CMU, Eyes JAPAN)", biped_friendly, "Chest|Chest2|Chest3|Chest4" },
	{ "Bandai Namco/Unity", unity, "joint_Root|UpperChest" },
	{ "MotionBuilder/HumanIK", humanik,
	  "Reference|LeftArmRoll|LeftForeArmRoll|LeftUpLegRoll|LeftLegRoll" },
};
#define NCONV ((int)(sizeof(conventions) / sizeof(conventions[0])))

/* The part of a joint name after its last ':' ("mixamorig:Hips" -> "Hips"). */
static const char *
bare(const char *s)
{
	const char *c = strrchr(s, ':');

	return c != NULL ? c + 1 : s;
}

/* Does the bare name s equal the pattern p[0..n) for side word `side` ("Left", "Right",
 * "" for no side), case-insensitively? */
static int
name_is(const char *s, const char *p, size_t n, const char *side)
{
	char want[SKEL_NAME_MAX + 8];
	size_t o = 0;

	for (size_t i = 0; i < n && o + 8 < sizeof(want); i++) {
		if (p[i] == '<' || p[i] == '>') {
			const char *w = p[i] == '<' ? side : (side[0] == 'L' ? "L" : "R");

			while (*w != '\0' && o + 1 < sizeof(want))
				want[o++] = *w++;
		} else {
			want[o++] = p[i];
		}
	}
	want[o] = '\0';
	for (o = 0; s[o] != '\0' && want[o] != '\0'; o++)
		if (gp_lower((unsigned char)s[o]) != gp_lower((unsigned char)want[o]))
			return 0;
	return s[o] == '\0' && want[o] == '\0';
}

/* The joint matching any of the '|'-separated patterns, or -1. */
static int
find_pattern(const struct skel *s, const char *pats, const char *side)
{
	while (pats != NULL && *pats != '\0') {
		const char *bar = strchr(pats, '|');
		size_t n = bar != NULL ? (size_t)(bar - pats) : strlen(pats);

		for (int i = 0; i < s->n; i++)
			if (!s->is_end[i] && name_is(bare(s->name[i]), pats, n, side))
				return i;
		pats = bar != NULL ? bar + 1 : NULL;
	}
	return -1;
}

static int
apply_convention(const struct skel *s, const struct convention *cv, struct rt_roles *r)
{
	int named = 0;

	for (int k = 0; k < RT_NROLES; k++)
		r->node[k] = -1;
	for (int k = 0; k < RT_NROLES; k++) {
		/* the right-side rows repeat the left ones: 4 arm and 4 leg roles apart */
		int right = (k >= RT_R_CLAVICLE && k <= RT_R_HAND) ||
		    (k >= RT_R_UPPER_LEG && k <= RT_R_TOE);
		const char *pats = cv->role[right ? k - 4 : k];

		r->node[k] = find_pattern(s, pats, right ? "Right" : k <= RT_HEAD ? "" : "Left");
		named += r->node[k] >= 0;
	}
	r->how = cv->name;
	return named;
}

static int
markers(const struct skel *s, const char *m)
{
	int n = 0;

	while (m != NULL && *m != '\0') {
		const char *bar = strchr(m, '|');
		size_t l = bar != NULL ? (size_t)(bar - m) : strlen(m);

		for (int i = 0; i < s->n; i++)
			if (!s->is_end[i] && name_is(bare(s->name[i]), m, l, ""))
				n++;
		m = bar != NULL ? bar + 1 : NULL;
	}
	return n;
}

/* ---- topology -------------------------------------------------------------------- */

static int
subtree_size(const struct skel *s, int j)
{
	int n = 0;

	for (int i = j, end = skel_subtree_end(s, j); i < end; i++)
		n += !s->is_end[i];
	return n;
}

static int
joint_children(const struct skel *s, int j, int *kids, int max)
{
	int n = 0;

	for (int i = j + 1; i < s->n; i++)
		if (s->parent[i] == j && !s->is_end[i] && n < max)
			kids[n++] = i;
	return n;
}

static float
bone_len(const struct skel *s, int i)
{
	return glm_vec3_norm(s->offset[i]);
}

/* Joints from j down the largest child while the chain does not branch (stop_branch) or
 * until a leaf; returns the count. */
static int
chain(const struct skel *s, int j, int stop_branch, int *out, int max)
{
	int n = 0;

	while (j >= 0 && n < max) {
		int kids[16], nk = joint_children(s, j, kids, 16), best = -1, bs = 0;

		out[n++] = j;
		if (nk == 0 || (stop_branch && nk > 1))
			break;
		for (int k = 0; k < nk; k++) {
			int z = subtree_size(s, kids[k]);

			if (z > bs)
				bs = z, best = kids[k];
		}
		j = best;
	}
	return n;
}

/* The two consecutive bones of a chain that are longest together are the limb's upper
 * and lower bones: joints c[i], c[i + 1] and the end c[i + 2].  -1 if too short. */
static int
limb_start(const struct skel *s, const int *c, int n)
{
	int best = -1;
	float bl = 0.0f;

	for (int i = 0; i + 2 < n; i++) {
		float l = bone_len(s, c[i + 1]) + bone_len(s, c[i + 2]);

		if (l > bl * 1.0001f)
			bl = l, best = i;
	}
	return best;
}

/* -1 left, 1 right, 0 unknown from a name's side word or letter. */
static int
name_side(const char *name)
{
	const char *b = bare(name);
	size_t l = strlen(b);
	char low[SKEL_NAME_MAX];

	for (size_t i = 0; i <= l; i++)
		low[i] = (char)gp_lower((unsigned char)b[i]);
	if (strstr(low, "left") != NULL)
		return -1;
	if (strstr(low, "right") != NULL)
		return 1;
	if (l >= 2 && (b[0] == 'L' || b[0] == 'R') && ((b[1] >= 'A' && b[1] <= 'Z') ||
	    b[1] == '_' || b[1] == ' '))
		return b[0] == 'L' ? -1 : 1;
	if (l >= 2 && (b[l - 2] == '_' || b[l - 2] == '.') && (low[l - 1] == 'l' ||
	    low[l - 1] == 'r'))
		return low[l - 1] == 'l' ? -1 : 1;
	return 0;
}

/* 1 when chain a is the left one of a and b: names first, else the rest pose (the
 * character's left is -x in the control frame). */
static int
is_left(const struct skel *s, int a, int b, vec3 *rest)
{
	int sa = name_side(s->name[a]), sb = name_side(s->name[b]);

	if (sa != 0 && sa != sb)
		return sa < 0;
	if (sb != 0)
		return sb > 0;
	return rest[a][0] <= rest[b][0];
}

/* Fill a leg's or an arm's roles from the chain starting at c0. */
static void
topo_chain(const struct skel *s, int c0, int arm, int left, struct rt_roles *r)
{
	int c[64], n = chain(s, c0, arm, c, 64), i = limb_start(s, c, n);
	int base = arm ? (left ? RT_L_CLAVICLE : RT_R_CLAVICLE) :
	    (left ? RT_L_UPPER_LEG : RT_R_UPPER_LEG);

	if (i < 0)
		return;
	if (arm) {
		if (i >= 1)
			r->node[base] = c[i - 1];
		r->node[base + 1] = c[i];
		r->node[base + 2] = c[i + 1];
		r->node[base + 3] = c[i + 2];
	} else {
		r->node[base] = c[i];
		r->node[base + 1] = c[i + 1];
		r->node[base + 2] = c[i + 2];
		if (i + 3 < n)
			r->node[base + 3] = c[i + 3];
	}
}

/* Hips: the first joint with three or more joint children; of its children the largest
 * subtree is the spine and the two next are the legs.  Up the spine, the first joint
 * with three or more children carries the neck (the smallest branch) and the arms. */
static int
topology(const struct skel *s, struct rt_roles *r)
{
	vec3 rest[SKEL_MAX_NODES];
	int hips = -1, kids[16], nk, order[16], chest = -1, named = 0;

	for (int k = 0; k < RT_NROLES; k++)
		r->node[k] = -1;
	r->how = "topology";
	skel_rest_positions(s, rest);
	for (int i = 0; i < s->n && hips < 0; i++)
		if (!s->is_end[i] && joint_children(s, i, kids, 16) >= 3)
			hips = i;
	if (hips < 0)
		return 0;
	r->node[RT_HIPS] = hips;
	nk = joint_children(s, hips, kids, 16);
	/* order the children by subtree size, largest first */
	for (int k = 0; k < nk; k++)
		order[k] = kids[k];
	for (int a = 0; a < nk; a++)
		for (int b = a + 1; b < nk; b++)
			if (subtree_size(s, order[b]) > subtree_size(s, order[a])) {
				int t = order[a];

				order[a] = order[b];
				order[b] = t;
			}
	{
		int left = is_left(s, order[1], order[2], rest);

		topo_chain(s, order[1], 0, left, r);
		topo_chain(s, order[2], 0, !left, r);
	}
	for (int j = order[0]; j >= 0;) {
		int c[16], n = joint_children(s, j, c, 16);

		if (n >= 3) {
			chest = j;
			break;
		}
		j = n >= 1 ? c[0] : -1;
	}
	if (chest >= 0) {
		int smallest = -1, arms[2], na = 0;

		nk = joint_children(s, chest, kids, 16);
		for (int k = 0; k < nk; k++)
			if (smallest < 0 || subtree_size(s, kids[k]) < subtree_size(s, smallest))
				smallest = kids[k];
		for (int k = 0; k < nk && na < 2; k++)
			if (kids[k] != smallest)
				arms[na++] = kids[k];
		if (na == 2) {
			int left = is_left(s, arms[0], arms[1], rest);

			topo_chain(s, arms[0], 1, left, r);
			topo_chain(s, arms[1], 1, !left, r);
		}
		{
			int c[16], n = chain(s, smallest, 0, c, 16);

			r->node[RT_NECK] = c[0];
			if (n >= 2)
				r->node[RT_HEAD] = c[n - 1];
		}
	}
	for (int k = 0; k < RT_NROLES; k++)
		named += r->node[k] >= 0;
	return named;
}

static int
legs_named(const struct rt_roles *r)
{
	return r->node[RT_HIPS] >= 0 && r->node[RT_L_UPPER_LEG] >= 0 &&
	    r->node[RT_L_LOWER_LEG] >= 0 && r->node[RT_L_FOOT] >= 0 &&
	    r->node[RT_R_UPPER_LEG] >= 0 && r->node[RT_R_LOWER_LEG] >= 0 &&
	    r->node[RT_R_FOOT] >= 0;
}

int
rt_find_roles(const struct skel *s, struct rt_roles *r)
{
	struct rt_roles t;
	int best = -1, bs = -1, named, topo;

	for (int c = 0; c < NCONV; c++) {
		int score = 4 * apply_convention(s, &conventions[c], &t) +
		    markers(s, conventions[c].markers);

		if (score > bs)
			bs = score, best = c;
	}
	named = apply_convention(s, &conventions[best], r);
	if (legs_named(r))
		return named;
	/* names fail: take the whole skeleton by topology when that finds the legs */
	if ((topo = topology(s, &t)) > 0 && legs_named(&t)) {
		*r = t;
		return topo;
	}
	return named;
}

/* ---- map files ------------------------------------------------------------------- */

static char *
trim(char *s)
{
	char *e = s + strlen(s);

	while (*s == ' ' || *s == '\t')
		s++;
	while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
		*--e = '\0';
	return s;
}

/* One map line, NUL-terminated and trimmed of nothing yet.  Names in messages are cut at
 * their first odd byte, and left out when the map was named by a trace (err->no_quote). */
static int
map_line(char *line, const char *name, int ln, const struct skel *chr,
    const struct skel *src, int *src_of, unsigned char *seen, struct gp_error *err)
{
	char *hash, *eq, *a, *b, q[64];
	int cj, sj, quiet = gp_error_no_quote(err);

	if ((hash = strchr(line, '#')) != NULL)
		*hash = '\0';
	a = trim(line);
	if (*a == '\0')
		return GP_OK;
	if ((eq = strchr(a, '=')) == NULL)
		return quiet ? gp_error_set(err, GP_EPARSE, name, ln, 0,
		    "expected 'character_joint = source_joint' (not a joint map)") :
		    gp_error_set(err, GP_EPARSE, name, ln, 0,
		    "expected 'character_joint = source_joint', got '%s'",
		    gp_quote_cut(q, sizeof(q), a, 60));
	*eq = '\0';
	b = trim(eq + 1);
	a = trim(a);
	if (*a == '\0' || *b == '\0')
		return gp_error_set(err, GP_EPARSE, name, ln, 0,
		    "expected 'character_joint = source_joint'");
	if ((cj = skel_find(chr, a)) < 0)
		return quiet ? gp_error_set(err, GP_ENOENT, name, ln, 0,
		    "the left side names no joint of the character") :
		    gp_error_set(err, GP_ENOENT, name, ln, 0, "the character has no joint '%s'",
		    gp_quote_cut(q, sizeof(q), a, 60));
	if ((sj = skel_find(src, b)) < 0)
		return quiet ? gp_error_set(err, GP_ENOENT, name, ln, 0,
		    "the right side names no joint of the motion file") :
		    gp_error_set(err, GP_ENOENT, name, ln, 0, "the motion file has no joint '%s'",
		    gp_quote_cut(q, sizeof(q), b, 60));
	if (seen[cj])
		return quiet ? gp_error_set(err, GP_EPARSE, name, ln, 0,
		    "a character joint is mapped twice") :
		    gp_error_set(err, GP_EPARSE, name, ln, 0,
		    "character joint '%s' is mapped twice", gp_quote_cut(q, sizeof(q), a, 60));
	seen[cj] = 1;
	src_of[cj] = sj;
	return GP_OK;
}

int
rt_map_parse(const char *text, size_t len, const char *name, const struct skel *chr,
    const struct skel *src, int *src_of, struct gp_error *err)
{
	char line[RT_MAP_MAX_LINE + 1];
	unsigned char seen[SKEL_MAX_NODES] = {0};
	const char *p = text, *end = text + len;
	int ln = 0, rc = GP_OK;

	if (len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0)
		p += 3;  /* a UTF-8 byte order mark is no part of the first joint's name */
	while (rc == GP_OK && p < end) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));
		size_t n = nl != NULL ? (size_t)(nl - p) : (size_t)(end - p);

		ln++;
		if (n > RT_MAP_MAX_LINE)
			return gp_error_set(err, GP_ELIMIT, name, ln, 0, "line longer than %d bytes",
			    RT_MAP_MAX_LINE);
		/* a NUL would end the line as a string and hide the rest of it */
		if (memchr(p, '\0', n) != NULL)
			return gp_error_set(err, GP_EPARSE, name, ln, 0, "a NUL byte in the line (a "
			    "joint map is text)");
		memcpy(line, p, n);
		line[n] = '\0';
		rc = map_line(line, name, ln, chr, src, src_of, seen, err);
		p = nl != NULL ? nl + 1 : end;
	}
	return rc;
}

int
rt_map_read(const char *path, const struct skel *chr, const struct skel *src,
    int *src_of, struct gp_error *err)
{
	char *text;
	size_t len;
	int rc;

	if ((rc = gp_file_read(path, RT_MAP_MAX_FILE, &text, &len, err)) != GP_OK)
		return rc;
	rc = rt_map_parse(text, len, path, chr, src, src_of, err);
	free(text);
	return rc;
}
