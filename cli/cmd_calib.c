/*
 * cmd_calib.c - `tank calib`: fit a calibration from its points, list and
 * show the records, and re-apply a calibration to a stored run or to every
 * run of a session.
 *
 *   tank calib fit POINTS.csv --instrument ID --out DIR/ID.cal [--order N]
 *        [--csv] [--max-residual X] [--min-rcond R] [--quantity Q] [--unit U]
 *        [--input volts|counts] [--date YYYY-MM-DD] [--operator NAME] [--force]
 *   tank calib list [--dir D]
 *   tank calib show ID [--dir D]
 *   tank calib apply (--run N | --session S) --calib ID [--channel NAME] [--db FILE]
 *        [--dir D] [--max-age-days D]
 *   tank calib check [--run N | --session S] [--db FILE] [--max-age-days D]
 *   tank calib history [--run N | --session S] [--db FILE]
 *
 * The record directory is --dir, else $TANK_CALIB_DIR, else ./calib when
 * it exists, else the installed share directory.  A record's id is its
 * file name, so fit derives the id from --out and refuses to overwrite an
 * existing record (ids are versions: a new calibration gets a new id)
 * unless --force.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "calib/calib.h"
#include "cli/cli.h"
#include "common/util.h"
#include "db/db.h"
#include "db/db_calib.h"

static const char usage_text[] =
    "usage: tank calib fit POINTS.csv --instrument ID --out DIR/ID.cal [--order N] [--csv]\n"
    "                      [--max-residual X] [--min-rcond R] [--quantity Q] [--unit U]\n"
    "                      [--input volts|counts] [--date YYYY-MM-DD] [--operator NAME] [--force]\n"
    "       tank calib list [--dir D]\n"
    "       tank calib show ID [--dir D]\n"
    "       tank calib apply (--run N | --session S) --calib ID [--channel NAME] [--db FILE]\n"
    "                        [--dir D] [--max-age-days D]\n"
    "       tank calib check [--run N | --session S] [--db FILE] [--max-age-days D]\n"
    "       tank calib history [--run N | --session S] [--db FILE]\n";

/* CMD the sub-command ("tank calib fit"), as every other message of it begins */
static void
print_err(const char *cmd, const struct util_err *e)
{
	char buf[UTIL_ERR_STR_LEN];

	fprintf(stderr, "%s: %s\n", cmd, util_err_str(e, buf, sizeof buf));
}

/* --run and --session both given: said (with the usage), and 1. */
static int
run_or_session_refused(const char *cmd, long run_id, long session_id)
{
	if (run_id == 0 || session_id == 0)
		return 0;
	fprintf(stderr, "%s: --run and --session together: give one (a run, or every run of "
	    "a session)\n", cmd);
	fputs(usage_text, stderr);
	return 1;
}

/*
 * What the sub-commands but fit are told: (apply, check, history) --run or
 * --session and --db, (apply, check) --max-age-days, (apply) --calib and
 * --channel, (apply, list, show) --dir.
 */
struct sub_opts {
	const char *id, *channel, *dbopt, *dir;
	double max_age;
	long run_id, session_id;
};

/*
 * Read the options of sub-command cmd ("tank calib apply") into o, whose
 * defaults the caller set.  lo is the sub-command's own table: getopt_long
 * returns only the letters it holds, so an option another sub-command
 * takes is refused here as getopt refuses any unknown one.  -1 when the
 * sub-command goes on, else its exit status (0 after --help; 2 for a
 * refused value, an unknown option, or --run with --session).
 */
static int
sub_opts_read(const char *cmd, const struct option *lo, int argc, char **argv,
    struct sub_opts *o)
{
	int ch;

	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'r':
		case 's':
			if (cli_opt_id(cmd, ch == 'r' ? "run" : "session", optarg,
			    ch == 'r' ? &o->run_id : &o->session_id) != 0)
				return 2;
			break;
		case 'c': o->id = optarg; break;
		case 'C': o->channel = optarg; break;
		case 'd': o->dbopt = optarg; break;
		case 'D': o->dir = optarg; break;
		case 'a':
			if (cli_opt_days(cmd, "max-age-days", optarg, &o->max_age) != 0)
				return 2;
			break;
		case 'h': fputs(usage_text, stdout); return 0;
		default: fputs(usage_text, stderr); return 2;
		}
	}
	if (run_or_session_refused(cmd, o->run_id, o->session_id))
		return 2;
	return -1;
}

static const char *
calib_dir(const char *opt)
{
	static char exe[PATH_MAX - 64], next[PATH_MAX];
	const char *env = getenv("TANK_CALIB_DIR");
	struct stat st;

	if (opt != NULL && opt[0] != '\0')
		return opt;
	if (env != NULL && env[0] != '\0')
		return env;
	if (stat("calib", &st) == 0 && S_ISDIR(st.st_mode))
		return "calib";
	/*
	 * The installed records next to the binary first, as the default
	 * vehicle is found: an installed tree moved or staged (DESTDIR) found
	 * its vehicle but looked for its records under the PREFIX compiled in.
	 */
	if (cli_exe_dir(exe, sizeof exe) == 0 &&
	    snprintf(next, sizeof next, "%s/../share/towtank/calib", exe) < (int)sizeof next &&
	    stat(next, &st) == 0 && S_ISDIR(st.st_mode))
		return next;
	return TOWTANK_SHAREDIR "/calib";
}

/*
 * Why path could not be created, when it is that its directory does not
 * exist: "No such file or directory" of calib/ID.cal left the operator to
 * guess which one, and a first fit in a fresh directory (tank.1's example)
 * met it.  No directory is made: a mistyped --out must not grow a tree.
 * A symbolic link that leads nowhere is said to be one: "does not exist
 * (create it first)" of a name ls shows sent the operator to a mkdir
 * that meets EEXIST.
 * Returns 0 (and sets err) when the directory is missing, -1 otherwise.
 */
static int
write_dir_missing(const char *path, struct util_err *err)
{
	char dir[PATH_MAX + 32], to[PATH_MAX];	/* as long as write_atomic's path */
	struct stat st;
	ssize_t k;

	/* a bare name is in ".", which exists; "/ID.cal" in the root */
	if (util_path_dir(path, dir, sizeof dir) != 0)
		return -1;
	if (stat(dir, &st) == 0 || errno != ENOENT)
		return -1;
	if (lstat(dir, &st) == 0 && S_ISLNK(st.st_mode)) {
		k = readlink(dir, to, sizeof to - 1);
		to[k > 0 ? k : 0] = '\0';
		util_err_set(err, path, 0, NULL, "cannot create: directory '%s' is a symbolic "
		    "link to '%s', which leads to no directory (none is made)", dir, to);
		return 0;
	}
	util_err_set(err, path, 0, NULL, "cannot create: directory '%s' does not exist "
	    "(none is made: create it first)", dir);
	return 0;
}

/*
 * Write text to path through a temporary file and rename: never half a
 * record.  tmp holds any path the system takes and the suffix: at 600
 * bytes a path of 590 to 595 characters was "too long" or not by the
 * number of digits in the pid; the system's ENAMETOOLONG is the limit.
 * Mode 0644 less the umask, as SQLite makes the database: under umask
 * 000 fopen's 0666 left a record tankd trusts writable by anyone; a
 * record is only ever replaced (the rename), so no one needs to write
 * to it in place.
 */
static int
write_atomic(const char *path, const char *text, struct util_err *err)
{
	char tmp[PATH_MAX + 32];
	FILE *f = NULL;
	size_t len = strlen(text);
	int e, fd;

	if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid()) >= sizeof tmp)
		return util_err_set(err, path, 0, NULL, "path too long");
	/* errors name the record asked for: the temporary name is ours, not the operator's */
	fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
	if (fd >= 0 && (f = fdopen(fd, "w")) == NULL) {
		e = errno;
		close(fd);
		unlink(tmp);
		errno = e;
	}
	if (fd < 0 || f == NULL) {
		e = errno;
		if (e == ENOENT && write_dir_missing(path, err) == 0)
			return -1;
		return util_err_set(err, path, 0, NULL, "cannot create: %s", strerror(e));
	}
	if (fwrite(text, 1, len, f) != len || fflush(f) != 0 || fsync(fileno(f)) != 0) {
		util_err_set(err, path, 0, NULL, "cannot write: %s", strerror(errno));
		fclose(f);
		unlink(tmp);
		return -1;
	}
	if (fclose(f) != 0) {
		util_err_set(err, path, 0, NULL, "cannot write: %s", strerror(errno));
		unlink(tmp);
		return -1;
	}
	if (rename(tmp, path) != 0) {
		util_err_set(err, path, 0, NULL, "cannot rename into place: %s", strerror(errno));
		unlink(tmp);
		return -1;
	}
	return 0;
}

/*
 * A printed figure of a fit: a zero computed from opposite signs (the
 * offset-slope covariance of inputs centred on 0, an offset of an exact
 * fit through the origin) is -0.0, which %g prints as "-0" as if it were
 * a small negative number; it is printed as 0. Other values, NaN among
 * them, are returned as they are.
 */
static double
fig(double v)
{
	return v == 0.0 ? 0.0 : v;
}

static int
fit_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "instrument", required_argument, NULL, 'i' },
		{ "out", required_argument, NULL, 'o' },
		{ "order", required_argument, NULL, 'n' },
		{ "csv", no_argument, NULL, 'c' },
		{ "max-residual", required_argument, NULL, 'm' },
		{ "min-rcond", required_argument, NULL, 'r' },
		{ "quantity", required_argument, NULL, 'q' },
		{ "unit", required_argument, NULL, 'u' },
		{ "input", required_argument, NULL, 'I' },
		{ "date", required_argument, NULL, 'd' },
		{ "operator", required_argument, NULL, 'O' },
		{ "force", no_argument, NULL, 'f' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct calib_fit_opts opts = { 1, 0.0, 0.0 };
	struct calib_points pts = { 0 };
	struct calib_fit fit;
	struct util_err err;
	struct calib *check = NULL;
	const char *instrument = NULL, *out = NULL, *quantity = NULL, *unit = NULL;
	const char *input = NULL, *date = NULL, *op = NULL, *base;
	char id[64], *text = NULL, today[32], ebuf[UTIL_ERR_STR_LEN];
	int csv = 0, force = 0, ch, rc = 1;
	size_t blen;
	long l;
	struct stat st;

	util_err_clear(&err);
	optind = 1;
	while ((ch = getopt_long(argc, argv, "h", lo, NULL)) != -1) {
		switch (ch) {
		case 'i': instrument = optarg; break;
		case 'o': out = optarg; break;
		case 'n':
			if (util_parse_long(optarg, &l) != 0 || l < 1 || l > CALIB_FIT_MAX_ORDER) {
				fprintf(stderr, "tank calib fit: --order: expected 1..%d, got '%s'\n",
				    CALIB_FIT_MAX_ORDER, optarg);
				return 2;
			}
			opts.order = (int)l;
			break;
		case 'c': csv = 1; break;
		case 'm':
			if (util_parse_double(optarg, &opts.max_residual) != 0 ||
			    !(opts.max_residual > 0)) {
				fprintf(stderr, "tank calib fit: --max-residual: expected a positive "
				    "number, got '%s'\n", optarg);
				return 2;
			}
			break;
		case 'r':
			if (util_parse_double(optarg, &opts.min_rcond) != 0 ||
			    !(opts.min_rcond > 0 && opts.min_rcond < 1)) {
				fprintf(stderr, "tank calib fit: --min-rcond: expected 0 < R < 1, "
				    "got '%s'\n", optarg);
				return 2;
			}
			break;
		case 'q': quantity = optarg; break;
		case 'u': unit = optarg; break;
		case 'I': input = optarg; break;
		case 'd': date = optarg; break;
		case 'O': op = optarg; break;
		case 'f': force = 1; break;
		case 'h': fputs(usage_text, stdout); return 0;
		default: fputs(usage_text, stderr); return 2;
		}
	}
	if (optind != argc - 1 || instrument == NULL || out == NULL) {
		fprintf(stderr, "tank calib fit: needs POINTS.csv, --instrument and --out\n");
		fputs(usage_text, stderr);
		return 2;
	}
	base = strrchr(out, '/');
	base = base ? base + 1 : out;
	blen = strlen(base);
	if (blen <= 4 || strcmp(base + blen - 4, ".cal") != 0 || blen - 4 >= sizeof id) {
		fprintf(stderr, "tank calib fit: --out must name DIR/ID.cal (the id is the file "
		    "name), got '%s'\n", out);
		return 2;
	}
	memcpy(id, base, blen - 4);
	id[blen - 4] = '\0';
	/*
	 * The id is --out's file name: one the record cannot hold is the
	 * option's fault, said before the fit.  It was found by reading back
	 * the record written to a temporary file, exit 1, named as line 6 of
	 * the record never created.
	 */
	if (!calib_id_ok(id)) {
		fprintf(stderr, "tank calib fit: --out: '%s' is not a usable id (" CALIB_ID_RULE
		    "), got '%s'\n", id, out);
		return 2;
	}
	if (!force && stat(out, &st) == 0) {
		fprintf(stderr, "tank calib fit: %s exists; a new calibration gets a new id "
		    "(or --force to replace it)\n", out);
		return 1;
	}

	/*
	 * The options that override the points file's header comments, each
	 * checked as the record holds it before anything is read: a value
	 * refused is the option's (exit 2).  One too long was cut to the field
	 * (an --operator of 80 characters stored as 63), and the others were
	 * refused after the fit as the points file's ("POINTS.csv: instrument:
	 * 'a b': one word", exit 1).
	 */
	{
		const struct { const char *opt, *v; int word; size_t room; } o[] = {
			{ "--instrument", instrument, 1, sizeof pts.instrument },
			{ "--quantity", quantity, 1, sizeof pts.quantity },
			{ "--unit", unit, 1, sizeof pts.unit },
			{ "--operator", op, 0, sizeof pts.op },
		};
		size_t k;

		for (k = 0; k < sizeof o / sizeof o[0]; k++)
			if (o[k].v != NULL && calib_meta_value_check(o[k].v, o[k].word, o[k].room,
			    NULL, o[k].opt, &err) != 0) {
				fprintf(stderr, "tank calib fit: %s\n",
				    util_err_str(&err, ebuf, sizeof ebuf));
				return 2;
			}
	}
	if (calib_points_load(&pts, argv[optind], &err) != 0)
		goto fail;
	/* Options override the points file's header comments (and their lines). */
	snprintf(pts.instrument, sizeof pts.instrument, "%s", instrument);
	pts.meta_line[CALIB_META_INSTRUMENT] = 0;
	if (quantity) {
		snprintf(pts.quantity, sizeof pts.quantity, "%s", quantity);
		pts.meta_line[CALIB_META_QUANTITY] = 0;
	}
	if (unit) {
		/* tankd lists units comma-separated and refuses such a record: none is written */
		if (strchr(unit, ',') != NULL) {
			fprintf(stderr, "tank calib fit: --unit: '%s' holds a ',' (tankd refuses a "
			    "record whose unit does)\n", unit);
			rc = 2;
			goto out;
		}
		snprintf(pts.unit, sizeof pts.unit, "%s", unit);
		pts.meta_line[CALIB_META_UNIT] = 0;
	}
	if (op) {
		snprintf(pts.op, sizeof pts.op, "%s", op);
		pts.meta_line[CALIB_META_OPERATOR] = 0;
	}
	if (date) {
		double t;

		if (calib_date_parse(date, &t) != 0) {
			fprintf(stderr, "tank calib fit: --date: expected YYYY-MM-DD, got '%s'\n",
			    date);
			rc = 2;
			goto out;
		}
		snprintf(pts.date, sizeof pts.date, "%s", date);
		pts.meta_line[CALIB_META_DATE] = 0;
	}
	if (input) {
		if (strcmp(input, "volts") == 0)
			pts.input = CALIB_INPUT_VOLTS;
		else if (strcmp(input, "counts") == 0)
			pts.input = CALIB_INPUT_COUNTS;
		else {
			fprintf(stderr, "tank calib fit: --input: 'volts' or 'counts', got '%s'\n",
			    input);
			rc = 2;
			goto out;
		}
		pts.meta_line[CALIB_META_INPUT] = 0;
	}
	if (pts.date[0] == '\0') {
		util_utc_iso(util_now_s(), today, sizeof today);
		memcpy(pts.date, today, 10);
		pts.date[10] = '\0';
	}
	if (pts.quantity[0] == '\0' || pts.unit[0] == '\0') {
		util_err_set(&err, argv[optind], 0, pts.quantity[0] ? "unit" : "quantity",
		    "not given (a '# %s = ...' header comment or --%s)",
		    pts.quantity[0] ? "unit" : "quantity", pts.quantity[0] ? "unit" : "quantity");
		goto fail;
	}
	if (calib_fit_points(&pts, &opts, &fit, &err) != 0) {
		fprintf(stderr, "tank calib fit: fit refused\n");
		goto fail;
	}
	if ((text = calib_record_format(id, &pts, &fit, argv[optind])) == NULL) {
		fprintf(stderr, "tank calib fit: out of memory\n");
		goto out;
	}
	/* The record must read back: the same parser checks it as every later reader. */
	if ((check = calib_parse(text, out, &err)) == NULL)
		goto fail;
	if (write_atomic(out, text, &err) != 0)
		goto fail;

	if (csv) {
		printf("slope,offset,slope_sd,offset_sd,cov,residual_sd,max_error,hysteresis,u_k2\n");
		if (fit.order == 1) {
			printf("%.10g,%.10g,%.6g,%.6g,%.6g,", fig(fit.coef[1]), fig(fit.coef[0]),
			    fig(sqrt(fit.cov[1][1])), fig(sqrt(fit.cov[0][0])), fig(fit.cov[0][1]));
		} else {
			/* slope: the mean slope over the fitted inputs; offset: c0 */
			double s = (calib_apply(check, fit.input_hi) - calib_apply(check, fit.input_lo)) /
			    (fit.input_hi - fit.input_lo);

			printf("%.10g,%.10g,,%.6g,,", fig(s), fig(fit.coef[0]), fig(sqrt(fit.cov[0][0])));
		}
		printf("%.6g,%.6g,", fig(fit.residual_sd), fig(fit.max_error));
		if (!isnan(fit.hysteresis))
			printf("%.6g", fig(fit.hysteresis));
		printf(",%.6g\n", fig(fit.u_k2));
	} else {
		int j;

		printf("calibration %s: %s (%s, %s) from %zu points of %s\n", id, pts.instrument,
		    pts.quantity, pts.unit, fit.n, argv[optind]);
		printf("  model: order %d polynomial in %s:", fit.order,
		    pts.input == CALIB_INPUT_COUNTS ? "counts" : "volts");
		for (j = 0; j <= fit.order; j++)
			printf(" c%d=%.10g", j, fig(fit.coef[j]));
		printf("\n");
		if (fit.order == 1)
			printf("  slope %.10g %s/%s (sd %.3g), offset %.10g %s (sd %.3g), "
			    "cov(offset,slope) %.3g\n", fig(fit.coef[1]), pts.unit,
			    pts.input == CALIB_INPUT_COUNTS ? "count" : "V", fig(sqrt(fit.cov[1][1])),
			    fig(fit.coef[0]), pts.unit, fig(sqrt(fit.cov[0][0])), fig(fit.cov[0][1]));
		printf("  residual sd %.4g %s (dof %d), max error %.4g %s (limit %.4g)\n",
		    fig(fit.residual_sd), pts.unit, fit.dof, fig(fit.max_error), pts.unit,
		    fig(fit.max_residual_limit));
		if (isnan(fit.hysteresis))
			printf("  hysteresis: n/a (no level with both up and down points)\n");
		else
			printf("  hysteresis %.4g %s (%.3g %% of span, %d levels)\n", fig(fit.hysteresis),
			    pts.unit, fig(100.0 * fit.hysteresis / (fit.range_hi - fit.range_lo)),
			    fit.hysteresis_pairs);
		printf("  u of a reading %.4g %s, U (k=2) %.4g %s; valid %.6g..%.6g %s; "
		    "rcond %.3g\n", fig(fit.u_b), pts.unit, fig(fit.u_k2), pts.unit, fig(fit.range_lo),
		    fig(fit.range_hi), pts.unit, fig(fit.rcond));
		printf("  written to %s\n", out);
	}
	rc = 0;
	goto out;
fail:
	print_err("tank calib fit", &err);
	rc = 1;
out:
	calib_free(check);
	free(text);
	calib_points_free(&pts);
	return rc;
}

static int
cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static int
list_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "dir", required_argument, NULL, 'D' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct sub_opts o = { .max_age = CALIB_MAX_AGE_DAYS_DEFAULT };
	const char *dir;
	DIR *d;
	struct dirent *de;
	char **names = NULL;
	size_t n = 0, cap = 0, i;
	int bad = 0, ended;

	if ((ended = sub_opts_read("tank calib list", lo, argc, argv, &o)) >= 0)
		return ended;
	if (optind != argc) {
		fputs(usage_text, stderr);
		return 2;
	}
	dir = calib_dir(o.dir);
	if ((d = opendir(dir)) == NULL) {
		fprintf(stderr, "tank calib list: %s: %s\n", dir, strerror(errno));
		return 1;
	}
	while ((de = readdir(d)) != NULL) {
		size_t len = strlen(de->d_name);

		if (len <= 4 || strcmp(de->d_name + len - 4, ".cal") != 0 || de->d_name[0] == '.')
			continue;
		if (n == cap) {
			char **nn = realloc(names, (cap ? 2 * cap : 16) * sizeof *nn);

			if (nn == NULL)
				break;
			names = nn;
			cap = cap ? 2 * cap : 16;
		}
		if ((names[n] = strdup(de->d_name)) != NULL)
			n++;
	}
	closedir(d);
	if (n > 0)
		qsort(names, n, sizeof *names, cmp_str);
	printf("%-24s %-12s %-10s %-5s %-10s %-19s %s\n", "id", "instrument", "quantity", "unit",
	    "date", "valid range", "U(k=2)");
	for (i = 0; i < n; i++) {
		struct util_err err;
		struct calib *c;
		double lo_v, hi_v;
		char idbuf[256], range[64];

		util_err_clear(&err);
		snprintf(idbuf, sizeof idbuf, "%.*s", (int)(strlen(names[i]) - 4), names[i]);
		if ((c = calib_find(dir, idbuf, &err)) == NULL) {
			print_err("tank calib list", &err);
			bad = 1;
			free(names[i]);
			continue;
		}
		calib_range(c, &lo_v, &hi_v);
		snprintf(range, sizeof range, "%.4g..%.4g", lo_v, hi_v);
		printf("%-24s %-12s %-10s %-5s %-10s %-19s %.3g\n", calib_id(c), calib_instrument(c),
		    calib_quantity(c), calib_unit(c), calib_date(c), range, 2.0 * calib_u_b(c));
		calib_free(c);
		free(names[i]);
	}
	free(names);
	return bad;
}

/*
 * An id no record can have ('../x', 'a b') is a malformed option value:
 * said with the option, exit 2, before any directory is read.  It was
 * calib_find's "calib_id: ... is not a usable calibration id", exit 1.
 */
static int
id_refused(const char *cmd, const char *opt, const char *id)
{
	if (calib_id_ok(id))
		return 0;
	fprintf(stderr, "%s: %s: '%s' is not a calibration id (" CALIB_ID_RULE ")\n", cmd, opt,
	    id);
	return 1;
}

static int
show_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "dir", required_argument, NULL, 'D' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct sub_opts o = { .max_age = CALIB_MAX_AGE_DAYS_DEFAULT };
	struct util_err err;
	struct calib *c;
	double lo_v, hi_v, ilo, ihi, h;
	const double *coef;
	int j, ended;

	if ((ended = sub_opts_read("tank calib show", lo, argc, argv, &o)) >= 0)
		return ended;
	if (optind != argc - 1) {
		fputs(usage_text, stderr);
		return 2;
	}
	if (id_refused("tank calib show", "ID", argv[optind]))
		return 2;
	util_err_clear(&err);
	if ((c = calib_find(calib_dir(o.dir), argv[optind], &err)) == NULL) {
		print_err("tank calib show", &err);
		return 1;
	}
	calib_range(c, &lo_v, &hi_v);
	calib_input_range(c, &ilo, &ihi);
	coef = calib_coef(c);
	h = calib_hysteresis(c);
	printf("id          %s\n", calib_id(c));
	printf("instrument  %s\n", calib_instrument(c));
	printf("quantity    %s [%s]\n", calib_quantity(c), calib_unit(c));
	printf("date        %s   operator %s\n", calib_date(c),
	    calib_operator(c)[0] ? calib_operator(c) : "-");
	printf("model       value =");
	for (j = 0; j <= calib_order(c); j++)
		printf(" %s%.10g%s%s", j ? "+ " : "", coef[j], j ? " x" : "",
		    j > 1 ? (j == 2 ? "^2" : j == 3 ? "^3" : j == 4 ? "^4" : "^5") : "");
	printf("   (x in %s)\n", calib_input_kind(c) == CALIB_INPUT_COUNTS ? "counts" : "volts");
	printf("valid       %.6g..%.6g %s (inputs %.6g..%.6g)\n", lo_v, hi_v, calib_unit(c),
	    ilo, ihi);
	printf("residual sd %.4g %s, max error %.4g %s, hysteresis ", calib_residual_sd(c),
	    calib_unit(c), calib_max_error(c), calib_unit(c));
	if (isnan(h))
		printf("n/a\n");
	else
		printf("%.4g %s\n", h, calib_unit(c));
	printf("u reading   %.4g %s, U (k=2) %.4g %s\n", calib_u_b(c), calib_unit(c),
	    2.0 * calib_u_b(c), calib_unit(c));
	printf("\n%s", calib_text(c));
	calib_free(c);
	return 0;
}

/*
 * A stored channel of a run against its calibration (the record stored
 * with the run): the calibration, the range of its readings and the
 * warnings of calib_check (OLD too when the run's start time cannot be
 * read and ages are checked).  0 with k->cal owned by the caller, or -1.
 */
struct channel_check {
	struct calib *cal;
	double lo, hi;
	int warn;
	char msg[600];
};

static int
channel_check(struct db *db, const struct db_run *run, const struct db_channel *chn,
    double max_age, struct channel_check *k, struct util_err *err)
{
	struct calib_chain chain;
	double t_run;

	k->cal = NULL;
	if (db_calib_chain(db, chn, &chain, &k->cal, err) != 0 ||
	    db_calib_reading_range(db, run->id, chn->idx, &chain, &k->lo, &k->hi, NULL, err) != 0) {
		calib_free(k->cal);
		k->cal = NULL;
		return -1;
	}
	t_run = util_utc_parse(run->started_utc);
	k->warn = calib_check(k->cal, t_run, max_age, k->lo, k->hi, k->msg, sizeof k->msg);
	if (isnan(t_run) && max_age > 0) {
		/* A damaged start time is an age nobody can vouch for, not a young one. */
		size_t off = strlen(k->msg);

		snprintf(k->msg + off, sizeof k->msg - off, "%sthe run's start time '%.40s' is not "
		    "a time: the calibration's age at the run is unknown.", off ? " " : "",
		    run->started_utc);
		k->warn |= CALIB_WARN_OLD;
	}
	return 0;
}

/*
 * The warnings the changed channels of one run now deserve (age at the
 * run, readings outside the range): chg[0..n) all of run run_id.
 */
static int
apply_warn(struct db *db, int64_t run_id, const struct db_calib_change *chg, size_t n,
    double max_age, struct util_err *err)
{
	struct db_channel *chs = NULL;
	struct db_run run;
	size_t nch = 0, i, j;
	int ret = -1;

	if (db_run_get(db, run_id, &run, err) != 0 ||
	    db_channel_list(db, run_id, &chs, &nch, err) != 0)
		goto out;
	for (i = 0; i < n; i++) {
		for (j = 0; j < nch; j++) {
			struct channel_check k;

			if (chs[j].idx != chg[i].idx)
				continue;
			if (channel_check(db, &run, &chs[j], max_age, &k, err) < 0)
				goto out;
			if (k.warn != 0)
				fprintf(stderr, "tank calib apply: warning: run %lld channel %s: %s\n",
				    (long long)run_id, chs[j].name, k.msg);
			calib_free(k.cal);
		}
	}
	ret = 0;
out:
	free(chs);
	return ret;
}

static int
apply_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "run", required_argument, NULL, 'r' },
		{ "session", required_argument, NULL, 's' },
		{ "calib", required_argument, NULL, 'c' },
		{ "channel", required_argument, NULL, 'C' },
		{ "db", required_argument, NULL, 'd' },
		{ "dir", required_argument, NULL, 'D' },
		{ "max-age-days", required_argument, NULL, 'a' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct sub_opts o = { .max_age = CALIB_MAX_AGE_DAYS_DEFAULT };
	struct db_calib_change *chg = NULL;
	int64_t *skipped = NULL;
	struct calib *cal = NULL;
	struct db *db = NULL;
	struct util_err err;
	size_t nchg = 0, nskipped = 0, nruns = 0, i, j;
	int rc = 1, ended;

	if ((ended = sub_opts_read("tank calib apply", lo, argc, argv, &o)) >= 0)
		return ended;
	if (optind != argc || (o.run_id == 0 && o.session_id == 0) || o.id == NULL) {
		fprintf(stderr, "tank calib apply: needs --run or --session, and --calib\n");
		fputs(usage_text, stderr);
		return 2;
	}
	if (id_refused("tank calib apply", "--calib", o.id))
		return 2;
	util_err_clear(&err);
	if ((cal = calib_find(calib_dir(o.dir), o.id, &err)) == NULL)
		goto fail;
	if (db_open(cli_db_path(o.dbopt), 0, 0, &db, &err) != 0)
		goto fail;
	if (o.run_id != 0) {
		if (db_calib_apply(db, o.run_id, o.channel, cal, &chg, &nchg, &err) != 0)
			goto fail;
	} else if (db_calib_apply_session(db, o.session_id, o.channel, cal, &chg, &nchg, &skipped,
	    &nskipped, &err) != 0) {
		goto fail;
	}
	for (i = 0; i < nskipped; i++) {
		if (o.channel != NULL)
			printf("run %lld: no channel '%s', left alone\n", (long long)skipped[i],
			    o.channel);
		else
			printf("run %lld: no %s channel, left alone\n", (long long)skipped[i],
			    calib_quantity(cal));
	}
	if (nchg == 0) {
		if (o.run_id != 0)
			printf("run %ld: already on calibration %s, nothing changed\n", o.run_id, o.id);
		else
			printf("session %ld: already on calibration %s, nothing changed\n",
			    o.session_id, o.id);
		rc = 0;
		goto out;
	}
	for (i = 0; i < nchg; i++) {
		printf("run %lld channel %s: calibration %s -> %s\n", (long long)chg[i].run_id,
		    chg[i].name, chg[i].old_id[0] ? chg[i].old_id : "(none)", chg[i].new_id);
		nruns += i == 0 || chg[i].run_id != chg[i - 1].run_id;
	}
	if (o.session_id != 0)
		printf("session %ld: %zu channel%s of %zu run%s on calibration %s\n", o.session_id,
		    nchg, util_plural_s((long long)nchg), nruns, util_plural_s((long long)nruns), o.id);
	printf("raw counts unchanged; results derived with the old calibration were removed "
	    "(run tank reduce again)\n");

	/* the changes come run by run: warn for each run's stretch */
	for (i = 0; i < nchg; i = j) {
		for (j = i + 1; j < nchg && chg[j].run_id == chg[i].run_id; j++)
			;
		if (apply_warn(db, chg[i].run_id, chg + i, j - i, o.max_age, &err) != 0)
			goto fail;
	}
	rc = 0;
	goto out;
fail:
	print_err("tank calib apply", &err);
	rc = 1;
out:
	free(skipped);
	free(chg);
	db_close(db);
	calib_free(cal);
	return rc;
}

/*
 * Warnings for runs as stored: the calibration (the record in the
 * database) older than max_age at the run's start, or readings outside
 * its valid range.  Warnings go to stderr; the exit status stays 0 since
 * an old calibration is a question for the operator, not a failure.
 */
static int
check_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "run", required_argument, NULL, 'r' },
		{ "session", required_argument, NULL, 's' },
		{ "db", required_argument, NULL, 'd' },
		{ "max-age-days", required_argument, NULL, 'a' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct sub_opts o = { .max_age = CALIB_MAX_AGE_DAYS_DEFAULT };
	struct db_run *runs = NULL;
	struct db *db = NULL;
	struct util_err err;
	size_t nruns = 0, i, j, nchecked = 0, nwarn = 0;
	int rc = 1, w, ended;

	/* --run with --session said as apply and history say it (check printed the usage alone) */
	if ((ended = sub_opts_read("tank calib check", lo, argc, argv, &o)) >= 0)
		return ended;
	if (optind != argc) {
		fputs(usage_text, stderr);
		return 2;
	}
	util_err_clear(&err);
	if (db_open(cli_db_path(o.dbopt), DB_OPEN_READONLY, 0, &db, &err) != 0)
		goto fail;
	if (o.run_id != 0) {
		if ((runs = calloc(1, sizeof *runs)) == NULL || db_run_get(db, o.run_id, runs, &err) != 0)
			goto fail;
		nruns = 1;
	} else {
		int64_t sid = o.session_id;

		struct db_session ses = { 0 };

		if (sid == 0 && db_session_last(db, &sid, &err) != 0)
			goto fail;
		if (sid == 0) {
			printf("no sessions in %s\n", db_path(db));
			rc = 0;
			goto out;
		}
		/*
		 * A session that is not there is refused: its empty table and
		 * "0 warnings" read as a session checked and found sound.
		 */
		if (db_session_get(db, sid, &ses, &err) != 0 ||
		    db_run_list(db, sid, &runs, &nruns, &err) != 0)
			goto fail;
	}
	printf("%-8s %-7s %-5s %-10s %-24s %-10s %8s  %10s %10s %-5s %s\n", "run", "seq", "kind",
	    "channel", "calibration", "date", "age_days", "min", "max", "unit", "status");
	for (i = 0; i < nruns; i++) {
		struct db_channel *chs = NULL;
		size_t nch = 0;

		if (db_channel_list(db, runs[i].id, &chs, &nch, &err) != 0)
			goto fail;
		for (j = 0; j < nch; j++) {
			struct channel_check k;
			double age_d;
			char age[32];

			if (chs[j].calib_id[0] == '\0')
				continue;
			if (channel_check(db, &runs[i], &chs[j], o.max_age, &k, &err) < 0) {
				free(chs);
				goto fail;
			}
			nchecked++;
			w = k.warn;
			age_d = (util_utc_parse(runs[i].started_utc) - calib_time_s(k.cal)) / 86400.0;
			/* an unreadable start time: "-" as tank runs prints what is not known */
			if (isfinite(age_d))
				snprintf(age, sizeof age, "%.1f", age_d);
			else
				snprintf(age, sizeof age, "-");
			/* which calibration every run used: one line a channel */
			printf("run %-4lld seq %-3d %-5s %-10s %-24s %-10s %8s  %10.4g %10.4g %-5s %s\n",
			    (long long)runs[i].id, runs[i].seq, runs[i].kind, chs[j].name,
			    calib_id(k.cal), calib_date(k.cal), age, k.lo,
			    k.hi, calib_unit(k.cal), w == 0 ? "ok" : (w & CALIB_WARN_OLD) ?
			    ((w & CALIB_WARN_RANGE) ? "OLD,RANGE" : "OLD") : "RANGE");
			if (w != 0) {
				fprintf(stderr, "tank calib check: warning: run %lld (seq %d) channel %s: "
				    "%s\n", (long long)runs[i].id, runs[i].seq, chs[j].name, k.msg);
				nwarn++;
			}
			calib_free(k.cal);
		}
		free(chs);
	}
	printf("%zu run%s, %zu calibrated channel%s checked, %zu warning%s\n", nruns,
	    util_plural_s((long long)nruns), nchecked, util_plural_s((long long)nchecked), nwarn,
	    util_plural_s((long long)nwarn));
	rc = 0;
	goto out;
fail:
	print_err("tank calib check", &err);
	rc = 1;
out:
	free(runs);
	db_close(db);
	return rc;
}

/*
 * A line of tank calib history: h NULL the heading; with_seq adds the
 * column of the run's number in its session (seq), as --session lists.
 * The channel is named as apply and check name it (the index in the scan
 * it was shown by means nothing to the operator who typed --channel
 * NAME).  0, or -1 with err set when the run's channels cannot be read.
 */
static int
history_row(struct db *db, const struct db_calib_history *h, int with_seq, int seq,
    struct util_err *err)
{
	struct db_channel *chs = NULL;
	char seqcol[16] = "", name[DB_TEXT_SHORT + 8];
	size_t nch = 0, i;

	if (h == NULL) {
		printf("%-24s %-6s %s%-10s %-24s %s\n", "applied_utc", "run",
		    with_seq ? "seq  " : "", "channel", "old", "new");
		return 0;
	}
	if (db_channel_list(db, h->run_id, &chs, &nch, err) != 0)
		return -1;
	/* a history row whose channel row is gone keeps its index */
	snprintf(name, sizeof name, "#%d", h->channel_idx);
	for (i = 0; i < nch; i++)
		if (chs[i].idx == h->channel_idx)
			snprintf(name, sizeof name, "%s", chs[i].name);
	free(chs);
	if (with_seq)
		snprintf(seqcol, sizeof seqcol, "%-4d ", seq);
	printf("%-24s %-6lld %s%-10s %-24s %s\n", h->applied_utc, (long long)h->run_id, seqcol,
	    name, h->old_id[0] ? h->old_id : "(none)", h->new_id);
	return 0;
}

/*
 * Every re-calibration recorded in a database: of one run, of every run of
 * a session (run by run in seq order, with the seq: which calibration each
 * run of the session moved through), or of all.
 */
static int
history_main(int argc, char **argv)
{
	static const struct option lo[] = {
		{ "run", required_argument, NULL, 'r' },
		{ "session", required_argument, NULL, 's' },
		{ "db", required_argument, NULL, 'd' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 },
	};
	struct sub_opts o = { .max_age = CALIB_MAX_AGE_DAYS_DEFAULT };
	struct db_calib_history *h = NULL;
	struct db_session ses = { 0 };
	struct db_run *runs = NULL;
	struct db *db = NULL;
	struct util_err err;
	size_t n = 0, i, j, nruns = 0;
	int rc = 1, ended;

	if ((ended = sub_opts_read("tank calib history", lo, argc, argv, &o)) >= 0)
		return ended;
	if (optind != argc) {
		fputs(usage_text, stderr);
		return 2;
	}
	util_err_clear(&err);
	if (db_open(cli_db_path(o.dbopt), DB_OPEN_READONLY, 0, &db, &err) != 0)
		goto fail;
	if (o.session_id == 0) {
		struct db_run run;

		/* as for a session: a run that is not there is not an empty history */
		if ((o.run_id != 0 && db_run_get(db, o.run_id, &run, &err) != 0) ||
		    db_calib_history_list(db, o.run_id, &h, &n, &err) != 0)
			goto fail;
		history_row(db, NULL, 0, 0, &err);
		for (i = 0; i < n; i++)
			if (history_row(db, &h[i], 0, 0, &err) != 0)
				goto fail;
		rc = 0;
		goto out;
	}
	/* a session that is not there is an error, not an empty history */
	if (db_session_get(db, o.session_id, &ses, &err) != 0 ||
	    db_run_list(db, o.session_id, &runs, &nruns, &err) != 0)
		goto fail;
	history_row(db, NULL, 1, 0, &err);
	for (j = 0; j < nruns; j++) {
		if (db_calib_history_list(db, runs[j].id, &h, &n, &err) != 0)
			goto fail;
		for (i = 0; i < n; i++)
			if (history_row(db, &h[i], 1, runs[j].seq, &err) != 0)
				goto fail;
		free(h);
		h = NULL;
	}
	rc = 0;
	goto out;
fail:
	print_err("tank calib history", &err);
	rc = 1;
out:
	free(h);
	free(runs);
	db_close(db);
	return rc;
}

int
cmd_calib(int argc, char **argv)
{
	if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
		fputs(usage_text, argc < 2 ? stderr : stdout);
		return argc < 2 ? 2 : 0;
	}
	if (strcmp(argv[1], "fit") == 0)
		return fit_main(argc - 1, argv + 1);
	if (strcmp(argv[1], "list") == 0)
		return list_main(argc - 1, argv + 1);
	if (strcmp(argv[1], "show") == 0)
		return show_main(argc - 1, argv + 1);
	if (strcmp(argv[1], "apply") == 0)
		return apply_main(argc - 1, argv + 1);
	if (strcmp(argv[1], "check") == 0)
		return check_main(argc - 1, argv + 1);
	if (strcmp(argv[1], "history") == 0)
		return history_main(argc - 1, argv + 1);
	fprintf(stderr, "tank calib: unknown subcommand '%s'\n", argv[1]);
	fputs(usage_text, stderr);
	return 2;
}

