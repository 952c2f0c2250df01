/*
 * figures.c - the report's figures, drawn by gnuplot (see report.h).
 *
 * Each figure is one gnuplot script built in memory: the data as inline
 * datablocks (numbers only, printed with %.9g so the plot shows what was
 * computed), then the same plot once per terminal (pngcairo, svg,
 * pdfcairo).  Figures are written to fixed names in the output directory,
 * which is gnuplot's working directory, so no path ever appears in a
 * script; the only user text (run notes in titles) passes gnuplot_quote().
 *
 * The comparison figures follow the seed's Figs 13 and 14: test points
 * with error bars of U = 2u, the prediction as a line, against Fn_vol.
 */
#include "report/report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common/util.h"
#include "report/gnuplot.h"

static const char *const terms[][2] = {
	{ "pngcairo size 960,640 font 'DejaVu Sans,11'", "png" },
	{ "svg size 960,640 font 'DejaVu Sans,11' background rgb 'white'", "svg" },
	{ "pdfcairo size 16cm,10.5cm font 'DejaVu Sans,9'", "pdf" },
};

#define NUM_FMT "%.9g"

static void
num(FILE *f, double v)
{
	fprintf(f, NUM_FMT, v);
}

/*
 * Run one figure's script, then check that it wrote what it names: base
 * with each of the n_ext extensions, non-empty.  A gnuplot (or a
 * $TANK_GNUPLOT substitute) can exit 0 without writing a file, and the
 * report would then go out without the figure.
 */
static int
run_script(char *buf, size_t len, const char *dir, const char *what, size_t n_ext,
    struct util_err *err)
{
	char warn[200], path[4096];
	struct stat st;
	size_t t;
	int rc = gnuplot_run(dir, buf, len, warn, sizeof warn, err);

	if (rc != 0) {
		char tmp[sizeof err->msg];
		memcpy(tmp, err->msg, sizeof tmp);
		snprintf(err->msg, sizeof err->msg, "%.40s: %.270s", what, tmp);
		return rc;
	}
	if (warn[0])
		fprintf(stderr, "tank report: gnuplot (%s): %s\n", what, warn);
	for (t = 0; t < n_ext; t++) {
		snprintf(path, sizeof path, "%s/%s.%s", dir, what, terms[t][1]);
		if (stat(path, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0)
			return util_err_set(err, NULL, 0, NULL, "figure %s.%s: gnuplot exited 0 but "
			    "did not write it", what, terms[t][1]);
	}
	return 0;
}

enum quantity { Q_RW, Q_TRIM };

/* One comparison figure, model or ship scale, resistance or trim. */
static int
write_compare(const struct report_data *d, int ship, enum quantity q, const char *base,
    const char *dir, struct util_err *err)
{
	const struct report_curve *c = ship ? &d->pred_ship : &d->pred_model;
	char *buf = NULL;
	size_t len = 0, i, t, ntest = 0;
	FILE *f;
	int rc, have_curve, have_air, pass;
	double lo = 0, hi = 0;	/* the R/W range every test point and error bar needs */

	if ((f = open_memstream(&buf, &len)) == NULL)
		return util_err_set(err, dir, 0, NULL, "out of memory");
	fprintf(f, "set encoding utf8\n$TEST << EOD\n");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		double x, y, dy;
		if (!r->usable || (ship && !r->ship_ok))
			continue;
		x = ship ? r->ship.fn_vol : r->nd.fn_vol;
		if (q == Q_RW) {
			y = ship ? r->ship.r_over_w : r->nd.r_over_w;
			dy = 2 * (ship ? r->ship_u_r_over_w : r->u_r_over_w);
		} else {
			y = r->trim_deg;
			dy = 2 * r->u_trim_deg;
		}
		if (!isfinite(x) || !isfinite(y))
			continue;
		num(f, x); fputc(' ', f); num(f, y); fputc(' ', f);
		num(f, isfinite(dy) ? dy : 0); fputc('\n', f);
		if (isfinite(dy)) {
			lo = fmin(lo, y - fabs(dy));
			hi = fmax(hi, y + fabs(dy));
		}
		lo = fmin(lo, y);
		hi = fmax(hi, y);
		ntest++;
	}
	/*
	 * The prediction in two blocks: on the water ($PRED) and airborne
	 * ($AIR, the hull clear and R/W the air drag alone).  Drawn as one
	 * line the airborne stretch, after the gap of speeds with no
	 * equilibrium, read as the same curve dropping; it gets its own dash
	 * type and legend entry.  A blank line is a gap, not a line through
	 * a failed or other-phase point.
	 */
	have_curve = have_air = 0;
	for (pass = 0; pass < 2; pass++) {
		fprintf(f, "EOD\n%s << EOD\n", pass ? "$AIR" : "$PRED");
		for (i = 0; i < c->n; i++) {
			double y = q == Q_RW ? c->r_over_w[i] : c->trim_deg[i];
			int air = c->airborne != NULL && c->airborne[i];
			if (!isfinite(c->fn_vol[i]) || !isfinite(y) || air != pass) {
				fputc('\n', f);
				continue;
			}
			num(f, c->fn_vol[i]); fputc(' ', f); num(f, y); fputc('\n', f);
			lo = fmin(lo, y);
			hi = fmax(hi, y);
			*(pass ? &have_air : &have_curve) = 1;
		}
	}
	fprintf(f, "EOD\n");
	fprintf(f, "set xlabel 'Fn_{vol}'\nset ylabel %s\n",
	    q == Q_RW ? "'R/W'" : "'trim (deg)'");
	fprintf(f, "set title %s\n", q == Q_RW ?
	    (ship ? "'Resistance to weight, full scale (2-D extrapolation)'" :
		"'Resistance to weight, model scale'") :
	    (ship ? "'Running trim against full-scale prediction'" : "'Running trim, model scale'"));
	/*
	 * The key goes below the graph: inside it, opaque, it covered the
	 * trim curve's hump and any point near the top left (a hump at lower
	 * Fn_vol, a heavier craft's R/W).
	 */
	fprintf(f, "set grid\nset key below center horizontal box\nset xrange [0:*]\n");
	/*
	 * R/W starts at 0 so the curves read from the axis, unless a point or
	 * its error bar lies below (noise at the lowest speed, or an extrapolated
	 * C_TS < 0): gnuplot silently drops a point outside a fixed range, so
	 * the floor then goes below the lowest one, with a 3 % margin.  A trim
	 * may be negative (bow down) and autoscales.
	 */
	if (q == Q_RW) {
		fprintf(f, "set yrange [");
		num(f, lo < 0 ? lo - 0.03 * (hi - lo) : 0);
		fprintf(f, ":*]\n");
	}
	if (!have_curve && !have_air && !ntest)	/* gnuplot refuses a plot with no point: draw the frame */
		fprintf(f, "set xrange [0:1]\nset yrange [0:1]\nset key off\n"
		    "set label 1 'no data: no vehicle to compare with, or no usable run' "
		    "at graph 0.5, 0.5 center\n");
	fprintf(f, "set bars small\n");
	for (t = 0; t < UTIL_ARRAY_LEN(terms); t++) {
		fprintf(f, "set terminal %s\nset output '%s.%s'\n", terms[t][0], base, terms[t][1]);
		fprintf(f, "plot ");
		if (have_curve)
			fprintf(f, "$PRED using 1:2 with lines lw 2 lc rgb '#c03020' title %s%s",
			    ship ? "'semi-empirical method, full scale'" :
				"'semi-empirical method, model scale'",
			    ntest || have_air ? ", " : "");
		if (have_air)
			fprintf(f, "$AIR using 1:2 with lines lw 2 dt 2 lc rgb '#c03020' title "
			    "'semi-empirical method, airborne (hull clear: %s)'%s", q == Q_RW ?
			    "R is the air drag" : "trim set by the wings", ntest ? ", " : "");
		if (ntest)
			fprintf(f, "$TEST using 1:2:3 with yerrorbars pt 7 ps 1.1 lc rgb '#1a4f9c' "
			    "title %s", !ship ? "'towing tank (U = 2u)'" : q == Q_RW ?
			    "'towing tank, extrapolated (U = 2u)'" :
			    "'towing tank, trim as measured (U = 2u)'");
		if (!have_curve && !have_air && !ntest)
			fprintf(f, "-1 notitle");
		fprintf(f, "\nunset output\n");
	}
	if (fclose(f) != 0) {
		free(buf);
		return util_err_set(err, dir, 0, NULL, "out of memory");
	}
	rc = run_script(buf, len, dir, base, UTIL_ARRAY_LEN(terms), err);
	free(buf);
	return rc;
}

/* Point k of a channel joins the line from point k - 1: both numbers, no gap between. */
static int
history_joins(const double *v, const unsigned char *gap, size_t k)
{
	return k > 0 && isfinite(v[k]) && isfinite(v[k - 1]) && !(gap && gap[k]);
}

/*
 * One channel's plotted points as datablock $Cc: "t v iso" rows, a blank
 * line wherever the samples have no number (gnuplot starts a new line
 * there: a NaN point, or a gap flag where decimation left NaN samples
 * out), no row for a point with no number.  iso is 1 for a number alone
 * between two gaps, which `with lines` draws as nothing: the plot marks
 * those as points.  The same point twice (a bucket whose two extremes
 * are one sample) is one row.  Returns the count of iso points, -1 when
 * the channel has no number at all.
 */
static long
history_block(FILE *f, int c, const double *t, const double *v, const unsigned char *gap,
    size_t n)
{
	size_t k, j;
	long n_iso = 0;
	int wrote = 0, iso;

	fprintf(f, "$C%d << EOD\n", c);
	for (k = 0; k < n; k++) {
		if (!isfinite(v[k]))
			continue;
		if (history_joins(v, gap, k) && t[k] == t[k - 1] && v[k] == v[k - 1])
			continue;
		iso = 0;
		if (!history_joins(v, gap, k)) {
			iso = 1;
			for (j = k + 1; iso && j < n && history_joins(v, gap, j); j++)
				iso = t[j] == t[j - 1] && v[j] == v[j - 1];
			if (wrote)
				fputc('\n', f);
		}
		num(f, t[k]);
		fputc(' ', f);
		num(f, v[k]);
		fprintf(f, " %d\n", iso);
		n_iso += iso;
		wrote = 1;
	}
	fprintf(f, "EOD\n");
	return wrote ? n_iso : -1;
}

/*
 * The time histories' margin each side, as a fraction of the run's span
 * (t) and of each panel's spread (y).  gnuplot's autoscale ends an axis
 * at the first or last scan, or at the least or greatest number, when it
 * falls on a tic (t = 0 always does), and a number alone there, drawn as
 * a point, sat on the frame half hidden.  2 % of the 960 px figure's plot
 * area is about 17 px, clear of a point (ps 0.5) and the frame; of a
 * panel's 190-200 px plot height (gnuplot's GPVAL_TERM_YMIN/YMAX), about
 * 4 px, still clear of the point (checked by eye on a rendered PNG).  All
 * panels take the same t range, so their times line up as their left
 * margin makes the shaded windows do.
 */
#define HISTORY_MARGIN 0.02

/* 1 when [lo, hi] has finite ends that NUM_FMT prints apart, lo first. */
static int
printed_apart(double lo, double hi)
{
	char a[40], b[40];

	if (!isfinite(lo) || !isfinite(hi))
		return 0;
	snprintf(a, sizeof a, NUM_FMT, lo);
	snprintf(b, sizeof b, NUM_FMT, hi);
	return strtod(a, NULL) < strtod(b, NULL);
}

/*
 * [*lo, *hi] widened by HISTORY_MARGIN of its span each side, for a "set
 * range": 1, or 0 (autoscale) where there is no finite number in it.
 * The ends go out with NUM_FMT's 9 digits, so numbers that differ only
 * past them (2 and the next double) gave [2:2], which gnuplot refuses
 * ("Can't plot with an empty y range!").  Such a range, and one value
 * alone (a run the carriage never left rest in), is widened as gnuplot
 * widens an empty range: 1 each side of 0, 1 % of the value otherwise
 * (axis.c's FIXUP_RANGE__WIDEN_ZERO_ABS and _NONZERO_REL).  Left to
 * autoscale, gnuplot drew the same axis but said "Warning: empty y range
 * [0:0], adjusting to [-1:1]", which tank report passed on to the user
 * for each such run.  An end past DBL_MAX would print "inf", an
 * undefined variable to gnuplot (which plots no number that large either
 * way: autoscale then says "all points y value undefined").
 */
static int
history_widen(double *lo, double *hi)
{
	double m, c, w;

	if (!(*hi >= *lo) || !isfinite(*lo) || !isfinite(*hi))
		return 0;
	m = HISTORY_MARGIN * (*hi - *lo);
	if (printed_apart(*lo - m, *hi + m)) {
		*lo -= m;
		*hi += m;
		return 1;
	}
	c = *lo;
	w = c == 0.0 ? 1.0 : 0.01 * fabs(c);
	if (!printed_apart(c - w, c + w))
		return 0;
	*lo = c - w;
	*hi = c + w;
	return 1;
}

/*
 * The x range of a time history: from the first to the last time any
 * channel has, widened by HISTORY_MARGIN.  0 (autoscale) when there is
 * no span (report_figures_write draws no history of fewer than 2 scans).
 */
static int
history_xrange(const double *const ct[3], const double *const cv[3], size_t n, double *lo,
    double *hi)
{
	size_t k;
	int p;

	*lo = INFINITY;
	*hi = -INFINITY;
	for (p = 0; p < 3; p++)
		for (k = 0; cv[p] && k < n; k++)
			if (isfinite(ct[p][k])) {
				*lo = fmin(*lo, ct[p][k]);
				*hi = fmax(*hi, ct[p][k]);
			}
	return history_widen(lo, hi);
}

/*
 * The y range of one panel: its channel's least and greatest number,
 * widened by HISTORY_MARGIN of their spread each side, as the t axis
 * is.  gnuplot's y autoscale ends the axis at an extreme that falls on a
 * tic, and a number alone there (a point) sat on the top or bottom frame.
 * A channel of one value is in the middle of the range history_widen
 * gives it.
 */
static int
history_yrange(const double *v, size_t n, double *lo, double *hi)
{
	size_t k;

	*lo = INFINITY;
	*hi = -INFINITY;
	for (k = 0; k < n; k++)
		if (isfinite(v[k])) {
			*lo = fmin(*lo, v[k]);
			*hi = fmax(*hi, v[k]);
		}
	return history_widen(lo, hi);
}

/* Time history of one run: speed, drag and trim, the steady window shaded. */
static int
write_history(const struct report_run *r, const char *dir, const char *base, struct util_err *err)
{
	const struct report_series *h = &r->hist;
	const double *ct[3] = { h->t_s, h->drag_t_s, h->trim_t_s };
	const double *cv[3] = { h->speed_mps, h->drag_n, h->trim_deg };
	const unsigned char *cg[3] = { h->speed_gap, h->drag_gap, h->trim_gap };
	long n_iso[3] = { 0, 0, 0 };
	char *buf = NULL, title[200];
	size_t len = 0;
	FILE *f;
	double x_lo, x_hi, y_lo, y_hi;
	int rc, panels = 1 + (h->drag_n != NULL) + (h->trim_deg != NULL), p;
	int has_x = history_xrange(ct, cv, h->n, &x_lo, &x_hi);

	if ((f = open_memstream(&buf, &len)) == NULL)
		return util_err_set(err, dir, 0, NULL, "out of memory");
	fprintf(f, "set encoding utf8\n");
	/* Each channel its own block: a decimated channel's extremes are at their own scans. */
	for (p = 0; p < 3; p++)
		if (cv[p])
			n_iso[p] = history_block(f, p, ct[p], cv[p], cg[p], h->n);
	fprintf(f, "set terminal pngcairo size 960,%d font 'DejaVu Sans,10'\n", 220 * panels + 60);
	fprintf(f, "set output '%s.png'\n", base);
	snprintf(title, sizeof title, "Run %d (id %ld)%s%s", r->seq, r->run_id,
	    r->note && r->note[0] ? ": " : "", r->note ? r->note : "");
	fprintf(f, "set multiplot layout %d,1 title ", panels);
	gnuplot_quote(f, title);
	/* One left margin for every panel, so the shaded windows line up. */
	fprintf(f, " noenhanced\nset grid\nset key off\nset lmargin 10\n");
	if (has_x) {
		fprintf(f, "set xrange [");
		num(f, x_lo);
		fputc(':', f);
		num(f, x_hi);
		fprintf(f, "]\n");
	}
	if (isfinite(r->t1_s) && isfinite(r->t2_s) && r->t2_s > r->t1_s) {
		fprintf(f, "set object 1 rectangle from ");
		num(f, r->t1_s);
		fprintf(f, ", graph 0 to ");
		num(f, r->t2_s);
		fprintf(f, ", graph 1 behind fillcolor rgb '%s' fillstyle solid 0.35 noborder\n",
		    r->window_operator ? "#f0c060" : "#8fb8ef");
	}
	for (p = 0; p < 3; p++) {
		if ((p == 1 && !h->drag_n) || (p == 2 && !h->trim_deg))
			continue;
		fprintf(f, "set ylabel '%s'\n", p == 0 ? "speed (m/s)" : p == 1 ? "drag (N)" : "trim (deg)");
		if (p == 2 || (p == 1 && !h->trim_deg) || (p == 0 && panels == 1))
			fprintf(f, "set xlabel 't (s)'\n");
		if (n_iso[p] < 0) {
			/* gnuplot refuses a plot with no point ("all points y value undefined") */
			fprintf(f, "set yrange [0:1]\nset label 2 'no data: no sample of this channel "
			    "has a number' at graph 0.5, 0.5 center\nplot -1\nunset label 2\n"
			    "set autoscale y\n");
			continue;
		}
		if (history_yrange(cv[p], h->n, &y_lo, &y_hi)) {
			fprintf(f, "set yrange [");
			num(f, y_lo);
			fputc(':', f);
			num(f, y_hi);
			fprintf(f, "]\n");
		} else
			fprintf(f, "set autoscale y\n");
		fprintf(f, "plot $C%d using 1:2 with lines lc rgb '#1a4f9c'", p);
		if (n_iso[p] > 0)	/* a number alone between gaps, which a line does not show */
			fprintf(f, ", $C%d using 1:($3 > 0 ? $2 : NaN) with points pt 7 ps 0.5 "
			    "lc rgb '#1a4f9c'", p);
		fputc('\n', f);
	}
	fprintf(f, "unset multiplot\nunset output\n");
	if (fclose(f) != 0) {
		free(buf);
		return util_err_set(err, dir, 0, NULL, "out of memory");
	}
	rc = run_script(buf, len, dir, base, 1, err);	/* terms[0]: png */
	free(buf);
	return rc;
}

int
report_figures_write(const struct report_data *d, const char *dir,
    void (*progress)(const char *what), struct util_err *err)
{
	char base[64], msg[96];
	size_t i;

	if (write_compare(d, 0, Q_RW, "resistance", dir, err) != 0 ||
	    write_compare(d, 0, Q_TRIM, "trim", dir, err) != 0)
		return -1;
	if (progress)
		progress("figures resistance, trim");
	if (write_compare(d, 1, Q_RW, "resistance_ship", dir, err) != 0 ||
	    write_compare(d, 1, Q_TRIM, "trim_ship", dir, err) != 0)
		return -1;
	if (progress)
		progress("figures resistance_ship, trim_ship");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (r->hist.n < 2)
			continue;
		snprintf(base, sizeof base, "run_%03d", r->seq);
		if (write_history(r, dir, base, err) != 0)
			return -1;
		if (progress) {
			snprintf(msg, sizeof msg, "time history of run %d (%zu of %zu)", r->seq, i + 1,
			    d->n_runs);
			progress(msg);
		}
	}
	return 0;
}
