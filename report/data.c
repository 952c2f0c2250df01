/*
 * data.c - the report's in-memory result: freeing it, and the session-wide
 * figures derived from the per-run results (repeat groups with their
 * spread, error summaries).  Kept apart from the loader so tests can fill
 * a report_data by hand and get the same summaries the program prints.
 */
#include "report/report.h"
#include "report/session.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void
report_series_free(struct report_series *s)
{
	free(s->t_s);
	free(s->speed_mps);
	free(s->drag_t_s);
	free(s->drag_n);
	free(s->trim_t_s);
	free(s->trim_deg);
	free(s->speed_gap);
	free(s->drag_gap);
	free(s->trim_gap);
	memset(s, 0, sizeof *s);
}

static void
curve_free(struct report_curve *c)
{
	free(c->fn_vol);
	free(c->r_over_w);
	free(c->trim_deg);
	free(c->airborne);
	memset(c, 0, sizeof *c);
}

void
report_data_free(struct report_data *d)
{
	size_t i;

	if (d == NULL)
		return;
	for (i = 0; i < d->n_runs; i++) {
		free(d->runs[i].note);
		free(d->runs[i].chan);
		report_series_free(&d->runs[i].hist);
	}
	free(d->runs);
	free(d->groups);
	free(d->calibs);
	free(d->events);
	free(d->tank);
	free(d->model);
	free(d->operator_name);
	free(d->session_note);
	free(d->created_utc);
	free(d->software_version);
	free(d->vehicle_label);
	free(d->db_path);
	free(d->acquisition);
	free(d->method);
	curve_free(&d->pred_model);
	curve_free(&d->pred_ship);
	memset(d, 0, sizeof *d);
}

/* A group whose spread could not be computed (a value is NaN: no vehicle, no
 * trim channel): NaN, printed "-", never 0 read as a measured zero scatter. */
static void
spread_unknown(struct reduce_spread *sp, size_t n)
{
	sp->n = n;
	sp->mean = sp->sd = sp->precision_limit = NAN;
}

int
report_data_summarise(struct report_data *d, double group_tol_mps)
{
	double *key = NULL, *a = NULL, *b = NULL, *c = NULL, *e = NULL, *g2 = NULL;
	double *ua = NULL, *uc = NULL, *ug = NULL;	/* U = 2u of a, c and key */
	size_t *idx = NULL, n = 0, i, j, k, m;
	int *grp = NULL, ng, rc = -1;

	free(d->groups);
	d->groups = NULL;
	d->n_groups = 0;
	memset(&d->err_r_over_w, 0, sizeof d->err_r_over_w);
	memset(&d->err_trim_deg, 0, sizeof d->err_trim_deg);
	memset(&d->err_ship_r_over_w, 0, sizeof d->err_ship_r_over_w);
	for (i = 0; i < d->n_runs; i++)
		d->runs[i].repeat_group = 0;
	if (d->n_runs == 0)
		return 0;
	m = d->n_runs;
	key = malloc(m * sizeof *key);
	idx = malloc(m * sizeof *idx);
	grp = malloc(m * sizeof *grp);
	a = malloc(m * sizeof *a);
	b = malloc(m * sizeof *b);
	c = malloc(m * sizeof *c);
	e = malloc(m * sizeof *e);
	g2 = malloc(m * sizeof *g2);
	ua = malloc(m * sizeof *ua);
	uc = malloc(m * sizeof *uc);
	ug = malloc(m * sizeof *ug);
	if (!key || !idx || !grp || !a || !b || !c || !e || !g2 || !ua || !uc || !ug)
		goto out;
	for (i = 0; i < m; i++) {
		const struct report_run *r = &d->runs[i];
		if (!r->usable)
			continue;
		key[n] = isfinite(r->nominal_speed_mps) ? r->nominal_speed_mps : r->speed_mps;
		idx[n++] = i;
	}
	if (n == 0) {
		rc = 0;
		goto out;
	}
	if ((ng = reduce_group_repeats(key, n, group_tol_mps, grp)) < 0)
		goto out;
	if ((d->groups = calloc((size_t)ng, sizeof *d->groups)) == NULL)
		goto out;
	d->n_groups = (size_t)ng;
	for (i = 0; i < n; i++)
		d->runs[idx[i]].repeat_group = grp[i];
	for (j = 0; j < (size_t)ng; j++) {
		struct report_group *gr = &d->groups[j];
		size_t len = 0;
		double vs = 0;
		gr->group = (int)j + 1;
		k = 0;
		for (i = 0; i < n; i++) {
			const struct report_run *r = &d->runs[idx[i]];
			if (grp[i] != gr->group)
				continue;
			a[k] = r->nd.r_over_w;
			b[k] = r->trim_deg;
			vs += r->speed_mps;
			if (len + 12 < sizeof gr->runs)
				len += (size_t)snprintf(gr->runs + len, sizeof gr->runs - len, "%s%d",
				    k ? ", " : "", r->seq);
			k++;
		}
		gr->speed_mps = vs / (double)k;
		if (reduce_spread_compute(a, k, &gr->r_over_w) != 0)
			spread_unknown(&gr->r_over_w, k);
		if (reduce_spread_compute(b, k, &gr->trim_deg) != 0)
			spread_unknown(&gr->trim_deg, k);
	}
	/* Error summaries: indices into d->runs, so i_max names the run. */
	for (i = 0; i < m; i++) {
		const struct report_run *r = &d->runs[i];
		int ok = r->usable && r->pred_ok;
		a[i] = ok ? r->nd.r_over_w : NAN;
		b[i] = ok ? r->r_over_w_pred : NAN;
		c[i] = ok ? r->trim_deg : NAN;
		e[i] = ok ? r->trim_deg_pred : NAN;
		ua[i] = 2 * r->u_r_over_w;
		uc[i] = 2 * r->u_trim_deg;
		ok = r->usable && r->ship_ok && isfinite(r->ship_r_over_w_pred);
		key[i] = ok ? r->ship.r_over_w : NAN;
		g2[i] = ok ? r->ship_r_over_w_pred : NAN;
		ug[i] = 2 * r->ship_u_r_over_w;
	}
	if (reduce_errors_compute(a, b, m, &d->err_r_over_w) == 0)
		reduce_errors_in_u(a, b, ua, m, &d->err_r_over_w);
	if (reduce_errors_compute(c, e, m, &d->err_trim_deg) == 0)
		reduce_errors_in_u(c, e, uc, m, &d->err_trim_deg);
	if (reduce_errors_compute(key, g2, m, &d->err_ship_r_over_w) == 0)
		reduce_errors_in_u(key, g2, ug, m, &d->err_ship_r_over_w);
	rc = 0;
out:
	free(key);
	free(idx);
	free(grp);
	free(a);
	free(b);
	free(c);
	free(e);
	free(g2);
	free(ua);
	free(uc);
	free(ug);
	return rc;
}
