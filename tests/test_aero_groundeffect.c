/*
 * test_aero_groundeffect.c - the channel-flow lift (seed eqs. 4-9) and the
 * finite-wing factors, against the reference values of
 * $SHARED/references/aerodynamics.md (marked [D] there: derived and
 * checked independently by numerical quadrature) and the literature.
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

static void
load_airfoil(const char *name, struct section *s)
{
	const char *shared = getenv("SHARED");
	char path[512], buf[700];
	struct util_err err;
	char *text;

	snprintf(path, sizeof path, "%s/references/airfoils/%s",
	    shared != NULL && shared[0] != '\0' ? shared : "../shared", name);
	text = util_read_file(path, NULL, &err);
	if (text == NULL)
		fail_msg("%s", util_err_str(&err, buf, sizeof buf));
	if (section_parse_text(text, path, s, &err) != 0)
		fail_msg("%s", util_err_str(&err, buf, sizeof buf));
	free(text);
}

/*
 * Flat plate, h-bar 0.167: closed form C'_L = cos a sin a / (h-bar + sin a)
 * [aerodynamics.md sec. 1, D]: 0.17275 / 0.29392 / 0.38285 / 0.45013 at
 * 2/4/6/8 deg.  Tolerance 1e-4 (the issue's; the values are printed to 5
 * decimals) on the table, 1e-12 on the closed form itself, by both the
 * panel sum and GSL quadrature.
 */
static void
test_flat_plate_closed_form(void **state)
{
	static const double ref[] = { 0.17275, 0.29392, 0.38285, 0.45013 };
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel c, cq;
	struct groundeffect_workspace *w = groundeffect_workspace_new();
	int i;

	assert_non_null(w);
	section_flat_plate(&s);
	assert_int_equal(groundeffect_gap_prepare(&s, 0, &g), 0);
	for (i = 0; i < 4; i++) {
		double a = (2.0 + 2.0 * i) * DEG;
		double exact = cos(a) * sin(a) / (0.167 + sin(a));

		assert_int_equal(groundeffect_channel_eval(&g, 0.167, a, &c), AERO_OK);
		assert_int_equal(groundeffect_channel_quad(&g, 0.167, a, 1e-12, 1e-12, w, &cq), AERO_OK);
		assert_double_equal(c.cl, ref[i], 1e-4);
		assert_double_equal(cq.cl, ref[i], 1e-4);
		assert_double_equal(c.cl, exact, 1e-12);
		assert_double_equal(cq.cl, exact, 1e-10);
		assert_int_equal(c.clamped, 0);
		/* the gap widens forward: not converging, derivative not formed */
		assert_int_equal(c.converging, 0);
		assert_true(c.dcl_dh == 0 && cq.dcl_dh == 0);
		/*
		 * nose down the gap narrows forward (the same closed form holds
		 * while h + sin a > 0): the lift is negative and falls, in
		 * magnitude grows, as the plate nears the surface; its height
		 * derivative, d/dh of cos a sin a / (h + sin a), is positive
		 */
		a = -a * 0.5;
		assert_int_equal(groundeffect_channel_eval(&g, 0.167, a, &c), AERO_OK);
		assert_int_equal(c.converging, 1);
		assert_double_equal(c.cl, cos(a) * sin(a) / (0.167 + sin(a)), 1e-12);
		assert_double_equal(c.dcl_dh, -cos(a) * sin(a) / ((0.167 + sin(a)) * (0.167 + sin(a))),
		    1e-11);
		assert_true(c.dcl_dh > 0);
	}
	/* small alpha: both theories tend to alpha / h-bar (sec. 1) */
	assert_int_equal(groundeffect_channel_eval(&g, 0.167, 0.001 * DEG, &c), AERO_OK);
	assert_double_equal(c.cl / (0.001 * DEG / 0.167), 1.0, 1e-3);
	groundeffect_workspace_free(w);
}

/*
 * The flat plate's pitching moment has a closed form too: with u = h-bar
 * + x s, int_0^1 (1 - hb^2/u^2)(x - 3/4) dx, done here by hand:
 * int x/u^2 dx = [ln u + hb/u]/s^2 from hb to hb+s.
 */
static void
test_flat_plate_moment(void **state)
{
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel c;
	double a = 5.0 * DEG, sn = sin(a), hb = 0.1, u1 = hb + sn, ix, i1, expect;

	section_flat_plate(&s);
	assert_int_equal(groundeffect_gap_prepare(&s, 0, &g), 0);
	assert_int_equal(groundeffect_channel_eval(&g, hb, a, &c), AERO_OK);
	ix = (log(u1 / hb) + hb / u1 - 1.0) / (sn * sn);	/* int x/u^2 */
	i1 = (1.0 / hb - 1.0 / u1) / sn;			/* int 1/u^2 */
	expect = -0.25 - hb * hb * (ix - 0.75 * i1);
	assert_double_equal(c.cm_qc, expect, 1e-12);
	/* channel pressure peaks toward the leading edge but its centre is
	 * aft of the quarter chord: nose-down about it */
	assert_true(c.cm_qc < 0.0);
}

/*
 * Real sections at h-bar 0.167, alpha 4 deg / 0 deg [aerodynamics.md sec.
 * 1, D]: Clark Y 0.1736 / -0.2548, NACA 4412 0.2049 / -0.2023, Glenn
 * Martin 3 0.1322 / -0.2877, from the UIUC coordinates in airfoils/.
 * Tolerance 1e-3 (the issue's).  The panel sum and GSL's adaptive
 * quadrature must agree to 1e-9.
 */
static void
test_real_sections(void **state)
{
	static const struct {
		const char *file;
		double cl4, cl0;
	} ref[] = {
		{ "clarky.dat", 0.1736, -0.2548 },
		{ "naca4412.dat", 0.2049, -0.2023 },
		{ "glennmartin3.dat", 0.1322, -0.2877 },
	};
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel c, cq;
	struct groundeffect_workspace *w = groundeffect_workspace_new();
	size_t i;

	assert_non_null(w);
	for (i = 0; i < 2 * UTIL_ARRAY_LEN(ref); i++) {
		/* both depth conventions: these lower surfaces lie wholly below
		 * their chord lines, so |f| and the signed f agree */
		load_airfoil(ref[i / 2].file, &s);
		assert_int_equal(groundeffect_gap_prepare(&s, (int)(i % 2), &g), 0);
		assert_int_equal(groundeffect_channel_eval(&g, 0.167, 4.0 * DEG, &c), AERO_OK);
		assert_double_equal(c.cl, ref[i / 2].cl4, 1e-3);
		assert_int_equal(groundeffect_channel_quad(&g, 0.167, 4.0 * DEG, 1e-11, 1e-11, w, &cq),
		    AERO_OK);
		assert_double_equal(cq.cl, c.cl, 1e-9);
		assert_double_equal(cq.cm_qc, c.cm_qc, 1e-9);
		assert_int_equal(groundeffect_channel_eval(&g, 0.167, 0.0, &c), AERO_OK);
		assert_double_equal(c.cl, ref[i / 2].cl0, 1e-3);
		assert_int_equal(groundeffect_channel_quad(&g, 0.167, 0.0, 1e-11, 1e-11, w, &cq), AERO_OK);
		assert_double_equal(cq.cl, c.cl, 1e-9);
	}
	groundeffect_workspace_free(w);
}

/*
 * The channel sum with the angle's sine and cosine given
 * (groundeffect_channel_eval_trig, as the vehicle forms them from trim and
 * incidence): with sin() and cos() of the angle, groundeffect_channel_eval
 * bit for bit; from the addition formulas (trim 0.2..12 deg plus an
 * incidence of -2.5 or 11 deg, the AAMV's), within 1e-14 of it in C_L,
 * C_m and dC_L/dh (the two pairs differ by rounding); a sine or cosine
 * beyond 1 is refused, the output untouched.
 */
static void
test_channel_trig(void **state)
{
	static const double inc_deg[] = { -2.5, 11 }, trim_deg[] = { 0.2, 2, 5.4, 12 };
	static const double hbar[] = { 0.02, 0.1, 0.5, 3 };
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel a, b, keep;
	size_t i, j, k;

	(void)state;
	load_airfoil("naca4412.dat", &s);
	assert_int_equal(groundeffect_gap_prepare(&s, 0, &g), 0);
	for (i = 0; i < UTIL_ARRAY_LEN(inc_deg); i++)
		for (j = 0; j < UTIL_ARRAY_LEN(trim_deg); j++)
			for (k = 0; k < UTIL_ARRAY_LEN(hbar); k++) {
				double t = trim_deg[j] * DEG, in = inc_deg[i] * DEG, al = t + in;
				double sa = sin(t) * cos(in) + cos(t) * sin(in);
				double ca = cos(t) * cos(in) - sin(t) * sin(in);
				int ra;

				/* the structs' padding, which the calls do not write, compared too */
				memset(&a, 0, sizeof a);
				memset(&b, 0, sizeof b);
				ra = groundeffect_channel_eval(&g, hbar[k], al, &a);

				assert_int_equal(groundeffect_channel_eval_trig(&g, hbar[k], al, sin(al),
				    cos(al), &b), ra);
				assert_memory_equal(&a, &b, sizeof a);
				assert_int_equal(groundeffect_channel_eval_trig(&g, hbar[k], al, sa, ca,
				    &b), ra);
				assert_double_equal(b.cl, a.cl, 1e-14 * (1 + fabs(a.cl)));
				assert_double_equal(b.cm_qc, a.cm_qc, 1e-14 * (1 + fabs(a.cm_qc)));
				assert_double_equal(b.dcl_dh, a.dcl_dh, 1e-14 * (1 + fabs(a.dcl_dh)));
				assert_int_equal(b.clamped, a.clamped);
			}
	keep = b;
	assert_int_equal(groundeffect_channel_eval_trig(&g, 0.1, 0.1, 1.5, 0.5, &b), AERO_EINVAL);
	assert_int_equal(groundeffect_channel_eval_trig(&g, 0.1, 0.1, NAN, 0.5, &b), AERO_EINVAL);
	assert_memory_equal(&keep, &b, sizeof b);
}

/*
 * groundeffect_gap_suction_possible_trig is what the vehicle equilibrium's
 * heave note uses to skip a wing call: it must say 1 exactly where
 * groundeffect_channel_eval_trig, given the same arguments, reports a
 * converging gap with a clearance below GROUNDEFFECT_SUCTION_HBAR (what
 * aero.h's .suction needs), and -1 where that call refuses them.  Three
 * sections (NACA 4412, Clark Y's flat lower surface, the symmetric
 * built-in NACA 0012; the signed depth of the consistent method too), angles from -20 to 20 deg at the AAMV's incidences' trig,
 * clearances from deep in the water (clamped) through the floor and
 * around 1 chord to free air.  Either way round the answers must agree,
 * and both must occur.
 */
static void
test_suction_possible(void **state)
{
	static const char *files[] = { "naca4412.dat", "clarky.dat", "naca0012" };
	static const double inc_deg[] = { -2.5, 11 };
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel c;
	int f, sd, i, j, k, p, yes = 0, no = 0, clamped_yes = 0, refused = 0;

	(void)state;
	for (f = 0; f < 3; f++)
		for (sd = 0; sd < 2; sd++) {
			if (f < 2) {
				load_airfoil(files[f], &s);
			} else {
				struct util_err err;

				assert_int_equal(section_builtin(files[f], &s, &err), 0);
			}
			assert_int_equal(groundeffect_gap_prepare(&s, sd, &g), 0);
			for (i = 0; i < 2; i++)
				for (j = -90; j <= 90; j++)
					for (k = -60; k <= 70; k++) {
						double t = (j * 0.25 - inc_deg[i]) * DEG, in = inc_deg[i] * DEG;
						double al = t + in, sa = sin(t) * cos(in) + cos(t) * sin(in);
						double ca = cos(t) * cos(in) - sin(t) * sin(in);
						/* -3 .. 4 chords, finest around the floor and 1 */
						double h = k < 0 ? k / 20.0 : k <= 60 ? k / 40.0 : (k - 59) * 1.0;
						int rc = groundeffect_channel_eval_trig(&g, h, al, sa, ca, &c);

						p = groundeffect_gap_suction_possible_trig(&g, h, al, sa, ca);
						if (rc == AERO_EINVAL) {
							/* a cosine rounded above 1 */
							assert_int_equal(p, -1);
							refused++;
							continue;
						}
						if (p != (c.converging && c.h_over_c < GROUNDEFFECT_SUCTION_HBAR))
							fail_msg("%s %d: alpha %.2f deg, h/c %g: %d, the channel %d %g",
							    files[f], sd, al / DEG, h, p, c.converging,
							    c.h_over_c);
						yes += p == 1;
						no += p == 0;
						clamped_yes += p == 1 && c.clamped;
					}
		}
	print_message("suction possible %d, not %d (clamped and possible %d), refused %d\n", yes, no,
	    clamped_yes, refused);
	assert_true(yes > 1000 && no > 1000 && clamped_yes > 100);
	assert_int_equal(groundeffect_gap_suction_possible_trig(&g, INFINITY, -0.1, sin(-0.1),
	    cos(-0.1)), 0);
	assert_int_equal(groundeffect_gap_suction_possible_trig(&g, 0.1, 0.1, 1.5, 0.5), -1);
	assert_int_equal(groundeffect_gap_suction_possible_trig(&g, NAN, 0.1, sin(0.1), cos(0.1)), -1);
	assert_int_equal(groundeffect_gap_suction_possible_trig(&g, 0.1, 1.1, sin(1.1), cos(1.1)), -1);

	/*
	 * A gap raised to the floor past GROUNDEFFECT_SUCTION_HBAR, asked
	 * below it: NACA 0030 (signed depth) at -59.9 deg, h/c 0.5.  The
	 * clearance the channel reports is h + floor - least gap (by hand from
	 * the gap's points here, 1.0141: the leading edge's 0.865 and the
	 * thick nose's depth / cos a), above 1, so no suction by either, and
	 * the bound is 0.  The grid above reaches only +-25 deg, where no
	 * raise crosses 1.
	 */
	{
		struct util_err err;
		const double al = -59.9 * DEG, sa = sin(al), ca = cos(al);
		double hmin = INFINITY, b = -1.0;

		assert_int_equal(section_builtin("naca0030", &s, &err), 0);
		assert_int_equal(groundeffect_gap_prepare(&s, 1, &g), 0);
		for (i = 0; i < g.n; i++)
			hmin = fmin(hmin, 0.5 + g.xf[i] * sa - g.e[i] / ca);
		assert_true(hmin < GROUNDEFFECT_GAP_FLOOR);
		assert_int_equal(groundeffect_channel_eval_trig(&g, 0.5, al, sa, ca, &c),
		    AERO_OUT_OF_RANGE);
		assert_true(c.clamped && c.converging);
		assert_double_equal(c.h_over_c, 0.5 + GROUNDEFFECT_GAP_FLOOR - hmin, 1e-12);
		assert_true(c.h_over_c > GROUNDEFFECT_SUCTION_HBAR && c.dcl_dh == 0.0);
		assert_int_equal(groundeffect_gap_suction_possible_trig(&g, 0.5, al, sa, ca), 0);
		assert_int_equal(groundeffect_gap_suction_slope_bound_trig(&g, 0.5, al, sa, ca, &b), 0);
		assert_true(b == 0.0);
	}
}

/*
 * Helmbold (seed eq. 11) with a0 = 2 pi [aerodynamics.md sec. 2, D]:
 * 1.4833 / 2.6026 / 3.8832 / 4.5287 per rad for AR 1 / 2 / 4 / 6, to the
 * printed 5e-5.  AR -> inf gives a0.
 */
static void
test_helmbold(void **state)
{
	assert_double_equal(wing_lift_slope_helmbold(2 * M_PI, 1.0), 1.4833, 5e-5);
	assert_double_equal(wing_lift_slope_helmbold(2 * M_PI, 2.0), 2.6026, 5e-5);
	assert_double_equal(wing_lift_slope_helmbold(2 * M_PI, 4.0), 3.8832, 5e-5);
	assert_double_equal(wing_lift_slope_helmbold(2 * M_PI, 6.0), 4.5287, 5e-5);
	assert_double_equal(wing_lift_slope_helmbold(2 * M_PI, INFINITY), 2 * M_PI, 1e-15);
	assert_true(isnan(wing_lift_slope_helmbold(2 * M_PI, 0.0)));
	assert_true(isnan(wing_lift_slope_helmbold(-1.0, 4.0)));
}

/*
 * Induced-drag ground factors at h/b = 0.167/4 = 0.04175 (AR 4, h/c 0.167)
 * [aerodynamics.md sec. 2]: seed 0.3793, Wieselsberger 0.3047, McCormick
 * 0.3085, to the printed 5e-5; the seed's C_Di test value 0.007546 (AR 4,
 * e 1, C_L 0.5) to 5e-7.
 */
static void
test_sigma_factors(void **state)
{
	double hb = 0.167 / 4.0;
	int valid;

	assert_double_equal(groundeffect_sigma_seed(hb, &valid), 0.3793, 5e-5);
	assert_int_equal(valid, 1);
	assert_double_equal(groundeffect_sigma_wieselsberger(hb, &valid), 0.3047, 5e-5);
	assert_int_equal(valid, 1);
	assert_double_equal(groundeffect_sigma_mccormick(hb, &valid), 0.3085, 5e-5);
	assert_double_equal(groundeffect_sigma_seed(hb, NULL) * 0.25 / (4.0 * M_PI), 0.007546, 5e-7);
	/* outside Wieselsberger's stated range: flagged */
	groundeffect_sigma_wieselsberger(0.5, &valid);
	assert_int_equal(valid, 0);
	/* far from the ground all tend to 1; at the surface 0 */
	assert_double_equal(groundeffect_sigma_seed(1e3, NULL), 1.0, 1e-12);
	assert_double_equal(groundeffect_sigma_mccormick(1e3, NULL), 1.0, 1e-5);
	assert_double_equal(groundeffect_sigma_mccormick(0.0, NULL), 0.0, 0.0);
	assert_true(isnan(groundeffect_sigma_seed(NAN, NULL)));
	/* no overflow at absurd heights: finite, the limits */
	assert_double_equal(groundeffect_sigma_mccormick(1e300, NULL), 1.0, 0.0);
	assert_double_equal(groundeffect_sigma_mccormick(INFINITY, NULL), 1.0, 0.0);
	assert_double_equal(groundeffect_sigma_seed(1e300, NULL), 1.0, 0.0);
	assert_true(isfinite(groundeffect_sigma_wieselsberger(1e300, NULL)));
	assert_true(isfinite(groundeffect_sigma_wieselsberger(INFINITY, NULL)));
	/*
	 * Wieselsberger's stated range is 0.033 < h/b < 0.25 (README aero):
	 * valid just inside both ends, not just outside; far above it the
	 * formula's limit 1 + 1.32/7.4 (hb -> infinity in 1 - (1 - 1.32 hb) /
	 * (1.05 + 7.4 hb)), which 1e15 reaches to 1e-15 before the cut-off
	 * at 1e100 takes over.
	 */
	/* the seed's and McCormick's: valid above the water only */
	assert_double_equal(groundeffect_sigma_seed(0.0, &valid), 0.0, 0.0);
	assert_int_equal(valid, 0);
	assert_double_equal(groundeffect_sigma_mccormick(-0.1, &valid), 0.0, 0.0);
	assert_int_equal(valid, 0);
	groundeffect_sigma_seed(1e-9, &valid);
	assert_int_equal(valid, 1);
	groundeffect_sigma_wieselsberger(0.0335, &valid);
	assert_int_equal(valid, 1);
	groundeffect_sigma_wieselsberger(0.0325, &valid);
	assert_int_equal(valid, 0);
	groundeffect_sigma_wieselsberger(0.2495, &valid);
	assert_int_equal(valid, 1);
	groundeffect_sigma_wieselsberger(0.2505, &valid);
	assert_int_equal(valid, 0);
	assert_double_equal(groundeffect_sigma_wieselsberger(1e300, NULL), 1.0 + 1.32 / 7.4, 1e-15);
	assert_double_equal(groundeffect_sigma_wieselsberger(1e15, NULL), 1.0 + 1.32 / 7.4, 1e-14);
}

/*
 * Side-edge factor [aerodynamics.md sec. 2, D]: F = 0.15250 / 0.40467 /
 * 0.67635 / 0.78345 / 0.83756 for AR 1 / 2 / 4 / 6 / 8 (to the printed
 * 5e-6); about 1 - 1.2995/AR for AR >= 3 (checked at AR 20 to 1e-4: the
 * asymptote's neglected terms are exponentially small); 1 at AR inf.
 */
static void
test_side_edge_factor(void **state)
{
	assert_double_equal(groundeffect_side_edge_factor(1.0), 0.15250, 5e-6);
	assert_double_equal(groundeffect_side_edge_factor(2.0), 0.40467, 5e-6);
	assert_double_equal(groundeffect_side_edge_factor(4.0), 0.67635, 5e-6);
	assert_double_equal(groundeffect_side_edge_factor(6.0), 0.78345, 5e-6);
	assert_double_equal(groundeffect_side_edge_factor(8.0), 0.83756, 5e-6);
	assert_double_equal(groundeffect_side_edge_factor(20.0), 1.0 - 1.2995 / 20.0, 1e-4);
	assert_double_equal(groundeffect_side_edge_factor(INFINITY), 1.0, 0.0);
	assert_true(isnan(groundeffect_side_edge_factor(0.0)));
	assert_true(isnan(groundeffect_side_edge_factor(1e-300)));
	/* small AR: F -> 0 (all pressure leaks out at the sides) */
	assert_true(groundeffect_side_edge_factor(0.05) < 0.01);
	/*
	 * Against aerodynamics.md sec. 2's own series (the code sums another
	 * arrangement of it, beta(4) less a fast remainder), summed here
	 * directly in long double to n = 10^6, where the alternating tail is
	 * below 1/(2n)^3 = 1.3e-19; at AR 0.05 (the least a [wing] may have)
	 * up to AR 2.5.  Tolerance 1e-12, rounding left to both.
	 */
	{
		static const double ars[] = { 0.05, 0.3, 1.0, 2.5 };
		int i, n;

		for (i = 0; i < 4; i++) {
			long double sum = 0.0L, k, ar = ars[i];

			for (n = 1000000; n >= 0; n--) {	/* smallest terms first */
				k = 2.0L * n + 1.0L;
				sum += (n % 2 ? -1.0L : 1.0L) / (k * k * k) *
				    (1.0L - 4.0L / (k * M_PI * ar) * tanhl(k * M_PI * ar / 4.0L));
			}
			assert_double_equal(groundeffect_side_edge_factor(ars[i]),
			    (double)(32.0L / (M_PI * M_PI * M_PI) * sum), 1e-12);
		}
	}
}

/* Bad inputs: a status, never NaN, outputs untouched. */
static void
test_bad_inputs(void **state)
{
	struct section s;
	struct groundeffect_gap g;
	struct groundeffect_channel c;

	section_flat_plate(&s);
	assert_int_equal(groundeffect_gap_prepare(&s, 0, &g), 0);
	memset(&c, 0x5a, sizeof c);
	assert_int_equal(groundeffect_channel_eval(&g, NAN, 0.05, &c), AERO_EINVAL);
	assert_int_equal(groundeffect_channel_eval(&g, 0.1, NAN, &c), AERO_EINVAL);
	assert_int_equal(groundeffect_channel_eval(&g, 0.1, 80 * DEG, &c), AERO_EINVAL);
	assert_int_equal(groundeffect_channel_eval(&g, -INFINITY, 0.05, &c), AERO_EINVAL);
	{
		unsigned char *p = (unsigned char *)&c;
		size_t i;

		for (i = 0; i < sizeof c; i++)
			assert_int_equal(p[i], 0x5a);
	}
	/* the gap closing: raised to the floor, finite, flagged */
	assert_int_equal(groundeffect_channel_eval(&g, 0.1, -10 * DEG, &c), AERO_OUT_OF_RANGE);
	assert_int_equal(c.clamped, 1);
	assert_true(isfinite(c.cl) && isfinite(c.cm_qc));
	assert_double_equal(c.hmin_over_c, GROUNDEFFECT_GAP_FLOOR, 1e-15);
	assert_int_equal(groundeffect_channel_eval(&g, -0.5, 2 * DEG, &c), AERO_OUT_OF_RANGE);
	assert_true(isfinite(c.cl));
	/* absurd heights: finite, tending to free air */
	assert_int_equal(groundeffect_channel_eval(&g, 1e300, 4 * DEG, &c), AERO_OK);
	assert_true(isfinite(c.cl) && fabs(c.cl) < 1e-200 && isfinite(c.cm_qc));
	assert_int_equal(groundeffect_channel_eval(&g, 1e-300, 4 * DEG, &c), AERO_OUT_OF_RANGE);
	assert_true(isfinite(c.cl) && isfinite(c.cm_qc));
	/* free air */
	assert_int_equal(groundeffect_channel_eval(&g, INFINITY, 4 * DEG, &c), AERO_OK);
	assert_true(c.cl == 0.0 && c.cm_qc == 0.0);
	/* a gap without the padding _gap_prepare adds: refused, untouched */
	memset(&c, 0x5a, sizeof c);
	g.xf[g.n + GROUNDEFFECT_PAD - 1] = 0.5;
	assert_int_equal(groundeffect_channel_eval(&g, 0.1, 0.05, &c), AERO_EINVAL);
	assert_int_equal(((unsigned char *)&c)[0], 0x5a);
}

/* Bit for bit: every field of two channel results. */
static int
same_bits(const struct groundeffect_channel *a, const struct groundeffect_channel *b)
{
	return memcmp(&a->cl, &b->cl, sizeof a->cl) == 0 &&
	    memcmp(&a->dcl_dh, &b->dcl_dh, sizeof a->dcl_dh) == 0 &&
	    memcmp(&a->cm_qc, &b->cm_qc, sizeof a->cm_qc) == 0 &&
	    memcmp(&a->h_over_c, &b->h_over_c, sizeof a->h_over_c) == 0 &&
	    memcmp(&a->hmin_over_c, &b->hmin_over_c, sizeof a->hmin_over_c) == 0 &&
	    a->converging == b->converging && a->clamped == b->clamped;
}

/*
 * _eval takes the AVX copy of the panel sums where the processor has it;
 * it must give the bits of the baseline copy (_eval_base) in every state:
 * sections with every point count modulo 4 (the padding panels), both
 * depth conventions, heights from touching (clamped) to far, angles from
 * a converging gap to steep panels (the log form).  On a processor
 * without AVX both are the baseline and this only checks the padding.
 * And against GSL's adaptive quadrature of the same polyline (to 1e-13)
 * wherever the gap is open and the section within two chords: 1e-11,
 * relative (the four partial sums change the rounding, nothing else).
 */
static void
test_kernels_same_bits(void **state)
{
	static const double hb[] = { -0.05, 0.0005, 0.01, 0.05, 0.167, 0.5, 0.99, 1.5, 10, 1e6 };
	static const double ad[] = { -10, -4, -1, 0, 0.5, 3, 8, 15, 25 };
	static const char *code[] = { "4412", "0012", "6409" };
	static struct section s;
	static struct groundeffect_gap g;
	struct groundeffect_workspace *w = groundeffect_workspace_new();
	int sec, sd, i, j, n = 0, npts;

	assert_non_null(w);
	for (sec = 0; sec < 14; sec++) {
		if (sec == 0)
			section_flat_plate(&s);
		else if (sec == 1)
			load_airfoil("clarky.dat", &s);
		else {
			npts = sec < 6 ? SECTION_NACA_PTS : 14 + sec;	/* 20 .. 27 */
			assert_int_equal(section_naca4(code[sec % 3], npts, &s, NULL), 0);
		}
		for (sd = 0; sd < 2; sd++) {
			assert_int_equal(groundeffect_gap_prepare(&s, sd, &g), 0);
			for (i = 0; i < (int)UTIL_ARRAY_LEN(hb); i++)
				for (j = 0; j < (int)UTIL_ARRAY_LEN(ad); j++) {
					struct groundeffect_channel a, b, q;
					int ra = groundeffect_channel_eval(&g, hb[i], ad[j] * DEG, &a);
					int rb = groundeffect_channel_eval_base(&g, hb[i], ad[j] * DEG, &b);

					assert_int_equal(ra, rb);
					assert_true(ra != AERO_EINVAL);
					if (!same_bits(&a, &b)) {
						print_error("section %d depth %d h %g alpha %g: cl %.17g / %.17g\n",
						    sec, sd, hb[i], ad[j], a.cl, b.cl);
						fail();
					}
					if (hb[i] > 0.0 && hb[i] < 2.0 && !a.clamped) {
						assert_int_equal(groundeffect_channel_quad(&g, hb[i],
						    ad[j] * DEG, 1e-13, 1e-13, w, &q), ra);
						assert_double_equal(q.cl, a.cl, 1e-11 * (1 + fabs(a.cl)));
						assert_double_equal(q.cm_qc, a.cm_qc, 1e-11 * (1 + fabs(a.cm_qc)));
					}
					n++;
				}
		}
	}
	assert_int_equal(n, 14 * 2 * 10 * 9);
	groundeffect_workspace_free(w);
}

/*
 * GSL_EROUND from qagp with a good estimate (Glenn Martin 3, signed depth,
 * 16.9 deg, h/c 0.0040552, tolerances 1e-11: the moment integral ends in
 * round-off with an error estimate of 1.3e-10): kept, quad_rounded set,
 * and within 1e-8 (GROUNDEFFECT_QUAD_ROUNDOFF_TOL) of the exact panel sum
 * it converges to; an ordinary state has quad_rounded 0.  The old code
 * refused the state (AERO_EINVAL).
 */
static void
test_quad_roundoff(void **state)
{
	static struct section s;
	static struct groundeffect_gap g;
	struct groundeffect_workspace *w = groundeffect_workspace_new();
	struct groundeffect_channel q, e;

	(void)state;
	assert_non_null(w);
	load_airfoil("glennmartin3.dat", &s);
	assert_int_equal(groundeffect_gap_prepare(&s, 1, &g), 0);
	assert_int_equal(groundeffect_channel_quad(&g, 0.0040551999668446553, 16.9 * DEG, 1e-11,
	    1e-11, w, &q), AERO_OK);
	assert_int_equal(groundeffect_channel_eval(&g, 0.0040551999668446553, 16.9 * DEG, &e),
	    AERO_OK);
	assert_int_equal(q.quad_rounded, 1);
	assert_double_equal(q.cl, e.cl, GROUNDEFFECT_QUAD_ROUNDOFF_TOL);
	assert_double_equal(q.cm_qc, e.cm_qc, GROUNDEFFECT_QUAD_ROUNDOFF_TOL);
	/*
	 * Round-off with an error estimate beyond the tolerance is a failure,
	 * *out untouched: 18 deg at the floor, where GSL stops the moment's
	 * integral on round-off with an estimate of 2.7e-8 (this machine,
	 * gcc and clang, -O2 and -O3), against the 1e-8 kept.
	 */
	q.cl = 12345.0;
	assert_int_equal(groundeffect_channel_quad(&g, GROUNDEFFECT_GAP_FLOOR, 18.0 * DEG, 1e-11,
	    1e-11, w, &q), AERO_EINVAL);
	assert_true(q.cl == 12345.0);
	assert_int_equal(groundeffect_channel_quad(&g, 0.1, 4.0 * DEG, 1e-11, 1e-11, w, &q), AERO_OK);
	assert_int_equal(q.quad_rounded, 0);
	assert_int_equal(groundeffect_channel_eval(&g, 0.1, 4.0 * DEG, &e), AERO_OK);
	assert_int_equal(e.quad_rounded, 0);
	groundeffect_workspace_free(w);
}

/*
 * The table (groundeffect_table_*) against the exact sum it caches, on a
 * deterministic spread of 20,000 states over and beyond its domain: C'_L
 * within 2e-5 and C'_m within 1e-5 (groundeffect.h states the measured
 * maxima 1.1e-5 and 4e-6; the bound held is about twice that), statuses
 * and clamping identical, and the converging flag, least gap and dcl_dh
 * as below.
 */
static void
test_table_matches_exact(void **state)
{
	static struct section s;
	static struct groundeffect_gap g;
	static struct groundeffect_table t;
	struct groundeffect_channel a, b;
	int k, i, ok_cells, nconv = 0, nderiv = 0;

	for (k = 0; k < 2; k++) {
		if (k == 0)
			assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &s, NULL), 0);
		else
			load_airfoil("glennmartin3.dat", &s);
		assert_int_equal(groundeffect_gap_prepare(&s, k, &g), 0);
		assert_int_equal(groundeffect_table_build(&g, &t), 0);
		ok_cells = t.ncells_ok;
		assert_true(ok_cells > (GROUNDEFFECT_TABLE_NA - 3) * (GROUNDEFFECT_TABLE_NH - 3) / 2);
		for (i = 0; i < 20000; i++) {
			/* quasi-random (golden-ratio) points: alpha -12..22 deg, h-bar 0.01..15 */
			double u = fmod(i * 0.6180339887498949, 1.0), v = fmod(i * 0.7548776662466927, 1.0);
			double al = (-12.0 + 34.0 * u) * DEG, hb = exp(log(0.01) + (log(15.0) - log(0.01)) * v);
			int sa = groundeffect_table_eval(&t, &g, hb, al, &a);
			int sb = groundeffect_channel_eval(&g, hb, al, &b);

			assert_int_equal(sa, sb);
			assert_int_equal(a.clamped, b.clamped);
			if (fabs(a.cl - b.cl) > 2e-5 || fabs(a.cm_qc - b.cm_qc) > 1e-5)
				fail_msg("alpha %.3f deg h/c %.4f: table %.8f %.8f exact %.8f %.8f", al / DEG,
				    hb, a.cl, a.cm_qc, b.cl, b.cm_qc);
			/*
			 * The least gap and whether the gap narrows ahead of the
			 * trailing edge come from the gap itself by _eval's
			 * expression: the same to rounding (1e-15 chord), the flag
			 * identical (before, an interpolated least gap called 4,800-7,900
			 * of these states converging where _eval did not).
			 */
			if (a.converging != b.converging)
				fail_msg("alpha %.3f deg h/c %.4f: converging table %d exact %d", al / DEG, hb,
				    a.converging, b.converging);
			assert_double_equal(a.hmin_over_c, b.hmin_over_c, 1e-15);
			nconv += b.converging;
			/*
			 * dcl_dh formed where _eval forms it, the interpolant's
			 * derivative within 2e-4 + 1 % of _eval's exact one (the
			 * largest error seen is half of that, 1e-4 absolute near
			 * its zero crossings, 0.4 % elsewhere)
			 */
			if (b.dcl_dh == 0.0) {
				assert_true(a.dcl_dh == 0.0);
			} else {
				double e = fabs(a.dcl_dh - b.dcl_dh) / (2e-4 + 0.01 * fabs(b.dcl_dh));

				if (e > 1.0)
					fail_msg("alpha %.3f deg h/c %.4f: dcl_dh table %.6g exact %.6g",
					    al / DEG, hb, a.dcl_dh, b.dcl_dh);
				nderiv++;
			}
		}
	}
	/* both kinds of state and many derivatives were met (25,557 and 11,232) */
	assert_true(nconv > 10000 && nconv < 30000 && nderiv > 5000);
	/* bad input is refused through the table too */
	assert_int_equal(groundeffect_table_eval(&t, &g, NAN, 0.05, &a), AERO_EINVAL);
}

/*
 * d C'_L / d h-bar of the panel sum against a central difference of the
 * sum itself (step 1e-6 h-bar: truncation ~1e-12, rounding ~1e-10), for
 * NACA 4412 and 0012 at angles from -6 to 10 deg and heights 0.03-0.9,
 * where the gap narrows forward (converging); its sign says whether the
 * lift grows (-) or falls (+, suction) as the wing nears the water, which
 * the vehicle equilibrium relies on (aero.h, suction).  Where the gap
 * widens all the way forward the lift must grow as it nears (the
 * difference <= 0) and no derivative is formed.  The table's derivative
 * (a difference of the interpolant within its cell) within 2 % or 1e-3.
 * Clamped states report 0: the section is held at the floor there.
 */
static void
test_height_derivative(void **state)
{
	static struct section s;
	static struct groundeffect_gap g;
	static struct groundeffect_table t;
	static const double al_deg[] = { -6, -2, 0, 3, 10 }, hb[] = { 0.03, 0.1, 0.3, 0.9 };
	struct groundeffect_channel c, cp, cm, ct;
	int k, i, j, widening = 0, positive = 0;

	(void)state;
	for (k = 0; k < 2; k++) {
		assert_int_equal(section_naca4(k ? "0012" : "4412", SECTION_NACA_PTS, &s, NULL), 0);
		assert_int_equal(groundeffect_gap_prepare(&s, 1, &g), 0);
		assert_int_equal(groundeffect_table_build(&g, &t), 0);
		for (i = 0; i < 5; i++)
			for (j = 0; j < 4; j++) {
				double a = al_deg[i] * DEG, d = 1e-6, fd;

				if (groundeffect_channel_eval(&g, hb[j], a, &c) != AERO_OK)
					continue;	/* touching: clamped, derivative 0 (below) */
				assert_int_equal(groundeffect_channel_eval(&g, hb[j] + d, a, &cp), AERO_OK);
				assert_int_equal(groundeffect_channel_eval(&g, hb[j] - d, a, &cm), AERO_OK);
				fd = (cp.cl - cm.cl) / (2 * d);
				if (!c.converging) {
					/* widening gap: lift grows as it nears, no derivative formed */
					assert_true(fd < 1e-9 && c.dcl_dh == 0);
					widening++;
					continue;
				}
				assert_double_equal(c.dcl_dh, fd, 1e-7 + 1e-6 * fabs(fd));
				positive += c.dcl_dh > 0;
				assert_true(groundeffect_table_eval(&t, &g, hb[j], a, &ct) >= 0);
				if (ct.converging)
					assert_double_equal(ct.dcl_dh, c.dcl_dh, 1e-3 + 0.02 * fabs(c.dcl_dh));
			}
	}
	assert_true(widening > 0 && positive > 0);
	/* clamped: the gap closed at -6 deg and h-bar 0.01, derivative 0 */
	assert_int_equal(groundeffect_channel_eval(&g, 0.01, -6 * DEG, &c), AERO_OUT_OF_RANGE);
	assert_true(c.clamped && c.dcl_dh == 0);
	/* beyond GROUNDEFFECT_SUCTION_HBAR the derivative is not formed */
	assert_int_equal(groundeffect_channel_eval(&g, 1.5, -2 * DEG, &c), AERO_OK);
	assert_true(c.converging && c.dcl_dh == 0);
}

/* The analytic gap under a parabolic camber plate y = 4 m x (1 - x) at
 * alpha 0 (signed depth: the surface is above the chord, the gap wider). */
struct arc {
	double m, hb;
};

static double
arc_cp(double x, void *p)
{
	const struct arc *a = p;
	double h = a->hb + 4.0 * a->m * x * (1.0 - x);

	return 1.0 - a->hb * a->hb / (h * h);
}

/*
 * A concave lower surface (a zero-thickness parabolic camber plate, 6 %
 * camber, h/c 0.1, alpha 0): the seed's |f| narrows the gap and gives
 * suction; the signed depth widens it and gives pressure.  The signed
 * result against GSL quadrature of the analytic shape, independent of
 * the section code: 201 stations leave a polyline error of about 1e-5;
 * tolerance 1e-4.
 */
static void
test_concave_lower_surface(void **state)
{
	static struct section s;
	static struct groundeffect_gap g;
	struct groundeffect_channel c0, c1;
	struct util_err err;
	struct arc a = { 0.06, 0.1 };
	gsl_integration_workspace *w = gsl_integration_workspace_alloc(100);
	gsl_function f = { arc_cp, &a };
	char *text = malloc(32768);
	size_t len = 0;
	double ref, e;
	int i;

	assert_non_null(text);
	assert_non_null(w);
	len += (size_t)snprintf(text + len, 32768 - len, "camber plate\n");
	for (i = 200; i >= 0; i--) {
		double x = 0.5 * (1.0 - cos(M_PI * i / 200.0));

		len += (size_t)snprintf(text + len, 32768 - len, "%.10f %.10f\n", x, 4 * a.m * x * (1 - x));
	}
	for (i = 1; i <= 200; i++) {
		double x = 0.5 * (1.0 - cos(M_PI * i / 200.0));

		len += (size_t)snprintf(text + len, 32768 - len, "%.10f %.10f\n", x, 4 * a.m * x * (1 - x));
	}
	assert_int_equal(section_parse_text(text, "arc.dat", &s, &err), 0);
	free(text);
	assert_int_equal(groundeffect_gap_prepare(&s, 0, &g), 0);
	assert_int_equal(groundeffect_channel_eval(&g, a.hb, 0.0, &c0), AERO_OK);
	assert_int_equal(groundeffect_gap_prepare(&s, 1, &g), 0);
	assert_int_equal(groundeffect_channel_eval(&g, a.hb, 0.0, &c1), AERO_OK);
	assert_true(c0.cl < 0.0);	/* the seed's |f|: Venturi suction */
	assert_true(c1.cl > 0.0);	/* the true gap: ram pressure */
	assert_int_equal(gsl_integration_qags(&f, 0.0, 1.0, 1e-12, 1e-12, 100, w, &ref, &e), 0);
	gsl_integration_workspace_free(w);
	assert_double_equal(c1.cl, ref, 1e-4);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_flat_plate_closed_form),
		cmocka_unit_test(test_flat_plate_moment),
		cmocka_unit_test(test_real_sections),
		cmocka_unit_test(test_channel_trig),
		cmocka_unit_test(test_suction_possible),
		cmocka_unit_test(test_helmbold),
		cmocka_unit_test(test_sigma_factors),
		cmocka_unit_test(test_side_edge_factor),
		cmocka_unit_test(test_bad_inputs),
		cmocka_unit_test(test_kernels_same_bits),
		cmocka_unit_test(test_table_matches_exact),
		cmocka_unit_test(test_quad_roundoff),
		cmocka_unit_test(test_height_derivative),
		cmocka_unit_test(test_concave_lower_surface),
	};

	gsl_set_error_handler_off();
	return cmocka_run_group_tests(tests, NULL, NULL);
}
