/*
 * calib_conv.c - the board converter: raw counts -> volts, and the whole
 * per-channel chain (counts -> volts -> engineering value -> minus zero).
 *
 * A board either has a soft calibration (comedi's calibration file gives
 * a polynomial in (raw - origin), comedi_get_softcal_converter) or only
 * its range table (the linear map min + raw (max - min) / maxdata, which
 * is what comedi_to_phys does).  The converter is stored with every
 * channel of every run as text ("linear" or "poly:ORIGIN:c0,c1,..."), so
 * a stored run converts the same on any machine, with or without the
 * board or its calibration file.  Unlike comedi_to_phys, the edges of the
 * range convert to their volts rather than NaN: clipping is the
 * acquisition's business (it records it as an event), not the converter's.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <comedilib.h>

#include "calib/calib.h"
#include "common/util.h"

void
calib_conv_linear(struct calib_conv *c, double range_min, double range_max, uint32_t maxdata)
{
	memset(c, 0, sizeof *c);
	c->kind = CALIB_CONV_LINEAR;
	c->range_min = range_min;
	c->range_max = range_max;
	c->maxdata = maxdata;
	c->order = 1;
}

double
calib_conv_to_volts(const struct calib_conv *c, double raw)
{
	if (c->kind == CALIB_CONV_POLY)
		return calib_poly_eval(c->coef, c->order, raw - c->origin);
	if (c->maxdata == 0)
		return NAN;
	return c->range_min + raw * (c->range_max - c->range_min) / (double)c->maxdata;
}

struct conv_root {
	const struct calib_conv *c;
	double volts;
};

static double
conv_root_fn(double x, void *p)
{
	const struct conv_root *r = p;

	return calib_conv_to_volts(r->c, x) - r->volts;
}

/*
 * Brent's method on [lo, hi]; -1 when f does not change sign there (the
 * converter is not invertible on that interval for this value).  The
 * interval converges on relative width alone (no absolute floor: counts
 * span 0 to maxdata).
 */
static int
brent(double (*fn)(double, void *), void *arg, double lo, double hi, double *x)
{
	double flo = fn(lo, arg), fhi = fn(hi, arg);

	if (!isfinite(flo) || !isfinite(fhi))
		return -1;
	if (flo == 0.0) {
		*x = lo;
		return 0;
	}
	if (fhi == 0.0) {
		*x = hi;
		return 0;
	}
	if ((flo < 0) == (fhi < 0))
		return -1;
	return calib_root_brent(fn, arg, lo, hi, 0.0, x);
}

int
calib_conv_volts_to_counts(const struct calib_conv *c, double volts, double *counts)
{
	struct conv_root r = { c, volts };
	double span = (double)c->maxdata;

	if (!isfinite(volts) || c->maxdata == 0)
		return -1;
	if (c->kind == CALIB_CONV_LINEAR) {
		if (c->range_max == c->range_min)
			return -1;
		*counts = (volts - c->range_min) * (double)c->maxdata / (c->range_max - c->range_min);
		return 0;
	}
	/* A little beyond the counts so the range edges still invert. */
	return brent(conv_root_fn, &r, -0.01 * span, 1.01 * span, counts);
}

uint32_t
calib_conv_from_volts(const struct calib_conv *c, double volts)
{
	double x;

	if (isnan(volts))
		return 0;
	if (calib_conv_volts_to_counts(c, volts, &x) != 0) {
		/* Outside what the polynomial reaches: the nearer end. */
		double v0 = calib_conv_to_volts(c, 0.0);
		double v1 = calib_conv_to_volts(c, (double)c->maxdata);

		return fabs(volts - v0) <= fabs(volts - v1) ? 0 : c->maxdata;
	}
	if (!(x > 0.0))
		return 0;
	if (x >= (double)c->maxdata)
		return c->maxdata;
	return (uint32_t)lround(x);
}

int
calib_conv_format(const struct calib_conv *c, char *buf, size_t len)
{
	size_t off;
	int i, n;

	if (c->kind == CALIB_CONV_LINEAR) {
		n = snprintf(buf, len, "linear");
		return n < 0 || (size_t)n >= len ? -1 : 0;
	}
	if (c->order < 0 || c->order > CALIB_CONV_MAX_ORDER)
		return -1;
	n = snprintf(buf, len, "poly:%.17g:", c->origin);
	if (n < 0 || (size_t)n >= len)
		return -1;
	off = (size_t)n;
	for (i = 0; i <= c->order; i++) {
		n = snprintf(buf + off, len - off, "%s%.17g", i ? "," : "", c->coef[i]);
		if (n < 0 || (size_t)n >= len - off)
			return -1;
		off += (size_t)n;
	}
	return 0;
}

int
calib_conv_parse(struct calib_conv *c, const char *text, double range_min,
    double range_max, uint32_t maxdata, struct util_err *err)
{
	struct calib_conv t;
	char buf[512], *p, *q, *next;
	int n = 0;

	calib_conv_linear(&t, range_min, range_max, maxdata);
	if (text == NULL)
		return util_err_set(err, NULL, 0, "converter", "missing");
	if (strcmp(text, "linear") == 0) {
		if (maxdata == 0 || !(range_max > range_min))
			return util_err_set(err, NULL, 0, "converter",
			    "linear converter needs range_max > range_min and maxdata > 0");
		*c = t;
		return 0;
	}
	if (strncmp(text, "poly:", 5) != 0 || strlen(text) >= sizeof buf)
		return util_err_set(err, NULL, 0, "converter",
		    "expected 'linear' or 'poly:ORIGIN:c0,c1,...', got '%.60s'", text);
	strcpy(buf, text + 5);
	if ((q = strchr(buf, ':')) == NULL)
		return util_err_set(err, NULL, 0, "converter", "poly: no ':' after the origin");
	*q++ = '\0';
	if (util_parse_double(buf, &t.origin) != 0)
		return util_err_set(err, NULL, 0, "converter", "poly: bad origin '%s'", buf);
	/*
	 * Split by hand: strtok_r merges ",," and drops a trailing ',', so a
	 * lost middle coefficient would shift the rest to higher powers with
	 * no error; every field must hold a number.
	 */
	if (*q == '\0')
		return util_err_set(err, NULL, 0, "converter", "poly: no coefficients");
	for (p = q; p != NULL; p = next) {
		if ((next = strchr(p, ',')) != NULL)
			*next++ = '\0';
		if (n > CALIB_CONV_MAX_ORDER)
			return util_err_set(err, NULL, 0, "converter",
			    "poly: more than %d coefficients", CALIB_CONV_MAX_ORDER + 1);
		if (*p == '\0' || strspn(p, " \t") == strlen(p))
			return util_err_set(err, NULL, 0, "converter",
			    "poly: coefficient %d is empty (',,', or a ',' at an end)", n);
		if (util_parse_double(p, &t.coef[n]) != 0)
			return util_err_set(err, NULL, 0, "converter",
			    "poly: coefficient %d is not a number: '%s'", n, p);
		n++;
	}
	t.kind = CALIB_CONV_POLY;
	t.order = n - 1;
	*c = t;
	return 0;
}

int
calib_conv_from_comedi_file(struct calib_conv *c, const char *path, unsigned subdevice,
    unsigned channel, unsigned range, double range_min, double range_max, uint32_t maxdata,
    struct util_err *err)
{
	comedi_calibration_t *cal;
	comedi_polynomial_t poly;
	struct calib_conv t;
	unsigned i;
	int rc = -1;

	/* comedilib prints its parse errors on stderr; ours names the file. */
	if ((cal = comedi_parse_calibration_file(path)) == NULL)
		return util_err_set(err, path, 0, NULL,
		    "not a comedi calibration file (comedi_parse_calibration_file failed)");
	memset(&poly, 0, sizeof poly);
	if (comedi_get_softcal_converter(subdevice, channel, range, COMEDI_TO_PHYSICAL,
	    cal, &poly) != 0) {
		util_err_set(err, path, 0, NULL,
		    "no soft calibration for subdevice %u channel %u range %u",
		    subdevice, channel, range);
		goto out;
	}
	if (poly.order >= COMEDI_MAX_NUM_POLYNOMIAL_COEFFICIENTS ||
	    (int)poly.order > CALIB_CONV_MAX_ORDER) {
		util_err_set(err, path, 0, NULL, "polynomial order %u too high", poly.order);
		goto out;
	}
	calib_conv_linear(&t, range_min, range_max, maxdata);
	t.kind = CALIB_CONV_POLY;
	t.order = (int)poly.order;
	t.origin = poly.expansion_origin;
	for (i = 0; i <= poly.order; i++)
		t.coef[i] = poly.coefficients[i];
	*c = t;
	rc = 0;
out:
	comedi_cleanup_calibration(cal);
	return rc;
}

/* ---- the chain ---- */

int
calib_speed_near_nominal(double speed_mps, double nominal_mps)
{
	return speed_mps >= 0.95 * nominal_mps && speed_mps <= 1.05 * nominal_mps;
}

/*
 * kgf by standard gravity g_n = 9.80665 m/s^2 (CGPM 1901); lbf =
 * 0.45359237 kg g_n = 4.4482216152605 N; kn = 1852 m / 3600 s; t/C =
 * T/K - 273.15 and t/C = (t/F - 32) 5/9 (NIST SP 811, B.8 and 4.2.1.1).
 * origin, the unit's reading at 0 inside, is 0 but for K and F.  Heave
 * is a length, inside in m (the response table's heave_m): a record in mm
 * or cm, the usual units of a heave potentiometer, had the sim's m figure
 * given to it as it was, 1000 or 100 times too small.
 */
static const struct unit_conv {
	const char *quantity, *unit, *inside;
	double factor, origin;
} unit_convs[] = {
	{ "drag", "N", "N", 1.0, 0.0 },
	{ "drag", "kgf", "N", 9.80665, 0.0 },
	{ "drag", "lbf", "N", 4.4482216152605, 0.0 },
	{ "speed", "m/s", "m/s", 1.0, 0.0 },
	{ "speed", "km/h", "m/s", 1.0 / 3.6, 0.0 },
	{ "speed", "kn", "m/s", 1852.0 / 3600.0, 0.0 },
	{ "speed", "cm/s", "m/s", 0.01, 0.0 },
	{ "speed", "mm/s", "m/s", 0.001, 0.0 },
	{ "trim", "deg", "deg", 1.0, 0.0 },
	{ "trim", "rad", "deg", 180.0 / 3.14159265358979323846, 0.0 },
	{ "temperature", "C", "C", 1.0, 0.0 },
	{ "temperature", "degC", "C", 1.0, 0.0 },
	{ "temperature", "deg C", "C", 1.0, 0.0 },
	{ "temperature", "\xc2\xb0" "C", "C", 1.0, 0.0 },
	{ "temperature", "K", "C", 1.0, 273.15 },
	{ "temperature", "degF", "C", 5.0 / 9.0, 32.0 },
	{ "temperature", "deg F", "C", 5.0 / 9.0, 32.0 },
	{ "temperature", "F", "C", 5.0 / 9.0, 32.0 },
	{ "temperature", "\xc2\xb0" "F", "C", 5.0 / 9.0, 32.0 },
	{ "heave", "m", "m", 1.0, 0.0 },
	{ "heave", "cm", "m", 0.01, 0.0 },
	{ "heave", "mm", "m", 0.001, 0.0 },
};

int
calib_unit_to_inside(const char *q, const char *unit, double *factor, double *origin,
    const char **inside)
{
	static const char *const qs[] = { "drag", "speed", "trim", "temperature", "heave" };
	size_t i;

	*factor = 1.0;
	*origin = 0.0;
	*inside = unit;
	for (i = 0; unit != NULL && i < sizeof unit_convs / sizeof unit_convs[0]; i++)
		if (strcmp(unit_convs[i].quantity, q) == 0 && strcmp(unit_convs[i].unit, unit) == 0) {
			*factor = unit_convs[i].factor;
			*origin = unit_convs[i].origin;
			*inside = unit_convs[i].inside;
			return 0;
		}
	for (i = 0; i < sizeof qs / sizeof qs[0]; i++)
		if (strcmp(qs[i], q) == 0)
			return -1;
	return 1;
}

double
calib_speed_unit_mps(const char *unit)
{
	double factor, origin;
	const char *inside;

	return calib_unit_to_inside("speed", unit, &factor, &origin, &inside) == 0 ? factor : NAN;
}

double
calib_chain_reading_volts(const struct calib_chain *ch, double volts)
{
	double counts;

	if (ch->cal == NULL)
		return volts;
	if (calib_input_kind(ch->cal) == CALIB_INPUT_COUNTS) {
		if (calib_conv_volts_to_counts(&ch->conv, volts, &counts) != 0)
			return NAN;
		return calib_apply(ch->cal, counts);
	}
	return calib_apply(ch->cal, volts);
}

double
calib_chain_reading(const struct calib_chain *ch, double raw)
{
	if (ch->cal == NULL)
		return calib_conv_to_volts(&ch->conv, raw);
	if (calib_input_kind(ch->cal) == CALIB_INPUT_COUNTS)
		return calib_apply(ch->cal, raw);
	return calib_apply(ch->cal, calib_conv_to_volts(&ch->conv, raw));
}

void
calib_chain_init(struct calib_chain *ch, const struct calib_conv *conv,
    const struct calib *cal, int has_zero, double zero_volts)
{
	memset(ch, 0, sizeof *ch);
	ch->conv = *conv;
	ch->cal = cal;
	ch->has_zero = has_zero && !isnan(zero_volts);
	ch->zero_volts = ch->has_zero ? zero_volts : 0.0;
	ch->zero_value = ch->has_zero ? calib_chain_reading_volts(ch, zero_volts) : 0.0;
}

double
calib_chain_value(const struct calib_chain *ch, double raw)
{
	return calib_chain_reading(ch, raw) - ch->zero_value;
}
