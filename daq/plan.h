/*
 * plan.h - the test plan `tank plan FILE.csv` runs: a header naming run,
 * speed_mps, wait_s and optionally note (any order), then one row a run.
 * Parsed here, apart from the command, so the whole of it (CSV, values,
 * that each run request fits a control line) is fuzzed
 * (tests/fuzz/fuzz_plan.c).
 */
#ifndef TOWTANK_DAQ_PLAN_H
#define TOWTANK_DAQ_PLAN_H

#include <stddef.h>

struct util_err;

/* A note's bytes with its NUL: half of the database's note, room left for what tankd adds. */
#define DAQ_PLAN_NOTE 512

struct daq_plan_row {
	long run;
	double speed_mps, wait_s;
	char note[DAQ_PLAN_NOTE];
	int line;		/* the row's line in the file */
};

/*
 * Parse a plan (text is not changed; label names it in errors) into a
 * malloc'd array of *n >= 1 rows the caller frees.  The CSV reader
 * (common/csv.h with CSV_TRIM | CSV_BOM | CSV_COMMENTS) takes what
 * spreadsheets write; blank lines and rows of empty fields (a trailing
 * ",,,") are skipped.  Every row is checked, including that its run
 * request fits a control line, so a plan that parses never stops half
 * recorded; a run number on two rows is refused (it names the row that
 * tank plan --from starts at).  0, or -1 with err naming label, line and field.
 */
int daq_plan_parse(const char *text, const char *label, struct daq_plan_row **rows, size_t *n,
    struct util_err *err);
/* The request that starts row r's run into req; -1 when it does not fit a control line. */
int daq_plan_run_req(char *req, size_t len, const struct daq_plan_row *r);

#endif
