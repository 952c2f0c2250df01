/*
 * bench_model.c - how long the prediction model takes, for make bench:
 * one coupled equilibrium point, a 100-point speed sweep (what `tank
 * predict` and the report's prediction lines call), and a parametric
 * sweep (a family of vehicles varying one key, as `tank predict --vary`).
 *
 * Each figure is repeated and reported as median, min and max; the
 * machine is shared, so the spread is part of the answer.  A point is
 * timed on its own (CLOCK_MONOTONIC around one predict_point_at call:
 * the clock costs tens of ns against microseconds of work).  The sweep
 * and the parametric sweep are timed whole.  Results that depend on no
 * input would let the compiler drop the work, so every result feeds a
 * checksum that is printed.
 *
 * usage: bench_model VEHICLE.ini [REPS [POINT_CALLS]]   (defaults 30, 2000)
 * REPS 0 times the point only (make bench runs that under callgrind to
 * count the instructions of one point, a figure the machine's load does
 * not move).
 * Output, one figure a line: KEY MEDIAN MIN MAX N UNIT, then "note TEXT"
 * lines saying what was timed (statuses of the points).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/predict.h"
#include "model/vehicle.h"

#define SWEEP_N 100
#define PARAM_VALUES 10

static int
cmp_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Sorts v. */
static void
put(const char *key, double *v, int n, double mult, const char *unit)
{
	double med;

	qsort(v, (size_t)n, sizeof *v, cmp_d);
	med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
	printf("%s %.6g %.6g %.6g %d %s\n", key, med * mult, v[0] * mult, v[n - 1] * mult, n, unit);
}

/* Statuses of a sweep as "ok 72, out_of_range 28". */
static void
status_note(const char *what, const struct predict_point *pts, int n)
{
	int count[8] = { 0 }, i, s;
	const char *sep = "";

	for (i = 0; i < n; i++) {
		s = pts[i].status + 1;	/* EINVAL -1 .. AIRBORNE 3 */
		if (s >= 0 && s < 8)
			count[s]++;
	}
	printf("note %s:", what);
	for (s = 0; s < 8; s++)
		if (count[s] > 0) {
			printf("%s %s %d", sep, predict_status_name(s - 1), count[s]);
			sep = ",";
		}
	printf("\n");
}

int
main(int argc, char **argv)
{
	struct util_err err;
	struct vehicle *v = NULL;
	struct predict_opts o;
	struct predict_point pt, *pts = NULL;
	double speeds[SWEEP_N], *t = NULL, sum = 0.0, t0, v_pt;
	static const double mass_kg[PARAM_VALUES] = {
		5000, 5400, 5800, 6200, 6600, 7000, 7400, 7800, 8200, 8600
	};
	char eb[768], mbuf[PARAM_VALUES][32];
	long reps = 30, calls = 2000;
	int i, k, r, rc = 1, bad = 0;

	util_err_clear(&err);
	if (argc < 2 || argc > 4 || (argc >= 3 && (util_parse_long(argv[2], &reps) != 0 ||
	    reps < 0 || reps > 100000)) || (argc == 4 && (util_parse_long(argv[3], &calls) != 0 ||
	    calls < 1 || calls > 10000000))) {
		fprintf(stderr, "usage: bench_model VEHICLE.ini [REPS [POINT_CALLS]]\n");
		return 2;
	}
	if ((v = vehicle_load(argv[1], &err)) == NULL) {
		fprintf(stderr, "bench_model: %s\n", util_err_str(&err, eb, sizeof eb));
		return 1;
	}
	predict_opts_default(&o);
	t = malloc(sizeof *t * (size_t)(calls > reps ? calls : reps));
	pts = malloc(sizeof *pts * SWEEP_N * PARAM_VALUES);
	if (t == NULL || pts == NULL) {
		fprintf(stderr, "bench_model: out of memory\n");
		goto out;
	}

	/* One point: full scale at Fn_vol 3, planing, where the coupled
	 * trim/heave equilibrium iterates (the costly regime). */
	v_pt = vehicle_speed_at_fn(v, PREDICT_FULL, 3.0);
	for (i = 0; i < calls; i++) {
		t0 = util_mono_s();
		bad |= predict_point_at(v, PREDICT_FULL, v_pt, &o, &pt) < 0;
		t[i] = util_mono_s() - t0;
		sum += pt.r_over_w;
	}
	put("model_point_us", t, (int)calls, 1e6, "us");
	{
		/* the same solve, for its count of the wings' calls */
		struct equilibrium_result er;

		bad |= equilibrium_planing(v, &v->full, v_pt, v->full.density_kgpm3,
		    v->full.viscosity_m2ps, o.tol_trim_rad, o.max_iter, &er) < 0;
		printf("note point: full scale, Fn_vol 3 (%.3f m/s), phase %s, status %s, %d iterations "
		    "(%d calls of the wings), aero lift %.0f N of weight %.0f N\n", v_pt,
		    pt.phase ? pt.phase : "?", predict_status_name(pt.status), pt.iterations,
		    er.aero_calls, pt.aero_lift_n, pt.weight_n);
	}

	if (reps == 0) {		/* the point only (make bench counts its instructions) */
		rc = bad;
		goto out;
	}

	/* 100-point sweep, Fn_vol 0.1 .. 10 (as tank predict --fn 0.1:10:0.1) */
	for (i = 0; i < SWEEP_N; i++)
		speeds[i] = vehicle_speed_at_fn(v, PREDICT_FULL, 0.1 * (i + 1));
	for (r = 0; r < reps; r++) {
		t0 = util_mono_s();
		if (predict_sweep(v, PREDICT_FULL, speeds, SWEEP_N, &o, pts) != 0)
			bad = 1;
		t[r] = util_mono_s() - t0;
		sum += pts[SWEEP_N / 2].r_over_w;
	}
	put("sweep100_ms", t, (int)reps, 1e3, "ms");
	for (r = 0; r < reps; r++)
		t[r] = t[r] / SWEEP_N;
	put("sweep_point_us", t, (int)reps, 1e6, "us");
	status_note("sweep, full scale, Fn_vol 0.1..10", pts, SWEEP_N);

	/* Parametric sweep: 10 masses x 100 speeds, each vehicle built from the
	 * file with the override (as tank predict --vary hull.mass_kg=...). */
	for (k = 0; k < PARAM_VALUES; k++)
		snprintf(mbuf[k], sizeof mbuf[k], "%g", mass_kg[k]);
	for (r = 0; r < reps; r++) {
		t0 = util_mono_s();
		for (k = 0; k < PARAM_VALUES; k++) {
			struct vehicle_override ov = { "hull.mass_kg", mbuf[k] };
			struct vehicle *vk = vehicle_load_with(argv[1], &ov, 1, &err);

			if (vk == NULL) {
				fprintf(stderr, "bench_model: %s\n", util_err_str(&err, eb, sizeof eb));
				goto out;
			}
			if (predict_sweep(vk, PREDICT_FULL, speeds, SWEEP_N, &o, pts + k * SWEEP_N) != 0)
				bad = 1;
			vehicle_free(vk);
		}
		t[r] = (double)(SWEEP_N * PARAM_VALUES) / (util_mono_s() - t0);
		sum += pts[SWEEP_N * PARAM_VALUES - 1].r_over_w;
	}
	put("param_sweep_points_per_s", t, (int)reps, 1.0, "points/s");
	status_note("parametric, mass 5000..8600 kg x 100 speeds", pts, SWEEP_N * PARAM_VALUES);
	printf("note checksum %.9g\n", sum);
	if (bad) {
		fprintf(stderr, "bench_model: a point was refused as bad input\n");
		goto out;
	}
	rc = 0;
out:
	free(t);
	free(pts);
	vehicle_free(v);
	return rc;
}
