/*
 * predict.h - CONTRACT: the prediction of one operating point of a
 * vehicle (issue 4 owns and may extend; the report module relies on it).
 */
#ifndef TOWTANK_PREDICT_H
#define TOWTANK_PREDICT_H

#include "model/hydro.h"
#include "model/water.h"

struct util_err;
struct vehicle;		/* a loaded vehicle file (hull, thrust, wings, water, model scale) */

/* Load and check a vehicle file; errors name the file, line and key.  Caller frees. */
struct vehicle *vehicle_load(const char *path, struct util_err *err);
void vehicle_free(struct vehicle *v);

/* One "section.key=value" change applied while loading (tank predict --vary). */
struct vehicle_override {
	const char *key;	/* "hull.mass_kg", "wing.main.chord_m", ... */
	const char *value;
};

/*
 * Load from text (label names it in errors; basedir resolves relative
 * files the aerodynamics module reads), applying overrides as if they were
 * written in the file; an override of a [wing NAME] the text lacks is
 * refused (one key cannot make a wing).  Caller frees with vehicle_free().
 */
struct vehicle *vehicle_load_text(const char *text, const char *label, const char *basedir,
    const struct vehicle_override *ov, int nov, struct util_err *err);
/* Same from a file. */
struct vehicle *vehicle_load_with(const char *path, const struct vehicle_override *ov, int nov,
    struct util_err *err);
/*
 * Same, handing back in *text (caller frees; NULL on failure) the very
 * text it parsed: what names the vehicle (its CRC-32, the copy stored with
 * a session) must be that text, not a second read of a file that may
 * have changed since.
 */
struct vehicle *vehicle_load_file(const char *path, const struct vehicle_override *ov, int nov,
    char **text, struct util_err *err);

enum predict_scale { PREDICT_FULL = 0, PREDICT_MODEL = 1 };

enum predict_status {
	PREDICT_OK = 0,
	PREDICT_OUT_OF_RANGE = 1,	/* computed; see range_note */
	PREDICT_NO_EQUILIBRIUM = 2,
	PREDICT_AIRBORNE = 3,
	PREDICT_NOT_CONVERGED = 4,	/* max_iter ran out (not "no equilibrium") */
	PREDICT_EINVAL = -1
};

struct predict_opts {
	double tol_trim_rad;		/* equilibrium tolerance on trim */
	int max_iter;
	/* Water override: NaN fields take the vehicle file's water for the scale. */
	double density_kgpm3, viscosity_m2ps;
};
void predict_opts_default(struct predict_opts *o);

struct predict_point {
	double speed_mps, fn_vol, fn_l;
	const char *phase;		/* displacement, pre-planing, planing, airborne */
	double trim_rad, lambda;
	double hydro_load_n, aero_lift_n, aero_drag_n;
	double friction_n, spray_n, r_hydro_n, r_total_n, r_over_w;
	double weight_n;
	int iterations;
	double residual;
	int status;
	/*
	 * Which fitted range was left: status 1, or an airborne point's wings
	 * (status 3 kept).  A pre-planing point's holds three notes (its own,
	 * the planing blend's, the Fn_vol 2 anchor's) of up to 159 characters
	 * each (equilibrium.c's and the wings'), hence 512: at 160 the anchor's
	 * was cut off.
	 */
	char range_note[512];
};

/*
 * One point at a speed (m/s, >= 0), full or model scale.  Pure (the
 * vehicle is not changed, no I/O); o NULL takes predict_opts_default().
 * Phases by Fn_vol (paper eq. 14): displacement < 1 (eq. 15), pre-planing
 * 1..2 (eq. 16, blended, see model/predict.c), planing > 2 (eqs. 1, 18-21),
 * airborne once the wings carry the weight.  Signs: trim bow up +, forces
 * in N, resistance horizontal and resisting +; residual is the pitch
 * residual at the returned trim (N m, bow up +).  Returns out->status:
 * PREDICT_OK, PREDICT_OUT_OF_RANGE (computed; range_note says which fitted
 * range was left), PREDICT_NO_EQUILIBRIUM (no trim in 0.2..20 deg balances
 * pitch: trim, lambda and forces are NaN, the note says so) or
 * PREDICT_AIRBORNE (hydrodynamic forces zero, R = air drag; the status
 * stays airborne when a wing is past its fitted range, and range_note then
 * names it as for out_of_range: a non-empty note on an airborne point
 * means its trim and R come from an extrapolated wing),
 * PREDICT_NOT_CONVERGED (o->max_iter Brent steps did not close a bracket
 * that holds a trim: fields NaN as for no equilibrium, iterations the trims
 * evaluated, range_note "trim not converged: max_iter N used, bracket
 * a..b deg"; raise max_iter); PREDICT_EINVAL
 * for bad arguments with *out untouched.
 */
int predict_point_at(const struct vehicle *v, enum predict_scale scale, double speed_mps,
    const struct predict_opts *o, struct predict_point *out);

/*
 * Extensions (issue 4).  The vehicle's basic numbers at a scale, for
 * converting between speed and Fn_vol (eq. 14, vol the displaced volume
 * at rest) and for scaling results: 0, or -1 on bad arguments.
 */
struct vehicle_info {
	double mass_kg, weight_n, volume_m3, length_m, lwl_m, beam_m;
	double deadrise_rad;		/* the planing bottom's (running wetted area lambda b^2 / cos) */
	double wetted_area_m2;		/* static (given, or estimated by the loader) */
	double density_kgpm3, viscosity_m2ps, g_mps2;
	double dcf;			/* [friction] roughness allowance at this scale */
	enum friction_line line;	/* [friction] line, for the 2-D extrapolation too */
	double scale;			/* [model] scale */
	int nwings;
	const char *aero_method;	/* "amiri2014", "consistent"; NULL without wings */
};
int vehicle_info_at(const struct vehicle *v, enum predict_scale scale, struct vehicle_info *out);
/* Speed (m/s) at a displacement Froude number, and back. */
double vehicle_speed_at_fn(const struct vehicle *v, enum predict_scale scale, double fn_vol);
double vehicle_fn_at_speed(const struct vehicle *v, enum predict_scale scale, double speed_mps);

/* Name of a status for tables and CSV ("ok", "out_of_range", ...). */
const char *predict_status_name(int status);

/*
 * n points at speeds[] (one predict_point_at each; points are
 * independent).  Returns the number of points with status < 0 (bad input),
 * or -1 on bad arguments.  This is what `make bench` times.
 */
int predict_sweep(const struct vehicle *v, enum predict_scale scale, const double *speeds_mps,
    int n, const struct predict_opts *o, struct predict_point *out);

/*
 * Take-off: the lowest speed at which the hydrodynamic load reaches zero
 * (scan in Fn_vol steps of 0.05 from 2 to fn_max, then bisection to
 * tol_speed_mps).  *out is the airborne point at that speed: its R/W is the
 * air drag at take-off (the paper's 0.121).  With before non-NULL, *before
 * is where the water-borne branch the craft accelerates on ends: the last
 * point with a load on the water (status ok or out_of_range, hydro_load_n
 * > 0; on the scan grid, refined by the bisection) before take-off or
 * before the first point where no trim balances pitch.  Within
 * tol_speed_mps of take-off, the load it still carries says whether the
 * craft lifts off smoothly (a load near zero) or jumps; further below,
 * the branch ended in a gap without equilibrium.  PREDICT_OK, or PREDICT_NO_EQUILIBRIUM
 * when the craft stays on the water up to fn_max (outputs untouched), or
 * PREDICT_NOT_CONVERGED when a point of the search ran out of o->max_iter
 * before take-off was found (take-off unknown: *out is that point,
 * *before untouched), or PREDICT_EINVAL for bad arguments (outputs
 * untouched) or a point of the search that cannot be computed (o's
 * tolerance, max_iter or water: *out has that point's speed and Fn_vol,
 * status PREDICT_EINVAL, phase "invalid"; *before untouched).
 */
int predict_takeoff(const struct vehicle *v, enum predict_scale scale, double fn_max,
    double tol_speed_mps, const struct predict_opts *o, struct predict_point *out,
    struct predict_point *before);

/*
 * Every root of the planing pitch balance at one speed (eq. 20, with heave
 * and surge balanced at each trim; equilibrium_roots in vehicle.h), for
 * `tank predict --roots`: where an unstable root appears beside the stable
 * one, and where they meet at a fold.  Root 1 is the lowest trim.
 */
struct predict_root {
	int root;			/* 1, 2, ... in increasing trim */
	double speed_mps, fn_vol;
	double trim_rad, lambda;
	double hydro_load_n, aero_lift_n, aero_drag_n;	/* hydro_load_n 0 when airborne */
	double friction_n, spray_n, r_hydro_n;	/* as predict_point's (0 when airborne) */
	double r_total_n, r_over_w, weight_n;	/* eq. 21 plus the air drag, as predict_point_at */
	double stiffness_nm_per_rad;	/* dM/dtau, bow-up moment per bow-up trim: < 0 restores */
	double residual_nm;		/* the pitch residual left at trim_rad */
	int stable;			/* bow-up below, bow-down above: < 0 stiffness */
	int airborne;			/* hull clear: the wings alone trim the craft */
	int status;			/* PREDICT_OK, _OUT_OF_RANGE (range_note says which), _AIRBORNE */
	char range_note[512];		/* as predict_point's, whose note it copies */
};

/*
 * The roots at speed_mps (> 0; o NULL: predict_opts_default(), whose
 * tolerance and max_iter refine each root), at most max_roots written to
 * out[].  At or below Fn_vol 2 the roots are still those of eq. 20, but
 * predict_point_at uses eqs. 15-16 there: such a root is out_of_range with
 * the note "below planing (Fn_vol <= 2)".  Returns the number of roots (0:
 * no trim in 0.2 .. 20 deg balances pitch; more than max_roots: only the
 * first max_roots written), PREDICT_EINVAL for bad arguments or a trim the
 * model cannot evaluate, PREDICT_ROOTS_NOT_CONVERGED when max_iter ran out
 * (negative: PREDICT_NOT_CONVERGED, a point's status, is 4, which a caller
 * would read as four roots), PREDICT_ROOTS_HEAVE_NOT_CONVERGED when a heave
 * solve used up its budget; out[] untouched on error.
 */
enum { PREDICT_ROOTS_NOT_CONVERGED = -PREDICT_NOT_CONVERGED,
	PREDICT_ROOTS_HEAVE_NOT_CONVERGED = -PREDICT_NOT_CONVERGED - 1 };
int predict_roots_at(const struct vehicle *v, enum predict_scale scale, double speed_mps,
    const struct predict_opts *o, struct predict_root *out, int max_roots);

/*
 * Why predict_roots_at(v, scale, ..., o, ...) answered rc < 0, for a
 * caller's note (len bytes into buf): "trim not converged: max_iter N used
 * ...", "heave not converged: Brent budget N used ..." or
 * predict_eval_failed_note, the text a point of the table has.
 */
void predict_roots_why(int rc, const struct vehicle *v, enum predict_scale scale,
    const struct predict_opts *o, char *buf, size_t len);

/* EQUILIBRIUM_EVAL_FAILED's note, a point's and a roots row's. */
extern const char predict_eval_failed_note[];

#endif
