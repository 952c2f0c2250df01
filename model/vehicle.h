/*
 * vehicle.h - the loaded vehicle inside model/ (the prediction code and
 * tests see the fields; other modules use the opaque handle of predict.h).
 *
 * A vehicle holds the file's full-scale description and its Froude-scaled
 * model, each complete with its water, so a prediction at either scale
 * reads one struct vehicle_scale.  All SI, angles in radians.
 */
#ifndef TOWTANK_VEHICLE_H
#define TOWTANK_VEHICLE_H

#include <limits.h>

#include "model/hydro.h"
#include "model/predict.h"

struct aero_vehicle;

struct vehicle_hull {
	double length_m, beam_m, mass_kg, lcg_m, vcg_m, deadrise_rad;
	double draft_m;			/* mean static draft */
	double lwl_m;			/* static waterline length */
	double entrance_half_angle_deg;	/* i_e */
	double transom_area_ratio;	/* A_T / A_X */
	double wetted_area_m2;		/* static */
	double frontal_area_m2;		/* above water, for the hull's air drag */
	double static_trim_rad;		/* at rest, bow up + */
	double thrust_angle_rad, thrust_offset_m;
};

/*
 * The trim scan's grid points (equilibrium_planing's, equilibrium_scan_trim)
 * with the library calls of each trim's terms and of its spray's angles,
 * formed once a vehicle by the loader (equilibrium_grid_prepare) instead
 * of at every speed: a planing point visits about 8 of them, and each was
 * a pow(), a sincos, an atan, a sin and a cos.  The trims' calls depend on
 * the trim alone, the spray's on the deadrise too (deadrise_rad: a context
 * whose hull has another forms its own, as without the grid), and both
 * scales share them (the model's deadrise is the ship's); the same bits as
 * forming them again.  Kept small (1.6 kB): see equilibrium_grid_prepare.
 */
#define EQUILIBRIUM_SCAN_STEPS 24
struct equilibrium_grid {
	int ok;				/* 0: not formed (every context forms its own) */
	double deadrise_rad;		/* of the spray's angles */
	unsigned spray_ok;		/* bit i: spray_whisker_angles took point i */
	struct equilibrium_grid_point {
		double u;			/* ln of the trim (calls.trim_rad = exp(u)) */
		struct savitsky_trim_calls calls;
		struct spray_angles spray;
	} pt[EQUILIBRIUM_SCAN_STEPS + 1];
};
/* spray_ok holds a bit a grid point: a finer grid needs a wider mask */
_Static_assert(EQUILIBRIUM_SCAN_STEPS + 1 <= 32, "equilibrium_grid.spray_ok: one bit a point");

struct vehicle_scale {
	struct vehicle_hull hull;
	double density_kgpm3, viscosity_m2ps;	/* the water at this scale */
	double dcf;				/* roughness allowance at this scale */
	struct aero_vehicle *aero;		/* wings and hull air drag; NULL if none */
	/*
	 * The heave solve's Brent budget at each trial trim (0, as loaded:
	 * 100).  Lowered only by tests, to reach its exhaustion, which is
	 * EQUILIBRIUM_NOT_CONVERGED (equilibrium_planing, equilibrium_at_trim).
	 */
	int heave_max_iter;
	/*
	 * The planing equilibrium at Fn_vol 2 in this scale's own water, which
	 * every pre-planing point blends towards; solved once at load time.
	 * status < 0: none there (the points then say no_equilibrium).
	 */
	struct {
		int status;
		double trim_rad, lambda, keel_depth_m;
		int iterations;
		char note[512];		/* its range note (status HYDRO_OUT_OF_RANGE):
					   equilibrium_result's, whole */
		/*
		 * What a pre-planing point's resistance blend takes from the
		 * equilibrium at its own speed, and the inputs it was solved
		 * with: a point at exactly this speed, water and options (the
		 * Fn_vol 2 point of a sweep) is the same solve, not made again.
		 */
		double speed_mps, tol_trim_rad;
		int max_iter, airborne;
		double drag_n, spray_n, friction_n;
		int heave_max_iter;	/* sc->heave_max_iter it was solved with */
	} anchor;
};

struct vehicle {
	char path[PATH_MAX];
	struct vehicle_scale full, model;
	double scale;			/* [model] scale, lambda_s */
	double g_mps2;
	enum friction_line line;
	int nwings;
	struct equilibrium_grid grid;		/* formed before the anchors, which use it */
};

/* vehicle_override, vehicle_load_text and vehicle_load_with: predict.h. */

/* ---- equilibrium.c: the coupled planing equilibrium (paper eqs. 1, 18-20) ---- */

#include "model/aero.h"

struct equilibrium_result {
	struct savitsky_attitude att;	/* the bottom at the solution */
	struct savitsky_balance bal;	/* N, T, pitch residual */
	struct aero_forces aero;	/* wings and hull air drag at the solution */
	double load_n;			/* Delta_h = W - L_aero (0 airborne) */
	double spray_n;
	int airborne;			/* lambda reached 0: the wings carry it all */
	int iterations;			/* trims evaluated (a scan point settled by an estimate too) */
	int aero_calls;			/* calls of the wings, over all heave solves */
	/*
	 * Calls of the wings made by the heave note's test of deeper roots
	 * after the solve, not in aero_calls (equilibrium.c's
	 * heave_unsure_at_answer: 0 where its gate skips them).  Changes
	 * nothing: it is there for tests, the one place the gate's decision
	 * shows where the note does not.
	 */
	int note_aero_calls;
	int status;			/* HYDRO_OK / HYDRO_OUT_OF_RANGE / HYDRO_EINVAL */
	/*
	 * The attitude's note (up to 47 characters), the wings' (up to 144 in
	 * 1,200 random layouts, both wings in the water) and the heave note
	 * (40), which comes last: at 160 it was cut off (", heave: least of
	 * its roots (win"), in notes of up to 200 characters.  512, the size
	 * of the wings' own buffer (ctx_result's an).
	 */
	char note[512];
};

/*
 * Trim, wetted length and forces of the planing craft at one speed: surge,
 * heave and pitch with the wings' lift, drag and moment and the thrust
 * line.  Trim is the lowest stable root of the pitch residual over
 * [0.2, 20] deg: a scan up from 0.2 deg in 0.825 deg steps for the first
 * bow-up to bow-down change, then GSL's Brent solver in that step (near
 * take-off there can be three roots; the lowest stable one is the branch
 * the accelerating craft follows; where the scan's |M| has a local minimum
 * between points of one sign, or grows from 0.2 deg, with the hull on the
 * water, the stretch is searched for a pair of roots inside a step:
 * equilibrium.c, scan_pair_search).  For each trim the wetted length solves
 * heave with the wings' lift at the keel depth it implies (monotone in
 * lambda, one root, unless a wing in suction loses lift as the keel sinks:
 * then the least root its scan's steps resolve, a step halved where a
 * pair could hide in it, within a budget a solve (solve_lambda_lowest),
 * and a bow-up to bow-down change that is a jump of the residual between
 * two such roots is no equilibrium, a root beside one is:
 * equilibrium_bracket_is_root).
 * rho/nu are the water.  HYDRO_EINVAL: no equilibrium in the bracket
 * (out untouched).  EQUILIBRIUM_EVAL_FAILED: the model could not be
 * evaluated at a trim the solve needed (a heave solve or the hull's or
 * wings' forces failed there), so whether an equilibrium exists is not
 * known (out untouched); it had been HYDRO_EINVAL too, and the table said
 * "no trim balances pitch" for both.  EQUILIBRIUM_NOT_CONVERGED: a
 * bracket holds a root but max_iter Brent steps did not close it to
 * tol_trim_rad; out is the state at the last iterate, its note gives the
 * count and the bracket left.  Also EQUILIBRIUM_NOT_CONVERGED where the
 * heave solve at a trim the solve needed used up its budget
 * (sc->heave_max_iter) unclosed: out then holds no state (zeros), only
 * iterations, status and the note ("heave not converged: Brent budget N
 * used at trim T deg").
 */
enum { EQUILIBRIUM_NOT_CONVERGED = -2, EQUILIBRIUM_EVAL_FAILED = -3,
	EQUILIBRIUM_HEAVE_NOT_CONVERGED = -4 };	/* the last: equilibrium_roots only */
int equilibrium_planing(const struct vehicle *v, const struct vehicle_scale *sc,
    double speed_mps, double density_kgpm3, double viscosity_m2ps, double tol_trim_rad,
    int max_iter, struct equilibrium_result *out);

/*
 * One trial trim in full: the wetted length that balances heave there,
 * the forces, and the pitch residual (out->bal.moment_nm, bow-up +) that
 * equilibrium_planing drives to zero; out->airborne when the wings alone
 * carry the weight at that trim.  For plots of the residual over trim and
 * for checking the solver against its definition.  0 < trim < 30 deg.
 * Returns the status of the state, or HYDRO_EINVAL (out untouched), or
 * EQUILIBRIUM_NOT_CONVERGED where the heave solve used up its budget
 * (out untouched).
 */
int equilibrium_at_trim(const struct vehicle *v, const struct vehicle_scale *sc,
    double speed_mps, double density_kgpm3, double viscosity_m2ps, double trim_rad,
    struct equilibrium_result *out);

/*
 * The jump test of a change of sign of the pitch residual, the one rule
 * equilibrium_planing and equilibrium_roots share: is the change of sign
 * inside [*lo, *hi] (M there *m_lo, *m_hi, of opposite signs) a root, M
 * crossing zero continuously, or only a jump of M across which it changes
 * sign (the heave root switching between wetted lengths, or the hull
 * meeting the water with a wetted length at once)?  The change across
 * the bracket, width w, is set against the change across
 * EQUILIBRIUM_JUMP_WIDEN w on either side: across a root it shrinks with
 * the bracket (about 1/21 of the wide one), across a jump it does not; a
 * root when it is at most half the wide change.  Where it reads as a
 * jump the bracket is halved, the half with the change of sign kept, and
 * tested again, down to EQUILIBRIUM_JUMP_RES of its trim: a root next to
 * a jump (closer than the trim tolerance: REF_SEED layout 7, full Fn_vol
 * 6, where the least heave root jumps at 2.5698486 deg to a branch whose
 * M, +243.6 N m there, crosses zero 1.3e-5 deg higher) reads as a root
 * once the bracket no longer holds the jump; a jump reads as one at
 * every width.  m(p, trim, &M) evaluates M in full (0, or < 0 on failure).
 * Returns 1 a root, [*lo, *hi] and *m_lo, *m_hi then the bracket that
 * read so (inside the one given); 0 a jump; -1 an evaluation failed.
 */
#define EQUILIBRIUM_JUMP_WIDEN 10.0
#define EQUILIBRIUM_JUMP_RES 1e-9
int equilibrium_bracket_is_root(int (*m)(void *p, double trim_rad, double *m_nm), void *p,
    double *lo, double *hi, double *m_lo, double *m_hi);

/* Trim of point i (0..24) of the scan for the lowest stable root (rad). */
double equilibrium_scan_trim(int i);

/*
 * v's grid formed for its full-scale hull's deadrise (equilibrium_grid
 * above); v's other fields are read only.  The loader calls it once the
 * hull is final.
 */
void equilibrium_grid_prepare(struct vehicle *v);

/* The wings' and hull's air forces at an attitude (zero without wings). */
int equilibrium_aero_at(const struct vehicle_scale *sc, double speed_mps, double trim_rad,
    double keel_depth_m, struct aero_forces *out);

/* ---- equilibrium_roots.c: every root of the pitch residual at one speed ---- */

struct equilibrium_root {
	double trim_rad;
	double stiffness_nm_per_rad;	/* dM/dtau at the root; < 0 restores (stable) */
	int stable;			/* bow-up below the root, bow-down above */
	int airborne;			/* hull clear of the water: the wings alone trim it */
	struct equilibrium_result state;	/* equilibrium_at_trim at trim_rad */
};

/*
 * CONTRACT.  Every root of the pitch residual M(tau) of equilibrium_at_trim
 * (eq. 20, heave and surge balanced at each trim) over [0.2, 20] deg at one
 * speed, in increasing trim, at most max_roots of them written to out[].
 * The lowest one with .stable is the trim equilibrium_planing keeps (its
 * pair search finds a pair inside its 0.825 deg steps where |M| dips on
 * its grid; test_planing_is_lowest_stable_root).  A scan of
 * 200 trims even in ln(tau) (two roots closer than 2.3 % of their trim are
 * not seen), plus both sides of any point where the hull leaves the water;
 * each change of sign refined by Brent until its bracket is narrower than
 * tol_trim_rad (0 < tol <= 0.01 deg, so that the jump test's wider bracket
 * stays inside 0..30 deg) in at most max_iter steps; a change of
 * sign that is a jump of the residual (the heave root switching between
 * wetted lengths, equilibrium_planing's test) is no root.  Stiffness by a
 * central difference of +-1e-4 of the trim, its step halved where the
 * one-sided differences disagree, so that it stays on the root's own
 * branch beside a jump (equilibrium_roots.c says why).
 * Returns the number of roots found (0: none; more than max_roots: only the
 * first max_roots written), HYDRO_EINVAL for bad arguments (speed, water or
 * tolerance not finite and > 0, max_roots < 1) or a trim the model cannot
 * evaluate, EQUILIBRIUM_NOT_CONVERGED when max_iter ran out,
 * EQUILIBRIUM_HEAVE_NOT_CONVERGED when the heave solve at a trim of the
 * scan or of a root's refinement used up its budget (sc->heave_max_iter;
 * before, that was a trim the model cannot evaluate); out[] is untouched
 * on any error.  Pure: no globals, no I/O.
 */
int equilibrium_roots(const struct vehicle *v, const struct vehicle_scale *sc, double speed_mps,
    double density_kgpm3, double viscosity_m2ps, double tol_trim_rad, int max_iter,
    struct equilibrium_root *out, int max_roots);

/* ---- predict.c: a planing point from its equilibrium ---- */

/*
 * Fill p's trim, wetted length, forces, resistance (eq. 21 plus the air
 * drag), status and notes from r, the state at a planing trim (st: what
 * equilibrium_planing or equilibrium_at_trim returned, >= 0).  Airborne
 * when the hull is clear (the wings' range note kept, the dry hull's left
 * out); out_of_range with r's note when st is HYDRO_OUT_OF_RANGE.  p holds
 * speed, Fn_vol, weight and status PREDICT_OK on entry.  The one place a
 * planing point is made: predict_point_at and predict_roots_at both call it.
 */
void predict_point_planing(const struct vehicle_scale *sc, const struct equilibrium_result *r,
    int st, struct predict_point *p);

#endif
