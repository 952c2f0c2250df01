/*
 * tests/lib_db.h - what the cmocka tests of the database read and remove
 * the same way: one integer a statement gives (a PRAGMA, a count), and a
 * fixture's scratch directory with its t.db and the -wal and -shm SQLite
 * keeps beside it.  Include after cmocka.h.
 */
#ifndef TOWTANK_TESTS_LIB_DB_H
#define TOWTANK_TESTS_LIB_DB_H

#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>

#include "db/db.h"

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
