/* bench.c -- scissor-xval benchmarks (not a test): medians over repetitions of the
 * analytic solve with and without output, its cost per sample against N with the fitted
 * growth exponent, and whatever other modules are built in. Writes DIR/bench.csv and
 * DIR/bench.md and records the machine.
 *
 *   sx-bench [-o DIR] [-r REPETITIONS] [--data DATA_DIR]
 */
#include "analytic.h"
#ifdef SX_HAVE_ODESIM
#include "odesim.h"
#endif
#ifdef SX_HAVE_SWEEP
#include "sweep.h"
#endif

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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
    double t0 = now_seconds();
    sx_status st = sx_analytic_run(c, topo, &opt, r, &stats, err, sizeof err);
    if (st == SX_OK && dir != NULL) {
        st = sx_result_write(r, topo, dir, err, sizeof err);
    }
    double dt = now_seconds() - t0;
    if (st != SX_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    *samples = (long)r->rows;
    sx_result_destroy(r);
    return dt;
}

/* Least-squares slope of log(y) on log(x). */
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

static void machine(FILE *f, int markdown)
{
    struct utsname u;
    uname(&u);
    char cpu[256] = "unknown";
    FILE *ci = fopen("/proc/cpuinfo", "r");
    if (ci != NULL) {
        char line[512];
        while (fgets(line, sizeof line, ci)) {
            if (strncmp(line, "model name", 10) == 0) {
                char *colon = strchr(line, ':');
                if (colon) {
                    snprintf(cpu, sizeof cpu, "%s", colon + 2);
                    cpu[strcspn(cpu, "\n")] = '\0';
                }
                break;
            }
        }
        fclose(ci);
    }
    fprintf(f, markdown ? "Machine: %s, %ld cores, %s %s, compiler %s\n\n"
                        : "# machine: %s, %ld cores, %s %s, compiler %s\n",
            cpu, sysconf(_SC_NPROCESSORS_ONLN), u.sysname, u.release, __VERSION__);
}

int main(int argc, char **argv)
{
    const char *outdir = "out/bench";
    const char *data = SX_DATA_DIR;
    int reps = 21;
    static const struct option longopts[] = {{"output", required_argument, NULL, 'o'},
                                             {"repetitions", required_argument, NULL, 'r'},
                                             {"data", required_argument, NULL, 'd'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    int ch;
    while ((ch = getopt_long(argc, argv, "o:r:d:h", longopts, NULL)) != -1) {
        switch (ch) {
        case 'o': outdir = optarg; break;
        case 'r': reps = atoi(optarg); break;
        case 'd': data = optarg; break;
        case 'h':
            puts("usage: sx-bench [-o DIR] [-r REPETITIONS] [--data DATA_DIR]");
            return 0;
        default: return 2;
        }
    }
    if (reps < 1 || reps > 1000) {
        fprintf(stderr, "sx-bench: -r: expected 1..1000\n");
        return 2;
    }
    char path[1024], err[SX_ERRLEN], tmpdir[512];
    snprintf(path, sizeof path, "%s/cases/paper.ini", data);
    snprintf(tmpdir, sizeof tmpdir, "%s/scratch", outdir);
    sx_case c;
    if (sx_case_read(path, &c, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    double *times = calloc((size_t)(reps > 8 ? reps : 8), sizeof *times);
    double sweep_speedup = 0.0;
    (void)sweep_speedup;
    long samples = 0;

    /* 1. the paper case, analytic, without and with output */
    sx_topology *topo = sx_topology_create(c.units);
    analytic_once(&c, topo, NULL, &samples); /* warm-up */
    for (int i = 0; i < reps; i++) {
        times[i] = analytic_once(&c, topo, NULL, &samples);
    }
    add_row("analytic paper case, no output", c.units, times, reps, samples,
            "kinematics and forces of every sample computed");
    for (int i = 0; i < reps; i++) {
        times[i] = analytic_once(&c, topo, tmpdir, &samples);
    }
    add_row("analytic paper case, four files", c.units, times, reps, samples,
            "trajectory, hinges, forces CSV (summary.json is the CLI's)");
    sx_topology_destroy(topo);

    /* 2. scaling with N: cost per sample, the same 2001 samples for every N >= 4
     * (t_end = 2 s, before any of them reaches theta_stop) */
    static const int ns[] = {1, 2, 4, 8, 16, 32, 64};
    double xs[7], ys[7];
    int fit_n = 0;
    for (int k = 0; k < 7; k++) {
        sx_case cn = c;
        cn.units = ns[k];
        cn.t_end = 2.0;
        topo = sx_topology_create(cn.units);
        analytic_once(&cn, topo, NULL, &samples);
        int r = reps > 7 ? 7 : reps;
        for (int i = 0; i < r; i++) {
            times[i] = analytic_once(&cn, topo, NULL, &samples);
        }
        char name[64];
        snprintf(name, sizeof name, "analytic scaling, t_end 2 s, no output");
        add_row(name, cn.units, times, r, samples, "per sample: median / samples");
        if (ns[k] >= 4) {
            xs[fit_n] = ns[k];
            ys[fit_n] = rows[row_count - 1].per_sample_us;
            fit_n++;
        }
        sx_topology_destroy(topo);
    }
    double exponent = fit_exponent(xs, ys, fit_n);
    fprintf(stderr, "bench: analytic cost per sample ~ N^%.3f (fit over N = 4..64)\n", exponent);

#ifdef SX_HAVE_ODESIM
    /* 3. ODE: whole runs of the paper case per dt, cost per step */
    static const double dts[] = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 1e-4, 6.25e-5, 3.125e-5};
    topo = sx_topology_create(c.units);
    for (size_t k = 0; k < sizeof dts / sizeof dts[0]; k++) {
        sx_odesim_options oo = sx_odesim_default_options();
        oo.dt = dts[k];
        int r = dts[k] < 1e-4 ? 3 : 5;
        long steps = 0;
        for (int i = 0; i < r; i++) {
            sx_result *res = sx_result_create(topo);
            sx_odesim_stats os;
            double t0 = now_seconds();
            if (sx_odesim_run(&c, topo, &oo, res, &os, err, sizeof err) != SX_OK) {
                fprintf(stderr, "bench: %s\n", err);
                return 1;
            }
            times[i] = now_seconds() - t0;
            steps = os.steps;
            sx_result_destroy(res);
        }
        char name[64], note[96];
        snprintf(name, sizeof name, "ode paper case, dt %g", dts[k]);
        snprintf(note, sizeof note, "%ld steps: us/sample column is us per ODE step", steps);
        add_row(name, c.units, times, r, steps, note);
    }
    sx_topology_destroy(topo);
    /* ODE scaling with N: 2000 steps of dt = 1e-4 */
    static const int ode_ns[] = {1, 2, 4, 8, 16, 32};
    double oxs[6], oys[6];
    for (int k = 0; k < 6; k++) {
        sx_case cn = c;
        cn.units = ode_ns[k];
        cn.t_end = 0.2;
        topo = sx_topology_create(cn.units);
        sx_odesim_options oo = sx_odesim_default_options();
        long steps = 0;
        for (int i = 0; i < 3; i++) {
            sx_result *res = sx_result_create(topo);
            sx_odesim_stats os;
            double t0 = now_seconds();
            if (sx_odesim_run(&cn, topo, &oo, res, &os, err, sizeof err) != SX_OK) {
                fprintf(stderr, "bench: %s\n", err);
                return 1;
            }
            times[i] = now_seconds() - t0;
            steps = os.steps;
            sx_result_destroy(res);
        }
        add_row("ode scaling, dt 1e-4, t_end 0.2 s", cn.units, times, 3, steps,
                "us/sample column is us per ODE step");
        oxs[k] = ode_ns[k];
        oys[k] = rows[row_count - 1].per_sample_us;
        sx_topology_destroy(topo);
    }
    double ode_exponent = fit_exponent(oxs + 2, oys + 2, 4);
    fprintf(stderr, "bench: ODE cost per step ~ N^%.3f (fit over N = 4..32)\n", ode_exponent);
#endif
#ifdef SX_HAVE_SWEEP
    /* 4. sweep throughput, 1 and 2 worker processes: the 24 cases of
     * bench/throughput.ini, each the analytic solution and ODE at two steps compared */
    {
        char spec[1024], dir1[600], dir2[700];
        snprintf(spec, sizeof spec, "%s", SX_BENCH_DIR "/throughput.ini");
        sx_sweep *sw = NULL;
        if (sx_sweep_read(spec, &sw, err, sizeof err) != SX_OK) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
        double sweep_s[2];
        for (int jobs = 1; jobs <= 2; jobs++) {
            snprintf(dir1, sizeof dir1, "%s/sweep-j%d", tmpdir, jobs);
            double best = 1e300;
            for (int i = 0; i < 3; i++) {
                snprintf(dir2, sizeof dir2, "%s/results.jsonl", dir1);
                unlink(dir2);
                sx_sweep_options so = {jobs, 1, 1, 0};
                long done = 0, shard_total = 0;
                double t0 = now_seconds();
                if (sx_sweep_run(sw, &so, dir1, &done, &shard_total, err, sizeof err) != SX_OK) {
                    fprintf(stderr, "bench: %s\n", err);
                    return 1;
                }
                times[i] = now_seconds() - t0;
                best = fmin(best, times[i]);
            }
            char name[64];
            snprintf(name, sizeof name, "sweep bench/throughput.ini, %d job%s", jobs,
                     jobs > 1 ? "s" : "");
            add_row(name, c.units, times, 3, sw->total, "us/sample column is us per case");
            sweep_s[jobs - 1] = rows[row_count - 1].median_s;
        }
        sweep_speedup = sweep_s[0] / sweep_s[1];
        fprintf(stderr, "bench: sweep speed-up 2 jobs / 1 job = %.2f\n", sweep_speedup);
        sx_sweep_destroy(sw);
    }
#endif

    /* write the tables */
    char csv[1 << 16], md[1 << 16];
    size_t nc = 0, nm = 0;
    FILE *fc = fmemopen(csv, sizeof csv, "w"), *fm = fmemopen(md, sizeof md, "w");
    machine(fc, 0);
    fputs("benchmark,units,median_ms,min_ms,samples,per_sample_us,note\n", fc);
    fputs("# scissor-xval benchmarks\n\n", fm);
    machine(fm, 1);
    fprintf(fm, "Repetitions: %d (median and minimum wall time).\n\n", reps);
    fputs("| benchmark | N | median ms | min ms | samples | us/sample | note |\n"
          "|---|---|---|---|---|---|---|\n",
          fm);
    for (int i = 0; i < row_count; i++) {
        const row *r = &rows[i];
        fprintf(fc, "%s,%d,%.6f,%.6f,%ld,%.6f,%s\n", r->name, r->units, 1e3 * r->median_s,
                1e3 * r->min_s, r->samples, r->per_sample_us, r->note);
        fprintf(fm, "| %s | %d | %.3f | %.3f | %ld | %.3f | %s |\n", r->name, r->units,
                1e3 * r->median_s, 1e3 * r->min_s, r->samples, r->per_sample_us, r->note);
    }
    fprintf(fm, "\nAnalytic cost per sample grows as N^%.3f (least squares, N = 4..64).\n",
            exponent);
    fprintf(fc, "# analytic growth exponent (N=4..64): %.4f\n", exponent);
#ifdef SX_HAVE_ODESIM
    fprintf(fm, "ODE cost per step grows as N^%.3f (least squares, N = 4..32).\n", ode_exponent);
    fprintf(fc, "# ode growth exponent (N=4..32): %.4f\n", ode_exponent);
#endif
#ifdef SX_HAVE_SWEEP
    fprintf(fm, "Sweep speed-up, 2 worker processes over 1: %.2fx.\n", sweep_speedup);
    fprintf(fc, "# sweep speed-up 2 jobs / 1 job: %.4f\n", sweep_speedup);
#endif
    nc = (size_t)ftell(fc);
    nm = (size_t)ftell(fm);
    fclose(fc);
    fclose(fm);
    csv[nc < sizeof csv ? nc : sizeof csv - 1] = '\0';
    md[nm < sizeof md ? nm : sizeof md - 1] = '\0';
    if (sx_write_file_atomic(outdir, "bench.csv", csv, err, sizeof err) != SX_OK ||
        sx_write_file_atomic(outdir, "bench.md", md, err, sizeof err) != SX_OK) {
        fprintf(stderr, "sx-bench: %s\n", err);
        return 1;
    }
    fputs(md, stdout);
    free(times);
    return 0;
}
