/*
 * test_report_docs.c - the report writers on a hand-filled result, and the
 * reduction tables of the database:
 *
 *  - every file is written and valid: PNG signature, SVG that is
 *    well-formed XML (checked with xmllint when installed, else a root
 *    element test), PDF header and trailer, HTML with the figures inlined;
 *  - hostile strings in notes and names (gnuplot system(), backquotes,
 *    shell substitutions, HTML tags, quotes, newlines) come out as text:
 *    no marker file is created, no raw tag appears in the HTML, and CSV
 *    fields stay one field;
 *  - gnuplot's failures are reported: a fake gnuplot that exits 1 with a
 *    message, and one that does not exist;
 *  - windows: an operator's window survives a later detection; results
 *    round-trip with NaN as NULL.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/util.h"
#include "db/db.h"
#include "db/db_reduce.h"
#include "report/gnuplot.h"
#include "report/report.h"


static char marker[160];
static char tmpdir[128];

static const char *hostile[] = {
	"<script>alert(1)</script> & \"quotes\" 'single'",
	"system(\"touch MARK\") `touch MARK` $(touch MARK)",
	"'; system('touch MARK'); print '",
	"line1\nline2 | pipe * star _under_ [link](x) ! # \\ back",
	"=HYPERLINK(\"http://x\") ,comma",
};

static char *
expand_mark(const char *s)
{
	size_t n = strlen(s) + 8 * strlen(marker) + 1, o = 0;
	char *r = malloc(n);
	const char *p;

	assert_non_null(r);
	for (p = s; *p;) {
		if (strncmp(p, "MARK", 4) == 0) {
			o += (size_t)snprintf(r + o, n - o, "%s", marker);
			p += 4;
		} else
			r[o++] = *p++;
	}
	r[o] = '\0';
	return r;
}

static char *
dup_s(const char *s)
{
	char *r = strdup(s);
	assert_non_null(r);
	return r;
}

/* A session of six runs at three speeds (two repeats each), all numbers made up but consistent. */
static void
fill(struct report_data *d)
{
	size_t i, k;

	memset(d, 0, sizeof *d);
	d->session_id = 7;
	d->tank = expand_mark(hostile[1]);
	d->model = dup_s(hostile[0]);
	d->operator_name = expand_mark(hostile[2]);
	d->session_note = dup_s(hostile[3]);
	d->created_utc = dup_s("2026-12-13T00:00:00Z");
	d->software_version = dup_s("towtank test");
	d->vehicle_label = expand_mark(hostile[1]);
	d->method = dup_s("amiri2014");
	snprintf(d->water_kind, sizeof d->water_kind, "fresh");
	d->water_temperature_c = 15;
	d->density_kgpm3 = 999.1026;
	d->viscosity_m2ps = 1.1386e-6;
	d->scale = 15.28;
	d->sample_rate_hz = 500;
	d->ship_density_kgpm3 = 1025.9;
	d->ship_viscosity_m2ps = 1.1892e-6;
	d->ship_mass_kg = 6600;
	d->model_mass_kg = 1.805;
	d->n_calibs = 1;
	d->calibs = calloc(1, sizeof *d->calibs);
	assert_non_null(d->calibs);
	snprintf(d->calibs[0].id, sizeof d->calibs[0].id, "<b>lc50</b>");
	d->n_runs = 7;
	d->runs = calloc(d->n_runs, sizeof *d->runs);
	assert_non_null(d->runs);
	for (i = 0; i < d->n_runs; i++) {
		struct report_run *r = &d->runs[i];
		double v = 1.0 + 0.6 * (double)(i / 2);
		r->run_id = 100 + (long)i;
		r->seq = (int)i + 1;
		r->note = i < UTIL_ARRAY_LEN(hostile) ? expand_mark(hostile[i]) : dup_s("");
		snprintf(r->status, sizeof r->status, "ok");
		r->nominal_speed_mps = v;
		r->usable = i != 6;
		snprintf(r->why, sizeof r->why, "the carriage did not move <b>");
		r->t1_s = 2.0;
		r->t2_s = 6.0;
		r->auto_t1_s = 2.1;
		r->auto_t2_s = 6.1;
		r->window_operator = i == 1;
		r->speed_mps = v + 0.001 * (double)i;
		r->u_speed_mps = 0.002;
		r->drag_n = 1.5 * v;
		r->u_drag_n = 0.05;
		r->trim_deg = 2 + v;
		r->u_trim_deg = 0.05;
		r->density_kgpm3 = 999.1026;
		r->viscosity_m2ps = 1.1386e-6;
		r->water_temperature_c = 15;
		r->nd.fn_vol = r->speed_mps / 1.093;
		r->nd.r_over_w = r->drag_n / (1.805 * 9.81);
		r->u_r_over_w = r->u_drag_n / (1.805 * 9.81);
		r->pred_ok = 1;
		snprintf(r->pred_phase, sizeof r->pred_phase, "planing");
		r->r_over_w_pred = r->nd.r_over_w * 1.1;
		r->trim_deg_pred = r->trim_deg - 0.2;
		r->ship_ok = 1;
		r->ship.fn_vol = r->nd.fn_vol;
		r->ship.r_over_w = r->nd.r_over_w * 0.8;
		r->ship_r_over_w_pred = r->nd.r_over_w * 0.85;
		r->n_chan = 1;
		r->chan = calloc(1, sizeof *r->chan);
		assert_non_null(r->chan);
		snprintf(r->chan[0].name, sizeof r->chan[0].name, "<i>drag</i>");
		r->hist.n = 50;
		r->hist.t_s = calloc(50, sizeof(double));
		r->hist.speed_mps = calloc(50, sizeof(double));
		r->hist.drag_t_s = calloc(50, sizeof(double));
		r->hist.drag_n = calloc(50, sizeof(double));
		r->hist.trim_t_s = calloc(50, sizeof(double));
		r->hist.trim_deg = calloc(50, sizeof(double));
		for (k = 0; k < 50; k++) {
			r->hist.t_s[k] = r->hist.drag_t_s[k] = r->hist.trim_t_s[k] = 0.2 * (double)k;
			r->hist.speed_mps[k] = v * fmin(1, 0.2 * (double)k);
			r->hist.drag_n[k] = 1.5 * r->hist.speed_mps[k];
			r->hist.trim_deg[k] = 2 + r->hist.speed_mps[k];
		}
	}
	d->have_pred = d->have_ship = 1;
	d->pred_model.n = d->pred_ship.n = 20;
	d->pred_model.fn_vol = calloc(20, sizeof(double));
	d->pred_model.r_over_w = calloc(20, sizeof(double));
	d->pred_model.trim_deg = calloc(20, sizeof(double));
	d->pred_ship.fn_vol = calloc(20, sizeof(double));
	d->pred_ship.r_over_w = calloc(20, sizeof(double));
	d->pred_ship.trim_deg = calloc(20, sizeof(double));
	for (k = 0; k < 20; k++) {
		d->pred_model.fn_vol[k] = d->pred_ship.fn_vol[k] = 0.2 * (double)k;
		d->pred_model.r_over_w[k] = 0.05 + 0.01 * (double)k;
		d->pred_ship.r_over_w[k] = 0.04 + 0.008 * (double)k;
		d->pred_model.trim_deg[k] = d->pred_ship.trim_deg[k] = 1 + 0.2 * (double)k;
	}
	d->pred_model.r_over_w[5] = NAN;	/* a failed point: a gap, not an error */
	snprintf(d->generated_utc, sizeof d->generated_utc, "2026-12-13T01:00:00Z");
	assert_int_equal(report_data_summarise(d, 0.01), 0);
}

static char *
slurp(const char *name, size_t *len)
{
	char path[512];
	struct stat sb;
	char *s;
	FILE *f;

	snprintf(path, sizeof path, "%s/%s", tmpdir, name);
	if ((f = fopen(path, "rb")) == NULL || fstat(fileno(f), &sb) != 0)
		fail_msg("%s: missing", path);
	s = malloc((size_t)sb.st_size + 1);
	assert_non_null(s);
	*len = fread(s, 1, (size_t)sb.st_size, f);
	assert_int_equal(*len, (size_t)sb.st_size);
	s[*len] = '\0';
	fclose(f);
	return s;
}

static void
check_png(const char *name)
{
	size_t len;
	char *s = slurp(name, &len);

	assert_true(len > 100);
	assert_memory_equal(s, "\x89PNG\r\n\x1a\n", 8);
	free(s);
}

static void
check_svg(const char *name)
{
	char cmd[700];
	size_t len;
	char *s = slurp(name, &len);
	int rc;

	assert_non_null(strstr(s, "<svg"));
	assert_non_null(strstr(s, "</svg>"));
	free(s);
	if (access("/usr/bin/xmllint", X_OK) == 0) {
		/* Paths are ours (mkdtemp), no user text in this command. */
		snprintf(cmd, sizeof cmd, "/usr/bin/xmllint --noout '%s/%s' 2>&1", tmpdir, name);
		rc = system(cmd);
		assert_int_equal(rc, 0);
	}
}

static void
check_pdf(const char *name)
{
	size_t len;
	char *s = slurp(name, &len);

	assert_true(len > 100);
	assert_memory_equal(s, "%PDF-", 5);
	/* The trailer in the last 64 bytes. */
	s[len] = '\0';
	assert_non_null(strstr(s + (len > 64 ? len - 64 : 0), "%%EOF"));
	free(s);
}

static void
test_writers_and_hostile_text(void **state)
{
	struct report_data d;
	struct util_err err;
	static const char *const bases[] = { "resistance", "trim", "resistance_ship", "trim_ship" };
	char name[64], *html, *md, *csv, *p;
	size_t i, len, lines;

	fill(&d);
	assert_int_equal(d.n_groups, 3);
	assert_int_equal(d.runs[0].repeat_group, 1);
	assert_int_equal(d.runs[1].repeat_group, 1);
	assert_int_equal(d.err_r_over_w.n, 6);
	util_err_clear(&err);
	if (report_figures_write(&d, tmpdir, NULL, &err) != 0)
		fail_msg("figures: %s", err.msg);
	assert_int_equal(report_docs_write(&d, tmpdir, &err), 0);
	for (i = 0; i < UTIL_ARRAY_LEN(bases); i++) {
		snprintf(name, sizeof name, "%s.png", bases[i]);
		check_png(name);
		snprintf(name, sizeof name, "%s.svg", bases[i]);
		check_svg(name);
		snprintf(name, sizeof name, "%s.pdf", bases[i]);
		check_pdf(name);
	}
	check_png("run_001.png");
	check_png("run_007.png");
	/* Nothing ran. */
	assert_int_equal(access(marker, F_OK), -1);

	html = slurp("report.html", &len);
	assert_non_null(strstr(html, "<!DOCTYPE html>"));
	assert_non_null(strstr(html, "</html>"));
	assert_null(strstr(html, "<script>"));
	assert_null(strstr(html, "<b>lc50"));
	assert_null(strstr(html, "<i>drag"));
	assert_non_null(strstr(html, "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;quotes&quot;"));
	assert_non_null(strstr(html, "data:image/png;base64,iVBORw0KGgo"));	/* PNG inlined */
	assert_null(strstr(html, "src=\"resistance.png"));	/* self-contained */
	free(html);

	md = slurp("report.md", &len);
	assert_null(strstr(md, "<script>"));
	assert_non_null(strstr(md, "line1 line2 \\| pipe \\* star \\_under\\_"));
	assert_non_null(strstr(md, "](resistance.png)"));
	free(md);

	/* CSV: one header and one line per run, the hostile notes quoted in one field. */
	csv = slurp("runs.csv", &len);
	for (lines = 0, p = csv; *p; p++) {
		if (*p == '"') {	/* skip a quoted field, newlines included */
			for (p++; *p && !(*p == '"' && p[1] != '"'); p++)
				if (*p == '"')
					p++;
			continue;
		}
		lines += *p == '\n';
	}
	assert_int_equal(lines, 1 + d.n_runs);
	assert_non_null(strstr(csv, "\"'=HYPERLINK(\"\"http://x\"\") ,comma\""));
	free(csv);
	csv = slurp("comparison.csv", &len);
	assert_non_null(strstr(csv, "run,seq,speed_mps,fn_vol,r_over_w_test,r_over_w_pred,trim_deg_test,"
	    "trim_deg_pred,u_r_over_w,u_trim_deg,"));
	free(csv);
	report_data_free(&d);
}

/*
 * The numbers of the error summary and of the speed sentence as printed,
 * worked out here from fill()'s definitions rather than by reduce.c: the
 * usable runs 1-6 have R/W_test r = 1.5 V / (1.805 9.81) and R/W_pred
 * 1.1 r, except run 3 (id 102), given r - 0.03, the largest error; u(R/W)
 * = 0.05 / (1.805 9.81) each.  The R/W row is n 6, the mean of e = test -
 * pred, of |e|, sqrt(mean e^2), max |e| and its run, 100 mean |e| / |pred|
 * (%) and sqrt(mean (e / 2u)^2), at the cell's 4, 1 and 2 decimals.
 * u(R/W_pred) from u(V) is 0.001 on runs 1-6 and 0.003 on run 4 (id 103),
 * the largest: the sentence gives it, that run's u(R/W) 0.0028 and
 * hypot(0.0028, 0.003) = 0.0041 (%.2g); runs 2 and 5 straddle take-off,
 * told as '2 runs (run 2 first)'.  Trim and full scale below.
 */
static void
test_tables_by_hand(void **state)
{
	struct report_data d;
	struct util_err err;
	char row[300], *md;
	double se = 0, sa = 0, s2 = 0, srel = 0, su = 0, u, sus = 0, srel_t = 0;
	char *p;
	size_t i, len;

	(void)state;
	fill(&d);
	d.runs[2].r_over_w_pred = d.runs[2].nd.r_over_w - 0.03;
	for (i = 0; i < 6; i++) {
		d.runs[i].u_r_over_w_pred_speed = i == 3 ? 0.003 : 0.001;
		d.runs[i].u_pred_speed_straddles = i == 1 || i == 4;
		d.runs[i].ship_u_r_over_w = 0.5 * d.runs[i].u_r_over_w;
		/*
		 * Runs 1-3: a speed channel of u_B alone, 0.05 on a fit's 10 dof
		 * (N_eff 1: no u_A term); runs 4-6: a drag channel, u_A 0.03 on
		 * N_eff 5, u_B 0.04 on 10 dof, u 0.05.
		 */
		snprintf(d.runs[i].chan[0].quantity, sizeof d.runs[i].chan[0].quantity, "%s",
		    i < 3 ? "speed" : "drag");
		d.runs[i].chan[0].st.u_a = i < 3 ? 0 : 0.03;
		d.runs[i].chan[0].st.n_eff = i < 3 ? 1 : 5;
		d.runs[i].chan[0].st.u_b = i < 3 ? 0.05 : 0.04;
		d.runs[i].chan[0].calib_dof = 10;
		d.runs[i].chan[0].st.u = 0.05;
	}
	d.pred_ship.n = 0;	/* no full-scale curve: the span is the test points' own */
	d.runs[0].nd.c_t = 0.0123;
	d.runs[0].nd.c_f = 0.00456;
	assert_int_equal(report_data_summarise(&d, 0.01), 0);
	for (i = 0; i < 6; i++) {
		double v = 1.0 + 0.6 * (double)(i / 2), r = 1.5 * v / (1.805 * 9.81);
		double pr = i == 2 ? r - 0.03 : 1.1 * r, e = r - pr;
		u = 0.05 / (1.805 * 9.81);
		se += e;
		sa += fabs(e);
		s2 += e * e;
		srel += fabs(e) / fabs(pr);
		su += (e / (2 * u)) * (e / (2 * u));
		/* full scale: test 0.8 r, pred 0.85 r, U = 2 (u / 2); trim: test - pred 0.2 */
		sus += (0.05 * r / u) * (0.05 * r / u);
		srel_t += 0.2 / (2 + v - 0.2);
	}
	util_err_clear(&err);
	if (report_figures_write(&d, tmpdir, NULL, &err) != 0)
		fail_msg("figures: %s", err.msg);
	assert_int_equal(report_docs_write(&d, tmpdir, &err), 0);
	md = slurp("report.md", &len);
	snprintf(row, sizeof row, "| R/W, model scale | 6 | %.4f | %.4f | %.4f | %.4f | run 3 (id 102) "
	    "| %.1f %% | %.2f |", se / 6, sa / 6, sqrt(s2 / 6), 0.03, 100 * srel / 6, sqrt(su / 6));
	print_message("expected %s\n", row);
	assert_non_null(strstr(md, row));
	snprintf(row, sizeof row, "largest at run 4, %.2g against that run's test u(R/W) %.2g, so "
	    "the difference's u there is %.2g", 0.003, u, sqrt(u * u + 0.003 * 0.003));
	print_message("expected %s\n", row);
	assert_non_null(strstr(md, row));
	assert_non_null(strstr(md, "Not computed for 2 runs (run 2 first)"));
	/*
	 * The Runs table shows U = 2u after each value (run 1: u(V) 0.002 m/s,
	 * u(R) 0.05 N, u(trim) 0.05 deg, u(R/W) 0.05 / (1.805 9.81) = 0.00282).
	 */
	assert_non_null(strstr(md, "| 1.0000 ± 0.0040 | 1.5000 ± 0.1000 | 3.000 ± 0.100 | 0.9149 |"));
	assert_non_null(strstr(md, "| 0.0847 ± 0.0056 | 1 |"));
	/*
	 * Welch-Satterthwaite (GUM G.4.1): speed 10 dof, where Student's t
	 * gives P(|t| < 2) = 0.9266 and t(0.975) = 2.228 (any t table; GUM
	 * Table G.2); drag 0.05^4 / (0.03^4 / 4 + 0.04^4 / 10) = 13.6.
	 */
	assert_non_null(strstr(md, " speed 10 (run 1), k = 2 covering 92.7 % (95 % needs "
	    "k = 2.23);"));
	snprintf(row, sizeof row, " drag %.0f (run 4), k = 2 covering",
	    pow(0.05, 4) / (pow(0.03, 4) / 4 + pow(0.04, 4) / 10));
	print_message("expected%s\n", row);
	assert_non_null(strstr(md, row));
	/*
	 * Trim: every error 0.2 deg (the largest a tie, its run not checked)
	 * with U = 2 x 0.05 deg, so 2.00 in units of U; full scale: the RMS of
	 * 0.05 r / U with the runs' own full-scale U = u(R/W).
	 */
	assert_non_null(p = strstr(md, "| trim (deg), model scale | 6 | 0.200 | 0.200 | 0.200 | "
	    "0.200 | run "));
	snprintf(row, sizeof row, ") | %.1f %% | 2.00 |\n", 100 * srel_t / 6);
	print_message("expected %s", row);
	assert_non_null(strstr(p, row));
	assert_true(strstr(p, row) < strchr(p, '\n'));
	snprintf(row, sizeof row, " %% | %.2f |\n", sqrt(sus / 6));
	print_message("expected %s", row);
	assert_non_null(p = strstr(p, "| R/W, full scale (2-D extrapolated) | 6 |"));
	assert_non_null(strstr(p, row));
	assert_true(strstr(p, row) < strchr(p, '\n') + 1);
	/*
	 * The full-scale trim figure's error-bar sentence, with no curve: the
	 * span is from the lowest point's trim - U to the highest's + U, 2.9 to
	 * 4.3 deg (trims 3.0 to 4.2, U 0.1), so U is 7.1 % of it (%.2g).
	 */
	assert_non_null(strstr(md, "at most 0.1 deg (run 1), 7.1 % of the trim span of the data."));
	free(md);
	/*
	 * The CSV files' columns in README's order, each number to 9
	 * significant digits (%.9g): run 1 (id 100), Fn_vol 1 / 1.093 =
	 * 0.914913083 (fill() leaves Fn_L and Re 0; C_T and C_F set here), its
 * relative error (test - pred) / pred = -0.1 / 1.1;
	 * run 2's window is the operator's, run 1's the detection's.
	 */
	{
		const struct report_run *r = &d.runs[0];
		char *csv = slurp("comparison.csv", &len);
		snprintf(row, sizeof row, "\n100,1,1,0.914913083,%.9g,%.9g,3,2.8,%.9g,0.05,%.9g,%.9g,",
		    r->nd.r_over_w, r->r_over_w_pred, r->u_r_over_w, r->nd.r_over_w - r->r_over_w_pred,
		    -0.1 / 1.1);
		print_message("expected %s\n", row + 1);
		assert_non_null(strstr(csv, row));
		free(csv);
		csv = slurp("runs.csv", &len);
		snprintf(row, sizeof row, "\n100,1,ok,1,,1,2,6,auto,2.1,6.1,1,0.002,1.5,0.05,3,0.05,15,"
		    "999.1026,1.1386e-06,0.914913083,0,0,0.0123,0.00456,%.9g,%.9g,1,", r->nd.r_over_w,
		    r->u_r_over_w);
		print_message("expected %s\n", row + 1);
		assert_non_null(strstr(csv, row));
		assert_non_null(strstr(csv, "\n101,2,ok,1,,1,2,6,operator,2.1,6.1,"));
		free(csv);
	}
	report_data_free(&d);
}

/*
 * What report_data_summarise and the test conditions take from which
 * runs (README report), on fill()'s runs (nominal 1.0, 1.0, 1.6, 1.6,
 * 2.2, 2.2 m/s, run 7 left out):
 *  - repeat groups are keyed on the nominal speed, within 0.02 m/s (README's
 *    tolerance): run 2 measured at 1.05 m/s, 0.05 off its nominal 1.0,
 *    stays with run 1, three groups, the first's speed the mean of the
 *    two measured ones, (1.000 + 1.05) / 2 = 1.025 (1e-12: rounding);
 *    run 6 without a nominal speed is grouped on its measured 2.205 m/s,
 *    with run 5 (nominal 2.2);
 *  - a usable run without a prediction (run 4, pred_ok 0; the loader's
 *    calloc leaves its predictions 0, session.c sets them only with one)
 *    is not in the error summary: 5 of the 6 usable runs;
 *  - the sampling rate line is the usable runs': run 7 (left out) at
 *    100 Hz leaves 500 alone; run 3 at 250 Hz makes it a range;
 *  - the scale warning in the document at 0.1 % (README: warns "when the
 *    session records another" lambda; session.c's warning on stderr uses
 *    the same 1e-3 of the vehicle file's): 15.28 (1 + 1.005e-3) warned,
 *    15.28 (1 + 0.995e-3) not.
 */
static void
test_summary_keys_and_conditions(void **state)
{
	struct report_data d;
	struct util_err err;
	char *md;
	size_t len, i;
	int k;

	(void)state;
	fill(&d);
	d.runs[1].speed_mps = 1.05;
	d.runs[5].nominal_speed_mps = NAN;
	d.runs[5].speed_mps = 2.205;
	d.runs[3].pred_ok = 0;
	d.runs[3].r_over_w_pred = d.runs[3].trim_deg_pred = 0;
	assert_int_equal(report_data_summarise(&d, 0.02), 0);
	assert_int_equal(d.n_groups, 3);
	assert_int_equal(d.runs[0].repeat_group, 1);
	assert_int_equal(d.runs[1].repeat_group, 1);
	assert_int_equal(d.runs[4].repeat_group, 3);
	assert_int_equal(d.runs[5].repeat_group, 3);
	assert_int_equal(d.groups[0].r_over_w.n, 2);
	assert_true(fabs(d.groups[0].speed_mps - 1.025) < 1e-12);
	assert_true(fabs(d.groups[2].speed_mps - (2.204 + 2.205) / 2) < 1e-12);
	assert_int_equal(d.err_r_over_w.n, 5);
	assert_int_equal(d.err_trim_deg.n, 5);

	for (k = 0; k < 4; k++) {
		d.runs[6].sample_rate_hz = 100;
		d.runs[2].sample_rate_hz = k == 1 ? 250 : 500;
		for (i = 0; i < 6; i++)
			if (i != 2)
				d.runs[i].sample_rate_hz = 500;
		d.scale_used = 15.28;
		d.scale = k == 2 ? 15.28 * (1 + 1.005e-3) : k == 3 ? 15.28 * (1 + 0.995e-3) : 15.28;
		util_err_clear(&err);
		if (k == 0 && report_figures_write(&d, tmpdir, NULL, &err) != 0)
			fail_msg("figures: %s", err.msg);
		assert_int_equal(report_docs_write(&d, tmpdir, &err), 0);
		md = slurp("report.md", &len);
		if (k == 1)
			assert_non_null(strstr(md, "| sampling rate (Hz) | 250 - 500 (differs between "
			    "runs) |"));
		else
			assert_non_null(strstr(md, "| sampling rate (Hz) | 500 |"));
		if (k == 2)
			assert_non_null(strstr(md, "Warning: the session records lambda = 15.2954, which "
			    "differs from the vehicle file's 15.28"));
		else
			assert_null(strstr(md, "Warning: the session records lambda"));
		free(md);
	}
	report_data_free(&d);
}

/*
 * The R/W axis of a comparison figure reaches below the lowest error bar,
 * not only the lowest point: run 1 at R/W -0.001 with U = 2 x 0.05 = 0.1
 * (a bar longer than 3 % of the span, which the margin below the lowest
 * point alone would cut) needs the axis from below -0.101.  The script is
 * captured through a TANK_GNUPLOT that copies its input to gnuplot.  First
 * fill()'s runs as they are, every R/W and R/W - U above 0: the axis starts
 * at 0 exactly (README report: "the axis starts at 0, or below the lowest
 * point's R/W - U when one is negative").
 */
static void
test_figure_bar_inside(void **state)
{
	struct report_data d;
	struct util_err err;
	char wrap[300], cap[300], *txt, *old, *p;
	double lo;
	FILE *f;
	int pass;

	(void)state;
	fill(&d);
	snprintf(wrap, sizeof wrap, "%s/gpcap.sh", tmpdir);
	snprintf(cap, sizeof cap, "%s/captured.gp", tmpdir);
	assert_non_null(f = fopen(wrap, "w"));
	fprintf(f, "#!/bin/sh\ntee -a '%s' | gnuplot\n", cap);
	fclose(f);
	assert_int_equal(chmod(wrap, 0755), 0);
	for (pass = 0; pass < 2; pass++) {
		if (pass == 1) {
			d.runs[0].nd.r_over_w = -0.001;
			d.runs[0].u_r_over_w = 0.05;
		}
		old = getenv("TANK_GNUPLOT");
		old = old ? strdup(old) : NULL;
		setenv("TANK_GNUPLOT", wrap, 1);
		util_err_clear(&err);
		assert_int_equal(report_figures_write(&d, tmpdir, NULL, &err), 0);
		if (old) {
			setenv("TANK_GNUPLOT", old, 1);
			free(old);
		} else
			unsetenv("TANK_GNUPLOT");
		assert_non_null(txt = util_read_file(cap, NULL, &err));
		/* the first script is resistance.*, model scale */
		assert_non_null(p = strstr(txt, "set yrange ["));
		if (pass == 0) {
			assert_memory_equal(p, "set yrange [0:*]\n", strlen("set yrange [0:*]\n"));
		} else {
			assert_int_equal(sscanf(p, "set yrange [%lf:", &lo), 1);
			print_message("R/W axis from %.6g, lowest bar end %.6g\n", lo, -0.001 - 0.1);
			assert_true(lo < -0.001 - 0.1);
		}
		free(txt);
		unlink(cap);
	}
	unlink(wrap);
	report_data_free(&d);
}

static void
test_gnuplot_failures(void **state)
{
	struct util_err err;
	char warn[100], fake[300], *old;
	FILE *f;
	const char bad[] = "plot undefined_function_xyz(x)\n";

	util_err_clear(&err);
	assert_int_equal(gnuplot_run(tmpdir, bad, strlen(bad), warn, sizeof warn, &err), -1);
	assert_non_null(strstr(err.msg, "exit 1"));
	assert_non_null(strstr(err.msg, "undefined function"));
	/*
	 * An error gnuplot reports with the command echoed above a caret line
	 * (here its second line): the message is the one below the caret, not
	 * the echo (gnuplot 5.4: "gnuplot> plot ...", "^", "line 0: ...").
	 */
	{
		const char bad2[] = "set xrange [0:1]\nplot sin(x) with nosuchstyle\n";
		util_err_clear(&err);
		assert_int_equal(gnuplot_run(tmpdir, bad2, strlen(bad2), warn, sizeof warn, &err), -1);
		assert_non_null(strstr(err.msg, "unrecognized plot type"));
	}
	/* A gnuplot that is not there. */
	old = getenv("TANK_GNUPLOT");
	setenv("TANK_GNUPLOT", "/nonexistent/gnuplot", 1);
	assert_int_equal(gnuplot_run(tmpdir, bad, strlen(bad), warn, sizeof warn, &err), -1);
	assert_non_null(strstr(err.msg, "cannot run"));
	/* One that dies at once, before reading its script: no SIGPIPE kills us. */
	snprintf(fake, sizeof fake, "%s/fakegp", tmpdir);
	f = fopen(fake, "w");
	assert_non_null(f);
	fputs("#!/bin/sh\necho 'fake failure' >&2\nexit 3\n", f);
	fclose(f);
	chmod(fake, 0755);
	setenv("TANK_GNUPLOT", fake, 1);
	{
		size_t big = 4 << 20;
		char *s = malloc(big);
		assert_non_null(s);
		memset(s, '#', big);
		assert_int_equal(gnuplot_run(tmpdir, s, big, warn, sizeof warn, &err), -1);
		assert_non_null(strstr(err.msg, "exit 3"));
		/*
		 * One that exits 0 without reading its script drew nothing of
		 * it; one killed by a signal has no exit status to trust (its
		 * WEXITSTATUS reads 0).  Both fail, saying which.
		 */
		f = fopen(fake, "w");
		assert_non_null(f);
		fputs("#!/bin/sh\nexit 0\n", f);
		fclose(f);
		util_err_clear(&err);
		assert_int_equal(gnuplot_run(tmpdir, s, big, warn, sizeof warn, &err), -1);
		assert_non_null(strstr(err.msg, "exited before reading its whole script"));
		f = fopen(fake, "w");
		assert_non_null(f);
		fputs("#!/bin/sh\ncat > /dev/null\nkill -KILL $$\n", f);
		fclose(f);
		util_err_clear(&err);
		assert_int_equal(gnuplot_run(tmpdir, bad, strlen(bad), warn, sizeof warn, &err), -1);
		assert_non_null(strstr(err.msg, "killed by signal 9"));
		free(s);
	}
	/* What a gnuplot that succeeds says on stderr is passed back, its first line. */
	f = fopen(fake, "w");
	assert_non_null(f);
	fputs("#!/bin/sh\ncat > /dev/null\necho 'Warning: a warning' >&2\necho more >&2\n", f);
	fclose(f);
	util_err_clear(&err);
	assert_int_equal(gnuplot_run(tmpdir, bad, strlen(bad), warn, sizeof warn, &err), 0);
	assert_string_equal(warn, "Warning: a warning");
	/* A directory it cannot enter: the child exits 126 before exec, said as such. */
	{
		char gone[200];
		snprintf(gone, sizeof gone, "%s/no-such-dir", tmpdir);
		util_err_clear(&err);
		assert_int_equal(gnuplot_run(gone, bad, strlen(bad), warn, sizeof warn, &err), -1);
		assert_non_null(strstr(err.msg, "cannot run"));
		assert_non_null(strstr(err.msg, "(exit 126)"));
	}
	if (old)
		setenv("TANK_GNUPLOT", old, 1);
	else
		unsetenv("TANK_GNUPLOT");
	unlink(fake);
}

/*
 * A new database NAME in tmpdir holding one session with one open run
 * (1 m/s nominal, 500 Hz, the sim source): its id.  The caller closes *db.
 */
static int64_t
db_one_run(struct db **db, const char *name)
{
	char path[256];
	struct util_err err;
	struct db_session s;
	struct db_run r;
	int64_t sid, rid;

	snprintf(path, sizeof path, "%s/%s", tmpdir, name);
	assert_int_equal(db_open(path, DB_OPEN_CREATE, 0, db, &err), 0);
	memset(&s, 0, sizeof s);
	s.water_temperature_c = NAN;
	s.scale = NAN;
	assert_int_equal(db_session_create(*db, &s, &sid, &err), 0);
	memset(&r, 0, sizeof r);
	r.session_id = sid;
	r.nominal_speed_mps = 1.0;
	r.measured_speed_mps = NAN;
	r.wait_s = NAN;
	r.scan_period_ns = 2000000;
	snprintf(r.source, sizeof r.source, "sim");
	assert_int_equal(db_run_open(*db, &r, &rid, NULL, &err), 0);
	return rid;
}

static void
test_db_windows_results(void **state)
{
	struct db *db;
	struct util_err err;
	struct db_window w;
	struct db_run_result rr, back;
	struct db_chan_stats cs[2], *list;
	size_t n;
	int64_t rid;

	rid = db_one_run(&db, "t.db");

	assert_int_equal(db_window_get(db, rid, &w, &err), 1);
	assert_int_equal(db_window_set_auto(db, rid, 2.0, 6.0, &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_true(w.t1_s == 2.0 && w.t2_s == 6.0 && strcmp(w.source, "auto") == 0);
	/* The operator's window is kept over a later detection, the detection kept beside it. */
	assert_int_equal(db_window_set_operator(db, rid, 2.5, 5.5, &err), 0);
	assert_int_equal(db_window_set_auto(db, rid, 2.2, 6.2, &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_true(w.t1_s == 2.5 && w.t2_s == 5.5 && strcmp(w.source, "operator") == 0);
	assert_true(w.auto_t1_s == 2.2 && w.auto_t2_s == 6.2);
	assert_int_equal(db_window_set_operator(db, rid, 5.0, 4.0, &err), -1);
	assert_int_equal(db_window_clear_operator(db, rid, &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_true(w.t1_s == 2.2 && strcmp(w.source, "auto") == 0);

	memset(&rr, 0, sizeof rr);
	rr.run_id = rid;
	rr.speed_mps = 1.0;
	rr.c_t = NAN;
	rr.r_over_w = 0.1;
	rr.repeat_group = 2;
	assert_int_equal(db_run_result_put(db, &rr, &err), 0);
	rr.r_over_w = 0.2;	/* replaced, not added */
	assert_int_equal(db_run_result_put(db, &rr, &err), 0);
	assert_int_equal(db_run_result_get(db, rid, &back, &err), 0);
	assert_true(back.r_over_w == 0.2 && isnan(back.c_t) && back.repeat_group == 2);
	memset(cs, 0, sizeof cs);
	cs[0].channel_idx = 0;
	cs[0].mean = 1;
	cs[0].steadiness = NAN;
	cs[1].channel_idx = 1;
	cs[1].mean = 2;
	assert_int_equal(db_chan_stats_replace(db, rid, cs, 2, &err), 0);
	assert_int_equal(db_chan_stats_replace(db, rid, cs, 2, &err), 0);
	assert_int_equal(db_chan_stats_list(db, rid, &list, &n, &err), 0);
	assert_int_equal(n, 2);
	assert_true(list[1].mean == 2 && isnan(list[0].steadiness));
	free(list);
	assert_int_equal(db_run_result_delete(db, rid, &err), 0);
	assert_int_equal(db_run_result_get(db, rid, &back, &err), 1);
	db_close(db);
}

/* t a time util_utc_iso wrote within an hour of now (the stamp put when none is given) */
static int
stamped_now(const char *t)
{
	double at = util_utc_parse(t);

	return strlen(t) == 24 && t[10] == 'T' && t[23] == 'Z' && fabs(at - util_now_s()) < 3600;
}

/*
 * The time a stored window, run result and comparison carry: the one
 * given (a restore, a pipeline's own clock) kept to the letter, else now
 * (db_reduce.h: "" on put, or a NULL or empty set_utc).
 */
static void
test_db_stamps(void **state)
{
	static const char given[] = "2026-01-02T03:04:05.678Z";
	struct db *db;
	struct util_err err;
	struct db_window w;
	struct db_run_result rr, back;
	struct db_comparison c, cback;
	int64_t rid;

	rid = db_one_run(&db, "stamps.db");

	assert_int_equal(db_window_set_operator_at(db, rid, 1.0, 2.0, given, &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_string_equal(w.set_utc, given);
	assert_int_equal(db_window_set_operator_at(db, rid, 1.0, 2.0, NULL, &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_true(stamped_now(w.set_utc));
	assert_int_equal(db_window_set_operator_at(db, rid, 1.0, 2.0, given, &err), 0);
	assert_int_equal(db_window_set_operator_at(db, rid, 1.0, 2.0, "", &err), 0);
	assert_int_equal(db_window_get(db, rid, &w, &err), 0);
	assert_true(stamped_now(w.set_utc));

	memset(&rr, 0, sizeof rr);
	rr.run_id = rid;
	rr.speed_mps = 1.0;
	snprintf(rr.reduced_utc, sizeof rr.reduced_utc, "%s", given);
	assert_int_equal(db_run_result_put(db, &rr, &err), 0);
	assert_int_equal(db_run_result_get(db, rid, &back, &err), 0);
	assert_string_equal(back.reduced_utc, given);
	rr.reduced_utc[0] = '\0';
	assert_int_equal(db_run_result_put(db, &rr, &err), 0);
	assert_int_equal(db_run_result_get(db, rid, &back, &err), 0);
	assert_true(stamped_now(back.reduced_utc));

	memset(&c, 0, sizeof c);
	c.run_id = rid;
	c.r_over_w_pred = 0.1;
	snprintf(c.compared_utc, sizeof c.compared_utc, "%s", given);
	assert_int_equal(db_comparison_put(db, &c, &err), 0);
	assert_int_equal(db_comparison_get(db, rid, &cback, &err), 0);
	assert_string_equal(cback.compared_utc, given);
	c.compared_utc[0] = '\0';
	assert_int_equal(db_comparison_put(db, &c, &err), 0);
	assert_int_equal(db_comparison_get(db, rid, &cback, &err), 0);
	assert_true(stamped_now(cback.compared_utc));
	db_close(db);
}

static int
setup(void **state)
{
	snprintf(tmpdir, sizeof tmpdir, "/tmp/test_report_docs.XXXXXX");
	if (mkdtemp(tmpdir) == NULL)
		return -1;
	snprintf(marker, sizeof marker, "%s.pwned", tmpdir);
	return 0;
}

static int
teardown(void **state)
{
	char cmd[300];

	/* Our own mkdtemp directory, no user text. */
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_writers_and_hostile_text),
		cmocka_unit_test(test_gnuplot_failures),
		cmocka_unit_test(test_tables_by_hand),
		cmocka_unit_test(test_summary_keys_and_conditions),
		cmocka_unit_test(test_figure_bar_inside),
		cmocka_unit_test(test_db_windows_results),
		cmocka_unit_test(test_db_stamps),
	};
	return cmocka_run_group_tests(tests, setup, teardown);
}
