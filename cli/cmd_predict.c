/*
 * cmd_predict.c - `tank predict`: trim, resistance and lift sharing of a
 * vehicle over a range of speeds, at full or model scale, as a table or
 * CSV, optionally for a family of vehicles varying one key (the paper's
 * parametric study, Figs 15-22); with --roots, every root of the planing
 * pitch balance at each speed instead of the one the solver keeps.
 *
 * The vehicle file defaults to the paper's AAMV (aamv.ini), looked for in
 * this order: $TOWTANK_VEHICLES/aamv.ini; model/vehicles/aamv.ini under the
 * current directory; ../model/vehicles/aamv.ini and
 * ../share/towtank/vehicles/aamv.ini next to the tank binary; the installed
 * TOWTANK_SHAREDIR/vehicles/aamv.ini.
 */
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "common/opt.h"
#include "common/util.h"
#include "model/aero.h"
#include "model/predict.h"

#define MAX_POINTS 10000
#define MAX_VARY 32
#define MAX_ROOTS 256		/* a speed's roots kept (the scan's 200 trims give fewer) */

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: tank predict [--vehicle FILE] [--scale full|model]\n"
	    "                    [--speed V ... | --speeds A:B:STEP | --fn A:B:STEP]\n"
	    "                    [--vary SECTION.KEY=V1,V2,...] [--roots] [--csv]\n"
	    "                    [--max-iter N]\n"
	    "  speeds in m/s; --fn takes displacement Froude numbers (default 0.5:10:0.5)\n"
	    "  --vary e.g. hull.mass_kg=4500,6600,7500 or wing.main.chord_m=1.5,3,4.5\n"
	    "  --roots: every trim in 0.2..20 deg that balances pitch at each speed (> 0),\n"
	    "           stable or unstable, with its pitch stiffness dM/dtau\n"
	    "  --max-iter: Brent steps to close a trim's bracket, 1..1000000 (default 100)\n");
}

static int
file_ok(const char *p)
{
	return access(p, R_OK) == 0;
}

/* A path readlink may have cut short is no directory of the binary. */
int
cli_exe_dir(char *buf, size_t len)
{
	ssize_t n;
	char *slash;

	if (len < 2 || (n = readlink("/proc/self/exe", buf, len - 1)) <= 0 || (size_t)n >= len - 1)
		return -1;
	buf[n] = '\0';
	if ((slash = strrchr(buf, '/')) == NULL)
		return -1;
	*slash = '\0';
	return 0;
}

/* The default vehicle file (see the top of the file and cli.h for the order). */
int
cli_default_vehicle(char *buf, size_t len)
{
	const char *env = getenv("TOWTANK_VEHICLES");
	char exe[PATH_MAX - 64];

	if (env && env[0]) {
		snprintf(buf, len, "%s/aamv.ini", env);
		if (file_ok(buf))
			return 0;
	}
	snprintf(buf, len, "model/vehicles/aamv.ini");
	if (file_ok(buf))
		return 0;
	if (cli_exe_dir(exe, sizeof exe) == 0) {
		snprintf(buf, len, "%s/../model/vehicles/aamv.ini", exe);
		if (file_ok(buf))
			return 0;
		snprintf(buf, len, "%s/../share/towtank/vehicles/aamv.ini", exe);
		if (file_ok(buf))
			return 0;
	}
	snprintf(buf, len, "%s/vehicles/aamv.ini", TOWTANK_SHAREDIR);
	return file_ok(buf) ? 0 : -1;
}

/*
 * The points of A:B:STEP (opt_range_expand), each marked as speeds or
 * Froude numbers, and with the option that gave it (for its refusal).
 */
static int
add_range(double *sp, int *n, const char *arg, int is_fn, int *fn_flags, const char *opt,
    const char **opt_of, const char **arg_of)
{
	int first = *n, rc = opt_range_expand(arg, sp, MAX_POINTS, n), i;

	for (i = first; i < *n; i++) {
		fn_flags[i] = is_fn;
		opt_of[i] = opt;
		arg_of[i] = arg;
	}
	return rc;
}

/*
 * A speed the model has no business at: the aerodynamics is
 * incompressible (out_of_range above Mach 0.3, aero.h), and beyond the
 * speed of sound the rows read as numbers where there is no flow model at
 * all (2000 m/s said "airborne", 1e300 m/s "no trim balances pitch").
 * The speed is the scale's, so --fn is checked once the vehicle is known.
 * 0 when every point is below it, else 2 with the option named.
 */
static int
speeds_check(const struct vehicle *v, enum predict_scale scale, const double *sp,
    const int *is_fn, const char *const *opt_of, const char *const *arg_of, int n)
{
	int i;

	for (i = 0; i < n; i++) {
		double speed = is_fn[i] ? vehicle_speed_at_fn(v, scale, sp[i]) : sp[i];
		char num[40];
		int prec = 6;

		if (isfinite(speed) && speed <= AERO_SOUND_MPS)
			continue;
		/*
		 * As many figures as show the speed above the limit: %g alone
		 * read '--speed 340.0000001: 340 m/s is above 340 m/s'.
		 */
		do
			snprintf(num, sizeof num, "%.*g", prec, speed);
		while (isfinite(speed) && !(strtod(num, NULL) > AERO_SOUND_MPS) && ++prec <= 17);
		fprintf(stderr, "tank predict: %s %s: %s m/s is above %g m/s, the speed of sound "
		    "(the aerodynamic model is incompressible: points above Mach %.1f, %g m/s, "
		    "are out_of_range, and none is given above Mach 1)\n", opt_of[i], arg_of[i],
		    num, AERO_SOUND_MPS, AERO_MACH_MAX, AERO_MACH_MAX * AERO_SOUND_MPS);
		return 2;
	}
	return 0;
}

/*
 * The table's first column is as wide as the varied key and its longest
 * value, at least 12: a key such as hull.deadrise_deg (17) had pushed the
 * heading out of line with its values, a value such as 6600.0000000001
 * (15) its own line.
 */
static int
vary_width(const char *vary_key, char *const *vary_vals, int nvary)
{
	size_t w = strlen(vary_key);
	int k;

	for (k = 0; k < nvary; k++)
		if (strlen(vary_vals[k]) > w)
			w = strlen(vary_vals[k]);
	return w < 12 ? 12 : (int)w;
}

/* A family's first column: the varied key's heading (nothing without --vary). */
static void
print_vary_head(int csv, const char *vary_key, int vary_w)
{
	if (vary_key == NULL)
		return;
	if (csv) {
		util_csv_field(stdout, vary_key);
		fputc(',', stdout);
	} else
		printf("%-*s ", vary_w, vary_key);
}

/*
 * ... and its value in each row: in CSV a number as given, other text
 * quoted; in the table padded to the heading's width.
 */
static void
print_vary_cell(int csv, int vary_w, const char *vary_val)
{
	double x;

	if (vary_val == NULL)
		return;
	if (!csv)
		printf("%-*s ", vary_w, vary_val);
	else {
		if (util_parse_double(vary_val, &x) == 0)
			fputs(vary_val, stdout);
		else
			util_csv_field(stdout, vary_val);
		fputc(',', stdout);
	}
}

/* A table line of a family member's own ("KEY=VALUE: "; nothing without --vary). */
static void
print_vary_prefix(const char *vary_key, const char *vary_val)
{
	if (vary_key)
		printf("%s=%s: ", vary_key, vary_val);
}

static void
print_header(int csv, const char *vary_key, int vary_w)
{
	print_vary_head(csv, vary_key, vary_w);
	if (csv) {
		printf("fn_vol,speed_mps,phase,trim_deg,lambda,hydro_load_n,aero_lift_n,"
		    "aero_drag_n,friction_n,spray_n,r_hydro_n,r_total_n,r_over_w,status,"
		    "iterations,range_note\n");
	} else {
		printf("%6s %7s %-12s %6s %6s %9s %9s %8s %8s %7s %8s %8s %6s  %s\n", "Fn_vol",
		    "V m/s", "phase", "trim", "lambda", "Delta_h N", "L_aero N", "D_aero N",
		    "R_f N", "D_ws N", "R_hyd N", "R_tot N", "R/W", "status");
	}
}

/*
 * The readable table's force columns: as many decimals as give the weight
 * six significant figures, so a column of weight-sized forces keeps about
 * five at any scale.  0.1 N at full scale (64.7 kN: the table as it was),
 * 0.0001 N at model scale (17.6 N), where 0.1 N had shown the air drag as
 * 0.0 and the friction with one or two figures; whole newtons from a
 * weight of 1e5 N.  The CSV keeps %.6g.
 */
static int
table_force_decimals(double weight_n)
{
	int d;

	if (!(weight_n > 0) || !isfinite(weight_n))
		return 1;
	d = 5 - (int)floor(log10(weight_n));
	return d < 0 ? 0 : d > 9 ? 9 : d;
}

static void
print_point(int csv, int vary_w, const char *vary_val, const struct predict_point *p)
{
	print_vary_cell(csv, vary_w, vary_val);
	if (csv) {
		printf("%.4f,%.4f,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%d,",
		    p->fn_vol, p->speed_mps, p->phase, p->trim_rad * 180.0 / M_PI, p->lambda,
		    p->hydro_load_n, p->aero_lift_n, p->aero_drag_n, p->friction_n, p->spray_n,
		    p->r_hydro_n, p->r_total_n, p->r_over_w, predict_status_name(p->status),
		    p->iterations);
		util_csv_field(stdout, p->range_note);
		fputc('\n', stdout);
	} else {
		int d = table_force_decimals(p->weight_n);

		printf("%6.3f %7.3f %-12s %6.2f %6.3f %9.*f %9.*f %8.*f %8.*f %7.*f %8.*f %8.*f "
		    "%6.4f  %s%s%s\n", p->fn_vol, p->speed_mps, p->phase,
		    p->trim_rad * 180.0 / M_PI, p->lambda, d, p->hydro_load_n, d, p->aero_lift_n,
		    d, p->aero_drag_n, d, p->friction_n, d, p->spray_n, d, p->r_hydro_n, d,
		    p->r_total_n, p->r_over_w, predict_status_name(p->status),
		    p->range_note[0] ? ": " : "", p->range_note);
	}
}

/* --roots: the header of the table or CSV. */
static void
print_roots_header(int csv, const char *vary_key, int vary_w)
{
	print_vary_head(csv, vary_key, vary_w);
	if (csv) {
		printf("fn_vol,speed_mps,root,trim_deg,stable,lambda,hydro_load_n,aero_lift_n,"
		    "aero_drag_n,friction_n,spray_n,r_hydro_n,r_total_n,r_over_w,"
		    "stiffness_nm_per_rad,status,range_note\n");
	} else {
		printf("%6s %7s %4s %6s %-8s %6s %7s %9s %9s %8s %8s %7s %8s %8s %6s %13s  %s\n",
		    "Fn_vol", "V m/s", "root", "trim", "", "lambda", "water %", "Delta_h N",
		    "L_aero N", "D_aero N", "R_f N", "D_ws N", "R_hyd N", "R_tot N", "R/W",
		    "dM/dtau Nm/rad", "status");
	}
}

/*
 * --roots: the one row of a speed without roots to list (CSV: root 0,
 * fields nan), with the status and note a point of the table would have:
 * no_equilibrium where no trim balances pitch (table line "no root") or
 * the model cannot be evaluated at a trim, not_converged where max_iter
 * or a heave solve's budget ran out (predict_roots_why's note).
 */
static void
print_roots_none(int csv, int vary_w, const char *vary_val, double fn, double speed, int status,
    const char *note)
{
	print_vary_cell(csv, vary_w, vary_val);
	if (csv) {
		printf("%.4f,%.4f,0,nan,,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,%s,", fn, speed,
		    predict_status_name(status));
		util_csv_field(stdout, note);
		fputc('\n', stdout);
	} else {
		printf("%6.3f %7.3f    -  %s: %s\n", fn, speed,
		    status == PREDICT_NO_EQUILIBRIUM ? "no root" : predict_status_name(status), note);
	}
}

/* --roots: one row per root, or print_roots_none's (n 0). */
static void
print_roots(int csv, int vary_w, const char *vary_val, double fn, double speed, const struct predict_root *r,
    int n)
{
	int k;

	if (n == 0) {
		print_roots_none(csv, vary_w, vary_val, fn, speed, PREDICT_NO_EQUILIBRIUM,
		    "no trim in 0.2 .. 20 deg balances pitch");
		return;
	}
	for (k = 0; k < n; k++) {
		const struct predict_root *p = &r[k];

		print_vary_cell(csv, vary_w, vary_val);
		if (csv) {
			printf("%.4f,%.4f,%d,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
			    "%.6g,%s,", p->fn_vol, p->speed_mps, p->root, p->trim_rad * 180.0 / M_PI,
			    p->stable, p->lambda, p->hydro_load_n, p->aero_lift_n, p->aero_drag_n,
			    p->friction_n, p->spray_n, p->r_hydro_n, p->r_total_n, p->r_over_w,
			    p->stiffness_nm_per_rad, predict_status_name(p->status));
			util_csv_field(stdout, p->range_note);
			fputc('\n', stdout);
		} else {
			/* the forces as print_point's, by the same decimal rule */
			int d = table_force_decimals(p->weight_n);

			printf("%6.3f %7.3f %4d %6.2f %-8s %6.3f %7.1f %9.*f %9.*f %8.*f %8.*f %7.*f "
			    "%8.*f %8.*f %6.4f %13.4g  %s%s%s\n", p->fn_vol, p->speed_mps, p->root,
			    p->trim_rad * 180.0 / M_PI, p->stable ? "stable" : "unstable", p->lambda,
			    100.0 * p->hydro_load_n / p->weight_n, d, p->hydro_load_n, d,
			    p->aero_lift_n, d, p->aero_drag_n, d, p->friction_n, d, p->spray_n, d,
			    p->r_hydro_n, d, p->r_total_n, p->r_over_w, p->stiffness_nm_per_rad,
			    predict_status_name(p->status), p->range_note[0] ? ": " : "",
			    p->range_note);
		}
	}
}

/*
 * --roots for one vehicle of the family: its rows at every speed, and in
 * the table a line where the water-borne stable root is gone from one
 * speed to the next (a fold when the unstable root above it went too: the
 * two met, and the craft must jump).  A speed whose roots cannot all be
 * found gets a row saying why (print_roots_none) and the sweep goes on,
 * as the table's not_converged and no_equilibrium rows do; that speed
 * then says nothing of a fold (its roots are unknown).
 */
static void
roots_family(const struct vehicle *v, enum predict_scale scale, const struct predict_opts *opts,
    int csv, const char *vary_key, int vary_w, const char *vary_val, const double *sp, const int *is_fn,
    int n, struct predict_root *r, int header)
{
	struct predict_root last;	/* the previous speed's water-borne stable root */
	double last_unstable = NAN;	/* and the lowest water-borne unstable root above it */
	int i, k, have_last = 0;

	memset(&last, 0, sizeof(last));
	if (header)
		print_roots_header(csv, vary_key, vary_w);
	for (i = 0; i < n; i++) {
		double speed = is_fn[i] ? vehicle_speed_at_fn(v, scale, sp[i]) : sp[i];
		double fn = vehicle_fn_at_speed(v, scale, speed), up = NAN;
		int nr = predict_roots_at(v, scale, speed, opts, r, MAX_ROOTS), ws = -1;

		if (nr < 0) {
			char note[160];

			predict_roots_why(nr, v, scale, opts, note, sizeof(note));
			print_roots_none(csv, vary_w, vary_val, fn, speed,
			    nr == PREDICT_ROOTS_NOT_CONVERGED || nr == PREDICT_ROOTS_HEAVE_NOT_CONVERGED ?
			    PREDICT_NOT_CONVERGED : PREDICT_NO_EQUILIBRIUM, note);
			have_last = 0;
			continue;
		}
		if (nr > MAX_ROOTS) {
			fprintf(stderr, "tank predict: --roots: %d roots at %g m/s, the first %d "
			    "shown\n", nr, speed, MAX_ROOTS);
			nr = MAX_ROOTS;
		}
		print_roots(csv, vary_w, vary_val, nr > 0 ? r[0].fn_vol : fn, speed, r, nr);
		for (k = 0; k < nr; k++) {
			if (r[k].airborne)
				continue;
			if (ws < 0 && r[k].stable)
				ws = k;
			else if (ws >= 0 && !r[k].stable && isnan(up))
				up = r[k].trim_rad;
		}
		if (!csv && ws < 0 && have_last) {
			int fold = !isnan(last_unstable);

			for (k = 0; k < nr && fold; k++)
				fold = r[k].airborne || r[k].stable;
			print_vary_prefix(vary_key, vary_val);
			printf("  Fn_vol %.3f -> %.3f: no water-borne stable root any more "
			    "(last: trim %.2f deg, %.1f %% of the weight on the water, R/W %.4f)",
			    last.fn_vol, nr > 0 ? r[0].fn_vol : fn,
			    last.trim_rad * 180.0 / M_PI, 100.0 * last.hydro_load_n / last.weight_n,
			    last.r_over_w);
			if (fold)
				printf("; it met the unstable root (%.2f deg): a fold, the craft jumps",
				    last_unstable * 180.0 / M_PI);
			printf("\n");
		}
		have_last = ws >= 0;
		if (have_last) {
			last = r[ws];
			last_unstable = up;
		}
	}
}

int
cmd_predict(int argc, char **argv)
{
	static const struct option lopts[] = {
		{ "vehicle", required_argument, NULL, 'v' },
		{ "scale", required_argument, NULL, 's' },
		{ "speed", required_argument, NULL, 'V' },
		{ "speeds", required_argument, NULL, 'S' },
		{ "fn", required_argument, NULL, 'F' },
		{ "vary", required_argument, NULL, 'y' },
		{ "csv", no_argument, NULL, 'c' },
		{ "roots", no_argument, NULL, 'r' },
		{ "max-iter", required_argument, NULL, 'm' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	static double sp[MAX_POINTS];
	static int is_fn[MAX_POINTS];
	static const char *opt_of[MAX_POINTS], *arg_of[MAX_POINTS];
	static struct predict_point pts[MAX_POINTS];
	static struct predict_root roots[MAX_ROOTS];
	char vpath[PATH_MAX], *vary = NULL, *vary_vals[MAX_VARY];
	const char *vehicle = NULL;
	enum predict_scale scale = PREDICT_FULL;
	struct predict_opts opts;
	int csv = 0, want_roots = 0, n = 0, nvary = 0, vary_w = 0, c, i, k, rc = 1;
	long max_iter = 0;	/* 0: predict_opts_default's */

	optind = 1;
	opterr = 0;
	while ((c = getopt_long(argc, argv, "", lopts, NULL)) != -1) {
		switch (c) {
		case 'v':
			vehicle = optarg;
			break;
		case 's':
			if (strcmp(optarg, "full") == 0)
				scale = PREDICT_FULL;
			else if (strcmp(optarg, "model") == 0)
				scale = PREDICT_MODEL;
			else {
				fprintf(stderr, "tank predict: --scale: '%s' is neither full nor "
				    "model\n", optarg);
				return 2;
			}
			break;
		case 'V': {
			double x;

			if (util_parse_double(optarg, &x) != 0 || x < 0) {
				fprintf(stderr, "tank predict: --speed: bad speed '%s'\n", optarg);
				return 2;
			}
			/* the 10001st point is no bad speed: it said "bad speed '0'" */
			if (n >= MAX_POINTS) {
				fprintf(stderr, "tank predict: --speed %s: more than %d points in all "
				    "(--speed, --speeds and --fn together)\n", optarg, MAX_POINTS);
				return 2;
			}
			is_fn[n] = 0;
			opt_of[n] = "--speed";
			arg_of[n] = optarg;
			sp[n++] = x;
			break;
		}
		case 'S':
		case 'F':
			if (add_range(sp, &n, optarg, c == 'F', is_fn, c == 'F' ? "--fn" : "--speeds",
			    opt_of, arg_of) != 0) {
				double a, b, step;

				/*
				 * A good range that passes the limit with the points
				 * before it is one too many, not a bad range: it said
				 * "'0:1:1' is not A:B:STEP" after 9999 --speed.
				 */
				if (util_parse_range(optarg, &a, &b, &step) == 0 && a >= 0) {
					fprintf(stderr, "tank predict: --%s %s: more than %d points in "
					    "all (--speed, --speeds and --fn together)\n", c == 'F' ?
					    "fn" : "speeds", optarg, MAX_POINTS);
					return 2;
				}
				fprintf(stderr, "tank predict: --%s: '%s' is not A:B:STEP (A >= 0, "
				    "B >= A, STEP > 0, at most %d points)\n", c == 'F' ? "fn" :
				    "speeds", optarg, MAX_POINTS);
				return 2;
			}
			break;
		case 'y':
			vary = optarg;
			break;
		case 'c':
			csv = 1;
			break;
		case 'r':
			want_roots = 1;
			break;
		case 'm':
			if (util_parse_long(optarg, &max_iter) != 0 || max_iter < 1 ||
			    max_iter > 1000000) {
				fprintf(stderr, "tank predict: --max-iter: '%s' is not a whole number "
				    "in 1..1000000\n", optarg);
				return 2;
			}
			break;
		case 'h':
			usage(stdout);
			return 0;
		default:
			fprintf(stderr, "tank predict: unknown or incomplete option '%s'\n",
			    argv[optind - 1]);
			usage(stderr);
			return 2;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "tank predict: unexpected argument '%s'\n", argv[optind]);
		usage(stderr);
		return 2;
	}
	if (n == 0)
		add_range(sp, &n, "0.5:10:0.5", 1, is_fn, "--fn", opt_of, arg_of);
	/* at rest nothing planes: a pitch balance of eq. 20 needs a speed */
	for (i = 0; want_roots && i < n; i++) {
		if (!(sp[i] > 0)) {
			fprintf(stderr, "tank predict: --roots: %s 0 is at rest; the roots of the "
			    "planing pitch balance need speeds > 0\n", is_fn[i] ? "Fn_vol" : "speed");
			return 2;
		}
	}
	if (vehicle == NULL) {
		if (cli_default_vehicle(vpath, sizeof(vpath)) != 0) {
			fprintf(stderr, "tank predict: no default vehicle file found (set "
			    "TOWTANK_VEHICLES or give --vehicle)\n");
			return 1;
		}
		vehicle = vpath;
	}
	if (vary) {
		char why[4096];

		if (opt_vary_split(vary, &vary, vary_vals, MAX_VARY, &nvary, why, sizeof why) != 0) {
			fprintf(stderr, "tank predict: --vary: %s\n", why);
			return 2;
		}
		vary_w = vary_width(vary, vary_vals, nvary);
	}
	predict_opts_default(&opts);
	if (max_iter > 0)
		opts.max_iter = (int)max_iter;
	for (k = 0; k < (vary ? nvary : 1); k++) {
		struct vehicle_override ov;
		struct util_err err;
		struct vehicle *v;
		struct predict_point to, below;
		const char *vary_val = vary ? vary_vals[k] : NULL;
		char ebuf[UTIL_ERR_STR_LEN];

		util_err_clear(&err);
		if (vary) {
			ov.key = vary;
			ov.value = vary_val;
		}
		v = vehicle_load_with(vehicle, vary ? &ov : NULL, vary ? 1 : 0, &err);
		if (v == NULL) {
			fprintf(stderr, "tank predict: %s\n", util_err_str(&err, ebuf, sizeof(ebuf)));
			goto out;
		}
		if ((rc = speeds_check(v, scale, sp, is_fn, opt_of, arg_of, n)) != 0) {
			vehicle_free(v);
			goto out;
		}
		rc = 1;
		if (want_roots) {
			roots_family(v, scale, &opts, csv, vary, vary_w, vary_val, sp, is_fn, n, roots,
			    k == 0);
			vehicle_free(v);
			if (!csv && vary && k + 1 < nvary)
				printf("\n");
			continue;
		}
		if (k == 0)
			print_header(csv, vary, vary_w);
		for (i = 0; i < n; i++) {
			double speed = is_fn[i] ? vehicle_speed_at_fn(v, scale, sp[i]) : sp[i];

			if (predict_point_at(v, scale, speed, &opts, &pts[i]) < 0) {
				fprintf(stderr, "tank predict: cannot predict at %g m/s\n", speed);
				vehicle_free(v);
				goto out;
			}
			print_point(csv, vary_w, vary_val, &pts[i]);
		}
		if (!csv) {
			int ts;

			/* what a refusal of the arguments themselves would leave (untouched) */
			memset(&to, 0, sizeof(to));
			to.speed_mps = to.fn_vol = NAN;
			ts = predict_takeoff(v, scale, 20.0, 1e-3, &opts, &to, &below);

			if (ts == PREDICT_OK) {
				/* an airborne point's note: its wings past their fitted range */
				print_vary_prefix(vary, vary_val);
				printf("take-off at %.3f m/s (Fn_vol %.3f), trim %.2f deg, "
				    "R/W %.4f (air drag only)%s%s\n", to.speed_mps, to.fn_vol,
				    to.trim_rad * 180.0 / M_PI, to.r_over_w, to.range_note[0] ? ": " : "",
				    to.range_note);
				/*
				 * Where the water-borne branch ends: a smooth take-off has
				 * next to nothing left on the water there; a fold leaves a
				 * load and a resistance the craft jumps off.
				 */
				if ((below.status == PREDICT_OK || below.status == PREDICT_OUT_OF_RANGE) &&
				    below.hydro_load_n > 0) {
					int gap = to.speed_mps - below.speed_mps > 2e-3;

					print_vary_prefix(vary, vary_val);
					printf("  %s: trim %.2f deg, %.1f %% of the weight on "
					    "the water, R/W %.4f", gap ? "last on the water" : "just below, on the water",
					    below.trim_rad * 180.0 / M_PI,
					    100.0 * below.hydro_load_n / below.weight_n, below.r_over_w);
					if (gap)
						printf(" at Fn_vol %.3f; beyond it no trim balances pitch",
						    below.fn_vol);
					printf("\n");
				}
			} else if (ts == PREDICT_NOT_CONVERGED) {
				/* not "no take-off": that point may be airborne */
				print_vary_prefix(vary, vary_val);
				printf("take-off not found: trim not converged at %.3f m/s "
				    "(Fn_vol %.3f), max_iter %d used\n", to.speed_mps, to.fn_vol, opts.max_iter);
			} else if (ts < 0) {
				/* a point of the search refused: not "no take-off" either */
				fprintf(stderr, "tank predict: take-off not found: cannot predict at "
				    "%g m/s (Fn_vol %.3f)\n", to.speed_mps, to.fn_vol);
				vehicle_free(v);
				goto out;
			} else {
				print_vary_prefix(vary, vary_val);
				printf("no take-off up to Fn_vol 20\n");
			}
			if (vary && k + 1 < nvary)
				printf("\n");
		}
		vehicle_free(v);
	}
	rc = 0;
out:
	return rc;
}
