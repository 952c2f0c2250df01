/*
 * test_aero_wing.c - one wing by both methods (wing.h): the recipe's sums
 * against aerodynamics.md, the free-air limit, the trends of Fink &
 * Lastinger (NASA TN D-926), and statuses for out-of-range input.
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

#include "common/util.h"
#include "model/aero.h"
#include "model/groundeffect.h"
#include "model/section.h"
#include "model/wing.h"

#define DEG (M_PI / 180.0)

/* cmocka 1.1's assert_float_equal works in float: compare doubles here. */
#define assert_double_equal(a, b, tol) do { \
	double a_ = (a), b_ = (b), t_ = (tol); \
	if (!(fabs(a_ - b_) <= t_)) \
		fail_msg("%s = %.12g, expected %.12g (tolerance %.3g)", #a, a_, b_, t_); \
} while (0)

static struct section sec;
static struct wing_aero wa, wb;

static double
cl_at(const struct wing_aero *w, double hc, double a_deg)
{
	struct wing_input in = { a_deg * DEG, a_deg * DEG, hc, 1e6 };
	struct wing_coeffs c;

	assert_int_not_equal(wing_coeffs_eval(w, &in, NULL, &c), AERO_EINVAL);
	return c.cl;
}

static struct wing_coeffs
coeffs_at(const struct wing_aero *w, double hc, double a_deg)
{
	struct wing_input in = { a_deg * DEG, a_deg * DEG, hc, 1e6 };
	struct wing_coeffs c;

	assert_int_not_equal(wing_coeffs_eval(w, &in, NULL, &c), AERO_EINVAL);
	return c;
}

/* zero-lift angle (deg) by bisection on -15..5 deg */
static double
zero_lift_deg(const struct wing_aero *w, double hc)
{
	double lo = -15.0, hi = 5.0, mid;
	int i;

	assert_true(cl_at(w, hc, lo) < 0.0 && cl_at(w, hc, hi) > 0.0);
	for (i = 0; i < 60; i++) {
		mid = 0.5 * (lo + hi);
		if (cl_at(w, hc, mid) < 0.0)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

/*
 * The recipe's 2-D sum for a flat plate at h-bar 0.167, 4 deg
 * [aerodynamics.md sec. 2, D]: 0.438 + 0.294 = 0.732 (17 % above the exact
 * 2-D value 0.628).  Here C_L,inf = 2 pi alpha (thin-airfoil slope), so
 * 0.4386 + 0.2939 = 0.7326; tolerance 1e-3 (the printed digits).
 * AR 4: the plain sum is about 20 % above vortex-lattice results, F(AR)
 * brings it close; so amiri2014 / consistent = 1.20 +- 0.03 ("about").
 */
static void
test_flat_plate_sums(void **state)
{
	struct wing_coeffs c;

	section_flat_plate(&sec);
	assert_int_equal(wing_aero_prepare(&sec, INFINITY, 1.0, AERO_METHOD_AMIRI2014, &wa), 0);
	c = coeffs_at(&wa, 0.167, 4.0);
	assert_double_equal(c.cl, 0.732, 1e-3);
	assert_double_equal(c.cl_channel, 0.29392, 1e-5);
	assert_double_equal(c.cdi, 0.0, 0.0);	/* 2-D: no induced drag */

	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_AMIRI2014, &wa), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wb), 0);
	{
		struct wing_coeffs a = coeffs_at(&wa, 0.167, 4.0), b = coeffs_at(&wb, 0.167, 4.0);

		assert_double_equal(a.cl_inf, 3.8832 * 4.0 * DEG, 5e-5 * 4.0 * DEG);
		assert_double_equal(b.cl_channel, 0.67635 * a.cl_channel, 1e-5);
		assert_double_equal(a.cl / b.cl, 1.20, 0.03);
		/*
		 * the seed's sigma at the trailing edge's h/b 0.04175 (factors
		 * test), McCormick's at the quarter chord's (test_sigma_height)
		 */
		assert_double_equal(a.sigma, 0.3793, 5e-5);
		assert_double_equal(b.sigma, 0.434901, 5e-6);
		assert_double_equal(a.cdi, a.sigma * a.cl * a.cl / (M_PI * 4.0), 1e-15);
		assert_double_equal(a.cd, a.cd0 + a.cdi, 1e-15);
		assert_double_equal(a.cl, a.cl_inf + a.cl_channel, 1e-15);
	}
	/*
	 * A span efficiency other than the seed's elliptic 1 (oswald_e, eq.
	 * 13's e): C_Di = sigma C_L^2 / (e pi AR), lift and sigma as at e = 1,
	 * by both methods; e = 0.8.
	 */
	{
		static const enum aero_method m[2] = { AERO_METHOD_AMIRI2014, AERO_METHOD_CONSISTENT };
		struct wing_aero we;
		int k;

		for (k = 0; k < 2; k++) {
			struct wing_coeffs a, e;

			assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, m[k], &wa), 0);
			assert_int_equal(wing_aero_prepare(&sec, 4.0, 0.8, m[k], &we), 0);
			a = coeffs_at(&wa, 0.167, 4.0);
			e = coeffs_at(&we, 0.167, 4.0);
			assert_true(e.cl == a.cl && e.sigma == a.sigma && e.cd0 == a.cd0);
			assert_double_equal(e.cdi, e.sigma * e.cl * e.cl / (0.8 * M_PI * 4.0), 1e-15);
			assert_double_equal(e.cdi / a.cdi, 1.0 / 0.8, 1e-14);
			assert_double_equal(e.cd, e.cd0 + e.cdi, 1e-15);
		}
		/* the aspect ratios a [wing] may have (README aero): 0.05 .. 1e4 */
		assert_int_equal(wing_aero_prepare(&sec, 0.05, 1.0, m[1], &we), 0);
		assert_int_equal(wing_aero_prepare(&sec, 1e4, 1.0, m[1], &we), 0);
		assert_int_equal(wing_aero_prepare(&sec, 0.0499, 1.0, m[1], &we), -1);
		assert_int_equal(wing_aero_prepare(&sec, 1.001e4, 1.0, m[1], &we), -1);
	}
}

/*
 * The height of the induced-drag factor.  amiri2014 takes the trailing
 * edge's (the seed's eq. 13); consistent takes McCormick's factor at the
 * quarter chord, the height of the lifting line it is derived for (wing.c),
 * h_qc = h_TE + 0.75 c sin(alpha).  By hand (python, 16 digits), AR 4:
 *  - flat plate, 4 deg, h_TE/c 0.167: h_qc/c = 0.167 + 0.75 sin 4 deg =
 *    0.2193174, h/b 0.05482934, (16 h/b)^2 = 0.769602, sigma 0.434901
 *    (0.308544 at the trailing edge, the old value); seed at the TE,
 *    1 - exp(-3.88 0.04175^0.66) = 0.379321;
 *  - NACA 4412, 14 deg, h_TE/c 0.0679369 (the AAMV main wing at take-off,
 *    aero review): h_qc/c 0.2493783, sigma 0.498755 (0.068768 at the TE);
 *  - flat plate, -4 deg, h_TE/c 0.3: the quarter chord is lower,
 *    h_qc/c 0.2476826, sigma 0.495344.
 * Tolerance 1e-6 (the digits above); cdi follows sigma.
 */
/*
 * wing.h: the wing's slope bound is the channel's times the side-edge
 * factor as the call applies it: F(AR) for consistent (F(4) = 0.67635,
 * so a bound left without it is half as loose again), 1 for amiri2014.
 * NACA 4412, AR 4, -4 deg at h/c 0.1 (a gap narrowing forward, in
 * suction); the bound holds over the call's dcl_dh.
 */
static void
test_suction_bound_side_factor(void **state)
{
	static const enum aero_method m[2] = { AERO_METHOD_AMIRI2014, AERO_METHOD_CONSISTENT };
	const double al = -4.0 * DEG;
	struct wing_input in = { al, al, 0.1, 1e6 };
	struct wing_coeffs c;
	double bw, bg;
	int k;

	(void)state;
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	for (k = 0; k < 2; k++) {
		assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, m[k], &wa), 0);
		assert_int_equal(wing_suction_slope_bound_trig(&wa, &in, sin(al), cos(al), &bw), 1);
		assert_int_equal(groundeffect_gap_suction_slope_bound_trig(&wa.gap, 0.1, al, sin(al),
		    cos(al), &bg), 1);
		assert_true(isfinite(bg) && bg > 0.0);
		if (k == 0)
			assert_true(bw == bg);
		else
			assert_double_equal(bw, 0.67635 * bg, 5e-6 * bg);
		assert_int_not_equal(wing_coeffs_eval_trig(&wa, &in, NULL, sin(al), cos(al), &c),
		    AERO_EINVAL);
		assert_true(c.dcl_dh > 0.0 && c.dcl_dh <= bw);
	}
}

static void
test_sigma_height(void **state)
{
	struct wing_coeffs c;

	(void)state;
	section_flat_plate(&sec);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_AMIRI2014, &wb), 0);
	c = coeffs_at(&wa, 0.167, 4.0);
	assert_double_equal(c.sigma, 0.434901, 1e-6);
	assert_double_equal(c.cdi, c.sigma * c.cl * c.cl / (M_PI * 4.0), 1e-15);
	c = coeffs_at(&wb, 0.167, 4.0);
	assert_double_equal(c.sigma, 0.379321, 1e-6);
	c = coeffs_at(&wa, 0.3, -4.0);
	assert_double_equal(c.sigma, 0.495344, 1e-6);

	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	c = coeffs_at(&wa, 0.0679369, 14.0);
	assert_double_equal(c.sigma, 0.498755, 1e-6);
}

/*
 * The channel model's loss-free diffuser (wing.c): flagged when the gap
 * narrows ahead of the trailing edge below 1/2 of its trailing-edge value.
 * Flat plate, h_TE/c 0.1, the gap least at the leading edge, 0.1 + sin a:
 * -2.8 deg: 0.051149, ratio 1.955, ok; -3 deg: 0.047664, ratio 2.098,
 * out_of_range with AERO_RANGE_DIFFUSER (alpha and Re in range, so that bit
 * alone).  NACA 4412 at -8 deg, h/c 0.167 (C_L -27, once "ok") too; at
 * 4 deg its gap widens forward: ok.
 */
static void
test_diffuser_flag(void **state)
{
	struct wing_input in = { -2.8 * DEG, -2.8 * DEG, 0.1, 1e6 };
	struct wing_coeffs c;

	(void)state;
	section_flat_plate(&sec);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OK);
	assert_true(c.converging && c.range == 0);
	in.alpha_geom_rad = in.alpha_eff_rad = -3.0 * DEG;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OUT_OF_RANGE);
	assert_int_equal(c.range, AERO_RANGE_DIFFUSER);
	assert_true(isfinite(c.cl) && isfinite(c.cd));

	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	in.h_over_c = 0.167;
	in.alpha_geom_rad = in.alpha_eff_rad = -8.0 * DEG;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OUT_OF_RANGE);
	assert_true(c.range & AERO_RANGE_DIFFUSER);
	assert_true(c.cl < -10.0);	/* the model's value, kept */
	in.alpha_geom_rad = in.alpha_eff_rad = 4.0 * DEG;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OK);
}

/*
 * The 2-D section (AR inf) has no induced drag, so no ground factor of it:
 * sigma 1 and cdi 0 at any height, never NaN (free air: inf/inf) or 0
 * (near the water: h/inf) as sigma(h-bar / AR) gave.
 */
static void
test_sigma_2d(void **state)
{
	struct wing_coeffs c;

	(void)state;
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, INFINITY, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	assert_int_equal(wing_aero_prepare(&sec, INFINITY, 1.0, AERO_METHOD_AMIRI2014, &wb), 0);
	c = coeffs_at(&wa, INFINITY, 2.0);
	assert_true(c.sigma == 1.0 && c.cdi == 0.0);
	c = coeffs_at(&wa, 0.167, 2.0);
	assert_true(c.sigma == 1.0 && c.cdi == 0.0);
	c = coeffs_at(&wb, 0.167, 2.0);
	assert_true(c.sigma == 1.0 && c.cdi == 0.0);
}

/* Panel sum and GSL quadrature give the same wing to 1e-9. */
static void
test_quadrature_path(void **state)
{
	struct groundeffect_workspace *ws = groundeffect_workspace_new();
	struct wing_input in = { 3.0 * DEG, 3.0 * DEG, 0.12, 2e6 };
	struct wing_coeffs a, b;

	assert_non_null(ws);
	assert_int_equal(section_naca4("4415", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, 5.0, 0.9, AERO_METHOD_CONSISTENT, &wa), 0);
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &a), AERO_OK);
	assert_int_equal(wing_coeffs_eval(&wa, &in, ws, &b), AERO_OK);
	assert_double_equal(a.cl, b.cl, 1e-9);
	assert_double_equal(a.cm, b.cm, 1e-9);
	assert_double_equal(a.cd, b.cd, 1e-9);
	groundeffect_workspace_free(ws);
}

/*
 * Free-air limit: at h/c inf both methods give the free-air wing exactly
 * (Helmbold slope, thin-airfoil alpha_L0 and C_m, sigma 1); at h/c 1e4
 * the channel lift (which decays as 1/h-bar) is below 1e-4 and sigma
 * within 1e-4 of 1, for either method.
 */
static void
test_free_air_limit(void **state)
{
	struct section_props p;
	double a0;
	int m;

	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(section_thin_airfoil(&sec, &p), 0);
	a0 = wing_lift_slope_helmbold(2 * M_PI, 6.0);
	for (m = 0; m < 2; m++) {
		struct wing_coeffs c, f;

		assert_int_equal(wing_aero_prepare(&sec, 6.0, 1.0, (enum aero_method)m, &wa), 0);
		f = coeffs_at(&wa, INFINITY, 5.0);
		assert_double_equal(f.cl, a0 * (5.0 * DEG - p.alpha_l0_rad), 1e-12);
		assert_double_equal(f.cl_channel, 0.0, 0.0);
		assert_double_equal(f.sigma, 1.0, 0.0);
		assert_double_equal(f.cm, p.cm_ac, 1e-15);
		assert_double_equal(f.cdi, f.cl * f.cl / (M_PI * 6.0), 1e-15);
		c = coeffs_at(&wa, 1e4, 5.0);
		assert_double_equal(c.cl, f.cl, 1e-4);
		assert_double_equal(c.sigma, 1.0, 1e-4);
		assert_double_equal(c.cdi, f.cdi, 1e-4);
	}
}

/*
 * Fink & Lastinger (NASA TN D-926, 1961), AR 4, thick highly cambered
 * wings; readings of Nicolai & Carichner Fig. 10.2b [aerodynamics.md sec.
 * 3], about +-15 %: zero-lift angle -7.5 deg out of ground effect, -5.5 at
 * h/c 1.0, -4.0 at 0.167; C_L at alpha 0 about 0.72 at every height; lift
 * slope at h/c 0.167 about 1.9 x the free-air slope; induced drag falls.
 *
 * Their Glenn Martin 21 section is not available here.  The stand-in is
 * NACA 7415, chosen before looking at ground-effect results for having
 * the free-air zero-lift angle of their wing (thin-airfoil -7.27 deg vs
 * -7.5 measured) and a thick (15 %) highly cambered shape.
 *
 * What is held, and why:
 *  - the slope (C_L(4) - C_L(2)) / 2 deg rises monotonically as h/c falls
 *    from inf to 0.083, for both methods, and at 0.167 is 1.9 x free air
 *    within the readings' +-15 % (1.6 .. 2.2);
 *  - C_L at alpha 0 within +-15 % of its free-air value for h/c >= 0.167
 *    (the readings' accuracy), consistent method.  amiri2014 is not held
 *    to it: the seed's |f| narrows the gap under a concave lower surface
 *    and gives Venturi suction (aerodynamics.md sec. 1);
 *  - zero-lift angle at h/c 0.167 within 2 deg of -4.0, consistent
 *    method: 0.6 deg for the readings, plus the stand-in section, whose
 *    lower surface (what the channel lift depends on) is not GM 21's.
 *    The model gives about -2.4 deg: it moves the zero-lift angle toward
 *    zero faster than the test did (README, section aero);
 *  - C_Di / C_L^2 falls monotonically as h/c falls, for both methods.
 */
static void
test_fink_lastinger_trends(void **state)
{
	static const double h[] = { INFINITY, 1.0, 0.5, 0.25, 0.167, 0.083 };
	double slope_prev, k_prev, slope_free = 0.0, cl0_free = 0.0;
	size_t i;
	int m;

	assert_int_equal(section_naca4("7415", SECTION_NACA_PTS, &sec, NULL), 0);
	for (m = 0; m < 2; m++) {
		assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, (enum aero_method)m, &wa), 0);
		slope_prev = 0.0;
		k_prev = INFINITY;
		for (i = 0; i < UTIL_ARRAY_LEN(h); i++) {
			double slope = (cl_at(&wa, h[i], 4.0) - cl_at(&wa, h[i], 2.0)) / 2.0;
			struct wing_coeffs c = coeffs_at(&wa, h[i], 3.0);
			double k = c.cdi / (c.cl * c.cl);

			if (i == 0) {
				slope_free = slope;
				cl0_free = cl_at(&wa, h[i], 0.0);
			}
			if (!(slope > slope_prev))
				fail_msg("method %d: slope %.4f/deg at h/c %g not above %.4f", m, slope,
				    h[i], slope_prev);
			if (!(k < k_prev))
				fail_msg("method %d: C_Di/C_L^2 %.5f at h/c %g not below %.5f", m, k, h[i],
				    k_prev);
			if (h[i] == 0.167) {
				if (!(slope / slope_free > 1.6 && slope / slope_free < 2.2))
					fail_msg("method %d: slope ratio %.3f at h/c 0.167", m,
					    slope / slope_free);
			}
			if (m == AERO_METHOD_CONSISTENT && h[i] >= 0.167) {
				double r = cl_at(&wa, h[i], 0.0) / cl0_free;

				if (!(r > 0.85 && r < 1.15))
					fail_msg("C_L(0) at h/c %g is %.3f x free air", h[i], r);
			}
			slope_prev = slope;
			k_prev = k;
		}
	}
	assert_double_equal(zero_lift_deg(&wa, INFINITY), -7.27, 0.02);
	assert_double_equal(zero_lift_deg(&wa, 0.167), -4.0, 2.0);
	/* and height moves it toward zero, monotonically (-7.5, -5.5, -4.0) */
	assert_true(zero_lift_deg(&wa, 1.0) > zero_lift_deg(&wa, INFINITY));
	assert_true(zero_lift_deg(&wa, 0.167) > zero_lift_deg(&wa, 1.0));
}

/* Out-of-range and bad input. */
static void
test_statuses(void **state)
{
	struct wing_input in = { 4.0 * DEG, 4.0 * DEG, 0.2, 1e6 };
	struct wing_coeffs c, ref;

	assert_int_equal(section_naca4("0012", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OK);
	in.alpha_eff_rad = in.alpha_geom_rad = 20.0 * DEG;	/* beyond attached flow */
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OUT_OF_RANGE);
	assert_true(isfinite(c.cl) && isfinite(c.cd) && isfinite(c.cm));
	in.alpha_eff_rad = in.alpha_geom_rad = 4.0 * DEG;
	in.reynolds = 5e3;					/* below the friction law */
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OUT_OF_RANGE);
	in.reynolds = 1e6;
	in.h_over_c = -0.05;					/* trailing edge in the water */
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OUT_OF_RANGE);
	assert_int_equal(c.clamped, 1);
	assert_true(isfinite(c.cl));

	memset(&c, 0x5a, sizeof c);
	memcpy(&ref, &c, sizeof c);
	in.h_over_c = NAN;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_EINVAL);
	in.h_over_c = 0.2;
	in.reynolds = 0.0;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_EINVAL);
	in.reynolds = 1e6;
	in.alpha_eff_rad = NAN;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_EINVAL);
	in.alpha_eff_rad = in.alpha_geom_rad = 70.0 * DEG;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_EINVAL);
	assert_memory_equal(&c, &ref, sizeof c);

	assert_int_equal(wing_aero_prepare(&sec, 0.0, 1.0, AERO_METHOD_CONSISTENT, &wb), -1);
	assert_int_equal(wing_aero_prepare(&sec, 1e-300, 1.0, AERO_METHOD_CONSISTENT, &wb), -1);
	assert_int_equal(wing_aero_prepare(&sec, 1e5, 1.0, AERO_METHOD_CONSISTENT, &wb), -1);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 0.0, AERO_METHOD_CONSISTENT, &wb), -1);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, (enum aero_method)7, &wb), -1);
}

/* A wing on a measured polar: Helmbold on the polar's slope, its zero-lift
 * angle and C_m, its C_d as the profile drag; the channel lift unchanged. */
static void
test_wing_with_polar(void **state)
{
	static const char *text = "-6 -0.2 0.010 -0.09\n0 0.4 0.006 -0.09\n8 1.2 0.012 -0.09\n";
	static struct section_polar p;
	struct util_err err;
	struct wing_coeffs c, n;
	double a0 = 0.1 * 180.0 / M_PI;

	assert_int_equal(section_polar_parse_text(text, "p", &p, &err), 0);
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, NULL), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	n = coeffs_at(&wa, 0.2, 4.0);
	assert_int_equal(wing_aero_set_polar(&wa, &p), 0);
	c = coeffs_at(&wa, 0.2, 4.0);
	assert_double_equal(c.cl_inf, wing_lift_slope_helmbold(a0, 4.0) * (8.0 * DEG), 1e-10);
	assert_double_equal(c.cl_channel, n.cl_channel, 1e-15);
	assert_double_equal(c.cd0, 0.006 + 0.5 * 0.006, 1e-12);
	assert_double_equal(c.cm, -0.09 + c.cm_channel, 1e-12);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_flat_plate_sums),
		cmocka_unit_test(test_quadrature_path),
		cmocka_unit_test(test_free_air_limit),
		cmocka_unit_test(test_fink_lastinger_trends),
		cmocka_unit_test(test_statuses),
		cmocka_unit_test(test_wing_with_polar),
		cmocka_unit_test(test_sigma_height),
		cmocka_unit_test(test_suction_bound_side_factor),
		cmocka_unit_test(test_diffuser_flag),
		cmocka_unit_test(test_sigma_2d),
	};

	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
