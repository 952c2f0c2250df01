/*
 * status.h - tankd's status reply as a client reads it: the channel
 * lists (names=, units=, values=) split into channels, and the screen of
 * `tank monitor`.  Everything here takes a reply from a peer that may be
 * broken (another version, a dying tankd, something else on the socket):
 * a malformed list is refused with why, a missing field prints as "-".
 */
#ifndef TOWTANK_DAQ_STATUS_H
#define TOWTANK_DAQ_STATUS_H

#include <stddef.h>
#include <stdio.h>

#include "daq/config.h"
#include "daq/proto.h"

/* One item of a channel list, with its NUL: tankd's are far shorter (a name is at most 31). */
#define DAQ_STATUS_ITEM 64

struct daq_status_chan {
	char name[DAQ_STATUS_ITEM];
	char unit[DAQ_STATUS_ITEM];	/* "-": not in the reply */
	char value[DAQ_STATUS_ITEM];	/* "-": no scan read yet */
};

/*
 * Split the channel lists of status reply m into ch (room for
 * DAQ_MAX_CHANNELS): the channel count, or -1 with why in msg when names=
 * is missing or empty, lists more than DAQ_MAX_CHANNELS channels, has an empty name or an item of
 * DAQ_STATUS_ITEM characters or more, or units= / values= (when given)
 * do not have one item per name.
 */
int daq_status_channels(const struct daq_msg *m, struct daq_status_chan *ch, char *msg, size_t len);

/*
 * Print the screen of tank monitor for status reply m to f: 0, or -1
 * with why in msg (nothing printed) when its channel lists are malformed
 * (daq_status_channels).
 */
int daq_status_print(FILE *f, const struct daq_msg *m, char *msg, size_t len);

#endif
