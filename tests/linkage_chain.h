/* linkage_chain.h -- the paper's scissor chain (docs/model.md) built through the linkage
 * builder (mechanism/mechanism_linkage.h), for the tests and the benchmark of the general solver:
 * N units of two poles a_t, b_t (uniform rods of length l pivoted at their middles k_t),
 * neighbouring units sharing their end hinges, j_11 pinned at O, i_11 on the slide block
 * K0 that moves along Y, the drive force F on K0 along +Y; the input is theta, the angle
 * of the pivot k_1 (phi(a_1) - phi(b_1)). Bodies are numbered along the chain (a_1, b_1,
 * a_2, ..., K0 last), so the constraint Jacobian is banded. The joint names and their
 * first/second members are those of forces.csv. */
#ifndef SX_TEST_LINKAGE_CHAIN_H
#define SX_TEST_LINKAGE_CHAIN_H

#include "mechanism_linkage.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct chain_spec {
    int units;
    double pole_length, pole_mass, pole_inertia, slider_mass, slider_force;
    double theta0, omega0, theta_stop, t_end, sample_interval, tolerance;
    /* optional (zero: none) */
    double gravity[2], tip_force_i[2], tip_force_j[2];
    double pivot_stiffness, pivot_free_angle, pivot_damping;
    const sx_case *drive; /* NULL: force mode; else its table or motion drive */
} chain_spec;

static inline sx_linkage *chain_build(const chain_spec *c)
{
    sx_linkage *L = sx_linkage_create("scissor chain");
    if (L == NULL)
        return NULL;
    const double l = c->pole_length, th = c->theta0;
    const double w = l * cos(th / 2), h = l * sin(th / 2);
    int a_prev = -1, b_prev = -1, a_i2 = -1, b_j2 = -1, a1_k = -1;
    char name[32];
    for (int t = 1; t <= c->units; t++) {
        snprintf(name, sizeof name, "a_%d", t);
        int a = sx_linkage_add_body(L, name, c->pole_mass, c->pole_inertia, l / 2, 0);
        L->bodies[a].pose[0] = (t - 1) * w, L->bodies[a].pose[1] = 0, L->bodies[a].pose[2] = th / 2;
        snprintf(name, sizeof name, "b_%d", t);
        int b = sx_linkage_add_body(L, name, c->pole_mass, c->pole_inertia, l / 2, 0);
        L->bodies[b].pose[0] = (t - 1) * w, L->bodies[b].pose[1] = h, L->bodies[b].pose[2] = -th / 2;
        int a_j1 = sx_linkage_add_point(L, a, "j1", 0, 0);
        int a_k = sx_linkage_add_point(L, a, "k", l / 2, 0);
        int a_i2_now = sx_linkage_add_point(L, a, "i2", l, 0);
        int b_i1 = sx_linkage_add_point(L, b, "i1", 0, 0);
        int b_k = sx_linkage_add_point(L, b, "k", l / 2, 0);
        int b_j2_now = sx_linkage_add_point(L, b, "j2", l, 0);
        snprintf(name, sizeof name, "k_%d", t);
        sx_linkage_add_revolute(L, name, a_k, b_k); /* on a_t by b_t */
        if (t == 1) {
            a1_k = a_k;
            int o = sx_linkage_add_point(L, SX_LINK_GROUND, "O", 0, 0);
            int k0 = sx_linkage_add_body(L, "K0", c->slider_mass, 0.0, 0, 0);
            L->bodies[k0].pose[1] = h;
            int k0_p = sx_linkage_add_point(L, k0, "i", 0, 0);
            sx_linkage_add_revolute(L, "i_11", b_i1, k0_p); /* on b_1 by K0 */
            sx_linkage_add_revolute(L, "j_11", a_j1, o);    /* on a_1 by the ground */
            sx_linkage_add_prismatic(L, "K0_guide", k0_p, o, 0, 1, 1);
            L->drive.site = SX_DRIVE_SITE_POINT;
            L->drive.point = k0_p;
            L->drive.direction[0] = 0, L->drive.direction[1] = 1;
            L->drive.mode = SX_DRIVE_FORCE;
            L->drive.magnitude = c->slider_force;
        } else {
            snprintf(name, sizeof name, "i_%d2", t - 1);
            sx_linkage_add_revolute(L, name, a_i2, b_i1); /* on a_(t-1) by b_t */
            snprintf(name, sizeof name, "j_%d2", t - 1);
            sx_linkage_add_revolute(L, name, b_j2, a_j1); /* on b_(t-1) by a_t */
        }
        if (c->pivot_stiffness != 0.0 || c->pivot_damping != 0.0) {
            sx_link_load ld = {0};
            snprintf(ld.name, sizeof ld.name, "spring_%d", t);
            ld.type = SX_LOAD_TORSION;
            snprintf(name, sizeof name, "k_%d", t);
            ld.joint = sx_linkage_find_joint(L, name);
            ld.point[0] = ld.point[1] = ld.body = -1;
            ld.stiffness = c->pivot_stiffness;
            ld.free_value = c->pivot_free_angle;
            ld.damping = c->pivot_damping;
            sx_linkage_add_load(L, &ld);
        }
        if (t == c->units) { /* the tip loads at i_N2, j_N2 */
            for (int side = 0; side < 2; side++) {
                const double *f = side == 0 ? c->tip_force_i : c->tip_force_j;
                if (f[0] == 0.0 && f[1] == 0.0)
                    continue;
                sx_link_load ld = {0};
                snprintf(ld.name, sizeof ld.name, side == 0 ? "tip_i" : "tip_j");
                ld.type = SX_LOAD_POINT_FORCE;
                ld.point[0] = side == 0 ? a_i2_now : b_j2_now;
                ld.point[1] = ld.body = ld.joint = -1;
                ld.value[0] = f[0], ld.value[1] = f[1];
                sx_linkage_add_load(L, &ld);
            }
        }
        a_prev = a, b_prev = b, a_i2 = a_i2_now, b_j2 = b_j2_now;
    }
    L->gravity[0] = c->gravity[0], L->gravity[1] = c->gravity[1];
    if (c->drive != NULL && c->drive->drive_mode == SX_DRIVE_TABLE) {
        const int n = c->drive->force_table_rows;
        L->drive.mode = SX_DRIVE_TABLE;
        L->drive.table_rows = n;
        L->drive.table_t = malloc((size_t)n * sizeof(double));
        L->drive.table_f = malloc((size_t)n * sizeof(double));
        if (L->drive.table_t && L->drive.table_f)
            for (int k = 0; k < n; k++)
                L->drive.table_t[k] = c->drive->force_table_t[k],
                L->drive.table_f[k] = c->drive->force_table_f[k];
    } else if (c->drive != NULL && c->drive->drive_mode == SX_DRIVE_MOTION) {
        L->drive.mode = SX_DRIVE_MOTION;
        L->drive.profile = c->drive->motion_profile;
        L->drive.motion_time = c->drive->motion_time;
    }
    (void)a_prev, (void)b_prev, (void)a1_k;
    L->input.kind = SX_INPUT_JOINT_ANGLE;
    L->input.index = sx_linkage_find_joint(L, "k_1");
    L->input.value = c->theta0;
    L->input.rate = c->omega0;
    L->input.stop = c->theta_stop;
    L->t_end = c->t_end;
    L->sample_interval = c->sample_interval;
    L->tolerance = c->tolerance;
    return L;
}

#endif
