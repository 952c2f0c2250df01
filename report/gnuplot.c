/*
 * gnuplot.c - fork/exec gnuplot with its script on a socket (see gnuplot.h).
 *
 * Why a socket pair rather than a pipe: a gnuplot that dies early would
 * make the next write raise SIGPIPE and kill tank; send() with
 * MSG_NOSIGNAL turns that into EPIPE without touching the process's
 * signal dispositions.  Standard error goes to an anonymous temporary
 * file, not a second pipe, so a chatty gnuplot can never dead-lock against
 * us while we are still writing its script.
 *
 * Why -d and LC_ALL=C.UTF-8: the figures must not depend on who runs the
 * report.  gnuplot reads ~/.gnuplot and the system gnuplotrc first, and one
 * line there ("set decimalsign locale", under de_DE) made it read the
 * data blocks' 0.0023 as 0 and draw every R/W at zero on comma ticks; -d
 * (--default-settings) reads neither.  The scripts are UTF-8 (degree signs,
 * Fn_vol): under LC_ALL=C gnuplot warned, figure by figure, that iconv
 * failed to convert the degree sign; LC_ALL=C.UTF-8 gives it the script's
 * own charset and a point for a decimal sign whatever the caller's locale.
 */
#include "report/gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/util.h"

extern char **environ;

/*
 * The caller's environment with LC_ALL=C.UTF-8 in place of any LC_ALL, in
 * a malloc'd array whose strings are the caller's (NULL if out of memory):
 * built before fork, so the child only calls exec.
 */
static char **
child_env(void)
{
	static char lc_all[] = "LC_ALL=C.UTF-8";
	size_t n = 0, k = 0, i;
	char **env;

	while (environ[n] != NULL)
		n++;
	if ((env = malloc((n + 2) * sizeof *env)) == NULL)
		return NULL;
	for (i = 0; i < n; i++)
		if (strncmp(environ[i], "LC_ALL=", 7) != 0)
			env[k++] = environ[i];
	env[k++] = lc_all;
	env[k] = NULL;
	return env;
}

/*
 * prog as an absolute file name in file, looked up here, before the fork:
 * the child runs gnuplot inside the report's directory, and a name
 * relative to ours (TANK_GNUPLOT=tools/gp, a PATH entry "tools" or an
 * empty one) was looked up from there by execvp, so an existing
 * TANK_GNUPLOT "could not be run" and a relative PATH entry's gnuplot was
 * passed over for another.  0, or why it is not there: the errno of
 * access() for a name with a '/', ENOENT for a bare name in no directory
 * of PATH (execvp's default path when PATH is unset).
 */
static int
prog_path(const char *prog, char *file, size_t size)
{
	const char *path = getenv("PATH"), *p, *end;
	char cwd[4096];
	struct stat st;
	size_t n;
	int k, rel, cwd_errno = 0;

	/* only a relative name needs it: run from a removed directory, /usr/bin's is still found */
	if (getcwd(cwd, sizeof cwd) == NULL) {
		cwd_errno = errno;
		cwd[0] = '\0';
	}
	if (strchr(prog, '/') != NULL) {
		if (prog[0] != '/' && cwd_errno != 0)
			return cwd_errno;
		k = snprintf(file, size, "%s%s%s", prog[0] == '/' ? "" : cwd,
		    prog[0] == '/' ? "" : "/", prog);
		if (k < 0 || (size_t)k >= size)
			return ENAMETOOLONG;
		return access(file, X_OK) == 0 ? 0 : errno;
	}
	if (path == NULL)
		path = "/bin:/usr/bin";
	for (p = path;; p = end + 1) {
		end = strchr(p, ':');
		n = end ? (size_t)(end - p) : strlen(p);
		/* an empty entry is the working directory, a relative one under it */
		rel = n == 0 || p[0] != '/';
		k = snprintf(file, size, "%s%s%.*s%s%s", rel ? cwd : "", rel ? "/" : "", (int)n, p,
		    n ? "/" : "", prog);
		/* as execvp: a directory or a file without x is passed over */
		if ((!rel || cwd_errno == 0) && k > 0 && (size_t)k < size &&
		    stat(file, &st) == 0 && S_ISREG(st.st_mode) && access(file, X_OK) == 0)
			return 0;
		if (end == NULL)
			return ENOENT;
	}
}

void
gnuplot_quote(FILE *f, const char *s)
{
	size_t len = 2 * strlen(s ? s : "") + 1;
	char *buf = malloc(len);

	if (buf == NULL) {
		fputs("'?'", f);
		return;
	}
	util_gnuplot_text(buf, len, s ? s : "");
	fprintf(f, "'%s'", buf);
	free(buf);
}

static void
first_line(char *dst, size_t len, const char *src)
{
	size_t n = 0;

	/* Skip blank lines and gnuplot's echo of the offending command, and
	 * keep a line that says what went wrong. */
	while (*src == '\n' || *src == ' ')
		src++;
	while (src[n] && src[n] != '\n' && n + 1 < len)
		n++;
	memcpy(dst, src, n);
	dst[n] = '\0';
}

int
gnuplot_run(const char *dir, const char *script, size_t len, char *warn, size_t warn_len,
    struct util_err *err)
{
	const char *prog = getenv("TANK_GNUPLOT");
	int sv[2] = { -1, -1 }, status = 0, rc = -1, devnull;
	FILE *errf = NULL;
	pid_t pid;
	size_t off = 0;
	char text[4096], line[240];
	ssize_t w;
	size_t nerr;
	const char *msg;
	char **env = NULL, *args[3], file[4096 + 256];
	int why;

	if (warn != NULL && warn_len > 0)
		warn[0] = '\0';
	if (prog == NULL || prog[0] == '\0')
		prog = "gnuplot";
	args[0] = (char *)prog;
	args[1] = (char *)"-d";
	args[2] = NULL;
	if ((why = prog_path(prog, file, sizeof file)) != 0) {
		if (strchr(prog, '/') != NULL)
			util_err_set(err, dir, 0, NULL, "cannot run %s (TANK_GNUPLOT): %s", prog,
			    strerror(why));
		else
			util_err_set(err, dir, 0, NULL, "cannot run %s: gnuplot is missing, no "
			    "'%s' in PATH (%s); install it (Debian: gnuplot-nox) or name it in "
			    "TANK_GNUPLOT", prog, prog, getenv("PATH") ? getenv("PATH") : "unset");
		goto out;
	}
	if ((env = child_env()) == NULL) {
		util_err_set(err, dir, 0, NULL, "gnuplot: out of memory");
		goto out;
	}
	if ((errf = tmpfile()) == NULL) {
		util_err_set(err, dir, 0, NULL, "gnuplot: no temporary file: %s", strerror(errno));
		goto out;
	}
	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
		util_err_set(err, dir, 0, NULL, "gnuplot: socketpair: %s", strerror(errno));
		goto out;
	}
	fflush(NULL);
	if ((pid = fork()) < 0) {
		util_err_set(err, dir, 0, NULL, "gnuplot: fork: %s", strerror(errno));
		goto out;
	}
	if (pid == 0) {
		/* Child: only async-signal-safe calls until exec. */
		devnull = open("/dev/null", O_WRONLY);
		if (dup2(sv[1], 0) < 0 || dup2(fileno(errf), 2) < 0 ||
		    (devnull >= 0 && dup2(devnull, 1) < 0) || chdir(dir) != 0)
			_exit(126);
		environ = env;	/* a store, not a call: execvp takes it */
		execvp(file, args);	/* a path: no search, but a script without #! still runs */
		_exit(127);
	}
	close(sv[1]);
	sv[1] = -1;
	while (off < len) {
		w = send(sv[0], script + off, len - off, MSG_NOSIGNAL);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			break;	/* gnuplot went away: its status tells why */
		off += (size_t)w;
	}
	close(sv[0]);
	sv[0] = -1;
	while (waitpid(pid, &status, 0) < 0) {
		if (errno != EINTR) {
			util_err_set(err, dir, 0, NULL, "gnuplot: waitpid: %s", strerror(errno));
			goto out;
		}
	}
	rewind(errf);
	nerr = fread(text, 1, sizeof text - 1, errf);
	text[nerr] = '\0';
	/* gnuplot marks the error line with a caret line; the message follows. */
	msg = strstr(text, "line ");
	first_line(line, sizeof line, msg ? msg : text);
	if (WIFSIGNALED(status)) {
		util_err_set(err, dir, 0, NULL, "%s killed by signal %d%s%s", prog, WTERMSIG(status),
		    line[0] ? ": " : "", line);
		goto out;
	}
	if (WEXITSTATUS(status) == 127 || WEXITSTATUS(status) == 126) {
		/* it is there (prog_path): the directory, or exec of what is there, failed */
		util_err_set(err, dir, 0, NULL, "cannot run %s (exit %d)", file,
		    WEXITSTATUS(status));
		goto out;
	}
	if (WEXITSTATUS(status) != 0) {
		util_err_set(err, dir, 0, NULL, "%s failed (exit %d)%s%s", prog, WEXITSTATUS(status),
		    line[0] ? ": " : "", line);
		goto out;
	}
	if (off < len) {
		util_err_set(err, dir, 0, NULL, "%s exited before reading its whole script", prog);
		goto out;
	}
	if (warn != NULL && warn_len > 0 && nerr > 0)
		first_line(warn, warn_len, text);
	rc = 0;
out:
	if (sv[0] >= 0)
		close(sv[0]);
	if (sv[1] >= 0)
		close(sv[1]);
	if (errf != NULL)
		fclose(errf);
	free(env);
	return rc;
}
