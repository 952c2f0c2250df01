/*
 * fuzz_options.c - libFuzzer harness for the values `tank` and tankd take
 * from a command line or a control line: the strict number parsers every
 * option goes through (common/util.c: util_parse_double, util_parse_long,
 * util_parse_bool, util_parse_range), the point lists of `tank predict
 * --speeds/--fn A:B:STEP` (opt_range_expand), `tank aero --aspect-ratio`
 * (opt_pos_or_inf_parse) and --airfoil NAME (section_builtin), `tank
 * replay --rate` (daq_parse_rate), `tank aero --method`
 * (aero_method_parse), `tank calib fit --date` (calib_date_parse) and the
 * run start times read back from a database (util_utc_parse).
 *
 * fuzz_ini only calls the number parsers; here each answer is checked:
 *  - an accepted double is finite and prints (%.17g) to text that parses
 *    back to the same value; an accepted long prints back to itself;
 *  - an accepted range has STEP > 0, B >= A and at most 1e7 steps; its
 *    expansion starts at A, never decreases, stays within B (+1e-9 STEP)
 *    and holds at most the points asked for;
 *  - an accepted date is the day util_utc_iso prints for its seconds, and
 *    an accepted time is the moment util_utc_iso prints for its seconds,
 *    which reads back to them (the database's round trip);
 *  - rates are 0 (max) or in (0, 1e6]; aspect ratios > 0; a built-in
 *    section has its surfaces inside its arrays and a terminated name.
 * The input is one C string (cut at the first NUL, as argv is).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "common/opt.h"
#include "common/util.h"
#include "daq/config.h"
#include "model/aero.h"
#include "model/section.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_PTS 10000	/* tank predict's MAX_POINTS */

static void
check_numbers(const char *s)
{
	char buf[64];
	double d, d2, a, b, step;
	long l, l2;
	int k;

	if (util_parse_double(s, &d) == 0) {
		if (!isfinite(d))
			abort();
		snprintf(buf, sizeof buf, "%.17g", d);
		if (util_parse_double(buf, &d2) != 0 || memcmp(&d, &d2, sizeof d) != 0)
			abort();
	}
	if (util_parse_long(s, &l) == 0) {
		snprintf(buf, sizeof buf, "%ld", l);
		if (util_parse_long(buf, &l2) != 0 || l2 != l)
			abort();
	}
	k = -1;
	if (util_parse_bool(s, &k) == 0 && k != 0 && k != 1)
		abort();
	if (util_parse_range(s, &a, &b, &step) == 0 &&
	    (!isfinite(a) || !isfinite(b) || !(step > 0) || !(b >= a) || (b - a) / step > 1e7))
		abort();
}

static void
check_range(const char *s)
{
	static double pts[MAX_PTS + 1];
	double a, b, step;
	int n = 1, i;

	pts[0] = -1.0;	/* a point already in the list is left alone */
	if (opt_range_expand(s, pts + 0, MAX_PTS, &n) != 0) {
		if (n > MAX_PTS || pts[0] != -1.0)
			abort();
		return;
	}
	if (pts[0] != -1.0 || util_parse_range(s, &a, &b, &step) != 0 || n < 2 || n > MAX_PTS)
		abort();
	if (pts[1] != a || a < 0)
		abort();
	for (i = 1; i < n; i++)
		if (!isfinite(pts[i]) || pts[i] > b + 1e-9 * step || (i > 1 && pts[i] < pts[i - 1]))
			abort();
}

static void
check_times(const char *s)
{
	char iso[64];
	double t, t2;

	if (calib_date_parse(s, &t) == 0) {
		if (!isfinite(t))
			abort();
		util_utc_iso(t, iso, sizeof iso);
		if (strncmp(iso, s, 10) != 0)
			abort();	/* the date a record shows is the day it is dated */
	}
	t = util_utc_parse(s);
	if (!isnan(t)) {
		if (!isfinite(t))
			abort();
		util_utc_iso(t, iso, sizeof iso);
		if (strncmp(iso, s, 19) != 0 || (t2 = util_utc_parse(iso)) != t)
			abort();	/* the moment read is the one written */
	}
}

static void
check_words(const char *s)
{
	struct section *sec;
	struct util_err e;
	enum aero_method m;
	double x;
	int rc;

	if (daq_parse_rate(s, &x) == 0 && !(x == 0.0 || (x > 0.0 && x <= 1e6)))
		abort();
	if (opt_pos_or_inf_parse(s, &x) == 0 && !(x > 0.0))
		abort();
	if (aero_method_parse(s, &m) == 0 && strcmp(aero_method_name(m), "unknown") == 0)
		abort();
	if ((sec = malloc(sizeof *sec)) == NULL)
		return;
	util_err_clear(&e);
	rc = section_builtin(s, sec, &e);
	if (rc < 0 && e.msg[0] == '\0')
		abort();
	if (rc == 0 && (memchr(sec->name, '\0', sizeof sec->name) == NULL || sec->n_up < 3 ||
	    sec->n_up > SECTION_MAX_PTS || sec->n_lo < 3 || sec->n_lo > SECTION_MAX_PTS ||
	    !isfinite(section_upper_at(sec, 0.5)) || !isfinite(section_lower_at(sec, 0.5))))
		abort();
	free(sec);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s;

	if ((s = malloc(size + 1)) == NULL)
		return 0;
	memcpy(s, data, size);
	s[size] = '\0';
	check_numbers(s);
	check_range(s);
	check_times(s);
	check_words(s);
	free(s);
	return 0;
}
