/*
 * src_replay.c - replay a recorded session through the live pipeline.
 *
 * The source opens the recording read-only and plays it back as a board
 * and an operator would have: a session action, then for each run an
 * open action (its recorded channels, zero, calibrations, seq, note), the
 * raw scans in order with their recorded run-relative indices (so a gap
 * left by an overrun stays a gap), the run's events at their scans, and a
 * close action with the recorded status.  Clip events are not copied:
 * the pipeline finds them again in the same counts.  Session events
 * without a run follow the session action.
 *
 * Pace: rate 1 is the recorded pace (scans at the stored period, the
 * recorded calm-water wait between runs, at most 60 s), rate X is X times
 * that, rate 0 is as fast as the writer takes them.  The block length of
 * the recording (its longest block) is offered to the pipeline so the
 * replay cuts the same blocks, which makes a replayed session's blocks
 * identical to the original's.
 *
 * Memory: a run is not loaded whole (a long run at a high rate would not
 * fit).  Opening the source reads every block of the session once to
 * check it (CRCs, and every channel's blocks at channel 0's scans), so a
 * damaged recording is refused before anything is replayed, and keeps
 * only each run's list of channel 0's blocks; a run's scans are then
 * handed out block by block from one iterator a channel, so the source
 * holds one block a channel.
 */
#include "daq/source.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "common/log.h"
#include "common/util.h"
#include "daq/pipeline.h"
#include "db/db_calib.h"
#include "db/db_reduce.h"

enum phase { PH_SESSION, PH_SESSION_EVENTS, PH_OPEN, PH_RUN_EVENTS0, PH_DATA, PH_CLOSE, PH_END };

struct replay {
	struct db *db;
	char from[DAQ_PATH_MAX];
	double rate;
	struct db_session session;
	char *vehicle;			/* the session's stored vehicle text, or NULL */
	struct db_run *runs;
	size_t nruns, cur;
	struct db_event *sev;		/* session events without a run */
	size_t nsev, sev_i;
	enum phase ph;
	int64_t block_scans;
	/* the current run */
	struct db_channel ch[DAQ_MAX_CHANNELS];
	int nch;
	struct rblock {
		int64_t first;		/* run-relative index of its first scan */
		size_t n;
	} *blk;				/* the current run's, borrowed from runblk */
	struct run_blocks {
		struct rblock *blk;	/* channel 0's blocks, in scan order */
		size_t nblk;
	} *runblk;			/* one a run, from the check at open */
	size_t nblk, bi;		/* blocks; the one being handed out */
	size_t off;			/* scans of block bi handed out */
	struct db_blockit *it[DAQ_MAX_CHANNELS];	/* at block bi, one a channel */
	/* block bi's counts as stored (little-endian, cnt_bytes each), read in place */
	const unsigned char *cnt[DAQ_MAX_CHANNELS];
	int cnt_bytes[DAQ_MAX_CHANNELS];
	struct db_event *ev;
	size_t nev, ev_i;
	struct db_calib_hist_copy *hist;	/* the run's calibration history, rec_text owned */
	size_t nhist, hist_i;
	struct db_window win;		/* the run's window row, if any */
	int win_pending;		/* its operator's window is still to be handed out */
	char *cal_text[DAQ_MAX_CHANNELS];
	struct calib *cal[DAQ_MAX_CHANNELS];	/* borrowed from keep[] */
	struct db_calibration calrow[DAQ_MAX_CHANNELS];
	int ncal;
	/*
	 * Parsed records live as long as the source: the writer still uses a
	 * run's records (for its measured speed) after the source has moved on.
	 */
	struct calib **keep;
	size_t nkeep;
	double t0;			/* wall clock of the current phase start */
	double gap_s;			/* wait before opening the next run */
	int loaded;			/* the current run is in memory */
	int started;
};

static void
run_free(struct replay *r)
{
	size_t k;
	int i;

	for (i = 0; i < DAQ_MAX_CHANNELS; i++) {
		db_blockit_close(r->it[i]);
		r->it[i] = NULL;
		r->cnt[i] = NULL;
	}
	free(r->ev);
	for (k = 0; k < r->nhist; k++)
		for (i = 0; i < r->hist[k].nrec; i++)
			free((char *)r->hist[k].rec_text[i]);
	free(r->hist);
	r->hist = NULL;
	r->nhist = r->hist_i = 0;
	r->win_pending = 0;
	r->blk = NULL;
	r->ev = NULL;
	r->nblk = r->bi = r->off = 0;
	r->nev = r->ev_i = 0;
	for (i = 0; i < r->ncal; i++) {
		free(r->cal_text[i]);
		r->cal_text[i] = NULL;
		r->cal[i] = NULL;
	}
	r->ncal = 0;
}

static int
cmp_event(const void *a, const void *b)
{
	const struct db_event *x = a, *y = b;
	int64_t sx = x->scan < 0 ? -1 : x->scan, sy = y->scan < 0 ? -1 : y->scan;

	if (sx != sy)
		return sx < sy ? -1 : 1;
	return x->id < y->id ? -1 : x->id > y->id;
}

/*
 * The check pass over one run: every block of every channel is read (its
 * CRC verified) and must sit at channel 0's scans.  0 with channel 0's
 * block list in *blk (the caller's, to free), or -1 naming what is wrong.
 */
static int
run_blocks(struct db *db, const char *from, const struct db_run *run, int nch,
    struct rblock **blk, size_t *nblk, struct util_err *err)
{
	struct db_blockit *it;
	struct rblock *b = NULL;
	size_t bn, k, nb = 0, cap = 0;
	int64_t fs;
	int c, j;

	for (c = 0; c < nch; c++) {
		if (db_blockit_open(db, run->id, c, &it, err) != 0)
			goto fail;
		k = 0;
		while ((j = db_blockit_check_next(it, &fs, &bn, err)) == 1) {
			if (c == 0) {
				/*
				 * Scans in order, each once: the pipeline hands scans on
				 * at its running index, so a block that overlaps the one
				 * before (or starts before it) would shift every later
				 * scan of the copy instead of being refused.
				 */
				if (fs < 0 || (k > 0 && fs < b[k - 1].first + (int64_t)b[k - 1].n)) {
					char before[80] = "none: it starts before scan 0";

					if (k > 0)
						util_range_fmt(before, sizeof before, "scan",
						    (long long)b[k - 1].first,
						    (long long)(b[k - 1].first + (int64_t)b[k - 1].n - 1));
					db_blockit_close(it);
					util_err_set(err, from, 0, NULL, "run %lld channel 0 scan %lld: the "
					    "block overlaps the one before (%s) or goes back; "
					    "a damaged recording is not replayed", (long long)run->id,
					    (long long)fs, before);
					goto fail;
				}
				if (k == cap) {
					size_t nc = cap ? cap * 2 : 256;
					struct rblock *n2 = realloc(b, nc * sizeof *n2);

					if (n2 == NULL) {
						db_blockit_close(it);
						util_err_set(err, from, 0, NULL, "out of memory");
						goto fail;
					}
					b = n2;
					cap = nc;
				}
				b[k].first = fs;
				b[k].n = bn;
				nb = k + 1;
			} else if (k >= nb || b[k].first != fs || b[k].n != bn) {
				db_blockit_close(it);
				util_err_set(err, from, 0, NULL,
				    "run %lld: channel %d's blocks do not match channel 0's at scan %lld",
				    (long long)run->id, c, (long long)fs);
				goto fail;
			}
			k++;
		}
		db_blockit_close(it);
		if (j < 0)
			goto fail;
		if (c > 0 && k != nb) {
			util_err_set(err, from, 0, NULL, "run %lld: channel %d has %zu block%s, channel 0 "
			    "%zu", (long long)run->id, c, k, util_plural_s((long long)k), nb);
			goto fail;
		}
	}
	*blk = b;
	*nblk = nb;
	return 0;
fail:
	free(b);
	return -1;
}

/*
 * Every channel's next block, which must be block bi of the check pass
 * (the recording is read-only to us; a change between the passes is an
 * error, not a silent mix).
 */
static int
block_fetch(struct replay *r, struct util_err *err)
{
	int64_t fs;
	size_t bn;
	int c, rc;

	for (c = 0; c < r->nch; c++) {
		rc = db_blockit_next_raw(r->it[c], &fs, &r->cnt[c], &r->cnt_bytes[c], &bn, err);
		if (rc < 0)
			return -1;
		if (rc == 0 || fs != r->blk[r->bi].first || bn != r->blk[r->bi].n)
			return util_err_set(err, r->from, 0, NULL,
			    "run %lld channel %d: the blocks changed while replaying (scan %lld)",
			    (long long)r->runs[r->cur].id, c, (long long)r->blk[r->bi].first);
	}
	r->off = 0;
	return 0;
}

/* All scans of the current run handed out. */
static int
data_done(const struct replay *r)
{
	return r->bi >= r->nblk;
}

/* Run-relative index of the next scan to hand out (not at the end). */
static int64_t
next_scan(const struct replay *r)
{
	return r->blk[r->bi].first + (int64_t)r->off;
}

/*
 * The run's calibration history (tank calib apply), each row with the
 * records its ids name where the source holds them, so the copy shows
 * the same history with the same records.
 */
static int
hist_load(struct replay *r, const struct db_run *run, struct util_err *err)
{
	struct db_calib_history *h = NULL;
	size_t n = 0, i;
	int j, rc;

	if (db_calib_history_list(r->db, run->id, &h, &n, err) != 0)
		return -1;
	if (n > 0 && (r->hist = calloc(n, sizeof *r->hist)) == NULL) {
		free(h);
		return util_err_set(err, r->from, 0, NULL, "out of memory");
	}
	for (i = 0; i < n; i++) {
		struct db_calib_hist_copy *c = &r->hist[i];
		const char *ids[2] = { h[i].old_id, h[i].new_id };

		r->nhist = i + 1;
		c->channel_idx = h[i].channel_idx;
		snprintf(c->old_id, sizeof c->old_id, "%s", h[i].old_id);
		snprintf(c->new_id, sizeof c->new_id, "%s", h[i].new_id);
		snprintf(c->applied_utc, sizeof c->applied_utc, "%s", h[i].applied_utc);
		for (j = 0; j < 2; j++) {
			char *text = NULL;

			if (ids[j][0] == '\0')
				continue;
			rc = db_calibration_get(r->db, ids[j], &c->rec[c->nrec], err);
			if (rc < 0)
				goto fail;
			if (rc == 1)
				continue;	/* not stored: the row keeps the id alone, as in the source */
			if (db_calibration_record(r->db, ids[j], &text, err) != 0)
				goto fail;
			c->rec_text[c->nrec++] = text;
		}
	}
	free(h);
	return 0;
fail:
	free(h);
	return -1;
}

/* Load the current run: channels, its iterators at the first block, events, calibrations. */
static int
run_load(struct replay *r, struct util_err *err)
{
	const struct db_run *run = &r->runs[r->cur];
	struct db_channel *ch = NULL;
	struct db_event *ev = NULL;
	size_t nch, nev, i, k;
	int c, j, rc;

	run_free(r);
	if (db_channel_list(r->db, run->id, &ch, &nch, err) != 0)
		return -1;
	if ((int)nch != r->nch) {
		free(ch);
		return util_err_set(err, r->from, 0, NULL,
		    "run %lld has %zu channel%s, the session's first run %d; replay runs with one "
		    "channel layout", (long long)run->id, nch, util_plural_s((long long)nch), r->nch);
	}
	memcpy(r->ch, ch, nch * sizeof *ch);
	free(ch);
	r->blk = r->runblk[r->cur].blk;
	r->nblk = r->runblk[r->cur].nblk;
	/* the hand-out pass: one iterator a channel, at the first block */
	for (c = 0; c < r->nch; c++)
		if (db_blockit_open(r->db, run->id, c, &r->it[c], err) != 0)
			return -1;
	if (r->nblk > 0 && block_fetch(r, err) != 0)
		return -1;
	/* events of the run except clipping (found again from the counts) */
	if (db_event_list(r->db, 0, run->id, &ev, &nev, err) != 0)
		return -1;
	for (i = k = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "clip") != 0)
			ev[k++] = ev[i];
	if (k > 1)
		qsort(ev, k, sizeof *ev, cmp_event);
	r->ev = ev;
	r->nev = k;
	if (hist_load(r, run, err) != 0)
		return -1;
	/*
	 * The operator's steady window is the operator's decision, not a
	 * result: without it the copy's report used the detected window.
	 * A detected one is found again by tank reduce.
	 */
	if ((rc = db_window_get(r->db, run->id, &r->win, err)) < 0)
		return -1;
	r->win_pending = rc == 0 && strcmp(r->win.source, "operator") == 0;
	/* calibrations, each once */
	for (c = 0; c < r->nch; c++) {
		const char *id = r->ch[c].calib_id;
		if (id[0] == '\0')
			continue;
		for (j = 0; j < r->ncal; j++)
			if (strcmp(r->calrow[j].id, id) == 0)
				break;
		if (j < r->ncal)
			continue;
		if (db_calibration_get(r->db, id, &r->calrow[r->ncal], err) != 0)
			return util_err_set(err, r->from, 0, NULL, "calibration %s of run %lld is not "
			    "stored", id, (long long)run->id);
		if (db_calibration_record(r->db, id, &r->cal_text[r->ncal], err) != 0)
			return -1;
		r->cal[r->ncal] = NULL;
		for (k = 0; k < r->nkeep; k++)
			if (strcmp(calib_id(r->keep[k]), id) == 0)
				r->cal[r->ncal] = r->keep[k];
		if (r->cal[r->ncal] == NULL) {
			struct calib **nk = realloc(r->keep, (r->nkeep + 1) * sizeof *nk);
			struct calib *cp = calib_parse(r->cal_text[r->ncal], id, NULL);
			if (nk == NULL) {
				calib_free(cp);
				return util_err_set(err, r->from, 0, NULL, "out of memory");
			}
			r->keep = nk;
			if (cp != NULL)
				r->keep[r->nkeep++] = cp;
			r->cal[r->ncal] = cp;
		}
		r->ncal++;
	}
	return 0;
}

static int
rp_start(struct daq_source *src, struct util_err *err)
{
	struct replay *r = src->priv;

	r->started = 1;
	r->t0 = util_mono_s();
	return 0;
}

/* Scans the pace allows so far in the current run (all when rate is 0). */
static int64_t
paced_limit(const struct replay *r, int64_t period_ns)
{
	double el;

	if (r->rate <= 0.0)
		return INT64_MAX;
	el = (util_mono_s() - r->t0) * r->rate;
	return (int64_t)floor(el * 1e9 / (double)period_ns);
}

static long
rp_read(struct daq_source *src, uint32_t *buf, size_t max, int64_t *first_scan, int *flags,
    struct util_err *err)
{
	struct replay *r = src->priv;
	int64_t lim, cur, m, k;
	int c;

	*flags = 0;
	*first_scan = -1;
	if (!r->started)
		return 0;
	switch (r->ph) {
	case PH_SESSION:
	case PH_SESSION_EVENTS:
	case PH_RUN_EVENTS0:
	case PH_CLOSE:
		*flags = DAQ_READ_ACTION;
		return 0;
	case PH_OPEN:
		if (r->rate > 0.0 && (util_mono_s() - r->t0) * r->rate < r->gap_s)
			return 0;
		if (!r->loaded) {
			if (run_load(r, err) != 0)
				return -1;
			r->loaded = 1;
		}
		*flags = DAQ_READ_ACTION;
		return 0;
	case PH_END:
		*flags = DAQ_READ_STOPPED;
		return 0;
	case PH_DATA:
		break;
	}
	if (data_done(r)) {
		r->ph = PH_CLOSE;
		*flags = DAQ_READ_ACTION;
		return 0;
	}
	/* an event due at or before the next scan goes first */
	if (r->ev_i < r->nev && r->ev[r->ev_i].scan <= next_scan(r)) {
		*flags = DAQ_READ_ACTION;
		return 0;
	}
	lim = paced_limit(r, src->info.scan_period_ns);
	cur = next_scan(r);
	if (cur >= lim)
		return 0;
	/* within the block, up to the pace, short of the next event */
	m = (int64_t)(r->blk[r->bi].n - r->off);
	if ((int64_t)max < m)
		m = (int64_t)max;
	if (lim - cur < m)
		m = lim - cur;
	if (r->ev_i < r->nev && r->ev[r->ev_i].scan - cur < m)
		m = r->ev[r->ev_i].scan - cur;
	/*
	 * Each channel's stored bytes straight into the scans, one channel at
	 * a time (decoding a block into an array first, then interleaving,
	 * went over every count twice).
	 */
	for (c = 0; c < r->nch; c++) {
		size_t b = (size_t)r->cnt_bytes[c], nch = (size_t)r->nch;
		const unsigned char *q = r->cnt[c] + r->off * b;
		uint32_t *o = buf + c;

		if (b == 2)
			for (k = 0; k < m; k++, q += 2)
				o[(size_t)k * nch] = db_count_le(q, 2);
		else
			for (k = 0; k < m; k++, q += 4)
				o[(size_t)k * nch] = db_count_le(q, 4);
	}
	*first_scan = cur;
	r->off += (size_t)m;
	if (r->off == r->blk[r->bi].n) {
		r->bi++;
		if (!data_done(r) && block_fetch(r, err) != 0)
			return -1;
	}
	if (data_done(r) || (r->ev_i < r->nev && r->ev[r->ev_i].scan <= next_scan(r)))
		*flags = DAQ_READ_ACTION;
	if (data_done(r))
		r->ph = PH_CLOSE;
	return (long)m;
}

static void
next_run(struct replay *r)
{
	r->cur++;
	if (r->cur >= r->nruns) {
		r->ph = PH_END;
		return;
	}
	r->ph = PH_OPEN;
	r->loaded = 0;
	r->t0 = util_mono_s();
	r->gap_s = isnan(r->runs[r->cur].wait_s) ? 0.0 : fmin(r->runs[r->cur].wait_s, 60.0);
}

static int
rp_action(struct daq_source *src, struct daq_action *a)
{
	struct replay *r = src->priv;
	int i;

	memset(a, 0, sizeof *a);
	switch (r->ph) {
	case PH_SESSION:
		a->kind = DAQ_ACT_SESSION;
		a->session = r->session;
		a->session.id = 0;
		a->vehicle_ini = r->vehicle;
		r->ph = PH_SESSION_EVENTS;
		return 1;
	case PH_SESSION_EVENTS:
		if (r->sev_i < r->nsev) {
			a->kind = DAQ_ACT_EVENT;
			a->event = r->sev[r->sev_i++];
			a->event.session_id = 0;
			a->event.run_id = 0;
			return 1;
		}
		r->cur = (size_t)-1;
		next_run(r);
		r->gap_s = 0.0;
		return 0;
	case PH_OPEN:
		if (!r->loaded)
			return 0;	/* read loads it when the pace allows */
		a->kind = DAQ_ACT_RUN_OPEN;
		a->run = r->runs[r->cur];
		a->nch = r->nch;
		memcpy(a->ch, r->ch, (size_t)r->nch * sizeof *r->ch);
		a->ncal = r->ncal;
		for (i = 0; i < r->ncal; i++) {
			a->cal[i] = r->calrow[i];
			a->cal_text[i] = r->cal_text[i];
		}
		for (i = 0; i < r->nch; i++)
			a->calobj[i] = NULL;
		for (i = 0; i < r->nch; i++) {
			int j;
			for (j = 0; j < r->ncal; j++)
				if (strcmp(r->ch[i].calib_id, r->calrow[j].id) == 0)
					a->calobj[i] = r->cal[j];
		}
		r->ph = PH_RUN_EVENTS0;
		r->t0 = util_mono_s();
		return 1;
	case PH_RUN_EVENTS0:
		/* its calibration history, then the events of the run with no scan */
		if (r->hist_i < r->nhist) {
			a->kind = DAQ_ACT_CALIB_HISTORY;
			a->hist = r->hist[r->hist_i++];
			return 1;
		}
		if (r->win_pending) {
			r->win_pending = 0;
			a->kind = DAQ_ACT_WINDOW;
			a->win_t1_s = r->win.t1_s;
			a->win_t2_s = r->win.t2_s;
			snprintf(a->win_set_utc, sizeof a->win_set_utc, "%s", r->win.set_utc);
			return 1;
		}
		if (r->ev_i < r->nev && r->ev[r->ev_i].scan < 0) {
			a->kind = DAQ_ACT_EVENT;
			a->event = r->ev[r->ev_i++];
			a->with_run = 1;
			return 1;
		}
		r->ph = PH_DATA;
		return 0;
	case PH_DATA:
		if (r->ev_i < r->nev && (data_done(r) || r->ev[r->ev_i].scan <= next_scan(r))) {
			a->kind = DAQ_ACT_EVENT;
			a->event = r->ev[r->ev_i++];
			a->with_run = 1;
			return 1;
		}
		if (data_done(r))
			r->ph = PH_CLOSE;
		else
			return 0;
		/* fall through */
	case PH_CLOSE:
		if (r->ev_i < r->nev) {
			a->kind = DAQ_ACT_EVENT;
			a->event = r->ev[r->ev_i++];
			a->with_run = 1;
			return 1;
		}
		a->kind = DAQ_ACT_RUN_CLOSE;
		a->run = r->runs[r->cur];
		if (strcmp(a->run.status, DB_RUN_OPEN) == 0)
			snprintf(a->run.status, sizeof a->run.status, "%s", DB_RUN_INTERRUPTED);
		next_run(r);
		return 1;
	case PH_END:
		return 0;
	}
	return 0;
}

static void
rp_stop(struct daq_source *src)
{
	struct replay *r = src->priv;

	r->started = 0;
}

static int
rp_poll_fd(struct daq_source *src)
{
	return -1;
}

static int
rp_poll_ms(struct daq_source *src)
{
	struct replay *r = src->priv;

	return r->rate <= 0.0 ? 1 : 10;
}

static void
rp_close(struct daq_source *src)
{
	struct replay *r = src->priv;
	size_t i;

	run_free(r);
	for (i = 0; r->runblk != NULL && i < r->nruns; i++)
		free(r->runblk[i].blk);
	free(r->runblk);
	while (r->nkeep > 0)
		calib_free(r->keep[--r->nkeep]);
	free(r->keep);
	free(r->runs);
	free(r->sev);
	free(r->vehicle);
	db_close(r->db);
	free(r);
}

static const struct daq_source_ops replay_ops = {
	.name = "replay",
	.start = rp_start,
	.read = rp_read,
	.stop = rp_stop,
	.close = rp_close,
	.poll_fd = rp_poll_fd,
	.poll_ms = rp_poll_ms,
	.action = rp_action,
};

int64_t
daq_replay_block_scans(struct daq_source *src)
{
	struct replay *r = src->priv;

	return r->block_scans;
}

int
daq_replay_open(const struct daq_config *cfg, const char *from, int64_t session, double rate,
    struct daq_source **out, struct util_err *err)
{
	struct daq_source *src;
	struct replay *r;
	struct db_channel *ch = NULL;
	struct db_event *ev = NULL;
	size_t nch = 0, nev, i, k;
	/* a session the caller named: its refusals are the session's ("session" field) */
	const char *named = session > 0 ? "session" : NULL;

	*out = NULL;
	if ((src = calloc(1, sizeof *src)) == NULL || (r = calloc(1, sizeof *r)) == NULL) {
		free(src);
		return util_err_set(err, from, 0, NULL, "out of memory");
	}
	src->ops = &replay_ops;
	src->priv = r;
	r->rate = rate;
	snprintf(r->from, sizeof r->from, "%s", from);
	if (db_open(from, DB_OPEN_READONLY, 0, &r->db, err) != 0)
		goto fail;
	if (session <= 0 && db_session_last(r->db, &session, err) != 0)
		goto fail;
	if (session <= 0) {
		util_err_set(err, from, 0, NULL, "no session to replay");
		goto fail;
	}
	if (named) {
		struct db_session *all;
		size_t n, j;

		if (db_session_list(r->db, &all, &n, err) != 0)
			goto fail;
		for (j = 0; j < n && all[j].id != session; j++)
			;
		free(all);
		if (j == n) {
			util_err_set(err, from, 0, named, "no session %lld", (long long)session);
			goto fail;
		}
	}
	if (db_session_get(r->db, session, &r->session, err) != 0)
		goto fail;
	if (db_session_vehicle(r->db, session, &r->vehicle, err) != 0)
		goto fail;
	if (db_run_list(r->db, session, &r->runs, &r->nruns, err) != 0)
		goto fail;
	if (r->nruns == 0) {
		util_err_set(err, from, 0, named, "session %lld has no runs", (long long)session);
		goto fail;
	}
	if (db_channel_list(r->db, r->runs[0].id, &ch, &nch, err) != 0)
		goto fail;
	if (nch == 0 || nch > DAQ_MAX_CHANNELS) {
		util_err_set(err, from, 0, NULL, "run %lld has %zu channel%s",
		    (long long)r->runs[0].id, nch, util_plural_s((long long)nch));
		goto fail;
	}
	r->nch = (int)nch;
	src->info.nchan = (int)nch;
	src->info.scan_period_ns = r->runs[0].scan_period_ns;
	src->info.convert_period_ns = r->runs[0].convert_period_ns;
	/*
	 * Stream seconds a wall second, as the sim's time_scale: tankd's
	 * achieved_hz (scans per stream second) read rate x rate_hz at rate
	 * 2..X.  At rate max (0) there is no pace; 1, achieved_hz is then the
	 * scans of a wall second.
	 */
	src->info.time_scale = rate > 0.0 ? rate : 1.0;
	snprintf(src->info.timing, sizeof src->info.timing, "%s", r->runs[0].timing);
	snprintf(src->info.name, sizeof src->info.name, "replay");
	for (i = 0; i < nch; i++) {
		src->info.ch[i].range_min = ch[i].range_min;
		src->info.ch[i].range_max = ch[i].range_max;
		snprintf(src->info.ch[i].range_unit, sizeof src->info.ch[i].range_unit, "%s",
		    ch[i].range_unit);
		src->info.ch[i].maxdata = ch[i].maxdata;
		snprintf(src->info.ch[i].converter, sizeof src->info.ch[i].converter, "%s",
		    ch[i].converter);
	}
	free(ch);
	ch = NULL;
	/*
	 * Every run, checked block by block once (run_blocks), before anything
	 * is replayed; the widest sample of any channel of any run (the
	 * pipeline keeps 2 bytes a count only when every count of the session
	 * fits them) and the longest block come with it.
	 */
	if ((r->runblk = calloc(r->nruns, sizeof *r->runblk)) == NULL) {
		util_err_set(err, from, 0, NULL, "out of memory");
		goto fail;
	}
	src->info.sample_bytes = 2;
	for (i = 0; i < r->nruns; i++) {
		struct run_blocks *rb = &r->runblk[i];
		size_t j;

		if (r->runs[i].scan_period_ns != src->info.scan_period_ns) {
			util_err_set(err, from, 0, NULL, "run %lld has another scan period than run "
			    "%lld; replay runs of one rate", (long long)r->runs[i].id,
			    (long long)r->runs[0].id);
			goto fail;
		}
		if (db_channel_list(r->db, r->runs[i].id, &ch, &nch, err) != 0)
			goto fail;
		/*
		 * Whatever run_load would refuse is refused here, before the
		 * first run is copied: refused half way, a replay left part of
		 * the session in the destination.
		 */
		if ((int)nch != r->nch) {
			util_err_set(err, from, 0, NULL, "run %lld has %zu channel%s, the session's "
			    "first run (%lld) %d; replay runs with one channel layout",
			    (long long)r->runs[i].id, nch, util_plural_s((long long)nch),
			    (long long)r->runs[0].id, r->nch);
			goto fail;
		}
		for (j = 0; j < nch; j++) {
			struct db_calibration cr;

			if (ch[j].sample_bytes != 2)
				src->info.sample_bytes = 4;
			if (ch[j].calib_id[0] != '\0' &&
			    db_calibration_get(r->db, ch[j].calib_id, &cr, err) != 0) {
				util_err_set(err, from, 0, NULL, "calibration %s of run %lld channel %zu is "
				    "not stored", ch[j].calib_id, (long long)r->runs[i].id, j);
				goto fail;
			}
		}
		free(ch);
		ch = NULL;
		if (run_blocks(r->db, from, &r->runs[i], (int)nch, &rb->blk, &rb->nblk, err) != 0)
			goto fail;
		for (j = 0; j < rb->nblk; j++)
			if ((int64_t)rb->blk[j].n > r->block_scans)
				r->block_scans = (int64_t)rb->blk[j].n;
	}
	if (db_event_list(r->db, session, 0, &ev, &nev, err) != 0)
		goto fail;
	for (i = k = 0; i < nev; i++)
		if (ev[i].run_id == 0)
			ev[k++] = ev[i];
	r->sev = ev;
	r->nsev = k;
	r->ph = PH_SESSION;
	*out = src;
	return 0;
fail:
	free(ch);
	rp_close(src);
	free(src);
	return -1;
}

int
daq_replay_apply(struct daq_pipe *p, const struct daq_action *a, uint32_t *req,
    struct util_err *err)
{
	struct daq_run_req *rq;
	struct db_event e;
	int i, rc;

	if (req)
		*req = 0;
	switch (a->kind) {
	case DAQ_ACT_SESSION:
		return daq_pipe_session_copy(p, &a->session, a->vehicle_ini, req, err);
	case DAQ_ACT_RUN_OPEN:
		if ((rq = calloc(1, sizeof *rq)) == NULL)
			return util_err_set(err, NULL, 0, NULL, "out of memory");
		rq->run = a->run;
		rq->run.id = 0;
		rq->run.session_id = 0;		/* the session just replayed */
		rq->nch = a->nch;
		memcpy(rq->ch, a->ch, (size_t)a->nch * sizeof *a->ch);
		rq->explicit_zero = 1;
		rq->ncal = a->ncal;
		for (i = 0; i < a->ncal; i++) {
			rq->cal[i] = a->cal[i];
			rq->cal_text[i] = a->cal_text[i];
		}
		for (i = 0; i < a->nch; i++)
			rq->calobj[i] = a->calobj[i];
		rc = daq_pipe_run_open(p, rq, req, err);
		free(rq);
		return rc;
	case DAQ_ACT_RUN_CLOSE:
		return daq_pipe_run_close_at(p, a->run.status, a->run.ended_utc, req, err);
	case DAQ_ACT_CALIB_HISTORY:
		return daq_pipe_calib_history(p, &a->hist, err);
	case DAQ_ACT_WINDOW:
		return daq_pipe_window(p, a->win_t1_s, a->win_t2_s, a->win_set_utc, err);
	case DAQ_ACT_EVENT:
		e = a->event;
		e.id = 0;
		e.session_id = 0;
		e.run_id = 0;
		return daq_pipe_event_row(p, a->with_run, &e, err);
	}
	return util_err_set(err, NULL, 0, NULL, "unknown replay action");
}
