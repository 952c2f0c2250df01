/*
 * fuzz_csv.c - libFuzzer harness for the CSV record reader itself
 * (common/csv.c), beyond what fuzz_plan and fuzz_response reach through
 * their callers: what towtank writes, it reads back.
 *
 * The input is a table: records separated by byte 0x01, fields by 0x00.
 * The table is written as CSV with util_csv_field (the writer of tank
 * runs, export and the report's CSV files: RFC 4180 quoting, a leading
 * = + - @ defused with an apostrophe), records ended by CRLF, then read
 * back with csv_reader_next as written (flags 0).  Properties: every
 * record reads back, field for field, as given (with the apostrophe the
 * writer adds), on the line the writer put it (line breaks inside quoted
 * fields counted), and the reader ends with 0, never an error.  A
 * record of one empty field is an empty line, which the reader reports
 * as a record of no fields.
 *
 * The same bytes are then read as CSV text themselves (0x00 as ',', 0x01
 * as a line feed), under each of the 16 combinations of the reader's
 * flags, which reaches what the writer never writes: blanks trimmed, a
 * BOM, comments, and each refusal (an unterminated quote, text after a
 * closing quote, a lone CR, more than MAXF fields).  Properties: every
 * record has 0..MAXF fields, starts on a line of the text, never before
 * the one before it, and the reader moves on (at most one record a
 * byte, and one at the end); a refusal names the text, a line of it and
 * says why.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/csv.h"
#include "common/util.h"

#define MAXF 16
#define MAXR 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

struct want {
	int nf, line;
	const char *f[MAXF];
};

/* The field as read back: the writer puts an apostrophe before = + - @. */
static int
same_field(const char *got, const char *given)
{
	if (given[0] == '=' || given[0] == '+' || given[0] == '-' || given[0] == '@') {
		if (got[0] != '\'')
			return 0;
		got++;
	}
	return strcmp(got, given) == 0;
}

/* Split in (size bytes + a final 0x01) into w; 0, or -1 past MAXR or MAXF. */
static int
table_split(char *in, size_t size, struct want *w, int *nrec)
{
	char *p = in, *end = in + size;
	int line = 1;

	*nrec = 0;
	for (;;) {
		struct want *r;

		if (*nrec == MAXR)
			return -1;
		r = &w[(*nrec)++];
		r->nf = 0;
		r->line = line;
		for (;;) {
			char *q = p;

			if (r->nf == MAXF)
				return -1;
			while (q < end && *q != '\0' && *q != '\x01')
				q++;
			r->f[r->nf++] = p;
			for (; p < q; p++)
				line += *p == '\n';
			if (q == end || *q == '\x01') {
				int last = q == end;

				*q = '\0';
				p = q + 1;
				line++;	/* the writer's CRLF */
				if (last)
					return 0;
				break;
			}
			p = q + 1;	/* the 0x00 between fields */
		}
	}
}

static void
read_raw(const uint8_t *data, size_t size, unsigned flags)
{
	char *text, *f[MAXF];
	struct csv_reader r;
	struct util_err e;
	size_t i, nrec = 0;
	int nlines = 1, prev = 1, nf, got;

	if ((text = malloc(size + 1)) == NULL)
		return;
	for (i = 0; i < size; i++) {
		text[i] = data[i] == '\0' ? ',' : data[i] == '\x01' ? '\n' : (char)data[i];
		nlines += text[i] == '\n';
	}
	text[size] = '\0';
	util_err_clear(&e);
	csv_reader_init(&r, text, "fuzz.csv", flags);
	while ((got = csv_reader_next(&r, f, MAXF, &nf, &e)) == 1) {
		if (++nrec > size + 1 || nf < 0 || nf > MAXF || r.record_line < prev ||
		    r.record_line > nlines)
			abort();
		for (i = 0; i < (size_t)nf; i++)
			(void)strlen(f[i]);	/* inside the text (ASan) */
		prev = r.record_line;
	}
	if (got < 0 && (strcmp(e.file, "fuzz.csv") != 0 || e.msg[0] == '\0' || e.line < 1 ||
	    e.line > nlines))
		abort();
	free(text);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct want w[MAXR];
	char *in = NULL, *csv = NULL, *f[MAXF];
	size_t csvlen = 0;
	struct csv_reader r;
	struct util_err e;
	FILE *out;
	int nrec, i, k, nf;
	unsigned flags;

	for (flags = 0; flags < 16; flags++)
		read_raw(data, size, flags);
	if ((in = malloc(size + 1)) == NULL)
		return 0;
	memcpy(in, data, size);
	in[size] = '\0';
	if (table_split(in, size, w, &nrec) != 0)
		goto done;
	if ((out = open_memstream(&csv, &csvlen)) == NULL)
		goto done;
	for (i = 0; i < nrec; i++) {
		for (k = 0; k < w[i].nf; k++) {
			if (k > 0)
				fputc(',', out);
			util_csv_field(out, w[i].f[k]);
		}
		fputs("\r\n", out);
	}
	if (fclose(out) != 0)
		goto done;
	util_err_clear(&e);
	csv_reader_init(&r, csv, "fuzz.csv", 0);
	for (i = 0; i < nrec; i++) {
		int empty = w[i].nf == 1 && w[i].f[0][0] == '\0';

		if (csv_reader_next(&r, f, MAXF, &nf, &e) != 1 || r.record_line != w[i].line)
			abort();
		if (nf != (empty ? 0 : w[i].nf))
			abort();
		for (k = 0; k < nf; k++)
			if (!same_field(f[k], w[i].f[k]))
				abort();
	}
	if (csv_reader_next(&r, f, MAXF, &nf, &e) != 0)
		abort();
done:
	free(csv);
	free(in);
	return 0;
}
