/*
 * pipeline.c - the acquisition side's run state, the writer thread and
 * the completion queue (see pipeline.h for the design).
 *
 * Threads: the caller's thread (acquisition) owns the fields under "acq";
 * the writer thread owns the database handle and the fields under "wr";
 * the two meet only in the ring (ring.c) and in the completion queue and
 * statistics, both under done_mu.  The acquisition side therefore never
 * touches SQLite and never waits for it.
 */
#include "daq/pipeline.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/log.h"
#include "common/util.h"
#include "daq/ring.h"
#include "db/db_reduce.h"

#define CHUNK_SCANS 256
#define OP_RESERVE 64
/*
 * The completion queue holds what the writer posted and the poll loop has
 * not read yet: tankd reads it at every wake-up, so a lab day keeps one or
 * two waiting (a run's open and a note's event).  It starts at DONE_FIRST
 * entries and doubles when one more is posted to a full queue, up to
 * DONE_MAX (then the oldest goes, as when nobody reads): a fixed ring of
 * DONE_MAX entries of 1.2 kB had each page touched only as the ring
 * cycled, so tankd's RSS grew by 0.3 MB over its first few hundred
 * operations, long after the figure bench measures in 20 s.
 */
#define DONE_FIRST 4
#define DONE_MAX 256
#define CLIP_EVENTS_MAX 10	/* per channel and run; then one "suppressed" note */
#define LOCK_WAIT_MS 60000	/* the longest the writer waits for another program's lock */
#define QUIT_WAIT_MS 10000	/* the longest it still waits once tankd is to stop */

/*
 * Free slots an operation leaves behind (daq_ring_op_push's keep), so
 * what a run's record needs most always gets in: its close takes the last
 * slot, which nothing else may take while the run is active, so a run can
 * always be closed; every other operation leaves that one; a clip
 * episode's event, queued in bulk from inside a chunk (16 channels x 10
 * episodes can start in one), also leaves room for every channel's clip
 * summary and an overrun event, so those are not crowded out by it.
 */
#define KEEP_CLOSE 0
#define KEEP_OP 1
#define KEEP_CLIP (KEEP_OP + DAQ_MAX_CHANNELS + 1)

enum op_kind {
	OP_SESSION = 1, OP_RUN_OPEN, OP_RUN_CLOSE, OP_EVENT, OP_CALIB_HIST, OP_WINDOW, OP_QUIT
};

struct op {
	enum op_kind kind;
	uint32_t req;
	uint32_t token;			/* run token (RUN_*, EVENT with run) */
	struct db_session session;
	char *vehicle;			/* SESSION: vehicle text to store with it, owned; or NULL */
	struct daq_run_req *run;	/* RUN_OPEN, owned; cal_text copies owned */
	char status[16];		/* RUN_CLOSE: "" = ok or overrun */
	char ended_utc[DB_TEXT_UTC];	/* RUN_CLOSE: "" = now */
	int64_t lost;			/* RUN_CLOSE */
	int64_t ev_lost;		/* RUN_CLOSE: the run's events that could not be queued */
	int with_run;			/* EVENT */
	struct db_event event;
	struct db_calib_hist_copy hist;	/* CALIB_HIST; rec_text copies owned */
	double win_t1_s, win_t2_s;	/* WINDOW: the operator's window */
	char win_set_utc[DB_TEXT_UTC];	/* WINDOW: when it was set */
};

static void
op_free(struct op *op)
{
	int i;

	if (op == NULL)
		return;
	if (op->run) {
		for (i = 0; i < op->run->ncal; i++)
			free((char *)op->run->cal_text[i]);
		free(op->run);
	}
	for (i = 0; i < op->hist.nrec; i++)
		free((char *)op->hist.rec_text[i]);
	free(op->vehicle);
	free(op);
}

struct wchan {
	struct calib_conv conv;
	int conv_ok;
	double zero_sum_v;
	double speed_sum;
	int64_t speed_n;
};

struct daq_pipe {
	struct daq_pipe_opts o;
	struct daq_ring *ring;
	pthread_t writer;
	int writer_started;
	int lock_fd;			/* the database file, flock'd: one pipeline a file */
	int nch;
	int elem;			/* bytes a count in the ring and the block buffer: 2 or 4 */
	uint32_t next_req;

	/* acq */
	int active;
	uint32_t token;
	int64_t next_scan;		/* run-relative */
	int64_t max_scans;
	int64_t lost;
	int64_t skipped;		/* scans the source skipped (a replayed gap): none to store */
	int in_drop;
	int64_t drop_start;
	/*
	 * The data slot being filled (a live source): scans of several reads
	 * go into one slot until it holds chunk scans, where each read took a
	 * slot of its own, so buffer_s held slots x the read's length (a sim
	 * reading 12 scans a time at 1 kHz: 0.24 s of a 5 s buffer).
	 */
	void *stg;
	size_t stg_n, chunk;		/* chunk: a slot's scans; a staged slot goes once full */
	int64_t stg_first;
	uint32_t stg_token;
	int stg_hold;			/* inside daq_pipe_scans: operations do not publish it */
	int overrun;
	uint32_t maxdata[DAQ_MAX_CHANNELS];
	int maxdata_same;		/* every channel's maxdata is maxdata_one */
	uint32_t maxdata_one;
	int64_t clip_start[DAQ_MAX_CHANNELS];	/* -1: not clipping */
	int64_t clip_total[DAQ_MAX_CHANNELS];
	int clip_events[DAQ_MAX_CHANNELS];
	int clip_unrec[DAQ_MAX_CHANNELS];	/* episode events that did not fit the ring */
	int64_t ev_lost;		/* the run's events not queued (none to tell but the close) */
	struct op *close_op;		/* the active run's close, allocated when it opens */
	uint32_t open_req;		/* the request that opened the active (or last) run */
	uint32_t *latest;
	int have_latest;

	/* wr */
	struct db *db;
	uint32_t w_token;
	int64_t w_run_id;
	int w_failed;
	char w_failed_why[DB_TEXT_NOTE];	/* what failed the run's data, as said then */
	int w_gone;			/* the database file is no longer at its path */
	char w_kind[8];
	int w_zero;			/* w_kind is "zero": the writer sums volts per channel */
	int64_t w_session;		/* last created / used session */
	int64_t w_session0;		/* the newest at open */
	int w_seq0;			/* its highest run number at open (0: none) */
	int64_t w_run0;			/* the highest run id at open (0: none) */
	int64_t w_last_zero_run;
	double w_zero_volts[DAQ_MAX_CHANNELS];
	int w_have_zero;
	int64_t w_block;		/* B */
	int64_t w_commit_scans;		/* C */
	int64_t w_commit_next;		/* the next multiple of C a block must reach to commit */
	void *acc;			/* B scans interleaved, elem bytes a count */
	size_t acc_bytes;		/* its size, kept while B is the same */
	int64_t s_acc_allocs;		/* times it was allocated (__atomic: stats) */
	int64_t acc_start;
	int64_t acc_n;
	int64_t w_stored;
	int64_t w_durable;		/* w_stored as of the last commit that returned */
	int64_t w_tx_first;		/* the first scan stored since that commit */
	int64_t w_tx_end;		/* the end of the last block stored since it */
	int64_t w_lost;			/* the run's scans a rolled-back operation took with it */
	char w_lost_note[DB_TEXT_NOTE];	/* their overrun event, not yet stored ("" none) */
	int w_speed_idx;
	double w_nominal;
	const struct calib *w_speed_cal;
	double w_speed_to_mps;		/* its unit to m/s (calib_speed_unit_mps) */
	struct wchan wch[DAQ_MAX_CHANNELS];
	int w_in_tx;
	double w_lock_t0;		/* the lock episode's first refusal (0: none) */
	int w_lock_failed;		/* a wait of this episode gave up (its store failed) */
	int w_gave_up;			/* a BEGIN of the current operation gave up behind a lock */
	/*
	 * A run close that could not be stored (the disk still full): kept
	 * and retried while the writer has no run (w_close_retry), so the run
	 * ends with its status instead of staying open.
	 */
	int wp_pending;
	int64_t wp_run_id, wp_stored, wp_ev_lost, wp_lost;
	char wp_kind[8];
	double wp_speed, wp_last_try;
	char wp_status[16];
	char wp_ended[DB_TEXT_UTC];
	char wp_why[DB_TEXT_NOTE];	/* the storage error for the disk_full event */
	char wp_lost_note[DB_TEXT_NOTE];	/* w_lost_note, kept with it */
	char wp_said[DB_TEXT_NOTE];	/* what writer_error said when the close failed */
	int wp_whole;			/* every scan was committed before the close was tried */
	int wp_retrying;		/* w_close_retry is storing it now */

	/* shared, under done_mu */
	pthread_mutex_t done_mu;
	struct daq_done *done;		/* done_cap entries, a ring (DONE_FIRST above) */
	size_t done_cap, done_head, done_n;
	int64_t s_done_lost;		/* completions dropped for want of memory to grow */
	int done_pipe[2];
	int64_t s_committed;		/* scans of the writer's run durable */
	int64_t s_wlost;		/* w_lost: scans of its run no commit will hold */
	uint32_t s_token;
	char s_error[DB_TEXT_NOTE];
	int s_error_open;		/* s_error is a failure no commit has followed yet */
	int64_t s_interrupted;
	double s_quit_t0;		/* when daq_pipe_close was called (0: not yet) */
};

/* ---- completions ---- */

/*
 * Twice the entries (at most DONE_MAX), the waiting ones first; under
 * done_mu.  -1 when there is no memory for them: the caller drops the
 * oldest, as at DONE_MAX, but says so (tankd reads the queue, so the one
 * dropped was going to be read: a client may be waiting for it).
 */
static int
done_grow(struct daq_pipe *p)
{
	size_t cap = p->done_cap * 2 > DONE_MAX ? DONE_MAX : p->done_cap * 2, i;
	struct daq_done *n = malloc(cap * sizeof *n);

	if (n == NULL)
		return -1;
	for (i = 0; i < p->done_n; i++)
		n[i] = p->done[(p->done_head + i) % p->done_cap];
	free(p->done);
	p->done = n;
	p->done_cap = cap;
	p->done_head = 0;
	return 0;
}

static void
post_done(struct daq_pipe *p, const struct daq_done *d)
{
	struct daq_done lost;
	size_t kept = 0;
	char b = 1;
	int oom = 0;

	pthread_mutex_lock(&p->done_mu);
	if (p->done_n == p->done_cap && p->done_cap < DONE_MAX)
		oom = done_grow(p) != 0;
	if (p->done_n == p->done_cap) {
		/* nobody is reading completions (or no memory to hold more): keep the newest */
		if (oom) {
			lost = p->done[p->done_head];
			p->s_done_lost++;
		}
		p->done_head = (p->done_head + 1) % p->done_cap;
		p->done_n--;
	}
	p->done[(p->done_head + p->done_n) % p->done_cap] = *d;
	p->done_n++;
	kept = p->done_n;
	pthread_mutex_unlock(&p->done_mu);
	if (oom)
		log_warnx("out of memory: the completion of request %u (kind %d) is lost, "
		    "%zu newer ones kept", lost.req, (int)lost.kind, kept);
	if (write(p->done_pipe[1], &b, 1) < 0 && errno != EAGAIN)
		log_warn("completion pipe");
}

int
daq_pipe_done_fd(struct daq_pipe *p)
{
	return p->done_pipe[0];
}

int
daq_pipe_done_next(struct daq_pipe *p, struct daq_done *d)
{
	char buf[64];
	int rc = 0;

	while (read(p->done_pipe[0], buf, sizeof buf) > 0)
		;
	pthread_mutex_lock(&p->done_mu);
	if (p->done_n > 0) {
		*d = p->done[p->done_head];
		p->done_head = (p->done_head + 1) % p->done_cap;
		p->done_n--;
		rc = 1;
	}
	pthread_mutex_unlock(&p->done_mu);
	return rc;
}

/*
 * What tank status shows as writer_error.  A failure stays said once
 * storing works again (the operator should know scans were lost), but
 * says from when it no longer holds: the first commit after it appends
 * "storing went on at UTC" (writer_error_resolved).  A message that
 * itself says storing went on (a lock released) opens nothing.
 */
static void
writer_error_say(struct daq_pipe *p, const struct util_err *e, int failing)
{
	char buf[DB_TEXT_NOTE];

	util_err_str(e, buf, sizeof buf);
	log_warnx("writer: %s", buf);
	pthread_mutex_lock(&p->done_mu);
	snprintf(p->s_error, sizeof p->s_error, "%s", buf);
	p->s_error_open = failing;
	pthread_mutex_unlock(&p->done_mu);
}

static void
set_writer_error(struct daq_pipe *p, const struct util_err *e)
{
	writer_error_say(p, e, 1);
}

/*
 * The run's data failed: the rest of the run is not stored.  What failed
 * is kept (its first failure) for the close's disk_full event and for
 * writer_error while the run goes on: a lock waited for and released in
 * between (an operator's note) replaced writer_error with "storing went
 * on after it", which tank status then said for the rest of the run and
 * the event gave as why the data were not stored.
 */
static void
w_data_failed(struct daq_pipe *p, const struct util_err *e)
{
	set_writer_error(p, e);
	if (p->w_failed_why[0] == '\0')
		util_err_str(e, p->w_failed_why, sizeof p->w_failed_why);
	p->w_failed = 1;
}

/* A commit stored something: a failure said before no longer holds. */
static void
writer_error_resolved(struct daq_pipe *p)
{
	char utc[DB_TEXT_UTC];
	size_t n;

	if (!p->s_error_open || p->w_failed)
		return;
	/*
	 * A close kept for a retry still waits: only its own commit says
	 * storing went on.  A session stored meanwhile said it, and tank
	 * status read as if the run were closed.
	 */
	if (p->wp_pending && !p->wp_retrying)
		return;
	util_utc_iso(util_now_s(), utc, sizeof utc);
	pthread_mutex_lock(&p->done_mu);
	n = strlen(p->s_error);
	snprintf(p->s_error + n, sizeof p->s_error - n, "; storing went on at %s", utc);
	p->s_error_open = 0;
	pthread_mutex_unlock(&p->done_mu);
}

/* ---- writer thread ---- */

/*
 * Refuse to store into a database file that was deleted or replaced under
 * tankd (rm, or a backup copied over it): SQLite writes on into the open
 * file, so every run after it was acknowledged `ok` and was gone when
 * tankd stopped.  Checked as each transaction begins (a stat of the path,
 * a few times a second), so nothing is acknowledged into such a file
 * after the first commit that finds it; a file put back in place is
 * written again.
 */
static int
w_in_place(struct daq_pipe *p, struct util_err *e)
{
	int moved = db_file_moved(p->db, e);

	p->w_gone = moved > 0;
	if (moved <= 0)
		return moved;
	return util_err_set(e, db_path(p->db), 0, NULL, "the database file was deleted or "
	    "replaced while tankd had it open; nothing more is stored until tankd is restarted "
	    "(what was stored is in the file tankd holds, shown '(deleted)' by "
	    "ls -l /proc/%ld/fd until tankd stops)", (long)getpid());
}

/*
 * Begin the writer's transaction.  Another program holding the database's
 * write lock past the busy timeout (a sqlite3 session left inside a
 * transaction, say) made BEGIN IMMEDIATE fail, and that was taken for a
 * storage failure: the rest of the run was dropped and it closed
 * disk_full, with the disk half empty.  The writer now waits for the lock
 * as behind a slow disk: the buffer goes on taking scans, those it cannot
 * hold are overrun events, and storing goes on once the lock is free.
 *
 * The wait has one budget a lock episode (from the first refusal to the
 * next BEGIN that gets in), LOCK_WAIT_MS: past it each call tries once
 * and gives up.  Each call had a fresh 60 s, so the run's close after a
 * data wait that gave up waited 60 s more, and a SIGTERM met a stop of
 * ~120 s behind a lock never released, past systemd's 90 s.  Once tankd
 * is to stop (daq_pipe_close), the wait ends QUIT_WAIT_MS after the quit
 * at the latest, and past that nothing is tried: the stop's lock waits
 * come to QUIT_WAIT_MS and one busy timeout (5 s) at most, 15 s, leaving
 * most of systemd's 90 s to the buffer's flush.
 */
static double
w_lock_wait_end(struct daq_pipe *p, double *quit_end)
{
	double end = p->w_lock_t0 + (p->o.lock_wait_ms > 0 ? p->o.lock_wait_ms : LOCK_WAIT_MS) * 1e-3;
	double q;

	pthread_mutex_lock(&p->done_mu);
	q = p->s_quit_t0;
	pthread_mutex_unlock(&p->done_mu);
	*quit_end = q > 0 ? q + (p->o.quit_wait_ms > 0 ? p->o.quit_wait_ms : QUIT_WAIT_MS) * 1e-3 :
	    INFINITY;
	return end < *quit_end ? end : *quit_end;
}

static int
w_begin(struct daq_pipe *p, struct util_err *e)
{
	struct util_err le;
	const char *failure;
	double t0, end, quit_end;

	if (p->w_in_tx)
		return 0;
	t0 = util_mono_s();	/* the first BEGIN's busy timeout is part of the wait */
	for (;;) {
		if (w_in_place(p, e) != 0)
			return -1;
		/* stopping and past the quit's bound: not even one try */
		if (p->w_lock_t0 > 0) {
			w_lock_wait_end(p, &quit_end);
			if (util_mono_s() >= quit_end) {
				p->w_lock_failed = p->w_gave_up = 1;
				return util_err_set(e, db_path(p->db), 0, NULL, "another program "
				    "holds the database's lock and tankd is stopping: not stored");
			}
		}
		if (db_begin(p->db, e) == 0)
			break;
		if (!db_locked(p->db))
			return -1;
		if (p->o.lock_refusals)
			__atomic_add_fetch(p->o.lock_refusals, 1, __ATOMIC_RELAXED);
		if (p->w_lock_t0 == 0) {
			p->w_lock_t0 = t0;
			end = w_lock_wait_end(p, &quit_end);
			util_err_set(&le, db_path(p->db), 0, NULL, "another program holds the "
			    "database's lock; the writer waits for it (at most %.3g s) while the "
			    "buffer fills", end - t0);
			set_writer_error(p, &le);
		}
		end = w_lock_wait_end(p, &quit_end);
		if (util_mono_s() >= end) {
			p->w_lock_failed = p->w_gave_up = 1;
			return util_err_set(e, db_path(p->db), 0, NULL, "another program has held "
			    "the database's lock for %.3g s%s: storing failed",
			    util_mono_s() - p->w_lock_t0,
			    end == quit_end ? " and tankd is stopping" : "");
		}
	}
	/* a kept close's failure holds until its retry is stored, as a run's data failure does */
	failure = p->w_failed_why[0] ? p->w_failed_why : p->wp_pending ? p->wp_said : "";
	if (p->w_lock_t0 > 0 && (p->w_lock_failed || failure[0] != '\0')) {
		/*
		 * The wait gave up and what it gave up on is not stored, or the
		 * run's data failed before (the rest of the run is not stored,
		 * until its close, whose own wait this may be), or a run's close
		 * is kept for a retry (this may be the retry's wait): the failure
		 * stays said, and the next commit says when storing went on.
		 * Said as the lock's release, it read as if nothing had been
		 * lost, for the rest of the run too, and the run's disk_full
		 * event gave that as the reason.  The wait's own message had
		 * replaced the failure: said again.
		 */
		log_warnx("writer: %s: another program held the database's lock for %.1f s; %s",
		    db_path(p->db), util_mono_s() - p->w_lock_t0, p->w_failed_why[0] ?
		    "the run's data failure stays said" : failure[0] ? "the kept close's failure "
		    "stays said" : "what the wait gave up on is not stored");
		if (failure[0] != '\0') {
			pthread_mutex_lock(&p->done_mu);
			snprintf(p->s_error, sizeof p->s_error, "%s", failure);
			p->s_error_open = 1;
			pthread_mutex_unlock(&p->done_mu);
		}
	} else if (p->w_lock_t0 > 0) {
		util_err_set(&le, db_path(p->db), 0, NULL, "another program held the database's "
		    "lock for %.1f s; storing went on after it (scans the buffer could not hold "
		    "are overrun events)", util_mono_s() - p->w_lock_t0);
		writer_error_say(p, &le, 0);
	}
	p->w_lock_t0 = 0;
	p->w_lock_failed = 0;
	p->w_in_tx = 1;
	return 0;
}

static int
w_commit(struct daq_pipe *p, struct util_err *e)
{
	if (!p->w_in_tx)
		return 0;
	p->w_in_tx = 0;
	if (db_commit(p->db, e) != 0) {
		db_rollback(p->db);
		/* the scans of the failed transaction are not stored: never count them */
		p->w_stored = p->w_durable;
		return -1;
	}
	p->w_durable = p->w_stored;
	writer_error_resolved(p);
	return 0;
}

/*
 * Commit the run's data stored so far and say so (tank status's
 * committed, the -v acknowledgement); a failure is the run's storage
 * failure: the rest of it is not stored.
 */
static int
w_commit_run(struct daq_pipe *p, struct util_err *e)
{
	if (w_commit(p, e) != 0) {
		w_data_failed(p, e);
		return -1;
	}
	pthread_mutex_lock(&p->done_mu);
	p->s_committed = p->w_stored;
	pthread_mutex_unlock(&p->done_mu);
	/*
	 * The acknowledgement (-v): printed only once the commit has
	 * returned, so every scan it counts is durable.  tests/t_crashloop.sh
	 * and scripts/powerloss check the database against these lines.
	 */
	log_debug("ack: run %lld scans %lld committed", (long long)p->w_run_id,
	    (long long)p->w_stored);
	return 0;
}

static void
w_rollback(struct daq_pipe *p)
{
	if (p->w_in_tx) {
		db_rollback(p->db);
		p->w_stored = p->w_durable;
	}
	p->w_in_tx = 0;
}

/* Write the accumulated scans as one block per channel. */
static int
w_flush(struct daq_pipe *p, struct util_err *e)
{
	int c;

	if (p->acc_n == 0)
		return 0;
	if (p->w_failed) {
		p->acc_n = 0;
		return 0;
	}
	if (w_begin(p, e) != 0)
		goto fail;
	if (p->w_stored == p->w_durable)
		p->w_tx_first = p->acc_start;
	p->w_tx_end = p->acc_start + p->acc_n;
	/* each channel's counts straight from the interleaved buffer */
	for (c = 0; c < p->nch; c++)
		if (db_block_append_strided(p->db, p->w_run_id, c, p->acc_start,
		    (const unsigned char *)p->acc + (size_t)c * (size_t)p->elem, p->elem,
		    (size_t)p->nch, (size_t)p->acc_n, e) != 0)
			goto fail;
	p->w_stored += p->acc_n;
	p->acc_n = 0;
	if (db_run_set_scan_count(p->db, p->w_run_id, p->w_stored, e) != 0)
		goto fail;
	return 0;
fail:
	/*
	 * The buffer is emptied whatever failed: left full, the next chunk
	 * (contiguous, so no gap flush) was copied past its end.  The run's
	 * storage has failed; the rest of its data is dropped (w_data).
	 */
	p->acc_n = 0;
	p->w_failed = 1;
	return -1;
}

/* Count idx of rows of elem bytes a count. */
static inline uint32_t
count_at(const void *rows, int elem, size_t idx)
{
	return elem == 2 ? ((const uint16_t *)rows)[idx] : ((const uint32_t *)rows)[idx];
}

/* The writer's sums over m scans: a zero record's volts, the run's speed. */
static void
w_account(struct daq_pipe *p, const void *rows, size_t m)
{
	size_t k, nch = (size_t)p->nch;
	int c;

	for (c = 0; p->w_zero && c < p->nch; c++) {
		struct wchan *w = &p->wch[c];
		if (w->conv_ok)
			for (k = 0; k < m; k++)
				w->zero_sum_v += calib_conv_to_volts(&w->conv,
				    count_at(rows, p->elem, k * nch + (size_t)c));
	}
	/* a record in km/h (kn, ...) is brought to m/s first; another unit gives no figure */
	if (p->w_speed_idx >= 0 && p->w_speed_cal != NULL && p->wch[p->w_speed_idx].conv_ok &&
	    !isnan(p->w_speed_to_mps)) {
		struct wchan *w = &p->wch[p->w_speed_idx];
		int counts_in = calib_input_kind(p->w_speed_cal) == CALIB_INPUT_COUNTS;

		for (k = 0; k < m; k++) {
			uint32_t raw = count_at(rows, p->elem, k * nch + (size_t)p->w_speed_idx);
			double v = calib_conv_to_volts(&w->conv, raw);
			double spd = calib_apply(p->w_speed_cal, counts_in ? (double)raw : v) *
			    p->w_speed_to_mps;
			/* tankd's quick figure: the mean over the scans near the nominal speed */
			if (calib_speed_near_nominal(spd, p->w_nominal)) {
				w->speed_sum += spd;
				w->speed_n++;
			}
		}
	}
}

/*
 * A chunk of scans into the block buffer, as spans up to the next block
 * boundary (a multiple of B), each one copy: the buffer keeps the ring's
 * interleaved layout.  A full block is written; a commit follows when it
 * reaches the next multiple of C.
 */
static int
w_data(struct daq_pipe *p, const struct daq_item *it, int *commit, struct util_err *e)
{
	size_t row = (size_t)p->nch * (size_t)p->elem;
	const unsigned char *src = it->samples;
	uint32_t k = 0;

	if (it->token != p->w_token || p->w_run_id == 0)
		return 0;	/* data of a run that failed to open */
	if (p->w_failed)
		return 0;	/* storage failed: the rest of the run is not stored (said at the close) */
	if (p->acc_n > 0 && it->first_scan != p->acc_start + p->acc_n) {
		/* a gap (scans lost): end the block where the data end */
		if (w_flush(p, e) != 0)
			return -1;
		*commit = 1;
	}
	while (k < it->nscans) {
		int64_t scan = it->first_scan + k, end;
		int64_t m = p->w_block - scan % p->w_block;

		if (m > (int64_t)(it->nscans - k))
			m = (int64_t)(it->nscans - k);
		if (p->acc_n == 0)
			p->acc_start = scan;
		if (p->acc_n + m > p->w_block || scan != p->acc_start + p->acc_n) {
			/* never past the buffer's end, whatever the state */
			util_err_set(e, NULL, 0, NULL, "writer: run %lld scan %lld: %lld scan%s do%s "
			    "not fit the block buffer (%lld of %lld held from scan %lld)",
			    (long long)p->w_run_id, (long long)scan, (long long)m,
			    util_plural_s((long long)m), m == 1 ? "es" : "", (long long)p->acc_n,
			    (long long)p->w_block, (long long)p->acc_start);
			p->acc_n = 0;
			p->w_failed = 1;
			return -1;
		}
		memcpy((unsigned char *)p->acc + (size_t)p->acc_n * row, src + (size_t)k * row,
		    (size_t)m * row);
		w_account(p, src + (size_t)k * row, (size_t)m);
		p->acc_n += m;
		k += (uint32_t)m;
		end = p->acc_start + p->acc_n;
		if (end % p->w_block == 0) {
			if (w_flush(p, e) != 0)
				return -1;
			if (daq_block_commit_due(end, p->w_commit_scans, &p->w_commit_next))
				*commit = 1;
		}
	}
	return 0;
}

/*
 * *stored_failed: the run's storing failed (its BEGIN, its calibration,
 * run or channel rows, its commit: a full disk's refusal), which is the
 * writer's failure, not the run open's own refusal (no session).
 */
static int
w_run_open(struct daq_pipe *p, struct op *op, struct daq_done *d, int *stored_failed,
    struct util_err *e)
{
	struct daq_run_req *rq = op->run;
	struct db_run r = rq->run;
	int64_t id;
	size_t acc_bytes;
	int i, seq;

	if (r.session_id <= 0)
		r.session_id = p->w_session;
	if (r.session_id <= 0)
		return util_err_set(e, NULL, 0, NULL, "no session: start one with tank session new");
	if (r.session_id != p->w_session) {
		p->w_session = r.session_id;
		p->w_last_zero_run = 0;
		p->w_have_zero = 0;
	}
	if (!rq->explicit_zero || r.zero_run_id > 0)
		r.zero_run_id = strcmp(r.kind, "zero") != 0 && p->w_have_zero ? p->w_last_zero_run : 0;
	*stored_failed = 1;
	if (w_begin(p, e) != 0)
		return -1;
	for (i = 0; i < rq->ncal; i++)
		if (db_calibration_put(p->db, &rq->cal[i], rq->cal_text[i], e) != 0)
			return -1;
	if (db_run_open(p->db, &r, &id, &seq, e) != 0)
		return -1;
	for (i = 0; i < rq->nch; i++) {
		struct db_channel c = rq->ch[i];
		c.run_id = id;
		c.idx = i;
		if (!rq->explicit_zero)
			c.zero_volts = rq->zeroed[i] && r.zero_run_id > 0 ? p->w_zero_volts[i] : NAN;
		if (db_channel_add(p->db, &c, e) != 0)
			return -1;
	}
	if (w_commit(p, e) != 0)
		return -1;
	*stored_failed = 0;
	/* the run is durable: set up the writer's state for its data */
	p->w_token = op->token;
	p->w_run_id = id;
	p->w_failed = 0;
	p->w_failed_why[0] = '\0';
	snprintf(p->w_kind, sizeof p->w_kind, "%s", r.kind[0] ? r.kind : "run");
	p->w_zero = strcmp(p->w_kind, "zero") == 0;	/* not a strcmp per sample */
	p->acc_n = 0;
	p->w_stored = 0;
	p->w_durable = 0;
	p->w_lost = 0;
	p->w_lost_note[0] = '\0';
	daq_block_plan(p->o.commit_interval_s, p->o.scan_period_ns,
	    (size_t)p->nch * (size_t)p->elem, &p->w_commit_scans, &p->w_block);
	if (p->o.block_scans > 0)
		p->w_block = p->o.block_scans;
	p->w_commit_next = p->w_commit_scans;
	/*
	 * The block buffer is kept from run to run (B is the same for every
	 * run of a pipeline): freed and taken again at each open, the first
	 * one's mmap raised glibc's mmap threshold past its size, so the next
	 * came from the writer's arena between SQLite's pages and the arena
	 * grew by 220 kB over a day's first hundred runs (16 x 50 kHz).
	 */
	acc_bytes = (size_t)p->w_block * (size_t)p->nch * (size_t)p->elem;
	if (p->acc == NULL || p->acc_bytes != acc_bytes) {
		free(p->acc);
		p->acc_bytes = 0;
		if ((p->acc = malloc(acc_bytes)) == NULL) {
			p->w_run_id = 0;
			return util_err_set(e, NULL, 0, NULL, "out of memory");
		}
		p->acc_bytes = acc_bytes;
		__atomic_add_fetch(&p->s_acc_allocs, 1, __ATOMIC_RELAXED);
	}
	memset(p->wch, 0, sizeof p->wch);
	p->w_speed_idx = -1;
	p->w_speed_cal = NULL;
	p->w_nominal = r.nominal_speed_mps;
	for (i = 0; i < rq->nch; i++) {
		struct util_err ce;
		p->wch[i].conv_ok = calib_conv_parse(&p->wch[i].conv, rq->ch[i].converter,
		    rq->ch[i].range_min, rq->ch[i].range_max, rq->ch[i].maxdata, &ce) == 0;
		if (strcmp(rq->ch[i].quantity, "speed") == 0 && p->w_speed_idx < 0 &&
		    rq->calobj[i] != NULL && strcmp(p->w_kind, "run") == 0 &&
		    !isnan(r.nominal_speed_mps) && r.nominal_speed_mps > 0) {
			p->w_speed_idx = i;
			p->w_speed_cal = rq->calobj[i];
			p->w_speed_to_mps = calib_speed_unit_mps(calib_unit(rq->calobj[i]));
		}
	}
	pthread_mutex_lock(&p->done_mu);
	p->s_token = op->token;
	p->s_committed = 0;
	p->s_wlost = 0;
	pthread_mutex_unlock(&p->done_mu);
	d->run_id = id;
	d->seq = seq;
	d->session_id = r.session_id;
	snprintf(d->run_kind, sizeof d->run_kind, "%s", p->w_kind);
	return 0;
}

/*
 * Store a run's close in one transaction: its status, scans stored and
 * speed, with the disk_full event when storage failed (failed_why: the
 * error, else NULL) and the events_lost event when ev_lost > 0.  The
 * events take the run's session (session 0), not the writer's current
 * one: a retried close may come after "session new".
 */
static int
w_close_write(struct daq_pipe *p, int64_t run_id, const char *status, const char *ended_utc,
    int64_t stored, double speed, const char *failed_why, int whole, int64_t ev_lost,
    const char *lost_note, struct util_err *e)
{
	char why[DB_TEXT_NOTE];

	if (w_begin(p, e) != 0)
		return -1;
	if (db_run_close_at(p->db, run_id, status, stored, speed, ended_utc, e) != 0)
		return -1;
	/* scans a rolled-back operation took with it, whose own event could not be stored then */
	if (lost_note && lost_note[0] && db_event_note(p->db, 0, run_id, "overrun", lost_note, e) != 0)
		return -1;
	if (failed_why) {
		/* The event goes with the close: only now is there room to write it. */
		if (whole)
			snprintf(why, sizeof why, "storage failed at the run's close: its %lld scan%s "
			    "%s stored before it and the close on a retry: %.900s",
			    (long long)stored, util_plural_s((long long)stored),
			    stored == 1 ? "was" : "were", failed_why);
		else
			snprintf(why, sizeof why, "storage failed after %lld scan%s; the rest of the "
			    "run was not stored: %.900s", (long long)stored,
			    util_plural_s((long long)stored), failed_why);
		if (db_event_note(p->db, 0, run_id, "disk_full", why, e) != 0)
			return -1;
	}
	if (ev_lost > 0) {
		/* the close always gets in (KEEP_CLOSE), so this count is never lost */
		snprintf(why, sizeof why, "%lld event%s of this run could not be queued (the buffer "
		    "was full of operations) and %s not recorded; the clip summaries count the "
		    "clip episodes", (long long)ev_lost, util_plural_s((long long)ev_lost),
		    ev_lost == 1 ? "is" : "are");
		if (db_event_note(p->db, 0, run_id, "events_lost", why, e) != 0)
			return -1;
	}
	return w_commit(p, e);
}

/*
 * Retry a close kept by w_run_close, when the writer has no run of its
 * own (its transaction is not to be joined): at most every 0.2 s unless
 * now; quietly, as the failure was said when it happened.
 */
static void
w_close_retry(struct daq_pipe *p, int now)
{
	struct daq_done d;
	struct util_err e;
	double t = util_mono_s();
	int rc;

	if (!p->wp_pending || p->w_run_id != 0 || p->w_in_tx || (!now && t - p->wp_last_try < 0.2))
		return;
	p->wp_last_try = t;
	util_err_clear(&e);
	p->wp_retrying = 1;	/* its commit says storing went on (writer_error_resolved) */
	p->w_gave_up = 0;
	rc = w_close_write(p, p->wp_run_id, p->wp_status, p->wp_ended, p->wp_stored, p->wp_speed,
	    p->wp_why, p->wp_whole, p->wp_ev_lost, p->wp_lost_note, &e);
	p->wp_retrying = 0;
	if (rc != 0) {
		struct db_run r;

		w_rollback(p);
		if (p->w_gave_up) {
			/*
			 * Its wait behind another program's lock gave up: the
			 * close's failure, not "the writer waits", is what holds
			 * (the next retries try once each until the lock is free).
			 */
			pthread_mutex_lock(&p->done_mu);
			snprintf(p->s_error, sizeof p->s_error, "%s", p->wp_said);
			p->s_error_open = 1;
			pthread_mutex_unlock(&p->done_mu);
		}
		/*
		 * Closed meanwhile by another program (a second tankd marks open
		 * runs interrupted): nothing is left to close, and a close kept
		 * for ever would refuse every later run (OP_RUN_OPEN).
		 */
		if (db_run_get(p->db, p->wp_run_id, &r, NULL) != 0 ||
		    strcmp(r.status, DB_RUN_OPEN) == 0)
			return;
		p->wp_pending = 0;
		log_warnx("run %lld was closed %s by another program; its kept close (%s, "
		    "%lld scan%s) is dropped", (long long)p->wp_run_id, r.status, p->wp_status,
		    (long long)p->wp_stored, util_plural_s((long long)p->wp_stored));
		snprintf(p->wp_status, sizeof p->wp_status, "%s", r.status);
		p->wp_stored = r.scan_count;
	} else {
		p->wp_pending = 0;
		log_warnx("run %lld closed on retry: %s, %lld scan%s stored",
		    (long long)p->wp_run_id, p->wp_status, (long long)p->wp_stored,
		    util_plural_s((long long)p->wp_stored));
	}
	/*
	 * The run's end as it is now stored, for whoever asks after the
	 * failure (tank run wait, tank status), which had only the failure.
	 */
	memset(&d, 0, sizeof d);
	d.kind = DAQ_DONE_RUN_CLOSE;
	d.ok = 1;
	d.retried = 1;
	d.run_id = p->wp_run_id;
	d.scans = p->wp_stored;
	d.lost = p->wp_lost;
	d.measured_speed_mps = p->wp_speed;
	snprintf(d.status, sizeof d.status, "%s", p->wp_status);
	snprintf(d.run_kind, sizeof d.run_kind, "%s", p->wp_kind);
	post_done(p, &d);
}

/*
 * An abort or an interruption says more about why a run ended than a full
 * disk does: such a status is kept whatever storage did.
 */
static int
status_says_why(const char *status)
{
	return strcmp(status, DB_RUN_ABORTED) == 0 || strcmp(status, DB_RUN_INTERRUPTED) == 0;
}

static int
w_run_close(struct daq_pipe *p, struct op *op, struct daq_done *d, struct util_err *e)
{
	const char *status;
	char data_why[DB_TEXT_NOTE] = "";
	double speed = NAN;
	int c, failed, rc;

	if (op->token != p->w_token || p->w_run_id == 0)
		return util_err_set(e, NULL, 0, NULL, "the run never opened");
	if (w_flush(p, e) != 0) {
		/* the data could not be stored: close what is there */
		w_data_failed(p, e);
		w_rollback(p);
		p->acc_n = 0;
	} else if (!p->w_failed && p->w_in_tx) {
		/*
		 * The run's data, then its close, in two commits: a close the
		 * database refuses (a statement or a cache spill on a full disk)
		 * rolled back every scan since the last commit with it, so a run
		 * shorter than the commit interval was kept disk_full with none.
		 * A data commit the disk refuses too is the run's data failure
		 * (w_commit_run), as any commit's.
		 */
		w_commit_run(p, e);
	}
	/*
	 * A storage failure wins over a requested ok or overrun (a replay
	 * passes the recorded status): the run is not whole.
	 */
	if (op->status[0] && (!p->w_failed || status_says_why(op->status)))
		status = op->status;
	else if (p->w_failed)
		status = DB_RUN_DISK_FULL;
	else
		status = op->lost > 0 ? DB_RUN_OVERRUN : DB_RUN_OK;
	/*
	 * Nor does a requested ok (a replay's recorded status) hide scans the
	 * buffer could not take: the copy is not whole.
	 */
	if ((op->lost > 0 || p->w_lost > 0) && strcmp(status, DB_RUN_OK) == 0)
		status = DB_RUN_OVERRUN;
	if (p->w_speed_idx >= 0 && p->wch[p->w_speed_idx].speed_n > 0)
		speed = p->wch[p->w_speed_idx].speed_sum / (double)p->wch[p->w_speed_idx].speed_n;
	if (p->w_failed) {
		pthread_mutex_lock(&p->done_mu);
		snprintf(data_why, sizeof data_why, "%s", p->w_failed_why[0] ? p->w_failed_why :
		    p->s_error);
		pthread_mutex_unlock(&p->done_mu);
	}
	/*
	 * The run's data failure ends with its close: the close's commit, or
	 * the retry's, says storing went on (writer_error_resolved).  Left
	 * set, the flag outlived the run until the next one opened, and
	 * nothing stored in between said so.
	 */
	failed = p->w_failed;
	p->w_failed = 0;
	rc = w_close_write(p, p->w_run_id, status, op->ended_utc, p->w_stored, speed,
	    failed ? data_why : NULL, 0, op->ev_lost, p->w_lost_note, e);
	p->w_failed_why[0] = '\0';	/* kept for the close's own lock wait (w_begin) */
	if (rc != 0) {
		/*
		 * Storage failed under the close itself (the disk still full):
		 * the scans of this transaction are not stored (w_stored is back
		 * at the last commit), so the run is disk_full unless told
		 * otherwise.  Keep the close and retry it; the writer is done
		 * with the run either way.
		 */
		char msg[DB_TEXT_NOTE];

		util_err_str(e, msg, sizeof msg);
		w_rollback(p);
		if (p->w_gone) {
			/* no retry can store it: the file is not where anyone will look */
			p->w_run_id = 0;
			p->w_token = 0;
			return -1;
		}
		p->wp_pending = 1;
		p->wp_run_id = p->w_run_id;
		p->wp_stored = p->w_stored;
		p->wp_ev_lost = op->ev_lost;
		p->wp_lost = op->lost + p->w_lost;
		snprintf(p->wp_kind, sizeof p->wp_kind, "%s", p->w_kind);
		p->wp_speed = speed;
		snprintf(p->wp_ended, sizeof p->wp_ended, "%s", op->ended_utc);
		snprintf(p->wp_why, sizeof p->wp_why, "%s", failed ? data_why : msg);
		p->wp_whole = !failed;
		snprintf(p->wp_lost_note, sizeof p->wp_lost_note, "%s", p->w_lost_note);
		p->wp_last_try = util_mono_s();
		snprintf(p->wp_status, sizeof p->wp_status, "%s",
		    status_says_why(status) ? status : DB_RUN_DISK_FULL);
		p->w_run_id = 0;
		p->w_token = 0;
		util_err_set(e, NULL, 0, NULL, "%.700s; the run is closed %s as soon as it can be "
		    "stored (retried meanwhile)", msg, p->wp_status);
		/* as writer_error says it (w_op), to be said again after a lock wait (w_begin) */
		util_err_str(e, p->wp_said, sizeof p->wp_said);
		return -1;
	}
	if (p->w_zero && strcmp(status, DB_RUN_OK) == 0 && p->w_stored > 0) {
		for (c = 0; c < p->nch; c++)
			p->w_zero_volts[c] = p->wch[c].conv_ok ?
			    p->wch[c].zero_sum_v / (double)p->w_stored : NAN;
		p->w_have_zero = 1;
		p->w_last_zero_run = p->w_run_id;
		d->has_zero = 1;
		memcpy(d->zero_volts, p->w_zero_volts, sizeof d->zero_volts);
	}
	d->run_id = p->w_run_id;
	d->scans = p->w_stored;
	d->lost = op->lost + p->w_lost;
	d->measured_speed_mps = speed;
	snprintf(d->status, sizeof d->status, "%s", status);
	snprintf(d->run_kind, sizeof d->run_kind, "%s", p->w_kind);
	p->w_run_id = 0;
	p->w_token = 0;
	return 0;
}

/*
 * An operation stored in the writer's transaction (an event joins it, so
 * it waits for a lock as the data do) failed, and the rollback took the
 * n scans stored since the last commit with it.  They are lost as an
 * overrun's are, and said the same way: an overrun event naming the
 * range, stored at once in a transaction of its own (else with the run's
 * close), and the run closes overrun.  Before, nothing said so: the run
 * closed ok with a gap.  Storing goes on from the scans still held.
 */
static void
w_tx_lost(struct daq_pipe *p, int64_t n, const char *why)
{
	struct db_event ev;
	struct util_err e;
	char range[64], count[40] = "";

	p->w_lost += n;
	/* never durable, as an overrun's: the commit lag leaves them out */
	pthread_mutex_lock(&p->done_mu);
	p->s_wlost = p->w_lost;
	pthread_mutex_unlock(&p->done_mu);
	memset(&ev, 0, sizeof ev);
	ev.run_id = p->w_run_id;
	ev.scan = p->w_tx_first;
	ev.channel_idx = -1;
	snprintf(ev.kind, sizeof ev.kind, "overrun");
	util_range_fmt(range, sizeof range, "scan", (long long)p->w_tx_first,
	    (long long)p->w_tx_end - 1);
	/* the count only where the range is more than one scan (it may hold gaps) */
	if (p->w_tx_end - 1 > p->w_tx_first)
		snprintf(count, sizeof count, " (%lld scan%s)", (long long)n,
		    util_plural_s((long long)n));
	snprintf(ev.detail, sizeof ev.detail, "storing an operation failed in the writer's "
	    "transaction, which was rolled back: %s lost%s: %.700s", range, count, why);
	log_warnx("run %lld: %s", (long long)p->w_run_id, ev.detail);
	util_err_clear(&e);
	if (w_begin(p, &e) == 0 && db_event_add(p->db, &ev, NULL, &e) == 0 && w_commit(p, &e) == 0)
		return;
	w_rollback(p);
	/* one kept for the close (a second such loss is counted in the run's lost scans) */
	if (p->w_lost_note[0] == '\0')
		snprintf(p->w_lost_note, sizeof p->w_lost_note, "%s", ev.detail);
}

/* [debug] writer_delay_ms: tests stand in a slow disk with a sleep. */
static void
w_slow(struct daq_pipe *p)
{
	struct timespec ts = { p->o.writer_delay_ms / 1000,
		(long)(p->o.writer_delay_ms % 1000) * 1000000L };

	if (p->o.writer_delay_ms > 0)
		nanosleep(&ts, NULL);
}

static void
w_op(struct daq_pipe *p, struct op *op)
{
	struct daq_done d;
	struct util_err e;
	int rc = 0, i, own, open_gave_up = 0, open_store_failed = 0;

	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	d.req = op->req;
	d.measured_speed_mps = NAN;
	switch (op->kind) {
	case OP_SESSION:
		d.kind = DAQ_DONE_SESSION;
		/*
		 * In a commit of its own, before its id is given back: joined to
		 * a run's open data transaction it was acknowledged before it
		 * was durable, and went with a later rollback of those data (the
		 * id handed out then named no session).  The run's data so far
		 * are committed first, as at a commit point.
		 */
		rc = p->w_in_tx ? w_commit_run(p, &e) : 0;
		if (rc == 0)
			rc = w_begin(p, &e);
		if (rc == 0)
			rc = db_session_create(p->db, &op->session, &d.session_id, &e);
		if (rc == 0 && op->vehicle)
			rc = db_session_set_vehicle(p->db, d.session_id, op->vehicle, &e);
		if (rc == 0)
			rc = w_commit(p, &e);
		if (rc == 0) {
			p->w_session = d.session_id;
			p->w_have_zero = 0;
			p->w_last_zero_run = 0;
		}
		break;
	case OP_RUN_OPEN:
		d.kind = DAQ_DONE_RUN_OPEN;
		/* a file gone says so, not "the disk is still full?" of a kept close */
		rc = w_in_place(p, &e);
		if (rc == 0)
			w_close_retry(p, 1);	/* the last run's close, before this one opens */
		/*
		 * Only one close is kept: a run opened now, whose close failed
		 * too, would replace it and leave the last run open for good
		 * (later marked interrupted).  A disk that cannot take a close
		 * takes no new run either.
		 */
		if (rc == 0 && p->wp_pending)
			rc = util_err_set(&e, NULL, 0, NULL, "run %lld could not be closed yet (the "
			    "disk is still full?); no run opens until its close is stored",
			    (long long)p->wp_run_id);
		else if (rc == 0) {
			p->w_gave_up = 0;
			rc = w_run_open(p, op, &d, &open_store_failed, &e);
			/*
			 * A run open's own refusals (no session) are its answer
			 * alone; one that gave up behind a lock is the writer's
			 * failure, said in place of "the writer waits", which
			 * stayed until the next commit appended "storing went on",
			 * and so is one its storing met (a full disk refusing the
			 * run's rows), as a data failure is: only the run start's
			 * answer said it, and tank status nothing.
			 */
			open_gave_up = rc != 0 && (p->w_gave_up || open_store_failed);
		}
		if (rc != 0) {
			w_rollback(p);
			p->w_run_id = 0;
			p->w_token = op->token;	/* its data are dropped */
		}
		break;
	case OP_RUN_CLOSE:
		d.kind = DAQ_DONE_RUN_CLOSE;
		rc = w_run_close(p, op, &d, &e);
		break;
	case OP_EVENT:
		d.kind = DAQ_DONE_EVENT;
		if (op->with_run) {
			if (op->token != p->w_token || p->w_run_id == 0)
				break;	/* the run never opened; its failure was reported */
			op->event.run_id = p->w_run_id;
		}
		if (op->event.session_id <= 0 && op->event.run_id <= 0)
			op->event.session_id = p->w_session;
		/* in the writer's transaction, so it waits for a lock as the data do */
		own = !p->w_in_tx;
		rc = w_begin(p, &e);
		if (rc == 0)
			rc = db_event_add(p->db, &op->event, NULL, &e);
		if (rc == 0 && own)
			rc = w_commit(p, &e);
		break;
	case OP_CALIB_HIST:
		d.kind = DAQ_DONE_EVENT;
		if (op->token != p->w_token || p->w_run_id == 0)
			break;	/* the run never opened; its failure was reported */
		own = !p->w_in_tx;
		rc = w_begin(p, &e);
		for (i = 0; rc == 0 && i < op->hist.nrec; i++)
			rc = db_calibration_put(p->db, &op->hist.rec[i], op->hist.rec_text[i], &e);
		if (rc == 0)
			rc = db_calib_history_add(p->db, p->w_run_id, op->hist.channel_idx,
			    op->hist.old_id, op->hist.new_id, op->hist.applied_utc, &e);
		if (rc == 0 && own)
			rc = w_commit(p, &e);
		break;
	case OP_WINDOW:
		d.kind = DAQ_DONE_EVENT;
		if (op->token != p->w_token || p->w_run_id == 0)
			break;	/* the run never opened; its failure was reported */
		own = !p->w_in_tx;
		rc = w_begin(p, &e);
		if (rc == 0)
			rc = db_window_set_operator_at(p->db, p->w_run_id, op->win_t1_s,
			    op->win_t2_s, op->win_set_utc, &e);
		if (rc == 0 && own)
			rc = w_commit(p, &e);
		break;
	case OP_QUIT:
		w_close_retry(p, 1);
		if (p->wp_pending)
			log_warnx("run %lld could not be closed (%s, %lld scan%s stored: %s): it "
			    "stays open and is marked interrupted at the next start",
			    (long long)p->wp_run_id, p->wp_status, (long long)p->wp_stored,
			    util_plural_s((long long)p->wp_stored), p->wp_why);
		break;
	}
	if (rc != 0) {
		/* the run's scans stored since the last commit go with the rollback */
		int64_t lost = p->w_in_tx && p->w_run_id != 0 && !p->w_failed ?
		    p->w_stored - p->w_durable : 0;

		w_rollback(p);
		util_err_str(&e, d.msg, sizeof d.msg);
		if (op->kind != OP_RUN_OPEN || p->w_gone || open_gave_up)
			set_writer_error(p, &e);
		if (lost > 0)
			w_tx_lost(p, lost, d.msg);
	}
	d.ok = rc == 0;
	/* a slow disk is slow for the close's own commit too */
	if (op->kind == OP_RUN_CLOSE)
		w_slow(p);
	/* [debug] session_delay_ms: a session stored slowly with no run before it */
	if (op->kind == OP_SESSION && p->o.session_delay_ms > 0) {
		struct timespec ts = { p->o.session_delay_ms / 1000,
			(long)(p->o.session_delay_ms % 1000) * 1000000L };

		nanosleep(&ts, NULL);
	}
	if (op->kind != OP_QUIT && op->kind != OP_EVENT && op->kind != OP_CALIB_HIST &&
	    op->kind != OP_WINDOW)
		post_done(p, &d);
	op_free(op);
}

/*
 * At the stop, leave the file whole without its -wal: a lab copies the
 * .db alone (a USB stick at the end of a day).  SQLite folds the WAL in
 * at the last connection's close, but a tank reader open then (a tank
 * runs, a report, a sqlite3 session) made tankd not the last, so its last
 * commits stayed in the -wal, and every later read-only open kept it so
 * (db_open leaves a -wal holding commits as found) until a writer opened
 * the file.  In the writer thread, whose signals are blocked, so a
 * SIGTERM does not interrupt the checkpoint's fsync.  A reader inside a
 * read transaction is waited for (a busy timeout) and may keep the WAL
 * from starting over, which loses nothing when the file has every commit;
 * one whose snapshot is older than the last commit keeps those commits
 * in the -wal, and that is said: the file must then go with its -wal.
 */
static void
w_checkpoint(struct daq_pipe *p)
{
	struct util_err e;
	int left;

	if (p->w_gone)
		return;	/* nobody will read the file tankd has open */
	util_err_clear(&e);
	if (db_checkpoint(p->db, &left, &e) != 0) {
		char buf[DB_TEXT_NOTE];

		log_warnx("writer: %s; %s-wal holds what the file lacks: copy the two together",
		    util_err_str(&e, buf, sizeof buf), db_path(p->db));
	} else if (left != 0) {
		log_warnx("writer: %s: another connection (a reader inside a read transaction "
		    "begun before the last commit, or another checkpoint) kept %s of the WAL's "
		    "commits out of the file: %s-wal holds them, so copy the two together (the file "
		    "alone is not a whole database); the next tankd, or any program that writes "
		    "the file, folds them in", db_path(p->db), left > 0 ? "some" : "perhaps all",
		    db_path(p->db));
	}
}

static void *
writer_main(void *arg)
{
	struct daq_pipe *p = arg;
	struct daq_item it;
	struct util_err e;
	int quit = 0, commit;

	while (!quit) {
		if (daq_ring_pop(p->ring, &it, 0.25) == 0) {
			w_close_retry(p, 0);
			continue;
		}
		commit = 0;
		util_err_clear(&e);
		if (it.kind == DAQ_ITEM_DATA) {
			if (w_data(p, &it, &commit, &e) != 0) {
				w_data_failed(p, &e);
				w_rollback(p);
				p->acc_n = 0;
				commit = 0;
			}
			daq_ring_release(p->ring);
		} else {
			struct op *op = it.op;
			daq_ring_release(p->ring);
			quit = op->kind == OP_QUIT;
			w_op(p, op);
		}
		if (commit) {
			w_commit_run(p, &e);
			w_slow(p);
		}
	}
	w_rollback(p);
	w_checkpoint(p);
	return NULL;
}

/* ---- acquisition side ---- */

/* Publish the data slot being filled, if it holds scans. */
static void
stg_publish(struct daq_pipe *p)
{
	if (p->stg == NULL || p->stg_n == 0)
		return;
	/* never fails: the slot is staged */
	daq_ring_data_push(p->ring, p->stg_token, p->stg_first, (uint32_t)p->stg_n);
	p->stg = NULL;
	p->stg_n = 0;
}

/* Queue op leaving keep slots free (KEEP_*); on failure op is freed. */
static int
push_op(struct daq_pipe *p, struct op *op, size_t keep, uint32_t *req, struct util_err *err)
{
	/* Once pushed, op belongs to the writer, which may free it at once. */
	uint32_t r = ++p->next_req;

	/*
	 * The scans before it go first: an operation queued while a slot is
	 * staged goes ahead of it (ring.h).  Not from inside daq_pipe_scans,
	 * whose clip and overrun events go with the scans being taken.
	 */
	if (!p->stg_hold)
		stg_publish(p);
	op->req = r;
	if (daq_ring_op_push(p->ring, op, keep) != 0) {
		op_free(op);
		return util_err_set(err, NULL, 0, NULL,
		    "the writer is %zu operations behind; try again", (size_t)OP_RESERVE);
	}
	if (req)
		*req = r;
	return 0;
}

void
daq_block_plan(double commit_interval_s, int64_t scan_period_ns, size_t row_bytes,
    int64_t *commit_scans, int64_t *block_scans)
{
	int64_t c, b, parts;

	c = scan_period_ns > 0 ? (int64_t)llround(commit_interval_s * 1e9 / (double)scan_period_ns) : 1;
	if (c < 1)
		c = 1;
	if (row_bytes == 0)
		row_bytes = 1;
	b = (int64_t)(DAQ_BLOCK_ROW_MAX / row_bytes);
	if (b < 1)
		b = 1;
	/* equal parts, so the last block of an interval is not a sliver */
	parts = (c + b - 1) / b;
	*commit_scans = c;
	*block_scans = (c + parts - 1) / parts;
}

int
daq_block_commit_due(int64_t end, int64_t commit_scans, int64_t *next)
{
	if (end < *next)
		return 0;
	*next = (end / commit_scans + 1) * commit_scans;
	return 1;
}

/* The slots a paced producer's buffer needs for one read and every clip event of a run. */
static size_t
room_floor_slots(int nch)
{
	return OP_RESERVE + 1 + (size_t)nch * CLIP_EVENTS_MAX + DAQ_PIPE_PACED_READ / CHUNK_SCANS;
}

/*
 * Take the database for this pipeline alone: an exclusive flock on the
 * file.  A second tankd on the same file (another config, another socket)
 * marked the first one's run being recorded `interrupted` ("crash or power
 * loss") at its start, and the first one's close was then refused.  flock
 * is not the POSIX lock SQLite takes on the file, so the two do not meet;
 * but closing any descriptor of the file drops SQLite's POSIX locks of the
 * process, so this one is closed only after the connection is.  The
 * kernel drops the lock when the process dies (kill -9, a crash).
 *
 * Taken before db_open, which writes (the WAL switch, a migration, an
 * empty file made a towtank database): taken after it, a second tankd
 * had changed the first one's file before it found the lock.  A file not
 * there yet is made here, empty (*made), with SQLite's mode (0644 less
 * the umask): db_open makes an empty file a towtank database, as it does
 * a new one, and the lock is on that file from the start.
 */
static int
pipe_lock(struct daq_pipe *p, const char *path, int *made, struct util_err *err)
{
	*made = 0;
	p->lock_fd = open(path, O_RDONLY | O_CLOEXEC);
	if (p->lock_fd < 0 && errno == ENOENT) {
		p->lock_fd = open(path, O_RDONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
		if (p->lock_fd >= 0)
			*made = 1;
		else if (errno == EEXIST)	/* made meanwhile by another: its lock decides */
			p->lock_fd = open(path, O_RDONLY | O_CLOEXEC);
	}
	if (p->lock_fd < 0)
		return util_err_set(err, path, 0, NULL, "cannot open the database to lock it: %s",
		    strerror(errno));
	if (flock(p->lock_fd, LOCK_EX | LOCK_NB) == 0)
		return 0;
	if (errno == EWOULDBLOCK)
		return util_err_set(err, path, 0, NULL, "another tankd or tank replay is "
		    "recording into this database (it holds the file's lock); one at a time");
	return util_err_set(err, path, 0, NULL, "cannot lock the database: %s", strerror(errno));
}

int
daq_pipe_open(const struct daq_pipe_opts *o, struct daq_pipe **out, struct util_err *err)
{
	struct daq_pipe *p;
	sigset_t wmask, omask;
	size_t slots;
	int cnt = 0, i, rc, made = 0;

	*out = NULL;
	if (o->nchan < 1 || o->nchan > DAQ_MAX_CHANNELS || o->scan_period_ns <= 0)
		return util_err_set(err, NULL, 0, NULL, "pipeline: bad channel count or period");
	if ((p = calloc(1, sizeof *p)) == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	p->o = *o;
	p->nch = o->nchan;
	p->elem = o->sample_bytes == 2 ? 2 : 4;
	p->done_pipe[0] = p->done_pipe[1] = -1;
	p->lock_fd = -1;
	pthread_mutex_init(&p->done_mu, NULL);
	for (i = 0; i < DAQ_MAX_CHANNELS; i++)
		p->clip_start[i] = -1;
	p->done_cap = DONE_FIRST;
	if ((p->latest = calloc((size_t)p->nch, sizeof *p->latest)) == NULL ||
	    (p->done = malloc(p->done_cap * sizeof *p->done)) == NULL) {
		util_err_set(err, NULL, 0, NULL, "out of memory");
		goto fail;
	}
	/* before anything is written: the file and its open runs may be another tankd's */
	if (pipe_lock(p, o->db_path, &made, err) != 0)
		goto fail;
	if (db_open(o->db_path, DB_OPEN_CREATE | DB_OPEN_APPENDER, o->busy_ms, &p->db, err) != 0)
		goto fail;
	if (o->mark_interrupted) {
		if (db_run_mark_interrupted(p->db, &cnt, err) != 0)
			goto fail;
		p->s_interrupted = cnt;
		if (cnt > 0)
			log_warnx("%d run(s) open at the last stop marked interrupted", cnt);
	}
	db_session_last(p->db, &p->w_session, NULL);
	p->w_session0 = p->w_session;
	if (p->w_session > 0 && db_run_last_seq(p->db, p->w_session, &p->w_seq0, err) != 0)
		goto fail;
	if (db_run_last_id(p->db, &p->w_run0, err) != 0)
		goto fail;
	/*
	 * A live source's slot, left staged after a read, goes to the writer
	 * once full, and a slot holds a commit interval's scans (at most
	 * CHUNK_SCANS), so the writer waits for no more than that; the slots
	 * are counted in such slots, so buffer_s holds buffer_s of scans
	 * whatever the reads.  Slots of CHUNK_SCANS counted for fewer scans
	 * each had held CHUNK_SCANS / C times buffer_s of storage (16 ch at
	 * 1 kHz, 0.01 s commits, 30 s: 24.6 MB for 0.96 MB of scans).  A
	 * replay's reads fill whole slots of CHUNK_SCANS (its room is counted
	 * in them).
	 */
	p->chunk = CHUNK_SCANS;
	if (!o->paced) {
		double c = ceil(o->commit_interval_s * 1e9 / (double)o->scan_period_ns);
		if (c < (double)CHUNK_SCANS)
			p->chunk = c >= 1.0 ? (size_t)c : 1;
	}
	slots = (size_t)ceil(o->buffer_s * 1e9 / (double)o->scan_period_ns / (double)p->chunk);
	if (slots < 4)
		slots = 4;
	/*
	 * A replay behind a buffer_s that gave fewer slots than its channels'
	 * clip events read a few scans at a time (8 at 16 x 50 kHz and 0.5 s:
	 * 3.7 times the wall time of a 1 s buffer); a replay waits instead of
	 * dropping, so the buffer's length buys it nothing but this.
	 */
	if (o->paced && slots < room_floor_slots(o->nchan))
		slots = room_floor_slots(o->nchan);
	slots += OP_RESERVE;
	if (daq_ring_new(slots, OP_RESERVE, p->chunk, p->nch, p->elem, &p->ring) != 0) {
		util_err_set(err, NULL, 0, NULL, "cannot allocate a %zu-slot buffer", slots);
		goto fail;
	}
	if (pipe(p->done_pipe) != 0 || fcntl(p->done_pipe[0], F_SETFL, O_NONBLOCK) != 0 ||
	    fcntl(p->done_pipe[1], F_SETFL, O_NONBLOCK) != 0 ||
	    fcntl(p->done_pipe[0], F_SETFD, FD_CLOEXEC) != 0 ||
	    fcntl(p->done_pipe[1], F_SETFD, FD_CLOEXEC) != 0) {
		util_err_set(err, NULL, 0, NULL, "pipe: %s", strerror(errno));
		goto fail;
	}
	/*
	 * The writer starts with the signals its owner handles blocked, so they
	 * are delivered to the owner's poll loop and never interrupt the
	 * writer inside SQLite: the handlers run without SA_RESTART, and an
	 * fdatasync or write that returned EINTR there would be taken for a
	 * storage failure (the run closed disk_full).  The owner's own mask
	 * is put back at once.
	 */
	sigemptyset(&wmask);
	sigaddset(&wmask, SIGTERM);
	sigaddset(&wmask, SIGINT);
	sigaddset(&wmask, SIGHUP);
	pthread_sigmask(SIG_BLOCK, &wmask, &omask);
	rc = pthread_create(&p->writer, NULL, writer_main, p);
	pthread_sigmask(SIG_SETMASK, &omask, NULL);
	if (rc != 0) {
		util_err_set(err, NULL, 0, NULL, "cannot start the writer thread");
		goto fail;
	}
	p->writer_started = 1;
	*out = p;
	return 0;
fail:
	daq_ring_free(p->ring);
	db_close(p->db);
	if (p->lock_fd >= 0) {
		struct stat a, b;

		/* the empty file pipe_lock made, still empty and at the path: not left behind */
		if (made && fstat(p->lock_fd, &a) == 0 && a.st_size == 0 &&
		    stat(o->db_path, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev)
			unlink(o->db_path);
		close(p->lock_fd);	/* after the connection: see pipe_lock */
	}
	if (p->done_pipe[0] >= 0)
		close(p->done_pipe[0]);
	if (p->done_pipe[1] >= 0)
		close(p->done_pipe[1]);
	free(p->latest);
	free(p->done);
	pthread_mutex_destroy(&p->done_mu);
	free(p);
	return -1;
}

/*
 * A run event that nobody else is told about could not be queued: count
 * it (the run's close records the count) and say so once a run.
 */
static void
event_lost(struct daq_pipe *p, const char *kind, int64_t scan)
{
	if (p->ev_lost++ == 0)
		log_warnx("a %s event at scan %lld could not be queued (the buffer is full of "
		    "operations); the run's close records how many were lost", kind, (long long)scan);
}

/*
 * Queue event e (run: of the active run) leaving keep slots free; a run
 * event that fails with err NULL is counted (event_lost).
 */
static int
queue_event(struct daq_pipe *p, int run, const struct db_event *e, size_t keep, int as_given,
    struct util_err *err)
{
	struct op *op;
	int rc;

	if (run && !p->active)
		run = 0;
	if ((op = calloc(1, sizeof *op)) == NULL)
		rc = util_err_set(err, NULL, 0, NULL, "out of memory");
	else {
		op->kind = OP_EVENT;
		op->event = *e;
		op->with_run = run;
		op->token = p->token;
		if (run && op->event.scan < 0 && !as_given)
			op->event.scan = p->next_scan;
		rc = push_op(p, op, keep, NULL, err);
	}
	if (rc != 0 && run && err == NULL)
		event_lost(p, e->kind, e->scan >= 0 ? e->scan : p->next_scan);
	return rc;
}

static void
end_drop(struct daq_pipe *p)
{
	struct db_event e;
	char range[64];

	if (!p->in_drop)
		return;
	p->in_drop = 0;
	memset(&e, 0, sizeof e);
	e.scan = p->drop_start;
	e.channel_idx = -1;
	snprintf(e.kind, sizeof e.kind, "overrun");
	snprintf(e.detail, sizeof e.detail, "buffer full (writer behind storage): %s lost",
	    util_range_fmt(range, sizeof range, "scan", (long long)p->drop_start,
	    (long long)p->next_scan - 1));
	if (queue_event(p, 1, &e, KEEP_OP, 0, NULL) != 0)
		log_warnx("overrun event lost too: %s", e.detail);
}

static void
end_clips(struct daq_pipe *p, int summary)
{
	char d[300];
	int c;

	for (c = 0; c < p->nch; c++) {
		if (p->clip_start[c] >= 0)
			p->clip_start[c] = -1;
		if (summary && p->clip_total[c] > 0) {
			int n = snprintf(d, sizeof d, "channel %d clipped (raw 0 or maxdata) in %lld "
			    "scans of the run", c, (long long)p->clip_total[c]);
			if (p->clip_unrec[c] > 0 && n > 0 && (size_t)n < sizeof d)
				snprintf(d + n, sizeof d - (size_t)n, "; %d clip episode events could not "
				    "be queued (the buffer was full of operations)", p->clip_unrec[c]);
			daq_pipe_event(p, 1, c, "clip", d, NULL);
		}
		p->clip_total[c] = 0;
		p->clip_events[c] = 0;
		p->clip_unrec[c] = 0;
	}
}

static void
check_clip(struct daq_pipe *p, const uint32_t *s, int64_t scan)
{
	int c;

	for (c = 0; c < p->nch; c++) {
		int clip = s[c] == 0 || s[c] == p->maxdata[c];
		if (clip) {
			p->clip_total[c]++;
			if (p->clip_start[c] < 0) {
				p->clip_start[c] = scan;
				if (p->clip_events[c] < CLIP_EVENTS_MAX) {
					struct db_event e;
					memset(&e, 0, sizeof e);
					e.scan = scan;
					e.channel_idx = c;
					snprintf(e.kind, sizeof e.kind, "clip");
					snprintf(e.detail, sizeof e.detail,
					    "channel %d at raw %lu (%s of the range)%s", c,
					    (unsigned long)s[c], s[c] == 0 ? "bottom" : "top",
					    p->clip_events[c] + 1 == CLIP_EVENTS_MAX ?
					    "; further clip episodes of this channel are counted "
					    "in the run's summary only" : "");
					/* in bulk from inside a chunk: never at the summaries' cost */
					if (queue_event(p, 1, &e, KEEP_CLIP, 0, NULL) != 0)
						p->clip_unrec[c]++;
				}
				p->clip_events[c]++;
			}
		} else if (p->clip_start[c] >= 0)
			p->clip_start[c] = -1;
	}
}

/* Whether a channel's clip episode is open (the check then goes scan by scan). */
static int
clip_episode_open(const struct daq_pipe *p)
{
	int c;

	for (c = 0; c < p->nch; c++)
		if (p->clip_start[c] >= 0)
			return 1;
	return 0;
}

/*
 * n counts (m scans) from the source into the staging slot at d, and
 * whether one of them may be at its channel's limit (0 or maxdata), in
 * one pass: this ran as a copy and then a second loop over every count
 * with a lookup of its channel's maxdata, a quarter of tank replay's
 * instructions at 16 ch x 50 kHz.  Where every channel has one maxdata
 * (p->maxdata_same: one board, the sim, a recording of one converter)
 * the counts are one flat run and the test is one maximum, of count - 1
 * (unsigned, so a 0 wraps to the top) against maxdata - 1: it is true
 * for a count of 0 or maxdata, and for one above maxdata, for which the
 * scan-by-scan check (check_clip, exact) then finds nothing.  The flat
 * loops run to a multiple of 16 and then the rest, so that gcc's -O2
 * vectorises them (it does not where a loop would need a scalar tail).
 */
static int
stage_counts(const struct daq_pipe *p, void *restrict d, const uint32_t *restrict src, size_t m)
{
	size_t n = m * (size_t)p->nch, n16 = n & ~(size_t)15, i;
	uint32_t lim1 = p->maxdata_one - 1u, top = 0;
	unsigned hit = 0;
	int c, nch = p->nch;

	if (p->elem == 2) {
		/*
		 * A source of 2-byte samples gives counts of 16 bits (a board's
		 * sampl_t, a 2-byte recording, the sim's 16-bit converter):
		 * narrowing keeps every one.  Were one wider, it is kept at
		 * 0xffff, above every such channel's maxdata or at it, so the
		 * writer refuses it or it shows as a clip as the wider count
		 * would have.
		 */
		uint16_t *restrict d16 = d;

		if (p->maxdata_same) {
			for (i = 0; i < n16; i++) {
				uint32_t v = src[i], w = v - 1u;
				top = w > top ? w : top;
				d16[i] = v > 0xffffu ? 0xffffu : (uint16_t)v;
			}
			for (; i < n; i++) {
				uint32_t v = src[i], w = v - 1u;
				top = w > top ? w : top;
				d16[i] = v > 0xffffu ? 0xffffu : (uint16_t)v;
			}
			return top >= lim1;
		}
		for (i = 0; i < n; i += (size_t)nch)
			for (c = 0; c < nch; c++) {
				uint32_t v = src[i + (size_t)c];
				hit |= (unsigned)(v == 0) | (unsigned)(v == p->maxdata[c]);
				d16[i + (size_t)c] = v > 0xffffu ? 0xffffu : (uint16_t)v;
			}
		return hit != 0;
	}
	memcpy(d, src, n * sizeof *src);
	if (p->maxdata_same) {
		for (i = 0; i < n16; i++) {
			uint32_t w = src[i] - 1u;
			top = w > top ? w : top;
		}
		for (; i < n; i++) {
			uint32_t w = src[i] - 1u;
			top = w > top ? w : top;
		}
		return top >= lim1;
	}
	for (i = 0; i < n; i += (size_t)nch)
		for (c = 0; c < nch; c++)
			hit |= (unsigned)(src[i + (size_t)c] == 0) |
			    (unsigned)(src[i + (size_t)c] == p->maxdata[c]);
	return hit != 0;
}

int
daq_pipe_session(struct daq_pipe *p, const struct db_session *s, uint32_t *req,
    struct util_err *err)
{
	return daq_pipe_session_copy(p, s, NULL, req, err);
}

int
daq_pipe_session_copy(struct daq_pipe *p, const struct db_session *s, const char *vehicle_ini,
    uint32_t *req, struct util_err *err)
{
	struct op *op = calloc(1, sizeof *op);

	if (op == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	op->kind = OP_SESSION;
	op->session = *s;
	if (vehicle_ini && (op->vehicle = strdup(vehicle_ini)) == NULL) {
		free(op);
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	}
	return push_op(p, op, KEEP_OP, req, err);
}

int
daq_pipe_run_open(struct daq_pipe *p, const struct daq_run_req *rq, uint32_t *req,
    struct util_err *err)
{
	struct op *op, *cop;
	uint32_t oreq = 0;
	int i;

	if (p->active)
		return util_err_set(err, NULL, 0, NULL, "a run is already being recorded");
	if (rq->nch != p->nch)
		return util_err_set(err, NULL, 0, NULL, "run has %d channel%s, the source %d",
		    rq->nch, util_plural_s(rq->nch), p->nch);
	/* the close is allocated now, so closing the run cannot fail for memory */
	free(p->close_op);
	p->close_op = NULL;
	if ((cop = calloc(1, sizeof *cop)) == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	if ((op = calloc(1, sizeof *op)) == NULL || (op->run = malloc(sizeof *op->run)) == NULL) {
		free(op);
		free(cop);
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	}
	*op->run = *rq;
	for (i = 0; i < rq->ncal; i++)
		op->run->cal_text[i] = NULL;
	for (i = 0; i < rq->ncal; i++)
		if ((op->run->cal_text[i] = strdup(rq->cal_text[i] ? rq->cal_text[i] : "")) == NULL) {
			while (i-- > 0)
				free((char *)op->run->cal_text[i]);
			free(op->run);
			free(op);
			free(cop);
			return util_err_set(err, NULL, 0, NULL, "out of memory");
		}
	op->kind = OP_RUN_OPEN;
	op->token = p->token + 1;
	if (push_op(p, op, KEEP_OP, &oreq, err) != 0) {
		free(cop);
		return -1;
	}
	if (req)
		*req = oreq;
	p->open_req = oreq;
	p->close_op = cop;
	p->token++;
	p->active = 1;
	p->ev_lost = 0;
	p->next_scan = 0;
	p->max_scans = rq->max_scans;
	p->lost = 0;
	p->skipped = 0;
	p->in_drop = 0;
	p->overrun = 0;
	for (i = 0; i < p->nch; i++) {
		p->maxdata[i] = rq->ch[i].maxdata;
		p->clip_start[i] = -1;
		p->clip_total[i] = 0;
		p->clip_events[i] = 0;
		p->clip_unrec[i] = 0;
	}
	p->maxdata_one = p->maxdata[0];
	p->maxdata_same = 1;
	for (i = 1; i < p->nch; i++)
		if (p->maxdata[i] != p->maxdata_one)
			p->maxdata_same = 0;
	return 0;
}

int
daq_pipe_run_close(struct daq_pipe *p, const char *status, uint32_t *req, struct util_err *err)
{
	return daq_pipe_run_close_at(p, status, NULL, req, err);
}

int
daq_pipe_run_close_at(struct daq_pipe *p, const char *status, const char *ended_utc,
    uint32_t *req, struct util_err *err)
{
	struct op *op;

	if (!p->active)
		return util_err_set(err, NULL, 0, NULL, "no run is being recorded");
	end_drop(p);
	end_clips(p, 1);
	op = p->close_op;
	p->close_op = NULL;
	if (op == NULL && (op = calloc(1, sizeof *op)) == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	op->kind = OP_RUN_CLOSE;
	op->token = p->token;
	op->lost = p->lost;
	op->ev_lost = p->ev_lost;
	if (p->ev_lost > 0)
		log_warnx("run closing: %lld of its events could not be queued and are not recorded",
		    (long long)p->ev_lost);
	if (status)
		snprintf(op->status, sizeof op->status, "%s", status);
	if (ended_utc)
		snprintf(op->ended_utc, sizeof op->ended_utc, "%s", ended_utc);
	/* the last slot: nothing else takes it while the run is active (KEEP_OP) */
	if (push_op(p, op, KEEP_CLOSE, req, err) != 0)
		return -1;
	p->active = 0;
	return 0;
}

int
daq_pipe_event_row(struct daq_pipe *p, int run, const struct db_event *e, struct util_err *err)
{
	return queue_event(p, run, e, KEEP_OP, 1, err);
}

int
daq_pipe_calib_history(struct daq_pipe *p, const struct db_calib_hist_copy *h, struct util_err *err)
{
	struct op *op;
	int i;

	if (!p->active)
		return util_err_set(err, NULL, 0, NULL, "a calibration history row needs a run");
	if (h->nrec < 0 || h->nrec > 2)
		return util_err_set(err, NULL, 0, NULL, "calibration history: %d records", h->nrec);
	if ((op = calloc(1, sizeof *op)) == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	op->kind = OP_CALIB_HIST;
	op->token = p->token;
	op->hist = *h;
	op->hist.nrec = 0;
	for (i = 0; i < h->nrec; i++) {
		if ((op->hist.rec_text[i] = strdup(h->rec_text[i] ? h->rec_text[i] : "")) == NULL) {
			op_free(op);
			return util_err_set(err, NULL, 0, NULL, "out of memory");
		}
		op->hist.nrec = i + 1;
	}
	return push_op(p, op, KEEP_OP, NULL, err);
}

int
daq_pipe_window(struct daq_pipe *p, double t1_s, double t2_s, const char *set_utc,
    struct util_err *err)
{
	struct op *op;

	if (!p->active)
		return util_err_set(err, NULL, 0, NULL, "an operator's window needs a run");
	if ((op = calloc(1, sizeof *op)) == NULL)
		return util_err_set(err, NULL, 0, NULL, "out of memory");
	op->kind = OP_WINDOW;
	op->token = p->token;
	op->win_t1_s = t1_s;
	op->win_t2_s = t2_s;
	snprintf(op->win_set_utc, sizeof op->win_set_utc, "%s", set_utc ? set_utc : "");
	return push_op(p, op, KEEP_OP, NULL, err);
}

int
daq_pipe_event(struct daq_pipe *p, int run, int channel_idx, const char *kind,
    const char *detail, struct util_err *err)
{
	struct db_event e;

	memset(&e, 0, sizeof e);
	e.scan = -1;
	e.channel_idx = channel_idx;
	if (strlen(kind) >= sizeof e.kind || strlen(detail) >= sizeof e.detail)
		return util_err_set(err, NULL, 0, NULL, "event text too long");
	snprintf(e.kind, sizeof e.kind, "%s", kind);
	snprintf(e.detail, sizeof e.detail, "%s", detail);
	return queue_event(p, run, &e, KEEP_OP, 0, err);
}

void
daq_pipe_run_abandon(struct daq_pipe *p, uint32_t open_req)
{
	/*
	 * A replay queues the next run's open before this completion is
	 * read: that run, active now, is not the one that failed.
	 */
	if (open_req != p->open_req)
		return;
	p->active = 0;
	free(p->close_op);
	p->close_op = NULL;
}

int
daq_pipe_active(const struct daq_pipe *p)
{
	return p->active;
}

/* m scans the ring could not take: lost, and said so (an overrun event at end_drop). */
static void
drop_scans(struct daq_pipe *p, size_t m)
{
	if (!p->in_drop) {
		p->in_drop = 1;
		p->drop_start = p->next_scan;
		p->overrun = 1;
	}
	p->lost += (int64_t)m;
	p->next_scan += (int64_t)m;
}

size_t
daq_pipe_scans(struct daq_pipe *p, const uint32_t *scans, size_t n, int64_t first_scan,
    uint32_t *closed_req)
{
	size_t take = n, done = 0, chunk = p->chunk, k, m, elem_off;
	const uint32_t *src;
	int at_limit;
	void *slot;

	if (n > 0) {
		memcpy(p->latest, scans + (n - 1) * (size_t)p->nch, (size_t)p->nch * sizeof *scans);
		p->have_latest = 1;
	}
	if (!p->active)
		return n;
	if (first_scan >= 0 && first_scan > p->next_scan) {
		/*
		 * The source skipped scans (a replayed gap): no data there.  A
		 * run with a planned length ends at it, so a gap past the end
		 * skips to the end only: max_scans - next_scan went negative
		 * and, made a size_t, took scans far past the read's n.
		 */
		int64_t to = p->max_scans > 0 && first_scan > p->max_scans ? p->max_scans : first_scan;

		end_drop(p);
		/*
		 * A slot partly filled holds scans up to the gap: published as
		 * it is, else the scans after it went on in the same slot, stored
		 * from its first index on, not at their own (a producer that is
		 * not paced; a paced one's slot is published after each read).
		 */
		stg_publish(p);
		p->skipped += to - p->next_scan;
		p->next_scan = to;
	}
	if (p->max_scans > 0 && (int64_t)take > p->max_scans - p->next_scan)
		take = (size_t)(p->max_scans - p->next_scan);
	p->stg_hold = 1;
	while (done < take) {
		if (p->stg == NULL) {
			if ((slot = daq_ring_data_slot(p->ring)) == NULL) {
				/* full: these scans are lost, and said so */
				m = take - done < chunk ? take - done : chunk;
				drop_scans(p, m);
				done += m;
				continue;
			}
			end_drop(p);
			p->stg = slot;
			p->stg_n = 0;
			p->stg_first = p->next_scan;
			p->stg_token = p->token;
		}
		m = take - done < chunk - p->stg_n ? take - done : chunk - p->stg_n;
		src = scans + done * (size_t)p->nch;
		/* scan by scan only where a count is at a limit or an episode is open */
		elem_off = p->stg_n * (size_t)p->nch * (size_t)p->elem;
		at_limit = stage_counts(p, (unsigned char *)p->stg + elem_off, src, m);
		if (at_limit || clip_episode_open(p))
			for (k = 0; k < m; k++)
				check_clip(p, src + k * (size_t)p->nch, p->next_scan + (int64_t)k);
		p->stg_n += m;
		p->next_scan += (int64_t)m;
		done += m;
		/* a replay's room is counted in slots: each read's scans go at once */
		if (p->stg_n == chunk || p->o.paced)
			stg_publish(p);
	}
	p->stg_hold = 0;
	if (p->max_scans > 0 && p->next_scan >= p->max_scans) {
		uint32_t req = 0;
		daq_pipe_run_close(p, NULL, &req, NULL);
		if (closed_req)
			*closed_req = req;
	}
	return take;
}

int
daq_pipe_latest(struct daq_pipe *p, uint32_t *scan)
{
	if (!p->have_latest)
		return 0;
	memcpy(scan, p->latest, (size_t)p->nch * sizeof *scan);
	return 1;
}

void
daq_pipe_stats(struct daq_pipe *p, struct daq_pipe_stats *st)
{
	int64_t wlost;

	memset(st, 0, sizeof *st);
	st->active = p->active;
	st->run_scans = p->next_scan;
	st->max_scans = p->max_scans;
	st->lost = p->lost;
	st->overrun = p->overrun;
	daq_ring_fill(p->ring, &st->ring_used, &st->ring_slots);
	st->ring_bytes = daq_ring_store_bytes(p->ring);
	/*
	 * Over the slots data may take: over all of them, a full buffer read
	 * 0.28 (25 data slots of 89 at 1 kHz and 5 s) while scans were lost.
	 * Operations may take the reserve too, so the figure is held at 1.
	 */
	if (st->ring_slots > OP_RESERVE)
		st->fill = (double)st->ring_used / (double)(st->ring_slots - OP_RESERVE);
	if (st->fill > 1.0)
		st->fill = 1.0;
	pthread_mutex_lock(&p->done_mu);
	st->committed_scans = p->s_token == p->token ? p->s_committed : 0;
	wlost = p->s_token == p->token ? p->s_wlost : 0;
	snprintf(st->writer_error, sizeof st->writer_error, "%s", p->s_error);
	st->interrupted_at_open = p->s_interrupted;
	st->done_slots = p->done_cap;
	st->done_lost_oom = p->s_done_lost;
	st->block_buf_allocs = __atomic_load_n(&p->s_acc_allocs, __ATOMIC_RELAXED);
	pthread_mutex_unlock(&p->done_mu);
	if (p->active)
		st->commit_lag_s = (double)(p->next_scan - p->lost - p->skipped - wlost -
		    st->committed_scans) *
		    (double)p->o.scan_period_ns * 1e-9;
}

/*
 * A read's scans take ceil(n / p->chunk) data slots (CHUNK_SCANS for a
 * paced producer, the one this is for), each staged only
 * while more than OP_RESERVE slots are free, and every clip episode they
 * start takes an op slot on the way (check_clip, while more than KEEP_CLIP
 * beyond the staged chunk are free).  The room must leave space for the
 * episode events still possible in the run, or a replay of a clip storm
 * (16 channels x 10 episodes can start in one chunk) had its events fill
 * the slots its own later chunks were promised: those were dropped (an
 * overrun) and the events not queued, in a copy of a file that forced
 * neither.
 */
size_t
daq_pipe_room(struct daq_pipe *p)
{
	size_t used, slots, free_slots, avail, ev = 0;
	const size_t read_chunks = DAQ_PIPE_PACED_READ / p->chunk;
	int c;

	/* a producer that reads by the room reads whole slots: none is left part filled */
	stg_publish(p);
	daq_ring_fill(p->ring, &used, &slots);
	if (used + OP_RESERVE + 1 >= slots)
		return 0;
	free_slots = slots - used;
	/* one slot is kept back: a partly filled chunk takes a whole slot */
	avail = free_slots - OP_RESERVE - 1;
	for (c = 0; p->active && c < p->nch; c++)
		if (p->clip_events[c] < CLIP_EVENTS_MAX)
			ev += (size_t)(CLIP_EVENTS_MAX - p->clip_events[c]);
	/*
	 * A buffer that holds a whole read beside the events offers one or
	 * nothing: pieces offered as single slots freed filled the ring with
	 * chunks of a few scans, each a slot, and kept it full.
	 */
	if (slots - OP_RESERVE - 1 >= ev + read_chunks)
		return avail >= ev + read_chunks ? (avail - ev) * p->chunk : 0;
	if (avail > ev)
		return (avail - ev) * p->chunk;
	/*
	 * Too few for several chunks and every possible event: one chunk,
	 * staged first, whose events take free slots down to KEEP_CLIP + 1
	 * (the staged one), at most nch of them a scan.  Never 0 while the
	 * writer drains (an empty ring has more than OP_RESERVE + KEEP_CLIP +
	 * DAQ_MAX_CHANNELS slots), so a replay waits but always moves.
	 */
	if (ev <= free_slots - KEEP_CLIP - 2)
		return p->chunk;
	return (free_slots - KEEP_CLIP - 2) / (size_t)p->nch;
}

int64_t
daq_pipe_last_session(const struct daq_pipe *p)
{
	return p->w_session0;
}

int
daq_pipe_last_seq(const struct daq_pipe *p)
{
	return p->w_seq0;
}

int64_t
daq_pipe_last_run(const struct daq_pipe *p)
{
	return p->w_run0;
}

void
daq_pipe_close(struct daq_pipe *p, const char *status)
{
	struct op *op;

	if (p == NULL)
		return;
	/* from now on the writer's lock waits are bounded (w_begin) */
	pthread_mutex_lock(&p->done_mu);
	p->s_quit_t0 = util_mono_s();
	pthread_mutex_unlock(&p->done_mu);
	if (p->active && daq_pipe_run_close(p, status, NULL, NULL) != 0)
		log_warnx("could not queue the close of the active run");
	stg_publish(p);	/* nothing should be left staged once no run is active */
	/* The quit op must get in: wait for room (shutdown only). */
	for (;;) {
		if ((op = calloc(1, sizeof *op)) == NULL)
			break;
		op->kind = OP_QUIT;
		if (daq_ring_op_push(p->ring, op, KEEP_CLOSE) == 0)
			break;
		free(op);
		usleep(10000);
	}
	if (p->writer_started)
		pthread_join(p->writer, NULL);
	daq_ring_free(p->ring);
	db_close(p->db);
	if (p->lock_fd >= 0)
		close(p->lock_fd);	/* after the connection: see pipe_lock */
	close(p->done_pipe[0]);
	close(p->done_pipe[1]);
	free(p->acc);
	free(p->latest);
	free(p->close_op);
	free(p->done);
	pthread_mutex_destroy(&p->done_mu);
	free(p);
}
