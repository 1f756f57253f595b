/* evaluate.c -- the public one-state evaluator (analytic.h): eq. 33's terms, delta and
 * the hinge forces at a given state, for the audit and the probe in compare/. */
#include "analytic_ic.h"

#include <math.h>
#include <stdlib.h>

struct sx_analytic_eval {
    sx_ic *ic;
    sx_eom eom;
};

sx_analytic_eval *sx_analytic_eval_create(const sx_case *c, const sx_topology *topo)
{
    sx_analytic_eval *e = calloc(1, sizeof *e);
    if (e == NULL) {
        return NULL;
    }
    e->ic = sx_ic_create(c, topo);
    if (e->ic == NULL) {
        free(e);
        return NULL;
    }
    sx_eom_init(&e->eom, e->ic);
    return e;
}

void sx_analytic_eval_destroy(sx_analytic_eval *e)
{
    if (e != NULL) {
        sx_ic_destroy(e->ic);
        free(e);
    }
}

void sx_analytic_terms(sx_analytic_eval *e, sx_eom_method method, double theta,
                       sx_eom_terms *out)
{
    if (method == SX_EOM_IC) {
        sx_ic_eval(e->ic, theta);
        sx_eom_terms_eval(e->ic, 0.0, 0.0, out);
        return;
    }
    /* eq. 35's numerator 24 F l cos(theta/2) read as 48 Q */
    const sx_case *c = e->eom.mech;
    const double q = 24.0 * c->slider_force * c->pole_length * cos(0.5 * theta) / 48.0;
    const double d0 = sx_eom_delta(&e->eom, method, 0.0, theta, 0.0);
    const double d1 = sx_eom_delta(&e->eom, method, 0.0, theta, 1.0);
    out->force = q;
    out->drive_lever = 0.5 * c->pole_length * cos(0.5 * theta);
    out->inertia = q / d0;
    out->velocity = out->inertia * (d0 - d1);
}

double sx_analytic_delta(const sx_analytic_eval *e, sx_eom_method method, double theta,
                         double omega)
{
    return sx_eom_delta(&e->eom, method, 0.0, theta, omega);
}

double sx_analytic_drive_force(const sx_analytic_eval *e, double t, double theta, double omega,
                               double delta)
{
    const sx_case *c = e->eom.mech;
    return c->drive_mode == SX_DRIVE_MOTION ? sx_eom_inverse_drive(&e->eom, t, theta, omega, delta)
                                            : sx_drive_force(c, t);
}

sx_status sx_analytic_forces(sx_analytic_eval *e, double theta, double omega, double delta,
                             double *force_row, double *prism_x, double *k0_residual)
{
    double prism = 0.0, k0 = 0.0;
    sx_ic_eval_bodies(e->ic, theta);
    const double drive = sx_analytic_drive_force(e, 0.0, theta, omega, delta);
    sx_status st = sx_forces_eval(e->ic, omega, delta, drive, force_row, &prism, &k0);
    if (prism_x != NULL) {
        *prism_x = prism;
    }
    if (k0_residual != NULL) {
        *k0_residual = k0;
    }
    return st;
}
