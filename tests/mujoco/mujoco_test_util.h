/* mujoco_test_util.h -- the MuJoCo runs of the tests and their errors against the
 * analytic IC solution (linked in the tests only: the module never links analytic/). */
#ifndef SX_MUJOCO_TEST_UTIL_H
#define SX_MUJOCO_TEST_UTIL_H

#include "analytic.h"
#include "mujocosim.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static inline sx_result *run_mujoco(const sx_case *c, const sx_topology *topo,
                                    const sx_mujoco_options *o, sx_mujoco_stats *stats)
{
    char err[SX_ERRLEN];
    sx_result *r = sx_result_create(topo);
    sx_status st = sx_mujoco_run(c, topo, o, r, stats, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s: %s\n", c->path, err);
        exit(1);
    }
    return r;
}

static inline sx_result *run_analytic(const sx_case *c, const sx_topology *topo)
{
    char err[SX_ERRLEN];
    sx_result *r = sx_result_create(topo);
    sx_analytic_options o = sx_analytic_default_options(c);
    sx_analytic_stats s;
    if (sx_analytic_run(c, topo, &o, r, &s, err, sizeof err) != SX_OK) {
        fprintf(stderr, "%s: %s\n", c->path, err);
        exit(1);
    }
    return r;
}

/* Errors of a run against the reference on the sample rows both have (the stop rows
 * left out: they sit at different instants): theta (rad); each quantity group's worst
 * error over its peak in the reference: joint force vectors (force: over the largest
 * joint force; force_own: the worst joint's error over its own peak), hinge positions,
 * velocities, accelerations; prism_x and the base force against the joint-force peak. */
typedef struct run_errors {
    double theta, force, force_own, position, velocity, acceleration, prism, base;
    size_t rows;
} run_errors;

static inline run_errors errors_against(const sx_result *ref, const sx_result *r,
                                        const sx_topology *topo)
{
    run_errors e;
    memset(&e, 0, sizeof e);
    const size_t n = (ref->rows < r->rows ? ref->rows : r->rows) - 1;
    double peak[4] = {0.0, 0.0, 0.0, 0.0}, err[4] = {0.0, 0.0, 0.0, 0.0}, prism = 0.0, base = 0.0;
    double *jpeak = calloc((size_t)topo->joint_count, sizeof *jpeak);
    double *jerr = calloc((size_t)topo->joint_count, sizeof *jerr);
    for (size_t k = 0; k < n; k++) {
        sx_test_true(fabs(ref->t[k] - r->t[k]) < 1e-12, "row %zu at t %g and %g", k, ref->t[k],
                     r->t[k]);
        e.theta = fmax(e.theta, fabs(ref->theta[k] - r->theta[k]));
        for (int j = 0; j < topo->joint_count; j++) {
            const double *fa = sx_result_force(ref, k, j), *fb = sx_result_force(r, k, j);
            jpeak[j] = fmax(jpeak[j], hypot(fa[0], fa[1]));
            jerr[j] = fmax(jerr[j], hypot(fa[0] - fb[0], fa[1] - fb[1]));
            peak[0] = fmax(peak[0], jpeak[j]);
            err[0] = fmax(err[0], jerr[j]);
        }
        for (int p = 0; p < topo->point_count; p++) {
            const double *ha = sx_result_hinge(ref, k, p), *hb = sx_result_hinge(r, k, p);
            for (int g = 0; g < 3; g++) {
                const int i = 2 * g; /* x, vx, ax */
                peak[1 + g] = fmax(peak[1 + g], hypot(ha[i], ha[i + 1]));
                err[1 + g] = fmax(err[1 + g], hypot(ha[i] - hb[i], ha[i + 1] - hb[i + 1]));
            }
        }
        prism = fmax(prism, fabs(ref->prism_x[k] - r->prism_x[k]));
        const double *ba = sx_result_base(ref, k), *bb = sx_result_base(r, k);
        base = fmax(base, hypot(ba[0] - bb[0], ba[1] - bb[1]));
    }
    e.force = err[0] / peak[0];
    for (int j = 0; j < topo->joint_count; j++) {
        e.force_own = fmax(e.force_own, jerr[j] / jpeak[j]);
    }
    free(jpeak);
    free(jerr);
    e.position = err[1] / peak[1];
    e.velocity = err[2] / peak[2];
    e.acceleration = err[3] / peak[3];
    e.prism = prism / peak[0];
    e.base = base / peak[0];
    e.rows = n;
    return e;
}

/* Errors of the stop rows (each run's last row, paired whatever their instants) over the
 * reference's peaks of every row: theta (rad), joint force vectors, hinge positions,
 * velocities, accelerations; rows = 1. */
static inline run_errors stop_row_errors(const sx_result *ref, const sx_result *r,
                                         const sx_topology *topo)
{
    run_errors e;
    memset(&e, 0, sizeof e);
    const size_t ka = ref->rows - 1, kb = r->rows - 1;
    double peak[4] = {0.0, 0.0, 0.0, 0.0}, err[4] = {0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0; k < ref->rows; k++) {
        for (int j = 0; j < topo->joint_count; j++) {
            const double *f = sx_result_force(ref, k, j);
            peak[0] = fmax(peak[0], hypot(f[0], f[1]));
        }
        for (int p = 0; p < topo->point_count; p++) {
            const double *h = sx_result_hinge(ref, k, p);
            for (int g = 0; g < 3; g++) {
                peak[1 + g] = fmax(peak[1 + g], hypot(h[2 * g], h[2 * g + 1]));
            }
        }
    }
    for (int j = 0; j < topo->joint_count; j++) {
        const double *fa = sx_result_force(ref, ka, j), *fb = sx_result_force(r, kb, j);
        err[0] = fmax(err[0], hypot(fa[0] - fb[0], fa[1] - fb[1]));
    }
    for (int p = 0; p < topo->point_count; p++) {
        const double *ha = sx_result_hinge(ref, ka, p), *hb = sx_result_hinge(r, kb, p);
        for (int g = 0; g < 3; g++) {
            const int i = 2 * g;
            err[1 + g] = fmax(err[1 + g], hypot(ha[i] - hb[i], ha[i + 1] - hb[i + 1]));
        }
    }
    e.theta = fabs(ref->theta[ka] - r->theta[kb]);
    e.force = err[0] / peak[0];
    e.position = err[1] / peak[1];
    e.velocity = err[2] / peak[2];
    e.acceleration = err[3] / peak[3];
    e.prism = fabs(ref->prism_x[ka] - r->prism_x[kb]) / peak[0];
    e.rows = 1;
    return e;
}

#endif
