/*
 * tests/lib_db.h - what the cmocka tests of the database make, read and
 * remove the same way: a database with one session and one run in it, one
 * integer a statement gives (a PRAGMA, a count), and a fixture's scratch
 * directory with its t.db and the -wal and -shm SQLite keeps beside it.
 * Include after cmocka.h.
 */
#ifndef TOWTANK_TESTS_LIB_DB_H
#define TOWTANK_TESTS_LIB_DB_H

#include <math.h>
#include <sqlite3.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "db/db.h"
#include "tests/lib_dbfile.h"

/* The first column of sql's first row as an integer; -1 when it gives no row. */
static inline long long
test_db_int(struct db *db, const char *sql)
{
	sqlite3_stmt *st;
	long long v = -1;

	assert_int_equal(sqlite3_prepare_v2(db_sqlite(db), sql, -1, &st, NULL), SQLITE_OK);
	if (sqlite3_step(st) == SQLITE_ROW)
		v = sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	return v;
}

/*
 * Open (creating) the database at path with one session (no water
 * temperature, no scale) and one run in it of 2.1 m/s nominal, no
 * measured speed or wait, 1 ms a scan, source "test", started at
 * started_utc (NULL: as db_run_open stamps it): *db and *run_id; 0, or -1
 * with nothing returned to close.  The fixtures of the tests that store
 * what a run's data give (test_db_reduce, test_calib_apply).
 */
static inline int
test_db_run_new(const char *path, const char *started_utc, struct db **db, int64_t *run_id)
{
	struct db_session s;
	struct db_run r;
	struct util_err e;
	int64_t sid;

	if (db_open(path, DB_OPEN_CREATE, 0, db, &e) != 0)
		return -1;
	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	s.scale = NAN;
	memset(&r, 0, sizeof r);
	r.nominal_speed_mps = 2.1;
	r.measured_speed_mps = r.wait_s = NAN;
	r.scan_period_ns = 1000000;
	snprintf(r.source, sizeof r.source, "test");
	if (started_utc)
		snprintf(r.started_utc, sizeof r.started_utc, "%s", started_utc);
	if (db_session_create(*db, &s, &sid, &e) != 0)
		goto fail;
	r.session_id = sid;
	if (db_run_open(*db, &r, run_id, NULL, &e) != 0)
		goto fail;
	return 0;
fail:
	db_close(*db);
	*db = NULL;
	return -1;
}

/* dir/t.db, its -wal and -shm removed, then dir (which must then be empty). */
static inline void
test_db_dir_remove(const char *dir)
{
	static const char *const name[] = { "t.db", "t.db-wal", "t.db-shm" };
	char p[400];
	size_t i;

	for (i = 0; i < sizeof name / sizeof name[0]; i++) {
		snprintf(p, sizeof p, "%s/%s", dir, name[i]);
		unlink(p);
	}
	rmdir(dir);
}

#endif
