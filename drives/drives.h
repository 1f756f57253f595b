/* drives.h -- drives compared: a case's own drive against prescribed profiles over the
 * same travel in the same time, and the force envelopes designers size hinges from.
 *
 * The case's own drive first (force, table or motion mode, forward or inverse dynamics),
 * then each prescribed profile s(u) of docs/model.md ([drive] mode = motion: cycloidal,
 * quintic) from the case's theta0 to its theta_stop in the time T (default: the first
 * run's t_stop), the slider force that realises it by inverse dynamics. Each drive in the
 * analytic model and in each engine asked for (compare's registry, compare.h: the
 * engines stay independent of analytic); an engine that refuses a drive (MuJoCo in
 * motion mode) is recorded as refused with its message. Everything here reads the
 * topology's joints by name (forces.csv order), so that a chain of other units works as
 * soon as the topology describes it.
 *
 * Envelope (envelope.c): each run's joint force magnitude binned against theta (the
 * largest |F| in each theta bin), and over the runs of one model the envelope: the
 * largest per joint and bin with the run that sets it. */
#ifndef SX_DRIVES_H
#define SX_DRIVES_H

#include "mechanism.h"

#include <stdio.h>

enum { SX_DRIVES_MAX_PROFILES = 2, SX_DRIVES_MAX_ENGINES = 4, SX_DRIVES_MAX_RUNS = 3 };

/* Options; fill with sx_drives_default_options. */
typedef struct sx_drives_options {
    size_t profile_count;                            /* default 2: cycloidal, quintic */
    sx_motion_profile profiles[SX_DRIVES_MAX_PROFILES];
    double time;           /* T of the profiles, s; NaN (default): the first run's t_stop */
    size_t engine_count;   /* default 0: the analytic model alone */
    char engines[SX_DRIVES_MAX_ENGINES][16];
    double engine_settings[SX_DRIVES_MAX_ENGINES]; /* NaN: the engine's default below */
    size_t theta_bins;     /* envelope bins over [min, max] of theta0, theta_stop; default 24 */
    FILE *progress;        /* one line per finished run; NULL: none */
} sx_drives_options;

void sx_drives_default_options(sx_drives_options *opt);

/* The default setting of an engine in a drives comparison: ODE dt 2.5e-4 s (its forces'
 * floor sits below, odesim/README.md), Simbody accuracy 1e-10, MuJoCo dt 2.5e-4 s;
 * NaN for a name it does not know. */
double sx_drives_engine_default_setting(const char *engine);

/* Parse "cycloidal,quintic" into opt (SX_ERR_INPUT with a message naming the word). */
sx_status sx_drives_parse_profiles(const char *list, sx_drives_options *opt, char *err,
                                   size_t errlen);
/* Parse "ode,simbody=1e-9" (ENGINE or ENGINE=SETTING) into opt; every name must be a
 * registry engine other than the reference ("analytic" is always run). */
sx_status sx_drives_parse_engines(const char *list, sx_drives_options *opt, char *err,
                                  size_t errlen);

/* One joint's largest |F| in a run. */
typedef struct sx_drives_joint_peak {
    double force, t, theta; /* N, s, rad */
    double ratio;           /* force / the first drive's (same model, same joint); NaN: n/a */
} sx_drives_joint_peak;

/* One run: a drive in a model. */
typedef struct sx_drives_run {
    char model[16];          /* "analytic", "ode", ... */
    char settings[128];      /* the model's settings line */
    sx_status status;        /* SX_OK; SX_ERR_INPUT: the model refuses the drive */
    char msg[SX_ERRLEN];     /* the reason when status != SX_OK */
    sx_result *result;       /* owned; NULL unless SX_OK */
    double wall_time;        /* s */
    double t_end, theta_end, omega_end;     /* the last row */
    int peak_joint;          /* the joint of the largest |F| over every joint and row */
    double peak, peak_t, peak_theta, peak_ratio;
    double drive_min, drive_max;            /* N, over the rows */
    double drive_peak, drive_peak_t;        /* signed F at the largest |F| */
    double base_force, base_force_t;        /* largest |(base_fx, base_fy)| */
    double base_moment, base_moment_t;      /* largest |base_mz| */
    sx_drives_joint_peak *joints;           /* [joint_count] */
} sx_drives_run;

/* One drive: its case and its runs, one per model. */
typedef struct sx_drives_drive {
    char name[32];   /* "constant", "table", "cycloidal", "quintic" */
    char label[96];  /* "constant F = -40 N", "cycloidal, T = 2.675 s" */
    int own;         /* 1: the case's own drive */
    sx_case *kase;   /* the case it ran (the profiles: the base case in motion mode) */
    sx_status status;      /* SX_ERR_INPUT: the case cannot take the profile */
    char msg[SX_ERRLEN];
    sx_drives_run runs[1 + SX_DRIVES_MAX_ENGINES]; /* [model], models[] order */
} sx_drives_drive;

/* The envelope of one model: for each joint and theta bin the largest |F| over its
 * drives, and the drive (index) and t that set it (-1, NaN: no row in the bin). */
typedef struct sx_drives_envelope {
    size_t bins;
    double theta_lo, theta_hi;   /* the bins' span, rad */
    double *force;               /* [joint_count][bins] */
    int *drive;                  /* [joint_count][bins] */
    double *t;                   /* [joint_count][bins] */
} sx_drives_envelope;

typedef struct sx_drives {
    sx_topology *topo;
    double time;           /* T of the profiles, s */
    size_t model_count;    /* 1 + engines */
    char models[1 + SX_DRIVES_MAX_ENGINES][16];
    char model_titles[1 + SX_DRIVES_MAX_ENGINES][48];
    size_t drive_count;
    sx_drives_drive drives[1 + SX_DRIVES_MAX_PROFILES];
    sx_drives_envelope envelopes[1 + SX_DRIVES_MAX_ENGINES]; /* [model] */
} sx_drives;

/* Run the comparison of case c. SX_ERR_INPUT (message) for options that cannot be
 * used; a model's refusal or failure of one drive is recorded in its run and does not
 * stop the others; SX_ERR_INTERRUPTED after SIGINT/SIGTERM. *out owned by the caller. */
sx_status sx_drives_run_all(const sx_case *c, const sx_drives_options *opt, sx_drives **out,
                            char *err, size_t errlen);
void sx_drives_destroy(sx_drives *d); /* NULL is a no-op */

/* Runs that did not complete (refused or failed), over every drive and model. */
size_t sx_drives_failed(const sx_drives *d);

/* Write into dir (created): table.md, drives.csv (one row per drive and model),
 * joints.csv (per joint), envelope.csv and envelope-runs.csv, runs/MODEL-DRIVE/ (the
 * result files), series/ and plots.gp with drives.png/svg and envelope.png/svg
 * (plots 1; a missing or failing gnuplot: *plot_warning gets the message, not an error).
 * The tables and CSVs each atomically (the figures: gnuplot writes them). */
sx_status sx_drives_write(const sx_drives *d, const char *dir, int plots, char *plot_warning,
                          size_t warning_len, char *err, size_t errlen);

/* The Markdown table (malloc'ed; NULL: out of memory). */
char *sx_drives_table_md(const sx_drives *d);

/* ---------------------------------------------------------------- envelope.c */

/* A run's joint force magnitudes binned on theta: into env (allocated here, freed with
 * sx_drives_envelope_free) bins over [theta_lo, theta_hi]; a row's theta outside falls
 * into the end bins. Joint j, bin b: the largest |F| of the rows in the bin. With
 * drive_index >= 0 the envelope is updated (max) instead, recording drive_index. */
sx_status sx_drives_envelope_init(sx_drives_envelope *env, const sx_topology *topo,
                                  size_t bins, double theta_lo, double theta_hi);
void sx_drives_envelope_add(sx_drives_envelope *env, const sx_topology *topo,
                            const sx_result *r, int drive_index);
void sx_drives_envelope_free(sx_drives_envelope *env);

/* The envelope over result directories (a sweep's runs/case-INDEX, a drives comparison's
 * runs/ directories, any runs of one chain): every directory read (sx_result_read; all of the same
 * unit count), bins over the smallest to the largest theta of their rows, written to
 * out_dir/envelope.csv: joint,group,bin,theta_lo,theta_hi,max_force,run,t (run: the
 * directory that sets the bin). SX_ERR_INPUT with a message naming the directory. */
sx_status sx_drives_envelope_dirs(const char *const *dirs, int count, size_t bins,
                                  const char *out_dir, char *err, size_t errlen);

#endif /* SX_DRIVES_H */
