/*
 * fuzz_reply.c - libFuzzer harness for the client's side of tankd's
 * control protocol: the bytes tank reads off the socket go through
 * daq_rx_take (line framing, NUL and length limits, daq_proto_parse_reply)
 * and a status reply then through daq_status_channels and
 * daq_status_print (tank monitor's screen).  fuzz_control covers the
 * lines tankd reads; this one the lines it sends, as a broken or hostile
 * peer might send them.
 *
 * Properties, beyond "no crash, no out-of-bounds access":
 *  - the receive buffer never holds more than it has room for, and a
 *    refusal says why;
 *  - a status reply's channels are between 1 and DAQ_MAX_CHANNELS, each
 *    name non-empty, without a comma, and joined again they give the
 *    names= value back (nothing cut, nothing dropped);
 *  - daq_status_print succeeds exactly when daq_status_channels does, and
 *    prints no "(null)" (a missing field is "-") unless the input has it.
 * The first byte picks how many bytes each read delivers (1..64), so
 * lines are split across reads anyhow; the rest is the byte stream.
 */
#define _GNU_SOURCE	/* open_memstream, memmem */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "daq/proto.h"
#include "daq/status.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_status(const struct daq_msg *m, int input_has_null)
{
	static struct daq_status_chan ch[DAQ_MAX_CHANNELS];
	char msg[300], joined[DAQ_MAX_CHANNELS * DAQ_STATUS_ITEM + 1];
	char *out = NULL;
	size_t outlen = 0, n = 0;
	FILE *f;
	int nch, rc, i;

	msg[0] = '\0';
	nch = daq_status_channels(m, ch, msg, sizeof msg);
	if (nch < 0) {
		if (msg[0] == '\0')
			abort();
	} else {
		if (nch < 1 || nch > DAQ_MAX_CHANNELS)
			abort();
		joined[0] = '\0';
		for (i = 0; i < nch; i++) {
			if (ch[i].name[0] == '\0' || strchr(ch[i].name, ',') ||
			    strchr(ch[i].unit, ',') || strchr(ch[i].value, ','))
				abort();
			n += (size_t)snprintf(joined + n, sizeof joined - n, "%s%s", i ? "," : "",
			    ch[i].name);
		}
		if (strcmp(joined, daq_proto_get(m, "names")) != 0)
			abort();
	}
	if ((f = open_memstream(&out, &outlen)) == NULL)
		return;
	rc = daq_status_print(f, m, msg, sizeof msg);
	fclose(f);
	if ((rc == 0) != (nch >= 0))
		abort();
	if (!input_has_null && out != NULL && strstr(out, "(null)") != NULL)
		abort();
	free(out);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct daq_rx rx;
	static struct daq_msg m;
	size_t chunk, off, room, k;
	char msg[300];
	int input_has_null, got;

	if (size < 1)
		return 0;
	chunk = (size_t)(data[0] % 64) + 1;
	data++;
	size--;
	input_has_null = memmem(data, size, "(null)", 6) != NULL;
	memset(&rx, 0, sizeof rx);
	for (off = 0; off < size;) {
		room = sizeof rx.buf - 1 - rx.n;
		k = size - off < chunk ? size - off : chunk;
		if (k > room)
			k = room;
		memcpy(rx.buf + rx.n, data + off, k);
		rx.n += k;
		off += k;
		for (;;) {
			msg[0] = '\0';
			got = daq_rx_take(&rx, &m, msg, sizeof msg);
			if (rx.n > sizeof rx.buf - 1)
				abort();
			if (got < 0) {
				if (msg[0] == '\0')
					abort();
				return 0;	/* the client gives up the connection */
			}
			if (got == 0)
				break;
			if (strcmp(m.verb, "ok") == 0)
				check_status(&m, input_has_null);
		}
	}
	return 0;
}
