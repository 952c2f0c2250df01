/*
 * bench_rawwrite.c - the storage floor the ingest figure is compared with:
 * the same bytes tankd stores, written to a plain file with fwrite and
 * made durable with fdatasync at the same points, in the same run.
 *
 * The pipeline stores each run-channel as blocks of raw counts and
 * commits after the first block that reaches the next multiple of the
 * commit interval's scans (daq_block_plan, daq_block_commit_due; tank
 * replay commits every 1 s of stream time): every channel's blocks up to
 * there in one transaction.  So the fair baseline is: for every such group
 * of blocks in the recorded session, fwrite exactly the bytes of those
 * blocks (little-endian, the channel's sample size, as stored) and
 * fdatasync.  (A gap, scans lost to an overrun, makes the pipeline commit
 * once more; recordings with gaps are not what this measures.)  Reading
 * and packing the blocks happens before the clock starts; only the writes
 * and syncs are timed.
 *
 * With --sqlite, the same groups go to a new SQLite file instead, as
 * bare inserts of each block's bytes into a two-column table (WAL,
 * synchronous=FULL, the page size tankd's databases get, one transaction
 * a group) and the clock stops after the connection has closed, that is
 * after the last checkpoint: what any pipeline that stores these bytes in
 * SQLite this way can reach here (WAL writes every page twice, once to
 * the log and once to the database), so the pipeline's figure can be read
 * against it as well as against the plain file.
 *
 * usage: bench_rawwrite [--sqlite] SRC.db SESSION OUT.file
 *   SESSION 0: every run in the file.
 * Prints one line: bytes samples commits seconds
 */
#include <errno.h>
#include <sqlite3.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/util.h"
#include "daq/pipeline.h"
#include "db/db.h"

#define STR_(x) #x
#define STR(x) STR_(x)

/* tank replay's commit interval */
#define REPLAY_COMMIT_S 1.0

/* One durable write: the blocks of one run that one commit stores. */
struct piece {
	size_t off, len;		/* one block's bytes in the arena */
};

struct group {
	int64_t run_id, first_scan;	/* the group's first block's */
	size_t off, len;		/* bytes in the arena */
	size_t samples;
	struct piece *blk;		/* its blocks (for --sqlite) */
	size_t nblk, cap;
};

struct plan {
	unsigned char *arena;
	size_t len, cap;
	struct group *g;
	size_t ng, gcap;
};

static int
arena_put(struct plan *p, const uint32_t *counts, size_t n, int sample_bytes)
{
	size_t need = n * (size_t)sample_bytes, i;
	int b;

	if (p->len + need > p->cap) {
		size_t cap = p->cap ? p->cap : (1u << 20);
		unsigned char *a;

		while (cap < p->len + need)
			cap *= 2;
		if ((a = realloc(p->arena, cap)) == NULL)
			return -1;
		p->arena = a;
		p->cap = cap;
	}
	for (i = 0; i < n; i++)
		for (b = 0; b < sample_bytes; b++)
			p->arena[p->len++] = (unsigned char)(counts[i] >> (8 * b));
	return 0;
}

/* A new group (the next commit) starting with the block at (run, first_scan). */
static struct group *
group_new(struct plan *p, int64_t run_id, int64_t first_scan)
{
	if (p->ng == p->gcap) {
		size_t cap = p->gcap ? 2 * p->gcap : 256;
		struct group *g = realloc(p->g, cap * sizeof *g);

		if (g == NULL)
			return NULL;
		p->g = g;
		p->gcap = cap;
	}
	memset(&p->g[p->ng], 0, sizeof p->g[p->ng]);
	p->g[p->ng].run_id = run_id;
	p->g[p->ng].first_scan = first_scan;
	return &p->g[p->ng++];
}

/*
 * The iterator goes channel by channel, so the arena is filled group-major:
 * first collect every channel's blocks of the run, sort them by (scan,
 * channel), then lay them out so each group's bytes are contiguous.
 */
struct blk {
	int64_t first_scan;
	int idx, sample_bytes;
	uint32_t *counts;
	size_t n;
};

static int
cmp_blk(const void *a, const void *b)
{
	const struct blk *x = a, *y = b;

	if (x->first_scan != y->first_scan)
		return (x->first_scan > y->first_scan) - (x->first_scan < y->first_scan);
	return (x->idx > y->idx) - (x->idx < y->idx);
}

static int
load_run(struct db *db, const struct db_run *r, struct plan *p, struct util_err *err)
{
	struct db_channel *ch = NULL;
	struct blk *bl = NULL;
	struct group *g = NULL;
	size_t nch = 0, nb = 0, cap = 0, i;
	int64_t commit_scans, block_scans, next;
	int rc = -1;

	if (db_channel_list(db, r->id, &ch, &nch, err) != 0)
		goto out;
	for (i = 0; i < nch; i++) {
		struct db_blockit *it = NULL;
		const uint32_t *c;
		int64_t fs;
		size_t n;
		int k;

		if (db_blockit_open(db, r->id, ch[i].idx, &it, err) != 0)
			goto out;
		while ((k = db_blockit_next(it, &fs, &c, &n, err)) == 1) {
			if (nb == cap) {
				struct blk *nbl;

				cap = cap ? 2 * cap : 256;
				if ((nbl = realloc(bl, cap * sizeof *bl)) == NULL) {
					db_blockit_close(it);
					util_err_set(err, NULL, 0, NULL, "out of memory");
					goto out;
				}
				bl = nbl;
			}
			bl[nb].first_scan = fs;
			bl[nb].idx = ch[i].idx;
			bl[nb].sample_bytes = ch[i].sample_bytes;
			bl[nb].n = n;
			if ((bl[nb].counts = malloc(n * sizeof *c)) == NULL) {
				db_blockit_close(it);
				util_err_set(err, NULL, 0, NULL, "out of memory");
				goto out;
			}
			memcpy(bl[nb].counts, c, n * sizeof *c);
			nb++;
		}
		db_blockit_close(it);
		if (k < 0)
			goto out;
	}
	if (nb > 1)
		qsort(bl, nb, sizeof *bl, cmp_blk);
	daq_block_plan(REPLAY_COMMIT_S, r->scan_period_ns, 1, &commit_scans, &block_scans);
	next = commit_scans;
	for (i = 0; i < nb; i++) {
		if (g == NULL && (g = group_new(p, r->id, bl[i].first_scan)) == NULL) {
			util_err_set(err, NULL, 0, NULL, "out of memory");
			goto out;
		}
		if (g->len == 0)
			g->off = p->len;
		if (g->nblk == g->cap) {
			size_t c2 = g->cap ? 2 * g->cap : 32;
			struct piece *nb2 = realloc(g->blk, c2 * sizeof *nb2);

			if (nb2 == NULL) {
				util_err_set(err, NULL, 0, NULL, "out of memory");
				goto out;
			}
			g->blk = nb2;
			g->cap = c2;
		}
		g->blk[g->nblk].off = p->len;
		g->blk[g->nblk].len = bl[i].n * (size_t)bl[i].sample_bytes;
		g->nblk++;
		if (arena_put(p, bl[i].counts, bl[i].n, bl[i].sample_bytes) != 0) {
			util_err_set(err, NULL, 0, NULL, "out of memory");
			goto out;
		}
		g->len += bl[i].n * (size_t)bl[i].sample_bytes;
		g->samples += bl[i].n;
		/* the scan's last channel: the pipeline's flush is done, commit? */
		if ((i + 1 == nb || bl[i + 1].first_scan != bl[i].first_scan) &&
		    daq_block_commit_due(bl[i].first_scan + (int64_t)bl[i].n, commit_scans, &next))
			g = NULL;
	}
	rc = 0;
out:
	for (i = 0; i < nb; i++)
		free(bl[i].counts);
	free(bl);
	free(ch);
	return rc;
}

/* The groups into a new SQLite file; -1 with a message on failure. */
static int
write_sqlite(const struct plan *p, const char *path)
{
	sqlite3 *h = NULL;
	sqlite3_stmt *st = NULL;
	char wal[1100];
	size_t i, j;
	int ok = 0;

	snprintf(wal, sizeof wal, "%s-wal", path);
	unlink(path);
	unlink(wal);
	if (sqlite3_open(path, &h) != SQLITE_OK ||
	    sqlite3_exec(h, "PRAGMA page_size = " STR(DB_PAGE_BYTES) "; PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; "
	    "CREATE TABLE blocks(id INTEGER PRIMARY KEY, raw BLOB)", NULL, NULL, NULL) != SQLITE_OK ||
	    sqlite3_prepare_v2(h, "INSERT INTO blocks(raw) VALUES (?1)", -1, &st, NULL) != SQLITE_OK)
		goto out;
	for (i = 0; i < p->ng; i++) {
		if (sqlite3_exec(h, "BEGIN", NULL, NULL, NULL) != SQLITE_OK)
			goto out;
		for (j = 0; j < p->g[i].nblk; j++) {
			const struct piece *b = &p->g[i].blk[j];
			sqlite3_bind_blob(st, 1, p->arena + b->off, (int)b->len, SQLITE_STATIC);
			if (sqlite3_step(st) != SQLITE_DONE)
				goto out;
			sqlite3_reset(st);
		}
		if (sqlite3_exec(h, "COMMIT", NULL, NULL, NULL) != SQLITE_OK)
			goto out;
	}
	ok = 1;
out:
	if (!ok)
		fprintf(stderr, "bench_rawwrite: %s: %s\n", path, h ? sqlite3_errmsg(h) : "cannot open");
	sqlite3_finalize(st);
	if (sqlite3_close(h) != SQLITE_OK)
		ok = 0;
	return ok ? 0 : -1;
}

int
main(int argc, char **argv)
{
	struct util_err err;
	struct db *db = NULL;
	struct db_run *runs = NULL;
	struct plan p;
	size_t nr = 0, i, samples = 0;
	long session;
	FILE *f = NULL;
	double t0, t1;
	char eb[768];
	int rc = 1, to_sqlite = 0;

	memset(&p, 0, sizeof p);
	util_err_clear(&err);
	if (argc == 5 && strcmp(argv[1], "--sqlite") == 0) {
		to_sqlite = 1;
		argv++;
		argc--;
	}
	if (argc != 4 || util_parse_long(argv[2], &session) != 0 || session < 0) {
		fprintf(stderr, "usage: bench_rawwrite [--sqlite] SRC.db SESSION OUT.file\n");
		return 2;
	}
	if (db_open(argv[1], DB_OPEN_READONLY, 0, &db, &err) != 0 ||
	    db_run_list(db, session, &runs, &nr, &err) != 0)
		goto dberr;
	for (i = 0; i < nr; i++)
		if (load_run(db, &runs[i], &p, &err) != 0)
			goto dberr;
	if (p.ng == 0) {
		fprintf(stderr, "bench_rawwrite: %s: no sample blocks in session %ld\n", argv[1], session);
		goto out;
	}
	for (i = 0; i < p.ng; i++)
		samples += p.g[i].samples;

	if (to_sqlite) {
		t0 = util_mono_s();
		if (write_sqlite(&p, argv[3]) != 0)
			goto out;
		t1 = util_mono_s();
		printf("%zu %zu %zu %.6f\n", p.len, samples, p.ng, t1 - t0);
		rc = 0;
		goto out;
	}
	unlink(argv[3]);
	t0 = util_mono_s();
	if ((f = fopen(argv[3], "wb")) == NULL)
		goto ioerr;
	for (i = 0; i < p.ng; i++) {
		if (fwrite(p.arena + p.g[i].off, 1, p.g[i].len, f) != p.g[i].len ||
		    fflush(f) != 0 || fdatasync(fileno(f)) != 0)
			goto ioerr;
	}
	if (fclose(f) != 0) {
		f = NULL;
		goto ioerr;
	}
	f = NULL;
	t1 = util_mono_s();
	printf("%zu %zu %zu %.6f\n", p.len, samples, p.ng, t1 - t0);
	rc = 0;
	goto out;
ioerr:
	fprintf(stderr, "bench_rawwrite: %s: %s\n", argv[3], strerror(errno));
	goto out;
dberr:
	fprintf(stderr, "bench_rawwrite: %s\n", util_err_str(&err, eb, sizeof eb));
out:
	if (f != NULL)
		fclose(f);
	free(runs);
	free(p.arena);
	for (i = 0; i < p.ng; i++)
		free(p.g[i].blk);
	free(p.g);
	db_close(db);
	return rc;
}
