/*
 * config.c - parse and check tankd.conf (see config.h and
 * daq/tankd.conf.example).
 *
 * The parser is a table of keys per section; each key has a type and
 * limits, so every value is checked the same way and every refusal reads
 * "file:line: section.key: why".  Checks that need the whole file (at
 * least one channel, no channel used twice, the source's own needs) run
 * after parsing and name the line of the offending [channel] header.
 */
#include "daq/config.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <ctype.h>
#include <sys/stat.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/util.h"

void
daq_config_defaults(struct daq_config *cfg)
{
	memset(cfg, 0, sizeof *cfg);
	cfg->source = DAQ_SRC_SIM;
	snprintf(cfg->device, sizeof cfg->device, "/dev/comedi0");
	cfg->subdevice = 0;
	cfg->rate_hz = 1000.0;
	cfg->buffer_s = 30.0;
	cfg->commit_interval_s = 1.0;
	cfg->silence_timeout_s = 2.0;
	cfg->on_overrun = DAQ_OVERRUN_RESTART;
	snprintf(cfg->database, sizeof cfg->database, "/var/lib/towtank/tank.db");
	snprintf(cfg->calib_dir, sizeof cfg->calib_dir, "%s/calib", TOWTANK_SHAREDIR);
	cfg->calib_max_age_days = CALIB_MAX_AGE_DAYS_DEFAULT;
	snprintf(cfg->socket, sizeof cfg->socket, "/run/towtank/tankd.sock");
	cfg->socket_mode = 0660;
	/* the seed's facility (acquisition reference, section 7) */
	cfg->length_m = 25.0;
	cfg->max_speed_mps = 6.0;
	cfg->max_accel_mps2 = 2.0;
	cfg->pre_s = 1.0;
	cfg->post_s = 1.0;
	cfg->zero_s = 3.0;
	cfg->sim_time_scale = 1.0;
	cfg->sim_lag_s = 0.1;
	cfg->sim_static_trim_deg = 0.0;
	cfg->sim_water_temperature_c = 18.0;
	cfg->sim_seed = 1;
	cfg->replay_rate = 1.0;
}

const char *
daq_source_name(enum daq_source_kind k)
{
	switch (k) {
	case DAQ_SRC_SIM: return "sim";
	case DAQ_SRC_COMEDI: return "comedi";
	case DAQ_SRC_REPLAY: return "replay";
	}
	return "?";
}

const char *
daq_overrun_policy_name(enum daq_overrun_policy p)
{
	return p == DAQ_OVERRUN_STOP ? "stop" : "restart";
}

int
daq_channel_zeroed(const struct daq_channel_cfg *c)
{
	if (c->zero >= 0)
		return c->zero;
	/*
	 * Load cells, heave posts and the tachometer read zero at rest, so
	 * their at-rest mean is an offset to remove; an inclinometer at rest
	 * reads the static trim, which is part of the measurement.
	 */
	return strcmp(c->quantity, "trim") != 0 && strcmp(c->quantity, "temperature") != 0;
}

void
daq_unit_suffix(const char *unit, char *buf, size_t len)
{
	size_t n = 0;

	for (; unit && *unit && n + 1 < len; unit++) {
		unsigned char c = (unsigned char)*unit;
		if (c == '/')
			buf[n++] = 'p';
		else if (isalnum(c))
			buf[n++] = (char)tolower(c);
	}
	if (n == 0 && len > 1)
		buf[n++] = 'x';
	buf[n] = '\0';
}

int
daq_parse_rate(const char *s, double *rate)
{
	double v;

	if (strcmp(s, "max") == 0) {
		*rate = 0.0;
		return 0;
	}
	if (strcmp(s, "realtime") == 0) {
		*rate = 1.0;
		return 0;
	}
	if (util_parse_double(s, &v) != 0 || !(v > 0.0) || v > 1e6)
		return -1;
	*rate = v;
	return 0;
}

struct parse_state {
	struct daq_config *cfg;
	const char *label;
	char dir[PATH_MAX];		/* for relative paths: absolute, or "" for none */
	struct daq_channel_cfg *cur;	/* channel section being read */
	char cur_section[96];
	int bad_section;		/* the current section's header was refused */
};

static int
set_path(struct parse_state *ps, char *dst, const char *val, const char *key,
    struct util_err *err)
{
	int n;

	if (val[0] == '\0')
		return util_err_set(err, NULL, 0, key, "empty path");
	if (val[0] != '/' && ps->dir[0] == '\0')
		return util_err_set(err, NULL, 0, key,
		    "a relative path, and the config's directory has no absolute name of at most "
		    "%d bytes: give this path whole", PATH_MAX - 1);
	if (val[0] == '/')
		n = snprintf(dst, DAQ_PATH_MAX, "%s", val);
	else
		n = snprintf(dst, DAQ_PATH_MAX, "%s/%s", ps->dir, val);
	if (n < 0 || n >= DAQ_PATH_MAX)
		return util_err_set(err, NULL, 0, key, "path too long (%d bytes, at most %d)", n,
		    DAQ_PATH_MAX - 1);
	return 0;
}

static int
get_real(const char *val, const char *key, double lo, double hi, double *out,
    struct util_err *err)
{
	double v;

	if (util_parse_double(val, &v) != 0)
		return util_err_set(err, NULL, 0, key, "not a number: '%s'", val);
	if (v < lo || v > hi)
		return util_err_set(err, NULL, 0, key, "%g is outside %g..%g", v, lo, hi);
	*out = v;
	return 0;
}

static int
get_int(const char *val, const char *key, long lo, long hi, long *out, struct util_err *err)
{
	long v;

	if (util_parse_long(val, &v) != 0)
		return util_err_set(err, NULL, 0, key, "not an integer: '%s'", val);
	if (v < lo || v > hi)
		return util_err_set(err, NULL, 0, key, "%ld is outside %ld..%ld", v, lo, hi);
	*out = v;
	return 0;
}

static int
copy_text(char *dst, size_t len, const char *val, const char *key, struct util_err *err)
{
	const char *p;

	if (strlen(val) >= len)
		return util_err_set(err, NULL, 0, key, "longer than %zu characters", len - 1);
	for (p = val; *p; p++)
		if ((unsigned char)*p < 0x20)
			return util_err_set(err, NULL, 0, key, "control character in value");
	strcpy(dst, val);
	return 0;
}

static int
name_ok(const char *s)
{
	if (!isalpha((unsigned char)*s))
		return 0;
	for (; *s; s++)
		if (!isalnum((unsigned char)*s) && *s != '_')
			return 0;
	return 1;
}

static int
daq_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_config *c = ps->cfg;
	long l = 0;	/* get_int() sets it on success: gcc -O3 cannot see that */

	if (strcmp(k, "source") == 0) {
		if (strcmp(v, "sim") == 0)
			c->source = DAQ_SRC_SIM;
		else if (strcmp(v, "comedi") == 0)
			c->source = DAQ_SRC_COMEDI;
		else if (strcmp(v, "replay") == 0)
			c->source = DAQ_SRC_REPLAY;
		else
			return util_err_set(err, NULL, 0, "daq.source",
			    "'%s' is not one of comedi, replay, sim", v);
		return 0;
	}
	if (strcmp(k, "device") == 0)
		return set_path(ps, c->device, v, "daq.device", err);
	if (strcmp(k, "subdevice") == 0) {
		if (get_int(v, "daq.subdevice", 0, 255, &l, err))
			return -1;
		c->subdevice = (int)l;
		return 0;
	}
	if (strcmp(k, "rate_hz") == 0)
		return get_real(v, "daq.rate_hz", 1.0, 1e6, &c->rate_hz, err);
	if (strcmp(k, "buffer_s") == 0)
		return get_real(v, "daq.buffer_s", 0.05, 3600.0, &c->buffer_s, err);
	if (strcmp(k, "commit_interval_s") == 0)
		return get_real(v, "daq.commit_interval_s", 0.01, 60.0, &c->commit_interval_s, err);
	if (strcmp(k, "silence_timeout_s") == 0)
		return get_real(v, "daq.silence_timeout_s", 0.1, 600.0, &c->silence_timeout_s, err);
	if (strcmp(k, "kernel_buffer_bytes") == 0) {
		if (get_int(v, "daq.kernel_buffer_bytes", 0, 1L << 30, &l, err))
			return -1;
		c->kernel_buffer_bytes = l;
		return 0;
	}
	if (strcmp(k, "on_overrun") == 0) {
		if (strcmp(v, "restart") == 0)
			c->on_overrun = DAQ_OVERRUN_RESTART;
		else if (strcmp(v, "stop") == 0)
			c->on_overrun = DAQ_OVERRUN_STOP;
		else
			return util_err_set(err, NULL, 0, "daq.on_overrun",
			    "'%s' is neither restart nor stop", v);
		return 0;
	}
	return util_err_set(err, NULL, 0, k, "unknown key in [daq]");
}

static int
storage_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	if (strcmp(k, "database") == 0)
		return set_path(ps, ps->cfg->database, v, "storage.database", err);
	if (strcmp(k, "calib_dir") == 0)
		return set_path(ps, ps->cfg->calib_dir, v, "storage.calib_dir", err);
	if (strcmp(k, "calib_max_age_days") == 0)
		return get_real(v, "storage.calib_max_age_days", 0.0, 36500.0,
		    &ps->cfg->calib_max_age_days, err);
	return util_err_set(err, NULL, 0, k, "unknown key in [storage]");
}

static int
control_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_config *c = ps->cfg;

	if (strcmp(k, "socket") == 0) {
		if (set_path(ps, c->socket, v, "control.socket", err))
			return -1;
		/* sun_path is 108 bytes on Linux */
		if (strlen(c->socket) >= 108)
			return util_err_set(err, NULL, 0, "control.socket",
			    "longer than a UNIX socket path may be (107 bytes)");
		return 0;
	}
	if (strcmp(k, "mode") == 0) {
		char *end;
		unsigned long m;
		errno = 0;
		m = strtoul(v, &end, 8);
		if (end == v || *end != '\0' || errno || m > 0777)
			return util_err_set(err, NULL, 0, "control.mode",
			    "'%s' is not an octal file mode such as 0660", v);
		if (m & 0007)
			return util_err_set(err, NULL, 0, "control.mode",
			    "%04lo gives other users access; use 0660 or tighter", m);
		c->socket_mode = (mode_t)m;
		return 0;
	}
	if (strcmp(k, "group") == 0)
		return copy_text(c->socket_group, sizeof c->socket_group, v, "control.group", err);
	return util_err_set(err, NULL, 0, k, "unknown key in [control]");
}

static int
tank_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_config *c = ps->cfg;

	if (strcmp(k, "length_m") == 0)
		return get_real(v, "tank.length_m", 1.0, 10000.0, &c->length_m, err);
	if (strcmp(k, "max_speed_mps") == 0)
		return get_real(v, "tank.max_speed_mps", 0.1, 100.0, &c->max_speed_mps, err);
	if (strcmp(k, "max_accel_mps2") == 0)
		return get_real(v, "tank.max_accel_mps2", 0.01, 100.0, &c->max_accel_mps2, err);
	if (strcmp(k, "pre_s") == 0)
		return get_real(v, "tank.pre_s", 0.0, 600.0, &c->pre_s, err);
	if (strcmp(k, "post_s") == 0)
		return get_real(v, "tank.post_s", 0.0, 600.0, &c->post_s, err);
	if (strcmp(k, "zero_s") == 0)
		return get_real(v, "tank.zero_s", 0.01, 600.0, &c->zero_s, err);
	return util_err_set(err, NULL, 0, k, "unknown key in [tank]");
}

static int
sim_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_config *c = ps->cfg;
	long l = 0;

	if (strcmp(k, "response") == 0)
		return set_path(ps, c->sim_response, v, "sim.response", err);
	if (strcmp(k, "time_scale") == 0)
		return get_real(v, "sim.time_scale", 0.01, 10000.0, &c->sim_time_scale, err);
	if (strcmp(k, "lag_s") == 0)
		return get_real(v, "sim.lag_s", 0.0, 60.0, &c->sim_lag_s, err);
	if (strcmp(k, "static_trim_deg") == 0)
		return get_real(v, "sim.static_trim_deg", -30.0, 30.0, &c->sim_static_trim_deg, err);
	if (strcmp(k, "water_temperature_c") == 0)
		return get_real(v, "sim.water_temperature_c", -2.0, 40.0,
		    &c->sim_water_temperature_c, err);
	if (strcmp(k, "seed") == 0) {
		if (get_int(v, "sim.seed", 0, LONG_MAX, &l, err))
			return -1;
		c->sim_seed = (uint64_t)l;
		return 0;
	}
	return util_err_set(err, NULL, 0, k, "unknown key in [sim]");
}

static int
replay_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_config *c = ps->cfg;

	if (strcmp(k, "from") == 0)
		return set_path(ps, c->replay_from, v, "replay.from", err);
	if (strcmp(k, "session") == 0)
		return get_int(v, "replay.session", 0, LONG_MAX, &c->replay_session, err);
	if (strcmp(k, "rate") == 0) {
		if (daq_parse_rate(v, &c->replay_rate) != 0)
			return util_err_set(err, NULL, 0, "replay.rate",
			    "'%s' is not realtime, max or a positive multiple up to 1e6", v);
		return 0;
	}
	return util_err_set(err, NULL, 0, k, "unknown key in [replay]");
}

static int
debug_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	long l = 0;

	if (strcmp(k, "writer_delay_ms") == 0) {
		if (get_int(v, "debug.writer_delay_ms", 0, 60000, &l, err))
			return -1;
		ps->cfg->writer_delay_ms = (int)l;
		return 0;
	}
	if (strcmp(k, "session_delay_ms") == 0) {
		if (get_int(v, "debug.session_delay_ms", 0, 60000, &l, err))
			return -1;
		ps->cfg->session_delay_ms = (int)l;
		return 0;
	}
	return util_err_set(err, NULL, 0, k, "unknown key in [debug]");
}

static int
channel_key(struct parse_state *ps, const char *k, const char *v, struct util_err *err)
{
	struct daq_channel_cfg *ch = ps->cur;
	char key[96];
	long l = 0;
	int b;

	snprintf(key, sizeof key, "channel %s.%s", ch->name, k);
	if (strcmp(k, "channel") == 0) {
		if (get_int(v, key, 0, 4095, &l, err))
			return -1;
		ch->comedi_channel = (int)l;
		return 0;
	}
	if (strcmp(k, "range") == 0) {
		if (get_int(v, key, 0, 255, &l, err))
			return -1;
		ch->range = (int)l;
		return 0;
	}
	if (strcmp(k, "aref") == 0) {
		if (strcmp(v, "ground") && strcmp(v, "common") && strcmp(v, "diff") &&
		    strcmp(v, "other"))
			return util_err_set(err, NULL, 0, key,
			    "'%s' is not one of ground, common, diff, other", v);
		snprintf(ch->aref, sizeof ch->aref, "%s", v);
		return 0;
	}
	if (strcmp(k, "quantity") == 0) {
		if (!name_ok(v) || strlen(v) >= sizeof ch->quantity)
			return util_err_set(err, NULL, 0, key,
			    "'%s' is not a name (letters, digits, _; at most %zu)", v,
			    sizeof ch->quantity - 1);
		snprintf(ch->quantity, sizeof ch->quantity, "%s", v);
		return 0;
	}
	if (strcmp(k, "unit") == 0)
		return copy_text(ch->unit, sizeof ch->unit, v, key, err);
	if (strcmp(k, "calib") == 0) {
		if (copy_text(ch->calib_id, sizeof ch->calib_id, v, key, err))
			return -1;
		/* calib_find's rule, said here with the key's line as the calib commands say it */
		if (!calib_id_ok(v))
			return util_err_set(err, NULL, 0, key, "'%s' is not a calibration id ("
			    CALIB_ID_RULE ")", v);
		return 0;
	}
	if (strcmp(k, "zero") == 0) {
		if (util_parse_bool(v, &b) != 0)
			return util_err_set(err, NULL, 0, key, "'%s' is not yes or no", v);
		ch->zero = b;
		return 0;
	}
	if (strcmp(k, "sim_noise") == 0)
		return get_real(v, key, 0.0, 1e6, &ch->sim_noise, err);
	if (strcmp(k, "sim_offset_v") == 0)
		return get_real(v, key, -100.0, 100.0, &ch->sim_offset_v, err);
	return util_err_set(err, NULL, 0, key, "unknown key in a [channel] section");
}

static int
handler(void *user, const char *section, const char *key, const char *value,
    struct util_err *err)
{
	struct parse_state *ps = user;
	int i;

	if (strcmp(section, ps->cur_section) != 0) {
		/* a new section starts */
		snprintf(ps->cur_section, sizeof ps->cur_section, "%s", section);
		ps->cur = NULL;
		ps->bad_section = 1;	/* until the header is accepted below */
		if (strncmp(section, "channel", 7) == 0) {
			const char *name = section + 7;
			struct daq_channel_cfg *ch;
			while (*name == ' ')
				name++;
			if (!name_ok(name) || strlen(name) >= sizeof ch->name)
				return util_err_set(err, NULL, 0, section,
				    "a channel section is [channel NAME] with NAME letters, digits "
				    "and _ (at most 31)");
			for (i = 0; i < ps->cfg->nch; i++)
				if (strcmp(ps->cfg->ch[i].name, name) == 0)
					return util_err_set(err, NULL, 0, section,
					    "channel %s is defined twice", name);
			if (ps->cfg->nch >= DAQ_MAX_CHANNELS)
				return util_err_set(err, NULL, 0, section,
				    "more than %d channels", DAQ_MAX_CHANNELS);
			ch = &ps->cfg->ch[ps->cfg->nch++];
			memset(ch, 0, sizeof *ch);
			snprintf(ch->name, sizeof ch->name, "%s", name);
			snprintf(ch->section, sizeof ch->section, "%s", section);
			ch->comedi_channel = -1;
			ch->zero = -1;
			snprintf(ch->aref, sizeof ch->aref, "ground");
			ps->cur = ch;
		} else if (strcmp(section, "daq") && strcmp(section, "storage") &&
		    strcmp(section, "control") && strcmp(section, "tank") &&
		    strcmp(section, "sim") && strcmp(section, "replay") &&
		    strcmp(section, "debug"))
			return util_err_set(err, NULL, 0, section, "unknown section");
		ps->bad_section = 0;
	} else if (ps->bad_section) {
		/*
		 * inih goes on calling after a refusal: the later keys of a
		 * refused [channel ...] have no channel slot (nch may be 0).
		 */
		return util_err_set(err, NULL, 0, section, "in a section refused above");
	} else if (strncmp(section, "channel", 7) == 0)
		ps->cur = &ps->cfg->ch[ps->cfg->nch - 1];

	if (ps->cur != NULL)
		return channel_key(ps, key, value, err);
	if (strcmp(section, "daq") == 0)
		return daq_key(ps, key, value, err);
	if (strcmp(section, "storage") == 0)
		return storage_key(ps, key, value, err);
	if (strcmp(section, "control") == 0)
		return control_key(ps, key, value, err);
	if (strcmp(section, "tank") == 0)
		return tank_key(ps, key, value, err);
	if (strcmp(section, "sim") == 0)
		return sim_key(ps, key, value, err);
	if (strcmp(section, "replay") == 0)
		return replay_key(ps, key, value, err);
	return debug_key(ps, key, value, err);
}

static int
check_config(struct daq_config *c, const char *text, const char *label, struct util_err *err)
{
	int i, j;

	/*
	 * By the header as written: the parser takes [channel  drag] and
	 * [channeldrag] as channel drag, and "channel drag" is found in
	 * neither, so their refusals named no line.
	 */
	for (i = 0; i < c->nch; i++) {
		const char *sec = c->ch[i].section;

		c->ch[i].line = util_ini_line(text, sec, NULL);
		c->ch[i].calib_line = util_ini_line(text, sec, "calib");
		c->ch[i].unit_line = util_ini_line(text, sec, "unit");
		/*
		 * The sources refuse an input or range the board has not: their
		 * key's line (a range left out is the default 0: the header's).
		 */
		c->ch[i].channel_line = util_ini_line(text, sec, "channel");
		if (c->ch[i].channel_line == 0)
			c->ch[i].channel_line = c->ch[i].line;
		c->ch[i].range_line = util_ini_line(text, sec, "range");
		if (c->ch[i].range_line == 0)
			c->ch[i].range_line = c->ch[i].line;
	}
	c->socket_group_line = c->socket_group[0] ? util_ini_line(text, "control", "group") : 0;
	c->database_line = util_ini_line(text, "storage", "database");
	c->socket_line = util_ini_line(text, "control", "socket");
	/* the board's refusals (tankd -n opens it) point at the key that asked */
	c->device_line = util_ini_line(text, "daq", "device");
	c->subdevice_line = util_ini_line(text, "daq", "subdevice");
	c->rate_hz_line = util_ini_line(text, "daq", "rate_hz");
	c->sim_response_line = util_ini_line(text, "sim", "response");
	c->replay_from_line = util_ini_line(text, "replay", "from");
	c->replay_session_line = util_ini_line(text, "replay", "session");
	if (c->nch == 0)
		return util_err_set(err, label, 0, NULL, "no [channel NAME] section: nothing to record");
	for (i = 0; i < c->nch; i++) {
		struct daq_channel_cfg *ch = &c->ch[i];
		if (ch->comedi_channel < 0)
			return util_err_set(err, label, ch->line, "channel",
			    "[channel %s] needs channel = N (the board's input)", ch->name);
		if (ch->quantity[0] == '\0')
			return util_err_set(err, label, ch->line, "quantity",
			    "[channel %s] needs quantity = (speed, drag, trim, heave, temperature, ...)",
			    ch->name);
		for (j = 0; j < i; j++)
			if (c->ch[j].comedi_channel == ch->comedi_channel)
				return util_err_set(err, label, ch->channel_line, "channel",
				    "[channel %s] uses input %d, already used by [channel %s]",
				    ch->name, ch->comedi_channel, c->ch[j].name);
	}
	if (c->source == DAQ_SRC_SIM && c->sim_response[0] == '\0')
		return util_err_set(err, label, 0, "sim.response",
		    "the sim source needs a response table (speed_mps, r_total_n, trim_deg)");
	if (c->source == DAQ_SRC_REPLAY && c->replay_from[0] == '\0')
		return util_err_set(err, label, 0, "replay.from",
		    "the replay source needs the database to replay");
	/*
	 * One file by one or two names (a link, another path): the session
	 * would be replayed into the database it comes from, appended to it as
	 * a new session, as tank replay refuses for --from and --to.
	 */
	if (c->source == DAQ_SRC_REPLAY) {
		struct stat a, b;

		if (strcmp(c->replay_from, c->database) == 0 ||
		    (stat(c->replay_from, &a) == 0 && stat(c->database, &b) == 0 &&
		    a.st_dev == b.st_dev && a.st_ino == b.st_ino))
			return util_err_set(err, label, c->replay_from_line, "replay.from",
			    "'%s' is [storage] database: a session replayed into "
			    "the database it comes from would be appended to it", c->replay_from);
	}
	/*
	 * A block per commit interval must hold at least one scan.  These two
	 * weigh one key against another: each names its key's line, or says
	 * its value is the default (they named no line, and the file had to be
	 * searched for the key at fault).
	 */
	if (c->commit_interval_s * c->rate_hz < 1.0) {
		int line = util_ini_line(text, "daq", "commit_interval_s");
		return util_err_set(err, label, line, "daq.commit_interval_s",
		    "%g s%s is shorter than one scan at %g Hz", c->commit_interval_s,
		    line ? "" : " (the default)", c->rate_hz);
	}
	if (c->buffer_s < 2.0 * c->commit_interval_s && c->writer_delay_ms == 0) {
		int line = util_ini_line(text, "daq", "buffer_s");
		return util_err_set(err, label, line, "daq.buffer_s",
		    "%g s%s must hold at least two commit intervals (%g s)", c->buffer_s,
		    line ? "" : " (the default)", 2.0 * c->commit_interval_s);
	}
	/*
	 * A board's data come a whole scan at a time, so a timeout within a
	 * few scan periods goes off between any two scans: every run would be
	 * aborted and the command restarted.  Only a board can fall silent
	 * (daemon.c check_silence), so only a comedi source is held to it.
	 */
	if (c->source == DAQ_SRC_COMEDI &&
	    c->silence_timeout_s * c->rate_hz < (double)DAQ_SILENCE_MIN_SCANS) {
		int line = util_ini_line(text, "daq", "silence_timeout_s");
		return util_err_set(err, label, line, "daq.silence_timeout_s",
		    "%g s%s is under %d scan periods at %g Hz (%g s): the source would be "
		    "called silent between scans", c->silence_timeout_s, line ? "" : " (the default)",
		    DAQ_SILENCE_MIN_SCANS, c->rate_hz, (double)DAQ_SILENCE_MIN_SCANS / c->rate_hz);
	}
	return 0;
}

int
daq_config_parse(const char *text, const char *label, struct daq_config *cfg,
    struct util_err *err)
{
	struct parse_state *ps;
	const char *slash;
	int rc = -1;

	if ((ps = calloc(1, sizeof *ps)) == NULL)
		return util_err_set(err, label, 0, NULL, "out of memory");
	if ((ps->cfg = malloc(sizeof *ps->cfg)) == NULL) {
		free(ps);
		return util_err_set(err, label, 0, NULL, "out of memory");
	}
	daq_config_defaults(ps->cfg);
	ps->label = label;
	snprintf(ps->cfg->path, sizeof ps->cfg->path, "%s", label);
	if ((slash = strrchr(label, '/')) != NULL)
		snprintf(ps->dir, sizeof ps->dir, "%.*s", (int)(slash - label), label);
	if (slash == label)
		snprintf(ps->dir, sizeof ps->dir, "/");
	if (ps->dir[0] != '/') {
		/*
		 * Absolute, so the daemon can chdir("/") and keep its files.
		 * A working directory past 511 bytes (getcwd's buffer) left it
		 * relative, and the daemon then opened /tank.db: none at all
		 * makes a relative path in the file an error ("path too long").
		 */
		char cwd[PATH_MAX], tmp[PATH_MAX];

		snprintf(tmp, sizeof tmp, "%s", ps->dir);
		if (getcwd(cwd, sizeof cwd) == NULL ||
		    snprintf(ps->dir, sizeof ps->dir, "%s%s%s", cwd, tmp[0] ? "/" : "", tmp) >=
		    (int)sizeof ps->dir)
			ps->dir[0] = '\0';
	}
	if (util_ini_parse_string(text, label, handler, ps, err) != 0)
		goto out;
	if (check_config(ps->cfg, text, label, err) != 0)
		goto out;
	*cfg = *ps->cfg;
	rc = 0;
out:
	free(ps->cfg);
	free(ps);
	return rc;
}

int
daq_config_load(const char *path, struct daq_config *cfg, struct util_err *err)
{
	char *text;
	int rc;

	if ((text = util_read_file(path, NULL, err)) == NULL)
		return -1;
	rc = daq_config_parse(text, path, cfg, err);
	free(text);
	return rc;
}
