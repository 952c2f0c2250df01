/*
 * reduce.h - reduction of one towing-tank run from sample arrays to the
 * numbers a lab publishes: the steady window, per-channel statistics with
 * their uncertainty, the non-dimensional results, repeat-run groups and
 * the test-versus-prediction error statistics.
 *
 * Everything here is a pure function on arrays in SI units (trim in
 * radians inside): no database, no I/O, no globals, so it is tested on
 * synthetic runs whose plateau, noise and autocorrelation are known.
 * Functions return 0 on success and -1 on bad input, leaving their output
 * untouched on error.
 *
 * Uncertainty follows ITTC 7.5-02-01-01 (after the GUM):
 *   u = sqrt((s / sqrt(N_eff))^2 + b^2),  U = k u (k = 2),
 * with s the sample standard deviation in the steady window, b the type-B
 * standard uncertainty of one reading from the calibration, and N_eff the
 * number of effectively independent samples.  Samples taken at hundreds of
 * hertz behind an anti-alias filter are strongly correlated, so N_eff is
 * N / tau_int, tau_int the integrated autocorrelation time
 *   tau_int = 1 + 2 sum_{k=1..M} rho(k)
 * summed up to Sokal's automatic window, the first M with M >= c tau_int(M)
 * (c = 5 by default; A. Sokal, "Monte Carlo methods in statistical
 * mechanics", 1996, sec. 3).  For AR(1) noise with coefficient phi,
 * tau_int = (1 + phi) / (1 - phi), so N_eff = N (1 - phi) / (1 + phi).
 */
#ifndef TOWTANK_REDUCE_H
#define TOWTANK_REDUCE_H

#include <stddef.h>

#include "model/hydro.h"

/* ---- steady window ---- */

struct reduce_window_opts {
	/* Carriage speed counts as on its plateau while within
	 * max(speed_tol_frac * plateau, speed_tol_mps) of it. */
	double speed_tol_frac;		/* default 0.02 */
	double speed_tol_mps;		/* default 0.02 m/s */
	/* Moving-average length used for detection only (the statistics use
	 * the raw samples).  Default 0.25 s. */
	double smooth_s;
	/* Drag counts as settled while its moving average stays within
	 * max(drag_settle_frac * |reference|, 4 sd of the smoothed drag in the
	 * second half of the speed plateau) of that half's mean.  Default 0.01,
	 * tighter than the 3 % steadiness labs accept, because every sample of a
	 * transient left in the window biases the mean. */
	double drag_settle_frac;
	double min_window_s;		/* shortest usable window, default 1 s */
	double min_speed_mps;		/* below this the carriage did not run, default 0.05 */
};
void reduce_window_opts_default(struct reduce_window_opts *o);

struct reduce_window {
	size_t i1, i2;			/* samples [i1, i2) */
	double plateau_mps;		/* carriage speed level detected */
	size_t speed_i1, speed_i2;	/* the speed plateau alone, before the drag test */
};

/*
 * Detect the steady window of a run from carriage speed and drag sampled
 * every dt_s seconds (n samples each; drag may be NULL to use speed only).
 * The plateau is the level of the longest stretch of smoothed speed
 * within tolerance of the top speed; the window is that stretch shortened
 * at both ends until the smoothed drag has settled.  -1 when n or dt_s is
 * bad, the carriage never exceeds min_speed_mps, or the window is shorter
 * than min_window_s; why is written to why (may be NULL, len >= 1).
 */
int reduce_window_detect(const double *speed_mps, const double *drag_n, size_t n, double dt_s,
    const struct reduce_window_opts *o, struct reduce_window *out, char *why, size_t why_len);

/* ---- per-channel statistics ---- */

struct reduce_stats_opts {
	double acf_c;			/* Sokal window constant, default 5 */
	int n_blocks;			/* blocks for the steadiness figure, default 10 */
	double k;			/* coverage factor, default 2 */
};
void reduce_stats_opts_default(struct reduce_stats_opts *o);

struct reduce_stats {
	size_t n;
	double mean, sd;		/* sample mean and standard deviation (n - 1) */
	/*
	 * Steadiness, ITTC style: (max - mean) / max over the block means of
	 * the window, max the block mean farthest from zero; NaN when that is
	 * zero (a channel sitting at zero is steady but has no scale).
	 */
	double steadiness;
	double tau_int, n_eff;		/* n_eff = n / tau_int, clamped to [1, n] */
	int acf_window;			/* M, the lags summed */
	double u_a, u_b, u, u_exp;	/* s/sqrt(n_eff), calibration, combined, k u */
};

/*
 * Statistics of x[0..n) (n >= 2) with the calibration's type-B u_b (>= 0).
 * 0; -1 for bad arguments or a non-finite reading; REDUCE_EOVERFLOW when
 * every reading is finite but their mean, spread or u is not (a sum past
 * the largest double, as readings of 1e306 through a damaged record give):
 * such statistics measure nothing.  out untouched unless 0.
 */
enum { REDUCE_EOVERFLOW = -2 };
int reduce_stats_compute(const double *x, size_t n, double u_b, const struct reduce_stats_opts *o,
    struct reduce_stats *out);

/* Integrated autocorrelation time alone (same rules); 1 for constant data. */
int reduce_tau_int(const double *x, size_t n, double acf_c, double *tau_out, int *window_out);

/* ---- non-dimensional results ---- */

struct reduce_nondim_in {
	double speed_mps, drag_n;
	double mass_kg;			/* model mass; weight = mass g */
	double length_m;		/* reference length for Fn_L and Re */
	double wetted_area_m2;		/* for C_T */
	double density_kgpm3, viscosity_m2ps;
	double g_mps2;
	enum friction_line line;	/* of C_F: the vehicle's (0, ITTC-57, when zeroed) */
};

struct reduce_nondim {
	double volume_m3;		/* mass / density */
	double fn_vol;			/* V / sqrt(g vol^(1/3)) */
	double fn_l;			/* V / sqrt(g L) */
	double re;			/* V L / nu */
	double r_over_w;		/* R / (m g) */
	double c_t;			/* R / (0.5 rho S V^2); NaN at V = 0 */
	double c_f;			/* on in->line at Re; NaN at Re <= 100 */
};

int reduce_nondim_compute(const struct reduce_nondim_in *in, struct reduce_nondim *out);

/*
 * C_F of a friction line at Re through model/friction.c (ITTC-57's
 * model-ship correlation line 0.075 / (log10 Re - 2)^2, or Schoenherr's);
 * NaN where the model refuses Re (below 1e3) or at Re <= 100.
 */
double reduce_cf(enum friction_line line, double re);
double reduce_cf_ittc57(double re);	/* reduce_cf(FRICTION_ITTC57, re) */

/*
 * 2-D (Froude) extrapolation of a model result to full scale, ITTC 7.5-02-03-01.4
 * with form factor k = 0, as usual for planing craft (hydrodynamics.md sec. 6):
 *   C_TS = C_TM - C_FM + C_FS + Delta C_F (C_F on in->line),
 * Delta C_F = 0.044 [(k_S/L_S)^(1/3) - 10 Re_S^(-1/3)] + 0.000125 (ITTC-78,
 * k_S = 150e-6 m) unless delta_cf is given (not NaN); computed by the model's
 * scaling_extrapolate_2d and friction_ittc78_dcf.  Ship speed, length,
 * area and mass from Froude scaling at lambda = scale; returns the ship's
 * R/W and the pieces, or -1 with why (may be NULL) saying which input it
 * could not extrapolate from (*out untouched).
 */
struct reduce_ship_in {
	struct reduce_nondim_in model;	/* as measured */
	double scale;			/* lambda = L_S / L_M */
	double ship_mass_kg;		/* displacement of the ship (its own water) */
	double ship_density_kgpm3, ship_viscosity_m2ps;
	double delta_cf;		/* NaN: the ITTC-78 roughness formula */
	double roughness_m;		/* k_S for that formula, default 150e-6 when <= 0 */
	enum friction_line line;	/* of C_FM and C_FS: the vehicle's (0, ITTC-57, when zeroed) */
};
struct reduce_ship {
	double speed_mps, length_m, wetted_area_m2, re;
	double c_tm, c_fm, c_fs, delta_cf, c_ts;
	double r_n, r_over_w, fn_vol;
};
int reduce_ship_extrapolate(const struct reduce_ship_in *in, struct reduce_ship *out, char *why,
    size_t why_len);

/* ---- repeat runs ---- */

/*
 * Group runs at one speed: key_mps[i] is each run's nominal speed (or its
 * measured mean when there is no nominal); keys within tol_mps of the
 * previous one in sorted order share a group.  group_out[i] is 1.. in
 * order of speed; returns the number of groups, -1 on bad input.
 */
int reduce_group_repeats(const double *key_mps, size_t n, double tol_mps, int *group_out);

struct reduce_spread {
	size_t n;
	double mean, sd;		/* of the run results in the group (sd 0 for n = 1) */
	/* ITTC precision limit of the group mean, t_{0.975, n-1} sd / sqrt(n); NaN for n = 1. */
	double precision_limit;
};
int reduce_spread_compute(const double *x, size_t n, struct reduce_spread *out);

/* ---- test against prediction ---- */

struct reduce_errors {
	size_t n;			/* pairs with both values finite */
	double mean_abs, rms, mean_signed;
	double max_abs;			/* largest |test - pred| */
	size_t i_max;			/* its index in the arrays */
	double mean_abs_rel;		/* mean |test - pred| / |pred| over pred != 0 */
	/* sqrt(mean ((test - pred) / U)^2) over the pairs with U > 0 finite (NaN: none). */
	double rms_in_u;
	size_t n_in_u;
};
/* Pairs where either value is NaN are skipped; -1 when none is left. */
int reduce_errors_compute(const double *test, const double *pred, size_t n, struct reduce_errors *out);
/*
 * e->rms_in_u and e->n_in_u from the test values' expanded uncertainties
 * U[0..n) (the pairs reduce_errors_compute took, less those without a
 * positive U).  Scale-free where the mean relative error is not: a run with
 * a prediction near 0 (R/W 0.0003 at the lowest speed) gives a relative
 * error of tens of per cent on a difference far inside its U.
 */
void reduce_errors_in_u(const double *test, const double *pred, const double *U, size_t n,
    struct reduce_errors *e);

#endif
