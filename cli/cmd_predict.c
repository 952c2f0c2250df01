/*
 * cmd_predict.c - `tank predict`: trim, resistance and lift sharing of a
 * vehicle over a range of speeds, at full or model scale, as a table or
 * CSV, optionally for a family of vehicles varying one key (the paper's
 * parametric study, Figs 15-22).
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
#include "model/predict.h"

#define MAX_POINTS 10000
#define MAX_VARY 32

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: tank predict [--vehicle FILE] [--scale full|model]\n"
	    "                    [--speed V ... | --speeds A:B:STEP | --fn A:B:STEP]\n"
	    "                    [--vary SECTION.KEY=V1,V2,...] [--csv]\n"
	    "  speeds in m/s; --fn takes displacement Froude numbers (default 0.5:10:0.5)\n"
	    "  --vary e.g. hull.mass_kg=4500,6600,7500 or wing.main.chord_m=1.5,3,4.5\n");
}

static int
file_ok(const char *p)
{
	return access(p, R_OK) == 0;
}

/* The default vehicle file (see the top of the file and cli.h for the order). */
int
cli_default_vehicle(char *buf, size_t len)
{
	const char *env = getenv("TOWTANK_VEHICLES");
	char exe[PATH_MAX - 64];
	ssize_t n;

	if (env && env[0]) {
		snprintf(buf, len, "%s/aamv.ini", env);
		if (file_ok(buf))
			return 0;
	}
	snprintf(buf, len, "model/vehicles/aamv.ini");
	if (file_ok(buf))
		return 0;
	n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
	if (n > 0) {
		char *slash;

		exe[n] = '\0';
		slash = strrchr(exe, '/');
		if (slash) {
			*slash = '\0';
			snprintf(buf, len, "%s/../model/vehicles/aamv.ini", exe);
			if (file_ok(buf))
				return 0;
			snprintf(buf, len, "%s/../share/towtank/vehicles/aamv.ini", exe);
			if (file_ok(buf))
				return 0;
		}
	}
	snprintf(buf, len, "%s/vehicles/aamv.ini", TOWTANK_SHAREDIR);
	return file_ok(buf) ? 0 : -1;
}

/* The points of A:B:STEP (opt_range_expand), each marked as speeds or Froude numbers. */
static int
add_range(double *sp, int *n, const char *arg, int is_fn, int *fn_flags)
{
	int first = *n, rc = opt_range_expand(arg, sp, MAX_POINTS, n), i;

	for (i = first; i < *n; i++)
		fn_flags[i] = is_fn;
	return rc;
}

static void
print_header(int csv, const char *vary_key)
{
	if (csv) {
		if (vary_key) {
			util_csv_field(stdout, vary_key);
			fputc(',', stdout);
		}
		printf("fn_vol,speed_mps,phase,trim_deg,lambda,hydro_load_n,aero_lift_n,"
		    "aero_drag_n,friction_n,spray_n,r_hydro_n,r_total_n,r_over_w,status,"
		    "iterations,range_note\n");
	} else {
		if (vary_key)
			printf("%-12s ", vary_key);
		printf("%6s %7s %-12s %6s %6s %9s %9s %8s %8s %7s %8s %8s %6s  %s\n", "Fn_vol",
		    "V m/s", "phase", "trim", "lambda", "Delta_h N", "L_aero N", "D_aero N",
		    "R_f N", "D_ws N", "R_hyd N", "R_tot N", "R/W", "status");
	}
}

static void
print_point(int csv, const char *vary_val, const struct predict_point *p)
{
	if (csv) {
		if (vary_val) {
			double x;

			/* a number goes out as given; other text is quoted as CSV */
			if (util_parse_double(vary_val, &x) == 0)
				fputs(vary_val, stdout);
			else
				util_csv_field(stdout, vary_val);
			fputc(',', stdout);
		}
		printf("%.4f,%.4f,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%d,",
		    p->fn_vol, p->speed_mps, p->phase, p->trim_rad * 180.0 / M_PI, p->lambda,
		    p->hydro_load_n, p->aero_lift_n, p->aero_drag_n, p->friction_n, p->spray_n,
		    p->r_hydro_n, p->r_total_n, p->r_over_w, predict_status_name(p->status),
		    p->iterations);
		util_csv_field(stdout, p->range_note);
		fputc('\n', stdout);
	} else {
		if (vary_val)
			printf("%-12s ", vary_val);
		printf("%6.3f %7.3f %-12s %6.2f %6.3f %9.1f %9.1f %8.1f %8.1f %7.1f %8.1f %8.1f "
		    "%6.4f  %s%s%s\n", p->fn_vol, p->speed_mps, p->phase,
		    p->trim_rad * 180.0 / M_PI, p->lambda, p->hydro_load_n, p->aero_lift_n,
		    p->aero_drag_n, p->friction_n, p->spray_n, p->r_hydro_n, p->r_total_n,
		    p->r_over_w, predict_status_name(p->status), p->range_note[0] ? ": " : "",
		    p->range_note);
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
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	static double sp[MAX_POINTS];
	static int is_fn[MAX_POINTS];
	static struct predict_point pts[MAX_POINTS];
	char vpath[PATH_MAX], *vary = NULL, *vary_vals[MAX_VARY];
	const char *vehicle = NULL;
	enum predict_scale scale = PREDICT_FULL;
	struct predict_opts opts;
	int csv = 0, n = 0, nvary = 0, c, i, k, rc = 1;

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

			if (util_parse_double(optarg, &x) != 0 || x < 0 || n >= MAX_POINTS) {
				fprintf(stderr, "tank predict: --speed: bad speed '%s'\n", optarg);
				return 2;
			}
			is_fn[n] = 0;
			sp[n++] = x;
			break;
		}
		case 'S':
		case 'F':
			if (add_range(sp, &n, optarg, c == 'F', is_fn) != 0) {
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
		add_range(sp, &n, "0.5:10:0.5", 1, is_fn);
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
	}
	predict_opts_default(&opts);
	for (k = 0; k < (vary ? nvary : 1); k++) {
		struct vehicle_override ov;
		struct util_err err;
		struct vehicle *v;
		struct predict_point to, below;
		char ebuf[800];

		util_err_clear(&err);
		if (vary) {
			ov.key = vary;
			ov.value = vary_vals[k];
		}
		v = vehicle_load_with(vehicle, vary ? &ov : NULL, vary ? 1 : 0, &err);
		if (v == NULL) {
			fprintf(stderr, "tank predict: %s\n", util_err_str(&err, ebuf, sizeof(ebuf)));
			goto out;
		}
		if (k == 0)
			print_header(csv, vary);
		for (i = 0; i < n; i++) {
			double speed = is_fn[i] ? vehicle_speed_at_fn(v, scale, sp[i]) : sp[i];

			if (predict_point_at(v, scale, speed, &opts, &pts[i]) < 0) {
				fprintf(stderr, "tank predict: cannot predict at %g m/s\n", speed);
				vehicle_free(v);
				goto out;
			}
			print_point(csv, vary ? vary_vals[k] : NULL, &pts[i]);
		}
		if (!csv) {
			if (predict_takeoff(v, scale, 20.0, 1e-3, &opts, &to, &below) == PREDICT_OK) {
				/* an airborne point's note: its wings past their fitted range */
				printf("%s%s%s%stake-off at %.3f m/s (Fn_vol %.3f), trim %.2f deg, "
				    "R/W %.4f (air drag only)%s%s\n", vary ? vary : "", vary ? "=" : "",
				    vary ? vary_vals[k] : "", vary ? ": " : "", to.speed_mps, to.fn_vol,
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

					printf("%s%s%s%s  %s: trim %.2f deg, %.1f %% of the weight on "
					    "the water, R/W %.4f", vary ? vary : "", vary ? "=" : "",
					    vary ? vary_vals[k] : "", vary ? ": " : "",
					    gap ? "last on the water" : "just below, on the water",
					    below.trim_rad * 180.0 / M_PI,
					    100.0 * below.hydro_load_n / below.weight_n, below.r_over_w);
					if (gap)
						printf(" at Fn_vol %.3f; beyond it no trim balances pitch",
						    below.fn_vol);
					printf("\n");
				}
			} else {
				printf("%s%s%s%sno take-off up to Fn_vol 20\n", vary ? vary : "",
				    vary ? "=" : "", vary ? vary_vals[k] : "", vary ? ": " : "");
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
