/* world.c -- the scissor chain's ODE world at any state, step by step (odesim.h's
 * sx_odesim_world_*, the force probe): the case's linkage (sx_linkage_from_case) assembled
 * at (theta, omega) on the linkage's world (linkage_world.c), its joint feedback read in the
 * docs/model.md convention through the scissor mapping (sx_linkage_scissor_map). */
#include "odesim_linkage_internal.h"
#include "mechanism_linkage_scissor.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The probe's warm-up steps (the run's, linkage_run.c): their feedback is replaced by the
 * linear extrapolation from the two steps after them. */
#define WARMUP 3

struct sx_odesim_world {
    sx_case c;                /* the case, started at the world's (theta, omega) */
    const sx_topology *topo;
    sx_linkage *L;
    lo_world *lw;
    lo_point_servo servo;     /* K0's servo in motion mode */
    int *point_of, *joint_of; /* the scissor mapping */
    int guide;                /* K0's guide joint (prism_x) */
    double *angle_ref;        /* [joint_count] the joints' angles at the start */
};

/* The scissor case's position analysis for K0's servo: every body's pose at theta_1 =
 * theta in closed form (sx_scissor_linkage_poses). */
static sx_status scissor_poses(const void *ctx, double theta, double *q, char *err,
                               size_t errlen)
{
    return sx_scissor_linkage_poses(ctx, theta, q, err, errlen);
}

lo_point_servo sx_odesim_scissor_servo(const sx_case *c)
{
    const lo_point_servo s = {.poses = scissor_poses, .ctx = c};
    return s;
}

void sx_odesim_world_destroy(sx_odesim_world *w)
{
    if (w == NULL) {
        return;
    }
    lo_world_destroy(w->lw);
    sx_linkage_destroy(w->L);
    free(w->point_of);
    free(w->joint_of);
    free(w->angle_ref);
    free(w);
}

sx_status sx_odesim_world_create(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 sx_odesim_world **out, char *err, size_t errlen)
{
    *out = NULL;
    sx_odesim_world *w = calloc(1, sizeof *w);
    if (w == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        return SX_ERR_NOMEM;
    }
    w->c = *c; /* read only; its tables stay the caller's */
    w->c.theta0 = theta;
    w->c.omega0 = omega;
    w->topo = topo;
    w->servo = sx_odesim_scissor_servo(&w->c);
    sx_status st = sx_linkage_from_case(&w->c, &w->L, err, errlen);
    if (st == SX_OK) {
        w->point_of = calloc((size_t)topo->point_count + 1, sizeof *w->point_of);
        w->joint_of = calloc((size_t)topo->joint_count + 1, sizeof *w->joint_of);
        w->angle_ref = calloc((size_t)w->L->joint_count + 1, sizeof *w->angle_ref);
        st = w->point_of && w->joint_of && w->angle_ref ? SX_OK : SX_ERR_NOMEM;
        if (st != SX_OK) {
            snprintf(err, errlen, "ode: out of memory");
        }
    }
    if (st == SX_OK) {
        st = sx_linkage_scissor_map(topo, w->L, w->point_of, w->joint_of, &w->guide, err, errlen);
    }
    if (st == SX_OK) {
        sx_odesim_linkage_stats stats;
        memset(&stats, 0, sizeof stats);
        st = lo_world_create(w->L, opt, c->drive_mode == SX_DRIVE_MOTION ? &w->servo : NULL,
                             &w->lw, &stats, err, errlen);
    }
    if (st != SX_OK) {
        sx_odesim_world_destroy(w);
        return st;
    }
    for (int k = 0; k < w->L->joint_count; k++) { /* phi(body[0]) - phi(body[1]) at t = 0 */
        const sx_link_joint *j = &w->L->joints[k];
        const double p0 = j->body[0] == SX_LINK_GROUND ? 0.0 : w->lw->q[3 * (j->body[0] - 1) + 2];
        const double p1 = j->body[1] == SX_LINK_GROUND ? 0.0 : w->lw->q[3 * (j->body[1] - 1) + 2];
        w->angle_ref[k] = p0 - p1;
    }
    *out = w;
    return SX_OK;
}

sx_status sx_odesim_world_step(sx_odesim_world *w, double dt, char *err, size_t errlen)
{
    return lo_world_step_ref(w->lw, dt, w->angle_ref, err, errlen);
}

void sx_odesim_world_forces(const sx_odesim_world *w, double *force_row, double *prism_x)
{
    for (int j = 0; j < w->topo->joint_count; j++) {
        lo_joint_force(w->lw, w->joint_of[j], force_row + 2 * j);
    }
    double guide[2];
    lo_joint_force(w->lw, w->guide, guide);
    *prism_x = guide[0];
}

double sx_odesim_world_drive_force(const sx_odesim_world *w)
{
    return w->c.drive_mode == SX_DRIVE_MOTION ? lo_servo_force(w->lw) : w->lw->drive_applied;
}

double sx_odesim_world_omega(const sx_odesim_world *w)
{
    const dReal *wa = dBodyGetAngularVel(w->lw->body[sx_scissor_body_pole(1, SX_POLE_A)]);
    const dReal *wb = dBodyGetAngularVel(w->lw->body[sx_scissor_body_pole(1, SX_POLE_B)]);
    return wa[2] - wb[2];
}

dWorldID sx_odesim_world_ode(const sx_odesim_world *w)
{
    return w->lw->world;
}

long sx_odesim_world_steps(const sx_odesim_world *w)
{
    return w->lw->steps;
}

long sx_odesim_world_messages(const sx_odesim_world *w)
{
    return sx_odesim_message_count() - w->lw->messages_at_create;
}

/* out[i] = a[i] + f (b[i] - a[i]), i < n: the warm-up steps' values (f < 0) extrapolated
 * linearly from two later steps (error O(dt^2); odesim/README.md). */
static void extrapolate(const double *a, const double *b, double f, double *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        out[i] = a[i] + f * (b[i] - a[i]);
    }
}

sx_status sx_odesim_probe_forces(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 double *force_row, double *prism_x, double *delta, char *err,
                                 size_t errlen)
{
    sx_odesim_world *w = NULL;
    sx_status st = sx_odesim_world_create(c, topo, opt, theta, omega, &w, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    const size_t nf = (size_t)topo->joint_count * 2;
    double *fa = calloc(nf, sizeof *fa), *fb = calloc(nf, sizeof *fb);
    if (fa == NULL || fb == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        st = SX_ERR_NOMEM;
        goto done;
    }
    /* the run's start: the leapfrog's half step, or the servo's start on the profile */
    st = c->drive_mode == SX_DRIVE_MOTION
             ? lo_world_motion_start(w->lw, opt->dt, w->angle_ref, err, errlen)
             : lo_world_stagger(w->lw, opt->dt, w->angle_ref, err, errlen);
    double pa = 0.0, pb = 0.0, omega_before = 0.0, da = 0.0, db = 0.0;
    for (int n = 0; st == SX_OK && n < WARMUP + 2; n++) {
        omega_before = sx_odesim_world_omega(w);
        st = sx_odesim_world_step(w, opt->dt, err, errlen);
        if (st == SX_OK && n == WARMUP) {
            sx_odesim_world_forces(w, fa, &pa);
            da = (sx_odesim_world_omega(w) - omega_before) / opt->dt;
        } else if (st == SX_OK && n == WARMUP + 1) {
            sx_odesim_world_forces(w, fb, &pb);
            db = (sx_odesim_world_omega(w) - omega_before) / opt->dt;
        }
    }
    if (st == SX_OK) {
        const double f = (double)(0 - WARMUP); /* linear extrapolation to step 0 */
        extrapolate(fa, fb, f, force_row, nf);
        extrapolate(&pa, &pb, f, prism_x, 1);
        if (delta != NULL) {
            extrapolate(&da, &db, f, delta, 1);
        }
    }
done:
    free(fa);
    free(fb);
    sx_odesim_world_destroy(w);
    return st;
}
