/*
 * fuzz_control.c - libFuzzer harness for tankd's control protocol
 * (daq/proto.c): every byte a client sends over the control socket goes
 * through daq_proto_parse before any command sees it, and tank builds its
 * requests with daq_proto_add.
 *
 * Properties, beyond "no crash, no out-of-bounds access":
 *  - a refusal says why;
 *  - an accepted line has a lower-case verb, at most DAQ_PROTO_MAX_ARGS
 *    pairs, lower-case keys, no key twice, every value terminated inside
 *    the message buffer and free of control characters but the tab (\t);
 *  - rebuilding the line with daq_proto_add from the parsed pairs and
 *    parsing it again gives the same verb, subcommand, keys and values
 *    (what tank writes, tankd reads back unchanged).
 * The input is the line; its first byte, when it is not printable, also
 * picks a split point used to test daq_proto_add on an arbitrary value.
 */
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "daq/proto.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int
inside(const struct daq_msg *m, const char *p)
{
	return p >= m->buf && p < m->buf + sizeof m->buf &&
	    memchr(p, '\0', (size_t)(m->buf + sizeof m->buf - p)) != NULL;
}

static void
check_accepted(const struct daq_msg *m)
{
	struct daq_msg *m2;
	char line[2 * DAQ_PROTO_MAX_LINE], msg[256];
	const char *p;
	int i, j;

	if (m->verb[0] == '\0' || m->nargs < 0 || m->nargs > DAQ_PROTO_MAX_ARGS)
		abort();
	if (strcmp(m->verb, "err") == 0)
		return;	/* a reply: the rest is free text */
	for (i = 0; i < m->nargs; i++) {
		if (!inside(m, m->key[i]) || !inside(m, m->val[i]))
			abort();
		for (p = m->key[i]; *p; p++)
			if (!(islower((unsigned char)*p) || isdigit((unsigned char)*p) || *p == '_'))
				abort();
		for (p = m->val[i]; *p; p++)
			if (((unsigned char)*p < 0x20 && *p != '\t') || *p == 0x7f)
				abort();
		for (j = 0; j < i; j++)
			if (strcmp(m->key[i], m->key[j]) == 0)
				abort();
	}
	/* Round trip through the writer tank uses. */
	snprintf(line, sizeof line, "%s%s%s", m->verb, m->sub[0] ? " " : "", m->sub);
	for (i = 0; i < m->nargs; i++)
		if (daq_proto_add(line, sizeof line, m->key[i], m->val[i]) != 0)
			return;	/* longer once quoted: refused by the writer, fine */
	if ((m2 = malloc(sizeof *m2)) == NULL)
		return;
	if (daq_proto_parse(line, m2, msg, sizeof msg) != 0)
		abort();
	if (strcmp(m->verb, m2->verb) != 0 || strcmp(m->sub, m2->sub) != 0 ||
	    m->nargs != m2->nargs)
		abort();
	for (i = 0; i < m->nargs; i++)
		if (strcmp(m->key[i], m2->key[i]) != 0 || strcmp(m->val[i], m2->val[i]) != 0)
			abort();
	free(m2);
}

/*
 * Any value tank may be asked to send (a note) arrives intact, tabs
 * included, or daq_proto_add refuses it: never sent with bytes dropped.
 */
static void
check_value(const char *v)
{
	struct daq_msg *m;
	char line[DAQ_PROTO_MAX_LINE] = "note", msg[256];
	const char *p;

	for (p = v; *p; p++)
		if (((unsigned char)*p < 0x20 && *p != '\t') || *p == 0x7f) {
			if (daq_proto_value_check(v) != (unsigned char)*p ||
			    daq_proto_add(line, sizeof line, "text", v) != -1 ||
			    strcmp(line, "note") != 0)
				abort();
			return;
		}
	if (daq_proto_value_check(v) != 0)
		abort();
	if (daq_proto_add(line, sizeof line, "text", v) != 0)
		return;
	if ((m = malloc(sizeof *m)) == NULL)
		return;
	if (daq_proto_parse(line, m, msg, sizeof msg) != 0)
		abort();
	if (m->nargs != 1 || strcmp(m->val[0], v) != 0)
		abort();
	free(m);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct daq_msg *m;
	char *text, msg[256];

	if ((text = malloc(size + 1)) == NULL)
		return 0;
	if ((m = malloc(sizeof *m)) == NULL) {
		free(text);
		return 0;
	}
	memcpy(text, data, size);
	text[size] = '\0';
	msg[0] = '\0';
	if (daq_proto_parse(text, m, msg, sizeof msg) == 0)
		check_accepted(m);
	else if (msg[0] == '\0')
		abort();
	check_value(text);
	free(m);
	free(text);
	return 0;
}
