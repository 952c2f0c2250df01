/*
 * equilibrium_roots.c - every root of the pitch residual of eq. 20 at one
 * speed, not only the lowest stable one that equilibrium_planing keeps:
 * where a second (unstable) root appears, and where the stable root meets
 * it at a fold and the craft must jump.  A diagnostic for designers
 * (`tank predict --roots`), off the hot path: it evaluates every trim in
 * full through the public equilibrium_at_trim, the definition the solver
 * is tested against, and shares no state with equilibrium.c.
 *
 * Grid.  ROOT_GRID trims spaced evenly in ln(tau) over [0.2, 20] deg (a
 * ratio of 1.0234 between neighbours).  The residual is close to linear
 * in ln(tau) (Brent's variable in equilibrium.c too), and an even ratio
 * resolves the water-borne trims of a fast craft (0.5-1 deg at Fn_vol
 * 7-8) in steps of 0.012-0.023 deg, as finely relative to the trim as the
 * wings' own trims near 10-20 deg; an even 200-point grid in tau would
 * step 0.1 deg everywhere, 10-20 % of those low trims.  Two roots closer
 * than one step (just before a fold) show no change of sign and are both
 * missed: the fold is resolved to about 2.3 % of its trim.
 *
 * Where the hull leaves the water between two grid points the residual
 * has a kink (equilibrium.c: N <= 0 is clear) and near take-off the
 * stretch between the kink and the wings' own trim can be far narrower
 * than a step (0.035 deg at model Fn_vol 8.545); as equilibrium_planing
 * does, the clear/water boundary is bisected to half the tolerance and
 * its two sides join the scan.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "common/util.h"
#include "model/predict.h"
#include "model/vehicle.h"

#define DEG (M_PI / 180.0)
#define ROOT_TAU_LO (0.2 * DEG)
#define ROOT_TAU_HI (20.0 * DEG)
#define ROOT_GRID 200		/* trims of the scan */
/*
 * The central difference for dM/dtau steps ROOT_STIFF_STEP * tau either
 * side (1e-4 of the trim).  Its error is truncation, h^2 M'''/6, plus the
 * noise of the inner heave solve's closure over 2h, and near a kink (a
 * wing's regime changing, the hull leaving the water) a step that reaches
 * over it averages two slopes.  Measured at the 203 roots of the default
 * vehicle and of its main wing at x_m -1.3 and -2 m (Fn_vol 2-9.5 in 0.25,
 * both scales): steps of 1e-5 and 1e-4 of the trim agree to 6e-8 (the
 * noise is negligible), 1e-3 to 0.6 % (one root, its step over a kink),
 * 1e-2 to 2 % (truncation).  So the small step, which is also far below
 * the grid's 2.3 % and cannot reach a neighbouring root.
 *
 * A jump of the least heave root can lie closer to a root than the step:
 * at REF_SEED layout 7, full Fn_vol 6, the root at 2.5698610 deg is
 * 1.2e-5 deg (4.8e-6 of its trim) above a jump of M from +2.1e6 to
 * +161 N m, and the difference across it said -2.4e11 N m/rad where the
 * branch's slope is -5.65e8.  So the two one-sided differences are
 * compared, and while they differ by more than ROOT_STIFF_AGREE of their
 * sum (a jump or a fold on one side; on a smooth branch they agree to
 * h M''/M'), the step is halved, down to EQUILIBRIUM_JUMP_RES of the trim;
 * at that floor the one-sided difference of the smaller magnitude, the
 * side without the jump, is taken.  Beside a fold, where M goes like
 * sqrt(tau - tau_fold), the one-sided differences agree so once the step
 * is under a third of the distance to it (0.085 of their sum), where the
 * central one errs by at most 1.4 % (there: -5.73e8 against the scan's
 * -5.65e8).  A tighter 0.02 also halved the step at a kink, a wing's
 * trailing edge entering the water inside it (the default vehicle at
 * 7,500 kg, model Fn_vol 3.75: -58.3 to -60.9 N m/rad), which 0.1 leaves
 * to the central difference as before.
 */
#define ROOT_STIFF_STEP 1e-4
#define ROOT_STIFF_AGREE 0.1

struct roots_ctx {
	const struct vehicle *v;
	const struct vehicle_scale *sc;
	double speed_mps, rho, nu;
	int bad;		/* an evaluation failed */
	int heave_nc;		/* ... and it was a heave solve out of its budget */
	struct equilibrium_result last;
};

/* The residual at a trim (N m, bow up +); cx->last holds the state. */
static double
roots_residual(struct roots_ctx *cx, double tau)
{
	int st = equilibrium_at_trim(cx->v, cx->sc, cx->speed_mps, cx->rho, cx->nu, tau, &cx->last);

	if (st < 0) {
		/* not converged there is not a model that cannot be evaluated (8673917) */
		if (st == EQUILIBRIUM_NOT_CONVERGED && !cx->bad)
			cx->heave_nc = 1;
		cx->bad = 1;
		return 0;
	}
	return cx->last.bal.moment_nm;
}

/* The same for equilibrium_bracket_is_root: 0, or -1 where it failed. */
static int
roots_residual_m(void *p, double tau, double *m)
{
	struct roots_ctx *cx = p;

	*m = roots_residual(cx, tau);
	return cx->bad ? -1 : 0;
}

/* The same in u = ln(tau), for GSL's Brent. */
static double
roots_residual_log(double u, void *p)
{
	return roots_residual(p, exp(u));
}

/*
 * Brent on [ua, ub] (ln tau, the residual changes sign between) to a
 * bracket narrower than tol in tau.  *root: the last iterate; *lo, *hi
 * the bracket, *mlo, *mhi the residual at its ends.  0, -1 (evaluation
 * failed), or EQUILIBRIUM_NOT_CONVERGED.
 */
static int
roots_refine(struct roots_ctx *cx, gsl_root_fsolver *s, double ua, double ub, double tol,
    int max_iter, double *root, double *lo, double *hi, double *mlo, double *mhi)
{
	gsl_function fn = { roots_residual_log, cx };
	double u = ua, xl = ua, xu = ub;
	int it = 0, rc = 0;

	if (gsl_root_fsolver_set(s, &fn, ua, ub) != GSL_SUCCESS || cx->bad) {
		rc = -1;
		goto out;
	}
	do {
		if (it++ >= max_iter) {
			rc = EQUILIBRIUM_NOT_CONVERGED;
			goto out;
		}
		if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS || cx->bad) {
			rc = -1;
			goto out;
		}
		u = gsl_root_fsolver_root(s);
		xl = gsl_root_fsolver_x_lower(s);
		xu = gsl_root_fsolver_x_upper(s);
	} while (!(exp(xu) - exp(xl) < tol));
	*root = exp(u);
	*lo = exp(xl);
	*hi = exp(xu);
	*mlo = roots_residual(cx, *lo);
	*mhi = roots_residual(cx, *hi);
	if (cx->bad)
		rc = -1;
out:
	return rc;
}

/*
 * Is the change of sign in the final bracket [lo, hi] a root, or a jump
 * of the residual (the heave root switching between wetted lengths, a
 * wing in suction)?  equilibrium_planing's rule: if the hull is clear at
 * the bracket's bow-down end, the step where it leaves the water is a
 * kink, a root; else equilibrium_bracket_is_root (vehicle.h) decides on
 * the change across the bracket against the change across
 * EQUILIBRIUM_JUMP_WIDEN widths either side, halving the bracket while it
 * reads as a jump (a root beside a jump: [lo, hi] is then narrowed to
 * it).  equilibrium.c runs the test only when a heave solve of the speed
 * was unsure (no jump is possible otherwise); here it runs at every
 * water-borne bracket, as the reference of test_lowest_root_reference
 * does.  1 root, 0 jump, -1.
 */
static int
roots_is_root(struct roots_ctx *cx, double *lo, double *hi, double *mlo, double *mhi)
{
	/* the bow-down end: hi for a stable root, lo for an unstable one */
	roots_residual(cx, *mlo > 0 ? *hi : *lo);
	if (cx->bad)
		return -1;
	if (cx->last.airborne)
		return 1;
	return equilibrium_bracket_is_root(roots_residual_m, cx, lo, hi, mlo, mhi);
}

/* One grid (or kink) point of the scan. */
struct roots_pt {
	double u, m;		/* ln tau, residual */
	int clear;		/* hull clear of the water */
};

static int
roots_pt_at(struct roots_ctx *cx, double u, struct roots_pt *p)
{
	p->u = u;
	p->m = roots_residual(cx, exp(u));
	p->clear = cx->last.airborne;
	return cx->bad ? -1 : 0;
}

/* ln tau of grid point i */
static double
roots_grid_u(int i)
{
	return log(ROOT_TAU_LO) + (log(ROOT_TAU_HI) - log(ROOT_TAU_LO)) * i / (ROOT_GRID - 1);
}

/*
 * The root in [a, b] (a change of sign): refine, test for a jump, and
 * fill r.  1 a root (r filled), 0 a jump, < 0 an error.
 */
static int
roots_one(struct roots_ctx *cx, gsl_root_fsolver *s, const struct roots_pt *a,
    const struct roots_pt *b, double tol, int max_iter, struct equilibrium_root *r)
{
	double tau = 0, lo = 0, hi = 0, mlo = 0, mhi = 0, h, mp, mm, w, stiff;
	int rc;

	rc = roots_refine(cx, s, a->u, b->u, tol, max_iter, &tau, &lo, &hi, &mlo, &mhi);
	if (rc != 0)
		return rc;
	/*
	 * Brent can close its bracket to a few ulps of the trim (iterates
	 * either side of the root, 1e-16 rad apart), where M is rounding
	 * noise (1e-7 N m of a residual of 1e6): the jump test's changes over
	 * 1 and 21 such widths are then noise, and it dropped smooth roots as
	 * jumps (REF_SEED layout 539 at Fn_vol 6.5, a stable root at 1.38 deg
	 * with dM/dtau 1.3e9 N m/rad, the solver's own answer).  The test
	 * needs a bracket over which M changes by more than its noise: the
	 * width the reference bisection of test_predict ends with, at least
	 * half the tolerance (inside the segment, which straddles the root).
	 */
	if (hi - lo < 0.5 * tol) {
		double mid = 0.5 * (lo + hi), wl = fmax(mid - 0.25 * tol, exp(a->u));
		double wh = fmin(mid + 0.25 * tol, exp(b->u)), ml, mh;

		ml = roots_residual(cx, wl);
		mh = roots_residual(cx, wh);
		if (cx->bad)
			return -1;
		if ((ml > 0) == (mlo > 0) && (mh > 0) == (mhi > 0)) {
			lo = wl;
			hi = wh;
			mlo = ml;
			mhi = mh;
		}
	}
	w = hi - lo;
	rc = roots_is_root(cx, &lo, &hi, &mlo, &mhi);
	if (rc <= 0)
		return rc;
	if (hi - lo < w) {
		/*
		 * A root beside a jump (equilibrium_bracket_is_root narrowed the
		 * bracket): Brent's iterate may be across the jump, on the other
		 * heave root, and so may a difference over ROOT_STIFF_STEP (and the
		 * wide bracket that read as a root: its ends may straddle the
		 * jump).  The root is inside the narrowed bracket, its end nearer
		 * zero the trim, and the slope the bracket's secant, over which M
		 * changes continuously (the test's reading).
		 */
		tau = fabs(mlo) <= fabs(mhi) ? lo : hi;
		mp = mhi;
		mm = mlo;
		h = 0.5 * (hi - lo);
		stiff = (mp - mm) / (2 * h);
	} else {
		double m0 = roots_residual(cx, tau);

		h = ROOT_STIFF_STEP * tau;
		for (;;) {
			double sp, sm;

			mp = roots_residual(cx, tau + h);
			mm = roots_residual(cx, tau - h);
			if (cx->bad)
				return -1;
			sp = (mp - m0) / h;
			sm = (m0 - mm) / h;
			if (fabs(sp - sm) <= ROOT_STIFF_AGREE * fabs(sp + sm)) {
				stiff = (mp - mm) / (2 * h);
				break;
			}
			if (!(h > EQUILIBRIUM_JUMP_RES * tau)) {
				stiff = fabs(sp) <= fabs(sm) ? sp : sm;
				break;
			}
			h *= 0.5;
		}
	}
	roots_residual(cx, tau);
	if (cx->bad)
		return -1;
	memset(r, 0, sizeof(*r));
	r->trim_rad = tau;
	r->stiffness_nm_per_rad = stiff;
	/* stable: bow-up below, bow-down above (the sign change, not the difference) */
	r->stable = a->m > 0;
	r->airborne = cx->last.airborne;
	r->state = cx->last;
	return 1;
}

int
equilibrium_roots(const struct vehicle *v, const struct vehicle_scale *sc, double speed_mps,
    double density_kgpm3, double viscosity_m2ps, double tol_trim_rad, int max_iter,
    struct equilibrium_root *out, int max_roots)
{
	struct roots_ctx cx;
	struct equilibrium_root *found = NULL;
	gsl_root_fsolver *s = NULL;
	struct roots_pt p0, p1;
	int i, n = 0, rc = HYDRO_EINVAL;

	if (v == NULL || sc == NULL || out == NULL || max_roots < 1 || !(speed_mps > 0) ||
	    !isfinite(speed_mps) || !(density_kgpm3 > 0) || !isfinite(density_kgpm3) ||
	    !(viscosity_m2ps > 0) || !isfinite(viscosity_m2ps) || !(tol_trim_rad > 0) ||
	    !(tol_trim_rad <= 0.01 * DEG) || max_iter < 1)
		return HYDRO_EINVAL;
	memset(&cx, 0, sizeof(cx));
	cx.v = v;
	cx.sc = sc;
	cx.speed_mps = speed_mps;
	cx.rho = density_kgpm3;
	cx.nu = viscosity_m2ps;
	found = calloc((size_t)max_roots, sizeof(*found));
	s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (found == NULL || s == NULL)
		goto out;
	if (roots_pt_at(&cx, roots_grid_u(0), &p0) < 0)
		goto out;
	for (i = 1; i < ROOT_GRID; i++) {
		struct roots_pt seg[4];
		int k, nseg = 0;

		if (roots_pt_at(&cx, roots_grid_u(i), &p1) < 0)
			goto out;
		seg[nseg++] = p0;
		if (p0.clear != p1.clear) {
			/* the kink where the hull leaves (or meets) the water: both sides join */
			struct roots_pt pa = p0, pb = p1;

			while (exp(pb.u) - exp(pa.u) > 0.5 * tol_trim_rad) {
				struct roots_pt pm;

				if (roots_pt_at(&cx, 0.5 * (pa.u + pb.u), &pm) < 0)
					goto out;
				if (pm.clear == p0.clear)
					pa = pm;
				else
					pb = pm;
			}
			if (pa.u != p0.u)
				seg[nseg++] = pa;
			if (pb.u != p1.u)
				seg[nseg++] = pb;
		}
		seg[nseg++] = p1;
		for (k = 0; k + 1 < nseg; k++) {
			struct equilibrium_root r;
			int got;

			if ((seg[k].m > 0) == (seg[k + 1].m > 0))
				continue;
			got = roots_one(&cx, s, &seg[k], &seg[k + 1], tol_trim_rad, max_iter, &r);
			if (got < 0) {
				if (got == EQUILIBRIUM_NOT_CONVERGED)
					rc = got;
				goto out;
			}
			if (got == 0)
				continue;	/* a jump balances nothing */
			if (n < max_roots)
				found[n] = r;
			n++;
		}
		p0 = p1;
	}
	memcpy(out, found, sizeof(*out) * (size_t)(n < max_roots ? n : max_roots));
	rc = n;
out:
	if (rc == HYDRO_EINVAL && cx.heave_nc)
		rc = EQUILIBRIUM_HEAVE_NOT_CONVERGED;
	gsl_root_fsolver_free(s);
	free(found);
	return rc;
}

/*
 * The predict-level view of one root: a planing point at that trim, made
 * as predict_point_at makes its own (predict_point_planing), with the
 * root's number, stiffness and stability.
 */
static void
roots_point(const struct vehicle_scale *sc, const struct equilibrium_root *r, int k,
    double speed_mps, double fn, double weight_n, struct predict_root *p)
{
	struct predict_point pp;

	memset(&pp, 0, sizeof(pp));
	pp.speed_mps = speed_mps;
	pp.fn_vol = fn;
	pp.weight_n = weight_n;
	pp.status = PREDICT_OK;
	predict_point_planing(sc, &r->state, r->state.status, &pp);
	memset(p, 0, sizeof(*p));
	p->root = k + 1;
	p->speed_mps = speed_mps;
	p->fn_vol = fn;
	p->trim_rad = r->trim_rad;
	p->lambda = pp.lambda;
	p->hydro_load_n = pp.hydro_load_n;
	p->aero_lift_n = pp.aero_lift_n;
	p->aero_drag_n = pp.aero_drag_n;
	p->friction_n = pp.friction_n;
	p->spray_n = pp.spray_n;
	p->r_hydro_n = pp.r_hydro_n;
	p->r_total_n = pp.r_total_n;
	p->r_over_w = pp.r_over_w;
	p->weight_n = weight_n;
	p->stiffness_nm_per_rad = r->stiffness_nm_per_rad;
	p->residual_nm = pp.residual;
	p->stable = r->stable;
	p->airborne = r->airborne;
	p->status = pp.status;
	snprintf(p->range_note, sizeof(p->range_note), "%s", pp.range_note);
	if (fn <= 2.0) {
		if (p->status == PREDICT_OK)
			p->status = PREDICT_OUT_OF_RANGE;
		util_str_append(p->range_note, sizeof(p->range_note), "; ",
		    "below planing (Fn_vol <= 2)");
	}
}

int
predict_roots_at(const struct vehicle *v, enum predict_scale scale, double speed_mps,
    const struct predict_opts *o, struct predict_root *out, int max_roots)
{
	const struct vehicle_scale *sc;
	struct equilibrium_root *r = NULL;
	struct predict_opts dflt;
	double rho, nu, w, fn;
	int n, k, rc = PREDICT_EINVAL;

	if (v == NULL || out == NULL || max_roots < 1 || !(speed_mps > 0) || !isfinite(speed_mps) ||
	    (scale != PREDICT_FULL && scale != PREDICT_MODEL))
		return PREDICT_EINVAL;
	sc = scale == PREDICT_MODEL ? &v->model : &v->full;
	if (o == NULL) {
		predict_opts_default(&dflt);
		o = &dflt;
	}
	rho = isnan(o->density_kgpm3) ? sc->density_kgpm3 : o->density_kgpm3;
	nu = isnan(o->viscosity_m2ps) ? sc->viscosity_m2ps : o->viscosity_m2ps;
	r = calloc((size_t)max_roots, sizeof(*r));
	if (r == NULL)
		goto out;
	n = equilibrium_roots(v, sc, speed_mps, rho, nu, o->tol_trim_rad, o->max_iter, r, max_roots);
	if (n < 0) {
		rc = n == EQUILIBRIUM_NOT_CONVERGED ? PREDICT_ROOTS_NOT_CONVERGED :
		    n == EQUILIBRIUM_HEAVE_NOT_CONVERGED ? PREDICT_ROOTS_HEAVE_NOT_CONVERGED :
		    PREDICT_EINVAL;
		goto out;
	}
	/* Fn_vol and the weight as predict_point_at has them (vol in this water) */
	w = sc->hull.mass_kg * v->g_mps2;
	fn = speed_mps / sqrt(v->g_mps2 * cbrt(sc->hull.mass_kg / rho));
	for (k = 0; k < n && k < max_roots; k++)
		roots_point(sc, &r[k], k, speed_mps, fn, w, &out[k]);
	rc = n;
out:
	free(r);
	return rc;
}

void
predict_roots_why(int rc, const struct vehicle *v, enum predict_scale scale,
    const struct predict_opts *o, char *buf, size_t len)
{
	const struct vehicle_scale *sc = scale == PREDICT_MODEL ? &v->model : &v->full;
	struct predict_opts dflt;

	if (o == NULL) {
		predict_opts_default(&dflt);
		o = &dflt;
	}
	if (rc == PREDICT_ROOTS_NOT_CONVERGED)
		snprintf(buf, len, "trim not converged: max_iter %d used (a root's bracket still "
		    "open)", o->max_iter);
	else if (rc == PREDICT_ROOTS_HEAVE_NOT_CONVERGED)
		snprintf(buf, len, "heave not converged: Brent budget %d used at a trim in "
		    "0.2 .. 20 deg", sc->heave_max_iter > 0 ? sc->heave_max_iter : 100);
	else
		snprintf(buf, len, "%s", predict_eval_failed_note);
}
