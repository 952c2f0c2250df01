/*
 * opt.h - parsers of command-line values that are more than one number:
 * a list of points "A:B:STEP", "a positive number or inf", and the
 * "KEY=V1,V2,..." of a parametric study.  They live here, not in the
 * command files, so the fuzz harness (tests/fuzz/fuzz_options.c) links
 * the very code `tank` runs.  None prints; the caller words the error.
 */
#ifndef TOWTANK_OPT_H
#define TOWTANK_OPT_H

#include <stddef.h>

/*
 * Append the points a, a + STEP, ... up to b (the last kept if within
 * 1e-9 STEP of b) of arg "A:B:STEP" (util_parse_range, A >= 0) to out,
 * which holds *n points of max.  0 with *n advanced; -1 when arg is not
 * such a range or the points would pass max (out[*n..] may then hold
 * some of them, *n says how many were appended before it stopped).
 */
int opt_range_expand(const char *arg, double *out, int max, int *n);

/* A number > 0, or "inf"/"infinity" (INFINITY).  0 with *out set, else -1. */
int opt_pos_or_inf_parse(const char *s, double *out);

/*
 * Split spec "KEY=V1,V2,..." in place: *key points at KEY, vals[0..*n)
 * at the values.  0, or -1 with msg saying why ("not KEY=V1,V2,...", "at
 * most MAX values", "no values", "value K of N is empty": an empty or
 * blank value, between two commas or at an end, is refused, never
 * skipped); spec may then be cut at the '=' and the commas.
 */
int opt_vary_split(char *spec, char **key, char **vals, int max, int *n, char *msg,
    size_t len);

#endif
