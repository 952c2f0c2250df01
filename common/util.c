/*
 * util.c - shared helpers (see util.h).
 *
 * The INI front end exists because inih reports only the line of the first
 * error and calls the handler without a line number: the wrapper hands
 * inih the text a line at a time, so it knows the line of each call,
 * records the handler's first refusal with it and tells that from inih's
 * own syntax errors, so every config, vehicle and calibration error reads
 * "file:line: key: why".
 */
#include "common/util.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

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

/* Where a number field's text begins past its blanks; NULL for no field or blanks alone. */
static const char *
number_start(const char *s)
{
	if (s == NULL)
		return NULL;
	s = skip_blank(s);
	return *s == '\0' ? NULL : s;
}

int
util_parse_double(const char *s, double *out)
{
	char *end;
	double v;

	if ((s = number_start(s)) == NULL)
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (end == s || !only_blank(end) || errno == ERANGE || !isfinite(v))
		return -1;
	/*
	 * strtod also reads C's hexadecimal ("0x10" is 16, "0x1p3" is 8): a
	 * typo'd or pasted register value would pass as a measured number.
	 * Only decimal notation is a number here.
	 */
	if (strspn(s, "0123456789+-.eE") != (size_t)(end - s))
		return -1;
	*out = v;
	return 0;
}

int
util_parse_long(const char *s, long *out)
{
	char *end;
	long v;

	if ((s = number_start(s)) == NULL)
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

void
util_str_put(char *buf, size_t len, size_t *n, const char *s)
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
		util_str_put(buf, len, &n, sep);
	util_str_put(buf, len, &n, text);
}

const char *
util_plural_s(long long n)
{
	return n == 1 ? "" : "s";
}

const char *
util_range_fmt(char *buf, size_t len, const char *noun, long long first, long long last)
{
	if (first == last)
		snprintf(buf, len, "%s %lld", noun, first);
	else
		snprintf(buf, len, "%ss %lld..%lld", noun, first, last);
	return buf;
}

/*
 * printf rounds the exact binary value of x to decimals digits, ties to
 * even.  With c = 10^decimals (exact), y = fl(|x| c) and the error
 * e = |x| c - y, exact by fma (an error-free product): the integer part
 * fl = floor(y) and frac = y - fl are exact below 2^52, and since rounding
 * is monotone and k + 1/2 is representable there, frac < 1/2 (> 1/2)
 * means the exact product is below (above) fl + 1/2; at frac = 1/2 the
 * sign of e decides, and e = 0 is a true tie (to even).  The digits of
 * the rounded integer then print as printf's would, the sign included
 * for a negative x that rounds to zero ("-0.00").
 */
int
util_fmt_fixed(char *buf, size_t len, double x, int decimals)
{
	static const double p10[] = { 1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6 };
	char tmp[40], *p = tmp + sizeof tmp;
	double ax, y, e, fl, frac;
	unsigned long long n;
	int k, out;

	if (decimals < 0 || decimals > 6 || !isfinite(x) ||
	    !(fabs(x) * p10[decimals] < 4503599627370496.0))
		return snprintf(buf, len, "%.*f", decimals, x);
	ax = fabs(x);
	y = ax * p10[decimals];
	e = fma(ax, p10[decimals], -y);
	fl = floor(y);
	frac = y - fl;
	n = (unsigned long long)fl;
	if (frac > 0.5 || (frac == 0.5 && (e > 0 || (e == 0 && (n & 1)))))
		n++;
	*--p = '\0';
	for (k = 0; k < decimals; k++) {
		*--p = (char)('0' + n % 10);
		n /= 10;
	}
	if (decimals > 0)
		*--p = '.';
	do {
		*--p = (char)('0' + n % 10);
		n /= 10;
	} while (n > 0);
	if (signbit(x))
		*--p = '-';
	out = (int)(tmp + sizeof tmp - 1 - p);
	if (buf != NULL && len > 0) {
		size_t c = (size_t)out < len - 1 ? (size_t)out : len - 1;

		memcpy(buf, p, c);
		buf[c] = '\0';
	}
	return out;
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

int
util_path_dir(const char *path, char *buf, size_t len)
{
	const char *slash = strrchr(path, '/');
	size_t n = slash == NULL ? 1 : slash == path ? 1 : (size_t)(slash - path);

	if (n >= len)
		return -1;
	memcpy(buf, slash == NULL ? "." : path, n);
	buf[n] = '\0';
	return 0;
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

int
util_env_flag(const char *name)
{
	const char *v = getenv(name);

	return v != NULL && v[0] != '\0' && strcmp(v, "0") != 0;
}

int
util_stdio_guard(void)
{
	int fd, nul;

	for (fd = 0; fd <= 2; fd++) {
		if (fcntl(fd, F_GETFD) >= 0 || errno != EBADF)
			continue;
		/* the lowest free descriptor: fd itself, the ones below being open */
		if ((nul = open("/dev/null", O_RDONLY)) < 0)
			return -1;
		if (nul != fd) {
			close(nul);
			return -1;
		}
	}
	return 0;
}

int
util_stdout_close(const char *prog, int rc)
{
	int bad = ferror(stdout), why = 0;

	if (fflush(stdout) != 0) {
		bad = 1;
		why = errno;
	}
	if (fclose(stdout) != 0 && !bad) {
		bad = 1;
		why = errno;
	}
	if (!bad || rc != 0)
		return rc;	/* a command that failed has said why; its output is not the news */
	/* an error met by an earlier flush leaves only the stream's error flag */
	fprintf(stderr, "%s: writing standard output: %s\n", prog,
	    why ? strerror(why) : "write error");
	return 1;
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

/*
 * inih reads the text through ini_read_line, one whole line at a time, so
 * the line it is parsing is always rd.line: the handler is placed by it,
 * and a positive return from inih is a syntax error exactly when no
 * refusal of the handler was recorded at that line.  (inih's own string
 * reader hands over a line longer than its buffer in pieces, each counted
 * as a line: every later line number was one too high and the rest of the
 * line was parsed as a line of its own.)  A line too long for inih's
 * buffer is its last: inih parses what fits, so a refusal of that part by
 * the handler comes first (a note's own length limit names the key), and
 * the line's length is the error otherwise.
 */
struct ini_line_reader {
	const char *next;	/* the text not yet handed to inih */
	int line;		/* the line inih is parsing, 1-based */
	int header_line;	/* the last line read that opens with '[' */
	int long_line;		/* a line too long for inih's buffer, 0 none */
	int max_chars;		/* the characters a line may have, inih's buffer less its NUL */
	int cr_line;		/* a line holding a CR not followed by LF, 0 none */
	int section_line;	/* a header naming more than INI_SECTION_CHARS, 0 none */
	int after_key;		/* a key was read since the last header: inih's prev_name */
	int continued;		/* the line continues the value above, as inih reads it */
	char *value;		/* the value of a key line too long for inih (malloc'd) */
	size_t value_cap;
	int value_line;		/* its line, 0 none */
};

/*
 * The characters of a section name inih keeps: its MAX_SECTION (50, with
 * the NUL) is not in ini.h, and a longer name is cut to it without a word.
 */
#define INI_SECTION_CHARS 49

/*
 * A "key = value" line longer than inih's buffer (n characters at p): a
 * path deep in a network share is more than 199 characters, and inih
 * cannot take it.  inih is handed the line up to its '=' or ':' (the key,
 * as it would read it), and the handler the value read by inih's rules
 * (an inline comment is ';' after a blank; blanks around it stripped).
 * The length of that much of the line, or 0 when the line is no such key
 * (a comment, a header, a continuation, or a key too long itself).
 */
static size_t
ini_long_key(struct ini_line_reader *rd, const char *p, size_t n)
{
	size_t i = 0, sep, end, v;
	int was_space = 0;

	if (rd->line == 1 && n >= 3 && strncmp(p, "\xef\xbb\xbf", 3) == 0)
		i = 3;
	while (i < n && isspace((unsigned char)p[i]))
		i++;
	if (i == n || p[i] == ';' || p[i] == '#' || p[i] == '[' || (i > 0 && rd->after_key))
		return 0;
	for (sep = i; sep < n && p[sep] != '=' && p[sep] != ':'; sep++) {
		if (was_space && p[sep] == ';')
			return 0;	/* an inline comment before any '=': no key */
		was_space = isspace((unsigned char)p[sep]) != 0;
	}
	if (sep == n || sep + 1 > (size_t)rd->max_chars)
		return 0;
	was_space = 0;
	for (end = sep + 1; end < n && !(was_space && p[end] == ';'); end++)
		was_space = isspace((unsigned char)p[end]) != 0;
	for (v = sep + 1; v < end && isspace((unsigned char)p[v]); v++)
		;
	while (end > v && isspace((unsigned char)p[end - 1]))
		end--;
	if (end - v + 1 > rd->value_cap) {
		char *b = realloc(rd->value, end - v + 1);

		if (b == NULL)
			return 0;
		rd->value = b;
		rd->value_cap = end - v + 1;
	}
	memcpy(rd->value, p + v, end - v);
	rd->value[end - v] = '\0';
	rd->value_line = rd->line;
	return sep + 1;
}

/*
 * A comment line as inih tells one: ';' or '#' first after blanks (and
 * line 1's byte-order mark), whatever came before; inih checks that ahead
 * of a value's continuation.  A comment too long for inih's buffer is
 * handed over cut: it stays a comment, and a lab's long note above a key
 * is no reason to refuse the file.
 */
static int
ini_is_comment(const struct ini_line_reader *rd, const char *p, size_t n)
{
	size_t i = 0;

	if (rd->line == 1 && n >= 3 && strncmp(p, "\xef\xbb\xbf", 3) == 0)
		i = 3;
	while (i < n && isspace((unsigned char)p[i]))
		i++;
	return i < n && (p[i] == ';' || p[i] == '#');
}

static char *
ini_read_line(char *str, int num, void *stream)
{
	struct ini_line_reader *rd = stream;
	const char *p = rd->next, *q;
	size_t n;

	if (*p == '\0' || rd->long_line || rd->cr_line || rd->section_line)
		return NULL;
	n = strcspn(p, "\n");
	rd->next = p[n] == '\n' ? p + n + 1 : p + n;
	rd->line++;
	if (n > 0 && p[n - 1] == '\r')
		n--;
	/*
	 * A CR that ends no line: inih (and fgets) break lines at LF only, so
	 * a file saved with CR line ends was one line to them, its first
	 * "[section]" or comment swallowing every key after it unread.  That
	 * line is not handed over: it is the error, at the line it starts.
	 */
	if (memchr(p, '\r', n) != NULL) {
		rd->cr_line = rd->line;
		return NULL;
	}
	rd->max_chars = num > 1 ? num - 1 : 0;
	if (n > (size_t)rd->max_chars) {
		size_t key = ini_long_key(rd, p, n);

		if (key > 0)
			n = key;
		else if (!ini_is_comment(rd, p, n))
			rd->long_line = rd->line;
		if (key == 0)
			n = (size_t)rd->max_chars;
	}
	if (num < 1)
		return NULL;
	memcpy(str, p, n);
	str[n] = '\0';
	/*
	 * Every section header inih accepts opens with '[' (after blanks and
	 * line 1's UTF-8 BOM), and the section it names changes at no other
	 * line, so the last such line is the header of a section newly named.
	 */
	q = str;
	if (rd->line == 1 && strncmp(q, "\xef\xbb\xbf", 3) == 0)
		q += 3;
	while (isspace((unsigned char)*q))
		q++;
	/*
	 * inih's own rule: after a key, a line that opens with a blank (or
	 * line 1's BOM) and is no comment is more of that key's value, handed
	 * to the handler as the key again.  The parse tells it from the key
	 * given twice by this.
	 */
	rd->continued = rd->after_key && *q != '\0' && *q != ';' && *q != '#' && q > str;
	if (*q == '[' && !rd->continued && strchr(q + 1, ']') != NULL)
		rd->after_key = 0;
	if (*q == '[') {
		const char *close = strchr(q + 1, ']');

		rd->header_line = rd->line;
		/*
		 * Cut short, "[wing <50 characters>_main]" and "..._tail]" were
		 * one section to the handler, the second wing's keys read as the
		 * first's: a vehicle with one wing, and no error.
		 */
		if (close != NULL && close - (q + 1) > INI_SECTION_CHARS) {
			rd->section_line = rd->line;
			return NULL;
		}
	}
	return str;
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

/*
 * The keys a parse has read, by section: a hash set (open addressing, a
 * power-of-two table at most half full) of "section\0key" with the line
 * of each, so a file of any length is checked in linear time and no key
 * goes unchecked past a fixed count (the readers' own lists of 64 or 128
 * stopped noting keys there, and a repeat after them was taken).
 */
struct ini_key {
	char *name;		/* section, NUL, key; NULL an empty slot */
	int line;		/* where the key was first given */
};

struct ini_keys {
	struct ini_key *slot;
	size_t cap, n;
};

static size_t
ini_key_hash(const char *section, const char *key)
{
	const unsigned char *p;
	size_t h = 2166136261u;	/* FNV-1a */

	for (p = (const unsigned char *)section; *p; p++)
		h = (h ^ *p) * 16777619u;
	h = (h ^ 0xffu) * 16777619u;	/* no byte of a name: [a] bc is not [ab] c */
	for (p = (const unsigned char *)key; *p; p++)
		h = (h ^ *p) * 16777619u;
	return h;
}

static struct ini_key *
ini_keys_find(struct ini_key *slot, size_t cap, const char *section, const char *key)
{
	size_t i = ini_key_hash(section, key) & (cap - 1);

	while (slot[i].name != NULL && (strcmp(slot[i].name, section) != 0 ||
	    strcmp(slot[i].name + strlen(section) + 1, key) != 0))
		i = (i + 1) & (cap - 1);
	return &slot[i];
}

/*
 * The line section.key was first given at, or 0 when it was not (it is
 * noted at line then); -1 out of memory.
 */
static int
ini_keys_note(struct ini_keys *t, const char *section, const char *key, int line)
{
	struct ini_key *k;
	size_t ls = strlen(section), lk = strlen(key), i;

	if (2 * (t->n + 1) > t->cap) {
		size_t cap = t->cap ? 2 * t->cap : 64;
		struct ini_key *slot = calloc(cap, sizeof *slot);

		if (slot == NULL)
			return -1;
		for (i = 0; i < t->cap; i++) {
			const char *name = t->slot[i].name;

			if (name != NULL)
				*ini_keys_find(slot, cap, name, name + strlen(name) + 1) = t->slot[i];
		}
		free(t->slot);
		t->slot = slot;
		t->cap = cap;
	}
	k = ini_keys_find(t->slot, t->cap, section, key);
	if (k->name != NULL)
		return k->line;
	if ((k->name = malloc(ls + lk + 2)) == NULL)
		return -1;
	memcpy(k->name, section, ls + 1);
	memcpy(k->name + ls + 1, key, lk + 1);
	k->line = line;
	t->n++;
	return 0;
}

static void
ini_keys_free(struct ini_keys *t)
{
	size_t i;

	for (i = 0; i < t->cap; i++)
		free(t->slot[i].name);
	free(t->slot);
}

struct ini_shim {
	struct ini_line_reader rd;
	util_ini_fn fn;
	void *user;
	const char *label;
	struct util_err first;	/* the handler's first refusal */
	int first_line;		/* its line, 0 none */
	struct ini_keys keys;	/* every section.key read */
};

/*
 * A key given twice in a section, or continued on an indented line, is
 * refused here for every reader, before its handler sees it: inih calls
 * the handler with the same key again and each reader kept the last.  No
 * reader takes a value over several lines or a key more than once.
 */
static int
ini_shim_twice(struct ini_shim *s, const char *section, const char *name, struct util_err *e)
{
	int line = ini_keys_note(&s->keys, section, name, s->rd.line);

	if (line < 0)
		return util_err_set(e, NULL, 0, NULL, "out of memory");
	/* inih names a continued key by its first 49 characters: maybe unseen */
	if (s->rd.continued)
		return util_err_set(e, NULL, 0, name,
		    "an indented line continues the value above in [%s] (a value is one line)",
		    section);
	if (line > 0)
		return util_err_set(e, NULL, 0, name, "given twice in [%s] (line %d too)", section,
		    line);
	return 0;
}

static int
ini_shim_handler(void *u, const char *section, const char *name, const char *value)
{
	struct ini_shim *s = u;
	struct util_err e;

	util_err_clear(&e);
	s->rd.after_key = 1;
	if (s->rd.value_line == s->rd.line)
		value = s->rd.value;
	if (ini_shim_twice(s, section, name, &e) == 0 &&
	    s->fn(s->user, section, name, value, &e) == 0)
		return 1;
	if (s->first_line == 0) {
		s->first = e;
		s->first_line = s->rd.line;
	}
	return 0;
}

int
util_ini_parse_string(const char *text, const char *label, util_ini_fn fn,
    void *user, struct util_err *err)
{
	struct ini_shim s = { { text, 0, 0, 0, 0, 0, 0, 0, 0, NULL, 0, 0 }, fn, user, label, { "", 0, "", "" }, 0,
		{ NULL, 0, 0 } };
	int rc, ret;

	rc = ini_parse_stream(ini_read_line, &s.rd, ini_shim_handler, &s);
	if (rc == 0 && s.first_line == 0 && s.rd.long_line == 0 && s.rd.cr_line == 0 &&
	    s.rd.section_line == 0)
		ret = 0;
	else if (rc == -2)
		ret = util_err_set(err, label, 0, NULL, "out of memory");
	/* inih goes on after an error and returns the line of the first. */
	else if (rc > 0 && rc == s.first_line)
		ret = util_err_set(err, label, rc, s.first.field, "%s", s.first.msg);
	else if (rc > 0)
		ret = util_err_set(err, label, rc, NULL,
		    "syntax error (expected [section] or key = value, at most %d characters a line)",
		    s.rd.max_chars);
	else if (s.rd.long_line > 0)
		ret = util_err_set(err, label, s.rd.long_line, NULL,
		    "syntax error (line longer than %d characters)", s.rd.max_chars);
	else if (s.rd.cr_line > 0)
		ret = util_err_set(err, label, s.rd.cr_line, NULL,
		    "syntax error (a carriage return that ends no line: lines must end in LF "
		    "or CRLF, not CR alone)");
	else if (s.rd.section_line > 0)
		ret = util_err_set(err, label, s.rd.section_line, NULL,
		    "syntax error (section name longer than %d characters)", INI_SECTION_CHARS);
	else if (s.first_line > 0)
		ret = util_err_set(err, label, s.first_line, s.first.field, "%s", s.first.msg);
	else
		ret = util_err_set(err, label, 0, NULL, "inih failed (%d)", rc);
	ini_keys_free(&s.keys);
	free(s.rd.value);
	return ret;
}

int
util_ini_parse_file(const char *path, util_ini_fn fn, void *user, struct util_err *err)
{
	char *text;
	int rc;

	/*
	 * Read the file ourselves: it refuses NUL bytes (which inih would
	 * silently treat as ends of lines) and gives one error path.
	 */
	if ((text = util_read_file(path, NULL, err)) == NULL)
		return -1;
	rc = util_ini_parse_string(text, path, fn, user, err);
	free(text);
	return rc;
}

struct ini_find {
	struct ini_line_reader rd;
	const char *section, *key;
	char prev[256];		/* the section of the handler's last call */
	int called;
	int line;		/* what was found, 0 nothing yet */
};

static int
ini_find_handler(void *u, const char *section, const char *name, const char *value)
{
	struct ini_find *f = u;
	int fresh = !f->called || strcmp(section, f->prev) != 0;

	if (fresh)
		snprintf(f->prev, sizeof f->prev, "%s", section);
	f->called = 1;
	if (f->line == 0 && strcmp(section, f->section) == 0) {
		if (f->key == NULL && fresh)
			f->line = f->rd.header_line;
		else if (f->key != NULL && strcmp(name, f->key) == 0)
			f->line = f->rd.line;
	}
	return 1;
}

/*
 * The header of a section with no keys, which inih never names to a
 * handler (a record's empty [calibration] must still point at its line).
 * Only a header at the start of a line counts: an indented "[n]" may be a
 * continuation of the key above, and a '[' at column 0 is a header to
 * inih whatever came before.
 */
static int
ini_bare_header_line(const char *text, const char *section)
{
	size_t n = strlen(section);
	const char *p = text;
	int line = 1;

	if (strncmp(p, "\xef\xbb\xbf", 3) == 0)
		p += 3;
	for (;;) {
		if (p[0] == '[' && strncmp(p + 1, section, n) == 0 && p[1 + n] == ']')
			return line;
		if ((p = strchr(p, '\n')) == NULL)
			return 0;
		p++;
		line++;
	}
}

int
util_ini_line(const char *text, const char *section, const char *key)
{
	struct ini_find f = { { text, 0, 0, 0, 0, 0, 0, 0, 0, NULL, 0, 0 }, section, key, "", 0, 0 };

	/* inih's own reading of the text, through the same reader as the parse */
	ini_parse_stream(ini_read_line, &f.rd, ini_find_handler, &f);
	free(f.rd.value);
	if (f.line == 0 && key == NULL)
		f.line = ini_bare_header_line(text, section);
	return f.line;
}
