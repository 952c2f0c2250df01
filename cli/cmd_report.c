/*
 * cmd_report.c - `tank reduce`, `tank window` and `tank report`: the third
 * job, turning a session of raw runs into published numbers and setting
 * them beside the prediction.
 *
 * All three work on a database file (--db, $TANK_DB, the configured
 * default) without a running daemon, and all three go through
 * report_session_build(), so what `reduce` stores, what `report` prints
 * and what it plots are one computation.  Progress goes to stderr, results
 * to stdout (reduce) or the output directory (report).
 *
 * The vehicle the runs are compared with: --vehicle FILE, else the vehicle
 * stored with the session, else the default vehicle file found as
 * `tank predict` finds it (see default_vehicle).
 */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "common/util.h"
#include "db/db.h"
#include "db/db_reduce.h"
#include "report/report.h"
#include "report/session.h"

static const char *progname = "tank";

static void
show_progress(const char *what)
{
	fprintf(stderr, "%s: %s\n", progname, what);
}

static int
print_err(const char *cmd, const struct util_err *e)
{
	char buf[UTIL_ERR_STR_LEN];

	fprintf(stderr, "tank %s: %s\n", cmd, util_err_str(e, buf, sizeof buf));
	return 1;
}

static int
parse_id(const char *cmd, const char *opt, const char *s, int64_t *out)
{
	long v;

	if (util_parse_long(s, &v) != 0 || v < 1) {
		fprintf(stderr, "tank %s: %s: expected a positive integer, got '%s'\n", cmd, opt, s);
		return -1;
	}
	*out = v;
	return 0;
}

/* The default vehicle file, found as `tank predict` finds it (cli.h); NULL when none is readable. */
static const char *
default_vehicle(void)
{
	static char buf[PATH_MAX];

	return cli_default_vehicle(buf, sizeof buf) == 0 ? buf : NULL;
}

/* --vehicle, else the session's, else the default file. */
static const char *
session_vehicle(struct db *db, int64_t sid, const char *opt)
{
	char *text = NULL;

	if (opt != NULL)
		return opt;
	if (db_session_vehicle(db, sid, &text, NULL) == 0 && text != NULL) {
		free(text);
		return NULL;
	}
	return default_vehicle();
}

static int
pick_session(const char *cmd, struct db *db, int64_t *sid)
{
	struct util_err e;

	util_err_clear(&e);
	if (*sid > 0)
		return 0;
	if (db_session_last(db, sid, &e) != 0)
		return print_err(cmd, &e);
	if (*sid == 0) {
		fprintf(stderr, "tank %s: %s: the database holds no session\n", cmd, db_path(db));
		return 1;
	}
	return 0;
}

/*
 * A session without a usable run: the error names each run and why it was
 * left out, since --quiet drops the progress lines that said it, and "none
 * with a steady window" alone hid a missing calibration or an aborted run.
 */
static void
print_no_usable(const char *cmd, const struct report_data *d, const char *tail)
{
	size_t i;

	/* an empty session (one just started) was said to hold zero records */
	if (d->n_runs == 0 && d->n_zero == 0) {
		fprintf(stderr, "tank %s: session %ld has no usable runs (it holds no runs nor zero "
		    "records)%s\n", cmd, d->session_id, tail);
		return;
	}
	if (d->n_runs == 0) {
		fprintf(stderr, "tank %s: session %ld has no usable runs (it holds only %zu zero "
		    "record%s)%s\n", cmd, d->session_id, d->n_zero,
		    util_plural_s((long long)d->n_zero), tail);
		return;
	}
	fprintf(stderr, "tank %s: session %ld has no usable runs (%zu run%s, each left out for the "
	    "reason below)%s\n", cmd, d->session_id, d->n_runs,
	    util_plural_s((long long)d->n_runs), tail);
	for (i = 0; i < d->n_runs; i++)
		fprintf(stderr, "tank %s:   run %d (id %ld): %s\n", cmd, d->runs[i].seq,
		    d->runs[i].run_id, d->runs[i].why[0] ? d->runs[i].why : "no reason recorded");
}

static void
print_runs(FILE *f, const struct report_data *d)
{
	size_t i;

	fprintf(f, "session %ld: %zu run%s, %zu usable\n", d->session_id, d->n_runs,
	    util_plural_s((long long)d->n_runs), report_usable_runs(d));
	fprintf(f, "%4s %6s %-8s %15s %9s %8s %8s %8s %8s %8s %8s\n", "run", "id", "window",
	    "t1-t2 (s)", "V (m/s)", "U", "drag (N)", "U", "trim", "R/W", "U");
	for (i = 0; i < d->n_runs; i++) {
		const struct report_run *r = &d->runs[i];
		if (!r->usable) {
			fprintf(f, "%4d %6ld left out: %s\n", r->seq, r->run_id, r->why);
			continue;
		}
		fprintf(f, "%4d %6ld %-8s %7.3f-%-7.3f %9.4f %8.4f %8.4f %8.4f %8.3f %8.4f %8.4f\n",
		    r->seq, r->run_id, r->window_operator ? "operator" : "auto", r->t1_s, r->t2_s,
		    r->speed_mps, 2 * r->u_speed_mps, r->drag_n, 2 * r->u_drag_n, r->trim_deg,
		    r->nd.r_over_w, 2 * r->u_r_over_w);
	}
}

static const char reduce_usage[] =
    "usage: tank reduce [--session N] [--db FILE] [--vehicle FILE] [--quiet]\n"
    "  Detect each run's steady window (an operator's window from `tank window` is\n"
    "  kept), compute per-channel mean, sd, steadiness, N_eff and U = 2u, the water\n"
    "  from the measured temperature, Fn_vol, Fn_L, Re, C_T, C_F and R/W, group\n"
    "  repeat runs, and store it all.  Without --session: every session; one that\n"
    "  cannot be reduced is named and the others are still reduced (exit 1).\n";

int
cmd_reduce(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "session", required_argument, NULL, 's' },
		{ "db", required_argument, NULL, 'd' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "quiet", no_argument, NULL, 'q' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	struct db *db = NULL;
	const char *dbopt = NULL, *veh = NULL;
	int64_t sid = 0, *sids = NULL, *failed = NULL, *unusable = NULL;
	size_t nsid = 0, k, n_failed = 0, n_unusable = 0;
	int ch, quiet = 0, rc = 1;

	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	progname = "tank reduce";
	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 's':
			if (parse_id("reduce", "--session", optarg, &sid) != 0)
				return 2;
			break;
		case 'd': dbopt = optarg; break;
		case 'v': veh = optarg; break;
		case 'q': quiet = 1; break;
		case 'h': fputs(reduce_usage, stdout); return 0;
		default: fputs(reduce_usage, stderr); return 2;
		}
	}
	if (optind != argc) {
		fprintf(stderr, "tank reduce: unexpected argument '%s'\n", argv[optind]);
		fputs(reduce_usage, stderr);
		return 2;
	}
	if (db_open(cli_db_path(dbopt), 0, 0, &db, &e) != 0)
		return print_err("reduce", &e);
	/* One session, or every session of the file, oldest first. */
	if (sid > 0) {
		if ((sids = malloc(sizeof *sids)) == NULL)
			goto out;
		sids[0] = sid;
		nsid = 1;
	} else {
		struct db_session *ss = NULL;
		size_t i;
		if (db_session_list(db, &ss, &nsid, &e) != 0) {
			print_err("reduce", &e);
			goto out;
		}
		if (nsid == 0) {
			fprintf(stderr, "tank reduce: %s: the database holds no session\n", db_path(db));
			free(ss);
			goto out;
		}
		if ((sids = malloc(nsid * sizeof *sids)) == NULL) {
			free(ss);
			goto out;
		}
		for (i = 0; i < nsid; i++)
			sids[i] = ss[i].id;
		free(ss);
	}
	/*
	 * Each session is built and stored on its own (report_session_build
	 * writes nothing of a session it fails), so one that cannot be reduced
	 * (water outside the tables, a broken vehicle) does not keep the
	 * sessions after it from being reduced: it is named, and the exit
	 * status says so at the end.
	 */
	if ((failed = calloc(nsid, sizeof *failed)) == NULL ||
	    (unusable = calloc(nsid, sizeof *unusable)) == NULL) {
		fprintf(stderr, "tank reduce: out of memory\n");
		goto out;
	}
	rc = 0;
	for (k = 0; k < nsid; k++) {
		report_opts_default(&o);
		o.vehicle_path = session_vehicle(db, sids[k], veh);
		o.store = 1;
		o.want_prediction = 1;
		o.curve_points = 0;
		o.progress = quiet ? NULL : show_progress;
		report_data_free(&d);
		util_err_clear(&e);
		if (report_session_build(db, sids[k], &o, &d, &e) != 0) {
			char buf[UTIL_ERR_STR_LEN];
			fprintf(stderr, "tank reduce: session %lld not reduced: %s\n", (long long)sids[k],
			    util_err_str(&e, buf, sizeof buf));
			failed[n_failed++] = sids[k];
			rc = 1;
			continue;
		}
		print_runs(stdout, &d);
		if (!quiet && isnan(d.model_mass_kg))
			fprintf(stderr, "tank reduce: no vehicle (%s): Fn, R/W, C_T and the comparison "
			    "need the model's mass and size; give --vehicle FILE\n",
			    d.vehicle_label ? d.vehicle_label : "none");
		/* A session without a usable run is an error, after every session is done. */
		if (report_usable_runs(&d) == 0) {
			print_no_usable("reduce", &d, "");
			unusable[n_unusable++] = sids[k];
			rc = 1;
		}
	}
	if (n_failed > 0) {
		fprintf(stderr, "tank reduce: %zu of %zu session%s could not be reduced:", n_failed, nsid,
		    util_plural_s((long long)nsid));
		for (k = 0; k < n_failed; k++)
			fprintf(stderr, "%s %lld", k ? "," : "", (long long)failed[k]);
		fprintf(stderr, "\n");
	}
	/*
	 * The other cause of exit 1, listed as the first is: a session with no
	 * usable run was said only where it came among the sessions' tables.
	 */
	if (n_unusable > 0) {
		fprintf(stderr, "tank reduce: %zu of %zu session%s %s no usable run:", n_unusable, nsid,
		    util_plural_s((long long)nsid), n_unusable == 1 ? "has" : "have");
		for (k = 0; k < n_unusable; k++)
			fprintf(stderr, "%s %lld", k ? "," : "", (long long)unusable[k]);
		fprintf(stderr, "\n");
	}
out:
	free(failed);
	free(unusable);
	free(sids);
	report_data_free(&d);
	db_close(db);
	return rc;
}

/*
 * Put run rid's window back as db_window_get found it before `tank window`
 * changed it (had 0: that row; 1: no row) and, with o, reduce the session
 * again into d so that the stored results are that window's: a refused
 * window must leave the windows row and the results as they were, never a
 * window no stored result was made on, nor a run's results removed.  The
 * restored row's set_utc is now.  Says what it did on stderr.
 */
static void
window_restore(struct db *db, int64_t rid, int had, const struct db_window *old,
    const struct report_opts *o, struct report_data *d)
{
	struct util_err e;
	int64_t sid = 0;
	struct db_run run;

	util_err_clear(&e);
	if ((had == 0 && strcmp(old->source, "operator") == 0 ?
	    db_window_set_operator(db, rid, old->t1_s, old->t2_s, &e) :
	    db_window_clear_operator(db, rid, &e)) != 0) {
		print_err("window", &e);
		return;
	}
	if (o != NULL) {
		if (db_run_get(db, rid, &run, &e) == 0)
			sid = run.session_id;
		report_data_free(d);
		if (sid == 0 || report_session_build(db, sid, o, d, &e) != 0) {
			print_err("window", &e);
			fprintf(stderr, "tank window: run %lld: the window is as it was, but the "
			    "session could not be reduced on it again\n", (long long)rid);
			return;
		}
	}
	fprintf(stderr, "tank window: run %lld: the window and the stored results are as they "
	    "were\n", (long long)rid);
}

static const char window_usage[] =
    "usage: tank window --run N --from T1 --to T2 [--db FILE] [--vehicle FILE]\n"
    "       tank window --run N --clear [--db FILE]\n"
    "  Set run N's steady window by hand (seconds from the start of the run); the\n"
    "  operator's window is kept over later detections and shown in reports.  The\n"
    "  run's session is reduced again.  --clear returns to the detected window.\n";

int
cmd_window(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "run", required_argument, NULL, 'r' },
		{ "from", required_argument, NULL, 'f' },
		{ "to", required_argument, NULL, 't' },
		{ "clear", no_argument, NULL, 'c' },
		{ "db", required_argument, NULL, 'd' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	struct db *db = NULL;
	struct db_run run;
	struct db_window w, old;
	const char *dbopt = NULL, *veh = NULL;
	int64_t rid = 0;
	double t1 = NAN, t2 = NAN, dur;
	int ch, clear = 0, rc = 1, had;
	size_t i;

	memset(&d, 0, sizeof d);
	memset(&old, 0, sizeof old);
	util_err_clear(&e);
	progname = "tank window";
	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'r':
			if (parse_id("window", "--run", optarg, &rid) != 0)
				return 2;
			break;
		case 'f':
		case 't':
			if (util_parse_double(optarg, ch == 'f' ? &t1 : &t2) != 0) {
				fprintf(stderr, "tank window: --%s: expected seconds, got '%s'\n",
				    ch == 'f' ? "from" : "to", optarg);
				return 2;
			}
			break;
		case 'c': clear = 1; break;
		case 'd': dbopt = optarg; break;
		case 'v': veh = optarg; break;
		case 'h': fputs(window_usage, stdout); return 0;
		default: fputs(window_usage, stderr); return 2;
		}
	}
	if (optind != argc || rid == 0 || (!clear && (isnan(t1) || isnan(t2))) ||
	    (clear && (!isnan(t1) || !isnan(t2)))) {
		fprintf(stderr, "tank window: needs --run and either --from and --to, or --clear\n");
		fputs(window_usage, stderr);
		return 2;
	}
	if (!clear && !(t1 >= 0 && t2 > t1)) {
		fprintf(stderr, "tank window: --from %g --to %g: need 0 <= T1 < T2\n", t1, t2);
		return 2;
	}
	if (db_open(cli_db_path(dbopt), 0, 0, &db, &e) != 0)
		return print_err("window", &e);
	if (db_run_get(db, rid, &run, &e) != 0) {
		print_err("window", &e);
		goto out;
	}
	if (strcmp(run.kind, "zero") == 0) {
		fprintf(stderr, "tank window: run %lld is a zero record, not a run\n", (long long)rid);
		goto out;
	}
	dur = (double)run.scan_count * (double)run.scan_period_ns * 1e-9;
	if (!clear && t2 > dur + 1e-9) {
		fprintf(stderr, "tank window: run %lld lasts %.3f s; --to %g is beyond its end\n",
		    (long long)rid, dur, t2);
		goto out;
	}
	/* The window in force before, to put back if the session cannot be reduced. */
	if ((had = db_window_get(db, rid, &old, &e)) < 0) {
		print_err("window", &e);
		goto out;
	}
	if ((clear ? db_window_clear_operator(db, rid, &e) :
	    db_window_set_operator(db, rid, t1, t2, &e)) != 0) {
		print_err("window", &e);
		goto out;
	}
	report_opts_default(&o);
	o.vehicle_path = session_vehicle(db, run.session_id, veh);
	o.store = 1;
	o.curve_points = 0;
	o.progress = NULL;
	if (report_session_build(db, run.session_id, &o, &d, &e) != 0) {
		/* A failed build stores nothing: the stored results are the old window's. */
		print_err("window", &e);
		window_restore(db, rid, had, &old, NULL, NULL);
		goto out;
	}
	/* A refused window is not printed as the one in force: it is put back first. */
	for (i = 0; i < d.n_runs; i++) {
		const struct report_run *r = &d.runs[i];
		if (r->run_id == (long)rid && !r->usable) {
			fprintf(stderr, "tank window: run %lld is not usable with this window: %s\n",
			    (long long)rid, r->why);
			/* Refused: the run's results on the window before come back. */
			window_restore(db, rid, had, &old, &o, &d);
			goto out;
		}
	}
	if (db_window_get(db, rid, &w, &e) < 0) {
		print_err("window", &e);
		goto out;
	}
	printf("run %lld: window %.3f-%.3f s (%s", (long long)rid, w.t1_s, w.t2_s, w.source);
	if (isfinite(w.auto_t1_s))
		printf("; detected %.3f-%.3f s", w.auto_t1_s, w.auto_t2_s);
	printf(")\n");
	for (i = 0; i < d.n_runs; i++) {
		const struct report_run *r = &d.runs[i];
		if (r->run_id == (long)rid)
			printf("run %lld: V %.4f m/s, drag %.4f N, trim %.3f deg, R/W %.4f +- %.4f (U)\n",
			    (long long)rid, r->speed_mps, r->drag_n, r->trim_deg, r->nd.r_over_w,
			    2 * r->u_r_over_w);
	}
	rc = 0;
out:
	report_data_free(&d);
	db_close(db);
	return rc;
}

/* mkdir -p: the output directory and its parents. */
static int
make_dirs(const char *path, struct util_err *e)
{
	char buf[4096];
	size_t i, n = strlen(path);
	struct stat st;

	if (n == 0 || n >= sizeof buf)
		return util_err_set(e, path, 0, "--out", "bad directory name");
	memcpy(buf, path, n + 1);
	for (i = 1; i <= n; i++) {
		if (buf[i] != '/' && buf[i] != '\0')
			continue;
		buf[i] = '\0';
		if (mkdir(buf, 0777) != 0 && errno != EEXIST)
			return util_err_set(e, buf, 0, "--out", "cannot create: %s", strerror(errno));
		buf[i] = i < n ? '/' : '\0';
	}
	if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
		return util_err_set(e, path, 0, "--out", "not a directory");
	return 0;
}

static void
free_names(char **v)
{
	size_t i;

	for (i = 0; v && v[i]; i++)
		free(v[i]);
	free(v);
}

/*
 * A copy of s after the *n names of the NULL-terminated list *v; -1 when
 * out of memory, *v then still a list free_names frees.
 */
static int
names_add(char ***v, size_t *n, const char *s)
{
	char **nv;

	if ((nv = realloc(*v, (*n + 2) * sizeof *nv)) == NULL)
		return -1;
	*v = nv;
	if ((nv[*n] = strdup(s)) == NULL)
		return -1;
	nv[++*n] = NULL;
	return 0;
}

/* Every entry of directory path but . and .., as a NULL-terminated list (free with free_names). */
static char **
list_names(const char *path, struct util_err *e)
{
	DIR *dp = opendir(path);
	struct dirent *de;
	char **v = NULL;
	size_t n = 0;

	if (dp == NULL) {
		util_err_set(e, path, 0, NULL, "cannot read: %s", strerror(errno));
		return NULL;
	}
	if ((v = calloc(1, sizeof *v)) == NULL)
		goto oom;
	while ((de = readdir(dp)) != NULL) {
		if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0)
			continue;
		if (names_add(&v, &n, de->d_name) != 0)
			goto oom;
	}
	closedir(dp);
	return v;
oom:
	closedir(dp);
	free_names(v);
	util_err_set(e, path, 0, NULL, "out of memory");
	return NULL;
}

/* a/b into dst; -1 when it does not fit. */
static int
path_join(char *dst, size_t len, const char *a, const char *b)
{
	int n = snprintf(dst, len, "%s/%s", a, b);

	return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* Remove the staging directory and what was written into it (only our own files are there). */
static void
stage_remove(const char *tmp)
{
	struct util_err e;
	char **v = list_names(tmp, &e), path[PATH_MAX];
	size_t i;

	for (i = 0; v && v[i]; i++) {
		if (path_join(path, sizeof path, tmp, v[i]) == 0)
			unlink(path);
	}
	free_names(v);
	rmdir(tmp);
}

/* A time history's name, run_NNN.png, as report_figures_write writes it. */
static int
is_history_name(const char *s)
{
	size_t n = strlen(s), i;

	if (n < 9 || strncmp(s, "run_", 4) != 0 || strcmp(s + n - 4, ".png") != 0)
		return 0;
	for (i = 4; i < n - 4; i++)
		if (s[i] < '0' || s[i] > '9')
			return 0;
	return 1;
}

/*
 * The time histories an earlier report in dir names (its report.md links
 * each run_NNN.png it wrote), as a NULL-terminated list; an empty list
 * when dir holds no report.md.  Only these may be removed as stale: a
 * run_NNN.png that no report of ours named is the user's, whatever its name.
 */
static char **
old_history_names(const char *dir, struct util_err *e)
{
	char path[PATH_MAX], **v = NULL, *text = NULL;
	const char *p;
	size_t n = 0, k;
	struct util_err e2;

	if ((v = calloc(1, sizeof *v)) == NULL)
		goto oom;
	if (path_join(path, sizeof path, dir, "report.md") != 0)
		return v;
	util_err_clear(&e2);
	if ((text = util_read_file(path, NULL, &e2)) == NULL)
		return v;	/* no earlier report: nothing of ours to remove */
	for (p = text; (p = strstr(p, "run_")) != NULL; p += 4) {
		char name[64];
		for (k = 4; p[k] >= '0' && p[k] <= '9' && k < 40; k++)
			;
		if (strncmp(p + k, ".png", 4) != 0)
			continue;
		snprintf(name, sizeof name, "%.*s", (int)(k + 4), p);
		if (!is_history_name(name))
			continue;
		for (k = 0; k < n && strcmp(v[k], name) != 0; k++)
			;
		if (k < n)
			continue;
		if (names_add(&v, &n, name) != 0)
			goto oom;
	}
	free(text);
	return v;
oom:
	free(text);
	free_names(v);
	util_err_set(e, dir, 0, "--out", "out of memory");
	return NULL;
}

/*
 * Move the finished report from tmp into dir.  A new dir (in_dir 0) is the
 * renamed tmp (one step).  Into an existing dir (tmp inside it) each file
 * is renamed over its old version, the documents last, so they never name
 * a figure that is not there yet; a run_NNN.png that the earlier report
 * there named and this one did not write (a session with fewer runs now)
 * is removed and said, and nothing else in dir is touched.
 */
static int
stage_commit(const char *tmp, const char *dir, int in_dir, int quiet, struct util_err *e)
{
	char **v = NULL, **old = NULL, src[PATH_MAX], dst[PATH_MAX];
	size_t i, j;
	int pass, rc = -1;

	if (!in_dir) {
		if (rename(tmp, dir) != 0)
			return util_err_set(e, dir, 0, "--out", "cannot move %s into place: %s", tmp,
			    strerror(errno));
		return 0;
	}
	/* Read before this report's report.md replaces the earlier one. */
	if ((v = list_names(tmp, e)) == NULL || (old = old_history_names(dir, e)) == NULL)
		goto out;
	for (pass = 0; pass < 2; pass++) {	/* figures and CSV files, then report.md and .html */
		for (i = 0; v[i]; i++) {
			if ((strncmp(v[i], "report.", 7) == 0) != (pass == 1))
				continue;
			if (path_join(src, sizeof src, tmp, v[i]) != 0 ||
			    path_join(dst, sizeof dst, dir, v[i]) != 0) {
				util_err_set(e, dir, 0, "--out", "path too long");
				goto out;
			}
			if (rename(src, dst) != 0) {
				util_err_set(e, dst, 0, "--out", "cannot move into place: %s",
				    strerror(errno));
				goto out;
			}
		}
	}
	for (i = 0; old[i]; i++) {
		for (j = 0; v[j] && strcmp(v[j], old[i]) != 0; j++)
			;
		if (v[j] != NULL)
			continue;
		if (path_join(dst, sizeof dst, dir, old[i]) == 0 && unlink(dst) == 0 && !quiet)
			fprintf(stderr, "tank report: removed %s, an earlier report's time history "
			    "of a run this session no longer has\n", dst);
	}
	if (rmdir(tmp) != 0) {
		util_err_set(e, tmp, 0, "--out", "cannot remove: %s", strerror(errno));
		goto out;
	}
	rc = 0;
out:
	free_names(v);
	free_names(old);
	return rc;
}

/*
 * The staging directory, on dir's own file system so that rename moves
 * it: inside dir when dir exists (DIR/.report.tmp-XXXXXX; *in_dir 1; dir
 * may be a symbolic link or a mount point on another file system), else
 * beside it (.NAME.tmp-XXXXXX, its parent created as needed), with the
 * permissions mkdir would give dir.
 */
static int
stage_create(const char *dir, char *tmp, size_t len, int *in_dir, struct util_err *e)
{
	char buf[PATH_MAX], *slash;
	size_t n = strlen(dir);
	struct stat st;
	mode_t mask;

	*in_dir = 0;
	while (n > 1 && dir[n - 1] == '/')
		n--;
	if (n == 0 || n >= sizeof buf || (n == 1 && dir[0] == '/'))
		return util_err_set(e, dir, 0, "--out", "bad directory name");
	memcpy(buf, dir, n);
	buf[n] = '\0';
	if (stat(buf, &st) == 0) {
		if (!S_ISDIR(st.st_mode))
			return util_err_set(e, dir, 0, "--out", "not a directory");
		if (snprintf(tmp, len, "%s/.report.tmp-XXXXXX", buf) >= (int)len)
			return util_err_set(e, dir, 0, "--out", "bad directory name");
		*in_dir = 1;
	} else if (errno != ENOENT) {
		return util_err_set(e, dir, 0, "--out", "%s", strerror(errno));
	} else if ((slash = strrchr(buf, '/')) != NULL) {
		*slash = '\0';
		if (buf[0] != '\0' && make_dirs(buf, e) != 0)
			return -1;
		if (snprintf(tmp, len, "%s/.%s.tmp-XXXXXX", buf, slash + 1) >= (int)len)
			return util_err_set(e, dir, 0, "--out", "bad directory name");
	} else if (snprintf(tmp, len, ".%s.tmp-XXXXXX", buf) >= (int)len)
		return util_err_set(e, dir, 0, "--out", "bad directory name");
	if (mkdtemp(tmp) == NULL)
		return util_err_set(e, tmp, 0, "--out", "cannot create: %s", strerror(errno));
	mask = umask(0);
	umask(mask);
	chmod(tmp, 0777 & ~mask);
	return 0;
}

static const char report_usage[] =
    "usage: tank report [--session N] --out DIR [--db FILE] [--vehicle FILE] [--quiet]\n"
    "  Reduce the session's runs (without --session: the newest session), compare them with the model at model scale (at\n"
    "  each run's measured speed and water) and at full scale (2-D extrapolation),\n"
    "  and write DIR/report.html (self-contained), report.md, runs.csv,\n"
    "  comparison.csv, resistance.{png,svg,pdf}, trim.{png,svg,pdf},\n"
    "  resistance_ship.*, trim_ship.* and run_NNN.png (time histories).\n";

int
cmd_report(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "session", required_argument, NULL, 's' },
		{ "out", required_argument, NULL, 'o' },
		{ "db", required_argument, NULL, 'd' },
		{ "vehicle", required_argument, NULL, 'v' },
		{ "quiet", no_argument, NULL, 'q' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct report_opts o;
	struct report_data d;
	struct util_err e;
	struct db *db = NULL;
	const char *dbopt = NULL, *veh = NULL, *dir = NULL;
	char stage[PATH_MAX];
	int64_t sid = 0;
	int ch, quiet = 0, rc = 1, readonly, in_dir = 0;

	memset(&d, 0, sizeof d);
	util_err_clear(&e);
	progname = "tank report";
	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 's':
			if (parse_id("report", "--session", optarg, &sid) != 0)
				return 2;
			break;
		case 'o': dir = optarg; break;
		case 'd': dbopt = optarg; break;
		case 'v': veh = optarg; break;
		case 'q': quiet = 1; break;
		case 'h': fputs(report_usage, stdout); return 0;
		default: fputs(report_usage, stderr); return 2;
		}
	}
	if (optind != argc || dir == NULL || dir[0] == '\0') {
		fprintf(stderr, "tank report: needs --out DIR\n");
		fputs(report_usage, stderr);
		return 2;
	}
	/*
	 * A report only reads what it needs; it stores its reduction too when it
	 * may, and reports from an archived read-only file without storing.
	 */
	readonly = access(cli_db_path(dbopt), F_OK) == 0 && access(cli_db_path(dbopt), W_OK) != 0;
	if (db_open(cli_db_path(dbopt), readonly ? DB_OPEN_READONLY : 0, 0, &db, &e) != 0)
		return print_err("report", &e);
	if (readonly && !quiet)
		fprintf(stderr, "tank report: %s is read-only: the reduction is not stored\n",
		    cli_db_path(dbopt));
	if ((rc = pick_session("report", db, &sid)) != 0)
		goto out;
	rc = 1;
	report_opts_default(&o);
	o.vehicle_path = session_vehicle(db, sid, veh);
	o.store = !readonly;
	o.want_history = 1;
	o.progress = quiet ? NULL : show_progress;
	if (report_session_build(db, sid, &o, &d, &e) != 0) {
		print_err("report", &e);
		goto out;
	}
	if (report_usable_runs(&d) == 0) {
		print_no_usable("report", &d, "; no report written");
		goto out;
	}
	if (!d.have_pred && !quiet)
		fprintf(stderr, "tank report: no vehicle to compare with (%s); the report shows the "
		    "tests alone\n", d.vehicle_label ? d.vehicle_label : "none");
	/*
	 * Written into a staging directory and moved into DIR only when every
	 * file is complete: a failure (gnuplot, a full disk) leaves DIR as it
	 * was, never new figures beside an earlier reduction's documents.
	 */
	if (stage_create(dir, stage, sizeof stage, &in_dir, &e) != 0) {
		print_err("report", &e);
		goto out;
	}
	if (report_figures_write(&d, stage, o.progress, &e) != 0 ||
	    report_docs_write(&d, stage, &e) != 0) {
		/* Name the file as it would have been in DIR, not in the stage. */
		size_t ns = strlen(stage);
		if (strncmp(e.file, stage, ns) == 0) {
			char nf[sizeof e.file];
			int n = snprintf(nf, sizeof nf, "%s%s", dir, e.file + ns);
			if (n > 0 && (size_t)n < sizeof nf)
				memcpy(e.file, nf, (size_t)n + 1);
		}
		print_err("report", &e);
		stage_remove(stage);
		fprintf(stderr, "tank report: no report written; %s is as it was\n", dir);
		goto out;
	}
	if (stage_commit(stage, dir, in_dir, quiet, &e) != 0) {
		print_err("report", &e);
		stage_remove(stage);
		goto out;
	}
	{
		/* --out report/ printed report//report.html */
		size_t n = strlen(dir);

		while (n > 1 && dir[n - 1] == '/')
			n--;
		printf("%.*s%sreport.html\n", (int)n, dir,
		    n == 1 && dir[0] == '/' ? "" : "/");
	}
	rc = 0;
out:
	report_data_free(&d);
	db_close(db);
	return rc;
}
