/*
 * test_aero_section.c - wing sections: Selig and Lednicer text, the chord
 * normalisation, NACA 4-digit generation, thin-airfoil properties against
 * the literature and an independent quadrature, profile drag, and every
 * kind of bad section text (clear error naming line and field, output
 * untouched).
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

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/section.h"

#define DEG (M_PI / 180.0)

/* cmocka 1.1's assert_float_equal works in float: compare doubles here. */
#define assert_double_equal(a, b, tol) do { \
	double a_ = (a), b_ = (b), t_ = (tol); \
	if (!(fabs(a_ - b_) <= t_)) \
		fail_msg("%s = %.12g, expected %.12g (tolerance %.3g)", #a, a_, b_, t_); \
} while (0)

static char *
airfoil_text(const char *name)
{
	const char *shared = getenv("SHARED");
	char path[512], buf[700];
	struct util_err err;
	char *text;

	snprintf(path, sizeof path, "%s/references/airfoils/%s",
	    shared != NULL && shared[0] != '\0' ? shared : "../shared", name);
	if ((text = util_read_file(path, NULL, &err)) == NULL)
		fail_msg("%s", util_err_str(&err, buf, sizeof buf));
	return text;
}

/* Clark Y (UIUC, Selig format): 61 points per surface, 11.7 % thick. */
static void
test_selig_clark_y(void **state)
{
	static struct section s;
	struct util_err err;
	char *text = airfoil_text("clarky.dat");

	assert_int_equal(section_parse_text(text, "clarky.dat", &s, &err), 0);
	free(text);
	assert_string_equal(s.name, "CLARK Y AIRFOIL");
	assert_int_equal(s.n_up, 61);
	assert_int_equal(s.n_lo, 61);
	/* leading edge (0,0), trailing-edge midpoint (1,0) */
	assert_double_equal(s.xu[0], 0.0, 1e-15);
	assert_double_equal(s.xl[0], 0.0, 1e-15);
	assert_double_equal(s.xu[s.n_up - 1], 1.0, 1e-12);
	assert_double_equal(0.5 * (s.yu[s.n_up - 1] + s.yl[s.n_lo - 1]), 0.0, 1e-12);
	/* the file's thickest station: 0.0902 + 0.0302 near x 0.28..0.30 */
	assert_double_equal(s.t_max, 0.117, 2e-3);
	/* the flat lower surface of a Clark Y lies below the chord line */
	assert_true(section_lower_at(&s, 0.5) < 0.0);
}

/*
 * Glenn Martin 3's chord line is tilted in its file (leading edge at y =
 * 0.0245, trailing edge at 0.0191): after normalisation both ends are on
 * y = 0, and the rotation keeps the chord length at 1.
 */
static void
test_normalisation_glenn_martin_3(void **state)
{
	static struct section s;
	struct util_err err;
	char *text = airfoil_text("glennmartin3.dat");
	double tilt = atan2(0.0191 - 0.0245, 1.0);

	assert_int_equal(section_parse_text(text, "glennmartin3.dat", &s, &err), 0);
	free(text);
	assert_int_equal(s.n_up, 17);
	assert_int_equal(s.n_lo, 17);
	assert_double_equal(s.yl[0], 0.0, 1e-15);
	assert_double_equal(s.yl[s.n_lo - 1], 0.0, 1e-12);
	/* lower point (0.4, 0.0) of the file: 0.0245 below the leading edge,
	 * rotated by the tilt and scaled by 1/chord */
	{
		double c = hypot(1.0, 0.0191 - 0.0245);
		double dx = 0.4, dy = -0.0245;
		double xn = (dx * cos(tilt) + dy * sin(tilt)) / c;
		double yn = (dy * cos(tilt) - dx * sin(tilt)) / c;

		assert_double_equal(section_lower_at(&s, xn), yn, 1e-12);
	}
}

/* The same section as Lednicer text (counts line, both surfaces from the
 * leading edge) parses to the same surfaces as its Selig text. */
static void
test_lednicer_equals_selig(void **state)
{
	static struct section a, b;
	struct util_err err;
	char *text = airfoil_text("naca4412.dat");
	char *led, *line, *save = NULL, *p;
	double x[200], y[200];
	int n = 0, i, ile = 0;
	size_t cap = 16384, len = 0;

	assert_int_equal(section_parse_text(text, "naca4412.dat", &a, &err), 0);
	/* rebuild as Lednicer */
	for (p = text, line = strtok_r(p, "\n", &save); line != NULL; line = strtok_r(NULL, "\n", &save)) {
		if (sscanf(line, "%lf %lf", &x[n], &y[n]) == 2)
			n++;
	}
	free(text);
	for (i = 1; i < n; i++)
		if (x[i] < x[ile])
			ile = i;
	led = malloc(cap);
	assert_non_null(led);
	len += (size_t)snprintf(led + len, cap - len, "NACA 4412 (Lednicer)\n%d. %d.\n\n", ile + 1, n - ile);
	for (i = ile; i >= 0; i--)
		len += (size_t)snprintf(led + len, cap - len, "%.7f %.7f\n", x[i], y[i]);
	len += (size_t)snprintf(led + len, cap - len, "\n");
	for (i = ile; i < n; i++)
		len += (size_t)snprintf(led + len, cap - len, "%.7f %.7f\n", x[i], y[i]);
	assert_int_equal(section_parse_text(led, "naca4412-led.dat", &b, &err), 0);
	free(led);
	assert_int_equal(a.n_lo, b.n_lo);
	assert_int_equal(a.n_up, b.n_up);
	for (i = 0; i < a.n_lo; i++) {
		assert_double_equal(a.xl[i], b.xl[i], 1e-12);
		assert_double_equal(a.yl[i], b.yl[i], 1e-12);
	}
}

/* NACA 0012: symmetric, 12 % thick, no camber: alpha_L0 = Cm = 0. */
static void
test_naca_symmetric(void **state)
{
	static struct section s;
	struct section_props p;
	struct util_err err;
	int i;

	assert_int_equal(section_builtin("NACA0012", &s, &err), 0);
	assert_string_equal(s.name, "NACA 0012");
	assert_int_equal(s.n_up, SECTION_NACA_PTS);
	for (i = 0; i < s.n_up; i++) {
		assert_double_equal(s.yu[i], -s.yl[i], 1e-15);
		assert_double_equal(s.xu[i], s.xl[i], 1e-15);
	}
	/* Abbott & von Doenhoff: 0.06 half-thickness at 30 % chord (the
	 * thickness law's maximum, 5 t * 0.2 = 0.06002) */
	assert_double_equal(section_upper_at(&s, 0.3), 0.06002, 2e-4);
	assert_int_equal(section_thin_airfoil(&s, &p), 0);
	assert_double_equal(p.alpha_l0_rad, 0.0, 1e-15);
	assert_double_equal(p.cm_ac, 0.0, 1e-15);
	assert_double_equal(p.thickness, 0.12, 1e-3);
	assert_double_equal(p.a0_per_rad, 2 * M_PI, 1e-15);
}

/*
 * Thin-airfoil theory on the NACA 2412 mean line: alpha_L0 = -2.077 deg
 * and c_m,c/4 = -0.053 (Anderson, Fundamentals of Aerodynamics, examples
 * 4.6-4.7 of sec. 4.8).  Tolerances: 0.005 deg and 5e-4, the rounding of
 * the printed values.
 */
static void
test_thin_airfoil_naca2412(void **state)
{
	static struct section s;
	struct section_props p;
	struct util_err err;

	assert_int_equal(section_naca4("2412", SECTION_NACA_PTS, &s, &err), 0);
	assert_int_equal(section_thin_airfoil(&s, &p), 0);
	assert_double_equal(p.alpha_l0_rad / DEG, -2.077, 0.005);
	assert_double_equal(p.cm_ac, -0.053, 5e-4);
	assert_double_equal(p.camber, 0.02, 1e-6);
}

/* The NACA mean-line slope, for the independent quadrature below. */
struct camber {
	double m, p;
	int n;		/* 0: alpha_L0 weight, 1, 2: A_n */
};

static double
glauert_integrand(double th, void *arg)
{
	const struct camber *c = arg;
	double x = 0.5 * (1.0 - cos(th));
	double slope = x < c->p ? 2 * c->m / (c->p * c->p) * (c->p - x) :
	    2 * c->m / ((1 - c->p) * (1 - c->p)) * (c->p - x);

	return c->n == 0 ? slope * (cos(th) - 1.0) : slope * cos(c->n * th);
}

/*
 * Independent check: the Glauert integrals of the analytic NACA 4412 mean
 * line by GSL adaptive quadrature (break point at the camber maximum,
 * where the slope's derivative jumps) against section_thin_airfoil's sum
 * over the 161-station polyline.  Tolerance 2e-3 deg and 2e-4 on C_m:
 * the polyline's own error, a few 1e-4 deg.
 */
static void
test_thin_airfoil_vs_quadrature(void **state)
{
	static struct section s;
	struct section_props p;
	struct util_err err;
	struct camber c = { 0.04, 0.4, 0 };
	gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
	gsl_function f = { glauert_integrand, &c };
	double pts[3] = { 0.0, acos(1.0 - 2.0 * 0.4), M_PI }, i0, i1, i2, e;

	assert_non_null(w);
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-12, 1e-12, 200, w, &i0, &e), 0);
	c.n = 1;
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-12, 1e-12, 200, w, &i1, &e), 0);
	c.n = 2;
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-12, 1e-12, 200, w, &i2, &e), 0);
	gsl_integration_workspace_free(w);

	assert_int_equal(section_naca4("naca4412", SECTION_NACA_PTS, &s, &err), 0);
	assert_int_equal(section_thin_airfoil(&s, &p), 0);
	assert_double_equal(p.alpha_l0_rad / DEG, (-i0 / M_PI) / DEG, 2e-3);
	assert_double_equal(p.cm_ac, M_PI / 4.0 * (2.0 / M_PI) * (i2 - i1), 2e-4);
	/* and the literature value for NACA 4412, -4.15 deg (Abbott & von
	 * Doenhoff, thin-airfoil value), to its printed 0.01 */
	assert_double_equal(p.alpha_l0_rad / DEG, -4.15, 0.01);
}

/*
 * Profile drag, by hand (section.h's law): Re 1e6, t 0.12:
 * C_f = 0.455/6^2.58 - 1700/1e6 = 0.0044708 - 0.0017 = 0.0027708 (above
 * Blasius 0.001328); FF = 1 + 0.24 + 60 * 0.12^4 = 1.2524416;
 * C_d0 = 2 C_f FF = 0.0069405.  Re 1e5 flat plate: laminar,
 * 2 * 1.328/sqrt(1e5) = 0.0083990.  Tolerance 1e-7 (hand arithmetic).
 */
static void
test_profile_drag(void **state)
{
	double cd = -1.0;

	assert_int_equal(section_profile_drag(0.12, 1e6, &cd), AERO_OK);
	assert_double_equal(cd, 0.0069405, 1e-7);
	assert_int_equal(section_profile_drag(0.0, 1e5, &cd), AERO_OK);
	assert_double_equal(cd, 0.0083990, 1e-7);
	/* continuous across transition: no jump near Re 5e5..7e5 */
	{
		double a, b, re;

		for (re = 4e5; re < 9e5; re *= 1.01) {
			section_profile_drag(0.1, re, &a);
			section_profile_drag(0.1, re * 1.001, &b);
			assert_true(fabs(a - b) < 2e-5);
		}
	}
	/* outside the law's range: flagged, still finite */
	assert_int_equal(section_profile_drag(0.12, 1e3, &cd), AERO_OUT_OF_RANGE);
	assert_true(isfinite(cd) && cd > 0.0);
	cd = 42.0;
	assert_int_equal(section_profile_drag(0.12, 0.0, &cd), AERO_EINVAL);
	assert_int_equal(section_profile_drag(0.12, NAN, &cd), AERO_EINVAL);
	assert_int_equal(section_profile_drag(0.9, 1e6, &cd), AERO_EINVAL);
	assert_true(cd == 42.0);
}

/* Bad section text: -1, the line and field named, *out untouched. */
static void
test_bad_section_text(void **state)
{
	static const struct {
		const char *text;
		int line;
		const char *field;
		const char *msg_part;
	} bad[] = {
		{ "", 0, "", "no coordinates" },
		{ "JUST A NAME\n", 0, "", "no coordinates" },
		/* no point at all reaches the point count's line (model/section.c) */
		{ " \n\t\n\n", 0, "", "no coordinates" },
		{ "X\n61 61\n", 0, "", "no coordinates" },
		{ "X\n0.5 0.05\n", 2, "", "only 1 point:" },
		{ "X\n1 0\n0.5 zz\n0 0\n0.5 -0.01\n1 0\n", 3, "y", "not a finite number" },
		{ "X\n1 0\n0.5 0.05 7\n0 0\n0.5 -0.01\n1 0\n", 3, "", "two numbers" },
		{ "X\n1 0\nnan 0.05\n0 0\n0.5 -0.01\n1 0\n", 3, "x", "not a finite number" },
		{ "X\n1 0\n0.5 0.05\n0 0\n0.5 -0.01\n", 5, "", "at least 3 per surface" },
		/* upper and lower swapped: the lower surface is above */
		{ "X\n1 0\n0.5 -0.05\n0.2 -0.04\n0 0\n0.2 0.04\n0.5 0.05\n1 0\n", 6, "y", "above" },
		/* x doubles back on the lower surface */
		{ "X\n1 0\n0.5 0.05\n0.2 0.04\n0 0\n0.3 -0.04\n0.2 -0.03\n1 0\n", 7, "lower",
		  "single-valued" },
		{ "X\n100 0\n50 5\n0 0\n50 -5\n100 0\n", 2, "x", "chord-normalised" },
		{ "X\n3. 3.\n0 0\n0.5 0.05\n1 0\n0 0\n0.5 -0.05\n", 2, "counts", "Lednicer counts" },
		{ "X\n0 0\n0 0\n0 0\n0 0\n0 0\n", 0, "", "degenerate chord" },
	};
	static struct section s, ref;
	struct util_err err;
	char buf[700];
	size_t i;

	memset(&s, 0x5a, sizeof s);
	memcpy(&ref, &s, sizeof s);
	for (i = 0; i < UTIL_ARRAY_LEN(bad); i++) {
		util_err_clear(&err);
		if (section_parse_text(bad[i].text, "bad.dat", &s, &err) != -1)
			fail_msg("case %zu accepted", i);
		util_err_str(&err, buf, sizeof buf);
		if (err.line != bad[i].line || strcmp(err.field, bad[i].field) != 0 ||
		    strstr(err.msg, bad[i].msg_part) == NULL || strcmp(err.file, "bad.dat") != 0)
			fail_msg("case %zu: got '%s' (line %d field '%s')", i, buf, err.line, err.field);
		assert_memory_equal(&s, &ref, sizeof s);
	}
	assert_int_equal(section_parse_text(NULL, "x", &s, &err), -1);
}

/*
 * A count of 1 takes its noun in the singular, as util_plural_s has every
 * message that prints one (64d3267 left the model's out): they said
 * "only 1 points" and "1 rows".
 */
static void
test_bad_text_one_counted(void **state)
{
	static struct section s;
	static struct section_polar p;
	struct util_err err;
	char buf[700];

	(void)state;
	util_err_clear(&err);
	assert_int_equal(section_parse_text("X\n1 0\n", "b.dat", &s, &err), -1);
	assert_string_equal(util_err_str(&err, buf, sizeof buf),
	    "b.dat:2: only 1 point: a section needs at least 3 per surface");
	util_err_clear(&err);
	assert_int_equal(section_parse_text("X\n1 0\n0 0\n", "b.dat", &s, &err), -1);
	assert_string_equal(util_err_str(&err, buf, sizeof buf),
	    "b.dat:3: only 2 points: a section needs at least 3 per surface");
	util_err_clear(&err);
	assert_int_equal(section_polar_parse_text("0 0.4 0.01\n", "p.txt", &p, &err), -1);
	assert_string_equal(util_err_str(&err, buf, sizeof buf),
	    "p.txt: 1 row: a polar needs at least 3");
	util_err_clear(&err);
	assert_int_equal(section_polar_parse_text("0 0.4 0.01\n1 0.5 0.02\n", "p.txt", &p, &err),
	    -1);
	assert_string_equal(util_err_str(&err, buf, sizeof buf),
	    "p.txt: 2 rows: a polar needs at least 3");
}

static void
test_naca_codes(void **state)
{
	static struct section s;
	struct util_err err;

	assert_int_equal(section_builtin("naca4412", &s, &err), 0);
	assert_int_equal(section_builtin("flat", &s, &err), 0);
	assert_string_equal(s.name, "flat plate");
	assert_int_equal(section_builtin("clarky.dat", &s, &err), 1);	/* a file name */
	assert_int_equal(section_builtin("naca44", &s, &err), -1);
	assert_string_equal(err.field, "airfoil");
	assert_int_equal(section_builtin("naca0000", &s, &err), -1);
	assert_int_equal(section_builtin("naca4012", &s, &err), -1);
	assert_int_equal(section_naca4("4412", 2, &s, &err), -1);
	assert_int_equal(section_naca4("4412", SECTION_MAX_PTS + 1, &s, &err), -1);
}

/*
 * A polar the user supplies: a synthetic one whose numbers are exact
 * lines, so the fit must return them (to rounding): cl = 0.1 (alpha + 4)
 * per deg inside -6..8 deg (a0 = 0.1 * 180/pi = 5.72958 /rad, alpha_L0
 * -4 deg), stalled rows outside that the fit must ignore, cm -0.09.
 */
static void
test_polar(void **state)
{
	static const char *good =
	    "# alpha_deg cl cd cm, synthetic\n"
	    "alpha_deg, cl, cd, cm\n"
	    "-10 -0.45 0.020 -0.080\n"
	    "-6 -0.2 0.010 -0.090\n"
	    "-2, 0.2, 0.0065, -0.090\n"
	    "2\t0.6\t0.0070\t-0.090\n"
	    "6 1.0 0.0100 -0.090   # comment\n"
	    "8 1.2 0.0120 -0.090\n"
	    "14 1.3 0.0400 -0.070\n";
	static struct section_polar p;
	struct section_props pr = { .alpha_l0_rad = 1.0, .a0_per_rad = 1.0, .cm_ac = 1.0,
		.thickness = 0.12, .camber = 0.04 };
	struct util_err err;
	double cd;

	assert_int_equal(section_polar_parse_text(good, "p.txt", &p, &err), 0);
	assert_int_equal(p.n, 7);
	assert_int_equal(p.has_cm, 1);
	assert_int_equal(section_polar_props(&p, &pr), 0);
	assert_double_equal(pr.a0_per_rad, 0.1 * 180.0 / M_PI, 1e-10);
	assert_double_equal(pr.alpha_l0_rad / DEG, -4.0, 1e-10);
	assert_double_equal(pr.cm_ac, -0.09, 1e-12);
	assert_double_equal(pr.thickness, 0.12, 0.0);	/* kept */
	assert_int_equal(section_polar_cd(&p, 4.0 * DEG, &cd), AERO_OK);
	assert_double_equal(cd, 0.0085, 1e-12);
	assert_int_equal(section_polar_cd(&p, 20.0 * DEG, &cd), AERO_OUT_OF_RANGE);
	assert_double_equal(cd, 0.04, 0.0);
}

static void
test_bad_polar(void **state)
{
	static const struct {
		const char *text;
		int line;
		const char *field;
	} bad[] = {
		{ "0 0.4\n", 1, "" },				/* two columns */
		{ "0 0.4 0.01\n2 x 0.01\n", 2, "cl" },
		{ "0 0.4 0.01\n-2 0.2 0.01\n", 2, "alpha_deg" },	/* not increasing */
		{ "0 0.4 -0.01\n", 1, "cd" },
		{ "0 0.4 0.01 -0.1\n2 0.6 0.01\n", 2, "" },	/* column count changes */
		{ "0 0.4 0.01\n2 0.6 0.01\n", 0, "" },		/* 2 rows */
		{ "10 1 0.01\n12 1.1 0.01\n14 1.2 0.01\n", 0, "cl" },	/* none in the fit range */
		{ "0 0.4 0.01\n2 0.2 0.01\n4 0.0 0.01\n", 0, "cl" },	/* negative slope */
		{ "", 0, "" },
	};
	static struct section_polar p, ref;
	struct util_err err;
	size_t i;

	memset(&p, 0x5a, sizeof p);
	memcpy(&ref, &p, sizeof p);
	for (i = 0; i < UTIL_ARRAY_LEN(bad); i++) {
		util_err_clear(&err);
		if (section_polar_parse_text(bad[i].text, "p.txt", &p, &err) != -1)
			fail_msg("polar case %zu accepted", i);
		if (err.line != bad[i].line || strcmp(err.field, bad[i].field) != 0 || err.msg[0] == '\0')
			fail_msg("polar case %zu: line %d field '%s' msg '%s'", i, err.line, err.field,
			    err.msg);
		assert_memory_equal(&p, &ref, sizeof p);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_selig_clark_y),
		cmocka_unit_test(test_normalisation_glenn_martin_3),
		cmocka_unit_test(test_lednicer_equals_selig),
		cmocka_unit_test(test_naca_symmetric),
		cmocka_unit_test(test_thin_airfoil_naca2412),
		cmocka_unit_test(test_thin_airfoil_vs_quadrature),
		cmocka_unit_test(test_profile_drag),
		cmocka_unit_test(test_bad_section_text),
		cmocka_unit_test(test_naca_codes),
		cmocka_unit_test(test_polar),
		cmocka_unit_test(test_bad_polar),
		cmocka_unit_test(test_bad_text_one_counted),
	};

	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
