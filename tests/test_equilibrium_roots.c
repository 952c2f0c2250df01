/*
 * test_equilibrium_roots.c - equilibrium_roots and predict_roots_at: every
 * root of the pitch residual at one speed, held to the solver it extends
 * (its lowest stable root is equilibrium_planing's trim), to its own
 * definition (each root's residual from equilibrium_at_trim is as small as
 * the tolerance implies, the stiffness's sign is the residual's on either
 * side), to a layout with an unstable root and a fold, and to bad input.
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
#include "tests/lib_vehicle.h"

#define DEG (M_PI / 180.0)
#define MAXR 32

/* The default vehicle, its main wing moved to x_m when not NULL. */
static struct vehicle *
load_default(const char *x_m)
{
	struct vehicle_override ov = { "wing.main.x_m", x_m };

	return test_vehicle_load(&ov, x_m != NULL);
}

static int
roots_at(const struct vehicle *v, const struct vehicle_scale *vs, double fn, enum predict_scale ps,
    double tol, struct equilibrium_root *r)
{
	return equilibrium_roots(v, vs, vehicle_speed_at_fn(v, ps, fn), vs->density_kgpm3,
	    vs->viscosity_m2ps, tol, 100, r, MAXR);
}

static double
residual(const struct vehicle *v, const struct vehicle_scale *vs, double speed, double tau)
{
	struct equilibrium_result g;

	assert_true(equilibrium_at_trim(v, vs, speed, vs->density_kgpm3, vs->viscosity_m2ps, tau,
	    &g) >= 0);
	return g.bal.moment_nm;
}

/*
 * The checks every root must pass, independent of how it was found:
 * - in increasing trim, inside 0.2 .. 20 deg;
 * - its residual from equilibrium_at_trim at most |dM/dtau| tol: the
 *   refined trim lies within tol of the true root (Brent's final bracket
 *   is narrower than tol and holds both), and M is linear over tol to
 *   well under 1 % (the stiffness at steps of 1e-5 .. 1e-3 of the trim
 *   agrees to 0.6 %, equilibrium_roots.c), so |M| <= |k| tol; the bound
 *   holds that with no margin;
 * - the residual 5 tol below and above has the signs the stiffness says
 *   (k < 0: bow-up below, bow-down above), and stable is k < 0: 5 tol is
 *   past the root's own error of tol and below the least grid step
 *   (2.3 % of 0.2 deg, 8e-5 rad), so no other root lies between;
 * - the state is the one equilibrium_at_trim gives at that trim.
 */
static void
check_roots(const struct vehicle *v, const struct vehicle_scale *vs, double speed, double tol,
    const struct equilibrium_root *r, int n, const char *what)
{
	int k;

	for (k = 0; k < n; k++) {
		double m, below, above, kk = r[k].stiffness_nm_per_rad;
		struct equilibrium_result g;

		if (k > 0 && !(r[k].trim_rad > r[k - 1].trim_rad))
			fail_msg("%s: root %d at %.5f deg not above root %d", what, k,
			    r[k].trim_rad / DEG, k - 1);
		assert_true(r[k].trim_rad >= 0.2 * DEG && r[k].trim_rad <= 20 * DEG);
		assert_true(equilibrium_at_trim(v, vs, speed, vs->density_kgpm3, vs->viscosity_m2ps,
		    r[k].trim_rad, &g) >= 0);
		m = g.bal.moment_nm;
		assert_true(m == r[k].state.bal.moment_nm);
		assert_true(g.att.lambda == r[k].state.att.lambda);
		assert_int_equal(g.airborne, r[k].airborne);
		if (!(fabs(m) <= fabs(kk) * tol))
			fail_msg("%s: root %d at %.5f deg: residual %g N m, bound |k| tol %g", what, k,
			    r[k].trim_rad / DEG, m, fabs(kk) * tol);
		below = residual(v, vs, speed, r[k].trim_rad - 5 * tol);
		above = residual(v, vs, speed, r[k].trim_rad + 5 * tol);
		if (kk < 0 ? !(below > 0 && above < 0) : !(below < 0 && above > 0))
			fail_msg("%s: root %d at %.5f deg: stiffness %g but M %g below, %g above",
			    what, k, r[k].trim_rad / DEG, kk, below, above);
		assert_int_equal(r[k].stable, kk < 0);
	}
}

/*
 * The lowest stable root is equilibrium_planing's trim, at Fn_vol 2 ..
 * 8.5 in 0.5 on the default vehicle at full and model scale, and every
 * root passes check_roots.  Both solvers close a bracket narrower than
 * tol around the same root and answer an iterate inside it, so the two
 * trims differ by less than 2 tol; where planing finds none (status < 0)
 * there is no stable root.  The two are independent codes: this one
 * evaluates every trim in full, equilibrium.c estimates scan signs.
 */
static void
test_lowest_stable_is_planing(void **state)
{
	struct vehicle *v = load_default(NULL);
	const double tol = 1e-5;
	int sc, i, k, compared = 0;

	(void)state;
	for (sc = 0; sc < 2; sc++) {
		const struct vehicle_scale *vs = sc ? &v->model : &v->full;
		enum predict_scale ps = sc ? PREDICT_MODEL : PREDICT_FULL;

		for (i = 0; i <= 13; i++) {
			double fn = 2.0 + 0.5 * i, spd = vehicle_speed_at_fn(v, ps, fn);
			struct equilibrium_root r[MAXR];
			struct equilibrium_result p;
			char what[64];
			int n, st, low = -1;

			st = equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, tol,
			    100, &p);
			n = roots_at(v, vs, fn, ps, tol, r);
			assert_true(n >= 0 && n <= MAXR);
			snprintf(what, sizeof(what), "scale %d Fn_vol %.1f", sc, fn);
			check_roots(v, vs, spd, tol, r, n, what);
			for (k = 0; k < n && low < 0; k++)
				if (r[k].stable)
					low = k;
			if (st < 0) {
				if (low >= 0)
					fail_msg("%s: planing none, roots a stable one at %.5f deg", what,
					    r[low].trim_rad / DEG);
				continue;
			}
			if (low < 0)
				fail_msg("%s: planing %.5f deg, no stable root", what,
				    p.att.trim_rad / DEG);
			/* cppcheck-suppress negativeIndex ; low >= 0 (fail_msg above) */
			if (!(fabs(r[low].trim_rad - p.att.trim_rad) < 2 * tol))
				fail_msg("%s: lowest stable root %.6f deg, planing %.6f deg", what,
				    r[low].trim_rad / DEG, p.att.trim_rad / DEG);
			assert_int_equal(r[low].airborne, p.airborne);
			compared++;
		}
	}
	/* at model scale the branch ends in a gap before Fn_vol 8.5: most points, not all */
	assert_true(compared >= 24);
	vehicle_free(v);
}

/*
 * A layout with two roots: the main wing moved forward to x_m -1.3 m (as
 * --vary applies it).  A lead's probe found at Fn_vol 8 a stable root near
 * 1.0 deg and an unstable one near 6.4 deg, both on the water; held here to
 * their structure, not those digits.  From Fn_vol 8 to 8.5 the two close
 * in (the fold approaching), and at Fn_vol 9 the water-borne roots are gone:
 * the fold has passed and no trim keeps the hull on the water.
 */
static void
test_two_roots_and_fold(void **state)
{
	struct vehicle *v = load_default("-1.3");
	struct equilibrium_root r8[MAXR], r85[MAXR], r9[MAXR];
	const double tol = 1e-5;
	int n8, n85, n9, k;

	(void)state;
	n8 = roots_at(v, &v->full, 8.0, PREDICT_FULL, tol, r8);
	assert_int_equal(n8, 2);
	check_roots(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 8.0), tol, r8, n8, "x_m -1.3 Fn 8");
	assert_true(r8[0].stable && !r8[0].airborne && r8[0].stiffness_nm_per_rad < 0);
	assert_true(!r8[1].stable && !r8[1].airborne && r8[1].stiffness_nm_per_rad > 0);
	assert_true(r8[0].state.load_n > 0 && r8[1].state.load_n > 0);
	/* the upper root runs on far less hull: the wings carry more at the higher trim */
	assert_true(r8[1].state.att.lambda < r8[0].state.att.lambda);

	n85 = roots_at(v, &v->full, 8.5, PREDICT_FULL, tol, r85);
	assert_int_equal(n85, 2);
	check_roots(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 8.5), tol, r85, n85,
	    "x_m -1.3 Fn 8.5");
	assert_true(r85[0].stable && !r85[1].stable && !r85[0].airborne && !r85[1].airborne);
	assert_true(r85[1].trim_rad - r85[0].trim_rad < r8[1].trim_rad - r8[0].trim_rad);

	n9 = roots_at(v, &v->full, 9.0, PREDICT_FULL, tol, r9);
	assert_true(n9 >= 0 && n9 <= MAXR);
	for (k = 0; k < n9; k++)
		assert_true(r9[k].airborne);
	/* and the solver agrees: nothing on the water there */
	{
		struct equilibrium_result p;
		int st = equilibrium_planing(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 9.0),
		    v->full.density_kgpm3, v->full.viscosity_m2ps, tol, 100, &p);

		assert_true(st < 0 || p.airborne);
	}
	vehicle_free(v);
}

/*
 * A jump is no root.  With a wing in suction the heave balance can switch
 * between two wetted lengths from one trim to the next, and the residual
 * then steps from bow-up to bow-down without passing zero.  The seventh
 * layout of test_predict's reference drawing (REF_SEED, its overrides
 * written out here) has such a step near 4.2 deg at Fn_vol 5: shown here
 * by bisection in full (equilibrium_at_trim) to 1e-9 rad, where the
 * residual still changes by more than half its change over 4.0 .. 4.4 deg.
 * equilibrium_roots must report no root there (equilibrium_planing finds
 * no equilibrium at all at that speed); without the jump test it reported
 * a stable root at 4.2028 deg.
 */
/* The seventh layout of test_predict's reference drawing (REF_SEED), written out. */
static const struct vehicle_override layout7_ov[] = {
	{ "wing.main.incidence_deg", "12.0521" }, { "wing.main.x_m", "-1.91241" },
	{ "wing.main.te_height_m", "0.544172" }, { "wing.tail.incidence_deg", "-3.89072" },
	{ "wing.tail.x_m", "3.79356" }, { "wing.tail.te_height_m", "0.466045" },
	{ "thrust.offset_m", "-1.89262" }, { "thrust.angle_deg", "3.13211" },
	{ "hull.vcg_m", "0.745051" }, { "hull.frontal_area_m2", "4.04274" },
	{ "wing.main.airfoil", "naca3412" }, { "wing.tail.airfoil", "naca3412" },
};

static void
test_jump_is_no_root(void **state)
{
	const struct vehicle_override *ov = layout7_ov;
	struct vehicle *v;
	struct equilibrium_root r[MAXR];
	struct equilibrium_result p;
	double spd, a = 4.0 * DEG, b = 4.4 * DEG, ma, mb, wide;
	int n, k;

	(void)state;
	v = test_vehicle_load(ov, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 5.0);
	ma = residual(v, &v->full, spd, a);
	mb = residual(v, &v->full, spd, b);
	assert_true(ma > 0 && mb <= 0);
	wide = ma - mb;
	while (b - a > 1e-9) {
		double c = 0.5 * (a + b), mc = residual(v, &v->full, spd, c);

		if (mc > 0)
			a = c, ma = mc;
		else
			b = c, mb = mc;
	}
	assert_true(ma - mb > 0.5 * wide);	/* a step, not a root */
	n = roots_at(v, &v->full, 5.0, PREDICT_FULL, 1e-5, r);
	assert_true(n >= 0 && n <= MAXR);
	for (k = 0; k < n; k++)
		if (fabs(r[k].trim_rad - a) < 0.2 * DEG)
			fail_msg("a root at %.5f deg: the jump at %.5f deg", r[k].trim_rad / DEG, a / DEG);
	check_roots(v, &v->full, spd, 1e-5, r, n, "layout 7 Fn 5");
	assert_true(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, &p) < 0);
	vehicle_free(v);
}

/*
 * Layout 7 at full Fn_vol 6, the root beside a jump of the least heave
 * root (test_predict test_root_beside_jump).  The reference is a fine
 * scan independent of equilibrium.c, from the public bottom, wing and
 * balance calls (savitsky_attitude_at, equilibrium_aero_at, spray_whisker,
 * savitsky_balance_at): at each trim the least heave root by a scan up
 * from lambda 0 in steps of 1e-4 and bisection to 1e-15, M there, and
 * M's root by bisection to 1e-13 rad.  It gives: the least root jumps
 * between 2.569848 and 2.569850 deg from lambda 8.6465 (M +2.1468e6 N m)
 * to a pair born at lambda 1.4876 (M +161 N m); on the pair's lower
 * branch M crosses zero at 2.5698609506 deg, lambda 1.486424866; there
 * M is +5.7175 / -5.5868 N m at -/+ 1e-8 rad, a slope of -5.65e8 N m/rad;
 * at 2.56987 deg the least root is lambda 1.4858618 with M -77.107 N m.
 */
#define L7_ROOT_DEG 2.5698609506
#define L7_SLOPE_NM_PER_RAD (-5.65e8)

/*
 * --roots' stiffness at that root.  The central difference of +-1e-4 of
 * the trim reached across the jump, 1.2e-5 deg (4.8e-6 of the trim)
 * below the root, and said -2.394e11 N m/rad (M +2.1e6 across 2.6e-4
 * deg) at every tolerance; the difference must stay on the root's own
 * branch.  At tol 1e-8 rad the root is within 1e-8 rad of the scan's,
 * where the branch's slope (M like sqrt of the distance to the fold,
 * 2.15e-7 rad) differs from the reference by at most 2.3 %, and the
 * difference errs by at most 1.4 % beside a fold (equilibrium_roots.c):
 * 5 % of the reference.  At the default tolerance (first, as `tank
 * predict --roots` runs) the root lies further from the scan's, nearer
 * the fold, where the branch is steeper: there the stiffness is held to
 * M's own central secant over +-1e-9 of that trim (both ends on the lower
 * branch, lambda under 2), to the same 5 %.
 */
static void
test_stiffness_beside_jump(void **state)
{
	struct vehicle *v;
	struct equilibrium_root r[MAXR];
	struct equilibrium_result a, b;
	double spd, t, h, sec;
	int n;

	(void)state;
	v = test_vehicle_load(layout7_ov, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 6.0);
	n = roots_at(v, &v->full, 6.0, PREDICT_FULL, 1e-5, r);
	assert_int_equal(n, 1);
	t = r[0].trim_rad;
	h = 1e-9 * t;
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, t - h, &a) >= 0);
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, t + h, &b) >= 0);
	assert_true(a.att.lambda < 2 && b.att.lambda < 2);
	sec = (b.bal.moment_nm - a.bal.moment_nm) / (2 * h);
	if (!(fabs(r[0].stiffness_nm_per_rad / sec - 1) <= 0.05))
		fail_msg("tol 1e-5: root %.9f deg, stiffness %g N m/rad, M's secant there %g",
		    t / DEG, r[0].stiffness_nm_per_rad, sec);
	check_roots(v, &v->full, spd, 1e-5, r, n, "layout 7 Fn 6");
	n = roots_at(v, &v->full, 6.0, PREDICT_FULL, 1e-8, r);
	assert_int_equal(n, 1);
	assert_true(r[0].stable);
	if (!(fabs(r[0].stiffness_nm_per_rad / L7_SLOPE_NM_PER_RAD - 1) <= 0.05))
		fail_msg("tol 1e-8: root %.9f deg, stiffness %g N m/rad, the branch's %g",
		    r[0].trim_rad / DEG, r[0].stiffness_nm_per_rad, L7_SLOPE_NM_PER_RAD);
	vehicle_free(v);
}

/*
 * Heave closed beside the fold.  There the heave residual peaks at
 * +0.2 N (lambda 1.488 at 2.56987 deg) between the pair's roots, under
 * the inner solve's closure |g| <= 1e-5 W (0.65 N), so any wetted length
 * within about 0.005 of the peak passed for the least root and the pitch
 * residual (1.4e5 N m per unit lambda there) took whichever: at 2.56987
 * deg lambda 1.48721 and M +108 N m for the scan's 1.4858618 and
 * -77.107.  M stepped by up to 250 N m between neighbouring trims, so a
 * caller's tighter trim tolerance was not honoured: at tol 1e-7 rad the
 * planing trim was 2.3e-7 rad from the root, at 1e-8 there was no
 * equilibrium and no root at all.  The state must be the least root
 * (lambda to 1e-6, M to 1 N m: 1.4e5 N m per unit lambda times 7e-6),
 * and both solvers within their tolerance of the scan's root (the trim
 * to tol, the state's residual at most |slope| tol).
 */
static void
test_heave_closed_beside_fold(void **state)
{
	static const double tols[] = { 1e-7, 1e-8 };
	struct vehicle *v;
	struct equilibrium_result g;
	double spd;
	size_t i;

	(void)state;
	v = test_vehicle_load(layout7_ov, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 6.0);
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 2.56987 * DEG, &g) >= 0);
	if (!(fabs(g.att.lambda - 1.4858618) <= 1e-6 && fabs(g.bal.moment_nm + 77.107) <= 1.0))
		fail_msg("2.56987 deg: lambda %.7f, M %g N m; the least root 1.4858618, M -77.107",
		    g.att.lambda, g.bal.moment_nm);
	for (i = 0; i < sizeof(tols) / sizeof(tols[0]); i++) {
		struct equilibrium_root r[MAXR];
		struct equilibrium_result p;
		double tol = tols[i];
		int n, st;

		st = equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
		    v->full.viscosity_m2ps, tol, 100, &p);
		if (st < 0)
			fail_msg("tol %g: planing status %d, the root at %.10f deg", tol, st, L7_ROOT_DEG);
		if (!(fabs(p.att.trim_rad - L7_ROOT_DEG * DEG) <= tol))
			fail_msg("tol %g: planing %.10f deg, the root %.10f deg", tol,
			    p.att.trim_rad / DEG, L7_ROOT_DEG);
		assert_true(fabs(p.bal.moment_nm) <= fabs(L7_SLOPE_NM_PER_RAD) * tol * 1.05);
		n = roots_at(v, &v->full, 6.0, PREDICT_FULL, tol, r);
		if (n != 1)
			fail_msg("tol %g: %d roots, the scan one at %.10f deg", tol, n, L7_ROOT_DEG);
		if (!(fabs(r[0].trim_rad - L7_ROOT_DEG * DEG) <= tol))
			fail_msg("tol %g: root %.10f deg, the scan's %.10f deg", tol, r[0].trim_rad / DEG,
			    L7_ROOT_DEG);
		check_roots(v, &v->full, spd, tol, r, n, "layout 7 Fn 6");
	}
	vehicle_free(v);
}

/*
 * "No equilibrium" and "the model could not be evaluated" are told apart
 * (both were HYDRO_EINVAL).  Layout 7 at full Fn_vol 6.0 has a root, at
 * 5.0 only a jump (test_jump_is_no_root): HYDRO_EINVAL.  The default
 * vehicle at Fn_vol 3 in a water whose viscosity is NaN, which no bottom
 * evaluation accepts (savitsky.c's flow check; equilibrium_planing does
 * not check its water, predict_point_at does): EQUILIBRIUM_EVAL_FAILED,
 * out untouched, as for no equilibrium.
 */
static void
test_no_root_is_not_failure(void **state)
{
	struct vehicle *v;
	struct equilibrium_result p, keep;

	(void)state;
	v = test_vehicle_load(layout7_ov, 12);
	assert_int_equal(equilibrium_planing(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 5.0),
	    v->full.density_kgpm3, v->full.viscosity_m2ps, 1e-5, 100, &p), HYDRO_EINVAL);
	vehicle_free(v);
	v = load_default(NULL);
	memset(&p, 0x5a, sizeof(p));
	keep = p;
	assert_int_equal(equilibrium_planing(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 3.0),
	    v->full.density_kgpm3, NAN, 1e-5, 100, &p), EQUILIBRIUM_EVAL_FAILED);
	assert_memory_equal(&p, &keep, sizeof(p));
	vehicle_free(v);
}

/*
 * Where the hull meets the water the residual can step, with no heave
 * solve unsure.  The 215th layout of test_predict's reference drawing
 * (REF_SEED, written out here) at model scale, Fn_vol 9: clear of the
 * water up to 0.2128 deg (M +0.561 N m), there it touches with a wetted
 * length of 5.45 at once (N from 0, but D_f a of that length: M -0.955
 * N m); bisected in full (equilibrium_at_trim) to 1e-9 rad the residual
 * still changes by 1.5 N m, more than half its change over 0.2 .. 0.23
 * deg, a step.  equilibrium_planing ran its jump test only when a heave
 * solve had been unsure and kept 0.2125 deg as the trim; the lowest
 * stable root above the step is none (equilibrium_roots: one unstable
 * root, 1.68 deg), so no equilibrium.  A continuous kink where the hull
 * leaves the water stays a root: test_close_pairs (model Fn_vol 8.545).
 */
static void
test_touchdown_step_no_root(void **state)
{
	static const struct vehicle_override ov[] = {
		{ "wing.main.incidence_deg", "7.79903" }, { "wing.main.x_m", "-1.29753" },
		{ "wing.main.te_height_m", "0.266659" }, { "wing.tail.incidence_deg", "5.79947" },
		{ "wing.tail.x_m", "3.70845" }, { "wing.tail.te_height_m", "2.00939" },
		{ "thrust.offset_m", "-0.412634" }, { "thrust.angle_deg", "4.60829" },
		{ "hull.vcg_m", "0.698854" }, { "hull.frontal_area_m2", "4.76159" },
		{ "wing.main.airfoil", "naca5412" }, { "wing.tail.airfoil", "naca1412" },
	};
	struct vehicle *v;
	struct equilibrium_root r[MAXR];
	struct equilibrium_result p, ea, eb;
	double spd, a = 0.2 * DEG, b = 0.23 * DEG, ma, mb, wide;
	int n, k;

	(void)state;
	v = test_vehicle_load(ov, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 9.0);
	ma = residual(v, &v->model, spd, a);
	mb = residual(v, &v->model, spd, b);
	assert_true(ma > 0 && mb <= 0);
	wide = ma - mb;
	while (b - a > 1e-9) {
		double c = 0.5 * (a + b), mc = residual(v, &v->model, spd, c);

		if (mc > 0)
			a = c, ma = mc;
		else
			b = c, mb = mc;
	}
	assert_true(ma - mb > 0.5 * wide);	/* a step, not a root */
	assert_true(equilibrium_at_trim(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, a, &ea) >= 0);
	assert_true(equilibrium_at_trim(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, b, &eb) >= 0);
	assert_true(ea.airborne && !eb.airborne && eb.att.lambda > 1.0);
	assert_true(fabs(a / DEG - 0.2128) < 1e-4);
	n = roots_at(v, &v->model, 9.0, PREDICT_MODEL, 1e-5, r);
	assert_true(n >= 0 && n <= MAXR);
	check_roots(v, &v->model, spd, 1e-5, r, n, "layout 215 model Fn 9");
	for (k = 0; k < n; k++)
		assert_false(r[k].stable);
	k = equilibrium_planing(v, &v->model, spd, v->model.density_kgpm3, v->model.viscosity_m2ps,
	    1e-5, 100, &p);
	if (k >= 0)
		fail_msg("planing kept trim %.5f deg (the step at %.5f deg)", p.att.trim_rad / DEG,
		    a / DEG);
	assert_int_equal(k, HYDRO_EINVAL);
	vehicle_free(v);
}

/*
 * A smooth root is no jump, wherever Brent's bracket closes.  The 539th
 * layout of test_predict's reference drawing (REF_SEED, written out here;
 * its wings pull the hull down to 33 beams wetted, 50 times its weight on
 * the water) has a plain root at full scale, Fn_vol 6.5: the residual
 * falls through zero at 1.3804 deg, linearly (+7.7e3 N m at 1.3800 deg,
 * -2.2e5 at 1.3900: a slope of -1.3e9 N m/rad, 1.3e4 N m over a
 * tolerance; equilibrium_at_trim, by bisection), and equilibrium_planing
 * keeps it; at model scale, Fn_vol 4.5 and 8.5, two
 * more.  Brent's iterates there fell either side of the root 1e-16 rad
 * apart, where M is rounding noise (4e-6 and -2e-7 N m), and the jump
 * test, comparing changes over 1 and 21 such widths, took the noise for a
 * step: no root at all at model Fn_vol 8.5, where the table has one.  Tied
 * to where those iterates fell (as test_predict's test_exact_root_kept),
 * so a failure after a change of the model may mean only that it fell
 * elsewhere; the reference is planing's trim, to 2 tol, and check_roots.
 */
static void
test_smooth_root_kept(void **state)
{
	static const struct vehicle_override ov[] = {
		{ "wing.main.incidence_deg", "6.9654" }, { "wing.main.x_m", "-3.27035" },
		{ "wing.main.te_height_m", "0.621965" }, { "wing.tail.incidence_deg", "-9.77937" },
		{ "wing.tail.x_m", "3.55388" }, { "wing.tail.te_height_m", "0.392838" },
		{ "thrust.offset_m", "0.120058" }, { "thrust.angle_deg", "0.61857" },
		{ "hull.vcg_m", "0.992254" }, { "hull.frontal_area_m2", "6.37353" },
		{ "wing.main.airfoil", "naca0012" }, { "wing.tail.airfoil", "naca0012" },
	};
	static const struct {
		int model;
		double fn, trim_deg;	/* equilibrium_planing's, to 1e-4 deg */
	} pt[] = { { 0, 6.5, 1.3804 }, { 1, 4.5, 1.0529 }, { 1, 8.5, 1.6901 } };
	const double tol = 1e-5;
	struct vehicle *v;
	size_t i;

	(void)state;
	v = test_vehicle_load(ov, 12);
	for (i = 0; i < sizeof(pt) / sizeof(pt[0]); i++) {
		const struct vehicle_scale *vs = pt[i].model ? &v->model : &v->full;
		enum predict_scale ps = pt[i].model ? PREDICT_MODEL : PREDICT_FULL;
		double spd = vehicle_speed_at_fn(v, ps, pt[i].fn);
		struct equilibrium_root r[MAXR];
		struct equilibrium_result p;
		char what[64];
		int n, k, low = -1;

		snprintf(what, sizeof(what), "layout 539 scale %d Fn_vol %.1f", pt[i].model, pt[i].fn);
		assert_true(equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, tol,
		    100, &p) >= 0);
		assert_false(p.airborne);
		assert_true(fabs(p.att.trim_rad / DEG - pt[i].trim_deg) < 1e-4);
		n = roots_at(v, vs, pt[i].fn, ps, tol, r);
		assert_true(n >= 0 && n <= MAXR);
		check_roots(v, vs, spd, tol, r, n, what);
		for (k = 0; k < n && low < 0; k++)
			if (r[k].stable)
				low = k;
		if (low < 0 || !(fabs(r[low].trim_rad - p.att.trim_rad) < 2 * tol))
			fail_msg("%s: planing %.6f deg, lowest stable root %.6f deg (%d roots)", what,
			    p.att.trim_rad / DEG, low < 0 ? NAN : r[low].trim_rad / DEG, n);
	}
	vehicle_free(v);
}

/*
 * Two roots closer than a step of the coarse scan, and one beside the
 * point where the hull leaves the water:
 * - the default vehicle at model scale, Fn_vol 8.545: the bow-up stretch
 *   between the kink where the hull leaves the water and the wings' own
 *   trim is a few hundredths of a degree wide (equilibrium.c's comment:
 *   0.035 deg), under a grid step; both sides of the kink join the scan,
 *   so an unstable water-borne root and the stable airborne one just above
 *   it are both seen, and the stable one is equilibrium_planing's answer;
 * - the fourth layout of test_predict's reference drawing at model scale,
 *   Fn_vol 7.5: an unstable root and a stable one both below 1.025 deg,
 *   inside the first step of equilibrium_planing's 25-point scan (which
 *   therefore sees neither); the fine grid sees both.
 */
static void
test_close_pairs(void **state)
{
	static const struct vehicle_override ov[] = {
		{ "wing.main.incidence_deg", "6.63795" }, { "wing.main.x_m", "1.97363" },
		{ "wing.main.te_height_m", "0.721783" }, { "wing.tail.incidence_deg", "-1.83716" },
		{ "wing.tail.x_m", "5.00946" }, { "wing.tail.te_height_m", "2.91518" },
		{ "thrust.offset_m", "-0.534759" }, { "thrust.angle_deg", "4.90041" },
		{ "hull.vcg_m", "0.844776" }, { "hull.frontal_area_m2", "5.59317" },
		{ "wing.main.airfoil", "naca6412" }, { "wing.tail.airfoil", "naca3412" },
	};
	struct vehicle *v = load_default(NULL);
	struct equilibrium_root r[MAXR];
	struct equilibrium_result p;
	double spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 8.545);
	int n;

	(void)state;
	n = roots_at(v, &v->model, 8.545, PREDICT_MODEL, 1e-5, r);
	assert_int_equal(n, 2);
	check_roots(v, &v->model, spd, 1e-5, r, n, "model Fn 8.545");
	assert_true(!r[0].stable && !r[0].airborne && r[1].stable && r[1].airborne);
	assert_true(r[1].trim_rad - r[0].trim_rad < 0.1 * DEG);
	assert_true(equilibrium_planing(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, 1e-5, 100, &p) >= 0);
	assert_true(p.airborne && fabs(p.att.trim_rad - r[1].trim_rad) < 2e-5);
	vehicle_free(v);

	v = test_vehicle_load(ov, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 7.5);
	n = roots_at(v, &v->model, 7.5, PREDICT_MODEL, 1e-5, r);
	assert_true(n >= 2);
	check_roots(v, &v->model, spd, 1e-5, r, n, "layout 4 model Fn 7.5");
	assert_true(!r[0].stable && r[1].stable && !r[0].airborne && !r[1].airborne);
	assert_true(r[1].trim_rad < equilibrium_scan_trim(1));
	vehicle_free(v);
}

/*
 * A cold evaluation where the heave root lies far down: wings in the water
 * at a negative angle pull the hull down by many times the weight, and the
 * bracketed solve's search for a wetted length over the weight stopped at
 * lambda 200, so equilibrium_at_trim failed (HYDRO_EINVAL) where the
 * planing solve, warm-started from its last trim, had a state, and
 * equilibrium_roots failed for the whole speed.  Two layouts of a search
 * wider than test_predict's (mass, g, tail chord and method drawn too;
 * layouts 296 and 806 of 1,000, counted from 0):
 * - full scale Fn_vol 9, the scan's second trim (1.025 deg): the heave
 *   residual changes sign between lambda 39.0 and 39.5 (a scan of it in
 *   steps of 0.5 over 38..41 and of 10 up to 400), is below zero again
 *   from 40.5 (the wings clamped in the water, -2.7e8 N) and crosses again
 *   between 200 and 210; the search had doubled to 203.5 and given up.
 *   Now the least root, as the planing solve has it; equilibrium_roots
 *   finds one stable root, the planing trim (2.1815 deg, within 2 tol:
 *   both close a bracket narrower than tol).
 * - full scale Fn_vol 6.75, 0.831075 deg (a trim the planing solve
 *   evaluates, to those digits): the heave root is past 200 (258.86).
 */
static void
test_cold_root_past_cap(void **state)
{
	static const struct vehicle_override ov296[] = {
		{ "wing.main.incidence_deg", "-0.865019" }, { "wing.main.x_m", "1.33811" },
		{ "wing.main.te_height_m", "0.577314" }, { "wing.tail.incidence_deg", "-13.1447" },
		{ "wing.tail.x_m", "9.74246" }, { "wing.tail.te_height_m", "2.50898" },
		{ "thrust.offset_m", "-1.81218" }, { "thrust.angle_deg", "-2.37147" },
		{ "hull.vcg_m", "0.92678" }, { "hull.frontal_area_m2", "3.22759" },
		{ "hull.mass_kg", "4198.61" }, { "wing.tail.chord_m", "2.14824" },
		{ "environment.g_mps2", "10.8971" }, { "aero.method", "amiri2014" },
		{ "wing.main.airfoil", "naca0012" }, { "wing.tail.airfoil", "naca2412" },
	};
	static const struct vehicle_override ov806[] = {
		{ "wing.main.incidence_deg", "-3.2364" }, { "wing.main.x_m", "0.908755" },
		{ "wing.main.te_height_m", "0.756361" }, { "wing.tail.incidence_deg", "-13.4333" },
		{ "wing.tail.x_m", "4.12805" }, { "wing.tail.te_height_m", "1.25631" },
		{ "thrust.offset_m", "-1.5668" }, { "thrust.angle_deg", "0.0383495" },
		{ "hull.vcg_m", "0.809716" }, { "hull.frontal_area_m2", "6.57055" },
		{ "hull.mass_kg", "6436.2" }, { "wing.tail.chord_m", "2.1818" },
		{ "environment.g_mps2", "5.24898" }, { "aero.method", "amiri2014" },
		{ "wing.main.airfoil", "naca0012" }, { "wing.tail.airfoil", "naca0012" },
	};
	struct vehicle *v;
	struct equilibrium_root r[MAXR];
	struct equilibrium_result g, p;
	double spd;
	int n, k, low = -1;

	(void)state;
	v = test_vehicle_load(ov296, 16);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 9.0);
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, equilibrium_scan_trim(1), &g) >= 0);
	assert_true(g.att.lambda > 39.0 && g.att.lambda < 39.5);
	assert_true(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, &p) >= 0);
	assert_true(fabs(p.att.trim_rad / DEG - 2.1815) < 1e-4);
	n = roots_at(v, &v->full, 9.0, PREDICT_FULL, 1e-5, r);
	assert_true(n >= 1 && n <= MAXR);
	check_roots(v, &v->full, spd, 1e-5, r, n, "wide layout 296 full Fn 9");
	for (k = 0; k < n && low < 0; k++)
		if (r[k].stable)
			low = k;
	assert_true(low >= 0 && fabs(r[low].trim_rad - p.att.trim_rad) < 2e-5);
	vehicle_free(v);

	v = test_vehicle_load(ov806, 16);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 6.75);
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 0.831075 * DEG, &g) >= 0);
	assert_true(g.att.lambda > 200);
	vehicle_free(v);
}

/*
 * predict_roots_at: the predict-level fields of each root (R/W as
 * predict_point_at reckons it, eq. 21 plus the air drag; the water's share
 * of the weight; airborne status), checked at the stable root against
 * predict_point_at at the same speed, which solves it independently.
 */
static void
test_predict_roots(void **state)
{
	struct vehicle *v = load_default("-1.3");
	struct predict_root r[MAXR];
	struct predict_point p;
	double spd = vehicle_speed_at_fn(v, PREDICT_FULL, 8.0);
	int n;

	(void)state;
	n = predict_roots_at(v, PREDICT_FULL, spd, NULL, r, MAXR);
	assert_int_equal(n, 2);
	assert_true(predict_point_at(v, PREDICT_FULL, spd, NULL, &p) >= 0);
	assert_int_equal(r[0].root, 1);
	assert_int_equal(r[1].root, 2);
	assert_true(r[0].stable && !r[1].stable);
	/* the same root to 2 tol; R/W and load follow it to 1e-4 */
	assert_true(fabs(r[0].trim_rad - p.trim_rad) < 2e-5);
	assert_true(fabs(r[0].r_over_w - p.r_over_w) < 1e-4 * p.r_over_w);
	assert_true(fabs(r[0].hydro_load_n - p.hydro_load_n) < 1e-4 * p.hydro_load_n);
	assert_int_equal(r[0].status, p.status);
	assert_true(fabs(r[0].fn_vol - p.fn_vol) < 1e-12);
	assert_true(r[1].r_total_n > 0 && r[1].hydro_load_n > 0 && r[1].hydro_load_n < r[1].weight_n);
	/* the default vehicle at Fn_vol 9.5: an airborne root with air drag only */
	vehicle_free(v);
	v = load_default(NULL);
	n = predict_roots_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 9.5), NULL, r, MAXR);
	assert_true(n >= 1);
	assert_true(r[n - 1].airborne && r[n - 1].stable);
	assert_int_equal(r[n - 1].status, PREDICT_AIRBORNE);
	assert_true(r[n - 1].hydro_load_n == 0);
	assert_true(fabs(r[n - 1].r_total_n - r[n - 1].aero_drag_n) < 1e-9 * r[n - 1].aero_drag_n);
	/* max_roots 1 of 2: the count says 2, one written, the rest untouched */
	memset(r, 0x5a, sizeof(r));
	n = predict_roots_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 9.5), NULL, r, 1);
	assert_true(n >= 2);
	assert_int_equal(r[0].root, 1);
	{
		unsigned char pat[sizeof(r[1])];

		memset(pat, 0x5a, sizeof(pat));
		assert_memory_equal(&r[1], pat, sizeof(pat));
	}
	vehicle_free(v);
}

/* Bad input: the status, and out[] not touched (a pattern survives). */
static void
test_bad_input(void **state)
{
	struct vehicle *v = load_default(NULL);
	struct equilibrium_root r[4];
	struct predict_root pr[4];
	unsigned char pat[sizeof(r)], ppat[sizeof(pr)];
	const struct vehicle_scale *vs = &v->full;
	double spd = vehicle_speed_at_fn(v, PREDICT_FULL, 5.0);
	const double bad_speed[] = { 0.0, -3.0, NAN, INFINITY };
	size_t i;

	(void)state;
	memset(pat, 0xa5, sizeof(pat));
	memset(ppat, 0xa5, sizeof(ppat));
	memcpy(r, pat, sizeof(r));
	memcpy(pr, ppat, sizeof(pr));
	for (i = 0; i < sizeof(bad_speed) / sizeof(bad_speed[0]); i++) {
		assert_int_equal(equilibrium_roots(v, vs, bad_speed[i], vs->density_kgpm3,
		    vs->viscosity_m2ps, 1e-5, 100, r, 4), HYDRO_EINVAL);
		assert_int_equal(predict_roots_at(v, PREDICT_FULL, bad_speed[i], NULL, pr, 4),
		    PREDICT_EINVAL);
	}
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 1e-5,
	    100, r, 0), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, NAN, vs->viscosity_m2ps, 1e-5, 100, r, 4),
	    HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, 0.0, 1e-5, 100, r, 4),
	    HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, NAN,
	    100, r, 4), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 0.0,
	    100, r, 4), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
	    0.02 * DEG, 100, r, 4), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 1e-5,
	    0, r, 4), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(NULL, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
	    1e-5, 100, r, 4), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 1e-5,
	    100, NULL, 4), HYDRO_EINVAL);
	assert_int_equal(predict_roots_at(v, PREDICT_FULL, spd, NULL, pr, 0), PREDICT_EINVAL);
	/* max_iter 1 cannot close a bracket to 1e-5 rad: not converged, still untouched */
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 1e-5,
	    1, r, 4), EQUILIBRIUM_NOT_CONVERGED);
	{
		struct predict_opts o;

		predict_opts_default(&o);
		o.max_iter = 1;
		/* negative, never a count (PREDICT_NOT_CONVERGED itself is 4) */
		assert_int_equal(predict_roots_at(v, PREDICT_FULL, spd, &o, pr, 4),
		    PREDICT_ROOTS_NOT_CONVERGED);
		assert_true(PREDICT_ROOTS_NOT_CONVERGED < 0);
	}
	assert_memory_equal(r, pat, sizeof(r));
	assert_memory_equal(pr, ppat, sizeof(pr));
	/* and the same arguments but sane give a root */
	assert_int_equal(equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps, 1e-5,
	    100, r, 4), 1);
	vehicle_free(v);
}

/*
 * A heave solve that uses up its Brent budget is not converged, never a
 * root.  The default vehicle at full Fn_vol 9.5 is airborne, and its low
 * trims' heave goes to the bracketed solve (heave_brent), which closes in
 * a few steps with the budget of 100; with sc->heave_max_iter 1 no bracket
 * [0, lambda_max] closes to 1e-10 in one step.  Before, heave_brent
 * returned its last iterate as the root: the point came out as a
 * converged one.  Now equilibrium_at_trim there is EQUILIBRIUM_NOT_CONVERGED
 * (out untouched), equilibrium_planing too with the note naming the trim,
 * and predict_point_at's point not_converged with that note.
 */
static void
test_heave_budget_not_converged(void **state)
{
	struct vehicle *v = load_default(NULL);
	struct equilibrium_result g, keep;
	struct predict_point p;
	double spd = vehicle_speed_at_fn(v, PREDICT_FULL, 9.5);

	(void)state;
	/* the budget as loaded: a converged point, heave solved at 0.5 deg */
	assert_int_equal(v->full.heave_max_iter, 0);
	assert_true(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 0.5 * DEG, &g) >= 0);
	assert_true(predict_point_at(v, PREDICT_FULL, spd, NULL, &p) >= 0);
	assert_true(p.status != PREDICT_NOT_CONVERGED && p.status != PREDICT_NO_EQUILIBRIUM);
	v->full.heave_max_iter = 1;
	memset(&g, 0x5a, sizeof(g));
	keep = g;
	assert_int_equal(equilibrium_at_trim(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 0.5 * DEG, &g), EQUILIBRIUM_NOT_CONVERGED);
	assert_memory_equal(&g, &keep, sizeof(g));
	assert_int_equal(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, &g), EQUILIBRIUM_NOT_CONVERGED);
	if (strncmp(g.note, "heave not converged: Brent budget 1 used at trim ", 49) != 0)
		fail_msg("note '%s'", g.note);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, NULL, &p), PREDICT_NOT_CONVERGED);
	assert_int_equal(p.status, PREDICT_NOT_CONVERGED);
	if (strstr(p.range_note, "heave not converged") == NULL)
		fail_msg("note '%s'", p.range_note);
	vehicle_free(v);
}

/*
 * The same exhaustion seen by --roots (T36): predict_roots_at said
 * PREDICT_EINVAL, which the CLI noted "the model cannot be evaluated at a
 * trim"; now PREDICT_ROOTS_HEAVE_NOT_CONVERGED, noted by
 * predict_roots_why as the point's note is ("heave not converged: Brent
 * budget 1 used").  And the Fn_vol 2 anchor, solved at load with the
 * budget of 100, is not reused once the budget is 1: a pre-planing point
 * (Fn_vol 1.9, its attitude blended towards the anchor's) solves it afresh
 * with the budget it is given; before, it took the stored one.
 */
static void
test_heave_budget_roots_and_anchor(void **state)
{
	struct vehicle *v = load_default(NULL);
	struct predict_root pr[4];
	struct predict_point p, fresh;
	char note[200];
	double spd = vehicle_speed_at_fn(v, PREDICT_FULL, 9.5);
	double spd19 = vehicle_speed_at_fn(v, PREDICT_FULL, 1.9);
	int rc;

	(void)state;
	assert_int_equal(predict_roots_at(v, PREDICT_FULL, spd, NULL, pr, 4) >= 0, 1);
	assert_true(predict_point_at(v, PREDICT_FULL, spd19, NULL, &fresh) >= 0);
	v->full.heave_max_iter = 1;
	rc = predict_roots_at(v, PREDICT_FULL, spd, NULL, pr, 4);
	assert_int_equal(rc, PREDICT_ROOTS_HEAVE_NOT_CONVERGED);
	predict_roots_why(rc, v, PREDICT_FULL, NULL, note, sizeof(note));
	if (strncmp(note, "heave not converged: Brent budget 1 used", 40) != 0)
		fail_msg("note '%s'", note);
	predict_roots_why(PREDICT_EINVAL, v, PREDICT_FULL, NULL, note, sizeof(note));
	assert_string_equal(note, predict_eval_failed_note);
	/*
	 * The default vehicle's Fn_vol 2 solve needs no bracketed heave
	 * solve, so budget 1 answers as 100 there (5.368082 deg, checked):
	 * which anchor a point took is told by a stored trim moved 1 deg.
	 */
	v->full.anchor.trim_rad += 1.0 * DEG;
	assert_true(predict_point_at(v, PREDICT_FULL, spd19, NULL, &p) >= 0);
	if (!(p.trim_rad == fresh.trim_rad))
		fail_msg("budget 1: the point at Fn_vol 1.9 took the anchor solved with 100 "
		    "(trim %.9f deg, a fresh solve %.9f)", p.trim_rad / DEG, fresh.trim_rad / DEG);
	/* the budget it was solved with: reused (the moved trim shows) */
	v->full.heave_max_iter = 0;
	assert_true(predict_point_at(v, PREDICT_FULL, spd19, NULL, &p) >= 0);
	assert_true(p.trim_rad > fresh.trim_rad);
	vehicle_free(v);
}

/*
 * A root's stiffness beside a jump of the heave root closer than the
 * difference's step.  REF_SEED's layout 445 (written out) at model scale,
 * Fn_vol 8.5, has three roots; the unstable one at 13.93954 deg, the hull
 * just touching (lambda 4.4e-4), lies on a heave branch that ends 6.2e-4
 * deg above it: at 13.9401570 deg the least heave root leaps from lambda
 * 6.7e-4 to 1.53e-3 and M from +0.132 to +0.546 N m.  The plain central
 * difference over 1e-4 of the trim (1.39e-3 deg) reached across that
 * jump and said 13,567 N m/rad; the halved step says 6,409.  Which is
 * right was found by a scan of equilibrium_at_trim in steps of 1e-4 to
 * 4e-6 deg on the root's own branch (T34): M crosses zero at 13.9396263
 * deg, and the branch's slope at the root's trim, by central differences
 * of 1e-7 .. 1e-6 deg, is 6,338.27 N m/rad (6,872 at the zero itself,
 * 8.6e-5 deg higher: the branch steepens towards its end).  So the halved
 * one is right, 1.1 % over the branch's slope, inside the 1.4 % that
 * equilibrium_roots.c gives a fold's one-sided agreement.  Held here:
 * the root within 2 tolerances of the scan's zero, its stiffness within
 * 1.4 % of the slope by a 1e-6 deg central difference at its own trim
 * (worked out here), which must itself be the scan's 6,338 to 0.1 %
 * (the differences of 1e-7 .. 1e-5 deg agree to 5e-5).
 */
static const struct vehicle_override layout445_ov[] = {
	{ "wing.main.incidence_deg", "8.74711" }, { "wing.main.x_m", "1.27815" },
	{ "wing.main.te_height_m", "0.873126" }, { "wing.tail.incidence_deg", "-8.1767" },
	{ "wing.tail.x_m", "7.91107" }, { "wing.tail.te_height_m", "1.33663" },
	{ "thrust.offset_m", "0.0906501" }, { "thrust.angle_deg", "2.69689" },
	{ "hull.vcg_m", "0.814067" }, { "hull.frontal_area_m2", "4.75233" },
	{ "wing.main.airfoil", "naca6412" }, { "wing.tail.airfoil", "naca0012" },
};

static void
test_stiffness_beside_heave_jump(void **state)
{
	struct vehicle *v = test_vehicle_load(layout445_ov, 12);
	struct equilibrium_root r[MAXR];
	double spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 8.5), d = 1e-6 * DEG, slope, tau;
	int n;

	(void)state;
	n = roots_at(v, &v->model, 8.5, PREDICT_MODEL, 1e-5, r);
	assert_int_equal(n, 3);
	assert_true(r[0].stable && !r[1].stable && r[2].stable);
	tau = r[1].trim_rad;
	if (!(fabs(tau - 13.9396263 * DEG) <= 2e-5))
		fail_msg("unstable root at %.7f deg, the scan's zero 13.9396263", tau / DEG);
	/* the jump above it, closer than the old step */
	assert_true(residual(v, &v->model, spd, 13.9401570 * DEG - 1e-9) < 0.2);
	assert_true(residual(v, &v->model, spd, 13.9401570 * DEG + 1e-9) > 0.5);
	slope = (residual(v, &v->model, spd, tau + d) - residual(v, &v->model, spd, tau - d)) /
	    (2 * d);
	if (!(fabs(slope - 6338.27) <= 1e-3 * 6338.27))
		fail_msg("branch slope %.6g N m/rad at %.9f deg, the scan's 6338.27", slope,
		    tau / DEG);
	if (!(fabs(r[1].stiffness_nm_per_rad - slope) <= 0.014 * slope))
		fail_msg("stiffness %.6g N m/rad, the branch's slope %.6g (the difference "
		    "across the jump: 13,567)", r[1].stiffness_nm_per_rad, slope);
	check_roots(v, &v->model, spd, 1e-5, r, n, "layout 445 model Fn 8.5");
	vehicle_free(v);
}

/*
 * Each root's stiffness dM/dtau against a central difference taken here
 * with a tenth of the solver's step (1e-5 of the trim; equilibrium_roots.c
 * measured steps of 1e-5 and 1e-4 to agree to 6e-8 at the default
 * vehicle's roots, 1e-2 to differ by up to 2 % by truncation, which goes
 * as the step squared): within 1e-5 of it, 160 times the agreement
 * measured (1e-2 is 5e-5 off at Fn_vol 2 already).  A root where the two one-sided differences of this step
 * differ by more than a tenth of their sum (a kink or a jump beside it,
 * which the solver treats apart) is left out; the default vehicle's full
 * scale, Fn_vol 2..9.5 every 0.5.
 */
static void
test_stiffness_by_difference(void **state)
{
	struct vehicle *v = load_default(NULL);
	struct equilibrium_root r[MAXR];
	int i, k, n, checked = 0;

	(void)state;
	for (i = 0; i <= 15; i++) {
		double fn = 2.0 + 0.5 * i, spd = vehicle_speed_at_fn(v, PREDICT_FULL, fn);

		n = roots_at(v, &v->full, fn, PREDICT_FULL, 1e-7, r);
		assert_true(n >= 0 && n <= MAXR);
		for (k = 0; k < n; k++) {
			double t = r[k].trim_rad, h = 1e-5 * t, m0 = residual(v, &v->full, spd, t);
			double mp = residual(v, &v->full, spd, t + h), mm = residual(v, &v->full, spd, t - h);
			double sp = (mp - m0) / h, sm = (m0 - mm) / h, d = (mp - mm) / (2 * h);

			if (fabs(sp - sm) > 0.1 * fabs(sp + sm))
				continue;
			checked++;
			if (!(fabs(r[k].stiffness_nm_per_rad - d) <= 1e-5 * fabs(d)))
				fail_msg("Fn_vol %.1f root %d at %.5f deg: stiffness %.8g, by difference %.8g",
				    fn, k, t / DEG, r[k].stiffness_nm_per_rad, d);
		}
	}
	assert_true(checked >= 16);
	vehicle_free(v);
}

/*
 * Where a kink lies inside the step (the default vehicle at 7,500 kg,
 * model Fn_vol 3.75: a wing's trailing edge enters the water within 1e-4
 * of the root's trim) the one-sided differences agree within
 * ROOT_STIFF_AGREE (0.1 of their sum) and the central difference over
 * the solver's step, 1e-4 of the trim, is the stiffness
 * (equilibrium_roots.c: -58.3 N m/rad; a tighter rule halves the step
 * to -60.9), formed here from the same evaluations: to 1e-9 of it.
 */
static void
test_stiffness_kink_central(void **state)
{
	struct vehicle_override ov = { "hull.mass_kg", "7500" };
	struct vehicle *v = test_vehicle_load(&ov, 1);
	struct equilibrium_root r[MAXR];
	double spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 3.75), t, h, mp, mm, m0, sp, sm;
	int n;

	(void)state;
	n = roots_at(v, &v->model, 3.75, PREDICT_MODEL, 1e-5, r);
	assert_int_equal(n, 1);
	t = r[0].trim_rad;
	h = 1e-4 * t;
	m0 = residual(v, &v->model, spd, t);
	mp = residual(v, &v->model, spd, t + h);
	mm = residual(v, &v->model, spd, t - h);
	sp = (mp - m0) / h;
	sm = (m0 - mm) / h;
	/* a kink: they differ, but by less than the rule's tenth */
	assert_true(fabs(sp - sm) > 0.01 * fabs(sp + sm) && fabs(sp - sm) <= 0.1 * fabs(sp + sm));
	if (!(fabs(r[0].stiffness_nm_per_rad - (mp - mm) / (2 * h)) <= 1e-9 * fabs(mp - mm) / h))
		fail_msg("stiffness %.9g, the central difference %.9g", r[0].stiffness_nm_per_rad,
		    (mp - mm) / (2 * h));
	vehicle_free(v);
}

/*
 * equilibrium_bracket_is_root on residuals made for it (vehicle.h's rule:
 * a root when the change across the bracket, width w, is at most half the
 * change across EQUILIBRIUM_JUMP_WIDEN w either side; else halved, the
 * half with the change of sign kept, down to EQUILIBRIUM_JUMP_RES of the
 * trim).  syn: a step from +h down to -h at t_j, on a line of slope -s.
 */
struct syn {
	double tj, h, s;
	int calls;
};

static int
syn_m(void *p, double t, double *m)
{
	struct syn *y = p;

	y->calls++;
	*m = (t < y->tj ? y->h : -y->h) - y->s * (t - y->tj);
	return 0;
}

static void
test_jump_rule_synthetic(void **state)
{
	/* bracket [a, b] = [0.02, 0.0201] rad, w 1e-4; the step in it */
	const double a0 = 0.02, b0 = 0.0201, w = b0 - a0;
	struct syn y;
	double lo, hi, mlo, mhi;

	(void)state;
	/*
	 * A line alone (h 0, slope 1): the change across the bracket is 1/21
	 * of the wide one, a root, the bracket as given.
	 */
	y = (struct syn){ 0.02005, 0.0, 1.0, 0 };
	lo = a0, hi = b0;
	syn_m(&y, lo, &mlo);
	syn_m(&y, hi, &mhi);
	assert_int_equal(equilibrium_bracket_is_root(syn_m, &y, &lo, &hi, &mlo, &mhi), 1);
	assert_true(lo == a0 && hi == b0);
	/*
	 * A step of 1 on a line that falls 0.3 over the 21 widths: across the
	 * bracket 1 + 0.3/21 = 1.014, across the wide one 1.3; 1.014 > 0.65, a
	 * jump, and at every halving after (1 + 0.3/21/2^k against 1 +
	 * 0.3/2^k): no root.
	 */
	y = (struct syn){ 0.02005, 0.5, 0.3 / (21.0 * w), 0 };
	lo = a0, hi = b0;
	syn_m(&y, lo, &mlo);
	syn_m(&y, hi, &mhi);
	assert_int_equal(equilibrium_bracket_is_root(syn_m, &y, &lo, &hi, &mlo, &mhi), 0);
	/*
	 * The same line falling 1.5 over 21 widths: 1.071 against 2.5, under
	 * half: a root, at once (one pair of wide evaluations)
	 */
	y = (struct syn){ 0.02005, 0.5, 1.5 / (21.0 * w), 0 };
	lo = a0, hi = b0;
	syn_m(&y, lo, &mlo);
	syn_m(&y, hi, &mhi);
	y.calls = 0;
	assert_int_equal(equilibrium_bracket_is_root(syn_m, &y, &lo, &hi, &mlo, &mhi), 1);
	assert_true(lo == a0 && hi == b0 && y.calls == 2);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_lowest_stable_is_planing),
		cmocka_unit_test(test_two_roots_and_fold),
		cmocka_unit_test(test_jump_is_no_root),
		cmocka_unit_test(test_stiffness_beside_jump),
		cmocka_unit_test(test_heave_closed_beside_fold),
		cmocka_unit_test(test_no_root_is_not_failure),
		cmocka_unit_test(test_heave_budget_not_converged),
		cmocka_unit_test(test_heave_budget_roots_and_anchor),
		cmocka_unit_test(test_smooth_root_kept),
		cmocka_unit_test(test_stiffness_beside_heave_jump),
		cmocka_unit_test(test_touchdown_step_no_root),
		cmocka_unit_test(test_close_pairs),
		cmocka_unit_test(test_cold_root_past_cap),
		cmocka_unit_test(test_predict_roots),
		cmocka_unit_test(test_bad_input),
		cmocka_unit_test(test_jump_rule_synthetic),
		cmocka_unit_test(test_stiffness_by_difference),
		cmocka_unit_test(test_stiffness_kink_central),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
