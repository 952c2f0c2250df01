/*
 * fuzz_plan.c - libFuzzer harness for the test plan `tank plan FILE.csv`
 * reads (daq/plan.c, daq_plan_parse, over the CSV reader common/csv.c
 * with blanks trimmed, a byte-order mark and '#' lines).
 *
 * Properties, beyond "no crash, no out-of-bounds access":
 *  - a refusal names the file, a line inside the text (0 only for the
 *    whole plan) and says why;
 *  - an accepted plan has at least one row, each with a run number >= 0,
 *    a speed in (0, 100] m/s, a wait in [0, 86400] s, a note that fits,
 *    on a line inside the text, the lines increasing down the plan;
 *  - each row's run request is what tankd reads back: it parses, and its
 *    speed and note are the row's exactly (a note stored as written; one
 *    holding a control character tankd cannot take, refused).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "daq/plan.h"
#include "daq/proto.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_row(const struct daq_plan_row *r, int nlines, int prev_line)
{
	struct daq_msg *m;
	char req[DAQ_PROTO_MAX_LINE], msg[256];
	const char *note, *speed;
	double v;

	if (r->run < 0 || !(r->speed_mps > 0.0) || r->speed_mps > 100.0 || !(r->wait_s >= 0.0) ||
	    r->wait_s > 86400.0)
		abort();
	if (memchr(r->note, '\0', sizeof r->note) == NULL)
		abort();
	if (r->line < 1 || r->line > nlines || r->line <= prev_line)
		abort();
	if (daq_plan_run_req(req, sizeof req, r) != 0)
		abort();	/* the parser promised every row fits */
	if ((m = malloc(sizeof *m)) == NULL)
		return;
	if (daq_proto_parse(req, m, msg, sizeof msg) != 0)
		abort();
	if (strcmp(m->verb, "run") != 0 || strcmp(m->sub, "start") != 0)
		abort();
	speed = daq_proto_get(m, "speed");
	if (speed == NULL || util_parse_double(speed, &v) != 0 || v != r->speed_mps)
		abort();
	note = daq_proto_get(m, "note");
	if (strcmp(note ? note : "", r->note) != 0)
		abort();
	free(m);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct daq_plan_row *rows = NULL;
	struct util_err e;
	char *text;
	size_t n = 0, i;
	int nlines = 1, prev = 0;

	if (memchr(data, '\0', size) != NULL)
		return 0;	/* tank plan's util_read_file refuses the file: not text */
	if ((text = malloc(size + 1)) == NULL)
		return 0;
	memcpy(text, data, size);
	text[size] = '\0';
	for (i = 0; text[i]; i++)
		if (text[i] == '\n')
			nlines++;
	util_err_clear(&e);
	if (daq_plan_parse(text, "fuzz.csv", &rows, &n, &e) != 0) {
		if (strcmp(e.file, "fuzz.csv") != 0 || e.msg[0] == '\0' || e.line < 0 ||
		    e.line > nlines)
			abort();
		goto out;
	}
	if (n < 1)
		abort();
	for (i = 0; i < n; i++) {
		check_row(&rows[i], nlines, prev);
		prev = rows[i].line;
	}
	free(rows);
out:
	free(text);
	return 0;
}
