/*
 * source.h - where scans come from: one small interface over the comedi
 * board, the replay of a recorded session and the simulated tank.
 *
 * A source delivers whole scans of raw counts (one count per channel, in
 * the configured channel order) exactly as a board would; everything
 * downstream (clipping, storage, conversion) is the same for all three.
 * The life cycle is open -> start -> read... -> stop -> close; start may be
 * called again after stop (a restart after an overrun).  read never
 * blocks: it returns the scans available now, and poll_fd/poll_ms tell the
 * caller's poll loop when to come back.
 *
 * The replay source also delivers actions (a session, runs opening and
 * closing, operator notes) in stream order between its scans, so a
 * recorded session goes through the identical pipeline.  A source that
 * simulates the tank is told when a run starts (run_begin) so its
 * carriage moves and the run gets its own noise.
 */
#ifndef TOWTANK_DAQ_SOURCE_H
#define TOWTANK_DAQ_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#include "daq/config.h"
#include "db/db.h"

struct util_err;
struct calib;
struct daq_source;

/* What the board accepted, per channel and overall (stored with every run). */
struct daq_src_chan {
	double range_min, range_max;	/* physical range of the input */
	char range_unit[8];		/* "V" */
	uint32_t maxdata;
	char converter[DB_TEXT_CONV];	/* "linear" or a softcal polynomial */
};

struct daq_src_info {
	char name[DB_TEXT_SHORT];	/* "sim", "comedi /dev/comedi0", "replay FILE" */
	int nchan;
	int sample_bytes;		/* 2 or 4 */
	int64_t scan_period_ns;		/* real period the board accepted */
	int64_t convert_period_ns;	/* 0: unknown */
	char timing[DB_TEXT_NOTE];	/* the accepted command, as text */
	double time_scale;		/* stream seconds per wall second (sim, paced replay); 1 otherwise */
	struct daq_src_chan ch[DAQ_MAX_CHANNELS];
};

/* read results beside the scan count */
#define DAQ_READ_OVERRUN 0x1	/* the board's buffer overran: the command stopped */
#define DAQ_READ_STOPPED 0x2	/* the stream ended (replay end, comedi stop) */
#define DAQ_READ_ACTION 0x4	/* an action is waiting before the next scan (replay) */

/* Actions a replay source delivers (see daq_source_action). */
enum daq_action_kind {
	DAQ_ACT_SESSION = 1,	/* session: a new session */
	DAQ_ACT_RUN_OPEN,	/* run + channels + calibrations */
	DAQ_ACT_RUN_CLOSE,	/* run.status */
	DAQ_ACT_EVENT,		/* event (operator note and the like) */
	DAQ_ACT_CALIB_HISTORY,	/* hist: a calibration history row of the run being replayed */
	DAQ_ACT_WINDOW,		/* win_*: the operator's window of the run being replayed */
};

struct daq_action {
	enum daq_action_kind kind;
	struct db_session session;
	const char *vehicle_ini;		/* session: its stored vehicle text or NULL (the source's) */
	struct db_run run;			/* on open: the recorded run (ids of the source file) */
	struct db_channel ch[DAQ_MAX_CHANNELS];
	int nch;
	struct db_event event;
	/* calibrations the run's channels name: rows and their record text (owned by the source) */
	struct db_calibration cal[DAQ_MAX_CHANNELS];
	const char *cal_text[DAQ_MAX_CHANNELS];
	int ncal;
	const struct calib *calobj[DAQ_MAX_CHANNELS];	/* parsed records by channel, or NULL */
	int with_run;				/* event: of the run being replayed */
	struct db_calib_hist_copy hist;		/* rec_text owned by the source */
	double win_t1_s, win_t2_s;		/* window: the operator's (tank window) */
	char win_set_utc[DB_TEXT_UTC];		/* window: when it was set */
};

struct daq_source_ops {
	const char *name;
	int (*start)(struct daq_source *s, struct util_err *err);
	/*
	 * Up to max scans into buf (max * nchan counts), consecutive in the
	 * stream; *first_scan gets the run-relative index of the first when
	 * the source knows it (replay), else -1.  flags get DAQ_READ_*.
	 * Returns the scan count, 0 when none is ready, -1 on error.
	 */
	long (*read)(struct daq_source *s, uint32_t *buf, size_t max, int64_t *first_scan,
	    int *flags, struct util_err *err);
	void (*stop)(struct daq_source *s);
	void (*close)(struct daq_source *s);
	int (*poll_fd)(struct daq_source *s);		/* -1: none, use poll_ms */
	int (*poll_ms)(struct daq_source *s);		/* longest sleep before calling read */
	/*
	 * optional.  run_begin: a run of session_id, numbered run_seq, starts
	 * with the next scan read (the sim keys the run's noise to them).
	 */
	void (*run_begin)(struct daq_source *s, const char *kind, double speed_mps,
	    int64_t session_id, int run_seq);
	int (*action)(struct daq_source *s, struct daq_action *a);	/* 1 got one, 0 none */
};

struct daq_source {
	const struct daq_source_ops *ops;
	struct daq_src_info info;
	void *priv;
};

/*
 * Open the source the config names (sim, comedi or replay); *out is the
 * caller's, closed with daq_source_close.  The replay source may be given
 * its file and session explicitly (tank replay): from/session override
 * the config when from is not NULL; rate is the pace (0 max, 1 recorded).
 */
int daq_source_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err);
int daq_source_open_replay(const struct daq_config *cfg, const char *from, int64_t session,
    double rate, struct daq_source **out, struct util_err *err);

static inline int daq_source_start(struct daq_source *s, struct util_err *e) { return s->ops->start(s, e); }
static inline long daq_source_read(struct daq_source *s, uint32_t *b, size_t m, int64_t *fs, int *f, struct util_err *e) { return s->ops->read(s, b, m, fs, f, e); }
static inline void daq_source_stop(struct daq_source *s) { s->ops->stop(s); }
void daq_source_close(struct daq_source *s);

/* Backends (src_sim.c, src_comedi.c, src_replay.c). */
int daq_sim_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err);
int daq_comedi_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err);
int daq_replay_open(const struct daq_config *cfg, const char *from, int64_t session,
    double rate, struct daq_source **out, struct util_err *err);
/* Block length (scans) the recording used, so a replay cuts identical blocks. */
int64_t daq_replay_block_scans(struct daq_source *s);

struct daq_pipe;
/*
 * Hand a replay action to the pipeline (session with its vehicle, run
 * open with the recorded channels, zero, calibrations and start time, run
 * close with the recorded status and end time, event with its time, a
 * calibration history row).  A replay is a copy: the recorded times are
 * kept.  *req gets the request id (0 for events and history rows).
 */
int daq_replay_apply(struct daq_pipe *p, const struct daq_action *a, uint32_t *req,
    struct util_err *err);

#endif
