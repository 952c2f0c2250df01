/*
 * tests/lib_vehicle.h - the default vehicle (model/vehicles/aamv.ini under
 * $TOP, else the current directory) loaded with overrides, as `tank
 * predict --vary` loads a variant, for the model's cmocka tests.  A file
 * that does not load fails the test with the reader's message.  Include
 * after <cmocka.h>.  The caller frees the vehicle.
 */
#ifndef TOWTANK_TESTS_LIB_VEHICLE_H
#define TOWTANK_TESTS_LIB_VEHICLE_H

#include <stdio.h>
#include <stdlib.h>

#include "common/util.h"
#include "model/predict.h"

static inline struct vehicle *
test_vehicle_load(const struct vehicle_override *ov, int nov)
{
	const char *top = getenv("TOP");
	char path[512], buf[800];
	struct util_err e;
	struct vehicle *v;

	snprintf(path, sizeof(path), "%s/model/vehicles/aamv.ini", top ? top : ".");
	util_err_clear(&e);
	v = vehicle_load_with(path, ov, nov, &e);
	if (v == NULL)
		print_error("%s\n", util_err_str(&e, buf, sizeof(buf)));
	assert_non_null(v);
	return v;
}

#endif
