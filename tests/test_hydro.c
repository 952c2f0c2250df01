/*
 * test_hydro.c - the hydrodynamic building blocks against published and
 * independently recomputed reference values (hydrodynamics.md, tags [P]
 * printed, [C] recomputed): ITTC fresh/sea water, ITTC-57 and Schoenherr
 * friction, the Holtrop 1982 example, Savitsky-Brown's table cell by cell
 * against the seed paper's copy, its vectors and their smoothness across
 * the table rows, Savitsky's 1964 worked example in its
 * simple and general cases, the paper's prototype hull only at 14 m/s,
 * whisker spray, Froude scaling and the 2-D extrapolation.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/hydro.h"
#include "model/water.h"

#define DEG (M_PI / 180.0)
/* Imperial units of Savitsky's example. */
#define LBF 4.4482216152605
#define FT 0.3048
#define SLUG_FT3 (14.59390294 / (FT * FT * FT))

static void
assert_rel(double got, double want, double rel, const char *what)
{
	if (!(fabs(got - want) <= rel * fabs(want))) {
		print_error("%s: got %.6g, want %.6g +- %.3g %%\n", what, got, want, rel * 100);
		fail();
	}
}

static void
assert_abs(double got, double want, double tol, const char *what)
{
	if (!(fabs(got - want) <= tol)) {
		print_error("%s: got %.6g, want %.6g +- %.3g\n", what, got, want, tol);
		fail();
	}
}

/* ITTC 7.5-02-01-03 fresh-water table points (hydrodynamics.md section 6). */
static void
test_water_fresh(void **state)
{
	static const double pts[][3] = {
		{ 0, 999.8425, 1.792e-6 }, { 15, 999.1026, 1.1386e-6 }, { 30, 995.6502, 0.801e-6 },
	};
	struct water_props w = { -1, -1 };
	size_t i;

	for (i = 0; i < sizeof(pts) / sizeof(pts[0]); i++) {
		assert_int_equal(water_props_at(WATER_FRESH, pts[i][0], &w), 0);
		/* density to 0.002 kg/m^3 (Tanaka vs IAPWS-95 differ by 1.4e-3 at 30 C) */
		assert_abs(w.density_kgpm3, pts[i][1], 0.002, "fresh density");
		/* viscosity to the table's printed digits: 0.05 % */
		assert_rel(w.viscosity_m2ps, pts[i][2], 5e-4, "fresh viscosity");
	}
	/* Between rows: 20.5 C lies between 998.2067 and 998.0998 (ITTC 998.2071/998.0969). */
	assert_int_equal(water_props_at(WATER_FRESH, 20.5, &w), 0);
	assert_true(w.density_kgpm3 < 998.21 && w.density_kgpm3 > 998.09);
	/* Polynomial cross-check (~0.02 % high on rho, 0.1 % on nu). */
	assert_int_equal(water_props_at(WATER_FRESH, 22.0, &w), 0);
	assert_rel(w.density_kgpm3, 1000.1 + 0.0552 * 22 - 0.0077 * 22 * 22 + 0.00004 * 22 * 22 * 22,
	    4e-4, "fresh density vs polynomial");
	assert_rel(w.viscosity_m2ps, ((0.585e-3 * 10 - 0.03361) * 10 + 1.2350) * 1e-6, 2e-3,
	    "fresh viscosity vs polynomial");
}

static void
test_water_sea_and_range(void **state)
{
	struct water_props w = { 7, 7 };

	/* ITTC sea water at 15 C: 1026.02 kg/m^3, 1.18831e-6 m^2/s (fits within 0.1 %). */
	assert_int_equal(water_props_at(WATER_SEA, 15, &w), 0);
	assert_rel(w.density_kgpm3, 1026.02, 1e-3, "sea density");
	assert_rel(w.viscosity_m2ps, 1.18831e-6, 1e-3, "sea viscosity");
	w.density_kgpm3 = 7;
	assert_int_equal(water_props_at(WATER_FRESH, -1, &w), -1);
	assert_int_equal(water_props_at(WATER_FRESH, 40.5, &w), -1);
	assert_int_equal(water_props_at(WATER_SEA, 31, &w), -1);
	assert_int_equal(water_props_at(WATER_FRESH, NAN, &w), -1);
	assert_int_equal(water_props_at((enum water_kind)7, 15, &w), -1);
	assert_true(w.density_kgpm3 == 7);	/* untouched */
}

/*
 * An independent calculation of what the fresh-water rows say they are
 * (water.c): density by Tanaka et al. (2001, Metrologia 38, 301, eq. 1:
 * a1 -3.983035 C, a2 301.797 C, a3 522528.9 C^2, a4 69.34881 C, a5
 * 999.974950 kg/m^3) and dynamic viscosity by IAPWS 2008 (R12-08, eqs. 11
 * and 12 with Tables 1 and 2: mu0 mu1, 1e-6 Pa s, T* 647.096 K, rho* 322
 * kg/m^3) at that density, divided by it.
 */
static void
water_reference(double t_c, double *rho_kgpm3, double *nu_m2ps)
{
	static const double h0[4] = { 1.67752, 2.20462, 0.6366564, -0.241605 };
	static const double h[6][7] = {
		{ 5.20094e-1, 2.22531e-1, -2.81378e-1, 1.61913e-1, -3.25372e-2, 0, 0 },
		{ 8.50895e-2, 9.99115e-1, -9.06851e-1, 2.57399e-1, 0, 0, 0 },
		{ -1.08374, 1.88797, -7.72479e-1, 0, 0, 0, 0 },
		{ -2.89555e-1, 1.26613, -4.89837e-1, 0, 6.98452e-2, 0, -4.35673e-3 },
		{ 0, 0, -2.57040e-1, 0, 0, 8.72102e-3, 0 },
		{ 0, 1.20573e-1, 0, 0, 0, 0, -5.93264e-4 },
	};
	double rho = 999.974950 * (1 - (t_c - 3.983035) * (t_c - 3.983035) * (t_c + 301.797) /
	    (522528.9 * (t_c + 69.34881)));
	double tb = (t_c + 273.15) / 647.096, rb = rho / 322.0, d0 = 0, s = 0;
	int i, j;

	for (i = 0; i < 4; i++)
		d0 += h0[i] / pow(tb, i);
	for (i = 0; i < 6; i++)
		for (j = 0; j < 7; j++)
			s += h[i][j] * pow(1 / tb - 1, i) * pow(rb - 1, j);
	*rho_kgpm3 = rho;
	*nu_m2ps = 100 * sqrt(tb) / d0 * exp(rb * s) * 1e-6 / rho;
}

/*
 * Every row of the fresh-water table against that calculation to the
 * table's own rounding (4 decimals of kg/m^3: 1e-4; 6 digits of nu: 2e-5
 * relative), and every 0.1 C between rows to the interpolation error
 * water.c states (0.0025 kg/m^3, 0.025 % in viscosity), 40 C included.
 */
static void
test_water_fresh_rows(void **state)
{
	struct water_props w;
	double rho, nu;
	int k;

	(void)state;
	for (k = 0; k <= 400; k++) {
		double t = 0.1 * k;
		int row = k % 10 == 0;

		assert_int_equal(water_props_at(WATER_FRESH, t, &w), 0);
		water_reference(t, &rho, &nu);
		if (fabs(w.density_kgpm3 - rho) > (row ? 1e-4 : 0.0025) ||
		    fabs(w.viscosity_m2ps / nu - 1) > (row ? 2e-5 : 2.5e-4))
			fail_msg("%.1f C: %.4f kg/m^3 %.6g m^2/s, reference %.4f %.6g", t,
			    w.density_kgpm3, w.viscosity_m2ps, rho, nu);
	}
}

/*
 * The sea-water fits as hydrodynamics.md section 6 prints them, by hand
 * at 25 C: rho = 1028.14 - 0.0735 x 25 - 0.00469 x 625 = 1023.37125;
 * nu = ((0.659e-3 x 24 - 0.05076) x 24 + 1.7688) 1e-6 = 0.930144e-6; and
 * at 5 C: 1028.14 - 0.3675 - 0.11725 = 1027.65525, ((0.002636 - 0.05076) x 4
 * + 1.7688) 1e-6 = 1.576304e-6.  To rounding (1e-12): the test of 15 C
 * against ITTC's table checks the fit, this one the coefficients.
 */
static void
test_water_sea_formula(void **state)
{
	struct water_props w;

	(void)state;
	assert_int_equal(water_props_at(WATER_SEA, 25, &w), 0);
	assert_rel(w.density_kgpm3, 1023.37125, 1e-12, "sea density 25 C");
	assert_rel(w.viscosity_m2ps, 0.930144e-6, 1e-12, "sea viscosity 25 C");
	assert_int_equal(water_props_at(WATER_SEA, 5, &w), 0);
	assert_rel(w.density_kgpm3, 1027.65525, 1e-12, "sea density 5 C");
	assert_rel(w.viscosity_m2ps, 1.576304e-6, 1e-12, "sea viscosity 5 C");
}

/* Holtrop & Mennen 1982 example (hydrodynamics.md section 2, [P][C]). */
static void
test_holtrop_example(void **state)
{
	struct holtrop_hull h = { 205, 32, 10, 37500, 0.5833, -0.75, 10 };
	struct holtrop_friction_out f;
	double k;
	double v = 25 * 1852.0 / 3600.0;

	assert_true(holtrop_friction(v, 205, 7381.45, 1025, 1.18831e-6, FRICTION_ITTC57, 0, 1.0,
	    &f) >= 0);
	assert_rel(f.re, 2.2187e9, 5e-4, "Re");
	assert_rel(f.cf, 0.001390, 5e-3, "C_F");
	assert_rel(f.rf_n, 869.6e3, 5e-3, "R_F");
	assert_int_equal(holtrop_form_factor(&h, &k), HYDRO_OK);
	assert_rel(k, 1.156, 5e-3, "1+k1");
	h.cp = 1.2;
	assert_int_equal(holtrop_form_factor(&h, &k), HYDRO_EINVAL);
	assert_true(holtrop_friction(-1, 205, 7381.45, 1025, 1.18831e-6, FRICTION_ITTC57, 0, 1.0,
	    &f) < 0);
}

static void
test_friction_lines(void **state)
{
	double c, d;

	/* ITTC-57 at Re 1e7: 0.075 / 25 = 0.003 exactly. */
	assert_int_equal(friction_cf(FRICTION_ITTC57, 1e7, &c), HYDRO_OK);
	assert_rel(c, 0.003, 1e-12, "ITTC-57 1e7");
	/* Schoenherr at Re 1e7 is 0.002934 (Schoenherr's table), and satisfies its equation. */
	assert_int_equal(friction_cf(FRICTION_SCHOENHERR, 1e7, &c), HYDRO_OK);
	assert_rel(c, 0.002934, 2e-3, "Schoenherr 1e7");
	assert_abs(0.242 / sqrt(c), log10(1e7 * c), 1e-9, "Schoenherr equation");
	assert_int_equal(friction_cf(FRICTION_ITTC57, 5e4, &c), HYDRO_OUT_OF_RANGE);
	/* the lines' range is Re 1e5 .. 1e10 (hydro.h): a ship at 5e9 inside, 2e10 past it */
	assert_int_equal(friction_cf(FRICTION_ITTC57, 5e9, &c), HYDRO_OK);
	assert_int_equal(friction_cf(FRICTION_SCHOENHERR, 5e9, &c), HYDRO_OK);
	assert_int_equal(friction_cf(FRICTION_ITTC57, 2e10, &c), HYDRO_OUT_OF_RANGE);
	assert_int_equal(friction_cf(FRICTION_ITTC57, 2e5, &c), HYDRO_OK);
	assert_int_equal(friction_cf(FRICTION_ITTC57, 10, &c), HYDRO_EINVAL);
	assert_int_equal(friction_cf(FRICTION_ITTC57, NAN, &c), HYDRO_EINVAL);
	/* ITTC-78 roughness of a 100 m ship at Re 1e9, k_s 150 um:
	 * 0.044 (1.1447e-2 - 1e-2) + 1.25e-4 = 1.887e-4 (hand calculation). */
	assert_int_equal(friction_ittc78_dcf(100, 1e9, 150e-6, &d), HYDRO_OK);
	assert_rel(d, 0.044 * (cbrt(1.5e-6) - 10 * pow(1e9, -1.0 / 3)) + 0.000125, 1e-12, "dCF");
	assert_rel(d, 1.887e-4, 2e-3, "dCF value");
	assert_int_equal(friction_ittc78_ca(1e9, &d), HYDRO_OK);
	assert_rel(d, 0.28e-3, 1e-9, "C_A");
}

/* Savitsky-Brown reference vectors [C]: X 0.20, Z 0.20, i_e 20 deg, W 0.7. */
static void
test_savbrown_vectors(void **state)
{
	double r, u = sqrt(40.0);

	/* to the four decimals the vectors are given with: half a unit of the last, 5e-5 */
	assert_int_equal(savbrown_r_over_w_100k(1.5, 0.2, 0.2, u, 0.7, &r), HYDRO_OK);
	assert_abs(r, 0.0900, 5e-5, "R/Delta Fn 1.5");
	assert_int_equal(savbrown_r_over_w_100k(1.9, 0.2, 0.2, u, 0.7, &r), HYDRO_OK);
	assert_abs(r, 0.1059, 5e-5, "R/Delta Fn 1.9");
	assert_int_equal(savbrown_r_over_w_100k(2.0, 0.2, 0.2, u, 0.7, &r), HYDRO_OK);
	assert_abs(r, 0.1086, 5e-5, "R/Delta Fn 2.0");
	assert_int_equal(savbrown_r_over_w_100k(2.05, 0.2, 0.2, u, 0.7, &r), HYDRO_EINVAL);
	assert_int_equal(savbrown_r_over_w_100k(0.95, 0.2, 0.2, u, 0.7, &r), HYDRO_EINVAL);
}

/*
 * Every cell of the code's Table 1 against the paper's own copy, parsed
 * from $SHARED/seed/000_7653c77ac8c9ca28.txt (the seed paper's text: the
 * rows "A1 ..." to "A27 ..." after "Table 1 Ai constant coefficients",
 * 11 cells each, Fn_vol 1.0 .. 2.0 on its "Fnr" line).  Equal as printed:
 * each token read by strtod against the cell, exactly (two decimal
 * literals of the same digits are the same double), so that a cell off by
 * 0.3 % (the mutation audit's B17) or a digit fails.  The cells the code
 * decided differently (hydrodynamics.md section 3's errata, the reasons
 * beside the table in savbrown.c) are listed with the paper's printed
 * value and the value chosen; the test holds the paper to the printed one
 * (so a list entry is a real difference) and the code to the chosen one.
 * The paper's other disputed cells (A1 1.4, A4 1.3, A18 1.1 against
 * FREE!ship; A15 2.0 against Hullform) are kept as printed, so they are
 * checked as such.  Skipped only where the file is absent.
 */
static void
test_savbrown_table_as_printed(void **state)
{
	static const struct {
		int a, row;
		double printed, chosen;
		const char *why;
	} chosen[] = {
		{ 1, 5, 0.030163, 0.03163,
		    "a stray 0: the row runs 0.03013, ?, 0.03194 (FREE!ship)" },
		{ 6, 10, 0.20152, -0.20152,
		    "sign: every neighbour negative, Fn 2.0 off the 1.7-1.9 trend" },
		{ 7, 5, 0.06997, 0.06007,
		    "R/Delta spikes to 0.102 at Fn 1.5 (FREE!ship 0.06007)" },
		{ 8, 1, 0.8308, 1.83080,
		    "a dropped digit: R/Delta negative at Fn 1.1 (FREE!ship)" },
	};
	static const int numbers[] = { 1, 2, 4, 5, 6, 7, 8, 9, 10, 15, 18, 19, 24, 27 };
	const char *shared = getenv("SHARED");
	char path[512], line[1024];
	int rows = 0, in_table = 0, lineno = 0, used[4] = { 0 };
	size_t k;
	FILE *fp;

	(void)state;
	snprintf(path, sizeof path, "%s/seed/000_7653c77ac8c9ca28.txt",
	    shared != NULL && shared[0] != '\0' ? shared : "../shared");
	if ((fp = fopen(path, "r")) == NULL) {
		print_message("%s: %s: the paper's Table 1 is not there, skipped\n", path,
		    strerror(errno));
		skip();
		return;
	}
	while (fgets(line, sizeof line, fp) != NULL && rows < 14) {
		char *p = line, *end;
		double cell[11];
		long a;
		int n = 0, i;

		lineno++;
		if (strncmp(line, "Table 1 Ai constant coefficients", 32) == 0) {
			in_table = 1;
			continue;
		}
		if (!in_table)
			continue;
		if (strncmp(line, "Fnr ", 4) == 0) {
			/* the columns: Fn_vol 1, 1.1, ... 2 */
			for (p = line + 4; n < 12; n++, p = end) {
				double fn = strtod(p, &end);

				if (end == p)
					break;
				assert_true(fabs(fn - (1.0 + 0.1 * n)) < 1e-12);
			}
			assert_int_equal(n, 11);
			continue;
		}
		if (line[0] != 'A' || line[1] < '0' || line[1] > '9')
			continue;
		a = strtol(line + 1, &end, 10);
		for (p = end; n < 12; n++, p = end) {
			double c = strtod(p, &end);

			if (end == p)
				break;
			if (n < 11)
				cell[n] = c;
		}
		if (n != 11)
			fail_msg("%s:%d: A%ld has %d cells, not 11", path, lineno, a, n);
		if ((int)a != numbers[rows])
			fail_msg("%s:%d: A%ld where A%d was expected", path, lineno, a,
			    numbers[rows]);
		for (i = 0; i < 11; i++) {
			double want = cell[i], got;
			const char *why = "as the paper prints it";

			for (k = 0; k < sizeof(chosen) / sizeof(chosen[0]); k++)
				if (chosen[k].a == a && chosen[k].row == i) {
					if (cell[i] != chosen[k].printed)
						fail_msg("%s:%d: A%ld at Fn %.1f printed %.10g, "
						    "the list says %.10g", path, lineno, a,
						    1.0 + 0.1 * i, cell[i], chosen[k].printed);
					want = chosen[k].chosen;
					why = chosen[k].why;
					used[k] = 1;
				}
			assert_int_equal(savbrown_table_cell((int)a, i, &got), HYDRO_OK);
			if (got != want)
				fail_msg("A%ld at Fn %.1f: the code has %.10g, expected %.10g "
				    "(%s)", a, 1.0 + 0.1 * i, got, want, why);
		}
		rows++;
	}
	fclose(fp);
	assert_int_equal(rows, 14);
	for (k = 0; k < sizeof(chosen) / sizeof(chosen[0]); k++)
		assert_true(used[k]);
	/* the accessor's refusals */
	{
		double v = 7;

		assert_int_equal(savbrown_table_cell(3, 0, &v), HYDRO_EINVAL);
		assert_int_equal(savbrown_table_cell(1, 11, &v), HYDRO_EINVAL);
		assert_int_equal(savbrown_table_cell(1, -1, &v), HYDRO_EINVAL);
		assert_true(v == 7);
	}
}

/*
 * Smoothness across the rows: for hulls across the data, R/Delta at each
 * interior row from 1.2 to 1.9 is within 0.01 of the mean of its
 * neighbours, and at 2.0 within 0.01 of the linear extrapolation from 1.8
 * and 1.9.  The printed errata each break this (A6(2.0) = +0.20152 by
 * 0.016 at X = Z = 0.2; A7(1.5) = 0.06997 by 0.011; A8(1.1) = 0.8308 makes
 * R/Delta negative), so the test tells the corrected table from the printed.
 */
static void
test_savbrown_smooth(void **state)
{
	static const double hulls[][4] = {
		{ 0.20, 0.20, 20, 0.7 }, { 0.186, 0.466, 20, 0.7 }, { 0.15, 0.3, 15, 0.5 },
		{ 0.25, 0.6, 25, 0.9 }, { 0.17, 0.35, 10, 0.6 },
	};
	size_t k;
	int i;

	for (k = 0; k < sizeof(hulls) / sizeof(hulls[0]); k++) {
		double r[11], u = sqrt(2 * hulls[k][2]);

		for (i = 0; i <= 10; i++) {
			assert_int_equal(savbrown_r_over_w_100k(1.0 + 0.1 * i, hulls[k][0], hulls[k][1],
			    u, hulls[k][3], &r[i]), HYDRO_OK);
			assert_true(r[i] > 0);
		}
		for (i = 2; i <= 9; i++)
			assert_abs(r[i], 0.5 * (r[i - 1] + r[i + 1]), 0.01, "row smoothness");
		assert_abs(r[10], 2 * r[9] - r[8], 0.01, "Fn 2.0 against the 1.8-1.9 trend");
	}
}

static void
test_savbrown_size_correction(void **state)
{
	/* A hull of exactly 100,000 lb in salt water needs no correction. */
	struct savbrown_in in = { 1.5, 44.24, 0, 0, 20, 0.7, 0, 9.81, 1.19e-6, FRICTION_ITTC57, 0 };
	struct savbrown_out o;

	in.lwl_m = cbrt(44.24) / 0.2;
	in.beam_m = cbrt(44.24 / 0.2);
	assert_int_equal(savbrown_wetted_area_estimate(44.24, in.lwl_m, in.beam_m, 1.5,
	    &in.wetted_area_m2), HYDRO_OK);
	/*
	 * The static wetted-area estimate of hydrodynamics.md section 3 for the
	 * prototype (vol 6.439 m^3, L_WL 9.9 m, B 2.4 m, T 0.55 m), evaluated
	 * apart (Python, double precision): 22.672175064 m^2.
	 */
	{
		double sw;

		assert_int_equal(savbrown_wetted_area_estimate(6.439, 9.9, 2.4, 0.55, &sw), HYDRO_OK);
		assert_rel(sw, 22.672175064, 1e-10, "wetted area estimate");
	}
	assert_true(savbrown_resistance(&in, &o) >= 0);
	assert_rel(o.x, 0.2, 1e-9, "X");
	assert_rel(o.z, 0.2, 1e-9, "Z");
	assert_rel(o.r_over_w, o.r_over_w_100k, 1e-9, "no correction at 100,000 lb");
	assert_rel(o.r_over_w_100k, 0.0900, 0.01, "R/Delta Fn 1.5");
	/* A small hull (1/15.28 of the AAMV) has more friction: R/Delta up. */
	in.volume_m3 = 6.439 / 3567.5;
	in.lwl_m = 9.9 / 15.28;
	in.beam_m = 2.4 / 15.28;
	in.wetted_area_m2 = 21.0 / (15.28 * 15.28);
	in.viscosity_m2ps = 1.1386e-6;
	assert_true(savbrown_resistance(&in, &o) >= 0);
	assert_true(o.cf > o.cf_100k);
	assert_true(o.r_over_w > o.r_over_w_100k);
	/*
	 * The correction by hand (hydrodynamics.md section 3), with a Delta C_F
	 * of 0.0004: V = Fn_vol sqrt(g vol^(1/3)), the geosim's L_100k = L
	 * (44.24 / vol)^(1/3) and V_100k = V sqrt(L_100k / L) in salt water
	 * (1.19e-6 m^2/s), both C_F by ITTC-57 written out; R/Delta =
	 * (R/Delta)_100k + (C_F + Delta C_F - C_F,100k) 0.5 S / vol^(2/3)
	 * Fn_vol^2.  To rounding (1e-12).
	 */
	in.dcf = 0.0004;
	assert_true(savbrown_resistance(&in, &o) >= 0);
	{
		double c = cbrt(in.volume_m3), v = 1.5 * sqrt(9.81 * c);
		double l100 = in.lwl_m * cbrt(44.24 / in.volume_m3), v100 = v * sqrt(l100 / in.lwl_m);
		double cf = 0.075 / pow(log10(v * in.lwl_m / 1.1386e-6) - 2, 2);
		double cf100 = 0.075 / pow(log10(v100 * l100 / 1.19e-6) - 2, 2);

		assert_rel(o.cf, cf, 1e-12, "C_F of the hull");
		assert_rel(o.cf_100k, cf100, 1e-12, "C_F of the 100,000 lb geosim");
		assert_rel(o.r_over_w, o.r_over_w_100k + (cf + 0.0004 - cf100) * 0.5 *
		    in.wetted_area_m2 / (c * c) * 1.5 * 1.5, 1e-12, "size correction");
	}
	in.dcf = 0;
	/*
	 * That hull at 1:15.28 has Re_L 9.3e5 at Fn_vol 1.5: in the line's range.
	 * At 1:60 (L_WL 0.165 m) and Fn_vol 1.2 the speed is 1.2 sqrt(g vol^(1/3))
	 * = 0.66 m/s and Re_L = 0.66 x 0.165 / 1.1386e-6 = 9.6e4, below
	 * ITTC-57's 1e5: the point is computed but out of range, and says why.
	 */
	assert_true(o.note[0] == '\0' || strstr(o.note, "friction") == NULL);
	in.fn_vol = 1.2;
	in.volume_m3 = 6.439 / (60.0 * 60.0 * 60.0);
	in.lwl_m = 9.9 / 60;
	in.beam_m = 2.4 / 60;
	in.wetted_area_m2 = 21.0 / 3600;
	assert_int_equal(savbrown_resistance(&in, &o), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(o.note, "friction Re 9.5"));	/* 9.59e+04 */
	in.fn_vol = 2.5;
	assert_int_equal(savbrown_resistance(&in, &o), HYDRO_EINVAL);
}

static void
savitsky_example(struct savitsky_hull *h, struct savitsky_flow *f, int simple,
    enum friction_line line)
{
	/* Savitsky 1964 worked example: 60,000 lb, 67.5 ft/s, b 14 ft, beta 10 deg, LCG 29 ft. */
	struct savitsky_hull hh = { 14 * FT, 10 * DEG, 29 * FT, 2 * FT, 4 * DEG, 0.5 * FT, simple };
	struct savitsky_flow ff = { 67.5 * FT, 1.94 * SLUG_FT3, 1e-5 * FT * FT, 32.2 * FT, line,
		0.0004 };

	*h = hh;
	*f = ff;
}

/*
 * The lift rows of the example reproduce with rho 1.94 slug/ft^3 and its
 * friction rows with 2.00 (hydrodynamics.md): we solve with 1.94 and scale
 * D_f by 2.00/1.94 (D_f is linear in rho at fixed lambda and Re) to compare
 * with the [C] values.  In the simple case trim does not depend on D_f; in
 * the general case the 3 % changes tau by about 0.001 deg.
 */
static void
test_savitsky_simple(void **state)
{
	struct savitsky_hull h;
	struct savitsky_flow f;
	struct savitsky_solution s;
	double delta = 60000 * LBF, df, d;

	savitsky_example(&h, &f, 1, FRICTION_SCHOENHERR);
	assert_true(savitsky_solve(&h, &f, delta, 0.5 * DEG, 15 * DEG, 1e-8, 100, &s) >= 0);
	df = s.att.friction_n * 2.00 / 1.94;
	d = delta * tan(s.att.trim_rad) + df / cos(s.att.trim_rad);
	assert_abs(s.att.trim_rad / DEG, 2.272, 0.05, "tau simple");
	assert_rel(s.att.lambda, 3.426, 0.01, "lambda simple");
	assert_rel(df / LBF, 6630, 0.01, "D_f simple");
	assert_rel(d / LBF, 9016, 0.01, "D simple");
	/* the answer's drag is Savitsky's D = Delta tan tau + D_f / cos tau (section 4), to rounding */
	assert_rel(s.bal.drag_n, delta * tan(s.att.trim_rad) + s.att.friction_n / cos(s.att.trim_rad),
	    1e-12, "D = Delta tan tau + D_f / cos tau");
	/* centre of pressure at the CG is the simple case's condition */
	assert_rel(s.att.lp_m, 29 * FT, 1e-4, "l_p = LCG");
	/* ITTC-57 instead of Schoenherr [C]: tau 2.272 deg, D 9,025 lb */
	savitsky_example(&h, &f, 1, FRICTION_ITTC57);
	assert_true(savitsky_solve(&h, &f, delta, 0.5 * DEG, 15 * DEG, 1e-8, 100, &s) >= 0);
	df = s.att.friction_n * 2.00 / 1.94;
	d = delta * tan(s.att.trim_rad) + df / cos(s.att.trim_rad);
	assert_abs(s.att.trim_rad / DEG, 2.272, 0.05, "tau ITTC-57");
	assert_rel(d / LBF, 9025, 0.01, "D ITTC-57");
}

static void
test_savitsky_general(void **state)
{
	struct savitsky_hull h;
	struct savitsky_flow f;
	struct savitsky_solution s;
	struct savitsky_attitude a;
	struct savitsky_balance b;
	double delta = 60000 * LBF, df, d, t, lambda;
	static const double resid[3][2] = { { 2, -130.6e3 }, { 3, 327.0e3 }, { 4, 695.6e3 } };
	int i;

	savitsky_example(&h, &f, 0, FRICTION_SCHOENHERR);
	assert_true(savitsky_solve(&h, &f, delta, 0.5 * DEG, 15 * DEG, 1e-8, 100, &s) >= 0);
	df = s.att.friction_n * 2.00 / 1.94;
	d = delta * tan(s.att.trim_rad) + df / cos(s.att.trim_rad);
	t = (delta * sin(s.att.trim_rad) + df) / cos(4 * DEG);
	assert_abs(s.att.trim_rad / DEG, 2.263, 0.05, "tau general");
	assert_rel(s.att.lambda, 3.440, 0.01, "lambda general");
	assert_rel(d / LBF, 9030, 0.01, "D general");
	assert_rel(t / LBF, 9045, 0.01, "T general");
	/*
	 * The moment residual at 2, 3, 4 deg [C] (bow-down positive there; ours
	 * is bow-up positive, so the sign flips), within 2 % (friction density).
	 */
	for (i = 0; i < 3; i++) {
		double tau = resid[i][0] * DEG;

		assert_int_equal(savitsky_lambda_for_load(&h, &f, tau, delta, &lambda), HYDRO_OK);
		assert_true(savitsky_attitude_at(&h, &f, tau, lambda, &a) >= 0);
		a.friction_n *= 2.00 / 1.94;
		savitsky_balance_at(&h, &a, delta, 0, 0, &b);
		assert_rel(-b.moment_nm / (LBF * FT), resid[i][1], 0.02, "moment residual");
	}
	/* No equilibrium inside a bracket that misses it: an error, not a guess. */
	s.iterations = -7;
	assert_int_equal(savitsky_solve(&h, &f, delta, 5 * DEG, 15 * DEG, 1e-8, 100, &s),
	    HYDRO_EINVAL);
	assert_int_equal(s.iterations, -7);
}

/* The paper's prototype, hull only, at 14 m/s [C] (hydrodynamics.md section 4). */
static void
test_prototype_hull_14(void **state)
{
	struct savitsky_hull h = { 2.4, 18 * DEG, 3.7, 0.8, 0, 0, 0 };
	struct savitsky_flow f = { 14, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_solution s;
	struct spray_out sp;

	assert_int_equal(savitsky_solve(&h, &f, 6600 * 9.81, 0.5 * DEG, 15 * DEG, 1e-8, 100, &s),
	    HYDRO_OK);
	assert_rel(s.att.trim_rad / DEG, 5.19, 0.01, "tau");
	assert_rel(s.att.lambda, 2.39, 0.01, "lambda");
	assert_rel(s.bal.drag_n, 8962, 0.01, "R_T");
	assert_int_equal(spray_whisker(14, 2.4, 18 * DEG, s.att.trim_rad, 1025, 1.19e-6, &sp),
	    HYDRO_OK);
	assert_rel(sp.drag_n, 328, 0.01, "whisker spray");
}

static void
test_savitsky_ranges(void **state)
{
	struct savitsky_hull h = { 2.4, 18 * DEG, 3.7, 0.8, 0, 0, 0 };
	struct savitsky_flow f = { 14, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_attitude a;

	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 2.0, &a), HYDRO_OK);
	assert_int_equal(savitsky_attitude_at(&h, &f, 1 * DEG, 2.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "tau"));
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 5.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "lambda"));
	f.speed_mps = 2.0;	/* C_V 0.41 */
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 2.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "C_V"));
	/*
	 * Savitsky's fitted ranges at their edges (0.60 <= C_V <= 13, 2 <= tau
	 * <= 15 deg, lambda <= 4; hydrodynamics.md section 4): just past each
	 * is out of range, just inside is not (C_V = V / sqrt(g b), sqrt(9.81 x
	 * 2.4) = 4.8522 m/s).
	 */
	f.speed_mps = 0.595 * sqrt(9.81 * 2.4);
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 2.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "C_V 0.59"));
	f.speed_mps = 0.605 * sqrt(9.81 * 2.4);
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 2.0, &a), HYDRO_OK);
	f.speed_mps = 14;
	assert_int_equal(savitsky_attitude_at(&h, &f, 15.1 * DEG, 2.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "tau 15.10"));
	assert_int_equal(savitsky_attitude_at(&h, &f, 14.9 * DEG, 2.0, &a), HYDRO_OK);
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 4.05, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "lambda 4.05"));
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 3.95, &a), HYDRO_OK);
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 0.3, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "chines dry"));
	assert_int_equal(savitsky_attitude_at(&h, &f, 0, 2.0, &a), HYDRO_EINVAL);
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, -1, &a), HYDRO_EINVAL);
	f.speed_mps = NAN;
	assert_int_equal(savitsky_attitude_at(&h, &f, 5 * DEG, 2.0, &a), HYDRO_EINVAL);
	/*
	 * A 1:60 hull (b 0.04 m) at 1 m/s, tau 4 deg, lambda 2: C_V 1.60, chines
	 * wet (2 lambda b 0.16 m > (b/pi) tan(beta)/tan(tau) 0.059 m), inside
	 * every fitted range but the bottom's Re, V_1 lambda b / nu ~ 0.97 x 0.08 /
	 * 1.14e-6 = 6.8e4, below ITTC-57's 1e5: the friction line's own status.
	 */
	h.beam_m = 0.04;
	f.speed_mps = 1.0;
	f.density_kgpm3 = 999.1;
	f.viscosity_m2ps = 1.1386e-6;
	assert_int_equal(savitsky_attitude_at(&h, &f, 4 * DEG, 2.0, &a), HYDRO_OUT_OF_RANGE);
	assert_non_null(strstr(a.note, "friction Re"));
	assert_true(a.re > 6e4 && a.re < 7.5e4);
	f.speed_mps = 2.0;	/* Re 1.4e5, C_V 3.2: in range */
	assert_int_equal(savitsky_attitude_at(&h, &f, 4 * DEG, 2.0, &a), HYDRO_OK);
}

/* Lift and keel depth go to zero continuously with lambda (the take-off limit). */
static void
test_savitsky_low_load_continuity(void **state)
{
	struct savitsky_hull h = { 2.4, 18 * DEG, 3.7, 0.8, 0, 0, 0 };
	struct savitsky_flow f = { 35, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_attitude a0, a1;
	double lam, prev = -1;
	int i;

	for (i = 0; i <= 200; i++) {
		lam = 0.005 * i;
		assert_true(savitsky_attitude_at(&h, &f, 4 * DEG, lam, &a1) >= 0);
		assert_true(a1.lift_n >= prev);		/* monotone */
		prev = a1.lift_n;
	}
	/* no jump at the origin: the lift of a vanishing wetted length vanishes */
	assert_true(savitsky_attitude_at(&h, &f, 4 * DEG, 1e-8, &a0) >= 0);
	assert_true(a0.lift_n < 1e-3 * 6600 * 9.81 && a0.keel_depth_m < 1e-6);
	assert_true(savitsky_attitude_at(&h, &f, 4 * DEG, 0, &a1) >= 0);
	assert_true(a1.lift_n == 0 && a1.keel_depth_m == 0 && a1.friction_n == 0);
	/* and the inverse: lambda for a load recovers the load */
	assert_int_equal(savitsky_lambda_for_load(&h, &f, 4 * DEG, 2000, &lam), HYDRO_OK);
	assert_true(savitsky_attitude_at(&h, &f, 4 * DEG, lam, &a1) >= 0);
	assert_rel(a1.lift_n, 2000, 1e-9, "load inverse (deadrise extension)");
	assert_int_equal(savitsky_lambda_for_load(&h, &f, 4 * DEG, 40000, &lam), HYDRO_OK);
	assert_true(savitsky_attitude_at(&h, &f, 4 * DEG, lam, &a1) >= 0);
	assert_rel(a1.lift_n, 40000, 1e-9, "load inverse");
}

/*
 * The prepared-trim entry points (what the AAMV solver calls) give the
 * very bits of the plain ones, and the load inverse is exact to near
 * rounding over the whole range the solver visits: trims 0.2-25 deg,
 * loads from 1e-4 W to 2 W, speeds 3-60 m/s, both sides of the deadrise
 * extension's joint.  Newton in lambda_of / cl0_of stops once a step is
 * below 1e-8 (quadratic convergence leaves ~1e-16); the check is 1e-12,
 * far above that and far below any tolerance of the solver (1e-5 W).
 */
static void
test_savitsky_prepared_trim(void **state)
{
	struct savitsky_hull h = { 2.4, 18 * DEG, 3.7, 0.8, 2 * DEG, -0.75, 0 };
	struct savitsky_flow f = { 20, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	static const double trims_deg[] = { 0.2, 0.7, 2, 5.4, 11, 25 };
	static const double speeds[] = { 3, 12, 35, 60 };
	static const double loads[] = { 1e-4, 1e-2, 0.1, 0.5, 1, 2 };
	struct savitsky_trim t;
	struct savitsky_attitude a, b;
	struct savitsky_balance ba, bb;
	double w = 6600 * 9.81, l1, l2;
	int i, j, k, nhint = 0;

	(void)state;
	assert_int_equal(savitsky_trim_prepare(&h, 0, &t), HYDRO_EINVAL);
	assert_int_equal(savitsky_trim_prepare(&h, 30 * DEG, &t), HYDRO_EINVAL);
	for (i = 0; i < (int)(sizeof trims_deg / sizeof trims_deg[0]); i++) {
		struct savitsky_trim r, other;
		struct spray_out s1, s2;

		assert_int_equal(savitsky_trim_prepare(&h, trims_deg[i] * DEG, &t), HYDRO_OK);
		/* another trim's terms re-trimmed: the same bits, in place or not */
		assert_int_equal(savitsky_trim_prepare(&h, 3.3 * DEG, &other), HYDRO_OK);
		assert_int_equal(savitsky_trim_retrim(&other, trims_deg[i] * DEG, &r), HYDRO_OK);
		assert_memory_equal(&r, &t, sizeof t);
		assert_int_equal(savitsky_trim_retrim(&other, trims_deg[i] * DEG, &other), HYDRO_OK);
		assert_memory_equal(&other, &t, sizeof t);
		assert_int_equal(savitsky_trim_retrim(&other, 30 * DEG, &r), HYDRO_EINVAL);
		/* the spray at the prepared trim: the same bits as from the angles */
		{
			int rs = spray_whisker(20, 2.4, 18 * DEG, t.trim_rad, 1025, 1.19e-6, &s1);

			assert_int_equal(spray_whisker_at_trim(20, 2.4, &t, 1025, 1.19e-6, &s2), rs);
			if (rs == HYDRO_OK)
				assert_memory_equal(&s1, &s2, sizeof s1);
		}
		for (j = 0; j < (int)(sizeof speeds / sizeof speeds[0]); j++) {
			f.speed_mps = speeds[j];
			for (k = 0; k < (int)(sizeof loads / sizeof loads[0]); k++) {
				assert_int_equal(savitsky_lambda_for_load(&h, &f, t.trim_rad,
				    loads[k] * w, &l1), HYDRO_OK);
				assert_int_equal(savitsky_lambda_for_load_at_trim(&h, &f, &t,
				    loads[k] * w, &l2), HYDRO_OK);
				assert_true(l1 == l2);
				/*
				 * Started from answers elsewhere (a load 100 times
				 * smaller or larger, one 0.1 % off either way, and a
				 * lambda 7 times too long): the same root to 1e-12; a
				 * zero hint is the cold start, bit for bit.
				 */
				{
					struct savitsky_load_hint hz = { .s = 0 }, hs[4];
					double lh, far[4] = { 1e-2, 1e2, 0.999, 1.001 };
					int m;

					assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t,
					    loads[k] * w, &hz, &lh), HYDRO_OK);
					assert_true(lh == l1);
					for (m = 0; m < 4; m++) {
						memset(&hs[m], 0, sizeof hs[m]);	/* zeroed, as the contract asks */
						assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t,
						    far[m] * loads[k] * w, &hs[m], &lh), HYDRO_OK);
						assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t,
						    loads[k] * w, &hs[m], &lh), HYDRO_OK);
						assert_rel(lh, l1, 1e-12, "hinted load inverse");
					}
					hs[0] = hz;	/* a hint from another trim */
					hs[0].s *= 7;
					assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t,
					    loads[k] * w, &hs[0], &lh), HYDRO_OK);
					assert_rel(lh, l1, 1e-12, "hinted load inverse, far start");
				}
				assert_true(savitsky_attitude_at(&h, &f, t.trim_rad, l1, &a) >= 0);
				assert_true(savitsky_attitude_at_trim(&h, &f, &t, l1, &b) >= 0);
				assert_rel(a.lift_n, loads[k] * w, 1e-12, "load inverse");
				assert_true(a.lift_n == b.lift_n && a.lp_m == b.lp_m &&
				    a.friction_n == b.friction_n && a.keel_depth_m == b.keel_depth_m &&
				    a.keel_wet_m == b.keel_wet_m && a.status == b.status);
				/*
				 * At the hinted inversion's answer the deadrise term
				 * comes from its C_L0^0.2: the plain call's lift to
				 * 1e-14 (the two C_L0 differ by rounding only);
				 * anywhere else the plain call, bit for bit.
				 */
				{
					struct savitsky_load_hint hh = { .s = 0 };
					struct savitsky_attitude c, d;
					double lh;

					assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t,
					    loads[k] * w, &hh, &lh), HYDRO_OK);
					assert_true(hh.lambda == lh && hh.trim_rad == t.trim_rad);
					nhint += hh.cl0_06 > 0;
					assert_true(savitsky_attitude_at_hint(&h, &f, &t, lh, &hh, &c) >= 0);
					assert_true(savitsky_attitude_at_trim(&h, &f, &t, lh, &d) >= 0);
					assert_rel(c.lift_n, d.lift_n, 1e-14, "lift, hinted attitude");
					assert_true(c.lp_m == d.lp_m && c.status == d.status &&
					    c.friction_n == d.friction_n);
					assert_true(savitsky_attitude_at_hint(&h, &f, &t, 1.01 * lh, &hh,
					    &c) >= 0);
					assert_true(savitsky_attitude_at_trim(&h, &f, &t, 1.01 * lh, &d) >= 0);
					assert_memory_equal(&c, &d, sizeof c);
				}
				savitsky_balance_at(&h, &a, loads[k] * w, 1234, 5678, &ba);
				savitsky_balance_at_trim(&h, &t, &b, loads[k] * w, 1234, 5678, &bb);
				assert_true(ba.moment_nm == bb.moment_nm && ba.normal_n == bb.normal_n &&
				    ba.thrust_n == bb.thrust_n && ba.drag_n == bb.drag_n);
			}
		}
	}
	assert_true(nhint > 0);		/* the deadrise term was taken from a hint */
}

/*
 * A prepared hint (checked once) gives the bits of a zeroed one, which
 * checks h and f at every call; a hull or flow that fails the checks is
 * refused by the preparation and, with the hint it leaves, by each call.
 */
static void
test_savitsky_hint_prepare(void **state)
{
	struct savitsky_hull h = { 2.4, 18 * DEG, 3.7, 0.8, 2 * DEG, -0.75, 0 };
	struct savitsky_flow f = { 20, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_load_hint hz = { .s = 0 }, hp;
	struct savitsky_attitude az, ap;
	struct savitsky_trim t;
	double lz, lp;
	int k;

	(void)state;
	assert_int_equal(savitsky_trim_prepare(&h, 4 * DEG, &t), HYDRO_OK);
	assert_int_equal(savitsky_load_hint_prepare(&h, &f, &hp), HYDRO_OK);
	assert_int_equal(hp.checked, 1);
	for (k = 1; k <= 5; k++) {
		double load = 0.2 * k * 6600 * 9.81;

		assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t, load, &hz, &lz),
		    HYDRO_OK);
		assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t, load, &hp, &lp),
		    HYDRO_OK);
		assert_true(lz == lp);
		assert_true(savitsky_attitude_at_hint(&h, &f, &t, lz, &hz, &az) >= 0);
		assert_true(savitsky_attitude_at_hint(&h, &f, &t, lp, &hp, &ap) >= 0);
		assert_memory_equal(&az, &ap, sizeof az);
	}
	assert_int_equal(hp.checked, 1);
	f.speed_mps = 0;
	assert_int_equal(savitsky_load_hint_prepare(&h, &f, &hp), HYDRO_EINVAL);
	assert_int_equal(hp.checked, 0);
	assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t, 6600 * 9.81, &hp, &lp),
	    HYDRO_EINVAL);
	assert_int_equal(savitsky_attitude_at_hint(&h, &f, &t, 1.0, &hp, &ap), HYDRO_EINVAL);
	f.speed_mps = 20;
	h.beam_m = -1;
	assert_int_equal(savitsky_load_hint_prepare(&h, &f, &hp), HYDRO_EINVAL);
	assert_int_equal(savitsky_lambda_for_load_hinted(&h, &f, &t, 6600 * 9.81, &hp, &lp),
	    HYDRO_EINVAL);
	assert_int_equal(savitsky_load_hint_prepare(&h, &f, NULL), HYDRO_EINVAL);
}

/*
 * The states two tests sweep: the prototype's beam at 18 deg deadrise and
 * the model's at 0, trims 0.2-25 deg in steps of 0.2 (the first through
 * savitsky_trim_prepare, the rest its retrim's terms, as the equilibrium
 * forms them), wetted lengths 0 to 0.05 n_lambda; fn sees each.
 */
struct state_sweep {
	const struct savitsky_hull *h;
	const struct savitsky_flow *f;
	const struct savitsky_trim *t;
	double tau_rad, lambda;
};

static void
states_sweep(int n_lambda, void (*fn)(const struct state_sweep *, void *), void *arg)
{
	static const double beams_m[] = { 2.4, 0.157 }, deadrise_deg[] = { 18, 0 };
	struct savitsky_flow f = { 20, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_trim t;
	int i, j, k;

	for (i = 0; i < 2; i++) {
		struct savitsky_hull h = { beams_m[i], deadrise_deg[i] * DEG, 3.7, 0.8, 0, 0, 0 };

		for (j = 0; j <= 124; j++) {
			double tau = (0.2 + 0.2 * j) * DEG;

			assert_int_equal(j == 0 ? savitsky_trim_prepare(&h, tau, &t) :
			    savitsky_trim_retrim(&t, tau, &t), HYDRO_OK);
			for (k = 0; k <= n_lambda; k++) {
				struct state_sweep s = { &h, &f, &t, tau, 0.05 * k };

				fn(&s, arg);
			}
		}
	}
}

/*
 * savitsky_keel_depth_at_trim stands in for the attitude's keel depth
 * where the vehicle equilibrium only needs to know where the wings sit:
 * the same bits as savitsky_attitude_at_trim's keel_depth_m, at trims
 * 0.2-25 deg and wetted lengths 0-30 (dry chines below the wet-chine
 * threshold 2 lambda b = b tan(beta) / (pi tan(tau)), wet above), for two
 * deadrises and beams (the prepared trim's retrim too), to the bit.
 */
struct keel_count { int dry, wet; };

static void
keel_depth_at(const struct state_sweep *s, void *arg)
{
	struct keel_count *c = arg;
	struct savitsky_attitude a;
	double d;

	assert_true(savitsky_attitude_at_trim(s->h, s->f, s->t, s->lambda, &a) >= 0);
	d = savitsky_keel_depth_at_trim(s->h, s->t, s->lambda);
	if (d != a.keel_depth_m)
		fail_msg("beam %g m, trim %.1f deg, lambda %g: %.17g, the attitude's %.17g",
		    s->h->beam_m, s->tau_rad / DEG, s->lambda, d, a.keel_depth_m);
	c->dry += a.chine_wet_m == 0;
	c->wet += a.chine_wet_m > 0;
}

static void
test_keel_depth(void **state)
{
	struct keel_count c = { 0, 0 };

	(void)state;
	states_sweep(600, keel_depth_at, &c);
	assert_true(c.dry > 1000 && c.wet > 1000);
}

/*
 * savitsky_attitude_noted_at_trim, the equilibrium's answer with its note
 * at the trim it has prepared, is savitsky_attitude_at to the bit, note
 * and status too: trims 0.2-25 deg (the retrim's terms), wetted lengths
 * 0-6, for two deadrises and beams, many of them outside the fitted range
 * (a note) and many inside.
 */
struct noted_count { int noted, plain; };

static void
attitude_noted_at(const struct state_sweep *s, void *arg)
{
	struct noted_count *c = arg;
	struct savitsky_attitude a, b;
	int sa, sb;

	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	sa = savitsky_attitude_at(s->h, s->f, s->tau_rad, s->lambda, &a);
	sb = savitsky_attitude_noted_at_trim(s->h, s->f, s->t, s->lambda, &b);
	assert_int_equal(sa, sb);
	assert_memory_equal(&a, &b, sizeof a);
	c->noted += a.note[0] != '\0';
	c->plain += sa == HYDRO_OK;
}

static void
test_attitude_noted_at_trim(void **state)
{
	struct noted_count c = { 0, 0 };

	(void)state;
	states_sweep(120, attitude_noted_at, &c);
	assert_true(c.noted > 1000 && c.plain > 1000);
}

/*
 * A trim's terms from its kept calls (savitsky_trim_calls_of, then
 * savitsky_trim_given) are savitsky_trim_prepare's (no like) and
 * savitsky_trim_retrim's (like) to the bit, and the spray on its kept
 * angles (spray_whisker_angles, spray_whisker_on) spray_whisker_at_trim's:
 * trims 0.2-25 deg, two deadrises (18 deg, and 0, where the spray is
 * refused by both) and beams, a thrust angle of 0 and of 3 deg, laminar
 * and turbulent spray (speeds 2 and 20 m/s).
 */
static void
test_trim_from_calls(void **state)
{
	static const double beams_m[] = { 2.4, 0.157 }, deadrise_deg[] = { 18, 0 };
	static const double eps_deg[] = { 0, 3 }, speeds_mps[] = { 2, 20 };
	struct savitsky_trim t, u, like;
	struct savitsky_trim_calls c;
	struct spray_angles a;
	struct spray_out so, sp;
	int i, j, e, k, sprays = 0;

	(void)state;
	for (i = 0; i < 2; i++)
		for (e = 0; e < 2; e++) {
			struct savitsky_hull h = { beams_m[i], deadrise_deg[i] * DEG, 3.7, 0.8,
			    eps_deg[e] * DEG, 0.1, 0 };

			assert_int_equal(savitsky_trim_prepare(&h, 7 * DEG, &like), HYDRO_OK);
			for (j = 0; j <= 124; j++) {
				double tau = (0.2 + 0.2 * j) * DEG;

				memset(&t, 0, sizeof t);
				memset(&u, 0, sizeof u);
				assert_int_equal(savitsky_trim_prepare(&h, tau, &t), HYDRO_OK);
				assert_int_equal(savitsky_trim_calls_of(tau, &c), HYDRO_OK);
				assert_int_equal(savitsky_trim_given(&h, NULL, &c, &u), HYDRO_OK);
				assert_memory_equal(&t, &u, sizeof t);
				memset(&u, 0, sizeof u);
				assert_int_equal(savitsky_trim_given(NULL, &like, &c, &u), HYDRO_OK);
				assert_memory_equal(&t, &u, sizeof t);
				assert_int_equal(savitsky_trim_retrim(&like, tau, &u), HYDRO_OK);
				assert_memory_equal(&t, &u, sizeof t);
				for (k = 0; k < 2; k++) {
					int st = spray_whisker_at_trim(speeds_mps[k], h.beam_m, &t, 1025, 1.19e-6,
					    &so);

					if (spray_whisker_angles(&t, &a) != HYDRO_OK) {
						assert_int_equal(st, HYDRO_EINVAL);
						continue;
					}
					assert_int_equal(st, HYDRO_OK);
					assert_int_equal(spray_whisker_on(&a, speeds_mps[k], h.beam_m, &t, 1025,
					    1.19e-6, &sp), HYDRO_OK);
					assert_memory_equal(&so, &sp, sizeof so);
					sprays++;
				}
			}
		}
	assert_true(sprays > 400);
	assert_int_equal(savitsky_trim_calls_of(0, &c), HYDRO_EINVAL);
	assert_int_equal(savitsky_trim_given(NULL, NULL, &c, &u), HYDRO_EINVAL);
}

/*
 * savitsky_lift_slope_floor is a floor of dL/dlambda over (0, lambda]
 * (hydro.h): below the lift's slope at lambda itself (a central
 * difference of savitsky_attitude_at_trim's lift, step 1e-6 lambda, whose
 * error is near 1e-9 of it), and for a flat bottom (no deadrise factor)
 * equal to the least slope once lambda passes the slope's minimum at
 * 0.381 C_V (1.57 here), to 1e-5 (the grid's 1e-3 step leaves ~1e-7).
 * With deadrise the factor 0.3 is reached only as lambda -> 0 (the
 * extension's foot), where the floor is tight too: at lambda 1e-4 the
 * lift's own factor is 0.308.
 */
static void
test_lift_slope_floor(void **state)
{
	static const double deadrise_deg[] = { 18, 0 };
	struct savitsky_flow f = { 20, 1025, 1.19e-6, 9.81, FRICTION_ITTC57, 0 };
	struct savitsky_trim t;
	struct savitsky_attitude a1, a2;
	int i, k;

	(void)state;
	for (i = 0; i < 2; i++) {
		struct savitsky_hull h = { 2.4, deadrise_deg[i] * DEG, 3.7, 0.8, 0, 0, 0 };
		double least = INFINITY, lam, floor6;

		assert_int_equal(savitsky_trim_prepare(&h, 4 * DEG, &t), HYDRO_OK);
		for (k = 0; k < 6000; k++) {
			double slope, fl, d;

			lam = k < 100 ? 1e-6 * pow(1.1, k) : 0.001 * (k - 99);
			d = 1e-6 * lam;
			assert_true(savitsky_attitude_at_trim(&h, &f, &t, lam + d, &a2) >= 0);
			assert_true(savitsky_attitude_at_trim(&h, &f, &t, lam - d, &a1) >= 0);
			slope = (a2.lift_n - a1.lift_n) / (2 * d);
			fl = savitsky_lift_slope_floor(&h, &f, &t, lam);
			if (!(fl <= slope * (1 + 1e-6)))
				fail_msg("deadrise %g deg, lambda %g: floor %.9g above the slope %.9g",
				    deadrise_deg[i], lam, fl, slope);
			least = fmin(least, slope);
		}
		floor6 = savitsky_lift_slope_floor(&h, &f, &t, lam);
		if (deadrise_deg[i] == 0)
			assert_rel(floor6, least, 1e-5, "flat bottom: the least slope");
	}
}

static void
test_spray_guards(void **state)
{
	struct spray_out s = { 0 };

	/* At model scale (Re < 1.5e6) the laminar C_f keeps the drag positive. */
	assert_int_equal(spray_whisker(2.0, 0.157, 18 * DEG, 5 * DEG, 999.1, 1.1386e-6, &s),
	    HYDRO_OK);
	assert_true(s.re < 1.5e6 && s.cf > 0 && s.drag_n > 0);
	assert_rel(s.cf, 1.328 / sqrt(s.re), 1e-12, "laminar");
	/*
	 * Savitsky, DeLorme & Datla (2007) as hydrodynamics.md section 5 gives
	 * it, written out for the prototype (b 2.4 m, beta 18 deg) at 14 m/s and
	 * tau 5 deg (Re_ws 1.1e7: the turbulent line) and for the 1:15.28 model
	 * above (laminar), to rounding (1e-12).
	 */
	{
		static const double cases[][5] = {
			/* V m/s, b m, rho, nu, tau deg */
			{ 14, 2.4, 1025, 1.19e-6, 5 }, { 2.0, 0.157, 999.1, 1.1386e-6, 5 },
		};
		int i;

		for (i = 0; i < 2; i++) {
			double v = cases[i][0], b = cases[i][1], tau = cases[i][4] * DEG, beta = 18 * DEG;
			double al = atan(M_PI * tan(tau) / (2 * tan(beta))), th = 2 * al / cos(beta);
			double dl = cos(th) / (4 * sin(2 * al) * cos(beta));
			double re = v * (b / 4) / (sin(2 * al) * cos(beta)) / cases[i][3];
			double cf = re < 1.5e6 ? 1.328 / sqrt(re) : 0.074 / pow(re, 0.2) - 4800 / re;

			assert_int_equal(spray_whisker(v, b, beta, tau, cases[i][2], cases[i][3], &s),
			    HYDRO_OK);
			assert_true((re > 1.5e6) == (i == 0));
			assert_rel(s.alpha_rad, al, 1e-12, "spray alpha");
			assert_rel(s.theta_rad, th, 1e-12, "spray theta");
			assert_rel(s.re, re, 1e-12, "spray Re");
			assert_rel(s.cf, cf, 1e-12, "spray C_f");
			assert_rel(s.area_m2, dl * b * b, 1e-12, "spray area");
			assert_rel(s.drag_n, 0.5 * cases[i][2] * v * v * dl * b * b * cf, 1e-12,
			    "spray drag");
		}
	}
	assert_int_equal(spray_whisker(14, 2.4, 0, 5 * DEG, 1025, 1.19e-6, &s), HYDRO_EINVAL);
	assert_int_equal(spray_whisker(14, 2.4, 18 * DEG, 0, 1025, 1.19e-6, &s), HYDRO_EINVAL);
}

/*
 * The 2-D extrapolation's input both scaling tests start from: a model
 * of 0.648 m and 0.09 m^2 at 3 m/s, 1:15.28, in fresh water at 15 C
 * (ITTC 7.5-02-01-03: 999.1026 kg/m^3, 1.1386e-6 m^2/s), the ship in
 * 1025 kg/m^3 and 1.19e-6 m^2/s; ITTC-57, no Delta C_F or C_A, no
 * resistance yet.
 */
static void
extrap_in_model(struct scaling_extrap_in *in)
{
	memset(in, 0, sizeof(*in));
	in->scale = 15.28;
	in->speed_model_mps = 3.0;
	in->length_model_m = 0.648;
	in->wetted_model_m2 = 0.09;
	in->density_model_kgpm3 = 999.1026;
	in->viscosity_model_m2ps = 1.1386e-6;
	in->density_ship_kgpm3 = 1025;
	in->viscosity_ship_m2ps = 1.19e-6;
	in->line = FRICTION_ITTC57;
}

static void
test_scaling(void **state)
{
	struct scaling_factors sf;
	struct scaling_extrap_in in;
	struct scaling_extrap_out o;

	assert_int_equal(scaling_factors_at(15.28, 1025, 999.1026, &sf), HYDRO_OK);
	assert_rel(sf.speed, 3.9090, 1e-4, "speed ratio");
	assert_rel(sf.volume, 3567.55, 1e-5, "volume ratio");
	/* the rest of Froude scaling (section 6): lengths lambda, areas lambda^2, times sqrt(lambda) */
	assert_rel(sf.length, 15.28, 1e-15, "length ratio");
	assert_rel(sf.area, 233.4784, 1e-12, "area ratio");
	assert_rel(sf.time, 3.9090, 1e-4, "time ratio");
	/* Model mass of the paper's AAMV: 6600 / 15.28^3 * rho_m/rho_s ~ 1.80 kg */
	assert_rel(6600.0 / sf.force, 6600.0 / pow(15.28, 3) * 999.1026 / 1025, 1e-12, "mass");
	assert_rel(6600.0 / sf.force, 1.803, 1e-3, "model mass");
	/*
	 * 2-D extrapolation round trip: a model whose C_T is C_F + 0.004 gives a
	 * ship with C_T = C_FS + 0.004 + dcf (k = 0).
	 */
	extrap_in_model(&in);
	in.dcf = 0.0002;
	{
		double re = 3.0 * 0.648 / 1.1386e-6, cfm;

		friction_cf(FRICTION_ITTC57, re, &cfm);
		in.r_model_n = (cfm + 0.004) * 0.5 * 999.1026 * 9.0 * 0.09;
	}
	assert_true(scaling_extrapolate_2d(&in, &o) >= 0);
	assert_rel(o.speed_ship_mps, 3.0 * sqrt(15.28), 1e-12, "ship speed");
	assert_rel(o.cts, o.cfs + 0.004 + 0.0002, 1e-9, "C_TS");
	assert_true(o.cfs < o.cfm);
	/*
	 * Each term by hand (hydrodynamics.md section 6, C_TS = C_TM - C_FM +
	 * C_FS + Delta C_F + C_A), with a C_A of 0.0003 and every figure from
	 * the inputs: V_S = V_M sqrt(lambda), L_S = L_M lambda, S_S = S_M
	 * lambda^2, Re_S = V_S L_S / nu_S, C_FS by ITTC-57 written out, R_S on
	 * the ship's water.  To rounding (1e-12).
	 */
	in.ca = 0.0003;
	assert_int_equal(scaling_extrapolate_2d(&in, &o), HYDRO_OK);
	{
		double vs = 3.0 * sqrt(15.28), ls = 0.648 * 15.28, ss = 0.09 * 15.28 * 15.28;
		double re_s = vs * ls / 1.19e-6, re_m = 3.0 * 0.648 / 1.1386e-6;
		double cfs = 0.075 / pow(log10(re_s) - 2, 2), cfm = 0.075 / pow(log10(re_m) - 2, 2);
		double ctm = in.r_model_n / (0.5 * 999.1026 * 9.0 * 0.09);
		double cts = ctm - cfm + cfs + 0.0002 + 0.0003;

		assert_rel(o.re_model, re_m, 1e-12, "Re_M");
		assert_rel(o.re_ship, re_s, 1e-12, "Re_S");
		assert_rel(o.ctm, ctm, 1e-12, "C_TM");
		assert_rel(o.cfm, cfm, 1e-12, "C_FM");
		assert_rel(o.cfs, cfs, 1e-12, "C_FS");
		assert_rel(o.cts, cts, 1e-12, "C_TS with C_A");
		assert_rel(o.r_ship_n, cts * 0.5 * 1025 * vs * vs * ss, 1e-12, "R_S");
	}
	/*
	 * At 1:1000 the ship's Re is 94.9 m/s x 648 m / 1.19e-6 = 5.2e10, past
	 * ITTC-57's 1e10, the model's 1.7e6 inside: the answer is out of range.
	 */
	in.scale = 1000;
	assert_int_equal(scaling_extrapolate_2d(&in, &o), HYDRO_OUT_OF_RANGE);
	assert_true(o.re_ship > 1e10 && o.re_model < 1e10);
	in.scale = -1;
	assert_int_equal(scaling_extrapolate_2d(&in, &o), HYDRO_EINVAL);
}

/*
 * The refusals and statuses of scaling.c that test_scaling leaves out
 * (T48's mutants): a scale that is not finite and a model water of no
 * density refused by scaling_factors_at; a model resistance or C_A that is
 * not a number, and a ship whose Re is below friction_cf's 1e3 (a
 * viscosity of 1 m^2/s), refused by scaling_extrapolate_2d, where they
 * gave NaN or a C_FS never computed; a model at Re 5.7e4, under the
 * lines' fitted 1e5, is out of range though the ship (Re 3.2e6) is not.
 */
static void
test_scaling_refusals(void **state)
{
	struct scaling_factors sf;
	struct scaling_extrap_in in, bad;
	struct scaling_extrap_out o;

	(void)state;
	assert_int_equal(scaling_factors_at(INFINITY, 1025, 999.1026, &sf), HYDRO_EINVAL);
	assert_int_equal(scaling_factors_at(15.28, 1025, 0, &sf), HYDRO_EINVAL);
	assert_int_equal(scaling_factors_at(15.28, 0, 999.1026, &sf), HYDRO_EINVAL);
	extrap_in_model(&in);
	in.r_model_n = 10;
	assert_int_equal(scaling_extrapolate_2d(&in, &o), HYDRO_OK);
	bad = in;
	bad.r_model_n = NAN;
	assert_int_equal(scaling_extrapolate_2d(&bad, &o), HYDRO_EINVAL);
	bad = in;
	bad.ca = NAN;
	assert_int_equal(scaling_extrapolate_2d(&bad, &o), HYDRO_EINVAL);
	bad = in;
	bad.viscosity_ship_m2ps = 1.0;	/* Re_S 11.7 m/s x 9.9 m / 1 = 116 */
	assert_int_equal(scaling_extrapolate_2d(&bad, &o), HYDRO_EINVAL);
	bad = in;
	bad.speed_model_mps = 0.1;	/* Re_M 0.1 x 0.648 / 1.1386e-6 = 5.7e4 */
	assert_int_equal(scaling_extrapolate_2d(&bad, &o), HYDRO_OUT_OF_RANGE);
	assert_true(o.re_model < 1e5 && o.re_ship > 1e5 && o.re_ship < 1e10);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_water_fresh),
		cmocka_unit_test(test_water_sea_and_range),
		cmocka_unit_test(test_water_fresh_rows),
		cmocka_unit_test(test_water_sea_formula),
		cmocka_unit_test(test_holtrop_example),
		cmocka_unit_test(test_friction_lines),
		cmocka_unit_test(test_savbrown_vectors),
		cmocka_unit_test(test_savbrown_table_as_printed),
		cmocka_unit_test(test_savbrown_smooth),
		cmocka_unit_test(test_savbrown_size_correction),
		cmocka_unit_test(test_savitsky_simple),
		cmocka_unit_test(test_savitsky_general),
		cmocka_unit_test(test_prototype_hull_14),
		cmocka_unit_test(test_savitsky_ranges),
		cmocka_unit_test(test_savitsky_low_load_continuity),
		cmocka_unit_test(test_savitsky_prepared_trim),
		cmocka_unit_test(test_savitsky_hint_prepare),
		cmocka_unit_test(test_keel_depth),
		cmocka_unit_test(test_trim_from_calls),
		cmocka_unit_test(test_attitude_noted_at_trim),
		cmocka_unit_test(test_lift_slope_floor),
		cmocka_unit_test(test_spray_guards),
		cmocka_unit_test(test_scaling),
		cmocka_unit_test(test_scaling_refusals),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
