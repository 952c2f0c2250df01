/*
 * cmd_aero.c - `tank aero`: the lift, drag and moment of one rectangular
 * wing near the water over a range of angles, by either method, so a
 * designer can look at a section and a height before building a vehicle
 * file, and so the model's numbers can be checked against the literature.
 *
 * The channel integral is done here by GSL adaptive quadrature (the
 * vehicle's hot path uses the exact panel sum; both agree to 1e-12).
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli/cli.h"
#include "common/opt.h"
#include "common/util.h"
#include "model/aero.h"
#include "model/groundeffect.h"
#include "model/section.h"
#include "model/wing.h"

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: tank aero [--airfoil NAME|FILE] [--aspect-ratio AR|inf] [--h-over-c H|inf]\n"
	    "                 [--alpha A:B:STEP] [--method amiri2014|consistent]\n"
	    "                 [--reynolds RE] [--polar FILE] [--csv]\n"
	    "  --airfoil       nacaMPTT (e.g. naca4412), flat, or a Selig/Lednicer file\n"
	    "                  (default naca4412)\n"
	    "  --aspect-ratio  span / chord of the rectangular wing, 0.05..1e4 (default 4;\n"
	    "                  inf: the section)\n"
	    "  --h-over-c      trailing-edge clearance / chord (default 0.167; inf: free air)\n"
	    "  --alpha         angles of the chord to the water, deg, between -45 and 45\n"
	    "                  (not either; default 0:10:1)\n"
	    "  --method        consistent (default) or amiri2014 (the seed as published)\n"
	    "  --reynolds      chord Reynolds number for the profile drag, 1e2..1e10 (default 1e6)\n"
	    "  --polar         measured 2-D polar 'alpha_deg cl cd [cm]': lift slope, zero-lift\n"
	    "                  angle, Cm and profile drag from it instead of thin-airfoil theory\n"
	    "  --csv           alpha_deg,cl,cd,cdi,cm,cl_inf,cl_channel,sigma,method,status\n"
	    "cm is about the quarter chord, nose-up positive; sigma is '-' for the 2-D\n"
	    "section (--aspect-ratio inf: no induced drag, so no ground factor of it).\n");
}

/*
 * A row's status: ok, or out_of_range with a reason per range bit that the
 * user can act on (gap_closed, converging_gap, quad_roundoff), alpha and
 * Re being visible in the row itself; quad_failed: the quadrature gave no
 * estimate and the exact panel sum stands in (exact_sum).
 */
static void
status_format(int st, const struct wing_coeffs *co, int quad_failed, char *buf, size_t len)
{
	snprintf(buf, len, "%s", st == AERO_OK ? "ok" : "out_of_range");
	if (st != AERO_OK && co->clamped)
		util_str_append(buf, len, NULL, ":gap_closed");
	if (st != AERO_OK && (co->range & AERO_RANGE_DIFFUSER))
		util_str_append(buf, len, NULL, ":converging_gap");
	if (st != AERO_OK && (co->range & AERO_RANGE_QUAD))
		util_str_append(buf, len, NULL, ":quad_roundoff");
	if (quad_failed)
		util_str_append(buf, len, NULL, ":exact_sum");
}

int
cmd_aero(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "airfoil", required_argument, NULL, 'a' },
		{ "aspect-ratio", required_argument, NULL, 'r' },
		{ "h-over-c", required_argument, NULL, 'h' },
		{ "alpha", required_argument, NULL, 'A' },
		{ "method", required_argument, NULL, 'm' },
		{ "reynolds", required_argument, NULL, 'R' },
		{ "csv", no_argument, NULL, 'c' },
		{ "polar", required_argument, NULL, 'p' },
		{ "help", no_argument, NULL, '?' + 256 },
		{ NULL, 0, NULL, 0 }
	};
	const char *airfoil = "naca4412", *polar = NULL;
	double ar = 4.0, hc = 0.167, a0 = 0.0, a1 = 10.0, da = 1.0, re = 1e6;
	enum aero_method method = AERO_METHOD_CONSISTENT;
	int csv = 0, c, rc = 1, i, npts, st, quad_failed = 0;
	struct section *sec = NULL;
	struct wing_aero *wa = NULL;
	struct groundeffect_workspace *ws = NULL;
	struct section_polar *pol = NULL;
	struct util_err err;
	char *text = NULL, buf[UTIL_ERR_STR_LEN];

	util_err_clear(&err);
	optind = 1;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		switch (c) {
		case 'a':
			airfoil = optarg;
			break;
		case 'r':
			if (opt_pos_or_inf_parse(optarg, &ar) != 0) {
				fprintf(stderr, "tank aero: --aspect-ratio: '%s' is not a positive number or inf\n", optarg);
				return 2;
			}
			if (ar != INFINITY && (ar < 0.05 || ar > 1e4)) {
				fprintf(stderr, "tank aero: --aspect-ratio: %g out of range 0.05..1e4 (or inf)\n", ar);
				return 2;
			}
			break;
		case 'h':
			if (strcmp(optarg, "inf") == 0) {
				hc = INFINITY;
			} else if (util_parse_double(optarg, &hc) != 0 || !(hc > 0.0)) {
				fprintf(stderr, "tank aero: --h-over-c: '%s' is not a positive number or inf\n", optarg);
				return 2;
			}
			break;
		case 'A':
			if (util_parse_range(optarg, &a0, &a1, &da) != 0) {
				fprintf(stderr, "tank aero: --alpha: '%s' is not A:B:STEP (deg, STEP > 0)\n", optarg);
				return 2;
			}
			if (fabs(a0) >= 45.0 || fabs(a1) >= 45.0) {
				fprintf(stderr, "tank aero: --alpha: angles must lie between -45 and 45 "
				    "deg (not either)\n");
				return 2;
			}
			break;
		case 'm':
			if (aero_method_parse(optarg, &method) != 0) {
				fprintf(stderr, "tank aero: --method: '%s' is not amiri2014 or consistent\n", optarg);
				return 2;
			}
			break;
		case 'R':
			if (util_parse_double(optarg, &re) != 0 || !(re > 0.0)) {
				fprintf(stderr, "tank aero: --reynolds: '%s' is not a positive number\n", optarg);
				return 2;
			}
			if (re < 1e2 || re > 1e10) {
				fprintf(stderr, "tank aero: --reynolds: %g out of range 1e2..1e10\n", re);
				return 2;
			}
			break;
		case 'c':
			csv = 1;
			break;
		case 'p':
			polar = optarg;
			break;
		case '?' + 256:
			usage(stdout);
			return 0;
		default:
			usage(stderr);
			return 2;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "tank aero: unexpected argument '%s'\n", argv[optind]);
		usage(stderr);
		return 2;
	}
	/* GSL's default handler aborts; failures come back as status here. */
	gsl_set_error_handler_off();
	sec = malloc(sizeof *sec);
	wa = malloc(sizeof *wa);
	ws = groundeffect_workspace_new();
	if (sec == NULL || wa == NULL || ws == NULL) {
		fprintf(stderr, "tank aero: out of memory\n");
		goto out;
	}
	/*
	 * A built-in name refused (naca99999, naca00: not NACA 4-digit codes)
	 * is a malformed option value, a usage error as a bad --alpha is; a
	 * file named by --airfoil that cannot be read or parsed is the work
	 * failing (1).  It exited 1 for both.
	 */
	st = section_builtin(airfoil, sec, &err);
	if (st < 0) {
		rc = 2;
		goto fail;
	}
	if (st == 1) {
		if ((text = util_read_file(airfoil, NULL, &err)) == NULL)
			goto fail;
		if (section_parse_text(text, airfoil, sec, &err) != 0)
			goto fail;
	}
	if (wing_aero_prepare(sec, ar, 1.0, method, wa) != 0) {
		fprintf(stderr, "tank aero: %s: section unusable\n", airfoil);
		goto out;
	}
	if (polar != NULL) {
		free(text);
		if ((text = util_read_file(polar, NULL, &err)) == NULL)
			goto fail;
		if ((pol = malloc(sizeof *pol)) == NULL) {
			fprintf(stderr, "tank aero: out of memory\n");
			goto out;
		}
		if (section_polar_parse_text(text, polar, pol, &err) != 0)
			goto fail;
		if (wing_aero_set_polar(wa, pol) != 0) {
			fprintf(stderr, "tank aero: %s: polar unusable\n", polar);
			goto out;
		}
	}
	if ((a1 - a0) / da > 100000.0) {
		/* (B - A) / STEP up to 100000 is 100001 angles: it said "more than 100000" of those */
		fprintf(stderr, "tank aero: --alpha: (B - A) / STEP is above 100000 (at most "
		    "100001 angles)\n");
		rc = 2;
		goto out;
	}
	npts = (int)floor((a1 - a0) / da + 1e-9) + 1;
	if (csv) {
		printf("alpha_deg,cl,cd,cdi,cm,cl_inf,cl_channel,sigma,method,status\n");
	} else {
		printf("# %s, AR %g, h/c %g (trailing edge), Re %.3g, method %s%s%s\n", sec->name, ar,
		    hc, re, aero_method_name(method), polar ? ", polar " : "", polar ? polar : "");
		printf("# alpha_L0 %.3f deg, a0 %.4f /rad, wing slope %.4f /rad, Cm_ac %.4f, t/c %.4f, "
		    "F(AR) %.4f\n", wa->props.alpha_l0_rad * 180.0 / M_PI, wa->props.a0_per_rad,
		    wa->slope_per_rad, wa->props.cm_ac, wa->props.thickness, wa->side_factor);
		printf("%9s %8s %8s %8s %8s %8s %10s %7s  %s\n", "alpha_deg", "cl", "cd", "cdi", "cm",
		    "cl_inf", "cl_channel", "sigma", "status");
	}
	for (i = 0; i < npts; i++) {
		struct wing_input in;
		struct wing_coeffs co;
		double a = a0 + i * da;
		char status[96], sig[32];

		in.alpha_geom_rad = in.alpha_eff_rad = a * M_PI / 180.0;
		in.h_over_c = hc;
		in.reynolds = re;
		st = wing_coeffs_eval(wa, &in, ws, &co);
		if (st == AERO_EINVAL) {
			/*
			 * The options are checked, so only the quadrature can fail
			 * here: the exact panel sum (the value it converges to)
			 * answers instead, and the row says so.
			 */
			if ((st = wing_coeffs_eval(wa, &in, NULL, &co)) == AERO_EINVAL) {
				fprintf(stderr, "tank aero: no result at alpha %g deg\n", a);
				goto out;
			}
			quad_failed = 1;
		}
		status_format(st, &co, quad_failed, status, sizeof status);
		quad_failed = 0;
		/* the 2-D section has no induced drag, so no ground factor for it */
		if (ar == INFINITY)
			snprintf(sig, sizeof sig, "-");
		else
			snprintf(sig, sizeof sig, csv ? "%.6f" : "%7.4f", co.sigma);
		if (csv)
			printf("%.6g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%s,%s\n", a, co.cl, co.cd, co.cdi,
			    co.cm, co.cl_inf, co.cl_channel, sig, aero_method_name(method), status);
		else
			printf("%9.3f %8.4f %8.5f %8.5f %8.4f %8.4f %10.4f %7s  %s\n", a, co.cl, co.cd,
			    co.cdi, co.cm, co.cl_inf, co.cl_channel, sig, status);
	}
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "tank aero: write error\n");
		goto out;
	}
	rc = 0;
	goto out;
fail:
	fprintf(stderr, "tank aero: %s\n", util_err_str(&err, buf, sizeof buf));
out:
	free(text);
	free(pol);
	free(sec);
	free(wa);
	groundeffect_workspace_free(ws);
	return rc;
}
