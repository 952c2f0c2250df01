/*
 * db_reduce.c - SQL of the reduction tables (see db_reduce.h).
 *
 * Only bound parameters, never text pasted into SQL.  NaN is stored as
 * NULL (SQLite would store a NaN double as NULL anyway, silently) and read
 * back as NAN, so "not computed" survives the round trip unambiguously.
 * Results are upserts keyed by run: reducing again replaces, never
 * accumulates.
 */
#include "db/db_reduce.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "db/db_internal.h"

static int
prep(struct db *db, const char *sql, sqlite3_stmt **st, struct util_err *err)
{
	if (sqlite3_prepare_v2(db_sqlite(db), sql, -1, st, NULL) != SQLITE_OK) {
		*st = NULL;
		return db_sql_err(db, err, "preparing a reduction statement");
	}
	return 0;
}

static void
bind_real(sqlite3_stmt *st, int i, double v)
{
	if (isfinite(v))
		sqlite3_bind_double(st, i, v);
	else
		sqlite3_bind_null(st, i);
}

/* A row's time: given when it is (a restore, the writer's own clock), else now. */
static void
stamp_given_or_now(char *buf, size_t len, const char *given)
{
	if (given != NULL && given[0] != '\0')
		snprintf(buf, len, "%s", given);
	else
		db_now_utc(buf, len);
}

/* Run one prepared statement to completion, finalize it. */
static int
step_done(struct db *db, sqlite3_stmt *st, const char *what, struct util_err *err)
{
	int rc = sqlite3_step(st);

	if (rc != SQLITE_DONE) {
		db_sql_err(db, err, what);
		sqlite3_finalize(st);
		return -1;
	}
	sqlite3_finalize(st);
	return 0;
}

/*
 * The one row of a per-run table: sql selects it by run_id (its only
 * parameter), fill() copies the run id and the columns into out.  0, 1
 * when the run has no row, -1 (err) on an SQL error.
 */
static int
get_by_run(struct db *db, const char *sql, int64_t run_id, const char *what,
    void (*fill)(sqlite3_stmt *, int64_t, void *), void *out, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (prep(db, sql, &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		fill(st, run_id, out);
		rc = 0;
	} else if (rc == SQLITE_DONE)
		rc = 1;
	else
		rc = db_sql_err(db, err, what);
	sqlite3_finalize(st);
	return rc;
}

/* ---- windows ---- */

static void
fill_window(sqlite3_stmt *st, int64_t run_id, void *p)
{
	struct db_window *out = p;

	out->run_id = run_id;
	out->auto_t1_s = db_col_real_get(st, 0);
	out->auto_t2_s = db_col_real_get(st, 1);
	out->t1_s = db_col_real_get(st, 2);
	out->t2_s = db_col_real_get(st, 3);
	db_col_text_get(st, 4, out->source, sizeof out->source);
	db_col_text_get(st, 5, out->set_utc, sizeof out->set_utc);
}

int
db_window_get(struct db *db, int64_t run_id, struct db_window *out, struct util_err *err)
{
	return get_by_run(db, "SELECT auto_t1_s, auto_t2_s, t1_s, t2_s, source, set_utc "
	    "FROM windows WHERE run_id = ?", run_id, "reading a steady window", fill_window, out,
	    err);
}

int
db_window_set_auto(struct db *db, int64_t run_id, double t1_s, double t2_s, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];

	if (!(t2_s > t1_s) || !(t1_s >= 0))
		return util_err_set(err, db_path(db), 0, "window", "t2 must exceed t1 >= 0");
	db_now_utc(now, sizeof now);
	/* An operator's window stays in force: only the detected pair moves. */
	if (prep(db, "INSERT INTO windows (run_id, auto_t1_s, auto_t2_s, t1_s, t2_s, source, set_utc) "
	    "VALUES (?1, ?2, ?3, ?2, ?3, 'auto', ?4) ON CONFLICT (run_id) DO UPDATE SET "
	    "auto_t1_s = excluded.auto_t1_s, auto_t2_s = excluded.auto_t2_s, "
	    "t1_s = CASE WHEN source = 'operator' THEN t1_s ELSE excluded.t1_s END, "
	    "t2_s = CASE WHEN source = 'operator' THEN t2_s ELSE excluded.t2_s END, "
	    "set_utc = CASE WHEN source = 'operator' THEN set_utc ELSE excluded.set_utc END",
	    &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_double(st, 2, t1_s);
	sqlite3_bind_double(st, 3, t2_s);
	sqlite3_bind_text(st, 4, now, -1, SQLITE_TRANSIENT);
	return step_done(db, st, "storing a detected window", err);
}

int
db_window_set_operator(struct db *db, int64_t run_id, double t1_s, double t2_s,
    struct util_err *err)
{
	return db_window_set_operator_at(db, run_id, t1_s, t2_s, NULL, err);
}

int
db_window_set_operator_at(struct db *db, int64_t run_id, double t1_s, double t2_s,
    const char *set_utc, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];

	if (!(t2_s > t1_s) || !(t1_s >= 0))
		return util_err_set(err, db_path(db), 0, "window", "t2 must exceed t1 >= 0");
	stamp_given_or_now(now, sizeof now, set_utc);
	if (prep(db, "INSERT INTO windows (run_id, auto_t1_s, auto_t2_s, t1_s, t2_s, source, set_utc) "
	    "VALUES (?1, NULL, NULL, ?2, ?3, 'operator', ?4) ON CONFLICT (run_id) DO UPDATE SET "
	    "t1_s = excluded.t1_s, t2_s = excluded.t2_s, source = 'operator', "
	    "set_utc = excluded.set_utc", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_double(st, 2, t1_s);
	sqlite3_bind_double(st, 3, t2_s);
	sqlite3_bind_text(st, 4, now, -1, SQLITE_TRANSIENT);
	return step_done(db, st, "storing the operator's window", err);
}

int
db_window_clear_operator(struct db *db, int64_t run_id, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];

	db_now_utc(now, sizeof now);
	if (prep(db, "DELETE FROM windows WHERE run_id = ?1 AND auto_t1_s IS NULL", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	if (step_done(db, st, "clearing a window", err) != 0)
		return -1;
	if (prep(db, "UPDATE windows SET t1_s = auto_t1_s, t2_s = auto_t2_s, source = 'auto', "
	    "set_utc = ?2 WHERE run_id = ?1", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_text(st, 2, now, -1, SQLITE_TRANSIENT);
	return step_done(db, st, "clearing a window", err);
}

/* ---- channel statistics ---- */

int
db_chan_stats_replace(struct db *db, int64_t run_id, const struct db_chan_stats *rows, size_t n,
    struct util_err *err)
{
	sqlite3_stmt *st = NULL;
	size_t i;

	if (sqlite3_exec(db_sqlite(db), "SAVEPOINT chan_stats", NULL, NULL, NULL) != SQLITE_OK)
		return db_sql_err(db, err, "replacing channel statistics");
	if (prep(db, "DELETE FROM channel_stats WHERE run_id = ?", &st, err) != 0)
		goto fail;
	sqlite3_bind_int64(st, 1, run_id);
	if (step_done(db, st, "replacing channel statistics", err) != 0)
		goto fail;
	for (i = 0; i < n; i++) {
		const struct db_chan_stats *r = &rows[i];
		if (prep(db, "INSERT INTO channel_stats (run_id, channel_idx, n, mean, sd, steadiness, "
		    "n_eff, u_a, u_b, u, u_exp) VALUES (?,?,?,?,?,?,?,?,?,?,?)", &st, err) != 0)
			goto fail;
		sqlite3_bind_int64(st, 1, run_id);
		sqlite3_bind_int(st, 2, r->channel_idx);
		sqlite3_bind_int64(st, 3, r->n);
		bind_real(st, 4, r->mean);
		bind_real(st, 5, r->sd);
		bind_real(st, 6, r->steadiness);
		bind_real(st, 7, r->n_eff);
		bind_real(st, 8, r->u_a);
		bind_real(st, 9, r->u_b);
		bind_real(st, 10, r->u);
		bind_real(st, 11, r->u_exp);
		if (step_done(db, st, "storing channel statistics", err) != 0)
			goto fail;
	}
	if (sqlite3_exec(db_sqlite(db), "RELEASE chan_stats", NULL, NULL, NULL) != SQLITE_OK)
		return db_sql_err(db, err, "replacing channel statistics");
	return 0;
fail:
	sqlite3_exec(db_sqlite(db), "ROLLBACK TO chan_stats; RELEASE chan_stats", NULL, NULL, NULL);
	return -1;
}

int
db_chan_stats_list(struct db *db, int64_t run_id, struct db_chan_stats **out, size_t *n,
    struct util_err *err)
{
	sqlite3_stmt *st;
	struct db_chan_stats *v = NULL, *nv;
	size_t cnt = 0, cap = 0;
	int rc;

	if (prep(db, "SELECT channel_idx, n, mean, sd, steadiness, n_eff, u_a, u_b, u, u_exp "
	    "FROM channel_stats WHERE run_id = ? ORDER BY channel_idx", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
		if (cnt == cap) {
			cap = cap ? 2 * cap : 8;
			if ((nv = realloc(v, cap * sizeof *v)) == NULL) {
				free(v);
				sqlite3_finalize(st);
				return util_err_set(err, db_path(db), 0, NULL, "out of memory");
			}
			v = nv;
		}
		v[cnt].run_id = run_id;
		v[cnt].channel_idx = sqlite3_column_int(st, 0);
		v[cnt].n = sqlite3_column_int64(st, 1);
		v[cnt].mean = db_col_real_get(st, 2);
		v[cnt].sd = db_col_real_get(st, 3);
		v[cnt].steadiness = db_col_real_get(st, 4);
		v[cnt].n_eff = db_col_real_get(st, 5);
		v[cnt].u_a = db_col_real_get(st, 6);
		v[cnt].u_b = db_col_real_get(st, 7);
		v[cnt].u = db_col_real_get(st, 8);
		v[cnt].u_exp = db_col_real_get(st, 9);
		cnt++;
	}
	if (rc != SQLITE_DONE) {
		free(v);
		db_sql_err(db, err, "reading channel statistics");
		sqlite3_finalize(st);
		return -1;
	}
	sqlite3_finalize(st);
	*out = v;
	*n = cnt;
	return 0;
}

/* ---- run results ---- */

int
db_run_result_put(struct db *db, const struct db_run_result *r, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];

	stamp_given_or_now(now, sizeof now, r->reduced_utc);
	if (prep(db, "INSERT OR REPLACE INTO run_results (run_id, speed_mps, u_speed_mps, drag_n, "
	    "u_drag_n, trim_deg, u_trim_deg, water_temperature_c, density_kgpm3, viscosity_m2ps, "
	    "fn_vol, fn_l, re, c_t, c_f, r_over_w, u_r_over_w, repeat_group, reduced_utc) "
	    "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, r->run_id);
	bind_real(st, 2, r->speed_mps);
	bind_real(st, 3, r->u_speed_mps);
	bind_real(st, 4, r->drag_n);
	bind_real(st, 5, r->u_drag_n);
	bind_real(st, 6, r->trim_deg);
	bind_real(st, 7, r->u_trim_deg);
	bind_real(st, 8, r->water_temperature_c);
	bind_real(st, 9, r->density_kgpm3);
	bind_real(st, 10, r->viscosity_m2ps);
	bind_real(st, 11, r->fn_vol);
	bind_real(st, 12, r->fn_l);
	bind_real(st, 13, r->re);
	bind_real(st, 14, r->c_t);
	bind_real(st, 15, r->c_f);
	bind_real(st, 16, r->r_over_w);
	bind_real(st, 17, r->u_r_over_w);
	if (r->repeat_group > 0)
		sqlite3_bind_int(st, 18, r->repeat_group);
	else
		sqlite3_bind_null(st, 18);
	sqlite3_bind_text(st, 19, now, -1, SQLITE_TRANSIENT);
	return step_done(db, st, "storing a run result", err);
}

static void
fill_result(sqlite3_stmt *st, int64_t run_id, void *p)
{
	struct db_run_result *out = p;

	out->run_id = run_id;
	out->speed_mps = db_col_real_get(st, 0);
	out->u_speed_mps = db_col_real_get(st, 1);
	out->drag_n = db_col_real_get(st, 2);
	out->u_drag_n = db_col_real_get(st, 3);
	out->trim_deg = db_col_real_get(st, 4);
	out->u_trim_deg = db_col_real_get(st, 5);
	out->water_temperature_c = db_col_real_get(st, 6);
	out->density_kgpm3 = db_col_real_get(st, 7);
	out->viscosity_m2ps = db_col_real_get(st, 8);
	out->fn_vol = db_col_real_get(st, 9);
	out->fn_l = db_col_real_get(st, 10);
	out->re = db_col_real_get(st, 11);
	out->c_t = db_col_real_get(st, 12);
	out->c_f = db_col_real_get(st, 13);
	out->r_over_w = db_col_real_get(st, 14);
	out->u_r_over_w = db_col_real_get(st, 15);
	out->repeat_group = sqlite3_column_int(st, 16);
	db_col_text_get(st, 17, out->reduced_utc, sizeof out->reduced_utc);
}

int
db_run_result_get(struct db *db, int64_t run_id, struct db_run_result *out, struct util_err *err)
{
	return get_by_run(db, "SELECT speed_mps, u_speed_mps, drag_n, u_drag_n, trim_deg, "
	    "u_trim_deg, water_temperature_c, density_kgpm3, viscosity_m2ps, fn_vol, fn_l, re, c_t, "
	    "c_f, r_over_w, u_r_over_w, repeat_group, reduced_utc FROM run_results WHERE run_id = ?",
	    run_id, "reading a run result", fill_result, out, err);
}

int
db_run_result_delete(struct db *db, int64_t run_id, struct util_err *err)
{
	static const char *const sql[] = {
		"DELETE FROM run_results WHERE run_id = ?",
		"DELETE FROM channel_stats WHERE run_id = ?",
	};
	sqlite3_stmt *st;
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(sql); i++) {
		if (prep(db, sql[i], &st, err) != 0)
			return -1;
		sqlite3_bind_int64(st, 1, run_id);
		if (step_done(db, st, "removing a stale result", err) != 0)
			return -1;
	}
	return db_comparison_delete(db, run_id, err);
}

/* ---- comparisons ---- */

int
db_comparison_delete(struct db *db, int64_t run_id, struct util_err *err)
{
	sqlite3_stmt *st;

	if (prep(db, "DELETE FROM comparisons WHERE run_id = ?", &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	return step_done(db, st, "removing a stale comparison", err);
}

int
db_comparison_put(struct db *db, const struct db_comparison *c, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];

	stamp_given_or_now(now, sizeof now, c->compared_utc);
	if (prep(db, "INSERT OR REPLACE INTO comparisons (run_id, r_over_w_pred, trim_deg_pred, "
	    "d_r_over_w, d_trim_deg, status, method, compared_utc) VALUES (?,?,?,?,?,?,?,?)",
	    &st, err) != 0)
		return -1;
	sqlite3_bind_int64(st, 1, c->run_id);
	bind_real(st, 2, c->r_over_w_pred);
	bind_real(st, 3, c->trim_deg_pred);
	bind_real(st, 4, c->d_r_over_w);
	bind_real(st, 5, c->d_trim_deg);
	sqlite3_bind_text(st, 6, c->status, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 7, c->method, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 8, now, -1, SQLITE_TRANSIENT);
	return step_done(db, st, "storing a comparison", err);
}

static void
fill_comparison(sqlite3_stmt *st, int64_t run_id, void *p)
{
	struct db_comparison *out = p;

	out->run_id = run_id;
	out->r_over_w_pred = db_col_real_get(st, 0);
	out->trim_deg_pred = db_col_real_get(st, 1);
	out->d_r_over_w = db_col_real_get(st, 2);
	out->d_trim_deg = db_col_real_get(st, 3);
	db_col_text_get(st, 4, out->status, sizeof out->status);
	db_col_text_get(st, 5, out->method, sizeof out->method);
	db_col_text_get(st, 6, out->compared_utc, sizeof out->compared_utc);
}

int
db_comparison_get(struct db *db, int64_t run_id, struct db_comparison *out, struct util_err *err)
{
	return get_by_run(db, "SELECT r_over_w_pred, trim_deg_pred, d_r_over_w, d_trim_deg, "
	    "status, method, compared_utc FROM comparisons WHERE run_id = ?", run_id,
	    "reading a comparison", fill_comparison, out, err);
}
