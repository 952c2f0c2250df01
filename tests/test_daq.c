/*
 * test_daq.c - the acquisition pieces without a daemon: config parsing
 * and its error messages, the control protocol parser, the carriage
 * profile, the response table, and the pipeline's sample accounting
 * (exact scan counts, even spacing, nothing duplicated or missing), under
 * a slowed-down writer, under an overrun, with clipping, and the block
 * layout that makes replays identical.
 *
 * The pipeline cases feed synthetic scans whose every count is a known
 * function of (scan, channel), so any lost, duplicated or shifted sample
 * shows as a wrong value at its index.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <poll.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "common/util.h"
#include "daq/carriage.h"
#include "daq/config.h"
#include "daq/pipeline.h"
#include "daq/proto.h"
#include "daq/ring.h"
#include "daq/response.h"
#include "daq/source.h"
#include "db/db.h"
#include "db/db_internal.h"

/*
 * malloc as linked into the modules (test_daq.ldflags: -Wl,--wrap=malloc):
 * it fails once for a request of malloc_fail_bytes when that is armed, so a
 * test can refuse the one allocation it means (the completion queue's
 * growth) and nothing else.
 */
void *__real_malloc(size_t n);
void *__wrap_malloc(size_t n);
static size_t malloc_fail_bytes;

void *
__wrap_malloc(size_t n)
{
	size_t want = __atomic_load_n(&malloc_fail_bytes, __ATOMIC_SEQ_CST);

	if (want != 0 && n == want &&
	    __atomic_compare_exchange_n(&malloc_fail_bytes, &want, 0, 0,
	    __ATOMIC_SEQ_CST, __ATOMIC_SEQ_CST))
		return NULL;
	return __real_malloc(n);
}

/* ---- config ---- */

static const char good_conf[] =
    "[daq]\nsource = sim\nrate_hz = 500\ncommit_interval_s = 0.5\n"
    "[storage]\ndatabase = /tmp/x.db\n"
    "[control]\nsocket = /tmp/x.sock\nmode = 0640\n"
    "[sim]\nresponse = resp.csv\ntime_scale = 10\n"
    "[channel speed]\nchannel = 0\nquantity = speed\n"
    "[channel drag]\nchannel = 3\nrange = 1\nquantity = drag\naref = diff\nzero = no\n"
    "[channel trim]\nchannel = 2\nquantity = trim\n";

static void
config_good(void **state)
{
	struct daq_config c;
	struct util_err e;
	char u[16];

	assert_int_equal(daq_config_parse(good_conf, "/etc/t/tankd.conf", &c, &e), 0);
	assert_int_equal(c.nch, 3);
	assert_string_equal(c.ch[1].name, "drag");
	assert_int_equal(c.ch[1].comedi_channel, 3);
	assert_int_equal(c.ch[1].range, 1);
	assert_string_equal(c.ch[1].aref, "diff");
	assert_int_equal(c.socket_mode, 0640);
	assert_string_equal(c.sim_response, "/etc/t/resp.csv");	/* relative to the file */
	assert_true(fabs(c.rate_hz - 500) < 1e-12);
	/* zero: by quantity unless given */
	assert_int_equal(daq_channel_zeroed(&c.ch[0]), 1);
	assert_int_equal(daq_channel_zeroed(&c.ch[1]), 0);
	assert_int_equal(daq_channel_zeroed(&c.ch[2]), 0);
	assert_int_equal(c.ch[2].line, 22);
	/* daq.on_overrun: restart unless told */
	assert_int_equal(c.on_overrun, DAQ_OVERRUN_RESTART);
	{
		char t[sizeof good_conf + 64];
		snprintf(t, sizeof t, "[daq]\non_overrun = stop\n%s", good_conf + 6);
		assert_int_equal(daq_config_parse(t, "/etc/t/tankd.conf", &c, &e), 0);
		assert_int_equal(c.on_overrun, DAQ_OVERRUN_STOP);
		assert_string_equal(daq_overrun_policy_name(c.on_overrun), "stop");
	}
	daq_unit_suffix("m/s", u, sizeof u);
	assert_string_equal(u, "mps");
	daq_unit_suffix("N", u, sizeof u);
	assert_string_equal(u, "n");
	daq_unit_suffix("deg", u, sizeof u);
	assert_string_equal(u, "deg");
}

/*
 * inih takes "key: value" as "key = value" (tankd.conf(5) says so): good_conf
 * with every " = " written ": " (and one "key:value" without blanks) is the
 * same configuration, byte for byte of struct daq_config, key lines
 * included; so that a change of INI reader keeps it deliberately.  Both
 * start from daq_config_defaults' memset, so padding compares too.
 */
static void
config_colon(void **state)
{
	static struct daq_config a, b;
	char t[sizeof good_conf + 16], *q;
	struct util_err e;
	size_t i, j;

	for (i = j = 0; good_conf[i]; i++)
		if (strncmp(good_conf + i, " = ", 3) == 0) {
			t[j++] = ':';
			t[j++] = ' ';
			i += 2;
		} else
			t[j++] = good_conf[i];
	t[j] = '\0';
	assert_null(strstr(t, " = "));
	/* "rate_hz: 500" as "rate_hz:500" */
	q = strstr(t, "rate_hz: ");
	assert_non_null(q);
	memmove(q + 8, q + 9, strlen(q + 9) + 1);
	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	assert_int_equal(daq_config_parse(good_conf, "/etc/t/tankd.conf", &a, &e), 0);
	if (daq_config_parse(t, "/etc/t/tankd.conf", &b, &e) != 0) {
		char buf[UTIL_ERR_STR_LEN];
		fail_msg("'key: value' refused: %s", util_err_str(&e, buf, sizeof buf));
	}
	assert_int_equal(b.nch, 3);
	assert_true(fabs(b.rate_hz - 500) < 1e-12);
	assert_int_equal(b.ch[1].range_line, a.ch[1].range_line);
	assert_true(memcmp(&a, &b, sizeof a) == 0);
}

struct bad { const char *text; int line; const char *field; const char *msg; };

static void
config_bad(void **state)
{
	static const struct bad cases[] = {
		{ "[daq]\nsource = sim\nrate_hz = fast\n", 3, "daq.rate_hz", "not a number" },
		{ "[daq]\nsourse = sim\n", 2, "sourse", "unknown key" },
		{ "[daq]\nsource = usb\n", 2, "daq.source", "not one of" },
		{ "[bogus]\nx = 1\n", 2, "bogus", "unknown section" },
		{ "[control]\nmode = 0666\n", 2, "control.mode", "other users" },
		{ "[control]\nmode = 9\n", 2, "control.mode", "octal" },
		{ "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\n"
		  "[channel a]\nchannel = 1\n", 7, "channel", "given twice in [channel a] (line 4 too)" },
		{ "[sim]\nresponse = r.csv\n[channel a]\nquantity = drag\n", 3, "channel",
		  "needs channel" },
		{ "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\n"
		  "[channel b]\nchannel = 0\nquantity = trim\n", 7, "channel", "already used" },
		{ "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nchannel = 1\n", 5, "channel",
		  "twice" },
		{ "[channel a]\nchannel = 0\nquantity = drag\n", 0, "sim.response", "response table" },
		{ "[sim]\nresponse = r.csv\n", 0, "", "no [channel" },
		{ "[sim]\nresponse = r.csv\n[channel 9x]\nchannel = 0\n", 4, "channel 9x",
		  "[channel NAME]" },
		{ "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\nzero = maybe\n",
		  6, "channel a.zero", "yes or no" },
		{ "[daq]\nrate_hz = 0.5\n", 2, "daq.rate_hz", "outside" },
		{ "[daq]\nsource = comedi\non_overrun = retry\n", 3, "daq.on_overrun",
		  "'retry' is neither restart nor stop" },
		{ "[daq]\non_overrun = Stop\n", 2, "daq.on_overrun", "neither restart nor stop" },
		{ "[daq]\ncommit_interval_s = 0.01\nrate_hz = 10\n[sim]\nresponse = r\n"
		  "[channel a]\nchannel = 0\nquantity = x\n", 2, "daq.commit_interval_s",
		  "0.01 s is shorter than one scan" },
		/* two keys weighed: the line of the one at fault, or its default said */
		{ "[daq]\ncommit_interval_s = 2\nbuffer_s = 3\n[sim]\nresponse = r\n"
		  "[channel a]\nchannel = 0\nquantity = x\n", 3, "daq.buffer_s",
		  "3 s must hold at least two commit intervals (4 s)" },
		{ "[daq]\ncommit_interval_s = 20\n[sim]\nresponse = r\n"
		  "[channel a]\nchannel = 0\nquantity = x\n", 0, "daq.buffer_s",
		  "30 s (the default) must hold" },
		/* a board's timeout under 5 scan periods: given (its line), or the default 2 s */
		{ "[daq]\nsource = comedi\nrate_hz = 10\nsilence_timeout_s = 0.4\n"
		  "[channel a]\nchannel = 0\nquantity = x\n", 4, "daq.silence_timeout_s",
		  "0.4 s is under 5 scan periods at 10 Hz" },
		{ "[daq]\nsource = comedi\nrate_hz = 2\n[channel a]\nchannel = 0\nquantity = x\n",
		  0, "daq.silence_timeout_s", "2 s (the default) is under 5 scan periods" },
	};
	struct daq_config c;
	struct util_err e;
	char buf[600];
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(cases); i++) {
		util_err_clear(&e);
		if (daq_config_parse(cases[i].text, "bad.conf", &c, &e) == 0)
			fail_msg("case %zu accepted", i);
		util_err_str(&e, buf, sizeof buf);
		if (strcmp(e.file, "bad.conf") != 0 || e.line != cases[i].line ||
		    strcmp(e.field, cases[i].field) != 0 || strstr(e.msg, cases[i].msg) == NULL)
			fail_msg("case %zu: got '%s' (line %d, field '%s')", i, buf, e.line, e.field);
	}
}

/*
 * Every numeric key's range as tankd.conf(5) states it (the reference:
 * the page's "LO to HI" of each key, not the code's table): both ends
 * are taken, and a value just outside either end (a relative step of
 * 1e-9, or 1 for a whole number) is refused, naming the file, the key's
 * line and the key, with the range the page gives.  config_bad had one
 * end of one key (rate_hz = 0.5): an end moved in the code, or one check
 * dropped, went through every test.
 */
struct key_range {
	const char *section, *key;
	double lo, hi;
	int whole;		/* a whole number: steps of 1 */
	const char *extra;	/* lines that let the ends through the cross-key checks */
};

/* text of a file with KEY = VAL on line 2 of its section, the rest valid */
static void
range_text(char *buf, size_t len, const struct key_range *k, const char *val)
{
	int chan = strcmp(k->section, "channel a") == 0;

	if (chan)
		snprintf(buf, len, "[channel a]\n%s = %s\nquantity = drag\n%s[sim]\nresponse = r.csv\n",
		    k->key, val, strcmp(k->key, "channel") ? "channel = 0\n" : "");
	else
		snprintf(buf, len, "[%s]\n%s = %s\n%s[sim]\nresponse = r.csv\n"
		    "[channel a]\nchannel = 0\nquantity = drag\n", k->section, k->key, val,
		    k->extra ? k->extra : "");
}

static void
range_ok(const struct key_range *k, double v)
{
	struct daq_config c;
	struct util_err e;
	char text[600], val[40], buf[UTIL_ERR_STR_LEN];

	snprintf(val, sizeof val, k->whole ? "%.0f" : "%.17g", v);
	range_text(text, sizeof text, k, val);
	util_err_clear(&e);
	if (daq_config_parse(text, "r.conf", &c, &e) != 0)
		fail_msg("%s.%s = %s (inside the page's %g to %g) refused: %s", k->section, k->key,
		    val, k->lo, k->hi, util_err_str(&e, buf, sizeof buf));
}

static void
range_bad(const struct key_range *k, double v)
{
	struct daq_config c;
	struct util_err e;
	char text[600], val[40], buf[UTIL_ERR_STR_LEN], field[64], want[64];

	snprintf(val, sizeof val, k->whole ? "%.0f" : "%.17g", v);
	range_text(text, sizeof text, k, val);
	snprintf(field, sizeof field, "%s.%s", k->section, k->key);
	if (k->whole)
		snprintf(want, sizeof want, "is outside %.0f..%.0f", k->lo, k->hi);
	else
		snprintf(want, sizeof want, "is outside %g..%g", k->lo, k->hi);
	util_err_clear(&e);
	if (daq_config_parse(text, "r.conf", &c, &e) == 0)
		fail_msg("%s = %s (outside the page's %g to %g) accepted", field, val, k->lo, k->hi);
	util_err_str(&e, buf, sizeof buf);
	if (strcmp(e.file, "r.conf") != 0 || e.line != 2 || strcmp(e.field, field) != 0 ||
	    strstr(e.msg, want) == NULL)
		fail_msg("%s = %s: got '%s' (line %d, field '%s'), want line 2 and '%s'", field, val,
		    buf, e.line, e.field, want);
}

static void
config_key_ranges(void **state)
{
	static const struct key_range keys[] = {
		{ "daq", "subdevice", 0, 255, 1, NULL },
		{ "daq", "rate_hz", 1, 1e6, 0, NULL },
		/* two commit intervals in the buffer, one scan in an interval */
		{ "daq", "buffer_s", 0.05, 3600, 0, "[daq]\ncommit_interval_s = 0.02\n" },
		{ "daq", "commit_interval_s", 0.01, 60, 0, "[daq]\nbuffer_s = 120\n" },
		{ "daq", "silence_timeout_s", 0.1, 600, 0, NULL },
		{ "daq", "kernel_buffer_bytes", 0, 1073741824, 1, NULL },
		{ "storage", "calib_max_age_days", 0, 36500, 0, NULL },
		{ "tank", "length_m", 1, 10000, 0, NULL },
		{ "tank", "max_speed_mps", 0.1, 100, 0, NULL },
		{ "tank", "max_accel_mps2", 0.01, 100, 0, NULL },
		{ "tank", "pre_s", 0, 600, 0, NULL },
		{ "tank", "post_s", 0, 600, 0, NULL },
		{ "tank", "zero_s", 0.01, 600, 0, NULL },
		{ "sim", "time_scale", 0.01, 10000, 0, NULL },
		{ "sim", "lag_s", 0, 60, 0, NULL },
		{ "sim", "static_trim_deg", -30, 30, 0, NULL },
		{ "sim", "water_temperature_c", -2, 40, 0, NULL },
		{ "debug", "writer_delay_ms", 0, 60000, 1, NULL },
		{ "debug", "session_delay_ms", 0, 60000, 1, NULL },
		{ "channel a", "channel", 0, 4095, 1, NULL },
		{ "channel a", "range", 0, 255, 1, NULL },
		{ "channel a", "sim_noise", 0, 1e6, 0, NULL },
		{ "channel a", "sim_offset_v", -100, 100, 0, NULL },
	};
	size_t i;

	for (i = 0; i < UTIL_ARRAY_LEN(keys); i++) {
		const struct key_range *k = &keys[i];
		double below = k->whole ? k->lo - 1 : k->lo == 0 ? -1e-9 :
		    k->lo * (k->lo > 0 ? 1 - 1e-9 : 1 + 1e-9);
		double above = k->whole ? k->hi + 1 : k->hi * (1 + 1e-9);

		range_ok(k, k->lo);
		range_ok(k, k->hi);
		range_bad(k, below);
		range_bad(k, above);
	}
}

struct page_case {
	const char *text;
	int line;		/* 0: accepted */
	const char *field, *msg;
};

/*
 * The other limits tankd.conf(5) states, at their ends: the two keys
 * weighed against each other (commit_interval_s at least one scan period,
 * buffer_s two commit intervals unless writer_delay_ms, a comedi
 * silence_timeout_s 5 scan periods: each end exact in binary, 0.1 x 10 =
 * 1, 2 x 2 = 4, 0.5 x 10 = 5), the lengths (socket 107 bytes, group 63,
 * unit 15, quantity and NAME 31), 16 channels, the mode's 0777, seed and
 * session "from 0", replay rate "above 0 and at most 1e6".
 */
static void
config_page_limits(void **state)
{
	static char text[40][1200];
	char name[64], g64[80], u16[20], q32[40], s108[120], f33[64];
	struct page_case cases[40];
	struct daq_config c;
	struct util_err e;
	char buf[UTIL_ERR_STR_LEN];
	size_t n = 0, i;
	int k;

#define SIMTAIL "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\n"
#define CASE(L, F, M, ...) do { snprintf(text[n], sizeof text[n], __VA_ARGS__); \
	cases[n].text = text[n]; cases[n].line = (L); cases[n].field = (F); cases[n].msg = (M); \
	n++; } while (0)
	CASE(0, "", "", "[daq]\nrate_hz = 10\ncommit_interval_s = 0.1\n" SIMTAIL);
	CASE(3, "daq.commit_interval_s", "shorter than one scan at 10 Hz",
	    "[daq]\nrate_hz = 10\ncommit_interval_s = 0.0999999999\n" SIMTAIL);
	CASE(0, "", "", "[daq]\ncommit_interval_s = 2\nbuffer_s = 4\n" SIMTAIL);
	CASE(3, "daq.buffer_s", "must hold at least two commit intervals (4 s)",
	    "[daq]\ncommit_interval_s = 2\nbuffer_s = 3.999999999\n" SIMTAIL);
	CASE(0, "", "", "[daq]\ncommit_interval_s = 2\nbuffer_s = 3\n[debug]\nwriter_delay_ms = 1\n"
	    SIMTAIL);
	CASE(0, "", "", "[daq]\nsource = comedi\nrate_hz = 10\nsilence_timeout_s = 0.5\n"
	    "[channel a]\nchannel = 0\nquantity = x\n");
	CASE(4, "daq.silence_timeout_s", "under 5 scan periods at 10 Hz",
	    "[daq]\nsource = comedi\nrate_hz = 10\nsilence_timeout_s = 0.4999999999\n"
	    "[channel a]\nchannel = 0\nquantity = x\n");
	/* socket: the name and its directory, 107 and 108 bytes */
	memset(s108, 's', 107);
	s108[0] = '/';
	s108[107] = '\0';
	CASE(0, "", "", "[control]\nsocket = %s\n" SIMTAIL, s108);
	CASE(2, "control.socket", "(107 bytes)", "[control]\nsocket = %ss\n" SIMTAIL, s108);
	memset(g64, 'g', 63);
	g64[63] = '\0';
	CASE(0, "", "", "[control]\ngroup = %s\n" SIMTAIL, g64);
	CASE(2, "control.group", "longer than 63 characters", "[control]\ngroup = %sg\n" SIMTAIL, g64);
	memset(u16, 'u', 15);
	u16[15] = '\0';
	CASE(0, "", "", "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\nunit = %s\n",
	    u16);
	CASE(6, "channel a.unit", "longer than 15 characters",
	    "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = drag\nunit = %su\n", u16);
	memset(q32, 'q', 31);
	q32[31] = '\0';
	CASE(0, "", "", "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = %s\n", q32);
	CASE(5, "channel a.quantity", "at most 31",
	    "[sim]\nresponse = r.csv\n[channel a]\nchannel = 0\nquantity = %sq\n", q32);
	CASE(0, "", "", "[sim]\nresponse = r.csv\n[channel %s]\nchannel = 0\nquantity = x\n", q32);
	snprintf(f33, sizeof f33, "channel %sq", q32);
	/* a refused header is said at its first key, as config_bad has it */
	CASE(4, f33, "at most 31",
	    "[sim]\nresponse = r.csv\n[channel %sq]\nchannel = 0\nquantity = x\n", q32);
	/* the mode: no bit for others, nothing above 0777 */
	CASE(0, "", "", "[control]\nmode = 0770\n" SIMTAIL);
	CASE(2, "control.mode", "other users", "[control]\nmode = 0771\n" SIMTAIL);
	CASE(2, "control.mode", "not an octal file mode", "[control]\nmode = 01770\n" SIMTAIL);
	CASE(0, "", "", "[sim]\nseed = 0\n" SIMTAIL);
	CASE(2, "sim.seed", "-1 is outside 0..", "[sim]\nseed = -1\n" SIMTAIL);
	CASE(0, "", "", "[replay]\nsession = 0\n" SIMTAIL);
	CASE(2, "replay.session", "-1 is outside 0..", "[replay]\nsession = -1\n" SIMTAIL);
	CASE(0, "", "", "[replay]\nrate = 1e6\n" SIMTAIL);
	CASE(0, "", "", "[replay]\nrate = 1e-300\n" SIMTAIL);
	CASE(2, "replay.rate", "up to 1e6", "[replay]\nrate = 1000000.001\n" SIMTAIL);
	CASE(2, "replay.rate", "up to 1e6", "[replay]\nrate = 0\n" SIMTAIL);
#undef CASE
#undef SIMTAIL
	for (i = 0; i < n; i++) {
		util_err_clear(&e);
		k = daq_config_parse(cases[i].text, "p.conf", &c, &e);
		util_err_str(&e, buf, sizeof buf);
		if (cases[i].line == 0) {
			if (k != 0)
				fail_msg("case %zu refused: %s", i, buf);
			continue;
		}
		if (k == 0)
			fail_msg("case %zu accepted", i);
		if (strcmp(e.file, "p.conf") != 0 || e.line != cases[i].line ||
		    strcmp(e.field, cases[i].field) != 0 || strstr(e.msg, cases[i].msg) == NULL)
			fail_msg("case %zu: got '%s' (line %d, field '%s')", i, buf, e.line, e.field);
	}
	/* at most 16 channels: the 17th header is refused (at its first key, line 52) */
	n = 0;
	n += (size_t)snprintf(text[0], sizeof text[0], "[sim]\nresponse = r.csv\n");
	for (k = 0; k < 17; k++) {
		snprintf(name, sizeof name, "[channel c%d]\nchannel = %d\nquantity = x\n", k, k);
		memcpy(text[0] + n, name, strlen(name) + 1);
		n += strlen(name);
		if (k == 15) {
			util_err_clear(&e);
			if (daq_config_parse(text[0], "p.conf", &c, &e) != 0)
				fail_msg("16 channels refused: %s", util_err_str(&e, buf, sizeof buf));
			assert_int_equal(c.nch, 16);
		}
	}
	util_err_clear(&e);
	assert_int_equal(daq_config_parse(text[0], "p.conf", &c, &e), -1);
	if (e.line != 52 || strcmp(e.field, "channel c16") != 0 || strstr(e.msg, "more than 16") == NULL)
		fail_msg("17 channels: got '%s' (line %d, field '%s')", util_err_str(&e, buf, sizeof buf),
		    e.line, e.field);
}

/*
 * zero's default as tankd.conf(5) gives it: yes except for trim and
 * temperature (a thermometer at rest reads the water, not an offset);
 * given, it is taken for any quantity.
 */
static void
config_zero_defaults(void **state)
{
	static const char text[] =
	    "[sim]\nresponse = r.csv\n"
	    "[channel a]\nchannel = 0\nquantity = drag\n"
	    "[channel b]\nchannel = 1\nquantity = trim\n"
	    "[channel c]\nchannel = 2\nquantity = temperature\n"
	    "[channel d]\nchannel = 3\nquantity = heave\n"
	    "[channel e]\nchannel = 4\nquantity = temperature\nzero = yes\n"
	    "[channel f]\nchannel = 5\nquantity = drag\nzero = no\n";
	static const int want[6] = { 1, 0, 0, 1, 1, 0 };
	struct daq_config c;
	struct util_err e;
	int i;

	assert_int_equal(daq_config_parse(text, "z.conf", &c, &e), 0);
	assert_int_equal(c.nch, 6);
	for (i = 0; i < 6; i++)
		if (daq_channel_zeroed(&c.ch[i]) != want[i])
			fail_msg("[channel %s] (%s): zeroed %d, want %d", c.ch[i].name, c.ch[i].quantity,
			    daq_channel_zeroed(&c.ch[i]), want[i]);
}

/* ---- control protocol ---- */

static void
proto_parse_ok(void **state)
{
	struct daq_msg m;
	char why[200], line[DAQ_PROTO_MAX_LINE];

	assert_int_equal(daq_proto_parse("run start speed=2.5 note=\"calm \\\"flat\\\" water\" "
	    "duration=auto", &m, why, sizeof why), 0);
	assert_string_equal(m.verb, "run");
	assert_string_equal(m.sub, "start");
	assert_int_equal(m.nargs, 3);
	assert_string_equal(daq_proto_get(&m, "speed"), "2.5");
	assert_string_equal(daq_proto_get(&m, "note"), "calm \"flat\" water");
	assert_null(daq_proto_get(&m, "kind"));
	assert_int_equal(daq_proto_parse("err no session", &m, why, sizeof why), 0);
	assert_string_equal(m.rest, "no session");
	/* formatting round-trips through the parser */
	snprintf(line, sizeof line, "ok");
	assert_int_equal(daq_proto_add(line, sizeof line, "note", "a=b \\ \"c\""), 0);
	assert_int_equal(daq_proto_add(line, sizeof line, "empty", ""), 0);
	assert_int_equal(daq_proto_add(line, sizeof line, "n", "42"), 0);
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), 0);
	assert_string_equal(daq_proto_get(&m, "note"), "a=b \\ \"c\"");
	assert_string_equal(daq_proto_get(&m, "empty"), "");
	assert_string_equal(daq_proto_get(&m, "n"), "42");
}

/*
 * A tab in a value (a note typed or pasted with one) travels as \t and is
 * what tankd stores; any other control character is refused by the writer,
 * never dropped from the note unseen (it was: "a\tb" arrived as "ab").
 */
static void
proto_tab_carried(void **state)
{
	struct daq_msg m;
	char why[200], line[DAQ_PROTO_MAX_LINE];

	assert_int_equal(daq_proto_parse("note text=\"heel\\t5 deg\"", &m, why, sizeof why), 0);
	assert_string_equal(daq_proto_get(&m, "text"), "heel\t5 deg");
	snprintf(line, sizeof line, "note");
	assert_int_equal(daq_proto_add(line, sizeof line, "text", "a\tb"), 0);
	assert_string_equal(line, "note text=\"a\\tb\"");
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), 0);
	assert_string_equal(daq_proto_get(&m, "text"), "a\tb");
	assert_int_equal(daq_proto_value_check("a\tb"), 0);
	assert_int_equal(daq_proto_value_check("two\r\nlines"), '\r');
	assert_int_equal(daq_proto_value_check("del\x7f"), 0x7f);
	snprintf(line, sizeof line, "note");
	assert_int_equal(daq_proto_add(line, sizeof line, "text", "a\nb"), -1);
	assert_string_equal(line, "note");
}

static void
proto_parse_bad(void **state)
{
	static const struct { const char *line; const char *why; } cases[] = {
		{ "", "empty" },
		{ "RUN start", "bad command word" },
		{ "run start speed=1 speed=2", "twice" },
		{ "run start note=\"open", "unterminated" },
		{ "run start note=\"x\"y", "after the closing quote" },
		{ "run start note=a\"b", "quote it" },
		{ "run start Speed=1", "bad key" },
		{ "run start speed=1 stop", "unexpected word" },
		{ "note text=\"a\\nb\"", "bad escape" },
		{ "note text=\"tab\there\"", "control character" },
	};
	struct daq_msg m;
	char why[200], big[DAQ_PROTO_MAX_LINE + 10], many[DAQ_PROTO_MAX_LINE];
	size_t i;
	int k;

	for (i = 0; i < UTIL_ARRAY_LEN(cases); i++) {
		why[0] = '\0';
		if (daq_proto_parse(cases[i].line, &m, why, sizeof why) == 0)
			fail_msg("'%s' accepted", cases[i].line);
		if (strstr(why, cases[i].why) == NULL)
			fail_msg("'%s': '%s'", cases[i].line, why);
	}
	memset(big, 'a', sizeof big - 1);
	big[sizeof big - 1] = '\0';
	assert_int_equal(daq_proto_parse(big, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than"));
	snprintf(many, sizeof many, "status");
	for (k = 0; k <= DAQ_PROTO_MAX_ARGS; k++)
		snprintf(many + strlen(many), sizeof many - strlen(many), " k%d=1", k);
	assert_int_equal(daq_proto_parse(many, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "more than"));
	{
		static const char *const keys[] = { "speed", NULL };
		assert_int_equal(daq_proto_parse("run start speed=1 sped=2", &m, why, sizeof why), 0);
		assert_int_equal(daq_proto_check_keys(&m, keys, why, sizeof why), -1);
		assert_non_null(strstr(why, "'sped'"));
	}
}

/*
 * A reply is whole or an error: a field that does not fit is never left
 * out of an "ok" (tankd's status reply once lost names, units and the
 * database path that way).  Replies may be longer than requests.
 */
static void
proto_reply_whole(void **state)
{
	static struct daq_reply r;
	static struct daq_msg m;
	static char big[DAQ_PROTO_MAX_REPLY + 10];
	char why[200];

	/* 3 KiB: more than a request may hold, read back whole as a reply */
	memset(big, 'n', 3000);
	big[3000] = '\0';
	daq_reply_init(&r);
	daq_reply_add(&r, "state", "idle");
	daq_reply_add(&r, "names", big);
	daq_reply_addf(&r, "rate_hz", "%d", 200);
	assert_int_equal(daq_reply_end(&r, "status"), 0);
	assert_int_equal(daq_proto_parse(r.line, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than 1023"));
	assert_int_equal(daq_proto_parse_reply(r.line, &m, why, sizeof why), 0);
	assert_int_equal(strlen(daq_proto_get(&m, "names")), 3000);
	assert_string_equal(daq_proto_get(&m, "rate_hz"), "200");
	assert_string_equal(daq_proto_show(&m, "lost"), "-");
	/* a field that cannot fit: the reply becomes an error naming it, later fields too */
	memset(big, 'x', sizeof big - 1);
	big[sizeof big - 1] = '\0';
	daq_reply_init(&r);
	daq_reply_add(&r, "state", "idle");
	daq_reply_add(&r, "writer_error", big);
	daq_reply_add(&r, "names", "a,b");
	assert_int_equal(daq_reply_end(&r, "status"), -1);
	assert_string_equal(r.line, "err status: reply longer than 16383 bytes at writer_error=");
	/* the same for a list, and for a formatted value vsnprintf would cut */
	{
		const char *items[3] = { big, "b", "c" };
		daq_reply_init(&r);
		daq_reply_list(&r, "units", items, 3);
		assert_int_equal(daq_reply_end(&r, "status"), -1);
		assert_non_null(strstr(r.line, "at units="));
		daq_reply_init(&r);
		daq_reply_addf(&r, "note", "%s", big);
		assert_int_equal(daq_reply_end(&r, "x"), -1);
		items[0] = "a";
		daq_reply_init(&r);
		daq_reply_list(&r, "units", items, 3);
		assert_int_equal(daq_reply_end(&r, "status"), 0);
		assert_string_equal(r.line, "ok units=a,b,c");
	}
	/* a request is still held to 1023 bytes, and its formatted values too */
	{
		char req[DAQ_PROTO_MAX_LINE * 2] = "note";
		assert_int_equal(daq_proto_add(req, sizeof req, "text", big + sizeof big - 1020), -1);
		assert_string_equal(req, "note");
		assert_int_equal(daq_proto_addf(req, sizeof req, "text", "%s", big), -1);
	}
	/*
	 * DEL or a line break in tankd's own state would make a line the
	 * parser refuses: shown as a blank (not a field "too long", not
	 * dropped unseen); a tab travels as \t.
	 */
	daq_reply_init(&r);
	daq_reply_add(&r, "database", "/a\177b");
	daq_reply_add(&r, "writer_error", "disk\nfull\tnow");
	assert_int_equal(daq_reply_end(&r, "status"), 0);
	assert_int_equal(daq_proto_parse_reply(r.line, &m, why, sizeof why), 0);
	assert_string_equal(daq_proto_get(&m, "database"), "/a b");
	assert_string_equal(daq_proto_get(&m, "writer_error"), "disk full\tnow");
	/*
	 * An error reply quotes the writer's message (a database path may
	 * hold a tab, a message a line break): "err run: %s" once sent the
	 * tab raw, and the client refused the line as a control character
	 * instead of showing the error.  Blanked as reply_err does.
	 */
	daq_reply_err(&r, "run: %s", "/data/a\tb.db: disk\nfull\177");
	assert_int_equal(daq_reply_end(&r, "run"), 0);
	assert_int_equal(daq_proto_parse_reply(r.line, &m, why, sizeof why), 0);
	assert_string_equal(m.verb, "err");
	assert_string_equal(m.rest, "run: /data/a b.db: disk full ");
}

/* The client's receive side: lines split anyhow across reads, refused whole. */
static void
proto_rx_take(void **state)
{
	static struct daq_rx rx;
	static struct daq_msg m;
	char why[200];

	memset(&rx, 0, sizeof rx);
	memcpy(rx.buf, "ok a=1\nok b", 11);
	rx.n = 11;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), 1);
	assert_string_equal(daq_proto_get(&m, "a"), "1");
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), 0);
	memcpy(rx.buf + rx.n, "=2\n", 3);
	rx.n += 3;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), 1);
	assert_string_equal(daq_proto_get(&m, "b"), "2");
	assert_int_equal(rx.n, 0);
	/* a NUL would hide the rest of the line from the parser */
	memcpy(rx.buf, "ok a=1\0 b=2\n", 12);
	rx.n = 12;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "NUL"));
	/* full without a line */
	memset(rx.buf, 'o', sizeof rx.buf - 1);
	rx.n = sizeof rx.buf - 1;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than 16383"));
	/* a bad line is refused with the parser's reason */
	memcpy(rx.buf, "ok a=\"open\n", 11);
	rx.n = 11;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "unterminated"));
}

/*
 * The protocol's bounds at their ends (proto.h, the README's "Control
 * protocol"): a request of 1023 bytes is read, 1024 refused; a reply of
 * 16383 read, 16384 refused; 32 pairs taken (33 are refused above); a
 * line daq_proto_add or daq_reply_add makes may reach 1023 (16383) bytes
 * and no more (both stopped a byte short: the longest note the protocol
 * carries was refused by tank, the longest reply turned into an "err");
 * a value with '=' is quoted (a bare word has none), and a bare one
 * refused; one subverb; a verb or subverb of 31 letters is read, 32
 * refused (the message's "at most 31": both are 32-byte fields); DEL is
 * a control character; an error reply is an error whatever was built
 * before it; the receive side waits on 16383 bytes with no newline yet,
 * gives up at 16384, and refuses a NUL wherever it is in the line.
 */
static void
proto_bounds(void **state)
{
	static char line[DAQ_PROTO_MAX_REPLY + 2];
	static struct daq_msg m;
	static struct daq_rx rx;
	static struct daq_reply r;
	char why[200], req[DAQ_PROTO_MAX_LINE * 2], val[DAQ_PROTO_MAX_LINE];
	size_t n;
	int k;

	/* "note text=" and the value: 10 + v bytes */
	snprintf(line, sizeof line, "note text=");
	memset(line + 10, 'v', 1013);
	line[1023] = '\0';
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), 0);
	assert_int_equal(strlen(daq_proto_get(&m, "text")), 1013);
	line[1023] = 'v';
	line[1024] = '\0';
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than 1023 bytes"));
	snprintf(line, sizeof line, "ok text=");
	memset(line + 8, 'v', 16375);
	line[16383] = '\0';
	assert_int_equal(daq_proto_parse_reply(line, &m, why, sizeof why), 0);
	line[16383] = 'v';
	line[16384] = '\0';
	assert_int_equal(daq_proto_parse_reply(line, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than 16383 bytes"));
	/* 32 pairs */
	snprintf(line, sizeof line, "status");
	for (k = 0; k < DAQ_PROTO_MAX_ARGS; k++)
		snprintf(line + strlen(line), sizeof line - strlen(line), " k%d=%d", k, k);
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), 0);
	assert_int_equal(m.nargs, 32);
	assert_string_equal(daq_proto_get(&m, "k31"), "31");
	/* daq_proto_add: "note" + " text=" + v = 10 + v bytes, 1023 at most */
	memset(val, 'v', 1013);
	val[1013] = '\0';
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, sizeof req, "text", val), 0);
	assert_int_equal(strlen(req), 1023);
	val[1012] = '\0';
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, 1023, "text", val), 0);	/* 1022 and its NUL in 1023 */
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, 1022, "text", val), -1);
	assert_string_equal(req, "note");
	memset(val, 'v', 1014);
	val[1014] = '\0';
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, sizeof req, "text", val), -1);
	assert_string_equal(req, "note");
	/* quoted: 1011 + 2 quotes */
	memset(val, 'v', 1011);
	val[0] = '=';
	val[1011] = '\0';
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, sizeof req, "text", val), 0);
	assert_int_equal(strlen(req), 1023);
	assert_int_equal(daq_proto_parse(req, &m, why, sizeof why), 0);
	assert_string_equal(daq_proto_get(&m, "text"), val);
	snprintf(req, sizeof req, "note");
	assert_int_equal(daq_proto_add(req, sizeof req, "text", "a=b"), 0);
	assert_string_equal(req, "note text=\"a=b\"");
	/* a reply: "ok text=" + v = 8 + v bytes, 16383 at most */
	memset(line, 'v', 16375);
	line[16375] = '\0';
	daq_reply_init(&r);
	daq_reply_add(&r, "text", line);
	assert_int_equal(daq_reply_end(&r, "x"), 0);
	assert_int_equal(strlen(r.line), 16383);
	assert_int_equal(daq_proto_parse_reply(r.line, &m, why, sizeof why), 0);
	line[16375] = 'v';
	line[16376] = '\0';
	daq_reply_init(&r);
	daq_reply_add(&r, "text", line);
	assert_int_equal(daq_reply_end(&r, "x"), -1);
	/* words */
	static const struct { const char *line; const char *why; } bad[] = {
		{ "run start stop", "unexpected word 'stop'" },
		{ "note text=a=b", "'=' in the bare value of 'text'" },
		{ "note text=a\x7f", "control character (0x7f)" },
	};
	for (k = 0; k < (int)UTIL_ARRAY_LEN(bad); k++) {
		why[0] = '\0';
		if (daq_proto_parse(bad[k].line, &m, why, sizeof why) == 0 || !strstr(why, bad[k].why))
			fail_msg("'%s': '%s', want '%s'", bad[k].line, why, bad[k].why);
	}
	memset(line, 'v', 31);
	line[31] = '\0';
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), 0);
	assert_int_equal(strlen(m.verb), 31);
	snprintf(req, sizeof req, "run %s", line);
	assert_int_equal(daq_proto_parse(req, &m, why, sizeof why), 0);
	assert_int_equal(strlen(m.sub), 31);
	snprintf(req, sizeof req, "run %sv", line);
	assert_int_equal(daq_proto_parse(req, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "unexpected word"));
	line[31] = 'v';
	line[32] = '\0';
	assert_int_equal(daq_proto_parse(line, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "bad command word"));
	/* an error after a field that did not fit */
	memset(line, 'x', 16376);
	line[16376] = '\0';
	daq_reply_init(&r);
	daq_reply_add(&r, "text", line);
	daq_reply_err(&r, "run: %s", "no session");
	assert_int_equal(daq_reply_end(&r, "run"), 0);
	assert_string_equal(r.line, "err run: no session");
	/* the receive side */
	memset(&rx, 0, sizeof rx);
	n = sizeof rx.buf - 2;			/* 16383 bytes, no newline */
	memset(rx.buf, 'o', n);
	rx.n = n;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), 0);
	rx.buf[n] = 'o';
	rx.n = n + 1;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "longer than 16383"));
	memset(&rx, 0, sizeof rx);
	memcpy(rx.buf, "ok a=1\0\nok b=2\n", 15);
	rx.n = 15;
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), -1);
	assert_non_null(strstr(why, "NUL byte"));
	assert_int_equal(daq_rx_take(&rx, &m, why, sizeof why), 1);	/* the next line is read */
	assert_string_equal(daq_proto_get(&m, "b"), "2");
}

/* ---- carriage and response table ---- */

/*
 * Hand calculation for the seed's tank (25 m, 2 m/s^2) at 4 m/s: 2 s and
 * 4 m to reach speed, the same to stop, 17 m at speed = 4.25 s, 8.25 s in
 * all.  At 6 m/s the ramps take 18 m and 7 m remain; at 7.1 m/s the ramps
 * alone would need 25.2 m.
 */
static void
carriage(void **state)
{
	struct daq_carriage p;
	struct util_err e;

	assert_int_equal(daq_carriage_profile(4.0, 25.0, 6.0, 2.0, &p, &e), 0);
	assert_true(fabs(p.t_accel_s - 2.0) < 1e-12);
	assert_true(fabs(p.steady_m - 17.0) < 1e-12);
	assert_true(fabs(p.t_steady_s - 4.25) < 1e-12);
	assert_true(fabs(p.t_total_s - 8.25) < 1e-12);
	assert_true(fabs(daq_carriage_speed(&p, 1.0) - 2.0) < 1e-12);
	assert_true(fabs(daq_carriage_speed(&p, 5.0) - 4.0) < 1e-12);
	assert_true(fabs(daq_carriage_speed(&p, 7.25) - 2.0) < 1e-12);
	assert_true(daq_carriage_speed(&p, 8.3) == 0.0);
	assert_true(daq_carriage_speed(&p, -1.0) == 0.0);
	assert_int_equal(daq_carriage_profile(6.0, 25.0, 6.0, 2.0, &p, &e), 0);
	assert_true(fabs(p.steady_m - 7.0) < 1e-12);
	assert_int_equal(daq_carriage_profile(7.1, 25.0, 8.0, 2.0, &p, &e), -1);
	assert_non_null(strstr(e.msg, "cannot be reached"));
	assert_int_equal(daq_carriage_profile(6.5, 25.0, 6.0, 2.0, &p, &e), -1);
	assert_int_equal(daq_carriage_profile(0.0, 25.0, 6.0, 2.0, &p, &e), -1);
	/*
	 * Exactly fitting (carriage.c: a run fits when v^2/a <= L): 5 m/s at
	 * 1 m/s^2 takes 12.5 m up and 12.5 m down, all of a 25 m tank, with no
	 * steady part (5 s, 0 s, 5 s); 1 cm less of tank is refused.
	 */
	assert_int_equal(daq_carriage_profile(5.0, 25.0, 6.0, 1.0, &p, &e), 0);
	assert_true(p.steady_m == 0.0 && p.t_steady_s == 0.0 && p.t_total_s == 10.0);
	assert_int_equal(daq_carriage_profile(5.0, 24.99, 6.0, 1.0, &p, &e), -1);
	assert_non_null(strstr(e.msg, "cannot be reached"));
}

static void
response_table(void **state)
{
	static const char text[] =
	    "fn_vol,speed_mps,phase,trim_deg,r_total_n,status\n"
	    "0.1,1.0,\"displacement, low\",2.0,4.0,ok\n"
	    "0.2,2.0,planing,4.0,6.0,ok\n"
	    "0.3,3.0,planing,nan,nan,no_solution\n"
	    "0.4,4.0,planing,3.0,10.0,ok\n";
	struct daq_response r;
	struct util_err e;
	double d, t, h;

	assert_int_equal(daq_response_parse(text, "pred.csv", &r, &e), 0);
	assert_int_equal(r.n, 3);
	assert_int_equal(r.skipped, 1);
	daq_response_at(&r, 1.5, 0.5, &d, &t, &h);
	assert_true(fabs(d - 5.0) < 1e-12 && fabs(t - 3.0) < 1e-12 && h == 0.0);
	daq_response_at(&r, 3.0, 0.5, &d, &t, &h);	/* between 2 and 4: the nan row is gone */
	assert_true(fabs(d - 8.0) < 1e-12 && fabs(t - 3.5) < 1e-12);
	daq_response_at(&r, 0.5, 0.5, &d, &t, &h);	/* from rest: drag 0, static trim */
	assert_true(fabs(d - 2.0) < 1e-12 && fabs(t - 1.25) < 1e-12);
	daq_response_at(&r, 9.0, 0.5, &d, &t, &h);
	assert_true(fabs(d - 10.0) < 1e-12);
	daq_response_free(&r);

	/* a spreadsheet's "CSV UTF-8" starts with a BOM: it was read into the first column's name */
	assert_int_equal(daq_response_parse("\xef\xbb\xbfspeed_mps,r_total_n,trim_deg\n1,2,3\n2,4,5\n",
	    "p.csv", &r, &e), 0);
	assert_int_equal(r.n, 2);
	daq_response_free(&r);
	assert_int_equal(daq_response_parse("speed_mps,trim_deg\n1,2\n", "p.csv", &r, &e), -1);
	assert_string_equal(e.field, "r_total_n");
	assert_int_equal(e.line, 1);
	/* a column named twice: the last was read, silently (tank plan refuses it too) */
	assert_int_equal(daq_response_parse("# x\nspeed_mps,r_total_n,trim_deg,r_total_n\n1,10,1,99\n"
	    "2,20,2,98\n", "p.csv", &r, &e), -1);
	assert_int_equal(e.line, 2);
	assert_string_equal(e.field, "r_total_n");
	assert_non_null(strstr(e.msg, "given twice"));
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg\n1,2,3\n1,3,4\n", "p.csv",
	    &r, &e), -1);
	assert_int_equal(e.line, 3);
	assert_non_null(strstr(e.msg, "increase"));
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg\n1,2,3\n2,x3,4\n", "p.csv",
	    &r, &e), -1);
	assert_int_equal(e.line, 3);
	assert_string_equal(e.field, "r_total_n");
	/* bad quoting names its field (common/csv.c); "malformed CSV" named none */
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg\n1,\"2\" ,3\n", "p.csv",
	    &r, &e), -1);
	assert_int_equal(e.line, 2);
	assert_string_equal(e.field, "field 2");
	assert_non_null(strstr(e.msg, "after the closing quote"));
	/* a text column may hold a quoted line break (RFC 4180 2.6); lines still count */
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg,method\n"
	    "1,2,3,\"two\r\nlines\"\n2,3,4,b\n2,5,6,c\n", "p.csv", &r, &e), -1);
	assert_int_equal(e.line, 5);
	assert_non_null(strstr(e.msg, "increase"));
	/*
	 * The optional heave_m column (tankd.conf(5)) follows the same lines as
	 * drag and trim: by hand, at 2 m/s halfway between the rows (4 N,
	 * 4 deg, -0.02 m), and from rest to the first row at 0.5 m/s half its
	 * values (1 N, 0.5 + (3 - 0.5) / 2 = 1.75 deg from the static trim,
	 * -0.005 m).  A "-nan" (printf's negative NaN) is a point not solved, as
	 * "nan" is.
	 */
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg,heave_m\n1,2,3,-0.01\n"
	    "2,-nan,-nan,-nan\n3,6,5,-0.03\n", "p.csv", &r, &e), 0);
	assert_int_equal(r.n, 2);
	assert_int_equal(r.skipped, 1);
	daq_response_at(&r, 2.0, 0.5, &d, &t, &h);
	assert_true(fabs(d - 4.0) < 1e-12 && fabs(t - 4.0) < 1e-12 && fabs(h + 0.02) < 1e-12);
	daq_response_at(&r, 0.5, 0.5, &d, &t, &h);
	assert_true(fabs(d - 1.0) < 1e-12 && fabs(t - 1.75) < 1e-12 && fabs(h + 0.005) < 1e-12);
	daq_response_free(&r);
	/* a first row at rest is a table's (only a negative speed is refused) */
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg\n0,0,0.5\n2,4,1.5\n", "p.csv",
	    &r, &e), 0);
	daq_response_at(&r, 1.0, 0.5, &d, &t, &h);
	assert_true(fabs(d - 2.0) < 1e-12 && fabs(t - 1.0) < 1e-12);
	daq_response_free(&r);
	assert_int_equal(daq_response_parse("speed_mps,r_total_n,trim_deg\n-1,0,0.5\n2,4,1.5\n", "p.csv",
	    &r, &e), -1);
	assert_int_equal(e.line, 2);
	assert_non_null(strstr(e.msg, "negative speed"));
	/* trim_deg is required as speed_mps and r_total_n are */
	assert_int_equal(daq_response_parse("speed_mps,r_total_n\n1,2\n2,3\n", "p.csv", &r, &e), -1);
	assert_string_equal(e.field, "trim_deg");
	assert_int_equal(e.line, 1);
}

/* ---- the pipeline ---- */

#define NCH 2
#define PERIOD_NS 1000000	/* 1000 Hz */

static uint32_t
pattern(int64_t scan, int c)
{
	/* never 0 or 65535, so no clipping unless a case wants it */
	return 1u + (uint32_t)((scan * 7 + c * 1000) % 65533);
}

/* The writer's busy timeout in the pipelines pfx_open opens (0: tankd's 5 s). */
static int g_busy_ms = 0;
static int64_t g_block_scans = 0;	/* the pipelines' block length (0: planned) */
/* Their lock-wait budget and quit bound (0: tankd's 60 s and 10 s), and the refusals' count. */
static int g_lock_wait_ms = 0, g_quit_wait_ms = 0;
static int64_t *g_lock_refusals = NULL;

struct pfx {
	char dir[128], path[200];
	struct daq_pipe *p;
	int nch;
};

/*
 * A pipeline of nch channels on a new database; sample_bytes 0 or 4:
 * 4-byte buffers, 2: 2-byte.
 */
static void
pfx_open_nch(struct pfx *f, int nch, double commit_s, double buffer_s, int delay_ms,
    int sample_bytes)
{
	struct daq_pipe_opts o;
	struct util_err e;

	/* cppcheck-suppress ctuuninitvar ; sizeof reads nothing: *f is set here */
	snprintf(f->dir, sizeof f->dir, "/tmp/test_daq.XXXXXX");
	assert_non_null(mkdtemp(f->dir));
	snprintf(f->path, sizeof f->path, "%s/t.db", f->dir);
	memset(&o, 0, sizeof o);
	o.db_path = f->path;
	f->nch = nch;
	o.nchan = nch;
	o.scan_period_ns = PERIOD_NS;
	o.commit_interval_s = commit_s;
	o.buffer_s = buffer_s;
	o.writer_delay_ms = delay_ms;
	o.mark_interrupted = 1;
	o.sample_bytes = sample_bytes;
	o.busy_ms = g_busy_ms;
	o.block_scans = g_block_scans;
	o.lock_wait_ms = g_lock_wait_ms;
	o.quit_wait_ms = g_quit_wait_ms;
	o.lock_refusals = g_lock_refusals;
	assert_int_equal(daq_pipe_open(&o, &f->p, &e), 0);
}

static void
pfx_open_bytes(struct pfx *f, double commit_s, double buffer_s, int delay_ms, int sample_bytes)
{
	pfx_open_nch(f, NCH, commit_s, buffer_s, delay_ms, sample_bytes);
}

static void
pfx_open(struct pfx *f, double commit_s, double buffer_s, int delay_ms)
{
	pfx_open_bytes(f, commit_s, buffer_s, delay_ms, 0);
}

static void
pfx_cleanup(struct pfx *f)
{
	char p[300];

	snprintf(p, sizeof p, "rm -rf '%s'", f->dir);
	assert_int_equal(system(p), 0);
}

/* Wait for the completion of req (10 s at most). */
static void
wait_done(struct daq_pipe *p, uint32_t req, struct daq_done *out)
{
	struct daq_done d;
	double t0 = util_mono_s();

	for (;;) {
		struct pollfd pfd = { daq_pipe_done_fd(p), POLLIN, 0 };
		while (daq_pipe_done_next(p, &d) == 1)
			if (d.req == req) {
				if (!d.ok)
					fail_msg("request %u failed: %s", req, d.msg);
				if (out)
					*out = d;
				return;
			}
		if (util_mono_s() - t0 > 10.0)
			fail_msg("request %u never completed", req);
		poll(&pfd, 1, 100);
	}
}

/*
 * Open a run of kind ("" a run, "zero" a zero record), its channels zeroed
 * from the session's last zero record when zeroed; new_session first
 * starts a session (a zero record only serves its own session).
 */
/* Channel 0's maxdata in the runs open_run_as opens (a case lowers it to make storing fail). */
static uint32_t g_maxdata0 = 0xffff;

static void
open_run_as(struct pfx *f, int64_t max_scans, const char *kind, int zeroed, int new_session)
{
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session s;
	uint32_t req;
	int i;

	assert_non_null(rq);
	if (new_session) {
		memset(&s, 0, sizeof s);
		s.water_temperature_c = s.scale = NAN;
		assert_int_equal(daq_pipe_session(f->p, &s, &req, NULL), 0);
		wait_done(f->p, req, NULL);
	}
	snprintf(rq->run.kind, sizeof rq->run.kind, "%s", kind);
	rq->run.nominal_speed_mps = 2.0;
	rq->run.measured_speed_mps = rq->run.wait_s = NAN;
	rq->run.scan_period_ns = PERIOD_NS;
	snprintf(rq->run.source, sizeof rq->run.source, "test");
	rq->nch = f->nch;
	for (i = 0; i < f->nch; i++) {
		snprintf(rq->ch[i].name, sizeof rq->ch[i].name, "c%d", i);
		snprintf(rq->ch[i].quantity, sizeof rq->ch[i].quantity, "drag");
		rq->ch[i].range_min = -10;
		rq->ch[i].range_max = 10;
		rq->ch[i].maxdata = i == 0 ? g_maxdata0 : 0xffff;
		rq->ch[i].sample_bytes = 2;
		snprintf(rq->ch[i].converter, sizeof rq->ch[i].converter, "linear");
		rq->ch[i].zero_volts = NAN;
		rq->zeroed[i] = zeroed;
	}
	rq->max_scans = max_scans;
	assert_int_equal(daq_pipe_run_open(f->p, rq, &req, NULL), 0);
	free(rq);
	wait_done(f->p, req, NULL);
}

static void
open_run(struct pfx *f, int64_t max_scans)
{
	open_run_as(f, max_scans, "", 0, 1);
}

/* buf: the pattern of scans first..first+n-1, NCH counts a scan. */
static void
pattern_fill(uint32_t *buf, int64_t first, int64_t n)
{
	int64_t j;
	int c;

	for (j = 0; j < n; j++)
		for (c = 0; c < NCH; c++)
			buf[j * NCH + c] = pattern(first + j, c);
}

/* Push scans first..first+n-1 in chunks of chunk; returns the close request when it closed. */
static uint32_t
push(struct pfx *f, int64_t first, int64_t n, int64_t chunk, uint64_t *rng)
{
	uint32_t buf[800 * NCH], creq = 0;
	int64_t k = 0, m;

	while (k < n) {
		m = chunk;
		if (rng) {	/* varied chunk sizes, 1..700 */
			*rng = *rng * 6364136223846793005ULL + 1442695040888963407ULL;
			m = 1 + (int64_t)((*rng >> 33) % 700);
		}
		if (m > n - k)
			m = n - k;
		pattern_fill(buf, first + k, m);
		daq_pipe_scans(f->p, buf, (size_t)m, -1, &creq);
		k += m;
	}
	return creq;
}

/* The count a case pushed at scan, channel c (ctx: the case's own data). */
typedef uint32_t (*pushed_fn)(const void *ctx, int64_t scan, int c);

static uint32_t
pattern_at(const void *ctx, int64_t scan, int c)
{
	(void)ctx;
	return pattern(scan, c);
}

/* ctx: the scans pushed from scan 0, NCH counts each */
static uint32_t
buf_at(const void *ctx, int64_t scan, int c)
{
	return ((const uint32_t *)ctx)[scan * NCH + c];
}

/*
 * Check the stored run of nch channels: every stored scan holds the count
 * pushed there (want), blocks follow each other (or leave gaps, gaps_ok)
 * and never cross a multiple of block, and every channel has as many
 * scans; returns scans stored.
 */
static int64_t
check_stored_nch(const char *path, int64_t run_id, int nch, int gaps_ok, int64_t block,
    pushed_fn want, const void *ctx)
{
	struct db *db;
	struct db_blockit *it;
	const uint32_t *cnt;
	size_t bn, i;
	int64_t fs, total[DAQ_MAX_CHANNELS] = { 0 }, next;
	int c, rc;

	assert_int_equal(db_open(path, DB_OPEN_READONLY, 0, &db, NULL), 0);
	assert_int_equal(db_integrity_check(db, NULL), 0);
	for (c = 0; c < nch; c++) {
		next = 0;
		assert_int_equal(db_blockit_open(db, run_id, c, &it, NULL), 0);
		while ((rc = db_blockit_next(it, &fs, &cnt, &bn, NULL)) == 1) {
			if (!gaps_ok)
				assert_int_equal(fs, next);
			assert_true(fs >= next);
			/* blocks never cross a multiple of the block length */
			assert_true(fs / block == (fs + (int64_t)bn - 1) / block);
			for (i = 0; i < bn; i++)
				if (cnt[i] != want(ctx, fs + (int64_t)i, c))
					fail_msg("run %lld ch %d scan %lld: %u, expected %u", (long long)run_id,
					    c, (long long)(fs + (int64_t)i), cnt[i],
					    want(ctx, fs + (int64_t)i, c));
			next = fs + (int64_t)bn;
			total[c] += (int64_t)bn;
		}
		assert_int_equal(rc, 0);
		db_blockit_close(it);
	}
	for (c = 1; c < nch; c++)
		assert_int_equal(total[c], total[0]);
	db_close(db);
	return total[0];
}

static int64_t
check_stored_as(const char *path, int64_t run_id, int gaps_ok, int64_t block, pushed_fn want,
    const void *ctx)
{
	return check_stored_nch(path, run_id, NCH, gaps_ok, block, want, ctx);
}

/* The same for a case that pushed pattern(). */
static int64_t
check_stored(const char *path, int64_t run_id, int gaps_ok, int64_t block)
{
	return check_stored_as(path, run_id, gaps_ok, block, pattern_at, NULL);
}

/*
 * Close the run, which must end with scans stored, close the pipeline,
 * and check every stored scan in blocks of block (gaps_ok: a run with
 * scans lost).  The status is the caller's to check.
 */
static void
close_and_check(struct pfx *f, int64_t scans, int64_t block, int gaps_ok, struct daq_done *d)
{
	uint32_t req;

	assert_int_equal(daq_pipe_run_close(f->p, NULL, &req, NULL), 0);
	wait_done(f->p, req, d);
	assert_int_equal(d->scans, scans);
	daq_pipe_close(f->p, NULL);
	assert_int_equal(check_stored(f->path, d->run_id, gaps_ok, block), scans);
}

static void
get_run(const char *path, int64_t id, struct db_run *r, struct db_event **ev, size_t *nev)
{
	struct db *db;

	assert_int_equal(db_open(path, DB_OPEN_READONLY, 0, &db, NULL), 0);
	assert_int_equal(db_run_get(db, id, r, NULL), 0);
	if (ev != NULL && nev != NULL)
		assert_int_equal(db_event_list(db, 0, id, ev, nev, NULL), 0);
	db_close(db);
}

/*
 * Run id's disk_full event (there must be one) names why: it holds why and
 * does not say storing went on, which is no reason the data were lost.
 */
static void
disk_full_event_says(const char *path, int64_t id, const char *why)
{
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	int said = 0;

	get_run(path, id, &r, &ev, &nev);
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "disk_full") == 0) {
			said = 1;
			if (strstr(ev[i].detail, why) == NULL ||
			    strstr(ev[i].detail, "storing went on") != NULL)
				fail_msg("the disk_full event: '%s'", ev[i].detail);
		}
	free(ev);
	assert_true(said);
}

/* T = 3 s at f = 1000 Hz: exactly 3000 scans per channel, 0..2999, each once. */
static void
accounting_exact(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_run r;
	struct db_event *ev;
	size_t nev;
	uint64_t rng = 12345;
	uint32_t creq;

	pfx_open(&f, 0.25, 10.0, 0);
	open_run(&f, 3000);
	creq = push(&f, 0, 4000, 0, &rng);	/* more than the run wants */
	assert_true(creq != 0);
	assert_false(daq_pipe_active(f.p));
	wait_done(f.p, creq, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, 3000);
	assert_int_equal(d.lost, 0);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(check_stored(f.path, d.run_id, 0, 250), 3000);
	get_run(f.path, d.run_id, &r, &ev, &nev);
	assert_int_equal(r.scan_count, 3000);
	assert_int_equal(r.scan_period_ns, PERIOD_NS);
	assert_string_equal(r.status, "ok");
	assert_int_equal(nev, 0);
	free(ev);
	pfx_cleanup(&f);
}

/* A writer 30 ms slow per commit: the buffer absorbs it, nothing is lost. */
static void
accounting_slow_writer(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t creq;

	pfx_open(&f, 0.1, 10.0, 30);
	open_run(&f, 0);
	creq = push(&f, 0, 3000, 100, NULL);
	assert_int_equal(creq, 0);
	daq_pipe_stats(f.p, &st);
	assert_true(st.ring_used > 0);		/* the writer is behind ... */
	assert_int_equal(st.lost, 0);		/* ... and nothing is lost */
	assert_true(st.commit_lag_s > 0.0);
	close_and_check(&f, 3000, 100, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/* A buffer of 0.3 s and a writer 100 ms slow per commit: scans are lost, said so, flagged. */
static void
accounting_overrun(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int64_t stored;
	int overruns = 0;

	pfx_open(&f, 0.1, 0.3, 100);
	open_run(&f, 0);
	push(&f, 0, 3000, 100, NULL);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "overrun");
	assert_true(d.lost > 0);
	assert_int_equal(d.scans + d.lost, 3000);	/* every scan is stored or counted lost */
	daq_pipe_close(f.p, NULL);
	stored = check_stored(f.path, d.run_id, 1, 100);
	assert_int_equal(stored, d.scans);
	get_run(f.path, d.run_id, &r, &ev, &nev);
	assert_string_equal(r.status, "overrun");
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "overrun") == 0) {
			overruns++;
			assert_non_null(strstr(ev[i].detail, "lost"));
			assert_true(ev[i].scan > 0);
		}
	assert_true(overruns >= 1);
	free(ev);
	pfx_cleanup(&f);
}

/*
 * A block the store refuses at the step (here a count above the
 * channel's maxdata; a full disk's spilled page cache fails the same
 * way): the writer's block buffer must be emptied.  Before, it stayed
 * full, the next chunk (contiguous, so no gap flush) was copied a whole
 * block past its end (ASan: heap-buffer-overflow in w_data), and the run
 * still closed as if nothing had happened to its buffer.  Now the run
 * closes disk_full with the error in its disk_full event and nothing of
 * it stored, and the next run of the same pipeline stores every scan.
 */
static void
block_store_fails(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int full = 0;

	/*
	 * Blocks of 250 scans, chunks of 125: a block ends where a chunk
	 * does, so the chunk after the failed block starts at its end (as in
	 * a replay, whose chunks are the recording's blocks).
	 */
	pfx_open(&f, 0.25, 10.0, 0);
	g_maxdata0 = 1000;	/* pattern(scan, 0) = 1 + 7 scan: above 1000 from scan 143 */
	open_run(&f, 0);
	g_maxdata0 = 0xffff;
	push(&f, 0, 2000, 125, NULL);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "disk_full");
	assert_int_equal(d.scans, 0);
	daq_pipe_stats(f.p, &st);
	assert_non_null(strstr(st.writer_error, "above maxdata"));
	get_run(f.path, d.run_id, &r, &ev, &nev);
	assert_string_equal(r.status, "disk_full");
	assert_int_equal(r.scan_count, 0);
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "disk_full") == 0 && strstr(ev[i].detail, "above maxdata"))
			full++;
	assert_int_equal(full, 1);
	free(ev);
	/* the pipeline goes on: the next run is stored whole */
	open_run(&f, 0);
	push(&f, 0, 1000, 100, NULL);
	close_and_check(&f, 1000, 250, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A count wider than the source's 2 bytes (a source's bug: a board's
 * sampl_t, a 2-byte recording and the sim's converter cannot give one) is
 * kept at 0xffff in the 2-byte buffer, never wrapped (stage_counts): at
 * maxdata 0xffff it is stored as a clip would be, where its low 16 bits
 * (0x10005: 5) would be a plausible reading.  Every place it is narrowed:
 * one maxdata for every channel, in the vectorised part (count 5 of a
 * 40-count read, below its multiple of 16) and in the rest (count 35); and
 * maxdatas that differ (channel 0 at 4095), the scan-by-scan copy.
 */
static void
wide_count_kept_at_top(void **state)
{
	static const int at[2][2] = { { 2, 17 }, { 3, 3 } };	/* scans whose channel 1 is wide */
	struct pfx f;
	struct daq_done d;
	struct db *db;
	struct db_blockit *it;
	const uint32_t *cnt;
	uint32_t buf[20 * NCH], creq, req;
	size_t bn;
	int64_t fs;
	int lay, k, seen;

	pfx_open_bytes(&f, 1.0, 10.0, 0, 2);
	for (lay = 0; lay < 2; lay++) {
		g_maxdata0 = lay ? 4095 : 0xffff;
		open_run(&f, 0);
		g_maxdata0 = 0xffff;
		for (k = 0; k < 20; k++) {
			buf[k * NCH] = 100u + (uint32_t)k;
			buf[k * NCH + 1] = k == at[lay][0] || k == at[lay][1] ? 0x10005u : 100u + (uint32_t)k;
		}
		creq = 0;
		daq_pipe_scans(f.p, buf, 20, -1, &creq);
		assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
		wait_done(f.p, req, &d);
		assert_int_equal(db_open(f.path, DB_OPEN_READONLY, 0, &db, NULL), 0);
		assert_int_equal(db_blockit_open(db, d.run_id, 1, &it, NULL), 0);
		seen = 0;
		while (db_blockit_next(it, &fs, &cnt, &bn, NULL) == 1)
			for (k = 0; k < (int)bn; k++) {
				int wide = fs + k == at[lay][0] || fs + k == at[lay][1];
				if (wide && cnt[k] != 0xffff)
					fail_msg("layout %d scan %lld: stored %u for 0x10005, want 65535",
					    lay, (long long)(fs + k), (unsigned)cnt[k]);
				seen++;
			}
		assert_int_equal(seen, 20);
		db_blockit_close(it);
		db_close(db);
	}
	pfx_cleanup(&f);
}

/*
 * A source that skips scans (a replay of a recording with a gap: its
 * first_scan jumps ahead) leaves them out: the scans after the jump are
 * stored at their own indices, with nothing lost or said overrun (the
 * recording's own overrun event says it).  Scans 0..499, then 750..999
 * (whole slots of 250, so none is left staged): 750 stored, each the
 * count pushed at its index.  Once the 750 are committed nothing is left
 * to be durable: the commit lag is 0 (it kept the 250 skipped scans,
 * 0.25 s, to the run's end).
 */
static void
replayed_gap_left_out(void **state)
{
	static const int64_t piece[3][2] = { { 0, 250 }, { 250, 250 }, { 750, 250 } };
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t buf[250 * NCH];
	double t0;
	int i;

	pfx_open(&f, 0.25, 10.0, 0);
	open_run(&f, 0);
	for (i = 0; i < 3; i++) {
		pattern_fill(buf, piece[i][0], piece[i][1]);
		assert_int_equal(daq_pipe_scans(f.p, buf, (size_t)piece[i][1], piece[i][0], NULL),
		    (size_t)piece[i][1]);
	}
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.lost, 0);
	assert_int_equal(st.overrun, 0);
	assert_int_equal(st.run_scans, 1000);
	for (t0 = util_mono_s(); daq_pipe_stats(f.p, &st), st.committed_scans < 750; usleep(10000))
		if (util_mono_s() - t0 > 10.0)
			fail_msg("%lld of 750 scans committed", (long long)st.committed_scans);
	if (st.commit_lag_s != 0.0)
		fail_msg("commit lag %.3f s with every stored scan committed", st.commit_lag_s);
	close_and_check(&f, 750, 250, 1, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A gap after a slot partly filled (a producer that is not paced: its
 * slot is published when full, not after each read): the scans after the
 * jump are stored at their own indices, not appended to the slot's.
 * Scans 0..99, then 500..599 in slots of 250: 200 stored, each the count
 * pushed at its index (the second 100 were stored at 100..199).
 */
static void
gap_after_partial_slot(void **state)
{
	static const int64_t piece[2] = { 0, 500 };
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t buf[100 * NCH];
	int i;

	pfx_open(&f, 0.25, 10.0, 0);
	open_run(&f, 0);
	for (i = 0; i < 2; i++) {
		pattern_fill(buf, piece[i], 100);
		assert_int_equal(daq_pipe_scans(f.p, buf, 100, piece[i], NULL), 100);
	}
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.run_scans, 600);
	assert_int_equal(st.lost, 0);
	close_and_check(&f, 200, 250, 1, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A gap past a planned run's end (daq_pipe_scans, max_scans): the run
 * ends at max_scans, so the read after the gap gives it nothing and closes
 * it, with the scans before the gap stored.  max_scans 1000, scans 0..499
 * pushed, then 250 from scan 1200: none taken (the run's end, 1000, is
 * before them), the close's request set, 500 stored.  max_scans -
 * next_scan was -200 there, and as a size_t the count to take: the read
 * went on far past the 250 it was given (a crash, or garbage stored).
 */
static void
gap_past_max_scans(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t buf[250 * NCH], creq = 0;
	int i;

	pfx_open(&f, 0.25, 10.0, 0);
	open_run(&f, 1000);
	for (i = 0; i < 2; i++) {
		pattern_fill(buf, i * 250, 250);
		assert_int_equal(daq_pipe_scans(f.p, buf, 250, i * 250, &creq), 250);
	}
	assert_int_equal(creq, 0);
	pattern_fill(buf, 1200, 250);
	assert_int_equal(daq_pipe_scans(f.p, buf, 250, 1200, &creq), 0);
	assert_int_not_equal(creq, 0);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.active, 0);
	wait_done(f.p, creq, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, 500);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(check_stored(f.path, d.run_id, 1, 250), 500);
	pfx_cleanup(&f);
}

/*
 * The commit lag is the stream not yet durable: scans lost to an overrun
 * will never be, so once every stored scan is committed the lag is 0,
 * not the lost scans' time (pipeline.h: "stream time not yet durable").
 * A 0.3 s buffer behind a writer 100 ms slow a commit loses scans; 100
 * more after it has drained end on a commit (a multiple of C = 100).
 */
static void
commit_lag_leaves_out_lost(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t req;
	double t0;

	pfx_open(&f, 0.1, 0.3, 100);
	open_run(&f, 0);
	push(&f, 0, 3000, 100, NULL);
	for (t0 = util_mono_s(); daq_pipe_stats(f.p, &st), st.ring_used > 0; usleep(10000))
		if (util_mono_s() - t0 > 20.0)
			fail_msg("the writer never caught up");
	assert_true(st.lost > 0);
	push(&f, 3000, 100, 100, NULL);
	for (t0 = util_mono_s(); daq_pipe_stats(f.p, &st),
	    st.committed_scans + st.lost < st.run_scans; usleep(10000))
		if (util_mono_s() - t0 > 20.0)
			fail_msg("%lld of %lld scans (%lld lost) committed", (long long)st.committed_scans,
			    (long long)st.run_scans, (long long)st.lost);
	assert_int_equal(st.run_scans, 3100);
	assert_true(st.commit_lag_s == 0.0);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "overrun");
	pfx_cleanup(&f);
}

/* Run sql on path from a second connection (the writer holds the file open). */
static void
sql_on(const char *path, const char *sql)
{
	sqlite3 *h;
	char *msg = NULL;

	assert_int_equal(sqlite3_open(path, &h), SQLITE_OK);
	sqlite3_busy_timeout(h, 5000);
	if (sqlite3_exec(h, sql, NULL, NULL, &msg) != SQLITE_OK)
		fail_msg("%s: %s", sql, msg ? msg : "?");
	sqlite3_close(h);
}

/*
 * An event of kind 'boom' refused by the database ("injected event
 * failure"), so the writer's transaction it falls in is rolled back: the
 * failure the rollback tests inject.
 */
static void
boom_trigger_add(const char *path)
{
	sql_on(path, "CREATE TRIGGER boom BEFORE INSERT ON events WHEN NEW.kind = 'boom' "
	    "BEGIN SELECT RAISE(ABORT, 'injected event failure'); END");
}

/*
 * The scans a rolled-back operation took with it (w_tx_lost: an event
 * refused inside the writer's transaction) will never be durable either:
 * once every stored scan is committed the lag is 0, as for an overrun's
 * (commit_lag_leaves_out_lost).  Blocks of one scan and commits of 250:
 * scans 0..9 stored, not committed, when the refused event rolls them
 * back; 10..499 then end on a commit (500 a multiple of C), 490 durable.
 * The lag stayed 0.010 s, the 10 scans, to the run's end.
 */
static void
commit_lag_leaves_out_rolled_back(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	uint32_t req;
	double t0;

	(void)state;
	g_block_scans = 1;
	pfx_open(&f, 0.25, 10.0, 0);
	g_block_scans = 0;
	boom_trigger_add(f.path);
	open_run(&f, 0);
	push(&f, 0, 10, 10, NULL);
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "boom", "refused by the trigger", NULL), 0);
	push(&f, 10, 490, 10, NULL);
	/* an event goes after the scans staged before it: 260..499 reach the writer */
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "note", "after scan 499", NULL), 0);
	for (t0 = util_mono_s(); daq_pipe_stats(f.p, &st), st.committed_scans < 490; usleep(10000))
		if (util_mono_s() - t0 > 10.0)
			fail_msg("%lld of 490 scans committed", (long long)st.committed_scans);
	assert_int_equal(st.committed_scans, 490);
	assert_int_equal(st.run_scans, 500);
	if (st.commit_lag_s != 0.0)
		fail_msg("commit lag %.3f s with every stored scan committed", st.commit_lag_s);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_int_equal(d.lost, 10);
	assert_int_equal(d.scans, 490);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/* The next completion (10 s at most), ok or not. */
static void
wait_any(struct daq_pipe *p, uint32_t req, struct daq_done *out)
{
	double t0 = util_mono_s();

	for (;;) {
		struct pollfd pfd = { daq_pipe_done_fd(p), POLLIN, 0 };
		while (daq_pipe_done_next(p, out) == 1)
			if (out->req == req)
				return;
		if (util_mono_s() - t0 > 10.0)
			fail_msg("request %u never completed", req);
		poll(&pfd, 1, 100);
	}
}

/*
 * A second connection to path holding its write lock (BEGIN IMMEDIATE,
 * waiting up to 5 s to get it), as another program would; the caller
 * commits and closes it.
 */
static sqlite3 *
lock_hold(const char *path)
{
	sqlite3 *h;

	assert_int_equal(sqlite3_open(path, &h), SQLITE_OK);
	sqlite3_busy_timeout(h, 5000);
	assert_int_equal(sqlite3_exec(h, "BEGIN IMMEDIATE", NULL, NULL, NULL), SQLITE_OK);
	return h;
}

/*
 * Wait (10 s at most, then fail naming what) until writer_error says
 * text; *st is the stats that said it.
 */
static void
writer_error_until_says(struct daq_pipe *p, const char *text, const char *what,
    struct daq_pipe_stats *st)
{
	double t0 = util_mono_s();

	for (;;) {
		daq_pipe_stats(p, st);
		if (strstr(st->writer_error, text))
			return;
		if (util_mono_s() - t0 > 10.0)
			fail_msg("%s: writer_error '%s'", what, st->writer_error);
		usleep(10000);
	}
}

/*
 * Another program holds the database's write lock past the writer's busy
 * timeout (20 ms here, tankd's is 5 s) while a run is recorded.  Before,
 * the writer's BEGIN IMMEDIATE failing was taken for a storage failure:
 * the rest of the run was dropped and it closed disk_full, 0 of its 3000
 * scans stored.  Now the writer waits, saying so in writer_error, and
 * once the lock is free stores every scan: the buffer (10 s) held them.
 */
static void
writer_waits_for_lock(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;

	g_busy_ms = 20;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = 0;
	open_run(&f, 0);
	/* the writer is idle once the run's opening is stored: the lock is free */
	h = lock_hold(f.path);
	push(&f, 0, 1500, 100, NULL);
	writer_error_until_says(f.p, "holds the database's lock; the writer waits", "the writer does not wait for the lock", &st);
	/* tankd's budget, README's 60 s (lock_wait_ms 0 here) */
	if (!strstr(st.writer_error, "(at most 60 s)"))
		fail_msg("not tankd's 60 s budget: '%s'", st.writer_error);
	push(&f, 1500, 1500, 100, NULL);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, 3000);
	assert_int_equal(d.lost, 0);
	daq_pipe_stats(f.p, &st);
	assert_non_null(strstr(st.writer_error, "storing went on after it"));
	daq_pipe_close(f.p, NULL);
	assert_int_equal(check_stored(f.path, d.run_id, 0, 250), 3000);
	pfx_cleanup(&f);
}

/* The status of run_id in path, into out. */
static void
run_status(const char *path, int64_t run_id, char *out, size_t n)
{
	sqlite3 *h;
	sqlite3_stmt *st;

	assert_int_equal(sqlite3_open(path, &h), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h, "SELECT status FROM runs WHERE id = ?", -1, &st,
	    NULL), SQLITE_OK);
	sqlite3_bind_int64(st, 1, run_id);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	snprintf(out, n, "%s", (const char *)sqlite3_column_text(st, 0));
	sqlite3_finalize(st);
	sqlite3_close(h);
}

/*
 * Hold path's write lock from a second connection; wait till the writer
 * has met it (writer_error says it waits or, a wait shorter than the time
 * between two looks, that it gave up), what it said as it began to wait
 * into said (n bytes, "" if it never said it; NULL: not kept).  said is
 * read from the writer's log (stderr, into a file meanwhile and copied
 * back after): with a 0.2 s budget writer_error holds the wait's message
 * for 0.18 s, and a test thread not run for that long on a loaded machine
 * saw only the give-up, waited 10 s for a message gone, and failed.
 */
static sqlite3 *
lock_until_writer_waits(struct pfx *f, char *said, size_t n)
{
	struct daq_pipe_stats st;
	sqlite3 *h;
	FILE *log;
	char before[sizeof st.writer_error], line[sizeof st.writer_error + 64], *w;
	double t0;
	int fd2, met = 0;

	if (said)
		said[0] = '\0';
	h = lock_hold(f->path);
	/* the lock held, nothing the writer stores can change writer_error but meeting it */
	daq_pipe_stats(f->p, &st);
	snprintf(before, sizeof before, "%s", st.writer_error);
	assert_non_null(log = tmpfile());
	fflush(stderr);
	assert_true((fd2 = dup(2)) >= 0);
	assert_int_equal(dup2(fileno(log), 2), 2);
	push(f, 0, 1500, 100, NULL);
	for (t0 = util_mono_s(); !met && util_mono_s() - t0 <= 10.0; usleep(10000)) {
		daq_pipe_stats(f->p, &st);
		met = strcmp(st.writer_error, before) != 0 &&
		    (strstr(st.writer_error, "holds the database's lock; the writer waits") ||
		    strstr(st.writer_error, "has held the database's lock"));
	}
	dup2(fd2, 2);
	close(fd2);
	rewind(log);
	while (fgets(line, sizeof line, log)) {
		fputs(line, stderr);
		if (said && said[0] == '\0' && strstr(line, "the writer waits") &&
		    (w = strstr(line, "writer: ")) != NULL)
			snprintf(said, n, "%.*s", (int)strcspn(w + 8, "\n"), w + 8);
	}
	fclose(log);
	if (!met)
		fail_msg("the writer does not wait for the lock: '%s'", st.writer_error);
	return h;
}

/*
 * One lock-wait budget a lock episode: once the data's wait has given up
 * (200 ms here, busy timeout 20 ms), the run's close tries BEGIN once
 * and is kept for a retry, where it waited a fresh budget (10 more
 * refusals here; 12 of 5 s in tankd, 60 s).  The
 * close is stored once the lock is free, disk_full (the data were not).
 * The budget runs from before the first BEGIN (its busy timeout is part
 * of the wait): the writer says 'at most 0.2 s', and the data's wait was
 * refused at most 200 / 20 times, each refusal taking a busy timeout at
 * least (a slower machine refuses fewer), and one more begun at the end.
 * A BEGIN that gets in ends the episode: the next run's lock is waited
 * for again, with a budget of its own (a budget left spent would refuse
 * that run's data at once, without waiting).
 */
static void
lock_wait_one_budget(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;
	int64_t refusals = 0, before;
	int64_t run_id;
	char status[16], said[DB_TEXT_NOTE];
	double t0;

	g_busy_ms = 20;
	g_lock_wait_ms = 200;
	g_lock_refusals = &refusals;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = g_lock_wait_ms = 0;
	g_lock_refusals = NULL;
	open_run(&f, 0);
	h = lock_until_writer_waits(&f, said, sizeof said);
	if (!strstr(said, "(at most 0.2 s)"))
		fail_msg("not the 200 ms budget from the first BEGIN: '%s'", said);
	writer_error_until_says(f.p, "storing failed", "the writer's wait never gave up", &st);
	before = __atomic_load_n(&refusals, __ATOMIC_RELAXED);
	if (before > 200 / 20 + 1)
		fail_msg("the data's wait was refused %lld times in a 200 ms budget (at most %d)",
		    (long long)before, 200 / 20 + 1);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	t0 = util_mono_s();
	for (;;) {
		struct pollfd pfd = { daq_pipe_done_fd(f.p), POLLIN, 0 };
		if (daq_pipe_done_next(f.p, &d) == 1 && d.req == req)
			break;
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the close never completed");
		poll(&pfd, 1, 100);
	}
	/* the close's own try, no fresh wait */
	if (__atomic_load_n(&refusals, __ATOMIC_RELAXED) - before > 1)
		fail_msg("the close after the data's wait gave up was refused %lld times (at most 1)",
		    (long long)(__atomic_load_n(&refusals, __ATOMIC_RELAXED) - before));
	assert_false(d.ok);
	assert_non_null(strstr(d.msg, "closed disk_full as soon as it can be stored"));
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	run_id = daq_pipe_last_run(f.p) + 1;	/* the first run of a new database */
	open_run(&f, 0);	/* the kept close is stored first, its BEGIN getting in */
	run_status(f.path, run_id, status, sizeof status);
	assert_string_equal(status, "disk_full");
	/* a new episode: waited for again (lock_until_writer_waits fails otherwise) */
	h = lock_until_writer_waits(&f, said, sizeof said);
	assert_non_null(strstr(said, "(at most 0.2 s)"));
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * While a run's data are not stored, writer_error must name why (their
 * failure) and not yet say storing went on: a note or a lock's release
 * since is no commit of the run's data.
 */
static void
data_failure_still_said(struct daq_pipe *p, const char *why)
{
	struct daq_pipe_stats st;

	daq_pipe_stats(p, &st);
	if (strstr(st.writer_error, why) == NULL ||
	    strstr(st.writer_error, "storing went on") != NULL)
		fail_msg("writer_error while the run's data are not stored: '%s'", st.writer_error);
}

/*
 * The close req of a run whose data failed to be stored for why: it
 * completes disk_full, its commit appends "; storing went on at" to why
 * in writer_error, and the run's disk_full event names why.  Closes the
 * pipe.
 */
static void
disk_full_close_said(struct pfx *f, uint32_t req, const char *why)
{
	struct daq_pipe_stats st;
	struct daq_done d;
	char want[160];

	wait_done(f->p, req, &d);
	assert_string_equal(d.status, "disk_full");
	daq_pipe_stats(f->p, &st);
	snprintf(want, sizeof want, "%s; storing went on at ", why);
	if (strstr(st.writer_error, want) == NULL)
		fail_msg("writer_error once the close is stored: '%s'", st.writer_error);
	daq_pipe_close(f->p, NULL);
	disk_full_event_says(f->path, d.run_id, why);
}

/* Wait until h sees a note in events, stored past the lock (10 s at most). */
static void
note_until_stored(sqlite3 *h)
{
	sqlite3_stmt *q;
	double t0;
	int notes = 0;

	assert_int_equal(sqlite3_prepare_v2(h, "SELECT count(*) FROM events WHERE kind = 'note'",
	    -1, &q, NULL), SQLITE_OK);
	for (t0 = util_mono_s(); notes == 0; usleep(10000)) {
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the note was never stored");
		sqlite3_reset(q);
		if (sqlite3_step(q) == SQLITE_ROW)
			notes = sqlite3_column_int(q, 0);
	}
	sqlite3_finalize(q);
}

/*
 * A lock wait that gave up mid-run (200 ms here, busy timeout 20 ms)
 * fails the run's data: the rest of the run is not stored.  An operator's
 * note stored once the lock is free must not say storing went on: the
 * run's data still are not stored.  Before, the lock's release message
 * ("storing went on after it (scans the buffer could not hold are overrun
 * events)", a message that opens nothing) replaced the failure, so tank
 * status said storing went on for the rest of the run, and the run's
 * disk_full event, which quotes writer_error, gave that as why the rest
 * of the run was not stored.  Now the failure stays said until the close's
 * commit says storing went on.
 */
static void
lock_give_up_stays_said(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;

	(void)state;
	g_busy_ms = 20;
	g_lock_wait_ms = 200;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = g_lock_wait_ms = 0;
	open_run(&f, 0);
	h = lock_until_writer_waits(&f, NULL, 0);
	writer_error_until_says(f.p, "storing failed", "the writer's wait never gave up", &st);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "note", "after the lock", NULL), 0);
	/* the note is stored (its own transaction, past the lock) */
	note_until_stored(h);
	sqlite3_close(h);
	data_failure_still_said(f.p, "storing failed");
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	disk_full_close_said(&f, req, "storing failed");
	pfx_cleanup(&f);
}

/*
 * tankd stopping behind a lock never released: from the quit on, the
 * writer waits quit_wait_ms at most (100 ms here, with a 2 s budget and a
 * 20 ms busy timeout: 100 / 20 refusals, one more begun just before the
 * end and one in progress at the quit), then tries nothing more, so the
 * stop does not wait for the data's budget, then the close's, then the
 * kept close's retry (3 x 2 s, ~300 refusals before; 3 x 60 s in tankd,
 * past systemd's 90 s).  The close could not be stored: the run is left
 * open, to be marked interrupted at the next start (and says so in the log).
 */
static void
quit_behind_lock(void **state)
{
	struct pfx f;
	sqlite3 *h;
	int64_t refusals = 0, before, n;
	int64_t run_id;
	char status[16];

	g_busy_ms = 20;
	g_lock_wait_ms = 2000;
	g_quit_wait_ms = 100;
	g_lock_refusals = &refusals;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = g_lock_wait_ms = g_quit_wait_ms = 0;
	g_lock_refusals = NULL;
	open_run(&f, 0);
	run_id = daq_pipe_last_run(f.p) + 1;
	h = lock_until_writer_waits(&f, NULL, 0);
	before = __atomic_load_n(&refusals, __ATOMIC_RELAXED);
	daq_pipe_close(f.p, "aborted");
	n = refusals - before;
	if (n > 100 / 20 + 2)
		fail_msg("the stop was refused the lock %lld times after the quit (at most %d)",
		    (long long)n, 100 / 20 + 2);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	run_status(f.path, run_id, status, sizeof status);
	assert_string_equal(status, "open");
	pfx_cleanup(&f);
}

/*
 * buffer_fill is held at 1 (daq_pipe_stats): it counts the slots data may
 * take, and operations queued once those are full take the reserve
 * beyond them (here an event each, the writer waiting on a lock with the
 * 1 s buffer full and scans lost): 12 of 68 slots used, 4 of 250 scans
 * for data and 64 kept for operations, read 12 / 4 = 3 unheld.
 */
static void
fill_held_at_one(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	sqlite3 *h;
	int i;

	(void)state;
	g_busy_ms = 20;
	pfx_open(&f, 0.25, 1.0, 0);
	g_busy_ms = 0;
	open_run(&f, 0);
	h = lock_until_writer_waits(&f, NULL, 0);
	push(&f, 1500, 2000, 100, NULL);
	daq_pipe_stats(f.p, &st);
	assert_true(st.lost > 0);
	for (i = 0; i < 8; i++)
		assert_int_equal(daq_pipe_event(f.p, 1, -1, "note", "queued behind the lock", NULL), 0);
	daq_pipe_stats(f.p, &st);
	print_message("buffer_fill %.4f, %zu of %zu slots used\n", st.fill, st.ring_used,
	    st.ring_slots);
	assert_true(st.fill == 1.0);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * A live source reading a few scans at a time (the sim at 1 kHz reads
 * about 12 a call, a board what has come): each read took a buffer slot
 * of its own, so a buffer_s of 1 s (4 slots of 256 scans) held 40 scans
 * of 10-scan reads, and tankd's 5 s buffer 0.24 s.  Now reads share a
 * slot until it holds a commit interval's scans (250 here), and the
 * buffer holds its second: with the writer waiting on a lock to store the
 * first 250 (their slot is the writer's until then), the next 750 in reads
 * of 10 are all taken (none lost), then all stored, in order.
 * sample_bytes 0: 4-byte buffers; 2: 2-byte.
 */
static void
coalesce_case(int sample_bytes)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;
	int64_t k;
	double t0;

	g_busy_ms = 20;
	pfx_open_bytes(&f, 0.25, 1.0, 0, sample_bytes);
	g_busy_ms = 0;
	open_run(&f, 0);
	h = lock_hold(f.path);
	/* a block's worth: the writer takes it and waits for the lock to store it */
	push(&f, 0, 250, 10, NULL);
	t0 = util_mono_s();
	for (;;) {
		daq_pipe_stats(f.p, &st);
		if (st.lost != 0)
			fail_msg("%lld of the first 250 scans lost (reads of 10)", (long long)st.lost);
		if (strstr(st.writer_error, "the writer waits"))
			break;
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the writer never waited for the lock: '%s'", st.writer_error);
		usleep(10000);
	}
	/* now the buffer alone holds what comes: the rest of its 1 s, in reads of 10 */
	for (k = 250; k < 1000; k += 10)
		push(&f, k, 10, 10, NULL);
	daq_pipe_stats(f.p, &st);
	if (st.lost != 0)
		fail_msg("%lld of 750 scans lost in a buffer of 1000 holding 250", (long long)st.lost);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, 1000);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(check_stored(f.path, d.run_id, 0, 250), 1000);
	pfx_cleanup(&f);
}

static void
short_reads_fill_buffer(void **state)
{
	(void)state;
	coalesce_case(0);
	coalesce_case(2);
}

/*
 * The ring's storage is buffer_s of scans where a commit interval is
 * shorter than a slot of 256 scans: 16 channels of 2 bytes at 1 kHz with
 * 0.01 s commits (C = 10) and buffer_s 30 hold 30,000 scans, 960,000
 * bytes (30 x 1000 x 16 x 2).  After 317a942 the 3,000 slots counted for
 * 10 scans each had 256 scans of storage: 24,576,000 bytes.  Allowed: one
 * 256-scan slot more than the scans (the rounding of the slot count).
 */
static void
ring_memory_is_the_buffers(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	const size_t scan_bytes = 16 * 2, want = 30 * 1000 * scan_bytes;

	(void)state;
	pfx_open_nch(&f, 16, 0.01, 30.0, 0, 2);
	daq_pipe_stats(f.p, &st);
	if (st.ring_bytes < want || st.ring_bytes > want + 256 * scan_bytes)
		fail_msg("ring storage %zu bytes for %zu bytes of scans", st.ring_bytes, want);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * n short runs through f's pipeline, each waited for as tankd waits (a
 * session every session_every runs, a note in each if note): 10 scans a
 * run, each completion read and checked.  *last is the last run's.
 */
static void
run_cycle(struct pfx *f, int n, int session_every, int note, struct daq_done *last)
{
	uint32_t req;
	int k;

	for (k = 0; k < n; k++) {
		open_run_as(f, 0, "", 0, k % session_every == 0);
		if (note)
			assert_int_equal(daq_pipe_event(f->p, 1, -1, "note", "a note", NULL), 0);
		push(f, 0, 10, 10, NULL);
		assert_int_equal(daq_pipe_run_close(f->p, NULL, &req, NULL), 0);
		wait_done(f->p, req, last);
		assert_int_equal(last->scans, 10);
	}
}

/*
 * A lab day through the pipeline, its completions read as tankd reads
 * them: 150 runs (a session every 25, a note in each), so 306 completions,
 * more than the old fixed queue's 256 entries, whose pages a day touched
 * one by one as it cycled (320 kB of 1.2 kB entries, pipeline.c
 * DONE_FIRST).  At most two are ever waiting here (none: each is waited
 * for before the next is queued), so the queue must not have grown past
 * its first 4 entries; allowed: 8, one doubling.
 */
static void
done_queue_stays_small(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	struct daq_done d;

	(void)state;
	pfx_open(&f, 1.0, 5.0, 0);
	run_cycle(&f, 150, 25, 1, &d);
	daq_pipe_stats(f.p, &st);
	if (st.done_slots > 8)
		fail_msg("completion queue of %zu entries after a day of at most 1 waiting",
		    st.done_slots);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * The writer's block buffer (B scans of every channel: 224 kB at 16 x
 * 50 kHz) is taken once and kept from run to run: freed and taken again at
 * each run's open, it moved into the writer's arena after the first and
 * the arena grew by 220 kB over a day's first hundred runs (measured with
 * the bench's configuration; README section daq).  20 runs, one allocation.
 */
static void
block_buffer_kept_across_runs(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	struct daq_done d;

	(void)state;
	pfx_open(&f, 1.0, 5.0, 0);
	run_cycle(&f, 20, 20, 0, &d);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.block_buf_allocs, 1);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(check_stored(f.path, d.run_id, 0, 1000), 10);
	pfx_cleanup(&f);
}

/*
 * Wait (10 s at most) until n completions were posted since the last read:
 * each post writes a byte to the done fd, which daq_pipe_done_next drains.
 */
static void
done_posted_wait(struct pfx *f, int n)
{
	double t0 = util_mono_s();
	int avail = 0;

	while (ioctl(daq_pipe_done_fd(f->p), FIONREAD, &avail) == 0 && avail < n) {
		if (util_mono_s() - t0 > 10.0)
			fail_msg("%d of %d completions posted", avail, n);
		usleep(10000);
	}
	assert_true(avail >= n);
}

/*
 * Completions nobody reads for a while are all kept, in order, as the
 * queue grows (from a head past the start, so the copy unwinds a wrapped
 * ring); past 256 waiting the oldest go, as before the queue grew.
 */
static void
done_queue_grows_in_order(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	struct db_session s;
	struct daq_done d;
	uint32_t req[300];
	int k;

	(void)state;
	pfx_open(&f, 1.0, 5.0, 0);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	for (k = 0; k < 3; k++)
		assert_int_equal(daq_pipe_session(f.p, &s, &req[k], NULL), 0);
	wait_done(f.p, req[2], NULL);	/* reads all three: the head is now 3 */
	for (k = 0; k < 40; k++)
		assert_int_equal(daq_pipe_session(f.p, &s, &req[k], NULL), 0);
	done_posted_wait(&f, 40);
	for (k = 0; k < 40; k++) {
		assert_int_equal(daq_pipe_done_next(f.p, &d), 1);
		assert_int_equal(d.req, req[k]);
		assert_int_equal(d.kind, DAQ_DONE_SESSION);
		assert_true(d.ok);
	}
	assert_int_equal(daq_pipe_done_next(f.p, &d), 0);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.done_slots, 64);	/* 4 doubled four times */
	/* 300 unread (queued 30 at a time: the buffer holds 64 operations): the newest 256 kept */
	for (k = 0; k < 300; k++) {
		assert_int_equal(daq_pipe_session(f.p, &s, &req[k], NULL), 0);
		if (k % 30 == 29)
			done_posted_wait(&f, k + 1);
	}
	for (k = 300 - 256; k < 300; k++) {
		assert_int_equal(daq_pipe_done_next(f.p, &d), 1);
		assert_int_equal(d.req, req[k]);
	}
	assert_int_equal(daq_pipe_done_next(f.p, &d), 0);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * The completion queue cannot grow (its doubling to 8 entries is refused)
 * while 4 wait unread and a fifth is posted: the oldest goes, as at
 * DONE_MAX, but counted (and said in the log), not silently; the 4 newest
 * are kept in order and the queue still works at 4 entries.
 */
static void
done_queue_grow_fails_said(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	struct db_session s;
	struct daq_done d;
	uint32_t req[6];
	int k;

	(void)state;
	pfx_open(&f, 1.0, 5.0, 0);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	__atomic_store_n(&malloc_fail_bytes, 8 * sizeof(struct daq_done), __ATOMIC_SEQ_CST);
	for (k = 0; k < 5; k++)
		assert_int_equal(daq_pipe_session(f.p, &s, &req[k], NULL), 0);
	done_posted_wait(&f, 5);
	assert_int_equal(__atomic_load_n(&malloc_fail_bytes, __ATOMIC_SEQ_CST), 0);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.done_slots, 4);
	assert_int_equal(st.done_lost_oom, 1);
	for (k = 1; k < 5; k++) {
		assert_int_equal(daq_pipe_done_next(f.p, &d), 1);
		assert_int_equal(d.req, req[k]);
	}
	assert_int_equal(daq_pipe_done_next(f.p, &d), 0);
	assert_int_equal(daq_pipe_session(f.p, &s, &req[5], NULL), 0);
	wait_done(f.p, req[5], &d);
	assert_true(d.ok);
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/* A plain run request of nch channels (no calibration, no zero). */
static void
run_req_fill(struct daq_run_req *rq, int nch)
{
	int c;

	snprintf(rq->run.kind, sizeof rq->run.kind, "run");
	rq->run.nominal_speed_mps = 2.0;
	rq->run.measured_speed_mps = rq->run.wait_s = NAN;
	rq->run.scan_period_ns = PERIOD_NS;
	snprintf(rq->run.source, sizeof rq->run.source, "test");
	rq->nch = nch;
	for (c = 0; c < nch; c++) {
		snprintf(rq->ch[c].name, sizeof rq->ch[c].name, "c%d", c);
		snprintf(rq->ch[c].quantity, sizeof rq->ch[c].quantity, "drag");
		rq->ch[c].range_min = -10;
		rq->ch[c].range_max = 10;
		rq->ch[c].maxdata = 0xffff;
		rq->ch[c].sample_bytes = 2;
		snprintf(rq->ch[c].converter, sizeof rq->ch[c].converter, "linear");
		rq->ch[c].zero_volts = NAN;
	}
}

/*
 * A replay queues a run's open, close and the next run's open before the
 * first open's completion is read.  When that first open fails, the
 * abandon it calls for must forget that run only: before, it forgot the
 * run active now (the next one, opened in the writer), whose data were
 * then dropped and whose close was refused ("no run is being recorded"),
 * leaving it open in the database.
 */
static void
abandon_only_failed_open(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session s;
	uint32_t req1, req2, creq, sreq;

	assert_non_null(rq);
	pfx_open(&f, 0.25, 10.0, 0);
	run_req_fill(rq, f.nch);
	/* no session yet: this open fails in the writer */
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req1, NULL), 0);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &creq, NULL), 0);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &sreq, NULL), 0);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req2, NULL), 0);
	free(rq);
	wait_any(f.p, req1, &d);
	assert_false(d.ok);
	daq_pipe_run_abandon(f.p, d.req);
	assert_true(daq_pipe_active(f.p));
	push(&f, 0, 500, 100, NULL);
	close_and_check(&f, 500, 250, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A database that refuses to close any run while ctl.full = 1 (set here),
 * as a full disk refuses the close's transaction.
 */
static void
close_refused_while_full(const char *path)
{
	sql_on(path, "CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1); "
	    "CREATE TRIGGER tfull BEFORE UPDATE OF status ON runs WHEN NEW.status <> 'open' AND "
	    "(SELECT full FROM ctl) = 1 BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;");
}

/*
 * f's database set to refuse closes (close_refused_while_full), run 0
 * opened with scans scans of the pattern, and its close asked for: *d is
 * that close's completion, failed (the close kept for a retry).
 */
static void
close_refused_run(struct pfx *f, int64_t scans, struct daq_done *d)
{
	uint32_t req;

	close_refused_while_full(f->path);
	open_run(f, 0);
	push(f, 0, scans, 100, NULL);
	assert_int_equal(daq_pipe_run_close(f->p, NULL, &req, NULL), 0);
	wait_any(f->p, req, d);
	assert_false(d->ok);
}

/* The completion of a kept close's retry into *d (10 s at most). */
static void
wait_retried(struct pfx *f, struct daq_done *d)
{
	double t0;
	int seen = 0;

	for (t0 = util_mono_s(); !seen; ) {
		struct pollfd pfd = { daq_pipe_done_fd(f->p), POLLIN, 0 };
		while (!seen && daq_pipe_done_next(f->p, d) == 1)
			seen = d->retried;
		if (!seen && util_mono_s() - t0 > 10.0)
			fail_msg("no completion for the retried close in 10 s");
		if (!seen)
			poll(&pfd, 1, 100);
	}
}

/*
 * A kept close whose run is no longer open (closed by another program,
 * e.g. a second tankd marking it interrupted) is dropped, not retried for
 * ever: no run opens while a close is kept, so the pipeline would refuse
 * every run after it.
 */
static void
close_pending_run_closed_elsewhere(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_run r;
	uint32_t req;

	assert_non_null(rq);
	pfx_open(&f, 0.25, 10.0, 0);
	close_refused_run(&f, 300, &d);
	/* another program closes run 1; the "disk" stays full for the writer */
	sql_on(f.path, "BEGIN; UPDATE ctl SET full = 0; UPDATE runs SET status = 'interrupted' "
	    "WHERE id = 1; UPDATE ctl SET full = 1; COMMIT;");
	usleep(600000);	/* idle retries (every 0.2 s) find it closed */
	sql_on(f.path, "UPDATE ctl SET full = 0");
	run_req_fill(rq, f.nch);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	free(rq);
	wait_any(f.p, req, &d);
	if (!d.ok)
		fail_msg("run 2 refused: %s", d.msg);
	push(&f, 0, 500, 100, NULL);
	close_and_check(&f, 500, 250, 0, &d);
	assert_string_equal(d.status, "ok");
	get_run(f.path, 1, &r, NULL, NULL);
	assert_string_equal(r.status, "interrupted");
	pfx_cleanup(&f);
}

/*
 * A session asked for while a run's data transaction is open (blocks
 * written, the commit point not reached: blocks are shorter than a
 * commit interval here) is stored in a commit of its own before its id is given
 * back.  Before, it joined that transaction, so it was acknowledged
 * before it was durable, and a later failure of the run's data rolled it
 * back with them: the id tankd had handed out named no session, and the
 * next run in it would fail on its FOREIGN KEY.  A trigger refuses the run's
 * blocks once a second session exists, as a disk that fills would.
 */
static void
session_mid_run_is_its_own_commit(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_session s;
	uint32_t req;
	int64_t sid;
	sqlite3 *h;
	sqlite3_stmt *st;

	pfx_open(&f, 200.0, 400.0, 0);
	sql_on(f.path, "CREATE TRIGGER bfail BEFORE INSERT ON blocks WHEN (SELECT count(*) FROM "
	    "sessions) > 1 BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;");
	open_run(&f, 0);
	push(&f, 0, 100000, 800, NULL);	/* blocks in the open transaction (200 s commits) */
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_true(d.ok);
	sid = d.session_id;
	push(&f, 100000, 100000, 800, NULL);	/* its blocks are refused: the transaction rolls back */
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(sqlite3_open(f.path, &h), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h, "SELECT count(*) FROM sessions WHERE id = ?", -1, &st,
	    NULL), SQLITE_OK);
	sqlite3_bind_int64(st, 1, sid);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	assert_int_equal(sqlite3_column_int(st, 0), 1);
	sqlite3_finalize(st);
	/*
	 * and the run's blocks written before it were committed first (the
	 * transaction was open: the old code lost the session with it), the
	 * run's scan count what they hold
	 */
	assert_int_equal(sqlite3_prepare_v2(h, "SELECT coalesce(sum(n), 0), (SELECT scan_count "
	    "FROM runs WHERE id = 1) FROM blocks WHERE run_id = 1 AND channel_idx = 0", -1, &st,
	    NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	assert_true(sqlite3_column_int64(st, 0) > 0);
	assert_true(sqlite3_column_int64(st, 0) <= 100000);
	assert_int_equal(sqlite3_column_int64(st, 1), sqlite3_column_int64(st, 0));
	sqlite3_finalize(st);
	sqlite3_close(h);
	pfx_cleanup(&f);
}

/*
 * A kept close stored on retry says so with a completion of its own
 * (retried, req 0) carrying the run's end as stored, which tankd gives
 * "run wait" and "tank status" in place of the failure.  Before, nothing
 * said it: tankd answered the failure for as long as it ran.
 */
static void
close_retried_is_posted(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_run r;
	double t0;
	int seen = 0;

	pfx_open(&f, 0.25, 10.0, 0);
	close_refused_run(&f, 300, &d);
	assert_false(d.retried);
	sql_on(f.path, "UPDATE ctl SET full = 0");
	t0 = util_mono_s();
	while (!seen && util_mono_s() - t0 < 5.0) {
		struct pollfd pfd = { daq_pipe_done_fd(f.p), POLLIN, 0 };
		while (!seen && daq_pipe_done_next(f.p, &d) == 1)
			seen = d.retried;
		if (!seen)
			poll(&pfd, 1, 100);
	}
	if (!seen)
		fail_msg("no completion for the retried close in 5 s");
	get_run(f.path, 1, &r, NULL, NULL);
	assert_int_equal(d.req, 0);
	assert_true(d.ok);
	assert_int_equal(d.kind, DAQ_DONE_RUN_CLOSE);
	assert_int_equal(d.run_id, 1);
	assert_string_equal(d.status, "disk_full");
	assert_string_equal(r.status, "disk_full");
	assert_int_equal(d.scans, r.scan_count);
	assert_string_equal(d.run_kind, "run");
	pfx_cleanup(&f);
}

/* writer_error names failure and, within 5 s, says when storing went on */
static void
writer_error_until_resolved(struct daq_pipe *p, const char *failure)
{
	struct daq_pipe_stats st;
	double t0 = util_mono_s();

	for (;;) {
		daq_pipe_stats(p, &st);
		if (strstr(st.writer_error, failure) && strstr(st.writer_error, "; storing went on at "))
			return;
		if (util_mono_s() - t0 > 5.0)
			fail_msg("writer_error 5 s after storing went on: '%s'", st.writer_error);
		usleep(20000);
	}
}

/*
 * A run shorter than the commit interval (300 scans, 10 s commits) whose
 * close is refused (a trigger, as a full disk refuses a statement or a
 * cache spill): its scans are committed before the close is tried, so
 * they are stored while the close is kept, and the retry closes the run
 * disk_full with all of them, its event saying they were stored.  Before,
 * the close shared the data's transaction and its rollback took them:
 * the run was kept, then closed, disk_full with 0 scans.
 */
static void
close_refused_keeps_scans(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_run r;

	(void)state;
	pfx_open(&f, 10.0, 20.0, 0);
	close_refused_run(&f, 300, &d);
	/* stored while the close waits: the retry cannot be what stored them */
	assert_int_equal(check_stored(f.path, 1, 0, 1 << 30), 300);	/* one block here */
	get_run(f.path, 1, &r, NULL, NULL);
	assert_string_equal(r.status, "open");
	assert_int_equal(r.scan_count, 300);
	sql_on(f.path, "UPDATE ctl SET full = 0");
	wait_retried(&f, &d);
	assert_string_equal(d.status, "disk_full");
	assert_int_equal(d.scans, 300);
	daq_pipe_close(f.p, NULL);
	get_run(f.path, 1, &r, NULL, NULL);
	assert_string_equal(r.status, "disk_full");
	assert_int_equal(r.scan_count, 300);
	assert_int_equal(check_stored(f.path, 1, 0, 1 << 30), 300);	/* one block here */
	disk_full_event_says(f.path, 1, "its 300 scans were stored before it");
	disk_full_event_says(f.path, 1, "disk full (test)");
	pfx_cleanup(&f);
}

/*
 * A session stored while a run's close is kept: writer_error still gives
 * the close's failure and that it is retried, and only the retry's commit
 * says storing went on.  Before, the session's commit appended "storing
 * went on" (R9), though the run was still not closed.
 */
static void
session_while_close_kept(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db_session s;
	uint32_t req;

	(void)state;
	pfx_open(&f, 0.25, 10.0, 0);
	close_refused_run(&f, 300, &d);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &req, NULL), 0);
	wait_done(f.p, req, &d);
	/* the session is committed once its completion is posted */
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "disk full (test)") == NULL ||
	    strstr(st.writer_error, "retried meanwhile") == NULL ||
	    strstr(st.writer_error, "storing went on") != NULL)
		fail_msg("writer_error after a session, the close still kept: '%s'",
		    st.writer_error);
	sql_on(f.path, "UPDATE ctl SET full = 0");
	writer_error_until_resolved(f.p, "disk full (test)");
	daq_pipe_close(f.p, NULL);
	pfx_cleanup(&f);
}

/*
 * A kept close's retry that gives up behind another program's lock (200
 * ms budget, 20 ms busy timeout): writer_error gives the close's failure
 * again, not "the writer waits".  The second refusal comes after the
 * first said the writer waits, so once it is counted, only a give-up
 * changes writer_error.  Before, "the writer waits" stayed for as long as
 * the lock was held (also behind a run start, which retries the close
 * first), and the run start answered only that the close was not stored.
 */
static void
kept_close_retry_gives_up_said(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;
	int64_t refusals = 0;
	double t0;
	int said = 0;

	(void)state;
	g_busy_ms = 20;
	g_lock_wait_ms = 200;
	g_lock_refusals = &refusals;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = g_lock_wait_ms = 0;
	g_lock_refusals = NULL;
	close_refused_run(&f, 300, &d);
	assert_int_equal(sqlite3_open(f.path, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, "BEGIN IMMEDIATE", NULL, NULL, NULL), SQLITE_OK);
	for (t0 = util_mono_s(); __atomic_load_n(&refusals, __ATOMIC_RELAXED) < 2; usleep(10000))
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the retry never met the lock twice");
	for (t0 = util_mono_s(); !said && util_mono_s() - t0 <= 10.0; usleep(10000)) {
		daq_pipe_stats(f.p, &st);
		said = strstr(st.writer_error, "disk full (test)") &&
		    strstr(st.writer_error, "retried meanwhile") &&
		    !strstr(st.writer_error, "the writer waits");
	}
	/* the lock let go before any failure, so no later case meets this pipeline's lock */
	assert_int_equal(sqlite3_exec(h, "UPDATE ctl SET full = 0; COMMIT", NULL, NULL, NULL),
	    SQLITE_OK);
	sqlite3_close(h);
	if (!said) {
		daq_pipe_close(f.p, NULL);
		fail_msg("writer_error after the retry gave up: '%s'", st.writer_error);
	}
	writer_error_until_resolved(f.p, "disk full (test)");
	daq_pipe_close(f.p, NULL);
	disk_full_event_says(f.path, 1, "disk full (test)");
	pfx_cleanup(&f);
}

/*
 * A run open that gives up behind another program's lock (200 ms budget,
 * 20 ms busy timeout): writer_error says the wait failed, not that the
 * writer waits; once the lock is free the next run's commit says storing
 * went on.  Before, a run open's failure was never writer_error, so "the
 * writer waits" stayed, then got "; storing went on" appended.
 */
static void
run_open_gives_up_said(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session s;
	sqlite3 *h;
	uint32_t req;

	(void)state;
	assert_non_null(rq);
	g_busy_ms = 20;
	g_lock_wait_ms = 200;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = g_lock_wait_ms = 0;
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &req, NULL), 0);
	wait_done(f.p, req, NULL);
	assert_int_equal(sqlite3_open(f.path, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, "BEGIN IMMEDIATE", NULL, NULL, NULL), SQLITE_OK);
	run_req_fill(rq, f.nch);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	wait_any(f.p, req, &d);
	assert_false(d.ok);
	/* said before the completion is posted */
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "has held the database's lock") == NULL ||
	    strstr(st.writer_error, "storing failed") == NULL ||
	    strstr(st.writer_error, "the writer waits") != NULL)
		fail_msg("writer_error after the run open gave up: '%s'", st.writer_error);
	daq_pipe_run_abandon(f.p, d.req);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	free(rq);
	wait_done(f.p, req, &d);
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "storing failed; storing went on at ") == NULL)
		fail_msg("writer_error once a run opened: '%s'", st.writer_error);
	push(&f, 0, 500, 100, NULL);
	close_and_check(&f, 500, 250, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A run open refused by a full disk (a trigger refuses the run's row
 * while ctl.full = 1, as close_refused_while_full does for the close):
 * writer_error gives the failure, as for a data failure, and once there
 * is room the next run's commit says storing went on.  Before, only the
 * run start's answer said it; writer_error stayed empty.
 */
static void
run_open_refused_while_full_said(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session s;
	uint32_t req;

	(void)state;
	assert_non_null(rq);
	pfx_open(&f, 0.25, 10.0, 0);
	sql_on(f.path, "CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1); "
	    "CREATE TRIGGER rfull BEFORE INSERT ON runs WHEN (SELECT full FROM ctl) = 1 "
	    "BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;");
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &req, NULL), 0);
	wait_done(f.p, req, NULL);
	run_req_fill(rq, f.nch);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	wait_any(f.p, req, &d);
	assert_false(d.ok);
	assert_non_null(strstr(d.msg, "disk full (test)"));
	/* said before the completion is posted */
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "disk full (test)") == NULL ||
	    strstr(st.writer_error, "storing went on") != NULL)
		fail_msg("writer_error after the run open was refused: '%s'", st.writer_error);
	daq_pipe_run_abandon(f.p, d.req);
	sql_on(f.path, "UPDATE ctl SET full = 0");
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	free(rq);
	wait_done(f.p, req, &d);
	writer_error_until_resolved(f.p, "disk full (test)");
	push(&f, 0, 500, 100, NULL);
	close_and_check(&f, 500, 250, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

/*
 * A run's data refused (a full disk: a trigger refuses its blocks while
 * ctl.full = 1), then room again: once the run's close is stored,
 * directly or (its close refused too, as on a disk still full when the
 * run ends) by the retry, writer_error says when storing went on.  Before,
 * the failed run's flag outlived its close (w_failed stayed set until the
 * next run opened), so neither the close's commit nor the retry's, nor a
 * session stored after them, said it: tank status read as if the disk
 * were still full until the next run's first commit.  t_daq_close_kept.sh
 * refuses only the close, which left the data's flag unset.
 */
static void
data_failure_resolved_by_close(void **state)
{
	static const char *const refuse[] = {
		/* the data only: the close is stored at once */
		"CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1); "
		"CREATE TRIGGER bfull BEFORE INSERT ON blocks WHEN (SELECT full FROM ctl) = 1 "
		"BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;",
		/* and the close: kept, stored by the retry */
		"CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1); "
		"CREATE TRIGGER bfull BEFORE INSERT ON blocks WHEN (SELECT full FROM ctl) = 1 "
		"BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END; "
		"CREATE TRIGGER tfull BEFORE UPDATE OF status ON runs WHEN NEW.status <> 'open' AND "
		"(SELECT full FROM ctl) = 1 BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;",
	};
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db_run r;
	uint32_t req;
	double t0;
	int k;

	(void)state;
	for (k = 0; k < 2; k++) {
		pfx_open(&f, 0.25, 10.0, 0);
		sql_on(f.path, refuse[k]);
		open_run(&f, 0);
		push(&f, 0, 600, 100, NULL);	/* past the 250-scan commit point: refused */
		t0 = util_mono_s();
		do {
			daq_pipe_stats(f.p, &st);
			if (util_mono_s() - t0 > 5.0)
				fail_msg("case %d: the blocks were not refused: '%s'", k, st.writer_error);
			usleep(20000);
		} while (strstr(st.writer_error, "disk full (test)") == NULL);
		if (k == 0)
			sql_on(f.path, "UPDATE ctl SET full = 0");
		assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
		wait_any(f.p, req, &d);
		assert_int_equal(d.ok, k == 0);
		if (k == 1) {
			/* the failed close is said, storing not said to go on */
			daq_pipe_stats(f.p, &st);
			assert_null(strstr(st.writer_error, "storing went on"));
			sql_on(f.path, "UPDATE ctl SET full = 0");	/* the idle retry stores it */
		}
		writer_error_until_resolved(f.p, "disk full (test)");
		daq_pipe_close(f.p, NULL);
		get_run(f.path, 1, &r, NULL, NULL);
		assert_string_equal(r.status, "disk_full");
		pfx_cleanup(&f);
	}
}

/*
 * A run's data refused (a full disk: a trigger refuses its blocks), room
 * again, then an operator's note waits behind another program's lock and
 * gets in (the default 60 s budget, busy timeout 20 ms): the rest of the
 * run is still not stored, so writer_error still says why, and so does
 * the run's disk_full event.  Before, the lock's release ("storing went on
 * after it") replaced the disk's failure, in tank status for the rest of
 * the run and as the event's reason, as 99f8455 fixed for a wait that
 * gave up.  The close waits behind the lock too: its commit says storing
 * went on after the disk's failure, not after the lock's release.
 */
static void
data_failure_outlives_lock_wait(void **state)
{
	struct pfx f;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;
	double t0;

	(void)state;
	g_busy_ms = 20;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = 0;
	sql_on(f.path, "CREATE TABLE ctl(full INTEGER); INSERT INTO ctl VALUES (1); "
	    "CREATE TRIGGER bfull BEFORE INSERT ON blocks WHEN (SELECT full FROM ctl) = 1 "
	    "BEGIN SELECT RAISE(ABORT, 'disk full (test)'); END;");
	open_run(&f, 0);
	push(&f, 0, 600, 100, NULL);	/* past the 250-scan commit point: refused */
	t0 = util_mono_s();
	do {
		daq_pipe_stats(f.p, &st);
		if (util_mono_s() - t0 > 5.0)
			fail_msg("the blocks were not refused: '%s'", st.writer_error);
		usleep(20000);
	} while (strstr(st.writer_error, "disk full (test)") == NULL);
	sql_on(f.path, "UPDATE ctl SET full = 0");
	h = lock_hold(f.path);
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "note", "behind the lock", NULL), 0);
	/* the message stands until the lock is released (60 s at most) */
	writer_error_until_says(f.p, "the writer waits", "the note does not wait for the lock", &st);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	note_until_stored(h);
	sqlite3_close(h);
	data_failure_still_said(f.p, "disk full (test)");
	/* the close behind the lock too: its commit says storing went on, after the failure */
	h = lock_hold(f.path);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	writer_error_until_says(f.p, "the writer waits", "the close does not wait for the lock", &st);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	disk_full_close_said(&f, req, "disk full (test)");
	pfx_cleanup(&f);
}

/*
 * A run's close refused (a full disk: a trigger refuses closing a run),
 * kept, and its retry then waits behind another program's lock (the
 * default 60 s budget, busy timeout 20 ms); the lock's holder frees the
 * "disk" and lets go.  writer_error must still name the close's failure,
 * and the retry's commit says storing went on after it, as for a run's
 * data (data_failure_outlives_lock_wait).  Before, the close's failure was
 * cleared as it was kept, so the lock's release ("storing went on after
 * it") replaced it: tank status named no failure.  The lock is taken after
 * writer_error says the close failed and is waited for until the writer
 * says it waits, so no timing decides what is checked.
 */
static void
kept_close_failure_outlives_lock_wait(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;

	(void)state;
	g_busy_ms = 20;
	pfx_open(&f, 0.25, 10.0, 0);
	g_busy_ms = 0;
	close_refused_run(&f, 600, &d);
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "disk full (test)") == NULL ||
	    strstr(st.writer_error, "retried meanwhile") == NULL)
		fail_msg("writer_error after the failed close: '%s'", st.writer_error);
	/* the idle retry (every 0.2 s) meets the lock and waits for it */
	h = lock_hold(f.path);
	writer_error_until_says(f.p, "the writer waits", "the retry does not wait for the lock", &st);
	/* room again, and the lock let go, in one commit */
	assert_int_equal(sqlite3_exec(h, "UPDATE ctl SET full = 0; COMMIT", NULL, NULL, NULL),
	    SQLITE_OK);
	sqlite3_close(h);
	wait_retried(&f, &d);
	assert_string_equal(d.status, "disk_full");
	daq_pipe_stats(f.p, &st);
	if (strstr(st.writer_error, "disk full (test)") == NULL ||
	    strstr(st.writer_error, "; storing went on at ") == NULL ||
	    strstr(st.writer_error, "storing went on after it") != NULL)
		fail_msg("writer_error once the retry is stored: '%s'", st.writer_error);
	daq_pipe_close(f.p, NULL);
	disk_full_event_says(f.path, d.run_id, "disk full (test)");
	pfx_cleanup(&f);
}

/* Record run n of 1000 scans (pattern) on f's pipeline and wait for its close. */
static void
record_1000(struct pfx *f, int n)
{
	struct daq_done d;
	uint32_t creq;

	open_run(f, 1000);
	creq = push(f, 0, 1000, 100, NULL);
	assert_true(creq != 0);
	wait_done(f->p, creq, &d);
	assert_int_equal(d.run_id, n);
	assert_string_equal(d.status, "ok");
}

/* Copy file from to to (cp: the test's own copy, as a lab's). */
static void
copy_file(const char *from, const char *to)
{
	char cmd[700];

	snprintf(cmd, sizeof cmd, "cp '%s' '%s'", from, to);
	assert_int_equal(system(cmd), 0);
}

/* The size of path, -1 when there is none. */
static long long
file_size(const char *path)
{
	struct stat sb;

	return stat(path, &sb) == 0 ? (long long)sb.st_size : -1;
}

/*
 * A tank reader (a read-only db_open: tank runs, report) has the file open
 * as the pipeline stops (tankd's SIGTERM, the end of tank replay --to),
 * and then the .db is copied alone, without its -wal (a day's recording
 * taken on a USB stick): the copy must hold every run and every sample.
 * Before, the writer was not the last connection to close, so SQLite's
 * checkpoint at the last close did not run and the runs stayed in the
 * -wal: the copy held none of them.  Case 0: the reader has read and holds
 * no transaction; the WAL starts over (0 bytes), so a later read-only
 * open is the last to close and removes it (a -wal that holds commits is
 * left as found).  Case 1: the reader is inside a read transaction begun
 * after the last commit (a report reading); the checkpoint waits for it
 * (the busy timeout, 20 ms here) and copies every commit, though the WAL
 * cannot start over.  Case 2: the reader's transaction began before run
 * 2, whose commits cannot go into the file under its snapshot: they stay
 * in the -wal, the log says the file must go with it, and the two
 * together hold both runs (nothing is lost).
 */
static void
stop_leaves_file_whole(void **state)
{
	struct pfx f;
	struct db *rd, *db;
	struct db_run r;
	char copy[300], wal[300], said[4096] = "";
	FILE *log;
	int k, fd2;

	(void)state;
	for (k = 0; k < 3; k++) {
		g_busy_ms = 20;
		pfx_open(&f, 0.25, 10.0, 0);
		g_busy_ms = 0;
		record_1000(&f, 1);
		assert_int_equal(db_open(f.path, DB_OPEN_READONLY, 0, &rd, NULL), 0);
		if (k == 2) {
			assert_int_equal(db_begin_read(rd, NULL), 0);
			assert_int_equal(db_run_get(rd, 1, &r, NULL), 0);
		}
		record_1000(&f, 2);
		if (k == 0)
			assert_int_equal(db_run_get(rd, 2, &r, NULL), 0);
		if (k == 1) {
			assert_int_equal(db_begin_read(rd, NULL), 0);
			assert_int_equal(db_run_get(rd, 2, &r, NULL), 0);
		}
		/* the writer's log (stderr) into a file while it stops */
		assert_non_null(log = tmpfile());
		fflush(stderr);
		assert_true((fd2 = dup(2)) >= 0);
		assert_int_equal(dup2(fileno(log), 2), 2);
		daq_pipe_close(f.p, NULL);
		fflush(stderr);
		dup2(fd2, 2);
		close(fd2);
		rewind(log);
		said[fread(said, 1, sizeof said - 1, log)] = '\0';
		fclose(log);
		fputs(said, stderr);
		/* the lab's copy, taken while the reader still has the file open */
		snprintf(copy, sizeof copy, "%s/copy.db", f.dir);
		copy_file(f.path, copy);
		if (k < 2) {
			assert_null(strstr(said, "copy the two together"));
			assert_int_equal(check_stored(copy, 1, 0, 250), 1000);
			assert_int_equal(check_stored(copy, 2, 0, 250), 1000);
		} else {
			if (strstr(said, "copy the two together") == NULL)
				fail_msg("the stop behind an older snapshot said: '%s'", said);
			snprintf(wal, sizeof wal, "%s-wal", f.path);
			snprintf(copy, sizeof copy, "%s/copy.db-wal", f.dir);
			copy_file(wal, copy);
			snprintf(copy, sizeof copy, "%s/copy.db", f.dir);
			assert_int_equal(check_stored(copy, 1, 0, 250), 1000);
			assert_int_equal(check_stored(copy, 2, 0, 250), 1000);
		}
		if (k < 2) {
			assert_int_equal(db_open(copy, DB_OPEN_READONLY, 0, &db, NULL), 0);
			assert_int_equal(db_run_get(db, 2, &r, NULL), 0);
			assert_string_equal(r.status, "ok");
			assert_int_equal(r.scan_count, 1000);
			db_close(db);
		}
		if (k > 0)
			db_rollback(rd);
		db_close(rd);
		snprintf(wal, sizeof wal, "%s-wal", f.path);
		if (k == 0) {
			/* started over: the next read-only open, last to close, removes it */
			assert_int_equal(file_size(wal), 0);
			assert_int_equal(db_open(f.path, DB_OPEN_READONLY, 0, &db, NULL), 0);
			assert_int_equal(db_run_get(db, 2, &r, NULL), 0);
			db_close(db);
			assert_int_equal(file_size(wal), -1);
		}
		pfx_cleanup(&f);
	}
}

/*
 * A replay closes each run with its recorded status ("ok"); when the copy
 * itself lost scans (the buffer full: clip events take slots the reader's
 * room left for data), the copy is not whole and must not say "ok".
 * Before, the requested status won over the loss.
 */
static void
requested_ok_with_loss(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db_run r;
	uint32_t req;

	pfx_open(&f, 0.1, 0.3, 50);
	open_run(&f, 0);
	push(&f, 0, 3000, 100, NULL);		/* far more than 4 slots: a drop */
	daq_pipe_stats(f.p, &st);
	assert_true(st.lost > 0);
	assert_int_equal(daq_pipe_run_close(f.p, "ok", &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_true(d.lost > 0);
	assert_string_equal(d.status, "overrun");
	daq_pipe_close(f.p, NULL);
	get_run(f.path, d.run_id, &r, NULL, NULL);
	assert_string_equal(r.status, "overrun");
	pfx_cleanup(&f);
}

/*
 * Closes that cannot be stored (the disk full), one after another: every
 * run must still end closed once the disk takes them again, in its own
 * session.  A trigger refuses closing any run while ctl.full = 1, as a
 * full disk refuses the close's transaction.  Before, the writer kept one
 * failed close: run 2 opened regardless and its failed close replaced run
 * 1's, which stayed open (later "interrupted"); and a close retried after
 * "session new" put its events in the new session.
 */
static void
close_pending_twice(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_run_req *rq = calloc(1, sizeof *rq);
	struct db_session s;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int64_t run1;
	double t0;
	int full = 0;

	assert_non_null(rq);
	pfx_open(&f, 0.25, 10.0, 0);
	close_refused_run(&f, 500, &d);
	run1 = 1;	/* the new database's first run */
	/* a new session, then a second run while run 1's close is still refused */
	memset(&s, 0, sizeof s);
	s.water_temperature_c = s.scale = NAN;
	assert_int_equal(daq_pipe_session(f.p, &s, &req, NULL), 0);
	wait_done(f.p, req, NULL);
	run_req_fill(rq, f.nch);
	assert_int_equal(daq_pipe_run_open(f.p, rq, &req, NULL), 0);
	free(rq);
	wait_any(f.p, req, &d);
	if (d.ok) {
		push(&f, 0, 500, 100, NULL);
		assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
		wait_any(f.p, req, &d);
	} else
		daq_pipe_run_abandon(f.p, d.req);
	/* the disk takes writes again: every run must end closed */
	sql_on(f.path, "UPDATE ctl SET full = 0");
	t0 = util_mono_s();
	do {
		usleep(100000);
		get_run(f.path, run1, &r, NULL, NULL);
	} while (strcmp(r.status, "open") != 0 ? 0 : util_mono_s() - t0 < 5.0);
	assert_string_equal(r.status, "disk_full");
	get_run(f.path, run1, &r, &ev, &nev);
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "disk_full") == 0) {
			full++;
			assert_int_equal(ev[i].session_id, r.session_id);
		}
	assert_int_equal(full, 1);
	free(ev);
	daq_pipe_close(f.p, NULL);
	{
		sqlite3 *h;
		sqlite3_stmt *st;

		assert_int_equal(sqlite3_open(f.path, &h), SQLITE_OK);
		assert_int_equal(sqlite3_prepare_v2(h, "SELECT count(*) FROM runs WHERE status = "
		    "'open'", -1, &st, NULL), SQLITE_OK);
		assert_int_equal(sqlite3_step(st), SQLITE_ROW);
		assert_int_equal(sqlite3_column_int(st, 0), 0);
		sqlite3_finalize(st);
		/* run 1's scan_count is what its blocks hold */
		assert_int_equal(sqlite3_prepare_v2(h, "SELECT scan_count, (SELECT coalesce(sum(n), 0) "
		    "FROM blocks WHERE run_id = 1 AND channel_idx = 0) FROM runs WHERE id = 1", -1, &st,
		    NULL), SQLITE_OK);
		assert_int_equal(sqlite3_step(st), SQLITE_ROW);
		assert_int_equal(sqlite3_column_int64(st, 0), sqlite3_column_int64(st, 1));
		sqlite3_finalize(st);
		sqlite3_close(h);
	}
	pfx_cleanup(&f);
}

/*
 * An overrun that ends while the run goes on: its event is queued as the
 * next chunk is staged (the drop ends when a slot is free again), and
 * that chunk must still be stored as acquired.  check_stored compares
 * every stored count with the pattern; a ring that gave the event the
 * chunk's storage slot stored another slot's counts there.
 */
static void
overrun_then_data(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	double t0;
	int64_t lost;

	pfx_open(&f, 0.1, 0.3, 50);
	open_run(&f, 0);
	push(&f, 0, 3000, 100, NULL);		/* far more than 4 slots: a drop */
	daq_pipe_stats(f.p, &st);
	lost = st.lost;
	assert_true(lost > 0);
	t0 = util_mono_s();
	do {
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the writer never caught up");
		usleep(10000);
		daq_pipe_stats(f.p, &st);
	} while (st.ring_used > 0);
	push(&f, 3000, 300, 100, NULL);	/* the drop ends with the first of these (3 slots of 4) */
	close_and_check(&f, 3300 - lost, 100, 1, &d);
	assert_string_equal(d.status, "overrun");
	pfx_cleanup(&f);
}

/*
 * The value of scan, channel c in random_interleavings: the pattern, with
 * counts at the limits (0, 0xffff) scattered in by a hash, so that clip
 * episodes begin in many chunks, each queueing a clip event (the first
 * ten a channel) while its chunk is staged.
 */
static uint32_t
rvalue(uint64_t seed, int64_t scan, int c)
{
	uint64_t h = (seed ^ ((uint64_t)scan * 0x9E3779B97F4A7C15ULL)) + (uint64_t)c * 0xBF58476D1CE4E5B9ULL;

	h ^= h >> 31;
	h *= 0x94D049BB133111EBULL;
	h ^= h >> 29;
	if (h % 97 == 0)
		return 0;
	if (h % 89 == 0)
		return 0xffff;
	return pattern(scan, c);
}

/* ctx: the seed */
static uint32_t
rvalue_at(const void *ctx, int64_t scan, int c)
{
	return rvalue(*(const uint64_t *)ctx, scan, c);
}

/*
 * Every stored count is the count acquired, whatever goes through the
 * buffer with it: four seeds, each a run fed 40 chunks of 1-700 scans
 * with counts at the limits scattered in (clip events), operator notes
 * queued between chunks, a 2 ms-a-commit writer behind a 0.3 s buffer
 * (overruns) and pauses that let it catch up (overruns that end mid-run,
 * each said as the next chunk is staged).  Every stored count must be
 * the one pushed at its scan, stored + lost must be all of them, and
 * blocks must follow each other or leave a gap, never overlap.
 */
static void
random_interleavings(void **state)
{
	uint64_t seed;

	for (seed = 1; seed <= 4; seed++) {
		struct pfx f;
		struct daq_done d;
		uint32_t buf[700 * NCH], req;
		uint64_t rng = seed * 7919;
		int64_t total = 0;
		int round, c, k;

		pfx_open(&f, 0.05, 0.3, 2);
		open_run(&f, 0);
		for (round = 0; round < 40; round++) {
			int64_t n;

			rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
			n = 1 + (int64_t)((rng >> 33) % 700);
			for (k = 0; k < n; k++)
				for (c = 0; c < NCH; c++)
					buf[k * NCH + c] = rvalue(seed, total + k, c);
			daq_pipe_scans(f.p, buf, (size_t)n, -1, NULL);
			total += n;
			if (round % 7 == 3)
				assert_int_equal(daq_pipe_event(f.p, 1, -1, "note", "between chunks", NULL), 0);
			if (round % 5 == 4)
				usleep(20000);
		}
		assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
		wait_done(f.p, req, &d);
		assert_int_equal(d.scans + d.lost, total);
		daq_pipe_close(f.p, NULL);
		/* 0.05 s commits at 1 kHz: blocks of 50 */
		assert_int_equal(check_stored_as(f.path, d.run_id, 1, 50, rvalue_at, &seed), d.scans);
		pfx_cleanup(&f);
	}
}

static void
clipping(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct db_event *ev;
	struct db_run r;
	uint32_t buf[100 * NCH], req;
	size_t nev, i;
	int k, clips = 0, summary = 0;

	pfx_open(&f, 0.05, 10.0, 0);
	open_run(&f, 0);
	for (k = 0; k < 100; k++) {
		buf[k * NCH] = pattern(k, 0);
		buf[k * NCH + 1] = (k >= 10 && k < 20) ? 0 : k == 50 ? 0xffff : pattern(k, 1);
	}
	daq_pipe_scans(f.p, buf, 100, -1, NULL);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "ok");
	daq_pipe_close(f.p, NULL);
	get_run(f.path, d.run_id, &r, &ev, &nev);
	for (i = 0; i < nev; i++) {
		if (strcmp(ev[i].kind, "clip") != 0)
			continue;
		assert_int_equal(ev[i].channel_idx, 1);
		if (strstr(ev[i].detail, "in 11 scans"))
			summary++;
		else if (ev[i].scan == 10) {
			assert_non_null(strstr(ev[i].detail, "bottom"));
			clips++;
		} else if (ev[i].scan == 50) {
			assert_non_null(strstr(ev[i].detail, "top"));
			clips++;
		} else
			fail_msg("unexpected clip event at scan %lld", (long long)ev[i].scan);
	}
	assert_int_equal(clips, 2);
	assert_int_equal(summary, 1);
	free(ev);
	/*
	 * The counts are stored as they came, clipped ones included: the clip
	 * events are queued while their chunk is being staged in the ring, and
	 * a ring that gave the event the chunk's storage slot stored another
	 * slot's counts (zeros on the first lap) in its place.  (0.05 s
	 * commits at 1 kHz: blocks of 50.)
	 */
	assert_int_equal(check_stored_as(f.path, d.run_id, 0, 50, buf_at, buf), 100);
	pfx_cleanup(&f);
}

/* ctx: the scans pushed from scan 0, 3 counts each (clip_at_every_place) */
static uint32_t
buf3_at(const void *ctx, int64_t scan, int c)
{
	return ((const uint32_t *)ctx)[scan * 3 + c];
}

/*
 * The staging pass (stage_counts in pipeline.c) finds a count at its
 * channel's limit wherever it is in a read.  Five reads of 37 scans of 3
 * channels, 111 counts each: the first 96 go through the loop that runs
 * by sixteens, the last 15 (a read's scans 32-36) through the one after
 * it.  Each read holds one count at a limit or none, since one found
 * sends the whole read through the exact scan-by-scan check, which would
 * find any other: 0 on channel 1 at the read's scan 5 (scan 5), 0xffff
 * on channel 2 at 20 (57), maxdata on channel 0 at 35 (109), 0 on
 * channel 1 at 36, the read's last count (147); the fifth has 4095 on
 * channel 1 at 10 (158), a clip only where channel 1's maxdata were
 * 4095.  Each way the pipeline stages counts: 4-byte and 2-byte buffers,
 * channels of one maxdata (0xffff) and channel 0's at 4095 (each channel
 * then its own limit).  The events, one summary a channel, and the
 * counts stored as pushed.
 */
static void
clip_at_every_place(void **state)
{
	static const struct { int64_t scan; int c; const char *where; } want[] = {
		{ 5, 1, "bottom" }, { 57, 2, "top" }, { 109, 0, "top" }, { 147, 1, "bottom" },
	};
	uint32_t buf[185 * 3], req;
	int bytes, lay;

	for (bytes = 0; bytes <= 2; bytes += 2)
		for (lay = 0; lay < 2; lay++) {
			struct pfx f;
			struct daq_done d;
			struct db_event *ev;
			struct db_run r;
			size_t nev, i;
			int k, c, seen[4] = { 0 }, summaries = 0;

			g_maxdata0 = lay ? 4095 : 0xffff;
			for (k = 0; k < 185; k++)
				for (c = 0; c < 3; c++)
					buf[k * 3 + c] = 1u + (uint32_t)((k * 7 + c * 1000) % 4000);
			for (k = 0; k < 4; k++)
				buf[want[k].scan * 3 + want[k].c] = want[k].where[0] == 'b' ? 0 :
				    want[k].c == 0 ? g_maxdata0 : 0xffff;
			buf[158 * 3 + 1] = 4095;
			pfx_open_nch(&f, 3, 0.05, 10.0, 0, bytes);
			open_run(&f, 0);
			for (k = 0; k < 5; k++)
				assert_int_equal(daq_pipe_scans(f.p, buf + k * 37 * 3, 37, -1, NULL), 37);
			assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
			wait_done(f.p, req, &d);
			assert_string_equal(d.status, "ok");
			daq_pipe_close(f.p, NULL);
			g_maxdata0 = 0xffff;
			get_run(f.path, d.run_id, &r, &ev, &nev);
			for (i = 0; i < nev; i++) {
				size_t j;

				if (strcmp(ev[i].kind, "clip") != 0)
					continue;
				if (strstr(ev[i].detail, "clipped (raw 0 or maxdata) in ")) {
					summaries++;
					assert_non_null(strstr(ev[i].detail, ev[i].channel_idx == 1 ?
					    "in 2 scans" : "in 1 scans"));
					continue;
				}
				for (j = 0; j < 4; j++)
					if (want[j].scan == ev[i].scan && want[j].c == ev[i].channel_idx)
						break;
				if (j == 4)
					fail_msg("%d-byte buffer, layout %d: a clip event at scan %lld "
					    "channel %d", bytes ? bytes : 4, lay, (long long)ev[i].scan,
					    ev[i].channel_idx);
				/* cppcheck-suppress arrayIndexOutOfBounds ; j < 4 (fail_msg above) */
				assert_non_null(strstr(ev[i].detail, want[j].where));
				/* cppcheck-suppress arrayIndexOutOfBounds ; as want[j] above */
				seen[j]++;
			}
			for (k = 0; k < 4; k++)
				if (seen[k] != 1)
					fail_msg("%d-byte buffer, layout %d: %d clip events at scan %lld "
					    "channel %d, not 1", bytes ? bytes : 4, lay, seen[k],
					    (long long)want[k].scan, want[k].c);
			assert_int_equal(summaries, 3);
			free(ev);
			/* 0.05 s commits at 1 kHz: blocks of 50 */
			assert_int_equal(check_stored_nch(f.path, d.run_id, 3, 0, 50, buf3_at, buf), 185);
			pfx_cleanup(&f);
		}
}

/*
 * The count channel 1 of the replayed recording holds at scan k: all four
 * bytes in use (below 2^32 - 1, its maxdata, and not 0), each byte a
 * different function of k, so a byte lost or moved changes it.
 */
static uint32_t
wide_at(int64_t k)
{
	return 0x01000000u + (uint32_t)k * 0x02030405u % 0xfd000000u;
}

/*
 * tank replay's read (rp_read in src_replay.c) lays each channel's
 * stored little-endian bytes into the scans itself since 878229b: a
 * recording of a 2-byte channel (the pipeline's, 990 scans in blocks of
 * 50, the last of them 40) beside a 4-byte
 * one of maxdata 2^32 - 1 whose counts use every byte (wide_at, put in
 * with sqlite3 and their CRCs made again) reads back count for count, at
 * the recorded scans, whatever the read sizes (7, then 4096).  No other
 * test replays a 4-byte channel: the read with the top byte dropped, or
 * the bytes taken big-endian, passed every test.
 */
static void
replay_reads_stored_bytes(void **state)
{
	static const struct daq_config cfg;
	struct pfx f;
	struct daq_done d;
	struct daq_source *src;
	struct daq_action a;
	struct util_err e;
	sqlite3 *h;
	sqlite3_stmt *st, *up;
	uint32_t req, buf[4096 * 2], *pushed;
	int64_t got = 0, first;
	size_t max = 7;
	long n, k;
	int flags, stopped = 0, loops = 0;

	(void)state;
	assert_non_null(pushed = malloc(990 * 2 * sizeof *pushed));
	for (k = 0; k < 990 * 2; k++)
		pushed[k] = pattern(k / 2, (int)(k % 2));
	pfx_open_nch(&f, 2, 0.05, 10.0, 0, 0);
	open_run(&f, 0);
	daq_pipe_scans(f.p, pushed, 990, -1, NULL);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_int_equal(d.scans, 990);
	daq_pipe_close(f.p, NULL);

	/* channel 1 made 4 bytes wide, its blocks rewritten with wide_at's counts */
	assert_int_equal(sqlite3_open(f.path, &h), SQLITE_OK);
	assert_int_equal(sqlite3_exec(h, "BEGIN; UPDATE channels SET sample_bytes = 4, "
	    "maxdata = 4294967295 WHERE idx = 1", NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h, "SELECT id, first_scan, n FROM blocks WHERE "
	    "channel_idx = 1", -1, &st, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h, "UPDATE blocks SET raw = ?2, crc32 = ?3 WHERE "
	    "id = ?1", -1, &up, NULL), SQLITE_OK);
	while (sqlite3_step(st) == SQLITE_ROW) {
		unsigned char raw[4 * 50];
		int64_t fs = sqlite3_column_int64(st, 1), bn = sqlite3_column_int64(st, 2), j;

		assert_true(bn <= 50);
		for (j = 0; j < bn; j++) {
			uint32_t v = wide_at(fs + j);

			raw[4 * j] = (unsigned char)(v & 0xff);
			raw[4 * j + 1] = (unsigned char)(v >> 8 & 0xff);
			raw[4 * j + 2] = (unsigned char)(v >> 16 & 0xff);
			raw[4 * j + 3] = (unsigned char)(v >> 24);
		}
		sqlite3_bind_int64(up, 1, sqlite3_column_int64(st, 0));
		sqlite3_bind_blob(up, 2, raw, (int)(4 * bn), SQLITE_TRANSIENT);
		sqlite3_bind_int64(up, 3, db_crc32(0, raw, (size_t)(4 * bn)));
		assert_int_equal(sqlite3_step(up), SQLITE_DONE);
		sqlite3_reset(up);
	}
	sqlite3_finalize(st);
	sqlite3_finalize(up);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);

	/* rate 0: as fast as read */
	if (daq_replay_open(&cfg, f.path, 0, 0.0, &src, &e) != 0)
		fail_msg("replay open: %s", e.msg);
	assert_int_equal(src->info.nchan, 2);
	assert_int_equal(src->info.sample_bytes, 4);
	assert_int_equal(src->ops->start(src, &e), 0);
	while (!stopped && loops++ < 100000) {
		n = src->ops->read(src, buf, max, &first, &flags, &e);
		if (n < 0)
			fail_msg("replay read: %s", e.msg);
		if (n > 0)
			assert_int_equal(first, got);
		for (k = 0; k < n; k++, got++) {
			if (buf[2 * k] != pattern(got, 0) || buf[2 * k + 1] != wide_at(got))
				fail_msg("scan %lld read %lu %lu, stored %lu %lu", (long long)got,
				    (unsigned long)buf[2 * k], (unsigned long)buf[2 * k + 1],
				    (unsigned long)pattern(got, 0), (unsigned long)wide_at(got));
		}
		max = got < 300 ? 7 : 4096;
		if (flags & DAQ_READ_ACTION)
			while (src->ops->action(src, &a) == 1)
				;
		stopped = (flags & DAQ_READ_STOPPED) != 0;
	}
	assert_true(stopped);
	assert_int_equal(got, 990);
	daq_source_close(src);
	free(pushed);
	pfx_cleanup(&f);
}

/*
 * A clip storm: 16 channels at the smallest buffer tankd accepts (0.05 s
 * at 1 kHz: 4 data slots and the 64 kept for operations), each starting
 * 12 clip episodes (two past the 10 events a channel gets) inside one
 * 256-scan chunk, 192 episode starts of which 160 would be events, while
 * the writer sleeps (500 ms a commit, so nothing is popped meanwhile).
 * The old ring took every event into the 68 slots, then wrote the staged
 * chunk over the oldest slot (69 items in 68): chunks stored twice,
 * blocks overlapping, events leaked.  Now the staged chunk holds its slot,
 * episode events leave 18 free (the close, 16 summaries, an overrun
 * event), so the rule gives 68 - 1 - 18 = 49 episode events; each
 * channel's summary counts the ones that did not fit, so per channel
 * stored + not queued = 10, and the close records the total lost (111)
 * in one events_lost event.  Every stored count must be the one pushed.
 */
#define STORM_NCH 16
#define STORM_AT 256
#define STORM_EPISODES 12

static uint32_t
storm_value(int64_t scan, int c)
{
	int64_t k = scan - STORM_AT;

	/* at a rail every other scan: an episode starts at each even k */
	if (k >= 0 && k < 2 * STORM_EPISODES && k % 2 == 0)
		return c % 2 ? 0u : 0xffffu;
	return pattern(scan, c);
}

static uint32_t
storm_at(const void *ctx, int64_t scan, int c)
{
	(void)ctx;
	return storm_value(scan, c);
}

/* Wait until the writer has taken every item (20 s at most). */
static void
wait_drained(struct pfx *f)
{
	struct daq_pipe_stats st;
	double t0 = util_mono_s();

	for (;;) {
		daq_pipe_stats(f->p, &st);
		if (st.ring_used == 0)
			return;
		if (util_mono_s() - t0 > 20.0)
			fail_msg("the writer never caught up");
		usleep(2000);
	}
}

/* Push scans first..first+255 of storm_value. */
static void
storm_push(struct pfx *f, int64_t first)
{
	static uint32_t buf[256 * STORM_NCH];
	int k, c;

	for (k = 0; k < 256; k++)
		for (c = 0; c < STORM_NCH; c++)
			buf[k * STORM_NCH + c] = storm_value(first + k, c);
	assert_int_equal(daq_pipe_scans(f->p, buf, 256, -1, NULL), 256);
}

static void
clip_storm(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int stored[STORM_NCH] = { 0 }, unqueued[STORM_NCH] = { 0 }, summaries = 0, nlost = 0;
	int c, total_stored = 0, total_unqueued = 0;
	long long lost_said = -1;

	/*
	 * commits of 256 scans: a live source's slots are a commit interval's
	 * scans up to 256, and the storm needs its 256 scans in one slot
	 */
	pfx_open_nch(&f, STORM_NCH, 0.256, 0.05, 500, 0);
	open_run(&f, 0);
	storm_push(&f, 0);
	wait_drained(&f);		/* the writer has it and sleeps after its commit */
	storm_push(&f, STORM_AT);
	daq_pipe_stats(f.p, &st);
	assert_true(st.ring_used <= st.ring_slots);
	assert_int_equal(st.ring_used, 1 + 49);	/* the chunk and the rule's 49 events */
	assert_int_equal(st.lost, 0);
	wait_drained(&f);		/* the events hold the slots data need */
	storm_push(&f, 2 * STORM_AT);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, 768);
	assert_int_equal(d.lost, 0);
	daq_pipe_close(f.p, NULL);
	/* 0.256 s commits at 1 kHz: blocks of 256 */
	assert_int_equal(check_stored_nch(f.path, d.run_id, STORM_NCH, 0, 256, storm_at, NULL), 768);
	get_run(f.path, d.run_id, &r, &ev, &nev);
	assert_string_equal(r.status, "ok");
	assert_int_equal(r.scan_count, 768);
	for (i = 0; i < nev; i++) {
		const char *u;

		if (strcmp(ev[i].kind, "events_lost") == 0) {
			nlost++;
			assert_int_equal(sscanf(ev[i].detail, "%lld events", &lost_said), 1);
			continue;
		}
		if (strcmp(ev[i].kind, "clip") != 0)
			fail_msg("unexpected %s event: %s", ev[i].kind, ev[i].detail);
		c = ev[i].channel_idx;
		assert_true(c >= 0 && c < STORM_NCH);
		if (strstr(ev[i].detail, "clipped (raw 0 or maxdata) in 12 scans of the run")) {
			summaries++;
			if ((u = strstr(ev[i].detail, "; ")) != NULL)
				assert_int_equal(sscanf(u, "; %d clip episode events could not be queued",
				    &unqueued[c]), 1);
			continue;
		}
		assert_true(ev[i].scan >= STORM_AT && ev[i].scan < STORM_AT + 2 * STORM_EPISODES);
		assert_int_equal((ev[i].scan - STORM_AT) % 2, 0);
		stored[c]++;
	}
	assert_int_equal(summaries, STORM_NCH);
	for (c = 0; c < STORM_NCH; c++) {
		/* every episode up to the tenth has its event or is counted as not queued */
		assert_int_equal(stored[c] + unqueued[c], 10);
		total_stored += stored[c];
		total_unqueued += unqueued[c];
	}
	assert_int_equal(total_stored, 49);
	assert_int_equal(total_unqueued, 160 - 49);
	assert_int_equal(nlost, 1);
	assert_int_equal(lost_said, total_unqueued);
	free(ev);
	pfx_cleanup(&f);
}

/*
 * Scans 0..total-1 of storm_value into f's open run as tankd's sources
 * push them: never more than daq_pipe_room offers (nor read_max at once),
 * waiting while it is 0 (20 s at most), failing at the first scan lost;
 * with paced, a room of a few scans (neither 0 nor a whole
 * DAQ_PIPE_PACED_READ) fails too.  Returns the number of reads.
 */
static size_t
storm_feed(struct pfx *f, int64_t total, size_t read_max, int paced)
{
	static uint32_t buf[DAQ_PIPE_PACED_READ * STORM_NCH];
	struct daq_pipe_stats st;
	size_t m, k, reads = 0;
	int64_t next = 0;
	int c;
	double t0 = util_mono_s();

	assert_true(read_max <= DAQ_PIPE_PACED_READ);
	while (next < total) {
		m = daq_pipe_room(f->p);
		if (paced && m != 0 && m < DAQ_PIPE_PACED_READ)
			fail_msg("room %zu scans at scan %lld (read %zu)", m, (long long)next, reads);
		if (m > (size_t)(total - next))
			m = (size_t)(total - next);
		if (m > read_max)
			m = read_max;
		if (m == 0) {
			if (util_mono_s() - t0 > 20.0)
				fail_msg("the room never opened at scan %lld", (long long)next);
			usleep(500);
			continue;
		}
		for (k = 0; k < m; k++)
			for (c = 0; c < STORM_NCH; c++)
				buf[k * STORM_NCH + (size_t)c] = storm_value(next + (int64_t)k, c);
		assert_int_equal(daq_pipe_scans(f->p, buf, m, next, NULL), m);
		next += (int64_t)m;
		reads++;
		daq_pipe_stats(f->p, &st);
		if (st.lost != 0)
			fail_msg("%lld scans lost by scan %lld", (long long)st.lost, (long long)next);
	}
	return reads;
}

/*
 * Close f's run of total storm scans and check that the room's promise
 * held: the run ok with every scan stored as pushed, and its events only
 * clips, each channel's 10 episodes (CLIP_EVENTS_MAX of the 12) and its
 * summary, none saying an event could not be queued.  Closes the pipe.
 */
static void
storm_check_kept(struct pfx *f, int64_t total)
{
	struct daq_done d;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int episodes[STORM_NCH] = { 0 }, summaries = 0, c;

	assert_int_equal(daq_pipe_run_close(f->p, NULL, &req, NULL), 0);
	wait_done(f->p, req, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.scans, total);
	assert_int_equal(d.lost, 0);
	daq_pipe_close(f->p, NULL);
	assert_int_equal(check_stored_nch(f->path, d.run_id, STORM_NCH, 0, 25, storm_at, NULL), total);
	get_run(f->path, d.run_id, &r, &ev, &nev);
	assert_string_equal(r.status, "ok");
	for (i = 0; i < nev; i++) {
		if (strcmp(ev[i].kind, "clip") != 0)
			fail_msg("unexpected %s event: %s", ev[i].kind, ev[i].detail);
		c = ev[i].channel_idx;
		assert_true(c >= 0 && c < STORM_NCH);
		if (strstr(ev[i].detail, "clipped (raw 0 or maxdata) in 12 scans of the run")) {
			assert_null(strstr(ev[i].detail, "could not be queued"));
			summaries++;
		} else
			episodes[c]++;
	}
	assert_int_equal(summaries, STORM_NCH);
	for (c = 0; c < STORM_NCH; c++)
		assert_int_equal(episodes[c], 10);	/* CLIP_EVENTS_MAX of the 12 */
	free(ev);
}

/*
 * daq_pipe_room's contract for paced producers (a replay): pushing no
 * more than it says loses nothing, even when the scans bring a clip storm
 * (16 channels x 10 episode events from one chunk).  Before, the room
 * counted data slots only: the storm's events took the slots its later
 * chunks were promised, so those chunks were dropped as an overrun and
 * most events not queued (a replay of such a recording came out changed,
 * exit 0).  The buffer here is the smallest (4 data slots), the writer
 * slowed, so the storm meets a nearly full ring.
 */
static void
room_holds_clip_storm(void **state)
{
	const int64_t total = 2048;
	struct pfx f;

	(void)state;
	pfx_open_nch(&f, STORM_NCH, 0.025, 0.05, 2, 0);
	open_run(&f, 0);
	storm_feed(&f, total, 4096, 0);
	storm_check_kept(&f, total);
	pfx_cleanup(&f);
}

/*
 * A paced producer (tankd's replay source) behind a buffer_s too short
 * for its channels' clip events: the room is 0 or a whole read
 * (DAQ_PIPE_PACED_READ scans), never a few scans, and the storm's
 * guarantee holds (nothing lost, every episode event stored).  Before,
 * such a ring (here 4 data slots for 16 channels, as 0.5 s gives 16
 * channels at 50 kHz a third of the 160 events) was offered 3 scans a
 * read: 16 x 50 kHz replayed in 6-scan reads at 3.7 times the wall time
 * of a 1 s buffer.
 */
static void
paced_room_offers_whole_reads(void **state)
{
	const int64_t total = 3 * DAQ_PIPE_PACED_READ + 100;
	struct daq_pipe_opts o;
	struct util_err e;
	struct pfx f;

	(void)state;
	snprintf(f.dir, sizeof f.dir, "/tmp/test_daq.XXXXXX");
	assert_non_null(mkdtemp(f.dir));
	snprintf(f.path, sizeof f.path, "%s/t.db", f.dir);
	memset(&o, 0, sizeof o);
	o.db_path = f.path;
	f.nch = STORM_NCH;
	o.nchan = STORM_NCH;
	o.scan_period_ns = PERIOD_NS;
	o.commit_interval_s = 0.025;
	o.buffer_s = 0.05;
	o.writer_delay_ms = 2;
	o.mark_interrupted = 1;
	o.sample_bytes = 2;
	o.paced = 1;
	assert_int_equal(daq_pipe_open(&o, &f.p, &e), 0);
	open_run(&f, 0);
	assert_int_equal(storm_feed(&f, total, DAQ_PIPE_PACED_READ, 1), 4);
	storm_check_kept(&f, total);
	pfx_cleanup(&f);
}

/*
 * The same stream cut into other chunks gives byte-identical blocks (what
 * replay relies on), and so does it through the 2-byte buffers a 16-bit
 * source gets (b) instead of the 4-byte ones (a).
 */
static void
blocks_independent_of_chunking(void **state)
{
	struct pfx a, b;
	struct daq_done da, db_;
	uint64_t rng = 99;
	uint32_t ra, rb;
	sqlite3 *h;
	sqlite3_stmt *st;
	char sql[600];

	pfx_open(&a, 0.2, 10.0, 0);
	open_run(&a, 1234);
	ra = push(&a, 0, 1234, 600, NULL);
	wait_done(a.p, ra, &da);
	daq_pipe_close(a.p, NULL);
	pfx_open_bytes(&b, 0.2, 10.0, 3, 2);
	open_run(&b, 1234);
	rb = push(&b, 0, 1234, 0, &rng);
	wait_done(b.p, rb, &db_);
	daq_pipe_close(b.p, NULL);

	assert_int_equal(sqlite3_open(a.path, &h), SQLITE_OK);
	snprintf(sql, sizeof sql, "ATTACH '%s' AS b", b.path);
	assert_int_equal(sqlite3_exec(h, sql, NULL, NULL, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_prepare_v2(h,
	    "SELECT (SELECT count(*) FROM main.blocks), (SELECT count(*) FROM b.blocks), "
	    "(SELECT count(*) FROM main.blocks x JOIN b.blocks y USING (channel_idx, first_scan, n, "
	    "raw, crc32))", -1, &st, NULL), SQLITE_OK);
	assert_int_equal(sqlite3_step(st), SQLITE_ROW);
	assert_int_equal(sqlite3_column_int(st, 0), 2 * 7);	/* 1234 scans in blocks of 200 */
	assert_int_equal(sqlite3_column_int(st, 1), 2 * 7);
	assert_int_equal(sqlite3_column_int(st, 2), 2 * 7);
	sqlite3_finalize(st);
	sqlite3_close(h);
	pfx_cleanup(&a);
	pfx_cleanup(&b);
}

/*
 * A zero record's mean, in volts, is what the session's next runs store
 * as each zeroed channel's zero (and the calibration chain subtracts).
 * The reference is computed here from the pattern pushed: the linear
 * converter's volts, range_min + count (range_max - range_min) / maxdata,
 * averaged over the 1000 scans of the record; 1e-9 V is far below a count
 * (3e-4 V) and far above the summation's rounding.
 */
static void
zero_record_mean(void **state)
{
	struct pfx f;
	struct daq_done d, d2;
	struct db *db;
	struct db_channel *ch;
	struct db_run r;
	size_t n;
	double want[NCH];
	uint32_t creq;
	int64_t k;
	int c;

	pfx_open(&f, 0.25, 10.0, 0);
	open_run_as(&f, 1000, "zero", 0, 1);
	creq = push(&f, 0, 1000, 100, NULL);
	assert_true(creq != 0);
	wait_done(f.p, creq, &d);
	assert_string_equal(d.status, "ok");
	assert_true(d.has_zero);
	for (c = 0; c < NCH; c++) {
		want[c] = 0;
		for (k = 0; k < 1000; k++)
			want[c] += -10.0 + 20.0 * pattern(k, c) / 65535.0;
		want[c] /= 1000;
		assert_true(fabs(d.zero_volts[c] - want[c]) < 1e-9);
	}
	open_run_as(&f, 500, "", 1, 0);
	creq = push(&f, 0, 500, 100, NULL);
	assert_true(creq != 0);
	wait_done(f.p, creq, &d2);
	assert_string_equal(d2.status, "ok");
	daq_pipe_close(f.p, NULL);
	get_run(f.path, d2.run_id, &r, NULL, NULL);
	assert_int_equal(r.zero_run_id, d.run_id);
	assert_int_equal(db_open(f.path, DB_OPEN_READONLY, 0, &db, NULL), 0);
	assert_int_equal(db_channel_list(db, d2.run_id, &ch, &n, NULL), 0);
	assert_int_equal(n, NCH);
	for (c = 0; c < NCH; c++)
		assert_true(fabs(ch[c].zero_volts - want[c]) < 1e-9);
	free(ch);
	db_close(db);
	pfx_cleanup(&f);
}

/*
 * The ring's operation-only slots have no sample storage: over many
 * rounds of data and operations interleaved, the data slots use exactly
 * slots - reserve distinct chunks of storage, and no chunk is handed out
 * while an earlier one holding data is unread (each keeps its pattern).
 * With the reserve given storage too (the old layout) six distinct
 * chunks would show up.
 */
static void
ring_reserve_has_no_storage(void **state)
{
	struct daq_ring *r;
	struct daq_item it;
	uint16_t *seen[16];
	size_t nseen = 0, i, used, slots;
	int round, k, dummy[3], pushed;

	assert_int_equal(daq_ring_new(6, 2, 4, 2, 2, &r), 0);
	/* data fill exactly slots - reserve, then only operations fit */
	for (k = 0; k < 4; k++) {
		uint16_t *d = daq_ring_data_slot(r);
		assert_non_null(d);
		d[0] = (uint16_t)k;
		daq_ring_data_push(r, 1, k * 4, 4);
	}
	assert_null(daq_ring_data_slot(r));
	assert_int_equal(daq_ring_op_push(r, &dummy[0], 0), 0);
	assert_int_equal(daq_ring_op_push(r, &dummy[1], 0), 0);
	assert_int_equal(daq_ring_op_push(r, &dummy[2], 0), -1);	/* even the reserve is full */
	daq_ring_fill(r, &used, &slots);
	assert_int_equal(used, 6);
	assert_int_equal(slots, 6);
	for (k = 0; k < 6; k++) {
		assert_int_equal(daq_ring_pop(r, &it, 0), 1);
		if (k < 4) {
			assert_int_equal(it.kind, DAQ_ITEM_DATA);
			assert_int_equal(((const uint16_t *)it.samples)[0], k);
		} else {
			assert_int_equal(it.kind, DAQ_ITEM_OP);
			assert_ptr_equal(it.op, &dummy[k - 4]);
			assert_null(it.samples);
		}
		daq_ring_release(r);
	}
	/* interleaved: 1-3 data chunks, then an operation, read back in rounds */
	for (round = 0; round < 50; round++) {
		int nd = 1 + round % 3, got = 0;

		pushed = 0;
		for (k = 0; k < nd; k++) {
			uint16_t *d = daq_ring_data_slot(r);
			assert_non_null(d);
			for (i = 0; i < nseen && seen[i] != d; i++)
				;
			if (i == nseen) {
				assert_true(nseen < 16);
				seen[nseen++] = d;
			}
			d[0] = (uint16_t)(1000 + round * 8 + k);
			d[7] = (uint16_t)(2000 + round * 8 + k);
			daq_ring_data_push(r, 1, 0, 4);
			pushed++;
			if (k == 0)
				assert_int_equal(daq_ring_op_push(r, &dummy[round % 3], 0), 0);
		}
		while (daq_ring_pop(r, &it, 0) == 1) {
			if (it.kind == DAQ_ITEM_DATA) {
				assert_int_equal(((const uint16_t *)it.samples)[0], 1000 + round * 8 + got);
				assert_int_equal(((const uint16_t *)it.samples)[7], 2000 + round * 8 + got);
				got++;
			}
			daq_ring_release(r);
		}
		assert_int_equal(got, pushed);
	}
	assert_int_equal(nseen, 4);
	daq_ring_free(r);
}

/*
 * A staged data slot is taken: operations queued while a chunk is being
 * filled stop one slot short of the ring, so publishing the chunk never
 * makes more items than slots (the old ring let them take every slot and
 * then wrote the chunk over the oldest); a push with nothing staged, or a
 * second slot while one is staged, is refused; keep holds slots back.
 */
static void
ring_staged_slot_is_taken(void **state)
{
	struct daq_ring *r;
	struct daq_item it;
	size_t used, slots;
	int dummy, n = 0, k;
	uint16_t *d;

	assert_int_equal(daq_ring_new(6, 2, 4, 2, 2, &r), 0);
	assert_int_equal(daq_ring_data_push(r, 1, 0, 4), -1);	/* nothing staged */
	assert_non_null(d = daq_ring_data_slot(r));
	assert_null(daq_ring_data_slot(r));			/* one at a time */
	/* keep 3: taken while more than 3 are free (5, then 4), not at 3 */
	assert_int_equal(daq_ring_op_push(r, &dummy, 3), 0);
	assert_int_equal(daq_ring_op_push(r, &dummy, 3), 0);
	assert_int_equal(daq_ring_op_push(r, &dummy, 3), -1);
	while (daq_ring_op_push(r, &dummy, 0) == 0)
		n++;
	assert_int_equal(n, 3);		/* 2 + 3 ops and the staged chunk: all 6 slots */
	d[0] = 77;
	assert_int_equal(daq_ring_data_push(r, 1, 0, 4), 0);
	daq_ring_fill(r, &used, &slots);
	assert_int_equal(used, slots);
	for (k = 0; k < 6; k++) {
		assert_int_equal(daq_ring_pop(r, &it, 0), 1);
		/* the ops queued while the chunk was staged go ahead of it */
		assert_int_equal(it.kind, k < 5 ? DAQ_ITEM_OP : DAQ_ITEM_DATA);
		if (k == 5)
			assert_int_equal(((const uint16_t *)it.samples)[0], 77);
		daq_ring_release(r);
	}
	assert_int_equal(daq_ring_pop(r, &it, 0), 0);
	daq_ring_free(r);
}

/*
 * A popped item's slot stays busy until it is released (ring.h): the
 * writer still reads its samples there, so the fill figure (and with it
 * daq_pipe_room and the status's buffer_fill) counts it.
 */
static void
ring_popped_slot_is_busy(void **state)
{
	struct daq_ring *r;
	struct daq_item it;
	size_t used, slots;

	assert_int_equal(daq_ring_new(6, 2, 4, 2, 2, &r), 0);
	assert_non_null(daq_ring_data_slot(r));
	assert_int_equal(daq_ring_data_push(r, 1, 0, 4), 0);
	assert_int_equal(daq_ring_pop(r, &it, 0), 1);
	daq_ring_fill(r, &used, &slots);
	assert_int_equal(used, 1);	/* popped, not released */
	daq_ring_release(r);
	daq_ring_fill(r, &used, &slots);
	assert_int_equal(used, 0);
	daq_ring_free(r);
}

/*
 * The writer's plan (pipeline.h): a block of every channel fits
 * DAQ_BLOCK_ROW_MAX; the commit interval is cut into equal parts, not a
 * long run of full blocks and a sliver.  Hand-computed: 16 channels x 2
 * bytes at 50 kHz, 1 s: 262144 / 32 = 8192 scans at most, 50000 / 8192
 * -> 7 parts of ceil(50000 / 7) = 7143; 2 channels x 4 bytes at 1 kHz:
 * the whole second, 1000 scans.
 */
static void
block_plan(void **state)
{
	int64_t c, b, next;

	daq_block_plan(1.0, 20000, 32, &c, &b);
	assert_int_equal(c, 50000);
	assert_int_equal(b, 7143);
	daq_block_plan(1.0, 1000000, 8, &c, &b);
	assert_int_equal(c, 1000);
	assert_int_equal(b, 1000);
	daq_block_plan(0.25, 1000000, 8, &c, &b);
	assert_int_equal(c, 250);
	assert_int_equal(b, 250);
	daq_block_plan(1.0, 20000, 64, &c, &b);	/* 16 x 4 bytes: 4096 at most, 13 parts */
	assert_int_equal(b, 3847);
	assert_true((size_t)b * 64 <= DAQ_BLOCK_ROW_MAX);
	/*
	 * 0.01 s of 4 ms scans is 2.5 scans: C = 3, the half rounded away
	 * from zero whatever the FPU's rounding mode (llround, not llrint), so
	 * the same configuration always gives the same blocks.
	 */
	daq_block_plan(0.01, 4000000, 8, &c, &b);
	assert_int_equal(c, 3);
	assert_int_equal(b, 3);
	/* commits after the first block reaching each multiple of C */
	next = 50000;
	assert_int_equal(daq_block_commit_due(42858, 50000, &next), 0);
	assert_int_equal(daq_block_commit_due(50001, 50000, &next), 1);
	assert_int_equal(next, 100000);
	assert_int_equal(daq_block_commit_due(92859, 50000, &next), 0);
	assert_int_equal(daq_block_commit_due(100002, 50000, &next), 1);
	assert_int_equal(next, 150000);
}


/*
 * An event fails inside the writer's data transaction (events join it
 * since 10f49cc): a trigger made by a second connection refuses events of
 * kind 'boom', as a full disk or a constraint would.  Commits every
 * 100 s, blocks of 25,000 scans (commit_interval_longer_than_block): when
 * the event comes after 60,000 scans, blocks 0..24,999 and 25,000..49,999
 * are stored but not committed, and the rollback takes them with it.
 * Before, the run closed ok with 30,000 scans stored from scan 50,000 and
 * nothing said that 0..49,999 were gone; now the run closes overrun, lost
 * counts the 50,000 and an overrun event names the range.  held: a second
 * trigger refuses overrun events while the run is open, so that event
 * cannot be stored in its own transaction and goes with the close.  The
 * run after it has lost nothing (ok, lost 0): the count is the run's.
 */
static void
rollback_case(int held)
{
	struct pfx f;
	struct daq_done d;
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	uint32_t req;
	int64_t run1;
	int said = 0;

	pfx_open(&f, 100.0, 200.0, 0);
	boom_trigger_add(f.path);
	if (held)
		sql_on(f.path, "CREATE TRIGGER hold BEFORE INSERT ON events WHEN NEW.kind = "
		    "'overrun' AND (SELECT status FROM runs WHERE id = NEW.run_id) = 'open' "
		    "BEGIN SELECT RAISE(ABORT, 'not while the run is open'); END");
	open_run(&f, 0);
	assert_int_equal(push(&f, 0, 60000, 500, NULL), 0);
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "boom", "refused by the trigger", NULL), 0);
	assert_int_equal(push(&f, 60000, 20000, 500, NULL), 0);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_int_equal(d.scans, 30000);
	assert_string_equal(d.status, "overrun");
	assert_int_equal(d.lost, 50000);
	run1 = d.run_id;
	open_run(&f, 0);
	assert_int_equal(push(&f, 0, 1000, 500, NULL), 0);
	close_and_check(&f, 1000, 25000, 0, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(d.lost, 0);
	assert_int_equal(check_stored(f.path, run1, 1, 25000), 30000);
	get_run(f.path, run1, &r, &ev, &nev);
	assert_string_equal(r.status, "overrun");
	assert_int_equal(r.scan_count, 30000);
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "overrun") == 0 && (held || ev[i].scan == 0) &&
		    strstr(ev[i].detail, "scans 0..49999 lost (50000 scans)") &&
		    strstr(ev[i].detail, "injected event failure"))
			said++;
	assert_int_equal(said, 1);
	free(ev);
	pfx_cleanup(&f);
}

static void
event_rollback_loses_scans(void **state)
{
	(void)state;
	rollback_case(0);
	rollback_case(1);
}

/* How many of run_id's overrun events hold text (asserting it has one). */
static int
overrun_said(const char *path, int64_t run_id, const char *text)
{
	struct db_run r;
	struct db_event *ev;
	size_t nev, i;
	int said = 0;

	get_run(path, run_id, &r, &ev, &nev);
	assert_string_equal(r.status, "overrun");
	for (i = 0; i < nev; i++)
		if (strcmp(ev[i].kind, "overrun") == 0) {
			print_message("overrun: %s\n", ev[i].detail);
			said += strstr(ev[i].detail, text) != NULL;
		}
	free(ev);
	return said;
}

/*
 * One scan lost is said as one: "scan 1000 lost", where the events said
 * "scans 1000..1000 lost (1 scan)" (T36).  Rollback: blocks of one scan
 * (block_scans 1) and 100 s commits, so scan 0 is stored, not committed,
 * when the refused event rolls it back (as event_rollback_loses_scans).
 * Buffer full: as short_reads_fill_buffer, the writer waits on a lock
 * holding scans 0..249 and the 1 s buffer takes 250..999; scan 1000 finds
 * no slot and is dropped, and the close says so.
 */
static void
one_scan_lost_said(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	sqlite3 *h;
	uint32_t req;
	int64_t k;

	(void)state;
	g_block_scans = 1;
	pfx_open(&f, 100.0, 200.0, 0);
	g_block_scans = 0;
	boom_trigger_add(f.path);
	open_run(&f, 0);
	assert_int_equal(push(&f, 0, 1, 1, NULL), 0);
	assert_int_equal(daq_pipe_event(f.p, 1, -1, "boom", "refused by the trigger", NULL), 0);
	assert_int_equal(push(&f, 1, 9, 1, NULL), 0);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_int_equal(d.lost, 1);
	assert_int_equal(d.scans, 9);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(overrun_said(f.path, d.run_id,
	    "rolled back: scan 0 lost: "), 1);
	pfx_cleanup(&f);

	g_busy_ms = 20;
	pfx_open(&f, 0.25, 1.0, 0);
	g_busy_ms = 0;
	open_run(&f, 0);
	h = lock_hold(f.path);
	push(&f, 0, 250, 10, NULL);
	writer_error_until_says(f.p, "the writer waits", "the writer never waited for the lock", &st);
	for (k = 250; k < 1000; k += 10)
		push(&f, k, 10, 10, NULL);
	push(&f, 1000, 1, 1, NULL);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.lost, 1);
	assert_int_equal(sqlite3_exec(h, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
	sqlite3_close(h);
	assert_int_equal(daq_pipe_run_close(f.p, NULL, &req, NULL), 0);
	wait_done(f.p, req, &d);
	assert_int_equal(d.lost, 1);
	assert_int_equal(d.scans, 1000);
	daq_pipe_close(f.p, NULL);
	assert_int_equal(overrun_said(f.path, d.run_id,
	    "buffer full (writer behind storage): scan 1000 lost"), 1);
	pfx_cleanup(&f);
}

/*
 * A commit interval longer than a block: 2 channels x 4 bytes at 1 kHz
 * with 100 s commits is C = 100000 scans, B = 25000 (32768 fit: 4 equal
 * parts).  Once 160000 scans have been written, 100000 are durable (the
 * commit after the fourth block) and the next two blocks wait for the
 * next one; closing makes all 160000 durable, in blocks of 25000 and a
 * last of 10000.
 */
static void
commit_interval_longer_than_block(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	struct db *db;
	struct db_blockit *it;
	const uint32_t *cnt;
	size_t bn;
	int64_t fs;
	double t0;
	int nb = 0;

	pfx_open(&f, 100.0, 200.0, 0);
	open_run(&f, 0);
	assert_int_equal(push(&f, 0, 160000, 500, NULL), 0);
	t0 = util_mono_s();
	do {
		daq_pipe_stats(f.p, &st);
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the writer never caught up");
		usleep(10000);
	} while (st.ring_used > 0);
	usleep(100000);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.lost, 0);
	assert_int_equal(st.committed_scans, 100000);
	close_and_check(&f, 160000, 25000, 0, &d);
	assert_string_equal(d.status, "ok");
	assert_int_equal(db_open(f.path, DB_OPEN_READONLY, 0, &db, NULL), 0);
	assert_int_equal(db_blockit_open(db, d.run_id, 0, &it, NULL), 0);
	while (db_blockit_next(it, &fs, &cnt, &bn, NULL) == 1) {
		assert_int_equal(fs, nb * 25000);
		assert_int_equal(bn, nb < 6 ? 25000 : 10000);
		nb++;
	}
	assert_int_equal(nb, 7);
	db_blockit_close(it);
	db_close(db);
	pfx_cleanup(&f);
}

/*
 * The same with blocks that end where a ring slot ends: C = 102400 scans
 * (102.4 s at 1 kHz), B = 102400 / 4 = 25600 (32768 rows of 8 bytes fit,
 * daq_block_plan's equal parts), a multiple of the 256 scans of a slot,
 * so after each block is written the next slot starts the next block
 * with the block buffer empty.  That is no gap: 102400 scans are durable
 * once 160000 are written, as above.  Taken for one (the block buffer
 * empty and the slot not at the buffer's old start), every block was
 * committed: 153600.
 */
static void
commit_interval_on_slot_edges(void **state)
{
	struct pfx f;
	struct daq_done d;
	struct daq_pipe_stats st;
	double t0;

	pfx_open(&f, 102.4, 200.0, 0);
	open_run(&f, 0);
	assert_int_equal(push(&f, 0, 160000, 512, NULL), 0);
	t0 = util_mono_s();
	do {
		daq_pipe_stats(f.p, &st);
		if (util_mono_s() - t0 > 10.0)
			fail_msg("the writer never caught up");
		usleep(10000);
	} while (st.ring_used > 0);
	usleep(100000);
	daq_pipe_stats(f.p, &st);
	assert_int_equal(st.lost, 0);
	assert_int_equal(st.committed_scans, 102400);
	close_and_check(&f, 160000, 25600, 0, &d);
	assert_string_equal(d.status, "ok");
	pfx_cleanup(&f);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(config_good),
		cmocka_unit_test(config_colon),
		cmocka_unit_test(config_bad),
		cmocka_unit_test(config_key_ranges),
		cmocka_unit_test(config_page_limits),
		cmocka_unit_test(config_zero_defaults),
		cmocka_unit_test(proto_parse_ok),
		cmocka_unit_test(proto_tab_carried),
		cmocka_unit_test(proto_parse_bad),
		cmocka_unit_test(proto_reply_whole),
		cmocka_unit_test(proto_rx_take),
		cmocka_unit_test(proto_bounds),
		cmocka_unit_test(carriage),
		cmocka_unit_test(response_table),
		cmocka_unit_test(accounting_exact),
		cmocka_unit_test(zero_record_mean),
		cmocka_unit_test(accounting_slow_writer),
		cmocka_unit_test(accounting_overrun),
		cmocka_unit_test(overrun_then_data),
		cmocka_unit_test(block_store_fails),
		cmocka_unit_test(wide_count_kept_at_top),
		cmocka_unit_test(replayed_gap_left_out),
		cmocka_unit_test(gap_past_max_scans),
		cmocka_unit_test(gap_after_partial_slot),
		cmocka_unit_test(commit_lag_leaves_out_lost),
		cmocka_unit_test(commit_lag_leaves_out_rolled_back),
		cmocka_unit_test(writer_waits_for_lock),
		cmocka_unit_test(lock_wait_one_budget),
		cmocka_unit_test(lock_give_up_stays_said),
		cmocka_unit_test(quit_behind_lock),
		cmocka_unit_test(fill_held_at_one),
		cmocka_unit_test(short_reads_fill_buffer),
		cmocka_unit_test(ring_memory_is_the_buffers),
		cmocka_unit_test(done_queue_stays_small),
		cmocka_unit_test(done_queue_grows_in_order),
		cmocka_unit_test(done_queue_grow_fails_said),
		cmocka_unit_test(block_buffer_kept_across_runs),
		cmocka_unit_test(close_pending_twice),
		cmocka_unit_test(abandon_only_failed_open),
		cmocka_unit_test(close_pending_run_closed_elsewhere),
		cmocka_unit_test(close_retried_is_posted),
		cmocka_unit_test(close_refused_keeps_scans),
		cmocka_unit_test(session_while_close_kept),
		cmocka_unit_test(run_open_gives_up_said),
		cmocka_unit_test(run_open_refused_while_full_said),
		cmocka_unit_test(kept_close_retry_gives_up_said),
		cmocka_unit_test(data_failure_resolved_by_close),
		cmocka_unit_test(data_failure_outlives_lock_wait),
		cmocka_unit_test(kept_close_failure_outlives_lock_wait),
		cmocka_unit_test(session_mid_run_is_its_own_commit),
		cmocka_unit_test(stop_leaves_file_whole),
		cmocka_unit_test(requested_ok_with_loss),
		cmocka_unit_test(random_interleavings),
		cmocka_unit_test(clipping),
		cmocka_unit_test(clip_at_every_place),
		cmocka_unit_test(replay_reads_stored_bytes),
		cmocka_unit_test(clip_storm),
		cmocka_unit_test(room_holds_clip_storm),
		cmocka_unit_test(paced_room_offers_whole_reads),
		cmocka_unit_test(blocks_independent_of_chunking),
		cmocka_unit_test(ring_reserve_has_no_storage),
		cmocka_unit_test(ring_staged_slot_is_taken),
		cmocka_unit_test(ring_popped_slot_is_busy),
		cmocka_unit_test(block_plan),
		cmocka_unit_test(commit_interval_longer_than_block),
		cmocka_unit_test(commit_interval_on_slot_edges),
		cmocka_unit_test(event_rollback_loses_scans),
		cmocka_unit_test(one_scan_lost_said),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
