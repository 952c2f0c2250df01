/*
 * csv.c - the RFC 4180 record reader (see csv.h).
 *
 * The text is read once, front to back, and every field is written back
 * over the bytes it came from (a quoted field only gets shorter), so a
 * record costs no allocation and a table of any length reads in one pass.
 */
#include "common/csv.h"

#include <stdio.h>
#include <string.h>

#include "common/util.h"

static int
is_blank(char c)
{
	return c == ' ' || c == '\t';
}

/* Length of the record end at p (CRLF, LF, or a CR that ends the text), 0 if none. */
static int
record_end(const char *p)
{
	if (*p == '\n')
		return 1;
	if (*p == '\r' && (p[1] == '\n' || p[1] == '\0'))
		return p[1] == '\n' ? 2 : 1;
	return 0;
}

/*
 * A CR that ends no record, outside quotes: RFC 4180's TEXTDATA excludes
 * it.  Taken as data it glued the next line onto this one, so the row
 * after a "#...\r" comment, or after a CR in a column nobody reads, was
 * lost without a word.
 */
static const char lone_cr[] =
    "a carriage return that ends no line (lines end in LF or CRLF, not CR alone; "
    "quote a field that holds one)";

/* The error of field number n (1-based) at line. */
static int
field_err(const struct csv_reader *r, struct util_err *err, int line, int n, const char *msg)
{
	char field[32];

	snprintf(field, sizeof field, "field %d", n);
	return util_err_set(err, r->label, line, field, "%s", msg);
}

void
csv_reader_init(struct csv_reader *r, char *text, const char *label, unsigned flags)
{
	r->p = text;
	r->label = label;
	r->flags = flags;
	r->line = 1;
	r->record_line = 0;
	r->comment = 0;
	if ((flags & CSV_BOM) && strncmp(text, "\xef\xbb\xbf", 3) == 0)
		r->p += 3;
}

int
csv_reader_next(struct csv_reader *r, char **f, int max, int *nf, struct util_err *err)
{
	char *p = r->p, *w = NULL;
	int n = 0, e = 0, lf;

	*nf = 0;
	r->comment = 0;
	while ((r->flags & CSV_COMMENTS) && *p == '#') {
		char *text = p + 1, *end;

		r->record_line = r->line;
		while (*p && *p != '\n') {
			if (*p == '\r' && record_end(p) == 0)
				return util_err_set(err, r->label, r->line, NULL, "%s", lone_cr);
			p++;
		}
		end = p;
		if (*p == '\n') {
			p++;
			r->line++;
		}
		if (!(r->flags & CSV_COMMENT_TEXT))
			continue;
		if (max < 1)
			return util_err_set(err, r->label, r->record_line, NULL,
			    "more than %d fields", max);
		if (end > text && end[-1] == '\r')
			end--;
		*end = '\0';	/* p is already past it */
		f[0] = text;
		*nf = 1;
		r->comment = 1;
		r->p = p;
		return 1;
	}
	if (*p == '\0') {
		r->p = p;
		return 0;
	}
	r->record_line = r->line;
	if ((e = record_end(p)) != 0) {
		r->p = p + e;
		r->line++;
		return 1;
	}
	for (;;) {
		if (n == max)
			return util_err_set(err, r->label, r->line, NULL, "more than %d fields", max);
		if (r->flags & CSV_TRIM)
			while (is_blank(*p))
				p++;
		if (*p == '"') {
			int open_line = r->line;

			f[n++] = w = ++p;
			for (;;) {
				if (*p == '\0')
					return field_err(r, err, open_line, n, "unterminated quote");
				if (*p == '"') {
					if (p[1] != '"')
						break;
					p++;
				} else if (*p == '\n') {
					r->line++;
				}
				*w++ = *p++;
			}
			p++;	/* the closing quote */
			*w = '\0';
			if (r->flags & CSV_TRIM)
				while (is_blank(*p))
					p++;
			if (*p == ',') {
				p++;
				continue;
			}
			e = record_end(p);
			if (*p == '\0' || e != 0)
				break;
			return field_err(r, err, r->line, n, "text after the closing quote");
		}
		f[n++] = p;
		while (*p != '\0' && *p != ',' && record_end(p) == 0) {
			if (*p == '\r')
				return field_err(r, err, r->line, n, lone_cr);
			p++;
		}
		w = p;
		if (r->flags & CSV_TRIM)
			while (w > f[n - 1] && is_blank(w[-1]))
				w--;
		e = *p == ',' ? 0 : record_end(p);
		if (*p == ',') {
			*w = '\0';
			p++;
			continue;
		}
		break;
	}
	/*
	 * p is at the record's end: e bytes of line break, 0 at the end of the
	 * text.  Only now is the field's end written, which may be *p itself.
	 */
	lf = e == 2 || (e == 1 && *p == '\n');
	if (n > 0 && w != NULL)
		*w = '\0';
	r->p = p + e;
	if (lf)
		r->line++;
	*nf = n;
	return 1;
}

int
csv_header_columns(char *const *f, int nf, const char *const *want, int nwant, int *col,
    const char *label, int line, struct util_err *err)
{
	int i, k;

	for (k = 0; k < nwant; k++)
		col[k] = -1;
	for (i = 0; i < nf; i++)
		for (k = 0; k < nwant; k++)
			if (strcmp(f[i], want[k]) == 0) {
				if (col[k] >= 0)
					return util_err_set(err, label, line, want[k],
					    "column given twice");
				col[k] = i;
			}
	return 0;
}
