/*
 * groundeffect.h - a wing section skimming a flat surface (the water), and
 * the factors that turn 2-D ground-effect results into a finite wing's.
 *
 * Heights: h is the clearance of the TRAILING EDGE above the surface (the
 * trailing-edge point of the chord line, section.h), h-bar = h / c.  The
 * factors below take an h/b; which height it is, is the caller's: wing.c
 * gives the seed's the trailing edge's (eq. 13), McCormick's the quarter
 * chord's (the lifting line it was derived for).
 */
#ifndef TOWTANK_GROUNDEFFECT_H
#define TOWTANK_GROUNDEFFECT_H

#include "model/section.h"

#define GROUNDEFFECT_MAX_PTS (2 * SECTION_MAX_PTS + 4)
/* Points after the last that _gap_prepare fills for the four-wide sums. */
#define GROUNDEFFECT_PAD 8
/*
 * Within this clearance (chords) a gap that narrows forward can suck the
 * section down hard enough to matter (the vehicle equilibrium's heave,
 * aero.h suction); above it dcl_dh is not formed.
 */
#define GROUNDEFFECT_SUCTION_HBAR 1.0
/*
 * Largest error estimate (of C'_L and C'_m, absolute) at which a quadrature
 * GSL stopped on round-off is kept: 1e-8, a thousandth of what the table
 * (within 1.1e-5 of the exact sum, below) is trusted with.
 */
#define GROUNDEFFECT_QUAD_ROUNDOFF_TOL 1e-8
/* Least gap allowed under the lower surface, in chords (see _channel_eval). */
#define GROUNDEFFECT_GAP_FLOOR 0.002

/*
 * The lower surface as the gap under it sees it: x forward of the trailing
 * edge (chords, 0 at the trailing edge, 1 at the leading edge, strictly
 * increasing) and the depth d of the surface below the chord line (chords,
 * + below).  e is the depth the gap formula subtracts: |d| as the seed
 * writes it (eq. 4, |f(x)|), or d itself (signed_depth), which is the true
 * geometry when the lower surface rises above the chord line (concave
 * lower surfaces of highly cambered sections): the seed's |f| would narrow
 * the gap there instead of widening it.  Points where d changes sign are
 * inserted, so e is exactly linear on each panel either way.  Points n ..
 * n + GROUNDEFFECT_PAD - 1 repeat the leading edge (panels of zero width,
 * so the sums can run four panels a step); _channel_eval refuses a gap
 * without them.  dx[i] = xf[i + 1] - xf[i] (0 for the last point) is the
 * panel width, formed once per wing by the subtraction the sums made at
 * every call.  d itself is not kept (nothing reads it once e is formed):
 * the gap stays the size it was, 6.5 kB an array, which every copy of a
 * vehicle moves (an array more made tank predict --vary 10 % slower).
 */
struct groundeffect_gap {
	int n;
	int signed_depth;
	double xf[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD];
	double e[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD];
	double dx[GROUNDEFFECT_MAX_PTS + GROUNDEFFECT_PAD];
};

/* Build the gap polyline of a section (once per wing).  0, or -1. */
int groundeffect_gap_prepare(const struct section *s, int signed_depth,
    struct groundeffect_gap *out);

/* The channel-flow lift of one section at one height and angle. */
struct groundeffect_channel {
	double cl;		/* C'_L, seed eq. 9 */
	double dcl_dh;		/* d C'_L / d h-bar at this angle, where converging */
	int converging;		/* the gap narrows somewhere forward of the TE */
	double cm_qc;		/* its moment about the quarter chord, nose-up + */
	double h_over_c;	/* the trailing-edge clearance actually used */
	double hmin_over_c;	/* least gap under the section */
	int clamped;		/* 1 when the gap had to be raised to the floor */
	int quad_rounded;	/* _quad only: kept an estimate GSL flagged as round-off limited */
};

/*
 * Channel-flow lift, seed eqs. 4-9 with continuity fixed at the trailing
 * edge (aerodynamics.md section 1):
 *   h(x) = h_TE + x sin(alpha) - e(x) / cos(alpha)        (x from the TE)
 *   V(x) h(x) = V_inf h(0),   Cp(x) = 1 - h(0)^2 / h(x)^2,
 *   C'_L = cos(alpha) int_0^1 Cp dx,  C_m,c/4 = int_0^1 Cp (x - 3/4) dx.
 * h(0) is the gap at the lower trailing-edge point: the flow leaves the
 * gap there at ambient pressure (Kutta), hence with V_inf.
 * alpha is the geometric angle of the chord to the surface (rad, nose-up +,
 * |alpha| < 60 deg); h_over_c the trailing-edge clearance (any finite
 * value, INFINITY for free air: zero channel lift).  When the gap would
 * close or turn negative anywhere (h_min < GROUNDEFFECT_GAP_FLOOR c: the
 * wing touching the water), the section is evaluated raised until h_min
 * equals the floor, clamped = 1 and AERO_OUT_OF_RANGE returned: the values
 * stay finite and continuous for solvers that probe such states.
 *
 * converging is 1 when the gap narrows somewhere forward of the trailing
 * edge (h(x) < h(0)): there the channel flow speeds up and sucks the
 * section down.  Only then can the lift fall as the section nears the
 * surface: with a gap that widens all the way forward each term of the
 * sum below falls with height, so C'_L grows as the height falls.  Then,
 * below GROUNDEFFECT_SUCTION_HBAR (and only then: elsewhere its sign is
 * known, or the suction is weak, and nothing needs its size, so it is
 * left 0) dcl_dh is the derivative of C'_L with the height at a fixed
 * angle, the same sum in closed form (d/dh of h(0)^2 / (h_a h_b) is
 * that term times 2/h(0) - 1/h_a - 1/h_b); 0 while clamped (the section
 * is then held at the floor, its lift does not change with height).
 * _quad takes both from _eval, _table_eval differentiates its
 * interpolant.
 *
 * _eval sums the exact integral panel by panel (the gap is linear on each,
 * int dx/h^2 = dx / (h_a h_b)); the moment uses the closed form with a
 * series for nearly constant gaps.  Four panels a step, with AVX where
 * the processor has it (the same bits as without, _eval_base below).  It
 * allocates nothing and costs about 2.5 ns per panel with AVX, 4.5 ns
 * without (NACA 4412, this machine).  _quad does the same integrals by
 * GSL's adaptive Gauss-Kronrod quadrature (gsl_integration_qagp, the
 * panel ends as break points) to the caller's tolerances, on a
 * caller-owned workspace; it is
 * the direct reading of the seed's "numerical methods" and the check on
 * _eval.  Return AERO_OK, AERO_OUT_OF_RANGE, or AERO_EINVAL (bad input,
 * quadrature failure: *out untouched).  A quadrature that GSL ends with
 * GSL_EROUND (round-off) but an error estimate within
 * GROUNDEFFECT_QUAD_ROUNDOFF_TOL is kept, with quad_rounded = 1 (the
 * status as it would be otherwise); beyond it, a failure.  GSL's default error handler aborts
 * the process on a quadrature failure: a program using _quad turns it off
 * once at start (gsl_set_error_handler_off(), as tank aero and the tests
 * do); the library never touches that process-wide setting itself.
 */
int groundeffect_channel_eval(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, struct groundeffect_channel *out);
/*
 * The same, always on the build's baseline target: _eval takes the AVX
 * copy of the sums where the processor has it, with the same bits; this
 * one lets the tests hold the two to that.
 */
int groundeffect_channel_eval_base(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, struct groundeffect_channel *out);
/*
 * groundeffect_channel_eval with sin(alpha_rad) and cos(alpha_rad) given
 * (a caller that forms alpha from angles whose sines and cosines it
 * holds: the vehicle's wing at trim plus incidence, by the addition
 * formulas, within 2 ulp of sin() and cos()).  The same sums from them.
 */
int groundeffect_channel_eval_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha, struct groundeffect_channel *out);
/*
 * Whether groundeffect_channel_eval_trig, for the same arguments, could
 * give a section that loses lift as it nears the water (aero.h's
 * .suction): 1 where its gap converges and the clearance it reports is
 * below GROUNDEFFECT_SUCTION_HBAR, which that needs; 0 where not; -1
 * where that call would refuse the arguments.  Its gaps by the same
 * expressions (the same bits), one pass over them, none of the sums: for
 * a caller that needs only to know that no section can be in suction.
 */
int groundeffect_gap_suction_possible_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha);

/*
 * groundeffect_gap_suction_possible_trig with a bound: where it would say
 * 1, *dcl_dh_max >= the dcl_dh that groundeffect_channel_eval_trig gives
 * for the same arguments (INFINITY where the gap is clamped: the section
 * is in the water, which aero.h takes as unbounded suction); 0 with
 * *dcl_dh_max 0 where it would say 0; -1 where it cannot say (refused
 * arguments, cos_alpha not positive).  One pass over the gaps, none of
 * the sums.
 */
int groundeffect_gap_suction_slope_bound_trig(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double sin_alpha, double cos_alpha, double *dcl_dh_max);

struct groundeffect_workspace;	/* GSL quadrature workspace; not shared between threads */
struct groundeffect_workspace *groundeffect_workspace_new(void);
void groundeffect_workspace_free(struct groundeffect_workspace *w);
int groundeffect_channel_quad(const struct groundeffect_gap *g, double h_over_c,
    double alpha_rad, double epsabs, double epsrel, struct groundeffect_workspace *w,
    struct groundeffect_channel *out);

/*
 * A table of the channel lift and moment of one gap over angle and height,
 * for callers that evaluate the same wing very many times (the vehicle
 * equilibrium).  Nodes: alpha -10..+20 deg every 0.5 deg, ln(h-bar) from
 * ln 0.02 to ln 10 in 56 equal steps, each node the exact panel sum.
 * Between nodes: Catmull-Rom bicubic interpolation.  The table checks
 * itself when built: every cell is compared with the exact value at its
 * centre and at two of its edge midpoints, and a cell whose error exceeds
 * GROUNDEFFECT_TABLE_TOL (in C'_L and in C'_m), or that touches a node
 * where the gap had to be raised to the floor, is marked unusable; there,
 * and outside the table, _table_eval falls back to the exact sum.  So the
 * table answers within GROUNDEFFECT_TABLE_TOL at the checked points and,
 * between them, within 1.1e-5 in C'_L and 4e-6 in C'_m (the largest errors
 * over 200,000 random states of NACA 4412/0012, Clark Y, Glenn Martin 3
 * and the flat plate).  About 70 % of the cells pass; the rest lie at
 * small h-bar where the lift is steep.  Building costs about 13,000 exact
 * sums (5-10 ms a wing), so it pays only beyond some 10,000 evaluations of
 * the same wing; an evaluation costs about 0.13 us.  hmin_over_c and
 * converging are formed from the gap polyline itself, as _eval forms
 * them (one pass over its points, no division), so they agree with _eval
 * exactly; dcl_dh, where formed, is the interpolant's height derivative
 * (tests/test_aero_groundeffect.c holds it to _eval's).  A plain value (fixed arrays): copy by
 * assignment; heights and angles are scale-free, so one table serves a
 * Froude-scaled copy too.
 */
#define GROUNDEFFECT_TABLE_NA 61
#define GROUNDEFFECT_TABLE_NH 57
#define GROUNDEFFECT_TABLE_TOL 2e-6

struct groundeffect_table {
	double alpha0_rad, dalpha_rad, lnh0, dlnh;
	double cl[GROUNDEFFECT_TABLE_NA][GROUNDEFFECT_TABLE_NH];
	double cm[GROUNDEFFECT_TABLE_NA][GROUNDEFFECT_TABLE_NH];
	unsigned char ok[GROUNDEFFECT_TABLE_NA][GROUNDEFFECT_TABLE_NH];	/* cell usable */
	int ncells_ok;		/* usable cells, for information */
};

/* Build the table of a gap (about 13,000 exact sums).  0, or -1. */
int groundeffect_table_build(const struct groundeffect_gap *g, struct groundeffect_table *t);

/*
 * groundeffect_channel_eval through the table: same contract, same
 * statuses (a clamped state is never answered from the table).
 */
int groundeffect_table_eval(const struct groundeffect_table *t, const struct groundeffect_gap *g,
    double h_over_c, double alpha_rad, struct groundeffect_channel *out);

/*
 * Induced-drag ground factors sigma(h/b): C_Di = sigma C_L^2 / (e pi AR).
 * All tend to 1 far from the ground.  *valid (may be NULL) is set to 0
 * outside the source's stated range (the value is still returned).
 *  _seed: the seed's eq. 13, 1 - exp(-3.88 (h/b)^0.66) with (h/c)/AR = h/b.
 *  _wieselsberger: Wieselsberger (1922) as in aerodynamics.md,
 *      1 - (1 - 1.32 h/b) / (1.05 + 7.4 h/b), valid 0.033 < h/b < 0.25.
 *  _mccormick: McCormick (Aerodynamics, Aeronautics and Flight Mechanics,
 *      1979), (16 h/b)^2 / (1 + (16 h/b)^2), bounded 0..1 at every height.
 * h/b <= 0 gives 0 (no induced drag at the surface); NaN gives NaN.
 */
double groundeffect_sigma_seed(double h_over_b, int *valid);
double groundeffect_sigma_wieselsberger(double h_over_b, int *valid);
double groundeffect_sigma_mccormick(double h_over_b, int *valid);

/*
 * Side-edge factor F(AR) of the channel lift of a flat rectangular wing at
 * alpha << h-bar (aerodynamics.md section 2): the channel pressure falls
 * to ambient at the side edges; solving the 2-D Poisson problem of the
 * gap pressure over the planform gives
 *   F = (32/pi^3) sum_n (-1)^n/(2n+1)^3 [1 - 4/((2n+1) pi AR) tanh((2n+1) pi AR/4)].
 * Using sum (-1)^n/(2n+1)^3 = pi^3/32 and the Dirichlet beta(4), the tanh
 * series is summed through its fast-converging remainder.  AR >= 1e-3
 * (below it the remainder cancels the constant to rounding); 1 as
 * AR -> inf; NaN for AR < 1e-3.
 */
double groundeffect_side_edge_factor(double aspect_ratio);

#endif
