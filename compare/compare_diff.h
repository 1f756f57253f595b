/* compare_diff.h -- the diff layer: two runs of the common format compared column by
 * column (library sx_compare_diff: columns.c, rows.c, diff.c; it links sx_mechanism
 * and GSL, no model). Foreign runs and resampling: compare_foreign.h; golden data:
 * compare_golden.h.
 *
 * What it computes. Two result directories of the common format (mechanism.h:
 * trajectory.csv, hinges.csv, forces.csv) -- analytic vs ODE, a fresh run vs golden
 * data, or results from another tool -- are compared column by column. For every
 * column c of the three files (theta, omega, delta, drive_force, and with units of their
 * own theta_2..theta_N, omega_2..omega_N; x, y, vx, vy, ax, ay of every hinge point; fx, fy, mag of every joint, prism_x and the base wrench base_fx,
 * base_fy, base_mz) with values a_k (run A) and
 * b_k (run B) on the matched rows k:
 *   max_abs      = max_k |b_k - a_k|, and where it occurs (A's t and theta);
 *   peak         = max_k max(|a_k|, |b_k|), the column's peak magnitude over the run;
 *   max_rel_peak = max_abs / peak (0 when both columns are identically 0);
 *   rms          = sqrt(mean_k (b_k - a_k)^2);
 *   stop_err     = b - a at the stop instant (the last row of each run), signed.
 * Plus one pseudo-column "t_stop" (trajectory) whose only sample is the time of the
 * last row: the stop-time difference of the two runs.
 *
 * Row matching. The last row of a run that flags it (sx_compare_input.has_stop_row:
 * every run of ours; a foreign one through its summary.json) is its stop instant
 * (theta_stop, t_end, or the motion time T in motion mode, where it may also lie on the
 * sample grid); when both runs flag one, the two stop rows are matched with each other
 * whatever their times, else no stop pair is made (t_stop is left out, a note says so)
 * and a flagged stop row is an ordinary row that may lack a partner. Every other
 * ("regular") row lies on a sample grid and is matched with the regular row of the
 * other run at the same time, |t_a - t_b| <= time_tol (default 1e-9 s). A regular row
 * without a partner between the other run's rows is an error (grid mismatch) unless,
 * in subset mode, it belongs to run A (A may be sampled more finely than B: golden data
 * keeps every n-th row), or, with common_times, it belongs to the run with more regular
 * rows (either one). With interpolate, the finer run is first resampled onto the
 * other's times (sx_compare_resample). A row before the other run's first or after its
 * last row is not compared and fails the diff (a run that stopped early never passes),
 * unless it lies after the other's stop row with the stop rows paired and t_stop
 * selected (t_stop's verdict judges the stop times), or belongs to A in subset mode, or
 * lies outside the window [t_min, t_max], which narrows the comparison. A different
 * number of units or a non-finite value is an error; a selected column one run lacks
 * (sx_compare_input.present; t_stop when a run flags no stop row) is listed in the
 * notes and fails the diff unless allow_missing (then the columns both have are
 * compared), or is an error when required (opt.require): never a silent skip.
 *
 * Pass/fail (numdiff-style, abs OR rel, with a magnitude floor): a pair passes when
 *   |a - b| <= abs_g   or   |a - b| <= rel_tol * max(|a|, |b|, floor_g),
 * abs_g the group's absolute floor (opt.group_abs, in the group's unit; else abs_tol),
 * floor_g = floor_frac * max(P_g, S_g), P_g the peak magnitude of the column's
 * quantity group (sx_compare_group: theta, omega, delta, t_stop, hinge positions,
 * velocities, accelerations, joint forces, the drive force, the base force, the base
 * moment) over all its columns and matched rows of both runs, S_g the case's kinematic
 * scale of omega, delta, the velocities and accelerations (sx_compare_diff.group_scale:
 * a quantity zero up to numerical noise, as in a static case, is judged against it, not
 * against its noise; 0 for the other groups and for tolerance-file entries). The
 * floor keeps a relative test meaningful for values near 0 (a pinned hinge at x = 0
 * in one run and 1e-8 m in the other is 1e-8 m off, not 100 %): a magnitude below
 * floor_frac of the group's scale counts as that fraction. floor_frac = 0 gives the
 * plain numdiff test, floor_frac = 1 a test relative to the group's peak. A column
 * passes when every matched pair passes; the run passes when every selected column
 * both runs have passes and nothing was left uncompared (above). A tolerance glob that
 * matches no column is an error. worst_ratio = max_k |a_k - b_k| / max(abs_g,
 * rel_tol * max(|a_k|, |b_k|, floor_g)) summarizes a column: <= 1 passes. Tolerances can
 * be given per column (fnmatch globs, first match wins) over the global abs/rel pair;
 * the floor applies to them too.
 *
 * Units: SI, as in the result files; errors carry the unit of their column.
 */
#ifndef SX_COMPARE_DIFF_H
#define SX_COMPARE_DIFF_H

#include "mechanism.h"

#include <stdio.h>

typedef enum sx_compare_file {
    SX_COMPARE_TRAJECTORY = 0,
    SX_COMPARE_HINGES = 1,
    SX_COMPARE_FORCES = 2
} sx_compare_file;

/* What a column holds (to fetch its value from an sx_result). */
typedef enum sx_compare_kind {
    SX_COMPARE_KIND_THETA,
    SX_COMPARE_KIND_OMEGA,
    SX_COMPARE_KIND_DELTA,
    SX_COMPARE_KIND_HINGE,    /* index = point, field = SX_HX..SX_HAY */
    SX_COMPARE_KIND_FORCE,    /* index = joint, field = 0 fx, 1 fy, 2 magnitude */
    SX_COMPARE_KIND_PRISM,    /* prism_x */
    SX_COMPARE_KIND_STOP_TIME,/* t of the last row (pseudo-column "t_stop") */
    SX_COMPARE_KIND_DRIVE,    /* drive_force (trajectory.csv) */
    SX_COMPARE_KIND_BASE,     /* field = SX_BASE_FX, SX_BASE_FY, SX_BASE_MZ (forces.csv) */
    SX_COMPARE_KIND_UNIT_ANGLE /* units of their own: index = unit t (2..N), field 0 theta_t
                                * (group theta), 1 omega_t (omega) (trajectory.csv) */
} sx_compare_kind;

/* Quantity group of a column (one unit each): the scale of the magnitude floor and of
 * the golden tolerances. */
typedef enum sx_compare_group {
    SX_COMPARE_GROUP_THETA = 0,    /* rad */
    SX_COMPARE_GROUP_OMEGA,        /* rad/s */
    SX_COMPARE_GROUP_DELTA,        /* rad/s^2 */
    SX_COMPARE_GROUP_TIME,         /* s: t_stop */
    SX_COMPARE_GROUP_POSITION,     /* m: hinge x, y */
    SX_COMPARE_GROUP_VELOCITY,     /* m/s: hinge vx, vy */
    SX_COMPARE_GROUP_ACCELERATION, /* m/s^2: hinge ax, ay */
    SX_COMPARE_GROUP_FORCE,        /* N: joint fx, fy, mag, prism_x */
    SX_COMPARE_GROUP_DRIVE,        /* N: drive_force */
    SX_COMPARE_GROUP_BASE_FORCE,   /* N: base_fx, base_fy */
    SX_COMPARE_GROUP_BASE_MOMENT,  /* N m: base_mz */
    SX_COMPARE_GROUP_COUNT
} sx_compare_group;

/* Name and unit of a group, e.g. "position", "m". */
const char *sx_compare_group_name(sx_compare_group g);
const char *sx_compare_group_unit(sx_compare_group g);

/* Per-column tolerance override: columns matching `glob` (fnmatch) use abs/rel. */
typedef struct sx_compare_tolerance {
    char glob[64];
    double abs_tol; /* >= 0, unit of the column */
    double rel_tol; /* >= 0, dimensionless */
    int line;       /* its line in the tolerance file (messages); 0: none */
} sx_compare_tolerance;

/* Options of a diff; fill with sx_compare_diff_default_options. */
typedef struct sx_compare_diff_options {
    double abs_tol;      /* default 1e-12, every group without its own floor */
    double rel_tol;      /* default 1e-9 */
    double floor_frac;   /* magnitude floor, fraction of the group's peak; default 0.01
                          * (1: the relative test is relative to the group's peak) */
    double group_abs[SX_COMPARE_GROUP_COUNT]; /* absolute floor per group, its unit; NaN
                          * (default): abs_tol. A tolerance file's abs wins over both. */
    double time_tol;     /* row matching, default 1e-9 s */
    const char *columns; /* comma-separated globs selecting columns; NULL: all */
    const char *require; /* globs every run must have (else SX_ERR_INPUT); NULL: none */
    int subset;          /* 1: run A may have regular rows that B lacks */
    int common_times;    /* 1: either run may be the finer: the regular rows of the run with
                          * more of them may lack a partner (compared at common times) */
    int interpolate;     /* 1: the finer run resampled (sx_compare_resample) onto the
                          * other's regular times inside its span */
    const sx_compare_tolerance *tolerances; /* per-column overrides, first match wins; a
                          * glob matching no column is SX_ERR_INPUT */
    size_t tolerance_count;
    const char *tolerances_path; /* the file they came from, for messages; NULL */
    double t_min, t_max; /* time window, s: rows outside it are left out (counted), the
                          * comparison narrowed to it; NaN (default): open */
    int allow_missing;   /* 1: selected columns a run lacks are listed (notes), not a failure */
    int units;           /* sx_compare_diff_dirs: the mechanism's unit count; 0 (default):
                          * inferred (sx_compare_run_units) */
} sx_compare_diff_options;

void sx_compare_diff_default_options(sx_compare_diff_options *opt);

/* Statistics of one column. Invariants: all finite except worst_ratio, which is
 * +inf when a difference is nonzero and both tolerances are 0, stop_err and
 * interp_est (NaN when there is none). */
typedef struct sx_compare_column {
    char name[32];          /* header name, e.g. "theta", "i_12_vx", "k_1_fy" */
    sx_compare_file file;
    sx_compare_kind kind;
    int index, field;       /* point/joint index and field, see sx_compare_kind */
    sx_compare_group group;
    double abs_tol, rel_tol;/* tolerances applied to this column */
    double floor;           /* magnitude floor floor_frac * P_g of its group */
    double max_abs;         /* max |b - a| over matched rows */
    double max_t;           /* A's t of that row */
    double max_theta;       /* A's theta of that row */
    double peak;            /* max(|a|, |b|) over matched rows */
    double max_rel_peak;    /* max_abs / peak */
    double rms;             /* root mean square of b - a over matched rows */
    double stop_err;        /* b - a at the stop rows; NaN without a stop pair */
    double interp_est;      /* --interpolate: the resampled run's error estimate (NaN: none) */
    double worst_ratio;     /* max |b - a| / allowed; <= 1 passes */
    double worst_t;         /* A's t of that row */
    size_t fail_count;      /* matched pairs out of tolerance */
    int pass;
} sx_compare_column;

/* Result of a diff. pair_a[k], pair_b[k] are the matched row indices in A and B
 * (regular rows in time order, then, when both runs flag one, the stop rows as the last
 * pair). With interpolate, the finer run's indices are those of its resampled copy. */
typedef struct sx_compare_diff {
    int units;
    size_t rows_a, rows_b;
    size_t matched;             /* pairs, stop pair included */
    size_t unmatched_a, unmatched_b; /* rows of A / B inside the window without a partner */
    /* Of those, by reason ([0]: A, [1]: B). Allowed: between the other's rows when that
     * run may be the finer (subset, common_times, interpolate), after the other's stop
     * row when the stop rows are paired and t_stop is compared, outside the other's span
     * with subset (A). Every other row outside the other's span is not compared: the
     * diff fails (pass = 0), not_compared_t its first and last time. */
    size_t finer[2], after_stop[2], subset_outside[2], not_compared[2];
    double not_compared_t[2][2];
    double span_t[2][2];        /* first and last time of each run inside the window */
    size_t outside_window[2];   /* rows left out by t_min / t_max */
    size_t missing_columns;     /* selected columns a run lacks (t_stop: no stop row
                                 * flagged): the diff fails unless allow_missing */
    int allow_missing;
    size_t *pair_a, *pair_b;    /* [matched] */
    int stop_a, stop_b;         /* 1: the run flags its last row as its stop instant */
    int stop_pair;              /* 1: both do; the last pair is the stop pair */
    int resampled;              /* 0, or 1 / 2: run A / B resampled onto the other's times */
    size_t resampled_rows;      /* the times it was resampled at */
    double t_stop_a, t_stop_b;  /* time of the last rows */
    double theta_stop_a, theta_stop_b;
    double group_peak[SX_COMPARE_GROUP_COUNT]; /* P_g over every column of the group */
    double group_abs[SX_COMPARE_GROUP_COUNT];  /* the absolute floor used per group */
    double group_scale[SX_COMPARE_GROUP_COUNT]; /* S_g, the case's kinematic scale of omega,
                                 * delta, velocity, acceleration (theta peak / T, / T^2,
                                 * position peak / T, / T^2, T the longer run's duration);
                                 * 0 for the other groups. The floor is F * max(P_g, S_g) */
    double duration;            /* T, s */
    double floor_frac, rel_tol;
    size_t column_count;
    sx_compare_column *columns; /* selected columns both runs have, in file order */
    size_t failed_columns;
    char *notes;                /* lines: columns missing or extra by run and file, the
                                 * stop rows, the resampling; NULL: none */
    int pass;
} sx_compare_diff;

/* Every column of the three files for a topology, in file order, t_stop after
 * drive_force, then (N >= 2) the units' own angles theta_2..theta_N, omega_2..omega_N
 * (cols NULL: the count alone). present[] masks follow this order. The units' own angles
 * are columns of a run whose result keeps them (sx_result.unit_angles: units of their
 * own) and of no other: a diff compares them when a run has them (tolerances as theta's
 * and omega's, their groups), counts them missing when only one run has them, and leaves
 * them out, silently, when neither has them (runs of equal units, where every unit's angle
 * is theta). */
size_t sx_compare_columns(const sx_topology *topo, sx_compare_column *cols);

/* One run of a diff and what it holds. */
typedef struct sx_compare_input {
    const sx_result *result;
    const unsigned char *present; /* [sx_compare_columns] 1: the run has it; NULL: all */
    int has_stop_row;             /* 1: its last row is its stop instant */
    const char *label;            /* in messages and notes, e.g. the directory */
    const char *extra;            /* its columns of no name of ours, for the notes; NULL */
} sx_compare_input;

/* The diff of two runs that may lack columns and stop rows: the columns both have are
 * compared, the others listed in notes (opt->require: SX_ERR_INPUT naming the missing
 * ones); the stop rows are paired only when both runs flag one (else noted and t_stop
 * left out). sx_compare_diff_results is this with every column and both stop rows. */
sx_status sx_compare_diff_inputs(const sx_compare_input *a, const sx_compare_input *b,
                                 const sx_topology *topo, const sx_compare_diff_options *opt,
                                 sx_compare_diff **out, char *err, size_t errlen);

/* Diff two results of the same topology. *out is NULL on failure; SX_ERR_INPUT for
 * a grid mismatch, different unit counts, a non-finite value, a bad glob selecting
 * nothing; the message names the row/column. */
sx_status sx_compare_diff_results(const sx_result *a, const sx_result *b,
                                  const sx_topology *topo, const sx_compare_diff_options *opt,
                                  sx_compare_diff **out, char *err, size_t errlen);

/* Read two result directories (sx_compare_foreign_read; the unit count from their column
 * names, sx_compare_foreign_units) and diff them (sx_compare_diff_inputs). */
sx_status sx_compare_diff_dirs(const char *dir_a, const char *dir_b,
                               const sx_compare_diff_options *opt, sx_compare_diff **out,
                               char *err, size_t errlen);

void sx_compare_diff_destroy(sx_compare_diff *d); /* NULL is a no-op */

/* Value of a column at one row of a result. */
double sx_compare_value(const sx_result *r, const sx_compare_column *col, size_t row);

/* Column by name, NULL if not selected. */
const sx_compare_column *sx_compare_diff_find(const sx_compare_diff *d, const char *name);

/* Print the summary lines (PASS/FAIL, the stop rows) and, for top > 0, the floors of
 * the groups and the `top` worst columns (by worst_ratio) as a table. */
void sx_compare_diff_print(const sx_compare_diff *d, FILE *out, size_t top);

/* Write every column's statistics as CSV (one header line, %.17g) to dir/name; the last
 * column interp_est (nan without resampling). */
sx_status sx_compare_diff_write_csv(const sx_compare_diff *d, const char *dir, const char *name,
                                    char *err, size_t errlen);

/* Read a tolerance file: lines "GLOB,ABS,REL" after a header "column,abs,rel";
 * blank lines and lines starting with '#' are ignored. *out is malloc'ed. */
sx_status sx_compare_tolerances_read(const char *path, sx_compare_tolerance **out,
                                     size_t *count, char *err, size_t errlen);

/* 1 if name matches one of the comma-separated globs (NULL/empty: all). A glob is an
 * fnmatch pattern with one rule more: a glob with a wildcard whose last '_'-separated part
 * is a literal field name (x, y, vx, vy, ax, ay, fx, fy, mag, mz) matches only columns of
 * that field's unit. So '*_x' is the hinges' x (m), never prism_x (N); '*_fy' the joints'
 * and the base's fy (N); '*_mz' base_mz (N m). A glob without a wildcard, or whose last
 * part has one ('prism_*', 'k_1_*'), is plain fnmatch. Tolerance files, --columns and
 * --require all use it. */
int sx_compare_glob_match(const char *globs, const char *name);

#endif /* SX_COMPARE_DIFF_H */
