/*
 * test_util.c - the shared helpers: strict number parsing, error records,
 * the INI front end's file:line:key reporting, the escapers that keep
 * user text from running anything in gnuplot, HTML or a spreadsheet, and
 * common/opt.c's command-line values (A:B:STEP, inf, KEY=V1,V2,...).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/opt.h"
#include "common/util.h"

static void
test_parse_double(void **state)
{
	double v = 42.0;

	assert_int_equal(util_parse_double(" 1.5e3 ", &v), 0);
	assert_true(v == 1500.0);
	v = 42.0;
	assert_int_equal(util_parse_double("1.5x", &v), -1);
	assert_int_equal(util_parse_double("", &v), -1);
	assert_int_equal(util_parse_double("nan", &v), -1);
	assert_int_equal(util_parse_double("inf", &v), -1);
	assert_int_equal(util_parse_double("1e999", &v), -1);
	/* strtod's hexadecimal forms (16, 8, 255) are not numbers here */
	assert_int_equal(util_parse_double("0x10", &v), -1);
	assert_int_equal(util_parse_double(" -0X1p3", &v), -1);
	assert_int_equal(util_parse_double("0xff ", &v), -1);
	assert_true(v == 42.0); /* untouched on error */
	/* what was accepted stays accepted: signs, exponents, blanks */
	assert_int_equal(util_parse_double("\t-2.5E-2 ", &v), 0);
	assert_true(v == -0.025);
	assert_int_equal(util_parse_double("+.5e+1", &v), 0);
	assert_true(v == 5.0);
	assert_int_equal(util_parse_long("0x10", &(long){ 0 }), -1);
}

/*
 * util_parse_long as util_parse_double reads: blanks either side, nothing
 * else, decimal only; and both refuse NULL and a field of blanks alone,
 * leaving *out untouched.
 */
static void
test_parse_long(void **state)
{
	long l = 42;
	double v = 42.0;

	assert_int_equal(util_parse_long(" 1500 ", &l), 0);
	assert_true(l == 1500);
	assert_int_equal(util_parse_long("\t-7\n", &l), 0);
	assert_true(l == -7);
	assert_int_equal(util_parse_long("+3", &l), 0);
	assert_true(l == 3);
	l = 42;
	assert_int_equal(util_parse_long(NULL, &l), -1);
	assert_int_equal(util_parse_long("", &l), -1);
	assert_int_equal(util_parse_long(" \t ", &l), -1);
	assert_int_equal(util_parse_long("4x", &l), -1);
	assert_int_equal(util_parse_long("1.5", &l), -1);
	assert_int_equal(util_parse_long("- 4", &l), -1);
	/* 2^64: past any long (ERANGE) */
	assert_int_equal(util_parse_long("18446744073709551616", &l), -1);
	assert_true(l == 42); /* untouched on error */
	assert_int_equal(util_parse_double(NULL, &v), -1);
	assert_int_equal(util_parse_double(" \t ", &v), -1);
	assert_true(v == 42.0);
}

static void
test_parse_range(void **state)
{
	double a, b, s;

	assert_int_equal(util_parse_range("0:4:0.3", &a, &b, &s), 0);
	assert_true(a == 0 && b == 4 && s == 0.3);
	assert_int_equal(util_parse_range("4:0:0.3", &a, &b, &s), -1);
	assert_int_equal(util_parse_range("0:4:0", &a, &b, &s), -1);
	assert_int_equal(util_parse_range("0:4", &a, &b, &s), -1);
}

struct kv {
	int n;
};

static int
handler(void *u, const char *sec, const char *key, const char *val, struct util_err *e)
{
	struct kv *kv = u;
	double d;

	kv->n++;
	if (strcmp(key, "speed_mps") == 0 && util_parse_double(val, &d) != 0)
		return util_err_set(e, NULL, 0, key, "not a number: '%s'", val);
	return 0;
}

/*
 * Run start times as the database stores them (util_utc_iso's form) read
 * back to their seconds; anything else is NAN, not a moment made up by
 * timegm's normalisation.  1767225600 is 2026-01-01T00:00:00Z: 56 years of
 * 365 days plus the 14 leap days 1972..2024, times 86400 s.
 */
static void
test_utc_parse(void **state)
{
	static const char *const bad[] = {
		"-999--9-01T00:00:00Z",	/* a year before 0 via a month of -9 */
		"2026-13-01T00:00:00Z", "2026-02-30T00:00:00Z", "2026-+1-05T00:00:00Z",
		"2026- 1-05T00:00:00Z", "2026-01-01T24:00:00Z", "2026-01-01T00:60:00Z",
		"2026-01-01T00:00:60Z",
		"0026-12-12T09:30:00Z",	/* util_utc_iso would write it back as 26-12-12 */
		"2026-01-01 00:00:00Z", "2026-01-01T00:00", "",
	};
	char iso[64];
	size_t i;

	(void)state;
	assert_true(util_utc_parse("2026-01-01T00:00:00.000Z") == 1767225600.0);
	assert_true(util_utc_parse("2026-01-01T00:00:00Z") == 1767225600.0);
	util_utc_iso(1767225600.0 + 86400.0 * 59 + 3723.25, iso, sizeof iso);
	assert_string_equal(iso, "2026-03-01T01:02:03.250Z");
	assert_true(util_utc_parse(iso) == 1767225600.0 + 86400.0 * 59 + 3723.0);
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		if (!isnan(util_utc_parse(bad[i])))
			fail_msg("'%s' read as a time", bad[i]);
	}
}

/*
 * Times past 2038-01-19T03:14:07Z, the last second a 32-bit time_t holds:
 * a board with Debian's i386 (or armhf) ABI reads and writes them only
 * when the build asks glibc for a 64-bit time_t (config.mk's CSTD); with
 * a 32-bit one timegm gave -1 (1969-12-31T23:59:59, taken as a real
 * time) and util_utc_iso's conversion of 2^31 s was out of range.
 * 2147483648 s is 2^31; 4107542400 s is 2100-03-01T00:00:00Z, 47541 days
 * on from 1970 (130 years of 365 days, the 32 leap days 1972..2096, 2100
 * none by the century rule, then 31 + 28), times 86400 s.
 */
static void
test_utc_past_2038(void **state)
{
	char iso[64];

	(void)state;
	assert_true(util_utc_parse("2038-01-19T03:14:07Z") == 2147483647.0);
	assert_true(util_utc_parse("2038-01-19T03:14:08Z") == 2147483648.0);
	assert_true(util_utc_parse("2100-03-01T00:00:00Z") == 4107542400.0);
	assert_true(isnan(util_utc_parse("2100-02-29T00:00:00Z")));
	util_utc_iso(2147483648.5, iso, sizeof iso);
	assert_string_equal(iso, "2038-01-19T03:14:08.500Z");
	util_utc_iso(4107542400.0 - 1.0, iso, sizeof iso);
	assert_string_equal(iso, "2100-02-28T23:59:59.000Z");
}

static void
test_ini_error_names_line_and_key(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };
	char buf[512];
	const char *text = "[run]\n# comment\nnote = x\nspeed_mps = fast\n";

	assert_int_equal(util_ini_parse_string(text, "plan.ini", handler, &kv, &e), -1);
	assert_int_equal(e.line, 4);
	assert_string_equal(e.field, "speed_mps");
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "plan.ini:4: speed_mps: not a number: 'fast'");

	assert_int_equal(util_ini_parse_string("[a]\nnovalue\n", "x.ini", handler, &kv, &e), -1);
	assert_int_equal(e.line, 2);
}

/*
 * A syntax error above a refused key: inih returns the first error line
 * (3), and the message must be that line's (a syntax error), not the
 * refused key's of line 5, which line 3 does not hold.  The refused key
 * above a syntax error keeps its own message.
 */
static void
test_ini_syntax_error_before_bad_key(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };
	char buf[512];

	assert_int_equal(util_ini_parse_string("[run]\nnote = x\nno equals here\n\n"
	    "speed_mps = fast\n", "p.ini", handler, &kv, &e), -1);
	assert_int_equal(e.line, 3);
	assert_string_equal(e.field, "");
	assert_non_null(strstr(util_err_str(&e, buf, sizeof buf), "p.ini:3: syntax error"));

	assert_int_equal(util_ini_parse_string("[run]\nspeed_mps = fast\nno equals here\n",
	    "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:2: speed_mps: not a number: 'fast'");

	/* a [section without its ']' is a syntax error too */
	assert_int_equal(util_ini_parse_string("[run\nspeed_mps = fast\n", "p.ini", handler, &kv,
	    &e), -1);
	assert_int_equal(e.line, 1);
	assert_non_null(strstr(util_err_str(&e, buf, sizeof buf), "p.ini:1: syntax error"));
}

/*
 * Lines as inih reads them.  inih's own string reader handed a line
 * longer than its buffer (200 bytes with the NUL, Debian 12's libinih)
 * over in two pieces and counted both: a 199-character line put every
 * later error one line low.  The text was scanned again for a key's line
 * by rules of its own: a value's indented continuation line was taken for
 * a key or a header, and line 1's byte-order mark hid the header behind it.
 */
static void
test_ini_lines_as_inih_reads(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };
	char text[512], buf[512];

	/* 199 characters (CRLF or LF) are a line; 200 are too many */
	snprintf(text, sizeof text, "; %0197d\r\n[run]\nspeed_mps = fast\n", 0);
	assert_int_equal(util_ini_parse_string(text, "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:3: speed_mps: not a number: 'fast'");
	/* a comment of 200 is cut, not refused, and the lines after it keep their numbers */
	snprintf(text, sizeof text, "[run]\n; %0198d\nspeed_mps = fast\n", 0);
	assert_int_equal(util_ini_parse_string(text, "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:3: speed_mps: not a number: 'fast'");
	/* a key of 200 is not a comment */
	snprintf(text, sizeof text, "[run]\nk%0199d\nspeed_mps = fast\n", 0);
	assert_int_equal(util_ini_parse_string(text, "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "p.ini:2: syntax error"));

	assert_int_equal(util_ini_line("[m]\ncoef = 1\n  order = 2\n", "m", "coef"), 2);
	assert_int_equal(util_ini_line("[m]\ncoef = 1\n  order = 2\n", "m", "order"), 0);
	assert_int_equal(util_ini_line("\xef\xbb\xbf[m]\nk = 1\n", "m", NULL), 1);
	assert_int_equal(util_ini_line("\xef\xbb\xbf[m]\nk = 1\n", "m", "k"), 2);
	/* an indented [n] after a key continues its value; a comment is none */
	assert_int_equal(util_ini_line("[m]\nk = 1\n\n [n]\nj = 2\n", "n", NULL), 0);
	assert_int_equal(util_ini_line("[m]\nk = 1\n\n [n]\nj = 2\n", "m", "j"), 5);
	assert_int_equal(util_ini_line("[m]\nk = 1\n; [n]\n[n] ; x\nj = 2\n", "n", NULL), 4);
	assert_int_equal(util_ini_line("[m]\nk = 1\n", "n", NULL), 0);
	/* a section with no keys: inih never names it, its header line still counts */
	assert_int_equal(util_ini_line("[m]\nk = 1\n\n[n]\n", "n", NULL), 4);
	assert_int_equal(util_ini_line("\xef\xbb\xbf[n]\n[m]\nk = 1\n", "n", NULL), 1);
}

/*
 * A CR that ends no line.  inih breaks lines at LF only, so a file saved
 * with CR line ends was one line: its "[run]" header was read and every
 * key after it silently dropped (a refused value went unreported, parse
 * 0).  Such a line is an error at the line it starts; CRLF stays a line end.
 */
static void
test_ini_lone_cr(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };
	char buf[512];

	(void)state;
	assert_int_equal(util_ini_parse_string("[run]\rspeed_mps = fast\r", "p.ini", handler,
	    &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "p.ini:1: syntax error (a carriage return"));
	assert_int_equal(util_ini_parse_string("[run]\r\n; a\rb\r\nnote = x\r\n", "p.ini",
	    handler, &kv, &e), -1);
	assert_int_equal(e.line, 2);
	/* the first error wins: a refused key above the CR keeps its line */
	assert_int_equal(util_ini_parse_string("[run]\nspeed_mps = fast\n; a\rb\n", "p.ini",
	    handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:2: speed_mps: not a number: 'fast'");
	assert_int_equal(util_ini_parse_string("[run]\r\nnote = x\r\n", "p.ini", handler, &kv,
	    &e), 0);
}

struct sect {
	char last[128];
	int n;
};

static int
sect_handler(void *u, const char *sec, const char *key, const char *val, struct util_err *e)
{
	struct sect *s = u;

	(void)key;
	(void)val;
	(void)e;
	snprintf(s->last, sizeof s->last, "%s", sec);
	s->n++;
	return 0;
}

/*
 * inih keeps 49 characters of a section name (MAX_SECTION 50 in ini.c)
 * and cut a longer one short without a word: two wings whose names share
 * their first 49 characters were one section, the second's keys read as
 * the first's.  49 are read whole; 50 are an error at the header's line.
 */
static void
test_ini_long_section_name(void **state)
{
	struct util_err e;
	struct sect s = { "", 0 };
	char text[256], buf[512];

	(void)state;
	snprintf(text, sizeof text, "[a]\nk = 1\n[%049d]\nk = 2\n", 0);
	assert_int_equal(util_ini_parse_string(text, "p.ini", sect_handler, &s, &e), 0);
	assert_int_equal(s.n, 2);
	assert_int_equal((int)strlen(s.last), 49);
	snprintf(text, sizeof text, "[a]\nk = 1\n[%050d]\nk = 2\n", 0);
	assert_int_equal(util_ini_parse_string(text, "p.ini", sect_handler, &s, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:3: syntax error (section name longer than 49 characters)");
}

/*
 * A key given twice in a section is refused by the front end itself, at
 * the second line and naming the first, for any handler: each reader kept
 * its own list (tankd's stopped noting keys after 128, and the repeat of
 * a 16-channel config's last channel was read, the last value winning).
 * The same key in another section, or in a section that is given again
 * with other keys, is no repeat; an indented line that inih reads as more
 * of the value above is refused as that, not as a second key.
 */
static void
test_ini_key_twice(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };
	char buf[512], *text;
	size_t len = 0, cap = 32 * 2000 + 64;
	int i;

	(void)state;
	assert_int_equal(util_ini_parse_string("[a]\nk = 1\n[b]\nk = 2\n[a]\nj = 3\n", "p.ini",
	    handler, &kv, &e), 0);
	assert_int_equal(kv.n, 3);
	kv.n = 0;
	assert_int_equal(util_ini_parse_string("[run]\nnote = x\n; c\n\nnote = y\n", "p.ini",
	    handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:5: note: given twice in [run] (line 2 too)");
	assert_int_equal(kv.n, 1);	/* the handler never saw the second */
	assert_int_equal(util_ini_parse_string("[run]\nnote = x\n[other]\nk = 1\n[run]\n"
	    "note = y\n", "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:6: note: given twice in [run] (line 2 too)");
	/* the first problem still wins: a refused key above the repeat */
	assert_int_equal(util_ini_parse_string("[run]\nspeed_mps = fast\nspeed_mps = 1\n", "p.ini",
	    handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:2: speed_mps: not a number: 'fast'");
	/* an indented line after a key continues it; after a header it is a key */
	assert_int_equal(util_ini_parse_string("[run]\nnote = x\n\n   more\n", "p.ini", handler,
	    &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf,
	    "p.ini:4: note: an indented line continues the value above in [run] (a value is one line)");
	assert_int_equal(util_ini_parse_string("[run]\n  note = x\n[b]\n  note = y\n", "p.ini",
	    handler, &kv, &e), 0);
	/* no limit on the keys noted: 2000 of them, then the first again */
	text = malloc(cap);
	assert_non_null(text);
	len += (size_t)snprintf(text + len, cap - len, "[s]\n");
	for (i = 0; i < 2000; i++)
		len += (size_t)snprintf(text + len, cap - len, "k%d = %d\n", i, i);
	snprintf(text + len, cap - len, "k0 = again\n");
	assert_int_equal(util_ini_parse_string(text, "p.ini", handler, &kv, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:2002: k0: given twice in [s] (line 2 too)");
	free(text);
}

struct one {
	char key[64];
	char value[1024];
};

static int
one_handler(void *u, const char *sec, const char *key, const char *val, struct util_err *e)
{
	struct one *o = u;

	(void)sec;
	(void)e;
	snprintf(o->key, sizeof o->key, "%s", key);
	snprintf(o->value, sizeof o->value, "%s", val);
	return 0;
}

/*
 * A key = value line longer than inih's 199 characters: a path deep in a
 * network share.  It was a syntax error (a tankd config could not name
 * such a database; tank calib fit wrote points_file = PATH and refused
 * its own record); now the value is read whole, by inih's rules (blanks
 * around it and an inline "; comment" dropped).  A long comment, header or
 * key name is still the error it was.
 */
static void
test_ini_long_value(void **state)
{
	struct util_err e;
	struct one o = { "", "" };
	char text[1400], path[601], buf[512];

	(void)state;
	memset(path, 'd', sizeof path - 1);
	path[0] = '/';
	path[sizeof path - 1] = '\0';
	snprintf(text, sizeof text, "[s]\ndatabase =  %s  ; the share\nnext = 1\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), 0);
	assert_string_equal(o.key, "next");
	snprintf(text, sizeof text, "[s]\ndatabase =  %s  ; the share\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), 0);
	assert_string_equal(o.key, "database");
	assert_string_equal(o.value, path);
	snprintf(text, sizeof text, "\xef\xbb\xbf" "db: %s\n", path);	/* ':' too, after a BOM */
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), 0);
	assert_string_equal(o.key, "db");
	assert_string_equal(o.value, path);
	assert_int_equal(util_ini_line(text, "", "db"), 1);
	/* the key twice, the second on a long line: both lines named */
	snprintf(text, sizeof text, "[s]\ndb = x\ndb = %s\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_string_equal(buf, "p.ini:3: db: given twice in [s] (line 2 too)");
	/*
	 * Long comments, ';' or '#', indented after a key or after line 1's
	 * byte-order mark, are comments: the key after them is read, at its
	 * line.  A 600-character comment was a syntax error.
	 */
	snprintf(text, sizeof text, "\xef\xbb\xbf# %s\n[s]\nk = 1\n   ; %s\nnext = 2 \n", path, path);
	o.key[0] = o.value[0] = '\0';
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), 0);
	assert_string_equal(o.key, "next");
	assert_string_equal(o.value, "2");
	assert_int_equal(util_ini_line(text, "s", "next"), 5);
	/* a long header, a long continuation and a name past inih's buffer */
	snprintf(text, sizeof text, "[s%s]\nk = 1\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), -1);
	assert_int_equal(e.line, 1);
	snprintf(text, sizeof text, "[s]\nk = 1\n  %s\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), -1);
	assert_int_equal(e.line, 3);
	snprintf(text, sizeof text, "[s]\n%s = 1\n", path + 1);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), -1);
	util_err_str(&e, buf, sizeof buf);
	assert_non_null(strstr(buf, "p.ini:2: syntax error"));
	/* an inline comment before any '=': no key, as inih reads it */
	snprintf(text, sizeof text, "[s]\nk ; = %s\n", path);
	assert_int_equal(util_ini_parse_string(text, "p.ini", one_handler, &o, &e), -1);
	assert_int_equal(e.line, 2);
}

/*
 * A file deep in a tree is named whole: util_err held 255 characters of
 * its name, and every message cut it there.
 */
static void
test_err_long_file(void **state)
{
	struct util_err e;
	char path[1201], buf[UTIL_ERR_STR_LEN], want[1300];

	(void)state;
	memset(path, 'p', sizeof path - 1);
	path[sizeof path - 1] = '\0';
	util_err_set(&e, path, 7, "key", "why");
	snprintf(want, sizeof want, "%s:7: key: why", path);
	assert_string_equal(util_err_str(&e, buf, sizeof buf), want);
}

static void
test_ini_missing_file(void **state)
{
	struct util_err e;
	struct kv kv = { 0 };

	assert_int_equal(util_ini_parse_file("/nonexistent/x.ini", handler, &kv, &e), -1);
	assert_string_equal(e.file, "/nonexistent/x.ini");
	assert_non_null(strstr(e.msg, "cannot open"));
}

static void
test_gnuplot_text_is_inert(void **state)
{
	char buf[128];

	util_gnuplot_text(buf, sizeof buf, "a'; system('rm -rf /') `ls` \\n");
	/* quotes doubled so the string never ends early; backquotes gone */
	assert_null(strchr(buf, '`'));
	assert_null(strchr(buf, '\\'));
	assert_string_equal(buf, "a''; system(''rm -rf /'') ?ls? ?n");
}

/*
 * util_str_append: the separator only after something, nothing for an
 * empty text, and cut at every buffer length exactly as snprintf cuts
 * "%s%s" (the notes it builds replaced such calls).
 */
static void
test_str_append(void **state)
{
	char buf[32], ref[32];
	size_t len;

	(void)state;
	buf[0] = '\0';
	util_str_append(buf, sizeof buf, ", ", "");
	assert_string_equal(buf, "");
	util_str_append(buf, sizeof buf, ", ", "tau 1.9 deg");
	assert_string_equal(buf, "tau 1.9 deg");
	util_str_append(buf, sizeof buf, ", ", "");
	assert_string_equal(buf, "tau 1.9 deg");
	util_str_append(buf, sizeof buf, NULL, "; x");
	assert_string_equal(buf, "tau 1.9 deg; x");
	for (len = 1; len <= sizeof buf; len++) {
		strcpy(buf, "abcd");
		buf[len - 1 < 4 ? len - 1 : 4] = '\0';
		strcpy(ref, buf);
		snprintf(ref + strlen(ref), len - strlen(ref), "%s%s", ref[0] ? ", " : "",
		    "heave: least of its roots");
		util_str_append(buf, len, ", ", "heave: least of its roots");
		assert_string_equal(buf, ref);
	}
	util_str_append(NULL, 8, ", ", "x");	/* no buffer: nothing */
	/* util_str_put: the pieces one after another, as util_str_append puts them */
	for (len = 1; len <= sizeof buf; len++) {
		size_t n = 0;

		buf[0] = ref[0] = '\0';
		util_str_put(buf, len, &n, "aero: ");
		util_str_put(buf, len, &n, "main");
		util_str_put(buf, len, &n, "");
		util_str_put(buf, len, &n, " in the water (TE 0.17 m below)");
		util_str_append(ref, len, NULL, "aero: ");
		util_str_append(ref, len, NULL, "main");
		util_str_append(ref, len, NULL, " in the water (TE 0.17 m below)");
		assert_string_equal(buf, ref);
		assert_int_equal(n, strlen(ref));
	}
}

/* util_fmt_fixed against snprintf "%.*f": characters and return value. */
static void
fmt_check(double x, int d, size_t len)
{
	char a[400], b[400];
	int ra, rb;

	memset(a, 'x', sizeof a);
	memset(b, 'x', sizeof b);
	ra = util_fmt_fixed(a, len, x, d);
	rb = snprintf(b, len, "%.*f", d, x);
	if (ra != rb || memcmp(a, b, sizeof a) != 0)
		fail_msg("util_fmt_fixed(%.17g, %d, len %zu): '%.60s' (%d), snprintf '%.60s' (%d)",
		    x, d, len, a, ra, b, rb);
}

/*
 * The same characters as snprintf over random values of every size the
 * fast path takes and beyond it (the fallback), the exact ties (k + 1/2)
 * / 10^d (to even), values a last bit either side of them, the decimal
 * fractions that are not what they print (0.285, 1.005), signed zeros
 * and values that round to zero ("-0.00"), non-finite ones, and cut
 * buffers.  A wrong rounding decision shows as one digit off.
 */
static void
test_fmt_fixed(void **state)
{
	static const double fixed[] = { 0, -0.0, 0.5, -0.5, 1.5, 2.5, 0.125, 0.375, -0.125,
		0.05, -0.05, 0.285, 1.005, 2.675, 1e-7, -1e-7, -0.001, 0.0049999999999999, 0.17,
		15.7, -15.75, 1e15, 4503599627370495.0, 4503599627370496.0, 1e300, -1e300,
		5e-324 };
	unsigned long long st = 88172645463325252ULL;
	size_t i;
	int d, k;

	(void)state;
	for (d = 0; d <= 8; d++) {
		for (i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
			fmt_check(fixed[i], d, 400);
			fmt_check(nextafter(fixed[i], 1e308), d, 400);
			fmt_check(nextafter(fixed[i], -1e308), d, 400);
		}
		fmt_check(NAN, d, 400);
		fmt_check(INFINITY, d, 400);
		fmt_check(-INFINITY, d, 400);
		/* the ties k + 1/2 at this many decimals, and their neighbours */
		for (k = 0; k < 2000; k++) {
			double t = (k + 0.5) / 1024.0;

			fmt_check(t, d, 400);
			fmt_check(-t, d, 400);
			fmt_check(nextafter(t, 0), d, 400);
			fmt_check(nextafter(t, 1), d, 400);
		}
		for (k = 0; k < 20000; k++) {
			double m, x;

			st ^= st << 13;
			st ^= st >> 7;
			st ^= st << 17;
			m = (double)(st >> 11) / 9007199254740992.0;
			x = ldexp(m, (int)(st % 120) - 60) * ((st >> 7) & 1 ? -1 : 1);
			fmt_check(x, d, 400);
			fmt_check(round(x * 1000) / 1000, d, 400);
		}
	}
	for (i = 0; i < 8; i++) {
		fmt_check(-12.345, 2, i);
		fmt_check(0.125, 3, i);
	}
	assert_int_equal(util_fmt_fixed(NULL, 0, -12.345, 2), 6);
}

static void
test_html_and_csv_escape(void **state)
{
	char *out = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&out, &len);

	util_html_escape(f, "<script>alert(\"x\")</script>&'");
	fputc('|', f);
	util_csv_field(f, "a,b\"c");
	fputc('|', f);
	util_csv_field(f, "=cmd|' /C calc'!A0");
	fputc('|', f);
	util_csv_field(f, "plain");
	fclose(f);
	assert_string_equal(out,
	    "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;&amp;&#39;"
	    "|\"a,b\"\"c\"|\"'=cmd|' /C calc'!A0\"|plain");
	free(out);
}

/*
 * The on/off rule of TANK_VERBOSE and TANK_DB_TRACE: a script's NAME=0 or
 * NAME= says off (any value switched TANK_DB_TRACE on before).
 */
static void
test_env_flag(void **state)
{
	static const struct { const char *v; int on; } c[] = {
		{ NULL, 0 }, { "", 0 }, { "0", 0 }, { "1", 1 }, { "yes", 1 },
		{ "00", 1 }, { " 0", 1 },
	};
	size_t i;

	(void)state;
	for (i = 0; i < sizeof c / sizeof c[0]; i++) {
		if (c[i].v == NULL)
			unsetenv("TOWTANK_TEST_FLAG");
		else
			setenv("TOWTANK_TEST_FLAG", c[i].v, 1);
		assert_int_equal(util_env_flag("TOWTANK_TEST_FLAG"), c[i].on);
	}
	unsetenv("TOWTANK_TEST_FLAG");
}

/*
 * A range in messages (the writer's and the buffer's lost scans, a
 * replay's overlapping block): one thing is named as one, where they read
 * "scans 5..5" (T36).
 */
static void
test_range_fmt(void **state)
{
	char b[40];

	(void)state;
	assert_string_equal(util_range_fmt(b, sizeof b, "scan", 5, 5), "scan 5");
	assert_string_equal(util_range_fmt(b, sizeof b, "scan", 5, 9), "scans 5..9");
	assert_string_equal(util_range_fmt(b, sizeof b, "scan", 0, 1), "scans 0..1");
}

/*
 * util_parse_range at its ends (util.h: STEP > 0, B >= A, at most 1e7
 * steps, the text shorter than its 128-byte copy): A = B is one point's
 * range; 1e7 steps taken, 1e7 + 1 refused; 127 characters taken, 128
 * refused (leading zeros pad "0:4:0.3" without changing it).  A number
 * too small for a double (1e-400, strtod's ERANGE underflow) is no number
 * anywhere, as one too large is.
 */
static void
test_parse_range_ends(void **state)
{
	char s[160];
	double a = -1, b = -1, st = -1;

	(void)state;
	assert_int_equal(util_parse_range("3:3:1", &a, &b, &st), 0);
	assert_true(a == 3 && b == 3 && st == 1);
	assert_int_equal(util_parse_range("0:1e7:1", &a, &b, &st), 0);
	assert_int_equal(util_parse_range("0:10000001:1", &a, &b, &st), -1);
	assert_int_equal(util_parse_range("0:4:-1", &a, &b, &st), -1);
	memset(s, '0', 121);
	strcpy(s + 121, ":4:0.3");
	assert_int_equal((int)strlen(s), 127);
	assert_int_equal(util_parse_range(s, &a, &b, &st), 0);
	assert_true(a == 0 && b == 4 && st == 0.3);
	memset(s, '0', 122);
	strcpy(s + 122, ":4:0.3");
	assert_int_equal(util_parse_range(s, &a, &b, &st), -1);
	assert_int_equal(util_parse_double("1e-400", &a), -1);
	assert_int_equal(util_parse_range("0:1e-400:1", &a, &b, &st), -1);
}

/* util_parse_bool: the four words of each answer, any case; nothing else. */
static void
test_parse_bool_words(void **state)
{
	static const char *const yes[] = { "1", "yes", "TRUE", "On" };
	static const char *const no[] = { "0", "No", "false", "OFF" };
	static const char *const bad[] = { "", "y", "2", "onn", " yes", "of" };
	size_t i;
	int v;

	(void)state;
	for (i = 0; i < 4; i++) {
		v = -1;
		assert_int_equal(util_parse_bool(yes[i], &v), 0);
		assert_int_equal(v, 1);
		assert_int_equal(util_parse_bool(no[i], &v), 0);
		assert_int_equal(v, 0);
	}
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
		if (util_parse_bool(bad[i], &v) != -1)
			fail_msg("'%s' read as a yes or no", bad[i]);
}

/*
 * What the first mutation audit of util.c left unchecked: a step of 0 is
 * refused even when A = B (0/0 is no count of steps); 1970 is the first
 * year a run start may have (util.h), 1969's last second is NAN; a count
 * of 0 takes the plural ("0 rows"); a field a spreadsheet would read as a
 * formula (- + @ as well as =) is quoted with an apostrophe.
 */
static void
test_util_edges(void **state)
{
	double a, b, st;
	char *out = NULL;
	size_t len = 0;
	FILE *f;

	(void)state;
	assert_int_equal(util_parse_range("3:3:0", &a, &b, &st), -1);
	assert_true(util_utc_parse("1970-01-01T00:00:00Z") == 0.0);
	assert_true(isnan(util_utc_parse("1969-12-31T23:59:59Z")));
	assert_string_equal(util_plural_s(0), "s");
	assert_string_equal(util_plural_s(1), "");
	assert_string_equal(util_plural_s(2), "s");
	f = open_memstream(&out, &len);
	assert_non_null(f);
	util_csv_field(f, "-2+3");
	fputc('|', f);
	util_csv_field(f, "+1");
	fputc('|', f);
	util_csv_field(f, "@SUM(A1)");
	fputc('|', f);
	util_csv_field(f, "a-b");
	fclose(f);
	assert_string_equal(out, "\"'-2+3\"|\"'+1\"|\"'@SUM(A1)\"|a-b");
	free(out);
}

/*
 * opt_range_expand as opt.h and README's tank predict say: A, A + STEP,
 * ... up to B, B itself kept within 1e-9 STEP (0:0.3:0.1's third step is
 * 0.30000000000000004 in binary, one ulp above 0.3, and is kept), the
 * README's 2:10:3 is 2, 5, 8; A below 0 refused; the points appended after
 * those already in out, up to max and not one more.
 */
static void
test_opt_range_expand(void **state)
{
	double out[8] = { -7.0 };
	int n;

	(void)state;
	n = 1;
	assert_int_equal(opt_range_expand("0:0.3:0.1", out, 8, &n), 0);
	assert_int_equal(n, 5);
	assert_true(out[0] == -7.0 && out[1] == 0.0 && out[2] == 0.1 && out[4] == 3 * 0.1);
	n = 0;
	assert_int_equal(opt_range_expand("2:10:3", out, 8, &n), 0);
	assert_int_equal(n, 3);
	assert_true(out[0] == 2 && out[1] == 5 && out[2] == 8);
	n = 0;
	assert_int_equal(opt_range_expand("-1:2:1", out, 8, &n), -1);
	n = 0;
	assert_int_equal(opt_range_expand("0:3:1", out, 4, &n), 0);
	assert_int_equal(n, 4);
	n = 0;
	assert_int_equal(opt_range_expand("0:3:1", out, 3, &n), -1);
	assert_int_equal(n, 3);
}

/* opt_pos_or_inf_parse: > 0, or "inf" / "infinity"; 0 is not. */
static void
test_opt_pos_or_inf(void **state)
{
	double v = 0;

	(void)state;
	assert_int_equal(opt_pos_or_inf_parse("infinity", &v), 0);
	assert_true(isinf(v) && v > 0);
	v = 0;
	assert_int_equal(opt_pos_or_inf_parse("inf", &v), 0);
	assert_true(isinf(v) && v > 0);
	assert_int_equal(opt_pos_or_inf_parse("4.5", &v), 0);
	assert_true(v == 4.5);
	assert_int_equal(opt_pos_or_inf_parse("0", &v), -1);
	assert_int_equal(opt_pos_or_inf_parse("-1", &v), -1);
	assert_true(v == 4.5);
}

/*
 * opt_vary_split's refusals, each with opt.h's words: no key, no value
 * after '=', a blank value (spaces are no value), the first empty one
 * named with the count of all, more values than max; at max, taken.
 */
static void
test_opt_vary_split(void **state)
{
	static const struct {
		const char *spec;
		int max;
		const char *msg;
	} bad[] = {
		{ "=1,2", 4, "'=1,2' is not KEY=V1,V2,..." },
		{ "mass_kg=", 4, "'mass_kg=' is not KEY=V1,V2,..." },
		{ "mass_kg=1, ,2", 4, "value 2 of 3 is empty" },
		{ "mass_kg=1,,2,,", 8, "value 2 of 5 is empty" },
		{ "mass_kg=1,2,3,4", 3, "at most 3 values" },
		{ "mass_kg=,", 4, "no values" },
	};
	char spec[64], *key, *vals[4], msg[128];
	size_t i;
	int n;

	(void)state;
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		snprintf(spec, sizeof spec, "%s", bad[i].spec);
		msg[0] = '\0';
		if (opt_vary_split(spec, &key, vals, bad[i].max, &n, msg, sizeof msg) != -1)
			fail_msg("'%s' accepted", bad[i].spec);
		assert_string_equal(msg, bad[i].msg);
	}
	snprintf(spec, sizeof spec, "mass_kg=4500,6000,7500");
	assert_int_equal(opt_vary_split(spec, &key, vals, 3, &n, msg, sizeof msg), 0);
	assert_int_equal(n, 3);
	assert_string_equal(key, "mass_kg");
	assert_string_equal(vals[0], "4500");
	assert_string_equal(vals[2], "7500");
}

/*
 * util_path_dir, the directory a path lies in (POSIX dirname's answers
 * for these forms, IEEE Std 1003.1 dirname: "." for a bare name, "/" for
 * a name in the root), and -1 when the buffer cannot hold it.
 */
static void
test_path_dir(void **state)
{
	static const struct { const char *path, *dir; } c[] = {
		{ "x.cal", "." }, { "/x.cal", "/" }, { "calib/x.cal", "calib" },
		{ "a/b/c.cal", "a/b" }, { "/var/lib/towtank/tank.db", "/var/lib/towtank" },
		{ "./x", "." },
	};
	char buf[32];
	size_t i;

	(void)state;
	for (i = 0; i < sizeof c / sizeof c[0]; i++) {
		assert_int_equal(util_path_dir(c[i].path, buf, sizeof buf), 0);
		assert_string_equal(buf, c[i].dir);
	}
	assert_int_equal(util_path_dir("calib/x.cal", buf, 6), 0);	/* "calib" and its NUL */
	assert_string_equal(buf, "calib");
	assert_int_equal(util_path_dir("calib/x.cal", buf, 5), -1);
	assert_int_equal(util_path_dir("x", buf, 1), -1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_parse_double),
		cmocka_unit_test(test_parse_long),
		cmocka_unit_test(test_parse_range),
		cmocka_unit_test(test_utc_parse),
		cmocka_unit_test(test_utc_past_2038),
		cmocka_unit_test(test_ini_error_names_line_and_key),
		cmocka_unit_test(test_ini_syntax_error_before_bad_key),
		cmocka_unit_test(test_ini_lines_as_inih_reads),
		cmocka_unit_test(test_ini_lone_cr),
		cmocka_unit_test(test_ini_long_section_name),
		cmocka_unit_test(test_ini_key_twice),
		cmocka_unit_test(test_ini_long_value),
		cmocka_unit_test(test_err_long_file),
		cmocka_unit_test(test_ini_missing_file),
		cmocka_unit_test(test_gnuplot_text_is_inert),
		cmocka_unit_test(test_str_append),
		cmocka_unit_test(test_fmt_fixed),
		cmocka_unit_test(test_html_and_csv_escape),
		cmocka_unit_test(test_env_flag),
		cmocka_unit_test(test_range_fmt),
		cmocka_unit_test(test_parse_range_ends),
		cmocka_unit_test(test_parse_bool_words),
		cmocka_unit_test(test_util_edges),
		cmocka_unit_test(test_opt_range_expand),
		cmocka_unit_test(test_opt_pos_or_inf),
		cmocka_unit_test(test_opt_vary_split),
		cmocka_unit_test(test_path_dir),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
