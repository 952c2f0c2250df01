/*
 * src_sim.c - the simulated tank: a source that behaves like a DAQ board
 * wired to a towing carriage, for demos and tests.
 *
 * Each run moves a simulated carriage through the trapezoidal profile of
 * carriage.c (after the configured time at rest).  The "true" drag, trim
 * and heave follow the response table at the carriage's speed through a
 * first-order sensor lag; speed is the carriage's own; temperature is the
 * configured water temperature; any other quantity reads 0.  Each value
 * is brought from N, m/s, deg, C or m into the unit of the channel's record
 * (kgf, kn, rad, K, mm, ...: calib_unit_to_inside), gets Gaussian noise
 * (sim_noise, in that unit), goes back through the channel's calibration
 * (calib_invert) to the instrument's volts, gets the sensor's zero offset
 * (sim_offset_v) and is quantised by a 16-bit
 * converter on the board's range, exactly like the kernel's comedi_test
 * board (ranges 0: +-10 V, 1: +-5 V).  So everything downstream sees raw
 * counts, including clipping when a value leaves the range.
 *
 * Time is stream time: scan k happens at k * period.  The source releases
 * scans as the monotonic clock passes them, times the time-scale factor,
 * so a demo runs faster than real time with every wait included.  Each
 * run's noise comes from its own stream, keyed by the configured seed, the
 * session and the run's number (run_begin): a run recorded again with the
 * same seed, session and number meets the same noise, and a run after a
 * tankd restart meets new noise (one stream from the seed at every start
 * gave the runs after a restart the first runs' noise, shifted by the
 * scans before the run).
 */
#include "daq/source.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "common/log.h"
#include "common/util.h"
#include "daq/carriage.h"
#include "daq/response.h"

struct sim_chan {
	const struct daq_channel_cfg *cfg;
	struct calib *cal;		/* NULL: the value is the voltage */
	struct calib_conv conv;
	double lagged;			/* sensor state, in the unit used inside (N, m/s, deg, C, m) */
	double unit_factor, unit_origin;	/* that unit -> the record's (calib_unit_to_inside) */
};

struct sim {
	struct daq_config cfg;
	struct daq_response resp;
	struct sim_chan ch[DAQ_MAX_CHANNELS];
	double period_s;
	double t0_mono;			/* wall clock of scan 0 */
	int64_t produced;		/* scans released */
	int started;
	/* carriage of the current run */
	int moving;
	struct daq_carriage prof;
	double run_t0_s;		/* stream time the carriage starts */
	uint64_t rng;
	double spare;
	int have_spare;
};

#define SIM_GOLDEN 0x9e3779b97f4a7c15ULL

/* splitmix64's finaliser (Steele, Lea and Flood 2014): a bijection of 64 bits */
static uint64_t
sim_mix64(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

/* splitmix64: small, fast and reproducible across platforms */
static uint64_t
rng_next(struct sim *s)
{
	return sim_mix64(s->rng += SIM_GOLDEN);
}

/*
 * The first state of the stream of (seed, session, run).  Each part goes
 * through the finaliser before it is folded in, and the fold is a
 * bijection for fixed earlier parts, so two keys that differ in one part
 * give different states; seed + run (the obvious key) would give seed 1
 * run 2 the stream of seed 2 run 1, and neighbouring keys overlapping
 * streams (splitmix64 steps its state by the constant).
 */
static uint64_t
sim_rng_key(uint64_t seed, int64_t session_id, int64_t run_seq)
{
	uint64_t h = sim_mix64(seed + SIM_GOLDEN);

	h = sim_mix64(h ^ sim_mix64((uint64_t)session_id + 2 * SIM_GOLDEN));
	return sim_mix64(h ^ sim_mix64((uint64_t)run_seq + 3 * SIM_GOLDEN));
}

static double
rng_gauss(struct sim *s)
{
	double u1, u2, r;

	if (s->have_spare) {
		s->have_spare = 0;
		return s->spare;
	}
	do
		u1 = (double)(rng_next(s) >> 11) * 0x1.0p-53;
	while (u1 <= 0.0);
	u2 = (double)(rng_next(s) >> 11) * 0x1.0p-53;
	r = sqrt(-2.0 * log(u1));
	s->spare = r * sin(2.0 * M_PI * u2);
	s->have_spare = 1;
	return r * cos(2.0 * M_PI * u2);
}

static int
sim_start(struct daq_source *src, struct util_err *err)
{
	struct sim *s = src->priv;

	s->t0_mono = util_mono_s() - (double)s->produced * s->period_s / s->cfg.sim_time_scale;
	s->started = 1;
	return 0;
}

static uint32_t
to_counts(struct sim *s, struct sim_chan *c, double value)
{
	double input, lo, hi;
	int rc;

	if (c->cal == NULL)
		return calib_conv_from_volts(&c->conv, value + c->cfg->sim_offset_v);
	rc = calib_invert(c->cal, value, &input);
	if (rc < 0) {
		/*
		 * No inverse: the instrument is off its scale and the board clips
		 * on the side its output went, the end of the record whose value
		 * is nearer (a record whose output falls as the value rises clips
		 * at the bottom for a large value, not at the top).
		 */
		calib_input_range(c->cal, &lo, &hi);
		return fabs(value - calib_apply(c->cal, hi)) < fabs(value - calib_apply(c->cal, lo)) ?
		    c->conv.maxdata : 0;
	}
	if (calib_input_kind(c->cal) == CALIB_INPUT_COUNTS) {
		double v = calib_conv_to_volts(&c->conv, input) + c->cfg->sim_offset_v;
		return calib_conv_from_volts(&c->conv, v);
	}
	return calib_conv_from_volts(&c->conv, input + c->cfg->sim_offset_v);
}

/* The tank's state with the carriage at speed v: the response table's row there. */
struct sim_truths {
	double speed, drag, trim, heave;
};

static void
sim_truths_at(const struct sim *s, double v, struct sim_truths *tr)
{
	tr->speed = v;
	daq_response_at(&s->resp, v, s->cfg.sim_static_trim_deg, &tr->drag, &tr->trim, &tr->heave);
}

/* The true value of quantity q in state tr. */
static double
sim_truth(const struct sim *s, const char *q, const struct sim_truths *tr)
{
	if (strcmp(q, "speed") == 0)
		return tr->speed;
	if (strcmp(q, "drag") == 0)
		return tr->drag;
	if (strcmp(q, "trim") == 0)
		return tr->trim;
	if (strcmp(q, "heave") == 0)
		return tr->heave;
	if (strcmp(q, "temperature") == 0)
		return s->cfg.sim_water_temperature_c;
	return 0.0;
}

static int
sim_lags(const char *q)
{
	return strcmp(q, "drag") == 0 || strcmp(q, "trim") == 0 || strcmp(q, "heave") == 0;
}

static long
sim_read(struct daq_source *src, uint32_t *buf, size_t max, int64_t *first_scan, int *flags,
    struct util_err *err)
{
	struct sim *s = src->priv;
	struct sim_truths tr;
	double now = util_mono_s(), alpha, t, v;
	int64_t due;
	size_t k;
	int i, n = src->info.nchan;

	*flags = 0;
	*first_scan = -1;
	if (!s->started)
		return 0;
	due = (int64_t)floor((now - s->t0_mono) * s->cfg.sim_time_scale / s->period_s);
	if (due <= s->produced)
		return 0;
	if ((uint64_t)(due - s->produced) < max)
		max = (size_t)(due - s->produced);
	alpha = s->cfg.sim_lag_s > 0.0 ? 1.0 - exp(-s->period_s / s->cfg.sim_lag_s) : 1.0;
	for (k = 0; k < max; k++) {
		t = (double)(s->produced + (int64_t)k) * s->period_s;
		v = 0.0;
		if (s->moving) {
			v = daq_carriage_speed(&s->prof, t - s->run_t0_s);
			if (t - s->run_t0_s > s->prof.t_total_s)
				s->moving = 0;
		}
		/* one table lookup a scan, whatever the channels */
		sim_truths_at(s, v, &tr);
		for (i = 0; i < n; i++) {
			struct sim_chan *c = &s->ch[i];
			const char *q = c->cfg->quantity;
			double truth = sim_truth(s, q, &tr), val;

			/* the tachometer and thermometer are read directly; force and angle lag */
			if (sim_lags(q))
				c->lagged += alpha * (truth - c->lagged);
			else
				c->lagged = truth;
			/*
			 * The table and the carriage are in N, m/s and deg; a
			 * tachometer recorded in kn reads the carriage's speed in kn
			 * (it read the m/s figure as knots: 2 m/s came out 1.03 m/s).
			 */
			val = c->lagged / c->unit_factor + c->unit_origin;
			if (c->cfg->sim_noise > 0.0)
				val += c->cfg->sim_noise * rng_gauss(s);
			buf[k * (size_t)n + (size_t)i] = to_counts(s, c, val);
		}
	}
	s->produced += (int64_t)max;
	return (long)max;
}

static void
sim_stop(struct daq_source *src)
{
	struct sim *s = src->priv;

	s->started = 0;
}

static int
sim_poll_fd(struct daq_source *src)
{
	return -1;
}

static int
sim_poll_ms(struct daq_source *src)
{
	return 10;
}

static void
sim_run_begin(struct daq_source *src, const char *kind, double speed_mps, int64_t session_id,
    int run_seq)
{
	struct sim *s = src->priv;
	struct util_err e;

	/* a zero record's noise too; the spare belongs to the old stream */
	s->rng = sim_rng_key(s->cfg.sim_seed, session_id, run_seq);
	s->have_spare = 0;
	if (strcmp(kind, "run") != 0 || !(speed_mps > 0.0))
		return;
	if (daq_carriage_profile(speed_mps, s->cfg.length_m, s->cfg.max_speed_mps,
	    s->cfg.max_accel_mps2, &s->prof, &e) != 0) {
		log_warnx("sim: carriage stays at rest: %s", e.msg);
		return;
	}
	s->run_t0_s = (double)s->produced * s->period_s + s->cfg.pre_s;
	s->moving = 1;
	/*
	 * Past the table's last row the response is held at that row
	 * (daq_response_at): the run's "truth" is no longer the prediction,
	 * which a comparison with the model would show without a cause.
	 */
	if (speed_mps > s->resp.speed_mps[s->resp.n - 1])
		log_warnx("sim: run at %g m/s is above the response table's last speed (%g m/s, "
		    "%s): drag, trim and heave are held at that row's", speed_mps,
		    s->resp.speed_mps[s->resp.n - 1], s->cfg.sim_response);
}

static void
sim_close(struct daq_source *src)
{
	struct sim *s = src->priv;
	int i;

	for (i = 0; i < src->info.nchan; i++)
		calib_free(s->ch[i].cal);
	daq_response_free(&s->resp);
	free(s);
}

static const struct daq_source_ops sim_ops = {
	.name = "sim",
	.start = sim_start,
	.read = sim_read,
	.stop = sim_stop,
	.close = sim_close,
	.poll_fd = sim_poll_fd,
	.poll_ms = sim_poll_ms,
	.run_begin = sim_run_begin,
};

int
daq_sim_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err)
{
	struct daq_source *src = NULL;
	struct sim *s = NULL;
	struct sim_truths rest;
	int i;

	*out = NULL;
	if ((src = calloc(1, sizeof *src)) == NULL || (s = calloc(1, sizeof *s)) == NULL) {
		free(src);
		return util_err_set(err, cfg->path, 0, NULL, "out of memory");
	}
	src->ops = &sim_ops;
	src->priv = s;
	s->cfg = *cfg;
	/* the stream between runs is stored by no run: any key but a run's */
	s->rng = sim_rng_key(cfg->sim_seed, 0, 0);
	if (daq_response_load(cfg->sim_response, &s->resp, err) != 0)
		goto fail;
	if (s->resp.skipped)
		log_warnx("sim: %s: %zu row%s without a value skipped", cfg->sim_response,
		    s->resp.skipped, util_plural_s((long long)s->resp.skipped));
	s->period_s = 1.0 / cfg->rate_hz;
	src->info.nchan = cfg->nch;
	src->info.sample_bytes = 2;
	src->info.scan_period_ns = (int64_t)llround(1e9 / cfg->rate_hz);
	s->period_s = (double)src->info.scan_period_ns * 1e-9;
	src->info.convert_period_ns = 0;
	src->info.time_scale = cfg->sim_time_scale;
	snprintf(src->info.name, sizeof src->info.name, "sim");
	snprintf(src->info.timing, sizeof src->info.timing,
	    "sim: scan_begin_src=TRIG_TIMER scan_begin_arg=%lld ns, 16-bit, time scale %g, "
	    "seed %llu, response %s", (long long)src->info.scan_period_ns, cfg->sim_time_scale,
	    (unsigned long long)cfg->sim_seed, cfg->sim_response);
	sim_truths_at(s, 0.0, &rest);
	for (i = 0; i < cfg->nch; i++) {
		const struct daq_channel_cfg *cc = &s->cfg.ch[i];
		struct daq_src_chan *ic = &src->info.ch[i];
		double r;

		if (cc->range > 1) {
			util_err_set(err, cfg->path, cc->range_line, "range",
			    "[channel %s]: the sim board has ranges 0 (+-10 V) and 1 (+-5 V)",
			    cc->name);
			goto fail;
		}
		r = cc->range == 0 ? 10.0 : 5.0;
		ic->range_min = -r;
		ic->range_max = r;
		snprintf(ic->range_unit, sizeof ic->range_unit, "V");
		ic->maxdata = 0xffff;
		calib_conv_linear(&s->ch[i].conv, -r, r, 0xffff);
		calib_conv_format(&s->ch[i].conv, ic->converter, sizeof ic->converter);
		s->ch[i].cfg = cc;
		/*
		 * The sensors have been at rest long before the stream starts: a
		 * lag state of 0 made the trim climb from 0 deg to the static trim
		 * over the first seconds, into a zero record taken then.
		 */
		s->ch[i].lagged = sim_truth(s, cc->quantity, &rest);
		if (cc->calib_id[0] &&
		    (s->ch[i].cal = calib_find(cfg->calib_dir, cc->calib_id, err)) == NULL)
			goto fail;
		s->ch[i].unit_factor = 1.0;
		s->ch[i].unit_origin = 0.0;
		if (s->ch[i].cal != NULL) {
			const char *inside;

			if (calib_unit_to_inside(cc->quantity, calib_unit(s->ch[i].cal),
			    &s->ch[i].unit_factor, &s->ch[i].unit_origin, &inside) < 0)
				log_warnx("sim: [channel %s]: %s gives %s in '%s', a unit towtank does not "
				    "convert: the sim gives it the value in N, m/s, deg, C or m as it is",
				    cc->name, cc->calib_id, cc->quantity, calib_unit(s->ch[i].cal));
		}
	}
	*out = src;
	return 0;
fail:
	src->info.nchan = cfg->nch;
	sim_close(src);
	free(src);
	return -1;
}
