/*
 * proto.h - tankd's control protocol: one request line, one reply line.
 *
 *   request:  VERB [SUBVERB] [key=value ...]\n
 *   reply:    ok [key=value ...]\n   or   err MESSAGE\n
 *
 * Values are bare words (no blank, quote, backslash or '=') or double
 * quoted with \", \\ and \t (a tab) escapes.  A line is at most
 * DAQ_PROTO_MAX_LINE bytes including the newline; control characters on
 * the line are refused, so a value carries no control character but the
 * tab of a \t (a line break would end the line); keys are
 * lower-case names; at most DAQ_PROTO_MAX_ARGS pairs, no key twice.  The
 * same parser reads replies on the client side.  The verbs are in the
 * README (section "Control protocol").
 */
#ifndef TOWTANK_DAQ_PROTO_H
#define TOWTANK_DAQ_PROTO_H

#include <stddef.h>

#define DAQ_PROTO_MAX_LINE 1024
#define DAQ_PROTO_MAX_ARGS 32
#define DAQ_PROTO_VERSION 1

struct daq_msg {
	char verb[32];
	char sub[32];			/* "" when none */
	int nargs;
	const char *key[DAQ_PROTO_MAX_ARGS];
	const char *val[DAQ_PROTO_MAX_ARGS];
	char buf[DAQ_PROTO_MAX_LINE];	/* keys and values point here */
	char rest[DAQ_PROTO_MAX_LINE];	/* reply of err: the message */
};

/*
 * Parse one line (without its newline).  0, or -1 with why (a sentence
 * naming the offending part) in msg.
 */
int daq_proto_parse(const char *line, struct daq_msg *m, char *msg, size_t len);
/* The value of key, or NULL. */
const char *daq_proto_get(const struct daq_msg *m, const char *key);
/* Refuse keys not in the NULL-terminated list: 0, or -1 naming the first unknown key. */
int daq_proto_check_keys(const struct daq_msg *m, const char *const *allowed, char *msg,
    size_t len);
/*
 * The first byte of value a control line cannot carry (a control
 * character other than the tab), or 0 when it can be sent whole.
 */
int daq_proto_value_check(const char *value);
/*
 * Append " key=value" to buf (size len), quoting the value when needed
 * and a tab as \t; -1 when it would not fit or daq_proto_value_check
 * refuses the value (buf unchanged either way).
 */
int daq_proto_add(char *buf, size_t len, const char *key, const char *value);
int daq_proto_addf(char *buf, size_t len, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
