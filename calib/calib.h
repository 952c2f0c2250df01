/*
 * calib.h - CONTRACT for instrument calibrations and the raw-count
 * conversion chain (issue 6 owns and may extend this header; the
 * acquisition and report modules rely on the calls below).
 *
 * Chain: raw counts --(board converter)--> volts --(instrument
 * calibration)--> engineering units (SI, or degrees for trim at the edges)
 * --(minus the run's at-rest zero)--> value.
 *
 * Calibration records are plain-text files calib/ID.cal (format in README
 * "Calibrations", "Record format"); the full text is copied into the database with
 * every run that uses it.
 *
 * A record's model is a polynomial in its input x (volts, or raw counts
 * when the record says input = counts):
 *     value = c0 + c1 x + ... + cN x^N        (order N = 1: offset, slope)
 * fitted with the applied load/angle/speed as the dependent variable, so
 * residuals, maximum error and hysteresis are all in engineering units.
 */
#ifndef TOWTANK_CALIB_H
#define TOWTANK_CALIB_H

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

struct util_err;

/* ---- board converter: raw counts -> volts ---- */

#define CALIB_CONV_MAX_ORDER 7

/*
 * Either the range's linear map (kind LINEAR: volts = min + raw (max-min)/maxdata)
 * or comedi's softcal polynomial (kind POLY: volts = sum c_i (raw - origin)^i),
 * as comedi_get_softcal_converter() gives it.
 */
struct calib_conv {
	enum { CALIB_CONV_LINEAR = 0, CALIB_CONV_POLY = 1 } kind;
	double range_min, range_max;	/* volts */
	uint32_t maxdata;
	int order;			/* POLY */
	double origin;			/* POLY */
	double coef[CALIB_CONV_MAX_ORDER + 1];
};

void calib_conv_linear(struct calib_conv *c, double range_min, double range_max, uint32_t maxdata);
double calib_conv_to_volts(const struct calib_conv *c, double raw);
/* Inverse (for the sim source): nearest raw count, clipped to 0..maxdata (NaN gives 0). */
uint32_t calib_conv_from_volts(const struct calib_conv *c, double volts);
/* Text form stored in channels.converter: "linear" or "poly:ORIGIN:c0,c1,...". */
int calib_conv_format(const struct calib_conv *c, char *buf, size_t len);
int calib_conv_parse(struct calib_conv *c, const char *text, double range_min,
    double range_max, uint32_t maxdata, struct util_err *err);

/* ---- instrument calibration: volts -> engineering units ---- */

struct calib;	/* opaque, immutable once loaded */

/* Parse a record; label names it in errors.  Caller frees. */
struct calib *calib_parse(const char *text, const char *label, struct util_err *err);
struct calib *calib_load(const char *path, struct util_err *err);
/* Load DIR/ID.cal. */
struct calib *calib_find(const char *dir, const char *id, struct util_err *err);
/* calib_id_ok's rule as the commands say it when they refuse an id */
#define CALIB_ID_RULE "letters, digits, '.', '_', '-', not beginning with '.'; at most 63"
/* 1 when ID can name a record: letters, digits, '.', '_', '-', no leading '.', at most 63. */
int calib_id_ok(const char *id);
void calib_free(struct calib *c);

const char *calib_id(const struct calib *c);
const char *calib_quantity(const struct calib *c);
const char *calib_unit(const struct calib *c);
const char *calib_text(const struct calib *c);	/* the record as stored */
/* ISO date of the calibration, for the age warning. */
const char *calib_date(const struct calib *c);
/*
 * "YYYY-MM-DD" (a real calendar day, 1970 or later) -> seconds since the
 * epoch at 00:00 UTC; 0, or -1 with *t_s untouched.  Every date a record
 * carries passes through here, also the ones tank calib fit is given.
 */
int calib_date_parse(const char *s, double *t_s);

/*
 * coef[0] + coef[1] x + ... + coef[order] x^order, by Horner from the top
 * coefficient: the one evaluation a record (calib_apply), a board's soft
 * calibration (calib_conv_to_volts) and a fit's residuals share, so that
 * the three round alike.  Inline here: calib_conv_to_volts calls it for
 * every sample of a softcal channel tankd sums (zero runs, the speed
 * channel), where the static copy it replaced was inlined; an out-of-line
 * call in another file cost 5 more instructions a sample (37 against 32,
 * an order-3 converter, callgrind).
 */
static inline double
calib_poly_eval(const double *coef, int order, double x)
{
	double v = 0.0;
	int i;

	for (i = order; i >= 0; i--)
		v = v * x + coef[i];
	return v;
}

/*
 * A root of fn on [lo, hi], whose ends the caller has found of opposite
 * signs: GSL's Brent solver, at most 200 iterations, until the bracket
 * passes gsl_root_test_interval at epsabs and a relative 1e-14.  0 with
 * *x set, or -1 (*x untouched).  The one solver a record's inverse
 * (calib_invert) and a converter's (calib_conv_volts_to_counts) share;
 * each checks its own ends.
 */
int calib_root_brent(double (*fn)(double, void *), void *arg, double lo, double hi,
    double epsabs, double *x);
/* Engineering value of an input (volts or counts, as the record says). */
double calib_apply(const struct calib *c, double input);
/*
 * Inverse, for the sim source.  0: value inside the valid range, *input
 * set.  1: value outside the valid range but the model still inverts
 * within half a span beyond the fitted inputs (extrapolated; *input set,
 * so a simulator can produce the out-of-range reading a real instrument
 * would).  -1: no inverse (*input untouched).
 */
int calib_invert(const struct calib *c, double value, double *input);
/* Standard uncertainty of one reading contributed by the calibration (type B), engineering units. */
double calib_u_b(const struct calib *c);
/*
 * Standard uncertainty the calibration contributes to one zero-subtracted
 * value f(x) - f(x0) (x the input of the reading, x0 that of the zero,
 * both volts or counts as the record says), engineering units:
 * sqrt(s^2 + d' C d), d = g(x) - g(x0), g = (1, x, ..., x^N), s the
 * residual sd and C the record's coefficient covariance.  x0 NaN: no zero
 * subtracted, d = g(x).  Unlike calib_u_b (the worst single reading over
 * the fitted range), this keeps the shared coefficients' correlation:
 * above ~60 % of the span from the zero it is larger than u_b (u_b is
 * 11-16 % short of it for the example records at full scale), below it
 * smaller.  NaN for a
 * non-finite x (or x0 other than NaN).
 */
double calib_u_value(const struct calib *c, double x, double x0);
/* Valid range in engineering units. */
void calib_range(const struct calib *c, double *lo, double *hi);

/* ---- more of the record (issue 6 extensions) ---- */

enum calib_input { CALIB_INPUT_VOLTS = 0, CALIB_INPUT_COUNTS = 1 };

const char *calib_instrument(const struct calib *c);
const char *calib_operator(const struct calib *c);
enum calib_input calib_input_kind(const struct calib *c);
/* Polynomial order and coefficients c[0..order] (value = sum c_i x^i). */
int calib_order(const struct calib *c);
const double *calib_coef(const struct calib *c);
double calib_residual_sd(const struct calib *c);
double calib_max_error(const struct calib *c);
/* Largest loading/unloading difference, engineering units; NaN when the points had no up/down pairs. */
double calib_hysteresis(const struct calib *c);
/* Residual degrees of freedom of the fit (points less coefficients), as the record says. */
int calib_dof(const struct calib *c);
/* Fitted input range (volts or counts). */
void calib_input_range(const struct calib *c, double *lo, double *hi);
/* Seconds since the epoch of the record's date (00:00 UTC), for the age check. */
double calib_time_s(const struct calib *c);

/*
 * Warnings a run deserves for the calibration it used: bit CALIB_WARN_OLD
 * when the calibration is older than max_age_days at run time t_run_s
 * (max_age_days <= 0 disables the check), bit CALIB_WARN_RANGE when the
 * run's readings [lo, hi] (engineering units, before zero subtraction;
 * pass NaN to skip) leave the valid range by more than 1 % of its span
 * plus U (k = 2) of the calibration.  msg (may be NULL) gets a
 * sentence per warning.  Returns the bit set, 0 when all is well.
 */
#define CALIB_WARN_OLD 1
#define CALIB_WARN_RANGE 2
#define CALIB_MAX_AGE_DAYS_DEFAULT 7.0
int calib_check(const struct calib *c, double t_run_s, double max_age_days,
    double lo, double hi, char *msg, size_t len);

/*
 * The whole chain of one channel: raw counts -> volts (conv) -> value
 * (cal, or volts when cal is NULL) -> minus the at-rest zero.  zero_volts
 * is the channel's at-rest mean in volts (channels.zero_volts, NULL in
 * the database = has_zero 0 = nothing subtracted).  The zero is taken
 * through the calibration (value(raw) - value(zero)), which is what a
 * non-linear calibration needs.  cal is borrowed, not owned.  Fill it
 * with calib_chain_init (it precomputes the zero's value).
 */
struct calib_chain {
	struct calib_conv conv;
	const struct calib *cal;
	int has_zero;
	double zero_volts;
	double zero_value;	/* reading of zero_volts; 0 without a zero */
};
void calib_chain_init(struct calib_chain *ch, const struct calib_conv *conv,
    const struct calib *cal, int has_zero, double zero_volts);
/* Value before zero subtraction (the instrument's reading). */
double calib_chain_reading(const struct calib_chain *ch, double raw);
/* Value after zero subtraction (what a run reports). */
double calib_chain_value(const struct calib_chain *ch, double raw);
/* Reading of a voltage (for the zero): the calibration applied to volts or their counts. */
double calib_chain_reading_volts(const struct calib_chain *ch, double volts);
/*
 * Whether a speed reading counts towards a run's measured speed
 * (runs.measured_speed_mps, tankd's quick figure and what tank calib
 * apply re-derives): within 5 % of the nominal speed, the carriage at
 * speed rather than accelerating.
 */
int calib_speed_near_nominal(double speed_mps, double nominal_mps);
/*
 * The exact factor from a speed calibration's unit to m/s (m/s, km/h, kn,
 * cm/s, mm/s, the units the report takes; kn = 1852 m / 3600 s, NIST SP
 * 811 B.8), NAN for any other unit: a reading is compared with the
 * nominal speed in m/s only after it.
 */
double calib_speed_unit_mps(const char *unit);
/*
 * The units a reading of quantity q may come in, with the exact
 * conversion to the unit used inside towtank (drag N, speed m/s, trim
 * deg, temperature C, heave m): inside = (reading - origin) * factor.  0
 * with factor, origin and *inside for a unit of the table; -1 for drag,
 * speed, trim, temperature or heave in any other unit; 1 for another quantity,
 * whose readings are kept in their own unit (factor 1, origin 0, *inside
 * the unit itself).  The report reduces through it; the sim gives its
 * SI truths in the record's unit through it.
 */
int calib_unit_to_inside(const char *q, const char *unit, double *factor, double *origin,
    const char **inside);

/*
 * Exact (fractional) inverse of the converter, volts -> counts, for
 * records whose input is counts.  POLY converters are inverted by root
 * finding over 0..maxdata.  -1 when there is no inverse there.
 */
int calib_conv_volts_to_counts(const struct calib_conv *c, double volts, double *counts);

/*
 * Build a POLY converter from comedi's soft calibration file for
 * (subdevice, channel, range), as comedi_get_softcal_converter gives it
 * (COMEDI_TO_PHYSICAL); works offline.  -1 with err naming the file when
 * the file does not parse or has no setting for that channel and range.
 */
int calib_conv_from_comedi_file(struct calib_conv *c, const char *path, unsigned subdevice,
    unsigned channel, unsigned range, double range_min, double range_max, uint32_t maxdata,
    struct util_err *err);

/* ---- fitting (calib_fit.c) ---- */

enum calib_dir { CALIB_DIR_NONE = 0, CALIB_DIR_UP = 1, CALIB_DIR_DOWN = 2 };

struct calib_point {
	double applied;		/* engineering units (N, deg, m/s) */
	double input;		/* volts or counts */
	enum calib_dir dir;
	int line;		/* line in the points file, for messages */
};

/*
 * A text field of a record (instrument, quantity, unit: word set, one
 * word; operator, note) as the record can hold it: shorter than room, no
 * leading '#' or '[', no ';' or control character.  0, or -1 with err
 * naming file (may be NULL) and field.
 */
int calib_meta_value_check(const char *v, int word, size_t room, const char *file,
    const char *field, struct util_err *err);

/* The header comments of a points file, as indexes of calib_points.meta_line. */
enum calib_points_meta {
	CALIB_META_INSTRUMENT, CALIB_META_QUANTITY, CALIB_META_UNIT, CALIB_META_DATE,
	CALIB_META_OPERATOR, CALIB_META_NOTE, CALIB_META_INPUT, CALIB_META_N
};

/* Points file and its header comments (# key = value). */
struct calib_points {
	struct calib_point *p;	/* owned; calib_points_free */
	size_t n;
	char instrument[64], quantity[32], unit[16], date[16], op[64], note[160];
	enum calib_input input;
	char path[PATH_MAX];
	/*
	 * The line each header comment was given at (0: not in the file, or
	 * replaced by an option, which the caller then sets to 0), so that a
	 * value the fit refuses is named at its line.
	 */
	int meta_line[CALIB_META_N];
};
/*
 * Parse a points CSV (RFC 4180 by common/csv.c, as a spreadsheet exports
 * it: a BOM, CRLF, quoted fields; blanks around fields dropped): optional
 * "# key = value" header comments ('#' the line's first character;
 * instrument, quantity, unit, input, date, operator, note; trailing ','
 * padding dropped from the value), a header row
 * "applied,input[,direction]", then one row per point; direction is up,
 * down or empty.  Rows of empty cells are skipped.  Numbers take '.' (the
 * C locale); a decimal comma or ';' between fields is refused as such.
 * Errors name file, line and field.
 */
int calib_points_parse(struct calib_points *pts, const char *text, const char *label,
    struct util_err *err);
int calib_points_load(struct calib_points *pts, const char *path, struct util_err *err);
void calib_points_free(struct calib_points *pts);

struct calib_fit_opts {
	int order;		/* 1..CALIB_CONV_MAX_ORDER-? (1..5) */
	double max_residual;	/* refuse when max |residual| exceeds this (eng units); <= 0: 1 % of the applied span */
	double min_rcond;	/* refuse below this reciprocal condition number (0: 1e-10) */
};

#define CALIB_FIT_MAX_ORDER 5

struct calib_fit {
	int order;
	double coef[CALIB_FIT_MAX_ORDER + 1];
	double cov[CALIB_FIT_MAX_ORDER + 1][CALIB_FIT_MAX_ORDER + 1];
	size_t n;
	int dof;
	double residual_sd;	/* sqrt(SSR / (n - order - 1)) */
	double max_error;	/* max |residual| */
	double hysteresis;	/* max |value(up) - value(down)| at one applied level; NaN: no pairs */
	int hysteresis_pairs;
	double u_b;		/* standard uncertainty of a reading (type B) */
	double u_k2;		/* 2 u_b */
	double rcond;
	double range_lo, range_hi;	/* applied span */
	double input_lo, input_hi;
	double max_residual_limit;	/* as applied */
};

/*
 * Least-squares fit of applied = poly(input) over pts (gsl_fit_linear for
 * order 1, gsl_multifit_linear above).  u_b = sqrt(s^2 + max over the
 * fitted inputs of the variance of the fitted curve) (GUM: residual
 * scatter of a new reading plus the uncertainty of the curve itself).
 * Refuses (returns -1, err says why, *fit untouched) metadata the record
 * could not keep verbatim (a ';' or control character; a space in
 * instrument, quantity or unit; any of those three empty), too few points,
 * too few distinct inputs, an input whose power of the order overflows,
 * an ill-conditioned design, a non-monotonic curve over the fitted
 * inputs, a maximum residual above the limit, or any coefficient,
 * covariance, residual sd, hysteresis or u_b that is not finite (the
 * error names the point of the largest magnitude, by line).
 */
int calib_fit_points(const struct calib_points *pts, const struct calib_fit_opts *opts,
    struct calib_fit *fit, struct util_err *err);

/*
 * Write the record text of a fit (malloc'd, caller frees).  id must be the
 * file's base name without .cal.  points_file names the source in the
 * record (may be NULL).
 */
char *calib_record_format(const char *id, const struct calib_points *pts,
    const struct calib_fit *fit, const char *points_file);

#endif
