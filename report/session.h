/*
 * session.h - reduce and compare the runs of one stored session: the
 * glue between the database (db/), the conversion chain (calib/), the
 * model (model/) and the pure reduction (reduce.h).  `tank reduce`,
 * `tank window` and `tank report` all go through report_session_build,
 * so the numbers stored, printed and plotted are one computation.
 */
#ifndef TOWTANK_SESSION_H
#define TOWTANK_SESSION_H

#include <stdint.h>

#include "report/reduce.h"
#include "report/report.h"

struct db;
struct util_err;

struct report_opts {
	/* Vehicle file; NULL: the vehicle stored with the session, if any. */
	const char *vehicle_path;
	double group_tol_mps;		/* repeat runs: nominal speeds within this, default 0.02 */
	int store;			/* write windows, statistics, results, comparisons */
	int want_history;		/* keep decimated time histories (for the plots) */
	int want_prediction;		/* evaluate the model (needs a vehicle) */
	int curve_points;		/* points of each prediction line, default 120 */
	void (*progress)(const char *what);
	struct reduce_window_opts win;
	struct reduce_stats_opts stats;
};
void report_opts_default(struct report_opts *o);

/*
 * Fill *h with the plotted time history of n scans from first_scan (drag,
 * trim may be NULL): every sample when n <= REPORT_HIST_MAX, else samples
 * 0 and n - 1 and, between them, each of (REPORT_HIST_MAX - 2) / 2 buckets
 * as its lowest and highest sample at their own scans' times, the earlier
 * first (NaN samples skipped; a point after some is flagged in its
 * channel's gap array, which is NULL when every sample is a point).
 * -1: out of memory (*h empty).  The caller frees *h with report_series_free.
 */
int report_series_decimate(struct report_series *h, const double *speed, const double *drag,
    const double *trim, size_t n, int64_t first_scan, double dt_s);
/* Free what report_series_decimate allocated in *h (every array) and empty it. */
void report_series_free(struct report_series *h);

/*
 * Reduce every run of the session (zero records skipped) and, with a
 * vehicle, compare each with the model at model scale (at the run's mean
 * speed and water) and at full scale (2-D extrapolation).  Fills *out
 * (caller frees with report_data_free) even when some runs are unusable;
 * each such run says why.  -1 with err on a database or vehicle error;
 * with o->store the database is left as it was on any error.
 */
int report_session_build(struct db *db, int64_t session_id, const struct report_opts *o,
    struct report_data *out, struct util_err *err);

/* Number of usable runs in d. */
size_t report_usable_runs(const struct report_data *d);

#endif
