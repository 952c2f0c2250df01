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

/* Two sections' lower surfaces the same, point for point, to tol. */
static void
lower_surface_equal(const struct section *a, const struct section *b, double tol)
{
	int i;

	assert_int_equal(a->n_lo, b->n_lo);
	for (i = 0; i < b->n_lo; i++) {
		assert_double_equal(a->xl[i], b->xl[i], tol);
		assert_double_equal(a->yl[i], b->yl[i], tol);
	}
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
		/* cppcheck-suppress uninitvar ; x[0..n) hold naca4412.dat's points, n > 0 */
		len += (size_t)snprintf(led + len, cap - len, "%.7f %.7f\n", x[i], y[i]);
	len += (size_t)snprintf(led + len, cap - len, "\n");
	for (i = ile; i < n; i++)
		len += (size_t)snprintf(led + len, cap - len, "%.7f %.7f\n", x[i], y[i]);
	assert_int_equal(section_parse_text(led, "naca4412-led.dat", &b, &err), 0);
	free(led);
	assert_int_equal(a.n_up, b.n_up);
	lower_surface_equal(&a, &b, 1e-12);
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
		/* test_section_text_limits' refusals, of take_surface and the limits: */
		/* the lower surface steps down at x 0.5 (lines 5, 6) */
		{ "X\n1 0\n0.5 0.05\n0 0\n0.5 -0.04\n0.5 -0.03\n1 0\n", 6, "lower", "single-valued" },
		/* upper surface: (0,0), (1,0) and (1,0) again: 2 points */
		{ "X\n1 0\n1 0\n0 0\n0.5 -0.05\n1 0\n", 4, "upper", "fewer than 3 points" },
		/* Lednicer counts at both ends of 3..400 */
		{ "X\n2 3\n0 0\n1 0\n0 0\n0.5 -0.05\n1 0\n", 2, "counts", "out of range 3..400" },
		{ "X\n3 401\n0 0\n0.5 0.05\n1 0\n", 2, "counts", "out of range 3..400" },
		/* a coordinate past 10 chords */
		{ "X\n1 0\n0.5 0.05\n0 0\n0.5 -0.05\n10.5 0\n", 6, "x", "chord-normalised" },
		/* the upper surface ends at 0.3 of a 0.65 chord: 0.46 < 0.5 */
		{ "X\n0.3 0.02\n0.15 0.04\n0 0\n0.5 -0.03\n1 0\n", 0, "", "mid-chord" },
		/* the lower surface 2e-4 above the upper at x 0.5: crossed, past
		 * the 1e-4 of a file's last printed digit */
		{ "X\n1 0\n0.5 0.01\n0 0\n0.5 0.0102\n1 0\n", 5, "y", "above" },
		/* the same after a repeated leading edge (Selig, line 5) or a
		 * repeated first lower point (Lednicer, line 7), each dropped:
		 * the crossing point's own line, not the one counted without
		 * the repeat (the fuzz seeds' lower_above_after_repeat) */
		{ "X\n1 0\n0.5 0.01\n0 0\n0 0\n0.5 0.0102\n1 0\n", 6, "y", "above" },
		{ "X\n3. 4.\n0 0\n0.5 0.05\n1 0\n0 0\n0 0\n0.5 0.06\n1 0\n", 8, "y", "above" },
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
		const char *msg_part;	/* "": any message */
	} bad[] = {
		{ "0 0.4\n", 1, "", "" },				/* two columns */
		{ "0 0.4 0.01\n2 x 0.01\n", 2, "cl", "" },
		{ "0 0.4 0.01\n-2 0.2 0.01\n", 2, "alpha_deg", "" },	/* not increasing */
		{ "0 0.4 -0.01\n", 1, "cd", "" },
		{ "0 0.4 0.01 -0.1\n2 0.6 0.01\n", 2, "", "" },	/* column count changes */
		{ "0 0.4 0.01\n2 0.6 0.01\n", 0, "", "" },		/* 2 rows */
		{ "10 1 0.01\n12 1.1 0.01\n14 1.2 0.01\n", 0, "cl", "" },	/* none in the fit range */
		{ "0 0.4 0.01\n2 0.2 0.01\n4 0.0 0.01\n", 0, "cl", "" },	/* negative slope */
		{ "", 0, "", "" },
		/* test_polar_limits' refusals, at the limits' ends: */
		{ "0 0.4 0.01 -0.1 7\n", 1, "", "more than 4 columns" },
		{ "-90.5 0 1\n-6 -0.2 0.01\n0 0.4 0.01\n8 1.2 0.01\n", 1, "alpha_deg", "-90..90" },
		{ "-6 -0.2 0.01\n0 0.4 0.01\n8 1.2 0.01\n90.5 0 1\n", 4, "alpha_deg", "-90..90" },
		{ "-6 -0.2 0.01\n0 0.4 0.01\n0 0.4 0.01\n8 1.2 0.01\n", 3, "alpha_deg", "increase" },
		{ "-6 -0.2 0.01\n0 0.4 2.01\n8 1.2 0.01\n", 2, "cd", "0..2" },
		{ "-6 -0.2 0.01\n0 5.01 0.01\n8 1.2 0.01\n", 2, "cl", "-5..5" },
		{ "-6 -0.2 0.01\nalpha cl cd\n8 1.2 0.01\n", 2, "alpha_deg", "not a finite number" },
		/* only -6 and 8 deg in the fit range */
		{ "-10 -0.6 0.02\n-6 -0.2 0.01\n8 1.2 0.01\n12 1.4 0.03\n", 0, "cl", "fewer than 3" },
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
		if (err.line != bad[i].line || strcmp(err.field, bad[i].field) != 0 || err.msg[0] == '\0' ||
		    strstr(err.msg, bad[i].msg_part) == NULL)
			fail_msg("polar case %zu: line %d field '%s' msg '%s'", i, err.line, err.field,
			    err.msg);
		assert_memory_equal(&p, &ref, sizeof p);
	}
}

/*
 * The ends of section.h's profile-drag contract: Re 1e4..1e9 in range
 * (AERO_OK) and flagged just outside; t 0..0.5 taken and 0.501 refused;
 * an infinite Re refused with *cd0 untouched, not a drag of 0 (1.328/sqrt
 * and 0.455/log^2.58 both vanish there).  The in-range values by hand:
 * Re 1e4, t 0: 2 * 1.328/100 = 0.02656; Re 1e9, t 0: 0.455/9^2.58 - 1.7e-6
 * = 0.0015706 - 0.0000017 = 0.0015689 (9^2.58 = exp(2.58 ln 9) = 289.70),
 * C_d0 = 0.0031378; tolerance 1e-7.
 */
static void
test_profile_drag_ends(void **state)
{
	double cd = -1.0;

	(void)state;
	assert_int_equal(section_profile_drag(0.0, 1e4, &cd), AERO_OK);
	assert_double_equal(cd, 0.02656, 1e-7);
	assert_int_equal(section_profile_drag(0.0, 9.99e3, &cd), AERO_OUT_OF_RANGE);
	assert_int_equal(section_profile_drag(0.0, 1e9, &cd), AERO_OK);
	assert_double_equal(cd, 2.0 * (0.455 / pow(9.0, 2.58) - 1.7e-6), 1e-7);
	assert_double_equal(cd, 0.0031378, 1e-7);
	assert_int_equal(section_profile_drag(0.0, 1.001e9, &cd), AERO_OUT_OF_RANGE);
	assert_int_equal(section_profile_drag(0.5, 1e6, &cd), AERO_OK);
	cd = 42.0;
	assert_int_equal(section_profile_drag(0.501, 1e6, &cd), AERO_EINVAL);
	assert_int_equal(section_profile_drag(-1e-9, 1e6, &cd), AERO_EINVAL);
	assert_int_equal(section_profile_drag(0.12, INFINITY, &cd), AERO_EINVAL);
	assert_int_equal(section_profile_drag(0.12, -1e6, &cd), AERO_EINVAL);
	assert_true(cd == 42.0);
}

/* A Selig text of an upper surface of nu points (x 1 down to 0 on a sine
 * bump) and a lower one of nl from the same leading edge, one point a line. */
static char *
selig_text(int nu, int nl)
{
	size_t cap = 64 + 40 * (size_t)(nu + nl), len = 0;
	char *t = malloc(cap);
	int i;

	assert_non_null(t);
	len += (size_t)snprintf(t + len, cap - len, "BIG\n");
	for (i = 0; i < nu; i++) {
		double x = 1.0 - (double)i / (nu - 1);

		len += (size_t)snprintf(t + len, cap - len, "%.9f %.9f\n", x, 0.05 * sin(M_PI * x));
	}
	for (i = 1; i < nl; i++) {
		double x = (double)i / (nl - 1);

		len += (size_t)snprintf(t + len, cap - len, "%.9f %.9f\n", x, -0.03 * sin(M_PI * x));
	}
	return t;
}

/*
 * The parser's counted limits at their ends (section.h's SECTION_MAX_PTS a
 * surface, MAX_RAW = 2 * 400 + 8 lines of points a file) and the edge
 * cases of take_surface: a point repeated is dropped (not an x that
 * doubles back), the same x with another y is one (a vertical step is not
 * single-valued), and a surface left with 2 points after its repeats is
 * refused.  The refusals are in test_bad_section_text's table (each names
 * its file, line and field, the output untouched); a text accepted here has
 * the counts given.
 */
static void
test_section_text_limits(void **state)
{
	static struct section s;
	struct util_err err;
	char buf[700], *text;

	(void)state;
	/* a repeated point is dropped; the lower surface 5e-5 above the upper
	 * (a last digit's rounding) is not crossed */
	assert_int_equal(section_parse_text("X\n1 0\n0.5 0.05\n0.5 0.05\n0 0\n0.5 -0.05\n1 0\n",
	    "rep.dat", &s, &err), 0);
	assert_int_equal(s.n_up, 3);
	assert_int_equal(s.n_lo, 3);
	/* the name line's blanks either side are no part of the name (a CRLF
	 * file's CR among them) */
	assert_int_equal(section_parse_text(" \t My Foil \t\r\n1 0\n0.5 0.05\n0 0\n0.5 -0.05\n1 0\n",
	    "name.dat", &s, &err), 0);
	assert_string_equal(s.name, "My Foil");
	assert_int_equal(section_parse_text("X\n1 0\n0.5 0.01\n0 0\n0.5 0.01005\n1 0\n",
	    "touch.dat", &s, &err), 0);
	/* 400 points on a surface taken, 401 refused at the 401st */
	text = selig_text(SECTION_MAX_PTS, 3);
	assert_int_equal(section_parse_text(text, "big.dat", &s, &err), 0);
	free(text);
	assert_int_equal(s.n_up, SECTION_MAX_PTS);
	assert_int_equal(s.n_lo, 3);
	text = selig_text(SECTION_MAX_PTS + 1, 3);
	util_err_clear(&err);
	assert_int_equal(section_parse_text(text, "big.dat", &s, &err), -1);
	free(text);
	assert_string_equal(util_err_str(&err, buf, sizeof buf),
	    "big.dat:2: upper: more than 400 points on the upper surface");
	/* 808 lines of points read (then refused for the surface's 400), the
	 * 809th refused as a point too many at its line */
	text = selig_text(2 * SECTION_MAX_PTS + 6, 3);
	util_err_clear(&err);
	assert_int_equal(section_parse_text(text, "big.dat", &s, &err), -1);
	free(text);
	assert_string_equal(err.msg, "more than 400 points on the upper surface");
	text = selig_text(2 * SECTION_MAX_PTS + 7, 3);
	util_err_clear(&err);
	assert_int_equal(section_parse_text(text, "big.dat", &s, &err), -1);
	free(text);
	assert_string_equal(util_err_str(&err, buf, sizeof buf), "big.dat:810: more than 808 points");
}

/*
 * section.h: the NACA code with its "naca" prefix in any case, a blank or
 * a dash after it; "flat", "flatplate", "flat-plate"; a name with a '/'
 * or '.' is a file (1), even one that starts "naca".  The stations of
 * section_naca4 at SECTION_MAX_PTS.
 */
static void
test_builtin_names(void **state)
{
	static struct section s;
	struct util_err err;

	(void)state;
	assert_int_equal(section_builtin("NACA-4412", &s, &err), 0);
	assert_string_equal(s.name, "NACA 4412");
	assert_int_equal(section_builtin("naca 0012", &s, &err), 0);
	assert_string_equal(s.name, "NACA 0012");
	memset(&s, 0, sizeof s);
	assert_int_equal(section_builtin("Flat-Plate", &s, &err), 0);
	assert_string_equal(s.name, "flat plate");
	memset(&s, 0, sizeof s);
	assert_int_equal(section_builtin("flatplate", &s, &err), 0);
	assert_string_equal(s.name, "flat plate");
	assert_int_equal(section_builtin("naca4412.dat", &s, &err), 1);
	assert_int_equal(section_builtin("naca/4412", &s, &err), 1);
	assert_int_equal(section_naca4("4412", SECTION_MAX_PTS, &s, &err), 0);
	assert_int_equal(s.n_up, SECTION_MAX_PTS);
	assert_double_equal(0.5 * (s.xu[SECTION_MAX_PTS - 1] + s.xl[SECTION_MAX_PTS - 1]), 1.0, 1e-15);
}

/* The slope of a polyline mean line at th (x = (1 - cos th)/2). */
struct poly_camber {
	const double *x, *y;
	int n, k;	/* k 0: alpha_L0 weight, 1, 2: A_k */
};

static double
poly_integrand(double th, void *arg)
{
	const struct poly_camber *c = arg;
	double x = 0.5 * (1.0 - cos(th)), slope = 0.0;
	int i;

	for (i = 0; i + 1 < c->n; i++)
		if (x >= c->x[i] && x <= c->x[i + 1])
			slope = (c->y[i + 1] - c->y[i]) / (c->x[i + 1] - c->x[i]);
	return c->k == 0 ? slope * (cos(th) - 1.0) : slope * cos(c->k * th);
}

/*
 * section_thin_airfoil is exact for a polyline mean line (section_thin.c):
 * against GSL's adaptive quadrature of the same polyline's Glauert
 * integrals (break points at its stations, where the slope jumps; the
 * integrand is then smooth, so 1e-12 is reached), alpha_L0 = -I0/pi and
 * C_m,ac = (pi/4)(2/pi)(I2 - I1) agree to 1e-10.  A reflexed-down (negative)
 * mean line, 0 -> -0.03 at 30 % -> 0, so the camber reported is the signed
 * extreme -0.03, and the thickness is the section's own t_max (0.07).
 */
static void
test_thin_airfoil_polyline(void **state)
{
	static const double x[3] = { 0.0, 0.3, 1.0 }, y[3] = { 0.0, -0.03, 0.0 };
	static struct section s;
	struct section_props p;
	struct poly_camber c = { x, y, 3, 0 };
	gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
	gsl_function f = { poly_integrand, &c };
	double pts[3] = { 0.0, acos(1.0 - 2.0 * 0.3), M_PI }, i0, i1, i2, e;

	(void)state;
	assert_non_null(w);
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-13, 1e-12, 200, w, &i0, &e), 0);
	c.k = 1;
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-13, 1e-12, 200, w, &i1, &e), 0);
	c.k = 2;
	assert_int_equal(gsl_integration_qagp(&f, pts, 3, 1e-13, 1e-12, 200, w, &i2, &e), 0);
	gsl_integration_workspace_free(w);

	memset(&s, 0, sizeof s);
	s.n_cam = 3;
	memcpy(s.xc, x, sizeof x);
	memcpy(s.yc, y, sizeof y);
	s.t_max = 0.07;
	assert_int_equal(section_thin_airfoil(&s, &p), 0);
	assert_double_equal(p.alpha_l0_rad, -i0 / M_PI, 1e-10);
	assert_double_equal(p.cm_ac, M_PI / 4.0 * (2.0 / M_PI) * (i2 - i1), 1e-10);
	assert_true(p.alpha_l0_rad > 0.0);	/* a downward camber lifts at a positive angle */
	assert_double_equal(p.camber, -0.03, 0.0);
	assert_double_equal(p.thickness, 0.07, 0.0);
	assert_double_equal(p.a0_per_rad, 2.0 * M_PI, 0.0);
}

/*
 * A polar's limits at their ends (section_polar.c, README's polar key):
 * alpha within -90..90, cl within -5..5, cd within 0..2 taken at the ends
 * and refused just past them, at their line and column; 5 columns; an
 * angle given twice (not increasing); a header line after a row is a row
 * whose alpha is no number (one before the first row is a header); 200 rows taken, 201 refused; a fit over 2 rows
 * in -6..8 deg refused, so the rows at -6 and 8 deg count.  The refusals
 * are in test_bad_polar's table; here what is taken at the ends.
 */
static void
test_polar_limits(void **state)
{
	static struct section_polar p, ref;
	struct section_props pr = { .cm_ac = -0.1 };
	struct util_err err;
	char *text;
	size_t i, len = 0, cap = 64 * (SECTION_POLAR_MAX + 2);
	double cd;

	(void)state;
	/* each end taken: alpha -90 and 90, cl -5 and 5, cd 0 and 2, and a
	 * fit over the three rows at -6, 0 and 8 deg, cl 0.1 (alpha + 4) */
	assert_int_equal(section_polar_parse_text("-90 -5 2\n-6 -0.2 0\n0 0.4 0.01\n8 1.2 0.02\n"
	    "90 5 2\n", "p.txt", &p, &err), 0);
	assert_int_equal(p.n, 5);
	assert_int_equal(p.has_cm, 0);
	/* a header of column names may start with '_' */
	assert_int_equal(section_polar_parse_text("_alpha,_cl,_cd\n-6 -0.2 0.01\n0 0.4 0.01\n"
	    "8 1.2 0.01\n", "p.txt", &ref, &err), 0);
	assert_int_equal(ref.n, 3);
	assert_int_equal(section_polar_props(&p, &pr), 0);
	assert_double_equal(pr.a0_per_rad, 0.1 * 180.0 / M_PI, 1e-10);
	assert_double_equal(pr.alpha_l0_rad / DEG, -4.0, 1e-10);
	/* no cm column: the thin-airfoil C_m,ac given is kept */
	assert_double_equal(pr.cm_ac, -0.1, 0.0);
	/* the polar's ends are in its range, past them is not */
	assert_int_equal(section_polar_cd(&p, -90.0 * DEG, &cd), AERO_OK);
	assert_double_equal(cd, 2.0, 0.0);
	assert_int_equal(section_polar_cd(&p, 90.0 * DEG, &cd), AERO_OK);
	assert_double_equal(cd, 2.0, 0.0);
	assert_int_equal(section_polar_cd(&p, -6.0 * DEG, &cd), AERO_OK);
	assert_double_equal(cd, 0.0, 0.0);
	assert_int_equal(section_polar_cd(&p, -90.0 * DEG - 1e-9, &cd), AERO_OUT_OF_RANGE);
	assert_int_equal(section_polar_cd(&p, 90.0 * DEG + 1e-9, &cd), AERO_OUT_OF_RANGE);
	/* 200 rows taken, 201 refused at the 201st */
	text = malloc(cap);
	assert_non_null(text);
	for (i = 0; i < SECTION_POLAR_MAX + 1; i++) {
		double a = -10.0 + 0.1 * (double)i;

		len += (size_t)snprintf(text + len, cap - len, "%.1f %.4f 0.01\n", a, 0.1 * (a + 4.0));
		if (i + 1 == SECTION_POLAR_MAX) {
			assert_int_equal(section_polar_parse_text(text, "p.txt", &p, &err), 0);
			assert_int_equal(p.n, SECTION_POLAR_MAX);
		}
	}
	util_err_clear(&err);
	assert_int_equal(section_polar_parse_text(text, "p.txt", &p, &err), -1);
	free(text);
	assert_int_equal(err.line, SECTION_POLAR_MAX + 1);
	assert_non_null(strstr(err.msg, "more than 200 rows"));
}

/*
 * README aero, Geometry: the leading edge is the least x of the
 * coordinates, wherever it is in the file: a Lednicer text whose lower
 * surface starts 0.001 ahead of the upper one has its lower surface's
 * first point at (0, 0), the upper's at x 0.001 (the chord, 0 to 1 on y =
 * 0, is 1 long).  The normalisation has no scale of its own: the same section at
 * a chord of 2e-6 (every coordinate times 2e-6) is the same section.
 */
static void
test_leading_edge_least_x(void **state)
{
	static struct section s, t;
	struct util_err err;

	(void)state;
	assert_int_equal(section_parse_text("L\n3 3\n0.001 0.003\n0.5 0.05\n1 0\n0 0\n0.5 -0.05\n1 0\n",
	    "led.dat", &s, &err), 0);
	assert_double_equal(s.xl[0], 0.0, 0.0);
	assert_double_equal(s.yl[0], 0.0, 0.0);
	assert_double_equal(s.xu[0], 0.001, 1e-15);
	assert_double_equal(s.yu[0], 0.003, 1e-15);
	assert_int_equal(section_parse_text("X\n1 0\n0.5 0.05\n0 0\n0.5 -0.04\n1 0\n", "a.dat", &s,
	    &err), 0);
	assert_int_equal(section_parse_text("X\n2e-6 0\n1e-6 1e-7\n0 0\n1e-6 -8e-8\n2e-6 0\n",
	    "tiny.dat", &t, &err), 0);
	lower_surface_equal(&t, &s, 1e-9);
}

/*
 * NACA 4412's stations by hand from Abbott & von Doenhoff eqs. 6.2-6.4
 * (m 0.04, p 0.4, t 0.12; thickness laid off normal to the mean line,
 * xu = x - yt sin th, yu = yc + yt cos th, xl = x + yt sin th, yl = yc -
 * yt cos th, th = atan(dyc/dx)), one station either side of the camber's
 * maximum: station 20 of 81, x = (1 - cos(pi/4))/2 = 0.1464466, yt =
 * 0.0530832, yc = 0.0239277, dyc/dx = 0.1267767; station 40, x = 0.5, yt =
 * 0.0529403, yc = 0.0388889, dyc/dx = -0.0222222.  Tolerance 1e-8 (the
 * values to 9 decimals).
 */
static void
test_naca4412_stations(void **state)
{
	static struct section s;
	struct util_err err;

	(void)state;
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &s, &err), 0);
	assert_double_equal(s.xu[20], 0.139770331, 1e-8);
	assert_double_equal(s.yu[20], 0.076589388, 1e-8);
	assert_double_equal(s.xl[20], 0.153122888, 1e-8);
	assert_double_equal(s.yl[20], -0.028734049, 1e-8);
	assert_double_equal(s.xu[40], 0.501176160, 1e-8);
	assert_double_equal(s.yu[40], 0.091816074, 1e-8);
	assert_double_equal(s.xl[40], 0.498823840, 1e-8);
	assert_double_equal(s.yl[40], -0.014038296, 1e-8);
}

/*
 * A coordinate file's thin-airfoil properties come from its mean line,
 * half-way between its surfaces (section.h): the UIUC NACA 4412 file gives
 * the zero-lift angle and C_m,ac of the section generated from Abbott & von
 * Doenhoff's equations (-4.154 deg, -0.1062 here; -4.15 deg printed).
 * Tolerance 1 % of each: the file's mean line is the surfaces' midpoint at
 * one x, which differs from eq. 6.4's mean line by about yt sin(th)
 * dyc/dx (the thickness laid off normal to the mean line), up to 1e-3 of
 * the chord near the nose, and its 34 points a surface are a polyline.
 */
static void
test_thin_airfoil_of_file(void **state)
{
	static struct section f, g;
	struct section_props pf, pg;
	struct util_err err;
	char *text = airfoil_text("naca4412.dat");

	(void)state;
	assert_int_equal(section_parse_text(text, "naca4412.dat", &f, &err), 0);
	free(text);
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &g, &err), 0);
	assert_int_equal(section_thin_airfoil(&f, &pf), 0);
	assert_int_equal(section_thin_airfoil(&g, &pg), 0);
	assert_double_equal(pf.alpha_l0_rad, pg.alpha_l0_rad, 0.01 * fabs(pg.alpha_l0_rad));
	assert_double_equal(pf.cm_ac, pg.cm_ac, 0.01 * fabs(pg.cm_ac));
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
		cmocka_unit_test(test_profile_drag_ends),
		cmocka_unit_test(test_section_text_limits),
		cmocka_unit_test(test_builtin_names),
		cmocka_unit_test(test_thin_airfoil_polyline),
		cmocka_unit_test(test_polar_limits),
		cmocka_unit_test(test_leading_edge_least_x),
		cmocka_unit_test(test_naca4412_stations),
		cmocka_unit_test(test_thin_airfoil_of_file),
	};

	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
