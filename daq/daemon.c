/*
 * daemon.c - tankd's core (see tankd.h): the poll loop, the control
 * socket and its commands, and the glue between the source and the
 * pipeline.
 *
 * One thread does everything here; the writer thread (pipeline.c) does
 * all storage.  Nothing in this file waits on the database: a command
 * that needs it (session new, run start, run stop) queues an operation
 * and the client's reply is sent when the writer's completion comes back
 * through the completion fd, so acquisition keeps reading meanwhile.
 *
 * The control socket is a UNIX stream socket with mode 0660 (configurable)
 * in a configurable group; each connection's peer credentials
 * (SO_PEERCRED) are checked against root, the daemon's own user and the
 * socket's group, since a file mode alone can be widened by accident.
 * Messages are bounded lines, parsed by proto.c before any command sees
 * them; a bad message gets "err ..." naming what was wrong and changes
 * nothing.
 */
#define _GNU_SOURCE	/* struct ucred (SO_PEERCRED), accept4 */
#include "daq/tankd.h"

#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <math.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "calib/calib.h"
#include "common/log.h"
#include "common/util.h"
#include "daq/carriage.h"
#include "daq/pages.h"
#include "daq/pipeline.h"
#include "daq/proto.h"
#include "daq/source.h"

#define MAX_CLIENTS 16
/*
 * The most scans a read asks the source for: a replay's 4096 (its room
 * rule counts on whole reads of that many, section daq of README.md); a
 * board's or the sim's READ_LIVE_SCANS.  A live read takes what has come
 * since the last one, up to that, and the loop reads again at once
 * (READS_PER_LOOP), so the cap bounds memory, not throughput: the read
 * buffer (4 bytes a count) and the comedi source's byte buffer are
 * touched as far as the largest read, which at 16 ch x 50 kHz after a
 * late wake-up of a loaded machine was all of 4096 scans (256 KiB and
 * 128 KiB, the most variable part of tankd's resident memory); 1024
 * scans are 20 ms at 50 kHz.
 */
#define READ_SCANS 4096
#define READ_LIVE_SCANS 1024
#define READS_PER_LOOP 64
/* runs whose end "run wait run=ID" still answers after they closed */
#define CLOSED_KEPT 16

struct client {
	int fd;
	uid_t uid;
	char in[DAQ_PROTO_MAX_LINE + 1];
	size_t n;
	uint32_t wait_req;		/* reply when this completion arrives */
	int wait_run_end;		/* "run wait" */
	int64_t wait_run_id;		/* "run wait run=ID": that run's end only; 0 any */
	/*
	 * The peer shut its side (read gave 0): no more input, but the lines
	 * it sent before are still answered, in order; closed once none is
	 * left and no reply is awaited.  Not polled meanwhile (a peer gone
	 * altogether would report POLLHUP at every poll).
	 */
	int eof;
};

/* A run's end as "run wait" said it: the reply line (ok, or err for a close that failed). */
struct closed_run {
	int64_t run_id;
	char line[DAQ_PROTO_MAX_LINE];
};

struct tankd {
	const struct daq_config *cfg;
	struct daq_source *src;
	struct daq_pipe *pipe;
	struct calib *cal[DAQ_MAX_CHANNELS];
	struct calib_conv conv[DAQ_MAX_CHANNELS];
	struct calib_chain chain[DAQ_MAX_CHANNELS];
	int lsock;
	gid_t sock_gid;
	struct client cl[MAX_CLIENTS];
	int64_t session_id;
	/* the run being recorded */
	int64_t run_id;
	int run_seq;
	/*
	 * The number the next run of session_id gets (the database's rule:
	 * the highest so far + 1), and the one the run being opened was given:
	 * the sim keys a run's noise to it before the writer has stored it.
	 */
	int seq_next, open_seq;
	char run_kind[8];
	double run_speed_mps;
	double run_duration_s;
	uint32_t open_req, close_req;
	/* session news the writer has not yet stored (run start waits for them) */
	int sessions_pending;
	/*
	 * the highest run id handed out (the database's at start, then each
	 * opening's), and the last CLOSED_KEPT ends, oldest overwritten
	 */
	int64_t top_run_id;
	struct closed_run closed[CLOSED_KEPT];
	int nclosed, closed_next;
	/* the last run closed */
	int64_t last_run_id;
	char last_status[16];
	char last_kind[8];
	int64_t last_scans, last_lost;
	/* stream accounting */
	int64_t stream_scans;
	int64_t last_close_stream;
	int have_close;
	int src_started;
	/*
	 * Wall seconds the source spent stopped (daq.on_overrun = stop) in
	 * all, and that sum when the last run closed: the calm-water wait
	 * before the next run is stream time plus the time stopped, since the
	 * water settles whether or not the board is sampling.
	 */
	double held_s, held_at_close_s, held_since_mono;
	double last_data_mono;
	int silent;
	double rate_t0;
	int64_t rate_n0;
	double achieved_hz;
	uint32_t *buf;			/* read_scans scans */
	size_t read_scans;		/* READ_SCANS (a replay) or READ_LIVE_SCANS */
	int replay_done;
};

static int source_resume(struct tankd *t, struct util_err *err);
static void stream_closed(struct tankd *t, int64_t at);

static volatile sig_atomic_t got_term, got_hup;
/*
 * The self-pipe's write end, which the handler reads: C allows a handler
 * to touch only volatile sig_atomic_t (or lock-free atomic) objects, and
 * a descriptor fits sig_atomic_t (an int here).
 */
static volatile sig_atomic_t sig_w = -1;

static void
on_signal(int sig)
{
	int saved = errno;
	char b = 1;

	if (sig == SIGHUP)
		got_hup = 1;
	else
		got_term = 1;
	if (sig_w >= 0 && write(sig_w, &b, 1) < 0) {
		/* the pipe is full: the flag is set anyway */
	}
	errno = saved;
}

/* ---- config checks (tankd -n and start-up) ---- */

static int
load_calibs(const struct daq_config *cfg, struct calib **cal, struct util_err *err)
{
	int i;

	for (i = 0; i < cfg->nch; i++) {
		const struct daq_channel_cfg *c = &cfg->ch[i];
		char key[48];

		cal[i] = NULL;
		if (c->calib_id[0] == '\0')
			continue;
		/*
		 * The refusals name the calib key's own line, as the parser's do,
		 * not the section's header: a lab's [channel] runs to a dozen
		 * lines of keys and comments.
		 */
		snprintf(key, sizeof key, "channel %s.calib", c->name);
		if ((cal[i] = calib_find(cfg->calib_dir, c->calib_id, err)) == NULL) {
			char why[700];
			/* Render the record's own error first: util_err_set below overwrites err. */
			util_err_str(err, why, sizeof why);
			util_err_set(err, cfg->path, c->calib_line, key, "%s", why);
			goto fail;
		}
		if (strcmp(calib_quantity(cal[i]), c->quantity) != 0) {
			util_err_set(err, cfg->path, c->calib_line, key,
			    "[channel %s] measures %s but calibration %s is for %s", c->name,
			    c->quantity, c->calib_id, calib_quantity(cal[i]));
			i++;
			goto fail;
		}
		if (c->unit[0] && strcmp(calib_unit(cal[i]), c->unit) != 0) {
			snprintf(key, sizeof key, "channel %s.unit", c->name);
			util_err_set(err, cfg->path, c->unit_line, key,
			    "[channel %s] says %s but calibration %s gives %s", c->name, c->unit,
			    c->calib_id, calib_unit(cal[i]));
			i++;
			goto fail;
		}
		/*
		 * The status reply lists the units comma-separated: a unit with a
		 * ',' made one item too many and tank monitor refused every reply
		 * (before, it showed the later channels' units one off).
		 */
		if (strchr(calib_unit(cal[i]), ',') != NULL) {
			util_err_set(err, cfg->path, c->calib_line, key,
			    "calibration %s gives the unit '%s', and a unit holds no ',' "
			    "(the status reply lists the units separated by commas)",
			    c->calib_id, calib_unit(cal[i]));
			i++;
			goto fail;
		}
	}
	return 0;
fail:
	while (i-- > 0)
		calib_free(cal[i]);
	return -1;
}

/*
 * The directory a file of the config is made in must be there: tankd
 * creates the database and the socket, not their directories, and -n
 * would otherwise say OK to a start that fails.  (Whether the daemon's
 * user may write there is not checked: -n often runs as another user.)
 */
static int
dir_check(const struct daq_config *cfg, const char *path, int line, const char *key,
    struct util_err *err)
{
	char dir[DAQ_PATH_MAX];
	const char *slash = strrchr(path, '/');
	struct stat st;

	if (slash == NULL)
		snprintf(dir, sizeof dir, ".");
	else if (slash == path)
		snprintf(dir, sizeof dir, "/");
	else
		snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
	if (stat(dir, &st) != 0)
		return util_err_set(err, cfg->path, line, key, "directory '%s' of '%s': %s", dir,
		    path, strerror(errno));
	if (!S_ISDIR(st.st_mode))
		return util_err_set(err, cfg->path, line, key, "'%s' of '%s' is not a directory",
		    dir, path);
	return 0;
}

int
tankd_check(const struct daq_config *cfg, struct util_err *err)
{
	struct calib *cal[DAQ_MAX_CHANNELS];
	struct daq_source *src;
	int i;

	if (load_calibs(cfg, cal, err) != 0)
		return -1;
	for (i = 0; i < cfg->nch; i++)
		calib_free(cal[i]);
	/* the daemon would refuse to start without it: say so now */
	if (cfg->socket_group[0] && getgrnam(cfg->socket_group) == NULL)
		return util_err_set(err, cfg->path, cfg->socket_group_line, "control.group",
		    "no group '%s' on this machine", cfg->socket_group);
	if (dir_check(cfg, cfg->database, cfg->database_line, "storage.database", err) != 0 ||
	    dir_check(cfg, cfg->socket, cfg->socket_line, "control.socket", err) != 0)
		return -1;
	/*
	 * Last, opened as tankd will open it: the board (its subdevice,
	 * every channel's input and range, the rate as a streaming command it
	 * accepts, tested but not started), the sim's response table or the
	 * recording to replay (every block checked).  A config that passes
	 * here but names a board that is not there would only fail at start.
	 */
	if (daq_source_open(cfg, &src, err) != 0)
		return -1;
	daq_source_close(src);
	return 0;
}

/* ---- clients ---- */

static void
client_close(struct client *c)
{
	if (c->fd >= 0)
		close(c->fd);
	memset(c, 0, sizeof *c);
	c->fd = -1;
}

static void
reply(struct client *c, const char *line)
{
	char buf[DAQ_PROTO_MAX_REPLY + 1];
	int w;
	size_t n;

	if (c->fd < 0)
		return;
	w = snprintf(buf, sizeof buf, "%s\n", line);
	/* every line is built below DAQ_PROTO_MAX_REPLY: a longer one is never sent cut */
	if (w < 0 || (size_t)w >= sizeof buf) {
		log_warnx("control: a reply of %d bytes is longer than the protocol's %d", w,
		    DAQ_PROTO_MAX_REPLY - 1);
		w = snprintf(buf, sizeof buf, "err reply longer than %d bytes\n",
		    DAQ_PROTO_MAX_REPLY - 1);
	}
	n = (size_t)w;
	if (send(c->fd, buf, n, MSG_NOSIGNAL) != (ssize_t)n)
		client_close(c);
}

/* Send a built reply, or the error that says which field did not fit (logged too). */
static void
reply_send(struct client *c, struct daq_reply *r, const char *what)
{
	if (daq_reply_end(r, what) != 0)
		log_warnx("control: %s", r->line + 4);
	reply(c, r->line);
}

static void
reply_err(struct client *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void
reply_err(struct client *c, const char *fmt, ...)
{
	char buf[DAQ_PROTO_MAX_REPLY], *p;
	va_list ap;
	int n;

	n = snprintf(buf, sizeof buf, "err ");
	va_start(ap, fmt);
	vsnprintf(buf + n, sizeof buf - (size_t)n, fmt, ap);
	va_end(ap);
	/* a value quoted back may hold the tab a \t carried: a reply line holds none */
	for (p = buf; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = ' ';
	reply(c, buf);
}

static int
peer_allowed(struct tankd *t, int fd, uid_t *uid_out)
{
	struct ucred cr;
	socklen_t len = sizeof cr;
	struct passwd *pw;
	struct group *gr;
	char **m;

	if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cr, &len) != 0)
		return 0;
	*uid_out = cr.uid;
	if (cr.uid == 0 || cr.uid == geteuid() || cr.gid == t->sock_gid)
		return 1;
	if ((pw = getpwuid(cr.uid)) == NULL || (gr = getgrgid(t->sock_gid)) == NULL)
		return 0;
	for (m = gr->gr_mem; *m; m++)
		if (strcmp(*m, pw->pw_name) == 0)
			return 1;
	return 0;
}

static void
accept_client(struct tankd *t)
{
	int fd, i;
	uid_t uid = 0;

	while ((fd = accept4(t->lsock, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC)) >= 0) {
		if (!peer_allowed(t, fd, &uid)) {
			log_warnx("control: connection from uid %lu refused (not root, not tankd's "
			    "user, not in the socket's group)", (unsigned long)uid);
			send(fd, "err permission denied\n", 22, MSG_NOSIGNAL);
			close(fd);
			continue;
		}
		for (i = 0; i < MAX_CLIENTS; i++)
			if (t->cl[i].fd < 0)
				break;
		if (i == MAX_CLIENTS) {
			send(fd, "err too many connections\n", 25, MSG_NOSIGNAL);
			close(fd);
			continue;
		}
		memset(&t->cl[i], 0, sizeof t->cl[i]);
		t->cl[i].fd = fd;
		t->cl[i].uid = uid;
	}
}

/* ---- commands ---- */

static double
period_s(const struct tankd *t)
{
	return (double)t->src->info.scan_period_ns * 1e-9;
}

/*
 * The longest status reply: every field at its longest, a text quoted at
 * twice its length plus the quotes (each character escaped), a number at
 * most STATUS_NUM_MAX characters (%lld; %.6g; %.3f of a time below
 * 1e27 s).  DAQ_PROTO_MAX_REPLY is kept above it, so no configuration
 * (16 channels of 31-character names, the longest database path) and no
 * state (the writer's longest error) makes a status reply that does not
 * fit: there is nothing for tankd -n to refuse.  Were a field added
 * without its term here, daq_reply_end still sends an error, never a cut
 * line.
 */
#define STATUS_NUM_MAX 32
#define STATUS_FIELD(key, vmax) (sizeof " " key "=" - 1 + (size_t)(vmax))
#define STATUS_QUOTED(n) (2 * (size_t)(n) + 2)
#define STATUS_LIST(item_max) STATUS_QUOTED(DAQ_MAX_CHANNELS * ((size_t)(item_max) + 1))
#define STATUS_REPLY_MAX (sizeof "ok" - 1 + STATUS_FIELD("state", 9) + \
	STATUS_FIELD("session", STATUS_NUM_MAX) + STATUS_FIELD("sessions_pending", STATUS_NUM_MAX) + \
	STATUS_FIELD("source", STATUS_QUOTED(DB_TEXT_SHORT - 1)) + \
	STATUS_FIELD("database", STATUS_QUOTED(DAQ_PATH_MAX - 1)) + \
	STATUS_FIELD("rate_hz", STATUS_NUM_MAX) + STATUS_FIELD("achieved_hz", STATUS_NUM_MAX) + \
	STATUS_FIELD("time_scale", STATUS_NUM_MAX) + STATUS_FIELD("stream_s", STATUS_NUM_MAX) + \
	STATUS_FIELD("length_m", STATUS_NUM_MAX) + STATUS_FIELD("max_speed_mps", STATUS_NUM_MAX) + \
	STATUS_FIELD("max_accel_mps2", STATUS_NUM_MAX) + \
	STATUS_FIELD("acquisition", 8) + STATUS_FIELD("buffer_fill", STATUS_NUM_MAX) + \
	STATUS_FIELD("commit_lag_s", STATUS_NUM_MAX) + STATUS_FIELD("run", STATUS_NUM_MAX) + \
	STATUS_FIELD("seq", STATUS_NUM_MAX) + \
	STATUS_FIELD("kind", STATUS_QUOTED(sizeof ((struct tankd *)0)->run_kind - 1)) + \
	STATUS_FIELD("scans", STATUS_NUM_MAX) + STATUS_FIELD("max_scans", STATUS_NUM_MAX) + \
	STATUS_FIELD("lost", STATUS_NUM_MAX) + STATUS_FIELD("committed", STATUS_NUM_MAX) + \
	STATUS_FIELD("last_run", STATUS_NUM_MAX) + \
	STATUS_FIELD("last_status", STATUS_QUOTED(sizeof ((struct tankd *)0)->last_status - 1)) + \
	STATUS_FIELD("writer_error", STATUS_QUOTED(DB_TEXT_NOTE - 1)) + \
	STATUS_FIELD("names", STATUS_LIST(sizeof ((struct daq_channel_cfg *)0)->name - 1)) + \
	STATUS_FIELD("units", STATUS_LIST(DB_TEXT_SHORT - 1)) + \
	STATUS_FIELD("values", STATUS_LIST(STATUS_NUM_MAX)))
_Static_assert(STATUS_REPLY_MAX < DAQ_PROTO_MAX_REPLY - 1,
    "the longest status reply must fit a protocol reply line");

static void
cmd_status(struct tankd *t, struct client *c)
{
	struct daq_reply rr, *r = &rr;
	const char *names[DAQ_MAX_CHANNELS], *units[DAQ_MAX_CHANNELS], *vals[DAQ_MAX_CHANNELS];
	char vbuf[DAQ_MAX_CHANNELS][STATUS_NUM_MAX + 1];
	struct daq_pipe_stats st;
	uint32_t scan[DAQ_MAX_CHANNELS];
	int i, have;

	daq_reply_init(r);
	daq_pipe_stats(t->pipe, &st);
	/* closing: the run is stopped but the writer has not yet said it is stored */
	daq_reply_add(r, "state", st.active ? (t->run_id ? "recording" : "opening") :
	    t->close_req ? "closing" : "idle");
	daq_reply_addf(r, "session", "%lld", (long long)t->session_id);
	/*
	 * session news taken but not yet stored: with no run, state says
	 * idle, and tank session new gave up behind a slow writer
	 */
	if (t->sessions_pending > 0)
		daq_reply_addf(r, "sessions_pending", "%d", t->sessions_pending);
	daq_reply_add(r, "source", t->src->info.name);
	daq_reply_add(r, "database", t->cfg->database);
	daq_reply_addf(r, "rate_hz", "%.6g", 1.0 / period_s(t));
	daq_reply_addf(r, "achieved_hz", "%.6g", t->achieved_hz);
	daq_reply_addf(r, "time_scale", "%.6g", t->src->info.time_scale);
	daq_reply_addf(r, "stream_s", "%.3f", (double)t->stream_scans * period_s(t));
	/*
	 * The carriage run start checks a speed against, exact (%.17g), so
	 * tank plan checks every row's speed before it records anything: a
	 * speed past the carriage's stopped the plan at that row.
	 */
	daq_reply_addf(r, "length_m", "%.17g", t->cfg->length_m);
	daq_reply_addf(r, "max_speed_mps", "%.17g", t->cfg->max_speed_mps);
	daq_reply_addf(r, "max_accel_mps2", "%.17g", t->cfg->max_accel_mps2);
	daq_reply_add(r, "acquisition", t->src_started ? "running" :
	    t->replay_done ? "finished" : "stopped");
	daq_reply_addf(r, "buffer_fill", "%.4f", st.fill);
	daq_reply_addf(r, "commit_lag_s", "%.3f", st.commit_lag_s);
	if (st.active) {
		daq_reply_addf(r, "run", "%lld", (long long)t->run_id);
		daq_reply_addf(r, "seq", "%d", t->run_seq);
		daq_reply_add(r, "kind", t->run_kind);
		daq_reply_addf(r, "scans", "%lld", (long long)st.run_scans);
		daq_reply_addf(r, "max_scans", "%lld", (long long)st.max_scans);
		daq_reply_addf(r, "lost", "%lld", (long long)st.lost);
		daq_reply_addf(r, "committed", "%lld", (long long)st.committed_scans);
	}
	if (t->last_run_id) {
		daq_reply_addf(r, "last_run", "%lld", (long long)t->last_run_id);
		daq_reply_add(r, "last_status", t->last_status);
	}
	if (st.writer_error[0])
		daq_reply_add(r, "writer_error", st.writer_error);
	have = daq_pipe_latest(t->pipe, scan);
	for (i = 0; i < t->cfg->nch; i++) {
		names[i] = t->cfg->ch[i].name;
		units[i] = t->cal[i] ? calib_unit(t->cal[i]) : "V";
		snprintf(vbuf[i], sizeof vbuf[i], "%.6g", have ?
		    calib_chain_value(&t->chain[i], scan[i]) : 0.0);
		vals[i] = vbuf[i];
	}
	daq_reply_list(r, "names", names, t->cfg->nch);
	daq_reply_list(r, "units", units, t->cfg->nch);
	if (have)
		daq_reply_list(r, "values", vals, t->cfg->nch);
	reply_send(c, r, "status");
}

/*
 * The value of key, refused as "COMMAND: KEY: why" (what is the command),
 * the form of every other refusal: "err speed: not a number" named no
 * command, and tank tells a refused value (exit 2) by its key after it.
 */
static int
text_arg(const struct daq_msg *m, const char *what, const char *key, char *dst, size_t len,
    struct client *c)
{
	const char *v = daq_proto_get(m, key);

	if (v == NULL)
		return 0;
	if (strlen(v) >= len) {
		reply_err(c, "%s: %s: longer than %zu characters", what, key, len - 1);
		return -1;
	}
	snprintf(dst, len, "%s", v);
	return 0;
}

static int
num_arg(const struct daq_msg *m, const char *what, const char *key, double lo, double hi,
    double *out, struct client *c)
{
	const char *v = daq_proto_get(m, key);

	if (v == NULL)
		return 0;
	if (util_parse_double(v, out) != 0) {
		reply_err(c, "%s: %s: not a number: '%.60s'", what, key, v);
		return -1;
	}
	if (*out < lo || *out > hi) {
		reply_err(c, "%s: %s: %g is outside %g..%g", what, key, *out, lo, hi);
		return -1;
	}
	return 0;
}

static void
cmd_session_new(struct tankd *t, struct client *c, const struct daq_msg *m)
{
	static const char *const keys[] = { "tank", "model", "operator", "water", "water_temp_c",
		"scale", "note", NULL };
	struct db_session s;
	struct util_err e;
	const char *wk;
	char why[200];
	uint32_t req;

	if (daq_proto_check_keys(m, keys, why, sizeof why) != 0) {
		reply_err(c, "session new: %s", why);
		return;
	}
	if (t->cfg->source == DAQ_SRC_REPLAY) {
		reply_err(c, "session new: the source is a replay; its sessions come from the recording");
		return;
	}
	if (daq_pipe_active(t->pipe)) {
		reply_err(c, "session new: a run is being recorded; stop it first");
		return;
	}
	/*
	 * water is fresh or sea, checked before the length of its field: a
	 * longer word ('brackish') was refused as "longer than 7 characters".
	 */
	wk = daq_proto_get(m, "water");
	if (wk != NULL && wk[0] && strcmp(wk, "fresh") && strcmp(wk, "sea")) {
		reply_err(c, "session new: water: '%.60s' is neither fresh nor sea", wk);
		return;
	}
	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	s.scale = NAN;
	if (text_arg(m, "session new", "tank", s.tank, sizeof s.tank, c) ||
	    text_arg(m, "session new", "model", s.model, sizeof s.model, c) ||
	    text_arg(m, "session new", "operator", s.operator_name, sizeof s.operator_name, c) ||
	    text_arg(m, "session new", "water", s.water_kind, sizeof s.water_kind, c) ||
	    text_arg(m, "session new", "note", s.note, sizeof s.note, c) ||
	    num_arg(m, "session new", "water_temp_c", -2.0, 40.0, &s.water_temperature_c, c) ||
	    num_arg(m, "session new", "scale", 1e-3, 1e4, &s.scale, c))
		return;
	if (t->cfg->source == DAQ_SRC_SIM && isnan(s.water_temperature_c))
		s.water_temperature_c = t->cfg->sim_water_temperature_c;
	if (daq_pipe_session(t->pipe, &s, &req, &e) != 0) {
		reply_err(c, "session new: %s", e.msg);
		return;
	}
	c->wait_req = req;
	t->sessions_pending++;
}

static void
cmd_run_start(struct tankd *t, struct client *c, const struct daq_msg *m)
{
	static const char *const keys[] = { "kind", "speed", "duration", "note", NULL };
	const struct daq_config *cfg = t->cfg;
	struct daq_run_req *rq;
	struct daq_carriage prof;
	struct util_err e;
	const char *kind = daq_proto_get(m, "kind"), *dur = daq_proto_get(m, "duration");
	double speed = NAN, duration = 0.0;
	char why[200];
	uint32_t req;
	int i;

	if (daq_proto_check_keys(m, keys, why, sizeof why) != 0) {
		reply_err(c, "run start: %s", why);
		return;
	}
	if (cfg->source == DAQ_SRC_REPLAY) {
		reply_err(c, "run start: the source is a replay; its runs come from the recording");
		return;
	}
	if (daq_pipe_active(t->pipe)) {
		reply_err(c, "run start: run %lld is being recorded; stop it first", (long long)t->run_id);
		return;
	}
	/*
	 * The run before has ended (stopped, or its duration) but the writer
	 * has not yet stored its opening: its number is not known, so this
	 * run's could only be guessed, and a guess overwritten by the late
	 * number gave the run after it this one's number, and its noise.
	 */
	if (t->open_req != 0) {
		reply_err(c, "run start: the run before is still being opened by the writer; "
		    "try again");
		return;
	}
	/*
	 * A run start queued behind a session new the writer has not yet
	 * stored took the old session's id: the run was stored in the old
	 * session and put the writer back in it, so every later run went
	 * there too, under the new session's reply.
	 */
	if (t->sessions_pending > 0) {
		reply_err(c, "run start: a new session is still being stored by the writer; "
		    "try again");
		return;
	}
	if (t->session_id <= 0) {
		reply_err(c, "run start: no session; start one with tank session new");
		return;
	}
	if (kind == NULL)
		kind = "run";
	if (strcmp(kind, "run") && strcmp(kind, "zero")) {
		reply_err(c, "run start: kind: '%.40s' is neither run nor zero", kind);
		return;
	}
	if (num_arg(m, "run start", "speed", 0.0, 100.0, &speed, c))
		return;
	if (strcmp(kind, "run") == 0) {
		if (isnan(speed)) {
			reply_err(c, "run start: speed: a run needs speed=V (m/s)");
			return;
		}
		if (daq_carriage_profile(speed, cfg->length_m, cfg->max_speed_mps,
		    cfg->max_accel_mps2, &prof, &e) != 0) {
			reply_err(c, "run start: %s: %s", e.field[0] ? e.field : "speed", e.msg);
			return;
		}
	} else if (!isnan(speed)) {
		reply_err(c, "run start: speed: a zero record is taken at rest");
		return;
	}
	if (dur == NULL || strcmp(dur, "none") == 0)
		duration = 0.0;
	else if (strcmp(dur, "auto") == 0)
		duration = strcmp(kind, "zero") == 0 ? cfg->zero_s :
		    cfg->pre_s + prof.t_total_s + cfg->post_s;
	else if (num_arg(m, "run start", "duration", 1e-3, 86400.0, &duration, c))
		return;

	/*
	 * The command is stopped after an overrun (daq.on_overrun = stop) or
	 * a restart that failed: this run is the operator's go-ahead to start
	 * it again, before the run opens so the run's first scan is the new
	 * command's.
	 */
	if (!t->src_started && source_resume(t, &e) != 0) {
		reply_err(c, "run start: the acquisition command cannot be started: %s", e.msg);
		return;
	}
	if ((rq = calloc(1, sizeof *rq)) == NULL) {
		reply_err(c, "run start: out of memory");
		return;
	}
	rq->run.session_id = t->session_id;
	snprintf(rq->run.kind, sizeof rq->run.kind, "%s", kind);
	rq->run.nominal_speed_mps = speed;
	rq->run.measured_speed_mps = NAN;
	snprintf(rq->run.source, sizeof rq->run.source, "%s", t->src->info.name);
	rq->run.scan_period_ns = t->src->info.scan_period_ns;
	rq->run.convert_period_ns = t->src->info.convert_period_ns;
	snprintf(rq->run.timing, sizeof rq->run.timing, "%s", t->src->info.timing);
	rq->run.wait_s = t->have_close ? (double)(t->stream_scans - t->last_close_stream) *
	    period_s(t) + (t->held_s - t->held_at_close_s) : NAN;
	if (text_arg(m, "run start", "note", rq->run.note, sizeof rq->run.note, c)) {
		free(rq);
		return;
	}
	rq->nch = cfg->nch;
	for (i = 0; i < cfg->nch; i++) {
		const struct daq_channel_cfg *cc = &cfg->ch[i];
		const struct daq_src_chan *ic = &t->src->info.ch[i];
		struct db_channel *ch = &rq->ch[i];

		ch->idx = i;
		snprintf(ch->name, sizeof ch->name, "%s", cc->name);
		snprintf(ch->quantity, sizeof ch->quantity, "%s", cc->quantity);
		snprintf(ch->unit, sizeof ch->unit, "%s", t->cal[i] ? calib_unit(t->cal[i]) : "V");
		ch->comedi_channel = cc->comedi_channel;
		ch->comedi_range = cc->range;
		snprintf(ch->aref, sizeof ch->aref, "%s", cc->aref);
		ch->range_min = ic->range_min;
		ch->range_max = ic->range_max;
		snprintf(ch->range_unit, sizeof ch->range_unit, "%s", ic->range_unit);
		ch->maxdata = ic->maxdata;
		ch->sample_bytes = t->src->info.sample_bytes;
		snprintf(ch->converter, sizeof ch->converter, "%s", ic->converter);
		snprintf(ch->calib_id, sizeof ch->calib_id, "%s", cc->calib_id);
		ch->zero_volts = NAN;
		rq->zeroed[i] = daq_channel_zeroed(cc);
		rq->calobj[i] = t->cal[i];
		if (t->cal[i]) {
			struct db_calibration *dc = &rq->cal[rq->ncal];
			snprintf(dc->id, sizeof dc->id, "%s", calib_id(t->cal[i]));
			snprintf(dc->instrument, sizeof dc->instrument, "%s", calib_instrument(t->cal[i]));
			snprintf(dc->quantity, sizeof dc->quantity, "%s", calib_quantity(t->cal[i]));
			snprintf(dc->unit, sizeof dc->unit, "%s", calib_unit(t->cal[i]));
			snprintf(dc->created_utc, sizeof dc->created_utc, "%s", calib_date(t->cal[i]));
			rq->cal_text[rq->ncal++] = calib_text(t->cal[i]);
		}
	}
	rq->max_scans = duration > 0.0 ? (int64_t)llround(duration / period_s(t)) : 0;
	if (duration > 0.0 && rq->max_scans < 1)
		rq->max_scans = 1;
	if (daq_pipe_run_open(t->pipe, rq, &req, &e) != 0) {
		free(rq);
		reply_err(c, "run start: %s", e.msg);
		return;
	}
	free(rq);
	/*
	 * A stale calibration does not stop the run (the lab may have no other
	 * at hand), but the run carries the warning where the report sees it.
	 */
	for (i = 0; i < cfg->nch; i++) {
		char msg[256];

		if (t->cal[i] && cfg->calib_max_age_days > 0 &&
		    calib_check(t->cal[i], util_now_s(), cfg->calib_max_age_days, NAN, NAN, msg,
		    sizeof msg) != 0) {
			log_warnx("run start: channel %s: %s", cfg->ch[i].name, msg);
			daq_pipe_event(t->pipe, 1, i, "calibration", msg, NULL);
		}
	}
	c->wait_req = req;
	t->open_req = req;
	t->run_id = 0;
	snprintf(t->run_kind, sizeof t->run_kind, "%s", kind);
	t->run_speed_mps = speed;
	t->run_duration_s = duration;
	t->open_seq = t->seq_next++;
	if (t->src->ops->run_begin)
		t->src->ops->run_begin(t->src, kind, speed, t->session_id, t->open_seq);
}

static void
cmd_run_stop(struct tankd *t, struct client *c, const struct daq_msg *m)
{
	static const char *const keys[] = { "status", NULL };
	const char *status = daq_proto_get(m, "status");
	struct util_err e;
	char why[200];
	uint32_t req;

	if (daq_proto_check_keys(m, keys, why, sizeof why) != 0) {
		reply_err(c, "run stop: %s", why);
		return;
	}
	if (status && strcmp(status, "ok") && strcmp(status, "aborted")) {
		reply_err(c, "run stop: status: '%.40s' is neither ok nor aborted", status);
		return;
	}
	if (!daq_pipe_active(t->pipe)) {
		reply_err(c, "run stop: no run is being recorded");
		return;
	}
	/*
	 * Said as an event, like a stop by a signal ("stop"): an aborted
	 * status alone did not say who ended the run, or that anyone did.
	 */
	if (status && strcmp(status, "aborted") == 0)
		daq_pipe_event(t->pipe, 1, -1, "abort",
		    "run aborted by the operator (tank run stop --abort)", NULL);
	if (daq_pipe_run_close(t->pipe, status && strcmp(status, "aborted") == 0 ?
	    DB_RUN_ABORTED : NULL, &req, &e) != 0) {
		reply_err(c, "run stop: %s", e.msg);
		return;
	}
	/* the next run's wait (runs.wait_s) counts from here, as for every close */
	stream_closed(t, t->stream_scans);
	t->close_req = req;
	c->wait_req = req;
}

static void
run_reply(struct tankd *t, struct daq_reply *r)
{
	daq_reply_init(r);
	daq_reply_addf(r, "run", "%lld", (long long)t->last_run_id);
	daq_reply_add(r, "kind", t->last_kind);
	daq_reply_add(r, "status", t->last_status);
	daq_reply_addf(r, "scans", "%lld", (long long)t->last_scans);
	daq_reply_addf(r, "lost", "%lld", (long long)t->last_lost);
	if (daq_reply_end(r, "run") != 0)
		log_warnx("control: %s", r->line + 4);
}

/*
 * "run wait run=ID": the end of that run, whatever ran since.  A bare
 * "run wait" answers the next close, so a client that waited for its own
 * run after another client had started one (between its run's close and
 * its wait) took that one's end for its own.
 */
static void
cmd_run_wait_id(struct tankd *t, struct client *c, const char *arg)
{
	long id;
	int i;

	if (util_parse_long(arg, &id) != 0 || id <= 0) {
		reply_err(c, "run wait: run: '%.40s' is not a run id (the run= of run start's reply)",
		    arg);
		return;
	}
	if (t->run_id != 0 && id == t->run_id) {
		c->wait_run_end = 1;
		c->wait_run_id = id;
		return;
	}
	for (i = 0; i < t->nclosed; i++)
		if (t->closed[i].run_id == id) {
			reply(c, t->closed[i].line);
			return;
		}
	if (id > t->top_run_id)
		reply_err(c, "run wait: run %ld: tankd has not started it (the last run it started "
		    "is %lld)", id, (long long)t->top_run_id);
	else
		reply_err(c, "run wait: run %ld is not being recorded nor one of the last %d runs "
		    "this tankd closed (tank runs shows how it ended)", id, CLOSED_KEPT);
}

static void
cmd_run_wait(struct tankd *t, struct client *c, const struct daq_msg *m)
{
	static const char *const keys[] = { "run", NULL };
	char why[200];

	if (daq_proto_check_keys(m, keys, why, sizeof why) != 0) {
		reply_err(c, "run wait: %s", why);
		return;
	}
	if (daq_proto_get(m, "run") != NULL) {
		cmd_run_wait_id(t, c, daq_proto_get(m, "run"));
		return;
	}
	if (daq_pipe_active(t->pipe) || t->close_req) {
		c->wait_run_end = 1;
		return;
	}
	/* the last run's end, also when its close failed (it answered the run before) */
	if (t->nclosed == 0) {
		reply_err(c, "run wait: no run recorded since tankd started");
		return;
	}
	/* the newest entry: closed_keep's replacing an entry never moves it */
	reply(c, t->closed[(t->closed_next + CLOSED_KEPT - 1) % CLOSED_KEPT].line);
}

static void
cmd_note(struct tankd *t, struct client *c, const struct daq_msg *m)
{
	static const char *const keys[] = { "text", NULL };
	const char *text = daq_proto_get(m, "text");
	struct util_err e;
	char why[200];

	if (daq_proto_check_keys(m, keys, why, sizeof why) != 0) {
		reply_err(c, "note: %s", why);
		return;
	}
	if (text == NULL || text[0] == '\0') {
		reply_err(c, "note: needs text=\"...\"");
		return;
	}
	if (t->session_id <= 0) {
		reply_err(c, "note: no session; start one with tank session new");
		return;
	}
	if (strlen(text) >= DB_TEXT_NOTE) {
		reply_err(c, "note: text longer than %d characters", DB_TEXT_NOTE - 1);
		return;
	}
	if (daq_pipe_event(t->pipe, daq_pipe_active(t->pipe), -1, "note", text, &e) != 0) {
		reply_err(c, "note: %s", e.msg);
		return;
	}
	reply(c, "ok");
}

static void
handle_line(struct tankd *t, struct client *c, const char *line)
{
	struct daq_msg *m;
	struct daq_reply out;
	char why[300];

	if ((m = malloc(sizeof *m)) == NULL) {
		reply_err(c, "out of memory");
		return;
	}
	if (daq_proto_parse(line, m, why, sizeof why) != 0) {
		log_warnx("control: bad message from uid %lu: %s", (unsigned long)c->uid, why);
		reply_err(c, "bad message: %s", why);
		goto out;
	}
	if (strcmp(m->verb, "hello") == 0) {
		daq_reply_init(&out);
		daq_reply_addf(&out, "proto", "%d", DAQ_PROTO_VERSION);
		daq_reply_add(&out, "tankd", TOWTANK_VERSION);
		reply_send(c, &out, "hello");
	} else if (strcmp(m->verb, "status") == 0 && m->sub[0] == '\0')
		cmd_status(t, c);
	else if (strcmp(m->verb, "session") == 0 && strcmp(m->sub, "new") == 0)
		cmd_session_new(t, c, m);
	else if (strcmp(m->verb, "run") == 0 && strcmp(m->sub, "start") == 0)
		cmd_run_start(t, c, m);
	else if (strcmp(m->verb, "run") == 0 && strcmp(m->sub, "stop") == 0)
		cmd_run_stop(t, c, m);
	else if (strcmp(m->verb, "run") == 0 && strcmp(m->sub, "wait") == 0)
		cmd_run_wait(t, c, m);
	else if (strcmp(m->verb, "note") == 0 && m->sub[0] == '\0')
		cmd_note(t, c, m);
	else {
		log_warnx("control: unknown command '%s%s%s' from uid %lu", m->verb,
		    m->sub[0] ? " " : "", m->sub, (unsigned long)c->uid);
		reply_err(c, "unknown command '%s%s%s' (hello, status, session new, run start, "
		    "run stop, run wait, note)", m->verb, m->sub[0] ? " " : "", m->sub);
	}
out:
	free(m);
}

/*
 * Answer the whole lines a client has sent, in order, until one waits for
 * the writer (session new, run start/stop/wait): the lines after it are
 * answered when its reply has gone (tankd_main's loop calls this again
 * after the completions).  Before, they were read only with the next
 * input, so a client that sent 'session new' and 'status' in one write
 * (a script through socat) never got the second reply, and one that then
 * shut its side lost both.
 */
static void
client_lines(struct tankd *t, struct client *c)
{
	char *nl;

	while (c->fd >= 0 && !c->wait_req && !c->wait_run_end &&
	    (nl = memchr(c->in, '\n', c->n)) != NULL) {
		size_t used = (size_t)(nl - c->in) + 1;
		*nl = '\0';
		if (nl > c->in && nl[-1] == '\r')
			nl[-1] = '\0';
		if (memchr(c->in, '\0', (size_t)(nl - c->in)) != NULL)
			reply_err(c, "bad message: NUL byte in message");
		else
			handle_line(t, c, c->in);
		if (c->fd < 0)
			return;
		memmove(c->in, c->in + used, c->n - used);
		c->n -= used;
		c->in[c->n] = '\0';
	}
	/* a whole line left here waits behind a request */
	if (c->fd < 0 || memchr(c->in, '\n', c->n) != NULL)
		return;
	/* full with no line end: a longer line */
	if (c->n >= sizeof c->in - 1) {
		log_warnx("control: message longer than %d bytes from uid %lu; connection closed",
		    DAQ_PROTO_MAX_LINE - 1, (unsigned long)c->uid);
		reply_err(c, "bad message: longer than %d bytes", DAQ_PROTO_MAX_LINE - 1);
		client_close(c);
		return;
	}
	/* a line cut short by the end of input is no request */
	if (c->eof && !c->wait_req && !c->wait_run_end)
		client_close(c);
}

static void
client_input(struct tankd *t, struct client *c, short revents)
{
	size_t room = sizeof c->in - 1 - c->n;
	ssize_t r;

	/*
	 * Gone altogether while a request waits (POLLHUP comes though the fd
	 * is not polled for input then): nobody can read the replies; what it
	 * asked stands.  Closed, as before, rather than kept to the run's end.
	 */
	if ((revents & (POLLHUP | POLLERR)) && (c->wait_req || c->wait_run_end)) {
		client_close(c);
		return;
	}
	/* full of whole lines behind a request: read on once they are answered */
	if (c->eof || room == 0)
		return;
	r = read(c->fd, c->in + c->n, room);
	if (r < 0 && errno != EAGAIN && errno != EINTR) {
		client_close(c);
		return;
	}
	if (r < 0)
		return;
	if (r == 0)
		c->eof = 1;
	c->n += (size_t)r;
	c->in[c->n] = '\0';
	client_lines(t, c);
}

/* ---- completions ---- */

static struct client *
waiting_client(struct tankd *t, uint32_t req)
{
	int i;

	for (i = 0; i < MAX_CLIENTS; i++)
		if (t->cl[i].fd >= 0 && t->cl[i].wait_req == req && req != 0)
			return &t->cl[i];
	return NULL;
}

static void
set_zero_chain(struct tankd *t, int has_zero, const double *zero_volts)
{
	int i;

	for (i = 0; i < t->cfg->nch; i++) {
		int z = has_zero && daq_channel_zeroed(&t->cfg->ch[i]) && !isnan(zero_volts[i]);
		calib_chain_init(&t->chain[i], &t->conv[i], t->cal[i], z, z ? zero_volts[i] : 0.0);
	}
}

/* The run tank status calls the last and run_reply answers for: d's, a stored close. */
static void
run_last_set(struct tankd *t, const struct daq_done *d)
{
	t->last_run_id = d->run_id;
	snprintf(t->last_status, sizeof t->last_status, "%s", d->status);
	snprintf(t->last_kind, sizeof t->last_kind, "%s", d->run_kind);
	t->last_scans = d->scans;
	t->last_lost = d->lost;
}

/*
 * Keep run id's end as "run wait" said it: in its own entry if it has one
 * (a failed close stored later), else in the oldest's place.
 */
static void
closed_keep(struct tankd *t, int64_t id, const char *line)
{
	struct closed_run *k = NULL;
	size_t n;
	int i;

	for (i = 0; i < t->nclosed && k == NULL; i++)
		if (t->closed[i].run_id == id)
			k = &t->closed[i];
	if (k == NULL) {
		k = &t->closed[t->closed_next];
		t->closed_next = (t->closed_next + 1) % CLOSED_KEPT;
		if (t->nclosed < CLOSED_KEPT)
			t->nclosed++;
	}
	k->run_id = id;
	/* a run's end is a short line (an error's text is cut at 900) */
	n = strnlen(line, sizeof k->line - 1);
	memcpy(k->line, line, n);
	k->line[n] = '\0';
}

static void
handle_done(struct tankd *t, const struct daq_done *d)
{
	struct client *c = waiting_client(t, d->req);
	struct daq_reply r;
	int64_t closed_id;
	int i;

	switch (d->kind) {
	case DAQ_DONE_SESSION:
		if (t->sessions_pending > 0)
			t->sessions_pending--;
		if (d->ok) {
			t->session_id = d->session_id;
			t->seq_next = 1;
			t->have_close = 0;
			set_zero_chain(t, 0, NULL);
			log_info("session %lld started", (long long)d->session_id);
		}
		if (c) {
			if (d->ok) {
				daq_reply_init(&r);
				daq_reply_addf(&r, "session", "%lld", (long long)d->session_id);
			} else
				daq_reply_err(&r, "session new: %.900s", d->msg);
			reply_send(c, &r, "session new");
		}
		break;
	case DAQ_DONE_RUN_OPEN:
		if (d->ok) {
			t->run_id = d->run_id;
			t->run_seq = d->seq;
			if (d->session_id > 0)
				t->session_id = d->session_id;
			if (t->cfg->source == DAQ_SRC_SIM && d->seq != t->open_seq)
				log_warnx("run %lld is number %d of its session; the sim gave it the "
				    "noise of number %d", (long long)d->run_id, d->seq, t->open_seq);
			t->seq_next = d->seq + 1;
			if (d->run_id > t->top_run_id)
				t->top_run_id = d->run_id;
			log_info("run %lld (seq %d, %s) started", (long long)d->run_id, d->seq,
			    d->run_kind);
		} else {
			log_warnx("run could not be opened: %s", d->msg);
			/* its number is free again (nothing of it was stored) */
			t->seq_next = t->open_seq;
			daq_pipe_run_abandon(t->pipe, d->req);
			t->run_id = 0;
		}
		t->open_req = 0;
		if (c) {
			if (d->ok) {
				daq_reply_init(&r);
				daq_reply_addf(&r, "run", "%lld", (long long)d->run_id);
				daq_reply_addf(&r, "seq", "%d", d->seq);
				daq_reply_addf(&r, "session", "%lld", (long long)d->session_id);
				daq_reply_add(&r, "kind", d->run_kind);
				daq_reply_addf(&r, "duration_s", "%.6g", t->run_duration_s);
			} else
				daq_reply_err(&r, "run start: %.900s", d->msg);
			reply_send(c, &r, "run start");
		}
		if (!d->ok)
			for (i = 0; i < MAX_CLIENTS; i++)
				if (t->cl[i].fd >= 0 && t->cl[i].wait_run_end &&
				    t->cl[i].wait_run_id == 0) {
					reply(&t->cl[i], "err run wait: the run could not be opened");
					t->cl[i].wait_run_end = 0;
				}
		break;
	case DAQ_DONE_RUN_CLOSE:
		if (d->retried) {
			/*
			 * A close that failed (kept, see pipeline.c) stored since:
			 * no request waits and no run is touched (the one opening
			 * now, if any, is another), but its end replaces the
			 * failure "run wait" and "tank status" were left with.
			 */
			run_last_set(t, d);
			run_reply(t, &r);
			closed_keep(t, d->run_id, r.line);
			break;
		}
		/* a close that failed names no run: it is the one being recorded */
		closed_id = d->ok ? d->run_id : t->run_id;
		t->close_req = 0;
		t->run_id = 0;
		if (d->ok) {
			run_last_set(t, d);
			if (d->has_zero)
				set_zero_chain(t, 1, d->zero_volts);
			log_info("run %lld closed: %s, %lld scan%s, %lld lost", (long long)d->run_id,
			    d->status, (long long)d->scans, util_plural_s((long long)d->scans),
			    (long long)d->lost);
			run_reply(t, &r);
		} else {
			log_warnx("run could not be closed: %s", d->msg);
			daq_reply_err(&r, "run: %.900s", d->msg);
			/* tank status's last run is this one, not the one before it */
			if (closed_id > 0) {
				t->last_run_id = closed_id;
				snprintf(t->last_status, sizeof t->last_status, "not_closed");
			}
		}
		if (c)
			reply(c, r.line);
		if (closed_id > 0)
			closed_keep(t, closed_id, r.line);
		for (i = 0; i < MAX_CLIENTS; i++)
			if (t->cl[i].fd >= 0 && t->cl[i].wait_run_end &&
			    (t->cl[i].wait_run_id == 0 || t->cl[i].wait_run_id == closed_id)) {
				t->cl[i].wait_run_end = 0;
				t->cl[i].wait_run_id = 0;
				reply(&t->cl[i], r.line);
			}
		break;
	case DAQ_DONE_EVENT:
		break;
	}
	if (c)
		c->wait_req = 0;
}

/* ---- the source ---- */

static void
source_restart(struct tankd *t, const char *why)
{
	struct util_err e;
	char d[300];

	daq_source_stop(t->src);
	if (daq_source_start(t->src, &e) != 0) {
		snprintf(d, sizeof d, "restart after %.40s failed: %.200s", why, e.msg);
		t->src_started = 0;
	} else {
		snprintf(d, sizeof d, "source restarted after %s", why);
		t->src_started = 1;
	}
	log_warnx("%s", d);
	daq_pipe_event(t->pipe, 0, -1, "restart", d, NULL);
	t->last_data_mono = util_mono_s();
}

/*
 * A run closed at stream position at (scans since start-up): the next
 * run's calm-water wait (runs.wait_s) counts from there.
 */
static void
stream_closed(struct tankd *t, int64_t at)
{
	t->last_close_stream = at;
	t->held_at_close_s = t->held_s;
	t->have_close = 1;
}

/*
 * Close the active run (if any) with status because the stream broke
 * (board overrun, silence, read error): 0 when closed or none was active.
 * The pipeline keeps the close's slot and memory for it, so this does not
 * fail; were it to, the command is left stopped rather than restarted,
 * since the new command's scans would join the old run as if they
 * followed it (run stop retries the close, run start then resumes).
 */
static int
run_close_broken(struct tankd *t, const char *status)
{
	struct util_err e;

	if (!daq_pipe_active(t->pipe))
		return 0;
	if (daq_pipe_run_close(t->pipe, status, &t->close_req, &e) != 0) {
		log_warnx("the run could not be closed (%s): the acquisition command stays stopped "
		    "until run stop closes it", e.msg);
		daq_source_stop(t->src);
		t->src_started = 0;
		return -1;
	}
	stream_closed(t, t->stream_scans);
	return 0;
}

/*
 * daq.on_overrun = stop: leave the command stopped, tankd idle and
 * answering, until the next run start (source_resume).  The event goes
 * with the run the overrun closed (queued before the close), so the run's
 * own events say why nothing followed it.
 */
static void
source_hold(struct tankd *t)
{
	const char *d = "acquisition command stopped by configuration (daq.on_overrun = stop) "
	    "after the board overrun; tankd is idle until the next run start";

	daq_source_stop(t->src);
	t->src_started = 0;
	t->held_since_mono = util_mono_s();
	log_warnx("%s", d);
	daq_pipe_event(t->pipe, 1, -1, "stop", d, NULL);
}

static int
source_resume(struct tankd *t, struct util_err *err)
{
	double now = util_mono_s();
	char d[300];

	if (daq_source_start(t->src, err) != 0) {
		log_warnx("run start: the acquisition command cannot be started: %s", err->msg);
		return -1;
	}
	if (t->held_since_mono > 0.0) {
		t->held_s += now - t->held_since_mono;
		snprintf(d, sizeof d, "acquisition command started for the next run, %.3f s after "
		    "it was stopped (daq.on_overrun = stop)", now - t->held_since_mono);
		t->held_since_mono = 0.0;
	} else
		snprintf(d, sizeof d, "acquisition command started for the next run (it was "
		    "stopped after a failed restart)");
	t->src_started = 1;
	t->silent = 0;
	t->last_data_mono = now;
	log_info("%s", d);
	daq_pipe_event(t->pipe, 0, -1, "start", d, NULL);
	return 0;
}

static void
source_work(struct tankd *t)
{
	struct daq_action a;
	struct util_err e;
	int64_t first;
	long n;
	int flags, k;
	uint32_t creq;

	for (k = 0; k < READS_PER_LOOP && t->src_started; k++) {
		size_t want = t->read_scans;
		flags = 0;
		/* a replay waits for the writer instead of overrunning it */
		if (t->cfg->source == DAQ_SRC_REPLAY && (want = daq_pipe_room(t->pipe)) > READ_SCANS)
			want = READ_SCANS;
		if (want == 0)
			break;
		n = daq_source_read(t->src, t->buf, want, &first, &flags, &e);
		if (n < 0) {
			log_warnx("source: %s", e.msg);
			if (run_close_broken(t, DB_RUN_ABORTED) == 0)
				source_restart(t, "a read error");
			return;
		}
		if (n > 0) {
			int was = daq_pipe_active(t->pipe);
			size_t took;
			creq = 0;
			t->last_data_mono = util_mono_s();
			if (t->silent) {
				t->silent = 0;
				daq_pipe_event(t->pipe, 0, -1, "silence", "data flow again", NULL);
			}
			took = daq_pipe_scans(t->pipe, t->buf, (size_t)n, first, &creq);
			if (creq)
				t->close_req = creq;
			/* a max_scans close falls inside the read: the wait counts from its end */
			if (creq || (was && !daq_pipe_active(t->pipe)))
				stream_closed(t, t->stream_scans + (int64_t)took);
			t->stream_scans += n;
		}
		if (flags & DAQ_READ_ACTION) {
			/* a replay's action waits for a free slot too (the source keeps it) */
			while (t->src->ops->action && (t->cfg->source != DAQ_SRC_REPLAY ||
			    daq_pipe_room(t->pipe) > 0) && t->src->ops->action(t->src, &a) == 1) {
				uint32_t req = 0;
				int was = daq_pipe_active(t->pipe);
				if (a.kind == DAQ_ACT_SESSION && daq_pipe_active(t->pipe))
					continue;
				if (daq_replay_apply(t->pipe, &a, &req, &e) != 0)
					log_warnx("replay: %s", e.msg);
				else if (a.kind == DAQ_ACT_RUN_OPEN)
					t->open_req = req;
				else if (a.kind == DAQ_ACT_RUN_CLOSE && was) {
					t->close_req = req;
					stream_closed(t, t->stream_scans);
				}
				if (a.kind == DAQ_ACT_RUN_OPEN) {
					snprintf(t->run_kind, sizeof t->run_kind, "%s", a.run.kind);
					t->run_duration_s = 0;
				}
			}
		}
		if (flags & DAQ_READ_OVERRUN) {
			char d[200];
			snprintf(d, sizeof d, "board buffer overrun: the acquisition command stopped");
			log_warnx("%s", d);
			daq_pipe_event(t->pipe, 1, -1, "overrun", d, NULL);
			/*
			 * The run ends here under either policy: the kernel does not
			 * say how many scans it dropped, so the new command's scans
			 * could not be placed on the run's time axis.
			 */
			if (t->cfg->on_overrun == DAQ_OVERRUN_STOP)
				source_hold(t);
			if (run_close_broken(t, DB_RUN_OVERRUN) == 0 &&
			    t->cfg->on_overrun == DAQ_OVERRUN_RESTART)
				source_restart(t, "an overrun");
			return;
		}
		if (flags & DAQ_READ_STOPPED) {
			if (t->cfg->source == DAQ_SRC_REPLAY) {
				if (!t->replay_done)
					log_info("replay finished");
				t->replay_done = 1;
				t->src_started = 0;
			} else {
				if (run_close_broken(t, DB_RUN_ABORTED) == 0)
					source_restart(t, "the stream stopped");
			}
			return;
		}
		if ((size_t)n < want && !(flags & DAQ_READ_ACTION))
			break;
	}
}

static void
check_silence(struct tankd *t)
{
	double now = util_mono_s();
	char d[200];

	/*
	 * Only a board can fall silent: the sim always delivers, and a replay
	 * is quiet between runs on purpose.
	 */
	if (!t->src_started || t->silent || t->cfg->source != DAQ_SRC_COMEDI)
		return;
	if (now - t->last_data_mono < t->cfg->silence_timeout_s)
		return;
	t->silent = 1;
	snprintf(d, sizeof d, "no data from the source for %.3g s", now - t->last_data_mono);
	log_warnx("%s", d);
	daq_pipe_event(t->pipe, 1, -1, "silence", d, NULL);
	if (run_close_broken(t, DB_RUN_ABORTED) == 0 && t->cfg->source == DAQ_SRC_COMEDI)
		source_restart(t, "silence");
}

/* ---- start-up and the loop ---- */

static int
open_socket(struct tankd *t, struct util_err *err)
{
	const struct daq_config *cfg = t->cfg;
	struct sockaddr_un sa;
	struct stat sb;
	struct group *gr;
	mode_t old;
	int fd, probe;

	t->sock_gid = getegid();
	if (cfg->socket_group[0]) {
		if ((gr = getgrnam(cfg->socket_group)) == NULL)
			return util_err_set(err, cfg->path, cfg->socket_group_line, "control.group",
			    "no group '%s'", cfg->socket_group);
		t->sock_gid = gr->gr_gid;
	}
	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	snprintf(sa.sun_path, sizeof sa.sun_path, "%.107s", cfg->socket);
	if (lstat(cfg->socket, &sb) == 0) {
		if (!S_ISSOCK(sb.st_mode))
			return util_err_set(err, cfg->path, 0, "control.socket",
			    "%s exists and is not a socket", cfg->socket);
		/* a live tankd answers; a stale socket of a crashed one does not */
		if ((probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0)) >= 0) {
			int live = connect(probe, (struct sockaddr *)&sa, sizeof sa) == 0;
			close(probe);
			if (live)
				return util_err_set(err, cfg->path, 0, "control.socket",
				    "another tankd is listening on %s", cfg->socket);
		}
		unlink(cfg->socket);
	}
	if ((fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0)) < 0)
		return util_err_set(err, NULL, 0, NULL, "socket: %s", strerror(errno));
	old = umask(0177);
	if (bind(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
		umask(old);
		util_err_set(err, cfg->path, 0, "control.socket", "bind %s: %s", cfg->socket,
		    strerror(errno));
		close(fd);
		return -1;
	}
	umask(old);
	if (chmod(cfg->socket, cfg->socket_mode) != 0 ||
	    (cfg->socket_group[0] && chown(cfg->socket, (uid_t)-1, t->sock_gid) != 0) ||
	    listen(fd, 8) != 0) {
		util_err_set(err, cfg->path, 0, "control.socket", "%s: %s", cfg->socket,
		    strerror(errno));
		close(fd);
		unlink(cfg->socket);
		return -1;
	}
	t->lsock = fd;
	return 0;
}

/* The word for tankd_main's waiting parent (see tankd_run), said once. */
static void
ready_say(int *fd, const char *msg)
{
	size_t n = strlen(msg);
	ssize_t r;

	if (*fd < 0)
		return;
	while (n > 0) {
		r = write(*fd, msg, n);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		msg += r;
		n -= (size_t)r;
	}
	close(*fd);
	*fd = -1;
}

int
tankd_run(const struct daq_config *cfg, int ready_fd)
{
	struct tankd *t;
	struct pollfd pfd[4 + MAX_CLIENTS];
	int cidx[4 + MAX_CLIENTS];
	struct daq_pipe_opts po;
	struct sigaction sa;
	struct util_err e;
	struct daq_done d;
	int sp[2] = { -1, -1 }, rc = 1, i, np, timeout;
	char buf[64], ebuf[UTIL_ERR_STR_LEN];
	long released_kb;

	if ((t = calloc(1, sizeof *t)) == NULL)
		fatalx("out of memory");
	t->cfg = cfg;
	t->lsock = -1;
	for (i = 0; i < MAX_CLIENTS; i++)
		t->cl[i].fd = -1;
	util_err_clear(&e);
	if (load_calibs(cfg, t->cal, &e) != 0)
		goto fail;
	if (daq_source_open(cfg, &t->src, &e) != 0)
		goto fail;
	for (i = 0; i < cfg->nch && i < t->src->info.nchan; i++)
		if (calib_conv_parse(&t->conv[i], t->src->info.ch[i].converter,
		    t->src->info.ch[i].range_min, t->src->info.ch[i].range_max,
		    t->src->info.ch[i].maxdata, &e) != 0)
			goto fail;
	set_zero_chain(t, 0, NULL);
	t->read_scans = cfg->source == DAQ_SRC_REPLAY ? READ_SCANS : READ_LIVE_SCANS;
	if ((t->buf = malloc(t->read_scans * (size_t)t->src->info.nchan * sizeof *t->buf)) == NULL) {
		util_err_set(&e, NULL, 0, NULL, "out of memory");
		goto fail;
	}
	memset(&po, 0, sizeof po);
	po.db_path = cfg->database;
	po.nchan = t->src->info.nchan;
	po.scan_period_ns = t->src->info.scan_period_ns;
	po.commit_interval_s = cfg->commit_interval_s;
	po.buffer_s = cfg->buffer_s;
	po.writer_delay_ms = cfg->writer_delay_ms;
	po.session_delay_ms = cfg->session_delay_ms;
	po.mark_interrupted = 1;
	po.sample_bytes = t->src->info.sample_bytes;
	if (cfg->source == DAQ_SRC_REPLAY) {
		po.block_scans = daq_replay_block_scans(t->src);
		po.paced = 1;
	}
	if (daq_pipe_open(&po, &t->pipe, &e) != 0)
		goto fail;
	t->session_id = daq_pipe_last_session(t->pipe);
	t->seq_next = daq_pipe_last_seq(t->pipe) + 1;
	/*
	 * The ids a tankd before this one handed out: "run wait run=ID" for
	 * one of them said "tankd has not started it (the last run it started
	 * is 0)" where the run is in the database (tank runs shows its end).
	 */
	t->top_run_id = daq_pipe_last_run(t->pipe);
	if (open_socket(t, &e) != 0)
		goto fail;

	if (pipe(sp) != 0 || fcntl(sp[0], F_SETFL, O_NONBLOCK) || fcntl(sp[1], F_SETFL, O_NONBLOCK)) {
		util_err_set(&e, NULL, 0, NULL, "pipe: %s", strerror(errno));
		goto fail;
	}
	sig_w = sp[1];
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = 0;	/* no SA_RESTART: a blocked call returns to the loop */
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	signal(SIGPIPE, SIG_IGN);

	{
		struct daq_pipe_stats st;
		char msg[300];
		daq_pipe_stats(t->pipe, &st);
		snprintf(msg, sizeof msg, "tankd %s started: source %s, %.6g Hz, %d channel%s%s",
		    TOWTANK_VERSION, t->src->info.name, 1.0 / period_s(t), t->src->info.nchan,
		    util_plural_s(t->src->info.nchan),
		    st.interrupted_at_open ? "; runs open at the last stop marked interrupted" : "");
		if (t->session_id > 0)
			daq_pipe_event(t->pipe, 0, -1, "restart", msg, NULL);
		log_info("%s; database %s; control %s", msg, cfg->database, cfg->socket);
	}
	if (daq_source_start(t->src, &e) != 0)
		goto fail;
	t->src_started = 1;
	t->last_data_mono = t->rate_t0 = util_mono_s();
	ready_say(&ready_fd, "ok\n");
	/*
	 * Start-up is over: the pages only it used (relocations, IFUNC
	 * resolvers, the parsers, SQLite's schema checks) leave the resident
	 * set before the ring fills, so VmHWM is the acquisition's own (about
	 * 0.6 MB less at 16 x 50 kHz: section daq of README.md).
	 */
	if ((released_kb = daq_pages_release()) < 0)
		log_debug("start-up pages kept: /proc/self/smaps: %s", strerror(errno));
	else
		log_debug("start-up pages released: %ld kB", released_kb);

	while (!got_term) {
		if (got_hup) {
			got_hup = 0;
			log_reopen();
			log_info("SIGHUP: logs reopened");
		}
		np = 0;
		pfd[np].fd = sp[0];
		pfd[np].events = POLLIN;
		cidx[np++] = -1;
		pfd[np].fd = t->lsock;
		pfd[np].events = POLLIN;
		cidx[np++] = -1;
		pfd[np].fd = daq_pipe_done_fd(t->pipe);
		pfd[np].events = POLLIN;
		cidx[np++] = -1;
		if (t->src_started && t->src->ops->poll_fd(t->src) >= 0) {
			pfd[np].fd = t->src->ops->poll_fd(t->src);
			pfd[np].events = POLLIN;
			cidx[np++] = -1;
		}
		for (i = 0; i < MAX_CLIENTS; i++) {
			if (t->cl[i].fd < 0)
				continue;
			if (t->cl[i].eof)
				continue;
			pfd[np].fd = t->cl[i].fd;
			pfd[np].events = (t->cl[i].wait_req || t->cl[i].wait_run_end) ? 0 : POLLIN;
			cidx[np++] = i;
		}
		timeout = t->src_started ? t->src->ops->poll_ms(t->src) : 200;
		if (timeout < 1 || timeout > 200)
			timeout = 200;
		if (poll(pfd, (nfds_t)np, timeout) < 0 && errno != EINTR)
			fatal("poll");
		while (read(sp[0], buf, sizeof buf) > 0)
			;
		if (got_term)
			break;
		source_work(t);
		while (daq_pipe_done_next(t->pipe, &d) == 1)
			handle_done(t, &d);
		/* the lines clients sent behind a request just answered */
		for (i = 0; i < MAX_CLIENTS; i++)
			if (t->cl[i].fd >= 0 && !t->cl[i].wait_req && !t->cl[i].wait_run_end)
				client_lines(t, &t->cl[i]);
		if (pfd[1].revents & POLLIN)
			accept_client(t);
		for (i = 0; i < np; i++) {
			if (cidx[i] < 0 || t->cl[cidx[i]].fd != pfd[i].fd)
				continue;
			if (pfd[i].revents & (POLLIN | POLLHUP | POLLERR))
				client_input(t, &t->cl[cidx[i]], pfd[i].revents);
		}
		check_silence(t);
		{
			double now = util_mono_s();
			/*
			 * Scans per second of stream time, the rate_hz it is set
			 * beside: the sim at time_scale 100 releases 100 stream
			 * seconds a wall second, and scans per wall second said
			 * 20000 Hz for its 200 Hz.
			 */
			if (now - t->rate_t0 >= 1.0) {
				t->achieved_hz = (double)(t->stream_scans - t->rate_n0) /
				    ((now - t->rate_t0) * t->src->info.time_scale);
				t->rate_t0 = now;
				t->rate_n0 = t->stream_scans;
			}
		}
	}
	log_info("stopping (signal): flushing the buffer");
	if (daq_pipe_active(t->pipe))
		daq_pipe_event(t->pipe, 1, -1, "stop", "tankd stopped by a signal during the run",
		    NULL);
	rc = 0;
	goto out;
fail:
	log_warnx("%s", util_err_str(&e, ebuf, sizeof ebuf));
	if (ready_fd >= 0) {
		char msg[sizeof ebuf + 1];

		snprintf(msg, sizeof msg, "%s\n", ebuf);
		ready_say(&ready_fd, msg);
	}
out:
	if (t->src && t->src_started)
		daq_source_stop(t->src);
	if (t->pipe)
		daq_pipe_close(t->pipe, DB_RUN_ABORTED);
	daq_source_close(t->src);
	for (i = 0; i < MAX_CLIENTS; i++)
		if (t->cl[i].fd >= 0)
			client_close(&t->cl[i]);
	if (t->lsock >= 0) {
		close(t->lsock);
		unlink(cfg->socket);
	}
	for (i = 0; i < cfg->nch; i++)
		calib_free(t->cal[i]);
	sig_w = -1;
	if (sp[0] >= 0) {
		close(sp[0]);
		close(sp[1]);
	}
	free(t->buf);
	free(t);
	if (rc == 0)
		log_info("stopped");
	return rc;
}
