/*
 * test_csv.c - the common CSV record reader (common/csv.c) that tank plan
 * and the sim's response table both read with.  The cases are the
 * examples of RFC 4180 ("Common Format and MIME Type for Comma-Separated
 * Values (CSV) Files", Y. Shafranovich, 2005), section 2, rules 1-7, and
 * its ABNF; then the error reports (file, line, field) and the flags.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/csv.h"
#include "common/util.h"

#define MAXF 8

/*
 * Read every record of text (flags as given) into one string: fields
 * joined by '|', a record as "LINE:f|f|f" ("LINE#:text" for a comment
 * CSV_COMMENT_TEXT returns), records separated by ';'.  An
 * error ends the string with "!" and the reader's message.
 */
static void
read_all(const char *text, unsigned flags, char *out, size_t len)
{
	struct csv_reader r;
	struct util_err e;
	char *buf = strdup(text), *f[MAXF], ebuf[700];
	int nf, got, i;

	assert_non_null(buf);
	out[0] = '\0';
	util_err_clear(&e);
	csv_reader_init(&r, buf, "t.csv", flags);
	while ((got = csv_reader_next(&r, f, MAXF, &nf, &e)) == 1) {
		char rec[32];

		snprintf(rec, sizeof rec, "%s%d%s:", out[0] ? ";" : "", r.record_line,
		    r.comment ? "#" : "");
		util_str_append(out, len, NULL, rec);
		for (i = 0; i < nf; i++) {
			if (i > 0)
				util_str_append(out, len, NULL, "|");
			util_str_append(out, len, NULL, f[i]);
		}
	}
	if (got < 0) {
		util_str_append(out, len, NULL, "!");
		util_str_append(out, len, NULL, util_err_str(&e, ebuf, sizeof ebuf));
	}
	free(buf);
}

static void
check(const char *text, unsigned flags, const char *want)
{
	char out[512];

	read_all(text, flags, out, sizeof out);
	if (strcmp(out, want) != 0)
		fail_msg("input \"%s\" flags %u:\n  got  \"%s\"\n  want \"%s\"", text, flags, out,
		    want);
}

/* 2.1: one record a line, ended by CRLF; 2.2: the last line break is optional */
static void
rfc4180_records_and_line_breaks(void **state)
{
	check("aaa,bbb,ccc\r\nzzz,yyy,xxx\r\n", 0, "1:aaa|bbb|ccc;2:zzz|yyy|xxx");
	check("aaa,bbb,ccc\r\nzzz,yyy,xxx", 0, "1:aaa|bbb|ccc;2:zzz|yyy|xxx");
	/* a bare LF as Unix tools write it, and a CR that ends the text */
	check("aaa,bbb\nzzz,yyy\r", 0, "1:aaa|bbb;2:zzz|yyy");
	/*
	 * Only CRLF, LF or a final CR end a record, and the ABNF's TEXTDATA
	 * has no CR: one alone outside quotes is an error, never data (taken
	 * as data it joined the next line to this one, and a row after a CR
	 * in a column nobody reads, or after a "#...\r" comment, was lost).
	 */
	check("a\rb,c\r\n", 0, "!t.csv:1: field 1: a carriage return that ends no line "
	    "(lines end in LF or CRLF, not CR alone; quote a field that holds one)");
	check("x\n1,ok\r2,ok\n", 0, "1:x!t.csv:2: field 2: a carriage return that ends no line "
	    "(lines end in LF or CRLF, not CR alone; quote a field that holds one)");
	check("x\n#c\r2,ok\n", CSV_COMMENTS, "1:x!t.csv:2: a carriage return that ends no line "
	    "(lines end in LF or CRLF, not CR alone; quote a field that holds one)");
	check("x\n#c\r2,ok\n", CSV_COMMENTS | CSV_COMMENT_TEXT, "1:x!t.csv:2: a carriage return "
	    "that ends no line (lines end in LF or CRLF, not CR alone; quote a field that holds one)");
	check("\"a\rb\",c\r\n#c\r\n#d\r", CSV_COMMENTS, "1:a\rb|c");
	/* an empty line is a record of no fields (the callers skip it) */
	check("a\r\n\r\nb\n\nc", 0, "1:a;2:;3:b;4:;5:c");
	check("", 0, "");
}

/*
 * 2.3: the header has the record's format; 2.4: spaces are part of a
 * field, and the ABNF (field = escaped / non-escaped, non-escaped =
 * *TEXTDATA) allows an empty field, so "a," is two fields and ",," three.
 */
static void
rfc4180_header_spaces_empty_fields(void **state)
{
	check("field_name,field_name,field_name\r\naaa,bbb,ccc\r\n", 0,
	    "1:field_name|field_name|field_name;2:aaa|bbb|ccc");
	check(" a , b \r\n", 0, "1: a | b ");
	check("a,\r\n,,\r\n", 0, "1:a|;2:||");
	/* CSV_TRIM (tank plan): blanks around fields and quotes are dropped */
	check(" a ,\tb\t, \"c d\" \r\n", CSV_TRIM, "1:a|b|c d");
}

/* 2.5: fields may be quoted; 2.6: quoted commas and CRLF are data; 2.7: "" is a quote */
static void
rfc4180_quoted_fields(void **state)
{
	check("\"aaa\",\"bbb\",\"ccc\"\r\nzzz,yyy,xxx", 0, "1:aaa|bbb|ccc;2:zzz|yyy|xxx");
	check("\"aaa\",\"b,bb\",\"ccc\"\r\n", 0, "1:aaa|b,bb|ccc");
	/* the record after a field holding CRLF starts on line 3 */
	check("\"aaa\",\"b\r\nbb\",\"ccc\"\r\nzzz,yyy,xxx\r\n", 0,
	    "1:aaa|b\r\nbb|ccc;3:zzz|yyy|xxx");
	check("\"aaa\",\"b\"\"bb\",\"ccc\"\r\n", 0, "1:aaa|b\"bb|ccc");
	check("\"\",\"\"\"\"\r\n", 0, "1:|\"");
	/* a quote inside an unquoted field is taken as data, as both readers always did */
	check("a\"b,c\r\n", 0, "1:a\"b|c");
	/* strict: a space before the quote makes the field unquoted (2.4) */
	check(" \"a\",b\r\n", 0, "1: \"a\"|b");
}

/* The byte-order mark of UTF-8 (U+FEFF as EF BB BF, Unicode 15.0 section 23.8): Excel's "CSV UTF-8". */
static void
bom_and_comments(void **state)
{
	check("\xef\xbb\xbfrun,speed_mps\r\n1,2\r\n", CSV_BOM, "1:run|speed_mps;2:1|2");
	/* without the flag it is the first field's bytes */
	check("\xef\xbb\xbfrun\r\n", 0, "1:\xef\xbb\xbfrun");
	check("\xef\xbb\xbf# c\r\nrun\r\n", CSV_BOM | CSV_COMMENTS, "2:run");
	check("# note\r\na,b\r\n#x\r\nc\r\n", CSV_COMMENTS, "2:a|b;4:c");
	check("# note\r\na\r\n", 0, "1:# note;2:a");
	/* a '#' that starts a line inside a quoted field is data */
	check("\"a\n#b\",c\n", CSV_COMMENTS, "1:a\n#b|c");
}

/*
 * CSV_COMMENT_TEXT (the calibration points file's "# key = value"
 * header): a comment comes back as one field, the text after '#' without
 * its line end, quotes and commas in it as they are; other records as
 * without the flag.
 */
static void
comment_text(void **state)
{
	check("\xef\xbb\xbf# unit = N,,\r\na,b\r\n#\r\n# say \"x, y\r\nc", CSV_BOM | CSV_COMMENTS |
	    CSV_COMMENT_TEXT, "1#: unit = N,,;2:a|b;3#:;4#: say \"x, y;5:c");
	check("#a\n#b\r", CSV_COMMENTS | CSV_COMMENT_TEXT, "1#:a;2#:b");
	/* a '#' not at the record's start is data, and without CSV_COMMENTS the flag does nothing */
	check(" #a,b\n", CSV_TRIM | CSV_COMMENTS | CSV_COMMENT_TEXT, "1:#a|b");
	check("#a\n", CSV_COMMENT_TEXT, "1:#a");
}

/* Errors name the file, the line and the 1-based field. */
static void
errors_name_line_and_field(void **state)
{
	/* an unterminated quote at the end of the text: the line it opened on */
	check("a,b\r\nc,\"d\r\ne\r\n", 0, "1:a|b!t.csv:2: field 2: unterminated quote");
	check("\"", 0, "!t.csv:1: field 1: unterminated quote");
	/* strict: nothing may follow the closing quote but ',' or the record's end */
	check("a\r\n\"b\"c,d\r\n", 0, "1:a!t.csv:2: field 1: text after the closing quote");
	check("\"b\" ,d\r\n", 0, "!t.csv:1: field 1: text after the closing quote");
	check("\"b\" ,d\r\n", CSV_TRIM, "1:b|d");
	check("\"b\" x\r\n", CSV_TRIM, "!t.csv:1: field 1: text after the closing quote");
	/* the line counts the line breaks inside a quoted field */
	check("\"a\r\nb\r\nc\"x\r\n", 0, "!t.csv:3: field 1: text after the closing quote");
	check("1,2,3,4,5,6,7,8\n1,2,3,4,5,6,7,8,9\n", 0,
	    "1:1|2|3|4|5|6|7|8!t.csv:2: more than 8 fields");
}

/* A header's columns by name: order free, others ignored, a wanted one twice refused. */
static void
header_columns(void **state)
{
	static const char *const want[3] = { "speed_mps", "r_total_n", "note" };
	char *f[4] = { "x", "r_total_n", "speed_mps", "y" };
	int col[3];
	struct util_err e;

	util_err_clear(&e);
	assert_int_equal(csv_header_columns(f, 4, want, 3, col, "t.csv", 2, &e), 0);
	assert_int_equal(col[0], 2);
	assert_int_equal(col[1], 1);
	assert_int_equal(col[2], -1);
	f[3] = "speed_mps";
	assert_int_equal(csv_header_columns(f, 4, want, 3, col, "t.csv", 2, &e), -1);
	assert_int_equal(e.line, 2);
	assert_string_equal(e.field, "speed_mps");
	assert_non_null(strstr(e.msg, "given twice"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(rfc4180_records_and_line_breaks),
		cmocka_unit_test(rfc4180_header_spaces_empty_fields),
		cmocka_unit_test(rfc4180_quoted_fields),
		cmocka_unit_test(bom_and_comments),
		cmocka_unit_test(comment_text),
		cmocka_unit_test(errors_name_line_and_field),
		cmocka_unit_test(header_columns),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
