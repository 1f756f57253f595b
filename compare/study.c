/* study.c -- the dt-ladder study: reference, ladder runs, error and convergence
 * tables, per-joint errors, theta bins and the verdict. */
#include "compare.h"
#include "models.h"
#include "odesim.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const quantity_names[SX_COMPARE_Q_COUNT] = {
    "theta", "omega", "delta", "position", "velocity", "acceleration", "force",
    "drive_force", "base_force", "base_moment"};

const char *sx_compare_quantity_name(sx_compare_quantity q)
{
    return (unsigned)q < SX_COMPARE_Q_COUNT ? quantity_names[q] : "?";
}

void sx_compare_study_default_options(sx_compare_study_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->ladder = SX_COMPARE_LADDER_ODE;
    opt->dt_count = 6;
    opt->jobs = 1;
    for (size_t k = 0; k < opt->dt_count; k++) {
        opt->dt[k] = 1e-3 / (double)(1u << k); /* 1e-3 ... 3.125e-5, exact halvings */
    }
}

void sx_compare_study_destroy(sx_compare_study *s)
{
    if (s == NULL) {
        return;
    }
    for (size_t k = 0; k < SX_COMPARE_MAX_LEVELS; k++) {
        free(s->levels[k].joint_max_abs);
        free(s->levels[k].joint_max_abs_grid);
    }
    free(s->joint_order);
    free(s->joint_order_grid);
    free(s->joints);
    sx_result_destroy(s->reference_result);
    sx_result_destroy(s->finest_result);
    sx_topology_destroy(s->topo);
    free(s);
}

/* Errors of one matched row pair, per quantity: e[q] the error, mag[q] the larger
 * magnitude in the two runs, where[q] the column (hinge: point*6+field) or joint. */
static void pair_errors(const sx_result *a, size_t ia, const sx_result *b, size_t ib,
                        const sx_topology *topo, double e[SX_COMPARE_Q_COUNT],
                        double mag[SX_COMPARE_Q_COUNT], int where[SX_COMPARE_Q_COUNT])
{
    e[SX_COMPARE_Q_THETA] = fabs(b->theta[ib] - a->theta[ia]);
    mag[SX_COMPARE_Q_THETA] = fmax(fabs(a->theta[ia]), fabs(b->theta[ib]));
    e[SX_COMPARE_Q_OMEGA] = fabs(b->omega[ib] - a->omega[ia]);
    mag[SX_COMPARE_Q_OMEGA] = fmax(fabs(a->omega[ia]), fabs(b->omega[ib]));
    e[SX_COMPARE_Q_DELTA] = fabs(b->delta[ib] - a->delta[ia]);
    mag[SX_COMPARE_Q_DELTA] = fmax(fabs(a->delta[ia]), fabs(b->delta[ib]));
    for (int q = 0; q < 3; q++) {
        where[q] = 0;
    }
    for (int g = 0; g < 3; g++) { /* position, velocity, acceleration */
        int q = SX_COMPARE_Q_POSITION + g;
        e[q] = mag[q] = 0.0;
        where[q] = 0;
        for (int p = 0; p < topo->point_count; p++) {
            const double *ha = sx_result_hinge(a, ia, p);
            const double *hb = sx_result_hinge(b, ib, p);
            for (int f = 2 * g; f < 2 * g + 2; f++) {
                double d = fabs(hb[f] - ha[f]);
                if (d > e[q]) {
                    e[q] = d;
                    where[q] = p * SX_HINGE_FIELDS + f;
                }
                mag[q] = fmax(mag[q], fmax(fabs(ha[f]), fabs(hb[f])));
            }
        }
    }
    int q = SX_COMPARE_Q_FORCE;
    e[q] = mag[q] = 0.0;
    where[q] = 0;
    for (int j = 0; j < topo->joint_count; j++) {
        const double *fa = sx_result_force(a, ia, j);
        const double *fb = sx_result_force(b, ib, j);
        double d = hypot(fb[0] - fa[0], fb[1] - fa[1]);
        if (d > e[q]) {
            e[q] = d;
            where[q] = j;
        }
        mag[q] = fmax(mag[q], fmax(hypot(fa[0], fa[1]), hypot(fb[0], fb[1])));
    }
    e[SX_COMPARE_Q_DRIVE] = fabs(b->drive_force[ib] - a->drive_force[ia]);
    mag[SX_COMPARE_Q_DRIVE] = fmax(fabs(a->drive_force[ia]), fabs(b->drive_force[ib]));
    const double *wa = sx_result_base(a, ia), *wb = sx_result_base(b, ib);
    e[SX_COMPARE_Q_BASE_FORCE] = hypot(wb[SX_BASE_FX] - wa[SX_BASE_FX], wb[SX_BASE_FY] - wa[SX_BASE_FY]);
    mag[SX_COMPARE_Q_BASE_FORCE] = fmax(hypot(wa[SX_BASE_FX], wa[SX_BASE_FY]),
                                        hypot(wb[SX_BASE_FX], wb[SX_BASE_FY]));
    e[SX_COMPARE_Q_BASE_MOMENT] = fabs(wb[SX_BASE_MZ] - wa[SX_BASE_MZ]);
    mag[SX_COMPARE_Q_BASE_MOMENT] = fmax(fabs(wa[SX_BASE_MZ]), fabs(wb[SX_BASE_MZ]));
    for (q = SX_COMPARE_Q_DRIVE; q < SX_COMPARE_Q_COUNT; q++) {
        where[q] = 0;
    }
}

static void where_name(const sx_topology *topo, int q, int where, char *buf, size_t len)
{
    if (q >= SX_COMPARE_Q_POSITION && q <= SX_COMPARE_Q_ACCELERATION) {
        snprintf(buf, len, "%s_%s", topo->points[where / SX_HINGE_FIELDS].name,
                 sx_hinge_field_names[where % SX_HINGE_FIELDS]);
    } else if (q == SX_COMPARE_Q_FORCE) {
        snprintf(buf, len, "%s", topo->joints[where].name);
    } else {
        snprintf(buf, len, "%s", quantity_names[q]);
    }
}

/* Match rows of a (reference) and b (model) with the diff engine. */
static sx_status match(const sx_result *a, const sx_result *b, const sx_topology *topo,
                       sx_compare_diff **d, char *err, size_t errlen)
{
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.columns = "theta";
    return sx_compare_diff_results(a, b, topo, &opt, d, err, errlen);
}

/* Per-quantity errors of b against a over the matched rows; optional per-joint
 * maxima (joint_max_abs[joint_count]) and per-joint detail. */
static void errors_over_run(const sx_result *a, const sx_result *b, const sx_topology *topo,
                            const sx_compare_diff *d, size_t pairs,
                            sx_compare_error err[SX_COMPARE_Q_COUNT], double *joint_max_abs,
                            sx_compare_joint_error *joints)
{
    memset(err, 0, SX_COMPARE_Q_COUNT * sizeof err[0]);
    int where_max[SX_COMPARE_Q_COUNT] = {0};
    for (int j = 0; joints != NULL && j < topo->joint_count; j++) {
        memset(&joints[j], 0, sizeof joints[j]);
        snprintf(joints[j].joint, sizeof joints[j].joint, "%s", topo->joints[j].name);
    }
    for (int j = 0; joint_max_abs != NULL && j < topo->joint_count; j++) {
        joint_max_abs[j] = 0.0;
    }
    for (size_t k = 0; k < pairs; k++) {
        size_t ia = d->pair_a[k], ib = d->pair_b[k];
        double e[SX_COMPARE_Q_COUNT], mag[SX_COMPARE_Q_COUNT];
        int where[SX_COMPARE_Q_COUNT];
        pair_errors(a, ia, b, ib, topo, e, mag, where);
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            if (k == 0 || e[q] > err[q].max_abs) {
                err[q].max_abs = e[q];
                err[q].t = a->t[ia];
                err[q].theta = a->theta[ia];
                where_max[q] = where[q];
            }
            err[q].peak = fmax(err[q].peak, mag[q]);
        }
        for (int j = 0; j < topo->joint_count; j++) {
            const double *fa = sx_result_force(a, ia, j);
            const double *fb = sx_result_force(b, ib, j);
            double dj = hypot(fb[0] - fa[0], fb[1] - fa[1]);
            double mj = fmax(hypot(fa[0], fa[1]), hypot(fb[0], fb[1]));
            if (joint_max_abs != NULL) {
                joint_max_abs[j] = fmax(joint_max_abs[j], dj);
            }
            if (joints != NULL) {
                if (k == 0 || dj > joints[j].max_abs) {
                    joints[j].max_abs = dj;
                    joints[j].t = a->t[ia];
                    joints[j].theta = a->theta[ia];
                }
                joints[j].peak = fmax(joints[j].peak, mj);
                if (k == d->matched - 1) {
                    joints[j].stop_err = dj;
                }
            }
        }
    }
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        err[q].rel = err[q].peak > 0.0 ? err[q].max_abs / err[q].peak : 0.0;
        where_name(topo, q, where_max[q], err[q].where, sizeof err[q].where);
    }
    for (int j = 0; joints != NULL && j < topo->joint_count; j++) {
        joints[j].rel = joints[j].peak > 0.0 ? joints[j].max_abs / joints[j].peak : 0.0;
    }
}

/* Errors binned by the reference theta over [min, max] of the run. */
static void theta_bins(const sx_result *a, const sx_result *b, const sx_topology *topo,
                       const sx_compare_diff *d, sx_compare_theta_bin *bins)
{
    double lo = a->theta[0], hi = a->theta[0];
    for (size_t k = 0; k < a->rows; k++) {
        lo = fmin(lo, a->theta[k]);
        hi = fmax(hi, a->theta[k]);
    }
    double width = (hi - lo) / SX_COMPARE_THETA_BINS;
    for (int i = 0; i < SX_COMPARE_THETA_BINS; i++) {
        memset(&bins[i], 0, sizeof bins[i]);
        bins[i].theta_lo = lo + i * width;
        bins[i].theta_hi = i == SX_COMPARE_THETA_BINS - 1 ? hi : lo + (i + 1) * width;
    }
    for (size_t k = 0; k < d->matched; k++) {
        size_t ia = d->pair_a[k], ib = d->pair_b[k];
        int i = width > 0.0 ? (int)((a->theta[ia] - lo) / width) : 0;
        i = i < 0 ? 0 : (i >= SX_COMPARE_THETA_BINS ? SX_COMPARE_THETA_BINS - 1 : i);
        double e[SX_COMPARE_Q_COUNT], mag[SX_COMPARE_Q_COUNT];
        int where[SX_COMPARE_Q_COUNT];
        pair_errors(a, ia, b, ib, topo, e, mag, where);
        bins[i].rows++;
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            bins[i].err[q] = fmax(bins[i].err[q], e[q]);
            bins[i].peak[q] = fmax(bins[i].peak[q], mag[q]);
        }
    }
}

static double observed_order(double coarse, double fine, double ratio)
{
    if (!(coarse > 0.0) || !(fine > 0.0)) {
        return NAN;
    }
    return log(coarse / fine) / log(ratio);
}

static sx_status check_ladder(const sx_case *c, const sx_compare_study_options *opt, char *err,
                              size_t errlen)
{
    if (opt->dt_count < 1 || opt->dt_count > SX_COMPARE_MAX_LEVELS) {
        snprintf(err, errlen, "--dt: expected 1 to %d time steps, got %zu", SX_COMPARE_MAX_LEVELS,
                 opt->dt_count);
        return SX_ERR_INPUT;
    }
    for (size_t k = 0; k < opt->dt_count; k++) {
        double dt = opt->dt[k];
        sx_status st = sx_odesim_dt_check(c, dt, err, errlen); /* the rule of `ode` too */
        if (st != SX_OK) {
            return st;
        }
        if (k > 0 && !(dt < opt->dt[k - 1])) {
            snprintf(err, errlen, "--dt: expected decreasing time steps, got %g after %g", dt,
                     opt->dt[k - 1]);
            return SX_ERR_INPUT;
        }
    }
    return SX_OK;
}

sx_status sx_compare_json_write(const cJSON *json, const char *dir, const char *name,
                                char *err, size_t errlen)
{
    char *text = json != NULL ? cJSON_Print(json) : NULL;
    size_t len = text != NULL ? strlen(text) : 0;
    char *line = text != NULL ? realloc(text, len + 2) : NULL;
    if (line == NULL) {
        cJSON_free(text);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    line[len] = '\n';
    line[len + 1] = '\0';
    sx_status st = sx_write_file_atomic(dir, name, line, err, errlen);
    free(line);
    return st;
}

sx_status sx_compare_run_write(const sx_case *c, const sx_topology *topo, const sx_result *r,
                           const sx_compare_run_info *info, cJSON *summary,
                           const sx_compare_study_options *opt, char *err, size_t errlen)
{
    if (opt->output_dir == NULL) {
        cJSON_Delete(summary);
        return SX_OK;
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/%s", opt->output_dir, info->label);
    sx_status st = sx_result_write(r, topo, dir, err, errlen);
    if (st == SX_OK && summary != NULL && opt->decorate_summary != NULL) {
        opt->decorate_summary(summary, c, r);
    }
    if (st == SX_OK) {
        st = sx_compare_json_write(summary, dir, SX_SUMMARY_FILE, err, errlen);
    }
    cJSON_Delete(summary);
    return st;
}

/* One progress line for a finished run. */
static void progress_line(const sx_compare_study_options *opt, const sx_compare_run_info *info)
{
    if (opt->progress == NULL) {
        return;
    }
    char dt[32] = "reference";
    if (info->dt > 0.0) {
        snprintf(dt, sizeof dt, "dt %g s", info->dt);
    }
    fprintf(opt->progress, "compare: %-16s %-15s %9ld steps %8.2f s\n", info->label, dt,
            info->steps, info->wall_time);
    fflush(opt->progress);
}

static void add_check(sx_compare_study *s, const char *name, double value, double limit,
                      int larger_is_better, const char *detail)
{
    if (isnan(limit) || s->check_count >= sizeof s->checks / sizeof s->checks[0]) {
        return;
    }
    sx_compare_check *k = &s->checks[s->check_count++];
    char copy[sizeof k->detail]; /* detail may point into *s itself */
    snprintf(copy, sizeof copy, "%s", detail ? detail : "");
    snprintf(k->name, sizeof k->name, "%s", name);
    memcpy(k->detail, copy, sizeof copy);
    k->value = value;
    k->limit = limit;
    k->pass = larger_is_better ? value >= limit : value <= limit;
    if (!k->pass) {
        s->pass = 0;
    }
}

static void verdict(sx_compare_study *s)
{
    const struct sx_case_tolerances *tol = &s->mech.tolerances;
    const sx_compare_level *fin = &s->levels[s->level_count - 1];
    s->pass = 1;
    s->check_count = 0;
    static const char *const keys[] = {"theta_rel",        "omega_rel",   "delta_rel",
                                       "position_rel",     "velocity_rel", "acceleration_rel",
                                       "force_rel",        "drive_rel",   "base_force_rel",
                                       "base_moment_rel"};
    const double limits[] = {tol->theta_rel,      tol->omega_rel,        tol->delta_rel,
                             tol->position_rel,   tol->velocity_rel,     tol->acceleration_rel,
                             tol->force_rel,      tol->drive_rel,        tol->base_force_rel,
                             tol->base_moment_rel};
    _Static_assert(sizeof keys / sizeof keys[0] == SX_COMPARE_Q_COUNT, "a key per quantity");
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        add_check(s, keys[q], fin->err[q].rel, limits[q], 0, fin->err[q].where);
    }
    add_check(s, "stop_time_abs", fabs(fin->stop_time_err), tol->stop_time_abs, 0, "t_stop");
    if (!isnan(tol->order_min)) {
        double worst = NAN;
        char detail[64] = "needs two time steps";
        if (s->level_count >= 2) {
            size_t k = s->level_count - 2;
            worst = s->order_grid[k][SX_COMPARE_Q_THETA];
            snprintf(detail, sizeof detail, "theta (grid)");
            for (int j = 0; j < s->topo->joint_count; j++) {
                double p = s->joint_order_grid[k * (size_t)s->topo->joint_count + (size_t)j];
                if (!(p >= worst)) { /* NaN counts as the worst */
                    worst = p;
                    snprintf(detail, sizeof detail, "force %s (grid)", s->topo->joints[j].name);
                }
            }
        }
        add_check(s, "order_min", isnan(worst) ? -INFINITY : worst, tol->order_min, 1, detail);
    }
}

sx_status sx_compare_study_run(const sx_case *c, const sx_compare_study_options *opt,
                               sx_compare_study **out, char *err, size_t errlen)
{
    *out = NULL;
    double t_start = sx_compare_seconds();
    sx_status st = check_ladder(c, opt, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_compare_study *s = calloc(1, sizeof *s);
    sx_result *runs[SX_COMPARE_MAX_LEVELS] = {NULL};
    sx_compare_worker job = {-1, -1};
    size_t child_level = (size_t)-1;
    if (s == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    s->mech = *c;
    s->ladder = opt->ladder;
    s->level_count = opt->dt_count;
    s->topo = sx_topology_create(c->units);
    s->reference_result = s->topo ? sx_result_create(s->topo) : NULL;
    size_t nj = s->topo ? (size_t)s->topo->joint_count : 0;
    s->joints = calloc(nj ? nj : 1, sizeof *s->joints);
    s->joint_order = calloc(nj * opt->dt_count + 1, sizeof *s->joint_order);
    s->joint_order_grid = calloc(nj * opt->dt_count + 1, sizeof *s->joint_order_grid);
    if (s->reference_result == NULL || s->joints == NULL || s->joint_order == NULL ||
        s->joint_order_grid == NULL) {
        snprintf(err, errlen, "out of memory");
        st = SX_ERR_NOMEM;
        goto fail;
    }
    if (opt->jobs >= 2 && opt->output_dir != NULL && opt->dt_count >= 2) {
        child_level = opt->dt_count - 1;
        st = sx_compare_worker_start(c, s->topo, opt, child_level, &job, err, errlen);
        if (st != SX_OK) {
            goto fail;
        }
    }
    cJSON *summary = NULL;
    st = sx_compare_model_reference(c, s->topo, s->reference_result, &s->reference, &summary,
                                    err, errlen);
    if (st != SX_OK) {
        goto fail;
    }
    progress_line(opt, &s->reference);
    st = sx_compare_run_write(c, s->topo, s->reference_result, &s->reference, summary, opt, err, errlen);
    if (st != SX_OK) {
        goto fail;
    }
    for (size_t k = 0; k < opt->dt_count; k++) {
        sx_compare_level *lv = &s->levels[k];
        runs[k] = sx_result_create(s->topo);
        lv->joint_max_abs = calloc(nj, sizeof *lv->joint_max_abs);
        lv->joint_max_abs_grid = calloc(nj, sizeof *lv->joint_max_abs_grid);
        if (runs[k] == NULL || lv->joint_max_abs == NULL || lv->joint_max_abs_grid == NULL) {
            snprintf(err, errlen, "out of memory");
            st = SX_ERR_NOMEM;
            goto fail;
        }
        char msg[SX_ERRLEN] = "";
        if (k == child_level) {
            st = sx_compare_worker_finish(&job, opt, lv, &runs[k], err, errlen);
            if (st != SX_OK) {
                goto fail;
            }
        } else {
            summary = NULL;
            st = sx_compare_model_ladder(opt->ladder, c, s->topo, opt->dt[k], runs[k], &lv->run,
                                         &summary, msg, sizeof msg);
            if (st != SX_OK) {
                snprintf(err, errlen, "%s at dt = %g s: %s", lv->run.label, opt->dt[k], msg);
                goto fail;
            }
            st = sx_compare_run_write(c, s->topo, runs[k], &lv->run, summary, opt, err, errlen);
            if (st != SX_OK) {
                goto fail;
            }
        }
        progress_line(opt, &lv->run);
        if (sx_interrupted()) { /* between runs (a run itself polls every step) */
            snprintf(err, errlen, "interrupted by signal %d after %s", sx_interrupted(),
                     lv->run.label);
            st = SX_ERR_INTERRUPTED;
            goto fail;
        }
        sx_compare_diff *d = NULL;
        st = match(s->reference_result, runs[k], s->topo, &d, msg, sizeof msg);
        if (st != SX_OK) {
            snprintf(err, errlen, "%s vs analytic: %s", lv->run.label, msg);
            goto fail;
        }
        int finest = k == opt->dt_count - 1;
        errors_over_run(s->reference_result, runs[k], s->topo, d, d->matched, lv->err,
                        lv->joint_max_abs, finest ? s->joints : NULL);
        errors_over_run(s->reference_result, runs[k], s->topo, d, d->matched - 1, lv->err_grid,
                        lv->joint_max_abs_grid, NULL);
        {
            double e[SX_COMPARE_Q_COUNT], mag[SX_COMPARE_Q_COUNT];
            int where[SX_COMPARE_Q_COUNT];
            pair_errors(s->reference_result, d->pair_a[d->matched - 1], runs[k],
                        d->pair_b[d->matched - 1], s->topo, e, mag, where);
            memcpy(lv->stop_err, e, sizeof e);
        }
        lv->stop_time_err = lv->run.t_stop - s->reference.t_stop;
        if (finest) {
            theta_bins(s->reference_result, runs[k], s->topo, d, s->bins);
        }
        sx_compare_diff_destroy(d);
    }
    /* Convergence between successive rungs. */
    for (size_t k = 0; k < SX_COMPARE_MAX_LEVELS; k++) {
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            s->order[k][q] = s->order_grid[k][q] = NAN;
        }
    }
    for (size_t k = 0; k + 1 < s->level_count; k++) {
        double ratio = opt->dt[k] / opt->dt[k + 1];
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            s->order[k][q] =
                observed_order(s->levels[k].err[q].max_abs, s->levels[k + 1].err[q].max_abs, ratio);
            s->order_grid[k][q] = observed_order(s->levels[k].err_grid[q].max_abs,
                                                 s->levels[k + 1].err_grid[q].max_abs, ratio);
        }
        for (size_t j = 0; j < nj; j++) {
            s->joint_order[k * nj + j] = observed_order(s->levels[k].joint_max_abs[j],
                                                        s->levels[k + 1].joint_max_abs[j], ratio);
            s->joint_order_grid[k * nj + j] =
                observed_order(s->levels[k].joint_max_abs_grid[j],
                               s->levels[k + 1].joint_max_abs_grid[j], ratio);
        }
    }
    /* Richardson from the model alone. */
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        s->richardson[q] = s->richardson_order[q] = NAN;
    }
    if (s->level_count >= 2) {
        size_t n = s->level_count;
        sx_compare_error e1[SX_COMPARE_Q_COUNT], e2[SX_COMPARE_Q_COUNT];
        sx_compare_diff *d = NULL;
        char msg[SX_ERRLEN];
        st = match(runs[n - 2], runs[n - 1], s->topo, &d, msg, sizeof msg);
        if (st == SX_OK) {
            errors_over_run(runs[n - 2], runs[n - 1], s->topo, d, d->matched - 1, e1, NULL, NULL);
            sx_compare_diff_destroy(d);
            d = NULL;
            int have_e2 = 0;
            if (n >= 3 && match(runs[n - 3], runs[n - 2], s->topo, &d, msg, sizeof msg) == SX_OK) {
                errors_over_run(runs[n - 3], runs[n - 2], s->topo, d, d->matched - 1, e2, NULL,
                                NULL);
                sx_compare_diff_destroy(d);
                have_e2 = 1;
            }
            double r1 = opt->dt[n - 2] / opt->dt[n - 1];
            for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
                double p = have_e2 ? observed_order(e2[q].max_abs, e1[q].max_abs,
                                                    opt->dt[n - 3] / opt->dt[n - 2])
                                   : s->order_grid[n - 2][q];
                s->richardson_order[q] = p;
                double denom = pow(r1, p) - 1.0;
                s->richardson[q] = (isfinite(p) && denom > 0.0) ? e1[q].max_abs / denom : NAN;
            }
        }
        st = SX_OK; /* a failed model-vs-model match leaves the estimate NaN */
    }
    verdict(s);
    s->finest_result = runs[s->level_count - 1];
    runs[s->level_count - 1] = NULL;
    for (size_t k = 0; k < SX_COMPARE_MAX_LEVELS; k++) {
        sx_result_destroy(runs[k]);
    }
    s->wall_time = sx_compare_seconds() - t_start;
    *out = s;
    return SX_OK;
fail:
    sx_compare_worker_stop(&job);
    for (size_t k = 0; k < SX_COMPARE_MAX_LEVELS; k++) {
        sx_result_destroy(runs[k]);
    }
    sx_compare_study_destroy(s);
    return st;
}
