/*
 * util.h - small helpers every towtank module shares: an error record that
 * names the file, line and field of bad input; strict number parsing (no
 * silent atof); escaping of user text for CSV, HTML and gnuplot; an INI
 * front end over inih that reports the line and key of the first error.
 *
 * All functions are reentrant and keep no state.
 */
#ifndef TOWTANK_UTIL_H
#define TOWTANK_UTIL_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

/*
 * Where and why input was refused.  line 0 means "no line" (a whole-file
 * or command-line problem); field "" means no particular field.  file
 * holds any path the system opens (PATH_MAX with its NUL): with 256 a
 * file deep in a network share was named cut short.
 */
struct util_err {
	char file[PATH_MAX];
	int line;
	char field[96];
	char msg[320];
};

/* Room for all of util_err_str's text: "file:line: field: msg". */
#define UTIL_ERR_STR_LEN (PATH_MAX + 96 + 320 + 32)

void util_err_clear(struct util_err *e);
/* Fill e (file, line and field may be NULL/0).  Returns -1 for tail calls. */
int util_err_set(struct util_err *e, const char *file, int line, const char *field,
    const char *fmt, ...) __attribute__((format(printf, 5, 6)));
/* "file:line: field: msg" with the absent parts left out (whole in UTIL_ERR_STR_LEN). */
const char *util_err_str(const struct util_err *e, char *buf, size_t len);

/*
 * Strict parsers: the whole string (after optional surrounding blanks) must
 * be a number; NaN, infinities, overflow and (util_parse_double) anything
 * but decimal notation, such as C's hexadecimal "0x10", are refused; 0 on
 * success, -1 otherwise with *out untouched.
 */
int util_parse_double(const char *s, double *out);
int util_parse_long(const char *s, long *out);
/* "yes/no/true/false/on/off/1/0" */
int util_parse_bool(const char *s, int *out);
/* "A:B:STEP" (STEP > 0, B >= A); counts the points, last point kept if within 1e-9 STEP. */
int util_parse_range(const char *s, double *a, double *b, double *step);

/* Write s as one CSV field (RFC 4180 quoting when needed). */
void util_csv_field(FILE *f, const char *s);
/* Write s with &, <, >, " and ' replaced by entities. */
void util_html_escape(FILE *f, const char *s);
/*
 * Copy s into buf as the body of a gnuplot single-quoted string: quotes are
 * doubled and every character outside printable ASCII (and the backquote,
 * which gnuplot expands even in some contexts) becomes '?', so user text
 * can label a plot but never run a command.
 */
void util_gnuplot_text(char *buf, size_t len, const char *s);
/*
 * Append text to the NUL-terminated string in buf (len bytes), after sep
 * (NULL: none) if buf already holds something; cut at len - 1 as
 * snprintf(buf + n, len - n, "%s%s", sep, text) would be, never overrun.
 * An empty text appends nothing, not even sep.  For notes built piece by
 * piece.
 */
void util_str_append(char *buf, size_t len, const char *sep, const char *text);
/*
 * Copy s after the first *n characters of buf (len bytes, *n < len, or
 * nothing is copied), cut at len - 1, NUL-terminated; *n moves on.  What
 * util_str_append does after its strlen(buf), for a note built of many
 * pieces that keeps its own length.
 */
void util_str_put(char *buf, size_t len, size_t *n, const char *s);
/*
 * snprintf(buf, len, "%.*f", decimals, x), the same characters and return
 * value, for the notes a model solve formats at every answer (two
 * snprintf calls were 5 % of a coupled equilibrium point).  Exact for
 * finite x with |x| 10^decimals < 2^52 and decimals 0..6 (the rest goes
 * to snprintf), in the default rounding mode: see util.c.
 */
int util_fmt_fixed(char *buf, size_t len, double x, int decimals);

/*
 * The plural ending of a count's noun: "" for 1, "s" for any other count
 * (0 runs, 1 run, 2 runs), as printf("%d run%s", n, util_plural_s(n)).
 * The messages said "1 runs" (T35); every noun they count takes an s.
 */
const char *util_plural_s(long long n);

/*
 * A range of counted things for a message: "scan 5" for one (first ==
 * last), "scans 5..9" for more, noun singular ("scan"); returns buf.  The
 * messages said "scans 5..5 lost (1 scan)" (T36).
 */
const char *util_range_fmt(char *buf, size_t len, const char *noun, long long first,
    long long last);

/*
 * The directory path lies in, into buf: "." for a bare name, "/" for a
 * name in the root, else path up to its last '/'.  0, or -1 when buf
 * (len bytes) cannot hold it.
 */
int util_path_dir(const char *path, char *buf, size_t len);

/* Read a whole file into a NUL-terminated malloc'd buffer (caller frees). */
char *util_read_file(const char *path, size_t *len, struct util_err *e);

/*
 * An on/off environment variable (TANK_VERBOSE, TANK_DB_TRACE): unset, empty
 * or "0" is off, any other value on, so that a script's NAME=0 says off.
 */
int util_env_flag(const char *name);

/*
 * Standard input, output and error each held by something: one the
 * caller's shell closed (tank >&-, tankd <&-) gets /dev/null, read-only, so
 * that the next file the program opens does not become its fd 0, 1 or 2,
 * where a printf meant for the terminal would land in a report or a
 * calibration record, or tankd's start-up pipe would be taken for its
 * output; writing to an output given this way fails (EBADF), so
 * util_stdout_close still says the output was closed.  -1 if /dev/null
 * cannot be opened.  First thing in main.
 */
int util_stdio_guard(void);

/*
 * Flush and close stdout, the last thing a command does: the errors a full
 * disk (ENOSPC from >/dev/full), a closed output (EBADF) or a failing
 * device give only here, where buffered output is written, are said on
 * stderr as "PROG: writing standard output: why" and make the status 1,
 * so a command whose output was lost never exits 0.  A command that failed
 * already (rc not 0) has said why: rc stays, and nothing more is said.
 */
int util_stdout_close(const char *prog, int rc);

/* Seconds since the epoch, and an ISO-8601 UTC string of it (buf >= 32). */
double util_now_s(void);
const char *util_utc_iso(double t_s, char *buf, size_t len);
/*
 * The seconds since the epoch of "YYYY-MM-DDTHH:MM:SS[.mmm]Z" (what
 * util_utc_iso writes and the database stores; what follows the seconds
 * is ignored), NAN when s does not start like that with a real day and
 * time: digits in place, year 1970 on, month 1-12, a day of that month,
 * 00-23:00-59:00-59 (timegm knows no leap second, util_utc_iso never
 * writes one).
 */
double util_utc_parse(const char *s);
/* CLOCK_MONOTONIC seconds. */
double util_mono_s(void);

/*
 * INI front end over inih.  The handler returns 0 to accept a key or -1
 * after filling err (msg and field; the line is filled in here).  A key
 * given twice in a section (in one [section] or two of that name) is
 * refused here, "KEY: given twice in [SECTION] (line N too)" at the second
 * with N the first, and so is an indented line that inih reads as more of
 * the value above: the handler sees each section.key once.  Returns 0, or
 * -1 with err describing the first problem: a refusal, a syntax error, or
 * a line longer than inih's buffer (the parse stops there).
 */
typedef int (*util_ini_fn)(void *user, const char *section, const char *key,
    const char *value, struct util_err *err);
int util_ini_parse_file(const char *path, util_ini_fn fn, void *user, struct util_err *err);
/* Same on a string; label names it in messages (usually its file name). */
int util_ini_parse_string(const char *text, const char *label, util_ini_fn fn,
    void *user, struct util_err *err);

/*
 * Line (1-based) in INI text of key inside [section] as inih reads them
 * (the first, if given twice), or with key NULL of the header of the
 * section's first key, or of its header when it has none (inih never names
 * such a section: its header is the first line opening with "[section]");
 * 0 when absent.  For whole-file checks made after the parse.
 */
int util_ini_line(const char *text, const char *section, const char *key);

/* "VERSION (git revision)", e.g. "0.1.0 (91ba144)"; static storage. */
const char *util_version(void);

#define UTIL_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

#endif
