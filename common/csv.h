/*
 * csv.h - the one RFC 4180 record reader behind every CSV towtank reads
 * (tank plan's run list, the sim source's response table), so their
 * quoting, line ends and error reports cannot drift apart.
 *
 * A record is fields separated by ',' and ended by CRLF, LF or the end of
 * the text (RFC 4180 section 2.1; a lone LF is taken as well, as every
 * Unix tool writes it).  A field may be enclosed in double quotes (2.5);
 * inside them ',' and line breaks are data (2.6) and "" is one quote
 * (2.7).  An unquoted field is taken as it is, a '"' inside it included;
 * a CR that ends no record outside quotes is an error (the ABNF's TEXTDATA
 * has none), in a comment too.
 * Errors name the label, the line and the 1-based field ("field 4").
 */
#ifndef TOWTANK_CSV_H
#define TOWTANK_CSV_H

struct util_err;

/*
 * Blanks (space, tab) around a field and around its quotes are dropped:
 * what hand-edited files and "a, b" need.  Without it spaces are part of
 * the field (RFC 4180 section 2.4) and only ',' or the record's end may
 * follow a closing quote.
 */
#define CSV_TRIM 0x1u
/* A UTF-8 byte-order mark at the start of the text is skipped (Excel's "CSV UTF-8"). */
#define CSV_BOM 0x2u
/* A record whose first byte is '#' is a comment, skipped to the end of its line. */
#define CSV_COMMENTS 0x4u
/*
 * With CSV_COMMENTS: a comment is not skipped but returned, as a record of
 * one field, the text after the '#' to the line's end (the CR of a CRLF
 * dropped), with r->comment set; for readers whose comments carry data
 * (the calibration points file's "# key = value" header).
 */
#define CSV_COMMENT_TEXT 0x8u

struct csv_reader {
	char *p;		/* next byte to read */
	const char *label;	/* names the text in errors */
	unsigned flags;
	int line;		/* 1-based line of p */
	int record_line;	/* line where the record csv_reader_next returned starts */
	int comment;		/* that record is a comment (CSV_COMMENT_TEXT) */
};

/*
 * Read records out of text (NUL-terminated; the fields are cut out of it
 * in place, so it must stay alive and unchanged while they are used).
 * flags: CSV_TRIM | CSV_BOM | CSV_COMMENTS [| CSV_COMMENT_TEXT] or 0 for
 * RFC 4180 as written.
 */
void csv_reader_init(struct csv_reader *r, char *text, const char *label, unsigned flags);
/*
 * The next record: 1 with its fields in f[0..*nf-1] (NUL-terminated,
 * quotes removed) and its first line in r->record_line; 0 at the end of
 * the text; -1 with err naming label, line and field (an unterminated
 * quote: the line it opened on; more than max fields; text after a
 * closing quote).  An empty line is a record of no fields (*nf == 0),
 * which callers usually skip.  After -1 the reader must not be used again.
 */
int csv_reader_next(struct csv_reader *r, char **f, int max, int *nf, struct util_err *err);
/*
 * A header record's columns by name: col[k] is the field of want[k]
 * (want has nwant names), -1 when it is not there; fields named nothing
 * wanted are ignored.  -1 with err naming label, line and the column when
 * a wanted name is given twice (the last one would silently win), col
 * then undefined; which columns are required is the caller's rule.
 */
int csv_header_columns(char *const *f, int nf, const char *const *want, int nwant, int *col,
    const char *label, int line, struct util_err *err);

#endif
