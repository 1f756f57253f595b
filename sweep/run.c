/* run.c -- running a sweep: one JSON line per case appended atomically, resumable,
 * spread over local worker processes and deterministic shards. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include "analytic.h"
#include "compare_study.h"
#include "linkage_solver.h"
#include "mechanism_linkage_scissor.h"
#include "provenance.h"
#include "sweep.h"
#include "sweep_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* "K/M" of the shard being run, for the records' provenance (set by sx_sweep_run before
 * the workers fork) */
static char shard_text[32] = "1/1";

/* The drive force's least and greatest value and its peak: F (signed, along +Y as in
 * docs/model.md: negative deploys) at the first sample of largest |F|, as summary.json's
 * drive_force.peak; the peak base force |(base_fx, base_fy)| and the peak |base_mz|,
 * with their times. */
static void drive_and_base_figures(const sx_result *r, cJSON *a)
{
    double fmin = INFINITY, fmax = -INFINITY, bf = -1.0, bm = -1.0, fpk = -1.0;
    size_t kbf = 0, kbm = 0, kpk = 0;
    for (size_t k = 0; k < r->rows; k++) {
        const double f = r->drive_force[k], *w = sx_result_base(r, k);
        const double mag = hypot(w[SX_BASE_FX], w[SX_BASE_FY]), mz = fabs(w[SX_BASE_MZ]);
        fmin = fmin < f ? fmin : f;
        fmax = fmax > f ? fmax : f;
        if (fabs(f) > fpk) {
            fpk = fabs(f);
            kpk = k;
        }
        if (mag > bf) {
            bf = mag;
            kbf = k;
        }
        if (mz > bm) {
            bm = mz;
            kbm = k;
        }
    }
    cJSON_AddNumberToObject(a, "peak_drive_force", r->drive_force[kpk]);
    cJSON_AddNumberToObject(a, "peak_drive_force_t", r->t[kpk]);
    cJSON_AddNumberToObject(a, "drive_force_min", fmin);
    cJSON_AddNumberToObject(a, "drive_force_max", fmax);
    cJSON_AddNumberToObject(a, "peak_base_force", bf);
    cJSON_AddNumberToObject(a, "peak_base_force_t", r->t[kbf]);
    cJSON_AddNumberToObject(a, "peak_base_moment", bm);
    cJSON_AddNumberToObject(a, "peak_base_moment_t", r->t[kbm]);
}

/* Where each case's generated case file (always) and, with keep_runs, its analytic
 * result files go: dir/cases/case-INDEX.ini and dir/runs/case-INDEX/ (set by
 * sx_sweep_run before any case runs; the worker processes inherit them). */
static char sweep_dir[4096];
static int sweep_keep_runs;

/* The reference's figures of one case into object a: its stop, the peak hinge force
 * over the run and where it is, the energy residual, the drive and base figures. */
static void reference_object(cJSON *a, const sx_topology *topo, const sx_result *r,
                             sx_stop_reason reason, double t_stop, double theta_stop,
                             double omega_stop, double energy_residual)
{
    double peak = 0.0;
    size_t peak_row = 0;
    int peak_joint = 0;
    if (!sx_result_peak_force(r, topo, &peak_joint, &peak_row, &peak)) {
        peak_joint = 0;
    }
    cJSON_AddStringToObject(a, "stop_reason", sx_stop_reason_name(reason));
    cJSON_AddNumberToObject(a, "t_stop", t_stop);
    cJSON_AddNumberToObject(a, "theta_stop", theta_stop);
    cJSON_AddNumberToObject(a, "omega_stop", omega_stop);
    cJSON_AddNumberToObject(a, "peak_force", peak);
    cJSON_AddStringToObject(a, "peak_force_joint", topo->joints[peak_joint].name);
    cJSON_AddNumberToObject(a, "peak_force_t", r->t[peak_row]);
    cJSON_AddNumberToObject(a, "peak_force_theta", r->theta[peak_row]);
    cJSON_AddNumberToObject(a, "energy_residual", energy_residual);
    drive_and_base_figures(r, a);
}

/* A reference run's status into line ("interrupted", "error" with its message, "ok");
 * 1 when it is ok. */
static int run_status(cJSON *line, sx_status st, const char *err)
{
    if (st == SX_OK) {
        cJSON_AddStringToObject(line, "status", "ok");
        return 1;
    }
    if (st == SX_ERR_INTERRUPTED) {
        cJSON_AddStringToObject(line, "status", "interrupted");
    } else {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", err);
    }
    return 0;
}

/* An ok line turned into an error one (its files could not be written). */
static void status_error(cJSON *line, const char *err)
{
    cJSON_ReplaceItemInObject(line, "status", cJSON_CreateString("error"));
    cJSON_AddStringToObject(line, "error", err);
}

/* The analytic figures of one case (run_dir: its result files there; NULL: none). */
static void analytic_figures(const sx_case *c, const char *run_dir, cJSON *line, char *err,
                             size_t errlen)
{
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *r = topo ? sx_result_create(topo) : NULL;
    if (r == NULL) {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", "out of memory");
        sx_topology_destroy(topo);
        return;
    }
    sx_analytic_options opt = sx_analytic_default_options(c);
    sx_analytic_stats stats;
    sx_status st = sx_analytic_run(c, topo, &opt, r, &stats, err, errlen);
    if (run_status(line, st, err)) {
        cJSON *a = cJSON_AddObjectToObject(line, "analytic");
        reference_object(a, topo, r, stats.run.stop_reason, stats.run.t_stop,
                         stats.run.theta_stop, stats.run.omega_stop, stats.run.energy_residual);
        if (run_dir != NULL && sx_result_write(r, topo, run_dir, err, errlen) != SX_OK) {
            status_error(line, err);
        }
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* The reference of a case with units of their own ([unit.T], which the closed form
 * refuses): the general IC solver (linkage/, rk8pd at the case's tolerance, as
 * `scissor-xval linkage CASE` runs it), its figures as analytic's in a "reference"
 * object with "model": "linkage" (run_dir: the files `linkage CASE` writes but
 * summary.json, the units' own angles in trajectory.csv). A chain that cannot close
 * names the unit nearest to flat. */
static void linkage_reference_figures(const sx_case *c, const char *run_dir, cJSON *line,
                                      char *err, size_t errlen)
{
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *r = topo ? sx_result_create(topo) : NULL;
    sx_linkage *L = NULL;
    sx_linkage_result *lr = NULL;
    sx_linkage_stats stats;
    sx_status st = r != NULL ? sx_linkage_from_case(c, &L, err, errlen) : SX_ERR_NOMEM;
    if (st == SX_ERR_NOMEM && r == NULL) {
        snprintf(err, errlen, "out of memory");
    }
    if (st == SX_OK) {
        sx_linkage_options opt = sx_linkage_options_default(); /* the case's tolerance */
        st = sx_linkage_solve(L, &opt, &lr, &stats, err, errlen);
    }
    if (st == SX_ERR_SINGULAR) { /* which unit's triangle closes flat there */
        const char *at = strstr(err, "input = ");
        double angle = NAN;
        const int unit = at != NULL ? sx_scissor_flattest_unit(c, strtod(at + 8, NULL), &angle)
                                    : 0;
        const size_t n = strlen(err);
        if (unit > 0 && n < errlen) {
            snprintf(err + n, errlen - n, "; [unit.%d]: unit %d %s", unit, unit,
                     isnan(angle) ? "closes flat here: the chain cannot close beyond this "
                                    "theta_1 (docs/model.md)"
                                  : "stands nearest to flat here (docs/model.md)");
        }
    }
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, r, err, errlen);
    }
    if (run_status(line, st, err)) {
        const size_t last = lr->rows - 1;
        cJSON *a = cJSON_AddObjectToObject(line, "reference");
        cJSON_AddStringToObject(a, "model", "linkage");
        cJSON_AddNumberToObject(a, "tolerance", stats.tolerance);
        reference_object(a, topo, r, stats.stop_reason, stats.t_stop, lr->input[3 * last],
                         lr->input[3 * last + 1], stats.energy_residual);
        if (run_dir != NULL &&
            sx_linkage_scissor_write(c, L, lr, run_dir, err, errlen) != SX_OK) {
            status_error(line, err);
        }
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

/* A compared run's stop and error figures, in the record's order (ODE's and the general
 * solver's objects alike). */
static void level_errors(cJSON *o, const sx_compare_level *lv)
{
    cJSON_AddNumberToObject(o, "t_stop", lv->run.t_stop);
    cJSON_AddNumberToObject(o, "stop_time_err", lv->stop_time_err);
    cJSON_AddNumberToObject(o, "theta_err", lv->err[SX_COMPARE_Q_THETA].max_abs);
    cJSON_AddNumberToObject(o, "omega_rel", lv->err[SX_COMPARE_Q_OMEGA].rel);
    cJSON_AddNumberToObject(o, "force_rel", lv->err[SX_COMPARE_Q_FORCE].rel);
    cJSON_AddStringToObject(o, "force_where", lv->err[SX_COMPARE_Q_FORCE].where);
}

/* ODE at the sweep's dt against the analytic reference: the compare module's study
 * on the two-rung ladder 2 dt, dt (errors relative to peak and stop-time error at dt,
 * the observed order between the rungs, the verdict against the case's [tolerances]). */
static void ode_figures(const sx_sweep *s, const sx_case *c, cJSON *line, char *err,
                        size_t errlen)
{
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.dt_count = 2;
    opt.dt[0] = 2.0 * s->dt;
    opt.dt[1] = s->dt;
    opt.output_dir = NULL;
    opt.jobs = 1;
    opt.engine_count = 1; /* ODE's ladder alone (the default list runs every engine) */
    snprintf(opt.engines[0], sizeof opt.engines[0], "ode");
    opt.engines_explicit = 1;
    sx_compare_study *study = NULL;
    sx_status st = sx_compare_study_run(c, &opt, &study, err, errlen);
    cJSON *o = cJSON_AddObjectToObject(line, "ode");
    if (st == SX_ERR_INTERRUPTED) {
        cJSON_ReplaceItemInObject(line, "status", cJSON_CreateString("interrupted"));
        sx_compare_study_destroy(study);
        return;
    }
    if (st != SX_OK) {
        cJSON_AddStringToObject(o, "error", err);
        cJSON_AddStringToObject(line, "verdict", "error");
        sx_compare_study_destroy(study);
        return;
    }
    const sx_compare_level *lv = sx_compare_study_level(study, 1);
    cJSON_AddNumberToObject(o, "dt", s->dt);
    level_errors(o, lv);
    cJSON_AddNumberToObject(o, "theta_order", sx_compare_study_order(study, 0, SX_COMPARE_Q_THETA, 1));
    cJSON_AddNumberToObject(o, "force_order", sx_compare_study_order(study, 0, SX_COMPARE_Q_FORCE, 1));
    cJSON_AddNumberToObject(o, "drive_force_rel", lv->err[SX_COMPARE_Q_DRIVE].rel);
    cJSON_AddNumberToObject(o, "base_force_rel", lv->err[SX_COMPARE_Q_BASE_FORCE].rel);
    cJSON_AddNumberToObject(o, "base_moment_rel", lv->err[SX_COMPARE_Q_BASE_MOMENT].rel);
    cJSON_AddStringToObject(line, "verdict", sx_compare_study_pass(study) ? "pass" : "fail");
    sx_compare_study_destroy(study);
}

/* The general IC solver (compare's `linkage` model) at the case's tolerance against the
 * analytic reference: its errors relative to peak, stop-time error, energy residual
 * ("linkage" object; its "error" on a failure, which fails the case; no wall time: a
 * record is the same whoever runs it). */
static void linkage_figures(const sx_case *c, cJSON *line, char *err, size_t errlen)
{
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.output_dir = NULL;
    opt.jobs = 1;
    opt.engine_count = 1;
    snprintf(opt.engines[0], sizeof opt.engines[0], "linkage");
    opt.engines_explicit = 1;
    opt.ladder_count = 1; /* one rung: rk8pd at the case's tolerance, as the reference */
    snprintf(opt.ladders[0].engine, sizeof opt.ladders[0].engine, "linkage");
    opt.ladders[0].count = 1;
    snprintf(opt.ladders[0].rungs[0].variant, sizeof opt.ladders[0].rungs[0].variant, "rk8pd");
    opt.ladders[0].rungs[0].setting = c->tolerance;
    sx_compare_study *study = NULL;
    sx_status st = sx_compare_study_run(c, &opt, &study, err, errlen);
    cJSON *o = cJSON_AddObjectToObject(line, "linkage");
    if (st == SX_ERR_INTERRUPTED) {
        cJSON_ReplaceItemInObject(line, "status", cJSON_CreateString("interrupted"));
    } else if (st != SX_OK) {
        cJSON_AddStringToObject(o, "error", err);
    } else {
        const sx_compare_level *lv = sx_compare_study_level(study, 0);
        cJSON_AddNumberToObject(o, "tolerance", c->tolerance);
        level_errors(o, lv);
        cJSON_AddNumberToObject(o, "energy_residual", lv->run.energy_residual);
    }
    sx_compare_study_destroy(study);
}

/* Evaluate case `index` into one JSON line (newline-terminated, malloc'd). NULL when
 * a SIGINT/SIGTERM came before the line was complete: a case whose run may have been
 * cut short (an analytic or ODE run, the comparison) is not a result, and the resume
 * runs it again. */
static char *case_line(const sx_sweep *s, long index)
{
    char err[SX_ERRLEN] = "";
    cJSON *line = cJSON_CreateObject();
    cJSON_AddStringToObject(line, "sweep", s->id);
    cJSON_AddNumberToObject(line, "index", (double)index);
    cJSON_AddNumberToObject(line, "total", (double)s->total);
    double values[SX_SWEEP_MAX_KEYS];
    sx_sweep_params(s, index, values);
    cJSON *params = cJSON_AddObjectToObject(line, "params");
    for (int k = 0; k < s->key_count; k++) {
        char name[128];
        snprintf(name, sizeof name, "%s.%s", s->keys[k].section, s->keys[k].name);
        char text[SX_SWEEP_WORD_LEN];
        if (s->keys[k].is_text || !sx_sweep_value_text(s, k, values[k], text, sizeof text)) {
            sx_sweep_value_text(s, k, values[k], text, sizeof text);
            cJSON_AddStringToObject(params, name, text); /* a word, or "-" (left out) */
        } else {
            cJSON_AddNumberToObject(params, name, values[k]);
        }
    }
    double t0 = sx_wall_seconds();
    sx_case c;
    /* the generated case file, kept beside the results (any row can be rerun) */
    char *case_text = NULL, case_name[64], run_dir[4200];
    size_t case_len = 0;
    snprintf(case_name, sizeof case_name, "case-%ld.ini", index);
    snprintf(run_dir, sizeof run_dir, "%s/runs/case-%ld", sweep_dir, index);
    sx_status kept = SX_OK;
    if (sweep_dir[0] != '\0' &&
        (kept = sx_sweep_case_text(s, index, &case_text, &case_len, err, sizeof err)) == SX_OK) {
        char cases_dir[4200];
        snprintf(cases_dir, sizeof cases_dir, "%s/cases", sweep_dir);
        kept = sx_write_file_atomic(cases_dir, case_name, case_text, err, sizeof err);
    }
    free(case_text);
    if (kept != SX_OK) {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", err);
    } else if (sx_sweep_case(s, index, &c, err, sizeof err) != SX_OK) {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", err);
    } else {
        const int own_units = !sx_case_units_equal(&c, NULL, NULL);
        if (own_units && s->want_analytic) { /* asked for by name: its one-line refusal */
            sx_case_require_equal_units(&c, "analytic (the closed form)", err, sizeof err);
            cJSON_AddStringToObject(line, "status", "error");
            cJSON_AddStringToObject(line, "error", err);
        } else if (own_units) {
            linkage_reference_figures(&c, sweep_keep_runs ? run_dir : NULL, line, err,
                                      sizeof err);
        } else {
            analytic_figures(&c, sweep_keep_runs ? run_dir : NULL, line, err, sizeof err);
        }
        const cJSON *ok = cJSON_GetObjectItem(line, "status");
        if (s->run_ode && cJSON_IsString(ok) && strcmp(ok->valuestring, "ok") == 0) {
            ode_figures(s, &c, line, err, sizeof err);
        }
        ok = cJSON_GetObjectItem(line, "status");
        if (s->run_linkage && !own_units && cJSON_IsString(ok) &&
            strcmp(ok->valuestring, "ok") == 0) { /* own units: the reference already */
            linkage_figures(&c, line, err, sizeof err);
        }
    }
    cJSON_AddNumberToObject(line, "wall_time_s", sx_wall_seconds() - t0);
    /* what made the record (merge leaves it and the wall time out of the table) */
    const sx_provenance *p = sx_provenance_get();
    cJSON *prov = cJSON_AddObjectToObject(line, "provenance");
    for (int k = 0; k < sx_provenance_count; k++) {
        cJSON_AddStringToObject(prov, sx_provenance_names[k], sx_provenance_field(p, k));
    }
    cJSON_AddStringToObject(prov, "shard", shard_text);
    char *text = NULL;
    const cJSON *status = cJSON_GetObjectItem(line, "status");
    if (!sx_interrupted() &&
        (!cJSON_IsString(status) || strcmp(status->valuestring, "interrupted") != 0)) {
        char *json = cJSON_PrintUnformatted(line);
        if (json != NULL) {
            size_t n = strlen(json);
            text = malloc(n + 2);
            if (text != NULL) {
                memcpy(text, json, n);
                text[n] = '\n';
                text[n + 1] = '\0';
            }
            free(json);
        }
    }
    cJSON_Delete(line);
    return text;
}

/* One write(2) per line on an O_APPEND descriptor: lines never interleave. A write cut
 * short (a full disk) gets a newline after its fragment where it can, so that the lines
 * the other workers append stay whole (the next start drops the fragment). 0, or -1
 * with the message in err. */
static int append_line(int fd, const char *text, const char *path, char *err, size_t errlen)
{
    size_t n = strlen(text);
    ssize_t w = write(fd, text, n);
    if (w == (ssize_t)n) {
        return 0;
    }
    int e = w < 0 ? errno : ENOSPC;
    if (w > 0) {
        ssize_t nl = write(fd, "\n", 1);
        (void)nl;
    }
    snprintf(err, errlen, "%s: write failed: %s", path, strerror(e));
    return -1;
}

static void progress_line(long done, long total, double started)
{
    double elapsed = sx_wall_seconds() - started;
    double rate = elapsed > 0 ? (double)done / elapsed : 0.0;
    double eta = rate > 0 ? (double)(total - done) / rate : 0.0;
    fprintf(stderr, "\rsweep: %ld/%ld cases, %.1f/s, ETA %.0f s   ", done, total, rate, eta);
    fflush(stderr);
}

/* Run the listed cases, appending to fd. With `next` (shared by the worker processes)
 * each worker takes the next case not yet taken, so that the work balances itself;
 * without it the cases are run in order. Returns 0, 1 on a write error (message in
 * err), 130 when interrupted (the case in flight not written). */
static int run_list(const sx_sweep *s, const long *cases, long count, long *next, int fd,
                    const char *path, int progress, long done_before, long total_shard,
                    char *err, size_t errlen)
{
    double started = sx_wall_seconds();
    long done = done_before;
    for (long taken = 0;; taken++) {
        if (sx_interrupted()) {
            return 130;
        }
        long i = next != NULL ? __atomic_fetch_add(next, 1, __ATOMIC_RELAXED) : taken;
        if (i >= count) {
            return 0;
        }
        char *text = case_line(s, cases[i]);
        if (text == NULL) {
            if (sx_interrupted()) {
                return 130;
            }
            snprintf(err, errlen, "out of memory for the result line of case %ld", cases[i]);
            return 1;
        }
        int bad = append_line(fd, text, path, err, errlen);
        free(text);
        if (bad) {
            return 1;
        }
        done++;
        if (progress) {
            progress_line(done, total_shard, started);
        }
    }
}

/* Count newline-terminated lines of the file (for the progress line of the parent). */
static long count_lines(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return 0;
    }
    long n = 0;
    int ch;
    while ((ch = getc(f)) != EOF) {
        n += ch == '\n';
    }
    fclose(f);
    return n;
}

/* The sweep's hold on its directory (flock(2), released when the descriptor closes):
 * exclusive when no other sweep is writing into it, so that results.jsonl may be
 * repaired (*alone = 1), shared otherwise. -1 (and *alone = 1: as before there were
 * locks) where the file system has no flock. */
static int lock_dir(const char *dir, int *alone)
{
    *alone = 1;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
        return fd;
    }
    if (errno == EWOULDBLOCK) {
        *alone = 0; /* another sweep appends: wait only for its start (its repair) */
        while (flock(fd, LOCK_SH) != 0 && errno == EINTR && !sx_interrupted()) {
        }
        return fd;
    }
    close(fd);
    return -1;
}

/* Run the pending cases on `jobs` worker processes (fork) appending to fd, the parent
 * waiting for its own workers (and forwarding SIGINT/SIGTERM to them, also when only
 * the parent was signalled). 0, 1 (message in err), 130 interrupted. */
static int run_workers(const sx_sweep *s, const long *cases, long pending, int jobs, int fd,
                       const char *path, int progress, long shard_done, long shard_total,
                       char *err, size_t errlen)
{
    pid_t pids[256];
    int alive[256];
    if (jobs > 256) {
        jobs = 256;
    }
    fflush(NULL);
    /* the index of the next pending case, shared by the workers */
    long *next = mmap(NULL, sizeof *next, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                      -1, 0);
    if (next == MAP_FAILED) {
        snprintf(err, errlen, "mmap failed: %s", strerror(errno));
        return 1;
    }
    *next = 0;
    int code = 0, started_jobs = 0;
    for (int w = 0; w < jobs; w++) {
        pid_t pid = fork();
        if (pid == 0) {
            char werr[SX_ERRLEN] = "";
            int rc = run_list(s, cases, pending, next, fd, path, 0, 0, 0, werr, sizeof werr);
            if (rc == 1) {
                fprintf(stderr, "scissor-xval: %s\n", werr);
            }
            _exit(rc);
        }
        if (pid < 0) {
            code = 1;
            snprintf(err, errlen, "fork failed: %s", strerror(errno));
            *next = pending; /* the workers started take no new case */
            break;
        }
        pids[started_jobs] = pid;
        alive[started_jobs++] = 1;
    }
    double t0 = sx_wall_seconds();
    long lines_before = progress ? count_lines(path) : 0;
    int running = started_jobs, forwarded = 0, killed_by = 0;
    double shown = 0.0;
    while (running > 0) {
        /* poll the workers every 20 ms (a signal cuts the pause short) */
        for (int w = 0; w < started_jobs; w++) {
            int wstatus = 0;
            pid_t pid = alive[w] ? waitpid(pids[w], &wstatus, WNOHANG) : 0;
            if (pid == 0 || (pid < 0 && errno == EINTR)) {
                continue;
            }
            alive[w] = 0;
            running--;
            int rc = pid < 0 ? 1 : WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 1;
            if (pid > 0 && WIFSIGNALED(wstatus)) {
                killed_by = WTERMSIG(wstatus);
            }
            if (rc != 0 && (code == 0 || code == 130)) {
                code = rc == 130 ? 130 : 1;
            }
        }
        if (sx_interrupted() && !forwarded) {
            for (int w = 0; w < started_jobs; w++) {
                if (alive[w]) {
                    kill(pids[w], SIGTERM);
                }
            }
            forwarded = 1;
        }
        if (progress && (running == 0 || sx_wall_seconds() - shown >= 0.25)) {
            /* 4 per second (it reads the file), and the last count */
            shown = sx_wall_seconds();
            long now_done = shard_done + count_lines(path) - lines_before;
            double elapsed = sx_wall_seconds() - t0;
            double rate = elapsed > 0 ? (double)(now_done - shard_done) / elapsed : 0.0;
            fprintf(stderr, "\rsweep: %ld/%ld cases, %.1f/s, ETA %.0f s   ", now_done,
                    shard_total, rate, rate > 0 ? (double)(shard_total - now_done) / rate : 0.0);
            fflush(stderr);
        }
        if (running == 0) {
            break;
        }
        struct timespec pause = {0, 20000000};
        nanosleep(&pause, NULL);
    }
    munmap(next, sizeof *next);
    if (sx_interrupted()) {
        return 130;
    }
    if (code == 1 && err[0] == '\0') {
        if (killed_by != 0) {
            snprintf(err, errlen, "a worker process was killed by signal %d; run again to "
                     "resume (its case runs again)", killed_by);
        } else {
            snprintf(err, errlen, "%s: a worker process failed (its message above)", path);
        }
    }
    return code;
}

/* DIR, DIR/cases and (--keep-runs) DIR/runs made; the folder and the option recorded
 * for the workers. */
static sx_status make_sweep_dirs(const sx_sweep_options *opt, const char *dir, char *err,
                                 size_t errlen)
{
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/cases", dir);
    st = sx_mkdir_p(path, err, errlen);
    if (st == SX_OK && opt->keep_runs) {
        snprintf(path, sizeof path, "%s/runs", dir);
        st = sx_mkdir_p(path, err, errlen);
    }
    if (st == SX_OK) {
        snprintf(sweep_dir, sizeof sweep_dir, "%s", dir);
        sweep_keep_runs = opt->keep_runs;
    }
    return st;
}

/* What DIR/results.jsonl holds already into seen (a killed sweep may have left a torn
 * last line, a full disk a fragment: cut and dropped when no other sweep is appending to
 * the file), then the file opened for appending into *fd, with the directory's lock in
 * *lock (-1 without one; to be closed by the caller also on failure). */
static sx_status open_results(const sx_sweep *s, const char *dir, const char *path,
                              sx_sweep_seen *seen, int *fd, int *lock, char *err, size_t errlen)
{
    int alone = 1;
    *fd = -1;
    *lock = lock_dir(dir, &alone);
    sx_status st = sx_sweep_scan_results(dir, s->id, alone, !alone, seen, err, errlen);
    if (*lock >= 0 && alone) {
        flock(*lock, LOCK_SH); /* the repair is done: other sweeps may append too */
    }
    if (st == SX_OK) {
        *fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
        if (*fd < 0) {
            snprintf(err, errlen, "%s: cannot open for appending: %s", path, strerror(errno));
            st = SX_ERR_IO;
        }
    }
    return st;
}

/* This shard's pending cases into cases[], in index order, run in one process or in
 * opt->jobs workers appending to fd: 0, 1 (a case or worker failed, err says which),
 * 130 interrupted. */
static int run_shard(const sx_sweep *s, const sx_sweep_options *opt, const sx_sweep_seen *seen,
                     long *cases, int fd, const char *path, long *shard_total, char *err,
                     size_t errlen)
{
    long pending = 0, shard_done = 0;
    *shard_total = 0;
    for (long i = opt->shard - 1; i < s->total; i += opt->shards) {
        (*shard_total)++;
        if (seen->state[i]) {
            shard_done++;
        } else {
            cases[pending++] = i;
        }
    }
    int progress = opt->progress && isatty(2);
    int code = 0;
    int jobs = opt->jobs < 1 ? 1 : opt->jobs;
    if (jobs > pending) {
        jobs = pending > 0 ? (int)pending : 1;
    }
    if (jobs == 1) {
        code = run_list(s, cases, pending, NULL, fd, path, progress, shard_done, *shard_total, err,
                        errlen);
    } else {
        code = run_workers(s, cases, pending, jobs, fd, path, progress, shard_done, *shard_total,
                           err, errlen);
    }
    if (progress) {
        fputc('\n', stderr);
    }
    return code;
}

sx_status sx_sweep_run(const sx_sweep *s, const sx_sweep_options *opt, const char *dir,
                       sx_sweep_tally *tally, char *err, size_t errlen)
{
    memset(tally, 0, sizeof *tally);
    err[0] = '\0';
    snprintf(shard_text, sizeof shard_text, "%d/%d", opt->shard, opt->shards);
    (void)sx_provenance_get(); /* once, before the workers fork */
    sx_status st = make_sweep_dirs(opt, dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/results.jsonl", dir);
    sx_sweep_seen seen = {s->total, calloc((size_t)s->total, 1), -1, ""};
    long *cases = malloc(sizeof *cases * (size_t)(s->total / opt->shards + 1));
    if (seen.state == NULL || cases == NULL) {
        free(seen.state);
        free(cases);
        snprintf(err, errlen, "out of memory for %ld cases", s->total);
        return SX_ERR_NOMEM;
    }
    int fd = -1, lock = -1;
    st = open_results(s, dir, path, &seen, &fd, &lock, err, errlen);
    if (st != SX_OK) {
        if (lock >= 0) {
            close(lock);
        }
        free(seen.state);
        free(cases);
        return st;
    }
    long shard_total = 0;
    int code = run_shard(s, opt, &seen, cases, fd, path, &shard_total, err, errlen);
    if (close(fd) != 0 && code == 0) {
        snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno));
        code = 1;
    }
    free(cases);
    /* what this shard has now (quietly: the start reported what it skipped) */
    char err2[SX_ERRLEN];
    if (sx_sweep_scan_results(dir, s->id, 0, 1, &seen, err2, sizeof err2) == SX_OK) {
        sx_sweep_tally_cases(&seen, opt->shard - 1, opt->shards, tally);
    } else {
        tally->total = shard_total;
    }
    free(seen.state);
    if (lock >= 0) {
        close(lock);
    }
    if (code == 130) {
        snprintf(err, errlen, "interrupted: %ld of %ld cases of this shard done; run again to "
                 "resume", tally->done, tally->total);
        return SX_ERR_INTERRUPTED;
    }
    if (code != 0) {
        return SX_ERR_IO;
    }
    return SX_OK;
}
