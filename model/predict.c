/*
 * predict.c - one operating point of a vehicle from rest to take-off: the
 * phase by Fn_vol (paper eq. 14), the method of each phase and the blends
 * that keep the curves continuous across the phase boundaries.
 *
 *  Fn_vol < 1   displacement: friction only, R_F = 0.5 rho S V^2 C_F on
 *               the static wetted area (eq. 15, ITTC-57); static trim.
 *  1 .. 2       pre-planing: Savitsky & Brown R/Delta (eq. 16) on the
 *               water-borne load Delta_h = W - L_aero.
 *  > 2          planing and take-off: the coupled equilibrium
 *               (equilibrium.c, eqs. 1, 18-21), airborne once the wings
 *               carry the weight.
 *
 * Blending (all inside the pre-planing band, so every phase keeps its own
 * method at its own boundary and the curves are continuous; s(x) =
 * 3x^2 - 2x^3 is the smoothstep, flat at both ends):
 *  - resistance: Fn 1.0 .. 1.2 from displacement friction to Savitsky-Brown
 *    with weight s((Fn - 1) / 0.2); Fn 1.8 .. 2.0 from Savitsky-Brown to the
 *    planing equilibrium at the same speed with s((Fn - 1.8) / 0.2);
 *  - trim, wetted length and keel depth: from the static values at Fn 1 to
 *    those of the planing equilibrium at Fn 2 with s(Fn - 1), since
 *    Savitsky-Brown predicts resistance only.
 * The blends are ours: the paper says only that its figures are smooth.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/util.h"
#include "model/vehicle.h"

#define DEG (M_PI / 180.0)
/* Lowest Reynolds number of the turbulent friction lines (friction_cf). */
#define PREDICT_RE_TURBULENT_MIN 1e3

void
predict_opts_default(struct predict_opts *o)
{
	o->tol_trim_rad = 1e-5;		/* 0.0006 deg */
	o->max_iter = 100;
	o->density_kgpm3 = NAN;
	o->viscosity_m2ps = NAN;
}

const char *
predict_status_name(int status)
{
	switch (status) {
	case PREDICT_OK:
		return "ok";
	case PREDICT_OUT_OF_RANGE:
		return "out_of_range";
	case PREDICT_NO_EQUILIBRIUM:
		return "no_equilibrium";
	case PREDICT_AIRBORNE:
		return "airborne";
	case PREDICT_NOT_CONVERGED:
		return "not_converged";
	default:
		return "invalid";
	}
}

static const struct vehicle_scale *
scale_of(const struct vehicle *v, enum predict_scale scale)
{
	if (v == NULL)
		return NULL;
	if (scale == PREDICT_FULL)
		return &v->full;
	if (scale == PREDICT_MODEL)
		return &v->model;
	return NULL;
}

int
vehicle_info_at(const struct vehicle *v, enum predict_scale scale, struct vehicle_info *out)
{
	const struct vehicle_scale *sc = scale_of(v, scale);

	if (sc == NULL || out == NULL)
		return -1;
	out->mass_kg = sc->hull.mass_kg;
	out->weight_n = sc->hull.mass_kg * v->g_mps2;
	out->volume_m3 = sc->hull.mass_kg / sc->density_kgpm3;
	out->length_m = sc->hull.length_m;
	out->lwl_m = sc->hull.lwl_m;
	out->beam_m = sc->hull.beam_m;
	out->deadrise_rad = sc->hull.deadrise_rad;
	out->wetted_area_m2 = sc->hull.wetted_area_m2;
	out->dcf = sc->dcf;
	out->line = v->line;
	out->aero_method = sc->aero ? aero_method_name(aero_vehicle_method(sc->aero)) : NULL;
	out->density_kgpm3 = sc->density_kgpm3;
	out->viscosity_m2ps = sc->viscosity_m2ps;
	out->g_mps2 = v->g_mps2;
	out->scale = v->scale;
	out->nwings = v->nwings;
	return 0;
}

double
vehicle_speed_at_fn(const struct vehicle *v, enum predict_scale scale, double fn_vol)
{
	const struct vehicle_scale *sc = scale_of(v, scale);

	if (sc == NULL)
		return NAN;
	return fn_vol * sqrt(v->g_mps2 * cbrt(sc->hull.mass_kg / sc->density_kgpm3));
}

double
vehicle_fn_at_speed(const struct vehicle *v, enum predict_scale scale, double speed_mps)
{
	const struct vehicle_scale *sc = scale_of(v, scale);

	if (sc == NULL)
		return NAN;
	return speed_mps / sqrt(v->g_mps2 * cbrt(sc->hull.mass_kg / sc->density_kgpm3));
}

static double
smoothstep(double x)
{
	if (x <= 0)
		return 0;
	if (x >= 1)
		return 1;
	return x * x * (3.0 - 2.0 * x);
}

/*
 * EQUILIBRIUM_EVAL_FAILED's note, told apart from no root ("no trim ...
 * balances pitch", "no planing trim ... to blend towards"): the planing
 * point's, and after "Fn_vol 2 anchor: " or "planing blend: " a
 * pre-planing point's.
 */
const char predict_eval_failed_note[] = "the model cannot be evaluated at a trim in 0.2 .. 20 deg";

static void
note_add(struct predict_point *p, const char *what)
{
	if (what == NULL || strstr(p->range_note, what) != NULL)
		return;
	util_str_append(p->range_note, sizeof(p->range_note), "; ", what);
}

/*
 * Part of the point left a fitted range: out_of_range with its note, every
 * reason kept (a blend inherits the worst status of what it blends), but
 * no_equilibrium stays the worse.
 */
static void
range_left(struct predict_point *p, const char *what)
{
	if (p->status != PREDICT_OK && p->status != PREDICT_OUT_OF_RANGE)
		return;
	p->status = PREDICT_OUT_OF_RANGE;
	note_add(p, what);
}

/* Keel depth at the transom when at rest (mean draft and static trim). */
static double
static_keel_depth(const struct vehicle_hull *h)
{
	return h->draft_m + 0.5 * h->lwl_m * tan(h->static_trim_rad);
}

/* vehicle.h: one planing point from its equilibrium. */
void
predict_point_planing(const struct vehicle_scale *sc, const struct equilibrium_result *r, int st,
    struct predict_point *p)
{
	p->trim_rad = r->att.trim_rad;
	p->lambda = r->att.lambda;
	p->aero_lift_n = r->aero.lift_n;
	p->aero_drag_n = r->aero.drag_n;
	p->iterations = r->iterations;
	p->residual = r->bal.moment_nm;
	if (r->airborne) {
		p->phase = "airborne";
		p->status = PREDICT_AIRBORNE;
		p->hydro_load_n = 0;
		/*
		 * Airborne outranks out_of_range (the phase is what a caller
		 * branches on), but the wings that trim it may still be past
		 * their fitted ranges (the default main wing at 18 deg): their
		 * note is kept.  The hull's note (lambda 0, chines dry) says
		 * nothing about a hull out of the water and is left out.
		 *
		 * The row's trim balances pitch with the hull clear; heave is
		 * not balanced: the wings lift more than the weight (1.32 W at
		 * the default vehicle's Fn_vol 10) and the craft would climb out
		 * of ground effect, which the model does not follow.  Say so
		 * first, in units of the weight, with what is left over upward
		 * (lift and the thrust's lift against the weight): at take-off
		 * that is small but not nothing, so the words follow the number
		 * (the default model-scale take-off: lift 0.99 W, the rest under
		 * 0.0005 W, so no number; full scale 1.03 W, +0.044 W).
		 */
		if (p->weight_n > 0 && isfinite(r->aero.lift_n)) {
			/* "lift %.2f W (heave not balanced: %+.3f W)" without snprintf's cost */
			char ln[96], num[53];
			size_t n = 0;
			double te = r->att.trim_rad + sc->hull.thrust_angle_rad;
			double up = (r->aero.lift_n + r->bal.thrust_n * sin(te) - p->weight_n) / p->weight_n;

			ln[0] = '\0';
			util_fmt_fixed(num, sizeof(num), r->aero.lift_n / p->weight_n, 2);
			util_str_put(ln, sizeof(ln), &n, "lift ");
			util_str_put(ln, sizeof(ln), &n, num);
			util_str_put(ln, sizeof(ln), &n, " W");
			if (isfinite(up) && fabs(up) >= 0.0005) {
				util_fmt_fixed(num, sizeof(num), fabs(up), 3);
				util_str_put(ln, sizeof(ln), &n, " (heave not balanced: ");
				util_str_put(ln, sizeof(ln), &n, up > 0 ? "+" : "-");
				util_str_put(ln, sizeof(ln), &n, num);
				util_str_put(ln, sizeof(ln), &n, " W)");
			}
			note_add(p, ln);
		}
		if (r->aero.status == AERO_OUT_OF_RANGE) {
			char an[sizeof(p->range_note)];

			aero_forces_note(sc->aero, &r->aero, an, sizeof(an));
			note_add(p, an);
		}
	} else {
		p->hydro_load_n = r->load_n;
		p->friction_n = r->att.friction_n / cos(r->att.trim_rad);
		p->spray_n = r->spray_n;
		/* eq. 21: Delta_h tan tau + D_f / cos tau + D_ws */
		p->r_hydro_n = r->bal.drag_n + r->spray_n;
		if (st == HYDRO_OUT_OF_RANGE) {
			p->status = PREDICT_OUT_OF_RANGE;
			note_add(p, r->note);
		}
	}
	p->r_total_n = p->r_hydro_n + p->aero_drag_n;
	p->r_over_w = p->r_total_n / p->weight_n;
}

int
predict_point_at(const struct vehicle *v, enum predict_scale scale, double speed_mps,
    const struct predict_opts *o, struct predict_point *out)
{
	const struct vehicle_scale *sc = scale_of(v, scale);
	const struct vehicle_hull *h;
	struct predict_opts dflt;
	struct predict_point p;
	struct holtrop_friction_out hf;
	struct aero_forces af;
	double rho, nu, w, vol, fn, v2;
	/* pre-planing: the notes of what it blends, after its own */
	char anchor_note[sizeof(p.range_note)] = "", blend_note[sizeof(p.range_note)] = "";
	int st;

	if (sc == NULL || out == NULL || !isfinite(speed_mps) || speed_mps < 0)
		return PREDICT_EINVAL;
	/* -0 passes the test above (tank predict --speed -0): at rest is +0, not "-0.0000" */
	if (speed_mps == 0)
		speed_mps = 0;
	if (o == NULL) {
		predict_opts_default(&dflt);
		o = &dflt;
	}
	if (!(o->tol_trim_rad > 0) || o->max_iter < 1)
		return PREDICT_EINVAL;
	h = &sc->hull;
	rho = isnan(o->density_kgpm3) ? sc->density_kgpm3 : o->density_kgpm3;
	nu = isnan(o->viscosity_m2ps) ? sc->viscosity_m2ps : o->viscosity_m2ps;
	if (!(rho > 0) || !(nu > 0))
		return PREDICT_EINVAL;
	memset(&p, 0, sizeof(p));
	w = h->mass_kg * v->g_mps2;
	vol = h->mass_kg / rho;
	fn = speed_mps / sqrt(v->g_mps2 * cbrt(vol));
	p.speed_mps = speed_mps;
	p.fn_vol = fn;
	p.fn_l = speed_mps / sqrt(v->g_mps2 * h->lwl_m);
	p.weight_n = w;
	p.status = PREDICT_OK;

	if (fn > 2.0) {
		struct equilibrium_result r;

		p.phase = "planing";
		st = equilibrium_planing(v, sc, speed_mps, rho, nu, o->tol_trim_rad, o->max_iter,
		    &r);
		if (st < 0) {
			p.trim_rad = p.lambda = NAN;
			p.hydro_load_n = p.aero_lift_n = p.aero_drag_n = NAN;
			p.friction_n = p.spray_n = p.r_hydro_n = p.r_total_n = p.r_over_w = NAN;
			p.residual = NAN;
			if (st == EQUILIBRIUM_NOT_CONVERGED) {
				p.status = PREDICT_NOT_CONVERGED;
				p.iterations = r.iterations;
				note_add(&p, r.note);
			} else if (st == EQUILIBRIUM_EVAL_FAILED) {
				p.status = PREDICT_NO_EQUILIBRIUM;
				note_add(&p, predict_eval_failed_note);
			} else {
				p.status = PREDICT_NO_EQUILIBRIUM;
				note_add(&p, "no trim in 0.2 .. 20 deg balances pitch");
			}
			*out = p;
			return p.status;
		}
		predict_point_planing(sc, &r, st, &p);
		*out = p;
		return p.status;
	}

	/* Displacement and pre-planing: friction at the static wetted area. */
	memset(&hf, 0, sizeof(hf));
	if (speed_mps > 0 && speed_mps * h->lwl_m / nu < PREDICT_RE_TURBULENT_MIN) {
		/*
		 * Creeping speeds (a sweep from rest, a drifting zero run): both
		 * turbulent lines are meaningless below Re 1e3 (friction_cf
		 * refuses them), but the point is a valid one.  The laminar flat
		 * plate, Blasius C_F = 1.328 / sqrt(Re) (Schlichting,
		 * Boundary-Layer Theory, ch. 7), is the physics there; it is 0.56
		 * of ITTC-57 at Re 1e3, a step of a few 1e-5 N at model scale.
		 */
		char why[80];

		hf.re = speed_mps * h->lwl_m / nu;
		hf.cf = 1.328 / sqrt(hf.re);
		hf.rf_n = 0.5 * rho * h->wetted_area_m2 * speed_mps * speed_mps * (hf.cf + sc->dcf);
		p.status = PREDICT_OUT_OF_RANGE;
		snprintf(why, sizeof(why), "friction Re %.3g < 1e3: laminar plate", hf.re);
		note_add(&p, why);
	} else if (speed_mps > 0) {
		st = holtrop_friction(speed_mps, h->lwl_m, h->wetted_area_m2, rho, nu, v->line,
		    sc->dcf, 1.0, &hf);
		if (st < 0)
			return PREDICT_EINVAL;
		if (st == HYDRO_OUT_OF_RANGE) {
			p.status = PREDICT_OUT_OF_RANGE;
			note_add(&p, "friction Re");
		}
	}
	/* At rest (V = 0) there is no flow and no resistance: a valid point, status ok. */
	p.trim_rad = h->static_trim_rad;
	p.lambda = h->lwl_m / h->beam_m;
	if (fn < 1.0) {
		p.phase = "displacement";
		if (equilibrium_aero_at(sc, speed_mps, p.trim_rad, static_keel_depth(h), &af) < 0)
			return PREDICT_EINVAL;
		p.friction_n = hf.rf_n;
		p.r_hydro_n = hf.rf_n;
	} else {
		struct savbrown_in sbi;
		struct savbrown_out sbo;
		struct equilibrium_result r2, r;
		double s = smoothstep(fn - 1.0), w1 = smoothstep((fn - 1.0) / 0.2);
		double w2 = smoothstep((fn - 1.8) / 0.2), depth, r_pre;
		const char *an2 = NULL;
		/* the anchor's solve is this one: the same water and heave budget */
		int own_water = rho == sc->density_kgpm3 && nu == sc->viscosity_m2ps &&
		    sc->heave_max_iter == sc->anchor.heave_max_iter;

		p.phase = "pre-planing";
		/*
		 * Attitude: static at Fn 1 to the planing equilibrium at Fn 2,
		 * solved at load time for the scale's own water (else here, as
		 * where a test lowered sc->heave_max_iter after the load).
		 */
		if (own_water) {
			st = sc->anchor.status;
			r2.att.trim_rad = sc->anchor.trim_rad;
			r2.att.lambda = sc->anchor.lambda;
			r2.att.keel_depth_m = sc->anchor.keel_depth_m;
			r2.iterations = sc->anchor.iterations;
			an2 = sc->anchor.note;
		} else {
			v2 = 2.0 * sqrt(v->g_mps2 * cbrt(vol));
			st = equilibrium_planing(v, sc, v2, rho, nu, o->tol_trim_rad, o->max_iter,
			    &r2);
			an2 = r2.note;
		}
		/*
		 * The attitude is the anchor's with weight s: an out-of-range
		 * anchor makes every point with s > 0 out of range too (its note
		 * is added last, after the point's own, and says where it is from).
		 */
		if (st == HYDRO_OUT_OF_RANGE && s > 0) {
			util_str_append(anchor_note, sizeof(anchor_note), ": ", "Fn_vol 2 anchor");
			util_str_append(anchor_note, sizeof(anchor_note), ": ", an2);
		}
		if (st == EQUILIBRIUM_NOT_CONVERGED) {
			p.status = PREDICT_NOT_CONVERGED;
			note_add(&p, "Fn_vol 2 anchor");
			util_str_append(p.range_note, sizeof(p.range_note), ": ", an2);
			p.trim_rad = p.lambda = NAN;
			depth = static_keel_depth(h);
		} else if (st == EQUILIBRIUM_EVAL_FAILED) {
			p.status = PREDICT_NO_EQUILIBRIUM;
			note_add(&p, "Fn_vol 2 anchor");
			util_str_append(p.range_note, sizeof(p.range_note), ": ",
			    predict_eval_failed_note);
			p.trim_rad = p.lambda = NAN;
			depth = static_keel_depth(h);
		} else if (st < 0) {
			p.status = PREDICT_NO_EQUILIBRIUM;
			note_add(&p, "no planing trim at Fn_vol 2 to blend towards");
			p.trim_rad = p.lambda = NAN;
			depth = static_keel_depth(h);
		} else {
			p.trim_rad = (1 - s) * h->static_trim_rad + s * r2.att.trim_rad;
			p.lambda = (1 - s) * p.lambda + s * r2.att.lambda;
			depth = (1 - s) * static_keel_depth(h) + s * r2.att.keel_depth_m;
			p.iterations = r2.iterations;
		}
		if (equilibrium_aero_at(sc, speed_mps, isnan(p.trim_rad) ? h->static_trim_rad :
		    p.trim_rad, depth, &af) < 0)
			return PREDICT_EINVAL;
		sbi.fn_vol = fn;
		sbi.volume_m3 = vol;
		sbi.lwl_m = h->lwl_m;
		sbi.beam_m = h->beam_m;
		sbi.entrance_half_angle_deg = h->entrance_half_angle_deg;
		sbi.transom_area_ratio = h->transom_area_ratio;
		sbi.wetted_area_m2 = h->wetted_area_m2;
		sbi.g_mps2 = v->g_mps2;
		sbi.viscosity_m2ps = nu;
		sbi.line = v->line;
		sbi.dcf = sc->dcf;
		st = savbrown_resistance(&sbi, &sbo);
		if (st < 0)
			return PREDICT_EINVAL;
		if (st == HYDRO_OUT_OF_RANGE)
			range_left(&p, sbo.note);
		/* Savitsky-Brown is R/Delta: apply it to the water-borne load. */
		r_pre = (1 - w1) * hf.rf_n + w1 * sbo.r_over_w * (w - af.lift_n);
		p.friction_n = hf.rf_n;
		p.r_hydro_n = r_pre;
		if (w2 > 0) {
			/*
			 * At the anchor's own speed, water and options (a sweep's
			 * Fn_vol 2 point) the solve is the anchor's: equilibrium_planing
			 * is a function of those alone, so its values are taken.
			 */
			if (own_water && speed_mps == sc->anchor.speed_mps &&
			    o->tol_trim_rad == sc->anchor.tol_trim_rad &&
			    o->max_iter == sc->anchor.max_iter) {
				st = sc->anchor.status;
				r.airborne = sc->anchor.airborne;
				r.att.trim_rad = sc->anchor.trim_rad;
				r.att.friction_n = sc->anchor.friction_n;
				r.bal.drag_n = sc->anchor.drag_n;
				r.spray_n = sc->anchor.spray_n;
				snprintf(r.note, sizeof(r.note), "%s", sc->anchor.note);
			} else {
				st = equilibrium_planing(v, sc, speed_mps, rho, nu, o->tol_trim_rad,
				    o->max_iter, &r);
			}
			if (st >= 0 && !r.airborne) {
				p.r_hydro_n = (1 - w2) * r_pre + w2 * (r.bal.drag_n + r.spray_n);
				p.friction_n = (1 - w2) * hf.rf_n +
				    w2 * r.att.friction_n / cos(r.att.trim_rad);
				p.spray_n = w2 * r.spray_n;
				/* w2 of the resistance is this equilibrium's: its status too */
				if (st == HYDRO_OUT_OF_RANGE) {
					util_str_append(blend_note, sizeof(blend_note), ": ",
					    "planing blend");
					util_str_append(blend_note, sizeof(blend_note), ": ", r.note);
				}
			} else if (st == EQUILIBRIUM_NOT_CONVERGED && p.status != PREDICT_NO_EQUILIBRIUM) {
				p.status = PREDICT_NOT_CONVERGED;
				note_add(&p, "planing blend");
				util_str_append(p.range_note, sizeof(p.range_note), ": ", r.note);
			} else if (st == EQUILIBRIUM_EVAL_FAILED &&
			    p.status != PREDICT_NO_EQUILIBRIUM) {
				p.status = PREDICT_NO_EQUILIBRIUM;
				note_add(&p, "planing blend");
				util_str_append(p.range_note, sizeof(p.range_note), ": ",
				    predict_eval_failed_note);
			} else if (p.status != PREDICT_NO_EQUILIBRIUM) {
				p.status = PREDICT_NO_EQUILIBRIUM;
				note_add(&p, "no planing trim to blend towards");
			}
		}
	}
	p.aero_lift_n = af.lift_n;
	p.aero_drag_n = af.drag_n;
	p.hydro_load_n = w - af.lift_n;
	p.r_total_n = p.r_hydro_n + p.aero_drag_n;
	p.r_over_w = p.r_total_n / w;
	p.residual = 0;
	if (af.status == AERO_OUT_OF_RANGE) {
		char an[sizeof(p.range_note)];

		aero_forces_note(sc->aero, &af, an, sizeof(an));
		range_left(&p, an);
	}
	if (blend_note[0] != '\0')
		range_left(&p, blend_note);
	if (anchor_note[0] != '\0')
		range_left(&p, anchor_note);
	*out = p;
	return p.status;
}

int
predict_sweep(const struct vehicle *v, enum predict_scale scale, const double *speeds_mps,
    int n, const struct predict_opts *o, struct predict_point *out)
{
	int i, bad = 0;

	if (v == NULL || speeds_mps == NULL || out == NULL || n < 0)
		return -1;
	for (i = 0; i < n; i++)
		if (predict_point_at(v, scale, speeds_mps[i], o, &out[i]) < 0) {
			memset(&out[i], 0, sizeof(out[i]));
			out[i].speed_mps = speeds_mps[i];
			out[i].status = PREDICT_EINVAL;
			out[i].phase = "invalid";
			bad++;
		}
	return bad;
}

/* A computed point with some of the weight on the water. */
static int
waterborne(const struct predict_point *p)
{
	return (p->status == PREDICT_OK || p->status == PREDICT_OUT_OF_RANGE) &&
	    p->hydro_load_n > 0;
}

/*
 * A point of the take-off search that could not be computed (status < 0:
 * predict_point_at leaves its out untouched then): the speed and Fn_vol
 * where the search stopped, for the caller to say so.
 */
static void
takeoff_refused(const struct vehicle *v, enum predict_scale scale, double speed_mps,
    int status, struct predict_point *out)
{
	memset(out, 0, sizeof(*out));
	out->speed_mps = speed_mps;
	out->fn_vol = vehicle_fn_at_speed(v, scale, speed_mps);
	out->phase = "invalid";
	out->status = status;
}

int
predict_takeoff(const struct vehicle *v, enum predict_scale scale, double fn_max,
    double tol_speed_mps, const struct predict_opts *o, struct predict_point *out,
    struct predict_point *before)
{
	struct predict_point p, air, water;
	double lo, hi, step, vmax;
	int found = 0, have_water = 0, broken = 0, ps;

	if (v == NULL || out == NULL || scale_of(v, scale) == NULL || !(fn_max > 2.0) ||
	    !(tol_speed_mps > 0))
		return PREDICT_EINVAL;
	/*
	 * Scan upwards in Fn_vol steps of 0.05 for the first airborne point,
	 * then bisect between it and the waterborne point below.  The scan
	 * (rather than bisection over the whole range) keeps the answer the
	 * first take-off when the craft has more than one equilibrium.  The
	 * last point with a load on the water before the first point without
	 * pitch equilibrium (bisection included) is where the water-borne
	 * branch the craft accelerates on ends: next to take-off when it lifts
	 * off smoothly or jumps off, below it when there is a gap (points on
	 * the water after the gap are on another branch).
	 */
	lo = vehicle_speed_at_fn(v, scale, 2.0);
	step = 0.05 * lo / 2.0;
	vmax = vehicle_speed_at_fn(v, scale, fn_max);
	/*
	 * A point whose solve ran out of max_iter may be airborne or not: the
	 * first take-off cannot be told below it (read as on the water, one
	 * moved take-off up by nearly a scan step, Fn_vol 12.155 to 12.204
	 * with a 1.5 m main chord and max_iter 3, and with max_iter 2 the scan
	 * found no take-off at all), so the search stops there and says so.
	 * It stops too at a point that cannot be computed (status < 0, bad
	 * options or water: read as on the water, the scan went on over
	 * points never written and said "no take-off").
	 */
	for (hi = lo + step; hi <= vmax + 1e-9; hi += step) {
		ps = predict_point_at(v, scale, hi, o, &p);
		if (ps < 0) {
			takeoff_refused(v, scale, hi, ps, out);
			return ps;
		}
		if (ps == PREDICT_AIRBORNE) {
			air = p;
			found = 1;
			break;
		}
		if (ps == PREDICT_NOT_CONVERGED) {
			*out = p;
			return PREDICT_NOT_CONVERGED;
		}
		if (p.status == PREDICT_NO_EQUILIBRIUM && have_water)
			broken = 1;
		if (waterborne(&p) && !broken) {
			water = p;
			have_water = 1;
		}
		lo = hi;
	}
	if (!found)
		return PREDICT_NO_EQUILIBRIUM;
	while (hi - lo > tol_speed_mps) {
		double mid = 0.5 * (lo + hi);

		ps = predict_point_at(v, scale, mid, o, &p);
		if (ps < 0) {
			takeoff_refused(v, scale, mid, ps, out);
			return ps;
		}
		if (ps == PREDICT_NOT_CONVERGED) {
			*out = p;
			return PREDICT_NOT_CONVERGED;
		}
		if (ps == PREDICT_AIRBORNE) {
			hi = mid;
			air = p;
		} else {
			lo = mid;
			if (waterborne(&p) && !broken &&
			    (!have_water || p.speed_mps > water.speed_mps)) {
				water = p;
				have_water = 1;
			}
		}
	}
	if (before != NULL && !have_water) {
		double v2 = vehicle_speed_at_fn(v, scale, 2.0);

		ps = predict_point_at(v, scale, v2, o, &water);
		if (ps < 0) {
			takeoff_refused(v, scale, v2, ps, out);
			return ps;
		}
	}
	*out = air;
	if (before != NULL)
		*before = water;
	return PREDICT_OK;
}
