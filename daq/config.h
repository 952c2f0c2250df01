/*
 * config.h - tankd's configuration (daq/tankd.conf.example documents every
 * key line by line).
 *
 * The file is INI, parsed through util_ini_parse_string so every refusal
 * names the file, the line and the key.  Unknown sections and keys are
 * errors (a misspelt key silently ignored is a run recorded wrongly).
 * Relative paths are taken relative to the directory of the config file,
 * so a config and its response table can travel together.
 */
#ifndef TOWTANK_DAQ_CONFIG_H
#define TOWTANK_DAQ_CONFIG_H

#include <limits.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

struct util_err;

#define DAQ_MAX_CHANNELS 16
#define DAQ_PATH_MAX 512

enum daq_source_kind { DAQ_SRC_SIM = 0, DAQ_SRC_COMEDI, DAQ_SRC_REPLAY };
/*
 * What tankd does with the board's command after a board overrun (EPIPE;
 * the kernel has stopped the command): start it again at once, or leave
 * it stopped until the next "run start".  Either way the run being
 * recorded is closed "overrun".
 */
enum daq_overrun_policy { DAQ_OVERRUN_RESTART = 0, DAQ_OVERRUN_STOP };

struct daq_channel_cfg {
	char name[32];
	char section[96];		/* the header as written, blanks and all, for its lines */
	int line;			/* of the [channel NAME] header, for messages */
	int calib_line, unit_line;	/* of those keys (0: not given), for messages */
	int channel_line, range_line;	/* of those keys (the header's when not given) */
	int comedi_channel;		/* -1: not given (refused) */
	int range;			/* comedi range index */
	char aref[16];			/* ground, common, diff, other */
	char quantity[32];		/* speed, drag, trim, heave, temperature or a free name */
	char unit[16];			/* "": the calibration's (or V without one) */
	char calib_id[64];		/* "": none, stored in volts */
	int zero;			/* subtract the at-rest zero record (-1: by quantity) */
	/* sim source only */
	double sim_noise;		/* standard deviation, engineering units */
	double sim_offset_v;		/* zero offset added at the sensor, volts */
};

/* silence_timeout_s must span this many scan periods (a board gives whole scans) */
#define DAQ_SILENCE_MIN_SCANS 5

struct daq_config {
	char path[PATH_MAX];		/* the file itself, as errors name it */
	/* [daq] */
	enum daq_source_kind source;
	char device[DAQ_PATH_MAX];
	int subdevice;
	double rate_hz;			/* scans per second asked of the board */
	int device_line, subdevice_line, rate_hz_line;	/* of their keys (0: the default) */
	double buffer_s;		/* bounded buffer between reader and writer */
	double commit_interval_s;
	double silence_timeout_s;	/* comedi: at least DAQ_SILENCE_MIN_SCANS periods */
	long kernel_buffer_bytes;	/* comedi_set_buffer_size; 0: leave it */
	enum daq_overrun_policy on_overrun;
	/* [storage] */
	char database[DAQ_PATH_MAX];
	int database_line;		/* of its key, for messages (0: the default) */
	char calib_dir[DAQ_PATH_MAX];
	double calib_max_age_days;	/* older at a run's start: a calibration event */
	/* [control] */
	char socket[DAQ_PATH_MAX];
	int socket_line;		/* of its key, for messages (0: the default) */
	mode_t socket_mode;
	char socket_group[64];		/* "": the daemon's group */
	int socket_group_line;		/* of its key, for messages (0: not given) */
	/* [tank] */
	double length_m, max_speed_mps, max_accel_mps2;
	double pre_s, post_s;		/* at rest before the carriage starts / after it stops */
	double zero_s;			/* zero record length */
	/* [sim] */
	char sim_response[DAQ_PATH_MAX];
	int sim_response_line;		/* of its key, for messages */
	double sim_time_scale;
	double sim_lag_s;
	double sim_static_trim_deg;
	double sim_water_temperature_c;
	uint64_t sim_seed;
	/* [replay] */
	char replay_from[DAQ_PATH_MAX];
	int replay_from_line;		/* of its key, for messages */
	long replay_session;		/* 0: the newest */
	int replay_session_line;	/* of its key, for messages */
	double replay_rate;		/* multiple of recorded pace; 0: as fast as possible */
	/* [debug] */
	int writer_delay_ms;		/* tests: the writer sleeps this long per block commit */
	int session_delay_ms;		/* tests: and this long storing a session */
	/* [channel NAME] in file order */
	struct daq_channel_cfg ch[DAQ_MAX_CHANNELS];
	int nch;
};

void daq_config_defaults(struct daq_config *cfg);
/* Parse and check a whole file; cfg is filled only when 0 is returned. */
int daq_config_load(const char *path, struct daq_config *cfg, struct util_err *err);
int daq_config_parse(const char *text, const char *label, struct daq_config *cfg,
    struct util_err *err);
const char *daq_source_name(enum daq_source_kind k);
/* "restart" or "stop", as the config spells it. */
const char *daq_overrun_policy_name(enum daq_overrun_policy p);
/* Whether a channel subtracts the at-rest zero (the zero key, else by quantity). */
int daq_channel_zeroed(const struct daq_channel_cfg *c);
/* "mps" for m/s, "n" for N, "deg" for deg: the column suffix of exports (NAME_SUFFIX). */
void daq_unit_suffix(const char *unit, char *buf, size_t len);
/* "realtime" (1), "max" (0) or a positive multiple up to 1e6; 0 with *rate, else -1. */
int daq_parse_rate(const char *s, double *rate);

#endif
