/*
 * db.h - the towtank database: the only module that speaks SQL.
 *
 * One struct db is one SQLite connection, opened with the settings the
 * acquisition reference measured as safe (WAL, synchronous=FULL, a busy
 * timeout, foreign keys) and migrated to the schema in schema.c by PRAGMA
 * user_version.  A handle is used by one thread at a time; tankd's writer
 * thread owns its own handle, and readers (tank runs, export, reduce,
 * report) open their own.
 *
 * Rows are plain structs with fixed-size text fields, so a caller owns
 * every row it gets and frees list arrays with free().  A call taking a
 * plain string refuses text that would not fit the field it is read back
 * into (naming the field), so nothing is truncated on the way in or out.  Real columns that are NULL in SQL read
 * as NAN; integer ids that are NULL read as 0 (ids start at 1).
 *
 * Every call returns 0 on success and -1 with err filled on failure
 * (err may be NULL).  Errors name the database file and what was refused.
 * Calls that change data are atomic: each is one statement or one
 * transaction, or runs inside the caller's db_begin()/db_commit().
 *
 * Samples are blocks of raw counts (see schema.c): db_block_append packs
 * counts little-endian in the channel's sample size and stores a CRC-32 of
 * the bytes; every read verifies the CRC and refuses a damaged block.
 */
#ifndef TOWTANK_DB_H
#define TOWTANK_DB_H

#include <stddef.h>
#include <stdint.h>

struct util_err;
struct db;

#define DB_TEXT_SHORT 64	/* names, ids, units, kinds */
#define DB_TEXT_UTC 32		/* ISO-8601 UTC */
#define DB_TEXT_NOTE 1024	/* operator notes, event details, timing */
#define DB_TEXT_CONV 512	/* converter text (softcal polynomials) */

/* db_open flags */
/*
 * Page size of the databases db_open creates: SQLite's usual 4096, set
 * explicitly so that it is a decision, measured both ways (make bench).
 * 32 KiB pages store the 16 ch x 50 kHz recording's blocks of 14 kB
 * without overflow chains and SQLite takes the same bytes about 1.4x as
 * fast; but the common case is a few channels at 1 kHz, where a commit
 * appends little and rewrites whole pages (the blocks table's last leaf,
 * an index leaf per channel, the run's row): replaying the 30-run session
 * wrote 235 MB to the log with 32 KiB pages against 64 MB with 4 KiB, and
 * took 1.2x as long.  Files made with another page size keep it.
 */
#define DB_PAGE_BYTES 4096

/*
 * PRAGMA application_id of a towtank database ("TwTk"), set when db_open
 * creates the tables or migrates them.  A file made before it (0) is
 * known by its meta table, whose created_by is "towtank ...".  Any other
 * SQLite file is refused before anything is written to it: migration 1
 * failed on a foreign file's own "meta" table, and a foreign file with no
 * such clash had towtank's tables added to it.
 */
#define DB_APPLICATION_ID 1417106539	/* 0x5477546b */

/*
 * The WAL is cut back to this size when a checkpoint lets it start over
 * (PRAGMA journal_size_limit): behind a long reader (tank report, a
 * sqlite3 session) it grows without bound and, unlimited, kept its
 * largest size until the last connection closed.  4 MiB is one cycle of
 * SQLite's automatic checkpoint (1000 frames of 4096 + 24 bytes, plus the
 * 32-byte header: 4,120,032 bytes), so a log that never had a long reader
 * behind it is not shortened and grown again each cycle.
 */
#define DB_WAL_LIMIT_BYTES 4194304	/* 4 MiB */

#define DB_OPEN_CREATE 0x1	/* create the file when missing */
#define DB_OPEN_READONLY 0x2	/* no writes; no migration (refused if out of date); no -wal, -shm left */
/*
 * An appending writer (tankd's): the connection's page cache is capped at
 * DB_APPENDER_CACHE_KIB (SQLite's default is 2000 KiB) before its first
 * page is read, because SQLite sizes its first bulk allocation of cache
 * pages by the cap then in force (20 pages: 86 kB at 4 KiB pages, 660 kB
 * at 32 KiB, had the cap come after).  Its blocks are not read again, so a small cache
 * costs it nothing and keeps the daemon's memory down.
 */
#define DB_OPEN_APPENDER 0x4
#define DB_APPENDER_CACHE_KIB 256

/*
 * Open (and with DB_OPEN_CREATE create) the database at path and bring its
 * schema up to date.  A database whose user_version is newer than this
 * program's schema is refused with a message saying so, and so is an
 * SQLite file that is not a towtank database (DB_APPLICATION_ID).  busy_ms is the
 * busy timeout (0 picks the default of 5000 ms).  *out is the caller's,
 * closed with db_close().
 */
int db_open(const char *path, int flags, int busy_ms, struct db **out, struct util_err *err);
void db_close(struct db *db);
const char *db_path(const struct db *db);
/* The schema version this program writes, and the one found in the file. */
int db_schema_version(void);
int db_file_version(struct db *db);

/* Explicit transactions (BEGIN IMMEDIATE: the writer takes the lock up front). */
int db_begin(struct db *db, struct util_err *err);
/*
 * A read transaction (BEGIN DEFERRED, no lock taken up front): every read
 * until db_commit or db_rollback sees the one snapshot the first read
 * finds (WAL), however a writer commits meanwhile.
 */
int db_begin_read(struct db *db, struct util_err *err);
int db_commit(struct db *db, struct util_err *err);
void db_rollback(struct db *db);
/* PRAGMA integrity_check: 0 when "ok", else -1 with the first complaint. */
int db_integrity_check(struct db *db, struct util_err *err);
/*
 * Whether the file this connection has open is no longer at its path
 * (deleted, or another file put in its place): 1 if so, 0 if not, -1 on
 * error.  SQLite goes on writing into such a file, which nobody will read.
 */
int db_file_moved(struct db *db, struct util_err *err);
/*
 * Copy every commit the WAL holds into the file and start the WAL over
 * (PRAGMA wal_checkpoint(TRUNCATE)), for a writer about to close: where
 * another connection has the file open (a tank runs or report, a sqlite3
 * session), this one is not the last to close, so SQLite's own checkpoint
 * at the last close does not run and the last commits stayed in the -wal
 * (a copy of the file alone lacked them).  It waits a busy timeout for
 * another writer and for readers to leave their read transactions.  A
 * reader whose snapshot is older than the last commit keeps the commits
 * after it out of the file: what is copied then are only the pages no
 * later commit changed, so the file alone is no database until the -wal
 * is folded in.  *frames_left is the log's frames not in the file (0: the
 * file holds every commit, whether or not the WAL could start over), -1
 * when the checkpoint could not run at all (another one running); returns
 * -1 with err on an error of the storage.
 */
int db_checkpoint(struct db *db, int *frames_left, struct util_err *err);
/*
 * Whether the call that last failed on this connection failed because
 * another connection held the lock past the busy timeout (SQLITE_BUSY):
 * a wait that may be tried again, not a failure of the storage.
 */
int db_locked(struct db *db);

/* ---- meta: small key/value facts about the file ---- */
int db_meta_set(struct db *db, const char *key, const char *value, struct util_err *err);
/* 0 and value copied, 1 when absent, -1 on error. */
int db_meta_get(struct db *db, const char *key, char *value, size_t len, struct util_err *err);

/* ---- sessions ---- */
struct db_session {
	int64_t id;
	char created_utc[DB_TEXT_UTC];
	char tank[DB_TEXT_SHORT];
	char model[DB_TEXT_SHORT];
	char operator_name[DB_TEXT_SHORT];
	char water_kind[8];		/* "fresh" or "sea" ("" means fresh on insert) */
	double water_temperature_c;	/* NAN: not measured */
	double scale;			/* model scale; NAN: unknown */
	char software_version[DB_TEXT_SHORT];	/* "" means this program's on insert */
	char note[DB_TEXT_NOTE];
};

/*
 * Insert s (id and an empty created_utc are filled in: now); *id gets the
 * new id.  s is not modified.
 */
int db_session_create(struct db *db, const struct db_session *s, int64_t *id, struct util_err *err);
int db_session_get(struct db *db, int64_t id, struct db_session *out, struct util_err *err);
/* All sessions, oldest first.  *out is malloc'd (caller frees; NULL when *n is 0). */
int db_session_list(struct db *db, struct db_session **out, size_t *n, struct util_err *err);
/* The newest session's id, 0 when there is none. */
int db_session_last(struct db *db, int64_t *id, struct util_err *err);
/* Session session_id's highest run number, 0 when it has none (db_run_open numbers the next past it). */
int db_run_last_seq(struct db *db, int64_t session_id, int *seq, struct util_err *err);
/* The highest run id in the database, 0 when it has no run (db_run_open's next id is one past it). */
int db_run_last_id(struct db *db, int64_t *id, struct util_err *err);
/* The vehicle description (INI text) a session tests; NULL text clears it. */
int db_session_set_vehicle(struct db *db, int64_t id, const char *ini_text, struct util_err *err);
/* malloc'd copy of it (caller frees); *text NULL when none is stored. */
int db_session_vehicle(struct db *db, int64_t id, char **text, struct util_err *err);
/*
 * A calib_history row copied from another file (tank replay): run_id is
 * this file's; old_id, new_id "" or NULL for none; applied_utc as recorded.
 * (tank calib apply writes its own rows, see db_calib.h.)
 */
int db_calib_history_add(struct db *db, int64_t run_id, int channel_idx, const char *old_id,
    const char *new_id, const char *applied_utc, struct util_err *err);

/* ---- calibrations: every record a run used, copied in full ---- */
struct db_calibration {
	char id[DB_TEXT_SHORT];
	char instrument[DB_TEXT_SHORT];
	char quantity[DB_TEXT_SHORT];
	char unit[DB_TEXT_SHORT];
	char created_utc[DB_TEXT_UTC];
};

/*
 * Store a calibration record.  Records are immutable: putting an id that
 * is already stored with the same text is a no-op; with different text it
 * is refused (a changed calibration needs a new id).
 */
int db_calibration_put(struct db *db, const struct db_calibration *c, const char *record,
    struct util_err *err);
/* 0 and filled, 1 when there is no such id, -1 on error. */
int db_calibration_get(struct db *db, const char *id, struct db_calibration *out,
    struct util_err *err);
/* malloc'd text of the record (caller frees). */
int db_calibration_record(struct db *db, const char *id, char **record, struct util_err *err);
int db_calibration_list(struct db *db, struct db_calibration **out, size_t *n,
    struct util_err *err);
/* A calibration history row on its way to another file, with the records its ids name. */
struct db_calib_hist_copy {
	int channel_idx;
	char old_id[DB_TEXT_SHORT];	/* "" none */
	char new_id[DB_TEXT_SHORT];
	char applied_utc[DB_TEXT_UTC];
	struct db_calibration rec[2];	/* stored with the row (db_calibration_put) */
	const char *rec_text[2];
	int nrec;
};

/* ---- runs ---- */
#define DB_RUN_OPEN "open"
#define DB_RUN_OK "ok"
#define DB_RUN_ABORTED "aborted"
#define DB_RUN_INTERRUPTED "interrupted"
#define DB_RUN_OVERRUN "overrun"
#define DB_RUN_DISK_FULL "disk_full"

struct db_run {
	int64_t id;
	int64_t session_id;
	int seq;			/* run number in the session; 0 on open: next free */
	char kind[8];			/* "run" or "zero" ("" means run on open) */
	int64_t zero_run_id;		/* 0: none */
	double nominal_speed_mps;	/* NAN: none (zero records) */
	double measured_speed_mps;	/* NAN until known */
	char started_utc[DB_TEXT_UTC];	/* "" on open: now */
	char ended_utc[DB_TEXT_UTC];	/* "" while open */
	char status[16];		/* DB_RUN_* */
	char source[DB_TEXT_SHORT];	/* "sim", "comedi /dev/comedi0", "replay FILE" */
	int64_t scan_period_ns;		/* as the board accepted it, > 0 */
	int64_t convert_period_ns;	/* 0: unknown */
	char timing[DB_TEXT_NOTE];	/* the accepted command, as text */
	int64_t scan_count;		/* scans committed */
	double wait_s;			/* calm-water wait before the run; NAN: unknown */
	char note[DB_TEXT_NOTE];
};

/*
 * Open a run: r supplies session_id, kind, zero_run_id, nominal speed,
 * source, timing, wait and note; seq 0 takes the next number of the
 * session.  Status is "open" and scan_count 0 whatever r says.  *id gets
 * the new run's id, *seq (may be NULL) its number.
 */
int db_run_open(struct db *db, const struct db_run *r, int64_t *id, int *seq, struct util_err *err);
/*
 * Close an open run with a final status (not "open"), its committed scan
 * count and measured speed (NAN: unknown); ended_utc is now.  Closing a
 * run that is not open is refused.
 */
int db_run_close(struct db *db, int64_t id, const char *status, int64_t scan_count,
    double measured_speed_mps, struct util_err *err);
/* The same with ended_utc given (a copy keeps the recorded time; NULL or "": now). */
int db_run_close_at(struct db *db, int64_t id, const char *status, int64_t scan_count,
    double measured_speed_mps, const char *ended_utc, struct util_err *err);
/* Record progress while the run is open (tankd does it with every commit). */
int db_run_set_scan_count(struct db *db, int64_t id, int64_t scan_count, struct util_err *err);
/* Flag a run (for example "overrun") without closing it; the close keeps the flag. */
int db_run_flag(struct db *db, int64_t id, const char *status, struct util_err *err);
int db_run_get(struct db *db, int64_t id, struct db_run *out, struct util_err *err);
/* Runs of a session by seq (session_id 0: every run by id).  *out malloc'd. */
int db_run_list(struct db *db, int64_t session_id, struct db_run **out, size_t *n,
    struct util_err *err);
/*
 * Crash recovery: every run still "open" becomes "interrupted" (ended_utc
 * now, scan_count = the scans actually stored) with an "interrupted"
 * event.  *count (may be NULL) gets how many.  Committed blocks are not
 * touched.
 */
int db_run_mark_interrupted(struct db *db, int *count, struct util_err *err);

/* ---- channels of a run ---- */
struct db_channel {
	int64_t run_id;
	int idx;			/* position in the scan, 0.. */
	char name[DB_TEXT_SHORT];
	char quantity[DB_TEXT_SHORT];	/* speed, drag, trim, heave, temperature, ... */
	char unit[DB_TEXT_SHORT];	/* engineering unit after calibration ("V" without) */
	int comedi_channel;
	int comedi_range;
	char aref[16];			/* ground, common, diff, other */
	double range_min, range_max;	/* physical range of the board */
	char range_unit[8];		/* "V" */
	uint32_t maxdata;
	int sample_bytes;		/* 2 or 4 */
	char converter[DB_TEXT_CONV];	/* "linear" or "poly:..." (calib_conv_format) */
	char calib_id[DB_TEXT_SHORT];	/* "": none, values stay in volts */
	double zero_volts;		/* NAN: no zero applied */
};

int db_channel_add(struct db *db, const struct db_channel *c, struct util_err *err);
/* Channels of a run by idx.  *out malloc'd (caller frees). */
int db_channel_list(struct db *db, int64_t run_id, struct db_channel **out, size_t *n,
    struct util_err *err);
int db_channel_set_zero(struct db *db, int64_t run_id, int idx, double zero_volts,
    struct util_err *err);

/* ---- sample blocks ---- */

/* CRC-32 (IEEE 802.3, as zlib's crc32) of n bytes, continuing from crc (0 to start). */
uint32_t db_crc32(uint32_t crc, const void *buf, size_t n);

/*
 * Append n raw counts of one channel starting at scan first_scan.  The
 * channel's sample size (2 or 4 bytes) comes from its channels row; a
 * count that does not fit it is refused.  counts is not kept.
 */
int db_block_append(struct db *db, int64_t run_id, int channel_idx, int64_t first_scan,
    const uint32_t *counts, size_t n, struct util_err *err);
/*
 * The same from n counts of count_bytes each (2: uint16_t, 4: uint32_t)
 * stride counts apart: stride 1 is an array, stride nch one channel of
 * interleaved scans (the writer's block buffer, stored without a copy).
 */
int db_block_append_strided(struct db *db, int64_t run_id, int channel_idx, int64_t first_scan,
    const void *counts, int count_bytes, size_t stride, size_t n, struct util_err *err);

/* Block iterator over one run-channel in scan order; each block's CRC is verified. */
struct db_blockit;
int db_blockit_open(struct db *db, int64_t run_id, int channel_idx, struct db_blockit **it,
    struct util_err *err);
/*
 * Next block: 1 with *first_scan, *n and *counts (valid until the next
 * call or close, owned by the iterator), 0 at the end, -1 on error (a CRC
 * mismatch or a malformed block, named by run, channel and scan).
 */
int db_blockit_next(struct db_blockit *it, int64_t *first_scan, const uint32_t **counts,
    size_t *n, struct util_err *err);
/*
 * The same checks (length, CRC) without decoding the counts: for a pass
 * that only verifies a recording (tank replay's, before it writes).
 */
int db_blockit_check_next(struct db_blockit *it, int64_t *first_scan, size_t *n,
    struct util_err *err);
/*
 * One stored count of a block: little-endian, bytes 2 or 4 (the blocks'
 * on-disk layout, whatever the host's byte order).  Inline so that a loop
 * over one width, called with the width as a constant, has no branch.
 */
static inline uint32_t
db_count_le(const unsigned char *p, int bytes)
{
	uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8;

	if (bytes == 4)
		v |= (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
	return v;
}
/*
 * The same checks, and the block as stored: *raw holds *n little-endian
 * counts of *sample_bytes (2 or 4) each, valid until the next call or
 * close.  For a reader that lays the counts out its own way (tank
 * replay's scans), which decoding into the iterator's array first made a
 * second pass over every count.
 */
int db_blockit_next_raw(struct db_blockit *it, int64_t *first_scan, const unsigned char **raw,
    int *sample_bytes, size_t *n, struct util_err *err);
void db_blockit_close(struct db_blockit *it);

/*
 * Every raw count of a run-channel, in scan order, into a malloc'd array
 * (caller frees) of *n counts; *first_scan gets the first block's scan.
 * Refused when blocks overlap; a gap (scans lost to an overrun) is refused
 * unless gaps_ok, in which case *n counts only what is stored.
 */
int db_channel_read(struct db *db, int64_t run_id, int channel_idx, int gaps_ok,
    uint32_t **counts, size_t *n, int64_t *first_scan, struct util_err *err);
/* Scans stored for a run-channel (sum of block lengths). */
int db_channel_scan_count(struct db *db, int64_t run_id, int channel_idx, int64_t *n,
    struct util_err *err);

/* ---- events ---- */
struct db_event {
	int64_t id;
	int64_t session_id;		/* 0: none */
	int64_t run_id;			/* 0: none */
	char t_utc[DB_TEXT_UTC];	/* "" on add: now */
	int64_t scan;			/* -1: not known */
	int channel_idx;		/* -1: not one channel */
	char kind[DB_TEXT_SHORT];	/* overrun clip silence restart note start stop interrupted ... */
	char detail[DB_TEXT_NOTE];
};

/* Add an event (e->id ignored); *id (may be NULL) gets its id. */
int db_event_add(struct db *db, const struct db_event *e, int64_t *id, struct util_err *err);
/* Shorthand for the common case: no scan, no channel, t now. */
int db_event_note(struct db *db, int64_t session_id, int64_t run_id, const char *kind,
    const char *detail, struct util_err *err);
/*
 * Events by id: of a run (run_id > 0), else of a session (session_id > 0,
 * its runs' events included), else all.  *out malloc'd (caller frees).
 */
int db_event_list(struct db *db, int64_t session_id, int64_t run_id, struct db_event **out,
    size_t *n, struct util_err *err);

#endif
