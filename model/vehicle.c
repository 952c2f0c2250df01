/*
 * vehicle.c - the vehicle file: an INI description of hull, thrust line,
 * water, friction line, wings and towing-tank model scale, read with inih
 * through util_ini_parse_string.  This is the one I/O boundary of model/:
 * everything after vehicle_load() is pure computation on the struct.
 *
 * Every key is checked where it is read (number, unit range) so an error
 * names the file, line and key; cross-key checks after the parse ask
 * util_ini_line for the key's line, as inih read it.  [wing NAME] and
 * [aero] keys go, as text, to the aerodynamics module (model/aero.h),
 * which owns their meaning.  Estimates for optional keys, and the Froude-scaled model, are
 * made here once so predictions never guess.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/vehicle.h"
#include "model/water.h"

#define DEG (M_PI / 180.0)

enum key_id {
	K_LENGTH, K_BEAM, K_MASS, K_LCG, K_VCG, K_DEADRISE, K_DRAFT, K_LWL, K_IE, K_TRANSOM,
	K_WETTED, K_FRONTAL, K_TRIM0,
	K_T_ANGLE, K_T_OFFSET,
	K_W_RHO, K_W_NU, K_W_TEMP, K_W_KIND,
	K_F_LINE, K_F_DCF,
	K_M_SCALE, K_M_RHO, K_M_NU, K_M_TEMP, K_M_KIND,
	K_G,
	K_COUNT
};

enum key_kind { KK_NUM, KK_TEXT };

struct key_def {
	const char *section, *key;
	enum key_kind kind;
	double lo, hi;			/* accepted range (inclusive) for numbers */
};

static const struct key_def keys[K_COUNT] = {
	[K_LENGTH] = { "hull", "length_m", KK_NUM, 1e-3, 1e3 },
	[K_BEAM] = { "hull", "beam_m", KK_NUM, 1e-3, 1e2 },
	[K_MASS] = { "hull", "mass_kg", KK_NUM, 1e-3, 1e8 },
	[K_LCG] = { "hull", "lcg_m", KK_NUM, 0, 1e3 },
	[K_VCG] = { "hull", "vcg_m", KK_NUM, 0, 1e2 },
	[K_DEADRISE] = { "hull", "deadrise_deg", KK_NUM, 0, 40 },
	[K_DRAFT] = { "hull", "draft_m", KK_NUM, 1e-4, 1e2 },
	[K_LWL] = { "hull", "waterline_length_m", KK_NUM, 1e-3, 1e3 },
	[K_IE] = { "hull", "entrance_half_angle_deg", KK_NUM, 1, 60 },
	[K_TRANSOM] = { "hull", "transom_area_ratio", KK_NUM, 0, 1 },
	[K_WETTED] = { "hull", "wetted_area_m2", KK_NUM, 1e-6, 1e5 },
	/* > 0: the hull has air drag whatever its area; [aero] hull_cd = 0 has none */
	[K_FRONTAL] = { "hull", "frontal_area_m2", KK_NUM, 1e-6, 1e4 },
	[K_TRIM0] = { "hull", "static_trim_deg", KK_NUM, -10, 10 },
	[K_T_ANGLE] = { "thrust", "angle_deg", KK_NUM, -30, 30 },
	[K_T_OFFSET] = { "thrust", "offset_m", KK_NUM, -1e2, 1e2 },
	[K_W_RHO] = { "water", "density_kgpm3", KK_NUM, 900, 1100 },
	[K_W_NU] = { "water", "viscosity_m2ps", KK_NUM, 1e-7, 1e-5 },
	[K_W_TEMP] = { "water", "temperature_c", KK_NUM, -5, 50 },
	[K_W_KIND] = { "water", "kind", KK_TEXT, 0, 0 },
	[K_F_LINE] = { "friction", "line", KK_TEXT, 0, 0 },
	[K_F_DCF] = { "friction", "roughness_allowance", KK_NUM, -0.002, 0.005 },
	[K_M_SCALE] = { "model", "scale", KK_NUM, 1, 1000 },
	[K_M_RHO] = { "model", "density_kgpm3", KK_NUM, 900, 1100 },
	[K_M_NU] = { "model", "viscosity_m2ps", KK_NUM, 1e-7, 1e-5 },
	[K_M_TEMP] = { "model", "temperature_c", KK_NUM, -5, 50 },
	[K_M_KIND] = { "model", "kind", KK_TEXT, 0, 0 },
	[K_G] = { "environment", "g_mps2", KK_NUM, 1, 30 },
};

struct load_ctx {
	const char *label;
	const char *text;
	double num[K_COUNT];
	char txt[K_COUNT][16];
	int seen[K_COUNT];
	const struct vehicle_override *ov;
	int nov;
	unsigned char *ov_used;
	struct aero_vehicle *aero;
	int nwings;
	char wings[AERO_MAX_WINGS][64];
};

/* Split "hull.mass_kg" / "wing.main.chord_m" into section and key. */
static int
override_split(const char *k, char *sec, size_t slen, const char **key)
{
	const char *d1 = strchr(k, '.'), *d2;

	if (d1 == NULL || d1 == k)
		return -1;
	if ((size_t)(d1 - k) == 4 && strncmp(k, "wing", 4) == 0) {
		d2 = strchr(d1 + 1, '.');
		if (d2 == NULL || d2 == d1 + 1 || d2[1] == '\0')
			return -1;
		if ((size_t)(d2 - k) + 1 > slen)
			return -1;
		snprintf(sec, slen, "wing %.*s", (int)(d2 - d1 - 1), d1 + 1);
		*key = d2 + 1;
		return 0;
	}
	if ((size_t)(d1 - k) + 1 > slen || d1[1] == '\0')
		return -1;
	snprintf(sec, slen, "%.*s", (int)(d1 - k), k);
	*key = d1 + 1;
	return 0;
}

/* 1 when [wing NAME] has been read. */
static int
wing_known(const struct load_ctx *c, const char *name)
{
	int i;

	for (i = 0; i < c->nwings; i++)
		if (strcmp(c->wings[i], name) == 0)
			return 1;
	return 0;
}

static int
count_wing(struct load_ctx *c, const char *name, struct util_err *err)
{
	if (wing_known(c, name))
		return 0;
	if (c->nwings >= AERO_MAX_WINGS)
		return util_err_set(err, NULL, 0, "wing", "more than %d [wing] sections",
		    AERO_MAX_WINGS);
	snprintf(c->wings[c->nwings++], sizeof(c->wings[0]), "%s", name);
	return 0;
}


static int
apply_key(struct load_ctx *c, const char *section, const char *key, const char *value,
    struct util_err *err)
{
	int i;
	char field[96];

	snprintf(field, sizeof(field), "%s.%s", section, key);
	/* inih strips "[wing ]" to "wing": an unknown section [wing] said nothing of the name */
	if (strcmp(section, "wing") == 0) {
		snprintf(field, sizeof(field), "[wing] %s", key);
		return util_err_set(err, NULL, 0, field, "[wing] needs a name: [wing NAME]");
	}
	if (section[0] == '\0')
		return util_err_set(err, NULL, 0, key, "outside any section (a [SECTION] "
		    "line must come first)");
	if (strncmp(section, "wing ", 5) == 0) {
		const char *name = section + 5;

		while (*name == ' ')
			name++;
		if (*name == '\0') {
			snprintf(field, sizeof(field), "[wing] %s", key);
			return util_err_set(err, NULL, 0, field, "[wing] needs a name: [wing NAME]");
		}
		/*
		 * "[wing  main]" is another section to the INI front end, which
		 * refuses a key given twice in one: read as wing main, its keys
		 * overrode the first [wing main]'s without a word.
		 */
		if (name != section + 5) {
			util_err_set(err, NULL, 0, NULL,
			    "one blank between wing and its name: [wing %s]", name);
			snprintf(err->field, sizeof(err->field), "[%s] %s", section, key);
			return -1;
		}
		if (count_wing(c, name, err) != 0)
			return -1;
		if (aero_vehicle_wing_key(c->aero, name, key, value, err) != 0) {
			/* name the section too, as the aerodynamics module's own errors do */
			snprintf(err->field, sizeof(err->field), "[%s] %s", section, key);
			return -1;
		}
		return 0;
	}
	if (strcmp(section, "aero") == 0) {
		if (aero_vehicle_aero_key(c->aero, key, value, err) != 0) {
			snprintf(err->field, sizeof(err->field), "[aero] %s", key);
			return -1;
		}
		return 0;
	}
	for (i = 0; i < K_COUNT; i++) {
		const struct key_def *d = &keys[i];
		double x;

		if (strcmp(d->section, section) != 0 || strcmp(d->key, key) != 0)
			continue;
		if (d->kind == KK_TEXT) {
			if (strlen(value) >= sizeof(c->txt[i]))
				return util_err_set(err, NULL, 0, field, "unknown value '%s'", value);
			snprintf(c->txt[i], sizeof(c->txt[i]), "%s", value);
		} else {
			if (util_parse_double(value, &x) != 0)
				return util_err_set(err, NULL, 0, field, "not a number: '%s'", value);
			if (x < d->lo || x > d->hi)
				return util_err_set(err, NULL, 0, field,
				    "%g is outside the accepted %g .. %g", x, d->lo, d->hi);
			c->num[i] = x;
		}
		c->seen[i] = 1;
		return 0;
	}
	for (i = 0; i < K_COUNT; i++)
		if (strcmp(keys[i].section, section) == 0)
			return util_err_set(err, NULL, 0, field, "unknown key");
	return util_err_set(err, NULL, 0, field, "unknown section [%s]", section);
}

static int
ini_handler(void *user, const char *section, const char *key, const char *value,
    struct util_err *err)
{
	struct load_ctx *c = user;
	int i, over = 0;

	for (i = 0; i < c->nov; i++) {
		char sec[96];
		const char *k;

		if (override_split(c->ov[i].key, sec, sizeof(sec), &k) == 0 &&
		    strcmp(sec, section) == 0 && strcmp(k, key) == 0) {
			c->ov_used[i] = 1;
			value = c->ov[i].value;
			over = 1;
		}
	}
	if (apply_key(c, section, key, value, err) != 0) {
		/* the line is the file's, the value is not: say where it came from */
		if (over) {
			char keep[sizeof(err->msg)];

			snprintf(keep, sizeof(keep), "%s", err->msg);
			snprintf(err->msg, sizeof(err->msg), "%.300s (override)", keep);
		}
		return -1;
	}
	return 0;
}

/* 1 when an override (tank predict --vary) set SECTION's KEY. */
static int
overridden(const struct load_ctx *c, const char *section, const char *key)
{
	int i;

	for (i = 0; i < c->nov; i++) {
		char sec[96];
		const char *k;

		if (override_split(c->ov[i].key, sec, sizeof(sec), &k) == 0 &&
		    strcmp(sec, section) == 0 && strcmp(k, key) == 0)
			return 1;
	}
	return 0;
}

static int key_err_ov(const struct load_ctx *c, struct util_err *err, enum key_id id,
    int from_override, const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/*
 * A check after the parse refused key id: the file's line of the key, and
 * "(override)" when the value came from --vary (the line then holds the
 * file's value, not the one refused), as the parse's own refusals say.
 */
static int
key_err_ov(const struct load_ctx *c, struct util_err *err, enum key_id id, int from_override,
    const char *fmt, ...)
{
	char field[96], msg[200];
	va_list ap;

	snprintf(field, sizeof(field), "%s.%s", keys[id].section, keys[id].key);
	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return util_err_set(err, c->label, c->text ? util_ini_line(c->text, keys[id].section,
	    keys[id].key) : 0, field, "%s%s", msg, from_override ? " (override)" : "");
}

#define key_ov(c, id) overridden((c), keys[id].section, keys[id].key)
#define key_err(c, err, id, ...) key_err_ov((c), (err), (id), key_ov((c), (id)), __VA_ARGS__)

/* The water of one scale from density/viscosity or temperature/kind. */
static int
water_of(const struct load_ctx *c, enum key_id rho, enum key_id nu, enum key_id temp,
    enum key_id kind, enum water_kind dflt, double *rho_out, double *nu_out,
    struct util_err *err)
{
	enum water_kind wk = dflt;
	struct water_props wp;
	double t = 15.0;

	if (c->seen[kind]) {
		if (strcmp(c->txt[kind], "fresh") == 0)
			wk = WATER_FRESH;
		else if (strcmp(c->txt[kind], "sea") == 0)
			wk = WATER_SEA;
		else
			return key_err(c, err, kind, "'%s' is neither fresh nor sea", c->txt[kind]);
	}
	if (c->seen[temp])
		t = c->num[temp];
	if (water_props_at(wk, t, &wp) != 0)
		return key_err_ov(c, err, temp, key_ov(c, temp) || key_ov(c, kind),
		    "%g C is outside the ITTC table (0 .. %g C)", t,
		    wk == WATER_FRESH ? 40.0 : 30.0);
	/*
	 * Both given, the kind names neither: it had been read and dropped
	 * (kind = sea beside fresh water's density said nothing).  One of
	 * the two alone takes the other from the kind at 15 C.
	 */
	if (c->seen[rho] && c->seen[nu] && c->seen[kind])
		return key_err_ov(c, err, kind, key_ov(c, kind) || key_ov(c, rho) || key_ov(c, nu),
		    "'%s' would be ignored: density_kgpm3 and viscosity_m2ps are both given "
		    "(give kind with temperature_c, or the pair)", c->txt[kind]);
	*rho_out = c->seen[rho] ? c->num[rho] : wp.density_kgpm3;
	*nu_out = c->seen[nu] ? c->num[nu] : wp.viscosity_m2ps;
	/* an override of any of the three may be what made the pair */
	if ((c->seen[rho] || c->seen[nu]) && c->seen[temp])
		return key_err_ov(c, err, temp, key_ov(c, temp) || key_ov(c, rho) || key_ov(c, nu),
		    "give either temperature_c (with kind) or density/viscosity");
	return 0;
}

/* The pre-planing blend's Fn_vol 2 planing equilibrium (see vehicle.h). */
static void
anchor_at(const struct vehicle *v, struct vehicle_scale *sc)
{
	struct predict_opts o;
	struct equilibrium_result r;
	double v2;

	predict_opts_default(&o);
	v2 = 2.0 * sqrt(v->g_mps2 * cbrt(sc->hull.mass_kg / sc->density_kgpm3));
	sc->anchor.status = equilibrium_planing(v, sc, v2, sc->density_kgpm3, sc->viscosity_m2ps,
	    o.tol_trim_rad, o.max_iter, &r);
	sc->anchor.speed_mps = v2;
	sc->anchor.tol_trim_rad = o.tol_trim_rad;
	sc->anchor.max_iter = o.max_iter;
	sc->anchor.heave_max_iter = sc->heave_max_iter;
	if (sc->anchor.status >= 0) {
		sc->anchor.trim_rad = r.att.trim_rad;
		sc->anchor.lambda = r.att.lambda;
		sc->anchor.keel_depth_m = r.att.keel_depth_m;
		sc->anchor.iterations = r.iterations;
		sc->anchor.airborne = r.airborne;
		sc->anchor.drag_n = r.bal.drag_n;
		sc->anchor.spray_n = r.spray_n;
		sc->anchor.friction_n = r.att.friction_n;
	}
	/* the blend inherits its status and note (predict.c); not converged says how far */
	snprintf(sc->anchor.note, sizeof(sc->anchor.note), "%s", sc->anchor.status >= 0 ||
	    sc->anchor.status == EQUILIBRIUM_NOT_CONVERGED ? r.note : "");
}

static int
vehicle_build(struct vehicle *v, struct load_ctx *c, const char *basedir, struct util_err *err)
{
	static const enum key_id req[] = { K_LENGTH, K_BEAM, K_MASS, K_LCG, K_VCG, K_DEADRISE,
	    K_IE, K_TRANSOM };
	struct vehicle_hull *h = &v->full.hull;
	struct aero_hull_geom geom;
	double vol, s;
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(req); i++)
		if (!c->seen[req[i]]) {
			char field[96];

			snprintf(field, sizeof(field), "%s.%s", keys[req[i]].section,
			    keys[req[i]].key);
			return util_err_set(err, c->label, 0, field, "missing (required)");
		}
	v->g_mps2 = c->seen[K_G] ? c->num[K_G] : 9.81;
	v->line = FRICTION_ITTC57;
	if (c->seen[K_F_LINE] && friction_line_parse(c->txt[K_F_LINE], &v->line) != 0)
		return key_err(c, err, K_F_LINE, "'%s' is neither ittc57 nor schoenherr",
		    c->txt[K_F_LINE]);
	v->full.dcf = c->seen[K_F_DCF] ? c->num[K_F_DCF] : 0.0;
	/*
	 * C_F + Delta C_F < 0 is a friction force pushing the hull forward:
	 * refuse an allowance below the least C_F of the line's fitted range
	 * (Re 1e10), where the key's -0.002 had let it through.
	 */
	{
		double cf_min = 0;

		/* (override) also when it was the line that --vary changed */
		if (friction_cf(v->line, 1e10, &cf_min) < 0 || v->full.dcf < -cf_min)
			return key_err_ov(c, err, K_F_DCF, key_ov(c, K_F_DCF) || key_ov(c, K_F_LINE),
			    "%g makes C_F + Delta C_F negative inside "
			    "the %s line's Re 1e5 .. 1e10 (its least C_F, at 1e10, is %.7f)",
			    v->full.dcf, friction_line_name(v->line), cf_min);
	}
	v->model.dcf = 0.0;	/* a tank model is hydraulically smooth */
	if (water_of(c, K_W_RHO, K_W_NU, K_W_TEMP, K_W_KIND, WATER_SEA, &v->full.density_kgpm3,
	    &v->full.viscosity_m2ps, err) != 0)
		return -1;
	if (water_of(c, K_M_RHO, K_M_NU, K_M_TEMP, K_M_KIND, WATER_FRESH,
	    &v->model.density_kgpm3, &v->model.viscosity_m2ps, err) != 0)
		return -1;
	v->scale = c->seen[K_M_SCALE] ? c->num[K_M_SCALE] : 15.28;

	h->length_m = c->num[K_LENGTH];
	h->beam_m = c->num[K_BEAM];
	h->mass_kg = c->num[K_MASS];
	h->lcg_m = c->num[K_LCG];
	h->vcg_m = c->num[K_VCG];
	h->deadrise_rad = c->num[K_DEADRISE] * DEG;
	h->entrance_half_angle_deg = c->num[K_IE];
	h->transom_area_ratio = c->num[K_TRANSOM];
	h->lwl_m = c->seen[K_LWL] ? c->num[K_LWL] : h->length_m;
	h->static_trim_rad = c->seen[K_TRIM0] ? c->num[K_TRIM0] * DEG : 0.0;
	h->thrust_angle_rad = c->seen[K_T_ANGLE] ? c->num[K_T_ANGLE] * DEG : 0.0;
	h->thrust_offset_m = c->seen[K_T_OFFSET] ? c->num[K_T_OFFSET] : 0.0;
	vol = h->mass_kg / v->full.density_kgpm3;
	/* Block coefficient 0.40 of a hard-chine planing hull when no draft is given. */
	h->draft_m = c->seen[K_DRAFT] ? c->num[K_DRAFT] : vol / (0.40 * h->lwl_m * h->beam_m);
	if (c->seen[K_WETTED])
		h->wetted_area_m2 = c->num[K_WETTED];
	else if (savbrown_wetted_area_estimate(vol, h->lwl_m, h->beam_m, h->draft_m,
	    &h->wetted_area_m2) != 0)
		return key_err_ov(c, err, K_DRAFT, key_ov(c, K_DRAFT) || key_ov(c, K_MASS) ||
		    key_ov(c, K_LWL) || key_ov(c, K_BEAM), "cannot estimate the wetted area");
	/* Above-water section: beam by a freeboard of 0.4 beam when not given. */
	h->frontal_area_m2 = c->seen[K_FRONTAL] ? c->num[K_FRONTAL] : 0.4 * h->beam_m * h->beam_m;

	/* (override) also when it was the length that --vary changed */
	if (h->lcg_m >= h->length_m)
		return key_err_ov(c, err, K_LCG, key_ov(c, K_LCG) || key_ov(c, K_LENGTH),
		    "LCG %g m is not inside the hull length %g m", h->lcg_m, h->length_m);
	if (h->lwl_m > h->length_m * 1.0001)
		return key_err_ov(c, err, K_LWL, key_ov(c, K_LWL) || key_ov(c, K_LENGTH),
		    "waterline length %g m exceeds the hull length %g m", h->lwl_m, h->length_m);
	if (h->beam_m >= h->length_m)
		return key_err_ov(c, err, K_BEAM, key_ov(c, K_BEAM) || key_ov(c, K_LENGTH),
		    "beam %g m is not less than the length %g m", h->beam_m, h->length_m);

	/* The Froude-scaled model in its own water. */
	s = v->scale;
	v->model.hull = *h;
	v->model.hull.length_m /= s;
	v->model.hull.beam_m /= s;
	v->model.hull.lcg_m /= s;
	v->model.hull.vcg_m /= s;
	v->model.hull.draft_m /= s;
	v->model.hull.lwl_m /= s;
	v->model.hull.wetted_area_m2 /= s * s;
	v->model.hull.frontal_area_m2 /= s * s;
	v->model.hull.thrust_offset_m /= s;
	v->model.hull.mass_kg = h->mass_kg / (s * s * s) * v->model.density_kgpm3 /
	    v->full.density_kgpm3;

	geom.lcg_m = h->lcg_m;
	geom.vcg_m = h->vcg_m;
	geom.frontal_area_m2 = h->frontal_area_m2;
	geom.length_m = h->length_m;
	geom.beam_m = h->beam_m;
	if (aero_vehicle_finish(c->aero, &geom, basedir, err) != 0) {
		char keep[sizeof(err->msg)], field[sizeof(err->field)], sec[96];
		const char *close;
		int line = 0, from_override = 0;

		snprintf(keep, sizeof(keep), "%s", err->msg);
		snprintf(field, sizeof(field), "%s", err->field);
		/* "[wing NAME] key": find the key's line (0 when it is missing) */
		if (field[0] == '[' && (close = strstr(field, "] ")) != NULL) {
			snprintf(sec, sizeof(sec), "%.*s", (int)(close - field - 1), field + 1);
			line = util_ini_line(c->text, sec, close + 2);
			from_override = overridden(c, sec, close + 2);
		}
		util_err_set(err, c->label, line, field[0] ? field : NULL, "%.300s%s", keep,
		    from_override ? " (override)" : "");
		return -1;
	}
	v->full.aero = c->aero;
	c->aero = NULL;
	v->model.aero = aero_vehicle_scaled(v->full.aero, s);
	if (v->model.aero == NULL)
		return util_err_set(err, c->label, 0, NULL, "out of memory scaling the wings");
	v->nwings = c->nwings;
	equilibrium_grid_prepare(v);
	anchor_at(v, &v->full);
	anchor_at(v, &v->model);
	return 0;
}

struct vehicle *
vehicle_load_text(const char *text, const char *label, const char *basedir,
    const struct vehicle_override *ov, int nov, struct util_err *err)
{
	struct load_ctx c;
	struct vehicle *v = NULL;
	int i, j;

	memset(&c, 0, sizeof(c));
	c.label = label ? label : "(vehicle)";
	c.text = text;
	c.ov = ov;
	c.nov = nov > 0 ? nov : 0;
	c.ov_used = calloc((size_t)c.nov + 1, 1);
	c.aero = aero_vehicle_new();
	if (c.aero == NULL) {
		util_err_set(err, c.label, 0, NULL, "out of memory");
		goto fail;
	}
	v = calloc(1, sizeof(*v));
	if (c.ov_used == NULL || v == NULL) {
		util_err_set(err, c.label, 0, NULL, "out of memory");
		goto fail;
	}
	snprintf(v->path, sizeof(v->path), "%s", c.label);
	/* an override replaces the file's value, so a second one would go unused */
	for (i = 0; i < c.nov; i++)
		for (j = 0; j < i; j++)
			if (strcmp(ov[i].key, ov[j].key) == 0) {
				util_err_set(err, c.label, 0, ov[i].key, "given twice (override)");
				goto fail;
			}
	if (util_ini_parse_string(text, c.label, ini_handler, &c, err) != 0)
		goto fail;
	for (i = 0; i < c.nov; i++) {
		char sec[96];
		const char *k;

		if (c.ov_used[i])
			continue;
		if (override_split(ov[i].key, sec, sizeof(sec), &k) != 0) {
			util_err_set(err, c.label, 0, ov[i].key,
			    "not SECTION.KEY (or wing.NAME.KEY)");
			goto fail;
		}
		/*
		 * One key cannot make a whole wing: it had started a new one
		 * and been refused as "[wing NAME] span_m: missing (required)".
		 */
		if (strncmp(sec, "wing ", 5) == 0 && !wing_known(&c, sec + 5)) {
			util_err_set(err, c.label, 0, ov[i].key, "no [%s] in the file", sec);
			goto fail;
		}
		if (apply_key(&c, sec, k, ov[i].value, err) != 0) {
			char keep[sizeof(err->msg)];

			snprintf(keep, sizeof(keep), "%s", err->msg);
			util_err_set(err, c.label, 0, ov[i].key, "%s (override)", keep);
			goto fail;
		}
	}
	if (vehicle_build(v, &c, basedir ? basedir : ".", err) != 0)
		goto fail;
	free(c.ov_used);
	return v;
fail:
	free(c.ov_used);
	aero_vehicle_free(c.aero);
	vehicle_free(v);
	return NULL;
}

struct vehicle *
vehicle_load_file(const char *path, const struct vehicle_override *ov, int nov, char **text_out,
    struct util_err *err)
{
	struct vehicle *v;
	char *text, dir[PATH_MAX];
	const char *slash;

	if (text_out != NULL)
		*text_out = NULL;
	if (path == NULL) {
		util_err_set(err, NULL, 0, NULL, "no vehicle file given");
		return NULL;
	}
	if ((text = util_read_file(path, NULL, err)) == NULL)
		return NULL;
	slash = strrchr(path, '/');
	if (slash == NULL)
		snprintf(dir, sizeof(dir), ".");
	else
		snprintf(dir, sizeof(dir), "%.*s", (int)(slash - path), path);
	v = vehicle_load_text(text, path, dir[0] ? dir : "/", ov, nov, err);
	if (v != NULL && text_out != NULL) {
		*text_out = text;
		text = NULL;
	}
	free(text);
	return v;
}

struct vehicle *
vehicle_load_with(const char *path, const struct vehicle_override *ov, int nov,
    struct util_err *err)
{
	return vehicle_load_file(path, ov, nov, NULL, err);
}

struct vehicle *
vehicle_load(const char *path, struct util_err *err)
{
	return vehicle_load_with(path, NULL, 0, err);
}

void
vehicle_free(struct vehicle *v)
{
	if (v == NULL)
		return;
	aero_vehicle_free(v->full.aero);
	aero_vehicle_free(v->model.aero);
	free(v);
}
