/*
 * test_aero_vehicle.c - the wings of a vehicle (aero.h): building from
 * keys, heights that follow heave and trim, force and moment signs against
 * hand calculations from the frame rules of aero.h, downwash on the tail,
 * copies and Froude scaling, and bad input.
 *
 * The vehicle is the seed's AAMV (Table 2: main wing 12 m x 3 m, tail
 * 6 m x 1.5 m, LCG 3.7 m); positions, incidences and VCG are assumed here.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/groundeffect.h"
#include "model/section.h"
#include "model/wing.h"

#define DEG (M_PI / 180.0)

/* cmocka 1.1's assert_float_equal works in float: compare doubles here. */
#define assert_double_equal(a, b, tol) do { \
	double a_ = (a), b_ = (b), t_ = (tol); \
	if (!(fabs(a_ - b_) <= t_)) \
		fail_msg("%s = %.12g, expected %.12g (tolerance %.3g)", #a, a_, b_, t_); \
} while (0)

static const struct aero_hull_geom hull = {
	.lcg_m = 3.7, .vcg_m = 0.8, .frontal_area_m2 = 2.0, .length_m = 11.0, .beam_m = 2.4
};

struct kv {
	const char *sec, *key, *val;
};

static struct aero_vehicle *
build(const struct kv *kv, size_t n, const char *method, struct util_err *err)
{
	struct aero_vehicle *v = aero_vehicle_new();
	size_t i;

	assert_non_null(v);
	if (method != NULL && aero_vehicle_aero_key(v, "method", method, err) != 0)
		goto fail;
	for (i = 0; i < n; i++)
		if (aero_vehicle_wing_key(v, kv[i].sec, kv[i].key, kv[i].val, err) != 0)
			goto fail;
	if (aero_vehicle_finish(v, &hull, ".", err) != 0)
		goto fail;
	return v;
fail:
	aero_vehicle_free(v);
	return NULL;
}

static const struct kv aamv[] = {
	{ "main", "span_m", "12" }, { "main", "chord_m", "3" }, { "main", "airfoil", "naca4412" },
	{ "main", "incidence_deg", "2" }, { "main", "x_m", "-1.0" }, { "main", "te_height_m", "0.9" },
	{ "tail", "span_m", "6" }, { "tail", "chord_m", "1.5" }, { "tail", "airfoil", "naca0012" },
	{ "tail", "incidence_deg", "0" }, { "tail", "x_m", "6.0" }, { "tail", "te_height_m", "2.5" },
};

/* aamv's wings, the tail's keys first: its wing 0 */
static const struct kv aamv_tail_first[] = {
	{ "tail", "span_m", "6" }, { "tail", "chord_m", "1.5" }, { "tail", "airfoil", "naca0012" },
	{ "tail", "incidence_deg", "0" }, { "tail", "x_m", "6.0" }, { "tail", "te_height_m", "2.5" },
	{ "main", "span_m", "12" }, { "main", "chord_m", "3" }, { "main", "airfoil", "naca4412" },
	{ "main", "incidence_deg", "2" }, { "main", "x_m", "-1.0" }, { "main", "te_height_m", "0.9" },
};

/*
 * The main wing is evaluated first whatever the file's order, since the
 * tail sits in its downwash (forces_in's order, formed by finish): the
 * same wings given tail first give every wing's result and the sums to
 * the bit, over trims -2..10 deg and keel depths -0.5..1 m.  With the
 * wings taken in the file's order the tail reads the main wing's result
 * before it is formed and this fails (checked); the default vehicle's
 * file lists its main wing first, so no other test could tell.
 */
static void
test_main_wing_first(void **state)
{
	struct util_err err;
	struct aero_vehicle *a = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_vehicle *b = build(aamv_tail_first, UTIL_ARRAY_LEN(aamv_tail_first), NULL, &err);
	struct aero_forces fa, fb;
	int j, k, eps = 0;

	(void)state;
	assert_non_null(a);
	assert_non_null(b);
	for (j = -8; j <= 40; j++)
		for (k = -25; k <= 50; k++) {
			struct aero_state s = { 30.0, j * 0.25 * DEG, k * 0.02, 0, 0 };

			memset(&fb, 0, sizeof(fb));
			assert_int_not_equal(aero_vehicle_forces(a, &s, &fa), AERO_EINVAL);
			assert_int_not_equal(aero_vehicle_forces(b, &s, &fb), AERO_EINVAL);
			assert_memory_equal(&fa.wing[0], &fb.wing[1], sizeof(fa.wing[0]));
			assert_memory_equal(&fa.wing[1], &fb.wing[0], sizeof(fa.wing[1]));
			assert_true(fa.lift_n == fb.lift_n && fa.drag_n == fb.drag_n &&
			    fa.moment_nm == fb.moment_nm);
			eps += fa.wing[1].alpha_rad != s.trim_rad;
		}
	assert_true(eps > 0);	/* the tail's angle took a downwash */
	aero_vehicle_free(b);
	aero_vehicle_free(a);
}

static void
test_heights_follow_heave_and_trim(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), "amiri2014", &err);
	struct aero_state s = { .speed_mps = 20.0, .trim_rad = 3.0 * DEG, .keel_depth_m = 0.3 };
	struct aero_forces f;
	double xf, expect;

	assert_non_null(v);
	assert_int_equal(aero_vehicle_nwings(v), 2);
	assert_int_not_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	/* main trailing edge: 3/4 chord aft of x_m along a chord at 2 deg:
	 * forward of the transom by lcg - (x_m + 2.25 cos 2deg) */
	xf = 3.7 - (-1.0 + 2.25 * cos(2.0 * DEG));
	expect = -0.3 + xf * sin(3.0 * DEG) + 0.9 * cos(3.0 * DEG);
	assert_double_equal(f.wing[0].height_te_m, expect, 1e-12);
	/* a deeper keel lowers every wing by as much */
	s.keel_depth_m = 0.5;
	assert_int_not_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	assert_double_equal(f.wing[0].height_te_m, expect - 0.2, 1e-12);
	aero_vehicle_free(v);
}

/*
 * The forces of the main wing, recomputed by hand from wing_coeffs_eval
 * and the frame rules (aero.h): lift up, drag aft, moment bow-up positive
 * = r_up D - r_aft L + q S c C_m.
 */
static void
test_main_wing_forces_by_hand(void **state)
{
	static const struct kv one[] = {
		{ "main", "span_m", "12" }, { "main", "chord_m", "3" }, { "main", "airfoil", "naca4412" },
		{ "main", "incidence_deg", "2" }, { "main", "x_m", "-1.0" }, { "main", "z_m", "0.5" },
	};
	struct util_err err;
	struct aero_vehicle *v = build(one, UTIL_ARRAY_LEN(one), "consistent", &err);
	struct aero_state s = { .speed_mps = 25.0, .trim_rad = 4.0 * DEG, .keel_depth_m = 0.2,
		.rho_air_kgpm3 = 1.2, .nu_air_m2ps = 1.5e-5 };
	struct aero_forces f;
	struct section sec;
	struct wing_aero wa;
	struct wing_input in;
	struct wing_coeffs c;
	double te_keel, xf, h, q, S = 36.0, L, D, r_aft, r_up, M;

	assert_non_null(v);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	assert_int_equal(section_naca4("4412", SECTION_NACA_PTS, &sec, &err), 0);
	assert_int_equal(wing_aero_prepare(&sec, 4.0, 1.0, AERO_METHOD_CONSISTENT, &wa), 0);
	te_keel = 0.8 + 0.5 - 2.25 * sin(2.0 * DEG);
	xf = 3.7 - (-1.0 + 2.25 * cos(2.0 * DEG));
	h = -0.2 + xf * sin(4.0 * DEG) + te_keel * cos(4.0 * DEG);
	in.alpha_geom_rad = in.alpha_eff_rad = 6.0 * DEG;
	in.h_over_c = h / 3.0;
	in.reynolds = 25.0 * 3.0 / 1.5e-5;
	assert_int_equal(wing_coeffs_eval(&wa, &in, NULL, &c), AERO_OK);
	q = 0.5 * 1.2 * 25.0 * 25.0;
	L = q * S * c.cl;
	D = q * S * c.cd;
	r_aft = -1.0 * cos(4.0 * DEG) + 0.5 * sin(4.0 * DEG);
	r_up = 1.0 * sin(4.0 * DEG) + 0.5 * cos(4.0 * DEG);
	M = r_up * D - r_aft * L + q * S * 3.0 * c.cm;
	assert_double_equal(f.wing[0].height_te_m, h, 1e-12);
	assert_double_equal(f.lift_n, L, 1e-9 * L);
	assert_double_equal(f.hull_drag_n, q * 2.0 * 0.7, 1e-9);
	assert_double_equal(f.drag_n, D + q * 2.0 * 0.7, 1e-9 * D);
	assert_double_equal(f.moment_nm, M, 1e-9 * fabs(M));
	/* a wing ahead of the CG lifting: bow-up moment from its lift */
	assert_true(L > 0.0 && -r_aft * L > 0.0);
	assert_true(f.wing[0].in_ground_effect);
	assert_string_equal(aero_method_name(aero_vehicle_method(v)), "consistent");
	aero_vehicle_free(v);
}

static void
test_tail_in_downwash(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_state s = { .speed_mps = 30.0, .trim_rad = 2.0 * DEG, .keel_depth_m = 0.1 };
	struct aero_forces f;
	double eps;

	assert_non_null(v);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	/* main wing: alpha = trim + incidence; tail: trim + 0 - eps with
	 * eps = 2 sigma_main C_L,main / (pi e AR_main) (aero.h) */
	eps = 2.0 * f.wing[0].sigma * f.wing[0].cl / (M_PI * 1.0 * 4.0);
	assert_true(eps > 0.0);
	/*
	 * and sigma_main is McCormick's at the main wing's quarter chord
	 * (consistent, wing.c), by hand: TE at -0.1 + (3.7 + 1 - 2.25 cos 2 deg)
	 * sin 2 deg + 0.9 cos 2 deg = 0.8850033 m, h_TE/c 0.2950011; the
	 * quarter chord 0.75 sin 4 deg higher, 0.3473185; h/b 0.0868296:
	 * sigma 0.658713 (0.582012 at the trailing edge: a downwash 12 % low)
	 */
	assert_double_equal(f.wing[0].sigma, 0.658713, 1e-6);
	assert_double_equal(f.wing[0].alpha_rad, 4.0 * DEG, 1e-12);
	assert_double_equal(f.wing[1].alpha_rad, 2.0 * DEG - eps, 1e-12);
	/* the tail is 2.5 m up: outside extreme ground effect, sigma near 1 */
	assert_true(f.wing[1].sigma > 0.9);
	/*
	 * in_ground_effect: the trailing edge less than a span above the water
	 * (README aero).  The tail's, 2.2790 m up (by hand: -0.1 - 3.425 sin 2
	 * deg + 2.5 cos 2 deg), is above its chord (1.5 m) and below its span
	 * (6 m): 1.  With the keel 3.9 m above the water it is at 6.2790 m,
	 * above its span, and the main wing's at 4.8850 m still below its 12 m.
	 */
	assert_double_equal(f.wing[1].height_te_m, 2.2790, 1e-4);
	assert_int_equal(f.wing[1].in_ground_effect, 1);
	{
		struct aero_state up = s;
		struct aero_forces fu;

		up.keel_depth_m = -3.9;
		assert_int_equal(aero_vehicle_forces(v, &up, &fu), AERO_OK);
		assert_double_equal(fu.wing[1].height_te_m, 6.2790, 1e-4);
		assert_double_equal(fu.wing[0].height_te_m, 4.8850, 1e-4);
		assert_int_equal(fu.wing[1].in_ground_effect, 0);
		assert_int_equal(fu.wing[0].in_ground_effect, 1);
	}
	assert_double_equal(f.lift_n, f.wing[0].lift_n + f.wing[1].lift_n, 1e-9 * f.lift_n);
	/* default method when [aero] method is absent */
	assert_int_equal(aero_vehicle_method(v), AERO_METHOD_CONSISTENT);
	aero_vehicle_free(v);
}

static void
test_copy_and_scale(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), "amiri2014", &err);
	struct aero_vehicle *c, *m;
	struct aero_state s = { .speed_mps = 20.0, .trim_rad = 3.0 * DEG, .keel_depth_m = 0.3 };
	struct aero_state sm = s;
	struct aero_forces f1, f2, fm;
	double lam = 15.28;

	assert_non_null(v);
	c = aero_vehicle_copy(v);
	m = aero_vehicle_scaled(v, lam);
	assert_non_null(c);
	assert_non_null(m);
	aero_vehicle_forces(v, &s, &f1);
	aero_vehicle_forces(c, &s, &f2);
	assert_true(f1.lift_n == f2.lift_n && f1.moment_nm == f2.moment_nm);
	/* Froude scaling: V / sqrt(lam), lengths / lam: same angles and h/c,
	 * so lift coefficients equal and forces scale by lam^3 except for the
	 * Reynolds-dependent profile drag (which the tail's downwash tilt
	 * carries into its lift: compare the main wing) */
	sm.speed_mps = s.speed_mps / sqrt(lam);
	sm.keel_depth_m = s.keel_depth_m / lam;
	aero_vehicle_forces(m, &sm, &fm);
	assert_double_equal(fm.wing[0].height_te_m * lam, f1.wing[0].height_te_m, 1e-12);
	assert_double_equal(fm.wing[0].cl, f1.wing[0].cl, 1e-12);
	assert_double_equal(fm.wing[0].lift_n * lam * lam * lam, f1.wing[0].lift_n,
	    1e-9 * f1.wing[0].lift_n);
	assert_true(fm.wing[0].cd > f1.wing[0].cd);	/* model-scale friction */
	assert_int_equal(aero_vehicle_method(m), AERO_METHOD_AMIRI2014);
	aero_vehicle_free(v);
	aero_vehicle_free(c);
	aero_vehicle_free(m);
}

static void
test_no_wings_and_zero_speed(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(NULL, 0, NULL, &err);
	struct aero_state s = { .speed_mps = 10.0, .trim_rad = 0.0, .keel_depth_m = 0.5 };
	struct aero_forces f;
	double rho, nu;

	assert_non_null(v);
	aero_vehicle_air(v, &rho, &nu);
	assert_double_equal(rho, 1.225, 1e-12);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	assert_int_equal(f.nwings, 0);
	assert_double_equal(f.drag_n, 0.5 * 1.225 * 100.0 * 2.0 * 0.7, 1e-9);
	assert_true(f.lift_n == 0.0 && f.moment_nm == 0.0);
	/*
	 * aero.h: above Mach AERO_MACH_MAX (0.3 of 340 m/s, 102 m/s) the
	 * status is AERO_OUT_OF_RANGE, wings or none: 100 m/s (Mach 0.294) is
	 * in range, 105 m/s (0.309) is not, here and for aamv's wings 20 m
	 * above the water (nothing else out of range there).
	 */
	s.speed_mps = 100.0;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	assert_double_equal(f.mach, 100.0 / 340.0, 1e-15);
	s.speed_mps = 105.0;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	assert_true(f.status == AERO_OUT_OF_RANGE);
	assert_double_equal(f.mach, 105.0 / 340.0, 1e-15);
	{
		struct aero_vehicle *w = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
		struct aero_state h = { .speed_mps = 100.0, .trim_rad = 2.0 * DEG, .keel_depth_m = -20 };

		assert_non_null(w);
		assert_int_equal(aero_vehicle_forces(w, &h, &f), AERO_OK);
		h.speed_mps = 105.0;
		assert_int_equal(aero_vehicle_forces(w, &h, &f), AERO_OUT_OF_RANGE);
		assert_true(f.wing[0].status == AERO_OK && f.wing[1].status == AERO_OK);
		aero_vehicle_free(w);
	}
	s.speed_mps = 0.0;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	assert_true(f.drag_n == 0.0);
	aero_vehicle_free(v);
}

static void
test_bad_state_untouched(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_state s = { .speed_mps = -1.0, .trim_rad = 0.0, .keel_depth_m = 0.5 };
	struct aero_forces f;

	assert_non_null(v);
	memset(&f, 0x5a, sizeof f);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	s.speed_mps = NAN;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	s.speed_mps = 10.0;
	s.trim_rad = NAN;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	s.trim_rad = 0.0;
	s.rho_air_kgpm3 = -1.0;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_EINVAL);
	{
		unsigned char *p = (unsigned char *)&f;
		size_t i;

		for (i = 0; i < sizeof f; i++)
			assert_int_equal(p[i], 0x5a);
	}
	aero_vehicle_free(v);
}

/* A wing sunk into the water: finite values, out of range, never NaN. */
static void
test_wing_touching_water(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_state s = { .speed_mps = 15.0, .trim_rad = 1.0 * DEG, .keel_depth_m = 2.0 };
	struct aero_forces f;

	assert_non_null(v);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	assert_true(f.wing[0].height_te_m < 0.0);
	assert_true(isfinite(f.lift_n) && isfinite(f.drag_n) && isfinite(f.moment_nm));
	assert_int_equal(f.wing[0].status, AERO_OUT_OF_RANGE);
	assert_true(f.wing[0].range & AERO_RANGE_GAP);
	aero_vehicle_free(v);
}

/*
 * The status note names the wing and what it left: the water (with how
 * deep its trailing edge is), the angle range, and nothing for a wing in
 * range; a short buffer gets a cut, terminated note.
 */
static void
test_range_note(void **state)
{
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_state s = { .speed_mps = 15.0, .trim_rad = 1.0 * DEG, .keel_depth_m = 1.2 };
	struct aero_forces f;
	char note[160], want[160], cut[12];

	assert_non_null(v);
	/* main trailing edge below the water, tail (2.5 m up) clear of it */
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	assert_true(f.wing[0].height_te_m < 0 && f.wing[1].height_te_m > 0);
	assert_int_equal(f.wing[1].status, AERO_OK);
	aero_forces_note(v, &f, note, sizeof note);
	snprintf(want, sizeof want, "aero: main in the water (TE %.2f m below)",
	    -f.wing[0].height_te_m);
	assert_string_equal(note, want);
	aero_forces_note(v, &f, cut, sizeof cut);
	assert_string_equal(cut, "aero: main ");
	/* clear of the water at 20 deg: the main wing beyond 15 deg, the tail
	 * (in its downwash) not */
	s.keel_depth_m = 0;
	s.trim_rad = 20 * DEG;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	aero_forces_note(v, &f, note, sizeof note);
	snprintf(want, sizeof want, "aero: main alpha %.1f deg", f.wing[0].alpha_rad / DEG);
	assert_string_equal(note, want);
	assert_true(f.wing[0].alpha_rad > 15 * DEG && f.wing[0].range == AERO_RANGE_ALPHA);
	assert_int_equal(f.wing[1].status, AERO_OK);
	/* with the tail set at 12 deg too, both are named, in order */
	{
		struct kv k2[UTIL_ARRAY_LEN(aamv)];
		struct aero_vehicle *v2;
		size_t i;

		memcpy(k2, aamv, sizeof k2);
		for (i = 0; i < UTIL_ARRAY_LEN(k2); i++)
			if (strcmp(k2[i].sec, "tail") == 0 && strcmp(k2[i].key, "incidence_deg") == 0)
				k2[i].val = "12";
		v2 = build(k2, UTIL_ARRAY_LEN(k2), NULL, &err);
		assert_non_null(v2);
		assert_int_equal(aero_vehicle_forces(v2, &s, &f), AERO_OUT_OF_RANGE);
		assert_true(f.wing[1].alpha_rad > 15 * DEG);
		aero_forces_note(v2, &f, note, sizeof note);
		snprintf(want, sizeof want, "aero: main alpha %.1f deg; tail alpha %.1f deg",
		    f.wing[0].alpha_rad / DEG, f.wing[1].alpha_rad / DEG);
		assert_string_equal(note, want);
		aero_vehicle_free(v2);
	}
	/*
	 * bow down 4 deg, the main wing at -2 deg with its TE 0.3 m (0.1 c)
	 * up: the gap narrows to under half its TE value ahead of it (wing.c)
	 */
	s.trim_rad = -4 * DEG;
	s.keel_depth_m = -0.3 + (3.7 + 1.0 - 2.25 * cos(2 * DEG)) * sin(-4 * DEG) +
	    0.9 * cos(4 * DEG);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	assert_double_equal(f.wing[0].height_te_m, 0.3, 1e-12);
	assert_int_equal(f.wing[0].range, AERO_RANGE_DIFFUSER);
	aero_forces_note(v, &f, note, sizeof note);
	assert_string_equal(note, "aero: main gap narrowing forward below half its TE value");
	/*
	 * The numbers as snprintf's "%.2f" and "%.1f" print them (the note no
	 * longer calls it for them): ties, decimal fractions that are not what
	 * they print, and numbers too long for the old 80-character pieces,
	 * cut as those were.
	 */
	{
		/* 1e47 .. 5e49: numbers of 50 to 53 characters, about the cut */
		static const double hs[] = { 0.125, 0.005, 1.005, 2.675, 0.25, 1e6 + 0.125, 1e47,
			1e48, 1e49, 5e49, 1e50, 1e60, 1e300 };
		char piece[80];
		size_t i;
		int polar;

		s.trim_rad = 1.0 * DEG;
		s.keel_depth_m = 1.2;
		assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
		/* each number long in turn (the other short: the note's own cut at 160 apart) */
		for (polar = 0; polar < 4; polar++)
			for (i = 0; i < UTIL_ARRAY_LEN(hs); i++) {
				f.wing[0].range = AERO_RANGE_GAP | AERO_RANGE_ALPHA |
				    (polar & 1 ? AERO_RANGE_POLAR : 0);
				f.wing[0].height_te_m = polar & 2 ? -0.5 : -hs[i];
				f.wing[0].alpha_rad = polar & 2 ? hs[i] / 1.000001 * DEG : 0.3;
				aero_forces_note(v, &f, note, sizeof note);
				snprintf(want, sizeof want, "aero: main");
				snprintf(piece, sizeof piece, " in the water (TE %.2f m below)",
				    -f.wing[0].height_te_m);
				util_str_append(want, sizeof want, NULL, piece);
				snprintf(piece, sizeof piece, ", alpha %.1f deg%s",
				    f.wing[0].alpha_rad * 180.0 / M_PI,
				    polar & 1 ? " beyond its polar" : "");
				util_str_append(want, sizeof want, NULL, piece);
				assert_string_equal(note, want);
			}
	}
	/* in range: no note */
	s.trim_rad = 3 * DEG;
	s.keel_depth_m = 0;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	aero_forces_note(v, &f, note, sizeof note);
	assert_string_equal(note, "");
	aero_vehicle_free(v);
}

/*
 * Suction: a wing whose gap narrows forward (the chord at a negative angle
 * to the water) within a chord of the water loses lift as the keel sinks:
 * it is flagged, and its lift falls (dlift/ddepth < 0: the sum the equilibrium weighs
 * against the hull's lift slope), by a central difference of the forces
 * themselves (1 mm of keel depth, 1 % of the value: the channel sum is
 * smooth away from the gap floor).  At a positive angle no flag.  In the
 * water (clamped) the slope is -infinity: the lift fell on the way there.
 */
static void
test_suction_flag(void **state)
{
	struct util_err err;
	static const struct kv one[] = {
		{ "main", "span_m", "6" }, { "main", "chord_m", "1.5" },
		{ "main", "airfoil", "naca0012" }, { "main", "incidence_deg", "-4" },
		{ "main", "x_m", "0" }, { "main", "te_height_m", "0.4" },
	};
	struct aero_vehicle *v = build(one, UTIL_ARRAY_LEN(one), NULL, &err);
	struct aero_state s = { .speed_mps = 30.0, .trim_rad = 1.0 * DEG, .keel_depth_m = 0.1 };
	struct aero_forces f, fp, fm;
	double fd;

	(void)state;
	assert_non_null(v);
	assert_int_equal(aero_vehicle_least_chord(v), 1.5);
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
	assert_true(f.suction && f.wing[0].suction && f.wing[0].alpha_rad < 0);
	s.keel_depth_m = 0.101;
	assert_int_equal(aero_vehicle_forces(v, &s, &fp), AERO_OK);
	s.keel_depth_m = 0.099;
	assert_int_equal(aero_vehicle_forces(v, &s, &fm), AERO_OK);
	fd = (fp.lift_n - fm.lift_n) / 0.002;
	assert_true(fd < 0);
	assert_double_equal(f.suction_dlift_ddepth_npm, fd, 0.01 * fabs(fd));
	/* nose up (8 deg to the water: the gap narrows only just ahead of the
	 * trailing edge, where the lower surface falls at the section's half
	 * trailing-edge angle), the lift grows as it nears the water */
	s.keel_depth_m = 0.1;
	s.trim_rad = 12 * DEG;
	assert_true(aero_vehicle_forces(v, &s, &f) >= 0);
	assert_true(!f.suction && f.suction_dlift_ddepth_npm == 0);
	/* in the water at the negative angle: clamped, slope -infinity */
	s.trim_rad = 1.0 * DEG;
	s.keel_depth_m = 0.6;
	assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OUT_OF_RANGE);
	assert_true(f.wing[0].clamped && f.suction && f.suction_dlift_ddepth_npm == -INFINITY);
	aero_vehicle_free(v);
}

/*
 * The wings of test_suction_possible and test_suction_slope_bound: n 0 the
 * default vehicle's two, n 1 one symmetric wing at -4 deg; m 1 the
 * consistent method.
 */
static const struct kv suction_file[] = {
	{ "main", "span_m", "12" }, { "main", "chord_m", "3" },
	{ "main", "airfoil", "naca4412" }, { "main", "incidence_deg", "11" },
	{ "main", "x_m", "-0.5" }, { "main", "te_height_m", "0.3" },
	{ "tail", "span_m", "6" }, { "tail", "chord_m", "1.5" },
	{ "tail", "airfoil", "naca4412" }, { "tail", "incidence_deg", "-2.5" },
	{ "tail", "x_m", "6" }, { "tail", "te_height_m", "1.6" },
};
static const struct kv suction_one[] = {
	{ "main", "span_m", "6" }, { "main", "chord_m", "1.5" },
	{ "main", "airfoil", "naca0012" }, { "main", "incidence_deg", "-4" },
	{ "main", "x_m", "0" }, { "main", "te_height_m", "0.4" },
};

static struct aero_vehicle *
suction_vehicle(int n, int m, struct util_err *err)
{
	return n == 0 ? build(suction_file, UTIL_ARRAY_LEN(suction_file), m ? "consistent" : NULL,
	    err) : build(suction_one, UTIL_ARRAY_LEN(suction_one), m ? "consistent" : NULL, err);
}

/*
 * suction_file's wings through a channel table, finished: a vehicle that
 * cannot say whether a wing may be in suction (the suction tests' -1).
 */
static struct aero_vehicle *
suction_table_vehicle(void)
{
	struct aero_vehicle *t = aero_vehicle_new();
	struct util_err err;
	size_t i;

	assert_int_equal(aero_vehicle_aero_key(t, "channel", "table", &err), 0);
	for (i = 0; i < UTIL_ARRAY_LEN(suction_file); i++)
		assert_int_equal(aero_vehicle_wing_key(t, suction_file[i].sec, suction_file[i].key,
		    suction_file[i].val, &err), 0);
	assert_int_equal(aero_vehicle_finish(t, &hull, ".", &err), 0);
	return t;
}

/*
 * The state of the suction tests' grid at (j, k) into s: trim j / 4 deg,
 * keel depth k / 50 m; st and ct the trim's sine and cosine.
 */
static void
suction_grid_state(struct aero_state *s, int j, int k, double *st, double *ct)
{
	s->trim_rad = j * 0.25 * DEG;
	s->keel_depth_m = k * 0.02;
	*st = sin(s->trim_rad);
	*ct = cos(s->trim_rad);
}

/*
 * aero_vehicle_suction_possible_at_trim lets the vehicle equilibrium skip
 * a wing call where no wing can be in suction: it must never say 0 where
 * aero_vehicle_forces_at_trim at the same state finds a wing in suction.
 * The default vehicle's wings (model/vehicles/aamv.ini: the tail at -2.5
 * deg, whose gap converges at low trims) and the suction test's wing at
 * -4 deg, both methods, over trims -3..12 deg and keel depths -1..1.5 m
 * (wings in the water to clear of a chord above it), two speeds; both
 * answers must occur, and suction too.  A channel table cannot say (-1);
 * no flow, no suction (0).
 */
static void
test_suction_possible(void **state)
{
	static const double speeds[] = { 12, 30 };
	struct util_err err;
	struct aero_speed sp;
	struct aero_forces f;
	int n, m, i, j, k, p, rc, yes = 0, no = 0, suction = 0;

	(void)state;
	for (n = 0; n < 2; n++)
		for (m = 0; m < 2; m++) {
			struct aero_vehicle *v = suction_vehicle(n, m, &err);

			assert_non_null(v);
			for (i = 0; i < 2; i++) {
				struct aero_state s = { .speed_mps = speeds[i] };

				assert_int_equal(aero_vehicle_speed_prepare(v, &s, &sp), AERO_OK);
				for (j = -12; j <= 48; j++)
					for (k = -50; k <= 75; k++) {
						double st, ct;

						suction_grid_state(&s, j, k, &st, &ct);
						rc = aero_vehicle_forces_at_trim(v, &sp, &s, st, ct, &f);
						p = aero_vehicle_suction_possible_at_trim(v, &s, st, ct);
						/*
						 * trim = -incidence (the tail at j 10, the second
						 * vehicle's wing at j 16) is refused by neither:
						 * the addition formulas' cosine rounded to 1 +
						 * 1 ulp there and both calls refused it, 504
						 * states of this grid.
						 */
						if (rc == AERO_EINVAL || !(p == 0 || p == 1))
							fail_msg("vehicle %d %d, %g m/s, trim %.2f deg, keel %.2f m: "
							    "forces %d, possible %d", n, m, s.speed_mps, j * 0.25,
							    s.keel_depth_m, rc, p);
						if (f.suction && p != 1)
							fail_msg("vehicle %d %d, %g m/s, trim %.2f deg, keel %.2f m: "
							    "a wing in suction, said impossible", n, m,
							    s.speed_mps, j * 0.25, s.keel_depth_m);
						yes += p;
						no += !p;
						suction += f.suction;
					}
			}
			if (n == 0 && m == 0) {
				struct aero_state s0 = { .speed_mps = 0, .trim_rad = -2 * DEG,
					.keel_depth_m = 0.5 };

				assert_int_equal(aero_vehicle_suction_possible_at_trim(v, &s0,
				    sin(s0.trim_rad), cos(s0.trim_rad)), 0);
			}
			aero_vehicle_free(v);
		}
	print_message("possible %d (in suction %d), impossible %d\n", yes, suction, no);
	assert_true(no > 1000 && suction > 1000 && yes > suction);
	{
		struct aero_vehicle *t = suction_table_vehicle();
		struct aero_state s = { .speed_mps = 20, .trim_rad = 1 * DEG, .keel_depth_m = 0.1 };

		assert_int_equal(aero_vehicle_suction_possible_at_trim(t, &s, sin(s.trim_rad),
		    cos(s.trim_rad)), -1);
		aero_vehicle_free(t);
	}
}

static void
test_bad_keys(void **state)
{
	struct aero_vehicle *v = aero_vehicle_new();
	struct util_err err;
	static const struct kv missing[] = {
		{ "main", "span_m", "12" }, { "main", "airfoil", "naca4412" }, { "main", "x_m", "0" },
		{ "main", "te_height_m", "1" },
	};
	static const struct kv clash[] = {
		{ "main", "span_m", "12" }, { "main", "chord_m", "3" }, { "main", "airfoil", "flat" },
		{ "main", "x_m", "0" }, { "main", "z_m", "0.5" }, { "main", "te_height_m", "3" },
	};
	static const struct kv nofile[] = {
		{ "main", "span_m", "12" }, { "main", "chord_m", "3" },
		{ "main", "airfoil", "no-such-section.dat" }, { "main", "x_m", "0" },
		{ "main", "te_height_m", "1" },
	};

	assert_int_equal(aero_vehicle_wing_key(v, "main", "span_m", "wide", &err), -1);
	assert_string_equal(err.field, "span_m");
	assert_int_equal(aero_vehicle_wing_key(v, "main", "chord_m", "-3", &err), -1);
	assert_int_equal(aero_vehicle_wing_key(v, "main", "flaps", "1", &err), -1);
	assert_string_equal(err.field, "flaps");
	assert_int_equal(aero_vehicle_wing_key(v, "main", "airfoil", "naca12", &err), 0);
	assert_int_equal(aero_vehicle_aero_key(v, "method", "best", &err), -1);
	assert_string_equal(err.field, "method");
	assert_int_equal(aero_vehicle_aero_key(v, "hull_cd", "x", &err), -1);
	aero_vehicle_free(v);

	assert_null(build(missing, UTIL_ARRAY_LEN(missing), NULL, &err));
	assert_string_equal(err.field, "[wing main] chord_m");
	assert_null(build(clash, UTIL_ARRAY_LEN(clash), NULL, &err));
	assert_string_equal(err.field, "[wing main] te_height_m");
	assert_null(build(nofile, UTIL_ARRAY_LEN(nofile), NULL, &err));
	assert_string_equal(err.field, "[wing main] airfoil");
	assert_non_null(strstr(err.msg, "no-such-section.dat: cannot open"));

	v = aero_vehicle_new();
	assert_int_equal(aero_vehicle_wing_key(v, "main", "span_m", "1", &err), 0);
	assert_int_equal(aero_vehicle_wing_key(v, "main", "chord_m", "1", &err), 0);
	assert_int_equal(aero_vehicle_wing_key(v, "main", "airfoil", "naca12", &err), 0);
	assert_int_equal(aero_vehicle_wing_key(v, "main", "x_m", "0", &err), 0);
	assert_int_equal(aero_vehicle_wing_key(v, "main", "z_m", "0", &err), 0);
	assert_int_equal(aero_vehicle_finish(v, &hull, ".", &err), -1);
	assert_string_equal(err.field, "[wing main] airfoil");
	aero_vehicle_free(v);
}

/* [aero] channel = table gives the exact vehicle's forces within the
 * table's error (2e-5 in C'_L per wing, groundeffect.h) on a sweep of
 * states; channel takes only table or exact. */
static void
test_channel_table(void **state)
{
	struct util_err err;
	struct aero_vehicle *e = build(aamv, UTIL_ARRAY_LEN(aamv), "consistent", &err);
	struct aero_vehicle *t = aero_vehicle_new();
	struct aero_forces fe, ft;
	size_t i;
	int k;

	assert_non_null(e);
	assert_int_equal(aero_vehicle_aero_key(t, "channel", "fast", &err), -1);
	assert_string_equal(err.field, "channel");
	assert_int_equal(aero_vehicle_aero_key(t, "channel", "table", &err), 0);
	for (i = 0; i < UTIL_ARRAY_LEN(aamv); i++)
		assert_int_equal(aero_vehicle_wing_key(t, aamv[i].sec, aamv[i].key, aamv[i].val, &err), 0);
	assert_int_equal(aero_vehicle_finish(t, &hull, ".", &err), 0);
	for (k = 0; k < 200; k++) {
		struct aero_state s = { .speed_mps = 5.0 + 0.2 * k, .trim_rad = (0.5 + 0.04 * k) * DEG,
			.keel_depth_m = 0.8 - 0.004 * k };
		double q = 0.5 * 1.225 * s.speed_mps * s.speed_mps;

		assert_int_equal(aero_vehicle_forces(e, &s, &fe), aero_vehicle_forces(t, &s, &ft));
		assert_double_equal(ft.lift_n, fe.lift_n, 5e-5 * q * (36.0 + 9.0));
		assert_double_equal(ft.drag_n, fe.drag_n, 5e-5 * q * (36.0 + 9.0));
		assert_double_equal(ft.moment_nm, fe.moment_nm, 5e-5 * q * (36.0 + 9.0) * 7.0);
	}
	aero_vehicle_free(e);
	aero_vehicle_free(t);
}

/* [wing] polar = FILE, relative to the vehicle's directory: read in
 * finish, its errors name the polar file and line. */
static void
test_polar_key(void **state)
{
	char dir[] = "/tmp/test_aero_polarXXXXXX", path[256];
	struct util_err err;
	struct aero_vehicle *v;
	struct aero_state s = { .speed_mps = 20.0, .trim_rad = 2.0 * DEG, .keel_depth_m = 0.2 };
	struct aero_forces f;
	FILE *fp;
	static const char *wing[][2] = {
		{ "span_m", "4" }, { "chord_m", "1" }, { "airfoil", "naca4412" }, { "x_m", "0" },
		{ "te_height_m", "0.5" }, { "polar", "p.txt" },
	};
	size_t i;
	int bad;

	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof path, "%s/p.txt", dir);
	for (bad = 0; bad < 2; bad++) {
		assert_non_null(fp = fopen(path, "w"));
		fputs(bad ? "-6 -0.2 0.01\n0 0.4 zz\n8 1.2 0.012\n" :
		    "-6 -0.2 0.010\n0 0.4 0.006\n8 1.2 0.012\n", fp);
		fclose(fp);
		v = aero_vehicle_new();
		for (i = 0; i < UTIL_ARRAY_LEN(wing); i++)
			assert_int_equal(aero_vehicle_wing_key(v, "w", wing[i][0], wing[i][1], &err), 0);
		if (bad) {
			assert_int_equal(aero_vehicle_finish(v, &hull, dir, &err), -1);
			assert_string_equal(err.field, "[wing w] polar");
			assert_non_null(strstr(err.msg, "p.txt:2: cd: not a finite number"));
		} else {
			assert_int_equal(aero_vehicle_finish(v, &hull, dir, &err), 0);
			assert_int_equal(aero_vehicle_forces(v, &s, &f), AERO_OK);
			/* profile drag is the polar's at 2 deg: 0.006 + 0.25 * 0.006 */
			assert_double_equal(f.wing[0].cd - f.wing[0].cdi, 0.0075, 1e-12);
			{
				/* the speed's prepared terms leave a polar's drag alone */
				struct aero_speed sp;
				struct aero_forces g;

				assert_int_equal(aero_vehicle_speed_prepare(v, &s, &sp), AERO_OK);
				assert_int_equal(aero_vehicle_forces_at_speed(v, &sp, &s, &g), AERO_OK);
				assert_memory_equal(&f, &g, sizeof f);
			}
		}
		aero_vehicle_free(v);
	}
	remove(path);
	rmdir(dir);
}

/*
 * The speed's terms prepared once (aero_vehicle_forces_at_speed, as the
 * equilibrium calls it): bit for bit aero_vehicle_forces over attitudes
 * from clear of the water to a wing in it, at speeds whose Reynolds
 * numbers lie in and below the friction law's range (the range flag comes
 * from the prepared status), and with terms prepared for another speed or
 * air (then formed again); and given the trim's sine and cosine
 * (aero_vehicle_forces_at_trim).  Zero speed cannot be prepared.
 */
static void
test_forces_at_speed(void **state)
{
	static const double speeds[] = { 0.05, 3, 20, 37.7 };
	static const double trims_deg[] = { -3, 0.5, 4, 12 };
	static const double depths[] = { -0.5, 0, 0.3, 1.2 };
	struct util_err err;
	struct aero_vehicle *v = build(aamv, UTIL_ARRAY_LEN(aamv), NULL, &err);
	struct aero_speed sp, other;
	size_t i, j, k;

	assert_non_null(v);
	{
		struct aero_state s0 = { .speed_mps = 0 };

		assert_int_equal(aero_vehicle_speed_prepare(v, &s0, &sp), AERO_EINVAL);
		s0.speed_mps = 11;
		assert_int_equal(aero_vehicle_speed_prepare(v, &s0, &other), AERO_OK);
	}
	for (i = 0; i < UTIL_ARRAY_LEN(speeds); i++) {
		struct aero_state s = { .speed_mps = speeds[i] };

		assert_int_equal(aero_vehicle_speed_prepare(v, &s, &sp), AERO_OK);
		for (j = 0; j < UTIL_ARRAY_LEN(trims_deg); j++)
			for (k = 0; k < UTIL_ARRAY_LEN(depths); k++) {
				struct aero_forces a, b, c;
				int ra, rb, rc;

				s.trim_rad = trims_deg[j] * DEG;
				s.keel_depth_m = depths[k];
				s.nu_air_m2ps = 0;
				ra = aero_vehicle_forces(v, &s, &a);
				rb = aero_vehicle_forces_at_speed(v, &sp, &s, &b);
				rc = aero_vehicle_forces_at_speed(v, &other, &s, &c);
				assert_int_equal(ra, rb);
				assert_int_equal(ra, rc);
				assert_memory_equal(&a, &b, sizeof a);
				assert_memory_equal(&a, &c, sizeof a);
				/* with the trim's sine and cosine given */
				rb = aero_vehicle_forces_at_trim(v, &sp, &s, sin(s.trim_rad),
				    cos(s.trim_rad), &b);
				assert_int_equal(ra, rb);
				assert_memory_equal(&a, &b, sizeof a);
				if (speeds[i] < 0.1)	/* Re = 1e4 at 0.05 m/s on 3 m */
					assert_true(ra == AERO_OUT_OF_RANGE);
				s.nu_air_m2ps = 2e-5;	/* other air: formed again */
				ra = aero_vehicle_forces(v, &s, &a);
				rb = aero_vehicle_forces_at_speed(v, &sp, &s, &b);
				assert_int_equal(ra, rb);
				assert_memory_equal(&a, &b, sizeof a);
			}
	}
	aero_vehicle_free(v);
}

/*
 * aero_vehicle_suction_slope_bound_at_trim lets the heave note skip its
 * wing call where the wings in suction cannot lose lift fast enough for
 * several heave roots: its bound must hold wherever
 * aero_vehicle_forces_at_trim at the same state finds a wing in suction
 * (-suction_dlift_ddepth_npm <= bound, infinite where a wing is in the
 * water), and it must say 0 and 1 where aero_vehicle_suction_possible_at_trim
 * does.  test_suction_possible's wings and grid (both methods, two speeds,
 * trims -3..12 deg, keel depths -1..1.5 m).  The bound is the sums'
 * derivative taken term by term at the least gap, so it is loose (the
 * largest ratio seen is printed) but must bind somewhere: a bound without
 * its factor 2 or its dynamic pressure fails the first check, one left
 * infinite the count of finite bounds over states in suction.  The state's
 * own air density is the forces' (rho_air_kgpm3 > 0, else the vehicle's):
 * at 2.4 kg/m^3 the bound is exactly twice that at 1.2 (a doubling is
 * exact in binary, through q and each wing's term), which one reading the
 * vehicle's density alone fails.
 */
static void
test_suction_slope_bound(void **state)
{
	static const double speeds[] = { 12, 30 };
	struct util_err err;
	struct aero_speed sp;
	struct aero_forces f;
	double b, worst = 0.0;
	int n, m, i, j, k, rc, p, finite = 0;

	(void)state;
	for (n = 0; n < 2; n++)
		for (m = 0; m < 2; m++) {
			struct aero_vehicle *v = suction_vehicle(n, m, &err);

			assert_non_null(v);
			for (i = 0; i < 2; i++) {
				struct aero_state s = { .speed_mps = speeds[i] };

				assert_int_equal(aero_vehicle_speed_prepare(v, &s, &sp), AERO_OK);
				for (j = -12; j <= 48; j++)
					for (k = -50; k <= 75; k++) {
						double st, ct;

						suction_grid_state(&s, j, k, &st, &ct);
						assert_int_not_equal(aero_vehicle_forces_at_trim(v, &sp, &s, st, ct,
						    &f), AERO_EINVAL);
						rc = aero_vehicle_suction_slope_bound_at_trim(v, &s, st, ct, &b);
						p = aero_vehicle_suction_possible_at_trim(v, &s, st, ct);
						if (rc != p || !(b >= 0) || (rc == 0 && b != 0))
							fail_msg("vehicle %d %d, %g m/s, trim %.2f deg, keel %.2f m: "
							    "bound %d (%g), possible %d", n, m, s.speed_mps,
							    j * 0.25, s.keel_depth_m, rc, b, p);
						if (!f.suction)
							continue;
						if (rc != 1 || !(-f.suction_dlift_ddepth_npm <= b))
							fail_msg("vehicle %d %d, %g m/s, trim %.2f deg, keel %.2f m: "
							    "losing %g N/m, bound %d (%g)", n, m, s.speed_mps,
							    j * 0.25, s.keel_depth_m, -f.suction_dlift_ddepth_npm,
							    rc, b);
						if (isfinite(b) && b > 0) {
							struct aero_state s2 = s;
							double b1, b2;

							s2.rho_air_kgpm3 = 1.2;
							assert_int_equal(aero_vehicle_suction_slope_bound_at_trim(v, &s2,
							    st, ct, &b1), 1);
							s2.rho_air_kgpm3 = 2.4;
							assert_int_equal(aero_vehicle_suction_slope_bound_at_trim(v, &s2,
							    st, ct, &b2), 1);
							if (!(b2 == 2.0 * b1))
								fail_msg("bound %.17g at 2.4 kg/m^3, %.17g at 1.2", b2, b1);
						}
						if (isfinite(b)) {
							finite++;
							if (-f.suction_dlift_ddepth_npm / b > worst)
								worst = -f.suction_dlift_ddepth_npm / b;
						} else {
							assert_true(f.suction_dlift_ddepth_npm == -INFINITY);
						}
					}
			}
			aero_vehicle_free(v);
		}
	print_message("finite bounds in suction %d, largest loss / bound %.3f\n", finite, worst);
	assert_true(finite > 1000);
	{
		struct aero_vehicle *t = suction_table_vehicle();
		struct aero_state s = { .speed_mps = 20, .trim_rad = 1 * DEG, .keel_depth_m = 0.1 };

		assert_int_equal(aero_vehicle_suction_slope_bound_at_trim(t, &s, sin(s.trim_rad),
		    cos(s.trim_rad), &b), -1);
		aero_vehicle_free(t);
	}
}

/*
 * aero_vehicle_forces_at_trim_in forms the forces in the caller's struct:
 * every field aero_vehicle_forces_at_trim gives, to the bit, whatever the
 * struct held before (filled with 0xa5 bytes here, so a field it forgot
 * to set shows), the wings past nwings left as they were.  The default
 * vehicle's two wings (test_suction_possible's), both methods, trims -3..12
 * deg, keel depths -1..1.5 m, two speeds and no flow.  Fails with the
 * clear of suction or of the lift's sum left out.
 */
#define SAME_BITS(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)

static int
wing_same(const struct aero_wing_result *a, const struct aero_wing_result *b)
{
	return SAME_BITS(a->lift_n, b->lift_n) && SAME_BITS(a->drag_n, b->drag_n) &&
	    SAME_BITS(a->moment_nm, b->moment_nm) && SAME_BITS(a->height_te_m, b->height_te_m) &&
	    SAME_BITS(a->alpha_rad, b->alpha_rad) && SAME_BITS(a->cl, b->cl) &&
	    SAME_BITS(a->cd, b->cd) && SAME_BITS(a->cdi, b->cdi) && SAME_BITS(a->sigma, b->sigma) &&
	    a->in_ground_effect == b->in_ground_effect && a->suction == b->suction &&
	    SAME_BITS(a->dlift_dh_npm, b->dlift_dh_npm) && a->clamped == b->clamped &&
	    a->converging == b->converging && SAME_BITS(a->gap_min_m, b->gap_min_m) &&
	    a->status == b->status && a->range == b->range;
}

static void
test_forces_at_trim_in(void **state)
{
	static const double speeds[] = { 12, 30, 0 };
	struct util_err err;
	struct aero_speed sp;
	struct aero_forces a, b;
	unsigned char junk[sizeof(struct aero_wing_result)];
	int m, i, j, k, w, ra, rb, n = 0;

	(void)state;
	memset(junk, 0xa5, sizeof(junk));
	for (m = 0; m < 2; m++) {
		struct aero_vehicle *v = suction_vehicle(0, m, &err);

		assert_non_null(v);
		for (i = 0; i < 3; i++) {
			struct aero_state s = { .speed_mps = speeds[i] };

			if (speeds[i] > 0)
				assert_int_equal(aero_vehicle_speed_prepare(v, &s, &sp), AERO_OK);
			for (j = -12; j <= 48; j += 3)
				for (k = -50; k <= 75; k += 5) {
					double st, ct;

					suction_grid_state(&s, j, k, &st, &ct);
					ra = aero_vehicle_forces_at_trim(v, &sp, &s, st, ct, &a);
					memset(&b, 0xa5, sizeof(b));
					rb = aero_vehicle_forces_at_trim_in(v, &sp, &s, st, ct, &b);
					assert_int_equal(ra, rb);
					assert_int_not_equal(ra, AERO_EINVAL);
					assert_true(SAME_BITS(a.lift_n, b.lift_n) && SAME_BITS(a.drag_n, b.drag_n) &&
					    SAME_BITS(a.moment_nm, b.moment_nm) &&
					    SAME_BITS(a.hull_drag_n, b.hull_drag_n) && a.nwings == b.nwings &&
					    a.suction == b.suction &&
					    SAME_BITS(a.suction_dlift_ddepth_npm, b.suction_dlift_ddepth_npm) &&
					    SAME_BITS(a.converging_gap_m, b.converging_gap_m) &&
					    SAME_BITS(a.mach, b.mach) && a.status == b.status);
					assert_int_equal(b.nwings, 2);
					for (w = 0; w < 2; w++)
						assert_true(wing_same(&a.wing[w], &b.wing[w]));
					for (w = 2; w < AERO_MAX_WINGS; w++)
						assert_memory_equal(&b.wing[w], junk, sizeof(junk));
					n++;
				}
		}
		aero_vehicle_free(v);
	}
	assert_int_equal(n, 2 * 3 * 21 * 26);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_heights_follow_heave_and_trim),
		cmocka_unit_test(test_main_wing_first),
		cmocka_unit_test(test_forces_at_speed),
		cmocka_unit_test(test_suction_possible),
		cmocka_unit_test(test_suction_slope_bound),
		cmocka_unit_test(test_forces_at_trim_in),
		cmocka_unit_test(test_main_wing_forces_by_hand),
		cmocka_unit_test(test_tail_in_downwash),
		cmocka_unit_test(test_copy_and_scale),
		cmocka_unit_test(test_no_wings_and_zero_speed),
		cmocka_unit_test(test_bad_state_untouched),
		cmocka_unit_test(test_wing_touching_water),
		cmocka_unit_test(test_range_note),
		cmocka_unit_test(test_suction_flag),
		cmocka_unit_test(test_bad_keys),
		cmocka_unit_test(test_channel_table),
		cmocka_unit_test(test_polar_key),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
