/* run.c -- running a sweep: one JSON line per case appended atomically, resumable,
 * spread over local worker processes and deterministic shards. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include "analytic.h"
#include "compare.h"
#include "sweep.h"
#include "sweep_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The drive force's least and greatest value and its peak |F|; the peak base force
 * |(base_fx, base_fy)| and the peak |base_mz|, with their times. */
static void drive_and_base_figures(const sx_result *r, cJSON *a)
{
    double fmin = INFINITY, fmax = -INFINITY, bf = -1.0, bm = -1.0;
    size_t kmin = 0, kmax = 0, kbf = 0, kbm = 0;
    for (size_t k = 0; k < r->rows; k++) {
        const double f = r->drive_force[k], *w = sx_result_base(r, k);
        const double mag = hypot(w[SX_BASE_FX], w[SX_BASE_FY]), mz = fabs(w[SX_BASE_MZ]);
        if (f < fmin) {
            fmin = f;
            kmin = k;
        }
        if (f > fmax) {
            fmax = f;
            kmax = k;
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
    size_t kpk = fabs(fmin) >= fabs(fmax) ? kmin : kmax;
    cJSON_AddNumberToObject(a, "peak_drive_force", fabs(r->drive_force[kpk]));
    cJSON_AddNumberToObject(a, "peak_drive_force_t", r->t[kpk]);
    cJSON_AddNumberToObject(a, "drive_force_min", fmin);
    cJSON_AddNumberToObject(a, "drive_force_max", fmax);
    cJSON_AddNumberToObject(a, "peak_base_force", bf);
    cJSON_AddNumberToObject(a, "peak_base_force_t", r->t[kbf]);
    cJSON_AddNumberToObject(a, "peak_base_moment", bm);
    cJSON_AddNumberToObject(a, "peak_base_moment_t", r->t[kbm]);
}

/* The analytic figures of one case. */
static void analytic_figures(const sx_case *c, cJSON *line, char *err, size_t errlen)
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
    if (st == SX_ERR_INTERRUPTED) {
        cJSON_AddStringToObject(line, "status", "interrupted");
    } else if (st != SX_OK) {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", err);
    } else {
        /* the peak hinge force over the run and where it is */
        double peak = 0.0;
        size_t peak_row = 0;
        int peak_joint = 0;
        if (!sx_result_peak_force(r, topo, &peak_joint, &peak_row, &peak)) {
            peak_joint = 0;
        }
        cJSON_AddStringToObject(line, "status", "ok");
        cJSON *a = cJSON_AddObjectToObject(line, "analytic");
        cJSON_AddStringToObject(a, "stop_reason", sx_stop_reason_name(stats.stop_reason));
        cJSON_AddNumberToObject(a, "t_stop", stats.t_stop);
        cJSON_AddNumberToObject(a, "theta_stop", stats.theta_stop);
        cJSON_AddNumberToObject(a, "omega_stop", stats.omega_stop);
        cJSON_AddNumberToObject(a, "peak_force", peak);
        cJSON_AddStringToObject(a, "peak_force_joint", topo->joints[peak_joint].name);
        cJSON_AddNumberToObject(a, "peak_force_t", r->t[peak_row]);
        cJSON_AddNumberToObject(a, "peak_force_theta", r->theta[peak_row]);
        cJSON_AddNumberToObject(a, "energy_residual", stats.energy_residual);
        drive_and_base_figures(r, a);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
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
    if (st != SX_OK) {
        cJSON_AddStringToObject(o, "error", err);
        cJSON_AddStringToObject(line, "verdict", "error");
        sx_compare_study_destroy(study);
        return;
    }
    const sx_compare_level *lv = &study->levels[1];
    cJSON_AddNumberToObject(o, "dt", s->dt);
    cJSON_AddNumberToObject(o, "t_stop", lv->run.t_stop);
    cJSON_AddNumberToObject(o, "stop_time_err", lv->stop_time_err);
    cJSON_AddNumberToObject(o, "theta_err", lv->err[SX_COMPARE_Q_THETA].max_abs);
    cJSON_AddNumberToObject(o, "omega_rel", lv->err[SX_COMPARE_Q_OMEGA].rel);
    cJSON_AddNumberToObject(o, "force_rel", lv->err[SX_COMPARE_Q_FORCE].rel);
    cJSON_AddStringToObject(o, "force_where", lv->err[SX_COMPARE_Q_FORCE].where);
    cJSON_AddNumberToObject(o, "theta_order", study->order_grid[0][SX_COMPARE_Q_THETA]);
    cJSON_AddNumberToObject(o, "force_order", study->order_grid[0][SX_COMPARE_Q_FORCE]);
    cJSON_AddNumberToObject(o, "drive_force_rel", lv->err[SX_COMPARE_Q_DRIVE].rel);
    cJSON_AddNumberToObject(o, "base_force_rel", lv->err[SX_COMPARE_Q_BASE_FORCE].rel);
    cJSON_AddNumberToObject(o, "base_moment_rel", lv->err[SX_COMPARE_Q_BASE_MOMENT].rel);
    cJSON_AddStringToObject(line, "verdict", study->pass ? "pass" : "fail");
    sx_compare_study_destroy(study);
}

/* Evaluate case `index` into one JSON line (newline-terminated, malloc'd). NULL when
 * the run was interrupted: an interrupted case is not a result. */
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
    double t0 = now_seconds();
    sx_case c;
    if (sx_sweep_case(s, index, &c, err, sizeof err) != SX_OK) {
        cJSON_AddStringToObject(line, "status", "error");
        cJSON_AddStringToObject(line, "error", err);
    } else {
        analytic_figures(&c, line, err, sizeof err);
        const cJSON *ok = cJSON_GetObjectItem(line, "status");
        if (s->run_ode && cJSON_IsString(ok) && strcmp(ok->valuestring, "ok") == 0) {
            ode_figures(s, &c, line, err, sizeof err);
        }
    }
    cJSON_AddNumberToObject(line, "wall_time_s", now_seconds() - t0);
    char *text = NULL;
    const cJSON *status = cJSON_GetObjectItem(line, "status");
    if (!cJSON_IsString(status) || strcmp(status->valuestring, "interrupted") != 0) {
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

/* One write(2) per line on an O_APPEND descriptor: lines never interleave. */
static int append_line(int fd, const char *text)
{
    size_t n = strlen(text);
    ssize_t w = write(fd, text, n);
    return w == (ssize_t)n ? 0 : -1;
}

static void progress_line(long done, long total, double started)
{
    double elapsed = now_seconds() - started;
    double rate = elapsed > 0 ? (double)done / elapsed : 0.0;
    double eta = rate > 0 ? (double)(total - done) / rate : 0.0;
    fprintf(stderr, "\rsweep: %ld/%ld cases, %.1f/s, ETA %.0f s   ", done, total, rate, eta);
    fflush(stderr);
}

/* Run the listed cases, appending to fd. With `next` (shared by the worker processes)
 * each worker takes the next case not yet taken, so that the work balances itself;
 * without it the cases are run in order. Returns 0, 1 on a write error, 130 when
 * interrupted. */
static int run_list(const sx_sweep *s, const long *cases, long count, long *next, int fd,
                    int progress, long done_before, long total_shard)
{
    double started = now_seconds();
    long done = done_before;
    for (long taken = 0;; taken++) {
        long i = next != NULL ? __atomic_fetch_add(next, 1, __ATOMIC_RELAXED) : taken;
        if (i >= count) {
            return 0;
        }
        if (sx_interrupted()) {
            return 130;
        }
        char *text = case_line(s, cases[i]);
        if (text == NULL) {
            return sx_interrupted() ? 130 : 1;
        }
        int bad = append_line(fd, text);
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

sx_status sx_sweep_run(const sx_sweep *s, const sx_sweep_options *opt, const char *dir,
                       long *done_out, long *total_shard_out, char *err, size_t errlen)
{
    *done_out = 0;
    *total_shard_out = 0;
    sx_status st = sx_mkdir_p(dir, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/results.jsonl", dir);
    /* What is there already: a killed sweep may have left a torn last line. */
    unsigned char *seen = calloc((size_t)s->total, 1);
    if (seen == NULL) {
        snprintf(err, errlen, "out of memory for %ld cases", s->total);
        return SX_ERR_NOMEM;
    }
    long present = 0;
    st = sx_sweep_scan_results(path, s->id, s->total, seen, &present, err, errlen);
    if (st != SX_OK) {
        free(seen);
        return st;
    }
    /* this shard's pending cases, in index order */
    long *cases = malloc(sizeof *cases * (size_t)(s->total / opt->shards + 1));
    long pending = 0, shard_total = 0, shard_done = 0;
    for (long i = opt->shard - 1; cases != NULL && i < s->total; i += opt->shards) {
        shard_total++;
        if (seen[i]) {
            shard_done++;
        } else {
            cases[pending++] = i;
        }
    }
    free(seen);
    if (cases == NULL) {
        snprintf(err, errlen, "out of memory for %ld cases", s->total);
        return SX_ERR_NOMEM;
    }
    *total_shard_out = shard_total;
    int fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open for appending: %s", path, strerror(errno));
        free(cases);
        return SX_ERR_IO;
    }
    int progress = opt->progress && isatty(2);
    int code = 0;
    int jobs = opt->jobs < 1 ? 1 : opt->jobs;
    if (jobs > pending) {
        jobs = pending > 0 ? (int)pending : 1;
    }
    if (jobs == 1) {
        code = run_list(s, cases, pending, NULL, fd, progress, shard_done, shard_total);
    } else {
        pid_t pids[256];
        if (jobs > 256) {
            jobs = 256;
        }
        fflush(NULL);
        /* the index of the next pending case, shared by the workers */
        long *next = mmap(NULL, sizeof *next, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                          -1, 0);
        if (next == MAP_FAILED) {
            snprintf(err, errlen, "mmap failed: %s", strerror(errno));
            close(fd);
            free(cases);
            return SX_ERR_NOMEM;
        }
        *next = 0;
        int started_jobs = 0;
        for (int w = 0; w < jobs; w++) {
            pid_t pid = fork();
            if (pid == 0) {
                _exit(run_list(s, cases, pending, next, fd, 0, 0, 0));
            }
            if (pid < 0) {
                code = 1;
                snprintf(err, errlen, "fork failed: %s", strerror(errno));
                break;
            }
            pids[started_jobs++] = pid;
        }
        double t0 = now_seconds();
        long lines_before = count_lines(path);
        int running = started_jobs;
        int forwarded = 0;
        while (running > 0) {
            int wstatus = 0;
            /* without a progress line, block until a worker ends (a signal interrupts
             * the wait: no SA_RESTART); with one, poll every 50 ms */
            pid_t pid = waitpid(-1, &wstatus, progress ? WNOHANG : 0);
            if (pid > 0) {
                running--;
                int rc = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 1;
                if (rc != 0 && code == 0) {
                    code = rc;
                }
                continue;
            }
            if (pid < 0 && errno == ECHILD) {
                break;
            }
            if (sx_interrupted() && !forwarded) {
                for (int w = 0; w < started_jobs; w++) {
                    kill(pids[w], SIGTERM);
                }
                forwarded = 1;
            }
            if (progress && pid == 0) {
                long now_done = shard_done + count_lines(path) - lines_before;
                double elapsed = now_seconds() - t0;
                double rate = elapsed > 0 ? (double)(now_done - shard_done) / elapsed : 0.0;
                fprintf(stderr, "\rsweep: %ld/%ld cases, %.1f/s, ETA %.0f s   ", now_done,
                        shard_total, rate, rate > 0 ? (double)(shard_total - now_done) / rate : 0.0);
                fflush(stderr);
            }
            if (progress) {
                struct timespec pause = {0, 50000000};
                nanosleep(&pause, NULL);
            }
        }
        if (sx_interrupted()) {
            code = 130;
        }
        munmap(next, sizeof *next);
    }
    if (progress) {
        fputc('\n', stderr);
    }
    if (close(fd) != 0 && code == 0) {
        code = 1;
    }
    free(cases);
    /* what this shard has now */
    seen = calloc((size_t)s->total, 1);
    if (seen != NULL) {
        char err2[SX_ERRLEN];
        if (sx_sweep_scan_results(path, s->id, s->total, seen, &present, err2, sizeof err2) ==
            SX_OK) {
            for (long i = opt->shard - 1; i < s->total; i += opt->shards) {
                *done_out += seen[i];
            }
        }
        free(seen);
    }
    if (code == 130) {
        snprintf(err, errlen, "interrupted: %ld of %ld cases of this shard done; run again to "
                 "resume", *done_out, shard_total);
        return SX_ERR_INTERRUPTED;
    }
    if (code != 0) {
        snprintf(err, errlen, "%s: a worker failed writing results", path);
        return SX_ERR_IO;
    }
    return SX_OK;
}
