/*
 * aero_vehicle.c - the wings of a vehicle and the hull's air drag, built
 * from the [wing NAME] and [aero] sections of a vehicle file (aero.h).
 *
 * The loader hands over keys as text; finish() checks them, builds each
 * section (NACA code, flat plate, or a coordinate file: this is the one
 * place the aerodynamics reads a file, through util_read_file, so the
 * section parser itself stays free of I/O) and prepares everything the
 * hot path needs: thin-airfoil properties, the gap polyline, Helmbold's
 * slope, F(AR), each trailing edge's place relative to the transom, and
 * with [aero] channel = table a table of each wing's channel lift.
 * aero_vehicle_forces() then only does arithmetic on that const data: the
 * equilibrium solver calls it many times per operating point.
 *
 * The vehicle is one flat allocation (fixed arrays, no pointers inside),
 * so a copy is a memcpy.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/section.h"
#include "model/wing.h"

#define DEG (M_PI / 180.0)
#define RHO_AIR_DEFAULT 1.225		/* ISA sea level */
#define NU_AIR_DEFAULT 1.46e-5		/* air at 15 C */
#define HULL_CD_DEFAULT 0.70		/* seed eq. 17, after Savitsky */

enum { ROLE_AUTO = 0, ROLE_MAIN = 1, ROLE_TAIL = 2 };

/* which keys were given */
enum {
	K_SPAN = 1 << 0, K_CHORD = 1 << 1, K_AIRFOIL = 1 << 2, K_INC = 1 << 3,
	K_X = 1 << 4, K_Z = 1 << 5, K_TE = 1 << 6
};

struct av_wing {
	char name[48];
	unsigned have;
	double span_m, chord_m, incidence_rad, x_m, z_m, te_height_m, oswald_e;
	int role;
	char airfoil[256];
	char polar[256];		/* "" when none */
	/* prepared by finish */
	struct section sec;
	struct wing_aero aero;
	double area_m2;
	double te_fwd_transom_m;	/* trailing edge forward of the transom */
	double sin_inc, cos_inc;	/* of incidence_rad */
	int downwash_from;		/* index of the main wing, or -1 */
	/* the channel at the hull-clear trims (aero_vehicle_clear_prepare), nclear of them */
	struct wing_channel_pre clear[AERO_CLEAR_TRIMS];
};

struct aero_vehicle {
	int nwings;
	int finished;
	int main_wing;			/* -1 without wings */
	int order[AERO_MAX_WINGS];	/* the wings in the order forces_in takes them (finish) */
	enum aero_method method;
	double rho_air_kgpm3, nu_air_m2ps, hull_cd;
	double frontal_area_m2;		/* [aero] override, 0 if none */
	int channel_table;		/* [aero] channel = table */
	struct aero_hull_geom hull;
	struct av_wing wing[AERO_MAX_WINGS];
	int nclear;			/* trims prepared (aero_vehicle_clear_prepare); 0: none */
};

const char *
aero_method_name(enum aero_method m)
{
	switch (m) {
	case AERO_METHOD_AMIRI2014:
		return "amiri2014";
	case AERO_METHOD_CONSISTENT:
		return "consistent";
	}
	return "unknown";
}

int
aero_method_parse(const char *s, enum aero_method *out)
{
	if (s == NULL)
		return -1;
	if (strcmp(s, "amiri2014") == 0)
		*out = AERO_METHOD_AMIRI2014;
	else if (strcmp(s, "consistent") == 0)
		*out = AERO_METHOD_CONSISTENT;
	else
		return -1;
	return 0;
}

struct aero_vehicle *
aero_vehicle_new(void)
{
	struct aero_vehicle *v = calloc(1, sizeof *v);

	if (v == NULL)
		return NULL;
	v->method = AERO_METHOD_CONSISTENT;
	v->rho_air_kgpm3 = RHO_AIR_DEFAULT;
	v->nu_air_m2ps = NU_AIR_DEFAULT;
	v->hull_cd = HULL_CD_DEFAULT;
	v->main_wing = -1;
	return v;
}

void
aero_vehicle_free(struct aero_vehicle *v)
{
	free(v);
}

struct aero_vehicle *
aero_vehicle_copy(const struct aero_vehicle *v)
{
	struct aero_vehicle *c;

	if (v == NULL || (c = calloc(1, sizeof *c)) == NULL)
		return NULL;
	memcpy(c, v, sizeof *c);
	return c;
}

enum aero_method
aero_vehicle_method(const struct aero_vehicle *v)
{
	return v->method;
}

void
aero_vehicle_air(const struct aero_vehicle *v, double *rho, double *nu)
{
	if (rho != NULL)
		*rho = v->rho_air_kgpm3;
	if (nu != NULL)
		*nu = v->nu_air_m2ps;
}

double
aero_vehicle_least_chord(const struct aero_vehicle *v)
{
	double c = 0;
	int i;

	for (i = 0; v != NULL && i < v->nwings; i++)
		if (i == 0 || v->wing[i].chord_m < c)
			c = v->wing[i].chord_m;
	return c;
}

int
aero_vehicle_nwings(const struct aero_vehicle *v)
{
	return v->nwings;
}

const char *
aero_vehicle_wing_name(const struct aero_vehicle *v, int i)
{
	return (i >= 0 && i < v->nwings) ? v->wing[i].name : NULL;
}

static int
num(const char *key, const char *value, double lo, double hi, double *out, struct util_err *err)
{
	double d;

	if (util_parse_double(value, &d) != 0)
		return util_err_set(err, NULL, 0, key, "not a number: '%s'", value);
	if (!(d >= lo && d <= hi))
		return util_err_set(err, NULL, 0, key, "%g out of range %g..%g", d, lo, hi);
	*out = d;
	return 0;
}

int
aero_vehicle_wing_key(struct aero_vehicle *v, const char *wing, const char *key,
    const char *value, struct util_err *err)
{
	struct av_wing *w = NULL;
	double d = 0.0;	/* num() sets it on success: gcc -O3 cannot see that */
	int i;

	if (v == NULL || wing == NULL || key == NULL || value == NULL)
		return util_err_set(err, NULL, 0, key, "missing wing, key or value");
	if (v->finished)
		return util_err_set(err, NULL, 0, key, "vehicle already finished");
	for (i = 0; i < v->nwings; i++)
		if (strcmp(v->wing[i].name, wing) == 0)
			w = &v->wing[i];
	if (w == NULL) {
		if (wing[0] == '\0' || strlen(wing) >= sizeof w->name)
			return util_err_set(err, NULL, 0, key, "wing name '%s' empty or too long", wing);
		if (v->nwings >= AERO_MAX_WINGS)
			return util_err_set(err, NULL, 0, key, "more than %d [wing] sections",
			    AERO_MAX_WINGS);
		w = &v->wing[v->nwings++];
		memset(w, 0, sizeof *w);
		snprintf(w->name, sizeof w->name, "%s", wing);
		w->oswald_e = 1.0;
		w->downwash_from = -1;
	}
	if (strcmp(key, "span_m") == 0) {
		if (num(key, value, 1e-3, 1e3, &w->span_m, err) != 0)
			return -1;
		w->have |= K_SPAN;
	} else if (strcmp(key, "chord_m") == 0) {
		if (num(key, value, 1e-3, 1e2, &w->chord_m, err) != 0)
			return -1;
		w->have |= K_CHORD;
	} else if (strcmp(key, "airfoil") == 0) {
		if (value[0] == '\0' || strlen(value) >= sizeof w->airfoil)
			return util_err_set(err, NULL, 0, key, "airfoil name empty or too long");
		snprintf(w->airfoil, sizeof w->airfoil, "%s", value);
		w->have |= K_AIRFOIL;
	} else if (strcmp(key, "incidence_deg") == 0) {
		if (num(key, value, -30.0, 30.0, &d, err) != 0)
			return -1;
		w->incidence_rad = d * DEG;
		w->have |= K_INC;
	} else if (strcmp(key, "x_m") == 0) {
		if (num(key, value, -1e3, 1e3, &w->x_m, err) != 0)
			return -1;
		w->have |= K_X;
	} else if (strcmp(key, "z_m") == 0) {
		if (num(key, value, -1e2, 1e2, &w->z_m, err) != 0)
			return -1;
		w->have |= K_Z;
	} else if (strcmp(key, "te_height_m") == 0) {
		if (num(key, value, -1e2, 1e2, &w->te_height_m, err) != 0)
			return -1;
		w->have |= K_TE;
	} else if (strcmp(key, "polar") == 0) {
		if (value[0] == '\0' || strlen(value) >= sizeof w->polar)
			return util_err_set(err, NULL, 0, key, "polar file name empty or too long");
		snprintf(w->polar, sizeof w->polar, "%s", value);
	} else if (strcmp(key, "oswald_e") == 0) {
		if (num(key, value, 0.3, 1.5, &w->oswald_e, err) != 0)
			return -1;
	} else if (strcmp(key, "role") == 0) {
		if (strcmp(value, "main") == 0)
			w->role = ROLE_MAIN;
		else if (strcmp(value, "tail") == 0)
			w->role = ROLE_TAIL;
		else
			return util_err_set(err, NULL, 0, key, "'%s' is not main or tail", value);
	} else {
		return util_err_set(err, NULL, 0, key, "unknown key in [wing %s] (span_m, chord_m, "
		    "airfoil, polar, incidence_deg, x_m, z_m, te_height_m, oswald_e, role)", wing);
	}
	return 0;
}

int
aero_vehicle_aero_key(struct aero_vehicle *v, const char *key, const char *value,
    struct util_err *err)
{
	if (v == NULL || key == NULL || value == NULL)
		return util_err_set(err, NULL, 0, key, "missing key or value");
	if (v->finished)
		return util_err_set(err, NULL, 0, key, "vehicle already finished");
	if (strcmp(key, "method") == 0) {
		if (aero_method_parse(value, &v->method) != 0)
			return util_err_set(err, NULL, 0, key,
			    "'%s' is not a method (amiri2014 or consistent)", value);
	} else if (strcmp(key, "rho_air_kgpm3") == 0) {
		return num(key, value, 0.1, 5.0, &v->rho_air_kgpm3, err);
	} else if (strcmp(key, "nu_air_m2ps") == 0) {
		return num(key, value, 1e-6, 1e-3, &v->nu_air_m2ps, err);
	} else if (strcmp(key, "hull_cd") == 0) {
		return num(key, value, 0.0, 3.0, &v->hull_cd, err);
	} else if (strcmp(key, "frontal_area_m2") == 0) {
		return num(key, value, 1e-6, 1e3, &v->frontal_area_m2, err);
	} else if (strcmp(key, "channel") == 0) {
		if (strcmp(value, "table") == 0)
			v->channel_table = 1;
		else if (strcmp(value, "exact") == 0)
			v->channel_table = 0;
		else
			return util_err_set(err, NULL, 0, key, "'%s' is not table or exact", value);
	} else {
		return util_err_set(err, NULL, 0, key, "unknown key in [aero] (method, "
		    "rho_air_kgpm3, nu_air_m2ps, hull_cd, frontal_area_m2, channel)");
	}
	return 0;
}

/*
 * An error from a file a wing names (its airfoil or polar): the loader
 * reports its own file and line, so the named file's place goes into the
 * message ("clarky.dat:37: y: not a finite number") and the field says
 * which key led there.
 */
static int
wing_file_err(struct util_err *err, const char *field)
{
	char inner[sizeof err->msg];

	util_err_str(err, inner, sizeof inner);
	return util_err_set(err, NULL, 0, field, "%s", inner);
}

/*
 * name, or basedir/name when name is relative: 0, or -1 when it does not
 * fit (it was cut short, and the file opened another's name).
 */
static int
av_path(char *path, size_t len, const char *basedir, const char *name)
{
	int n;

	if (name[0] == '/' || basedir == NULL || basedir[0] == '\0')
		n = snprintf(path, len, "%s", name);
	else
		n = snprintf(path, len, "%s/%s", basedir, name);
	return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* Build a wing's section: a built-in name, else a file under basedir. */
static int
load_section(struct av_wing *w, const char *basedir, struct util_err *err)
{
	char path[PATH_MAX], field[96];
	char *text = NULL;
	int rc;

	snprintf(field, sizeof field, "[wing %s] airfoil", w->name);
	rc = section_builtin(w->airfoil, &w->sec, err);
	if (rc == 0)
		return 0;
	if (rc < 0) {
		char msg[sizeof err->msg];

		snprintf(msg, sizeof msg, "%s", err->msg);
		return util_err_set(err, NULL, 0, field, "%s", msg);
	}
	if (av_path(path, sizeof path, basedir, w->airfoil) != 0)
		return util_err_set(err, NULL, 0, field, "path too long");
	if ((text = util_read_file(path, NULL, err)) == NULL)
		return wing_file_err(err, field);
	rc = section_parse_text(text, path, &w->sec, err);
	free(text);
	return rc != 0 ? wing_file_err(err, field) : 0;
}

/* A measured polar for a wing: the file under basedir, parsed, applied. */
static int
load_polar(struct av_wing *w, const char *basedir, struct util_err *err)
{
	char path[PATH_MAX], field[96];
	char *text = NULL;
	struct section_polar *p;
	int rc = -1;

	snprintf(field, sizeof field, "[wing %s] polar", w->name);
	if (av_path(path, sizeof path, basedir, w->polar) != 0)
		return util_err_set(err, NULL, 0, field, "path too long");
	if ((p = malloc(sizeof *p)) == NULL)
		return util_err_set(err, NULL, 0, field, "out of memory");
	if ((text = util_read_file(path, NULL, err)) == NULL) {
		wing_file_err(err, field);
		goto out;
	}
	if (section_polar_parse_text(text, path, p, err) != 0) {
		wing_file_err(err, field);
		goto out;
	}
	if (wing_aero_set_polar(&w->aero, p) != 0) {
		util_err_set(err, path, 0, field, "polar unusable");
		goto out;
	}
	rc = 0;
out:
	free(text);
	free(p);
	return rc;
}

/* Placement and heights that depend on lengths (again after scaling). */
static void
place_wings(struct aero_vehicle *v)
{
	int i;

	for (i = 0; i < v->nwings; i++) {
		struct av_wing *w = &v->wing[i];

		w->area_m2 = w->span_m * w->chord_m;
		/* the aerodynamic centre is the quarter chord; the trailing edge
		 * lies 3/4 chord aft of it along the chord line */
		w->te_fwd_transom_m = v->hull.lcg_m - (w->x_m + 0.75 * w->chord_m * cos(w->incidence_rad));
		w->sin_inc = sin(w->incidence_rad);
		w->cos_inc = cos(w->incidence_rad);
	}
}

int
aero_vehicle_finish(struct aero_vehicle *v, const struct aero_hull_geom *hull,
    const char *basedir, struct util_err *err)
{
	struct util_err dummy;
	int i, n, main_i = -1;
	char field[96];

	if (err == NULL)
		err = &dummy;	/* the file helpers below write into it */
	if (v == NULL || hull == NULL)
		return util_err_set(err, NULL, 0, NULL, "aero_vehicle_finish: no vehicle or hull");
	if (v->finished)
		return util_err_set(err, NULL, 0, NULL, "vehicle already finished");
	if (!isfinite(hull->lcg_m) || !isfinite(hull->vcg_m) || !isfinite(hull->frontal_area_m2))
		return util_err_set(err, NULL, 0, "[hull]", "hull position or frontal area not finite");
	v->hull = *hull;
	if (v->frontal_area_m2 > 0.0)
		v->hull.frontal_area_m2 = v->frontal_area_m2;
	if (!(v->hull.frontal_area_m2 > 0.0))
		return util_err_set(err, NULL, 0, "frontal_area_m2",
		    "the hull's frontal area is needed for its air drag (seed eq. 17): give "
		    "frontal_area_m2 in [hull] or [aero]");
	for (i = 0; i < v->nwings; i++) {
		struct av_wing *w = &v->wing[i];
		const char *miss = NULL;
		double te_from_z;

		if (!(w->have & K_SPAN))
			miss = "span_m";
		else if (!(w->have & K_CHORD))
			miss = "chord_m";
		else if (!(w->have & K_AIRFOIL))
			miss = "airfoil";
		else if (!(w->have & K_X))
			miss = "x_m";
		else if (!(w->have & (K_Z | K_TE)))
			miss = "te_height_m";
		if (miss != NULL) {
			snprintf(field, sizeof field, "[wing %s] %s", w->name, miss);
			return util_err_set(err, NULL, 0, field, "missing (required)");
		}
		/* The aerodynamic centre sits 3/4 chord ahead of the trailing
		 * edge along the chord: derive the one height not given, check
		 * the two when both are. */
		te_from_z = hull->vcg_m + w->z_m - 0.75 * w->chord_m * sin(w->incidence_rad);
		if (!(w->have & K_TE)) {
			w->te_height_m = te_from_z;
		} else if (!(w->have & K_Z)) {
			w->z_m = w->te_height_m + 0.75 * w->chord_m * sin(w->incidence_rad) - hull->vcg_m;
		} else if (fabs(te_from_z - w->te_height_m) > 0.02 * w->chord_m) {
			snprintf(field, sizeof field, "[wing %s] te_height_m", w->name);
			return util_err_set(err, NULL, 0, field,
			    "%.4g m disagrees with z_m (which puts the trailing edge %.4g m above the "
			    "keel: vcg + z_m - 3/4 chord sin(incidence)); give one of them",
			    w->te_height_m, te_from_z);
		}
		if (!(w->span_m / w->chord_m >= 0.05 && w->span_m / w->chord_m <= 1e4)) {
			snprintf(field, sizeof field, "[wing %s] span_m", w->name);
			return util_err_set(err, NULL, 0, field,
			    "aspect ratio span/chord %g outside 0.05..1e4", w->span_m / w->chord_m);
		}
		if (load_section(w, basedir, err) != 0)
			return -1;
		if (wing_aero_prepare(&w->sec, w->span_m / w->chord_m, w->oswald_e, v->method,
		    &w->aero) != 0 || (v->channel_table && wing_aero_build_table(&w->aero) != 0)) {
			snprintf(field, sizeof field, "[wing %s] airfoil", w->name);
			return util_err_set(err, NULL, 0, field, "section '%s' unusable", w->airfoil);
		}
		if (w->polar[0] != '\0' && load_polar(w, basedir, err) != 0)
			return -1;
		if (w->role == ROLE_MAIN) {
			if (main_i >= 0) {
				snprintf(field, sizeof field, "[wing %s] role", w->name);
				return util_err_set(err, NULL, 0, field, "two wings with role = main");
			}
			main_i = i;
		}
	}
	place_wings(v);
	if (main_i < 0) {
		for (i = 0; i < v->nwings; i++)
			if (v->wing[i].role != ROLE_TAIL &&
			    (main_i < 0 || v->wing[i].area_m2 > v->wing[main_i].area_m2))
				main_i = i;
	}
	v->main_wing = main_i;
	for (i = 0; i < v->nwings; i++) {
		struct av_wing *w = &v->wing[i];

		w->downwash_from = -1;
		if (main_i >= 0 && i != main_i &&
		    (w->role == ROLE_TAIL || w->x_m > v->wing[main_i].x_m))
			w->downwash_from = main_i;
	}
	/* the main wing first: the others may sit in its downwash */
	n = 0;
	if (main_i >= 0)
		v->order[n++] = main_i;
	for (i = 0; i < v->nwings; i++)
		if (i != main_i)
			v->order[n++] = i;
	v->finished = 1;
	return 0;
}

struct aero_vehicle *
aero_vehicle_scaled(const struct aero_vehicle *v, double scale)
{
	struct aero_vehicle *c;
	int i;

	if (v == NULL || !(scale > 0.0) || !isfinite(scale))
		return NULL;
	if ((c = aero_vehicle_copy(v)) == NULL)
		return NULL;
	c->nclear = 0;		/* its wings move: the clear trims are the other scale's */
	c->hull.lcg_m /= scale;
	c->hull.vcg_m /= scale;
	c->hull.length_m /= scale;
	c->hull.beam_m /= scale;
	c->hull.frontal_area_m2 /= scale * scale;
	if (c->frontal_area_m2 > 0.0)
		c->frontal_area_m2 /= scale * scale;
	for (i = 0; i < c->nwings; i++) {
		struct av_wing *w = &c->wing[i];

		w->span_m /= scale;
		w->chord_m /= scale;
		w->x_m /= scale;
		w->z_m /= scale;
		w->te_height_m /= scale;
	}
	place_wings(c);
	return c;
}

/*
 * A wing's trailing-edge height and its channel's inputs at a state: the
 * sine and cosine of trim + incidence by the addition formulas, from the
 * trim's (formed once a call, or the caller's) and the incidence's (once
 * a vehicle): no sincos a wing a call, within 2 ulp of it.  One place, so
 * that wing_forces and aero_vehicle_suction_possible_at_trim form the same bits.
 */
static void
wing_geometry(const struct av_wing *w, const struct aero_state *s, double st, double ct,
    double *height_te_m, struct wing_input *in, double *sin_geom, double *cos_geom)
{
	*height_te_m = -s->keel_depth_m + w->te_fwd_transom_m * st + w->te_height_m * ct;
	in->alpha_geom_rad = s->trim_rad + w->incidence_rad;
	in->h_over_c = *height_te_m / w->chord_m;
	*sin_geom = st * w->cos_inc + ct * w->sin_inc;
	*cos_geom = ct * w->cos_inc - st * w->sin_inc;
	/*
	 * At trim = -incidence (the wing's chord level with the water) the
	 * cosine rounds to 1 + 1 ulp, which the channel refuses as no cosine:
	 * a failed evaluation at a trim any solve can try.  Held to [-1, 1]
	 * (by compares: fmin and fmax are library calls at -O2, 1,100
	 * instructions a point).  A NaN passes on, for the channel to refuse.
	 */
	if (*sin_geom > 1.0)
		*sin_geom = 1.0;
	else if (*sin_geom < -1.0)
		*sin_geom = -1.0;
	if (*cos_geom > 1.0)
		*cos_geom = 1.0;
	else if (*cos_geom < -1.0)
		*cos_geom = -1.0;
}

/*
 * One wing: coefficients, then forces in free-stream axes and the moment.
 * st, ct: sin and cos of the trim, formed once for all wings; pd the
 * wing's profile drag at this speed, or NULL; pre its channel prepared
 * for a trim (read only where it is of this input), or NULL.
 */
static int
wing_forces(const struct av_wing *w, const struct aero_state *s, double st, double ct,
    double q, double nu, double eps_rad, const struct wing_profile *pd,
    const struct wing_channel_pre *pre, struct aero_wing_result *r)
{
	struct wing_input in;
	struct wing_coeffs c;
	double lw, dw, r_aft, r_up, ce, se, sg, cg;
	int rc;

	wing_geometry(w, s, st, ct, &r->height_te_m, &in, &sg, &cg);
	in.alpha_eff_rad = in.alpha_geom_rad - eps_rad;
	in.reynolds = s->speed_mps * w->chord_m / nu;
	rc = pre != NULL ? wing_coeffs_eval_pre(&w->aero, &in, pd, sg, cg, pre, &c) :
	    wing_coeffs_eval_trig(&w->aero, &in, pd, sg, cg, &c);
	if (rc == AERO_EINVAL)
		return rc;
	/* local lift and drag, tilted back by the downwash */
	lw = q * w->area_m2 * c.cl;
	dw = q * w->area_m2 * c.cd;
	/* no downwash (the main wing): cos 0 = 1 and sin(+-0) = +-0, the calls' exact values */
	if (eps_rad == 0.0) {
		ce = 1.0;
		se = eps_rad;
	} else {
		ce = cos(eps_rad);
		se = sin(eps_rad);
	}
	r->lift_n = lw * ce - dw * se;
	r->drag_n = dw * ce + lw * se;
	/* aerodynamic centre in earth axes (aft, up) relative to the CG */
	r_aft = w->x_m * ct + w->z_m * st;
	r_up = -w->x_m * st + w->z_m * ct;
	r->moment_nm = r_up * r->drag_n - r_aft * r->lift_n + q * w->area_m2 * w->chord_m * c.cm;
	r->alpha_rad = in.alpha_eff_rad;
	r->cl = c.cl;
	r->cd = c.cd;
	r->cdi = c.cdi;
	r->sigma = c.sigma;
	r->in_ground_effect = r->height_te_m < w->span_m;
	/*
	 * Its lift falls as it nears the water (the channel's suction
	 * outweighs its pressure), or it is in the water with a gap that
	 * narrows forward (so it fell on the way there).
	 */
	r->suction = c.h_over_c < GROUNDEFFECT_SUCTION_HBAR &&
	    (c.dcl_dh > 0 || (c.clamped && c.converging));
	r->dlift_dh_npm = q * w->area_m2 * c.dcl_dh / w->chord_m * ce;
	r->clamped = c.clamped;
	r->converging = c.converging;
	r->gap_min_m = c.hmin_over_c * w->chord_m;
	r->status = c.status;
	r->range = c.range;
	return rc;
}

/*
 * The forces, formed in *f itself (no local copied out: the copy and the
 * clear of a whole struct were 140 instructions a call): every field but
 * the wings past nwings is set, and on AERO_EINVAL *f may be part
 * written.  sc: the trim's sine and cosine from the caller, or NULL to
 * form them; ci: the prepared clear trim the state may be at, or -1.
 */
static int
forces_in(const struct aero_vehicle *v, const struct aero_speed *sp, const struct aero_state *s,
    const double *sc, int ci, struct aero_forces *f)
{
	struct wing_profile pd;
	double rho, nu, q, eps, st, ct;
	int i, k;

	if (v == NULL || s == NULL || f == NULL || !v->finished)
		return AERO_EINVAL;
	if (!(s->speed_mps >= 0.0) || !isfinite(s->speed_mps) || !isfinite(s->trim_rad) ||
	    fabs(s->trim_rad) >= M_PI / 4.0 || !isfinite(s->keel_depth_m) ||
	    !(s->rho_air_kgpm3 >= 0.0) || !isfinite(s->rho_air_kgpm3) ||
	    !(s->nu_air_m2ps >= 0.0) || !isfinite(s->nu_air_m2ps))
		return AERO_EINVAL;
	rho = s->rho_air_kgpm3 > 0.0 ? s->rho_air_kgpm3 : v->rho_air_kgpm3;
	nu = s->nu_air_m2ps > 0.0 ? s->nu_air_m2ps : v->nu_air_m2ps;
	f->lift_n = f->drag_n = f->moment_nm = 0.0;
	f->suction = 0;
	f->suction_dlift_ddepth_npm = 0.0;
	f->nwings = v->nwings;
	f->status = AERO_OK;
	f->converging_gap_m = INFINITY;
	f->mach = s->speed_mps * (1.0 / AERO_SOUND_MPS);
	if (f->mach > AERO_MACH_MAX)
		f->status = AERO_OUT_OF_RANGE;
	q = 0.5 * rho * s->speed_mps * s->speed_mps;
	f->hull_drag_n = q * v->hull.frontal_area_m2 * v->hull_cd;
	if (s->speed_mps == 0.0) {
		/* no flow: no forces; heights still reported */
		for (i = 0; i < v->nwings; i++) {
			const struct av_wing *w = &v->wing[i];
			double tau = s->trim_rad;

			memset(&f->wing[i], 0, sizeof(f->wing[i]));
			f->wing[i].height_te_m = -s->keel_depth_m + w->te_fwd_transom_m * sin(tau) +
			    w->te_height_m * cos(tau);
			f->wing[i].alpha_rad = tau + w->incidence_rad;
			f->wing[i].in_ground_effect = f->wing[i].height_te_m < w->span_m;
		}
		return AERO_OK;
	}
	if (sc != NULL) {
		st = sc[0];
		ct = sc[1];
	} else {
		st = sin(s->trim_rad);
		ct = cos(s->trim_rad);
	}
	/* the main wing first (v->order: formed once, by finish) */
	for (k = 0; k < v->nwings; k++) {
		const int wi = v->order[k];
		const struct av_wing *w = &v->wing[wi];
		struct aero_wing_result *r = &f->wing[wi];

		eps = 0.0;
		if (w->downwash_from >= 0) {
			const struct av_wing *m = &v->wing[w->downwash_from];
			const struct aero_wing_result *mr = &f->wing[w->downwash_from];

			eps = 2.0 * mr->sigma * mr->cl / (M_PI * m->oswald_e * m->aero.aspect_ratio);
		}
		if (sp != NULL) {
			/* used only at its own Reynolds number (wing_coeffs_eval_profile) */
			pd.reynolds = sp->reynolds[wi];
			pd.cd0 = sp->cd0[wi];
			pd.status = sp->cd0_status[wi];
		}
		if (wing_forces(w, s, st, ct, q, nu, eps, sp != NULL ? &pd : NULL,
		    ci >= 0 && ci < v->nclear ? &w->clear[ci] : NULL, r) == AERO_EINVAL)
			return AERO_EINVAL;
		f->lift_n += r->lift_n;
		f->drag_n += r->drag_n;
		f->moment_nm += r->moment_nm;
		if (r->converging && !r->clamped && r->gap_min_m < f->converging_gap_m)
			f->converging_gap_m = r->gap_min_m;
		if (r->suction) {
			/*
			 * Held at the gap floor (in the water) its lift no longer
			 * changes, but it fell on the way there as steeply as the
			 * suction made it: no slope bounds that, so -infinity.
			 */
			f->suction = 1;
			f->suction_dlift_ddepth_npm -= r->clamped ? INFINITY : r->dlift_dh_npm;
		}
		if (r->status == AERO_OUT_OF_RANGE)
			f->status = AERO_OUT_OF_RANGE;
	}
	f->drag_n += f->hull_drag_n;
	return f->status;
}

/* forces_in with aero.h's contract: *out untouched on AERO_EINVAL, the wings past nwings zero */
static int
forces(const struct aero_vehicle *v, const struct aero_speed *sp, const struct aero_state *s,
    const double *sc, struct aero_forces *out)
{
	struct aero_forces f;
	int rc;

	if (out == NULL)
		return AERO_EINVAL;
	memset(&f, 0, sizeof f);
	rc = forces_in(v, sp, s, sc, -1, &f);
	if (rc != AERO_EINVAL)
		*out = f;
	return rc;
}

int
aero_vehicle_forces(const struct aero_vehicle *v, const struct aero_state *s,
    struct aero_forces *out)
{
	return forces(v, NULL, s, NULL, out);
}

int
aero_vehicle_forces_at_speed(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, struct aero_forces *out)
{
	return forces(v, sp, s, NULL, out);
}

int
aero_vehicle_forces_at_trim(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, struct aero_forces *out)
{
	const double sc[2] = { sin_trim, cos_trim };

	return forces(v, sp, s, sc, out);
}

int
aero_vehicle_forces_at_trim_in(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, struct aero_forces *out)
{
	const double sc[2] = { sin_trim, cos_trim };

	return forces_in(v, sp, s, sc, -1, out);
}

int
aero_vehicle_forces_at_clear_trim_in(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, int i, struct aero_forces *out)
{
	const double sc[2] = { sin_trim, cos_trim };

	return forces_in(v, sp, s, sc, i, out);
}

int
aero_vehicle_clear_prepare(struct aero_vehicle *v, int n, const double *trim_rad,
    const double *sin_trim, const double *cos_trim)
{
	int i, k;

	if (v == NULL || !v->finished || n < 0 || n > AERO_CLEAR_TRIMS ||
	    (n > 0 && (trim_rad == NULL || sin_trim == NULL || cos_trim == NULL)))
		return -1;
	v->nclear = 0;
	for (i = 0; i < n; i++)
		for (k = 0; k < v->nwings; k++) {
			/* the heave solve's hull-clear state: keel depth 0, any speed */
			struct aero_state s = { .speed_mps = 1.0, .trim_rad = trim_rad[i],
				.keel_depth_m = 0.0 };
			struct wing_input in;
			double height_m, sg, cg;

			wing_geometry(&v->wing[k], &s, sin_trim[i], cos_trim[i], &height_m, &in, &sg,
			    &cg);
			/* a refused input stays not formed (ok 0): the call forms it and refuses it */
			wing_channel_prepare(&v->wing[k].aero, &in, sg, cg, &v->wing[k].clear[i]);
		}
	v->nclear = n;
	return 0;
}

struct wing_channel_pre *
aero_vehicle_clear_entry(struct aero_vehicle *v, int wing, int i)
{
	if (v == NULL || wing < 0 || wing >= v->nwings || i < 0 || i >= v->nclear)
		return NULL;
	return &v->wing[wing].clear[i];
}

int
aero_vehicle_suction_possible_at_trim(const struct aero_vehicle *v, const struct aero_state *s,
    double sin_trim, double cos_trim)
{
	struct wing_input in;
	double height_m, sg, cg;
	int i, any = 0, c;

	if (v == NULL || s == NULL || !v->finished)
		return -1;
	if (s->speed_mps == 0.0)
		return 0;	/* forces' no-flow case: no wing evaluated */
	for (i = 0; i < v->nwings && any == 0; i++) {
		/* the gap is set by alpha_geom: the downwash moves only alpha_eff */
		wing_geometry(&v->wing[i], s, sin_trim, cos_trim, &height_m, &in, &sg, &cg);
		c = wing_suction_possible_trig(&v->wing[i].aero, &in, sg, cg);
		any = c != 0 ? (c > 0 ? 1 : -1) : 0;
	}
	return any;
}

int
aero_vehicle_suction_slope_bound_at_trim(const struct aero_vehicle *v, const struct aero_state *s,
    double sin_trim, double cos_trim, double *dlift_dh_max_npm)
{
	struct wing_input in;
	double height_m, sg, cg, q, rho, b;
	int i, any = 0, c;

	*dlift_dh_max_npm = 0.0;
	if (v == NULL || s == NULL || !v->finished)
		return -1;
	if (s->speed_mps == 0.0)
		return 0;	/* forces' no-flow case: no wing evaluated */
	/* forces' dynamic pressure */
	rho = s->rho_air_kgpm3 > 0.0 ? s->rho_air_kgpm3 : v->rho_air_kgpm3;
	q = 0.5 * rho * s->speed_mps * s->speed_mps;
	for (i = 0; i < v->nwings; i++) {
		const struct av_wing *w = &v->wing[i];

		/* the gap is set by alpha_geom: the downwash moves only alpha_eff */
		wing_geometry(w, s, sin_trim, cos_trim, &height_m, &in, &sg, &cg);
		c = wing_suction_slope_bound_trig(&w->aero, &in, sg, cg, &b);
		if (c < 0)
			return -1;
		if (c > 0) {
			any = 1;
			/* wing_forces' dlift_dh_npm, |cos eps| <= 1 */
			*dlift_dh_max_npm += b == INFINITY ? INFINITY : q * w->area_m2 * b / w->chord_m;
		}
	}
	if (any && !(*dlift_dh_max_npm >= 0.0))
		*dlift_dh_max_npm = INFINITY;
	return any;
}

int
aero_vehicle_speed_prepare(const struct aero_vehicle *v, const struct aero_state *s,
    struct aero_speed *out)
{
	struct aero_speed a;
	double nu;
	int i;

	if (v == NULL || s == NULL || out == NULL || !v->finished || !(s->speed_mps > 0.0) ||
	    !isfinite(s->speed_mps) || !(s->nu_air_m2ps >= 0.0) || !isfinite(s->nu_air_m2ps))
		return AERO_EINVAL;
	memset(&a, 0, sizeof a);
	nu = s->nu_air_m2ps > 0.0 ? s->nu_air_m2ps : v->nu_air_m2ps;
	for (i = 0; i < v->nwings; i++) {
		const struct av_wing *w = &v->wing[i];
		struct wing_profile pd;

		/* the Reynolds number as wing_forces forms it */
		if (wing_profile_at(&w->aero, s->speed_mps * w->chord_m / nu, &pd) != AERO_OK)
			return AERO_EINVAL;
		a.reynolds[i] = pd.reynolds;
		a.cd0[i] = pd.cd0;
		a.cd0_status[i] = pd.status;
	}
	*out = a;
	return AERO_OK;
}

void
aero_forces_note(const struct aero_vehicle *v, const struct aero_forces *f, char *buf,
    size_t len)
{
	char piece[80], num[53];
	size_t n = 0;		/* buf's length: the pieces go on at it */
	int i, any = 0;

	if (buf == NULL || len == 0)
		return;
	buf[0] = '\0';
	if (v == NULL || f == NULL || f->status != AERO_OUT_OF_RANGE)
		return;
	if (f->mach > AERO_MACH_MAX) {
		/* the whole model, hull drag too: before the wings' own reasons */
		snprintf(piece, sizeof piece, "aero: Mach %.3f > %.1f (incompressible model)",
		    f->mach, AERO_MACH_MAX);
		util_str_put(buf, len, &n, piece);
		any = 1;
	}
	for (i = 0; i < f->nwings && i < v->nwings; i++) {
		const struct aero_wing_result *r = &f->wing[i];
		const char *sep = " ";

		if (r->status != AERO_OUT_OF_RANGE)
			continue;
		util_str_put(buf, len, &n, any ? "; " : "aero: ");
		util_str_put(buf, len, &n, v->wing[i].name);
		if (r->range & AERO_RANGE_GAP) {
			if (r->height_te_m < 0) {
				/*
				 * " in the water (TE %.2f m below)" without snprintf's
				 * cost; a number too long to fit the piece whole (over
				 * 79 - 27 = 52 characters) as before, cut with it
				 */
				if (util_fmt_fixed(num, sizeof num, -r->height_te_m, 2) <= 52) {
					util_str_put(buf, len, &n, " in the water (TE ");
					util_str_put(buf, len, &n, num);
					util_str_put(buf, len, &n, " m below)");
				} else {
					snprintf(piece, sizeof piece, " in the water (TE %.2f m below)",
					    -r->height_te_m);
					util_str_put(buf, len, &n, piece);
				}
			} else {
				util_str_put(buf, len, &n, " touching the water");
			}
			sep = ", ";
		}
		if (r->range & (AERO_RANGE_ALPHA | AERO_RANGE_POLAR)) {
			/* "%salpha %.1f deg%s", the same way (the words take 29) */
			if (util_fmt_fixed(num, sizeof num, r->alpha_rad * 180.0 / M_PI, 1) <= 50) {
				util_str_put(buf, len, &n, sep);
				util_str_put(buf, len, &n, "alpha ");
				util_str_put(buf, len, &n, num);
				util_str_put(buf, len, &n, " deg");
				if (r->range & AERO_RANGE_POLAR)
					util_str_put(buf, len, &n, " beyond its polar");
			} else {
				snprintf(piece, sizeof piece, "%salpha %.1f deg%s", sep,
				    r->alpha_rad * 180.0 / M_PI,
				    r->range & AERO_RANGE_POLAR ? " beyond its polar" : "");
				util_str_put(buf, len, &n, piece);
			}
			sep = ", ";
		}
		if (r->range & AERO_RANGE_RE) {
			util_str_put(buf, len, &n, sep);
			util_str_put(buf, len, &n, "Re beyond 1e4..1e9");
			sep = ", ";
		}
		if (r->range & AERO_RANGE_DIFFUSER) {
			util_str_put(buf, len, &n, sep);
			util_str_put(buf, len, &n, "gap narrowing forward below half its TE value");
		}
		any = 1;
	}
}
