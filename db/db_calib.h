/*
 * db_calib.h - the SQL of calibrations applied to stored runs: re-pointing
 * a run's channels to another calibration (tank calib apply), its history,
 * and the conversion chain of a stored channel for whoever reads values.
 *
 * A stored run keeps raw counts only; its engineering values are derived
 * on read through the channel's converter, its calibration (the record
 * stored in the database, not the file, so the run replays anywhere) and
 * its zero.  Re-calibrating a run therefore changes one id per channel
 * and never a sample.
 */
#ifndef TOWTANK_DB_CALIB_H
#define TOWTANK_DB_CALIB_H

#include <stddef.h>
#include <stdint.h>

#include "calib/calib.h"
#include "db/db.h"

struct util_err;

struct db_calib_change {
	int64_t run_id;			/* the run the channel belongs to */
	int idx;			/* channel position in the scan */
	char name[DB_TEXT_SHORT];
	char old_id[DB_TEXT_SHORT];	/* "": the channel had none */
	char new_id[DB_TEXT_SHORT];
};

/*
 * Re-point channels of run run_id to calibration cal: the one named
 * channel (its quantity must be the record's), or, with channel NULL,
 * the channels of the record's quantity that are on a record of the same
 * instrument (calib_instrument), plus a channel with no calibration when
 * it is the only one of that quantity.  With channel NULL, any other
 * channel of the quantity (another instrument's, or uncalibrated beside
 * others) refuses the whole call, err naming those channels: a second
 * load cell must not get this one's sensitivity by accident.  In one
 * transaction: the record is copied into calibrations (refused if that
 * id is stored with other text), channels.calib_id and unit are set,
 * calib_history gets old id, new id and time, and a calib_apply event is
 * added per channel; when a speed channel changed, runs.measured_speed_mps
 * is worked out again from the stored counts as tankd does (NULL when
 * tankd would store none); the run's derived results (channel_stats,
 * run_results, comparisons), made with the old calibration, are deleted.
 * Blocks are not touched.  Channels already on cal are left alone (no
 * history row).  *changes (malloc'd, caller frees; NULL when *n is 0)
 * lists what changed.
 */
int db_calib_apply(struct db *db, int64_t run_id, const char *channel, const struct calib *cal,
    struct db_calib_change **changes, size_t *n, struct util_err *err);

/*
 * db_calib_apply on every run of session session_id, zero records too, in
 * seq order and in ONE transaction: every run is changed or none.  A run
 * with no channel to apply cal to (no channel named channel; with channel
 * NULL, none of cal's quantity) is left alone and listed in *skipped
 * (malloc'd run ids, caller frees; NULL when *nskipped is 0); any other
 * refusal, on any run, refuses the whole call with err naming that run
 * and why, and nothing is written.  Refused too when the session does not
 * exist or no run of it has such a channel.  Every run is checked, and a
 * changed speed channel's measured speed worked out from its counts,
 * before the transaction begins: the write lock is held for the updates
 * only (under a millisecond a run), not for reading the session's counts.  The history rows and events are those the runs would get from
 * db_calib_apply one by one, with one time for all.  *changes as for
 * db_calib_apply, each naming its run.
 */
int db_calib_apply_session(struct db *db, int64_t session_id, const char *channel,
    const struct calib *cal, struct db_calib_change **changes, size_t *nchanges,
    int64_t **skipped, size_t *nskipped, struct util_err *err);

struct db_calib_history {
	int64_t id;
	int64_t run_id;
	int channel_idx;
	char old_id[DB_TEXT_SHORT];
	char new_id[DB_TEXT_SHORT];
	char applied_utc[DB_TEXT_UTC];
};

/* History of a run (run_id > 0) or of every run, oldest first.  *out malloc'd. */
int db_calib_history_list(struct db *db, int64_t run_id, struct db_calib_history **out,
    size_t *n, struct util_err *err);

/*
 * The chain of a stored channel: its converter text parsed, its
 * calibration parsed from the record stored in the database (*cal, caller
 * frees with calib_free; NULL when the channel has none, values in
 * volts), its zero.  chain->cal borrows *cal.
 */
int db_calib_chain(struct db *db, const struct db_channel *ch, struct calib_chain *chain,
    struct calib **cal, struct util_err *err);

/*
 * Smallest and largest reading (before zero subtraction) of a run-channel
 * through chain, over every stored count; *n (may be NULL) gets how many.
 * NaN both when the channel has no samples.
 */
int db_calib_reading_range(struct db *db, int64_t run_id, int idx,
    const struct calib_chain *chain, double *lo, double *hi, int64_t *n, struct util_err *err);

#endif
