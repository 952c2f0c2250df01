/*
 * test_daq_sim.c - the simulated tank's counts, read straight from the
 * source (no daemon): what a real run's chain (counts -> volts ->
 * calibration -> zero) makes of them against the response table the sim
 * was given, where a value leaves an instrument's scale, the sensors'
 * state when the stream starts, instruments recorded in other units than
 * the table's, the sensors' lag, the board's ranges and the noise.
 *
 * Every case but sim_noise_is_white runs without noise, so the only
 * differences from the table are the 16-bit converter's: one count is
 * 20 V / 65535 = 0.305 mV.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/util.h"
#include "daq/config.h"
#include "daq/response.h"
#include "daq/source.h"

#define COUNT_V (20.0 / 65535.0)
#define RATE_HZ 200.0

struct simfx {
	char dir[64];
	char top[512];
	struct daq_config cfg;
	struct daq_source *src;
	int nch;
};

static void
write_text(const char *dir, const char *name, const char *text)
{
	char path[256];
	FILE *f;

	snprintf(path, sizeof path, "%s/%s", dir, name);
	assert_non_null(f = fopen(path, "w"));
	assert_int_equal(fputs(text, f) >= 0, 1);
	assert_int_equal(fclose(f), 0);
}

/*
 * A sim source on conf (the [daq]/[storage]/[control]/[tank] head is
 * given here; conf adds [sim] and the channels), the response table in a
 * new directory; calibrations from calib_dir, NULL: the repository's
 * calib/ (the tests run from the top of the tree).
 */
static void
sim_open(struct simfx *f, const char *response, const char *conf, const char *calib_dir)
{
	char text[4096];
	struct util_err e;

	memset(f, 0, sizeof *f);
	snprintf(f->dir, sizeof f->dir, "/tmp/test_daq_sim.XXXXXX");
	assert_non_null(mkdtemp(f->dir));
	assert_non_null(getcwd(f->top, sizeof f->top));
	write_text(f->dir, "resp.csv", response);
	snprintf(text, sizeof text,
	    "[daq]\nsource = sim\nrate_hz = %g\n"
	    "[storage]\ndatabase = t.db\ncalib_dir = %s%s\ncalib_max_age_days = 0\n"
	    "[control]\nsocket = t.sock\n"
	    "[tank]\nlength_m = 25\nmax_speed_mps = 6\nmax_accel_mps2 = 2\npre_s = 1\npost_s = 1\n"
	    "%s", RATE_HZ, calib_dir ? calib_dir : f->top, calib_dir ? "" : "/calib", conf);
	if (daq_config_parse(text, "/tmp/test_daq_sim.conf", &f->cfg, &e) != 0)
		fail_msg("config: line %d %s", e.line, e.msg);
	/* relative to the config's directory: point the table at the test's */
	snprintf(f->cfg.sim_response, sizeof f->cfg.sim_response, "%s/resp.csv", f->dir);
	if (daq_source_open(&f->cfg, &f->src, &e) != 0)
		fail_msg("sim open: %s", e.msg);
	f->nch = f->src->info.nchan;
	assert_int_equal(f->src->ops->start(f->src, &e), 0);
}

/* dir and all it holds removed (the tests' scratch directories). */
static void
dir_remove(const char *dir)
{
	char cmd[128];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

/*
 * A new directory for a test's calibration records, its name in dir
 * (64 bytes); the test's dir_remove takes it away.
 */
static void
cal_dir_make(char dir[64])
{
	snprintf(dir, 64, "/tmp/test_daq_sim_cal.XXXXXX");
	assert_non_null(mkdtemp(dir));
}

static void
sim_close(struct simfx *f)
{
	daq_source_close(f->src);
	dir_remove(f->dir);
}

/* The next n scans, waiting for the sim's clock (time_scale 10000: fast). */
static void
sim_scans(struct simfx *f, uint32_t *buf, long n)
{
	long got = 0;
	int64_t first;
	int flags;
	struct util_err e;

	while (got < n) {
		long k = f->src->ops->read(f->src, buf + got * f->nch, (size_t)(n - got), &first,
		    &flags, &e);

		assert_true(k >= 0);
		if (k == 0)
			usleep(200);
		got += k;
	}
}

static double
volts_of(const struct simfx *f, int ch, uint32_t raw)
{
	struct calib_conv c;

	calib_conv_linear(&c, f->src->info.ch[ch].range_min, f->src->info.ch[ch].range_max,
	    f->src->info.ch[ch].maxdata);
	return calib_conv_to_volts(&c, (double)raw);
}

/*
 * The chain of a real run gives the table back: drag through a load cell
 * (linear record, a 15 mV zero offset the zero record removes), trim
 * through an inclinometer whose record is a cubic (its inverse is a root
 * find), speed through the tachometer's record.  At 4 m/s in the 25 m tank
 * (2 m/s^2) the steady part is 3.0 s .. 7.25 s after the run starts.
 * Tolerance: two counts through each record's slope (plus the zero's).
 */
static void
sim_chain_gives_table_back(void **state)
{
	static const char resp[] =
	    "speed_mps,r_total_n,trim_deg,status\n"
	    "1,0.25,0.5,ok\n3,2.9,4.8,out_of_range\n4,3.5123,3.62,ok\n5,4.2,3.0,ok\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nstatic_trim_deg = 0.45\n"
	    "seed = 7\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\ncalib = speed6-2026-12-12\n"
	    "[channel drag]\nchannel = 1\nquantity = drag\ncalib = lc50n-2026-12-12\n"
	    "sim_offset_v = 0.015\n"
	    "[channel trim]\nchannel = 2\nquantity = trim\ncalib = incl15-2026-12-12\nzero = no\n";
	struct simfx f;
	struct calib_chain chain[3];
	struct calib_conv conv;
	struct util_err e;
	struct calib *cal[3];
	uint32_t *buf;
	double zero_v[3] = { 0, 0, 0 }, sum[3] = { 0, 0, 0 }, tol[3];
	long k, n = 0;
	int i;

	(void)state;
	sim_open(&f, resp, conf, NULL);
	assert_non_null(buf = calloc(2200 * (size_t)f.nch, sizeof *buf));
	sim_scans(&f, buf, 400);		/* the zero record: 2 s at rest */
	for (k = 0; k < 400; k++)
		for (i = 0; i < f.nch; i++)
			zero_v[i] += volts_of(&f, i, buf[k * f.nch + i]) / 400.0;
	/* at rest the drag is 0 N: the instrument's 0 N output plus the offset */
	assert_true(fabs(zero_v[1] - (0.12430869975341 / 9.99987949090456 + 0.015)) < COUNT_V);
	for (i = 0; i < f.nch; i++) {
		assert_non_null(cal[i] = calib_find(f.cfg.calib_dir, f.cfg.ch[i].calib_id, &e));
		calib_conv_linear(&conv, -10.0, 10.0, 0xffff);
		calib_chain_init(&chain[i], &conv, cal[i], i == 1, zero_v[i]);
	}
	tol[0] = 2.0 * COUNT_V * 0.9996;	/* speed6: 1.0 m/s per V */
	tol[1] = 3.0 * COUNT_V * 10.0;		/* lc50n: 10 N per V, and the zero's count */
	tol[2] = 2.0 * COUNT_V * 3.1;		/* incl15: about 3 deg per V */
	f.src->ops->run_begin(f.src, "run", 4.0, 1, 1);
	sim_scans(&f, buf, 2200);
	for (k = 0; k < 2200; k++) {
		double t = (double)k / RATE_HZ;

		if (t < 3.1 || t > 7.2)
			continue;
		for (i = 0; i < f.nch; i++)
			sum[i] += calib_chain_value(&chain[i], (double)buf[k * f.nch + i]);
		n++;
	}
	assert_true(n > 700);
	if (fabs(sum[0] / n - 4.0) > tol[0] || fabs(sum[1] / n - 3.5123) > tol[1] ||
	    fabs(sum[2] / n - 3.62) > tol[2])
		fail_msg("steady means speed %.6f drag %.6f trim %.6f; table 4, 3.5123, 3.62",
		    sum[0] / n, sum[1] / n, sum[2] / n);
	for (i = 0; i < f.nch; i++)
		calib_free(cal[i]);
	free(buf);
	sim_close(&f);
}

/*
 * A load cell wired so that pull lowers its output (value = 50 - 10 x,
 * 0..5 V for 50..0 N) and a drag far off its scale: the instrument's output
 * goes below its range, the board clips at its bottom (count 0, -10 V),
 * and the chain reads a large positive drag (50 + 100 N), flagged as a
 * clip.  Before, the sim clipped at the top (+10 V) whenever the value
 * was above the middle of the record's range, so the chain read -50 N:
 * an over-range pull came out as a push.
 */
static void
sim_clip_follows_slope(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,200,0\n5,200,0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nseed = 7\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\ncalib = neg-2026-12-12\n";
	static const char cal[] =
	    "[calibration]\nformat = 1\nid = neg-2026-12-12\ninstrument = neg\nquantity = drag\n"
	    "unit = N\ninput = volts\ndate = 2026-12-12\n"
	    "[model]\nkind = polynomial\norder = 1\ncoef = 50, -10\n"
	    "cov0 = 1e-6, 0\ncov1 = 0, 1e-6\ndof = 3\nresidual_sd = 0.01\nmax_error = 0.01\n"
	    "hysteresis = 0\nu_b = 0.01\nu_k2 = 0.02\n"
	    "range_lo = 0\nrange_hi = 50\ninput_lo = 0\ninput_hi = 5\n"
	    "[points]\np001 = 50, 0, up\np002 = 25, 2.5, up\np003 = 0, 5, up\n"
	    "p004 = 25, 2.5, down\np005 = 50, 0, down\n";
	struct simfx f;
	uint32_t buf[1400];
	char dir[64];

	(void)state;
	/* the record must be in place before the source opens */
	cal_dir_make(dir);
	write_text(dir, "neg-2026-12-12.cal", cal);
	sim_open(&f, resp, conf, dir);
	sim_scans(&f, buf, 200);
	/* at rest: 0 N is 5 V */
	assert_true(fabs(volts_of(&f, 0, buf[100]) - 5.0) < COUNT_V);
	f.src->ops->run_begin(f.src, "run", 2.0, 1, 1);
	sim_scans(&f, buf, 1400);
	/* steady at 2 m/s: 2.0 .. 12.5 s after the run starts; look at 4 s */
	if (buf[800] != 0)
		fail_msg("an over-range pull of a falling-output cell: count %u (%.3f V), want 0 "
		    "(-10 V, the side the output went)", (unsigned)buf[800], volts_of(&f, 0, buf[800]));
	sim_close(&f);
	dir_remove(dir);
}

/*
 * The sensors start at rest: with a 1 s lag and a static trim of 0.45 deg
 * (the inclinometer read as volts, no record), the first scan reads
 * 0.45 V.  Before, the lag state started at 0 and the trim climbed from 0
 * to 0.45 over the first seconds (0.0045 V at scan 0), so a zero record
 * taken right after the stream started got a wrong trim.
 */
static void
sim_sensors_start_at_rest(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,0.25,0.5\n5,4.2,3.0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 1\nstatic_trim_deg = 0.45\n"
	    "seed = 7\n"
	    "[channel trim]\nchannel = 0\nquantity = trim\n";
	struct simfx f;
	uint32_t buf[400];

	(void)state;
	sim_open(&f, resp, conf, NULL);
	sim_scans(&f, buf, 400);
	if (fabs(volts_of(&f, 0, buf[0]) - 0.45) > COUNT_V ||
	    fabs(volts_of(&f, 0, buf[399]) - 0.45) > COUNT_V)
		fail_msg("trim at rest: scan 0 %.5f V, scan 399 %.5f V, want 0.45", volts_of(&f, 0,
		    buf[0]), volts_of(&f, 0, buf[399]));
	sim_close(&f);
}

/*
 * A run faster than the table's last row tows that row's response (held,
 * as daq_response_at says): the sim says so in its log, naming the table,
 * instead of silently towing a truth that is not the prediction.  Before,
 * nothing was said.  A run inside the table says nothing.
 */
static void
sim_run_above_table_warns(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,0.25,0.5\n3,2.9,4.8\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nseed = 7\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\n";
	struct simfx f;
	char path[128], text[1024];
	size_t len;
	FILE *fp;
	int saved, fd;

	(void)state;
	sim_open(&f, resp, conf, NULL);
	snprintf(path, sizeof path, "%s/stderr", f.dir);
	fflush(stderr);
	assert_true((saved = dup(2)) >= 0);
	assert_non_null(fp = fopen(path, "w"));
	assert_true((fd = fileno(fp)) >= 0);
	assert_int_equal(dup2(fd, 2), 2);
	f.src->ops->run_begin(f.src, "run", 2.5, 1, 1);
	f.src->ops->run_begin(f.src, "run", 4.0, 1, 1);
	fflush(stderr);
	assert_int_equal(dup2(saved, 2), 2);
	close(saved);
	fclose(fp);
	assert_non_null(fp = fopen(path, "r"));
	len = fread(text, 1, sizeof text - 1, fp);
	text[len] = '\0';
	fclose(fp);
	if (strstr(text, "run at 4 m/s is above the response table's last speed (3 m/s") == NULL ||
	    strstr(text, "resp.csv") == NULL || strstr(text, "2.5 m/s") != NULL)
		fail_msg("log of runs at 2.5 and 4 m/s on a table to 3 m/s: '%s'", text);
	sim_close(&f);
}

/* A record value = c0 + c1 x over 0..5 V, its points on the line. */
static void
write_line_record(const char *dir, const char *id, const char *quantity, const char *unit,
    double c0, double c1)
{
	char text[2048], name[96];

	snprintf(text, sizeof text,
	    "[calibration]\nformat = 1\nid = %s\ninstrument = %s\nquantity = %s\nunit = %s\n"
	    "input = volts\ndate = 2026-12-12\n"
	    "[model]\nkind = polynomial\norder = 1\ncoef = %.17g, %.17g\n"
	    "cov0 = 1e-6, 0\ncov1 = 0, 1e-6\ndof = 3\nresidual_sd = 0.01\nmax_error = 0.01\n"
	    "hysteresis = 0\nu_b = 0.01\nu_k2 = 0.02\n"
	    "range_lo = %.17g\nrange_hi = %.17g\ninput_lo = 0\ninput_hi = 5\n"
	    "[points]\np001 = %.17g, 0, up\np002 = %.17g, 2.5, up\np003 = %.17g, 5, up\n"
	    "p004 = %.17g, 2.5, down\np005 = %.17g, 0, down\n",
	    id, id, quantity, unit, c0, c1, c0, c0 + 5 * c1, c0, c0 + 2.5 * c1, c0 + 5 * c1,
	    c0 + 2.5 * c1, c0);
	snprintf(name, sizeof name, "%s.cal", id);
	write_text(dir, name, text);
}

/*
 * The sim's steady values at 4 m/s through the records ids[0..ncal) on
 * channels ch0.. (opened in f, records in dir): each mean from 3.1 to 7.2 s
 * after the start (the 25 m tank at 2 m/s^2 is steady 3.0 .. 7.25 s) must
 * be want[i] within two counts through slope[i].  Closes f and removes
 * dir; returns the number of records off.
 */
static int
steady_in_record_units(struct simfx *f, const char *dir, const char *const *ids,
    const double *slope, const double *want, int ncal, int ch0)
{
	struct calib_chain chain[4];
	struct calib_conv conv;
	struct util_err e;
	struct calib *cal[4];
	uint32_t *buf;
	double sum[4] = { 0, 0, 0, 0 };
	long k, n = 0;
	int i, bad = 0;

	assert_true(ncal <= 4 && ch0 + ncal <= f->nch);
	assert_non_null(buf = calloc(2200 * (size_t)f->nch, sizeof *buf));
	for (i = 0; i < ncal; i++) {
		assert_non_null(cal[i] = calib_find(dir, ids[i], &e));
		calib_conv_linear(&conv, -10.0, 10.0, 0xffff);
		calib_chain_init(&chain[i], &conv, cal[i], 0, 0.0);
	}
	sim_scans(f, buf, 400);
	f->src->ops->run_begin(f->src, "run", 4.0, 1, 1);
	sim_scans(f, buf, 2200);
	for (k = 0; k < 2200; k++) {
		double t = (double)k / RATE_HZ;

		if (t < 3.1 || t > 7.2)
			continue;
		for (i = 0; i < ncal; i++)
			sum[i] += calib_chain_value(&chain[i], (double)buf[k * f->nch + ch0 + i]);
		n++;
	}
	assert_true(n > 700);
	for (i = 0; i < ncal; i++)
		if (fabs(sum[i] / n - want[i]) > 2.0 * COUNT_V * slope[i]) {
			print_error("%s: steady mean %.6f %s, want %.6f\n", ids[i], sum[i] / n,
			    calib_unit(cal[i]), want[i]);
			bad++;
		}
	for (i = 0; i < ncal; i++)
		calib_free(cal[i]);
	free(buf);
	sim_close(f);
	dir_remove(dir);
	return bad;
}

/*
 * Instruments recorded in other units than the table's read the table in
 * their own units: a tachometer in kn, a load cell in kgf, an inclinometer
 * in rad and a thermometer in K (the units the report converts,
 * calib_unit_to_inside) give back, through their records, 4 m/s as
 * 4 x 3600 / 1852 kn (1 kn = 1852 m / 3600 s), 3.5123 N as
 * 3.5123 / 9.80665 kgf (standard gravity), 3.62 deg as 3.62 pi / 180 rad
 * and 18 C as 291.15 K (NIST SP 811 B.8, 4.2.1.1).  Before, the sim gave
 * each record the figure in N, m/s, deg or C as it was: the kn tachometer
 * read 4 kn at 4 m/s (2.06 m/s after the report's conversion).
 * Tolerance: two counts through each record's slope, as above.
 */
static void
sim_gives_record_units(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,0.25,0.5\n4,3.5123,3.62\n"
	    "5,4.2,3.0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nstatic_trim_deg = 0.45\n"
	    "water_temperature_c = 18\nseed = 7\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\ncalib = sp-kn\nzero = no\n"
	    "[channel drag]\nchannel = 1\nquantity = drag\ncalib = dr-kgf\nzero = no\n"
	    "[channel trim]\nchannel = 2\nquantity = trim\ncalib = tr-rad\n"
	    "[channel water]\nchannel = 3\nquantity = temperature\ncalib = tp-k\n";
	static const char *const ids[] = { "sp-kn", "dr-kgf", "tr-rad", "tp-k" };
	const double slope[] = { 2.0, 1.0, 0.1, 10.0 };
	const double want[] = { 4.0 * 3600.0 / 1852.0, 3.5123 / 9.80665,
		3.62 * 3.14159265358979323846 / 180.0, 18.0 + 273.15 };
	struct simfx f;
	char dir[64];
	int bad;

	(void)state;
	cal_dir_make(dir);
	write_line_record(dir, "sp-kn", "speed", "kn", 0.0, slope[0]);
	write_line_record(dir, "dr-kgf", "drag", "kgf", 0.0, slope[1]);
	write_line_record(dir, "tr-rad", "trim", "rad", -0.25, slope[2]);
	write_line_record(dir, "tp-k", "temperature", "K", 273.15, slope[3]);
	sim_open(&f, resp, conf, dir);
	assert_int_equal(f.nch, 4);
	bad = steady_in_record_units(&f, dir, ids, slope, want, 4, 0);
	if (bad)
		fail_msg("the sim does not give the table in the records' units");
}

/*
 * A heave potentiometer recorded in mm reads the table's heave_m in mm:
 * 0.012 m at 4 m/s (the table's row) is 12 mm (1 mm = 0.001 m, SI), and
 * one in cm reads 1.2 cm.  Before, calib_unit_to_inside knew no length
 * unit and the sim gave the mm record the figure in m as it was, 0.012
 * mm (1000 times too small).  Tolerance: two counts through each
 * record's slope, as above.
 */
static void
sim_gives_heave_in_record_length_unit(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg,heave_m\n1,0.25,0.5,0.001\n"
	    "4,3.5123,3.62,0.012\n5,4.2,3.0,0.015\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nstatic_trim_deg = 0.45\n"
	    "seed = 7\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\nzero = no\n"
	    "[channel hv_mm]\nchannel = 1\nquantity = heave\ncalib = hv-mm\nzero = no\n"
	    "[channel hv_cm]\nchannel = 2\nquantity = heave\ncalib = hv-cm\nzero = no\n";
	static const char *const ids[] = { "hv-mm", "hv-cm" };
	const double slope[] = { 5.0, 0.5 };
	const double want[] = { 12.0, 1.2 };
	struct simfx f;
	char dir[64];
	int bad;

	(void)state;
	cal_dir_make(dir);
	write_line_record(dir, "hv-mm", "heave", "mm", 0.0, slope[0]);
	write_line_record(dir, "hv-cm", "heave", "cm", 0.0, slope[1]);
	sim_open(&f, resp, conf, dir);
	assert_int_equal(f.nch, 3);
	bad = steady_in_record_units(&f, dir, ids, slope, want, 2, 1);
	if (bad)
		fail_msg("the sim does not give heave in the records' length unit");
}

/*
 * The sensors' first-order lag (tankd.conf(5) lag_s: drag, trim and heave
 * lag; speed and temperature are read directly): a step in the truth is
 * followed as y = A (1 - exp(-t / tau)), the step response of a
 * first-order lag, which the sim's discrete update reproduces exactly at
 * the scans.  The step: a table whose drag, trim and heave are 5 N, 2 deg
 * and 4 m from 0.001 m/s, each channel read as volts (no record); the
 * carriage starts at scan 400 (200 scans read, then pre_s = 1 s at
 * 200 Hz) and moves at 0.01 m/s at scan 401, so the truths are 0 up to
 * scan 400 and the table's from 401.  With tau = 1 s (200 scans), j scans
 * after the step: 1 - e^(-j/200) = 0.0049875 (j 1), 0.6321206 (200),
 * 0.9502129 (600), 0.9932621 (1000), 0.9996645 (1600).  The speed is the
 * carriage's (4 m/s in the 25 m tank at 2 m/s^2): 0.01 j m/s up to 4 m/s
 * at j 400, held to 6.25 s (j 1250), then down to 0 at 8.25 s (0.5 m/s at
 * j 1600); the temperature 7.5 C throughout.
 * Tolerance: one count (0.305 mV; 0.153 mV on the +-5 V range of trim),
 * the converter's rounding.
 */
static void
sim_lag_step_response(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg,heave_m\n0.001,5,2,4\n6,5,2,4\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 1\nseed = 7\n"
	    "water_temperature_c = 7.5\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\n"
	    "[channel trim]\nchannel = 1\nquantity = trim\nrange = 1\n"
	    "[channel heave]\nchannel = 2\nquantity = heave\n"
	    "[channel speed]\nchannel = 3\nquantity = speed\n"
	    "[channel temp]\nchannel = 4\nquantity = temperature\n";
	static const struct { int j; double lag, speed; } want[] = {
		{ 0, 0.0, 0.0 }, { 1, 0.0049875, 0.01 }, { 200, 0.6321206, 2.0 },
		{ 600, 0.9502129, 4.0 }, { 1000, 0.9932621, 4.0 }, { 1600, 0.9996645, 0.5 },
	};
	static uint32_t buf[2000 * 5];
	static const double amp[3] = { 5.0, 2.0, 4.0 };
	struct simfx f;
	size_t i;
	int c;

	(void)state;
	sim_open(&f, resp, conf, NULL);
	assert_true(f.src->info.ch[1].range_min == -5.0 && f.src->info.ch[1].range_max == 5.0);
	assert_true(f.src->info.ch[0].range_min == -10.0 && f.src->info.ch[0].range_max == 10.0);
	sim_scans(&f, buf, 200);
	f.src->ops->run_begin(f.src, "run", 4.0, 1, 1);
	sim_scans(&f, buf, 2000);	/* scans 200 .. 2199: scan 400 + j at 200 + j */
	for (i = 0; i < UTIL_ARRAY_LEN(want); i++) {
		const uint32_t *s = buf + (size_t)(200 + want[i].j) * 5;
		for (c = 0; c < 3; c++)
			if (fabs(volts_of(&f, c, s[c]) - amp[c] * want[i].lag) > COUNT_V)
				fail_msg("%s %d scans after the step: %.6f V, want %.6f", f.cfg.ch[c].name,
				    want[i].j, volts_of(&f, c, s[c]), amp[c] * want[i].lag);
		if (fabs(volts_of(&f, 3, s[3]) - want[i].speed) > COUNT_V ||
		    fabs(volts_of(&f, 4, s[4]) - 7.5) > COUNT_V)
			fail_msg("%d scans after the step: speed %.6f V (want %g), temperature %.6f V "
			    "(want 7.5)", want[i].j, volts_of(&f, 3, s[3]), want[i].speed,
			    volts_of(&f, 4, s[4]));
	}
	sim_close(&f);
}

/*
 * The sim board's ranges (src_sim.c, tankd.conf(5)): 0 is +-10 V, 1 is
 * +-5 V, both 16 bits; any other is refused, naming the range key's line.
 */
static void
sim_ranges(void **state)
{
	char dir[64], text[600], path[128];
	struct daq_config cfg;
	struct daq_source *src;
	struct util_err e;

	(void)state;
	snprintf(dir, sizeof dir, "/tmp/test_daq_sim.XXXXXX");
	assert_non_null(mkdtemp(dir));
	write_text(dir, "resp.csv", "speed_mps,r_total_n,trim_deg\n1,2,3\n2,4,5\n");
	snprintf(path, sizeof path, "%s/t.conf", dir);
	snprintf(text, sizeof text, "[sim]\nresponse = resp.csv\n"
	    "[channel a]\nchannel = 0\nquantity = drag\nrange = 2\n");
	assert_int_equal(daq_config_parse(text, path, &cfg, &e), 0);
	assert_int_equal(daq_source_open(&cfg, &src, &e), -1);
	assert_int_equal(e.line, 6);
	assert_string_equal(e.field, "range");
	assert_non_null(strstr(e.msg, "ranges 0 (+-10 V) and 1 (+-5 V)"));
	dir_remove(dir);
}

/*
 * The noise (sim_noise, in the channel's unit: volts here) is Gaussian
 * and white: Box and Muller's pairs (1958) are independent N(0, 1) draws.
 * 20000 scans at rest with sim_noise = 0.5: the mean within 4 standard
 * errors (0.5 / sqrt(20000) = 0.0035), the standard deviation within 3 %
 * of 0.5 (its standard error is 0.5 %), the correlation of neighbouring
 * scans under 0.05 (7 standard errors of 1 / sqrt(20000)); the count's
 * 0.305 mV is far under all of them.
 */
static void
sim_noise_is_white(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,0,0\n5,0,0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nseed = 11\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\nsim_noise = 0.5\n";
	static uint32_t buf[20000];
	struct simfx f;
	double sum = 0, sq = 0, cross = 0, mean, sd, r1, v, prev = 0;
	int k;

	(void)state;
	sim_open(&f, resp, conf, NULL);
	f.src->ops->run_begin(f.src, "zero", NAN, 1, 1);
	sim_scans(&f, buf, 20000);
	for (k = 0; k < 20000; k++) {
		v = volts_of(&f, 0, buf[k]);
		sum += v;
		sq += v * v;
		if (k > 0)
			cross += v * prev;
		prev = v;
	}
	mean = sum / 20000;
	sd = sqrt(sq / 20000 - mean * mean);
	r1 = (cross / 19999 - mean * mean) / (sd * sd);
	if (fabs(mean) > 4 * 0.0035 || fabs(sd - 0.5) > 0.03 * 0.5 || fabs(r1) > 0.05)
		fail_msg("mean %.5f V, sd %.5f V, lag-1 correlation %.4f; want 0, 0.5, 0", mean, sd, r1);
	sim_close(&f);
}

/*
 * A record whose input is the board's counts (input = counts, as tank
 * calib fit writes for a board read raw): the sim inverts it to counts,
 * and the sensor's zero offset (sim_offset_v) is added in volts on the
 * board's range as for a volts record (src_sim.c).  At rest the drag is
 * 0 N, count 32768 by the record (drag = 0.01 (count - 32768) N), which is
 * 20 x 32768 / 65535 - 10 = 0.000153 V; with sim_offset_v = 0.5 the board
 * reads 0.500153 V.  Tolerance: one count.
 */
static void
sim_counts_record_offset(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,2,0\n5,6,0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nseed = 7\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\ncalib = cnt-2026-12-12\n"
	    "sim_offset_v = 0.5\n";
	static const char cal[] =
	    "[calibration]\nformat = 1\nid = cnt-2026-12-12\ninstrument = cnt\nquantity = drag\n"
	    "unit = N\ninput = counts\ndate = 2026-12-12\n"
	    "[model]\nkind = polynomial\norder = 1\ncoef = -327.68, 0.01\n"
	    "cov0 = 1e-6, 0\ncov1 = 0, 1e-6\ndof = 3\nresidual_sd = 0.01\nmax_error = 0.01\n"
	    "hysteresis = 0\nu_b = 0.01\nu_k2 = 0.02\n"
	    "range_lo = 0\nrange_hi = 327.67\ninput_lo = 32768\ninput_hi = 65535\n"
	    "[points]\np001 = 0, 32768, up\np002 = 100, 42768, up\np003 = 300, 62768, up\n"
	    "p004 = 100, 42768, down\np005 = 0, 32768, down\n";
	struct simfx f;
	uint32_t buf[10];
	char dir[64];

	(void)state;
	cal_dir_make(dir);
	write_text(dir, "cnt-2026-12-12.cal", cal);
	sim_open(&f, resp, conf, dir);
	sim_scans(&f, buf, 10);
	if (fabs(volts_of(&f, 0, buf[9]) - (20.0 * 32768 / 65535 - 10 + 0.5)) > COUNT_V)
		fail_msg("at rest: count %u (%.6f V), want 0.500153 V", (unsigned)buf[9],
		    volts_of(&f, 0, buf[9]));
	sim_close(&f);
	dir_remove(dir);
}

/*
 * A run's noise is its own stream's (src_sim.c: the same seed, session and
 * run number meet the same noise): what a run before it left drawn but
 * unused (Box-Muller's second value of a pair, after an odd number of
 * draws) is not the next run's first.  Run 2 after 101 scans of run 1
 * gives the counts run 2 gives first thing in a new source.
 */
static void
sim_noise_stream_per_run(void **state)
{
	static const char resp[] = "speed_mps,r_total_n,trim_deg\n1,0,0\n5,0,0\n";
	static const char conf[] =
	    "[sim]\nresponse = resp.csv\ntime_scale = 10000\nlag_s = 0\nseed = 11\n"
	    "[channel drag]\nchannel = 0\nquantity = drag\nsim_noise = 0.5\n";
	uint32_t after[50], alone[50], buf[101];
	struct simfx f;
	int k;

	(void)state;
	sim_open(&f, resp, conf, NULL);
	f.src->ops->run_begin(f.src, "zero", NAN, 1, 1);
	sim_scans(&f, buf, 101);
	f.src->ops->run_begin(f.src, "zero", NAN, 1, 2);
	sim_scans(&f, after, 50);
	sim_close(&f);
	sim_open(&f, resp, conf, NULL);
	f.src->ops->run_begin(f.src, "zero", NAN, 1, 2);
	sim_scans(&f, alone, 50);
	sim_close(&f);
	for (k = 0; k < 50; k++)
		if (after[k] != alone[k])
			fail_msg("run 2's scan %d: count %u after run 1, %u alone", k, (unsigned)after[k],
			    (unsigned)alone[k]);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(sim_chain_gives_table_back),
		cmocka_unit_test(sim_clip_follows_slope),
		cmocka_unit_test(sim_sensors_start_at_rest),
		cmocka_unit_test(sim_run_above_table_warns),
		cmocka_unit_test(sim_gives_record_units),
		cmocka_unit_test(sim_gives_heave_in_record_length_unit),
		cmocka_unit_test(sim_lag_step_response),
		cmocka_unit_test(sim_ranges),
		cmocka_unit_test(sim_noise_is_white),
		cmocka_unit_test(sim_counts_record_offset),
		cmocka_unit_test(sim_noise_stream_per_run),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
