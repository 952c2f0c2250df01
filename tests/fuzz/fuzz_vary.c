/*
 * fuzz_vary.c - libFuzzer harness for `tank predict --vary KEY=V1,V2,...`:
 * the split of the option (common/opt.c, opt_vary_split) and each value
 * applied to the default vehicle as an override (model/vehicle.c,
 * vehicle_load_text with a vehicle_override), the path a parametric study
 * takes from the command line into the model.
 *
 * Properties: a refused split says why; an accepted one gives a non-empty
 * KEY without '=' and 1..MAX values, each non-empty and free of ',', one
 * for every comma-separated field (none skipped: "4500,,7500" is refused); a
 * refused override names the vehicle and a message; an accepted vehicle
 * has the finite, positive principal dimensions fuzz_vehicle asks of a
 * file.  The input is the option's text (up to the first NUL).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/opt.h"
#include "common/util.h"
#include "model/predict.h"
#include "model/vehicle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_VARY 32	/* tank predict's */
#define VEHICLE "model/vehicles/aamv.ini"

static char *aamv;

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *spec, *key = NULL, *vals[MAX_VARY], msg[4096];
	struct util_err e;
	int n = -1, i, nfield = 1;
	const char *p;

	if (aamv == NULL && (aamv = util_read_file(VEHICLE, NULL, &e)) == NULL)
		abort();	/* run from the top of the tree, as make test does */
	if ((spec = malloc(size + 1)) == NULL)
		return 0;
	memcpy(spec, data, size);
	spec[size] = '\0';
	msg[0] = '\0';
	for (p = strchr(spec, '='); p != NULL && (p = strchr(p + 1, ',')) != NULL; )
		nfield++;
	if (opt_vary_split(spec, &key, vals, MAX_VARY, &n, msg, sizeof msg) != 0) {
		if (msg[0] == '\0')
			abort();
		goto out;
	}
	if (key == NULL || key[0] == '\0' || strchr(key, '=') != NULL || n < 1 || n > MAX_VARY ||
	    n != nfield)
		abort();
	for (i = 0; i < n; i++) {
		struct vehicle_override ov = { key, vals[i] };
		struct vehicle *v;

		if (vals[i][0] == '\0' || strchr(vals[i], ',') != NULL)
			abort();
		util_err_clear(&e);
		if ((v = vehicle_load_text(aamv, VEHICLE, "model/vehicles", &ov, 1, &e)) == NULL) {
			if (strcmp(e.file, VEHICLE) != 0 || e.msg[0] == '\0')
				abort();
			continue;
		}
		if (!(v->full.hull.length_m > 0) || !(v->full.hull.mass_kg > 0) ||
		    !isfinite(v->scale) || !(v->model.hull.length_m > 0) ||
		    !isfinite(v->model.hull.mass_kg) ||
		    !isfinite(vehicle_speed_at_fn(v, PREDICT_FULL, 3.0)))
			abort();
		vehicle_free(v);
	}
out:
	free(spec);
	return 0;
}
