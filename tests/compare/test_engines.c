/* test_engines.c -- the multi-engine study on ODE and the RK4 self-check (the engines
 * of this build that run everywhere): work-precision.csv's rows and columns against the
 * runs' own directories (theta and force errors recomputed here from the result files,
 * steps from each run's summary.json), the cheapest-run sentence against that table,
 * --external with one of the study's own runs (its errors equal the study's for that
 * run) and with a wrong motion (theta + 0.2 rad: flagged, never the cheapest), a
 * foreign run with absent (NaN) forces and one absent hinge column (n/a, the rest
 * compared), an engine that refuses the case (skipped from the default list with its
 * reason in report.md; named, bad input), and jobs 1 vs jobs 2: the same tables bit for
 * bit.
 * usage: test_engines CASE WORKDIR */
#include "compare.h"
#include "case_arg.h"
#include "md_check.h"
#include "models.h"
#include "study_internal.h" /* white-box: the study's fields */
#include "sx_test.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ROWS 32
#define WRONG_OFFSET 0.2 /* rad: above SX_COMPARE_WRONG_MOTION_RAD */

typedef struct wp_row {
    char engine[32], variant[16], label[32];
    double setting, wall, theta_err, force_rel;
    long steps;
    int wrong;
} wp_row;

/* work-precision.csv's rows; -1 if its header is not the documented one. */
static int read_wp(const char *dir, wp_row *rows)
{
    char path[4096];
    snprintf(path, sizeof path, "%.3000s/work-precision.csv", dir);
    char *text = md_read(path);
    if (text == NULL) {
        return -1;
    }
    static const char head[] = "engine,setting,wall_s,steps,theta_err,force_rel_err,variant,"
                               "us_per_step,label,position_err,stop_time_err,wrong_motion\n";
    int n = -1;
    if (strncmp(text, head, sizeof head - 1) == 0) {
        n = 0;
        char *line = text + sizeof head - 1;
        while (*line && n < MAX_ROWS) {
            char *end = strchr(line, '\n');
            *end = '\0';
            wp_row *r = &rows[n];
            char *f[12];
            int nf = 0;
            for (char *p = line; nf < 12; nf++) { /* 12 comma-separated fields */
                f[nf] = p;
                char *comma = strchr(p, ',');
                if (comma == NULL) {
                    nf++;
                    break;
                }
                *comma = '\0';
                p = comma + 1;
            }
            if (nf != 12) {
                n = -1;
                break;
            }
            /* "n/a" (an external run's setting, steps) reads as NaN, -1 */
            snprintf(r->engine, sizeof r->engine, "%s", f[0]);
            r->setting = strcmp(f[1], "n/a") ? strtod(f[1], NULL) : NAN;
            r->wall = strcmp(f[2], "n/a") ? strtod(f[2], NULL) : NAN;
            r->steps = strcmp(f[3], "n/a") ? strtol(f[3], NULL, 10) : -1;
            r->theta_err = strcmp(f[4], "n/a") ? strtod(f[4], NULL) : NAN;
            r->force_rel = strcmp(f[5], "n/a") ? strtod(f[5], NULL) : NAN;
            snprintf(r->variant, sizeof r->variant, "%s", f[6]);
            snprintf(r->label, sizeof r->label, "%s", f[8]);
            r->wrong = atoi(f[11]);
            n++;
            line = end + 1;
        }
    }
    free(text);
    return n;
}

/* max |theta_b - theta_a| and max |F_b - F_a| / max |F| over the rows at common
 * times, the last rows (the stop instants) paired with each other: a second derivation
 * of the study's figures from the files. */
static void errors_from_files(const char *ref_dir, const char *run_dir, double *theta_err,
                              double *force_rel)
{
    sx_result *a = NULL, *b = NULL;
    sx_topology *ta = NULL, *tb = NULL;
    char err[SX_ERRLEN];
    *theta_err = *force_rel = NAN;
    if (sx_result_read(ref_dir, &a, &ta, err, sizeof err) != SX_OK ||
        sx_result_read(run_dir, &b, &tb, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s\n", err);
        goto done;
    }
    double te = 0.0, fe = 0.0, peak = 0.0;
    size_t ia = 0;
    for (size_t ib = 0; ib < b->rows; ib++) {
        size_t ka;
        if (ib == b->rows - 1) {
            ka = a->rows - 1;
        } else {
            while (ia < a->rows - 1 && a->t[ia] < b->t[ib] - 1e-9) {
                ia++;
            }
            if (ia == a->rows - 1 || fabs(a->t[ia] - b->t[ib]) > 1e-9) {
                continue; /* after the reference's stop */
            }
            ka = ia;
        }
        te = fmax(te, fabs(b->theta[ib] - a->theta[ka]));
        for (int j = 0; j < ta->joint_count; j++) {
            const double *fa = sx_result_force(a, ka, j), *fb = sx_result_force(b, ib, j);
            fe = fmax(fe, hypot(fb[0] - fa[0], fb[1] - fa[1]));
            peak = fmax(peak, fmax(hypot(fa[0], fa[1]), hypot(fb[0], fb[1])));
        }
    }
    *theta_err = te;
    *force_rel = fe / peak;
done:
    sx_result_destroy(a);
    sx_result_destroy(b);
    sx_topology_destroy(ta);
    sx_topology_destroy(tb);
}

/* steps.taken of dir/summary.json, -1 if absent. */
static long summary_steps(const char *dir)
{
    char path[4096];
    snprintf(path, sizeof path, "%.3000s/summary.json", dir);
    char *text = md_read(path);
    cJSON *o = text ? cJSON_Parse(text) : NULL;
    free(text);
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "steps"),
                                                      "taken");
    long n = cJSON_IsNumber(s) ? (long)s->valuedouble : -1;
    cJSON_Delete(o);
    return n;
}

static sx_compare_study *study_mem(const sx_case *c, const char *dir, int jobs,
                                   const char *external, const char *label,
                                   const sx_result *in_memory)
{
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.engine_count = 2;
    snprintf(opt.engines[0], sizeof opt.engines[0], "ode");
    snprintf(opt.engines[1], sizeof opt.engines[1], "rk4");
    opt.engines_explicit = 1;
    opt.dt_count = 2;
    opt.dt[0] = 2e-3;
    opt.dt[1] = 1e-3;
    opt.output_dir = dir;
    opt.jobs = jobs;
    opt.external_dir = external;
    opt.external_label = label;
    opt.external_result = in_memory;
    sx_compare_study *s = NULL;
    char err[SX_ERRLEN];
    sx_status st = sx_compare_study_run(c, &opt, &s, err, sizeof err);
    if (st == SX_OK && dir != NULL) {
        st = sx_compare_tables_write(s, dir, err, sizeof err);
    }
    if (st == SX_OK && dir != NULL) {
        st = sx_compare_report_write(s, dir, 0, NULL, NULL, err, sizeof err);
    }
    sx_test_true(st == SX_OK, "study (jobs %d, external %s): %s", jobs, external ? external : "-",
                 st == SX_OK ? "ok" : err);
    if (st != SX_OK) {
        sx_compare_study_destroy(s);
        return NULL;
    }
    return s;
}

static sx_compare_study *study(const sx_case *c, const char *dir, int jobs, const char *external,
                               const char *label)
{
    return study_mem(c, dir, jobs, external, label, NULL);
}

/* An engine that cannot model any case: the skip (default list) and the error (named). */
#define REFUSAL "tip_force: not supported by this engine"
static sx_status refuse(const sx_case *c, const sx_topology *topo, double setting,
                        const char *variant, sx_result *out, sx_compare_run_info *info,
                        cJSON **summary, char *err, size_t errlen)
{
    (void)c, (void)topo, (void)setting, (void)variant, (void)out, (void)info, (void)summary;
    snprintf(err, errlen, "%s", REFUSAL);
    return SX_ERR_INPUT;
}
static const sx_compare_engine refuser = {"refuser", "Refuser", refuse, 1, 1, "x", 1, {{"x", 1e-3}}};

static void check_refusal(const sx_case *c, const char *dir)
{
    sx_compare_study_options opt;
    sx_compare_study_default_options(&opt);
    opt.dt_count = 2;
    opt.dt[0] = 2e-3;
    opt.dt[1] = 1e-3;
    opt.extra_engines = &refuser;
    opt.extra_engine_count = 1;
    opt.output_dir = dir;
    sx_compare_study *s = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_compare_study_run(c, &opt, &s, err, sizeof err); /* the default list */
    if (st == SX_OK) {
        st = sx_compare_tables_write(s, dir, err, sizeof err);
    }
    if (st == SX_OK) {
        st = sx_compare_report_write(s, dir, 0, NULL, NULL, err, sizeof err);
    }
    sx_test_true(st == SX_OK, "default list with a refusing engine: runs (%s)", err);
    if (st == SX_OK) {
        /* this program has the registry without Simbody and MuJoCo (sx_compare_registry): the
         * default list is ODE and the general IC solver here, beside the refuser */
        sx_test_true(s->engine_count == 2 && s->skipped_count == 1 &&
                         strcmp(s->skipped[0], "refuser: " REFUSAL) == 0,
                     "the refusing engine skipped, with why");
        char path[4096];
        snprintf(path, sizeof path, "%.3000s/report.md", dir);
        char *t = md_read(path);
        sx_test_true(t != NULL && strstr(t, "- skipped (cannot model this case): refuser: " REFUSAL),
                     "report.md says which engine was skipped and why");
        free(t);
    }
    sx_compare_study_destroy(s);
    s = NULL;
    opt.engine_count = 2; /* named: an error */
    snprintf(opt.engines[0], sizeof opt.engines[0], "ode");
    snprintf(opt.engines[1], sizeof opt.engines[1], "refuser");
    opt.engines_explicit = 1;
    st = sx_compare_study_run(c, &opt, &s, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && s == NULL && strcmp(err, "refuser: " REFUSAL) == 0,
                 "named, the refusal is bad input: %s", err);
    sx_compare_study_destroy(s);
}

/* The report's name of a work-precision row (report.c's run_name). */
static void row_name(const wp_row *r, char *buf, size_t len)
{
    if (strcmp(r->engine, "ode") == 0) {
        snprintf(buf, len, "ODE dt %g s", r->setting);
    } else if (strcmp(r->engine, "rk4") == 0) {
        snprintf(buf, len, "RK4 (analytic EOM) dt %g s", r->setting);
    } else {
        snprintf(buf, len, "%s (external)", r->engine);
    }
}

/* The cheapest-run sentence against the table: for each accuracy, the row of least
 * wall time among those within it and not a wrong motion. */
static void check_sentence(const sx_compare_study *s, const wp_row *rows, int n)
{
    char head[4096];
    sx_compare_engines_headline(s, head, sizeof head);
    static const double levels[] = {1e-2, 1e-4, 1e-6, 1e-8};
    for (size_t i = 0; i < 4; i++) {
        int best = -1;
        for (int k = 0; k < n; k++) {
            if (rows[k].force_rel <= levels[i] && rows[k].theta_err <= 0.1 && isfinite(rows[k].wall) &&
                (best < 0 || rows[k].wall < rows[best].wall)) {
                best = k;
            }
        }
        char want[256], name[128];
        if (best >= 0) {
            row_name(&rows[best], name, sizeof name);
            snprintf(want, sizeof want, " %g of its peak: %s (%.3g s)", levels[i], name,
                     rows[best].wall);
        } else {
            snprintf(want, sizeof want, " %g of its peak: none of the runs", levels[i]);
        }
        sx_test_true(strstr(head, want) != NULL, "the sentence has '%s': %s", want, head);
    }
}

int main(int argc, char **argv)
{
    sx_case c;
    int rc = sx_test_case_arg(argc, argv, 2, "test_engines CASE WORKDIR", &c);
    if (rc != 0) {
        return rc;
    }
    char err[SX_ERRLEN];
    c.sample_interval = 2e-3; /* fewer rows: the ladder 2e-3, 1e-3 divides it */
    char d1[4096], d2[4096], d3[4096], own[4096], wrong[4096];
    snprintf(d1, sizeof d1, "%.3000s/jobs1", argv[2]);
    snprintf(d2, sizeof d2, "%.3000s/jobs2", argv[2]);
    snprintf(d3, sizeof d3, "%.3000s/external", argv[2]);
    sx_compare_study *s1 = study(&c, d1, 1, NULL, NULL);
    sx_compare_study *s2 = study(&c, d2, 2, NULL, NULL);
    if (s1 == NULL || s2 == NULL) {
        return sx_test_summary("test_engines");
    }
    /* the rows: one per run of each engine, in the documented columns */
    wp_row rows[MAX_ROWS];
    int n = read_wp(d1, rows);
    sx_test_true(n == 4, "work-precision.csv: 4 rows (2 engines x 2 rungs), got %d", n);
    size_t nrun = 0;
    for (size_t e = 0; e < s1->engine_count; e++) {
        nrun += s1->engines[e].count;
    }
    sx_test_true(s1->engine_count == 2 && nrun == 4, "2 engines, 4 runs");
    char ref[4096];
    snprintf(ref, sizeof ref, "%.3000s/analytic", d1);
    for (int k = 0; k < n; k++) {
        char run[4096];
        snprintf(run, sizeof run, "%.3000s/%s", d1, rows[k].label);
        double te, fr;
        errors_from_files(ref, run, &te, &fr);
        sx_test_close(rows[k].theta_err, te, 0.0, 1e-12, "%s theta_err vs the files", rows[k].label);
        sx_test_close(rows[k].force_rel, fr, 0.0, 1e-12, "%s force_rel_err vs the files",
                      rows[k].label);
        sx_test_true(rows[k].steps == summary_steps(run) && rows[k].steps > 0,
                     "%s steps %ld = its summary.json's", rows[k].label, rows[k].steps);
        sx_test_true(rows[k].wall > 0.0 && rows[k].wrong == 0, "%s wall > 0, right motion",
                     rows[k].label);
        double dt = k % 2 == 0 ? 2e-3 : 1e-3;
        sx_test_true(rows[k].setting == dt, "%s setting %g", rows[k].label, dt);
    }
    sx_test_true(n == 4 && strcmp(rows[0].engine, "ode") == 0 && strcmp(rows[2].engine, "rk4") == 0,
                 "engines in the study's order");
    /* the RK4 self-check is far more accurate than ODE at these steps: engines.csv's
     * pair is ODE's own error */
    sx_test_true(s1->pair_count == 1, "one pair");
    sx_test_close(s1->pairs[0].err[SX_COMPARE_Q_THETA].max_abs, rows[1].theta_err, 0.0, 1e-3,
                  "ODE vs RK4 theta ~ ODE's own error");
    check_sentence(s1, rows, n);
    /* jobs 2: the same tables (the files' %.17g round trip) */
    int same = s1->engine_count == s2->engine_count;
    for (size_t e = 0; same && e < s1->engine_count; e++) {
        for (size_t k = 0; k < s1->engines[e].count; k++) {
            const sx_compare_level *a = &s1->engines[e].levels[k], *b = &s2->engines[e].levels[k];
            same = same && memcmp(a->err, b->err, sizeof a->err) == 0 &&
                   memcmp(a->err_grid, b->err_grid, sizeof a->err_grid) == 0 &&
                   memcmp(a->stop_err, b->stop_err, sizeof a->stop_err) == 0 &&
                   a->run.steps == b->run.steps && a->run.t_stop == b->run.t_stop;
        }
    }
    same = same && memcmp(s1->pairs[0].err, s2->pairs[0].err, sizeof s1->pairs[0].err) == 0 &&
           memcmp(s1->order, s2->order, sizeof s1->order) == 0;
    sx_test_true(same, "jobs 1 and jobs 2: the same errors, pairs and orders");
    /* --external: the study's own ode-dt0.001 run as a foreign run */
    snprintf(own, sizeof own, "%.3000s/ode-dt0.001", d1);
    sx_compare_study *s3 = study(&c, d3, 1, own, "mine");
    if (s3 != NULL) {
        const sx_compare_engine_runs *x = &s3->engines[s3->engine_count - 1];
        sx_test_true(x->external && strcmp(x->name, "mine") == 0, "the external run is 'mine'");
        int eq = memcmp(x->levels[0].err, s1->engines[0].levels[1].err, sizeof x->levels[0].err) == 0;
        sx_test_true(eq, "the external run's errors = the study's for ode-dt0.001");
        sx_test_true(x->levels[0].run.steps == rows[1].steps, "its steps from its summary.json");
        wp_row r3[MAX_ROWS];
        int n3 = read_wp(d3, r3);
        sx_test_true(n3 == 5 && strcmp(r3[4].engine, "mine") == 0 &&
                         r3[4].theta_err == rows[1].theta_err && r3[4].force_rel == rows[1].force_rel,
                     "work-precision.csv: the external row equals ode-dt0.001's");
        char path[4096];
        snprintf(path, sizeof path, "%.3000s/errors-mine.csv", d3);
        char *t = md_read(path);
        sx_test_true(t != NULL, "errors-mine.csv written");
        free(t);
        /* report.md: the Engines tables well-formed, the external run in them */
        snprintf(path, sizeof path, "%.3000s/report.md", d3);
        t = md_read(path);
        int tables = 0;
        sx_test_true(t != NULL && md_tables_bad(t, path, &tables) == 0 && tables >= 4,
                     "report.md's tables well-formed (%d)", tables);
        sx_test_true(t != NULL && strstr(t, "| mine (external) |") != NULL &&
                         strstr(t, "mine (external) (B) vs ODE dt 0.001 s (A)") != NULL,
                     "report.md: the external run and its pairs");
        free(t);
    }
    sx_compare_study_destroy(s3);
    /* a wrong motion: theta + 0.2 rad, no summary.json (no cost) */
    sx_result *r = NULL;
    sx_topology *topo = NULL;
    snprintf(wrong, sizeof wrong, "%.3000s/wrong", argv[2]);
    if (sx_result_read(own, &r, &topo, err, sizeof err) == SX_OK) {
        for (size_t k = 0; k < r->rows; k++) {
            r->theta[k] += WRONG_OFFSET;
        }
        sx_test_true(sx_result_write(r, topo, wrong, err, sizeof err) == SX_OK, "wrong written");
        sx_compare_study *s4 = study(&c, NULL, 1, wrong, NULL);
        if (s4 != NULL) {
            char head[4096];
            sx_compare_engines_headline(s4, head, sizeof head);
            sx_test_true(strstr(head, "wrong (external): theta off by 0.2 rad: a wrong motion.") != NULL,
                         "the wrong motion is flagged: %s", head);
            const sx_compare_level *w = &s4->engines[s4->engine_count - 1].levels[0];
            sx_test_close(w->err[SX_COMPARE_Q_THETA].max_abs, WRONG_OFFSET, 1e-3, 0.0,
                          "its theta error ~ the offset");
            sx_test_true(isnan(w->run.wall_time_s), "no summary.json: no wall time");
        }
        sx_compare_study_destroy(s4);
    } else {
        sx_test_true(0, "read %s: %s", own, err);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
    /* absent quantities (NaN, as the tolerant reader gives them): every joint force and
     * one hinge column of the run; its theta and positions are still compared */
    r = NULL;
    topo = NULL;
    if (sx_result_read(own, &r, &topo, err, sizeof err) == SX_OK) {
        for (size_t k = 0; k < r->rows * (size_t)r->joint_count * 2; k++) {
            r->force[k] = NAN;
        }
        for (size_t k = 0; k < r->rows; k++) {
            r->hinge[k * (size_t)r->point_count * SX_HINGE_FIELDS + SX_HX] = NAN;
        }
        char d5[4096];
        snprintf(d5, sizeof d5, "%.3000s/partial", argv[2]);
        sx_compare_study *s5 = study_mem(&c, d5, 1, NULL, "partial", r);
        if (s5 != NULL) {
            const sx_compare_level *x = &s5->engines[s5->engine_count - 1].levels[0];
            const sx_compare_level *o = &s1->engines[0].levels[1];
            sx_test_true(isnan(x->err[SX_COMPARE_Q_FORCE].max_abs) &&
                             isnan(x->err[SX_COMPARE_Q_FORCE].rel) &&
                             strcmp(x->err[SX_COMPARE_Q_FORCE].where, "n/a") == 0,
                         "absent forces: n/a, not an error and not 0");
            sx_test_true(x->err[SX_COMPARE_Q_THETA].max_abs == o->err[SX_COMPARE_Q_THETA].max_abs,
                         "theta compared as for the full run");
            sx_test_true(x->err[SX_COMPARE_Q_POSITION].max_abs <= o->err[SX_COMPARE_Q_POSITION].max_abs &&
                             x->err[SX_COMPARE_Q_POSITION].max_abs > 0.0,
                         "positions from the columns it has (%g <= %g)",
                         x->err[SX_COMPARE_Q_POSITION].max_abs, o->err[SX_COMPARE_Q_POSITION].max_abs);
            sx_test_true(isnan(s5->pairs[s5->pair_count - 1].err[SX_COMPARE_Q_FORCE].rel),
                         "its pair's force: n/a");
            wp_row r5[MAX_ROWS];
            int n5 = read_wp(d5, r5);
            sx_test_true(n5 == 5 && isnan(r5[4].force_rel) && isnan(r5[4].wall) &&
                             r5[4].steps == -1 && r5[4].theta_err == rows[1].theta_err,
                         "work-precision.csv: its force error and cost n/a, theta as the run's");
        }
        sx_compare_study_destroy(s5);
    }
    sx_result_destroy(r);
    sx_topology_destroy(topo);
    char d6[4096];
    snprintf(d6, sizeof d6, "%.3000s/refusal", argv[2]);
    check_refusal(&c, d6);
    sx_compare_study_destroy(s1);
    sx_compare_study_destroy(s2);
    return sx_test_summary("test_engines");
}
