/*
 * test_predict.c - vehicle files and the prediction of operating points:
 * the paper's prototype hull only at 14 m/s against the reference vector
 * (hydrodynamics.md section 4, [C]), continuity across the phase
 * boundaries, trend directions of the parametric study, model scale, the
 * status of out-of-range points, and bad vehicle files rejected with the
 * file, line and key.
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
#include "model/hydro.h"
#include "model/predict.h"
#include "model/vehicle.h"
#include "model/wing.h"
#include "tests/lib_vehicle.h"

#define DEG (M_PI / 180.0)

/* The reference vector's prototype: Table 2 plus VCG 0.8 m, thrust through the CG. */
static const char proto_ini[] =
    "[hull]\n"
    "length_m = 11\nbeam_m = 2.4\nmass_kg = 6600\nlcg_m = 3.7\nvcg_m = 0.8\n"
    "deadrise_deg = 18\ndraft_m = 0.772\nwaterline_length_m = 9.9\n"
    "entrance_half_angle_deg = 20\ntransom_area_ratio = 0.7\n"
    "[water]\ndensity_kgpm3 = 1025\nviscosity_m2ps = 1.19e-6\n"
    "[friction]\nline = ittc57\n"
    "[aero]\nhull_cd = 0\nfrontal_area_m2 = 3.6\n";	/* the reference has no air drag */

static void
assert_rel(double got, double want, double rel, const char *what)
{
	if (!(fabs(got - want) <= rel * fabs(want))) {
		print_error("%s: got %.6g, want %.6g +- %.3g %%\n", what, got, want, rel * 100);
		fail();
	}
}

static struct vehicle *
load(const char *text, const struct vehicle_override *ov, int nov)
{
	struct util_err e;
	struct vehicle *v;
	char buf[800];

	util_err_clear(&e);
	v = vehicle_load_text(text, "proto.ini", ".", ov, nov, &e);
	if (v == NULL)
		print_error("%s\n", util_err_str(&e, buf, sizeof(buf)));
	assert_non_null(v);
	return v;
}

static void
test_prototype_14(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct predict_point p;

	assert_int_equal(predict_point_at(v, PREDICT_FULL, 14.0, NULL, &p), PREDICT_OK);
	assert_string_equal(p.phase, "planing");
	assert_rel(p.trim_rad / DEG, 5.19, 0.01, "tau");
	assert_rel(p.lambda, 2.39, 0.01, "lambda");
	/* the reference's R_T is Delta tan tau + D_f / cos tau; eq. 21 adds the spray */
	assert_rel(p.r_hydro_n - p.spray_n, 8962, 0.01, "R_T");
	assert_rel(p.spray_n, 328, 0.01, "whisker spray");
	assert_rel(p.fn_vol, 14.0 / sqrt(9.81 * cbrt(6600.0 / 1025)), 1e-12, "Fn_vol");
	assert_true(p.iterations > 0 && p.iterations < 60);
	assert_true(fabs(p.residual) < 1.0);	/* N m, of moments ~ 1e5 N m */
	vehicle_free(v);
}

/* Continuity across the phase boundaries Fn_vol 1 and 2 (the blends). */
static void
test_phase_continuity(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct predict_point a, b;
	static const double fns[] = { 1.0, 2.0 };
	size_t i;

	for (i = 0; i < 2; i++) {
		double s = vehicle_speed_at_fn(v, PREDICT_FULL, fns[i]);

		assert_true(predict_point_at(v, PREDICT_FULL, s * (1 - 1e-6), NULL, &a) >= 0);
		assert_true(predict_point_at(v, PREDICT_FULL, s * (1 + 1e-6), NULL, &b) >= 0);
		assert_string_not_equal(a.phase, b.phase);
		assert_rel(b.r_total_n, a.r_total_n, 1e-3, "R across the boundary");
		assert_true(fabs(b.trim_rad - a.trim_rad) < 0.01 * DEG);
	}
	/* and the pre-planing band is monotone where the hump builds */
	{
		double prev = 0;
		int k;

		for (k = 0; k <= 20; k++) {
			double s = vehicle_speed_at_fn(v, PREDICT_FULL, 1.0 + 0.05 * k);

			assert_true(predict_point_at(v, PREDICT_FULL, s, NULL, &a) >= 0);
			assert_true(a.r_total_n > prev);
			prev = a.r_total_n;
		}
	}
	vehicle_free(v);
}

static double
at_fn(struct vehicle *v, double fn, double *trim_deg)
{
	struct predict_point p;

	assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
	    NULL, &p) >= 0);
	assert_true(p.status != PREDICT_NO_EQUILIBRIUM);
	*trim_deg = p.trim_rad / DEG;
	return p.r_over_w;
}

/* Savitsky-Brown's input for proto_ini's hull, from its vehicle_info. */
static void
proto_savbrown_in(const struct vehicle_info *vi, struct savbrown_in *in)
{
	memset(in, 0, sizeof *in);
	in->volume_m3 = vi->volume_m3;
	in->lwl_m = vi->lwl_m;
	in->beam_m = vi->beam_m;
	in->entrance_half_angle_deg = 20;	/* proto_ini */
	in->transom_area_ratio = 0.7;
	in->wetted_area_m2 = vi->wetted_area_m2;
	in->g_mps2 = vi->g_mps2;
	in->viscosity_m2ps = vi->viscosity_m2ps;
	in->line = FRICTION_ITTC57;
	in->dcf = vi->dcf;
}

/*
 * The blend windows the README states (section predict): Savitsky-Brown
 * alone from Fn_vol 1.2 to 1.8, reaching the planing equilibrium only over
 * 1.8-2.0; displacement friction into Savitsky-Brown over 1.0-1.2.  Hull
 * only (no wings, so the water-borne load is W): at Fn_vol 1.3, 1.5 and
 * 1.79 R_hydro is savbrown_resistance's R/Delta times W, computed here
 * from the same hull (1e-12); at 1.1 and 1.9 it is not (inside a blend).
 */
static void
test_blend_windows(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct vehicle_info vi;
	static const double pure[] = { 1.3, 1.5, 1.79 }, mixed[] = { 1.1, 1.9 };
	struct savbrown_in in;
	struct savbrown_out sb;
	struct predict_point p;
	size_t i;

	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &vi), 0);
	proto_savbrown_in(&vi, &in);
	for (i = 0; i < 5; i++) {
		double fn = i < 3 ? pure[i] : mixed[i - 3];

		in.fn_vol = fn;
		assert_true(savbrown_resistance(&in, &sb) >= 0);
		assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
		    NULL, &p) >= 0);
		assert_string_equal(p.phase, "pre-planing");
		if (i < 3)
			assert_rel(p.r_hydro_n, sb.r_over_w * vi.weight_n, 1e-12, "Savitsky-Brown alone");
		else
			assert_true(fabs(p.r_hydro_n / (sb.r_over_w * vi.weight_n) - 1) > 1e-3);
	}
	vehicle_free(v);
}

/*
 * The blends of predict.c by hand, where the smoothstep s(x) = 3x^2 - 2x^3
 * is exactly 1/2 (x = 1/2), hull only (the water-borne load is W):
 *  - Fn_vol 1.1: R_hydro = (R_F + R/Delta W) / 2, R_F the displacement
 *    friction (holtrop_friction, form factor 1), friction = R_F;
 *  - Fn_vol 1.9: R_hydro = (R/Delta W + D + D_spray) / 2 and friction =
 *    (R_F + D_f / cos tau) / 2 from the planing equilibrium at that speed
 *    (equilibrium_planing), spray = D_spray / 2;
 *  - Fn_vol 1.5: trim, lambda (and the keel depth, which only the wings
 *    see) halfway from the static ones (L_WL / b) to the Fn_vol 2 anchor's.
 * To rounding (1e-12; the equilibrium is the same solve, to the bit).
 */
static void
test_blend_by_hand(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	const struct vehicle_scale *sc = &v->full;
	struct vehicle_info vi;
	struct savbrown_in in;
	struct savbrown_out sb;
	struct holtrop_friction_out hf;
	struct equilibrium_result r;
	struct predict_point p;
	double spd;

	(void)state;
	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &vi), 0);
	proto_savbrown_in(&vi, &in);

	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.1);
	in.fn_vol = 1.1;
	assert_true(savbrown_resistance(&in, &sb) >= 0);
	assert_true(holtrop_friction(spd, vi.lwl_m, vi.wetted_area_m2, sc->density_kgpm3,
	    sc->viscosity_m2ps, FRICTION_ITTC57, sc->dcf, 1.0, &hf) >= 0);
	assert_true(predict_point_at(v, PREDICT_FULL, spd, NULL, &p) >= 0);
	assert_rel(p.r_hydro_n, 0.5 * (hf.rf_n + sb.r_over_w * vi.weight_n), 1e-12, "R at Fn_vol 1.1");
	assert_rel(p.friction_n, hf.rf_n, 1e-12, "friction at Fn_vol 1.1");

	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.9);
	in.fn_vol = 1.9;
	assert_true(savbrown_resistance(&in, &sb) >= 0);
	assert_true(holtrop_friction(spd, vi.lwl_m, vi.wetted_area_m2, sc->density_kgpm3,
	    sc->viscosity_m2ps, FRICTION_ITTC57, sc->dcf, 1.0, &hf) >= 0);
	assert_true(equilibrium_planing(v, sc, spd, sc->density_kgpm3, sc->viscosity_m2ps, 1e-5,
	    100, &r) >= 0);
	assert_false(r.airborne);
	assert_true(predict_point_at(v, PREDICT_FULL, spd, NULL, &p) >= 0);
	assert_rel(p.r_hydro_n, 0.5 * (sb.r_over_w * vi.weight_n + r.bal.drag_n + r.spray_n), 1e-12,
	    "R at Fn_vol 1.9");
	assert_rel(p.friction_n, 0.5 * (hf.rf_n + r.att.friction_n / cos(r.att.trim_rad)), 1e-12,
	    "friction at Fn_vol 1.9");
	assert_rel(p.spray_n, 0.5 * r.spray_n, 1e-12, "spray at Fn_vol 1.9");

	assert_true(sc->anchor.status >= 0);
	assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 1.5), NULL,
	    &p) >= 0);
	assert_rel(p.trim_rad, 0.5 * (sc->hull.static_trim_rad + sc->anchor.trim_rad), 1e-12,
	    "trim at Fn_vol 1.5");
	assert_rel(p.lambda, 0.5 * (vi.lwl_m / vi.beam_m + sc->anchor.lambda), 1e-12,
	    "lambda at Fn_vol 1.5");
	vehicle_free(v);
}

/*
 * With wings (the default vehicle at Fn_vol 1.5, pure Savitsky-Brown, s =
 * 1/2): the resistance is R/Delta times the water-borne load W - L_aero,
 * not W (paper eq. 16 on Delta_h), and the air forces are those at the
 * blended attitude, the keel depth halfway from the static one (draft +
 * L_WL/2 tan(static trim), predict.c) to the Fn_vol 2 anchor's.  To
 * rounding; the wings carry more than 1 % of W there and the depth moves
 * their lift, so neither term is idle.
 */
static void
test_blend_with_wings(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	const struct vehicle_scale *sc = &v->full;
	const struct vehicle_hull *h = &sc->hull;
	struct vehicle_info vi;
	struct savbrown_in in;
	struct savbrown_out sb;
	struct predict_point p;
	struct aero_forces af, af_static;
	double spd, depth, depth_static;

	(void)state;
	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &vi), 0);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.5);
	assert_true(predict_point_at(v, PREDICT_FULL, spd, NULL, &p) >= 0);
	assert_string_equal(p.phase, "pre-planing");
	memset(&in, 0, sizeof in);
	in.fn_vol = p.fn_vol;
	in.volume_m3 = vi.volume_m3;
	in.lwl_m = h->lwl_m;
	in.beam_m = h->beam_m;
	in.entrance_half_angle_deg = h->entrance_half_angle_deg;
	in.transom_area_ratio = h->transom_area_ratio;
	in.wetted_area_m2 = h->wetted_area_m2;
	in.g_mps2 = vi.g_mps2;
	in.viscosity_m2ps = sc->viscosity_m2ps;
	in.line = v->line;
	in.dcf = sc->dcf;
	assert_true(savbrown_resistance(&in, &sb) >= 0);
	assert_true(p.aero_lift_n > 0.01 * vi.weight_n);
	assert_rel(p.hydro_load_n, vi.weight_n - p.aero_lift_n, 1e-12, "water-borne load");
	assert_rel(p.r_hydro_n, sb.r_over_w * (vi.weight_n - p.aero_lift_n), 1e-12,
	    "R/Delta on W - L_aero");
	depth_static = h->draft_m + 0.5 * h->lwl_m * tan(h->static_trim_rad);
	depth = 0.5 * (depth_static + sc->anchor.keel_depth_m);
	assert_int_equal(equilibrium_aero_at(sc, spd, p.trim_rad, depth, &af) >= 0, 1);
	assert_int_equal(equilibrium_aero_at(sc, spd, p.trim_rad, depth_static, &af_static) >= 0, 1);
	assert_rel(p.aero_lift_n, af.lift_n, 1e-12, "air lift at the blended depth");
	assert_true(fabs(af_static.lift_n / af.lift_n - 1) > 1e-6);
	vehicle_free(v);
}

/*
 * Trend directions of the paper's hydrodynamic and inertial families
 * (Figs 17-22), hull only here: deadrise up gives higher trim and R/W;
 * mass up gives higher trim; LCG forward gives lower trim and R/W near
 * the hump.
 */
static void
test_trends_hull(void **state)
{
	struct vehicle_override ov;
	struct vehicle *v;
	double t[3], r[3];
	static const char *dr[] = { "10", "20", "30" }, *ms[] = { "4500", "6600", "7500" };
	static const char *lcg[] = { "3.0", "3.7", "4.7" };
	int i;

	for (i = 0; i < 3; i++) {
		ov.key = "hull.deadrise_deg";
		ov.value = dr[i];
		v = load(proto_ini, &ov, 1);
		r[i] = at_fn(v, 3.0, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[0] < t[1] && t[1] < t[2]);
	assert_true(r[0] < r[1] && r[1] < r[2]);
	for (i = 0; i < 3; i++) {
		ov.key = "hull.mass_kg";
		ov.value = ms[i];
		v = load(proto_ini, &ov, 1);
		r[i] = at_fn(v, 3.0, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[0] < t[1] && t[1] < t[2]);
	for (i = 0; i < 3; i++) {
		ov.key = "hull.lcg_m";
		ov.value = lcg[i];
		v = load(proto_ini, &ov, 1);
		r[i] = at_fn(v, 2.5, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[2] < t[1] && t[1] < t[0]);
	assert_true(r[2] < r[1]);
}

static void
test_model_scale(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct vehicle_info mi, fi;
	struct predict_point pm, pf;

	assert_int_equal(vehicle_info_at(v, PREDICT_MODEL, &mi), 0);
	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &fi), 0);
	/* hydrodynamics.md section 6: 1.805 kg in fresh water at 1/15.28 */
	assert_rel(mi.mass_kg, 1.805, 2e-3, "model mass");
	assert_rel(mi.length_m, 0.72, 1e-3, "model length");
	assert_rel(vehicle_speed_at_fn(v, PREDICT_MODEL, 2.0), 2.19, 5e-3, "Fn 2 model speed");
	assert_rel(vehicle_fn_at_speed(v, PREDICT_MODEL, 8 * 1852.0 / 3600), 3.77, 5e-3,
	    "8 kn model Fn");
	/* At equal Fn, model R/W 20-45 % above the ship's (friction scale effect). */
	assert_true(predict_point_at(v, PREDICT_MODEL, vehicle_speed_at_fn(v, PREDICT_MODEL, 3),
	    NULL, &pm) >= 0);
	assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 3),
	    NULL, &pf) >= 0);
	assert_rel(pm.fn_vol, pf.fn_vol, 1e-9, "same Fn");
	assert_true(pm.r_over_w > 1.20 * pf.r_over_w && pm.r_over_w < 1.45 * pf.r_over_w);
	vehicle_free(v);
}

/*
 * The hull's air drag at both scales (paper eq. 17, D_ah = q_air A_h C_Dah,
 * acting through the CG): the model's frontal area is the ship's over the
 * scale squared, its speed at equal Fn_vol the ship's over the root of the
 * scale, in the same air, so each scale's drag is eq. 17 with its own A_h
 * and V (a model area over the scale alone passed every other test).  A
 * hull-only vehicle has no other air force.  Tolerance 1e-9: the same
 * arithmetic in another order.
 */
static void
test_hull_air_drag_scaled(void **state)
{
	static const char air[] = "[aero]\nhull_cd = 0.7\nfrontal_area_m2 = 3.6\nrho_air_kgpm3 = 1.2\n";
	char ini[sizeof(proto_ini) + sizeof(air)];
	const double scale = 15.28, area_m2 = 3.6, cd = 0.7, rho_kgpm3 = 1.2;
	struct vehicle *v;
	struct predict_point pm, pf;
	double vm_mps, vf_mps;

	(void)state;
	snprintf(ini, sizeof(ini), "%.*s%s", (int)(strstr(proto_ini, "[aero]") - proto_ini),
	    proto_ini, air);
	v = load(ini, NULL, 0);
	vm_mps = vehicle_speed_at_fn(v, PREDICT_MODEL, 3.0);
	vf_mps = vehicle_speed_at_fn(v, PREDICT_FULL, 3.0);
	assert_rel(vf_mps / vm_mps, sqrt(scale), 1e-9, "Froude speed ratio");
	assert_true(predict_point_at(v, PREDICT_MODEL, vm_mps, NULL, &pm) >= 0);
	assert_true(predict_point_at(v, PREDICT_FULL, vf_mps, NULL, &pf) >= 0);
	assert_rel(pf.aero_drag_n, 0.5 * rho_kgpm3 * vf_mps * vf_mps * area_m2 * cd, 1e-9,
	    "ship's hull air drag");
	assert_rel(pm.aero_drag_n, 0.5 * rho_kgpm3 * vm_mps * vm_mps * area_m2 / (scale * scale) * cd,
	    1e-9, "model's hull air drag");
	vehicle_free(v);
}

static void
test_status(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct predict_point p;
	struct predict_opts o;

	memset(&p, 0x5a, sizeof(p));
	/* Fast and hull only: trim below Savitsky's 2 deg. */
	assert_int_equal(predict_point_at(v, PREDICT_FULL, 40.0, NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_non_null(strstr(p.range_note, "tau"));
	assert_true(isfinite(p.r_total_n) && p.r_total_n > 0);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, -1.0, NULL, &p), PREDICT_EINVAL);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, NAN, NULL, &p), PREDICT_EINVAL);
	assert_int_equal(predict_point_at(v, (enum predict_scale)5, 10, NULL, &p), PREDICT_EINVAL);
	predict_opts_default(&o);
	o.tol_trim_rad = 0;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, 14, &o, &p), PREDICT_EINVAL);
	/* at rest: no resistance, displacement, static trim */
	assert_int_equal(predict_point_at(v, PREDICT_FULL, 0, NULL, &p), PREDICT_OK);
	assert_string_equal(p.phase, "displacement");
	assert_true(p.r_total_n == 0);
	/* a water override changes the friction, hence R */
	predict_opts_default(&o);
	o.viscosity_m2ps = 1.0e-6;
	{
		struct predict_point q;

		assert_true(predict_point_at(v, PREDICT_FULL, 14, &o, &q) >= 0);
		assert_true(predict_point_at(v, PREDICT_FULL, 14, NULL, &p) >= 0);
		assert_true(q.friction_n < p.friction_n);
	}
	assert_string_equal(predict_status_name(PREDICT_AIRBORNE), "airborne");
	vehicle_free(v);
}

/* Bad files: each names the file, the line and the key. */
static void
test_bad_files(void **state)
{
	static const struct {
		const char *text;
		int line;
		const char *field;
	} bad[] = {
		{ "[hull]\nlength_m = 11\nbeam_m = wide\n", 3, "hull.beam_m" },
		{ "[hull]\nlength_m = 11\ncolour = red\n", 3, "hull.colour" },
		{ "[hull]\nlength_m = 11\n[hul]\nbeam_m = 2\n", 4, "hul.beam_m" },
		/* the INI front end's "given twice in [hull] (line 2 too)" */
		{ "[hull]\nlength_m = 11\nlength_m = 12\n", 3, "length_m" },
		{ "[hull]\nlength_m = 11\ndeadrise_deg = 60\n", 3, "hull.deadrise_deg" },
		/* after the 11 lines of a complete [hull] (the cross-key checks) */
		{ "[friction]\nline = blasius\n", 13, "friction.line" },
		{ "[water]\nkind = brackish\n", 13, "water.kind" },
		{ "[water]\ntemperature_c = 45\nkind = sea\n", 13, "water.temperature_c" },
		{ "[water]\ntemperature_c = 10\ndensity_kgpm3 = 1000\n", 13,
		    "water.temperature_c" },
		/* kind beside both density and viscosity had been read and ignored */
		{ "[water]\ndensity_kgpm3 = 1025\nviscosity_m2ps = 1.19e-6\nkind = fresh\n", 15,
		    "water.kind" },
		{ "[model]\nkind = sea\ndensity_kgpm3 = 999\nviscosity_m2ps = 1.14e-6\n", 13,
		    "model.kind" },
		{ "[hull]\nlength_m = 11\n", 0, "hull.beam_m" },
	};
	char lcg_bad[sizeof(proto_ini) + 32];
	struct util_err e;
	size_t i;

	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		char text[600];

		if (bad[i].text[0] == '[' && bad[i].text[1] != 'h')
			snprintf(text, sizeof(text), "%.*s%s", (int)(strstr(proto_ini, "[water]") -
			    proto_ini), proto_ini, bad[i].text);
		else
			snprintf(text, sizeof(text), "%s", bad[i].text);
		util_err_clear(&e);
		assert_null(vehicle_load_text(text, "bad.ini", ".", NULL, 0, &e));
		assert_string_equal(e.file, "bad.ini");
		if (bad[i].line)
			assert_int_equal(e.line, bad[i].line);
		assert_string_equal(e.field, bad[i].field);
		assert_true(e.msg[0] != '\0');
	}
	/* a cross-key check finds the line of the key too: LCG beyond the length */
	snprintf(lcg_bad, sizeof(lcg_bad), "%s", proto_ini);
	memcpy(strstr(lcg_bad, "lcg_m = 3.7"), "lcg_m = 12.", 11);
	util_err_clear(&e);
	assert_null(vehicle_load_text(lcg_bad, "lcg.ini", ".", NULL, 0, &e));
	assert_int_equal(e.line, 5);
	assert_string_equal(e.field, "hull.lcg_m");
	/*
	 * A frontal area of 0 passed the key's old range 0 .. 1e4 and was then
	 * refused by the aerodynamics module with no line ("give
	 * frontal_area_m2"): it is refused at its line with the range now (no
	 * air drag is [aero] hull_cd = 0, README section predict).
	 */
	snprintf(lcg_bad, sizeof(lcg_bad), "[hull]\nfrontal_area_m2 = 0\n%s", proto_ini + 7);
	util_err_clear(&e);
	assert_null(vehicle_load_text(lcg_bad, "fa.ini", ".", NULL, 0, &e));
	print_message("%s:%d: %s: %s\n", e.file, e.line, e.field, e.msg);
	assert_int_equal(e.line, 2);
	assert_string_equal(e.field, "hull.frontal_area_m2");
	assert_non_null(strstr(e.msg, "outside the accepted"));
	/*
	 * Two overrides of one key: the vehicle's own list of keys given
	 * refused them for a key the file lacks; the INI front end sees only
	 * the file, so the loader refuses them itself, whether the file has
	 * the key (mass_kg) or not (g_mps2).
	 */
	{
		const struct vehicle_override two[][2] = {
			{ { "hull.mass_kg", "7000" }, { "hull.mass_kg", "8000" } },
			{ { "environment.g_mps2", "9.8" }, { "environment.g_mps2", "9.7" } },
		};
		size_t k;

		for (k = 0; k < sizeof(two) / sizeof(two[0]); k++) {
			util_err_clear(&e);
			assert_null(vehicle_load_text(proto_ini, "o.ini", ".", two[k], 2, &e));
			assert_string_equal(e.field, two[k][0].key);
			assert_non_null(strstr(e.msg, "given twice (override)"));
		}
	}
	/* wing keys: the aerodynamics module's refusals keep file, line and key */
	{
		char text[900];

		snprintf(text, sizeof(text), "%s[wing main]\nspan_m = 12\nchord_m = 3x\n", proto_ini);
		util_err_clear(&e);
		assert_null(vehicle_load_text(text, "w.ini", ".", NULL, 0, &e));
		assert_string_equal(e.file, "w.ini");
		assert_int_equal(e.line, 22);
		assert_string_equal(e.field, "[wing main] chord_m");
		/* a refusal at finish (a zero-thickness section) finds its key's line */
		snprintf(text, sizeof(text), "%s[wing main]\nspan_m = 12\nchord_m = 3\n"
		    "airfoil = naca0000\nx_m = 0\nte_height_m = 0.3\n", proto_ini);
		util_err_clear(&e);
		assert_null(vehicle_load_text(text, "w.ini", ".", NULL, 0, &e));
		assert_int_equal(e.line, 23);
		assert_string_equal(e.field, "[wing main] airfoil");
	}
	/* an override of an unknown key, and a malformed one */
	{
		struct vehicle_override ov = { "hull.colour", "red" };

		util_err_clear(&e);
		assert_null(vehicle_load_text(proto_ini, "p.ini", ".", &ov, 1, &e));
		assert_string_equal(e.field, "hull.colour");
		ov.key = "nodot";
		util_err_clear(&e);
		assert_null(vehicle_load_text(proto_ini, "p.ini", ".", &ov, 1, &e));
		assert_string_equal(e.field, "nodot");
	}
	/* and through a real file */
	{
		char path[] = "/tmp/test_predict_XXXXXX";
		int fd = mkstemp(path);
		FILE *f;

		assert_true(fd >= 0);
		f = fdopen(fd, "w");
		assert_non_null(f);
		fputs("[hull]\nlength_m = 11\nbeam_m = 2.4x\n", f);
		fclose(f);
		util_err_clear(&e);
		assert_null(vehicle_load(path, &e));
		assert_string_equal(e.file, path);
		assert_int_equal(e.line, 3);
		assert_string_equal(e.field, "hull.beam_m");
		unlink(path);
		util_err_clear(&e);
		assert_null(vehicle_load(path, &e));
		assert_string_equal(e.file, path);
	}
}

/*
 * A roughness allowance so negative that C_F + Delta C_F < 0 gave the
 * hull a friction force pushing it forward, status ok or a range note
 * that said nothing of it: roughness_allowance = -0.002 (the key's old
 * lower bound) on the prototype hull gave friction_n -29 N at Fn_vol 7.5
 * and -1,781 N at 11.5.  The loader refuses an allowance below -C_F(1e10)
 * of the file's line (the least C_F inside its fitted Re 1e5..1e10:
 * 0.075 / 64 = 0.001171875 for ITTC-57, 0.0011720 for Schoenherr,
 * solved by bisection outside this code), naming the file, line and key;
 * just above that bound no point of a sweep to Fn_vol 12 has negative
 * friction.
 */
static void
test_roughness_allowance_bound(void **state)
{
	static const struct {
		const char *text;
		int ok;
	} cases[] = {
		{ "[friction]\nline = ittc57\nroughness_allowance = -0.002\n", 0 },
		{ "[friction]\nline = ittc57\nroughness_allowance = -0.001172\n", 0 },
		{ "[friction]\nline = schoenherr\nroughness_allowance = -0.001173\n", 0 },
		{ "[friction]\nline = ittc57\nroughness_allowance = -0.00117\n", 1 },
		{ "[friction]\nline = schoenherr\nroughness_allowance = -0.00117\n", 1 },
		/*
		 * the bound itself is taken ("at least", README section predict),
		 * 1e-11 below it is not: -0.075 / 64 is the double nearest
		 * -0.001171875, as the loader's C_F(1e10) is (log10 1e10 = 10)
		 */
		{ "[friction]\nline = ittc57\nroughness_allowance = -0.001171875\n", 1 },
		{ "[friction]\nline = ittc57\nroughness_allowance = -0.00117187501\n", 0 },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		char text[700];
		struct util_err e;
		struct vehicle *v;
		int k;

		snprintf(text, sizeof(text), "%.*s%s", (int)(strstr(proto_ini, "[friction]") -
		    proto_ini), proto_ini, cases[i].text);
		util_err_clear(&e);
		v = vehicle_load_text(text, "r.ini", ".", NULL, 0, &e);
		if (!cases[i].ok) {
			print_message("%s: %d: %s: %s\n", e.file, e.line, e.field, e.msg);
			assert_null(v);
			assert_string_equal(e.file, "r.ini");
			assert_int_equal(e.line, 17);
			assert_string_equal(e.field, "friction.roughness_allowance");
			continue;
		}
		assert_non_null(v);
		for (k = 1; k <= 48; k++) {
			struct predict_point p;

			assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v,
			    PREDICT_FULL, 0.25 * k), NULL, &p) >= 0);
			if (!(p.friction_n >= 0))
				fail_msg("%s Fn_vol %.2f: friction %g N", cases[i].text, 0.25 * k,
				    p.friction_n);
		}
		vehicle_free(v);
	}
}

/*
 * The prototype hull with a given wetted area (25 m^2, so that the
 * displacement friction is 0.5 rho S V^2 C_F with nothing estimated from
 * the water), no wings and no air drag, then TAIL ([water] .. [model]).
 */
static struct vehicle *
env_vehicle(const char *water, const char *line, const char *model, const char *env)
{
	char text[900];

	snprintf(text, sizeof(text), "%.*swetted_area_m2 = 25\n%s[friction]\nline = %s\n%s%s"
	    "[aero]\nhull_cd = 0\nfrontal_area_m2 = 3.6\n", (int)(strstr(proto_ini, "[water]") -
	    proto_ini), proto_ini, water, line, model, env);
	return load(text, NULL, 0);
}

/* ITTC-57, C_F = 0.075 / (log10 Re - 2)^2 (paper eq. 15) */
static double
ittc57_cf(double re)
{
	return 0.075 / ((log10(re) - 2.0) * (log10(re) - 2.0));
}

/*
 * Schoenherr, 0.242 / sqrt(C_F) = log10(Re C_F), solved here by bisection
 * in C_F (the left side falls and the right rises with C_F, one root in
 * 1e-4 .. 1e-2 for Re 1e5 .. 1e10), not by friction.c's Newton in
 * 1 / sqrt(C_F).
 */
static double
schoenherr_cf(double re)
{
	double lo = 1e-4, hi = 1e-2;
	int i;

	for (i = 0; i < 200; i++) {
		double m = 0.5 * (lo + hi);

		if (0.242 / sqrt(m) - log10(re * m) > 0)
			lo = m;
		else
			hi = m;
	}
	return 0.5 * (lo + hi);
}

/*
 * The water's temperature_c and kind, [model]'s, the friction line and
 * [environment] g_mps2 reach the predictions, each against a calculation
 * of its own at a displacement point (Fn_vol < 1: friction on the static
 * wetted area, R_F = 0.5 rho S V^2 C_F, eq. 15; Fn_vol = V / sqrt(g
 * vol^(1/3)), eq. 14), with the water's properties from the ITTC tables,
 * not from water.c:
 *  - fresh water at 15 C, ITTC 7.5-02-01-03 (2011): 999.1026 kg/m^3,
 *    1.1386e-6 m^2/s, and at 20 C 998.2067 kg/m^3, 1.0034e-6 m^2/s (the
 *    table's 5 figures: 0.005 % on nu, so 1e-4 on friction);
 *  - sea water at 15 C, the same procedure's table: 1026.02 kg/m^3,
 *    1.18831e-6 m^2/s; water.c uses the ITTC quadratic fits, within 0.1 %
 *    of the table (test_hydro), so 2e-3 on friction;
 *  - g 9.80665 against 9.81: friction does not depend on g, so R/W goes as
 *    1/g exactly (ratio 9.81 / 9.80665) and Fn_vol as 1/sqrt(g), to 1e-12;
 *  - Schoenherr: the friction against the bisection above at that Re, to
 *    1e-9 (friction.c's Newton converges far below that).
 * Full scale at 2 m/s (Fn_vol 0.47), model scale at 0.5 m/s (Fn_vol 0.46,
 * Re 2.8e5, inside the lines' 1e5 .. 1e10).
 */
static void
test_environment_reaches_prediction(void **state)
{
	static const struct {
		const char *water, *model, *line;
		double rho, nu, rho_m, nu_m, rel;
		int schoenherr;
	} cases[] = {
		{ "[water]\ntemperature_c = 15\nkind = fresh\n",
		    "[model]\ntemperature_c = 20\nkind = fresh\n", "ittc57",
		    999.1026, 1.1386e-6, 998.2067, 1.0034e-6, 1e-4, 0 },
		{ "[water]\ntemperature_c = 15\nkind = sea\n", "[model]\nkind = sea\n", "ittc57",
		    1026.02, 1.18831e-6, 1026.02, 1.18831e-6, 2e-3, 0 },
		{ "[water]\nkind = sea\n", "[model]\ntemperature_c = 15\n", "schoenherr",
		    1026.02, 1.18831e-6, 999.1026, 1.1386e-6, 2e-3, 1 },
		/* the pair itself, for Schoenherr alone to 1e-9 */
		{ "[water]\ndensity_kgpm3 = 1025\nviscosity_m2ps = 1.19e-6\n",
		    "[model]\ndensity_kgpm3 = 999.1\nviscosity_m2ps = 1.14e-6\n", "schoenherr",
		    1025, 1.19e-6, 999.1, 1.14e-6, 1e-9, 1 },
	};
	const double s = 15.28, lwl = 9.9, area = 25, mass = 6600, g = 9.81;
	struct predict_point p, pg;
	struct vehicle *v, *vg;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		double cf, re, want;

		v = env_vehicle(cases[i].water, cases[i].line, cases[i].model, "");
		/* full scale */
		assert_int_equal(predict_point_at(v, PREDICT_FULL, 2.0, NULL, &p), PREDICT_OK);
		assert_string_equal(p.phase, "displacement");
		re = 2.0 * lwl / cases[i].nu;
		cf = cases[i].schoenherr ? schoenherr_cf(re) : ittc57_cf(re);
		want = 0.5 * cases[i].rho * area * 2.0 * 2.0 * cf;
		print_message("%s %s: full R_F %.6g N (want %.6g)\n", cases[i].water,
		    cases[i].line, p.friction_n, want);
		assert_rel(p.friction_n, want, cases[i].rel, "full-scale friction");
		assert_rel(p.fn_vol, 2.0 / sqrt(g * cbrt(mass / cases[i].rho)), cases[i].rel,
		    "full-scale Fn_vol");
		/* model scale: lengths / s, areas / s^2, in the tank's water */
		assert_int_equal(predict_point_at(v, PREDICT_MODEL, 0.5, NULL, &p), PREDICT_OK);
		re = 0.5 * lwl / s / cases[i].nu_m;
		cf = cases[i].schoenherr ? schoenherr_cf(re) : ittc57_cf(re);
		want = 0.5 * cases[i].rho_m * area / (s * s) * 0.5 * 0.5 * cf;
		print_message("  model R_F %.6g N (want %.6g)\n", p.friction_n, want);
		assert_rel(p.friction_n, want, cases[i].rel, "model friction");
		vehicle_free(v);
	}
	/* g: the same hull, standard gravity against the paper's 9.81 */
	v = env_vehicle("", "ittc57", "", "");
	vg = env_vehicle("", "ittc57", "", "[environment]\ng_mps2 = 9.80665\n");
	assert_int_equal(predict_point_at(v, PREDICT_FULL, 2.0, NULL, &p), PREDICT_OK);
	assert_int_equal(predict_point_at(vg, PREDICT_FULL, 2.0, NULL, &pg), PREDICT_OK);
	assert_rel(pg.weight_n, mass * 9.80665, 1e-12, "weight at g 9.80665");
	assert_rel(pg.friction_n, p.friction_n, 1e-12, "friction independent of g");
	assert_rel(pg.r_over_w / p.r_over_w, 9.81 / 9.80665, 1e-12, "R/W ratio");
	assert_rel(pg.fn_vol / p.fn_vol, sqrt(9.81 / 9.80665), 1e-12, "Fn_vol ratio");
	vehicle_free(v);
	vehicle_free(vg);
}

/*
 * A value that only the checks after the parse refuse (LCG beyond the
 * length, a waterline longer than the hull, a friction line or water kind
 * not known, temperature with density, a wing section with no thickness)
 * was named with the file's line of the key and no word of --vary, as if
 * the file were wrong: `--vary hull.lcg_m=12` said "aamv.ini:22:
 * hull.lcg_m: LCG 12 m is not inside the hull length 11 m", and line 22
 * reads lcg_m = 3.7.  Such an error ends "(override)" now, as the
 * parse's own refusals of an override do; the same value written in the
 * file says nothing of an override.
 */
static void
test_override_cross_key_errors(void **state)
{
	static const struct {
		struct vehicle_override ov;
		const char *field;
	} bad[] = {
		{ { "hull.lcg_m", "12" }, "hull.lcg_m" },
		{ { "hull.waterline_length_m", "12" }, "hull.waterline_length_m" },
		{ { "hull.beam_m", "11" }, "hull.beam_m" },
		/* the length changed: the LCG's check refuses it */
		{ { "hull.length_m", "3" }, "hull.lcg_m" },
		{ { "friction.line", "blasius" }, "friction.line" },
		{ { "water.kind", "brackish" }, "water.kind" },
		{ { "model.temperature_c", "45" }, "model.temperature_c" },
		/* the file gives density and viscosity; the override adds a temperature */
		{ { "water.temperature_c", "10" }, "water.temperature_c" },
		/* ... or a kind, which the pair leaves nothing to say */
		{ { "water.kind", "sea" }, "water.kind" },
	};
	const char *top = getenv("TOP");
	struct vehicle_override wov = { "wing.main.airfoil", "naca0000" };
	struct util_err e;
	char path[512];
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		size_t n;

		util_err_clear(&e);
		assert_null(vehicle_load_text(proto_ini, "o.ini", ".", &bad[i].ov, 1, &e));
		n = strlen(e.msg);
		print_message("%s=%s: %s: %s\n", bad[i].ov.key, bad[i].ov.value, e.field, e.msg);
		assert_string_equal(e.file, "o.ini");
		assert_string_equal(e.field, bad[i].field);
		assert_true(n >= 11 && strcmp(e.msg + n - 11, " (override)") == 0);
	}
	/* the same LCG in the file: its line, no override */
	{
		char text[sizeof(proto_ini) + 8];

		snprintf(text, sizeof(text), "%s", proto_ini);
		memcpy(strstr(text, "lcg_m = 3.7"), "lcg_m = 12.", 11);
		util_err_clear(&e);
		assert_null(vehicle_load_text(text, "f.ini", ".", NULL, 0, &e));
		assert_int_equal(e.line, 5);
		assert_null(strstr(e.msg, "override"));
	}
	/*
	 * The roughness allowance against the line's least C_F (at Re 1e10:
	 * Schoenherr's 0.00117199, ITTC-57's 0.075 / 64 = 0.00117188): a file's
	 * -0.00117195 loads with Schoenherr, and --vary friction.line=ittc57
	 * is what refuses it.
	 */
	{
		struct vehicle_override lov = { "friction.line", "ittc57" };
		char text[sizeof(proto_ini) + 64];
		struct vehicle *v;

		snprintf(text, sizeof(text), "%.*s[friction]\nline = schoenherr\n"
		    "roughness_allowance = -0.00117195\n", (int)(strstr(proto_ini, "[friction]") -
		    proto_ini), proto_ini);
		util_err_clear(&e);
		v = vehicle_load_text(text, "f.ini", ".", NULL, 0, &e);
		assert_non_null(v);
		vehicle_free(v);
		assert_null(vehicle_load_text(text, "f.ini", ".", &lov, 1, &e));
		print_message("%s=%s: %s: %s\n", lov.key, lov.value, e.field, e.msg);
		assert_string_equal(e.field, "friction.roughness_allowance");
		assert_int_equal(e.line, 17);
		assert_non_null(strstr(e.msg, "(override)"));
	}
	/* a wing's refusal at finish (the aerodynamics module's) */
	snprintf(path, sizeof(path), "%s/model/vehicles/aamv.ini", top ? top : ".");
	util_err_clear(&e);
	assert_null(vehicle_load_with(path, &wov, 1, &e));
	print_message("%s=%s: %s: %s\n", wov.key, wov.value, e.field, e.msg);
	assert_string_equal(e.field, "[wing main] airfoil");
	assert_non_null(strstr(e.msg, "(override)"));
}

/*
 * The paper's headline figures (Figs 7-8 and the text of section 3, "the
 * maximum of the total resistance to weight ratio and trim angle of the
 * AAMV are 0.15 and 5.4 deg", "approximately at Froude number equal to
 * 8.7, take-off occurs ... The total resistance to weight ratio in this
 * point is 0.121") for the default vehicle, each within the 5 % the issue
 * sets: maximum trim 5.4 deg, take-off Fn_vol 8.7, R/W 0.121 at take-off
 * (the air drag alone: the hydrodynamic resistance is zero at take-off).
 * The fourth, maximum R/W 0.15, is not reproduced: the model gives 0.142
 * up to Fn_vol 4 and 0.5-1.0 just before take-off (README, section
 * predict, says why with the numbers; test_takeoff_pitch_stiffness below
 * holds the reason), so it is not asserted here.
 */
static void
test_headline_figures(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_point p, to, below;
	double max_trim = 0;
	int i;

	for (i = 1; i <= 120; i++) {
		double fn = 0.1 * i;

		assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
		    NULL, &p) >= 0);
		/*
		 * The hump trim of the water-borne run (the paper: maximum trim
		 * and resistance come at the hump); the attitude at the instant
		 * of take-off, set by the wings' pitch balance, is 7.0 deg and
		 * is reported in the README, not hidden in this maximum.
		 */
		if (p.status == PREDICT_AIRBORNE || p.status == PREDICT_NO_EQUILIBRIUM ||
		    p.hydro_load_n < 0.05 * p.weight_n)
			continue;
		if (p.trim_rad / DEG > max_trim)
			max_trim = p.trim_rad / DEG;
	}
	assert_rel(max_trim, 5.4, 0.05, "maximum trim");
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, NULL, &to, &below),
	    PREDICT_OK);
	/*
	 * Just below take-off the default vehicle is still on the water with
	 * a load: its water-borne trim has fallen to the scan's floor of
	 * 0.2 deg (README, section predict; 16.8 % of the weight on the water,
	 * R/W 1.17 when last measured), and take-off is a jump to the wings'
	 * own trim.  The day this fails with a small load, the take-off has
	 * become smooth: try the fourth figure again.
	 */
	assert_true(below.status == PREDICT_OK || below.status == PREDICT_OUT_OF_RANGE);
	assert_true(below.speed_mps < to.speed_mps && to.speed_mps - below.speed_mps <= 1e-3);
	assert_true(below.hydro_load_n > 0.1 * below.weight_n);
	assert_true(below.r_over_w > 0.5);
	assert_int_equal(to.status, PREDICT_AIRBORNE);
	assert_rel(to.fn_vol, 8.7, 0.05, "take-off Fn_vol");
	assert_rel(to.r_over_w, 0.121, 0.05, "R/W at take-off");
	assert_true(to.hydro_load_n == 0 && to.r_hydro_n == 0);
	assert_true(to.aero_lift_n >= to.weight_n);
	vehicle_free(v);
}

/*
 * Trend directions of the parametric study with the wings (Figs 15-22):
 * a larger main-wing chord takes off earlier (Fig 15-16); deadrise up
 * raises trim and R/W (Figs 17-18); mass up raises trim and lowers R/W at
 * high speed (Figs 19-20); LCG forward of the default lowers trim and R/W
 * near the hump (Figs 21-22).
 */
static void
test_trends_default(void **state)
{
	struct vehicle_override ov;
	struct vehicle *v;
	struct predict_point to[2];
	double t[3], r[3];
	static const char *chord[] = { "1.5", "3" }, *dr[] = { "10", "20", "30" };
	static const char *ms[] = { "4500", "6600", "7500" }, *lcg[] = { "3.7", "4.7" };
	int i;

	for (i = 0; i < 2; i++) {
		ov.key = "wing.main.chord_m";
		ov.value = chord[i];
		v = test_vehicle_load(&ov, 1);
		assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-2, NULL, &to[i], NULL),
		    PREDICT_OK);
		vehicle_free(v);
	}
	assert_true(to[1].speed_mps < to[0].speed_mps);
	for (i = 0; i < 3; i++) {
		ov.key = "hull.deadrise_deg";
		ov.value = dr[i];
		v = test_vehicle_load(&ov, 1);
		r[i] = at_fn(v, 3.5, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[0] < t[1] && t[1] < t[2]);
	assert_true(r[0] < r[1] && r[1] < r[2]);
	for (i = 0; i < 3; i++) {
		ov.key = "hull.mass_kg";
		ov.value = ms[i];
		v = test_vehicle_load(&ov, 1);
		r[i] = at_fn(v, 2.5, &t[i]);
		assert_true(t[i] > 0);
		r[i] = at_fn(v, 6.5, &t[i]);
		vehicle_free(v);
	}
	assert_true(r[2] < r[1] && r[1] < r[0]);	/* heaviest lowest R/W at speed */
	for (i = 0; i < 3; i++) {
		ov.key = "hull.mass_kg";
		ov.value = ms[i];
		v = test_vehicle_load(&ov, 1);
		r[i] = at_fn(v, 3.5, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[0] < t[1] && t[1] < t[2]);
	for (i = 0; i < 2; i++) {
		ov.key = "hull.lcg_m";
		ov.value = lcg[i];
		v = test_vehicle_load(&ov, 1);
		r[i] = at_fn(v, 2.5, &t[i]);
		vehicle_free(v);
	}
	assert_true(t[1] < t[0] && r[1] < r[0]);
}

/*
 * The trim follows one branch from the hump to take-off.  Near take-off
 * the pitch residual of the default vehicle with its thrust through the
 * CG has three roots at one speed (the water-borne trim near 0.5-1 deg,
 * an unstable one with the hull nearly clear, and the wings' own trim
 * near 10 deg); the solver must return the lowest stable one, the branch
 * the accelerating craft is on, whatever the bracket.  Brent over the
 * whole 0.2-20 deg bracket jumped to the upper root around Fn_vol 7.5-8
 * (trim 5 deg -> 12 deg between neighbouring points, then back).  Between
 * Fn_vol steps of 0.1 the trim of this branch moves by 0.15 deg at most
 * (at the hump); 0.5 deg is the bound here.
 */
static void
test_trim_branch_continuous(void **state)
{
	struct vehicle_override ov = { "thrust.offset_m", "0" };
	struct vehicle *v = test_vehicle_load(&ov, 1);
	struct predict_point p;
	double prev = NAN;
	int i, waterborne = 0;

	for (i = 21; i <= 110; i++) {
		double fn = 0.1 * i;

		assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
		    NULL, &p) >= 0);
		assert_true(p.status != PREDICT_NO_EQUILIBRIUM);
		if (p.status == PREDICT_AIRBORNE)
			break;
		waterborne++;
		if (!isnan(prev) && !(fabs(p.trim_rad - prev) < 0.5 * DEG)) {
			print_error("Fn_vol %.1f: trim %.3f deg after %.3f deg\n", fn,
			    p.trim_rad / DEG, prev / DEG);
			fail();
		}
		prev = p.trim_rad;
	}
	assert_true(waterborne > 50);	/* the branch runs beyond Fn_vol 7 */
	vehicle_free(v);
}

/*
 * The same branch with the CG at 4.7 m: from Fn_vol 8.0 to 8.3 the craft
 * is still on the water at 0.39-0.51 deg, trim falling smoothly (0.004 deg
 * a step of 0.01), while a root with the hull just clear sits at 11 deg.
 * A scan whose first sign came from a quick look without a warm start
 * jumped to that root at Fn_vol 8.24-8.27 and back (found by comparing
 * the families against the previous solver); a step of 0.5 deg or a point
 * off the water fails here.
 */
static void
test_trim_branch_lcg47(void **state)
{
	struct vehicle_override ov = { "hull.lcg_m", "4.7" };
	struct vehicle *v = test_vehicle_load(&ov, 1);
	struct predict_point p;
	double prev = NAN;
	int i;

	for (i = 800; i <= 830; i++) {
		double fn = 0.01 * i;

		assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
		    NULL, &p) >= 0);
		if (!(p.status == PREDICT_OK || p.status == PREDICT_OUT_OF_RANGE) ||
		    !(p.hydro_load_n > 0.2 * p.weight_n) ||
		    (!isnan(prev) && !(fabs(p.trim_rad - prev) < 0.5 * DEG))) {
			print_error("Fn_vol %.2f: %s, trim %.3f deg, %.0f N on the water\n", fn,
			    predict_status_name(p.status), p.trim_rad / DEG, p.hydro_load_n);
			fail();
		}
		prev = p.trim_rad;
	}
	vehicle_free(v);
}

/*
 * Why the fourth headline figure (maximum R/W 0.15) is out of reach, the
 * claim of the README: keeping R/W near 0.15 up to take-off needs the
 * water's load near the transom and a bow-up wing moment that falls to
 * zero at take-off, which is only a stable equilibrium when the wings'
 * neutral point lies aft of the water's centre of pressure, i.e. when the
 * heave-balanced pitch stiffness dM/dtau + LCG dL/dtau (hull just
 * touching, load at the transom) is negative (Collu, Patel & Trarieux,
 * HSMV 2008, for hybrid craft).  For the default wings it is positive
 * (+488 m^3/rad per unit dynamic pressure at 3 deg, central differences
 * over +-0.25 deg).  If a change to the vehicle or the aerodynamics makes
 * it negative, this fails: then try the fourth figure again and update
 * the README.
 */
static void
test_takeoff_pitch_stiffness(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct aero_forces a, b;
	double speed = 30.0, h = 0.25 * DEG, q = 0.5 * 1.225 * speed * speed;
	double dl, dm, lcg = v->full.hull.lcg_m;
	int k;

	for (k = 0; k < 3; k++) {
		double tau = (2.0 + 2.0 * k) * DEG;	/* 2, 4, 6 deg */

		assert_true(equilibrium_aero_at(&v->full, speed, tau - h, 0.0, &a) >= 0);
		assert_true(equilibrium_aero_at(&v->full, speed, tau + h, 0.0, &b) >= 0);
		dl = (b.lift_n - a.lift_n) / (2 * h * q);
		dm = (b.moment_nm - a.moment_nm) / (2 * h * q);
		assert_true(dl > 0);	/* the wings' lift grows with trim */
		if (!(dm + lcg * dl > 0)) {
			print_error("trim %.0f deg: pitch stiffness %.1f m^3/rad is stable; the "
			    "README's reason for not reaching R/W 0.15 no longer holds\n",
			    tau / DEG, dm + lcg * dl);
			fail();
		}
	}
	vehicle_free(v);
}

/* The default vehicle file loads, at both scales. */
static void
test_default_vehicle_loads(void **state)
{
	struct vehicle *v;
	struct vehicle_info fi;

	v = test_vehicle_load(NULL, 0);
	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &fi), 0);
	assert_rel(fi.mass_kg, 6600, 1e-12, "mass");
	assert_rel(fi.scale, 15.28, 1e-12, "scale");
	vehicle_free(v);
}

/*
 * A bracket GSL's Brent would refuse must never reach it: its set()
 * evaluates both ends again and calls GSL's error handler, which aborts
 * by default (this test leaves it on).  The scan used to hand it
 * log(exp(log(tau))) for grid points exp(log(tau)); where that does not
 * round-trip the memo missed, the end was solved in full, and a wrong
 * quick-look sign there made set() abort the program.  Found by a search
 * over vehicle layouts: this odd one (a tail 0.4 m below the water) at
 * 46.99 m/s did it.  Any status is fine here; not aborting is the test.
 */
static void
test_bracket_never_refused(void **state)
{
	static const char text[] =
	    "[hull]\nlength_m = 11.0\nbeam_m = 2.4\nmass_kg = 6600\nlcg_m = 3.7\n"
	    "deadrise_deg = 18\nvcg_m = 0.79597240118309853\ndraft_m = 0.772\n"
	    "static_trim_deg = 0.45\nwaterline_length_m = 9.9\n"
	    "entrance_half_angle_deg = 20\ntransom_area_ratio = 0.7\n"
	    "frontal_area_m2 = 6.3330795983783901\n"
	    "[thrust]\nangle_deg = 3.3607231676578522\noffset_m = -1.1114175251685081\n"
	    "[water]\ndensity_kgpm3 = 1025\nviscosity_m2ps = 1.19e-6\n"
	    "[friction]\nline = ittc57\nroughness_allowance = 0\n"
	    "[model]\nscale = 15.28\nkind = fresh\ntemperature_c = 15\n"
	    "[environment]\ng_mps2 = 9.81\n[aero]\nmethod = amiri2014\nhull_cd = 0.7\n"
	    "[wing main]\nrole = main\nspan_m = 12\nchord_m = 3\nairfoil = naca4412\n"
	    "incidence_deg = 2.4311042744666338\nx_m = 0.64209073362872005\n"
	    "te_height_m = 0.82891298853792239\n"
	    "[wing tail]\nrole = tail\nspan_m = 6\nchord_m = 1.5\nairfoil = naca4412\n"
	    "incidence_deg = -2.2434983076527715\nx_m = 3.0274009751155972\n"
	    "te_height_m = 0.34587401943281293\n";
	struct util_err e;
	struct vehicle *v;
	struct predict_point p;

	util_err_clear(&e);
	v = vehicle_load_text(text, "odd.ini", ".", NULL, 0, &e);
	assert_non_null(v);
	assert_true(predict_point_at(v, PREDICT_FULL, 46.992714653711658, NULL, &p) >= 0);
	vehicle_free(v);
}

/*
 * The same abort by another road (found by the thirteenth session's
 * review of fix-sweep, a search over layouts wider than REF_SEED's): the
 * scan checked the bracket's ends, u0 and u1, and set() asked for them
 * again, but the memo (four entries) no longer held u0, and its fresh
 * solve found another heave root, so the pitch residual there was
 * +1.638 N m in the check and -1.846 N m in set(), which then called
 * GSL's error handler: abort.  set() now gets the two values the check
 * saw.  The layout (the default file with these 16 overrides) at model
 * scale, Fn_vol 9.25; not aborting is the test, and the check's values
 * are what the bracket holds, so the solve gives its usual status.
 */
static void
test_bracket_ends_as_checked(void **state)
{
	static const struct vehicle_override ov[] = {
		{ "wing.main.incidence_deg", "11.0108" }, { "wing.main.x_m", "3.33889" },
		{ "wing.main.te_height_m", "0.178692" }, { "wing.tail.incidence_deg", "-10.6526" },
		{ "wing.tail.x_m", "9.1857" }, { "wing.tail.te_height_m", "1.1662" },
		{ "thrust.offset_m", "-2.32209" }, { "thrust.angle_deg", "-1.80783" },
		{ "hull.vcg_m", "1.04484" }, { "hull.frontal_area_m2", "7.80316" },
		{ "hull.mass_kg", "5619.38" }, { "wing.tail.chord_m", "0.826961" },
		{ "environment.g_mps2", "10.6576" }, { "aero.method", "consistent" },
		{ "wing.main.airfoil", "naca3412" }, { "wing.tail.airfoil", "naca5412" },
	};
	struct vehicle *v;
	struct predict_opts o;
	struct equilibrium_result r;
	struct predict_point p;
	double speed;

	(void)state;
	v = test_vehicle_load(ov, (int)(sizeof ov / sizeof ov[0]));
	predict_opts_default(&o);
	speed = vehicle_speed_at_fn(v, PREDICT_MODEL, 9.25);
	assert_true(equilibrium_planing(v, &v->model, speed, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, o.tol_trim_rad, o.max_iter, &r) >= -1);
	assert_true(predict_point_at(v, PREDICT_MODEL, speed, NULL, &p) >= 0);
	vehicle_free(v);
}

/*
 * The least heave root, where the old first step from lambda 0 stepped
 * over a close pair (T23's wide search, layout 261 from 0, at model
 * Fn_vol 7.25): the planing solve answered 4.7181196163 deg on the heave
 * root at lambda 1.950033 (M +1.2e-4 N m).  A scan of the heave residual
 * there from lambda 0 in steps of 1e-5 (every root bisected, T24's probe)
 * has roots at 0.303924 (M -6.038 N m), 0.323365 and 1.950033: the least
 * is 0.303924, which the solve now takes (within 1e-4, more than its
 * closure to 1e-5 W moves it by, far less than the 0.019 to the next
 * root).  With the least root M stays bow-down there, and
 * equilibrium_roots has no stable root at this speed: nor has the solve.
 */
static void
test_least_heave_root_taken(void **state)
{
	static const struct vehicle_override ov[] = {
		{ "wing.main.incidence_deg", "-1.97546" }, { "wing.main.x_m", "1.2921" },
		{ "wing.main.te_height_m", "0.186319" }, { "wing.tail.incidence_deg", "5.24812" },
		{ "wing.tail.x_m", "8.31164" }, { "wing.tail.te_height_m", "0.424121" },
		{ "thrust.offset_m", "-2.2515" }, { "thrust.angle_deg", "-2.01811" },
		{ "hull.vcg_m", "1.08314" }, { "hull.frontal_area_m2", "5.11972" },
		{ "hull.mass_kg", "6355.02" }, { "wing.tail.chord_m", "1.43002" },
		{ "environment.g_mps2", "11.8825" }, { "aero.method", "amiri2014" },
		{ "wing.main.airfoil", "naca2412" }, { "wing.tail.airfoil", "naca2412" },
	};
	struct vehicle *v;
	struct predict_opts o;
	struct equilibrium_result r;
	struct equilibrium_root rr[32];
	double speed;
	int n, i;

	(void)state;
	v = test_vehicle_load(ov, (int)(sizeof ov / sizeof ov[0]));
	predict_opts_default(&o);
	speed = vehicle_speed_at_fn(v, PREDICT_MODEL, 7.25);
	assert_true(equilibrium_at_trim(v, &v->model, speed, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, 4.7181196163 * DEG, &r) >= 0);
	assert_true(fabs(r.att.lambda - 0.303924) < 1e-4);
	assert_true(r.bal.moment_nm < 0);
	n = equilibrium_roots(v, &v->model, speed, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, o.tol_trim_rad, o.max_iter, rr, 32);
	assert_true(n >= 0 && n <= 32);
	for (i = 0; i < n; i++)
		assert_false(rr[i].stable);
	assert_int_equal(equilibrium_planing(v, &v->model, speed, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, o.tol_trim_rad, o.max_iter, &r), HYDRO_EINVAL);
	vehicle_free(v);
}

/*
 * Odd layouts, the property every point must have: a search over the
 * free inputs of the default vehicle (wing incidences, places, heights,
 * sections, thrust line, VCG, frontal area) ran thousands of layouts, some
 * with wings in the water, and found the abort above.  Here 150 layouts
 * drawn over the same ranges (a fixed seed, so a failure repeats), each at
 * Fn_vol 2.5..9, with GSL's aborting error handler left on: every point
 * returns a status; a point on the water has finite values, a trim within
 * the scan's 0.2..20 deg and the load eq. 1 gives (W - L, at least
 * zero; L < 0 where the wings push down, so it may exceed W); an
 * airborne one has no hydrodynamic force; a point without equilibrium is
 * NaN with a note.  Every tenth layout also goes through the take-off
 * search at both scales.  Never a silent NaN, never an abort.
 */
/* The overrides of one random layout (xorshift64 state *x): 12 entries. */
static void
random_layout(uint64_t *x, struct vehicle_override ov[12], char val[12][32])
{
	static const char *keys[] = { "wing.main.incidence_deg", "wing.main.x_m",
	    "wing.main.te_height_m", "wing.tail.incidence_deg", "wing.tail.x_m",
	    "wing.tail.te_height_m", "thrust.offset_m", "thrust.angle_deg", "hull.vcg_m",
	    "hull.frontal_area_m2" };
	static const double lo[] = { 2, -4, 0.1, -10, 3, 0.3, -2.4, -3, 0.6, 3 };
	static const double hi[] = { 16, 2, 1.5, 10, 9, 3, 0.6, 5, 1.2, 8 };
	int i;

	for (i = 0; i < 10; i++) {
		*x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
		snprintf(val[i], 32, "%.6g",
		    lo[i] + (hi[i] - lo[i]) * (double)(*x >> 11) / 9007199254740992.0);
		ov[i].key = keys[i];
		ov[i].value = val[i];
	}
	for (i = 10; i < 12; i++) {
		*x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
		if (*x % 7 == 0)
			snprintf(val[i], 32, "naca0012");
		else
			snprintf(val[i], 32, "naca%d412", (int)(*x % 7));
		ov[i].key = i == 10 ? "wing.main.airfoil" : "wing.tail.airfoil";
		ov[i].value = val[i];
	}
}

static void
test_random_layouts(void **state)
{
	struct vehicle_override ov[12];
	char val[12][32];
	uint64_t x = 0x9e3779b97f4a7c15u;
	int n, i, k, points = 0, takeoffs = 0;

	for (n = 0; n < 150; n++) {
		struct vehicle *v;

		random_layout(&x, ov, val);
		v = test_vehicle_load(ov, 12);
		for (k = 0; k <= 13; k++) {
			double fn = 2.5 + 0.5 * k;
			struct predict_point p;
			int st = predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
			    NULL, &p);
			int good = st == p.status;

			switch (st) {
			case PREDICT_OK:
			case PREDICT_OUT_OF_RANGE:
				good = good && isfinite(p.trim_rad) && isfinite(p.lambda) &&
				    isfinite(p.r_total_n) && isfinite(p.r_over_w) &&
				    isfinite(p.aero_lift_n) && isfinite(p.friction_n) &&
				    p.trim_rad >= 0.2 * DEG * (1 - 1e-12) &&
				    p.trim_rad <= 20 * DEG * (1 + 1e-12) && p.lambda > 0 &&
				    p.hydro_load_n >= 0 && fabs(p.hydro_load_n -
				    fmax(0, p.weight_n - p.aero_lift_n)) <= 1e-9 * p.weight_n;
				break;
			case PREDICT_AIRBORNE:
				good = good && p.hydro_load_n == 0 && p.r_hydro_n == 0 &&
				    isfinite(p.trim_rad) && isfinite(p.r_total_n);
				break;
			case PREDICT_NO_EQUILIBRIUM:
				good = good && isnan(p.trim_rad) && isnan(p.r_over_w) &&
				    p.range_note[0] != '\0';
				break;
			default:
				good = 0;
			}
			if (!good) {
				print_error("layout %d at Fn_vol %.1f: status %d, trim %g, lambda %g, "
				    "load %g N, R/W %g\n", n, fn, st, p.trim_rad, p.lambda,
				    p.hydro_load_n, p.r_over_w);
				for (i = 0; i < 12; i++)
					print_error("  %s=%s\n", ov[i].key, ov[i].value);
				fail();
			}
			points++;
		}
		if (n % 10 == 0) {
			/* the take-off scan and bisection, at both scales */
			struct predict_point to, below;
			int sc;

			for (sc = 0; sc < 2; sc++) {
				int st = predict_takeoff(v, sc ? PREDICT_MODEL : PREDICT_FULL, 12.0,
				    1e-3, NULL, &to, &below);

				assert_true(st == PREDICT_OK || st == PREDICT_NO_EQUILIBRIUM);
				if (st == PREDICT_OK)
					assert_true(to.status == PREDICT_AIRBORNE &&
					    isfinite(to.r_over_w) && to.hydro_load_n == 0);
				takeoffs++;
			}
		}
		vehicle_free(v);
	}
	assert_int_equal(points, 150 * 14);
	assert_int_equal(takeoffs, 30);
}

/* The seed of the reference test's layouts (random_layout). */
#define REF_SEED 0x2545f4914f6cdd1du

/*
 * Member n of the REF_SEED sample the layout tests walk, loaded: the
 * default vehicle for n = 0, else the next layout of the caller's stream
 * *x (started at REF_SEED), its overrides left in ov and val for a test
 * that names them when it fails.
 */
static struct vehicle *
ref_layout_next(uint64_t *x, int n, struct vehicle_override ov[12], char val[12][32])
{
	if (n > 0)
		random_layout(x, ov, val);
	return test_vehicle_load(ov, n > 0 ? 12 : 0);
}

/* REF_SEED's layout n (n >= 1, the n-th drawn) loaded alone. */
static struct vehicle *
ref_layout(int n)
{
	struct vehicle_override ov[12];
	char val[12][32];
	uint64_t x = REF_SEED;
	int k;

	for (k = 1; k < n; k++)
		random_layout(&x, ov, val);
	return ref_layout_next(&x, n, ov, val);
}

/*
 * 1 when the pitch residual in full changes from bow-up to bow-down across
 * trim_rad, one tolerance either side: trim_rad is a root to within it.
 */
static int
is_root(const struct vehicle *v, const struct vehicle_scale *vs, double spd, double trim_rad,
    double tol_rad)
{
	struct equilibrium_result a, b;

	assert_true(equilibrium_at_trim(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
	    trim_rad - tol_rad, &a) >= 0);
	assert_true(equilibrium_at_trim(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
	    trim_rad + tol_rad, &b) >= 0);
	if (!(a.bal.moment_nm > 0 && b.bal.moment_nm <= 0))
		print_error("trim %.6f deg: residual %g / %g N m at -tol / +tol\n", trim_rad / DEG,
		    a.bal.moment_nm, b.bal.moment_nm);
	return a.bal.moment_nm > 0 && b.bal.moment_nm <= 0;
}

/*
 * A Brent iterate that hits the root exactly collapses GSL's bracket onto
 * it, both ends 0; the solver took that for a wrong quick sign and lost
 * the point ("no equilibrium").  It happened with LCG 4.7 m at model
 * scale at Fn_vol 8.6 (residuals of a few N m there), where the hull just
 * touches at 8.39 deg: the point must be an equilibrium, and the residual
 * in full must change sign across its trim (one tolerance either side).
 * Tied to where that exact zero fell, so a failure here after a change
 * of the model may mean only that it fell elsewhere: then look for it
 * with the reference test's wider sample.
 */
static void
test_exact_root_kept(void **state)
{
	struct vehicle_override ov = { "hull.lcg_m", "4.7" };
	struct vehicle *v = test_vehicle_load(&ov, 1);
	struct predict_opts o;
	struct predict_point p;
	double spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 8.6);

	(void)state;
	predict_opts_default(&o);
	assert_int_equal(predict_point_at(v, PREDICT_MODEL, spd, &o, &p), PREDICT_AIRBORNE);
	assert_true(fabs(p.trim_rad / DEG - 8.39) < 0.01);
	assert_true(is_root(v, &v->model, spd, p.trim_rad, o.tol_trim_rad));
	vehicle_free(v);
}

/* v's planing solve at full scale, Fn_vol fn, default tolerances. */
static void
planing_full(const struct vehicle *v, double fn, struct equilibrium_result *r)
{
	struct predict_opts o;

	predict_opts_default(&o);
	assert_true(equilibrium_planing(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, fn),
	    v->full.density_kgpm3, v->full.viscosity_m2ps, o.tol_trim_rad, o.max_iter, r) >= 0);
}

/*
 * The scan settles points well below the root without calling the wings
 * (scan_estimate in equilibrium.c: their forces extrapolated along the
 * scan, a bow-up sign taken only with a wide margin).  At the hump of the
 * default vehicle (Fn_vol 2.5-4 at full scale, where the scan walks
 * furthest: up to 4.7 deg in 0.825 deg steps) some trims must be settled
 * so: fewer calls of the wings than trims evaluated, which a solve that
 * calls them at every trim cannot show (each takes one call at least).
 * That its answers are the grid's lowest roots is test_lowest_root_reference's
 * part (the default vehicle is its first layout).
 */
static void
test_scan_estimates(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct equilibrium_result r;
	int k;

	(void)state;
	for (k = 0; k <= 3; k++) {
		planing_full(v, 2.5 + 0.5 * k, &r);
		assert_true(r.aero_calls > 0);
		assert_true(r.aero_calls < r.iterations);
	}
	vehicle_free(v);
}

/*
 * Heave solves that take the bracketed path (the wings carrying all or
 * most of the weight) hand their answer to the next trim's warm start
 * too.  Before, an airborne speed started every trim cold (the wings'
 * lift 0, the deepest keel) and the default vehicle at Fn_vol 9.5 called
 * the wings 61 times over 13 trims; at Fn_vol 9-10 it must now take fewer
 * than two calls a trim, and the point stays airborne at the wings' own
 * trim (7.0 deg, README).
 */
static void
test_warm_starts(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct equilibrium_result r;
	int k;

	(void)state;
	for (k = 0; k <= 2; k++) {
		planing_full(v, 9.0 + 0.5 * k, &r);
		assert_true(r.airborne);
		assert_true(fabs(r.att.trim_rad / DEG - 7.0) < 0.05);
		assert_true(r.aero_calls < 2 * r.iterations);
	}
	vehicle_free(v);
}

/*
 * Where the heave balance may have several roots (a wing in suction) the
 * least is taken, a choice beyond the paper's method, and the point says
 * so: out_of_range with "heave: least of its roots (wing suction)".  The
 * first layout of the reference test's drawing has its tail 0.4-0.8 m in
 * the water at a negative angle up to Fn_vol 5; the default vehicle never
 * says it (its tail gains lift as it nears the water at every point of
 * Fn_vol 2.5..9).
 */
static void
test_heave_note(void **state)
{
	struct vehicle *v;
	struct predict_point p;
	int k;

	(void)state;
	v = ref_layout(1);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 3.0),
	    NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_non_null(strstr(p.range_note, "heave: least of its roots (wing suction)"));
	vehicle_free(v);
	v = test_vehicle_load(NULL, 0);
	for (k = 0; k <= 26; k++) {
		assert_true(predict_point_at(v, PREDICT_FULL,
		    vehicle_speed_at_fn(v, PREDICT_FULL, 2.5 + 0.25 * k), NULL, &p) >= 0);
		assert_null(strstr(p.range_note, "heave:"));
	}
	vehicle_free(v);
}

/*
 * The solver against its own definition.  equilibrium_planing takes the
 * trim to be the lowest stable root of the pitch residual: the first
 * bow-up to bow-down change over the scan grid that is a root, not a jump
 * of the residual where the heave balance switches between two wetted
 * lengths (a wing in suction), then Brent inside that step; to save
 * evaluations it settles most scan points by an estimate of the
 * residual's sign and checks only Brent's final bracket in full.  The
 * reference here is the plain reading of the definition: the residual in
 * full (equilibrium_at_trim, a complete heave solve) at every grid point
 * up to the first change of sign, and there bisection to the tolerance:
 * a root when the residual's change across the last interval [a, b] is
 * at most half its change across 10 widths on either side (or the hull
 * leaves the water there, a step the solver keeps), else a jump and the
 * search goes on.  For the default vehicle and 60 random layouts (the
 * drawing of test_random_layouts, another seed), each at Fn_vol 2.5..9 at
 * full scale and 2.5..8 at model scale: a solver answer must lie in the
 * reference's step (within the trim tolerance) and be a root there (the
 * residual bow-up one tolerance below it, bow-down one above); "no
 * equilibrium" only where the reference finds none.  The sample must
 * hold roots, points without equilibrium and jumps.
 * Every disagreement is listed before the test fails.
 * TOWTANK_REF_LAYOUTS=600 runs a wider sample as a probe (600 layouts,
 * 15,600 points): 6 disagreed at the sixth session's start, 5 after its
 * rounding-level changes to the hull's terms and none at its end, every
 * one with a wing in the water, where the channel model is clamped and
 * the heave balance has several roots (README, section predict).  After
 * the pair search 2 did, both the reference's own misreadings (layouts
 * 223 and 314, below; equilibrium_roots agrees with the solver at both):
 * none now.
 */
static void
test_lowest_root_reference(void **state)
{
	struct vehicle_override ov[12];
	char val[12][32];
	uint64_t x = REF_SEED;
	struct predict_opts o;
	int n, k, sc, checked = 0, noeq = 0, jumps = 0, nlayouts = 60, disagree = 0, pairs = 0;
	int slivers = 0;

	(void)state;
	predict_opts_default(&o);
	if (getenv("TOWTANK_REF_LAYOUTS") != NULL)
		nlayouts = atoi(getenv("TOWTANK_REF_LAYOUTS"));
	for (n = 0; n <= nlayouts; n++) {
		struct vehicle *v;

		v = ref_layout_next(&x, n, ov, val);
		for (sc = 0; sc < 2; sc++) {
			const struct vehicle_scale *vs = sc ? &v->model : &v->full;
			enum predict_scale ps = sc ? PREDICT_MODEL : PREDICT_FULL;

			for (k = 0; k <= (sc ? 11 : 13); k++) {
				double fn = 2.5 + 0.5 * k, spd = vehicle_speed_at_fn(v, ps, fn);
				double m[25], lo = 0, hi = 0;
				struct equilibrium_result r, g;
				int st, i, first = -1, bad = 0, air[25];

				st = equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
				    o.tol_trim_rad, o.max_iter, &r);
				for (i = 0; i <= 24 && first < 0; i++) {
					if (equilibrium_at_trim(v, vs, spd, vs->density_kgpm3,
					    vs->viscosity_m2ps, equilibrium_scan_trim(i), &g) < 0) {
						bad = 1;
						break;
					}
					m[i] = g.bal.moment_nm;
					air[i] = g.airborne;
					if (i > 0 && m[i - 1] > 0 && m[i] <= 0) {
						/*
						 * A root, or a jump of the residual (the heave
						 * balance switching between wetted lengths)?
						 * Bisection to the tolerance tells: across a
						 * root the residual changes by a small part of
						 * its change over the step, across a jump by
						 * most of it (the solver's JUMP_SHARE, 0.25).
						 */
						double a = equilibrium_scan_trim(i - 1), b = equilibrium_scan_trim(i);
						double ma = m[i - 1], mb = m[i];
						int air_b = g.airborne;	/* g: the state at b */
						int air_a = air[i - 1];

						while (b - a > o.tol_trim_rad && !bad) {
							double c = 0.5 * (a + b);

							if (equilibrium_at_trim(v, vs, spd, vs->density_kgpm3,
							    vs->viscosity_m2ps, c, &g) < 0)
								bad = 1;
							else if (g.bal.moment_nm > 0)
								a = c, ma = g.bal.moment_nm, air_a = g.airborne;
							else
								b = c, mb = g.bal.moment_nm, air_b = g.airborne;
						}
						/*
						 * the step where the hull leaves the water counts
						 * as a root; else a root when the change across
						 * [a, b] is at most half the change across 10
						 * widths on either side (at a root about 1/21 of
						 * it, at a jump nearly all).  A wide end below
						 * that is clear of the water where a is not (or
						 * the reverse) has crossed the step where the
						 * hull meets the water, another change than this
						 * one: that side is not widened and the other by
						 * 20 widths (the same 21 in all).  Without that,
						 * layout 223 at full Fn_vol 7 (clear up to 3.7225
						 * deg, +71.4 kN m; touching with lambda 0.60,
						 * +1.1 kN m; a jump to lambda 0.53, -24.9 kN m,
						 * 3e-4 deg above) read its jump as a root, the
						 * wide end below reaching the clear trims.
						 */
						if (!bad && !air_b) {
							struct equilibrium_result wa, wb;
							double w = b - a, wide_a = ma, wide_b = mb;

							if (equilibrium_at_trim(v, vs, spd, vs->density_kgpm3,
							    vs->viscosity_m2ps, a - 10 * w, &wa) < 0 ||
							    equilibrium_at_trim(v, vs, spd, vs->density_kgpm3,
							    vs->viscosity_m2ps, b + 10 * w, &wb) < 0)
								bad = 1;
							else if (wa.airborne == air_a) {
								wide_a = wa.bal.moment_nm;
								wide_b = wb.bal.moment_nm;
							} else if (equilibrium_at_trim(v, vs, spd,
							    vs->density_kgpm3, vs->viscosity_m2ps, b + 20 * w,
							    &wb) < 0)
								bad = 1;
							else
								wide_b = wb.bal.moment_nm;
							if (!bad)
								air_b = ma - mb <= 0.5 * fabs(wide_a - wide_b);
						}
						if (!bad && air_b)
							first = i - 1;
						else
							jumps++;
					}
				}
				if (bad)
					continue;	/* a trim the model cannot evaluate: no reference */
				/*
				 * A stable root below the grid's first change of sign:
				 * a pair inside one step (both ends of one sign), which
				 * the solver searches where the scan's |M| has a local
				 * minimum (scan_pair_search), or, airborne, the bow-up
				 * stretch between the hull leaving the water and the
				 * wings' own trim, narrower than a step, which the
				 * solver finds from the kink (layout 314 at full Fn_vol
				 * 9: wet at 9.00 deg with M +269 N m, clear at 9.01,
				 * root 9.0813, the grid's points either side bow-down).
				 * The lowest stable root is its contract: such an answer
				 * must be a root; test_planing_is_lowest_stable_root
				 * holds it to equilibrium_roots.
				 */
				if (st >= 0 && (first < 0 || r.att.trim_rad < equilibrium_scan_trim(first) -
				    o.tol_trim_rad) &&
				    is_root(v, vs, spd, r.att.trim_rad, o.tol_trim_rad)) {
					if (r.airborne)
						slivers++;
					else
						pairs++;
					continue;
				}
				if (first < 0) {
					if (st >= 0) {
						print_error("layout %d scale %d Fn_vol %.1f: trim %.4f deg "
						    "where the grid has no change of sign\n", n, sc, fn,
						    r.att.trim_rad / DEG);
						disagree++;
					}
					noeq++;
					continue;
				}
				lo = equilibrium_scan_trim(first);
				hi = equilibrium_scan_trim(first + 1);
				if (!(st >= 0 && r.att.trim_rad >= lo - o.tol_trim_rad &&
				    r.att.trim_rad <= hi + o.tol_trim_rad)) {
					print_error("layout %d scale %d Fn_vol %.1f: status %d trim %.5f deg, "
					    "the first change of sign is in %.4f..%.4f deg\n", n, sc, fn, st,
					    r.att.trim_rad / DEG, lo / DEG, hi / DEG);
					for (i = 0; i < 12 && n > 0; i++)
						print_error("  %s=%s\n", ov[i].key, ov[i].value);
					disagree++;
					continue;
				}
				/* a root: the residual changes sign across it within the tolerance */
				if (!r.airborne && !is_root(v, vs, spd, r.att.trim_rad, o.tol_trim_rad)) {
					print_error("layout %d scale %d Fn_vol %.1f: not a root\n", n, sc, fn);
					disagree++;
					continue;
				}
				checked++;
			}
		}
		vehicle_free(v);
	}
	/* every point agrees (all that disagree were listed above) */
	if (disagree > 0)
		print_error("%d of the points disagree with the reference\n", disagree);
	if (getenv("TOWTANK_REF_LAYOUTS") != NULL)
		print_message("%d layouts: %d roots in the first step, %d pairs, %d airborne "
		    "below it, %d jumps, %d without equilibrium\n", nlayouts, checked, pairs,
		    slivers, jumps, noeq);
	assert_int_equal(disagree, 0);
	/* the sample must hold every kind of answer, most of them roots */
	assert_true(checked > (nlayouts + 1) * 26 / 2);
	assert_true(noeq > 0);
	assert_true(jumps > 0);
	assert_true(pairs > 0);
}

/*
 * A root next to a jump (the jump rule, vehicle.h's
 * equilibrium_bracket_is_root).  REF_SEED layout 7 at full Fn_vol 6: the
 * least heave root jumps at 2.5698486 deg from lambda 8.65 (M +2.1e6
 * N m) to a pair born there at lambda 1.48819, with M +243.6 N m at the
 * fold; on the pair's lower (least) branch M falls through zero at
 * 2.569862 deg (T24's probe: each heave root bisected, the fold by a
 * golden search of the residual's maximum).  That is a root 1.3e-5 deg
 * from the jump, under the trim tolerance (5.7e-4 deg), so Brent's final
 * bracket straddles both and read as a jump: the solve answered no
 * equilibrium, where equilibrium_roots has its stable root.  The answer
 * must be that root, within 2 tolerances (the heave closure, 1e-5 W,
 * moves M there by up to a few hundred N m, a few 1e-5 deg of trim),
 * on the least branch (lambda within 0.01 of the fold's; the other
 * root, 8.6, is far).
 */
static void
test_root_beside_jump(void **state)
{
	struct vehicle *v;
	struct predict_opts o;
	struct equilibrium_result r;

	(void)state;
	v = ref_layout(7);
	predict_opts_default(&o);
	planing_full(v, 6.0, &r);
	assert_true(fabs(r.att.trim_rad - 2.569862 * DEG) < 2 * o.tol_trim_rad);
	assert_true(fabs(r.att.lambda - 1.48819) < 0.01);
	vehicle_free(v);
}

/*
 * The solver's trim is the lowest stable root of the pitch residual (its
 * contract, vehicle.h), the one equilibrium_roots lists first among its
 * stable roots (a 200-trim scan, 2.3 % apart, each root refined to the
 * tolerance): over the reference test's 60 layouts (REF_SEED) and the
 * default vehicle, both scales, Fn_vol 2.5..9, 1,708 points, the two
 * agree to 2 tolerances, and "no equilibrium" only where equilibrium_roots
 * has no stable root.  Before scan_pair_search, 13 points disagreed: a
 * pair of roots inside one 0.825 deg step of the scan, all below 1.9 deg
 * (layout 4 at model Fn_vol 7.5: roots 0.21 deg unstable, 0.58 deg
 * stable, planing none; layout 25 at model 9: 0.74 deg stable, planing
 * the wings' 16.8 deg).  Every disagreement is listed.
 */
static void
test_planing_is_lowest_stable_root(void **state)
{
	struct vehicle_override ov[12];
	char val[12][32];
	uint64_t x = REF_SEED;
	struct predict_opts o;
	int n, k, sc, disagree = 0, points = 0, found = 0;

	(void)state;
	predict_opts_default(&o);
	for (n = 0; n <= 60; n++) {
		struct vehicle *v;

		v = ref_layout_next(&x, n, ov, val);
		for (sc = 0; sc < 2; sc++) {
			const struct vehicle_scale *vs = sc ? &v->model : &v->full;
			enum predict_scale ps = sc ? PREDICT_MODEL : PREDICT_FULL;

			for (k = 0; k <= 13; k++) {
				double fn = 2.5 + 0.5 * k, spd = vehicle_speed_at_fn(v, ps, fn), low = NAN;
				struct equilibrium_root rr[32];
				struct equilibrium_result r;
				int st, nr, i;

				st = equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
				    o.tol_trim_rad, o.max_iter, &r);
				nr = equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
				    o.tol_trim_rad, o.max_iter, rr, 32);
				assert_true(nr >= 0 && nr <= 32);
				for (i = 0; i < nr && isnan(low); i++)
					if (rr[i].stable)
						low = rr[i].trim_rad;
				points++;
				found += st >= 0;
				if (st >= 0 ? !(fabs(r.att.trim_rad - low) < 2 * o.tol_trim_rad) :
				    !isnan(low)) {
					print_error("layout %d scale %d Fn_vol %.1f: planing status %d trim "
					    "%.5f deg, lowest stable root %.5f deg (%d roots)\n", n, sc, fn,
					    st, st >= 0 ? r.att.trim_rad / DEG : NAN, low / DEG, nr);
					disagree++;
				}
			}
		}
		vehicle_free(v);
	}
	assert_int_equal(points, 61 * 28);
	assert_true(found > points / 2);
	assert_int_equal(disagree, 0);
}

/*
 * Creeping speeds (model.md #3): 0 < V with Re = V L_WL / nu below 1e3,
 * where the turbulent lines are undefined, used to make predict_point_at
 * return PREDICT_EINVAL and `tank predict` drop the whole sweep.  Such a
 * point is valid: out_of_range with the reason, friction from the laminar
 * flat plate C_F = 1.328 / sqrt(Re) (Blasius; Schlichting, Boundary-Layer
 * Theory, ch. 7) on the static wetted area, recomputed here from the
 * vehicle's numbers (rel 1e-12: only rounding differs).  V = 0 is at rest:
 * status ok, no resistance.
 */
static void
test_creeping_speeds(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct vehicle_info mi;
	struct predict_point p, pts[51];
	double spd[51], vel, want;
	const char *bin = getenv("BIN");
	int i;

	assert_int_equal(vehicle_info_at(v, PREDICT_MODEL, &mi), 0);
	vel = 500.0 * mi.viscosity_m2ps / mi.lwl_m;	/* Re 500, about 1.3 mm/s */
	assert_int_equal(predict_point_at(v, PREDICT_MODEL, vel, NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_string_equal(p.phase, "displacement");
	assert_non_null(strstr(p.range_note, "laminar"));
	want = 0.5 * mi.density_kgpm3 * mi.wetted_area_m2 * vel * vel *
	    (1.328 / sqrt(500.0) + mi.dcf);
	assert_rel(p.friction_n, want, 1e-12, "laminar friction at Re 500");
	assert_true(p.r_total_n >= p.friction_n && isfinite(p.r_over_w));
	/* a sweep from rest: every point has a status, none is refused */
	for (i = 0; i < 51; i++)
		spd[i] = 0.0001 * i;
	assert_int_equal(predict_sweep(v, PREDICT_MODEL, spd, 51, NULL, pts), 0);
	assert_int_equal(pts[0].status, PREDICT_OK);
	assert_true(pts[0].r_total_n == 0);
	for (i = 1; i < 51; i++) {
		assert_true(pts[i].status == PREDICT_OUT_OF_RANGE);
		assert_true(pts[i].r_total_n > pts[i - 1].r_total_n || i == 1);
	}
	vehicle_free(v);
	/* the command keeps every row and exits 0 (needs $BIN, as test_calib_apply) */
	if (bin != NULL) {
		char cmd[1024], line[512];
		FILE *fp;
		int rows = 0, rc;

		snprintf(cmd, sizeof(cmd), "%s%s%s/tank predict --scale model --speeds 0:0.5:0.001 "
		    "--csv", bin[0] == '/' || getenv("TOP") == NULL ? "" : getenv("TOP"),
		    bin[0] == '/' || getenv("TOP") == NULL ? "" : "/", bin);
		fp = popen(cmd, "r");
		assert_non_null(fp);
		while (fgets(line, sizeof(line), fp) != NULL)
			rows++;
		rc = pclose(fp);
		if (rc != 0 || rows != 502) {
			print_error("%s: exit %d, %d lines (want 0 and header + 501)\n", cmd, rc, rows);
			fail();
		}
	}
}

/*
 * The water's normal force from the balance, computed here from the
 * definition and not by the solver: heave by bisection in lambda
 * (Savitsky's lift plus the wings' at the keel depth that lambda gives =
 * W), then surge and heave solved for N (the determinant cos eps; the
 * sympy derivation in the review equil.md, table "T, N with extra drag"):
 *   N cos eps = Delta_h cos(tau + eps) - D_f sin eps - D_x sin(tau + eps),
 * D_x the wings' and hull's air drag plus the whisker spray scaled by
 * lambda / lambda_cw (equilibrium.c's factor).  -1 where the wings carry
 * the weight at lambda = 0 (no water-borne state at all).
 */
static double
normal_force_n(const struct vehicle *v, const struct vehicle_scale *sc, double speed_mps,
    double tau)
{
	const struct vehicle_hull *vh = &sc->hull;
	struct savitsky_hull h = { vh->beam_m, vh->deadrise_rad, vh->lcg_m, vh->vcg_m,
		vh->thrust_angle_rad, vh->thrust_offset_m, 0 };
	struct savitsky_flow f = { speed_mps, sc->density_kgpm3, sc->viscosity_m2ps, v->g_mps2,
		v->line, sc->dcf };
	struct savitsky_attitude a;
	struct aero_forces af;
	struct spray_out so;
	double w = vh->mass_kg * v->g_mps2, lo = 0, hi = 20, lcw, dx, te = tau + vh->thrust_angle_rad;
	int k;

	for (k = 0; k < 200; k++) {
		double mid = k == 0 ? 0 : 0.5 * (lo + hi);

		assert_true(savitsky_attitude_at(&h, &f, tau, mid, &a) >= 0);
		assert_true(equilibrium_aero_at(sc, speed_mps, tau, a.keel_depth_m, &af) >= 0);
		if (k == 0) {
			if (af.lift_n >= w)
				return -1;
			continue;
		}
		if (a.lift_n + af.lift_n < w)
			lo = mid;
		else
			hi = mid;
	}
	assert_int_equal(spray_whisker(speed_mps, h.beam_m, h.deadrise_rad, tau, f.density_kgpm3,
	    f.viscosity_m2ps, &so), 0);
	lcw = tan(h.deadrise_rad) / (2.0 * M_PI * tan(tau));
	dx = af.drag_n + so.drag_n * (a.lambda < lcw ? a.lambda / lcw : 1.0);
	return ((w - af.lift_n) * cos(te) - a.friction_n * sin(h.thrust_angle_rad) - dx * sin(te)) /
	    cos(h.thrust_angle_rad);
}

/* The trim where the airborne pitch residual (N = 0, T = D / cos(tau + eps)) is zero. */
static double
airborne_trim(const struct vehicle_scale *sc, double speed_mps, double lo, double hi)
{
	int k;

	for (k = 0; k < 60; k++) {
		double mid = 0.5 * (lo + hi), te = mid + sc->hull.thrust_angle_rad;
		struct aero_forces af;

		assert_true(equilibrium_aero_at(sc, speed_mps, mid, 0, &af) >= 0);
		if (af.drag_n / cos(te) * sc->hull.thrust_offset_m + af.moment_nm > 0)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

/*
 * Near take-off a hull that the wings have nearly lifted has N < 0 at
 * its heave root (the thrust's and drag's vertical parts, equilibrium.c
 * pitch_moment_clear): the water would pull it down.  Those states were
 * counted on the water, and the residual had a step of D_x sin(tau) c
 * (0.064 N m at model Fn_vol 8.6, 2 % of W b) where lambda reached 0;
 * the solver took the step for a root: "planing" rows with lambda 0 and
 * a residual of 0.065 N m inside the no-equilibrium band, and take-off
 * at model Fn_vol 8.604 instead of 8.54.  Held here: every state the
 * solver calls water-borne has N > 0; the residual across the hull's
 * leaving the water changes by under 1e-3 W b (of a 0.002 deg step,
 * where its slope alone moves it ~3e-4 N m at model scale, i.e. 1e-4 W b);
 * every water-borne row of the model sweep has |residual| < 1e-3 W b; and
 * take-off is where N at the wings' own trim (the airborne root, found
 * here by bisection on the airborne residual) reaches 0, found by an
 * independent bisection in speed on that N (within 1e-3 m/s, the two
 * bisections' tolerances and the trim tolerance's effect together).
 */
static void
test_clear_of_water_consistent(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	const struct vehicle_scale *sc = &v->model;
	double w = sc->hull.mass_kg * v->g_mps2, wb = w * sc->hull.beam_m, lo, hi;
	static const double fns[] = { 8.45, 8.55, 8.6 };
	struct predict_point p, to;
	struct predict_opts o;
	int i, k, rows = 0;

	for (i = 0; i < 3; i++) {
		double speed = vehicle_speed_at_fn(v, PREDICT_MODEL, fns[i]), prev = NAN;
		int prev_air = -1, switches = 0;

		for (k = 0; k <= 1000; k++) {
			struct equilibrium_result r;

			assert_true(equilibrium_at_trim(v, sc, speed, sc->density_kgpm3,
			    sc->viscosity_m2ps, (6.0 + 0.002 * k) * DEG, &r) >= 0);
			if (!r.airborne && !(r.bal.normal_n > 0)) {
				print_error("Fn_vol %.3f tau %.3f: water-borne with N %.4g\n", fns[i],
				    6.0 + 0.002 * k, r.bal.normal_n);
				fail();
			}
			if (prev_air >= 0 && prev_air != r.airborne) {
				switches++;
				if (!(fabs(r.bal.moment_nm - prev) < 1e-3 * wb)) {
					print_error("Fn_vol %.3f tau %.3f: residual step %.4g N m\n",
					    fns[i], 6.0 + 0.002 * k, r.bal.moment_nm - prev);
					fail();
				}
			}
			prev = r.bal.moment_nm;
			prev_air = r.airborne;
		}
		assert_int_equal(switches, 1);
	}
	for (i = 0; i <= 32; i++) {
		double fn = 7.85 + 0.025 * i;

		assert_true(predict_point_at(v, PREDICT_MODEL, vehicle_speed_at_fn(v, PREDICT_MODEL,
		    fn), NULL, &p) >= 0);
		if (p.status == PREDICT_AIRBORNE || p.status == PREDICT_NO_EQUILIBRIUM)
			continue;
		rows++;
		if (!(fabs(p.residual) < 1e-3 * wb) || !(p.lambda > 0)) {
			print_error("Fn_vol %.3f: water-borne, lambda %.3g, residual %.4g N m\n", fn,
			    p.lambda, p.residual);
			fail();
		}
	}
	assert_int_equal(rows, 4);	/* Fn_vol 7.85-7.925, then the gap */
	/* take-off: N at the airborne trim through 0, bisected in speed */
	lo = vehicle_speed_at_fn(v, PREDICT_MODEL, 8.3);
	hi = vehicle_speed_at_fn(v, PREDICT_MODEL, 8.8);
	for (k = 0; k < 40; k++) {
		double mid = 0.5 * (lo + hi), ta = airborne_trim(sc, mid, 5 * DEG, 9 * DEG);

		if (normal_force_n(v, sc, mid, ta) > 0)
			lo = mid;
		else
			hi = mid;
	}
	predict_opts_default(&o);
	assert_int_equal(predict_takeoff(v, PREDICT_MODEL, 12.0, 1e-4, &o, &to, NULL), PREDICT_OK);
	print_message("take-off %.5f m/s (Fn_vol %.4f), N = 0 at %.5f m/s\n", to.speed_mps,
	    to.fn_vol, lo);
	assert_true(fabs(to.speed_mps - lo) < 1e-3);
	vehicle_free(v);
}

/*
 * An airborne row's note opens with its lift in weights and, where they
 * do not carry the weight to 0.0005 W, what the wings' lift and the
 * thrust's (T sin(tau + eps), T = D_aero / cos(tau + eps))
 * leave over upward, with its sign.  eps_rad is the thrust line's angle
 * to the keel (thrust.angle_deg).
 */
static void
assert_lift_note(const struct predict_point *p, double eps_rad)
{
	char want[128];
	double up = (p->aero_lift_n + p->aero_drag_n * tan(p->trim_rad + eps_rad) - p->weight_n) /
	    p->weight_n;
	size_t n;

	n = (size_t)snprintf(want, sizeof(want), "lift %.2f W", p->aero_lift_n / p->weight_n);
	if (fabs(up) >= 0.0005)
		snprintf(want + n, sizeof(want) - n, " (heave not balanced: %+.3f W)", up);
	n = strlen(want);
	if (strncmp(p->range_note, want, n) != 0 || p->range_note[n] != ';')
		fail_msg("note '%s', want it to open with '%s;' (up %.6f W)", p->range_note, want, up);
}

/*
 * The default vehicle's airborne points are trimmed by a main wing at
 * 18.0 deg, 3 deg past its fitted -10..15 deg (aero.h), and said nothing:
 * the status is still airborne, and the range note names the wing as an
 * out_of_range point's would (the water-borne row at model Fn_vol 8.6,
 * at nearly the same trim, used to say "aero: main alpha 18.0 deg").  The
 * hull's own note (lambda 0, chines dry) is not for a hull out of the
 * water.  Both scales, and the take-off point.
 */
static void
test_airborne_note(void **state)
{
	static const struct vehicle_override eps = { "thrust.angle_deg", "4" };
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_point p, to;
	int sc;

	for (sc = 0; sc < 2; sc++) {
		enum predict_scale s = sc ? PREDICT_MODEL : PREDICT_FULL;

		/*
		 * An airborne row balances pitch, not heave: at full-scale Fn_vol
		 * 10 the wings lift 85.3 kN of the 64.7 kN weight, and the note
		 * says so in weights (1.32 W, +0.338 W with the thrust's lift),
		 * ahead of the wing's range.
		 */
		assert_int_equal(predict_point_at(v, s, vehicle_speed_at_fn(v, s, 10.0), NULL, &p),
		    PREDICT_AIRBORNE);
		assert_true(p.aero_lift_n > 1.25 * p.weight_n);
		assert_lift_note(&p, 0);
		assert_non_null(strstr(p.range_note, " W (heave not balanced: +0."));
		assert_non_null(strstr(p.range_note, " W); aero: main"));
		assert_int_equal(predict_point_at(v, s, vehicle_speed_at_fn(v, s, sc ? 8.65 : 9.0),
		    NULL, &p), PREDICT_AIRBORNE);
		assert_string_equal(p.phase, "airborne");
		assert_lift_note(&p, 0);
		assert_non_null(strstr(p.range_note, "; aero: main alpha 18.0 deg"));
		/* the take-off point too (model scale: lift 0.99 W, nearly balanced) */
		assert_int_equal(predict_takeoff(v, s, 12.0, 1e-2, NULL, &to, NULL), PREDICT_OK);
		assert_int_equal(to.status, PREDICT_AIRBORNE);
		assert_lift_note(&to, 0);
		assert_non_null(strstr(to.range_note, "main alpha 18.0 deg"));
	}
	vehicle_free(v);
	/*
	 * A thrust line 4 deg up from the keel: its lift is T sin(tau + eps),
	 * the angle added to the trim (equilibrium.c's airborne balance).  At
	 * full-scale Fn_vol 10 that is +0.347 W, where the angle left out
	 * gives +0.336 W and subtracted +0.325 W (the note's step 0.001 W).
	 */
	v = test_vehicle_load(&eps, 1);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 10.0),
	    NULL, &p), PREDICT_AIRBORNE);
	assert_lift_note(&p, 4.0 * DEG);
	vehicle_free(v);
}

/*
 * The pre-planing blends inherit the status of what they blend: trim,
 * lambda and keel depth take the Fn_vol 2 anchor with weight s(Fn - 1),
 * the resistance takes the planing equilibrium at the same speed with
 * w2 = s((Fn - 1.8) / 0.2).  With LCG 5.5 m (the review's case, equil.md
 * defect 3) both are Savitsky solutions with lambda 5.7 > 4: at Fn_vol
 * 2.000 the point was wholly the anchor's and said ok, at 2.05 the same
 * solution said out_of_range.  Now every point with a weight > 0 on an
 * out-of-range solution is out_of_range and names it; Fn_vol 1.0 (s = 0)
 * stays ok.
 */
static void
test_blend_status(void **state)
{
	static const struct vehicle_override ov[] = { { "hull.lcg_m", "5.5" } };
	struct vehicle *v = load(proto_ini, ov, 1);
	struct predict_point p;
	static const double fns[] = { 1.05, 1.5, 1.8, 1.85, 1.9, 1.95, 2.0, 2.05 };
	int i;

	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 1.0),
	    NULL, &p), PREDICT_OK);
	for (i = 0; i < 8; i++) {
		assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v,
		    PREDICT_FULL, fns[i]), NULL, &p), PREDICT_OUT_OF_RANGE);
		if (fns[i] >= 2.05) {
			assert_non_null(strstr(p.range_note, "lambda 5."));
			continue;
		}
		/* the anchor: Savitsky's lambda 5.70 at Fn_vol 2 */
		assert_non_null(strstr(p.range_note, "Fn_vol 2 anchor: lambda 5.70"));
		/* the resistance's planing share, once w2 > 0 (its tau or lambda) */
		if (fns[i] > 1.8)
			assert_non_null(strstr(p.range_note, "planing blend: "));
		else
			assert_null(strstr(p.range_note, "planing blend"));
	}
	vehicle_free(v);
}


/*
 * a's and b's water-borne equilibrium at Fn_vol fn, full scale (sc 0) or
 * the model's (1), each in its own scale's water, at a tolerance of 1e-5
 * and a budget of 100 iterations: the statuses in *sa, *sb, the results zeroed
 * before the solve (so a memcmp sees only what the solver wrote).
 */
static void
pair_planing(const struct vehicle *a, const struct vehicle *b, int sc, double fn,
    struct equilibrium_result *ra, struct equilibrium_result *rb, int *sa, int *sb)
{
	const struct vehicle_scale *as = sc ? &a->model : &a->full;
	const struct vehicle_scale *bs = sc ? &b->model : &b->full;
	double sp = vehicle_speed_at_fn(a, sc ? PREDICT_MODEL : PREDICT_FULL, fn);

	memset(ra, 0, sizeof(*ra));
	memset(rb, 0, sizeof(*rb));
	*sa = equilibrium_planing(a, as, sp, as->density_kgpm3, as->viscosity_m2ps, 1e-5,
	    100, ra);
	*sb = equilibrium_planing(b, bs, sp, bs->density_kgpm3, bs->viscosity_m2ps, 1e-5,
	    100, rb);
}

/*
 * Whole equilibrium results of a and b (the same vehicle, one with its
 * grid, one without) at both scales over Fn_vol 2..9.5 (pre-take-off, the
 * hump, near and past take-off): the same status and bits.  The answers
 * with a wetted hull, the ones whose solve took the spray's terms.
 */
static int
grid_same_answers(const struct vehicle *a, const struct vehicle *b)
{
	static const double fn[] = { 2.0, 3.0, 4.5, 6.0, 7.5, 8.5, 9.5 };
	struct equilibrium_result ra, rb;
	int i, sc, wet = 0;

	for (sc = 0; sc < 2; sc++)
		for (i = 0; i < (int)(sizeof(fn) / sizeof(fn[0])); i++) {
			int sa, sb;

			pair_planing(a, b, sc, fn[i], &ra, &rb, &sa, &sb);
			assert_int_equal(sa, sb);
			assert_memory_equal(&ra, &rb, sizeof(ra));
			wet += sa >= 0 && ra.att.lambda > 0;
		}
	return wet;
}

/*
 * The scan grid's calls of the trims' and the spray's terms, formed by
 * the loader (equilibrium_grid_prepare), give the bits a context forms
 * for itself: the default vehicle's equilibrium at both scales over
 * Fn_vol 2..9.5 (pre-take-off, the hump, near and past take-off) with the
 * grid and with it marked not formed, whole results compared.  And the
 * spray's angles of another deadrise are not read: the vehicle's hull
 * replaced by one of 24 deg deadrise (the file's is 18) after loading,
 * its grid still the 18 deg one's, must give the bits of a vehicle loaded
 * with deadrise_deg = 24; with the grid's angles taken whatever the
 * deadrise (equilibrium.c's grid_spray set to 1) they are 18 deg's, and
 * this fails.  The deadrise is one the wings do not see (the loader's
 * aero geometry has no deadrise), so the two vehicles differ in it alone.
 */
static void
test_scan_grid_same_bits(void **state)
{
	static const struct vehicle_override ov[] = { { "hull.deadrise_deg", "24" } };
	struct vehicle *v, *d24, *c;
	struct equilibrium_result a, b;
	int k, sc, moved = 0;

	(void)state;
	v = test_vehicle_load(NULL, 0);
	d24 = test_vehicle_load(ov, 1);
	c = malloc(sizeof(*c));
	assert_non_null(c);
	assert_true(v->grid.ok);
	for (k = 0; k < 2; k++) {
		/* k 0: the grid marked not formed; k 1: d24's hull under v's grid */
		*c = *v;	/* shares v's wings: freed with v alone */
		if (k == 0) {
			c->grid.ok = 0;
		} else {
			c->full.hull = d24->full.hull;
			c->model.hull = d24->model.hull;
		}
		assert_true(grid_same_answers(k == 0 ? v : d24, c) > 0);
	}
	/* the hull change must show at the hump, else this could not tell */
	for (sc = 0; sc < 2; sc++) {
		const struct vehicle_scale *vs = sc ? &v->model : &v->full;
		const struct vehicle_scale *ds = sc ? &d24->model : &d24->full;
		double sp = vehicle_speed_at_fn(v, sc ? PREDICT_MODEL : PREDICT_FULL, 3.0);

		memset(&a, 0, sizeof(a));
		memset(&b, 0, sizeof(b));
		assert_true(equilibrium_planing(v, vs, sp, vs->density_kgpm3, vs->viscosity_m2ps,
		    1e-5, 100, &a) >= 0);
		assert_true(equilibrium_planing(d24, ds, sp, ds->density_kgpm3, ds->viscosity_m2ps,
		    1e-5, 100, &b) >= 0);
		moved += a.att.trim_rad != b.att.trim_rad;
	}
	assert_int_equal(moved, 2);
	free(c);
	vehicle_free(d24);
	vehicle_free(v);
}

/*
 * What the grid holds is read only where it says so.  A grid marked not
 * formed (grid.ok 0, as in a vehicle the loader did not finish) is not
 * read at all: the default vehicle's copy with every other byte of its
 * grid 0xff (NaN trims and terms, every spray bit set, its deadrise the
 * hull's) gives the loaded vehicle's bits; with ctx_init taking the grid
 * whatever grid.ok, this fails (the k 0 half of test_scan_grid_same_bits,
 * whose grid is still right, cannot tell).  And a grid point whose spray
 * spray_whisker_angles refused (deadrise 0: at every trim, grid.spray_ok
 * 0) is not taken: the loaded vehicle of deadrise_deg = 0, its grid's
 * deadrise the hull's, gives the bits of its copy without a grid; with
 * spray_ok's bit not checked, the refused point's zero angles give a NaN
 * spray drag and this fails.
 */
static void
test_scan_grid_unformed_not_read(void **state)
{
	static const struct vehicle_override ov[] = { { "hull.deadrise_deg", "0" } };
	struct vehicle *v, *d0, *c;
	int k;

	(void)state;
	v = test_vehicle_load(NULL, 0);
	d0 = test_vehicle_load(ov, 1);
	c = malloc(sizeof(*c));
	assert_non_null(c);
	assert_true(v->grid.ok && d0->grid.ok);
	assert_true(d0->grid.spray_ok == 0 && d0->grid.deadrise_rad == d0->full.hull.deadrise_rad);
	for (k = 0; k < 2; k++) {
		const struct vehicle *ref = k == 0 ? v : d0;

		*c = *ref;	/* shares ref's wings: freed with ref alone */
		memset(&c->grid, 0xff, sizeof(c->grid));
		c->grid.ok = 0;
		c->grid.deadrise_rad = ref->full.hull.deadrise_rad;
		/* wetted answers: the spray's terms were asked for */
		assert_true(grid_same_answers(ref, c) > 0);
	}
	free(c);
	vehicle_free(d0);
	vehicle_free(v);
}

/*
 * Whole equilibrium results of a and b at both scales over Fn_vol
 * 8.5..10, where the default vehicle takes off (full scale from about
 * 9.1): the number of answers that differ in status or any bit, and in
 * *airborne the number of a's airborne answers.
 */
static int
clear_answers_differ(const struct vehicle *a, const struct vehicle *b, int *airborne)
{
	static const double fn[] = { 8.5, 8.9, 9.0, 9.2, 9.5, 9.8, 10.0 };
	struct equilibrium_result ra, rb;
	int i, sc, differ = 0;

	*airborne = 0;
	for (sc = 0; sc < 2; sc++)
		for (i = 0; i < (int)(sizeof(fn) / sizeof(fn[0])); i++) {
			int sa, sb;

			pair_planing(a, b, sc, fn[i], &ra, &rb, &sa, &sb);
			differ += sa != sb || memcmp(&ra, &rb, sizeof(ra)) != 0;
			*airborne += sa >= 0 && ra.airborne;
		}
	return differ;
}

/* Apply spoil to every hull-clear entry of both of v's scales; the entries spoiled. */
static int
clear_spoil(struct vehicle *v, void (*spoil)(struct wing_channel_pre *e, int i))
{
	struct wing_channel_pre *e;
	int sc, k, i, n = 0;

	for (sc = 0; sc < 2; sc++)
		for (k = 0; k < v->nwings; k++)
			for (i = 0; (e = aero_vehicle_clear_entry(sc ? v->model.aero : v->full.aero, k,
			    i)) != NULL; i++, n++)
				spoil(e, i);
	return n;
}

static void
spoil_values(struct wing_channel_pre *e, int i)
{
	(void)i;
	memset(&e->ch, 0xff, sizeof(e->ch));
	memset(&e->sigma, 0xff, sizeof(e->sigma));
}

static void
spoil_keys(struct wing_channel_pre *e, int i)
{
	(void)i;
	memset(e->key, 0xff, sizeof(e->key));
}

/* each entry keyed as the trim before it (entry 0 as none): a table out of step */
static void
spoil_shift(struct wing_channel_pre *e, int i)
{
	static double prev[4];
	double k[4];

	memcpy(k, e->key, sizeof(k));
	if (i == 0)
		memset(e->key, 0xff, sizeof(e->key));
	else
		memcpy(e->key, prev, sizeof(prev));
	memcpy(prev, k, sizeof(k));
}

/*
 * The wings' channels at the hull-clear grid trims, formed by the loader
 * (aero_vehicle_clear_prepare from equilibrium_grid_prepare), give the
 * bits the calls form: the default vehicle's equilibria at both scales
 * around and past take-off, with the table and with it forgotten (n 0),
 * whole results compared (answers airborne among them: where the table
 * is read).  The table is read there: with every entry's channel and
 * sigma NaN (0xff) but their keys kept, some answers change (with ctx_aero
 * passing no grid index, none would, and the first half could not
 * tell).  And an entry is read only for its own input: with the keys
 * 0xff (a NaN key matches nothing), or each entry keyed as the trim
 * before it (a table out of step with the grid), over the NaN values, the
 * bits are the loaded vehicle's; with the key compare left out of
 * wing_coeffs_eval_pre, both fail.
 */
static void
test_clear_trims_same_bits(void **state)
{
	struct vehicle *v, *w;
	int airborne, n;

	(void)state;
	v = test_vehicle_load(NULL, 0);
	w = test_vehicle_load(NULL, 0);
	assert_non_null(aero_vehicle_clear_entry(v->full.aero, 1, EQUILIBRIUM_SCAN_STEPS));
	assert_int_equal(aero_vehicle_clear_prepare(w->full.aero, 0, NULL, NULL, NULL), 0);
	assert_int_equal(aero_vehicle_clear_prepare(w->model.aero, 0, NULL, NULL, NULL), 0);
	assert_null(aero_vehicle_clear_entry(w->full.aero, 0, 0));
	assert_int_equal(clear_answers_differ(v, w, &airborne), 0);
	assert_true(airborne >= 4);
	/* the table formed again, then spoiled */
	equilibrium_grid_prepare(w);
	n = clear_spoil(w, spoil_values);
	assert_int_equal(n, 2 * 2 * (EQUILIBRIUM_SCAN_STEPS + 1));
	assert_true(clear_answers_differ(v, w, &airborne) > 0);
	clear_spoil(w, spoil_shift);
	assert_int_equal(clear_answers_differ(v, w, &airborne), 0);
	clear_spoil(w, spoil_keys);
	assert_int_equal(clear_answers_differ(v, w, &airborne), 0);
	vehicle_free(w);
	vehicle_free(v);
}

/*
 * A pre-planing point at exactly the Fn_vol 2 anchor's speed, in the
 * scale's own water and with the default options (a sweep's Fn_vol 2.0
 * point), takes the anchor's equilibrium for its resistance blend
 * instead of solving it again (predict.c; about 100,000 instructions, 1 %
 * of bench_model's 100-speed sweep).  It must be the point a fresh solve
 * gives, every field to the bit: max_iter 101 instead of 100 makes the
 * same solve (Brent closes in a few iterations) but not the reused one.
 * The default vehicle at both scales (its anchor out of range, the main
 * wing in the water) and the wingless hull with LCG 5.5 m (lambda 5.70,
 * test_blend_status).  Fails with the anchor's spray and drag swapped.
 */
static void
test_anchor_speed_reused(void **state)
{
	static const struct vehicle_override ov[] = { { "hull.lcg_m", "5.5" } };
	struct vehicle *vs[2];
	struct predict_opts o;
	struct predict_point p, q;
	int i, sc;

	(void)state;
	vs[0] = test_vehicle_load(NULL, 0);
	vs[1] = load(proto_ini, ov, 1);
	predict_opts_default(&o);
	o.max_iter = 101;
	for (i = 0; i < 2; i++)
		for (sc = 0; sc < 2; sc++) {
			enum predict_scale s = sc ? PREDICT_MODEL : PREDICT_FULL;
			double v2 = vehicle_speed_at_fn(vs[i], s, 2.0);

			assert_true(predict_point_at(vs[i], s, v2, NULL, &p) >= 0);
			assert_true(predict_point_at(vs[i], s, v2, &o, &q) >= 0);
			assert_string_equal(p.phase, "pre-planing");
			assert_true(p.spray_n > 0);
			assert_string_equal(p.range_note, q.range_note);
			assert_memory_equal(&p, &q, sizeof(p));
		}
	vehicle_free(vs[0]);
	vehicle_free(vs[1]);
}

/*
 * ... and only there: with another tolerance, max_iter or water the
 * resistance blend's equilibrium at the anchor's speed is solved again
 * with those, not taken from the anchor (predict.c's three conditions).
 * At Fn_vol 2 the blend is all planing (w2 = 1), so the point's r_hydro_n
 * is that solve's drag and spray (to the bit), or not_converged with it.
 * The default vehicle at full scale: tolerance 0.05 rad (5,000 times the
 * default's; at 100 times Brent closes on the same bits), max_iter 1,
 * water of 1.1 times the file's viscosity (its density would move the
 * point off Fn_vol 2); each must give other bits than the anchor's
 * point, else it could not tell.
 */
static void
test_anchor_reuse_only_its_own(void **state)
{
	struct vehicle *v;
	struct predict_opts o[3];
	struct predict_point p, q;
	struct equilibrium_result r;
	double v2;
	int k, st;

	(void)state;
	v = test_vehicle_load(NULL, 0);
	v2 = vehicle_speed_at_fn(v, PREDICT_FULL, 2.0);
	assert_true(predict_point_at(v, PREDICT_FULL, v2, NULL, &p) >= 0);
	for (k = 0; k < 3; k++)
		predict_opts_default(&o[k]);
	o[0].tol_trim_rad = 0.05;
	o[1].max_iter = 1;
	o[2].viscosity_m2ps = 1.1 * v->full.viscosity_m2ps;
	for (k = 0; k < 3; k++) {
		double nu = isnan(o[k].viscosity_m2ps) ? v->full.viscosity_m2ps : o[k].viscosity_m2ps;

		assert_true(predict_point_at(v, PREDICT_FULL, v2, &o[k], &q) >= 0);
		st = equilibrium_planing(v, &v->full, v2, v->full.density_kgpm3, nu,
		    o[k].tol_trim_rad, o[k].max_iter, &r);
		print_message("options %d: status %d, r_hydro_n %.17g (anchor's %.17g)\n", k, q.status,
		    q.r_hydro_n, p.r_hydro_n);
		if (st == EQUILIBRIUM_NOT_CONVERGED) {
			assert_int_equal(q.status, PREDICT_NOT_CONVERGED);
			assert_int_not_equal(p.status, PREDICT_NOT_CONVERGED);
		} else {
			assert_true(st >= 0 && !r.airborne);
			assert_true(q.r_hydro_n == r.bal.drag_n + r.spray_n);
			assert_true(q.r_hydro_n != p.r_hydro_n);
		}
	}
	vehicle_free(v);
}

/*
 * A pre-planing point's note is its own, then the planing blend's, then
 * the Fn_vol 2 anchor's (above), and each can be a whole wing note: the
 * default vehicle's main wing is under the water and past 15 deg there,
 * so at Fn_vol 1.81-2.0 the three came to 200-207 characters and the
 * 160 of range_note cut the anchor's to "Fn_vol 2 anchor: aero: mai" at
 * both scales (20 of the 1,001 points of --fn 0:10:0.01 each).  The
 * note must end with the anchor's own note, whole (vehicle.h
 * sc->anchor.note, which the loader keeps).
 */
static void
test_blend_note_whole(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	int s, i;

	for (s = 0; s < 2; s++) {
		const struct vehicle_scale *sc = s == 0 ? &v->full : &v->model;
		char want[sizeof(sc->anchor.note) + 32];

		assert_int_equal(sc->anchor.status, HYDRO_OUT_OF_RANGE);
		snprintf(want, sizeof(want), "Fn_vol 2 anchor: %s", sc->anchor.note);
		for (i = 181; i <= 200; i++) {
			struct predict_point p;
			size_t n, k = strlen(want);

			assert_int_equal(predict_point_at(v, (enum predict_scale)s,
			    vehicle_speed_at_fn(v, (enum predict_scale)s, 0.01 * i), NULL, &p),
			    PREDICT_OUT_OF_RANGE);
			n = strlen(p.range_note);
			if (n < k || strcmp(p.range_note + n - k, want) != 0)
				fail_msg("%s Fn_vol %.2f: note (%zu chars) '%s' does not end with '%s'",
				    s ? "model" : "full", 0.01 * i, n, p.range_note, want);
			assert_non_null(strstr(p.range_note, "planing blend: aero: main"));
		}
	}
	vehicle_free(v);
}

/*
 * Brent running out of max_iter inside a bracket that holds a trim was
 * reported as "no trim in 0.2 .. 20 deg balances pitch" (the review's
 * d6.c: max_iter 1, 65 of 65 points of the default vehicle over Fn_vol
 * 2.05-8.45; 2, 25 of 65).  It is its own status now, with the count and
 * the bracket left; no point is no_equilibrium that has an equilibrium
 * at max_iter 100, and a converged point is as at max_iter 100.  Also the
 * library call itself, and a pre-planing point whose anchor is solved
 * with the caller's options (another water).
 */
static void
test_max_iter_reason(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_opts o, full;
	struct predict_point p, q;
	struct equilibrium_result r;
	char want[64];
	int m, i, nc;

	predict_opts_default(&full);
	for (m = 1; m <= 2; m++) {
		predict_opts_default(&o);
		o.max_iter = m;
		snprintf(want, sizeof(want), "trim not converged: max_iter %d used, bracket ", m);
		nc = 0;
		for (i = 0; i < 65; i++) {
			double speed = vehicle_speed_at_fn(v, PREDICT_FULL, 2.05 + 0.1 * i);

			assert_true(predict_point_at(v, PREDICT_FULL, speed, &o, &p) >= 0);
			assert_true(predict_point_at(v, PREDICT_FULL, speed, &full, &q) >= 0);
			assert_int_not_equal(q.status, PREDICT_NOT_CONVERGED);
			if (p.status == PREDICT_NOT_CONVERGED) {
				nc++;
				assert_true(strncmp(p.range_note, want, strlen(want)) == 0);
				assert_true(p.iterations > 0);
				assert_true(isnan(p.trim_rad));
				assert_string_equal(predict_status_name(p.status), "not_converged");
			} else {
				assert_int_equal(p.status, q.status);
			}
		}
		if (m == 1)
			assert_int_equal(nc, 65);
		else
			assert_true(nc > 0 && nc < 65);
	}
	assert_int_equal(equilibrium_planing(v, &v->full, vehicle_speed_at_fn(v, PREDICT_FULL, 3.0),
	    v->full.density_kgpm3, v->full.viscosity_m2ps, 1e-5, 1, &r), EQUILIBRIUM_NOT_CONVERGED);
	assert_true(r.iterations > 0 && strstr(r.note, "max_iter 1 used") != NULL);
	predict_opts_default(&o);
	o.max_iter = 1;
	o.density_kgpm3 = 1000;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 1.5),
	    &o, &p), PREDICT_NOT_CONVERGED);
	assert_non_null(strstr(p.range_note, "Fn_vol 2 anchor: trim not converged: max_iter 1"));
	vehicle_free(v);
}

/*
 * A pre-planing point whose planing solves cannot evaluate the model (no
 * bottom evaluation accepts the hull) says so, as a planing point does,
 * and not that no trim balances pitch: "Fn_vol 2 anchor: " or "planing
 * blend: " and "the model cannot be evaluated at a trim in 0.2 .. 20
 * deg" (EQUILIBRIUM_EVAL_FAILED), where both said "no planing trim ... to
 * blend towards", kept for no root (HYDRO_EINVAL).  The failure: the
 * default vehicle's thrust line at 50 deg in memory, past the 45 deg
 * savitsky.c's flow check accepts (the file refuses past 30, so no file
 * reaches it), after the load solved the anchor with the file's 0.  With
 * the scale's own water the anchor is that solve, and Fn_vol 1.9's blend
 * (w2 > 0) fails; in another water (the caller's density) the anchor is
 * solved at the call and fails (Fn_vol 1.5: no blend).  Fn_vol 3's
 * planing point is the note's model (test_no_root_is_not_failure).
 */
static void
test_preplaning_eval_failed_note(void **state)
{
	static const char ev[] = "the model cannot be evaluated at a trim in 0.2 .. 20 deg";
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_opts o;
	struct predict_point p;
	char want[128];
	double spd;

	(void)state;
	assert_true(v->full.anchor.status >= 0);
	v->full.hull.thrust_angle_rad = 50 * DEG;
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 3.0);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, NULL, &p), PREDICT_NO_EQUILIBRIUM);
	assert_string_equal(p.range_note, ev);
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.9);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, NULL, &p), PREDICT_NO_EQUILIBRIUM);
	snprintf(want, sizeof(want), "planing blend: %s", ev);
	if (strstr(p.range_note, want) == NULL || strstr(p.range_note, "to blend towards") != NULL)
		fail_msg("Fn_vol 1.9: note '%s', expected '%s'", p.range_note, want);
	predict_opts_default(&o);
	o.density_kgpm3 = 1000;
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.5);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, &o, &p), PREDICT_NO_EQUILIBRIUM);
	snprintf(want, sizeof(want), "Fn_vol 2 anchor: %s", ev);
	if (strstr(p.range_note, want) == NULL || strstr(p.range_note, "to blend towards") != NULL)
		fail_msg("Fn_vol 1.5: note '%s', expected '%s'", p.range_note, want);
	assert_true(isnan(p.trim_rad));
	vehicle_free(v);
}

/*
 * The pre-planing notes for no root (HYDRO_EINVAL, as against
 * test_preplaning_eval_failed_note's failures), which no test reached
 * (T36): the default vehicle's LCG moved 3 m aft in memory (3.7 to 0.7 m
 * from the transom, after the load solved the anchor with 3.7; a probe of
 * -3 .. +3 m found only this one with no planing root at Fn_vol 1.5-2)
 * has no trim in 0.2 .. 20 deg that balances pitch at the blend's Fn_vol
 * 1.9 (equilibrium_planing HYDRO_EINVAL, equilibrium_roots none): its
 * point says "no planing trim to blend towards".  In another water (the
 * caller's density) the anchor is solved at the call and has no root
 * either: Fn_vol 1.5 says "no planing trim at Fn_vol 2 to blend towards",
 * its trim unknown.  Both no_equilibrium.
 */
static void
test_preplaning_no_root_note(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct equilibrium_result g;
	struct equilibrium_root r[4];
	struct predict_opts o;
	struct predict_point p;
	double spd;

	(void)state;
	assert_true(v->full.anchor.status >= 0);
	assert_true(v->full.hull.lcg_m == 3.7);
	v->full.hull.lcg_m -= 3.0;
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.9);
	assert_int_equal(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, &g), HYDRO_EINVAL);
	assert_int_equal(equilibrium_roots(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, r, 4), 0);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, NULL, &p), PREDICT_NO_EQUILIBRIUM);
	assert_int_equal(p.status, PREDICT_NO_EQUILIBRIUM);
	if (strstr(p.range_note, "no planing trim to blend towards") == NULL)
		fail_msg("Fn_vol 1.9: note '%s'", p.range_note);
	predict_opts_default(&o);
	o.density_kgpm3 = 1000;
	spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.5);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, &o, &p), PREDICT_NO_EQUILIBRIUM);
	if (strstr(p.range_note, "no planing trim at Fn_vol 2 to blend towards") == NULL)
		fail_msg("Fn_vol 1.5: note '%s'", p.range_note);
	assert_true(isnan(p.trim_rad));
	vehicle_free(v);
}

/*
 * A take-off search that meets a point whose solve ran out of max_iter
 * cannot say where the craft lifts off: that point may be airborne.  It
 * read such a point as on the water, so with max_iter 2 the default
 * vehicle had "no take-off up to Fn_vol 20" (its take-off is at Fn_vol
 * 8.836 with the default 100), and with a 1.5 m main chord and max_iter 3
 * take-off moved from Fn_vol 12.155 to 12.204 (the scan point at 12.20
 * not converged, airborne in full).  Now PREDICT_NOT_CONVERGED with that
 * point in *out, *before untouched; the default max_iter is as before.
 */
static void
test_takeoff_not_converged(void **state)
{
	struct vehicle_override ov = { "wing.main.chord_m", "1.5" };
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_opts o, full;
	struct predict_point to, below, ref, ref_below;
	int st;

	(void)state;
	predict_opts_default(&full);
	predict_opts_default(&o);
	o.max_iter = 2;
	memset(&below, 0, sizeof(below));
	below.speed_mps = -1;	/* untouched */
	st = predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, &o, &to, &below);
	assert_int_equal(st, PREDICT_NOT_CONVERGED);
	assert_int_equal(to.status, PREDICT_NOT_CONVERGED);
	assert_true(to.fn_vol > 2.0 && to.fn_vol < 8.836);
	assert_non_null(strstr(to.range_note, "max_iter 2 used"));
	assert_true(below.speed_mps == -1);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, &full, &ref, &ref_below),
	    PREDICT_OK);
	assert_true(fabs(ref.fn_vol - 8.836) < 5e-4);
	vehicle_free(v);

	v = test_vehicle_load(&ov, 1);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, &full, &ref, &ref_below),
	    PREDICT_OK);
	assert_true(fabs(ref.fn_vol - 12.155) < 5e-4);
	o.max_iter = 3;
	st = predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, &o, &to, &below);
	/* never a take-off other than the converged one (speed tolerance 1e-3 m/s) */
	if (st == PREDICT_OK)
		assert_true(fabs(to.speed_mps - ref.speed_mps) <= 2e-3);
	assert_int_equal(st, PREDICT_NOT_CONVERGED);
	assert_int_equal(to.status, PREDICT_NOT_CONVERGED);
	vehicle_free(v);
}

/* s without its figures (each run of digits and '.' dropped), into out. */
static void
note_words(const char *s, char *out, size_t n)
{
	size_t k = 0;

	for (; *s != '\0' && k + 1 < n; s++)
		if (!((*s >= '0' && *s <= '9') || *s == '.'))
			out[k++] = *s;
	out[k] = '\0';
}

/*
 * `tank predict --roots` gives the stable root the table's trim has the
 * table's status and note.  The roots' states come from a cold start at
 * each trim (equilibrium_at_trim), the table's from the solve's warm one,
 * and the heave note used to be what the heave solve met on its way: the
 * cold start's deepest keel meets a wing's suction that a start next to
 * the root does not, so 18 of these 2,876 roots (REF_SEED layouts 7, 22,
 * 29, 30, 40) said "heave: least of its roots" where the table did not,
 * and layout 30 at Fn_vol 2.5 was out_of_range against ok.  Now the note
 * is the answer's state's (equilibrium.c, heave_unsure_at_answer).  The
 * two states still differ within the trim tolerance, and so may a note's
 * last printed digit (3 roots here: "lambda 0.53" / "0.54" at lambda
 * 0.534962 / 0.535014, "tau 1.23" / "1.24" at 1.23499 / 1.23500 deg):
 * the words and the status must agree, the figures within 2 tolerances
 * of trim.  2,878 since the least heave root is resolved (T24): layout 7
 * at full Fn_vol 6 (2.56985 deg, next to the jump of the least root at
 * 2.5698486 deg, equilibrium_bracket_is_root) and at model Fn_vol 6.25
 * (2.2587 deg) had no equilibrium before, their least roots' pairs
 * stepped over; a fine scan of every heave root there has M crossing
 * zero on the least root's branch at 2.569862 and 2.258671 deg.
 */
static void
test_roots_note_is_table_note(void **state)
{
	struct vehicle_override ov[12];
	char val[12][32];
	uint64_t x = REF_SEED;
	int n, k, sc, points = 0, differ = 0, heave = 0;

	(void)state;
	for (n = 0; n <= 60; n++) {
		struct vehicle *v;

		v = ref_layout_next(&x, n, ov, val);
		for (sc = 0; sc < 2; sc++) {
			enum predict_scale ps = sc ? PREDICT_MODEL : PREDICT_FULL;

			for (k = 0; k <= 26; k++) {
				double fn = 2.5 + 0.25 * k, spd = vehicle_speed_at_fn(v, ps, fn);
				static struct predict_root rr[64];
				char tw[sizeof(rr[0].range_note)], rw[sizeof(rr[0].range_note)];
				struct predict_point p;
				int st, nr, i;

				st = predict_point_at(v, ps, spd, NULL, &p);
				nr = predict_roots_at(v, ps, spd, NULL, rr, 64);
				assert_true(st >= 0 && nr >= 0 && nr <= 64);
				if (st == PREDICT_NO_EQUILIBRIUM || st == PREDICT_NOT_CONVERGED)
					continue;
				for (i = 0; i < nr && !rr[i].stable; i++)
					;
				/* the table's trim is the lowest stable root: test_planing_is_lowest_stable_root */
				if (i == nr || !(fabs(rr[i].trim_rad - p.trim_rad) < 2e-5))
					continue;
				points++;
				heave += strstr(p.range_note, "heave:") != NULL;
				note_words(p.range_note, tw, sizeof(tw));
				note_words(rr[i].range_note, rw, sizeof(rw));
				if (rr[i].status != p.status || strcmp(tw, rw) != 0) {
					print_error("layout %d scale %d Fn_vol %.2f: table %s '%s', root %d "
					    "%s '%s'\n", n, sc, fn, predict_status_name(p.status),
					    p.range_note, rr[i].root, predict_status_name(rr[i].status),
					    rr[i].range_note);
					differ++;
				}
			}
		}
		vehicle_free(v);
	}
	assert_int_equal(points, 2878);
	assert_true(heave > 100);	/* the sample holds the note */
	assert_int_equal(differ, 0);
}

/*
 * A point of the take-off search that cannot be computed (predict_point_at
 * < 0: here o's max_iter 0, a negative density, a tolerance of 0) stops
 * the search with that status, *out naming where (the first scan point,
 * Fn_vol 2.05), *before untouched.  Before, predict_takeoff read such a
 * point as on the water, and the point it read was never written (an
 * uninitialised local): the scan ran on to fn_max and answered
 * PREDICT_NO_EQUILIBRIUM, "no take-off".  A scale that is neither full nor
 * model is PREDICT_EINVAL too (it was no_equilibrium: Fn_vol 2's speed NaN,
 * a scan of no points).  The CLI validates every input that could reach
 * this (t_predict.sh), so the API is where it shows.
 */
static void
test_takeoff_refused_point(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_opts o[3];
	struct predict_point to, below;
	int k;

	(void)state;
	for (k = 0; k < 3; k++)
		predict_opts_default(&o[k]);
	o[0].max_iter = 0;
	o[1].density_kgpm3 = -1;
	o[2].tol_trim_rad = 0;
	for (k = 0; k < 3; k++) {
		memset(&below, 0, sizeof(below));
		below.speed_mps = -1;	/* untouched */
		assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, &o[k], &to, &below),
		    PREDICT_EINVAL);
		assert_int_equal(to.status, PREDICT_EINVAL);
		assert_string_equal(to.phase, "invalid");
		/* Fn_vol from the speed in the scale's water, as vehicle_speed_at_fn */
		assert_true(fabs(to.fn_vol - 2.05) < 1e-9);
		assert_true(fabs(to.speed_mps - vehicle_speed_at_fn(v, PREDICT_FULL, 2.05)) < 1e-9);
		assert_true(below.speed_mps == -1);
	}
	to.speed_mps = -1;
	assert_int_equal(predict_takeoff(v, (enum predict_scale)7, 20.0, 1e-3, NULL, &to, NULL),
	    PREDICT_EINVAL);
	assert_true(to.speed_mps == -1);
	vehicle_free(v);
}

/*
 * Where M first moves away from the other sign just above 0.2 deg it may
 * still turn inside the first step: a pair of roots there is searched for
 * all the same.  A probe 0.1 % above 0.2 deg that skipped the search then
 * (PAIR_PROBE, 7fe08c2) lost the stable root at two random layouts at
 * model scale (the 21st of REF_SEED's random_layout, Fn_vol 5.15, and the
 * 509th of test_random_layouts' seed, Fn_vol 7.45): "no equilibrium", and
 * take-off at 14.6 deg.  The reference is independent of the solve: a scan
 * of equilibrium_at_trim in 0.02 deg steps shows M bow-down at 0.2 deg,
 * bow-up from 0.30 (0.32) deg and bow-down again from 0.46 (0.50) deg, and
 * equilibrium_roots' lowest stable root is 0.4476 (0.4484) deg; the answer
 * must be that root to 2 tolerances, and a root (is_root).  The default
 * vehicle at full scale, Fn_vol 8.9 and 9.0 (airborne at the wings' own
 * trim, where the search finds nothing) keeps its lowest stable root too.
 */
static void
test_pair_not_skipped(void **state)
{
	static const char *keys[] = { "wing.main.incidence_deg", "wing.main.x_m",
	    "wing.main.te_height_m", "wing.tail.incidence_deg", "wing.tail.x_m",
	    "wing.tail.te_height_m", "thrust.offset_m", "thrust.angle_deg", "hull.vcg_m",
	    "hull.frontal_area_m2", "wing.main.airfoil", "wing.tail.airfoil" };
	static const char *vals[2][12] = {
		{ "12.8588", "1.47376", "0.21177", "3.58185", "6.68041", "0.574073", "-2.32527",
		  "4.7237", "0.897056", "6.18056", "naca6412", "naca4412" },
		{ "13.3245", "-1.88721", "1.48667", "8.0057", "6.7011", "1.24415", "-2.12979",
		  "-1.18465", "0.712719", "3.4763", "naca2412", "naca5412" },
	};
	static const double fn[4] = { 5.15, 7.45, 8.9, 9.0 };
	static const double root_deg[2] = { 0.4476, 0.4484 };
	struct predict_opts o;
	int k, i;

	(void)state;
	predict_opts_default(&o);
	for (k = 0; k < 4; k++) {
		struct vehicle_override ov[12];
		struct vehicle *v;
		const struct vehicle_scale *vs;
		struct equilibrium_root rr[32];
		struct equilibrium_result r;
		double spd, low = NAN;
		int nr;

		for (i = 0; i < 12; i++) {
			ov[i].key = keys[i];
			ov[i].value = k < 2 ? vals[k][i] : NULL;
		}
		v = test_vehicle_load(ov, k < 2 ? 12 : 0);
		vs = k < 2 ? &v->model : &v->full;
		spd = vehicle_speed_at_fn(v, k < 2 ? PREDICT_MODEL : PREDICT_FULL, fn[k]);
		assert_true(equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
		    o.tol_trim_rad, o.max_iter, &r) >= 0);
		nr = equilibrium_roots(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
		    o.tol_trim_rad, o.max_iter, rr, 32);
		assert_true(nr > 0 && nr <= 32);
		for (i = 0; i < nr && isnan(low); i++)
			if (rr[i].stable)
				low = rr[i].trim_rad;
		if (fabs(r.att.trim_rad - low) >= 2 * o.tol_trim_rad)
			print_error("Fn_vol %.2f: trim %.4f deg, lowest stable root %.4f deg\n", fn[k],
			    r.att.trim_rad / DEG, low / DEG);
		assert_true(fabs(r.att.trim_rad - low) < 2 * o.tol_trim_rad);
		if (k < 2) {
			/* equilibrium_roots and the grid scan agree to 1e-4 deg */
			assert_false(r.airborne);
			assert_true(fabs(r.att.trim_rad / DEG - root_deg[k]) < 1e-4);
			assert_true(is_root(v, vs, spd, r.att.trim_rad, o.tol_trim_rad));
		} else {
			assert_true(r.airborne);
		}
		vehicle_free(v);
	}
}

/*
 * A wing in suction may give heave several roots where the heave test at
 * the answer's own wetted length does not hold: suction grows as the keel
 * sinks.  REF_SEED's 549th random_layout at model scale, Fn_vol 5.30: the
 * table's answer is the least root, lambda 2.433 at 2.661 deg, and heave's
 * residual there has roots at lambda 2.434, 3.150 and 7.150 (a scan of
 * equilibrium.c's heave_residual in 0.002 steps at that trim, an
 * independent calculation outside the tree), the test holding from 2.566
 * on.  The table said ok with no note (heave_unsure_at_answer tested the
 * answer's wetted length alone); it must say "heave: least of its roots"
 * and be out of range, and equilibrium_at_trim at the answer's trim (what
 * --roots reports) must give the same note.  The answer's lambda matches
 * the scan's least root to 0.005.
 */
static void
test_heave_note_deeper_roots(void **state)
{
	static const struct vehicle_override ov[12] = {
		{ "wing.main.incidence_deg", "4.32993" }, { "wing.main.x_m", "-3.78132" },
		{ "wing.main.te_height_m", "1.00295" }, { "wing.tail.incidence_deg", "-1.34167" },
		{ "wing.tail.x_m", "3.15532" }, { "wing.tail.te_height_m", "0.569563" },
		{ "thrust.offset_m", "-2.07367" }, { "thrust.angle_deg", "-0.313949" },
		{ "hull.vcg_m", "1.14479" }, { "hull.frontal_area_m2", "3.52859" },
		{ "wing.main.airfoil", "naca0012" }, { "wing.tail.airfoil", "naca1412" },
	};
	struct vehicle *v = test_vehicle_load(ov, 12);
	struct equilibrium_result r, at;
	struct predict_opts o;
	double spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 5.30);

	(void)state;
	predict_opts_default(&o);
	assert_int_equal(equilibrium_planing(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, o.tol_trim_rad, o.max_iter, &r), HYDRO_OUT_OF_RANGE);
	assert_false(r.airborne);
	assert_true(fabs(r.att.trim_rad / DEG - 2.661) < 0.001);
	assert_true(fabs(r.att.lambda - 2.434) < 0.005);
	assert_non_null(strstr(r.note, "heave: least of its roots (wing suction)"));
	assert_true(equilibrium_at_trim(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, r.att.trim_rad, &at) >= 0);
	assert_string_equal(at.note, r.note);
	vehicle_free(v);
}

/*
 * The heave note comes last in an equilibrium's note, after the
 * attitude's and the wings': in notes of 160 it was cut off where both
 * wings are in the water (", heave: least of its roots (win"), and so
 * was every pre-planing point's copy of its Fn_vol 2 anchor's.  Two
 * cases found by a probe over random layouts (the first a drawing with
 * the wings low and nose-down, the second REF_SEED's 7th random_layout):
 * a full-scale point at Fn_vol 1.25, and equilibrium_at_trim at model
 * Fn_vol 1.0, trim 3 deg: notes of 278 and 169 characters, whole.
 */
static void
test_heave_note_whole(void **state)
{
	static const char heave[] = "heave: least of its roots (wing suction)";
	static const struct vehicle_override ov[12] = {
		{ "wing.main.incidence_deg", "-1.50144" }, { "wing.main.x_m", "-3.17692" },
		{ "wing.main.te_height_m", "0.439573" }, { "wing.tail.incidence_deg", "-1.89749" },
		{ "wing.tail.x_m", "7.63192" }, { "wing.tail.te_height_m", "0.792044" },
		{ "thrust.offset_m", "-1.83183" }, { "thrust.angle_deg", "-1.06142" },
		{ "hull.vcg_m", "1.11351" }, { "hull.frontal_area_m2", "5.89537" },
		{ "wing.main.airfoil", "naca5412" }, { "wing.tail.airfoil", "naca0012" },
	};
	struct vehicle_override ov7[12];
	char val[12][32];
	uint64_t x = REF_SEED;
	struct vehicle *v = test_vehicle_load(ov, 12);
	struct predict_point p;
	struct equilibrium_result r;
	const char *h;
	double spd;
	int k;

	(void)state;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 1.25),
	    NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_non_null(strstr(p.range_note, "Fn_vol 2 anchor: "));
	h = strstr(p.range_note, "heave: least of");
	assert_non_null(h);
	assert_string_equal(h, heave);		/* the anchor's note is the last */
	vehicle_free(v);
	for (k = 0; k < 7; k++)
		random_layout(&x, ov7, val);
	v = test_vehicle_load(ov7, 12);
	spd = vehicle_speed_at_fn(v, PREDICT_MODEL, 1.0);
	assert_true(equilibrium_at_trim(v, &v->model, spd, v->model.density_kgpm3,
	    v->model.viscosity_m2ps, 3.0 * DEG, &r) >= 0);
	assert_true(strlen(r.note) > 159);
	h = strstr(r.note, "heave: least of");
	assert_non_null(h);
	assert_string_equal(h, heave);
	vehicle_free(v);
}

/*
 * The heave note's test of deeper roots calls the wings at the hull alone
 * carrying the weight, the deep keel, unless its test cannot hold there
 * (equilibrium.c's heave_test_possible_at): no wing can be in suction
 * there (26bb312), or the wings in suction cannot lose lift as fast as the
 * test needs (the bound of aero_vehicle_suction_slope_bound_at_trim, held
 * by test_aero_vehicle's test_suction_slope_bound).  The gate is asked at
 * that deep keel: suction is only possible below a chord's clearance, and
 * the keel sinking brings a wing down to it.  The decision is read from
 * note_aero_calls.  REF_SEED's third random_layout at full scale, Fn_vol
 * 3.5: no wing can be in suction at the answer's keel, one can at the deep
 * keel (26bb312's gate made the call there, 1), but its loss of lift is
 * bounded under the floor, so none is made now (fails on 26bb312's gate).
 * REF_SEED's seventh at full scale, Fn_vol 7.0: the note is found by the
 * deeper-root search, so the call must be made (the note would be lost
 * by a gate that always skipped it; one that skipped too often, the bound
 * taken a hundredth of itself, loses layout 549's in
 * test_heave_note_deeper_roots).  The default vehicle at full-scale Fn_vol 3:
 * no gap converges at the deep keel (26bb312's measurement), so none is
 * made (fails with no gate); with [aero] channel = table, whose gaps
 * give no bound (aero_vehicle_suction_slope_bound_at_trim refuses, -1),
 * the call is made (a gate taking the refusal for 'cannot hold' fails).
 * Over the 600 REF_SEED layouts (both scales,
 * Fn_vol 0.5:10:0.1, 115,514 points and take-offs at 17 digits with their
 * notes, 9,326 of them with the heave note) the bound changed nothing.
 */
static void
test_heave_note_gate_depth(void **state)
{
	static const struct vehicle_override tab[] = { { "aero.channel", "table" } };
	struct vehicle *v;
	struct equilibrium_result r;

	(void)state;
	v = ref_layout(3);
	planing_full(v, 3.5, &r);
	assert_false(r.airborne);
	assert_false(r.aero.suction);
	assert_int_equal(r.note_aero_calls, 0);
	vehicle_free(v);
	v = ref_layout(7);
	planing_full(v, 7.0, &r);
	assert_false(r.airborne);
	assert_non_null(strstr(r.note, "heave: least of its roots (wing suction)"));
	assert_true(r.note_aero_calls > 0);
	vehicle_free(v);
	v = test_vehicle_load(NULL, 0);
	planing_full(v, 3.0, &r);
	assert_false(r.airborne);
	assert_int_equal(r.note_aero_calls, 0);
	vehicle_free(v);
	/* its wings through a channel table: no bound from the gaps, so the call is made */
	v = test_vehicle_load(tab, 1);
	planing_full(v, 3.0, &r);
	assert_false(r.airborne);
	assert_true(r.note_aero_calls > 0);
	vehicle_free(v);
}

/*
 * The heave balance at the state the solver gives: heave_brent stops
 * where the residual L_hydro + L_aero - W is within 1e-5 W at an iterate
 * (or its bracket is 1e-10 wide, far tighter), and that state is the one
 * returned.  So every water-borne state of equilibrium_at_trim, and the
 * answer of equilibrium_planing, balances heave to 1e-5 W, formed here as
 * the solver forms it (W = m g).  The default vehicle at both scales,
 * Fn_vol 1.5..9 every 0.25, trims 0.25..16 deg every 0.25 (3,590 states
 * on the water); the largest seen is 9.97e-6 W.  Each of those states
 * is one trim evaluated: iterations 1.
 */
static void
test_heave_closure(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_opts o;
	int sc, i, j, n = 0;

	(void)state;
	predict_opts_default(&o);
	for (sc = 0; sc < 2; sc++) {
		const struct vehicle_scale *vs = sc ? &v->model : &v->full;
		const double w = vs->hull.mass_kg * v->g_mps2;

		for (i = 0; i <= 30; i++) {
			double spd = vehicle_speed_at_fn(v, sc ? PREDICT_MODEL : PREDICT_FULL, 1.5 + 0.25 * i);
			struct equilibrium_result r;

			for (j = 1; j <= 64; j++) {
				assert_true(equilibrium_at_trim(v, vs, spd, vs->density_kgpm3,
				    vs->viscosity_m2ps, j * 0.25 * DEG, &r) >= 0);
				/* one trim evaluated (vehicle.h: iterations counts trims) */
				assert_int_equal(r.iterations, 1);
				if (r.airborne)
					continue;
				n++;
				if (!(fabs(r.att.lift_n + r.aero.lift_n - w) <= 1e-5 * w))
					fail_msg("scale %d Fn_vol %.2f trim %.2f deg: heave residual %g of W %g",
					    sc, 1.5 + 0.25 * i, j * 0.25, r.att.lift_n + r.aero.lift_n - w, w);
			}
			if (equilibrium_planing(v, vs, spd, vs->density_kgpm3, vs->viscosity_m2ps,
			    o.tol_trim_rad, o.max_iter, &r) >= 0 && !r.airborne &&
			    !(fabs(r.att.lift_n + r.aero.lift_n - w) <= 1e-5 * w))
				fail_msg("scale %d Fn_vol %.2f: answer's heave residual %g of W %g", sc,
				    1.5 + 0.25 * i, r.att.lift_n + r.aero.lift_n - w, w);
		}
	}
	assert_true(n > 3000);
	vehicle_free(v);
}

/*
 * The prototype at 14 m/s (thrust through the CG, no aerodynamics) by
 * hand from the point's own trim and wetted length (hydrodynamics.md
 * section 4): V_1 = V sqrt(1 - 0.0120 tau^1.1 / (lambda^0.5 cos tau)),
 * Re = V_1 lambda b / nu, D_f = rho V_1^2 lambda b^2 C_F / (2 cos beta)
 * with ITTC-57, and the point's friction is D_f / cos tau (eq. 21's
 * term), its R_hydro Delta tan tau + D_f / cos tau + D_ws, Delta = W (no
 * wings).  The friction to 1e-9 (the same formulas, another rounding);
 * the sum to 1e-9 of R_hydro.
 */
static void
test_planing_terms_by_hand(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	struct predict_point p;
	double tau, lam, v1, re, cf, df;

	(void)state;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, 14.0, NULL, &p), PREDICT_OK);
	tau = p.trim_rad;
	lam = p.lambda;
	v1 = 14.0 * sqrt(1 - 0.0120 * pow(tau / DEG, 1.1) / (sqrt(lam) * cos(tau)));
	re = v1 * lam * 2.4 / 1.19e-6;
	cf = 0.075 / ((log10(re) - 2) * (log10(re) - 2));
	df = 1025 * v1 * v1 * lam * 2.4 * 2.4 * cf / (2 * cos(18 * DEG));
	assert_rel(p.friction_n, df / cos(tau), 1e-9, "planing friction D_f / cos tau");
	assert_rel(p.hydro_load_n, 6600 * 9.81, 1e-12, "water-borne load");
	assert_rel(p.r_hydro_n, 6600 * 9.81 * tan(tau) + df / cos(tau) + p.spray_n, 1e-9,
	    "R_hydro = Delta tan tau + D_f / cos tau + D_ws");
	assert_rel(p.r_total_n, p.r_hydro_n, 1e-15, "no air drag");
	vehicle_free(v);
}

/*
 * The phase at the boundaries themselves (README section predict: below
 * Fn_vol 1 displacement, 1 to 2 pre-planing, above 2 planing): Fn_vol 1
 * and 2 exactly are pre-planing, the doubles next to them outside the
 * band are not.  vehicle_speed_at_fn and the point's Fn_vol are one
 * expression, so Fn_vol 1 and 2 come back exactly.
 */
static void
test_phase_at_boundaries(void **state)
{
	struct vehicle *v = load(proto_ini, NULL, 0);
	static const struct {
		double fn;
		const char *phase;
	} c[] = { { 1.0, "pre-planing" }, { 2.0, "pre-planing" } };
	struct predict_point p;
	size_t i;

	(void)state;
	for (i = 0; i < sizeof(c) / sizeof(c[0]); i++) {
		double s = vehicle_speed_at_fn(v, PREDICT_FULL, c[i].fn);

		assert_true(predict_point_at(v, PREDICT_FULL, s, NULL, &p) >= 0);
		assert_true(p.fn_vol == c[i].fn);
		assert_string_equal(p.phase, c[i].phase);
	}
	assert_true(predict_point_at(v, PREDICT_FULL, nextafter(vehicle_speed_at_fn(v,
	    PREDICT_FULL, 1.0), 0), NULL, &p) >= 0);
	assert_true(p.fn_vol < 1.0);
	assert_string_equal(p.phase, "displacement");
	assert_true(predict_point_at(v, PREDICT_FULL, nextafter(vehicle_speed_at_fn(v,
	    PREDICT_FULL, 2.0), 100), NULL, &p) >= 0);
	assert_true(p.fn_vol > 2.0);
	assert_string_equal(p.phase, "planing");
	vehicle_free(v);
}

/*
 * The laminar plate below Re 1e3 keeps the full scale's roughness
 * allowance, as the turbulent lines do (C_F + Delta C_F, eq. 15): the
 * prototype with Savitsky's 0.0004 at Re 500 (0.06 mm/s), Blasius
 * 1.328 / sqrt(Re) (Schlichting ch. 7).  To rounding (1e-12).
 */
static void
test_laminar_keeps_allowance(void **state)
{
	char text[700];
	struct vehicle *v;
	struct vehicle_info fi;
	struct predict_point p;
	double vel;

	(void)state;
	snprintf(text, sizeof(text), "%.*s[friction]\nline = ittc57\nroughness_allowance = 0.0004\n"
	    "[aero]\nhull_cd = 0\nfrontal_area_m2 = 3.6\n", (int)(strstr(proto_ini, "[friction]") -
	    proto_ini), proto_ini);
	v = load(text, NULL, 0);
	assert_int_equal(vehicle_info_at(v, PREDICT_FULL, &fi), 0);
	assert_true(fi.dcf == 0.0004);
	vel = 500.0 * 1.19e-6 / 9.9;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vel, NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_non_null(strstr(p.range_note, "laminar"));
	assert_rel(p.friction_n, 0.5 * 1025 * fi.wetted_area_m2 * vel * vel *
	    (1.328 / sqrt(500.0) + 0.0004), 1e-12, "laminar friction with Delta C_F");
	vehicle_free(v);
}

/*
 * Savitsky-Brown outside its envelope makes a pre-planing point
 * out_of_range with the regression's note (README section predict: the
 * Savitsky-Brown note is kept): the prototype with i_e 45 deg, past the
 * envelope's 40 (savbrown.c), at Fn_vol 1.5; the displacement point at
 * Fn_vol 0.5 does not use the regression and says nothing of it.
 */
static void
test_preplaning_savbrown_note(void **state)
{
	char text[700];
	const char *ie = strstr(proto_ini, "entrance_half_angle_deg = 20");
	struct vehicle *v;
	struct predict_point p;

	(void)state;
	assert_non_null(ie);
	snprintf(text, sizeof(text), "%.*sentrance_half_angle_deg = 45%s", (int)(ie - proto_ini),
	    proto_ini, ie + strlen("entrance_half_angle_deg = 20"));
	v = load(text, NULL, 0);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 1.5),
	    NULL, &p), PREDICT_OUT_OF_RANGE);
	assert_string_equal(p.phase, "pre-planing");
	assert_non_null(strstr(p.range_note, "Savitsky-Brown U (i_e 45.0 deg)"));
	assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 0.5),
	    NULL, &p) >= 0);
	assert_null(strstr(p.range_note, "Savitsky-Brown"));
	vehicle_free(v);
}

/*
 * predict_takeoff's scan ends at fn_max itself (predict.h: "scan in
 * Fn_vol steps of 0.05 from 2 to fn_max"): the default vehicle's take-off
 * found with fn_max the first airborne point of the scan, 2 + 0.05 k, is
 * the one found with fn_max 20 (the same scan and bisection), and with
 * fn_max 0.01 below it none is; fn_max not above 2 is a bad argument.
 */
static void
test_takeoff_scan_ends_at_fn_max(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_point to, t2;
	double fn_a;

	(void)state;
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, 1e-3, NULL, &to, NULL), PREDICT_OK);
	fn_a = 2.0 + 0.05 * ceil((to.fn_vol - 2.0) / 0.05);
	print_message("take-off Fn_vol %.4f, first airborne scan point %.2f\n", to.fn_vol, fn_a);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, fn_a, 1e-3, NULL, &t2, NULL), PREDICT_OK);
	assert_true(t2.speed_mps == to.speed_mps);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, fn_a - 0.01, 1e-3, NULL, &t2, NULL),
	    PREDICT_NO_EQUILIBRIUM);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 1.5, 1e-3, NULL, &t2, NULL),
	    PREDICT_EINVAL);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 2.0, 1e-3, NULL, &t2, NULL),
	    PREDICT_EINVAL);
	vehicle_free(v);
}

/*
 * A water-borne point found after points without pitch equilibrium that
 * come before any on the water is the branch the craft accelerates on,
 * not one past a gap (predict.c: "the last point with a load on the
 * water before the first point without pitch equilibrium"; a gap needs a
 * water-borne point below it).  The default vehicle with LCG 0.7 m (3 m
 * aft, test_preplaning_no_root_note's case, here from the file so the
 * scan and its anchor agree; the wings, placed from the CG, move with
 * it) has no trim balancing pitch at Fn_vol 2.05-2.20 (a probe of every
 * scan point: no_equilibrium there, on the water from 2.25 to take-off
 * at 8.848): the point below
 * take-off must be on the water within the bisection's 1e-3 m/s below
 * it, not the Fn_vol 2 point the search falls back on with no
 * water-borne point at all (no_equilibrium at LCG 0.7).
 */
static void
test_takeoff_gap_before_water(void **state)
{
	static const struct vehicle_override ov = { "hull.lcg_m", "0.7" };
	struct vehicle *v = test_vehicle_load(&ov, 1);
	struct predict_point p, to, below;

	(void)state;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL,
	    2.05), NULL, &p), PREDICT_NO_EQUILIBRIUM);
	assert_true(predict_point_at(v, PREDICT_FULL, vehicle_speed_at_fn(v, PREDICT_FULL, 2.25),
	    NULL, &p) >= 0);
	assert_true(p.hydro_load_n > 0 && p.status != PREDICT_NO_EQUILIBRIUM);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 12.0, 1e-3, NULL, &to, &below),
	    PREDICT_OK);
	assert_int_equal(to.status, PREDICT_AIRBORNE);
	assert_true(to.fn_vol > 2.25);
	assert_true(below.status == PREDICT_OK || below.status == PREDICT_OUT_OF_RANGE);
	assert_true(below.hydro_load_n > 0);
	assert_true(below.speed_mps < to.speed_mps && to.speed_mps - below.speed_mps <= 1e-3);
	vehicle_free(v);
}

/*
 * The take-off search bisects between the first airborne point of the
 * scan and the scan point below it (predict.c: "scan upwards in Fn_vol
 * steps of 0.05 for the first airborne point, then bisect between it
 * and the water-borne point below"), not from Fn_vol 2: with a tolerance
 * of 0.3 of the scan step (0.05 V(Fn_vol 2) / 2) that is two halvings of
 * the last step, so take-off is one of three speeds worked out here with
 * predict_point_at alone, and the point below it the last lower end.
 * Any bisection keeps take-off within the tolerance; only this one gives
 * these speeds (from Fn_vol 2, 137 steps away, the halvings fall
 * elsewhere).
 */
static void
test_takeoff_bisects_last_step(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_point p, to, below;
	double lo, hi, step, tol;
	int k;

	(void)state;
	lo = vehicle_speed_at_fn(v, PREDICT_FULL, 2.0);
	step = 0.05 * lo / 2.0;
	tol = 0.3 * step;
	/* the scan, as predict_takeoff steps it (hi += step: the same doubles) */
	for (hi = lo + step; ; hi += step) {
		assert_true(predict_point_at(v, PREDICT_FULL, hi, NULL, &p) >= 0);
		if (p.status == PREDICT_AIRBORNE)
			break;
		lo = hi;
		assert_true(hi < vehicle_speed_at_fn(v, PREDICT_FULL, 20.0));
	}
	for (k = 0; hi - lo > tol; k++) {
		double mid = 0.5 * (lo + hi);

		assert_true(predict_point_at(v, PREDICT_FULL, mid, NULL, &p) >= 0);
		if (p.status == PREDICT_AIRBORNE) {
			hi = mid;
		} else {
			assert_true(p.hydro_load_n > 0);	/* the default's branch reaches take-off */
			lo = mid;
		}
	}
	assert_int_equal(k, 2);
	assert_int_equal(predict_takeoff(v, PREDICT_FULL, 20.0, tol, NULL, &to, &below),
	    PREDICT_OK);
	assert_true(to.speed_mps == hi);
	assert_true(below.speed_mps == lo);
	vehicle_free(v);
}

/*
 * The resistance blend of Fn_vol 1.8 .. 2 takes a water-borne planing
 * equilibrium only: an airborne one has no hull resistance to blend
 * towards, and the point is no_equilibrium with "no planing trim to blend
 * towards" (predict.c, the w2 branch).  No vehicle file tried lifts off
 * below Fn_vol 2 (1000 kg and 600 kg hulls take off at 4.6 and 3.9), so
 * the default vehicle's stored anchor, which the Fn_vol 2 point itself
 * reuses, is marked airborne in memory.
 */
static void
test_blend_airborne_not_taken(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct predict_point p;

	(void)state;
	assert_true(v->full.anchor.status >= 0 && !v->full.anchor.airborne);
	assert_true(predict_point_at(v, PREDICT_FULL, v->full.anchor.speed_mps, NULL, &p) >= 0);
	assert_true(p.status == PREDICT_OK || p.status == PREDICT_OUT_OF_RANGE);
	assert_true(p.spray_n > 0);
	v->full.anchor.airborne = 1;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, v->full.anchor.speed_mps, NULL, &p),
	    PREDICT_NO_EQUILIBRIUM);
	assert_string_equal(p.phase, "pre-planing");
	assert_non_null(strstr(p.range_note, "no planing trim to blend towards"));
	vehicle_free(v);
}

/*
 * A pre-planing point whose Fn_vol 2 anchor has no equilibrium stays
 * no_equilibrium when its resistance blend's solve runs out of max_iter
 * (predict.c, range_left: "no_equilibrium stays the worse"): the anchor
 * with no root (its stored status set so in memory, since a hull with no
 * root at Fn_vol 2 had none at 1.9 either, test_preplaning_no_root_note),
 * max_iter 1 at Fn_vol 1.9, where the default vehicle's blend is
 * EQUILIBRIUM_NOT_CONVERGED (checked here), must say no_equilibrium with
 * the anchor's note, not not_converged; nor does a blend that cannot be
 * evaluated add its note.
 */
static void
test_blend_no_equilibrium_kept(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	struct equilibrium_result r;
	struct predict_opts o;
	struct predict_point p;
	double spd = vehicle_speed_at_fn(v, PREDICT_FULL, 1.9);

	(void)state;
	predict_opts_default(&o);
	o.max_iter = 1;
	assert_int_equal(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, o.tol_trim_rad, o.max_iter, &r), EQUILIBRIUM_NOT_CONVERGED);
	v->full.anchor.status = HYDRO_EINVAL;
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, &o, &p), PREDICT_NO_EQUILIBRIUM);
	assert_non_null(strstr(p.range_note, "no planing trim at Fn_vol 2 to blend towards"));
	/*
	 * A blend that cannot be evaluated (the thrust line at 50 deg in
	 * memory, test_preplaning_eval_failed_note's case) adds nothing to
	 * the anchor's no_equilibrium: its note is the anchor's alone.
	 */
	v->full.hull.thrust_angle_rad = 50 * DEG;
	assert_int_equal(equilibrium_planing(v, &v->full, spd, v->full.density_kgpm3,
	    v->full.viscosity_m2ps, 1e-5, 100, &r), EQUILIBRIUM_EVAL_FAILED);
	assert_int_equal(predict_point_at(v, PREDICT_FULL, spd, NULL, &p), PREDICT_NO_EQUILIBRIUM);
	assert_non_null(strstr(p.range_note, "no planing trim at Fn_vol 2 to blend towards"));
	assert_null(strstr(p.range_note, "planing blend"));
	vehicle_free(v);
}

/*
 * predict_sweep (predict.h: one predict_point_at each; the number of
 * points with status < 0, or -1 on bad arguments): each good point is
 * predict_point_at's own, the last one included; a speed
 * predict_point_at refuses (NaN, -1 m/s) is a zeroed point with its
 * speed, status PREDICT_EINVAL and phase "invalid", counted; no points
 * is no bad input (0, nothing written), a negative count or no speeds
 * a bad argument.
 */
static void
test_sweep_points(void **state)
{
	struct vehicle *v = test_vehicle_load(NULL, 0);
	static const double spd[4] = { 5.0, NAN, -1.0, 20.0 };
	struct predict_point pts[4], p, untouched;
	int i;

	(void)state;
	assert_int_equal(predict_sweep(v, PREDICT_FULL, spd, 4, NULL, pts), 2);
	for (i = 0; i < 4; i += 3) {
		assert_true(predict_point_at(v, PREDICT_FULL, spd[i], NULL, &p) >= 0);
		/* field by field: a struct copy need not copy its padding */
		assert_int_equal(pts[i].status, p.status);
		assert_string_equal(pts[i].phase, p.phase);
		assert_string_equal(pts[i].range_note, p.range_note);
		assert_true(pts[i].speed_mps == spd[i] && pts[i].fn_vol == p.fn_vol);
		assert_true(pts[i].trim_rad == p.trim_rad && pts[i].lambda == p.lambda);
		assert_true(pts[i].r_total_n == p.r_total_n && pts[i].r_over_w == p.r_over_w);
		assert_true(pts[i].aero_lift_n == p.aero_lift_n && pts[i].hydro_load_n == p.hydro_load_n);
	}
	for (i = 1; i < 3; i++) {
		assert_int_equal(pts[i].status, PREDICT_EINVAL);
		assert_string_equal(pts[i].phase, "invalid");
		assert_true(pts[i].r_total_n == 0 && pts[i].trim_rad == 0);
	}
	assert_true(isnan(pts[1].speed_mps));
	assert_true(pts[2].speed_mps == -1.0);
	memset(&untouched, 0x5a, sizeof(untouched));
	memcpy(&pts[0], &untouched, sizeof(untouched));
	assert_int_equal(predict_sweep(v, PREDICT_FULL, spd, 0, NULL, pts), 0);
	assert_memory_equal(&pts[0], &untouched, sizeof(untouched));
	assert_int_equal(predict_sweep(v, PREDICT_FULL, spd, -1, NULL, pts), -1);
	assert_int_equal(predict_sweep(v, PREDICT_FULL, NULL, 1, NULL, pts), -1);
	vehicle_free(v);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_prototype_14),
		cmocka_unit_test(test_phase_continuity),
		cmocka_unit_test(test_blend_windows),
		cmocka_unit_test(test_blend_by_hand),
		cmocka_unit_test(test_blend_with_wings),
		cmocka_unit_test(test_trends_hull),
		cmocka_unit_test(test_model_scale),
		cmocka_unit_test(test_hull_air_drag_scaled),
		cmocka_unit_test(test_status),
		cmocka_unit_test(test_bad_files),
		cmocka_unit_test(test_default_vehicle_loads),
		cmocka_unit_test(test_override_cross_key_errors),
		cmocka_unit_test(test_roughness_allowance_bound),
		cmocka_unit_test(test_environment_reaches_prediction),
		cmocka_unit_test(test_headline_figures),
		cmocka_unit_test(test_trends_default),
		cmocka_unit_test(test_trim_branch_continuous),
		cmocka_unit_test(test_trim_branch_lcg47),
		cmocka_unit_test(test_takeoff_pitch_stiffness),
		cmocka_unit_test(test_bracket_never_refused),
		cmocka_unit_test(test_random_layouts),
		cmocka_unit_test(test_lowest_root_reference),
		cmocka_unit_test(test_planing_is_lowest_stable_root),
		cmocka_unit_test(test_exact_root_kept),
		cmocka_unit_test(test_scan_estimates),
		cmocka_unit_test(test_warm_starts),
		cmocka_unit_test(test_heave_note),
		cmocka_unit_test(test_creeping_speeds),
		cmocka_unit_test(test_clear_of_water_consistent),
		cmocka_unit_test(test_airborne_note),
		cmocka_unit_test(test_blend_status),
		cmocka_unit_test(test_blend_note_whole),
		cmocka_unit_test(test_anchor_speed_reused),
		cmocka_unit_test(test_scan_grid_same_bits),
		cmocka_unit_test(test_scan_grid_unformed_not_read),
		cmocka_unit_test(test_clear_trims_same_bits),
		cmocka_unit_test(test_anchor_reuse_only_its_own),
		cmocka_unit_test(test_max_iter_reason),
		cmocka_unit_test(test_preplaning_eval_failed_note),
		cmocka_unit_test(test_preplaning_no_root_note),
		cmocka_unit_test(test_takeoff_not_converged),
		cmocka_unit_test(test_roots_note_is_table_note),
		cmocka_unit_test(test_takeoff_refused_point),
		cmocka_unit_test(test_pair_not_skipped),
		cmocka_unit_test(test_heave_note_deeper_roots),
		cmocka_unit_test(test_heave_note_whole),
		cmocka_unit_test(test_heave_note_gate_depth),
		cmocka_unit_test(test_bracket_ends_as_checked),
		cmocka_unit_test(test_least_heave_root_taken),
		cmocka_unit_test(test_root_beside_jump),
		cmocka_unit_test(test_heave_closure),
		cmocka_unit_test(test_planing_terms_by_hand),
		cmocka_unit_test(test_phase_at_boundaries),
		cmocka_unit_test(test_laminar_keeps_allowance),
		cmocka_unit_test(test_preplaning_savbrown_note),
		cmocka_unit_test(test_takeoff_scan_ends_at_fn_max),
		cmocka_unit_test(test_takeoff_gap_before_water),
		cmocka_unit_test(test_takeoff_bisects_last_step),
		cmocka_unit_test(test_blend_airborne_not_taken),
		cmocka_unit_test(test_blend_no_equilibrium_kept),
		cmocka_unit_test(test_sweep_points),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
