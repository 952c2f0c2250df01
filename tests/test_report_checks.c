/*
 * test_report_checks.c - what the reduction must refuse or state rather
 * than turn into a wrong number (review reduce.md #1-#9).
 *
 * Each case writes a small session through the db API: runs at the seed
 * model's speeds whose drag and trim are the model-scale prediction there,
 * behind a carriage ramp, a steady part and a stop, with a little white
 * noise, through linear calibration records written here (value = c1 V,
 * in whatever unit the case needs) and a +-10 V 16-bit converter.  The
 * truth is therefore known, and every tolerance below is a multiple of the
 * reduced U plus one converter step.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <glob.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <sqlite3.h>
#include <zlib.h>

#include "calib/calib.h"
#include "common/util.h"
#include "db/db.h"
#include "db/db_internal.h"
#include "tests/lib_channel.h"
#include "tests/lib_dbfile.h"
#include "db/db_reduce.h"
#include "model/hydro.h"
#include "model/predict.h"
#include "model/water.h"
#include "report/report.h"
#include "report/session.h"

#define VEHICLE "model/vehicles/aamv.ini"
#define RATE_HZ 200.0
#define DEG (180.0 / 3.14159265358979323846)
#define G_N 9.80665			/* standard gravity, CGPM 1901 */

/* One channel as a case wants it recorded. */
struct chan_spec {
	const char *quantity;
	const char *unit;		/* of the calibration record; NULL: no calibration (V) */
	double per_si;			/* recorded value per value in N, m/s or deg */
	double c1;			/* calibration slope, unit per volt */
	double offset_v;		/* added to the signal in volts (drives a clip) */
};

struct run_spec {
	double v_mps;
	size_t n_chan;
	struct chan_spec ch[5];
	double water_c;			/* NaN: no thermometer */
	int zero;			/* 1: an at-rest zero record (drag noise zero_sd_n) */
};

/*
 * The steady part of every run (s), and one drag sample of each run
 * raised by spike_n at scan spike_i (0 N: none), for the time history's
 * decimation (test_history_keeps_spike).
 */
static double hold_s = 5.0, spike_n;
static size_t spike_i;

/*
 * Scans the last channel of every run lacks at its end (a channel whose
 * blocks stop early; test_channels_common_part), 0: none.
 */
static size_t last_chan_short;

/* White noise on the zero record's drag (N); the runs after it are zeroed by it. */
#define ZERO_SD_N 0.05
static double zero_sd_n = ZERO_SD_N;

/* The thermometer's calibration id ("": none) and channel unit; its signal
 * is 5 C per V whatever the record says. */
static const char *thermometer[2] = { "tp-c", "C" };

/*
 * A case may store its own text for one or two of the records below (a
 * fitted record with a real covariance): {id, text}, NULL id ends.
 */
static const char *cal_override[3][2];

struct run_truth {
	double v_mps, drag_n, trim_deg;
	int64_t run_id;
};

static char dbpath[256];

static void
die_err(const char *what, const struct util_err *e)
{
	fprintf(stderr, "%s: %s\n", what, e->msg);
	exit(1);
}

/*
 * A minimal linear calibration record, value = c0 + c1 x, input in volts,
 * with no curve uncertainty: u = s = u_b = 1e-4 c1 at every reading.
 */
static void
put_cal_line(struct db *db, const char *id, const char *quantity, const char *unit, double c0,
    double c1)
{
	char buf[1200];
	const char *text = buf;
	struct db_calibration dc;
	struct util_err e;
	struct calib *cal;
	double u_b = 1e-4 * c1;
	size_t k;

	util_err_clear(&e);
	snprintf(buf, sizeof buf,
	    "[calibration]\nformat = 1\nid = %s\ninstrument = %s\nquantity = %s\nunit = %s\n"
	    "input = volts\ndate = 2026-12-12\n\n[model]\nkind = polynomial\norder = 1\n"
	    "coef = %.17g, %.17g\ncov0 = 0, 0\ncov1 = 0, 0\ndof = 10\nresidual_sd = %.17g\n"
	    "max_error = 0\nhysteresis = 0\nu_b = %.17g\nu_k2 = %.17g\nrange_lo = %.17g\n"
	    "range_hi = %.17g\ninput_lo = -10\ninput_hi = 10\n", id, id, quantity, unit, c0, c1,
	    u_b, u_b, 2 * u_b, c0 - 10 * c1, c0 + 10 * c1);
	for (k = 0; k < 3 && cal_override[k][0] != NULL; k++)
		if (strcmp(cal_override[k][0], id) == 0)
			text = cal_override[k][1];
	if ((cal = calib_parse(text, id, &e)) == NULL)
		die_err(id, &e);
	memset(&dc, 0, sizeof dc);
	snprintf(dc.id, sizeof dc.id, "%s", id);
	snprintf(dc.instrument, sizeof dc.instrument, "%s", id);
	snprintf(dc.quantity, sizeof dc.quantity, "%s", quantity);
	snprintf(dc.unit, sizeof dc.unit, "%s", unit);
	snprintf(dc.created_utc, sizeof dc.created_utc, "2026-12-12");
	if (db_calibration_put(db, &dc, text, &e) != 0)
		die_err("calibration", &e);
	calib_free(cal);
}

static void
put_cal(struct db *db, const char *id, const char *quantity, const char *unit, double c1)
{
	put_cal_line(db, id, quantity, unit, 0.0, c1);
}

/*
 * The vehicle file with the line of KEY (the first line that starts with
 * it) set to "KEY = value" (value NULL: as shipped).
 */
static char *
vehicle_text_key(const char *key, const char *value)
{
	struct util_err e;
	char *t, *p, *eol, *out;
	size_t klen = strlen(key);

	util_err_clear(&e);
	if ((t = util_read_file(VEHICLE, NULL, &e)) == NULL)
		die_err(VEHICLE, &e);
	if (value == NULL)
		return t;
	for (p = t; p != NULL && strncmp(p, key, klen) != 0; p = strchr(p, '\n'), p = p ? p + 1 : p)
		;
	assert_non_null(p);
	eol = strchr(p, '\n');
	assert_non_null(eol);
	out = malloc(strlen(t) + klen + strlen(value) + 8);
	assert_non_null(out);
	sprintf(out, "%.*s%s = %s%s", (int)(p - t), t, key, value, eol);
	free(t);
	return out;
}

/* The vehicle file with its roughness_allowance line replaced (NULL: as shipped). */
static char *
vehicle_text(const char *dcf)
{
	return vehicle_text_key("roughness_allowance", dcf);
}

/*
 * Write a session of n runs (scale lambda, fresh water at 15 C unless
 * sea/temp say otherwise, the vehicle with roughness dcf stored with it).
 */
static void make_db_text(const char *kind, double temp_c, double lambda, char *vtext,
    const struct run_spec *rs, size_t n_runs, struct run_truth *truth);

static void
make_db(const char *kind, double temp_c, double lambda, const char *dcf,
    const struct run_spec *rs, size_t n_runs, struct run_truth *truth)
{
	make_db_text(kind, temp_c, lambda, vehicle_text(dcf), rs, n_runs, truth);
}

/* make_db with the vehicle text given (taken: freed here). */
static void
make_db_text(const char *kind, double temp_c, double lambda, char *vtext,
    const struct run_spec *rs, size_t n_runs, struct run_truth *truth)
{
	struct util_err e;
	struct db *db;
	struct db_session s;
	struct calib_conv conv;
	struct vehicle *veh;
	struct predict_opts po;
	struct predict_point pp;
	struct water_props wp;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	int64_t sid;
	size_t k, i, c;
	int64_t zero_run = 0;
	double zero_v[6] = { 0 };

	util_err_clear(&e);
	unlink(dbpath);
	if (db_open(dbpath, DB_OPEN_CREATE, 0, &db, &e) != 0)
		die_err(dbpath, &e);
	if ((veh = vehicle_load_text(vtext, "test vehicle", ".", NULL, 0, &e)) == NULL)
		die_err("vehicle", &e);
	memset(&s, 0, sizeof s);
	snprintf(s.tank, sizeof s.tank, "test");
	snprintf(s.model, sizeof s.model, "AAMV");
	snprintf(s.water_kind, sizeof s.water_kind, "%s", kind);
	s.water_temperature_c = temp_c;
	s.scale = lambda;
	if (db_session_create(db, &s, &sid, &e) != 0 || db_session_set_vehicle(db, sid, vtext, &e) != 0)
		die_err("session", &e);
	free(vtext);
	put_cal(db, "sp-ms", "speed", "m/s", 1.0);
	put_cal(db, "sp-kmh", "speed", "km/h", 3.6);
	put_cal(db, "sp-kn", "speed", "kn", 3600.0 / 1852.0);
	put_cal(db, "dr-n", "drag", "N", 1.0);
	put_cal(db, "dr-kgf", "drag", "kgf", 1.0 / G_N);
	put_cal(db, "dr-lbf", "drag", "lbf", 1.0 / 4.4482216152605);
	put_cal(db, "dr-kg", "drag", "kg", 1.0 / G_N);
	put_cal(db, "tr-deg", "trim", "deg", 1.0);
	put_cal(db, "tr-rad", "trim", "rad", 1.0 / DEG);
	put_cal(db, "hv-m", "heave", "m", 1.0);
	put_cal(db, "hv-mm", "heave", "mm", 1000.0);
	put_cal(db, "tp-c", "temperature", "C", 5.0);
	/* The same thermometer (5 C per V) read in K, degF, F and mV (the same
	 * volts mean the same water in the first three). */
	put_cal_line(db, "tp-k", "temperature", "K", 273.15, 5.0);
	put_cal_line(db, "tp-degf", "temperature", "degF", 32.0, 9.0);
	put_cal_line(db, "tp-f", "temperature", "F", 32.0, 9.0);
	put_cal_line(db, "tp-mv", "temperature", "mV", 0.0, 5.0);
	calib_conv_linear(&conv, -10.0, 10.0, 65535);
	if (water_props_at(WATER_FRESH, 15.0, &wp) != 0)
		die_err("water", &e);
	predict_opts_default(&po);
	po.density_kgpm3 = wp.density_kgpm3;
	po.viscosity_m2ps = wp.viscosity_m2ps;
	gsl_rng_set(rng, 7);
	for (k = 0; k < n_runs; k++) {
		const struct run_spec *r = &rs[k];
		struct db_run run;
		double V = r->v_mps, t_acc = V / 2.0, t_end = 1.0 + 2 * t_acc + hold_s;
		size_t n = (size_t)(t_end * RATE_HZ), nch = r->n_chan + (isfinite(r->water_c) ? 1 : 0);
		uint32_t *cnt[6];
		int seq;

		if (r->zero) {
			t_end = 6.0;
			n = (size_t)(t_end * RATE_HZ);
			truth[k].drag_n = truth[k].v_mps = 0;
			truth[k].trim_deg = 0.5;
		} else {
			assert_true(predict_point_at(veh, PREDICT_MODEL, V, &po, &pp) >= 0 &&
			    pp.status >= 0);
			truth[k].v_mps = V;
			truth[k].drag_n = pp.r_over_w * pp.weight_n;
			truth[k].trim_deg = pp.trim_rad * DEG;
		}
		memset(&run, 0, sizeof run);
		snprintf(run.kind, sizeof run.kind, "%s", r->zero ? "zero" : "run");
		run.zero_run_id = r->zero ? 0 : zero_run;
		run.session_id = sid;
		run.nominal_speed_mps = V;
		run.measured_speed_mps = NAN;
		run.scan_period_ns = (int64_t)(1e9 / RATE_HZ);
		snprintf(run.source, sizeof run.source, "test_report_checks");
		if (db_run_open(db, &run, &truth[k].run_id, &seq, &e) != 0)
			die_err("run", &e);
		for (c = 0; c < nch; c++) {
			const struct chan_spec *cs = c < r->n_chan ? &r->ch[c] : NULL;
			struct db_channel ch;
			char name[sizeof ch.name];

			snprintf(name, sizeof name, "%s%zu", cs ? cs->quantity : "water", c);
			test_board_channel(&ch, truth[k].run_id, (int)c, name,
			    cs ? cs->quantity : "temperature",
			    cs ? (cs->unit ? cs->unit : "V") : thermometer[1]);
			if (cs && cs->unit) {
				static const char *const ids[][2] = {
					{ "m/s", "sp-ms" }, { "km/h", "sp-kmh" }, { "kn", "sp-kn" },
					{ "N", "dr-n" }, { "kgf", "dr-kgf" }, { "lbf", "dr-lbf" },
					{ "kg", "dr-kg" }, { "deg", "tr-deg" }, { "rad", "tr-rad" },
					{ "m", "hv-m" }, { "mm", "hv-mm" },
				};
				size_t j;
				for (j = 0; j < sizeof ids / sizeof ids[0]; j++)
					if (strcmp(ids[j][0], cs->unit) == 0)
						snprintf(ch.calib_id, sizeof ch.calib_id, "%s", ids[j][1]);
				assert_true(ch.calib_id[0] != '\0');
			}
			if (cs == NULL)
				snprintf(ch.calib_id, sizeof ch.calib_id, "%s", thermometer[0]);
			/* As tankd does: the drag of a run after a zero record is zeroed
			 * by that record's mean volts. */
			ch.zero_volts = !r->zero && zero_run > 0 && cs && strcmp(cs->quantity, "drag") == 0 ?
			    zero_v[c] : NAN;
			if (db_channel_add(db, &ch, &e) != 0)
				die_err("channel", &e);
			cnt[c] = malloc(n * sizeof **cnt);
			assert_non_null(cnt[c]);
		}
		for (i = 0; i < n; i++) {
			double t = (double)i / RATE_HZ, v, f;
			if (t < 1.0)
				v = 0;
			else if (t < 1.0 + t_acc)
				v = 2.0 * (t - 1.0);
			else if (t < t_end - t_acc - 0.5)
				v = V;
			else
				v = fmax(0.0, V - 2.0 * (t - (t_end - t_acc - 0.5)));
			f = r->zero ? 0 : v / V;
			for (c = 0; c < nch; c++) {
				const struct chan_spec *cs = c < r->n_chan ? &r->ch[c] : NULL;
				double si, volts;
				if (cs == NULL) {	/* thermometer, 5 C per V */
					volts = (r->water_c + gsl_ran_gaussian(rng, 0.01)) / 5.0;
					cnt[c][i] = calib_conv_from_volts(&conv, volts);
					continue;
				}
				if (r->zero)
					si = strcmp(cs->quantity, "drag") == 0 ?
					    gsl_ran_gaussian(rng, zero_sd_n) :
					    gsl_ran_gaussian(rng, 0.004) +
					    (strcmp(cs->quantity, "trim") == 0 ? 0.5 : 0);
				else if (strcmp(cs->quantity, "speed") == 0)
					si = fmax(v + gsl_ran_gaussian(rng, 0.004), 0.01);
				else if (strcmp(cs->quantity, "drag") == 0)
					si = truth[k].drag_n * f * f + gsl_ran_gaussian(rng, 0.01) +
					    (i == spike_i ? spike_n : 0);
				else
					si = 0.5 + (truth[k].trim_deg - 0.5) * f + gsl_ran_gaussian(rng, 0.01);
				volts = si * cs->per_si / cs->c1 + cs->offset_v;
				cnt[c][i] = calib_conv_from_volts(&conv, volts);
			}
		}
		for (c = 0; c < nch; c++) {
			size_t n_c = c + 1 == nch && !r->zero ? n - last_chan_short : n;
			for (i = 0; i < n_c; i += (size_t)RATE_HZ) {
				size_t m = n_c - i < (size_t)RATE_HZ ? n_c - i : (size_t)RATE_HZ;
				if (db_block_append(db, truth[k].run_id, (int)c, (int64_t)i, cnt[c] + i, m,
				    &e) != 0)
					die_err("block", &e);
			}
			if (r->zero && c < 6) {
				double sum = 0;
				for (i = 0; i < n; i++)
					sum += calib_conv_to_volts(&conv, (double)cnt[c][i]);
				zero_v[c] = sum / (double)n;
			}
			/* cppcheck-suppress arrayIndexOutOfBoundsCond ; nch <= 6 (ch[5], water) */
			free(cnt[c]);
		}
		if (db_run_close(db, truth[k].run_id, DB_RUN_OK, (int64_t)n, V, &e) != 0)
			die_err("close", &e);
		if (r->zero)
			zero_run = truth[k].run_id;
	}
	vehicle_free(veh);
	gsl_rng_free(rng);
	db_close(db);
}

/*
 * strdup, linked through --wrap=strdup (test_report_checks.ldflags): when
 * strdup_fail_at is N > 0, the Nth call from then on returns NULL, as
 * out of memory does; strdup_calls counts the calls.
 */
char *__real_strdup(const char *s);
char *__wrap_strdup(const char *s);
static int strdup_fail_at, strdup_calls;

char *
__wrap_strdup(const char *s)
{
	if (strdup_fail_at > 0 && ++strdup_calls == strdup_fail_at)
		return NULL;
	return __real_strdup(s);
}

/* Channels as tankd records the seed rig: m/s, N, deg. */
#define CH_SPEED { "speed", "m/s", 1.0, 1.0, 0 }
#define CH_DRAG { "drag", "N", 1.0, 1.0, 0 }
#define CH_TRIM { "trim", "deg", 1.0, 1.0, 0 }
#define PLAIN(v) { v, 3, { CH_SPEED, CH_DRAG, CH_TRIM }, NAN, 0 }

static struct report_data
build(int store, struct util_err *e, int *rc)
{
	struct db *db;
	struct report_opts o;
	struct report_data d;

	memset(&d, 0, sizeof d);
	util_err_clear(e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, e), 0);
	report_opts_default(&o);
	o.store = store;
	*rc = report_session_build(db, 1, &o, &d, e);
	db_close(db);
	return d;
}

static struct report_data
build_ok(int store)
{
	struct util_err e;
	int rc;
	struct report_data d = build(store, &e, &rc);

	if (rc != 0)
		fail_msg("build: %s", e.msg);
	return d;
}

/*
 * reduce.md #1: both sides of the full-scale comparison carry the vehicle
 * file's Delta C_F as given.  The full-scale prediction uses
 * vehicle_info_at(PREDICT_FULL).dcf (model/predict.c, sc->dcf); the
 * extrapolated test must use the same value, 0 and negatives included
 * (the old code put ITTC-78's 0.0002-0.0004 on the test side for both).
 * C_TS - (C_TM - C_FM + C_FS) is the allowance actually added; checked to
 * 1e-12 (rounding).  With the same allowance on both sides, the model's
 * own prediction extrapolated differs from the full-scale prediction only
 * by the 2-D method on the static wetted area (model.md #2: -7 % to -19 %
 * at Fn_vol 2.5-4, the extrapolation below the prediction); with ITTC-78
 * on the test side it came out up to 16 % higher than with the vehicle's.
 */
static void
test_roughness_same_both_sides(void **state)
{
	static const char *const dcfs[] = { NULL, "0", "-0.0001", "0.0002" };
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(3.3) };
	struct run_truth truth[2];
	size_t j, k;

	(void)state;
	for (j = 0; j < sizeof dcfs / sizeof dcfs[0]; j++) {
		struct util_err e;
		struct vehicle *veh;
		struct vehicle_info fi;
		struct report_data d;
		char *vt = vehicle_text(dcfs[j]);

		util_err_clear(&e);
		veh = vehicle_load_text(vt, "v", ".", NULL, 0, &e);
		assert_non_null(veh);
		assert_int_equal(vehicle_info_at(veh, PREDICT_FULL, &fi), 0);
		vehicle_free(veh);
		free(vt);
		make_db("fresh", 15.0, 15.28, dcfs[j], rs, 2, truth);
		d = build_ok(0);
		for (k = 0; k < 2; k++) {
			const struct report_run *r = &d.runs[k];
			double added;
			assert_true(r->usable);
			assert_true(r->ship_ok && isfinite(r->ship_r_over_w_pred));
			added = r->ship.c_ts - (r->ship.c_tm - r->ship.c_fm + r->ship.c_fs);
			print_message("roughness %s: vehicle dcf %.6g, test side %.6g (added %.6g); "
			    "ship R/W test %.5f pred %.5f\n", dcfs[j] ? dcfs[j] : "(file)", fi.dcf,
			    r->ship.delta_cf, added, r->ship.r_over_w, r->ship_r_over_w_pred);
			assert_true(r->ship.delta_cf == fi.dcf);
			assert_true(fabs(added - fi.dcf) <= 1e-12);
		}
		report_data_free(&d);
	}
}

/*
 * The 2-D extrapolation takes C_FM and C_FS from the vehicle file's
 * [friction] line, as the full-scale prediction it is set against does
 * (model/friction.c: the choice reaches every method).  It used ITTC-57
 * whatever the file said, so a Schoenherr vehicle's extrapolated tests
 * carried ITTC-57's friction correction (C_FM - C_FS) and its prediction
 * Schoenherr's: at model Re 8.5e5 and 1.2e6 (ship 4.9e7 and 6.9e7) the
 * two corrections differ by 0.00029 and 0.00023, 2 % and 4 % of the
 * ship's C_T.  Each C_F is checked against friction_cf at the Re it
 * belongs to (the ship's as reported, the model's as the run's own
 * non-dimensional Re, the same V L / nu) to 1e-12 (rounding), and so is
 * C_TS - C_TM = C_FS - C_FM + Delta C_F.  The runs' C_F column is on the
 * same line and its heading names it: it had been ITTC-57 whatever the
 * file said, labelled so (run 1, Re 8.5e5: 0.004853 against Schoenherr's 0.004547).
 */
static void rm_tree(const char *dir);

static void
test_extrapolation_friction_line(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(3.3) };
	static const char *const lines[] = { "ittc57", "schoenherr" };
	static const enum friction_line ids[] = { FRICTION_ITTC57, FRICTION_SCHOENHERR };
	struct run_truth truth[2];
	size_t j, k;

	(void)state;
	for (j = 0; j < 2; j++) {
		struct report_data d;

		make_db_text("fresh", 15.0, 15.28, vehicle_text_key("line", lines[j]), rs, 2, truth);
		d = build_ok(0);
		for (k = 0; k < 2; k++) {
			const struct report_run *r = &d.runs[k];
			double cfm, cfs;

			assert_true(r->usable && r->ship_ok);
			assert_true(friction_cf(ids[j], r->nd.re, &cfm) >= 0);
			assert_true(friction_cf(ids[j], r->ship.re, &cfs) >= 0);
			print_message("%s: Re %.4g -> %.4g, C_FM %.6f (line's %.6f), C_FS %.6f "
			    "(line's %.6f), C_TS %.6f\n", lines[j], r->nd.re, r->ship.re, r->ship.c_fm,
			    cfm, r->ship.c_fs, cfs, r->ship.c_ts);
			assert_true(fabs(r->ship.c_fm - cfm) <= 1e-12);
			assert_true(fabs(r->ship.c_fs - cfs) <= 1e-12);
			assert_true(fabs(r->ship.c_ts - r->ship.c_tm - (cfs - cfm + r->ship.delta_cf)) <=
			    1e-12);
			/* the run's own C_F column, on the same line */
			assert_true(fabs(r->nd.c_f - cfm) <= 1e-12);
		}
		/* and its heading names that line, in both forms */
		{
			static const char *const md_h[] = { "| C_F (ITTC-57) |", "| C_F (Schoenherr) |" };
			static const char *const html_h[] = { "<th>C<sub>F</sub> (ITTC-57)</th>",
				"<th>C<sub>F</sub> (Schoenherr)</th>" };
			char dir[300], path[340], *txt;
			struct util_err e;

			util_err_clear(&e);
			snprintf(dir, sizeof dir, "%s.cf", dbpath);
			assert_int_equal(mkdir(dir, 0700), 0);
			if (report_figures_write(&d, dir, NULL, &e) != 0 ||
			    report_docs_write(&d, dir, &e) != 0)
				fail_msg("report: %s", e.msg);
			snprintf(path, sizeof path, "%s/report.md", dir);
			assert_non_null(txt = util_read_file(path, NULL, &e));
			if (strstr(txt, md_h[j]) == NULL || strstr(txt, md_h[1 - j]) != NULL)
				fail_msg("%s: no '%s' alone in report.md", lines[j], md_h[j]);
			free(txt);
			snprintf(path, sizeof path, "%s/report.html", dir);
			assert_non_null(txt = util_read_file(path, NULL, &e));
			if (strstr(txt, html_h[j]) == NULL || strstr(txt, html_h[1 - j]) != NULL)
				fail_msg("%s: no '%s' alone in report.html", lines[j], html_h[j]);
			free(txt);
			rm_tree(dir);
		}
		report_data_free(&d);
	}
}

/*
 * reduce.md #2: a drag that runs into +10 V (0.9 V of signal on a 9.9 V
 * offset, the review's sim_offset_v case) is left out, with the channel
 * and the number of clipped scans; the unclipped run beside it is kept and
 * is the only one in the error summary.
 */
static void
test_clipped_drag_left_out(void **state)
{
	static const struct run_spec rs[] = {
		PLAIN(1.5),
		{ 2.1, 3, { CH_SPEED, { "drag", "N", 1.0, 1.0, 9.9 }, CH_TRIM }, NAN, 0 },
	};
	struct run_truth truth[2];
	struct report_data d;
	struct db_run_result rr;
	struct util_err e;
	struct db *db;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(1);
	print_message("clipped run: usable %d, why '%s'\n", d.runs[1].usable, d.runs[1].why);
	assert_true(d.runs[0].usable);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel drag1 clipped"));
	assert_non_null(strstr(d.runs[1].why, "scans of the steady window"));
	assert_int_equal(d.err_r_over_w.n, 1);
	report_data_free(&d);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_run_result_get(db, truth[1].run_id, &rr, &e), 1);
	db_close(db);
}

/*
 * The other end of the converter and the fourth channel: a drag offset by
 * -30 V (its signal is below 20 N) reads raw 0 in every scan (counts stop
 * at 0, calib_conv_from_volts)
 * and a thermometer at 60 C (12 V at 5 C per V) raw maxdata; each run is
 * left out naming its channel as clipped (the thermometer's run not for
 * its water outside the table, which it would also be: the clip is what
 * the readings are).
 */
static void
test_clipped_low_and_thermometer(void **state)
{
	static const struct run_spec rs[] = {
		PLAIN(1.5),
		{ 2.1, 3, { CH_SPEED, { "drag", "N", 1.0, 1.0, -30.0 }, CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { CH_SPEED, CH_DRAG, CH_TRIM }, 60.0, 0 },
	};
	struct run_truth truth[3];
	struct report_data d;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 3, truth);
	d = build_ok(0);
	print_message("low clip: '%s'; thermometer: '%s'\n", d.runs[1].why, d.runs[2].why);
	assert_true(d.runs[0].usable);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel drag1 clipped (raw 0 or maxdata 65535)"));
	assert_false(d.runs[2].usable);
	assert_non_null(strstr(d.runs[2].why, "channel water3 clipped (raw 0 or maxdata 65535)"));
	report_data_free(&d);
}

/*
 * Which channel is the run's speed, and over which scans: the first
 * channel of quantity speed (a second one, offset by 0.5 V = 0.5 m/s,
 * is shown in the channel table but is not the run's speed), and the
 * scans all channels have.  Run 2's trim channel stops 400 scans (2 s)
 * early, at 1,100 of 1,500 (5.5 s), before the carriage's plateau ends
 * (6.25 s): the window lies within the common 5.5 s and the trim's mean
 * is its own.  Speeds within 4 U plus two converter steps of the truth.
 */
static void
test_channels_first_and_common_part(void **state)
{
	static const struct run_spec rs[] = {
		{ 2.1, 4, { CH_SPEED, CH_DRAG, CH_TRIM, { "speed", "m/s", 1.0, 1.0, 0.5 } }, NAN, 0 },
		PLAIN(1.5),
	};
	struct run_truth truth[2];
	struct report_data d;
	const double q = 20.0 / 65535;	/* one count, in m/s at 1 m/s per V */
	const struct report_run *r;

	(void)state;
	last_chan_short = 400;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	last_chan_short = 0;
	d = build_ok(0);
	r = &d.runs[0];
	print_message("run 1: V %.4f (second channel %.4f), run 2: window %.3f-%.3f s, trim %.4f "
	    "(truth %.4f)\n", r->speed_mps, r->chan[3].st.mean, d.runs[1].t1_s, d.runs[1].t2_s,
	    d.runs[1].trim_deg, truth[1].trim_deg);
	assert_true(r->usable);
	assert_true(fabs(r->speed_mps - 2.1) <= 4 * r->u_speed_mps + 2 * q);
	assert_true(fabs(r->chan[3].st.mean - 2.6) <= 4 * r->chan[3].st.u + 2 * q);
	r = &d.runs[1];
	assert_true(r->usable);
	assert_true(r->t2_s <= 1100 / RATE_HZ + 1e-9);
	assert_true(fabs(r->trim_deg - truth[1].trim_deg) <= 4 * r->u_trim_deg + 2 * q);
	report_data_free(&d);
}

/*
 * The operator's window as sample indices (README report: used as given,
 * clipped to the run; fewer than 3 samples, or outside the run, leave the
 * run out).  Runs of 1,500 scans at 200 Hz, 0 to 7.5 s: [2.0037, 5.0] s
 * is scans [401, 1000) (400.74 rounded to the nearest scan), 599 samples;
 * [5.0, 7.5025] ends half a scan past the last, clipped to [1000, 1500),
 * 500; [3.0, 3.01] holds 2 samples and [3.0, 3.015] 3; t1 = -0.5 s, which
 * db_window_set_operator refuses and a hand-edited file can hold, is
 * outside the run.
 */
static void
test_operator_window_edges(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(1.5), PLAIN(1.5), PLAIN(1.5),
		PLAIN(1.5) };
	static const double w[][2] = { { 2.0037, 5.0 }, { 5.0, 7.5025 }, { 3.0, 3.01 },
		{ 3.0, 3.015 } };
	struct run_truth truth[5];
	struct report_data d;
	struct util_err e;
	struct db *db;
	sqlite3 *sq;
	char sql[200];
	size_t k;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 5, truth);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	for (k = 0; k < 4; k++)
		assert_int_equal(db_window_set_operator(db, truth[k].run_id, w[k][0], w[k][1], &e), 0);
	db_close(db);
	assert_int_equal(sqlite3_open(dbpath, &sq), SQLITE_OK);
	snprintf(sql, sizeof sql, "INSERT INTO windows (run_id, t1_s, t2_s, source, set_utc) "
	    "VALUES (%lld, -0.5, 3.0, 'operator', '2026-12-12T00:00:00Z')",
	    (long long)truth[4].run_id);
	assert_int_equal(sqlite3_exec(sq, sql, NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(sq);
	d = build_ok(0);
	for (k = 0; k < 5; k++)
		print_message("run %zu: usable %d n %zu why '%s'\n", k + 1, d.runs[k].usable,
		    d.runs[k].usable ? d.runs[k].chan[0].st.n : 0, d.runs[k].why);
	assert_true(d.runs[0].usable && d.runs[0].window_operator);
	assert_int_equal(d.runs[0].chan[0].st.n, 599);
	assert_true(d.runs[1].usable);
	assert_int_equal(d.runs[1].chan[0].st.n, 500);
	assert_false(d.runs[2].usable);
	assert_non_null(strstr(d.runs[2].why, "fewer than 3 samples"));
	assert_true(d.runs[3].usable);
	assert_int_equal(d.runs[3].chan[0].st.n, 3);
	assert_false(d.runs[4].usable);
	assert_non_null(strstr(d.runs[4].why, "outside the run"));
	report_data_free(&d);
}

/*
 * The model-scale comparison is the prediction in the session's measured
 * water (25 C here, where the vehicle file's model water is
 * fresh at 15 C): each run's at its measured speed (and the full-scale
 * prediction at its ship speed, trim in degrees), and the curve of
 * Figs 13-14, whose point i at Fn_vol 1.1 max(Fn_vol) (i + 1) / 120
 * (README report: the tested range and a little beyond) is
 * predict_point_at at vehicle_speed_at_fn's speed with the ITTC water at
 * 25 C, to 1e-12 relative (the same computation); that 15 C water gives
 * another curve is checked too, so the comparison can fail.
 */
static void
test_prediction_session_water(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(2.7) };
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	struct vehicle *veh;
	struct water_props w25, w15;
	struct predict_opts po, po15, pf;
	double fn_max = 0;
	size_t i, n_cmp = 0, n_differ = 0;

	(void)state;
	make_db("fresh", 25.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	util_err_clear(&e);
	assert_non_null(veh = vehicle_load_file(VEHICLE, NULL, 0, NULL, &e));
	assert_int_equal(water_props_at(WATER_FRESH, 25.0, &w25), 0);
	assert_int_equal(water_props_at(WATER_FRESH, 15.0, &w15), 0);
	predict_opts_default(&po);
	po.density_kgpm3 = w25.density_kgpm3;
	po.viscosity_m2ps = w25.viscosity_m2ps;
	po15 = po;
	po15.density_kgpm3 = w15.density_kgpm3;
	po15.viscosity_m2ps = w15.viscosity_m2ps;
	for (i = 0; i < 2; i++) {
		struct predict_point pp, p15;
		const struct report_run *r = &d.runs[i];
		assert_true(r->usable && r->pred_ok);
		fn_max = fmax(fn_max, r->nd.fn_vol);
		/* each run's prediction too: at its measured speed, in that water */
		assert_true(predict_point_at(veh, PREDICT_MODEL, r->speed_mps, &po, &pp) >= 0);
		assert_true(predict_point_at(veh, PREDICT_MODEL, r->speed_mps, &po15, &p15) >= 0);
		print_message("run %d: R/W_pred %.8f (25 C %.8f, 15 C %.8f)\n", r->seq,
		    r->r_over_w_pred, pp.r_over_w, p15.r_over_w);
		assert_true(fabs(r->r_over_w_pred / pp.r_over_w - 1) < 1e-12);
		assert_true(fabs(p15.r_over_w / pp.r_over_w - 1) > 1e-6);
		/* the full-scale prediction at the ship speed, its trim in degrees */
		predict_opts_default(&pf);
		assert_true(r->ship_ok);
		assert_true(predict_point_at(veh, PREDICT_FULL, r->ship.speed_mps, &pf, &pp) >= 0 &&
		    pp.status >= 0);
		assert_true(fabs(r->ship_r_over_w_pred / pp.r_over_w - 1) < 1e-12);
		assert_true(fabs(r->ship_trim_deg_pred / (pp.trim_rad * DEG) - 1) < 1e-12);
	}
	assert_int_equal(d.pred_model.n, 120);
	for (i = 0; i < d.pred_model.n; i++) {
		struct predict_point pp, p15;
		double v = vehicle_speed_at_fn(veh, PREDICT_MODEL, 1.1 * fn_max * (double)(i + 1) / 120);
		if (!isfinite(d.pred_model.r_over_w[i]))
			continue;
		assert_true(predict_point_at(veh, PREDICT_MODEL, v, &po, &pp) >= 0 && pp.status >= 0);
		assert_true(fabs(d.pred_model.r_over_w[i] / pp.r_over_w - 1) < 1e-12);
		assert_true(fabs(d.pred_model.trim_deg[i] - pp.trim_rad * DEG) <=
		    1e-12 * fabs(pp.trim_rad * DEG));
		n_cmp++;
		if (predict_point_at(veh, PREDICT_MODEL, v, &po15, &p15) >= 0 && p15.status >= 0 &&
		    fabs(p15.r_over_w / pp.r_over_w - 1) > 1e-6)
			n_differ++;
	}
	print_message("%zu curve points compared, %zu of them other in 15 C water\n", n_cmp, n_differ);
	assert_true(n_cmp > 100 && n_differ > 100);
	vehicle_free(veh);
	report_data_free(&d);
}

/*
 * The events table: in time order, ties by id (README report), and at
 * most REPORT_EVENTS_MAX (500) shown with the whole count kept for the
 * sentence that says how many are left out.  501 notes are added, the
 * k-th (detail "k") at 2026-12-13 00:00:00 plus (500 - k) / 2 s (integer
 * division): pairs share a time and later ids have earlier times, so the
 * order shown is 499, 500, 497, 498, ... (the session's own events, from
 * the runs' opening and closing, come later, stamped now).
 */
static void
test_events_order_and_cap(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5) };
	struct run_truth truth[1];
	struct report_data d;
	struct util_err e;
	struct db *db;
	struct db_event *ev = NULL;
	size_t n0 = 0, k;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 1, truth);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_event_list(db, 1, 0, &ev, &n0, &e), 0);
	free(ev);
	for (k = 0; k <= 500; k++) {
		struct db_event x;
		int sec = (int)(500 - k) / 2;
		memset(&x, 0, sizeof x);
		x.session_id = 1;
		x.scan = -1;
		x.channel_idx = -1;
		snprintf(x.t_utc, sizeof x.t_utc, "2026-12-13T00:%02d:%02dZ", sec / 60, sec % 60);
		snprintf(x.kind, sizeof x.kind, "note");
		snprintf(x.detail, sizeof x.detail, "%zu", k);
		assert_int_equal(db_event_add(db, &x, NULL, &e), 0);
	}
	db_close(db);
	d = build_ok(0);
	print_message("%zu events shown of %zu (%zu before the notes); first %s %s, %s %s\n",
	    d.n_events, d.n_events_total, n0, d.events[0].t_utc, d.events[0].detail,
	    d.events[1].t_utc, d.events[1].detail);
	assert_int_equal(d.n_events, 500);
	assert_int_equal(d.n_events_total, 501 + n0);
	for (k = 0; k < 500; k++) {
		char want[16];
		/* shown k: pair k / 2 from the earliest, the lower id first */
		snprintf(want, sizeof want, "%zu", 499 - 2 * (k / 2) + k % 2);
		assert_string_equal(d.events[k].detail, want);
	}
	report_data_free(&d);
}

/*
 * What tank reduce stores is what the report shows (README report: one
 * result): every field of run_results and comparisons read back equals
 * the run's own reduced value (exactly: SQLite REAL holds a double), the
 * differences as test - prediction, and the model-scale repeat group.
 */
static void
test_stored_is_shown(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(2.7) };
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	struct db *db;
	struct vehicle *veh;
	struct vehicle_info mi;
	size_t k, n_static = 0;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(1);
	util_err_clear(&e);
	assert_non_null(veh = vehicle_load_file(VEHICLE, NULL, 0, NULL, &e));
	assert_int_equal(vehicle_info_at(veh, PREDICT_MODEL, &mi), 0);
	assert_true(mi.lwl_m > 0 && fabs(mi.lwl_m - mi.length_m) > 1e-3 * mi.lwl_m);
	vehicle_free(veh);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	for (k = 0; k < 2; k++) {
		const struct report_run *r = &d.runs[k];
		struct db_run_result rr;
		struct db_comparison cmp;
		size_t c;
		assert_true(r->usable && r->pred_ok);
		/*
		 * The run's u of speed, drag and trim is its channel's whole u,
		 * here sqrt(u_A^2 + u_B^2) (no zero record, hysteresis 0), to
		 * 1e-12 relative; u_B = 1e-4 (put_cal_line) is not left out.
		 */
		for (c = 0; c < 3; c++) {
			const struct reduce_stats *st = &r->chan[c].st;
			double want = c == 0 ? r->u_speed_mps : c == 1 ? r->u_drag_n : r->u_trim_deg;
			assert_true(fabs(st->u_b / 1e-4 - 1) < 1e-12);
			assert_true(fabs(want / hypot(st->u_a, st->u_b) - 1) < 1e-12);
		}
		/*
		 * Below planing Re is on the static waterline length L_WL (the
		 * vehicle file's 9.9 m at full scale over lambda), not the hull's
		 * overall length: V L_WL / nu to 1e-12.
		 */
		if (strcmp(r->wetted_ref, "static") == 0) {
			n_static++;
			assert_true(fabs(r->nd.re / (r->speed_mps * mi.lwl_m / r->viscosity_m2ps) - 1) <
			    1e-12);
		}
		assert_int_equal(db_run_result_get(db, truth[k].run_id, &rr, &e), 0);
		assert_true(rr.speed_mps == r->speed_mps && rr.u_speed_mps == r->u_speed_mps);
		assert_true(rr.drag_n == r->drag_n && rr.u_drag_n == r->u_drag_n);
		assert_true(rr.trim_deg == r->trim_deg && rr.u_trim_deg == r->u_trim_deg);
		assert_true(rr.water_temperature_c == r->water_temperature_c);
		assert_true(rr.density_kgpm3 == r->density_kgpm3);
		assert_true(rr.viscosity_m2ps == r->viscosity_m2ps);
		assert_true(rr.fn_vol == r->nd.fn_vol && rr.fn_l == r->nd.fn_l && rr.re == r->nd.re);
		assert_true(rr.c_t == r->nd.c_t && rr.c_f == r->nd.c_f);
		assert_true(rr.r_over_w == r->nd.r_over_w && rr.u_r_over_w == r->u_r_over_w);
		assert_int_equal(rr.repeat_group, r->repeat_group);
		assert_int_equal(db_comparison_get(db, truth[k].run_id, &cmp, &e), 0);
		assert_true(cmp.r_over_w_pred == r->r_over_w_pred);
		assert_true(cmp.trim_deg_pred == r->trim_deg_pred);
		assert_true(cmp.d_r_over_w == r->nd.r_over_w - r->r_over_w_pred);
		assert_true(cmp.d_trim_deg == r->trim_deg - r->trim_deg_pred);
	}
	db_close(db);
	assert_int_equal(n_static, 1);
	report_data_free(&d);
}

/*
 * A run reduced once and left out the next time (here: an operator's
 * window of 2 samples set in between) has its earlier result removed
 * (db_run_result_delete: result, channel statistics and comparison), so
 * no stored number stands for a run the report now leaves out.
 */
static void
test_left_out_result_removed(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5) };
	struct run_truth truth[1];
	struct report_data d;
	struct db_run_result rr;
	struct db_comparison cmp;
	struct util_err e;
	struct db *db;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 1, truth);
	d = build_ok(1);
	assert_true(d.runs[0].usable);
	report_data_free(&d);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_run_result_get(db, truth[0].run_id, &rr, &e), 0);
	assert_int_equal(db_window_set_operator(db, truth[0].run_id, 3.0, 3.01, &e), 0);
	db_close(db);
	d = build_ok(1);
	assert_false(d.runs[0].usable);
	report_data_free(&d);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_run_result_get(db, truth[0].run_id, &rr, &e), 1);
	assert_int_equal(db_comparison_get(db, truth[0].run_id, &cmp, &e), 1);
	db_close(db);
}

/* What report_session_build says on its progress channel, all of it. */
static char said[4096];

static void
say(const char *msg)
{
	size_t n = strlen(said);
	snprintf(said + n, sizeof said - n, "%s\n", msg);
}

/*
 * The session's lambda against the vehicle file's 15.28: 15.36 (0.52 %
 * off) is warned about, 15.29 (0.065 %) is not: the tolerance is 0.1 %
 * (README report: a session that records another lambda is warned of),
 * and either side of it, 15.28 (1 + 1.005e-3) = 15.2954 warned and
 * 15.28 (1 + 0.995e-3) not (a tolerance moved in its 3rd digit went unseen).
 */
static void
test_scale_warning_threshold(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5) };
	static const double lam[] = { 15.36, 15.29, 15.28 * (1 + 1.005e-3), 15.28 * (1 + 0.995e-3) };
	struct run_truth truth[1];
	struct report_data d;
	struct report_opts o;
	struct util_err e;
	struct db *db;
	size_t k;

	(void)state;
	for (k = 0; k < 4; k++) {
		make_db("fresh", 15.0, lam[k], NULL, rs, 1, truth);
		util_err_clear(&e);
		assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
		report_opts_default(&o);
		o.progress = say;
		said[0] = '\0';
		memset(&d, 0, sizeof d);
		assert_int_equal(report_session_build(db, 1, &o, &d, &e), 0);
		db_close(db);
		print_message("lambda %g: %s", lam[k], strstr(said, "warning") ? strstr(said, "warning") :
		    "no warning\n");
		if (k == 0)
			assert_non_null(strstr(said, "warning: session 1 records scale 15.36 but the "
			    "vehicle file's is 15.28"));
		else if (k == 2)
			assert_non_null(strstr(said, "warning: session 1 records scale 15.2954 but the "
			    "vehicle file's is 15.28"));
		else
			assert_null(strstr(said, "records scale"));
		report_data_free(&d);
	}
}

/*
 * reduce.md #3: drag in kgf and lbf, speed in km/h and kn reduce to the
 * same N and m/s as the SI run (exact factors: g_n, 0.45359237 kg g_n,
 * 1852/3600; within 4 U plus a converter step); drag in kg (a mass) and an
 * uncalibrated drag (volts) are left out with the unit named.
 */
static void
test_units_checked(void **state)
{
	static const struct run_spec rs[] = {
		PLAIN(2.1),
		{ 2.1, 3, { { "speed", "km/h", 3.6, 3.6, 0 }, { "drag", "kgf", 1 / G_N, 1 / G_N, 0 },
		    CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { { "speed", "kn", 3600 / 1852.0, 3600 / 1852.0, 0 },
		    { "drag", "lbf", 1 / 4.4482216152605, 1 / 4.4482216152605, 0 }, CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { CH_SPEED, { "drag", "kg", 1 / G_N, 1 / G_N, 0 }, CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { CH_SPEED, { "drag", NULL, 1.0, 1.0, 0 }, CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { { "speed", NULL, 1.0, 1.0, 0 }, CH_DRAG, CH_TRIM }, NAN, 0 },
	};
	struct run_truth truth[6];
	struct report_data d;
	size_t k;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 6, truth);
	d = build_ok(0);
	for (k = 0; k < 6; k++)
		print_message("run %zu: usable %d V %.4f drag %.4f (%.4f) why '%s'\n", k + 1,
		    d.runs[k].usable, d.runs[k].speed_mps, d.runs[k].drag_n, truth[k].drag_n,
		    d.runs[k].why);
	for (k = 0; k < 3; k++) {
		const struct report_run *r = &d.runs[k];
		double q = 20.0 / 65535;	/* one count, in N or m/s at 1 unit/V */
		assert_true(r->usable);
		assert_true(fabs(r->drag_n - truth[k].drag_n) <= 4 * r->u_drag_n + 2 * q);
		assert_true(fabs(r->speed_mps - 2.1) <= 4 * r->u_speed_mps + 2 * q);
		assert_string_equal(r->chan[0].unit, "m/s");
		assert_string_equal(r->chan[1].unit, "N");
	}
	assert_false(d.runs[3].usable);
	assert_non_null(strstr(d.runs[3].why, "values in 'kg', not a unit of drag"));
	assert_false(d.runs[4].usable);
	assert_non_null(strstr(d.runs[4].why, "no calibration, values in 'V', not a unit of drag"));
	assert_false(d.runs[5].usable);
	assert_non_null(strstr(d.runs[5].why, "not a unit of speed"));
	report_data_free(&d);
}

/*
 * channel_stats keeps a drag channel in kgf or lbf in that unit, its u_b
 * too (T26's E11).  The records here (put_cal_line) have no curve
 * covariance, so u_B at any reading is their residual sd, 1e-4 c1 in the
 * record's unit: with c1 = 1/g_n kgf/V and 1/4.4482216152605 lbf/V (1 V
 * per N), 1e-4 N in SI whichever unit (g_n and 0.45359237 kg g_n exact,
 * NIST SP 811 B.8), and stored as 1e-4 / g_n kgf and 1e-4 / 4.4482216152605
 * lbf.  The run's other stored spreads are the reduced ones over the same
 * factor.  To 1e-12 (rounding of one product and one quotient).
 */
static void
test_units_u_b_stored(void **state)
{
	static const struct run_spec rs[] = {
		{ 2.1, 3, { CH_SPEED, { "drag", "kgf", 1 / G_N, 1 / G_N, 0 }, CH_TRIM }, NAN, 0 },
		{ 2.1, 3, { CH_SPEED, { "drag", "lbf", 1 / 4.4482216152605, 1 / 4.4482216152605, 0 },
		    CH_TRIM }, NAN, 0 },
	};
	static const double per_n[] = { 1 / G_N, 1 / 4.4482216152605 };	/* unit per N */
	struct run_truth truth[2];
	struct report_data d;
	struct db_chan_stats *st = NULL;
	struct util_err e;
	struct db *db;
	size_t n = 0, k;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(1);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	for (k = 0; k < 2; k++) {
		const struct reduce_stats *r = &d.runs[k].chan[1].st;

		assert_true(d.runs[k].usable);
		assert_string_equal(d.runs[k].chan[1].unit, "N");
		assert_int_equal(db_chan_stats_list(db, truth[k].run_id, &st, &n, &e), 0);
		assert_int_equal(n, 3);
		print_message("run %zu: u_b %.12g N (hand 1e-4), stored %.12g %s (hand %.12g)\n", k + 1,
		    r->u_b, st[1].u_b, rs[k].ch[1].unit, 1e-4 * per_n[k]);
		assert_true(fabs(r->u_b / 1e-4 - 1) < 1e-12);
		assert_true(fabs(st[1].u_b / (1e-4 * per_n[k]) - 1) < 1e-12);
		assert_true(fabs(st[1].u_a / (r->u_a * per_n[k]) - 1) < 1e-12);
		assert_true(fabs(st[1].u / (r->u * per_n[k]) - 1) < 1e-12);
		assert_true(fabs(st[1].u_exp / (r->u_exp * per_n[k]) - 1) < 1e-12);
		assert_true(fabs(st[1].sd / (r->sd * per_n[k]) - 1) < 1e-12);
		free(st);
		st = NULL;
	}
	db_close(db);
	report_data_free(&d);
}

/*
 * u(R/W) = u_R / (m g) with the vehicle's own [environment] g_mps2 (T26's
 * E02; the shipped file's 9.81 hid a fixed 9.81): here 9.7803253359 m/s^2,
 * GRS 80 normal gravity at the equator (Moritz 2000), and m the model's
 * mass by Froude scaling of the file's 6,600 kg at 1/15.28 (mass /
 * lambda^3 times the water-density ratio, README): the model's water
 * (fresh at 15 C, the file's [model]) over the ship's 1,025 kg/m^3,
 * the ITTC table's density through water_props_at.  R/W itself on the same
 * m g; the stored run_results the same.  To 1e-12 (rounding).
 */
static void
test_u_r_over_w_own_g(void **state)
{
	static const struct run_spec rs[] = { PLAIN(2.1) };
	const double g = 9.7803253359;
	struct run_truth truth[1];
	struct report_data d;
	struct water_props wp;
	struct db_run_result rr;
	struct util_err e;
	struct db *db;
	const struct report_run *r;
	double m, u_hand;

	(void)state;
	make_db_text("fresh", 15.0, 15.28, vehicle_text_key("g_mps2", "9.7803253359"), rs, 1, truth);
	d = build_ok(1);
	r = &d.runs[0];
	assert_true(r->usable);
	assert_int_equal(water_props_at(WATER_FRESH, 15.0, &wp), 0);
	m = 6600.0 / (15.28 * 15.28 * 15.28) * wp.density_kgpm3 / 1025.0;
	u_hand = r->u_drag_n / (m * g);
	print_message("m %.9f kg (hand %.9f), u(R/W) %.12g (hand %.12g; on 9.81 %.12g)\n",
	    d.model_mass_kg, m, r->u_r_over_w, u_hand, r->u_drag_n / (m * 9.81));
	assert_true(fabs(d.model_mass_kg / m - 1) < 1e-12);
	assert_true(fabs(r->u_r_over_w / u_hand - 1) < 1e-12);
	assert_true(fabs(r->nd.r_over_w / (r->drag_n / (m * g)) - 1) < 1e-12);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_run_result_get(db, truth[0].run_id, &rr, &e), 0);
	db_close(db);
	assert_true(fabs(rr.u_r_over_w / u_hand - 1) < 1e-12);
	report_data_free(&d);
}

/*
 * reduce.md #8: every trim channel in rad is shown in degrees and says so;
 * channel_stats keeps each channel's own unit (rad for the rad channel:
 * the stored mean times 180/pi is the shown one).
 */
static void
test_trim_rad_labels(void **state)
{
	static const struct run_spec rs[] = {
		{ 2.1, 4, { CH_SPEED, CH_DRAG, { "trim", "rad", 1 / DEG, 1 / DEG, 0 },
		    { "trim", "rad", 1 / DEG, 1 / DEG, 0 } }, NAN, 0 },
	};
	struct run_truth truth[1];
	struct report_data d;
	struct db_chan_stats *st = NULL;
	struct util_err e;
	struct db *db;
	size_t n = 0, c;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 1, truth);
	d = build_ok(1);
	assert_true(d.runs[0].usable);
	for (c = 2; c < 4; c++) {
		print_message("channel %zu: %s %.5f\n", c, d.runs[0].chan[c].unit,
		    d.runs[0].chan[c].st.mean);
		assert_string_equal(d.runs[0].chan[c].unit, "deg");
		assert_true(fabs(d.runs[0].chan[c].st.mean - truth[0].trim_deg) <=
		    4 * d.runs[0].chan[c].st.u + 0.01);
	}
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_chan_stats_list(db, truth[0].run_id, &st, &n, &e), 0);
	assert_int_equal(n, 4);
	for (c = 2; c < 4; c++)
		assert_true(fabs(st[c].mean * DEG - d.runs[0].chan[c].st.mean) <= 1e-9);
	free(st);
	report_data_free(&d);
	db_close(db);
}

/*
 * A heave channel is brought to m and labelled so, as trim is to deg: the
 * same signal recorded through a record in m and one in mm (1 mm = 0.001
 * m) shows the same mean in m (the test's heave signal follows the trim's
 * figure, read as m: within 4 U plus 0.01, as trim above); one without a
 * calibration keeps its volts (V, factor 1) and leaves the run usable.
 * channel_stats keeps the mm channel's own unit (the stored mean is the
 * shown one times 1000).  Before, calib_unit_to_inside knew no length
 * unit: the mm channel was shown as "mm" with a mean 1000 times the m one.
 */
static void
test_heave_mm_shown_in_m(void **state)
{
	static const struct run_spec rs[] = {
		{ 2.1, 5, { CH_SPEED, CH_DRAG, CH_TRIM, { "heave", "m", 1.0, 1.0, 0 },
		    { "heave", "mm", 1000.0, 1000.0, 0 } }, NAN, 0 },
		{ 2.1, 4, { CH_SPEED, CH_DRAG, CH_TRIM, { "heave", NULL, 1.0, 1.0, 0 } }, NAN, 0 },
	};
	struct run_truth truth[2];
	struct report_data d;
	struct db_chan_stats *st = NULL;
	struct util_err e;
	struct db *db;
	size_t n = 0, c;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(1);
	assert_true(d.runs[0].usable);
	for (c = 3; c < 5; c++) {
		print_message("channel %zu: %s %.5f\n", c, d.runs[0].chan[c].unit,
		    d.runs[0].chan[c].st.mean);
		assert_string_equal(d.runs[0].chan[c].unit, "m");
		assert_true(fabs(d.runs[0].chan[c].st.mean - truth[0].trim_deg) <=
		    4 * d.runs[0].chan[c].st.u + 0.01);
	}
	assert_true(d.runs[1].usable);
	assert_string_equal(d.runs[1].chan[3].unit, "V");
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_chan_stats_list(db, truth[0].run_id, &st, &n, &e), 0);
	assert_int_equal(n, 5);
	assert_true(fabs(st[4].mean / 1000.0 - d.runs[0].chan[4].st.mean) <= 1e-9);
	assert_true(fabs(st[3].mean - d.runs[0].chan[3].st.mean) <= 1e-12);
	free(st);
	report_data_free(&d);
	db_close(db);
}

/* reduce.md #7: a reduction without a prediction removes the comparison an
 * earlier one stored (none may stand beside the new result). */
static void
test_stale_comparison_removed(void **state)
{
	static const struct run_spec rs[] = { PLAIN(2.1) };
	struct run_truth truth[1];
	struct report_data d;
	struct db_comparison cmp;
	struct report_opts o;
	struct util_err e;
	struct db *db;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 1, truth);
	d = build_ok(1);
	assert_true(d.runs[0].usable && d.runs[0].pred_ok);
	report_data_free(&d);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_comparison_get(db, truth[0].run_id, &cmp, &e), 0);
	report_opts_default(&o);
	o.store = 1;
	o.want_prediction = 0;
	assert_int_equal(report_session_build(db, 1, &o, &d, &e), 0);
	assert_false(d.runs[0].pred_ok);
	/* no prediction: its values NaN (report.h), never a 0 a reader could draw */
	assert_true(isnan(d.runs[0].r_over_w_pred) && isnan(d.runs[0].trim_deg_pred));
	assert_int_equal(db_comparison_get(db, truth[0].run_id, &cmp, &e), 1);
	report_data_free(&d);
	db_close(db);
}

/* reduce.md #9: a group whose R/W is unknown (no vehicle) has NaN, not 0. */
static void
test_group_spread_unknown(void **state)
{
	struct report_data d;
	size_t i;

	(void)state;
	memset(&d, 0, sizeof d);
	d.n_runs = 2;
	d.runs = calloc(2, sizeof *d.runs);
	assert_non_null(d.runs);
	for (i = 0; i < 2; i++) {
		d.runs[i].usable = 1;
		d.runs[i].seq = (int)i + 1;
		d.runs[i].nominal_speed_mps = 1.5;
		d.runs[i].speed_mps = 1.5;
		d.runs[i].nd.r_over_w = NAN;
		d.runs[i].trim_deg = 3.0 + (double)i * 0.1;
	}
	assert_int_equal(report_data_summarise(&d, 0.02), 0);
	assert_int_equal(d.n_groups, 1);
	assert_true(isnan(d.groups[0].r_over_w.mean) && isnan(d.groups[0].r_over_w.sd) &&
	    isnan(d.groups[0].r_over_w.precision_limit));
	assert_true(fabs(d.groups[0].trim_deg.mean - 3.05) < 1e-12);
	report_data_free(&d);
}

/*
 * reduce.md #4: the session says lambda 20, the vehicle file 15.28; the
 * full scale is computed with 15.28 (V_S = V_M sqrt(15.28)), the report
 * prints 15.28 for it and warns about the session's 20.
 */
static void
test_scale_printed_as_used(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5) };
	struct run_truth truth[1];
	struct report_data d;
	struct util_err e;
	char dir[300], path[340], *md;

	(void)state;
	make_db("fresh", 15.0, 20.0, NULL, rs, 1, truth);
	d = build_ok(0);
	assert_true(d.runs[0].ship_ok);
	assert_true(fabs(d.runs[0].ship.speed_mps / d.runs[0].speed_mps - sqrt(15.28)) < 1e-9);
	assert_true(d.scale == 20.0 && d.scale_used == 15.28);
	snprintf(dir, sizeof dir, "%s.dir", dbpath);
	assert_int_equal(mkdir(dir, 0700), 0);
	util_err_clear(&e);
	/* The documents need their figures (outputs.md #4). */
	if (report_figures_write(&d, dir, NULL, &e) != 0 || report_docs_write(&d, dir, &e) != 0)
		fail_msg("figures, docs: %s", e.msg);
	snprintf(path, sizeof path, "%s/report.md", dir);
	md = util_read_file(path, NULL, &e);
	assert_non_null(md);
	assert_non_null(strstr(md, "Froude-scaled by lambda = 15.28 (the vehicle file's)"));
	assert_non_null(strstr(md, "Warning: the session records lambda = 20, which differs"));
	free(md);
	report_data_free(&d);
}

/*
 * reduce.md #5: sea water at 32 C is outside the ITTC sea table (0-30 C):
 * the session is refused with the reason, nothing stored; a run whose own
 * thermometer reads 45 C in fresh water (table 0-40 C) is left out.
 */
static void
test_water_out_of_table(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5) };
	static const struct run_spec hot[] = {
		PLAIN(1.5), { 2.1, 3, { CH_SPEED, CH_DRAG, CH_TRIM }, 45.0, 0 },
	};
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	int rc;

	(void)state;
	make_db("sea", 32.0, 15.28, NULL, rs, 1, truth);
	d = build(1, &e, &rc);
	print_message("sea 32 C: rc %d '%s'\n", rc, e.msg);
	assert_int_equal(rc, -1);
	assert_non_null(strstr(e.msg, "water temperature 32.00 C is outside the ITTC sea-water table"));
	make_db("fresh", 15.0, 15.28, NULL, hot, 2, truth);
	d = build_ok(0);
	print_message("run 2: usable %d '%s'\n", d.runs[1].usable, d.runs[1].why);
	assert_true(d.runs[0].usable);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "outside the ITTC fresh-water table"));
	report_data_free(&d);
}

/*
 * reduce.md #6: the drag of runs zeroed by an at-rest record carries that
 * record's own u_A.  The record is 1200 samples of white noise with
 * s = 0.05 N (1 N/V), so u_A,zero = s_zero / sqrt(n) (N_eff = n for white
 * noise; s_zero computed here from the stored counts), 1.4 mN against the
 * window's u_A 0.3 mN and u_B 0.1 mN: u^2 - u_A^2 - u_B^2 must be that
 * squared, within 30 % (the tau_int estimate of white noise scatters a few
 * per cent; the old u left the term out, 0).
 */
static void
zero_record_u_a_check(const struct chan_spec *drag)
{
	const struct run_spec rs[] = {
		{ 0.0, 3, { CH_SPEED, *drag, CH_TRIM }, NAN, 1 },
		{ 1.5, 3, { CH_SPEED, *drag, CH_TRIM }, NAN, 0 },
		{ 2.7, 3, { CH_SPEED, *drag, CH_TRIM }, NAN, 0 },
	};
	struct run_truth truth[3];
	struct report_data d;
	struct util_err e;
	struct db *db;
	struct calib_conv conv;
	uint32_t *cnt = NULL;
	size_t n = 0, i, k;
	int64_t first;
	double m = 0, ss = 0, u0;

	make_db("fresh", 15.0, 15.28, NULL, rs, 3, truth);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_channel_read(db, truth[0].run_id, 1, 0, &cnt, &n, &first, &e), 0);
	db_close(db);
	calib_conv_linear(&conv, -10.0, 10.0, 65535);
	for (i = 0; i < n; i++)
		m += calib_conv_to_volts(&conv, (double)cnt[i]) / (double)n;
	for (i = 0; i < n; i++) {
		double x = calib_conv_to_volts(&conv, (double)cnt[i]) - m;
		ss += x * x;
	}
	free(cnt);
	u0 = sqrt(ss / (double)(n - 1)) / sqrt((double)n);	/* 1 N/V */
	d = build_ok(0);
	assert_int_equal(d.n_runs, 2);
	for (k = 0; k < 2; k++) {
		const struct report_run *r = &d.runs[k];
		const struct reduce_stats *st = &r->chan[1].st;
		double extra;
		assert_true(r->usable);
		extra = st->u * st->u - st->u_a * st->u_a - st->u_b * st->u_b;
		print_message("run %d: u %.6f u_A %.6f u_B %.6f, zero term %.6f (expected %.6f)\n",
		    r->seq, st->u, st->u_a, st->u_b, sqrt(fmax(extra, 0)), u0);
		assert_true(fabs(sqrt(fmax(extra, 0)) / u0 - 1) < 0.3);
		assert_true(r->u_drag_n == st->u && fabs(st->u_exp - 2 * st->u) <= 1e-15);
		/* the drag is still the truth: the zero's mean is ~0 V */
		assert_true(fabs(r->drag_n - truth[k + 1].drag_n) <= 4 * r->u_drag_n);
	}
	report_data_free(&d);
}

static void
test_zero_record_u_a(void **state)
{
	static const struct chan_spec drag = CH_DRAG;

	(void)state;
	zero_record_u_a_check(&drag);
}

/*
 * The same with the drag recorded in kgf (1/g_n kgf per V, 1 V per N, so
 * the same volts as above): u_zero, computed through the record's own
 * slope in kgf, is brought to N with the channel's values, so the zero
 * term is again s_zero / sqrt(n) in N (1.4 mN), not that over g_n
 * (0.14 mN, 30 % tolerance as above).
 */
static void
test_zero_record_u_a_kgf(void **state)
{
	static const struct chan_spec drag = { "drag", "kgf", 1 / G_N, 1 / G_N, 0 };

	(void)state;
	zero_record_u_a_check(&drag);
}

/*
 * calib.md #3: the calibration's part of u of a window mean is
 * sqrt(s^2 + d'Cd), d = g(x) - g(x0), at the window's mean input x and the
 * zero's input x0 (d = g(x) without a zero), not the record's u_b (the
 * worst single reading, which forgets that reading and zero share the
 * coefficients).  The records are the shipped fits (calib/ID.cal): the
 * drag is lc50n-2026-12-12 with every applied load scaled by a, so that
 * the run's drag is 98 % of the span above a zero at ~0 V (a least-squares
 * line of loads a*F has coefficients a*c, covariance a^2 C, s a*s; u_b
 * a*u_b); the speed is speed6-2026-12-12 as it is, not zero-subtracted.
 * Hand formulas for a line, g = (1, x):
 *   drag:  u_B = sqrt(s^2 + (x - x0)^2 C11), x - x0 = mean / c1;
 *   speed: u_B = sqrt(s^2 + C00 + 2 x C01 + x^2 C11), x = (mean - c0) / c1.
 * At x - x0 = 5.0 V the drag's is 0.011034 a against u_b 0.009790 a
 * (u_b 11 % short); the speed's at 3.3 m/s is 0.002085 against
 * 0.002267 (below the break-even point u_b is larger).  Checked to 1e-9
 * relative (only rounding of the window mean), and the stored u (the
 * database's run_results) is sqrt(u_A^2 + u_B^2 + u_hyst^2) to 1e-9: the
 * zero record has no noise here, so u_zero is 0.  u_hyst is the record's
 * hysteresis h (lc50n: 0.02729967101 N, scaled by a) as a rectangular
 * distribution of half-width h/2, h / (2 sqrt 3) (ISO GUM 4.3.7); the
 * speed record has no up/down pairs (hysteresis = n/a), so none.
 */
static void
test_u_at_reading(void **state)
{
	/* calib/lc50n-2026-12-12.cal and calib/speed6-2026-12-12.cal */
	const double d_c0 = -0.12430869975341, d_c1 = 9.99987949090456;
	const double d_s = 0.008710330392, d_c11 = 1.83512047274214e-06;
	const double d_ub = 0.009789956069, d_hi = 50.01391, d_h = 0.02729967101;
	const double v_c0 = -0.00688248094599597, v_c1 = 0.999641382426756;
	const double v_s = 0.002007610324, v_c00 = 1.11284158605565e-06;
	const double v_c01 = -2.66996622457316e-07, v_c11 = 8.87978494824182e-08;
	const double V = 3.3;
	struct util_err e;
	struct vehicle *veh;
	struct predict_opts po;
	struct predict_point pp;
	struct water_props wp;
	struct run_truth truth[2];
	struct report_data d;
	struct db *db;
	struct db_run_result rr;
	char dtext[1600], *vt = vehicle_text(NULL);
	double a, x, u_hand, v_hand, h_hand;
	const struct reduce_stats *sd, *ss;
	struct util_err e2;

	(void)state;
	util_err_clear(&e);
	veh = vehicle_load_text(vt, "v", ".", NULL, 0, &e);
	free(vt);
	assert_non_null(veh);
	assert_int_equal(water_props_at(WATER_FRESH, 15.0, &wp), 0);
	predict_opts_default(&po);
	po.density_kgpm3 = wp.density_kgpm3;
	po.viscosity_m2ps = wp.viscosity_m2ps;
	assert_true(predict_point_at(veh, PREDICT_MODEL, V, &po, &pp) >= 0 && pp.status >= 0);
	vehicle_free(veh);
	a = pp.r_over_w * pp.weight_n / (0.98 * d_hi);
	snprintf(dtext, sizeof dtext,
	    "[calibration]\nformat = 1\nid = dr-n\ninstrument = lc50n\nquantity = drag\nunit = N\n"
	    "input = volts\ndate = 2026-12-12\n\n[model]\nkind = polynomial\norder = 1\n"
	    "coef = %.17g, %.17g\ncov0 = %.17g, %.17g\ncov1 = %.17g, %.17g\ndof = 12\n"
	    "residual_sd = %.17g\nmax_error = %.17g\nhysteresis = %.17g\nu_b = %.17g\n"
	    "u_k2 = %.17g\nrange_lo = 0\nrange_hi = %.17g\ninput_lo = 0.01226\ninput_hi = 5.01412\n",
	    a * d_c0, a * d_c1, a * a * 1.42846269766679e-05, a * a * -4.03348338105851e-06,
	    a * a * -4.03348338105851e-06, a * a * d_c11, a * d_s, a * 0.01721453178,
	    a * 0.02729967101, a * d_ub, 2 * a * d_ub, a * d_hi);
	util_err_clear(&e2);
	cal_override[0][0] = "dr-n";
	cal_override[0][1] = dtext;
	cal_override[1][0] = "sp-ms";
	cal_override[1][1] = vt = util_read_file("calib/speed6-2026-12-12.cal", NULL, &e2);
	assert_non_null(vt);
	zero_sd_n = 0;
	{
		const struct run_spec rs[] = {
			{ 0.0, 2, { { "speed", "m/s", 1.0, v_c1, 0 }, { "drag", "N", 1.0, a * d_c1, 0 } },
			    NAN, 1 },
			{ V, 2, { { "speed", "m/s", 1.0, v_c1, 0 }, { "drag", "N", 1.0, a * d_c1, 0 } },
			    NAN, 0 },
		};
		make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	}
	cal_override[0][0] = cal_override[1][0] = NULL;
	zero_sd_n = ZERO_SD_N;
	free(vt);
	d = build_ok(1);
	assert_int_equal(d.n_runs, 1);
	assert_true(d.runs[0].usable);
	ss = &d.runs[0].chan[0].st;
	sd = &d.runs[0].chan[1].st;
	x = sd->mean / (a * d_c1);
	u_hand = sqrt(d_s * d_s + x * x * d_c11) * a;
	print_message("drag %.4f N at x - x0 = %.4f V (%.1f %% of the span): u_B %.7f, hand %.7f, "
	    "record's u_b %.7f (%.1f %% short)\n", sd->mean, x, 100 * x * a * d_c1 / (a * d_hi),
	    sd->u_b, u_hand, a * d_ub, 100 * (1 - a * d_ub / u_hand));
	assert_true(fabs(sd->u_b / u_hand - 1) < 1e-9);
	assert_true(x > 4.8 && u_hand > 1.1 * a * d_ub);
	x = (ss->mean - v_c0) / v_c1;
	v_hand = sqrt(v_s * v_s + v_c00 + 2 * x * v_c01 + x * x * v_c11);
	print_message("speed %.4f m/s at x = %.4f V: u_B %.7f, hand %.7f, record's u_b 0.0022668\n",
	    ss->mean, x, ss->u_b, v_hand);
	assert_true(fabs(ss->u_b / v_hand - 1) < 1e-9);
	assert_true(d.runs[0].chan[1].u_zero == 0);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_run_result_get(db, truth[1].run_id, &rr, &e), 0);
	db_close(db);
	h_hand = a * d_h / (2 * sqrt(3.0));
	print_message("u_hyst %.7f, hand %.7f; stored u_drag_n %.7f, sqrt(u_A^2 + hand^2 + "
	    "u_hyst^2) %.7f\n", d.runs[0].chan[1].u_hyst, h_hand, rr.u_drag_n,
	    sqrt(sd->u_a * sd->u_a + u_hand * u_hand + h_hand * h_hand));
	assert_true(fabs(d.runs[0].chan[1].u_hyst / h_hand - 1) < 1e-12);
	assert_true(d.runs[0].chan[0].u_hyst == 0);
	assert_true(fabs(rr.u_drag_n / sqrt(sd->u_a * sd->u_a + u_hand * u_hand + h_hand * h_hand) -
	    1) < 1e-9);
	assert_true(fabs(rr.u_speed_mps / sqrt(ss->u_a * ss->u_a + v_hand * v_hand) - 1) < 1e-9);
	report_data_free(&d);
}

/*
 * model.md #2: the 2-D extrapolation of a planing run is on the running
 * wetted surface of the model-scale prediction (lambda b^2 / cos beta,
 * length lambda b; ITTC 7.5-02-05-01 3.8.3), not on the static area and
 * L_WL.  Each run's drag is the model's own prediction, so extrapolating
 * it must give back the full-scale prediction, up to what the 2-D method
 * does not model.  Two parts are taken out of both sides first, because
 * the method scales them with C_T although they are not hull pressure
 * plus flat-plate friction: air drag and whisker spray.  On the test side
 * they leave as F (D_aero,m + D_spray,m), F = (rho_s / rho_m) lambda^3 the
 * factor C_T scaling gives a force; on the prediction side as the
 * full-scale prediction's own.  What is left, the hull's hydrodynamic
 * part H, differs by three effects the method ignores, each bounded here
 * to first order from the two predictions (Savitsky 1964 notation):
 *  - the attitude: at full scale the smaller C_F trims the hull to tau_s,
 *    so the pressure drag Delta_h tan tau changes by
 *    Delta_h,s |tan tau_s - tan tau_m|;
 *  - the friction is at the mean bottom velocity V1 = V sqrt(x),
 *    x = 1 - 0.012 tau^1.1 / (sqrt(lambda) cos tau) (tau in deg), over
 *    cos tau, so the 2-D correction (C_FM - C_FS) q_s S_s is off by
 *    |1 - x / cos tau_m| of itself;
 *  - the wetted length changes to lambda_s, so the full-scale friction
 *    D_f,s differs from the scaled one by |lambda_s / lambda_m - 1| D_f,s.
 * The tolerance is their sum plus 4 u of the extrapolated R (the
 * measurement).  At Fn_vol 2.5-3.5 the residual is 0.36-0.68 of it; the
 * static surface missed by 1.4-2.5 times it (the old code fails).  A run
 * below planing keeps the static surface.
 */
static void
test_planing_running_surface(void **state)
{
	static const double fns[] = { 1.5, 2.5, 3.0, 3.5 };
	struct run_spec rs[4];
	struct run_truth truth[4];
	struct util_err e;
	struct vehicle *veh;
	struct vehicle_info mi, fi;
	struct report_data d;
	char *vt = vehicle_text(NULL);
	size_t k;

	(void)state;
	util_err_clear(&e);
	veh = vehicle_load_text(vt, "v", ".", NULL, 0, &e);
	free(vt);
	assert_non_null(veh);
	assert_int_equal(vehicle_info_at(veh, PREDICT_MODEL, &mi), 0);
	assert_int_equal(vehicle_info_at(veh, PREDICT_FULL, &fi), 0);
	for (k = 0; k < 4; k++) {
		const struct run_spec one = PLAIN(vehicle_speed_at_fn(veh, PREDICT_MODEL, fns[k]));
		rs[k] = one;
	}
	make_db("fresh", 15.0, mi.scale, NULL, rs, 4, truth);
	d = build_ok(0);
	assert_int_equal(d.n_runs, 4);
	for (k = 0; k < 4; k++) {
		const struct report_run *r = &d.runs[k];
		struct predict_opts po;
		struct predict_point pm, ps;
		double F, h_ext, h_s, tm, ts, x, q_s, e_t, e_v, e_l, tol, w_s = fi.weight_n;

		assert_true(r->usable && r->ship_ok);
		predict_opts_default(&po);
		po.density_kgpm3 = r->density_kgpm3;
		po.viscosity_m2ps = r->viscosity_m2ps;
		assert_true(predict_point_at(veh, PREDICT_MODEL, r->speed_mps, &po, &pm) >= 0);
		assert_true(predict_point_at(veh, PREDICT_FULL, r->ship.speed_mps, NULL, &ps) >= 0);
		if (strcmp(pm.phase, "planing") != 0) {
			print_message("Fn_vol %.2f %s: %s surface %.5f m^2\n", r->nd.fn_vol, pm.phase,
			    r->wetted_ref, r->wetted_area_m2);
			assert_string_equal(r->wetted_ref, "static");
			assert_true(r->wetted_area_m2 == mi.wetted_area_m2);
			continue;
		}
		assert_string_equal(ps.phase, "planing");
		F = fi.density_kgpm3 / r->density_kgpm3 * pow(mi.scale, 3);
		h_ext = r->ship.r_n - F * (pm.aero_drag_n + pm.spray_n);
		h_s = ps.r_hydro_n - ps.spray_n;
		tm = pm.trim_rad;
		ts = ps.trim_rad;
		x = 1 - 0.012 * pow(tm * DEG, 1.1) / (sqrt(pm.lambda) * cos(tm));
		q_s = 0.5 * fi.density_kgpm3 * r->ship.speed_mps * r->ship.speed_mps;
		e_t = ps.hydro_load_n * fabs(tan(ts) - tan(tm));
		e_v = fabs(1 - x / cos(tm)) * fabs(r->ship.c_fm - r->ship.c_fs) * q_s *
		    r->ship.wetted_area_m2;
		e_l = fabs(ps.lambda / pm.lambda - 1) * ps.friction_n;
		tol = e_t + e_v + e_l + 4 * r->ship_u_r_over_w * w_s;
		print_message("Fn_vol %.2f: H/W extrapolated %.5f, predicted %.5f (%+.2f %%), |d| %.5f, "
		    "tolerance %.5f (trim %.5f, V1 %.5f, lambda %.5f); air + spray taken out %.5f "
		    "(test, C_T-scaled) and %.5f (prediction); %s surface %.5f m^2 (static %.5f)\n",
		    r->nd.fn_vol, h_ext / w_s, h_s / w_s, 100 * (h_ext / h_s - 1), fabs(h_ext - h_s) / w_s,
		    tol / w_s, e_t / w_s, e_v / w_s, e_l / w_s,
		    F * (pm.aero_drag_n + pm.spray_n) / w_s, (ps.aero_drag_n + ps.spray_n) / w_s,
		    r->wetted_ref, r->wetted_area_m2, mi.wetted_area_m2);
		assert_true(fabs(h_ext - h_s) <= tol);
		assert_string_equal(r->wetted_ref, "running");
		assert_true(fabs(r->wetted_area_m2 / (pm.lambda * mi.beam_m * mi.beam_m /
		    cos(mi.deadrise_rad)) - 1) < 1e-12);
		assert_true(fabs(r->wetted_length_m / (pm.lambda * mi.beam_m) - 1) < 1e-12);
		/* outputs.md #1: Fn_L stays V / sqrt(g L_WL) on the running surface. */
		print_message("Fn_vol %.2f: Fn_L %.6f, V/sqrt(g L_WL) %.6f\n", r->nd.fn_vol, r->nd.fn_l,
		    r->speed_mps / sqrt(mi.g_mps2 * mi.lwl_m));
		assert_true(fabs(r->nd.fn_l / (r->speed_mps / sqrt(mi.g_mps2 * mi.lwl_m)) - 1) < 1e-12);
	}
	vehicle_free(veh);
	report_data_free(&d);
}

/* Remove a directory this test made under /tmp (our own name: no user text). */
static void
rm_tree(const char *dir)
{
	char cmd[400];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

/*
 * The gnuplot scripts report_figures_write hands over for d, captured
 * through $TANK_GNUPLOT (a tee in front of gnuplot) into dir, made as
 * DBPATH.SUFFIX: every script in order, as one text (malloc'd, the caller
 * frees it).
 */
static char *
figures_capture(const struct report_data *d, const char *suffix, char *dir, size_t dir_len)
{
	struct util_err e;
	char cap[340], wrap[340], *txt, *old;
	int rc;
	FILE *f;

	snprintf(dir, dir_len, "%s.%s", dbpath, suffix);
	assert_int_equal(mkdir(dir, 0700), 0);
	snprintf(cap, sizeof cap, "%s/captured.gp", dir);
	snprintf(wrap, sizeof wrap, "%s/gpwrap.sh", dir);
	assert_non_null(f = fopen(wrap, "w"));
	/*
	 * gnuplot's stderr kept in DIR/gnuplot.err as well as passed on (the
	 * report reads its warnings there), so a case can see what gnuplot said
	 */
	fprintf(f, "#!/bin/sh\ntee -a '%s' | gnuplot 2> '%s/gnuplot.last'\nrc=$?\n"
	    "cat '%s/gnuplot.last' >> '%s/gnuplot.err'\ncat '%s/gnuplot.last' >&2\nexit $rc\n",
	    cap, dir, dir, dir, dir);
	fclose(f);
	assert_int_equal(chmod(wrap, 0700), 0);
	old = getenv("TANK_GNUPLOT");
	old = old ? strdup(old) : NULL;
	setenv("TANK_GNUPLOT", wrap, 1);
	util_err_clear(&e);
	rc = report_figures_write(d, dir, NULL, &e);
	if (old) {
		setenv("TANK_GNUPLOT", old, 1);
		free(old);
	} else
		unsetenv("TANK_GNUPLOT");
	if (rc != 0)
		fail_msg("figures: %s", e.msg);
	txt = util_read_file(cap, NULL, &e);
	assert_non_null(txt);
	return txt;
}

/*
 * outputs.md #2 and #3: a run whose mean drag comes out below zero (a
 * zero offset at the lowest speed: the drag channel reads 0.3 N low) has
 * R/W < 0 at model scale and C_TS < 0 at full scale.
 *  - #3: u(R/W_S) is >= 0.  Independent form: C_TM = R / (q_m S_m), so
 *    u(C_TM) = u(R) / (q_m S_m), and C_TS moves one for one with C_TM
 *    (ITTC 7.5-02-02-01, friction terms exact): u(R/W_S) =
 *    u(R) (q_s S_s) / (q_m S_m) / (m_s g), q = rho V^2 / 2; checked to
 *    1e-9 (rounding).  The old code gave |C_TM| (u/|R|) R/W_S / |C_TS|,
 *    which takes the sign of R/W_S: negative here.
 *  - #2: the R/W figures' gnuplot scripts (captured by a TANK_GNUPLOT
 *    wrapper that tees its input and runs the real gnuplot) hold every
 *    usable run in $TEST, and their y range starts at or below every
 *    point's y - U.  The old code forced [0:*], which gnuplot applies by
 *    dropping the point silently.
 */
static void
test_negative_r_over_w(void **state)
{
	static const struct run_spec rs[] = {
		{ 0.6, 3, { CH_SPEED, { "drag", "N", 1.0, 1.0, -0.3 }, CH_TRIM }, NAN, 0 },
		PLAIN(1.5), PLAIN(2.5),
	};
	struct run_truth truth[3];
	struct report_data d;
	struct util_err e;
	struct vehicle *veh;
	struct vehicle_info fi;
	char dir[300], *txt, *p;
	const struct report_run *r;
	double qs_m, qs_s, want;
	size_t fig;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 3, truth);
	d = build_ok(0);
	assert_int_equal(d.n_runs, 3);
	r = &d.runs[0];
	assert_true(r->usable && r->ship_ok);
	txt = vehicle_text(NULL);
	util_err_clear(&e);
	veh = vehicle_load_text(txt, "v", ".", NULL, 0, &e);
	free(txt);
	assert_non_null(veh);
	assert_int_equal(vehicle_info_at(veh, PREDICT_FULL, &fi), 0);
	vehicle_free(veh);
	qs_m = 0.5 * r->density_kgpm3 * r->speed_mps * r->speed_mps * r->wetted_area_m2;
	qs_s = 0.5 * fi.density_kgpm3 * r->ship.speed_mps * r->ship.speed_mps *
	    r->ship.wetted_area_m2;
	want = r->u_drag_n * qs_s / qs_m / fi.weight_n;
	print_message("run 1: drag %.4f N, R/W %.5f, C_TS %.5f, R/W_S %.5f, u(R/W_S) %.6g "
	    "(independent %.6g)\n", r->drag_n, r->nd.r_over_w, r->ship.c_ts, r->ship.r_over_w,
	    r->ship_u_r_over_w, want);
	assert_true(r->drag_n < 0 && r->ship.c_ts < 0 && r->ship.r_over_w < 0);
	assert_true(r->ship_u_r_over_w > 0);
	assert_true(fabs(r->ship_u_r_over_w / want - 1) < 1e-9);

	txt = figures_capture(&d, "fig", dir, sizeof dir);
	/* Scripts in order: resistance, trim, resistance_ship, trim_ship. */
	for (p = txt, fig = 0; (p = strstr(p, "$TEST << EOD\n")) != NULL; fig++) {
		double x, y, dy, lo_pt = INFINITY, lo_range;
		size_t n = 0;
		char *yr;
		p += strlen("$TEST << EOD\n");
		while (strncmp(p, "EOD\n", 4) != 0) {
			const struct report_run *rn;
			double want_y, want_dy;
			assert_int_equal(sscanf(p, "%lf %lf %lf", &x, &y, &dy), 3);
			assert_true(n < 3);
			/*
			 * Each point is its run's value and its error bar U = 2u
			 * (the test value's own, at full scale the extrapolated
			 * one's), printed to 9 digits: to 1e-8 relative.
			 */
			rn = &d.runs[n];
			want_y = fig % 2 ? rn->trim_deg : fig ? rn->ship.r_over_w : rn->nd.r_over_w;
			want_dy = 2 * (fig % 2 ? rn->u_trim_deg : fig ? rn->ship_u_r_over_w :
			    rn->u_r_over_w);
			assert_true(fabs(x - (fig > 1 ? rn->ship.fn_vol : rn->nd.fn_vol)) <=
			    1e-8 * fabs(x));
			assert_true(fabs(y - want_y) <= 1e-8 * fabs(want_y));
			assert_true(fabs(dy - want_dy) <= 1e-8 * want_dy);
			lo_pt = fmin(lo_pt, y - dy);
			n++;
			p = strchr(p, '\n') + 1;
		}
		assert_int_equal(n, 3);	/* every usable run, the negative one too */
		if (fig % 2 == 1)
			continue;	/* trim: autoscaled */
		yr = strstr(p, "set yrange [");
		assert_non_null(yr);
		assert_int_equal(sscanf(yr, "set yrange [%lf:", &lo_range), 1);
		print_message("%s R/W: lowest y - U %.6g, y range from %.6g\n", fig ? "ship" : "model",
		    lo_pt, lo_range);
		/* below it, not on the frame, where the lowest bar's end would be hidden */
		assert_true(lo_pt < 0 && lo_range < lo_pt);
	}
	assert_int_equal(fig, 4);
	free(txt);
	rm_tree(dir);
	report_data_free(&d);
}

/*
 * The comparison figures' key lies outside the graph, and the full-scale
 * trim's test points are not called extrapolated.  The gnuplot scripts are
 * captured as in test_negative_r_over_w.  A key inside the graph ("set key
 * top left box opaque", gnuplot's inside placement) hid what lay under it:
 * in the demo report the trim curve between Fn_vol 1.8 and 2.0 and the
 * edge of the Fn_vol 2.01 point.  gnuplot puts a key in a margin only with
 * below, above, outside or {l,r,t,b}margin (gnuplot 5 "help key
 * placement"); off would hide the legend, so it does not pass either.
 * Trim is an angle: Froude scaling keeps it, nothing extrapolates it.
 */
static void
test_figure_key_outside(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(2.5) };
	struct run_truth truth[2];
	struct report_data d;
	char dir[300], *txt, *p;
	size_t fig;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	txt = figures_capture(&d, "key", dir, sizeof dir);
	/* Scripts in order: resistance, trim, resistance_ship, trim_ship, then histories. */
	for (p = txt, fig = 0; fig < 4 && (p = strstr(p, "$TEST << EOD\n")) != NULL; fig++) {
		char key[200], *k = strstr(p, "\nset key "), *next;
		size_t n;
		assert_non_null(k);
		next = strstr(p + 1, "$TEST << EOD\n");
		assert_true(next == NULL || k < next);	/* this figure's own key */
		k++;
		n = strcspn(k, "\n");
		snprintf(key, sizeof key, "%.*s", (int)n, k);
		print_message("figure %zu: %s\n", fig, key);
		assert_true(strstr(key, " below") || strstr(key, " above") ||
		    strstr(key, " outside") || strstr(key, "margin"));
		if (fig == 3) {	/* trim_ship: the test's legend entry */
			char title[200], *t = strstr(p, "title 'towing tank");
			assert_non_null(t);
			snprintf(title, sizeof title, "%.*s", (int)strcspn(t, "\n"), t);
			print_message("trim_ship test points: %s\n", title);
			assert_null(strstr(title, "extrapolated"));
		}
		p += strlen("$TEST << EOD\n");
	}
	assert_int_equal(fig, 4);
	free(txt);
	rm_tree(dir);
	report_data_free(&d);
}

/*
 * The speed's uncertainty reaches the comparison: R/W_pred is taken at the
 * measured V, and u(R/W_pred) = |R/W_pred(V + u_V) - R/W_pred(V - u_V)| / 2
 * (README report; GUM 5.1.2 with the secant as the sensitivity).  Checked
 * against the test's own two predictions at each run's V +- u_V in the
 * run's water, to 1e-12 relative, at 1.3 m/s (the hump, steep) and 2.5 m/s
 * (planing, flat): the first must be the larger, and both positive.  The
 * tangent (central difference over +-1e-4 m/s, times u_V) lies within
 * 25 % of the secant at both, as a curve smooth over +-u_V (0.2 mm/s
 * with this file's calibrations) gives.
 */
static void
test_speed_sensitivity(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.3), PLAIN(2.5) };
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	struct vehicle *veh;
	char *vt = vehicle_text(NULL);
	size_t k;

	(void)state;
	util_err_clear(&e);
	veh = vehicle_load_text(vt, "v", ".", NULL, 0, &e);
	free(vt);
	assert_non_null(veh);
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	assert_int_equal(d.n_runs, 2);
	for (k = 0; k < 2; k++) {
		const struct report_run *r = &d.runs[k];
		struct predict_opts po;
		struct predict_point a, b;
		double V = r->speed_mps, u = r->u_speed_mps, sec, tan_;
		assert_true(r->usable && r->pred_ok && u > 0);
		predict_opts_default(&po);
		po.density_kgpm3 = r->density_kgpm3;
		po.viscosity_m2ps = r->viscosity_m2ps;
		assert_true(predict_point_at(veh, PREDICT_MODEL, V - u, &po, &a) >= 0 && a.status >= 0);
		assert_true(predict_point_at(veh, PREDICT_MODEL, V + u, &po, &b) >= 0 && b.status >= 0);
		sec = fabs(b.r_over_w - a.r_over_w) / 2;
		assert_true(predict_point_at(veh, PREDICT_MODEL, V - 1e-4, &po, &a) >= 0 && a.status >= 0);
		assert_true(predict_point_at(veh, PREDICT_MODEL, V + 1e-4, &po, &b) >= 0 && b.status >= 0);
		tan_ = fabs(b.r_over_w - a.r_over_w) / 2e-4 * u;
		print_message("run %d at %.4f m/s, u_V %.5f: u(R/W_pred) %.3g, secant %.3g, tangent "
		    "%.3g; test u(R/W) %.3g\n", r->seq, V, u, r->u_r_over_w_pred_speed, sec, tan_,
		    r->u_r_over_w);
		assert_true(sec > 0 && fabs(r->u_r_over_w_pred_speed / sec - 1) < 1e-12);
		assert_true(fabs(tan_ / sec - 1) < 0.25);
	}
	assert_true(d.runs[0].u_r_over_w_pred_speed > d.runs[1].u_r_over_w_pred_speed);
	vehicle_free(veh);
	report_data_free(&d);
}

/*
 * Across take-off V - u_V and V + u_V give the planing R/W and the air
 * drag's, and their half difference is a jump, not the slope GUM 5.1.2
 * asks for.  With the thrust line 0.3 m above the CG (offset_m = -0.3,
 * full scale) the default vehicle goes from planing at 9.418 m/s (R/W
 * 2.14) to airborne at 9.420 m/s (R/W 0.138) with no gap of no equilibrium
 * between (tank predict --vary thrust.offset_m=-0.3 --scale model --speeds
 * 7:10:0.002; 9.4196 planing, 9.4197 airborne at 0.00005 steps): runs
 * at 9.4190-9.4202 m/s, u_V 0.17 mm/s here, put some run's V +- u_V
 * across it (the old code gave u(R/W_pred) near 1 there), and those at
 * 9.410 and 9.430 are on one side each.  Each
 * run is checked against its own predictions at V +- u_V: on one side of
 * take-off the secant, to 1e-12; across it not computed and flagged.
 */
static void
test_speed_sensitivity_takeoff(void **state)
{
	/* a 5 N/V drag record (+-50 N): the planing R/W 2.1 is 37 N, past CH_DRAG's 10 N */
#define TAKEOFF(v) { v, 3, { CH_SPEED, { "drag", "N", 1.0, 5.0, 0 }, CH_TRIM }, NAN, 0 }
	static const struct run_spec rs[] = { TAKEOFF(9.410), TAKEOFF(9.4190), TAKEOFF(9.4192),
		TAKEOFF(9.4194), TAKEOFF(9.4196), TAKEOFF(9.4198), TAKEOFF(9.4200), TAKEOFF(9.4202),
		TAKEOFF(9.430) };
#undef TAKEOFF
	const size_t n = UTIL_ARRAY_LEN(rs);
	struct run_truth truth[UTIL_ARRAY_LEN(rs)];
	struct report_data d;
	struct util_err e;
	struct vehicle *veh;
	char *vt;
	size_t k, n_across = 0, n_same = 0;
	int first_across = -1;

	(void)state;
	util_err_clear(&e);
	vt = vehicle_text_key("offset_m", "-0.3");
	veh = vehicle_load_text(vt, "v", ".", NULL, 0, &e);
	free(vt);
	assert_non_null(veh);
	make_db_text("fresh", 15.0, 15.28, vehicle_text_key("offset_m", "-0.3"), rs, n, truth);
	d = build_ok(0);
	assert_int_equal(d.n_runs, n);
	for (k = 0; k < n; k++) {
		const struct report_run *r = &d.runs[k];
		struct predict_opts po;
		struct predict_point a, b;
		double V = r->speed_mps, u = r->u_speed_mps;
		int air_a, air_b;

		if (!(r->usable && r->pred_ok && u > 0))
			fail_msg("run %d at %.4f m/s: usable %d (%s), prediction %d, u_V %g", r->seq, V,
			    r->usable, r->why, r->pred_ok, u);
		predict_opts_default(&po);
		po.density_kgpm3 = r->density_kgpm3;
		po.viscosity_m2ps = r->viscosity_m2ps;
		assert_true(predict_point_at(veh, PREDICT_MODEL, V - u, &po, &a) >= 0);
		assert_true(predict_point_at(veh, PREDICT_MODEL, V + u, &po, &b) >= 0);
		/* this vehicle has no gap: every side here is planing or airborne */
		assert_true(a.status == PREDICT_AIRBORNE || (a.status <= PREDICT_OUT_OF_RANGE &&
		    strcmp(a.phase, "planing") == 0));
		assert_true(b.status == PREDICT_AIRBORNE || (b.status <= PREDICT_OUT_OF_RANGE &&
		    strcmp(b.phase, "planing") == 0));
		air_a = a.status == PREDICT_AIRBORNE;
		air_b = b.status == PREDICT_AIRBORNE;
		print_message("run %d at %.5f m/s, u_V %.5f: R/W_pred %.4g .. %.4g (%s .. %s), "
		    "u(R/W_pred) %.3g\n", r->seq, V, u, a.r_over_w, b.r_over_w,
		    air_a ? "airborne" : "planing", air_b ? "airborne" : "planing",
		    r->u_r_over_w_pred_speed);
		if (air_a != air_b) {
			if (n_across++ == 0)
				first_across = r->seq;
			assert_true(isnan(r->u_r_over_w_pred_speed));
			assert_int_equal(r->u_pred_speed_straddles, 1);
		} else {
			n_same++;
			assert_int_equal(r->u_pred_speed_straddles, 0);
			assert_true(fabs(r->u_r_over_w_pred_speed /
			    (fabs(b.r_over_w - a.r_over_w) / 2) - 1) < 1e-12);
		}
	}
	/* both kinds present, or the case proves nothing */
	assert_true(n_across > 0 && n_same > 0);
	/* and the report says which runs have no value, and why */
	{
		char dir[300], md[340], want[120], *txt;
		snprintf(dir, sizeof dir, "%s.spd", dbpath);
		assert_int_equal(mkdir(dir, 0700), 0);
		if (report_figures_write(&d, dir, NULL, &e) != 0 || report_docs_write(&d, dir, &e) != 0)
			fail_msg("report: %s", e.msg);
		snprintf(md, sizeof md, "%s/report.md", dir);
		assert_non_null(txt = util_read_file(md, NULL, &e));
		snprintf(want, sizeof want, "Not computed for %zu runs (run %d first): V - u(V) and "
		    "V + u(V) lie on different sides of take-off", n_across, first_across);
		if (strstr(txt, want) == NULL)
			fail_msg("no '%s' in report.md", want);
		free(txt);
		rm_tree(dir);
	}
	vehicle_free(veh);
	report_data_free(&d);
}

/*
 * The model curve past take-off is the airborne answer (hull clear, R the
 * air drag alone: R/W 0.13 at Fn_vol 9.5 after 0.55 planing at 7.75, the
 * default vehicle's tank predict --scale model) and was drawn as the same
 * line after the gap of speeds with no equilibrium (Fn_vol 8-8.5), reading
 * as the planing curve dropping.  Runs at 1.5 and 9.7 m/s (airborne at
 * model scale) take the curve to 1.1 x Fn_vol 8.9: the captured resistance
 * and trim scripts must hold the airborne points in their own block,
 * $AIR, none of them in $PRED, plotted with another dash type under a
 * legend entry that says airborne.
 */
static void
test_figure_airborne_marked(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(9.7) };
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	char dir[300], *txt, *p;
	size_t fig, i, n_air = 0;
	double fn_air = INFINITY;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	assert_non_null(d.pred_model.airborne);
	for (i = 0; i < d.pred_model.n; i++)
		if (d.pred_model.airborne[i]) {
			n_air++;
			fn_air = fmin(fn_air, d.pred_model.fn_vol[i]);
		}
	print_message("model curve: %zu of %zu points airborne, from Fn_vol %.3f\n", n_air,
	    d.pred_model.n, fn_air);
	assert_true(n_air > 0 && n_air < d.pred_model.n);
	txt = figures_capture(&d, "air", dir, sizeof dir);
	/* resistance, then trim: the two model-scale figures. */
	for (p = txt, fig = 0; fig < 2 && (p = strstr(p, "$TEST << EOD\n")) != NULL; fig++) {
		char *pred = strstr(p, "$PRED << EOD\n"), *air = strstr(p, "$AIR << EOD\n"), *q;
		char *plot = strstr(p, "\nplot "), line[400];
		size_t n_pred = 0, n_in_air = 0;
		assert_non_null(pred);
		assert_non_null(air);
		assert_non_null(plot);
		assert_true(pred < air && air < plot);
		for (q = strchr(pred, '\n') + 1; q < air && strncmp(q, "EOD\n", 4) != 0;
		    q = strchr(q, '\n') + 1) {
			double x;
			if (*q != '\n' && sscanf(q, "%lf", &x) == 1) {	/* a blank line is a gap */
				n_pred++;
				assert_true(x < fn_air);	/* no airborne point on the water's line */
			}
		}
		for (q = strchr(air, '\n') + 1; strncmp(q, "EOD\n", 4) != 0; q = strchr(q, '\n') + 1) {
			double x;
			if (*q != '\n' && sscanf(q, "%lf", &x) == 1) {
				n_in_air++;
				assert_true(x >= fn_air);
			}
		}
		snprintf(line, sizeof line, "%.*s", (int)strcspn(plot + 1, "\n"), plot + 1);
		print_message("figure %zu: %zu points on the water, %zu airborne; %s\n", fig, n_pred,
		    n_in_air, line);
		assert_true(n_pred > 0);
		assert_int_equal(n_in_air, n_air);
		assert_non_null(strstr(line, "$AIR using 1:2 with lines lw 2 dt 2 "));
		assert_non_null(strstr(line, "title 'semi-empirical method, airborne"));
		/* the water's line keeps the solid default: no dash type before $AIR */
		assert_true(strstr(line, " dt ") > strstr(line, "$AIR"));
		p += strlen("$TEST << EOD\n");
	}
	assert_int_equal(fig, 2);
	free(txt);
	/*
	 * The text says so, and what the error bars show: U of R/W 5e-5 here
	 * (this file's calibrations are near exact) against an R/W span from 0
	 * past 1 (the curve's climb before the gap) is far under the symbol's
	 * 0.7 % radius.
	 */
	{
		char md[340], want[200];
		double u_max = 0;
		long seq = -1;
		assert_int_equal(report_docs_write(&d, dir, &e), 0);
		snprintf(md, sizeof md, "%s/report.md", dir);
		txt = util_read_file(md, NULL, &e);
		assert_non_null(txt);
		assert_non_null(strstr(txt, "Past take-off the prediction is the airborne answer"));
		for (i = 0; i < d.n_runs; i++)
			if (d.runs[i].usable && 2 * d.runs[i].u_r_over_w > u_max) {
				u_max = 2 * d.runs[i].u_r_over_w;
				seq = d.runs[i].seq;
			}
		snprintf(want, sizeof want, "Error bars: U = 2u of each test point, at most %.2g "
		    "(run %ld), ", u_max, seq);
		p = strstr(txt, want);
		if (p == NULL)
			fail_msg("no '%s' in report.md", want);
		p[strcspn(p, "\n")] = 0;
		print_message("%s\n", p);
		assert_non_null(strstr(p, "hidden behind it."));
		free(txt);
	}
	if (getenv("KEEP_FIGURES") == NULL)
		rm_tree(dir);
	report_data_free(&d);
}

/*
 * A run longer than REPORT_HIST_MAX scans is decimated for its time
 * history; the plot must still show a one-sample drag spike (a wave hit, a
 * knock on the balance).  One run at 2.5 m/s held 30 s: 33.5 s at 200 Hz,
 * 6,700 scans; +4 N on the drag at scan 100 (0.500 s, at rest, before the
 * window, so the reduction is untouched; 4 V on the +-10 V converter, no
 * clip).  Everything else on the drag is below the predicted 2.7 N plus
 * 0.01 N noise, so the plotted drag's maximum must exceed 3.5 N.  The
 * stride decimation kept every 3rd scan (0, 3, ..., 99, 102): the spike was
 * gone.  It must be plotted at its own time, 0.500 s (1e-9 s: rounding of
 * scan x dt, against the 5 ms of one scan); the extremes drawn at their
 * stretch's ends put it at 0.505 s (stretch 22 was scans 98-101).  Each
 * channel's plotted times must cover the run (0 to the last scan) in
 * order, in at most REPORT_HIST_MAX points.
 */
static void
test_history_keeps_spike(void **state)
{
	static const struct run_spec rs[] = { PLAIN(2.5) };
	struct run_truth truth[1];
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	struct db *db;
	const struct report_series *h;
	double top = -INFINITY;
	size_t i, i_top = 0, n_scans = (size_t)((1.0 + 2.5 + 30.0) * RATE_HZ);

	(void)state;
	hold_s = 30.0;
	spike_i = 100;
	spike_n = 4.0;
	make_db("fresh", 15.0, 15.28, NULL, rs, 1, truth);
	hold_s = 5.0;
	spike_n = 0;
	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	report_opts_default(&o);
	o.want_history = 1;
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	db_close(db);
	assert_int_equal(d.n_runs, 1);
	assert_true(d.runs[0].usable);
	h = &d.runs[0].hist;
	assert_non_null(h->drag_n);
	assert_true(h->n >= 2 && h->n <= REPORT_HIST_MAX);
	assert_non_null(h->drag_t_s);
	for (i = 0; i < h->n; i++) {
		if (h->drag_n[i] > top) {
			top = h->drag_n[i];
			i_top = i;
		}
		if (i > 0) {
			assert_true(h->t_s[i] >= h->t_s[i - 1]);
			assert_true(h->drag_t_s[i] >= h->drag_t_s[i - 1]);
		}
	}
	print_message("%zu scans plotted as %zu points, t %.3f-%.3f s, drag max %.4f N at %.3f s "
	    "(mean %.4f N)\n", n_scans, h->n, h->t_s[0], h->t_s[h->n - 1], top, h->drag_t_s[i_top],
	    d.runs[0].drag_n);
	assert_true(top > 3.5);
	assert_true(fabs(h->drag_t_s[i_top] - 100 / RATE_HZ) < 1e-9);
	assert_true(h->t_s[0] == 0.0 && h->drag_t_s[0] == 0.0);
	assert_true(fabs(h->t_s[h->n - 1] - (double)(n_scans - 1) / RATE_HZ) < 1e-9);
	assert_true(fabs(h->drag_t_s[h->n - 1] - (double)(n_scans - 1) / RATE_HZ) < 1e-9);
	report_data_free(&d);
}

/* One plotted channel (t, v) of n samples x from first_scan: each point is a sample at its own time. */
static void
check_history_points(const double *t, const double *v, size_t m, const double *x, size_t n,
    int64_t first_scan, double dt_s)
{
	size_t k, prev = 0;

	for (k = 0; k < m; k++) {
		double at = t[k] / dt_s - (double)first_scan;
		size_t i = (size_t)lround(at);
		assert_true(at > -0.5 && i < n);
		if (t[k] != (double)(first_scan + (int64_t)i) * dt_s || v[k] != x[i])
			fail_msg("point %zu: t %.6f s, v %.6f; scan %zu is at %.6f s, value %.6f", k, t[k],
			    v[k], i, (double)(first_scan + (int64_t)i) * dt_s, x[i]);
		assert_true(k == 0 || i >= prev);
		prev = i;
	}
	assert_true((size_t)lround(t[0] / dt_s) == (size_t)first_scan && v[0] == x[0]);
	assert_true((size_t)lround(t[m - 1] / dt_s) == (size_t)first_scan + n - 1 && v[m - 1] == x[n - 1]);
}

/*
 * The decimation itself, on made-up samples: 6,700 scans from scan 40 at
 * 200 Hz, speed and drag pseudo-random in [-1, 1) (a fixed LCG, so the
 * extremes fall anywhere in a stretch), drag +10 at scan 100 and -10 at
 * scan 3,000, and the drag's first and last samples 0 with +2 and -2 next
 * to them (so they are neither extreme of their stretch).  Every plotted
 * point must be a sample at its own scan's time, exactly (t = scan x dt as
 * the report computes it, the value the sample's), in time order; the
 * first and last points samples 0 and n - 1; the spike and the dip at
 * their own times; the plotted range the samples'; REPORT_HIST_MAX points.
 * Drawing each stretch's extremes at its first and last scans, as before,
 * fails at once (the speed's second point, a stretch's later extreme, is
 * drawn at that stretch's last scan), and its first drag point would be
 * +2, not sample 0's 0.  A run that fits is every sample.
 */
static void
test_history_decimate_own_times(void **state)
{
	enum { N = 6700 };
	static double speed[N], drag[N];
	const int64_t first_scan = 40;
	const double dt_s = 1.0 / RATE_HZ;
	struct report_series h;
	unsigned long long lcg = 12345;
	double lo = INFINITY, hi = -INFINITY;
	size_t i, n_spike = 0, n_dip = 0;

	(void)state;
	for (i = 0; i < N; i++) {
		/* Knuth's MMIX LCG; the top 53 bits as [0, 1). */
		lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
		speed[i] = 2.0 * (double)(lcg >> 11) / 9007199254740992.0 - 1.0;
		lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
		drag[i] = 2.0 * (double)(lcg >> 11) / 9007199254740992.0 - 1.0;
	}
	drag[0] = 0;
	drag[1] = 2;
	drag[2] = -2;
	drag[N - 1] = 0;
	drag[N - 2] = 2;
	drag[N - 3] = -2;
	drag[100] = 10;
	drag[3000] = -10;
	assert_int_equal(report_series_decimate(&h, speed, drag, NULL, N, first_scan, dt_s), 0);
	assert_int_equal(h.n, REPORT_HIST_MAX);
	assert_null(h.trim_t_s);
	assert_null(h.trim_deg);
	check_history_points(h.t_s, h.speed_mps, h.n, speed, N, first_scan, dt_s);
	check_history_points(h.drag_t_s, h.drag_n, h.n, drag, N, first_scan, dt_s);
	for (i = 0; i < h.n; i++) {
		lo = fmin(lo, h.speed_mps[i]);
		hi = fmax(hi, h.speed_mps[i]);
		n_spike += h.drag_n[i] == 10 && h.drag_t_s[i] == (double)(first_scan + 100) * dt_s;
		n_dip += h.drag_n[i] == -10 && h.drag_t_s[i] == (double)(first_scan + 3000) * dt_s;
	}
	assert_int_equal(n_spike, 1);
	assert_int_equal(n_dip, 1);
	for (i = 0; i < N; i++)
		assert_true(speed[i] >= lo && speed[i] <= hi);
	report_series_free(&h);
	assert_int_equal(report_series_decimate(&h, speed, drag, NULL, REPORT_HIST_MAX, first_scan,
	    dt_s), 0);
	assert_int_equal(h.n, REPORT_HIST_MAX);
	for (i = 0; i < h.n; i++)
		assert_true(h.t_s[i] == (double)(first_scan + (int64_t)i) * dt_s &&
		    h.drag_t_s[i] == h.t_s[i] && h.speed_mps[i] == speed[i] && h.drag_n[i] == drag[i]);
	report_series_free(&h);
}

/*
 * outputs.md #6: the report names the database by its absolute path and
 * the vehicle text by its CRC-32 and length, in the Test conditions table
 * and in every stored comparisons.method; for the session's stored text
 * and for a --vehicle file.  The expected CRC is zlib's crc32() called
 * here on the same bytes (an independent call, not the report's helper).
 */
static void
check_provenance(const char *vpath, const char *vt, const char *dir)
{
	struct db *db;
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	sqlite3 *sq;
	sqlite3_stmt *st;
	char want[64], path[340], *abs, *md;
	int nrow = 0;

	snprintf(want, sizeof want, "%08lx", (unsigned long)crc32(0L, (const Bytef *)vt,
	    (uInt)strlen(vt)));
	abs = realpath(dbpath, NULL);
	assert_non_null(abs);
	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	report_opts_default(&o);
	o.store = 1;
	o.vehicle_path = vpath;
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	db_close(db);
	assert_int_equal(mkdir(dir, 0700), 0);
	if (report_figures_write(&d, dir, NULL, &e) != 0 || report_docs_write(&d, dir, &e) != 0)
		fail_msg("figures, docs: %s", e.msg);
	snprintf(path, sizeof path, "%s/report.html", dir);
	assert_non_null(md = util_read_file(path, NULL, &e));
	print_message("%s: database %s, CRC-32 %s of %zu bytes\n", vpath ? vpath : "stored", abs,
	    want, strlen(vt));
	assert_non_null(strstr(md, abs));	/* (report.md escapes its underscores) */
	snprintf(path, sizeof path, "<td>%s (%zu bytes)</td>", want, strlen(vt));
	assert_non_null(strstr(md, path));
	free(md);
	rm_tree(dir);
	assert_int_equal(sqlite3_open_v2(dbpath, &sq, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(sq, "SELECT method FROM comparisons", -1, &st, NULL),
	    SQLITE_OK);
	while (sqlite3_step(st) == SQLITE_ROW) {
		const char *m = (const char *)sqlite3_column_text(st, 0);
		snprintf(path, sizeof path, "CRC-32 %s of %zu bytes", want, strlen(vt));
		assert_non_null(m);
		assert_non_null(strstr(m, path));
		assert_non_null(strstr(m, abs));
		nrow++;
	}
	sqlite3_finalize(st);
	sqlite3_close(sq);
	assert_int_equal(nrow, 2);
	free(abs);
	report_data_free(&d);
}

static void
test_provenance(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(2.5) };
	struct run_truth truth[2];
	char *vt = vehicle_text(NULL), *ft, vfile[300], dir[300];
	size_t n;
	FILE *f;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	snprintf(dir, sizeof dir, "%s.prov1", dbpath);
	check_provenance(NULL, vt, dir);
	/* A --vehicle file whose text differs from the stored one by a comment. */
	n = strlen(vt) + 32;
	assert_non_null(ft = malloc(n));
	snprintf(ft, n, "%s\n# edited copy\n", vt);
	snprintf(vfile, sizeof vfile, "%s.veh.ini", dbpath);
	assert_non_null(f = fopen(vfile, "w"));
	fputs(ft, f);
	fclose(f);
	snprintf(dir, sizeof dir, "%s.prov2", dbpath);
	check_provenance(vfile, ft, dir);
	unlink(vfile);
	free(ft);
	free(vt);
}

/*
 * outputs.md #7: a repeat group of one run prints its sd as "-" (unknown),
 * not 0.0000 (a measured zero scatter); and without a recorded water
 * temperature the density and viscosity rows say they are the vehicle
 * file's water, not the ITTC table's.  Two runs at 1.5 m/s and one at
 * 2.5 m/s: group 1 has n = 2 and a number, group 2 n = 1 and dashes.
 */
static void
test_single_group_and_water_label(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(1.5), PLAIN(2.5) };
	struct run_truth truth[3];
	struct report_data d;
	struct util_err e;
	char dir[300], path[340], *md, *p;
	char f[10][32];
	int row;

	(void)state;
	make_db("fresh", NAN, 15.28, NULL, rs, 3, truth);
	d = build_ok(0);
	assert_int_equal(d.n_groups, 2);
	snprintf(dir, sizeof dir, "%s.grp", dbpath);
	assert_int_equal(mkdir(dir, 0700), 0);
	util_err_clear(&e);
	if (report_figures_write(&d, dir, NULL, &e) != 0 || report_docs_write(&d, dir, &e) != 0)
		fail_msg("figures, docs: %s", e.msg);
	snprintf(path, sizeof path, "%s/report.md", dir);
	assert_non_null(md = util_read_file(path, NULL, &e));
	assert_null(strstr(md, "density (kg/m^3), ITTC"));
	assert_non_null(strstr(md, "| density (kg/m^3), the vehicle file's model-scale water (no "
	    "temperature recorded) | 999.1026 |"));
	p = strstr(md, "Repeat runs");
	assert_non_null(p);
	p = strstr(p, "|---|");
	assert_non_null(p);
	for (row = 1; row <= 2; row++) {
		p = strchr(p, '\n') + 1;
		/* group | runs | V | n | R/W mean | R/W sd | PL | trim mean | trim sd | trim PL */
		assert_int_equal(sscanf(p, "| %31s | %31[^|] | %31s | %31s | %31s | %31s | %31s | %31s "
		    "| %31s | %31s |", f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9]), 10);
		print_message("group %s: n %s, R/W sd %s, trim sd %s\n", f[0], f[3], f[5], f[8]);
		if (row == 1) {
			assert_string_equal(f[3], "2");
			assert_true(strcmp(f[5], "-") != 0 && strcmp(f[8], "-") != 0);
		} else {
			assert_string_equal(f[3], "1");
			assert_string_equal(f[5], "-");
			assert_string_equal(f[8], "-");
		}
	}
	free(md);
	/*
	 * The columns added since the first release are last in both CSV files
	 * and the values sit under their names: the row's last three fields
	 * are the surface of that run (no note here has a comma), followed in
	 * comparison.csv by an empty ship_why (every run extrapolated).
	 */
	{
		static const char *const csvs[] = { "runs.csv", "comparison.csv" };
		size_t k, i;
		for (k = 0; k < 2; k++) {
			char *csv, *line, *save = NULL, want[200];
			snprintf(path, sizeof path, "%s/%s", dir, csvs[k]);
			assert_non_null(csv = util_read_file(path, NULL, &e));
			line = strtok_r(csv, "\n", &save);
			assert_non_null(line);
			assert_non_null(strstr(line, k == 0 ? ",repeat_group,note,wetted_reference,"
			    "wetted_area_m2,wetted_length_m" : ",delta_cf,c_ts,wetted_reference,"
			    "wetted_area_m2,wetted_length_m"));
			assert_string_equal(line + strlen(line) - strlen(k == 0 ? ",wetted_length_m" :
			    ",wetted_length_m,ship_why,u_r_over_w_pred_speed"), k == 0 ?
			    ",wetted_length_m" : ",wetted_length_m,ship_why,u_r_over_w_pred_speed");
			for (i = 0; (line = strtok_r(NULL, "\n", &save)) != NULL; i++) {
				const struct report_run *r = &d.runs[i];
				snprintf(want, sizeof want, ",%s,%.9g,%.9g%s", r->wetted_ref,
				    r->wetted_area_m2, r->wetted_length_m, k == 0 ? "" : ",");
				if (k == 1)	/* u_r_over_w_pred_speed last: drop it */
					*strrchr(line, ',') = '\0';
				assert_true(strlen(line) >= strlen(want));
				assert_string_equal(line + strlen(line) - strlen(want), want);
			}
			assert_int_equal(i, 3);
			free(csv);
		}
	}
	rm_tree(dir);
	report_data_free(&d);
}

/* The text of DIR/NAME, the documents written with their figures first. */
static char *
docs_file(const struct report_data *d, const char *dir, const char *name)
{
	struct util_err e;
	char path[400];
	char *t;

	util_err_clear(&e);
	if (report_figures_write(d, dir, NULL, &e) != 0 || report_docs_write(d, dir, &e) != 0)
		fail_msg("figures, docs: %s", e.msg);
	snprintf(path, sizeof path, "%s/%s", dir, name);
	t = util_read_file(path, NULL, &e);
	if (t == NULL)
		fail_msg("%s: %s", path, e.msg);
	return t;
}

/*
 * A run's own thermometer read in K, degF or F gives the same water as in
 * degC (t/C = T/K - 273.15, t/C = (t/F - 32) 5/9 exactly, NIST SP 811
 * 4.2.1.1 and B.8): the session says 20 C, the water is at 15 C, the
 * record in each unit turns the same volts into the same water, so the
 * counts are the same in every session (same noise seed) and the reduced
 * temperature agrees with the degC one to 1e-9 C (rounding only).  The
 * degC one is within 0.003 C of 15 C (noise 0.01 C / sqrt(N) and two
 * converter steps of 1.5 mK), where the ITTC 7.5-02-01-03 fresh-water table
 * gives 999.1026 kg/m^3 and 1.1386e-6 m^2/s: matched to 1e-3 kg/m^3 and
 * 1e-4 relative, the tolerances test_report_session's table check uses
 * (the table's printed digits, plus 0.003 C times 0.15 kg/m^3/C and
 * 3 %/C).  channel_stats keeps the record's unit: the stored mean is the
 * shown degC mean back in K or F.  The old code took the session's 20 C
 * for the K and F runs, silently.
 *
 * A thermometer in mV, or uncalibrated in V, has no temperature to give:
 * its run is left out with the channel and unit named, in runs.csv too,
 * not reduced in the session's water; so is one with an at-rest zero
 * subtracted (it reads value(raw) - value(zero), ~0 C, which the old code
 * took as the water's temperature).
 */
static void
test_thermometer_units(void **state)
{
	static const char *const units[][3] = {
		{ "tp-c", "C", "C" }, { "tp-k", "K", "K" }, { "tp-degf", "degF", "F" },
		{ "tp-f", "F", "F" },
	};
	static const struct run_spec rs[] = {
		PLAIN(1.5), { 2.1, 3, { CH_SPEED, CH_DRAG, CH_TRIM }, 15.0, 0 },
	};
	struct run_truth truth[2];
	struct report_data d;
	struct db_chan_stats *st = NULL;
	struct util_err e;
	struct db *db;
	double t_c = NAN, rho_c = NAN, nu_c = NAN, u_c = NAN, ua_c = NAN;
	char dir[300], *csv;
	size_t j, n = 0;

	(void)state;
	for (j = 0; j < sizeof units / sizeof units[0]; j++) {
		const struct report_run *r;
		double back;

		thermometer[0] = units[j][0];
		thermometer[1] = units[j][1];
		make_db("fresh", 20.0, 15.28, NULL, rs, 2, truth);
		d = build_ok(1);
		r = &d.runs[1];
		print_message("thermometer in %s: usable %d '%s', water %.6f C, %.6f kg/m^3, "
		    "%.6g m^2/s, channel %s %.6f\n", units[j][1], r->usable, r->why,
		    r->water_temperature_c, r->density_kgpm3, r->viscosity_m2ps, r->chan[3].unit,
		    r->chan[3].st.mean);
		assert_true(d.runs[0].usable && fabs(d.runs[0].water_temperature_c - 20.0) < 1e-12);
		assert_true(r->usable);
		assert_string_equal(r->chan[3].unit, "C");
		if (j == 0) {
			t_c = r->water_temperature_c;
			rho_c = r->density_kgpm3;
			nu_c = r->viscosity_m2ps;
			u_c = r->chan[3].st.u;
			ua_c = r->chan[3].st.u_a;
			/* the record's u_b 1e-4 x 5 C/V = 5e-4 C is in it */
			assert_true(r->chan[3].st.u_b > 4.9e-4 && u_c >= r->chan[3].st.u_b);
			assert_true(fabs(t_c - 15.0) < 0.003);
			assert_true(fabs(rho_c - 999.1026) < 1e-3);
			assert_true(fabs(nu_c / 1.1386e-6 - 1) < 1e-4);
		}
		assert_true(fabs(r->water_temperature_c - t_c) < 1e-9);
		assert_true(fabs(r->density_kgpm3 / rho_c - 1) < 1e-12);
		assert_true(fabs(r->viscosity_m2ps / nu_c - 1) < 1e-12);
		/*
		 * A difference carries no origin: u in K is u in C, u in F is
		 * 9/5 of it (the record's u_b 1e-4 x 9 F/V is 5e-4 C too), so
		 * the combined and Type A u agree with the degC run's (1e-9
		 * relative, rounding) and channel_stats holds them in the
		 * record's unit.
		 */
		assert_true(fabs(r->chan[3].st.u / u_c - 1) < 1e-9);
		assert_true(fabs(r->chan[3].st.u_a / ua_c - 1) < 1e-9);
		util_err_clear(&e);
		assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
		assert_int_equal(db_chan_stats_list(db, truth[1].run_id, &st, &n, &e), 0);
		assert_int_equal(n, 4);
		back = units[j][2][0] == 'K' ? st[3].mean - 273.15 : units[j][2][0] == 'F' ?
		    (st[3].mean - 32) * 5 / 9 : st[3].mean;
		assert_true(fabs(back - r->chan[3].st.mean) < 1e-9);
		back = units[j][2][0] == 'F' ? st[3].u * 5 / 9 : st[3].u;
		assert_true(fabs(back / r->chan[3].st.u - 1) < 1e-9);
		free(st);
		db_close(db);
		report_data_free(&d);
	}
	thermometer[0] = "tp-mv";
	thermometer[1] = "mV";
	make_db("fresh", 20.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	print_message("thermometer in mV: usable %d '%s'\n", d.runs[1].usable, d.runs[1].why);
	assert_true(d.runs[0].usable);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel water3: values in 'mV', not a unit of "
	    "temperature (accepted: C, degC, K, degF or F)"));
	snprintf(dir, sizeof dir, "%s.thermo", dbpath);
	assert_int_equal(mkdir(dir, 0700), 0);
	csv = docs_file(&d, dir, "runs.csv");
	assert_non_null(strstr(csv, ",0,\"channel water3: values in 'mV', not a unit of temperature"));
	free(csv);
	rm_tree(dir);
	report_data_free(&d);
	thermometer[0] = "";
	thermometer[1] = "V";
	make_db("fresh", 20.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	print_message("thermometer in V: usable %d '%s'\n", d.runs[1].usable, d.runs[1].why);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel water3: no calibration, values in 'V', not "
	    "a unit of temperature"));
	report_data_free(&d);
	/*
	 * No record but a row saying C (tankd writes V; this row is made by
	 * hand): the old code read the thermometer's 3 V (15 C at 5 C per V)
	 * as 3 C of water and reduced the run in it.  The run is left out, the
	 * volts never a temperature.
	 */
	thermometer[1] = "C";
	make_db("fresh", 20.0, 15.28, NULL, rs, 2, truth);
	d = build_ok(0);
	print_message("uncalibrated thermometer saying C: usable %d '%s' (water %g C)\n",
	    d.runs[1].usable, d.runs[1].why, d.runs[1].water_temperature_c);
	assert_true(d.runs[0].usable);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel water3: no calibration, a thermometer's "
	    "volts are not a temperature, whatever its row's unit 'C' says"));
	report_data_free(&d);
	thermometer[0] = "tp-c";
	thermometer[1] = "C";
	/* A thermometer with an at-rest zero taken off reads a difference. */
	make_db("fresh", 20.0, 15.28, NULL, rs, 2, truth);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_channel_set_zero(db, truth[1].run_id, 3, 3.0, &e), 0);
	db_close(db);
	d = build_ok(0);
	print_message("zeroed thermometer: usable %d '%s'\n", d.runs[1].usable, d.runs[1].why);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "channel water3: an at-rest zero is subtracted "
	    "(zero_volts 3 V), so it reads a temperature difference, not the water's"));
	report_data_free(&d);
}

/*
 * How many of a run's full-scale values are not NaN (report.h: ship_ok 0
 * leaves every one NaN, the loader's "not computed").
 */
static int
ship_values_set(const struct report_run *r)
{
	const double v[] = {
		r->ship.speed_mps, r->ship.length_m, r->ship.wetted_area_m2, r->ship.re,
		r->ship.c_tm, r->ship.c_fm, r->ship.c_fs, r->ship.delta_cf, r->ship.c_ts,
		r->ship.r_n, r->ship.r_over_w, r->ship.fn_vol, r->ship_u_r_over_w,
		r->ship_r_over_w_pred, r->ship_trim_deg_pred,
	};
	size_t i;
	int n = 0;

	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		n += !isnan(v[i]);
	return n;
}

/*
 * A run reduced at model scale whose 2-D extrapolation is refused says
 * why, in report.md beside the runs left out and in comparison.csv's
 * ship_why: the speed channel is wired backwards (the carriage runs at
 * -2.1 m/s) and the operator set the window (detection finds no forward
 * motion), so the run has R/W but no Froude-scaled ship speed.  The run
 * beside it is extrapolated and its ship_why is empty.  The old code left
 * the run out of the full-scale table with no word.
 */
static void
test_ship_why(void **state)
{
	static const struct run_spec rs[] = {
		PLAIN(2.1), { 2.1, 3, { { "speed", "m/s", -1.0, 1.0, 0 }, CH_DRAG, CH_TRIM }, NAN, 0 },
	};
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	struct db *db;
	char dir[300], *md, *csv, *p;
	const char *want = "measured mean speed -2.1 m/s is not positive: no Froude-scaled "
	    "ship speed";

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_window_set_operator(db, truth[1].run_id, 3.0, 5.0, &e), 0);
	db_close(db);
	d = build_ok(0);
	print_message("run 2: usable %d V %.4f ship_ok %d\n", d.runs[1].usable, d.runs[1].speed_mps,
	    d.runs[1].ship_ok);
	assert_true(d.runs[0].usable && d.runs[0].ship_ok);
	assert_true(d.runs[1].usable && !d.runs[1].ship_ok);
	assert_true(fabs(d.runs[1].speed_mps + 2.1) < 0.01);
	/*
	 * Its ship values are NaN, not the calloc's zeros a reader that
	 * forgot ship_ok would take for a ship at 0 m/s and 0 N (T57); run 1's
	 * are all set.
	 */
	print_message("ship values set: run 1 %d, run 2 %d of 15\n", ship_values_set(&d.runs[0]),
	    ship_values_set(&d.runs[1]));
	assert_int_equal(ship_values_set(&d.runs[1]), 0);
	assert_int_equal(ship_values_set(&d.runs[0]), 15);
	snprintf(dir, sizeof dir, "%s.ship", dbpath);
	assert_int_equal(mkdir(dir, 0700), 0);
	md = docs_file(&d, dir, "report.md");
	p = strstr(md, "### Runs not extrapolated to full scale");
	assert_non_null(p);
	assert_non_null(strstr(p, want));
	assert_true(strstr(p, "## Repeat runs") > strstr(p, want));
	free(md);
	csv = docs_file(&d, dir, "comparison.csv");
	assert_non_null(p = strchr(csv, '\n'));
	*p = '\0';
	assert_string_equal(p - strlen(",wetted_length_m,ship_why,u_r_over_w_pred_speed"),
	    ",wetted_length_m,ship_why,u_r_over_w_pred_speed");
	{
		/* run 1: extrapolated, nothing to say (ship_why the next-to-last field) */
		char *row = p + 1, *eol = strchr(row, '\n'), *last;
		assert_non_null(eol);
		*eol = '\0';
		assert_non_null(last = strrchr(row, ','));
		assert_true(last > row && last[-1] == ',');
		p = eol;
	}
	assert_non_null(p = strstr(p + 1, want));
	assert_true(p[strlen(want)] == ',' || p[strlen(want)] == '"');
	{
		/*
		 * On run 2's row the 11 full-scale columns (ship_speed_mps to
		 * c_ts, fields 18-28 of the header) are empty, README's "not
		 * computed", as they were when the values were zeros; the 17
		 * fields before them hold no comma.
		 */
		char *q = p;
		int n = 0;
		while (q > csv && q[-1] != '\0' && q[-1] != '\n')
			q--;
		assert_int_equal(strtol(q, NULL, 10), truth[1].run_id);
		for (; n < 17 && (q = strchr(q, ',')) != NULL; n++)
			q++;
		assert_int_equal(n, 17);
		assert_true(strncmp(q, ",,,,,,,,,,,", 11) == 0 && q[11] != ',');
	}
	free(csv);
	rm_tree(dir);
	/*
	 * The full-scale figures draw run 1 alone: run 2 has no ship values.
	 * Until T57 they were the loader's calloc zeros, not NaN, and without
	 * the ship_ok skip run 2 was a point at Fn_vol 0 (R/W 0, and trim its
	 * measured trim); now NaN, either the skip or the finite check drops
	 * it.  The model-scale figures have both runs.  Scripts in order as in
	 * test_negative_r_over_w: resistance, trim, resistance_ship, trim_ship.
	 */
	{
		char *txt = figures_capture(&d, "shipfig", dir, sizeof dir);
		size_t fig, n;
		for (p = txt, fig = 0; (p = strstr(p, "$TEST << EOD\n")) != NULL; fig++) {
			p += strlen("$TEST << EOD\n");
			for (n = 0; strncmp(p, "EOD\n", 4) != 0; n++)
				p = strchr(p, '\n') + 1;
			print_message("figure %zu: %zu test points\n", fig, n);
			assert_int_equal(n, fig < 2 ? 2 : 1);
		}
		assert_int_equal(fig, 4);
		free(txt);
		rm_tree(dir);
	}
	report_data_free(&d);
}

/*
 * A run whose mean speed is not a number (readings of 1e306 km/h a volt
 * through a damaged record: each reading is finite, their sum overflows)
 * measures nothing and is left out, saying which channel and why, in
 * report.md's Runs left out and runs.csv's why, as a channel with
 * non-finite readings is.  Before, the run stayed usable with a mean of
 * inf: runs.csv had usable 1, an empty why and empty speed, Fn_vol and
 * R/W; the figures dropped it without a word; only the full-scale
 * section said why (earlier still, blaming "mass, length, water or drag"
 * of a vehicle that has all four).
 */
static void
test_speed_overflow_left_out(void **state)
{
	static const struct run_spec rs[] = {
		PLAIN(2.1), { 2.1, 3, { { "speed", "km/h", 3.6e306, 1e306, 0 }, CH_DRAG, CH_TRIM },
		    NAN, 0 },
	};
	/* 1e306 km/h a volt: 7.56 V read as 7.6e306 km/h, 400 of them overflow a sum */
	static const char kmh[] = "[calibration]\nformat = 1\nid = sp-kmh\n"
	    "instrument = sp-kmh\nquantity = speed\nunit = km/h\ninput = volts\n"
	    "date = 2026-12-12\n\n[model]\nkind = polynomial\norder = 1\ncoef = 0, 1e306\n"
	    "cov0 = 0, 0\ncov1 = 0, 0\ndof = 10\nresidual_sd = 0\nmax_error = 0\n"
	    "hysteresis = 0\nu_b = 0\nu_k2 = 0\nrange_lo = -1e307\n"
	    "range_hi = 1e307\ninput_lo = -10\ninput_hi = 10\n";
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	struct db *db;
	char dir[300], row[40], *md, *csv, *p;
	const char *want = "their sum overflows";

	(void)state;
	cal_override[0][0] = "sp-kmh";
	cal_override[0][1] = kmh;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	cal_override[0][0] = NULL;
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(db_window_set_operator(db, truth[1].run_id, 3.0, 5.0, &e), 0);
	db_close(db);
	d = build_ok(0);
	print_message("run 2: usable %d (%s) V %g ship_ok %d why '%s'\n", d.runs[1].usable,
	    d.runs[1].why, d.runs[1].speed_mps, d.runs[1].ship_ok, d.runs[1].ship_why);
	assert_true(d.runs[0].usable && d.runs[0].ship_ok);
	assert_false(d.runs[1].usable);
	assert_non_null(strstr(d.runs[1].why, "no statistics"));
	assert_non_null(strstr(d.runs[1].why, want));
	/* never extrapolated: its ship values NaN, as test_ship_why's refused run (T57) */
	assert_false(d.runs[1].ship_ok);
	assert_int_equal(ship_values_set(&d.runs[1]), 0);
	snprintf(dir, sizeof dir, "%s.ship", dbpath);
	assert_int_equal(mkdir(dir, 0700), 0);
	md = docs_file(&d, dir, "report.md");
	p = strstr(md, "### Runs left out");
	assert_non_null(p);
	assert_non_null(strstr(p, want));
	free(md);
	csv = docs_file(&d, dir, "runs.csv");
	p = strstr(csv, want);
	assert_non_null(p);
	/* on run 2's row, its usable 0 just before the why */
	while (p > csv && p[-1] != '\n')
		p--;
	snprintf(row, sizeof row, "%lld,2,", (long long)truth[1].run_id);
	assert_true(strncmp(p, row, strlen(row)) == 0);
	assert_non_null(strstr(p, ",0,channel speed0: no statistics"));
	free(csv);
	rm_tree(dir);
	report_data_free(&d);
}

/*
 * review S9: zero_u_a listed the zero record's channels once per zeroed
 * channel (nch listings of nch rows for every run).  Two drag channels are
 * zeroed by the record here, in each of two runs: the zero record's channel
 * list is read once per run (2), not once per zeroed channel (4), counted
 * on the connection's statement trace; the u_zero of both drags is there.
 */
struct list_count {
	char want[96];
	int n;
};

static int
count_zero_listing(unsigned type, void *ctx, void *stmt, void *unused)
{
	struct list_count *lc = ctx;
	char *sql;

	(void)unused;
	if (type != SQLITE_TRACE_STMT)
		return 0;
	sql = sqlite3_expanded_sql(stmt);
	if (sql != NULL && strstr(sql, lc->want) != NULL)
		lc->n++;
	sqlite3_free(sql);
	return 0;
}

static void
test_zero_listed_once(void **state)
{
	static const struct run_spec rs[] = {
		{ 0.0, 4, { CH_SPEED, CH_DRAG, CH_DRAG, CH_TRIM }, NAN, 1 },
		{ 1.5, 4, { CH_SPEED, CH_DRAG, CH_DRAG, CH_TRIM }, NAN, 0 },
		{ 2.7, 4, { CH_SPEED, CH_DRAG, CH_DRAG, CH_TRIM }, NAN, 0 },
	};
	struct run_truth truth[3];
	struct list_count lc;
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	struct db *db;
	size_t k;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 3, truth);
	memset(&lc, 0, sizeof lc);
	snprintf(lc.want, sizeof lc.want, "FROM channels WHERE run_id = %lld ORDER BY idx",
	    (long long)truth[0].run_id);
	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	assert_int_equal(sqlite3_trace_v2(db_sqlite(db), SQLITE_TRACE_STMT, count_zero_listing,
	    &lc), SQLITE_OK);
	report_opts_default(&o);
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	sqlite3_trace_v2(db_sqlite(db), 0, NULL, NULL);
	db_close(db);
	print_message("zero record's channels listed %d times for 2 runs\n", lc.n);
	assert_int_equal(lc.n, 2);
	for (k = 0; k < 2; k++) {
		assert_true(d.runs[k].usable);
		assert_true(d.runs[k].chan[1].u_zero > 0 && d.runs[k].chan[2].u_zero > 0);
	}
	report_data_free(&d);
}

/*
 * One channel's rows in a captured time-history script, from at (the
 * block's header): $Cc's "t v iso" rows, a blank line starting a new
 * line; or the old $H's columns 2c+1, 2c+2, a NaN row a break (as gnuplot
 * 5.4 reads it, no iso).  seg[k] numbers row k's line, iso[k] its flag.
 */
static size_t
history_rows(const char *at, int c, double *t, double *v, int *iso, int *seg, size_t cap)
{
	const char *q = strchr(at, '\n') + 1;
	size_t n = 0;
	int s = 0, brk = 0, old = strncmp(at, "$H", 2) == 0;

	for (; strncmp(q, "EOD\n", 4) != 0; q = strchr(q, '\n') + 1) {
		double col[6];
		int fl = 0;

		if (*q == '\n') {
			brk = 1;
			continue;
		}
		if (old) {
			assert_int_equal(sscanf(q, "%lf %lf %lf %lf %lf %lf", &col[0], &col[1], &col[2],
			    &col[3], &col[4], &col[5]), 6);
			if (isnan(col[2 * c + 1])) {
				brk = 1;
				continue;
			}
			t[n] = col[2 * c];
			v[n] = col[2 * c + 1];
		} else
			assert_int_equal(sscanf(q, "%lf %lf %d", &t[n], &v[n], &fl), 3);
		if (brk && n > 0)
			s++;
		brk = 0;
		iso[n] = fl;
		seg[n] = s;
		assert_true(++n < cap);
	}
	return n;
}

/*
 * Gaps in a time history (report_figures_write's data, as captured): the
 * drag of run 1 (60,000 scans at 200 Hz, decimated to 1,499 buckets of 40
 * scans) has no number in scans 20,000-20,009 (a stretch inside bucket
 * 499, scans 19,973-20,012) and 30,000-30,499 but for scan 30,250; run 2
 * (1,000 scans, every sample a point) has none in 400-499 but for 450, and
 * its trim has no number at all.  Each channel's line must break at each
 * stretch and nowhere else: within one line no sample with no number lies
 * between two rows' scans (the bucket's extremes, 19,973 and 20,012 of a
 * rising sine, were joined across the stretch), and the drags have 4 and
 * 3 lines.  The numbers alone (30,250 and 450) must be rows marked iso,
 * which the script plots with points: `with lines` drew nothing of them
 * (a line of one point, or of the same point twice).  The all-NaN trim
 * gets a labelled frame, where gnuplot refused the script ("all points y
 * value undefined").
 */
static void
test_history_gaps(void **state)
{
	enum { N1 = 60000, N2 = 1000 };
	static double speed[N1], drag[N1], trim[N2];
	static double t[REPORT_HIST_MAX + 10], v[REPORT_HIST_MAX + 10];
	static int iso[REPORT_HIST_MAX + 10], seg[REPORT_HIST_MAX + 10];
	static const size_t want_lines[2] = { 4, 3 }, alone[2] = { 30250, 450 };
	const double dt_s = 1.0 / RATE_HZ;
	struct report_data d;
	char dir[340], cmd[400], *txt, *p;
	size_t r, k, n, i, n_runs = 2;

	(void)state;
	memset(&d, 0, sizeof d);
	d.n_runs = n_runs;
	d.runs = calloc(n_runs, sizeof *d.runs);
	assert_non_null(d.runs);
	for (i = 0; i < N1; i++) {
		speed[i] = 1.0 + 1e-5 * (double)i;
		drag[i] = 2.0 + sin(0.01 * (double)i);
	}
	for (i = 20000; i < 20010; i++)
		drag[i] = NAN;
	for (i = 30000; i < 30500; i++)
		drag[i] = i == 30250 ? 2.5 : NAN;
	assert_int_equal(report_series_decimate(&d.runs[0].hist, speed, drag, NULL, N1, 0, dt_s), 0);
	for (i = 0; i < N2; i++) {
		drag[i] = 2.0 + sin(0.01 * (double)i);
		trim[i] = NAN;
	}
	for (i = 400; i < 500; i++)
		drag[i] = i == 450 ? 2.5 : NAN;
	assert_int_equal(report_series_decimate(&d.runs[1].hist, speed, drag, trim, N2, 0, dt_s), 0);
	for (r = 0; r < n_runs; r++) {
		d.runs[r].seq = (int)r + 1;
		d.runs[r].run_id = (long)r + 1;
		d.runs[r].t1_s = d.runs[r].t2_s = NAN;
	}
	txt = figures_capture(&d, "gaps", dir, sizeof dir);
	p = txt;
	for (r = 0; r < n_runs; r++) {
		const double *x = r == 0 ? NULL : drag;	/* run 1's drag: rebuilt below */
		size_t nx = r == 0 ? N1 : N2, lines;
		int found = 0;
		char *c1 = strstr(p, "$C1 << EOD\n"), *h = strstr(p, "$H << EOD\n"), *end, *pts;

		assert_true(c1 != NULL || h != NULL);
		p = c1 ? c1 : h;
		n = history_rows(p, 1, t, v, iso, seg, sizeof t / sizeof t[0]);
		if (r == 0) {
			static double x1[N1];
			for (i = 0; i < N1; i++)
				x1[i] = (i >= 20000 && i < 20010) || (i >= 30000 && i < 30500 && i != 30250) ?
				    NAN : i == 30250 ? 2.5 : 2.0 + sin(0.01 * (double)i);
			x = x1;
		}
		for (k = 0; k < n; k++) {
			size_t s_k = (size_t)lround(t[k] / dt_s);
			assert_true(s_k < nx && isfinite(x[s_k]));
			if (k > 0 && seg[k] == seg[k - 1]) {
				size_t s0 = (size_t)lround(t[k - 1] / dt_s);
				for (i = s0 + 1; i < s_k; i++)
					if (isnan(x[i]))
						fail_msg("run %zu: a line from scan %zu to %zu across scan %zu, "
						    "which has no number", r + 1, s0, s_k, i);
			}
			if (s_k == alone[r]) {
				found = 1;
				if (!iso[k] || (k > 0 && seg[k - 1] == seg[k]) ||
				    (k + 1 < n && seg[k + 1] == seg[k]))
					fail_msg("run %zu: scan %zu, a number alone, is not a point by itself "
					    "(iso %d)", r + 1, alone[r], iso[k]);
			} else
				assert_int_equal(iso[k], 0);
		}
		assert_true(found);
		lines = n ? (size_t)seg[n - 1] + 1 : 0;
		print_message("run %zu: %zu drag rows in %zu lines\n", r + 1, n, lines);
		assert_int_equal(lines, want_lines[r]);
		end = strstr(p, "unset multiplot");
		assert_non_null(end);
		pts = strstr(p, "$C1 using 1:($3 > 0 ? $2 : NaN) with points");
		if (pts == NULL || pts > end)
			fail_msg("run %zu: the drag's numbers alone are not plotted as points", r + 1);
		if (r == 1) {	/* the all-NaN trim */
			pts = strstr(p, "no sample of this channel has a number");
			assert_true(pts != NULL && pts < end);
		}
		p = end;
	}
	free(txt);
	report_data_free(&d);
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

/*
 * d as the time-history tests want it: one run (seq 1, id 1, no steady
 * window) whose history is speed and drag, n scans dt_s apart.  The
 * caller frees it (report_data_free).
 */
static void
one_run_history(struct report_data *d, const double *speed, const double *drag, size_t n,
    double dt_s)
{
	memset(d, 0, sizeof(*d));
	d->n_runs = 1;
	d->runs = calloc(d->n_runs, sizeof *d->runs);
	assert_non_null(d->runs);
	assert_int_equal(report_series_decimate(&d->runs[0].hist, speed, drag, NULL, n, 0, dt_s), 0);
	d->runs[0].seq = 1;
	d->runs[0].run_id = 1;
	d->runs[0].t1_s = d->runs[0].t2_s = NAN;
}

/*
 * The gnuplot scripts of one_run_history's run of speed and drag, n scans
 * at RATE_HZ, captured into dir (figures_capture, SUFFIX): what the time
 * history tests read.  The caller frees the text and removes dir.
 */
static char *
history_script(const double *speed, const double *drag, size_t n, const char *suffix, char *dir,
    size_t dir_len)
{
	struct report_data d;
	char *txt;

	one_run_history(&d, speed, drag, n, 1.0 / RATE_HZ);
	txt = figures_capture(&d, suffix, dir, dir_len);
	report_data_free(&d);
	return txt;
}

/*
 * A number alone at a time history's first or last scan is drawn inside
 * the frame: run 1's drag (1,000 scans at 200 Hz, t 0 to 4.995 s) has a
 * number only at scans 0 and 999 and in 400-599, so gnuplot's x autoscale
 * ended its axis at those two points (t = 0 is a tic), each sat on the
 * frame half hidden.  The script must set one x range before the first
 * plot that holds every row of every channel with a margin each side of
 * at least 1 % of the span (about 9 px of the 960 px figure, more than a
 * point's radius at ps 0.5) and at most 5 % (the figure keeps its scale);
 * the two ends must be points by themselves (iso).
 */
static void
test_history_ends_inside(void **state)
{
	enum { N = 1000 };
	static double speed[N], drag[N];
	static double t[REPORT_HIST_MAX + 10], v[REPORT_HIST_MAX + 10];
	static int iso[REPORT_HIST_MAX + 10], seg[REPORT_HIST_MAX + 10];
	const double dt_s = 1.0 / RATE_HZ, span = (N - 1) * dt_s;
	char dir[340], *txt, *h, *xr, *pl;
	double lo, hi;
	size_t i, n;

	(void)state;
	for (i = 0; i < N; i++) {
		speed[i] = 1.0 + 1e-3 * (double)i;
		drag[i] = i == 0 || i == N - 1 || (i >= 400 && i < 600) ? 2.0 + 1e-3 * (double)i : NAN;
	}
	txt = history_script(speed, drag, N, "ends", dir, sizeof dir);
	/* the run's script: after the comparison figures', from its speed's block */
	h = strstr(txt, "$C0 << EOD\n");
	assert_non_null(h);
	xr = strstr(h, "\nset xrange [");
	pl = strstr(h, "\nplot ");
	if (xr == NULL || pl == NULL || xr > pl)
		fail_msg("run 1's time history sets no x range before its first plot");
	assert_int_equal(sscanf(xr, "\nset xrange [%lf:%lf]", &lo, &hi), 2);
	print_message("run 1: t 0 to %.4g s, x range [%.6g:%.6g], margins %.4g and %.4g of the span\n",
	    span, lo, hi, (0 - lo) / span, (hi - span) / span);
	assert_true(lo <= 0 - 0.01 * span && lo >= 0 - 0.05 * span);
	assert_true(hi >= span + 0.01 * span && hi <= span + 0.05 * span);
	/* README report: "2 % of that span beside each end", to NUM_FMT's 9 digits */
	assert_true(fabs(lo - (0 - 0.02 * span)) <= 1e-8 * span);
	assert_true(fabs(hi - (span + 0.02 * span)) <= 1e-8 * span);
	n = history_rows(strstr(h, "$C1 << EOD\n"), 1, t, v, iso, seg, sizeof t / sizeof t[0]);
	assert_true(n >= 3);
	assert_true(t[0] == 0 && iso[0] && fabs(t[n - 1] - span) < 1e-9 && iso[n - 1]);
	for (i = 0; i < n; i++)
		assert_true(t[i] > lo && t[i] < hi);
	free(txt);
	rm_tree(dir);
}

/*
 * A number alone that is also a panel's least or greatest is drawn inside
 * the frame, as test_history_ends_inside has it for t: run 1's drag (1,000
 * scans at 200 Hz) has numbers at scan 100 alone (5 N, its greatest), at
 * 800 alone (-1 N, its least) and in 400-599 (2.4 to 2.6 N), so gnuplot's
 * y autoscale ended the axis at 5 and -1 (tics both), and each point sat
 * on the top or bottom frame.  Each panel must set its own y range before
 * its plot, holding every row of its channel with a margin each side of 1
 * to 5 % of the channel's spread (the t axis's 2 % are 1 to 5 % there);
 * the two extremes must be points by themselves (iso).  The speed (1 to
 * 1.999 m/s, a line) gets its range the same way.
 */
static void
test_history_y_inside(void **state)
{
	enum { N = 1000 };
	static double speed[N], drag[N];
	static double t[REPORT_HIST_MAX + 10], v[REPORT_HIST_MAX + 10];
	static int iso[REPORT_HIST_MAX + 10], seg[REPORT_HIST_MAX + 10];
	char dir[340], *txt, *h, *pl[2], *yr;
	double lo, hi, vmin, vmax;
	size_t i, n;
	int c;

	(void)state;
	for (i = 0; i < N; i++) {
		speed[i] = 1.0 + 1e-3 * (double)i;
		drag[i] = i == 100 ? 5.0 : i == 800 ? -1.0 :
		    i >= 400 && i < 600 ? 2.0 + 1e-3 * (double)i : NAN;
	}
	txt = history_script(speed, drag, N, "yends", dir, sizeof dir);
	h = strstr(txt, "$C0 << EOD\n");
	assert_non_null(h);
	pl[0] = strstr(h, "\nplot $C0 ");
	assert_non_null(pl[0]);
	pl[1] = strstr(pl[0] + 1, "\nplot $C1 ");
	assert_non_null(pl[1]);
	for (c = 0; c < 2; c++) {
		/* panel c's own range: after the panel before it, before its plot */
		yr = strstr(c == 0 ? h : pl[0] + 1, "\nset yrange [");
		if (yr == NULL || yr > pl[c])
			fail_msg("run 1's panel %d sets no y range before its plot", c);
		assert_int_equal(sscanf(yr, "\nset yrange [%lf:%lf]", &lo, &hi), 2);
		n = history_rows(strstr(h, c == 0 ? "$C0 << EOD\n" : "$C1 << EOD\n"), c, t, v, iso,
		    seg, sizeof t / sizeof t[0]);
		vmin = INFINITY;
		vmax = -INFINITY;
		for (i = 0; i < n; i++) {
			vmin = fmin(vmin, v[i]);
			vmax = fmax(vmax, v[i]);
		}
		print_message("run 1 panel %d: values %.6g to %.6g, y range [%.6g:%.6g], margins "
		    "%.4g and %.4g of the spread\n", c, vmin, vmax, lo, hi,
		    (vmin - lo) / (vmax - vmin), (hi - vmax) / (vmax - vmin));
		assert_true(vmax > vmin);
		assert_true(lo <= vmin - 0.01 * (vmax - vmin) && lo >= vmin - 0.05 * (vmax - vmin));
		assert_true(hi >= vmax + 0.01 * (vmax - vmin) && hi <= vmax + 0.05 * (vmax - vmin));
		/* README report: "2 % of that spread beside each", to 9 digits */
		assert_true(fabs(lo - (vmin - 0.02 * (vmax - vmin))) <= 1e-8 * fabs(vmax - vmin));
		assert_true(fabs(hi - (vmax + 0.02 * (vmax - vmin))) <= 1e-8 * fabs(vmax - vmin));
		for (i = 0; i < n; i++)
			assert_true(v[i] > lo && v[i] < hi);
		if (c == 1) {
			assert_true(vmin == -1.0 && vmax == 5.0);
			for (i = 0; i < n; i++)
				if (v[i] == vmin || v[i] == vmax)
					assert_true(iso[i]);
		}
	}
	free(txt);
	rm_tree(dir);
}

/*
 * A panel whose numbers differ only past the 9 digits the script prints
 * them with (a speed of 2 m/s and the next double above it, as a value
 * computed from others can come out) has a spread in doubles but none in
 * the script: the y range set from it read [2:2], and gnuplot refused the
 * figure ("Can't plot with an empty y range!", exit 1), so the whole
 * report failed where autoscale (a channel of one value, as the script
 * shows it) draws it.  figures_capture runs the real gnuplot: it must
 * succeed, and every range the script sets must have finite ends, the
 * lower below the upper as printed.
 */
static void
test_history_y_printed_apart(void **state)
{
	enum { N = 400 };
	static double speed[N], drag[N];
	char dir[340], *txt, *at;
	double lo, hi;
	size_t i;
	int nr = 0;

	(void)state;
	for (i = 0; i < N; i++) {
		speed[i] = i % 2 ? nextafter(2.0, 3.0) : 2.0;
		drag[i] = 1.0 + 1e-3 * (double)i;
	}
	txt = history_script(speed, drag, N, "yprinted", dir, sizeof dir);
	for (at = txt; (at = strstr(at, "set yrange [")) != NULL; at++) {
		if (sscanf(at, "set yrange [%lf:%lf]", &lo, &hi) != 2) {
			/* the comparison figures' floor, [lo:*]: an open end */
			assert_non_null(strstr(at, ":*]"));
			continue;
		}
		if (!(isfinite(lo) && isfinite(hi) && lo < hi))
			fail_msg("y range [%.17g:%.17g] as printed", lo, hi);
		nr++;
	}
	/* the drag's own range is still set: the check above saw one at least */
	assert_true(nr >= 1);
	free(txt);
	rm_tree(dir);
}

/*
 * A channel of one value (the speed of a run the carriage never left
 * rest in, a drag that reads one count throughout) had no y range set:
 * gnuplot widened the empty range itself and said so, "Warning: empty y
 * range [0:0], adjusting to [-1:1]", which tank report passed on to the
 * user for every such run.  The script must set a range about the value,
 * widened as gnuplot widens an empty one (1 absolute about 0, 1 % of the
 * value otherwise: gnuplot's FIXUP_RANGE__WIDEN_ZERO_ABS and _NONZERO_REL,
 * axis.c), and gnuplot must say nothing.
 */
static void
test_history_one_value_quiet(void **state)
{
	enum { N = 400 };
	static double speed[N], drag[N];
	char dir[340], path[400], *txt, *err;
	struct util_err e;
	size_t i;

	(void)state;
	for (i = 0; i < N; i++) {
		speed[i] = 0.0;
		drag[i] = 1.5;
	}
	txt = history_script(speed, drag, N, "onevalue", dir, sizeof dir);
	assert_non_null(strstr(txt, "set yrange [-1:1]"));
	assert_non_null(strstr(txt, "set yrange [1.485:1.515]"));
	snprintf(path, sizeof path, "%s/gnuplot.err", dir);
	err = util_read_file(path, NULL, &e);
	assert_non_null(err);
	if (err[0])
		fail_msg("gnuplot said: %s", err);
	free(err);
	free(txt);
	rm_tree(dir);
}

static int
setup(void **state)
{
	(void)state;
	snprintf(dbpath, sizeof dbpath, "/tmp/test_report_checks.%ld.db", (long)getpid());
	return 0;
}

/*
 * After every case, passed or failed: the database and every directory a
 * case made beside it (DBPATH.SUFFIX).  The cases remove their own at
 * their end, which a failed assertion jumps past, so each failure left its
 * directory in /tmp.
 */
static int
teardown(void **state)
{
	char p[340], cmd[400];
	glob_t g;
	size_t i;
	int rc = 0;

	(void)state;
	memset(&g, 0, sizeof g);
	test_db_files_remove(dbpath);
	snprintf(p, sizeof p, "%s.*", dbpath);
	if (glob(p, 0, NULL, &g) == 0) {
		for (i = 0; i < g.gl_pathc; i++) {
			/* Our own paths (pid-named), no user text in this command. */
			snprintf(cmd, sizeof cmd, "rm -rf '%s'", g.gl_pathv[i]);
			if (system(cmd) != 0)
				rc = -1;
		}
	}
	globfree(&g);
	return rc;
}

/*
 * Out of memory in any copy the build makes of a stored text (the
 * session's tank, model, operator, note, times, the database path, the
 * vehicle label, the method, each run's note) fails the build with "out
 * of memory", never a report with a NULL printed through %s (the method
 * line stored with each comparison was one).  A copy a run's loading
 * makes (its calibration record) leaves that run out with the reason
 * "out of memory", as any failure to load a run does (section report).
 * Each strdup of a build is failed in turn, from the first until one
 * build makes no more calls than the failure's place: that build must
 * succeed.  At least the 9 header texts and the 2 runs' notes fail the
 * build.
 */
static void
test_strdup_failure_refused(void **state)
{
	static const struct run_spec rs[] = { PLAIN(1.5), PLAIN(2.1) };
	struct run_truth truth[2];
	struct report_data d;
	struct util_err e;
	int n, rc, failed = 0;

	(void)state;
	make_db("fresh", 15.0, 15.28, NULL, rs, 2, truth);
	for (n = 1;; n++) {
		strdup_calls = 0;
		strdup_fail_at = n;
		d = build(0, &e, &rc);
		strdup_fail_at = 0;
		if (strdup_calls < n) {	/* the build made fewer copies: none failed */
			assert_int_equal(rc, 0);
			report_data_free(&d);
			break;
		}
		if (rc == 0) {
			/* a copy a run's loading makes (its calibration record): that run left out, saying so */
			size_t i, n_said = 0;

			for (i = 0; i < d.n_runs; i++)
				n_said += !d.runs[i].usable && strstr(d.runs[i].why, "out of memory") != NULL;
			if (n_said != 1)
				fail_msg("strdup %d of the build failed; the build went on with %zu runs "
				    "left out for it", n, n_said);
			report_data_free(&d);
		} else if (strstr(e.msg, "out of memory") == NULL)
			fail_msg("strdup %d of the build failed: %s", n, e.msg);
		else
			failed++;
	}
	assert_true(failed >= 11);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_roughness_same_both_sides),
		cmocka_unit_test(test_extrapolation_friction_line),
		cmocka_unit_test(test_clipped_drag_left_out),
		cmocka_unit_test(test_clipped_low_and_thermometer),
		cmocka_unit_test(test_channels_first_and_common_part),
		cmocka_unit_test(test_operator_window_edges),
		cmocka_unit_test(test_prediction_session_water),
		cmocka_unit_test(test_events_order_and_cap),
		cmocka_unit_test(test_stored_is_shown),
		cmocka_unit_test(test_left_out_result_removed),
		cmocka_unit_test(test_scale_warning_threshold),
		cmocka_unit_test(test_units_checked),
		cmocka_unit_test(test_units_u_b_stored),
		cmocka_unit_test(test_u_r_over_w_own_g),
		cmocka_unit_test(test_trim_rad_labels),
		cmocka_unit_test(test_heave_mm_shown_in_m),
		cmocka_unit_test(test_stale_comparison_removed),
		cmocka_unit_test(test_group_spread_unknown),
		cmocka_unit_test(test_scale_printed_as_used),
		cmocka_unit_test(test_water_out_of_table),
		cmocka_unit_test(test_zero_record_u_a),
		cmocka_unit_test(test_zero_record_u_a_kgf),
		cmocka_unit_test(test_u_at_reading),
		cmocka_unit_test(test_planing_running_surface),
		cmocka_unit_test(test_negative_r_over_w),
		cmocka_unit_test(test_figure_key_outside),
		cmocka_unit_test(test_figure_airborne_marked),
		cmocka_unit_test(test_speed_sensitivity),
		cmocka_unit_test(test_speed_sensitivity_takeoff),
		cmocka_unit_test(test_history_keeps_spike),
		cmocka_unit_test(test_history_decimate_own_times),
		cmocka_unit_test(test_history_gaps),
		cmocka_unit_test(test_history_ends_inside),
		cmocka_unit_test(test_history_y_inside),
		cmocka_unit_test(test_history_y_printed_apart),
		cmocka_unit_test(test_history_one_value_quiet),
		cmocka_unit_test(test_provenance),
		cmocka_unit_test(test_single_group_and_water_label),
		cmocka_unit_test(test_zero_listed_once),
		cmocka_unit_test(test_thermometer_units),
		cmocka_unit_test(test_ship_why),
		cmocka_unit_test(test_speed_overflow_left_out),
		cmocka_unit_test(test_strdup_failure_refused),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
