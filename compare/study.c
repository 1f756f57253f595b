/* study.c -- the dt-ladder study: reference, ladder runs, error and convergence
 * tables, per-joint errors, theta bins and the verdict. */
#include "study_internal.h"
#include "models.h"
#include "diff_internal.h"

#if SX_HAVE_ODE
#include "odesim.h"
#endif

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
    for (size_t e = 0; e < SX_COMPARE_MAX_ENGINES + 1; e++) {
        sx_result_destroy(s->engine_results[e]);
    }
    sx_topology_destroy(s->topo);
    free(s->external_notes);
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
        e[q] = NAN; /* stays NaN when the columns are absent (NaN) in a run */
        mag[q] = 0.0;
        where[q] = 0;
        for (int p = 0; p < topo->point_count; p++) {
            const double *ha = sx_result_hinge(a, ia, p);
            const double *hb = sx_result_hinge(b, ib, p);
            for (int f = 2 * g; f < 2 * g + 2; f++) {
                double d = fabs(hb[f] - ha[f]);
                if (!isnan(d) && (isnan(e[q]) || d > e[q])) {
                    e[q] = d;
                    where[q] = p * SX_HINGE_FIELDS + f;
                }
                mag[q] = fmax(mag[q], fmax(fabs(ha[f]), fabs(hb[f])));
            }
        }
    }
    int q = SX_COMPARE_Q_FORCE;
    e[q] = NAN;
    mag[q] = 0.0;
    where[q] = 0;
    for (int j = 0; j < topo->joint_count; j++) {
        const double *fa = sx_result_force(a, ia, j);
        const double *fb = sx_result_force(b, ib, j);
        double d = hypot(fb[0] - fa[0], fb[1] - fa[1]);
        if (!isnan(d) && (isnan(e[q]) || d > e[q])) {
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
        snprintf(buf, len, "%s", sx_compare_quantity_name(q));
    }
}

/* Rows of b (a model) paired with rows of a (the reference) by the diff's row matching
 * (sx_compare_match_rows) in subset mode with both stop rows flagged: a may have rows b
 * lacks (an engine sampled coarser than the sample interval), a row of b between a's
 * rows without a partner is a grid mismatch, b's rows after a's stop are left out, the
 * last rows (the stop instants) are the last pair. Only t is read, so a run's absent
 * (NaN) columns do not stop it. The pairs go into a diff structure (pair_a, pair_b,
 * matched) for errors_over_run. */
static sx_status match(const sx_result *a, const sx_result *b, const sx_topology *topo,
                       sx_compare_diff **out, char *err, size_t errlen)
{
    *out = NULL;
    if (a->rows < 1 || b->rows < 1 || a->joint_count != b->joint_count ||
        a->joint_count != topo->joint_count) {
        snprintf(err, errlen, "the runs have no rows or another chain (%d and %d joints)",
                 a->joint_count, b->joint_count);
        return SX_ERR_INPUT;
    }
    sx_compare_diff *d = calloc(1, sizeof *d);
    if (d == NULL) {
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_compare_diff_options opt;
    sx_compare_diff_default_options(&opt);
    opt.subset = 1; /* time_tol 1e-9 s, every column (t_stop: rows after a's stop allowed) */
    const sx_compare_input ia = {.result = a, .has_stop_row = 1, .label = "run A"};
    const sx_compare_input ib = {.result = b, .has_stop_row = 1, .label = "run B"};
    sx_status st = sx_compare_match_rows(&ia, &ib, &opt, d, err, errlen);
    if (st != SX_OK) {
        sx_compare_diff_destroy(d);
        return st;
    }
    d->rows_a = a->rows;
    d->rows_b = b->rows;
    *out = d;
    return SX_OK;
}

/* Per-quantity errors of b against a over the matched rows; optional per-joint
 * maxima (joint_max_abs[joint_count]) and per-joint detail. A quantity absent (NaN)
 * in a run is skipped row by row; absent throughout, its error is NaN ("n/a"). */
static void errors_over_run(const sx_result *a, const sx_result *b, const sx_topology *topo,
                            const sx_compare_diff *d, size_t pairs,
                            sx_compare_error err[SX_COMPARE_Q_COUNT], double *joint_max_abs,
                            sx_compare_joint_error *joints, const double *scales)
{
    memset(err, 0, SX_COMPARE_Q_COUNT * sizeof err[0]);
    double ref_peak[SX_COMPARE_Q_COUNT] = {0};
    int where_max[SX_COMPARE_Q_COUNT] = {0};
    int seen[SX_COMPARE_Q_COUNT] = {0};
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
        if (scales != NULL) { /* a's own magnitudes: is the reference zero? */
            double ea[SX_COMPARE_Q_COUNT], ma[SX_COMPARE_Q_COUNT];
            int wa[SX_COMPARE_Q_COUNT];
            pair_errors(a, ia, a, ia, topo, ea, ma, wa);
            for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
                ref_peak[q] = fmax(ref_peak[q], ma[q]);
            }
        }
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            if (!isnan(e[q]) && (!seen[q] || e[q] > err[q].max_abs)) {
                seen[q] = 1;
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
        err[q].scale = err[q].peak;
        if (scales != NULL && scales[q] > 0.0 && ref_peak[q] <= SX_COMPARE_ROUNDING * scales[q]) {
            /* zero in the reference (at rest): relative to the case's scale, not to the
             * other run's rounding noise (which made rel 1 exactly) */
            err[q].zero_ref = 1;
            err[q].scale = scales[q];
        }
        err[q].rel = err[q].scale > 0.0 ? err[q].max_abs / err[q].scale : 0.0;
        where_name(topo, q, where_max[q], err[q].where, sizeof err[q].where);
        if (!seen[q]) {
            err[q].max_abs = err[q].rel = err[q].t = err[q].theta = NAN;
            snprintf(err[q].where, sizeof err[q].where, "n/a");
        }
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

void sx_compare_quantity_scales(const sx_result *r, const sx_topology *topo, double pole_mass,
                                double scale[])
{
    double length = 0.0, force = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        double e[SX_COMPARE_Q_COUNT], mag[SX_COMPARE_Q_COUNT];
        int where[SX_COMPARE_Q_COUNT];
        pair_errors(r, k, r, k, topo, e, mag, where);
        length = fmax(length, mag[SX_COMPARE_Q_POSITION]);
        force = fmax(force, fmax(mag[SX_COMPARE_Q_FORCE],
                                 fmax(mag[SX_COMPARE_Q_DRIVE], mag[SX_COMPARE_Q_BASE_FORCE])));
    }
    double accel = pole_mass > 0.0 ? force / pole_mass : 0.0;
    int ok = length > 0.0 && accel > 0.0 && isfinite(accel) && isfinite(length);
    scale[SX_COMPARE_Q_THETA] = 3.14159265358979323846;
    scale[SX_COMPARE_Q_OMEGA] = ok ? sqrt(accel / length) : 0.0;
    scale[SX_COMPARE_Q_DELTA] = ok ? accel / length : 0.0;
    scale[SX_COMPARE_Q_POSITION] = isfinite(length) ? length : 0.0;
    scale[SX_COMPARE_Q_VELOCITY] = ok ? sqrt(accel * length) : 0.0;
    scale[SX_COMPARE_Q_ACCELERATION] = ok ? accel : 0.0;
    scale[SX_COMPARE_Q_FORCE] = scale[SX_COMPARE_Q_DRIVE] = scale[SX_COMPARE_Q_BASE_FORCE] =
        isfinite(force) ? force : 0.0;
    scale[SX_COMPARE_Q_BASE_MOMENT] = ok ? force * length : 0.0;
}

static double observed_order(double coarse, double fine, double ratio)
{
    if (!(coarse > 0.0) || !(fine > 0.0)) {
        return NAN;
    }
    return log(coarse / fine) / log(ratio);
}

/* One progress line for a finished run (a reused one: its own figures, "reused"). */
static void progress_line(FILE *out, const sx_compare_run_info *info, const char *setting,
                          int reused)
{
    if (out == NULL) {
        return;
    }
    fprintf(out, "compare: %-24s %-15s %9ld steps %8.2f s%s\n", info->label, setting,
            info->steps, info->wall_time_s, reused ? " reused" : "");
    fflush(out);
}

/* "dt 0.001 s" or "acc 1e-08" of a job. */
static void setting_text(const sx_compare_job *job, char *buf, size_t len)
{
    if (job->engine->fixed_step) {
        snprintf(buf, len, "dt %g s", job->rung.setting);
    } else {
        snprintf(buf, len, "acc %g", job->rung.setting);
    }
}

static void job_done(const sx_compare_job *job, const sx_compare_study_options *opt)
{
    if (job->status == SX_OK) {
        char setting[32];
        setting_text(job, setting, sizeof setting);
        progress_line(opt->progress, &job->info, setting, job->reused);
    }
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
    if (s->external_uncovered > 0) { /* what the --external run does not cover: no pass */
        char what[64];
        snprintf(what, sizeof what, "reference rows after its end t = %.6g s",
                 s->external_end);
        add_check(s, "external_span", (double)s->external_uncovered, 0.0, 0, what);
    }
    if (!isnan(tol->order_min)) {
        /* theta and every joint force between the two finest dt; an order at rounding
         * (the finer error within SX_COMPARE_ROUNDING of its scale) is no number and
         * holds (the model is the reference to rounding); a missing one fails */
        double worst = INFINITY;
        int measured = 0, missing = 0;
        char detail[64] = "needs two time steps";
        if (s->level_count >= 2) {
            size_t k = s->level_count - 2;
            size_t nj = (size_t)s->topo->joint_count;
            double fscale = fin->err[SX_COMPARE_Q_FORCE].scale;
            snprintf(detail, sizeof detail, "theta, forces at rounding");
            if (!s->order_grid_rounding[k][SX_COMPARE_Q_THETA]) {
                worst = s->order_grid[k][SX_COMPARE_Q_THETA];
                measured = 1;
                missing = isnan(worst);
                snprintf(detail, sizeof detail, "theta (grid)");
            }
            for (size_t j = 0; j < nj; j++) {
                double p = s->joint_order_grid[k * nj + j];
                if (isnan(p) && fin->joint_max_abs_grid[j] <= SX_COMPARE_ROUNDING * fscale) {
                    continue; /* at rounding */
                }
                if (!measured || !(p >= worst)) { /* NaN counts as the worst */
                    worst = p;
                    missing = missing || isnan(p);
                    snprintf(detail, sizeof detail, "force %s (grid)", s->topo->joints[j].name);
                }
                measured = 1;
            }
        }
        if (s->level_count < 2 || missing) { /* not measured: the check cannot hold */
            add_check(s, "order_min", NAN, tol->order_min, 1, detail);
        } else if (!measured) {
            add_check(s, "order_min", NAN, tol->order_min, 1, detail);
            s->checks[s->check_count - 1].pass = 1; /* exact to rounding: holds */
        } else {
            add_check(s, "order_min", worst, tol->order_min, 1, detail);
        }
        /* a ladder that stops converging (theta or the force) fails it too, wherever along
         * the ladder the floor starts */
        for (size_t f = 0; s->level_count >= 2 && f < s->floor_count; f++) {
            const sx_compare_floor *fl = &s->floors[f];
            if (fl->engine == 0 &&
                (fl->quantity == SX_COMPARE_Q_THETA || fl->quantity == SX_COMPARE_Q_FORCE)) {
                char what[64];
                snprintf(what, sizeof what, "%s floor %.2g below dt %g",
                         sx_compare_quantity_name((sx_compare_quantity)fl->quantity),
                         fl->err_floor, fl->setting);
                add_check(s, "order_floor", fl->order, SX_COMPARE_FLOOR_ORDER, 1, what);
            }
        }
    }
    /* the verdict is the checks' (an order at rounding holds although its NaN value failed
     * the comparison in add_check) */
    s->pass = 1;
    for (size_t c = 0; c < s->check_count; c++) {
        s->pass = s->pass && s->checks[c].pass;
    }
}

/* The engines of the study: opt's list (or the default list), each with its ladder and
 * whether a refusal is an error (named by the user, or given a ladder). */
typedef struct engine_plan {
    const sx_compare_engine *engine;
    int explicit_;
    size_t count;
    sx_compare_rung rungs[SX_COMPARE_MAX_LEVELS];
} engine_plan;

static void known_engines(char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t k = 0; k < sx_compare_engine_count; k++) {
        size_t n = strlen(buf);
        snprintf(buf + n, len - n, "%s%s", k ? ", " : "", sx_compare_engines[k].name);
    }
}

static sx_status plan_ladder(const sx_case *c, const sx_compare_study_options *opt,
                             engine_plan *p, int primary, char *err, size_t errlen)
{
    const sx_compare_engine *e = p->engine;
    const sx_compare_ladder_spec *spec = NULL;
    for (size_t k = 0; k < opt->ladder_count; k++) {
        if (strcmp(opt->ladders[k].engine, e->name) == 0) {
            spec = &opt->ladders[k];
        }
    }
    const char *what = "--dt";
    if (spec != NULL) {
        p->explicit_ = 1; /* the user's ladder: a refusal is the user's error */
        p->count = spec->count;
        memcpy(p->rungs, spec->rungs, sizeof p->rungs);
        what = "--ladder";
        for (size_t k = 0; k < p->count; k++) {
            if (p->rungs[k].variant[0] == '\0') { /* no VARIANT: the main one */
                snprintf(p->rungs[k].variant, sizeof p->rungs[k].variant, "%s", e->main_variant);
            }
        }
    } else if (strcmp(e->name, "ode") == 0 || strcmp(e->name, "rk4") == 0) {
        p->count = opt->dt_count;
        for (size_t k = 0; k < opt->dt_count && k < SX_COMPARE_MAX_LEVELS; k++) {
            snprintf(p->rungs[k].variant, sizeof p->rungs[k].variant, "%s", e->main_variant);
            p->rungs[k].setting = opt->dt[k];
        }
    } else {
        /* the default ladder; the primary's is its convergence study: its main variant
         * alone (MuJoCo's one run at its defaults joins only as a second engine) */
        p->count = 0;
        for (size_t k = 0; k < e->rung_count; k++) {
            if (!primary || strcmp(e->rungs[k].variant, e->main_variant) == 0) {
                p->rungs[p->count++] = e->rungs[k];
            }
        }
        what = "--ladder";
    }
    if (p->count < 1 || p->count > SX_COMPARE_MAX_LEVELS) {
        snprintf(err, errlen, "%s: expected 1 to %d time steps, got %zu", what,
                 SX_COMPARE_MAX_LEVELS, p->count);
        return SX_ERR_INPUT;
    }
    for (size_t k = 0; k < p->count; k++) {
        const sx_compare_rung *r = &p->rungs[k];
        if (!(r->setting > 0.0) || !isfinite(r->setting)) {
            snprintf(err, errlen, "%s: %s: expected positive settings, got %g", what, e->name,
                     r->setting);
            return SX_ERR_INPUT;
        }
#if SX_HAVE_ODE
        if (e->fixed_step) {
            sx_status st = sx_odesim_dt_check(c, r->setting, err, errlen); /* `ode`'s rule */
            if (st != SX_OK) {
                return st;
            }
        }
#else
        if (e->fixed_step) { /* `ode`'s rule without ODE: odesim.h's SX_ODESIM_MAX_STEPS 1e9 */
            sx_status st = sx_fixed_step_check(c, r->setting, 1e9, err, errlen);
            if (st != SX_OK) {
                return st;
            }
        }
#endif
        if (e->run == sx_compare_engine_linkage) { /* bad input before anything runs */
            sx_status st = sx_compare_linkage_rung_check(r->variant, r->setting, err, errlen);
            if (st != SX_OK) {
                return st;
            }
        }
        for (size_t i = 0; i < k; i++) {
            if (p->rungs[i].setting == r->setting && strcmp(p->rungs[i].variant, r->variant) == 0) {
                snprintf(err, errlen, "%s: %s: %s %g twice", what, e->name, r->variant,
                         r->setting);
                return SX_ERR_INPUT;
            }
        }
        if (primary && k > 0 && !(r->setting < p->rungs[k - 1].setting)) {
            /* the primary's ladder: the convergence study */
            snprintf(err, errlen, "%s: expected decreasing %s, got %g after %g", what,
                     e->fixed_step ? "time steps" : "settings", r->setting,
                     p->rungs[k - 1].setting);
            return SX_ERR_INPUT;
        }
    }
    return SX_OK;
}

/* The default list's primary: its first engine, but on a case with units of their own
 * (the reference is the general IC solver, sx_compare_reference_name) the general solver
 * itself, the one model of the registry known to build them: moved to the front, so that
 * the engines that refuse the case are skipped (listed) instead of failing the study. */
static void default_primary(const sx_case *c, engine_plan *plan, size_t count)
{
    if (strcmp(sx_compare_reference_name(c), "linkage") != 0) {
        return;
    }
    for (size_t k = 1; k < count; k++) {
        if (strcmp(plan[k].engine->name, "linkage") == 0) {
            const engine_plan p = plan[k];
            memmove(&plan[1], &plan[0], k * sizeof plan[0]);
            plan[0] = p;
            return;
        }
    }
}

static sx_status plan_engines(const sx_case *c, const sx_compare_study_options *opt,
                              engine_plan *plan, size_t *count, char *err, size_t errlen)
{
    *count = 0;
    if (opt->engine_count > SX_COMPARE_MAX_ENGINES) {
        snprintf(err, errlen, "--engines: at most %d engines", SX_COMPARE_MAX_ENGINES);
        return SX_ERR_INPUT;
    }
    if (opt->engine_count == 0 && opt->ladder == SX_COMPARE_LADDER_RK4) {
        plan[(*count)++] = (engine_plan){.engine = sx_compare_engine_find("rk4"), .explicit_ = 1};
    } else if (opt->engine_count == 0) {
        for (size_t k = 0; k < sx_compare_engine_count + opt->extra_engine_count; k++) {
            const sx_compare_engine *e = k < sx_compare_engine_count
                                             ? &sx_compare_engines[k]
                                             : &opt->extra_engines[k - sx_compare_engine_count];
            if (e->in_default_list && e->run != NULL && *count < SX_COMPARE_MAX_ENGINES) {
                plan[(*count)++] = (engine_plan){.engine = e, .explicit_ = 0};
            }
        }
        default_primary(c, plan, *count);
    }
    for (size_t k = 0; k < opt->engine_count; k++) {
        char known[256];
        known_engines(known, sizeof known);
        const sx_compare_engine *e = sx_compare_engine_find(opt->engines[k]);
        for (size_t i = 0; e == NULL && i < opt->extra_engine_count; i++) {
            if (strcmp(opt->extra_engines[i].name, opt->engines[k]) == 0) {
                e = &opt->extra_engines[i];
            }
        }
        if (e == NULL) {
            snprintf(err, errlen, "--engines: unknown engine '%s' (expected %s)", opt->engines[k],
                     known);
            return SX_ERR_INPUT;
        }
        if (e->run == NULL) {
            snprintf(err, errlen, "--engines: %s is not built into this binary", e->name);
            return SX_ERR_INPUT;
        }
        for (size_t i = 0; i < *count; i++) {
            if (plan[i].engine == e) {
                snprintf(err, errlen, "--engines: %s named twice", e->name);
                return SX_ERR_INPUT;
            }
        }
        plan[(*count)++] = (engine_plan){.engine = e, .explicit_ = opt->engines_explicit};
    }
    if (*count == 0) {
        snprintf(err, errlen, "--engines: no engine to run");
        return SX_ERR_INPUT;
    }
    for (size_t k = 0; k < opt->ladder_count; k++) {
        size_t i = 0;
        while (i < *count && strcmp(plan[i].engine->name, opt->ladders[k].engine) != 0) {
            i++;
        }
        if (i == *count) {
            snprintf(err, errlen, "--ladder: %s is not among the engines of this study",
                     opt->ladders[k].engine);
            return SX_ERR_INPUT;
        }
    }
    for (size_t k = 0; k < *count; k++) {
        sx_status st = plan_ladder(c, opt, &plan[k], k == 0, err, errlen);
        if (st != SX_OK) {
            return st;
        }
    }
    return SX_OK;
}

/* Errors of one run against the reference into lv; with joints (the primary's rungs)
 * the per-joint maxima, and at its finest rung the joint table and the theta bins. */
static sx_status level_errors(sx_compare_study *s, const sx_result *run, sx_compare_level *lv,
                              int joints, int finest, char *err, size_t errlen)
{
    sx_compare_diff *d = NULL;
    char msg[SX_ERRLEN];
    sx_status st = match(s->reference_result, run, s->topo, &d, msg, sizeof msg);
    if (st != SX_OK) {
        snprintf(err, errlen, "%s vs %s: %s", lv->run.label, s->reference.label, msg);
        return st;
    }
    errors_over_run(s->reference_result, run, s->topo, d, d->matched, lv->err,
                    joints ? lv->joint_max_abs : NULL, finest ? s->joints : NULL, s->scale);
    errors_over_run(s->reference_result, run, s->topo, d, d->matched - 1, lv->err_grid,
                    joints ? lv->joint_max_abs_grid : NULL, NULL, s->scale);
    double e[SX_COMPARE_Q_COUNT], mag[SX_COMPARE_Q_COUNT];
    int where[SX_COMPARE_Q_COUNT];
    pair_errors(s->reference_result, d->pair_a[d->matched - 1], run, d->pair_b[d->matched - 1],
                s->topo, e, mag, where);
    memcpy(lv->stop_err, e, sizeof e);
    lv->stop_time_err = lv->run.t_stop - s->reference.t_stop;
    if (finest) {
        theta_bins(s->reference_result, run, s->topo, d, s->bins);
    }
    sx_compare_diff_destroy(d);
    return SX_OK;
}

/* The foreign run's errors against ref (the reference, or an engine's finest run) on
 * common times (sx_compare_external_align): err over every compared row, err_grid
 * (may be NULL) without the stop pair, stop_err (may be NULL) n/a without one. */
static sx_status external_errors(const sx_result *ref, const sx_compare_external *x,
                                 const sx_topology *topo, sx_compare_error *err,
                                 sx_compare_error *err_grid, double *stop_err,
                                 sx_compare_alignment *al, const double *scales, char *msg,
                                 size_t len)
{
    sx_result *a = NULL, *b = NULL;
    sx_status st = sx_compare_external_align(ref, x, topo, &a, &b, al, msg, len);
    if (st != SX_OK) {
        return st;
    }
    sx_compare_diff d = {.matched = a->rows, .rows_a = a->rows, .rows_b = b->rows};
    d.pair_a = malloc((a->rows + 1) * sizeof *d.pair_a);
    d.pair_b = malloc((a->rows + 1) * sizeof *d.pair_b);
    if (d.pair_a == NULL || d.pair_b == NULL) {
        snprintf(msg, len, "out of memory");
        st = SX_ERR_NOMEM;
    }
    for (size_t k = 0; st == SX_OK && k < a->rows; k++) {
        d.pair_a[k] = d.pair_b[k] = k;
    }
    if (st == SX_OK) {
        errors_over_run(a, b, topo, &d, d.matched, err, NULL, NULL, scales);
        if (err_grid != NULL) {
            errors_over_run(a, b, topo, &d, d.matched - (size_t)al->stop_pair, err_grid, NULL,
                            NULL, scales);
        }
        double mag[SX_COMPARE_Q_COUNT];
        int where[SX_COMPARE_Q_COUNT];
        for (int q = 0; stop_err != NULL && q < SX_COMPARE_Q_COUNT; q++) {
            stop_err[q] = NAN;
        }
        if (stop_err != NULL && al->stop_pair) {
            pair_errors(a, a->rows - 1, b, b->rows - 1, topo, stop_err, mag, where);
        }
    }
    free(d.pair_a);
    free(d.pair_b);
    sx_result_destroy(a);
    sx_result_destroy(b);
    return st;
}

/* 1: the error is rounding (at most SX_COMPARE_ROUNDING times its scale; an exact 0 too). */
static int at_rounding(const sx_compare_error *e)
{
    return e->max_abs <= SX_COMPARE_ROUNDING * e->scale;
}

/* Ladders that stop converging (sx_compare_floor): for every engine's main variant
 * (settings decreasing) and every quantity on the sample grid, the first rung `from`
 * from which the error never falls below err[from] (h_fine / h_from)^FLOOR_ORDER (a
 * fixed-step ladder) or err[from] / FLOOR_FACTOR (an accuracy ladder), unless the
 * finest error is at rounding. */
static void ladder_floors(sx_compare_study *s)
{
    s->floor_count = 0;
    for (size_t e = 0; e < s->engine_count; e++) {
        const sx_compare_engine_runs *er = &s->engines[e];
        size_t idx[SX_COMPARE_MAX_LEVELS], n = 0;
        for (size_t k = 0; k < er->count; k++) {
            if (strcmp(er->rungs[k].variant, er->main_variant) == 0) {
                size_t i = n++;
                while (i > 0 && er->rungs[idx[i - 1]].setting < er->rungs[k].setting) {
                    idx[i] = idx[i - 1];
                    i--;
                }
                idx[i] = k;
            }
        }
        for (int q = 0; n >= 2 && q < SX_COMPARE_Q_COUNT; q++) {
            const sx_compare_error *last = &er->levels[idx[n - 1]].err_grid[q];
            if (!(last->max_abs > 0.0) || at_rounding(last)) {
                continue; /* absent, exact, or converged to rounding */
            }
            double h_fine = er->rungs[idx[n - 1]].setting;
            for (size_t k = 0; k + 1 < n; k++) {
                const sx_compare_error *ek = &er->levels[idx[k]].err_grid[q];
                double h = er->rungs[idx[k]].setting;
                double lowest = INFINITY;
                for (size_t j = k + 1; j < n; j++) {
                    lowest = fmin(lowest, er->levels[idx[j]].err_grid[q].max_abs);
                }
                /* fixed step: order in dt below FLOOR_ORDER; an accuracy ladder (whose
                 * error need not follow the setting at any order: Simbody's falls as
                 * accuracy^0.45 on the paper case): less than FLOOR_FACTOR in all */
                double expected = er->fixed_step
                                      ? ek->max_abs * pow(h_fine / h, SX_COMPARE_FLOOR_ORDER)
                                      : ek->max_abs / SX_COMPARE_FLOOR_FACTOR;
                if (!(ek->max_abs > 0.0) || !(lowest >= expected)) {
                    continue;
                }
                sx_compare_floor *f = &s->floors[s->floor_count++];
                f->engine = e;
                f->quantity = q;
                f->setting = h;
                f->err_floor = INFINITY;
                for (size_t j = k; j < n; j++) {
                    f->err_floor = fmin(f->err_floor, er->levels[idx[j]].err_grid[q].rel);
                }
                f->order = log(ek->max_abs / last->max_abs) / log(h / h_fine);
                break;
            }
        }
    }
}

/* Convergence between successive rungs of the primary, and Richardson from the model
 * alone. dt: the primary's settings. */
static void convergence(sx_compare_study *s, sx_result *const *runs, const double *dt)
{
    size_t nj = (size_t)s->topo->joint_count;
    for (size_t k = 0; k < SX_COMPARE_MAX_LEVELS; k++) {
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            s->order[k][q] = s->order_grid[k][q] = NAN;
        }
    }
    for (size_t k = 0; k + 1 < s->level_count; k++) {
        double ratio = dt[k] / dt[k + 1];
        const sx_compare_level *fine = &s->levels[k + 1];
        for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
            s->order_rounding[k][q] = at_rounding(&fine->err[q]);
            s->order_grid_rounding[k][q] = at_rounding(&fine->err_grid[q]);
            s->order[k][q] = s->order_rounding[k][q]
                                 ? NAN
                                 : observed_order(s->levels[k].err[q].max_abs,
                                                  fine->err[q].max_abs, ratio);
            s->order_grid[k][q] = s->order_grid_rounding[k][q]
                                      ? NAN
                                      : observed_order(s->levels[k].err_grid[q].max_abs,
                                                       fine->err_grid[q].max_abs, ratio);
        }
        /* a joint at rounding: NaN (the verdict tells it from a missing order by its
         * error against the force's scale) */
        double fscale = fine->err[SX_COMPARE_Q_FORCE].scale;
        for (size_t j = 0; j < nj; j++) {
            s->joint_order[k * nj + j] =
                fine->joint_max_abs[j] <= SX_COMPARE_ROUNDING * fscale
                    ? NAN
                    : observed_order(s->levels[k].joint_max_abs[j], fine->joint_max_abs[j], ratio);
            s->joint_order_grid[k * nj + j] =
                fine->joint_max_abs_grid[j] <= SX_COMPARE_ROUNDING * fscale
                    ? NAN
                    : observed_order(s->levels[k].joint_max_abs_grid[j],
                                     fine->joint_max_abs_grid[j], ratio);
        }
    }
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        s->richardson[q] = s->richardson_order[q] = NAN;
    }
    if (s->level_count < 2) {
        return;
    }
    size_t n = s->level_count;
    sx_compare_error e1[SX_COMPARE_Q_COUNT], e2[SX_COMPARE_Q_COUNT];
    sx_compare_diff *d = NULL;
    char msg[SX_ERRLEN];
    if (match(runs[n - 2], runs[n - 1], s->topo, &d, msg, sizeof msg) != SX_OK) {
        return; /* a failed model-vs-model match leaves the estimate NaN */
    }
    errors_over_run(runs[n - 2], runs[n - 1], s->topo, d, d->matched - 1, e1, NULL, NULL, NULL);
    sx_compare_diff_destroy(d);
    d = NULL;
    int have_e2 = 0;
    if (n >= 3 && match(runs[n - 3], runs[n - 2], s->topo, &d, msg, sizeof msg) == SX_OK) {
        errors_over_run(runs[n - 3], runs[n - 2], s->topo, d, d->matched - 1, e2, NULL, NULL, NULL);
        sx_compare_diff_destroy(d);
        have_e2 = 1;
    }
    double r1 = dt[n - 2] / dt[n - 1];
    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) {
        double p = have_e2 ? observed_order(e2[q].max_abs, e1[q].max_abs, dt[n - 3] / dt[n - 2])
                           : s->order_grid[n - 2][q];
        s->richardson_order[q] = p;
        double denom = pow(r1, p) - 1.0;
        s->richardson[q] = (isfinite(p) && denom > 0.0) ? e1[q].max_abs / denom : NAN;
    }
}

/* Engine against engine: the finest runs of every pair (b minus a); x: the foreign run
 * (the last engine, on common times with each engine's run) or NULL. */
static void engine_pairs(sx_compare_study *s, const sx_result *const *finest,
                         const sx_compare_external *x)
{
    s->pair_count = 0;
    for (size_t a = 0; a < s->engine_count; a++) {
        for (size_t b = a + 1; b < s->engine_count; b++) {
            sx_compare_engine_pair *p = &s->pairs[s->pair_count++];
            p->a = a;
            p->b = b;
            p->stop_time_diff = s->engines[b].levels[s->engines[b].finest].run.t_stop -
                                s->engines[a].levels[s->engines[a].finest].run.t_stop;
            sx_compare_diff *d = NULL;
            char msg[SX_ERRLEN];
            if (x != NULL && s->engines[b].external) {
                sx_compare_alignment al;
                if (external_errors(finest[a], x, s->topo, p->err, NULL, NULL, &al, s->scale,
                                    msg, sizeof msg) != SX_OK) {
                    for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) { /* no common times: n/a */
                        p->err[q] = (sx_compare_error){NAN, NAN, NAN, NAN, NAN, "n/a", NAN, 0};
                    }
                }
                p->stop_time_diff = al.stop_pair ? p->stop_time_diff : NAN;
                continue;
            }
            if (match(finest[a], finest[b], s->topo, &d, msg, sizeof msg) != SX_OK) {
                for (int q = 0; q < SX_COMPARE_Q_COUNT; q++) { /* no common grid: n/a */
                    p->err[q] = (sx_compare_error){NAN, NAN, NAN, NAN, NAN, "n/a", NAN, 0};
                }
                continue;
            }
            errors_over_run(finest[a], finest[b], s->topo, d, d->matched, p->err, NULL, NULL,
                            s->scale);
            sx_compare_diff_destroy(d);
        }
    }
}

/* An --external DIR that is not there is reported before any model runs, in one line. */
static sx_status external_dir_check(const char *dir, char *err, size_t errlen)
{
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        snprintf(err, errlen, "--external %.900s: %s", dir, strerror(errno));
        return SX_ERR_INPUT;
    }
    if (!S_ISDIR(sb.st_mode)) {
        snprintf(err, errlen, "--external %.900s: not a directory (expected a run directory "
                 "with trajectory.csv)", dir);
        return SX_ERR_INPUT;
    }
    char path[4200];
    snprintf(path, sizeof path, "%.4000s/trajectory.csv", dir);
    if (stat(path, &sb) != 0 && errno == ENOENT) {
        snprintf(err, errlen, "--external %.900s: no trajectory.csv in it (expected a run "
                 "directory: trajectory.csv, optional hinges.csv and forces.csv)", dir);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

sx_status sx_compare_study_check(const sx_case *c, const sx_compare_study_options *opt,
                                 char *err, size_t errlen)
{
    engine_plan plan[SX_COMPARE_MAX_ENGINES];
    size_t np = 0;
    sx_status st = plan_engines(c, opt, plan, &np, err, errlen);
    if (st == SX_OK && opt->external_result == NULL && opt->external_dir != NULL) {
        st = external_dir_check(opt->external_dir, err, errlen);
        sx_topology *topo = st == SX_OK ? sx_topology_create(c->units) : NULL;
        if (st == SX_OK && topo == NULL) {
            snprintf(err, errlen, "out of memory");
            st = SX_ERR_NOMEM;
        }
        if (st == SX_OK) { /* read in full: a bad file is bad input before anything runs */
            sx_compare_external xr;
            memset(&xr, 0, sizeof xr);
            st = sx_compare_external_read(opt->external_dir, opt->external_label, topo, &xr, err,
                                          errlen);
            sx_compare_external_free(&xr);
        }
        sx_topology_destroy(topo);
    }
    return st;
}

/* The fingerprint of one run of the study ("" when the case has no file to hash). */
static void run_fingerprint(const sx_case *c, const sx_compare_study_options *opt, int have_hash,
                            uint64_t case_hash, const char *engine, const char *variant,
                            double setting, char *out, size_t len)
{
    out[0] = '\0';
    if (have_hash && opt->output_dir != NULL) {
        sx_compare_fingerprint(case_hash, engine, variant, setting, c,
                               opt->decorate_summary != NULL, out, len);
    }
}

/* opt->output_dir/name is reusable with fingerprint fp and holds the run `name`. */
static int dir_reusable(const sx_compare_study_options *opt, const char *name, const char *fp,
                        sx_compare_run_info *info)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/%s", opt->output_dir, name);
    sx_compare_run_info in;
    if (!sx_compare_run_reusable(dir, fp, &in) || strcmp(in.label, name) != 0) {
        return 0;
    }
    if (info != NULL) {
        *info = in;
    }
    return 1;
}

int sx_compare_study_reusable(const sx_case *c, const sx_compare_study_options *opt,
                              const char *name)
{
    uint64_t h = 0;
    if (!opt->resume || opt->output_dir == NULL || !sx_compare_case_hash(c, &h)) {
        return 0;
    }
    char fp[24], err[SX_ERRLEN];
    if (strcmp(name, sx_compare_reference_name(c)) == 0) {
        run_fingerprint(c, opt, 1, h, name, "", 0.0, fp, sizeof fp);
        return dir_reusable(opt, name, fp, NULL);
    }
    engine_plan plan[SX_COMPARE_MAX_ENGINES];
    size_t np = 0;
    if (plan_engines(c, opt, plan, &np, err, sizeof err) != SX_OK) {
        return 0;
    }
    for (size_t e = 0; e < np; e++) {
        for (size_t k = 0; k < plan[e].count; k++) {
            char label[32];
            sx_compare_engine_label(plan[e].engine, plan[e].rungs[k].variant,
                                    plan[e].rungs[k].setting, label, sizeof label);
            if (strcmp(label, name) == 0) {
                run_fingerprint(c, opt, 1, h, plan[e].engine->name, plan[e].rungs[k].variant,
                                plan[e].rungs[k].setting, fp, sizeof fp);
                return dir_reusable(opt, name, fp, NULL);
            }
        }
    }
    return 0;
}

/* The engine's index of the finest run of its main variant. */
static size_t finest_rung(const engine_plan *p)
{
    size_t f = 0;
    for (size_t k = 0; k < p->count; k++) {
        if (strcmp(p->rungs[k].variant, p->engine->main_variant) == 0) {
            if (strcmp(p->rungs[f].variant, p->engine->main_variant) != 0 ||
                p->rungs[k].setting < p->rungs[f].setting) {
                f = k;
            }
        }
    }
    return f;
}

/* A study for case c and primary plan pp, its buffers allocated; NULL: out of memory. */
static sx_compare_study *study_create(const sx_case *c, const engine_plan *pp)
{
    sx_compare_study *s = calloc(1, sizeof *s);
    if (s == NULL) {
        return NULL;
    }
    s->mech = *c;
    snprintf(s->primary, sizeof s->primary, "%s", pp->engine->name);
    snprintf(s->primary_title, sizeof s->primary_title, "%s", pp->engine->title);
    s->ladder = strcmp(pp->engine->name, "rk4") == 0 ? SX_COMPARE_LADDER_RK4 : SX_COMPARE_LADDER_ODE;
    s->level_count = pp->count;
    s->topo = sx_topology_create(c->units);
    s->reference_result = s->topo ? sx_result_create(s->topo) : NULL;
    size_t nj = s->topo ? (size_t)s->topo->joint_count : 0;
    s->joints = calloc(nj ? nj : 1, sizeof *s->joints);
    s->joint_order = calloc(nj * pp->count + 1, sizeof *s->joint_order);
    s->joint_order_grid = calloc(nj * pp->count + 1, sizeof *s->joint_order_grid);
    int oom = s->reference_result == NULL || s->joints == NULL || s->joint_order == NULL ||
              s->joint_order_grid == NULL;
    for (size_t k = 0; k < pp->count && !oom; k++) {
        s->levels[k].joint_max_abs = calloc(nj, sizeof *s->levels[k].joint_max_abs);
        s->levels[k].joint_max_abs_grid = calloc(nj, sizeof *s->levels[k].joint_max_abs_grid);
        oom = s->levels[k].joint_max_abs == NULL || s->levels[k].joint_max_abs_grid == NULL;
    }
    if (oom) {
        sx_compare_study_destroy(s);
        return NULL;
    }
    return s;
}

/* The foreign run (--external DIR, or a caller's result in memory), read first: a bad
 * one fails before any model runs. Nothing asked: SX_OK, xr left empty. */
static sx_status read_external(const sx_compare_study_options *opt, const sx_topology *topo,
                               sx_compare_external *xr, char *err, size_t errlen)
{
    if (opt->external_result != NULL) {
        return sx_compare_external_of(opt->external_result, opt->external_label, topo, xr, err,
                                      errlen);
    }
    if (opt->external_dir == NULL) {
        return SX_OK;
    }
    sx_status st = external_dir_check(opt->external_dir, err, errlen);
    return st == SX_OK ? sx_compare_external_read(opt->external_dir, opt->external_label, topo,
                                                  xr, err, errlen)
                       : st;
}

/* The reference: read back from DIR/<reference name> when resumable (a complete run of the same
 * fingerprint ref_fp), else run and written (sx_compare_run_write). */
static sx_status run_reference(sx_compare_study *s, const sx_case *c,
                               const sx_compare_study_options *opt, const char *ref_fp,
                               char *err, size_t errlen)
{
    sx_result *reused = NULL;
    const char *name = sx_compare_reference_name(c);
    if (opt->resume && ref_fp[0] != '\0' && dir_reusable(opt, name, ref_fp, &s->reference)) {
        char dir[4096], msg[SX_ERRLEN];
        snprintf(dir, sizeof dir, "%s/%s", opt->output_dir, name);
        sx_topology *t = NULL;
        if (sx_result_read(dir, &reused, &t, msg, sizeof msg) != SX_OK ||
            t->joint_count != s->topo->joint_count) { /* then it is run again */
            sx_result_destroy(reused);
            reused = NULL;
        }
        sx_topology_destroy(t);
    }
    if (reused != NULL) {
        sx_result_destroy(s->reference_result);
        s->reference_result = reused;
        progress_line(opt->progress, &s->reference, "reference", 1);
        return SX_OK;
    }
    cJSON *summary = NULL;
    sx_status st = sx_compare_model_reference(c, s->topo, s->reference_result, &s->reference,
                                              &summary, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    progress_line(opt->progress, &s->reference, "reference", 0);
    return sx_compare_run_write(c, s->topo, s->reference_result, &s->reference, summary, ref_fp,
                                opt, err, errlen);
}

/* The foreign run xr against the reference into er (one level, its label as name and
 * title), its notes for report.md and the reference rows it leaves uncovered. */
static sx_status external_level(sx_compare_study *s, const sx_compare_study_options *opt,
                                const sx_compare_external *xr, sx_compare_engine_runs *er,
                                char *err, size_t errlen)
{
    er->external = 1;
    er->count = 1;
    er->finest = 0;
    er->rungs[0].setting = NAN;
    er->levels[0].run = xr->info;
    memcpy(er->name, er->levels[0].run.label, sizeof er->name); /* both 32 chars */
    memcpy(er->title, er->levels[0].run.label, sizeof er->title);
    snprintf(er->rungs[0].variant, sizeof er->rungs[0].variant, "external");
    snprintf(er->main_variant, sizeof er->main_variant, "external");
    for (size_t e = 0; e < sx_compare_engine_count; e++) { /* errors-NAME.csv is unique */
        if (strcmp(sx_compare_engines[e].name, er->name) == 0) {
            snprintf(err, errlen, "--label: '%s' is an engine's name: choose another", er->name);
            return SX_ERR_INPUT;
        }
    }
    char msg[SX_ERRLEN];
    sx_compare_level *lv = &er->levels[0];
    sx_compare_alignment al;
    sx_status st = external_errors(s->reference_result, xr, s->topo, lv->err, lv->err_grid,
                                   lv->stop_err, &al, s->scale, msg, sizeof msg);
    if (st != SX_OK) {
        snprintf(err, errlen, "--external %s: %s",
                 opt->external_dir ? opt->external_dir : er->name, msg);
        return st == SX_ERR_NOMEM ? st : SX_ERR_INPUT;
    }
    lv->stop_time_err = al.stop_pair ? lv->run.t_stop - s->reference.t_stop : NAN;
    /* a run that ends before the reference without flagging its last row as its
     * stop was cut short: the reference's sample rows after it were not compared (as
     * diff: a flagged stop row lets the stop time's error speak instead). One sample
     * interval of either grid is slack: an unflagged last row may be the run's own
     * stop, a little before the reference's last sample row. */
    const sx_result *ref = s->reference_result;
    const double slack = (isnan(al.h_ext) ? al.h_ref : fmax(al.h_ref, al.h_ext)) + 1e-9;
    s->external_end = xr->run->t[xr->run->rows - 1];
    s->external_uncovered = 0;
    for (size_t k = 0; !xr->has_stop_row && k + 1 < ref->rows; k++) { /* not its stop row */
        s->external_uncovered += ref->t[k] > s->external_end + slack;
    }
    s->external_notes = sx_compare_external_notes(xr, &al, lv, s->topo, opt->external_dir);
    return SX_OK;
}

/* The jobs of every plan, finest rung first and the engines interleaved: the long runs
 * start first, the workers end together. job_of[e][k]: plan e's rung k. */
static size_t plan_jobs(const sx_case *c, const sx_compare_study_options *opt,
                        const engine_plan *plan, size_t np, int have_hash, uint64_t case_hash,
                        sx_compare_job *jobs, size_t job_of[][SX_COMPARE_MAX_LEVELS])
{
    size_t njobs = 0;
    for (size_t depth = 0; depth < SX_COMPARE_MAX_LEVELS; depth++) {
        for (size_t e = 0; e < np; e++) {
            if (depth < plan[e].count) {
                size_t k = plan[e].count - 1 - depth;
                jobs[njobs].engine = plan[e].engine;
                jobs[njobs].rung = plan[e].rungs[k];
                run_fingerprint(c, opt, have_hash, case_hash, plan[e].engine->name,
                                plan[e].rungs[k].variant, plan[e].rungs[k].setting,
                                jobs[njobs].fingerprint, sizeof jobs[njobs].fingerprint);
                job_of[e][k] = njobs++;
            }
        }
    }
    return njobs;
}

/* Plan e's finished jobs (job_of: its rungs' job indices) into the study: a model's
 * failure is the study's (with its setting); a refusal is bad input for a named engine
 * or the primary, else the engine is skipped (s->skipped); otherwise its levels and
 * errors (the primary's into s->levels too), its finest run into finest[]. */
static sx_status engine_levels(sx_compare_study *s, size_t e, const engine_plan *p,
                               const sx_compare_job *jobs, const size_t *job_of,
                               const sx_result **finest, char *err, size_t errlen)
{
    const sx_compare_job *refused = NULL;
    for (size_t k = 0; k < p->count; k++) {
        const sx_compare_job *job = &jobs[job_of[k]];
        if (job->status == SX_ERR_INPUT && refused == NULL) {
            refused = job;
        } else if (job->status != SX_OK && job->status != SX_ERR_INPUT) {
            char setting[32];
            setting_text(job, setting, sizeof setting);
            snprintf(err, errlen, "%s at %s: %s", job->info.label, setting, job->msg);
            return job->status;
        }
    }
    /* the engine's own messages may already start with "NAME: " (mujoco's do) */
    const size_t name_len = strlen(p->engine->name);
    const char *prefix = refused != NULL && strncmp(refused->msg, p->engine->name, name_len) == 0 &&
                                 refused->msg[name_len] == ':'
                             ? ""
                             : p->engine->name;
    const char *colon = prefix[0] != '\0' ? ": " : "";
    if (refused != NULL && (p->explicit_ || e == 0)) {
        snprintf(err, errlen, "%s%s%s", prefix, colon, refused->msg);
        return SX_ERR_INPUT;
    }
    if (refused != NULL) { /* a default-list engine that cannot model the case */
        snprintf(s->skipped[s->skipped_count++], SX_ERRLEN, "%s%s%.900s", prefix, colon,
                 refused->msg);
        return SX_OK;
    }
    sx_compare_engine_runs *er = &s->engines[s->engine_count];
    snprintf(er->name, sizeof er->name, "%s", p->engine->name);
    snprintf(er->title, sizeof er->title, "%s", p->engine->title);
    snprintf(er->main_variant, sizeof er->main_variant, "%s", p->engine->main_variant);
    er->fixed_step = p->engine->fixed_step;
    er->count = p->count;
    memcpy(er->rungs, p->rungs, sizeof er->rungs);
    er->finest = finest_rung(p);
    for (size_t k = 0; k < p->count; k++) {
        const sx_compare_job *job = &jobs[job_of[k]];
        sx_compare_level *lv = e == 0 ? &s->levels[k] : &er->levels[k];
        lv->run = job->info;
        sx_status st = level_errors(s, job->result, lv, e == 0, e == 0 && k == p->count - 1, err,
                                    errlen);
        if (st != SX_OK) {
            return st;
        }
        if (e == 0) {
            er->levels[k] = *lv;
            er->levels[k].joint_max_abs = er->levels[k].joint_max_abs_grid = NULL;
        }
    }
    finest[s->engine_count] = jobs[job_of[er->finest]].result;
    if (e > 0) { /* kept for the figures (the primary's: finest_result) */
        s->engine_results[s->engine_count] = jobs[job_of[er->finest]].result;
    }
    s->engine_count++;
    return SX_OK;
}

/* The tables from the levels: convergence, engine pairs, floors, verdict; the primary's
 * finest run kept (finest_result), every other job's result freed but the figures'. */
static void study_finish(sx_compare_study *s, const engine_plan *pp, sx_compare_job *jobs,
                         size_t njobs, const size_t *job_of0, const sx_result **finest,
                         const sx_compare_external *xr)
{
    double dt[SX_COMPARE_MAX_LEVELS];
    sx_result *runs[SX_COMPARE_MAX_LEVELS];
    for (size_t k = 0; k < pp->count; k++) {
        dt[k] = pp->rungs[k].setting;
        runs[k] = jobs[job_of0[k]].result;
    }
    convergence(s, runs, dt);
    engine_pairs(s, finest, xr->run != NULL ? xr : NULL);
    ladder_floors(s);
    verdict(s);
    s->finest_result = runs[pp->count - 1];
    jobs[job_of0[pp->count - 1]].result = NULL;
    for (size_t k = 0; k < njobs; k++) {
        int kept = 0;
        for (size_t e = 1; e < s->engine_count; e++) {
            kept |= jobs[k].result != NULL && jobs[k].result == s->engine_results[e];
        }
        if (!kept) {
            sx_result_destroy(jobs[k].result);
        }
    }
}

sx_status sx_compare_study_run(const sx_case *c, const sx_compare_study_options *opt,
                               sx_compare_study **out, char *err, size_t errlen)
{
    *out = NULL;
    double t_start = sx_compare_seconds();
    engine_plan plan[SX_COMPARE_MAX_ENGINES];
    size_t np = 0;
    sx_status st = plan_engines(c, opt, plan, &np, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    size_t njobs = 0;
    sx_compare_job *jobs = calloc(np * SX_COMPARE_MAX_LEVELS, sizeof *jobs);
    sx_compare_study *s = jobs != NULL ? study_create(c, &plan[0]) : NULL;
    const sx_result *finest[SX_COMPARE_MAX_ENGINES + 1] = {NULL};
    sx_compare_external xr;
    memset(&xr, 0, sizeof xr);
    size_t job_of[SX_COMPARE_MAX_ENGINES][SX_COMPARE_MAX_LEVELS];
    if (s == NULL) {
        free(jobs);
        snprintf(err, errlen, "out of memory");
        return SX_ERR_NOMEM;
    }
    sx_compare_engine_runs ext;
    memset(&ext, 0, sizeof ext);
    st = read_external(opt, s->topo, &xr, err, errlen);
    if (st != SX_OK) {
        goto fail;
    }
    /* the case's text hashed once, before any run: what the runs were made from */
    uint64_t case_hash = 0;
    const int have_hash = opt->output_dir != NULL && sx_compare_case_hash(c, &case_hash);
    char ref_fp[24];
    run_fingerprint(c, opt, have_hash, case_hash, sx_compare_reference_name(c), "", 0.0, ref_fp,
                    sizeof ref_fp);
    st = run_reference(s, c, opt, ref_fp, err, errlen);
    if (st != SX_OK) {
        goto fail;
    }
    sx_compare_quantity_scales(s->reference_result, s->topo, c->pole_mass, s->scale);
    if (xr.run != NULL && (st = external_level(s, opt, &xr, &ext, err, errlen)) != SX_OK) {
        goto fail;
    }
    njobs = plan_jobs(c, opt, plan, np, have_hash, case_hash, jobs, job_of);
    st = sx_compare_pool_run(c, s->topo, opt, jobs, njobs, job_done, err, errlen);
    for (size_t e = 0; e < np && st == SX_OK; e++) {
        st = engine_levels(s, e, &plan[e], jobs, job_of[e], finest, err, errlen);
    }
    if (st != SX_OK) {
        goto fail;
    }
    if (xr.run != NULL) { /* read and checked before the runs: last in the tables */
        s->engines[s->engine_count] = ext;
        finest[s->engine_count++] = xr.run;
    }
    study_finish(s, &plan[0], jobs, njobs, job_of[0], finest, &xr);
    free(jobs);
    sx_compare_external_free(&xr);
    s->wall_time_s = sx_compare_seconds() - t_start;
    *out = s;
    return SX_OK;
fail:
    for (size_t e = 0; e < SX_COMPARE_MAX_ENGINES + 1; e++) {
        s->engine_results[e] = NULL; /* still the jobs' */
    }
    for (size_t k = 0; k < njobs; k++) {
        sx_result_destroy(jobs[k].result);
    }
    free(jobs);
    sx_compare_external_free(&xr);
    sx_compare_study_destroy(s);
    return st;
}

/* ---------------------------------------------------------------- accessors */

const sx_case *sx_compare_study_case(const sx_compare_study *s)
{
    return &s->mech;
}

const sx_topology *sx_compare_study_topology(const sx_compare_study *s)
{
    return s->topo;
}

const char *sx_compare_study_primary(const sx_compare_study *s)
{
    return s->primary;
}

const sx_compare_run_info *sx_compare_study_reference(const sx_compare_study *s)
{
    return &s->reference;
}

const sx_result *sx_compare_study_reference_result(const sx_compare_study *s)
{
    return s->reference_result;
}

size_t sx_compare_study_level_count(const sx_compare_study *s)
{
    return s->level_count;
}

const sx_compare_level *sx_compare_study_level(const sx_compare_study *s, size_t k)
{
    return k < s->level_count ? &s->levels[k] : NULL;
}

const sx_result *sx_compare_study_finest_result(const sx_compare_study *s)
{
    return s->finest_result;
}

double sx_compare_study_order(const sx_compare_study *s, size_t k, sx_compare_quantity q,
                              int grid)
{
    if (k + 1 >= s->level_count || (unsigned)q >= SX_COMPARE_Q_COUNT) {
        return NAN;
    }
    return grid ? s->order_grid[k][q] : s->order[k][q];
}

size_t sx_compare_study_engine_count(const sx_compare_study *s)
{
    return s->engine_count;
}

const sx_compare_engine_runs *sx_compare_study_engine(const sx_compare_study *s, size_t e)
{
    return e < s->engine_count ? &s->engines[e] : NULL;
}

size_t sx_compare_study_check_count(const sx_compare_study *s)
{
    return s->check_count;
}

const sx_compare_check *sx_compare_study_verdict_check(const sx_compare_study *s, size_t k)
{
    return k < s->check_count ? &s->checks[k] : NULL;
}

int sx_compare_study_pass(const sx_compare_study *s)
{
    return s->pass;
}

double sx_compare_study_wall_time_s(const sx_compare_study *s)
{
    return s->wall_time_s;
}
