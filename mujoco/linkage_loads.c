/* linkage_loads.c -- a linkage model's loads (point forces, body torques, torsion and
 * point-to-point springs-dampers, the drive, the massless stand-ins' weight cancelled) as
 * wrenches on its bodies, applied in the passive callback; the connects' convective term
 * added to efc_aref in the control callback. */
#include "mujoco_linkage.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ------------------------------------------------------------ the loads */

static void add_force(const lm_world *w, int b, const double r[2], const double f[2])
{
    if (b == SX_LINK_GROUND) {
        return;
    }
    double *o = w->wrench + 3 * b;
    o[0] += f[0];
    o[1] += f[1];
    o[2] += r[0] * f[1] - r[1] * f[0];
}

static void add_torque(const lm_world *w, int b, double tau)
{
    if (b != SX_LINK_GROUND) {
        w->wrench[3 * b + 2] += tau;
    }
}

static const double *site_pos(const lm_world *w, const mjData *d, int p)
{
    return d->site_xpos + 3 * w->point_site[p];
}

static void site_vel(const lm_world *w, const mjData *d, int p, double v[2])
{
    if (w->L->points[p].body == SX_LINK_GROUND) {
        v[0] = v[1] = 0.0;
        return;
    }
    double res[6];
    mj_objectVelocity(w->m, d, mjOBJ_SITE, w->point_site[p], res, 0);
    v[0] = res[3];
    v[1] = res[4];
}

static double body_omega(const lm_world *w, const mjData *d, int b)
{
    if (b == SX_LINK_GROUND) {
        return 0.0;
    }
    return d->cvel[6 * w->body_id[b] + 2]; /* a body's omega about Z: its cvel's */
}

void lm_loads(const lm_world *w, const mjData *d, double t, double *damp_power)
{
    const sx_linkage *L = w->L;
    memset(w->wrench, 0, 3 * (size_t)L->body_count * sizeof *w->wrench);
    *damp_power = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        if (w->cancel[b] > 0.0) { /* a massless body's stand-in: no weight */
            const double *rc = d->xipos + 3 * w->body_id[b];
            const double f[2] = {-w->cancel[b] * L->gravity[0], -w->cancel[b] * L->gravity[1]};
            add_force(w, b, rc, f);
        }
    }
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        switch (ld->type) {
        case SX_LOAD_POINT_FORCE:
            add_force(w, L->points[ld->point[0]].body, site_pos(w, d, ld->point[0]), ld->value);
            break;
        case SX_LOAD_BODY_TORQUE:
            add_torque(w, ld->body, ld->value[0]);
            break;
        case SX_LOAD_TORSION: {
            const sx_link_joint *J = &L->joints[ld->joint];
            const double angle = lm_body_phi(w, d, J->body[0], w->phi_ref[J->body[0]]) -
                                 lm_body_phi(w, d, J->body[1], w->phi_ref[J->body[1]]);
            const double rate = body_omega(w, d, J->body[0]) - body_omega(w, d, J->body[1]);
            const double tau = -ld->stiffness * (angle - ld->free_value) - ld->damping * rate;
            add_torque(w, J->body[0], tau);
            add_torque(w, J->body[1], -tau);
            *damp_power += ld->damping * rate * rate;
            break;
        }
        case SX_LOAD_SPRING: {
            const double *r0 = site_pos(w, d, ld->point[0]), *r1 = site_pos(w, d, ld->point[1]);
            const double dx[2] = {r0[0] - r1[0], r0[1] - r1[1]}, len = hypot(dx[0], dx[1]);
            if (!(len > 0.0)) {
                break;
            }
            const double u[2] = {dx[0] / len, dx[1] / len};
            double v0[2], v1[2];
            site_vel(w, d, ld->point[0], v0);
            site_vel(w, d, ld->point[1], v1);
            const double rate = u[0] * (v0[0] - v1[0]) + u[1] * (v0[1] - v1[1]);
            const double T = ld->stiffness * (len - ld->free_value) + ld->damping * rate;
            const double f0[2] = {-T * u[0], -T * u[1]}, f1[2] = {T * u[0], T * u[1]};
            add_force(w, L->points[ld->point[0]].body, r0, f0);
            add_force(w, L->points[ld->point[1]].body, r1, f1);
            *damp_power += ld->damping * rate * rate;
            break;
        }
        }
    }
    const sx_link_drive *dr = &L->drive;
    if (dr->site == SX_DRIVE_SITE_NONE) {
        return;
    }
    const double mag = sx_drive_force(w->drive_case, t);
    if (dr->site == SX_DRIVE_SITE_POINT) {
        const double f[2] = {mag * dr->direction[0], mag * dr->direction[1]};
        add_force(w, L->points[dr->point].body, site_pos(w, d, dr->point), f);
    } else if (dr->site == SX_DRIVE_SITE_BODY) {
        add_torque(w, dr->body, mag);
    } else {
        const sx_link_joint *J = &L->joints[dr->joint];
        if (J->type == SX_LINK_REVOLUTE) {
            add_torque(w, J->body[0], mag);
            add_torque(w, J->body[1], -mag);
        } else { /* along the line's axis on the first member at its point, minus on the second */
            const double phi1 = lm_body_phi(w, d, J->body[1], w->phi_ref[J->body[1]]);
            const double f[2] = {mag * (cos(phi1) * J->axis[0] - sin(phi1) * J->axis[1]),
                                 mag * (sin(phi1) * J->axis[0] + cos(phi1) * J->axis[1])};
            const double g[2] = {-f[0], -f[1]};
            const double *r0 = site_pos(w, d, J->point[0]);
            add_force(w, J->body[0], r0, f);
            add_force(w, J->body[1], r0, g);
        }
    }
}

/* The passive callback: every load as a force and torque at each body's centre of mass
 * (mj_applyFT), at every evaluation, so that RK4's stages see their own state and time. */
void lm_passive(void *ctx, const mjModel *m, mjData *d)
{
    const lm_world *w = ctx;
    double damp;
    lm_loads(w, d, d->time, &damp);
    for (int b = 1; b < w->L->body_count; b++) {
        const double *o = w->wrench + 3 * b;
        if (o[0] == 0.0 && o[1] == 0.0 && o[2] == 0.0) {
            continue;
        }
        const double *rc = d->xipos + 3 * w->body_id[b];
        const double f[3] = {o[0], o[1], 0.0};
        const double tq[3] = {0.0, 0.0, o[2] - (rc[0] * o[1] - rc[1] * o[0])};
        mj_applyFT(m, d, f, tq, rc, w->body_id[b], d->qfrc_passive);
    }
}

/* ------------------------------------------------------------ the convective term */

/* MuJoCo's constraint model asks J qacc = aref of each connect row and leaves out the
 * convective term (dJ/dt) qvel of the anchors' relative acceleration: the soft
 * constraint's spring then absorbs it, an error ~ (dJ/dt) v tc^2 that grows with the
 * square of the speed (the slider-crank at 73 rad/s: 4e-2 rad of its crank angle, the
 * connect at B open by 1.9e-4 m). Tuned: that term is subtracted from efc_aref, the rows
 * then ask J qacc = aref - (dJ/dt) qvel, the acceleration of the exact constraint. */

/* (dJ/dt) qvel of each connect row from the velocity stage's cdof_dot (d/dt of the
 * dofs' motion axes, valid in the control callback): every body's spatial acceleration
 * at qacc = 0, sum of cdof_dot qvel from the root out, then the anchors' classical
 * accelerations (the difference on body1 minus on body2). Exact and O(bodies): the
 * former central difference J(q +- h qvel) qvel cost two kinematics passes per
 * evaluation (0.45 s of a 1.4 s force-table run; the same figures to 1e-9). */
static void convective_exact(lm_world *w, const mjModel *m, mjData *d)
{
    double *acc = w->conv_acc;
    mju_zero(acc, 6);
    for (int b = 1; b < m->nbody; b++) {
        mju_copy(acc + 6 * b, acc + 6 * m->body_parentid[b], 6);
        for (int k = 0; k < m->body_dofnum[b]; k++) {
            const int j = m->body_dofadr[b] + k;
            mju_addToScl(acc + 6 * b, d->cdof_dot + 6 * j, d->qvel[j], 6);
        }
    }
    for (int e = 0; e < m->neq; e++) {
        const sx_link_joint *J = &w->L->joints[w->eq_joint[e]];
        const int k1 = w->eq_flip[e];
        double *out = w->conv_rel + 3 * e;
        mju_zero3(out);
        for (int side = 0; side < 2; side++) {
            const int k = side == 0 ? k1 : 1 - k1, pt = J->point[k], b = J->body[k];
            if (b == SX_LINK_GROUND) {
                continue;
            }
            const int mb = w->body_id[b];
            double v[3], a[3];
            lm_point_motion(m, d, acc + 6 * mb, mb, d->site_xpos + 3 * w->point_site[pt], v, a);
            mju_addToScl3(out, a, side == 0 ? 1.0 : -1.0);
        }
    }
    for (int i = 0; i < d->nefc; i++) {
        if (d->efc_type[i] != mjCNSTR_EQUALITY) {
            continue;
        }
        int first = i;
        while (first > 0 && d->efc_type[first - 1] == mjCNSTR_EQUALITY &&
               d->efc_id[first - 1] == d->efc_id[i]) {
            first--;
        }
        d->efc_aref[i] -= w->conv_rel[3 * d->efc_id[i] + (i - first)];
    }
}

void lm_convective_correction(void *ctx, const mjModel *m, mjData *d)
{
    lm_world *w = ctx;
    if (m->neq == 0) {
        return;
    }
    convective_exact(w, m, d);
}

