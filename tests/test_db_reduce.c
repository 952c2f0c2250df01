/*
 * test_db_reduce.c - the reduction tables through db_reduce.h: each
 * field stored and read back as itself (every value distinct, so a
 * column bound or read in another's place shows), what is not finite
 * read back as NAN, the steady window's rules (an operator's window kept
 * over later detections, cleared back to the detected one or to no row),
 * the stamps given kept, and a result's removal taking its statistics
 * and comparison with it.  The report's tests went through these only
 * where a report shows them; a mutation audit of db_reduce.c (T44) found
 * most of its columns and rules changeable unseen.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/util.h"
#include "db/db.h"
#include "db/db_internal.h"
#include "db/db_reduce.h"
#include "tests/lib_db.h"

struct fx {
	char dir[256];
	char path[300];
	struct db *db;
	int64_t run;
};

static int
setup(void **state)
{
	struct fx *f = calloc(1, sizeof *f);

	/* cmocka runs no teardown after a failed setup: what it made goes here */
	if (f == NULL)
		return -1;
	snprintf(f->dir, sizeof f->dir, "/tmp/test_db_reduce.XXXXXX");
	if (mkdtemp(f->dir) == NULL)
		goto out;
	snprintf(f->path, sizeof f->path, "%s/t.db", f->dir);
	if (test_db_run_new(f->path, NULL, &f->db, &f->run) == 0) {
		*state = f;
		return 0;
	}
	test_db_dir_remove(f->dir);
out:
	free(f);
	return -1;
}

static int
teardown(void **state)
{
	struct fx *f = *state;

	db_close(f->db);
	test_db_dir_remove(f->dir);
	free(f);
	return 0;
}

#define OLD_UTC "2026-01-02T03:04:05.000Z"

/*
 * The window in force: the detected one until an operator sets one, which
 * later detections leave in force (both ends and its stamp) while they
 * refresh the detected pair beside it; clearing it puts the detected one
 * back in force, stamped now, or removes a row that has no detected one.
 * t2 must exceed t1 (equal is refused) and t1 may be 0.
 */
static void
windows(void **state)
{
	struct fx *f = *state;
	struct db_window w;
	struct util_err e;

	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 1);
	assert_int_equal(db_window_set_auto(f->db, f->run, 3.0, 3.0, &e), -1);
	assert_string_equal(e.field, "window");
	assert_int_equal(db_window_set_operator(f->db, f->run, 3.0, 3.0, &e), -1);
	assert_int_equal(db_window_set_auto(f->db, f->run, -0.5, 3.0, &e), -1);

	/* an operator's window with no detected one, at t1 = 0, its stamp given */
	assert_int_equal(db_window_set_operator_at(f->db, f->run, 0.0, 4.0, OLD_UTC, &e), 0);
	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 0);
	assert_true(isnan(w.auto_t1_s) && isnan(w.auto_t2_s));
	assert_true(w.t1_s == 0.0 && w.t2_s == 4.0);
	assert_string_equal(w.source, "operator");
	assert_string_equal(w.set_utc, OLD_UTC);
	assert_int_equal(db_window_clear_operator(f->db, f->run, &e), 0);
	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 1);	/* nothing to fall back on */

	assert_int_equal(db_window_set_auto(f->db, f->run, 1.25, 6.5, &e), 0);
	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 0);
	assert_true(w.auto_t1_s == 1.25 && w.auto_t2_s == 6.5 && w.t1_s == 1.25 && w.t2_s == 6.5);
	assert_string_equal(w.source, "auto");
	assert_int_equal(db_window_set_operator_at(f->db, f->run, 2.0, 5.0, OLD_UTC, &e), 0);
	assert_int_equal(db_window_set_auto(f->db, f->run, 1.5, 7.0, &e), 0);
	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 0);
	assert_true(w.auto_t1_s == 1.5 && w.auto_t2_s == 7.0);
	assert_true(w.t1_s == 2.0 && w.t2_s == 5.0);
	assert_string_equal(w.source, "operator");
	assert_string_equal(w.set_utc, OLD_UTC);
	assert_int_equal(db_window_clear_operator(f->db, f->run, &e), 0);
	assert_int_equal(db_window_get(f->db, f->run, &w, &e), 0);
	assert_true(w.t1_s == 1.5 && w.t2_s == 7.0);
	assert_string_equal(w.source, "auto");
	assert_string_not_equal(w.set_utc, OLD_UTC);
	assert_int_equal(strlen(w.set_utc), strlen(OLD_UTC));
}

/* Statistics rows, every column its own value; replacing leaves only the new rows. */
static void
chan_stats(void **state)
{
	struct fx *f = *state;
	struct db_chan_stats rows[2], *got;
	struct util_err e;
	size_t n, i;

	memset(rows, 0, sizeof rows);
	for (i = 0; i < 2; i++) {
		double b = 10.0 * (double)(i + 1);

		rows[i].run_id = f->run;
		rows[i].channel_idx = (int)i + 3;
		rows[i].n = 1000 + (int64_t)i;
		rows[i].mean = b + 0.1;
		rows[i].sd = b + 0.2;
		rows[i].steadiness = b + 0.3;
		rows[i].n_eff = b + 0.4;
		rows[i].u_a = b + 0.5;
		rows[i].u_b = b + 0.6;
		rows[i].u = b + 0.7;
		rows[i].u_exp = b + 0.8;
	}
	rows[1].steadiness = INFINITY;	/* not finite: not computed, read back as NAN */
	assert_int_equal(db_chan_stats_replace(f->db, f->run, rows, 2, &e), 0);
	assert_int_equal(db_chan_stats_list(f->db, f->run, &got, &n, &e), 0);
	assert_int_equal(n, 2);
	for (i = 0; i < 2; i++) {
		assert_int_equal(got[i].run_id, f->run);
		assert_int_equal(got[i].channel_idx, rows[i].channel_idx);
		assert_int_equal(got[i].n, rows[i].n);
		assert_true(got[i].mean == rows[i].mean);
		assert_true(got[i].sd == rows[i].sd);
		assert_true(got[i].u_b == rows[i].u_b);
		assert_true(got[i].n_eff == rows[i].n_eff);
		assert_true(got[i].u_a == rows[i].u_a);
		assert_true(got[i].u == rows[i].u);
		assert_true(got[i].u_exp == rows[i].u_exp);
	}
	assert_true(got[0].steadiness == rows[0].steadiness);
	assert_true(isnan(got[1].steadiness));
	free(got);
	assert_int_equal(db_chan_stats_replace(f->db, f->run, rows + 1, 1, &e), 0);
	assert_int_equal(db_chan_stats_list(f->db, f->run, &got, &n, &e), 0);
	assert_int_equal(n, 1);
	assert_int_equal(got[0].channel_idx, 4);
	free(got);
}

/*
 * A run's result and comparison, every column its own value; repeat
 * group 0 is none (NULL in the file, which the report's SQL groups by);
 * the stamps given kept; removing the result takes its statistics and
 * comparison with it.
 */
static void
result_and_comparison(void **state)
{
	struct fx *f = *state;
	struct db_run_result r, g;
	struct db_comparison c, h;
	struct db_chan_stats st;
	struct util_err e;
	double *in[16], *out[16];
	size_t i;

	memset(&r, 0, sizeof r);
	memset(&g, 0, sizeof g);
	r.run_id = f->run;
	in[0] = &r.speed_mps, out[0] = &g.speed_mps;
	in[1] = &r.u_speed_mps, out[1] = &g.u_speed_mps;
	in[2] = &r.drag_n, out[2] = &g.drag_n;
	in[3] = &r.u_drag_n, out[3] = &g.u_drag_n;
	in[4] = &r.trim_deg, out[4] = &g.trim_deg;
	in[5] = &r.u_trim_deg, out[5] = &g.u_trim_deg;
	in[6] = &r.water_temperature_c, out[6] = &g.water_temperature_c;
	in[7] = &r.density_kgpm3, out[7] = &g.density_kgpm3;
	in[8] = &r.viscosity_m2ps, out[8] = &g.viscosity_m2ps;
	in[9] = &r.fn_vol, out[9] = &g.fn_vol;
	in[10] = &r.fn_l, out[10] = &g.fn_l;
	in[11] = &r.re, out[11] = &g.re;
	in[12] = &r.c_t, out[12] = &g.c_t;
	in[13] = &r.c_f, out[13] = &g.c_f;
	in[14] = &r.r_over_w, out[14] = &g.r_over_w;
	in[15] = &r.u_r_over_w, out[15] = &g.u_r_over_w;
	for (i = 0; i < 16; i++)
		*in[i] = 1.0 + 0.125 * (double)i;
	snprintf(r.reduced_utc, sizeof r.reduced_utc, "%s", OLD_UTC);
	assert_int_equal(db_run_result_put(f->db, &r, &e), 0);
	assert_int_equal(db_run_result_get(f->db, f->run, &g, &e), 0);
	for (i = 0; i < 16; i++)
		if (*out[i] != *in[i])
			fail_msg("result field %zu: %.17g stored as %.17g", i, *in[i], *out[i]);
	assert_int_equal(g.repeat_group, 0);
	assert_string_equal(g.reduced_utc, OLD_UTC);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM run_results WHERE "
	    "repeat_group IS NULL"), 1);
	r.repeat_group = 7;
	assert_int_equal(db_run_result_put(f->db, &r, &e), 0);
	assert_int_equal(db_run_result_get(f->db, f->run, &g, &e), 0);
	assert_int_equal(g.repeat_group, 7);

	memset(&c, 0, sizeof c);
	c.run_id = f->run;
	c.r_over_w_pred = 0.11;
	c.trim_deg_pred = 3.25;
	c.d_r_over_w = -0.004;
	c.d_trim_deg = 0.375;
	snprintf(c.status, sizeof c.status, "ok");
	snprintf(c.method, sizeof c.method, "planing_full vehicle.ini");
	snprintf(c.compared_utc, sizeof c.compared_utc, "%s", OLD_UTC);
	assert_int_equal(db_comparison_put(f->db, &c, &e), 0);
	assert_int_equal(db_comparison_get(f->db, f->run, &h, &e), 0);
	assert_int_equal(h.run_id, f->run);
	assert_true(h.r_over_w_pred == c.r_over_w_pred && h.trim_deg_pred == c.trim_deg_pred);
	assert_true(h.d_r_over_w == c.d_r_over_w && h.d_trim_deg == c.d_trim_deg);
	assert_string_equal(h.status, "ok");
	assert_string_equal(h.method, "planing_full vehicle.ini");
	assert_string_equal(h.compared_utc, OLD_UTC);

	memset(&st, 0, sizeof st);
	st.channel_idx = 0;
	st.n = 5;
	st.mean = st.sd = st.steadiness = st.n_eff = st.u_a = st.u_b = st.u = st.u_exp = 1.0;
	assert_int_equal(db_chan_stats_replace(f->db, f->run, &st, 1, &e), 0);
	assert_int_equal(db_run_result_delete(f->db, f->run, &e), 0);
	assert_int_equal(db_run_result_get(f->db, f->run, &g, &e), 1);
	assert_int_equal(db_comparison_get(f->db, f->run, &h, &e), 1);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM channel_stats"), 0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(windows, setup, teardown),
		cmocka_unit_test_setup_teardown(chan_stats, setup, teardown),
		cmocka_unit_test_setup_teardown(result_and_comparison, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
