/*
 * wing.h - coefficients of one rectangular wing near the water (seed eqs.
 * 10-13), by either method of aero.h.
 *
 *   C_L,inf  = a (alpha_eff - alpha_L0),  a = Helmbold's slope (eq. 11)
 *   C'_L     = channel-flow lift at the geometric angle and h-bar (eqs. 4-9)
 *   amiri2014:  C_L = C_L,inf + C'_L                      (eq. 10)
 *               C_Di = sigma_seed C_L^2 / (e pi AR)       (eq. 13)
 *   consistent: C_L = C_L,inf + F(AR) C'_L   (side-edge relief)
 *               C_Di = sigma_McCormick C_L^2 / (e pi AR)
 *   C_D = C_d0(Re, t/c) + C_Di                            (eq. 12)
 *   C_m (quarter chord, nose-up +) = C_m,ac + k C'_m,c/4, k = 1 or F(AR)
 * with sigma evaluated at h/b = h-bar / AR: amiri2014 at the trailing
 * edge's h-bar (the seed's), consistent at the quarter chord's,
 * h-bar + 0.75 sin(alpha_geom) (McCormick's factor is a lifting-line
 * result: wing.c).  The 2-D section (AR = INFINITY) has sigma 1, cdi 0.
 */
#ifndef TOWTANK_WING_H
#define TOWTANK_WING_H

#include "model/aero.h"
#include "model/groundeffect.h"
#include "model/section.h"

/*
 * Helmbold's finite-wing lift slope (seed eq. 11, Anderson eq. 5.81):
 * a = a0 / (sqrt(1 + (a0/(pi AR))^2) + a0/(pi AR)), per radian.  a0 > 0,
 * AR > 0 (AR = INFINITY gives a0); NaN otherwise.
 */
double wing_lift_slope_helmbold(double a0_per_rad, double aspect_ratio);

/* A wing prepared once (per vehicle or per sweep): plain value, copyable. */
struct wing_aero {
	struct section_props props;
	struct groundeffect_gap gap;
	double aspect_ratio;
	double oswald_e;
	double slope_per_rad;		/* Helmbold */
	double side_factor;		/* F(AR) */
	enum aero_method method;
	int has_table;			/* set by wing_aero_build_table */
	struct groundeffect_table table;
	int has_polar;			/* set by wing_aero_set_polar */
	struct section_polar polar;
};

/*
 * Prepare a wing of the given section.  AR 0.05..1e4 or INFINITY (2-D
 * section), 0 < e <= 1.5.  Returns 0, or -1 for bad input (*out untouched).
 */
int wing_aero_prepare(const struct section *s, double aspect_ratio, double oswald_e,
    enum aero_method method, struct wing_aero *out);

/*
 * Take the section's lift slope, zero-lift angle, C_m,ac (when the polar
 * has it) and profile drag from a measured polar instead of thin-airfoil
 * theory and the friction law (section_polar_props; the profile drag is
 * the polar's C_d at the effective angle, at the polar's own Reynolds
 * number).  The channel lift still comes from the coordinates.  0, or -1
 * (w unchanged).
 */
int wing_aero_set_polar(struct wing_aero *w, const struct section_polar *p);

/*
 * Tabulate the wing's channel lift (groundeffect_table_build, ~13,000
 * exact sums, a few ms) so that wing_coeffs_eval without a workspace
 * answers from the table: within GROUNDEFFECT_TABLE_TOL of the exact sum,
 * falling back to it outside the table.  0, or -1 (w unchanged).
 */
int wing_aero_build_table(struct wing_aero *w);

/*
 * The channel lift is flagged AERO_RANGE_DIFFUSER (AERO_OUT_OF_RANGE) when
 * the trailing-edge gap h(0) exceeds this many times the least gap ahead
 * of it: the channel model assumes the flow recovers all of its speed
 * V h(0)/h_min loss-free behind that throat, which no real diffuser of
 * area ratio beyond 2 does (wing.c).
 */
#define WING_DIFFUSER_RATIO_MAX 2.0

struct wing_input {
	double alpha_geom_rad;	/* chord to the water (sets the gap) */
	double alpha_eff_rad;	/* chord to the local flow (sets C_L,inf) */
	double h_over_c;	/* trailing-edge clearance / chord; INFINITY: free air */
	double reynolds;	/* on the chord */
};

struct wing_coeffs {
	double cl, cd, cdi, cd0, cm;
	double cl_inf;		/* free-air part */
	double cl_channel;	/* channel part as added to cl (F C'_L for consistent) */
	double cm_channel;	/* its moment part, likewise */
	double dcl_dh;		/* d cl / d h-bar (the channel part's) where converging, else 0 */
	double sigma;		/* induced-drag ground factor used (1 for AR inf) */
	double h_over_c;	/* clearance used (raised when the gap closed) */
	int clamped;
	/*
	 * 1 when the gap under the section narrows somewhere forward of the
	 * trailing edge (the chord at a negative angle, or a lower surface
	 * below the chord line): the channel flow speeds up there and sucks
	 * the wing down, so its lift may fall as it nears the water.  With a
	 * gap that widens all the way forward the channel lift can only grow
	 * as the height falls.
	 */
	int converging;
	double hmin_over_c;	/* least gap under the section (chords) */
	int status;		/* AERO_OK or AERO_OUT_OF_RANGE */
	unsigned range;		/* why: AERO_RANGE_* bits (aero.h) */
};

/*
 * Coefficients at one condition.  ws NULL uses the table when built, else
 * groundeffect_channel_eval (no allocation either way: the vehicle's hot
 * path); a workspace uses GSL adaptive quadrature to 1e-11 (tank aero).  AERO_OUT_OF_RANGE (values computed)
 * when alpha_eff leaves -10..15 deg (attached, linear lift), Re leaves the
 * friction law's 1e4..1e9, the gap had to be raised, the gap narrows
 * forward beyond WING_DIFFUSER_RATIO_MAX, or (workspace) the quadrature's
 * estimate was kept on round-off (AERO_RANGE_QUAD); AERO_EINVAL (bad
 * input or a failed quadrature, *out untouched).
 */
int wing_coeffs_eval(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, struct wing_coeffs *out);
/*
 * The section's profile drag at a Reynolds number, which is all it
 * depends on (section_profile_drag: value and status; a wing with a polar
 * takes its drag from the polar at each angle instead, and this is unused
 * there).  For callers that evaluate one wing at one speed many times
 * (the vehicle equilibrium): wing_coeffs_eval_profile takes it from *pd
 * when pd->reynolds is in->reynolds, and gives wing_coeffs_eval's bits.
 */
struct wing_profile {
	double reynolds, cd0;
	int status;		/* section_profile_drag's: AERO_OK or AERO_OUT_OF_RANGE */
};
int wing_profile_at(const struct wing_aero *w, double reynolds, struct wing_profile *out);
int wing_coeffs_eval_profile(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, struct wing_coeffs *out);
/*
 * The same with sin and cos of in->alpha_geom_rad given (the vehicle's
 * wing: from the trim's and its incidence's by the addition formulas),
 * for the exact channel sum (groundeffect_channel_eval_trig).
 */
int wing_coeffs_eval_trig(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, double sin_geom, double cos_geom, struct wing_coeffs *out);
/*
 * A wing's channel flow and induced-drag factor at one input, formed once
 * for an input a caller meets again and again (the vehicle's wings with
 * the hull clear of the water at a scan grid trim: the same geometry at
 * every speed, aero_vehicle_clear_prepare), with the input it was formed
 * at.  wing_coeffs_eval_pre is wing_coeffs_eval_trig, but takes the
 * channel's result and sigma from *pre where its key is the input's
 * clearance, geometric angle and their sine and cosine bit for bit (a
 * pre formed for another input is compared, never used), else forms them: the
 * same bits either way, the channel sum and sigma being functions of
 * those four alone.  wing_channel_prepare: AERO_OK, or AERO_EINVAL (the
 * channel refused the input; out->ok 0).
 */
struct wing_channel_pre {
	int ok;			/* formed (else never read) */
	int status;		/* the channel's: AERO_OK or AERO_OUT_OF_RANGE */
	double key[4];		/* h_over_c, alpha_geom_rad, sin_geom, cos_geom */
	struct groundeffect_channel ch;
	double sigma;
};
int wing_channel_prepare(const struct wing_aero *w, const struct wing_input *in, double sin_geom,
    double cos_geom, struct wing_channel_pre *out);
int wing_coeffs_eval_pre(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, double sin_geom, double cos_geom,
    const struct wing_channel_pre *pre, struct wing_coeffs *out);
/*
 * Whether wing_coeffs_eval_trig for the same input could give a wing in
 * suction (its channel's gap converging with the clearance it reports
 * below GROUNDEFFECT_SUCTION_HBAR, which aero.h's .suction needs:
 * groundeffect_gap_suction_possible_trig), 1 or 0; -1 where it cannot say
 * without the whole call (a channel table) or that call would refuse the
 * input.
 */
int wing_suction_possible_trig(const struct wing_aero *w, const struct wing_input *in,
    double sin_geom, double cos_geom);
/*
 * wing_suction_possible_trig with a bound: *dcl_dh_max >= the dcl_dh of
 * wing_coeffs_eval_trig for the same input where it says 1
 * (groundeffect_gap_suction_slope_bound_trig, times the side-edge factor
 * as the call applies it); 0 where it says 0; -1 where it cannot say.
 */
int wing_suction_slope_bound_trig(const struct wing_aero *w, const struct wing_input *in,
    double sin_geom, double cos_geom, double *dcl_dh_max);

#endif
