/* linkage_compare.c -- `scissor-xval compare LINKAGE_FILE` (compare_linkage.h): the general
 * IC solver as the reference, every built engine from the linkage over its ladder, the
 * errors on the rows matched by time, the observed order, errors.csv, convergence.csv,
 * report.md. Through the models' public headers only (linkage_solver.h, odesim_linkage.h,
 * simbodysim.h, mujocosim.h). */
#include "compare_linkage.h"
#include "compare_report.h"

#include "json_write.h"
#include "linkage_solver.h"
#include "mechanism.h"
#if SX_HAVE_ODE
#include "odesim_linkage.h"
#endif
#if SX_HAVE_SIMBODY
#include "simbodysim.h"
#endif
#if SX_HAVE_MUJOCO
#include "mujocosim.h"
#endif

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#define TOOL "scissor-xval compare"
#define REFERENCE_DIR "linkage"
#define MARKER ".incomplete"

/* ---------------------------------------------------------------- the diff */

/* m = max(m, d), a NaN d sticking (a run that gave NaN is not "0 error"). */
static void take_max(double *m, double d)
{
    if (!isnan(*m) && !(d <= *m)) {
        *m = d;
    }
}

static void take_max_at(double *m, int *at, double d, int k)
{
    const double before = *m;
    take_max(m, d);
    if (*m != before || (isnan(*m) && !isnan(before))) {
        *at = k;
    }
}

/* The errors of run row j against reference row i into e (reactions absolute). */
static void diff_row(sx_compare_linkage_errors *e, const sx_linkage_result *ref, size_t i,
                     const sx_linkage_result *run, size_t j)
{
    take_max(&e->s_err, fabs(run->input[3 * j] - ref->input[3 * i]));
    take_max(&e->s_rate_err, fabs(run->input[3 * j + 1] - ref->input[3 * i + 1]));
    for (int p = 0; p < ref->point_count; p++) {
        const double *a = sx_linkage_result_point(ref, i, p), *b = sx_linkage_result_point(run, j, p);
        take_max_at(&e->point_err, &e->point_worst, hypot(b[0] - a[0], b[1] - a[1]), p);
    }
    for (int k = 0; k < ref->joint_count; k++) {
        const double *a = sx_linkage_result_reaction(ref, i, k);
        const double *b = sx_linkage_result_reaction(run, j, k);
        take_max_at(&e->reaction_rel_err, &e->reaction_worst,
                    hypot(b[SX_LJ_FX] - a[SX_LJ_FX], b[SX_LJ_FY] - a[SX_LJ_FY]), k);
    }
}

sx_status sx_compare_linkage_diff(const sx_linkage *L, const sx_linkage_result *ref,
                                  const sx_linkage_result *run, int run_stopped_at_input,
                                  sx_compare_linkage_errors *e, char *err, size_t errlen)
{
    memset(e, 0, sizeof *e);
    e->point_worst = e->reaction_worst = -1;
    if (ref->rows == 0 || run->rows == 0 || ref->point_count != L->point_count ||
        run->point_count != L->point_count || ref->joint_count != L->joint_count ||
        run->joint_count != L->joint_count) {
        snprintf(err, errlen, "linkage compare: results of another shape (rows %zu, %zu; points "
                 "%d, %d; joints %d, %d; the linkage's %d points, %d joints)", ref->rows,
                 run->rows, ref->point_count, run->point_count, ref->joint_count,
                 run->joint_count, L->point_count, L->joint_count);
        return SX_ERR_INPUT;
    }
    for (size_t i = 0; i < ref->rows; i++) {
        for (int k = 0; k < ref->joint_count; k++) {
            const double *a = sx_linkage_result_reaction(ref, i, k);
            take_max(&e->peak_reaction, hypot(a[SX_LJ_FX], a[SX_LJ_FY]));
        }
    }
    const double tol = 1e-6 * L->sample_interval;
    const size_t nref = ref->rows - 1, nrun = run->rows - 1; /* the stop rows apart */
    const double run_stop = run->t[run->rows - 1];
    size_t j = 0, late = 0;
    for (size_t i = 0; i < nref; i++) {
        const double t = ref->t[i];
        while (j < nrun && run->t[j] < t - tol) {
            j++;
        }
        if (j < nrun && fabs(run->t[j] - t) <= tol) {
            diff_row(e, ref, i, run, j++);
            e->rows_compared++;
        } else if (run_stopped_at_input && late == 0 && t >= run_stop - tol) {
            late++; /* the engine's input stop fell just before this sample */
        } else {
            e->rows_missing++;
        }
    }
    e->rows_reference = nref;
    e->t_stop_diff = run_stop - ref->t[ref->rows - 1];
    if (e->peak_reaction > 0.0) {
        e->reaction_rel_err /= e->peak_reaction;
    }
    e->complete = e->rows_compared > 0 && e->rows_missing == 0;
    return SX_OK;
}

/* ---------------------------------------------------------------- the engines */

typedef struct lrun {
    const struct lengine *engine;
    sx_compare_rung rung;
    char label[64];
    char settings[192];
    sx_status status;          /* SX_OK or the run's failure */
    int skipped;               /* 1: the engine refused the linkage or is not built */
    char msg[SX_ERRLEN];
    sx_linkage_result *r;
    int stopped_at_input;
    double wall_s, cpu_s, energy_residual;
    long steps;
    sx_compare_linkage_errors e;
} lrun;

/* One run of an engine (check_only: validate the rung, run nothing): fills run->r,
 * settings, stopped_at_input, energy_residual, steps and *summary. */
typedef sx_status (*lengine_fn)(const sx_linkage *L, lrun *run, int check_only,
                                cJSON **summary, char *err, size_t errlen);

typedef struct lengine {
    const char *name, *title;
    lengine_fn run;            /* NULL: not built into this binary */
    int fixed_step;
    const char *main_variant;
} lengine;

#if SX_HAVE_ODE
static sx_status run_ode(const sx_linkage *L, lrun *run, int check_only, cJSON **summary,
                         char *err, size_t errlen)
{
    sx_odesim_options opt = sx_odesim_default_options();
    opt.dt = run->rung.setting;
    if (!sx_odesim_stepper_parse(run->rung.variant, &opt.stepper)) {
        snprintf(err, errlen, "ode: variant: expected world or quick, got '%s'", run->rung.variant);
        return SX_ERR_INPUT;
    }
    sx_status st = sx_odesim_options_validate(&opt, err, errlen);
    if (st == SX_OK) {
        st = sx_odesim_linkage_dt_check(L, opt.dt, err, errlen);
    }
    if (st != SX_OK || check_only) {
        return st;
    }
    sx_odesim_linkage_stats s;
    if ((st = sx_odesim_linkage_run(L, &opt, &run->r, &s, err, errlen)) != SX_OK) {
        return st;
    }
    run->stopped_at_input = s.run.stop_reason != SX_STOP_T_END;
    run->energy_residual = s.run.energy_residual;
    run->steps = s.run.steps;
    snprintf(run->settings, sizeof run->settings, "ODE %s dt %g, ERP %g, CFM %g",
             sx_odesim_stepper_name(opt.stepper), opt.dt, opt.erp,
             sx_odesim_effective_cfm(&opt, opt.dt));
    *summary = sx_odesim_linkage_summary_json(TOOL, L, &opt, &s, run->r, NULL);
    return SX_OK;
}
#endif

#if SX_HAVE_SIMBODY
static sx_status run_simbody(const sx_linkage *L, lrun *run, int check_only, cJSON **summary,
                             char *err, size_t errlen)
{
    sx_simbody_options opt = sx_simbody_default_options();
    opt.accuracy = run->rung.setting;
    if (!sx_simbody_integrator_parse(run->rung.variant, &opt.integrator)) {
        snprintf(err, errlen, "simbody: variant: expected rkm or cpodes, got '%s'",
                 run->rung.variant);
        return SX_ERR_INPUT;
    }
    sx_status st = sx_simbody_options_validate(&opt, err, errlen);
    if (st != SX_OK || check_only) {
        return st;
    }
    sx_simbody_linkage_stats s;
    if ((st = sx_simbody_linkage_run(L, &opt, &run->r, &s, err, errlen)) != SX_OK) {
        return st;
    }
    run->stopped_at_input = s.run.stop_reason != SX_STOP_T_END;
    run->energy_residual = s.run.energy_residual;
    run->steps = s.run.steps;
    snprintf(run->settings, sizeof run->settings, "%s %s accuracy %g", s.version,
             opt.integrator == SX_SIMBODY_CPODES ? "CPodes" : "RK-Merson", opt.accuracy);
    *summary = sx_simbody_linkage_summary_json(TOOL, L, &opt, &s, run->r);
    return SX_OK;
}
#endif

#if SX_HAVE_MUJOCO
static sx_status run_mujoco(const sx_linkage *L, lrun *run, int check_only, cJSON **summary,
                            char *err, size_t errlen)
{
    sx_mujoco_options opt = sx_mujoco_default_options();
    opt.dt = run->rung.setting;
    if (strcmp(run->rung.variant, "defaults") == 0) {
        opt.settings = SX_MUJOCO_DEFAULTS;
        opt.integrator = SX_MUJOCO_EULER; /* MuJoCo's default integrator */
    } else if (!sx_mujoco_integrator_parse(run->rung.variant, &opt.integrator)) {
        snprintf(err, errlen, "mujoco: variant: expected rk4, euler, implicit or defaults, got "
                 "'%s'", run->rung.variant);
        return SX_ERR_INPUT;
    }
    sx_status st = sx_mujoco_options_validate(&opt, err, errlen);
    if (st != SX_OK || check_only) {
        return st;
    }
    sx_mujoco_stats s;
    if ((st = sx_mujoco_linkage_run(L, &opt, &run->r, &s, err, errlen)) != SX_OK) {
        return st;
    }
    run->stopped_at_input = s.run.stop_reason != SX_STOP_T_END;
    run->energy_residual = s.run.energy_residual;
    run->steps = s.run.steps;
    sx_mujoco_linkage_settings_line(&opt, run->settings, sizeof run->settings);
    *summary = sx_mujoco_linkage_summary_json(TOOL, L, &opt, &s, run->r);
    return SX_OK;
}
#endif

static const lengine engines[] = {
#if SX_HAVE_ODE
    {"ode", "ODE", run_ode, 1, "world"},
#else
    {"ode", "ODE", NULL, 1, "world"},
#endif
#if SX_HAVE_SIMBODY
    {"simbody", "Simbody", run_simbody, 0, "rkm"},
#else
    {"simbody", "Simbody", NULL, 0, "rkm"},
#endif
#if SX_HAVE_MUJOCO
    {"mujoco", "MuJoCo", run_mujoco, 1, "rk4"},
#else
    {"mujoco", "MuJoCo", NULL, 1, "rk4"},
#endif
};
enum { ENGINE_COUNT = sizeof engines / sizeof engines[0], MAX_RUNS = ENGINE_COUNT *
                                                                    SX_COMPARE_MAX_LEVELS };

static const lengine *engine_find(const char *name)
{
    for (size_t k = 0; k < ENGINE_COUNT; k++) {
        if (strcmp(engines[k].name, name) == 0) {
            return &engines[k];
        }
    }
    return NULL;
}

int sx_compare_linkage_default_ladder(const char *engine, sx_compare_ladder_spec *spec)
{
    static const double steps[] = {1e-3, 5e-4, 2.5e-4}, accuracies[] = {1e-8, 1e-10, 1e-12};
    const lengine *e = engine_find(engine);
    if (e == NULL) {
        return 0;
    }
    memset(spec, 0, sizeof *spec);
    snprintf(spec->engine, sizeof spec->engine, "%s", e->name);
    spec->count = 3;
    for (size_t k = 0; k < 3; k++) {
        snprintf(spec->rungs[k].variant, sizeof spec->rungs[k].variant, "%s", e->main_variant);
        spec->rungs[k].setting = e->fixed_step ? steps[k] : accuracies[k];
    }
    return 1;
}

/* "ode-dt0.001", "mujoco-defaults-dt0.002", "simbody-acc1e-08" (as the case compare's). */
static void run_label(const lengine *e, const sx_compare_rung *rung, char *buf, size_t len)
{
    const int main_variant = strcmp(rung->variant, e->main_variant) == 0;
    snprintf(buf, len, "%s%s%s-%s%g", e->name, main_variant ? "" : "-",
             main_variant ? "" : rung->variant, e->fixed_step ? "dt" : "acc", rung->setting);
}

/* ---------------------------------------------------------------- the plan */

/* The runs of opt (engines, ladders) into runs[]; a name that is not an engine of a
 * linkage compare, a named engine not built, a bad rung: SX_ERR_INPUT. */
static sx_status plan_runs(const sx_linkage *L, const sx_compare_study_options *opt, lrun *runs,
                           size_t *count, char *err, size_t errlen)
{
    const char *names[ENGINE_COUNT + SX_COMPARE_MAX_ENGINES];
    size_t n = 0;
    for (size_t k = 0; k < opt->engine_count; k++) {
        names[n++] = opt->engines[k];
    }
    for (size_t k = 0; opt->engine_count == 0 && k < ENGINE_COUNT; k++) {
        names[n++] = engines[k].name;
    }
    for (size_t k = 0; k < opt->ladder_count; k++) {
        int named = 0;
        for (size_t m = 0; m < n; m++) {
            named |= strcmp(names[m], opt->ladders[k].engine) == 0;
        }
        if (!named) {
            snprintf(err, errlen, "--ladder %s=...: not an engine of this compare (ode, simbody, "
                     "mujoco; --engines names them)", opt->ladders[k].engine);
            return SX_ERR_INPUT;
        }
    }
    *count = 0;
    for (size_t m = 0; m < n; m++) {
        const lengine *e = engine_find(names[m]);
        if (e == NULL) {
            snprintf(err, errlen, "--engines: '%s': a linkage file's compare runs ode, simbody and "
                     "mujoco against the general IC solver (its reference)", names[m]);
            return SX_ERR_INPUT;
        }
        if (e->run == NULL && opt->engines_explicit) {
            snprintf(err, errlen, "--engines: %s is not built into this binary", e->name);
            return SX_ERR_INPUT;
        }
        sx_compare_ladder_spec spec;
        sx_compare_linkage_default_ladder(e->name, &spec);
        for (size_t k = 0; k < opt->ladder_count; k++) {
            if (strcmp(opt->ladders[k].engine, e->name) == 0) {
                spec = opt->ladders[k];
            }
        }
        for (size_t k = 0; k < spec.count && (e->run != NULL || k == 0); k++) {
            lrun *r = &runs[(*count)++];
            memset(r, 0, sizeof *r);
            r->engine = e;
            r->rung = spec.rungs[k];
            if (r->rung.variant[0] == '\0') {
                snprintf(r->rung.variant, sizeof r->rung.variant, "%s", e->main_variant);
            }
            run_label(e, &r->rung, r->label, sizeof r->label);
            if (e->run == NULL) { /* from the default list: one skipped row */
                r->skipped = 1;
                r->status = SX_ERR_INPUT;
                snprintf(r->msg, sizeof r->msg, "%s is not built into this binary", e->title);
                continue;
            }
            char msg[SX_ERRLEN];
            if (e->run(L, r, 1, NULL, msg, sizeof msg) != SX_OK) {
                snprintf(err, errlen, "%s %s %g: %s", e->name, r->rung.variant, r->rung.setting, msg);
                return SX_ERR_INPUT;
            }
        }
    }
    return SX_OK;
}

/* ---------------------------------------------------------------- the output directory */

static int own_entry(const char *name)
{
    static const char *const files[] = {".", "..", MARKER, REFERENCE_DIR, "errors.csv",
                                        "convergence.csv", "report.md", "plots"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        if (strcmp(name, files[k]) == 0) {
            return 1;
        }
    }
    for (size_t k = 0; k < ENGINE_COUNT; k++) {
        const size_t n = strlen(engines[k].name);
        if (strncmp(name, engines[k].name, n) == 0 && name[n] == '-') {
            return 1;
        }
    }
    return 0;
}

/* DIR made (or holding only what this compare writes: else SX_ERR_INPUT, nothing
 * removed), the marker written, an earlier study's tables removed. */
static sx_status prepare_dir(const char *dir, char *err, size_t errlen)
{
    DIR *d = opendir(dir);
    if (d != NULL) {
        struct dirent *ent;
        while ((ent = readdir(d)) != NULL) {
            if (!own_entry(ent->d_name)) {
                snprintf(err, errlen, "%.900s holds '%.200s', which a linkage compare does not "
                         "write: give a new or empty -o DIR", dir, ent->d_name);
                closedir(d);
                return SX_ERR_INPUT;
            }
        }
        closedir(d);
    }
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st == SX_OK) {
        st = sx_write_file_atomic(dir, MARKER, "a linkage compare is being written\n", err, errlen);
    }
    static const char *const old[] = {"errors.csv", "convergence.csv", "report.md"};
    for (size_t k = 0; st == SX_OK && k < sizeof old / sizeof old[0]; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%.3000s/%.80s", dir, old[k]);
        if (remove(path) != 0 && errno != ENOENT) {
            snprintf(err, errlen, "%.900s: cannot remove an earlier study's file: %s", path,
                     strerror(errno));
            st = SX_ERR_IO;
        }
    }
    return st;
}

/* A run directory emptied of an earlier run's files (a failed run leaves none). */
static sx_status clear_run_dir(const char *dir, char *err, size_t errlen)
{
    static const char *const names[] = {"bodies.csv", "points.csv", "reactions.csv", "input.csv",
                                        "summary.json"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%.3000s/%.80s", dir, names[k]);
        if (remove(path) != 0 && errno != ENOENT) {
            snprintf(err, errlen, "%.900s: cannot remove an earlier run's file: %s", path,
                     strerror(errno));
            return SX_ERR_IO;
        }
    }
    return SX_OK;
}

/* ---------------------------------------------------------------- running */

/* One engine run into DIR/label: SX_OK also when the engine failed or refused (the row
 * says so); SX_ERR_INTERRUPTED, SX_ERR_IO/NOMEM of the study's own files. */
static sx_status run_engine(const sx_linkage *L, const sx_linkage_result *ref, const char *outdir,
                            lrun *run, FILE *progress, char *err, size_t errlen)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%.3000s/%.63s", outdir, run->label);
    sx_status st = clear_run_dir(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    cJSON *summary = NULL;
    const double w0 = sx_wall_seconds(), c0 = sx_cpu_seconds();
    run->status = run->engine->run(L, run, 0, &summary, run->msg, sizeof run->msg);
    run->wall_s = sx_wall_seconds() - w0;
    run->cpu_s = sx_cpu_seconds() - c0;
    if (run->status == SX_ERR_INTERRUPTED) {
        snprintf(err, errlen, "%s: %s", run->label, run->msg);
        cJSON_Delete(summary);
        return SX_ERR_INTERRUPTED;
    }
    run->skipped = run->status == SX_ERR_INPUT;
    if (run->status == SX_OK) {
        cJSON_AddNumberToObject(summary, "compare_wall_s", run->wall_s);
        cJSON_AddNumberToObject(summary, "compare_cpu_s", run->cpu_s);
        st = sx_mkdir_p(dir, err, errlen);
        if (st == SX_OK) {
            st = sx_linkage_result_write_csv(L, run->r, dir, err, errlen);
        }
        if (st == SX_OK) {
            st = sx_json_write(summary, dir, SX_SUMMARY_FILE, err, errlen);
        }
        if (st == SX_OK) {
            st = sx_compare_linkage_diff(L, ref, run->r, run->stopped_at_input, &run->e, err,
                                         errlen);
        }
    }
    cJSON_Delete(summary);
    if (progress != NULL && st == SX_OK) {
        if (run->status == SX_OK) {
            fprintf(progress, "compare: %-22s %zu rows, %ld steps, %.3f s\n", run->label,
                    run->r->rows, run->steps, run->wall_s);
        } else {
            fprintf(progress, "compare: %-22s %s: %s\n", run->label,
                    run->skipped ? "skipped" : "failed", run->msg);
        }
    }
    return st;
}

/* ---------------------------------------------------------------- the tables */

static const char *run_status(const lrun *r)
{
    if (r->skipped) {
        return "skipped";
    }
    if (r->status != SX_OK) {
        return "failed";
    }
    return r->e.complete ? "ok" : "incomplete";
}

/* A CSV field without commas, quotes or newlines breaking the row. */
static void csv_text(sx_text *b, const char *s)
{
    sx_text_printf(b, "\"");
    for (; *s; s++) {
        sx_text_printf(b, *s == '"' ? "\"\"" : "%c", *s == '\n' ? ' ' : *s);
    }
    sx_text_printf(b, "\"");
}

static sx_status write_errors_csv(const sx_linkage *L, const lrun *runs, size_t count,
                                  const char *dir, char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "engine,variant,setting,label,status,rows_reference,rows_compared,"
                       "rows_missing,s_err,s_rate_err,point_err_m,point,reaction_rel_err,"
                       "reaction_joint,peak_reaction_N,t_stop_diff_s,energy_residual,steps,"
                       "wall_s,cpu_s,note\n");
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        const sx_compare_linkage_errors *e = &r->e;
        sx_text_printf(&b, "%s,%s,%.17g,%s,%s,", r->engine->name, r->rung.variant,
                       r->rung.setting, r->label, run_status(r));
        if (r->status == SX_OK) {
            sx_text_printf(&b, "%zu,%zu,%zu,%.17g,%.17g,%.17g,%s,%.17g,%s,%.17g,%.17g,%.17g,%ld,"
                           "%.6f,%.6f,", e->rows_reference, e->rows_compared, e->rows_missing,
                           e->s_err, e->s_rate_err, e->point_err,
                           e->point_worst >= 0 ? L->points[e->point_worst].name : "",
                           e->reaction_rel_err,
                           e->reaction_worst >= 0 ? L->joints[e->reaction_worst].name : "",
                           e->peak_reaction, e->t_stop_diff, r->energy_residual, r->steps,
                           r->wall_s, r->cpu_s);
            csv_text(&b, r->settings);
        } else {
            sx_text_printf(&b, ",,,nan,nan,nan,,nan,,nan,nan,nan,,%.6f,%.6f,", r->wall_s, r->cpu_s);
            csv_text(&b, r->msg);
        }
        sx_text_printf(&b, "\n");
    }
    return sx_text_write(&b, dir, "errors.csv", err, errlen);
}

/* The observed order between two runs: log(e_a / e_b) / log(h_a / h_b). */
static double order(double ea, double eb, double ha, double hb)
{
    return log(ea / eb) / log(ha / hb);
}

/* 1 when runs b follows a on the same engine's ladder (same variant), both compared. */
static int ladder_pair(const lrun *a, const lrun *b)
{
    return a->engine == b->engine && strcmp(a->rung.variant, b->rung.variant) == 0 &&
           a->status == SX_OK && b->status == SX_OK && a->rung.setting != b->rung.setting;
}

/* convergence.csv and report.md's order table (into md). */
static sx_status write_orders(const lrun *runs, size_t count, const char *dir, sx_text *md,
                              char *err, size_t errlen)
{
    sx_text b = {0};
    sx_text_printf(&b, "engine,variant,from_setting,to_setting,order_s,order_s_rate,order_point,"
                       "order_reaction\n");
    sx_text_printf(md, "\n## Observed order\n\nlog(e1/e2)/log(h1/h2) between successive rungs "
                       "(h: the step, or Simbody's accuracy: the error's slope in it).\n\n"
                       "| engine | from | to | s | s_rate | point | reaction |\n"
                       "|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k + 1 < count; k++) {
        const lrun *a = &runs[k], *c = &runs[k + 1];
        if (!ladder_pair(a, c)) {
            continue;
        }
        const double h1 = a->rung.setting, h2 = c->rung.setting;
        const double o[4] = {order(a->e.s_err, c->e.s_err, h1, h2),
                             order(a->e.s_rate_err, c->e.s_rate_err, h1, h2),
                             order(a->e.point_err, c->e.point_err, h1, h2),
                             order(a->e.reaction_rel_err, c->e.reaction_rel_err, h1, h2)};
        sx_text_printf(&b, "%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", a->engine->name,
                       a->rung.variant, h1, h2, o[0], o[1], o[2], o[3]);
        sx_text_printf(md, "| %s %s | %g | %g | %.3f | %.3f | %.3f | %.3f |\n", a->engine->title,
                       a->rung.variant, h1, h2, o[0], o[1], o[2], o[3]);
    }
    return sx_text_write(&b, dir, "convergence.csv", err, errlen);
}

/* report.md's table of runs. */
static void report_runs(sx_text *md, const sx_linkage *L, const lrun *runs, size_t count)
{
    sx_text_printf(md, "| run | status | rows | s | s_rate | point (m) | reaction / peak "
                       "(joint) | t_stop diff (s) | energy residual | wall s | CPU s |\n"
                       "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        const sx_compare_linkage_errors *e = &r->e;
        if (r->status != SX_OK) {
            continue;
        }
        sx_text_printf(md, "| %s | %s | %zu/%zu | %.3g | %.3g | %.3g | %.3g (%s) | %.3g | %.3g "
                       "| %.3f | %.3f |\n", r->label, run_status(r), e->rows_compared,
                       e->rows_reference, e->s_err, e->s_rate_err, e->point_err,
                       e->reaction_rel_err,
                       e->reaction_worst >= 0 ? L->joints[e->reaction_worst].name : "-",
                       e->t_stop_diff, r->energy_residual, r->wall_s, r->cpu_s);
    }
    int heading = 0;
    for (size_t k = 0; k < count; k++) {
        if (runs[k].status != SX_OK) {
            if (!heading++) {
                sx_text_printf(md, "\nNot compared:\n\n");
            }
            sx_text_printf(md, "- %s: %s: %s\n", runs[k].label, run_status(&runs[k]), runs[k].msg);
        }
    }
}

/* The verdict line into md; 1 when it passes. */
static int report_verdict(sx_text *md, const lrun *runs, size_t count, int engines_explicit)
{
    int pass = 1;
    sx_text v = {0};
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        /* skipped from the default list: listed, not asked for by name */
        const int refused_from_default = r->skipped && !engines_explicit;
        if (r->status == SX_OK && !r->e.complete) {
            sx_text_printf(&v, "%s%s: %zu of %zu reference rows missing", pass ? "" : "; ",
                           r->label, r->e.rows_missing, r->e.rows_reference);
            pass = 0;
        } else if (r->status != SX_OK && !refused_from_default) {
            sx_text_printf(&v, "%s%s: failed", pass ? "" : "; ", r->label);
            pass = 0;
        }
    }
    if (pass) {
        sx_text_printf(md, "\nVerdict: PASS: every run asked for completed and was compared on "
                           "every reference row (accuracy reported, not judged)\n");
    } else {
        sx_text_printf(md, "\nVerdict: FAIL: %s\n", v.s != NULL ? v.s : "");
    }
    free(v.s);
    return pass;
}

/* ---------------------------------------------------------------- the plots */

#define PLOTS_DIR "plots"
#define PLOT_POINTS 800 /* per curve: finer than the figure's pixels */
/* What the plots write into DIR/plots (removed first, so that none of an earlier study
 * is left beside this one's). */
static const char *const plot_files[] = {
    "work-precision.dat", "input-error.dat", "plots.gp", "work-precision.png",
    "work-precision.svg", "input-error.png", "input-error.svg", "gnuplot-png.log",
    "gnuplot-svg.log"};
#define PLOT_FILE_COUNT (sizeof plot_files / sizeof plot_files[0])

/* The input's name and unit in the figures: "input angle (rad)", "input slide (m)". */
static const char *input_axis(const sx_linkage *L)
{
    return L->input.kind == SX_INPUT_JOINT_SLIDE ? "input slide s (m)" : "input angle s (rad)";
}

/* A run's title in the keys: "ODE world dt 0.001 s", "Simbody rkm acc 1e-08". */
static void run_title(const lrun *r, char *buf, size_t len)
{
    snprintf(buf, len, r->engine->fixed_step ? "%s %s dt %g s" : "%s %s acc %g", r->engine->title,
             r->rung.variant, r->rung.setting);
}

/* Work-precision data: one block (gnuplot `index`) per engine and variant, its rungs in
 * the ladder's order: cpu_s s_err reaction_rel_err setting; the blocks' titles into
 * titles[] ("ODE world"). Returns the block count. */
static size_t work_precision_data(const lrun *runs, size_t count, sx_text *d,
                                  char (*titles)[48])
{
    size_t blocks = 0;
    sx_text_printf(d, "# cpu_s s_err reaction_rel_err setting (a block per engine and variant)\n");
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        if (r->status != SX_OK || r->e.rows_compared == 0) {
            continue;
        }
        const int starts = blocks == 0 || k == 0 || runs[k - 1].engine != r->engine ||
                           strcmp(runs[k - 1].rung.variant, r->rung.variant) != 0 ||
                           runs[k - 1].status != SX_OK;
        if (starts) {
            sx_text_printf(d, "%s# %s %s\n", blocks ? "\n\n" : "", r->engine->name, r->rung.variant);
            snprintf(titles[blocks], 48, "%s %s", r->engine->title, r->rung.variant);
            blocks++;
        }
        sx_text_printf(d, "%.17g %.17g %.17g %.17g\n", r->cpu_s, r->e.s_err, r->e.reaction_rel_err,
                       r->rung.setting);
    }
    return blocks;
}

/* Rows of the reference per plotted point of the input's error. */
static size_t plot_window(const sx_linkage_result *ref)
{
    return (ref->rows - 1) / PLOT_POINTS + 1;
}

/* The input's error over time: one block per compared run, |s - s_ref| on the reference's
 * sample rows the run has (matched as sx_compare_linkage_diff matches them), at most
 * PLOT_POINTS rows: the largest error of each window of rows, at its time. */
static void input_error_data(const sx_linkage *L, const sx_linkage_result *ref, const lrun *runs,
                             size_t count, sx_text *d)
{
    const double tol = 1e-6 * L->sample_interval;
    const size_t nref = ref->rows - 1; /* the stop row apart */
    const size_t window = plot_window(ref);
    size_t blocks = 0;
    sx_text_printf(d, "# t_s abs_s_err (a block per run, in errors.csv's order of compared runs)\n");
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        if (r->status != SX_OK || r->e.rows_compared == 0) {
            continue;
        }
        sx_text_printf(d, "%s# %s\n", blocks++ ? "\n\n" : "", r->label);
        const size_t nrun = r->r->rows - 1;
        double worst = -1.0, worst_t = 0.0;
        size_t j = 0, in_window = 0;
        for (size_t i = 0; i < nref; i++) {
            while (j < nrun && r->r->t[j] < ref->t[i] - tol) {
                j++;
            }
            if (j < nrun && fabs(r->r->t[j] - ref->t[i]) <= tol) {
                const double e = fabs(r->r->input[3 * j] - ref->input[3 * i]);
                if (e > worst || isnan(e)) {
                    worst = e;
                    worst_t = ref->t[i];
                }
                j++;
            }
            if (++in_window == window || i + 1 == nref) {
                if (worst >= 0.0 || isnan(worst)) {
                    sx_text_printf(d, "%.17g %.17g\n", worst_t, worst);
                }
                worst = -1.0;
                in_window = 0;
            }
        }
    }
}

static const char *const plot_colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                           "#9467bd", "#8c564b", "#e377c2", "#17becf"};
#define PLOT_COLOURS (sizeof plot_colours / sizeof plot_colours[0])

/* plots.gp: work-precision (two panels: the input's and the worst reaction's error
 * against CPU time, log-log, a line per engine and variant over its ladder) and the
 * input's error over time (a line per run, log y; an engine's colour, a dash per rung). */
static void plot_script(const char *path, const sx_linkage *L, const lrun *runs, size_t count,
                        char (*titles)[48], size_t blocks, size_t window, sx_text *g)
{
    static const int markers[] = {7, 5, 9, 11, 13, 6, 4, 8};
    const char *name = strrchr(path, '/') != NULL ? strrchr(path, '/') + 1 : path;
    sx_text_printf(g, "# Figures of scissor-xval compare %s; run from the study directory:\n"
                      "#   gnuplot plots/plots.gp       (or -e \"FORMATS='png'\" for one format)\n"
                      "if (!exists('FORMATS')) FORMATS = 'png svg'\n"
                      "set grid\nset datafile separator whitespace\n"
                      "WP = 'plots/work-precision.dat'\nIE = 'plots/input-error.dat'\n\n",
                   path);
    sx_text b = {0};
    sx_text_printf(&b, "set multiplot layout 1,2 title 'Work-precision: error against the general "
                       "IC reference vs CPU time (%s)'\nset logscale xy\nset format x '%%.0e'\n"
                       "set format y '%%.0e'\nset xlabel 'CPU time of the run (s)'\n"
                       "set key below maxrows 3\nset bmargin 8\n", name);
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 0) {
            sx_text_printf(&b, "set ylabel 'max |s - s_ref|, %s'\nplot ", input_axis(L));
        } else {
            sx_text_printf(&b, "set ylabel 'worst joint reaction error / peak reaction'\nplot ");
        }
        for (size_t k = 0; k < blocks; k++) {
            sx_text_printf(&b, "%sWP index %zu using 1:%d with linespoints lw 2 pt %d ps 1.6 "
                               "lc rgb '%s' title '%s'", k ? ", " : "", k, panel == 0 ? 2 : 3,
                           markers[k % 8], plot_colours[k % PLOT_COLOURS], titles[k]);
        }
        sx_text_printf(&b, "\n");
    }
    sx_text_printf(&b, "unset multiplot\nunset logscale\nset format x '%%g'\nset format y '%%g'\n"
                       "set key default\nset bmargin");
    sx_compare_gnuplot_figure(g, "work-precision", "1500,650", b.s != NULL ? b.s : "");
    free(b.s);
    b = (sx_text){0};
    sx_text_printf(&b, "set title \"The input's error over time against the general IC "
                       "reference (%s)\\n|s - s_ref| at the reference's samples, the largest "
                       "of every %zu-row window\"\n"
                       "set logscale y\nset format y '%%.0e'\nset xlabel 't (s)'\n"
                       "set ylabel '|s - s_ref|, %s'\nset key outside right top\nplot ",
                   name, window, input_axis(L));
    size_t block = 0, engine_k = 0, rung_k = 0;
    for (size_t k = 0; k < count; k++) {
        const lrun *r = &runs[k];
        if (r->status != SX_OK || r->e.rows_compared == 0) {
            continue;
        }
        if (block > 0) { /* the same engine: the next dash; another: the next colour */
            const lrun *p = &runs[k - 1];
            rung_k = p->engine == r->engine ? rung_k + 1 : 0;
            engine_k += p->engine != r->engine;
        }
        char title[96];
        run_title(r, title, sizeof title);
        sx_text_printf(&b, "%sIE index %zu using 1:2 with lines lw 1.5 lc rgb '%s' dt %zu title "
                           "'%s'", block ? ", " : "", block, plot_colours[engine_k % PLOT_COLOURS],
                       rung_k % 5 + 1, title);
        block++;
    }
    sx_text_printf(&b, "\nunset logscale\nset format y '%%g'\nunset title\nset key default");
    sx_compare_gnuplot_figure(g, "input-error", "1100,650", b.s != NULL ? b.s : "");
    free(b.s);
}

/* An earlier study's plot files removed from DIR/plots (none of them left beside this
 * study's, or after --no-plots). */
static sx_status remove_plots(const char *dir, char *err, size_t errlen)
{
    for (size_t k = 0; k < PLOT_FILE_COUNT; k++) {
        char file[4096];
        snprintf(file, sizeof file, "%.3000s/%s/%s", dir, PLOTS_DIR, plot_files[k]);
        if (remove(file) != 0 && errno != ENOENT) {
            snprintf(err, errlen, "%.900s: cannot remove an earlier study's plot: %s", file,
                     strerror(errno));
            return SX_ERR_IO;
        }
    }
    return SX_OK;
}

/* DIR/plots: the data, plots.gp, then gnuplot (PNG and SVG side by side). *made = 1, or
 * the reason there are none in note (a missing or failing gnuplot, no compared run: a
 * note, not an error). SX_ERR_IO/NOMEM for the files, SX_ERR_INTERRUPTED. */
static sx_status write_plots(const char *path, const sx_linkage *L, const sx_linkage_result *ref,
                             const lrun *runs, size_t count, const char *dir, int *made,
                             char *note, size_t notelen, char *err, size_t errlen)
{
    *made = 0;
    char plots[4096];
    snprintf(plots, sizeof plots, "%.3000s/%s", dir, PLOTS_DIR);
    sx_status st = sx_mkdir_p(plots, err, errlen);
    char titles[MAX_RUNS][48];
    sx_text wp = {0}, ie = {0}, g = {0};
    const size_t blocks = work_precision_data(runs, count, &wp, titles);
    if (blocks == 0) {
        free(wp.s);
        snprintf(note, notelen, "no plots: no run was compared with the reference");
        return st;
    }
    input_error_data(L, ref, runs, count, &ie);
    plot_script(path, L, runs, count, titles, blocks, plot_window(ref), &g);
    if (st == SX_OK) {
        st = sx_text_write(&wp, plots, "work-precision.dat", err, errlen);
    }
    if (st == SX_OK) {
        st = sx_text_write(&ie, plots, "input-error.dat", err, errlen);
    }
    if (st == SX_OK) {
        st = sx_text_write(&g, plots, "plots.gp", err, errlen);
    }
    free(wp.s);
    free(ie.s);
    free(g.s);
    if (st != SX_OK) {
        return st;
    }
    static const char *const formats[2] = {"png", "svg"};
    pid_t pid[2];
    for (int i = 0; i < 2; i++) {
        pid[i] = sx_compare_gnuplot_start(dir, "FORMATS", formats[i], "plots/plots.gp", PLOTS_DIR);
    }
    int rc = 0, failed = 0;
    for (int i = 0; i < 2; i++) {
        const int r = sx_compare_gnuplot_wait(pid[i]);
        if (r != 0 && rc == 0) {
            rc = r;
            failed = i;
        }
    }
    if (sx_interrupted()) {
        snprintf(err, errlen, "interrupted by signal %d", sx_interrupted());
        return SX_ERR_INTERRUPTED;
    }
    if (rc == 127) {
        snprintf(note, notelen, "plots not made: gnuplot not found (install gnuplot; the script "
                 "is kept in %.900s/plots/plots.gp)", dir);
    } else if (rc != 0) {
        snprintf(note, notelen, "plots not made: gnuplot exited with status %d (see "
                 "%.900s/plots/gnuplot-%s.log)", rc, dir, formats[failed]);
    } else {
        *made = 1;
    }
    return SX_OK;
}

/* ---------------------------------------------------------------- the whole compare */

static sx_status write_tables(const char *path, const sx_linkage *L, const sx_linkage_result *ref,
                              const sx_linkage_stats *rs, double ref_wall, const lrun *runs,
                              size_t count, const sx_compare_study_options *opt,
                              const char *plots_note, FILE *out, int *pass, char *err,
                              size_t errlen)
{
    const char *dir = opt->output_dir;
    sx_status st = write_errors_csv(L, runs, count, dir, err, errlen);
    sx_text md = {0};
    sx_text_printf(&md, "# compare %s (%s)\n\nReference: the general IC solver (linkage/), rk8pd "
                   "tolerance %g: %zu rows, stop %s at t = %.12g s, energy residual %.3g, %.3f s "
                   "(%s/).\n\nEach run against it on the reference's sample rows matched by time "
                   "(the stop rows apart: t_stop diff); s, s_rate: max abs error; point: the "
                   "worst |(x, y)| error of any point; reaction: the worst |(fx, fy)| error of "
                   "any joint over the peak reaction %.6g N. Engine accuracy is reported, not "
                   "judged.\n\n", L->name[0] ? L->name : "linkage", path, rs->tolerance,
                   ref->rows, sx_stop_reason_name(rs->stop_reason), rs->t_stop,
                   rs->energy_residual, ref_wall, REFERENCE_DIR, runs[0].e.peak_reaction);
    report_runs(&md, L, runs, count);
    if (st == SX_OK) {
        st = write_orders(runs, count, dir, &md, err, errlen);
    }
    sx_text_printf(&md, "\n## Plots\n\n%s\n", plots_note);
    *pass = report_verdict(&md, runs, count, opt->engines_explicit);
    if (out != NULL && md.s != NULL) {
        fputs(md.s, out);
    }
    if (st == SX_OK && !sx_interrupted()) {
        st = sx_text_write(&md, dir, "report.md", err, errlen);
    } else {
        free(md.s);
    }
    if (st == SX_OK && sx_interrupted()) {
        snprintf(err, errlen, "interrupted by signal %d", sx_interrupted());
        st = SX_ERR_INTERRUPTED;
    }
    return st;
}

/* The reference into DIR/linkage; *ref_wall its seconds. */
static sx_status run_reference(const sx_linkage *L, const char *outdir, sx_linkage_result **ref,
                               sx_linkage_stats *rs, double *ref_wall, FILE *progress,
                               char *err, size_t errlen)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%.3000s/%s", outdir, REFERENCE_DIR);
    sx_linkage_options lo = sx_linkage_options_default();
    const double w0 = sx_wall_seconds();
    sx_status st = sx_linkage_solve(L, &lo, ref, rs, err, errlen);
    *ref_wall = sx_wall_seconds() - w0;
    if (st == SX_OK) {
        st = sx_mkdir_p(dir, err, errlen);
    }
    if (st == SX_OK) {
        st = sx_linkage_result_write(L, *ref, rs, dir, err, errlen);
    }
    if (st == SX_OK && progress != NULL) {
        fprintf(progress, "compare: %-22s %zu rows, %ld steps, %.3f s (reference)\n",
                REFERENCE_DIR, (*ref)->rows, rs->steps, *ref_wall);
    }
    return st;
}

sx_status sx_compare_linkage_run(const char *path, const sx_linkage *L,
                                 const sx_compare_study_options *opt, int plots, FILE *out,
                                 int *pass, char *err, size_t errlen)
{
    *pass = 0;
    lrun *runs = calloc(MAX_RUNS, sizeof *runs);
    size_t count = 0;
    if (runs == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_status st = plan_runs(L, opt, runs, &count, err, errlen);
    if (st == SX_OK) {
        st = prepare_dir(opt->output_dir, err, errlen);
    }
    sx_linkage_result *ref = NULL;
    sx_linkage_stats rs;
    double ref_wall = 0.0;
    if (st == SX_OK) {
        st = run_reference(L, opt->output_dir, &ref, &rs, &ref_wall, opt->progress, err, errlen);
    }
    for (size_t k = 0; st == SX_OK && k < count; k++) {
        lrun *r = &runs[k];
        if (k > 0 && runs[k - 1].engine == r->engine && runs[k - 1].skipped) {
            r->skipped = 1; /* refused once: the engine's other rungs are not tried */
            r->status = runs[k - 1].status;
            snprintf(r->msg, sizeof r->msg, "%s", runs[k - 1].msg);
        } else if (sx_interrupted()) {
            snprintf(err, errlen, "interrupted by signal %d", sx_interrupted());
            st = SX_ERR_INTERRUPTED;
        } else if (r->engine->run != NULL) {
            st = run_engine(L, ref, opt->output_dir, r, opt->progress, err, errlen);
        }
    }
    /* the plots (a missing gnuplot is a note, on stderr and in report.md), the tables */
    char note[SX_ERRLEN] = "not made (--no-plots)";
    if (st == SX_OK) {
        st = remove_plots(opt->output_dir, err, errlen);
    }
    if (st == SX_OK && plots) {
        int made = 0;
        st = write_plots(path, L, ref, runs, count, opt->output_dir, &made, note, sizeof note,
                         err, errlen);
        if (st == SX_OK && made) {
            snprintf(note, sizeof note, "plots/work-precision.png (.svg): the input's and the "
                     "worst joint reaction's error against CPU time, a line per engine over "
                     "its ladder; plots/input-error.png (.svg): the input's error |s - s_ref| "
                     "over time, a line per run (data: plots/*.dat; script: plots/plots.gp).");
        } else if (st == SX_OK) {
            fprintf(stderr, "scissor-xval: warning: %s\n", note);
        }
    }
    if (st == SX_OK) {
        st = write_tables(path, L, ref, &rs, ref_wall, runs, count, opt, note, out, pass, err,
                          errlen);
    }
    if (st == SX_OK) { /* everything written */
        char marker[4096];
        snprintf(marker, sizeof marker, "%.3000s/%s", opt->output_dir, MARKER);
        remove(marker);
    }
    for (size_t k = 0; st == SX_OK && k < count; k++) {
        if (runs[k].skipped && runs[k].engine->run != NULL && opt->engines_explicit) {
            snprintf(err, errlen, "%s refuses this linkage: %s", runs[k].engine->name, runs[k].msg);
            st = SX_ERR_INPUT; /* named by the user: bad input, after the report says so */
        }
    }
    for (size_t k = 0; k < count; k++) {
        sx_linkage_result_destroy(runs[k].r);
    }
    free(runs);
    sx_linkage_result_destroy(ref);
    return st;
}
