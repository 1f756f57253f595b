/* bench_linkage.c -- the general IC solver's cost: the per-state cost (position
 * analysis, J, H, M, C, Q) for scissor chains of growing length, the whole solve, and the
 * whole command `scissor-xval linkage` on the paper case written as a linkage file, beside
 * `scissor-xval analytic` on the same case. One table row per measurement on stdout.
 *
 *   sx-bench-linkage [REPEATS]      (best of REPEATS wall times, default 3; the 64-unit
 *                                    whole solve once)
 */
#include "analytic.h"
#include "linkage_chain.h"
#include "linkage_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static chain_spec paper_chain(int units)
{
    chain_spec c;
    memset(&c, 0, sizeof c);
    c.units = units;
    c.pole_length = 0.5;
    c.pole_mass = 1.0;
    c.pole_inertia = 1.0 * (0.25 / 12 + 0.002 * 0.002 / 4);
    c.slider_force = -40.0;
    c.theta0 = 3.041592653589793;
    c.theta_stop = 0.1;
    c.t_end = 10.0;
    c.sample_interval = 0.001;
    c.tolerance = 1e-12;
    return c;
}

/* Microseconds per state (Newton from the previous state, J, H, EOM terms). */
static double per_state_us(int units, int states)
{
    chain_spec spec = paper_chain(units);
    spec.theta0 = 2.0;
    sx_linkage *L = chain_build(&spec);
    lk_model M;
    char err[SX_ERRLEN];
    if (L == NULL || lk_model_init(&M, L, err, sizeof err) != SX_OK)
        return -1;
    const int n = M.n;
    double *buf = calloc((size_t)3 * (size_t)n, sizeof *buf);
    lk_state st = {0.0, buf, buf + n, buf + 2 * n, 0};
    for (int b = 1; b < L->body_count; b++)
        memcpy(st.q + 3 * (b - 1), L->bodies[b].pose, 3 * sizeof(double));
    int row;
    lk_state_eval(&M, &st, spec.theta0, &row);
    const double ds = -1e-4;
    double t0 = sx_wall_seconds();
    for (int k = 1; k <= states; k++) {
        for (int i = 0; i < n; i++)
            st.q[i] += ds * (st.J[i] + 0.5 * ds * st.H[i]);
        if (lk_state_eval(&M, &st, spec.theta0 + k * ds, &row) != SX_OK) {
            fprintf(stderr, "state %d failed\n", k);
            break;
        }
        lk_eom_terms e;
        lk_eom_eval(&M, &st, 1.0, 0.0, -40.0, &e);
    }
    const double us = 1e6 * (sx_wall_seconds() - t0) / states;
    free(buf);
    lk_model_free(&M);
    sx_linkage_destroy(L);
    return us;
}

/* Wall time of one run of the command (argv), or -1. */
static double command_seconds(char *const argv[])
{
    double t0 = sx_wall_seconds();
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return sx_wall_seconds() - t0;
}

static double best_of(int repeats, char *const argv[])
{
    double best = -1;
    for (int k = 0; k < repeats; k++) {
        double s = command_seconds(argv);
        if (s >= 0 && (best < 0 || s < best))
            best = s;
    }
    return best;
}

int main(int argc, char **argv)
{
    const int repeats = argc > 1 ? atoi(argv[1]) : 3;
    printf("# per state: Newton from the previous state + J + H + M, C, Q (banded LU)\n");
    printf("%-28s %8s %8s %12s %14s\n", "what", "units", "bodies", "us/state", "us/state/body");
    static const int sizes[] = {1, 4, 16, 64, 256};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        const int bodies = 2 * sizes[k] + 1;
        const int states = sizes[k] >= 64 ? 400 : 2000;
        double best = -1;
        for (int r = 0; r < repeats; r++) {
            double us = per_state_us(sizes[k], states);
            if (best < 0 || us < best)
                best = us;
        }
        printf("%-28s %8d %8d %12.2f %14.3f\n", "state", sizes[k], bodies, best, best / bodies);
    }
    printf("\n# whole solve (library, every row: kinematics, reactions, energy)\n");
    printf("%-28s %8s %12s %12s %8s\n", "what", "units", "linkage_s", "analytic_s", "ratio");
    static const int solve_sizes[] = {4, 16, 64};
    for (size_t k = 0; k < sizeof solve_sizes / sizeof solve_sizes[0]; k++) {
        chain_spec spec = paper_chain(solve_sizes[k]);
        sx_linkage *L = chain_build(&spec);
        double best = -1, best_a = -1;
        char err[SX_ERRLEN];
        const int runs = solve_sizes[k] >= 64 ? 1 : repeats; /* ~40 s a run at 64 units */
        for (int r = 0; r < runs; r++) {
            sx_linkage_result *res = NULL;
            sx_linkage_stats stats;
            double t0 = sx_wall_seconds();
            if (sx_linkage_solve(L, NULL, &res, &stats, err, sizeof err) != SX_OK)
                fprintf(stderr, "%s\n", err);
            double s = sx_wall_seconds() - t0;
            sx_linkage_result_destroy(res);
            best = best < 0 || s < best ? s : best;
            /* the closed form on the same chain */
            sx_case *c = malloc(sizeof *c);
            sx_case_default(c);
            c->units = spec.units, c->pole_length = 0.5, c->pole_radius = 0.002;
            c->pole_mass = 1.0, c->slider_force = -40.0, c->theta0 = spec.theta0;
            c->theta_stop = 0.1, c->t_end = 10.0;
            sx_case_geometry_defaults(c);
            sx_topology *topo = sx_topology_create(c->units);
            sx_result *ref = sx_result_create(topo);
            sx_analytic_options o = sx_analytic_default_options(c);
            sx_analytic_stats as;
            t0 = sx_wall_seconds();
            sx_analytic_run(c, topo, &o, ref, &as, err, sizeof err);
            s = sx_wall_seconds() - t0;
            best_a = best_a < 0 || s < best_a ? s : best_a;
            sx_result_destroy(ref);
            sx_topology_destroy(topo);
            free(c);
        }
        printf("%-28s %8d %12.4f %12.4f %8.1f\n", "solve (paper drive)", spec.units, best, best_a,
               best / best_a);
        sx_linkage_destroy(L);
    }
    /* the whole command as a user runs it: `linkage CASE` beside `analytic CASE` on the same
     * case file (paper.ini with its units changed) */
    char dir[] = "/tmp/sx-bench-linkage-XXXXXX";
    if (mkdtemp(dir) == NULL)
        return 1;
    printf("\n# whole command (analytic's three files and summary.json; analytic: "
           "--no-clearance), best of %d\n",
           repeats);
    printf("%-28s %8s %12s %12s %8s\n", "what", "units", "linkage_s", "analytic_s", "ratio");
    static const int command_sizes[] = {4, 16};
    for (size_t k = 0; k < sizeof command_sizes / sizeof command_sizes[0]; k++) {
        const int units = command_sizes[k];
        char casefile[512], out1[512], out2[512];
        snprintf(casefile, sizeof casefile, "%s/case-%d.ini", dir, units);
        snprintf(out1, sizeof out1, "%s/linkage-%d", dir, units);
        snprintf(out2, sizeof out2, "%s/analytic-%d", dir, units);
        FILE *in = fopen(SX_DATA_DIR "/cases/paper.ini", "r"), *out = fopen(casefile, "w");
        char line[512];
        while (in && out && fgets(line, sizeof line, in))
            if (strncmp(line, "units", 5) == 0)
                fprintf(out, "units = %d\n", units);
            else
                fputs(line, out);
        if (in)
            fclose(in);
        if (out)
            fclose(out);
        char cli[] = SX_CLI_PATH, cmd1[] = "linkage", cmd2[] = "analytic", o[] = "-o", q[] = "-q";
        char nc[] = "--no-clearance";
        char *lk_argv[] = {cli, cmd1, casefile, o, out1, q, NULL};
        char *an_argv[] = {cli, cmd2, casefile, o, out2, q, nc, NULL};
        const double t_lk = best_of(repeats, lk_argv), t_an = best_of(repeats, an_argv);
        printf("%-28s %8d %12.4f %12.4f %8.1f\n", "scissor-xval", units, t_lk, t_an, t_lk / t_an);
    }
    char rm[600];
    snprintf(rm, sizeof rm, "rm -rf '%s'", dir);
    return system(rm) == 0 ? 0 : 1;
}
