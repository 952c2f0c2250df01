/*
 * db.c - the core of the database module: opening and migrating a file,
 * transactions, and the rows of acquisition (sessions, calibrations, runs,
 * channels, sample blocks, events).  See db.h for the contract and
 * schema.c for the tables.
 *
 * Why the connection settings are what they are (acquisition reference,
 * section 4): WAL lets report readers and the acquisition writer work at
 * once without SQLITE_BUSY; synchronous=FULL makes a commit durable when it
 * returns, which is what "every committed block survives" needs, at a cost
 * of a fraction of a millisecond per commit (tankd commits about once a
 * second); the busy timeout is on every connection because WAL still
 * serialises writers; writers take their lock up front (BEGIN IMMEDIATE)
 * so a read-then-write transaction can never fail half way with
 * SQLITE_BUSY_SNAPSHOT.
 *
 * Calls that need more than one statement run inside a transaction of
 * their own, or inside a savepoint when the caller already has one open,
 * so each call is all-or-nothing either way.
 */
#include "db/db.h"
#include "db/db_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include "common/util.h"
#include "db/schema.h"

#define DB_BUSY_MS_DEFAULT 5000

#define STR_(x) #x
#define STR(x) STR_(x)

/* channels whose sample format the appender keeps (idx below this) */
#define FMT_MAX 64

struct db {
	sqlite3 *h;
	int readonly;
	/*
	 * This connection made or migrated the schema (migrate committed):
	 * a write db_close must checkpoint though sqlite3_total_changes,
	 * which counts rows only, may not see it (a migration of CREATE and
	 * ALTER statements alone).
	 */
	int schema_written;
	char path[1024];
	/*
	 * The appender's state (db_block_append*): a writer stores a block of
	 * every channel several times a second, so its statements are
	 * prepared once and the run's channel formats read once, instead of
	 * two prepares and a query a block (a fifth of tank replay's writer).
	 * fmt_run 0: not loaded; reset when a channel of that run is added
	 * and at a rollback (which may take a channel away).
	 */
	sqlite3_stmt *st_block;		/* INSERT INTO blocks */
	sqlite3_stmt *st_progress;	/* UPDATE runs SET scan_count */
	int64_t fmt_run;
	int fmt_bytes[FMT_MAX];		/* 0: no such channel */
	uint32_t fmt_max[FMT_MAX];
	unsigned char *pack;		/* the block's bytes, reused */
	size_t pack_cap;
};

struct db_blockit {
	struct db *db;
	sqlite3_stmt *st;
	int64_t run_id;
	int channel_idx;
	int sample_bytes;
	uint32_t maxdata;
	uint32_t *buf;
	size_t cap;
};

sqlite3 *
db_sqlite(struct db *db)
{
	return db->h;
}

const char *
db_path(const struct db *db)
{
	return db->path;
}

int
db_schema_version(void)
{
	return db_migration_count;
}

int
db_sql_err(struct db *db, struct util_err *err, const char *what)
{
	return util_err_set(err, db->path, 0, NULL, "%s: %s", what, sqlite3_errmsg(db->h));
}

/* ---- small helpers ---- */

int
db_stmt_prep(struct db *db, const char *sql, sqlite3_stmt **st, struct util_err *err)
{
	if (sqlite3_prepare_v2(db->h, sql, -1, st, NULL) != SQLITE_OK) {
		*st = NULL;
		return db_sql_err(db, err, "preparing a statement");
	}
	return 0;
}

/*
 * A statement kept in *slot for the connection's life (finalized by
 * db_close), prepared on first use; step_kept leaves it reset with its
 * bindings cleared for the next.
 */
static int
prep_kept(struct db *db, const char *sql, sqlite3_stmt **slot, struct util_err *err)
{
	if (*slot != NULL)
		return 0;
	if (sqlite3_prepare_v3(db->h, sql, -1, SQLITE_PREPARE_PERSISTENT, slot, NULL) != SQLITE_OK) {
		*slot = NULL;
		return db_sql_err(db, err, "preparing a statement");
	}
	return 0;
}

/* Run a kept statement to its end (step_done for prep_kept's statements). */
static int
step_kept(struct db *db, sqlite3_stmt *st, struct util_err *err, const char *what)
{
	int rc = sqlite3_step(st);

	if (rc != SQLITE_DONE)
		db_sql_err(db, err, what);
	sqlite3_reset(st);
	sqlite3_clear_bindings(st);
	return rc == SQLITE_DONE ? 0 : -1;
}

static int
exec_sql(struct db *db, const char *sql, struct util_err *err, const char *what)
{
	char *msg = NULL;

	if (sqlite3_exec(db->h, sql, NULL, NULL, &msg) != SQLITE_OK) {
		util_err_set(err, db->path, 0, NULL, "%s: %s", what,
		    msg ? msg : sqlite3_errmsg(db->h));
		sqlite3_free(msg);
		return -1;
	}
	return 0;
}

static int
appender_cache(struct db *db, struct util_err *err)
{
	return exec_sql(db, "PRAGMA cache_size = -" STR(DB_APPENDER_CACHE_KIB), err,
	    "limiting the page cache");
}

/* Whether the database has no page yet (a file just created). */
static int
file_is_empty(struct db *db)
{
	sqlite3_stmt *st;
	int n = -1;

	if (sqlite3_prepare_v2(db->h, "PRAGMA page_count", -1, &st, NULL) != SQLITE_OK)
		return 0;
	if (sqlite3_step(st) == SQLITE_ROW)
		n = sqlite3_column_int(st, 0);
	sqlite3_finalize(st);
	return n == 0;
}

/* Refuse text that would not fit the field it is read back into. */
static int
check_len(struct db *db, struct util_err *err, const char *field, const char *s, size_t max)
{
	if (s != NULL && strlen(s) >= max)
		return util_err_set(err, db->path, 0, field, "too long (%zu bytes, at most %zu)",
		    strlen(s), max - 1);
	return 0;
}

static void
bind_text_or_null(sqlite3_stmt *st, int i, const char *s)
{
	if (s == NULL || s[0] == '\0')
		sqlite3_bind_null(st, i);
	else
		sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
}

static void
bind_real_or_null(sqlite3_stmt *st, int i, double v)
{
	if (isnan(v))
		sqlite3_bind_null(st, i);
	else
		sqlite3_bind_double(st, i, v);
}

static void
bind_id_or_null(sqlite3_stmt *st, int i, int64_t id)
{
	if (id <= 0)
		sqlite3_bind_null(st, i);
	else
		sqlite3_bind_int64(st, i, id);
}

void
db_col_text_get(sqlite3_stmt *st, int i, char *buf, size_t len)
{
	const unsigned char *t = sqlite3_column_text(st, i);

	snprintf(buf, len, "%s", t ? (const char *)t : "");
}

double
db_col_real_get(sqlite3_stmt *st, int i)
{
	if (sqlite3_column_type(st, i) == SQLITE_NULL)
		return NAN;
	return sqlite3_column_double(st, i);
}

/*
 * A stored number read with its SQL type checked.  sqlite3_column_double
 * and _int64 read text ('abc', '') as 0 and a real as its truncation, so a
 * value typed into the sqlite3 shell, or a damaged row, came out as a
 * plausible number: channels.range_min 'abc' read as 0 V and gave run 2
 * of tests/data/session.db 5.74 m/s where it ran at 1.5, and a session's
 * water temperature 'abc' reduced it in water at 0 C.  The refusal names
 * the file, TABLE.COLUMN and the row (what, e.g. "run id 2"):
 * "FILE: runs.scan_count of run id 2: 975.5 is not an integer (...)".
 */
static int
col_refuse(struct db *db, sqlite3_stmt *st, int i, const char *table, const char *what,
    const char *why, struct util_err *err)
{
	/* all in the message: the reduction's reason for leaving a run out is the message alone */
	return util_err_set(err, db->path, 0, NULL, "%s.%s of %s: %s (the database was edited or "
	    "is damaged)", table, sqlite3_column_name(st, i), what, why);
}

/* Text or a blob where a number belongs: its refusal, the text quoted (cut). */
static int
col_refuse_type(struct db *db, sqlite3_stmt *st, int i, const char *table, const char *what,
    const char *want, struct util_err *err)
{
	char why[128];

	if (sqlite3_column_type(st, i) == SQLITE_BLOB)
		snprintf(why, sizeof why, "a blob of %d bytes, not %s", sqlite3_column_bytes(st, i),
		    want);
	else if (sqlite3_column_type(st, i) == SQLITE_NULL)
		snprintf(why, sizeof why, "NULL, not %s", want);
	else
		snprintf(why, sizeof why, "'%.40s' is not %s", (const char *)sqlite3_column_text(st, i),
		    want);
	return col_refuse(db, st, i, table, what, why, err);
}

/*
 * A real column: *out its finite value, NAN for NULL where null_ok (the
 * schema's "not measured"); text, a blob, NULL where a value is required
 * and an infinity (no towtank program stores one) are refused.
 */
static int
col_real(struct db *db, sqlite3_stmt *st, int i, const char *table, const char *what,
    int null_ok, double *out, struct util_err *err)
{
	char why[64];
	int t = sqlite3_column_type(st, i);

	if (t == SQLITE_NULL && null_ok) {
		*out = NAN;
		return 0;
	}
	if (t != SQLITE_INTEGER && t != SQLITE_FLOAT)
		return col_refuse_type(db, st, i, table, what, "a number", err);
	*out = sqlite3_column_double(st, i);
	if (!isfinite(*out)) {
		snprintf(why, sizeof why, "%g is not a finite number", *out);
		return col_refuse(db, st, i, table, what, why, err);
	}
	return 0;
}

/*
 * An integer column: *out its value in lo..hi, 0 for NULL where null_ok
 * (an id that is not set); text, a blob, a real (the column's integer
 * affinity stores a whole real as an integer, so a real left is not whole
 * or past 64 bits) and a value outside lo..hi are refused.
 */
static int
col_int(struct db *db, sqlite3_stmt *st, int i, const char *table, const char *what,
    int null_ok, int64_t lo, int64_t hi, int64_t *out, struct util_err *err)
{
	char why[128];
	int t = sqlite3_column_type(st, i);

	if (t == SQLITE_NULL && null_ok) {
		*out = 0;
		return 0;
	}
	if (t == SQLITE_FLOAT) {
		snprintf(why, sizeof why, "%.17g is not an integer", sqlite3_column_double(st, i));
		return col_refuse(db, st, i, table, what, why, err);
	}
	if (t != SQLITE_INTEGER)
		return col_refuse_type(db, st, i, table, what, "an integer", err);
	*out = sqlite3_column_int64(st, i);
	if (*out < lo || *out > hi) {
		snprintf(why, sizeof why, "%lld is outside %lld..%lld", (long long)*out,
		    (long long)lo, (long long)hi);
		return col_refuse(db, st, i, table, what, why, err);
	}
	return 0;
}

static char *
col_strdup(sqlite3_stmt *st, int i)
{
	const unsigned char *t = sqlite3_column_text(st, i);
	char *s;

	if (t == NULL)
		return NULL;
	if ((s = strdup((const char *)t)) == NULL)
		return NULL;
	return s;
}

const char *
db_now_utc(char *buf, size_t len)
{
	return util_utc_iso(util_now_s(), buf, len);
}

/*
 * Begin an atomic unit: a transaction of our own when none is open (BEGIN
 * IMMEDIATE, see the top), else a savepoint inside the caller's.
 */
static int
unit_begin(struct db *db, int *outer, struct util_err *err)
{
	*outer = !sqlite3_get_autocommit(db->h);
	if (*outer)
		return exec_sql(db, "SAVEPOINT db_unit", err, "savepoint");
	return exec_sql(db, "BEGIN IMMEDIATE", err, "beginning a transaction");
}

static int
unit_end(struct db *db, int outer, int ok, struct util_err *err)
{
	if (ok) {
		if (outer)
			return exec_sql(db, "RELEASE db_unit", err, "releasing a savepoint");
		if (exec_sql(db, "COMMIT", err, "committing") == 0)
			return 0;
		/* fall through: a failed COMMIT leaves the transaction open */
	}
	if (outer) {
		sqlite3_exec(db->h, "ROLLBACK TO db_unit", NULL, NULL, NULL);
		sqlite3_exec(db->h, "RELEASE db_unit", NULL, NULL, NULL);
	} else if (!sqlite3_get_autocommit(db->h))
		sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
	return -1;
}

/* db_internal.h */
void *
db_row_grow(void **arr, size_t *n, size_t *cap, size_t size)
{
	void *na;

	if (*n == *cap) {
		size_t nc = *cap ? *cap * 2 : 16;
		if ((na = realloc(*arr, nc * size)) == NULL)
			return NULL;
		*arr = na;
		*cap = nc;
	}
	memset((char *)*arr + *n * size, 0, size);
	return (char *)*arr + (*n)++ * size;
}

/*
 * Step st to its end, one row of size bytes a result filled in by fill
 * (which refuses a damaged row: -1 with err); finalizes st.  On success *out is the malloc'd array (the caller frees)
 * and *n its length; on failure neither is touched.
 */
static int
collect_rows(struct db *db, sqlite3_stmt *st, size_t size,
    int (*fill)(struct db *, sqlite3_stmt *, void *, struct util_err *), const char *what,
    void **out, size_t *n, struct util_err *err)
{
	void *arr = NULL, *row;
	size_t cnt = 0, cap = 0;
	int rc;

	while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
		if ((row = db_row_grow(&arr, &cnt, &cap, size)) == NULL) {
			util_err_set(err, db->path, 0, NULL, "out of memory");
			goto fail;
		}
		if (fill(db, st, row, err))
			goto fail;
	}
	if (rc != SQLITE_DONE) {
		db_sql_err(db, err, what);
		goto fail;
	}
	sqlite3_finalize(st);
	*out = arr;
	*n = cnt;
	return 0;
fail:
	sqlite3_finalize(st);
	free(arr);
	return -1;
}

/* ---- open, migrate, close ---- */

/*
 * One number: the first column of sql's single row, ?1 bound to bind when
 * sql has it (MAX over no rows is COALESCEd to 0 by the callers' SQL).
 */
static int
select_one_int64(struct db *db, const char *sql, int64_t bind, const char *what, int64_t *out,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (db_stmt_prep(db, sql, &st, err))
		return -1;
	if (sqlite3_bind_parameter_count(st) > 0)
		sqlite3_bind_int64(st, 1, bind);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		*out = sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	if (rc != SQLITE_ROW)
		return db_sql_err(db, err, what);
	return 0;
}

static int
read_user_version(struct db *db, int *v, struct util_err *err)
{
	int64_t x = 0;

	if (select_one_int64(db, "PRAGMA user_version", 0, "reading the schema version", &x, err))
		return -1;
	*v = (int)x;
	return 0;
}

/* Refuse a file of schema version v written by a later towtank. */
static int
version_refuse_newer(struct db *db, int v, struct util_err *err)
{
	if (v > db_migration_count)
		return util_err_set(err, db->path, 0, NULL,
		    "schema version %d is newer than this towtank knows (%d): "
		    "the file was written by a later version; use that version", v,
		    db_migration_count);
	return 0;
}

/*
 * Whether a file of application_id 0 was made by towtank before the id was
 * set: its meta table says created_by "towtank ...".  A foreign table of
 * that name without those columns fails to prepare, which is a no too.
 */
static int
made_by_towtank(struct db *db)
{
	sqlite3_stmt *st;
	int yes = 0;

	if (sqlite3_prepare_v2(db->h, "SELECT 1 FROM meta WHERE key = 'created_by' AND "
	    "value LIKE 'towtank %'", -1, &st, NULL) != SQLITE_OK)
		return 0;
	yes = sqlite3_step(st) == SQLITE_ROW;
	sqlite3_finalize(st);
	return yes;
}

/*
 * Refuse a file that is not a towtank database before anything is written
 * to it (see DB_APPLICATION_ID).  A file with nothing in it (just made, or
 * an SQLite file with no table and no ids) becomes one read-write; read-only
 * it holds nothing to read.  v is its user_version.
 */
static int
recognise(struct db *db, int v, struct util_err *err)
{
	int64_t app = 0, objects = 0;

	if (select_one_int64(db, "PRAGMA application_id", 0, "reading the application id", &app,
	    err) || select_one_int64(db, "SELECT count(*) FROM sqlite_master", 0,
	    "reading the schema", &objects, err))
		return -1;
	if (app == DB_APPLICATION_ID || (app == 0 && v > 0 && made_by_towtank(db)))
		return 0;
	if (app == 0 && v == 0 && objects == 0)
		return db->readonly ? util_err_set(err, db->path, 0, NULL, "the database is empty "
		    "(no towtank tables yet: tankd or tank replay --to creates them as it records "
		    "into the file)") : 0;
	return util_err_set(err, db->path, 0, NULL, "an SQLite file that is not a towtank database "
	    "(application_id %d, user_version %d, %d schema object%s of its own, no towtank "
	    "meta); nothing was written to it: name a new file or a towtank database", (int)app, v,
	    (int)objects, objects == 1 ? "" : "s");
}

static int
migrate(struct db *db, struct util_err *err)
{
	char sql[64];
	int v, i;

	if (read_user_version(db, &v, err))
		return -1;
	if (version_refuse_newer(db, v, err))
		return -1;
	if (v == db_migration_count)
		return 0;
	if (db->readonly)
		return util_err_set(err, db->path, 0, NULL,
		    "schema version %d is older than %d and the file is opened read-only; "
		    "open it once read-write to migrate it (tankd does, and tank report "
		    "does while the file is writable)", v, db_migration_count);
	if (exec_sql(db, "BEGIN IMMEDIATE", err, "beginning the migration"))
		return -1;
	/* Another process may have migrated while we waited for the lock. */
	if (read_user_version(db, &v, err))
		goto fail;
	for (i = v; i < db_migration_count; i++) {
		if (exec_sql(db, db_migrations[i], err, "applying a schema migration"))
			goto fail;
		snprintf(sql, sizeof sql, "PRAGMA user_version = %d", i + 1);
		if (exec_sql(db, sql, err, "setting the schema version"))
			goto fail;
	}
	/* made now, or made before the id was set: known by it from here on */
	if (exec_sql(db, "PRAGMA application_id = " STR(DB_APPLICATION_ID), err,
	    "setting the application id"))
		goto fail;
	if (v == 0) {
		char created_by[96];

		snprintf(created_by, sizeof created_by, "towtank %s", util_version());
		if (db_meta_set(db, "created_by", created_by, err))
			goto fail;
	}
	if (exec_sql(db, "COMMIT", err, "committing the migration"))
		goto fail;
	db->schema_written = 1;
	return 0;
fail:
	sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
	return -1;
}

/*
 * Every table and column the migrations make is in the file.  A table
 * dropped, or a column dropped or renamed, with the sqlite3 shell was
 * found only by the statement that used it: tankd started on a file
 * without its events table or runs.note and failed at the first commit
 * or run.  The file's columns are compared with those of the schema made
 * afresh in memory; an index, or a table or column the file has beyond
 * them, is left alone (nothing reads it).  The trace is off meanwhile:
 * this is no statement of the caller's (t_calib_apply_live.sh reads what
 * runs).
 */
static int
schema_check(struct db *db, struct util_err *err)
{
	sqlite3 *ref = NULL;
	sqlite3_stmt *tabs = NULL, *cols = NULL, *has = NULL;
	const char *t, *c;
	int i, rc = SQLITE_OK, ret = -1;

	if (sqlite3_open_v2(":memory:", &ref, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK) {
		util_err_set(err, db->path, 0, NULL, "checking the schema: out of memory");
		goto out;
	}
	for (i = 0; i < db_migration_count && rc == SQLITE_OK; i++)
		rc = sqlite3_exec(ref, db_migrations[i], NULL, NULL, NULL);
	if (rc != SQLITE_OK || sqlite3_prepare_v2(ref, "SELECT name FROM sqlite_master WHERE "
	    "type = 'table' ORDER BY rowid", -1, &tabs, NULL) != SQLITE_OK ||
	    sqlite3_prepare_v2(ref, "SELECT name FROM pragma_table_info(?1)", -1, &cols,
	    NULL) != SQLITE_OK) {
		util_err_set(err, db->path, 0, NULL, "checking the schema: %s", sqlite3_errmsg(ref));
		goto out;
	}
	if (db_stmt_prep(db, "SELECT (SELECT count(*) FROM pragma_table_info(?1)), "
	    "(SELECT count(*) FROM pragma_table_info(?1) WHERE name = ?2)", &has, err))
		goto out;
	/*
	 * One read transaction for the hundred-odd queries, each of which
	 * took its own (a lock, the WAL index read, 272 fcntl calls for tank
	 * runs of tests/data/session.db where the other work makes 36).
	 */
	if (exec_sql(db, "BEGIN DEFERRED", err, "checking the schema"))
		goto out;
	while (sqlite3_step(tabs) == SQLITE_ROW) {
		t = (const char *)sqlite3_column_text(tabs, 0);
		sqlite3_bind_text(cols, 1, t, -1, SQLITE_TRANSIENT);
		while (sqlite3_step(cols) == SQLITE_ROW) {
			c = (const char *)sqlite3_column_text(cols, 0);
			sqlite3_bind_text(has, 1, t, -1, SQLITE_TRANSIENT);
			sqlite3_bind_text(has, 2, c, -1, SQLITE_TRANSIENT);
			if (sqlite3_step(has) != SQLITE_ROW) {
				db_sql_err(db, err, "checking the schema");
				goto out;
			}
			if (sqlite3_column_int(has, 0) == 0) {
				util_err_set(err, db->path, 0, NULL, "table %s is missing (schema version %d "
				    "has it): the database was edited or is damaged", t, db_migration_count);
				goto out;
			}
			if (sqlite3_column_int(has, 1) == 0) {
				util_err_set(err, db->path, 0, NULL, "column %s.%s is missing (schema "
				    "version %d has it; dropped or renamed?): the database was edited or "
				    "is damaged", t, c, db_migration_count);
				goto out;
			}
			sqlite3_reset(has);
		}
		sqlite3_reset(cols);
	}
	ret = 0;
out:
	sqlite3_finalize(has);
	sqlite3_finalize(cols);
	sqlite3_finalize(tabs);
	if (!sqlite3_get_autocommit(db->h))	/* read only: nothing to keep or lose */
		sqlite3_exec(db->h, "COMMIT", NULL, NULL, NULL);
	sqlite3_close(ref);
	return ret;
}

/*
 * TANK_DB_TRACE (util_env_flag: unset, empty or 0 is off): every
 * statement this connection starts is written to stderr as "db trace:
 * SQL" (SQLite's text with its '?' parameters, not their values).  It is
 * for finding what holds the write lock, where a slow statement runs, and
 * for tests that check what runs inside a transaction without timing it
 * (t_calib_apply_live.sh).
 * A statement a trigger runs comes as SQLite's "-- " comment line.
 */
static int
trace_stmt(unsigned kind, void *ctx, void *stmt, void *sql)
{
	(void)ctx;
	(void)stmt;
	if (kind == SQLITE_TRACE_STMT && sql != NULL)
		fprintf(stderr, "db trace: %s\n", (const char *)sql);
	return 0;
}

/*
 * How a read-only db_open opens the file.  SQLite's read-only connection
 * to a WAL file makes the -wal and -shm beside it and, being read-only,
 * cannot remove them at its close, as the last connection otherwise does:
 * `tank runs --db tests/data/session.db` left both in the source tree
 * (t_daq_dbfile.sh's tank replay --from too), and in a lab's copy of a
 * recording.  Where the file and its directory are writable the
 * connection is opened read-write and made query_only, so it stores
 * nothing and, last to close, removes the two as a writer does.  Not
 * immutable=1: it reads without locks, and a tankd writing the file then
 * gives it torn pages.  Elsewhere SQLite could make neither file anyway.
 *
 * The file and directory checked are those SQLite uses: it follows a
 * symlink and makes the -wal and -shm beside the file linked to, so a
 * link in a read-only directory to a recording in a writable one, judged
 * by the link's directory, left both there.  A -wal that
 * already holds commits (a tankd killed, a recording copied with its
 * -wal) is not the reader's: the last read-write close checkpointed it
 * into the file, rewriting an archived recording's bytes, and removed it.
 * Read-only, SQLite reads it and leaves it as it was.
 */
static int
open_flags_readonly(const char *path)
{
	char *real = realpath(path, NULL), *dir = NULL, *wal = NULL;
	const char *file = real != NULL ? real : path;
	struct stat sb;
	int oflags = SQLITE_OPEN_READONLY;

	/* file is not empty: its length + 2 holds "." */
	if ((dir = malloc(strlen(file) + 2)) == NULL || (wal = malloc(strlen(file) + 5)) == NULL)
		goto done;
	sprintf(wal, "%s-wal", file);
	if (util_path_dir(file, dir, strlen(file) + 2) != 0)
		goto done;
	if (stat(wal, &sb) == 0 && sb.st_size > 0)
		goto done;
	if (access(file, R_OK | W_OK) == 0 && access(dir, W_OK | X_OK) == 0)
		oflags = SQLITE_OPEN_READWRITE;
done:
	free(wal);
	free(dir);
	free(real);
	return oflags;
}

int
db_open(const char *path, int flags, int busy_ms, struct db **out, struct util_err *err)
{
	struct db *db;
	struct stat sb;
	int oflags, trace = util_env_flag("TANK_DB_TRACE");

	*out = NULL;
	if (path == NULL || path[0] == '\0')
		return util_err_set(err, NULL, 0, NULL, "no database path given");
	if (strlen(path) >= sizeof db->path)
		return util_err_set(err, NULL, 0, NULL, "database path too long");
	if (!(flags & DB_OPEN_CREATE) && stat(path, &sb) != 0)
		return util_err_set(err, path, 0, NULL, "cannot open database: %s",
		    strerror(errno));
	if ((db = calloc(1, sizeof *db)) == NULL)
		return util_err_set(err, path, 0, NULL, "out of memory");
	snprintf(db->path, sizeof db->path, "%s", path);
	db->readonly = (flags & DB_OPEN_READONLY) != 0;
	oflags = db->readonly ? open_flags_readonly(path) :
	    SQLITE_OPEN_READWRITE | ((flags & DB_OPEN_CREATE) ? SQLITE_OPEN_CREATE : 0);
	if (sqlite3_open_v2(path, &db->h, oflags | SQLITE_OPEN_NOMUTEX, NULL) != SQLITE_OK) {
		if (db->h == NULL)
			util_err_set(err, path, 0, NULL, "cannot open database: out of memory");
		else
			db_sql_err(db, err, "cannot open database");
		goto fail;
	}
	sqlite3_extended_result_codes(db->h, 1);
	if (db->readonly && exec_sql(db, "PRAGMA query_only = ON", err, "opening read-only"))
		goto fail;
	sqlite3_busy_timeout(db->h, busy_ms > 0 ? busy_ms : DB_BUSY_MS_DEFAULT);
	if (trace)
		sqlite3_trace_v2(db->h, SQLITE_TRACE_STMT, trace_stmt, NULL);
	/* before the first page is read (an existing file's first page, below) */
	if ((flags & DB_OPEN_APPENDER) && appender_cache(db, err))
		goto fail;
	/*
	 * Reading the schema version first tells a non-database file ("file
	 * is not a database"), a newer towtank's file and another program's
	 * SQLite file before anything is written to it (the WAL switch below
	 * is a write: the refused file was left in WAL mode).
	 */
	{
		int v;
		/*
		 * A WAL file (every towtank database) whose directory this user
		 * cannot write, with no -shm beside it (a read-only medium, a
		 * copy in another user's directory, tankd's directory once it
		 * stopped): SQLite has nowhere to make the -shm it reads through
		 * and said "attempt to write a readonly database" to a command
		 * that only reads.  Not immutable=1 (see open_flags_readonly).
		 */
		if (read_user_version(db, &v, err)) {
			if (sqlite3_extended_errcode(db->h) == SQLITE_READONLY_DIRECTORY)
				util_err_set(err, path, 0, NULL, "cannot be read here: SQLite reads a WAL "
				    "database through a -shm file beside it, and this user cannot make "
				    "one in its directory (read-only, or another user's); copy the file "
				    "into a directory you can write, or read it as a user who can write "
				    "that directory");
			goto fail;
		}
		if (version_refuse_newer(db, v, err) || recognise(db, v, err))
			goto fail;
	}
	/*
	 * A new file only: the page size is fixed once the first page is
	 * written.  Setting it starts SQLite's cache afresh, so the
	 * appender's cap is set again.
	 */
	if (!db->readonly && file_is_empty(db) &&
	    (exec_sql(db, "PRAGMA page_size = " STR(DB_PAGE_BYTES), err, "setting the page size") ||
	    ((flags & DB_OPEN_APPENDER) && appender_cache(db, err))))
		goto fail;
	if (!db->readonly && exec_sql(db, "PRAGMA journal_mode=WAL; PRAGMA journal_size_limit = "
	    STR(DB_WAL_LIMIT_BYTES), err, "setting WAL journal mode"))
		goto fail;
	if (exec_sql(db, "PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON", err,
	    "setting connection options"))
		goto fail;
	if (migrate(db, err))
		goto fail;
	if (trace)
		sqlite3_trace_v2(db->h, 0, NULL, NULL);
	if (schema_check(db, err))
		goto fail;
	if (trace)
		sqlite3_trace_v2(db->h, SQLITE_TRACE_STMT, trace_stmt, NULL);
	*out = db;
	return 0;
fail:
	sqlite3_close(db->h);
	free(db);
	return -1;
}

void
db_close(struct db *db)
{
	if (db == NULL)
		return;
	if (!sqlite3_get_autocommit(db->h))
		sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
	sqlite3_finalize(db->st_block);
	sqlite3_finalize(db->st_progress);
	/*
	 * A connection that wrote, closing while a reader has the file open,
	 * is not the last to close, so SQLite's checkpoint at the close does
	 * not run: its commits (an operator's window, a report's results)
	 * stayed in the -wal, and the file copied alone lacked them.  PASSIVE
	 * waits for nobody (a tankd recording into the file holds its write
	 * lock most of the time) and copies what no reader's older snapshot
	 * holds back; the pipeline's stop also starts the WAL over
	 * (db_checkpoint).  Making or migrating the schema is a write too,
	 * though sqlite3_total_changes counts rows only.
	 */
	if (!db->readonly && (db->schema_written || sqlite3_total_changes(db->h) > 0))
		sqlite3_wal_checkpoint_v2(db->h, "main", SQLITE_CHECKPOINT_PASSIVE, NULL, NULL);
	sqlite3_close_v2(db->h);
	free(db->pack);
	free(db);
}

int
db_file_version(struct db *db)
{
	int v = -1;

	if (read_user_version(db, &v, NULL))
		return -1;
	return v;
}

int
db_begin(struct db *db, struct util_err *err)
{
	return exec_sql(db, "BEGIN IMMEDIATE", err, "beginning a transaction");
}

int
db_begin_read(struct db *db, struct util_err *err)
{
	return exec_sql(db, "BEGIN DEFERRED", err, "beginning a read transaction");
}

int
db_commit(struct db *db, struct util_err *err)
{
	return exec_sql(db, "COMMIT", err, "committing");
}

void
db_rollback(struct db *db)
{
	db->fmt_run = 0;
	if (!sqlite3_get_autocommit(db->h))
		sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
}

int
db_file_moved(struct db *db, struct util_err *err)
{
	int moved = 0;

	/* the unix VFS: the path stat'ed again, its inode compared with the open file's */
	if (sqlite3_file_control(db->h, "main", SQLITE_FCNTL_HAS_MOVED, &moved) != SQLITE_OK)
		return db_sql_err(db, err, "checking the database file is still in place");
	return moved != 0;
}

int
db_locked(struct db *db)
{
	return (sqlite3_errcode(db->h) & 0xff) == SQLITE_BUSY;
}

int
db_checkpoint(struct db *db, int *frames_left, struct util_err *err)
{
	int rc, log_frames = -1, copied = -1;

	*frames_left = -1;
	rc = sqlite3_wal_checkpoint_v2(db->h, "main", SQLITE_CHECKPOINT_TRUNCATE, &log_frames,
	    &copied);
	/* BUSY: a reader or another checkpoint kept it from finishing; the counts say how far */
	if (rc != SQLITE_OK && (rc & 0xff) != SQLITE_BUSY)
		return db_sql_err(db, err, "copying the WAL into the database file");
	if (rc == SQLITE_OK)
		*frames_left = 0;	/* all copied and the WAL emptied (or not a WAL file) */
	else if (log_frames >= 0 && copied >= 0)
		*frames_left = log_frames - copied;
	return 0;
}

int
db_integrity_check(struct db *db, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret = -1;

	if (db_stmt_prep(db, "PRAGMA integrity_check", &st, err))
		return -1;
	rc = sqlite3_step(st);
	if (rc != SQLITE_ROW)
		db_sql_err(db, err, "integrity check");
	else if (strcmp((const char *)sqlite3_column_text(st, 0), "ok") != 0)
		util_err_set(err, db->path, 0, NULL, "integrity check: %s",
		    (const char *)sqlite3_column_text(st, 0));
	else
		ret = 0;
	sqlite3_finalize(st);
	return ret;
}

/* Step a statement that returns no rows; finalizes it. */
static int
step_done(struct db *db, sqlite3_stmt *st, struct util_err *err, const char *what)
{
	int rc = sqlite3_step(st);

	if (rc != SQLITE_DONE && rc != SQLITE_ROW) {
		db_sql_err(db, err, what);
		sqlite3_finalize(st);
		return -1;
	}
	sqlite3_finalize(st);
	return 0;
}

/* ---- meta ---- */

int
db_meta_set(struct db *db, const char *key, const char *value, struct util_err *err)
{
	sqlite3_stmt *st;

	if (db_stmt_prep(db, "INSERT INTO meta(key, value) VALUES (?1, ?2) "
	    "ON CONFLICT(key) DO UPDATE SET value = excluded.value", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, key, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 2, value, -1, SQLITE_TRANSIENT);
	return step_done(db, st, err, "writing meta");
}

int
db_meta_get(struct db *db, const char *key, char *value, size_t len, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret;

	if (db_stmt_prep(db, "SELECT value FROM meta WHERE key = ?1", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, key, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		db_col_text_get(st, 0, value, len);
		ret = 0;
	} else if (rc == SQLITE_DONE)
		ret = 1;
	else
		ret = db_sql_err(db, err, "reading meta");
	sqlite3_finalize(st);
	return ret;
}

/* ---- sessions ---- */

#define SESSION_COLS "id, created_utc, tank, model, operator, water_kind, " \
	"water_temperature_c, scale, software_version, note"

static int
session_row(struct db *db, sqlite3_stmt *st, void *dst, struct util_err *err)
{
	struct db_session *s = dst;
	char what[48];

	memset(s, 0, sizeof *s);
	/*
	 * The rowid: always an integer, but one the file's writer chose: ids
	 * start at 1, and db_run_list took a session id of 0 or below for
	 * "every run", so a session -5 was reduced with every session's runs.
	 */
	if (col_int(db, st, 0, "sessions", "a session row", 0, 1, INT64_MAX, &s->id, err))
		return -1;
	snprintf(what, sizeof what, "session %lld", (long long)s->id);
	db_col_text_get(st, 1, s->created_utc, sizeof s->created_utc);
	db_col_text_get(st, 2, s->tank, sizeof s->tank);
	db_col_text_get(st, 3, s->model, sizeof s->model);
	db_col_text_get(st, 4, s->operator_name, sizeof s->operator_name);
	db_col_text_get(st, 5, s->water_kind, sizeof s->water_kind);
	db_col_text_get(st, 8, s->software_version, sizeof s->software_version);
	db_col_text_get(st, 9, s->note, sizeof s->note);
	if (col_real(db, st, 6, "sessions", what, 1, &s->water_temperature_c, err) ||
	    col_real(db, st, 7, "sessions", what, 1, &s->scale, err))
		return -1;
	return 0;
}

int
db_session_create(struct db *db, const struct db_session *s, int64_t *id, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];
	const char *wk = s->water_kind[0] ? s->water_kind : "fresh";
	int rc;

	if (strcmp(wk, "fresh") != 0 && strcmp(wk, "sea") != 0)
		return util_err_set(err, db->path, 0, "water_kind",
		    "'%s' is neither fresh nor sea", wk);
	if (!isnan(s->water_temperature_c) &&
	    (s->water_temperature_c < -2.0 || s->water_temperature_c > 40.0))
		return util_err_set(err, db->path, 0, "water_temperature_c",
		    "%g degC is outside -2..40 degC", s->water_temperature_c);
	if (!isnan(s->scale) && !(s->scale > 0.0))
		return util_err_set(err, db->path, 0, "scale", "must be positive");
	if (db_stmt_prep(db, "INSERT INTO sessions(created_utc, tank, model, operator, water_kind, "
	    "water_temperature_c, scale, software_version, note) "
	    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, s->created_utc[0] ? s->created_utc : db_now_utc(now, sizeof now),
	    -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 2, s->tank, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 3, s->model, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 4, s->operator_name, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 5, wk, -1, SQLITE_STATIC);
	bind_real_or_null(st, 6, s->water_temperature_c);
	bind_real_or_null(st, 7, s->scale);
	sqlite3_bind_text(st, 8, s->software_version[0] ? s->software_version :
	    util_version(), -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 9, s->note, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "creating a session");
	if (id)
		*id = sqlite3_last_insert_rowid(db->h);
	return 0;
}

int
db_session_get(struct db *db, int64_t id, struct db_session *out, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret = -1;

	if (db_stmt_prep(db, "SELECT " SESSION_COLS " FROM sessions WHERE id = ?1", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, id);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		ret = session_row(db, st, out, err);
	else if (rc == SQLITE_DONE)
		util_err_set(err, db->path, 0, NULL, "no session %lld", (long long)id);
	else
		db_sql_err(db, err, "reading a session");
	sqlite3_finalize(st);
	return ret;
}

int
db_session_list(struct db *db, struct db_session **out, size_t *n, struct util_err *err)
{
	sqlite3_stmt *st;
	void *arr;

	*out = NULL;
	*n = 0;
	if (db_stmt_prep(db, "SELECT " SESSION_COLS " FROM sessions ORDER BY id", &st, err))
		return -1;
	if (collect_rows(db, st, sizeof **out, session_row, "listing sessions", &arr, n, err))
		return -1;
	*out = arr;
	return 0;
}

int
db_session_last(struct db *db, int64_t *id, struct util_err *err)
{
	return select_one_int64(db, "SELECT COALESCE(MAX(id), 0) FROM sessions", 0,
	    "reading sessions", id, err);
}

int
db_run_last_seq(struct db *db, int64_t session_id, int *seq, struct util_err *err)
{
	int64_t v = 0;

	if (select_one_int64(db, "SELECT COALESCE(MAX(seq), 0) FROM runs WHERE session_id = ?1",
	    session_id, "reading runs", &v, err))
		return -1;
	*seq = (int)v;
	return 0;
}

int
db_run_last_id(struct db *db, int64_t *id, struct util_err *err)
{
	return select_one_int64(db, "SELECT COALESCE(MAX(id), 0) FROM runs", 0, "reading runs", id,
	    err);
}

int
db_session_set_vehicle(struct db *db, int64_t id, const char *ini_text, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (db_stmt_prep(db, "UPDATE sessions SET vehicle_ini = ?1 WHERE id = ?2", &st, err))
		return -1;
	bind_text_or_null(st, 1, ini_text);
	sqlite3_bind_int64(st, 2, id);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "storing the vehicle");
	if (sqlite3_changes(db->h) == 0)
		return util_err_set(err, db->path, 0, NULL, "no session %lld", (long long)id);
	return 0;
}

int
db_calib_history_add(struct db *db, int64_t run_id, int channel_idx, const char *old_id,
    const char *new_id, const char *applied_utc, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (applied_utc == NULL || applied_utc[0] == '\0')
		return util_err_set(err, db->path, 0, "applied_utc", "a calibration history row "
		    "needs its time");
	if (db_stmt_prep(db, "INSERT INTO calib_history(run_id, channel_idx, old_calib_id, new_calib_id, "
	    "applied_utc) VALUES (?1, ?2, ?3, ?4, ?5)", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_int(st, 2, channel_idx);
	bind_text_or_null(st, 3, old_id && old_id[0] ? old_id : NULL);
	bind_text_or_null(st, 4, new_id && new_id[0] ? new_id : NULL);
	sqlite3_bind_text(st, 5, applied_utc, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "storing a calibration history row");
	return 0;
}

int
db_session_vehicle(struct db *db, int64_t id, char **text, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret = -1;

	*text = NULL;
	if (db_stmt_prep(db, "SELECT vehicle_ini FROM sessions WHERE id = ?1", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, id);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		if (sqlite3_column_type(st, 0) != SQLITE_NULL &&
		    (*text = col_strdup(st, 0)) == NULL)
			util_err_set(err, db->path, 0, NULL, "out of memory");
		else
			ret = 0;
	} else if (rc == SQLITE_DONE)
		util_err_set(err, db->path, 0, NULL, "no session %lld", (long long)id);
	else
		db_sql_err(db, err, "reading the vehicle");
	sqlite3_finalize(st);
	return ret;
}

/* ---- calibrations ---- */

static int
calibration_row(struct db *db, sqlite3_stmt *st, void *dst, struct util_err *err)
{
	struct db_calibration *c = dst;
	memset(c, 0, sizeof *c);
	db_col_text_get(st, 0, c->id, sizeof c->id);
	db_col_text_get(st, 1, c->instrument, sizeof c->instrument);
	db_col_text_get(st, 2, c->quantity, sizeof c->quantity);
	db_col_text_get(st, 3, c->unit, sizeof c->unit);
	db_col_text_get(st, 4, c->created_utc, sizeof c->created_utc);
	(void)db;
	(void)err;
	return 0;
}

int
db_calibration_put(struct db *db, const struct db_calibration *c, const char *record,
    struct util_err *err)
{
	sqlite3_stmt *st = NULL;
	char now[DB_TEXT_UTC];
	int outer, rc, ok = 0;

	if (c->id[0] == '\0')
		return util_err_set(err, db->path, 0, "id", "a calibration needs an id");
	if (record == NULL || record[0] == '\0')
		return util_err_set(err, db->path, 0, "record", "calibration %s has no text", c->id);
	if (unit_begin(db, &outer, err))
		return -1;
	if (db_stmt_prep(db, "SELECT record FROM calibrations WHERE id = ?1", &st, err))
		goto out;
	sqlite3_bind_text(st, 1, c->id, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		if (strcmp((const char *)sqlite3_column_text(st, 0), record) != 0) {
			util_err_set(err, db->path, 0, "id",
			    "calibration %s is already stored with different text; "
			    "a changed calibration needs a new id", c->id);
			goto out;
		}
		ok = 1;
		goto out;
	}
	if (rc != SQLITE_DONE) {
		db_sql_err(db, err, "reading calibrations");
		goto out;
	}
	sqlite3_finalize(st);
	if (db_stmt_prep(db, "INSERT INTO calibrations(id, instrument, quantity, unit, created_utc, "
	    "record) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", &st, err))
		goto out;
	sqlite3_bind_text(st, 1, c->id, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 2, c->instrument, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 3, c->quantity, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 4, c->unit, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 5, c->created_utc[0] ? c->created_utc : db_now_utc(now, sizeof now),
	    -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 6, record, -1, SQLITE_TRANSIENT);
	if (sqlite3_step(st) != SQLITE_DONE) {
		db_sql_err(db, err, "storing a calibration");
		goto out;
	}
	ok = 1;
out:
	sqlite3_finalize(st);
	return unit_end(db, outer, ok, err);
}

int
db_calibration_get(struct db *db, const char *id, struct db_calibration *out,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret;

	if (db_stmt_prep(db, "SELECT id, instrument, quantity, unit, created_utc FROM calibrations "
	    "WHERE id = ?1", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, id, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		ret = calibration_row(db, st, out, err);
	else if (rc == SQLITE_DONE)
		ret = 1;
	else
		ret = db_sql_err(db, err, "reading a calibration");
	sqlite3_finalize(st);
	return ret;
}

int
db_calibration_record(struct db *db, const char *id, char **record, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret = -1;

	*record = NULL;
	if (db_stmt_prep(db, "SELECT record FROM calibrations WHERE id = ?1", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, id, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		if ((*record = col_strdup(st, 0)) == NULL)
			util_err_set(err, db->path, 0, NULL, "out of memory");
		else
			ret = 0;
	} else if (rc == SQLITE_DONE)
		util_err_set(err, db->path, 0, NULL, "no calibration '%s' stored", id);
	else
		db_sql_err(db, err, "reading a calibration");
	sqlite3_finalize(st);
	return ret;
}

int
db_calibration_list(struct db *db, struct db_calibration **out, size_t *n,
    struct util_err *err)
{
	sqlite3_stmt *st;
	void *arr;

	*out = NULL;
	*n = 0;
	if (db_stmt_prep(db, "SELECT id, instrument, quantity, unit, created_utc FROM calibrations "
	    "ORDER BY id", &st, err))
		return -1;
	if (collect_rows(db, st, sizeof **out, calibration_row, "listing calibrations", &arr, n, err))
		return -1;
	*out = arr;
	return 0;
}

/* ---- runs ---- */

/* A run's kind: a run, or the at-rest zero record a run names. */
static int
valid_kind(const char *k)
{
	return strcmp(k, "run") == 0 || strcmp(k, "zero") == 0;
}

/* A final status a run may be closed with (open is no close). */
static int
valid_status(const char *s)
{
	static const char *const ok[] = { DB_RUN_OK, DB_RUN_ABORTED, DB_RUN_INTERRUPTED,
		DB_RUN_OVERRUN, DB_RUN_DISK_FULL };
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(ok); i++)
		if (strcmp(s, ok[i]) == 0)
			return 1;
	return 0;
}

#define RUN_COLS "id, session_id, seq, kind, zero_run_id, nominal_speed_mps, " \
	"measured_speed_mps, started_utc, ended_utc, status, source, scan_period_ns, " \
	"convert_period_ns, timing, scan_count, wait_s, note"

/*
 * A run's row, its numbers checked (col_real, col_int).  The period is
 * any positive one: it is what the board accepted, which tankd stores as
 * given (it logs only that it differs from the asked one), and a board's
 * timer rounds up too: at rate_hz 1, tankd's slowest, a 300 ns step makes
 * the asked 1e9 ns 1000000200, a recording a cap at 1 s refused as
 * damaged.  The count is capped where scan_count x scan_period_ns, the
 * run's end in ns, still fits 64 bits: anything past it is no recording.
 * The cap is the run's own period's (at 1 MHz, 2.5 hours of scans are
 * 9e9, which a cap at 1 s periods, INT64_MAX / 1e9, refused).
 */
static int
run_row(struct db *db, sqlite3_stmt *st, void *dst, struct util_err *err)
{
	struct db_run *r = dst;
	char what[48];
	int64_t seq = 0;

	memset(r, 0, sizeof *r);
	/* the rowid, held to 1.. as the session's (session_row) */
	if (col_int(db, st, 0, "runs", "a run row", 0, 1, INT64_MAX, &r->id, err))
		return -1;
	snprintf(what, sizeof what, "run id %lld", (long long)r->id);
	db_col_text_get(st, 3, r->kind, sizeof r->kind);
	db_col_text_get(st, 7, r->started_utc, sizeof r->started_utc);
	db_col_text_get(st, 8, r->ended_utc, sizeof r->ended_utc);
	db_col_text_get(st, 9, r->status, sizeof r->status);
	db_col_text_get(st, 10, r->source, sizeof r->source);
	db_col_text_get(st, 13, r->timing, sizeof r->timing);
	db_col_text_get(st, 16, r->note, sizeof r->note);
	if (col_int(db, st, 1, "runs", what, 0, 1, INT64_MAX, &r->session_id, err) ||
	    col_int(db, st, 2, "runs", what, 0, 1, INT32_MAX, &seq, err) ||
	    col_int(db, st, 4, "runs", what, 1, 1, INT64_MAX, &r->zero_run_id, err) ||
	    col_real(db, st, 5, "runs", what, 1, &r->nominal_speed_mps, err) ||
	    col_real(db, st, 6, "runs", what, 1, &r->measured_speed_mps, err) ||
	    col_int(db, st, 11, "runs", what, 0, 1, INT64_MAX, &r->scan_period_ns, err) ||
	    col_int(db, st, 12, "runs", what, 1, 0, INT64_MAX, &r->convert_period_ns, err) ||
	    col_real(db, st, 15, "runs", what, 1, &r->wait_s, err))
		return -1;
	if (col_int(db, st, 14, "runs", what, 0, 0, INT64_MAX / r->scan_period_ns, &r->scan_count,
	    err))
		return -1;
	/*
	 * The schema's CHECKs hold kind and status to their sets, but a file
	 * edited with them off (PRAGMA ignore_check_constraints) held a
	 * status 'weird' that the reduction took for a closed run.
	 */
	if (!valid_kind(r->kind))
		return col_refuse_type(db, st, 3, "runs", what, "'run' or 'zero'", err);
	if (strcmp(r->status, DB_RUN_OPEN) != 0 && !valid_status(r->status))
		return col_refuse_type(db, st, 9, "runs", what, "a run's status (open, ok, aborted, "
		    "interrupted, overrun, disk_full)", err);
	r->seq = (int)seq;
	return 0;
}

int
db_run_open(struct db *db, const struct db_run *r, int64_t *id, int *seq, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];
	const char *kind = r->kind[0] ? r->kind : "run";
	int rc;

	if (!valid_kind(kind))
		return util_err_set(err, db->path, 0, "kind", "'%s' is neither run nor zero", kind);
	if (r->scan_period_ns <= 0)
		return util_err_set(err, db->path, 0, "scan_period_ns", "must be positive");
	if (!isnan(r->nominal_speed_mps) && !(r->nominal_speed_mps >= 0.0))
		return util_err_set(err, db->path, 0, "nominal_speed_mps", "must not be negative");
	if (r->seq < 0)
		return util_err_set(err, db->path, 0, "seq", "must not be negative");
	if (db_stmt_prep(db, "INSERT INTO runs(session_id, seq, kind, zero_run_id, nominal_speed_mps, "
	    "measured_speed_mps, started_utc, status, source, scan_period_ns, convert_period_ns, "
	    "timing, scan_count, wait_s, note) VALUES (?1, "
	    "CASE WHEN ?2 > 0 THEN ?2 ELSE "
	    "(SELECT COALESCE(MAX(seq), 0) + 1 FROM runs WHERE session_id = ?1) END, "
	    "?3, ?4, ?5, NULL, ?6, 'open', ?7, ?8, ?9, ?10, 0, ?11, ?12) RETURNING id, seq",
	    &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, r->session_id);
	sqlite3_bind_int(st, 2, r->seq);
	sqlite3_bind_text(st, 3, kind, -1, SQLITE_TRANSIENT);
	bind_id_or_null(st, 4, r->zero_run_id);
	bind_real_or_null(st, 5, r->nominal_speed_mps);
	sqlite3_bind_text(st, 6, r->started_utc[0] ? r->started_utc : db_now_utc(now, sizeof now),
	    -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 7, r->source, -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(st, 8, r->scan_period_ns);
	if (r->convert_period_ns > 0)
		sqlite3_bind_int64(st, 9, r->convert_period_ns);
	else
		sqlite3_bind_null(st, 9);
	sqlite3_bind_text(st, 10, r->timing, -1, SQLITE_TRANSIENT);
	bind_real_or_null(st, 11, r->wait_s);
	sqlite3_bind_text(st, 12, r->note, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	if (rc != SQLITE_ROW) {
		db_sql_err(db, err, "opening a run");
		sqlite3_finalize(st);
		return -1;
	}
	if (id)
		*id = sqlite3_column_int64(st, 0);
	if (seq)
		*seq = sqlite3_column_int(st, 1);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "opening a run");
	return 0;
}

int
db_run_close(struct db *db, int64_t id, const char *status, int64_t scan_count,
    double measured_speed_mps, struct util_err *err)
{
	return db_run_close_at(db, id, status, scan_count, measured_speed_mps, NULL, err);
}

int
db_run_close_at(struct db *db, int64_t id, const char *status, int64_t scan_count,
    double measured_speed_mps, const char *ended_utc, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];
	int rc;

	if (status == NULL || !valid_status(status))
		return util_err_set(err, db->path, 0, "status", "'%s' is not a final run status",
		    status ? status : "");
	if (scan_count < 0)
		return util_err_set(err, db->path, 0, "scan_count", "must not be negative");
	if (db_stmt_prep(db, "UPDATE runs SET status = ?1, ended_utc = ?2, scan_count = ?3, "
	    "measured_speed_mps = ?4 WHERE id = ?5 AND status = 'open'", &st, err))
		return -1;
	sqlite3_bind_text(st, 1, status, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 2, ended_utc && ended_utc[0] ? ended_utc : db_now_utc(now, sizeof now),
	    -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(st, 3, scan_count);
	bind_real_or_null(st, 4, measured_speed_mps);
	sqlite3_bind_int64(st, 5, id);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "closing a run");
	if (sqlite3_changes(db->h) == 0)
		return util_err_set(err, db->path, 0, NULL, "run %lld is not open", (long long)id);
	return 0;
}

int
db_run_set_scan_count(struct db *db, int64_t id, int64_t scan_count, struct util_err *err)
{
	sqlite3_stmt *st;

	if (prep_kept(db, "UPDATE runs SET scan_count = ?1 WHERE id = ?2", &db->st_progress, err))
		return -1;
	st = db->st_progress;
	sqlite3_bind_int64(st, 1, scan_count);
	sqlite3_bind_int64(st, 2, id);
	return step_kept(db, st, err, "recording run progress");
}

int
db_run_get(struct db *db, int64_t id, struct db_run *out, struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, ret = -1;

	if (db_stmt_prep(db, "SELECT " RUN_COLS " FROM runs WHERE id = ?1", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, id);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		ret = run_row(db, st, out, err);
	else if (rc == SQLITE_DONE)
		util_err_set(err, db->path, 0, NULL, "no run %lld", (long long)id);
	else
		db_sql_err(db, err, "reading a run");
	sqlite3_finalize(st);
	return ret;
}

int
db_run_list(struct db *db, int64_t session_id, struct db_run **out, size_t *n,
    struct util_err *err)
{
	sqlite3_stmt *st;
	void *arr;

	*out = NULL;
	*n = 0;
	if (db_stmt_prep(db, session_id > 0 ?
	    "SELECT " RUN_COLS " FROM runs WHERE session_id = ?1 ORDER BY seq" :
	    "SELECT " RUN_COLS " FROM runs ORDER BY id", &st, err))
		return -1;
	if (session_id > 0)
		sqlite3_bind_int64(st, 1, session_id);
	if (collect_rows(db, st, sizeof **out, run_row, "listing runs", &arr, n, err))
		return -1;
	*out = arr;
	return 0;
}

int
db_run_mark_interrupted(struct db *db, int *count, struct util_err *err)
{
	sqlite3_stmt *st = NULL, *up = NULL;
	struct db_event ev;
	char now[DB_TEXT_UTC];
	int outer, rc, ok = 0, cnt = 0;

	if (count)
		*count = 0;
	if (unit_begin(db, &outer, err))
		return -1;
	/* Scans stored: the shortest channel's total, so every channel has them. */
	if (db_stmt_prep(db, "SELECT r.id, r.session_id, (SELECT COALESCE(MIN(s), 0) FROM "
	    "(SELECT SUM(n) AS s FROM blocks b WHERE b.run_id = r.id GROUP BY channel_idx)) "
	    "FROM runs r WHERE r.status = 'open' ORDER BY r.id", &st, err))
		goto out;
	if (db_stmt_prep(db, "UPDATE runs SET status = 'interrupted', ended_utc = ?1, scan_count = ?2 "
	    "WHERE id = ?3", &up, err))
		goto out;
	db_now_utc(now, sizeof now);
	while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
		int64_t rid = sqlite3_column_int64(st, 0);
		int64_t scans = sqlite3_column_int64(st, 2);

		sqlite3_reset(up);
		sqlite3_bind_text(up, 1, now, -1, SQLITE_STATIC);
		sqlite3_bind_int64(up, 2, scans);
		sqlite3_bind_int64(up, 3, rid);
		if (sqlite3_step(up) != SQLITE_DONE) {
			db_sql_err(db, err, "marking a run interrupted");
			goto out;
		}
		memset(&ev, 0, sizeof ev);
		ev.session_id = sqlite3_column_int64(st, 1);
		ev.run_id = rid;
		ev.scan = scans;
		ev.channel_idx = -1;
		snprintf(ev.kind, sizeof ev.kind, "interrupted");
		snprintf(ev.detail, sizeof ev.detail,
		    "run was open when tankd restarted (crash or power loss); %lld scan%s stored",
		    (long long)scans, util_plural_s((long long)scans));
		if (db_event_add(db, &ev, NULL, err))
			goto out;
		cnt++;
	}
	if (rc != SQLITE_DONE) {
		db_sql_err(db, err, "finding open runs");
		goto out;
	}
	ok = 1;
out:
	sqlite3_finalize(st);
	sqlite3_finalize(up);
	if (unit_end(db, outer, ok, err))
		return -1;
	if (count)
		*count = cnt;
	return 0;
}

/* ---- channels ---- */

#define CHANNEL_COLS "run_id, idx, name, quantity, unit, comedi_channel, comedi_range, aref, " \
	"range_min, range_max, range_unit, maxdata, sample_bytes, converter, calib_id, zero_volts"

/*
 * What a channel's sample format must be: db_channel_add stores no other,
 * and channel_row refuses any other as read (a file edited past the
 * schema's CHECK: 3-byte samples; a 2-byte channel of maxdata 131071
 * exported a 1.5 m/s run at -5.006 m/s).  NULL, or the column at fault
 * with why filled.
 */
static const char *
channel_format_why(int64_t sample_bytes, int64_t maxdata, char *why, size_t len)
{
	if (sample_bytes != 2 && sample_bytes != 4) {
		snprintf(why, len, "%lld is neither 2 nor 4", (long long)sample_bytes);
		return "sample_bytes";
	}
	if (maxdata == 0 || (sample_bytes == 2 && maxdata > 0xffff)) {
		snprintf(why, len, "%lld does not fit %lld-byte samples", (long long)maxdata,
		    (long long)sample_bytes);
		return "maxdata";
	}
	return NULL;
}

/*
 * A channel's row, its numbers checked (col_real, col_int): a maxdata
 * outside 1..2^32-1 was cast to 32 bits (1e308 and -1 both read as
 * 4294967295, and the run's speed as about 0: "the carriage did not
 * move").
 */
static int
channel_row(struct db *db, sqlite3_stmt *st, void *dst, struct util_err *err)
{
	struct db_channel *c = dst;
	char what[64], why[96];
	const char *bad;
	int64_t v[6] = { 0 };

	memset(c, 0, sizeof *c);
	if (col_int(db, st, 0, "channels", "a channel row", 0, 1, INT64_MAX, &c->run_id, err))
		return -1;
	snprintf(what, sizeof what, "run id %lld channel", (long long)c->run_id);
	if (col_int(db, st, 1, "channels", what, 0, 0, INT32_MAX, &v[0], err))
		return -1;
	snprintf(what, sizeof what, "run id %lld channel %d", (long long)c->run_id, (int)v[0]);
	db_col_text_get(st, 2, c->name, sizeof c->name);
	db_col_text_get(st, 3, c->quantity, sizeof c->quantity);
	db_col_text_get(st, 4, c->unit, sizeof c->unit);
	db_col_text_get(st, 7, c->aref, sizeof c->aref);
	db_col_text_get(st, 10, c->range_unit, sizeof c->range_unit);
	db_col_text_get(st, 13, c->converter, sizeof c->converter);
	db_col_text_get(st, 14, c->calib_id, sizeof c->calib_id);
	if (col_int(db, st, 5, "channels", what, 0, 0, INT32_MAX, &v[1], err) ||
	    col_int(db, st, 6, "channels", what, 0, 0, INT32_MAX, &v[2], err) ||
	    col_real(db, st, 8, "channels", what, 0, &c->range_min, err) ||
	    col_real(db, st, 9, "channels", what, 0, &c->range_max, err) ||
	    col_int(db, st, 11, "channels", what, 0, 1, UINT32_MAX, &v[3], err) ||
	    col_int(db, st, 12, "channels", what, 0, INT32_MIN, INT32_MAX, &v[4], err) ||
	    col_real(db, st, 15, "channels", what, 1, &c->zero_volts, err))
		return -1;
	/* what db_channel_add refuses (the CHECK, edited past, is the only other guard) */
	if ((bad = channel_format_why(v[4], v[3], why, sizeof why)) != NULL)
		return col_refuse(db, st, strcmp(bad, "sample_bytes") == 0 ? 12 : 11, "channels",
		    what, why, err);
	if (!(c->range_max > c->range_min)) {
		snprintf(why, sizeof why, "%.17g is not above range_min %.17g", c->range_max,
		    c->range_min);
		return col_refuse(db, st, 9, "channels", what, why, err);
	}
	c->idx = (int)v[0];
	c->comedi_channel = (int)v[1];
	c->comedi_range = (int)v[2];
	c->maxdata = (uint32_t)v[3];
	c->sample_bytes = (int)v[4];
	return 0;
}

int
db_channel_add(struct db *db, const struct db_channel *c, struct util_err *err)
{
	sqlite3_stmt *st;
	const char *bad;
	char why[96];

	if (c->run_id == db->fmt_run)
		db->fmt_run = 0;

	if (c->name[0] == '\0')
		return util_err_set(err, db->path, 0, "name", "a channel needs a name");
	if ((bad = channel_format_why(c->sample_bytes, c->maxdata, why, sizeof why)) != NULL)
		return util_err_set(err, db->path, 0, bad, "%s", why);
	if (!(c->range_max > c->range_min))
		return util_err_set(err, db->path, 0, "range", "range_max must exceed range_min");
	if (c->idx < 0)
		return util_err_set(err, db->path, 0, "idx", "must not be negative");
	if (db_stmt_prep(db, "INSERT INTO channels(" CHANNEL_COLS ") VALUES "
	    "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, c->run_id);
	sqlite3_bind_int(st, 2, c->idx);
	sqlite3_bind_text(st, 3, c->name, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 4, c->quantity, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 5, c->unit[0] ? c->unit : "V", -1, SQLITE_TRANSIENT);
	sqlite3_bind_int(st, 6, c->comedi_channel);
	sqlite3_bind_int(st, 7, c->comedi_range);
	sqlite3_bind_text(st, 8, c->aref[0] ? c->aref : "ground", -1, SQLITE_TRANSIENT);
	sqlite3_bind_double(st, 9, c->range_min);
	sqlite3_bind_double(st, 10, c->range_max);
	sqlite3_bind_text(st, 11, c->range_unit[0] ? c->range_unit : "V", -1, SQLITE_TRANSIENT);
	sqlite3_bind_int64(st, 12, c->maxdata);
	sqlite3_bind_int(st, 13, c->sample_bytes);
	sqlite3_bind_text(st, 14, c->converter[0] ? c->converter : "linear", -1, SQLITE_TRANSIENT);
	bind_text_or_null(st, 15, c->calib_id);
	bind_real_or_null(st, 16, c->zero_volts);
	return step_done(db, st, err, "adding a channel");
}

int
db_channel_list(struct db *db, int64_t run_id, struct db_channel **out, size_t *n,
    struct util_err *err)
{
	sqlite3_stmt *st;
	void *arr;

	*out = NULL;
	*n = 0;
	if (db_stmt_prep(db, "SELECT " CHANNEL_COLS " FROM channels WHERE run_id = ?1 ORDER BY idx",
	    &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	if (collect_rows(db, st, sizeof **out, channel_row, "listing channels", &arr, n, err))
		return -1;
	*out = arr;
	return 0;
}

int
db_channel_set_zero(struct db *db, int64_t run_id, int idx, double zero_volts,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (db_stmt_prep(db, "UPDATE channels SET zero_volts = ?1 WHERE run_id = ?2 AND idx = ?3",
	    &st, err))
		return -1;
	bind_real_or_null(st, 1, zero_volts);
	sqlite3_bind_int64(st, 2, run_id);
	sqlite3_bind_int(st, 3, idx);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "setting a channel zero");
	if (sqlite3_changes(db->h) == 0)
		return util_err_set(err, db->path, 0, NULL, "run %lld has no channel %d",
		    (long long)run_id, idx);
	return 0;
}

/* ---- blocks ---- */

/*
 * CRC-32 (IEEE 802.3, the zip/PNG one) of a block's raw bytes: zlib's,
 * which works a word at a time where a table loop goes a byte at a time
 * (the check ran at 15 % of a replay's time that way), and needs no table
 * of our own.  Chaining as zlib's: db_crc32(db_crc32(0, a), b) is the CRC
 * of a then b.
 */
uint32_t
db_crc32(uint32_t crc, const void *buf, size_t n)
{
	const unsigned char *p = buf;

	/* zlib takes lengths as uInt: feed larger buffers in pieces */
	while (n > 0) {
		uInt k = n > 0x40000000u ? 0x40000000u : (uInt)n;

		crc = (uint32_t)crc32((uLong)crc, p, k);
		p += k;
		n -= k;
	}
	return crc;
}

static int
channel_format(struct db *db, int64_t run_id, int idx, int *bytes, uint32_t *maxdata,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int rc, bad = 0;

	if (db_stmt_prep(db, "SELECT sample_bytes, maxdata FROM channels WHERE run_id = ?1 AND idx = ?2",
	    &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_int(st, 2, idx);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW) {
		char what[64];
		int64_t b = 0, m = 0;

		/* the size is checked below, in its own words */
		snprintf(what, sizeof what, "run id %lld channel %d", (long long)run_id, idx);
		bad = col_int(db, st, 0, "channels", what, 0, INT32_MIN, INT32_MAX, &b, err) ||
		    col_int(db, st, 1, "channels", what, 0, 1, UINT32_MAX, &m, err);
		*bytes = (int)b;
		*maxdata = (uint32_t)m;
	}
	sqlite3_finalize(st);
	if (bad)
		return -1;
	if (rc == SQLITE_DONE)
		return util_err_set(err, db->path, 0, NULL, "run %lld has no channel %d",
		    (long long)run_id, idx);
	if (rc != SQLITE_ROW)
		return db_sql_err(db, err, "reading a channel");
	if (*bytes != 2 && *bytes != 4)
		return util_err_set(err, db->path, 0, "sample_bytes",
		    "run %lld channel %d: %d-byte samples", (long long)run_id, idx, *bytes);
	return 0;
}

/*
 * The appender's view of a run's channels: every channel's format read in
 * one query and kept (struct db), so a block costs no lookup.  A channel
 * the cache does not hold (past FMT_MAX, not there, a bad size) goes to
 * channel_format, which words the refusal.
 */
static int
channel_format_kept(struct db *db, int64_t run_id, int idx, int *bytes, uint32_t *maxdata,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int k;

	if (db->fmt_run != run_id) {
		db->fmt_run = 0;
		if (db_stmt_prep(db, "SELECT idx, sample_bytes, maxdata FROM channels WHERE run_id = ?1",
		    &st, err))
			return -1;
		sqlite3_bind_int64(st, 1, run_id);
		memset(db->fmt_bytes, 0, sizeof db->fmt_bytes);
		while (sqlite3_step(st) == SQLITE_ROW) {
			k = sqlite3_column_int(st, 0);
			if (k < 0 || k >= FMT_MAX)
				continue;
			db->fmt_bytes[k] = sqlite3_column_int(st, 1);
			db->fmt_max[k] = (uint32_t)sqlite3_column_int64(st, 2);
		}
		sqlite3_finalize(st);
		db->fmt_run = run_id;
	}
	if (idx >= 0 && idx < FMT_MAX && (db->fmt_bytes[idx] == 2 || db->fmt_bytes[idx] == 4)) {
		*bytes = db->fmt_bytes[idx];
		*maxdata = db->fmt_max[idx];
		return 0;
	}
	return channel_format(db, run_id, idx, bytes, maxdata, err);
}

int
db_block_append(struct db *db, int64_t run_id, int channel_idx, int64_t first_scan,
    const uint32_t *counts, size_t n, struct util_err *err)
{
	return db_block_append_strided(db, run_id, channel_idx, first_scan, counts, 4, 1, n, err);
}

/*
 * n counts of type T, stride apart, into little-endian bytes of OUT each;
 * i < n at the first count above maxdata (that count in bad), else i = n.
 * The loop keeps the largest count instead of testing each against
 * maxdata and leaving at the first above it: a branch out of the loop at
 * every count cost the writer about as much as the copy itself; the
 * rare block with a count above maxdata is gone over again to find it.
 */
#define PACK(T, OUT)								\
	do {									\
		const T *in_ = counts;						\
		uint32_t top_ = 0;						\
		for (i = 0; i < n; i++) {					\
			uint32_t v_ = in_[i * stride];				\
			top_ = v_ > top_ ? v_ : top_;				\
			raw[i * (OUT)] = (unsigned char)(v_ & 0xff);		\
			raw[i * (OUT) + 1] = (unsigned char)((v_ >> 8) & 0xff);	\
			if ((OUT) == 4) {					\
				raw[i * (OUT) + 2] = (unsigned char)((v_ >> 16) & 0xff); \
				raw[i * (OUT) + 3] = (unsigned char)((v_ >> 24) & 0xff); \
			}							\
		}								\
		if (top_ > maxdata)						\
			for (i = 0; i < n; i++)					\
				if ((bad = in_[i * stride]) > maxdata)		\
					break;					\
	} while (0)

int
db_block_append_strided(struct db *db, int64_t run_id, int channel_idx, int64_t first_scan,
    const void *counts, int count_bytes, size_t stride, size_t n, struct util_err *err)
{
	sqlite3_stmt *st;
	unsigned char *raw;
	uint32_t maxdata, bad = 0;
	size_t i, len;
	int bytes;

	if (n == 0)
		return util_err_set(err, db->path, 0, NULL, "empty block");
	if (first_scan < 0)
		return util_err_set(err, db->path, 0, "first_scan", "must not be negative");
	if (n > (size_t)INT32_MAX / 4)
		return util_err_set(err, db->path, 0, NULL, "block too large");
	if ((count_bytes != 2 && count_bytes != 4) || stride == 0)
		return util_err_set(err, db->path, 0, NULL, "bad count layout");
	if (channel_format_kept(db, run_id, channel_idx, &bytes, &maxdata, err))
		return -1;
	len = n * (size_t)bytes;
	if (len > db->pack_cap) {
		if ((raw = realloc(db->pack, len)) == NULL)
			return util_err_set(err, db->path, 0, NULL, "out of memory");
		db->pack = raw;
		db->pack_cap = len;
	}
	raw = db->pack;
	if (count_bytes == 2 && bytes == 2)
		PACK(uint16_t, 2);
	else if (count_bytes == 2)
		PACK(uint16_t, 4);
	else if (bytes == 2)
		PACK(uint32_t, 2);
	else
		PACK(uint32_t, 4);
	if (i < n)
		return util_err_set(err, db->path, 0, NULL,
		    "run %lld channel %d scan %lld: count %lu above maxdata %lu",
		    (long long)run_id, channel_idx, (long long)(first_scan + (int64_t)i),
		    (unsigned long)bad, (unsigned long)maxdata);
	if (prep_kept(db, "INSERT INTO blocks(run_id, channel_idx, first_scan, n, raw, crc32) "
	    "VALUES (?1, ?2, ?3, ?4, ?5, ?6)", &db->st_block, err))
		return -1;
	st = db->st_block;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_int(st, 2, channel_idx);
	sqlite3_bind_int64(st, 3, first_scan);
	sqlite3_bind_int64(st, 4, (int64_t)n);
	/* SQLite copies the blob into its pages during the step */
	sqlite3_bind_blob(st, 5, raw, (int)len, SQLITE_STATIC);
	sqlite3_bind_int64(st, 6, db_crc32(0, raw, len));
	return step_kept(db, st, err, "storing a block");
}
#undef PACK

int
db_blockit_open(struct db *db, int64_t run_id, int channel_idx, struct db_blockit **it,
    struct util_err *err)
{
	struct db_blockit *b;

	*it = NULL;
	if ((b = calloc(1, sizeof *b)) == NULL)
		return util_err_set(err, db->path, 0, NULL, "out of memory");
	b->db = db;
	b->run_id = run_id;
	b->channel_idx = channel_idx;
	if (channel_format(db, run_id, channel_idx, &b->sample_bytes, &b->maxdata, err))
		goto fail;
	if (db_stmt_prep(db, "SELECT first_scan, n, raw, crc32 FROM blocks WHERE run_id = ?1 AND "
	    "channel_idx = ?2 ORDER BY first_scan", &b->st, err))
		goto fail;
	sqlite3_bind_int64(b->st, 1, run_id);
	sqlite3_bind_int(b->st, 2, channel_idx);
	*it = b;
	return 0;
fail:
	free(b);
	return -1;
}

/*
 * The next block's row, checked: its length against n and the sample
 * size, its CRC.  1 with *first_scan, *n and the raw bytes in *raw, 0 at
 * the end, -1 naming what is wrong.
 */
static int
blockit_row(struct db_blockit *it, int64_t *first_scan, const unsigned char **raw_out,
    size_t *n, struct util_err *err)
{
	const unsigned char *raw;
	int64_t fs, cnt;
	uint32_t crc;
	size_t len, bytes = (size_t)it->sample_bytes;
	int rc;

	rc = sqlite3_step(it->st);
	if (rc == SQLITE_DONE)
		return 0;
	if (rc != SQLITE_ROW)
		return db_sql_err(it->db, err, "reading blocks");
	fs = sqlite3_column_int64(it->st, 0);
	cnt = sqlite3_column_int64(it->st, 1);
	raw = sqlite3_column_blob(it->st, 2);
	len = (size_t)sqlite3_column_bytes(it->st, 2);
	crc = (uint32_t)sqlite3_column_int64(it->st, 3);
	/* n is checked against the blob before it is multiplied: a crafted n can wrap. */
	if (cnt <= 0 || raw == NULL || (uint64_t)cnt > len / bytes || len != (size_t)cnt * bytes)
		return util_err_set(err, it->db->path, 0, NULL,
		    "run %lld channel %d block at scan %lld: %zu bytes for %lld samples of %zu bytes",
		    (long long)it->run_id, it->channel_idx, (long long)fs, len, (long long)cnt,
		    bytes);
	if (db_crc32(0, raw, len) != crc)
		return util_err_set(err, it->db->path, 0, NULL,
		    "run %lld channel %d block at scan %lld: CRC mismatch (stored %08lx, data %08lx); "
		    "the file is damaged", (long long)it->run_id, it->channel_idx, (long long)fs,
		    (unsigned long)crc, (unsigned long)db_crc32(0, raw, len));
	*first_scan = fs;
	*n = (size_t)cnt;
	*raw_out = raw;
	return 1;
}

int
db_blockit_check_next(struct db_blockit *it, int64_t *first_scan, size_t *n, struct util_err *err)
{
	const unsigned char *raw = NULL;

	return blockit_row(it, first_scan, &raw, n, err);
}

int
db_blockit_next_raw(struct db_blockit *it, int64_t *first_scan, const unsigned char **raw,
    int *sample_bytes, size_t *n, struct util_err *err)
{
	*sample_bytes = it->sample_bytes;
	return blockit_row(it, first_scan, raw, n, err);
}

int
db_blockit_next(struct db_blockit *it, int64_t *first_scan, const uint32_t **counts,
    size_t *n, struct util_err *err)
{
	const unsigned char *raw = NULL;
	size_t i, cnt = 0, bytes = (size_t)it->sample_bytes;
	int rc;

	if ((rc = blockit_row(it, first_scan, &raw, &cnt, err)) != 1)
		return rc;
	if (cnt > it->cap) {
		uint32_t *nb = realloc(it->buf, cnt * sizeof *nb);
		if (nb == NULL)
			return util_err_set(err, it->db->path, 0, NULL, "out of memory");
		it->buf = nb;
		it->cap = cnt;
	}
	for (i = 0; i < cnt; i++)
		it->buf[i] = db_count_le(raw + i * bytes, (int)bytes);
	*n = cnt;
	*counts = it->buf;
	return 1;
}

void
db_blockit_close(struct db_blockit *it)
{
	if (it == NULL)
		return;
	sqlite3_finalize(it->st);
	free(it->buf);
	free(it);
}

int
db_channel_read(struct db *db, int64_t run_id, int channel_idx, int gaps_ok,
    uint32_t **counts, size_t *n, int64_t *first_scan, struct util_err *err)
{
	struct db_blockit *it = NULL;
	const uint32_t *blk;
	uint32_t *arr = NULL, *na;
	size_t cnt = 0, cap = 0, bn;
	int64_t fs, next = -1, first = 0;
	int rc, ret = -1;

	*counts = NULL;
	*n = 0;
	if (first_scan)
		*first_scan = 0;
	if (db_blockit_open(db, run_id, channel_idx, &it, err))
		return -1;
	while ((rc = db_blockit_next(it, &fs, &blk, &bn, err)) == 1) {
		if (next < 0)
			first = fs;
		else if (fs < next) {
			util_err_set(err, db->path, 0, NULL,
			    "run %lld channel %d: blocks overlap at scan %lld",
			    (long long)run_id, channel_idx, (long long)fs);
			goto out;
		} else if (fs > next && !gaps_ok) {
			util_err_set(err, db->path, 0, NULL,
			    "run %lld channel %d: scans %lld..%lld are missing (see the run's events)",
			    (long long)run_id, channel_idx, (long long)next, (long long)fs - 1);
			goto out;
		}
		if (cnt + bn > cap) {
			size_t nc = cap ? cap : 4096;
			while (nc < cnt + bn)
				nc *= 2;
			if ((na = realloc(arr, nc * sizeof *na)) == NULL) {
				util_err_set(err, db->path, 0, NULL, "out of memory");
				goto out;
			}
			arr = na;
			cap = nc;
		}
		memcpy(arr + cnt, blk, bn * sizeof *blk);
		cnt += bn;
		next = fs + (int64_t)bn;
	}
	if (rc < 0)
		goto out;
	*counts = arr;
	*n = cnt;
	if (first_scan)
		*first_scan = first;
	arr = NULL;
	ret = 0;
out:
	free(arr);
	db_blockit_close(it);
	return ret;
}

int
db_channel_scan_count(struct db *db, int64_t run_id, int channel_idx, int64_t *n,
    struct util_err *err)
{
	sqlite3_stmt *st;
	int rc;

	if (db_stmt_prep(db, "SELECT COALESCE(SUM(n), 0) FROM blocks WHERE run_id = ?1 AND "
	    "channel_idx = ?2", &st, err))
		return -1;
	sqlite3_bind_int64(st, 1, run_id);
	sqlite3_bind_int(st, 2, channel_idx);
	rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		*n = sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	if (rc != SQLITE_ROW)
		return db_sql_err(db, err, "counting scans");
	return 0;
}

/* ---- events ---- */

static int
event_row(struct db *db, sqlite3_stmt *st, void *dst, struct util_err *err)
{
	struct db_event *e = dst;
	memset(e, 0, sizeof *e);
	e->id = sqlite3_column_int64(st, 0);
	e->session_id = sqlite3_column_int64(st, 1);
	e->run_id = sqlite3_column_int64(st, 2);
	db_col_text_get(st, 3, e->t_utc, sizeof e->t_utc);
	e->scan = sqlite3_column_type(st, 4) == SQLITE_NULL ? -1 : sqlite3_column_int64(st, 4);
	e->channel_idx = sqlite3_column_type(st, 5) == SQLITE_NULL ? -1 :
	    sqlite3_column_int(st, 5);
	db_col_text_get(st, 6, e->kind, sizeof e->kind);
	db_col_text_get(st, 7, e->detail, sizeof e->detail);
	(void)db;
	(void)err;
	return 0;
}

int
db_event_add(struct db *db, const struct db_event *e, int64_t *id, struct util_err *err)
{
	sqlite3_stmt *st;
	char now[DB_TEXT_UTC];
	int rc;

	if (e->kind[0] == '\0')
		return util_err_set(err, db->path, 0, "kind", "an event needs a kind");
	if (check_len(db, err, "detail", e->detail, sizeof e->detail))
		return -1;
	/* An event of a run belongs to the run's session too. */
	if (db_stmt_prep(db, "INSERT INTO events(session_id, run_id, t_utc, scan, channel_idx, kind, "
	    "detail) VALUES (COALESCE(?1, (SELECT session_id FROM runs WHERE id = ?2)), ?2, ?3, "
	    "?4, ?5, ?6, ?7)", &st, err))
		return -1;
	bind_id_or_null(st, 1, e->session_id);
	bind_id_or_null(st, 2, e->run_id);
	sqlite3_bind_text(st, 3, e->t_utc[0] ? e->t_utc : db_now_utc(now, sizeof now), -1,
	    SQLITE_TRANSIENT);
	if (e->scan >= 0)
		sqlite3_bind_int64(st, 4, e->scan);
	else
		sqlite3_bind_null(st, 4);
	if (e->channel_idx >= 0)
		sqlite3_bind_int(st, 5, e->channel_idx);
	else
		sqlite3_bind_null(st, 5);
	sqlite3_bind_text(st, 6, e->kind, -1, SQLITE_TRANSIENT);
	sqlite3_bind_text(st, 7, e->detail, -1, SQLITE_TRANSIENT);
	rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return db_sql_err(db, err, "adding an event");
	if (id)
		*id = sqlite3_last_insert_rowid(db->h);
	return 0;
}

int
db_event_note(struct db *db, int64_t session_id, int64_t run_id, const char *kind,
    const char *detail, struct util_err *err)
{
	struct db_event e;

	memset(&e, 0, sizeof e);
	e.session_id = session_id;
	e.run_id = run_id;
	e.scan = -1;
	e.channel_idx = -1;
	if (check_len(db, err, "kind", kind, sizeof e.kind) ||
	    check_len(db, err, "detail", detail, sizeof e.detail))
		return -1;
	snprintf(e.kind, sizeof e.kind, "%s", kind);
	snprintf(e.detail, sizeof e.detail, "%s", detail ? detail : "");
	return db_event_add(db, &e, NULL, err);
}

int
db_event_list(struct db *db, int64_t session_id, int64_t run_id, struct db_event **out,
    size_t *n, struct util_err *err)
{
	static const char cols[] = "SELECT id, session_id, run_id, t_utc, scan, channel_idx, "
	    "kind, detail FROM events ";
	char sql[512];
	sqlite3_stmt *st;
	void *arr;

	*out = NULL;
	*n = 0;
	if (run_id > 0)
		snprintf(sql, sizeof sql, "%sWHERE run_id = ?1 ORDER BY id", cols);
	else if (session_id > 0)
		snprintf(sql, sizeof sql, "%sWHERE session_id = ?1 OR run_id IN "
		    "(SELECT id FROM runs WHERE session_id = ?1) ORDER BY id", cols);
	else
		snprintf(sql, sizeof sql, "%sORDER BY id", cols);
	if (db_stmt_prep(db, sql, &st, err))
		return -1;
	if (run_id > 0)
		sqlite3_bind_int64(st, 1, run_id);
	else if (session_id > 0)
		sqlite3_bind_int64(st, 1, session_id);
	if (collect_rows(db, st, sizeof **out, event_row, "listing events", &arr, n, err))
		return -1;
	*out = arr;
	return 0;
}
