/*
 * fuzz_polar.c - libFuzzer harness for measured-polar text
 * (section_polar_parse_text, model/section_polar.c) and what a wing does
 * with an accepted polar: the least-squares properties and the drag
 * lookup must be finite for any text the parser accepts, and a refusal
 * names the file and says why.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/aero.h"
#include "model/section.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct section_polar *p = malloc(sizeof *p);
	struct section_props pr = { 0 };
	struct util_err e;
	char *text = malloc(size + 1);
	double cd;
	int i;

	if (p == NULL || text == NULL)
		goto out;
	memcpy(text, data, size);
	text[size] = '\0';
	util_err_clear(&e);
	if (section_polar_parse_text(text, "fuzz.txt", p, &e) != 0) {
		if (strcmp(e.file, "fuzz.txt") != 0 || e.msg[0] == '\0')
			abort();
	} else {
		if (section_polar_props(p, &pr) != 0 || !isfinite(pr.a0_per_rad) ||
		    !isfinite(pr.alpha_l0_rad) || !(pr.a0_per_rad > 0.0))
			abort();
		for (i = -20; i <= 20; i++)
			if (section_polar_cd(p, i * M_PI / 90.0, &cd) == AERO_EINVAL || !isfinite(cd))
				abort();
	}
out:
	free(text);
	free(p);
	return 0;
}
