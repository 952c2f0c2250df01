/*
 * report.h - the validation report of one session: the in-memory result
 * of reducing and comparing its runs, and the writers that turn it into
 * figures (gnuplot), report.html, report.md, runs.csv and comparison.csv.
 *
 * struct report_data is a plain value filled by report_session_load()
 * (report_session.c: database + vehicle + model) or by hand in tests; the
 * writers only read it, so what they print is exactly what was computed.
 * Every string in it may be hostile (run notes, names, paths): the writers
 * escape each one for its destination (HTML entities, CSV quoting,
 * gnuplot's single-quoted text) and no string is ever part of a file name
 * or a command.
 */
#ifndef TOWTANK_REPORT_H
#define TOWTANK_REPORT_H

#include <stddef.h>

#include "report/reduce.h"

struct util_err;

/*
 * A time history for the plot, decimated to at most REPORT_HIST_MAX points
 * (report_series_decimate).  Each channel has its own times: a decimated
 * channel's points are its own extremes, each at its own scan.  A sample
 * with no number (a missing or damaged block) is a gap in the plot: a
 * NaN point, or, where decimation left the NaN samples out, a gap flag
 * on the point after them.
 */
#define REPORT_HIST_MAX 3000
struct report_series {
	size_t n;
	double *t_s, *speed_mps;	/* owned; the speed's times and values */
	double *drag_t_s, *drag_n;	/* owned; NULL when no drag */
	double *trim_t_s, *trim_deg;	/* owned; NULL when no trim */
	/* owned, per channel: 1 where samples with no number lie between point k - 1 and point k; NULL: none */
	unsigned char *speed_gap, *drag_gap, *trim_gap;
};

/* One channel's statistics in the window, for the per-channel table. */
struct report_chan {
	char name[64], quantity[64], unit[64], calib_id[64];
	struct reduce_stats st;		/* st.u and st.u_exp include u_zero and u_hyst */
	double u_zero;			/* u_A of the at-rest zero subtracted (0: none) */
	double u_hyst;			/* the calibration's hysteresis h as h / (2 sqrt 3) (0: none recorded) */
	double hyst_dof;		/* u_hyst's degrees of freedom, h^2 / (4 s_fit^2) (GUM G.4.2); INFINITY: s_fit 0 */
	int calib_dof;			/* the calibration fit's degrees of freedom (0: none) */
};

struct report_run {
	long run_id;
	int seq;
	char *note;			/* owned, may be hostile */
	char status[16];		/* the run's acquisition status */
	double nominal_speed_mps;	/* NaN if none */
	int usable;			/* 0: why says why it was left out */
	char why[512];
	/* Steady window in force, as detected, and who set it. */
	double t1_s, t2_s, auto_t1_s, auto_t2_s;
	int window_operator;
	double sample_rate_hz;
	size_t n_chan;
	struct report_chan *chan;	/* owned */
	/* Means and standard uncertainties (u; U = 2u is printed). */
	double speed_mps, u_speed_mps, drag_n, u_drag_n, trim_deg, u_trim_deg;
	double water_temperature_c, density_kgpm3, viscosity_m2ps;
	struct reduce_nondim nd;
	/*
	 * The wetted surface C_T, C_F (Re) and the 2-D extrapolation are on:
	 * "running" (planing prediction: lambda b^2 / cos beta, length lambda b)
	 * or "static" (the vehicle's area and L_WL); "" before compare_run.
	 */
	char wetted_ref[8];
	double wetted_area_m2, wetted_length_m;
	double u_r_over_w;
	int repeat_group;
	/* Model-scale prediction at the measured mean speed and water. */
	int pred_ok;			/* a prediction exists (any status but EINVAL) */
	int pred_status;
	char pred_phase[24], pred_note[512];
	double r_over_w_pred, trim_deg_pred;	/* NaN when pred_ok is 0 */
	/*
	 * The prediction's standard uncertainty from the measured speed's:
	 * |R/W_pred(V + u_V) - R/W_pred(V - u_V)| / 2, the slope over the
	 * speed's own u times u_V (NaN: not computed).
	 */
	double u_r_over_w_pred_speed;
	/* 1: V - u_V and V + u_V fall on different sides of take-off, or one has no equilibrium */
	int u_pred_speed_straddles;
	/*
	 * Full scale: the run extrapolated (2-D) and the full-scale prediction.
	 * ship_ok 0 (refused, or not tried): ship and the ship_* doubles NaN.
	 */
	int ship_ok;
	char ship_why[256];		/* ship_ok 0 after a try: why it was not extrapolated */
	struct reduce_ship ship;
	double ship_u_r_over_w;
	int ship_pred_status;
	double ship_r_over_w_pred, ship_trim_deg_pred;
	struct report_series hist;
};

struct report_curve {
	size_t n;
	double *fn_vol, *r_over_w, *trim_deg;	/* owned */
	unsigned char *airborne;	/* owned; 1: the hull clear, the wings carry the weight */
};

struct report_group {
	int group;
	double speed_mps;		/* mean measured speed */
	struct reduce_spread r_over_w, trim_deg;
	char runs[96];			/* "3, 4, 7" */
};

struct report_calib_ref {
	char id[64], instrument[64], quantity[64], unit[64], date[32];
};

/* An event of the session (overrun, clip, note, ...), as recorded. */
struct report_event {
	long run_id;			/* 0: the session's */
	char t_utc[32], kind[64], detail[1024];
};
#define REPORT_EVENTS_MAX 500		/* shown; the rest are counted */

struct report_data {
	long session_id;
	char *tank, *model, *operator_name, *session_note, *created_utc, *software_version;
	char *vehicle_label, *method;	/* vehicle file (or "session"), aero method */
	/*
	 * Provenance: the database file (absolute path) and the vehicle text
	 * the runs were compared with, identified by its CRC-32 (zlib's, the
	 * one db/ checks blocks with; no SHA-256 is linked) and its length.
	 * vehicle_text_bytes 0: no vehicle text.
	 */
	char *db_path;
	/*
	 * How the runs were acquired: each distinct source and timing text
	 * the runs (zero records too) recorded, "SOURCE (TIMING)", joined by
	 * "; " with the number of runs each when they differ.  "sim" marks a
	 * simulated tank, "replay" a copy of another session.
	 */
	char *acquisition;
	unsigned long vehicle_crc32;
	size_t vehicle_text_bytes;
	char water_kind[8];
	double water_temperature_c, density_kgpm3, viscosity_m2ps;
	double scale;			/* the session's (the vehicle file's without one) */
	double scale_used;		/* the vehicle file's: what full scale is computed with */
	double sample_rate_hz;
	double ship_density_kgpm3, ship_viscosity_m2ps, ship_mass_kg, model_mass_kg;
	int ship_friction_line;		/* enum friction_line of C_FM, C_FS (the vehicle's) */
	size_t n_runs;
	size_t n_zero;			/* the session's zero records (not in runs) */
	struct report_run *runs;	/* owned */
	size_t n_groups;
	struct report_group *groups;	/* owned */
	size_t n_calibs;
	struct report_calib_ref *calibs;	/* owned */
	size_t n_events, n_events_total;
	struct report_event *events;	/* owned */
	struct report_curve pred_model, pred_ship;
	int have_pred, have_ship;
	/* Error summaries over usable runs with a prediction (n = 0: none). */
	struct reduce_errors err_r_over_w, err_trim_deg, err_ship_r_over_w;
	char generated_utc[32];
};

void report_data_free(struct report_data *d);

/* Usable runs, the summaries and the groups, from the runs already filled. */
int report_data_summarise(struct report_data *d, double group_tol_mps);

/*
 * Write resistance.{png,svg,pdf}, trim.{png,svg,pdf}, resistance_ship.*,
 * trim_ship.* and run_SEQ.png for each run into dir (which must exist).
 * progress (may be NULL) is called with a short text after each figure.
 */
int report_figures_write(const struct report_data *d, const char *dir,
    void (*progress)(const char *what), struct util_err *err);

/* report.html (self-contained, figures inlined), report.md, runs.csv, comparison.csv. */
int report_docs_write(const struct report_data *d, const char *dir, struct util_err *err);

#endif
