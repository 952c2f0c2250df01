/*
 * hydro.h - the hydrodynamic building blocks of the prediction model, one
 * source file per physical effect (friction.c, holtrop.c, savbrown.c,
 * savitsky.c, spray.c, scaling.c).  Each call is pure: const inputs, an
 * output struct filled only on success, a status return.  SI units inside,
 * radians for angles unless a name says _deg.
 *
 * Status convention shared by every call here: HYDRO_OK, HYDRO_OUT_OF_RANGE
 * (computed, but an input left the method's fitted range; a note names
 * which), HYDRO_EINVAL (bad input or no solution; outputs untouched).
 */
#ifndef TOWTANK_HYDRO_H
#define TOWTANK_HYDRO_H

enum hydro_status { HYDRO_OK = 0, HYDRO_OUT_OF_RANGE = 1, HYDRO_EINVAL = -1 };

/* ---- friction.c: flat-plate friction lines and ITTC-78 items ---- */

enum friction_line { FRICTION_ITTC57 = 0, FRICTION_SCHOENHERR = 1 };

/*
 * Skin-friction coefficient of a smooth plate at Reynolds number re.
 * ITTC-1957 C_F = 0.075 / (log10 Re - 2)^2; Schoenherr (1932)
 * 0.242 / sqrt(C_F) = log10(Re C_F), solved by Newton to 1e-12.
 * Valid for 1e5 <= Re <= 1e10 (HYDRO_OUT_OF_RANGE outside but computed
 * down to Re = 1e3; HYDRO_EINVAL below, where both lines are meaningless).
 */
int friction_cf(enum friction_line line, double re, double *cf);
const char *friction_line_name(enum friction_line line);
int friction_line_parse(const char *s, enum friction_line *line);

/*
 * ITTC-1978 roughness allowance Delta C_F = 0.044 [(k_s/L)^(1/3) -
 * 10 Re^(-1/3)] + 0.000125 (k_s the hull roughness, 150e-6 m standard) and
 * correlation allowance C_A = (5.68 - 0.6 log10 Re) 1e-3 (ITTC 2008 form).
 */
int friction_ittc78_dcf(double length_m, double re, double roughness_m, double *dcf);
int friction_ittc78_ca(double re, double *ca);

/* ---- holtrop.c: displacement-phase friction (paper eq. 15) ---- */

struct holtrop_hull {
	double length_wl_m, beam_m, draft_m, volume_m3;
	double cp;		/* prismatic coefficient */
	double lcb_pct;		/* lcb, % of L forward of 0.5 L */
	double c_stern;		/* afterbody form: -25 pram .. +10 Hogner stern */
};

/*
 * Holtrop & Mennen (1982) form factor 1+k1 (hydrodynamics.md section 2).
 * Valid for the displacement ships of their regression (0.55 <= C_P <=
 * 0.85 is the data envelope; out of range outside, computed).
 */
int holtrop_form_factor(const struct holtrop_hull *h, double *one_plus_k1);

struct holtrop_friction_out {
	double re, cf, rf_n;
};
/*
 * Frictional resistance R_F = 0.5 rho S V^2 (C_F + dcf) k, paper eq. 15
 * (k = 1 there: friction only).  Re on lwl_m.  speed > 0.
 */
int holtrop_friction(double speed_mps, double lwl_m, double wetted_m2, double density_kgpm3,
    double viscosity_m2ps, enum friction_line line, double dcf, double form_factor,
    struct holtrop_friction_out *out);

/* ---- savbrown.c: Savitsky & Ward Brown (1976) pre-planing regression ---- */

struct savbrown_in {
	double fn_vol;			/* 1.0 .. 2.0 (the table's rows) */
	double volume_m3;		/* displaced volume at rest */
	double lwl_m, beam_m;
	double entrance_half_angle_deg;	/* i_e */
	double transom_area_ratio;	/* A_T / A_X */
	double wetted_area_m2;		/* static wetted area */
	double g_mps2;
	double viscosity_m2ps;		/* of the water the hull runs in */
	enum friction_line line;
	double dcf;			/* roughness allowance added to C_F */
};

struct savbrown_out {
	double x, z, u, w;		/* the regression's variables */
	double r_over_w_100k;		/* (R/Delta) of the 100,000 lb geosim */
	double cf, cf_100k;		/* hull and geosim friction at the same Fn */
	double r_over_w;		/* corrected to this hull's size */
	char note[48];			/* which variable left its envelope */
};

/*
 * Total resistance over displacement weight in the pre-planing phase,
 * paper eq. 16 with the corrected X = vol^(1/3)/L_WL and the friction
 * correction from the 100,000 lb geosim to this size.  Coefficients are
 * interpolated linearly in Fn_vol between the table's rows.  fn_vol outside
 * 1..2 is HYDRO_EINVAL (no extrapolation of a regression table).
 */
int savbrown_resistance(const struct savbrown_in *in, struct savbrown_out *out);
/* The bare regression at table row-interpolated Fn for given X, Z, U, W. */
int savbrown_r_over_w_100k(double fn_vol, double x, double z, double u, double w,
    double *r_over_w);
/*
 * One cell of the coefficient table as the code holds it: A<number> (1, 2,
 * 4, ..., 27, the paper's numbering) at row 0..10 (Fn_vol 1.0 .. 2.0), for
 * the test against the paper's copy.  HYDRO_EINVAL for a number the table
 * has not, or a row outside it.
 */
int savbrown_table_cell(int number, int row, double *value);
/*
 * Static wetted area estimate of a transom-stern hull (Mercier & Savitsky
 * 1973, used by Savitsky & Brown 1976): S = vol^(2/3) (2.262 sqrt(L/vol^(1/3)))
 * (1 + 0.046 B/T + 0.00287 (B/T)^2).
 */
int savbrown_wetted_area_estimate(double volume_m3, double lwl_m, double beam_m, double draft_m,
    double *wetted_m2);

/* ---- savitsky.c: prismatic planing hull, Savitsky (1964) ---- */

struct savitsky_hull {
	double beam_m;			/* b, at the chine */
	double deadrise_rad;		/* beta */
	double lcg_m;			/* forward of the transom */
	double vcg_m;			/* above the keel */
	double thrust_angle_rad;	/* epsilon, to the keel */
	double thrust_offset_m;		/* f, below the CG */
	int simple;			/* all forces through the CG (Savitsky's simple case) */
};

struct savitsky_flow {
	double speed_mps, density_kgpm3, viscosity_m2ps, g_mps2;
	enum friction_line line;
	double dcf;			/* Delta C_F added to C_F (Savitsky used 0.0004) */
};

/*
 * The terms of the bottom's and the balance's formulas that depend on the
 * trim (and the hull) alone, for solvers that try many wetted lengths at
 * one trim (the AAMV equilibrium): computed once by savitsky_trim_prepare,
 * they give the very values (same bits) the plain functions compute.  A
 * plain value, valid for the hull it was prepared with.
 */
struct savitsky_trim {
	double trim_rad, tau_deg;
	double td11;			/* tau_deg^1.1, Savitsky's lift term */
	double cos_t, sin_t, tan_t;
	double tb;			/* tan beta / tan tau */
	double cos_te, sin_te;		/* of tau + epsilon (0 for the simple case) */
	double cos_eps, sin_eps, cos_beta;
	double eps_rad, tan_beta;	/* epsilon (0 for the simple case), tan beta */
	double arm_a_m;			/* D_f's arm below the CG (0 for the simple case) */
};
/* 0 < trim < 30 deg, else HYDRO_EINVAL (*t untouched). */
int savitsky_trim_prepare(const struct savitsky_hull *h, double trim_rad, struct savitsky_trim *t);
/*
 * The same for another trim of the hull *like was prepared for, taking
 * the hull's own terms (deadrise, thrust angle) from *like instead of
 * forming them again: the same bits as savitsky_trim_prepare.  t may be
 * like.
 */
int savitsky_trim_retrim(const struct savitsky_trim *like, double trim_rad,
    struct savitsky_trim *t);
/*
 * The library calls of a trim's terms (tau_deg^1.1, its cosine and sine),
 * which depend on the trim alone: a solver that comes back to the same
 * trims at every speed (the equilibrium's scan grid) keeps them, and
 * savitsky_trim_given forms the rest from them, the same bits as
 * savitsky_trim_prepare (like NULL: the hull's terms from h) or
 * savitsky_trim_retrim (like: from *like; t may be like).
 */
struct savitsky_trim_calls {
	double trim_rad, td11, cos_t, sin_t;
};
int savitsky_trim_calls_of(double trim_rad, struct savitsky_trim_calls *c);
int savitsky_trim_given(const struct savitsky_hull *h, const struct savitsky_trim *like,
    const struct savitsky_trim_calls *c, struct savitsky_trim *t);

/* Everything about the planing bottom at one trim and wetted length. */
struct savitsky_attitude {
	double trim_rad, lambda;
	double cv;			/* V / sqrt(g b) */
	double cl0, clbeta;		/* lift coefficients */
	double lift_n;			/* vertical load the bottom's lift equation carries */
	double lp_m;			/* centre of pressure, forward of the transom */
	double v1_mps;			/* mean bottom velocity */
	double re, cf, friction_n;	/* D_f, along the keel */
	double keel_wet_m, chine_wet_m;	/* L_K, L_C (chine value 0 when dry) */
	double keel_depth_m;		/* keel below the surface at the transom */
	char note[48];			/* fitted range left (C_V, tau, lambda) */
	int status;
};

/*
 * The bottom at a given trim and lambda: lift (Savitsky's C_L,beta
 * equation, read forward), centre of pressure, friction and wetted
 * lengths.  Fitted range 0.60 <= C_V <= 13, 2 <= tau <= 15 deg, lambda <= 4;
 * outside, HYDRO_OUT_OF_RANGE with note set.  lambda >= 0, 0 < tau < 30 deg.
 * Chines dry (L_K - L_C would exceed 2 lambda b): L_K = 2 lambda b, which
 * joins the wet-chine formula continuously and reaches zero with lambda.
 */
int savitsky_attitude_at(const struct savitsky_hull *h, const struct savitsky_flow *f,
    double trim_rad, double lambda, struct savitsky_attitude *out);
/*
 * The same at a prepared trim, with the note left empty (status set as
 * ever): for solvers that evaluate many attitudes and report the note of
 * their answer only.
 */
int savitsky_attitude_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, struct savitsky_attitude *out);
/* savitsky_attitude_at, note and all, at a prepared trim (the answer's): the same bits. */
int savitsky_attitude_noted_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, struct savitsky_attitude *out);

/* lambda carrying load_n at trim (C_L,beta -> C_L0 -> lambda, both monotone). */
int savitsky_lambda_for_load(const struct savitsky_hull *h, const struct savitsky_flow *f,
    double trim_rad, double load_n, double *lambda);
int savitsky_lambda_for_load_at_trim(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double load_n, double *lambda);
/*
 * The same, each inversion started from the last answer held in *hint
 * (zeroed before the first call; updated on return) instead of its
 * bounds: for solvers that ask for nearby loads over and over (the AAMV
 * equilibrium's heave), it saves two pow() and half the Newton steps.
 * The answer is the same root to the inversions' stop (a step of 1e-8,
 * which leaves an error near 1e-16); hint only moves the start.
 */
struct savitsky_load_hint {
	double s, u;			/* sqrt(lambda), C_L0^0.2 of the last answer */
	/*
	 * The last answer and its trim, and its C_L0^0.6 (u^3, 0 where the
	 * deadrise extension or no deadrise gave C_L0 without it):
	 * savitsky_attitude_at_hint takes the deadrise term from it.
	 */
	double lambda, trim_rad, cl0_06;
	/*
	 * Set by savitsky_load_hint_prepare: the hull and flow it was prepared
	 * with passed the checks every call makes, so the hinted calls skip
	 * them (about 50 instructions a call, 44 calls a coupled point).  Valid
	 * only with that hull and flow, unchanged; 0 (a zeroed hint) checks.
	 */
	int checked;
	/*
	 * With checked, the flow's terms every call formed again, formed once
	 * by the same expressions: C_V = V / sqrt(g b), C_V^2, 5.21 C_V^2,
	 * 0.0055 / C_V^2, q = rho V^2 / 2, q b^2 and k = 0.0065 beta_deg.
	 */
	double cv, cv2, lp_c, lam_a, q_pa, qbb, k;
};
/*
 * A zeroed hint for solving with h and f, checked once (hint->checked);
 * HYDRO_EINVAL (and a zeroed hint that checks at every call) if they
 * fail the checks.
 */
int savitsky_load_hint_prepare(const struct savitsky_hull *h, const struct savitsky_flow *f,
    struct savitsky_load_hint *hint);
int savitsky_lambda_for_load_hinted(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double load_n, struct savitsky_load_hint *hint,
    double *lambda);
/*
 * savitsky_attitude_at_trim at the wetted length the last hinted
 * inversion gave (hint->lambda at hint->trim_rad, else exactly the plain
 * call): the deadrise correction's C_L0^0.6 is then the inversion's u^3,
 * which saves the pow() of the forward formula.  The two C_L0 (of the
 * inversion and formed again from lambda) agree to rounding, so the lift
 * agrees with the plain call's to about 1e-15 of it.
 */
int savitsky_attitude_at_hint(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda, const struct savitsky_load_hint *hint,
    struct savitsky_attitude *out);

/*
 * The keel's depth at the transom that savitsky_attitude_at_trim (and
 * _at_hint) give at lambda, the same bits, without the rest of the
 * attitude; no checks (where that call refuses its input, a value with no
 * meaning).
 */
double savitsky_keel_depth_at_trim(const struct savitsky_hull *h, const struct savitsky_trim *t,
    double lambda);

/*
 * A floor of the bottom's lift slope dL/dlambda (N per unit lambda) over
 * (0, lambda] at a prepared trim: dC_L0/dlambda = tau^1.1 (0.006
 * lambda^-0.5 + 0.01375 lambda^1.5 / C_V^2) at its least on the interval
 * (its minimum lies at lambda = 0.381 C_V), times the least slope of the
 * deadrise correction, 0.3 (0.7 above c_t, 0.3 at the extension's foot).
 * The lift grows with lambda at least this fast: what the AAMV equilibrium
 * weighs a wing's suction against.
 */
double savitsky_lift_slope_floor(const struct savitsky_hull *h, const struct savitsky_flow *f,
    const struct savitsky_trim *t, double lambda);

/*
 * Forces of the general case at one attitude with extra loads: the
 * vertical load Delta the water carries, horizontal drag dx_n acting
 * through the CG (aerodynamic drags, spray) and a bow-up moment m_up_nm
 * about the CG (aerodynamic).  Solves surge and heave exactly for N and T
 * (hydrodynamics.md section 4) and returns the pitch residual, bow-up +.
 */
struct savitsky_balance {
	double normal_n, thrust_n;
	double moment_nm;		/* sum of bow-up moments about the CG */
	double drag_n;			/* Delta tan tau + D_f / cos tau (horizontal) */
};
void savitsky_balance_at(const struct savitsky_hull *h, const struct savitsky_attitude *a,
    double load_n, double dx_n, double m_up_nm, struct savitsky_balance *out);
/* The same with t prepared at a's trim. */
void savitsky_balance_at_trim(const struct savitsky_hull *h, const struct savitsky_trim *t,
    const struct savitsky_attitude *a, double load_n, double dx_n, double m_up_nm,
    struct savitsky_balance *out);

struct savitsky_solution {
	struct savitsky_attitude att;
	struct savitsky_balance bal;
	int iterations;
	int status;
};

/*
 * Hull-only equilibrium trim for a load, Savitsky 1964 (simple or general
 * case), bracketing tau over [tau_lo, tau_hi] with GSL's Brent solver to
 * tol_rad.  HYDRO_EINVAL when the pitch residual does not change sign over
 * the bracket (no equilibrium there).
 */
int savitsky_solve(const struct savitsky_hull *h, const struct savitsky_flow *f, double load_n,
    double tau_lo_rad, double tau_hi_rad, double tol_rad, int max_iter,
    struct savitsky_solution *out);

/* ---- spray.c: whisker spray drag, Savitsky, DeLorme & Datla (2007) ---- */

struct spray_out {
	double alpha_rad, theta_rad;	/* stagnation line to keel; spray direction */
	double area_m2, re, cf, drag_n;
};
/*
 * Whisker-spray drag of a prismatic hull at trim tau (not part of the
 * force balance, only of R_T, paper eq. 21).  0 < tau < 30 deg,
 * 0 < beta < 45 deg.  C_f laminar (1.328/sqrt Re) below Re 1.5e6, else
 * 0.074/Re^0.2 - 4800/Re (which would go negative below Re =
 * (4800/0.074)^1.25 = 1.04e6, out of reach of the switch).
 */
int spray_whisker(double speed_mps, double beam_m, double deadrise_rad, double trim_rad,
    double density_kgpm3, double viscosity_m2ps, struct spray_out *out);
/* The same at a prepared trim (its tan tau, tan beta, cos beta): same bits. */
int spray_whisker_at_trim(double speed_mps, double beam_m, const struct savitsky_trim *t,
    double density_kgpm3, double viscosity_m2ps, struct spray_out *out);
/*
 * The spray's angles, of the trim and the deadrise alone (the stagnation
 * line's alpha, sin 2 alpha, cos theta): spray_whisker_on then gives
 * spray_whisker_at_trim's bits at any speed, beam and water, for a solver
 * that keeps them for trims it comes back to (the equilibrium's scan grid,
 * equilibrium.c).  t's tan beta and trim as spray_whisker_at_trim asks,
 * else HYDRO_EINVAL; spray_whisker_on reads t's cos beta, a deadrise's
 * whose angles a holds.
 */
struct spray_angles {
	double alpha_rad, s2a, cos_theta;
};
int spray_whisker_angles(const struct savitsky_trim *t, struct spray_angles *a);
int spray_whisker_on(const struct spray_angles *a, double speed_mps, double beam_m,
    const struct savitsky_trim *t, double density_kgpm3, double viscosity_m2ps,
    struct spray_out *out);

/* ---- scaling.c: Froude scaling and 2-D extrapolation ---- */

struct scaling_factors {
	double length, area, volume, speed, force, time;	/* ship / model ratios */
};
/* Geosim ratios at scale lambda_s (> 1 for a small model) and water densities. */
int scaling_factors_at(double scale, double density_ship_kgpm3, double density_model_kgpm3,
    struct scaling_factors *out);

struct scaling_extrap_in {
	double scale;			/* lambda_s */
	double speed_model_mps;		/* measured at */
	double r_model_n;		/* measured total resistance */
	double wetted_model_m2, length_model_m;
	double density_model_kgpm3, viscosity_model_m2ps;
	double density_ship_kgpm3, viscosity_ship_m2ps;
	enum friction_line line;
	double dcf;			/* roughness allowance of the ship */
	double ca;			/* correlation allowance */
};
struct scaling_extrap_out {
	double speed_ship_mps, re_model, re_ship;
	double ctm, cfm, cfs, cts;
	double r_ship_n;
};
/* 2-D (Froude) extrapolation, k = 0: C_TS = C_TM - C_FM + C_FS + dcf + ca. */
int scaling_extrapolate_2d(const struct scaling_extrap_in *in, struct scaling_extrap_out *out);

#endif
