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
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

int
main(int argc, char **argv)
{
	const char *conf = TANKD_CONF;
	struct daq_config *cfg;
	struct util_err e;
	char buf[UTIL_ERR_STR_LEN];
	int ch, fg = 0, check = 0, verbose = 0;

	/* as every tank command: --help is an answer, not a usage error (it said "invalid option -- '-'") */
	if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
		printf("usage: tankd [-dnv] [-f file]     (default file %s)\n"
		    "  -d  foreground, logs on stderr (else daemon, syslog)\n"
		    "  -n  check the config and what it names (calibrations, sim table, socket "
		    "group, the database's and socket's directories), exit\n"
		    "  -v  verbose\n", TANKD_CONF);
		return 0;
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
		fprintf(stderr, "tankd: %s: configuration OK (%d channels, source %s)\n", conf,
		    cfg->nch, daq_source_name(cfg->source));
		free(cfg);
		return 0;
	}
	if (!fg) {
		log_init("tankd", LOG_TO_SYSLOG, verbose);
		if (daemon(0, 0) != 0)
			fatal("daemon");
	}
	ch = tankd_run(cfg);
	free(cfg);
	return ch;
}
