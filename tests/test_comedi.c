/*
 * test_comedi.c - the comedi source against a link-time fake of comedilib
 * (-Wl,--wrap, see test_comedi.ldflags) and of read(2) on the device fd.
 *
 * The fake board answers the calls the source makes like a real one
 * would (comedi_get_cmd_generic_timed returns a two-scan stop condition,
 * comedi_command_test adjusts the timer on its first pass), and read()
 * plays a script: byte counts that split scans anywhere, EINTR, EAGAIN,
 * EPIPE (overrun) and 0 (end of stream).  The fd itself is a real pipe so
 * poll() on it works; its bytes are never read.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <comedilib.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/util.h"
#include "daq/config.h"
#include "daq/pipeline.h"
#include "daq/source.h"
#include "db/db.h"
#include "tests/fake_comedi.h"

/* ---- the fake ---- */

struct step {
	int err;		/* errno to fail with, or 0 */
	size_t n;		/* bytes to return (0 with err 0: end of stream) */
};

static struct {
	int open_fails;
	int flags;
	lsampl_t maxdata;
	int follow;		/* generic timed picks TRIG_FOLLOW */
	int zero_timer;		/* command_test leaves the scan timer at 0 (a broken driver) */
	unsigned asked_ns;	/* the period comedi_get_cmd_generic_timed was asked */
	int bufsize_calls;
	unsigned bufsize;
	int test_calls;
	int command_calls;
	int cancel_calls;
	unsigned stop_src_seen;
	int pipefd[2];
	unsigned char data[4096];
	size_t data_len, data_pos;
	struct step script[32];
	int nsteps, step;
	int err;
} fk;

static char fake_dev;
static comedi_range fake_range = { -10.0, 10.0, UNIT_volt };

ssize_t
__wrap_read(int fd, void *buf, size_t n)
{
	struct step *s;
	size_t m;

	if (fd != fk.pipefd[0])
		return __real_read(fd, buf, n);
	if (fk.step >= fk.nsteps) {
		errno = EAGAIN;
		return -1;
	}
	s = &fk.script[fk.step];
	if (s->err) {
		fk.step++;
		errno = s->err;
		return -1;
	}
	if (s->n == 0) {
		fk.step++;
		return 0;
	}
	m = s->n < n ? s->n : n;
	if (m > fk.data_len - fk.data_pos)
		m = fk.data_len - fk.data_pos;
	memcpy(buf, fk.data + fk.data_pos, m);
	fk.data_pos += m;
	s->n -= m;
	if (s->n == 0)
		fk.step++;
	return (ssize_t)m;
}

comedi_t *
__wrap_comedi_open(const char *fn)
{
	if (fk.open_fails) {
		fk.err = 2;
		return NULL;
	}
	return (comedi_t *)&fake_dev;
}

int __wrap_comedi_close(comedi_t *it) { return 0; }
int __wrap_comedi_get_subdevice_type(comedi_t *it, unsigned int s) { return COMEDI_SUBD_AI; }
int __wrap_comedi_get_subdevice_flags(comedi_t *it, unsigned int s) { return fk.flags; }
lsampl_t __wrap_comedi_get_maxdata(comedi_t *it, unsigned int s, unsigned int ch) { return fk.maxdata; }

comedi_range *
__wrap_comedi_get_range(comedi_t *it, unsigned int s, unsigned int ch, unsigned int r)
{
	return r == 0 ? &fake_range : NULL;
}

int
__wrap_comedi_get_cmd_generic_timed(comedi_t *it, unsigned int s, comedi_cmd *cmd,
    unsigned int nch, unsigned int ns)
{
	memset(cmd, 0, sizeof *cmd);
	fk.asked_ns = ns;
	cmd->subdev = s;
	cmd->start_src = TRIG_NOW;
	if (fk.follow) {
		cmd->scan_begin_src = TRIG_FOLLOW;
		cmd->convert_src = TRIG_TIMER;
		cmd->convert_arg = ns / nch;
	} else {
		cmd->scan_begin_src = TRIG_TIMER;
		cmd->scan_begin_arg = ns;
		cmd->convert_src = TRIG_TIMER;
		cmd->convert_arg = ns / nch / 2;
	}
	cmd->scan_end_src = TRIG_COUNT;
	cmd->scan_end_arg = nch;
	/* what the real library does, and what the source must override */
	cmd->stop_src = TRIG_COUNT;
	cmd->stop_arg = 2;
	return 0;
}

int
__wrap_comedi_command_test(comedi_t *it, comedi_cmd *cmd)
{
	fk.test_calls++;
	if (cmd->stop_src != TRIG_NONE)
		return 3;	/* would refuse: the source must set TRIG_NONE first */
	if (fk.zero_timer) {
		cmd->scan_begin_arg = 0;
		return 0;
	}
	/* the board's timer has 300 ns steps: a pass rounds every timer, returns stage 4 */
	{
		int adj = 0;
		if (cmd->scan_begin_src == TRIG_TIMER && cmd->scan_begin_arg % 300) {
			cmd->scan_begin_arg += 300 - cmd->scan_begin_arg % 300;
			adj = 1;
		}
		if (cmd->convert_src == TRIG_TIMER && cmd->convert_arg % 300) {
			cmd->convert_arg += 300 - cmd->convert_arg % 300;
			adj = 1;
		}
		return adj ? 4 : 0;
	}
}

int
__wrap_comedi_command(comedi_t *it, comedi_cmd *cmd)
{
	fk.command_calls++;
	fk.stop_src_seen = cmd->stop_src;
	return 0;
}

int __wrap_comedi_cancel(comedi_t *it, unsigned int s) { fk.cancel_calls++; return 0; }
int __wrap_comedi_fileno(comedi_t *it) { return fk.pipefd[0]; }
int
__wrap_comedi_set_buffer_size(comedi_t *it, unsigned int s, unsigned int size)
{
	fk.bufsize_calls++;
	fk.bufsize = size;
	return (int)size;
}
char *__wrap_comedi_get_default_calibration_path(comedi_t *it) { return NULL; }
int __wrap_comedi_errno(void) { return fk.err; }
const char *__wrap_comedi_strerror(int e) { return e == 2 ? "No such file or directory" : "fake error"; }

/* ---- helpers ---- */

static const char conf[] =
    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\nrate_hz = 1000\n"
    "[channel speed]\nchannel = 0\nquantity = speed\n"
    "[channel drag]\nchannel = 1\nquantity = drag\n"
    "[channel trim]\nchannel = 5\nquantity = trim\n";

static int
setup(void **state)
{
	memset(&fk, 0, sizeof fk);
	fk.flags = SDF_CMD_READ | SDF_READABLE;
	fk.maxdata = 0xffff;
	if (pipe(fk.pipefd) != 0)
		return -1;
	/* always readable for poll(); read() is the fake's */
	if (write(fk.pipefd[1], "x", 1) != 1)
		return -1;
	return 0;
}

static int
teardown(void **state)
{
	close(fk.pipefd[0]);
	close(fk.pipefd[1]);
	return 0;
}

static struct daq_source *
open_src(void)
{
	struct daq_config cfg;
	struct daq_source *s;
	struct util_err e;
	char buf[600];

	assert_int_equal(daq_config_parse(conf, "fake.conf", &cfg, &e), 0);
	if (daq_comedi_open(&cfg, &s, &e) != 0)
		fail_msg("%s", util_err_str(&e, buf, sizeof buf));
	return s;
}

/* counts of scan k, channel c, laid out as the board writes them */
static uint32_t
val(int k, int c)
{
	return (uint32_t)(1000 * (c + 1) + 37 * k) + (fk.maxdata > 0xffff ? 0x100000u : 0u);
}

static void
fill(int scans, int bytes)
{
	int k, c;

	fk.data_len = 0;
	for (k = 0; k < scans; k++)
		for (c = 0; c < 3; c++) {
			if (bytes == 2) {
				sampl_t v = (sampl_t)val(k, c);
				memcpy(fk.data + fk.data_len, &v, 2);
			} else {
				lsampl_t v = val(k, c);
				memcpy(fk.data + fk.data_len, &v, 4);
			}
			fk.data_len += (size_t)bytes;
		}
}

static void
add(int err, size_t n)
{
	fk.script[fk.nsteps].err = err;
	fk.script[fk.nsteps].n = n;
	fk.nsteps++;
}

/* Read until the script is used up; returns scans read, checks every count. */
static int
drain(struct daq_source *s, int *flags_seen)
{
	uint32_t buf[64 * 3];
	int64_t first;
	int total = 0, flags, guard = 0, c;
	long n;

	*flags_seen = 0;
	while (fk.step < fk.nsteps && guard++ < 200) {
		n = daq_source_read(s, buf, 64, &first, &flags, NULL);
		assert_true(n >= 0);
		assert_int_equal(first, -1);
		*flags_seen |= flags;
		for (long k = 0; k < n; k++)
			for (c = 0; c < 3; c++)
				assert_int_equal(buf[k * 3 + c], val(total + (int)k, c));
		total += (int)n;
	}
	return total;
}

/* ---- cases ---- */

static void
timing_accepted(void **state)
{
	struct daq_source *s = open_src();

	/* 1e6 ns asked (1 / 1000 Hz), the board's 300 ns steps give 1000200 ns; tested twice */
	assert_int_equal(fk.asked_ns, 1000000);
	assert_non_null(strstr(s->info.timing, "asked 1000000 ns a scan"));
	assert_int_equal(fk.test_calls, 2);	/* adjusted, then accepted */
	assert_int_equal(s->info.scan_period_ns, 1000200);
	assert_int_equal(s->info.sample_bytes, 2);
	assert_int_equal(s->info.nchan, 3);
	assert_int_equal(s->info.ch[2].maxdata, 0xffff);
	assert_true(s->info.ch[0].range_min == -10.0 && s->info.ch[0].range_max == 10.0);
	assert_string_equal(s->info.ch[0].converter, "linear");
	assert_non_null(strstr(s->info.timing, "scan_begin TRIG_TIMER 1000200"));
	assert_non_null(strstr(s->info.timing, "stop TRIG_NONE"));
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(fk.command_calls, 1);
	assert_int_equal(fk.stop_src_seen, TRIG_NONE);	/* continuous */
	assert_int_equal(s->ops->poll_fd(s), fk.pipefd[0]);
	daq_source_close(s);
	assert_true(fk.cancel_calls >= 1);
}

static void
timing_follow(void **state)
{
	struct daq_source *s;

	fk.follow = 1;
	s = open_src();
	/* 1e6/3 = 333333 ns a conversion, rounded to 333600; a scan is 3 of them */
	assert_int_equal(s->info.scan_period_ns, 3 * 333600);
	assert_int_equal(s->info.convert_period_ns, 333600);
	daq_source_close(s);
}

static void
partial_scans_2byte(void **state)
{
	struct daq_source *s = open_src();
	int flags;

	fill(10, 2);	/* 60 bytes, scans of 6 */
	add(0, 4);	/* part of scan 0 */
	add(0, 7);	/* 11 bytes so far: scan 0 and 5 bytes of scan 1 */
	add(0, 1);
	add(0, 13);
	add(0, 35);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(drain(s, &flags), 10);
	assert_int_equal(flags, 0);
	daq_source_close(s);
}

static void
partial_scans_4byte(void **state)
{
	struct daq_source *s;
	int flags;

	fk.flags |= SDF_LSAMPL;
	fk.maxdata = 0xffffff;
	s = open_src();
	assert_int_equal(s->info.sample_bytes, 4);
	fill(8, 4);	/* 96 bytes, scans of 12 */
	add(0, 3);
	add(0, 3);
	add(0, 17);
	add(0, 1);
	add(0, 72);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(drain(s, &flags), 8);
	daq_source_close(s);
}

static void
eintr_eagain_keep_partial(void **state)
{
	struct daq_source *s = open_src();
	int flags;

	fill(4, 2);
	add(0, 5);		/* a partial scan is pending ... */
	add(EINTR, 0);		/* ... across an interrupted read ... */
	add(EAGAIN, 0);		/* ... and an empty one */
	add(0, 19);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(drain(s, &flags), 4);
	assert_int_equal(flags, 0);
	daq_source_close(s);
}

static void
epipe_is_overrun(void **state)
{
	struct daq_source *s = open_src();
	int flags;

	fill(5, 2);
	add(0, 18);		/* 3 scans delivered before the overrun */
	add(EPIPE, 0);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(drain(s, &flags), 3);
	assert_true(flags & DAQ_READ_OVERRUN);
	assert_int_equal(fk.cancel_calls, 1);
	assert_int_equal(s->ops->poll_fd(s), -1);	/* stopped: the caller restarts */
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(fk.command_calls, 2);
	daq_source_close(s);
}

static void
zero_read_is_end(void **state)
{
	struct daq_source *s = open_src();
	int flags;

	fill(2, 2);
	add(0, 12);
	add(0, 0);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(drain(s, &flags), 2);
	assert_true(flags & DAQ_READ_STOPPED);
	daq_source_close(s);
}

static void
open_failure_named(void **state)
{
	struct daq_config cfg;
	struct daq_source *s;
	struct util_err e;
	char buf[600];

	fk.open_fails = 1;
	assert_int_equal(daq_config_parse(conf, "fake.conf", &cfg, &e), 0);
	assert_int_equal(daq_comedi_open(&cfg, &s, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "/dev/comedi-fake"));
	assert_non_null(strstr(buf, "No such file"));
	assert_string_equal(e.field, "daq.device");
}

/*
 * The board's refusals of a channel name the key's own line, as
 * tankd.conf(5) says, not the [channel] header's (they did until T35):
 * no maxdata is the channel key's, a range the board has not (the fake
 * has range 0 alone) the range key's, 32-bit maxdata on 2-byte samples
 * the channel key's.  The keys sit below another key so that the
 * header's line differs from theirs.
 */
static void
refusal_at(const char *text, int line, const char *field)
{
	struct daq_config cfg;
	struct daq_source *s;
	struct util_err e;
	char buf[UTIL_ERR_STR_LEN];

	assert_int_equal(daq_config_parse(text, "fake.conf", &cfg, &e), 0);
	assert_int_equal(daq_comedi_open(&cfg, &s, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	if (e.line != line || strcmp(e.field, field) != 0)
		fail_msg("wanted line %d field %s: %s", line, field, buf);
	assert_string_equal(e.file, "fake.conf");
}

static void
board_refusals_name_key_lines(void **state)
{
	static const char two[] =
	    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\n"
	    "[channel speed]\nquantity = speed\nchannel = 0\n"	/* lines 4-6 */
	    "[channel drag]\nquantity = drag\nchannel = 1\nrange = 3\n";	/* lines 7-10 */
	static const char one[] =
	    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\n"
	    "[channel speed]\nquantity = speed\nchannel = 0\n";

	refusal_at(two, 10, "range");
	fk.maxdata = 0;
	refusal_at(one, 6, "channel");
	fk.maxdata = 0x1ffff;	/* no SDF_LSAMPL: 2-byte samples */
	refusal_at(one, 6, "channel");
}

/*
 * kernel_buffer_bytes (tankd.conf(5)): given, comedi_set_buffer_size is
 * asked for it at each start; 0, the default, leaves the driver's size
 * alone (no call).
 */
static void
kernel_buffer_asked(void **state)
{
	static const char big[] =
	    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\nkernel_buffer_bytes = 1048576\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\n";
	struct daq_config cfg;
	struct daq_source *s;
	struct util_err e;

	s = open_src();
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(fk.bufsize_calls, 0);
	daq_source_close(s);
	assert_int_equal(daq_config_parse(big, "fake.conf", &cfg, &e), 0);
	assert_int_equal(daq_comedi_open(&cfg, &s, &e), 0);
	assert_int_equal(daq_source_start(s, NULL), 0);
	assert_int_equal(fk.bufsize_calls, 1);
	assert_int_equal(fk.bufsize, 1048576);
	daq_source_close(s);
}

/* A board that accepts a command with no scan period is refused, at rate_hz's line. */
static void
zero_period_refused(void **state)
{
	static const char text[] =
	    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\nrate_hz = 1000\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\n";
	struct daq_config cfg;
	struct daq_source *s;
	struct util_err e;

	fk.zero_timer = 1;
	assert_int_equal(daq_config_parse(text, "fake.conf", &cfg, &e), 0);
	assert_int_equal(daq_comedi_open(&cfg, &s, &e), -1);
	assert_int_equal(e.line, 4);
	assert_string_equal(e.field, "daq.rate_hz");
	assert_non_null(strstr(e.msg, "zero scan period"));
}

/*
 * The period a board accepts is what tankd stores (it only logs that it
 * differs from the asked one), so the readers must take it: at 1 Hz,
 * tankd's slowest rate_hz, the fake's 300 ns timer steps round the asked
 * 1e9 ns up to 1000000200 ns (1e9 = 3333333 x 300 + 100), which run_row
 * refused as no recording while its cap was 1 s.
 */
static void
slow_rate_period_read_back(void **state)
{
	static const char slow[] =
	    "[daq]\nsource = comedi\ndevice = /dev/comedi-fake\nrate_hz = 1\n"
	    "silence_timeout_s = 10\n"
	    "[channel speed]\nchannel = 0\nquantity = speed\n";
	struct daq_config cfg;
	struct daq_source *s;
	struct db_session ses;
	struct db_run r, got;
	struct db *db;
	struct util_err e;
	char dir[] = "/tmp/test_comedi.XXXXXX", path[64], cmd[100], buf[600];
	int64_t sid, rid;

	assert_int_equal(daq_config_parse(slow, "fake.conf", &cfg, &e), 0);
	if (daq_comedi_open(&cfg, &s, &e) != 0)
		fail_msg("%s", util_err_str(&e, buf, sizeof buf));
	assert_int_equal(fk.asked_ns, 1000000000);
	assert_int_equal(s->info.scan_period_ns, 1000000200);
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof path, "%s/t.db", dir);
	assert_int_equal(db_open(path, DB_OPEN_CREATE, 0, &db, NULL), 0);
	memset(&ses, 0, sizeof ses);
	ses.water_temperature_c = ses.scale = NAN;
	assert_int_equal(db_session_create(db, &ses, &sid, NULL), 0);
	memset(&r, 0, sizeof r);
	r.session_id = sid;
	r.scan_period_ns = s->info.scan_period_ns;
	r.convert_period_ns = s->info.convert_period_ns;
	r.nominal_speed_mps = r.measured_speed_mps = r.wait_s = NAN;
	snprintf(r.source, sizeof r.source, "%s", s->info.name);
	assert_int_equal(db_run_open(db, &r, &rid, NULL, NULL), 0);
	assert_int_equal(db_run_close(db, rid, DB_RUN_OK, 10, NAN, NULL), 0);
	if (db_run_get(db, rid, &got, &e) != 0)
		fail_msg("the run tankd stored is refused: %s", util_err_str(&e, buf, sizeof buf));
	assert_int_equal(got.scan_period_ns, 1000000200);
	assert_int_equal(got.scan_count, 10);
	db_close(db);
	daq_source_close(s);
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

/* Raw 0 and maxdata from the board become clip events through the pipeline. */
static void
clipping_recorded(void **state)
{
	struct daq_source *s = open_src();
	struct daq_pipe_opts o;
	struct daq_pipe *p;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session ses;
	struct daq_done d;
	struct db *db;
	struct db_event *ev;
	uint32_t buf[64 * 3], req, rreq = 0, creq = 0;
	char dir[] = "/tmp/test_comedi.XXXXXX", path[64], cmd[100];
	size_t nev, i;
	int64_t first;
	int flags, k, c, clips = 0, summaries = 0;
	long n;

	assert_non_null(rq);
	fk.data_len = 0;
	for (k = 0; k < 6; k++)
		for (c = 0; c < 3; c++) {
			sampl_t v = (sampl_t)(c == 1 && k == 2 ? 0 : c == 2 && k >= 3 ? 0xffff : 1000 + k);
			memcpy(fk.data + fk.data_len, &v, 2);
			fk.data_len += 2;
		}
	add(0, fk.data_len);
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof path, "%s/t.db", dir);
	memset(&o, 0, sizeof o);
	o.db_path = path;
	o.nchan = 3;
	o.scan_period_ns = s->info.scan_period_ns;
	o.commit_interval_s = 1;
	o.buffer_s = 10;
	assert_int_equal(daq_pipe_open(&o, &p, NULL), 0);
	memset(&ses, 0, sizeof ses);
	ses.water_temperature_c = ses.scale = NAN;
	assert_int_equal(daq_pipe_session(p, &ses, &req, NULL), 0);
	rq->run.scan_period_ns = s->info.scan_period_ns;
	rq->run.nominal_speed_mps = rq->run.measured_speed_mps = rq->run.wait_s = NAN;
	rq->nch = 3;
	for (c = 0; c < 3; c++) {
		snprintf(rq->ch[c].name, sizeof rq->ch[c].name, "c%d", c);
		snprintf(rq->ch[c].quantity, sizeof rq->ch[c].quantity, "x");
		rq->ch[c].range_min = s->info.ch[c].range_min;
		rq->ch[c].range_max = s->info.ch[c].range_max;
		rq->ch[c].maxdata = s->info.ch[c].maxdata;
		rq->ch[c].sample_bytes = s->info.sample_bytes;
		snprintf(rq->ch[c].converter, sizeof rq->ch[c].converter, "%s", s->info.ch[c].converter);
		rq->ch[c].zero_volts = NAN;
	}
	assert_int_equal(daq_pipe_run_open(p, rq, &rreq, NULL), 0);
	free(rq);
	assert_int_equal(daq_source_start(s, NULL), 0);
	n = daq_source_read(s, buf, 64, &first, &flags, NULL);
	assert_int_equal(n, 6);
	daq_pipe_scans(p, buf, (size_t)n, first, NULL);
	assert_int_equal(daq_pipe_run_close(p, NULL, &creq, NULL), 0);
	for (k = 0; k < 200; k++) {
		struct pollfd pfd = { daq_pipe_done_fd(p), POLLIN, 0 };
		int got = 0;
		while (daq_pipe_done_next(p, &d) == 1)
			if (d.req == creq)
				got = 1;
		if (got)
			break;
		poll(&pfd, 1, 50);
	}
	daq_pipe_close(p, NULL);
	daq_source_close(s);
	assert_int_equal(db_open(path, DB_OPEN_READONLY, 0, &db, NULL), 0);
	assert_int_equal(db_event_list(db, 0, 0, &ev, &nev, NULL), 0);
	for (i = 0; i < nev; i++) {
		if (strcmp(ev[i].kind, "clip") == 0 && strstr(ev[i].detail, "of the run") != NULL) {
			summaries++;
			continue;
		}
		if (strcmp(ev[i].kind, "clip") == 0) {
			clips++;
			if (ev[i].channel_idx == 1)
				assert_int_equal(ev[i].scan, 2);
			else {
				assert_int_equal(ev[i].channel_idx, 2);
				assert_int_equal(ev[i].scan, 3);
			}
		}
	}
	assert_int_equal(clips, 2);
	assert_int_equal(summaries, 2);
	free(ev);
	db_close(db);
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	assert_int_equal(system(cmd), 0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(timing_accepted, setup, teardown),
		cmocka_unit_test_setup_teardown(timing_follow, setup, teardown),
		cmocka_unit_test_setup_teardown(partial_scans_2byte, setup, teardown),
		cmocka_unit_test_setup_teardown(partial_scans_4byte, setup, teardown),
		cmocka_unit_test_setup_teardown(eintr_eagain_keep_partial, setup, teardown),
		cmocka_unit_test_setup_teardown(epipe_is_overrun, setup, teardown),
		cmocka_unit_test_setup_teardown(zero_read_is_end, setup, teardown),
		cmocka_unit_test_setup_teardown(open_failure_named, setup, teardown),
		cmocka_unit_test_setup_teardown(board_refusals_name_key_lines, setup, teardown),
		cmocka_unit_test_setup_teardown(kernel_buffer_asked, setup, teardown),
		cmocka_unit_test_setup_teardown(zero_period_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(clipping_recorded, setup, teardown),
		cmocka_unit_test_setup_teardown(slow_rate_period_read_back, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
