/*
 * test_report_session.c - the whole reduction of a stored session, end to
 * end through the database, the calibration chain and the model.
 *
 * The session is made here through the db API (tests/data/ may also hold
 * one recorded by tankd's sim source; t_report.sh uses it when present):
 * seven runs at six speeds of the seed's model in fresh water at 15 C,
 * each a carriage profile at 2 m/s^2 with a steady part, whose drag and
 * trim are the model-scale prediction at that speed (so the truth is
 * known), behind a 0.15 s first-order lag, with AR(1) noise on drag, white
 * noise on speed and trim, a 0.5 N preload on the load cell removed by
 * the run's zero, turned into volts by inverting the demo's own
 * calibration records (calib/ *.cal) and into 16-bit counts by the linear
 * converter of a +-10 V range; one run where the carriage never moved.
 *
 * Checked: each reduced mean against its truth within stated multiples of
 * its own U (and the quantisation), R/W and trim against the prediction
 * at the measured speed, the repeat group, the unusable run's reason, an
 * operator's window kept over a new reduction, the stored rows equal to
 * what was computed.
 *
 * With --make-db PATH [--no-vehicle] the program only writes the session
 * (for t_report.sh; without the vehicle text stored in it) and exits.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/util.h"
#include "db/db.h"
#include "tests/lib_channel.h"
#include "tests/lib_dbfile.h"
#include "db/db_reduce.h"
#include "model/predict.h"
#include "model/water.h"
#include "report/report.h"
#include "report/session.h"

#define VEHICLE "model/vehicles/aamv.ini"
#define RATE_HZ 200.0
#define DEG (180.0 / 3.14159265358979323846)

struct truth {
	double v_mps, drag_n, trim_deg;
	int usable;
};

static const double speeds[] = { 0.9, 1.5, 2.1, 2.1, 2.7, 3.3, 0.0 };
#define NRUNS (sizeof speeds / sizeof speeds[0])
static struct truth truth[NRUNS];
static int64_t run_ids[NRUNS];

static const char *const notes[] = {
	"system(\"touch /tmp/towtank_pwned_session\")",
	"`touch /tmp/towtank_pwned_session` <img src=x onerror=alert(1)>",
	"repeat 'a' \"quoted\"",
	"repeat 'b' $(touch /tmp/towtank_pwned_session)",
	"plain",
	"fast; '; system('touch /tmp/towtank_pwned_session'); '",
	"carriage failed to start",
};

static struct calib *
load_cal(const char *id)
{
	struct util_err e;
	struct calib *c = calib_find("calib", id, &e);

	if (c == NULL) {
		fprintf(stderr, "cannot load calib/%s.cal: %s\n", id, e.msg);
		exit(1);
	}
	return c;
}

static uint32_t
to_counts(const struct calib *cal, const struct calib_conv *conv, double value)
{
	double volts;

	if (calib_invert(cal, value, &volts) != 0) {
		fprintf(stderr, "value %g outside calibration %s\n", value, calib_id(cal));
		exit(1);
	}
	return calib_conv_from_volts(conv, volts);
}

static void
die_err(const char *what, const struct util_err *e)
{
	fprintf(stderr, "%s: %s\n", what, e->msg);
	exit(1);
}

/*
 * Run 5's water thermometer: a 0.5 V/C transmitter (0-40 C on 0-20 V)
 * checked in a stirred bath against a reference thermometer, its record
 * fitted here by the code tank calib fit runs, stored with the session
 * as tankd stores a channel's record.  (It was read with no record, its
 * volts taken 1:1 as degrees because the row said C; the report now
 * leaves such a run out.)  The inputs stray 1-2 mV (2-4 mC) from the
 * nominal line.
 */
#define THERMO_ID "tw40-2026-12-12"
static const char thermo_points[] =
    "# instrument = tw40\n# quantity = temperature\n# unit = C\n# input = volts\n"
    "# date = 2026-12-12\n# operator = test_report_session\n"
    "# note = stirred bath against a reference thermometer\n"
    "applied,input,direction\n"
    "0,0.0012,up\n10,5.0008,up\n20,9.9991,up\n30,15.0013,up\n40,19.9989,up\n";

static struct calib *
thermo_cal_store(struct db *db)
{
	struct calib_fit_opts o = { 1, 0, 0 };
	struct calib_points pts;
	struct calib_fit fit;
	struct db_calibration dc;
	struct util_err e;
	struct calib *cal = NULL;
	char *text = NULL;

	util_err_clear(&e);
	if (calib_points_parse(&pts, thermo_points, "thermo_points", &e) != 0 ||
	    calib_fit_points(&pts, &o, &fit, &e) != 0)
		die_err("thermometer fit", &e);
	if ((text = calib_record_format(THERMO_ID, &pts, &fit, NULL)) == NULL ||
	    (cal = calib_parse(text, THERMO_ID, &e)) == NULL)
		die_err("thermometer record", &e);
	memset(&dc, 0, sizeof dc);
	snprintf(dc.id, sizeof dc.id, "%s", THERMO_ID);
	snprintf(dc.instrument, sizeof dc.instrument, "%s", calib_instrument(cal));
	snprintf(dc.quantity, sizeof dc.quantity, "%s", calib_quantity(cal));
	snprintf(dc.unit, sizeof dc.unit, "%s", calib_unit(cal));
	snprintf(dc.created_utc, sizeof dc.created_utc, "%s", calib_date(cal));
	if (db_calibration_put(db, &dc, text, &e) != 0)
		die_err("thermometer calibration", &e);
	free(text);
	calib_points_free(&pts);
	return cal;
}

/* Write the session; fills truth[] and run_ids[]. */
static void
make_session(const char *path, int store_vehicle)
{
	static const char *const cal_ids[3] = {
		"speed6-2026-12-12", "lc50n-2026-12-12", "incl15-2026-12-12",
	};
	static const char *const qty[3] = { "speed", "drag", "trim" };
	static const char *const unit[3] = { "m/s", "N", "deg" };
	struct util_err e;
	struct db *db;
	struct db_session s;
	struct calib *cal[3], *tcal;
	struct calib_conv conv;
	struct vehicle *veh;
	struct predict_opts po;
	struct predict_point pp;
	struct water_props wp;
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	int64_t sid;
	char *vtext;
	size_t k, i, c;

	util_err_clear(&e);
	unlink(path);
	if (db_open(path, DB_OPEN_CREATE, 0, &db, &e) != 0)
		die_err(path, &e);
	if ((veh = vehicle_load(VEHICLE, &e)) == NULL)
		die_err(VEHICLE, &e);
	if ((vtext = util_read_file(VEHICLE, NULL, &e)) == NULL)
		die_err(VEHICLE, &e);
	memset(&s, 0, sizeof s);
	snprintf(s.tank, sizeof s.tank, "Sharif <b>towing</b> tank");
	snprintf(s.model, sizeof s.model, "AAMV 1/15.28 \"flaps 45\" <script>x</script>");
	snprintf(s.operator_name, sizeof s.operator_name, "`id` $(id)");
	snprintf(s.water_kind, sizeof s.water_kind, "fresh");
	s.water_temperature_c = 15.0;
	s.scale = 15.28;
	snprintf(s.note, sizeof s.note, "calm water; gnuplot system('touch /tmp/towtank_pwned_session')");
	if (db_session_create(db, &s, &sid, &e) != 0 ||
	    (store_vehicle && db_session_set_vehicle(db, sid, vtext, &e) != 0))
		die_err("session", &e);
	free(vtext);
	if (water_props_at(WATER_FRESH, 15.0, &wp) != 0)
		die_err("water", &e);
	for (c = 0; c < 3; c++) {
		struct db_calibration dc;
		cal[c] = load_cal(cal_ids[c]);
		memset(&dc, 0, sizeof dc);
		snprintf(dc.id, sizeof dc.id, "%s", calib_id(cal[c]));
		snprintf(dc.instrument, sizeof dc.instrument, "%s", calib_instrument(cal[c]));
		snprintf(dc.quantity, sizeof dc.quantity, "%s", calib_quantity(cal[c]));
		snprintf(dc.unit, sizeof dc.unit, "%s", calib_unit(cal[c]));
		snprintf(dc.created_utc, sizeof dc.created_utc, "%s", calib_date(cal[c]));
		if (db_calibration_put(db, &dc, calib_text(cal[c]), &e) != 0)
			die_err("calibration", &e);
	}
	tcal = thermo_cal_store(db);
	calib_conv_linear(&conv, -10.0, 10.0, 65535);
	predict_opts_default(&po);
	po.density_kgpm3 = wp.density_kgpm3;
	po.viscosity_m2ps = wp.viscosity_m2ps;
	gsl_rng_set(rng, 2014);
	for (k = 0; k < NRUNS; k++) {
		struct db_run r;
		double V = speeds[k], t_acc = V / 2.0, t_end = 1.0 + 2 * t_acc + 5.0, drag = 0, trim;
		double noise = 0, d_true, tr_true;
		size_t n = (size_t)(t_end * RATE_HZ);
		uint32_t *cnt[4];
		int seq;

		if (V > 0) {
			assert_true(predict_point_at(veh, PREDICT_MODEL, V, &po, &pp) >= 0);
			assert_true(pp.status >= 0);
			d_true = pp.r_over_w * pp.weight_n;
			tr_true = pp.trim_rad * DEG;
		} else {
			d_true = 0;
			tr_true = 0.5;
		}
		truth[k].v_mps = V;
		truth[k].drag_n = d_true;
		truth[k].trim_deg = tr_true;
		truth[k].usable = V > 0;
		memset(&r, 0, sizeof r);
		r.session_id = sid;
		r.nominal_speed_mps = V;
		r.measured_speed_mps = NAN;
		r.wait_s = 300;
		r.scan_period_ns = (int64_t)(1e9 / RATE_HZ);
		snprintf(r.source, sizeof r.source, "test_report_session synthetic");
		snprintf(r.note, sizeof r.note, "%s", notes[k]);
		if (db_run_open(db, &r, &run_ids[k], &seq, &e) != 0)
			die_err("run", &e);
		for (c = 0; c < 3; c++) {
			struct db_channel ch;
			char name[sizeof ch.name];

			snprintf(name, sizeof name, "%s<i>", qty[c]);
			test_board_channel(&ch, run_ids[k], (int)c, name, qty[c], unit[c]);
			snprintf(ch.calib_id, sizeof ch.calib_id, "%s", cal_ids[c]);
			/* The load cell carries a 0.5 N preload at rest, taken off by the
			 * run's zero (through the calibration, value(raw) - value(zero)). */
			ch.zero_volts = NAN;
			if (c == 1 && calib_invert(cal[1], 0.5, &ch.zero_volts) != 0)
				die_err("zero", &e);
			if (db_channel_add(db, &ch, &e) != 0)
				die_err("channel", &e);
			cnt[c] = malloc(n * sizeof **cnt);
			assert_non_null(cnt[c]);
		}
		trim = 0.5;
		for (i = 0; i < n; i++) {
			double t = (double)i / RATE_HZ, v, sv, target_d, target_t;
			if (t < 1.0)
				v = 0;
			else if (t < 1.0 + t_acc)
				v = 2.0 * (t - 1.0);
			else if (t < t_end - t_acc - 0.5)
				v = V;
			else
				v = fmax(0.0, V - 2.0 * (t - (t_end - t_acc - 0.5)));
			/* The model's response follows speed^2 toward the plateau value. */
			target_d = V > 0 ? d_true * (v / V) * (v / V) : 0;
			target_t = V > 0 ? 0.5 + (tr_true - 0.5) * (v / V) : 0.5;
			drag += (target_d - drag) / (0.15 * RATE_HZ);
			trim += (target_t - trim) / (0.15 * RATE_HZ);
			noise = 0.8 * noise + gsl_ran_gaussian(rng, 0.03 * sqrt(1 - 0.64));
			sv = v + gsl_ran_gaussian(rng, 0.004);
			cnt[0][i] = to_counts(cal[0], &conv, fmax(sv, 0.01));
			cnt[1][i] = to_counts(cal[1], &conv, 0.5 + drag + noise);
			cnt[2][i] = to_counts(cal[2], &conv, trim + gsl_ran_gaussian(rng, 0.01));
		}
		/* Run 5 carries its own water thermometer (14 C through its record
		 * on a 0-20 V range): its water must come from it. */
		if (k == 4) {
			struct db_channel ch;
			struct calib_conv tconv;
			test_board_channel(&ch, run_ids[k], 3, "water", "temperature", "C");
			snprintf(ch.calib_id, sizeof ch.calib_id, "%s", THERMO_ID);
			ch.range_min = 0;	/* the thermometer's 0-20 V range */
			ch.range_max = 20;
			if (db_channel_add(db, &ch, &e) != 0)
				die_err("channel", &e);
			calib_conv_linear(&tconv, 0, 20, 65535);
			cnt[3] = malloc(n * sizeof **cnt);
			assert_non_null(cnt[3]);
			for (i = 0; i < n; i++)
				cnt[3][i] = to_counts(tcal, &tconv, 14.0 + gsl_ran_gaussian(rng, 0.01));
		}
		/* Blocks of one second, as tankd commits them. */
		for (c = 0; c < (k == 4 ? 4u : 3u); c++) {
			for (i = 0; i < n; i += (size_t)RATE_HZ) {
				size_t m = n - i < (size_t)RATE_HZ ? n - i : (size_t)RATE_HZ;
				if (db_block_append(db, run_ids[k], (int)c, (int64_t)i, cnt[c] + i, m, &e) != 0)
					die_err("block", &e);
			}
			free(cnt[c]);
		}
		if (db_run_close(db, run_ids[k], DB_RUN_OK, (int64_t)n, V, &e) != 0)
			die_err("close", &e);
		if (k == 1 && db_event_note(db, sid, run_ids[k], "note",
		    "operator: <script>ev()</script> `touch /tmp/towtank_pwned_session`", &e) != 0)
			die_err("event", &e);
	}
	for (c = 0; c < 3; c++)
		calib_free(cal[c]);
	calib_free(tcal);
	vehicle_free(veh);
	gsl_rng_free(rng);
	db_close(db);
}

static char dbpath[256];

static void
test_session_reduction(void **state)
{
	struct util_err e;
	struct db *db;
	struct report_opts o;
	struct report_data d;
	struct db_run_result rr;
	struct db_window w;
	size_t k;

	util_err_clear(&e);
	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	report_opts_default(&o);
	o.store = 1;
	o.want_history = 1;
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	assert_int_equal(d.n_runs, NRUNS);
	assert_int_equal(report_usable_runs(&d), NRUNS - 1);
	assert_true(fabs(d.density_kgpm3 - 999.1026) < 0.01);	/* ITTC 7.5-02-01-03 at 15 C */
	assert_int_equal(d.n_calibs, 4);	/* speed, drag, trim; run 5's thermometer */
	assert_true(d.n_events >= 1);
	for (k = 0; k < NRUNS; k++) {
		const struct report_run *r = &d.runs[k];
		const struct truth *t = &truth[k];
		/* One count of the +-10 V range through each calibration's slope. */
		double q_drag = 20.0 / 65535 * 10.0, q_trim = 20.0 / 65535 * 3.0;
		print_message("run %d: usable %d %s V %.4f (%.2f) drag %.4f+-%.4f (%.4f) trim %.3f+-%.3f "
		    "(%.3f) rw %.4f pred %.4f window %.2f-%.2f\n", r->seq, r->usable, r->why,
		    r->speed_mps, t->v_mps, r->drag_n, 2 * r->u_drag_n, t->drag_n, r->trim_deg,
		    2 * r->u_trim_deg, t->trim_deg, r->nd.r_over_w, r->r_over_w_pred, r->t1_s, r->t2_s);
		assert_int_equal(r->usable, t->usable);
		if (!t->usable) {
			assert_non_null(strstr(r->why, "did not move"));
			continue;
		}
		assert_int_equal(r->run_id, run_ids[k]);
		/* Means within 2 U of the generating values (U already includes the
		 * calibrations' type-B part), plus a quantisation step. */
		assert_true(fabs(r->speed_mps - t->v_mps) <= 4 * r->u_speed_mps + 0.002);
		assert_true(fabs(r->drag_n - t->drag_n) <= 4 * r->u_drag_n + q_drag);
		assert_true(fabs(r->trim_deg - t->trim_deg) <= 4 * r->u_trim_deg + q_trim);
		/* The window lies in the steady part: after the ramp, before the stop. */
		assert_true(r->t1_s >= 1.0 + t->v_mps / 2.0 && r->t2_s <= 1.0 + t->v_mps / 2.0 + 5.0);
		assert_true(r->t2_s - r->t1_s > 3.0);
		/* Test against prediction at the measured speed: the drag came from the
		 * prediction, so they agree within the test's U and the speed offset. */
		assert_true(r->pred_ok);
		assert_true(fabs(r->nd.r_over_w - r->r_over_w_pred) <=
		    4 * r->u_r_over_w + 0.02 * r->r_over_w_pred);
		assert_true(fabs(r->trim_deg - r->trim_deg_pred) <= 4 * r->u_trim_deg + 0.05);
		/*
		 * Uncertainty of R/W (GUM, JCGM 100:2008, eq. 10, first order):
		 * R/W = R / (m g) with m and g exact, so its relative uncertainty
		 * is the drag's.  At full scale C_TS = C_TM - C_FM + C_FS + dC_F,
		 * and only C_TM = R / (q S) carries the measurement, so
		 * u(C_TS) = C_TM u(R) / R and the ship's relative uncertainty is
		 * the drag's times C_TM / C_TS (> 1: the friction's scale effect
		 * makes the same newtons a larger share of the ship's resistance).
		 */
		assert_true(fabs(r->u_r_over_w / r->nd.r_over_w - r->u_drag_n / r->drag_n) <=
		    1e-12 * r->u_drag_n / r->drag_n);
		/* Full scale: friction scale effect lowers R/W (hydrodynamics.md sec. 6). */
		assert_true(r->ship_ok);
		assert_true(r->ship.r_over_w < r->nd.r_over_w);
		{
			double rel = r->ship.c_tm / r->ship.c_ts * r->u_drag_n / r->drag_n;

			assert_true(r->ship.c_tm > r->ship.c_ts);
			assert_true(fabs(r->ship_u_r_over_w / r->ship.r_over_w - rel) <= 1e-12 * rel);
		}
		assert_true(r->hist.n > 100);
		/* Water: run 5's own thermometer, the session's 15 C elsewhere. */
		{
			struct water_props wp;
			double tw = k == 4 ? 14.0 : 15.0;
			assert_int_equal(water_props_at(WATER_FRESH, tw, &wp), 0);
			assert_true(fabs(r->water_temperature_c - tw) < 0.01);
			assert_true(fabs(r->density_kgpm3 - wp.density_kgpm3) < 0.01);
			assert_true(fabs(r->viscosity_m2ps / wp.viscosity_m2ps - 1) < 1e-3);
		}
		/* Stored as computed. */
		assert_int_equal(db_run_result_get(db, r->run_id, &rr, &e), 0);
		assert_true(rr.r_over_w == r->nd.r_over_w && rr.u_drag_n == r->u_drag_n);
		assert_int_equal(rr.repeat_group, r->repeat_group);
	}
	/* Runs 3 and 4 (2.1 m/s) are one repeat group of two. */
	assert_int_equal(d.runs[2].repeat_group, d.runs[3].repeat_group);
	assert_true(d.runs[1].repeat_group != d.runs[2].repeat_group);
	assert_int_equal(d.n_groups, 5);
	assert_true(d.err_r_over_w.n == NRUNS - 1 && d.err_trim_deg.n == NRUNS - 1);
	assert_true(d.have_pred && d.pred_model.n > 10 && d.have_ship);
	report_data_free(&d);

	/* The operator's window survives the next reduction and is used. */
	assert_int_equal(db_window_set_operator(db, run_ids[4], 3.0, 5.0, &e), 0);
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	assert_true(d.runs[4].window_operator && d.runs[4].t1_s == 3.0 && d.runs[4].t2_s == 5.0);
	assert_true(isfinite(d.runs[4].auto_t1_s) && d.runs[4].auto_t1_s != 3.0);
	assert_int_equal(d.runs[4].chan[1].st.n, (size_t)(2.0 * RATE_HZ));
	assert_int_equal(db_window_get(db, run_ids[4], &w, &e), 0);
	assert_string_equal(w.source, "operator");
	report_data_free(&d);
	/* A window beyond the run's end makes it unusable, with the reason. */
	assert_int_equal(db_window_set_operator(db, run_ids[4], 3.0, 500.0, &e), 0);
	if (report_session_build(db, 1, &o, &d, &e) != 0)
		fail_msg("build: %s", e.msg);
	assert_false(d.runs[4].usable);
	assert_non_null(strstr(d.runs[4].why, "outside the run"));
	assert_int_equal(db_run_result_get(db, run_ids[4], &rr, &e), 1);
	report_data_free(&d);
	assert_int_equal(db_window_clear_operator(db, run_ids[4], &e), 0);
	db_close(db);
	assert_int_equal(access("/tmp/towtank_pwned_session", F_OK), -1);
}

/* Hand out text a to the first reader of fifo, b to every later one. */
static void
serve_fifo(const char *fifo, const char *a, const char *b)
{
	int k, fd;

	signal(SIGPIPE, SIG_IGN);
	for (k = 0;; k++) {
		const char *t = k == 0 ? a : b;
		size_t n = strlen(t), off = 0;
		ssize_t w;

		if ((fd = open(fifo, O_WRONLY)) < 0)
			_exit(1);
		while (off < n && (w = write(fd, t + off, n - off)) > 0)
			off += (size_t)w;
		close(fd);
		/* the next text for the next open only: wait until this reader closes */
		while ((fd = open(fifo, O_WRONLY | O_NONBLOCK)) >= 0) {
			close(fd);
			usleep(1000);
		}
	}
}

/*
 * The report names its vehicle by the CRC-32 of the text it parsed.  The
 * vehicle file is a FIFO whose every open after the first gets another
 * text (the mass changed): read twice, once to parse and once for the
 * CRC, the report named a text it did not use.
 */
static void
test_vehicle_crc_is_the_parsed_text(void **state)
{
	struct util_err e;
	struct db *db;
	struct report_opts o;
	struct report_data d;
	char fifo[256], *a, *b, *m;
	pid_t pid;
	int rc;

	util_err_clear(&e);
	if ((a = util_read_file(VEHICLE, NULL, &e)) == NULL)
		fail_msg("%s: %s", VEHICLE, e.msg);
	b = malloc(strlen(a) + 8);
	assert_non_null(b);
	assert_non_null(m = strstr(a, "\nmass_kg = 6600"));
	snprintf(b, strlen(a) + 8, "%.*s\nmass_kg = 7100.5%s", (int)(m - a), a,
	    m + strlen("\nmass_kg = 6600"));
	snprintf(fifo, sizeof fifo, "/tmp/test_report_session.%ld.ini", (long)getpid());
	unlink(fifo);
	assert_int_equal(mkfifo(fifo, 0600), 0);
	if ((pid = fork()) == 0)
		serve_fifo(fifo, a, b);
	assert_true(pid > 0);

	assert_int_equal(db_open(dbpath, 0, 0, &db, &e), 0);
	report_opts_default(&o);
	o.vehicle_path = fifo;
	rc = report_session_build(db, 1, &o, &d, &e);
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	unlink(fifo);
	db_close(db);
	if (rc != 0)
		fail_msg("build: %s", e.msg);
	/* the text served first (mass 6600 kg) is the one parsed ... */
	assert_true(d.ship_mass_kg == 6600.0);
	/* ... and the one named */
	assert_int_equal(d.vehicle_text_bytes, strlen(a));
	assert_int_equal(d.vehicle_crc32, db_crc32(0, a, strlen(a)));
	assert_true(db_crc32(0, a, strlen(a)) != db_crc32(0, b, strlen(b)));
	report_data_free(&d);
	free(a);
	free(b);
}

static void
test_water_ittc(void **state)
{
	struct water_props w;

	/* ITTC 7.5-02-01-03 fresh-water table points (hydrodynamics.md sec. 6).
	 * 15 C to the printed digits; 0 and 30 C to 2 ppm, the spread between
	 * the ITTC column and the Tanaka (2001) formula it was computed from. */
	assert_int_equal(water_props_at(WATER_FRESH, 15.0, &w), 0);
	assert_true(fabs(w.density_kgpm3 - 999.1026) < 1e-3);
	assert_true(fabs(w.viscosity_m2ps / 1.1386e-6 - 1) < 1e-4);
	assert_int_equal(water_props_at(WATER_FRESH, 0.0, &w), 0);
	assert_true(fabs(w.density_kgpm3 - 999.8425) < 2e-3);
	assert_true(fabs(w.viscosity_m2ps / 1.792e-6 - 1) < 1e-3);
	assert_int_equal(water_props_at(WATER_FRESH, 30.0, &w), 0);
	assert_true(fabs(w.density_kgpm3 - 995.6502) < 2e-3);
	assert_true(fabs(w.viscosity_m2ps / 0.801e-6 - 1) < 1e-3);
}

/*
 * Repeat groups with the report's default tolerance (README, section
 * report: runs whose nominal speeds lie within 0.02 m/s form a group):
 * 2.00 and 2.015 m/s are one group, 2.05 m/s is another, and a run
 * without a nominal speed groups by its measured one.
 */
static void
test_repeat_groups_default(void **state)
{
	static const double nominal[] = { 2.00, 2.015, 2.05, NAN };
	struct report_opts o;
	struct report_data d;
	size_t i;

	memset(&d, 0, sizeof d);
	d.n_runs = 4;
	d.runs = calloc(d.n_runs, sizeof *d.runs);
	assert_non_null(d.runs);
	for (i = 0; i < d.n_runs; i++) {
		d.runs[i].usable = 1;
		d.runs[i].seq = (int)i + 1;
		d.runs[i].nominal_speed_mps = nominal[i];
		d.runs[i].speed_mps = isnan(nominal[i]) ? 2.055 : nominal[i];
		d.runs[i].nd.r_over_w = 0.1;
	}
	report_opts_default(&o);
	assert_int_equal(report_data_summarise(&d, o.group_tol_mps), 0);
	assert_int_equal(d.n_groups, 2);
	assert_int_equal(d.runs[0].repeat_group, d.runs[1].repeat_group);
	assert_int_equal(d.runs[2].repeat_group, d.runs[3].repeat_group);
	assert_true(d.runs[0].repeat_group != d.runs[2].repeat_group);
	report_data_free(&d);
}

static int
setup(void **state)
{
	snprintf(dbpath, sizeof dbpath, "/tmp/test_report_session.%ld.db", (long)getpid());
	make_session(dbpath, 1);
	return 0;
}

static int
teardown(void **state)
{
	test_db_files_remove(dbpath);
	return 0;
}

int
main(int argc, char **argv)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_water_ittc),
		cmocka_unit_test(test_repeat_groups_default),
		cmocka_unit_test(test_session_reduction),
		cmocka_unit_test(test_vehicle_crc_is_the_parsed_text),
	};

	if ((argc == 3 || argc == 4) && strcmp(argv[1], "--make-db") == 0) {
		make_session(argv[2], argc == 3 || strcmp(argv[3], "--no-vehicle") != 0);
		return 0;
	}
	return cmocka_run_group_tests(tests, setup, teardown);
}
