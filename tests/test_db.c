/*
 * test_db.c - the database core: opening and migrating, connection
 * settings, sessions, calibrations, runs, channels, blocks with their CRC,
 * crash recovery of open runs, events.
 *
 * Each case works on a fresh file in a temporary directory.  Where a case
 * needs to damage or age a file it goes behind the module's back with
 * sqlite3 directly, the way a disk error or a later towtank would.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/util.h"
#include "db/db.h"
#include "db/db_internal.h"
#include "db/schema.h"
#include "tests/lib_db.h"

struct fx {
	char dir[256];
	char path[300];
	struct db *db;
};

static int
setup(void **state)
{
	struct fx *f = calloc(1, sizeof *f);
	struct util_err e;

	/* cmocka runs no teardown after a failed setup: what it made goes here */
	if (f == NULL)
		return -1;
	snprintf(f->dir, sizeof f->dir, "/tmp/test_db.XXXXXX");
	if (mkdtemp(f->dir) == NULL)
		goto out;
	snprintf(f->path, sizeof f->path, "%s/t.db", f->dir);
	if (db_open(f->path, DB_OPEN_CREATE, 0, &f->db, &e) == 0) {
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
	char p[400];

	db_close(f->db);
	snprintf(p, sizeof p, "%s/other", f->dir);
	unlink(p);
	test_db_dir_remove(f->dir);
	free(f);
	return 0;
}

static void
exec_raw(struct db *db, const char *sql)
{
	assert_int_equal(sqlite3_exec(db_sqlite(db), sql, NULL, NULL, NULL), SQLITE_OK);
}

/* CRC-32 check value of "123456789" is 0xCBF43926 (the CRC catalogue's CRC-32/ISO-HDLC, as zlib). */
static void
crc_check_value(void **state)
{
	assert_int_equal(db_crc32(0, "123456789", 9), 0xcbf43926u);
	/* continuing gives the same as one pass */
	assert_int_equal(db_crc32(db_crc32(0, "1234", 4), "56789", 5), 0xcbf43926u);
	assert_int_equal(db_crc32(0, "", 0), 0);
}

static void
open_settings(void **state)
{
	struct fx *f = *state;
	sqlite3_stmt *st;
	char mode[16] = "";

	assert_int_equal(db_file_version(f->db), db_schema_version());
	assert_true(db_schema_version() >= 1);
	assert_int_equal(test_db_int(f->db, "PRAGMA synchronous"), 2);	/* FULL */
	assert_int_equal(test_db_int(f->db, "PRAGMA foreign_keys"), 1);
	assert_true(test_db_int(f->db, "PRAGMA busy_timeout") > 0);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "PRAGMA journal_mode", -1, &st,
	    NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	snprintf(mode, sizeof mode, "%s", (const char *)sqlite3_column_text(st, 0));
	sqlite3_finalize(st);
	assert_string_equal(mode, "wal");
	assert_int_equal(db_integrity_check(f->db, NULL), 0);
}

static void
open_refusals(void **state)
{
	struct fx *f = *state;
	struct db *db2 = NULL;
	struct util_err e;
	char p[400], buf[600];
	FILE *fp;

	/* missing file without CREATE */
	snprintf(p, sizeof p, "%s/missing.db", f->dir);
	assert_int_equal(db_open(p, 0, 0, &db2, &e), -1);
	assert_null(db2);
	assert_non_null(strstr(e.file, "missing.db"));

	/* a text file is not a database, and is left as it was */
	snprintf(p, sizeof p, "%s/other", f->dir);
	fp = fopen(p, "w");
	assert_non_null(fp);
	fputs("this is not a database, it is a long enough line of text to be read\n", fp);
	fclose(fp);
	assert_int_equal(db_open(p, DB_OPEN_CREATE, 0, &db2, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "not a database"));

	/* a newer schema is refused with a message saying so */
	exec_raw(f->db, "PRAGMA user_version = 99");
	assert_int_equal(db_open(f->path, 0, 0, &db2, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "newer"));
	assert_non_null(strstr(buf, "99"));
	exec_raw(f->db, "PRAGMA user_version = 1");
	assert_int_equal(db_open(f->path, 0, 0, &db2, &e), 0);
	db_close(db2);
}

/* The whole of file path into buf (at most cap bytes); its length. */
static size_t
file_bytes(const char *path, unsigned char *buf, size_t cap)
{
	FILE *fp = fopen(path, "rb");
	size_t n;

	assert_non_null(fp);
	n = fread(buf, 1, cap, fp);
	fclose(fp);
	return n;
}

/* The lab's copy of a database file alone (no -wal, no -shm) at copy. */
static void
copy_file_alone(const char *path, const char *copy)
{
	static unsigned char buf[262144];
	size_t len = file_bytes(path, buf, sizeof buf);
	FILE *fp;

	assert_true(len > 0 && len < sizeof buf);
	assert_non_null(fp = fopen(copy, "wb"));
	assert_int_equal(fwrite(buf, 1, len, fp), len);
	assert_int_equal(fclose(fp), 0);
}

/*
 * A newer towtank's file, opened read-write, is refused before anything
 * is written to it: before, the WAL switch came first, so the refused
 * file was left in WAL mode with other bytes (and a -wal file beside it).
 */
static void
open_newer_untouched(void **state)
{
	struct fx *f = *state;
	static unsigned char b0[65536], b1[65536];
	struct db *db2 = NULL;
	struct util_err e;
	sqlite3 *h;
	sqlite3_stmt *st;
	char p[400], wal[420], buf[600], mode[16] = "";
	size_t n0, n1;

	snprintf(p, sizeof p, "%s/newer.db", f->dir);
	snprintf(wal, sizeof wal, "%s-wal", p);
	assert_int_equal(sqlite3_open(p, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, "PRAGMA journal_mode = DELETE; CREATE TABLE x (a); "
	    "INSERT INTO x VALUES (1); PRAGMA user_version = 99", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	n0 = file_bytes(p, b0, sizeof b0);
	assert_true(n0 > 0 && n0 < sizeof b0);

	assert_int_equal(db_open(p, DB_OPEN_CREATE | DB_OPEN_APPENDER, 0, &db2, &e), -1);
	assert_null(db2);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "schema version 99 is newer"));
	n1 = file_bytes(p, b1, sizeof b1);
	assert_int_equal(n1, n0);
	assert_memory_equal(b0, b1, n0);
	assert_int_not_equal(access(wal, F_OK), 0);
	assert_int_equal(sqlite3_open_v2(p, &h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h, "PRAGMA journal_mode", -1, &st, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	snprintf(mode, sizeof mode, "%s", (const char *)sqlite3_column_text(st, 0));
	sqlite3_finalize(st);
	sqlite3_close(h);
	assert_string_equal(mode, "delete");
	unlink(wal);
	snprintf(wal, sizeof wal, "%s-shm", p);
	unlink(wal);
	unlink(p);
}

static int64_t new_session(struct db *db);

/* A file of SQL made by sqlite3 directly (another program's database), at dir/name. */
static void
foreign_make(const char *dir, const char *name, const char *sql, char *p, size_t cap)
{
	sqlite3 *h;

	snprintf(p, cap, "%s/%s", dir, name);
	assert_int_equal(sqlite3_open(p, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, sql, NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
}

/* db_open of p with flags fails naming p, says why, and leaves the file's bytes and no -wal. */
static void
foreign_refused(const char *p, int flags, const char *why)
{
	static unsigned char b0[65536], b1[65536];
	struct db *db2 = NULL;
	struct util_err e;
	char wal[420], buf[600];
	size_t n0;

	snprintf(wal, sizeof wal, "%s-wal", p);
	n0 = file_bytes(p, b0, sizeof b0);
	assert_true(n0 < sizeof b0);
	assert_int_equal(db_open(p, flags, 0, &db2, &e), -1);
	assert_null(db2);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(e.file, p);
	assert_non_null(strstr(buf, why));
	assert_null(strstr(buf, "migrate"));
	assert_int_equal(file_bytes(p, b1, sizeof b1), n0);
	assert_memory_equal(b0, b1, n0);
	assert_int_not_equal(access(wal, F_OK), 0);
}

/*
 * Another program's SQLite file is refused, read-write and read-only,
 * before anything is written to it.  Before: one with a table "meta"
 * failed with "applying a schema migration: table meta already exists",
 * one without had towtank's tables added to it, and read-only both got
 * the advice "open it once read-write to migrate it".
 */
static void
open_foreign(void **state)
{
	struct fx *f = *state;
	const char *not = "not a towtank database";
	char p[400];

	foreign_make(f->dir, "clash.db", "PRAGMA journal_mode = DELETE; "
	    "CREATE TABLE meta (k, v); INSERT INTO meta VALUES (1, 2)", p, sizeof p);
	foreign_refused(p, DB_OPEN_CREATE | DB_OPEN_APPENDER, not);
	foreign_refused(p, DB_OPEN_READONLY, not);
	test_db_files_remove(p);

	foreign_make(f->dir, "other.db", "PRAGMA journal_mode = DELETE; "
	    "CREATE TABLE samples (t REAL, x REAL); INSERT INTO samples VALUES (0, 1)", p, sizeof p);
	foreign_refused(p, DB_OPEN_CREATE, not);
	foreign_refused(p, 0, not);
	foreign_refused(p, DB_OPEN_READONLY, not);
	test_db_files_remove(p);

	/* towtank's table names and version, another program's id */
	foreign_make(f->dir, "id.db", "PRAGMA journal_mode = DELETE; PRAGMA application_id = 7; "
	    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL); "
	    "INSERT INTO meta VALUES ('created_by', 'towtank 0.1.0'); PRAGMA user_version = 1",
	    p, sizeof p);
	foreign_refused(p, 0, not);
	test_db_files_remove(p);

	/* no id, towtank's version and a meta table, but not made by towtank */
	foreign_make(f->dir, "meta.db", "PRAGMA journal_mode = DELETE; "
	    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL); "
	    "INSERT INTO meta VALUES ('created_by', 'labview'); PRAGMA user_version = 1",
	    p, sizeof p);
	foreign_refused(p, 0, not);
	test_db_files_remove(p);

	/*
	 * towtank's meta but user_version 0: towtank sets the version in the
	 * transaction that makes its tables, so this is not a file it made
	 * (read-write it would have been switched to WAL, then failed on
	 * 'table meta already exists')
	 */
	foreign_make(f->dir, "meta0.db", "PRAGMA journal_mode = DELETE; "
	    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL); "
	    "INSERT INTO meta VALUES ('created_by', 'towtank 0.1.0')", p, sizeof p);
	foreign_refused(p, 0, not);
	test_db_files_remove(p);

	/* no table, but a user_version: another program's, not an empty file */
	foreign_make(f->dir, "version.db", "PRAGMA journal_mode = DELETE; PRAGMA user_version = 1",
	    p, sizeof p);
	foreign_refused(p, 0, not);
	foreign_refused(p, DB_OPEN_READONLY, not);
	test_db_files_remove(p);

	/* an empty file read-only holds nothing: not "migrate it" */
	foreign_make(f->dir, "empty.db", "", p, sizeof p);
	foreign_refused(p, DB_OPEN_READONLY, "the database is empty");
	test_db_files_remove(p);
}

/*
 * A towtank database is known by its application_id from its creation,
 * and one made before the id (0) by its meta table's created_by, both
 * ways of opening; such a file is not given the id by an open that does
 * not migrate it.
 */
static void
open_towtank_ids(void **state)
{
	struct fx *f = *state;
	struct db *db2;
	struct util_err e;
	char p[400];

	assert_int_equal(test_db_int(f->db, "PRAGMA application_id"), DB_APPLICATION_ID);
	exec_raw(f->db, "PRAGMA application_id = 0");	/* as tests/data/session.db */
	new_session(f->db);
	assert_int_equal(db_open(f->path, 0, 0, &db2, &e), 0);
	assert_int_equal(test_db_int(db2, "PRAGMA application_id"), 0);
	db_close(db2);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 0, &db2, &e), 0);
	db_close(db2);

	/* an SQLite file with nothing in it becomes a towtank database */
	foreign_make(f->dir, "blank.db", "PRAGMA journal_mode = DELETE; PRAGMA page_size = 4096; "
	    "VACUUM", p, sizeof p);
	assert_int_equal(db_open(p, 0, 0, &db2, &e), 0);
	assert_int_equal(test_db_int(db2, "PRAGMA application_id"), DB_APPLICATION_ID);
	assert_int_equal(db_file_version(db2), db_schema_version());
	db_close(db2);
	test_db_files_remove(p);
}

/* Size of path in bytes (-1 when missing). */
static long long
file_size(const char *path)
{
	struct stat sb;

	return stat(path, &sb) == 0 ? (long long)sb.st_size : -1;
}

/*
 * The WAL is cut back to DB_WAL_LIMIT_BYTES once a reader that held it
 * lets go: behind a reader's snapshot no checkpoint can start the log
 * over, so it grows (here past 5 MiB), and before journal_size_limit it
 * kept that size until the writer closed.  Here the reader's read
 * transaction ends, a checkpoint copies every frame back (as SQLite's
 * automatic one does at a commit past 1000 frames) and the writer's next
 * commit starts the log over and truncates it.
 */
static void
wal_shrinks(void **state)
{
	struct fx *f = *state;
	struct db *rd;
	struct db_session *list;
	size_t n;
	struct util_err e;
	char wal[420];
	int i;

	snprintf(wal, sizeof wal, "%s-wal", f->path);
	new_session(f->db);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 200, &rd, &e), 0);
	assert_int_equal(db_begin_read(rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);	/* takes the snapshot */
	free(list);
	exec_raw(f->db, "CREATE TABLE filler (b BLOB)");
	for (i = 0; i < 40; i++)	/* 40 commits of 40 x 3500 bytes: 5.6 MB */
		exec_raw(f->db, "INSERT INTO filler SELECT randomblob(3500) FROM "
		    "(WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c "
		    "WHERE x < 40) SELECT x FROM c)");
	assert_true(file_size(wal) > 5 * 1024 * 1024);
	db_rollback(rd);	/* the reader lets go; its connection stays open */
	exec_raw(f->db, "PRAGMA wal_checkpoint(PASSIVE)");
	new_session(f->db);
	assert_true(file_size(wal) > 0);
	/* README, Storage: "cut back to 4 MiB" (the number itself, not db.h's name for it) */
	assert_true(file_size(wal) <= 4194304);
	db_close(rd);
}

static void
reopen_keeps_data(void **state)
{
	struct fx *f = *state;
	struct db_session s;
	int64_t id;
	struct util_err e;

	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	s.scale = 15.28;
	snprintf(s.tank, sizeof s.tank, "25 m tank");
	assert_int_equal(db_session_create(f->db, &s, &id, &e), 0);
	db_close(f->db);
	assert_int_equal(db_open(f->path, 0, 0, &f->db, &e), 0);	/* no re-migration */
	assert_int_equal(db_session_get(f->db, id, &s, &e), 0);
	assert_string_equal(s.tank, "25 m tank");
	db_close(f->db);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 0, &f->db, &e), 0);
	assert_int_equal(db_session_create(f->db, &s, &id, &e), -1);	/* read-only */
}

/*
 * A read-only open of a WAL file leaves nothing beside it, the file's
 * bytes as they were: SQLite's read-only connection made the -wal and
 * -shm and could not remove them (tank runs --db tests/data/session.db
 * left both in the source tree).  Beside a writer it reads the writer's
 * commits and leaves the writer's -wal to it.
 */
static void
readonly_leaves_no_wal(void **state)
{
	struct fx *f = *state;
	struct db *rd;
	struct db_session *list;
	struct db_session s;
	static unsigned char before[262144], after[262144];
	size_t n, len0;
	struct util_err e;
	char wal[420], shm[420];
	int64_t id;

	snprintf(wal, sizeof wal, "%s-wal", f->path);
	snprintf(shm, sizeof shm, "%s-shm", f->path);
	new_session(f->db);
	db_close(f->db);	/* the last connection: the two go */
	f->db = NULL;
	assert_int_equal(file_size(wal), -1);
	assert_int_equal(file_size(shm), -1);
	len0 = file_bytes(f->path, before, sizeof before);
	assert_true(len0 > 0 && len0 < sizeof before);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 0, &rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	free(list);
	assert_int_equal(n, 1);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	assert_int_equal(db_session_create(rd, &s, &id, &e), -1);	/* still read-only */
	db_close(rd);
	assert_int_equal(file_size(wal), -1);
	assert_int_equal(file_size(shm), -1);
	assert_int_equal(file_bytes(f->path, after, sizeof after), len0);
	assert_memory_equal(after, before, len0);

	assert_int_equal(db_open(f->path, 0, 0, &f->db, &e), 0);
	new_session(f->db);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 0, &rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	free(list);
	assert_int_equal(n, 2);
	db_close(rd);
	assert_true(file_size(wal) >= 0);	/* the writer's, still open */
	new_session(f->db);
	db_close(f->db);
	f->db = NULL;
	assert_int_equal(file_size(wal), -1);
	assert_int_equal(file_size(shm), -1);
}

/*
 * A -wal that holds commits when a read-only open comes (a tankd killed,
 * a recording copied with its -wal) is left as it was, and so is the
 * file: opened read-write and query_only, the reader, last to close,
 * checkpointed the -wal into the file, rewriting the recording's bytes,
 * and removed it.  The copy reads with the -wal's commit in it.
 */
static void
readonly_leaves_found_wal(void **state)
{
	struct fx *f = *state;
	struct db *rd;
	struct db_session *list;
	static unsigned char db0[262144], wal0[262144], buf[262144];
	char copy[300], copy_wal[320], copy_shm[320], wal[320];
	size_t n, len_db, len_wal;
	struct util_err e;
	FILE *fp;

	snprintf(wal, sizeof wal, "%s-wal", f->path);
	snprintf(copy, sizeof copy, "%s/copy.db", f->dir);
	snprintf(copy_wal, sizeof copy_wal, "%s-wal", copy);
	snprintf(copy_shm, sizeof copy_shm, "%s-shm", copy);
	new_session(f->db);	/* in the writer's -wal, not yet in the file */
	len_db = file_bytes(f->path, db0, sizeof db0);
	len_wal = file_bytes(wal, wal0, sizeof wal0);
	assert_true(len_db > 0 && len_db < sizeof db0);
	assert_true(len_wal > 0 && len_wal < sizeof wal0);
	assert_non_null(fp = fopen(copy, "wb"));
	assert_int_equal(fwrite(db0, 1, len_db, fp), len_db);
	assert_int_equal(fclose(fp), 0);
	assert_non_null(fp = fopen(copy_wal, "wb"));
	assert_int_equal(fwrite(wal0, 1, len_wal, fp), len_wal);
	assert_int_equal(fclose(fp), 0);

	assert_int_equal(db_open(copy, DB_OPEN_READONLY, 0, &rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	free(list);
	assert_int_equal(n, 1);	/* the session is in the -wal only */
	db_close(rd);
	assert_int_equal(file_bytes(copy, buf, sizeof buf), len_db);
	assert_memory_equal(buf, db0, len_db);
	assert_int_equal(file_size(copy_wal), (long long)len_wal);
	assert_int_equal(file_bytes(copy_wal, buf, sizeof buf), len_wal);
	assert_memory_equal(buf, wal0, len_wal);
	unlink(copy);
	unlink(copy_wal);
	unlink(copy_shm);
}

/*
 * A writer that closes while a reader has the file open (a tank window or
 * report while a tank runs or sqlite3 session reads, no tankd) is not the
 * last to close, so SQLite's checkpoint at the close does not run: the
 * file copied alone, without its -wal, lacked the writer's commits (the
 * session; the tables are in the file first).  db_close now copies them
 * in (PASSIVE: the reader holds no read transaction).
 */
static void
writer_close_behind_reader(void **state)
{
	struct fx *f = *state;
	struct db *rd, *cp;
	struct db_session *list;
	char copy[300];
	size_t n;
	struct util_err e;

	snprintf(copy, sizeof copy, "%s/copy.db", f->dir);
	exec_raw(f->db, "PRAGMA wal_checkpoint(TRUNCATE)");
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 0, &rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	free(list);
	assert_int_equal(n, 0);
	new_session(f->db);
	db_close(f->db);
	f->db = NULL;
	/* the lab's copy of the file alone, the reader still open */
	copy_file_alone(f->path, copy);
	db_close(rd);
	if (db_open(copy, DB_OPEN_READONLY, 0, &cp, &e) != 0)
		fail_msg("the copy: %s", e.msg);
	assert_int_equal(db_session_list(cp, &list, &n, &e), 0);
	free(list);
	assert_int_equal(n, 1);
	db_close(cp);
	unlink(copy);
}

/*
 * A file made (its schema created) and closed while a reader has it open:
 * the close is not the last, so SQLite's own checkpoint does not run, and
 * the schema stayed in the -wal.  db_close's rule must count making or
 * migrating the schema as writing, not only sqlite3_total_changes, which
 * counts rows and leaves schema statements out.  The first migration's
 * created_by row is counted, so the rule before db->schema_written passed
 * this; with a migration of schema statements alone (checked by leaving
 * that row out) it left the copy empty.
 */
static void
writer_created_behind_reader(void **state)
{
	struct fx *f = *state;
	struct db *wr, *rd, *cp;
	struct db_session *list;
	char path[300], copy[300];
	size_t n;
	struct util_err e;

	snprintf(path, sizeof path, "%s/new.db", f->dir);
	snprintf(copy, sizeof copy, "%s/copy.db", f->dir);
	assert_int_equal(db_open(path, DB_OPEN_CREATE, 0, &wr, &e), 0);
	if (db_open(path, DB_OPEN_READONLY, 0, &rd, &e) != 0)
		fail_msg("the reader: %s", e.msg);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	free(list);
	db_close(wr);
	/* the lab's copy of the file alone, the reader still open */
	copy_file_alone(path, copy);
	db_close(rd);
	if (db_open(copy, DB_OPEN_READONLY, 0, &cp, &e) != 0)
		fail_msg("the copy: %s", e.msg);
	assert_int_equal(db_file_version(cp), db_migration_count);
	db_close(cp);
	unlink(copy);
	test_db_files_remove(path);
}

static void
sessions(void **state)
{
	struct fx *f = *state;
	struct db_session s, g, *list;
	size_t n;
	int64_t id1, id2, last;
	struct util_err e;

	memset(&s, 0, sizeof s);
	snprintf(s.tank, sizeof s.tank, "T1");
	snprintf(s.model, sizeof s.model, "AAMV 1:15.28");
	snprintf(s.operator_name, sizeof s.operator_name, "ops");
	s.water_temperature_c = 18.5;
	s.scale = NAN;
	assert_int_equal(db_session_last(f->db, &last, &e), 0);
	assert_int_equal(last, 0);
	assert_int_equal(db_session_create(f->db, &s, &id1, &e), 0);
	snprintf(s.water_kind, sizeof s.water_kind, "sea");
	assert_int_equal(db_session_create(f->db, &s, &id2, &e), 0);
	assert_true(id2 > id1);
	assert_int_equal(db_session_get(f->db, id1, &g, &e), 0);
	assert_string_equal(g.model, "AAMV 1:15.28");
	assert_string_equal(g.water_kind, "fresh");
	assert_true(fabs(g.water_temperature_c - 18.5) < 1e-12);
	assert_true(isnan(g.scale));
	assert_true(strlen(g.created_utc) > 10);
	assert_true(strlen(g.software_version) > 0);
	assert_int_equal(db_session_list(f->db, &list, &n, &e), 0);
	assert_int_equal(n, 2);
	assert_string_equal(list[1].water_kind, "sea");
	free(list);
	assert_int_equal(db_session_last(f->db, &last, &e), 0);
	assert_int_equal(last, id2);
	assert_int_equal(db_session_get(f->db, 999, &g, &e), -1);

	snprintf(s.water_kind, sizeof s.water_kind, "mud");
	assert_int_equal(db_session_create(f->db, &s, &id1, &e), -1);
	assert_string_equal(e.field, "water_kind");
	snprintf(s.water_kind, sizeof s.water_kind, "fresh");
	s.water_temperature_c = 95;
	assert_int_equal(db_session_create(f->db, &s, &id1, &e), -1);

	{
		char *txt;
		assert_int_equal(db_session_vehicle(f->db, id2, &txt, &e), 0);
		assert_null(txt);
		assert_int_equal(db_session_set_vehicle(f->db, id2, "[hull]\nmass_kg = 3\n", &e), 0);
		assert_int_equal(db_session_vehicle(f->db, id2, &txt, &e), 0);
		assert_string_equal(txt, "[hull]\nmass_kg = 3\n");
		free(txt);
		assert_int_equal(db_session_set_vehicle(f->db, 999, "x", &e), -1);
	}
}

static void
calibrations(void **state)
{
	struct fx *f = *state;
	struct db_calibration c, g, *list;
	char *rec;
	size_t n;
	struct util_err e;

	memset(&c, 0, sizeof c);
	snprintf(c.id, sizeof c.id, "lc50n-2026-12-01a");
	snprintf(c.instrument, sizeof c.instrument, "load cell 50 N");
	snprintf(c.quantity, sizeof c.quantity, "drag");
	snprintf(c.unit, sizeof c.unit, "N");
	assert_int_equal(db_calibration_get(f->db, c.id, &g, &e), 1);
	assert_int_equal(db_calibration_put(f->db, &c, "text A\n", &e), 0);
	assert_int_equal(db_calibration_put(f->db, &c, "text A\n", &e), 0);	/* same: no-op */
	assert_int_equal(db_calibration_put(f->db, &c, "text B\n", &e), -1);
	assert_non_null(strstr(e.msg, "new id"));
	assert_int_equal(db_calibration_get(f->db, c.id, &g, &e), 0);
	assert_string_equal(g.unit, "N");
	assert_int_equal(db_calibration_record(f->db, c.id, &rec, &e), 0);
	assert_string_equal(rec, "text A\n");
	free(rec);
	assert_int_equal(db_calibration_record(f->db, "nope", &rec, &e), -1);
	assert_int_equal(db_calibration_list(f->db, &list, &n, &e), 0);
	assert_int_equal(n, 1);
	free(list);
}

static int64_t
new_session(struct db *db)
{
	struct db_session s;
	int64_t id;

	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	s.scale = NAN;
	assert_int_equal(db_session_create(db, &s, &id, NULL), 0);
	return id;
}

static int64_t
new_run(struct db *db, int64_t sid, const char *kind, int *seq)
{
	struct db_run r;
	int64_t id;

	memset(&r, 0, sizeof r);
	r.session_id = sid;
	snprintf(r.kind, sizeof r.kind, "%s", kind);
	r.nominal_speed_mps = strcmp(kind, "zero") ? 2.1 : NAN;
	r.measured_speed_mps = NAN;
	r.wait_s = NAN;
	r.scan_period_ns = 1000000;
	snprintf(r.source, sizeof r.source, "sim");
	assert_int_equal(db_run_open(db, &r, &id, seq, NULL), 0);
	return id;
}

static void
add_channel(struct db *db, int64_t rid, int idx, int bytes, uint32_t maxdata)
{
	struct db_channel c;

	memset(&c, 0, sizeof c);
	c.run_id = rid;
	c.idx = idx;
	snprintf(c.name, sizeof c.name, "ch%d", idx);
	snprintf(c.quantity, sizeof c.quantity, "drag");
	snprintf(c.unit, sizeof c.unit, "N");
	c.range_min = -10;
	c.range_max = 10;
	c.maxdata = maxdata;
	c.sample_bytes = bytes;
	c.zero_volts = NAN;
	assert_int_equal(db_channel_add(db, &c, NULL), 0);
}

static void
runs(void **state)
{
	struct fx *f = *state;
	struct db_run r, *list;
	struct util_err e;
	size_t n;
	int seq;
	int64_t sid = new_session(f->db), z, a;

	z = new_run(f->db, sid, "zero", &seq);
	assert_int_equal(seq, 1);
	a = new_run(f->db, sid, "run", &seq);
	assert_int_equal(seq, 2);
	assert_int_equal(db_run_get(f->db, a, &r, &e), 0);
	assert_string_equal(r.status, "open");
	assert_string_equal(r.ended_utc, "");
	assert_true(isnan(r.measured_speed_mps));
	assert_true(fabs(r.nominal_speed_mps - 2.1) < 1e-12);
	assert_int_equal(r.scan_period_ns, 1000000);

	assert_int_equal(db_run_close(f->db, z, "bogus", 0, NAN, &e), -1);
	assert_int_equal(db_run_close(f->db, z, DB_RUN_OPEN, 0, NAN, &e), -1);
	assert_int_equal(db_run_close(f->db, z, DB_RUN_OK, 500, NAN, &e), 0);
	assert_int_equal(db_run_close(f->db, z, DB_RUN_OK, 500, NAN, &e), -1);	/* not open */
	assert_non_null(strstr(e.msg, "not open"));
	assert_int_equal(db_run_set_scan_count(f->db, a, 10, &e), 0);
	assert_int_equal(db_run_close(f->db, a, DB_RUN_ABORTED, 20, 2.08, &e), 0);
	assert_int_equal(db_run_get(f->db, a, &r, &e), 0);
	assert_string_equal(r.status, "aborted");
	assert_int_equal(r.scan_count, 20);
	assert_true(fabs(r.measured_speed_mps - 2.08) < 1e-12);
	assert_true(strlen(r.ended_utc) > 10);

	assert_int_equal(db_run_list(f->db, sid, &list, &n, &e), 0);
	assert_int_equal(n, 2);
	assert_string_equal(list[0].kind, "zero");
	assert_int_equal(list[1].seq, 2);
	free(list);

	/* foreign keys: a run of no session is refused */
	memset(&r, 0, sizeof r);
	r.session_id = 4242;
	r.scan_period_ns = 1;
	r.nominal_speed_mps = r.measured_speed_mps = r.wait_s = NAN;
	assert_int_equal(db_run_open(f->db, &r, &a, NULL, &e), -1);
	assert_non_null(strstr(e.msg, "FOREIGN KEY"));
	r.session_id = sid;
	r.scan_period_ns = 0;
	assert_int_equal(db_run_open(f->db, &r, &a, NULL, &e), -1);
	assert_string_equal(e.field, "scan_period_ns");
}

static void
blocks_roundtrip(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), rid = new_run(f->db, sid, "run", NULL), fs, cnt;
	uint32_t a[300], b[7], *all;
	struct db_channel *ch;
	size_t n, i;
	struct util_err e;

	add_channel(f->db, rid, 0, 2, 0xffff);
	add_channel(f->db, rid, 1, 4, 0xffffff);
	for (i = 0; i < 300; i++)
		a[i] = (uint32_t)(i * 217u) & 0xffff;
	a[0] = 0;
	a[1] = 0xffff;
	for (i = 0; i < 7; i++)
		b[i] = 0xfffff0u + (uint32_t)i;
	assert_int_equal(db_begin(f->db, &e), 0);
	assert_int_equal(db_block_append(f->db, rid, 0, 0, a, 100, &e), 0);
	assert_int_equal(db_block_append(f->db, rid, 0, 100, a + 100, 200, &e), 0);
	assert_int_equal(db_block_append(f->db, rid, 1, 0, b, 7, &e), 0);
	assert_int_equal(db_commit(f->db, &e), 0);

	assert_int_equal(db_channel_read(f->db, rid, 0, 0, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 300);
	assert_int_equal(fs, 0);
	assert_memory_equal(all, a, sizeof a);
	free(all);
	assert_int_equal(db_channel_read(f->db, rid, 1, 0, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 7);
	assert_memory_equal(all, b, sizeof b);
	free(all);
	assert_int_equal(db_channel_scan_count(f->db, rid, 0, &cnt, &e), 0);
	assert_int_equal(cnt, 300);

	/* the stored bytes are little-endian 2-byte samples */
	{
		sqlite3_stmt *st;
		const unsigned char *raw;
		assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "SELECT raw FROM blocks "
		    "WHERE run_id = ?1 AND channel_idx = 0 AND first_scan = 0", -1, &st, NULL),
		    SQLITE_OK);
		sqlite3_bind_int64(st, 1, rid);
		assert_int_equal(sqlite3_step(st), SQLITE_ROW);
		assert_int_equal(sqlite3_column_bytes(st, 0), 200);
		raw = sqlite3_column_blob(st, 0);
		assert_int_equal(raw[2], 0xff);
		assert_int_equal(raw[3], 0xff);
		assert_int_equal(raw[4], (217 * 2) & 0xff);
		assert_int_equal(raw[5], (217 * 2) >> 8);
		sqlite3_finalize(st);
	}

	/* refusals: above maxdata, unknown channel, duplicate start, empty */
	b[0] = 0x1000000;
	assert_int_equal(db_block_append(f->db, rid, 1, 7, b, 1, &e), -1);
	assert_non_null(strstr(e.msg, "above maxdata"));
	assert_int_equal(db_block_append(f->db, rid, 5, 0, a, 1, &e), -1);
	assert_int_equal(db_block_append(f->db, rid, 0, 100, a, 1, &e), -1);
	assert_int_equal(db_block_append(f->db, rid, 0, 300, a, 0, &e), -1);

	/* a 2-byte channel with maxdata above 0xffff is refused */
	{
		struct db_channel c;
		memset(&c, 0, sizeof c);
		c.run_id = rid;
		c.idx = 3;
		snprintf(c.name, sizeof c.name, "x");
		c.range_min = -1;
		c.range_max = 1;
		c.maxdata = 0x1ffff;
		c.sample_bytes = 2;
		assert_int_equal(db_channel_add(f->db, &c, &e), -1);
		assert_string_equal(e.field, "maxdata");
	}
	assert_int_equal(db_channel_list(f->db, rid, &ch, &n, &e), 0);
	assert_int_equal(n, 2);
	assert_int_equal(ch[1].sample_bytes, 4);
	assert_string_equal(ch[0].converter, "linear");
	assert_true(isnan(ch[0].zero_volts));
	free(ch);
	assert_int_equal(db_channel_set_zero(f->db, rid, 0, 0.0123, &e), 0);
	assert_int_equal(db_channel_list(f->db, rid, &ch, &n, &e), 0);
	assert_true(fabs(ch[0].zero_volts - 0.0123) < 1e-15);
	free(ch);
	assert_int_equal(db_channel_set_zero(f->db, rid, 9, 0.0, &e), -1);
}

/*
 * The strided appender (the writer's interleaved block buffer stored
 * without a copy) stores exactly what db_block_append stores from the
 * same counts laid out as an array: for 2- and 4-byte buffers into 2-
 * and 4-byte channels, compared blob for blob and CRC for CRC.  The
 * refusal above maxdata names the scan of the offending count.  A
 * channel added to a run after its first block (the appender keeps the
 * run's formats) is stored at its own size, and a rollback that takes a
 * channel away leaves its blocks refused.
 */
static void
blocks_strided(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), rid = new_run(f->db, sid, "run", NULL);
	int64_t rid2 = new_run(f->db, sid, "run", NULL);
	uint16_t i16[3 * 50];
	uint32_t i32[3 * 50], col[50];
	struct util_err e;
	sqlite3_stmt *st;
	size_t k;
	int c, rows = 0;

	add_channel(f->db, rid, 0, 2, 0xffff);
	add_channel(f->db, rid, 1, 4, 0xffffff);
	add_channel(f->db, rid2, 0, 2, 0xffff);
	add_channel(f->db, rid2, 1, 4, 0xffffff);
	for (k = 0; k < 3 * 50; k++) {
		i16[k] = (uint16_t)(k * 4099u);
		i32[k] = (uint32_t)(k * 4099u) & 0xffff;
	}
	assert_int_equal(db_begin(f->db, &e), 0);
	/* rid: strided from the interleaved buffers (3 counts a scan, channels 0 and 1) */
	for (c = 0; c < 2; c++) {
		assert_int_equal(db_block_append_strided(f->db, rid, c, 0, i16 + c, 2, 3, 50, &e), 0);
		assert_int_equal(db_block_append_strided(f->db, rid, c, 50, i32 + c, 4, 3, 50, &e), 0);
	}
	/* rid2: the same counts as arrays through the plain call */
	for (c = 0; c < 2; c++) {
		for (k = 0; k < 50; k++)
			col[k] = i16[k * 3 + (size_t)c];
		assert_int_equal(db_block_append(f->db, rid2, c, 0, col, 50, &e), 0);
		for (k = 0; k < 50; k++)
			col[k] = i32[k * 3 + (size_t)c];
		assert_int_equal(db_block_append(f->db, rid2, c, 50, col, 50, &e), 0);
	}
	assert_int_equal(db_commit(f->db, &e), 0);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "SELECT count(*) FROM blocks a "
	    "JOIN blocks b USING (channel_idx, first_scan, n, raw, crc32) "
	    "WHERE a.run_id = ?1 AND b.run_id = ?2", -1, &st, NULL), SQLITE_OK);
	sqlite3_bind_int64(st, 1, rid);
	sqlite3_bind_int64(st, 2, rid2);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	rows = sqlite3_column_int(st, 0);
	sqlite3_finalize(st);
	assert_int_equal(rows, 4);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "SELECT length(raw) FROM blocks "
	    "WHERE run_id = ?1 ORDER BY channel_idx, first_scan", -1, &st, NULL), SQLITE_OK);
	sqlite3_bind_int64(st, 1, rid);
	for (k = 0; k < 4; k++) {
		assert_int_equal(sqlite3_step(st), SQLITE_ROW);
		assert_int_equal(sqlite3_column_int(st, 0), k < 2 ? 100 : 200);
	}
	sqlite3_finalize(st);

	/*
	 * The raw read gives the stored bytes: little-endian counts of the
	 * channel's size (channel 0 2 bytes, channel 1 4), scan by scan the
	 * counts pushed strided.
	 */
	for (c = 0; c < 2; c++) {
		struct db_blockit *it;
		const unsigned char *raw;
		int64_t fs;
		size_t n, j;
		int bytes, blk;

		assert_int_equal(db_blockit_open(f->db, rid, c, &it, &e), 0);
		for (blk = 0; blk < 2; blk++) {
			assert_int_equal(db_blockit_next_raw(it, &fs, &raw, &bytes, &n, &e), 1);
			assert_int_equal(fs, 50 * blk);
			assert_int_equal(n, 50);
			assert_int_equal(bytes, c == 0 ? 2 : 4);
			for (j = 0; j < n; j++) {
				uint32_t v = blk ? i32[j * 3 + (size_t)c] : i16[j * 3 + (size_t)c];
				uint32_t got = (uint32_t)raw[j * (size_t)bytes] |
				    (uint32_t)raw[j * (size_t)bytes + 1] << 8;

				if (bytes == 4)
					got |= (uint32_t)raw[j * 4 + 2] << 16 | (uint32_t)raw[j * 4 + 3] << 24;
				assert_int_equal(got, v);
			}
		}
		assert_int_equal(db_blockit_next_raw(it, &fs, &raw, &bytes, &n, &e), 0);
		db_blockit_close(it);
	}

	/*
	 * above maxdata: the 8th scan of a strided block is named, the first
	 * such count and not the largest (a larger one at the 13th)
	 */
	i32[7 * 3 + 1] = 0x1000000;
	i32[12 * 3 + 1] = 0x2000000;
	assert_int_equal(db_block_append_strided(f->db, rid, 1, 100, i32 + 1, 4, 3, 20, &e), -1);
	assert_non_null(strstr(e.msg, "scan 107: count 16777216 above maxdata 16777215"));
	assert_int_equal(db_block_append_strided(f->db, rid, 1, 100, i32 + 1, 3, 3, 20, &e), -1);
	assert_int_equal(db_block_append_strided(f->db, rid, 1, 100, i32 + 1, 4, 0, 20, &e), -1);

	/* a channel added after the formats were kept */
	add_channel(f->db, rid, 2, 4, 0xffffff);
	assert_int_equal(db_block_append_strided(f->db, rid, 2, 0, i32 + 2, 4, 3, 50, &e), 0);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "SELECT length(raw) FROM blocks "
	    "WHERE run_id = ?1 AND channel_idx = 2", -1, &st, NULL), SQLITE_OK);
	sqlite3_bind_int64(st, 1, rid);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	assert_int_equal(sqlite3_column_int(st, 0), 200);
	sqlite3_finalize(st);

	/* a channel rolled back is gone for the appender too */
	assert_int_equal(db_begin(f->db, &e), 0);
	add_channel(f->db, rid, 3, 2, 0xffff);
	assert_int_equal(db_block_append_strided(f->db, rid, 3, 0, i16, 2, 3, 10, &e), 0);
	db_rollback(f->db);
	assert_int_equal(db_block_append_strided(f->db, rid, 3, 0, i16, 2, 3, 10, &e), -1);
	assert_non_null(strstr(e.msg, "has no channel 3"));
}

/*
 * The check-only pass (db_blockit_check_next) and the raw read
 * (db_blockit_next_raw, tank replay's hand-out pass) over channel 0 of
 * run rid: the first block (scan 10, 20 counts) passes with its length,
 * the damaged one at scan 40 is refused with the same words as a read.
 */
static void
check_pass_refuses(struct db *db, int64_t rid, const char *words)
{
	struct db_blockit *it;
	struct util_err e;
	const unsigned char *raw;
	int64_t fs;
	size_t n;
	int pass, bytes;

	for (pass = 0; pass < 2; pass++) {
		assert_int_equal(db_blockit_open(db, rid, 0, &it, &e), 0);
		assert_int_equal(pass ? db_blockit_next_raw(it, &fs, &raw, &bytes, &n, &e) :
		    db_blockit_check_next(it, &fs, &n, &e), 1);
		assert_int_equal(fs, 10);
		assert_int_equal(n, 20);
		assert_int_equal(pass ? db_blockit_next_raw(it, &fs, &raw, &bytes, &n, &e) :
		    db_blockit_check_next(it, &fs, &n, &e), -1);
		assert_non_null(strstr(e.msg, words));
		assert_non_null(strstr(e.msg, "scan 40"));
		db_blockit_close(it);
	}
}

static void
blocks_gaps_and_damage(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), rid = new_run(f->db, sid, "run", NULL), fs;
	uint32_t a[50], *all;
	size_t n, i;
	struct util_err e;
	char sql[200], buf[600];

	add_channel(f->db, rid, 0, 2, 0xffff);
	for (i = 0; i < 50; i++)
		a[i] = (uint32_t)i + 1000;
	assert_int_equal(db_block_append(f->db, rid, 0, 10, a, 20, &e), 0);
	assert_int_equal(db_block_append(f->db, rid, 0, 40, a + 20, 30, &e), 0);	/* gap 30..39 */
	assert_int_equal(db_channel_read(f->db, rid, 0, 0, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "30..39"));
	assert_int_equal(db_channel_read(f->db, rid, 0, 1, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 50);
	assert_int_equal(fs, 10);
	assert_memory_equal(all, a, sizeof a);
	free(all);

	/* overlap is refused even with gaps allowed */
	assert_int_equal(db_block_append(f->db, rid, 0, 25, a, 3, &e), 0);
	assert_int_equal(db_channel_read(f->db, rid, 0, 1, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "overlap"));
	exec_raw(f->db, "DELETE FROM blocks WHERE first_scan = 25");

	/* flip one byte of a stored block: the read names the block */
	snprintf(sql, sizeof sql, "UPDATE blocks SET raw = "
	    "(x'ff' || substr(raw, 2)) WHERE run_id = %lld AND first_scan = 40", (long long)rid);
	exec_raw(f->db, sql);
	assert_int_equal(db_channel_read(f->db, rid, 0, 1, &all, &n, &fs, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "CRC mismatch"));
	assert_non_null(strstr(buf, "scan 40"));
	check_pass_refuses(f->db, rid, "CRC mismatch");
	/* a truncated blob is refused too */
	snprintf(sql, sizeof sql, "UPDATE blocks SET raw = substr(raw, 1, 7) WHERE first_scan = 40");
	exec_raw(f->db, sql);
	assert_int_equal(db_channel_read(f->db, rid, 0, 1, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "bytes for"));
	check_pass_refuses(f->db, rid, "bytes for");
}

static void
interrupted_runs(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), done, open1, open2;
	uint32_t a[40] = { 0 };
	struct db_run r;
	struct db_event *ev;
	size_t n;
	int cnt;
	struct util_err e;

	done = new_run(f->db, sid, "run", NULL);
	open1 = new_run(f->db, sid, "run", NULL);
	open2 = new_run(f->db, sid, "zero", NULL);
	add_channel(f->db, open1, 0, 2, 0xffff);
	add_channel(f->db, open1, 1, 2, 0xffff);
	assert_int_equal(db_run_close(f->db, done, DB_RUN_OK, 0, NAN, &e), 0);
	assert_int_equal(db_block_append(f->db, open1, 0, 0, a, 40, &e), 0);
	assert_int_equal(db_block_append(f->db, open1, 1, 0, a, 30, &e), 0);	/* a torn commit */

	assert_int_equal(db_run_mark_interrupted(f->db, &cnt, &e), 0);
	assert_int_equal(cnt, 2);
	assert_int_equal(db_run_get(f->db, open1, &r, &e), 0);
	assert_string_equal(r.status, "interrupted");
	assert_int_equal(r.scan_count, 30);
	assert_true(strlen(r.ended_utc) > 10);
	assert_int_equal(db_run_get(f->db, open2, &r, &e), 0);
	assert_string_equal(r.status, "interrupted");
	assert_int_equal(r.scan_count, 0);
	assert_int_equal(db_run_get(f->db, done, &r, &e), 0);
	assert_string_equal(r.status, "ok");
	assert_int_equal(db_event_list(f->db, 0, open1, &ev, &n, &e), 0);
	assert_int_equal(n, 1);
	assert_string_equal(ev[0].kind, "interrupted");
	assert_int_equal(ev[0].session_id, sid);
	assert_int_equal(ev[0].scan, 30);
	free(ev);
	/* the blocks are untouched */
	{
		int64_t c0;
		assert_int_equal(db_channel_scan_count(f->db, open1, 0, &c0, &e), 0);
		assert_int_equal(c0, 40);
	}
	assert_int_equal(db_run_mark_interrupted(f->db, &cnt, &e), 0);
	assert_int_equal(cnt, 0);
}

static void
events(void **state)
{
	struct fx *f = *state;
	int64_t s1 = new_session(f->db), s2 = new_session(f->db);
	int64_t r1 = new_run(f->db, s1, "run", NULL), id;
	struct db_event ev, *list;
	size_t n;
	struct util_err e;
	char big[DB_TEXT_NOTE + 10];

	assert_int_equal(db_event_note(f->db, s1, 0, "note", "water calm, 18 C", &e), 0);
	memset(&ev, 0, sizeof ev);
	ev.run_id = r1;
	ev.scan = 1234;
	ev.channel_idx = 1;
	snprintf(ev.kind, sizeof ev.kind, "clip");
	snprintf(ev.detail, sizeof ev.detail, "raw 65535 for 3 scans");
	assert_int_equal(db_event_add(f->db, &ev, &id, &e), 0);
	assert_true(id > 0);
	assert_int_equal(db_event_note(f->db, s2, 0, "note", "other session", &e), 0);
	assert_int_equal(db_event_note(f->db, 0, 0, "", "no kind", &e), -1);
	memset(big, 'x', sizeof big - 1);
	big[sizeof big - 1] = '\0';
	assert_int_equal(db_event_note(f->db, s1, 0, "note", big, &e), -1);
	assert_string_equal(e.field, "detail");

	assert_int_equal(db_event_list(f->db, s1, 0, &list, &n, &e), 0);
	assert_int_equal(n, 2);
	assert_string_equal(list[0].detail, "water calm, 18 C");
	assert_int_equal(list[0].scan, -1);
	assert_int_equal(list[0].channel_idx, -1);
	assert_int_equal(list[1].session_id, s1);	/* filled from the run */
	assert_int_equal(list[1].scan, 1234);
	assert_int_equal(list[1].channel_idx, 1);
	free(list);
	assert_int_equal(db_event_list(f->db, 0, 0, &list, &n, &e), 0);
	assert_int_equal(n, 3);
	free(list);
}

/* A WAL reader sees the last commit while a writer holds an open transaction. */
static void
two_connections(void **state)
{
	struct fx *f = *state;
	struct db *rd;
	struct db_session *list;
	size_t n;
	struct util_err e;

	new_session(f->db);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 200, &rd, &e), 0);
	assert_int_equal(db_begin(f->db, &e), 0);
	new_session(f->db);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	assert_int_equal(n, 1);
	free(list);
	assert_int_equal(db_commit(f->db, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);
	assert_int_equal(n, 2);
	free(list);
	db_close(rd);
}

/* Inside a caller's transaction a multi-statement call is a savepoint: a failure undoes only it. */
static void
nested_units(void **state)
{
	struct fx *f = *state;
	struct db_calibration c;
	struct db_calibration *list;
	size_t n;
	struct util_err e;

	memset(&c, 0, sizeof c);
	snprintf(c.id, sizeof c.id, "a");
	assert_int_equal(db_begin(f->db, &e), 0);
	assert_int_equal(db_calibration_put(f->db, &c, "one", &e), 0);
	assert_int_equal(db_calibration_put(f->db, &c, "two", &e), -1);
	snprintf(c.id, sizeof c.id, "b");
	assert_int_equal(db_calibration_put(f->db, &c, "three", &e), 0);
	assert_int_equal(db_commit(f->db, &e), 0);
	assert_int_equal(db_calibration_list(f->db, &list, &n, &e), 0);
	assert_int_equal(n, 2);
	free(list);
}

/*
 * The refusals at their edges, each one past what is accepted, the
 * accepted value beside it where there is one: a kind of 64 bytes does
 * not fit struct db_event's kind[DB_TEXT_SHORT] (63 bytes and its NUL
 * do); seq, scan_count and first_scan of -1, a seq the session has; every
 * final status of db.h's DB_RUN_* (and the schema's CHECK list) closes a
 * run; a range of no width, maxdata 0x10000 in 2 bytes, a record not
 * stored, an index taken; a history row with no time; a gap or an
 * overlap of one scan; an event at scan 0.  Each of these was let through
 * by a mutant of db.c or schema.c one step off (T44).
 */
static void
edges(void **state)
{
	struct fx *f = *state;
	static const char *const final[] = { DB_RUN_OK, DB_RUN_ABORTED, DB_RUN_INTERRUPTED,
		DB_RUN_OVERRUN, DB_RUN_DISK_FULL };
	int64_t sid = new_session(f->db), rid, fs;
	char kind[DB_TEXT_SHORT + 1];
	uint32_t a[20] = { 0 }, *all;
	struct db_channel c;
	struct db_event *ev;
	struct db_run r;
	size_t i, n;
	struct util_err e;

	memset(kind, 'k', sizeof kind);
	kind[DB_TEXT_SHORT - 1] = '\0';
	assert_int_equal(db_event_note(f->db, sid, 0, kind, "fits", &e), 0);
	kind[DB_TEXT_SHORT - 1] = 'k';
	kind[DB_TEXT_SHORT] = '\0';
	assert_int_equal(db_event_note(f->db, sid, 0, kind, "one byte too long", &e), -1);
	assert_string_equal(e.field, "kind");
	assert_int_equal(db_event_list(f->db, sid, 0, &ev, &n, &e), 0);
	assert_int_equal(n, 1);
	assert_int_equal(strlen(ev[0].kind), DB_TEXT_SHORT - 1);
	free(ev);

	memset(&r, 0, sizeof r);
	r.session_id = sid;
	r.scan_period_ns = 1000;
	r.nominal_speed_mps = r.measured_speed_mps = r.wait_s = NAN;
	r.seq = -1;
	assert_int_equal(db_run_open(f->db, &r, &rid, NULL, &e), -1);
	assert_string_equal(e.field, "seq");
	/* a number a run of the session has already (the schema's UNIQUE) */
	r.seq = 7;
	assert_int_equal(db_run_open(f->db, &r, &rid, NULL, &e), 0);
	assert_int_equal(db_run_open(f->db, &r, &rid, NULL, &e), -1);
	assert_non_null(strstr(e.msg, "UNIQUE"));

	for (i = 0; i < UTIL_ARRAY_LEN(final); i++) {
		rid = new_run(f->db, sid, "run", NULL);
		if (i == 0) {
			assert_int_equal(db_run_close(f->db, rid, final[i], -1, NAN, &e), -1);
			assert_string_equal(e.field, "scan_count");
		}
		if (db_run_close(f->db, rid, final[i], 0, NAN, &e) != 0)
			fail_msg("closing a run %s: %s", final[i], e.msg);
		assert_int_equal(db_run_get(f->db, rid, &r, &e), 0);
		assert_string_equal(r.status, final[i]);
	}

	rid = new_run(f->db, sid, "run", NULL);
	memset(&c, 0, sizeof c);
	c.run_id = rid;
	snprintf(c.name, sizeof c.name, "x");
	c.range_min = c.range_max = 2.5;
	c.maxdata = 0xffff;
	c.sample_bytes = 2;
	assert_int_equal(db_channel_add(f->db, &c, &e), -1);
	assert_string_equal(e.field, "range");
	c.range_min = -2.5;
	c.maxdata = 0x10000;	/* one above what 16 bits hold */
	assert_int_equal(db_channel_add(f->db, &c, &e), -1);
	assert_string_equal(e.field, "maxdata");
	c.maxdata = 0xffff;
	c.zero_volts = NAN;
	snprintf(c.calib_id, sizeof c.calib_id, "not-stored");	/* the schema's foreign key */
	assert_int_equal(db_channel_add(f->db, &c, &e), -1);
	assert_non_null(strstr(e.msg, "FOREIGN KEY"));
	c.calib_id[0] = '\0';
	assert_int_equal(db_channel_add(f->db, &c, &e), 0);
	assert_int_equal(db_channel_add(f->db, &c, &e), -1);	/* its index taken */
	assert_non_null(strstr(e.msg, "UNIQUE"));

	assert_int_equal(db_calib_history_add(f->db, rid, 0, "", "", "", &e), -1);
	assert_string_equal(e.field, "applied_utc");

	assert_int_equal(db_block_append(f->db, rid, 0, -1, a, 5, &e), -1);
	assert_string_equal(e.field, "first_scan");
	assert_int_equal(db_block_append(f->db, rid, 0, 0, a, 5, &e), 0);
	assert_int_equal(db_block_append(f->db, rid, 0, 6, a, 5, &e), 0);	/* scan 5 lost */
	assert_int_equal(db_channel_read(f->db, rid, 0, 0, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "scans 5..5 are missing"));
	assert_int_equal(db_block_append(f->db, rid, 0, 10, a, 5, &e), 0);	/* over scan 10 */
	assert_int_equal(db_channel_read(f->db, rid, 0, 1, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "blocks overlap at scan 10"));

	/* an event at the first scan of its run and channel 0 keeps both */
	{
		struct db_event one;

		memset(&one, 0, sizeof one);
		one.run_id = rid;
		one.scan = 0;
		one.channel_idx = 0;
		snprintf(one.kind, sizeof one.kind, "clip");
		assert_int_equal(db_event_add(f->db, &one, NULL, &e), 0);
	}
	assert_int_equal(db_event_list(f->db, 0, rid, &ev, &n, &e), 0);
	assert_int_equal(n, 1);
	assert_int_equal(ev[0].scan, 0);
	assert_int_equal(ev[0].channel_idx, 0);
	free(ev);
}

/*
 * Blocks a file can hold that no appender writes, each refused by the
 * read and named: a count of n one short of the blob (the CRC still
 * matches: it is over the blob), an n whose n * 4 wraps round 2^64 to the
 * blob's 40 bytes (2^62 + 10), a channel whose sample size is 3 (set with
 * the schema's CHECK off, as a damaged or crafted file may hold it).  A
 * 4-byte channel keeps a count's top bit, and a run with a channel at
 * index 64 (past the appender's table of 64 formats) stores both it and
 * channel 0 at their own formats.
 */
static void
blocks_crafted(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), rid = new_run(f->db, sid, "run", NULL), fs;
	uint32_t a[11], big[3] = { 0xfedcba98u, 0x80000000u, 0xffffffffu }, *all;
	size_t n, i;
	struct util_err e;
	char sql[200];

	add_channel(f->db, rid, 0, 2, 0xffff);
	add_channel(f->db, rid, 1, 4, 0xffffffffu);
	add_channel(f->db, rid, 64, 2, 0xffff);
	for (i = 0; i < 11; i++)
		a[i] = 1000 + (uint32_t)i;
	/* channel 64 first: its format is the one the appender cannot keep */
	assert_int_equal(db_block_append(f->db, rid, 64, 0, a, 10, &e), 0);
	if (db_block_append(f->db, rid, 0, 0, a, 10, &e) != 0)
		fail_msg("channel 0 beside channel 64: %s", e.msg);
	/* one count more than the reader's buffer holds from the block before */
	assert_int_equal(db_block_append(f->db, rid, 0, 10, a, 11, &e), 0);
	assert_int_equal(db_channel_read(f->db, rid, 0, 0, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 21);
	assert_memory_equal(all, a, 10 * sizeof *a);
	assert_memory_equal(all + 10, a, 11 * sizeof *a);
	free(all);
	/* past the largest block SQLite takes: refused before the counts are read */
	assert_int_equal(db_block_append(f->db, rid, 1, 100, big, (size_t)INT32_MAX / 4 + 1, &e),
	    -1);
	assert_non_null(strstr(e.msg, "block too large"));
	assert_int_equal(db_block_append(f->db, rid, 1, 0, big, 3, &e), 0);
	assert_int_equal(db_channel_read(f->db, rid, 1, 0, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 3);
	assert_memory_equal(all, big, sizeof big);
	free(all);
	assert_int_equal(db_channel_read(f->db, rid, 64, 0, &all, &n, &fs, &e), 0);
	assert_int_equal(n, 10);
	assert_memory_equal(all, a, 10 * sizeof *a);
	free(all);

	snprintf(sql, sizeof sql, "UPDATE blocks SET n = 9 WHERE run_id = %lld AND "
	    "channel_idx = 0 AND first_scan = 0", (long long)rid);
	exec_raw(f->db, sql);
	assert_int_equal(db_channel_read(f->db, rid, 0, 0, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "20 bytes for 9 samples of 2 bytes"));

	/* 4-byte channel 1, a 12-byte blob: n = 2^62 + 3 makes n * 4 = 12 modulo 2^64 */
	snprintf(sql, sizeof sql, "UPDATE blocks SET n = 4611686018427387907 WHERE run_id = %lld "
	    "AND channel_idx = 1", (long long)rid);
	exec_raw(f->db, sql);
	assert_int_equal(db_channel_read(f->db, rid, 1, 0, &all, &n, &fs, &e), -1);
	assert_non_null(strstr(e.msg, "12 bytes for 4611686018427387907 samples of 4 bytes"));

	snprintf(sql, sizeof sql, "PRAGMA ignore_check_constraints = ON; UPDATE channels SET "
	    "sample_bytes = 3 WHERE run_id = %lld AND idx = 64; "
	    "PRAGMA ignore_check_constraints = OFF", (long long)rid);
	exec_raw(f->db, sql);
	assert_int_equal(db_channel_read(f->db, rid, 64, 0, &all, &n, &fs, &e), -1);
	assert_string_equal(e.field, "sample_bytes");
	assert_non_null(strstr(e.msg, "3-byte samples"));
	/* and SQLite's own check says so (PRAGMA integrity_check checks CHECK constraints) */
	assert_int_equal(db_integrity_check(f->db, &e), -1);
	assert_non_null(strstr(e.msg, "integrity check"));
}

/*
 * db_run_mark_interrupted inside a caller's transaction is a savepoint:
 * when its event cannot be stored (here a trigger refuses every event),
 * the run it had marked is open again, so no run is ever shown
 * interrupted without the event saying why.  Released without its
 * rollback, the savepoint kept the mark.
 */
static void
interrupted_undone(void **state)
{
	struct fx *f = *state;
	int64_t sid = new_session(f->db), rid = new_run(f->db, sid, "run", NULL);
	struct db_run r;
	struct util_err e;
	int cnt = -1;

	exec_raw(f->db, "CREATE TRIGGER no_events BEFORE INSERT ON events "
	    "BEGIN SELECT RAISE(ABORT, 'events refused'); END");
	assert_int_equal(db_begin(f->db, &e), 0);
	assert_int_equal(db_run_mark_interrupted(f->db, &cnt, &e), -1);
	assert_non_null(strstr(e.msg, "events refused"));
	assert_int_equal(db_run_get(f->db, rid, &r, &e), 0);
	assert_string_equal(r.status, DB_RUN_OPEN);
	assert_int_equal(db_commit(f->db, &e), 0);
	assert_int_equal(db_run_get(f->db, rid, &r, &e), 0);
	assert_string_equal(r.status, DB_RUN_OPEN);
	exec_raw(f->db, "DROP TRIGGER no_events");
	assert_int_equal(db_run_mark_interrupted(f->db, &cnt, &e), 0);
	assert_int_equal(cnt, 1);
}

/*
 * The stop's checkpoint (db_checkpoint, README "At a clean stop tankd
 * ... start the WAL over (PRAGMA wal_checkpoint(TRUNCATE))"): with no
 * reader every frame is copied and the -wal is cut to 0 bytes.  Behind a
 * reader's snapshot it says how many frames it could not copy: those
 * committed after the snapshot, m - a, where a is the log's length when
 * the reader took it (all of which a checkpoint then copied) and m its
 * length at the end, both as SQLite's own wal_checkpoint reports them.
 * The writer's busy handler is off so the checkpoint does not wait 5 s
 * for the reader.
 */
static void
checkpoint_frames(void **state)
{
	struct fx *f = *state;
	struct db *rd;
	struct db_session *list;
	struct util_err e;
	sqlite3_stmt *st;
	char wal[420];
	size_t n;
	int left = -2, a, m;

	snprintf(wal, sizeof wal, "%s-wal", f->path);
	new_session(f->db);
	assert_true(file_size(wal) > 0);
	assert_int_equal(db_checkpoint(f->db, &left, &e), 0);
	assert_int_equal(left, 0);
	assert_int_equal(file_size(wal), 0);

	new_session(f->db);
	assert_int_equal(db_open(f->path, DB_OPEN_READONLY, 200, &rd, &e), 0);
	assert_int_equal(db_begin_read(rd, &e), 0);
	assert_int_equal(db_session_list(rd, &list, &n, &e), 0);	/* takes the snapshot */
	free(list);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "PRAGMA wal_checkpoint(PASSIVE)", -1,
	    &st, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	assert_int_equal(sqlite3_column_int(st, 0), 0);
	a = sqlite3_column_int(st, 1);
	assert_int_equal(sqlite3_column_int(st, 2), a);
	sqlite3_finalize(st);
	assert_true(a > 0);
	new_session(f->db);
	new_session(f->db);
	sqlite3_busy_timeout(db_sqlite(f->db), 0);
	assert_int_equal(db_checkpoint(f->db, &left, &e), 0);
	db_rollback(rd);
	assert_int_equal(sqlite3_prepare_v2(db_sqlite(f->db), "PRAGMA wal_checkpoint(PASSIVE)", -1,
	    &st, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	m = sqlite3_column_int(st, 1);
	sqlite3_finalize(st);
	assert_true(m > a);
	assert_int_equal(left, m - a);
	db_close(rd);
}

/*
 * db_open's busy_ms is the connection's busy timeout, 0 the default 5 s
 * (README: "up to the writer's busy timeout (5 s"); a schema version one
 * past this towtank's is already newer and refused (open_refusals tries
 * 99 only, which a check one off passed).
 */
static void
open_edges(void **state)
{
	struct fx *f = *state;
	struct db *db2 = NULL;
	struct util_err e;
	char sql[64], want[64], buf[600];

	assert_int_equal(test_db_int(f->db, "PRAGMA busy_timeout"), 5000);
	assert_int_equal(db_open(f->path, 0, 1234, &db2, &e), 0);
	assert_int_equal(test_db_int(db2, "PRAGMA busy_timeout"), 1234);
	db_close(db2);
	db2 = NULL;

	snprintf(sql, sizeof sql, "PRAGMA user_version = %d", db_migration_count + 1);
	exec_raw(f->db, sql);
	assert_int_equal(db_open(f->path, 0, 0, &db2, &e), -1);
	assert_null(db2);
	util_err_str(&e, buf, sizeof buf);
	snprintf(want, sizeof want, "schema version %d is newer", db_migration_count + 1);
	assert_non_null(strstr(buf, want));
	snprintf(sql, sizeof sql, "PRAGMA user_version = %d", db_migration_count);
	exec_raw(f->db, sql);
}

struct open_job {
	const char *path;
	struct db *db;
	struct util_err e;
	int rc;
};

static void *
open_job_run(void *arg)
{
	struct open_job *j = arg;

	j->rc = db_open(j->path, DB_OPEN_CREATE, 10000, &j->db, &j->e);
	fprintf(stderr, "open done\n");	/* ends the reader's loop whatever came before */
	fflush(stderr);
	return NULL;
}

/*
 * Two programs making one new file at once (two tankd, a tankd and tank
 * replay --to): the one that read user_version 0 and then waited for the
 * write lock must read it again under the lock, or it applies the
 * migration the other committed meanwhile a second time ("table meta
 * already exists").  The other program is a raw connection that holds
 * the write lock with the migration done but not committed; the open
 * runs in a thread with TANK_DB_TRACE on, its stderr a pipe, and the raw
 * connection commits once the trace shows the migration's BEGIN
 * IMMEDIATE, which comes after its first read of user_version 0, so the
 * order is fixed whatever the threads' timing.
 */
static void
open_migrated_meanwhile(void **state)
{
	struct fx *f = *state;
	struct open_job j;
	pthread_t th;
	sqlite3 *h;
	char p[400], sql[160], got[8192];
	size_t len = 0;
	ssize_t k;
	int fds[2], saved;

	snprintf(p, sizeof p, "%s/race.db", f->dir);
	assert_int_equal(sqlite3_open(p, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, "PRAGMA journal_mode = WAL; BEGIN IMMEDIATE", NULL, NULL,
	    NULL), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, db_migrations[0], NULL, NULL, NULL), SQLITE_OK);
	snprintf(sql, sizeof sql, "PRAGMA user_version = %d; PRAGMA application_id = %d; "
	    "INSERT INTO meta VALUES ('created_by', 'towtank test')", db_migration_count,
	    (int)DB_APPLICATION_ID);
	assert_int_equal(sqlite3_exec(h, sql, NULL, NULL, NULL), SQLITE_OK);

	memset(&j, 0, sizeof j);
	j.path = p;
	assert_int_equal(pipe(fds), 0);
	fflush(stderr);
	assert_true((saved = dup(2)) >= 0);
	assert_int_equal(dup2(fds[1], 2), 2);
	setenv("TANK_DB_TRACE", "1", 1);
	assert_int_equal(pthread_create(&th, NULL, open_job_run, &j), 0);
	got[0] = '\0';
	while (strstr(got, "db trace: BEGIN IMMEDIATE") == NULL && strstr(got, "open done") == NULL &&
	    len < sizeof got - 1 &&
	    (k = read(fds[0], got + len, sizeof got - 1 - len)) > 0) {
		len += (size_t)k;
		got[len] = '\0';
	}
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(pthread_join(th, NULL), 0);
	unsetenv("TANK_DB_TRACE");
	fflush(stderr);
	dup2(saved, 2);
	close(saved);
	close(fds[1]);
	close(fds[0]);
	sqlite3_close(h);
	assert_non_null(strstr(got, "db trace: BEGIN IMMEDIATE"));
	if (j.rc != 0)
		fail_msg("the second open: %s", j.e.msg);
	sqlite3_trace_v2(db_sqlite(j.db), 0, NULL, NULL);	/* the trace was for the open */
	assert_int_equal(db_file_version(j.db), db_migration_count);
	db_close(j.db);
	test_db_files_remove(p);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(crc_check_value),
		cmocka_unit_test_setup_teardown(open_settings, setup, teardown),
		cmocka_unit_test_setup_teardown(open_refusals, setup, teardown),
		cmocka_unit_test_setup_teardown(open_newer_untouched, setup, teardown),
		cmocka_unit_test_setup_teardown(open_foreign, setup, teardown),
		cmocka_unit_test_setup_teardown(open_towtank_ids, setup, teardown),
		cmocka_unit_test_setup_teardown(wal_shrinks, setup, teardown),
		cmocka_unit_test_setup_teardown(reopen_keeps_data, setup, teardown),
		cmocka_unit_test_setup_teardown(readonly_leaves_no_wal, setup, teardown),
		cmocka_unit_test_setup_teardown(readonly_leaves_found_wal, setup, teardown),
		cmocka_unit_test_setup_teardown(writer_close_behind_reader, setup, teardown),
		cmocka_unit_test_setup_teardown(writer_created_behind_reader, setup, teardown),
		cmocka_unit_test_setup_teardown(sessions, setup, teardown),
		cmocka_unit_test_setup_teardown(calibrations, setup, teardown),
		cmocka_unit_test_setup_teardown(runs, setup, teardown),
		cmocka_unit_test_setup_teardown(blocks_roundtrip, setup, teardown),
		cmocka_unit_test_setup_teardown(blocks_strided, setup, teardown),
		cmocka_unit_test_setup_teardown(blocks_gaps_and_damage, setup, teardown),
		cmocka_unit_test_setup_teardown(interrupted_runs, setup, teardown),
		cmocka_unit_test_setup_teardown(events, setup, teardown),
		cmocka_unit_test_setup_teardown(two_connections, setup, teardown),
		cmocka_unit_test_setup_teardown(nested_units, setup, teardown),
		cmocka_unit_test_setup_teardown(edges, setup, teardown),
		cmocka_unit_test_setup_teardown(blocks_crafted, setup, teardown),
		cmocka_unit_test_setup_teardown(interrupted_undone, setup, teardown),
		cmocka_unit_test_setup_teardown(checkpoint_frames, setup, teardown),
		cmocka_unit_test_setup_teardown(open_edges, setup, teardown),
		cmocka_unit_test_setup_teardown(open_migrated_meanwhile, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
