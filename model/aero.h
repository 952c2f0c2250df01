/*
 * aero.h - CONTRACT between the vehicle equilibrium (hydro side, issue 4)
 * and the wing aerodynamics (issue 3).  The aerodynamics module owns and
 * may extend this header; the fields and the one call below are what the
 * equilibrium solver relies on.
 *
 * Frames and signs (SI, radians inside):
 *  - Body frame at the CG: x positive AFT, z positive UP (wing positions).
 *  - Hull reference: lcg_m forward of the transom, vcg_m above the keel.
 *  - Trim tau positive bow up.  The water surface is z_earth = 0; the keel
 *    at the transom is keel_depth_m below it (negative when the craft has
 *    risen clear).  A point at distance xf forward of the transom and zk
 *    above the keel line is at height  -keel_depth_m + xf sin(tau) + zk cos(tau).
 *  - Lift normal to the free stream (up +), drag along it (resisting +),
 *    pitching moment about the CG, bow-up positive (paper eq. 20 sense).
 */
#ifndef TOWTANK_AERO_H
#define TOWTANK_AERO_H

#include <stddef.h>

#define AERO_MAX_WINGS 4

enum aero_method {
	AERO_METHOD_AMIRI2014 = 0,	/* the seed's recipe as published */
	AERO_METHOD_CONSISTENT = 1	/* corrected (see aerodynamics.md section 2) */
};

enum aero_status {
	AERO_OK = 0,
	AERO_OUT_OF_RANGE = 1,	/* computed, but outside a fitted/valid range */
	AERO_EINVAL = -1	/* bad input: outputs untouched */
};

/*
 * The speed of sound the Mach number is taken against: [aero] models no
 * air temperature, only rho_air_kgpm3 and nu_air_m2ps, so the standard
 * atmosphere's at sea level, 340 m/s.  Above Mach AERO_MACH_MAX (0.3,
 * 102 m/s: the usual bound of incompressible flow, density changing by
 * under about 5 %) the lift and drag laws are outside their range.
 */
#define AERO_SOUND_MPS 340.0
#define AERO_MACH_MAX 0.3

/* Why a wing is AERO_OUT_OF_RANGE (bits of aero_wing_result.range). */
enum aero_range {
	AERO_RANGE_GAP = 1,	/* at or in the water: the gap was raised to its floor */
	AERO_RANGE_ALPHA = 2,	/* angle of attack beyond -10..15 deg */
	AERO_RANGE_RE = 4,	/* Reynolds number beyond the friction law's 1e4..1e9 */
	AERO_RANGE_POLAR = 8,	/* angle beyond the user polar's table */
	/*
	 * the gap narrows ahead of the trailing edge to less than
	 * 1/WING_DIFFUSER_RATIO_MAX of its trailing-edge value: the channel
	 * model's loss-free diffuser is beyond what a real one recovers (wing.c)
	 */
	AERO_RANGE_DIFFUSER = 16,
	/* GSL quadrature stopped on round-off with an error estimate within
	 * GROUNDEFFECT_QUAD_ROUNDOFF_TOL: the estimate is kept (tank aero only) */
	AERO_RANGE_QUAD = 32
};

struct aero_wing_result {
	double lift_n, drag_n, moment_nm;	/* about the CG */
	double height_te_m;			/* trailing-edge height above water */
	double alpha_rad;			/* effective angle of attack */
	double cl, cd, cdi, sigma;
	int in_ground_effect;
	/*
	 * Its lift falls as the wing nears the water: within a chord of the
	 * water, the channel's suction under a gap that narrows forward
	 * (wing_coeffs .converging) outweighs its pressure (dcl_dh > 0), or it
	 * is in the water (clamped) with such a gap.  The vehicle equilibrium
	 * then cannot take the wetted length that balances heave to be unique
	 * (equilibrium.c).
	 */
	int suction;
	double dlift_dh_npm;			/* d lift / d height of the trailing edge */
	int clamped;				/* in the water: gap raised to its floor */
	int converging;				/* its gap narrows forward (wing_coeffs) */
	double gap_min_m;			/* least gap under it */
	int status;
	unsigned range;				/* AERO_RANGE_* bits when status says so */
};

struct aero_forces {
	double lift_n;		/* sum over wings */
	double drag_n;		/* wings + hull air drag (paper eq. 17) */
	double moment_nm;	/* about the CG, bow up + */
	double hull_drag_n;	/* the eq. 17 part of drag_n, acts through the CG */
	int nwings;
	struct aero_wing_result wing[AERO_MAX_WINGS];
	int suction;		/* any wing's .suction */
	/*
	 * How fast the lift of the wings in suction changes as the keel sinks
	 * (N per m of keel depth; < 0: it falls), the sum of -dlift_dh_npm over
	 * them (-infinity when one of them is in the water, clamped): what can
	 * make heave have several roots (equilibrium.c).
	 */
	double suction_dlift_ddepth_npm;
	/*
	 * The least gap (m) under a wing whose gap narrows forward and that is
	 * not yet in the water: its suction grows without bound as that gap
	 * closes, so a scan in keel depth must step finely there.  INFINITY
	 * when there is none.
	 */
	double converging_gap_m;
	/*
	 * speed / AERO_SOUND_MPS: the model is incompressible, so above
	 * AERO_MACH_MAX status is AERO_OUT_OF_RANGE whatever the wings say
	 */
	double mach;
	int status;		/* worst of the wings', and the Mach number's */
};

struct aero_state {
	double speed_mps;
	double trim_rad;
	double keel_depth_m;	/* keel depth at the transom, + below water */
	double rho_air_kgpm3;
	double nu_air_m2ps;
};

struct aero_vehicle;	/* wings of a vehicle, built from [wing NAME] sections */

/* Hull data the wings need, filled by the vehicle loader from [hull]. */
struct aero_hull_geom {
	double lcg_m, vcg_m;		/* CG: forward of transom, above keel */
	double frontal_area_m2;		/* for the hull air drag, eq. 17 */
	double length_m, beam_m;
};

struct util_err;

/*
 * Building a vehicle's wings from the vehicle file.  The loader (issue 4,
 * model/vehicle.c) owns the INI parse and hands over every key of a
 * [wing NAME] section and of the [aero] section (method = amiri2014 |
 * consistent, air density, hull C_D ...) as text; then calls finish once.
 * basedir resolves relative airfoil and polar file names.  Errors fill
 * err->field and err->msg (the loader adds file and line); an error inside
 * a file a wing names has that file's name and line in err->msg
 * ("[wing main] airfoil: clarky.dat:37: y: not a finite number").  Caller owns the result and
 * frees it with aero_vehicle_free().
 */
struct aero_vehicle *aero_vehicle_new(void);
void aero_vehicle_free(struct aero_vehicle *v);
int aero_vehicle_wing_key(struct aero_vehicle *v, const char *wing, const char *key,
    const char *value, struct util_err *err);
int aero_vehicle_aero_key(struct aero_vehicle *v, const char *key, const char *value,
    struct util_err *err);
int aero_vehicle_finish(struct aero_vehicle *v, const struct aero_hull_geom *hull,
    const char *basedir, struct util_err *err);
/* Deep copy (parametric sweeps vary one copy); NULL on allocation failure. */
struct aero_vehicle *aero_vehicle_copy(const struct aero_vehicle *v);
/* Froude-scaled copy: lengths / scale, same angles and method. */
struct aero_vehicle *aero_vehicle_scaled(const struct aero_vehicle *v, double scale);
enum aero_method aero_vehicle_method(const struct aero_vehicle *v);
const char *aero_method_name(enum aero_method m);

/*
 * Forces of all wings and the hull's air drag at one state.  Pure: returns
 * AERO_OK or AERO_OUT_OF_RANGE with *out filled, AERO_EINVAL with *out
 * untouched.  A vehicle with no wings gives only the hull air drag.
 *
 * State: speed_mps >= 0 (0 gives zero forces), |trim_rad| < 45 deg, any
 * finite keel_depth_m; rho_air_kgpm3 and nu_air_m2ps > 0, or 0 to take the
 * vehicle's [aero] values (aero_vehicle_air).  Negative or non-finite
 * values are AERO_EINVAL.
 *
 * Model (README section aero): each wing's trailing-edge height follows
 * heave and trim by the frame rule above; its angle to the water is
 * trim + incidence.  Its lift and drag act at its aerodynamic centre
 * (x_m, z_m) with its own moment q S c C_m about it.  The main wing is
 * the [wing] with role = main, else the one of largest area; every wing
 * aft of it sits in its downwash eps = 2 sigma_main C_L,main / (pi e AR),
 * sigma_main its induced-drag factor at the height wing.h states
 * (the far-wake downwash of a lifting line, reduced by the main wing's
 * ground factor as its induced angle is), which lowers that wing's
 * aerodynamic angle (not its gap geometry) and tilts its force back by eps.
 * out->status is AERO_OUT_OF_RANGE when any wing is (angle beyond
 * -10..15 deg, Re beyond 1e4..1e9, a wing touching the water, which is
 * evaluated as raised to the gap floor, or a gap narrowing forward below
 * half its trailing-edge value: AERO_RANGE_DIFFUSER), and when the
 * speed is above Mach AERO_MACH_MAX (out->mach), wings or none.
 *
 * Cost: no allocation, no quadrature; the channel integral is the exact
 * panel sum over the prepared lower surface (groundeffect_channel_eval),
 * about 2.5 ns per panel with AVX, 4.5 ns without: 0.55 us per call for
 * two wings of 80 panels (NACA 4412 main wing, NACA 0012 tail;
 * tests/bench/bench_aero on the shared 2-core machine).  With [aero] channel = table, finish() also
 * tabulates each wing's channel lift (5-10 ms a wing) and a call costs
 * about 0.4 us, within 1.1e-5 of the exact C_L (groundeffect.h): worth it
 * beyond some 10,000 calls on one loaded vehicle.
 */
int aero_vehicle_forces(const struct aero_vehicle *v, const struct aero_state *s,
    struct aero_forces *out);
/*
 * What of a call depends on the speed and the air alone (each wing's
 * Reynolds number and its section's profile drag, a pow() and a log10()
 * a wing), for callers that evaluate many attitudes at one speed (the
 * vehicle equilibrium): aero_vehicle_speed_prepare fills it from a state
 * (its trim and depth unused), aero_vehicle_forces_at_speed takes a
 * wing's profile drag from it where that wing's Reynolds number is the
 * one prepared (the profile drag depends on nothing else), else forms it
 * again, and gives aero_vehicle_forces's bits.  A plain value, valid for
 * the vehicle it was prepared with.
 */
struct aero_speed {
	double reynolds[AERO_MAX_WINGS], cd0[AERO_MAX_WINGS];
	int cd0_status[AERO_MAX_WINGS];
};
int aero_vehicle_speed_prepare(const struct aero_vehicle *v, const struct aero_state *s,
    struct aero_speed *out);
int aero_vehicle_forces_at_speed(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, struct aero_forces *out);
/*
 * The same with the trim's sine and cosine given (sin_trim, cos_trim:
 * sin() and cos() of s->trim_rad, as a caller that has prepared the trim
 * holds them; the vehicle equilibrium's hull has): then the same bits.
 */
int aero_vehicle_forces_at_trim(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, struct aero_forces *out);
/*
 * aero_vehicle_forces_at_trim formed in *out itself, for a caller that
 * keeps its forces in a struct of its own and calls it at every step (the
 * vehicle equilibrium's heave solve): the same bits in every field it
 * sets, which is every field but the wings past out->nwings (left as they
 * were); on AERO_EINVAL *out may be part written.  It saves the clear
 * and the copy of a whole struct aero_forces, 140 instructions a call.
 */
int aero_vehicle_forces_at_trim_in(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, struct aero_forces *out);
/*
 * The hull-clear trims: with the keel at depth 0 (the heave solve's first
 * wetted length, lambda 0, where the wings carry the weight at an
 * airborne speed) each wing's channel flow and induced-drag factor depend
 * on the trim alone, the same at every speed, and the trim scan meets
 * the same grid trims at speed after speed (at the default vehicle's 12
 * airborne speeds of the 100-speed sweep, 86 calls of the wings at 10
 * trims).  aero_vehicle_clear_prepare forms them for n trims (at most
 * AERO_CLEAR_TRIMS; their sines and cosines as the caller will give
 * them; n 0 forgets them), once a vehicle, by the loader
 * (equilibrium_grid_prepare: the scan grid's trims), 0 or -1 (bad
 * arguments; v unchanged).  aero_vehicle_forces_at_clear_trim_in is
 * aero_vehicle_forces_at_trim_in, taking a wing's prepared channel i
 * where it was formed for the wing's input at s (wing_coeffs_eval_pre:
 * bit for bit the same input, so any state, trim or i gives that call's
 * bits); i -1 or past those prepared: none.  A copy keeps them, a scaled
 * copy (its wings moved) has none.
 * aero_vehicle_clear_entry: wing's entry i, or NULL (for the tests, which
 * check that a wrong one is read and a foreign one is not).
 */
#define AERO_CLEAR_TRIMS 25
struct wing_channel_pre;
int aero_vehicle_clear_prepare(struct aero_vehicle *v, int n, const double *trim_rad,
    const double *sin_trim, const double *cos_trim);
int aero_vehicle_forces_at_clear_trim_in(const struct aero_vehicle *v, const struct aero_speed *sp,
    const struct aero_state *s, double sin_trim, double cos_trim, int i, struct aero_forces *out);
struct wing_channel_pre *aero_vehicle_clear_entry(struct aero_vehicle *v, int wing, int i);
/*
 * Whether aero_vehicle_forces_at_trim at the same state and trim sine and
 * cosine could find a wing in suction (.suction): 0 where no wing's gap
 * converges with a reported clearance below GROUNDEFFECT_SUCTION_HBAR,
 * which that needs (wing_suction_possible_trig, the same expressions: the
 * same bits); 1 where one's does; -1 where it cannot say (a channel
 * table, or input that call refuses).  A pass over each gap, none of the
 * wings' sums.
 */
int aero_vehicle_suction_possible_at_trim(const struct aero_vehicle *v, const struct aero_state *s,
    double sin_trim, double cos_trim);
/*
 * aero_vehicle_suction_possible_at_trim with a bound: 1 where a wing can
 * be in suction there, with *dlift_dh_max_npm at least the sum of the
 * dlift_dh_npm of the wings aero_vehicle_forces_at_trim finds in suction
 * at that state (INFINITY where one is in the water: its
 * suction_dlift_ddepth_npm is then -infinity), so -suction_dlift_ddepth_npm
 * <= *dlift_dh_max_npm; 0 (bound 0) where none can; -1 where it cannot
 * say.  A pass over each gap (wing_suction_slope_bound_trig), none of the
 * sums.
 */
int aero_vehicle_suction_slope_bound_at_trim(const struct aero_vehicle *v, const struct aero_state *s,
    double sin_trim, double cos_trim, double *dlift_dh_max_npm);

/*
 * Which wings of f (a result of aero_vehicle_forces on v) left a range, and
 * why, for a status note: "aero: main alpha 16.4 deg; tail in the water
 * (TE 0.42 m below)".  Empty when f->status is AERO_OK.  Always
 * terminates buf (len > 0); a note longer than len is cut.
 */
void aero_forces_note(const struct aero_vehicle *v, const struct aero_forces *f, char *buf,
    size_t len);

/* Air density and kinematic viscosity of the vehicle ([aero], defaults
 * 1.225 kg/m^3 and 1.46e-5 m^2/s: ISA sea level, 15 C). */
void aero_vehicle_air(const struct aero_vehicle *v, double *rho_kgpm3, double *nu_m2ps);
int aero_vehicle_nwings(const struct aero_vehicle *v);
/* The least chord of the wings (m; 0 without wings). */
double aero_vehicle_least_chord(const struct aero_vehicle *v);
/* Name of wing i (0-based) as in [wing NAME]; NULL when out of range. */
const char *aero_vehicle_wing_name(const struct aero_vehicle *v, int i);
/* Parse "amiri2014" / "consistent"; 0 or -1. */
int aero_method_parse(const char *s, enum aero_method *out);

#endif
