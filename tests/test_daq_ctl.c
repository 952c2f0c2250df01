/*
 * test_daq_ctl.c - tankd's control socket against bad clients: every bad
 * message gets one "err ..." line naming what was wrong (the command,
 * key or limit), the daemon keeps running, and nothing already stored
 * changes.  When run as root it also checks the SO_PEERCRED gate: a
 * process that may open the socket file (through a supplementary group)
 * but is neither root, tankd's user nor of the socket's group by its
 * credentials is refused.
 *
 * A run start while a session new is still being stored is refused, not
 * put in the old session.
 *
 * The status reply of a tankd at the config's limits (16 channels of
 * 31-character names, calibrated channels among them) is whole: every
 * name, unit and value, on one line longer than a request may be.
 *
 * Runs $BIN/tankd (runtests sets BIN and TOP) with the sim source.
 */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[128], sock[200], dbpath[200], conf[200];
static pid_t tankd;
/* the [channel] sections start() writes */
static const char *channels = "[channel speed]\nchannel = 0\nquantity = speed\n"
    "[channel drag]\nchannel = 1\nquantity = drag\n";

static int
connect_sock(void)
{
	struct sockaddr_un sa;
	int fd;

	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	snprintf(sa.sun_path, sizeof sa.sun_path, "%.107s", sock);
	if ((fd = socket(AF_UNIX, SOCK_STREAM, 0)) < 0)
		return -1;
	if (connect(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
		close(fd);
		return -1;
	}
	return fd;
}

/* Send raw bytes, read one reply line (5 s at most) into out. */
static int
exchange(const void *msg, size_t len, char *out, size_t outlen)
{
	struct pollfd pfd;
	size_t n = 0;
	ssize_t r;
	int fd = connect_sock();

	out[0] = '\0';
	if (fd < 0)
		return -1;
	/*
	 * A refused peer may find the connection closed before it sends; the
	 * refusal is still there to read.
	 */
	(void)send(fd, msg, len, MSG_NOSIGNAL);
	while (n < outlen - 1) {
		pfd.fd = fd;
		pfd.events = POLLIN;
		if (poll(&pfd, 1, 5000) <= 0)
			break;
		if ((r = read(fd, out + n, outlen - 1 - n)) <= 0)
			break;
		n += (size_t)r;
		out[n] = '\0';
		if (memchr(out, '\n', n))
			break;
	}
	close(fd);
	return (int)n;
}

static void
expect(const char *line, const char *want)
{
	char msg[4096], out[2048];
	int n = snprintf(msg, sizeof msg, "%s\n", line);

	exchange(msg, (size_t)n, out, sizeof out);
	if (strncmp(out, want, strlen(want)) != 0 && strstr(out, want) == NULL)
		fail_msg("'%s': got '%s', wanted '%s'", line, out, want);
}

static void
expect_err(const char *line, const char *want)
{
	char msg[4096], out[2048];
	int n = snprintf(msg, sizeof msg, "%s\n", line);

	exchange(msg, (size_t)n, out, sizeof out);
	if (strncmp(out, "err ", 4) != 0 || strstr(out, want) == NULL)
		fail_msg("'%.60s': got '%s', wanted an error with '%s'", line, out, want);
}

static char *
snapshot(void)
{
	sqlite3 *h;
	sqlite3_stmt *st;
	char *s = calloc(1, 1 << 16);
	size_t n = 0;

	assert_int_equal(sqlite3_open_v2(dbpath, &h, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
	sqlite3_busy_timeout(h, 5000);
	assert_int_equal(sqlite3_prepare_v2(h, "SELECT id, status, scan_count, "
	    "(SELECT group_concat(crc32) FROM blocks b WHERE b.run_id = r.id) FROM runs r ORDER BY id",
	    -1, &st, NULL), SQLITE_OK);
	while (sqlite3_step(st) == SQLITE_ROW)
		n += (size_t)snprintf(s + n, (1 << 16) - n, "%lld|%s|%lld|%s\n",
		    (long long)sqlite3_column_int64(st, 0), sqlite3_column_text(st, 1),
		    (long long)sqlite3_column_int64(st, 2), sqlite3_column_text(st, 3));
	sqlite3_finalize(st);
	sqlite3_close(h);
	return s;
}

static int
start(const char *group_line)
{
	const char *bin = getenv("BIN") ? getenv("BIN") : "bin";
	const char *top = getenv("TOP") ? getenv("TOP") : ".";
	char path[400], resp[400];
	FILE *f;
	int i;

	snprintf(dir, sizeof dir, "/tmp/test_daq_ctl.XXXXXX");
	if (mkdtemp(dir) == NULL)
		return -1;
	chmod(dir, 0755);
	snprintf(sock, sizeof sock, "%s/tankd.sock", dir);
	snprintf(dbpath, sizeof dbpath, "%s/tank.db", dir);
	snprintf(conf, sizeof conf, "%s/tankd.conf", dir);
	snprintf(resp, sizeof resp, "%s/tests/data/response.csv", top);
	if ((f = fopen(conf, "w")) == NULL)
		return -1;
	fprintf(f, "[daq]\nsource = sim\nrate_hz = 200\n[storage]\ndatabase = %s\n"
	    "calib_dir = %s/calib\n[control]\nsocket = %s\n%s\n[sim]\nresponse = %s\n"
	    "time_scale = 20\n%s", dbpath, top, sock, group_line, resp, channels);
	fclose(f);
	snprintf(path, sizeof path, "%s/tankd", bin);
	if ((tankd = fork()) == 0) {
		int null = open("/dev/null", 1);
		dup2(null, 2);
		execl(path, "tankd", "-d", "-f", conf, (char *)NULL);
		_exit(127);
	}
	for (i = 0; i < 100; i++) {
		int fd = connect_sock();
		if (fd >= 0) {
			close(fd);
			return 0;
		}
		usleep(50000);
	}
	return -1;
}

static int
stop(void)
{
	int status = -1;
	char cmd[200];

	kill(tankd, SIGTERM);
	waitpid(tankd, &status, 0);
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		return -1;
	return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

static int
setup(void **state)
{
	return start("mode = 0660");
}

static int
teardown(void **state)
{
	return stop();
}

static void
bad_messages(void **state)
{
	char *before, *after, big[3000], out[512];
	char many[2048];
	int k;

	expect("session new tank=t", "ok session=1");
	expect("run start kind=zero duration=0.2", "ok run=1");
	expect("run wait", "ok run=1");
	before = snapshot();

	expect_err("bogus", "unknown command 'bogus'");
	expect_err("run sideways", "unknown command 'run sideways'");
	expect_err("run start speed=abc", "speed: not a number");
	expect_err("run start speed=1 colour=red", "unknown key 'colour'");
	expect_err("run start kind=sideways", "kind");
	expect_err("run start speed=-1", "speed");
	expect_err("run start speed=2 duration=forever", "duration");
	expect_err("session new water=mud", "water");
	expect_err("session new water_temp_c=99", "water_temp_c");
	expect_err("note", "needs text");
	expect_err("run stop", "no run");
	expect_err("run stop status=great", "status");
	expect_err("note text=\"a\001b\"", "control character");
	expect_err("run start note=\"unterminated", "unterminated");
	expect_err("RUN", "bad command word");
	expect_err("run start speed=1 speed=2", "twice");
	snprintf(many, sizeof many, "status");
	for (k = 0; k < 40; k++)
		snprintf(many + strlen(many), sizeof many - strlen(many), " k%d=v", k);
	expect_err(many, "more than");
	/* a NUL inside a line */
	exchange("note text=a\0b\n", 14, out, sizeof out);
	assert_non_null(strstr(out, "NUL"));
	/* a line longer than the limit: refused, connection closed */
	memset(big, 'x', sizeof big - 2);
	memcpy(big, "note text=", 10);
	big[sizeof big - 2] = '\n';
	big[sizeof big - 1] = '\0';
	exchange(big, strlen(big), out, sizeof out);
	assert_non_null(strstr(out, "longer than"));
	/* a client that connects and says nothing, then goes: harmless */
	close(connect_sock());

	/* still alive, nothing stored changed, nothing new stored */
	expect("status", "ok state=idle");
	after = snapshot();
	assert_string_equal(before, after);
	free(before);
	free(after);
}

/* SO_PEERCRED: file access through a supplementary group is not enough. */
static void
peer_credentials(void **state)
{
	struct group *g;
	char line[100], out[256];
	pid_t child;
	int status, pfd[2];

	if (geteuid() != 0)
		skip();
	assert_int_equal(stop(), 0);
	g = getgrgid(0);
	assert_non_null(g);
	snprintf(line, sizeof line, "mode = 0660\ngroup = %s", g->gr_name);
	assert_int_equal(start(line), 0);
	assert_int_equal(pipe(pfd), 0);
	if ((child = fork()) == 0) {
		gid_t groups[1] = { 0 };
		close(pfd[0]);
		if (setgroups(1, groups) != 0 || setgid(65534) != 0 || setuid(65534) != 0)
			_exit(2);
		exchange("status\n", 7, out, sizeof out);
		if (write(pfd[1], out, strlen(out)) < 0)
			_exit(3);
		_exit(0);
	}
	close(pfd[1]);
	memset(out, 0, sizeof out);
	assert_true(read(pfd[0], out, sizeof out - 1) >= 0);
	close(pfd[0]);
	waitpid(child, &status, 0);
	assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	if (strstr(out, "permission denied") == NULL)
		fail_msg("uid 65534 got '%s'", out);
	/* root still gets in */
	expect("status", "ok state=idle");
}

/* A writer slowed to 600 ms a commit, and before it reports a close. */
static int
setup_slow(void **state)
{
	return start("mode = 0660\n[debug]\nwriter_delay_ms = 600");
}

/*
 * While the writer is still storing a stopped run, status says closing,
 * not idle (a client that polls status for the end of a run must not
 * start the next one early); once the stop's own reply has come, idle.
 */
static void
status_while_closing(void **state)
{
	char out[2048];
	struct pollfd pfd;
	size_t n = 0;
	ssize_t r;
	int fd;

	expect("session new tank=t", "ok session=1");
	expect("run start kind=zero", "ok run=1");
	usleep(100000);
	/* the stop from one client, its reply read later */
	assert_true((fd = connect_sock()) >= 0);
	assert_true(send(fd, "run stop\n", 9, MSG_NOSIGNAL) == 9);
	usleep(50000);
	expect("status", "state=closing");
	out[0] = '\0';
	while (n < sizeof out - 1 && memchr(out, '\n', n) == NULL) {
		pfd.fd = fd;
		pfd.events = POLLIN;
		if (poll(&pfd, 1, 10000) <= 0 || (r = read(fd, out + n, sizeof out - 1 - n)) <= 0)
			break;
		n += (size_t)r;
		out[n] = '\0';
	}
	close(fd);
	if (strncmp(out, "ok", 2) != 0)
		fail_msg("run stop: got '%s'", out);
	expect("status", "state=idle");
}

/* Read one reply line on fd (10 s at most) into out. */
static void
read_line(int fd, char *out, size_t len)
{
	struct pollfd pfd;
	size_t n = 0;
	ssize_t r;

	out[0] = '\0';
	while (n < len - 1 && memchr(out, '\n', n) == NULL) {
		pfd.fd = fd;
		pfd.events = POLLIN;
		if (poll(&pfd, 1, 10000) <= 0 || (r = read(fd, out + n, len - 1 - n)) <= 0)
			break;
		n += (size_t)r;
		out[n] = '\0';
	}
}

/*
 * A run start that comes while a session new is queued behind a slow
 * close (the writer sleeps 600 ms after it) is refused ("try again"): it
 * took the old session's id, so the run was stored in the old session and
 * put the writer back there, under the new session's reply.  Once the
 * session is stored a run starts, and its reply names the new session.
 * tankd reads its clients in the order they connected, so the status
 * reply on a third connection comes after the session new was taken.
 */
static void
run_start_during_session_new(void **state)
{
	char out[2048];
	int stop, ses;

	expect("session new tank=t", "ok session=1");
	expect("run start kind=zero", "ok run=1");
	assert_true((stop = connect_sock()) >= 0);
	assert_true(send(stop, "run stop\n", 9, MSG_NOSIGNAL) == 9);
	assert_true((ses = connect_sock()) >= 0);
	assert_true(send(ses, "session new tank=u\n", 19, MSG_NOSIGNAL) == 19);
	expect("status", "state=closing");
	expect_err("run start kind=zero", "a new session is still being stored by the writer; "
	    "try again");
	read_line(stop, out, sizeof out);
	close(stop);
	if (strncmp(out, "ok run=1 ", 9) != 0)
		fail_msg("run stop: got '%s'", out);
	read_line(ses, out, sizeof out);
	close(ses);
	if (strcmp(out, "ok session=2\n") != 0)
		fail_msg("session new: got '%s'", out);
	expect("run start kind=zero", "ok run=2 seq=1 session=2 ");
	expect("status", "session=2 ");
}

/*
 * Read reply lines on fd until want of them have come (10 s for each read
 * at most) into out; the number of lines read.
 */
static int
read_lines(int fd, char *out, size_t len, int want)
{
	struct pollfd pfd;
	size_t n = 0;
	ssize_t r;
	int lines = 0;

	out[0] = '\0';
	while (n < len - 1 && lines < want) {
		pfd.fd = fd;
		pfd.events = POLLIN;
		if (poll(&pfd, 1, 10000) <= 0 || (r = read(fd, out + n, len - 1 - n)) <= 0)
			break;
		out[n + (size_t)r] = '\0';
		for (; r > 0; r--)
			lines += out[n++] == '\n';
	}
	return lines;
}

/*
 * A client that sends several requests in one write, the first one that
 * waits for the writer (session new), gets every reply, in order: the
 * protocol is a line and its reply, and a script through socat or nc
 * writes its lines at once.  tankd read the lines behind a waiting
 * request only with the client's next input, so 'hello' and 'status'
 * were never answered; and a client that then shut its side (socat at
 * the end of its input) lost them: tankd closed it at the end of input.
 * Both ways here; after the replies tankd closes the half-shut one.
 */
static void
lines_behind_a_wait(void **state)
{
	static const char req[] = "session new tank=p\nhello\nstatus\n";
	char out[8192], *l2, *l3;
	int fd, half;

	(void)state;
	for (half = 0; half < 2; half++) {
		assert_true((fd = connect_sock()) >= 0);
		assert_true(send(fd, req, sizeof req - 1, MSG_NOSIGNAL) == (ssize_t)(sizeof req - 1));
		if (half)
			assert_int_equal(shutdown(fd, SHUT_WR), 0);
		if (read_lines(fd, out, sizeof out, 3) != 3)
			fail_msg("%s: got '%s', wanted three replies", half ? "shut" : "open", out);
		assert_true(strncmp(out, "ok session=", 11) == 0);
		assert_non_null(l2 = strchr(out, '\n'));
		assert_true(strncmp(l2 + 1, "ok proto=", 9) == 0);
		assert_non_null(l3 = strchr(l2 + 1, '\n'));
		assert_true(strncmp(l3 + 1, "ok state=idle", 13) == 0);
		if (half) {
			/* the end of input answered: tankd closes the connection */
			struct pollfd pfd = { .fd = fd, .events = POLLIN };
			char c;

			assert_true(poll(&pfd, 1, 10000) == 1);
			assert_int_equal(read(fd, &c, 1), 0);
		}
		close(fd);
	}
	expect("status", "session=2 ");
}

/* 16 channels (DAQ_MAX_CHANNELS) of 31 characters (the longest name): the first three calibrated. */
static char max_channels[4096];

static void
channel_name(int i, char *buf, size_t len)
{
	snprintf(buf, len, "ch%02d_strain_gauge_full_bridge_x", i);
}

static int
setup_max(void **state)
{
	static const char *const rig[3][2] = { { "speed", "speed6-2026-12-12" },
		{ "drag", "lc50n-2026-12-12" }, { "trim", "incl15-2026-12-12" } };
	char name[40];
	size_t n = 0;
	int i;

	for (i = 0; i < 16; i++) {
		channel_name(i, name, sizeof name);
		if (i < 3)
			n += (size_t)snprintf(max_channels + n, sizeof max_channels - n,
			    "[channel %s]\nchannel = %d\nquantity = %s\ncalib = %s\n", name, i,
			    rig[i][0], rig[i][1]);
		else
			n += (size_t)snprintf(max_channels + n, sizeof max_channels - n,
			    "[channel %s]\nchannel = %d\nquantity = strain\n", name, i);
	}
	channels = max_channels;
	return start("mode = 0660");
}

/*
 * The raw status reply at the limits: one line, every name whole and in
 * order, a unit and a value for each, the protocol version that allows a
 * reply longer than a request.
 */
static void
status_max_channels(void **state)
{
	char out[20000], want[2048], name[40], *p, *end;
	size_t n = 0;
	int i, k;

	usleep(300000);	/* a scan read: values= is sent */
	exchange("status\n", 7, out, sizeof out);
	if ((end = strchr(out, '\n')) == NULL)
		fail_msg("status: no whole line in '%.200s'", out);
	assert_true(strncmp(out, "ok state=idle ", 14) == 0);
	for (i = 0; i < 16; i++) {
		channel_name(i, name, sizeof name);
		n += (size_t)snprintf(want + n, sizeof want - n, "%s%s", i ? "," : " names=", name);
	}
	snprintf(want + n, sizeof want - n, " ");
	if (strstr(out, want) == NULL)
		fail_msg("status: names not whole: '%s'", out);
	assert_non_null(strstr(out, " units=m/s,N,deg,V,V,V,V,V,V,V,V,V,V,V,V,V "));
	/* sixteen values, the last field of the line */
	assert_non_null(p = strstr(out, " values="));
	for (k = 0; p < end; p++)
		k += *p == ',';
	assert_int_equal(k, 15);
	print_message("# status reply of %d bytes\n", (int)(end - out) + 1);
	expect("hello", "ok proto=3 ");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(bad_messages, setup, teardown),
		cmocka_unit_test_setup_teardown(peer_credentials, setup, teardown),
		cmocka_unit_test_setup_teardown(status_while_closing, setup_slow, teardown),
		cmocka_unit_test_setup_teardown(run_start_during_session_new, setup_slow, teardown),
		cmocka_unit_test_setup_teardown(status_max_channels, setup_max, teardown),
		cmocka_unit_test_setup_teardown(lines_behind_a_wait, setup, teardown),
	};

	signal(SIGPIPE, SIG_IGN);
	return cmocka_run_group_tests(tests, NULL, NULL);
}
