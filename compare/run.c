/* run.c -- the whole compare pipeline as one library call: the dt-ladder study, its
 * tables, the plots, the report, the paper audit and the force probe, in one directory
 * that is marked incomplete until everything is written. */
#include "compare_run.h"
#include "compare_audit.h"
#include "compare_probe.h"
#include "compare_report.h"
#include "models.h"
#include "study_internal.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The study directory is complete only when this marker is gone (and report.md is
 * there): written before any work, removed last. */
#define INCOMPLETE_MARKER ".incomplete"

/* Probe series: 0: a probe-step ladder 1e-2 ... 1e-7 s at the model's CFM; 1-3: one step
 * h = 1e-3 s with fixed CFM/h = 1e-8, 1e-9, 1e-10 (the floor's scaling, probe.md). */
#define PROBE_SERIES 4
#define PROBE_LADDER_STEPS 6
#define PROBE_LADDER_FIRST 1e-2
#define PROBE_FIXED_STEP 1e-3

void sx_compare_run_default_options(sx_compare_run_options *opt)
{
    memset(opt, 0, sizeof *opt);
    sx_compare_study_default_options(&opt->study);
    opt->study.jobs = 2; /* the finest rung in a second process */
    opt->study.resume = 1; /* a finished run of the same case and settings is reused */
    opt->plots = opt->audit = 1;
    opt->probe = SX_HAVE_ODE; /* the probe measures ODE's forces */
}

/* Remove dir/name; a missing file is no error. */
static sx_status remove_in(const char *dir, const char *name, char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%.4000s/%s", dir, name);
    if (unlink(path) != 0 && errno != ENOENT) {
        snprintf(err, errlen, "%.900s: cannot remove: %s", path, strerror(errno));
        return SX_ERR_IO;
    }
    return SX_OK;
}

/* ---------------------------------------------------------------- an earlier study
 *
 * A second study into the same directory leaves nothing of the first but the run
 * directories it reuses (with resume, below: clear_earlier_study): DIR is a study
 * when it holds the marker .incomplete or an errors.json (or a run's summary.json) of
 * "tool": "scissor-xval compare"; then every entry must be one a study writes (the
 * tables below, plots/, a run directory of result files and summary.json, the partial
 * files of an atomic write), and all of them are removed before the new study starts.
 * Anything else (a file of the user's, a directory that is no run of a study) and
 * nothing is removed: the study is refused (bad input), so that nothing but a study's
 * own output is ever deleted. */
static const char *const study_files[] = {
    INCOMPLETE_MARKER, "errors.csv", "errors-*.csv", "work-precision.csv", "engines.csv",
    "convergence.csv", "joints.csv", "theta-bins.csv", "force-error.csv", "errors.json",
    "report.md", "audit.md", "audit.json", "probe.md", "probe.csv", ".*.partial.*"};
static const char *const plot_files[] = {"*.png", "*.svg", "plots.gp", "*.csv", "*.dat",
                                         "gnuplot-*.log", ".*.partial.*"};
static const char *const run_files[] = {"trajectory.csv", "hinges.csv", "forces.csv",
                                        SX_SUMMARY_FILE, ".*.partial.*"};

static int name_in(const char *name, const char *const *globs, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        if (fnmatch(globs[k], name, 0) == 0) {
            return 1;
        }
    }
    return 0;
}

/* 1 when path/name is a JSON file whose "tool" is compare's. */
static int compare_json(const char *path, const char *name)
{
    char file[4400];
    snprintf(file, sizeof file, "%.4000s/%s", path, name);
    FILE *f = fopen(file, "rb");
    if (f == NULL) {
        return 0;
    }
    char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    cJSON *o = cJSON_Parse(buf);
    const cJSON *tool = cJSON_GetObjectItemCaseSensitive(o, "tool");
    int yes = cJSON_IsString(tool) && strcmp(tool->valuestring, "scissor-xval compare") == 0;
    cJSON_Delete(o);
    return yes;
}

/* Every entry of a directory matches one of globs (n = 0: a run directory: result files
 * and summary.json); *count gets the entries. -1 when it cannot be read. */
static int dir_only(const char *path, const char *const *globs, size_t n, size_t *count)
{
    DIR *d = opendir(path);
    if (d == NULL) {
        return -1;
    }
    int ok = 1;
    *count = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        (*count)++;
        ok = ok && name_in(e->d_name, globs, n);
    }
    closedir(d);
    return ok;
}

/* Remove the entries of path (files only: dir_only has checked them) and path itself. */
static sx_status remove_tree(const char *path, char *err, size_t errlen)
{
    DIR *d = opendir(path);
    if (d == NULL) {
        snprintf(err, errlen, "%.900s: cannot read: %s", path, strerror(errno));
        return SX_ERR_IO;
    }
    sx_status st = SX_OK;
    struct dirent *e;
    while (st == SX_OK && (e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            st = remove_in(path, e->d_name, err, errlen);
        }
    }
    closedir(d);
    if (st == SX_OK && rmdir(path) != 0) {
        snprintf(err, errlen, "%.900s: cannot remove: %s", path, strerror(errno));
        st = SX_ERR_IO;
    }
    return st;
}

/* Entry `name` of dir is a study's: 1 (is_run: 1 for a run directory, 2 for plots/), 0 not,
 * -1 unreadable. */
static int study_entry(const char *dir, const char *name, int *kind)
{
    char path[4400];
    snprintf(path, sizeof path, "%.4000s/%s", dir, name);
    struct stat sb;
    *kind = 0;
    if (lstat(path, &sb) != 0) {
        return -1;
    }
    if (S_ISREG(sb.st_mode)) {
        return name_in(name, study_files, sizeof study_files / sizeof study_files[0]);
    }
    if (!S_ISDIR(sb.st_mode)) {
        return 0; /* a link, a device: never ours */
    }
    size_t count = 0;
    if (strcmp(name, "plots") == 0) {
        *kind = 2;
        return dir_only(path, plot_files, sizeof plot_files / sizeof plot_files[0], &count);
    }
    *kind = 1;
    int only = dir_only(path, run_files, sizeof run_files / sizeof run_files[0], &count);
    if (only != 1) {
        return only;
    }
    if (compare_json(path, SX_SUMMARY_FILE)) { /* a run of a study: its summary says so */
        return 1;
    }
    /* a run cut short (no summary.json yet): named as the study names its runs */
    char summary[4500];
    snprintf(summary, sizeof summary, "%s/%s", path, SX_SUMMARY_FILE);
    if (access(summary, F_OK) == 0) {
        return 0;
    }
    if (strcmp(name, "analytic") == 0 || strcmp(name, "linkage") == 0) { /* a reference */
        return 1;
    }
    for (size_t k = 0; k < sx_compare_engine_count; k++) {
        size_t len = strlen(sx_compare_engines[k].name);
        if (strncmp(name, sx_compare_engines[k].name, len) == 0 && name[len] == '-') {
            return 1;
        }
    }
    return 0;
}

/* Remove an earlier study from dir (see above), or refuse a directory that holds
 * anything else: SX_ERR_INPUT with a message saying what to do. A missing or empty
 * dir is ready. With opt->resume the run directories the new study reuses stay
 * (sx_compare_study_reusable: complete, of the same case and settings); every other
 * run directory (another case, settings, engine or rung, cut short, of an older
 * version) and every other output goes. */
static sx_status clear_earlier_study(const sx_case *c, const sx_compare_study_options *opt,
                                     char *err, size_t errlen)
{
    const char *dir = opt->output_dir;
    DIR *d = opendir(dir);
    if (d == NULL) {
        if (errno == ENOENT) {
            return SX_OK;
        }
        snprintf(err, errlen, "%.900s: cannot read: %s", dir, strerror(errno));
        return errno == ENOTDIR ? SX_ERR_INPUT : SX_ERR_IO;
    }
    char (*names)[256] = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    sx_status st = SX_OK;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            void *grown = realloc(names, cap * sizeof *names);
            if (grown == NULL) {
                st = SX_ERR_NOMEM;
                snprintf(err, errlen, "out of memory");
                break;
            }
            names = grown;
        }
        snprintf(names[n++], sizeof names[0], "%s", e->d_name);
    }
    closedir(d);
    int study = 0;
    for (size_t k = 0; st == SX_OK && k < n; k++) {
        study = study || strcmp(names[k], INCOMPLETE_MARKER) == 0 ||
                (strcmp(names[k], "errors.json") == 0 && compare_json(dir, "errors.json"));
    }
    for (size_t k = 0; st == SX_OK && k < n; k++) {
        int kind = 0;
        int ours = study_entry(dir, names[k], &kind);
        if (ours != 1 || !study) {
            snprintf(err, errlen,
                     "%.900s: %s (it holds '%.200s'); nothing was removed: give another -o DIR, "
                     "or empty it",
                     dir, study ? "holds something a compare study does not write"
                                : "is not empty and is not a compare study",
                     names[k]);
            st = ours < 0 ? SX_ERR_IO : SX_ERR_INPUT;
        }
    }
    for (size_t k = 0; st == SX_OK && k < n; k++) {
        char path[4400];
        snprintf(path, sizeof path, "%.4000s/%s", dir, names[k]);
        struct stat sb;
        if (lstat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            if (strcmp(names[k], "plots") != 0 && sx_compare_study_reusable(c, opt, names[k])) {
                continue; /* a run the new study reads back */
            }
            st = remove_tree(path, err, errlen);
        } else if (strcmp(names[k], INCOMPLETE_MARKER) != 0) { /* the marker is rewritten */
            st = remove_in(dir, names[k], err, errlen);
        }
    }
    free(names);
    return st;
}

static sx_status mark_incomplete(const char *dir, char *err, size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st == SX_OK) {
        st = sx_write_file_atomic(dir, INCOMPLETE_MARKER,
                                  "scissor-xval compare: this study is running or was "
                                  "interrupted; it is complete when this file is gone\n",
                                  err, errlen);
    }
    return st == SX_OK ? remove_in(dir, "report.md", err, errlen) : st; /* an old report */
}

static sx_status run_audit(const sx_case *c, const sx_compare_study *s,
                           const sx_compare_run_options *opt, char *finding, size_t len,
                           char *err, size_t errlen)
{
    sx_compare_audit audit;
    double dt = s->levels[s->level_count - 1].run.dt;
    sx_status st = sx_compare_audit_compute(
        c, s->topo, s->reference_result,
        strcmp(s->primary, "ode") == 0 ? s->finest_result : NULL, dt, &audit, err,
        errlen);
    if (st == SX_OK) {
        st = sx_compare_audit_write(&audit, c, opt->study.output_dir, err, errlen);
    }
    if (st == SX_OK) {
        sx_compare_audit_headline(&audit, c, finding, len);
    }
    for (int i = 1; st == SX_OK && opt->out != NULL && i < 3; i++) {
        const sx_compare_audit_run *r = &audit.runs[i];
        if (r->ok) {
            fprintf(opt->out,
                    "audit: eq. 35 %s: t_stop %.4g s (IC %.4g s, %+.4g s), peak force "
                    "%.4g N (IC %.4g N)\n",
                    r->method, r->t_stop, audit.runs[0].t_stop, r->t_stop - audit.runs[0].t_stop,
                    r->peak_force, audit.runs[0].peak_force);
        } else {
            fprintf(opt->out, "audit: eq. 35 %s: run failed: %s\n", r->method, r->error);
        }
    }
    return st;
}

static sx_status run_probe(const sx_case *c, const sx_compare_study *s,
                           const sx_compare_run_options *opt, char *finding, size_t len,
                           char *err, size_t errlen)
{
    sx_compare_probe *probes[PROBE_SERIES] = {NULL};
    sx_compare_probe_options po;
    sx_compare_probe_default_options(&po);
    po.step_count = PROBE_LADDER_STEPS;
    for (size_t k = 0; k < po.step_count; k++) {
        po.steps[k] = PROBE_LADDER_FIRST / pow(10.0, (double)k);
    }
    sx_status st = sx_compare_probe_run(c, s->reference_result, &po, &probes[0], err, errlen);
    for (int k = 1; k < PROBE_SERIES && st == SX_OK; k++) {
        sx_compare_probe_options pf = po;
        pf.step_count = 1;
        pf.steps[0] = PROBE_FIXED_STEP;
        pf.cfm = PROBE_FIXED_STEP * pow(10.0, -7.0 - k); /* CFM/h = 1e-8, 1e-9, 1e-10 */
        st = sx_compare_probe_run(c, s->reference_result, &pf, &probes[k], err, errlen);
    }
    if (st == SX_OK) {
        st = sx_compare_probe_write((const sx_compare_probe *const *)probes, PROBE_SERIES, c,
                                    opt->study.output_dir, err, errlen);
    }
    if (st == SX_OK) {
        sx_compare_probe_headline((const sx_compare_probe *const *)probes, PROBE_SERIES, finding,
                                  len);
    }
    if (st == SX_OK && opt->out != NULL) {
        double worst = 0.0;
        for (size_t i = 0; i < probes[0]->point_count; i += 2) {
            double best = INFINITY;
            for (size_t h = 0; h < probes[0]->step_count; h++) {
                best = fmin(best, probes[0]->points[i].rel_full[h]);
            }
            worst = fmax(worst, best);
        }
        fprintf(opt->out,
                "probe: at rest, best over probe steps, worst over theta: %.3g relative "
                "(floor K(theta) CFM/h; see probe.md)\n",
                worst);
    }
    for (int k = 0; k < PROBE_SERIES; k++) {
        sx_compare_probe_destroy(probes[k]);
    }
    return st;
}

/* The audit (force-driven cases: eq. 35 as printed has the constant slider force only):
 * audit.md/json and its finding, in words into finding and into findings (as report.md
 * has it: 1023 characters at most); another drive: "not run" (printed only) and no
 * audit files of an earlier study left. */
static sx_status audit_step(const sx_case *c, const sx_compare_study *s,
                            const sx_compare_run_options *opt, char *finding, size_t len,
                            sx_compare_findings *findings, char *err, size_t errlen)
{
    const char *dir = opt->study.output_dir;
    if (c->drive_mode != SX_DRIVE_FORCE || !sx_case_units_equal(c, NULL, NULL)) {
        if (c->drive_mode != SX_DRIVE_FORCE) {
            snprintf(finding, len,
                     "not run: the paper's printed eq. 35 has a constant slider force, this case "
                     "has [drive] mode = %s.", sx_drive_mode_name(c->drive_mode));
        } else {
            snprintf(finding, len, "not run: the paper's printed eq. 35 is of equal units, this "
                     "case has units of their own ([unit.T]).");
        }
        sx_status st = remove_in(dir, "audit.md", err, errlen); /* none of an earlier study */
        return st == SX_OK ? remove_in(dir, "audit.json", err, errlen) : st;
    }
    sx_status st = run_audit(c, s, opt, finding, len, err, errlen);
    if (st == SX_OK) {
        sx_compare_findings_add(findings, "Paper audit", finding);
    }
    return st;
}

/* The force probe (ODE primary, not in motion mode: a servo-driven slider has no free
 * step, its force is the servo's own unknown): probe.md/csv and its finding as the
 * audit's; in motion mode "not run" and no probe files left. */
static sx_status probe_step(const sx_case *c, const sx_compare_study *s,
                            const sx_compare_run_options *opt, char *finding, size_t len,
                            sx_compare_findings *findings, char *err, size_t errlen)
{
    const char *dir = opt->study.output_dir;
    if (c->drive_mode == SX_DRIVE_MOTION) {
        snprintf(finding, len,
                 "not run: in motion mode the slider is driven by the servo, whose force is "
                 "what the ladder compares (drive_force in the error tables).");
        sx_status st = remove_in(dir, "probe.md", err, errlen);
        return st == SX_OK ? remove_in(dir, "probe.csv", err, errlen) : st;
    }
    if (strcmp(s->primary, "ode") != 0) {
        return SX_OK;
    }
    if (!sx_case_units_equal(c, NULL, NULL)) {
        snprintf(finding, len,
                 "not run: the probe's reference, the closed form's forces at each probed "
                 "state, is of equal units; this case has units of their own ([unit.T]).");
        sx_status st = remove_in(dir, "probe.md", err, errlen);
        return st == SX_OK ? remove_in(dir, "probe.csv", err, errlen) : st;
    }
    sx_status st = run_probe(c, s, opt, finding, len, err, errlen);
    if (st == SX_OK) {
        sx_compare_findings_add(findings, "Force probe", finding);
    }
    return st;
}

sx_status sx_compare_run(const sx_case *c, const sx_compare_run_options *opt, int *pass,
                         char *err, size_t errlen)
{
    *pass = 0;
    const char *dir = opt->study.output_dir;
    if (dir == NULL) {
        snprintf(err, errlen, "compare: no output directory");
        return SX_ERR_INPUT;
    }
    /* bad input first, while an earlier study in dir is still whole */
    sx_status st = sx_compare_study_check(c, &opt->study, err, errlen);
    if (st == SX_OK) {
        st = clear_earlier_study(c, &opt->study, err, errlen);
    }
    if (st == SX_OK) {
        st = mark_incomplete(dir, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    sx_compare_study *s = NULL;
    st = sx_compare_study_run(c, &opt->study, &s, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    for (size_t k = 0; k < s->skipped_count; k++) { /* also with -q: a model is missing */
        fprintf(stderr, "scissor-xval: warning: engine skipped (cannot model this case): %s\n",
                s->skipped[k]);
    }
    /* The tables (the plots read them), the plots, the findings (the audit and the probe
     * write their own files and return theirs), then report.md, once. */
    int made = 0;
    char warning[SX_ERRLEN] = "";
    st = sx_compare_tables_write(s, dir, err, errlen);
    if (st == SX_OK && opt->plots && !sx_interrupted()) {
        st = sx_compare_plots_make(s, dir, &made, warning, sizeof warning);
        if (st == SX_OK && !made && !sx_interrupted()) { /* gnuplot got the signal too */
            fprintf(stderr, "scissor-xval: warning: %s\n", warning);
        }
    }
    /* the findings in words, printed last even with -q (report.md has them on top) */
    sx_compare_findings findings = {0};
    char audit_finding[2048] = "", probe_finding[2048] = "", engines_finding[2048] = "";
    char floors_finding[2048] = "", stop_finding[2048] = "";
    if (st == SX_OK) {
        sx_compare_engines_headline(s, engines_finding, sizeof engines_finding);
        sx_compare_findings_add(&findings, "Engines", engines_finding);
        if (*sx_compare_floors_headline(s, floors_finding, sizeof floors_finding)) {
            sx_compare_findings_add(&findings, "Ladders", floors_finding);
        }
        if (*sx_compare_stop_headline(s, stop_finding, sizeof stop_finding)) {
            sx_compare_findings_add(&findings, "Stop", stop_finding);
        }
    }
    if (st == SX_OK && opt->audit) {
        st = audit_step(c, s, opt, audit_finding, sizeof audit_finding, &findings, err, errlen);
    }
    if (st == SX_OK && opt->probe) {
        st = probe_step(c, s, opt, probe_finding, sizeof probe_finding, &findings, err, errlen);
    }
    if (st == SX_OK) {
        st = sx_compare_report_write(s, dir, made, made || !opt->plots ? NULL : warning,
                                     &findings, err, errlen);
    }
    if (st == SX_OK && sx_interrupted()) {
        snprintf(err, errlen, "interrupted by signal %d", sx_interrupted());
        st = SX_ERR_INTERRUPTED;
    }
    if (st == SX_OK) {
        st = remove_in(dir, INCOMPLETE_MARKER, err, errlen); /* last: the study is complete */
    }
    if (st == SX_OK && opt->out != NULL) {
        sx_compare_study_print(s, opt->out);
        fprintf(opt->out, "report: %s/report.md\n", dir);
    }
    if (st == SX_OK && opt->findings != NULL) {
        if (audit_finding[0] != '\0') {
            fprintf(opt->findings, "Paper audit: %s\n", audit_finding);
        }
        if (probe_finding[0] != '\0') {
            fprintf(opt->findings, "Force probe: %s\n", probe_finding);
        }
        if (s->engine_count > 1 || s->skipped_count > 0) { /* one engine: report.md only */
            fprintf(opt->findings, "Engines: %s\n", engines_finding);
        }
        if (floors_finding[0] != '\0') {
            fprintf(opt->findings, "Ladders: %s\n", floors_finding);
        }
        if (stop_finding[0] != '\0') {
            fprintf(opt->findings, "Stop: %s\n", stop_finding);
        }
        if (opt->out == NULL) { /* -q: the verdict still (the tables end with it otherwise) */
            char line[2048];
            fprintf(opt->findings, "%s\n", sx_compare_verdict_line(s, line, sizeof line));
        }
    }
    if (st == SX_OK) {
        *pass = s->pass;
    }
    sx_compare_study_destroy(s);
    return st;
}
