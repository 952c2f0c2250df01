/*
 * docs.c - report.html, report.md, runs.csv and comparison.csv (see
 * report.h).
 *
 * report.html is self-contained: the PNG figures are inlined as base64
 * data URIs and the style sheet is in the page, so the one file can be
 * mailed or archived and opens in any browser without its directory.
 * report.md links the figure files next to it.
 *
 * Every user string goes through an escaper for its destination:
 * util_html_escape (HTML), md_text (Markdown: backslash escapes for the
 * characters that make emphasis, code, links, tables and headings,
 * entities for HTML, newlines folded) and util_csv_field (CSV,
 * with formula defusing).  Numbers are printed with enough digits to be
 * read back exactly (%.9g in the CSV files); a NaN is an empty CSV field
 * and a dash in the documents.
 */
#include "report/report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_cdf.h>

#include "common/util.h"
#include "model/predict.h"

#define EMPTY_MARK "-"

/* ---- CSV ---- */

static void
csv_num(FILE *f, double v)
{
	if (isfinite(v))
		fprintf(f, "%.9g", v);
}

static void
csv_sep(FILE *f)
{
	fputc(',', f);
}

static FILE *
open_out(const char *dir, const char *name, char *path, size_t len, struct util_err *err)
{
	FILE *f;

	snprintf(path, len, "%s/%s", dir, name);
	if ((f = fopen(path, "w")) == NULL)
		util_err_set(err, path, 0, NULL, "cannot write: %s", strerror(errno));
	return f;
}

static int
close_out(FILE *f, const char *path, struct util_err *err)
{
	int bad = ferror(f);

	if (fclose(f) != 0 || bad)
		return util_err_set(err, path, 0, NULL, "write failed: %s", strerror(errno));
	return 0;
}

static int
write_runs_csv(const struct report_data *d, const char *dir, struct util_err *err)
{
	char path[4096];
	FILE *f;
	size_t i;

	if ((f = open_out(dir, "runs.csv", path, sizeof path, err)) == NULL)
		return -1;
	fprintf(f, "run,seq,status,usable,why,nominal_speed_mps,t1_s,t2_s,window_source,auto_t1_s,"
	    "auto_t2_s,speed_mps,u_speed_mps,drag_n,u_drag_n,trim_deg,u_trim_deg,"
	    "water_temperature_c,density_kgpm3,viscosity_m2ps,fn_vol,fn_l,re,c_t,c_f,"
	    "r_over_w,u_r_over_w,repeat_group,note,"
	    "wetted_reference,wetted_area_m2,wetted_length_m\n");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		int u = r->usable;
		fprintf(f, "%ld,%d,", r->run_id, r->seq);
		util_csv_field(f, r->status);
		fprintf(f, ",%d,", u);
		util_csv_field(f, u ? "" : r->why);
		csv_sep(f); csv_num(f, r->nominal_speed_mps);
		csv_sep(f); csv_num(f, r->t1_s);
		csv_sep(f); csv_num(f, r->t2_s);
		csv_sep(f); fputs(isfinite(r->t1_s) ? (r->window_operator ? "operator" : "auto") : "", f);
		csv_sep(f); csv_num(f, r->auto_t1_s);
		csv_sep(f); csv_num(f, r->auto_t2_s);
		csv_sep(f); csv_num(f, u ? r->speed_mps : NAN);
		csv_sep(f); csv_num(f, u ? r->u_speed_mps : NAN);
		csv_sep(f); csv_num(f, u ? r->drag_n : NAN);
		csv_sep(f); csv_num(f, u ? r->u_drag_n : NAN);
		csv_sep(f); csv_num(f, u ? r->trim_deg : NAN);
		csv_sep(f); csv_num(f, u ? r->u_trim_deg : NAN);
		csv_sep(f); csv_num(f, r->water_temperature_c);
		csv_sep(f); csv_num(f, r->density_kgpm3);
		csv_sep(f); csv_num(f, r->viscosity_m2ps);
		csv_sep(f); csv_num(f, u ? r->nd.fn_vol : NAN);
		csv_sep(f); csv_num(f, u ? r->nd.fn_l : NAN);
		csv_sep(f); csv_num(f, u ? r->nd.re : NAN);
		csv_sep(f); csv_num(f, u ? r->nd.c_t : NAN);
		csv_sep(f); csv_num(f, u ? r->nd.c_f : NAN);
		csv_sep(f); csv_num(f, u ? r->nd.r_over_w : NAN);
		csv_sep(f); csv_num(f, u ? r->u_r_over_w : NAN);
		csv_sep(f);
		if (u && r->repeat_group > 0)
			fprintf(f, "%d", r->repeat_group);
		csv_sep(f); util_csv_field(f, r->note ? r->note : "");
		/* Columns added after the first release go last: readers by position keep working. */
		csv_sep(f); fputs(u ? r->wetted_ref : "", f);
		csv_sep(f); csv_num(f, u ? r->wetted_area_m2 : NAN);
		csv_sep(f); csv_num(f, u ? r->wetted_length_m : NAN);
		fputc('\n', f);
	}
	return close_out(f, path, err);
}

static int
write_comparison_csv(const struct report_data *d, const char *dir, struct util_err *err)
{
	char path[4096];
	FILE *f;
	size_t i;

	if ((f = open_out(dir, "comparison.csv", path, sizeof path, err)) == NULL)
		return -1;
	fprintf(f, "run,seq,speed_mps,fn_vol,r_over_w_test,r_over_w_pred,trim_deg_test,trim_deg_pred,"
	    "u_r_over_w,u_trim_deg,d_r_over_w,rel_r_over_w,d_trim_deg,pred_status,phase,"
	    "density_kgpm3,viscosity_m2ps,"
	    "ship_speed_mps,ship_fn_vol,ship_r_over_w_test,ship_u_r_over_w,ship_r_over_w_pred,"
	    "ship_trim_deg_pred,c_tm,c_fm,c_fs,delta_cf,c_ts,"
	    "wetted_reference,wetted_area_m2,wetted_length_m,ship_why,u_r_over_w_pred_speed\n");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		double pr = r->pred_ok ? r->r_over_w_pred : NAN, pt = r->pred_ok ? r->trim_deg_pred : NAN;
		if (!r->usable)
			continue;
		fprintf(f, "%ld,%d,", r->run_id, r->seq);
		csv_num(f, r->speed_mps);
		csv_sep(f); csv_num(f, r->nd.fn_vol);
		csv_sep(f); csv_num(f, r->nd.r_over_w);
		csv_sep(f); csv_num(f, pr);
		csv_sep(f); csv_num(f, r->trim_deg);
		csv_sep(f); csv_num(f, pt);
		csv_sep(f); csv_num(f, r->u_r_over_w);
		csv_sep(f); csv_num(f, r->u_trim_deg);
		csv_sep(f); csv_num(f, r->nd.r_over_w - pr);
		csv_sep(f); csv_num(f, pr != 0 ? (r->nd.r_over_w - pr) / pr : NAN);
		csv_sep(f); csv_num(f, r->trim_deg - pt);
		csv_sep(f); fputs(r->pred_ok ? predict_status_name(r->pred_status) : "none", f);
		csv_sep(f); util_csv_field(f, r->pred_ok ? r->pred_phase : "");
		csv_sep(f); csv_num(f, r->density_kgpm3);
		csv_sep(f); csv_num(f, r->viscosity_m2ps);
		if (r->ship_ok) {
			csv_sep(f); csv_num(f, r->ship.speed_mps);
			csv_sep(f); csv_num(f, r->ship.fn_vol);
			csv_sep(f); csv_num(f, r->ship.r_over_w);
			csv_sep(f); csv_num(f, r->ship_u_r_over_w);
			csv_sep(f); csv_num(f, r->ship_r_over_w_pred);
			csv_sep(f); csv_num(f, r->ship_trim_deg_pred);
			csv_sep(f); csv_num(f, r->ship.c_tm);
			csv_sep(f); csv_num(f, r->ship.c_fm);
			csv_sep(f); csv_num(f, r->ship.c_fs);
			csv_sep(f); csv_num(f, r->ship.delta_cf);
			csv_sep(f); csv_num(f, r->ship.c_ts);
		} else
			fputs(",,,,,,,,,,,", f);
		/* Added after the first release: last, so readers by position keep working. */
		csv_sep(f); fputs(r->wetted_ref, f);
		csv_sep(f); csv_num(f, r->wetted_area_m2);
		csv_sep(f); csv_num(f, r->wetted_length_m);
		/* Why the ship_* columns are empty, as runs.csv's why says it of a run. */
		csv_sep(f); util_csv_field(f, r->ship_ok ? "" : r->ship_why);
		csv_sep(f); csv_num(f, r->pred_ok ? r->u_r_over_w_pred_speed : NAN);
		fputc('\n', f);
	}
	return close_out(f, path, err);
}

/* ---- shared text helpers ---- */

/*
 * A number in a table cell, or a dash for NaN.  spec is "[+]DIGITS(f|g)[%]":
 * sign always shown, precision, fixed or general, and a trailing " %".
 * (A spec rather than a printf format keeps every format a literal.)
 */
static void
cell(FILE *f, const char *spec, double v)
{
	int sign = 0, prec = 0;
	const char *p = spec;

	if (!isfinite(v)) {
		fputs(EMPTY_MARK, f);
		return;
	}
	if (*p == '+') {
		sign = 1;
		p++;
	}
	while (*p >= '0' && *p <= '9')
		prec = prec * 10 + (*p++ - '0');
	if (*p == 'g')
		fprintf(f, sign ? "%+.*g" : "%.*g", prec, v);
	else
		fprintf(f, sign ? "%+.*f" : "%.*f", prec, v);
	if (*p && p[1] == '%')
		fputs(" %", f);
}

static void
md_text(FILE *f, const char *s)
{
	for (; s && *s; s++) {
		switch (*s) {
		case '\n': case '\r': case '\t': fputc(' ', f); break;
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '\\': case '`': case '*': case '_': case '[': case ']': case '|': case '#':
		case '~':
			fputc('\\', f);
			fputc(*s, f);
			break;
		default: fputc(*s, f);
		}
	}
}

/* Writers for the two document formats share one table layout. */
struct doc {
	FILE *f;
	int html;
	char missing[96];	/* the first figure file that could not be read ("": none) */
};

static void
text(struct doc *o, const char *s)
{
	if (o->html)
		util_html_escape(o->f, s);
	else
		md_text(o->f, s);
}

static void
heading(struct doc *o, int level, const char *s)
{
	if (o->html) {
		fprintf(o->f, "<h%d>", level);
		util_html_escape(o->f, s);
		fprintf(o->f, "</h%d>\n", level);
	} else {
		fprintf(o->f, "\n%.*s ", level, "######");
		md_text(o->f, s);
		fputs("\n\n", o->f);
	}
}

static void
table_start(struct doc *o, const char *const *head, size_t n)
{
	size_t i;

	if (o->html) {
		fputs("<table>\n<tr>", o->f);
		for (i = 0; i < n; i++)
			fprintf(o->f, "<th>%s</th>", head[i]);	/* fixed text, our own markup */
		fputs("</tr>\n", o->f);
	} else {
		fputs("|", o->f);
		for (i = 0; i < n; i++)
			fprintf(o->f, " %s |", head[i]);
		fputs("\n|", o->f);
		for (i = 0; i < n; i++)
			fputs("---|", o->f);
		fputc('\n', o->f);
	}
}

static void
row_start(struct doc *o)
{
	fputs(o->html ? "<tr>" : "|", o->f);
}

static void
td_start(struct doc *o)
{
	fputs(o->html ? "<td>" : " ", o->f);
}

static void
td_end(struct doc *o)
{
	fputs(o->html ? "</td>" : " |", o->f);
}

static void
td_num(struct doc *o, const char *fmt, double v)
{
	td_start(o);
	cell(o->f, fmt, v);
	td_end(o);
}

/* value +- U */
static void
td_pm(struct doc *o, const char *fmt, double v, double u)
{
	td_start(o);
	cell(o->f, fmt, v);
	if (isfinite(u)) {
		fputs(o->html ? " &plusmn; " : " ± ", o->f);
		cell(o->f, fmt, 2 * u);
	}
	td_end(o);
}

static void
td_text(struct doc *o, const char *s)
{
	td_start(o);
	text(o, s ? s : "");
	td_end(o);
}

static void
row_end(struct doc *o)
{
	fputs(o->html ? "</tr>\n" : "\n", o->f);
}

static void
table_end(struct doc *o)
{
	fputs(o->html ? "</table>\n" : "\n", o->f);
}

static void
para(struct doc *o, const char *s)
{
	if (o->html)
		fputs("<p>", o->f);
	text(o, s);
	fputs(o->html ? "</p>\n" : "\n\n", o->f);
}

static void
kv_num(struct doc *o, const char *k, const char *fmt, double v)
{
	row_start(o);
	td_text(o, k);
	td_num(o, fmt, v);
	row_end(o);
}

static void
kv_text(struct doc *o, const char *k, const char *v)
{
	row_start(o);
	td_text(o, k);
	td_text(o, v);
	row_end(o);
}

/* ---- base64 for the inlined figures ---- */

/* A whole binary file (util_read_file is for text and refuses NUL bytes). */
static unsigned char *
read_binary(const char *path, size_t *len)
{
	unsigned char *buf = NULL, *nb;
	size_t cap = 0, n = 0, r;
	FILE *f = fopen(path, "rb");

	if (f == NULL)
		return NULL;
	for (;;) {
		if (n == cap) {
			cap = cap ? 2 * cap : 65536;
			if ((nb = realloc(buf, cap)) == NULL) {
				free(buf);
				fclose(f);
				return NULL;
			}
			buf = nb;
		}
		if ((r = fread(buf + n, 1, cap - n, f)) == 0)
			break;
		n += r;
	}
	if (ferror(f)) {
		free(buf);
		buf = NULL;
	}
	fclose(f);
	*len = n;
	return buf;
}

static int
embed_png(FILE *f, const char *dir, const char *name, const char *alt)
{
	static const char b64[] =
	    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	char path[4096];
	unsigned char *buf;
	size_t len, i;

	snprintf(path, sizeof path, "%s/%s", dir, name);
	if ((buf = read_binary(path, &len)) == NULL)
		return -1;
	fputs("<img alt=\"", f);
	util_html_escape(f, alt);
	fputs("\" src=\"data:image/png;base64,", f);
	for (i = 0; i + 2 < len; i += 3) {
		unsigned v = (unsigned)buf[i] << 16 | (unsigned)buf[i + 1] << 8 | buf[i + 2];
		fputc(b64[v >> 18 & 63], f);
		fputc(b64[v >> 12 & 63], f);
		fputc(b64[v >> 6 & 63], f);
		fputc(b64[v & 63], f);
	}
	if (len - i == 1) {
		unsigned v = (unsigned)buf[i] << 16;
		fprintf(f, "%c%c==", b64[v >> 18 & 63], b64[v >> 12 & 63]);
	} else if (len - i == 2) {
		unsigned v = (unsigned)buf[i] << 16 | (unsigned)buf[i + 1] << 8;
		fprintf(f, "%c%c%c=", b64[v >> 18 & 63], b64[v >> 12 & 63], b64[v >> 6 & 63]);
	}
	fputs("\">\n", f);
	free(buf);
	return 0;
}

/* A file the document names: present, regular and non-empty. */
static int
figure_present(const char *dir, const char *name)
{
	char path[4096];
	struct stat st;

	snprintf(path, sizeof path, "%s/%s", dir, name);
	return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

/*
 * A figure, inlined (HTML) or linked (Markdown).  A file that is not
 * there is recorded in o->missing and fails the document (write_doc): a
 * report without its figures is not a report.
 */
static void
figure(struct doc *o, const char *dir, const char *base, const char *caption, int vector)
{
	static const char *const ext[] = { "png", "svg", "pdf" };
	char name[96];
	size_t k;

	for (k = 0; k < (vector ? UTIL_ARRAY_LEN(ext) : 1) && !o->missing[0]; k++) {
		snprintf(name, sizeof name, "%s.%s", base, ext[k]);
		if (!figure_present(dir, name))
			snprintf(o->missing, sizeof o->missing, "%s", name);
	}
	snprintf(name, sizeof name, "%s.png", base);
	if (o->html) {
		fputs("<figure>\n", o->f);
		if (embed_png(o->f, dir, name, caption) != 0 && !o->missing[0])
			snprintf(o->missing, sizeof o->missing, "%s", name);
		fputs("<figcaption>", o->f);
		util_html_escape(o->f, caption);
		if (vector)
			fprintf(o->f, " (also as %s.svg and %s.pdf)", base, base);
		fputs("</figcaption>\n</figure>\n", o->f);
	} else {
		fprintf(o->f, "![");
		md_text(o->f, caption);
		fprintf(o->f, "](%s)\n\n", name);
		if (vector)
			fprintf(o->f, "Vector versions: [%s.svg](%s.svg), [%s.pdf](%s.pdf).\n\n", base,
			    base, base, base);
	}
}

static const char *
run_label(const struct report_data *d, size_t i, char *buf, size_t len)
{
	if (i < d->n_runs)
		snprintf(buf, len, "run %d (id %ld)", d->runs[i].seq, d->runs[i].run_id);
	else
		snprintf(buf, len, "?");
	return buf;
}

static void
error_row(struct doc *o, const struct report_data *d, const char *what, const struct reduce_errors *e,
    const char *fmt)
{
	char lab[64];

	row_start(o);
	td_text(o, what);
	td_num(o, "0f", (double)e->n);
	if (e->n == 0) {
		td_text(o, EMPTY_MARK); td_text(o, EMPTY_MARK); td_text(o, EMPTY_MARK);
		td_text(o, EMPTY_MARK); td_text(o, EMPTY_MARK); td_text(o, EMPTY_MARK);
		td_text(o, EMPTY_MARK);
	} else {
		td_num(o, fmt, e->mean_signed);
		td_num(o, fmt, e->mean_abs);
		td_num(o, fmt, e->rms);
		td_num(o, fmt, e->max_abs);
		td_text(o, run_label(d, e->i_max, lab, sizeof lab));
		td_num(o, "1f%", 100 * e->mean_abs_rel);
		if (e->n_in_u > 0)
			td_num(o, "2f", e->rms_in_u);
		else
			td_text(o, EMPTY_MARK);
	}
	row_end(o);
}

/* Left out of the model-scale tables (ship 0), or usable but not extrapolated (ship 1). */
static int
run_out_of(const struct report_run *r, int ship)
{
	return ship ? r->usable && !r->ship_ok && r->ship_why[0] : !r->usable;
}

/*
 * The session's lambda against the vehicle file's, where they differ.  The
 * model-scale numbers use the vehicle file too (its model mass in R/W =
 * R / (m g), its volume in Fn_vol, its model in the prediction), so the
 * warning stands in the test conditions and at both comparisons, not only
 * at full scale.
 */
static void
scale_warning(struct doc *o, const struct report_data *d, const char *where)
{
	char buf[512];
	double lam = d->scale_used > 0 ? d->scale_used : d->scale;

	if (!(d->scale > 0 && lam > 0 && fabs(d->scale - lam) > 1e-3 * lam))
		return;
	if (strcmp(where, "full scale") == 0)
		snprintf(buf, sizeof buf, "Warning: the session records lambda = %.6g, which differs "
		    "from the vehicle file's %.6g used here.", d->scale, lam);
	else
		snprintf(buf, sizeof buf, "Warning: the session records lambda = %.6g, which differs "
		    "from the vehicle file's %.6g; the %s uses the vehicle file's model (its mass "
		    "%.4g kg in R/W = R / (m g), its volume in Fn_vol, its prediction), which may "
		    "not be the model that was towed.", d->scale, lam, where, d->model_mass_kg);
	para(o, buf);
}

/* The runs run_out_of picks, each with its reason. */
static void
runs_out_table(struct doc *o, const struct report_data *d, const char *title, int ship)
{
	static const char *const h_out[] = { "run", "id", "status", "why it was left out", "note" };
	size_t i;

	heading(o, 3, title);
	table_start(o, h_out, UTIL_ARRAY_LEN(h_out));
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (!run_out_of(r, ship))
			continue;
		row_start(o);
		td_num(o, "0f", r->seq);
		td_num(o, "0f", (double)r->run_id);
		td_text(o, r->status);
		td_text(o, ship ? r->ship_why : r->why);
		td_text(o, r->note);
		row_end(o);
	}
	table_end(o);
}

/*
 * What k = 2 covers.  It is 95 % only for many degrees of freedom; u_B's
 * s_fit and C come from a calibration fit of a dozen points.  The
 * effective degrees of freedom of u (Welch-Satterthwaite, ISO GUM G.4.1)
 * take u_A with N_eff - 1, u_B with the fit's dof, u_zero as exact (it
 * averages thousands of samples) and u_hyst with h^2 / (4 s_fit^2): h is a
 * measured difference, not a bound known for sure (GUM G.4.2, session.c).
 * k stays 2, as ITTC 7.5-02-01-01 asks and as the
 * stored u_exp is; the sentence gives, per quantity, the smallest nu_eff
 * over the runs and the coverage of k = 2 there (Student t).
 */
static double
chan_nu_eff(const struct report_chan *c)
{
	double den = 0, u4 = pow(c->st.u, 4);

	if (c->st.n_eff > 1)
		den += pow(c->st.u_a, 4) / (c->st.n_eff - 1);
	if (c->calib_dof > 0)
		den += pow(c->st.u_b, 4) / c->calib_dof;
	if (c->u_hyst > 0 && isfinite(c->hyst_dof))
		den += pow(c->u_hyst, 4) / c->hyst_dof;
	return den > 0 ? u4 / den : INFINITY;
}

static void
coverage_para(struct doc *o, const struct report_data *d)
{
	static const char *const qs[] = { "speed", "drag", "trim" };
	char buf[640];
	size_t q, i, j, len;

	len = (size_t)snprintf(buf, sizeof buf, "Coverage: k = 2 is about 95 %% for large degrees "
	    "of freedom only. Effective degrees of freedom of u (Welch-Satterthwaite, ISO GUM "
	    "G.4.1; u_A with N_eff - 1, u_B with the calibration fit's, u_zero exact, u_hyst "
	    "with h^2 / (4 s_fit^2), GUM G.4.2: h is a measured difference), smallest over the "
	    "runs:");
	for (q = 0; q < UTIL_ARRAY_LEN(qs) && len < sizeof buf; q++) {
		double nu = INFINITY;
		long seq = -1;
		for (i = 0; i < d->n_runs; i++) {
			const struct report_run *r = &d->runs[i];
			if (!r->usable)
				continue;
			for (j = 0; j < r->n_chan; j++)
				if (strcmp(r->chan[j].quantity, qs[q]) == 0 &&
				    chan_nu_eff(&r->chan[j]) < nu) {
					nu = chan_nu_eff(&r->chan[j]);
					seq = r->seq;
				}
		}
		if (seq < 0)
			continue;
		if (isfinite(nu))
			len += (size_t)snprintf(buf + len, sizeof buf - len, " %s %.0f (run %ld), k = 2 "
			    "covering %.1f %% (95 %% needs k = %.2f);", qs[q], nu, seq,
			    100 * (1 - 2 * gsl_cdf_tdist_Q(2.0, nu)), gsl_cdf_tdist_Pinv(0.975, nu));
		else
			len += (size_t)snprintf(buf + len, sizeof buf - len, " %s unbounded (run %ld);",
			    qs[q], seq);
	}
	if (len < sizeof buf)
		snprintf(buf + len, sizeof buf - len, " R/W has the drag's.");
	para(o, buf);
}

/*
 * What a comparison figure's error bars show.  With U of R/W near 0.001
 * against a span of 0.2 the bars are shorter than the symbols' radius and
 * cannot be seen, which reads as "no uncertainty drawn".  The sentence
 * gives the largest U, its share of the span the data take (the R/W axis
 * from 0, as the figure draws it; trim autoscales to at least that span),
 * and says when every bar hides behind its symbol: pt 7 at ps 1.1 is 7 px
 * across in the 960x640 PNG, whose plot is about 485 px high, so a bar
 * whose half-length U is under 0.7 % of the span stays inside the disc.
 */
#define FIGURE_SYMBOL_RADIUS_FRAC 0.007

/* Whether any point of a prediction curve is airborne (figures.c draws those dashed). */
static int
curve_airborne(const struct report_curve *c)
{
	size_t i;

	for (i = 0; c->airborne != NULL && i < c->n; i++)
		if (c->airborne[i])
			return 1;
	return 0;
}

static void
bars_note(struct doc *o, const struct report_data *d, int ship, int trim)
{
	const struct report_curve *c = ship ? &d->pred_ship : &d->pred_model;
	double lo = trim ? INFINITY : 0, hi = trim ? -INFINITY : 0, u_max = -1, span;
	long seq = -1;
	char buf[400];
	size_t i;

	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		double y, U;
		if (!r->usable || (ship && !r->ship_ok))
			continue;
		y = trim ? r->trim_deg : ship ? r->ship.r_over_w : r->nd.r_over_w;
		U = 2 * (trim ? r->u_trim_deg : ship ? r->ship_u_r_over_w : r->u_r_over_w);
		if (!isfinite(y) || !isfinite(U))
			continue;
		lo = fmin(lo, y - U);
		hi = fmax(hi, y + U);
		if (U > u_max) {
			u_max = U;
			seq = r->seq;
		}
	}
	if (seq < 0)
		return;
	for (i = 0; i < c->n; i++) {
		double y = trim ? c->trim_deg[i] : c->r_over_w[i];
		if (isfinite(c->fn_vol[i]) && isfinite(y)) {
			lo = fmin(lo, y);
			hi = fmax(hi, y);
		}
	}
	span = hi - lo;
	snprintf(buf, sizeof buf, "Error bars: U = 2u of each test point, at most %.2g%s (run %ld), "
	    "%.2g %% of the %s span of the data%s", u_max, trim ? " deg" : "", seq,
	    span > 0 ? 100 * u_max / span : 0, trim ? "trim" : "R/W",
	    span > 0 && u_max < FIGURE_SYMBOL_RADIUS_FRAC * span ?
	    ": every bar is shorter than its symbol's radius (0.7 % of the span) and hidden "
	    "behind it." : ".");
	para(o, buf);
}

/*
 * The measured speed's part of the comparison: R/W_pred is taken at the
 * measured V, so u(V) reaches the difference through the prediction's
 * slope (session.c, speed_sensitivity).  The sentence names the run where
 * it is largest against that run's own u(R/W).
 */
static void
speed_para(struct doc *o, const struct report_data *d)
{
	char buf[600];
	double m = -1;
	long seq = -1, seq_gap = -1;
	size_t i, at = 0, n_gap = 0;

	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (r->usable && r->pred_ok && r->u_pred_speed_straddles) {
			if (n_gap++ == 0)
				seq_gap = r->seq;
		}
		if (r->usable && r->pred_ok && isfinite(r->u_r_over_w_pred_speed) &&
		    r->u_r_over_w_pred_speed > m) {
			m = r->u_r_over_w_pred_speed;
			seq = r->seq;
			at = i;
		}
	}
	if (seq < 0)
		para(o, "The carriage speed's uncertainty is not propagated into the comparison here "
		    "(no run has both a prediction and a speed u to take the slope over).");
	else {
		snprintf(buf, sizeof buf, "The prediction is taken at the measured speed, whose u(V) "
		    "reaches the comparison through the curve's slope: u(R/W_pred) = |R/W_pred(V + u(V)) "
		    "- R/W_pred(V - u(V))| / 2 (ISO GUM 5.1.2; comparison.csv: u_r_over_w_pred_speed), "
		    "largest at run %ld, %.2g against that run's test u(R/W) %.2g, so the difference's "
		    "u there is %.2g (root sum of squares). It is not in the U of the tables, which is "
		    "the test value's.", seq, m, d->runs[at].u_r_over_w,
		    hypot(d->runs[at].u_r_over_w, m));
		para(o, buf);
	}
	/*
	 * Where V - u(V) and V + u(V) are not both computed equilibria on one
	 * side of take-off, the secant is a jump (planing R/W to the air
	 * drag's) and no slope: those runs have no value, and are said.
	 */
	if (n_gap > 0) {
		snprintf(buf, sizeof buf, "Not computed for %zu run%s (run %ld%s): V - u(V) and "
		    "V + u(V) lie on different sides of take-off, or one has no equilibrium, so "
		    "the prediction jumps there and has no slope to take.", n_gap,
		    util_plural_s((long long)n_gap), seq_gap, n_gap > 1 ? " first" : "");
		para(o, buf);
	}
}

static void
body(struct doc *o, const struct report_data *d, const char *dir)
{
	static const char *const h_err[] = { "quantity", "n", "mean error (test - pred)",
		"mean abs. error", "RMS error", "max abs. error", "where",
		"mean abs. relative error", "RMS of (test - pred) / U" };
	static const char *const h_run[] = { "run", "id", "status", "window (s)", "V (m/s) &plusmn; U",
		"drag (N) &plusmn; U", "trim (deg) &plusmn; U", "Fn<sub>vol</sub>", "Fn<sub>L</sub>",
		"Re", "C<sub>T</sub>", NULL, "R/W &plusmn; U", "group", "note" };
	static const char *const h_run_md[] = { "run", "id", "status", "window (s)", "V (m/s) ± U",
		"drag (N) ± U", "trim (deg) ± U", "Fn_vol", "Fn_L", "Re", "C_T", NULL,
		"R/W ± U", "group", "note" };
	/* h_run's NULL: C_F's heading names the vehicle's line, the one C_F is on */
	enum { H_RUN_CF = 11 };
	const char *h_run_l[UTIL_ARRAY_LEN(h_run)];
	static const char *const h_cmp[] = { "run", "V (m/s)", "Fn<sub>vol</sub>", "R/W test",
		"R/W pred", "&Delta; R/W", "rel.", "trim test (deg)", "trim pred (deg)",
		"&Delta; trim (deg)", "phase", "status" };
	static const char *const h_cmp_md[] = { "run", "V (m/s)", "Fn_vol", "R/W test", "R/W pred",
		"Δ R/W", "rel.", "trim test (deg)", "trim pred (deg)", "Δ trim (deg)", "phase",
		"status" };
	static const char *const h_ship[] = { "run", "V<sub>S</sub> (m/s)", "Fn<sub>vol</sub>",
		"C<sub>TM</sub>", "C<sub>FM</sub>", "C<sub>FS</sub>", "&Delta;C<sub>F</sub>",
		"C<sub>TS</sub>", "R/W ship &plusmn; U", "R/W pred (full scale)", "trim pred (deg)" };
	static const char *const h_ship_md[] = { "run", "V_S (m/s)", "Fn_vol", "C_TM", "C_FM", "C_FS",
		"ΔC_F", "C_TS", "R/W ship ± U", "R/W pred (full scale)", "trim pred (deg)" };
	static const char *const h_grp[] = { "group", "runs", "V (m/s)", "n", "R/W mean", "R/W sd",
		"R/W precision limit (95 %)", "trim mean (deg)", "trim sd (deg)",
		"trim precision limit (deg)" };
	static const char *const h_chan[] = { "run", "channel", "quantity", "unit", "calibration", "n",
		"mean", "sd", "steadiness", "N<sub>eff</sub>", "u<sub>A</sub>", "u<sub>B</sub>",
		"u<sub>zero</sub>", "u<sub>hyst</sub>", "U = 2u" };
	static const char *const h_chan_md[] = { "run", "channel", "quantity", "unit", "calibration",
		"n", "mean", "sd", "steadiness", "N_eff", "u_A", "u_B", "u_zero", "u_hyst", "U = 2u" };
	static const char *const h_kv[] = { "item", "value" };
	static const char *const h_ev[] = { "time (UTC)", "run id", "kind", "detail" };
	static const char *const h_cal[] = { "calibration", "instrument", "quantity", "unit", "date" };
	char buf[640], ver[96];
	double lam;
	size_t i, j, n_out = 0;
	FILE *f = o->f;

	snprintf(buf, sizeof buf, "Validation report: session %ld", d->session_id);
	heading(o, 1, buf);
	snprintf(buf, sizeof buf, "Towing-tank runs of %s set beside the semi-empirical prediction "
	    "(as the seed paper's Figs 13 and 14), generated %s.", d->model && d->model[0] ?
	    d->model : "the model", d->generated_utc);
	para(o, buf);

	heading(o, 2, "Test conditions");
	table_start(o, h_kv, 2);
	kv_text(o, "model", d->model);
	kv_num(o, "scale (lambda)", "4g", d->scale);
	kv_text(o, "tank", d->tank);
	kv_text(o, "operator", d->operator_name);
	kv_text(o, "session created (UTC)", d->created_utc);
	kv_text(o, "water", d->water_kind);
	kv_num(o, "water temperature (C)", "2f", d->water_temperature_c);
	/*
	 * Only a recorded temperature goes through the ITTC tables; without one
	 * the water is the vehicle file's model-scale water, which may be an
	 * explicit density_kgpm3, and the label must not claim the table.
	 */
	if (isfinite(d->water_temperature_c)) {
		kv_num(o, "density (kg/m^3), ITTC 7.5-02-01-03", "4f", d->density_kgpm3);
		kv_num(o, "kinematic viscosity (m^2/s), ITTC 7.5-02-01-03", "5g", d->viscosity_m2ps);
	} else {
		kv_num(o, "density (kg/m^3), the vehicle file's model-scale water (no temperature "
		    "recorded)", "4f", d->density_kgpm3);
		kv_num(o, "kinematic viscosity (m^2/s), the vehicle file's model-scale water (no "
		    "temperature recorded)", "5g", d->viscosity_m2ps);
	}
	kv_num(o, "model mass (kg)", "4g", d->model_mass_kg);
	{
		/*
		 * The usable runs' rates: one value when they agree, else their
		 * range.  Their mean (d->sample_rate_hz) is no run's rate: 50 and
		 * 100 Hz runs read as one 75 Hz session.
		 */
		double lo = INFINITY, hi = -INFINITY;
		for (i = 0; i < d->n_runs; i++)
			if (d->runs[i].usable && isfinite(d->runs[i].sample_rate_hz)) {
				lo = fmin(lo, d->runs[i].sample_rate_hz);
				hi = fmax(hi, d->runs[i].sample_rate_hz);
			}
		if (lo < hi && hi - lo > 1e-9 * hi) {
			snprintf(buf, sizeof buf, "%.6g - %.6g (differs between runs)", lo, hi);
			kv_text(o, "sampling rate (Hz)", buf);
		} else
			kv_num(o, "sampling rate (Hz)", "6g", lo <= hi ? lo : d->sample_rate_hz);
	}
	kv_text(o, "acquisition (source and timing as each run recorded them)", d->acquisition);
	kv_text(o, "database file", d->db_path);
	kv_text(o, "vehicle description", d->vehicle_label);
	if (d->vehicle_text_bytes > 0) {
		snprintf(buf, sizeof buf, "%08lx (%zu bytes)", d->vehicle_crc32,
		    d->vehicle_text_bytes);
		kv_text(o, "vehicle text CRC-32 (zlib; identifies the text, not a secure hash)", buf);
	}
	kv_text(o, "prediction method", d->method);
	/*
	 * The session row stores util_version() alone ("0.1.0 (a9960c7)") and
	 * this report's row named the program: one form for both, so the two
	 * cells compare by eye.  A stored text that already names a program is
	 * shown as it is.
	 */
	if (d->software_version && d->software_version[0] &&
	    strncmp(d->software_version, "towtank ", 8) != 0) {
		snprintf(ver, sizeof ver, "towtank %s", d->software_version);
		kv_text(o, "software that recorded the session", ver);
	} else
		kv_text(o, "software that recorded the session", d->software_version);
	snprintf(ver, sizeof ver, "towtank %s", util_version());
	kv_text(o, "software that wrote this report", ver);
	kv_text(o, "session note", d->session_note);
	table_end(o);
	scale_warning(o, d, "model-scale comparison");
	heading(o, 3, "Calibrations used");
	table_start(o, h_cal, UTIL_ARRAY_LEN(h_cal));
	for (i = 0; i < d->n_calibs; i++) {
		row_start(o);
		td_text(o, d->calibs[i].id);
		td_text(o, d->calibs[i].instrument);
		td_text(o, d->calibs[i].quantity);
		td_text(o, d->calibs[i].unit);
		td_text(o, d->calibs[i].date);
		row_end(o);
	}
	table_end(o);

	heading(o, 2, "Error summary (test minus prediction)");
	table_start(o, h_err, UTIL_ARRAY_LEN(h_err));
	error_row(o, d, "R/W, model scale", &d->err_r_over_w, "4f");
	error_row(o, d, "trim (deg), model scale", &d->err_trim_deg, "3f");
	error_row(o, d, "R/W, full scale (2-D extrapolated)", &d->err_ship_r_over_w, "4f");
	table_end(o);
	para(o, "The mean absolute relative error weighs most the run whose prediction is nearest "
	    "0 (R/W at the lowest speed: a difference far inside U can be tens of per cent of it). "
	    "The last column does not: the RMS of each run's difference in units of its test "
	    "value's U (the prediction's own uncertainty not included); under 1, the prediction "
	    "lies within the test's U on the whole.");
	para(o, "The model-scale prediction is evaluated at each run's measured mean speed and "
	    "water; U = 2u is the expanded uncertainty (k = 2; see the coverage below) of the test "
	    "value, u = sqrt((s/sqrt(N_eff))^2 + u_B^2 + u_zero^2 + u_hyst^2) after ITTC "
	    "7.5-02-01-01. u_B is the "
	    "calibration's part at the window's mean instrument input x, sqrt(s_fit^2 + d'Cd) "
	    "with C the fit's coefficient covariance and d = g(x) - g(x0), g = (1, x, x^2, ...), "
	    "x0 the at-rest zero's input on a zero-subtracted channel (reading and zero share "
	    "the coefficients, ISO GUM 5.2), d = g(x) without a zero; not the record's u_b, "
	    "which is the worst single reading. u_zero is the at-rest zero record's own "
	    "s/sqrt(N_eff) through the calibration's slope (ISO GUM 5.1.2). u_hyst is the "
	    "calibration record's hysteresis h (largest loading/unloading difference) as a "
	    "rectangular distribution of half-width h/2 about the fitted curve, which lies between "
	    "the two branches: u_hyst = h / (2 sqrt(3)) (ISO GUM 4.3.7); the fit's s_fit already "
	    "holds part of that split, so the sum errs high.");
	speed_para(o, d);
	coverage_para(o, d);

	heading(o, 2, "Figures");
	figure(o, dir, "resistance", "R/W against Fn_vol, model scale (seed Fig. 13)", 1);
	bars_note(o, d, 0, 0);
	figure(o, dir, "trim", "Running trim against Fn_vol, model scale (seed Fig. 14)", 1);
	bars_note(o, d, 0, 1);
	figure(o, dir, "resistance_ship", "R/W against Fn_vol at full scale: test extrapolated by the "
	    "2-D method (C_TS = C_TM - C_FM + C_FS + Delta C_F) against the full-scale prediction", 1);
	bars_note(o, d, 1, 0);
	figure(o, dir, "trim_ship", "Running trim against the full-scale prediction", 1);
	bars_note(o, d, 1, 1);
	if (curve_airborne(&d->pred_model) || curve_airborne(&d->pred_ship))
		para(o, "Past take-off the prediction is the airborne answer (hull clear of the water, "
		    "R the air drag, trim set by the wings): it is drawn dashed, with its own legend "
		    "entry, after the gap of speeds with no equilibrium.");

	heading(o, 2, "Runs");
	memcpy(h_run_l, o->html ? h_run : h_run_md, sizeof h_run_l);
	if (d->ship_friction_line == FRICTION_SCHOENHERR)
		h_run_l[H_RUN_CF] = o->html ? "C<sub>F</sub> (Schoenherr)" : "C_F (Schoenherr)";
	else
		h_run_l[H_RUN_CF] = o->html ? "C<sub>F</sub> (ITTC-57)" : "C_F (ITTC-57)";
	table_start(o, h_run_l, UTIL_ARRAY_LEN(h_run));
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (!r->usable) {
			n_out++;
			continue;
		}
		row_start(o);
		td_num(o, "0f", r->seq);
		td_num(o, "0f", (double)r->run_id);
		td_text(o, r->status);
		td_start(o);
		cell(f, "3f", r->t1_s);
		fputs(" - ", f);
		cell(f, "3f", r->t2_s);
		fputs(r->window_operator ? " (operator" : " (auto", f);
		if (r->window_operator && isfinite(r->auto_t1_s)) {
			fputs("; auto ", f);
			cell(f, "3f", r->auto_t1_s);
			fputs(" - ", f);
			cell(f, "3f", r->auto_t2_s);
		}
		fputs(")", f);
		td_end(o);
		td_pm(o, "4f", r->speed_mps, r->u_speed_mps);
		td_pm(o, "4f", r->drag_n, r->u_drag_n);
		td_pm(o, "3f", r->trim_deg, r->u_trim_deg);
		td_num(o, "4f", r->nd.fn_vol);
		td_num(o, "4f", r->nd.fn_l);
		td_num(o, "4g", r->nd.re);
		td_num(o, "5f", r->nd.c_t);
		td_num(o, "5f", r->nd.c_f);
		td_pm(o, "4f", r->nd.r_over_w, r->u_r_over_w);
		td_num(o, "0f", (double)r->repeat_group);
		td_text(o, r->note);
		row_end(o);
	}
	table_end(o);
	if (n_out)
		runs_out_table(o, d, "Runs left out", 0);

	heading(o, 2, "Comparison with the prediction (model scale)");
	scale_warning(o, d, "model-scale comparison");
	table_start(o, o->html ? h_cmp : h_cmp_md, UTIL_ARRAY_LEN(h_cmp));
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		double pr = r->pred_ok ? r->r_over_w_pred : NAN, pt = r->pred_ok ? r->trim_deg_pred : NAN;
		if (!r->usable)
			continue;
		row_start(o);
		td_num(o, "0f", r->seq);
		td_num(o, "4f", r->speed_mps);
		td_num(o, "4f", r->nd.fn_vol);
		td_num(o, "4f", r->nd.r_over_w);
		td_num(o, "4f", pr);
		td_num(o, "+4f", r->nd.r_over_w - pr);
		td_start(o);
		cell(f, "+1f%", pr != 0 ? 100 * (r->nd.r_over_w - pr) / pr : NAN);
		td_end(o);
		td_num(o, "3f", r->trim_deg);
		td_num(o, "3f", pt);
		td_num(o, "+3f", r->trim_deg - pt);
		td_text(o, r->pred_ok ? r->pred_phase : "");
		td_start(o);
		text(o, r->pred_ok ? predict_status_name(r->pred_status) : "no prediction");
		if (r->pred_ok && r->pred_note[0]) {
			fputs(": ", f);
			text(o, r->pred_note);
		}
		td_end(o);
		row_end(o);
	}
	table_end(o);

	heading(o, 2, "Full scale (2-D extrapolation, ITTC)");
	/* The lambda the numbers below were computed with, which is the vehicle
	 * file's; the session's is named beside it when the two differ. */
	lam = d->scale_used > 0 ? d->scale_used : d->scale;
	snprintf(buf, sizeof buf, "Each run is Froude-scaled by lambda = %.4g (the vehicle file's) "
	    "and its resistance extrapolated with C_TS = C_TM - C_FM + C_FS + Delta C_F (%s "
	    "friction, form factor 0, Delta C_F the vehicle file's roughness_allowance, the one the "
	    "full-scale prediction carries), ship water density %.2f kg/m^3, viscosity %.4g m^2/s, "
	    "displacement %.5g kg.", lam, d->ship_friction_line == FRICTION_SCHOENHERR ?
	    "Schoenherr" : "ITTC-57", d->ship_density_kgpm3, d->ship_viscosity_m2ps,
	    d->ship_mass_kg);
	para(o, buf);
	{
		size_t n_run = 0, n_static = 0;
		for (i = 0; i < d->n_runs; i++) {
			const struct report_run *r = &d->runs[i];
			if (!r->usable || !r->ship_ok)
				continue;
			if (strcmp(r->wetted_ref, "running") == 0)
				n_run++;
			else
				n_static++;
		}
		snprintf(buf, sizeof buf, "Reference surface (runs.csv, comparison.csv: "
		    "wetted_reference): C_T, C_F and the extrapolation of the %zu run%s whose "
		    "model-scale prediction is planing use that prediction's running wetted area "
		    "lambda b^2 / cos(beta) and wetted length lambda b (ITTC 7.5-02-05-01, 3.8.3); "
		    "the %zu other%s the static wetted area and waterline length. Air and spray drag "
		    "in the measured resistance are scaled with C_T, not as the full-scale prediction "
		    "computes them.", n_run, util_plural_s((long long)n_run), n_static,
		    util_plural_s((long long)n_static));
		para(o, buf);
	}
	scale_warning(o, d, "full scale");
	table_start(o, o->html ? h_ship : h_ship_md, UTIL_ARRAY_LEN(h_ship));
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (!r->usable || !r->ship_ok)
			continue;
		row_start(o);
		td_num(o, "0f", r->seq);
		td_num(o, "3f", r->ship.speed_mps);
		td_num(o, "4f", r->ship.fn_vol);
		td_num(o, "5f", r->ship.c_tm);
		td_num(o, "5f", r->ship.c_fm);
		td_num(o, "5f", r->ship.c_fs);
		td_num(o, "5f", r->ship.delta_cf);
		td_num(o, "5f", r->ship.c_ts);
		td_pm(o, "4f", r->ship.r_over_w, r->ship_u_r_over_w);
		td_num(o, "4f", r->ship_r_over_w_pred);
		td_num(o, "3f", r->ship_trim_deg_pred);
		row_end(o);
	}
	table_end(o);
	/* A usable run missing above says why, as the runs left out do. */
	n_out = 0;
	for (i = 0; i < d->n_runs; i++)
		n_out += run_out_of(&d->runs[i], 1);
	if (n_out)
		runs_out_table(o, d, "Runs not extrapolated to full scale", 1);

	heading(o, 2, "Repeat runs (ITTC repeat sets)");
	table_start(o, h_grp, UTIL_ARRAY_LEN(h_grp));
	for (i = 0; i < d->n_groups; i++) {
		const struct report_group *g = &d->groups[i];
		row_start(o);
		td_num(o, "0f", (double)g->group);
		td_text(o, g->runs);
		td_num(o, "3f", g->speed_mps);
		td_num(o, "0f", (double)g->r_over_w.n);
		/* One run has no spread to show: "-" (unknown), not a measured 0. */
		td_num(o, "4f", g->r_over_w.mean);
		td_num(o, "4f", g->r_over_w.n > 1 ? g->r_over_w.sd : NAN);
		td_num(o, "4f", g->r_over_w.precision_limit);
		td_num(o, "3f", g->trim_deg.mean);
		td_num(o, "3f", g->trim_deg.n > 1 ? g->trim_deg.sd : NAN);
		td_num(o, "3f", g->trim_deg.precision_limit);
		row_end(o);
	}
	table_end(o);

	heading(o, 2, "Channel statistics in the steady window");
	table_start(o, o->html ? h_chan : h_chan_md, UTIL_ARRAY_LEN(h_chan));
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (!r->usable)
			continue;
		for (j = 0; j < r->n_chan; j++) {
			const struct report_chan *c = &r->chan[j];
			row_start(o);
			td_num(o, "0f", r->seq);
			td_text(o, c->name);
			td_text(o, c->quantity);
			td_text(o, c->unit);
			td_text(o, c->calib_id[0] ? c->calib_id : "(volts)");
			td_num(o, "0f", (double)c->st.n);
			td_num(o, "6g", c->st.mean);
			td_num(o, "4g", c->st.sd);
			td_start(o);
			cell(f, "2f%", 100 * c->st.steadiness);
			td_end(o);
			td_num(o, "0f", c->st.n_eff);
			td_num(o, "3g", c->st.u_a);
			td_num(o, "3g", c->st.u_b);
			td_num(o, "3g", c->u_zero > 0 ? c->u_zero : NAN);
			td_num(o, "3g", c->u_hyst > 0 ? c->u_hyst : NAN);
			td_num(o, "3g", c->st.u_exp);
			row_end(o);
		}
	}
	table_end(o);
	para(o, "Steadiness is (max - mean)/max over ten block means of the window; N_eff is N "
	    "divided by the integrated autocorrelation time (Sokal's window, c = 5).");

	heading(o, 2, "Events");
	if (d->n_events == 0)
		para(o, "No events were recorded in this session.");
	else {
		table_start(o, h_ev, UTIL_ARRAY_LEN(h_ev));
		for (i = 0; i < d->n_events; i++) {
			const struct report_event *ev = &d->events[i];
			row_start(o);
			td_text(o, ev->t_utc);
			if (ev->run_id > 0)
				td_num(o, "0f", (double)ev->run_id);
			else
				td_text(o, "session");
			td_text(o, ev->kind);
			td_text(o, ev->detail);
			row_end(o);
		}
		table_end(o);
		if (d->n_events_total > d->n_events) {
			snprintf(buf, sizeof buf, "%zu more events are in the database (tank runs, "
			    "the events table).", d->n_events_total - d->n_events);
			para(o, buf);
		}
	}

	heading(o, 2, "Time histories");
	para(o, "Speed, drag and trim of each run; the shaded band is the steady window in force "
	    "(blue: detected, amber: set by the operator).");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		char base[32], cap[64];
		if (r->hist.n < 2)
			continue;
		snprintf(base, sizeof base, "run_%03d", r->seq);
		snprintf(cap, sizeof cap, "Run %d (id %ld)", r->seq, r->run_id);
		figure(o, dir, base, cap, 0);
	}
}

static int
write_doc(const struct report_data *d, const char *dir, int html, struct util_err *err)
{
	char path[4096];
	struct doc o;
	FILE *f;

	if ((f = open_out(dir, html ? "report.html" : "report.md", path, sizeof path, err)) == NULL)
		return -1;
	o.f = f;
	o.html = html;
	o.missing[0] = '\0';
	if (html) {
		fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
		    "<title>Validation report: session %ld</title>\n<style>\n"
		    "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:2em;"
		    "max-width:75em;color:#222}\n"
		    "table{border-collapse:collapse;margin:0.5em 0 1.5em 0;font-size:0.85em}\n"
		    "td,th{border:1px solid #bbb;padding:0.2em 0.5em;text-align:right}\n"
		    "th{background:#eef2f8}\ntd:last-child{text-align:left}\n"
		    "figure{margin:1em 0}\nimg{max-width:100%%;height:auto;border:1px solid #ddd}\n"
		    "figcaption{font-size:0.9em;color:#444}\n"
		    "</style>\n</head>\n<body>\n", d->session_id);
	}
	body(&o, d, dir);
	if (html)
		fputs("</body>\n</html>\n", f);
	if (close_out(f, path, err) != 0)
		return -1;
	if (o.missing[0])
		return util_err_set(err, path, 0, NULL, "figure %s is missing or empty (not written "
		    "by gnuplot, or unreadable)", o.missing);
	return 0;
}

int
report_docs_write(const struct report_data *d, const char *dir, struct util_err *err)
{
	if (write_runs_csv(d, dir, err) != 0 || write_comparison_csv(d, dir, err) != 0 ||
	    write_doc(d, dir, 0, err) != 0 || write_doc(d, dir, 1, err) != 0)
		return -1;
	return 0;
}
