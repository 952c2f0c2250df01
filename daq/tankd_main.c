/*
 * tankd_main.c - the towtank acquisition daemon's command line, in the
 * shape of OpenBSD's ntpd:
 *
 *   tankd [-dnv] [-f file]
 *
 *   -d       stay in the foreground and log to stderr (else daemonise, syslog)
 *   -f file  the configuration (default /etc/towtank/tankd.conf)
 *   -n       check the configuration (and what it refers to) and exit
 *   -v       verbose logging
 *
 * Everything else is in daemon.c; this file only turns the command line
 * and the config into a call of tankd_run.
 *
 * Without -d the parent waits for the daemon to say it is up (a pipe,
 * as ntpd's parent does): the child writes "ok" once the database, its
 * lock, the socket and the source are open, or the error that stopped
 * it; the parent prints that error on stderr and exits 1, or exits 0.
 * Before, daemon(3) returned at once, so a refused start-up (a foreign
 * database, the file held by another tankd) went to syslog alone and
 * tankd exited 0.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/log.h"
#include "common/util.h"
#include "daq/config.h"
#include "daq/tankd.h"

#define TANKD_CONF "/etc/towtank/tankd.conf"

static void __attribute__((noreturn))
usage(void)
{
	fprintf(stderr, "usage: tankd [-dnv] [-f file]\n");
	exit(2);
}

/*
 * The parent's side: what the child said, up to its newline (a process
 * the child started may hold the pipe open past its word, so EOF is not
 * awaited), then its exit status.  Nothing said at all: the child died
 * first (a signal, a fatal()); its status is all there is.
 */
static int
daemon_wait(int fd, pid_t pid)
{
	char buf[UTIL_ERR_STR_LEN + 16];
	size_t n = 0;
	ssize_t r;
	int st;

	/* cppcheck-suppress uninitvar ; memchr reads the n bytes read, none at first */
	while (n < sizeof buf - 1 && memchr(buf, '\n', n) == NULL) {
		r = read(fd, buf + n, sizeof buf - 1 - n);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		n += (size_t)r;
	}
	buf[n] = '\0';
	buf[strcspn(buf, "\n")] = '\0';
	if (strcmp(buf, "ok") == 0)
		return 0;
	if (buf[0]) {
		fprintf(stderr, "tankd: %s\n", buf);
		return 1;
	}
	if (waitpid(pid, &st, 0) == pid && WIFSIGNALED(st))
		fprintf(stderr, "tankd: the daemon was killed by signal %d during start-up\n",
		    WTERMSIG(st));
	else
		fprintf(stderr, "tankd: the daemon stopped during start-up (see syslog)\n");
	return 1;
}

/*
 * daemon(3) with a word back: fork; in the parent, the exit status
 * daemon_wait makes of the daemon's answer (returned, not exit()ed, so
 * main frees what it holds: LeakSanitizer counted the config as leaked);
 * in the child (a new session, in /, its stdio on /dev/null) -1 and
 * *ready_fd the pipe's write end, close-on-exec so that no program the
 * source starts keeps it.  The database's flock is taken later, by the
 * child, so it stays with the daemon.
 */
static int
daemon_start(int *ready_fd)
{
	int fds[2], nul;
	pid_t pid;

	/* one thread yet: pipe then FD_CLOEXEC leaves no window for an exec */
	if (pipe(fds) != 0 || fcntl(fds[0], F_SETFD, FD_CLOEXEC) != 0 ||
	    fcntl(fds[1], F_SETFD, FD_CLOEXEC) != 0)
		fatal("pipe");
	if ((pid = fork()) < 0)
		fatal("fork");
	if (pid > 0) {
		close(fds[1]);
		return daemon_wait(fds[0], pid);
	}
	close(fds[0]);
	/* the parent may be gone (killed) when the child speaks: an error, not a signal */
	signal(SIGPIPE, SIG_IGN);
	if (setsid() < 0 || chdir("/") != 0)
		fatal("daemon");
	if ((nul = open("/dev/null", O_RDWR)) < 0)
		fatal("/dev/null");
	if (dup2(nul, STDIN_FILENO) < 0 || dup2(nul, STDOUT_FILENO) < 0 ||
	    dup2(nul, STDERR_FILENO) < 0)
		fatal("dup2");
	if (nul > STDERR_FILENO)
		close(nul);
	*ready_fd = fds[1];
	return -1;
}

int
main(int argc, char **argv)
{
	const char *conf = TANKD_CONF;
	struct daq_config *cfg;
	struct util_err e;
	char buf[UTIL_ERR_STR_LEN];
	int ch, fg = 0, check = 0, verbose = 0, ready_fd = -1;

	/*
	 * Started with stdin or stdout closed (a service manager, a cron job),
	 * the start-up pipe's ends were fds 0 and 1, and daemon_start's dup2
	 * of /dev/null over them closed the write end: the starter waited for
	 * a daemon that was up, forever; in the foreground the database's lock
	 * took fd 0.
	 */
	if (util_stdio_guard() != 0) {
		fprintf(stderr, "tankd: cannot open /dev/null for a closed standard stream\n");
		return 1;
	}
	/* as every tank command: --help is an answer, not a usage error (it said "invalid option -- '-'") */
	if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
		printf("usage: tankd [-dnv] [-f file]     (default file %s)\n"
		    "  -d  foreground, logs on stderr (else daemon, syslog)\n"
		    "  -n  check the config and what it names (calibrations, socket group, the "
		    "source: board, sim table or recording, the database's and socket's "
		    "directories), exit\n"
		    "  -v  verbose\n", TANKD_CONF);
		return util_stdout_close("tankd", 0);
	}
	while ((ch = getopt(argc, argv, "df:nv")) != -1) {
		switch (ch) {
		case 'd': fg = 1; break;
		case 'f': conf = optarg; break;
		case 'n': check = 1; break;
		case 'v': verbose++; break;
		default: usage();
		}
	}
	if (optind != argc)
		usage();
	log_init("tankd", LOG_TO_STDERR, verbose);
	if ((cfg = malloc(sizeof *cfg)) == NULL)
		fatalx("out of memory");
	util_err_clear(&e);
	if (daq_config_load(conf, cfg, &e) != 0 || (check && tankd_check(cfg, &e) != 0)) {
		fprintf(stderr, "tankd: %s\n", util_err_str(&e, buf, sizeof buf));
		free(cfg);
		return 1;
	}
	if (check) {
		fprintf(stderr, "tankd: %s: configuration OK (%d channel%s, source %s)\n", conf,
		    cfg->nch, util_plural_s(cfg->nch), daq_source_name(cfg->source));
		free(cfg);
		return 0;
	}
	if (!fg) {
		/* the parent's status once the daemon has said it is up (or why not) */
		if ((ch = daemon_start(&ready_fd)) >= 0) {
			free(cfg);
			return ch;
		}
		log_init("tankd", LOG_TO_SYSLOG, verbose);
	}
	ch = tankd_run(cfg, ready_fd);
	free(cfg);
	return ch;
}
