/*
 * plan.c - parse the test plan `tank plan` runs (see plan.h).
 *
 * Every message names the file, the row's line and the column, as the
 * operator fixes the plan in a spreadsheet before anything is recorded.
 */
#include "daq/plan.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/csv.h"
#include "common/util.h"
#include "daq/proto.h"

#define PLAN_MAX_FIELDS 32

int
daq_plan_run_req(char *req, size_t len, const struct daq_plan_row *r)
{
	snprintf(req, len, "run start duration=auto");
	if (daq_proto_addf(req, len, "speed", "%.17g", r->speed_mps) != 0)
		return -1;
	if (r->note[0] && daq_proto_add(req, len, "note", r->note) != 0)
		return -1;
	return 0;
}

int
daq_plan_parse(const char *text, const char *label, struct daq_plan_row **out, size_t *n,
    struct util_err *err)
{
	static const char *const want[4] = { "run", "speed_mps", "wait_s", "note" };
	struct csv_reader rd;
	struct daq_plan_row *rows = NULL, *nr;
	char *buf, req[DAQ_PROTO_MAX_LINE];
	int col[4] = { -1, -1, -1, -1 }, lineno = 0, header = 0, header_nf = 0, i, bad, rc = -1;
	size_t cnt = 0, cap = 0, r;

	if ((buf = strdup(text)) == NULL)
		return util_err_set(err, label, 0, NULL, "out of memory");
	csv_reader_init(&rd, buf, label, CSV_TRIM | CSV_BOM | CSV_COMMENTS);
	for (;;) {
		char *f[PLAN_MAX_FIELDS];
		int nf, blank = 1, got;

		if ((got = csv_reader_next(&rd, f, PLAN_MAX_FIELDS, &nf, err)) < 0)
			goto out;
		if (got == 0)
			break;
		lineno = rd.record_line;
		for (i = 0; i < nf; i++)
			if (f[i][0] != '\0')
				blank = 0;
		if (blank)
			continue;
		if (!header) {
			if (csv_header_columns(f, nf, want, 4, col, label, lineno, err) != 0)
				goto out;
			for (i = 0; i < 3; i++)
				if (col[i] < 0) {
					util_err_set(err, label, lineno, want[i],
					    "the header needs the columns run,speed_mps,wait_s[,note]");
					goto out;
				}
			header = 1;
			header_nf = nf;
			continue;
		}
		/*
		 * A field past the header's last is a ',' that was meant as text,
		 * "1,1.0,5,tow at 1, then stop": read as it came, the note was cut
		 * at the comma without a word.  Empty ones are a spreadsheet's padding.
		 */
		for (i = header_nf; i < nf; i++)
			if (f[i][0] != '\0') {
				char fld[32];

				snprintf(fld, sizeof fld, "field %d", i + 1);
				util_err_set(err, label, lineno, fld, "'%s' past the header's %d column%s "
				    "(a note with a ',' must be quoted)", f[i], header_nf,
				    util_plural_s(header_nf));
				goto out;
			}
		if (cnt == cap) {
			size_t nc = cap ? cap * 2 : 32;

			if ((nr = realloc(rows, nc * sizeof *rows)) == NULL) {
				util_err_set(err, label, lineno, NULL, "out of memory");
				goto out;
			}
			rows = nr;
			cap = nc;
		}
		nr = &rows[cnt];
		memset(nr, 0, sizeof *nr);
		nr->line = lineno;
		for (i = 0; i < 3; i++)
			if (col[i] >= nf) {
				util_err_set(err, label, lineno, want[i], "missing");
				goto out;
			}
		if (util_parse_long(f[col[0]], &nr->run) != 0 || nr->run < 0) {
			util_err_set(err, label, lineno, "run", "not a run number: '%s'", f[col[0]]);
			goto out;
		}
		/*
		 * The run number names its row (tank plan --from RUN, and the
		 * "stopped at run N" of a cut plan): given twice, going on from
		 * the second row started at the first and recorded the rows
		 * between again.
		 */
		for (r = 0; r < cnt; r++)
			if (rows[r].run == nr->run) {
				util_err_set(err, label, lineno, "run", "run %ld is on line %d too (a "
				    "run number names its row: tank plan --from RUN)", nr->run,
				    rows[r].line);
				goto out;
			}
		if (util_parse_double(f[col[1]], &nr->speed_mps) != 0 || !(nr->speed_mps > 0) ||
		    nr->speed_mps > 100) {
			util_err_set(err, label, lineno, "speed_mps", "not a speed in m/s: '%s'",
			    f[col[1]]);
			goto out;
		}
		if (util_parse_double(f[col[2]], &nr->wait_s) != 0 || nr->wait_s < 0 ||
		    nr->wait_s > 86400) {
			util_err_set(err, label, lineno, "wait_s", "not a wait in seconds: '%s'",
			    f[col[2]]);
			goto out;
		}
		if (col[3] >= 0 && col[3] < nf) {
			if (strlen(f[col[3]]) >= sizeof nr->note) {
				util_err_set(err, label, lineno, "note", "longer than %zu characters",
				    sizeof nr->note - 1);
				goto out;
			}
			snprintf(nr->note, sizeof nr->note, "%s", f[col[3]]);
		}
		if ((bad = daq_proto_value_check(nr->note)) != 0) {
			util_err_set(err, label, lineno, "note", "control character 0x%02x: tankd "
			    "takes none but the tab (a control message is one line)", bad);
			goto out;
		}
		if (daq_plan_run_req(req, sizeof req, nr) != 0) {
			util_err_set(err, label, lineno, "note", "too long for a control message "
			    "(at most %d bytes with its quotes and escapes)", DAQ_PROTO_MAX_LINE - 1);
			goto out;
		}
		cnt++;
	}
	if (cnt == 0) {
		util_err_set(err, label, 0, NULL, "no runs in the plan");
		goto out;
	}
	*out = rows;
	*n = cnt;
	rows = NULL;
	rc = 0;
out:
	free(buf);
	free(rows);
	return rc;
}
