/*
 * session.c - reduce and compare the runs of a stored session (see
 * session.h).
 *
 * For each run: raw counts of every channel are read in scan order and
 * converted through the channel's own chain (board converter, the
 * calibration stored with the run, the at-rest zero), so a re-calibrated
 * run reduces with its new calibration; the steady window is detected on
 * speed and drag, or taken from the operator's override; every channel
 * gets mean, sd, steadiness, N_eff and u; the run's water comes from its
 * own temperature channel when it has one, else from the session's
 * measured temperature (ITTC tables, model/water.h).
 *
 * The comparison evaluates the model at each run's measured mean speed
 * and water, never at the nominal speed: a carriage 1 % off its set point
 * moves R/W by about 2 %, as much as the effects being validated.
 *
 * Reference quantities: Fn_L on the static waterline length; C_T, Re and
 * C_F on the static wetted area and L_WL below planing, and on the running
 * wetted area and length of the model-scale prediction where that is
 * planing (compare_run says why).  The full-scale extrapolation uses the
 * same area scaled by lambda^2 and length by lambda, so it is the ITTC 2-D
 * method with a stated reference surface (runs.csv, comparison.csv).
 */
#include "report/session.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "common/util.h"
#include "db/db.h"
#include "db/db_calib.h"
#include "db/db_reduce.h"
#include "model/predict.h"
#include "model/water.h"

#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

void
report_opts_default(struct report_opts *o)
{
	memset(o, 0, sizeof *o);
	o->group_tol_mps = 0.02;
	o->curve_points = 120;
	o->want_prediction = 1;
	reduce_window_opts_default(&o->win);
	reduce_stats_opts_default(&o->stats);
}

size_t
report_usable_runs(const struct report_data *d)
{
	size_t i, n = 0;

	for (i = 0; i < d->n_runs; i++)
		n += d->runs[i].usable != 0;
	return n;
}

static char *
dup_or_empty(const char *s)
{
	return strdup(s ? s : "");
}

static void
progress(const struct report_opts *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
progress(const struct report_opts *o, const char *fmt, ...)
{
	char buf[256];
	va_list ap;

	if (o->progress == NULL)
		return;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	o->progress(buf);
}

/* One channel of a run in engineering units. */
struct chan_data {
	struct db_channel meta;
	double *v;			/* n values, in unit */
	uint32_t *counts;		/* the n raw counts (for the clip check) */
	size_t n;
	/*
	 * The calibration (owned; NULL for an uncalibrated channel) and the
	 * chain through it: the calibration's part of u depends on the window's
	 * mean input and the zero (calib_u_value), so it is worked out at the
	 * window, not once per channel.
	 */
	struct calib *cal;
	struct calib_chain chain;
	int64_t first_scan;
	char calib_date[32];		/* the record's own date, "" without one */
	/*
	 * What the values are in after conversion, and the factor that took them
	 * there from the calibration's own unit (stored statistics are divided
	 * back by it, so channel_stats stays in the unit of its channel row).
	 */
	char unit[64];
	double factor, origin;		/* value = (calibrated - origin) * factor */
	/* 0 when a result quantity (speed, drag, trim, temperature) is in a unit it cannot take. */
	int unit_ok;
	char unit_why[192];
	/* u_A of the at-rest zero subtracted from every value, in unit (0: no zero record). */
	double u_zero;
};

static int
quantity_is(const struct db_channel *c, const char *q)
{
	return strcmp(c->quantity, q) == 0;
}

/* Add a calibration to the report's list once; date is the record's own (may be NULL). */
static void
note_calib(struct report_data *d, struct db *db, const char *id, const char *date)
{
	struct db_calibration c;
	struct report_calib_ref *nc;
	size_t i;

	if (id[0] == '\0')
		return;
	for (i = 0; i < d->n_calibs; i++)
		if (strcmp(d->calibs[i].id, id) == 0)
			return;
	if ((nc = realloc(d->calibs, (d->n_calibs + 1) * sizeof *nc)) == NULL)
		return;
	d->calibs = nc;
	nc = &d->calibs[d->n_calibs++];
	memset(nc, 0, sizeof *nc);
	snprintf(nc->id, sizeof nc->id, "%s", id);
	if (db_calibration_get(db, id, &c, NULL) == 0) {
		snprintf(nc->instrument, sizeof nc->instrument, "%s", c.instrument);
		snprintf(nc->quantity, sizeof nc->quantity, "%s", c.quantity);
		snprintf(nc->unit, sizeof nc->unit, "%s", c.unit);
		snprintf(nc->date, sizeof nc->date, "%.31s", c.created_utc);
	}
	if (date != NULL && date[0])
		snprintf(nc->date, sizeof nc->date, "%.31s", date);
}

/*
 * Conversion and label for a channel of quantity q whose values come in
 * unit.  Quantities other than speed, drag, trim, temperature and heave
 * keep their unit (factor 1, origin 0, returns 0); one of those in an
 * unknown unit returns -1 with why (a heave channel's -1 keeps its own
 * unit, factor 1, and does not leave the run out: no result needs it).
 */
static int
unit_resolve(const char *q, const char *unit, double *factor, double *origin, char *label,
    size_t label_len, char *why, size_t why_len)
{
	static const char *const wanted[] = { "N, kgf or lbf", "m/s, km/h, kn, cm/s or mm/s",
		"deg or rad", "C, degC, K, degF or F", "m, cm or mm" };
	static const char *const qs[] = { "drag", "speed", "trim", "temperature", "heave" };
	const char *inside;
	size_t i;

	if (calib_unit_to_inside(q, unit, factor, origin, &inside) >= 0) {
		snprintf(label, label_len, "%s", inside);
		return 0;
	}
	snprintf(label, label_len, "%s", unit);
	for (i = 0; i < UTIL_ARRAY_LEN(qs); i++)
		if (strcmp(qs[i], q) == 0)
			snprintf(why, why_len, "values in '%.40s', not a unit of %s (accepted: %s)", unit, qs[i],
			    wanted[i]);
	return -1;
}

/*
 * The zero subtracted from a channel is the mean of its at-rest record, an
 * independent input of value = f(V) - f(V_0), so its own Type A
 * uncertainty enters u with the sensitivity |f'(V_0)| (ISO GUM 5.1.2).  The
 * record's counts are stored: u_A(V_0) = s / sqrt(N_eff) over them, the
 * same N_eff rule as the window's.  *u (in the calibration's unit) is 0 when
 * the run has no zero record or the record has no channel of this name (a
 * zero given by hand carries no samples).  z holds the zero record's
 * channel list, read at the first zeroed channel of the run and kept for
 * the others (the caller frees z->ch).
 */
struct zero_chans {
	int64_t run_id;			/* the run's zero record, <= 0: none */
	int listed;
	struct db_channel *ch;
	size_t n;
};

static int
zero_u_a(struct db *db, const struct db_channel *meta, struct zero_chans *z,
    const struct calib_chain *chain, const struct reduce_stats_opts *so, double *u, char *why,
    size_t why_len)
{
	struct util_err e;
	struct reduce_stats st;
	uint32_t *counts = NULL;
	double *volts = NULL, h, slope;
	int64_t first = 0, zero_run_id = z->run_id;
	size_t n = 0, i;
	int rc = -1, idx = -1;

	util_err_clear(&e);
	*u = 0;
	if (!chain->has_zero || zero_run_id <= 0)
		return 0;
	if (!z->listed) {
		struct db_run zr;

		/*
		 * The record named must be one: a missing one gave no zero
		 * uncertainty at all, and a run named as its own zero record
		 * (or another run) its whole speed profile's scatter as the
		 * zero's (U of run 2's speed 0.28 m/s where 0.004).
		 */
		if (db_run_get(db, zero_run_id, &zr, &e) != 0) {
			snprintf(why, why_len, "runs.zero_run_id %lld: %s", (long long)zero_run_id,
			    e.msg);
			goto out;
		}
		if (strcmp(zr.kind, "zero") != 0) {
			snprintf(why, why_len, "runs.zero_run_id %lld: a '%s', not a zero record (the "
			    "database was edited or is damaged)", (long long)zero_run_id, zr.kind);
			goto out;
		}
		if (db_channel_list(db, zero_run_id, &z->ch, &z->n, &e) != 0) {
			snprintf(why, why_len, "channel %s: zero record %lld: %s", meta->name,
			    (long long)zero_run_id, e.msg);
			goto out;
		}
		z->listed = 1;
	}
	for (i = 0; i < z->n && idx < 0; i++)
		if (strcmp(z->ch[i].name, meta->name) == 0)
			idx = z->ch[i].idx;
	if (idx < 0) {
		rc = 0;
		goto out;
	}
	if (db_channel_read(db, zero_run_id, idx, 0, &counts, &n, &first, &e) != 0) {
		snprintf(why, why_len, "channel %s: zero record %lld: %s", meta->name,
		    (long long)zero_run_id, e.msg);
		goto out;
	}
	if (n < 2) {
		rc = 0;
		goto out;
	}
	if ((volts = malloc(n * sizeof *volts)) == NULL) {
		snprintf(why, why_len, "out of memory");
		goto out;
	}
	for (i = 0; i < n; i++)
		volts[i] = calib_conv_to_volts(&chain->conv, (double)counts[i]);
	if (reduce_stats_compute(volts, n, 0.0, so, &st) != 0) {
		snprintf(why, why_len, "channel %s: zero record %lld: no statistics", meta->name,
		    (long long)zero_run_id);
		goto out;
	}
	/* Central difference of the calibration at the zero: exact for a line,
	 * O(h^2) for a polynomial, h far below any calibration's curvature. */
	h = 1e-3 * fmax(1.0, fabs(chain->zero_volts));
	slope = (calib_chain_reading_volts(chain, chain->zero_volts + h) -
	    calib_chain_reading_volts(chain, chain->zero_volts - h)) / (2 * h);
	*u = fabs(slope) * st.u_a;
	rc = isfinite(*u) ? 0 : -1;
	if (rc != 0)
		snprintf(why, why_len, "channel %s: zero record %lld: u not finite", meta->name,
		    (long long)zero_run_id);
out:
	free(counts);
	free(volts);
	return rc;
}

/*
 * Read and convert one channel.  -1 with why filled (the run is then
 * unusable, the session goes on); the database error text is kept.
 */
static int
chan_load(struct db *db, const struct db_channel *meta, struct zero_chans *zero,
    const struct reduce_stats_opts *so, struct chan_data *cd, char *why, size_t why_len)
{
	struct util_err e;
	struct calib *cal = NULL;
	struct calib_chain chain;
	uint32_t *counts = NULL;
	char buf[400];
	size_t i;
	int rc = -1;

	util_err_clear(&e);
	memset(cd, 0, sizeof *cd);
	cd->factor = 1.0;
	cd->origin = 0.0;
	cd->meta = *meta;
	/* The chain exactly as every reader of stored values builds it (db_calib.h). */
	if (db_calib_chain(db, meta, &chain, &cal, &e) != 0) {
		snprintf(why, why_len, "channel %s: %s", meta->name, util_err_str(&e, buf, sizeof buf));
		goto out;
	}
	if (cal != NULL) {
		snprintf(cd->calib_date, sizeof cd->calib_date, "%.31s",
		    calib_date(cal) ? calib_date(cal) : "");
	}
	if (db_channel_read(db, meta->run_id, meta->idx, 0, &counts, &cd->n, &cd->first_scan,
	    &e) != 0) {
		snprintf(why, why_len, "channel %s: %s", meta->name, e.msg);
		goto out;
	}
	if ((cd->v = malloc((cd->n ? cd->n : 1) * sizeof *cd->v)) == NULL) {
		snprintf(why, why_len, "out of memory");
		goto out;
	}
	/*
	 * Values leave the chain in the calibration's unit, or in volts without
	 * one (whatever the channel row says); speed, drag, trim and water
	 * temperature are brought to m/s, N, degrees and degrees Celsius here,
	 * or the channel is marked as unusable for a result.
	 */
	cd->unit_ok = unit_resolve(meta->quantity, cal != NULL ? calib_unit(cal) : "V",
	    &cd->factor, &cd->origin, cd->unit, sizeof cd->unit, cd->unit_why,
	    sizeof cd->unit_why) == 0;
	/*
	 * tankd stores "V" for every uncalibrated channel; a row saying C
	 * without a record is hand-made or damaged, and its volts read 1:1 as
	 * degrees would become the run's water.  Said as such, not as "values
	 * in 'V'", since the row claims otherwise.
	 */
	if (cal == NULL && quantity_is(meta, "temperature") && strcmp(meta->unit, "V") != 0)
		snprintf(cd->unit_why, sizeof cd->unit_why, "a thermometer's volts are not a "
		    "temperature, whatever its row's unit '%.40s' says", meta->unit);
	/* value(raw) - value(zero) is a temperature difference, not the water's. */
	if (cd->unit_ok && quantity_is(meta, "temperature") && chain.has_zero) {
		cd->unit_ok = 0;
		snprintf(cd->unit_why, sizeof cd->unit_why, "an at-rest zero is subtracted "
		    "(zero_volts %.6g V), so it reads a temperature difference, not the water's",
		    chain.zero_volts);
	}
	for (i = 0; i < cd->n; i++)
		cd->v[i] = (calib_chain_value(&chain, (double)counts[i]) - cd->origin) * cd->factor;
	if (zero_u_a(db, meta, zero, &chain, so, &cd->u_zero, why, why_len) != 0)
		goto out;
	cd->u_zero *= cd->factor;
	cd->counts = counts;
	counts = NULL;
	cd->chain = chain;
	cd->cal = cal;
	cd->chain.cal = cal;
	cal = NULL;
	rc = 0;
out:
	free(counts);
	calib_free(cal);
	if (rc != 0) {
		free(cd->v);
		cd->v = NULL;
	}
	return rc;
}

static void
chans_free(struct chan_data *c, size_t n)
{
	size_t i;

	for (i = 0; c && i < n; i++) {
		free(c[i].v);
		free(c[i].counts);
		calib_free(c[i].cal);
	}
	free(c);
}

/*
 * The scans of one channel's bucket [i0, i1) holding its two extremes, the
 * earlier one first (NaN samples skipped; i0 and i1 - 1, both NaN, when the
 * bucket has no number).
 */
static void
bucket_extremes(const double *v, size_t i0, size_t i1, size_t *first, size_t *second)
{
	size_t i, imin = i1, imax = i1;

	for (i = i0; i < i1; i++) {
		if (isnan(v[i]))
			continue;
		if (imin == i1 || v[i] < v[imin])
			imin = i;
		if (imax == i1 || v[i] > v[imax])
			imax = i;
	}
	if (imin == i1) {
		*first = i0;
		*second = i1 - 1;
		return;
	}
	*first = imin <= imax ? imin : imax;
	*second = imin <= imax ? imax : imin;
}

/*
 * One channel's m plotted points of its n samples (n > m = 2 nb + 2), each
 * a sample at its own scan's time: sample 0, each of nb buckets of the
 * samples between as its two extremes, sample n - 1.
 */
/*
 * gap[k] is 1 when a sample with no number lies between the plotted
 * points k - 1 and k (their scans at[k - 1] < at[k], in order): the
 * extremes skip NaN samples, so a bucket mixing numbers and NaN was drawn
 * as one line across its NaN stretch, as if the data were there.
 */
static void
series_channel_point(const double *v, int64_t first_scan, double dt_s, size_t k, size_t at,
    size_t *prev_at, double *t_s, double *out, unsigned char *gap)
{
	size_t i;

	t_s[k] = (double)(first_scan + (int64_t)at) * dt_s;
	out[k] = v[at];
	gap[k] = 0;
	for (i = k > 0 ? *prev_at + 1 : at; i < at && !gap[k]; i++)
		gap[k] = isnan(v[i]) != 0;
	*prev_at = at;
}

static void
series_channel_decimate(const double *v, size_t n, size_t nb, int64_t first_scan, double dt_s,
    double *t_s, double *out, unsigned char *gap)
{
	size_t b, k = 0, at[2], j, prev = 0;

	series_channel_point(v, first_scan, dt_s, k++, 0, &prev, t_s, out, gap);
	for (b = 0; b < nb; b++) {
		/* Bucket b: scans 1 + [(n - 2) b / nb, (n - 2) (b + 1) / nb), at least 2 (n - 2 > 2 nb). */
		size_t i0 = 1 + (size_t)((unsigned long long)(n - 2) * b / nb);
		size_t i1 = 1 + (size_t)((unsigned long long)(n - 2) * (b + 1) / nb);
		bucket_extremes(v, i0, i1, &at[0], &at[1]);
		for (j = 0; j < 2; j++)
			series_channel_point(v, first_scan, dt_s, k++, at[j], &prev, t_s, out, gap);
	}
	series_channel_point(v, first_scan, dt_s, k, n - 1, &prev, t_s, out, gap);
}

int
report_series_decimate(struct report_series *h, const double *speed, const double *drag,
    const double *trim, size_t n, int64_t first_scan, double dt_s)
{
	/*
	 * Every sample when they fit; else the first and last samples as they
	 * are, and each of (REPORT_HIST_MAX - 2) / 2 buckets of the samples
	 * between as its lowest and highest sample, each at its own scan's
	 * time (so each channel has its own times), the earlier first: a
	 * spike, a clipped stretch or the noise band shows at its full height
	 * and where it happened, and the line starts and ends at the run's
	 * true values.  Every stride-th sample alone, as before, dropped
	 * whatever fell between: a one-sample spike in a 50,000-scan run
	 * (stride 17) was gone from the plot 16 times in 17.  The extremes at
	 * their bucket's first and last scans were up to a bucket (34 scans,
	 * 0.17 s in the demo's run 2) from where they happened.
	 */
	size_t nb = n <= REPORT_HIST_MAX ? 0 : (REPORT_HIST_MAX - 2) / 2;
	size_t m = n <= REPORT_HIST_MAX ? n : 2 * nb + 2, k;

	memset(h, 0, sizeof *h);
	if (n == 0)
		return 0;
	h->t_s = malloc(m * sizeof *h->t_s);
	h->speed_mps = malloc(m * sizeof *h->speed_mps);
	h->drag_t_s = drag ? malloc(m * sizeof *h->drag_t_s) : NULL;
	h->drag_n = drag ? malloc(m * sizeof *h->drag_n) : NULL;
	h->trim_t_s = trim ? malloc(m * sizeof *h->trim_t_s) : NULL;
	h->trim_deg = trim ? malloc(m * sizeof *h->trim_deg) : NULL;
	/* every sample is a point when they fit, a NaN one a NaN point: no flags */
	if (m < n) {
		h->speed_gap = malloc(m);
		h->drag_gap = drag ? malloc(m) : NULL;
		h->trim_gap = trim ? malloc(m) : NULL;
	}
	if (!h->t_s || !h->speed_mps || (drag && (!h->drag_t_s || !h->drag_n)) ||
	    (trim && (!h->trim_t_s || !h->trim_deg)) || (m < n && (!h->speed_gap ||
	    (drag && !h->drag_gap) || (trim && !h->trim_gap)))) {
		free(h->t_s);
		free(h->speed_mps);
		free(h->drag_t_s);
		free(h->drag_n);
		free(h->trim_t_s);
		free(h->trim_deg);
		free(h->speed_gap);
		free(h->drag_gap);
		free(h->trim_gap);
		memset(h, 0, sizeof *h);
		return -1;
	}
	h->n = m;
	if (m < n) {
		series_channel_decimate(speed, n, nb, first_scan, dt_s, h->t_s, h->speed_mps,
		    h->speed_gap);
		if (drag)
			series_channel_decimate(drag, n, nb, first_scan, dt_s, h->drag_t_s, h->drag_n,
			    h->drag_gap);
		if (trim)
			series_channel_decimate(trim, n, nb, first_scan, dt_s, h->trim_t_s, h->trim_deg,
			    h->trim_gap);
		return 0;
	}
	for (k = 0; k < n; k++) {
		h->t_s[k] = (double)(first_scan + (int64_t)k) * dt_s;
		h->speed_mps[k] = speed[k];
		if (drag) {
			h->drag_t_s[k] = h->t_s[k];
			h->drag_n[k] = drag[k];
		}
		if (trim) {
			h->trim_t_s[k] = h->t_s[k];
			h->trim_deg[k] = trim[k];
		}
	}
	return 0;
}

/* The time history for the plot (none when out of memory: the plot is left out). */
static void
keep_history(struct report_run *r, const struct chan_data *sp, const struct chan_data *dr,
    const struct chan_data *tr, size_t n, double dt_s)
{
	(void)report_series_decimate(&r->hist, sp->v, dr ? dr->v : NULL, tr ? tr->v : NULL, n,
	    sp->first_scan, dt_s);
}

struct ctx {
	struct db *db;
	const struct report_opts *o;
	struct report_data *d;
	struct vehicle *veh;
	struct vehicle_info mi, fi;	/* model and full scale */
	int have_info;
	enum water_kind kind;
	/* Window rows to store after the loop (one transaction at the end). */
	double *auto_t1, *auto_t2;
	struct db_chan_stats **stats;
	size_t *n_stats;
	size_t n_alloc;			/* entries of the arrays above */
};

/*
 * 1 with why filled when a channel the result is made of holds a count at 0
 * or maxdata inside the window [i1, i2): the converter saturated there, so
 * the mean is not the signal's (a flat saturated drag even passes as
 * steady) and no u covers it.
 */
static int
window_clipped(const struct chan_data *sp, const struct chan_data *dr, const struct chan_data *tr,
    const struct chan_data *tp, size_t i1, size_t i2, char *why, size_t why_len)
{
	const struct chan_data *used[4] = { sp, dr, tr, tp };
	size_t k, i, len = 0;
	int any = 0;

	for (k = 0; k < 4; k++) {
		const struct chan_data *c = used[k];
		size_t n_clip = 0;
		if (c == NULL || c->counts == NULL)
			continue;
		for (i = i1; i < i2; i++)
			n_clip += c->counts[i] == 0 || c->counts[i] >= c->meta.maxdata;
		if (n_clip == 0)
			continue;
		if (len < why_len)
			len += (size_t)snprintf(why + len, why_len - len, "%schannel %s clipped (raw 0 or "
			    "maxdata %u) in %zu of the %zu scans of the steady window",
			    any ? "; " : "", c->meta.name, (unsigned)c->meta.maxdata, n_clip, i2 - i1);
		any = 1;
	}
	return any;
}

/*
 * The calibration's standard uncertainty of the mean value of channel cd
 * over samples [i1, i2), in the channel's unit (*u 0 without a
 * calibration).  The value is f(x) - f(x0) for a zero-subtracted channel,
 * and reading and zero share the fitted coefficients, so the curve term is
 * d'Cd with d = g(x) - g(x0) at the window's mean input x and the zero's
 * input x0 (GUM 5.2, calib_u_value); without a zero it is g(x)'C g(x).
 * The record's u_b, the worst single reading over the fitted range, is
 * short of this near full scale (11-16 % for the example records).  x is
 * the mean of the inputs the record takes (volts or counts): the value of
 * a polynomial's mean input is its mean value only for a line, but the
 * curve term varies smoothly over the few per cent a steady window spans.
 */
static int
chan_u_cal(const struct chan_data *cd, size_t i1, size_t i2, double *u, char *why, size_t why_len)
{
	int counts = 0;
	double x = 0, x0 = NAN;
	size_t i;

	*u = 0;
	if (cd->cal == NULL)
		return 0;
	counts = calib_input_kind(cd->cal) == CALIB_INPUT_COUNTS;
	for (i = i1; i < i2; i++)
		x += counts ? (double)cd->counts[i] : calib_conv_to_volts(&cd->chain.conv,
		    (double)cd->counts[i]);
	x /= (double)(i2 - i1);
	if (cd->chain.has_zero) {
		x0 = cd->chain.zero_volts;
		if (counts && calib_conv_volts_to_counts(&cd->chain.conv, cd->chain.zero_volts, &x0) != 0) {
			snprintf(why, why_len, "channel %s: zero %.6g V has no count on the converter",
			    cd->meta.name, cd->chain.zero_volts);
			return -1;
		}
	}
	*u = calib_u_value(cd->cal, x, x0) * cd->factor;
	if (!isfinite(*u)) {
		snprintf(why, why_len, "channel %s: calibration uncertainty not finite at input %.6g",
		    cd->meta.name, x);
		return -1;
	}
	return 0;
}

/*
 * A run's full-scale values before any extrapolation: NaN, the loader's
 * "not computed" (as nd and the model-scale u are), so that a run the
 * 2-D method refused, or never tried, holds no value a reader could take
 * for a ship of 0 m/s and 0 N; ship_ok says which runs have them.
 */
static void
ship_none(struct report_run *r)
{
	r->ship.speed_mps = r->ship.length_m = r->ship.wetted_area_m2 = r->ship.re = NAN;
	r->ship.c_tm = r->ship.c_fm = r->ship.c_fs = r->ship.delta_cf = r->ship.c_ts = NAN;
	r->ship.r_n = r->ship.r_over_w = r->ship.fn_vol = NAN;
	r->ship_u_r_over_w = r->ship_r_over_w_pred = r->ship_trim_deg_pred = NAN;
}

/* Reduce one run into r (r->usable 0 and r->why on any problem). */
static void
reduce_run(struct ctx *c, size_t ri, const struct db_run *run)
{
	struct report_run *r = &c->d->runs[ri];
	struct db_channel *chs = NULL;
	struct chan_data *cd = NULL;
	struct chan_data *sp = NULL, *dr = NULL, *tr = NULL, *tp = NULL;
	struct zero_chans zero = { run->zero_run_id, 0, NULL, 0 };
	struct db_window w;
	struct reduce_window rw;
	struct util_err e;
	size_t nch = 0, i, n, i1, i2;
	double dt = (double)run->scan_period_ns * 1e-9, t_end;
	int have_w;

	util_err_clear(&e);
	r->run_id = (long)run->id;
	r->seq = run->seq;
	r->note = dup_or_empty(run->note);
	snprintf(r->status, sizeof r->status, "%s", run->status);
	r->nominal_speed_mps = run->nominal_speed_mps;
	r->t1_s = r->t2_s = r->auto_t1_s = r->auto_t2_s = NAN;
	r->r_over_w_pred = r->trim_deg_pred = NAN;	/* pred_ok 0: not computed */
	ship_none(r);
	r->water_temperature_c = c->d->water_temperature_c;
	r->density_kgpm3 = c->d->density_kgpm3;
	r->viscosity_m2ps = c->d->viscosity_m2ps;
	r->sample_rate_hz = dt > 0 ? 1.0 / dt : NAN;
	c->auto_t1[ri] = c->auto_t2[ri] = NAN;
	if (strcmp(run->status, DB_RUN_OPEN) == 0 || strcmp(run->status, DB_RUN_ABORTED) == 0) {
		snprintf(r->why, sizeof r->why, "run is %s", run->status);
		goto out;
	}
	if (db_channel_list(c->db, run->id, &chs, &nch, &e) != 0) {
		snprintf(r->why, sizeof r->why, "%s", e.msg);
		goto out;
	}
	if ((cd = calloc(nch ? nch : 1, sizeof *cd)) == NULL) {
		snprintf(r->why, sizeof r->why, "out of memory");
		goto out;
	}
	for (i = 0; i < nch; i++) {
		if (chan_load(c->db, &chs[i], &zero, &c->o->stats, &cd[i], r->why,
		    sizeof r->why) != 0) {
			note_calib(c->d, c->db, chs[i].calib_id, NULL);
			goto out;
		}
		note_calib(c->d, c->db, chs[i].calib_id, cd[i].calib_date);
		if (!sp && quantity_is(&chs[i], "speed"))
			sp = &cd[i];
		else if (!dr && quantity_is(&chs[i], "drag"))
			dr = &cd[i];
		else if (!tr && quantity_is(&chs[i], "trim"))
			tr = &cd[i];
		else if (!tp && quantity_is(&chs[i], "temperature"))
			tp = &cd[i];
	}
	if (!sp || !dr) {
		snprintf(r->why, sizeof r->why, "no %s channel", !sp ? "speed" : "drag");
		goto out;
	}
	{
		/* A thermometer the run cannot read is not replaced by the session's water. */
		const struct chan_data *used[4] = { sp, dr, tr, tp };
		for (i = 0; i < 4; i++)
			if (used[i] != NULL && !used[i]->unit_ok) {
				snprintf(r->why, sizeof r->why, "channel %s: %s%s", used[i]->meta.name,
				    used[i]->meta.calib_id[0] ? "" : "no calibration, ", used[i]->unit_why);
				goto out;
			}
	}
	/* One hardware clock: all channels have the same scans; use the common part. */
	n = sp->n;
	for (i = 0; i < nch; i++) {
		if (cd[i].first_scan != sp->first_scan) {
			snprintf(r->why, sizeof r->why, "channels start at different scans");
			goto out;
		}
		if (cd[i].n < n)
			n = cd[i].n;
	}
	if (c->o->want_history)
		keep_history(r, sp, dr, tr, n, dt);
	t_end = (double)(sp->first_scan + (int64_t)n) * dt;
	if (reduce_window_detect(sp->v, dr->v, n, dt, &c->o->win, &rw, r->why, sizeof r->why) == 0) {
		r->auto_t1_s = (double)(sp->first_scan + (int64_t)rw.i1) * dt;
		r->auto_t2_s = (double)(sp->first_scan + (int64_t)rw.i2) * dt;
		c->auto_t1[ri] = r->auto_t1_s;
		c->auto_t2[ri] = r->auto_t2_s;
	}
	have_w = db_window_get(c->db, run->id, &w, &e);
	if (have_w < 0) {
		snprintf(r->why, sizeof r->why, "%s", e.msg);
		goto out;
	}
	if (have_w == 0 && strcmp(w.source, "operator") == 0) {
		r->window_operator = 1;
		r->t1_s = w.t1_s;
		r->t2_s = w.t2_s;
		if (!(w.t2_s <= t_end + dt) || w.t1_s < 0) {
			snprintf(r->why, sizeof r->why, "operator window %.3f-%.3f s outside the run "
			    "(0-%.3f s)", w.t1_s, w.t2_s, t_end);
			goto out;
		}
	} else if (isfinite(r->auto_t1_s)) {
		r->t1_s = r->auto_t1_s;
		r->t2_s = r->auto_t2_s;
	} else
		goto out;	/* why says why detection failed */
	/* Window times to sample indices, clipped to the samples stored. */
	{
		double a = round(r->t1_s / dt - (double)sp->first_scan);
		double b = round(r->t2_s / dt - (double)sp->first_scan);
		i1 = a <= 0 ? 0 : a >= (double)n ? n : (size_t)a;
		i2 = b <= 0 ? 0 : b >= (double)n ? n : (size_t)b;
	}
	if (i2 < i1 + 3) {
		snprintf(r->why, sizeof r->why, "steady window holds fewer than 3 samples");
		goto out;
	}
	if (window_clipped(sp, dr, tr, tp, i1, i2, r->why, sizeof r->why))
		goto out;
	if ((r->chan = calloc(nch, sizeof *r->chan)) == NULL ||
	    (c->stats[ri] = calloc(nch, sizeof **c->stats)) == NULL) {
		snprintf(r->why, sizeof r->why, "out of memory");
		goto out;
	}
	r->n_chan = nch;
	c->n_stats[ri] = nch;
	for (i = 0; i < nch; i++) {
		struct report_chan *rc = &r->chan[i];
		struct db_chan_stats *s = &c->stats[ri][i];
		double u_cal;
		int st;

		snprintf(rc->name, sizeof rc->name, "%s", chs[i].name);
		snprintf(rc->quantity, sizeof rc->quantity, "%s", chs[i].quantity);
		snprintf(rc->unit, sizeof rc->unit, "%s", cd[i].unit);
		snprintf(rc->calib_id, sizeof rc->calib_id, "%s", chs[i].calib_id);
		if (chan_u_cal(&cd[i], i1, i2, &u_cal, r->why, sizeof r->why) != 0)
			goto out;
		/*
		 * Finite readings can still overflow their sum (7.6e306 km/h each
		 * through a damaged record): a run kept usable on a mean of inf
		 * had no Fn_vol or R/W and no why in runs.csv, and fell out of the
		 * figures without a word.
		 */
		st = reduce_stats_compute(cd[i].v + i1, i2 - i1, u_cal, &c->o->stats, &rc->st);
		if (st != 0) {
			snprintf(r->why, sizeof r->why, "channel %s: no statistics (%s)", chs[i].name,
			    st == REDUCE_EOVERFLOW ? "its readings in the window are finite but "
			    "their sum overflows" : "non-finite values");
			goto out;
		}
		/*
		 * The zero's own u_A, a third independent term of u (GUM 5.1.2),
		 * and the calibration's hysteresis, a fourth: s_fit sees the
		 * loading and unloading branches only as scatter about the one
		 * curve fitted between them, while a reading lies on one branch,
		 * which one unknown, within h/2 of that curve (h the record's
		 * largest up/down difference).  A rectangular distribution of
		 * half-width h/2 gives u = h / (2 sqrt 3) (GUM 4.3.7).  Part of
		 * the branches' split is in s_fit already, so this errs high.
		 */
		rc->u_zero = cd[i].u_zero;
		rc->u_hyst = 0;
		rc->calib_dof = cd[i].cal ? calib_dof(cd[i].cal) : 0;
		rc->hyst_dof = INFINITY;
		if (cd[i].cal && isfinite(calib_hysteresis(cd[i].cal))) {
			double h = calib_hysteresis(cd[i].cal), s_fit = calib_residual_sd(cd[i].cal);

			rc->u_hyst = h / (2 * sqrt(3.0)) * fabs(cd[i].factor);
			/*
			 * h is itself measured: a difference of a loading and an
			 * unloading reading, each with the fit's scatter s_fit, so
			 * its relative uncertainty is about sqrt(2) s_fit / h, and
			 * GUM G.4.2's nu = 1/2 (du/u)^-2 gives h^2 / (4 s_fit^2)
			 * (one pair a level, which errs low).  Taken as exact it
			 * claimed 41 effective dof for the demo's drag, 9 with it.
			 */
			if (s_fit > 0 && h > 0)
				rc->hyst_dof = h * h / (4 * s_fit * s_fit);
		}
		if (rc->u_zero > 0 || rc->u_hyst > 0) {
			rc->st.u = sqrt(rc->st.u * rc->st.u + rc->u_zero * rc->u_zero +
			    rc->u_hyst * rc->u_hyst);
			rc->st.u_exp = c->o->stats.k * rc->st.u;
		}
		s->run_id = run->id;
		s->channel_idx = chs[i].idx;
		/* Stored in the unit of the channel's row (its calibration's), as a
		 * join of channel_stats with channels reads them (the mean back
		 * through the origin of K or F, spreads by the factor alone);
		 * steadiness and N_eff have no unit. */
		s->n = (int64_t)rc->st.n;
		s->mean = rc->st.mean / cd[i].factor + cd[i].origin;
		s->sd = rc->st.sd / cd[i].factor;
		s->steadiness = rc->st.steadiness;
		s->n_eff = rc->st.n_eff;
		s->u_a = rc->st.u_a / cd[i].factor;
		s->u_b = rc->st.u_b / cd[i].factor;
		s->u = rc->st.u / cd[i].factor;
		s->u_exp = rc->st.u_exp / cd[i].factor;
	}
	r->speed_mps = r->chan[sp - cd].st.mean;
	r->u_speed_mps = r->chan[sp - cd].st.u;
	r->drag_n = r->chan[dr - cd].st.mean;
	r->u_drag_n = r->chan[dr - cd].st.u;
	r->trim_deg = tr ? r->chan[tr - cd].st.mean : NAN;
	r->u_trim_deg = tr ? r->chan[tr - cd].st.u : NAN;
	/* The run's own thermometer, in degrees Celsius by now (unit_resolve). */
	if (tp != NULL) {
		struct water_props wp;
		double t = r->chan[tp - cd].st.mean;
		/* Outside the ITTC table there is no water to use under this label:
		 * the run is left out rather than reduced in the session's water. */
		if (water_props_at(c->kind, t, &wp) != 0) {
			snprintf(r->why, sizeof r->why, "channel %s: water temperature %.2f C is "
			    "outside the ITTC %s-water table (%s)", tp->meta.name, t,
			    c->kind == WATER_SEA ? "sea" : "fresh",
			    c->kind == WATER_SEA ? "0 .. 30 C" : "0 .. 40 C");
			goto out;
		}
		r->water_temperature_c = t;
		r->density_kgpm3 = wp.density_kgpm3;
		r->viscosity_m2ps = wp.viscosity_m2ps;
	}
	r->usable = 1;
	r->why[0] = '\0';
out:
	free(chs);
	free(zero.ch);
	chans_free(cd, nch);
}

/*
 * Whether a point is a computed equilibrium (ok, out of range or airborne)
 * and which side of take-off it is on: 0 waterborne, 1 airborne, -1 no
 * answer (no equilibrium, not converged, refused; a pre-planing point with
 * no planing trim to blend towards has an R/W but no equilibrium).
 */
static int
speed_side(int rc, const struct predict_point *p)
{
	if (rc < 0 || !isfinite(p->r_over_w))
		return -1;
	if (p->status == PREDICT_AIRBORNE ||
	    (p->status == PREDICT_OUT_OF_RANGE && p->phase != NULL && strcmp(p->phase, "airborne") == 0))
		return 1;
	return p->status == PREDICT_OK || p->status == PREDICT_OUT_OF_RANGE ? 0 : -1;
}

/*
 * The comparison sets R/W_test beside R/W_pred(V) at the measured speed V,
 * which is itself uncertain: the difference carries u(V) through the
 * prediction's slope, GUM 5.1.2 with the sensitivity taken as the secant
 * over V +- u(V) (on the hump the slope changes within a few mm/s, and a
 * secant over the speed's own spread is what a speed inside it gives).
 * In the demo (u_V 2 mm/s) it is 5e-5 to 1e-4 of R/W on the planing
 * stretch, 8-15 % of the test's own u(R/W) 6.7e-4, and 4.5e-4 at the hump
 * (run 10, Fn_vol 1.19), two thirds of it.  Either side failing (no
 * equilibrium), or the two sides of take-off, leaves it NaN.
 */
static void
speed_sensitivity(struct ctx *c, struct report_run *r, const struct predict_opts *po)
{
	struct predict_point lo, hi;
	double u = r->u_speed_mps;
	int slo, shi;

	if (!(u > 0) || !isfinite(u) || !(r->speed_mps - u > 0))
		return;
	slo = speed_side(predict_point_at(c->veh, PREDICT_MODEL, r->speed_mps - u, po, &lo), &lo);
	shi = speed_side(predict_point_at(c->veh, PREDICT_MODEL, r->speed_mps + u, po, &hi), &hi);
	/*
	 * Across take-off the secant is the jump from the planing R/W to the
	 * air drag's (a thrust line 0.3 m above the CG takes the default
	 * vehicle from R/W 2.14 planing to 0.138 airborne within 2 mm/s at
	 * 9.419 m/s): no slope, and no standard uncertainty either.  Left out
	 * and counted, as a side with no equilibrium is.
	 */
	if (slo < 0 || shi < 0 || slo != shi) {
		r->u_pred_speed_straddles = 1;
		return;
	}
	r->u_r_over_w_pred_speed = fabs(hi.r_over_w - lo.r_over_w) / 2;
}

/*
 * Non-dimensional results and both comparisons of a usable run.
 *
 * Reference surface: a planing model runs on its running wetted area
 * lambda b^2 / cos(beta) with wetted length lambda b (Savitsky 1964), not
 * on the static area and L_WL, which at Fn_vol 3 are ~40 % larger: a 2-D
 * friction correction (C_FM - C_FS) q S on the static area then takes far
 * too much friction off (the model's own prediction, extrapolated, came out
 * 7-19 % of R/W below the full-scale prediction at Fn_vol 2.5-4).  ITTC
 * 7.5-02-05-01 (High Speed Marine Vehicles, Resistance Test, 3.8.3) and
 * Taunton, Hudson & Shenoi (2010) use the dynamic wetted surface and
 * length for planing craft.  The running surface is not measured here, so
 * it is the model-scale prediction's at the run's measured speed, taken
 * only where that prediction is planing (below it the hull is not on its
 * planing bottom and the static values stand).
 */
static void
compare_run(struct ctx *c, struct report_run *r)
{
	struct reduce_nondim_in in;
	struct predict_opts po;
	struct predict_point pp;
	struct reduce_ship_in si;
	double u_ctm;
	int have_pp = 0;

	r->nd.fn_vol = r->nd.fn_l = r->nd.re = r->nd.r_over_w = r->nd.c_t = r->nd.c_f = NAN;
	r->u_r_over_w = NAN;
	r->u_r_over_w_pred_speed = NAN;
	r->u_pred_speed_straddles = 0;
	r->wetted_area_m2 = r->wetted_length_m = NAN;
	if (!c->have_info)
		return;
	if (c->o->want_prediction) {
		predict_opts_default(&po);
		po.density_kgpm3 = r->density_kgpm3;
		po.viscosity_m2ps = r->viscosity_m2ps;
		have_pp = predict_point_at(c->veh, PREDICT_MODEL, r->speed_mps, &po, &pp) >= 0 &&
		    pp.status >= 0;
	}
	memset(&in, 0, sizeof in);
	in.speed_mps = r->speed_mps;
	in.drag_n = r->drag_n;
	in.mass_kg = c->mi.mass_kg;
	in.length_m = c->mi.lwl_m > 0 ? c->mi.lwl_m : c->mi.length_m;
	in.wetted_area_m2 = c->mi.wetted_area_m2;
	snprintf(r->wetted_ref, sizeof r->wetted_ref, "static");
	if (have_pp && pp.phase != NULL && strcmp(pp.phase, "planing") == 0 && pp.lambda > 0 &&
	    isfinite(pp.lambda) && cos(c->mi.deadrise_rad) > 0) {
		in.length_m = pp.lambda * c->mi.beam_m;
		in.wetted_area_m2 = pp.lambda * c->mi.beam_m * c->mi.beam_m / cos(c->mi.deadrise_rad);
		snprintf(r->wetted_ref, sizeof r->wetted_ref, "running");
	}
	r->wetted_area_m2 = in.wetted_area_m2;
	r->wetted_length_m = in.length_m;
	in.density_kgpm3 = r->density_kgpm3;
	in.viscosity_m2ps = r->viscosity_m2ps;
	in.g_mps2 = c->mi.g_mps2;
	/* the vehicle's line, as the extrapolation's C_FM (si.line below): one C_F per run */
	in.line = c->fi.line;
	if (reduce_nondim_compute(&in, &r->nd) != 0) {
		/*
		 * The measured input it failed on, when it was one: the vehicle
		 * file is not to blame for a speed or drag that has no value.
		 */
		if (!isfinite(in.speed_mps))
			snprintf(r->ship_why, sizeof r->ship_why, "the mean speed could not be "
			    "measured (%g m/s): no model-scale coefficients to extrapolate",
			    in.speed_mps);
		else if (!isfinite(in.drag_n))
			snprintf(r->ship_why, sizeof r->ship_why, "the mean drag could not be "
			    "measured (%g N): no model-scale coefficients to extrapolate", in.drag_n);
		else
			snprintf(r->ship_why, sizeof r->ship_why, "no model-scale coefficients to "
			    "extrapolate (mass, length or water missing)");
		return;
	}
	/*
	 * Fn_L is the length Froude number on the static waterline length
	 * whatever surface Re and C_F use (README report): on lambda b it
	 * would be 13-27 % high for a planing run and jump at the phase switch.
	 */
	{
		double lwl = c->mi.lwl_m > 0 ? c->mi.lwl_m : c->mi.length_m;
		/* Same g as reduce_nondim_compute: rescale its V / sqrt(g L) to L_WL. */
		r->nd.fn_l = lwl > 0 ? r->nd.fn_l * sqrt(in.length_m / lwl) : NAN;
	}
	/* R/W = R / (m g): the uncertainty is the drag's, mass and g taken as exact. */
	r->u_r_over_w = r->u_drag_n / (c->mi.mass_kg * c->mi.g_mps2);
	if (!c->o->want_prediction)
		return;
	if (have_pp) {
		r->pred_ok = 1;
		r->pred_status = pp.status;
		snprintf(r->pred_phase, sizeof r->pred_phase, "%s", pp.phase ? pp.phase : "");
		snprintf(r->pred_note, sizeof r->pred_note, "%s", pp.range_note);
		r->r_over_w_pred = pp.r_over_w;
		r->trim_deg_pred = pp.trim_rad * DEG_PER_RAD;
		speed_sensitivity(c, r, &po);
	}
	/* Full scale: 2-D extrapolation of this run, and the full-scale prediction there. */
	memset(&si, 0, sizeof si);
	si.model = in;
	si.scale = c->mi.scale;
	si.ship_mass_kg = c->fi.mass_kg;
	si.ship_density_kgpm3 = c->fi.density_kgpm3;
	si.ship_viscosity_m2ps = c->fi.viscosity_m2ps;
	/*
	 * The vehicle file's roughness allowance as given (0 and negatives
	 * included): the full-scale prediction it is compared with carries the
	 * same one (predict.c, sc->dcf), so the comparison shows the method,
	 * not two different allowances.
	 */
	si.delta_cf = c->fi.dcf;
	si.line = c->fi.line;	/* the same line as the full-scale prediction too */
	if (reduce_ship_extrapolate(&si, &r->ship, r->ship_why, sizeof r->ship_why) != 0)
		return;	/* ship_why goes into the report and comparison.csv */
	r->ship_ok = 1;
	/*
	 * u(R/W_S): C_TM = R / (q_m S_m) carries u(C_TM) = u(R) / (q_m S_m),
	 * and C_TS = C_TM - C_FM + C_FS + Delta C_F moves one for one with it
	 * (the friction terms taken as exact), so u(R_S) = u(C_TM) q_s S_s and
	 * u(R/W_S) = u(C_TM) q_s S_s / (m_s g).  An uncertainty is >= 0 and this
	 * form holds at R = 0 and C_TS <= 0, where a ratio through R/W_S / C_TS
	 * took the sign of C_TS or divided by zero.
	 */
	{
		double g = in.g_mps2 > 0 ? in.g_mps2 : 9.80665;	/* reduce.c's fallback */
		double qs_m = 0.5 * in.density_kgpm3 * in.speed_mps * in.speed_mps * in.wetted_area_m2;
		double qs_s = 0.5 * si.ship_density_kgpm3 * r->ship.speed_mps * r->ship.speed_mps *
		    r->ship.wetted_area_m2;
		u_ctm = qs_m > 0 ? fabs(r->u_drag_n) / qs_m : NAN;
		r->ship_u_r_over_w = u_ctm * qs_s / (si.ship_mass_kg * g);
	}
	predict_opts_default(&po);
	if (predict_point_at(c->veh, PREDICT_FULL, r->ship.speed_mps, &po, &pp) >= 0 &&
	    pp.status >= 0) {
		r->ship_pred_status = pp.status;
		r->ship_r_over_w_pred = pp.r_over_w;
		r->ship_trim_deg_pred = pp.trim_rad * DEG_PER_RAD;
	}
}

/* The prediction as a line over the tested Fn_vol range (and a little beyond). */
static int
build_curve(struct ctx *c, enum predict_scale scale, struct report_curve *cv)
{
	struct predict_opts po;
	struct predict_point pp;
	double fn_max = 0, fn, v;
	size_t i, m;

	if (c->o->curve_points < 2)
		return 0;	/* no line wanted (tank reduce) */
	m = (size_t)c->o->curve_points;
	for (i = 0; i < c->d->n_runs; i++) {
		const struct report_run *r = &c->d->runs[i];
		double f = scale == PREDICT_FULL ? r->ship.fn_vol : r->nd.fn_vol;
		if (r->usable && isfinite(f) && f > fn_max)
			fn_max = f;
	}
	if (!(fn_max > 0))
		return 0;
	fn_max *= 1.1;
	cv->fn_vol = malloc(m * sizeof *cv->fn_vol);
	cv->r_over_w = malloc(m * sizeof *cv->r_over_w);
	cv->trim_deg = malloc(m * sizeof *cv->trim_deg);
	cv->airborne = calloc(m, sizeof *cv->airborne);
	if (!cv->fn_vol || !cv->r_over_w || !cv->trim_deg || !cv->airborne)
		return -1;
	predict_opts_default(&po);
	if (scale == PREDICT_MODEL) {
		po.density_kgpm3 = c->d->density_kgpm3;
		po.viscosity_m2ps = c->d->viscosity_m2ps;
	}
	for (i = 0; i < m; i++) {
		fn = fn_max * (double)(i + 1) / (double)m;
		v = vehicle_speed_at_fn(c->veh, scale, fn);
		cv->fn_vol[i] = fn;
		cv->r_over_w[i] = cv->trim_deg[i] = NAN;
		if (isfinite(v) && predict_point_at(c->veh, scale, v, &po, &pp) >= 0 && pp.status >= 0) {
			cv->fn_vol[i] = pp.fn_vol;
			cv->r_over_w[i] = pp.r_over_w;
			cv->trim_deg[i] = pp.trim_rad * DEG_PER_RAD;
			cv->airborne[i] = pp.status == PREDICT_AIRBORNE ||
			    (pp.phase != NULL && strcmp(pp.phase, "airborne") == 0);
		}
	}
	cv->n = m;
	return 0;
}

/* The CRC-32 and length of a vehicle text, for the report's provenance (report.h). */
static void
vehicle_identify(struct report_data *d, const char *text)
{
	size_t n = strlen(text);

	d->vehicle_crc32 = (unsigned long)db_crc32(0, text, n);
	d->vehicle_text_bytes = n;
}

/*
 * A stored copy an older towtank accepted can be refused by today's
 * reader (a key given twice, say) although the runs are intact: the lab
 * engineer is told what was read and the way round it, which is kept
 * whole at the cost of the reader's own words when the message is long.
 */
static void
stored_vehicle_hint(struct util_err *err, int64_t sid)
{
	char hint[200];
	size_t nh, room;

	if (err == NULL)
		return;
	nh = (size_t)snprintf(hint, sizeof hint, " (the vehicle file's text stored with session "
	    "%lld when it was recorded; the recorded runs are intact: give --vehicle FILE to "
	    "use another file)", (long long)sid);
	if (nh >= sizeof hint)
		nh = sizeof hint - 1;
	room = sizeof err->msg - 1 - nh;
	err->msg[room] = '\0';
	memcpy(err->msg + strlen(err->msg), hint, nh + 1);
}

/*
 * The vehicle (o->vehicle_path, else the session's text) and, in d, its
 * label and identity: the CRC-32 of the very text parsed (a file is read
 * once).
 */
static struct vehicle *
load_vehicle(struct db *db, int64_t sid, const struct report_opts *o, struct report_data *d,
    struct util_err *err)
{
	struct vehicle *v;
	char *text = NULL, lab[64];

	if (o->vehicle_path != NULL) {
		if ((v = vehicle_load_file(o->vehicle_path, NULL, 0, &text, err)) == NULL)
			return NULL;
		d->vehicle_label = strdup(o->vehicle_path);
		vehicle_identify(d, text);
		free(text);
		return v;
	}
	if (db_session_vehicle(db, sid, &text, err) != 0)
		return NULL;
	if (text == NULL) {
		d->vehicle_label = strdup("none (give --vehicle FILE)");
		return NULL;
	}
	snprintf(lab, sizeof lab, "session %lld's stored vehicle copy", (long long)sid);
	v = vehicle_load_text(text, lab, ".", NULL, 0, err);
	if (v != NULL) {
		d->vehicle_label = strdup("stored with the session");
		vehicle_identify(d, text);
	} else
		stored_vehicle_hint(err, sid);
	free(text);
	return v;
}

/*
 * Events in the order of their times, ties by id: the table is headed by
 * the time, and a replayed copy stores a run's events (its calibration
 * history's among them) with the run, out of the original's id order.
 */
static int
event_cmp_time(const void *a, const void *b)
{
	const struct db_event *x = a, *y = b;
	int c = strcmp(x->t_utc, y->t_utc);

	if (c != 0)
		return c;
	return (x->id > y->id) - (x->id < y->id);
}

static int
load_events(struct db *db, int64_t sid, struct report_data *d, struct util_err *err)
{
	struct db_event *ev = NULL;
	size_t n = 0, i, m;

	if (db_event_list(db, sid, 0, &ev, &n, err) != 0)
		return -1;
	if (n > 1)
		qsort(ev, n, sizeof *ev, event_cmp_time);
	m = n < REPORT_EVENTS_MAX ? n : REPORT_EVENTS_MAX;
	d->n_events_total = n;
	if (m > 0 && (d->events = calloc(m, sizeof *d->events)) == NULL) {
		free(ev);
		return util_err_set(err, db_path(db), 0, NULL, "out of memory");
	}
	for (i = 0; i < m; i++) {
		d->events[i].run_id = (long)ev[i].run_id;
		snprintf(d->events[i].t_utc, sizeof d->events[i].t_utc, "%s", ev[i].t_utc);
		snprintf(d->events[i].kind, sizeof d->events[i].kind, "%s", ev[i].kind);
		snprintf(d->events[i].detail, sizeof d->events[i].detail, "%s", ev[i].detail);
	}
	d->n_events = m;
	free(ev);
	return 0;
}

static int
store_all(struct ctx *c, struct util_err *err)
{
	struct report_data *d = c->d;
	size_t i;

	if (db_begin(c->db, err) != 0)
		return -1;
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		struct db_run_result rr;
		struct db_comparison cmp;
		if (isfinite(c->auto_t1[i]) &&
		    db_window_set_auto(c->db, r->run_id, c->auto_t1[i], c->auto_t2[i], err) != 0)
			goto fail;
		if (!r->usable) {
			if (db_run_result_delete(c->db, r->run_id, err) != 0)
				goto fail;
			continue;
		}
		if (db_chan_stats_replace(c->db, r->run_id, c->stats[i], c->n_stats[i], err) != 0)
			goto fail;
		memset(&rr, 0, sizeof rr);
		rr.run_id = r->run_id;
		rr.speed_mps = r->speed_mps;
		rr.u_speed_mps = r->u_speed_mps;
		rr.drag_n = r->drag_n;
		rr.u_drag_n = r->u_drag_n;
		rr.trim_deg = r->trim_deg;
		rr.u_trim_deg = r->u_trim_deg;
		rr.water_temperature_c = r->water_temperature_c;
		rr.density_kgpm3 = r->density_kgpm3;
		rr.viscosity_m2ps = r->viscosity_m2ps;
		rr.fn_vol = r->nd.fn_vol;
		rr.fn_l = r->nd.fn_l;
		rr.re = r->nd.re;
		rr.c_t = r->nd.c_t;
		rr.c_f = r->nd.c_f;
		rr.r_over_w = r->nd.r_over_w;
		rr.u_r_over_w = r->u_r_over_w;
		rr.repeat_group = r->repeat_group;
		if (db_run_result_put(c->db, &rr, err) != 0)
			goto fail;
		if (r->pred_ok) {
			memset(&cmp, 0, sizeof cmp);
			cmp.run_id = r->run_id;
			cmp.r_over_w_pred = r->r_over_w_pred;
			cmp.trim_deg_pred = r->trim_deg_pred;
			cmp.d_r_over_w = r->nd.r_over_w - r->r_over_w_pred;
			cmp.d_trim_deg = r->trim_deg - r->trim_deg_pred;
			snprintf(cmp.status, sizeof cmp.status, "%s", predict_status_name(r->pred_status));
			snprintf(cmp.method, sizeof cmp.method, "%s; vehicle %s, CRC-32 %08lx of %zu "
			    "bytes; database %s; %s wetted surface", d->method, d->vehicle_label,
			    d->vehicle_crc32, d->vehicle_text_bytes, d->db_path, r->wetted_ref);
			if (db_comparison_put(c->db, &cmp, err) != 0)
				goto fail;
		} else if (db_comparison_delete(c->db, r->run_id, err) != 0) {
			/* An earlier reduction's comparison must not stand beside this result. */
			goto fail;
		}
	}
	return db_commit(c->db, err);
fail:
	db_rollback(c->db);
	return -1;
}

/*
 * d->acquisition from the session's runs: each distinct source and timing
 * text once, in the order first met, with its number of runs when there
 * is more than one kind (a session recorded partly on the sim, a replay
 * beside the original).  NULL: out of memory.
 */
static char *
acquisition_text(const struct db_run *runs, size_t n)
{
	char *buf = NULL;
	size_t len = 0, i, j, kinds = 0;
	FILE *f = open_memstream(&buf, &len);

	if (f == NULL)
		return NULL;
	for (i = 0; i < n; i++) {
		for (j = 0; j < i; j++)
			if (strcmp(runs[j].source, runs[i].source) == 0 &&
			    strcmp(runs[j].timing, runs[i].timing) == 0)
				break;
		kinds += j == i;
	}
	for (i = 0; i < n; i++) {
		size_t same = 0;
		for (j = 0; j < i; j++)
			if (strcmp(runs[j].source, runs[i].source) == 0 &&
			    strcmp(runs[j].timing, runs[i].timing) == 0)
				break;
		if (j < i)
			continue;	/* told at its first run */
		for (j = i; j < n; j++)
			same += strcmp(runs[j].source, runs[i].source) == 0 &&
			    strcmp(runs[j].timing, runs[i].timing) == 0;
		fprintf(f, "%s%s", i ? "; " : "", runs[i].source[0] ? runs[i].source : "(none recorded)");
		if (runs[i].timing[0])
			fprintf(f, " (%s)", runs[i].timing);
		if (kinds > 1)
			fprintf(f, ": %zu of the %zu runs and zero records", same, n);
	}
	if (n == 0)
		fputs("no runs", f);
	if (fclose(f) != 0) {
		free(buf);
		return NULL;
	}
	return buf;
}

int
report_session_build(struct db *db, int64_t session_id, const struct report_opts *o,
    struct report_data *out, struct util_err *err)
{
	struct report_data d;
	struct db_session s;
	struct db_run *runs = NULL;
	struct water_props wp;
	struct ctx c;
	size_t nruns = 0, i, k, nrate = 0;
	double rate_sum = 0;
	int rc = -1;

	memset(&d, 0, sizeof d);
	memset(&c, 0, sizeof c);
	c.db = db;
	c.o = o;
	c.d = &d;
	if (db_session_get(db, session_id, &s, err) != 0)
		return -1;
	d.session_id = (long)s.id;
	d.tank = dup_or_empty(s.tank);
	d.model = dup_or_empty(s.model);
	d.operator_name = dup_or_empty(s.operator_name);
	d.session_note = dup_or_empty(s.note);
	d.created_utc = dup_or_empty(s.created_utc);
	d.software_version = dup_or_empty(s.software_version);
	snprintf(d.water_kind, sizeof d.water_kind, "%s", s.water_kind[0] ? s.water_kind : "fresh");
	c.kind = strcmp(d.water_kind, "sea") == 0 ? WATER_SEA : WATER_FRESH;
	util_utc_iso(util_now_s(), d.generated_utc, sizeof d.generated_utc);

	{
		/* The absolute path, so the report names the file wherever it is read. */
		char *abs = realpath(db_path(db), NULL);
		d.db_path = abs ? abs : strdup(db_path(db));
	}
	if ((c.veh = load_vehicle(db, session_id, o, &d, err)) == NULL &&
	    err != NULL && err->msg[0])
		goto out;
	if (c.veh != NULL && vehicle_info_at(c.veh, PREDICT_MODEL, &c.mi) == 0 &&
	    vehicle_info_at(c.veh, PREDICT_FULL, &c.fi) == 0)
		c.have_info = 1;
	d.method = strdup(c.have_info && c.mi.aero_method ? c.mi.aero_method :
	    "hull only (no wings)");
	/*
	 * Every text copied above is printed (the report's header, the stored
	 * comparison's method line, where a NULL would be UB in a %s): out of
	 * memory in any is the build's failure, not a blank.
	 */
	if (!d.tank || !d.model || !d.operator_name || !d.session_note || !d.created_utc ||
	    !d.software_version || !d.db_path || !d.vehicle_label || !d.method) {
		util_err_set(err, db_path(db), 0, NULL, "out of memory");
		goto out;
	}
	/* Session water: measured temperature, else the vehicle file's tank water. */
	d.water_temperature_c = s.water_temperature_c;
	if (isfinite(s.water_temperature_c) && water_props_at(c.kind, s.water_temperature_c, &wp) != 0) {
		/* Another water under the measured label would be worse than none. */
		util_err_set(err, db_path(db), 0, NULL, "session %ld: water temperature %.2f C is "
		    "outside the ITTC %s-water table (%s); no density or viscosity to reduce with",
		    d.session_id, s.water_temperature_c, d.water_kind,
		    c.kind == WATER_SEA ? "0 .. 30 C" : "0 .. 40 C");
		goto out;
	}
	if (isfinite(s.water_temperature_c)) {
		d.density_kgpm3 = wp.density_kgpm3;
		d.viscosity_m2ps = wp.viscosity_m2ps;
	} else if (c.have_info) {
		d.density_kgpm3 = c.mi.density_kgpm3;
		d.viscosity_m2ps = c.mi.viscosity_m2ps;
		progress(o, "session %ld: no water temperature recorded; using the vehicle file's "
		    "model-scale water", d.session_id);
	} else {
		d.density_kgpm3 = d.viscosity_m2ps = NAN;
	}
	d.scale = isfinite(s.scale) ? s.scale : (c.have_info ? c.mi.scale : NAN);
	/* Froude scaling and the full-scale prediction use the vehicle file's lambda. */
	d.scale_used = c.have_info ? c.mi.scale : NAN;
	if (isfinite(s.scale) && isfinite(d.scale_used) &&
	    fabs(s.scale - d.scale_used) > 1e-3 * d.scale_used)
		progress(o, "warning: session %ld records scale %.6g but the vehicle file's is %.6g; "
		    "the full scale is computed with %.6g", d.session_id, s.scale, d.scale_used,
		    d.scale_used);
	d.model_mass_kg = c.have_info ? c.mi.mass_kg : NAN;
	d.ship_mass_kg = c.have_info ? c.fi.mass_kg : NAN;
	d.ship_density_kgpm3 = c.have_info ? c.fi.density_kgpm3 : NAN;
	d.ship_viscosity_m2ps = c.have_info ? c.fi.viscosity_m2ps : NAN;
	d.ship_friction_line = c.have_info ? (int)c.fi.line : (int)FRICTION_ITTC57;

	if (db_run_list(db, session_id, &runs, &nruns, err) != 0)
		goto out;
	if ((d.acquisition = acquisition_text(runs, nruns)) == NULL) {
		util_err_set(err, db_path(db), 0, NULL, "out of memory");
		goto out;
	}
	for (i = 0; i < nruns; i++)
		d.n_runs += strcmp(runs[i].kind, "zero") != 0;
	d.n_zero = nruns - d.n_runs;
	if (d.n_runs) {
		d.runs = calloc(d.n_runs, sizeof *d.runs);
		c.auto_t1 = calloc(d.n_runs, sizeof *c.auto_t1);
		c.auto_t2 = calloc(d.n_runs, sizeof *c.auto_t2);
		c.stats = calloc(d.n_runs, sizeof *c.stats);
		c.n_stats = calloc(d.n_runs, sizeof *c.n_stats);
		c.n_alloc = c.stats ? d.n_runs : 0;
		if (!d.runs || !c.auto_t1 || !c.auto_t2 || !c.stats || !c.n_stats) {
			util_err_set(err, db_path(db), 0, NULL, "out of memory");
			goto out;
		}
	}
	for (i = 0, k = 0; i < nruns; i++) {
		struct report_run *r;
		if (strcmp(runs[i].kind, "zero") == 0)
			continue;
		reduce_run(&c, k, &runs[i]);
		r = &d.runs[k];
		if (r->usable) {
			compare_run(&c, r);
			rate_sum += r->sample_rate_hz;
			nrate++;
		}
		progress(o, "run %d (id %ld, %zu of %zu): %s%s", r->seq, r->run_id, k + 1, d.n_runs,
		    r->usable ? "reduced" : "left out: ", r->usable ? "" : r->why);
		k++;
	}
	for (i = 0; i < d.n_runs; i++)
		if (d.runs[i].note == NULL) {	/* reduce_run's copy of the run's note */
			util_err_set(err, db_path(db), 0, NULL, "out of memory");
			goto out;
		}
	d.sample_rate_hz = nrate ? rate_sum / (double)nrate : NAN;
	if (load_events(db, session_id, &d, err) != 0)
		goto out;
	if (report_data_summarise(&d, o->group_tol_mps) != 0) {
		util_err_set(err, db_path(db), 0, NULL, "out of memory");
		goto out;
	}
	if (c.have_info && o->want_prediction) {
		if (build_curve(&c, PREDICT_MODEL, &d.pred_model) != 0 ||
		    build_curve(&c, PREDICT_FULL, &d.pred_ship) != 0) {
			util_err_set(err, db_path(db), 0, NULL, "out of memory");
			goto out;
		}
		d.have_pred = d.pred_model.n > 0;
		d.have_ship = d.pred_ship.n > 0;
	}
	if (o->store && store_all(&c, err) != 0)
		goto out;
	*out = d;
	memset(&d, 0, sizeof d);
	rc = 0;
out:
	report_data_free(&d);
	free(runs);
	vehicle_free(c.veh);
	free(c.auto_t1);
	free(c.auto_t2);
	for (i = 0; c.stats && i < c.n_alloc; i++)
		free(c.stats[i]);
	free(c.stats);
	free(c.n_stats);
	return rc;
}
