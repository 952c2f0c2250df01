/*
 * wing.c - lift, drag and pitching moment coefficients of one rectangular
 * wing in ground effect (seed eqs. 10-13), by the seed's recipe or the
 * consistent variant (wing.h states both).
 *
 * The two methods share every piece but two: the consistent one scales
 * the 2-D channel lift by the side-edge factor F(AR) (the channel flow
 * loses pressure at the wing tips; the plain sum is about 20 % above
 * vortex-lattice results at AR 4, h/c 0.167) and uses McCormick's induced
 * drag factor, a standard one bounded by 0 and 1 at every height, where
 * the seed's constants match no published correlation.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model/wing.h"

#define ALPHA_MIN_RAD (-10.0 * M_PI / 180.0)
#define ALPHA_MAX_RAD (15.0 * M_PI / 180.0)

double
wing_lift_slope_helmbold(double a0, double ar)
{
	double k;

	if (!(a0 > 0.0) || !(ar > 0.0) || !isfinite(a0))
		return NAN;
	if (ar == INFINITY)
		return a0;
	k = a0 / (M_PI * ar);
	return a0 / (sqrt(1.0 + k * k) + k);
}

int
wing_aero_prepare(const struct section *s, double ar, double e, enum aero_method m,
    struct wing_aero *out)
{
	struct section_props p;

	if (s == NULL || out == NULL || !((ar >= 0.05 && ar <= 1e4) || ar == INFINITY) ||
	    !(e > 0.0 && e <= 1.5) ||
	    (m != AERO_METHOD_AMIRI2014 && m != AERO_METHOD_CONSISTENT))
		return -1;
	if (section_thin_airfoil(s, &p) != 0)
		return -1;
	if (groundeffect_gap_prepare(s, m == AERO_METHOD_CONSISTENT, &out->gap) != 0)
		return -1;
	out->props = p;
	out->aspect_ratio = ar;
	out->oswald_e = e;
	out->method = m;
	out->slope_per_rad = wing_lift_slope_helmbold(p.a0_per_rad, ar);
	out->side_factor = groundeffect_side_edge_factor(ar);
	out->has_table = 0;
	out->has_polar = 0;
	return 0;
}

int
wing_aero_set_polar(struct wing_aero *w, const struct section_polar *p)
{
	struct section_props props;

	if (w == NULL || p == NULL)
		return -1;
	props = w->props;
	if (section_polar_props(p, &props) != 0)
		return -1;
	w->props = props;
	w->slope_per_rad = wing_lift_slope_helmbold(props.a0_per_rad, w->aspect_ratio);
	w->polar = *p;
	w->has_polar = 1;
	return 0;
}

int
wing_aero_build_table(struct wing_aero *w)
{
	if (w == NULL || groundeffect_table_build(&w->gap, &w->table) != 0)
		return -1;
	w->has_table = 1;
	return 0;
}

int
wing_profile_at(const struct wing_aero *w, double reynolds, struct wing_profile *out)
{
	int rc;

	if (w == NULL || out == NULL || !(reynolds > 0.0) || !isfinite(reynolds))
		return AERO_EINVAL;
	if (w->has_polar) {
		out->reynolds = reynolds;
		out->cd0 = NAN;
		out->status = AERO_OK;
		return AERO_OK;
	}
	if ((rc = section_profile_drag(w->props.thickness, reynolds, &out->cd0)) == AERO_EINVAL)
		return AERO_EINVAL;
	out->reynolds = reynolds;
	out->status = rc;
	return AERO_OK;
}

static int coeffs_eval(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, const struct wing_profile *pd, const double *trig,
    const struct wing_channel_pre *pre, struct wing_coeffs *out);

int
wing_coeffs_eval(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, struct wing_coeffs *out)
{
	return coeffs_eval(w, in, ws, NULL, NULL, NULL, out);
}

int
wing_coeffs_eval_profile(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, struct wing_coeffs *out)
{
	return coeffs_eval(w, in, NULL, pd, NULL, NULL, out);
}

int
wing_coeffs_eval_trig(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, double sin_geom, double cos_geom, struct wing_coeffs *out)
{
	const double trig[2] = { sin_geom, cos_geom };

	return coeffs_eval(w, in, NULL, pd, trig, NULL, out);
}

/* The key a prepared channel is read for: its inputs' bits (-0 is not +0, a NaN never matches). */
static void
pre_key(const struct wing_input *in, double sin_geom, double cos_geom, double key[4])
{
	key[0] = in->h_over_c;
	key[1] = in->alpha_geom_rad;
	key[2] = sin_geom;
	key[3] = cos_geom;
}

static inline int channel_at(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, const double *trig, struct groundeffect_channel *ch)
    __attribute__((always_inline));
static double sigma_at(const struct wing_aero *w, const struct groundeffect_channel *ch, double sn);

int
wing_channel_prepare(const struct wing_aero *w, const struct wing_input *in, double sin_geom,
    double cos_geom, struct wing_channel_pre *out)
{
	const double trig[2] = { sin_geom, cos_geom };
	struct wing_channel_pre p;

	if (w == NULL || in == NULL || out == NULL)
		return AERO_EINVAL;
	memset(&p, 0, sizeof p);
	if (!isfinite(in->alpha_geom_rad) || isnan(in->h_over_c) ||
	    (p.status = channel_at(w, in, NULL, trig, &p.ch)) == AERO_EINVAL) {
		out->ok = 0;
		return AERO_EINVAL;
	}
	pre_key(in, sin_geom, cos_geom, p.key);
	p.sigma = sigma_at(w, &p.ch, sin_geom);
	p.ok = 1;
	*out = p;
	return AERO_OK;
}

int
wing_coeffs_eval_pre(const struct wing_aero *w, const struct wing_input *in,
    const struct wing_profile *pd, double sin_geom, double cos_geom,
    const struct wing_channel_pre *pre, struct wing_coeffs *out)
{
	const double trig[2] = { sin_geom, cos_geom };
	double key[4];

	if (pre != NULL && pre->ok && in != NULL) {
		pre_key(in, sin_geom, cos_geom, key);
		if (memcmp(key, pre->key, sizeof key) != 0)
			pre = NULL;
	} else {
		pre = NULL;
	}
	return coeffs_eval(w, in, NULL, pd, trig, pre, out);
}

int
wing_suction_possible_trig(const struct wing_aero *w, const struct wing_input *in,
    double sin_geom, double cos_geom)
{
	/* the table's own test is not this one: unknown, for the caller to call in full */
	if (w == NULL || in == NULL || w->has_table)
		return -1;
	return groundeffect_gap_suction_possible_trig(&w->gap, in->h_over_c, in->alpha_geom_rad,
	    sin_geom, cos_geom);
}

int
wing_suction_slope_bound_trig(const struct wing_aero *w, const struct wing_input *in,
    double sin_geom, double cos_geom, double *dcl_dh_max)
{
	int rc;

	*dcl_dh_max = 0.0;
	if (w == NULL || in == NULL || w->has_table)
		return -1;
	rc = groundeffect_gap_suction_slope_bound_trig(&w->gap, in->h_over_c, in->alpha_geom_rad,
	    sin_geom, cos_geom, dcl_dh_max);
	/* coeffs_eval's dcl_dh is k times the channel's: a bound only for k >= 0 */
	if (rc == 1 && w->method == AERO_METHOD_CONSISTENT && *dcl_dh_max != INFINITY) {
		if (!(w->side_factor >= 0.0))
			return -1;
		*dcl_dh_max *= w->side_factor;
	}
	return rc;
}

/*
 * The channel's sum for coeffs_eval: the workspace's quadrature, the
 * table, or the exact sum.  Inlined: a call of its own was 15
 * instructions a wing call.
 */
static inline int
channel_at(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, const double *trig, struct groundeffect_channel *ch)
{
	if (ws != NULL)
		return groundeffect_channel_quad(&w->gap, in->h_over_c, in->alpha_geom_rad, 1e-11,
		    1e-11, ws, ch);
	if (w->has_table)
		return groundeffect_table_eval(&w->table, &w->gap, in->h_over_c, in->alpha_geom_rad, ch);
	if (trig != NULL)
		return groundeffect_channel_eval_trig(&w->gap, in->h_over_c, in->alpha_geom_rad,
		    trig[0], trig[1], ch);
	return groundeffect_channel_eval(&w->gap, in->h_over_c, in->alpha_geom_rad, ch);
}

/*
 * The induced-drag factor at the channel's clearance.  The height it is
 * taken at, amiri2014: the trailing edge's, as the seed's eq. 13 takes the
 * h-bar of its gap.  consistent: McCormick's factor (Aerodynamics,
 * Aeronautics and Flight Mechanics, 1979) is a lifting-line result, a
 * horseshoe vortex and its image, with h the height of the bound vortex,
 * which lies on the quarter chord (Phillips & Hunsaker 2013 define h so,
 * coordinates "relative to the quarter chord midspan"): on the chord line
 * 3/4 c ahead of the trailing edge, h_qc = h_TE + 0.75 c sin(alpha_geom).
 * At 14 deg and h_TE/c 0.068 that is 0.249 c: sigma 0.499, not 0.069.
 */
static double
sigma_at(const struct wing_aero *w, const struct groundeffect_channel *ch, double sn)
{
	double hb = (w->method == AERO_METHOD_CONSISTENT ? ch->h_over_c + 0.75 * sn : ch->h_over_c) /
	    w->aspect_ratio;

	if (w->aspect_ratio == INFINITY)
		return 1.0;	/* the 2-D section: no induced drag to reduce (cdi 0) */
	return w->method == AERO_METHOD_CONSISTENT ? groundeffect_sigma_mccormick(hb, NULL) :
	    groundeffect_sigma_seed(hb, NULL);
}

/* pre: the channel and sigma formed for this input (wing_coeffs_eval_pre has checked), or NULL */
static int
coeffs_eval(const struct wing_aero *w, const struct wing_input *in,
    struct groundeffect_workspace *ws, const struct wing_profile *pd, const double *trig,
    const struct wing_channel_pre *pre, struct wing_coeffs *out)
{
	struct groundeffect_channel ch;
	double k, sigma, cl, sn, cs, cd0 = 0.0;
	int st, rc, status = AERO_OK;
	unsigned range = 0;

	if (w == NULL || in == NULL || out == NULL || !isfinite(in->alpha_eff_rad) ||
	    !isfinite(in->alpha_geom_rad) || isnan(in->h_over_c) || !(in->reynolds > 0.0) ||
	    !isfinite(in->reynolds))
		return AERO_EINVAL;
	if (pre != NULL) {
		ch = pre->ch;
		st = pre->status;
	} else {
		st = channel_at(w, in, ws, trig, &ch);
	}
	if (st == AERO_EINVAL)
		return AERO_EINVAL;
	if (st == AERO_OUT_OF_RANGE) {
		status = AERO_OUT_OF_RANGE;
		range |= AERO_RANGE_GAP;
	}
	if (w->has_polar) {
		rc = section_polar_cd(&w->polar, in->alpha_eff_rad, &cd0);
	} else if (pd != NULL && pd->reynolds == in->reynolds) {
		cd0 = pd->cd0;
		rc = pd->status;
	} else {
		rc = section_profile_drag(w->props.thickness, in->reynolds, &cd0);
	}
	if (rc == AERO_EINVAL)
		return AERO_EINVAL;
	if (rc == AERO_OUT_OF_RANGE) {
		status = AERO_OUT_OF_RANGE;
		range |= w->has_polar ? AERO_RANGE_POLAR : AERO_RANGE_RE;
	}
	if (in->alpha_eff_rad < ALPHA_MIN_RAD || in->alpha_eff_rad > ALPHA_MAX_RAD) {
		status = AERO_OUT_OF_RANGE;
		range |= AERO_RANGE_ALPHA;
	}

	sn = trig != NULL ? trig[0] : sin(in->alpha_geom_rad);
	cs = trig != NULL ? trig[1] : cos(in->alpha_geom_rad);
	/*
	 * The channel model's gap flow speeds up to V h(0)/h_min where the gap
	 * narrows ahead of the trailing edge and is assumed to recover all of
	 * that in the diffuser behind it (Cp_min = 1 - (h(0)/h_min)^2).  Past
	 * an area ratio of 2 (ideal recovery 0.75) real straight 2-D diffusers
	 * stall and recover 0.6-0.7 at best (Reneau, Johnston & Kline, J. Basic
	 * Eng. 89, 1967), so there the values (C_L -27 at -8 deg, h/c 0.167,
	 * NACA 4412) are the model's, not the flow's.
	 */
	if (isfinite(ch.h_over_c) && !ch.clamped) {
		double h0 = ch.h_over_c - w->gap.e[0] / cs;

		if (ch.converging && h0 > WING_DIFFUSER_RATIO_MAX * ch.hmin_over_c) {
			status = AERO_OUT_OF_RANGE;
			range |= AERO_RANGE_DIFFUSER;
		}
	}
	if (ch.quad_rounded) {
		status = AERO_OUT_OF_RANGE;
		range |= AERO_RANGE_QUAD;
	}

	k = w->method == AERO_METHOD_CONSISTENT ? w->side_factor : 1.0;
	sigma = pre != NULL ? pre->sigma : sigma_at(w, &ch, sn);
	out->cl_inf = w->slope_per_rad * (in->alpha_eff_rad - w->props.alpha_l0_rad);
	out->cl_channel = k * ch.cl;
	out->cm_channel = k * ch.cm_qc;
	out->dcl_dh = k * ch.dcl_dh;
	cl = out->cl_inf + out->cl_channel;
	out->cl = cl;
	out->sigma = sigma;
	out->cdi = w->aspect_ratio == INFINITY ? 0.0 :
	    sigma * cl * cl / (w->oswald_e * M_PI * w->aspect_ratio);
	out->cd0 = cd0;
	out->cd = cd0 + out->cdi;
	out->cm = w->props.cm_ac + out->cm_channel;
	out->h_over_c = ch.h_over_c;
	out->clamped = ch.clamped;
	out->hmin_over_c = ch.hmin_over_c;
	out->converging = ch.converging;
	out->status = status;
	out->range = range;
	return status;
}
