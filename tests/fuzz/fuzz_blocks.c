/*
 * fuzz_blocks.c - libFuzzer harness for the decoding of stored sample
 * blocks (db/db.c: db_blockit_next, db_channel_read, db_channel_scan_count),
 * the path every recorded session takes back out of SQLite: tank export,
 * tank replay, the replay source and the reduction.  A database file is
 * user input too (it is mailed between labs, and a disk can damage it), so
 * its block rows are fuzzed here as if written by anyone.
 *
 * One database is made once per process (a run with a 2-byte and a 4-byte
 * channel, through the db API); each input replaces the run's block rows
 * (through a second, raw SQLite connection, since the db API only writes
 * well-formed blocks) and reads them back.  The input is a list of blocks:
 *     channel(1) first_scan(8) n(8) crc_mode(1) len(2) raw(len)
 * little-endian; crc_mode odd stores the true CRC of raw (so decoding
 * past the CRC check is reached), even stores the next 4 input bytes.
 *
 * Properties: every read either fails with a message naming the database
 * or returns exactly the counts stored, each within the channel's sample
 * size; a read that refuses gaps (db_channel_read without gaps_ok, as
 * the reduction reads) gives the same counts or is refused naming the
 * database; nothing is read or written outside its buffer (ASan),
 * whatever the n and the blob length claim.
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static struct db *db;
static sqlite3 *raw;
static int64_t run_id;
static char path[64];

static void
cleanup(void)
{
	if (raw)
		sqlite3_close(raw);
	if (db)
		db_close(db);
	test_db_files_remove(path);
}

static int
setup(void)
{
	struct db_session s;
	struct db_run r;
	struct db_channel c;
	struct util_err e;
	int64_t sid;
	int fd, i;

	snprintf(path, sizeof path, "/tmp/fuzz_blocks.XXXXXX");
	if ((fd = mkstemp(path)) < 0)
		return -1;
	close(fd);
	unlink(path);
	atexit(cleanup);
	if (db_open(path, DB_OPEN_CREATE, 0, &db, &e) != 0)
		return -1;
	memset(&s, 0, sizeof s);
	s.water_temperature_c = 18.0;
	s.scale = 15.28;
	if (db_session_create(db, &s, &sid, &e) != 0)
		return -1;
	memset(&r, 0, sizeof r);
	r.session_id = sid;
	r.nominal_speed_mps = 2.0;
	r.measured_speed_mps = 2.0;
	r.wait_s = 0.0;
	snprintf(r.source, sizeof r.source, "fuzz");
	r.scan_period_ns = 1000000;
	if (db_run_open(db, &r, &run_id, NULL, &e) != 0)
		return -1;
	for (i = 0; i < 2; i++) {
		memset(&c, 0, sizeof c);
		c.run_id = run_id;
		c.idx = i;
		snprintf(c.name, sizeof c.name, "ch%d", i);
		snprintf(c.quantity, sizeof c.quantity, "drag");
		snprintf(c.unit, sizeof c.unit, "V");
		snprintf(c.aref, sizeof c.aref, "ground");
		snprintf(c.range_unit, sizeof c.range_unit, "V");
		snprintf(c.converter, sizeof c.converter, "linear");
		c.range_min = -10.0;
		c.range_max = 10.0;
		c.sample_bytes = i == 0 ? 2 : 4;
		c.maxdata = i == 0 ? 0xffffu : 0xffffffu;
		c.zero_volts = NAN;
		if (db_channel_add(db, &c, &e) != 0)
			return -1;
	}
	if (sqlite3_open_v2(path, &raw, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK)
		return -1;
	sqlite3_busy_timeout(raw, 5000);
	/* Durability is not under test here; speed is (hundreds of inputs a second, not tens). */
	sqlite3_exec(raw, "PRAGMA synchronous=OFF", NULL, NULL, NULL);
	return 0;
}

static void
store(const uint8_t *data, size_t size)
{
	sqlite3_stmt *st = NULL;
	size_t off = 0;

	sqlite3_exec(raw, "BEGIN; DELETE FROM blocks;", NULL, NULL, NULL);
	if (sqlite3_prepare_v2(raw, "INSERT OR IGNORE INTO blocks(run_id, channel_idx, "
	    "first_scan, n, raw, crc32) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", -1, &st, NULL) != SQLITE_OK)
		goto out;
	while (off + 20 <= size) {
		int ch = data[off] & 1;
		int64_t fs = (int64_t)fuzz_le(data + off + 1, 8);
		int64_t n = (int64_t)fuzz_le(data + off + 9, 8);
		int crcmode = data[off + 17];
		size_t len = (size_t)fuzz_le(data + off + 18, 2);
		uint32_t crc;

		off += 20;
		if (len > size - off)
			len = size - off;
		crc = db_crc32(0, data + off, len);
		if (!(crcmode & 1) && off + len + 4 <= size) {
			crc = (uint32_t)fuzz_le(data + off + len, 4);
		}
		sqlite3_reset(st);
		sqlite3_bind_int64(st, 1, run_id);
		sqlite3_bind_int(st, 2, ch);
		sqlite3_bind_int64(st, 3, fs);
		sqlite3_bind_int64(st, 4, n);
		sqlite3_bind_blob(st, 5, data + off, (int)len, SQLITE_TRANSIENT);
		sqlite3_bind_int64(st, 6, (int64_t)crc);
		(void)sqlite3_step(st);
		off += len + (!(crcmode & 1) ? 4 : 0);
	}
out:
	sqlite3_finalize(st);
	sqlite3_exec(raw, "COMMIT", NULL, NULL, NULL);
}

static void
check_read(int ch)
{
	struct db_blockit *it = NULL;
	struct util_err e;
	const uint32_t *counts;
	uint32_t *all = NULL, *strict = NULL, max = ch == 0 ? 0xffffu : 0xffffffffu;
	int64_t fs, sfs, total = 0, sc;
	size_t n, i, an = 0, sn = 0;
	int rc;

	util_err_clear(&e);
	if (db_blockit_open(db, run_id, ch, &it, &e) != 0)
		abort();	/* the run and channel exist */
	while ((rc = db_blockit_next(it, &fs, &counts, &n, &e)) == 1) {
		for (i = 0; i < n; i++)
			if (counts[i] > max)
				abort();
		total += (int64_t)n;
	}
	if (rc < 0 && strcmp(e.file, path) != 0)
		abort();
	db_blockit_close(it);
	util_err_clear(&e);
	(void)db_channel_scan_count(db, run_id, ch, &sc, &e);
	util_err_clear(&e);
	if (db_channel_read(db, run_id, ch, 1, &all, &an, &fs, &e) == 0) {
		if (rc == 0 && (int64_t)an != total)
			abort();
	} else if (e.msg[0] == '\0')
		abort();
	/* Without gaps_ok: the same counts, or refused naming the database. */
	util_err_clear(&e);
	if (db_channel_read(db, run_id, ch, 0, &strict, &sn, &sfs, &e) == 0) {
		if (all == NULL && an != 0)
			abort();
		if (sn != an || sfs != fs || (sn > 0 && memcmp(strict, all, sn * sizeof *all) != 0))
			abort();
		free(strict);
	} else if (strcmp(e.file, path) != 0 || e.msg[0] == '\0')
		abort();
	free(all);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready = -1;

	if (ready < 0)
		ready = setup() == 0;
	if (!ready)
		return 0;
	store(data, size);
	check_read(0);
	check_read(1);
	return 0;
}
