/*
 * fuzz_rows.c - libFuzzer harness for the readers of the stored rows of
 * sessions, runs and channels (db/db.c: db_session_get and _list,
 * db_run_list and _get, db_channel_list) and for the reduction that
 * stands on them (report/session.c: report_session_build, storing its
 * results through db/db_reduce.c).  A database file is user input (it is
 * mailed between labs, edited with the sqlite3 shell, damaged by a disk),
 * so every number in these rows is fuzzed as if anyone had written it.
 *
 * Once per process tests/data/session.db (zero 1, run 2, zero 3, run 4)
 * is read into memory, with its schema's NOT NULL constraints on these
 * three tables dropped (writable_schema), so that a NULL can reach a
 * column that requires a value, as in a file made by another program;
 * db_open compares only table and column names, so the file still opens.
 * Each input starts from those bytes afresh (nothing carries over from
 * one input to the next) and is a list of mutations, each
 *     table(1) row(1) column(1) type(1) value
 * table mod 3 (sessions, runs, channels), row and column mod the pristine
 * table's rows and columns; type mod 5: 0 an integer (8 bytes, LE), 1 a
 * real (8 bytes, the IEEE bits: NaN, infinities, subnormals, -0), 2 text
 * and 3 a blob (len(1) bytes, any bytes), 4 NULL.  Each is written with a
 * bound parameter, CHECKs and foreign keys off; one the schema still
 * refuses (a UNIQUE, a rowid that is not an integer) is left out.
 *
 * Properties: each reader succeeds or fails with a message naming the
 * database file; what it returns holds the ranges db.h and db.c state
 * (NaN only where the column may be NULL, ids and counts in range, kind
 * and status in their sets, a list's rows belonging to what was asked
 * for); report_session_build succeeds or fails naming the file, and each
 * run it calls usable has a finite speed, drag and R/W; no crash, no
 * leak (ASan).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sqlite3.h>

#include "common/util.h"
#include "db/db.h"
#include "tests/fuzz/fuzz_lib.h"
#include "tests/lib_dbfile.h"
#include "report/session.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define SEED_DB "tests/data/session.db"
#define VEHICLE "model/vehicles/aamv.ini"	/* the default vehicle: R/W needs a mass */
#define MAX_MUTATIONS 32

static const char *const tables[3] = { "sessions", "runs", "channels" };
static char cols[3][24][32];	/* column names, as the seed's schema has them */
static int ncols[3], nrows[3];
static unsigned char *pristine;
static size_t pristine_len;
static char path[64];

static void
cleanup(void)
{
	test_db_files_remove(path);
	free(pristine);
}

static int
file_read(const char *p, unsigned char **buf, size_t *len)
{
	FILE *f = fopen(p, "rb");
	long n;
	int rc = -1;

	*buf = NULL;
	if (f == NULL)
		return -1;
	if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) <= 0 || fseek(f, 0, SEEK_SET) != 0)
		goto out;
	if ((*buf = malloc((size_t)n)) == NULL || fread(*buf, 1, (size_t)n, f) != (size_t)n)
		goto out;
	*len = (size_t)n;
	rc = 0;
out:
	if (rc != 0) {
		free(*buf);
		*buf = NULL;
	}
	fclose(f);
	return rc;
}

static int
file_write(const char *p, const unsigned char *buf, size_t len)
{
	FILE *f = fopen(p, "wb");
	int rc;

	if (f == NULL)
		return -1;
	rc = fwrite(buf, 1, len, f) == len ? 0 : -1;
	if (fclose(f) != 0)
		rc = -1;
	return rc;
}

static int
setup(void)
{
	sqlite3 *raw = NULL;
	sqlite3_stmt *st = NULL;
	char sql[96];
	int fd, t, rc = -1;

	snprintf(path, sizeof path, "%s/fuzz_rows.XXXXXX",
	    access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
	if ((fd = mkstemp(path)) < 0)
		return -1;
	close(fd);
	atexit(cleanup);
	if (file_read(SEED_DB, &pristine, &pristine_len) != 0 ||
	    file_write(path, pristine, pristine_len) != 0)
		return -1;
	free(pristine);
	pristine = NULL;
	if (sqlite3_open_v2(path, &raw, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK)
		goto out;
	if (sqlite3_exec(raw, "PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = "
	    "replace(sql, 'NOT NULL', '') WHERE name IN ('sessions', 'runs', 'channels'); "
	    "PRAGMA writable_schema = OFF", NULL, NULL, NULL) != SQLITE_OK)
		goto out;
	for (t = 0; t < 3; t++) {
		snprintf(sql, sizeof sql, "SELECT name FROM pragma_table_info('%s')", tables[t]);
		if (sqlite3_prepare_v2(raw, sql, -1, &st, NULL) != SQLITE_OK)
			goto out;
		while (sqlite3_step(st) == SQLITE_ROW && ncols[t] < 24)
			snprintf(cols[t][ncols[t]++], sizeof cols[t][0], "%s", sqlite3_column_text(st, 0));
		sqlite3_finalize(st);
		snprintf(sql, sizeof sql, "SELECT count(*) FROM %s", tables[t]);
		if (sqlite3_prepare_v2(raw, sql, -1, &st, NULL) != SQLITE_OK)
			goto out;
		if (sqlite3_step(st) == SQLITE_ROW)
			nrows[t] = sqlite3_column_int(st, 0);
		sqlite3_finalize(st);
		st = NULL;
		if (ncols[t] == 0 || nrows[t] == 0)
			goto out;
	}
	/* the last close folds the WAL into the file: these bytes are the whole database */
	rc = sqlite3_close(raw) == SQLITE_OK ? 0 : -1;
	raw = NULL;
	if (rc == 0)
		rc = file_read(path, &pristine, &pristine_len);
out:
	sqlite3_finalize(st);
	if (raw)
		sqlite3_close(raw);
	return rc;
}

/* The input's mutations, written to the fresh copy at path. */
static void
mutate(const uint8_t *data, size_t size)
{
	sqlite3 *raw = NULL;
	sqlite3_stmt *st = NULL;
	char sql[160];
	size_t off = 0;
	int k;

	if (sqlite3_open_v2(path, &raw, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK)
		abort();
	if (sqlite3_exec(raw, "PRAGMA ignore_check_constraints = ON; PRAGMA foreign_keys = OFF; "
	    "PRAGMA synchronous = OFF; BEGIN", NULL, NULL, NULL) != SQLITE_OK)
		abort();
	for (k = 0; k < MAX_MUTATIONS && off + 4 <= size; k++) {
		int t = data[off] % 3, row = data[off + 1] % nrows[t];
		int c = data[off + 2] % ncols[t], type = data[off + 3] % 5;
		double d;
		uint64_t bits;
		size_t len;

		off += 4;
		snprintf(sql, sizeof sql, "UPDATE %s SET \"%s\" = ?1 WHERE rowid = (SELECT rowid FROM "
		    "%s ORDER BY rowid LIMIT 1 OFFSET ?2)", tables[t], cols[t][c], tables[t]);
		if (sqlite3_prepare_v2(raw, sql, -1, &st, NULL) != SQLITE_OK)
			abort();
		switch (type) {
		case 0:
		case 1:
			if (off + 8 > size)
				goto done;
			bits = fuzz_le(data + off, 8);
			off += 8;
			if (type == 0) {
				sqlite3_bind_int64(st, 1, (int64_t)bits);
			} else {
				memcpy(&d, &bits, sizeof d);
				sqlite3_bind_double(st, 1, d);
			}
			break;
		case 2:
		case 3:
			if (off + 1 > size)
				goto done;
			len = data[off++];
			if (len > size - off)
				len = size - off;
			if (type == 2)
				sqlite3_bind_text(st, 1, (const char *)data + off, (int)len, SQLITE_TRANSIENT);
			else
				sqlite3_bind_blob(st, 1, data + off, (int)len, SQLITE_TRANSIENT);
			off += len;
			break;
		default:
			sqlite3_bind_null(st, 1);
			break;
		}
		sqlite3_bind_int(st, 2, row);
		(void)sqlite3_step(st);	/* a UNIQUE or a rowid's type may refuse it: left out */
		sqlite3_finalize(st);
		st = NULL;
	}
done:
	sqlite3_finalize(st);
	if (sqlite3_exec(raw, "COMMIT", NULL, NULL, NULL) != SQLITE_OK || sqlite3_close(raw) != SQLITE_OK)
		abort();
}

/* A failure names the database and says something. */
static void
check_err(const struct util_err *e)
{
	if (strcmp(e->file, path) != 0 || e->msg[0] == '\0') {
		fprintf(stderr, "fuzz_rows: error not naming %s: %s: %s\n", path, e->file, e->msg);
		abort();
	}
}

/* NaN or finite: a real column that may be NULL; finite: one that may not. */
static int
real_ok(double v, int null_ok)
{
	return isfinite(v) || (null_ok && isnan(v));
}

static void
check_session(const struct db_session *s)
{
	if (s->id < 1 || !real_ok(s->water_temperature_c, 1) || !real_ok(s->scale, 1))
		abort();
}

static void
check_run(const struct db_run *r)
{
	if (r->id < 1 || r->session_id < 1 || r->seq < 1 || r->zero_run_id < 0)
		abort();
	if (strcmp(r->kind, "run") != 0 && strcmp(r->kind, "zero") != 0)
		abort();
	if (strcmp(r->status, DB_RUN_OPEN) != 0 && strcmp(r->status, DB_RUN_OK) != 0 &&
	    strcmp(r->status, DB_RUN_ABORTED) != 0 && strcmp(r->status, DB_RUN_INTERRUPTED) != 0 &&
	    strcmp(r->status, DB_RUN_OVERRUN) != 0 && strcmp(r->status, DB_RUN_DISK_FULL) != 0)
		abort();
	if (!real_ok(r->nominal_speed_mps, 1) || !real_ok(r->measured_speed_mps, 1) ||
	    !real_ok(r->wait_s, 1))
		abort();
	/* any positive period: a board rounds 1 s up (test_comedi slow_rate_period_read_back) */
	if (r->scan_period_ns < 1 || r->convert_period_ns < 0)
		abort();
	if (r->scan_count < 0 || r->scan_count > INT64_MAX / r->scan_period_ns)
		abort();
}

/* Field by field: a list's array is copied into, so its padding is not the row reader's. */
#define SAME(a, b, f) (memcmp(&(a)->f, &(b)->f, sizeof (a)->f) == 0)

static int
run_same(const struct db_run *a, const struct db_run *b)
{
	return SAME(a, b, id) && SAME(a, b, session_id) && SAME(a, b, seq) && SAME(a, b, kind) &&
	    SAME(a, b, zero_run_id) && SAME(a, b, nominal_speed_mps) &&
	    SAME(a, b, measured_speed_mps) && SAME(a, b, started_utc) && SAME(a, b, ended_utc) &&
	    SAME(a, b, status) && SAME(a, b, source) && SAME(a, b, scan_period_ns) &&
	    SAME(a, b, convert_period_ns) && SAME(a, b, timing) && SAME(a, b, scan_count) &&
	    SAME(a, b, wait_s) && SAME(a, b, note);
}

static int
session_same(const struct db_session *a, const struct db_session *b)
{
	return SAME(a, b, id) && SAME(a, b, created_utc) && SAME(a, b, tank) && SAME(a, b, model) &&
	    SAME(a, b, operator_name) && SAME(a, b, water_kind) &&
	    SAME(a, b, water_temperature_c) && SAME(a, b, scale) &&
	    SAME(a, b, software_version) && SAME(a, b, note);
}

static void
check_channels(struct db *db, int64_t run_id)
{
	struct db_channel *ch = NULL;
	struct util_err e;
	size_t n = 0, i;

	util_err_clear(&e);
	if (db_channel_list(db, run_id, &ch, &n, &e) != 0) {
		check_err(&e);
		return;
	}
	for (i = 0; i < n; i++) {
		const struct db_channel *c = &ch[i];

		if (c->run_id != run_id || c->idx < 0 || c->comedi_channel < 0 || c->comedi_range < 0)
			abort();
		if (!real_ok(c->range_min, 0) || !real_ok(c->range_max, 0) || !real_ok(c->zero_volts, 1))
			abort();
		if (c->maxdata < 1 || (c->sample_bytes != 2 && c->sample_bytes != 4) ||
		    (c->sample_bytes == 2 && c->maxdata > 0xffff) || !(c->range_max > c->range_min))
			abort();	/* what db_channel_add refuses */
	}
	free(ch);
}

static void
check_runs(struct db *db, int64_t session_id)
{
	struct db_run *runs = NULL, one;
	struct util_err e;
	size_t n = 0, i;

	util_err_clear(&e);
	if (db_run_list(db, session_id, &runs, &n, &e) != 0) {
		check_err(&e);
		return;
	}
	for (i = 0; i < n; i++) {
		check_run(&runs[i]);
		if (session_id != 0 && runs[i].session_id != session_id)
			abort();
		util_err_clear(&e);
		if (db_run_get(db, runs[i].id, &one, &e) != 0)
			check_err(&e);
		else if (!run_same(&one, &runs[i]))
			abort();	/* one row, read twice */
		if (session_id == 0)
			check_channels(db, runs[i].id);
	}
	free(runs);
}

static void
check_report(struct db *db, int64_t session_id)
{
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	size_t i;

	report_opts_default(&o);
	o.vehicle_path = VEHICLE;
	o.want_prediction = 0;	/* the model is fuzzed elsewhere; its curves cost most of a build */
	o.store = 1;		/* the results' writers (db_reduce.c) on the same rows */
	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	if (report_session_build(db, session_id, &o, &d, &e) != 0) {
		check_err(&e);
	} else {
		for (i = 0; i < d.n_runs; i++) {
			const struct report_run *r = &d.runs[i];

			if (r->usable && (!isfinite(r->speed_mps) || !isfinite(r->drag_n) ||
			    !isfinite(r->nd.r_over_w))) {
				fprintf(stderr, "fuzz_rows: run %ld usable with speed %g drag %g R/W %g\n",
				    r->run_id, r->speed_mps, r->drag_n, r->nd.r_over_w);
				abort();
			}
		}
	}
	report_data_free(&d);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready = -1;
	struct db_session *ss = NULL, s;
	struct db *db = NULL;
	struct util_err e;
	size_t n = 0, i;
	int64_t id;

	if (ready < 0 && (ready = setup() == 0) == 0)
		fprintf(stderr, "fuzz_rows: cannot set up from %s (run from the top of the tree)\n",
		    SEED_DB);
	if (!ready)
		abort();	/* a harness that reads nothing would pass every input */
	test_db_files_remove(path);
	if (file_write(path, pristine, pristine_len) != 0)
		abort();
	mutate(data, size);
	util_err_clear(&e);
	if (db_open(path, 0, 0, &db, &e) != 0) {
		check_err(&e);
		return 0;
	}
	util_err_clear(&e);
	if (db_session_list(db, &ss, &n, &e) != 0)
		check_err(&e);
	for (i = 0; i < n; i++) {
		check_session(&ss[i]);
		util_err_clear(&e);
		if (db_session_get(db, ss[i].id, &s, &e) != 0)
			check_err(&e);
		else if (!session_same(&s, &ss[i]))
			abort();
	}
	/* the seed's session 1 and its runs 1..4 too, whatever the lists found */
	util_err_clear(&e);
	if (db_session_get(db, 1, &s, &e) == 0)
		check_session(&s);
	else
		check_err(&e);
	for (id = 1; id <= 4; id++) {
		struct db_run r;

		util_err_clear(&e);
		if (db_run_get(db, id, &r, &e) == 0)
			check_run(&r);
		else
			check_err(&e);
	}
	check_runs(db, 0);
	for (i = 0; i < n; i++)
		check_runs(db, ss[i].id);
	for (i = 0; i < n; i++)
		check_report(db, ss[i].id);
	free(ss);
	db_close(db);
	return 0;
}
