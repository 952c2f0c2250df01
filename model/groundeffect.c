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

struct groundeffect_workspace {
	gsl_integration_workspace *w;
};

int
groundeffect_gap_prepare(const struct section *s, int signed_depth, struct groundeffect_gap *out)
{
	struct groundeffect_gap *g;
	double xf, d, xa, da, t;
	int i, k = 0;

	if (s == NULL || out == NULL || s->n_lo < 2)
		return -1;
	if ((g = calloc(1, sizeof *g)) == NULL)
		return -1;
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
			da = g->d[k - 1];
			if (xf <= xa + 1e-12)
				continue;
			if ((da < 0.0 && d > 0.0) || (da > 0.0 && d < 0.0)) {
				/* the surface crosses the chord line: |d| kinks here */
				t = da / (da - d);
				if (k >= GROUNDEFFECT_MAX_PTS - 2)
					goto fail;
				g->xf[k] = xa + t * (xf - xa);
				g->d[k] = 0.0;
				if (g->xf[k] > xa + 1e-12 && g->xf[k] < xf - 1e-12)
					k++;
			}
		}
		if (k >= GROUNDEFFECT_MAX_PTS)
			goto fail;
		g->xf[k] = xf;
		g->d[k] = d;
		k++;
	}
	if (k < 2 || g->xf[0] != 0.0 || g->xf[k - 1] != 1.0)
		goto fail;
	g->n = k;
	g->signed_depth = signed_depth != 0;
	for (i = 0; i < k; i++)
		g->e[i] = g->signed_depth ? g->d[i] : fabs(g->d[i]);
	*out = *g;
	free(g);
	return 0;
fail:
	free(g);
	return -1;
}

/*
 * Two doubles at once (GCC/Clang vector extension; plain SSE2 on x86-64,
 * whatever the target has elsewhere).  The panel terms are independent,
 * so they are formed two panels a step and added one by one in panel
 * order, which keeps the sums exactly the sequential ones.
 */
typedef double v2d __attribute__((vector_size(16)));

static inline v2d
v2_load(const double *p)
{
	v2d v;

	memcpy(&v, p, sizeof v);
	return v;
}

static inline void
v2_store(double *p, v2d v)
{
	memcpy(p, &v, sizeof v);
}

static inline v2d
v2_set1(double x)
{
	v2d v = { x, x };

	return v;
}

/*
 * K(r) = int_0^1 t / (1 + r t)^2 dt = [ln(1 + r) - r / (1 + r)] / r^2,
 * with r = h_b / h_a - 1 on a panel.  The closed form cancels badly for
 * small r (a nearly constant gap, the common case).  Writing
 * ln(1 + r) = 2 atanh(z), z = r / (2 + r), the cancelling terms drop out
 * exactly:  K = 1 / ((1 + r)(2 + r)) + 2 r / (2 + r)^3 sum_k z^2k / (2k + 3),
 * and for |r| < 0.5 (|z| < 0.34 when r > 0, < 0.33 when r < 0) nine terms
 * leave z^18 / 21 < 2e-10 relative to a term that is itself r-small.
 * kernel_series2 gives the sum (two panels at once, kernel_series one);
 * groundeffect_channel_eval forms K from it inline (it has 1 / (1 + r)
 * and 1 / (2 + r) from the gap values).
 *
 * sum_k z^2k / (2k + 3) for two z^2 at once.  Truncation after m terms
 * leaves about z^2m / (2m + 3), itself multiplied by r in K: with few
 * (both z^2 below 1e-4: |z| < 0.01, the common nearly constant gap) five
 * terms leave < 1e-21, under the rounding of the sum; else the nine terms
 * of the full range |r| < 0.5.
 */
static inline v2d
kernel_series2(v2d z2, int few)
{
	v2d p;

	if (few) {
		p = v2_set1(1.0 / 11);
		p = p * z2 + 1.0 / 9;
		p = p * z2 + 1.0 / 7;
		p = p * z2 + 1.0 / 5;
		return p * z2 + 1.0 / 3;
	}
	p = v2_set1(1.0 / 21);
	p = p * z2 + 1.0 / 19;
	p = p * z2 + 1.0 / 17;
	p = p * z2 + 1.0 / 15;
	p = p * z2 + 1.0 / 13;
	p = p * z2 + 1.0 / 11;
	p = p * z2 + 1.0 / 9;
	p = p * z2 + 1.0 / 7;
	p = p * z2 + 1.0 / 5;
	return p * z2 + 1.0 / 3;
}

/* The same sum for one z^2 (the same operations, so the same bits). */
static double
kernel_series(double z2)
{
	return kernel_series2(v2_set1(z2), z2 < 1e-4)[0];
}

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

/* The moment kernel K of one panel (see kernel_series), scalar. */
static double
panel_k(double ha, double hb, double iha_raw, double ihb_raw)
{
	double r = hb * iha_raw - 1.0, q, z;

	if (fabs(r) < 0.5) {
		q = ha / (ha + hb);
		z = r * q;
		return ha * ihb_raw * q + 2.0 * r * q * q * q * kernel_series(z * z);
	}
	return (log1p(r) - r * (ha * ihb_raw)) / (r * r);
}

int
groundeffect_channel_eval(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, struct groundeffect_channel *out)
{
	/* one spare slot each: the vector loops may read one past n */
	double h[GROUNDEFFECT_MAX_PTS + 2], ih[GROUNDEFFECT_MAX_PTS + 2];
	double rat[GROUNDEFFECT_MAX_PTS + 2];
	double sn, cs, ic, hmin = INFINITY, h0, s_lift = 0.0, s_mom = 0.0, s_dl = 0.0, ih2;
	double shift = 0.0;
	int i, n, m, clamped = 0;

	if (check_args(g, h_over_c, alpha_rad) != 0 || out == NULL)
		return AERO_EINVAL;
	if (h_over_c == INFINITY) {
		out->cl = out->cm_qc = out->dcl_dh = 0.0;
		out->converging = 0;
		out->h_over_c = out->hmin_over_c = INFINITY;
		out->clamped = 0;
		return AERO_OK;
	}
	n = g->n;
	if (n < 2 || n > GROUNDEFFECT_MAX_PTS)
		return AERO_EINVAL;
	sn = sin(alpha_rad);
	cs = cos(alpha_rad);
	ic = 1.0 / cs;
	for (i = 0; i + 1 < n; i += 2)
		v2_store(h + i, v2_set1(h_over_c) + v2_load(g->xf + i) * sn - v2_load(g->e + i) * ic);
	for (; i < n; i++)
		h[i] = h_over_c + g->xf[i] * sn - g->e[i] * ic;
	for (i = 0; i < n; i++)
		if (h[i] < hmin)
			hmin = h[i];
	out->converging = hmin < h[0];
	if (hmin < GROUNDEFFECT_GAP_FLOOR) {
		shift = GROUNDEFFECT_GAP_FLOOR - hmin;
		for (i = 0; i < n; i++)
			h[i] += shift;
		hmin = GROUNDEFFECT_GAP_FLOOR;
		clamped = 1;
	}
	h[n] = h[n - 1];	/* padding for the pair loops, never summed */
	/*
	 * Work with the ratios h(0)/h, which stay near 1 at any height (the
	 * squares of very large h would overflow).  One reciprocal per point
	 * (ih) and one division per panel (q) replace the four divisions a
	 * panel the ratios would otherwise cost: this loop is most of the
	 * time of a vehicle equilibrium.
	 */
	h0 = h[0];
	for (i = 0; i + 1 < n + 1; i += 2) {
		v2d r = v2_set1(1.0) / v2_load(h + i);

		v2_store(ih + i, r);
		v2_store(rat + i, v2_set1(h0) * r);
	}
	rat[0] = 1.0;		/* h(0)/h(0), exactly */
	ih2 = 2.0 * ih[0];
	/*
	 * Panel i: lift term dx h0^2 / (h_a h_b); moment term
	 * dx ((x_a - 3/4) h0^2 / (h_a h_b) + dx K(r) h0^2 / h_a^2) with
	 * r = h_b/h_a - 1, 1/(1+r) = h_a/h_b, 1/(2+r) = h_a/(h_a+h_b).
	 * A panel with |r| >= 0.5 (rare: a steep gap close to the water)
	 * takes the closed form with log1p below.
	 */
	m = n - 1;
	for (i = 0; i + 1 < m; i += 2) {
		v2d ha = v2_load(h + i), hb = v2_load(h + i + 1);
		v2d iha = v2_load(rat + i), ihb = v2_load(rat + i + 1);
		v2d iha_raw = v2_load(ih + i), ihb_raw = v2_load(ih + i + 1);
		v2d xa = v2_load(g->xf + i), dx = v2_load(g->xf + i + 1) - xa;
		v2d r = hb * iha_raw - 1.0, q = ha / (ha + hb), z = r * q, z2 = z * z, p, kk, tl, tm;
		int far = 0, few;

		few = z2[0] < 1e-4 && z2[1] < 1e-4;
		p = kernel_series2(z2, few);
		if (!few)
			far = !(fabs(r[0]) < 0.5 && fabs(r[1]) < 0.5);
		kk = ha * ihb_raw * q + 2.0 * r * q * q * q * p;
		tl = dx * iha * ihb;
		tm = dx * ((xa - 0.75) * iha * ihb + dx * kk * iha * iha);
		if (far) {
			int j;

			for (j = 0; j < 2; j++)
				if (!(fabs(r[j]) < 0.5))
					tm[j] = dx[j] * ((xa[j] - 0.75) * iha[j] * ihb[j] + dx[j] *
					    panel_k(ha[j], hb[j], iha_raw[j], ihb_raw[j]) * iha[j] * iha[j]);
		}
		s_lift += tl[0];
		s_lift += tl[1];
		s_mom += tm[0];
		s_mom += tm[1];
	}
	for (; i < m; i++) {
		double dx = g->xf[i + 1] - g->xf[i];

		s_lift += dx * rat[i] * rat[i + 1];
		s_mom += dx * ((g->xf[i] - 0.75) * rat[i] * rat[i + 1] +
		    dx * panel_k(h[i], h[i + 1], ih[i], ih[i + 1]) * rat[i] * rat[i]);
	}
	/*
	 * The height derivative, where it is wanted: only a gap that narrows
	 * forward can make the lift fall as the wing nears the water.
	 */
	if (out->converging && !clamped && h_over_c < GROUNDEFFECT_SUCTION_HBAR) {
		for (i = 0; i + 1 < m; i += 2) {
			v2d dx = v2_load(g->xf + i + 1) - v2_load(g->xf + i);
			v2d t = dx * v2_load(rat + i) * v2_load(rat + i + 1) *
			    (v2_set1(ih2) - v2_load(ih + i) - v2_load(ih + i + 1));

			s_dl += t[0];
			s_dl += t[1];
		}
		for (; i < m; i++)
			s_dl += (g->xf[i + 1] - g->xf[i]) * rat[i] * rat[i + 1] * (ih2 - ih[i] - ih[i + 1]);
	}
	out->cl = cs * (1.0 - s_lift);
	out->dcl_dh = -cs * s_dl;
	out->cm_qc = -0.25 - s_mom;
	out->h_over_c = h_over_c + shift;
	out->hmin_over_c = hmin;
	out->clamped = clamped;
	return clamped ? AERO_OUT_OF_RANGE : AERO_OK;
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

int
groundeffect_channel_quad(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double epsabs, double epsrel, struct groundeffect_workspace *w,
    struct groundeffect_channel *out)
{
	struct quad_par q;
	gsl_function f;
	double pts[GROUNDEFFECT_MAX_PTS], lift, mom, err, hmin;
	int clamped;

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
	if (gsl_integration_qagp(&f, pts, (size_t)g->n, epsabs, epsrel, QUAD_LIMIT, w->w,
	    &lift, &err) != GSL_SUCCESS)
		return AERO_EINVAL;
	q.moment = 1;
	if (gsl_integration_qagp(&f, pts, (size_t)g->n, epsabs, epsrel, QUAD_LIMIT, w->w,
	    &mom, &err) != GSL_SUCCESS)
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
	return clamped ? AERO_OUT_OF_RANGE : AERO_OK;
}
