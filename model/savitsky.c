/*
 * savitsky.c - the prismatic planing hull of Savitsky (1964), "Hydrodynamic
 * design of planing hulls", Marine Technology 1(1): lift, centre of
 * pressure, wetted lengths, bottom friction and the simple and general
 * equilibrium cases (hydrodynamics.md section 4).  The AAMV equilibrium
 * (equilibrium.c) builds on the same pieces, adding the wings' forces.
 *
 * Two extensions below the fitted data, both needed because an AAMV runs
 * its hull down to zero load at take-off, and both continuous with
 * Savitsky's formulas:
 *  - The deadrise correction C_L,beta = C_L0 - 0.0065 beta C_L0^0.6 turns
 *    negative for small C_L0 (zero at C_L0 = (0.0065 beta)^2.5), which
 *    would leave a wetted hull carrying no load.  Below c_t = (2 k)^2.5,
 *    k = 0.0065 beta (where the correction has halved the lift) we use the
 *    quadratic through the origin matching value and slope at c_t, so the
 *    lift goes to zero with C_L0 and lambda.  Flagged "C_L0".
 *  - With dry chines (L_K - L_C = (b/pi) tan(beta)/tan(tau) exceeding the
 *    2 lambda b a wetted triangle allows) the keel length is taken as
 *    2 lambda b: the mean of a triangle from the keel, continuous with the
 *    wet-chine relation where L_C reaches 0.  Flagged "lambda (chines dry)".
 *
 * Trim enters the tau^1.1 terms in degrees, as Savitsky fitted it.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "common/util.h"
#include "model/hydro.h"

#define DEG (M_PI / 180.0)

/* x^2.5 for x >= 0: x^2 sqrt(x), within 2 ulp of pow() at a fifth the cost. */
static double
pow25(double x)
{
	return x * x * sqrt(x);
}

/*
 * C_L,beta of C_L0 with the low-lift extension; k = 0.0065 beta_deg.
 * cl0_06: C_L0^0.6 where the caller has it (> 0), else formed here.
 */
static double
clbeta_of(double cl0, double k, double cl0_06)
{
	double ct;

	if (cl0 <= 0)
		return 0;
	if (k <= 0)
		return cl0;
	ct = pow25(2.0 * k);
	if (cl0 >= ct)
		return cl0 - k * (cl0_06 > 0 ? cl0_06 : pow(cl0, 0.6));
	/* value 0.5 ct, slope 0.7 at ct: 0.3 c + 0.2 c^2 / ct */
	return 0.3 * cl0 + 0.2 * cl0 * cl0 / ct;
}

/*
 * Inverse of clbeta_of.  Above ct, Newton on u = c^0.2, where the equation
 * is the polynomial u^5 - k u^3 = clb (c^0.6 = u^3): one pow() for the
 * start instead of one a step.  The polynomial is increasing and convex
 * for u^2 > 0.6 k, which holds above ct (u^2 >= ct^0.4 = 2k), so Newton
 * from the right converges monotonically; the start c = 2 clb lies right
 * of the root (the ratio clb / c is >= 0.5 above ct).
 */
static double
cl0_of(double clb, double k, double *u_hint, double *cl0_06)
{
	double ct, u, uct, ucap;
	int i;

	*cl0_06 = 0;
	if (clb <= 0)
		return 0;
	if (k <= 0)
		return clb;
	ct = pow25(2.0 * k);
	if (clb < 0.5 * ct) {
		/* 0.2/ct c^2 + 0.3 c - clb = 0 */
		double a = 0.2 / ct;

		return (-0.3 + sqrt(0.09 + 4.0 * a * clb)) / (2.0 * a);
	}
	uct = sqrt(2.0 * k);	/* ct^0.2 = ((2k)^2.5)^0.2 */
	/*
	 * A start from the caller's last answer (u_hint, a nearby load) saves
	 * the pow() and most steps.  Left of the root the first step lands
	 * right of it (the polynomial is convex there), possibly far: ucap,
	 * an upper bound of the root that costs no pow() ((2 clb)^0.2 is at
	 * most max(1, 2 clb)), stops that.
	 */
	ucap = 2.0 * clb > 1.0 ? 2.0 * clb : 1.0;
	if (u_hint != NULL && *u_hint >= uct && *u_hint < ucap)
		u = *u_hint;
	else
		u = pow(2.0 * clb, 0.2);
	for (i = 0; i < 60; i++) {
		double u2 = u * u, u3 = u2 * u;
		double g = u3 * u2 - k * u3 - clb;
		double dg = 5.0 * u2 * u2 - 3.0 * k * u2;
		double du = g / dg;

		u -= du;
		if (u < uct)
			u = uct;
		if (u > ucap)
			u = ucap;
		if (fabs(du) < 1e-8 * u)
			break;		/* as in lambda_of: the error left is near 1e-16 */
	}
	if (u_hint != NULL)
		*u_hint = u;
	*cl0_06 = u * u * u;
	return u * u * u * u * u;
}

/*
 * lambda from C_L0 at trim (td11 = tau_deg^1.1): s = sqrt(lambda),
 * q = 0.012 s + a s^5, a = 0.0055 / cv^2 (the caller's: once a solve).
 */
static double
lambda_of(double cl0, double td11, double a, double *s_hint)
{
	double q, s, s1, s2;
	int i;

	if (cl0 <= 0)
		return 0;
	q = cl0 / td11;
	/*
	 * Each term alone gives an upper bound of the root; the nearer one is
	 * the start, from which Newton on this increasing convex function
	 * comes down monotonically (4-5 steps where the farther took 8-9).
	 * With the caller's last answer (s_hint) the start is that instead,
	 * capped by the first bound (no pow()): from the left of the root the
	 * first step lands right of it, then it comes down as before.
	 */
	s1 = q / 0.012;
	if (s_hint != NULL && *s_hint > 0 && *s_hint < s1) {
		s = *s_hint;
	} else {
		s = s1;
		s2 = pow(q / a, 0.2);
		if (s2 < s)
			s = s2;
	}
	/* one division a step: it is the latency this loop waits on */
	for (i = 0; i < 80; i++) {
		double s4 = s * s * s * s;
		double g = 0.012 * s + a * s4 * s - q;
		double dg = 0.012 + 5.0 * a * s4;
		double ds = g / dg;

		s -= ds;
		if (s > s1)
			s = s1;
		/* quadratic convergence: a step of 1e-8 leaves an error near 1e-16 */
		if (fabs(ds) < 1e-8 * s)
			break;
	}
	if (s_hint != NULL)
		*s_hint = s;
	return s * s;
}

static int
flow_ok(const struct savitsky_hull *h, const struct savitsky_flow *f)
{
	return h != NULL && f != NULL && h->beam_m > 0 && h->deadrise_rad >= 0 &&
	    h->deadrise_rad < 45 * DEG && isfinite(h->lcg_m) && isfinite(h->vcg_m) &&
	    isfinite(h->thrust_angle_rad) && fabs(h->thrust_angle_rad) < 45 * DEG &&
	    isfinite(h->thrust_offset_m) && f->speed_mps > 0 && isfinite(f->speed_mps) &&
	    f->density_kgpm3 > 0 && f->viscosity_m2ps > 0 && f->g_mps2 > 0 && isfinite(f->dcf);
}

/* The terms of a trim alone after its calls (td11, cos_t, sin_t), the hull's own ones already in t. */
static void
trim_rest_terms(struct savitsky_trim *t)
{
	t->tan_t = t->sin_t / t->cos_t;	/* within 2 ulp of tan(): one call fewer a trial trim */
	t->tb = t->tan_beta / t->tan_t;
	/*
	 * tau + epsilon from the two angles' sines and cosines (the thrust
	 * angle's are the hull's, formed once): no second sincos a trial trim.
	 * With epsilon = 0 (the simple case, a thrust line along the keel)
	 * these are cos_t and sin_t exactly; else within 2 ulp of the direct
	 * forms.
	 */
	t->cos_te = t->cos_t * t->cos_eps - t->sin_t * t->sin_eps;
	t->sin_te = t->sin_t * t->cos_eps + t->cos_t * t->sin_eps;
}

/* A trim's library calls (what the scan grid keeps, savitsky_trim_calls_of). */
static void
trim_calls(double trim_rad, struct savitsky_trim_calls *c)
{
	c->trim_rad = trim_rad;
	c->td11 = pow(trim_rad / DEG, 1.1);
	c->cos_t = cos(trim_rad);
	c->sin_t = sin(trim_rad);
}

/* The terms of a trim from its calls, the hull's own ones already in t. */
static void
trim_calls_terms(const struct savitsky_trim_calls *c, struct savitsky_trim *t)
{
	t->trim_rad = c->trim_rad;
	t->tau_deg = c->trim_rad / DEG;
	t->td11 = c->td11;
	t->cos_t = c->cos_t;
	t->sin_t = c->sin_t;
	trim_rest_terms(t);
}

/* The terms of a trim alone, the hull's own ones already in t. */
static void
trim_only_terms(double trim_rad, struct savitsky_trim *t)
{
	struct savitsky_trim_calls c;

	trim_calls(trim_rad, &c);
	trim_calls_terms(&c, t);
}

/* The hull's own terms of savitsky_trim_prepare. */
static void
hull_terms(const struct savitsky_hull *h, struct savitsky_trim *t)
{
	t->eps_rad = h->simple ? 0 : h->thrust_angle_rad;
	t->tan_beta = tan(h->deadrise_rad);
	t->cos_beta = cos(h->deadrise_rad);
	t->cos_eps = cos(t->eps_rad);
	t->sin_eps = sin(t->eps_rad);
	t->arm_a_m = h->simple ? 0 : h->vcg_m - 0.25 * h->beam_m * t->tan_beta;
}

/* The terms of savitsky_trim_prepare, for any trim. */
static void
trim_terms(const struct savitsky_hull *h, double trim_rad, struct savitsky_trim *t)
{
	hull_terms(h, t);
	trim_only_terms(trim_rad, t);
}

int
savitsky_trim_prepare(const struct savitsky_hull *h, double trim_rad, struct savitsky_trim *t)
{
	if (h == NULL || t == NULL || !(trim_rad > 0 && trim_rad < 30 * DEG))
		return HYDRO_EINVAL;
	trim_terms(h, trim_rad, t);
	return HYDRO_OK;
}

int
savitsky_trim_retrim(const struct savitsky_trim *like, double trim_rad,
    struct savitsky_trim *t)
{
	if (like == NULL || t == NULL || !(trim_rad > 0 && trim_rad < 30 * DEG))
		return HYDRO_EINVAL;
	if (t != like)
		*t = *like;
	trim_only_terms(trim_rad, t);
	return HYDRO_OK;
}

int
savitsky_trim_given(const struct savitsky_hull *h, const struct savitsky_trim *like,
    const struct savitsky_trim_calls *c, struct savitsky_trim *t)
{
	if ((h == NULL && like == NULL) || c == NULL || t == NULL ||
	    !(c->trim_rad > 0 && c->trim_rad < 30 * DEG))
		return HYDRO_EINVAL;
	if (like == NULL)
		hull_terms(h, t);
	else if (t != like)
		*t = *like;
	trim_calls_terms(c, t);
	return HYDRO_OK;
}

int
savitsky_trim_calls_of(double trim_rad, struct savitsky_trim_calls *c)
{
	if (c == NULL || !(trim_rad > 0 && trim_rad < 30 * DEG))
		return HYDRO_EINVAL;
	trim_calls(trim_rad, c);
	return HYDRO_OK;
}

/*
 * The note of attitude()'s fitted range left (range 1..6): "C_V %.2f",
 * "tau %.2f deg", "lambda %.2f", "lambda %.2f (chines dry)", "C_L0 %.4f
 * (deadrise extension)" piece by piece, without snprintf's cost (the
 * answer's note, at every point); num holds as much of a number as the
 * note can, so the cut is snprintf's.  Apart from attitude() so that its
 * code leaves the solver's calls alone.
 */
static void __attribute__((noinline))
attitude_note(int range, double cv, double td, double lambda, double cl0, double re,
    char *note, size_t len)
{
	static const char *const head[] = { "C_V ", "tau ", "lambda ", "lambda ", "C_L0 " };
	static const char *const tail[] = { "", " deg", "", " (chines dry)",
		" (deadrise extension)" };
	const double val[] = { cv, td, lambda, lambda, cl0 };
	char num[sizeof(((struct savitsky_attitude *)0)->note)];

	if (range == 6) {
		snprintf(note, len, "friction Re %.3g", re);
		return;
	}
	if (range < 1 || range > 5)
		return;
	note[0] = '\0';
	util_fmt_fixed(num, sizeof num, val[range - 1], range == 5 ? 4 : 2);
	util_str_append(note, len, NULL, head[range - 1]);
	util_str_append(note, len, NULL, num);
	util_str_append(note, len, NULL, tail[range - 1]);
}

/*
 * The wetted keel length at lambda (its chine length in *chine_m): L_K - L_C
 * = b tan(beta) / (pi tan(tau)) with wet chines, 2 lambda b with dry ones.
 * One place, for attitude() and savitsky_keel_depth_at_trim: the same bits.
 */
static double
keel_wet_of(double b, const struct savitsky_trim *t, double lambda, double *chine_m)
{
	double geo = b / M_PI * t->tb, keel_m;

	if (2.0 * lambda * b >= geo) {
		keel_m = lambda * b + 0.5 * geo;
		*chine_m = keel_m - geo;
	} else {
		keel_m = 2.0 * lambda * b;
		*chine_m = 0;
	}
	return keel_m;
}

double
savitsky_keel_depth_at_trim(const struct savitsky_hull *h, const struct savitsky_trim *t,
    double lambda)
{
	double chine_m;

	return keel_wet_of(h->beam_m, t, lambda, &chine_m) * t->sin_t;
}

/*
 * savitsky_attitude_at; with_note 0 leaves the note empty (status as
 * ever); pre: a prepared hint (h and f passed flow_ok, their terms
 * formed), or NULL.
 */
static int
attitude(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, int with_note, double cl0_06,
    const struct savitsky_load_hint *pre, struct savitsky_attitude *out)
{
	struct savitsky_attitude a;
	double b, v, td, td11, k, q, x, tb, geo, re, cf, trim_rad, cv2, lp_c;
	int range = 0, fst;

	if (!(pre != NULL || flow_ok(h, f)) || t == NULL || !(t->trim_rad > 0 && t->trim_rad < 30 * DEG) ||
	    !(lambda >= 0) || !isfinite(lambda) || out == NULL)
		return HYDRO_EINVAL;
	trim_rad = t->trim_rad;
	memset(&a, 0, sizeof(a));
	b = h->beam_m;
	v = f->speed_mps;
	td = t->tau_deg;
	a.trim_rad = trim_rad;
	a.lambda = lambda;
	if (pre != NULL) {
		k = pre->k;
		a.cv = pre->cv;
		cv2 = pre->cv2;
		lp_c = pre->lp_c;
		q = pre->q_pa;
	} else {
		k = 0.0065 * h->deadrise_rad / DEG;
		a.cv = v / sqrt(f->g_mps2 * b);
		cv2 = a.cv * a.cv;
		lp_c = 5.21 * a.cv * a.cv;
		q = 0.5 * f->density_kgpm3 * v * v;
	}
	td11 = t->td11;
	a.cl0 = td11 * (0.012 * sqrt(lambda) + 0.0055 * pow25(lambda) / cv2);
	a.clbeta = clbeta_of(a.cl0, k, cl0_06);
	a.lift_n = a.clbeta * q * b * b;
	a.lp_m = lambda * b * (0.75 - 1.0 / (lp_c / (lambda * lambda + 1e-300) + 2.39));

	/* Mean bottom velocity; the bracket only empties at lambda < 0.01. */
	x = lambda > 0 ? 1.0 - 0.012 * td11 / (sqrt(lambda) * t->cos_t) : 0;
	a.v1_mps = v * sqrt(x > 0 ? x : 0);
	re = a.v1_mps * lambda * b / f->viscosity_m2ps;
	a.re = re;
	/* Friction of a vanishing wetted area: the coefficient at Re 1e4 times ~0 area. */
	fst = friction_cf(f->line, re > 1e4 ? re : 1e4, &cf);
	if (fst < 0)
		return HYDRO_EINVAL;
	a.cf = cf;
	a.friction_n = f->density_kgpm3 * a.v1_mps * a.v1_mps * lambda * b * b * (cf + f->dcf) /
	    (2.0 * t->cos_beta);

	tb = t->tb;
	geo = b / M_PI * tb;		/* L_K - L_C with wet chines */
	a.keel_wet_m = keel_wet_of(b, t, lambda, &a.chine_wet_m);
	a.keel_depth_m = a.keel_wet_m * t->sin_t;

	if (a.cv < 0.60 || a.cv > 13.0)
		range = 1;
	else if (td < 2.0 || td > 15.0)
		range = 2;
	else if (lambda > 4.0)
		range = 3;
	else if (2.0 * lambda * b < geo)
		range = 4;
	else if (k > 0 && a.cl0 < pow25(2.0 * k))
		range = 5;
	else if (fst == HYDRO_OUT_OF_RANGE)
		range = 6;	/* bottom Re outside the friction line's 1e5..1e10 */
	if (with_note && range > 0)
		attitude_note(range, a.cv, td, lambda, a.cl0, re, a.note, sizeof(a.note));
	a.status = range ? HYDRO_OUT_OF_RANGE : HYDRO_OK;
	*out = a;
	return a.status;
}

int
savitsky_attitude_at(const struct savitsky_hull *h, const struct savitsky_flow *f,
    double trim_rad, double lambda, struct savitsky_attitude *out)
{
	struct savitsky_trim t;

	if (savitsky_trim_prepare(h, trim_rad, &t) < 0)
		return HYDRO_EINVAL;
	return attitude(h, f, &t, lambda, 1, 0, NULL, out);
}

int
savitsky_attitude_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, struct savitsky_attitude *out)
{
	return attitude(h, f, t, lambda, 0, 0, NULL, out);
}

int
savitsky_attitude_noted_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, struct savitsky_attitude *out)
{
	return attitude(h, f, t, lambda, 1, 0, NULL, out);
}

int
savitsky_attitude_at_hint(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, const struct savitsky_load_hint *hint,
    struct savitsky_attitude *out)
{
	int own = hint != NULL && t != NULL && hint->lambda == lambda && hint->trim_rad == t->trim_rad;

	return attitude(h, f, t, lambda, 0, own ? hint->cl0_06 : 0,
	    hint != NULL && hint->checked ? hint : NULL, out);
}

int
savitsky_lambda_for_load(const struct savitsky_hull *h, const struct savitsky_flow *f,
    double trim_rad, double load_n, double *lambda)
{
	struct savitsky_trim t;

	if (savitsky_trim_prepare(h, trim_rad, &t) < 0)
		return HYDRO_EINVAL;
	return savitsky_lambda_for_load_at_trim(h, f, &t, load_n, lambda);
}

int
savitsky_load_hint_prepare(const struct savitsky_hull *h, const struct savitsky_flow *f,
    struct savitsky_load_hint *hint)
{
	if (hint == NULL)
		return HYDRO_EINVAL;
	memset(hint, 0, sizeof(*hint));
	if (!flow_ok(h, f))
		return HYDRO_EINVAL;
	/* the expressions of attitude() and the inversion, term for term */
	hint->checked = 1;
	hint->cv = f->speed_mps / sqrt(f->g_mps2 * h->beam_m);
	hint->cv2 = hint->cv * hint->cv;
	hint->lp_c = 5.21 * hint->cv * hint->cv;
	hint->lam_a = 0.0055 / (hint->cv * hint->cv);
	hint->q_pa = 0.5 * f->density_kgpm3 * f->speed_mps * f->speed_mps;
	hint->qbb = 0.5 * f->density_kgpm3 * f->speed_mps * f->speed_mps * h->beam_m * h->beam_m;
	hint->k = 0.0065 * h->deadrise_rad / DEG;
	return HYDRO_OK;
}

int
savitsky_lambda_for_load_hinted(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double load_n, struct savitsky_load_hint *hint,
    double *lambda)
{
	double cv, clb, cl0, c06, la, k;
	const int pre = hint != NULL && hint->checked;

	if (!(pre || flow_ok(h, f)) || t == NULL ||
	    !(t->trim_rad > 0 && t->trim_rad < 30 * DEG) ||
	    !isfinite(load_n) || lambda == NULL)
		return HYDRO_EINVAL;
	if (pre) {
		clb = load_n / hint->qbb;
		k = hint->k;
		la = hint->lam_a;
	} else {
		cv = f->speed_mps / sqrt(f->g_mps2 * h->beam_m);
		clb = load_n / (0.5 * f->density_kgpm3 * f->speed_mps * f->speed_mps * h->beam_m *
		    h->beam_m);
		k = 0.0065 * h->deadrise_rad / DEG;
		la = 0.0055 / (cv * cv);
	}
	cl0 = cl0_of(clb, k, hint != NULL ? &hint->u : NULL, &c06);
	*lambda = lambda_of(cl0, t->td11, la, hint != NULL ? &hint->s : NULL);
	if (hint != NULL) {
		hint->lambda = *lambda;
		hint->trim_rad = t->trim_rad;
		hint->cl0_06 = c06;
	}
	return HYDRO_OK;
}

int
savitsky_lambda_for_load_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double load_n, double *lambda)
{
	return savitsky_lambda_for_load_hinted(h, f, t, load_n, NULL, lambda);
}

double
savitsky_lift_slope_floor(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda)
{
	double cv2 = f->speed_mps * f->speed_mps / (f->g_mps2 * h->beam_m);
	double lm = sqrt(0.003 * cv2 / 0.020625), l = lambda < lm ? lambda : lm;
	double k = 0.0065 * h->deadrise_rad / DEG;

	if (!(l > 0))
		return INFINITY;	/* phi grows without bound as lambda -> 0 */
	return (k > 0 ? 0.3 : 1.0) * 0.5 * f->density_kgpm3 * f->speed_mps * f->speed_mps *
	    h->beam_m * h->beam_m * t->td11 * (0.006 / sqrt(l) + 0.01375 * l * sqrt(l) / cv2);
}

void
savitsky_balance_at(const struct savitsky_hull *h, const struct savitsky_attitude *a,
    double load_n, double dx_n, double m_up_nm, struct savitsky_balance *out)
{
	struct savitsky_trim t;

	trim_terms(h, a->trim_rad, &t);
	savitsky_balance_at_trim(h, &t, a, load_n, dx_n, m_up_nm, out);
}

void
savitsky_balance_at_trim(const struct savitsky_hull *h, const struct savitsky_trim *t,
    const struct savitsky_attitude *a, double load_n, double dx_n, double m_up_nm,
    struct savitsky_balance *out)
{
	double fo = h->simple ? 0 : h->thrust_offset_m, c, ce = t->cos_eps, df = a->friction_n;

	c = h->lcg_m - a->lp_m;
	/* Surge and heave solved exactly for T and N (determinant cos eps). */
	out->thrust_n = (df + dx_n * t->cos_t + load_n * t->sin_t) / ce;
	out->normal_n = (load_n * t->cos_te - df * t->sin_eps - dx_n * t->sin_te) / ce;
	out->moment_nm = -out->normal_n * c - df * t->arm_a_m + out->thrust_n * fo + m_up_nm;
	out->drag_n = load_n * t->tan_t + df / t->cos_t;
}

struct solve_ctx {
	const struct savitsky_hull *h;
	const struct savitsky_flow *f;
	double load_n;
	int bad;
};

static double
solve_residual(double tau, void *p)
{
	struct solve_ctx *cx = p;
	struct savitsky_trim t;
	struct savitsky_attitude a;
	struct savitsky_balance bal;
	double lambda;

	/* one preparation of the trim for all three (the answer formats its note) */
	if (savitsky_trim_prepare(cx->h, tau, &t) < 0 ||
	    savitsky_lambda_for_load_at_trim(cx->h, cx->f, &t, cx->load_n, &lambda) < 0 ||
	    savitsky_attitude_at_trim(cx->h, cx->f, &t, lambda, &a) < 0) {
		cx->bad = 1;
		return 0;
	}
	savitsky_balance_at_trim(cx->h, &t, &a, cx->load_n, 0, 0, &bal);
	if (!isfinite(bal.moment_nm)) {
		cx->bad = 1;	/* GSL is never handed a non-finite value */
		return 0;
	}
	return bal.moment_nm;
}

int
savitsky_solve(const struct savitsky_hull *h, const struct savitsky_flow *f, double load_n,
    double tau_lo_rad, double tau_hi_rad, double tol_rad, int max_iter,
    struct savitsky_solution *out)
{
	struct solve_ctx cx = { h, f, load_n, 0 };
	gsl_function fn = { solve_residual, &cx };
	gsl_root_fsolver *s = NULL;
	struct savitsky_solution sol;
	double lambda, tau = 0, rlo, rhi;
	int it = 0, st = HYDRO_EINVAL, gs = GSL_CONTINUE;

	if (!flow_ok(h, f) || !(load_n > 0) || !(tau_lo_rad > 0) || !(tau_hi_rad > tau_lo_rad) ||
	    !(tau_hi_rad < 30 * DEG) || !(tol_rad > 0) || max_iter < 1 || out == NULL)
		return HYDRO_EINVAL;
	rlo = solve_residual(tau_lo_rad, &cx);
	rhi = solve_residual(tau_hi_rad, &cx);
	if (cx.bad || (rlo > 0) == (rhi > 0))
		goto out;
	s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (s == NULL || gsl_root_fsolver_set(s, &fn, tau_lo_rad, tau_hi_rad) != GSL_SUCCESS)
		goto out;
	while (gs == GSL_CONTINUE && it < max_iter) {
		it++;
		if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
			goto out;
		tau = gsl_root_fsolver_root(s);
		gs = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
		    gsl_root_fsolver_x_upper(s), tol_rad, 0);
	}
	if (gs != GSL_SUCCESS || cx.bad)
		goto out;
	memset(&sol, 0, sizeof(sol));
	if (savitsky_lambda_for_load(h, f, tau, load_n, &lambda) < 0)
		goto out;
	sol.status = savitsky_attitude_at(h, f, tau, lambda, &sol.att);
	if (sol.status < 0)
		goto out;
	savitsky_balance_at(h, &sol.att, load_n, 0, 0, &sol.bal);
	sol.iterations = it;
	*out = sol;
	st = sol.status;
out:
	gsl_root_fsolver_free(s);
	return st;
}
