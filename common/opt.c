/*
 * opt.c - command-line value parsers (see opt.h), moved out of
 * cli/cmd_predict.c and cli/cmd_aero.c unchanged in behaviour so that they
 * are fuzzed as linked.
 */
#include "common/opt.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/util.h"

int
opt_range_expand(const char *arg, double *out, int max, int *n)
{
	double a, b, step;
	long i;

	if (util_parse_range(arg, &a, &b, &step) != 0 || a < 0)
		return -1;
	for (i = 0;; i++) {
		double x = a + (double)i * step;

		if (x > b + 1e-9 * step)
			break;
		if (*n >= max)
			return -1;
		out[(*n)++] = x;
	}
	return 0;
}

int
opt_pos_or_inf_parse(const char *s, double *out)
{
	double d;

	if (strcmp(s, "inf") == 0 || strcmp(s, "infinity") == 0) {
		*out = INFINITY;
		return 0;
	}
	if (util_parse_double(s, &d) != 0 || !(d > 0.0))
		return -1;
	*out = d;
	return 0;
}

int
opt_vary_split(char *spec, char **key, char **vals, int max, int *n, char *msg, size_t len)
{
	char *eq = strchr(spec, '='), *tok, *next;
	int k, nall = 0, empty = 0;

	*n = 0;
	if (eq == NULL || eq == spec || eq[1] == '\0') {
		snprintf(msg, len, "'%s' is not KEY=V1,V2,...", spec);
		return -1;
	}
	*eq = '\0';
	*key = spec;
	/*
	 * Not strtok: it skips an empty value between commas, so "4500,,7500"
	 * ran two variants where the user wrote (or lost) three.
	 */
	for (tok = eq + 1, k = 1; tok != NULL; tok = next, k++) {
		if ((next = strchr(tok, ',')) != NULL)
			*next++ = '\0';
		nall = k;
		if (tok[strspn(tok, " \t")] == '\0') {
			if (empty == 0)
				empty = k;
			continue;
		}
		if (*n >= max) {
			snprintf(msg, len, "at most %d values", max);
			return -1;
		}
		vals[(*n)++] = tok;
	}
	if (*n == 0) {
		snprintf(msg, len, "no values");
		return -1;
	}
	if (empty != 0) {
		snprintf(msg, len, "value %d of %d is empty", empty, nall);
		return -1;
	}
	return 0;
}
