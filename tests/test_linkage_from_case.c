/* test_linkage_from_case.c -- the scissor case as a linkage (mechanism/linkage_scissor.c):
 * - equal units: every built point equals docs/model.md's closed form
 *   (sx_reference_point) at theta0, every joint's constraint holds;
 * - units of their own (tapered boom, arch): every joint's constraint holds at the
 *   assembled configuration, the units' angles follow the triangle relations derived
 *   independently (tapered: sin(theta_(t+1)/2) = sin(theta_t/2) l_t / l_(t+1); arch: the
 *   paper's eqs. 4-7 hold, so every angle is theta_1), and a chain that cannot close is
 *   refused naming its unit;
 * - one degree of freedom: Gruebler's count and the rank of the constraint Jacobian (by
 *   central differences, GSL's SVD);
 * - the joints' names, order and members are forces.csv's. */
#include "mechanism_linkage_scissor.h"
#include "mechanism.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A point's fixed-frame position at the body poses q (3 per body, the ground's zero). */
static void world(const sx_linkage *L, const double *q, int p, double xy[2])
{
    const sx_link_point *pt = &L->points[p];
    const double *pose = q + 3 * pt->body;
    const double c = cos(pose[2]), s = sin(pose[2]);
    xy[0] = pose[0] + c * pt->local[0] - s * pt->local[1];
    xy[1] = pose[1] + s * pt->local[0] + c * pt->local[1];
}

/* Every joint's constraint equations at q (mechanism_linkage.h's definitions, written out here):
 * revolute: p0 - p1; prismatic: the normal offset of p0 from body[1]'s line, and with
 * keep_angle phi0 - phi1 - angle. Returns the number of equations. */
static int constraints(const sx_linkage *L, const double *q, double *phi)
{
    int n = 0;
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        double a[2], b[2];
        world(L, q, j->point[0], a);
        world(L, q, j->point[1], b);
        if (j->type == SX_LINK_REVOLUTE) {
            phi[n++] = a[0] - b[0];
            phi[n++] = a[1] - b[1];
        } else if (j->type == SX_LINK_PRISMATIC) {
            const double ang = q[3 * j->body[1] + 2];
            const double ax = cos(ang) * j->axis[0] - sin(ang) * j->axis[1];
            const double ay = sin(ang) * j->axis[0] + cos(ang) * j->axis[1];
            phi[n++] = -ay * (a[0] - b[0]) + ax * (a[1] - b[1]);
            if (j->keep_angle) {
                phi[n++] = q[3 * j->body[0] + 2] - q[3 * j->body[1] + 2] - j->angle;
            }
        }
    }
    return n;
}

static double *poses(const sx_linkage *L)
{
    double *q = calloc((size_t)L->body_count * 3, sizeof *q);
    for (int b = 1; b < L->body_count; b++) {
        memcpy(q + 3 * b, L->bodies[b].pose, 3 * sizeof *q);
    }
    return q;
}

/* Gruebler's count and the Jacobian's rank: one degree of freedom. */
static void check_one_dof(const sx_linkage *L, const char *name)
{
    int equations = 0;
    for (int k = 0; k < L->joint_count; k++) {
        equations += sx_link_joint_equations(&L->joints[k]);
    }
    const int n = 3 * (L->body_count - 1);
    sx_test_true(n - equations == 1, "%s: Gruebler: %d coordinates - %d equations = 1", name, n,
                 equations);
    /* Phi_q by central differences over the moving bodies' coordinates */
    double *q = poses(L);
    double *plus = malloc((size_t)equations * sizeof *plus);
    double *minus = malloc((size_t)equations * sizeof *minus);
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)equations); /* Phi_q^T: rows >= cols */
    const double h = 1e-6;
    for (int c = 0; c < n; c++) {
        double *x = q + 3 + c, x0 = *x;
        *x = x0 + h;
        constraints(L, q, plus);
        *x = x0 - h;
        constraints(L, q, minus);
        *x = x0;
        for (int e = 0; e < equations; e++) {
            gsl_matrix_set(A, (size_t)c, (size_t)e, (plus[e] - minus[e]) / (2 * h));
        }
    }
    gsl_matrix *V = gsl_matrix_alloc((size_t)equations, (size_t)equations);
    gsl_vector *S = gsl_vector_alloc((size_t)equations), *w = gsl_vector_alloc((size_t)equations);
    gsl_linalg_SV_decomp(A, V, S, w);
    int rank = 0;
    for (int e = 0; e < equations; e++) {
        rank += gsl_vector_get(S, (size_t)e) > 1e-8 * gsl_vector_get(S, 0);
    }
    sx_test_true(rank == equations, "%s: Jacobian rank %d = %d equations (no redundancy): "
                 "%d - %d = 1 degree of freedom", name, rank, equations, n, rank);
    gsl_matrix_free(A);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(w);
    free(plus);
    free(minus);
    free(q);
}

/* Every constraint at the built poses, to tol (m). */
static void check_assembled(const sx_linkage *L, double tol, const char *name)
{
    double *q = poses(L);
    double phi[8 * SX_UNITS_MAX + 16];
    const int n = constraints(L, q, phi);
    double worst = 0.0;
    for (int e = 0; e < n; e++) {
        worst = fmax(worst, fabs(phi[e]));
    }
    sx_test_abs(worst, 0.0, tol, "%s: largest constraint residual at the assembled poses", name);
    free(q);
}

/* Names, order and members of the joints, the input, the drive: forces.csv's layout. */
static void check_layout(const sx_case *c, const sx_linkage *L, const char *name)
{
    sx_topology *topo = sx_topology_create(c->units);
    const int N = c->units;
    sx_test_true(L->body_count == 2 * N + 2, "%s: bodies: the ground, 2N poles, K0", name);
    sx_test_true(L->joint_count == topo->joint_count + 1, "%s: 3N revolute joints + the guide",
                 name);
    for (int j = 0; j < topo->joint_count; j++) {
        const sx_joint *J = &topo->joints[j];
        const sx_link_joint *lj = &L->joints[j];
        const int second = J->second == SX_MEMBER_SLIDER   ? sx_scissor_body_slider(N)
                           : J->second == SX_MEMBER_GROUND ? SX_LINK_GROUND
                                                           : 1 + J->second;
        sx_test_true(strcmp(lj->name, J->name) == 0 && lj->type == SX_LINK_REVOLUTE &&
                         strcmp(L->bodies[lj->body[0]].name, topo->poles[J->first].name) == 0 &&
                         lj->body[1] == second &&
                         strcmp(L->points[lj->point[0]].name, J->name) == 0 &&
                         strcmp(L->points[lj->point[1]].name, J->name) == 0,
                     "%s: joint %d is %s on %s by member %d", name, j, J->name,
                     topo->poles[J->first].name, J->second);
    }
    const sx_link_joint *g = &L->joints[topo->joint_count];
    sx_test_true(strcmp(g->name, SX_SCISSOR_GUIDE_JOINT) == 0 && g->type == SX_LINK_PRISMATIC &&
                     g->keep_angle && g->body[0] == sx_scissor_body_slider(N) &&
                     g->body[1] == SX_LINK_GROUND && g->axis[0] == 0.0 && g->axis[1] == 1.0,
                 "%s: the last joint is K0's guide on the Y axis", name);
    sx_test_true(L->input.kind == SX_INPUT_JOINT_ANGLE &&
                     L->input.index == sx_joint_pivot(N, 1) && L->input.value == c->theta0 &&
                     L->input.stop == c->theta_stop,
                 "%s: the input is k_1's angle from theta0 to theta_stop", name);
    const sx_link_joint *k1 = &L->joints[L->input.index];
    sx_test_abs(L->bodies[k1->body[0]].pose[2] - L->bodies[k1->body[1]].pose[2], c->theta0,
                4e-16, "%s: phi(a_1) - phi(b_1) = theta0", name);
    sx_test_true(L->drive.site == SX_DRIVE_SITE_POINT && L->drive.direction[1] == 1.0 &&
                     L->points[L->drive.point].body == sx_scissor_body_slider(N) &&
                     L->drive.mode == c->drive_mode,
                 "%s: the drive is a force on K0 along +Y", name);
    sx_topology_destroy(topo);
}

static sx_linkage *build_case(const sx_case *c, const char *name)
{
    sx_linkage *L = NULL;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_linkage_from_case(c, &L, err, sizeof err);
    sx_test_true(st == SX_OK && L != NULL, "%s builds: %s", name, err);
    if (L == NULL) {
        sx_test_summary("test_linkage_from_case");
        exit(1);
    }
    return L;
}

/* Equal units: the built points are the closed form's, every mass property the case's. */
static void check_equal_units(const char *file)
{
    sx_case *c = malloc(sizeof *c);
    sx_test_load_case(file, c);
    sx_linkage *L = build_case(c, file);
    check_layout(c, L, file);
    check_assembled(L, 1e-15, file);
    check_one_dof(L, file);
    sx_topology *topo = sx_topology_create(c->units);
    double *q = poses(L);
    double worst = 0.0;
    int named = 0;
    for (int p = 0; p < L->point_count; p++) {
        for (int tp = 0; tp < topo->point_count; tp++) {
            if (strcmp(L->points[p].name, topo->points[tp].name) == 0) {
                double got[2], want[2];
                world(L, q, p, got);
                sx_reference_point(c, topo, c->theta0, tp, want);
                worst = fmax(worst, hypot(got[0] - want[0], got[1] - want[1]));
                named++;
            }
        }
    }
    /* poles carry 3 points each, K0 one, the ground j_11 (and O, not a scissor point) */
    sx_test_true(named == 6 * c->units + 2, "%s: %d scissor points placed", file, named);
    sx_test_abs(worst, 0.0, 2e-16, "%s: largest distance from sx_reference_point", file);
    for (int t = 1; t <= c->units; t++) {
        for (int f = 0; f < 2; f++) {
            const sx_link_body *b = &L->bodies[sx_scissor_body_pole(t, (sx_pole_family)f)];
            sx_test_true(b->mass == c->pole_mass && b->com[0] == 0.0 && b->com[1] == 0.0,
                         "%s: %s: the case's mass at the pivot", file, b->name);
            sx_test_rel(b->inertia, sx_case_pole_inertia(c), 1e-15, "%s: %s: inertia", file,
                        b->name);
            sx_test_abs(b->pose[2], f == 0 ? 0.5 * c->theta0 : -0.5 * c->theta0, 0,
                        "%s: %s: the pole angle +-theta/2", file, b->name);
        }
    }
    const sx_link_body *k0 = &L->bodies[sx_scissor_body_slider(c->units)];
    sx_test_true(k0->mass == c->slider_mass && strcmp(k0->name, "K0") == 0, "%s: K0", file);
    sx_test_true(L->gravity[0] == c->gravity[0] && L->gravity[1] == c->gravity[1] &&
                     L->t_end == c->t_end && L->sample_interval == c->sample_interval &&
                     L->tolerance == c->tolerance,
                 "%s: gravity and run control copied", file);
    int torsion = 0, tips = 0;
    for (int k = 0; k < L->load_count; k++) {
        torsion += L->loads[k].type == SX_LOAD_TORSION &&
                   L->loads[k].stiffness == c->pivot_stiffness &&
                   L->loads[k].damping == c->pivot_damping &&
                   L->loads[k].free_value == c->pivot_free_angle;
        tips += L->loads[k].type == SX_LOAD_POINT_FORCE;
    }
    const int want_torsion = c->pivot_stiffness != 0.0 || c->pivot_damping != 0.0 ? c->units : 0;
    const int want_tips = (c->tip_force_i[0] != 0.0 || c->tip_force_i[1] != 0.0) +
                          (c->tip_force_j[0] != 0.0 || c->tip_force_j[1] != 0.0);
    sx_test_true(torsion == want_torsion && tips == want_tips,
                 "%s: %d pivot springs (want %d), %d tip loads (want %d)", file, torsion,
                 want_torsion, tips, want_tips);
    if (c->drive_mode == SX_DRIVE_TABLE) {
        sx_test_true(L->drive.table_rows == c->force_table_rows &&
                         memcmp(L->drive.table_f, c->force_table_f,
                                (size_t)c->force_table_rows * sizeof(double)) == 0,
                     "%s: the force table copied", file);
    }
    free(q);
    sx_topology_destroy(topo);
    sx_linkage_destroy(L);
    free(c);
}

/* The angles of the units of the tapered boom, derived from the shared hinge lines of
 * centred poles: l_t sin(theta_t/2) = l_(t+1) sin(theta_(t+1)/2). */
static void check_tapered(void)
{
    sx_case *c = malloc(sizeof *c);
    sx_test_load_case("tapered-boom.ini", c);
    sx_test_true(!sx_case_units_equal(c, NULL, NULL), "tapered: units differ");
    sx_linkage *L = build_case(c, "tapered");
    check_layout(c, L, "tapered");
    check_assembled(L, 1e-15, "tapered");
    check_one_dof(L, "tapered");
    for (int t = 1; t <= c->units; t++) {
        sx_unit_geometry g;
        sx_case_unit(c, t, &g);
        const double *pa = L->bodies[sx_scissor_body_pole(t, SX_POLE_A)].pose;
        const double *pb = L->bodies[sx_scissor_body_pole(t, SX_POLE_B)].pose;
        const double want = 2.0 * asin(c->pole_length * sin(0.5 * c->theta0) / g.a_length);
        sx_test_abs(pa[2] - pb[2], want, 2e-15, "tapered: theta_%d", t);
        sx_test_abs(pa[2], 0.5 * want, 2e-15, "tapered: a_%d stays symmetric about +X", t);
        const sx_link_body *a = &L->bodies[sx_scissor_body_pole(t, SX_POLE_A)];
        sx_test_rel(a->inertia, g.a_mass * (g.a_length * g.a_length / 12 + 1e-6), 1e-14,
                    "tapered: a_%d inertia m (L^2/12 + r^2/4)", t);
        sx_test_rel(a->mass, pow(0.9, t - 1), 1e-15, "tapered: a_%d's mass 0.9^(t-1) kg", t);
    }
    sx_linkage_destroy(L);
    /* folded beyond sin(theta_1/2) = 0.729 unit 4 cannot close: refused, naming unit 4 */
    c->theta0 = 1.7;
    char err[SX_ERRLEN] = "";
    sx_status st = sx_linkage_from_case(c, &L, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && L == NULL && strstr(err, "[unit.4]") != NULL &&
                     strstr(err, "cannot close") != NULL && strchr(err, '\n') == NULL,
                 "tapered at theta0 = 1.7: refused naming unit 4: '%s'", err);
    /* the unit a singular configuration of the run is about: unit 4 closes flat at
     * sin(theta_1/2) = 0.729 (2 asin(0.729) = 1.6337198414745304 rad) */
    double angle = 0.0;
    sx_test_true(sx_scissor_flattest_unit(c, 1.63, &angle) == 4 && angle > 3.0,
                 "tapered at 1.63 rad: unit 4 nearest to flat (theta_4 = %g)", angle);
    sx_test_true(sx_scissor_flattest_unit(c, 1.6337198414745306, &angle) == 4 && isnan(angle),
                 "tapered just past the limit: unit 4 does not close");
    sx_test_true(sx_scissor_flattest_unit(c, 0.3, &angle) == 1 && angle == 0.3,
                 "tapered deployed: unit 1 nearest to flat (theta_1 = 0.3 is the smallest)");
    c->theta0 = 2.0 * asin(0.9 * 0.9) + 1e-3; /* unit 3 fails first: sin/0.81 > 1 */
    st = sx_linkage_from_case(c, &L, err, sizeof err);
    sx_test_true(st == SX_ERR_INPUT && strstr(err, "[unit.3]") != NULL,
                 "tapered just past unit 3's limit: '%s'", err);
    free(c);
}

/* The arch satisfies eqs. 4-7 (mirrored pivots): every unit keeps theta_1, the chain
 * curves: each hinge line turns by the same angle. */
static void check_arch(void)
{
    sx_case *c = malloc(sizeof *c);
    sx_test_load_case("scissor-arch.ini", c);
    sx_linkage *L = build_case(c, "arch");
    check_layout(c, L, "arch");
    check_assembled(L, 1e-15, "arch");
    check_one_dof(L, "arch");
    double turn[SX_UNITS_MAX] = {0};
    for (int t = 1; t <= c->units; t++) {
        const double *pa = L->bodies[sx_scissor_body_pole(t, SX_POLE_A)].pose;
        const double *pb = L->bodies[sx_scissor_body_pole(t, SX_POLE_B)].pose;
        /* near folded theta_t amplifies the hinge line's rounding by d / (a b sin theta) ~ 80 */
        sx_test_abs(pa[2] - pb[2], c->theta0, 2e-14, "arch: theta_%d = theta_1", t);
        turn[t - 1] = pa[2];
        sx_unit_geometry g;
        sx_case_unit(c, t, &g);
        const sx_link_body *a = &L->bodies[sx_scissor_body_pole(t, SX_POLE_A)];
        sx_test_abs(a->com[0], -0.05, 1e-16, "arch: a_%d's centre of mass 0.05 m left of k", t);
    }
    for (int t = 2; t < c->units; t++) {
        sx_test_abs((turn[t] - turn[t - 1]) - (turn[1] - turn[0]), 0.0, 1e-14,
                    "arch: unit %d turns as unit 2 does", t + 1);
    }
    sx_test_true(fabs(turn[1] - turn[0]) > 0.01, "arch: the chain curves (%g rad per unit)",
                 turn[1] - turn[0]);
    sx_linkage_destroy(L);
    free(c);
}

/* sx_scissor_configuration on equal units written as [unit.T] sections that restate the
 * defaults: the same configuration as without them (the equal-units path). */
static void check_restated(void)
{
    static const char text[] = "[mechanism]\nunits = 3\npole_length = 0.5\npole_radius = 0.002\n"
                               "pole_mass = 1\n[unit.2]\na_left = 0.25\nb_mass = 1\n[load]\n"
                               "slider_force = -1\n[initial]\ntheta = 2\n[run]\ntheta_stop = 1\n"
                               "t_end = 1\n";
    sx_case *c = malloc(sizeof *c);
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_case_parse_text("restated", text, sizeof text - 1, c, err, sizeof err) ==
                     SX_OK, "restated: %s", err);
    sx_test_true(sx_case_units_equal(c, NULL, NULL), "restated defaults: units equal");
    /* the general triangles on the same chain (one value nudged by nothing): equal poses */
    c->unit_sections[0].value[SX_UNIT_KEY_A_LEFT] = 0.25 * (1 + 0x1p-52);
    sx_test_true(!sx_case_units_equal(c, NULL, NULL), "nudged: units differ");
    double pa[3][3], pb[3][3], th[3];
    sx_test_true(sx_scissor_configuration(c, 2.0, pa, pb, th, NULL, err, sizeof err) == SX_OK,
                 "nudged configuration: %s", err);
    sx_topology *topo = sx_topology_create(3);
    for (int t = 1; t <= 3; t++) {
        double k[2];
        sx_reference_point(c, topo, 2.0, sx_point_pivot(3, t), k);
        sx_test_abs(hypot(pa[t - 1][0] - k[0], pa[t - 1][1] - k[1]), 0.0, 1e-14,
                    "triangles: k_%d at the closed form's", t);
        sx_test_abs(th[t - 1], 2.0, 1e-14, "triangles: theta_%d", t);
    }
    sx_topology_destroy(topo);
    free(c);
}

int main(void)
{
    static const char *const equal[] = {"paper.ini", "units-1.ini", "units-8.ini",
                                        "springs-gravity.ini", "tip-load.ini",
                                        "force-table.ini", "paper-smooth.ini", "slider-mass.ini"};
    for (size_t k = 0; k < sizeof equal / sizeof equal[0]; k++) {
        check_equal_units(equal[k]);
    }
    check_tapered();
    check_arch();
    check_restated();
    return sx_test_summary("test_linkage_from_case");
}
