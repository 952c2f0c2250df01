/*
 * tankd.h - the acquisition daemon's core: one poll loop over the source,
 * the control socket, the writer's completions and the signal pipe.
 * tankd_main.c parses the command line and calls tankd_run.
 */
#ifndef TOWTANK_DAQ_TANKD_H
#define TOWTANK_DAQ_TANKD_H

#include "daq/config.h"

struct util_err;

/*
 * Check what the config refers to without touching the device or the
 * database: calibration records (present, of the channel's quantity and
 * unit) and the sim response table.  For tankd -n.
 */
int tankd_check(const struct daq_config *cfg, struct util_err *err);

/*
 * Run until SIGTERM or SIGINT.  Returns the exit status (0 after a clean
 * stop).  Signal handlers are installed here; they only set flags.
 * ready_fd (or -1): where to say "ok\n" once the database, its lock, the
 * socket and the source are open, or the error that stopped the start
 * ("TEXT\n"); closed after either.
 */
int tankd_run(const struct daq_config *cfg, int ready_fd);

#endif
