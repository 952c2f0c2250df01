/*
 * db_internal.h - for the other files of db/ only (db_calib.c, db_reduce.c
 * and the core): the SQLite connection behind a struct db, and the error
 * helper the core uses, so every file of the module reports SQL failures
 * the same way.  Nothing outside db/ includes this.
 */
#ifndef TOWTANK_DB_INTERNAL_H
#define TOWTANK_DB_INTERNAL_H

#include <sqlite3.h>

#include "db/db.h"

struct util_err;

/* The connection (owned by the struct db; never closed by the caller). */
sqlite3 *db_sqlite(struct db *db);

/*
 * Fill err with "DBFILE: what: sqlite's message" for the connection's last
 * error and return -1 (for tail calls).
 */
int db_sql_err(struct db *db, struct util_err *err, const char *what);

/*
 * Prepare sql into *st: 0, or -1 with *st NULL and err "DBFILE: preparing
 * a statement: sqlite's message".
 */
int db_stmt_prep(struct db *db, const char *sql, sqlite3_stmt **st, struct util_err *err);

/* Now as the database stores a time (util_utc_iso) into buf; returns buf. */
const char *db_now_utc(char *buf, size_t len);

/*
 * A column of the row st is on: text copied into buf (cut to len, "" for
 * NULL); a real, NaN for NULL.  The one reading of a stored field for the
 * core, db_calib.c and db_reduce.c.
 */
void db_col_text_get(sqlite3_stmt *st, int i, char *buf, size_t len);
double db_col_real_get(sqlite3_stmt *st, int i);

/*
 * Grow the malloc'd array *arr of *n rows of size bytes (room for *cap) by
 * one: returns the new row, zeroed, with *n counted up, or NULL (out of
 * memory; the array and counts as they were).  The caller frees *arr.
 */
void *db_row_grow(void **arr, size_t *n, size_t *cap, size_t size);

#endif
