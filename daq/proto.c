/*
 * proto.c - parse and format control lines (see proto.h).
 *
 * Everything that reaches tankd over the socket passes through
 * daq_proto_parse first, so the limits (length, characters, argument
 * count) are enforced in one place before any command sees the text.
 */
#include "daq/proto.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int
key_ok(const char *k)
{
	if (*k == '\0' || strlen(k) > 31)
		return 0;
	for (; *k; k++)
		if (!(islower((unsigned char)*k) || isdigit((unsigned char)*k) || *k == '_'))
			return 0;
	return 1;
}

/* A request (max DAQ_PROTO_MAX_LINE) or a reply (DAQ_PROTO_MAX_REPLY): the one grammar. */
static int
parse_line(const char *line, size_t max, struct daq_msg *m, char *msg, size_t len)
{
	const char *p;
	char *w;
	int i;

	memset(m, 0, sizeof *m);
	if (strlen(line) >= max) {
		snprintf(msg, len, "message longer than %zu bytes", max - 1);
		return -1;
	}
	for (p = line; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f) {
			snprintf(msg, len, "control character (0x%02x) in message", (unsigned char)*p);
			return -1;
		}
	p = line;
	while (*p == ' ')
		p++;
	/* verb */
	for (i = 0; *p && *p != ' '; p++) {
		if (i == (int)sizeof m->verb - 1 || !(islower((unsigned char)*p) || *p == '_')) {
			snprintf(msg, len, "bad command word (lower-case letters, at most %zu)",
			    sizeof m->verb - 1);
			return -1;
		}
		m->verb[i++] = *p;
	}
	if (i == 0) {
		snprintf(msg, len, "empty message");
		return -1;
	}
	if (strcmp(m->verb, "err") == 0) {
		while (*p == ' ')
			p++;
		snprintf(m->rest, sizeof m->rest, "%s", p);
		return 0;
	}
	w = m->buf;
	for (;;) {
		const char *ks;
		size_t kl;

		while (*p == ' ')
			p++;
		if (*p == '\0')
			break;
		ks = p;
		while (*p && *p != ' ' && *p != '=')
			p++;
		kl = (size_t)(p - ks);
		if (*p != '=') {
			/* a bare word: the subcommand, only before any pair */
			if (m->sub[0] || m->nargs > 0 || kl >= sizeof m->sub) {
				snprintf(msg, len, "unexpected word '%.*s' (expected key=value)",
				    (int)(kl > 40 ? 40 : kl), ks);
				return -1;
			}
			memcpy(m->sub, ks, kl);
			m->sub[kl] = '\0';
			if (!key_ok(m->sub)) {
				snprintf(msg, len, "bad subcommand '%s'", m->sub);
				return -1;
			}
			continue;
		}
		if (m->nargs == DAQ_PROTO_MAX_ARGS) {
			snprintf(msg, len, "more than %d arguments", DAQ_PROTO_MAX_ARGS);
			return -1;
		}
		m->key[m->nargs] = w;
		memcpy(w, ks, kl);
		w[kl] = '\0';
		if (!key_ok(w)) {
			snprintf(msg, len, "bad key '%.*s' (lower-case letters, digits, _)",
			    (int)(kl > 40 ? 40 : kl), ks);
			return -1;
		}
		for (i = 0; i < m->nargs; i++)
			if (strcmp(m->key[i], w) == 0) {
				snprintf(msg, len, "key '%s' given twice", w);
				return -1;
			}
		w += kl + 1;
		p++;	/* '=' */
		m->val[m->nargs] = w;
		if (*p == '"') {
			p++;
			for (;;) {
				if (*p == '\0') {
					snprintf(msg, len, "unterminated quote in the value of '%s'",
					    m->key[m->nargs]);
					return -1;
				}
				if (*p == '"') {
					p++;
					break;
				}
				if (*p == '\\') {
					p++;
					if (*p == 't') {
						/* the one control character a value carries */
						*w++ = '\t';
						p++;
						continue;
					}
					if (*p != '"' && *p != '\\') {
						snprintf(msg, len, "bad escape in the value of '%s' "
						    "(only \\\", \\\\ and \\t)", m->key[m->nargs]);
						return -1;
					}
				}
				*w++ = *p++;
			}
			if (*p != '\0' && *p != ' ') {
				snprintf(msg, len, "text after the closing quote of '%s'",
				    m->key[m->nargs]);
				return -1;
			}
		} else {
			while (*p && *p != ' ') {
				if (*p == '"' || *p == '\\' || *p == '=') {
					snprintf(msg, len, "'%c' in the bare value of '%s' (quote it)",
					    *p, m->key[m->nargs]);
					return -1;
				}
				*w++ = *p++;
			}
		}
		*w++ = '\0';
		m->nargs++;
	}
	return 0;
}

int
daq_proto_parse(const char *line, struct daq_msg *m, char *msg, size_t len)
{
	return parse_line(line, DAQ_PROTO_MAX_LINE, m, msg, len);
}

int
daq_proto_parse_reply(const char *line, struct daq_msg *m, char *msg, size_t len)
{
	return parse_line(line, DAQ_PROTO_MAX_REPLY, m, msg, len);
}

const char *
daq_proto_get(const struct daq_msg *m, const char *key)
{
	int i;

	for (i = 0; i < m->nargs; i++)
		if (strcmp(m->key[i], key) == 0)
			return m->val[i];
	return NULL;
}

const char *
daq_proto_show(const struct daq_msg *m, const char *key)
{
	const char *v = daq_proto_get(m, key);

	return v ? v : "-";
}

int
daq_proto_check_keys(const struct daq_msg *m, const char *const *allowed, char *msg, size_t len)
{
	int i, j;

	for (i = 0; i < m->nargs; i++) {
		for (j = 0; allowed[j]; j++)
			if (strcmp(m->key[i], allowed[j]) == 0)
				break;
		if (allowed[j] == NULL) {
			snprintf(msg, len, "unknown key '%s'", m->key[i]);
			return -1;
		}
	}
	return 0;
}

int
daq_proto_value_check(const char *value)
{
	const char *p;

	for (p = value; *p; p++)
		if (((unsigned char)*p < 0x20 && *p != '\t') || *p == 0x7f)
			return (unsigned char)*p;
	return 0;
}

/*
 * Append " key=value" to buf when the line stays below max and fits len
 * and daq_proto_value_check takes the value: 0, else -1.
 */
static int
append(char *buf, size_t len, size_t max, const char *key, const char *value)
{
	size_t n = strlen(buf), need, vlen = 0, esc = 0;
	const char *p;
	int quote = value[0] == '\0';
	char *w;

	if (daq_proto_value_check(value) != 0)
		return -1;	/* never dropped unseen: the caller says why */
	/* the exact length written, so a long note that fits is not refused */
	for (p = value; *p; p++) {
		vlen++;
		if (*p == ' ' || *p == '"' || *p == '\\' || *p == '=' || *p == '\t')
			quote = 1;
		if (*p == '"' || *p == '\\' || *p == '\t')
			esc++;
	}
	need = n + 1 + strlen(key) + 1 + vlen + (quote ? esc + 2 : 0) + 1;
	if (need > len || need > max)
		return -1;
	w = buf + n;
	w += sprintf(w, " %s=", key);
	if (quote)
		*w++ = '"';
	for (p = value; *p; p++) {
		if (*p == '\t') {
			*w++ = '\\';
			*w++ = 't';
			continue;
		}
		if (quote && (*p == '"' || *p == '\\'))
			*w++ = '\\';
		*w++ = *p;
	}
	if (quote)
		*w++ = '"';
	*w = '\0';
	return 0;
}

int
daq_proto_add(char *buf, size_t len, const char *key, const char *value)
{
	return append(buf, len, DAQ_PROTO_MAX_LINE, key, value);
}

int
daq_proto_addf(char *buf, size_t len, const char *key, const char *fmt, ...)
{
	char v[DAQ_PROTO_MAX_LINE];
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(v, sizeof v, fmt, ap);
	va_end(ap);
	/* a value cut by vsnprintf would be sent as if whole */
	if (n < 0 || (size_t)n >= sizeof v)
		return -1;
	return daq_proto_add(buf, len, key, v);
}

/* ---- replies ---- */

static void
reply_mark(struct daq_reply *r, const char *key)
{
	if (!r->overflow)
		snprintf(r->lost, sizeof r->lost, "%s", key);
	r->overflow = 1;
}

void
daq_reply_init(struct daq_reply *r)
{
	snprintf(r->line, sizeof r->line, "ok");
	r->overflow = 0;
	r->lost[0] = '\0';
}

void
daq_reply_add(struct daq_reply *r, const char *key, const char *value)
{
	char clean[DAQ_PROTO_MAX_REPLY];
	size_t i;

	/*
	 * A reply shows tankd's own state (a path, a writer's error text): a
	 * control character in it is shown as a blank, as reply_err does, not
	 * taken for a field that did not fit.  A request's value is refused
	 * instead (daq_proto_add), since there it is the user's data.
	 */
	if (daq_proto_value_check(value) != 0) {
		for (i = 0; value[i] && i + 1 < sizeof clean; i++)
			clean[i] = ((unsigned char)value[i] < 0x20 && value[i] != '\t') ||
			    value[i] == 0x7f ? ' ' : value[i];
		clean[i] = '\0';
		if (value[i] != '\0') {
			reply_mark(r, key);
			return;
		}
		value = clean;
	}
	/* after a field is lost the reply is an error anyway: keep the first key */
	if (r->overflow || append(r->line, sizeof r->line, DAQ_PROTO_MAX_REPLY, key, value) != 0)
		reply_mark(r, key);
}

void
daq_reply_addf(struct daq_reply *r, const char *key, const char *fmt, ...)
{
	char v[DAQ_PROTO_MAX_REPLY];
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(v, sizeof v, fmt, ap);
	va_end(ap);
	if (n < 0 || (size_t)n >= sizeof v)
		reply_mark(r, key);
	else
		daq_reply_add(r, key, v);
}

void
daq_reply_list(struct daq_reply *r, const char *key, const char *const *items, int n)
{
	char list[DAQ_PROTO_MAX_REPLY];
	size_t used = 0;
	int i, w;

	list[0] = '\0';
	for (i = 0; i < n; i++) {
		w = snprintf(list + used, sizeof list - used, "%s%s", i ? "," : "", items[i]);
		if (w < 0 || (size_t)w >= sizeof list - used) {
			/* longer than a whole reply: it cannot fit r either */
			reply_mark(r, key);
			return;
		}
		used += (size_t)w;
	}
	daq_reply_add(r, key, list);
}

void
daq_reply_err(struct daq_reply *r, const char *fmt, ...)
{
	va_list ap;
	char *p;
	int n;

	n = snprintf(r->line, sizeof r->line, "err ");
	va_start(ap, fmt);
	vsnprintf(r->line + n, sizeof r->line - (size_t)n, fmt, ap);
	va_end(ap);
	/*
	 * The message quotes what failed (a database path may hold a tab):
	 * sent raw, the client refused the whole line and never showed it.
	 */
	for (p = r->line; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = ' ';
	r->overflow = 0;
	r->lost[0] = '\0';
}

int
daq_reply_end(struct daq_reply *r, const char *what)
{
	if (!r->overflow)
		return 0;
	snprintf(r->line, sizeof r->line, "err %s: reply longer than %d bytes at %s=",
	    what, DAQ_PROTO_MAX_REPLY - 1, r->lost);
	return -1;
}

/* ---- the client's receive side ---- */

int
daq_rx_take(struct daq_rx *rx, struct daq_msg *m, char *msg, size_t len)
{
	char *nl;
	size_t used;
	int rc;

	if ((nl = memchr(rx->buf, '\n', rx->n)) == NULL) {
		if (rx->n >= sizeof rx->buf - 1) {
			snprintf(msg, len, "reply longer than %d bytes", DAQ_PROTO_MAX_REPLY - 1);
			return -1;
		}
		return 0;
	}
	used = (size_t)(nl - rx->buf) + 1;
	*nl = '\0';
	/* the parser reads up to a NUL: what followed it would be dropped unseen */
	if (memchr(rx->buf, '\0', used - 1) != NULL) {
		snprintf(msg, len, "NUL byte in the reply");
		rc = -1;
	} else
		rc = daq_proto_parse_reply(rx->buf, m, msg, len) == 0 ? 1 : -1;
	memmove(rx->buf, rx->buf + used, rx->n - used);
	rx->n -= used;
	rx->buf[rx->n] = '\0';
	return rc;
}
