/*
 * savbrown.c - pre-planing resistance, Savitsky & Ward Brown (1976),
 * paper eq. 16 and Table 1.
 *
 * The regression gives the total resistance over weight of a geosim of
 * 100,000 lb (444,822 N) displacement in salt water, as a polynomial in
 * four hull variables whose coefficients are tabulated at Fn_vol = 1.0,
 * 1.1, ... 2.0.  Two corrections to the paper's transcript (both from
 * hydrodynamics.md section 3):
 *  - X is vol^(1/3) / L_WL.  The transcript prints the inverse, which
 *    makes R/Delta come out near 21 for any real hull.
 *  - The result belongs to the 100,000 lb geosim; for another size the
 *    friction difference at the same Fn_vol is added,
 *    (C_F - C_F,100k) * 0.5 * (S / vol^(2/3)) * Fn_vol^2.
 * Between rows the coefficients (hence R/Delta) are interpolated linearly
 * in Fn_vol: continuous, and no smoother than the table itself.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/hydro.h"

#define SB_ROWS 11
#define SB_VOL_100K_M3 44.24		/* 444,822 N / (1025 kg/m^3 * 9.81 m/s^2) */
#define SB_NU_SALT_M2PS 1.19e-6

/*
 * Table 1 of the paper (Savitsky & Brown 1976), rows Fn_vol 1.0 .. 2.0.
 * Cells where the paper's transcript and the other public copies disagree,
 * and what we chose (R/Delta below is for X 0.20, Z 0.20, i_e 20 deg,
 * W 0.7, the reference vector; "trend" means the run of the same
 * coefficient across neighbouring rows):
 *  - A8 at 1.1: printed 0.8308, FREE!ship 1.83080.  With 0.8308 R/Delta at
 *    Fn 1.1 is -0.079 (negative resistance), with 1.83080 it is 0.061,
 *    between 0.040 (1.0) and 0.074 (1.2).  Chosen 1.83080: a dropped digit.
 *  - A1 at 1.5: printed 0.030163, FREE!ship 0.03163.  The row runs 0.03475,
 *    0.03013, ?, 0.03194, 0.04343; 0.030163 is 0.03163 with a stray 0.
 *    Chosen 0.03163.
 *  - A7 at 1.5: printed 0.06997, FREE!ship 0.06007.  The row falls 0.09612,
 *    ?, 0.06191, 0.05487; with 0.06997 R/Delta spikes to 0.102 at Fn 1.5
 *    between 0.0885 and 0.0917, with 0.06007 it is 0.0900.  Chosen 0.06007.
 *  - A6 at 2.0: printed +0.20152; every neighbour is negative (-0.178 ..
 *    -0.183) and the sign makes a 7-35 % jump from the Fn 1.7..1.9 trend.
 *    Chosen -0.20152.
 *  - A15 at 2.0: one copy (Hullform) has 0.01769, a dropped digit of the
 *    paper's 0.19769, which continues 0.14928, 0.1809.  Chosen 0.19769.
 *  - A1 at 1.4 (0.03013 vs 0.03031), A4 at 1.3 (-0.00987 vs -0.00978) and
 *    A18 at 1.1 (-2.46494 vs -2.46696): both values fit the trend and move
 *    R/Delta by 2e-4 at most; we keep the paper's.
 * The test suite checks R/Delta against the reference vectors and that it
 * is smooth across the rows, and every cell against the paper's copy
 * (test_hydro's test_savbrown_table_as_printed, these four chosen cells
 * listed there).
 */
static const double sb_table[14][SB_ROWS] = {
	/* A1 */ { 0.06473, 0.10776, 0.09483, 0.03475, 0.03013, 0.03163, 0.03194, 0.04343,
	    0.05036, 0.05612, 0.05967 },
	/* A2 */ { -0.4868, -0.88787, -0.6372, 0, 0, 0, 0, 0, 0, 0, 0 },
	/* A4 */ { -0.0103, -0.01634, -0.0154, -0.00987, -0.00664, 0, 0, 0, 0, 0, 0 },
	/* A5 */ { -0.0649, -0.13444, -0.1358, -0.05097, -0.0554, -0.10543, -0.08599, -0.13289,
	    -0.15597, -0.18661, -0.19758 },
	/* A6 */ { 0, 0, -0.16046, -0.2188, -0.19359, -0.2054, -0.19442, -0.18062, -0.17813,
	    -0.18288, -0.20152 },
	/* A7 */ { 0.10628, 0.18186, 0.16803, 0.10434, 0.09612, 0.06007, 0.06191, 0.05487,
	    0.05099, 0.04744, 0.04645 },
	/* A8 */ { 0.9731, 1.83080, 1.55972, 0.4351, 0.5182, 0.5823, 0.52049, 0.78195, 0.92859,
	    1.18569, 1.30026 },
	/* A9 */ { -0.0027, -0.00389, -0.00309, -0.00198, -0.00215, -0.00372, -0.0036, -0.00332,
	    -0.00308, -0.00244, -0.00212 },
	/* A10 */ { 0.01089, 0.01467, 0.03481, 0.04113, 0.03901, 0.04794, 0.04436, 0.04187,
	    0.04111, 0.04124, 0.04343 },
	/* A15 */ { 0, 0, 0, 0, 0, 0.08317, 0.07366, 0.12147, 0.14928, 0.1809, 0.19769 },
	/* A18 */ { -1.4096, -2.46494, -2.15556, -0.92663, -0.95276, -0.70895, -0.7206, -0.95929,
	    -1.1218, -1.38644, -1.5513 },
	/* A19 */ { 0.29136, 0.47305, 1.02992, 1.06392, 0.97757, 1.19737, 1.18119, 1.01562,
	    0.93144, 0.78414, 0.78282 },
	/* A24 */ { 0.02971, 0.05877, 0.05198, 0.02209, 0.02413, 0, 0, 0, 0, 0, 0 },
	/* A27 */ { -0.0015, -0.00356, -0.00303, -0.00105, -0.0014, 0, 0, 0, 0, 0, 0 },
};

/* The coefficients' numbers, A<n>, of sb_table's rows. */
static const int sb_numbers[14] = { 1, 2, 4, 5, 6, 7, 8, 9, 10, 15, 18, 19, 24, 27 };

int
savbrown_table_cell(int number, int row, double *value)
{
	int k;

	if (value == NULL || row < 0 || row >= SB_ROWS)
		return HYDRO_EINVAL;
	for (k = 0; k < 14; k++)
		if (sb_numbers[k] == number) {
			*value = sb_table[k][row];
			return HYDRO_OK;
		}
	return HYDRO_EINVAL;
}

static double
sb_row(int i, double x, double z, double u, double w)
{
	const double a1 = sb_table[0][i], a2 = sb_table[1][i], a4 = sb_table[2][i];
	const double a5 = sb_table[3][i], a6 = sb_table[4][i], a7 = sb_table[5][i];
	const double a8 = sb_table[6][i], a9 = sb_table[7][i], a10 = sb_table[8][i];
	const double a15 = sb_table[9][i], a18 = sb_table[10][i], a19 = sb_table[11][i];
	const double a24 = sb_table[12][i], a27 = sb_table[13][i];

	return a1 + a2 * x + a4 * u + a5 * w + a6 * x * z + a7 * x * u + a8 * x * w +
	    a9 * z * u + a10 * z * w + a15 * w * w + a18 * x * w * w + a19 * z * x * x +
	    a24 * u * w * w + a27 * w * u * u;
}

int
savbrown_r_over_w_100k(double fn_vol, double x, double z, double u, double w, double *r_over_w)
{
	double p, f;
	int i;

	if (r_over_w == NULL || !(fn_vol >= 1.0 - 1e-12 && fn_vol <= 2.0 + 1e-12) ||
	    !isfinite(x) || !isfinite(z) || !isfinite(u) || !isfinite(w))
		return HYDRO_EINVAL;
	p = (fn_vol - 1.0) * 10.0;
	if (p < 0)
		p = 0;
	i = (int)p;
	if (i >= SB_ROWS - 1)
		i = SB_ROWS - 2;
	f = p - i;
	*r_over_w = (1.0 - f) * sb_row(i, x, z, u, w) + f * sb_row(i + 1, x, z, u, w);
	return HYDRO_OK;
}

int
savbrown_wetted_area_estimate(double volume_m3, double lwl_m, double beam_m, double draft_m,
    double *wetted_m2)
{
	double c, bt;

	if (wetted_m2 == NULL || !(volume_m3 > 0) || !(lwl_m > 0) || !(beam_m > 0) ||
	    !(draft_m > 0))
		return HYDRO_EINVAL;
	c = cbrt(volume_m3);
	bt = beam_m / draft_m;
	*wetted_m2 = c * c * 2.262 * sqrt(lwl_m / c) * (1.0 + 0.046 * bt + 0.00287 * bt * bt);
	return HYDRO_OK;
}

int
savbrown_resistance(const struct savbrown_in *in, struct savbrown_out *out)
{
	struct savbrown_out o;
	double c, l100, v, v100, cf, cf100, r100;
	int st = HYDRO_OK, s;

	if (in == NULL || out == NULL || !(in->volume_m3 > 0) || !(in->lwl_m > 0) ||
	    !(in->beam_m > 0) || !(in->entrance_half_angle_deg > 0) ||
	    !(in->transom_area_ratio >= 0 && in->transom_area_ratio <= 1) ||
	    !(in->wetted_area_m2 > 0) || !(in->g_mps2 > 0) || !(in->viscosity_m2ps > 0) ||
	    !isfinite(in->dcf))
		return HYDRO_EINVAL;
	memset(&o, 0, sizeof(o));
	c = cbrt(in->volume_m3);
	o.x = c / in->lwl_m;
	o.z = in->volume_m3 / (in->beam_m * in->beam_m * in->beam_m);
	o.u = sqrt(2.0 * in->entrance_half_angle_deg);
	o.w = in->transom_area_ratio;
	if (savbrown_r_over_w_100k(in->fn_vol, o.x, o.z, o.u, o.w, &r100) != 0)
		return HYDRO_EINVAL;
	/*
	 * A deliberately loose envelope around the regression's data (we could
	 * not verify the published one): flags hulls far from any model.
	 */
	if (o.x < 0.10 || o.x > 0.35)
		snprintf(o.note, sizeof(o.note), "Savitsky-Brown X %.3f", o.x);
	else if (o.z < 0.05 || o.z > 1.0)
		snprintf(o.note, sizeof(o.note), "Savitsky-Brown Z %.3f", o.z);
	else if (in->entrance_half_angle_deg < 2 || in->entrance_half_angle_deg > 40)
		snprintf(o.note, sizeof(o.note), "Savitsky-Brown U (i_e %.1f deg)",
		    in->entrance_half_angle_deg);
	if (o.note[0])
		st = HYDRO_OUT_OF_RANGE;

	/* Same Fn_vol on the hull and on its 100,000 lb geosim in salt water. */
	v = in->fn_vol * sqrt(in->g_mps2 * c);
	l100 = in->lwl_m * cbrt(SB_VOL_100K_M3 / in->volume_m3);
	v100 = v * sqrt(l100 / in->lwl_m);
	s = friction_cf(in->line, v * in->lwl_m / in->viscosity_m2ps, &cf);
	if (s < 0 || friction_cf(in->line, v100 * l100 / SB_NU_SALT_M2PS, &cf100) < 0)
		return HYDRO_EINVAL;
	/* The hull's C_F from outside its line's range is a range note too. */
	if (s == HYDRO_OUT_OF_RANGE && !o.note[0]) {
		snprintf(o.note, sizeof(o.note), "friction Re %.3g",
		    v * in->lwl_m / in->viscosity_m2ps);
		st = HYDRO_OUT_OF_RANGE;
	}
	o.r_over_w_100k = r100;
	o.cf = cf;
	o.cf_100k = cf100;
	o.r_over_w = r100 + (cf + in->dcf - cf100) * 0.5 * (in->wetted_area_m2 / (c * c)) *
	    in->fn_vol * in->fn_vol;
	*out = o;
	return st;
}
