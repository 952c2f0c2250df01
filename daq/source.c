/*
 * source.c - open the configured source and close any (see source.h).
 */
#include "daq/source.h"

#include <stdlib.h>
#include <string.h>

#include "common/util.h"

/*
 * A refusal in the file a key names (the sim's response table, the
 * recording to replay) names that key's line of the config too, as a
 * calibration record's does: the message gave the table's path alone,
 * so tankd -n did not say which line of tankd.conf to change.
 */
static int
source_key_named(const struct daq_config *cfg, int line, const char *key, struct util_err *err)
{
	char why[UTIL_ERR_STR_LEN];

	if (strcmp(err->file, cfg->path) == 0)
		return -1;	/* already the config's (a channel's range, say) */
	util_err_str(err, why, sizeof why);
	return util_err_set(err, cfg->path, line, key, "%s", why);
}

int
daq_source_open(const struct daq_config *cfg, struct daq_source **out, struct util_err *err)
{
	switch (cfg->source) {
	case DAQ_SRC_SIM:
		if (daq_sim_open(cfg, out, err) != 0)
			return source_key_named(cfg, cfg->sim_response_line, "sim.response", err);
		return 0;
	case DAQ_SRC_COMEDI:
		return daq_comedi_open(cfg, out, err);
	case DAQ_SRC_REPLAY:
		if (daq_replay_open(cfg, cfg->replay_from, cfg->replay_session, cfg->replay_rate,
		    out, err) == 0)
			return 0;
		/* the session asked for is not there (or empty): replay.session's line */
		if (strcmp(err->field, "session") == 0) {
			err->field[0] = '\0';
			return source_key_named(cfg, cfg->replay_session_line, "replay.session", err);
		}
		return source_key_named(cfg, cfg->replay_from_line, "replay.from", err);
	}
	return util_err_set(err, cfg->path, 0, "daq.source", "unknown source");
}

void
daq_source_close(struct daq_source *s)
{
	if (s == NULL)
		return;
	s->ops->close(s);
	free(s);
}
