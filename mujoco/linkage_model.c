/* linkage_model.c -- any planar linkage (mechanism/linkage.h) as a MuJoCo model: the
 * spanning tree of its joint graph (fixed and prismatic joints first, then revolute ones)
 * as nested bodies with hinge and slide joints about Z / in the plane, the other revolute
 * joints as connect equalities (tuned as the scissor chain's, mujoco/README.md); the
 * assembly at the input's value (Newton in joint coordinates on a model without the
 * equalities), the initial velocities from the input's rate, the loads of the passive
 * callback. What MuJoCo cannot hold is refused with one line. */
#include "mujoco_linkage.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ASSEMBLY_ITERATIONS 50
#define ASSEMBLY_TOL 1e-13 /* of the length scale */

const char *lm_label(const sx_linkage *L)
{
    return L->path[0] ? L->path : (L->name[0] ? L->name : "linkage");
}

static double wrap_angle(double a)
{
    return remainder(a, 2.0 * M_PI);
}

double lm_body_phi(const lm_world *w, const mjData *d, int b, double ref)
{
    if (b == SX_LINK_GROUND) {
        return 0.0;
    }
    const double *x = d->xmat + 9 * w->body_id[b];
    return ref + wrap_angle(atan2(x[3], x[0]) - ref);
}

/* ------------------------------------------------------------ the tree */

static int uf_find(int *uf, int i)
{
    while (uf[i] != i) {
        uf[i] = uf[uf[i]];
        i = uf[i];
    }
    return i;
}

/* Joint DOFs a tree joint gives: revolute 1, slide block 1, pin in slot 2, fixed 0. */
static int tree_dofs(const sx_link_joint *j)
{
    return j->type == SX_LINK_REVOLUTE ? 1 : j->type == SX_LINK_FIXED ? 0 : j->keep_angle ? 1 : 2;
}

/* The spanning tree (Kruskal by kind: fixed, prismatic, revolute, each in file order, so
 * that the joints MuJoCo's equalities cannot hold go into the tree where they can), its
 * orientation from the ground (breadth first), and the refusals. */
static sx_status choose_tree(lm_world *w, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    const int nb = L->body_count, nj = L->joint_count;
    int *uf = malloc((size_t)nb * sizeof *uf);
    if (uf == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    for (int b = 0; b < nb; b++) {
        uf[b] = b;
        w->parent[b] = -1;
        w->tree_joint[b] = -1;
    }
    static const sx_link_joint_type kinds[3] = {SX_LINK_FIXED, SX_LINK_PRISMATIC, SX_LINK_REVOLUTE};
    for (int k = 0; k < 3; k++) {
        for (int j = 0; j < nj; j++) {
            const sx_link_joint *J = &L->joints[j];
            if (J->type != kinds[k]) {
                continue;
            }
            const int r0 = uf_find(uf, J->body[0]), r1 = uf_find(uf, J->body[1]);
            w->closure[j] = r0 == r1;
            if (r0 != r1) {
                uf[r0] = r1;
            }
        }
    }
    free(uf);
    /* orient from the ground: breadth first over the tree joints */
    int head = 0, count = 0;
    int *queue = w->order; /* moving bodies in the order reached */
    char *seen = calloc((size_t)nb, 1);
    if (seen == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    seen[SX_LINK_GROUND] = 1;
    int from = SX_LINK_GROUND;
    for (;;) {
        for (int j = 0; j < nj; j++) {
            const sx_link_joint *J = &L->joints[j];
            if (w->closure[j] || (J->body[0] != from && J->body[1] != from)) {
                continue;
            }
            const int other = J->body[0] == from ? J->body[1] : J->body[0];
            if (!seen[other]) {
                seen[other] = 1;
                w->parent[other] = from;
                w->tree_joint[other] = j;
                queue[count++] = other;
            }
        }
        if (head == count) {
            break;
        }
        from = queue[head++];
    }
    sx_status st = SX_OK;
    for (int b = 1; b < nb && st == SX_OK; b++) {
        if (!seen[b]) {
            snprintf(err, errlen, "mujoco: %s: body '%s' is not joined to the ground by a chain "
                     "of joints: MuJoCo's kinematic tree needs one (a floating body is not a "
                     "one-degree-of-freedom linkage)", lm_label(L), L->bodies[b].name);
            st = SX_ERR_INPUT;
        }
    }
    free(seen);
    int dofs = 0, closures = 0;
    for (int j = 0; j < nj && st == SX_OK; j++) {
        const sx_link_joint *J = &L->joints[j];
        if (!w->closure[j]) {
            dofs += tree_dofs(J);
        } else if (J->type == SX_LINK_REVOLUTE) {
            closures++;
        } else {
            snprintf(err, errlen, "mujoco: %s: joint '%s' (%s) closes a loop: MuJoCo's equality "
                     "constraints hold a revolute closure (connect) but not %s; this engine "
                     "refuses it (run it with `scissor-xval linkage`)", lm_label(L), J->name,
                     J->type == SX_LINK_PRISMATIC ? "prismatic" : "fixed",
                     J->type == SX_LINK_PRISMATIC ? "a point on a line"
                                                  : "a weld whose forces this model maps");
            st = SX_ERR_INPUT;
        }
    }
    if (st == SX_OK && dofs - 2 * closures != 1) {
        snprintf(err, errlen, "mujoco: %s: not one degree of freedom: the tree's joints give %d "
                 "coordinates and %d loop closure%s take %d: %d degrees of freedom; expected 1",
                 lm_label(L), dofs, closures, closures == 1 ? "" : "s", 2 * closures,
                 dofs - 2 * closures);
        st = SX_ERR_INPUT;
    }
    w->nv = dofs;
    return st;
}

/* ------------------------------------------------------------ MJCF text */

/* The world position of point p at the poses. */
static void point_at(const sx_linkage *L, const double (*pose)[3], int p, double r[2])
{
    const sx_link_point *pt = &L->points[p];
    const double *q = pose[pt->body];
    const double c = cos(q[2]), s = sin(q[2]);
    r[0] = q[0] + c * pt->local[0] - s * pt->local[1];
    r[1] = q[1] + s * pt->local[0] + c * pt->local[1];
}

/* R(-phi) v */
static void to_local(double phi, const double v[2], double out[2])
{
    const double c = cos(phi), s = sin(phi);
    out[0] = c * v[0] + s * v[1];
    out[1] = -s * v[0] + c * v[1];
}

/* The tree's poses from the guesses: each child, from its parent outwards, placed so that
 * its tree joint holds exactly (the guesses keep the angles of revolute joints and pins in
 * slots, the position along a slide; fixed joints and slide blocks hold the file's angle,
 * else the guesses' relative one): the loops alone stay open for the assembly. */
static void tree_poses(const lm_world *w, const double (*guess)[3], double (*pose)[3])
{
    const sx_linkage *L = w->L;
    pose[0][0] = pose[0][1] = pose[0][2] = 0.0;
    for (int i = 0; i < L->body_count - 1; i++) {
        const int b = w->order[i], p = w->parent[b];
        const sx_link_joint *J = &L->joints[w->tree_joint[b]];
        const int kc = J->body[0] == b ? 0 : 1, kp = 1 - kc;
        double phi = guess[b][2];
        if (J->type == SX_LINK_FIXED || (J->type == SX_LINK_PRISMATIC && J->keep_angle)) {
            const double rel = isnan(J->angle) ? guess[J->body[0]][2] - guess[J->body[1]][2]
                                               : J->angle; /* phi(first) - phi(second) */
            phi = kc == 0 ? pose[p][2] + rel : pose[p][2] - rel;
        }
        pose[b][2] = phi;
        double rp[2];
        point_at(L, (const double(*)[3])pose, J->point[kp], rp); /* the parent's point */
        const double *lc = L->points[J->point[kc]].local;
        const double c = cos(phi), s = sin(phi);
        const double off[2] = {c * lc[0] - s * lc[1], s * lc[0] + c * lc[1]};
        if (J->type != SX_LINK_PRISMATIC) {
            pose[b][0] = rp[0] - off[0];
            pose[b][1] = rp[1] - off[1];
            continue;
        }
        const double phi1 = kc == 1 ? phi : pose[p][2];
        const double e[2] = {cos(phi1) * J->axis[0] - sin(phi1) * J->axis[1],
                             sin(phi1) * J->axis[0] + cos(phi1) * J->axis[1]};
        const double rc[2] = {guess[b][0] + off[0], guess[b][1] + off[1]}; /* the guess's point */
        if (kc == 0) { /* the pin: onto the parent's line, at the guess's place along it */
            const double along = (rc[0] - rp[0]) * e[0] + (rc[1] - rp[1]) * e[1];
            pose[b][0] = rp[0] + along * e[0] - off[0];
            pose[b][1] = rp[1] + along * e[1] - off[1];
        } else { /* the line: moved across itself onto the parent's pin */
            const double n[2] = {-e[1], e[0]};
            const double across = (rp[0] - rc[0]) * n[0] + (rp[1] - rc[1]) * n[1];
            pose[b][0] = guess[b][0] + across * n[0];
            pose[b][1] = guess[b][1] + across * n[1];
        }
    }
}

/* The joints of body b's tree joint, in b's frame at the poses. */
static void tree_joint_text(sx_text *x, const lm_world *w, const double (*pose)[3], int b)
{
    const sx_linkage *L = w->L;
    const sx_link_joint *J = &L->joints[w->tree_joint[b]];
    const int kc = J->body[0] == b ? 0 : 1; /* b is the joint's first or second member */
    const double phi = pose[b][2];
    const double *own = L->points[J->point[kc]].local;
    if (J->type == SX_LINK_FIXED) {
        return; /* welded: a body without a joint */
    }
    if (J->type == SX_LINK_REVOLUTE) {
        sx_text_printf(x, "<joint name=\"j%d\" type=\"hinge\" axis=\"0 0 1\" pos=\"%.17g %.17g 0\"/>\n",
                       w->tree_joint[b], own[0], own[1]);
        return;
    }
    /* prismatic: the line's axis in the world, then in b's frame */
    const double phi1 = pose[J->body[1]][2];
    const double e[2] = {cos(phi1) * J->axis[0] - sin(phi1) * J->axis[1],
                         sin(phi1) * J->axis[0] + cos(phi1) * J->axis[1]};
    double a[2];
    to_local(phi, e, a);
    if (!J->keep_angle && kc == 1) {
        /* b carries the line: turn about the pin's place first, then slide along b's line */
        double r0[2], rel[2], pin[2];
        point_at(L, pose, J->point[0], r0);
        rel[0] = r0[0] - pose[b][0];
        rel[1] = r0[1] - pose[b][1];
        to_local(phi, rel, pin);
        sx_text_printf(x, "<joint name=\"h%d\" type=\"hinge\" axis=\"0 0 1\" pos=\"%.17g %.17g 0\"/>\n",
                       w->tree_joint[b], pin[0], pin[1]);
    }
    sx_text_printf(x, "<joint name=\"j%d\" type=\"slide\" axis=\"%.17g %.17g 0\"/>\n",
                   w->tree_joint[b], a[0], a[1]);
    if (!J->keep_angle && kc == 0) { /* b carries the pin: slide along the parent's line, turn */
        sx_text_printf(x, "<joint name=\"h%d\" type=\"hinge\" axis=\"0 0 1\" pos=\"%.17g %.17g 0\"/>\n",
                       w->tree_joint[b], own[0], own[1]);
    }
}

static void body_text(sx_text *x, const lm_world *w, const double (*pose)[3], int b)
{
    const sx_linkage *L = w->L;
    const int p = w->parent[b];
    const double *q = pose[b], *pq = pose[p];
    const double rel[2] = {q[0] - pq[0], q[1] - pq[1]};
    double pos[2];
    to_local(pq[2], rel, pos);
    const double ang = q[2] - pq[2];
    sx_text_printf(x, "<body name=\"b%d\" pos=\"%.17g %.17g 0\" quat=\"%.17g 0 0 %.17g\">\n", b,
                   pos[0], pos[1], cos(0.5 * ang), sin(0.5 * ang));
    tree_joint_text(x, w, pose, b);
    const sx_link_body *B = &L->bodies[b];
    const double I = w->inertia[b];
    sx_text_printf(x, "<inertial pos=\"%.17g %.17g 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                   B->com[0], B->com[1], w->mass[b], I, I, I);
    sx_text_printf(x, "<site name=\"c%d\" pos=\"%.17g %.17g 0\"/>\n", b, B->com[0], B->com[1]);
    for (int k = 0; k < L->point_count; k++) {
        if (L->points[k].body == b) {
            sx_text_printf(x, "<site name=\"p%d\" pos=\"%.17g %.17g 0\"/>\n", k,
                           L->points[k].local[0], L->points[k].local[1]);
        }
    }
    for (int i = 0; i < L->body_count - 1; i++) {
        if (w->parent[w->order[i]] == b) {
            body_text(x, w, pose, w->order[i]);
        }
    }
    sx_text_printf(x, "</body>\n");
}

/* The MJCF at the poses; the connects when closures (pass 2), the tuned settings. */
static char *linkage_mjcf(const lm_world *w, const double (*pose)[3], const sx_mujoco_options *opt,
                          int closures)
{
    const sx_linkage *L = w->L;
    const int tuned = opt->settings == SX_MUJOCO_TUNED;
    static const char *const integ[] = {"RK4", "Euler", "implicit"};
    sx_text x = {0};
    sx_text_printf(&x, "<mujoco model=\"scissor-xval-linkage\">\n<compiler angle=\"radian\"/>\n");
    sx_text_printf(&x, "<option timestep=\"%.17g\" integrator=\"%s\" gravity=\"%.17g %.17g 0\"",
                   opt->dt, integ[opt->integrator], L->gravity[0], L->gravity[1]);
    if (tuned) {
        sx_text_printf(&x, " solver=\"Newton\" tolerance=\"%g\" iterations=\"%d\"",
                       SX_MUJOCO_TOLERANCE, SX_MUJOCO_ITERATIONS);
    }
    sx_text_printf(&x, ">\n<flag contact=\"disable\"%s/>\n</option>\n<worldbody>\n",
                   tuned ? " refsafe=\"disable\"" : "");
    for (int k = 0; k < L->point_count; k++) {
        if (L->points[k].body == SX_LINK_GROUND) {
            sx_text_printf(&x, "<site name=\"p%d\" pos=\"%.17g %.17g 0\"/>\n", k,
                           L->points[k].local[0], L->points[k].local[1]);
        }
    }
    for (int i = 0; i < L->body_count - 1; i++) {
        if (w->parent[w->order[i]] == SX_LINK_GROUND) {
            body_text(&x, w, pose, w->order[i]);
        }
    }
    sx_text_printf(&x, "</worldbody>\n");
    if (closures) {
        char soft[160] = "";
        if (tuned) {
            const double tc = opt->timeconst > 0.0 ? opt->timeconst
                                                    : SX_MUJOCO_LINKAGE_TIMECONST_PER_DT * opt->dt;
            snprintf(soft, sizeof soft, " solref=\"%.17g %g\" solimp=\"%g %g 0.001 0.5 2\"", tc,
                     SX_MUJOCO_DAMPRATIO, SX_MUJOCO_SOLIMP, SX_MUJOCO_SOLIMP);
        }
        sx_text_printf(&x, "<equality>\n");
        for (int j = 0; j < L->joint_count; j++) {
            if (!w->closure[j]) {
                continue;
            }
            const sx_link_joint *J = &L->joints[j];
            const int k1 = J->body[0] == SX_LINK_GROUND ? 1 : 0; /* MJCF body1: a moving one */
            const double *anchor = L->points[J->point[k1]].local;
            sx_text_printf(&x, "<connect name=\"e%d\" body1=\"b%d\"", j, J->body[k1]);
            if (J->body[1 - k1] != SX_LINK_GROUND) {
                sx_text_printf(&x, " body2=\"b%d\"", J->body[1 - k1]);
            }
            sx_text_printf(&x, " anchor=\"%.17g %.17g 0\"%s/>\n", anchor[0], anchor[1], soft);
        }
        sx_text_printf(&x, "</equality>\n");
    }
    sx_text_printf(&x, "</mujoco>\n");
    if (x.failed) {
        free(x.s);
        return NULL;
    }
    return x.s;
}

/* ------------------------------------------------------------ ids */

static int map_ids(lm_world *w, const mjModel *m, char *err, size_t errlen)
{
    const sx_linkage *L = w->L;
    char name[32];
    w->body_id[0] = 0;
    w->com_site[0] = -1;
    for (int b = 1; b < L->body_count; b++) {
        snprintf(name, sizeof name, "b%d", b);
        w->body_id[b] = mj_name2id(m, mjOBJ_BODY, name);
        snprintf(name, sizeof name, "c%d", b);
        w->com_site[b] = mj_name2id(m, mjOBJ_SITE, name);
        if (w->body_id[b] < 0 || w->com_site[b] < 0) {
            snprintf(err, errlen, "mujoco: internal error: body '%s' not in the model",
                     L->bodies[b].name);
            return 0;
        }
    }
    for (int p = 0; p < L->point_count; p++) {
        snprintf(name, sizeof name, "p%d", p);
        w->point_site[p] = mj_name2id(m, mjOBJ_SITE, name);
        if (w->point_site[p] < 0) {
            snprintf(err, errlen, "mujoco: internal error: point '%s' not in the model",
                     L->points[p].name);
            return 0;
        }
    }
    for (int e = 0; e < m->neq; e++) {
        const char *eq = mj_id2name(m, mjOBJ_EQUALITY, e);
        int j = -1;
        if (eq == NULL || sscanf(eq, "e%d", &j) != 1 || j < 0 || j >= L->joint_count) {
            snprintf(err, errlen, "mujoco: internal error: unknown equality %d", e);
            return 0;
        }
        w->eq_joint[e] = j;
        w->eq_flip[e] = L->joints[j].body[0] == SX_LINK_GROUND;
    }
    return 1;
}

/* ------------------------------------------------------------ assembly */

/* Row k of A (nv columns): the Jacobian of point site s's position (body b), axis c. */
static void point_jac(const lm_world *w, const mjModel *m, mjData *d, int p, double *jacp)
{
    const int b = w->L->points[p].body;
    if (b == SX_LINK_GROUND) {
        memset(jacp, 0, 3 * (size_t)m->nv * sizeof *jacp);
        return;
    }
    mj_jac(m, d, jacp, NULL, d->site_xpos + 3 * w->point_site[p], w->body_id[b]);
}

static void body_jac_rot(const lm_world *w, const mjModel *m, mjData *d, int b, double *jacr)
{
    memset(jacr, 0, 3 * (size_t)m->nv * sizeof *jacr);
    if (b != SX_LINK_GROUND) {
        mj_jacBody(m, d, NULL, jacr, w->body_id[b]);
    }
}

/* The rows [closures (x, y of point[0] - point[1]); input] and their residuals at the
 * data's kinematics (mj_kinematics, mj_comPos done); A nv x nv row-major, scratch 12 nv. */
static void constraint_rows(const lm_world *w, const mjModel *m, mjData *d, double *A, double *r,
                            double *scratch)
{
    const sx_linkage *L = w->L;
    const int nv = m->nv;
    double *j0 = scratch, *j1 = scratch + 3 * nv, *r0 = scratch + 6 * nv, *r1 = scratch + 9 * nv;
    int row = 0;
    for (int j = 0; j < L->joint_count; j++) {
        if (!w->closure[j]) {
            continue;
        }
        const sx_link_joint *J = &L->joints[j];
        point_jac(w, m, d, J->point[0], j0);
        point_jac(w, m, d, J->point[1], j1);
        const double *x0 = d->site_xpos + 3 * w->point_site[J->point[0]];
        const double *x1 = d->site_xpos + 3 * w->point_site[J->point[1]];
        for (int c = 0; c < 2; c++, row++) {
            r[row] = x0[c] - x1[c];
            for (int k = 0; k < nv; k++) {
                A[row * nv + k] = j0[c * nv + k] - j1[c * nv + k];
            }
        }
    }
    /* the input row */
    const sx_link_input *in = &L->input;
    double *a = A + row * nv;
    if (in->kind == SX_INPUT_BODY_ANGLE) {
        body_jac_rot(w, m, d, in->index, r0);
        for (int k = 0; k < nv; k++) {
            a[k] = r0[2 * nv + k];
        }
        r[row] = lm_body_phi(w, d, in->index, w->phi_ref[in->index]) - in->value;
        return;
    }
    const sx_link_joint *J = &L->joints[in->index];
    const double phi0 = lm_body_phi(w, d, J->body[0], w->phi_ref[J->body[0]]);
    const double phi1 = lm_body_phi(w, d, J->body[1], w->phi_ref[J->body[1]]);
    body_jac_rot(w, m, d, J->body[0], r0);
    body_jac_rot(w, m, d, J->body[1], r1);
    if (in->kind == SX_INPUT_JOINT_ANGLE) {
        for (int k = 0; k < nv; k++) {
            a[k] = r0[2 * nv + k] - r1[2 * nv + k];
        }
        r[row] = phi0 - phi1 - in->value;
        return;
    }
    /* a slide: e . (x0 - x1), e = R(phi1) axis; d/dq: e . (J0 - J1) + (k x e) . (x0 - x1) dphi1 */
    const double e[2] = {cos(phi1) * J->axis[0] - sin(phi1) * J->axis[1],
                         sin(phi1) * J->axis[0] + cos(phi1) * J->axis[1]};
    const double ke[2] = {-e[1], e[0]};
    const double *x0 = d->site_xpos + 3 * w->point_site[J->point[0]];
    const double *x1 = d->site_xpos + 3 * w->point_site[J->point[1]];
    const double dx[2] = {x0[0] - x1[0], x0[1] - x1[1]};
    point_jac(w, m, d, J->point[0], j0);
    point_jac(w, m, d, J->point[1], j1);
    for (int k = 0; k < nv; k++) {
        a[k] = e[0] * (j0[k] - j1[k]) + e[1] * (j0[nv + k] - j1[nv + k]) +
               (ke[0] * dx[0] + ke[1] * dx[1]) * r1[2 * nv + k];
    }
    r[row] = e[0] * dx[0] + e[1] * dx[1] - in->value;
}

/* Solve A x = b (n x n, row-major, destroyed) by Gaussian elimination with partial
 * pivoting; 0 when singular (pivot below tiny of the largest). */
static int dense_solve(double *A, double *b, int n)
{
    double amax = 0.0;
    for (int i = 0; i < n * n; i++) {
        amax = fmax(amax, fabs(A[i]));
    }
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++) {
            if (fabs(A[r * n + c]) > fabs(A[p * n + c])) {
                p = r;
            }
        }
        if (!(fabs(A[p * n + c]) > 1e-12 * amax)) {
            return 0;
        }
        if (p != c) {
            for (int k = 0; k < n; k++) {
                const double t = A[c * n + k];
                A[c * n + k] = A[p * n + k];
                A[p * n + k] = t;
            }
            const double t = b[c];
            b[c] = b[p];
            b[p] = t;
        }
        for (int r = c + 1; r < n; r++) {
            const double f = A[r * n + c] / A[c * n + c];
            for (int k = c; k < n; k++) {
                A[r * n + k] -= f * A[c * n + k];
            }
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        double s = b[c];
        for (int k = c + 1; k < n; k++) {
            s -= A[c * n + k] * b[k];
        }
        b[c] = s / A[c * n + c];
    }
    return 1;
}

/* Newton on [closures; input - value] = 0 in the tree's coordinates of model m (built at
 * the guesses, without the equalities); the assembled poses into pose. */
static sx_status assemble(lm_world *w, const mjModel *m, mjData *d, double (*pose)[3], char *err,
                          size_t errlen)
{
    const sx_linkage *L = w->L;
    const int nv = m->nv;
    double *A = malloc(((size_t)nv * (size_t)nv + 14 * (size_t)nv + 1) * sizeof *A);
    if (A == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    double *r = A + nv * nv, *scratch = r + nv;
    double worst = INFINITY;
    int it = 0, singular = 0;
    for (; it < ASSEMBLY_ITERATIONS; it++) {
        mj_kinematics(m, d);
        mj_comPos(m, d);
        constraint_rows(w, m, d, A, r, scratch);
        worst = 0.0;
        for (int k = 0; k < nv; k++) {
            worst = fmax(worst, fabs(r[k]));
        }
        if (worst <= ASSEMBLY_TOL * w->length_scale) {
            break;
        }
        if (!dense_solve(A, r, nv)) {
            singular = 1;
            break;
        }
        for (int k = 0; k < nv; k++) {
            d->qpos[k] -= r[k];
        }
    }
    free(A);
    if (singular || it == ASSEMBLY_ITERATIONS) {
        snprintf(err, errlen, "mujoco: %s: cannot assemble the initial configuration at input = "
                 "%.17g: %s (residual %.3g after %d Newton iterations from the given poses)",
                 lm_label(L), L->input.value,
                 singular ? "the input does not determine the pose there (singular Jacobian)"
                          : "the loops do not close",
                 worst, it);
        return SX_ERR_INPUT;
    }
    for (int b = 1; b < L->body_count; b++) {
        const int id = w->body_id[b];
        pose[b][0] = d->xpos[3 * id];
        pose[b][1] = d->xpos[3 * id + 1];
        pose[b][2] = lm_body_phi(w, d, b, w->phi_ref[b]);
    }
    return SX_OK;
}

/* qvel from the input's rate: [closures; input] qvel = [0; rate] at qpos = 0. */
static sx_status initial_velocities(lm_world *w, char *err, size_t errlen)
{
    const mjModel *m = w->m;
    mjData *d = w->d;
    const int nv = m->nv;
    double *A = malloc(((size_t)nv * (size_t)nv + 14 * (size_t)nv + 1) * sizeof *A);
    if (A == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    double *r = A + nv * nv, *scratch = r + nv;
    mj_kinematics(m, d);
    mj_comPos(m, d);
    constraint_rows(w, m, d, A, r, scratch);
    memset(r, 0, (size_t)nv * sizeof *r);
    r[nv - 1] = w->L->input.rate;
    const int ok = dense_solve(A, r, nv);
    if (ok) {
        memcpy(d->qvel, r, (size_t)nv * sizeof *r);
    } else {
        snprintf(err, errlen, "mujoco: %s: the initial configuration is singular: the input "
                 "does not determine the velocities there", lm_label(w->L));
    }
    free(A);
    return ok ? SX_OK : SX_ERR_INPUT;
}

double lm_input_force(lm_world *w)
{
    const mjModel *m = w->m;
    const mjData *d0 = w->d;
    mjData *d = w->d;
    const int nv = m->nv;
    double *A = w->q_rows, *u = A + nv * nv, *scratch = u + nv;
    constraint_rows(w, m, d, A, u, scratch);
    memset(u, 0, (size_t)nv * sizeof *u);
    u[nv - 1] = 1.0; /* dq/ds: [closures; input] u = [0; 1] */
    if (!dense_solve(A, u, nv)) {
        return NAN;
    }
    const sx_linkage *L = w->L;
    double Q = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        const double *rc = d0->site_xpos + 3 * w->com_site[b];
        mj_jac(m, d, scratch, scratch + 3 * nv, rc, w->body_id[b]);
        double v[2] = {0.0, 0.0}, om = 0.0;
        for (int k = 0; k < nv; k++) {
            v[0] += scratch[k] * u[k];
            v[1] += scratch[nv + k] * u[k];
            om += scratch[3 * nv + 2 * nv + k] * u[k];
        }
        const double *o = w->wrench + 3 * b; /* the loads, about the origin */
        const double F[2] = {o[0] + w->mass[b] * L->gravity[0], o[1] + w->mass[b] * L->gravity[1]};
        const double Mc = o[2] - (rc[0] * o[1] - rc[1] * o[0]);
        Q += F[0] * v[0] + F[1] * v[1] + Mc * om;
    }
    return Q;
}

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
    double res[6];
    mj_objectVelocity(w->m, d, mjOBJ_SITE, w->com_site[b], res, 0);
    return res[2];
}

void lm_loads(const lm_world *w, const mjData *d, double t, double *damp_power)
{
    const sx_linkage *L = w->L;
    memset(w->wrench, 0, 3 * (size_t)L->body_count * sizeof *w->wrench);
    *damp_power = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        if (w->cancel[b] > 0.0) { /* a massless body's stand-in: no weight */
            const double *rc = d->site_xpos + 3 * w->com_site[b];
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
static void passive_linkage(void *ctx, const mjModel *m, mjData *d)
{
    const lm_world *w = ctx;
    double damp;
    lm_loads(w, d, d->time, &damp);
    for (int b = 1; b < w->L->body_count; b++) {
        const double *o = w->wrench + 3 * b;
        if (o[0] == 0.0 && o[1] == 0.0 && o[2] == 0.0) {
            continue;
        }
        const double *rc = d->site_xpos + 3 * w->com_site[b];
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
 * connect at B open by 1.9e-4 m). Tuned: that term is added to efc_aref, the rows then
 * ask J qacc = aref - (dJ/dt) qvel, the acceleration of the exact constraint. (dJ/dt)
 * qvel by a central difference of the anchors' relative velocity J(q +- h qvel) qvel,
 * h |qvel| = 1e-5 (rad or m: the difference's error ~1e-10 relative). */
static void connect_velocities(lm_world *w, const mjModel *m, const mjData *d, double h,
                               double *v)
{
    mjData *p = w->probe;
    const int nv = m->nv;
    for (int k = 0; k < nv; k++) {
        p->qpos[k] = d->qpos[k] + h * d->qvel[k]; /* hinges and slides only: nq = nv */
    }
    mj_kinematics(m, p);
    mj_comPos(m, p);
    for (int e = 0; e < m->neq; e++) {
        const sx_link_joint *J = &w->L->joints[w->eq_joint[e]];
        const int k1 = w->eq_flip[e];
        double *out = v + 3 * e;
        out[0] = out[1] = out[2] = 0.0;
        for (int side = 0; side < 2; side++) {
            const int pt = J->point[side == 0 ? k1 : 1 - k1], b = J->body[side == 0 ? k1 : 1 - k1];
            if (b == SX_LINK_GROUND) {
                continue;
            }
            mj_jac(m, p, w->probe_jac, NULL, p->site_xpos + 3 * w->point_site[pt], w->body_id[b]);
            for (int c = 0; c < 3; c++) {
                double s = 0.0;
                for (int k = 0; k < nv; k++) {
                    s += w->probe_jac[c * nv + k] * d->qvel[k];
                }
                out[c] += side == 0 ? s : -s;
            }
        }
    }
}

static void convective_correction(void *ctx, const mjModel *m, mjData *d)
{
    lm_world *w = ctx;
    if (m->neq == 0) {
        return;
    }
    double vmax = 0.0;
    for (int k = 0; k < m->nv; k++) {
        vmax = fmax(vmax, fabs(d->qvel[k]));
    }
    if (!(vmax > 0.0) || !isfinite(vmax)) {
        return;
    }
    const double h = 1e-5 / vmax;
    double *vp = w->probe_v, *vm = w->probe_v + 3 * m->neq;
    connect_velocities(w, m, d, h, vp);
    connect_velocities(w, m, d, -h, vm);
    for (int i = 0; i < d->nefc; i++) {
        if (d->efc_type[i] != mjCNSTR_EQUALITY) {
            continue;
        }
        int first = i;
        while (first > 0 && d->efc_type[first - 1] == mjCNSTR_EQUALITY &&
               d->efc_id[first - 1] == d->efc_id[i]) {
            first--;
        }
        const int e = d->efc_id[i], c = i - first;
        d->efc_aref[i] -= (vp[3 * e + c] - vm[3 * e + c]) / (2.0 * h);
    }
}

/* ------------------------------------------------------------ building */

/* The drive law, stop and sample grid as a case (the case functions read them). */
static void fill_drive_case(const sx_linkage *L, sx_case *c)
{
    sx_case_default(c);
    c->drive_mode = L->drive.mode;
    c->slider_force = L->drive.magnitude;
    c->motion_profile = L->drive.profile;
    c->motion_time = L->drive.motion_time;
    c->theta0 = L->input.value;
    c->theta_stop = L->input.stop;
    c->t_end = L->t_end;
    c->sample_interval = L->sample_interval;
    if (L->drive.mode == SX_DRIVE_TABLE) {
        c->force_table_rows = L->drive.table_rows;
        memcpy(c->force_table_t, L->drive.table_t, (size_t)L->drive.table_rows * sizeof(double));
        memcpy(c->force_table_f, L->drive.table_f, (size_t)L->drive.table_rows * sizeof(double));
    }
}

/* The stand-ins of massless bodies (MuJoCo 2.2.2 refuses a moving body without mass or
 * inertia): SX_MUJOCO_K0_MASS kg, its weight cancelled; an inertia of 0 becomes
 * SX_MUJOCO_K0_MASS kg m^2. */
static void mass_properties(lm_world *w)
{
    const sx_linkage *L = w->L;
    double scale = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        const sx_link_body *B = &L->bodies[b];
        w->mass[b] = B->mass > 0.0 ? B->mass : SX_MUJOCO_K0_MASS;
        w->cancel[b] = B->mass > 0.0 ? 0.0 : w->mass[b];
        w->inertia[b] = B->inertia > 0.0 ? B->inertia : SX_MUJOCO_K0_MASS;
        scale = fmax(scale, hypot(B->pose[0], B->pose[1]));
    }
    for (int p = 0; p < L->point_count; p++) {
        scale = fmax(scale, hypot(L->points[p].local[0], L->points[p].local[1]));
    }
    w->length_scale = scale > 0.0 ? scale : 1.0;
}

/* The tuned constraint weights (mujoco/README.md): invweight0 x 1e-4; a stand-in in a
 * connect no softer than its partner (the largest real body's with the ground). */
static void tune_invweights(lm_world *w)
{
    mjModel *m = w->m;
    const sx_linkage *L = w->L;
    double real_max = 0.0;
    for (int b = 1; b < L->body_count; b++) {
        if (L->bodies[b].mass > 0.0) {
            real_max = fmax(real_max, m->body_invweight0[2 * w->body_id[b]]);
        }
    }
    for (int e = 0; e < m->neq; e++) {
        const sx_link_joint *J = &L->joints[w->eq_joint[e]];
        for (int k = 0; k < 2; k++) {
            const int b = J->body[k], other = J->body[1 - k];
            if (b == SX_LINK_GROUND || L->bodies[b].mass > 0.0) {
                continue;
            }
            const int real = other != SX_LINK_GROUND && L->bodies[other].mass > 0.0;
            for (int c = 0; c < 2; c++) {
                const double cap = real ? m->body_invweight0[2 * w->body_id[other] + c]
                                        : real_max > 0.0 ? real_max : INFINITY;
                double *iw = &m->body_invweight0[2 * w->body_id[b] + c];
                *iw = fmin(*iw, cap);
            }
        }
    }
    for (int b = 0; b < 2 * m->nbody; b++) {
        m->body_invweight0[b] *= SX_MUJOCO_INVWEIGHT_SCALE;
    }
}

static sx_status alloc_world(lm_world *w)
{
    const sx_linkage *L = w->L;
    const size_t nb = (size_t)L->body_count, nj = (size_t)L->joint_count + 1;
    const size_t np = (size_t)L->point_count + 1;
    w->drive_case = calloc(1, sizeof *w->drive_case);
    w->parent = calloc(nb, sizeof(int));
    w->tree_joint = calloc(nb, sizeof(int));
    w->order = calloc(nb, sizeof(int));
    w->closure = calloc(nj, sizeof(int));
    w->body_id = calloc(nb, sizeof(int));
    w->com_site = calloc(nb, sizeof(int));
    w->point_site = calloc(np, sizeof(int));
    w->eq_joint = calloc(nj, sizeof(int));
    w->eq_flip = calloc(nj, sizeof(int));
    w->mass = calloc(nb, sizeof(double));
    w->inertia = calloc(nb, sizeof(double));
    w->cancel = calloc(nb, sizeof(double));
    w->phi_ref = calloc(nb, sizeof(double));
    w->wrench = calloc(3 * nb, sizeof(double));
    return w->drive_case && w->parent && w->tree_joint && w->order && w->closure && w->body_id &&
                   w->com_site && w->point_site && w->eq_joint && w->eq_flip && w->mass &&
                   w->inertia && w->cancel && w->phi_ref && w->wrench
               ? SX_OK
               : SX_ERR_NOMEM;
}

/* Load the MJCF of the poses (closures: with the equalities) into w->m, w->d. */
static sx_status load_model(lm_world *w, const double (*pose)[3], const sx_mujoco_options *opt,
                            int closures, char *err, size_t errlen)
{
    char *text = linkage_mjcf(w, pose, opt, closures);
    if (text == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    w->m = sx_mujoco_load_text(text, err, errlen);
    free(text);
    if (w->m == NULL) {
        return SX_ERR_SOLVER;
    }
    w->d = sx_mujoco_make_data(w->m, err, errlen);
    if (w->d == NULL) {
        return SX_ERR_SOLVER;
    }
    if (w->m->nv != w->nv) {
        snprintf(err, errlen, "mujoco: internal error: %d dofs in the model, %d expected",
                 w->m->nv, w->nv);
        return SX_ERR_SOLVER;
    }
    return map_ids(w, w->m, err, errlen) ? SX_OK : SX_ERR_SOLVER;
}

static void free_model(lm_world *w)
{
    if (w->d != NULL) {
        mj_deleteData(w->d);
    }
    if (w->m != NULL) {
        mj_deleteModel(w->m);
    }
    w->d = NULL;
    w->m = NULL;
}

/* The refusals that need no tree: the drive's mode. */
static sx_status check_linkage(const sx_linkage *L, char *err, size_t errlen)
{
    sx_status st = sx_linkage_check(L, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    if (L->drive.mode == SX_DRIVE_MOTION) {
        snprintf(err, errlen, "mujoco: %s: [drive] mode = motion is not supported by this "
                 "engine", lm_label(L));
        return SX_ERR_INPUT;
    }
    if (L->drive.mode == SX_DRIVE_TABLE && L->drive.table_rows > SX_FORCE_TABLE_MAX) {
        snprintf(err, errlen, "mujoco: %s: drive: table: more than %d rows", lm_label(L),
                 SX_FORCE_TABLE_MAX);
        return SX_ERR_INPUT;
    }
    if (isfinite(L->input.stop) && L->input.stop == L->input.value) {
        snprintf(err, errlen, "mujoco: %s: input: stop: expected a value different from value "
                 "(%.17g)", lm_label(L), L->input.value);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

sx_status lm_world_create(const sx_linkage *L, const sx_mujoco_options *opt, lm_world **out,
                          char *err, size_t errlen)
{
    *out = NULL;
    sx_status st = sx_mujoco_options_validate(opt, err, errlen);
    if (st == SX_OK) {
        st = check_linkage(L, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    lm_world *w = calloc(1, sizeof *w);
    double(*pose)[3] = calloc((size_t)L->body_count, sizeof *pose);
    if (w != NULL) {
        w->L = L;
    }
    if (w == NULL || pose == NULL || alloc_world(w) != SX_OK) {
        free(pose);
        lm_world_destroy(w);
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    sx_mujoco_hooks_acquire();
    w->handlers = 1;
    fill_drive_case(L, w->drive_case);
    mass_properties(w);
    st = choose_tree(w, err, errlen);
    if (st == SX_OK) {
        st = sx_mujoco_dt_check(w->drive_case, opt->dt, err, errlen);
    }
    if (st == SX_OK) {
        double(*guess)[3] = calloc((size_t)L->body_count, sizeof *guess);
        if (guess == NULL) {
            snprintf(err, errlen, "mujoco: out of memory");
            st = SX_ERR_NOMEM;
        } else {
            for (int b = 1; b < L->body_count; b++) {
                memcpy(guess[b], L->bodies[b].pose, sizeof guess[b]);
            }
            tree_poses(w, (const double(*)[3])guess, pose);
            free(guess);
        }
    }
    for (int b = 0; b < L->body_count; b++) {
        w->phi_ref[b] = pose[b][2];
    }
    /* pass 1: the tree alone at the guesses, assembled by Newton */
    if (st == SX_OK) {
        st = load_model(w, (const double(*)[3])pose, opt, 0, err, errlen);
    }
    if (st == SX_OK) {
        st = assemble(w, w->m, w->d, pose, err, errlen);
    }
    free_model(w);
    /* pass 2: built at the assembled poses (qpos = 0 there), the loops closed */
    if (st == SX_OK) {
        for (int b = 1; b < L->body_count; b++) {
            w->phi_ref[b] = pose[b][2];
        }
        st = load_model(w, (const double(*)[3])pose, opt, 1, err, errlen);
    }
    free(pose);
    if (st == SX_OK && opt->settings == SX_MUJOCO_TUNED) {
        tune_invweights(w);
    }
    if (st == SX_OK) {
        st = initial_velocities(w, err, errlen);
    }
    if (st == SX_OK) {
        const size_t nv = (size_t)w->m->nv;
        w->q_rows = calloc(nv * nv + 14 * nv + 1, sizeof(double));
        if (w->q_rows == NULL) {
            snprintf(err, errlen, "mujoco: out of memory");
            st = SX_ERR_NOMEM;
        }
    }
    if (st != SX_OK) {
        lm_world_destroy(w);
        return st;
    }
    if (st == SX_OK && opt->settings == SX_MUJOCO_TUNED && w->m->neq > 0) {
        w->probe = sx_mujoco_make_data(w->m, err, errlen);
        w->probe_v = calloc(6 * (size_t)w->m->neq, sizeof(double));
        w->probe_jac = calloc(3 * (size_t)w->m->nv + 1, sizeof(double));
        if (w->probe == NULL || w->probe_v == NULL || w->probe_jac == NULL) {
            lm_world_destroy(w);
            snprintf(err, errlen, "mujoco: out of memory");
            return SX_ERR_NOMEM;
        }
        sx_mujoco_control_hook(convective_correction, w, w->m);
    }
    w->d->time = 0.0;
    sx_mujoco_passive_hook(passive_linkage, w, w->m);
    *out = w;
    return SX_OK;
}

void lm_world_destroy(lm_world *w)
{
    if (w == NULL) {
        return;
    }
    if (w->m != NULL) {
        sx_mujoco_passive_hook(NULL, NULL, NULL);
        sx_mujoco_control_hook(NULL, NULL, NULL);
    }
    if (w->probe != NULL) {
        mj_deleteData(w->probe);
    }
    free(w->probe_v);
    free(w->probe_jac);
    free(w->q_rows);
    free_model(w);
    free(w->drive_case);
    free(w->parent);
    free(w->tree_joint);
    free(w->order);
    free(w->closure);
    free(w->body_id);
    free(w->com_site);
    free(w->point_site);
    free(w->eq_joint);
    free(w->eq_flip);
    free(w->mass);
    free(w->inertia);
    free(w->cancel);
    free(w->phi_ref);
    free(w->wrench);
    if (w->handlers) {
        sx_mujoco_hooks_release();
    }
    free(w);
}
