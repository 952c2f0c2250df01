/*
 * fuzz_ini.c - libFuzzer harness for the INI front end (common/util.c) and
 * the strict number parsers every config, vehicle and calibration key goes
 * through.  The property: any input is either accepted or refused with a
 * message; nothing crashes, leaks or reads out of bounds, and a refusal
 * names the file and a line inside the input (0 for the whole of it).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int
handler(void *u, const char *sec, const char *key, const char *val, struct util_err *e)
{
	double d;
	long l;
	int b;
	double a, z, s;

	(void)u;
	/* Exercise every strict parser on every value; refuse odd keys. */
	(void)util_parse_double(val, &d);
	(void)util_parse_long(val, &l);
	(void)util_parse_bool(val, &b);
	(void)util_parse_range(val, &a, &z, &s);
	if (strchr(key, '!') != NULL)
		return util_err_set(e, NULL, 0, key, "refused in [%s]", sec);
	return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text, msg[1024];
	struct util_err e;
	int nlines = 1;
	size_t i;

	if ((text = malloc(size + 1)) == NULL)
		return 0;
	memcpy(text, data, size);
	text[size] = '\0';
	for (i = 0; text[i] != '\0'; i++)	/* the lines the parser sees: up to a NUL */
		nlines += text[i] == '\n';
	util_err_clear(&e);
	if (util_ini_parse_string(text, "fuzz.ini", handler, NULL, &e) != 0) {
		util_err_str(&e, msg, sizeof msg);
		if (e.line < 0 || e.line > nlines || strcmp(e.file, "fuzz.ini") != 0 ||
		    e.msg[0] == '\0')
			abort();
	}
	free(text);
	return 0;
}
