/*
 * equilibrium.c - the coupled heave/pitch/surge equilibrium of an
 * aerodynamically alleviated marine vehicle in the planing and take-off
 * phases (paper eqs. 1 and 18-20).
 *
 * The water carries Delta_h = W - L_aero (eq. 1), and only Delta_h enters
 * Savitsky's lift equation.  The wings' lift depends on their height over
 * the water, i.e. on trim and on the keel depth, which depends on the
 * wetted length, which depends on Delta_h: so for each trial trim the
 * wetted length lambda solves
 *     L_hydro(tau, lambda) + L_aero(tau, d(tau, lambda)) = W,
 * a root bracketed on [0, lambda_max] (the hydrodynamic lift grows with
 * lambda, and a deeper keel only brings the wings closer to the water).
 * If the wings alone carry the weight at lambda = 0, or the balance
 * leaves the water a normal force N <= 0 at the heave root (the thrust's
 * vertical part makes up the rest), the hull is clear: lambda = 0 and
 * that trial trim is airborne.  Surge and heave are then
 * solved exactly for N and T with the wings' and the spray's drags acting
 * through the CG (eq. 18, the paper's D_1 + D_2 + D_ah + D_WS), and the
 * pitch residual (eq. 20, bow up +) is
 *     M = -N c - D_f a + T f + M_aero,
 * c = LCG - l_p, a = VCG - (b/4) tan beta, f the thrust line below the CG.
 * Trim is the lowest stable root of M (bow-up below, bow-down above),
 * bracketed by a scan up from TAU_LO (never a secant from tau = 0, which
 * fails for heavy slow cases).
 *
 * Heave has one root in lambda unless a wing loses lift as it nears the
 * water (suction under a gap that narrows forward, aero.h); then the
 * least root is taken, by a scan up from lambda = 0 (solve_lambda_lowest),
 * and a change of sign of M that is a jump (the heave root switching
 * between wetted lengths from one trim to the next) is not taken for an
 * equilibrium: the scan goes on above it.  A root beside a jump, closer
 * than the trim tolerance, is one (equilibrium_bracket_is_root, the rule
 * equilibrium_roots shares).  Before, such layouts got a
 * root that depended on where the solve started, and a "trim" where the
 * residual jumped by 90 kN m.  equilibrium_at_trim gives M and the state
 * at one trim, the reference the tests hold the solver to.
 *
 * Cost: about half of it is the wings (aero_vehicle_forces, a
 * channel-flow sum over each wing's panels), one call per inner
 * iteration.  So the inner solve starts from the wings' lift on the line
 * through the last two solved trims, and a scan point far from a root is
 * settled by its sign after one call (quick_look), or with none where
 * the wings' forces extrapolated along the scan leave the sign beyond
 * doubt (scan_estimate, bow-up signs only).  Brent starts from the
 * bracket with those estimates at its ends and solves only its own steps
 * in full, and its bracket is closed by one evaluation beyond the root
 * its last iterates predict; the bracket it ends with is then checked in
 * full values.  The default vehicle's Fn_vol 3 point: 10 trims, 8 calls
 * of the wings (11 and 11.2 with the quick looks alone).
 *
 * Whisker spray (Savitsky et al. 2007) is scaled by min(1, lambda /
 * lambda_cw), lambda_cw the wetted length at which the chines wet: the
 * spray sheet forms along a wetted chine, and without the factor its drag
 * would drop from its full value to zero at the instant of take-off.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "common/util.h"
#include "model/vehicle.h"

#define DEG (M_PI / 180.0)
#define TAU_LO (0.2 * DEG)
#define TAU_HI (20.0 * DEG)
#define LAMBDA_CAP 200.0	/* the secant's steps: beyond it, the bracketed solve */
/*
 * The bracketed solve's search for a wetted length over the weight.  Wings
 * in the water at a negative angle can pull down more than the weight
 * (hundreds of kN, clamped), so the root can lie past LAMBDA_CAP; a warm
 * start reaches it in one step from the hull's inverse, and a cold solve
 * that stopped at LAMBDA_CAP failed there (equilibrium_at_trim's
 * HYDRO_EINVAL at a trim the solve had evaluated: 42 of 1.5 million
 * evaluations over 1,000 wide random layouts, wetted lengths 39-318), as
 * did a planing solve that fell back to it there (11 of their 66,000
 * points answered no equilibrium).
 * The hull's lift grows without bound with lambda, and the wings' pull
 * stops growing once they are clamped in the water (-2.7e8 N from lambda
 * 41 in one of them), so the doubling ends; 1e6 only bounds it.
 */
#define LAMBDA_BRACKET_CAP 1e6
#define SCAN_STEPS EQUILIBRIUM_SCAN_STEPS	/* trim grid of the scan for the lowest stable root */
#define EQ_MEMO 4		/* evaluations kept: Brent's bracket ends and root are among them */
#define STAY_CLEAR 0.1		/* scan_estimate: a dry wing's least gap, in chords */
_Static_assert(SCAN_STEPS + 1 <= AERO_CLEAR_TRIMS, "aero_vehicle_clear_prepare: a trim a grid point");

struct eq_ctx {
	const struct vehicle_scale *sc;
	struct savitsky_hull h;
	const struct equilibrium_grid *grid;	/* the vehicle's, where formed; else NULL */
	int grid_spray;			/* its spray's angles are of h's deadrise */
	struct savitsky_flow f;
	double weight_n;
	int nwings;
	double tau;			/* current trial trim of the inner solve */
	struct savitsky_trim trim;	/* its terms (trim.trim_rad == tau; 0: not yet prepared) */
	/* whisker spray at spray_tau: it depends on the trim alone */
	double spray_tau, spray_full_n, spray_lcw;
	int spray_ok;
	/*
	 * Warm start of the inner solve: the wings' lift at the last solution,
	 * and the last two solutions' trims and lifts (the guess for a new
	 * trim is the line through them).
	 */
	double lift_guess_n;
	struct eq_solved {
		double tau, lift_n;
		/* for scan_estimate: the wings' drag and moment, which were in
		   the water, each one's least gap and trailing-edge height */
		double drag_n, moment_nm;
		unsigned wet;
		double gap_m[AERO_MAX_WINGS], te_m[AERO_MAX_WINGS];
	} ws[2];
	int ws_n;
	struct savitsky_load_hint load_hint;	/* the last load inversion's answer */
	struct aero_speed asp;		/* the wings' terms of this speed (asp_ok) */
	int asp_ok;
	/* the last two quick looks (scan): where their inner solve stopped */
	struct eq_quick {
		double tau, l0, g0, l1;
	} quick[2];
	int quick_next;
	double quick_est;		/* the last quick look's residual estimate */
	gsl_root_fsolver *inner;	/* heave_brent's, allocated at its first use */
	int heave_max_iter;		/* heave_brent's budget (sc->heave_max_iter, or 100) */
	int heave_exhausted;		/* a heave solve ran out of it (cx->bad then too) ... */
	double heave_exhausted_tau;	/* ... at this trim */
	double least_chord_m;		/* of the vehicle's wings: the lowest-root scan's step */
	int branches;			/* some heave solve of this speed was unsure */
	int bad;
	int iterations;
	int aero_calls;			/* of the wings (iterations counts trims) */
	/* the last evaluation: all of it, so that the memo keeps and restores it whole */
	struct eq_eval {
		struct savitsky_attitude att;
		struct aero_forces af;
		double load_n, spray_n;
		struct savitsky_balance bal;
		int heave_unsure;	/* its heave solve saw a wing whose suction could
					   make the residual non-monotone */
	} ev;
	/*
	 * The last evaluations, by trim: GSL's Brent set() evaluates the
	 * bracket's ends again, which we have just done.
	 */
	struct eq_memo {
		int used;
		int approx;		/* a quick look's estimate: its sign is sure, not its value */
		double tau, value;
		struct eq_eval ev;
	} memo[EQ_MEMO];
	int memo_next;
	/*
	 * The bracket's ends as the scan checked them, for Brent's set() to
	 * read (npin 2 only during set()): the memo may have let one go, and
	 * a fresh solve there can find another heave root, of the other sign.
	 */
	int npin;
	double pin_u[2], pin_r[2];
	/* the last u = ln(trim) pitch_residual_log took and its exp (Brent's iterate: its root) */
	double log_u, log_tau;
};

int
equilibrium_aero_at(const struct vehicle_scale *sc, double speed_mps, double trim_rad,
    double keel_depth_m, struct aero_forces *out)
{
	if (sc->aero == NULL) {
		memset(out, 0, sizeof(*out));
		return AERO_OK;
	}
	{
		struct aero_state s = { speed_mps, trim_rad, keel_depth_m, 0, 0 };

		return aero_vehicle_forces(sc->aero, &s, out);
	}
}

static int grid_index(const struct eq_ctx *cx, double tau);

/*
 * equilibrium_aero_at with the speed's own terms prepared once (cx->asp),
 * and at a grid trim with the hull clear (keel depth 0) the wings'
 * channels the loader formed there (aero_vehicle_clear_prepare)
 */
static int
ctx_aero(struct eq_ctx *cx, double trim_rad, double keel_depth_m, struct aero_forces *out)
{
	struct aero_state s = { cx->f.speed_mps, trim_rad, keel_depth_m, 0, 0 };

	cx->aero_calls++;
	if (!cx->asp_ok)
		return equilibrium_aero_at(cx->sc, cx->f.speed_mps, trim_rad, keel_depth_m, out);
	/*
	 * The hull's prepared trim: its sine and cosine, and the forces in
	 * place (a failed call fails the solve, or its state is put back:
	 * heave_unsure_at_answer)
	 */
	if (cx->trim.trim_rad == trim_rad)
		return aero_vehicle_forces_at_clear_trim_in(cx->sc->aero, &cx->asp, &s, cx->trim.sin_t,
		    cx->trim.cos_t, keel_depth_m == 0.0 ? grid_index(cx, trim_rad) : -1, out);
	return aero_vehicle_forces_at_speed(cx->sc->aero, &cx->asp, &s, out);
}

/* Heave residual at the trial trim for a wetted length; fills att and af. */
static double
heave_residual(double lambda, void *p)
{
	struct eq_ctx *cx = p;

	if (savitsky_attitude_at_hint(&cx->h, &cx->f, &cx->trim, lambda, &cx->load_hint,
	    &cx->ev.att) < 0 || ctx_aero(cx, cx->tau, cx->ev.att.keel_depth_m, &cx->ev.af) < 0) {
		cx->bad = 1;
		return 0;
	}
	if (!isfinite(cx->ev.att.lift_n + cx->ev.af.lift_n)) {
		cx->bad = 1;
		return 0;
	}
	/*
	 * A wing in suction loses lift as the keel sinks; heave can then have
	 * several roots only if it loses it faster than the bottom gains it.
	 * Its loss is largest where it is nearest the water (deepest keel),
	 * the keel sinks at most 2 b sin(tau) per unit lambda (dry chines).
	 */
	if (cx->ev.af.suction && -cx->ev.af.suction_dlift_ddepth_npm * 2.0 * cx->h.beam_m *
	    cx->trim.sin_t >= savitsky_lift_slope_floor(&cx->h, &cx->f, &cx->trim, lambda))
		cx->ev.heave_unsure = cx->branches = 1;
	return cx->ev.att.lift_n + cx->ev.af.lift_n - cx->weight_n;
}

/* The heave residual, but at the bracket's ends the values already known (GSL's set() asks again). */
struct heave_ends {
	struct eq_ctx *cx;
	double l[2], g[2];
};

static double
heave_residual_ends(double lambda, void *p)
{
	const struct heave_ends *e = p;

	if (lambda == e->l[0])
		return e->g[0];
	if (lambda == e->l[1])
		return e->g[1];
	return heave_residual(lambda, e->cx);
}

/*
 * Brent on a bracket [lo, hi] of the heave residual (glo = g(lo) < 0 <=
 * ghi = g(hi), both evaluated by the caller); cx at the root.  It stops
 * at the fast path's closure, |g| <= 1e-5 W at an iterate (cx is then at
 * it), else when the bracket is 1e-10 wide: the tighter test alone took
 * four or five calls of the wings more a solve, and GSL's set() two more
 * for the ends, where an airborne speed's low trims come here (13 calls
 * a trim at Fn_vol 9.5).
 *
 * With by_bracket (solve_lambda_lowest's step that holds the least root)
 * only the bracket closes it.  Near a fold of heave's roots g is flat: at
 * REF_SEED layout 7, full Fn_vol 6, 2.56987 deg, g peaks at +0.2 N
 * (lambda 1.488) between roots 0.003 apart, under the 0.65 N closure, so
 * any wetted length within about 0.005 of the peak passed for the least
 * root, and the pitch residual, 1.4e5 N m per unit lambda there, took
 * whichever: steps of up to 250 N m from one trim to the next, which a
 * bracket of a caller's tighter trim tolerance read as jumps (tol 1e-8
 * rad: no equilibrium; 1e-7: a trim 2.3e-7 rad from the root).
 *
 * A solve that uses up cx->heave_max_iter steps with neither test met has
 * no root to give: it fails (-1, cx->bad) with cx->heave_exhausted, which
 * equilibrium_planing and equilibrium_at_trim answer as
 * EQUILIBRIUM_NOT_CONVERGED.  Before, its last iterate was returned as the
 * root.  From a bracket 1e6 wide, 100 bisections alone reach 1e-24; the
 * budget is a field so that a test can reach this.
 */
static int
heave_brent(struct eq_ctx *cx, double lo, double glo, double hi, double ghi, int by_bracket)
{
	struct heave_ends e = { cx, { lo, hi }, { glo, ghi } };
	gsl_function fn = { heave_residual_ends, &e };
	double lambda, tol = 1e-5 * cx->weight_n;
	int it, gs = GSL_CONTINUE;

	/*
	 * Allocated here, not in ctx_init: most planing points never need it,
	 * and its two mallocs and frees were a few hundred instructions a point.
	 */
	if (cx->inner == NULL)
		cx->inner = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (cx->inner == NULL)
		return -1;
	if (gsl_root_fsolver_set(cx->inner, &fn, lo, hi) != GSL_SUCCESS || cx->bad)
		return -1;
	for (it = 0; it < cx->heave_max_iter && gs == GSL_CONTINUE; it++) {
		if (gsl_root_fsolver_iterate(cx->inner) != GSL_SUCCESS || cx->bad)
			return -1;
		/* the iterate is the point just evaluated: cx holds it */
		if (!by_bracket && fabs(cx->ev.att.lift_n + cx->ev.af.lift_n - cx->weight_n) <= tol &&
		    cx->ev.att.lambda == gsl_root_fsolver_root(cx->inner))
			return 0;
		gs = gsl_root_test_interval(gsl_root_fsolver_x_lower(cx->inner),
		    gsl_root_fsolver_x_upper(cx->inner), 1e-10, 1e-10);
	}
	if (gs == GSL_CONTINUE) {
		cx->heave_exhausted = cx->bad = 1;
		cx->heave_exhausted_tau = cx->tau;
		return -1;
	}
	lambda = gsl_root_fsolver_root(cx->inner);
	heave_residual(lambda, cx);
	return cx->bad ? -1 : 0;
}

/*
 * The wetted length that balances heave when a wing in suction may make
 * the heave residual g(lambda) non-monotone.  The hull's lift grows with
 * lambda, and so does the wings' unless one is in suction (aero.h: its
 * lift may fall as the keel sinks and brings it nearer the water); only
 * then can g have several roots.  It did in random layouts with a tail at
 * a negative angle near the water (two wetted lengths balancing heave at
 * one trim, 0.53 and 1.17, the wings' lift +18 and -12 kN), and which
 * root a solve found depended on where it started, so the pitch residual
 * jumped between them from one trim to the next and Brent converged on
 * the jump.  The answer is defined so that it does not depend on the
 * start: g stepped up from lambda = 0, the root in the first step whose
 * end has g >= 0 (the least root the steps resolve: the state a craft
 * rising out of the water meets first, heave-stable there).  The steps
 * depend only on the states they reach, so any start gives the same
 * answer: at most LOWEST_DEPTH_STEP of the vehicle's least chord in keel
 * depth (at most 2 b sin(tau) per unit lambda, dry chines), since suction
 * grows over a fraction of a chord of height, and at most LOWEST_GAP_STEP
 * of the least gap still open under a wing whose gap narrows forward:
 * suction there grows without bound as the gap closes, and the window
 * where the hull has balanced heave before a wing's lift collapses can
 * be short (in a random layout, a model-scale tail closing on the water).
 * One wing call a step: only such layouts pay.
 *
 * A step can still hold a pair of roots, up then down: where the wings
 * carry all but a fraction of the weight, the bottom's lift rises like
 * sqrt(lambda) from lambda 0 until suction wins, and the pair can be
 * closer than the first step (test_bracket_ends_as_checked's layout at
 * model Fn_vol 9.25, 10.6096 deg: heave roots at lambda 1.78e-6, 7.07e-4
 * and 0.011147, the first step from 0 9.7e-4).  So a step whose end is
 * under the weight is halved while the bottom's lift at its end with the
 * wings' greater end lift would reach the weight (a root could hide
 * inside, if the wings' lift is monotone over the step), down to
 * LOWEST_RES of the largest step, within a budget of LOWEST_HALVINGS a
 * solve: where heave's residual has a maximum just under zero the test
 * holds only for steps under |g| over the wings' rate of loss, and
 * without the budget their count grew like |g_max|^-1/2 until
 * LOWEST_MAX_STEPS failed the solve (T17's halving, 18 of REF_SEED's
 * 16,800 points lost so: layout 1 at full Fn_vol 8, 1.485 deg, g peaks
 * at -3.4 N of W 64,746 N near lambda 1.23).  Past the budget the steps
 * go on unhalved: a pair there is not resolved.  Before (no halving),
 * comparing every full evaluation of the solve with equilibrium_at_trim's
 * cold one at the same trim (lambda apart by more than 1 % of the larger
 * plus 1e-5) found 75 of 1,519,252 over 1,000 wider random layouts (mass,
 * g, tail chord and method drawn too, Fn_vol 2..10), 69 with the cold
 * solve on a deeper root; with the halving 5 (T23).
 *
 * A resolved pair ends where its peak falls under the weight as the trim
 * changes, and the least root jumps there: a jump of the pitch residual
 * the outer solves must tell from a root (equilibrium_bracket_is_root),
 * and a bow-up stretch after it that the trim scan must look for (at
 * test_bracket_ends_as_checked's layout the least root is bow-down up to
 * 10.612 deg and jumps to a bow-up one there, both grid ends and both
 * sides of the clear/water kink at 10.611 bow-down: the scan's golden
 * search on the water side of such a kink).  Against the solve without
 * the halving, over REF_SEED's 600 layouts (both scales, Fn_vol 2.5..9):
 * no point lost, 5 gained (layout 7 full Fn_vol 6, 217 model 8.5, 509
 * full 7.5, 521 full 8 and model 8.5; 509's lost again once heave_brent
 * closed this solve by its bracket: its root was a step of M between the
 * pair's two roots within the 1e-5 W closure), 2 on a lower stable root (73
 * model 8: 1.868 deg for the airborne 15.63; 461 model 9: 1.609 for
 * 6.059), 127 moved by less than 2e-5 rad, and no disagreement in
 * test_lowest_root_reference's 600-layout probe.  Over the 66,000 points
 * of the wide layouts: 43 gained, 3 on a lower stable root, each of
 * those equilibrium_roots' lowest stable root, 1,900 moved by less than
 * 2e-5 rad, and 6 lost, where the old answer was on a deeper heave root
 * and the least one has no stable trim (wide layout 261 from 0, model
 * Fn_vol 7.25, the old 4.718 deg: heave roots 0.304, 0.323 and the old
 * answer's 1.950; test_least_heave_root_taken).
 *
 * The answer is a function of the trim alone only where this scan runs:
 * solve_lambda runs it when a call on its way meets the test of several
 * roots (heave_residual), and a warm start next to a root may meet none.
 */
#define LOWEST_DEPTH_STEP 0.05
#define LOWEST_GAP_STEP 0.25
#define LOWEST_MAX_STEPS 4000
#define LOWEST_HALVINGS 64	/* a solve's: see above */
#define LOWEST_RES 1e-9		/* the least step, of the largest */

static int
solve_lambda_lowest(struct eq_ctx *cx)
{
	double lo = 0, glo, gl, l, dl_max, step, per;
	int k, halvings = LOWEST_HALVINGS;

	per = 2.0 * cx->h.beam_m * cx->trim.sin_t;
	dl_max = LOWEST_DEPTH_STEP * cx->least_chord_m / per;
	if (!(dl_max > 0) || !isfinite(dl_max))
		return -1;
	if ((glo = heave_residual(0, cx)) >= 0 || cx->bad)
		return cx->bad ? -1 : 0;	/* the wings carry it: airborne at this trim */
	for (k = 1; k <= LOWEST_MAX_STEPS; k++) {
		double wings_lo = cx->ev.af.lift_n;

		step = LOWEST_GAP_STEP * cx->ev.af.converging_gap_m / per;
		if (!(step < dl_max))
			step = dl_max;
		for (;;) {
			l = lo + step;
			if ((gl = heave_residual(l, cx)) >= 0 || cx->bad)
				return cx->bad ? -1 : heave_brent(cx, lo, glo, l, gl, 1);
			/* no root inside unless the bottom's end lift with the wings' greater reaches W */
			if (cx->ev.att.lift_n + fmax(wings_lo, cx->ev.af.lift_n) < cx->weight_n ||
			    halvings == 0 || step <= LOWEST_RES * dl_max)
				break;
			halvings--;
			step *= 0.5;
		}
		lo = l;
		glo = gl;
	}
	return -1;
}

/*
 * Bracketed fallback: Brent on [0, lambda_max] (always converges), from
 * lambda_max a little above the hull's own lambda for the whole weight,
 * or the caller's l_hi where it has already found the hull and wings
 * over the weight (g_hi >= 0; l_hi 0: none).
 */
static int
solve_lambda_bracketed(struct eq_ctx *cx, double l_hi, double g_hi)
{
	double g0, ghi, hi;

	if ((g0 = heave_residual(0, cx)) >= 0 || cx->bad)
		return cx->bad ? -1 : 0;	/* the wings carry it: airborne at this trim */
	if (l_hi > 0 && g_hi >= 0) {
		hi = l_hi;		/* the caller's state already over the weight */
		ghi = g_hi;
	} else {
		if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim, cx->weight_n,
		    &cx->load_hint, &hi) < 0)
			return -1;
		hi = hi * 1.05 + 1e-3;
		while ((ghi = heave_residual(hi, cx)) < 0 && !cx->bad && hi < LAMBDA_BRACKET_CAP)
			hi *= 2;
		if (cx->bad || ghi < 0)
			return -1;
	}
	if (heave_brent(cx, 0, g0, hi, ghi, 0) != 0)
		return -1;
	return cx->ev.heave_unsure ? solve_lambda_lowest(cx) : 0;
}

/*
 * The grid's point at trim tau (a scan point, or Brent asking for one
 * again), or -1: tau's nearest grid index, then its trim compared.
 */
static int
grid_index(const struct eq_ctx *cx, double tau)
{
	double x = (tau - TAU_LO) * (SCAN_STEPS / (TAU_HI - TAU_LO)) + 0.5;
	int i;

	if (cx->grid == NULL || !(x >= 0 && x < SCAN_STEPS + 1))
		return -1;
	i = (int)x;
	return cx->grid->pt[i].calls.trim_rad == tau ? i : -1;
}

/*
 * cx->trim for tau: the grid's terms at a grid point, else in full the
 * first time (ctx_init leaves its trim 0), then only its trim terms (the
 * hull's are the same for the whole context).  0, or -1.
 */
static int
trim_at(struct eq_ctx *cx, double tau)
{
	int i;

	if (cx->trim.trim_rad == tau)
		return 0;
	if ((i = grid_index(cx, tau)) >= 0)
		return savitsky_trim_given(&cx->h, cx->trim.trim_rad > 0 ? &cx->trim : NULL,
		    &cx->grid->pt[i].calls, &cx->trim) < 0 ? -1 : 0;
	return (cx->trim.trim_rad > 0 ? savitsky_trim_retrim(&cx->trim, tau, &cx->trim) :
	    savitsky_trim_prepare(&cx->h, tau, &cx->trim)) < 0 ? -1 : 0;
}

/* The pitch residual at the attitude and wing forces in cx (any lambda). */
static double
pitch_moment(struct eq_ctx *cx, double tau)
{
	cx->ev.load_n = cx->ev.att.lambda > 0 ? cx->weight_n - cx->ev.af.lift_n : 0;
	if (cx->ev.load_n < 0)
		cx->ev.load_n = 0;
	cx->ev.spray_n = 0;
	if (cx->ev.att.lambda > 0) {
		if (trim_at(cx, tau) != 0) {
			cx->bad = 1;
			return 0;
		}
		if (cx->spray_tau != tau) {
			int i = cx->grid_spray ? grid_index(cx, tau) : -1;
			struct spray_out so;

			cx->spray_tau = tau;
			if (i >= 0)
				cx->spray_ok = (cx->grid->spray_ok >> i & 1) &&
				    spray_whisker_on(&cx->grid->pt[i].spray, cx->f.speed_mps, cx->h.beam_m,
				    &cx->trim, cx->f.density_kgpm3, cx->f.viscosity_m2ps, &so) == 0;
			else
				cx->spray_ok = spray_whisker_at_trim(cx->f.speed_mps, cx->h.beam_m,
				    &cx->trim, cx->f.density_kgpm3, cx->f.viscosity_m2ps, &so) == 0;
			cx->spray_full_n = cx->spray_ok ? so.drag_n : 0;
			cx->spray_lcw = cx->trim.tan_beta / (2.0 * M_PI * cx->trim.tan_t);
		}
		if (cx->spray_ok)
			cx->ev.spray_n = cx->spray_full_n * (cx->ev.att.lambda < cx->spray_lcw ?
			    cx->ev.att.lambda / cx->spray_lcw : 1.0);
	}
	if (cx->ev.att.lambda <= 0) {
		/*
		 * Clear of the water: no N, no D_f; the thrust balances the air
		 * drag along the free stream and only its moment and the wings'
		 * remain (its lift component is small beside the wings').
		 */
		double te = tau + cx->h.thrust_angle_rad;

		cx->ev.bal.normal_n = 0;
		cx->ev.bal.thrust_n = cx->ev.af.drag_n / cos(te);
		cx->ev.bal.drag_n = 0;
		cx->ev.bal.moment_nm = cx->ev.bal.thrust_n * cx->h.thrust_offset_m + cx->ev.af.moment_nm;
		if (!isfinite(cx->ev.bal.moment_nm)) {
			cx->bad = 1;
			return 0;
		}
		return cx->ev.bal.moment_nm;
	}
	if (trim_at(cx, tau) != 0) {
		cx->bad = 1;
		return 0;
	}
	savitsky_balance_at_trim(&cx->h, &cx->trim, &cx->ev.att, cx->ev.load_n,
	    cx->ev.af.drag_n + cx->ev.spray_n, cx->ev.af.moment_nm, &cx->ev.bal);
	if (!isfinite(cx->ev.bal.moment_nm)) {
		cx->bad = 1;
		return 0;
	}
	return cx->ev.bal.moment_nm;
}

/*
 * The wings in the water, as bits.  Bounded by wing[]'s length, as the
 * loops below are: the bound of 32 kept the shift defined but not the
 * index, which only vehicle.c's limit on nwings held (cppcheck saw it).
 */
_Static_assert(AERO_MAX_WINGS <= 32, "wings_wet has a bit for each wing");
static unsigned
wings_wet(const struct aero_forces *af)
{
	unsigned m = 0;
	int i;

	for (i = 0; i < af->nwings && i < AERO_MAX_WINGS; i++)
		if (af->wing[i].clamped)
			m |= 1u << i;
	return m;
}

/* A solved trim: the warm start of the next inner solve. */
static void
remember(struct eq_ctx *cx, double tau)
{
	struct eq_solved *w;
	int i;

	cx->lift_guess_n = cx->ev.af.lift_n;
	if (!(cx->ws_n > 0 && cx->ws[cx->ws_n - 1].tau == tau)) {
		if (cx->ws_n == 2) {
			cx->ws[0] = cx->ws[1];
			cx->ws_n = 1;
		}
		cx->ws_n++;
	}
	w = &cx->ws[cx->ws_n - 1];
	w->tau = tau;
	w->lift_n = cx->ev.af.lift_n;
	w->drag_n = cx->ev.af.drag_n;
	w->moment_nm = cx->ev.af.moment_nm;
	w->wet = wings_wet(&cx->ev.af);
	for (i = 0; i < cx->ev.af.nwings && i < AERO_MAX_WINGS; i++) {
		w->gap_m[i] = cx->ev.af.wing[i].gap_min_m;
		w->te_m[i] = cx->ev.af.wing[i].height_te_m;
	}
}

/* The line through a and b (the last two solved trims) k of their steps beyond b. */
static double
ahead(double a, double b, double k)
{
	return b + (b - a) * k;
}

/*
 * Whether every wing stays on its side of the water up to a scan point
 * k steps beyond the last two solved trims (scan_estimate): a wet one's
 * trailing edge under it, a dry one's least gap a tenth of the least
 * chord clear of it, each extrapolated along their line with the
 * extrapolation's error (its change over a step times grow).
 */
static int
wings_stay(const struct eq_ctx *cx, double k, double grow)
{
	const struct eq_solved *a = &cx->ws[0], *b = &cx->ws[1];
	int i;

	for (i = 0; i < cx->nwings && i < AERO_MAX_WINGS; i++) {
		if (b->wet & 1u << i) {
			if (!(ahead(a->te_m[i], b->te_m[i], k) + fabs(b->te_m[i] - a->te_m[i]) * grow < 0))
				return 0;
		} else if (!(ahead(a->gap_m[i], b->gap_m[i], k) - fabs(b->gap_m[i] - a->gap_m[i]) *
		    grow > STAY_CLEAR * cx->least_chord_m)) {
			return 0;
		}
	}
	return 1;
}

/*
 * The sign of the pitch residual at a scan point without calling the
 * wings.  Along the scan the wings' lift, drag and moment change
 * smoothly with trim (1-3 % a step at the hump), and well below the
 * root the residual is many times what they contribute: so their forces
 * extrapolated along the line through the last two trims that called
 * them, with the hull solved for the load that leaves, give the sign.
 * Only a bow-up sign is taken, and only when M exceeds four times what
 * an error of the extrapolation could move it by.  The error is taken
 * as the line's change over the k steps ahead times (k + 1) / 2 (as if
 * the derivative changed by its whole value a step), plus 5 % of the
 * forces, plus 0.1 % of the weight in lift and drag and of weight times
 * beam in moment; its effect through the lift (the load, so the wetted
 * length) and through the drag (the thrust) is found by solving the hull
 * again with the forces moved by that much.  Not where a wing could
 * enter or leave the water on the way (wings_stay: a dry wing's least
 * gap, a wet one's trailing edge, extrapolated the same way with the
 * same error, must keep a tenth of the least chord clear of the water or
 * stay under it: the forces of a wing near the water change fastest),
 * nor where the wings might carry the craft, nor once a heave solve of
 * this speed was unsure (a wing in suction strong enough for several
 * wetted lengths: the residual may jump between branches).
 *
 * Why bow-up only: a bow-down estimate ends the scan's bracket, and a
 * wrong one (the residual in truth bow-up there) hands Brent a step
 * that, with two roots inside it, holds a root in full values all the
 * same, so no later check sees it, and the answer is then not the grid's
 * lowest root (a probe of 600 random layouts found one such point, a
 * tail entering the water inside the step, before wings_stay).  So the
 * bracket's bow-down end always has its wings called.  A wrong bow-up
 * estimate passes a root by, and the check of Brent's final bracket in
 * full values catches it unless the next grid step also changes sign.
 * Returns 1 with *est, else 0 with cx as it was (the caller then takes
 * the quick look, which calls the wings).
 */
static int
scan_estimate(struct eq_ctx *cx, double tau, double *est)
{
	const struct eq_solved *a = &cx->ws[0], *b = &cx->ws[1];
	struct eq_eval keep;
	struct savitsky_load_hint hint = cx->load_hint;
	struct savitsky_attitude a0;
	double k, grow, lift, drag, mom, el, ed, em, lam, m0, ml, md;

	if (cx->ws_n < 2 || !(b->tau > a->tau) || !(tau > b->tau) || a->wet != b->wet ||
	    cx->branches)
		return 0;
	k = (tau - b->tau) / (b->tau - a->tau);
	grow = k * (k + 1.0) / 2.0;
	lift = ahead(a->lift_n, b->lift_n, k);
	drag = ahead(a->drag_n, b->drag_n, k);
	mom = ahead(a->moment_nm, b->moment_nm, k);
	el = fabs(b->lift_n - a->lift_n) * grow + 0.05 * fabs(lift) + 1e-3 * cx->weight_n;
	ed = fabs(b->drag_n - a->drag_n) * grow + 0.05 * fabs(drag) + 1e-3 * cx->weight_n;
	em = fabs(b->moment_nm - a->moment_nm) * grow + 0.05 * fabs(mom) +
	    1e-3 * cx->weight_n * cx->h.beam_m;
	if (!(lift + el < cx->weight_n) || !wings_stay(cx, k, grow) || trim_at(cx, tau) != 0)
		return 0;
	keep = cx->ev;
	/*
	 * The residual with the wings as estimated, then with their drag and
	 * their lift moved by its error, cheapest first: each test can end it.
	 */
	if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim, cx->weight_n - lift,
	    &cx->load_hint, &lam) < 0 || !(lam > 0) ||
	    savitsky_attitude_at_hint(&cx->h, &cx->f, &cx->trim, lam, &cx->load_hint,
	    &cx->ev.att) < 0)
		goto no;
	cx->ev.af.lift_n = lift;
	cx->ev.af.drag_n = drag;
	cx->ev.af.moment_nm = mom;
	m0 = pitch_moment(cx, tau);
	if (cx->bad || !(m0 > 4.0 * em) || !(cx->ev.bal.normal_n > 0))
		goto no;
	cx->ev.af.drag_n = drag + ed;
	md = pitch_moment(cx, tau);
	if (cx->bad || !(m0 > 4.0 * (fabs(md - m0) + em)) || !(cx->ev.bal.normal_n > 0))
		goto no;
	a0 = cx->ev.att;
	if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim, cx->weight_n - lift - el,
	    &hint, &lam) < 0 || !(lam > 0) ||
	    savitsky_attitude_at_hint(&cx->h, &cx->f, &cx->trim, lam, &hint, &cx->ev.att) < 0)
		goto no;
	cx->ev.af.lift_n = lift + el;
	cx->ev.af.drag_n = drag;
	ml = pitch_moment(cx, tau);
	if (cx->bad || !(m0 > 4.0 * (fabs(ml - m0) + fabs(md - m0) + em)) ||
	    !(cx->ev.bal.normal_n > 0))
		goto no;
	/* cx as at the estimate (the memo keeps it with the estimate): m0 again */
	cx->ev.att = a0;
	cx->ev.af.lift_n = lift;
	pitch_moment(cx, tau);
	*est = m0;
	return 1;
no:
	cx->bad = 0;
	cx->ev = keep;
	return 0;
}

/*
 * A quick look at the sign of the pitch residual at a scan point, after
 * the inner solve's first call of the wings (most of the scan lies well
 * away from a root, where the sign is plain).  cx holds the attitude and
 * the wings' forces at the first wetted length l0; the fixed-point step
 * goes to l1.  The residual is taken at both (the hull at l1, the wings
 * still at l0): the inner iteration converges from l0 through l1 towards
 * the balanced state by shrinking steps (the wings' lift changes less
 * with lambda than the hull's), so the balanced residual lies within a
 * fraction of |M(l1) - M(l0)| of M(l1).  The sign is sure when both
 * agree and |M(l1)| exceeds four times that step: *sign is set and 1
 * returned (the caller keeps where the solve stopped, so that a full
 * solve at this trim goes on from there).  Else cx is restored to l0 and
 * the solve goes on as it would have.
 */
static int
quick_look(struct eq_ctx *cx, double tau, double l1, int *sign)
{
	struct savitsky_attitude a0 = cx->ev.att;
	double m0, m1;

	if (!(cx->ev.att.lambda > 0))
		return 0;
	m0 = pitch_moment(cx, tau);
	if (!cx->bad && savitsky_attitude_at_hint(&cx->h, &cx->f, &cx->trim, l1, &cx->load_hint,
	    &cx->ev.att) >= 0) {
		double n0 = cx->ev.bal.normal_n;

		m1 = pitch_moment(cx, tau);
		/* not near N = 0, where the residual is the clear state's (pitch_moment_clear) */
		if (!cx->bad && n0 > 0 && cx->ev.bal.normal_n > 0 && (m0 > 0) == (m1 > 0) &&
		    fabs(m1) > 4.0 * fabs(m1 - m0)) {
			*sign = m1 > 0 ? 1 : -1;
			cx->quick_est = m1;
			remember(cx, tau);
			return 1;
		}
	}
	cx->bad = 0;
	cx->ev.att = a0;
	return 0;
}

/*
 * solve_lambda_bracketed, its answer remembered as the fast path's are
 * (the next trim's warm start): before, an answer found this way was not,
 * so every trim at an airborne speed started cold (lift 0, the deepest
 * keel), 7-8 calls of the wings each at its low trims.
 */
static int
bracketed(struct eq_ctx *cx, double tau, double l_hi, double g_hi)
{
	int rc = solve_lambda_bracketed(cx, l_hi, g_hi);

	if (rc == 0)
		remember(cx, tau);
	return rc;
}

/*
 * lambda at the trial trim.  The wings' lift changes little with the
 * wetted length (only through the keel depth), so the root of the heave
 * residual g(lambda) is found fast by one fixed-point step from the hull's
 * own inverse (lambda for the load W - L_aero, L_aero first the warm-start
 * guess), then secant steps; each costs one call of the wings.  With
 * quick_sign (scan points) the solve may stop after the first call with
 * the residual's sign only (returns 1, see quick_look); a later full solve
 * at the same trim goes on from where it stopped.  Anything unusual (airborne, no progress)
 * goes to the bracketed solver, which defines the answer: g is monotone,
 * so both find the same root.  Heave is closed to 1e-5 W: its error then
 * moves the pitch residual by a few N m, far below what the trim
 * tolerance (1e-5 rad by default) resolves.
 */
static int
solve_lambda(struct eq_ctx *cx, double tau, int *quick_sign)
{
	double l0, l1, g0, g1, guess, tol = 1e-5 * cx->weight_n;
	int i;

	cx->tau = tau;
	cx->ev.heave_unsure = 0;
	if (trim_at(cx, tau) != 0)
		return -1;
	if (cx->nwings == 0) {
		/* No wings: the load is the weight, lambda is explicit. */
		if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim, cx->weight_n,
		    &cx->load_hint, &l0) < 0)
			return -1;
		heave_residual(l0, cx);
		return cx->bad ? -1 : 0;
	}
	for (i = 0; i < 2; i++)
		if (cx->quick[i].tau == tau) {
			/* a quick look stopped here: go on where it stopped */
			l0 = cx->quick[i].l0;
			g0 = cx->quick[i].g0;
			l1 = cx->quick[i].l1;
			cx->quick[i].tau = 0;
			goto secant;
		}
	guess = cx->lift_guess_n;
	if (cx->ws_n == 2 && cx->ws[1].tau != cx->ws[0].tau)
		guess = cx->ws[1].lift_n + (cx->ws[1].lift_n - cx->ws[0].lift_n) *
		    (tau - cx->ws[1].tau) / (cx->ws[1].tau - cx->ws[0].tau);
	if (!(guess < cx->weight_n) || !isfinite(guess))
		guess = cx->lift_guess_n;
	if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim, cx->weight_n - guess,
	    &cx->load_hint, &l0) < 0 ||
	    !(l0 > 0))
		return bracketed(cx, tau, 0, 0);
	g0 = heave_residual(l0, cx);
	if (cx->bad)
		return -1;
	if (fabs(g0) <= tol)
		goto done;
	if (savitsky_lambda_for_load_hinted(&cx->h, &cx->f, &cx->trim,
	    cx->weight_n - cx->ev.af.lift_n, &cx->load_hint, &l1) < 0 || !(l1 > 0))
		return bracketed(cx, tau, l0, g0);
	if (quick_sign != NULL && !cx->ev.heave_unsure && quick_look(cx, tau, l1, quick_sign)) {
		struct eq_quick *q = &cx->quick[cx->quick_next];

		q->tau = tau;
		q->l0 = l0;
		q->g0 = g0;
		q->l1 = l1;
		cx->quick_next ^= 1;
		return 1;
	}
secant:
	for (i = 0; i < 8; i++) {
		double l2;

		g1 = heave_residual(l1, cx);
		if (cx->bad)
			return -1;
		if (fabs(g1) <= tol)
			goto done;
		if (g1 == g0)
			break;
		l2 = l1 - g1 * (l1 - l0) / (g1 - g0);
		if (!(l2 > 0) || l2 > LAMBDA_CAP)
			break;
		l0 = l1;
		g0 = g1;
		l1 = l2;
	}
	return bracketed(cx, tau, l0, g0);	/* l0 evaluated, as g0 */
done:
	if (cx->ev.heave_unsure && solve_lambda_lowest(cx) != 0)
		return -1;
	remember(cx, tau);
	return 0;
}

/*
 * pitch_moment at the heave root in cx, the hull clear of the water where
 * the water would have to pull it down.  Savitsky's lift equation carries
 * Delta_h = W - L_aero, but the balance also has the thrust's and drag's
 * vertical parts: N cos eps = Delta_h cos(tau+eps) - D_f sin eps -
 * D_x sin(tau+eps), so N -> -D_x sin(tau+eps) / cos eps < 0 as Delta_h ->
 * 0, and the states just above L_aero = W have N < 0.  Counting those
 * water-borne (the old test, L_aero >= W alone) left a step of
 * D_x sin(tau) c in the residual at lambda = 0 (0.064 N m at model scale,
 * Fn_vol 8.6), which the solver took for a root.  With N <= 0 taken as
 * clear, the two branches meet where N = 0 (only D_f a and the wings'
 * height over a wetted length of nearly nothing differ), and the airborne
 * branch's vertical balance L_aero + T sin(tau+eps) >= W holds there.
 * The clear state is the airborne one: lambda 0, the wings at its height.
 */
static double
pitch_moment_clear(struct eq_ctx *cx, double tau)
{
	double m = pitch_moment(cx, tau);

	if (cx->bad || !(cx->ev.att.lambda > 0) || cx->ev.bal.normal_n > 0)
		return m;
	heave_residual(0, cx);
	if (cx->bad)
		return 0;
	return pitch_moment(cx, tau);
}

static double
pitch_eval(double tau, void *p)
{
	struct eq_ctx *cx = p;

	cx->iterations++;
	if (solve_lambda(cx, tau, NULL) != 0) {
		cx->bad = 1;
		return 0;
	}
	return pitch_moment_clear(cx, tau);
}

static double memo_store(struct eq_ctx *cx, double tau, double r, int approx);

/* The memo's entry for tau (with approx, also a quick look's estimate), or NULL. */
static struct eq_memo *
memo_find(struct eq_ctx *cx, double tau, int approx)
{
	int i;

	for (i = 0; i < EQ_MEMO; i++) {
		struct eq_memo *m = &cx->memo[i];

		/* tau first: it tells the entries apart (an unused one's is 0, no trim) */
		if (m->tau == tau && m->used && (approx || !m->approx))
			return m;
	}
	return NULL;
}

/*
 * The pitch residual at tau, from the memo where it holds tau (with
 * approx, also a quick look's estimate: Brent's set() reads the bracket's
 * ends, whose signs are all it needs), else evaluated in full.
 */
static double
pitch_residual_at(struct eq_ctx *cx, double tau, int approx)
{
	struct eq_memo *m = memo_find(cx, tau, approx);
	double r;

	if (m != NULL) {
		cx->tau = tau;
		cx->ev = m->ev;
		return m->value;
	}
	r = pitch_eval(tau, cx);
	if (cx->bad)
		return r;
	return memo_store(cx, tau, r, 0);
}

/* The residual in full (never an estimate). */
static double
pitch_residual(double tau, void *p)
{
	return pitch_residual_at(p, tau, 0);
}

/*
 * Keep the evaluation just made at tau (cx) in the memo, replacing one at
 * the same tau (a full value after an estimate); returns r.
 */
static double
memo_store(struct eq_ctx *cx, double tau, double r, int approx)
{
	struct eq_memo *m = memo_find(cx, tau, 1);

	if (m == NULL) {
		m = &cx->memo[cx->memo_next];
		cx->memo_next = (cx->memo_next + 1) % EQ_MEMO;
	}
	m->used = 1;
	m->approx = approx;
	m->tau = tau;
	m->value = r;
	m->ev = cx->ev;
	return r;
}

/* What Brent solves: the residual in u = ln(tau), close to linear there. */
static double
pitch_residual_log(double u, void *p)
{
	struct eq_ctx *cx = p;
	int i;

	for (i = 0; i < cx->npin; i++)
		if (u == cx->pin_u[i])
			return cx->pin_r[i];
	cx->log_u = u;
	cx->log_tau = exp(u);
	return pitch_residual_at(p, cx->log_tau, 1);
}

/*
 * exp(u), where u is one of the n arguments ku whose exp kt already holds
 * (the same argument, the same bits): Brent's loop asks for its root and
 * bracket's ends as trims, and of those three only one end can be new,
 * and it is the root, which pitch_residual_log has just formed.
 */
static double
exp_known(double u, const double *ku, const double *kt, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if (u == ku[i])
			return kt[i];
	return exp(u);
}

/*
 * A scan point: where a quick look is sure of the sign, its estimate
 * (memoised as such, for Brent's set() should the point end the bracket);
 * else the full residual.
 */
static double
pitch_scan(struct eq_ctx *cx, double tau)
{
	double r;
	int sign, rc;

	if (memo_find(cx, tau, 1) != NULL)
		return pitch_residual_at(cx, tau, 1);
	if (cx->nwings == 0)
		return pitch_residual(tau, cx);
	cx->iterations++;
	if (scan_estimate(cx, tau, &r))
		return memo_store(cx, tau, r, 1);
	rc = solve_lambda(cx, tau, &sign);
	if (rc == 1)
		return memo_store(cx, tau, cx->quick_est, 1);
	if (rc != 0) {
		cx->bad = 1;
		return 0;
	}
	r = pitch_moment_clear(cx, tau);
	if (cx->bad)
		return r;
	return memo_store(cx, tau, r, 0);
}

/*
 * GSL's solvers report a non-finite function value through its global
 * error handler (which aborts by default); we leave that handler alone
 * (no global state) and never hand them one: a failed evaluation marks
 * the context bad and returns 0, and the caller checks.
 */

/* The planing hull of sc, as every context forms it. */
static void
hull_of(const struct vehicle_scale *sc, struct savitsky_hull *h)
{
	memset(h, 0, sizeof(*h));
	h->beam_m = sc->hull.beam_m;
	h->deadrise_rad = sc->hull.deadrise_rad;
	h->lcg_m = sc->hull.lcg_m;
	h->vcg_m = sc->hull.vcg_m;
	h->thrust_angle_rad = sc->hull.thrust_angle_rad;
	h->thrust_offset_m = sc->hull.thrust_offset_m;
}

/* Set up cx for one speed (free cx->inner after, which heave_brent may allocate).  0. */
static int
ctx_init(struct eq_ctx *cx, const struct vehicle *v, const struct vehicle_scale *sc,
    double speed_mps, double density_kgpm3, double viscosity_m2ps)
{
	int i;

	/*
	 * All but the memo's evaluations, which are read only once stored
	 * whole (memo_store): they were 3 kB of the clear, 370 instructions a
	 * solve.
	 */
	memset(cx, 0, offsetof(struct eq_ctx, memo));
	for (i = 0; i < EQ_MEMO; i++) {
		cx->memo[i].used = cx->memo[i].approx = 0;
		cx->memo[i].tau = cx->memo[i].value = 0;
	}
	cx->memo_next = 0;
	cx->npin = 0;
	cx->log_u = NAN;	/* no u yet: none equals it */
	cx->sc = sc;
	hull_of(sc, &cx->h);
	if (v->grid.ok) {
		/* the spray's angles only for the deadrise they are of (a hull changed after loading) */
		cx->grid = &v->grid;
		cx->grid_spray = v->grid.deadrise_rad == cx->h.deadrise_rad;
	}
	cx->f.speed_mps = speed_mps;
	cx->f.density_kgpm3 = density_kgpm3;
	cx->f.viscosity_m2ps = viscosity_m2ps;
	cx->f.g_mps2 = v->g_mps2;
	cx->f.line = v->line;
	cx->f.dcf = sc->dcf;
	cx->weight_n = sc->hull.mass_kg * v->g_mps2;
	cx->nwings = v->nwings;
	cx->least_chord_m = aero_vehicle_least_chord(sc->aero);
	cx->heave_max_iter = sc->heave_max_iter > 0 ? sc->heave_max_iter : 100;
	if (sc->aero != NULL) {
		struct aero_state s = { speed_mps, 0, 0, 0, 0 };

		cx->asp_ok = aero_vehicle_speed_prepare(sc->aero, &s, &cx->asp) == AERO_OK;
	}
	/* h and f checked once for the speed's hinted calls (a failure: each checks) */
	savitsky_load_hint_prepare(&cx->h, &cx->f, &cx->load_hint);
	return 0;
}

/*
 * Whether heave_residual's test of several heave roots could hold at
 * wetted length lambda at the trim in cx (cx->tau, prepared): 0 only where
 * its wing call there could not set heave_unsure.  That needs a wing in
 * suction (a gap converging with a clearance below
 * GROUNDEFFECT_SUCTION_HBAR, aero.h), and the wings in suction losing
 * lift, -suction_dlift_ddepth_npm, at 2 b sin(tau) per unit lambda, at
 * least savitsky_lift_slope_floor.  aero_vehicle_suction_slope_bound_at_trim
 * bounds that loss from the gaps alone (the sums' derivative, term by
 * term, at the least gap: groundeffect_gap_suction_slope_bound_trig), so
 * where the bound, with 1e-9 for the few roundings between it and the
 * test, stays under the floor the test cannot hold.  The gaps are formed
 * as that call forms them (ctx_aero's path at the prepared trim, the keel
 * depth savitsky_attitude_at_hint gives: the same bits); where another
 * path would be taken, or it cannot be told, 1.  Where the call would
 * fail it would raise cx->bad and find nothing either.  The pass over the
 * gaps is about 760 instructions where the call was 6,000; the default
 * vehicle's tail at -2.5 deg converges at low trims, where the gaps alone
 * (26bb312's gate) could not skip the call, but its loss of lift there is
 * bounded far under the floor.
 */
static int
heave_test_possible_at(struct eq_ctx *cx, double lambda)
{
	struct aero_state s = { cx->f.speed_mps, cx->tau, 0, 0, 0 };
	double bound;
	int rc;

	if (cx->sc->aero == NULL)
		return 0;	/* no wings: equilibrium_aero_at's zero forces */
	if (!cx->asp_ok || cx->trim.trim_rad != cx->tau)
		return 1;	/* ctx_aero would take another path: not mirrored */
	s.keel_depth_m = savitsky_keel_depth_at_trim(&cx->h, &cx->trim, lambda);
	rc = aero_vehicle_suction_slope_bound_at_trim(cx->sc->aero, &s, cx->trim.sin_t,
	    cx->trim.cos_t, &bound);
	if (rc <= 0)
		return rc != 0;
	return !(bound * 2.0 * cx->h.beam_m * cx->trim.sin_t * (1.0 + 1e-9) <
	    savitsky_lift_slope_floor(&cx->h, &cx->f, &cx->trim, lambda));
}

/*
 * Whether heave has several roots at the answer's trim, a wing in suction
 * making its residual non-monotone: heave_residual's test at the answer's
 * wetted length, or, where that test holds with the hull alone carrying
 * the weight, a residual below zero again above the answer (another root)
 * in solve_lambda_lowest's steps, up to the hull alone carrying twice the
 * weight (a wing's download past the weight is not looked for).  The
 * note is the state's, not the solve's: ev.heave_unsure says what the
 * solve met on its way, and a cold start (equilibrium_at_trim, --roots:
 * the deepest keel first) meets suction that a warm start next to the
 * root never sees, so the same state got the note from one and not the
 * other (18 of 2,876 stable roots of the REF_SEED layouts).  The answer's
 * wetted length alone is not enough: suction grows as the keel sinks, and
 * at the least root it may be too weak for the test while deeper roots
 * exist (REF_SEED random layout 549, model Fn_vol 5.30: roots at lambda
 * 2.43, 3.15 and 7.15, the test true from 2.57 on, and the table said
 * ok).  Where no wing can be in suction at the hull alone carrying the
 * weight, or none can lose lift there as fast as the test needs
 * (heave_test_possible_at), that test cannot hold, and the wing call
 * there is not made.  An airborne answer has no wetted length to test.
 * Raises no flag and changes nothing of the solve (cx->ev, its hint,
 * branches and counts are put back); the wing calls it made go to
 * *note_calls (equilibrium_result's note_aero_calls, for tests).
 */
static int
heave_unsure_at_answer(struct eq_ctx *cx, int *note_calls)
{
	struct eq_eval keep;
	struct savitsky_load_hint hint;
	double lambda = cx->ev.att.lambda, tau = cx->tau, deep, deeper, per, dl_max, step, l;
	int bad = cx->bad, branches = cx->branches, calls = cx->aero_calls, unsure = 0, k;

	*note_calls = 0;
	if (!(lambda > 0) || trim_at(cx, cx->ev.att.trim_rad) != 0)
		return 0;
	if (cx->ev.af.suction && -cx->ev.af.suction_dlift_ddepth_npm * 2.0 * cx->h.beam_m *
	    cx->trim.sin_t >= savitsky_lift_slope_floor(&cx->h, &cx->f, &cx->trim, lambda))
		return 1;
	per = 2.0 * cx->h.beam_m * cx->trim.sin_t;
	dl_max = LOWEST_DEPTH_STEP * cx->least_chord_m / per;
	if (savitsky_lambda_for_load_at_trim(&cx->h, &cx->f, &cx->trim, cx->weight_n, &deep) < 0 ||
	    !(deep > lambda) || !(dl_max > 0) || !isfinite(dl_max) || !heave_test_possible_at(cx, deep))
		return 0;
	keep = cx->ev;
	hint = cx->load_hint;
	cx->tau = cx->ev.att.trim_rad;
	cx->ev.heave_unsure = 0;
	heave_residual(deep, cx);
	/* the search's end only where it is searched: most states have no suction there */
	if (!cx->bad && cx->ev.heave_unsure && savitsky_lambda_for_load_at_trim(&cx->h, &cx->f,
	    &cx->trim, 2.0 * cx->weight_n, &deeper) >= 0) {
		/* suction there: is heave's residual below zero again above the answer? */
		for (k = 1, l = lambda; k <= LOWEST_MAX_STEPS && l < deeper && !unsure && !cx->bad;
		    k++) {
			step = LOWEST_GAP_STEP * cx->ev.af.converging_gap_m / per;
			if (!(step < dl_max))
				step = dl_max;
			l += step;
			unsure = heave_residual(l < deeper ? l : deeper, cx) < 0 && !cx->bad;
		}
	}
	*note_calls = cx->aero_calls - calls;
	cx->ev = keep;
	cx->load_hint = hint;
	cx->tau = tau;
	cx->bad = bad;
	cx->branches = branches;
	cx->aero_calls = calls;
	return unsure;
}

/*
 * The answer from the state in cx (an evaluation in full at the answer's
 * trim): attitude with its note, the wings' range note.  Formed in *out
 * itself (untouched on failure: that is decided first), not copied there
 * from a local: the struct's copy was 120 instructions a point.
 */
static int
ctx_result(struct eq_ctx *cx, struct equilibrium_result *out)
{
	/*
	 * The note, at the trim prepared (savitsky_attitude_at's bits without
	 * forming the trim's terms again; heave_unsure_at_answer finds them)
	 */
	if (cx->ev.att.status == HYDRO_OUT_OF_RANGE && (trim_at(cx, cx->ev.att.trim_rad) != 0 ||
	    savitsky_attitude_noted_at_trim(&cx->h, &cx->f, &cx->trim, cx->ev.att.lambda,
	    &cx->ev.att) < 0))
		return HYDRO_EINVAL;
	memset(out, 0, sizeof(*out));
	out->att = cx->ev.att;
	out->bal = cx->ev.bal;
	out->aero = cx->ev.af;
	out->load_n = cx->ev.load_n;
	out->spray_n = cx->ev.spray_n;
	out->airborne = cx->ev.att.lambda <= 0;
	out->iterations = cx->iterations;
	out->aero_calls = cx->aero_calls;
	out->status = cx->ev.att.status;
	util_str_append(out->note, sizeof(out->note), ", ", cx->ev.att.note);
	if (cx->ev.af.status == AERO_OUT_OF_RANGE) {
		char an[sizeof(out->note)];

		aero_forces_note(cx->sc->aero, &cx->ev.af, an, sizeof(an));
		util_str_append(out->note, sizeof(out->note), ", ", an);
		out->status = HYDRO_OUT_OF_RANGE;
	}
	if (heave_unsure_at_answer(cx, &out->note_aero_calls)) {
		/*
		 * A wing in suction may let several wetted lengths balance heave
		 * here; the least is the answer (solve_lambda_lowest), a choice
		 * the paper's method does not make: say so.
		 */
		util_str_append(out->note, sizeof(out->note), ", ",
		    "heave: least of its roots (wing suction)");
		out->status = HYDRO_OUT_OF_RANGE;
	}
	return out->status;
}

/*
 * ln of the trim of scan point i: the scan works in u = ln(tau) (Brent's
 * variable), and the trims are exp(u), since exp and log do not
 * round-trip exactly (pitch_residual_log's memo must see the grid's own
 * values).
 */
static double
scan_u(int i)
{
	if (i <= 0)
		i = 0;
	if (i > SCAN_STEPS)
		i = SCAN_STEPS;
	return log(TAU_LO + (TAU_HI - TAU_LO) * i / (double)SCAN_STEPS);
}

/*
 * The jump rule (vehicle.h).  Only where the first test reads a jump does
 * it cost more: 3 evaluations a halving, about 17 from a bracket of the
 * default tolerance to EQUILIBRIUM_JUMP_RES at 2.5 deg; over REF_SEED's
 * 600 layouts the planing solves' trims evaluated grew by 2.4 %.
 */
int
equilibrium_bracket_is_root(int (*m)(void *p, double trim_rad, double *m_nm), void *p,
    double *lo, double *hi, double *m_lo, double *m_hi)
{
	double a = *lo, b = *hi, ma = *m_lo, mb = *m_hi;

	for (;;) {
		double w = b - a, wa, wb, c, mc;

		if (m(p, a - EQUILIBRIUM_JUMP_WIDEN * w, &wa) < 0 ||
		    m(p, b + EQUILIBRIUM_JUMP_WIDEN * w, &wb) < 0)
			return -1;
		if (fabs(ma - mb) <= 0.5 * fabs(wa - wb)) {
			*lo = a;
			*hi = b;
			*m_lo = ma;
			*m_hi = mb;
			return 1;
		}
		/* a jump at this width: is there a root beside it, inside the bracket? */
		if (!(w > EQUILIBRIUM_JUMP_RES * a))
			return 0;
		c = 0.5 * (a + b);
		if (m(p, c, &mc) < 0)
			return -1;
		if ((mc > 0) == (ma > 0)) {
			a = c;
			ma = mc;
		} else {
			b = c;
			mb = mc;
		}
	}
}

/* scan_u(i), and its trim in *tau: the grid's where cx has it (the same bits). */
static double
scan_at(const struct eq_ctx *cx, int i, double *tau)
{
	double u;

	if (cx->grid != NULL && i >= 0 && i <= SCAN_STEPS) {
		*tau = cx->grid->pt[i].calls.trim_rad;
		return cx->grid->pt[i].u;
	}
	u = scan_u(i);
	*tau = exp(u);
	return u;
}

double
equilibrium_scan_trim(int i)
{
	return exp(scan_u(i));
}

/*
 * Small, as the grid is part of every vehicle: a first one of 4.8 kB a
 * scale (each point's whole savitsky_trim and spray terms, 700
 * instructions fewer a point than these calls alone) made bench_model's
 * parametric sweep, a vehicle loaded and freed per value, 3 times slower
 * (13,500 points a second against 42,600): 100 loads took 18,000 page
 * faults against 900, in memset and memmove (perf), malloc's heap no
 * longer reused across loads.  4 kB more a vehicle did that to the code
 * before it too; 2 kB did not.
 */
void
equilibrium_grid_prepare(struct vehicle *v)
{
	struct equilibrium_grid *g = &v->grid;
	struct savitsky_hull h;
	double trim[SCAN_STEPS + 1], sin_t[SCAN_STEPS + 1], cos_t[SCAN_STEPS + 1];
	int i;

	memset(g, 0, sizeof(*g));
	hull_of(&v->full, &h);
	g->deadrise_rad = h.deadrise_rad;
	for (i = 0; i <= SCAN_STEPS; i++) {
		struct equilibrium_grid_point *p = &g->pt[i];
		struct savitsky_trim t;

		p->u = scan_u(i);
		if (savitsky_trim_calls_of(exp(p->u), &p->calls) != HYDRO_OK ||
		    savitsky_trim_prepare(&h, p->calls.trim_rad, &t) != HYDRO_OK)
			return;		/* not ok: every context forms its own */
		if (spray_whisker_angles(&t, &p->spray) == HYDRO_OK)
			g->spray_ok |= 1u << i;
		trim[i] = p->calls.trim_rad;
		sin_t[i] = p->calls.sin_t;
		cos_t[i] = p->calls.cos_t;
	}
	g->ok = 1;
	/*
	 * The wings with the hull clear at these trims, in each scale's own
	 * lengths (ctx_aero takes them at the grid's trims, keel depth 0):
	 * about 4,500 instructions a trim and scale, where an airborne speed
	 * of the 100-speed sweep calls the wings at 7 of them.
	 */
	if (v->full.aero != NULL)
		aero_vehicle_clear_prepare(v->full.aero, SCAN_STEPS + 1, trim, sin_t, cos_t);
	if (v->model.aero != NULL)
		aero_vehicle_clear_prepare(v->model.aero, SCAN_STEPS + 1, trim, sin_t, cos_t);
}

int
equilibrium_at_trim(const struct vehicle *v, const struct vehicle_scale *sc, double speed_mps,
    double density_kgpm3, double viscosity_m2ps, double trim_rad, struct equilibrium_result *out)
{
	struct eq_ctx cx;
	int st = HYDRO_EINVAL;

	if (v == NULL || sc == NULL || out == NULL || !(trim_rad > 0 && trim_rad < 30 * DEG) ||
	    !(speed_mps > 0) || !isfinite(speed_mps))
		return HYDRO_EINVAL;
	if (ctx_init(&cx, v, sc, speed_mps, density_kgpm3, viscosity_m2ps) == 0) {
		pitch_eval(trim_rad, &cx);
		if (!cx.bad)
			st = ctx_result(&cx, out);
		else if (cx.heave_exhausted)
			st = EQUILIBRIUM_NOT_CONVERGED;
	}
	gsl_root_fsolver_free(cx.inner);
	return st;
}

/*
 * A pair of roots inside one scan step.  The scan sees only the ends of a
 * step (0.825 deg), and where the residual makes an excursion to the
 * other sign and back inside it (an unstable root and the stable one a
 * few tenths of a degree apart, as wings come near the water at speed)
 * both ends have the same sign and the lowest stable root is passed by:
 * 13 of the 1,680 points of test_predict's REF_SEED layouts, all below
 * 1.9 deg.  Such an excursion leaves a mark on the scan's values: |M|
 * falls towards zero and rises again, a local minimum of |M| at a grid
 * point (or at the first one, TAU_LO, where |M| grows from there).  Only
 * there is the stretch searched: golden section in u = ln(tau) for the
 * extremum of M towards the other sign, to PAIR_RES in u (2 % of the
 * trim, finer than equilibrium_roots' 2.3 % grid), stopping at the first
 * evaluation of the other sign.  The search assumes one extremum in the
 * stretch; an excursion with |M| monotone over the grid points around it
 * is still passed by.  Nor is the search cut short where M first moves
 * away from the other sign just above TAU_LO: it may turn within the
 * stretch (a probe 0.1 % above 0.2 deg that skipped it lost a stable root
 * at 0.45 deg, answering no equilibrium, a higher root or take-off, at
 * 28 of 229,200 points: 600 random layouts, both scales, Fn_vol
 * 0.5:10:0.05; test_predict test_pair_not_skipped).  Returns 1 with *us
 * (and *ms, M in full there) of the other sign, 0 if none, and cx->bad on
 * a failed evaluation.
 */
#define PAIR_RES 0.02
#define GOLDEN 0.6180339887498949

static double
pair_toward(struct eq_ctx *cx, double u, int bow_up, double *m)
{
	*m = pitch_residual(exp(u), cx);
	return bow_up ? -*m : *m;	/* > 0 (bow-up ends: >= 0) is the other sign */
}

static int
pair_other(double g, int bow_up)
{
	return bow_up ? g >= 0 : g > 0;
}

static int
scan_pair_search(struct eq_ctx *cx, double ua, double ub, int bow_up, double *us, double *ms)
{
	double a = ua, b = ub, c = b - GOLDEN * (b - a), d = a + GOLDEN * (b - a), fc, fd, mc, md;

	fc = pair_toward(cx, c, bow_up, &mc);
	if (cx->bad || pair_other(fc, bow_up))
		goto found_c;
	fd = pair_toward(cx, d, bow_up, &md);
	if (cx->bad || pair_other(fd, bow_up))
		goto found_d;
	while (b - a > PAIR_RES) {
		if (fc > fd) {
			b = d;
			d = c;
			fd = fc;
			md = mc;
			c = b - GOLDEN * (b - a);
			fc = pair_toward(cx, c, bow_up, &mc);
			if (cx->bad || pair_other(fc, bow_up))
				goto found_c;
		} else {
			a = c;
			c = d;
			fc = fd;
			mc = md;
			d = a + GOLDEN * (b - a);
			fd = pair_toward(cx, d, bow_up, &md);
			if (cx->bad || pair_other(fd, bow_up))
				goto found_d;
		}
	}
	return 0;
found_c:
	*us = c;
	*ms = mc;
	return !cx->bad;
found_d:
	*us = d;
	*ms = md;
	return !cx->bad;
}

/* The residual in full, for equilibrium_bracket_is_root. */
static int
planing_residual(void *p, double tau, double *m)
{
	struct eq_ctx *cx = p;

	*m = pitch_residual(tau, cx);
	return cx->bad ? -1 : 0;
}

int
equilibrium_planing(const struct vehicle *v, const struct vehicle_scale *sc,
    double speed_mps, double density_kgpm3, double viscosity_m2ps, double tol_trim_rad,
    int max_iter, struct equilibrium_result *out)
{
	struct eq_ctx cx;
	gsl_function fn;
	gsl_root_fsolver *outer = NULL;
	double tau = 0;
	int st = HYDRO_EINVAL, gs = GSL_CONTINUE, it = 0;

	fn.function = pitch_residual_log;
	fn.params = &cx;
	outer = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (ctx_init(&cx, v, sc, speed_mps, density_kgpm3, viscosity_m2ps) != 0 || outer == NULL)
		goto out;
	/*
	 * The trim is the lowest stable root: scanning up from TAU_LO in
	 * steps of (TAU_HI - TAU_LO) / SCAN_STEPS for the first change from
	 * bow-up to bow-down.  Near take-off the residual can have three
	 * roots (the water-borne trim, an unstable one where the hull is
	 * nearly clear, and the wings' own trim with the hull clear); Brent
	 * over the whole bracket would land on any of them, depending only
	 * on where its steps fall.  The lowest stable one is the branch the
	 * craft follows as it accelerates from the hump, and the only one
	 * that is the same whatever the bracket.  Grid points are
	 * exp(u) with u on a grid in ln(tau), the very values Brent's set()
	 * will ask for again (the memo then has them).
	 */
	{
		int i, found = 0, pass;

		/*
		 * Pass 0 takes a scan point's sign from a quick look where that
		 * is sure, and hands Brent the bracket with those estimates at
		 * its ends (Brent needs only their signs; its own steps are full
		 * evaluations).  The bracket Brent ends with must then show the
		 * change of sign in full values.  If it does not (a quick sign
		 * was wrong), or pass 0 finds no change at all, pass 1 repeats
		 * the scan with full evaluations only: either way the bracket is
		 * the one the plain scan finds.
		 */
		for (pass = 0; pass < 2 && !found; pass++) {
			double t0, u0 = scan_at(&cx, 0, &t0), u1 = u0, t1 = t0, r0, r1 = 0;
			double xl, xu, lo = 0, hi = 0, ur, uprev = 0, fprev = 0, f2;
			/* Brent's root and last bracket's ends in u, and their trims */
			double ul, uh, known_u[3], known_t[3];
			int nprev, c0, c1;	/* clear of the water at t0, t1 */
			int clear_lo;		/* ... and at the final bracket's bow-up end */
			double up = 0, rp = 0;	/* the grid point before t0 and its residual */
			int have_prev = 0;

			/*
			 * A wrong quick sign anywhere else makes a change of sign next
			 * to it, which the check of Brent's final bracket catches;
			 * only a wrong bow-down sign at the first point hides a root
			 * (the first pair then shows no change).  So a bow-down first
			 * point is solved in full: from its cold start (no solved trim
			 * yet) the quick look can be wrong, and was at the LCG 4.7 m
			 * vehicle near Fn_vol 8.25, sending the scan past the
			 * water-borne root to the wings' own trim.
			 */
			r0 = pass == 0 ? pitch_scan(&cx, t0) : pitch_residual(t0, &cx);
			if (!cx.bad && r0 <= 0)
				r0 = pitch_residual(t0, &cx);
			if (cx.bad)
				goto out;
			c0 = cx.ev.att.lambda <= 0;
			i = 0;
			for (;;) {
				/* the next change from bow-up to bow-down */
				for (i = i + 1; i <= SCAN_STEPS; i++) {
					u1 = scan_at(&cx, i, &t1);
					r1 = pass == 0 ? pitch_scan(&cx, t1) : pitch_residual(t1, &cx);
					if (cx.bad)
						goto out;
					c1 = cx.ev.att.lambda <= 0;
					if (r0 > 0 && r1 <= 0)
						break;
					/*
					 * The hull leaves (or meets) the water between the two
					 * points.  The residual is continuous there (N = 0 on
					 * both sides, pitch_moment_clear) but has a kink, and
					 * near take-off the bow-up stretch between the kink and
					 * the wings' own trim can be far narrower than a step
					 * (0.035 deg at model Fn_vol 8.545): the grid alone
					 * passes it by and puts take-off where a grid point
					 * happens to fall in it.  So the kink is found (the
					 * clear/water boundary, bisected to half the tolerance)
					 * and its two sides join the scan.
					 */
					if (c0 != c1 && (r0 <= 0 || r1 <= 0)) {
						double ua = u0, ub = u1, ra, rb;

						while (exp(ub) - exp(ua) > 0.5 * tol_trim_rad) {
							double um = 0.5 * (ua + ub);

							pitch_residual(exp(um), &cx);
							if (cx.bad)
								goto out;
							if ((cx.ev.att.lambda <= 0) == c0)
								ua = um;
							else
								ub = um;
						}
						ra = pitch_residual(exp(ua), &cx);
						rb = pitch_residual(exp(ub), &cx);
						if (cx.bad)
							goto out;
						if (r0 > 0 && ra <= 0) {
							u1 = ua;
							r1 = ra;
							c1 = c0;
						} else if (ra > 0 && rb <= 0) {
							u0 = ua;
							r0 = ra;
							u1 = ub;
							r1 = rb;
						} else if (rb > 0 && r1 <= 0) {
							u0 = ub;
							r0 = rb;
							c0 = c1;
						} else if (cx.branches && ra <= 0 && rb <= 0 &&
						    (c0 ? r1 <= 0 : r0 <= 0)) {
							/*
							 * Both sides of the kink and the water-side grid
							 * end bow-down, with branches about: the least
							 * heave root may jump inside the water side to a
							 * bow-up stretch (solve_lambda_lowest;
							 * test_bracket_ends_as_checked's layout, 10.612
							 * deg), which the golden search finds; its
							 * bow-up point and the bow-down end above it are
							 * the bracket.
							 */
							double us = 0, ms = 0;

							if (scan_pair_search(&cx, c0 ? ub : u0, c0 ? u1 : ua, 0,
							    &us, &ms)) {
								if (!c0) {
									u1 = ua;
									r1 = ra;
									c1 = c0;
								}
								u0 = us;
								r0 = ms;
								c0 = 0;
							}
							if (cx.bad)
								goto out;
						}
						if (r0 > 0 && r1 <= 0) {
							t0 = exp(u0);
							t1 = exp(u1);
							break;
						}
					}
					/*
					 * Same signs at both ends, |M| at a local minimum at
					 * t0 (or growing from TAU_LO): a pair inside?
					 * (scan_pair_search; bow-up ends hide a stable root
					 * then an unstable one, bow-down ends the reverse.)
					 */
					if (!c0 && !c1 && (r0 > 0) == (r1 > 0)) {
						int bu = r1 > 0, lowmin = bu ? r0 < r1 : r0 > r1;
						double us = 0, ms = 0, sa = u0;

						if (have_prev && (rp > 0) == bu && (bu ? r0 < rp : r0 > rp))
							sa = up;
						else if (!(i == 1 && lowmin))
							lowmin = 0;
						if (lowmin && scan_pair_search(&cx, sa, u1, bu, &us, &ms)) {
							if (bu) {	/* the stable root: bow-up end below us */
								if (us < u0) {
									u0 = up;
									r0 = rp;
								}
								u1 = us;
								r1 = ms;
							} else {	/* bow-down end above us */
								if (us < u0) {
									u1 = u0;
									r1 = r0;
								}
								u0 = us;
								r0 = ms;
							}
							t0 = exp(u0);
							t1 = exp(u1);
							break;
						}
						if (cx.bad)
							goto out;
					}
					up = u0;
					rp = r0;
					have_prev = !c0 && !c1;
					u0 = u1;
					t0 = t1;
					r0 = r1;
					c0 = c1;
				}
				if (i > SCAN_STEPS)
					break;		/* no (further) change of sign */
				/*
				 * set() evaluates both ends again and calls GSL's error
				 * handler (abort by default) if they do not straddle
				 * zero.  It is handed u0, u1 (not log(t0), log(t1): exp
				 * and log do not round-trip exactly) and reads the values
				 * this check saw (cx.pin_*), so a bracket GSL would refuse
				 * sends the scan to pass 1 instead.  The memo alone did
				 * not make sure of it: with u0 let go, set()'s fresh
				 * solve there found another heave root, of the other sign
				 * (test_bracket_ends_as_checked).
				 */
				xl = pitch_residual_log(u0, &cx);
				xu = pitch_residual_log(u1, &cx);
				if (cx.bad)
					goto out;
				if (!(xl > 0 && xu <= 0))
					break;
				cx.pin_u[0] = u0;
				cx.pin_r[0] = xl;
				cx.pin_u[1] = u1;
				cx.pin_r[1] = xu;
				cx.npin = 2;
				gs = gsl_root_fsolver_set(outer, &fn, u0, u1);
				cx.npin = 0;
				if (gs != GSL_SUCCESS || cx.bad)
					goto out;
				gs = GSL_CONTINUE;
				it = 0;
				nprev = 0;
				known_u[1] = known_u[2] = NAN;
				known_t[1] = known_t[2] = 0;
				while (gs == GSL_CONTINUE && it < max_iter) {
					const struct eq_memo *m;

					it++;
					if (gsl_root_fsolver_iterate(outer) != GSL_SUCCESS || cx.bad)
						goto out;
					ur = gsl_root_fsolver_root(outer);
					/* the root is the u pitch_residual_log took last, as a rule */
					tau = ur == cx.log_u ? cx.log_tau : exp(ur);
					known_u[0] = ur;
					known_t[0] = tau;
					ul = gsl_root_fsolver_x_lower(outer);
					uh = gsl_root_fsolver_x_upper(outer);
					lo = exp_known(ul, known_u, known_t, 3);
					hi = exp_known(uh, known_u, known_t, 3);
					known_u[1] = ul;
					known_t[1] = lo;
					known_u[2] = uh;
					known_t[2] = hi;
					gs = hi - lo < tol_trim_rad ? GSL_SUCCESS : GSL_CONTINUE;
					m = memo_find(&cx, tau, 0);
					if (gs == GSL_SUCCESS || m == NULL) {
						nprev = 0;
						continue;
					}
					/*
					 * Brent closes its bracket only after its iterate
					 * has converged to rounding, with a step of an ulp
					 * across the root: one evaluation to reach 1e-16 and
					 * one to close.  Where the secant through its last
					 * two iterates says the root lies within a quarter
					 * of the tolerance, one evaluation half a tolerance
					 * beyond it closes the bracket instead, and the
					 * iterate is the answer (within the tolerance, as
					 * Brent's would be).  If it does not straddle the
					 * root, Brent goes on as before; nor where the hull
					 * is clear of the water at either (the residual's
					 * step where it leaves the water is no smooth root
					 * for a secant to predict, and which side of it
					 * the answer lands on is its status: the hull just
					 * touching or airborne).
					 */
					f2 = m->value;
					if (nprev && f2 != fprev && m->ev.att.lambda > 0) {
						double du = -f2 * (ur - uprev) / (f2 - fprev);
						double dir = du > 0 ? 1.0 : -1.0;
						double tp = tau * exp(du) + dir * 0.5 * tol_trim_rad;

						if (tau * fabs(du) < 0.25 * tol_trim_rad && tp > lo && tp < hi) {
							/* m may be reused by this evaluation: f2 holds its value */
							double fp = pitch_residual(tp, &cx);

							if (cx.bad)
								goto out;
							if ((fp > 0) != (f2 > 0) && cx.ev.att.lambda > 0) {
								lo = tp < tau ? tp : tau;
								hi = tp < tau ? tau : tp;
								gs = GSL_SUCCESS;
								break;
							}
						}
					}
					uprev = ur;
					fprev = f2;
					nprev = 1;
				}
				if (gs != GSL_SUCCESS) {
					/*
					 * max_iter ran out inside a bracket that holds a root:
					 * not "no equilibrium".  The state at the last iterate,
					 * with the count and the bracket left, for the caller.
					 */
					pitch_residual(tau, &cx);
					if (cx.bad || ctx_result(&cx, out) < 0)
						goto out;
					snprintf(out->note, sizeof(out->note), "trim not converged: max_iter "
					    "%d used, bracket %.4f..%.4f deg", it, lo / DEG, hi / DEG);
					out->status = st = EQUILIBRIUM_NOT_CONVERGED;
					goto out;
				}
				/* full values at the final bracket's ends (mostly in the memo) */
				xl = pitch_residual(lo, &cx);
				clear_lo = cx.ev.att.lambda <= 0;
				xu = pitch_residual(hi, &cx);
				if (cx.bad)
					goto out;
				/*
				 * An iterate that hits the root exactly collapses GSL's
				 * bracket onto it, both ends 0: a root too (at model
				 * scale, residuals of a few N m, Brent's superlinear
				 * steps do get there; taking that as a wrong sign lost
				 * the point).
				 */
				if (!(xl >= 0 && xu <= 0))
					break;		/* a quick sign was wrong: pass 1 */
				/*
				 * A root, or a jump?  Where the heave balance switches
				 * between two wetted lengths (solve_lambda_lowest: only
				 * with a wing in suction) the residual jumps, and Brent
				 * ends on the jump.  Across a root the residual's change
				 * shrinks with the bracket; across a jump it does not.
				 * So with branches about, equilibrium_bracket_is_root
				 * decides (vehicle.h: the change across the final bracket
				 * against the change across EQUILIBRIUM_JUMP_WIDEN widths
				 * on either side, the bracket halved while it reads as a
				 * jump, so that a root beside one is still found).  A jump
				 * from bow-up to bow-down balances nothing: the scan goes
				 * on above it.  (Where the hull leaves the water the
				 * residual has a kink, not a step: N <= 0 is clear,
				 * pitch_moment_clear.  cx holds the bracket's bow-down
				 * end, evaluated last.)  Where the hull meets the water
				 * inside the bracket (clear at its bow-up end, on it at
				 * the bow-down one), N starts from 0 but the wetted
				 * length need not: REF_SEED layout 215 at model Fn_vol 9
				 * is clear up to 0.2128 deg and touches there with
				 * lambda 5.45 at once, and M steps from +0.56 to -0.96
				 * N m with no zero between (D_f a of that length).  So
				 * that bracket gets the jump test too, with or without
				 * branches; a continuous kink passes it (its change
				 * across the bracket is at most a tenth of the wide one).
				 */
				if ((!cx.branches && !clear_lo) || cx.ev.att.lambda <= 0) {
					found = 1;
					break;
				}
				{
					double a = lo, b = hi;
					int rc = equilibrium_bracket_is_root(planing_residual, &cx, &a, &b, &xl,
					    &xu);

					if (rc < 0 || cx.bad)
						goto out;
					if (rc) {
						/*
						 * A root beside a jump inside Brent's bracket: its
						 * iterate may be across the jump, on the other
						 * heave root; the answer is the narrowed bracket's
						 * end nearer zero.
						 */
						if (b - a < hi - lo)
							tau = fabs(xl) <= fabs(xu) ? a : b;
						found = 1;
						break;
					}
					/*
					 * A jump: the scan goes on from the next grid point,
					 * with no line of warm starts through the test's last
					 * two trims, which its halvings left as little as
					 * 1e-9 of the trim apart: the wings' lift extrapolated
					 * along it a grid step on was nonsense (REF_SEED
					 * layout 223 at full Fn_vol 6: lambda 7.9e16 at 1.85
					 * deg from a jump at 0.462, and the point lost).
					 */
					cx.ws_n = 0;
				}
				u0 = u1;
				t0 = t1;
				r0 = r1;
				c0 = c1;
			}
		}
		if (!found)
			goto out;
	}
	/* the state at Brent's root (from the memo, in full) */
	pitch_residual(tau, &cx);
	if (cx.bad)
		goto out;
	/* the answer's note (the solve formats none) */
	st = ctx_result(&cx, out);
out:
	/*
	 * every failed evaluation left cx.bad (scan_estimate clears only its
	 * own); a heave solve out of its budget is not converged, not a model
	 * that cannot be evaluated: its trim, for the caller's note
	 */
	if (st == HYDRO_EINVAL && cx.heave_exhausted) {
		memset(out, 0, sizeof(*out));
		out->iterations = cx.iterations;
		out->aero_calls = cx.aero_calls;
		snprintf(out->note, sizeof(out->note), "heave not converged: Brent budget %d used "
		    "at trim %.4f deg", cx.heave_max_iter, cx.heave_exhausted_tau / DEG);
		out->status = st = EQUILIBRIUM_NOT_CONVERGED;
	} else if (st == HYDRO_EINVAL && cx.bad) {
		st = EQUILIBRIUM_EVAL_FAILED;
	}
	gsl_root_fsolver_free(outer);
	gsl_root_fsolver_free(cx.inner);
	return st;
}
