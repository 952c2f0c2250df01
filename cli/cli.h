/*
 * cli.h - the subcommands of the `tank` command.
 *
 * Each subcommand is one function taking its own argc/argv (argv[0] is the
 * subcommand name) and returning the process exit status: 0 success, 1 a
 * failure of the work itself (bad input file, no usable runs), 2 a usage
 * error.  The table in tank_main.c maps names to these functions; each
 * group lives in its own cmd_*.c file next to this header.
 */
#ifndef TOWTANK_CLI_H
#define TOWTANK_CLI_H

/* model: cmd_aero.c, cmd_predict.c */
int cmd_aero(int argc, char **argv);
int cmd_predict(int argc, char **argv);

/* acquisition control and stored data: cmd_daq.c */
int cmd_session(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_note(int argc, char **argv);
int cmd_status(int argc, char **argv);
int cmd_runs(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_replay(int argc, char **argv);
int cmd_plan(int argc, char **argv);
int cmd_monitor(int argc, char **argv);

/* calibration: cmd_calib.c */
int cmd_calib(int argc, char **argv);

/* reduction and report: cmd_report.c */
int cmd_reduce(int argc, char **argv);
int cmd_window(int argc, char **argv);
int cmd_report(int argc, char **argv);

/*
 * The database a read-only or rewriting command works on: the --db value
 * when given, else $TANK_DB, else the default path of tankd.conf
 * (TANK_DEFAULT_DB).  Never NULL.
 */
/*
 * The default vehicle file, shared by tank predict and tank report so both
 * use the same craft: $TOWTANK_VEHICLES/aamv.ini; model/vehicles/aamv.ini
 * under the current directory; ../model/vehicles and ../share/towtank/vehicles
 * next to the tank binary; TOWTANK_SHAREDIR/vehicles.  0 with the path in
 * buf, -1 when none is readable (buf holds the last path tried).
 */
#include <stddef.h>
int cli_default_vehicle(char *buf, size_t len);
/* The directory of the running tank binary (/proc/self/exe): 0, or -1. */
int cli_exe_dir(char *buf, size_t len);

#define TANK_DEFAULT_DB "/var/lib/towtank/tank.db"
const char *cli_db_path(const char *opt);

/*
 * Option values every subcommand parses the same way.  0 with *out set,
 * else 2 (the usage-error exit status) after a message naming the command
 * and the option: "tank export: --run: expected a whole number >= 1, got 'x'".
 * cli_opt_id: a run, session or count (>= 1); cli_opt_days: days >= 0.
 */
int cli_opt_id(const char *cmd, const char *opt, const char *arg, long *out);
int cli_opt_days(const char *cmd, const char *opt, const char *arg, double *out);

#endif
