/*
 * tank_main.c - the `tank` command: one entry point for lab staff and
 * designers, dispatching to subcommands (see cli.h).
 *
 * `tank` talks to a running tankd over its control socket for live work
 * (session, run, note, status, plan, monitor) and opens the database file
 * directly for everything that only reads or rewrites stored data, so a
 * recorded session can be reduced and reported on any machine.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli/cli.h"
#include "common/log.h"
#include "common/util.h"

struct command {
	const char *name;
	int (*fn)(int, char **);
	const char *summary;
};

static const struct command commands[] = {
	{ "session", cmd_session, "start a test session (tankd)" },
	{ "run", cmd_run, "start or stop a run (tankd)" },
	{ "note", cmd_note, "add an operator note to the session (tankd)" },
	{ "status", cmd_status, "show the daemon's state (tankd)" },
	{ "plan", cmd_plan, "execute a test plan: zero, run, wait for calm water (tankd)" },
	{ "monitor", cmd_monitor, "live view of the channels (tankd)" },
	{ "runs", cmd_runs, "list the runs stored in a database" },
	{ "export", cmd_export, "export a run in engineering units as CSV" },
	{ "replay", cmd_replay, "replay a recorded session into another database" },
	{ "calib", cmd_calib, "fit, list, show, re-apply and check calibrations" },
	{ "reduce", cmd_reduce, "reduce the runs of a session (steady window, means, U)" },
	{ "window", cmd_window, "set a run's steady window by hand" },
	{ "report", cmd_report, "write the validation report of a session" },
	{ "predict", cmd_predict, "predict trim and resistance of a vehicle" },
	{ "aero", cmd_aero, "wing section and wing aerodynamics in ground effect" },
};

const char *
cli_db_path(const char *opt)
{
	const char *env;

	if (opt != NULL && opt[0] != '\0')
		return opt;
	if ((env = getenv("TANK_DB")) != NULL && env[0] != '\0')
		return env;
	return TANK_DEFAULT_DB;
}

int
cli_opt_id(const char *cmd, const char *opt, const char *arg, long *out)
{
	long v;

	if (util_parse_long(arg, &v) != 0 || v < 1) {
		fprintf(stderr, "%s: --%s: expected a whole number >= 1, got '%s'\n", cmd, opt, arg);
		return 2;
	}
	*out = v;
	return 0;
}

int
cli_opt_days(const char *cmd, const char *opt, const char *arg, double *out)
{
	double v;

	if (util_parse_double(arg, &v) != 0 || !(v >= 0)) {
		fprintf(stderr, "%s: --%s: expected days >= 0 (0: no check), got '%s'\n", cmd, opt,
		    arg);
		return 2;
	}
	*out = v;
	return 0;
}

static void
usage(FILE *f)
{
	size_t i;

	fprintf(f, "usage: tank COMMAND [options]   (tank COMMAND --help for each)\n\n");
	for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
		fprintf(f, "  %-9s %s\n", commands[i].name, commands[i].summary);
	fprintf(f, "\n  --version  print the version\n");
}

int
main(int argc, char **argv)
{
	size_t i;
	char prog[64];

	if (util_stdio_guard() != 0) {
		fprintf(stderr, "tank: cannot open /dev/null for a closed standard stream\n");
		return 1;
	}
	log_init("tank", LOG_TO_STDERR, util_env_flag("TANK_VERBOSE"));
	/*
	 * GSL's default error handler aborts the process.  Every GSL call in
	 * towtank checks its status and turns it into a message or a point
	 * status, so the handler is switched off once, here, for the process.
	 */
	gsl_set_error_handler_off();
	if (argc < 2) {
		usage(stderr);
		return 2;
	}
	if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
		printf("towtank %s\n", util_version());
		return util_stdout_close("tank", 0);
	}
	if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "help") == 0) {
		usage(stdout);
		return util_stdout_close("tank", 0);
	}
	for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
		if (strcmp(argv[1], commands[i].name) == 0) {
			snprintf(prog, sizeof prog, "tank %s", commands[i].name);
			return util_stdout_close(prog, commands[i].fn(argc - 1, argv + 1));
		}
	fprintf(stderr, "tank: unknown command '%s'\n", argv[1]);
	usage(stderr);
	return 2;
}
