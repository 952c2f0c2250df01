/*
 * section_polar.c - a measured 2-D polar as the source of a section's
 * lift slope, zero-lift angle, moment and profile drag (section.h), for a
 * designer who has wind-tunnel or XFOIL data for the section and trusts
 * it over thin-airfoil theory and a flat-plate friction law.
 *
 * The channel-flow lift still comes from the section's coordinates: a
 * polar says nothing about the gap under the wing.  The fit range is the
 * attached-flow part of a polar; rows outside it are kept for the drag.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/section.h"

#define DEG (M_PI / 180.0)

int
section_polar_parse_text(const char *text, const char *label, struct section_polar *out,
    struct util_err *err)
{
	static const char *names[4] = { "alpha_deg", "cl", "cd", "cm" };
	struct section_polar *p = NULL;
	char *copy = NULL, *line, *next, *tok, *save;
	int lineno = 0, rc = -1, ncol = -1, header_done = 0, k;
	double v[4];

	if (label == NULL)
		label = "polar";
	if (text == NULL)
		return util_err_set(err, label, 0, NULL, "no text");
	p = calloc(1, sizeof *p);
	copy = strdup(text);
	if (p == NULL || copy == NULL) {
		util_err_set(err, label, 0, NULL, "out of memory");
		goto out;
	}
	for (line = copy; line != NULL; line = next) {
		char *hash;
		int nt = 0;

		next = strchr(line, '\n');
		if (next != NULL)
			*next++ = '\0';
		lineno++;
		if ((hash = strchr(line, '#')) != NULL)
			*hash = '\0';
		save = NULL;
		tok = strtok_r(line, " \t,\r", &save);
		if (tok == NULL)
			continue;
		if (!header_done && p->n == 0 && (isalpha((unsigned char)tok[0]) || tok[0] == '_')) {
			header_done = 1;	/* a header line of column names */
			continue;
		}
		for (; tok != NULL; tok = strtok_r(NULL, " \t,\r", &save)) {
			if (nt >= 4) {
				util_err_set(err, label, lineno, "", "more than 4 columns (alpha_deg cl cd cm)");
				goto out;
			}
			if (util_parse_double(tok, &v[nt]) != 0) {
				util_err_set(err, label, lineno, names[nt], "not a finite number: '%s'", tok);
				goto out;
			}
			nt++;
		}
		if (nt < 3) {
			util_err_set(err, label, lineno, "", "expected alpha_deg cl cd [cm], got %d column%s",
			    nt, nt == 1 ? "" : "s");
			goto out;
		}
		if (ncol < 0)
			ncol = nt;
		else if (nt != ncol) {
			util_err_set(err, label, lineno, "", "%d columns where the first row had %d", nt,
			    ncol);
			goto out;
		}
		if (p->n >= SECTION_POLAR_MAX) {
			util_err_set(err, label, lineno, "", "more than %d rows", SECTION_POLAR_MAX);
			goto out;
		}
		if (fabs(v[0]) > 90.0) {
			util_err_set(err, label, lineno, "alpha_deg", "%g deg out of range -90..90", v[0]);
			goto out;
		}
		if (p->n > 0 && !(v[0] * DEG > p->alpha_rad[p->n - 1])) {
			util_err_set(err, label, lineno, "alpha_deg", "angles must increase (%g after %g)",
			    v[0], p->alpha_rad[p->n - 1] / DEG);
			goto out;
		}
		if (!(v[2] >= 0.0) || v[2] > 2.0) {
			util_err_set(err, label, lineno, "cd", "%g out of range 0..2", v[2]);
			goto out;
		}
		if (fabs(v[1]) > 5.0) {
			util_err_set(err, label, lineno, "cl", "%g out of range -5..5", v[1]);
			goto out;
		}
		k = p->n++;
		p->alpha_rad[k] = v[0] * DEG;
		p->cl[k] = v[1];
		p->cd[k] = v[2];
		p->cm[k] = nt == 4 ? v[3] : 0.0;
	}
	if (p->n < 3) {
		util_err_set(err, label, 0, NULL, "%d row%s: a polar needs at least 3", p->n,
		    util_plural_s(p->n));
		goto out;
	}
	p->has_cm = ncol == 4;
	{
		struct section_props test = { 0 };

		if (section_polar_props(p, &test) != 0) {
			util_err_set(err, label, 0, "cl", "fewer than 3 rows between %g and %g deg, or a "
			    "lift slope that is not positive there", SECTION_POLAR_FIT_LO_DEG,
			    SECTION_POLAR_FIT_HI_DEG);
			goto out;
		}
	}
	*out = *p;
	rc = 0;
out:
	free(copy);
	free(p);
	return rc;
}

int
section_polar_props(const struct section_polar *p, struct section_props *props)
{
	double x[SECTION_POLAR_MAX], y[SECTION_POLAR_MAX], c0, c1, cov00, cov01, cov11, sumsq,
	    cm = 0.0;
	int i, m = 0;

	if (p == NULL || props == NULL)
		return -1;
	for (i = 0; i < p->n; i++)
		if (p->alpha_rad[i] >= SECTION_POLAR_FIT_LO_DEG * DEG - 1e-12 &&
		    p->alpha_rad[i] <= SECTION_POLAR_FIT_HI_DEG * DEG + 1e-12) {
			x[m] = p->alpha_rad[i];
			y[m] = p->cl[i];
			cm += p->cm[i];
			m++;
		}
	if (m < 3)
		return -1;
	if (gsl_fit_linear(x, 1, y, 1, (size_t)m, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) != 0 ||
	    !(c1 > 0.0) || !isfinite(c0))
		return -1;
	props->a0_per_rad = c1;
	props->alpha_l0_rad = -c0 / c1;
	if (p->has_cm)
		props->cm_ac = cm / m;
	return 0;
}

int
section_polar_cd(const struct section_polar *p, double a, double *cd0)
{
	int lo = 0, hi = p->n - 1, mid;

	if (a <= p->alpha_rad[0]) {
		*cd0 = p->cd[0];
		return a < p->alpha_rad[0] ? AERO_OUT_OF_RANGE : AERO_OK;
	}
	if (a >= p->alpha_rad[p->n - 1]) {
		*cd0 = p->cd[p->n - 1];
		return a > p->alpha_rad[p->n - 1] ? AERO_OUT_OF_RANGE : AERO_OK;
	}
	while (hi - lo > 1) {
		mid = (lo + hi) / 2;
		if (p->alpha_rad[mid] <= a)
			lo = mid;
		else
			hi = mid;
	}
	*cd0 = p->cd[lo] + (p->cd[hi] - p->cd[lo]) * (a - p->alpha_rad[lo]) /
	    (p->alpha_rad[hi] - p->alpha_rad[lo]);
	return AERO_OK;
}
