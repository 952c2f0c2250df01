/*
 * test_calib.c - calibration fits, records and the conversion chain.
 *
 * Reference values come from independent calculations written out here:
 * the closed-form least-squares line (sums over the data; slope Sxy/Sxx,
 * offset ybar - b xbar, s^2 = SSR/(n-2), var b = s^2/Sxx, var a =
 * s^2 (1/n + xbar^2/Sxx), cov = -xbar s^2/Sxx), one case worked by hand,
 * the normal equations solved by Cramer's rule for order 2, and comedi's
 * softcal polynomial evaluated by hand.  Tolerances are stated at each
 * check: 1e-12 relative where only rounding separates the two
 * calculations.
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
#include <unistd.h>

#include "calib/calib.h"
#include "common/util.h"

#define REL 1e-12

static void
close_rel(double got, double want, double rel)
{
	double tol = rel * fmax(fabs(want), 1e-300);

	if (!(fabs(got - want) <= tol)) {
		print_error("got %.17g want %.17g (rel %.3g)\n", got, want, rel);
		fail();
	}
}

static void
set_points(struct calib_points *pts, const double *x, const double *y,
    const enum calib_dir *d, size_t n)
{
	size_t i;

	memset(pts, 0, sizeof *pts);
	pts->p = calloc(n, sizeof *pts->p);
	assert_non_null(pts->p);
	for (i = 0; i < n; i++) {
		pts->p[i].input = x[i];
		pts->p[i].applied = y[i];
		pts->p[i].dir = d ? d[i] : CALIB_DIR_NONE;
		pts->p[i].line = (int)i + 2;
	}
	pts->n = n;
	strcpy(pts->path, "test.csv");
	strcpy(pts->instrument, "lc50n");
	strcpy(pts->quantity, "drag");
	strcpy(pts->unit, "N");
	strcpy(pts->date, "2026-12-01");
}

/* Hand-worked: x = 0,1,2,3; y = 0,1,2,4 (see the derivation below). */
static void
test_fit_by_hand(void **state)
{
	static const double x[] = { 0, 1, 2, 3 }, y[] = { 0, 1, 2, 4 };
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 1.0, 0 };
	struct calib_fit f;
	struct util_err e;

	/*
	 * xbar 1.5, ybar 1.75, Sxx 5, Sxy 6.5: b = 1.3, a = -0.2; residuals
	 * 0.2, -0.1, -0.4, 0.3: SSR 0.30, s^2 = 0.15; var b = 0.03, var a =
	 * 0.15 (1/4 + 2.25/5) = 0.105, cov = -1.5 0.15 / 5 = -0.045; the curve
	 * variance 0.105 + x^2 0.03 - 0.09 x is 0.105 at both ends, so
	 * u = sqrt(0.15 + 0.105) = sqrt(0.255), U = 2 sqrt(0.255).
	 */
	set_points(&pts, x, y, NULL, 4);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	close_rel(f.coef[1], 1.3, REL);
	close_rel(f.coef[0], -0.2, 1e-11);
	close_rel(f.cov[1][1], 0.03, 1e-11);
	close_rel(f.cov[0][0], 0.105, 1e-11);
	close_rel(f.cov[0][1], -0.045, 1e-11);
	close_rel(f.residual_sd, sqrt(0.15), 1e-11);
	close_rel(f.max_error, 0.4, 1e-11);
	close_rel(f.u_b, sqrt(0.255), 1e-11);
	close_rel(f.u_k2, 2 * sqrt(0.255), 1e-11);
	assert_int_equal(f.dof, 2);
	assert_true(isnan(f.hysteresis));
	calib_points_free(&pts);
}

/* Closed-form least squares on load-cell-like data with noise of both signs. */
static void
test_fit_closed_form(void **state)
{
	static const double x[] = { 0.0123, 0.5031, 0.9912, 1.9763, 2.9534, 3.9391, 4.9280,
		4.9301, 3.9420, 2.9571, 1.9790, 0.9930, 0.5040, 0.0131 };
	static const double y[] = { 0, 4.903325, 9.80665, 19.6133, 29.41995, 39.2266, 49.03325,
		49.03325, 39.2266, 29.41995, 19.6133, 9.80665, 4.903325, 0 };
	const size_t n = 14;
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	double sx = 0, sy = 0, xbar, ybar, sxx = 0, sxy = 0, b, a, ssr = 0, s2, vb, va, cab;
	double v0, v1, u, maxr = 0, xlo = 1e9, xhi = -1e9;
	size_t i;

	for (i = 0; i < n; i++) {
		sx += x[i];
		sy += y[i];
	}
	xbar = sx / n;
	ybar = sy / n;
	for (i = 0; i < n; i++) {
		sxx += (x[i] - xbar) * (x[i] - xbar);
		sxy += (x[i] - xbar) * (y[i] - ybar);
		xlo = fmin(xlo, x[i]);
		xhi = fmax(xhi, x[i]);
	}
	b = sxy / sxx;
	a = ybar - b * xbar;
	for (i = 0; i < n; i++) {
		double r = y[i] - (a + b * x[i]);

		ssr += r * r;
		maxr = fmax(maxr, fabs(r));
	}
	s2 = ssr / (n - 2);
	vb = s2 / sxx;
	va = s2 * (1.0 / n + xbar * xbar / sxx);
	cab = -xbar * s2 / sxx;
	v0 = va + xlo * xlo * vb + 2 * xlo * cab;
	v1 = va + xhi * xhi * vb + 2 * xhi * cab;
	u = sqrt(s2 + fmax(v0, v1));

	set_points(&pts, x, y, NULL, n);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	close_rel(f.coef[1], b, REL);
	/* offset near zero: compare on the scale of the readings (0..50 N) */
	assert_true(fabs(f.coef[0] - a) < 1e-12 * 50);
	close_rel(f.cov[1][1], vb, 1e-10);
	close_rel(f.cov[0][0], va, 1e-10);
	close_rel(f.cov[0][1], cab, 1e-10);
	close_rel(f.residual_sd, sqrt(s2), 1e-10);
	close_rel(f.max_error, maxr, 1e-9);
	close_rel(f.u_b, u, 1e-10);
	close_rel(f.u_k2, 2 * u, 1e-10);
	close_rel(f.range_hi, 49.03325, REL);
	calib_points_free(&pts);
}

/* Order 2 against the normal equations solved by Cramer's rule. */
static double
det3(double m[3][3])
{
	return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
	    m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
	    m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/*
 * The quadratic least-squares fit of y on x by its normal equations A c = r
 * (A = X'X, r = X'y, X's rows 1, x, x^2), solved by Cramer's rule: A, its
 * determinant *D, c and the residual variance s^2 = SSR / (n - 3) for the
 * cases' own checks.  Independent of calib_fit's GSL path.
 */
static double
lsq2_cramer(const double *x, const double *y, int n, double A[3][3], double c[3], double *D)
{
	double r[3] = { 0 }, M[3][3], ssr = 0;
	int i, j, k;

	memset(A, 0, 9 * sizeof A[0][0]);
	for (i = 0; i < n; i++) {
		double g[3] = { 1, x[i], x[i] * x[i] };

		for (j = 0; j < 3; j++) {
			r[j] += g[j] * y[i];
			for (k = 0; k < 3; k++)
				A[j][k] += g[j] * g[k];
		}
	}
	*D = det3(A);
	for (j = 0; j < 3; j++) {
		memcpy(M, A, sizeof M);
		for (k = 0; k < 3; k++)
			M[k][j] = r[k];
		c[j] = det3(M) / *D;
	}
	for (i = 0; i < n; i++) {
		double res = y[i] - (c[0] + c[1] * x[i] + c[2] * x[i] * x[i]);

		ssr += res * res;
	}
	return ssr / (n - 3);
}

static void
test_fit_order2(void **state)
{
	static const double x[] = { -5.0, -3.3, -1.7, 0.0, 1.6, 3.4, 5.0, 4.2, -4.1 };
	static const double y[] = { -15.2, -10.1, -5.0, 0.1, 4.9, 10.3, 14.8, 12.6, -12.4 };
	const int n = 9;
	struct calib_points pts;
	struct calib_fit_opts o = { 2, 1.0, 0 };
	struct calib_fit f;
	struct util_err e;
	double A[3][3], c[3], D, s2;
	int j;

	(void)state;
	s2 = lsq2_cramer(x, y, n, A, c, &D);
	set_points(&pts, x, y, NULL, (size_t)n);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	for (j = 0; j < 3; j++)
		assert_true(fabs(f.coef[j] - c[j]) < 1e-10 * (1 + fabs(c[j])));
	close_rel(f.residual_sd, sqrt(s2), 1e-9);
	/* cov = s^2 A^-1; A^-1[0][0] is the (0,0) cofactor over det A */
	close_rel(f.cov[0][0], s2 * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) / D, 1e-9);
	close_rel(f.cov[2][2], s2 * (A[0][0] * A[1][1] - A[0][1] * A[1][0]) / D, 1e-9);
	calib_points_free(&pts);
}

/*
 * u_b of a curved fit whose curve is least certain inside the inputs, not
 * at an end: points bunched at both ends and one in the middle (x 0 .. 5
 * V), where g(x)' C g(x) peaks near 1.3 and 3.7 V.  C = s^2 (X'X)^-1 by
 * cofactors, as test_fit_order2, and its maximum over the inputs taken
 * here on 100,000 steps; calib_fit takes it on 200, whose miss at a
 * smooth maximum is below (2.5e-3 x 5 V)^2 of its curvature: 1e-4 of u_b
 * at most.  The ends alone give 16 % less (0.0251 against 0.0300).
 */
static void
test_fit_order2_u_b(void **state)
{
	static const double x[] = { 0.0, 0.1, 0.2, 2.5, 4.8, 4.9, 5.0 };
	static const double y[] = { 0.01, 0.28, 0.62, 7.56, 14.61, 14.96, 15.235 };
	const int n = 7;
	struct calib_points pts;
	struct calib_fit_opts o = { 2, 1.0, 0 };
	struct calib_fit f;
	struct util_err e;
	double A[3][3], c[3], inv[3][3], D, s2;
	double vmax = 0, vends = 0;
	int i, j, k;

	(void)state;
	s2 = lsq2_cramer(x, y, n, A, c, &D);
	/* A symmetric: inv[j][k] = cofactor(k, j) / D = cofactor(j, k) / D */
	for (j = 0; j < 3; j++)
		for (k = 0; k < 3; k++) {
			int j1 = (j + 1) % 3, j2 = (j + 2) % 3, k1 = (k + 1) % 3, k2 = (k + 2) % 3;

			inv[j][k] = (A[j1][k1] * A[j2][k2] - A[j1][k2] * A[j2][k1]) / D;
		}
	for (i = 0; i <= 100000; i++) {
		double xx = 5.0 * i / 100000, g[3] = { 1, xx, xx * xx }, v = 0;

		for (j = 0; j < 3; j++)
			for (k = 0; k < 3; k++)
				v += g[j] * s2 * inv[j][k] * g[k];
		vmax = fmax(vmax, v);
		if (i == 0)
			vends = v;
		if (i == 100000)
			vends = fmax(vends, v);
	}
	print_message("u_b %.6g, from the ends alone %.6g\n", sqrt(s2 + vmax), sqrt(s2 + vends));
	assert_true(sqrt(s2 + vends) < 0.99 * sqrt(s2 + vmax));
	set_points(&pts, x, y, NULL, (size_t)n);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	close_rel(f.residual_sd, sqrt(s2), 1e-9);
	close_rel(f.u_b, sqrt(s2 + vmax), 1e-4);
	calib_points_free(&pts);
}

/*
 * Loading and unloading: the unloading readings sit 2 mV higher at the
 * interior levels, equal at the ends.  Hysteresis = slope x 2 mV, the
 * slope from the closed form.
 */
static void
test_hysteresis(void **state)
{
	double x[10], y[10], sx = 0, sy = 0, sxx = 0, sxy = 0, b;
	enum calib_dir d[10];
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	int i;

	for (i = 0; i < 5; i++) {
		y[i] = y[9 - i] = 10.0 * i;
		x[i] = 0.1 * i;
		x[9 - i] = 0.1 * i + (i > 0 && i < 4 ? 0.002 : 0.0);
		d[i] = CALIB_DIR_UP;
		d[9 - i] = CALIB_DIR_DOWN;
	}
	for (i = 0; i < 10; i++) {
		sx += x[i];
		sy += y[i];
	}
	for (i = 0; i < 10; i++) {
		sxx += (x[i] - sx / 10) * (x[i] - sx / 10);
		sxy += (x[i] - sx / 10) * (y[i] - sy / 10);
	}
	b = sxy / sxx;
	set_points(&pts, x, y, d, 10);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	close_rel(f.hysteresis, b * 0.002, 1e-9);
	assert_int_equal(f.hysteresis_pairs, 5);
	calib_points_free(&pts);
}

static void
expect_refusal(const double *x, const double *y, size_t n, int order, double limit,
    const char *needle, int line)
{
	struct calib_points pts;
	struct calib_fit_opts o = { order, limit, 0 };
	struct calib_fit f;
	struct util_err e;

	memset(&f, 0x55, sizeof f);
	set_points(&pts, x, y, NULL, n);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	if (strstr(e.msg, needle) == NULL) {
		print_error("message '%s' lacks '%s'\n", e.msg, needle);
		fail();
	}
	assert_string_equal(e.file, "test.csv");
	if (line >= 0)
		assert_int_equal(e.line, line);
	/* untouched on error */
	assert_int_equal(((unsigned char *)&f)[0], 0x55);
	calib_points_free(&pts);
}

static void
test_refusals(void **state)
{
	static const double x3[] = { 0, 1, 2 }, y3[] = { 0, 1, 2 };
	static const double xs[] = { 1, 1, 1, 2, 2, 2 }, ys[] = { 0, 1, 2, 3, 4, 5 };
	double xi[6], yi[6];
	static const double xv[] = { -2, -1, 0, 1, 2, -1.5, 1.5 };
	static const double yv[] = { 4, 1, 0, 1, 4, 2.25, 2.25 };
	static const double xr[] = { 0, 1, 2, 3, 4, 5 }, yr[] = { 0, 10, 20, 33, 40, 50 };
	int i;

	expect_refusal(x3, y3, 3, 1, 0, "too few", 0);
	expect_refusal(xs, ys, 6, 2, 0, "distinct inputs", 0);
	/* inputs 1e-13 apart: a line through them is not determined */
	for (i = 0; i < 6; i++) {
		xi[i] = 1.0 + 1e-13 * i;
		yi[i] = i;
	}
	expect_refusal(xi, yi, 6, 1, 0, "ill-conditioned", 0);
	/* a parabola through a V: the curve turns inside the inputs */
	expect_refusal(xv, yv, 7, 2, 10.0, "not monotonic", 0);
	/*
	 * 10 x - 1.5 x^2 on 0..4 V turns at x = 10 / 3 (its slope 10 - 3 x),
	 * past the middle of the inputs: the first of the 200 steps (0.02 V)
	 * with the slope's sign changed is 3.34 V.
	 */
	{
		double xc[9], yc[9];

		for (i = 0; i < 9; i++) {
			xc[i] = 0.5 * i;
			yc[i] = 10 * xc[i] - 1.5 * xc[i] * xc[i];
		}
		expect_refusal(xc, yc, 9, 2, 10.0, "slope changes sign near 3.34", 0);
	}
	/* 3 N off at x = 3 (line 5 of the points): default limit 1 % of 50 N */
	expect_refusal(xr, yr, 6, 1, 0, "exceeds the limit", 5);
	/*
	 * 10 x - 1.5 x^2 turns at 10/3 V: on 0..3.34 V only the last of the 201
	 * slopes (at 3.34 V itself, -0.02) has the other sign.
	 */
	{
		double xc[8], yc[8];

		for (i = 0; i < 8; i++) {
			xc[i] = i < 7 ? 0.5 * i : 3.34;
			yc[i] = 10 * xc[i] - 1.5 * xc[i] * xc[i];
		}
		expect_refusal(xc, yc, 8, 2, 10.0, "slope changes sign near 3.34", 0);
	}
	/* one applied value for every point: nothing calibrated, said as such */
	{
		static const double xa[] = { 0, 1, 2, 3, 4 }, ya[] = { 5, 5, 5, 5, 5 };

		expect_refusal(xa, ya, 5, 1, 0, "every point has the same applied value", 0);
	}
}

/*
 * --min-rcond: a fit is refused below the limit asked, not only below the
 * default 1e-10.  Inputs 0..4 for a line: the design's columns (1, x) have
 * norms sqrt(5) and sqrt(30); GSL's column balancing
 * (gsl_linalg_balance_columns) divides each by the power of two that brings
 * it into [0.5, 1), 4 and 8, so the scaled Gram matrix is [[5/16, 10/32],
 * [10/32, 30/64]] and rcond = sqrt(lambda_min / lambda_max) of it = 0.31003
 * (by hand from the 2 x 2 eigenvalues; to 1e-9, rounding only).  Taken at
 * 0.3, refused at 0.32 naming the limit.
 */
static void
test_fit_min_rcond(void **state)
{
	static const double x[] = { 0, 1, 2, 3, 4 }, y[] = { 0, 10, 20, 30, 40 };
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 0, 0.3 };
	struct calib_fit f;
	struct util_err e;
	double a = 5.0 / 16, b = 10.0 / 32, c = 30.0 / 64, tr = a + c, det = a * c - b * b;
	double r = sqrt(tr * tr / 4 - det);

	(void)state;
	set_points(&pts, x, y, NULL, 5);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	close_rel(f.rcond, sqrt((tr / 2 - r) / (tr / 2 + r)), 1e-9);
	o.min_rcond = 0.32;
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	assert_non_null(strstr(e.msg, "below 0.32"));
	calib_points_free(&pts);
}

/* Text the INI record could not keep verbatim is refused, naming the field. */
static void
test_meta_refused(void **state)
{
	static const double x[] = { 0, 1, 2, 3, 4 }, y[] = { 0, 10, 20, 30, 40 };
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 0, 0 };
	struct calib_fit f;
	struct util_err e;

	set_points(&pts, x, y, NULL, 5);
	strcpy(pts.note, "weights; class M1");
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	assert_string_equal(e.field, "note");
	strcpy(pts.note, "");
	strcpy(pts.unit, "N m");
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	assert_string_equal(e.field, "unit");
	strcpy(pts.unit, "N");
	strcpy(pts.quantity, "");
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	assert_string_equal(e.field, "quantity");
	strcpy(pts.quantity, "drag");
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	calib_points_free(&pts);
}

static const char good_record[] =
    "; a record written by hand for the tests\n"	/* 1 */
    "[calibration]\n"					/* 2 */
    "format = 1\n"					/* 3 */
    "id = lc50n-test\n"					/* 4 */
    "instrument = lc50n\n"				/* 5 */
    "quantity = drag\n"					/* 6 */
    "unit = N\n"					/* 7 */
    "input = volts\n"					/* 8 */
    "date = 2026-12-01\n"				/* 9 */
    "operator = test\n"					/* 10 */
    "[model]\n"						/* 11 */
    "kind = polynomial\n"				/* 12 */
    "order = 1\n"					/* 13 */
    "coef = -0.125, 10\n"				/* 14 */
    "cov0 = 1e-5, -4e-6\n"				/* 15 */
    "cov1 = -4e-6, 2e-6\n"				/* 16 */
    "dof = 12\n"					/* 17 */
    "residual_sd = 0.01\n"				/* 18 */
    "max_error = 0.02\n"				/* 19 */
    "hysteresis = 0.03\n"				/* 20 */
    "u_b = 0.011\n"					/* 21 */
    "u_k2 = 0.022\n"					/* 22 */
    "range_lo = 0\n"					/* 23 */
    "range_hi = 50\n"					/* 24 */
    "input_lo = 0.0125\n"				/* 25 */
    "input_hi = 5.0125\n"				/* 26 */
    "[points]\n"					/* 27 */
    "p001 = 0, 0.0125, up\n"				/* 28 */
    "p002 = 25, 2.5125, up\n"				/* 29 */
    "p003 = 50, 5.0125, up\n"				/* 30 */
    "p004 = 25, 2.5130, down\n";			/* 31 */

static void
test_record_parse(void **state)
{
	struct util_err e;
	struct calib *c;
	double lo, hi, in;

	util_err_clear(&e);
	c = calib_parse(good_record, "t.cal", &e);
	if (c == NULL) {
		char b[600];

		print_error("%s\n", util_err_str(&e, b, sizeof b));
		fail();
	}
	assert_string_equal(calib_id(c), "lc50n-test");
	assert_string_equal(calib_quantity(c), "drag");
	assert_string_equal(calib_unit(c), "N");
	assert_string_equal(calib_date(c), "2026-12-01");
	assert_string_equal(calib_text(c), good_record);
	/* 2026-12-01T00:00Z: 20788 days after 1970-01-01 (56 years, 14 leap days, + 334) */
	close_rel(calib_time_s(c), 20788.0 * 86400.0, REL);
	/* -0.125 + 10 x */
	close_rel(calib_apply(c, 2.5125), 25.0, REL);
	close_rel(calib_u_b(c), 0.011, REL);
	calib_range(c, &lo, &hi);
	assert_true(lo == 0 && hi == 50);
	assert_int_equal(calib_invert(c, 25.0, &in), 0);
	close_rel(in, 2.5125, REL);
	assert_int_equal(calib_invert(c, 60.0, &in), 1);	/* extrapolated */
	close_rel(in, 6.0125, REL);
	in = 42;
	assert_int_equal(calib_invert(c, 1e6, &in), -1);
	assert_true(in == 42);
	calib_free(c);
}

/* text with line `line` (1-based) of src replaced by repl (NULL: deleted); malloc'd */
static char *
record_line_set(const char *src, int line, const char *repl)
{
	char *out = malloc(strlen(src) + (repl ? strlen(repl) : 0) + 2), *o = out;
	const char *p = src;
	int l = 1;

	assert_non_null(out);
	while (*p) {
		const char *nl = strchr(p, '\n');
		size_t len = (size_t)(nl - p) + 1;

		if (l == line) {
			if (repl != NULL)
				o += sprintf(o, "%s\n", repl);
		} else {
			memcpy(o, p, len);
			o += len;
		}
		p += len;
		l++;
	}
	*o = '\0';
	return out;
}

/* Replace line `line` (1-based) of good_record by `repl` (NULL: delete it). */
static char *
mutate(int line, const char *repl)
{
	return record_line_set(good_record, line, repl);
}

static void
expect_bad_record(int line, const char *repl, int want_line, const char *field)
{
	struct util_err e;
	char *t = mutate(line, repl);
	struct calib *c;

	util_err_clear(&e);
	c = calib_parse(t, "bad.cal", &e);
	if (c != NULL) {
		print_error("accepted line %d as '%s'\n", line, repl ? repl : "(deleted)");
		fail();
	}
	assert_string_equal(e.file, "bad.cal");
	assert_int_equal(e.line, want_line);
	assert_string_equal(e.field, field);
	free(t);
}

static void
test_record_malformed(void **state)
{
	expect_bad_record(13, "order = one", 13, "order");
	expect_bad_record(14, "coef = -0.125, 10x", 14, "coef");
	expect_bad_record(9, "date = 2026-02-30", 9, "date");
	expect_bad_record(8, "input = amps", 8, "input");
	expect_bad_record(3, "format = 2", 3, "format");
	expect_bad_record(3, "format = 0", 3, "format");
	expect_bad_record(7, "colour = blue", 7, "colour");
	expect_bad_record(18, "unit = N", 18, "unit");	/* [model] has no unit */
	expect_bad_record(6, "unit = kN", 7, "unit");	/* given twice: at the second */
	expect_bad_record(29, "p002 = 25, two", 29, "p002");
	/* a point is 'applied, input[, up|down]': not one number, not a fourth field, no other word */
	expect_bad_record(29, "p002 = 25", 29, "p002");
	expect_bad_record(29, "p002 = 25, 2.5125, up, 1", 29, "p002");
	expect_bad_record(29, "p002 = 25, 2.5125, sideways", 29, "p002");
	expect_bad_record(4, "id = ../evil", 4, "id");
	/*
	 * Whole-record problems: a contradiction names its key's line, a
	 * missing key its section's header ([model] is line 11; a deleted
	 * line before it would move it), a missing cov row the order.
	 */
	expect_bad_record(14, "coef = -0.125, 10, 0.1", 14, "coef");
	expect_bad_record(22, "u_k2 = 0.03", 22, "u_k2");
	expect_bad_record(21, NULL, 11, "u_b");
	expect_bad_record(16, NULL, 13, "cov");
	expect_bad_record(24, "range_hi = -1", 24, "range_hi");
	expect_bad_record(24, "range_hi = 0", 24, "range_hi");	/* = range_lo: no range */
	expect_bad_record(26, "input_hi = 0.0125", 26, "input_hi");	/* = input_lo */
	/* a negative figure is named as itself (each was named u_b, line 21) */
	expect_bad_record(18, "residual_sd = -0.01", 18, "residual_sd");
	expect_bad_record(19, "max_error = -0.02", 19, "max_error");
	/* a covariance row beyond order 5, and one beyond the record's order */
	expect_bad_record(16, "cov1 = -4e-6, 2e-6\ncov6 = 0, 0", 17, "cov6");
	expect_bad_record(16, "cov1 = -4e-6, 2e-6\ncov2 = 0, 0", 17, "cov2");
	expect_bad_record(4, NULL, 2, "id");
	expect_bad_record(11, NULL, 11, "kind");	/* no [model]: kind is unknown in [calibration] */
}

/* text refused naming bad.cal, want_line, field, and a message holding needle; text freed */
static void
expect_bad_text(char *text, int want_line, const char *field, const char *needle)
{
	struct util_err e;
	struct calib *c;

	util_err_clear(&e);
	c = calib_parse(text, "bad.cal", &e);
	if (c != NULL) {
		print_error("accepted:\n%s\n", text);
		fail();
	}
	assert_string_equal(e.file, "bad.cal");
	assert_int_equal(e.line, want_line);
	assert_string_equal(e.field, field);
	if (strstr(e.msg, needle) == NULL) {
		print_error("message '%s' lacks '%s'\n", e.msg, needle);
		fail();
	}
	free(text);
}

static void
expect_good_text(char *text)
{
	struct util_err e;
	struct calib *c;

	util_err_clear(&e);
	c = calib_parse(text, "good.cal", &e);
	if (c == NULL) {
		char b[600];

		print_error("refused: %s\n", util_err_str(&e, b, sizeof b));
		fail();
	}
	calib_free(c);
	free(text);
}

/*
 * The record's limits at both ends (towtank-calib(5), calib.c's fields):
 * an id of at most 63 characters of letters, digits, '.', '_', '-'; a date
 * from 1970-01-01 (the epoch, 0 s); a text field as long as its field holds
 * and refused one character longer (instrument and operator 63, quantity 31,
 * unit 15, note 159: the sizes in struct calib); a list of at most 6 numbers
 * (order 5) and never empty.
 */
static void
test_record_limits(void **state)
{
	static const struct { int line; const char *key; int max; } f[] = {
		{ 5, "instrument", 63 }, { 6, "quantity", 31 }, { 7, "unit", 15 },
		{ 10, "operator", 63 },
	};
	char id[80], line[200];
	double t = -1;
	size_t i;

	(void)state;
	memset(id, 'a', 63);
	id[63] = '\0';
	assert_int_equal(calib_id_ok(id), 1);
	strcat(id, "a");
	assert_int_equal(calib_id_ok(id), 0);
	assert_int_equal(calib_id_ok("lc_50n.v2-1"), 1);
	assert_int_equal(calib_date_parse("1970-01-01", &t), 0);
	assert_true(t == 0.0);
	assert_int_equal(calib_date_parse("1969-12-31", &t), -1);
	/*
	 * A calibration dated past 2038 on a 32-bit board (test_util's
	 * test_utc_past_2038 says why): 2040-01-01 is 25567 days on from
	 * 1970 (70 years of 365 days and the 17 leap days 1972..2036), times
	 * 86400 s.
	 */
	assert_int_equal(calib_date_parse("2040-01-01", &t), 0);
	assert_true(t == 2208988800.0);
	for (i = 0; i < UTIL_ARRAY_LEN(f); i++) {
		int n = snprintf(line, sizeof line, "%s = ", f[i].key);

		memset(line + n, 'x', (size_t)f[i].max);
		line[n + f[i].max] = '\0';
		expect_good_text(record_line_set(good_record, f[i].line, line));
		strcat(line, "x");
		snprintf(id, sizeof id, "longer than %d characters", f[i].max);
		expect_bad_text(record_line_set(good_record, f[i].line, line), f[i].line, f[i].key,
		    id);
	}
	/* note, an optional key: put in place of operator's line */
	memset(line, 'n', 159);
	line[159] = '\0';
	{
		char buf[220];

		snprintf(buf, sizeof buf, "note = %s", line);
		expect_good_text(record_line_set(good_record, 10, buf));
		snprintf(buf, sizeof buf, "note = %sn", line);
		expect_bad_text(record_line_set(good_record, 10, buf), 10, "note",
		    "longer than 159 characters");
	}
	expect_bad_text(record_line_set(good_record, 14, "coef = 1, 2, 3, 4, 5, 6, 7"), 14, "coef",
	    "more than 6 numbers");
	expect_bad_text(record_line_set(good_record, 14, "coef = "), 14, "coef", "empty list");
	expect_bad_text(record_line_set(good_record, 15, "cov0 = "), 15, "cov0", "empty list");
	/*
	 * u_k2 must be 2 u_b to 1e-6 u_b (calib.c; the writer's %.10g keeps it
	 * to 1e-10): u_b 0.011, so 0.022 + 5e-9 is taken and 0.022 + 2e-8 is not.
	 */
	expect_good_text(record_line_set(good_record, 22, "u_k2 = 0.022000005"));
	expect_bad_text(record_line_set(good_record, 22, "u_k2 = 0.02200002"), 22, "u_k2",
	    "is not 2 u_b");
	/* hysteresis n/a (no level loaded both ways) is not a number, not 0 */
	{
		struct util_err e;
		struct calib *c = calib_parse(good_record, "t.cal", &e);
		char *na = record_line_set(good_record, 20, "hysteresis = n/a");

		assert_non_null(c);
		assert_true(calib_hysteresis(c) == 0.03);
		calib_free(c);
		c = calib_parse(na, "t.cal", &e);
		assert_non_null(c);
		assert_true(isnan(calib_hysteresis(c)));
		calib_free(c);
		free(na);
	}
	/*
	 * [points], when given, holds order + 2 points at least (the fewest a
	 * fit takes): 3 of good_record's 4 are enough for its line, 2 are not,
	 * named at the section's line (27).
	 */
	expect_good_text(record_line_set(good_record, 31, NULL));
	{
		char *three = record_line_set(good_record, 31, NULL);

		expect_bad_text(record_line_set(three, 30, NULL), 27, "points",
		    "2 points cannot give an order 1 fit");
		free(three);
	}
}

/*
 * A covariance row's length is checked against the order wherever the
 * order line is: towtank-calib(5) says order + 1 numbers each, and a row
 * read before 'order' went unchecked, a short one leaving its missing
 * covariances 0 (u of a reading from cov0 = 1e-5 alone, not -4e-6 too).
 */
static void
test_record_cov_rows(void **state)
{
	char *t, *u;

	(void)state;
	/* order moved after the cov rows: line 13 deleted, so cov0 is line 14, cov1 15 */
	t = record_line_set(good_record, 13, NULL);
	u = record_line_set(t, 15, "cov1 = -4e-6, 2e-6\norder = 1");
	free(t);
	expect_good_text(u);
	t = record_line_set(good_record, 13, NULL);
	u = record_line_set(t, 15, "cov1 = -4e-6, 2e-6\norder = 1");
	free(t);
	t = record_line_set(u, 14, "cov0 = 1e-5");
	free(u);
	expect_bad_text(t, 14, "cov0", "1 number, order 1 needs 2");
	t = record_line_set(good_record, 13, NULL);
	u = record_line_set(t, 15, "cov1 = -4e-6, 2e-6, 0\norder = 1");
	free(t);
	expect_bad_text(u, 15, "cov1", "3 numbers, order 1 needs 2");
	/* with the order first, as tank calib fit writes it */
	expect_bad_text(record_line_set(good_record, 16, "cov1 = -4e-6"), 16, "cov1",
	    "1 number, order 1 needs 2");
	/*
	 * A row beyond the order is named itself, at its own line, with the
	 * order before the rows or after them (T57; it was "cov" at the order's
	 * line): cov2 of an order 1 record at line 17, then order moved after
	 * it (line 13 deleted: cov2 line 16, order 17).  Of two extra rows the
	 * lowest, whichever comes first in the file.
	 */
	expect_bad_text(record_line_set(good_record, 16, "cov1 = -4e-6, 2e-6\ncov2 = 0, 0"), 17,
	    "cov2", "order 1 has rows cov0..cov1");
	t = record_line_set(good_record, 13, NULL);
	u = record_line_set(t, 15, "cov1 = -4e-6, 2e-6\ncov2 = 0, 0\norder = 1");
	free(t);
	expect_bad_text(u, 16, "cov2", "order 1 has rows cov0..cov1");
	expect_bad_text(record_line_set(good_record, 16, "cov1 = -4e-6, 2e-6\ncov4 = 0, 0\n"
	    "cov3 = 0, 0"), 18, "cov3", "order 1 has rows cov0..cov1");
}

/*
 * A strongly curved record: value = 10 x - 1.5 x^2 fitted (exactly, order
 * 2) on inputs 0..3 V, where it rises monotonically to 16.5.  Within half a
 * span beyond (to 4.5 V) it turns back (peak 16.67 at 3.33 V), so a bracket
 * over the whole extended interval has no sign change for 16: the old
 * inversion said "no inverse" for a value inside the record's range.  By
 * hand: 1.5 x^2 - 10 x + 16 = 0 gives x = (10 - sqrt(100 - 96)) / 3 = 8/3.
 */
static void
test_invert_curved(void **state)
{
	static const double x[] = { 0, 0.5, 1, 1.5, 2, 2.5, 3 };
	double y[7], in = -1, lo, hi, v;
	struct calib_points pts;
	struct calib_fit_opts o = { 2, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	struct calib *c;
	char *text;
	int i;

	(void)state;
	for (i = 0; i < 7; i++)
		y[i] = 10 * x[i] - 1.5 * x[i] * x[i];
	set_points(&pts, x, y, NULL, 7);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	text = calib_record_format("curved", &pts, &f, "points.csv");
	assert_non_null(text);
	c = calib_parse(text, "curved.cal", &e);
	assert_non_null(c);
	assert_int_equal(calib_invert(c, 16.0, &in), 0);
	close_rel(in, 8.0 / 3.0, 1e-12);
	/* 1.5 x^2 - 10 x + 5.5 = 0: x = (10 - sqrt(67)) / 3 = 0.604882 */
	assert_int_equal(calib_invert(c, 5.5, &in), 0);
	close_rel(in, (10.0 - sqrt(67.0)) / 3.0, 1e-12);
	/* below the range, extrapolated on the low side: 10 x - 1.5 x^2 = -4 at x = -0.3798 */
	assert_int_equal(calib_invert(c, -4.0, &in), 1);
	close_rel(calib_apply(c, in), -4.0, 1e-12);
	assert_true(in < 0 && in > -1.5);
	calib_free(c);
	free(text);
	calib_points_free(&pts);
	/*
	 * Beyond the fitted inputs a record inverts up to half their span on
	 * either side (calib.h): 10 x + 1.5 x^2 fitted on 0..3 V gives 71.8838
	 * at 4.35 V (0.45 span above), inverted and said to be outside; 81.375
	 * at 4.65 V (0.55 span) is not.  The same for a line: good_record, -0.125
	 * + 10 x on 0.0125..5.0125 V, at 0.45 span below (-2.2375 V: -22.5 N)
	 * and above (7.2625 V: 72.5 N), and not at 0.55 span (-27.5 N).
	 */
	for (i = 0; i < 7; i++)
		y[i] = 10 * x[i] + 1.5 * x[i] * x[i];
	set_points(&pts, x, y, NULL, 7);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	text = calib_record_format("convex", &pts, &f, "points.csv");
	assert_non_null(text);
	c = calib_parse(text, "convex.cal", &e);
	assert_non_null(c);
	assert_int_equal(calib_invert(c, 43.5 + 1.5 * 4.35 * 4.35, &in), 1);
	close_rel(in, 4.35, 1e-12);
	assert_int_equal(calib_invert(c, 46.5 + 1.5 * 4.65 * 4.65, &in), -1);
	assert_int_equal(calib_invert(c, -13.5 + 1.5 * 1.35 * 1.35, &in), 1);
	close_rel(in, -1.35, 1e-12);
	/*
	 * A value the record gives exactly at an end of its inputs is that end
	 * (a bracket with a root at its end, which Brent is not asked for), the
	 * input itself.  Inside or outside is the record's valid range, the
	 * applied values 0..43.5 N, against which the fitted curve's value at
	 * 3 V falls an ulp or two either way: the fit's last bits are the
	 * machine's (GSL's own build, FMA on s390x, x87 on i386).  On x86_64
	 * it fell at or below 43.5, and a test that said 0 there failed on
	 * s390x and i386 (scripts/foreign-arch).
	 */
	calib_range(c, &lo, &hi);
	v = calib_apply(c, 3.0);
	assert_int_equal(calib_invert(c, v, &in), v <= hi ? 0 : 1);
	assert_true(in == 3.0);
	v = calib_apply(c, 0.0);
	assert_int_equal(calib_invert(c, v, &in), v >= lo ? 0 : 1);
	assert_true(in == 0.0);
	/* no number has no inverse, said, *input untouched (NaN went through as 'outside') */
	in = 42;
	assert_int_equal(calib_invert(c, NAN, &in), -1);
	assert_int_equal(calib_invert(c, INFINITY, &in), -1);
	assert_true(in == 42);
	calib_free(c);
	free(text);
	calib_points_free(&pts);
	c = calib_parse(good_record, "t.cal", &e);
	assert_non_null(c);
	assert_int_equal(calib_invert(c, -22.5, &in), 1);
	close_rel(in, -2.2375, 1e-12);
	assert_int_equal(calib_invert(c, 72.5, &in), 1);
	close_rel(in, 7.2625, 1e-12);
	assert_int_equal(calib_invert(c, -27.5, &in), -1);
	in = 42;
	assert_int_equal(calib_invert(c, NAN, &in), -1);
	assert_int_equal(calib_invert(c, -INFINITY, &in), -1);
	assert_true(in == 42);
	calib_free(c);
}

static void
test_record_roundtrip(void **state)
{
	static const double x[] = { -5.00397, -3.35863, -1.68773, -0.00412, 1.67976, 3.35062,
		4.99622, 4.99629, 3.35164, 1.67957, -0.00349, -1.68704, -3.35817, -5.00366 };
	static const double y[] = { -15, -10, -5, 0, 5, 10, 15, 15, 10, 5, 0, -5, -10, -15 };
	struct calib_points pts;
	struct calib_fit_opts o = { 3, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	struct calib *c;
	char *text;
	double in;
	int i;

	set_points(&pts, x, y, NULL, 14);
	strcpy(pts.quantity, "trim");
	strcpy(pts.unit, "deg");
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	text = calib_record_format("incl-t", &pts, &f, "points.csv");
	assert_non_null(text);
	c = calib_parse(text, "rt.cal", &e);
	assert_non_null(c);
	assert_int_equal(calib_order(c), 3);
	for (i = 0; i <= 3; i++)	/* written with 15 significant digits */
		close_rel(calib_coef(c)[i], f.coef[i], 1e-14);
	close_rel(calib_u_b(c), f.u_b, 1e-9);
	/* inversion of the cubic by root finding, inside and just outside the range */
	assert_int_equal(calib_invert(c, 7.5, &in), 0);
	close_rel(calib_apply(c, in), 7.5, 1e-12);
	assert_int_equal(calib_invert(c, -16.0, &in), 1);
	close_rel(calib_apply(c, in), -16.0, 1e-12);
	calib_free(c);
	free(text);
	calib_points_free(&pts);
}

static void
expect_bad_points(const char *text, int line, const char *field, const char *needle)
{
	struct calib_points pts;
	struct util_err e;

	util_err_clear(&e);
	assert_int_equal(calib_points_parse(&pts, text, "p.csv", &e), -1);
	assert_string_equal(e.file, "p.csv");
	assert_int_equal(e.line, line);
	assert_string_equal(e.field, field);
	if (strstr(e.msg, needle) == NULL) {
		print_error("message '%s' lacks '%s'\n", e.msg, needle);
		fail();
	}
}

static void
test_points_parse(void **state)
{
	struct calib_points pts;
	struct util_err e;
	static const char ok[] =
	    "# instrument = lc50n\n# quantity = drag\n# unit = N\n# input = volts\n"
	    "# a plain comment\n\napplied,input,direction\n0, 0.0125, up\n10,1.0125,down\n"
	    "20,2.0125,\n";

	util_err_clear(&e);
	assert_int_equal(calib_points_parse(&pts, ok, "p.csv", &e), 0);
	assert_int_equal((int)pts.n, 3);
	assert_string_equal(pts.quantity, "drag");
	assert_true(pts.p[1].dir == CALIB_DIR_DOWN && pts.p[2].dir == CALIB_DIR_NONE);
	assert_int_equal(pts.p[2].line, 10);
	assert_true(pts.p[0].input == 0.0125);
	calib_points_free(&pts);
	/*
	 * The header comments are those before the header row (README calib):
	 * a '# unit = kN' among the points is the operator's note, neither the
	 * unit nor a unit given twice.
	 */
	assert_int_equal(calib_points_parse(&pts, "# unit = N\napplied,input\n0,0\n"
	    "# unit = kN\n1,1\n", "p.csv", &e), 0);
	assert_string_equal(pts.unit, "N");
	assert_int_equal((int)pts.n, 2);
	calib_points_free(&pts);
	assert_int_equal(calib_points_parse(&pts, "applied,input\n0,0\n# quantity = drag\n1,1\n",
	    "p.csv", &e), 0);
	assert_string_equal(pts.quantity, "");
	calib_points_free(&pts);

	expect_bad_points("applied,input\n0,0.1\n1,0.2x\n", 3, "input", "not a number");
	expect_bad_points("applied,input\n0,0.1\nten,0.2\n", 3, "applied", "not a number");
	expect_bad_points("applied,input,direction\n0,0.1,up\n1,0.2,sideways\n", 3,
	    "direction", "sideways");
	expect_bad_points("load,volts\n0,0.1\n", 1, "applied", "must be 'applied'");
	expect_bad_points("applied,input\n0,0.1\n1,0.2,up\n", 3, "", "3 fields");
	expect_bad_points("applied,input,direction\n0,0.1,up\n1,0.2,up,,,,,\n", 3, "", "8 fields");
	/* fewer fields than the header too (README: more or fewer is refused) */
	expect_bad_points("applied,input,direction\n0,0.1,up\n1,0.2\n", 3, "",
	    "2 fields, the header has 3");
	expect_bad_points("# unit = N\n# input = amps\napplied,input\n", 2, "input", "amps");
	expect_bad_points("applied,input\n", 1, "", "no points");
}

/*
 * A points file as a spreadsheet's "CSV UTF-8" export writes it: a BOM,
 * CRLF, every field quoted (RFC 4180 2.5), a line break inside a quoted
 * field (2.6), trailing blanks.  The same points as written plainly.
 */
static void
test_points_spreadsheet_export(void **state)
{
	struct calib_points pts;
	struct util_err e;
	static const char text[] =
	    "\xef\xbb\xbf# quantity = drag\r\n# unit = N\r\n"
	    "\"applied\",\"input\",\"direction\"\r\n"
	    "\"0\",\"0.0125\",\"up\"\r\n\"10\", \"1.0125\" ,\"down\"\r\n"
	    "\"20\",\"2.0125\r\n\",\"\"\r\n30,3.0125,up\r\n";

	util_err_clear(&e);
	if (calib_points_parse(&pts, text, "p.csv", &e) != 0)
		fail_msg("%s:%d: %s: %s", e.file, e.line, e.field, e.msg);
	assert_int_equal((int)pts.n, 4);
	assert_string_equal(pts.quantity, "drag");
	assert_string_equal(pts.unit, "N");
	assert_true(pts.p[1].applied == 10.0 && pts.p[1].input == 1.0125);
	assert_true(pts.p[1].dir == CALIB_DIR_DOWN && pts.p[2].dir == CALIB_DIR_NONE);
	/* a point's line is where its record starts; the next one is two lines on */
	assert_int_equal(pts.p[2].line, 6);
	assert_int_equal(pts.p[3].line, 8);
	calib_points_free(&pts);
}

/*
 * A spreadsheet that opened and saved the file pads every row to its
 * widest with ',' and may leave rows of empty cells: the padding is no
 * part of a unit ("N,," would go into the record) and an empty row is no
 * point.
 */
static void
test_points_spreadsheet_padding(void **state)
{
	struct calib_points pts;
	struct util_err e;
	static const char text[] =
	    "# quantity = drag,,\n# unit = N , ,\n# note = a, b,,\n#\napplied,input,direction\n"
	    "0,0.0125,up\n,,\n10,1.0125,down\n , ,\n20,2.0125,\n,,\n";

	util_err_clear(&e);
	if (calib_points_parse(&pts, text, "p.csv", &e) != 0)
		fail_msg("%s:%d: %s: %s", e.file, e.line, e.field, e.msg);
	assert_int_equal((int)pts.n, 3);
	assert_string_equal(pts.quantity, "drag");
	assert_string_equal(pts.unit, "N");
	assert_string_equal(pts.note, "a, b");
	assert_int_equal(pts.p[2].line, 10);
	calib_points_free(&pts);
}

/* A line has no length limit (the reader had one of 511 characters): a long comment is a comment. */
static void
test_points_long_comment(void **state)
{
	struct calib_points pts;
	struct util_err e;
	char text[1024];

	snprintf(text, sizeof text, "#%0600d\napplied,input\n0,0.1\n1,0.2\n", 0);
	util_err_clear(&e);
	if (calib_points_parse(&pts, text, "p.csv", &e) != 0)
		fail_msg("%s:%d: %s: %s", e.file, e.line, e.field, e.msg);
	assert_int_equal((int)pts.n, 2);
	assert_int_equal(pts.p[1].line, 4);
	calib_points_free(&pts);
}

/*
 * A decimal-comma locale's export: "0,5" quoted in a comma-separated
 * file, or ';' between fields.  towtank reads numbers in the C locale
 * ('.'); both are refused and said to be what they are, never read as
 * 0 or as two fields.
 */
static void
test_points_decimal_comma(void **state)
{
	expect_bad_points("applied,input\n0,\"0,0125\"\n", 2, "input", "decimal comma");
	expect_bad_points("applied,input\n\"1,5\",0.2\n", 2, "applied", "decimal comma");
	expect_bad_points("applied;input;direction\n0;0,0125;up\n", 1, "", "not ';'");
}

/* A '#' that is not the line's first character is no comment (it was taken as one): said so. */
static void
test_points_indented_comment(void **state)
{
	expect_bad_points("  # unit = N\napplied,input\n0,0.1\n", 1, "", "'#' starts a comment");
	expect_bad_points("applied,input\n0,0.1\n\t# x\n", 3, "", "'#' starts a comment");
}

/*
 * comedi's own calibration file format, read by libcomedi.  Reference:
 * volts = 0.0025 + 3.125e-4 (raw - 32768) + 1e-10 (raw - 32768)^2; for
 * raw 40000, raw - 32768 = 7232, 7232^2 = 52301824, so volts = 0.0025 +
 * 2.26 + 0.0052301824 = 2.2677301824 (by hand).
 */
static const char comedi_file[] =
    "{\n"
    "\tdriver_name => \"ni_pcimio\",\n"
    "\tboard_name => \"pci-6221\",\n"
    "\tcalibrations => [\n"
    "\t\t{\n"
    "\t\t\tsubdevice => 0,\n"
    "\t\t\tchannels => [],\n"
    "\t\t\tranges => [ 0, ],\n"
    "\t\t\tarefs => [],\n"
    "\t\t\tcaldacs => [],\n"
    "\t\t\tsoftcal_to_phys => {\n"
    "\t\t\t\texpansion_origin => 32768,\n"
    "\t\t\t\tcoefficients => [ 0.0025, 0.0003125, 1.0e-10, ],\n"
    "\t\t\t},\n"
    "\t\t},\n"
    "\t]\n"
    "}\n";

static void
write_tmp(char *path, const char *text)
{
	int fd = mkstemp(path);
	FILE *f;

	assert_true(fd >= 0);
	f = fdopen(fd, "w");
	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

/*
 * calib_poly_eval is Horner from the top coefficient, v = v x + c[i],
 * for every order a converter holds (0..5, CALIB_CONV_MAX_ORDER): equal
 * to the bit to the nesting written out by hand here, and a softcal
 * converter's volts are that same evaluation at raw - origin.  The sum of
 * c[i] x^i rounds differently for these numbers (checked below at order
 * 5), so an evaluation in another order fails this.  Exact equality, no
 * tolerance: the same operations in the same order give the same bits.
 */
static void
test_poly_eval_horner(void **state)
{
	static const double c[6] = { 1.0 / 3, -2.0 / 7, 5.0 / 11, -3.0 / 13, 7.0 / 17, -1.0 / 19 };
	static const double xs[] = { 0.1, -1.7, 3.3e-3 };
	struct calib_conv cv;
	struct util_err e;
	size_t k;

	(void)state;
	for (k = 0; k < sizeof xs / sizeof xs[0]; k++) {
		double x = xs[k], want[6], sum = 0.0, p = 1.0;
		int n;

		want[0] = c[0];
		want[1] = c[1] * x + c[0];
		want[2] = (c[2] * x + c[1]) * x + c[0];
		want[3] = ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
		want[4] = (((c[4] * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
		want[5] = ((((c[5] * x + c[4]) * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
		for (n = 0; n <= 5; n++)
			assert_true(calib_poly_eval(c, n, x) == want[n]);
		for (n = 0; n <= 5; n++, p *= x)
			sum += c[n] * p;
		assert_true(sum != want[5]);	/* the numbers tell the two orders apart */
	}
	/* a converter: volts = poly(raw - origin), the origin taken off first */
	util_err_clear(&e);
	assert_int_equal(calib_conv_parse(&cv, "poly:32767.5:0.3333333333333333,"
	    "-0.2857142857142857,0.45454545454545453,-0.23076923076923078,"
	    "0.41176470588235292,-0.052631578947368418", -10, 10, 65535, &e), 0);
	assert_int_equal(cv.order, 5);
	assert_true(calib_conv_to_volts(&cv, 32767.6) ==
	    calib_poly_eval(cv.coef, 5, 32767.6 - 32767.5));
	assert_true(calib_conv_to_volts(&cv, 40000) == calib_poly_eval(cv.coef, 5, 40000 - 32767.5));
}

static void
test_comedi_softcal(void **state)
{
	char path[] = "/tmp/towtank-comedi-XXXXXX", bad[] = "/tmp/towtank-comedi-XXXXXX";
	struct calib_conv c, c2;
	struct util_err e;
	char text[256];

	write_tmp(path, comedi_file);
	util_err_clear(&e);
	assert_int_equal(calib_conv_from_comedi_file(&c, path, 0, 3, 0, -10, 10, 65535, &e), 0);
	assert_int_equal(c.kind, CALIB_CONV_POLY);
	assert_int_equal(c.order, 2);
	close_rel(calib_conv_to_volts(&c, 40000), 2.2677301824, REL);
	close_rel(calib_conv_to_volts(&c, 32768), 0.0025, REL);
	/* stored as text with the channel and read back identically */
	assert_int_equal(calib_conv_format(&c, text, sizeof text), 0);
	assert_int_equal(calib_conv_parse(&c2, text, -10, 10, 65535, &e), 0);
	assert_true(calib_conv_to_volts(&c2, 40000) == calib_conv_to_volts(&c, 40000));
	/* the inverse gives back the count */
	assert_int_equal((int)calib_conv_from_volts(&c, 2.2677301824), 40000);
	/* no setting for range 1 */
	assert_int_equal(calib_conv_from_comedi_file(&c2, path, 0, 3, 1, -5, 5, 65535, &e), -1);
	assert_string_equal(e.file, path);
	assert_non_null(strstr(e.msg, "range 1"));
	/* not comedi's format at all */
	write_tmp(bad, "{ driver_name => \"x\", calibrations => [ { subdevice => } ] }\n");
	assert_int_equal(calib_conv_from_comedi_file(&c2, bad, 0, 0, 0, -5, 5, 65535, &e), -1);
	assert_string_equal(e.file, bad);
	unlink(path);
	unlink(bad);
}

static void
test_conv_linear(void **state)
{
	struct calib_conv c;
	struct util_err e;

	calib_conv_linear(&c, -10, 10, 65535);
	close_rel(calib_conv_to_volts(&c, 0), -10, REL);
	close_rel(calib_conv_to_volts(&c, 65535), 10, REL);
	/* -10 + 32768 * 20 / 65535 = 1.52590218967e-4 V (one half LSB above 0) */
	close_rel(calib_conv_to_volts(&c, 32768), 20.0 / 65535 / 2, 1e-9);
	/* 0 V is count 32767.5: rounds half away from zero */
	assert_int_equal((int)calib_conv_from_volts(&c, 0.0), 32768);
	assert_int_equal((int)calib_conv_from_volts(&c, -12.0), 0);
	assert_int_equal((int)calib_conv_from_volts(&c, 12.0), 65535);
	/* the inverse of the range map: 0 V is 32767.5 counts, +10 V is 65535, -5 V is 16383.75 */
	{
		double x;

		assert_int_equal(calib_conv_volts_to_counts(&c, 0.0, &x), 0);
		close_rel(x, 32767.5, REL);
		assert_int_equal(calib_conv_volts_to_counts(&c, 10.0, &x), 0);
		close_rel(x, 65535, REL);
		assert_int_equal(calib_conv_volts_to_counts(&c, -5.0, &x), 0);
		close_rel(x, 16383.75, REL);
	}
	util_err_clear(&e);
	assert_int_equal(calib_conv_parse(&c, "linear", -5, 5, 4095, &e), 0);
	assert_int_equal(calib_conv_parse(&c, "poly:1:2,x", -5, 5, 4095, &e), -1);
	assert_string_equal(e.field, "converter");
	assert_int_equal(calib_conv_parse(&c, "cubic", -5, 5, 4095, &e), -1);
}

/*
 * channels.converter with an empty coefficient field: the old parser
 * (strtok_r) read "0.5,,0.001" as the line 0.5 + 0.001 (raw - origin),
 * so a damaged converter silently changed every value of the channel.
 */
static void
test_conv_empty_field(void **state)
{
	static const char *const bad[] = {
		"poly:0:0.5,,0.001", "poly:0:0.5,0.001,", "poly:0:,0.5,0.001", "poly:0:0.5, ,0.001",
		"poly:0:",
	};
	struct calib_conv c, c2;
	struct util_err e;
	size_t i;

	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		memset(&c, 0x55, sizeof c);
		util_err_clear(&e);
		if (calib_conv_parse(&c, bad[i], -10, 10, 65535, &e) != -1 ||
		    strcmp(e.field, "converter") != 0 ||
		    (strstr(e.msg, "empty") == NULL && strstr(e.msg, "no coefficients") == NULL)) {
			print_error("'%s' accepted or wrong message: %s\n", bad[i], e.msg);
			fail();
		}
		assert_int_equal(((unsigned char *)&c)[0], 0x55);	/* untouched */
	}
	/* what tankd writes still parses: three coefficients, in order */
	assert_int_equal(calib_conv_parse(&c, "poly:32768.5:0.5,0.0003, 1e-12", -10, 10, 65535,
	    &e), 0);
	assert_int_equal(c.order, 2);
	close_rel(c.coef[0], 0.5, REL);
	close_rel(c.coef[1], 0.0003, REL);
	close_rel(c.coef[2], 1e-12, REL);
	/* 1000.5 counts above the origin: 0.5 + 0.30015 + 1.001e-6 V */
	close_rel(calib_conv_to_volts(&c, 33769.0), 0.5 + 0.0003 * 1000.5 + 1e-12 * 1000.5 * 1000.5,
	    REL);
	assert_int_equal(calib_conv_parse(&c2, "poly:0:1", -10, 10, 65535, &e), 0);
	assert_int_equal(c2.order, 0);
}

/* counts -> volts -> newtons -> minus the at-rest zero, by hand */
static void
test_chain(void **state)
{
	struct util_err e;
	struct calib *cal;
	struct calib_conv conv;
	struct calib_chain ch;
	double v;

	util_err_clear(&e);
	cal = calib_parse(good_record, "t.cal", &e);
	assert_non_null(cal);
	calib_conv_linear(&conv, -10, 10, 65535);
	calib_chain_init(&ch, &conv, cal, 1, 0.0625);
	/* raw 40000: v = -10 + 40000 * 20 / 65535 = 2.20721751735...; F = -0.125 + 10 v;
	 * zero: -0.125 + 0.625 = 0.5 N; value = 10 v - 0.625 */
	v = -10.0 + 40000.0 * 20.0 / 65535.0;
	close_rel(calib_chain_reading(&ch, 40000), -0.125 + 10 * v, 1e-12);
	close_rel(calib_chain_value(&ch, 40000), 10 * v - 0.625, 1e-12);
	/* no zero: nothing subtracted */
	calib_chain_init(&ch, &conv, cal, 0, 0.0);
	close_rel(calib_chain_value(&ch, 40000), -0.125 + 10 * v, 1e-12);
	/* no calibration: volts */
	calib_chain_init(&ch, &conv, NULL, 0, 0.0);
	close_rel(calib_chain_value(&ch, 40000), v, 1e-12);
	calib_free(cal);
}

static void
test_check(void **state)
{
	struct util_err e;
	struct calib *c;
	char msg[512];
	double t0;

	util_err_clear(&e);
	c = calib_parse(good_record, "t.cal", &e);
	assert_non_null(c);
	t0 = calib_time_s(c);
	assert_int_equal(calib_check(c, t0 + 3 * 86400, 7, 0, 40, msg, sizeof msg), 0);
	assert_int_equal(calib_check(c, t0 + 8 * 86400, 7, 0, 40, msg, sizeof msg),
	    CALIB_WARN_OLD);
	assert_non_null(strstr(msg, "8.0 days"));
	/* older than the limit warns (README calib, Warnings): 7 days exactly does not, 1 s more does */
	assert_int_equal(calib_check(c, t0 + 7 * 86400, 7, 0, 40, msg, sizeof msg), 0);
	assert_int_equal(calib_check(c, t0 + 7 * 86400 + 1, 7, 0, 40, msg, sizeof msg),
	    CALIB_WARN_OLD);
	assert_non_null(strstr(msg, "7.0 days old"));
	/* the age in days of 86400 s: 12 h is 0.5 of them */
	assert_int_equal(calib_check(c, t0 + 7.5 * 86400, 7, 0, 40, msg, sizeof msg),
	    CALIB_WARN_OLD);
	assert_non_null(strstr(msg, "7.5 days old"));
	assert_int_equal(calib_check(c, t0 + 8 * 86400, 0, NAN, NAN, msg, sizeof msg), 0);
	/* tolerance 1 % of 50 N + 0.022 N = 0.522 N */
	assert_int_equal(calib_check(c, t0, 7, -0.5, 50.5, msg, sizeof msg), 0);
	assert_int_equal(calib_check(c, t0, 7, -0.6, 20, msg, sizeof msg), CALIB_WARN_RANGE);
	/* either side of 0.522 N at both edges: the 2 u_b (U, k = 2) is in it, not u_b alone */
	assert_int_equal(calib_check(c, t0, 7, -0.517, 50.517, msg, sizeof msg), 0);
	assert_int_equal(calib_check(c, t0, 7, -0.527, 20, msg, sizeof msg), CALIB_WARN_RANGE);
	assert_int_equal(calib_check(c, t0, 7, 0, 50.527, msg, sizeof msg), CALIB_WARN_RANGE);
	assert_int_equal(calib_check(c, t0 + 30 * 86400, 7, 0, 55, msg, sizeof msg),
	    CALIB_WARN_OLD | CALIB_WARN_RANGE);
	/*
	 * The text is tankd's stored calibration event's detail and tank calib
	 * check's line: sentences one blank apart, no blank at the end (each
	 * ended in ". ", kept in events.detail).
	 */
	assert_non_null(strstr(msg, "more than 7 days. readings 0..55 N"));
	assert_int_equal(msg[strlen(msg) - 1], '.');
	assert_int_equal(calib_check(c, t0 + 8 * 86400, 7, 0, 40, msg, sizeof msg),
	    CALIB_WARN_OLD);
	assert_int_equal(msg[strlen(msg) - 1], '.');
	assert_int_equal(calib_check(c, t0, 7, -0.6, 20, msg, sizeof msg), CALIB_WARN_RANGE);
	assert_int_equal(strncmp(msg, "readings ", 9), 0);
	assert_int_equal(msg[strlen(msg) - 1], '.');
	calib_free(c);
}

/*
 * Points that are each finite but overflow the fit's sums (the fuzzer's
 * case: the lc50n points with one applied value typed 01e308, line 22).
 * The old code returned 0 with coef = inf, since a NaN slope and a NaN
 * residual pass the monotonic and limit tests; the fault must be named
 * in the points file, at that line.
 */
static void
test_fit_nonfinite(void **state)
{
	static const char overflow[] =
	    "# instrument = lc50n\n"
	    "# quantity = drag\n"
	    "# unit = N\n"
	    "# input = volts\n"
	    "# date = 2026-12-12\n"
	    "# operator = demo lab\n"
	    "# note = dead weights 0-5.1 kg loading and unloading, g = 9.80665\n"
	    "applied,input,direction\n"
	    "0,0.01226,up\n"
	    "4.903325,0.50248,up\n"
	    "9.80665,0.99239,up\n"
	    "19.6133,1.97271,up\n"
	    "29.41995,2.95274,up\n"
	    "39.2266,3.93462,up\n"
	    "50.01391,5.01412,up\n"
	    "50.01391,5.01402,down\n"
	    "39.2266,3.93550,down\n"
	    "29.41995,2.95547,down\n"
	    "19.6133,1.97516,down\n"
	    "9.80665,0.99398,down\n"
	    "4.903325,0.50323,down\n"
	    "01e308,0.01247,down\n";
	struct calib_points pts;
	struct calib_fit_opts o = { 1, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	static const double x[] = { 0, 1, 2, 3, 1e160, 5 }, y[] = { 0, 1, 2, 3, 4, 5 };
	int order;

	util_err_clear(&e);
	assert_int_equal(calib_points_parse(&pts, overflow, "nan-1.csv", &e), 0);
	for (order = 1; order <= 2; order++) {
		o.order = order;
		memset(&f, 0x55, sizeof f);
		util_err_clear(&e);
		assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
		if (strcmp(e.file, "nan-1.csv") != 0 || e.line != 22 ||
		    strstr(e.msg, "non-finite") == NULL || strcmp(e.field, "applied") != 0) {
			print_error("order %d: %s:%d: %s: %s\n", order, e.file, e.line, e.field,
			    e.msg);
			fail();
		}
		assert_int_equal(((unsigned char *)&f)[0], 0x55);
	}
	calib_points_free(&pts);
	/* an input whose square overflows, in an order 2 design (line 6 of the points) */
	expect_refusal(x, y, 6, 2, 10.0, "overflows", 6);
	/*
	 * inputs of +-1.7e308 at order 1: the solver's rcond is NaN, which was
	 * refused as "inputs too close together"; the overflow is said, at the
	 * largest input's line (R26)
	 */
	{
		static const double xb[] = { -1.7e308, 0, 1.7e308, 1.75e308 }, yb[] = { 0, 1, 2, 3 };

		expect_refusal(xb, yb, 4, 1, 10.0, "reciprocal condition number came out non-finite", 5);
	}
}

/*
 * A fit whose numbers are finite but one is below the least double (the
 * fuzzer's case: inputs 1e70 .. 8e70, order 4, a covariance of 5.1e-310):
 * the record printed it and calib_parse refused it as no number (strtod's
 * underflow), so tank calib fit wrote a record it could not read back.
 * The fit is refused, naming the points file and the figure, the output
 * untouched; the same points at order 1 (covariances near 1e-170) are
 * fitted and their record reads back.
 */
static void
test_fit_unwritable(void **state)
{
	static const char big[] =
	    "applied,input,direction\n"
	    "0,1e70,up\n1,2e70,up\n2,3e70,up\n3,4e70,up\n"
	    "4,5e70,up\n5,6e70,up\n6,7e70,up\n7,8e70,up\n";
	struct calib_points pts;
	struct calib_fit_opts o = { 4, 0, 0 };
	struct calib_fit f;
	struct util_err e;
	struct calib *c;
	char *rec;

	(void)state;
	util_err_clear(&e);
	assert_int_equal(calib_points_parse(&pts, big, "big.csv", &e), 0);
	snprintf(pts.instrument, sizeof pts.instrument, "big");
	snprintf(pts.quantity, sizeof pts.quantity, "drag");
	snprintf(pts.unit, sizeof pts.unit, "N");
	snprintf(pts.date, sizeof pts.date, "2026-12-15");
	memset(&f, 0x55, sizeof f);
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), -1);
	if (strcmp(e.file, "big.csv") != 0 || e.line != 0 ||
	    strstr(e.msg, "covariance") == NULL || strstr(e.msg, "cannot keep") == NULL) {
		print_error("%s:%d: %s: %s\n", e.file, e.line, e.field, e.msg);
		fail();
	}
	assert_int_equal(((unsigned char *)&f)[0], 0x55);
	o.order = 1;
	util_err_clear(&e);
	assert_int_equal(calib_fit_points(&pts, &o, &f, &e), 0);
	assert_non_null(rec = calib_record_format("big-1", &pts, &f, "big.csv"));
	util_err_clear(&e);
	c = calib_parse(rec, "big-1.cal", &e);
	if (c == NULL) {
		print_error("%s:%d: %s: %s\n", e.file, e.line, e.field, e.msg);
		fail();
	}
	calib_free(c);
	free(rec);
	calib_points_free(&pts);
}

/*
 * calib_u_value on the example records (calib.md #3): a zero-subtracted
 * value at the top input, zero at the demo's at-rest input.  References:
 * the same formula in numpy from the points files (lstsq line, C = s^2
 * (X'X)^-1; 0.0110354 N and 0.00268736 m/s), and the reviewer's Monte
 * Carlo of 40 000 refits with noise s (sd of f(x) - f(x0): 0.00674 N and
 * 0.00179 m/s, standard error 0.35 %, so 1.5 % is about 4 sigma).  The
 * record keeps cov to 15 digits and s to 10: 1e-4 relative to numpy.
 */
static void
test_u_value(void **state)
{
	static const struct {
		const char *id;
		double x0, u_numpy, curve_mc;
	} rec[] = {
		{ "lc50n-2026-12-12", 0.0124, 0.0110354, 0.00674 },
		{ "speed6-2026-12-12", 0.0070, 0.00268736, 0.00179 },
	};
	const char *top = getenv("TOP");
	char dir[512];
	struct util_err e;
	size_t i;

	snprintf(dir, sizeof dir, "%s/calib", top ? top : ".");
	for (i = 0; i < sizeof rec / sizeof rec[0]; i++) {
		struct calib *c;
		double lo, hi, u, s, curve;

		util_err_clear(&e);
		c = calib_find(dir, rec[i].id, &e);
		assert_non_null(c);
		calib_input_range(c, &lo, &hi);
		s = calib_residual_sd(c);
		u = calib_u_value(c, hi, rec[i].x0);
		close_rel(u, rec[i].u_numpy, 1e-4);
		curve = sqrt(u * u - s * s);
		close_rel(curve, rec[i].curve_mc, 0.015);
		/* above u_b there, as the review found: 11-16 % */
		assert_true(u > 1.10 * calib_u_b(c) && u < 1.20 * calib_u_b(c));
		/* at the zero itself nothing of the curve is left */
		close_rel(calib_u_value(c, rec[i].x0, rec[i].x0), s, 1e-12);
		/* no zero: one reading, whose worst end is u_b for a line */
		close_rel(fmax(calib_u_value(c, lo, NAN), calib_u_value(c, hi, NAN)), calib_u_b(c),
		    1e-9);
		assert_true(isnan(calib_u_value(c, NAN, 0.0)));
		assert_true(isnan(calib_u_value(c, 1.0, INFINITY)));
		calib_free(c);
	}
}

/*
 * calib_unit_to_inside's three answers (calib.h): 0 with the exact
 * conversion for a unit of its table (1 mm = 0.001 m, 1 cm = 0.01 m, K
 * with origin 273.15: the definitions), -1 for a quantity it converts in
 * a unit it does not know (heave in inches, drag in stone: the sim warns,
 * the report names the accepted units), 1 for another quantity, kept in
 * its own unit (factor 1, origin 0).
 */
static void
test_unit_to_inside(void **state)
{
	double f, o;
	const char *in;

	(void)state;
	assert_int_equal(calib_unit_to_inside("heave", "mm", &f, &o, &in), 0);
	close_rel(f, 0.001, REL);
	assert_true(o == 0.0);
	assert_string_equal(in, "m");
	assert_int_equal(calib_unit_to_inside("heave", "cm", &f, &o, &in), 0);
	close_rel(f, 0.01, REL);
	assert_int_equal(calib_unit_to_inside("temperature", "K", &f, &o, &in), 0);
	assert_true(f == 1.0 && o == 273.15);
	assert_string_equal(in, "C");
	/*
	 * Every unit of the table against its definition (NIST SP 811, B.8 and
	 * 4.2.1.1): kgf = 9.80665 N (g_n, CGPM 1901), lbf = 0.45359237 kg x g_n,
	 * kn = 1852 m / 3600 s, km/h = 1/3.6 m/s, rad = 180/pi deg, t/C = T/K -
	 * 273.15 = (t/F - 32) 5/9: factor and the unit's reading at 0 inside.
	 */
	{
		static const struct { const char *q, *u; double factor, origin; } defs[] = {
			{ "drag", "N", 1, 0 }, { "drag", "kgf", 9.80665, 0 },
			{ "drag", "lbf", 0.45359237 * 9.80665, 0 },
			{ "speed", "m/s", 1, 0 }, { "speed", "km/h", 1 / 3.6, 0 },
			{ "speed", "kn", 1852.0 / 3600, 0 }, { "speed", "cm/s", 0.01, 0 },
			{ "speed", "mm/s", 0.001, 0 }, { "trim", "deg", 1, 0 },
			{ "trim", "rad", 180 / M_PI, 0 }, { "temperature", "C", 1, 0 },
			{ "temperature", "degC", 1, 0 }, { "temperature", "K", 1, 273.15 },
			{ "temperature", "degF", 5.0 / 9, 32 }, { "temperature", "deg F", 5.0 / 9, 32 },
			{ "temperature", "F", 5.0 / 9, 32 }, { "heave", "m", 1, 0 },
		};
		size_t k;

		for (k = 0; k < sizeof defs / sizeof defs[0]; k++) {
			assert_int_equal(calib_unit_to_inside(defs[k].q, defs[k].u, &f, &o, &in), 0);
			if (fabs(f / defs[k].factor - 1) > 1e-15 || o != defs[k].origin)
				fail_msg("%s in %s: factor %.17g origin %g, defined %.17g and %g",
				    defs[k].q, defs[k].u, f, o, defs[k].factor, defs[k].origin);
		}
	}
	assert_int_equal(calib_unit_to_inside("heave", "in", &f, &o, &in), -1);
	assert_true(f == 1.0 && o == 0.0);
	assert_int_equal(calib_unit_to_inside("drag", "stone", &f, &o, &in), -1);
	assert_int_equal(calib_unit_to_inside("pitch_rate", "deg/s", &f, &o, &in), 1);
	assert_true(f == 1.0 && o == 0.0);
	assert_string_equal(in, "deg/s");
}

/*
 * The converter's inverse and its edges (T44: each case a mutant of
 * calib_conv.c passed).  volts = raw here ("poly:0:0,1"), so each answer
 * is known exactly.  Volts a hair beyond a range edge still invert (on a
 * converter of 2^-15 V a count, as a 16-bit board's +-1 V range): a
 * zero taken as the mean of readings all at count 0 can round one unit
 * in the last place past the edge's volts, and refused it made the
 * channel's every value NAN.  The edges' own volts invert to the edges
 * exactly (f is 0 there: Brent's bracket ends are the answer).  Volts the
 * polynomial never reaches go to the nearer end; a count's volts give
 * that count back, count 1 included; a range of no width or no counts
 * inverts to nothing, and converts to NAN.  The text stored with every
 * channel gives back the origin and coefficients bit for bit (%.17g;
 * DBL_DECIMAL_DIG is 17 in C11 5.2.4.2.2).
 */
static void
test_conv_inverse_edges(void **state)
{
	struct calib_conv c, c2, lin;
	struct util_err e;
	char text[512];
	double x, lo = -0.01 * 65535, hi = 1.01 * 65535, below;
	int i;

	(void)state;
	util_err_clear(&e);
	/* 2^-15 V a count about the middle: count 0 is -0.999984741210937 V exactly */
	assert_int_equal(calib_conv_parse(&c, "poly:32767.5:0,0.000030517578125", -10, 10, 65535,
	    &e), 0);
	below = nextafter(calib_conv_to_volts(&c, 0.0), -INFINITY);
	assert_int_equal(calib_conv_volts_to_counts(&c, below, &x), 0);
	assert_true(x < 0.0 && x > -1e-6);
	assert_int_equal(calib_conv_from_volts(&c, below), 0);
	assert_int_equal(calib_conv_parse(&c, "poly:0:0,1", -10, 10, 65535, &e), 0);
	assert_int_equal(calib_conv_volts_to_counts(&c, -100.0, &x), 0);
	close_rel(x, -100.0, 1e-12);
	assert_int_equal(calib_conv_volts_to_counts(&c, calib_conv_to_volts(&c, lo), &x), 0);
	assert_true(x == lo);
	assert_int_equal(calib_conv_volts_to_counts(&c, calib_conv_to_volts(&c, hi), &x), 0);
	assert_true(x == hi);
	assert_int_equal(calib_conv_from_volts(&c, -1000.0), 0);
	assert_int_equal(calib_conv_from_volts(&c, 1e6), 65535);

	calib_conv_linear(&lin, -10, 10, 65535);
	for (i = 0; i <= 3; i++)
		assert_int_equal(calib_conv_from_volts(&lin, calib_conv_to_volts(&lin, i)), i);
	calib_conv_linear(&lin, 5, 5, 4095);
	assert_int_equal(calib_conv_volts_to_counts(&lin, 5.0, &x), -1);
	calib_conv_linear(&lin, -10, 10, 0);
	assert_true(isnan(calib_conv_to_volts(&lin, 5.0)));
	assert_int_equal(calib_conv_parse(&lin, "linear", 5, 5, 4095, &e), -1);
	assert_string_equal(e.field, "converter");

	assert_int_equal(calib_conv_parse(&c, "poly:32767.833333333336:0.0012345678901234567,"
	    "0.00030517578125000005,-1.2345678901234567e-12", -10, 10, 65535, &e), 0);
	assert_int_equal(calib_conv_format(&c, text, sizeof text), 0);
	assert_int_equal(calib_conv_parse(&c2, text, -10, 10, 65535, &e), 0);
	assert_int_equal(c2.order, 2);
	assert_true(c2.origin == c.origin);
	for (i = 0; i <= 2; i++)
		assert_true(c2.coef[i] == c.coef[i]);
}

/*
 * The converter's text: a buffer one byte short of it is refused, not
 * filled with a cut coefficient; nine coefficients are one more than a
 * converter holds (CALIB_CONV_MAX_ORDER 7), refused, not written past
 * coef[].
 */
static void
test_conv_text_limits(void **state)
{
	struct calib_conv c;
	struct util_err e;
	char text[512], small[512];
	size_t len;

	(void)state;
	util_err_clear(&e);
	assert_int_equal(calib_conv_parse(&c, "poly:32768:0.0025,0.0003125,1e-10", -10, 10, 65535,
	    &e), 0);
	assert_int_equal(calib_conv_format(&c, text, sizeof text), 0);
	len = strlen(text);
	assert_int_equal(calib_conv_format(&c, small, len), -1);
	assert_int_equal(calib_conv_format(&c, small, len + 1), 0);
	assert_string_equal(small, text);
	assert_int_equal(calib_conv_parse(&c, "poly:0:1,2,3,4,5,6,7,8", -10, 10, 65535, &e), 0);
	assert_int_equal(c.order, 7);
	assert_int_equal(calib_conv_parse(&c, "poly:0:1,2,3,4,5,6,7,8,9", -10, 10, 65535, &e), -1);
	assert_non_null(strstr(e.msg, "more than 8 coefficients"));
}

/*
 * tankd's band for the measured speed, within 5 % of the nominal, both
 * ends in (README, and daq/pipeline.c); 2 m/s nominal: 1.9 and 2.1 are
 * in, the doubles beyond them out.
 */
static void
test_speed_band(void **state)
{
	double lo = 0.95 * 2.0, hi = 1.05 * 2.0;

	(void)state;
	assert_true(calib_speed_near_nominal(lo, 2.0));
	assert_true(calib_speed_near_nominal(hi, 2.0));
	assert_false(calib_speed_near_nominal(nextafter(lo, 0.0), 2.0));
	assert_false(calib_speed_near_nominal(nextafter(hi, 10.0), 2.0));
}

/*
 * A record whose input is counts (calib.h CALIB_INPUT_COUNTS) reads the
 * raw count itself, and its at-rest zero, stored in volts, is taken back
 * to counts first.  F = -0.125 + 0.001 count; raw 40000 reads 39.875 N;
 * the zero 0.0625 V is (0.0625 + 10) 65535 / 20 = 32972.296875 counts,
 * 32.847296875 N; the value 39.875 - 32.847296875 = 7.027703125 N.  The
 * tolerances are relative, a few units of the last place of these sums.
 */
static void
test_chain_counts(void **state)
{
	struct util_err e;
	struct calib *cal;
	struct calib_conv conv;
	struct calib_chain ch;
	char text[2048];
	size_t i;
	static const char *const sub[][2] = {
		{ "input = volts\n", "input = counts\n" },
		{ "coef = -0.125, 10\n", "coef = -0.125, 0.001\n" },
		{ "input_lo = 0.0125\n", "input_lo = 125\n" },
		{ "input_hi = 5.0125\n", "input_hi = 50125\n" },
		{ "p001 = 0, 0.0125, up\n", "p001 = 0, 125, up\n" },
		{ "p002 = 25, 2.5125, up\n", "p002 = 25, 25125, up\n" },
		{ "p003 = 50, 5.0125, up\n", "p003 = 50, 50125, up\n" },
	};

	(void)state;
	snprintf(text, sizeof text, "%s", good_record);
	for (i = 0; i < sizeof sub / sizeof sub[0]; i++) {
		char *at = strstr(text, sub[i][0]), rest[2048];

		assert_non_null(at);
		snprintf(rest, sizeof rest, "%s", at + strlen(sub[i][0]));
		snprintf(at, sizeof text - (size_t)(at - text), "%s%s", sub[i][1], rest);
	}
	util_err_clear(&e);
	cal = calib_parse(text, "counts.cal", &e);
	if (cal == NULL)
		fail_msg("%s", e.msg);
	assert_int_equal(calib_input_kind(cal), CALIB_INPUT_COUNTS);
	calib_conv_linear(&conv, -10, 10, 65535);
	calib_chain_init(&ch, &conv, cal, 1, 0.0625);
	close_rel(calib_chain_reading(&ch, 40000), 39.875, 1e-12);
	close_rel(calib_chain_value(&ch, 40000), 7.027703125, 1e-9);
	/* a zero asked for but not known (NAN) is no zero: nothing subtracted */
	calib_chain_init(&ch, &conv, cal, 1, NAN);
	close_rel(calib_chain_value(&ch, 40000), 39.875, 1e-12);
	calib_free(cal);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fit_by_hand),
		cmocka_unit_test(test_fit_closed_form),
		cmocka_unit_test(test_fit_order2),
		cmocka_unit_test(test_fit_order2_u_b),
		cmocka_unit_test(test_hysteresis),
		cmocka_unit_test(test_refusals),
		cmocka_unit_test(test_fit_min_rcond),
		cmocka_unit_test(test_fit_nonfinite),
		cmocka_unit_test(test_fit_unwritable),
		cmocka_unit_test(test_meta_refused),
		cmocka_unit_test(test_record_parse),
		cmocka_unit_test(test_record_malformed),
		cmocka_unit_test(test_record_limits),
		cmocka_unit_test(test_record_cov_rows),
		cmocka_unit_test(test_record_roundtrip),
		cmocka_unit_test(test_invert_curved),
		cmocka_unit_test(test_points_parse),
		cmocka_unit_test(test_points_spreadsheet_export),
		cmocka_unit_test(test_points_spreadsheet_padding),
		cmocka_unit_test(test_points_long_comment),
		cmocka_unit_test(test_points_decimal_comma),
		cmocka_unit_test(test_points_indented_comment),
		cmocka_unit_test(test_poly_eval_horner),
		cmocka_unit_test(test_comedi_softcal),
		cmocka_unit_test(test_conv_linear),
		cmocka_unit_test(test_conv_empty_field),
		cmocka_unit_test(test_chain),
		cmocka_unit_test(test_conv_inverse_edges),
		cmocka_unit_test(test_conv_text_limits),
		cmocka_unit_test(test_speed_band),
		cmocka_unit_test(test_chain_counts),
		cmocka_unit_test(test_unit_to_inside),
		cmocka_unit_test(test_check),
		cmocka_unit_test(test_u_value),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
