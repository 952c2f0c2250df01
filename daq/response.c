/*
 * response.c - read the sim source's response table (see response.h).
 *
 * The CSV reader (common/csv.h) takes RFC 4180 as written, so a prediction
 * with text columns (a status, a method name with commas) reads cleanly:
 * spaces belong to the field and nothing may follow a closing quote, and
 * lines starting with '#' are comments.  A row whose
 * speed, drag or trim is empty or "nan" is a point the model did not
 * solve: it is skipped and counted.  Anything else that is not a number
 * is an error naming the file, line and column.
 */
#include "daq/response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/csv.h"
#include "common/util.h"

#define MAX_FIELDS 64

static int
is_missing(const char *s)
{
	while (*s == ' ')
		s++;
	return *s == '\0' || strcasecmp(s, "nan") == 0 || strcasecmp(s, "-nan") == 0;
}

void
daq_response_free(struct daq_response *r)
{
	free(r->speed_mps);
	free(r->drag_n);
	free(r->trim_deg);
	free(r->heave_m);
	memset(r, 0, sizeof *r);
}

int
daq_response_parse(const char *text, const char *label, struct daq_response *r,
    struct util_err *err)
{
	struct daq_response t;
	struct csv_reader rd;
	char *buf = NULL, *f[MAX_FIELDS];
	static const char *const want[4] = { "speed_mps", "r_total_n", "trim_deg", "heave_m" };
	int col[4] = { -1, -1, -1, -1 }, lineno = 0, nf, i, header = 0;
	size_t cap = 0;

	memset(&t, 0, sizeof t);
	if ((buf = strdup(text)) == NULL)
		return util_err_set(err, label, 0, NULL, "out of memory");
	csv_reader_init(&rd, buf, label, CSV_COMMENTS | CSV_BOM);
	for (;;) {
		double v[4] = { 0, 0, 0, 0 };
		int missing = 0, got;

		if ((got = csv_reader_next(&rd, f, MAX_FIELDS, &nf, err)) < 0)
			goto fail;
		if (got == 0)
			break;
		if (nf == 0)
			continue;	/* an empty line */
		lineno = rd.record_line;
		if (!header) {
			/* a column named twice: the last one silently won before */
			if (csv_header_columns(f, nf, want, 4, col, label, lineno, err) != 0)
				goto fail;
			for (i = 0; i < 3; i++)
				if (col[i] < 0) {
					util_err_set(err, label, lineno, want[i],
					    "header has no %s column", want[i]);
					goto fail;
				}
			header = 1;
			continue;
		}
		for (i = 0; i < 4; i++) {
			if (col[i] < 0)
				continue;
			if (col[i] >= nf) {
				util_err_set(err, label, lineno, want[i], "row has only %d column%s", nf,
				    util_plural_s(nf));
				goto fail;
			}
			if (is_missing(f[col[i]])) {
				missing = 1;
				continue;
			}
			if (util_parse_double(f[col[i]], &v[i]) != 0) {
				util_err_set(err, label, lineno, want[i], "not a number: '%s'",
				    f[col[i]]);
				goto fail;
			}
		}
		if (missing) {
			t.skipped++;
			continue;
		}
		if (v[0] < 0.0) {
			util_err_set(err, label, lineno, "speed_mps", "negative speed");
			goto fail;
		}
		if (t.n > 0 && !(v[0] > t.speed_mps[t.n - 1])) {
			util_err_set(err, label, lineno, "speed_mps",
			    "speeds must increase down the table (%g after %g)", v[0],
			    t.speed_mps[t.n - 1]);
			goto fail;
		}
		if (t.n == cap) {
			size_t nc = cap ? cap * 2 : 32;
			double *a = realloc(t.speed_mps, nc * sizeof *a);
			if (a) t.speed_mps = a;
			double *b = realloc(t.drag_n, nc * sizeof *b);
			if (b) t.drag_n = b;
			double *c = realloc(t.trim_deg, nc * sizeof *c);
			if (c) t.trim_deg = c;
			double *d = realloc(t.heave_m, nc * sizeof *d);
			if (d) t.heave_m = d;
			if (!a || !b || !c || !d) {
				util_err_set(err, label, lineno, NULL, "out of memory");
				goto fail;
			}
			cap = nc;
		}
		t.speed_mps[t.n] = v[0];
		t.drag_n[t.n] = v[1];
		t.trim_deg[t.n] = v[2];
		t.heave_m[t.n] = v[3];
		t.n++;
	}
	if (!header) {
		util_err_set(err, label, 0, NULL, "empty table (no header row)");
		goto fail;
	}
	if (t.n < 2) {
		util_err_set(err, label, 0, NULL, "needs at least two rows with values (%zu found, "
		    "%zu without a value)", t.n, t.skipped);
		goto fail;
	}
	free(buf);
	*r = t;
	return 0;
fail:
	free(buf);
	daq_response_free(&t);
	return -1;
}

int
daq_response_load(const char *path, struct daq_response *r, struct util_err *err)
{
	char *text;
	int rc;

	if ((text = util_read_file(path, NULL, err)) == NULL)
		return -1;
	rc = daq_response_parse(text, path, r, err);
	free(text);
	return rc;
}

void
daq_response_at(const struct daq_response *r, double v, double static_trim_deg,
    double *drag_n, double *trim_deg, double *heave_m)
{
	size_t lo = 0, hi = r->n - 1, mid;
	double f;

	if (v <= r->speed_mps[0]) {
		f = r->speed_mps[0] > 0.0 ? fmax(v, 0.0) / r->speed_mps[0] : 1.0;
		*drag_n = f * r->drag_n[0];
		*trim_deg = static_trim_deg + f * (r->trim_deg[0] - static_trim_deg);
		*heave_m = f * r->heave_m[0];
		return;
	}
	if (v >= r->speed_mps[hi]) {
		*drag_n = r->drag_n[hi];
		*trim_deg = r->trim_deg[hi];
		*heave_m = r->heave_m[hi];
		return;
	}
	while (hi - lo > 1) {
		mid = (lo + hi) / 2;
		if (r->speed_mps[mid] <= v)
			lo = mid;
		else
			hi = mid;
	}
	f = (v - r->speed_mps[lo]) / (r->speed_mps[hi] - r->speed_mps[lo]);
	*drag_n = r->drag_n[lo] + f * (r->drag_n[hi] - r->drag_n[lo]);
	*trim_deg = r->trim_deg[lo] + f * (r->trim_deg[hi] - r->trim_deg[lo]);
	*heave_m = r->heave_m[lo] + f * (r->heave_m[hi] - r->heave_m[lo]);
}
