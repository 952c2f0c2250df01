/*
 * test_comedi_daemon.c - tankd's handling of a failing board, end to end:
 * the daemon core (tankd_run) runs in a child process on the comedi
 * source, whose comedilib calls and read(2) are faked at link time
 * (test_comedi_daemon.ldflags).  The fake board streams 1000 scans a
 * second of wall time, then overruns (EPIPE), streams again after the
 * restart, then falls silent, then streams again after the next restart.
 *
 * Expected, and checked in the database: the first run is closed
 * "overrun" with an overrun event and a restart; the second is closed
 * "aborted" with a silence event and a restart; a third run of 0.5 s
 * records exactly its 500 scans; SIGTERM ends the daemon with status 0.
 *
 * The same board under daq.on_overrun = stop (overrun_stop): the run is
 * closed "overrun" with an overrun and a "stop" event, no restart; tankd
 * answers, idle, with the command stopped (no scans arrive); the next
 * run start starts the command ("start" event) and that run records
 * exactly its 500 scans, its calm-water wait including the time stopped.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <comedilib.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/util.h"
#include "daq/config.h"
#include "daq/tankd.h"
#include "tests/fake_comedi.h"

/* ---- the fake board (lives in the child) ---- */

static int pfd[2];
static int phase;		/* 0 stream, overrun at 0.6 s; 1 stream, silent at 0.6 s; 2 silent; 3 stream */
/* the phase each comedi_command starts (the last repeats); set before the fork */
static const int *script;
static int nscript;
static double t0;
static int64_t produced;
static char fake_dev;
static comedi_range fake_range = { -10.0, 10.0, UNIT_volt };
/*
 * The most bytes a read asked the board for: tankd reads a live source
 * at most 1024 scans at a time (READ_LIVE_SCANS in daemon.c; 4 bytes a
 * scan here), which bounds the memory its read buffers take; before, it
 * asked for 4096 (16384 bytes).  The child exits READ_TOO_LARGE when a
 * read asked for more (daemon_stop says so).
 */
#define READ_MAX_BYTES (1024 * 4)
#define READ_TOO_LARGE 77
static size_t read_asked_max;

static void
readable(int yes)
{
	char b;

	/* the pipe holds one byte while the board has data, none while it is silent */
	if (yes)
		(void)!write(pfd[1], "x", 1);
	else
		while (__real_read(pfd[0], &b, 1) == 1)
			;
}

ssize_t
__wrap_read(int fd, void *buf, size_t n)
{
	double el = util_mono_s() - t0;
	int64_t due, k, m;
	sampl_t *s = buf;

	if (fd != pfd[0])
		return __real_read(fd, buf, n);
	if (n > read_asked_max)
		read_asked_max = n;
	if (phase == 0 && el > 0.6) {
		errno = EPIPE;
		return -1;
	}
	if (phase == 1 && el > 0.6) {
		phase = 2;
		readable(0);
	}
	if (phase == 2) {
		errno = EAGAIN;
		return -1;
	}
	due = (int64_t)(el * 1000.0);
	m = due - produced;
	if (m > (int64_t)(n / 4))
		m = (int64_t)(n / 4);
	if (m <= 0) {
		/* a real fd would not poll readable now: do not let the loop spin */
		usleep(2000);
		errno = EAGAIN;
		return -1;
	}
	for (k = 0; k < m; k++) {
		s[2 * k] = (sampl_t)(1000 + (produced + k) % 5000);
		s[2 * k + 1] = (sampl_t)(2000 + (produced + k) % 7000);
	}
	produced += m;
	return (ssize_t)(m * 4);
}

comedi_t *__wrap_comedi_open(const char *fn) { return (comedi_t *)&fake_dev; }
int __wrap_comedi_close(comedi_t *it) { return 0; }
int __wrap_comedi_get_subdevice_type(comedi_t *it, unsigned int s) { return COMEDI_SUBD_AI; }
int __wrap_comedi_get_subdevice_flags(comedi_t *it, unsigned int s) { return SDF_CMD_READ | SDF_READABLE; }
lsampl_t __wrap_comedi_get_maxdata(comedi_t *it, unsigned int s, unsigned int ch) { return 0xffff; }
comedi_range *__wrap_comedi_get_range(comedi_t *it, unsigned int s, unsigned int ch, unsigned int r) { return &fake_range; }

int
__wrap_comedi_get_cmd_generic_timed(comedi_t *it, unsigned int s, comedi_cmd *cmd,
    unsigned int nch, unsigned int ns)
{
	memset(cmd, 0, sizeof *cmd);
	cmd->start_src = TRIG_NOW;
	cmd->scan_begin_src = TRIG_TIMER;
	cmd->scan_begin_arg = ns;
	cmd->convert_src = TRIG_TIMER;
	cmd->convert_arg = ns / nch;
	cmd->scan_end_src = TRIG_COUNT;
	cmd->scan_end_arg = nch;
	cmd->stop_src = TRIG_COUNT;
	cmd->stop_arg = 2;
	return 0;
}

int __wrap_comedi_command_test(comedi_t *it, comedi_cmd *cmd) { return 0; }

int
__wrap_comedi_command(comedi_t *it, comedi_cmd *cmd)
{
	static int calls;

	phase = script[calls < nscript ? calls : nscript - 1];
	calls++;
	t0 = util_mono_s();
	produced = 0;
	readable(1);
	return 0;
}

int __wrap_comedi_cancel(comedi_t *it, unsigned int s) { return 0; }
int __wrap_comedi_fileno(comedi_t *it) { return pfd[0]; }
int __wrap_comedi_set_buffer_size(comedi_t *it, unsigned int s, unsigned int size) { return (int)size; }
char *__wrap_comedi_get_default_calibration_path(comedi_t *it) { return NULL; }
int __wrap_comedi_errno(void) { return 0; }
const char *__wrap_comedi_strerror(int e) { return "fake"; }

/* ---- the test (parent) ---- */

static char dir[64], sock[128], db[128];
static pid_t child = -1;	/* the daemon, until daemon_stop reaped it */

static int
call(const char *line, char *out, size_t len)
{
	struct sockaddr_un sa;
	struct pollfd p;
	size_t n = 0;
	ssize_t r;
	int fd;

	memset(&sa, 0, sizeof sa);
	sa.sun_family = AF_UNIX;
	snprintf(sa.sun_path, sizeof sa.sun_path, "%.107s", sock);
	out[0] = '\0';
	if ((fd = socket(AF_UNIX, SOCK_STREAM, 0)) < 0)
		return -1;
	if (connect(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
		close(fd);
		return -1;
	}
	(void)!write(fd, line, strlen(line));
	(void)!write(fd, "\n", 1);
	while (n < len - 1) {
		p.fd = fd;
		p.events = POLLIN;
		if (poll(&p, 1, 10000) <= 0)
			break;
		if ((r = read(fd, out + n, len - 1 - n)) <= 0)
			break;
		n += (size_t)r;
		out[n] = '\0';
		if (strchr(out, '\n'))
			break;
	}
	close(fd);
	return 0;
}

static void
expect(const char *line, const char *want)
{
	char out[1100];

	call(line, out, sizeof out);
	if (strstr(out, want) == NULL)
		fail_msg("'%s': got '%s', wanted '%s'", line, out, want);
}

static long long
q(sqlite3 *h, const char *sql)
{
	sqlite3_stmt *st;
	long long v = -1;

	assert_int_equal(sqlite3_prepare_v2(h, sql, -1, &st, NULL), SQLITE_OK);
	if (sqlite3_step(st) == SQLITE_ROW)
		v = sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	return v;
}

/* The value of KEY in a status reply ("" when absent). */
static void
status_val(const char *key, char *val, size_t len)
{
	char out[1100], want[64];
	const char *p;
	size_t n = 0;

	call("status", out, sizeof out);
	snprintf(want, sizeof want, " %s=", key);
	val[0] = '\0';
	if ((p = strstr(out, want)) == NULL)
		return;
	for (p += strlen(want); *p && *p != ' ' && *p != '\n' && n + 1 < len; p++)
		val[n++] = *p;
	val[n] = '\0';
}

/* A tankd on the fake board in a child, with extra [daq] lines; returns its pid. */
static pid_t
daemon_start(const char *daq_extra, const int *phases, int nphases)
{
	struct daq_config cfg;
	struct util_err e;
	char text[1024], out[1100];
	pid_t pid;
	int i;

	snprintf(dir, sizeof dir, "/tmp/test_comedi_daemon.XXXXXX");
	assert_non_null(mkdtemp(dir));
	snprintf(sock, sizeof sock, "%s/s", dir);
	snprintf(db, sizeof db, "%s/t.db", dir);
	snprintf(text, sizeof text, "[daq]\nsource = comedi\ndevice = /dev/fake\nrate_hz = 1000\n"
	    "silence_timeout_s = 0.3\ncommit_interval_s = 0.1\n%s[storage]\ndatabase = %s\n"
	    "[control]\nsocket = %s\n[channel speed]\nchannel = 0\nquantity = speed\n"
	    "[channel drag]\nchannel = 1\nquantity = drag\n", daq_extra, db, sock);
	assert_int_equal(daq_config_parse(text, "fake.conf", &cfg, &e), 0);
	script = phases;
	nscript = nphases;
	assert_int_equal(pipe(pfd), 0);
	fcntl(pfd[0], F_SETFL, O_NONBLOCK);
	if ((pid = fork()) == 0) {
		int null = open("/dev/null", O_WRONLY);
		if (getenv("TEST_VERBOSE") == NULL)
			dup2(null, 2);
		int rc = tankd_run(&cfg, -1);

		_exit(rc == 0 && read_asked_max > READ_MAX_BYTES ? READ_TOO_LARGE : rc);
	}
	child = pid;
	for (i = 0; i < 100 && call("hello", out, sizeof out) != 0; i++)
		usleep(50000);
	return pid;
}

/* SIGTERM: tankd must end with status 0. */
static void
daemon_stop(pid_t pid)
{
	int status;

	kill(pid, SIGTERM);
	waitpid(pid, &status, 0);
	child = -1;
	assert_true(WIFEXITED(status));
	if (WEXITSTATUS(status) == READ_TOO_LARGE)
		fail_msg("tankd asked the board for more than %d bytes (1024 scans) in a read",
		    READ_MAX_BYTES);
	assert_int_equal(WEXITSTATUS(status), 0);
	close(pfd[0]);
	close(pfd[1]);
}

/* After a failed check too: no daemon left running, no directory left behind. */
static int
teardown(void **state)
{
	char cmd[128];

	if (child > 0) {
		kill(child, SIGKILL);
		waitpid(child, NULL, 0);
		child = -1;
	}
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	return system(cmd) == 0 ? 0 : -1;
}

static void
failing_board(void **state)
{
	/* start, restart after the overrun, restart after the silence */
	static const int phases[] = { 0, 1, 3 };
	sqlite3 *h;
	pid_t pid;

	/* the default policy, restart, as the key left out gives it */
	pid = daemon_start("", phases, 3);
	expect("session new tank=fake", "ok session=1");
	/* 1: the board overruns 0.6 s after its start */
	expect("run start speed=1", "ok run=1");
	expect("run wait", "status=overrun");
	expect("status", "acquisition=running");
	/* 2: after the restart it streams 0.6 s, then falls silent */
	expect("run start speed=1", "ok run=2");
	expect("run wait", "status=aborted");
	/* 3: restarted again, it records a run of exactly 0.5 s */
	expect("run start speed=1 duration=0.5", "ok run=3");
	expect("run wait", "status=ok scans=500 lost=0");
	daemon_stop(pid);

	assert_int_equal(sqlite3_open(db, &h), SQLITE_OK);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE run_id = 1 AND kind = 'overrun'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE run_id = 2 AND kind = 'silence'"), 1);
	/* the data's return is said once, not at every read after it */
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind = 'silence' AND "
	    "detail = 'data flow again'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind = 'restart' AND detail LIKE "
	    "'%after an overrun%'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind = 'restart' AND detail LIKE "
	    "'%after silence%'"), 1);
	/* restart never stops the command nor waits for a run start to start it */
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind IN ('stop', 'start')"), 0);
	assert_int_equal(q(h, "SELECT count(*) FROM runs WHERE id = 1 AND status = 'overrun'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM runs WHERE id = 2 AND status = 'aborted'"), 1);
	/* what the runs count is what is stored, for every run */
	assert_int_equal(q(h, "SELECT count(*) FROM runs r WHERE scan_count != (SELECT sum(n) FROM "
	    "blocks b WHERE b.run_id = r.id AND channel_idx = 1)"), 0);
	assert_true(q(h, "SELECT scan_count FROM runs WHERE id = 1") > 100);
	assert_int_equal(q(h, "SELECT scan_count FROM runs WHERE id = 3"), 500);
	sqlite3_close(h);
}

static void
overrun_stop(void **state)
{
	/* start (overruns at 0.6 s), then the start the next run asks for */
	static const int phases[] = { 0, 3 };
	char s0[32], s1[32], acq[32];
	sqlite3 *h;
	pid_t pid;

	pid = daemon_start("on_overrun = stop\n", phases, 2);
	expect("session new tank=fake", "ok session=1");
	expect("run start speed=1", "ok run=1");
	expect("run wait", "status=overrun");
	/* idle, answering, the command stopped: the stream does not move */
	expect("status", "state=idle");
	status_val("acquisition", acq, sizeof acq);
	assert_string_equal(acq, "stopped");
	status_val("stream_s", s0, sizeof s0);
	usleep(500000);
	status_val("stream_s", s1, sizeof s1);
	assert_true(s0[0] != '\0');
	assert_string_equal(s0, s1);
	/* the next run starts the command and records */
	expect("run start speed=1 duration=0.5", "ok run=2");
	expect("run wait", "status=ok scans=500 lost=0");
	status_val("acquisition", acq, sizeof acq);
	assert_string_equal(acq, "running");
	daemon_stop(pid);

	assert_int_equal(sqlite3_open(db, &h), SQLITE_OK);
	assert_int_equal(q(h, "SELECT count(*) FROM runs WHERE id = 1 AND status = 'overrun'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE run_id = 1 AND kind = 'overrun'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE run_id = 1 AND kind = 'stop' AND "
	    "detail LIKE '%stopped by configuration (daq.on_overrun = stop)%'"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind = 'restart' AND detail LIKE "
	    "'%overrun%'"), 0);
	/* one start, after the stop (it was run 2's go-ahead) */
	assert_int_equal(q(h, "SELECT count(*) FROM events WHERE kind = 'start' AND detail LIKE "
	    "'%on_overrun = stop%' AND id > (SELECT id FROM events WHERE run_id = 1 AND kind = "
	    "'stop')"), 1);
	assert_int_equal(q(h, "SELECT count(*) FROM runs WHERE id = 2 AND status = 'ok'"), 1);
	assert_int_equal(q(h, "SELECT scan_count FROM runs WHERE id = 2"), 500);
	assert_int_equal(q(h, "SELECT count(*) FROM runs r WHERE scan_count != (SELECT sum(n) FROM "
	    "blocks b WHERE b.run_id = r.id AND channel_idx = 1)"), 0);
	/* the wait before run 2 counts the 0.5 s slept above while the command was stopped */
	assert_int_equal(q(h, "SELECT count(*) FROM runs WHERE id = 2 AND wait_s >= 0.5"), 1);
	sqlite3_close(h);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_teardown(failing_board, teardown),
		cmocka_unit_test_teardown(overrun_stop, teardown),
	};

	signal(SIGPIPE, SIG_IGN);
	return cmocka_run_group_tests(tests, NULL, NULL);
}
