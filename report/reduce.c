/*
 * reduce.c - steady window, channel statistics, non-dimensional results,
 * repeat groups and error statistics of towing-tank runs (see reduce.h).
 *
 * Why the window detector works on moving averages: carriage speed from a
 * tachometer and drag from a load cell carry noise several times larger
 * than the tolerance that decides "steady", so a raw-sample test would
 * chop the window at random.  The average is only used to find t1/t2;
 * every statistic is computed on the raw samples inside the window.
 *
 * Why the autocorrelation route to N_eff rather than block means: the
 * block-mean estimate needs blocks several correlation times long and
 * then has few blocks; Sokal's windowed sum gives tau_int with a known
 * statistical error (var tau ~ 2 (2M + 1) tau^2 / N) from one pass.
 */
#include "report/reduce.h"

#include "model/hydro.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>

#define STD_G_MPS2 9.80665

void
reduce_window_opts_default(struct reduce_window_opts *o)
{
	o->speed_tol_frac = 0.02;
	o->speed_tol_mps = 0.02;
	o->smooth_s = 0.25;
	o->drag_settle_frac = 0.01;
	o->min_window_s = 1.0;
	o->min_speed_mps = 0.05;
}

void
reduce_stats_opts_default(struct reduce_stats_opts *o)
{
	o->acf_c = 5.0;
	o->n_blocks = 10;
	o->k = 2.0;
}

static void
set_why(char *why, size_t len, const char *msg)
{
	if (why != NULL && len > 0)
		snprintf(why, len, "%s", msg);
}

/* Centred moving average of width w (odd, >= 1), shrinking at the ends. */
static void
moving_average(const double *x, size_t n, size_t w, double *out)
{
	size_t h = w / 2, i, lo = 0, hi = 0;
	double sum = 0.0;

	/* Sliding sum over [lo, hi) = [i - h, i + h + 1) clipped to [0, n). */
	for (i = 0; i < n; i++) {
		size_t want_lo = i > h ? i - h : 0;
		size_t want_hi = i + h + 1 < n ? i + h + 1 : n;
		while (hi < want_hi)
			sum += x[hi++];
		while (lo < want_lo)
			sum -= x[lo++];
		out[i] = sum / (double)(hi - lo);
	}
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

int
reduce_window_detect(const double *speed_mps, const double *drag_n, size_t n, double dt_s,
    const struct reduce_window_opts *o, struct reduce_window *out, char *why, size_t why_len)
{
	double *vs = NULL, *ds = NULL, *tmp = NULL;
	double vmax, plateau, tol, ref, band, sd, sum, sum2;
	size_t w, i, m, best_a = 0, best_len = 0, a, b, j, half, min_n;
	int it, rc = -1;

	if (speed_mps == NULL || n < 3 || !(dt_s > 0) || o == NULL || out == NULL) {
		set_why(why, why_len, "no samples");
		return -1;
	}
	w = (size_t)(o->smooth_s / dt_s);
	if (w < 1)
		w = 1;
	if (w % 2 == 0)
		w++;
	min_n = (size_t)ceil(o->min_window_s / dt_s);
	if (min_n < 3)
		min_n = 3;
	if ((vs = malloc(n * sizeof *vs)) == NULL || (tmp = malloc(n * sizeof *tmp)) == NULL ||
	    (drag_n != NULL && (ds = malloc(n * sizeof *ds)) == NULL)) {
		set_why(why, why_len, "out of memory");
		goto out;
	}
	for (i = 0; i < n; i++)
		if (!isfinite(speed_mps[i]) || (drag_n != NULL && !isfinite(drag_n[i]))) {
			set_why(why, why_len, "non-finite sample in speed or drag");
			goto out;
		}
	moving_average(speed_mps, n, w, vs);
	vmax = vs[0];
	for (i = 1; i < n; i++)
		if (vs[i] > vmax)
			vmax = vs[i];
	if (!(vmax > o->min_speed_mps)) {
		set_why(why, why_len, "the carriage did not move (speed never above the minimum)");
		goto out;
	}
	/*
	 * The plateau level: start from the top of the smoothed speed and take
	 * the median of the samples within tolerance of it, three times (each
	 * pass re-centred on the last median), so one overshoot at the end of
	 * the acceleration does not set the level.
	 */
	plateau = vmax;
	for (it = 0; it < 3; it++) {
		tol = fmax(o->speed_tol_frac * fabs(plateau), o->speed_tol_mps);
		m = 0;
		for (i = 0; i < n; i++)
			if (fabs(vs[i] - plateau) <= tol)
				tmp[m++] = vs[i];
		if (m == 0)
			break;
		qsort(tmp, m, sizeof *tmp, cmp_double);
		plateau = m % 2 ? tmp[m / 2] : 0.5 * (tmp[m / 2 - 1] + tmp[m / 2]);
	}
	tol = fmax(o->speed_tol_frac * fabs(plateau), o->speed_tol_mps);
	/* Longest contiguous stretch of smoothed speed within tolerance. */
	for (i = 0; i < n;) {
		if (fabs(vs[i] - plateau) > tol) {
			i++;
			continue;
		}
		for (j = i; j < n && fabs(vs[j] - plateau) <= tol; j++)
			;
		if (j - i > best_len) {
			best_len = j - i;
			best_a = i;
		}
		i = j;
	}
	if (best_len < min_n) {
		set_why(why, why_len, "speed plateau shorter than the minimum window");
		goto out;
	}
	a = best_a;
	b = best_a + best_len;
	out->speed_i1 = a;
	out->speed_i2 = b;
	if (drag_n != NULL) {
		/*
		 * Reference: the second half of the speed plateau, where the
		 * model has had longest to settle.  The band is the larger of the
		 * relative tolerance and 4 sd of the smoothed drag there (so
		 * noise alone never shortens the window).
		 */
		moving_average(drag_n, n, w, ds);
		half = a + (b - a) / 2;
		sum = sum2 = 0.0;
		for (i = half; i < b; i++)
			sum += ds[i];
		ref = sum / (double)(b - half);
		for (i = half; i < b; i++)
			sum2 += (ds[i] - ref) * (ds[i] - ref);
		sd = b - half > 1 ? sqrt(sum2 / (double)(b - half - 1)) : 0.0;
		band = fmax(o->drag_settle_frac * fabs(ref), 4.0 * sd);
		/* Move t1 past the last unsettled sample of the first half, and t2
		 * before the first unsettled sample of the second. */
		for (i = a; i < half; i++)
			if (fabs(ds[i] - ref) > band)
				a = i + 1;
		for (i = b; i > half; i--)
			if (fabs(ds[i - 1] - ref) > band)
				b = i - 1;
		if (b < a)
			b = a;
	}
	/* The smoothing spreads the transients by half a width: keep clear. */
	if (b - a > 2 * (w / 2) + min_n) {
		a += w / 2;
		b -= w / 2;
	}
	if (b - a < min_n) {
		set_why(why, why_len, "drag never settled for the minimum window");
		goto out;
	}
	out->i1 = a;
	out->i2 = b;
	out->plateau_mps = plateau;
	rc = 0;
out:
	free(vs);
	free(ds);
	free(tmp);
	return rc;
}

/*
 * Lags computed directly before switching to the FFT.  White or lightly
 * correlated noise meets Sokal's window within a few lags, where the
 * direct sum (n per lag) is cheapest and exact; a drift or a slow
 * oscillation never meets it and would cost n^2/4 products summed to n/2
 * lags (about 1e9 for one minute at 1 kHz), so from here on the whole
 * autocovariance comes from one FFT, O(n log n).
 */
#define ACF_DIRECT_LAGS 64

/*
 * Autocovariance sums c[k] = sum_i d[i] d[i + k] for k = 0..maxlag of the
 * centred data d[0..n), by Wiener-Khinchin on data zero-padded to a power
 * of two >= 2n (so the circular correlation equals the linear one).
 * Returns a malloc'd array of maxlag + 1 (caller frees), NULL when memory
 * runs out.
 */
static double *
acf_sums_fft(const double *d, size_t n, size_t maxlag)
{
	double *buf = NULL, *c = NULL, re, im;
	size_t m = 1, i;

	while (m < 2 * n)
		m <<= 1;
	buf = calloc(m, sizeof *buf);
	c = malloc((maxlag + 1) * sizeof *c);
	if (buf == NULL || c == NULL)
		goto fail;
	memcpy(buf, d, n * sizeof *d);
	if (gsl_fft_real_radix2_transform(buf, 1, m) != GSL_SUCCESS)
		goto fail;
	/* halfcomplex: buf[i] = Re X_i (i = 0..m/2), buf[m - i] = Im X_i */
	buf[0] *= buf[0];
	buf[m / 2] *= buf[m / 2];
	for (i = 1; i < m / 2; i++) {
		re = buf[i];
		im = buf[m - i];
		buf[i] = re * re + im * im;
		buf[m - i] = 0.0;
	}
	if (gsl_fft_halfcomplex_radix2_inverse(buf, 1, m) != GSL_SUCCESS)
		goto fail;
	memcpy(c, buf, (maxlag + 1) * sizeof *c);
	free(buf);
	return c;
fail:
	free(buf);
	free(c);
	return NULL;
}

int
reduce_tau_int(const double *x, size_t n, double acf_c, double *tau_out, int *window_out)
{
	double mean = 0.0, c0 = 0.0, tau = 1.0, ck;
	double *d = NULL, *cf = NULL;
	size_t i, k, maxlag;
	int fft_tried = 0;

	if (x == NULL || n < 2 || !(acf_c > 0) || tau_out == NULL)
		return -1;
	for (i = 0; i < n; i++)
		mean += x[i];
	mean /= (double)n;
	for (i = 0; i < n; i++)
		c0 += (x[i] - mean) * (x[i] - mean);
	if (!(c0 > 0)) {
		*tau_out = 1.0;
		if (window_out)
			*window_out = 0;
		return 0;
	}
	/* centred once; a failed allocation only costs speed (x - mean inline) */
	d = malloc(n * sizeof *d);
	if (d != NULL)
		for (i = 0; i < n; i++)
			d[i] = x[i] - mean;
	/*
	 * rho(k) with the biased (1/n) estimator, which keeps the sum well
	 * behaved at large lags; the window stops at M >= c tau(M), or at n/2
	 * for data correlated over the whole window (a drift, not noise).
	 * The lags are summed one at a time until the window closes: the
	 * first ACF_DIRECT_LAGS directly, the rest from one FFT.
	 */
	maxlag = n / 2;
	for (k = 1; k <= maxlag; k++) {
		if (k > ACF_DIRECT_LAGS && !fft_tried && d != NULL) {
			cf = acf_sums_fft(d, n, maxlag);
			fft_tried = 1;
		}
		if (cf != NULL) {
			ck = cf[k];
		} else {
			ck = 0.0;
			if (d != NULL)
				for (i = 0; i + k < n; i++)
					ck += d[i] * d[i + k];
			else
				for (i = 0; i + k < n; i++)
					ck += (x[i] - mean) * (x[i + k] - mean);
		}
		tau += 2.0 * ck / c0;
		if ((double)k >= acf_c * tau)
			break;
	}
	if (k > maxlag)
		k = maxlag;
	if (tau < 1.0 / (double)n)
		tau = 1.0 / (double)n;
	*tau_out = tau;
	if (window_out)
		*window_out = (int)k;
	free(d);
	free(cf);
	return 0;
}

int
reduce_stats_compute(const double *x, size_t n, double u_b, const struct reduce_stats_opts *o,
    struct reduce_stats *out)
{
	struct reduce_stats r;
	double sum = 0.0, ss = 0.0, bmax = 0.0, bm;
	size_t i, j, nb, lo, hi;

	if (x == NULL || n < 2 || o == NULL || out == NULL || !(u_b >= 0) || o->n_blocks < 1 ||
	    !(o->k > 0))
		return -1;
	for (i = 0; i < n; i++) {
		if (!isfinite(x[i]))
			return -1;
		sum += x[i];
	}
	memset(&r, 0, sizeof r);
	r.n = n;
	r.mean = sum / (double)n;
	for (i = 0; i < n; i++)
		ss += (x[i] - r.mean) * (x[i] - r.mean);
	r.sd = sqrt(ss / (double)(n - 1));
	nb = (size_t)o->n_blocks;
	if (nb > n)
		nb = n;
	for (j = 0; j < nb; j++) {
		lo = j * n / nb;
		hi = (j + 1) * n / nb;
		bm = 0.0;
		for (i = lo; i < hi; i++)
			bm += x[i];
		bm /= (double)(hi - lo);
		if (fabs(bm) > fabs(bmax))
			bmax = bm;
	}
	r.steadiness = bmax != 0.0 ? (bmax - r.mean) / bmax : NAN;
	if (reduce_tau_int(x, n, o->acf_c, &r.tau_int, &r.acf_window) != 0)
		return -1;
	r.n_eff = (double)n / r.tau_int;
	if (r.n_eff > (double)n)
		r.n_eff = (double)n;
	if (r.n_eff < 1.0)
		r.n_eff = 1.0;
	r.u_a = r.sd / sqrt(r.n_eff);
	r.u_b = u_b;
	r.u = sqrt(r.u_a * r.u_a + u_b * u_b);
	r.u_exp = o->k * r.u;
	if (!isfinite(r.mean) || !isfinite(r.sd) || !isfinite(r.u_exp))
		return REDUCE_EOVERFLOW;
	*out = r;
	return 0;
}

double
reduce_cf(enum friction_line line, double re)
{
	double cf;

	/* The model's friction line (model/friction.c), so test and prediction use one C_F. */
	if (!(re > 100.0) || friction_cf(line, re, &cf) < 0)
		return NAN;
	return cf;
}

double
reduce_cf_ittc57(double re)
{
	return reduce_cf(FRICTION_ITTC57, re);
}

int
reduce_nondim_compute(const struct reduce_nondim_in *in, struct reduce_nondim *out)
{
	struct reduce_nondim r;
	double g, q;

	if (in == NULL || out == NULL || !(in->mass_kg > 0) || !(in->length_m > 0) ||
	    !(in->density_kgpm3 > 0) || !(in->viscosity_m2ps > 0) || !isfinite(in->speed_mps) ||
	    !isfinite(in->drag_n))
		return -1;
	g = in->g_mps2 > 0 ? in->g_mps2 : STD_G_MPS2;
	r.volume_m3 = in->mass_kg / in->density_kgpm3;
	r.fn_vol = in->speed_mps / sqrt(g * cbrt(r.volume_m3));
	r.fn_l = in->speed_mps / sqrt(g * in->length_m);
	r.re = fabs(in->speed_mps) * in->length_m / in->viscosity_m2ps;
	r.r_over_w = in->drag_n / (in->mass_kg * g);
	q = 0.5 * in->density_kgpm3 * in->speed_mps * in->speed_mps;
	r.c_t = q > 0 && in->wetted_area_m2 > 0 ? in->drag_n / (q * in->wetted_area_m2) : NAN;
	r.c_f = reduce_cf(in->line, r.re);
	*out = r;
	return 0;
}

int
reduce_ship_extrapolate(const struct reduce_ship_in *in, struct reduce_ship *out, char *why,
    size_t why_len)
{
	struct reduce_nondim m;
	struct reduce_ship s;
	struct scaling_extrap_in xi;
	struct scaling_extrap_out xo;
	double g, ks;
	char msg[200];

	if (in == NULL || out == NULL) {
		set_why(why, why_len, "no input");
		return -1;
	}
	/* Each input it cannot extrapolate from, named with its value. */
	if (!(in->scale > 0) || !(in->ship_mass_kg > 0) || !(in->ship_density_kgpm3 > 0) ||
	    !(in->ship_viscosity_m2ps > 0)) {
		snprintf(msg, sizeof msg, "no full-scale condition (scale %g, ship mass %g kg, "
		    "water %g kg/m^3, %g m^2/s)", in->scale, in->ship_mass_kg,
		    in->ship_density_kgpm3, in->ship_viscosity_m2ps);
		set_why(why, why_len, msg);
		return -1;
	}
	if (!(in->model.wetted_area_m2 > 0)) {
		snprintf(msg, sizeof msg, "no wetted area (%g m^2) to take C_TM on",
		    in->model.wetted_area_m2);
		set_why(why, why_len, msg);
		return -1;
	}
	if (!(in->model.speed_mps > 0)) {
		snprintf(msg, sizeof msg, "measured mean speed %.4g m/s is not positive: no "
		    "Froude-scaled ship speed", in->model.speed_mps);
		set_why(why, why_len, msg);
		return -1;
	}
	if (reduce_nondim_compute(&in->model, &m) != 0) {
		set_why(why, why_len, "no model-scale coefficients (mass, length, water or drag "
		    "missing)");
		return -1;
	}
	g = in->model.g_mps2 > 0 ? in->model.g_mps2 : STD_G_MPS2;
	s.length_m = in->model.length_m * in->scale;
	s.wetted_area_m2 = in->model.wetted_area_m2 * in->scale * in->scale;
	s.speed_mps = in->model.speed_mps * sqrt(in->scale);
	s.re = s.speed_mps * s.length_m / in->ship_viscosity_m2ps;
	ks = in->roughness_m > 0 ? in->roughness_m : 150e-6;
	if (isnan(in->delta_cf)) {
		if (friction_ittc78_dcf(s.length_m, s.re, ks, &s.delta_cf) < 0) {
			snprintf(msg, sizeof msg, "no ITTC-78 roughness allowance at ship Re %.4g, "
			    "L %.4g m", s.re, s.length_m);
			set_why(why, why_len, msg);
			return -1;
		}
	} else
		s.delta_cf = in->delta_cf;
	/* The model's 2-D extrapolation (model/scaling.c): one formula for test and prediction. */
	memset(&xi, 0, sizeof xi);
	xi.scale = in->scale;
	xi.speed_model_mps = in->model.speed_mps;
	xi.r_model_n = in->model.drag_n;
	xi.wetted_model_m2 = in->model.wetted_area_m2;
	xi.length_model_m = in->model.length_m;
	xi.density_model_kgpm3 = in->model.density_kgpm3;
	xi.viscosity_model_m2ps = in->model.viscosity_m2ps;
	xi.density_ship_kgpm3 = in->ship_density_kgpm3;
	xi.viscosity_ship_m2ps = in->ship_viscosity_m2ps;
	/* the line the prediction it is compared with uses (vehicle [friction] line) */
	xi.line = in->line;
	xi.dcf = s.delta_cf;
	xi.ca = 0;
	if (scaling_extrapolate_2d(&xi, &xo) < 0) {
		/* friction_cf refuses Re below 1e3, where neither line means anything. */
		if (!isfinite(s.delta_cf))
			snprintf(msg, sizeof msg, "roughness allowance Delta C_F %g not finite",
			    s.delta_cf);
		else
			snprintf(msg, sizeof msg, "no %s friction at model Re %.4g (ship Re "
			    "%.4g): the line is not defined below Re 1e3", in->line ==
			    FRICTION_SCHOENHERR ? "Schoenherr" : "ITTC-57", m.re, s.re);
		set_why(why, why_len, msg);
		return -1;
	}
	s.speed_mps = xo.speed_ship_mps;
	s.re = xo.re_ship;
	s.c_tm = xo.ctm;
	s.c_fm = xo.cfm;
	s.c_fs = xo.cfs;
	s.c_ts = xo.cts;
	s.r_n = xo.r_ship_n;
	s.r_over_w = s.r_n / (in->ship_mass_kg * g);
	s.fn_vol = s.speed_mps / sqrt(g * cbrt(in->ship_mass_kg / in->ship_density_kgpm3));
	if (!isfinite(s.r_over_w)) {
		set_why(why, why_len, "ship R/W not finite");
		return -1;
	}
	*out = s;
	return 0;
}

struct keyed {
	double key;
	size_t i;
};

static int
cmp_keyed(const void *a, const void *b)
{
	const struct keyed *x = a, *y = b;

	if (x->key != y->key)
		return (x->key > y->key) - (x->key < y->key);
	return (x->i > y->i) - (x->i < y->i);
}

int
reduce_group_repeats(const double *key_mps, size_t n, double tol_mps, int *group_out)
{
	struct keyed *k;
	size_t i;
	int g = 0;

	if (key_mps == NULL || group_out == NULL || !(tol_mps >= 0))
		return -1;
	if (n == 0)
		return 0;
	for (i = 0; i < n; i++)
		if (!isfinite(key_mps[i]))
			return -1;
	if ((k = malloc(n * sizeof *k)) == NULL)
		return -1;
	for (i = 0; i < n; i++) {
		k[i].key = key_mps[i];
		k[i].i = i;
	}
	qsort(k, n, sizeof *k, cmp_keyed);
	for (i = 0; i < n; i++) {
		if (i == 0 || k[i].key - k[i - 1].key > tol_mps)
			g++;
		group_out[k[i].i] = g;
	}
	free(k);
	return g;
}

int
reduce_spread_compute(const double *x, size_t n, struct reduce_spread *out)
{
	struct reduce_spread s;
	double sum = 0.0, ss = 0.0;
	size_t i;

	if (x == NULL || n == 0 || out == NULL)
		return -1;
	for (i = 0; i < n; i++) {
		if (!isfinite(x[i]))
			return -1;
		sum += x[i];
	}
	s.n = n;
	s.mean = sum / (double)n;
	for (i = 0; i < n; i++)
		ss += (x[i] - s.mean) * (x[i] - s.mean);
	s.sd = n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
	s.precision_limit = n > 1 ?
	    gsl_cdf_tdist_Pinv(0.975, (double)(n - 1)) * s.sd / sqrt((double)n) : NAN;
	*out = s;
	return 0;
}

int
reduce_errors_compute(const double *test, const double *pred, size_t n, struct reduce_errors *out)
{
	struct reduce_errors e;
	double d, sabs = 0.0, s2 = 0.0, ssig = 0.0, srel = 0.0;
	size_t i, nrel = 0;

	if (test == NULL || pred == NULL || out == NULL)
		return -1;
	memset(&e, 0, sizeof e);
	for (i = 0; i < n; i++) {
		if (!isfinite(test[i]) || !isfinite(pred[i]))
			continue;
		d = test[i] - pred[i];
		e.n++;
		sabs += fabs(d);
		s2 += d * d;
		ssig += d;
		if (fabs(d) > e.max_abs || e.n == 1) {
			e.max_abs = fabs(d);
			e.i_max = i;
		}
		if (pred[i] != 0.0) {
			srel += fabs(d / pred[i]);
			nrel++;
		}
	}
	if (e.n == 0)
		return -1;
	e.mean_abs = sabs / (double)e.n;
	e.rms = sqrt(s2 / (double)e.n);
	e.mean_signed = ssig / (double)e.n;
	e.mean_abs_rel = nrel ? srel / (double)nrel : NAN;
	e.rms_in_u = NAN;
	*out = e;
	return 0;
}

void
reduce_errors_in_u(const double *test, const double *pred, const double *U, size_t n,
    struct reduce_errors *e)
{
	double s2 = 0;
	size_t i;

	e->n_in_u = 0;
	for (i = 0; i < n; i++) {
		double z;
		if (!isfinite(test[i]) || !isfinite(pred[i]) || !isfinite(U[i]) || !(U[i] > 0))
			continue;
		z = (test[i] - pred[i]) / U[i];
		s2 += z * z;
		e->n_in_u++;
	}
	e->rms_in_u = e->n_in_u ? sqrt(s2 / (double)e->n_in_u) : NAN;
}
