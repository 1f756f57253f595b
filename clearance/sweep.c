/* sweep.c -- over theta: the usable range (a sweep of angles, its ends refined by
 * bisection, the pairs that limit them), the minimum clearance along a trajectory
 * (over the theta interval it covers), and the case's theta0 / theta_stop check. */
#include "clearance_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

/* Bisection between an interfering angle `bad` and a free angle `good`; returns the
 * free end and writes the interfering end. */
static double refine_end(sx_clearance_model *m, double bad, double good, double *bad_out)
{
    for (int k = 0; k < 200 && fabs(good - bad) > SX_CLEARANCE_THETA_TOL; k++) {
        double mid = 0.5 * (bad + good);
        if (sx_clearance_any_interference(m, mid)) {
            bad = mid;
        } else {
            good = mid;
        }
    }
    *bad_out = bad;
    return good;
}

static void limiting_pairs(sx_clearance_model *m, double bad, int *first, int *ties, int *listed)
{
    *first = -1;
    *ties = 0;
    for (int k = 0; k < SX_CLEARANCE_MAX_LISTED; k++) {
        listed[k] = -1;
    }
    if (!(bad > 0.0 && bad < PI)) {
        return;
    }
    /* the pairs interfering there, and those within the tie tolerance of touching
     * (mirror images differ by rounding only) */
    *ties = sx_clearance_touching_pairs(m, bad, SX_CLEARANCE_TIE_TOL, listed,
                                        SX_CLEARANCE_MAX_LISTED);
    *first = listed[0];
}

static void range_init(sx_clearance_range *range)
{
    memset(range, 0, sizeof *range);
    range->pair_min = range->pair_max = range->min_distance_pair = -1;
    range->theta_min = range->theta_max = NAN;
    range->theta_min_out = range->theta_max_out = NAN;
    for (int k = 0; k < SX_CLEARANCE_MAX_LISTED; k++) {
        range->listed_min[k] = range->listed_max[k] = -1;
    }
    range->min_distance = NAN;
    range->min_distance_theta = NAN;
}

static double grid_theta(size_t k, size_t samples)
{
    return PI * (double)(k + 1) / (double)(samples + 1);
}

/* The usable range from the evaluated grid angles rows[0..n), in theta order, with
 * their grid indices idx (NULL: every angle of the grid). A maximal sequence of free
 * evaluated angles is a free run of idx_last - idx_first + 1 grid angles (the angles
 * skipped between two free ones are free). */
static void find_range(sx_clearance_model *m, const sx_clearance_sample *rows, const size_t *idx,
                       size_t n, sx_clearance_range *range)
{
    size_t best_start = 0, best_end = 0, best_len = 0;
    for (size_t k = 0; k < n;) {
        if (rows[k].interfering != 0) {
            k++;
            continue;
        }
        const size_t start = k;
        while (k + 1 < n && rows[k + 1].interfering == 0) {
            k++;
        }
        const size_t len = idx != NULL ? idx[k] - idx[start] + 1 : k - start + 1;
        if (len > best_len) {
            best_len = len;
            best_start = start;
            best_end = k;
        }
        k++;
    }
    if (best_len > 0) {
        const size_t k0 = best_start, k1 = best_end;
        range->found = 1;
        double bad = 0.0;
        range->theta_min = refine_end(m, k0 == 0 ? 0.0 : rows[k0 - 1].theta, rows[k0].theta, &bad);
        range->theta_min_out = bad;
        limiting_pairs(m, bad, &range->pair_min, &range->ties_min, range->listed_min);
        range->theta_max = refine_end(m, k1 + 1 >= n ? PI : rows[k1 + 1].theta, rows[k1].theta, &bad);
        range->theta_max_out = bad;
        limiting_pairs(m, bad, &range->pair_max, &range->ties_max, range->listed_max);
        range->min_distance = INFINITY;
        for (size_t k = k0; k <= k1; k++) {
            if (rows[k].min_distance < range->min_distance - SX_CLEARANCE_TIE_TOL) {
                range->min_distance = rows[k].min_distance;
                range->min_distance_theta = rows[k].theta;
                range->min_distance_pair = rows[k].pair;
            }
        }
    }
    /* kept for sx_clearance_trajectory: the configuration depends on theta alone */
    sx_clearance_cache_sweep(m, rows, n, range);
}

sx_status sx_clearance_sweep(sx_clearance_model *m, size_t samples, sx_clearance_sample *rows,
                             sx_clearance_range *range)
{
    range_init(range);
    if (samples < 1) {
        return SX_ERR_INPUT;
    }
    sx_clearance_sample *own = NULL;
    if (rows == NULL) {
        own = malloc(samples * sizeof *own);
        if (own == NULL) {
            return SX_ERR_NOMEM;
        }
        rows = own;
    }
    for (size_t k = 0; k < samples; k++) {
        sx_status st = sx_clearance_at(m, grid_theta(k, samples), &rows[k]);
        if (st != SX_OK) {
            free(own);
            return st;
        }
    }
    find_range(m, rows, NULL, samples, range);
    free(own);
    return sx_clearance_failure(m); /* an allocation failure in a broad phase */
}

/* Every SPARSE_STRIDE-th angle of the grid first, then every angle between two of
 * them that differ in interference, and about each local minimum of the free ones. */
#define SPARSE_STRIDE 8

static sx_status sparse_eval(sx_clearance_model *m, size_t k, size_t samples,
                             sx_clearance_sample *row, unsigned char *done)
{
    if (done[k]) {
        return SX_OK;
    }
    done[k] = 1;
    return sx_clearance_at(m, grid_theta(k, samples), &row[k]);
}

static sx_status sparse_fill(sx_clearance_model *m, size_t a, size_t b, size_t samples,
                             sx_clearance_sample *row, unsigned char *done)
{
    sx_status st = SX_OK;
    for (size_t k = a; k <= b && st == SX_OK; k++) {
        st = sparse_eval(m, k, samples, row, done);
    }
    return st;
}

/* A free coarse angle c is at least as close as its coarse neighbour n (an interfering
 * or missing one counts as closer). */
static int no_closer(const sx_clearance_sample *row, size_t c, size_t n, int have)
{
    return !have || row[n].interfering != 0 || row[c].min_distance <= row[n].min_distance;
}

sx_status sx_clearance_sweep_sparse(sx_clearance_model *m, size_t samples,
                                    sx_clearance_range *range, size_t *evaluated)
{
    range_init(range);
    *evaluated = 0;
    if (samples < 1) {
        return SX_ERR_INPUT;
    }
    sx_clearance_sample *row = malloc(samples * sizeof *row);
    size_t *idx = malloc(samples * sizeof *idx);
    unsigned char *done = calloc(samples, 1);
    sx_status st = row != NULL && idx != NULL && done != NULL ? SX_OK : SX_ERR_NOMEM;
    /* the coarse angles: multiples of the stride, and the last */
    const size_t coarse = (samples - 1) / SPARSE_STRIDE + 1 + ((samples - 1) % SPARSE_STRIDE != 0);
    size_t *cs = st == SX_OK ? malloc(coarse * sizeof *cs) : NULL;
    if (st == SX_OK && cs == NULL) {
        st = SX_ERR_NOMEM;
    }
    for (size_t j = 0; st == SX_OK && j < coarse; j++) {
        cs[j] = j + 1 < coarse ? j * SPARSE_STRIDE : samples - 1;
        st = sparse_eval(m, cs[j], samples, row, done);
    }
    for (size_t j = 0; st == SX_OK && j < coarse; j++) {
        const size_t c = cs[j], p = j > 0 ? cs[j - 1] : c, n = j + 1 < coarse ? cs[j + 1] : c;
        if (n > c && (row[c].interfering == 0) != (row[n].interfering == 0)) {
            st = sparse_fill(m, c + 1, n - 1, samples, row, done);
        }
        if (st == SX_OK && row[c].interfering == 0 && no_closer(row, c, p, p < c) &&
            no_closer(row, c, n, n > c)) {
            st = sparse_fill(m, p < c ? p + 1 : c, n > c ? n - 1 : c, samples, row, done);
        }
    }
    free(cs);
    if (st == SX_OK) {
        size_t n = 0;
        for (size_t k = 0; k < samples; k++) {
            if (done[k]) {
                row[n] = row[k];
                idx[n++] = k;
            }
        }
        find_range(m, row, idx, n, range);
        *evaluated = n;
        st = sx_clearance_failure(m);
    }
    free(done);
    free(idx);
    free(row);
    return st;
}

/* Golden-section steps: the bracket (a sweep step, ~3e-3 rad) shrinks by 0.618 each,
 * to below 1e-10 rad in 50. */
#define TRAJECTORY_REFINE_STEPS 50
/* Angles of the own grid over the run's theta interval when no sweep is cached. */
#define TRAJECTORY_GRID 256

/* Smallest clearance on [a, b] about a local minimum of the candidates, by
 * golden-section search; *best keeps the smallest sample met. */
static sx_status refine_minimum(sx_clearance_model *m, double a, double b,
                                sx_clearance_sample *best)
{
    const double g = 0.5 * (3.0 - sqrt(5.0));
    double x1 = a + g * (b - a), x2 = b - g * (b - a);
    sx_clearance_sample s1, s2;
    sx_status st = sx_clearance_at(m, x1, &s1);
    if (st == SX_OK) {
        st = sx_clearance_at(m, x2, &s2);
    }
    if (st == SX_OK) {
        *best = s1.min_distance < best->min_distance ? s1 : *best;
        *best = s2.min_distance < best->min_distance ? s2 : *best;
    }
    for (int k = 0; st == SX_OK && k < TRAJECTORY_REFINE_STEPS; k++) {
        if (s1.min_distance <= s2.min_distance) {
            b = x2;
            x2 = x1;
            s2 = s1;
            x1 = a + g * (b - a);
            st = sx_clearance_at(m, x1, &s1);
        } else {
            a = x1;
            x1 = x2;
            s1 = s2;
            x2 = b - g * (b - a);
            st = sx_clearance_at(m, x2, &s2);
        }
        if (st == SX_OK) {
            const sx_clearance_sample *lo = s1.min_distance <= s2.min_distance ? &s1 : &s2;
            if (lo->min_distance < best->min_distance) {
                *best = *lo;
            }
        }
    }
    return st;
}

/* The instant the trajectory first passes theta (linear in theta between rows) and
 * the nearer of the two rows. */
static void trajectory_instant(const sx_result *r, double theta, sx_clearance_extreme *out)
{
    out->row = 0;
    out->t = r->t[0];
    for (size_t k = 0; k < r->rows; k++) {
        if (r->theta[k] == theta) {
            out->row = k;
            out->t = r->t[k];
            return;
        }
        if (k + 1 < r->rows && (r->theta[k] - theta) * (r->theta[k + 1] - theta) < 0.0) {
            const double f = (theta - r->theta[k]) / (r->theta[k + 1] - r->theta[k]);
            out->row = f < 0.5 ? k : k + 1;
            out->t = r->t[k] + f * (r->t[k + 1] - r->t[k]);
            return;
        }
    }
}

/* Rows where some pair intersects: outside the cached usable range each row is
 * checked; inside it none is (the range is free between its refined ends). */
static size_t interfering_rows(sx_clearance_model *m, const sx_result *r)
{
    size_t count = 0, samples = 0;
    sx_clearance_range range;
    const int cached = sx_clearance_cached_sweep(m, &samples, &range) != NULL && range.found;
    for (size_t k = 0; k < r->rows; k++) {
        const double theta = r->theta[k];
        if (cached && theta >= range.theta_min && theta <= range.theta_max) {
            continue;
        }
        count += (size_t)sx_clearance_any_interference(m, theta);
    }
    return count;
}

/* Candidates over [lo, hi] (cand has room for twice candidate_count): the ends and the
 * cached sweep's angles inside (or an own grid), in theta order, then the minimum of a
 * golden-section search about every local minimum of them; *total gets their number. */
static size_t candidate_count(const sx_clearance_model *m, double lo, double hi)
{
    size_t count = 2, samples = 0;
    const sx_clearance_sample *sweep = sx_clearance_cached_sweep(m, &samples, NULL);
    for (size_t k = 0; sweep != NULL && k < samples; k++) {
        count += sweep[k].theta > lo && sweep[k].theta < hi;
    }
    return count + (sweep == NULL && hi > lo ? TRAJECTORY_GRID : 0);
}

static sx_status candidates(sx_clearance_model *m, double lo, double hi,
                            sx_clearance_sample *cand, size_t *total)
{
    size_t n = 0, samples = 0;
    const sx_clearance_sample *sweep = sx_clearance_cached_sweep(m, &samples, NULL);
    sx_status st = sx_clearance_at(m, lo, &cand[n++]);
    for (size_t k = 0; st == SX_OK && sweep != NULL && k < samples; k++) {
        if (sweep[k].theta > lo && sweep[k].theta < hi) {
            cand[n++] = sweep[k];
        }
    }
    for (size_t k = 0; st == SX_OK && sweep == NULL && hi > lo && k < TRAJECTORY_GRID; k++) {
        st = sx_clearance_at(m, lo + (hi - lo) * (double)(k + 1) / (TRAJECTORY_GRID + 1),
                             &cand[n++]);
    }
    if (st == SX_OK && hi > lo) {
        st = sx_clearance_at(m, hi, &cand[n++]);
    }
    *total = n; /* refined minima appended (at most one per candidate) */
    for (size_t k = 0; st == SX_OK && k < n && n > 1; k++) {
        const int left = k == 0 || cand[k].min_distance <= cand[k - 1].min_distance;
        const int right = k + 1 == n || cand[k].min_distance <= cand[k + 1].min_distance;
        if (left && right) {
            cand[*total] = cand[k];
            st = refine_minimum(m, cand[k == 0 ? 0 : k - 1].theta,
                                cand[k + 1 == n ? k : k + 1].theta, &cand[*total]);
            (*total)++;
        }
    }
    return st;
}

sx_status sx_clearance_trajectory(sx_clearance_model *m, const sx_result *r,
                                  sx_clearance_extreme *out)
{
    memset(out, 0, sizeof *out);
    out->min_distance = INFINITY;
    out->pair = -1;
    out->t = NAN;
    out->theta = NAN;
    if (r == NULL || r->rows == 0) {
        return SX_ERR_INPUT;
    }
    /* the configuration depends on theta alone: the minimum along the run is the
     * minimum over the theta interval it covers */
    double lo = r->theta[0], hi = r->theta[0];
    for (size_t k = 1; k < r->rows; k++) {
        lo = fmin(lo, r->theta[k]);
        hi = fmax(hi, r->theta[k]);
    }
    sx_clearance_sample *cand = malloc(2 * candidate_count(m, lo, hi) * sizeof *cand);
    if (cand == NULL) {
        return SX_ERR_NOMEM;
    }
    size_t total = 0;
    sx_status st = candidates(m, lo, hi, cand, &total);
    double least = INFINITY;
    for (size_t k = 0; k < total; k++) {
        least = fmin(least, cand[k].min_distance);
    }
    /* ties (SX_CLEARANCE_TIE_TOL) go to the earliest instant, as row order did */
    for (size_t k = 0; st == SX_OK && k < total; k++) {
        if (cand[k].min_distance > least + SX_CLEARANCE_TIE_TOL) {
            continue;
        }
        sx_clearance_extreme at;
        trajectory_instant(r, cand[k].theta, &at);
        if (!(at.t >= out->t)) {
            *out = at;
            out->min_distance = cand[k].min_distance;
            out->theta = cand[k].theta;
            out->pair = cand[k].pair;
        }
    }
    free(cand);
    if (st != SX_OK) {
        return st;
    }
    out->interfering_rows = interfering_rows(m, r);
    return sx_clearance_failure(m);
}

static size_t check_one(const sx_clearance_model *m, const sx_clearance_range *range,
                        const char *what, double theta, char *msg, size_t len)
{
    int n = 0;
    if (!range->found) {
        n = snprintf(msg, len, "warning: %s = %.6g rad: no theta in (0, pi) is free of "
                               "interference\n",
                     what, theta);
    } else if (theta < range->theta_min || theta > range->theta_max) {
        const int below = theta < range->theta_min;
        n = snprintf(msg, len,
                     "warning: %s = %.6g rad is %s the usable range [%.9g, %.9g] rad: %s "
                     "interferes\n",
                     what, theta, below ? "below" : "above", range->theta_min, range->theta_max,
                     sx_clearance_pair_name(m, below ? range->pair_min : range->pair_max));
    }
    return n > 0 ? (size_t)n : 0;
}

int sx_clearance_check_case(const sx_clearance_model *m, const sx_clearance_range *range,
                            const sx_case *c, char *msg, size_t msglen)
{
    if (msglen > 0) {
        msg[0] = '\0';
    }
    int warnings = 0;
    size_t used = 0;
    const char *what[2] = {"theta0", "theta_stop"};
    const double theta[2] = {c->theta0, c->theta_stop};
    for (int i = 0; i < 2; i++) {
        size_t n = check_one(m, range, what[i], theta[i], used < msglen ? msg + used : NULL,
                             used < msglen ? msglen - used : 0);
        if (n > 0) {
            warnings++;
            used += n;
        }
    }
    return warnings;
}
