/*
 * groundeffect.c - the channel-flow lift of a section near the surface
 * (seed eqs. 4-9), with continuity fixed at the trailing edge.
 *
 * Why the trailing edge: the gap flow leaves the trailing edge at ambient
 * pressure (Kutta condition), so its velocity there is V_inf, and the flux
 * through the gap is V_inf h(0) (Widnall & Barrows 1970; Rozhdestvensky's
 * channel-flow theory).  The seed's eq. 5 is garbled in print; fixing the
 * flux at the leading edge would accelerate the gap flow and give suction.
 *
 * The lower surface is a polyline, so the gap is linear on each panel and
 * the integrals have closed forms there; _eval sums them (fast, exact for
 * the polyline), _quad integrates the same integrand by GSL adaptive
 * quadrature (the check, and the direct reading of the paper).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "model/aero.h"
#include "model/groundeffect.h"

#define QUAD_LIMIT 4000

/* x86 with GCC or Clang: an AVX copy of the panel sums, chosen at run time */
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define GROUNDEFFECT_HAVE_AVX 1
#else
#define GROUNDEFFECT_HAVE_AVX 0
#endif
#if GROUNDEFFECT_HAVE_AVX || defined(__SSE2__)
#include <immintrin.h>
#endif

struct groundeffect_workspace {
	gsl_integration_workspace *w;
};

int
groundeffect_gap_prepare(const struct section *s, int signed_depth, struct groundeffect_gap *out)
{
	struct groundeffect_gap *g;
	double xf, d, xa, da, t, *dp;	/* dp: the depths d, until e is formed */
	int i, k = 0;

	if (s == NULL || out == NULL || s->n_lo < 2)
		return -1;
	g = calloc(1, sizeof *g);
	dp = calloc(GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD, sizeof *dp);
	if (g == NULL || dp == NULL)
		goto fail;
	/* trailing edge first: x = 1 - xf */
	for (i = -1; i <= s->n_lo; i++) {
		if (i == -1) {
			xf = 0.0;
			d = -section_lower_at(s, 1.0);
		} else if (i == s->n_lo) {
			xf = 1.0;
			d = -section_lower_at(s, 0.0);
		} else {
			int j = s->n_lo - 1 - i;

			xf = 1.0 - s->xl[j];
			d = -s->yl[j];
			if (!(xf > 0.0 && xf < 1.0))
				continue;
		}
		if (k > 0) {
			xa = g->xf[k - 1];
			da = dp[k - 1];
			if (xf <= xa + 1e-12)
				continue;
			if ((da < 0.0 && d > 0.0) || (da > 0.0 && d < 0.0)) {
				/* the surface crosses the chord line: |d| kinks here */
				t = da / (da - d);
				if (k >= GROUNDEFFECT_MAX_PTS - 2)
					goto fail;
				g->xf[k] = xa + t * (xf - xa);
				dp[k] = 0.0;
				if (g->xf[k] > xa + 1e-12 && g->xf[k] < xf - 1e-12)
					k++;
			}
		}
		if (k >= GROUNDEFFECT_MAX_PTS)
			goto fail;
		g->xf[k] = xf;
		dp[k] = d;
		k++;
	}
	if (k < 2 || g->xf[0] != 0.0 || g->xf[k - 1] != 1.0)
		goto fail;
	g->n = k;
	g->signed_depth = signed_depth != 0;
	for (i = 0; i < k; i++)
		g->e[i] = g->signed_depth ? dp[i] : fabs(dp[i]);
	/* padding for the four-wide sums: panels of zero width at the LE */
	for (i = k; i < k + GROUNDEFFECT_PAD; i++) {
		g->xf[i] = g->xf[k - 1];
		g->e[i] = g->e[k - 1];
	}
	for (i = 0; i < k + GROUNDEFFECT_PAD; i++)
		g->dx[i] = i + 1 < k + GROUNDEFFECT_PAD ? g->xf[i + 1] - g->xf[i] : 0.0;
	*out = *g;
	free(dp);
	free(g);
	return 0;
fail:
	free(dp);
	free(g);
	return -1;
}

/*
 * Two and four doubles at once (GCC/Clang vector extension): an SSE2 and
 * an AVX register on x86-64, whatever the target has elsewhere.  The
 * panel terms are independent, so the sums form them several panels a
 * step (groundeffect_sums.h).
 */
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2l __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4l __attribute__((vector_size(32)));

/*
 * A comparison's lanes as bits (lane l true: bit l), one instruction
 * (movmskpd) where there is SSE2 or AVX.  The sums decide per step which
 * series and whether the steep form is needed; lane by lane from the
 * vector those tests had cost a quarter of the loop.
 */
static inline int
lanes2(v2l m)
{
#ifdef __SSE2__
	return _mm_movemask_pd((__m128d)m);
#else
	return (m[0] != 0) | (m[1] != 0) << 1;
#endif
}

/* a < b ? a : b lane by lane (minpd: one instruction for the four of a select) */
static inline v2d
lesser2(v2d a, v2d b)
{
#ifdef __SSE2__
	return (v2d)_mm_min_pd((__m128d)a, (__m128d)b);
#else
	v2l lt = a < b;

	return (v2d)(((v2l)a & lt) | ((v2l)b & ~lt));
#endif
}

#if GROUNDEFFECT_HAVE_AVX
__attribute__((target("avx"))) static inline int
lanes4(v4l m)
{
	return _mm256_movemask_pd((__m256d)m);
}

__attribute__((target("avx"))) static inline v4d
lesser4(v4d a, v4d b)
{
	return (v4d)_mm256_min_pd((__m256d)a, (__m256d)b);
}
#endif

/*
 * K(r) = int_0^1 t / (1 + r t)^2 dt = [ln(1 + r) - r / (1 + r)] / r^2,
 * with r = h_b / h_a - 1 on a panel.  The closed form cancels badly for
 * small r (a nearly constant gap, the common case).  Writing
 * ln(1 + r) = 2 atanh(z), z = r / (2 + r), the cancelling terms drop out
 * exactly:  K = 1 / ((1 + r)(2 + r)) + 2 r / (2 + r)^3 sum_k z^2k / (2k + 3),
 * and for |r| < 0.5 (|z| < 0.34 when r > 0, < 0.33 when r < 0) nine terms
 * leave z^18 / 21 < 2e-10 relative to a term that is itself r-small.
 * Truncation after m terms leaves about z^2m / (2m + 3), itself multiplied
 * by r in K: with few (z^2 below 1e-4: |z| < 0.01, the common nearly
 * constant gap) five terms leave < 1e-21, under the rounding of the sum;
 * else the nine terms of the full range |r| < 0.5.  groundeffect_sums.h
 * forms the same sums several panels at once, from the same macros.
 */
#define KERNEL_SERIES5(z2) \
	(((((1.0 / 11) * (z2) + 1.0 / 9) * (z2) + 1.0 / 7) * (z2) + 1.0 / 5) * (z2) + 1.0 / 3)
#define KERNEL_SERIES9(z2) \
	((((((((((1.0 / 21) * (z2) + 1.0 / 19) * (z2) + 1.0 / 17) * (z2) + 1.0 / 15) * (z2) + \
	1.0 / 13) * (z2) + 1.0 / 11) * (z2) + 1.0 / 9) * (z2) + 1.0 / 7) * (z2) + 1.0 / 5) * \
	(z2) + 1.0 / 3)

static int
check_args(const struct groundeffect_gap *g, double h_over_c, double alpha_rad)
{
	if (g == NULL || g->n < 2 || isnan(h_over_c) || h_over_c == -INFINITY ||
	    !isfinite(alpha_rad) || fabs(alpha_rad) >= M_PI / 3.0)
		return -1;
	return 0;
}

/* Least gap, and the clearance to use so that it is at least the floor. */
static double
raise_to_floor(const struct groundeffect_gap *g, double hbar, double sn, double ic,
    double *hmin_out, int *clamped)
{
	double hmin = INFINITY, h;
	int i;

	for (i = 0; i < g->n; i++) {
		h = hbar + g->xf[i] * sn - g->e[i] * ic;
		if (h < hmin)
			hmin = h;
	}
	*clamped = 0;
	if (hmin < GROUNDEFFECT_GAP_FLOOR) {
		hbar += GROUNDEFFECT_GAP_FLOOR - hmin;
		hmin = GROUNDEFFECT_GAP_FLOOR;
		*clamped = 1;
	}
	*hmin_out = hmin;
	return hbar;
}

/*
 * The moment kernel K of one steep panel (|r| >= 0.5, where the closed
 * form above does not cancel), scalar; the sums take every other panel by
 * the series.
 */
static double
panel_k_steep(double ha, double hb, double iha_raw, double ihb_raw)
{
	double r = hb * iha_raw - 1.0;

	return (log1p(r) - r * (ha * ihb_raw)) / (r * r);
}

/*
 * The moment terms of panels j .. j + w - 1 whose |r| >= 0.5 (rare: a
 * steep gap close to the water), by the log form, into t; the others are
 * left.  Apart from the sums' loop, and from the arrays, so that the
 * loop's vectors stay in registers.
 */
static void __attribute__((noinline))
panels_steep(const struct groundeffect_gap *g, const double *h, const double *ih,
    const double *rat, int j, int w, double *t)
{
	int l;

	for (l = 0; l < w; l++) {
		const int a = j + l, b = a + 1;
		const double dx = g->xf[b] - g->xf[a];

		if (!(fabs(h[b] * ih[a] - 1.0) < 0.5))
			t[l] = dx * ((g->xf[a] - 0.75) * rat[a] * rat[b] + dx *
			    panel_k_steep(h[a], h[b], ih[a], ih[b]) * rat[a] * rat[a]);
	}
}

/* The panel sums, for the build's target and (x86) for AVX. */
#define GAPS_NAME channel_gaps_base
#define SUMS_NAME channel_sums_base
#define STEEP_NAME channel_steep_base
#define SUMS_ATTR
#define SUMS_W 2
#define SUMS_VEC v2d
#define SUMS_VECL v2l
#define SUMS_LANES lanes2
#define SUMS_MIN lesser2
#include "model/groundeffect_sums.h"
#if GROUNDEFFECT_HAVE_AVX
#define GAPS_NAME channel_gaps_avx
#define SUMS_NAME channel_sums_avx
#define STEEP_NAME channel_steep_avx
#define SUMS_ATTR __attribute__((target("avx")))
#define SUMS_W 4
#define SUMS_VEC v4d
#define SUMS_VECL v4l
#define SUMS_LANES lanes4
#define SUMS_MIN lesser4
#include "model/groundeffect_sums.h"
#endif

/* trig: sin and cos of alpha_rad from the caller, or NULL to form them */
static int
channel_eval(const struct groundeffect_gap *g, double h_over_c, double alpha_rad,
    int kernel, const double *trig, struct groundeffect_channel *out)
{
	/* the gaps, their reciprocals and h(0)/h, padded as g is */
	double h[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD], ih[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD];
	double rat[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD], sums[3];
	double sn, cs, ic, hmin, s_lift, s_mom, s_dl;
	double shift = 0.0;
	int n, np4, clamped = 0, deriv;
	/* the baseline copies, or the AVX ones where the processor has AVX */
	double (*gaps)(const struct groundeffect_gap *, double, double, double, int, double *) =
	    channel_gaps_base;
	void (*panel_sums)(const struct groundeffect_gap *, double, double *, double *, double *,
	    int, int, double *) = channel_sums_base;

	if (check_args(g, h_over_c, alpha_rad) != 0 || out == NULL)
		return AERO_EINVAL;
	if (h_over_c == INFINITY) {
		out->cl = out->cm_qc = out->dcl_dh = 0.0;
		out->converging = 0;
		out->h_over_c = out->hmin_over_c = INFINITY;
		out->clamped = 0;
		out->quad_rounded = 0;
		return AERO_OK;
	}
	n = g->n;
	if (n < 2 || n > GROUNDEFFECT_MAX_PTS || g->xf[n + GROUNDEFFECT_PAD - 1] != g->xf[n - 1] ||
	    g->e[n + GROUNDEFFECT_PAD - 1] != g->e[n - 1])
		return AERO_EINVAL;	/* not from groundeffect_gap_prepare */
	/* points worked on: a multiple of 4 past the last panel's end */
	np4 = ((n - 2) / 4) * 4 + 8;
	if (trig != NULL) {
		sn = trig[0];
		cs = trig[1];
	} else {
		sn = sin(alpha_rad);
		cs = cos(alpha_rad);
	}
	ic = 1.0 / cs;
#if GROUNDEFFECT_HAVE_AVX
	if (kernel != 0 && __builtin_cpu_supports("avx")) {
		gaps = channel_gaps_avx;
		panel_sums = channel_sums_avx;
	}
#endif
	hmin = gaps(g, h_over_c, sn, ic, np4, h);
	out->converging = hmin < h[0];
	if (hmin < GROUNDEFFECT_GAP_FLOOR) {
		/* raised to the floor by the sums' first loop */
		shift = GROUNDEFFECT_GAP_FLOOR - hmin;
		hmin = GROUNDEFFECT_GAP_FLOOR;
		clamped = 1;
	}
	/*
	 * Work with the ratios h(0)/h, which stay near 1 at any height (the
	 * squares of very large h would overflow).  One reciprocal per point
	 * and one division per panel replace the four divisions a panel the
	 * ratios would otherwise cost: these sums are most of the time of a
	 * vehicle equilibrium.  Panel i: lift term dx h0^2 / (h_a h_b); moment
	 * term dx ((x_a - 3/4) h0^2 / (h_a h_b) + dx K(r) h0^2 / h_a^2) with
	 * r = h_b/h_a - 1.  The height derivative only where it is wanted: a
	 * gap that narrows forward is the only one whose lift can fall as the
	 * wing nears the water.
	 */
	deriv = out->converging && !clamped && h_over_c < GROUNDEFFECT_SUCTION_HBAR;
	panel_sums(g, shift, h, ih, rat, np4, deriv, sums);
	s_lift = sums[0];
	s_mom = sums[1];
	s_dl = sums[2];
	out->cl = cs * (1.0 - s_lift);
	out->dcl_dh = -cs * s_dl;
	out->cm_qc = -0.25 - s_mom;
	out->h_over_c = h_over_c + shift;
	out->hmin_over_c = hmin;
	out->clamped = clamped;
	out->quad_rounded = 0;
	return clamped ? AERO_OUT_OF_RANGE : AERO_OK;
}

int
groundeffect_channel_eval(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, struct groundeffect_channel *out)
{
	return channel_eval(g, h_over_c, alpha_rad, 1, NULL, out);
}

int
groundeffect_channel_eval_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha, struct groundeffect_channel *out)
{
	const double trig[2] = { sin_alpha, cos_alpha };

	if (!(fabs(sin_alpha) <= 1.0) || !(fabs(cos_alpha) <= 1.0))
		return AERO_EINVAL;
	return channel_eval(g, h_over_c, alpha_rad, 1, trig, out);
}

/*
 * The gaps channel_eval reads, from the same expressions (into h, their
 * least in *hmin), for the checks below that must agree with it: -1 where
 * channel_eval refuses the arguments (or, with cos_pos, cos_alpha <= 0),
 * 0 in free air (no gaps formed), 1 with h and *hmin set.
 */
static int
gaps_as_channel_eval(const struct groundeffect_gap *g, double h_over_c, double alpha_rad,
    double sin_alpha, double cos_alpha, int cos_pos, double *h, double *hmin)
{
	double (*gaps)(const struct groundeffect_gap *, double, double, double, int, double *) =
	    channel_gaps_base;
	int n;

	/* channel_eval's refusals and its free-air case, in its order */
	if (!(fabs(sin_alpha) <= 1.0) || !(fabs(cos_alpha) <= 1.0) ||
	    check_args(g, h_over_c, alpha_rad) != 0)
		return -1;
	if (h_over_c == INFINITY)
		return 0;
	n = g->n;
	if (n < 2 || n > GROUNDEFFECT_MAX_PTS || g->xf[n + GROUNDEFFECT_PAD - 1] != g->xf[n - 1] ||
	    g->e[n + GROUNDEFFECT_PAD - 1] != g->e[n - 1] || (cos_pos && !(cos_alpha > 0.0)))
		return -1;
#if GROUNDEFFECT_HAVE_AVX
	if (__builtin_cpu_supports("avx"))
		gaps = channel_gaps_avx;
#endif
	*hmin = gaps(g, h_over_c, sin_alpha, 1.0 / cos_alpha, ((n - 2) / 4) * 4 + 8, h);
	return 1;
}

int
groundeffect_gap_suction_possible_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha)
{
	double h[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD], hmin;
	int rc = gaps_as_channel_eval(g, h_over_c, alpha_rad, sin_alpha, cos_alpha, 0, h, &hmin);

	if (rc <= 0)
		return rc;
	if (!(hmin < h[0]))
		return 0;	/* not converging: dcl_dh is not formed */
	/* the clearance channel_eval reports (raised by what lifts the gap to the floor) */
	if (hmin < GROUNDEFFECT_GAP_FLOOR)
		h_over_c += GROUNDEFFECT_GAP_FLOOR - hmin;
	return h_over_c < GROUNDEFFECT_SUCTION_HBAR;
}

/*
 * The sums' height derivative is, panel by panel (channel_eval's deriv),
 *   -s_dl = sum dx (h0/h_a) (h0/h_b) (1/h_a + 1/h_b - 2/h0),
 * and dcl_dh = cos(alpha) (-s_dl).  Every gap the panels read is at least
 * hmin (the gaps' least, over the padded points too), so each term is at
 * most dx (h0/hmin)^2 2 (1/hmin - 1/h0), and the widths add up to the
 * chord's span X = xf[n-1] - xf[0]: dcl_dh <= 2 X h0 (h0 - hmin) / hmin^3
 * (0 < cos(alpha) <= 1).  The sum's rounding (a few hundred additions and
 * products, relative errors below 1e-13 of the terms' magnitudes, whose
 * sum is at most X (h0/hmin)^2 (2/hmin + 2/h0)) is covered by adding 1e-12
 * of that magnitude.
 */
int
groundeffect_gap_suction_slope_bound_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha, double *dcl_dh_max)
{
	double h[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD], hmin, h0, x, mag;
	int rc;

	*dcl_dh_max = 0.0;
	rc = gaps_as_channel_eval(g, h_over_c, alpha_rad, sin_alpha, cos_alpha, 1, h, &hmin);
	if (rc <= 0)
		return rc;
	h0 = h[0];
	if (!(hmin < h0))
		return 0;	/* not converging: dcl_dh is not formed */
	if (hmin < GROUNDEFFECT_GAP_FLOOR) {
		/* clamped: dcl_dh 0, but in suction where the clearance it reports is low */
		if (h_over_c + (GROUNDEFFECT_GAP_FLOOR - hmin) < GROUNDEFFECT_SUCTION_HBAR) {
			*dcl_dh_max = INFINITY;
			return 1;
		}
		return 0;
	}
	if (!(h_over_c < GROUNDEFFECT_SUCTION_HBAR))
		return 0;	/* dcl_dh is not formed */
	x = g->xf[g->n - 1] - g->xf[0];
	mag = x * (h0 / hmin) * (h0 / hmin) * (2.0 / hmin + 2.0 / h0);
	*dcl_dh_max = 2.0 * x * h0 * (h0 - hmin) / (hmin * hmin * hmin) + 1e-12 * mag;
	if (!isfinite(*dcl_dh_max))
		*dcl_dh_max = INFINITY;
	return 1;
}

int
groundeffect_channel_eval_base(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, struct groundeffect_channel *out)
{
	return channel_eval(g, h_over_c, alpha_rad, 0, NULL, out);
}

struct quad_par {
	const struct groundeffect_gap *g;
	double hbar, sn, ic, h0;
	int moment;
};

static double
integrand(double x, void *p)
{
	const struct quad_par *q = p;
	const struct groundeffect_gap *g = q->g;
	int lo = 0, hi = g->n - 1, mid;
	double d, h, cp;

	while (hi - lo > 1) {
		mid = (lo + hi) / 2;
		if (g->xf[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	d = g->e[lo] + (g->e[hi] - g->e[lo]) * (x - g->xf[lo]) / (g->xf[hi] - g->xf[lo]);
	h = q->hbar + x * q->sn - d * q->ic;
	h = q->h0 / h;
	cp = 1.0 - h * h;
	return q->moment ? cp * (x - 0.75) : cp;
}

struct groundeffect_workspace *
groundeffect_workspace_new(void)
{
	struct groundeffect_workspace *w = calloc(1, sizeof *w);

	if (w == NULL)
		return NULL;
	if ((w->w = gsl_integration_workspace_alloc(QUAD_LIMIT)) == NULL) {
		free(w);
		return NULL;
	}
	return w;
}

void
groundeffect_workspace_free(struct groundeffect_workspace *w)
{
	if (w == NULL)
		return;
	gsl_integration_workspace_free(w->w);
	free(w);
}

/*
 * GSL_EROUND: qagp stopped because rounding, not the integrand, limits the
 * error it can reach (seen on Glenn Martin 3 above 15 deg below h/c 0.005,
 * error estimate 1.3e-10 against the 1e-11 asked).  Its estimate is then
 * still the best it has: kept, and *rounded set, while the error estimate
 * is within GROUNDEFFECT_QUAD_ROUNDOFF_TOL; anything else is a failure.
 */
static int
quad_status(int st, double err, int *rounded)
{
	if (st == GSL_SUCCESS)
		return 0;
	if (st == GSL_EROUND && err <= GROUNDEFFECT_QUAD_ROUNDOFF_TOL) {
		*rounded = 1;
		return 0;
	}
	return -1;
}

int
groundeffect_channel_quad(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double epsabs, double epsrel, struct groundeffect_workspace *w,
    struct groundeffect_channel *out)
{
	struct quad_par q;
	gsl_function f;
	double pts[GROUNDEFFECT_MAX_PTS], lift, mom, err, hmin;
	int clamped, st, rounded = 0;

	if (check_args(g, h_over_c, alpha_rad) != 0 || out == NULL || w == NULL ||
	    !(epsabs >= 0.0) || !(epsrel >= 0.0) || (epsabs == 0.0 && epsrel == 0.0))
		return AERO_EINVAL;
	if (h_over_c == INFINITY)
		return groundeffect_channel_eval(g, h_over_c, alpha_rad, out);
	q.g = g;
	q.sn = sin(alpha_rad);
	q.ic = 1.0 / cos(alpha_rad);
	q.hbar = raise_to_floor(g, h_over_c, q.sn, q.ic, &hmin, &clamped);
	q.h0 = q.hbar - g->e[0] * q.ic;
	memcpy(pts, g->xf, (size_t)g->n * sizeof pts[0]);
	f.function = integrand;
	f.params = &q;
	q.moment = 0;
	st = gsl_integration_qagp(&f, pts, (size_t)g->n, epsabs, epsrel, QUAD_LIMIT, w->w,
	    &lift, &err);
	if (quad_status(st, err, &rounded) != 0)
		return AERO_EINVAL;
	q.moment = 1;
	st = gsl_integration_qagp(&f, pts, (size_t)g->n, epsabs, epsrel, QUAD_LIMIT, w->w,
	    &mom, &err);
	if (quad_status(st, err, &rounded) != 0)
		return AERO_EINVAL;
	{
		struct groundeffect_channel ex;

		if (groundeffect_channel_eval(g, h_over_c, alpha_rad, &ex) == AERO_EINVAL)
			return AERO_EINVAL;
		out->dcl_dh = ex.dcl_dh;
		out->converging = ex.converging;
	}
	out->cl = cos(alpha_rad) * lift;
	out->cm_qc = mom;
	out->h_over_c = q.hbar;
	out->hmin_over_c = hmin;
	out->clamped = clamped;
	out->quad_rounded = rounded;
	return clamped ? AERO_OUT_OF_RANGE : AERO_OK;
}
