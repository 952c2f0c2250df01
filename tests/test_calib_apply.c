/*
 * test_calib_apply.c - re-applying a calibration to a stored run.
 *
 * A run with three channels (drag on calibration A, trim, speed) and
 * known raw counts is stored in a fresh database.  Re-applying drag to
 * calibration B must change its engineering values exactly to what B
 * gives (computed here by hand from B's coefficients, the linear board
 * converter and the zero), leave every stored block byte for byte as it
 * was, record old id, new id and time in calib_history and an event, drop
 * the results made with A, and change nothing at all when it is refused.
 * The last case drives the same through `tank calib apply` (needs $BIN).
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
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/util.h"
#include "db/db.h"
#include "tests/lib_channel.h"
#include "db/db_calib.h"
#include "db/db_internal.h"
#include "tests/lib_db.h"

/* A record by hand: value = C0 + C1 x, x in volts, of instrument inst. */
static char *
record_of(const char *inst, const char *id, const char *quantity, const char *unit, double c0,
    double c1, double lo, double hi, const char *date)
{
	char *buf = malloc(2048);

	assert_non_null(buf);
	snprintf(buf, 2048,
	    "[calibration]\nformat = 1\nid = %s\ninstrument = %s\nquantity = %s\nunit = %s\n"
	    "input = volts\ndate = %s\n[model]\nkind = polynomial\norder = 1\n"
	    "coef = %.17g, %.17g\ncov0 = 1e-6, 0\ncov1 = 0, 1e-6\ndof = 10\nresidual_sd = 0.01\n"
	    "max_error = 0.02\nhysteresis = n/a\nu_b = 0.01\nu_k2 = 0.02\nrange_lo = %g\n"
	    "range_hi = %g\ninput_lo = %.17g\ninput_hi = %.17g\n",
	    id, inst, quantity, unit, date, c0, c1, lo, hi, (lo - c0) / c1, (hi - c0) / c1);
	return buf;
}

static char *
record(const char *id, const char *quantity, const char *unit, double c0, double c1,
    double lo, double hi, const char *date)
{
	return record_of("inst", id, quantity, unit, c0, c1, lo, hi, date);
}

#define A_C0 -0.125
#define A_C1 10.0
#define B_C0 -0.1
#define B_C1 9.95
#define ZERO_V 0.0125
#define NCOUNT 300

struct fx {
	char dir[256];
	char path[300];
	char caldir[300];
	struct db *db;
	int64_t run;
	struct calib *a, *b, *t;
	char *text_a, *text_b, *text_t;
};

static uint32_t
count_at(int i)
{
	/* 0 V is count 32767.5; drag readings from about 0 to 45 N */
	return 32768u + (uint32_t)((i * 7919) % 15000);
}

static void
put_cal(struct db *db, const struct calib *c)
{
	struct db_calibration r;
	struct util_err e;

	memset(&r, 0, sizeof r);
	snprintf(r.id, sizeof r.id, "%s", calib_id(c));
	snprintf(r.instrument, sizeof r.instrument, "%s", calib_instrument(c));
	snprintf(r.quantity, sizeof r.quantity, "%s", calib_quantity(c));
	snprintf(r.unit, sizeof r.unit, "%s", calib_unit(c));
	assert_int_equal(db_calibration_put(db, &r, calib_text(c), &e), 0);
}

static void
write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

static int teardown(void **state);

static int
setup(void **state)
{
	struct fx *f = calloc(1, sizeof *f);
	struct db_channel ch;
	struct util_err e;
	uint32_t counts[NCOUNT];
	char p[400];
	int i, k;
	static const char *const names[] = { "drag", "trim", "speed" };
	static const char *const units[] = { "N", "deg", "V" };

	if (f == NULL)
		return -1;
	util_err_clear(&e);
	snprintf(f->dir, sizeof f->dir, "/tmp/test_calib_apply.XXXXXX");
	if (mkdtemp(f->dir) == NULL) {
		free(f);
		return -1;
	}
	*state = f;
	snprintf(f->path, sizeof f->path, "%s/t.db", f->dir);
	snprintf(f->caldir, sizeof f->caldir, "%s/cal", f->dir);
	mkdir(f->caldir, 0755);
	f->text_a = record("lc50n-A", "drag", "N", A_C0, A_C1, 0, 50, "2026-12-01");
	f->text_b = record("lc50n-B", "drag", "N", B_C0, B_C1, 0, 50, "2026-12-10");
	f->text_t = record("incl-X", "trim", "deg", 0.01, 3.0, -15, 15, "2026-12-10");
	f->a = calib_parse(f->text_a, "A", &e);
	f->b = calib_parse(f->text_b, "B", &e);
	f->t = calib_parse(f->text_t, "T", &e);
	if (f->a == NULL || f->b == NULL || f->t == NULL)
		goto fail;
	snprintf(p, sizeof p, "%s/lc50n-B.cal", f->caldir);
	write_file(p, f->text_b);
	snprintf(p, sizeof p, "%s/incl-X.cal", f->caldir);
	write_file(p, f->text_t);

	if (test_db_run_new(f->path, "2026-12-11T10:00:00.000Z", &f->db, &f->run) != 0)
		goto fail;
	put_cal(f->db, f->a);
	put_cal(f->db, f->t);
	for (k = 0; k < 3; k++) {
		test_board_channel(&ch, f->run, k, names[k], names[k], units[k]);
		snprintf(ch.calib_id, sizeof ch.calib_id, "%s", k == 0 ? "lc50n-A" : k == 1 ? "incl-X" : "");
		ch.zero_volts = k == 0 ? ZERO_V : NAN;
		if (db_channel_add(f->db, &ch, &e) != 0)
			goto fail;
		for (i = 0; i < NCOUNT; i++)
			counts[i] = count_at(i + 1000 * k);
		if (db_block_append(f->db, f->run, k, 0, counts, NCOUNT / 2, &e) != 0 ||
		    db_block_append(f->db, f->run, k, NCOUNT / 2, counts + NCOUNT / 2, NCOUNT / 2,
		    &e) != 0)
			goto fail;
	}
	/* closed, as tankd leaves a run: an open run is not re-calibrated */
	if (db_run_close(f->db, f->run, DB_RUN_OK, NCOUNT, NAN, &e) != 0)
		goto fail;
	/* results "made with A", which a re-application must not leave behind */
	if (sqlite3_exec(db_sqlite(f->db),
	    "INSERT INTO channel_stats VALUES (1, 0, 10, 20.0, 1.0, 0.03, 10, 0.3, 0.01, 0.3, 0.6);"
	    "INSERT INTO run_results(run_id, drag_n, reduced_utc) VALUES (1, 20.0, 'x');",
	    NULL, NULL, NULL) != SQLITE_OK)
		goto fail;
	return 0;
fail:
	/* cmocka runs no teardown after a failed setup: the directory and all in it go here */
	teardown(state);
	return -1;
}

static int
teardown(void **state)
{
	struct fx *f = *state;
	char cmd[700];

	db_close(f->db);
	calib_free(f->a);
	calib_free(f->b);
	calib_free(f->t);
	free(f->text_a);
	free(f->text_b);
	free(f->text_t);
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", f->dir);
	if (system(cmd) != 0)
		return -1;
	free(f);
	return 0;
}

/* Every byte of every block, and its CRC, in one buffer. */
static char *
blocks_snapshot(struct db *db, size_t *len)
{
	sqlite3_stmt *st;
	char *buf = NULL;
	size_t n = 0;
	FILE *m = open_memstream(&buf, &n);

	assert_non_null(m);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(db), "SELECT id, run_id, channel_idx, "
	    "first_scan, n, raw, crc32 FROM blocks ORDER BY id", -1, &st, NULL), SQLITE_OK);
	while (sqlite3_step(st) == SQLITE_ROW) {
		fprintf(m, "%lld %lld %lld %lld %lld %lld:", sqlite3_column_int64(st, 0),
		    sqlite3_column_int64(st, 1), sqlite3_column_int64(st, 2),
		    sqlite3_column_int64(st, 3), sqlite3_column_int64(st, 4),
		    sqlite3_column_int64(st, 6));
		fwrite(sqlite3_column_blob(st, 5), 1, (size_t)sqlite3_column_bytes(st, 5), m);
	}
	sqlite3_finalize(st);
	fclose(m);
	*len = n;
	return buf;
}

/* Engineering values of run-channel idx through what the database says now. */
static double *
values_now(struct db *db, int64_t run, int idx, char *calid, size_t calid_len)
{
	struct db_channel *chs;
	struct calib_chain chain;
	struct calib *cal;
	struct util_err e;
	uint32_t *counts;
	int64_t first;
	size_t n, nch, i;
	double *v;

	assert_int_equal(db_channel_list(db, run, &chs, &nch, &e), 0);
	assert_int_equal(db_calib_chain(db, &chs[idx], &chain, &cal, &e), 0);
	snprintf(calid, calid_len, "%s", chs[idx].calib_id);
	assert_int_equal(db_channel_read(db, run, idx, 0, &counts, &n, &first, &e), 0);
	assert_int_equal((int)n, NCOUNT);
	v = malloc(n * sizeof *v);
	assert_non_null(v);
	for (i = 0; i < n; i++)
		v[i] = calib_chain_value(&chain, counts[i]);
	free(counts);
	free(chs);
	calib_free(cal);
	return v;
}

static double
volts_of(uint32_t c)
{
	return -10.0 + 20.0 * c / 65535.0;
}

static void
test_reapply_changes_values_not_raw(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg;
	struct db_calib_history *h;
	struct db_event *ev;
	struct util_err e;
	size_t n, len0, len1, i, nev;
	char *snap0, *snap1, id[64];
	double *before, *after, *trim_before, *trim_after;
	char *stored;

	snap0 = blocks_snapshot(f->db, &len0);
	before = values_now(f->db, f->run, 0, id, sizeof id);
	assert_string_equal(id, "lc50n-A");
	trim_before = values_now(f->db, f->run, 1, id, sizeof id);
	/* A: F = A_C0 + A_C1 v minus the same at the zero = A_C1 (v - ZERO_V) */
	for (i = 0; i < NCOUNT; i++)
		assert_true(fabs(before[i] - A_C1 * (volts_of(count_at((int)i)) - ZERO_V)) <
		    1e-12 * 50);

	util_err_clear(&e);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, f->b, &chg, &n, &e), 0);
	assert_int_equal((int)n, 1);
	assert_int_equal(chg[0].idx, 0);
	assert_string_equal(chg[0].old_id, "lc50n-A");
	assert_string_equal(chg[0].new_id, "lc50n-B");
	free(chg);

	after = values_now(f->db, f->run, 0, id, sizeof id);
	assert_string_equal(id, "lc50n-B");
	for (i = 0; i < NCOUNT; i++) {
		double v = volts_of(count_at((int)i));

		/* B through the same zero: B_C1 (v - ZERO_V); and the ratio to A is B_C1/A_C1 */
		assert_true(fabs(after[i] - B_C1 * (v - ZERO_V)) < 1e-12 * 50);
		if (fabs(before[i]) > 1.0)
			assert_true(fabs(after[i] / before[i] - B_C1 / A_C1) < 1e-12);
	}
	/* the trim channel is untouched */
	trim_after = values_now(f->db, f->run, 1, id, sizeof id);
	assert_string_equal(id, "incl-X");
	assert_memory_equal(trim_before, trim_after, NCOUNT * sizeof(double));

	/* raw data identical, byte for byte, CRCs included */
	snap1 = blocks_snapshot(f->db, &len1);
	assert_int_equal((int)len0, (int)len1);
	assert_memory_equal(snap0, snap1, len0);

	/* the trail: history, event, the record copied in full */
	assert_int_equal(db_calib_history_list(f->db, f->run, &h, &n, &e), 0);
	assert_int_equal((int)n, 1);
	assert_string_equal(h[0].old_id, "lc50n-A");
	assert_string_equal(h[0].new_id, "lc50n-B");
	assert_int_equal(h[0].channel_idx, 0);
	assert_true(strlen(h[0].applied_utc) >= 20);
	free(h);
	assert_int_equal(db_event_list(f->db, 0, f->run, &ev, &nev, &e), 0);
	{
		int found = 0;

		for (i = 0; i < nev; i++)
			if (strcmp(ev[i].kind, "calib_apply") == 0 && ev[i].channel_idx == 0 &&
			    strstr(ev[i].detail, "lc50n-A -> lc50n-B") != NULL)
				found++;
		assert_int_equal(found, 1);
	}
	free(ev);
	assert_int_equal(db_calibration_record(f->db, "lc50n-B", &stored, &e), 0);
	assert_string_equal(stored, f->text_b);
	free(stored);
	/* results made with A are gone */
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM channel_stats"), 0);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM run_results"), 0);

	/* applying it again changes nothing and records nothing */
	assert_int_equal(db_calib_apply(f->db, f->run, "drag", f->b, &chg, &n, &e), 0);
	assert_int_equal((int)n, 0);
	assert_null(chg);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 1);

	free(snap0);
	free(snap1);
	free(before);
	free(after);
	free(trim_before);
	free(trim_after);
}

static void
test_refused_changes_nothing(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg;
	struct util_err e;
	struct calib *b2;
	char *t2, id[64];
	size_t n;
	double *before, *after;

	before = values_now(f->db, f->run, 0, id, sizeof id);
	util_err_clear(&e);
	/* a drag calibration on the trim channel */
	assert_int_equal(db_calib_apply(f->db, f->run, "trim", f->b, &chg, &n, &e), -1);
	assert_string_equal(e.field, "channel");
	assert_non_null(strstr(e.msg, "measures trim"));
	/* no such channel, no such run, no channel of that quantity */
	assert_int_equal(db_calib_apply(f->db, f->run, "heave", f->b, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "no channel 'heave'"));
	assert_int_equal(db_calib_apply(f->db, 99, NULL, f->b, &chg, &n, &e), -1);
	/* the same id with other text: ids are versions */
	put_cal(f->db, f->b);
	t2 = record("lc50n-B", "drag", "N", B_C0, 9.9, 0, 50, "2026-12-10");
	b2 = calib_parse(t2, "B2", &e);
	assert_non_null(b2);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, b2, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "different text"));
	calib_free(b2);
	free(t2);

	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM events WHERE kind = 'calib_apply'"), 0);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM channel_stats"), 1);
	after = values_now(f->db, f->run, 0, id, sizeof id);
	assert_string_equal(id, "lc50n-A");
	assert_memory_equal(before, after, NCOUNT * sizeof(double));
	free(before);
	free(after);
}

static void
test_reading_range(void **state)
{
	struct fx *f = *state;
	struct db_channel *chs;
	struct calib_chain chain;
	struct calib *cal;
	struct util_err e;
	double lo, hi, want_lo = INFINITY, want_hi = -INFINITY;
	int64_t n;
	size_t nch;
	int i;

	assert_int_equal(db_channel_list(f->db, f->run, &chs, &nch, &e), 0);
	assert_int_equal(db_calib_chain(f->db, &chs[0], &chain, &cal, &e), 0);
	assert_int_equal(db_calib_reading_range(f->db, f->run, 0, &chain, &lo, &hi, &n, &e), 0);
	for (i = 0; i < NCOUNT; i++) {
		double r = A_C0 + A_C1 * volts_of(count_at(i));

		want_lo = fmin(want_lo, r);
		want_hi = fmax(want_hi, r);
	}
	assert_int_equal((int)n, NCOUNT);
	assert_true(fabs(lo - want_lo) < 1e-12 * 50 && fabs(hi - want_hi) < 1e-12 * 50);
	calib_free(cal);
	/*
	 * a falling chain (a converter of -2^-15 V a count, no record: the
	 * reading is the volts): lo is the largest count's, hi the smallest's
	 */
	{
		struct calib_conv conv;
		uint32_t mn = UINT32_MAX, mx = 0;

		assert_int_equal(calib_conv_parse(&conv, "poly:32767.5:0,-0.000030517578125", -10, 10,
		    65535, &e), 0);
		calib_chain_init(&chain, &conv, NULL, 0, 0.0);
		for (i = 0; i < NCOUNT; i++) {
			mn = count_at(i) < mn ? count_at(i) : mn;
			mx = count_at(i) > mx ? count_at(i) : mx;
		}
		assert_int_equal(db_calib_reading_range(f->db, f->run, 0, &chain, &lo, &hi, &n, &e), 0);
		assert_true(lo == calib_conv_to_volts(&conv, mx));
		assert_true(hi == calib_conv_to_volts(&conv, mn));
		assert_true(lo < hi);
	}
	free(chs);
}

/*
 * system(cmd), cmd sending its output to the file out; that output read
 * back into buf (at most buf_len - 1 bytes, NUL-terminated).  Returns
 * system's status.
 */
static int
cli_run(const char *cmd, const char *out, char *buf, size_t buf_len)
{
	FILE *fp;
	size_t len;
	int rc;

	rc = system(cmd);
	fp = fopen(out, "r");
	assert_non_null(fp);
	len = fread(buf, 1, buf_len - 1, fp);
	buf[len] = '\0';
	fclose(fp);
	return rc;
}

/* The command: re-point, warnings for age, exit status, and a refusal. */
static void
test_cli(void **state)
{
	struct fx *f = *state;
	const char *bin = getenv("BIN"), *vg;
	char cmd[4096], top[1024], out[400], buf[2048];
	int rc;

	if (bin == NULL) {
		skip();
		return;
	}
	/* under make test-valgrind the command runs under valgrind too */
	vg = getenv("TANK_VALGRIND") ? getenv("TANK_VALGRIND") : "";
	if (bin[0] == '/')
		snprintf(top, sizeof top, "%s %s", vg, bin);
	else if (getenv("TOP") != NULL)
		snprintf(top, sizeof top, "%s %s/%s", vg, getenv("TOP"), bin);
	else
		snprintf(top, sizeof top, "%s %s", vg, bin);
	db_close(f->db);
	f->db = NULL;
	snprintf(out, sizeof out, "%s/out.txt", f->dir);
	/* the run starts now (db_run_open), B is of 2026-12-10: older than 0.5 days */
	snprintf(cmd, sizeof cmd, "%s/tank calib apply --run %lld --calib lc50n-B --db '%s' "
	    "--dir '%s' --max-age-days 0.5 >'%s' 2>&1", top, (long long)f->run, f->path,
	    f->caldir, out);
	rc = cli_run(cmd, out, buf, sizeof buf);
	if (rc != 0 || strstr(buf, "channel drag: calibration lc50n-A -> lc50n-B") == NULL ||
	    strstr(buf, "warning") == NULL || strstr(buf, "days old") == NULL) {
		print_error("rc %d, output:\n%s\n", rc, buf);
		fail();
	}
	/* a trim calibration on the drag channel: exit 1, the reason named */
	snprintf(cmd, sizeof cmd, "%s/tank calib apply --run %lld --calib incl-X --channel drag "
	    "--db '%s' --dir '%s' >'%s' 2>&1", top, (long long)f->run, f->path, f->caldir, out);
	rc = system(cmd);
	assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 1);
	/* check: both calibrated channels are older than 0.5 days; 0 turns the age check off */
	snprintf(cmd, sizeof cmd, "%s/tank calib check --run %lld --db '%s' --max-age-days 0.5 "
	    ">'%s' 2>&1", top, (long long)f->run, f->path, out);
	rc = cli_run(cmd, out, buf, sizeof buf);
	if (rc != 0 || strstr(buf, "channel drag: calibration lc50n-B (2026-12-10) is") == NULL ||
	    strstr(buf, "channel trim: calibration incl-X") == NULL ||
	    strstr(buf, "2 calibrated channels checked, 2 warnings") == NULL) {
		print_error("rc %d, output:\n%s\n", rc, buf);
		fail();
	}
	snprintf(cmd, sizeof cmd, "%s/tank calib check --run %lld --db '%s' --max-age-days 0 "
	    ">'%s' 2>&1", top, (long long)f->run, f->path, out);
	rc = cli_run(cmd, out, buf, sizeof buf);
	if (rc != 0 || strstr(buf, "2 calibrated channels checked, 0 warnings") == NULL ||
	    strstr(buf, " drag       lc50n-B                  2026-12-10 ") == NULL) {
		print_error("rc %d, output:\n%s\n", rc, buf);
		fail();
	}
	/* history: the one re-calibration, old and new */
	snprintf(cmd, sizeof cmd, "%s/tank calib history --db '%s' >'%s' 2>&1", top, f->path, out);
	rc = cli_run(cmd, out, buf, sizeof buf);
	if (rc != 0 || strstr(buf, " drag       lc50n-A                  lc50n-B") == NULL) {
		print_error("rc %d, output:\n%s\n", rc, buf);
		fail();
	}
	{
		struct util_err e;

		assert_int_equal(db_open(f->path, 0, 0, &f->db, &e), 0);
	}
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 1);
	assert_int_equal(test_db_int(f->db,
	    "SELECT count(*) FROM channels WHERE calib_id = 'lc50n-B' AND idx = 0"), 1);
}

static double
measured_speed(struct db *db, int64_t run)
{
	struct db_run r;
	struct util_err e;

	assert_int_equal(db_run_get(db, run, &r, &e), 0);
	return r.measured_speed_mps;
}

/*
 * A second drag channel of another instrument (an aft load cell, as a
 * fwd/aft pair would have): applying the fwd cell's record without
 * --channel must not give the aft cell its sensitivity.  The old code
 * re-pointed both (the review's factor-of-two case).
 */
static void
test_other_instrument_refused(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct db_channel ch;
	struct util_err e;
	struct calib *aft_a, *aft_b;
	char *ta, *tb, id[64];
	uint32_t counts[NCOUNT];
	size_t n = 0;
	double *before, *after;
	int i;

	ta = record_of("lcaft", "lcaft-A", "drag", "N", 0.0, 2 * A_C1, 0, 50, "2026-12-01");
	tb = record_of("lcaft", "lcaft-B", "drag", "N", 0.0, 2 * B_C1, 0, 50, "2026-12-10");
	aft_a = calib_parse(ta, "aft A", &e);
	aft_b = calib_parse(tb, "aft B", &e);
	assert_non_null(aft_a);
	assert_non_null(aft_b);
	put_cal(f->db, aft_a);
	test_board_channel(&ch, f->run, 3, "drag_aft", "drag", "N");
	snprintf(ch.calib_id, sizeof ch.calib_id, "lcaft-A");
	ch.zero_volts = ZERO_V;
	assert_int_equal(db_channel_add(f->db, &ch, &e), 0);
	for (i = 0; i < NCOUNT; i++)
		counts[i] = count_at(i + 3000);
	assert_int_equal(db_block_append(f->db, f->run, 3, 0, counts, NCOUNT, &e), 0);
	before = values_now(f->db, f->run, 3, id, sizeof id);

	/* without --channel: refused, the aft channel named, nothing changed */
	util_err_clear(&e);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, f->b, &chg, &n, &e), -1);
	assert_null(chg);
	assert_int_equal((int)n, 0);
	assert_string_equal(e.field, "channel");
	if (strstr(e.msg, "drag_aft (lcaft-A)") == NULL || strstr(e.msg, "--channel") == NULL ||
	    strstr(e.msg, "instrument inst") == NULL) {
		print_error("message: %s\n", e.msg);
		fail();
	}
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM channel_stats"), 1);
	assert_int_equal(test_db_int(f->db,
	    "SELECT count(*) FROM channels WHERE idx = 0 AND calib_id = 'lc50n-A'"), 1);
	assert_int_equal(test_db_int(f->db,
	    "SELECT count(*) FROM channels WHERE idx = 3 AND calib_id = 'lcaft-A'"), 1);
	/* the aft cell's own record, without --channel: the fwd channel is in the way */
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, aft_b, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "drag (lc50n-A)"));
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);

	/* naming the channel: only that one moves, the aft values are A's to the bit */
	assert_int_equal(db_calib_apply(f->db, f->run, "drag", f->b, &chg, &n, &e), 0);
	assert_int_equal((int)n, 1);
	assert_int_equal(chg[0].idx, 0);
	free(chg);
	after = values_now(f->db, f->run, 3, id, sizeof id);
	assert_string_equal(id, "lcaft-A");
	assert_memory_equal(before, after, NCOUNT * sizeof(double));
	free(after);
	assert_int_equal(db_calib_apply(f->db, f->run, "drag_aft", aft_b, &chg, &n, &e), 0);
	assert_int_equal((int)n, 1);
	assert_int_equal(chg[0].idx, 3);
	free(chg);
	after = values_now(f->db, f->run, 3, id, sizeof id);
	assert_string_equal(id, "lcaft-B");
	for (i = 0; i < NCOUNT; i++)
		assert_true(fabs(after[i] - 2 * B_C1 * (volts_of(count_at(i + 3000)) - ZERO_V)) <
		    1e-12 * 100);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 2);

	free(before);
	free(after);
	calib_free(aft_a);
	calib_free(aft_b);
	free(ta);
	free(tb);
}

/* Two uncalibrated channels of one quantity: which one is meant is not known. */
static void
test_uncalibrated_pair_refused(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct db_channel ch;
	struct util_err e;
	struct calib *sp;
	char *t;
	size_t n = 0;

	test_board_channel(&ch, f->run, 3, "speed2", "speed", "V");
	assert_int_equal(db_channel_add(f->db, &ch, &e), 0);
	t = record("speed-X", "speed", "m/s", 0.0, 1.0, 0, 6, "2026-12-10");
	sp = calib_parse(t, "S", &e);
	assert_non_null(sp);
	util_err_clear(&e);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, sp, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "speed (no calibration), speed2 (no calibration)"));
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);
	calib_free(sp);
	free(t);
}

/*
 * tankd's quick measured speed (daq/pipeline.c: the mean reading over the
 * scans within 5 % of the nominal speed) must follow a speed
 * re-calibration, worked out here by hand from the counts, the linear
 * converter and the record's line.  The old code kept the stale figure.
 */
static double
speed_by_hand(double c0, double c1, double nominal)
{
	double sum = 0.0, v;
	int i, cnt = 0;

	for (i = 0; i < NCOUNT; i++) {
		v = c0 + c1 * volts_of(count_at(i + 2000));
		if (v >= 0.95 * nominal && v <= 1.05 * nominal) {
			sum += v;
			cnt++;
		}
	}
	assert_true(cnt >= 5);	/* the test means something only with scans in the band */
	return sum / cnt;
}

static void
test_measured_speed_follows(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct util_err e;
	struct calib *s1, *s2, *s3;
	char *t1, *t2, *t3;
	size_t n = 0;
	double want;

	/* a figure from "the old chain" */
	assert_int_equal(sqlite3_exec(db_sqlite(f->db),
	    "UPDATE runs SET measured_speed_mps = 2.996", NULL, NULL, NULL), SQLITE_OK);
	t1 = record("speed-X", "speed", "m/s", 0.0, 1.0, 0, 6, "2026-12-10");
	t2 = record("speed-Y", "speed", "m/s", 0.02, 1.02, 0, 6, "2026-12-11");
	/* a chain that puts no scan within 5 % of 2.1 m/s: tankd stores none */
	t3 = record("speed-Z", "speed", "m/s", 5.0, 0.1, 5, 6, "2026-12-12");
	s1 = calib_parse(t1, "S1", &e);
	s2 = calib_parse(t2, "S2", &e);
	s3 = calib_parse(t3, "S3", &e);
	assert_non_null(s1);
	assert_non_null(s2);
	assert_non_null(s3);

	/* re-pointing drag leaves the speed alone */
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, f->b, &chg, &n, &e), 0);
	free(chg);
	assert_true(measured_speed(f->db, f->run) == 2.996);

	/* the lone uncalibrated speed channel takes the record without --channel */
	util_err_clear(&e);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, s1, &chg, &n, &e), 0);
	assert_int_equal((int)n, 1);
	assert_int_equal(chg[0].idx, 2);
	free(chg);
	want = speed_by_hand(0.0, 1.0, 2.1);
	assert_true(fabs(measured_speed(f->db, f->run) - want) < 1e-12);

	assert_int_equal(db_calib_apply(f->db, f->run, "speed", s2, &chg, &n, &e), 0);
	free(chg);
	want = speed_by_hand(0.02, 1.02, 2.1);
	assert_true(fabs(measured_speed(f->db, f->run) - want) < 1e-12);

	assert_int_equal(db_calib_apply(f->db, f->run, NULL, s3, &chg, &n, &e), 0);
	free(chg);
	assert_true(isnan(measured_speed(f->db, f->run)));
	assert_int_equal(test_db_int(f->db,
	    "SELECT count(*) FROM runs WHERE measured_speed_mps IS NULL"), 1);

	calib_free(s1);
	calib_free(s2);
	calib_free(s3);
	free(t1);
	free(t2);
	free(t3);
}

/*
 * A run tankd is still recording (status open) is refused, by --run and
 * by --session, and nothing is written: tankd converts it with the
 * records it started it with, and its close stored the measured speed of
 * the old speed record under a channel re-pointed to the new one.
 */
static void
test_open_run_refused(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct db_channel ch, *chs = NULL;
	struct db_run r;
	struct util_err e;
	int64_t open_id, *skipped = NULL;
	size_t n = 0, nskip = 0;

	util_err_clear(&e);
	assert_int_equal(db_run_get(f->db, f->run, &r, &e), 0);
	r.measured_speed_mps = NAN;
	r.seq = 0;	/* the next of the session */
	r.wait_s = NAN;
	assert_int_equal(db_run_open(f->db, &r, &open_id, NULL, &e), 0);
	test_board_channel(&ch, open_id, 0, "drag", "drag", "N");
	snprintf(ch.calib_id, sizeof ch.calib_id, "lc50n-A");
	ch.zero_volts = NAN;
	assert_int_equal(db_channel_add(f->db, &ch, &e), 0);

	assert_int_equal(db_calib_apply(f->db, open_id, NULL, f->b, &chg, &n, &e), -1);
	assert_string_equal(e.field, "run");
	assert_non_null(strstr(e.msg, "is open"));
	assert_null(chg);
	util_err_clear(&e);
	assert_int_equal(db_calib_apply_session(f->db, r.session_id, NULL, f->b, &chg, &n,
	    &skipped, &nskip, &e), -1);
	assert_non_null(strstr(e.msg, "is open"));
	assert_non_null(strstr(e.msg, "no run of session"));
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);
	assert_int_equal(db_channel_list(f->db, open_id, &chs, &n, &e), 0);
	assert_string_equal(chs[0].calib_id, "lc50n-A");
	free(chs);
	assert_int_equal(db_channel_list(f->db, f->run, &chs, &n, &e), 0);
	assert_string_equal(chs[0].calib_id, "lc50n-A");
	free(chs);
	free(skipped);
}

/*
 * tankd's measured speed (daq/pipeline.c w_account, the rules
 * run_measured_speed copies): the mean reading with no zero subtracted,
 * brought to m/s from the record's unit, of the first speed channel that
 * has a record, for a "run" with a nominal speed > 0 only.  Each step is
 * one a mutant of db_calib.c got wrong unseen (T44).  A second speed
 * channel "speed2" (input 3, the speed channel's counts, an at-rest zero
 * of 0.05 V) takes a km/h record of 3.6 km/h per volt, which is
 * speed_by_hand's 1 m/s per volt; input 2 before it has no record.
 */
static void
test_speed_rules(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct db_channel ch;
	struct util_err e;
	struct calib *kmh, *s1;
	char *tk, *t1;
	uint32_t counts[NCOUNT], c0 = 0;
	size_t n = 0;
	int i;
	double want = speed_by_hand(0.0, 1.0, 2.1);

	tk = record("speed-K", "speed", "km/h", 0.0, 3.6, 0, 21.6, "2026-12-10");
	t1 = record("speed-X", "speed", "m/s", 0.0, 1.0, 0, 6, "2026-12-10");
	kmh = calib_parse(tk, "K", &e);
	s1 = calib_parse(t1, "S1", &e);
	assert_non_null(kmh);
	assert_non_null(s1);
	test_board_channel(&ch, f->run, 3, "speed2", "speed", "V");
	ch.zero_volts = 0.05;
	assert_int_equal(db_channel_add(f->db, &ch, &e), 0);
	for (i = 0; i < NCOUNT; i++)
		counts[i] = count_at(i + 2000);
	assert_int_equal(db_block_append(f->db, f->run, 3, 0, counts, NCOUNT, &e), 0);

	/* a comparison made with the old records goes with the other results */
	assert_int_equal(sqlite3_exec(db_sqlite(f->db), "INSERT INTO comparisons(run_id, status, "
	    "method, compared_utc) VALUES (1, 'ok', 'm', 'x')", NULL, NULL, NULL), SQLITE_OK);
	if (db_calib_apply(f->db, f->run, "speed2", kmh, &chg, &n, &e) != 0)
		fail_msg("%s", e.msg);
	free(chg);
	assert_true(fabs(measured_speed(f->db, f->run) - want) < 1e-12);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM comparisons"), 0);
	/* the channel's unit is the record's now; the record is stored dated by its date */
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM channels WHERE idx = 3 AND "
	    "unit = 'km/h'"), 1);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calibrations WHERE id = 'speed-K' "
	    "AND created_utc = '2026-12-10T00:00:00.000Z'"), 1);

	/* a zero run (the at-rest record) gets no speed */
	assert_int_equal(sqlite3_exec(db_sqlite(f->db), "UPDATE runs SET kind = 'zero'", NULL, NULL,
	    NULL), SQLITE_OK);
	assert_int_equal(db_calib_apply(f->db, f->run, "speed2", s1, &chg, &n, &e), 0);
	free(chg);
	assert_true(isnan(measured_speed(f->db, f->run)));

	/*
	 * nor does a run of nominal speed 0, though a scan reads exactly 0
	 * m/s: input 3 on a 0..10 V range, one more scan of count 0, which is
	 * 0 V and 0 m/s (within 5 % of 0 only as 0 <= 0 <= 0)
	 */
	assert_int_equal(sqlite3_exec(db_sqlite(f->db), "UPDATE runs SET kind = 'run', "
	    "nominal_speed_mps = 0, measured_speed_mps = 1.5; UPDATE channels SET range_min = 0 "
	    "WHERE idx = 3", NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(db_block_append(f->db, f->run, 3, NCOUNT, &c0, 1, &e), 0);
	assert_int_equal(db_calib_apply(f->db, f->run, "speed2", kmh, &chg, &n, &e), 0);
	free(chg);
	assert_true(isnan(measured_speed(f->db, f->run)));

	calib_free(kmh);
	calib_free(s1);
	free(tk);
	free(t1);
}

/*
 * A channel on a record the file does not hold (a file damaged, or
 * written with foreign keys off) is named as that, not taken for another
 * instrument's channel.
 */
static void
test_record_missing(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct util_err e;
	size_t n = 0;

	assert_int_equal(sqlite3_exec(db_sqlite(f->db), "PRAGMA foreign_keys = OFF; "
	    "UPDATE channels SET calib_id = 'ghost' WHERE idx = 0; PRAGMA foreign_keys = ON",
	    NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, f->b, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "channel drag: its calibration ghost is not stored"));
	assert_null(chg);
}

/*
 * A COMMIT that fails (here a foreign key deferred to it, through a
 * trigger on calib_history: the disk full or the I/O error of a lab's
 * day would do the same) leaves the run as it was and says so: no
 * channel re-pointed, no history, no event.  A failed commit's return
 * dropped, the apply said done with its transaction left open.
 */
static void
test_commit_failure(void **state)
{
	struct fx *f = *state;
	struct db_calib_change *chg = NULL;
	struct db_channel *chs = NULL;
	struct util_err e;
	size_t n = 0;

	assert_int_equal(sqlite3_exec(db_sqlite(f->db), "CREATE TRIGGER dangling AFTER INSERT ON "
	    "calib_history BEGIN INSERT INTO events(run_id, t_utc, kind, detail) "
	    "VALUES (424242, 'x', 'x', 'x'); END; PRAGMA defer_foreign_keys = ON", NULL, NULL,
	    NULL), SQLITE_OK);
	assert_int_equal(db_calib_apply(f->db, f->run, NULL, f->b, &chg, &n, &e), -1);
	assert_non_null(strstr(e.msg, "FOREIGN KEY"));
	assert_null(chg);
	assert_int_equal(sqlite3_get_autocommit(db_sqlite(f->db)), 1);
	assert_int_equal(db_channel_list(f->db, f->run, &chs, &n, &e), 0);
	assert_string_equal(chs[0].calib_id, "lc50n-A");
	free(chs);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM calib_history"), 0);
	assert_int_equal(test_db_int(f->db, "SELECT count(*) FROM events"), 0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_reapply_changes_values_not_raw, setup, teardown),
		cmocka_unit_test_setup_teardown(test_refused_changes_nothing, setup, teardown),
		cmocka_unit_test_setup_teardown(test_reading_range, setup, teardown),
		cmocka_unit_test_setup_teardown(test_cli, setup, teardown),
		cmocka_unit_test_setup_teardown(test_other_instrument_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(test_uncalibrated_pair_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(test_measured_speed_follows, setup, teardown),
		cmocka_unit_test_setup_teardown(test_open_run_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(test_speed_rules, setup, teardown),
		cmocka_unit_test_setup_teardown(test_record_missing, setup, teardown),
		cmocka_unit_test_setup_teardown(test_commit_failure, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
