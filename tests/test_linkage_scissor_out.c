/* test_linkage_scissor_out.c -- mechanism/linkage_scissor_result.c: a linkage result of a scissor
 * case mapped onto the scissor result format. The linkage result is synthesised here
 * from the closed-form configurations (sx_scissor_configuration) at a few theta_1, with
 * every reaction a number that encodes its joint, so that a point, a joint or a sign
 * in the wrong place shows: hinges equal sx_reference_point (equal units), forces land
 * by name, prism_x is the guide's, the base wrench follows, and the files read back
 * (sx_result_read) with theta_2..theta_N, omega_2..omega_N when the units differ and the
 * five columns of analytic/ when they do not. */
#include "mechanism_linkage_scissor.h"
#include "mechanism_linkage_result.h"
#include "mechanism.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { ROWS = 4 };

/* Rows k = 0..ROWS-1 at theta_1 = theta0 - 0.05 k: bodies' poses from the configuration,
 * points from them, velocities 1000 + index (a marker), reactions 10 j + 1, 10 j + 2. */
static sx_linkage_result *synthesise(const sx_case *c, const sx_linkage *L)
{
    sx_linkage_result *r = calloc(1, sizeof *r); /* freed by sx_linkage_result_destroy */
    r->body_count = L->body_count;
    r->point_count = L->point_count;
    r->joint_count = L->joint_count;
    r->rows = r->capacity = ROWS;
    r->t = calloc(ROWS, sizeof *r->t);
    r->input = calloc(3 * ROWS, sizeof *r->input);
    r->body = calloc((size_t)ROWS * L->body_count * SX_LB_FIELDS, sizeof *r->body);
    r->point = calloc((size_t)ROWS * L->point_count * SX_HINGE_FIELDS, sizeof *r->point);
    r->reaction = calloc((size_t)ROWS * L->joint_count * SX_LJ_FIELDS, sizeof *r->reaction);
    r->drive = calloc(ROWS, sizeof *r->drive);
    const int N = c->units;
    double(*pa)[3] = malloc((size_t)N * sizeof *pa), (*pb)[3] = malloc((size_t)N * sizeof *pb);
    char err[SX_ERRLEN];
    for (size_t k = 0; k < ROWS; k++) {
        const double theta = c->theta0 - 0.05 * (double)k;
        r->t[k] = 0.01 * (double)k;
        r->input[3 * k] = theta;
        r->input[3 * k + 1] = -1.5 - (double)k;
        r->input[3 * k + 2] = -7.0 - (double)k;
        r->drive[k] = -40.0 + (double)k;
        sx_test_true(sx_scissor_configuration(c, theta, pa, pb, NULL, NULL, err, sizeof err) ==
                         SX_OK,
                     "configuration at %g: %s", theta, err);
        double q[3 * (2 * SX_UNITS_MAX + 2)] = {0};
        for (int t = 1; t <= N; t++) {
            memcpy(q + 3 * sx_scissor_body_pole(t, SX_POLE_A), pa[t - 1], sizeof pa[0]);
            memcpy(q + 3 * sx_scissor_body_pole(t, SX_POLE_B), pb[t - 1], sizeof pb[0]);
            double *ba = sx_linkage_result_body(r, k, sx_scissor_body_pole(t, SX_POLE_A));
            double *bb = sx_linkage_result_body(r, k, sx_scissor_body_pole(t, SX_POLE_B));
            ba[SX_LB_PHI] = pa[t - 1][2];
            bb[SX_LB_PHI] = pb[t - 1][2];
            ba[SX_LB_OMEGA] = 0.3 * t;
            bb[SX_LB_OMEGA] = -0.2 * t;
        }
        const int k0 = sx_scissor_body_slider(N);
        q[3 * k0] = 0.0;
        q[3 * k0 + 1] = pb[0][1] - 0.5 * c->pole_length * sin(pb[0][2]); /* equal units only */
        for (int p = 0; p < L->point_count; p++) {
            const sx_link_point *pt = &L->points[p];
            const double *pose = q + 3 * pt->body;
            double *o = sx_linkage_result_point(r, k, p);
            o[SX_HX] = pose[0] + cos(pose[2]) * pt->local[0] - sin(pose[2]) * pt->local[1];
            o[SX_HY] = pose[1] + sin(pose[2]) * pt->local[0] + cos(pose[2]) * pt->local[1];
            for (int f = SX_HVX; f < SX_HINGE_FIELDS; f++) {
                o[f] = 1000.0 + 10.0 * p + f;
            }
        }
        for (int j = 0; j < L->joint_count; j++) {
            double *f = sx_linkage_result_reaction(r, k, j);
            f[SX_LJ_FX] = 10.0 * j + 1 + 0.001 * (double)k;
            f[SX_LJ_FY] = -(10.0 * j + 2);
            f[SX_LJ_MZ] = 0.0;
        }
    }
    free(pa);
    free(pb);
    return r;
}

static void check_case(const char *file)
{
    sx_case *c = malloc(sizeof *c);
    sx_test_load_case(file, c);
    const int equal = sx_case_units_equal(c, NULL, NULL);
    sx_linkage *L = NULL;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_linkage_from_case(c, &L, err, sizeof err) == SX_OK, "%s: %s", file, err);
    sx_topology *topo = sx_topology_create(c->units);
    sx_linkage_result *lr = synthesise(c, L);
    sx_result *res = sx_result_create(topo);
    sx_test_true(sx_linkage_scissor_result(c, topo, L, lr, res, err, sizeof err) == SX_OK,
                 "%s: mapped: %s", file, err);
    sx_test_true(res->rows == ROWS && res->unit_angles == !equal, "%s: %zu rows, unit angles %d",
                 file, res->rows, res->unit_angles);
    for (size_t k = 0; k < res->rows; k++) {
        sx_test_true(res->theta[k] == lr->input[3 * k] && res->omega[k] == lr->input[3 * k + 1] &&
                         res->delta[k] == lr->input[3 * k + 2] && res->drive_force[k] == lr->drive[k],
                     "%s row %zu: theta, omega, delta, drive_force", file, k);
        for (int j = 0; j < topo->joint_count; j++) {
            const double *f = sx_result_force(res, k, j);
            const int lj = sx_linkage_find_joint(L, topo->joints[j].name);
            sx_test_true(lj == j && f[0] == 10.0 * j + 1 + 0.001 * (double)k &&
                             f[1] == -(10.0 * j + 2),
                         "%s row %zu: %s's force from the linkage joint of its name", file, k,
                         topo->joints[j].name);
        }
        const int guide = topo->joint_count;
        sx_test_true(res->prism_x[k] == 10.0 * guide + 1 + 0.001 * (double)k,
                     "%s row %zu: prism_x is the guide's fx", file, k);
        const double *pin = sx_result_force(res, k, sx_joint_ground(c->units));
        sx_test_true(sx_result_base(res, k)[SX_BASE_FX] == -pin[0] - res->prism_x[k],
                     "%s row %zu: base_fx = -j_11's fx - prism_x", file, k);
        for (int p = 0; p < topo->point_count; p++) {
            const double *h = sx_result_hinge(res, k, p);
            if (equal) {
                double want[2];
                sx_reference_point(c, topo, res->theta[k], p, want);
                sx_test_abs(hypot(h[0] - want[0], h[1] - want[1]), 0.0, 3e-16,
                            "%s row %zu: %s at the closed form's position", file, k,
                            topo->points[p].name);
            }
            /* the velocity marker names the linkage point: on a pole, not on K0/ground */
            const int lp = (int)((h[SX_HVX] - 1000.0 - SX_HVX) / 10.0 + 0.5);
            sx_test_true(lp >= 0 && lp < L->point_count &&
                             strcmp(L->points[lp].name, topo->points[p].name) == 0 &&
                             L->points[lp].body >= 1 &&
                             L->points[lp].body < sx_scissor_body_slider(c->units),
                         "%s row %zu: %s from a pole's point of that name", file, k,
                         topo->points[p].name);
        }
        for (int t = 2; !equal && t <= c->units; t++) {
            const double *u = sx_result_unit_angle(res, k, t);
            sx_test_true(u[1] == 0.5 * t, "%s row %zu: omega_%d = omega(a) - omega(b)", file, k, t);
            (void)u;
        }
    }
    /* the files: written and read back */
    char dir[256];
    snprintf(dir, sizeof dir, "/tmp/sx_test_linkage_out_%d", (int)getpid());
    sx_test_true(sx_result_write(res, topo, dir, err, sizeof err) == SX_OK, "%s: write: %s", file,
                 err);
    char path[320], header[4096] = "";
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    FILE *f = fopen(path, "r");
    sx_test_true(f != NULL && fgets(header, sizeof header, f) != NULL, "%s: trajectory.csv", file);
    if (f != NULL) {
        fclose(f);
    }
    if (equal) {
        sx_test_true(strcmp(header, "t,theta,omega,delta,drive_force\n") == 0,
                     "%s: analytic's five columns: '%s'", file, header);
    } else {
        char want[4096] = "t,theta,omega,delta,drive_force";
        for (int q = 0; q < 2; q++) {
            for (int t = 2; t <= c->units; t++) {
                char col[32];
                snprintf(col, sizeof col, ",%s_%d", q ? "omega" : "theta", t);
                strcat(want, col);
            }
        }
        strcat(want, "\n");
        sx_test_true(strcmp(header, want) == 0, "%s: header '%s', expected '%s'", file, header,
                     want);
    }
    sx_result *back = NULL;
    sx_topology *topo_back = NULL;
    sx_test_true(sx_result_read(dir, &back, &topo_back, err, sizeof err) == SX_OK, "%s: read: %s",
                 file, err);
    if (back != NULL) {
        sx_test_true(back->rows == res->rows && back->unit_angles == res->unit_angles &&
                         memcmp(back->theta, res->theta, res->rows * sizeof(double)) == 0 &&
                         memcmp(back->force, res->force,
                                res->rows * (size_t)topo->joint_count * 2 * sizeof(double)) == 0,
                     "%s: read back exactly", file);
        for (size_t k = 0; !equal && k < res->rows; k++) {
            sx_test_true(memcmp(sx_result_unit_angle(back, k, 2), sx_result_unit_angle(res, k, 2),
                                2 * (size_t)(c->units - 1) * sizeof(double)) == 0,
                         "%s row %zu: unit angles read back", file, k);
        }
    }
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, sx_result_file_names[i]);
        unlink(path);
    }
    rmdir(dir);
    sx_result_destroy(back);
    sx_topology_destroy(topo_back);
    sx_result_destroy(res);
    sx_linkage_result_destroy(lr);
    /* a linkage joint's topology joint: each named joint its own, K0's guide i_11's */
    int mapped = 1;
    for (int j = 0; j < topo->joint_count; j++) {
        const int lj = sx_linkage_find_joint(L, topo->joints[j].name);
        mapped &= sx_linkage_scissor_joint(topo, L, lj) == j;
    }
    const int guide = sx_linkage_scissor_joint(topo, L, sx_linkage_find_joint(L, "K0_guide"));
    sx_test_true(mapped && strcmp(topo->joints[guide].name, "i_11") == 0 &&
                     sx_linkage_scissor_joint(topo, L, -1) == 0,
                 "%s: linkage joints map onto the topology's by name (K0_guide -> %s)", file,
                 topo->joints[guide].name);
    /* not a scissor linkage: refused by name */
    sx_result *res2 = sx_result_create(topo);
    snprintf(L->joints[0].name, sizeof L->joints[0].name, "renamed");
    lr = synthesise(c, L);
    sx_test_true(sx_linkage_scissor_result(c, topo, L, lr, res2, err, sizeof err) == SX_ERR_INPUT &&
                     strstr(err, "no joint k_1") != NULL,
                 "%s: a linkage without k_1 refused: '%s'", file, err);
    sx_linkage_result_destroy(lr);
    sx_result_destroy(res2);
    sx_topology_destroy(topo);
    sx_linkage_destroy(L);
    free(c);
}

int main(void)
{
    check_case("paper.ini");
    check_case("units-8.ini");
    check_case("tapered-boom.ini");
    check_case("scissor-arch.ini");
    return sx_test_summary("test_linkage_scissor_out");
}
