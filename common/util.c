/*
 * util.c - shared helpers (see util.h).
 *
 * The INI front end exists because inih reports only the line of the first
 * error and calls the handler without a line number: the wrapper records
 * the handler's first message and pairs it with the line inih returns, so
 * every config, vehicle and calibration error reads "file:line: key: why".
 */
#include "common/util.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void
util_err_clear(struct util_err *e)
{
	memset(e, 0, sizeof *e);
}

int
util_err_set(struct util_err *e, const char *file, int line, const char *field,
    const char *fmt, ...)
{
	va_list ap;

	if (e == NULL)
		return -1;
	snprintf(e->file, sizeof e->file, "%s", file ? file : "");
	e->line = line;
	snprintf(e->field, sizeof e->field, "%s", field ? field : "");
	va_start(ap, fmt);
	vsnprintf(e->msg, sizeof e->msg, fmt, ap);
	va_end(ap);
	return -1;
}

const char *
util_err_str(const struct util_err *e, char *buf, size_t len)
{
	size_t n = 0;

	buf[0] = '\0';
	if (e->file[0])
		n += snprintf(buf + n, len - n, "%s:", e->file);
	if (n < len && e->line > 0)
		n += snprintf(buf + n, len - n, "%d:", e->line);
	if (n < len && n > 0)
		n += snprintf(buf + n, len - n, " ");
	if (n < len && e->field[0])
		n += snprintf(buf + n, len - n, "%s: ", e->field);
	if (n < len)
		snprintf(buf + n, len - n, "%s", e->msg);
	return buf;
}

static const char *
skip_blank(const char *s)
{
	while (*s && isspace((unsigned char)*s))
		s++;
	return s;
}

static int
only_blank(const char *s)
{
	return *skip_blank(s) == '\0';
}

int
util_parse_double(const char *s, double *out)
{
	char *end;
	double v;

	if (s == NULL)
		return -1;
	s = skip_blank(s);
	if (*s == '\0')
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (end == s || !only_blank(end) || errno == ERANGE || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

int
util_parse_long(const char *s, long *out)
{
	char *end;
	long v;

	if (s == NULL)
		return -1;
	s = skip_blank(s);
	if (*s == '\0')
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (end == s || !only_blank(end) || errno == ERANGE)
		return -1;
	*out = v;
	return 0;
}

int
util_parse_bool(const char *s, int *out)
{
	static const char *yes[] = { "1", "yes", "true", "on" };
	static const char *no[] = { "0", "no", "false", "off" };
	size_t i;

	if (s == NULL)
		return -1;
	for (i = 0; i < UTIL_ARRAY_LEN(yes); i++) {
		if (strcasecmp(s, yes[i]) == 0) {
			*out = 1;
			return 0;
		}
		if (strcasecmp(s, no[i]) == 0) {
			*out = 0;
			return 0;
		}
	}
	return -1;
}

int
util_parse_range(const char *s, double *a, double *b, double *step)
{
	char buf[128], *p, *q;
	double va, vb, vs;

	if (s == NULL || strlen(s) >= sizeof buf)
		return -1;
	strcpy(buf, s);
	if ((p = strchr(buf, ':')) == NULL)
		return -1;
	*p++ = '\0';
	if ((q = strchr(p, ':')) == NULL)
		return -1;
	*q++ = '\0';
	if (util_parse_double(buf, &va) || util_parse_double(p, &vb) ||
	    util_parse_double(q, &vs))
		return -1;
	if (!(vs > 0) || vb < va || (vb - va) / vs > 1e7)
		return -1;
	*a = va;
	*b = vb;
	*step = vs;
	return 0;
}

void
util_csv_field(FILE *f, const char *s)
{
	const char *p;

	if (s == NULL)
		return;
	if (strpbrk(s, ",\"\r\n") == NULL && !(s[0] == '=' || s[0] == '+' ||
	    s[0] == '-' || s[0] == '@')) {
		fputs(s, f);
		return;
	}
	/*
	 * Quote, and defuse spreadsheet formulas: a leading = + - @ in a
	 * quoted text field gets a leading apostrophe so Excel and LibreOffice
	 * show it rather than evaluate it.  Numbers are never written through
	 * here, so a minus sign is always text.
	 */
	fputc('"', f);
	if (s[0] == '=' || s[0] == '+' || s[0] == '-' || s[0] == '@')
		fputc('\'', f);
	for (p = s; *p; p++) {
		if (*p == '"')
			fputc('"', f);
		fputc(*p, f);
	}
	fputc('"', f);
}

void
util_html_escape(FILE *f, const char *s)
{
	if (s == NULL)
		return;
	for (; *s; s++) {
		switch (*s) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		case '\'': fputs("&#39;", f); break;
		default: fputc(*s, f);
		}
	}
}

/* Copy s after buf's n characters, cut at len - 1; *n moves on. */
static void
str_put(char *buf, size_t len, size_t *n, const char *s)
{
	size_t k = strlen(s);

	if (*n + 1 >= len)
		return;
	if (k > len - 1 - *n)
		k = len - 1 - *n;
	memcpy(buf + *n, s, k);
	*n += k;
	buf[*n] = '\0';
}

void
util_str_append(char *buf, size_t len, const char *sep, const char *text)
{
	size_t n;

	if (buf == NULL || len == 0 || text == NULL || text[0] == '\0')
		return;
	n = strlen(buf);
	if (n > 0 && sep != NULL)
		str_put(buf, len, &n, sep);
	str_put(buf, len, &n, text);
}

void
util_gnuplot_text(char *buf, size_t len, const char *s)
{
	size_t n = 0;

	if (len == 0)
		return;
	for (; s && *s && n + 2 < len; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '\'') {
			buf[n++] = '\'';
			buf[n++] = '\'';
		} else if (c < 0x20 || c > 0x7e || c == '`' || c == '\\' || c == '@' ||
		    c == '&' || c == '{' || c == '}' || c == '^' || c == '_' || c == '~') {
			/* control, non-ASCII, backquote and enhanced-text markup */
			buf[n++] = '?';
		} else
			buf[n++] = (char)c;
	}
	buf[n] = '\0';
}

char *
util_read_file(const char *path, size_t *len, struct util_err *e)
{
	FILE *f;
	char *buf = NULL, *nb;
	size_t cap = 0, n = 0, r;

	if ((f = fopen(path, "rb")) == NULL) {
		util_err_set(e, path, 0, NULL, "cannot open: %s", strerror(errno));
		return NULL;
	}
	for (;;) {
		if (n + 4096 + 1 > cap) {
			cap = cap ? cap * 2 : 8192;
			if ((nb = realloc(buf, cap)) == NULL) {
				util_err_set(e, path, 0, NULL, "out of memory");
				goto fail;
			}
			buf = nb;
		}
		r = fread(buf + n, 1, cap - n - 1, f);
		n += r;
		if (r == 0)
			break;
	}
	if (ferror(f)) {
		util_err_set(e, path, 0, NULL, "read error: %s", strerror(errno));
		goto fail;
	}
	if (memchr(buf, '\0', n) != NULL) {
		util_err_set(e, path, 0, NULL, "not a text file (contains a NUL byte)");
		goto fail;
	}
	fclose(f);
	buf[n] = '\0';
	if (len)
		*len = n;
	return buf;
fail:
	fclose(f);
	free(buf);
	return NULL;
}

double
util_now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_REALTIME, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

double
util_mono_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

const char *
util_utc_iso(double t_s, char *buf, size_t len)
{
	time_t t = (time_t)floor(t_s);
	int ms = (int)((t_s - floor(t_s)) * 1000.0);
	struct tm tm;
	char tmp[32];

	if (ms > 999)
		ms = 999;
	gmtime_r(&t, &tm);
	strftime(tmp, sizeof tmp, "%Y-%m-%dT%H:%M:%S", &tm);
	snprintf(buf, len, "%s.%03dZ", tmp, ms);
	return buf;
}

double
util_utc_parse(const char *s)
{
	static const char form[] = "dddd-dd-ddTdd:dd:dd";
	struct tm tm;
	int y, mo, d, h, mi, sec;
	time_t t;
	size_t i;

	/*
	 * Digits and separators in place and every field in its range, the
	 * day one the month has: sscanf alone takes "+1", "-9" or 13 and
	 * timegm turns them into some other, made-up moment.  No run starts
	 * before 1970 (calib_date_parse's bound too), and strftime's %Y would
	 * not write such a year back in four digits.
	 */
	for (i = 0; i < sizeof form - 1; i++)
		if (form[i] == 'd' ? !isdigit((unsigned char)s[i]) : s[i] != form[i])
			return NAN;
	if (sscanf(s, "%4d-%2d-%2dT%2d:%2d:%2d", &y, &mo, &d, &h, &mi, &sec) != 6 ||
	    y < 1970 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 59)
		return NAN;
	memset(&tm, 0, sizeof tm);
	tm.tm_year = y - 1900;
	tm.tm_mon = mo - 1;
	tm.tm_mday = d;
	tm.tm_hour = h;
	tm.tm_min = mi;
	tm.tm_sec = sec;
	t = timegm(&tm);
	if (tm.tm_mday != d || tm.tm_mon != mo - 1)
		return NAN;	/* 2026-02-30 */
	return (double)t;
}

struct ini_shim {
	util_ini_fn fn;
	void *user;
	struct util_err first;
	int failed;
	const char *label;
};

static int
ini_shim_handler(void *u, const char *section, const char *name, const char *value)
{
	struct ini_shim *s = u;
	struct util_err e;

	util_err_clear(&e);
	if (s->fn(s->user, section, name, value, &e) == 0)
		return 1;
	if (!s->failed) {
		s->first = e;
		s->failed = 1;
	}
	return 0;
}

/*
 * Whether line (1-based) of INI text is one inih refuses by itself: not
 * blank or a comment, and a [section without its ']' or a line with no
 * '=' or ':'.  An indented line may continue the value above (inih's
 * multi-line values), so it is never called one.
 */
static int
ini_line_is_bad(const char *text, int line)
{
	const char *p = text, *e;
	int n;

	for (n = 1; n < line && p != NULL; n++)
		if ((p = strchr(p, '\n')) != NULL)
			p++;
	if (p == NULL)
		return 0;
	if (line == 1 && strncmp(p, "\xef\xbb\xbf", 3) == 0)
		p += 3;
	if (*p == ' ' || *p == '\t')
		return 0;
	e = strchr(p, '\n');
	if (e == NULL)
		e = p + strlen(p);
	while (e > p && isspace((unsigned char)e[-1]))
		e--;
	if (p == e || *p == ';' || *p == '#')
		return 0;
	if (*p == '[')
		return memchr(p, ']', (size_t)(e - p)) == NULL;
	return memchr(p, '=', (size_t)(e - p)) == NULL && memchr(p, ':', (size_t)(e - p)) == NULL;
}

/*
 * inih returns the line of the first error, the handler's or a syntax
 * error; the handler's message goes with it only when that line is not a
 * syntax error (else a refused key further down was reported at the line
 * of the syntax error above it, naming a key that line does not hold).
 */
static int
ini_finish(struct ini_shim *s, const char *text, int rc, struct util_err *err)
{
	if (rc == 0 && !s->failed)
		return 0;
	if (rc == -1)
		return util_err_set(err, s->label, 0, NULL, "cannot open: %s", strerror(errno));
	if (rc == -2)
		return util_err_set(err, s->label, 0, NULL, "out of memory");
	if (s->failed && !(rc > 0 && ini_line_is_bad(text, rc))) {
		/* inih stops at nothing: rc is the line of the first error. */
		util_err_set(err, s->label, rc > 0 ? rc : s->first.line,
		    s->first.field, "%s", s->first.msg);
		return -1;
	}
	return util_err_set(err, s->label, rc, NULL,
	    "syntax error (expected [section] or key = value, at most %d characters a line)",
	    INI_MAX_LINE - 1);
}

int
util_ini_parse_file(const char *path, util_ini_fn fn, void *user, struct util_err *err)
{
	struct ini_shim s = { fn, user, { "", 0, "", "" }, 0, path };
	char *text;
	int rc;

	/*
	 * Read the file ourselves: it refuses NUL bytes (which inih would
	 * silently treat as ends of lines) and gives one error path.
	 */
	if ((text = util_read_file(path, NULL, err)) == NULL)
		return -1;
	rc = ini_parse_string(text, ini_shim_handler, &s);
	rc = ini_finish(&s, text, rc, err);
	free(text);
	return rc;
}

int
util_ini_parse_string(const char *text, const char *label, util_ini_fn fn,
    void *user, struct util_err *err)
{
	struct ini_shim s = { fn, user, { "", 0, "", "" }, 0, label };
	int rc;

	rc = ini_parse_string(text, ini_shim_handler, &s);
	return ini_finish(&s, text, rc, err);
}

int
util_ini_line(const char *text, const char *section, const char *key)
{
	const char *p = text;
	size_t sl = strlen(section), kl = key ? strlen(key) : 0;
	int line = 1, in = 0;

	while (*p) {
		const char *q = p;

		while (*q == ' ' || *q == '\t')
			q++;
		if (*q == '[') {
			q++;
			while (*q == ' ' || *q == '\t')
				q++;
			in = strncmp(q, section, sl) == 0 &&
			    (q[sl] == ']' || q[sl] == ' ' || q[sl] == '\t');
			if (in && key == NULL)
				return line;
		} else if (in && key != NULL && strncmp(q, key, kl) == 0) {
			q += kl;
			while (*q == ' ' || *q == '\t')
				q++;
			if (*q == '=' || *q == ':')
				return line;
		}
		while (*p && *p != '\n')
			p++;
		if (*p == '\n') {
			p++;
			line++;
		}
	}
	return 0;
}
