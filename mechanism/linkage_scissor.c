/* linkage_scissor.c -- a scissor case as a planar linkage (mechanism_linkage_scissor.h). */
#include "mechanism_linkage_scissor.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCISSOR_PI 3.14159265358979323846

/* The angle between sides a and b of a triangle opposite side c, by Kahan's formula
 * ("Miscalculating area and angles of a needle-like triangle", 2014: accurate to a few
 * ulps where the law of cosines loses digits, near 0 and pi); NaN when a, b, c make no
 * triangle (or a degenerate one). */
static double triangle_angle(double a, double b, double c)
{
    if (a < b) {
        const double t = a;
        a = b;
        b = t;
    }
    double mu;
    if (b >= c && c >= 0.0) {
        mu = c - (a - b);
    } else if (c > b && b >= 0.0) {
        mu = b - (a - c);
    } else {
        return NAN;
    }
    const double num = ((a - b) + c) * mu, den = (a + (b + c)) * ((a - c) + b);
    if (!(num > 0.0 && den > 0.0)) {
        return NAN;
    }
    return 2.0 * atan(sqrt(num / den));
}

/* Place one unit from its left hinge line: j (bottom, j_t1) and i (top, i_t1), psi the
 * direction of j -> i. The pivot k is the third vertex of the triangle (j, i, k) with
 * |j k| = a_left, |i k| = b_left on the +X side (clockwise from j -> i); theta_t is the
 * angle at k (the law of cosines, paper eq. 3). 0 when it does not close. */
static int place_unit(const sx_unit_geometry *g, const double j[2], const double i[2],
                      double psi, double pose_a[3], double pose_b[3], double *theta)
{
    const double d = hypot(i[0] - j[0], i[1] - j[1]);
    const double al = g->a_left, bl = g->b_left;
    const double th = triangle_angle(al, bl, d);   /* at k, facing the hinge line */
    const double beta = triangle_angle(al, d, bl); /* at j, between j -> i and j -> k */
    if (!(th > 0.0 && th < 3.14159265358979323846 && beta >= 0.0)) {
        return 0;
    }
    const double phi_a = psi - beta;
    const double k[2] = {j[0] + al * cos(phi_a), j[1] + al * sin(phi_a)};
    *theta = th;
    pose_a[0] = pose_b[0] = k[0];
    pose_a[1] = pose_b[1] = k[1];
    pose_a[2] = phi_a;
    pose_b[2] = phi_a - *theta;
    return 1;
}

sx_status sx_scissor_configuration(const sx_case *c, double theta, double (*pose_a)[3],
                                   double (*pose_b)[3], double *theta_unit, int *bad_unit,
                                   char *err, size_t errlen)
{
    const int N = c->units;
    const int equal = sx_case_units_equal(c, NULL, NULL);
    sx_topology *topo = equal ? sx_topology_create(N) : NULL;
    if (equal && topo == NULL) {
        snprintf(err, errlen, "%s: out of memory", c->path);
        return SX_ERR_NOMEM;
    }
    double j[2] = {0.0, 0.0}, i[2] = {0.0, 0.0}, psi = 0.5 * SCISSOR_PI;
    for (int t = 1; t <= N; t++) {
        sx_unit_geometry g;
        sx_case_unit(c, t, &g);
        double pa[3], pb[3], th = theta;
        if (equal) { /* docs/model.md's closed form, exactly */
            double k[2];
            sx_reference_point(c, topo, theta, sx_point_pivot(N, t), k);
            pa[0] = pb[0] = k[0];
            pa[1] = pb[1] = k[1];
            pa[2] = 0.5 * theta;
            pb[2] = -0.5 * theta;
        } else {
            if (t == 1) { /* j_11 at O, i_11 on the Y axis: |i_11 j_11| from theta_1 */
                const double d2 = g.a_left * g.a_left + g.b_left * g.b_left -
                                  2.0 * g.a_left * g.b_left * cos(theta);
                i[1] = sqrt(fmax(d2, 0.0));
            }
            if (!place_unit(&g, j, i, psi, pa, pb, &th)) {
                const double d = hypot(i[0] - j[0], i[1] - j[1]);
                if (bad_unit != NULL) {
                    *bad_unit = t;
                }
                sx_topology_destroy(topo);
                snprintf(err, errlen,
                         "%s: [unit.%d]: the chain cannot close at theta_1 = %.17g rad: unit "
                         "%d's left hinge line is %.6g m, its left segments a_left = %.6g m "
                         "and b_left = %.6g m need it in (%.6g, %.6g) m",
                         c->path[0] ? c->path : "<case>", t, theta, t, d, g.a_left, g.b_left,
                         fabs(g.a_left - g.b_left), g.a_left + g.b_left);
                return SX_ERR_SINGULAR;
            }
            if (t == 1) {
                th = theta; /* the input itself, not its round trip through acos */
                pb[2] = pa[2] - theta;
            }
            /* the right ends: i_t2 on a_t, j_t2 on b_t */
            i[0] = pa[0] + g.a_right * cos(pa[2]);
            i[1] = pa[1] + g.a_right * sin(pa[2]);
            j[0] = pb[0] + g.b_right * cos(pb[2]);
            j[1] = pb[1] + g.b_right * sin(pb[2]);
            double next = atan2(i[1] - j[1], i[0] - j[0]);
            next += 2.0 * SCISSOR_PI * nearbyint((psi - next) / (2.0 * SCISSOR_PI));
            psi = next; /* continuous along the chain */
        }
        if (pose_a != NULL) {
            memcpy(pose_a[t - 1], pa, sizeof pa);
        }
        if (pose_b != NULL) {
            memcpy(pose_b[t - 1], pb, sizeof pb);
        }
        if (theta_unit != NULL) {
            theta_unit[t - 1] = th;
        }
    }
    sx_topology_destroy(topo);
    return SX_OK;
}

int sx_scissor_flattest_unit(const sx_case *c, double theta, double *angle)
{
    const int N = c->units;
    double *th = malloc((size_t)N * sizeof *th);
    char err[SX_ERRLEN];
    int bad = 0, best = 1;
    *angle = NAN;
    if (th == NULL) {
        return 1;
    }
    if (sx_scissor_configuration(c, theta, NULL, NULL, th, &bad, err, sizeof err) != SX_OK) {
        free(th);
        return bad > 0 ? bad : 1;
    }
    double margin = INFINITY;
    for (int t = 1; t <= N; t++) {
        const double m = fmin(th[t - 1], SCISSOR_PI - th[t - 1]);
        if (m < margin) {
            margin = m;
            best = t;
        }
    }
    *angle = th[best - 1];
    free(th);
    return best;
}

/* Local x of a pole's points from its pivot: start -left, end +right. */
static int add_pole_points(sx_linkage *L, int body, const sx_topology *topo, int start, int end,
                           int pivot, double left, double right)
{
    return sx_linkage_add_point(L, body, topo->points[start].name, -left, 0.0) >= 0 &&
           sx_linkage_add_point(L, body, topo->points[pivot].name, 0.0, 0.0) >= 0 &&
           sx_linkage_add_point(L, body, topo->points[end].name, right, 0.0) >= 0;
}

/* The point of that name on body (it exists by construction). */
static int point_of(const sx_linkage *L, int body, const sx_topology *topo, int point)
{
    return sx_linkage_find_point(L, body, topo->points[point].name);
}

/* K0's frame pose: at i_11 = b_1's start (pose_b1: b_1's pivot and angle), angle 0. */
static void k0_pose(const sx_case *c, const double pose_b1[3], double out[3])
{
    sx_unit_geometry g;
    sx_case_unit(c, 1, &g);
    out[0] = pose_b1[0] - g.b_left * cos(pose_b1[2]);
    out[1] = pose_b1[1] - g.b_left * sin(pose_b1[2]);
    out[2] = 0.0;
}

/* The bodies a_1, b_1, ..., a_N, b_N at their poses, their points, and K0 at i_11 with
 * the ground's points j_11 and O (*k0_out, *k0_i11_out, *ground_o_out). */
static sx_status build_bodies(const sx_case *c, const sx_topology *topo, sx_linkage *L,
                              double (*pose_a)[3], double (*pose_b)[3], int *k0_out,
                              int *k0_i11_out, int *ground_o_out)
{
    const int N = c->units;
    /* bodies: a_1, b_1, ..., a_N, b_N, K0 */
    for (int t = 1; t <= N; t++) {
        sx_unit_geometry g;
        sx_case_unit(c, t, &g);
        const sx_pole *a = &topo->poles[sx_pole_index(t, SX_POLE_A)];
        const sx_pole *b = &topo->poles[sx_pole_index(t, SX_POLE_B)];
        /* the centre of mass at the rod's middle: (right - left) / 2 from the pivot */
        const int ba = sx_linkage_add_body(L, a->name, g.a_mass, g.a_inertia,
                                           0.5 * (g.a_right - g.a_left), 0.0);
        const int bb = sx_linkage_add_body(L, b->name, g.b_mass, g.b_inertia,
                                           0.5 * (g.b_right - g.b_left), 0.0);
        if (ba != sx_scissor_body_pole(t, SX_POLE_A) || bb != sx_scissor_body_pole(t, SX_POLE_B) ||
            !add_pole_points(L, ba, topo, a->start, a->end, a->middle, g.a_left, g.a_right) ||
            !add_pole_points(L, bb, topo, b->start, b->end, b->middle, g.b_left, g.b_right)) {
            return SX_ERR_NOMEM;
        }
        memcpy(L->bodies[ba].pose, pose_a[t - 1], sizeof L->bodies[ba].pose);
        memcpy(L->bodies[bb].pose, pose_b[t - 1], sizeof L->bodies[bb].pose);
        L->bodies[ba].pose_given = L->bodies[bb].pose_given = 1;
    }
    const int k0 = *k0_out = sx_linkage_add_body(L, "K0", c->slider_mass, 0.0, 0.0, 0.0);
    const int i11 = sx_point_top(N, 0), j11 = sx_point_bottom(N, 0);
    const int k0_i11 = *k0_i11_out = sx_linkage_add_point(L, k0, topo->points[i11].name, 0.0, 0.0);
    const int ground_j11 = sx_linkage_add_point(L, SX_LINK_GROUND, topo->points[j11].name, 0, 0);
    const int ground_o = *ground_o_out = sx_linkage_add_point(L, SX_LINK_GROUND, "O", 0.0, 0.0);
    if (k0 != sx_scissor_body_slider(N) || k0_i11 < 0 || ground_j11 < 0 || ground_o < 0) {
        return SX_ERR_NOMEM;
    }
    k0_pose(c, pose_b[0], L->bodies[k0].pose);
    L->bodies[k0].pose_given = 1;
    return SX_OK;
}

/* The revolute joints in forces.csv order and K0's prismatic guide along +Y. */
static sx_status build_joints(const sx_topology *topo, sx_linkage *L, int k0, int k0_i11,
                              int ground_o)
{
    /* joints in forces.csv order, first member first (docs/model.md) */
    for (int jn = 0; jn < topo->joint_count; jn++) {
        const sx_joint *J = &topo->joints[jn];
        const int first = 1 + J->first;
        const int second = J->second == SX_MEMBER_SLIDER   ? k0
                           : J->second == SX_MEMBER_GROUND ? SX_LINK_GROUND
                                                           : 1 + J->second;
        const int p0 = point_of(L, first, topo, J->point);
        const int p1 = point_of(L, second, topo, J->point);
        if (p0 < 0 || p1 < 0 || sx_linkage_add_revolute(L, J->name, p0, p1) != jn) {
            return SX_ERR_NOMEM;
        }
    }
    const int guide = sx_linkage_add_prismatic(L, SX_SCISSOR_GUIDE_JOINT, k0_i11, ground_o, 0.0,
                                               1.0, 1);
    if (guide < 0) {
        return SX_ERR_NOMEM;
    }
    L->joints[guide].angle = 0.0; /* K0 does not turn */
    return SX_OK;
}

/* The tip forces P_i, P_j and the pivots' torsion springs k_t. */
static sx_status build_loads(const sx_case *c, const sx_topology *topo, sx_linkage *L)
{
    const int N = c->units;
    /* loads */
    const double *tips[2] = {c->tip_force_i, c->tip_force_j};
    const int tip_body[2] = {sx_scissor_body_pole(N, SX_POLE_A), sx_scissor_body_pole(N, SX_POLE_B)};
    const int tip_point[2] = {sx_point_top(N, N), sx_point_bottom(N, N)};
    static const char *const tip_names[2] = {"P_i", "P_j"};
    for (int k = 0; k < 2; k++) {
        if (tips[k][0] == 0.0 && tips[k][1] == 0.0) {
            continue;
        }
        sx_link_load ld;
        memset(&ld, 0, sizeof ld);
        snprintf(ld.name, sizeof ld.name, "%s", tip_names[k]);
        ld.type = SX_LOAD_POINT_FORCE;
        ld.point[0] = point_of(L, tip_body[k], topo, tip_point[k]);
        ld.value[0] = tips[k][0];
        ld.value[1] = tips[k][1];
        if (sx_linkage_add_load(L, &ld) < 0) {
            return SX_ERR_NOMEM;
        }
    }
    if (c->pivot_stiffness != 0.0 || c->pivot_damping != 0.0) {
        for (int t = 1; t <= N; t++) {
            sx_link_load ld;
            memset(&ld, 0, sizeof ld);
            snprintf(ld.name, sizeof ld.name, "spring_k_%d", t);
            ld.type = SX_LOAD_TORSION;
            ld.joint = sx_joint_pivot(N, t); /* angle phi(a_t) - phi(b_t) = theta_t */
            ld.stiffness = c->pivot_stiffness;
            ld.free_value = c->pivot_free_angle;
            ld.damping = c->pivot_damping;
            if (sx_linkage_add_load(L, &ld) < 0) {
                return SX_ERR_NOMEM;
            }
        }
    }
    return SX_OK;
}

/* Gravity, the drive on K0 at i_11 (force, table or motion) and the input theta_1. */
static sx_status build_drive_input(const sx_case *c, sx_linkage *L, int k0_i11)
{
    const int N = c->units;
    L->gravity[0] = c->gravity[0];
    L->gravity[1] = c->gravity[1];
    /* the drive: F on K0 at i_11 along +Y */
    sx_link_drive *d = &L->drive;
    d->site = SX_DRIVE_SITE_POINT;
    d->point = k0_i11;
    d->direction[0] = 0.0;
    d->direction[1] = 1.0;
    d->mode = c->drive_mode;
    d->magnitude = c->drive_mode == SX_DRIVE_FORCE ? c->slider_force : 0.0;
    if (c->drive_mode == SX_DRIVE_TABLE) {
        const size_t n = (size_t)c->force_table_rows;
        d->table_t = malloc(n * sizeof *d->table_t);
        d->table_f = malloc(n * sizeof *d->table_f);
        if (d->table_t == NULL || d->table_f == NULL) {
            return SX_ERR_NOMEM;
        }
        memcpy(d->table_t, c->force_table_t, n * sizeof *d->table_t);
        memcpy(d->table_f, c->force_table_f, n * sizeof *d->table_f);
        d->table_rows = c->force_table_rows;
        snprintf(d->table_path, sizeof d->table_path, "%s", c->force_table_path);
    }
    d->profile = c->motion_profile;
    d->motion_time = c->motion_time;
    /* the input: theta_1 = joint k_1's angle */
    L->input.kind = SX_INPUT_JOINT_ANGLE;
    L->input.index = sx_joint_pivot(N, 1);
    L->input.value = c->theta0;
    L->input.rate = c->omega0;
    L->input.stop = c->theta_stop;
    L->t_end = c->t_end;
    L->sample_interval = c->sample_interval;
    L->tolerance = c->tolerance;
    return SX_OK;
}

static sx_status build(const sx_case *c, const sx_topology *topo, sx_linkage *L,
                       double (*pose_a)[3], double (*pose_b)[3])
{
    int k0 = -1, k0_i11 = -1, ground_o = -1;
    sx_status st = build_bodies(c, topo, L, pose_a, pose_b, &k0, &k0_i11, &ground_o);
    if (st == SX_OK)
        st = build_joints(topo, L, k0, k0_i11, ground_o);
    if (st == SX_OK)
        st = build_loads(c, topo, L);
    if (st == SX_OK)
        st = build_drive_input(c, L, k0_i11);
    return st;
}

sx_status sx_linkage_from_case(const sx_case *c, sx_linkage **out, char *err, size_t errlen)
{
    *out = NULL;
    const int N = c->units;
    double(*pose_a)[3] = malloc((size_t)N * sizeof *pose_a);
    double(*pose_b)[3] = malloc((size_t)N * sizeof *pose_b);
    sx_topology *topo = sx_topology_create(N);
    sx_linkage *L = sx_linkage_create("scissor");
    sx_status st = pose_a && pose_b && topo && L ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_OK) {
        st = sx_scissor_configuration(c, c->theta0, pose_a, pose_b, NULL, NULL, err, errlen);
        if (st == SX_ERR_SINGULAR) {
            st = SX_ERR_INPUT; /* [initial] theta: no configuration to start from */
        }
    }
    if (st == SX_OK) {
        snprintf(L->path, sizeof L->path, "%s", c->path);
        st = build(c, topo, L, pose_a, pose_b);
        if (st == SX_ERR_NOMEM) {
            snprintf(err, errlen, "%s: out of memory building the linkage", c->path);
        }
    } else if (st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "%s: out of memory", c->path);
    }
    if (st == SX_OK) {
        st = sx_linkage_check(L, err, errlen);
    }
    free(pose_a);
    free(pose_b);
    sx_topology_destroy(topo);
    if (st != SX_OK) {
        sx_linkage_destroy(L);
        return st;
    }
    *out = L;
    return SX_OK;
}

sx_status sx_scissor_linkage_poses(const sx_case *c, double theta, double *q, char *err,
                                   size_t errlen)
{
    const int N = c->units;
    double(*pose_a)[3] = malloc((size_t)N * sizeof *pose_a);
    double(*pose_b)[3] = malloc((size_t)N * sizeof *pose_b);
    sx_status st = pose_a && pose_b ? SX_OK : SX_ERR_NOMEM;
    if (st == SX_OK) {
        st = sx_scissor_configuration(c, theta, pose_a, pose_b, NULL, NULL, err, errlen);
    } else {
        snprintf(err, errlen, "%s: out of memory", c->path);
    }
    for (int t = 1; st == SX_OK && t <= N; t++) {
        memcpy(q + 3 * (sx_scissor_body_pole(t, SX_POLE_A) - 1), pose_a[t - 1], sizeof pose_a[0]);
        memcpy(q + 3 * (sx_scissor_body_pole(t, SX_POLE_B) - 1), pose_b[t - 1], sizeof pose_b[0]);
    }
    if (st == SX_OK) {
        k0_pose(c, pose_b[0], q + 3 * (sx_scissor_body_slider(N) - 1));
    }
    free(pose_a);
    free(pose_b);
    return st;
}
