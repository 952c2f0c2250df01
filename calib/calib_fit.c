/*
 * calib_fit.c - fitting a calibration from its points, and writing the
 * record.
 *
 * The points are what the operator measured: an applied value (dead-weight
 * load, sine-bar angle, carriage speed over a timed distance) and the
 * instrument's output (volts or counts), each marked as taken while
 * loading (up) or unloading (down).  The fit is the least-squares
 * polynomial applied = sum c_i x^i in the output x, so every figure of
 * merit comes out in engineering units: residual standard deviation,
 * maximum error, hysteresis (the largest loading/unloading difference in
 * indicated value at one applied level), and the standard uncertainty of
 * a reading u_b = sqrt(s^2 + max_x g(x)' C g(x)), g = (1, x, x^2, ...),
 * C the covariance of the coefficients: the scatter of a new reading
 * about the curve plus the uncertainty of the curve itself at its worst
 * point in the fitted range (GUM 4.2 and ITTC 7.5-02-01-01 treat the
 * calibration as a type-B contribution to every later reading).
 *
 * Regressing the applied value on the output puts the noise in the
 * regressor; with the output known to 1e-4 of its span (any usable
 * instrument) the slope bias this causes, a factor var(noise)/var(x), is
 * below 1e-7 and far below u_b.  In exchange the record applies with one
 * polynomial evaluation and needs no inversion in the acquisition path.
 *
 * Fits that would mislead are refused with the reason: too few points or
 * distinct inputs, an ill-conditioned design (reciprocal condition number
 * of the column-scaled design matrix below a limit), a curve that is not
 * monotonic over the fitted inputs, or a maximum residual above the
 * stated limit, and so are fits whose numbers overflow (non-finite
 * coefficients or statistics), naming the point.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>

#include "calib/calib.h"
#include "common/csv.h"
#include "common/util.h"

/* ---- points file ---- */

static char *
trim(char *s)
{
	char *e;

	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = '\0';
	return s;
}

/*
 * "# key = value" before the header row; pts->meta_line holds the line
 * each key was given at (0 not yet), in the order of m[] and then input
 * (enum calib_points_meta).
 */
static int
points_meta(struct calib_points *pts, char *line, const char *label, int lineno,
    struct util_err *err)
{
	int *seen = pts->meta_line;
	char *eq, *key, *val;
	struct { const char *k; char *dst; size_t len; } m[] = {
		{ "instrument", pts->instrument, sizeof pts->instrument },
		{ "quantity", pts->quantity, sizeof pts->quantity },
		{ "unit", pts->unit, sizeof pts->unit },
		{ "date", pts->date, sizeof pts->date },
		{ "operator", pts->op, sizeof pts->op },
		{ "note", pts->note, sizeof pts->note },
	};
	size_t i;

	_Static_assert(sizeof m / sizeof m[0] + 1 == CALIB_META_N && CALIB_META_INPUT == 6,
	    "meta_line is m[] and input");
	if ((eq = strchr(line, '=')) == NULL)
		return 0;	/* a plain comment */
	*eq = '\0';
	key = trim(line);
	val = trim(eq + 1);
	/*
	 * A spreadsheet that has opened and saved the file pads every row to
	 * its widest with ',': "# unit = N,,".  Taken as they are they would
	 * end up in the record as unit "N,,".
	 */
	{
		char *e = val + strlen(val);

		while (e > val && (e[-1] == ',' || isspace((unsigned char)e[-1])))
			*--e = '\0';
	}
	/*
	 * A key given twice: the second silently won ("# unit = N" then
	 * "# unit = kN" wrote a record in kN of loads applied in N), though
	 * either may be the slip.  The file cannot say which: refuse.
	 */
	for (i = 0; i < UTIL_ARRAY_LEN(m) + 1; i++) {
		if (strcmp(key, i < UTIL_ARRAY_LEN(m) ? m[i].k : "input") != 0)
			continue;
		if (seen[i] != 0)
			return util_err_set(err, label, lineno, key, "given twice (line %d too)",
			    seen[i]);
		seen[i] = lineno;
	}
	if (strcmp(key, "input") == 0) {
		if (strcmp(val, "volts") == 0)
			pts->input = CALIB_INPUT_VOLTS;
		else if (strcmp(val, "counts") == 0)
			pts->input = CALIB_INPUT_COUNTS;
		else
			return util_err_set(err, label, lineno, "input",
			    "expected 'volts' or 'counts', got '%s'", val);
		return 0;
	}
	for (i = 0; i < UTIL_ARRAY_LEN(m); i++) {
		if (strcmp(key, m[i].k) != 0)
			continue;
		if (strlen(val) >= m[i].len)
			return util_err_set(err, label, lineno, key, "longer than %zu characters",
			    m[i].len - 1);
		/* tankd lists units comma-separated and refuses a record whose unit holds one */
		if (m[i].dst == pts->unit && strchr(val, ',') != NULL)
			return util_err_set(err, label, lineno, key,
			    "'%s' holds a ',' (tankd refuses a record whose unit does)", val);
		if (m[i].dst == pts->date) {
			double t;

			if (calib_date_parse(val, &t) != 0)
				return util_err_set(err, label, lineno, key,
				    "expected a date YYYY-MM-DD, got '%s'", val);
		}
		strcpy(m[i].dst, val);
		return 0;
	}
	return 0;	/* other "k = v" comments are the operator's own notes */
}

/* Room for any row a points file has and then some, so a row's surplus can be counted and named. */
#define POINTS_MAX_FIELDS 64

/* The number in field f (column name col) of the row at lineno. */
static int
points_number(const char *f, const char *col, double *v, const char *label, int lineno,
    struct util_err *err)
{
	if (util_parse_double(f, v) == 0)
		return 0;
	/*
	 * A ',' can only be in a quoted field, as a spreadsheet in a
	 * decimal-comma locale writes "0,5": say so rather than guess which
	 * of ',' and '.' the rest of the file meant.
	 */
	if (strchr(f, ',') != NULL)
		return util_err_set(err, label, lineno, col,
		    "not a number: '%s' (a decimal comma? write '.')", f);
	return util_err_set(err, label, lineno, col, "not a number: '%s'", f);
}

int
calib_points_parse(struct calib_points *out, const char *text, const char *label,
    struct util_err *err)
{
	static const char *const cols[] = { "applied", "input", "direction" };
	struct calib_points pts;
	struct csv_reader rd;
	char *buf = NULL, *f[POINTS_MAX_FIELDS];
	size_t cap = 0;
	int lineno = 0, header = 0, ncols = 0, nf, got, i, blank, rc = -1;

	memset(&pts, 0, sizeof pts);
	snprintf(pts.path, sizeof pts.path, "%s", label);
	if ((buf = strdup(text)) == NULL) {
		util_err_set(err, label, 0, NULL, "out of memory");
		goto out;
	}
	/* What a spreadsheet's CSV export gives: a BOM, quotes, CRLF; blanks are trimmed. */
	csv_reader_init(&rd, buf, label, CSV_TRIM | CSV_BOM | CSV_COMMENTS | CSV_COMMENT_TEXT);
	for (;;) {
		if ((got = csv_reader_next(&rd, f, POINTS_MAX_FIELDS, &nf, err)) < 0)
			goto out;
		if (got == 0)
			break;
		lineno = rd.record_line;
		if (rd.comment) {
			if (!header && points_meta(&pts, f[0], label, lineno, err) != 0)
				goto out;
			continue;
		}
		/* an empty line, or a spreadsheet's row of empty cells (",,") */
		for (blank = 1, i = 0; i < nf; i++)
			if (f[i][0] != '\0')
				blank = 0;
		if (blank)
			continue;
		if (f[0][0] == '#') {
			util_err_set(err, label, lineno, NULL,
			    "'#' starts a comment only as the line's first character");
			goto out;
		}
		if (!header) {
			if (nf == 1 && strchr(f[0], ';') != NULL) {
				util_err_set(err, label, lineno, NULL,
				    "header must be 'applied,input[,direction]': fields are separated "
				    "by ',', not ';' (a decimal-comma locale's export?)");
				goto out;
			}
			if (nf < 2 || nf > 3) {
				util_err_set(err, label, lineno, NULL,
				    "header must be 'applied,input[,direction]'");
				goto out;
			}
			for (i = 0; i < nf; i++)
				if (strcmp(f[i], cols[i]) != 0) {
					util_err_set(err, label, lineno, cols[i],
					    "header column %d must be '%s', got '%s'", i + 1,
					    cols[i], f[i]);
					goto out;
				}
			header = 1;
			ncols = nf;
			continue;
		}
		if (nf != ncols) {
			util_err_set(err, label, lineno, NULL, "%d field%s, the header has %d",
			    nf, util_plural_s(nf), ncols);
			goto out;
		}
		if (pts.n == cap) {
			size_t nc = cap ? 2 * cap : 32;
			struct calib_point *np = realloc(pts.p, nc * sizeof *np);

			if (np == NULL) {
				util_err_set(err, label, lineno, NULL, "out of memory");
				goto out;
			}
			pts.p = np;
			cap = nc;
		}
		{
			struct calib_point *pt = &pts.p[pts.n];

			memset(pt, 0, sizeof *pt);
			pt->line = lineno;
			if (points_number(f[0], "applied", &pt->applied, label, lineno, err) != 0 ||
			    points_number(f[1], "input", &pt->input, label, lineno, err) != 0)
				goto out;
			if (ncols == 3) {
				char *d = trim(f[2]);

				if (strcmp(d, "up") == 0)
					pt->dir = CALIB_DIR_UP;
				else if (strcmp(d, "down") == 0)
					pt->dir = CALIB_DIR_DOWN;
				else if (*d != '\0') {
					util_err_set(err, label, lineno, "direction",
					    "expected 'up', 'down' or empty, got '%s'", d);
					goto out;
				}
			}
			pts.n++;
		}
	}
	if (!header) {
		util_err_set(err, label, lineno, NULL,
		    "no header row 'applied,input[,direction]' and no points");
		goto out;
	}
	if (pts.n == 0) {
		util_err_set(err, label, lineno, NULL, "no points after the header");
		goto out;
	}
	*out = pts;
	pts.p = NULL;
	rc = 0;
out:
	free(pts.p);
	free(buf);
	return rc;
}

int
calib_points_load(struct calib_points *pts, const char *path, struct util_err *err)
{
	char *text;
	int rc;

	if ((text = util_read_file(path, NULL, err)) == NULL)
		return -1;
	rc = calib_points_parse(pts, text, path, err);
	free(text);
	return rc;
}

void
calib_points_free(struct calib_points *pts)
{
	free(pts->p);
	pts->p = NULL;
	pts->n = 0;
}

/* ---- fit ---- */

static double
dpoly(const double *c, int order, double x)
{
	double v = 0.0;
	int i;

	for (i = order; i >= 1; i--)
		v = v * x + i * c[i];
	return v;
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Variance of the fitted curve at x: g' C g. */
static double
curve_var(const struct calib_fit *f, double x)
{
	double g[CALIB_FIT_MAX_ORDER + 1], v = 0.0;
	int i, j, p = f->order + 1;

	g[0] = 1.0;
	for (i = 1; i < p; i++)
		g[i] = g[i - 1] * x;
	for (i = 0; i < p; i++)
		for (j = 0; j < p; j++)
			v += g[i] * f->cov[i][j] * g[j];
	return v;
}

/*
 * The loading/unloading difference: at each applied level that has both
 * up and down points, |mean indicated value up - mean indicated value
 * down|; the largest of them.  NaN when no level has both.
 */
static void
hysteresis(const struct calib_points *pts, struct calib_fit *f)
{
	size_t i, j;
	double best = NAN;
	int pairs = 0;

	for (i = 0; i < pts->n; i++) {
		double su = 0, sd = 0, h;
		int nu = 0, nd = 0, first = 1;

		/* each level once: at its first occurrence */
		for (j = 0; j < i; j++)
			if (pts->p[j].applied == pts->p[i].applied)
				first = 0;
		if (!first)
			continue;
		for (j = i; j < pts->n; j++) {
			if (pts->p[j].applied != pts->p[i].applied)
				continue;
			if (pts->p[j].dir == CALIB_DIR_UP) {
				su += calib_poly_eval(f->coef, f->order, pts->p[j].input);
				nu++;
			} else if (pts->p[j].dir == CALIB_DIR_DOWN) {
				sd += calib_poly_eval(f->coef, f->order, pts->p[j].input);
				nd++;
			}
		}
		if (nu == 0 || nd == 0)
			continue;
		h = fabs(su / nu - sd / nd);
		pairs++;
		if (isnan(best) || h > best)
			best = h;
	}
	f->hysteresis = best;
	f->hysteresis_pairs = pairs;
}

/*
 * The record is INI: a ';' would start an inline comment and silently cut
 * the text on reading back, a leading '#' or '[' would change the line's
 * meaning.  Refuse them rather than store something else than was meant.
 */
int
calib_meta_value_check(const char *v, int word, size_t room, const char *file,
    const char *field, struct util_err *err)
{
	const char *p;

	if (word && v[0] == '\0')
		return util_err_set(err, file, 0, field, "not given");
	if (strlen(v) >= room)
		return util_err_set(err, file, 0, field, "'%.40s%s': longer than %zu characters",
		    v, strlen(v) > 40 ? "..." : "", room - 1);
	if (v[0] == '#' || v[0] == '[')
		return util_err_set(err, file, 0, field, "must not start with '%c'", v[0]);
	for (p = v; *p; p++) {
		if (*p == ';' || (unsigned char)*p < 0x20 || *p == 0x7f)
			return util_err_set(err, file, 0, field,
			    "'%s': no ';' or control characters (the record is INI)", v);
		if (word && *p == ' ')
			return util_err_set(err, file, 0, field, "'%s': one word, no spaces", v);
	}
	return 0;
}

static int
meta_check(const struct calib_points *pts, struct util_err *err)
{
	struct { const char *k; const char *v; int word; int line; } m[] = {
		{ "instrument", pts->instrument, 1, pts->meta_line[CALIB_META_INSTRUMENT] },
		{ "quantity", pts->quantity, 1, pts->meta_line[CALIB_META_QUANTITY] },
		{ "unit", pts->unit, 1, pts->meta_line[CALIB_META_UNIT] },
		{ "operator", pts->op, 0, pts->meta_line[CALIB_META_OPERATOR] },
		{ "note", pts->note, 0, pts->meta_line[CALIB_META_NOTE] },
	};
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(m); i++)
		if (calib_meta_value_check(m[i].v, m[i].word, (size_t)-1, pts->path, m[i].k,
		    err) != 0) {
			/* the header line the value was given at ("operator = a;b" had none) */
			if (err != NULL)
				err->line = m[i].line;
			return -1;
		}
	return 0;
}

/*
 * A fit whose numbers are not all finite overflowed double precision (the
 * points themselves are finite: the parser refuses others).  The monotonic
 * and residual tests compare with NaN as false, so without this such a fit
 * would pass.  Refuse it, naming the point of the largest magnitude (an
 * applied value, or an input raised to the order, as they enter the
 * sums): with a single runaway value that is the one.  what names the
 * figure found non-finite.
 */
static int
refuse_nonfinite(const struct calib_points *pts, int order, const char *what,
    struct util_err *err)
{
	size_t i, worst = 0;
	double m, mw = -INFINITY;
	int in = 0, in_w = 0;

	for (i = 0; i < pts->n; i++) {
		double la = log(fabs(pts->p[i].applied)), li = order * log(fabs(pts->p[i].input));

		m = fmax(la, li);
		in = li > la;
		if (m > mw) {
			mw = m;
			worst = i;
			in_w = in;
		}
	}
	if (pts->n == 0)
		return util_err_set(err, pts->path, 0, NULL, "the fit's %s came out non-finite",
		    what);
	return util_err_set(err, pts->path, pts->p[worst].line, in_w ? "input" : "applied",
	    "the fit's %s came out non-finite (the numbers overflow double precision); the "
	    "largest is this point's %s %.6g", what, in_w ? "input" : "applied",
	    in_w ? pts->p[worst].input : pts->p[worst].applied);
}

/*
 * The significant digits calib_record_format writes: coefficients and
 * covariances, and the other figures; refuse_unwritable checks each
 * number read back at the same count.
 */
#define REC_COEF_DIGITS 15
#define REC_FIG_DIGITS 10

/*
 * Whether v, printed as calib_record_format prints it (%.*g), reads back as
 * a number.  A fit can give a value below DBL_MIN (a covariance of inputs
 * near 1e70, 5e-310): the writer prints it, the reader refuses it, as it
 * refuses any number too small for a double (strtod's ERANGE), so the
 * record written could not be read back.
 */
static int
record_number_ok(double v, int digits)
{
	char buf[64];
	double back;

	snprintf(buf, sizeof buf, "%.*g", digits, v);
	return util_parse_double(buf, &back) == 0;
}

/*
 * The fit's numbers the record holds, each readable once written (0), or
 * -1 with err naming the first that is not.  The points are the parser's
 * own numbers, so only their extremes printed to 10 digits (1.7976931349e308
 * is past the greatest double) and the figures made of them can fail: too
 * small a value means inputs or applied values many decades apart.
 */
static int
refuse_unwritable(const struct calib_points *pts, const struct calib_fit *f, struct util_err *err)
{
	const struct { const char *what; double v; } fig[] = {
		{ "residual sd", f->residual_sd }, { "max error", f->max_error },
		{ "residual limit", f->max_residual_limit }, { "hysteresis", f->hysteresis },
		{ "u_b", f->u_b }, { "u_k2", f->u_k2 }, { "least applied value", f->range_lo },
		{ "greatest applied value", f->range_hi }, { "least input", f->input_lo },
		{ "greatest input", f->input_hi },
	};
	const char *what = NULL;
	double v = 0.0;
	size_t i;
	int j, k;

	for (j = 0; j <= f->order && what == NULL; j++) {
		if (!record_number_ok(f->coef[j], REC_COEF_DIGITS)) {
			what = "coefficients";
			v = f->coef[j];
		}
		for (k = 0; k <= f->order && what == NULL; k++)
			if (!record_number_ok(f->cov[j][k], REC_COEF_DIGITS)) {
				what = "covariance";
				v = f->cov[j][k];
			}
	}
	for (i = 0; i < UTIL_ARRAY_LEN(fig) && what == NULL; i++)
		if (!isnan(fig[i].v) && !record_number_ok(fig[i].v, REC_FIG_DIGITS)) {
			what = fig[i].what;
			v = fig[i].v;
		}
	if (what == NULL)
		return 0;
	return util_err_set(err, pts->path, 0, NULL,
	    "the fit's %s: %.6g is a number the record cannot keep (printed, it reads back as "
	    "none: below the least double, 2.2e-308, or past the greatest): the inputs or "
	    "applied values span too many decades", what, v);
}

/* Whether the first count values of v are all finite. */
static int
all_finite(const double *v, int count)
{
	int i;

	for (i = 0; i < count; i++)
		if (!isfinite(v[i]))
			return 0;
	return 1;
}

int
calib_fit_points(const struct calib_points *pts, const struct calib_fit_opts *opts,
    struct calib_fit *out, struct util_err *err)
{
	struct calib_fit f;
	gsl_matrix *X = NULL, *cov = NULL;
	gsl_vector *y = NULL, *c = NULL;
	gsl_multifit_linear_workspace *w = NULL;
	gsl_error_handler_t *old;
	double *xs = NULL, *ys = NULL, chisq, ssr = 0.0, limit, min_rcond;
	size_t i, n = pts->n, distinct;
	int j, k, p, rc = -1, worst = -1;

	old = gsl_set_error_handler_off();
	memset(&f, 0, sizeof f);
	f.order = opts->order;
	p = f.order + 1;
	if (meta_check(pts, err) != 0)
		goto out;
	if (f.order < 1 || f.order > CALIB_FIT_MAX_ORDER) {
		util_err_set(err, NULL, 0, "order", "order %d outside 1..%d", f.order,
		    CALIB_FIT_MAX_ORDER);
		goto out;
	}
	/* Two degrees of freedom at least, or the residual sd means nothing. */
	if (n < (size_t)p + 2) {
		util_err_set(err, pts->path, 0, NULL,
		    "%zu point%s %s too few for an order %d fit (need %d)", n,
		    util_plural_s((long long)n), n == 1 ? "is" : "are", f.order, p + 2);
		goto out;
	}
	if ((xs = malloc(n * sizeof *xs)) == NULL || (ys = malloc(n * sizeof *ys)) == NULL) {
		util_err_set(err, NULL, 0, NULL, "out of memory");
		goto out;
	}
	for (i = 0; i < n; i++) {
		xs[i] = pts->p[i].input;
		ys[i] = pts->p[i].applied;
	}
	f.n = n;
	f.dof = (int)n - p;
	f.range_lo = f.range_hi = ys[0];
	f.input_lo = f.input_hi = xs[0];
	for (i = 1; i < n; i++) {
		f.range_lo = fmin(f.range_lo, ys[i]);
		f.range_hi = fmax(f.range_hi, ys[i]);
		f.input_lo = fmin(f.input_lo, xs[i]);
		f.input_hi = fmax(f.input_hi, xs[i]);
	}
	{
		double *sorted = malloc(n * sizeof *sorted);

		if (sorted == NULL) {
			util_err_set(err, NULL, 0, NULL, "out of memory");
			goto out;
		}
		memcpy(sorted, xs, n * sizeof *xs);
		qsort(sorted, n, sizeof *sorted, cmp_double);
		for (distinct = 1, i = 1; i < n; i++)
			if (sorted[i] != sorted[i - 1])
				distinct++;
		free(sorted);
	}
	if (distinct < (size_t)p + 1) {
		util_err_set(err, pts->path, 0, "input",
		    "only %zu distinct inputs: an order %d fit needs at least %d", distinct,
		    f.order, p + 1);
		goto out;
	}
	if (!(f.range_hi > f.range_lo)) {
		util_err_set(err, pts->path, 0, "applied", "every point has the same applied value");
		goto out;
	}

	/* Conditioning from the column-scaled SVD of the design matrix. */
	X = gsl_matrix_alloc(n, (size_t)p);
	y = gsl_vector_alloc(n);
	c = gsl_vector_alloc((size_t)p);
	cov = gsl_matrix_alloc((size_t)p, (size_t)p);
	w = gsl_multifit_linear_alloc(n, (size_t)p);
	if (X == NULL || y == NULL || c == NULL || cov == NULL || w == NULL) {
		util_err_set(err, NULL, 0, NULL, "out of memory");
		goto out;
	}
	for (i = 0; i < n; i++) {
		double g = 1.0;

		for (j = 0; j < p; j++) {
			gsl_matrix_set(X, i, (size_t)j, g);
			g *= xs[i];
		}
		if (!isfinite(gsl_matrix_get(X, i, (size_t)f.order))) {
			/* the solver would report it as ill-conditioned, naming no point */
			util_err_set(err, pts->path, pts->p[i].line, "input",
			    "input %.6g raised to the power %d overflows double precision",
			    xs[i], f.order);
			goto out;
		}
		gsl_vector_set(y, i, ys[i]);
	}
	if (gsl_multifit_linear(X, y, c, cov, &chisq, w) != GSL_SUCCESS) {
		util_err_set(err, pts->path, 0, NULL, "the least-squares solver failed");
		goto out;
	}
	f.rcond = gsl_multifit_linear_rcond(w);
	min_rcond = opts->min_rcond > 0 ? opts->min_rcond : 1e-10;
	/*
	 * A NaN rcond is the solver's overflow (inputs of +-1.8e308 at order
	 * 1), not inputs "too close together": said as the overflow it is.
	 */
	if (isnan(f.rcond)) {
		refuse_nonfinite(pts, f.order, "reciprocal condition number", err);
		goto out;
	}
	if (!(f.rcond >= min_rcond)) {
		util_err_set(err, pts->path, 0, "input",
		    "ill-conditioned fit: reciprocal condition number %.3g below %.3g "
		    "(inputs too close together for order %d)", f.rcond, min_rcond, f.order);
		goto out;
	}
	if (f.order == 1) {
		double c0, c1, c00, c01, c11, sumsq;

		if (gsl_fit_linear(xs, 1, ys, 1, n, &c0, &c1, &c00, &c01, &c11, &sumsq) !=
		    GSL_SUCCESS) {
			util_err_set(err, pts->path, 0, NULL, "gsl_fit_linear failed");
			goto out;
		}
		f.coef[0] = c0;
		f.coef[1] = c1;
		f.cov[0][0] = c00;
		f.cov[0][1] = f.cov[1][0] = c01;
		f.cov[1][1] = c11;
	} else {
		/* gsl_multifit_linear scales cov by chisq / (n - p), as gsl_fit_linear does. */
		for (j = 0; j < p; j++) {
			f.coef[j] = gsl_vector_get(c, (size_t)j);
			for (k = 0; k < p; k++)
				f.cov[j][k] = gsl_matrix_get(cov, (size_t)j, (size_t)k);
		}
	}
	if (!all_finite(f.coef, p)) {
		refuse_nonfinite(pts, f.order, "coefficients", err);
		goto out;
	}
	for (j = 0; j < p; j++)
		if (!all_finite(f.cov[j], p)) {
			refuse_nonfinite(pts, f.order, "covariance", err);
			goto out;
		}
	for (i = 0; i < n; i++) {
		double r = ys[i] - calib_poly_eval(f.coef, f.order, xs[i]);

		ssr += r * r;
		if (fabs(r) > f.max_error || worst < 0) {
			f.max_error = fabs(r);
			worst = (int)i;
		}
	}
	f.residual_sd = sqrt(ssr / f.dof);
	if (!isfinite(f.residual_sd) || !isfinite(f.max_error)) {
		refuse_nonfinite(pts, f.order, "residual sd", err);
		goto out;
	}

	/* Monotonic over the fitted inputs, or the record cannot be inverted. */
	{
		double d0 = dpoly(f.coef, f.order, f.input_lo);

		for (j = 0; j <= 200; j++) {
			double x = f.input_lo + (f.input_hi - f.input_lo) * j / 200.0;
			double d = dpoly(f.coef, f.order, x);

			if (d == 0.0 || (d > 0) != (d0 > 0)) {
				util_err_set(err, pts->path, 0, NULL,
				    "the order %d curve is not monotonic over the inputs %.6g..%.6g "
				    "(slope changes sign near %.6g): use a lower order",
				    f.order, f.input_lo, f.input_hi, x);
				goto out;
			}
		}
	}
	limit = opts->max_residual > 0 ? opts->max_residual : 0.01 * (f.range_hi - f.range_lo);
	f.max_residual_limit = limit;
	if (f.max_error > limit) {
		util_err_set(err, pts->path, pts->p[worst].line, "applied",
		    "residual %.4g exceeds the limit %.4g%s (point applied %.6g, input %.6g)",
		    f.max_error, limit, opts->max_residual > 0 ? "" : " (1 % of the span)",
		    pts->p[worst].applied, pts->p[worst].input);
		goto out;
	}
	hysteresis(pts, &f);
	{
		double vmax = fmax(curve_var(&f, f.input_lo), curve_var(&f, f.input_hi));

		/* Order 1: the curve variance is a convex parabola, largest at an end. */
		if (f.order > 1)
			for (j = 1; j < 200; j++)
				vmax = fmax(vmax, curve_var(&f, f.input_lo +
				    (f.input_hi - f.input_lo) * j / 200.0));
		f.u_b = sqrt(f.residual_sd * f.residual_sd + vmax);
		f.u_k2 = 2.0 * f.u_b;
	}
	if (!isfinite(f.u_k2) || !(f.hysteresis_pairs == 0 || isfinite(f.hysteresis))) {
		refuse_nonfinite(pts, f.order, isfinite(f.u_k2) ? "hysteresis" : "u_b", err);
		goto out;
	}
	if (refuse_unwritable(pts, &f, err) != 0)
		goto out;
	*out = f;
	rc = 0;
out:
	gsl_matrix_free(X);
	gsl_vector_free(y);
	gsl_vector_free(c);
	gsl_matrix_free(cov);
	if (w != NULL)
		gsl_multifit_linear_free(w);
	free(xs);
	free(ys);
	gsl_set_error_handler(old);
	return rc;
}

/* ---- record text ---- */

char *
calib_record_format(const char *id, const struct calib_points *pts,
    const struct calib_fit *fit, const char *points_file)
{
	char *buf = NULL;
	size_t len = 0, i;
	FILE *f;
	int j, k;

	if ((f = open_memstream(&buf, &len)) == NULL)
		return NULL;
	fprintf(f, "; towtank calibration record (format 1), written by tank calib fit.\n");
	fprintf(f, "; value = c0 + c1 x + ... with x the instrument output (input);\n");
	fprintf(f, "; residual_sd, max_error, hysteresis, u_b, u_k2 in the unit below.\n");
	fprintf(f, "[calibration]\n");
	fprintf(f, "format = 1\n");
	fprintf(f, "id = %s\n", id);
	fprintf(f, "instrument = %s\n", pts->instrument);
	fprintf(f, "quantity = %s\n", pts->quantity);
	fprintf(f, "unit = %s\n", pts->unit);
	fprintf(f, "input = %s\n", pts->input == CALIB_INPUT_COUNTS ? "counts" : "volts");
	fprintf(f, "date = %s\n", pts->date);
	if (pts->op[0])
		fprintf(f, "operator = %s\n", pts->op);
	if (pts->note[0])
		fprintf(f, "note = %s\n", pts->note);
	if (points_file != NULL && points_file[0])
		fprintf(f, "points_file = %s\n", points_file);
	fprintf(f, "fitted_by = tank calib fit (towtank %s)\n", TOWTANK_VERSION);
	fprintf(f, "\n[model]\n");
	fprintf(f, "kind = polynomial\n");
	fprintf(f, "order = %d\n", fit->order);
	fprintf(f, "coef = ");
	for (j = 0; j <= fit->order; j++)
		fprintf(f, "%s%.*g", j ? ", " : "", REC_COEF_DIGITS, fit->coef[j]);
	fprintf(f, "\n");
	for (j = 0; j <= fit->order; j++) {
		fprintf(f, "cov%d = ", j);
		for (k = 0; k <= fit->order; k++)
			fprintf(f, "%s%.*g", k ? ", " : "", REC_COEF_DIGITS, fit->cov[j][k]);
		fprintf(f, "\n");
	}
	fprintf(f, "dof = %d\n", fit->dof);
	fprintf(f, "residual_sd = %.*g\n", REC_FIG_DIGITS, fit->residual_sd);
	fprintf(f, "max_error = %.*g\n", REC_FIG_DIGITS, fit->max_error);
	fprintf(f, "max_residual_limit = %.*g\n", REC_FIG_DIGITS, fit->max_residual_limit);
	if (isnan(fit->hysteresis))
		fprintf(f, "hysteresis = n/a\n");
	else
		fprintf(f, "hysteresis = %.*g\n", REC_FIG_DIGITS, fit->hysteresis);
	fprintf(f, "hysteresis_pairs = %d\n", fit->hysteresis_pairs);
	fprintf(f, "u_b = %.*g\n", REC_FIG_DIGITS, fit->u_b);
	fprintf(f, "u_k2 = %.*g\n", REC_FIG_DIGITS, fit->u_k2);
	fprintf(f, "rcond = %.6g\n", fit->rcond);
	fprintf(f, "range_lo = %.*g\n", REC_FIG_DIGITS, fit->range_lo);
	fprintf(f, "range_hi = %.*g\n", REC_FIG_DIGITS, fit->range_hi);
	fprintf(f, "input_lo = %.*g\n", REC_FIG_DIGITS, fit->input_lo);
	fprintf(f, "input_hi = %.*g\n", REC_FIG_DIGITS, fit->input_hi);
	fprintf(f, "\n[points]\n");
	fprintf(f, "; applied, input, direction\n");
	for (i = 0; i < pts->n; i++) {
		const struct calib_point *pt = &pts->p[i];

		fprintf(f, "p%03zu = %.*g, %.*g%s\n", i + 1, REC_FIG_DIGITS, pt->applied,
		    REC_FIG_DIGITS, pt->input,
		    pt->dir == CALIB_DIR_UP ? ", up" : pt->dir == CALIB_DIR_DOWN ? ", down" : "");
	}
	if (fclose(f) != 0) {
		free(buf);
		return NULL;
	}
	return buf;
}
