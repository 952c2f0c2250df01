/*
 * section.c - wing-section geometry: coordinate text (Selig, Lednicer),
 * NACA 4-digit generation, the flat plate, and interpolation.
 *
 * Every section ends up in one normalised form (section.h): leading edge
 * at (0, 0), trailing-edge midpoint at (1, 0).  A coordinate file is
 * translated, rotated and scaled into that frame, so a file whose chord is
 * not on its x axis (Glenn Martin 3 has its leading edge at y = 0.0245)
 * gets the same chord line a designer would draw.  The lower surface is
 * later read by the channel-flow integral as a polyline (linear
 * interpolation between the tabulated points): a spline would overshoot
 * between sparse points (Glenn Martin 3 has 17 on its lower surface) and
 * would no longer reproduce the reference values of aerodynamics.md.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/util.h"
#include "model/section.h"

#define MAX_RAW (2 * SECTION_MAX_PTS + 8)
#define N_CAMBER 161

struct raw {
	int n;
	double x[MAX_RAW], y[MAX_RAW];
	int line[MAX_RAW];
	int lo_line[SECTION_MAX_PTS];	/* each lower-surface point's line, repeats dropped */
};

static double
interp_lin(const double *x, const double *y, int n, double xq)
{
	int lo = 0, hi = n - 1, mid;

	if (xq <= x[0])
		return y[0];
	if (xq >= x[n - 1])
		return y[n - 1];
	while (hi - lo > 1) {
		mid = (lo + hi) / 2;
		if (x[mid] <= xq)
			lo = mid;
		else
			hi = mid;
	}
	return y[lo] + (y[hi] - y[lo]) * (xq - x[lo]) / (x[hi] - x[lo]);
}

double
section_lower_at(const struct section *s, double x)
{
	return interp_lin(s->xl, s->yl, s->n_lo, x);
}

double
section_upper_at(const struct section *s, double x)
{
	return interp_lin(s->xu, s->yu, s->n_up, x);
}

/*
 * Split one line into exactly two finite numbers.  0; -2 when the line does
 * not hold two fields; -1 when a field is not a number (*bad = "x" or "y").
 */
static int
two_numbers(char *line, double *a, double *b, const char **bad)
{
	char *tok[3];
	int nt = 0;
	char *p = line, *save = NULL;

	while (nt < 3 && (tok[nt] = strtok_r(p, " \t,\r", &save)) != NULL) {
		nt++;
		p = NULL;
	}
	*bad = "";
	if (nt != 2)
		return -2;
	if (util_parse_double(tok[0], a) != 0) {
		*bad = "x";
		return -1;
	}
	if (util_parse_double(tok[1], b) != 0) {
		*bad = "y";
		return -1;
	}
	return 0;
}

static int
only_blank(const char *s)
{
	while (*s != '\0' && isspace((unsigned char)*s))
		s++;
	return *s == '\0';
}

/* Mean line of a coordinate section at cosine-spaced stations. */
static void
camber_from_surfaces(struct section *s)
{
	int i;
	double x;

	s->n_cam = N_CAMBER;
	for (i = 0; i < N_CAMBER; i++) {
		x = 0.5 * (1.0 - cos(M_PI * i / (N_CAMBER - 1)));
		s->xc[i] = x;
		s->yc[i] = 0.5 * (section_upper_at(s, x) + section_lower_at(s, x));
	}
}

/*
 * Copy one surface (indices i0..i1 of raw, step +1 or -1) into x, y in the
 * chord frame; checks it is single-valued in x.  lines (or NULL) gets each
 * kept point's line: a repeated point is dropped, so the k-th point kept
 * is not the k-th of the file, and a later refusal of a point must name
 * its own line.
 */
static int
take_surface(const struct raw *r, int i0, int i1, int step, double xle, double yle,
    double ux, double uy, double chord, double *x, double *y, int *lines, int *n,
    const char *which, const char *label, struct util_err *err)
{
	int i, k = 0;
	double dx, dy, xn, yn;

	for (i = i0;; i += step) {
		dx = r->x[i] - xle;
		dy = r->y[i] - yle;
		xn = (dx * ux + dy * uy) / chord;
		yn = (dy * ux - dx * uy) / chord;
		if (k > 0 && xn <= x[k - 1]) {
			if (xn == x[k - 1] && yn == y[k - 1])
				goto next;	/* a repeated point */
			return util_err_set(err, label, r->line[i], which,
			    "%s surface is not single-valued in x (x %.6g after %.6g)",
			    which, xn, x[k - 1]);
		}
		if (k >= SECTION_MAX_PTS)
			return util_err_set(err, label, r->line[i], which,
			    "more than %d points on the %s surface", SECTION_MAX_PTS, which);
		x[k] = xn;
		y[k] = yn;
		if (lines != NULL)
			lines[k] = r->line[i];
		k++;
	next:
		if (i == i1)
			break;
	}
	if (k < 3)
		return util_err_set(err, label, r->line[i0], which,
		    "%s surface has fewer than 3 points", which);
	*n = k;
	return 0;
}

int
section_parse_text(const char *text, const char *label, struct section *out,
    struct util_err *err)
{
	struct raw *r = NULL;
	struct section *s = NULL;
	char *copy = NULL, *line, *p;
	const char *bad;
	char name[SECTION_NAME_LEN] = "";
	int lineno = 0, rc = -1, ile, i, lednicer = 0, nup = 0, nlo = 0, cnt_line = 0;
	double a, b, xle, yle, xte, yte, ux, uy, chord;

	if (label == NULL)
		label = "section";
	if (text == NULL) {
		util_err_set(err, label, 0, NULL, "no text");
		goto out;
	}
	r = calloc(1, sizeof *r);
	s = calloc(1, sizeof *s);
	copy = strdup(text);
	if (r == NULL || s == NULL || copy == NULL) {
		util_err_set(err, label, 0, NULL, "out of memory");
		goto out;
	}
	/* strtok_r would merge empty lines and lose the count: split by hand. */
	for (p = copy; p != NULL; ) {
		line = p;
		p = strchr(p, '\n');
		if (p != NULL)
			*p++ = '\0';
		lineno++;
		if (only_blank(line))
			continue;
		if (name[0] == '\0' && r->n == 0 && !lednicer) {
			char tmp[256];

			snprintf(tmp, sizeof tmp, "%s", line);
			if (two_numbers(tmp, &a, &b, &bad) != 0) {
				/* the name line */
				while (*line != '\0' && isspace((unsigned char)*line))
					line++;
				snprintf(name, sizeof name, "%s", line);
				for (i = (int)strlen(name) - 1; i >= 0 && isspace((unsigned char)name[i]); i--)
					name[i] = '\0';
				continue;
			}
		}
		if ((i = two_numbers(line, &a, &b, &bad)) != 0) {
			util_err_set(err, label, lineno, bad, i == -2 ?
			    "expected two numbers 'x y' on a coordinate line" :
			    "not a finite number");
			goto out;
		}
		if (r->n == 0 && !lednicer && a > 1.5 && b > 1.5 && a == floor(a) && b == floor(b)) {
			/* Lednicer: the point counts of the two surfaces */
			lednicer = 1;
			cnt_line = lineno;
			/* Range-check as doubles: a count beyond INT_MAX would overflow the cast. */
			if (a > SECTION_MAX_PTS || b > SECTION_MAX_PTS) {
				util_err_set(err, label, lineno, "counts",
				    "Lednicer point counts %.6g %.6g out of range 3..%d", a, b,
				    SECTION_MAX_PTS);
				goto out;
			}
			nup = (int)a;
			nlo = (int)b;
			if (nup < 3 || nlo < 3) {
				util_err_set(err, label, lineno, "counts",
				    "Lednicer point counts %d %d out of range 3..%d", nup, nlo,
				    SECTION_MAX_PTS);
				goto out;
			}
			continue;
		}
		if (r->n >= MAX_RAW) {
			util_err_set(err, label, lineno, "", "more than %d points", MAX_RAW);
			goto out;
		}
		if (fabs(a) > 10.0 || fabs(b) > 10.0) {
			util_err_set(err, label, lineno, fabs(a) > 10.0 ? "x" : "y",
			    "coordinate %.6g is not a chord-normalised ordinate", fabs(a) > 10 ? a : b);
			goto out;
		}
		r->x[r->n] = a;
		r->y[r->n] = b;
		r->line[r->n] = lineno;
		r->n++;
	}
	if (r->n == 0) {
		util_err_set(err, label, 0, NULL, "no coordinates");
		goto out;
	}
	snprintf(s->name, sizeof s->name, "%s", name[0] != '\0' ? name : label);

	if (lednicer) {
		if (r->n != nup + nlo) {
			util_err_set(err, label, cnt_line, "counts",
			    "Lednicer counts say %d + %d points, the file has %d", nup, nlo, r->n);
			goto out;
		}
		xle = r->x[0] < r->x[nup] ? r->x[0] : r->x[nup];
		yle = r->x[0] < r->x[nup] ? r->y[0] : r->y[nup];
		xte = 0.5 * (r->x[nup - 1] + r->x[r->n - 1]);
		yte = 0.5 * (r->y[nup - 1] + r->y[r->n - 1]);
	} else {
		/*
		 * r->n >= 1 here, so r->line[r->n - 1] is a point's line: a file
		 * with no coordinate line (empty, blank, a name only, a Lednicer
		 * counts line only) is refused above as "no coordinates", and
		 * every other line either adds a point or is refused where it is
		 * (test_bad_section_text holds each such file).
		 */
		if (r->n < 5) {
			util_err_set(err, label, r->line[r->n - 1], "",
			    "only %d point%s: a section needs at least 3 per surface", r->n,
			    util_plural_s(r->n));
			goto out;
		}
		ile = 0;
		for (i = 1; i < r->n; i++)
			if (r->x[i] < r->x[ile])
				ile = i;
		xle = r->x[ile];
		yle = r->y[ile];
		xte = 0.5 * (r->x[0] + r->x[r->n - 1]);
		yte = 0.5 * (r->y[0] + r->y[r->n - 1]);
		nup = ile + 1;
		nlo = r->n - ile;
	}
	chord = hypot(xte - xle, yte - yle);
	if (!(chord > 1e-6)) {
		util_err_set(err, label, 0, NULL, "degenerate chord (leading and trailing edge coincide)");
		goto out;
	}
	ux = (xte - xle) / chord;
	uy = (yte - yle) / chord;
	if (lednicer) {
		if (take_surface(r, 0, nup - 1, 1, xle, yle, ux, uy, chord, s->xu, s->yu, NULL,
		    &s->n_up, "upper", label, err) != 0 ||
		    take_surface(r, nup, r->n - 1, 1, xle, yle, ux, uy, chord, s->xl, s->yl, r->lo_line,
		    &s->n_lo, "lower", label, err) != 0)
			goto out;
	} else {
		if (nup < 3 || nlo < 3) {
			util_err_set(err, label, r->line[nup < 3 ? 0 : r->n - 1], nup < 3 ? "upper" : "lower",
			    "the %s surface has fewer than 3 points (Selig order: upper trailing "
			    "edge, round the leading edge, lower trailing edge)", nup < 3 ? "upper" : "lower");
			goto out;
		}
		if (take_surface(r, nup - 1, 0, -1, xle, yle, ux, uy, chord, s->xu, s->yu, NULL,
		    &s->n_up, "upper", label, err) != 0 ||
		    take_surface(r, nup - 1, r->n - 1, 1, xle, yle, ux, uy, chord, s->xl, s->yl,
		    r->lo_line, &s->n_lo, "lower", label, err) != 0)
			goto out;
	}
	if (s->xu[s->n_up - 1] < 0.5 || s->xl[s->n_lo - 1] < 0.5) {
		util_err_set(err, label, 0, NULL,
		    "a surface ends before mid-chord: not a Selig or Lednicer section");
		goto out;
	}
	/* The surfaces must not cross (a swapped or mangled file). */
	for (i = 0; i < s->n_lo; i++) {
		double yu = section_upper_at(s, s->xl[i]);

		if (s->yl[i] > yu + 1e-4) {
			util_err_set(err, label, r->lo_line[i], "y",
			    "lower surface above the upper one at x = %.4f (%.5f > %.5f)",
			    s->xl[i], s->yl[i], yu);
			goto out;
		}
	}
	camber_from_surfaces(s);
	s->t_max = 0.0;
	for (i = 0; i < s->n_cam; i++) {
		double t = section_upper_at(s, s->xc[i]) - section_lower_at(s, s->xc[i]);

		if (t > s->t_max)
			s->t_max = t;
	}
	*out = *s;
	rc = 0;
out:
	free(copy);
	free(r);
	free(s);
	return rc;
}

void
section_flat_plate(struct section *out)
{
	int i;

	memset(out, 0, sizeof *out);
	snprintf(out->name, sizeof out->name, "flat plate");
	out->n_up = out->n_lo = 3;
	for (i = 0; i < 3; i++) {
		out->xu[i] = out->xl[i] = 0.5 * i;
		out->yu[i] = out->yl[i] = 0.0;
	}
	out->n_cam = 3;
	for (i = 0; i < 3; i++) {
		out->xc[i] = 0.5 * i;
		out->yc[i] = 0.0;
	}
}

/* NACA 4-digit mean line and its slope (Abbott & von Doenhoff eq. 6.4). */
static void
naca4_camber(double m, double p, double x, double *yc, double *dyc)
{
	if (m == 0.0 || p == 0.0) {
		*yc = 0.0;
		*dyc = 0.0;
	} else if (x < p) {
		*yc = m / (p * p) * (2.0 * p * x - x * x);
		*dyc = 2.0 * m / (p * p) * (p - x);
	} else {
		*yc = m / ((1.0 - p) * (1.0 - p)) * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x);
		*dyc = 2.0 * m / ((1.0 - p) * (1.0 - p)) * (p - x);
	}
}

int
section_naca4(const char *code, int npts, struct section *out, struct util_err *err)
{
	struct section *s;
	const char *d = code;
	double m, p, t, x, yt, yc, dyc, th;
	int i;

	if (code == NULL)
		return util_err_set(err, NULL, 0, "airfoil", "no NACA code");
	if (strncasecmp(d, "naca", 4) == 0)
		d += 4;
	while (*d == ' ' || *d == '-')
		d++;
	if (strlen(d) != 4 || !isdigit((unsigned char)d[0]) || !isdigit((unsigned char)d[1]) ||
	    !isdigit((unsigned char)d[2]) || !isdigit((unsigned char)d[3]))
		return util_err_set(err, NULL, 0, "airfoil",
		    "'%s' is not a NACA 4-digit code (like naca4412)", code);
	m = (d[0] - '0') / 100.0;
	p = (d[1] - '0') / 10.0;
	t = ((d[2] - '0') * 10 + (d[3] - '0')) / 100.0;
	if (t <= 0.0)
		return util_err_set(err, NULL, 0, "airfoil", "NACA %s has zero thickness", d);
	if ((m > 0.0) != (p > 0.0))
		return util_err_set(err, NULL, 0, "airfoil",
		    "NACA %s: camber and its position must both be zero or both non-zero", d);
	if (npts < 3 || npts > SECTION_MAX_PTS)
		return util_err_set(err, NULL, 0, "airfoil", "NACA points %d out of range 3..%d",
		    npts, SECTION_MAX_PTS);
	if ((s = calloc(1, sizeof *s)) == NULL)
		return util_err_set(err, NULL, 0, "airfoil", "out of memory");
	snprintf(s->name, sizeof s->name, "NACA %s", d);
	s->t_max = t;
	s->n_up = s->n_lo = npts;
	for (i = 0; i < npts; i++) {
		x = 0.5 * (1.0 - cos(M_PI * i / (npts - 1)));
		yt = 5.0 * t * (0.2969 * sqrt(x) - 0.1260 * x - 0.3516 * x * x +
		    0.2843 * x * x * x - 0.1015 * x * x * x * x);
		naca4_camber(m, p, x, &yc, &dyc);
		th = atan(dyc);
		s->xu[i] = x - yt * sin(th);
		s->yu[i] = yc + yt * cos(th);
		s->xl[i] = x + yt * sin(th);
		s->yl[i] = yc - yt * cos(th);
	}
	/* The chord line of the generated section already joins (0,0) to the
	 * trailing-edge midpoint (1, 0): the thickness is laid off normal to
	 * the mean line, symmetric about it. */
	s->n_cam = N_CAMBER;
	for (i = 0; i < N_CAMBER; i++) {
		x = 0.5 * (1.0 - cos(M_PI * i / (N_CAMBER - 1)));
		naca4_camber(m, p, x, &yc, &dyc);
		s->xc[i] = x;
		s->yc[i] = yc;
	}
	*out = *s;
	free(s);
	return 0;
}

int
section_builtin(const char *name, struct section *out, struct util_err *err)
{
	if (name == NULL)
		return 1;
	if (strcasecmp(name, "flat") == 0 || strcasecmp(name, "flatplate") == 0 ||
	    strcasecmp(name, "flat-plate") == 0) {
		section_flat_plate(out);
		return 0;
	}
	if (strncasecmp(name, "naca", 4) == 0 && strchr(name, '/') == NULL && strchr(name, '.') == NULL)
		return section_naca4(name, SECTION_NACA_PTS, out, err) == 0 ? 0 : -1;
	return 1;
}
