/*
 * cmd_daq.c - the `tank` commands of acquisition: live control of tankd
 * over its socket (session, run, note, status, plan, monitor) and the
 * commands that work on a database file with no daemon (runs, export,
 * replay).
 *
 * The socket is --socket PATH, else $TANK_SOCKET, else the default of
 * tankd.conf.example.  The database is --db FILE, else $TANK_DB, else the
 * default path (cli_db_path).
 *
 * Conversions in export go through calib_chain (calib/calib.h) with the
 * calibration records stored in the database itself, so an exported run
 * reads the same on any machine.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "calib/calib.h"
#include "cli/cli.h"
#include "common/util.h"
#include "daq/carriage.h"
#include "daq/config.h"
#include "daq/pipeline.h"
#include "daq/plan.h"
#include "daq/proto.h"
#include "daq/source.h"
#include "daq/status.h"
#include "db/db.h"
#include "model/predict.h"

#define TANK_DEFAULT_SOCKET "/run/towtank/tankd.sock"
/* tank replay's buffer holds at least this many bytes of counts (see cmd_replay) */
#define REPLAY_BUFFER_BYTES (4.0 * 1024 * 1024)

/* ---- talking to tankd ---- */

struct conn {
	int fd;
	const char *path;	/* the socket, to ask tankd's status on another connection */
	struct daq_rx rx;
};

/* conn_call's timeout_ms: wait for ever ("run wait") */
#define WAIT_FOREVER (-1)
/*
 * conn_call's timeout_ms: a request tankd answers once its writer has
 * stored it (run start's opening, run stop's close, session new's
 * session), which waits behind whatever the writer is storing: past the
 * reply timeout, as long as tankd says opening or closing (or, idle, that
 * sessions are pending: a session new behind no run).  Run stop and
 * session new gave up after it (a 3 s close with a 1 s timeout: "no reply
 * from tankd", exit 1) while tankd closed the run or made the session, and
 * session new's --vehicle text was not stored.
 */
#define WAIT_WRITER (-2)

/*
 * How long tank waits for a reply: 30 s, or $TANK_REPLY_TIMEOUT_S (tests
 * stand in a disk slower than 30 s with a shorter time; 0.1 to 3600).  A
 * value outside that is said once (it fell back to 30 s silently, so a
 * test's mistyped 0.05 waited 30 s with nothing to tell why).
 */
static int
reply_timeout_ms(void)
{
	static int said;
	const char *env = getenv("TANK_REPLY_TIMEOUT_S");
	double s;

	if (env == NULL || env[0] == '\0')
		return 30000;
	if (util_parse_double(env, &s) == 0 && s >= 0.1 && s <= 3600.0)
		return (int)(s * 1000.0);
	if (!said)
		fprintf(stderr, "tank: TANK_REPLY_TIMEOUT_S=%s is not a number of "
		    "seconds from 0.1 to 3600; waiting 30 s\n", env);
	said = 1;
	return 30000;
}

static const char *
socket_path(const char *opt)
{
	const char *env;

	if (opt && opt[0])
		return opt;
	if ((env = getenv("TANK_SOCKET")) != NULL && env[0])
		return env;
	return TANK_DEFAULT_SOCKET;
}

static int
conn_open(struct conn *c, const char *path)
{
	struct sockaddr_un sa;

	memset(c, 0, sizeof *c);
	c->path = path;
	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	if (strlen(path) >= sizeof sa.sun_path) {
		fprintf(stderr, "tank: socket path too long: %s\n", path);
		return -1;
	}
	memcpy(sa.sun_path, path, strlen(path) + 1);
	if ((c->fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0)) < 0 ||
	    connect(c->fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
		fprintf(stderr, "tank: cannot reach tankd at %s: %s (is tankd running? "
		    "--socket or $TANK_SOCKET name another socket)\n", path, strerror(errno));
		if (c->fd >= 0)
			close(c->fd);
		c->fd = -1;
		return -1;
	}
	return 0;
}

static void
conn_close(struct conn *c)
{
	if (c->fd >= 0)
		close(c->fd);
	c->fd = -1;
}

static int conn_call(struct conn *c, const char *req, struct daq_msg *m, int timeout_ms,
    const char *what);

/* Bytes (a reply, or the hang-up) are waiting on c, to be read without blocking. */
static int
reply_waiting(const struct conn *c)
{
	struct pollfd pfd = { .fd = c->fd, .events = POLLIN };

	return poll(&pfd, 1, 0) > 0;
}

/*
 * No reply to run start (run stop, session new) in reply_timeout_ms:
 * tankd replies once its writer has stored the run's opening (the close,
 * the session), which a slow disk (the close of the run before still
 * being written) can hold past any fixed time, and tank said "no reply
 * from tankd" while tankd went on opening the run.  Ask
 * tankd on another connection: 1 when it is still at it (state opening,
 * or closing: a run that ended before its opening was stored), said once
 * (*told), so the caller waits on; -1 when it is not, or does not answer
 * status either, with what is known said.  2, said nothing, when the
 * reply is there after all: tankd answers on one thread, so a reply it
 * sent before it read the status request is in c's socket once status is
 * answered, and the run it opened was left recording behind a "no reply"
 * (the timeout passing as tankd sent it).
 */
static int
open_still_pending(const struct conn *c, const char *what, double waited_s, int *told)
{
	struct conn s;
	struct daq_msg *m;
	const char *state, *pending;
	int rc = -1;

	if ((m = malloc(sizeof *m)) == NULL) {
		fprintf(stderr, "tank: %s: no reply from tankd in %.3g s (out of memory)\n", what,
		    waited_s);
		return -1;
	}
	if (conn_open(&s, c->path) != 0 || conn_call(&s, "status", m, reply_timeout_ms(),
	    "status") != 0) {
		if (reply_waiting(c)) {
			rc = 2;
			goto out;
		}
		fprintf(stderr, "tank: %s: no reply from tankd in %.3g s, nor to status: the run "
		    "may be open or not (tank status, tank runs)\n", what, waited_s);
		goto out;
	}
	state = daq_proto_show(m, "state");
	/*
	 * A session new behind no run leaves tankd idle while its writer
	 * stores the session: only sessions_pending says so (older tankd:
	 * absent, and tank gives up as before).
	 */
	pending = daq_proto_get(m, "sessions_pending");
	if (reply_waiting(c))
		rc = 2;
	else if (strcmp(state, "opening") == 0 || strcmp(state, "closing") == 0 ||
	    (pending != NULL && strcmp(pending, "0") != 0)) {
		if (!*told)
			fprintf(stderr, "tank: %s: no reply in %.3g s, but tankd took the request and "
			    "its writer is still storing (state %s%s%s: a slow disk?); waiting for it\n",
			    what, waited_s, state, pending ? ", sessions pending " : "",
			    pending ? pending : "");
		*told = 1;
		rc = 1;
	} else
		fprintf(stderr, "tank: %s: no reply from tankd in %.3g s; tankd says state %s "
		    "(run %s): see tank status\n", what, waited_s, state, daq_proto_show(m, "run"));
out:
	conn_close(&s);
	free(m);
	return rc;
}

/*
 * Send one request and read the reply line into m.  Returns 0 for "ok",
 * 1 for "err" (message printed with the prefix when say_err, else left to
 * the caller in m->rest), -1 when the connection failed.  timeout_ms
 * WAIT_FOREVER waits for ever ("run wait"), WAIT_WRITER as long as tankd
 * says its writer is storing (opening, closing).
 */
static int
conn_call_say(struct conn *c, const char *req, struct daq_msg *m, int timeout_ms,
    const char *what, int say_err)
{
	char line[DAQ_PROTO_MAX_LINE + 2], why[300];
	size_t len = strlen(req);
	struct pollfd pfd;
	ssize_t r;
	double waited_s = 0.0;
	int got, told = 0, ms = timeout_ms == WAIT_WRITER ? reply_timeout_ms() : timeout_ms;

	snprintf(line, sizeof line, "%s\n", req);
	if (send(c->fd, line, len + 1, MSG_NOSIGNAL) != (ssize_t)(len + 1)) {
		fprintf(stderr, "tank: %s: lost the connection to tankd: %s\n", what, strerror(errno));
		return -1;
	}
	while ((got = daq_rx_take(&c->rx, m, why, sizeof why)) == 0) {
		pfd.fd = c->fd;
		pfd.events = POLLIN;
		if ((got = poll(&pfd, 1, ms)) < 0 && errno == EINTR)
			continue;
		if (got <= 0) {
			waited_s += ms / 1000.0;
			if (timeout_ms == WAIT_WRITER) {
				if (open_still_pending(c, what, waited_s, &told) >= 1)
					continue;
				return -1;
			}
			fprintf(stderr, "tank: %s: no reply from tankd in %.3g s\n", what, waited_s);
			return -1;
		}
		r = read(c->fd, c->rx.buf + c->rx.n, sizeof c->rx.buf - 1 - c->rx.n);
		if (r < 0 && errno == EINTR)
			continue;
		if (r < 0) {
			fprintf(stderr, "tank: %s: lost the connection to tankd: %s\n", what,
			    strerror(errno));
			return -1;
		}
		if (r == 0) {
			fprintf(stderr, "tank: %s: tankd closed the connection%s\n", what,
			    c->rx.n ? " in the middle of its reply" : " without a reply");
			return -1;
		}
		c->rx.n += (size_t)r;
	}
	if (got < 0) {
		fprintf(stderr, "tank: %s: unreadable reply from tankd: %s\n", what, why);
		return -1;
	}
	if (strcmp(m->verb, "err") == 0) {
		/* tankd's message mostly names the command itself: say it once */
		size_t wl = strlen(what);

		if (!say_err)
			return 1;
		if (strncmp(m->rest, what, wl) == 0 && m->rest[wl] == ':')
			fprintf(stderr, "tank: %s\n", m->rest);
		else
			fprintf(stderr, "tank: %s: %s\n", what, m->rest);
		return 1;
	}
	if (strcmp(m->verb, "ok") != 0) {
		fprintf(stderr, "tank: %s: unexpected reply '%s'\n", what, m->verb);
		return -1;
	}
	return 0;
}

/* conn_call_say printing an "err" reply's message */
static int
conn_call(struct conn *c, const char *req, struct daq_msg *m, int timeout_ms, const char *what)
{
	return conn_call_say(c, req, m, timeout_ms, what, 1);
}

/*
 * tankd refuses a value as "COMMAND: KEY: why" (README, Control protocol).
 * When KEY is one this request sent, the value came from the command line
 * and its refusal is a usage error, as tank's own checks of an option
 * are (exit 2): 'tank session new --water-temp abc' exited 1 where a
 * value tank refuses itself exits 2.  A refusal of anything else (a run
 * being recorded, no session, the writer) is the work failing (1).
 */
static int
refused_value(const char *req, const char *what, const char *rest)
{
	static struct daq_msg rq;
	char key[32], why[200];
	size_t wl = strlen(what), kl;

	if (strncmp(rest, what, wl) != 0 || strncmp(rest + wl, ": ", 2) != 0)
		return 0;
	rest += wl + 2;
	kl = strcspn(rest, ":");
	if (rest[kl] != ':' || kl == 0 || kl >= sizeof key || strcspn(rest, " ") < kl)
		return 0;
	memcpy(key, rest, kl);
	key[kl] = '\0';
	return daq_proto_parse(req, &rq, why, sizeof why) == 0 && daq_proto_get(&rq, key) != NULL;
}

/*
 * One request on a fresh connection; prints nothing on success.  Exit
 * status style: 2 for a value of the request tankd refuses.
 */
static int
call_once(const char *sock, const char *req, struct daq_msg *m, int timeout_ms, const char *what)
{
	struct conn c;
	int rc;

	if (conn_open(&c, socket_path(sock)) != 0)
		return 1;
	rc = conn_call(&c, req, m, timeout_ms, what);
	conn_close(&c);
	if (rc == 1 && strcmp(m->verb, "err") == 0 && refused_value(req, what, m->rest))
		return 2;
	return rc == 0 ? 0 : 1;
}

static int
add_arg(char *req, size_t len, const char *key, const char *val, const char *what,
    const char *given)
{
	int bad = daq_proto_value_check(val);

	/* named as the user gave it (--water-temp, TEXT), not by the protocol's key */
	if (bad != 0) {
		fprintf(stderr, "tank: %s: %s: control character 0x%02x: tankd takes none "
		    "but the tab (a control message is one line)\n", what, given, bad);
		return -1;
	}
	if (daq_proto_add(req, len, key, val) != 0) {
		fprintf(stderr, "tank: %s: %s is too long for a control message\n", what, given);
		return -1;
	}
	return 0;
}

#define OPT_SOCKET 1000

/* ---- session, run, note, status ---- */

int
cmd_session(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "tank", required_argument, NULL, 't' },
		{ "model", required_argument, NULL, 'm' },
		{ "operator", required_argument, NULL, 'o' },
		{ "water", required_argument, NULL, 'w' },
		{ "water-temp", required_argument, NULL, 'T' },
		{ "scale", required_argument, NULL, 's' },
		{ "note", required_argument, NULL, 'n' },
		{ "vehicle", required_argument, NULL, 'V' },
		{ "socket", required_argument, NULL, OPT_SOCKET },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	char req[DAQ_PROTO_MAX_LINE] = "session new";
	const char *sock = NULL, *key, *given, *vpath = NULL;
	char *vtext = NULL, ebuf[UTIL_ERR_STR_LEN];
	struct daq_msg m;
	struct util_err e;
	int ch, rc;

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 't': key = "tank"; given = "--tank"; break;
		case 'm': key = "model"; given = "--model"; break;
		case 'o': key = "operator"; given = "--operator"; break;
		case 'w': key = "water"; given = "--water"; break;
		case 'T': key = "water_temp_c"; given = "--water-temp"; break;
		case 's': key = "scale"; given = "--scale"; break;
		case 'n': key = "note"; given = "--note"; break;
		case OPT_SOCKET: sock = optarg; continue;
		case 'V': vpath = optarg; continue;
		case 'h':
			printf("usage: tank session new [--tank T] [--model M] [--operator O] "
			    "[--water fresh|sea] [--water-temp DEGC] [--scale S] [--note TEXT] "
			    "[--vehicle FILE] [--socket PATH]\n"
			    "  --vehicle stores the vehicle description the session tests (the report "
			    "compares with it)\n");
			return 0;
		default:
			return 2;
		}
		if (add_arg(req, sizeof req, key, optarg, "session new", given) != 0)
			return 2;
	}
	if (optind != argc - 1 || strcmp(argv[optind], "new") != 0) {
		fprintf(stderr, "usage: tank session new [options] (tank session --help)\n");
		return 2;
	}
	util_err_clear(&e);
	if (vpath != NULL) {
		/* refuse a bad vehicle file before anything is started; store what was checked */
		struct vehicle *v = vehicle_load_file(vpath, NULL, 0, &vtext, &e);
		if (v == NULL) {
			fprintf(stderr, "tank session new: --vehicle: %s\n",
			    util_err_str(&e, ebuf, sizeof ebuf));
			return 1;
		}
		vehicle_free(v);
	}
	if ((rc = call_once(sock, req, &m, WAIT_WRITER, "session new")) != 0) {
		free(vtext);
		return rc;
	}
	printf("session %s\n", daq_proto_show(&m, "session"));
	if (vtext != NULL) {
		/* the text is larger than a control line: it goes into the database directly */
		struct db *db = NULL;
		long sid = 0;
		rc = 1;
		util_parse_long(daq_proto_get(&m, "session"), &sid);
		if (call_once(sock, "status", &m, reply_timeout_ms(), "session new") == 0 &&
		    daq_proto_get(&m, "database") != NULL &&
		    db_open(daq_proto_get(&m, "database"), 0, 0, &db, &e) == 0 &&
		    db_session_set_vehicle(db, sid, vtext, &e) == 0)
			rc = 0;
		else
			fprintf(stderr, "tank session new: session %ld started but its vehicle was not "
			    "stored: %s\n", sid, e.msg[0] ? util_err_str(&e, ebuf, sizeof ebuf) :
			    "tankd did not name its database");
		db_close(db);
		free(vtext);
		return rc;
	}
	return 0;
}

int
cmd_run(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "speed", required_argument, NULL, 's' },
		{ "note", required_argument, NULL, 'n' },
		{ "duration", required_argument, NULL, 'd' },
		{ "zero", no_argument, NULL, 'z' },
		{ "abort", no_argument, NULL, 'a' },
		{ "run", required_argument, NULL, 'r' },
		{ "socket", required_argument, NULL, OPT_SOCKET },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	char req[DAQ_PROTO_MAX_LINE];
	const char *sock = NULL, *speed = NULL, *note = NULL, *dur = NULL, *run = NULL, *sub;
	struct daq_msg m;
	int ch, zero = 0, abort_run = 0, rc;

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 's': speed = optarg; break;
		case 'n': note = optarg; break;
		case 'd': dur = optarg; break;
		case 'z': zero = 1; break;
		case 'a': abort_run = 1; break;
		case 'r': run = optarg; break;
		case OPT_SOCKET: sock = optarg; break;
		case 'h':
			printf("usage: tank run start --speed V|--zero [--note T] "
			    "[--duration S|auto] [--socket PATH]\n"
			    "       tank run stop [--abort] [--socket PATH]\n"
			    "       tank run wait [--run ID] [--socket PATH]\n"
			    "  --speed V: the carriage's speed in m/s (within the [tank] limits tank "
			    "status gives)\n"
			    "  --duration S: seconds; auto: the zero record's length, or the carriage's "
			    "time at rest,\n"
			    "                under way and at rest again; without it the run goes on "
			    "until tank run stop\n"
			    "  --abort: close the run aborted (the reduction leaves it out)\n"
			    "  --run ID: the end of run ID (the id run start printed), not of the "
			    "next run to close\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc - 1) {
		fprintf(stderr, "usage: tank run start|stop|wait [options] (tank run --help)\n");
		return 2;
	}
	sub = argv[optind];
	if (strcmp(sub, "start") != 0 && strcmp(sub, "stop") != 0 && strcmp(sub, "wait") != 0) {
		fprintf(stderr, "tank run: '%s' is not start, stop or wait\n", sub);
		return 2;
	}
	/*
	 * Each option is one sub-command's, as tank.1 and the usage list them.
	 * Given to another it was dropped without a word ('run stop --speed 3',
	 * 'run start --abort') or sent on for tankd to refuse ('run wait
	 * --abort': "unknown key 'status'", exit 1); only --run was refused
	 * outside run wait.  A usage error, before the socket is tried.
	 */
	{
		const struct { int given; const char *opt, *own; } only[] = {
			{ speed != NULL, "--speed", "start" },
			{ zero, "--zero", "start" },
			{ dur != NULL, "--duration", "start" },
			{ note != NULL, "--note", "start" },
			{ abort_run, "--abort", "stop" },
			{ run != NULL, "--run", "wait" },
		};
		size_t i;

		for (i = 0; i < sizeof only / sizeof only[0]; i++)
			if (only[i].given && strcmp(sub, only[i].own) != 0) {
				fprintf(stderr, "tank run %s: %s is run %s's\n", sub, only[i].opt,
				    only[i].own);
				return 2;
			}
	}
	if (strcmp(sub, "start") == 0) {
		/*
		 * A run needs a speed and a zero record has none: without either
		 * it is the command line that is short, as tank export without
		 * --run is (exit 2), not tankd's work failing (it exited 1 on
		 * tankd's "a run needs speed=V", or on no tankd at all).
		 */
		if (speed == NULL && !zero) {
			fprintf(stderr, "usage: tank run start --speed V|--zero [--note T] "
			    "[--duration S|auto] [--socket PATH]\n");
			return 2;
		}
		snprintf(req, sizeof req, "run start");
		if ((zero && add_arg(req, sizeof req, "kind", "zero", "run start", "--zero")) ||
		    (speed && add_arg(req, sizeof req, "speed", speed, "run start", "--speed")) ||
		    (dur && add_arg(req, sizeof req, "duration", dur, "run start", "--duration")) ||
		    (note && add_arg(req, sizeof req, "note", note, "run start", "--note")))
			return 2;
		if ((rc = call_once(sock, req, &m, WAIT_WRITER, "run start")) != 0)
			return rc;
		printf("run %s (seq %s, %s) started\n", daq_proto_show(&m, "run"),
		    daq_proto_show(&m, "seq"), daq_proto_show(&m, "kind"));
		return 0;
	}
	/* stop or wait */
	snprintf(req, sizeof req, "run %s", sub);
	if (abort_run && add_arg(req, sizeof req, "status", "aborted", "run stop", "--abort"))
		return 2;
	if (run && add_arg(req, sizeof req, "run", run, "run wait", "--run"))
		return 2;
	if ((rc = call_once(sock, req, &m, strcmp(sub, "wait") == 0 ? WAIT_FOREVER : WAIT_WRITER,
	    strcmp(sub, "wait") == 0 ? "run wait" : "run stop")) != 0)
		return rc;
	printf("run %s %s: %s scans, %s lost\n", daq_proto_show(&m, "run"),
	    daq_proto_show(&m, "status"), daq_proto_show(&m, "scans"),
	    daq_proto_show(&m, "lost"));
	return 0;
}

int
cmd_note(int argc, char **argv)
{
	char req[DAQ_PROTO_MAX_LINE] = "note", text[DB_TEXT_NOTE];
	const char *sock = NULL;
	struct daq_msg m;
	size_t n = 0;
	int i = 1, bad;

	/* by hand, not getopt: a note may begin with '-' ("-5 deg of heel") */
	if (argc > 2 && strcmp(argv[1], "--socket") == 0) {
		sock = argv[2];
		i = 3;
	} else if (argc > 1 && strncmp(argv[1], "--socket=", 9) == 0) {
		sock = argv[1] + 9;
		i = 2;
	}
	if (i >= argc || strcmp(argv[i], "--help") == 0) {
		fprintf(i >= argc ? stderr : stdout, "usage: tank note [--socket PATH] TEXT...\n");
		return i >= argc ? 2 : 0;
	}
	text[0] = '\0';
	for (; i < argc; i++) {
		int w = snprintf(text + n, sizeof text - n, "%s%s", n ? " " : "", argv[i]);
		if (w < 0 || (size_t)w >= sizeof text - n) {
			fprintf(stderr, "tank note: longer than %d characters\n", DB_TEXT_NOTE - 1);
			return 2;
		}
		n += (size_t)w;
	}
	/*
	 * Empty words ("" from a script's unset variable) are no note: the
	 * usage, as for no words, before anything is asked.  tankd refused
	 * the empty text=, and tank exited 1 on its "needs text=" as if tankd's
	 * state were at fault.
	 */
	if (text[0] == '\0') {
		fprintf(stderr, "tank note: the note is empty\nusage: tank note [--socket PATH] TEXT...\n");
		return 2;
	}
	if ((bad = daq_proto_value_check(text)) != 0) {
		fprintf(stderr, "tank note: control character 0x%02x in the text: tankd takes none "
		    "but the tab (a control message is one line)\n", bad);
		return 2;
	}
	if (add_arg(req, sizeof req, "text", text, "note", "the text"))
		return 2;
	return call_once(sock, req, &m, reply_timeout_ms(), "note");
}

int
cmd_status(int argc, char **argv)
{
	const char *sock = NULL;
	struct daq_msg m;
	int i, rc;

	if (argc == 3 && strcmp(argv[1], "--socket") == 0)
		sock = argv[2];
	else if (argc == 2 && strncmp(argv[1], "--socket=", 9) == 0)
		sock = argv[1] + 9;
	else if (argc != 1) {
		int help = argc == 2 && strcmp(argv[1], "--help") == 0;

		fprintf(help ? stdout : stderr, "usage: tank status [--socket PATH]\n");
		return help ? 0 : 2;
	}
	if ((rc = call_once(sock, "status", &m, reply_timeout_ms(), "status")) != 0)
		return rc;
	for (i = 0; i < m.nargs; i++)
		printf("%s: %s\n", m.key[i], m.val[i]);
	return 0;
}

/* ---- monitor ---- */

int
cmd_monitor(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "once", no_argument, NULL, '1' },
		{ "count", required_argument, NULL, 'c' },
		{ "interval", required_argument, NULL, 'i' },
		{ "socket", required_argument, NULL, OPT_SOCKET },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *sock = NULL;
	double interval = 0.5;
	long count = -1, k;
	struct conn c;
	struct daq_msg m;
	char why[300];
	int ch, tty = isatty(1);

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case '1': count = 1; break;
		case 'c':
			if (cli_opt_id("tank monitor", "count", optarg, &count) != 0)
				return 2;
			break;
		case 'i':
			if (util_parse_double(optarg, &interval) || interval < 0.05 || interval > 60) {
				fprintf(stderr, "tank monitor: --interval: expected 0.05..60 seconds, "
				    "got '%s'\n", optarg);
				return 2;
			}
			break;
		case OPT_SOCKET: sock = optarg; break;
		case 'h':
			printf("usage: tank monitor [--once] [--count N] [--interval S] [--socket PATH]\n"
			    "  every channel's value in its unit, every S seconds (default 0.5, "
			    "0.05..60), N times\n"
			    "  (default: until interrupted); --once: one view\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc) {
		fprintf(stderr, "usage: tank monitor [--once] [--count N] [--interval S] "
		    "[--socket PATH]\n");
		return 2;
	}
	if (conn_open(&c, socket_path(sock)) != 0)
		return 1;
	for (k = 0; count < 0 || k < count; k++) {
		struct timespec ts;
		if (k > 0) {
			ts.tv_sec = (time_t)interval;
			ts.tv_nsec = (long)((interval - (double)ts.tv_sec) * 1e9);
			nanosleep(&ts, NULL);
		}
		if (conn_call(&c, "status", &m, 10000, "monitor") != 0) {
			conn_close(&c);
			return 1;
		}
		if (tty)
			printf("\033[H\033[2J");
		if (daq_status_print(stdout, &m, why, sizeof why) != 0) {
			fprintf(stderr, "tank: monitor: unreadable status reply from tankd: %s\n", why);
			conn_close(&c);
			return 1;
		}
		/* a view nobody can see (>/dev/full, >&-) ends the monitor, which ran for ever */
		if (fflush(stdout) != 0 || ferror(stdout)) {
			fprintf(stderr, "tank monitor: writing standard output: %s\n",
			    strerror(errno));
			conn_close(&c);
			return 1;
		}
	}
	conn_close(&c);
	return 0;
}

/* ---- plan ---- */

/* The plan's rows are stored with the database's notes, so they must fit one. */
_Static_assert(DAQ_PLAN_NOTE <= DB_TEXT_NOTE, "a plan note must fit the database's note");

/* Read and check the whole plan before anything is sent (daq/plan.h). */
static int
plan_load(const char *path, struct daq_plan_row **out, size_t *n)
{
	struct util_err e;
	char *text = NULL, ebuf[UTIL_ERR_STR_LEN];
	int rc = -1;

	util_err_clear(&e);
	if ((text = util_read_file(path, NULL, &e)) == NULL)
		goto out;
	rc = daq_plan_parse(text, path, out, n, &e);
out:
	if (rc != 0)
		fprintf(stderr, "tank plan: %s\n", util_err_str(&e, ebuf, sizeof ebuf));
	free(text);
	return rc;
}

/*
 * Start a run and wait for its end: the end of that run, by the id run
 * start's reply gave (a bare "run wait" answers the next close, and a run
 * another client started between this one's close and the wait was taken
 * for it: a zero record's end for another's run).  A reply without an id,
 * or a tankd before proto 3 (by_id 0: it refuses "run wait run=ID", "takes
 * no arguments", and the plan stopped at its first wait), waits as before.
 */
static int
plan_record(struct conn *c, const char *req, const char *what, int by_id, struct daq_msg *m)
{
	char wreq[DAQ_PROTO_MAX_LINE] = "run wait";
	const char *id;

	if (conn_call(c, req, m, WAIT_WRITER, what) != 0)
		return -1;
	if (by_id && (id = daq_proto_get(m, "run")) != NULL &&
	    daq_proto_add(wreq, sizeof wreq, "run", id) != 0) {
		fprintf(stderr, "tank: %s: run start's reply names run '%.40s'\n", what, id);
		return -1;
	}
	if (conn_call(c, wreq, m, WAIT_FOREVER, what) != 0)
		return -1;
	return 0;
}

/*
 * Every row's speed against the carriage tankd's status gives (a tankd
 * without those fields is left to refuse the run itself), by the check
 * run start makes: a plan with a speed past the carriage's recorded every
 * row before it, then stopped.  1, with the row's file, line and field
 * said, when a speed is refused.
 */
static int
plan_carriage_refused(const struct daq_msg *m, const char *path, const struct daq_plan_row *rows,
    size_t n)
{
	const char *key[3] = { "length_m", "max_speed_mps", "max_accel_mps2" };
	double v[3];
	struct daq_carriage prof;
	struct util_err e;
	size_t i;
	char ebuf[UTIL_ERR_STR_LEN];

	for (i = 0; i < 3; i++)
		if (daq_proto_get(m, key[i]) == NULL ||
		    util_parse_double(daq_proto_get(m, key[i]), &v[i]) != 0)
			return 0;
	for (i = 0; i < n; i++) {
		util_err_clear(&e);
		if (daq_carriage_profile(rows[i].speed_mps, v[0], v[1], v[2], &prof, &e) != 0) {
			char why[sizeof e.msg];

			snprintf(why, sizeof why, "%s", e.msg);
			util_err_set(&e, path, rows[i].line, "speed_mps", "%s (tankd's [tank]); "
			    "nothing recorded", why);
			fprintf(stderr, "tank plan: %s\n", util_err_str(&e, ebuf, sizeof ebuf));
			return 1;
		}
	}
	return 0;
}

/*
 * A run that ended other than ok (aborted by another client, cut by a
 * full disk, overrun) was said only in its stdout line, and a plan that
 * went on to its end exited 1 with nothing on stderr: the exit status is
 * the news, so say it where errors go.  ndone: the runs recorded; list:
 * the first nlisted of the nbad, "RUN (STATUS), ...".
 */
static void
plan_say_bad(size_t nbad, size_t ndone, const char *list, size_t nlisted)
{
	if (nbad > 0)
		fprintf(stderr, "tank plan: %zu of %zu runs did not end ok (plan run and status): "
		    "%s%s\n", nbad, ndone, list, nlisted < nbad ? ", ..." : "");
}

int
cmd_plan(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "socket", required_argument, NULL, OPT_SOCKET },
		{ "no-zero", no_argument, NULL, 'Z' },
		{ "from", required_argument, NULL, 'F' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *sock = NULL;
	struct daq_plan_row *rows;
	struct daq_msg m;
	struct conn c;
	size_t n, i, i0 = 0;
	long from = -1;	/* -1: from the first row */
	double scale = 1.0;
	long proto = 0;
	int ch, zero = 1, bad = 0, by_id, hello;
	size_t nbad = 0, blen = 0, nlisted = 0;
	char req[DAQ_PROTO_MAX_LINE], what[64], badrun[160] = "";

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case OPT_SOCKET: sock = optarg; break;
		case 'Z': zero = 0; break;
		case 'F':
			/* a plan's run numbers start at 0: --from takes every one a row may hold */
			if (util_parse_long(optarg, &from) != 0 || from < 0) {
				fprintf(stderr, "tank plan: --from: expected a run number >= 0 of the "
				    "plan, got '%s'\n", optarg);
				return 2;
			}
			break;
		case 'h':
			printf("usage: tank plan FILE.csv [--from RUN] [--no-zero] [--socket PATH]\n"
			    "  FILE.csv: run,speed_mps,wait_s[,note]; each row: zero record at rest, "
			    "the run, then wait_s for calm water\n"
			    "  --from RUN: start at the row of that run (to go on with a plan cut short)\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc - 1) {
		fprintf(stderr, "usage: tank plan FILE.csv [--from RUN] [--no-zero] [--socket PATH]\n");
		return 2;
	}
	if (plan_load(argv[optind], &rows, &n) != 0)
		return 1;
	if (from >= 0) {
		for (i0 = 0; i0 < n && rows[i0].run != from; i0++)
			;
		if (i0 == n) {
			fprintf(stderr, "tank plan: %s: --from %ld: no row has run %ld\n",
			    argv[optind], from, from);
			free(rows);
			return 1;
		}
	}
	if (conn_open(&c, socket_path(sock)) != 0) {
		free(rows);
		return 1;
	}
	/*
	 * "run wait run=ID" came with proto 3; a tankd without a proto is
	 * older, and so is a peer that does not know hello ("unknown
	 * command"): the plan goes on as against proto 2.  Any other refusal
	 * (too many connections, permission denied, out of memory: what a
	 * towtank tankd, all of which know hello, can answer) or a call that
	 * fails (connection lost, no reply, unreadable) stops it, as before.
	 */
	if ((hello = conn_call_say(&c, "hello", &m, reply_timeout_ms(), "plan", 0)) < 0)
		goto fail;
	if (hello != 0 && strncmp(m.rest, "unknown command", 15) != 0) {
		fprintf(stderr, "tank: plan: %s\n", m.rest);
		goto fail;
	}
	if (hello != 0 || daq_proto_get(&m, "proto") == NULL ||
	    util_parse_long(daq_proto_get(&m, "proto"), &proto) != 0)
		proto = 0;
	by_id = proto >= 3;
	if (hello != 0)
		fprintf(stderr, "tank plan: tankd refused hello (%s), so it is taken as older "
		    "than protocol 3: each run is waited for with a bare run wait, so a run another "
		    "client starts meanwhile is taken for the plan's\n", m.rest);
	else if (!by_id)
		fprintf(stderr, "tank plan: tankd speaks protocol %s, older than 3: each run is "
		    "waited for with a bare run wait, so a run another client starts meanwhile "
		    "is taken for the plan's\n", daq_proto_show(&m, "proto"));
	if (conn_call(&c, "status", &m, reply_timeout_ms(), "plan") != 0)
		goto fail;
	if (daq_proto_get(&m, "time_scale"))
		util_parse_double(daq_proto_get(&m, "time_scale"), &scale);
	if (!(scale > 0))
		scale = 1.0;
	if (plan_carriage_refused(&m, argv[optind], rows + i0, n - i0))
		goto fail;
	for (i = i0; i < n; i++) {
		struct daq_plan_row *r = &rows[i];
		struct timespec ts;
		double w;

		snprintf(what, sizeof what, "plan run %ld", r->run);
		if (zero && plan_record(&c, "run start kind=zero duration=auto", what, by_id, &m) != 0)
			goto cut;
		if (zero && strcmp(daq_proto_get(&m, "status") ? daq_proto_get(&m, "status") : "",
		    "ok") != 0) {
			fprintf(stderr, "tank: %s: zero record ended %s\n", what,
			    daq_proto_show(&m, "status"));
			bad = 1;
		}
		if (daq_plan_run_req(req, sizeof req, r) != 0) {
			/* plan_load checked every row: this would be a bug */
			fprintf(stderr, "tank: %s: note too long\n", what);
			goto fail;
		}
		if (plan_record(&c, req, what, by_id, &m) != 0)
			goto cut;
		printf("run %ld: %.3g m/s: run %s %s, %s scans, %s lost\n", r->run, r->speed_mps,
		    daq_proto_show(&m, "run"), daq_proto_show(&m, "status"),
		    daq_proto_show(&m, "scans"), daq_proto_show(&m, "lost"));
		fflush(stdout);
		if (strcmp(daq_proto_get(&m, "status") ? daq_proto_get(&m, "status") : "", "ok") != 0) {
			/* the list says what fits; the count and the lines above say the rest */
			if (nlisted == nbad) {
				int k = snprintf(badrun + blen, sizeof badrun - blen, "%s%ld (%.20s)",
				    nbad ? ", " : "", r->run, daq_proto_show(&m, "status"));

				if (k > 0 && (size_t)k < sizeof badrun - blen) {
					blen += (size_t)k;
					nlisted++;
				} else
					badrun[blen] = '\0';
			}
			nbad++;
			bad = 1;
		}
		/* calm water: the wait is stream time, so a simulated tank waits less */
		w = r->wait_s / scale;
		ts.tv_sec = (time_t)w;
		ts.tv_nsec = (long)((w - (double)ts.tv_sec) * 1e9);
		if (i + 1 < n)
			while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
				;
	}
	plan_say_bad(nbad, n - i0, badrun, nlisted);
	conn_close(&c);
	free(rows);
	return bad;
cut:
	/*
	 * A plan cut short (tankd stopped or killed, a run refused) said
	 * only what failed: the operator was left to make a plan file of
	 * the rows not yet recorded.
	 */
	plan_say_bad(nbad, i - i0, badrun, nlisted);
	fprintf(stderr, "tank plan: stopped at run %ld; to go on from it: tank plan %s --from %ld\n",
	    rows[i].run, argv[optind], rows[i].run);
fail:
	conn_close(&c);
	free(rows);
	return 1;
}

/* ---- runs (database) ---- */

static int
open_db(const char *opt, struct db **db, const char *what)
{
	struct util_err e;
	char buf[UTIL_ERR_STR_LEN];

	if (db_open(cli_db_path(opt), DB_OPEN_READONLY, 0, db, &e) != 0) {
		fprintf(stderr, "tank %s: %s\n", what, util_err_str(&e, buf, sizeof buf));
		return -1;
	}
	return 0;
}

static void
csv_real(FILE *f, double v)
{
	if (!isnan(v))
		fprintf(f, "%.9g", v);
}

/* A run's recorded length: its scans at its scan period (what was stored, not the clock). */
static double
run_duration_s(const struct db_run *r)
{
	return (double)r->scan_count * (double)r->scan_period_ns * 1e-9;
}

int
cmd_runs(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "db", required_argument, NULL, 'd' },
		{ "session", required_argument, NULL, 's' },
		{ "csv", no_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *dbp = NULL;
	struct db *db;
	struct db_run *runs = NULL;
	struct util_err e;
	size_t n, i;
	long sess = 0;
	int ch, csv = 0, rc = 1, w_scans = 8, w_dur = 8;
	char buf[UTIL_ERR_STR_LEN];

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'd': dbp = optarg; break;
		case 's':
			if (cli_opt_id("tank runs", "session", optarg, &sess) != 0)
				return 2;
			break;
		case 'c': csv = 1; break;
		case 'h':
			printf("usage: tank runs [--db FILE] [--session N] [--csv]\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc) {
		fprintf(stderr, "usage: tank runs [--db FILE] [--session N] [--csv]\n");
		return 2;
	}
	if (open_db(dbp, &db, "runs") != 0)
		return 1;
	if (db_run_list(db, sess, &runs, &n, &e) != 0) {
		fprintf(stderr, "tank runs: %s\n", util_err_str(&e, buf, sizeof buf));
		goto out;
	}
	if (n == 0 && sess > 0) {
		/* a mistyped --session is said, not shown as a session without runs */
		struct db_session ss = { 0 };

		if (db_session_get(db, sess, &ss, &e) != 0) {
			fprintf(stderr, "tank runs: %s\n", util_err_str(&e, buf, sizeof buf));
			goto out;
		}
	}
	if (csv)
		printf("run,session,seq,kind,nominal_speed_mps,measured_speed_mps,status,scans,"
		    "duration_s,scan_period_ns,zero_run,wait_s,started_utc,ended_utc,source,note\n");
	else {
		/* a run of hours has more digits than 8 columns: the widest sets them */
		for (i = 0; i < n; i++) {
			char num[64];
			int k;

			k = snprintf(num, sizeof num, "%lld", (long long)runs[i].scan_count);
			if (k > w_scans)
				w_scans = k;
			k = snprintf(num, sizeof num, "%.3f", run_duration_s(&runs[i]));
			if (k > w_dur)
				w_dur = k;
		}
		printf("%5s %4s %4s %-4s %8s %8s %-11s %*s %*s  %s\n", "run", "sess", "seq", "kind",
		    "v_mps", "meas", "status", w_scans, "scans", w_dur, "dur_s", "note");
	}
	for (i = 0; i < n; i++) {
		struct db_run *r = &runs[i];
		double dur = run_duration_s(r);
		if (csv) {
			printf("%lld,%lld,%d,", (long long)r->id, (long long)r->session_id, r->seq);
			util_csv_field(stdout, r->kind);
			putchar(',');
			csv_real(stdout, r->nominal_speed_mps);
			putchar(',');
			csv_real(stdout, r->measured_speed_mps);
			putchar(',');
			util_csv_field(stdout, r->status);
			printf(",%lld,%.9g,%lld,", (long long)r->scan_count, dur,
			    (long long)r->scan_period_ns);
			if (r->zero_run_id)
				printf("%lld", (long long)r->zero_run_id);
			putchar(',');
			csv_real(stdout, r->wait_s);
			putchar(',');
			util_csv_field(stdout, r->started_utc);
			putchar(',');
			util_csv_field(stdout, r->ended_utc);
			putchar(',');
			util_csv_field(stdout, r->source);
			putchar(',');
			util_csv_field(stdout, r->note);
			putchar('\n');
		} else {
			char v[16] = "-", mv[16] = "-";
			if (!isnan(r->nominal_speed_mps))
				snprintf(v, sizeof v, "%.3f", r->nominal_speed_mps);
			if (!isnan(r->measured_speed_mps))
				snprintf(mv, sizeof mv, "%.3f", r->measured_speed_mps);
			printf("%5lld %4lld %4d %-4s %8s %8s %-11s %*lld %*.3f  %s\n", (long long)r->id,
			    (long long)r->session_id, r->seq, r->kind, v, mv, r->status,
			    w_scans, (long long)r->scan_count, w_dur, dur, r->note);
		}
	}
	rc = 0;
out:
	free(runs);
	db_close(db);
	return rc;
}

/* ---- export ---- */

struct xchan {
	struct db_channel ch;
	struct calib *cal;
	struct calib_chain chain;
	uint32_t *counts;
	int64_t *scan;
	size_t n, cap;
};

static int
load_channel(struct db *db, int64_t run_id, struct xchan *x, struct util_err *e)
{
	struct db_blockit *it;
	const uint32_t *cnt;
	size_t bn, i;
	int64_t fs;
	int rc;

	if (db_blockit_open(db, run_id, x->ch.idx, &it, e) != 0)
		return -1;
	while ((rc = db_blockit_next(it, &fs, &cnt, &bn, e)) == 1) {
		if (x->n + bn > x->cap) {
			size_t nc = x->cap ? x->cap * 2 : 8192;
			uint32_t *a;
			int64_t *b;
			while (nc < x->n + bn)
				nc *= 2;
			if ((a = realloc(x->counts, nc * sizeof *a)) != NULL)
				x->counts = a;
			if ((b = realloc(x->scan, nc * sizeof *b)) != NULL)
				x->scan = b;
			if (a == NULL || b == NULL) {
				db_blockit_close(it);
				return util_err_set(e, NULL, 0, NULL, "out of memory");
			}
			x->cap = nc;
		}
		if (x->n > 0 && fs < x->scan[x->n - 1] + 1) {
			db_blockit_close(it);
			return util_err_set(e, db_path(db), 0, NULL, "run %lld channel %d: blocks overlap "
			    "at scan %lld", (long long)run_id, x->ch.idx, (long long)fs);
		}
		for (i = 0; i < bn; i++) {
			x->counts[x->n + i] = cnt[i];
			x->scan[x->n + i] = fs + (int64_t)i;
		}
		x->n += bn;
	}
	db_blockit_close(it);
	return rc < 0 ? -1 : 0;
}

int
cmd_export(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "db", required_argument, NULL, 'd' },
		{ "run", required_argument, NULL, 'r' },
		{ "csv", no_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *dbp = NULL;
	struct db *db = NULL;
	struct db_run run;
	struct db_channel *chs = NULL;
	struct xchan *x = NULL;
	struct util_err e;
	size_t nch = 0, i, k;
	long rid = 0;
	int ch, csv = 0, rc = 1;
	char buf[UTIL_ERR_STR_LEN];

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'd': dbp = optarg; break;
		case 'r':
			if (cli_opt_id("tank export", "run", optarg, &rid) != 0)
				return 2;
			break;
		case 'c': csv = 1; break;
		case 'h':
			printf("usage: tank export --run N --csv [--db FILE]\n"
			    "  prints t_s,scan and one column per channel NAME_UNIT in engineering units\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc || rid == 0 || !csv) {
		fprintf(stderr, "usage: tank export --run N --csv [--db FILE]\n");
		return 2;
	}
	util_err_clear(&e);
	if (open_db(dbp, &db, "export") != 0)
		return 1;
	/*
	 * One snapshot for every channel: a run being recorded gained blocks
	 * between the reads of two channels, and was refused as "channel drag
	 * has other scans than channel speed", as if damaged.
	 */
	if (db_begin_read(db, &e) != 0 || db_run_get(db, rid, &run, &e) != 0 ||
	    db_channel_list(db, rid, &chs, &nch, &e) != 0)
		goto err;
	if (nch == 0) {
		util_err_set(&e, db_path(db), 0, NULL, "run %ld has no channels", rid);
		goto err;
	}
	if ((x = calloc(nch, sizeof *x)) == NULL) {
		util_err_set(&e, NULL, 0, NULL, "out of memory");
		goto err;
	}
	for (i = 0; i < nch; i++) {
		struct calib_conv conv;
		x[i].ch = chs[i];
		if (calib_conv_parse(&conv, chs[i].converter, chs[i].range_min, chs[i].range_max,
		    chs[i].maxdata, &e) != 0)
			goto err;
		if (chs[i].calib_id[0]) {
			char *rec;
			if (db_calibration_record(db, chs[i].calib_id, &rec, &e) != 0)
				goto err;
			x[i].cal = calib_parse(rec, chs[i].calib_id, &e);
			free(rec);
			if (x[i].cal == NULL)
				goto err;
		}
		calib_chain_init(&x[i].chain, &conv, x[i].cal, !isnan(chs[i].zero_volts),
		    isnan(chs[i].zero_volts) ? 0.0 : chs[i].zero_volts);
		if (load_channel(db, rid, &x[i], &e) != 0)
			goto err;
		if (i > 0 && (x[i].n != x[0].n ||
		    (x[i].n > 0 && (x[i].scan[0] != x[0].scan[0] ||
		    x[i].scan[x[i].n - 1] != x[0].scan[x[0].n - 1])))) {
			util_err_set(&e, db_path(db), 0, NULL, "run %ld: channel %s has other scans than "
			    "channel %s", rid, chs[i].name, chs[0].name);
			goto err;
		}
	}
	fputs("t_s,scan", stdout);
	for (i = 0; i < nch; i++) {
		char suf[32];
		daq_unit_suffix(chs[i].unit, suf, sizeof suf);
		printf(",%s_%s", chs[i].name, suf);
	}
	putchar('\n');
	for (k = 0; k < x[0].n; k++) {
		int64_t s = x[0].scan[k];
		int64_t ns = s * run.scan_period_ns;
		printf("%lld.%09lld,%lld", (long long)(ns / 1000000000), (long long)(ns % 1000000000),
		    (long long)s);
		for (i = 0; i < nch; i++)
			printf(",%.9g", calib_chain_value(&x[i].chain, x[i].counts[k]));
		putchar('\n');
	}
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "tank export: writing: %s\n", strerror(errno));
		goto out;
	}
	rc = 0;
	goto out;
err:
	fprintf(stderr, "tank export: %s\n", util_err_str(&e, buf, sizeof buf));
out:
	for (i = 0; x && i < nch; i++) {
		calib_free(x[i].cal);
		free(x[i].counts);
		free(x[i].scan);
	}
	free(x);
	free(chs);
	if (db != NULL)
		db_rollback(db);	/* ends the read transaction: nothing was written */
	db_close(db);
	return rc;
}

/* ---- replay ---- */

int
cmd_replay(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "from", required_argument, NULL, 'f' },
		{ "to", required_argument, NULL, 't' },
		{ "session", required_argument, NULL, 's' },
		{ "rate", required_argument, NULL, 'r' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	const char *from = NULL, *to = NULL;
	struct daq_config *cfg = NULL;
	struct daq_source *src = NULL;
	struct daq_pipe *p = NULL;
	struct daq_pipe_opts po;
	struct daq_action a;
	struct daq_done d;
	struct util_err e;
	uint32_t *buf = NULL;
	double rate = 0.0;
	long sess = 0;
	int ch, rc = 1, flags, done = 0, outstanding = 0, failed = 0, runs = 0;
	char ebuf[UTIL_ERR_STR_LEN];

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'f': from = optarg; break;
		case 't': to = optarg; break;
		case 's':
			if (cli_opt_id("tank replay", "session", optarg, &sess) != 0)
				return 2;
			break;
		case 'r':
			if (daq_parse_rate(optarg, &rate) != 0) {
				/* its bound said: 2e6 is a positive multiple, refused as above 1e6 */
				fprintf(stderr, "tank replay: --rate: '%s' is not realtime, max or a "
				    "positive multiple up to 1e6\n", optarg);
				return 2;
			}
			break;
		case 'h':
			printf("usage: tank replay --from DB [--session N] --to DB "
			    "[--rate realtime|max|X]\n"
			    "  copies session N of DB (default: the newest) into --to, at the recorded "
			    "pace, X times it,\n"
			    "  or as fast as possible (max, the default)\n");
			return 0;
		default:
			return 2;
		}
	}
	if (optind != argc || from == NULL || to == NULL) {
		fprintf(stderr, "usage: tank replay --from DB [--session N] --to DB "
		    "[--rate realtime|max|X]\n");
		return 2;
	}
	if (strcmp(from, to) == 0) {
		fprintf(stderr, "tank replay: --from and --to name the same file\n");
		return 2;
	}
	/*
	 * One file by two names (./x.db, a link, an absolute path): the copy
	 * was appended to the recording as a new session, which tank report
	 * then took for the newest.
	 */
	{
		struct stat sf, st;

		if (stat(from, &sf) == 0 && stat(to, &st) == 0 && sf.st_dev == st.st_dev &&
		    sf.st_ino == st.st_ino) {
			fprintf(stderr, "tank replay: --from %s and --to %s are the same file\n",
			    from, to);
			return 2;
		}
	}
	util_err_clear(&e);
	if ((cfg = malloc(sizeof *cfg)) == NULL)
		return 1;
	daq_config_defaults(cfg);
	/*
	 * Opening the source checks every block of the session: a damaged
	 * recording is refused whole, before the destination is touched.
	 */
	if (daq_replay_open(cfg, from, sess, rate, &src, &e) != 0) {
		/* tankd's key; the message names the session, as it did */
		if (strcmp(e.field, "session") == 0)
			e.field[0] = '\0';
		goto err;
	}
	memset(&po, 0, sizeof po);
	po.db_path = to;
	po.nchan = src->info.nchan;
	po.scan_period_ns = src->info.scan_period_ns;
	po.commit_interval_s = 1.0;
	/*
	 * The reader takes only what the buffer has room for (never an
	 * overrun), so a long buffer buys little but memory and its first
	 * page faults: two commit intervals and some slack, but at least
	 * REPLAY_BUFFER_BYTES of counts.  When the buffer is full the reader
	 * sleeps a millisecond; at 1 kHz x 4 channels 4 s were 16 chunks, so
	 * the writer ran dry while the reader slept (549 sleeps, 0.59 s of
	 * the 30-run session's 0.70 s).
	 */
	po.buffer_s = 4.0;
	{
		double bps = (double)src->info.nchan * (src->info.sample_bytes == 2 ? 2.0 : 4.0) *
		    1e9 / (double)src->info.scan_period_ns;
		if (bps > 0 && REPLAY_BUFFER_BYTES / bps > po.buffer_s)
			po.buffer_s = REPLAY_BUFFER_BYTES / bps;
	}
	po.block_scans = daq_replay_block_scans(src);
	po.sample_bytes = src->info.sample_bytes;
	if (daq_pipe_open(&po, &p, &e) != 0)
		goto err;
	if ((buf = malloc(4096 * (size_t)src->info.nchan * sizeof *buf)) == NULL)
		goto err;
	daq_source_start(src, &e);
	while (!done || outstanding > 0) {
		int busy = 0;
		while (daq_pipe_done_next(p, &d) == 1) {
			/* a kept close stored later answers no request: its failure was said */
			if (d.retried)
				continue;
			outstanding--;
			if (!d.ok) {
				fprintf(stderr, "tank replay: %s\n", d.msg);
				failed = 1;
				if (d.kind == DAQ_DONE_RUN_OPEN)
					daq_pipe_run_abandon(p, d.req);
			} else if (d.kind == DAQ_DONE_RUN_CLOSE) {
				runs++;
				/*
				 * Never expected (the reader takes only what the buffer
				 * has room for), but a copy that dropped scans is no
				 * copy, whatever the run's status says.
				 */
				if (d.lost > 0) {
					fprintf(stderr, "tank replay: %s: run %lld lost %lld scan%s to a "
					    "full buffer; the copy differs from the recording\n", to,
					    (long long)d.run_id, (long long)d.lost,
					    util_plural_s((long long)d.lost));
					failed = 1;
				}
			}
		}
		if (!done) {
			size_t want = daq_pipe_room(p);
			int64_t first;
			long n = 0;
			if (want > 4096)
				want = 4096;
			flags = 0;
			if (want > 0 && (n = daq_source_read(src, buf, want, &first, &flags, &e)) < 0)
				goto err;
			if (n > 0) {
				daq_pipe_scans(p, buf, (size_t)n, first, NULL);
				busy = 1;
			}
			/*
			 * An action's op needs a free slot too: with none, it waits
			 * (the source keeps it) instead of being lost, and read says
			 * DAQ_READ_ACTION again once there is room.
			 */
			if (flags & DAQ_READ_ACTION)
				while (daq_pipe_room(p) > 0 && src->ops->action(src, &a) == 1) {
					uint32_t req = 0;
					if (daq_replay_apply(p, &a, &req, &e) != 0)
						goto err;
					if (req)
						outstanding++;
					busy = 1;
				}
			if (flags & DAQ_READ_STOPPED)
				done = 1;
		}
		/*
		 * Wait only when there is something to wait for: once the
		 * source has stopped and the last completion is in, a poll
		 * would sleep its whole 100 ms for nothing (a third of the
		 * replay of a 12 s, 16-channel recording).
		 */
		if (!busy && (!done || outstanding > 0)) {
			struct pollfd pfd = { daq_pipe_done_fd(p), POLLIN, 0 };
			poll(&pfd, 1, done ? 100 : src->ops->poll_ms(src));
		}
	}
	/*
	 * A storage failure in the data (a full disk) is no completion of its
	 * own: the run closes disk_full.  The copy is incomplete, and says so.
	 */
	{
		struct daq_pipe_stats st;

		daq_pipe_stats(p, &st);
		if (st.writer_error[0]) {
			fprintf(stderr, "tank replay: %s: storing the copy failed: %s; the copy is "
			    "incomplete (its runs from there on are disk_full or missing)\n", to,
			    st.writer_error);
			failed = 1;
		}
	}
	daq_pipe_close(p, NULL);
	p = NULL;
	if (failed)
		goto out;
	fprintf(stderr, "tank replay: %d run%s of %s replayed into %s\n", runs, util_plural_s(runs),
	    from, to);
	rc = 0;
	goto out;
err:
	fprintf(stderr, "tank replay: %s\n", util_err_str(&e, ebuf, sizeof ebuf));
out:
	if (p)
		daq_pipe_close(p, DB_RUN_ABORTED);
	daq_source_close(src);
	free(buf);
	free(cfg);
	return rc;
}
