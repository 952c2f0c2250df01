/*
 * log.c - stderr/syslog logging for tankd and tank (see log.h).
 *
 * Messages are formatted into a local buffer and written with one call so
 * that lines from the reader and writer threads never interleave mid-line.
 */
#include "common/log.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <syslog.h>

static const char *log_prog = "towtank";
static int log_dest = LOG_TO_STDERR;
static int log_verb;

void
log_init(const char *progname, int dest, int verbose)
{
	log_prog = progname;
	log_dest = dest;
	log_verb = verbose;
	if (dest == LOG_TO_SYSLOG)
		openlog(progname, LOG_PID | LOG_NDELAY, LOG_DAEMON);
}

void
log_reopen(void)
{
	if (log_dest == LOG_TO_SYSLOG) {
		closelog();
		openlog(log_prog, LOG_PID | LOG_NDELAY, LOG_DAEMON);
	}
}

int
log_verbose(void)
{
	return log_verb;
}

/*
 * A line may carry an error naming a file (util_err_str's text, a path of
 * up to PATH_MAX): 1024 bytes cut a deep path short in the log.
 */
#define LOG_LINE_MAX (PATH_MAX + 1024)

void
vlog(int pri, const char *fmt, va_list ap)
{
	char msg[LOG_LINE_MAX];

	vsnprintf(msg, sizeof msg, fmt, ap);
	if (log_dest == LOG_TO_SYSLOG)
		syslog(pri, "%s", msg);
	else
		fprintf(stderr, "%s: %s\n", log_prog, msg);
}

static void __attribute__((format(printf, 3, 0)))
log_errno(int pri, int err, const char *fmt, va_list ap)
{
	char msg[LOG_LINE_MAX];

	vsnprintf(msg, sizeof msg, fmt, ap);
	if (log_dest == LOG_TO_SYSLOG)
		syslog(pri, "%s: %s", msg, strerror(err));
	else
		fprintf(stderr, "%s: %s: %s\n", log_prog, msg, strerror(err));
}

void
log_warn(const char *fmt, ...)
{
	int err = errno;
	va_list ap;

	va_start(ap, fmt);
	log_errno(LOG_WARNING, err, fmt, ap);
	va_end(ap);
}

void
log_warnx(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vlog(LOG_WARNING, fmt, ap);
	va_end(ap);
}

void
log_info(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vlog(LOG_INFO, fmt, ap);
	va_end(ap);
}

void
log_debug(const char *fmt, ...)
{
	va_list ap;

	if (!log_verb)
		return;
	va_start(ap, fmt);
	vlog(LOG_DEBUG, fmt, ap);
	va_end(ap);
}

void
fatal(const char *fmt, ...)
{
	int err = errno;
	va_list ap;

	va_start(ap, fmt);
	log_errno(LOG_CRIT, err, fmt, ap);
	va_end(ap);
	exit(1);
}

void
fatalx(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vlog(LOG_CRIT, fmt, ap);
	va_end(ap);
	exit(1);
}
