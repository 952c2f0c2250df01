/*
 * calib.c - instrument calibration records: parse, keep, apply, invert.
 *
 * A record is one INI file, calib/ID.cal (format in README "Calibrations",
 * "Record format"): who calibrated what and when, the raw points, the fitted
 * polynomial value = sum c_i x^i with its covariance, the residual
 * standard deviation, maximum error, hysteresis, the valid range and the
 * standard uncertainty it contributes to a reading.  The parser is strict
 * (unknown or repeated keys, missing fields, a coefficient count that does
 * not match the order are errors naming file, line and field) because the
 * same text is copied into every database that uses it and re-read years
 * later: an error it lets through today would be silently wrong then.
 *
 * A loaded record is immutable and keeps its own text (calib_text), which
 * is what the acquisition stores in calibrations.record.
 */
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "calib/calib.h"
#include "common/util.h"

#define NCOEF (CALIB_FIT_MAX_ORDER + 1)

struct calib {
	char *text;
	char id[64], instrument[64], quantity[32], unit[16], date[16];
	char op[64], note[160], points_file[PATH_MAX], fitted_by[96], kind[16];
	int format;
	enum calib_input input;
	int order;
	double coef[NCOEF];
	int ncoef;
	double cov[NCOEF][NCOEF];
	unsigned cov_rows;	/* bit i: row i seen */
	int cov_n[NCOEF];	/* the numbers row i holds, checked against the order once it is known */
	long dof;
	double residual_sd, max_error, hysteresis, u_b, u_k2, rcond, max_residual_limit;
	long hysteresis_pairs;
	double range_lo, range_hi, input_lo, input_hi;
	double time_s;
	size_t npoints;
	unsigned given;		/* the need_cal and need_model keys given: bits, see need_note */
};

/* ---- parsing ---- */

static int
copy_str(char *dst, size_t len, const char *val, const char *key, struct util_err *err)
{
	if (strlen(val) >= len)
		return util_err_set(err, NULL, 0, key, "longer than %zu characters", len - 1);
	strcpy(dst, val);
	return 0;
}

static int
get_double(double *out, const char *val, const char *key, struct util_err *err)
{
	if (util_parse_double(val, out) != 0)
		return util_err_set(err, NULL, 0, key, "not a number: '%s'", val);
	return 0;
}

static int
get_long(long *out, const char *val, const char *key, struct util_err *err)
{
	if (util_parse_long(val, out) != 0)
		return util_err_set(err, NULL, 0, key, "not an integer: '%s'", val);
	return 0;
}

/* Comma-separated numbers into out[0..max-1]; count in *n. */
static int
get_list(double *out, int max, int *n, const char *val, const char *key, struct util_err *err)
{
	char buf[256], *p, *save = NULL;

	if (strlen(val) >= sizeof buf)
		return util_err_set(err, NULL, 0, key, "list too long");
	strcpy(buf, val);
	*n = 0;
	for (p = strtok_r(buf, ",", &save); p != NULL; p = strtok_r(NULL, ",", &save)) {
		if (*n >= max)
			return util_err_set(err, NULL, 0, key, "more than %d numbers", max);
		if (util_parse_double(p, &out[*n]) != 0)
			return util_err_set(err, NULL, 0, key, "item %d is not a number: '%s'",
			    *n + 1, p);
		(*n)++;
	}
	if (*n == 0)
		return util_err_set(err, NULL, 0, key, "empty list");
	return 0;
}

/* A calibration id names a file: letters, digits, '.', '_', '-'; no leading dot. */
int
calib_id_ok(const char *s)
{
	const char *p;

	if (s[0] == '\0' || s[0] == '.' || strlen(s) > 63)
		return 0;
	for (p = s; *p; p++)
		if (!isalnum((unsigned char)*p) && *p != '.' && *p != '_' && *p != '-')
			return 0;
	return 1;
}

int
calib_date_parse(const char *s, double *t_s)
{
	struct tm tm;
	int y, m, d, i;
	char tail;
	time_t t;

	if (strlen(s) != 10 || sscanf(s, "%4d-%2d-%2d%c", &y, &m, &d, &tail) != 3)
		return -1;
	/*
	 * Digits where the digits go: %2d also takes "+1" and " 1", which
	 * would store a record dated "2026-+1-05" that no later reader shows
	 * as the day it means.
	 */
	for (i = 0; i < 10; i++)
		if (i != 4 && i != 7 && !isdigit((unsigned char)s[i]))
			return -1;
	if (s[4] != '-' || s[7] != '-' || m < 1 || m > 12 || d < 1 || d > 31 || y < 1970)
		return -1;
	memset(&tm, 0, sizeof tm);
	tm.tm_year = y - 1900;
	tm.tm_mon = m - 1;
	tm.tm_mday = d;
	t = timegm(&tm);
	/* timegm normalises 2026-02-30 to March: refuse that. */
	if (tm.tm_mday != d || tm.tm_mon != m - 1)
		return -1;
	*t_s = (double)t;
	return 0;
}

static int
parse_point_value(const char *val, double *applied, double *input, enum calib_dir *dir)
{
	char buf[200], *f[4], *p, *save = NULL;
	int n = 0;

	if (strlen(val) >= sizeof buf)
		return -1;
	strcpy(buf, val);
	for (p = strtok_r(buf, ",", &save); p != NULL && n < 4; p = strtok_r(NULL, ",", &save))
		f[n++] = p;
	if (n < 2 || n > 3 || p != NULL)
		return -1;
	if (util_parse_double(f[0], applied) != 0 || util_parse_double(f[1], input) != 0)
		return -1;
	*dir = CALIB_DIR_NONE;
	if (n == 3) {
		while (isspace((unsigned char)*f[2]))
			f[2]++;
		if (strcmp(f[2], "up") == 0)
			*dir = CALIB_DIR_UP;
		else if (strcmp(f[2], "down") == 0)
			*dir = CALIB_DIR_DOWN;
		else if (f[2][0] != '\0')
			return -1;
	}
	return 0;
}

/*
 * The keys a record must hold, by section; bit i of calib.given for
 * need_cal[i], UTIL_ARRAY_LEN(need_cal) + i for need_model[i].  (The INI
 * front end refuses a key given twice: only presence is noted here.)
 */
static const char *const need_cal[] = { "format", "id", "instrument", "quantity", "unit",
	"input", "date" };
static const char *const need_model[] = { "kind", "order", "coef", "dof", "residual_sd",
	"max_error", "hysteresis", "u_b", "u_k2", "range_lo", "range_hi", "input_lo", "input_hi" };
_Static_assert(sizeof need_cal / sizeof need_cal[0] + sizeof need_model / sizeof need_model[0] <=
    32, "calib.given has a bit for each");

static void
need_note(struct calib *c, const char *section, const char *key)
{
	int model = strcmp(section, "model") == 0;
	const char *const *need = model ? need_model : need_cal;
	size_t n = model ? UTIL_ARRAY_LEN(need_model) : UTIL_ARRAY_LEN(need_cal), i;

	for (i = 0; i < n; i++)
		if (strcmp(key, need[i]) == 0)
			c->given |= 1u << (model ? UTIL_ARRAY_LEN(need_cal) + i : i);
}

static int
rec_handler(void *user, const char *section, const char *key, const char *val,
    struct util_err *err)
{
	struct calib *c = user;
	long l;

	if (strcmp(section, "points") == 0) {
		double a, x;
		enum calib_dir d;

		if (parse_point_value(val, &a, &x, &d) != 0)
			return util_err_set(err, NULL, 0, key,
			    "expected 'applied, input[, up|down]', got '%s'", val);
		c->npoints++;
		return 0;
	}
	if (strcmp(section, "calibration") != 0 && strcmp(section, "model") != 0)
		return util_err_set(err, NULL, 0, key, "unknown section [%s]", section);
	need_note(c, section, key);

	if (strcmp(section, "calibration") == 0) {
		if (strcmp(key, "format") == 0) {
			if (get_long(&l, val, key, err) != 0)
				return -1;
			if (l != 1)
				return util_err_set(err, NULL, 0, key,
				    "format %ld is not known (this towtank reads format 1)", l);
			c->format = 1;
			return 0;
		}
		if (strcmp(key, "id") == 0) {
			if (!calib_id_ok(val))
				return util_err_set(err, NULL, 0, key,
				    "'%s' is not a usable id (" CALIB_ID_RULE ")", val);
			return copy_str(c->id, sizeof c->id, val, key, err);
		}
		if (strcmp(key, "instrument") == 0)
			return copy_str(c->instrument, sizeof c->instrument, val, key, err);
		if (strcmp(key, "quantity") == 0)
			return copy_str(c->quantity, sizeof c->quantity, val, key, err);
		if (strcmp(key, "unit") == 0)
			return copy_str(c->unit, sizeof c->unit, val, key, err);
		if (strcmp(key, "operator") == 0)
			return copy_str(c->op, sizeof c->op, val, key, err);
		if (strcmp(key, "note") == 0)
			return copy_str(c->note, sizeof c->note, val, key, err);
		if (strcmp(key, "points_file") == 0)
			return copy_str(c->points_file, sizeof c->points_file, val, key, err);
		if (strcmp(key, "fitted_by") == 0)
			return copy_str(c->fitted_by, sizeof c->fitted_by, val, key, err);
		if (strcmp(key, "date") == 0) {
			if (calib_date_parse(val, &c->time_s) != 0)
				return util_err_set(err, NULL, 0, key,
				    "expected a date YYYY-MM-DD, got '%s'", val);
			return copy_str(c->date, sizeof c->date, val, key, err);
		}
		if (strcmp(key, "input") == 0) {
			if (strcmp(val, "volts") == 0)
				c->input = CALIB_INPUT_VOLTS;
			else if (strcmp(val, "counts") == 0)
				c->input = CALIB_INPUT_COUNTS;
			else
				return util_err_set(err, NULL, 0, key,
				    "expected 'volts' or 'counts', got '%s'", val);
			return 0;
		}
		return util_err_set(err, NULL, 0, key, "unknown key in [calibration]");
	}

	/* [model] */
	if (strcmp(key, "kind") == 0) {
		if (strcmp(val, "polynomial") != 0)
			return util_err_set(err, NULL, 0, key,
			    "only 'polynomial' is known, got '%s'", val);
		return copy_str(c->kind, sizeof c->kind, val, key, err);
	}
	if (strcmp(key, "order") == 0) {
		if (get_long(&l, val, key, err) != 0)
			return -1;
		if (l < 1 || l > CALIB_FIT_MAX_ORDER)
			return util_err_set(err, NULL, 0, key, "order %ld outside 1..%d", l,
			    CALIB_FIT_MAX_ORDER);
		c->order = (int)l;
		return 0;
	}
	if (strcmp(key, "coef") == 0)
		return get_list(c->coef, NCOEF, &c->ncoef, val, key, err);
	if (strncmp(key, "cov", 3) == 0 && isdigit((unsigned char)key[3]) && key[4] == '\0') {
		int row = key[3] - '0';

		if (row >= NCOEF)
			return util_err_set(err, NULL, 0, key, "row beyond order %d", CALIB_FIT_MAX_ORDER);
		if (get_list(c->cov[row], NCOEF, &c->cov_n[row], val, key, err) != 0)
			return -1;
		c->cov_rows |= 1u << row;
		return 0;
	}
	if (strcmp(key, "dof") == 0)
		return get_long(&c->dof, val, key, err);
	if (strcmp(key, "hysteresis_pairs") == 0)
		return get_long(&c->hysteresis_pairs, val, key, err);
	if (strcmp(key, "hysteresis") == 0) {
		if (strcmp(val, "n/a") == 0) {
			c->hysteresis = NAN;
			return 0;
		}
		return get_double(&c->hysteresis, val, key, err);
	}
	{
		static const struct { const char *k; size_t off; } d[] = {
			{ "residual_sd", offsetof(struct calib, residual_sd) },
			{ "max_error", offsetof(struct calib, max_error) },
			{ "u_b", offsetof(struct calib, u_b) },
			{ "u_k2", offsetof(struct calib, u_k2) },
			{ "rcond", offsetof(struct calib, rcond) },
			{ "max_residual_limit", offsetof(struct calib, max_residual_limit) },
			{ "range_lo", offsetof(struct calib, range_lo) },
			{ "range_hi", offsetof(struct calib, range_hi) },
			{ "input_lo", offsetof(struct calib, input_lo) },
			{ "input_hi", offsetof(struct calib, input_hi) },
		};
		size_t i;

		for (i = 0; i < UTIL_ARRAY_LEN(d); i++)
			if (strcmp(key, d[i].k) == 0)
				/* cppcheck-suppress invalidPointerCast ; each off is a double's */
				return get_double((double *)((char *)c + d[i].off), val, key, err);
	}
	return util_err_set(err, NULL, 0, key, "unknown key in [model]");
}

/*
 * Whole-record checks once every line is read.  A missing key names the
 * line of its section's header (0 if the section is missing or empty
 * too); a value that contradicts another names the line of its own key.
 */
static int
rec_check(struct calib *c, const char *text, const char *label, struct util_err *err)
{
	const char *key = NULL;
	char cov_key[16];	/* "cov" and an int */
	size_t i;
	int r;

	for (i = 0; i < UTIL_ARRAY_LEN(need_cal); i++)
		if (!(c->given & (1u << i)))
			return util_err_set(err, label, util_ini_line(text, "calibration", NULL),
			    need_cal[i], "missing in [calibration]");
	for (i = 0; i < UTIL_ARRAY_LEN(need_model); i++)
		if (!(c->given & (1u << (UTIL_ARRAY_LEN(need_cal) + i))))
			return util_err_set(err, label, util_ini_line(text, "model", NULL),
			    need_model[i], "missing in [model]");
	if (c->ncoef != c->order + 1) {
		key = "coef";
		util_err_set(err, label, 0, key, "%d coefficient%s, order %d needs %d", c->ncoef,
		    util_plural_s(c->ncoef), c->order, c->order + 1);
		goto bad;
	}
	for (r = 0; r <= c->order; r++)
		if (!(c->cov_rows & (1u << r))) {
			key = "order";
			util_err_set(err, label, 0, "cov", "row cov%d missing", r);
			goto bad;
		}
	/*
	 * A row the order has no coefficient for, named at its own line (it
	 * was "cov" at the order's line, which left the reader to find the
	 * row); the lowest such row when there are several.
	 */
	if (c->cov_rows >> (c->order + 1)) {
		for (r = c->order + 1; r < NCOEF - 1 && !(c->cov_rows & (1u << r)); r++)
			;
		snprintf(cov_key, sizeof cov_key, "cov%d", r);
		key = cov_key;
		util_err_set(err, label, 0, key, "order %d has rows cov0..cov%d", c->order,
		    c->order);
		goto bad;
	}
	/*
	 * Each row's length against the order here, not as the row is read:
	 * a row read before the order line went unchecked, and one number
	 * short left its last covariance 0 (towtank-calib(5): order + 1 numbers).
	 */
	for (r = 0; r <= c->order; r++)
		if (c->cov_n[r] != c->order + 1) {
			snprintf(cov_key, sizeof cov_key, "cov%d", r);
			key = cov_key;
			util_err_set(err, label, 0, key, "%d number%s, order %d needs %d",
			    c->cov_n[r], util_plural_s(c->cov_n[r]), c->order, c->order + 1);
			goto bad;
		}
	if (!(c->range_hi > c->range_lo)) {
		key = "range_hi";
		util_err_set(err, label, 0, key, "must be above range_lo");
		goto bad;
	}
	if (!(c->input_hi > c->input_lo)) {
		key = "input_hi";
		util_err_set(err, label, 0, key, "must be above input_lo");
		goto bad;
	}
	/* the key that is negative, each at its own line (all three were named u_b) */
	if (!(c->u_b >= 0) || !(c->residual_sd >= 0) || !(c->max_error >= 0)) {
		key = !(c->u_b >= 0) ? "u_b" : !(c->residual_sd >= 0) ? "residual_sd" : "max_error";
		util_err_set(err, label, 0, key, "uncertainties must not be negative");
		goto bad;
	}
	if (fabs(c->u_k2 - 2.0 * c->u_b) > 1e-6 * fabs(c->u_b) + 1e-300) {
		key = "u_k2";
		util_err_set(err, label, 0, key, "is not 2 u_b (%.6g vs %.6g)", c->u_k2,
		    2.0 * c->u_b);
		goto bad;
	}
	if (c->npoints != 0 && c->npoints < (size_t)c->order + 2)
		return util_err_set(err, label, util_ini_line(text, "points", NULL), "points",
		    "%zu point%s cannot give an order %d fit", c->npoints,
		    util_plural_s((long long)c->npoints), c->order);
	return 0;
bad:
	/* the line of the [model] key the contradiction is about */
	if (err != NULL)
		err->line = util_ini_line(text, "model", key);
	return -1;
}

struct calib *
calib_parse(const char *text, const char *label, struct util_err *err)
{
	struct calib *c;

	if ((c = calloc(1, sizeof *c)) == NULL) {
		util_err_set(err, label, 0, NULL, "out of memory");
		return NULL;
	}
	c->hysteresis = NAN;
	if ((c->text = strdup(text)) == NULL) {
		util_err_set(err, label, 0, NULL, "out of memory");
		goto fail;
	}
	if (util_ini_parse_string(text, label, rec_handler, c, err) != 0)
		goto fail;
	if (rec_check(c, text, label, err) != 0)
		goto fail;
	return c;
fail:
	calib_free(c);
	return NULL;
}

struct calib *
calib_load(const char *path, struct util_err *err)
{
	struct calib *c;
	char *text;

	if ((text = util_read_file(path, NULL, err)) == NULL)
		return NULL;
	c = calib_parse(text, path, err);
	free(text);
	return c;
}

struct calib *
calib_find(const char *dir, const char *id, struct util_err *err)
{
	char path[PATH_MAX];
	struct calib *c;

	if (!calib_id_ok(id)) {
		util_err_set(err, NULL, 0, "calib_id", "'%s' is not a usable calibration id ("
		    CALIB_ID_RULE ")", id);
		return NULL;
	}
	if ((size_t)snprintf(path, sizeof path, "%s/%s.cal", dir, id) >= sizeof path) {
		util_err_set(err, NULL, 0, "dir", "path too long");
		return NULL;
	}
	if ((c = calib_load(path, err)) == NULL)
		return NULL;
	if (strcmp(c->id, id) != 0) {
		/* A renamed file would make a run point at the wrong record. */
		util_err_set(err, path, 0, "id", "record says id '%s', the file name says '%s'",
		    c->id, id);
		calib_free(c);
		return NULL;
	}
	return c;
}

void
calib_free(struct calib *c)
{
	if (c == NULL)
		return;
	free(c->text);
	free(c);
}

/* ---- accessors ---- */

const char *calib_id(const struct calib *c) { return c->id; }
const char *calib_quantity(const struct calib *c) { return c->quantity; }
const char *calib_unit(const struct calib *c) { return c->unit; }
const char *calib_text(const struct calib *c) { return c->text; }
const char *calib_date(const struct calib *c) { return c->date; }
const char *calib_instrument(const struct calib *c) { return c->instrument; }
const char *calib_operator(const struct calib *c) { return c->op; }
enum calib_input calib_input_kind(const struct calib *c) { return c->input; }
int calib_order(const struct calib *c) { return c->order; }
const double *calib_coef(const struct calib *c) { return c->coef; }
double calib_residual_sd(const struct calib *c) { return c->residual_sd; }
double calib_max_error(const struct calib *c) { return c->max_error; }
double calib_hysteresis(const struct calib *c) { return c->hysteresis; }
int calib_dof(const struct calib *c) { return c->dof > INT_MAX ? INT_MAX : (int)c->dof; }
double calib_u_b(const struct calib *c) { return c->u_b; }

double
calib_u_value(const struct calib *c, double x, double x0)
{
	double d[NCOEF], gx = 1.0, g0 = 1.0, var = 0.0;
	int i, j, zeroed = !isnan(x0);

	if (!isfinite(x) || (zeroed && !isfinite(x0)))
		return NAN;
	/*
	 * d = g(x) - g(x0), g = (1, x, x^2, ...): the reading and the zero
	 * share the fitted coefficients, so c0 cancels and the slope term
	 * (x - x0)^2 var(c1) does not (GUM 5.2, correlated inputs).
	 */
	for (i = 0; i <= c->order; i++) {
		d[i] = gx - (zeroed ? g0 : 0.0);
		gx *= x;
		g0 *= zeroed ? x0 : 1.0;
	}
	for (i = 0; i <= c->order; i++)
		for (j = 0; j <= c->order; j++)
			var += d[i] * c->cov[i][j] * d[j];
	/* a covariance rounded to %.15g may leave a -1e-20 where d is ~0 */
	return sqrt(c->residual_sd * c->residual_sd + fmax(var, 0.0));
}
double calib_time_s(const struct calib *c) { return c->time_s; }

void
calib_range(const struct calib *c, double *lo, double *hi)
{
	*lo = c->range_lo;
	*hi = c->range_hi;
}

void
calib_input_range(const struct calib *c, double *lo, double *hi)
{
	*lo = c->input_lo;
	*hi = c->input_hi;
}

/* ---- apply and invert ---- */

double
calib_apply(const struct calib *c, double input)
{
	return calib_poly_eval(c->coef, c->order, input);
}

struct inv {
	const struct calib *c;
	double value;
};

static double
inv_fn(double x, void *p)
{
	const struct inv *v = p;

	return calib_apply(v->c, x) - v->value;
}

/*
 * Root of calib_apply(c, x) = value in [lo, hi] by Brent: 0 with *x set, -1
 * when the ends do not bracket a root (or the solver fails).
 */
static int
invert_in(const struct calib *c, double value, double lo, double hi, double *x)
{
	struct inv v = { c, value };
	double f0 = inv_fn(lo, &v), f1 = inv_fn(hi, &v), span = hi - lo;

	if (f0 == 0.0 || f1 == 0.0) {
		*x = f0 == 0.0 ? lo : hi;
		return 0;
	}
	if (!(span > 0) || (f0 < 0) == (f1 < 0))
		return -1;
	return calib_root_brent(inv_fn, &v, lo, hi, 1e-15 * span, x);
}

int
calib_root_brent(double (*fn)(double, void *), void *arg, double lo, double hi, double epsabs,
    double *x)
{
	gsl_function F = { fn, arg };
	gsl_root_fsolver *s = NULL;
	gsl_error_handler_t *old;
	int it, rc = -1;

	old = gsl_set_error_handler_off();
	if ((s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent)) == NULL ||
	    gsl_root_fsolver_set(s, &F, lo, hi) != GSL_SUCCESS)
		goto out;
	for (it = 0; it < 200; it++) {
		if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
			goto out;
		if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
		    epsabs, 1e-14) == GSL_SUCCESS) {
			*x = gsl_root_fsolver_root(s);
			rc = 0;
			goto out;
		}
	}
out:
	if (s != NULL)
		gsl_root_fsolver_free(s);
	gsl_set_error_handler(old);
	return rc;
}

int
calib_invert(const struct calib *c, double value, double *input)
{
	double span = c->input_hi - c->input_lo, x = NAN;
	int inside;

	if (!isfinite(value))
		return -1;
	inside = value >= c->range_lo && value <= c->range_hi;
	if (c->order == 1) {
		if (c->coef[1] == 0.0)
			return -1;
		x = (value - c->coef[0]) / c->coef[1];
		if (!inside && (x < c->input_lo - 0.5 * span || x > c->input_hi + 0.5 * span))
			return -1;
		*input = x;
		return inside ? 0 : 1;
	}
	/*
	 * The fitted inputs first, where the fit is monotonic: a curved record
	 * can turn back within half a span beyond them, and a bracket over the
	 * whole extended interval then holds two roots or none (10x - 1.5x^2
	 * fitted on 0..3 V: 16 N at 2.67 V was "no inverse").  Beyond them only
	 * to extrapolate, each side on its own.
	 */
	if (invert_in(c, value, c->input_lo, c->input_hi, &x) != 0 &&
	    invert_in(c, value, c->input_lo - 0.5 * span, c->input_lo, &x) != 0 &&
	    invert_in(c, value, c->input_hi, c->input_hi + 0.5 * span, &x) != 0)
		return -1;
	*input = x;
	return inside ? 0 : 1;
}

/* ---- warnings ---- */

int
calib_check(const struct calib *c, double t_run_s, double max_age_days,
    double lo, double hi, char *msg, size_t len)
{
	double age_days = (t_run_s - c->time_s) / 86400.0, tol;
	size_t off = 0;
	int bits = 0, n;

	if (msg != NULL && len > 0)
		msg[0] = '\0';
	if (max_age_days > 0 && age_days > max_age_days) {
		bits |= CALIB_WARN_OLD;
		if (msg != NULL && len > off) {
			n = snprintf(msg + off, len - off,
			    "calibration %s (%s) is %.1f days old at the run, more than %g days.",
			    c->id, c->date, age_days, max_age_days);
			off += n > 0 ? (size_t)n : 0;
		}
	}
	/*
	 * A reading within 1 % of the span plus U (k = 2) of an edge cannot be
	 * told apart from the edge: zero records sit at a load cell's 0 N edge
	 * with noise of both signs, and must not warn.
	 */
	tol = 0.01 * (c->range_hi - c->range_lo) + 2.0 * c->u_b;
	if (!isnan(lo) && !isnan(hi) && (lo < c->range_lo - tol || hi > c->range_hi + tol)) {
		bits |= CALIB_WARN_RANGE;
		/*
		 * The two sentences joined by a blank and none after the last: the
		 * text is a stored event's detail and a printed line's end (each
		 * ended in ". ", a blank the database kept).
		 */
		if (msg != NULL && len > off)
			snprintf(msg + off, len - off,
			    "%sreadings %.4g..%.4g %s leave the valid range %.4g..%.4g %s of %s.",
			    off ? " " : "", lo, hi, c->unit, c->range_lo, c->range_hi, c->unit, c->id);
	}
	return bits;
}
