/*
 * proto.h - tankd's control protocol: one request line, one reply line.
 *
 *   request:  VERB [SUBVERB] [key=value ...]\n
 *   reply:    ok [key=value ...]\n   or   err MESSAGE\n
 *
 * Values are bare words (no blank, quote, backslash or '=') or double
 * quoted with \", \\ and \t (a tab) escapes.  A request is at most
 * DAQ_PROTO_MAX_LINE bytes including the newline, a reply at most
 * DAQ_PROTO_MAX_REPLY (the status reply carries every channel's name, unit
 * and value, the database path and the writer's error: DAQ_PROTO_MAX_REPLY
 * holds all of them at their longest, see cmd_status in daemon.c); control
 * characters on the line are refused, so a value carries no control
 * character but the tab of a \t (a line break would end the line); keys
 * are lower-case names; at most DAQ_PROTO_MAX_ARGS pairs, no key twice.
 * The same parser reads replies on the client side.  A reply is built with
 * daq_reply_*, which never sends a line with a field left out: it is whole
 * or an "err".  The verbs are in the README (section "Control protocol").
 */
#ifndef TOWTANK_DAQ_PROTO_H
#define TOWTANK_DAQ_PROTO_H

#include <stddef.h>

#define DAQ_PROTO_MAX_LINE 1024
#define DAQ_PROTO_MAX_REPLY 16384
#define DAQ_PROTO_MAX_ARGS 32
/* 2: replies may be longer than a request (DAQ_PROTO_MAX_REPLY); 3: run wait run=ID */
#define DAQ_PROTO_VERSION 3

struct daq_msg {
	char verb[32];
	char sub[32];			/* "" when none */
	int nargs;
	const char *key[DAQ_PROTO_MAX_ARGS];
	const char *val[DAQ_PROTO_MAX_ARGS];
	char buf[DAQ_PROTO_MAX_REPLY];	/* keys and values point here */
	char rest[DAQ_PROTO_MAX_REPLY];	/* reply of err: the message */
};

/*
 * Parse one request line (without its newline, at most
 * DAQ_PROTO_MAX_LINE - 1 bytes).  0, or -1 with why (a sentence naming the
 * offending part) in msg.
 */
int daq_proto_parse(const char *line, struct daq_msg *m, char *msg, size_t len);
/* The same for a reply line: at most DAQ_PROTO_MAX_REPLY - 1 bytes. */
int daq_proto_parse_reply(const char *line, struct daq_msg *m, char *msg, size_t len);
/* The value of key, or NULL. */
const char *daq_proto_get(const struct daq_msg *m, const char *key);
/* The value of key for printing: "-" when m lacks it, never NULL. */
const char *daq_proto_show(const struct daq_msg *m, const char *key);
/* Refuse keys not in the NULL-terminated list: 0, or -1 naming the first unknown key. */
int daq_proto_check_keys(const struct daq_msg *m, const char *const *allowed, char *msg,
    size_t len);
/*
 * The first byte of value a control line cannot carry (a control
 * character other than the tab), or 0 when it can be sent whole.
 */
int daq_proto_value_check(const char *value);
/*
 * Append " key=value" to a request in buf (size len), quoting the value
 * when needed and a tab as \t; -1 when it would not fit len or a request
 * line or daq_proto_value_check refuses the value (buf unchanged either
 * way).
 */
int daq_proto_add(char *buf, size_t len, const char *key, const char *value);
int daq_proto_addf(char *buf, size_t len, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/*
 * A reply being built (tankd's side).  A field that does not fit marks the
 * whole reply: daq_reply_end then turns it into an "err" naming the field,
 * so no caller can send a reply with a field silently left out.
 */
struct daq_reply {
	char line[DAQ_PROTO_MAX_REPLY];	/* without the newline */
	int overflow;			/* a field did not fit */
	char lost[32];			/* the first key that did not fit */
};

/* Start an "ok" reply. */
void daq_reply_init(struct daq_reply *r);
/* Add key=value (quoted when needed); a value that does not fit marks r. */
void daq_reply_add(struct daq_reply *r, const char *key, const char *value);
void daq_reply_addf(struct daq_reply *r, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/*
 * Add key=ITEM,ITEM,... of n items (a channel list); a list that does not
 * fit marks r as daq_reply_add does.
 */
void daq_reply_list(struct daq_reply *r, const char *key, const char *const *items, int n);
/*
 * Make r the line "err MESSAGE" (the message cut to fit: an error's text,
 * not a field; a control character in it shown as a blank).
 */
void daq_reply_err(struct daq_reply *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/*
 * Close the reply: 0 when r->line is the reply as built, -1 when a field
 * did not fit and r->line is now "err WHAT: reply longer than N bytes at
 * KEY" (WHAT names the command).
 */
int daq_reply_end(struct daq_reply *r, const char *what);

/*
 * A client's receive side: bytes as they arrive on the socket (read into
 * buf + n, at most sizeof buf - 1 - n), replies taken one line at a time.
 */
struct daq_rx {
	char buf[DAQ_PROTO_MAX_REPLY + 1];
	size_t n;
};

/*
 * Take the first whole reply line off rx: 1 with it parsed into m and
 * removed from rx; 0 when no whole line has arrived yet and more may
 * come; -1 with why in msg when the line is refused (a NUL byte, longer
 * than a reply, bad syntax: the connection is not worth reading on) or rx
 * is full without a line.
 */
int daq_rx_take(struct daq_rx *rx, struct daq_msg *m, char *msg, size_t len);

#endif
