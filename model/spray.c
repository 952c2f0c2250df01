/*
 * spray.c - whisker-spray drag of a prismatic planing hull, after
 * Savitsky, DeLorme & Datla (2007), "Inclusion of whisker spray drag in
 * performance prediction method for high-speed planing hulls", Marine
 * Technology 44(1).  The paper's eq. 21 adds it to the planing resistance;
 * it acts through the CG and takes no part in the lift or pitch balance.
 *
 * The spray root leaves the stagnation line at alpha to the keel (plan
 * view); the spray sheet runs forward of the chine over an area
 * dlambda_ws b^2 and rubs the hull with the friction of a plate of length
 * (b/4)/(sin 2 alpha cos beta).  The direction theta = 2 alpha / cos beta
 * follows hydrodynamics.md section 5 (the least certain item of the
 * recipe: it sets how much of the sheet faces the hull).
 */
#include <math.h>
#include <stddef.h>

#include "model/hydro.h"

/*
 * cb = cos beta, tt = tan tau, tb = tan beta: the formula's angles, of the
 * trim and the deadrise alone (spray_whisker_angles: a solver that comes
 * back to a trim at another speed keeps them).
 */
static void
angles_at(double cb, double tt, double tb, struct spray_angles *a)
{
	a->alpha_rad = atan(M_PI * tt / (2.0 * tb));
	a->s2a = sin(2.0 * a->alpha_rad);
	a->cos_theta = cos(2.0 * a->alpha_rad / cb);
}

/* The formula on its angles. */
static void
spray_at(const struct spray_angles *a, double speed_mps, double beam_m, double cb,
    double density_kgpm3, double viscosity_m2ps, struct spray_out *out)
{
	struct spray_out o;
	double s2a = a->s2a;

	o.alpha_rad = a->alpha_rad;
	o.theta_rad = 2.0 * o.alpha_rad / cb;
	o.area_m2 = a->cos_theta / (4.0 * s2a * cb) * beam_m * beam_m;
	if (o.area_m2 < 0)
		o.area_m2 = 0;		/* sheet turned away from the hull */
	o.re = speed_mps * (0.25 * beam_m) / (s2a * cb) / viscosity_m2ps;
	/*
	 * Laminar below 1.5e6, else the transitional ITTC form; that one goes
	 * negative below Re = (4800/0.074)^1.25 = 1.04e6, which the switch
	 * keeps out of reach (at 1.5e6 it gives 0.001105 against the laminar
	 * 0.001084: a 2 % step).
	 */
	if (o.re < 1.5e6)
		o.cf = 1.328 / sqrt(o.re);
	else
		o.cf = 0.074 / pow(o.re, 0.2) - 4800.0 / o.re;
	o.drag_n = 0.5 * density_kgpm3 * speed_mps * speed_mps * o.area_m2 * o.cf;
	*out = o;
}

static int
flow_bad(double speed_mps, double beam_m, double density_kgpm3, double viscosity_m2ps)
{
	return !(speed_mps > 0) || !isfinite(speed_mps) || !(beam_m > 0) ||
	    !(density_kgpm3 > 0) || !(viscosity_m2ps > 0);
}

int
spray_whisker(double speed_mps, double beam_m, double deadrise_rad, double trim_rad,
    double density_kgpm3, double viscosity_m2ps, struct spray_out *out)
{
	struct spray_angles a;
	double cb;

	if (out == NULL || flow_bad(speed_mps, beam_m, density_kgpm3, viscosity_m2ps) ||
	    !(deadrise_rad > 0 && deadrise_rad < M_PI / 4) ||
	    !(trim_rad > 0 && trim_rad < M_PI / 6))
		return HYDRO_EINVAL;
	/* tan tau as the prepared trim has it (savitsky.c), so both give the same bits */
	cb = cos(deadrise_rad);
	angles_at(cb, sin(trim_rad) / cos(trim_rad), tan(deadrise_rad), &a);
	spray_at(&a, speed_mps, beam_m, cb, density_kgpm3, viscosity_m2ps, out);
	return HYDRO_OK;
}

int
spray_whisker_angles(const struct savitsky_trim *t, struct spray_angles *a)
{
	/* tan beta in (0, 1): beta in (0, 45 deg), as spray_whisker asks */
	if (a == NULL || t == NULL || !(t->tan_beta > 0 && t->tan_beta < 1) ||
	    !(t->trim_rad > 0 && t->trim_rad < M_PI / 6))
		return HYDRO_EINVAL;
	angles_at(t->cos_beta, t->tan_t, t->tan_beta, a);
	return HYDRO_OK;
}

int
spray_whisker_on(const struct spray_angles *a, double speed_mps, double beam_m,
    const struct savitsky_trim *t, double density_kgpm3, double viscosity_m2ps,
    struct spray_out *out)
{
	if (out == NULL || a == NULL || t == NULL ||
	    flow_bad(speed_mps, beam_m, density_kgpm3, viscosity_m2ps))
		return HYDRO_EINVAL;
	spray_at(a, speed_mps, beam_m, t->cos_beta, density_kgpm3, viscosity_m2ps, out);
	return HYDRO_OK;
}

int
spray_whisker_at_trim(double speed_mps, double beam_m, const struct savitsky_trim *t,
    double density_kgpm3, double viscosity_m2ps, struct spray_out *out)
{
	struct spray_angles a;

	if (out == NULL || flow_bad(speed_mps, beam_m, density_kgpm3, viscosity_m2ps) ||
	    spray_whisker_angles(t, &a) != HYDRO_OK)
		return HYDRO_EINVAL;
	spray_at(&a, speed_mps, beam_m, t->cos_beta, density_kgpm3, viscosity_m2ps, out);
	return HYDRO_OK;
}
