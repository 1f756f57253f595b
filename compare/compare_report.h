/* compare_report.h -- the report layer: a study's tables (CSV, errors.json), its
 * plots (gnuplot), its findings in words and report.md, written once (report.c,
 * plots.c). Depends on the study layer. */
#ifndef SX_COMPARE_REPORT_H
#define SX_COMPARE_REPORT_H

#include "compare_study.h"

#include <sys/types.h>

#include <stdio.h>

/* Write errors.csv (the primary engine's ladder), errors-<engine>.csv (the same columns
 * for every other engine and the external run), work-precision.csv (one row per run of
 * every engine: engine, setting, wall_s, steps, theta_err, force_rel_err, then variant,
 * us_per_step, label, position_err, stop_time_err; "n/a" where a run lacks the column),
 * engines.csv (engine against engine, finest runs), convergence.csv, joints.csv,
 * theta-bins.csv and errors.json into dir: the tables the plots read. */
sx_status sx_compare_tables_write(const sx_compare_study *s, const char *dir, char *err,
                                  size_t errlen);

/* The findings in words on top of report.md ("- **Label:** text" lines): the engines,
 * the ladders, the stop rows (the headlines below), the paper audit and the force probe
 * (their headlines), in the order they were added. */
enum { SX_COMPARE_FINDINGS_MAX = 8 };
typedef struct sx_compare_finding {
    char label[32]; /* "Engines", "Ladders", "Stop", "Paper audit", "Force probe" */
    char text[2048];
} sx_compare_finding;
typedef struct sx_compare_findings {
    size_t count;
    sx_compare_finding items[SX_COMPARE_FINDINGS_MAX];
} sx_compare_findings;

/* Append one (text cut to fit; beyond SX_COMPARE_FINDINGS_MAX: dropped). */
void sx_compare_findings_add(sx_compare_findings *f, const char *label, const char *text);

/* Write report.md into dir, once: the title, the findings (NULL or none: no Findings
 * section), the tables and, with plots = 1, the links to the plots; plots_note (may be
 * NULL) a line about the plots (why there are none). */
sx_status sx_compare_report_write(const sx_compare_study *s, const char *dir, int plots,
                                  const char *plots_note, const sx_compare_findings *findings,
                                  char *err, size_t errlen);

/* gnuplot started in dir with `-e "VARIABLE='FORMAT'" SCRIPT` (SCRIPT relative to dir),
 * its output in LOG_DIR/gnuplot-FORMAT.log (relative to dir); the pid, -1 if fork fails. */
pid_t sx_compare_gnuplot_start(const char *dir, const char *variable, const char *format,
                               const char *script, const char *log_dir);
/* Its exit status (127: gnuplot could not be started), waited for; a SIGINT/SIGTERM of
 * ours is passed on to it (SIGTERM) and it is still reaped: no gnuplot left running. */
int sx_compare_gnuplot_wait(pid_t pid);
/* One figure of a gnuplot script: body drawn into plots/NAME.png and plots/NAME.svg at
 * size ("W,H"), each only when the script's variable FORMATS names its format. */
void sx_compare_gnuplot_figure(sx_text *g, const char *name, const char *size, const char *body);

/* Make the plots (PNG + SVG) into dir/plots with gnuplot from the files the study
 * wrote. Returns SX_OK and sets *made = 1 on success; a missing or failing gnuplot
 * gives SX_OK, *made = 0 and a warning in `warning`. */

sx_status sx_compare_plots_make(const sx_compare_study *s, const char *dir, int *made,
                                char *warning, size_t warnlen);

/* The engines in words (report.md's Engines section and the finding printed by
 * compare): the cheapest run reaching a worst hinge-force error of 1e-2, 1e-4, 1e-6,
 * 1e-8 of its peak (wall time), every run whose theta error exceeds
 * SX_COMPARE_WRONG_MOTION_RAD (a wrong motion: never counted as reaching an accuracy),
 * the engines skipped. Into buf (truncated); returns buf. */
const char *sx_compare_engines_headline(const sx_compare_study *s, char *buf, size_t len);

/* The ladders that stop converging in words (report.md's Findings, the "Ladders:" line
 * compare prints), e.g. "MuJoCo: force error does not fall below 1.1e-06 of peak at
 * dt < 0.0005 s (order 0.1 from there): a floor"; "" when every ladder falls. */
const char *sx_compare_floors_headline(const sx_compare_study *s, char *buf, size_t len);

/* The runs that end for another reason than the reference (theta_stop against t_end:
 * a case whose theta_stop falls at t_end, or a model that deploys too slowly), e.g.
 * "the reference ends at theta_stop (t = 2.675 s), ODE dt 0.0005 s at t_end (t = 2.675 s,
 * 3.9e-12 s later): its stop row is another event"; "" when every finest run ends as the
 * reference does. */
const char *sx_compare_stop_headline(const sx_compare_study *s, char *buf, size_t len);

/* The verdict in one line: "verdict: PASS (against [tolerances], whole study 3.2 s)", or
 * FAIL and every failing check ("; failed: theta_rel 0.012 > 0.001 (i_42_x), ..."). The
 * last line of compare's output, with -q too. */
const char *sx_compare_verdict_line(const sx_compare_study *s, char *buf, size_t len);

/* Print the error and convergence tables and the verdict. */
void sx_compare_study_print(const sx_compare_study *s, FILE *out);

#endif /* SX_COMPARE_REPORT_H */
