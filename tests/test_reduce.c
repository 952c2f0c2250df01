/*
 * test_reduce.c - the reduction of synthetic runs whose plateau, noise and
 * autocorrelation are known, so every figure has an independent value:
 *
 *  - AR(1) noise x_i = phi x_{i-1} + e_i has tau_int = (1 + phi)/(1 - phi)
 *    and sd = sigma_e / sqrt(1 - phi^2) (Box & Jenkins; Sokal 1996 eq. 3.19);
 *    the estimate's statistical error is sqrt(2 (2M + 1) / N) tau (Sokal
 *    eq. 3.21), so tolerances are stated as 4 of those sigmas;
 *  - a Monte Carlo check that u_a = s / sqrt(N_eff) is the real scatter of
 *    the window mean;
 *  - a run shaped like the seed's tank (2 m/s^2 carriage, 25 m): plateau,
 *    window and mean drag against the values that generated it;
 *  - Fn_vol of the seed's model (hydrodynamics.md sec. 6: Fn_vol = 2 at
 *    about 2.19 m/s for 1.805 kg in fresh water), ITTC-57 at round Re.
 * Random numbers from GSL's MT19937 with fixed seeds: the runs are the
 * same every time, and the tolerances are statistical, not tuned.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report/reduce.h"

static double *
ar1(gsl_rng *r, size_t n, double phi, double sigma_e)
{
	double *x = malloc(n * sizeof *x), v;
	size_t i;

	assert_non_null(x);
	/* Start from the stationary distribution. */
	v = gsl_ran_gaussian(r, sigma_e / sqrt(1 - phi * phi));
	for (i = 0; i < n; i++) {
		x[i] = v;
		v = phi * v + gsl_ran_gaussian(r, sigma_e);
	}
	return x;
}

static void
test_tau_ar1(void **state)
{
	static const double phis[] = { 0.0, 0.5, 0.8, 0.9 };
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	size_t n = 40000, i;

	gsl_rng_set(r, 12345);
	for (i = 0; i < (sizeof phis / sizeof phis[0]); i++) {
		double phi = phis[i], tau, want = (1 + phi) / (1 - phi), tol;
		double *x = ar1(r, n, phi, 1.0);
		int m;

		assert_int_equal(reduce_tau_int(x, n, 5.0, &tau, &m), 0);
		tol = 4.0 * sqrt(2.0 * (2.0 * m + 1) / (double)n) * want;
		print_message("phi %.1f: tau %.3f want %.3f (M %d, tol %.3f)\n", phi, tau, want, m, tol);
		assert_true(fabs(tau - want) <= tol);
		/* Sokal's window: M >= c tau and not much beyond. */
		assert_true(m >= 5.0 * tau - 1e-9 && m <= 5.0 * tau + 3);
		free(x);
	}
	gsl_rng_free(r);
}

static void
test_stats_ar1(void **state)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	struct reduce_stats_opts o;
	struct reduce_stats s;
	size_t n = 40000, i;
	double phi = 0.8, mu = 12.5, sd_true = 0.3 / sqrt(1 - 0.8 * 0.8);
	double neff_true = n * (1 - phi) / (1 + phi), b = 0.01, tol, *x;

	gsl_rng_set(r, 777);
	x = ar1(r, n, phi, 0.3);
	for (i = 0; i < n; i++)
		x[i] += mu;
	reduce_stats_opts_default(&o);
	assert_int_equal(reduce_stats_compute(x, n, b, &o, &s), 0);
	print_message("mean %.5f sd %.5f n_eff %.1f (true %.1f) u %.5f\n", s.mean, s.sd, s.n_eff,
	    neff_true, s.u);
	assert_int_equal(s.n, n);
	/* The mean scatters by sd_true / sqrt(neff_true): 4 of those. */
	assert_true(fabs(s.mean - mu) <= 4 * sd_true / sqrt(neff_true));
	/* sd of AR(1) sd estimate ~ sd sqrt(tau/2N) (large N): 4 of those. */
	assert_true(fabs(s.sd - sd_true) <= 4 * sd_true * sqrt((1 + phi) / (1 - phi) / (2.0 * n)));
	tol = 4 * sqrt(2.0 * (2.0 * s.acf_window + 1) / (double)n);
	assert_true(fabs(s.n_eff / neff_true - 1) <= tol);
	/* u = sqrt(u_a^2 + b^2), U = 2u, exactly as the formula says. */
	assert_true(fabs(s.u_a - s.sd / sqrt(s.n_eff)) < 1e-15);
	assert_true(fabs(s.u - sqrt(s.u_a * s.u_a + b * b)) < 1e-15);
	assert_true(fabs(s.u_exp - 2 * s.u) < 1e-15);
	assert_true(s.u_b == b);
	/* A steady channel: block means within a few u_a of the mean. */
	assert_true(fabs(s.steadiness) < 0.01);
	free(x);
	gsl_rng_free(r);
}

/*
 * The point of N_eff: s/sqrt(N_eff) must be the real standard deviation
 * of the window mean.  300 independent windows of 2000 correlated samples;
 * the sd of their means is known to 1/sqrt(2 x 299) = 4 %, the mean of the
 * u_a better; 15 % is about 3.5 sigma.  With N instead of N_eff (the
 * mistake this guards against) the ratio would be sqrt(9) = 3.
 */
static void
test_neff_coverage(void **state)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	struct reduce_stats_opts o;
	struct reduce_stats s;
	enum { RUNS = 300 };
	size_t n = 2000, k;
	double means[RUNS], mu = 0, var = 0, ua = 0, ratio;

	gsl_rng_set(r, 4242);
	reduce_stats_opts_default(&o);
	for (k = 0; k < RUNS; k++) {
		double *x = ar1(r, n, 0.8, 1.0);
		assert_int_equal(reduce_stats_compute(x, n, 0.0, &o, &s), 0);
		means[k] = s.mean;
		ua += s.u_a / RUNS;
		free(x);
	}
	for (k = 0; k < RUNS; k++)
		mu += means[k] / RUNS;
	for (k = 0; k < RUNS; k++)
		var += (means[k] - mu) * (means[k] - mu) / (RUNS - 1);
	ratio = ua / sqrt(var);
	print_message("mean u_a %.5f, sd of means %.5f, ratio %.3f\n", ua, sqrt(var), ratio);
	assert_true(fabs(ratio - 1) < 0.15);
	gsl_rng_free(r);
}

/*
 * Four samples 1, 2, 3, 4 by hand: mean 2.5, sd sqrt(5/3) (n - 1); blocks
 * of one sample each (10 asked, 4 there), the one farthest from zero 4, so
 * steadiness (4 - 2.5) / 4 = 0.375 (reduce.h); c0 = 5, c1 = 1.25, c2 = -1.5,
 * tau = 1 + 2 (1.25 - 1.5) / 5 = 0.9 over the lags up to n/2 = 2 (the
 * window 5 tau is never met), so N = 4 / 0.9 = 4.44 clamps to N_eff = 4
 * and u_a = sd / 2.
 */
static void
test_stats_by_hand(void **state)
{
	static const double x[] = { 1, 2, 3, 4 };
	struct reduce_stats_opts o;
	struct reduce_stats s;

	(void)state;
	reduce_stats_opts_default(&o);
	assert_int_equal(reduce_stats_compute(x, 4, 0.0, &o, &s), 0);
	assert_true(fabs(s.mean - 2.5) < 1e-15);
	assert_true(fabs(s.sd - sqrt(5.0 / 3)) < 1e-15);
	assert_true(fabs(s.steadiness - 0.375) < 1e-15);
	assert_true(fabs(s.tau_int - 0.9) < 1e-15);
	assert_int_equal(s.acf_window, 2);
	assert_true(s.n_eff == 4);
	assert_true(fabs(s.u_a - sqrt(5.0 / 3) / 2) < 1e-15);
}

/*
 * Past ACF_DIRECT_LAGS the lags come from one FFT: against the sums taken
 * directly here (Sokal's window, reduce.c's definition written out), for
 * a slow oscillation (period 700 samples) under noise, whose window
 * closes near lag 320, and an AR(1) (phi 0.95, near lag 170), at lengths
 * odd, even and a power of two, to 1e-10 of tau (the FFT's rounding is
 * ~1e-13; the zero padding to 2n is what keeps the correlation linear).
 */
static void
test_tau_fft_is_direct(void **state)
{
	static const size_t ns[] = { 3000, 4096, 1001 };
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	size_t a, kind;

	(void)state;
	gsl_rng_set(r, 2718);
	for (kind = 0; kind < 2; kind++)
		for (a = 0; a < sizeof ns / sizeof ns[0]; a++) {
			size_t n = ns[a], i, k;
			double *x = kind ? ar1(r, n, 0.95, 1.0) : malloc(n * sizeof *x);
			double mean = 0, c0 = 0, tau = 1, got;
			int m;

			assert_non_null(x);
			if (!kind)
				for (i = 0; i < n; i++)
					x[i] = sin(2 * M_PI * i / 700.0) + gsl_ran_gaussian(r, 0.3);
			for (i = 0; i < n; i++)
				mean += x[i] / n;
			for (i = 0; i < n; i++)
				c0 += (x[i] - mean) * (x[i] - mean);
			for (k = 1; k <= n / 2; k++) {
				double ck = 0;

				for (i = 0; i + k < n; i++)
					ck += (x[i] - mean) * (x[i + k] - mean);
				tau += 2 * ck / c0;
				if ((double)k >= 5.0 * tau)
					break;
			}
			if (k > n / 2)
				k = n / 2;
			assert_int_equal(reduce_tau_int(x, n, 5.0, &got, &m), 0);
			print_message("n %zu kind %zu: tau %.6f (direct %.6f), M %d (%zu)\n", n, kind,
			    got, tau, m, k);
			assert_true(m > 64);
			assert_int_equal(m, (int)k);
			assert_true(fabs(got - tau) <= 1e-10 * fabs(tau));
			free(x);
		}
	gsl_rng_free(r);
}

static void
test_stats_constant_and_bad(void **state)
{
	double x[50], y[3] = { 1, NAN, 2 };
	struct reduce_stats_opts o;
	struct reduce_stats s, keep;
	size_t i;

	for (i = 0; i < 50; i++)
		x[i] = 3.0;
	reduce_stats_opts_default(&o);
	assert_int_equal(reduce_stats_compute(x, 50, 0.5, &o, &s), 0);
	assert_true(s.sd == 0 && s.n_eff == 50 && s.u == 0.5 && s.steadiness == 0);
	memset(&keep, 0x5a, sizeof keep);
	s = keep;
	assert_int_equal(reduce_stats_compute(y, 3, 0.0, &o, &s), -1);
	assert_int_equal(reduce_stats_compute(x, 1, 0.0, &o, &s), -1);
	assert_int_equal(reduce_stats_compute(x, 50, -1.0, &o, &s), -1);
	assert_memory_equal(&s, &keep, sizeof s);
	/*
	 * Finite readings whose sum overflows (50 x 1e307 > DBL_MAX 1.8e308),
	 * and a spread that does (mean 0, squares of 1e200 past DBL_MAX):
	 * statistics of inf, refused, out untouched.
	 */
	for (i = 0; i < 50; i++)
		x[i] = 1e307;
	assert_int_equal(reduce_stats_compute(x, 50, 0.0, &o, &s), REDUCE_EOVERFLOW);
	for (i = 0; i < 50; i++)
		x[i] = i % 2 ? 1e200 : -1e200;
	assert_int_equal(reduce_stats_compute(x, 50, 0.0, &o, &s), REDUCE_EOVERFLOW);
	assert_memory_equal(&s, &keep, sizeof s);
}

/*
 * A synthetic run: 1 kHz, carriage 0 -> 2.4 m/s at 2 m/s^2 from t = 1 s,
 * steady to t = 9 s, decelerating after; drag 8.0 N v^2/V^2 through a
 * first-order sensor/model lag of 0.2 s, plus AR(1) noise (phi 0.9,
 * sd 0.15 N) on drag and white noise (0.01 m/s) on speed.
 * Plateau starts at t = 2.2 s.  The 1 % drag band is reached 0.2 ln(100)
 * ~ 0.92 s after a step; the ramp's lag makes it earlier, so t1 must lie
 * in [2.2, 3.4] s and t2 in [8.5, 9.0] s; the window mean drag within
 * 4 u_a of 8 N plus the 1 % band's worst bias.
 */
static void
test_window_synthetic(void **state)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	struct reduce_window_opts wo;
	struct reduce_stats_opts so;
	struct reduce_window w;
	struct reduce_stats sd, sv;
	double dt = 1e-3, V = 2.4, t, v, d = 0, noise = 0, t1, t2;
	size_t n = 11000, i;
	double *speed = malloc(n * sizeof *speed), *drag = malloc(n * sizeof *drag);
	char why[128];

	assert_non_null(speed);
	assert_non_null(drag);
	gsl_rng_set(r, 99);
	for (i = 0; i < n; i++) {
		t = i * dt;
		if (t < 1.0)
			v = 0;
		else if (t < 1.0 + V / 2)
			v = 2 * (t - 1.0);
		else if (t < 9.0)
			v = V;
		else
			v = fmax(0, V - 2 * (t - 9.0));
		d += (8.0 * v * v / (V * V) - d) * dt / 0.2;
		noise = 0.9 * noise + gsl_ran_gaussian(r, 0.15 * sqrt(1 - 0.81));
		speed[i] = v + gsl_ran_gaussian(r, 0.01);
		drag[i] = d + noise;
	}
	reduce_window_opts_default(&wo);
	assert_int_equal(reduce_window_detect(speed, drag, n, dt, &wo, &w, why, sizeof why), 0);
	t1 = w.i1 * dt;
	t2 = w.i2 * dt;
	print_message("plateau %.4f window %.3f..%.3f s (speed only %.3f..%.3f)\n", w.plateau_mps, t1,
	    t2, w.speed_i1 * dt, w.speed_i2 * dt);
	assert_true(fabs(w.plateau_mps - V) < 0.005);
	assert_true(t1 >= 2.2 && t1 <= 3.4);
	assert_true(t2 >= 8.5 && t2 <= 9.0);
	reduce_stats_opts_default(&so);
	assert_int_equal(reduce_stats_compute(drag + w.i1, w.i2 - w.i1, 0, &so, &sd), 0);
	assert_int_equal(reduce_stats_compute(speed + w.i1, w.i2 - w.i1, 0, &so, &sv), 0);
	print_message("drag %.4f u_a %.4f N_eff %.0f, speed %.5f\n", sd.mean, sd.u_a, sd.n_eff, sv.mean);
	assert_true(fabs(sd.mean - 8.0) <= 4 * sd.u_a + 0.01 * 8.0 * 0.2 / (t2 - t1));
	assert_true(fabs(sv.mean - V) <= 4 * sv.u_a);
	/* N_eff near N (1 - 0.9)/(1 + 0.9) for the AR(1) drag noise, within 4
	 * sigma of the tau estimate (Sokal eq. 3.21; a short window, so wide). */
	assert_true(fabs((w.i2 - w.i1) / sd.n_eff / 19.0 - 1) <=
	    4 * sqrt(2.0 * (2.0 * sd.acf_window + 1) / (double)(w.i2 - w.i1)));

	/* Speed only (no drag channel): the window is the whole plateau less the smoothing. */
	assert_int_equal(reduce_window_detect(speed, NULL, n, dt, &wo, &w, why, sizeof why), 0);
	assert_true(w.i1 * dt >= 2.2 && w.i1 * dt < 2.5);

	/*
	 * The speed band is max(2 %, 0.02 m/s) of the plateau (README, section
	 * reduction): a carriage that drops 3.5 % at t = 6 s (2.4 -> 2.316 m/s,
	 * outside the 0.048 m/s band, inside a 5 % one) ends the window there,
	 * less at most the half smoothing length (0.125 s) and the noise's
	 * reach; the plateau stays the upper level.
	 */
	for (i = 0; i < n; i++) {
		t = i * dt;
		v = t < 1.0 ? 0 : t < 1.0 + V / 2 ? 2 * (t - 1.0) : t < 6.0 ? V : t < 9.0 ?
		    0.965 * V : fmax(0, 0.965 * V - 2 * (t - 9.0));
		speed[i] = v + gsl_ran_gaussian(r, 0.01);
	}
	assert_int_equal(reduce_window_detect(speed, NULL, n, dt, &wo, &w, why, sizeof why), 0);
	print_message("step: plateau %.4f window %.3f..%.3f s\n", w.plateau_mps, w.i1 * dt,
	    w.i2 * dt);
	assert_true(fabs(w.plateau_mps - V) < 0.005);
	assert_true(w.i1 * dt >= 2.2 && w.i1 * dt < 2.5);
	assert_true(w.i2 * dt > 5.8 && w.i2 * dt <= 6.0);

	/* A run where the carriage never moved. */
	for (i = 0; i < n; i++)
		speed[i] = gsl_ran_gaussian(r, 0.005);
	assert_int_equal(reduce_window_detect(speed, drag, n, dt, &wo, &w, why, sizeof why), -1);
	assert_non_null(strstr(why, "did not move"));
	/* A run too short to settle: plateau of 0.5 s. */
	for (i = 0; i < n; i++)
		speed[i] = (i > 3000 && i < 3500) ? 1.0 : 0.0;
	assert_int_equal(reduce_window_detect(speed, NULL, n, dt, &wo, &w, why, sizeof why), -1);
	assert_non_null(strstr(why, "shorter"));
	free(speed);
	free(drag);
	gsl_rng_free(r);
}

/*
 * The window rule worked by hand on noise-free runs (README, section
 * report, "steady window"; reduce.c's comments).  Samples every 0.25 s,
 * the default 0.25 s smoothing, so its width is one sample and the
 * smoothed signals are the samples themselves; the 1 s minimum is 4
 * samples and the final pull-in by half a width is 0.  Exact indices:
 * every value below is at least 0.01 from the edge of its band.  The
 * levels to 1e-12: the moving average is a running sum, whose rounding
 * (a few ulps of sums under 100) stays in the averaged values.
 *
 * A: an overshoot at the end of the acceleration.  The plateau's level is
 * found by starting at the top speed and re-centring on the median of the
 * samples within max(2 %, 0.02 m/s) of the current level:
 *   from 2.05 (band 0.041): 2.05, 2.03, 2.03 -> median 2.03;
 *   from 2.03 (0.0406): those and the twenty 2.00 -> 2.00;
 *   from 2.00 (0.04): the 2.03s and the 2.00s -> 2.00, where it stays.
 * The stretch within 0.04 of 2.00 is samples 9..30 (2.05 at 8 is 0.05
 * off): [9, 31).  One pass would keep 2.03 and take in sample 8.
 *
 * B: drag at 2.00 m/s over the plateau [8, 40): 13, 12, 11, 10.5, 10.2 N
 * settling to 10 N, a second swing of 10.3 N at 16..19, 10 N from 20 on.
 * The reference is the plateau's second half [24, 40): 10 N, sd 0, so the
 * band is 1 % of it, 0.1 N.  t1 goes past the last sample of the first
 * half outside the band, 19: i1 = 20; none of the second half is outside
 * it: i2 = 40.  A reference over more of the plateau takes in the swing
 * (its sd widens the band to 0.46 N, t1 11); t1 at the unsettled sample
 * itself would be 19.
 */
static void
test_window_by_hand(void **state)
{
	static const double ramp_a[] = { 0, 0, 0, 0, 0.5, 1.0, 1.5, 1.9, 2.05, 2.03, 2.03 };
	static const double ramp_b[] = { 0, 0, 0, 0, 0.4, 0.8, 1.2, 1.6 };
	static const double drag_b[] = { 13, 12, 11, 10.5, 10.2, 10, 10, 10, 10.3, 10.3, 10.3, 10.3 };
	static const double stop[] = { 1.5, 1.0, 0.5, 0 };
	struct reduce_window_opts wo;
	struct reduce_window w;
	double speed[44], drag[44], dt = 0.25;
	size_t i, n;
	char why[128];

	(void)state;
	reduce_window_opts_default(&wo);
	/* A: 11 samples of rest, ramp and overshoot, 20 at 2.00 m/s, 4 of the stop. */
	n = 0;
	for (i = 0; i < 11; i++)
		speed[n++] = ramp_a[i];
	for (i = 0; i < 20; i++)
		speed[n++] = 2.00;
	for (i = 0; i < 4; i++)
		speed[n++] = stop[i];
	assert_int_equal(n, 35);
	assert_int_equal(reduce_window_detect(speed, NULL, n, dt, &wo, &w, why, sizeof why), 0);
	print_message("A: plateau %.4f m/s, speed [%zu, %zu), window [%zu, %zu)\n", w.plateau_mps,
	    w.speed_i1, w.speed_i2, w.i1, w.i2);
	assert_true(fabs(w.plateau_mps - 2.00) < 1e-12);
	assert_int_equal(w.speed_i1, 9);
	assert_int_equal(w.speed_i2, 31);
	assert_int_equal(w.i1, 9);
	assert_int_equal(w.i2, 31);

	/* B: 8 samples of rest and ramp, 32 at 2.00 m/s, 4 of the stop. */
	n = 0;
	for (i = 0; i < 8; i++) {
		drag[n] = 2.5 * ramp_b[i] * ramp_b[i];
		speed[n++] = ramp_b[i];
	}
	for (i = 0; i < 32; i++) {
		drag[n] = i < 12 ? drag_b[i] : 10.0;
		speed[n++] = 2.00;
	}
	for (i = 0; i < 4; i++) {
		drag[n] = 2.5 * stop[i] * stop[i];
		speed[n++] = stop[i];
	}
	assert_int_equal(n, 44);
	assert_int_equal(reduce_window_detect(speed, drag, n, dt, &wo, &w, why, sizeof why), 0);
	print_message("B: plateau %.4f m/s, speed [%zu, %zu), window [%zu, %zu)\n", w.plateau_mps,
	    w.speed_i1, w.speed_i2, w.i1, w.i2);
	assert_true(fabs(w.plateau_mps - 2.00) < 1e-12);
	assert_int_equal(w.speed_i1, 8);
	assert_int_equal(w.speed_i2, 40);
	assert_int_equal(w.i1, 20);
	assert_int_equal(w.i2, 40);
}

static void
test_nondim(void **state)
{
	struct reduce_nondim_in in = { 0 };
	struct reduce_nondim o;

	/* hydrodynamics.md sec. 6: the seed's model, 1.805 kg in fresh water at 15 C
	 * (999.1026 kg/m^3), Fn_vol = 2 at about 2.19 m/s (g = 9.81). */
	in.speed_mps = 2.19;
	in.drag_n = 2.0;
	in.mass_kg = 1.805;
	in.length_m = 0.72;
	in.wetted_area_m2 = 0.1;
	in.density_kgpm3 = 999.1026;
	in.viscosity_m2ps = 1.1386e-6;
	in.g_mps2 = 9.81;
	assert_int_equal(reduce_nondim_compute(&in, &o), 0);
	assert_true(fabs(o.fn_vol - 2.0) < 0.01);
	/* Independent hand values: Fn_L = 2.19/sqrt(9.81*0.72) = 0.8240,
	 * Re = 2.19*0.72/1.1386e-6 = 1.3849e6, R/W = 2/(1.805*9.81) = 0.11295,
	 * C_T = 2/(0.5*999.1026*2.19^2*0.1) = 0.008347. */
	assert_true(fabs(o.fn_l - 0.8240) < 5e-4);
	assert_true(fabs(o.re / 1.3849e6 - 1) < 1e-4);
	assert_true(fabs(o.r_over_w - 0.11295) < 1e-5);
	assert_true(fabs(o.c_t - 0.008347) < 1e-6);
	/*
	 * Fn_vol on the volume m / rho to rounding: 2.19 / sqrt(9.81 (1.805 /
	 * 999.1026)^(1/3)) = 2.0035418802550704 (Python); without g the
	 * standard 9.80665 m/s^2 (CGPM 1901): 2.0038840609281428 and R/W = 2 /
	 * (1.805 x 9.80665) = 0.11298794603633554.  C_F is the line asked for.
	 */
	assert_true(fabs(o.fn_vol / 2.0035418802550704 - 1) < 1e-14);
	in.g_mps2 = 0;
	in.line = FRICTION_SCHOENHERR;
	assert_int_equal(reduce_nondim_compute(&in, &o), 0);
	assert_true(fabs(o.fn_vol / 2.0038840609281428 - 1) < 1e-14);
	assert_true(fabs(o.r_over_w / 0.11298794603633554 - 1) < 1e-14);
	assert_true(o.c_f == reduce_cf(FRICTION_SCHOENHERR, o.re) && o.c_f < reduce_cf_ittc57(o.re));
	in.g_mps2 = 9.81;
	in.line = FRICTION_ITTC57;
	/* ITTC-57 at Re 1e6 and 1e7: 0.075/16 and 0.075/25. */
	assert_true(fabs(reduce_cf_ittc57(1e6) - 0.0046875) < 1e-12);
	assert_true(fabs(reduce_cf_ittc57(1e7) - 0.003) < 1e-12);
	assert_true(isnan(reduce_cf_ittc57(50)));
	in.mass_kg = 0;
	assert_int_equal(reduce_nondim_compute(&in, &o), -1);
}

static void
test_ship(void **state)
{
	struct reduce_ship_in in;
	struct reduce_ship s;
	char why[256];
	double cf_s, dcf, re_s, ct_m;

	memset(&in, 0, sizeof in);
	in.model.speed_mps = 2.19;
	in.model.drag_n = 2.0;
	in.model.mass_kg = 1.805;
	in.model.length_m = 0.72;
	in.model.wetted_area_m2 = 0.1;
	in.model.density_kgpm3 = 999.1026;
	in.model.viscosity_m2ps = 1.1386e-6;
	in.model.g_mps2 = 9.81;
	/* Scale 1, no roughness: the ship is the model. */
	in.scale = 1;
	in.ship_mass_kg = 1.805;
	in.ship_density_kgpm3 = 999.1026;
	in.ship_viscosity_m2ps = 1.1386e-6;
	in.delta_cf = 0;
	assert_int_equal(reduce_ship_extrapolate(&in, &s, NULL, 0), 0);
	assert_true(fabs(s.c_ts - s.c_tm) < 1e-15);
	assert_true(fabs(s.r_over_w - 2.0 / (1.805 * 9.81)) < 1e-12);
	/* The seed's scale, sea water ship (1025.9, 1.1892e-6 at 15 C), ITTC-78 Delta C_F. */
	in.scale = 15.28;
	in.ship_mass_kg = 6600;
	in.ship_density_kgpm3 = 1025.9;
	in.ship_viscosity_m2ps = 1.1892e-6;
	in.delta_cf = NAN;
	assert_int_equal(reduce_ship_extrapolate(&in, &s, NULL, 0), 0);
	/* Independent: V_s = 2.19*sqrt(15.28), L_s = 11.0016, Re_s, C_F, Delta C_F. */
	re_s = 2.19 * sqrt(15.28) * 0.72 * 15.28 / 1.1892e-6;
	cf_s = 0.075 / pow(log10(re_s) - 2, 2);
	dcf = 0.044 * (pow(150e-6 / (0.72 * 15.28), 1.0 / 3) - 10 * pow(re_s, -1.0 / 3)) + 0.000125;
	ct_m = 2.0 / (0.5 * 999.1026 * 2.19 * 2.19 * 0.1);
	assert_true(fabs(s.re / re_s - 1) < 1e-12);
	assert_true(fabs(s.c_ts - (ct_m - reduce_cf_ittc57(2.19 * 0.72 / 1.1386e-6) + cf_s + dcf)) < 1e-12);
	/*
	 * The ship's R/W on its own mass and Fn_vol on its own volume, by hand:
	 * R_S = C_TS 0.5 rho_S V_S^2 S_M lambda^2, W = 6600 x 9.81, vol_S = 6600 /
	 * 1025.9 (the model's mass scaled would be 6439 kg, in fresh water).
	 */
	{
		double vs = 2.19 * sqrt(15.28), ss = 0.1 * 15.28 * 15.28;

		assert_true(fabs(s.r_over_w / (s.c_ts * 0.5 * 1025.9 * vs * vs * ss / (6600 * 9.81)) -
		    1) < 1e-12);
		assert_true(fabs(s.fn_vol / (vs / sqrt(9.81 * cbrt(6600 / 1025.9))) - 1) < 1e-12);
	}
	/* Friction scale effect: the ship's R/W is lower than the model's. */
	assert_true(s.r_over_w < 2.0 / (1.805 * 9.81));
	/* Each refusal says why: 1 mm/s on 0.72 m is Re 632, below the ITTC-57
	 * line's 1e3 (friction_cf); a run backwards has no ship speed. */
	in.model.speed_mps = 0.001;
	assert_int_equal(reduce_ship_extrapolate(&in, &s, why, sizeof why), -1);
	print_message("%s\n", why);
	assert_non_null(strstr(why, "no ITTC-57 friction at model Re 632.4"));
	in.model.speed_mps = -2.19;
	assert_int_equal(reduce_ship_extrapolate(&in, &s, why, sizeof why), -1);
	assert_non_null(strstr(why, "measured mean speed -2.19 m/s is not positive"));
	in.model.speed_mps = 2.19;
	in.scale = 0;
	assert_int_equal(reduce_ship_extrapolate(&in, &s, why, sizeof why), -1);
	assert_non_null(strstr(why, "no full-scale condition (scale 0,"));
}

static void
test_groups_spread_errors(void **state)
{
	double keys[] = { 0.3, 0.6, 0.3004, 0.6, 0.9, 0.2996 };
	int g[6];
	double x[] = { 0.10, 0.12, 0.11 };
	struct reduce_spread sp;
	double test[] = { 1.0, 2.0, NAN, 4.0 }, pred[] = { 1.5, 2.0, 3.0, 3.0 };
	struct reduce_errors e;

	assert_int_equal(reduce_group_repeats(keys, 6, 0.01, g), 3);
	assert_int_equal(g[0], 1);
	assert_int_equal(g[2], 1);
	assert_int_equal(g[5], 1);
	assert_int_equal(g[1], 2);
	assert_int_equal(g[3], 2);
	assert_int_equal(g[4], 3);
	/* Mean 0.11, sd 0.01, t(0.975, 2) = 4.303 (Student's table): P = 4.303*0.01/sqrt(3). */
	assert_int_equal(reduce_spread_compute(x, 3, &sp), 0);
	assert_true(fabs(sp.mean - 0.11) < 1e-12 && fabs(sp.sd - 0.01) < 1e-12);
	assert_true(fabs(sp.precision_limit - 4.303 * 0.01 / sqrt(3)) < 1e-5);
	assert_int_equal(reduce_spread_compute(x, 1, &sp), 0);
	assert_true(sp.sd == 0 && isnan(sp.precision_limit));
	/* Pairs (1,1.5) (2,2) (4,3): |d| .5 0 1 -> mean .5, rms sqrt(1.25/3), max 1 at 3. */
	assert_int_equal(reduce_errors_compute(test, pred, 4, &e), 0);
	assert_int_equal(e.n, 3);
	assert_true(fabs(e.mean_abs - 0.5) < 1e-15);
	assert_true(fabs(e.rms - sqrt(1.25 / 3)) < 1e-15);
	assert_true(e.max_abs == 1.0 && e.i_max == 3);
	assert_true(fabs(e.mean_signed - 0.5 / 3) < 1e-15);
	assert_true(fabs(e.mean_abs_rel - (0.5 / 1.5 + 0 + 1.0 / 3) / 3) < 1e-15);
	/*
	 * In units of U = (0.25, 1, 1, 0.5): z = -2, 0, (NaN pair), 2, RMS
	 * sqrt(8/3); the pair with U 0 (no uncertainty known) is left out:
	 * z = -2, 2, RMS 2 over 2 pairs.  The first pair's relative error is
	 * 33 % and its z -2, the last's 33 % and +2: relative error and z
	 * weigh them alike only because their U are 1/6 and 1/6 of pred.
	 */
	{
		double U[] = { 0.25, 1.0, 1.0, 0.5 };
		reduce_errors_in_u(test, pred, U, 4, &e);
		assert_int_equal(e.n_in_u, 3);
		assert_true(fabs(e.rms_in_u - sqrt(8.0 / 3)) < 1e-15);
		U[1] = 0;
		reduce_errors_in_u(test, pred, U, 4, &e);
		assert_int_equal(e.n_in_u, 2);
		assert_true(fabs(e.rms_in_u - 2) < 1e-15);
		U[0] = U[3] = NAN;
		reduce_errors_in_u(test, pred, U, 4, &e);
		assert_true(e.n_in_u == 0 && isnan(e.rms_in_u));
	}
	/* a prediction of 0 has no relative error: (1, 0) and (2, 1) give 1 over the one pair */
	{
		double t2[] = { 1.0, 2.0 }, p2[] = { 0.0, 1.0 };

		assert_int_equal(reduce_errors_compute(t2, p2, 2, &e), 0);
		assert_int_equal(e.n, 2);
		assert_true(fabs(e.mean_abs_rel - 1.0) < 1e-15);
	}
	test[0] = test[1] = test[3] = NAN;
	assert_int_equal(reduce_errors_compute(test, pred, 4, &e), -1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_tau_ar1),
		cmocka_unit_test(test_stats_ar1),
		cmocka_unit_test(test_neff_coverage),
		cmocka_unit_test(test_stats_constant_and_bad),
		cmocka_unit_test(test_stats_by_hand),
		cmocka_unit_test(test_tau_fft_is_direct),
		cmocka_unit_test(test_window_synthetic),
		cmocka_unit_test(test_window_by_hand),
		cmocka_unit_test(test_nondim),
		cmocka_unit_test(test_ship),
		cmocka_unit_test(test_groups_spread_errors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
