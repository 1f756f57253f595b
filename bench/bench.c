/* bench.c -- scissor-xval benchmarks (not a test): medians over repetitions of the
 * analytic solve with and without output, its cost per sample against N with the fitted
 * growth exponent, and whatever other modules are built in. Writes DIR/bench.csv and
 * DIR/bench.md and records the machine.
 *
 *   sx-bench [-o DIR] [-r REPETITIONS] [--data DATA_DIR] [--only LIST]
 *
 * Sections (--only): analytic, scaling, ode, engines, commands, compare, clearance, sweep,
 * linkage (the general IC solver beside the closed form).
 * Writes bench.csv (one row per benchmark), scaling.csv (cost per sample against N per
 * model), machine.csv (commit, date, cores, CPU, kernel, compiler, repetitions,
 * sections), bench.md (the table, the machine, the fitted exponents) and scaling.png /
 * .svg (a log-log plot, when gnuplot is installed). scripts/bench-report turns the CSVs
 * into docs/benchmarks.md.
 */
#define _DEFAULT_SOURCE /* wait4 */
#include "analytic.h"
#include "clearance.h"
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "mujocosim.h"
#include "odesim.h"
#include "simbodysim.h"
#include "sweep.h"
#include "sx_build_info.h" /* SX_GIT_DESCRIBE */

#include <cjson/cJSON.h>

#include <getopt.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

typedef struct row {
    char name[96];
    int units;
    double median_s, min_s;
    double per_sample_us;
    long samples;
    int reps;
    char note[160];
} row;

static row rows[128];
static int row_count = 0;

static void add_row(const char *name, int units, double *times, int reps, long samples,
                    const char *note)
{
    row *r = &rows[row_count++];
    snprintf(r->name, sizeof r->name, "%s", name);
    r->units = units;
    double lo = times[0];
    for (int i = 1; i < reps; i++) {
        lo = fmin(lo, times[i]);
    }
    r->min_s = lo;
    r->median_s = median(times, reps);
    r->samples = samples;
    r->reps = reps;
    r->per_sample_us = samples > 0 ? 1e6 * r->median_s / (double)samples : 0.0;
    snprintf(r->note, sizeof r->note, "%s", note ? note : "");
    fprintf(stderr, "bench: %-34s N=%-3d median %10.4f ms  (min %.4f ms, %ld samples)\n", name,
            units, 1e3 * r->median_s, 1e3 * r->min_s, samples);
}

/* One analytic run; returns its wall time, writes the files when dir != NULL. */
static double analytic_once(const sx_case *c, const sx_topology *topo, const char *dir,
                            long *samples)
{
    char err[SX_ERRLEN];
    sx_result *r = sx_result_create(topo);
    sx_analytic_options opt = sx_analytic_default_options(c);
    sx_analytic_stats stats;
    double t0 = sx_wall_seconds();
    sx_status st = sx_analytic_run(c, topo, &opt, r, &stats, err, sizeof err);
    if (st == SX_OK && dir != NULL) {
        st = sx_result_write(r, topo, dir, err, sizeof err);
    }
    double dt = sx_wall_seconds() - t0;
    if (st != SX_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    *samples = (long)r->rows;
    sx_result_destroy(r);
    return dt;
}

/* `reps` ODE runs of case c into times[]; returns the steps of one run. */
static long ode_runs(const sx_case *c, const sx_odesim_options *oo, int reps, double *times)
{
    char err[SX_ERRLEN];
    sx_topology *topo = sx_topology_create(c->units);
    long steps = 0;
    for (int i = 0; i < reps; i++) {
        sx_result *res = sx_result_create(topo);
        sx_odesim_stats os;
        double t0 = sx_wall_seconds();
        if (sx_odesim_run(c, topo, oo, res, &os, err, sizeof err) != SX_OK) {
            fprintf(stderr, "bench: %s\n", err);
            exit(1);
        }
        times[i] = sx_wall_seconds() - t0;
        steps = os.run.steps;
        sx_result_destroy(res);
    }
    sx_topology_destroy(topo);
    return steps;
}

/* Least-squares slope of log(y) on log(x). */
/* One whole run of an engine; returns its steps (exits on failure). */
typedef long (*engine_run_fn)(const sx_case *c, const sx_topology *topo, int variant);

static long run_ode_variant(const sx_case *c, const sx_topology *topo, int variant)
{
    (void)variant;
    char err[SX_ERRLEN];
    sx_odesim_options oo = sx_odesim_default_options();
    oo.dt = 2.5e-4;
    sx_result *res = sx_result_create(topo);
    sx_odesim_stats st;
    if (sx_odesim_run(c, topo, &oo, res, &st, err, sizeof err) != SX_OK) {
        fprintf(stderr, "bench: ode: %s\n", err);
        exit(1);
    }
    sx_result_destroy(res);
    return st.run.steps;
}

static long run_mujoco_variant(const sx_case *c, const sx_topology *topo, int variant)
{
    char err[SX_ERRLEN];
    sx_mujoco_options mo = sx_mujoco_default_options();
    mo.dt = 2.5e-4;
    mo.integrator = variant == 0 ? SX_MUJOCO_RK4 : SX_MUJOCO_EULER;
    sx_result *res = sx_result_create(topo);
    sx_mujoco_stats st;
    if (sx_mujoco_run(c, topo, &mo, res, &st, err, sizeof err) != SX_OK) {
        fprintf(stderr, "bench: mujoco: %s\n", err);
        exit(1);
    }
    sx_result_destroy(res);
    return st.run.steps;
}

static long run_simbody_variant(const sx_case *c, const sx_topology *topo, int variant)
{
    char err[SX_ERRLEN];
    sx_simbody_options so = sx_simbody_default_options();
    so.integrator = variant == 0 ? SX_SIMBODY_RKM : SX_SIMBODY_CPODES;
    sx_result *res = sx_result_create(topo);
    sx_simbody_stats st;
    if (sx_simbody_run(c, topo, &so, res, &st, err, sizeof err) != SX_OK) {
        fprintf(stderr, "bench: simbody: %s\n", err);
        exit(1);
    }
    sx_result_destroy(res);
    return st.run.steps;
}

/* The engines' rows: the same case, round robin over the engines (REPS rounds), so a
 * shared machine's load falls on all of them alike. */
static void engine_rows(const sx_case *c)
{
    enum { ENGINES = 5, REPS = 5 };
    static const struct {
        const char *name;
        engine_run_fn run;
        int variant;
    } engines[ENGINES] = {
        {"engines: ode world, dt 2.5e-4", run_ode_variant, 0},
        {"engines: mujoco tuned rk4, dt 2.5e-4", run_mujoco_variant, 0},
        {"engines: mujoco tuned euler, dt 2.5e-4", run_mujoco_variant, 1},
        {"engines: simbody rkm, accuracy 1e-10", run_simbody_variant, 0},
        {"engines: simbody cpodes, accuracy 1e-10", run_simbody_variant, 1},
    };
    double times[ENGINES][REPS];
    long steps[ENGINES] = {0};
    sx_topology *topo = sx_topology_create(c->units);
    for (int i = 0; i < REPS; i++) {
        for (int e = 0; e < ENGINES; e++) {
            double t0 = sx_wall_seconds();
            steps[e] = engines[e].run(c, topo, engines[e].variant);
            times[e][i] = sx_wall_seconds() - t0;
        }
    }
    sx_topology_destroy(topo);
    for (int e = 0; e < ENGINES; e++) {
        char note[96];
        snprintf(note, sizeof note, "%ld steps: us/sample column is us per engine step", steps[e]);
        add_row(engines[e].name, c->units, times[e], REPS, steps[e], note);
    }
}

static double fit_exponent(const double *x, const double *y, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double lx = log(x[i]), ly = log(y[i]);
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* The machine and build a run of sx-bench measured on: machine.csv and bench.md's
 * header (scripts/bench-report stamps docs/benchmarks.md with it). */
typedef struct machine_info {
    char commit[64];  /* git describe --always --dirty at build time */
    char date[32];    /* UTC, when the run started */
    long cores;       /* online processors (nproc) */
    char cpu[256];    /* /proc/cpuinfo's first model name */
    char kernel[160]; /* uname -sr */
    char compiler[96];
    char load_start[64], load_end[64]; /* /proc/loadavg's 1, 5, 15 min averages */
} machine_info;

/* /proc/loadavg's three load averages into buf ("unknown" without it). */
static void load_read(char *buf, size_t size)
{
    snprintf(buf, size, "unknown");
    FILE *f = fopen("/proc/loadavg", "r");
    double l1, l5, l15;
    if (f != NULL && fscanf(f, "%lf %lf %lf", &l1, &l5, &l15) == 3) {
        snprintf(buf, size, "%.2f %.2f %.2f", l1, l5, l15);
    }
    if (f != NULL) {
        fclose(f);
    }
}

static void machine_read(machine_info *m)
{
    snprintf(m->commit, sizeof m->commit, "%s", SX_GIT_DESCRIBE);
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(m->date, sizeof m->date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    m->cores = sysconf(_SC_NPROCESSORS_ONLN);
    struct utsname u;
    uname(&u);
    snprintf(m->kernel, sizeof m->kernel, "%s %s", u.sysname, u.release);
    snprintf(m->compiler, sizeof m->compiler, "%s", __VERSION__);
    load_read(m->load_start, sizeof m->load_start);
    snprintf(m->load_end, sizeof m->load_end, "unknown");
    snprintf(m->cpu, sizeof m->cpu, "unknown");
    FILE *ci = fopen("/proc/cpuinfo", "r");
    if (ci != NULL) {
        char line[512];
        while (fgets(line, sizeof line, ci)) {
            if (strncmp(line, "model name", 10) == 0) {
                char *colon = strchr(line, ':');
                if (colon) {
                    snprintf(m->cpu, sizeof m->cpu, "%s", colon + 2);
                    m->cpu[strcspn(m->cpu, "\n")] = '\0';
                }
                break;
            }
        }
        fclose(ci);
    }
}

/* machine.csv: key,value rows (values quoted, '"' doubled). */
static void machine_csv(FILE *f, const machine_info *m, int reps, const char *only)
{
    const char *const keys[] = {"commit",     "date",     "cores",       "cpu",
                                "kernel",     "compiler", "load_start",  "load_end",
                                "repetitions", "sections"};
    char cores[24], rep[24];
    snprintf(cores, sizeof cores, "%ld", m->cores);
    snprintf(rep, sizeof rep, "%d", reps);
    const char *const values[] = {m->commit,     m->date,       cores,       m->cpu,
                                  m->kernel,     m->compiler,   m->load_start, m->load_end,
                                  rep,           only != NULL ? only : "all"};
    fputs("key,value\n", f);
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        fprintf(f, "%s,\"", keys[k]);
        for (const char *p = values[k]; *p; p++) {
            if (*p == '"') {
                fputc('"', f);
            }
            fputc(*p, f);
        }
        fputs("\"\n", f);
    }
}

/* Is section `name` selected by the comma-separated list `only` (NULL: all)? */
static int selected(const char *only, const char *name)
{
    if (only == NULL) {
        return 1;
    }
    size_t n = strlen(name);
    for (const char *p = only; *p;) {
        size_t len = strcspn(p, ",");
        if (len == n && strncmp(p, name, n) == 0) {
            return 1;
        }
        p += len + (p[len] == ',');
    }
    return 0;
}

/* Cost per sample against N for the scaling plot. */
typedef struct scaling_point {
    const char *model;
    int units;
    double per_sample_us;
} scaling_point;

static scaling_point scaling[32];
static int scaling_count = 0;

static void add_scaling(const char *model)
{
    const row *r = &rows[row_count - 1];
    scaling[scaling_count++] = (scaling_point){model, r->units, r->per_sample_us};
}

/* Run a command (argv[0] a path) and return its wall time, or -1 on failure. */
static double run_command(char *const argv[])
{
    double t0 = sx_wall_seconds();
    pid_t pid = fork();
    if (pid < 0) {
        return -1.0;
    }
    if (pid == 0) {
        if (freopen("/dev/null", "w", stdout) == NULL) { /* the command's report */
            _exit(127);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return -1.0;
    }
    return sx_wall_seconds() - t0;
}

/* Run a command like run_command; *rss_kb gets its peak resident set (wait4). */
static double run_command_rss(char *const argv[], long *rss_kb)
{
    double t0 = sx_wall_seconds();
    pid_t pid = fork();
    if (pid < 0) {
        return -1.0;
    }
    if (pid == 0) {
        if (freopen("/dev/null", "w", stdout) == NULL) {
            _exit(127);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return -1.0;
    }
    *rss_kb = ru.ru_maxrss;
    return sx_wall_seconds() - t0;
}

/* The case file src with `units` units (and a sample interval of 0.01 s, so that the
 * case file's limit on kept samples holds up to 4096 units) written to dst. */
static int write_units_case(const char *src, int units, const char *dst)
{
    FILE *in = fopen(src, "r"), *out = in != NULL ? fopen(dst, "w") : NULL;
    if (out == NULL) {
        if (in != NULL) {
            fclose(in);
        }
        return -1;
    }
    char line[1024];
    while (fgets(line, sizeof line, in) != NULL) {
        if (strncmp(line, "units", 5) == 0) {
            fprintf(out, "units = %d\n", units);
        } else if (strncmp(line, "sample_interval", 15) == 0) {
            fputs("sample_interval = 0.01\n", out);
        } else {
            fputs(line, out);
        }
    }
    fclose(in);
    return fclose(out) == 0 ? 0 : -1;
}

/* The log-log plot of cost per sample against N (gnuplot; skipped without it). */
static void scaling_plot(const char *outdir)
{
    if (scaling_count == 0) {
        return;
    }
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        fprintf(stderr, "bench: gnuplot not found, no scaling plot\n");
        return;
    }
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot", outdir);
    FILE *gp = popen(cmd, "w");
    if (gp == NULL) {
        return;
    }
    static const char *const terms[2][2] = {{"pngcairo size 800,560", "scaling.png"},
                                            {"svg size 800,560", "scaling.svg"}};
    for (int t = 0; t < 2; t++) {
        fprintf(gp,
                "set terminal %s\nset output '%s'\nset datafile separator ','\n"
                "set logscale xy\nset xlabel 'units N'\nset ylabel 'microseconds per sample "
                "(analytic) / per step (ODE)'\nset grid\nset key top left\n"
                "set title 'scissor-xval: cost against the number of units'\n"
                "plot 'scaling.csv' using 2:(strcol(1) eq 'analytic' ? $3 : 1/0) "
                "with linespoints title 'analytic (per sample)', "
                "'' using 2:(strcol(1) eq 'ode' ? $3 : 1/0) with linespoints "
                "title 'ODE dWorldStep run (per step)'\n",
                terms[t][0], terms[t][1]);
    }
    if (pclose(gp) != 0) {
        fprintf(stderr, "bench: gnuplot failed, no scaling plot\n");
    }
}

/* What every section reads, and the figures the summary lines of bench.md report. */
typedef struct bench_ctx {
    const char *outdir, *data, *only;
    int reps;
    char path[1024];  /* the paper case */
    char tmpdir[512]; /* outdir/scratch: the commands' outputs */
    sx_case c;        /* the paper case (~132 KiB: the context is static) */
    double *times;    /* max(reps, 8) slots */
    double exponent, ode_exponent, sweep_speedup;
    double command_ms[4]; /* analytic, analytic new dir, --no-write, ode --dt 1e-4 */
} bench_ctx;

static const char *const bench_sections[] = {"analytic",  "commands", "scaling", "compare", "ode",
                                             "clearance", "engines",  "sweep",   "linkage"};

static void bench_usage(void)
{
    puts("usage: sx-bench [-o DIR] [-r REPETITIONS] [--data DATA_DIR] [--only LIST]\n"
         "\n"
         "Time scissor-xval (medians and minima over repetitions) and write DIR/bench.csv,\n"
         "DIR/scaling.csv, DIR/machine.csv, DIR/bench.md and DIR/scaling.png/.svg (default\n"
         "DIR out/bench). scripts/bench-report makes docs/benchmarks.md from them.\n"
         "\n"
         "  -r, --repetitions R  repetitions of the short benchmarks (default 21)\n"
         "  --only LIST          comma-separated sections: analytic, scaling, ode,\n"
         "                       engines, commands, compare, clearance, sweep, linkage\n"
         "                       (default all)\n"
         "  --data DIR           the data folder (default the source tree's)");
}

/* Every name of the comma-separated list `only` is a section: 1, or 0 with a message. */
static int sections_known(const char *only)
{
    for (const char *p = only; *p;) {
        size_t len = strcspn(p, ",");
        int known = 0;
        for (size_t k = 0; k < sizeof bench_sections / sizeof bench_sections[0]; k++) {
            known |= strlen(bench_sections[k]) == len && strncmp(p, bench_sections[k], len) == 0;
        }
        if (!known) {
            fprintf(stderr,
                    "sx-bench: --only: unknown section '%.*s' (expected analytic, "
                    "scaling, ode, engines, commands, compare, clearance, sweep or linkage)\n",
                    (int)len, p);
            return 0;
        }
        p += len + (p[len] == ',');
    }
    return 1;
}

/* The options into b: -1 to go on, else the exit code (0 after --help). */
static int bench_options(int argc, char **argv, bench_ctx *b)
{
    static const struct option longopts[] = {{"output", required_argument, NULL, 'o'},
                                             {"repetitions", required_argument, NULL, 'r'},
                                             {"data", required_argument, NULL, 'd'},
                                             {"only", required_argument, NULL, 's'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "o:r:d:h", longopts, NULL)) != -1) {
        switch (ch) {
        case 'o': b->outdir = optarg; break;
        case 'r': b->reps = atoi(optarg); break;
        case 'd': b->data = optarg; break;
        case 's': b->only = optarg; break;
        case 'h': bench_usage(); return 0;
        default: return 2;
        }
    }
    if (b->reps < 1 || b->reps > 1000) {
        fprintf(stderr, "sx-bench: -r: expected 1..1000\n");
        return 2;
    }
    return b->only != NULL && !sections_known(b->only) ? 2 : -1;
}

/* 1. the paper case, analytic, without and with output; the paper-smooth case */
static int bench_analytic(bench_ctx *b)
{
    char err[SX_ERRLEN];
    long samples = 0;
    double *times = b->times;
    const int reps = b->reps;
    sx_topology *topo = sx_topology_create(b->c.units);
    analytic_once(&b->c, topo, NULL, &samples); /* warm-up */
    for (int i = 0; i < reps; i++) {
        times[i] = analytic_once(&b->c, topo, NULL, &samples);
    }
    add_row("analytic paper case, no output", b->c.units, times, reps, samples,
            "kinematics and forces of every sample computed");
    for (int i = 0; i < reps; i++) {
        times[i] = analytic_once(&b->c, topo, b->tmpdir, &samples);
    }
    add_row("analytic paper case, three CSVs", b->c.units, times, reps, samples,
            "trajectory, hinges, forces written (summary.json, ~3 kB, is the CLI's)");
    /* the same chain deployed along a cycloid in the same time (motion mode, inverse
     * dynamics): target at most 1.5 x the paper case, both without output */
    const double paper_s = rows[row_count - 2].median_s;
    static sx_case smooth; /* static: a case holds its force table (~128 KiB) */
    char smooth_path[1100];
    snprintf(smooth_path, sizeof smooth_path, "%s/cases/paper-smooth.ini", b->data);
    if (sx_case_read(smooth_path, &smooth, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        sx_topology_destroy(topo);
        return 2;
    }
    analytic_once(&smooth, topo, NULL, &samples); /* warm-up */
    for (int i = 0; i < reps; i++) {
        times[i] = analytic_once(&smooth, topo, NULL, &samples);
    }
    char note[160];
    snprintf(note, sizeof note, "cycloidal motion, inverse dynamics: %.2f x the paper case "
             "(target <= 1.5: %s)", median(times, reps) / paper_s,
             median(times, reps) <= 1.5 * paper_s ? "met" : "NOT met");
    add_row("analytic paper-smooth case, no output", smooth.units, times, reps, samples, note);
    sx_topology_destroy(topo);
    return 0;
}

/* 2. scaling with N: cost per sample, the same 2001 samples for every N >= 4
 * (t_end = 2 s, before any of them reaches theta_stop) */
static int bench_scaling(bench_ctx *b)
{
    static const int ns[] = {1, 2, 4, 8, 16, 32, 64};
    double xs[7], ys[7];
    int fit_n = 0;
    long samples = 0;
    for (int k = 0; k < 7; k++) {
        sx_case cn = b->c;
        cn.units = ns[k];
        cn.t_end = 2.0;
        sx_topology *topo = sx_topology_create(cn.units);
        analytic_once(&cn, topo, NULL, &samples);
        int r = b->reps > 7 ? 7 : b->reps;
        for (int i = 0; i < r; i++) {
            b->times[i] = analytic_once(&cn, topo, NULL, &samples);
        }
        add_row("analytic scaling, t_end 2 s, no output", cn.units, b->times, r, samples,
                "per sample: median / samples");
        add_scaling("analytic");
        if (ns[k] >= 4) {
            xs[fit_n] = ns[k];
            ys[fit_n] = rows[row_count - 1].per_sample_us;
            fit_n++;
        }
        sx_topology_destroy(topo);
    }
    b->exponent = fit_exponent(xs, ys, fit_n);
    fprintf(stderr, "bench: analytic cost per sample ~ N^%.3f (fit over N = 4..64)\n",
            b->exponent);
    return 0;
}

/* 3. ODE: whole runs of the paper case per dt (cost per step), then its cost per step
 * against N (2000 steps of dt = 1e-4) */
static int bench_ode(bench_ctx *b)
{
    static const double dts[] = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 1e-4, 6.25e-5, 3.125e-5};
    for (size_t k = 0; k < sizeof dts / sizeof dts[0]; k++) {
        sx_odesim_options oo = sx_odesim_default_options();
        oo.dt = dts[k];
        int r = dts[k] < 1e-4 ? 3 : 5;
        long steps = ode_runs(&b->c, &oo, r, b->times);
        char name[64], note[96];
        snprintf(name, sizeof name, "ode paper case, dt %g", dts[k]);
        snprintf(note, sizeof note, "%ld steps: us/sample column is us per ODE step", steps);
        add_row(name, b->c.units, b->times, r, steps, note);
    }
    static const int ode_ns[] = {1, 2, 4, 8, 16, 32};
    double oxs[6], oys[6];
    for (int k = 0; k < 6; k++) {
        sx_case cn = b->c;
        cn.units = ode_ns[k];
        cn.t_end = 0.2;
        sx_odesim_options oo = sx_odesim_default_options();
        long steps = ode_runs(&cn, &oo, 3, b->times);
        add_row("ode scaling, dt 1e-4, t_end 0.2 s", cn.units, b->times, 3, steps,
                "us/sample column is us per ODE step");
        add_scaling("ode");
        oxs[k] = ode_ns[k];
        oys[k] = rows[row_count - 1].per_sample_us;
    }
    b->ode_exponent = fit_exponent(oxs + 2, oys + 2, 4);
    fprintf(stderr, "bench: ODE cost per step ~ N^%.3f (fit over N = 4..32)\n", b->ode_exponent);
    return 0;
}

/* 3a. the engines side by side in the same run, paper case: cost per step and per run
 * (ODE and MuJoCo at dt 2.5e-4, MuJoCo tuned RK4 and Euler; Simbody RK-Merson and CPodes
 * at accuracy 1e-10, adaptive) */
static int bench_engines(bench_ctx *b)
{
    engine_rows(&b->c);
    return 0;
}

#ifdef SX_CLI_PATH
/* 3b. whole commands as a user runs them (a process each: start-up, case file, solve,
 * CSVs, summary.json with its clearance block), round robin so that the load of the
 * machine weighs on all alike; the targets: analytic with all files <= 30 ms median,
 * >= 10x faster than ode --dt 1e-4 */
static int bench_commands(bench_ctx *b)
{
    enum { CMDS = 4, MAX_REPS = 7 };
    char out_a[700], out_f[700], out_o[700];
    snprintf(out_a, sizeof out_a, "%s/analytic", b->tmpdir);
    snprintf(out_f, sizeof out_f, "%s/analytic-fresh", b->tmpdir);
    snprintf(out_o, sizeof out_o, "%s/ode", b->tmpdir);
    char *argv_a[] = {SX_CLI_PATH, "analytic", b->path, "-o", out_a, "-q", NULL};
    char *argv_f[] = {SX_CLI_PATH, "analytic", b->path, "-o", out_f, "-q", NULL};
    char *argv_n[] = {SX_CLI_PATH, "analytic", b->path, "--no-write", "-q", NULL};
    char *argv_o[] = {SX_CLI_PATH, "ode", b->path, "--dt", "1e-4", "-o", out_o, NULL};
    char *const *cmds[CMDS] = {argv_a, argv_f, argv_n, argv_o};
    static const char *const names[CMDS] = {
        "analytic command, all files", "analytic command, all files, new dir",
        "analytic command, --no-write", "ode command, --dt 1e-4, all files"};
    const int r = b->reps < MAX_REPS ? b->reps : MAX_REPS;
    double ctimes[CMDS][MAX_REPS];
    for (int k = 0; k < CMDS; k++) {
        run_command(cmds[k]); /* warm-up: page cache, output directory */
    }
    for (int i = 0; i < r; i++) {
        for (int k = 0; k < CMDS; k++) {
            if (k == 1) { /* a directory that does not exist yet (removed untimed) */
                for (int f = 0; f < SX_RESULT_FILES + 1; f++) {
                    char file[800];
                    snprintf(file, sizeof file, "%s/%s", out_f,
                             f < SX_RESULT_FILES ? sx_result_file_names[f] : "summary.json");
                    unlink(file);
                }
                rmdir(out_f);
            }
            ctimes[k][i] = run_command(cmds[k]);
            if (ctimes[k][i] < 0.0) {
                fprintf(stderr, "bench: '%s %s %s' failed\n", SX_CLI_PATH, cmds[k][1], b->path);
                return 1;
            }
        }
    }
    for (int k = 0; k < CMDS; k++) {
        double sorted[MAX_REPS];
        memcpy(sorted, ctimes[k], (size_t)r * sizeof *sorted);
        b->command_ms[k] = 1e3 * median(sorted, r);
    }
    const double *ms = b->command_ms;
    for (int k = 0; k < CMDS; k++) {
        char note[160];
        if (k == 2) {
            snprintf(note, sizeof note, "whole command, a process each run");
        } else if (k < 2) {
            snprintf(note, sizeof note,
                     "whole command; target <= 30 ms median: %s; ode --dt 1e-4 / this = "
                     "%.1fx (target >= 10x)",
                     ms[k] <= 30.0 ? "met" : "NOT met", ms[3] / ms[k]);
        } else {
            snprintf(note, sizeof note, "whole command; %.1fx the analytic command's median",
                     ms[3] / ms[0]);
        }
        add_row(names[k], b->c.units, ctimes[k], r, 0, note);
    }
    return 0;
}

/* 4. the whole compare run as a user runs it (analytic, every engine's ladder, audit,
 * probe, plots), a separate process each time; its last study stays in
 * scratch/compare (work-precision.csv: scripts/bench-report's work-precision table) */
static int bench_compare(bench_ctx *b)
{
    char outarg[700];
    snprintf(outarg, sizeof outarg, "%s/compare", b->tmpdir);
    char *argv_compare[] = {SX_CLI_PATH, "compare", b->path, "-o", outarg, "-q", "--fresh", NULL};
    int r = 3;
    for (int i = 0; i < r; i++) {
        b->times[i] = run_command(argv_compare);
        if (b->times[i] < 0.0) {
            fprintf(stderr, "bench: '%s compare %s -o %s -q --fresh' failed\n", SX_CLI_PATH,
                    b->path, outarg);
            return 1;
        }
    }
    add_row("compare paper case (scissor-xval compare)", b->c.units, b->times, r, 7,
            "whole command, every engine's default ladder, 2 jobs; samples column: ODE runs");
    return 0;
}
#endif

/* 5a. the clearance sweep: 1000 angles, every pair of solids that share no joint (broad
 * phase, then libccd on the pairs kept), for 4 to 4096 units */
static int bench_clearance_sweeps(bench_ctx *b)
{
    static const int chain[] = {4, 64, 1024, 4096};
    char err[SX_ERRLEN];
    for (size_t u = 0; u < sizeof chain / sizeof chain[0]; u++) {
        sx_case cu = b->c;
        cu.units = chain[u];
        cu.sample_interval = chain[u] > 64 ? 0.01 : b->c.sample_interval;
        sx_clearance_model *m = NULL;
        if (sx_clearance_create(&cu, &m, err, sizeof err) != SX_OK) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
        const size_t angles = SX_CLEARANCE_DEFAULT_SAMPLES;
        sx_clearance_sample *sweep_rows = calloc(angles, sizeof *sweep_rows);
        int r = b->reps > 11 ? 11 : b->reps;
        r = chain[u] >= 1024 ? (r > 3 ? 3 : r) : r;
        for (int i = 0; i < r; i++) {
            sx_clearance_range range;
            double t0 = sx_wall_seconds();
            if (sweep_rows == NULL || sx_clearance_sweep(m, angles, sweep_rows, &range) != SX_OK) {
                fprintf(stderr, "bench: clearance sweep failed\n");
                free(sweep_rows);
                sx_clearance_destroy(m);
                return 1;
            }
            b->times[i] = sx_wall_seconds() - t0;
        }
        char note[160];
        snprintf(note, sizeof note,
                 "libccd after the broad phase, %d solids, %d pairs: us/sample column is us "
                 "per angle",
                 sx_clearance_solid_count(m), sx_clearance_pair_count(m));
        add_row("clearance sweep, 1000 angles", cu.units, b->times, r, (long)angles, note);
        free(sweep_rows);
        sx_clearance_destroy(m);
    }
    return 0;
}

/* 5b. the block of summary.json (sparse sweep, the run's minimum) at 64 units; its
 * median in *block_ms */
static int bench_clearance_block(bench_ctx *b, double *block_ms)
{
    char err[SX_ERRLEN];
    sx_case c64 = b->c;
    c64.units = 64;
    sx_topology *t64 = sx_topology_create(c64.units);
    sx_result *r64 = t64 != NULL ? sx_result_create(t64) : NULL;
    sx_analytic_options o64 = sx_analytic_default_options(&c64);
    sx_analytic_stats s64;
    int rc = 0;
    if (r64 == NULL || sx_analytic_run(&c64, t64, &o64, r64, &s64, err, sizeof err) != SX_OK) {
        fprintf(stderr, "bench: analytic at 64 units: %s\n", err);
        rc = 1;
    }
    const int rb = b->reps > 11 ? 11 : b->reps;
    for (int i = 0; rc == 0 && i < rb; i++) {
        cJSON *block = NULL;
        char warn[256];
        double t0 = sx_wall_seconds();
        if (sx_clearance_report(&c64, r64, 0, &block, warn, sizeof warn, err, sizeof err) !=
            SX_OK) {
            fprintf(stderr, "bench: clearance block: %s\n", err);
            rc = 1;
        }
        b->times[i] = sx_wall_seconds() - t0;
        cJSON_Delete(block);
    }
    if (rc == 0) {
        *block_ms = 1e3 * median(b->times, rb);
        add_row("clearance block of summary.json", 64, b->times, rb, (long)r64->rows,
                "sx_clearance_report: sparse sweep of 1000 angles and the run's minimum");
    }
    sx_result_destroy(r64);
    sx_topology_destroy(t64);
    return rc;
}

#ifdef SX_CLI_PATH
/* 5c. the whole analytic command at 64 units with and without the block (round robin;
 * target: the block <= 20 % of it), then the whole clearance command at 64 and 4096
 * units with its peak memory (targets < 1 s and < 30 s, < 1 GB) */
static int bench_clearance_commands(bench_ctx *b, double block_ms)
{
    enum { MAX_CREPS = 7 };
    char err[SX_ERRLEN], case64[700], case4096[700], out64[700], out64n[700], note[160];
    snprintf(case64, sizeof case64, "%s/units-64.ini", b->tmpdir);
    snprintf(case4096, sizeof case4096, "%s/units-4096.ini", b->tmpdir);
    snprintf(out64, sizeof out64, "%s/analytic-64", b->tmpdir);
    snprintf(out64n, sizeof out64n, "%s/analytic-64-no-clearance", b->tmpdir);
    if (sx_mkdir_p(b->tmpdir, err, sizeof err) != SX_OK ||
        write_units_case(b->path, 64, case64) != 0 ||
        write_units_case(b->path, 4096, case4096) != 0) {
        fprintf(stderr, "bench: cannot write the case files in %s\n", b->tmpdir);
        return 1;
    }
    char *argv_w[] = {SX_CLI_PATH, "analytic", case64, "-o", out64, "-q", NULL};
    char *argv_n[] = {SX_CLI_PATH, "analytic", case64, "-o", out64n, "--no-clearance", "-q",
                      NULL};
    const int rc = b->reps < MAX_CREPS ? b->reps : MAX_CREPS;
    double tw[MAX_CREPS], tn[MAX_CREPS];
    run_command(argv_w);
    run_command(argv_n);
    for (int i = 0; i < rc; i++) {
        tw[i] = run_command(argv_w);
        tn[i] = run_command(argv_n);
        if (tw[i] < 0.0 || tn[i] < 0.0) {
            fprintf(stderr, "bench: analytic %s failed\n", case64);
            return 1;
        }
    }
    const double whole_ms = 1e3 * median(tw, rc), bare_ms = 1e3 * median(tn, rc);
    snprintf(note, sizeof note,
             "whole command; the block (%.1f ms) is %.1f %% of it (target <= 20 %%: %s)",
             block_ms, 100.0 * block_ms / whole_ms, block_ms <= 0.2 * whole_ms ? "met" : "NOT met");
    add_row("analytic command, 64 units, all files", 64, tw, rc, 0, note);
    snprintf(note, sizeof note, "whole command; the median with the block minus this one: %.1f ms",
             whole_ms - bare_ms);
    add_row("analytic command, 64 units, --no-clearance", 64, tn, rc, 0, note);
    char *cases[2] = {case64, case4096};
    const int cunits[2] = {64, 4096};
    const double target_s[2] = {1.0, 30.0};
    for (int k = 0; k < 2; k++) {
        char *argv_c[] = {SX_CLI_PATH, "clearance", cases[k], "--no-write", "-q", NULL};
        const int rk = k == 0 ? rc : (rc > 3 ? 3 : rc);
        long rss = 0, peak = 0;
        for (int i = 0; i < rk; i++) {
            b->times[i] = run_command_rss(argv_c, &rss);
            if (b->times[i] < 0.0) {
                fprintf(stderr, "bench: clearance %s failed\n", cases[k]);
                return 1;
            }
            peak = rss > peak ? rss : peak;
        }
        double sorted[MAX_CREPS];
        memcpy(sorted, b->times, (size_t)rk * sizeof *sorted);
        const double med = median(sorted, rk);
        snprintf(note, sizeof note,
                 "whole command, 1000 angles; target < %.0f s: %s; peak RSS %.1f MB (target "
                 "< 1 GB: %s)",
                 target_s[k], med < target_s[k] ? "met" : "NOT met", (double)peak / 1024.0,
                 peak < 1024L * 1024L ? "met" : "NOT met");
        add_row("clearance command, --no-write", cunits[k], b->times, rk, 1000, note);
    }
    return 0;
}
#endif

/* 5. the clearance section: the sweeps, the summary.json block, the whole commands */
static int bench_clearance(bench_ctx *b)
{
    double block_ms = NAN;
    int rc = bench_clearance_sweeps(b);
    if (rc == 0) {
        rc = bench_clearance_block(b, &block_ms);
    }
#ifdef SX_CLI_PATH
    if (rc == 0) {
        rc = bench_clearance_commands(b, block_ms);
    }
#endif
    return rc;
}

/* 6. sweep throughput, 1 and 2 worker processes: the 24 cases of bench/throughput.ini,
 * each the analytic solution and ODE at two steps compared */
static int bench_sweep(bench_ctx *b)
{
    char err[SX_ERRLEN], spec[1024], dir1[600], dir2[700];
    snprintf(spec, sizeof spec, "%s", SX_BENCH_DIR "/throughput.ini");
    sx_sweep *sw = NULL;
    if (sx_sweep_read(spec, &sw, err, sizeof err) != SX_OK) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    double sweep_s[2];
    for (int jobs = 1; jobs <= 2; jobs++) {
        snprintf(dir1, sizeof dir1, "%s/sweep-j%d", b->tmpdir, jobs);
        for (int i = 0; i < 3; i++) {
            snprintf(dir2, sizeof dir2, "%s/results.jsonl", dir1);
            unlink(dir2);
            sx_sweep_options so = {.jobs = jobs, .shard = 1, .shards = 1, .progress = 0};
            sx_sweep_tally tally;
            double t0 = sx_wall_seconds();
            if (sx_sweep_run(sw, &so, dir1, &tally, err, sizeof err) != SX_OK) {
                fprintf(stderr, "bench: %s\n", err);
                sx_sweep_destroy(sw);
                return 1;
            }
            b->times[i] = sx_wall_seconds() - t0;
        }
        char name[64];
        snprintf(name, sizeof name, "sweep bench/throughput.ini, %d job%s", jobs,
                 jobs > 1 ? "s" : "");
        add_row(name, b->c.units, b->times, 3, sw->total, "us/sample column is us per case");
        sweep_s[jobs - 1] = rows[row_count - 1].median_s;
    }
    b->sweep_speedup = sweep_s[0] / sweep_s[1];
    fprintf(stderr, "bench: sweep speed-up 2 jobs / 1 job = %.2f\n", b->sweep_speedup);
    sx_sweep_destroy(sw);
    return 0;
}

/* 5. the general IC solver (linkage/) beside the closed form on the same chains: the
 * library solve (every sample's kinematics and reactions, no output) of the paper case
 * and of 16 and 64 units (t_end 2 s, as the scaling section), and the whole commands on
 * the paper case (a process each, round robin): `linkage CASE` against `analytic CASE`
 * (the default, clearance included) and `analytic CASE --no-clearance`. The target: the
 * linkage command at most 3x the analytic command. */
static double linkage_once(const sx_linkage *L, long *samples, long *evaluations)
{
    char err[SX_ERRLEN];
    sx_linkage_result *r = NULL;
    sx_linkage_stats stats;
    const double t0 = sx_wall_seconds();
    const sx_status st = sx_linkage_solve(L, NULL, &r, &stats, err, sizeof err);
    const double dt = sx_wall_seconds() - t0;
    if (st != SX_OK) {
        fprintf(stderr, "bench: linkage: %s\n", err);
        exit(1);
    }
    *samples = (long)r->rows;
    *evaluations = stats.evaluations;
    sx_linkage_result_destroy(r);
    return dt;
}

static int bench_linkage(bench_ctx *b)
{
    static const int ns[] = {4, 16, 64};
    char err[SX_ERRLEN];
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        static sx_case cn; /* static: a case holds its force table */
        cn = b->c;
        cn.units = ns[k];
        if (ns[k] != b->c.units) {
            cn.t_end = 2.0;
        }
        sx_linkage *L = NULL;
        if (sx_linkage_from_case(&cn, &L, err, sizeof err) != SX_OK) {
            fprintf(stderr, "bench: linkage: %s\n", err);
            return 1;
        }
        sx_topology *topo = sx_topology_create(cn.units);
        const int r = ns[k] >= 64   ? 1
                      : ns[k] >= 16 ? (b->reps < 3 ? b->reps : 3)
                                    : (b->reps < 7 ? b->reps : 7);
        double lt[8], at[8];
        long samples = 0, asamples = 0, evaluations = 0;
        analytic_once(&cn, topo, NULL, &asamples); /* warm-up */
        for (int i = 0; i < r; i++) { /* alternating, so that the load weighs on both */
            lt[i] = linkage_once(L, &samples, &evaluations);
            at[i] = analytic_once(&cn, topo, NULL, &asamples);
        }
        sx_linkage_destroy(L);
        sx_topology_destroy(topo);
        double ls[8], as[8];
        memcpy(ls, lt, sizeof ls);
        memcpy(as, at, sizeof as);
        const double ratio = median(ls, r) / median(as, r);
        char name[96], note[160];
        snprintf(name, sizeof name, "linkage: solve, %s",
                 ns[k] == b->c.units ? "paper case" : "t_end 2 s");
        snprintf(note, sizeof note,
                 "general IC solver, no output: %ld evaluations, %.3g us "
                 "each; %.1fx the closed form's solve",
                 evaluations, 1e6 * median(ls, r) / (double)evaluations, ratio);
        add_row(name, cn.units, lt, r, samples, note);
        snprintf(name, sizeof name, "linkage: analytic solve, %s",
                 ns[k] == b->c.units ? "paper case" : "t_end 2 s");
        add_row(name, cn.units, at, r, asamples, "the closed form on the same chain, no output");
    }
#ifdef SX_CLI_PATH
    enum { CMDS = 3, MAX_REPS = 7 };
    char out_l[700], out_a[700], out_n[700];
    snprintf(out_l, sizeof out_l, "%s/linkage", b->tmpdir);
    snprintf(out_a, sizeof out_a, "%s/linkage-analytic", b->tmpdir);
    snprintf(out_n, sizeof out_n, "%s/linkage-analytic-nc", b->tmpdir);
    char *argv_l[] = {SX_CLI_PATH, "linkage", b->path, "-o", out_l, "-q", NULL};
    char *argv_a[] = {SX_CLI_PATH, "analytic", b->path, "-o", out_a, "-q", NULL};
    char *argv_n[] = {SX_CLI_PATH, "analytic", b->path, "-o", out_n, "-q", "--no-clearance", NULL};
    char *const *cmds[CMDS] = {argv_l, argv_a, argv_n};
    static const char *const names[CMDS] = {"linkage: linkage command, paper case",
                                            "linkage: analytic command, paper case",
                                            "linkage: analytic command, --no-clearance"};
    const int r = b->reps < MAX_REPS ? b->reps : MAX_REPS;
    double ctimes[CMDS][MAX_REPS], med[CMDS];
    for (int k = 0; k < CMDS; k++) {
        run_command(cmds[k]); /* warm-up */
    }
    for (int i = 0; i < r; i++) {
        for (int k = 0; k < CMDS; k++) {
            ctimes[k][i] = run_command(cmds[k]);
            if (ctimes[k][i] < 0.0) {
                fprintf(stderr, "bench: '%s %s %s' failed\n", SX_CLI_PATH, cmds[k][1], b->path);
                return 1;
            }
        }
    }
    for (int k = 0; k < CMDS; k++) {
        double sorted[MAX_REPS];
        memcpy(sorted, ctimes[k], (size_t)r * sizeof *sorted);
        med[k] = median(sorted, r);
    }
    for (int k = 0; k < CMDS; k++) {
        char note[224];
        if (k == 0) {
            /* the load with the verdict: a ratio of wall times moves with it */
            char load[64];
            load_read(load, sizeof load);
            snprintf(note, sizeof note,
                     "analytic's three files and summary.json; %.2fx the analytic command, "
                     "%.2fx with --no-clearance (target <= 3x: %s at load %s)",
                     med[0] / med[1], med[0] / med[2], med[0] <= 3.0 * med[1] ? "met" : "NOT met",
                     load);
        } else {
            snprintf(note, sizeof note, "the closed form, the same files%s",
                     k == 1 ? " and the clearance block" : "");
        }
        add_row(names[k], b->c.units, ctimes[k], r, 0, note);
    }
#endif
    return 0;
}

/* bench.md's lines under the table: the fitted exponents, the command targets, the
 * sweep's speed-up (each where its section ran) */
static void summary_lines(FILE *fm, const bench_ctx *b)
{
    if (isfinite(b->exponent)) {
        fprintf(fm, "Analytic cost per sample grows as N^%.3f (least squares, N = 4..64).\n",
                b->exponent);
    }
    if (isfinite(b->ode_exponent)) {
        fprintf(fm, "ODE cost per step grows as N^%.3f (least squares, N = 4..32).\n",
                b->ode_exponent);
    }
    const double *ms = b->command_ms;
    if (isfinite(ms[0]) && isfinite(ms[3])) {
        fprintf(fm,
                "Whole analytic command %.1f ms median (%.1f ms into a new directory; target "
                "<= 30 ms: %s), %.1fx faster than the whole ode --dt 1e-4 command, %.1f ms "
                "(target >= 10x: %s).\n",
                ms[0], ms[1], ms[0] <= 30.0 ? "met" : "NOT met", ms[3] / ms[0], ms[3],
                ms[3] >= 10.0 * ms[0] ? "met" : "NOT met");
    }
    if (isfinite(b->sweep_speedup)) {
        fprintf(fm, "Sweep speed-up, 2 worker processes over 1: %.2fx.\n", b->sweep_speedup);
    }
    if (scaling_count > 0) {
        fputs("\nPlot: scaling.png / scaling.svg (data scaling.csv).\n", fm);
    }
}

/* The text a memory stream wrote, '\0'-terminated (truncated to the buffer). */
static void stream_close(FILE *f, char *buf, size_t size)
{
    long n = ftell(f);
    fclose(f);
    buf[n >= 0 && (size_t)n < size ? (size_t)n : size - 1] = '\0';
}

/* bench.csv and scaling.csv (one header line each), machine.csv and bench.md, each
 * written to a temporary name and renamed; bench.md also on stdout */
static int write_tables(const bench_ctx *b, machine_info *mi)
{
    load_read(mi->load_end, sizeof mi->load_end);
    static char csv[1 << 16], scsv[1 << 14], mcsv[1 << 12], md[1 << 16];
    FILE *fc = fmemopen(csv, sizeof csv, "w"), *fs = fmemopen(scsv, sizeof scsv, "w");
    FILE *fm = fmemopen(md, sizeof md, "w"), *fi = fmemopen(mcsv, sizeof mcsv, "w");
    if (fc == NULL || fs == NULL || fm == NULL || fi == NULL) {
        fprintf(stderr, "sx-bench: out of memory\n");
        return 1;
    }
    fputs("benchmark,units,median_ms,min_ms,samples,per_sample_us,repetitions,note\n", fc);
    fputs("model,units,per_sample_us\n", fs);
    machine_csv(fi, mi, b->reps, b->only);
    fputs("# scissor-xval benchmarks\n\n", fm);
    fprintf(fm, "Commit %s, %s. Machine: %s, %ld cores, %s, compiler %s; load average %s at "
                "the start, %s at the end.\n\n",
            mi->commit, mi->date, mi->cpu, mi->cores, mi->kernel, mi->compiler, mi->load_start,
            mi->load_end);
    fprintf(fm, "Repetitions: %d for the short benchmarks, fewer for the long ones (median and "
                "minimum wall time).\n\n",
            b->reps);
    fputs("| benchmark | N | median ms | min ms | samples | us/sample | note |\n"
          "|---|---|---|---|---|---|---|\n",
          fm);
    for (int i = 0; i < row_count; i++) {
        const row *r = &rows[i];
        fprintf(fc, "\"%s\",%d,%.6f,%.6f,%ld,%.6f,%d,\"%s\"\n", r->name, r->units, 1e3 * r->median_s,
                1e3 * r->min_s, r->samples, r->per_sample_us, r->reps, r->note);
        fprintf(fm, "| %s | %d | %.3f | %.3f | %ld | %.3f | %s |\n", r->name, r->units,
                1e3 * r->median_s, 1e3 * r->min_s, r->samples, r->per_sample_us, r->note);
    }
    for (int i = 0; i < scaling_count; i++) {
        fprintf(fs, "%s,%d,%.6f\n", scaling[i].model, scaling[i].units, scaling[i].per_sample_us);
    }
    fputc('\n', fm);
    summary_lines(fm, b);
    stream_close(fc, csv, sizeof csv);
    stream_close(fs, scsv, sizeof scsv);
    stream_close(fi, mcsv, sizeof mcsv);
    stream_close(fm, md, sizeof md);
    char err[SX_ERRLEN];
    if (sx_write_file_atomic(b->outdir, "bench.csv", csv, err, sizeof err) != SX_OK ||
        sx_write_file_atomic(b->outdir, "scaling.csv", scsv, err, sizeof err) != SX_OK ||
        sx_write_file_atomic(b->outdir, "machine.csv", mcsv, err, sizeof err) != SX_OK ||
        sx_write_file_atomic(b->outdir, "bench.md", md, err, sizeof err) != SX_OK) {
        fprintf(stderr, "sx-bench: %s\n", err);
        return 1;
    }
    scaling_plot(b->outdir);
    fputs(md, stdout);
    return 0;
}

int main(int argc, char **argv)
{
    static bench_ctx b = {.outdir = "out/bench", .data = SX_DATA_DIR, .reps = 21,
                          .exponent = NAN, .ode_exponent = NAN, .sweep_speedup = NAN,
                          .command_ms = {NAN, NAN, NAN, NAN}};
    int rc = bench_options(argc, argv, &b);
    if (rc >= 0) {
        return rc;
    }
    machine_info mi;
    machine_read(&mi);
    char err[SX_ERRLEN];
    snprintf(b.path, sizeof b.path, "%s/cases/paper.ini", b.data);
    snprintf(b.tmpdir, sizeof b.tmpdir, "%s/scratch", b.outdir);
    if (sx_case_read(b.path, &b.c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    b.times = calloc((size_t)(b.reps > 8 ? b.reps : 8), sizeof *b.times);
    if (b.times == NULL) {
        fprintf(stderr, "sx-bench: out of memory\n");
        return 1;
    }
    /* the sections in the order of bench.csv's rows */
    static const struct {
        const char *name;
        int (*run)(bench_ctx *b);
    } order[] = {
        {"analytic", bench_analytic},   {"scaling", bench_scaling}, {"ode", bench_ode},
        {"engines", bench_engines},
#ifdef SX_CLI_PATH
        {"commands", bench_commands},   {"compare", bench_compare},
#endif
        {"clearance", bench_clearance}, {"sweep", bench_sweep},     {"linkage", bench_linkage},
    };
    for (size_t k = 0; rc <= 0 && k < sizeof order / sizeof order[0]; k++) {
        if (!selected(b.only, order[k].name)) {
            continue;
        }
        rc = order[k].run(&b);
    }
    if (rc <= 0) {
        rc = write_tables(&b, &mi);
    }
    free(b.times);
    return rc;
}
