/*
 * db_reduce.h - the reduction tables (windows, channel_stats, run_results,
 * comparisons; schema in schema.c): what `tank reduce`, `tank window` and
 * `tank report` store about each run.  Same conventions as db.h: 0 on
 * success, -1 with err filled; NULL reals read as NAN.
 *
 * The steady window keeps both the detected window and the one in force:
 * an operator's window (`tank window`) survives every later `tank reduce`,
 * which then only refreshes the detected values beside it.
 */
#ifndef TOWTANK_DB_REDUCE_H
#define TOWTANK_DB_REDUCE_H

#include <stdint.h>

#include "db/db.h"

struct util_err;

struct db_window {
	int64_t run_id;
	double auto_t1_s, auto_t2_s;	/* as detected; NAN when detection failed */
	double t1_s, t2_s;		/* in force */
	char source[12];		/* "auto" or "operator" */
	char set_utc[DB_TEXT_UTC];
};

/* 0 and filled, 1 when the run has no window row, -1 on error. */
int db_window_get(struct db *db, int64_t run_id, struct db_window *out, struct util_err *err);
/*
 * Store a detected window.  Without an operator window it is also the
 * window in force; with one, only auto_t1_s/auto_t2_s change.
 */
int db_window_set_auto(struct db *db, int64_t run_id, double t1_s, double t2_s,
    struct util_err *err);
/* The operator's window (t2 > t1 >= 0), kept over later detections. */
int db_window_set_operator(struct db *db, int64_t run_id, double t1_s, double t2_s,
    struct util_err *err);
/* The same set at set_utc (a replay keeps the recorded time; NULL or "": now). */
int db_window_set_operator_at(struct db *db, int64_t run_id, double t1_s, double t2_s,
    const char *set_utc, struct util_err *err);
/* Drop the operator's window: the detected one is in force again (none: row removed). */
int db_window_clear_operator(struct db *db, int64_t run_id, struct util_err *err);

struct db_chan_stats {
	int64_t run_id;
	int channel_idx;
	int64_t n;
	double mean, sd, steadiness, n_eff, u_a, u_b, u, u_exp;
};
/* Replace all of a run's channel statistics with these n rows (one transaction). */
int db_chan_stats_replace(struct db *db, int64_t run_id, const struct db_chan_stats *rows,
    size_t n, struct util_err *err);
int db_chan_stats_list(struct db *db, int64_t run_id, struct db_chan_stats **out, size_t *n,
    struct util_err *err);

struct db_run_result {
	int64_t run_id;
	double speed_mps, u_speed_mps, drag_n, u_drag_n, trim_deg, u_trim_deg;
	double water_temperature_c, density_kgpm3, viscosity_m2ps;
	double fn_vol, fn_l, re, c_t, c_f, r_over_w, u_r_over_w;
	int repeat_group;		/* 0: none */
	char reduced_utc[DB_TEXT_UTC];	/* "" on put: now */
};
int db_run_result_put(struct db *db, const struct db_run_result *r, struct util_err *err);
/* 0 and filled, 1 when the run has no result, -1 on error. */
int db_run_result_get(struct db *db, int64_t run_id, struct db_run_result *out,
    struct util_err *err);
/* Remove a run's result, statistics and comparison (a run that is no longer usable). */
int db_run_result_delete(struct db *db, int64_t run_id, struct util_err *err);

struct db_comparison {
	int64_t run_id;
	double r_over_w_pred, trim_deg_pred, d_r_over_w, d_trim_deg;
	char status[24];		/* prediction status at the point */
	char method[DB_TEXT_NOTE];	/* aerodynamic method and vehicle file */
	char compared_utc[DB_TEXT_UTC];	/* "" on put: now */
};
int db_comparison_put(struct db *db, const struct db_comparison *c, struct util_err *err);
int db_comparison_get(struct db *db, int64_t run_id, struct db_comparison *out,
    struct util_err *err);
/* Remove a run's comparison (a reduction that made no prediction for it); none is not an error. */
int db_comparison_delete(struct db *db, int64_t run_id, struct util_err *err);

#endif
