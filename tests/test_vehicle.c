/*
 * test_vehicle.c - the vehicle loader (model/vehicle.c) against
 * towtank-vehicle(5) and README section predict, where T48's mutants of it
 * changed nothing the other tests saw: every optional key's default and
 * estimate, the units it converts, the Froude-scaled model it makes, each
 * number key's range taken at both ends and refused just past them; and
 * the vehicle's public queries (predict.c: vehicle_info_at, the speed at a
 * Fn_vol and back, predict_opts_default's documented values).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/hydro.h"
#include "model/predict.h"
#include "model/vehicle.h"

#define DEG (M_PI / 180.0)

/* The hull's required keys alone (towtank-vehicle(5): "required"). */
static const char required_ini[] =
    "[hull]\n"
    "length_m = 11\nbeam_m = 2.4\nmass_kg = 6600\nlcg_m = 3.7\nvcg_m = 0.8\n"
    "deadrise_deg = 18\nentrance_half_angle_deg = 20\ntransom_area_ratio = 0.7\n";

static void
assert_rel(double got, double want, double rel, const char *what)
{
	if (!(fabs(got - want) <= rel * fabs(want))) {
		print_error("%s: got %.17g, want %.17g +- %.3g\n", what, got, want, rel);
		fail();
	}
}

/* The vehicle TEXT makes, or NULL with its message in msg. */
static struct vehicle *
try_load(const char *text, char *msg, size_t len)
{
	struct util_err e;
	struct vehicle *v;

	util_err_clear(&e);
	v = vehicle_load_text(text, "v.ini", ".", NULL, 0, &e);
	if (v == NULL)
		util_err_str(&e, msg, len);
	else
		snprintf(msg, len, "(loaded)");
	return v;
}

static struct vehicle *
load(const char *text)
{
	char msg[800];
	struct vehicle *v = try_load(text, msg, sizeof(msg));

	if (v == NULL)
		print_error("%s\n", msg);
	assert_non_null(v);
	return v;
}

/*
 * The defaults of towtank-vehicle(5) for every key the file leaves out:
 * waterline length = length, draft vol / (0.40 L_WL B), frontal area
 * 0.4 B^2, trim, thrust angle and offset 0, sea water at 15 C, a model of
 * 1:15.28 in fresh water at 15 C, ITTC-57 without allowance (the model
 * smooth), g 9.81.  The water is compared with the same file giving the
 * documented kind and temperature (the same bits: one table lookup), the
 * rest with the numbers above, to rounding (1e-15).
 */
static void
test_defaults(void **state)
{
	char text[1024];
	struct vehicle *v = load(required_ini), *w;
	const struct vehicle_hull *h = &v->full.hull;
	double vol;

	(void)state;
	assert_true(v->g_mps2 == 9.81);
	assert_int_equal(v->line, FRICTION_ITTC57);
	assert_true(v->full.dcf == 0 && v->model.dcf == 0);
	assert_true(v->scale == 15.28);
	assert_true(h->lwl_m == 11);
	vol = 6600 / v->full.density_kgpm3;
	assert_rel(h->draft_m, vol / (0.40 * 11 * 2.4), 1e-15, "draft estimate");
	assert_rel(h->frontal_area_m2, 0.4 * 2.4 * 2.4, 1e-15, "frontal area estimate");
	assert_true(h->static_trim_rad == 0 && h->thrust_angle_rad == 0 &&
	    h->thrust_offset_m == 0);
	snprintf(text, sizeof(text), "%s[water]\nkind = sea\ntemperature_c = 15\n"
	    "[model]\nkind = fresh\ntemperature_c = 15\n", required_ini);
	w = load(text);
	assert_true(v->full.density_kgpm3 == w->full.density_kgpm3);
	assert_true(v->full.viscosity_m2ps == w->full.viscosity_m2ps);
	assert_true(v->model.density_kgpm3 == w->model.density_kgpm3);
	assert_true(v->model.viscosity_m2ps == w->model.viscosity_m2ps);
	/* and they are the two kinds: ITTC 7.5-02-01-03, fresh 15 C 999.1026 kg/m^3 */
	assert_rel(v->model.density_kgpm3, 999.1026, 1e-6, "fresh water at 15 C");
	assert_true(v->full.density_kgpm3 > 1020);
	vehicle_free(w);
	vehicle_free(v);
}

/*
 * Every hull value of a file in its units and at model scale, 1:10 in
 * water of 998.2 kg/m^3 against 1025 (geosim at equal Fn_vol,
 * hydrodynamics.md section 6): lengths / 10, areas / 100, angles the
 * same, the mass / 1000 times the ratio of the densities; degrees read
 * as pi / 180 rad.  To rounding (1e-15; the mass 1e-14, three roundings).
 */
static void
test_units_and_model_scale(void **state)
{
	static const char ini[] =
	    "[hull]\n"
	    "length_m = 11\nbeam_m = 2.4\nmass_kg = 6600\nlcg_m = 3.7\nvcg_m = 0.8\n"
	    "deadrise_deg = 18\ndraft_m = 0.772\nwaterline_length_m = 9.9\n"
	    "entrance_half_angle_deg = 20\ntransom_area_ratio = 0.7\n"
	    "wetted_area_m2 = 25\nfrontal_area_m2 = 3.6\nstatic_trim_deg = 2\n"
	    "[thrust]\nangle_deg = 3\noffset_m = 0.1\n"
	    "[water]\ndensity_kgpm3 = 1025\nviscosity_m2ps = 1.19e-6\n"
	    "[model]\nscale = 10\ndensity_kgpm3 = 998.2\nviscosity_m2ps = 1.0e-6\n";
	struct vehicle *v = load(ini);
	const struct vehicle_hull *f = &v->full.hull, *m = &v->model.hull;

	(void)state;
	assert_rel(f->deadrise_rad, 18 * M_PI / 180, 1e-15, "deadrise");
	assert_rel(f->static_trim_rad, 2 * M_PI / 180, 1e-15, "static trim");
	assert_rel(f->thrust_angle_rad, 3 * M_PI / 180, 1e-15, "thrust angle");
	assert_true(f->thrust_offset_m == 0.1);
	assert_true(f->draft_m == 0.772 && f->lwl_m == 9.9 && f->wetted_area_m2 == 25 &&
	    f->frontal_area_m2 == 3.6);
	assert_true(v->scale == 10);
	assert_rel(m->length_m, 1.1, 1e-15, "model length");
	assert_rel(m->beam_m, 0.24, 1e-15, "model beam");
	assert_rel(m->lcg_m, 0.37, 1e-15, "model LCG");
	assert_rel(m->vcg_m, 0.08, 1e-15, "model VCG");
	assert_rel(m->draft_m, 0.0772, 1e-15, "model draft");
	assert_rel(m->lwl_m, 0.99, 1e-15, "model waterline length");
	assert_rel(m->wetted_area_m2, 0.25, 1e-15, "model wetted area");
	assert_rel(m->frontal_area_m2, 0.036, 1e-15, "model frontal area");
	assert_rel(m->thrust_offset_m, 0.01, 1e-15, "model thrust offset");
	assert_rel(m->mass_kg, 6.6 * 998.2 / 1025, 1e-14, "model mass");
	assert_true(m->deadrise_rad == f->deadrise_rad && m->static_trim_rad == f->static_trim_rad &&
	    m->thrust_angle_rad == f->thrust_angle_rad);
	assert_true(m->entrance_half_angle_deg == 20 && m->transom_area_ratio == 0.7);
	assert_true(v->model.density_kgpm3 == 998.2 && v->model.viscosity_m2ps == 1.0e-6);
	vehicle_free(v);
}

/*
 * vehicle_info_at and the speed at a Fn_vol: what a library caller (tank
 * report's session) reads, at both scales, in water that is not 1025 and
 * a gravity that is not 9.81: weight m g, volume m / rho, Fn_vol V /
 * sqrt(g vol^(1/3)) (paper eq. 14), each way.  To rounding (1e-14).
 */
static void
test_info_and_froude(void **state)
{
	static const char ini[] =
	    "[hull]\n"
	    "length_m = 11\nbeam_m = 2.4\nmass_kg = 6600\nlcg_m = 3.7\nvcg_m = 0.8\n"
	    "deadrise_deg = 18\ndraft_m = 0.772\nwaterline_length_m = 9.9\n"
	    "entrance_half_angle_deg = 20\ntransom_area_ratio = 0.7\nwetted_area_m2 = 25\n"
	    "[water]\ndensity_kgpm3 = 1010\nviscosity_m2ps = 1.19e-6\n"
	    "[friction]\nline = schoenherr\nroughness_allowance = 0.0003\n"
	    "[model]\nscale = 10\ndensity_kgpm3 = 998.2\nviscosity_m2ps = 1.0e-6\n"
	    "[environment]\ng_mps2 = 9.80665\n";
	static const struct {
		enum predict_scale scale;
		double mass, rho, nu, len, lwl, beam, area, dcf;
	} sc[] = {
		{ PREDICT_FULL, 6600, 1010, 1.19e-6, 11, 9.9, 2.4, 25, 0.0003 },
		{ PREDICT_MODEL, 6.6 * 998.2 / 1010, 998.2, 1.0e-6, 1.1, 0.99, 0.24, 0.25, 0 },
	};
	const double g = 9.80665;
	struct vehicle *v = load(ini);
	struct vehicle_info in;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(sc) / sizeof(sc[0]); i++) {
		double unit = sqrt(g * cbrt(sc[i].mass / sc[i].rho));

		assert_int_equal(vehicle_info_at(v, sc[i].scale, &in), 0);
		assert_rel(in.mass_kg, sc[i].mass, 1e-14, "mass");
		assert_rel(in.weight_n, sc[i].mass * g, 1e-14, "weight");
		assert_rel(in.volume_m3, sc[i].mass / sc[i].rho, 1e-14, "volume");
		assert_rel(in.length_m, sc[i].len, 1e-15, "length");
		assert_rel(in.lwl_m, sc[i].lwl, 1e-15, "waterline length");
		assert_rel(in.beam_m, sc[i].beam, 1e-15, "beam");
		assert_rel(in.wetted_area_m2, sc[i].area, 1e-15, "wetted area");
		assert_rel(in.deadrise_rad, 18 * DEG, 1e-15, "deadrise");
		assert_true(in.density_kgpm3 == sc[i].rho && in.viscosity_m2ps == sc[i].nu);
		assert_true(in.dcf == sc[i].dcf);
		assert_int_equal(in.line, FRICTION_SCHOENHERR);
		assert_true(in.g_mps2 == g && in.scale == 10);
		assert_int_equal(in.nwings, 0);
		assert_rel(vehicle_speed_at_fn(v, sc[i].scale, 3.0), 3.0 * unit, 1e-14,
		    "speed at Fn_vol 3");
		assert_rel(vehicle_fn_at_speed(v, sc[i].scale, 5.0), 5.0 / unit, 1e-14,
		    "Fn_vol at 5 m/s");
	}
	assert_int_equal(vehicle_info_at(v, (enum predict_scale)7, &in), -1);
	assert_true(isnan(vehicle_speed_at_fn(v, (enum predict_scale)7, 1.0)));
	assert_true(isnan(vehicle_fn_at_speed(NULL, PREDICT_FULL, 1.0)));
	vehicle_free(v);
}

/*
 * predict_opts_default: the trim tolerance 1e-5 rad and 100 Brent steps
 * (README section predict: "trim 1e-5 rad", "The CLI uses 100"; tank
 * predict --help "default 100"), the water the vehicle's own (NaN).
 */
static void
test_opts_default(void **state)
{
	struct predict_opts o;

	(void)state;
	memset(&o, 0, sizeof(o));
	predict_opts_default(&o);
	assert_true(o.tol_trim_rad == 1e-5);
	assert_int_equal(o.max_iter, 100);
	assert_true(isnan(o.density_kgpm3) && isnan(o.viscosity_m2ps));
}

/*
 * A file of every hull, thrust, friction, model-scale and gravity key at a
 * plain value, the water at its defaults, with SECTION.KEY = VALUE put in
 * (in place of the key's plain value, or added to [water] / [model]).
 */
static void
range_text(char *buf, size_t len, const char *section, const char *key, const char *value)
{
	static const struct {
		const char *section, *keys;
	} base[] = {
		{ "hull", "length_m 11|beam_m 2.4|mass_kg 6600|lcg_m 3.7|vcg_m 0.8|deadrise_deg 18|"
		    "draft_m 0.772|waterline_length_m 9.9|entrance_half_angle_deg 20|"
		    "transom_area_ratio 0.7|wetted_area_m2 25|frontal_area_m2 3.6|"
		    "static_trim_deg 0|" },
		{ "thrust", "angle_deg 0|offset_m 0|" },
		{ "water", "" },
		{ "friction", "roughness_allowance 0|" },
		{ "model", "scale 15.28|" },
		{ "environment", "g_mps2 9.81|" },
	};
	size_t i, n = 0;

	buf[0] = '\0';
	for (i = 0; i < sizeof(base) / sizeof(base[0]); i++) {
		const char *k = base[i].keys, *bar;
		int put = strcmp(base[i].section, section) != 0;

		n += (size_t)snprintf(buf + n, len - n, "[%s]\n", base[i].section);
		for (; (bar = strchr(k, '|')) != NULL; k = bar + 1) {
			const char *sp = strchr(k, ' ');

			if (!put && (size_t)(sp - k) == strlen(key) && strncmp(k, key, strlen(key)) == 0) {
				n += (size_t)snprintf(buf + n, len - n, "%s = %s\n", key, value);
				put = 1;
			} else {
				n += (size_t)snprintf(buf + n, len - n, "%.*s = %.*s\n", (int)(sp - k), k,
				    (int)(bar - sp - 1), sp + 1);
			}
		}
		if (!put)
			n += (size_t)snprintf(buf + n, len - n, "%s = %s\n", key, value);
		assert_true(n < len);
	}
}

/*
 * Each number key's range of towtank-vehicle(5), inclusive: its ends are
 * not refused as outside it (a check after the parse may still refuse
 * the vehicle: LCG 0 is fine, a length of 1 mm is shorter than the beam),
 * and a value 1e-9 of the end past it (1e-12 past 0) is, naming the
 * file's line and the key.
 */
static void
test_ranges_inclusive(void **state)
{
	static const struct {
		const char *section, *key;
		double lo, hi;
	} r[] = {
		{ "hull", "length_m", 1e-3, 1e3 }, { "hull", "beam_m", 1e-3, 1e2 },
		{ "hull", "mass_kg", 1e-3, 1e8 }, { "hull", "lcg_m", 0, 1e3 },
		{ "hull", "vcg_m", 0, 1e2 }, { "hull", "deadrise_deg", 0, 40 },
		{ "hull", "entrance_half_angle_deg", 1, 60 }, { "hull", "transom_area_ratio", 0, 1 },
		{ "hull", "waterline_length_m", 1e-3, 1e3 }, { "hull", "draft_m", 1e-4, 1e2 },
		{ "hull", "wetted_area_m2", 1e-6, 1e5 }, { "hull", "frontal_area_m2", 1e-6, 1e4 },
		{ "hull", "static_trim_deg", -10, 10 }, { "thrust", "angle_deg", -30, 30 },
		{ "thrust", "offset_m", -1e2, 1e2 }, { "water", "density_kgpm3", 900, 1100 },
		{ "water", "viscosity_m2ps", 1e-7, 1e-5 }, { "water", "temperature_c", -5, 50 },
		{ "friction", "roughness_allowance", -0.002, 0.005 }, { "model", "scale", 1, 1000 },
		{ "model", "density_kgpm3", 900, 1100 }, { "model", "viscosity_m2ps", 1e-7, 1e-5 },
		{ "model", "temperature_c", -5, 50 }, { "environment", "g_mps2", 1, 30 },
	};
	char text[2048], value[40], msg[800], want[96];
	size_t i;
	int end;

	(void)state;
	for (i = 0; i < sizeof(r) / sizeof(r[0]); i++) {
		snprintf(want, sizeof(want), "%s.%s: ", r[i].section, r[i].key);
		for (end = 0; end < 4; end++) {
			double b = end & 1 ? r[i].hi : r[i].lo, past = b != 0 ? 1e-9 * fabs(b) : 1e-12;
			struct vehicle *v;
			int outside = end >= 2;

			if (outside)
				b += end & 1 ? past : -past;
			snprintf(value, sizeof(value), "%.17g", b);
			range_text(text, sizeof(text), r[i].section, r[i].key, value);
			v = try_load(text, msg, sizeof(msg));
			if ((strstr(msg, "is outside the accepted") != NULL) != outside ||
			    (outside && (strstr(msg, want) == NULL || strncmp(msg, "v.ini:", 6) != 0 ||
			    msg[6] < '1' || msg[6] > '9'))) {
				print_error("%s = %s: %s\n", want, value, msg);
				fail();
			}
			vehicle_free(v);
		}
	}
}

/*
 * The water of one scale from one of density and viscosity (README
 * section predict: "one of the two alone takes the other from the kind at
 * 15 C"; towtank-vehicle(5)), against the default's, which is that
 * kind's at 15 C; temperature_c beside either is refused at its line
 * ("temperature_c beside either is" an error), at both scales.
 */
static void
test_water_one_of_pair(void **state)
{
	static const struct {
		const char *section;
		int model;
	} sc[] = { { "water", 0 }, { "model", 1 } };
	char text[1024], msg[800];
	struct vehicle *d = load(required_ini), *v;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(sc) / sizeof(sc[0]); i++) {
		const struct vehicle_scale *ds = sc[i].model ? &d->model : &d->full;
		const struct vehicle_scale *vs;

		snprintf(text, sizeof(text), "%s[%s]\ndensity_kgpm3 = 1010\n", required_ini,
		    sc[i].section);
		v = load(text);
		vs = sc[i].model ? &v->model : &v->full;
		assert_true(vs->density_kgpm3 == 1010 && vs->viscosity_m2ps == ds->viscosity_m2ps);
		vehicle_free(v);
		snprintf(text, sizeof(text), "%s[%s]\nviscosity_m2ps = 1.5e-6\n", required_ini,
		    sc[i].section);
		v = load(text);
		vs = sc[i].model ? &v->model : &v->full;
		assert_true(vs->viscosity_m2ps == 1.5e-6 && vs->density_kgpm3 == ds->density_kgpm3);
		vehicle_free(v);
		/* line 11: the key after [SECTION] on line 10 */
		snprintf(text, sizeof(text), "%s[%s]\ntemperature_c = 20\nviscosity_m2ps = 1.5e-6\n",
		    required_ini, sc[i].section);
		assert_null(try_load(text, msg, sizeof(msg)));
		snprintf(text, sizeof(text), "v.ini:11: %s.temperature_c: give either temperature_c",
		    sc[i].section);
		if (strncmp(msg, text, strlen(text)) != 0) {
			print_error("%s\nwant %s\n", msg, text);
			fail();
		}
	}
	vehicle_free(d);
}

/*
 * The checks across keys at their ends (towtank-vehicle(5): lcg_m
 * "inside the length", the waterline no longer than the hull): LCG 11 m
 * of an 11 m hull is refused at the key's line 5 with the length in the
 * message, 10.999 m taken; a waterline of 11 x 1.0001 m taken (the
 * check's rounding margin), 11 x 1.0002 m refused at its line 10.
 */
static void
test_cross_key_ends(void **state)
{
	static const struct {
		const char *key, *value;
		int ok, line;
	} c[] = {
		{ "lcg_m", "11", 0, 5 },
		{ "lcg_m", "10.999", 1, 0 },
		{ "waterline_length_m", "11.0011", 1, 0 },
		{ "waterline_length_m", "11.0022", 0, 10 },
	};
	char text[sizeof(required_ini) + 64], *at;
	struct util_err e;
	struct vehicle *v;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(c) / sizeof(c[0]); i++) {
		char field[64];

		snprintf(text, sizeof(text), "%s", required_ini);
		if (strcmp(c[i].key, "lcg_m") == 0) {
			at = strstr(text, "lcg_m = 3.7\n");
			snprintf(text, sizeof(text), "%.*slcg_m = %s\n%s", (int)(at - text),
			    required_ini, c[i].value, required_ini + (at - text) + strlen("lcg_m = 3.7\n"));
		} else {
			snprintf(text + strlen(text), sizeof(text) - strlen(text), "%s = %s\n",
			    c[i].key, c[i].value);
		}
		util_err_clear(&e);
		v = vehicle_load_text(text, "x.ini", ".", NULL, 0, &e);
		if (c[i].ok) {
			if (v == NULL)
				fail_msg("%s = %s refused: %s", c[i].key, c[i].value, e.msg);
			vehicle_free(v);
			continue;
		}
		assert_null(v);
		snprintf(field, sizeof(field), "hull.%s", c[i].key);
		assert_string_equal(e.file, "x.ini");
		assert_int_equal(e.line, c[i].line);
		assert_string_equal(e.field, field);
		assert_non_null(strstr(e.msg, "11 m"));
	}
}

/*
 * At most AERO_MAX_WINGS (4) [wing] sections (towtank-vehicle(5)): the
 * fifth is refused by the loader's own count at its first key's line,
 * field "wing", before its name is kept anywhere (the loader's list of
 * names holds 4; one more had been written past it and then refused by
 * the aerodynamics module under "[wing e] span_m").
 */
static void
test_fifth_wing_refused(void **state)
{
	char text[sizeof(required_ini) + 128];
	struct util_err e;
	static const char names[] = "abcde";
	int i, n;

	(void)state;
	n = snprintf(text, sizeof(text), "%s", required_ini);
	for (i = 0; i < 5; i++)
		n += snprintf(text + n, sizeof(text) - (size_t)n, "[wing %c]\nspan_m = 1\n", names[i]);
	util_err_clear(&e);
	assert_null(vehicle_load_text(text, "w.ini", ".", NULL, 0, &e));
	assert_string_equal(e.file, "w.ini");
	assert_int_equal(e.line, 19);	/* [wing e]'s span_m: 9 lines of [hull], 4 x 2, then 2 */
	assert_string_equal(e.field, "wing");
	assert_string_equal(e.msg, "more than 4 [wing] sections");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_defaults),
		cmocka_unit_test(test_units_and_model_scale),
		cmocka_unit_test(test_info_and_froude),
		cmocka_unit_test(test_opts_default),
		cmocka_unit_test(test_ranges_inclusive),
		cmocka_unit_test(test_water_one_of_pair),
		cmocka_unit_test(test_cross_key_ends),
		cmocka_unit_test(test_fifth_wing_refused),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
