/*
 * status.c - read tankd's status reply on the client side (see status.h).
 *
 * The reply has passed daq_proto_parse_reply, so its values are bounded,
 * terminated and free of control characters; what is left to check is
 * what the parser cannot know: that the lists agree with each other and
 * each item fits a channel's fields, and that a field the reply lacks is
 * printed as "-" rather than handed to printf as NULL.
 */
#include "daq/status.h"

#include <string.h>

#include "common/util.h"

enum item { ITEM_NAME, ITEM_UNIT, ITEM_VALUE };

static char *
item_of(struct daq_status_chan *c, enum item which)
{
	return which == ITEM_NAME ? c->name : which == ITEM_UNIT ? c->unit : c->value;
}

/*
 * Split list (NULL: absent) into field which of ch, DAQ_MAX_CHANNELS
 * items at most: the item count (0 for an absent or empty list), or -1
 * with why.  An empty unit or value is "-", an empty name refused.
 */
static int
split(const char *list, const char *key, struct daq_status_chan *ch, enum item which, char *msg,
    size_t len)
{
	const char *p = list, *q;
	size_t l;
	int n = 0;

	if (list == NULL || list[0] == '\0')
		return 0;
	for (;;) {
		q = strchr(p, ',');
		l = q ? (size_t)(q - p) : strlen(p);
		if (n == DAQ_MAX_CHANNELS) {
			snprintf(msg, len, "%s= lists more than %d channels", key, DAQ_MAX_CHANNELS);
			return -1;
		}
		if (l >= DAQ_STATUS_ITEM) {
			snprintf(msg, len, "item %d of %s= is longer than %d characters", n + 1, key,
			    DAQ_STATUS_ITEM - 1);
			return -1;
		}
		if (l == 0 && which == ITEM_NAME) {
			snprintf(msg, len, "item %d of %s= is empty", n + 1, key);
			return -1;
		}
		snprintf(item_of(&ch[n++], which), DAQ_STATUS_ITEM, "%.*s", (int)l, l ? p : "-");
		if (q == NULL)
			return n;
		p = q + 1;
	}
}

int
daq_status_channels(const struct daq_msg *m, struct daq_status_chan *ch, char *msg, size_t len)
{
	const char *names = daq_proto_get(m, "names"), *units = daq_proto_get(m, "units");
	const char *vals = daq_proto_get(m, "values");
	int n, nu, nv, i;

	if (names == NULL || names[0] == '\0') {
		snprintf(msg, len, "the status reply lists no channels (no names=)");
		return -1;
	}
	if ((n = split(names, "names", ch, ITEM_NAME, msg, len)) < 0)
		return -1;
	for (i = 0; i < n; i++) {
		snprintf(ch[i].unit, sizeof ch[i].unit, "-");
		snprintf(ch[i].value, sizeof ch[i].value, "-");
	}
	if ((nu = split(units, "units", ch, ITEM_UNIT, msg, len)) < 0 ||
	    (nv = split(vals, "values", ch, ITEM_VALUE, msg, len)) < 0)
		return -1;
	/* absent is allowed (values: no scan read yet), a list of another length is not */
	if (units != NULL && nu != n) {
		snprintf(msg, len, "units= has %d item%s for %d channel%s", nu, util_plural_s(nu), n,
		    util_plural_s(n));
		return -1;
	}
	if (vals != NULL && nv != n) {
		snprintf(msg, len, "values= has %d item%s for %d channel%s", nv, util_plural_s(nv), n,
		    util_plural_s(n));
		return -1;
	}
	return n;
}

int
daq_status_print(FILE *f, const struct daq_msg *m, char *msg, size_t len)
{
	struct daq_status_chan ch[DAQ_MAX_CHANNELS];
	const char *fill = daq_proto_get(m, "buffer_fill");
	double fill_frac;
	char fillbuf[32];
	int n, i, w = 14;

	if ((n = daq_status_channels(m, ch, msg, len)) < 0)
		return -1;
	if (util_parse_double(fill, &fill_frac) == 0)
		snprintf(fillbuf, sizeof fillbuf, "%.1f", 100.0 * fill_frac);
	else
		snprintf(fillbuf, sizeof fillbuf, "-");
	fprintf(f, "tankd %s  state %s  session %s", daq_proto_show(m, "source"),
	    daq_proto_show(m, "state"), daq_proto_show(m, "session"));
	/* max_scans 0 is a run with no planned length (no --duration): "2730/0" read as a bound passed */
	if (daq_proto_get(m, "run")) {
		const char *max = daq_proto_show(m, "max_scans");

		fprintf(f, "  run %s (seq %s, %s) %s%s%s scans, %s lost", daq_proto_show(m, "run"),
		    daq_proto_show(m, "seq"), daq_proto_show(m, "kind"),
		    daq_proto_show(m, "scans"), strcmp(max, "0") == 0 ? "" : "/",
		    strcmp(max, "0") == 0 ? "" : max, daq_proto_show(m, "lost"));
	}
	fprintf(f, "\nrate %s Hz (achieved %s in stream time), time scale %s, buffer %s %%, "
	    "commit lag %s s\n",
	    daq_proto_show(m, "rate_hz"), daq_proto_show(m, "achieved_hz"),
	    daq_proto_show(m, "time_scale"), fillbuf, daq_proto_show(m, "commit_lag_s"));
	/* the name column as wide as the longest name, so every name shows whole */
	for (i = 0; i < n; i++)
		if ((int)strlen(ch[i].name) > w)
			w = (int)strlen(ch[i].name);
	for (i = 0; i < n; i++)
		fprintf(f, "  %-*s %14s %s\n", w, ch[i].name, ch[i].value, ch[i].unit);
	if (daq_proto_get(m, "writer_error"))
		fprintf(f, "WRITER ERROR: %s\n", daq_proto_get(m, "writer_error"));
	return 0;
}
