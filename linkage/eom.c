/* eom.c -- the loads as wrenches on the bodies and the equation of motion by virtual
 * work (paper eq. 33, generalised): M(s) s'' + C(s) s'^2 = Q(s, s', t) with
 *   M = sum_b m_b |J_cb|^2 + I_b J_phib^2,  C = sum_b m_b J_cb . H_cb + I_b J_phib H_phib,
 *   Q = sum_b w_b . J_b  (w_b: force and moment about the frame origin of body b).
 * Loads: gravity at every centre of mass, constant point forces and body torques,
 * torsion springs-dampers on revolute joints, point-to-point springs-dampers, the drive. */
#include "linkage_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Force f at world point r on body b: into w (the ground takes nothing). */
static void add_force(const lk_model *M, const double *q, int b, const double r[2],
                      const double f[2], double *w)
{
    if (b == SX_LINK_GROUND)
        return;
    double pose[3];
    lk_body_pose(M, q, b, pose);
    double *wb = w + 3 * (b - 1);
    wb[0] += f[0];
    wb[1] += f[1];
    wb[2] += (r[0] - pose[0]) * f[1] - (r[1] - pose[1]) * f[0];
}

static void add_torque(int b, double tau, double *w)
{
    if (b != SX_LINK_GROUND)
        w[3 * (b - 1) + 2] += tau;
}

static double body_angle(const double *q, int b)
{
    return b == SX_LINK_GROUND ? 0.0 : q[3 * (b - 1) + 2];
}

/* The unit axis of a prismatic joint in the world, e = R(phi_1) axis. */
static void joint_axis(const lk_model *M, const double *q, const sx_link_joint *j, double e[2])
{
    double c, s;
    lk_rotation(M, q, j->body[1], &c, &s);
    e[0] = c * j->axis[0] - s * j->axis[1];
    e[1] = s * j->axis[0] + c * j->axis[1];
}

/* The drive at magnitude mag as wrenches. */
static void drive_wrench(const lk_model *M, const double *q, double mag, double *w)
{
    const sx_link_drive *d = &M->L->drive;
    double r[2], v[2];
    switch (d->site) {
    case SX_DRIVE_SITE_NONE:
        break;
    case SX_DRIVE_SITE_POINT: {
        lk_point_world(M, q, d->point, r, v);
        const double f[2] = {mag * d->direction[0], mag * d->direction[1]};
        add_force(M, q, M->L->points[d->point].body, r, f, w);
        break;
    }
    case SX_DRIVE_SITE_JOINT: {
        const sx_link_joint *j = &M->L->joints[d->joint];
        if (j->type == SX_LINK_REVOLUTE) {
            add_torque(j->body[0], mag, w);
            add_torque(j->body[1], -mag, w);
        } else { /* along the axis on body[0] at its point, the reaction on body[1] there */
            double e[2];
            joint_axis(M, q, j, e);
            lk_point_world(M, q, j->point[0], r, v);
            const double f[2] = {mag * e[0], mag * e[1]}, g[2] = {-f[0], -f[1]};
            add_force(M, q, j->body[0], r, f, w);
            add_force(M, q, j->body[1], r, g, w);
        }
        break;
    }
    case SX_DRIVE_SITE_BODY:
        add_torque(d->body, mag, w);
        break;
    }
}

double lk_drive_magnitude(const lk_model *M, double t)
{
    if (M->L->drive.site == SX_DRIVE_SITE_NONE)
        return 0.0;
    return sx_drive_force(M->drive_case, t);
}

void lk_wrenches(const lk_model *M, const lk_state *st, double rate, double t, double drive,
                 double *w)
{
    (void)t;
    const sx_linkage *L = M->L;
    const double *q = st->q;
    memset(w, 0, (size_t)M->n * sizeof *w);
    const int gravity = L->gravity[0] != 0.0 || L->gravity[1] != 0.0; /* else it adds zeros */
    for (int b = 1; gravity && b < L->body_count; b++) {
        double rc[2];
        lk_com_position(M, q, b, rc);
        const double f[2] = {L->bodies[b].mass * L->gravity[0], L->bodies[b].mass * L->gravity[1]};
        add_force(M, q, b, rc, f, w);
    }
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        double r0[2], v0[2], r1[2], v1[2];
        switch (ld->type) {
        case SX_LOAD_POINT_FORCE:
            lk_point_world(M, q, ld->point[0], r0, v0);
            add_force(M, q, L->points[ld->point[0]].body, r0, ld->value, w);
            break;
        case SX_LOAD_BODY_TORQUE:
            add_torque(ld->body, ld->value[0], w);
            break;
        case SX_LOAD_TORSION: {
            const sx_link_joint *j = &L->joints[ld->joint];
            const double angle = body_angle(q, j->body[0]) - body_angle(q, j->body[1]);
            const double rel = (body_angle(st->J, j->body[0]) - body_angle(st->J, j->body[1])) * rate;
            const double tau = -ld->stiffness * (angle - ld->free_value) - ld->damping * rel;
            add_torque(j->body[0], tau, w);
            add_torque(j->body[1], -tau, w);
            break;
        }
        case SX_LOAD_SPRING: {
            lk_point_world(M, q, ld->point[0], r0, v0);
            lk_point_world(M, q, ld->point[1], r1, v1);
            const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]}, len = hypot(d[0], d[1]);
            if (!(len > 0.0))
                break; /* no direction: the points coincide */
            const double u[2] = {d[0] / len, d[1] / len};
            double Jp0[2], Hp0[2], Jp1[2], Hp1[2];
            lk_point_ic(M, st, ld->point[0], Jp0, Hp0);
            lk_point_ic(M, st, ld->point[1], Jp1, Hp1);
            const double dlen = (u[0] * (Jp0[0] - Jp1[0]) + u[1] * (Jp0[1] - Jp1[1])) * rate;
            const double T = ld->stiffness * (len - ld->free_value) + ld->damping * dlen;
            const double f0[2] = {-T * u[0], -T * u[1]}, f1[2] = {T * u[0], T * u[1]};
            add_force(M, q, L->points[ld->point[0]].body, r0, f0, w);
            add_force(M, q, L->points[ld->point[1]].body, r1, f1, w);
            break;
        }
        }
    }
    if (drive != 0.0)
        drive_wrench(M, q, drive, w);
}

static double dot_n(const double *a, const double *b, int n)
{
    double s = 0.0;
    for (int k = 0; k < n; k++)
        s += a[k] * b[k];
    return s;
}

double lk_drive_lever(const lk_model *M, const lk_state *st)
{
    if (M->L->drive.site == SX_DRIVE_SITE_NONE)
        return 0.0;
    double *w = M->scratch; /* the model's: no allocation per evaluation */
    memset(w, 0, (size_t)M->n * sizeof *w);
    drive_wrench(M, st->q, 1.0, w);
    return dot_n(w, st->J, M->n);
}

/* The dampers' dissipation rate at s' = rate. */
static double damper_loss(const lk_model *M, const lk_state *st, double rate)
{
    const sx_linkage *L = M->L;
    double loss = 0.0;
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        if (ld->damping == 0.0)
            continue;
        if (ld->type == SX_LOAD_TORSION) {
            const sx_link_joint *j = &L->joints[ld->joint];
            const double rel = (body_angle(st->J, j->body[0]) - body_angle(st->J, j->body[1])) * rate;
            loss += ld->damping * rel * rel;
        } else if (ld->type == SX_LOAD_SPRING) {
            double r0[2], v0[2], r1[2], v1[2], Jp0[2], Hp0[2], Jp1[2], Hp1[2];
            lk_point_world(M, st->q, ld->point[0], r0, v0);
            lk_point_world(M, st->q, ld->point[1], r1, v1);
            const double d[2] = {r0[0] - r1[0], r0[1] - r1[1]}, len = hypot(d[0], d[1]);
            if (!(len > 0.0))
                continue;
            lk_point_ic(M, st, ld->point[0], Jp0, Hp0);
            lk_point_ic(M, st, ld->point[1], Jp1, Hp1);
            const double dlen =
                (d[0] * (Jp0[0] - Jp1[0]) + d[1] * (Jp0[1] - Jp1[1])) / len * rate;
            loss += ld->damping * dlen * dlen;
        }
    }
    return loss;
}

void lk_eom_eval(const lk_model *M, const lk_state *st, double rate, double t, double drive,
                 lk_eom_terms *out)
{
    const sx_linkage *L = M->L;
    double mass = 0.0, conv = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        double Jc[3], Hc[3];
        lk_com_ic(M, st, b, Jc, Hc);
        const double m = L->bodies[b].mass, I = L->bodies[b].inertia;
        mass += m * (Jc[0] * Jc[0] + Jc[1] * Jc[1]) + I * Jc[2] * Jc[2];
        conv += m * (Jc[0] * Hc[0] + Jc[1] * Hc[1]) + I * Jc[2] * Hc[2];
    }
    double *w = M->scratch;
    lk_wrenches(M, st, rate, t, isfinite(drive) ? drive : 0.0, w);
    const double Q = dot_n(w, st->J, M->n);
    out->mass = mass;
    out->convective = conv;
    out->force = Q;
    out->lever = lk_drive_lever(M, st);
    out->damper_loss = damper_loss(M, st, rate);
}

void lk_energy(const lk_model *M, const lk_state *st, double rate, double drive_const,
               double *kinetic, double *spring, double *potential)
{
    const sx_linkage *L = M->L;
    const double *q = st->q;
    double T = 0.0, V = 0.0, P = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        double Jc[3], Hc[3], rc[2];
        lk_com_ic(M, st, b, Jc, Hc);
        const double m = L->bodies[b].mass, I = L->bodies[b].inertia;
        T += 0.5 * rate * rate * (m * (Jc[0] * Jc[0] + Jc[1] * Jc[1]) + I * Jc[2] * Jc[2]);
        lk_com_position(M, q, b, rc);
        P -= m * (L->gravity[0] * rc[0] + L->gravity[1] * rc[1]);
    }
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        double r0[2], v0[2], r1[2], v1[2];
        switch (ld->type) {
        case SX_LOAD_POINT_FORCE:
            lk_point_world(M, q, ld->point[0], r0, v0);
            P -= ld->value[0] * r0[0] + ld->value[1] * r0[1];
            break;
        case SX_LOAD_BODY_TORQUE:
            P -= ld->value[0] * body_angle(q, ld->body);
            break;
        case SX_LOAD_TORSION: {
            const sx_link_joint *j = &L->joints[ld->joint];
            const double e = body_angle(q, j->body[0]) - body_angle(q, j->body[1]) - ld->free_value;
            V += 0.5 * ld->stiffness * e * e;
            break;
        }
        case SX_LOAD_SPRING: {
            lk_point_world(M, q, ld->point[0], r0, v0);
            lk_point_world(M, q, ld->point[1], r1, v1);
            const double e = hypot(r0[0] - r1[0], r0[1] - r1[1]) - ld->free_value;
            V += 0.5 * ld->stiffness * e * e;
            break;
        }
        }
    }
    const sx_link_drive *d = &L->drive;
    if (drive_const != 0.0 && d->site != SX_DRIVE_SITE_NONE) {
        double coord = 0.0, r[2], v[2];
        if (d->site == SX_DRIVE_SITE_POINT) {
            lk_point_world(M, q, d->point, r, v);
            coord = d->direction[0] * r[0] + d->direction[1] * r[1];
        } else if (d->site == SX_DRIVE_SITE_BODY) {
            coord = body_angle(q, d->body);
        } else {
            const sx_link_joint *j = &L->joints[d->joint];
            if (j->type == SX_LINK_REVOLUTE) {
                coord = body_angle(q, j->body[0]) - body_angle(q, j->body[1]);
            } else {
                double e[2], r1[2], v1[2];
                joint_axis(M, q, j, e);
                lk_point_world(M, q, j->point[0], r, v);
                lk_point_world(M, q, j->point[1], r1, v1);
                coord = e[0] * (r[0] - r1[0]) + e[1] * (r[1] - r1[1]);
            }
        }
        P -= drive_const * coord;
    }
    *kinetic = T;
    *spring = V;
    *potential = P;
}
