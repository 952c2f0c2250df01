/*
 * test_tank_client.c - tank status, monitor and run against a tankd that
 * misbehaves: a reply lacking fields (another version of tankd) prints
 * "-" where the field would be, never "(null)"; a tankd that dies in the
 * middle of its reply, a malformed reply (bad quoting, a NUL byte, not ok
 * or err, longer than any reply, channel lists that disagree) is a clear
 * error on stderr and exit status 1, never a crash or a half-read screen.
 *
 * The peer is a child process on a UNIX socket that answers one request
 * with scripted bytes and hangs up, standing in for the broken tankd; the
 * client is the real $BIN/tank (runtests sets BIN).  tank plan's requests
 * are checked against a peer that answers a whole conversation.
 */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[128], sock[200];

struct run {
	int status;		/* exit status, or -1 when killed by a signal */
	char out[32768], err[4096];
};

/* The peer's socket at sock (a stale one removed first), listening with backlog. */
static int
peer_listen(int backlog)
{
	struct sockaddr_un sa;
	int fd;

	unlink(sock);
	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	snprintf(sa.sun_path, sizeof sa.sun_path, "%.107s", sock);
	if ((fd = socket(AF_UNIX, SOCK_STREAM, 0)) < 0 ||
	    bind(fd, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(fd, backlog) != 0)
		fail_msg("peer socket: %s", strerror(errno));
	return fd;
}

/* Start the peer: it takes one connection, reads the request, sends reply (len bytes), closes. */
static pid_t
peer_start(const char *reply, size_t len)
{
	pid_t pid;
	int fd, c;

	fd = peer_listen(1);
	if ((pid = fork()) == 0) {
		char req[2048];
		size_t off = 0;
		ssize_t w;

		if ((c = accept(fd, NULL, NULL)) < 0)
			_exit(2);
		/* the request line first, as tankd reads it */
		while (off < sizeof req && read(c, req + off, 1) == 1 && req[off] != '\n')
			off++;
		for (off = 0; off < len; off += (size_t)w)
			if ((w = write(c, reply + off, len - off)) <= 0)
				_exit(3);
		close(c);
		_exit(0);
	}
	close(fd);
	return pid;
}

/*
 * A peer for a conversation on one connection: it answers the i-th request
 * line with replies[i] (NULL-terminated) and writes every request, one a
 * line, into dir/reqs.  With peer_old_wait set it answers "run wait" with
 * arguments as a tankd before proto 3 did, whatever replies[i] says.
 */
static int peer_old_wait;

static pid_t
peer_script(const char *const *replies)
{
	struct sockaddr_un sa;
	char path[200];
	pid_t pid;
	int fd, c;

	unlink(sock);
	snprintf(path, sizeof path, "%s/reqs", dir);
	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	snprintf(sa.sun_path, sizeof sa.sun_path, "%.107s", sock);
	if ((fd = socket(AF_UNIX, SOCK_STREAM, 0)) < 0 ||
	    bind(fd, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(fd, 1) != 0)
		fail_msg("peer socket: %s", strerror(errno));
	if ((pid = fork()) == 0) {
		FILE *log = fopen(path, "w");
		char req[2048];
		const char *reply;
		size_t off, i;

		if (log == NULL || (c = accept(fd, NULL, NULL)) < 0)
			_exit(2);
		for (i = 0; replies[i] != NULL; i++) {
			for (off = 0; off < sizeof req - 1 && read(c, req + off, 1) == 1 &&
			    req[off] != '\n'; off++)
				;
			req[off] = '\0';
			fprintf(log, "%s\n", req);
			fflush(log);
			if (peer_old_wait && strncmp(req, "run wait ", 9) == 0)
				reply = "err run wait: takes no arguments\n";
			else
				reply = replies[i];
			if (write(c, reply, strlen(reply)) != (ssize_t)strlen(reply))
				_exit(3);
		}
		close(c);
		_exit(0);
	}
	close(fd);
	return pid;
}

static void
slurp(const char *path, char *buf, size_t len)
{
	FILE *f = fopen(path, "r");
	size_t n = 0;

	if (f != NULL) {
		n = fread(buf, 1, len - 1, f);
		fclose(f);
	}
	buf[n] = '\0';
}

/*
 * Run $BIN/tank with argv (NULL-terminated) against the peer, which is then
 * killed and reaped; with peer_let_finish, left to finish first: a
 * peer_script peer logs what tank sent up to its close (the empty line)
 * and exits, so its log is whole.  Killed at once, it may not have read
 * what tank sent last (its close, 1 run in 5 under load; a request tank
 * did not wait a reply for, 1 in 30).  10 s is a guard against a hang
 * (tank exited without connecting), no check of speed.
 */
static int peer_let_finish;

static void
tank_run(pid_t peer, struct run *r, const char *const *argv)
{
	const char *bin = getenv("BIN") ? getenv("BIN") : "bin";
	char path[300], outp[200], errp[200];
	int status = 0, i = 0;
	pid_t pid;

	snprintf(path, sizeof path, "%s/tank", bin);
	snprintf(outp, sizeof outp, "%s/out", dir);
	snprintf(errp, sizeof errp, "%s/err", dir);
	if ((pid = fork()) == 0) {
		int o = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0600);
		int e = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0600);
		dup2(o, 1);
		dup2(e, 2);
		setenv("TANK_SOCKET", sock, 1);
		execv(path, (char *const *)argv);
		_exit(127);
	}
	waitpid(pid, &status, 0);
	r->status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
	slurp(outp, r->out, sizeof r->out);
	slurp(errp, r->err, sizeof r->err);
	for (i = 0; peer_let_finish && i < 1000 && waitpid(peer, NULL, WNOHANG) == 0; i++)
		usleep(10000);
	if (!peer_let_finish || i == 1000) {
		kill(peer, SIGKILL);
		waitpid(peer, NULL, 0);
	}
	if (peer_let_finish && i == 1000)
		fail_msg("the peer did not finish within 10 s of tank's exit");
}

static void
tank_with(const char *reply, size_t len, struct run *r, const char *const *argv)
{
	tank_run(peer_start(reply, len), r, argv);
	if (strstr(r->out, "(null)") || strstr(r->err, "(null)"))
		fail_msg("tank %s printed (null):\n%s%s", argv[1], r->out, r->err);
}

/*
 * tank_with, then its verdict: tank must exit with status and, where want
 * is not NULL, have written want within its stderr (on_err) or stdout.
 * tank_out and tank_err name the stream.
 */
static void
tank_expect(const char *reply, size_t len, struct run *r, const char *const *argv, int status,
    int on_err, const char *want)
{
	const char *text;

	tank_with(reply, len, r, argv);
	text = on_err ? r->err : r->out;
	if (r->status != status || (want != NULL && strstr(text, want) == NULL))
		fail_msg("tank %s: exit %d (want %d), %s:\n%s", argv[1], r->status, status,
		    on_err ? "stderr" : "stdout", text);
}

static void
tank_out(const char *reply, size_t len, struct run *r, const char *const *argv, int status,
    const char *want)
{
	tank_expect(reply, len, r, argv, status, 0, want);
}

static void
tank_err(const char *reply, size_t len, struct run *r, const char *const *argv, int status,
    const char *want)
{
	tank_expect(reply, len, r, argv, status, 1, want);
}

static const char *const st_argv[] = { "tank", "status", NULL };
static const char *const mon_argv[] = { "tank", "monitor", "--once", NULL };

static int
setup(void **state)
{
	snprintf(dir, sizeof dir, "/tmp/test_tank_client.XXXXXX");
	if (mkdtemp(dir) == NULL)
		return -1;
	snprintf(sock, sizeof sock, "%s/tankd.sock", dir);
	return 0;
}

static int
teardown(void **state)
{
	char cmd[200];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	return system(cmd) == 0 ? 0 : -1;
}

/* A status reply lacking the rate, lag, session and source fields: "-" in their place. */
static void
missing_fields(void **state)
{
	static struct run r;
	static const char reply[] = "ok state=idle names=speed,drag units=m/s,N\n";
	static const char *const start_argv[] = { "tank", "run", "start", "--speed", "1", NULL };
	static const char *const stop_argv[] = { "tank", "run", "stop", NULL };

	tank_out(reply, sizeof reply - 1, &r, mon_argv, 0, NULL);
	if (strstr(r.out, "tankd -  state idle  session -\n") == NULL ||
	    strstr(r.out, "rate - Hz (achieved - in stream time), time scale -, buffer - %, "
	    "commit lag - s\n") == NULL || strstr(r.out, "  speed") == NULL || strstr(r.out, "  drag") == NULL)
		fail_msg("monitor:\n%s", r.out);
	/* a run open but its fields missing */
	tank_out("ok state=recording run=4 names=speed\n", 37, &r, mon_argv, 0,
	    "run 4 (seq -, -) -/- scans, - lost");
	tank_out("ok\n", 3, &r, start_argv, 0, NULL);
	assert_string_equal(r.out, "run - (seq -, -) started\n");
	tank_out("ok run=3\n", 9, &r, stop_argv, 0, NULL);
	assert_string_equal(r.out, "run 3 -: - scans, - lost\n");
}

/*
 * A run with no planned length (max_scans=0: no --duration) shows its
 * scans alone, one with a length scans/max_scans; "2730/0 scans" read as
 * a run past a bound of 0.
 */
static void
run_scans_without_length(void **state)
{
	static struct run r;
	static const char open_ended[] = "ok state=recording run=1 seq=1 kind=zero scans=2730 "
	    "max_scans=0 lost=0 names=speed\n";
	static const char bounded[] = "ok state=recording run=2 seq=2 kind=run scans=2730 "
	    "max_scans=5000 lost=0 names=speed\n";

	(void)state;
	tank_out(open_ended, sizeof open_ended - 1, &r, mon_argv, 0,
	    "  run 1 (seq 1, zero) 2730 scans, 0 lost\n");
	tank_out(bounded, sizeof bounded - 1, &r, mon_argv, 0,
	    "  run 2 (seq 2, run) 2730/5000 scans, 0 lost\n");
}

/*
 * A value tankd refuses ("COMMAND: KEY: why" with KEY one tank sent) is a
 * usage error, exit 2, as one tank refuses itself (README: 2 a usage
 * error); tankd's message is shown once, naming the command.  A refusal
 * that names no key sent (the state, a key not given) stays exit 1.
 * tank run start with neither --speed nor --zero is refused by tank
 * itself, exit 2 and its usage line (it exited 1 on tankd's "a run needs
 * speed=V").
 */
static void
refused_value_exits_2(void **state)
{
	static struct run r;
	static const char *const sn_argv[] = { "tank", "session", "new", "--water-temp", "abc",
		NULL };
	static const char *const rs_argv[] = { "tank", "run", "start", "--speed", "100", NULL };
	static const char *const rs0_argv[] = { "tank", "run", "start", NULL };
	static const char *const rsz_argv[] = { "tank", "run", "start", "--zero", NULL };
	static const char temp[] = "err session new: water_temp_c: not a number: 'abc'\n";
	static const char busy[] = "err session new: a run is being recorded; stop it first\n";
	static const char fast[] = "err run start: speed: 100 m/s is above the carriage's 6 m/s\n";
	static const char nospeed[] = "err run start: speed: a run needs speed=V (m/s)\n";
	static const char nodur[] = "err run start: duration: no zero_s in [tank]\n";

	(void)state;
	tank_err(temp, sizeof temp - 1, &r, sn_argv, 2, NULL);
	assert_string_equal(r.err, "tank: session new: water_temp_c: not a number: 'abc'\n");
	tank_err(busy, sizeof busy - 1, &r, sn_argv, 1, NULL);
	tank_err(fast, sizeof fast - 1, &r, rs_argv, 2, NULL);
	/* the key named was not sent (no --duration): not a value refused, exit 1 as before */
	tank_err(nodur, sizeof nodur - 1, &r, rsz_argv, 1, NULL);
	/* neither --speed nor --zero: tank's own usage error, tankd's reply never read */
	tank_err(nospeed, sizeof nospeed - 1, &r, rs0_argv, 2, NULL);
	if (strncmp(r.err, "usage: tank run start --speed V|--zero ", 39) != 0)
		fail_msg("run start without --speed: %s", r.err);
}

/* tankd dies in the middle of its reply, or before it: an error, exit 1. */
static void
dies_mid_reply(void **state)
{
	static struct run r;
	static const char half[] = "ok state=idle session=1 source=sim names=spe";

	tank_err(half, sizeof half - 1, &r, st_argv, 1,
	    "tankd closed the connection in the middle of its reply");
	assert_string_equal(r.out, "");
	tank_err(half, sizeof half - 1, &r, mon_argv, 1, NULL);
	assert_string_equal(r.out, "");
	tank_err("", 0, &r, st_argv, 1, "closed the connection without a reply");
}

/* Malformed replies: each refused with why, exit 1, nothing on stdout. */
static void
malformed(void **state)
{
	static const struct { const char *reply; size_t len; const char *why; } cases[] = {
		{ "ok state=\"open\n", 15, "unreadable reply from tankd: unterminated quote" },
		{ "ok state=idle\0 names=a\n", 23, "NUL byte in the reply" },
		{ "hello there\n", 12, "unexpected reply 'hello'" },
		{ "ok state=idle\r\n", 15, "control character" },
		{ "ok names=a,b units=V\n", 21, "units= has 1 item for 2 channels" },
		{ "ok names=a,b values=1,2,3\n", 26, "values= has 3 items for 2 channels" },
		{ "ok names=a,,b\n", 14, "item 2 of names= is empty" },
		{ "ok state=idle\n", 14, "lists no channels" },
		{ "ok names=a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q\n", 43, "more than 16 channels" },
	};
	static struct run r;
	static char big[20000];
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		/* the channel lists are monitor's to check; the rest both commands' */
		int mon = strstr(cases[i].why, "names") || strstr(cases[i].why, "items") ||
		    strstr(cases[i].why, "channels");
		tank_err(cases[i].reply, cases[i].len, &r, mon ? mon_argv : st_argv, 1, cases[i].why);
		if (r.out[0] != '\0' && strcmp(r.out, "\033[H\033[2J") != 0)
			fail_msg("reply '%s': printed '%s'", cases[i].reply, r.out);
		if (!mon) {
			tank_err(cases[i].reply, cases[i].len, &r, mon_argv, 1, cases[i].why);
		}
	}
	/* longer than any reply, no line break: refused, not read for ever */
	memcpy(big, "ok names=", 9);
	memset(big + 9, 'x', sizeof big - 9);
	tank_err(big, sizeof big, &r, st_argv, 1, "longer than 16383 bytes");
}

/* A long reply (a 4 KiB database path) is read whole: the old 1023-byte limit is gone. */
static void
long_reply(void **state)
{
	static struct run r;
	static char reply[6000], path[4100];

	memset(path, 'd', 4096);
	path[0] = '/';
	path[4096] = '\0';
	snprintf(reply, sizeof reply, "ok state=idle database=%s names=a units=V\n", path);
	tank_out(reply, strlen(reply), &r, st_argv, 0, "database: /ddd");
	assert_int_equal(strstr(r.out, "\nnames: a\n") - strstr(r.out, "database: ") - 10, 4096);
}

/*
 * tank plan of a plan file holding rows (after its header) against the
 * scripted peer answering replies in turn, old_wait as peer_old_wait:
 * what tank printed in *r, the requests the peer read must be want.
 */
static void
plan_against_script(const char *rows, const char *const *replies, int old_wait, const char *want,
    struct run *r)
{
	char plan[200], argv2[200], reqs[2048];
	const char *argv[] = { "tank", "plan", argv2, NULL };
	FILE *f;

	snprintf(plan, sizeof plan, "%s/plan.csv", dir);
	snprintf(argv2, sizeof argv2, "%s", plan);
	assert_non_null(f = fopen(plan, "w"));
	fprintf(f, "run,speed_mps,wait_s\n%s", rows);
	fclose(f);
	peer_old_wait = old_wait;
	tank_run(peer_script(replies), r, argv);
	peer_old_wait = 0;
	snprintf(plan, sizeof plan, "%s/reqs", dir);
	slurp(plan, reqs, sizeof reqs);
	if (r->status != 0 || strcmp(reqs, want) != 0)
		fail_msg("plan: exit %d, stderr '%s', requests:\n%s", r->status, r->err, reqs);
}

/*
 * tank plan waits for the end of the run it started, by the id run
 * start's reply gave ("run wait run=7"): the bare "run wait" it sent
 * answered the next close, another client's run when that one started
 * between the zero record's close and the wait.
 */
static void
plan_waits_by_id(void **state)
{
	static const char *const replies[] = {
		"ok proto=3 tankd=test\n",
		"ok state=idle time_scale=1000 names=speed units=m/s\n",
		"ok run=7 seq=1 session=1 kind=zero duration_s=1\n",
		"ok run=7 kind=zero status=ok scans=200 lost=0\n",
		"ok run=8 seq=2 session=1 kind=run duration_s=9\n",
		"ok run=8 kind=run status=ok scans=1800 lost=0\n",
		NULL,
	};
	static const char want[] = "hello\n"
	    "status\n"
	    "run start kind=zero duration=auto\n"
	    "run wait run=7\n"
	    "run start duration=auto speed=1.5\n"
	    "run wait run=8\n";
	static struct run r;

	plan_against_script("1,1.5,0\n", replies, 0, want, &r);
	assert_string_equal(r.out, "run 1: 1.5 m/s: run 8 ok, 1800 scans, 0 lost\n");
	assert_string_equal(r.err, "");
}

/*
 * The two-row plan as tank runs it against a tankd it takes for one before
 * proto 3 (hello_reply: its answer to hello): bare run waits, the rows'
 * results on stdout; r->err is the caller's to check.
 */
static void
plan_the_old_way(const char *hello_reply, struct run *r)
{
	const char *const replies[] = {
		hello_reply,
		"ok state=idle time_scale=1000 names=speed units=m/s\n",
		"ok run=7 seq=1 session=1 kind=zero duration_s=1\n",
		"ok run=7 kind=zero status=ok scans=200 lost=0\n",
		"ok run=8 seq=2 session=1 kind=run duration_s=9\n",
		"ok run=8 kind=run status=ok scans=1800 lost=0\n",
		"ok run=9 seq=3 session=1 kind=zero duration_s=1\n",
		"ok run=9 kind=zero status=ok scans=200 lost=0\n",
		"ok run=10 seq=4 session=1 kind=run duration_s=9\n",
		"ok run=10 kind=run status=ok scans=1800 lost=0\n",
		NULL,
	};
	static const char want[] = "hello\n"
	    "status\n"
	    "run start kind=zero duration=auto\n"
	    "run wait\n"
	    "run start duration=auto speed=1.5\n"
	    "run wait\n"
	    "run start kind=zero duration=auto\n"
	    "run wait\n"
	    "run start duration=auto speed=2\n"
	    "run wait\n";

	plan_against_script("1,1.5,0\n2,2,0\n", replies, 1, want, r);
	assert_string_equal(r->out, "run 1: 1.5 m/s: run 8 ok, 1800 scans, 0 lost\n"
	    "run 2: 2 m/s: run 10 ok, 1800 scans, 0 lost\n");
}

/*
 * A tankd before proto 3 (hello says proto=2) refuses "run wait run=ID"
 * as tankd 2 did ("run wait: takes no arguments", peer_old_wait): tank
 * plan stopped at its first wait.  It waits with a bare run wait as
 * before and says once that the plan is not kept from another's runs.
 */
static void
plan_older_tankd(void **state)
{
	static struct run r;

	(void)state;
	plan_the_old_way("ok proto=2 tankd=0.2\n", &r);
	/* once, not at every wait */
	assert_string_equal(r.err, "tank plan: tankd speaks protocol 2, older than 3: each run "
	    "is waited for with a bare run wait, so a run another client starts meanwhile is "
	    "taken for the plan's\n");
}

/*
 * A tankd that refuses hello (a tankd without it answers "unknown command";
 * every towtank tankd has it) is taken as one before proto 3: the plan
 * goes on with bare run waits and says so once, naming the refusal.  It
 * stopped at the hello: "tank: plan: unknown command 'hello'", exit 1,
 * nothing recorded.
 */
static void
plan_hello_refused(void **state)
{
	static struct run r;

	(void)state;
	plan_the_old_way("err unknown command 'hello' (status, session new, run start, run stop, "
	    "run wait)\n", &r);
	/* once, with tankd's words, and nothing else */
	assert_string_equal(r.err, "tank plan: tankd refused hello (unknown command 'hello' "
	    "(status, session new, run start, run stop, run wait)), so it is taken as older than "
	    "protocol 3: each run is waited for with a bare run wait, so a run another client "
	    "starts meanwhile is taken for the plan's\n");
}

/*
 * A refusal of hello that is not "unknown command" is no sign of an older
 * tankd (every towtank tankd knows hello): "err too many connections",
 * which tankd sends to a connection past MAX_CLIENTS before closing it
 * (daemon.c), as "permission denied" and "out of memory", stops the plan
 * at the hello as before, with tankd's words, and nothing is sent after
 * it.  Merged in 7fc1091, such a refusal was taken for a tankd before
 * proto 3 ("tankd refused hello (too many connections), so it is taken
 * as older ...") and the plan went on to status.
 */
static void
plan_hello_busy(void **state)
{
	static const char *const replies[] = {
		"err too many connections\n",
		"ok state=idle time_scale=1000 names=speed units=m/s\n",
		NULL,
	};
	char plan[200], argv2[200], reqs[2048];
	const char *argv[] = { "tank", "plan", argv2, NULL };
	static struct run r;
	FILE *f;

	(void)state;
	snprintf(plan, sizeof plan, "%s/plan.csv", dir);
	snprintf(argv2, sizeof argv2, "%s", plan);
	assert_non_null(f = fopen(plan, "w"));
	fprintf(f, "run,speed_mps,wait_s\n1,1.5,0\n");
	fclose(f);
	peer_let_finish = 1;
	tank_run(peer_script(replies), &r, argv);
	peer_let_finish = 0;
	snprintf(plan, sizeof plan, "%s/reqs", dir);
	slurp(plan, reqs, sizeof reqs);
	assert_int_equal(r.status, 1);
	assert_string_equal(r.err, "tank: plan: too many connections\n");
	/*
	 * Nothing after hello, then tank's close, which the peer logs as an
	 * empty line (a read of nothing).  The peer has finished (tank_run),
	 * so a request tank sent without waiting for its reply is in the log:
	 * with the empty line optional (ea52cdb), a peer killed before it read
	 * one passed.
	 */
	assert_string_equal(reqs, "hello\n\n");
}

/*
 * A peer that answers run start late: it reads the run start on the first
 * connection and holds its reply until tank asks status on a second one
 * (tank's reply timeout, TANK_REPLY_TIMEOUT_S, passed); then it sends the
 * run start's reply first and status's after it, state=recording, as
 * tankd does (one thread: the reply it sent before it read the status
 * request is in tank's socket by the time status is answered).
 */
static pid_t
peer_late_reply(void)
{
	static const char start_ok[] = "ok run=5 seq=1 session=1 kind=run duration_s=0\n";
	static const char status_ok[] = "ok state=recording run=5 seq=1 kind=run names=speed "
	    "units=m/s\n";
	pid_t pid;
	int fd, c1, c2;

	fd = peer_listen(2);
	if ((pid = fork()) == 0) {
		char ch;

		if ((c1 = accept(fd, NULL, NULL)) < 0)
			_exit(2);
		while (read(c1, &ch, 1) == 1 && ch != '\n')
			;
		if ((c2 = accept(fd, NULL, NULL)) < 0)
			_exit(2);
		while (read(c2, &ch, 1) == 1 && ch != '\n')
			;
		if (write(c1, start_ok, sizeof start_ok - 1) != (ssize_t)(sizeof start_ok - 1) ||
		    write(c2, status_ok, sizeof status_ok - 1) != (ssize_t)(sizeof status_ok - 1))
			_exit(3);
		/* hold both open: tank must not need a hang-up to read what came */
		pause();
		_exit(0);
	}
	close(fd);
	return pid;
}

/*
 * Run start's reply came after tank's timeout but before status's answer:
 * tank said "no reply from tankd in 0.2 s; tankd says state recording (run
 * 5)" and exited 1 with the reply unread in its socket, and the run it
 * had started recorded on (tank plan stopped there).  It now reads it.
 */
static void
run_start_reply_behind_status(void **state)
{
	static const char *const argv[] = { "tank", "run", "start", "--speed", "1", NULL };
	static struct run r;

	(void)state;
	setenv("TANK_REPLY_TIMEOUT_S", "0.2", 1);
	tank_run(peer_late_reply(), &r, argv);
	unsetenv("TANK_REPLY_TIMEOUT_S");
	if (r.status != 0)
		fail_msg("run start: exit %d, stderr '%s'", r.status, r.err);
	assert_string_equal(r.out, "run 5 (seq 1, run) started\n");
	assert_string_equal(r.err, "");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(missing_fields, setup, teardown),
		cmocka_unit_test_setup_teardown(run_scans_without_length, setup, teardown),
		cmocka_unit_test_setup_teardown(refused_value_exits_2, setup, teardown),
		cmocka_unit_test_setup_teardown(dies_mid_reply, setup, teardown),
		cmocka_unit_test_setup_teardown(malformed, setup, teardown),
		cmocka_unit_test_setup_teardown(long_reply, setup, teardown),
		cmocka_unit_test_setup_teardown(plan_waits_by_id, setup, teardown),
		cmocka_unit_test_setup_teardown(plan_older_tankd, setup, teardown),
		cmocka_unit_test_setup_teardown(plan_hello_refused, setup, teardown),
		cmocka_unit_test_setup_teardown(plan_hello_busy, setup, teardown),
		cmocka_unit_test_setup_teardown(run_start_reply_behind_status, setup, teardown),
	};

	signal(SIGPIPE, SIG_IGN);
	return cmocka_run_group_tests(tests, NULL, NULL);
}
