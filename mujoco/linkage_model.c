/* linkage_model.c -- any planar linkage (mechanism/mechanism_linkage.h) as a MuJoCo model: the
 * spanning tree of its joint graph (fixed and prismatic joints first, then revolute ones)
 * as nested bodies with hinge and slide joints about Z / in the plane, the other revolute
 * joints as connect equalities (tuned, mujoco/README.md), built in
 * two passes: the tree alone at the guesses, assembled (linkage_assembly.c), then the
 * whole model at the assembled poses. What MuJoCo cannot hold is refused with one line.
 * The loads and the convective term: linkage_loads.c. */
#include "mujoco_linkage.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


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

/* 1 when a member of J is a moving body without mass (a stand-in in the model). */
static int joint_of_massless(const sx_linkage *L, const sx_link_joint *J)
{
    for (int k = 0; k < 2; k++) {
        if (J->body[k] != SX_LINK_GROUND && !(L->bodies[J->body[k]].mass > 0.0)) {
            return 1;
        }
    }
    return 0;
}

/* The spanning tree (Kruskal by kind: fixed, prismatic, revolute, each in file order, so
 * that the joints MuJoCo's equalities cannot hold go into the tree where they can; a
 * massless body's revolute joints last), its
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
    /* passes: fixed, prismatic, revolute between bodies with mass (or the ground), then
     * revolute joints of a massless body: its 1e-9 kg stand-in a leaf where the graph
     * allows, not a link carrying real bodies (the paper case through its linkage: the
     * whole chain hung from K0's stand-in, forces 3.1e-8 of the peak, 1.2e-8 as a leaf) */
    static const sx_link_joint_type kinds[4] = {SX_LINK_FIXED, SX_LINK_PRISMATIC, SX_LINK_REVOLUTE,
                                                SX_LINK_REVOLUTE};
    for (int k = 0; k < 4; k++) {
        for (int j = 0; j < nj; j++) {
            const sx_link_joint *J = &L->joints[j];
            if (J->type != kinds[k] ||
                (J->type == SX_LINK_REVOLUTE && joint_of_massless(L, J) != (k == 3))) {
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
    for (int b = 1; b < L->body_count; b++) {
        snprintf(name, sizeof name, "b%d", b);
        w->body_id[b] = mj_name2id(m, mjOBJ_BODY, name);
        if (w->body_id[b] < 0) {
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

/* ------------------------------------------------------------ building */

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

/* The tuned constraint weights (mujoco/README.md): invweight0 x 1e-7 (the former chain
 * builder's 1e-4: with the convective term and tc = 16 dt the compliance R tc^2 is what is left,
 * and R scales with it); a stand-in in a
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
        m->body_invweight0[b] *= SX_MUJOCO_LINKAGE_INVWEIGHT_SCALE;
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
    w->point_site = calloc(np, sizeof(int));
    w->eq_joint = calloc(nj, sizeof(int));
    w->eq_flip = calloc(nj, sizeof(int));
    w->mass = calloc(nb, sizeof(double));
    w->inertia = calloc(nb, sizeof(double));
    w->cancel = calloc(nb, sizeof(double));
    w->phi_ref = calloc(nb, sizeof(double));
    w->wrench = calloc(3 * nb, sizeof(double));
    return w->drive_case && w->parent && w->tree_joint && w->order && w->closure && w->body_id &&
                   w->point_site && w->eq_joint && w->eq_flip && w->mass &&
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
    if (closures) {
        w->mjcf = text; /* the model that runs (sx_mujoco_mjcf) */
    } else {
        free(text);
    }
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
    st = sx_linkage_drive_case(L, w->drive_case, err, errlen); /* the law as a case */
    mass_properties(w);
    if (st == SX_OK) {
        st = choose_tree(w, err, errlen);
    }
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
        st = lm_assemble(w, w->m, w->d, pose, err, errlen);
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
        st = lm_initial_velocities(w, err, errlen);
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
        w->conv_acc = calloc(6 * (size_t)w->m->nbody, sizeof(double));
        w->conv_rel = calloc(3 * (size_t)w->m->neq, sizeof(double));
        if (w->conv_acc == NULL || w->conv_rel == NULL) {
            lm_world_destroy(w);
            snprintf(err, errlen, "mujoco: out of memory");
            return SX_ERR_NOMEM;
        }
        sx_mujoco_control_hook(lm_convective_correction, w, w->m);
    }
    w->d->time = 0.0;
    sx_mujoco_passive_hook(lm_passive, w, w->m);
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
    free(w->mjcf);
    free(w->conv_acc);
    free(w->conv_rel);
    free(w->q_rows);
    free_model(w);
    free(w->drive_case);
    free(w->parent);
    free(w->tree_joint);
    free(w->order);
    free(w->closure);
    free(w->body_id);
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
