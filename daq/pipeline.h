/*
 * pipeline.h - acquisition into storage: the run state seen by the
 * acquisition loop, the bounded buffer, and the writer thread that owns
 * the database connection.
 *
 * The acquisition side (tankd's poll loop, or tank replay's loop) calls
 * the daq_pipe_* functions; none of them waits on storage.  Operations
 * that need the database (a session, a run opening or closing) are queued
 * in stream order with the data and answered later through a completion
 * queue whose fd the poll loop watches.
 *
 * Storage layout (see db/schema.c): per run-channel, blocks of raw counts
 * aligned to multiples of the block length B in run-relative scan index,
 * so the same stream gives the same blocks however fast it arrives (a
 * replay reproduces the original's blocks exactly).  B is the commit
 * interval's scans C = commit_interval / period when a block of every
 * channel that long fits DAQ_BLOCK_ROW_MAX bytes, else C split into equal
 * parts that do: the writer holds one block of every channel, so at 16 x
 * 50 kHz a whole second (1.6 MB) would be the largest allocation of
 * tankd after the ring.  A commit follows the first block that ends at or
 * past the next multiple of C (so one per commit interval of stream
 * time, late by under one scan a part), and one at each operation.
 *
 * Never silent: scans dropped because the buffer was full are an
 * "overrun" event with the lost range and flag the run overrun; clipping
 * (raw 0 or maxdata) is a "clip" event per episode and channel (the first
 * ten of a run), and a summary per channel at the close.  A run's own
 * event that does not fit the buffer (it holds 64 operations beyond the
 * data) is counted: a clip summary counts its channel's episode events
 * not queued, and the close, which always fits, records the run's total
 * as an "events_lost" event.
 */
#ifndef TOWTANK_DAQ_PIPELINE_H
#define TOWTANK_DAQ_PIPELINE_H

#include <stddef.h>
#include <stdint.h>

#include "daq/config.h"
#include "db/db.h"

struct util_err;
struct calib;
struct daq_pipe;

struct daq_pipe_opts {
	const char *db_path;
	int nchan;
	int64_t scan_period_ns;
	double commit_interval_s;
	double buffer_s;
	int writer_delay_ms;		/* tests: slow the writer down */
	int session_delay_ms;		/* tests: slow a session's storing down */
	int busy_ms;			/* tests: the busy timeout (0: db_open's 5 s) */
	int lock_wait_ms;		/* tests: the writer's wait for another program's
					   lock, one budget a lock episode (0: 60 s) */
	int quit_wait_ms;		/* tests: at most this from the quit on (0: 10 s) */
	int64_t *lock_refusals;		/* tests: BEGINs refused by another program's
					   lock are counted here (__atomic; NULL: not) */
	int mark_interrupted;		/* crash recovery at open (tankd: yes) */
	int64_t block_scans;		/* block length; 0: daq_block_plan's */
	int sample_bytes;		/* the source's (2: every count fits 16 bits, so
					   the buffers keep 2 bytes a count); 0 or 4: 4 */
	int paced;			/* the producer reads only daq_pipe_room (a
					   replay): the buffer holds at least a read of
					   DAQ_PIPE_PACED_READ scans and every clip event
					   a run can raise, whatever buffer_s says */
};

/* The least a paced producer's read is offered (while the buffer can hold it). */
#define DAQ_PIPE_PACED_READ 4096

/* A run to open; the pipeline takes a copy. */
struct daq_run_req {
	struct db_run run;		/* session_id 0: the session the writer created last */
	struct db_channel ch[DAQ_MAX_CHANNELS];	/* run_id ignored */
	int nch;
	int zeroed[DAQ_MAX_CHANNELS];	/* writer fills zero_volts from the last zero record */
	int explicit_zero;		/* keep ch[].zero_volts as given (replay); the zero
					   record linked is still the writer's last one */
	struct db_calibration cal[DAQ_MAX_CHANNELS];	/* records to store with the run */
	const char *cal_text[DAQ_MAX_CHANNELS];		/* copied */
	int ncal;
	const struct calib *calobj[DAQ_MAX_CHANNELS];	/* borrowed for the measured speed; may be NULL */
	int64_t max_scans;		/* close by itself after this many scans (0: no limit) */
};

enum daq_done_kind { DAQ_DONE_SESSION = 1, DAQ_DONE_RUN_OPEN, DAQ_DONE_RUN_CLOSE, DAQ_DONE_EVENT };

struct daq_done {
	uint32_t req;			/* as returned when queued */
	enum daq_done_kind kind;
	int ok;
	char msg[DB_TEXT_NOTE];		/* the error when !ok */
	int64_t session_id, run_id;
	int seq;
	char run_kind[8];
	int64_t scans;			/* run close: scans stored */
	int64_t lost;			/* run close: scans lost to overruns */
	char status[16];		/* run close */
	double measured_speed_mps;
	int retried;			/* run close: a close kept when it failed, stored since
					   (req 0; posted by the writer on its own) */
	int has_zero;			/* run close of a zero record: its means */
	double zero_volts[DAQ_MAX_CHANNELS];
};

struct daq_pipe_stats {
	int active;			/* a run is being recorded */
	int64_t run_scans;		/* scans of the active run so far (stored or lost) */
	int64_t max_scans;
	int64_t lost;			/* of the active run */
	int overrun;
	size_t ring_used, ring_slots;
	size_t ring_bytes;		/* the ring's sample storage */
	double fill;			/* of the slots data may take (not the operations'
					   reserve): 1 when the next scans are lost */
	int64_t committed_scans;	/* of the active run, durable */
	double commit_lag_s;		/* stream time not yet durable */
	char writer_error[DB_TEXT_NOTE];
	int64_t interrupted_at_open;
	size_t done_slots;		/* completion queue entries allocated: it grows to the
					   most completions ever waiting at once */
	int64_t done_lost_oom;		/* completions dropped (the oldest waiting, said in
					   the log) when the queue could not grow */
	int64_t block_buf_allocs;	/* the writer's block buffer was allocated this
					   often (once while B stays the same) */
};

/* Bytes of one block of every channel at most, when B is chosen (above). */
#define DAQ_BLOCK_ROW_MAX (256 * 1024)

/*
 * The writer's plan for a stream: *commit_scans (C) and *block_scans (B),
 * as described above, for row_bytes bytes a scan (channels x bytes a
 * count).  bench_rawwrite groups its writes by the same C.
 */
void daq_block_plan(double commit_interval_s, int64_t scan_period_ns, size_t row_bytes,
    int64_t *commit_scans, int64_t *block_scans);
/* Whether a block ending at scan end (exclusive) is followed by a commit; *next is updated. */
int daq_block_commit_due(int64_t end, int64_t commit_scans, int64_t *next);

int daq_pipe_open(const struct daq_pipe_opts *o, struct daq_pipe **out, struct util_err *err);
/* Drain the buffer (closing an active run with status), stop the writer, close. */
void daq_pipe_close(struct daq_pipe *p, const char *status);

int daq_pipe_session(struct daq_pipe *p, const struct db_session *s, uint32_t *req,
    struct util_err *err);
/* The same, with the session's vehicle description stored with it (NULL: none); copied. */
int daq_pipe_session_copy(struct daq_pipe *p, const struct db_session *s, const char *vehicle_ini,
    uint32_t *req, struct util_err *err);
int daq_pipe_run_open(struct daq_pipe *p, const struct daq_run_req *rq, uint32_t *req,
    struct util_err *err);
/*
 * status NULL: ok, or overrun when scans were lost.  With a run active it
 * does not fail: the close's memory is taken when the run opens and the
 * buffer's last slot is kept for it.
 */
int daq_pipe_run_close(struct daq_pipe *p, const char *status, uint32_t *req,
    struct util_err *err);
/* The same with the run's ended_utc given (a replay keeps the recorded one; NULL or "": now). */
int daq_pipe_run_close_at(struct daq_pipe *p, const char *status, const char *ended_utc,
    uint32_t *req, struct util_err *err);

/*
 * Queue h for the active run; no completion (a failure is the writer's
 * error, as for events).  Refused without an active run.
 */
int daq_pipe_calib_history(struct daq_pipe *p, const struct db_calib_hist_copy *h,
    struct util_err *err);
/*
 * Queue the operator's window (tank window) of the active run, set at
 * set_utc (NULL or "": now), as a replay copies it; no completion, as
 * for events.  Refused without an active run.
 */
int daq_pipe_window(struct daq_pipe *p, double t1_s, double t2_s, const char *set_utc,
    struct util_err *err);
/* An event; with run 1 it belongs to the active run (at its current scan). */
int daq_pipe_event(struct daq_pipe *p, int run, int channel_idx, const char *kind,
    const char *detail, struct util_err *err);
/*
 * An event row as given (a replay's): unlike daq_pipe_event, a run event
 * without a scan (e->scan < 0) is stored without one, and e->t_utc is
 * kept when set.
 */
int daq_pipe_event_row(struct daq_pipe *p, int run, const struct db_event *e,
    struct util_err *err);
int daq_pipe_active(const struct daq_pipe *p);
/*
 * After a failed DAQ_DONE_RUN_OPEN of request open_req: forget that run
 * (its data are dropped by the writer); nothing when a later run has been
 * opened since (its open is not the one that failed).
 */
void daq_pipe_run_abandon(struct daq_pipe *p, uint32_t open_req);
/*
 * Scans read from the source (n * nchan counts).  With a run active they
 * go to the buffer at run-relative index first_scan (-1: right after the
 * previous ones); a jump forward is a gap.  Returns how many scans the run
 * took (fewer when it reached max_scans and closed itself; *closed_req
 * then gets the close's request id), or all n when no run is active.
 */
size_t daq_pipe_scans(struct daq_pipe *p, const uint32_t *scans, size_t n, int64_t first_scan,
    uint32_t *closed_req);
/* The latest scan (raw counts), 0 when none yet. */
int daq_pipe_latest(struct daq_pipe *p, uint32_t *scan);

int daq_pipe_done_fd(struct daq_pipe *p);
/* Next completion: 1 and *d, 0 when none. */
int daq_pipe_done_next(struct daq_pipe *p, struct daq_done *d);
void daq_pipe_stats(struct daq_pipe *p, struct daq_pipe_stats *st);
/*
 * Scans the buffer can take now without dropping any, nor any clip event
 * they raise (for paced producers: replay, which waits while it is 0; an
 * op queued between reads fits while it is not).  Never 0 for long: it
 * grows as the writer drains.  0 or at least DAQ_PIPE_PACED_READ scans
 * in a buffer that holds that many beside the events (a paced one always
 * does), so a producer waits for a whole read instead of trickling pieces
 * into slots of their own; pieces of a chunk or less in a smaller one.
 */
size_t daq_pipe_room(struct daq_pipe *p);
/* The newest session in the database when the pipeline opened (0: none). */
int64_t daq_pipe_last_session(const struct daq_pipe *p);
/* That session's highest run number when the pipeline opened (0: none). */
int daq_pipe_last_seq(const struct daq_pipe *p);
/* The highest run id in the database when the pipeline opened (0: none). */
int64_t daq_pipe_last_run(const struct daq_pipe *p);

#endif
