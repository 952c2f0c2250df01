/*
 * db_calib.c - re-applying a calibration to a stored run, the history of
 * it, and the conversion chain of a stored channel (see db_calib.h).
 *
 * Re-application is bookkeeping only, by design: the blocks hold raw
 * counts and nothing else, so pointing a channel at another record is
 * enough for every later read to give the new engineering values.  What
 * must not be lost is the trail: the old and new ids and the time go to
 * calib_history and an event, inside the same transaction as the change,
 * so a database never shows a changed calibration without its record.
 * Results derived with the old calibration are deleted in that same
 * transaction rather than left looking current.  A session is re-applied
 * run by run through the same per-run code: first every run is checked
 * (and a changed speed worked out again) without writing, so a refusal on
 * any run leaves every run as it was; then all runs are changed in one
 * transaction, which holds the write lock for the updates alone, so
 * tankd's writer, recording meanwhile, waits for those only (working the
 * speeds of 240 runs of 300,000 scans out inside it held the lock 1.5 s:
 * a live run behind a 1 s buffer lost 15,038 scans).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db/db_calib.h"
#include "db/db_internal.h"
#include "common/util.h"

/*
 * *same = 1 when channel ch is now on a record of cal's instrument (the
 * instrument the calibrations table keeps for its record); 0 when it is on
 * another instrument's record or on none.
 */
static int
channel_same_instrument(struct db *db, const struct db_channel *ch, const struct calib *cal,
    int *same, struct util_err *err)
{
	struct db_calibration cur;
	int rc;

	*same = 0;
	if (ch->calib_id[0] == '\0')
		return 0;
	memset(&cur, 0, sizeof cur);
	if ((rc = db_calibration_get(db, ch->calib_id, &cur, err)) < 0)
		return -1;
	if (rc == 1)
		return util_err_set(err, db_path(db), 0, "channel",
		    "run %lld channel %s: its calibration %s is not stored",
		    (long long)ch->run_id, ch->name, ch->calib_id);
	*same = strcmp(cur.instrument, calib_instrument(cal)) == 0;
	return 0;
}

/*
 * The run's measured speed as tankd works it out when the run closes
 * (daq/pipeline.c, w_account and w_run_close), from the stored counts and
 * the channels as they are now: the first speed channel with a
 * calibration, a "run" with a nominal speed > 0, the mean reading (no zero
 * subtracted, brought to m/s from the record's unit) over the scans
 * within 5 % of the nominal speed.  NAN when tankd would have stored none
 * or the record's unit is not a speed's.  A channel on with's id uses
 * with (may be NULL), the record about to be stored, not yet in the
 * database when a session's runs are checked before any is written.
 */
/* The channel tankd's speed comes from: the first speed channel with a record (n: none). */
static size_t
speed_channel(const struct db_channel *chs, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (strcmp(chs[i].quantity, "speed") == 0 && chs[i].calib_id[0] != '\0')
			break;
	return i;
}

static int
run_measured_speed(struct db *db, const struct db_run *run, const struct db_channel *chs,
    size_t n, const struct calib *with, double *speed, struct util_err *err)
{
	struct calib_chain chain;
	struct calib_conv conv;
	struct db_channel bare;
	struct calib *cal = NULL;
	const struct calib *use;
	struct db_blockit *it = NULL;
	const uint32_t *c;
	int64_t first, cnt = 0;
	size_t i, k, m;
	double sum = 0.0, v, to_mps;
	int rc, ret = -1;

	*speed = NAN;
	if (strcmp(run->kind[0] ? run->kind : "run", "run") != 0 ||
	    !(run->nominal_speed_mps > 0))
		return 0;
	if ((i = speed_channel(chs, n)) == n)
		return 0;
	if (with != NULL && strcmp(chs[i].calib_id, calib_id(with)) == 0) {
		/* the channel's converter from the database, the record given */
		bare = chs[i];
		bare.calib_id[0] = '\0';
		if (db_calib_chain(db, &bare, &chain, &cal, err) != 0)
			return -1;
		conv = chain.conv;
		calib_chain_init(&chain, &conv, with, !isnan(bare.zero_volts), bare.zero_volts);
		use = with;
	} else {
		if (db_calib_chain(db, &chs[i], &chain, &cal, err) != 0)
			return -1;
		use = cal;
	}
	/* a km/h record's 1.5 is not 1.5 m/s: the old code averaged the ramp's 1.5 km/h */
	if (use == NULL || isnan(to_mps = calib_speed_unit_mps(calib_unit(use)))) {
		ret = 0;
		goto out;
	}
	if (db_blockit_open(db, run->id, chs[i].idx, &it, err) != 0)
		goto out;
	while ((rc = db_blockit_next(it, &first, &c, &m, err)) == 1) {
		for (k = 0; k < m; k++) {
			v = calib_chain_reading(&chain, (double)c[k]) * to_mps;
			if (calib_speed_near_nominal(v, run->nominal_speed_mps)) {
				sum += v;
				cnt++;
			}
		}
	}
	if (rc < 0)
		goto out;
	if (cnt > 0)
		*speed = sum / (double)cnt;
	ret = 0;
out:
	db_blockit_close(it);
	calib_free(cal);
	return ret;
}

/* The changes of one call, grown run by run. */
struct change_list {
	struct db_calib_change *v;
	size_t n, cap;
};

static struct db_calib_change *
change_list_add(struct db *db, struct change_list *l, struct util_err *err)
{
	void *v = l->v;
	struct db_calib_change *c = db_row_grow(&v, &l->n, &l->cap, sizeof *l->v);

	l->v = v;
	if (c == NULL)
		util_err_set(err, db_path(db), 0, NULL, "out of memory");
	return c;
}

/* A run's measured speed under the new record, once worked out (apply_run). */
struct apply_speed {
	int known;
	double mps;		/* NAN: tankd would store none */
	/*
	 * What it was worked out from: the speed channel (-1: none) and its
	 * record.  Another apply committed between the check and the write
	 * may have given an earlier speed channel a record, and the speed is
	 * then that channel's (a stale one stored the other channel's).
	 */
	int idx;
	char calib_id[DB_TEXT_SHORT];
};

/* Whether sp was worked out from the speed channel chs now gives. */
static int
apply_speed_current(const struct apply_speed *sp, const struct db_channel *chs, size_t n)
{
	size_t i = speed_channel(chs, n);

	if (sp == NULL || !sp->known)
		return 0;
	if (i == n)
		return sp->idx < 0;
	return sp->idx == chs[i].idx && strcmp(sp->calib_id, chs[i].calib_id) == 0;
}

/*
 * 0 when the record stored under cal's id is cal's text; -1 (err naming
 * the run and channel on it) when another text is stored under that id,
 * or on an error reading it.
 */
static int
same_text_stored(struct db *db, int64_t run_id, const struct db_channel *ch,
    const struct calib *cal, struct util_err *err)
{
	char *stored = NULL;
	int ret = -1;

	if (db_calibration_record(db, calib_id(cal), &stored, err) != 0)
		return -1;
	if (strcmp(stored, calib_text(cal)) == 0)
		ret = 0;
	else
		util_err_set(err, db_path(db), 0, "calib", "run %lld channel %s is on calibration "
		    "%s as stored, whose text differs from this record's: a changed calibration "
		    "needs a new id (nothing changed)", (long long)run_id, ch->name, calib_id(cal));
	free(stored);
	return ret;
}

/*
 * The rules of db_calib_apply for one run, inside the caller's transaction
 * (which the caller rolls back on -1: a refusal may come after other
 * statements of the unit).  The run's changes are appended to *l, all
 * stamped now.  0 done (perhaps nothing to change); 1 the run has no
 * channel to apply cal to (no channel named channel, or none of cal's
 * quantity), err saying so and nothing written; -1 refused or failed, err
 * naming the run and why.  With check set nothing is written and nothing
 * appended: the rules only, and a changed speed channel's new measured
 * speed into *spd; without it a known *spd is used instead of reading the
 * counts again (spd may be NULL: worked out here).
 */
static int
apply_run(struct db *db, int64_t run_id, const char *channel, const struct calib *cal,
    const char *now, int check, struct apply_speed *spd, struct change_list *l,
    struct util_err *err)
{
	struct db_channel *chs = NULL;
	struct db_calib_change *c;
	struct db_calibration rec;
	struct db_run run;
	sqlite3_stmt *st = NULL;
	char foreign[200] = "", one[2 * DB_TEXT_SHORT + 4];
	size_t n = 0, i, first = l->n, matched = 0, nforeign = 0, nquantity = 0;
	int ret = -1, speed_changed = 0, text_same = 0;
	static const char *const derived[] = {
		"DELETE FROM channel_stats WHERE run_id = ?1",
		"DELETE FROM run_results WHERE run_id = ?1",
		"DELETE FROM comparisons WHERE run_id = ?1",
	};

	if (db_run_get(db, run_id, &run, err) != 0)
		goto out;
	/*
	 * tankd converts a run it records with the records it started it
	 * with, and its close then stored runs.measured_speed_mps on the old
	 * speed record under a channel re-pointed to the new one.  A run
	 * left open by a crash is closed (interrupted) when tankd starts.
	 */
	if (strcmp(run.status, DB_RUN_OPEN) == 0) {
		util_err_set(err, db_path(db), 0, "run", "run %lld is open (being recorded, or "
		    "left by a crash until tankd starts again); re-calibrate it once it is closed",
		    (long long)run_id);
		goto out;
	}
	if (db_channel_list(db, run_id, &chs, &n, err) != 0)
		goto out;
	for (i = 0; i < n; i++)
		nquantity += strcmp(chs[i].quantity, calib_quantity(cal)) == 0;
	for (i = 0; i < n; i++) {
		if (channel != NULL) {
			if (strcmp(chs[i].name, channel) != 0)
				continue;
			if (strcmp(chs[i].quantity, calib_quantity(cal)) != 0) {
				util_err_set(err, db_path(db), 0, "channel",
				    "run %lld channel %s measures %s; calibration %s is for %s",
				    (long long)run_id, channel, chs[i].quantity, calib_id(cal),
				    calib_quantity(cal));
				goto out;
			}
		} else if (strcmp(chs[i].quantity, calib_quantity(cal)) != 0) {
			continue;
		}
		matched++;
		if (channel == NULL) {
			int same = 0;

			if (channel_same_instrument(db, &chs[i], cal, &same, err) != 0)
				goto out;
			/*
			 * A lone channel of the quantity with no calibration is
			 * unambiguous (the common case of a first calibration);
			 * anything else not on this instrument is another
			 * instrument's channel, and guessing would silently give it
			 * the wrong sensitivity.
			 */
			if (!same && !(nquantity == 1 && chs[i].calib_id[0] == '\0')) {
				/* collect them all: the refusal names every one */
				snprintf(one, sizeof one, "%s (%s)", chs[i].name,
				    chs[i].calib_id[0] ? chs[i].calib_id : "no calibration");
				util_str_append(foreign, sizeof foreign, ", ", one);
				nforeign++;
				continue;
			}
		}
		if (strcmp(chs[i].calib_id, calib_id(cal)) == 0) {
			/*
			 * Already on that id, so nothing to change, but only if it
			 * is this record: one fitted again under the id the run
			 * uses (tank calib fit --force) was answered "already on
			 * calibration ID, nothing changed", exit 0, the run left on
			 * the stored text; a change would have been refused, as
			 * db_calibration_put refuses another text under a stored id.
			 */
			if (!text_same && same_text_stored(db, run_id, &chs[i], cal, err) != 0)
				goto out;
			text_same = 1;
			continue;
		}
		if ((c = change_list_add(db, l, err)) == NULL)
			goto out;
		c->run_id = run_id;
		c->idx = chs[i].idx;
		snprintf(c->name, sizeof c->name, "%s", chs[i].name);
		snprintf(c->old_id, sizeof c->old_id, "%s", chs[i].calib_id);
		snprintf(c->new_id, sizeof c->new_id, "%s", calib_id(cal));
		if (strcmp(chs[i].quantity, "speed") == 0)
			speed_changed = 1;
		snprintf(chs[i].calib_id, sizeof chs[i].calib_id, "%s", calib_id(cal));
	}
	if (matched == 0) {
		if (channel != NULL)
			util_err_set(err, db_path(db), 0, "channel", "run %lld has no channel '%s'",
			    (long long)run_id, channel);
		else
			util_err_set(err, db_path(db), 0, "calib",
			    "run %lld has no %s channel for calibration %s", (long long)run_id,
			    calib_quantity(cal), calib_id(cal));
		ret = 1;
		goto out;
	}
	if (nforeign > 0) {
		util_err_set(err, db_path(db), 0, "channel",
		    "run %lld: calibration %s is for instrument %s, but %s channel%s %.200s %s "
		    "not on one of its records: name the channel with --channel",
		    (long long)run_id, calib_id(cal), calib_instrument(cal), calib_quantity(cal),
		    nforeign > 1 ? "s" : "", foreign, nforeign > 1 ? "are" : "is");
		goto out;
	}
	if (l->n == first) {
		ret = 0;
		goto out;
	}
	if (check) {
		if (speed_changed && spd != NULL) {
			if (run_measured_speed(db, &run, chs, n, cal, &spd->mps, err) != 0)
				goto out;
			spd->known = 1;
			i = speed_channel(chs, n);
			spd->idx = i < n ? chs[i].idx : -1;
			snprintf(spd->calib_id, sizeof spd->calib_id, "%s", i < n ? chs[i].calib_id : "");
		}
		l->n = first;
		ret = 0;
		goto out;
	}

	memset(&rec, 0, sizeof rec);
	snprintf(rec.id, sizeof rec.id, "%s", calib_id(cal));
	snprintf(rec.instrument, sizeof rec.instrument, "%s", calib_instrument(cal));
	snprintf(rec.quantity, sizeof rec.quantity, "%s", calib_quantity(cal));
	snprintf(rec.unit, sizeof rec.unit, "%s", calib_unit(cal));
	snprintf(rec.created_utc, sizeof rec.created_utc, "%sT00:00:00.000Z", calib_date(cal));
	if (db_calibration_put(db, &rec, calib_text(cal), err) != 0)
		goto out;

	for (i = first; i < l->n; i++) {
		struct db_event ev;

		c = &l->v[i];
		if (db_stmt_prep(db, "UPDATE channels SET calib_id = ?1, unit = ?2 "
		    "WHERE run_id = ?3 AND idx = ?4", &st, err))
			goto out;
		sqlite3_bind_text(st, 1, c->new_id, -1, SQLITE_TRANSIENT);
		sqlite3_bind_text(st, 2, calib_unit(cal), -1, SQLITE_TRANSIENT);
		sqlite3_bind_int64(st, 3, run_id);
		sqlite3_bind_int(st, 4, c->idx);
		if (sqlite3_step(st) != SQLITE_DONE) {
			db_sql_err(db, err, "re-pointing a channel");
			goto out;
		}
		sqlite3_finalize(st);
		st = NULL;

		if (db_calib_history_add(db, run_id, c->idx, c->old_id, c->new_id, now, err) != 0)
			goto out;

		memset(&ev, 0, sizeof ev);
		ev.session_id = run.session_id;
		ev.run_id = run_id;
		ev.scan = -1;
		ev.channel_idx = c->idx;
		snprintf(ev.t_utc, sizeof ev.t_utc, "%s", now);
		snprintf(ev.kind, sizeof ev.kind, "calib_apply");
		snprintf(ev.detail, sizeof ev.detail, "channel %s: calibration %s -> %s",
		    c->name, c->old_id[0] ? c->old_id : "(none)", c->new_id);
		if (db_event_add(db, &ev, NULL, err) != 0)
			goto out;
	}
	if (speed_changed) {
		/* the listing's quick speed was the old chain's: work it out again */
		double mps;

		if (apply_speed_current(spd, chs, n))
			mps = spd->mps;
		else if (run_measured_speed(db, &run, chs, n, NULL, &mps, err) != 0)
			goto out;
		if (db_stmt_prep(db, "UPDATE runs SET measured_speed_mps = ?1 WHERE id = ?2", &st, err))
			goto out;
		if (isnan(mps))
			sqlite3_bind_null(st, 1);
		else
			sqlite3_bind_double(st, 1, mps);
		sqlite3_bind_int64(st, 2, run_id);
		if (sqlite3_step(st) != SQLITE_DONE) {
			db_sql_err(db, err, "updating the measured speed");
			goto out;
		}
		sqlite3_finalize(st);
		st = NULL;
	}
	for (i = 0; i < UTIL_ARRAY_LEN(derived); i++) {
		if (db_stmt_prep(db, derived[i], &st, err))
			goto out;
		sqlite3_bind_int64(st, 1, run_id);
		if (sqlite3_step(st) != SQLITE_DONE) {
			db_sql_err(db, err, "deleting results of the old calibration");
			goto out;
		}
		sqlite3_finalize(st);
		st = NULL;
	}
	ret = 0;
out:
	sqlite3_finalize(st);
	free(chs);
	return ret;
}

/*
 * Commit when ok, else roll back; then hand the list over (NULL when
 * empty) or free it.  Returns 0 when committed.
 */
static int
apply_end(struct db *db, int ok, struct change_list *l, struct db_calib_change **changes,
    size_t *nchanges, struct util_err *err)
{
	if (ok && db_commit(db, err) != 0)
		ok = 0;
	if (!ok)
		db_rollback(db);
	if (!ok || l->n == 0) {
		free(l->v);
		return ok ? 0 : -1;
	}
	*changes = l->v;
	*nchanges = l->n;
	return 0;
}

int
db_calib_apply(struct db *db, int64_t run_id, const char *channel, const struct calib *cal,
    struct db_calib_change **changes, size_t *nchanges, struct util_err *err)
{
	struct change_list l = { NULL, 0, 0 };
	char now[DB_TEXT_UTC];

	*changes = NULL;
	*nchanges = 0;
	if (db_begin(db, err) != 0)
		return -1;
	util_utc_iso(util_now_s(), now, sizeof now);
	return apply_end(db, apply_run(db, run_id, channel, cal, now, 0, NULL, &l, err) == 0, &l,
	    changes, nchanges, err);
}

/* A refused session apply's message (naming the run and why) says what became of the others. */
static void
none_changed(int64_t session_id, struct util_err *err)
{
	char note[160];

	snprintf(note, sizeof note, "no run of session %lld was changed", (long long)session_id);
	if (err != NULL)
		util_str_append(err->msg, sizeof err->msg, "; ", note);
}

int
db_calib_apply_session(struct db *db, int64_t session_id, const char *channel,
    const struct calib *cal, struct db_calib_change **changes, size_t *nchanges,
    int64_t **skipped, size_t *nskipped, struct util_err *err)
{
	struct change_list l = { NULL, 0, 0 };
	struct db_session sess;
	struct db_run *runs = NULL;
	struct apply_speed *spd = NULL;
	int64_t *skip = NULL;
	char now[DB_TEXT_UTC];
	size_t nruns = 0, nskip = 0, i, k;
	int ret = -1, ok, rc;

	*changes = NULL;
	*nchanges = 0;
	*skipped = NULL;
	*nskipped = 0;
	util_utc_iso(util_now_s(), now, sizeof now);
	memset(&sess, 0, sizeof sess);
	if (db_session_get(db, session_id, &sess, err) != 0 ||
	    db_run_list(db, session_id, &runs, &nruns, err) != 0)
		goto out;
	if ((skip = calloc(nruns ? nruns : 1, sizeof *skip)) == NULL ||
	    (spd = calloc(nruns ? nruns : 1, sizeof *spd)) == NULL) {
		util_err_set(err, db_path(db), 0, NULL, "out of memory");
		goto out;
	}
	/* every run checked before any is written: a refusal changes none */
	for (i = 0; i < nruns; i++) {
		if ((rc = apply_run(db, runs[i].id, channel, cal, now, 1, &spd[i], &l, err)) < 0) {
			none_changed(session_id, err);
			goto out;
		}
		if (rc == 1)
			skip[nskip++] = runs[i].id;
	}
	if (nskip == nruns) {
		if (channel != NULL)
			util_err_set(err, db_path(db), 0, "channel",
			    "session %lld has no run with a channel '%s'", (long long)session_id,
			    channel);
		else
			util_err_set(err, db_path(db), 0, "calib",
			    "session %lld has no run with a %s channel for calibration %s",
			    (long long)session_id, calib_quantity(cal), calib_id(cal));
		goto out;
	}
	/*
	 * Then all in one transaction, every run or none, with each speed
	 * worked out above: the write lock is held for the updates alone, a
	 * few statements a run, never for the session's counts.  (A
	 * transaction a run instead let tankd's writer, polling the lock,
	 * find it free only between two of them: it still lost scans.)
	 */
	if (db_begin(db, err) != 0)
		goto out;
	for (i = 0, k = 0; i < nruns; i++) {
		if (k < nskip && skip[k] == runs[i].id) {
			k++;
			continue;
		}
		if (apply_run(db, runs[i].id, channel, cal, now, 0, &spd[i], &l, err) < 0) {
			none_changed(session_id, err);
			break;
		}
	}
	ok = i == nruns;
	if (apply_end(db, ok, &l, changes, nchanges, err) == 0)
		ret = 0;
	l.v = NULL;
out:
	free(runs);
	free(spd);
	free(l.v);
	if (ret != 0) {
		free(skip);
		return -1;
	}
	if (nskip == 0)
		free(skip);
	else {
		*skipped = skip;
		*nskipped = nskip;
	}
	return 0;
}

int
db_calib_history_list(struct db *db, int64_t run_id, struct db_calib_history **out,
    size_t *nout, struct util_err *err)
{
	sqlite3_stmt *st = NULL;
	struct db_calib_history *h;
	void *v = NULL;
	size_t n = 0, cap = 0;
	int rc, ret = -1;

	*out = NULL;
	*nout = 0;
	if (db_stmt_prep(db, run_id > 0 ?
	    "SELECT id, run_id, channel_idx, old_calib_id, new_calib_id, applied_utc "
	    "FROM calib_history WHERE run_id = ?1 ORDER BY id" :
	    "SELECT id, run_id, channel_idx, old_calib_id, new_calib_id, applied_utc "
	    "FROM calib_history ORDER BY id", &st, err))
		return -1;
	if (run_id > 0)
		sqlite3_bind_int64(st, 1, run_id);
	while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
		if ((h = db_row_grow(&v, &n, &cap, sizeof *h)) == NULL) {
			util_err_set(err, db_path(db), 0, NULL, "out of memory");
			goto out;
		}
		h->id = sqlite3_column_int64(st, 0);
		h->run_id = sqlite3_column_int64(st, 1);
		h->channel_idx = sqlite3_column_int(st, 2);
		db_col_text_get(st, 3, h->old_id, sizeof h->old_id);
		db_col_text_get(st, 4, h->new_id, sizeof h->new_id);
		db_col_text_get(st, 5, h->applied_utc, sizeof h->applied_utc);
	}
	if (rc != SQLITE_DONE) {
		db_sql_err(db, err, "reading calib_history");
		goto out;
	}
	*out = v;
	*nout = n;
	v = NULL;
	ret = 0;
out:
	sqlite3_finalize(st);
	free(v);
	return ret;
}

int
db_calib_chain(struct db *db, const struct db_channel *ch, struct calib_chain *chain,
    struct calib **calp, struct util_err *err)
{
	struct calib_conv conv;
	struct calib *cal = NULL;
	char *text = NULL, label[160];

	*calp = NULL;
	if (calib_conv_parse(&conv, ch->converter, ch->range_min, ch->range_max, ch->maxdata,
	    err) != 0) {
		/* name the database and the channel: the parser knows neither */
		char msg[sizeof err->msg];

		if (err == NULL)
			return -1;
		memcpy(msg, err->msg, sizeof msg);
		return util_err_set(err, db_path(db), 0, "converter", "run %lld channel %.64s: %.200s",
		    (long long)ch->run_id, ch->name, msg);
	}
	if (ch->calib_id[0] != '\0') {
		if (db_calibration_record(db, ch->calib_id, &text, err) != 0)
			return -1;
		/* errors in a stored record name where it lives */
		snprintf(label, sizeof label, "%s: calibrations[%s]", db_path(db), ch->calib_id);
		cal = calib_parse(text, label, err);
		free(text);
		if (cal == NULL)
			return -1;
	}
	calib_chain_init(chain, &conv, cal, !isnan(ch->zero_volts), ch->zero_volts);
	*calp = cal;
	return 0;
}

int
db_calib_reading_range(struct db *db, int64_t run_id, int idx,
    const struct calib_chain *chain, double *lo, double *hi, int64_t *count,
    struct util_err *err)
{
	struct db_blockit *it = NULL;
	const uint32_t *c;
	int64_t first, total = 0;
	size_t n, i;
	double a = NAN, b = NAN;
	int rc;

	if (db_blockit_open(db, run_id, idx, &it, err) != 0)
		return -1;
	/*
	 * The chain is monotonic over the fitted range (fit refuses others),
	 * so the extreme readings are those of the extreme counts.
	 */
	{
		uint32_t mn = UINT32_MAX, mx = 0;

		while ((rc = db_blockit_next(it, &first, &c, &n, err)) == 1) {
			for (i = 0; i < n; i++) {
				if (c[i] < mn)
					mn = c[i];
				if (c[i] > mx)
					mx = c[i];
			}
			total += (int64_t)n;
		}
		db_blockit_close(it);
		if (rc < 0)
			return -1;
		if (total > 0) {
			double r0 = calib_chain_reading(chain, mn), r1 = calib_chain_reading(chain, mx);

			a = fmin(r0, r1);
			b = fmax(r0, r1);
		}
	}
	*lo = a;
	*hi = b;
	if (count != NULL)
		*count = total;
	return 0;
}
