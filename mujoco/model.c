/* model.c -- the chain as MJCF (generated in memory, loaded from a virtual file), the
 * tuning through the API, the passive callback that applies the drive and the tip
 * loads, and MuJoCo's error handler routed into the project's error path. */
#include "mujoco_internal.h"

#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MJCF_NAME "scissor-xval-chain.xml"

/* ------------------------------------------------------------ MJCF text */

static void quat_z(double angle, double q[4])
{
    q[0] = cos(0.5 * angle);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = sin(0.5 * angle);
}

/* Opening tag of pole p's body (its frame: origin at the centre k_t, X along the pole),
 * placed relative to its parent (the previous pole, or the world for a_1). */
static void pole_body_open(sx_text *x, const sx_case *c, const sx_topology *topo, int p)
{
    const double th = c->theta0, l = c->pole_length;
    const sx_pole *pole = &topo->poles[p];
    double pos[2], ang;
    double centre[2];
    sx_reference_point(c, topo, th, pole->middle, centre);
    if (p == 0) {
        pos[0] = centre[0];
        pos[1] = centre[1];
        ang = sx_reference_pole_angle(pole, th);
    } else {
        const sx_pole *par = &topo->poles[p - 1];
        double pc[2];
        sx_reference_point(c, topo, th, par->middle, pc);
        const double pa = sx_reference_pole_angle(par, th);
        const double dx = centre[0] - pc[0], dy = centre[1] - pc[1];
        pos[0] = cos(pa) * dx + sin(pa) * dy; /* R(-pa) (centre - parent centre) */
        pos[1] = -sin(pa) * dx + cos(pa) * dy;
        ang = sx_reference_pole_angle(pole, th) - pa;
    }
    double q[4];
    quat_z(ang, q);
    sx_text_printf(x, "<body name=\"%s\" pos=\"%.17g %.17g 0\" quat=\"%.17g 0 0 %.17g\">\n",
                   pole->name, pos[0], pos[1], q[0], q[3]);
    /* a_1's hinge j_11 at its start (to the world), a_(t+1)'s j_t2 at its start (to b_t),
     * b_t's k_t at its centre (to a_t) */
    const double hinge_x = pole->family == SX_POLE_A ? -0.5 * l : 0.0;
    sx_text_printf(x, "<joint name=\"h_%s\" type=\"hinge\" axis=\"0 0 1\" pos=\"%.17g 0 0\"",
                   pole->name, hinge_x);
    if (pole->family == SX_POLE_B && (c->pivot_stiffness != 0.0 || c->pivot_damping != 0.0)) {
        /* q = theta_ref - theta (b_t turns by -theta relative to a_t), so the spring
         * -k (theta - theta_free) is the joint's -k (q - (theta_ref - theta_free)) */
        sx_text_printf(x, " stiffness=\"%.17g\" damping=\"%.17g\" springref=\"%.17g\"",
                       c->pivot_stiffness, c->pivot_damping, th - c->pivot_free_angle);
    }
    sx_text_printf(x, "/>\n");
    const double m = c->pole_mass, r = c->pole_radius;
    const double jt = sx_case_pole_inertia(c);
    sx_text_printf(x, "<inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                   m, 0.5 * m * r * r, jt, jt);
    sx_text_printf(x, "<site name=\"%s_start\" pos=\"%.17g 0 0\"/>\n", pole->name, -0.5 * l);
    sx_text_printf(x, "<site name=\"%s_end\" pos=\"%.17g 0 0\"/>\n", pole->name, 0.5 * l);
    sx_text_printf(x, "<site name=\"%s_mid\" pos=\"0 0 0\"/>\n", pole->name);
}

char *sx_mujoco_mjcf(const sx_case *c, const sx_mujoco_options *opt)
{
    sx_topology *topo = sx_topology_create(c->units);
    if (topo == NULL) {
        return NULL;
    }
    const int tuned = opt->settings == SX_MUJOCO_TUNED;
    static const char *const integ[] = {"RK4", "Euler", "implicit"};
    sx_text x = {0};
    sx_text_printf(&x, "<mujoco model=\"scissor-xval\">\n<compiler angle=\"radian\"/>\n");
    sx_text_printf(&x, "<option timestep=\"%.17g\" integrator=\"%s\" gravity=\"%.17g %.17g 0\"",
                   opt->dt, integ[opt->integrator], c->gravity[0], c->gravity[1]);
    if (tuned) {
        sx_text_printf(&x, " solver=\"Newton\" tolerance=\"%g\" iterations=\"%d\"",
                       SX_MUJOCO_TOLERANCE, SX_MUJOCO_ITERATIONS);
    }
    sx_text_printf(&x, ">\n<flag contact=\"disable\" energy=\"enable\"%s/>\n</option>\n",
                   tuned ? " refsafe=\"disable\"" : "");
    sx_text_printf(&x, "<worldbody>\n");
    /* K0 on its slide along Y at i_11 */
    double i11[2];
    sx_reference_point(c, topo, c->theta0, sx_point_top(c->units, 0), i11);
    const double mk = c->slider_mass > 0.0 ? c->slider_mass : SX_MUJOCO_K0_MASS;
    sx_text_printf(&x, "<body name=\"K0\" pos=\"0 %.17g 0\">\n", i11[1]);
    sx_text_printf(&x, "<joint name=\"slide\" type=\"slide\" axis=\"0 1 0\"/>\n");
    sx_text_printf(&x, "<inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                   mk, 1e-3 * mk, 1e-3 * mk, 1e-3 * mk);
    sx_text_printf(&x, "<site name=\"K0_i\" pos=\"0 0 0\"/>\n</body>\n");
    for (int p = 0; p < topo->pole_count; p++) {
        pole_body_open(&x, c, topo, p);
    }
    for (int p = 0; p < topo->pole_count; p++) {
        sx_text_printf(&x, "</body>\n");
    }
    sx_text_printf(&x, "</worldbody>\n<equality>\n");
    char soft[160] = "";
    if (tuned) {
        const double s = SX_MUJOCO_SOLIMP;
        const double tc =
            opt->timeconst > 0.0 ? opt->timeconst : SX_MUJOCO_TIMECONST_PER_DT * opt->dt;
        snprintf(soft, sizeof soft, " solref=\"%.17g %g\" solimp=\"%g %g 0.001 0.5 2\"", tc,
                 SX_MUJOCO_DAMPRATIO, s, s);
    }
    for (int t = 1; t < c->units; t++) { /* i_t2: a_t's end on b_(t+1)'s start */
        sx_text_printf(&x, "<connect name=\"top_%d\" body1=\"a_%d\" body2=\"b_%d\" anchor=\"%.17g 0 0\"%s/>\n",
                       t, t, t + 1, 0.5 * c->pole_length, soft);
    }
    sx_text_printf(&x, "<connect name=\"i_11\" body1=\"b_1\" body2=\"K0\" anchor=\"%.17g 0 0\"%s/>\n",
                   -0.5 * c->pole_length, soft);
    sx_text_printf(&x, "</equality>\n</mujoco>\n");
    sx_topology_destroy(topo);
    if (x.failed) {
        free(x.s);
        return NULL;
    }
    return x.s;
}

/* ------------------------------------------------------------ errors and warnings */

static _Thread_local long warning_count;

/* MuJoCo's process-global hooks (error, warning, passive callback) as they were before
 * the first live world: restored when the last one is destroyed. */
static int live_worlds;
static void (*saved_user_error)(const char *);
static void (*saved_user_warning)(const char *);
static mjfGeneric saved_passive;
static mjfGeneric saved_control;
static void passive_loads(const mjModel *m, mjData *d);
static void control_hook(const mjModel *m, mjData *d);

/* Every call of ours into MuJoCo that can raise an error is guarded (load, make data,
 * forward, step): the error comes back as a status. An error outside our guards is
 * someone else's MuJoCo call while a world of ours is alive: it goes to the handler that
 * was there before ours (or, if none, to MuJoCo's own behaviour: message and exit). */
static void error_handler(const char *msg)
{
    char message[512];
    snprintf(message, sizeof message, "MuJoCo error: %s", msg);
    sx_guard_escape(message); /* returns only outside our guards */
    if (saved_user_error != NULL) {
        saved_user_error(msg);
        return;
    }
    fprintf(stderr, "scissor-xval: %s\n", message);
    exit(EXIT_FAILURE); /* what mju_error does without a user handler */
}

static void warning_handler(const char *msg)
{
    warning_count++;
    if (saved_user_warning != NULL) {
        saved_user_warning(msg);
    }
}

long sx_mujoco_warning_count(void)
{
    return warning_count;
}

/* Ours while a world lives (the passive callback too: the model's compilation calls it,
 * a no-op until a world is active); the previous ones back after the last (not
 * thread-safe: worlds are created and destroyed on one thread, as MuJoCo's globals
 * require). */
void sx_mujoco_hooks_acquire(void)
{
    if (live_worlds++ == 0) {
        saved_user_error = mju_user_error;
        saved_user_warning = mju_user_warning;
        saved_passive = mjcb_passive;
        saved_control = mjcb_control;
        mju_user_error = error_handler;
        mju_user_warning = warning_handler;
        mjcb_passive = passive_loads;
        mjcb_control = control_hook;
    }
}

void sx_mujoco_hooks_release(void)
{
    if (live_worlds > 0 && --live_worlds == 0) {
        mju_user_error = saved_user_error;
        mju_user_warning = saved_user_warning;
        mjcb_passive = saved_passive;
        mjcb_control = saved_control;
        saved_user_error = saved_user_warning = NULL;
        saved_passive = saved_control = NULL;
    }
}

/* ------------------------------------------------------------ the passive callback */

static _Thread_local const sx_mujoco_world *active;
/* A linkage world's loads (linkage_model.c): its function and context, for its model. */
static _Thread_local sx_mujoco_passive_fn hook_fn;
static _Thread_local void *hook_ctx;
static _Thread_local const mjModel *hook_model;

void sx_mujoco_passive_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m)
{
    hook_fn = fn;
    hook_ctx = ctx;
    hook_model = m;
}

/* The control callback's function (a linkage world's constraint correction): MuJoCo
 * calls mjcb_control after the velocity stage (efc_aref computed) and before the
 * constraint solver, at every evaluation. */
static _Thread_local sx_mujoco_passive_fn control_fn;
static _Thread_local void *control_ctx;
static _Thread_local const mjModel *control_model;

void sx_mujoco_control_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m)
{
    control_fn = fn;
    control_ctx = ctx;
    control_model = m;
}

static void control_hook(const mjModel *m, mjData *d)
{
    if (control_fn != NULL && control_model == m) {
        control_fn(control_ctx, m, d);
    }
}

/* F(t) on K0's slide DOF and the tip loads at i_N2, j_N2, at every evaluation (every RK4
 * stage sees its own time and positions); the weight of the 1e-9 kg K0 cancelled. */
static void passive_loads(const mjModel *m, mjData *d)
{
    const sx_mujoco_world *w = active;
    if (hook_fn != NULL && hook_model == m) {
        hook_fn(hook_ctx, m, d);
        return;
    }
    if (w == NULL || w->m != m) {
        return;
    }
    const sx_case *c = w->c;
    d->qfrc_passive[w->k0_dof] += sx_drive_force(c, d->time) - w->k0_cancel * c->gravity[1];
    const double zero[3] = {0.0, 0.0, 0.0};
    if (c->tip_force_i[0] != 0.0 || c->tip_force_i[1] != 0.0) {
        const double f[3] = {c->tip_force_i[0], c->tip_force_i[1], 0.0};
        mj_applyFT(m, d, f, zero, d->site_xpos + 3 * w->tip_i_site,
                   m->site_bodyid[w->tip_i_site], d->qfrc_passive);
    }
    if (c->tip_force_j[0] != 0.0 || c->tip_force_j[1] != 0.0) {
        const double f[3] = {c->tip_force_j[0], c->tip_force_j[1], 0.0};
        mj_applyFT(m, d, f, zero, d->site_xpos + 3 * w->tip_j_site,
                   m->site_bodyid[w->tip_j_site], d->qfrc_passive);
    }
}

void sx_mujoco_world_activate(const sx_mujoco_world *w)
{
    active = w; /* passive_loads is installed while any world lives */
}

sx_status sx_mujoco_guarded(sx_mujoco_world *w, int what, sx_mujoco_integrator integ, char *err,
                            size_t errlen)
{
    return sx_mujoco_guarded_call(w->m, w->d, what, integ, err, errlen);
}

sx_status sx_mujoco_guarded_call(const mjModel *m, mjData *d, int what, sx_mujoco_integrator integ,
                                 char *err, size_t errlen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        if (what == 0) {
            mj_forward(m, d);
        } else if (integ == SX_MUJOCO_RK4) {
            mj_RungeKutta(m, d, 4);
        } else if (integ == SX_MUJOCO_EULER) {
            mj_Euler(m, d);
        } else {
            /* the public path to MuJoCo's implicit integrator: mj_step2 with the model's
             * integrator implicit (the MJCF sets it); after our mj_forward it redoes the
             * acceleration and constraint stages from the same state (same numbers) */
            if (m->opt.integrator != mjINT_IMPLICIT) {
                sx_guard_leave();
                snprintf(err, errlen, "mujoco: internal error: the model's integrator is not "
                         "implicit");
                return SX_ERR_SOLVER;
            }
            mj_step2(m, d);
        }
        sx_guard_leave();
        return SX_OK;
    }
    snprintf(err, errlen, "%s", sx_guard_message());
    return SX_ERR_SOLVER;
}

/* ------------------------------------------------------------ building */

static int find_id(const mjModel *m, int type, const char *name, char *err, size_t errlen)
{
    const int id = mj_name2id(m, type, name);
    if (id < 0) {
        snprintf(err, errlen, "mujoco: internal error: no object '%s' in the model", name);
    }
    return id;
}

/* mj_loadXML with MuJoCo's errors caught (msg gets either kind of message). */
static mjModel *guarded_load(const mjVFS *vfs, char *msg, int msglen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        mjModel *m = mj_loadXML(MJCF_NAME, vfs, msg, msglen);
        sx_guard_leave();
        return m;
    }
    snprintf(msg, (size_t)msglen, "%s", sx_guard_message());
    return NULL;
}

/* mj_makeData with MuJoCo's errors caught (out of memory raises one). */
mjData *sx_mujoco_make_data(const mjModel *m, char *err, size_t errlen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        mjData *d = mj_makeData(m);
        sx_guard_leave();
        return d;
    }
    snprintf(err, errlen, "mujoco: %s", sx_guard_message());
    return NULL;
}

mjModel *sx_mujoco_load_text(const char *text, char *err, size_t errlen)
{
    mjVFS *vfs = malloc(sizeof *vfs); /* ~2 MB of name table: never on the stack */
    if (vfs == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return NULL;
    }
    mj_defaultVFS(vfs);
    const int len = (int)strlen(text);
    mjModel *m = NULL;
    if (mj_makeEmptyFileVFS(vfs, MJCF_NAME, len) != 0) {
        snprintf(err, errlen, "mujoco: cannot make the model's virtual file");
    } else {
        memcpy(vfs->filedata[mj_findFileVFS(vfs, MJCF_NAME)], text, (size_t)len);
        char msg[1000] = "";
        m = guarded_load(vfs, msg, (int)sizeof msg);
        if (m == NULL) {
            snprintf(err, errlen, "mujoco: the model did not load: %s", msg);
        }
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return m;
}

/* The model's ids the run reads: each pole's body and hinge dof, K0's, each point's site
 * on its owner pole (docs/model.md: who meets where), each connect's joint and bodies.
 * 0 with the message in err when one is missing. */
static int map_ids(sx_mujoco_world *w, char *err, size_t errlen)
{
    const mjModel *m = w->m;
    const sx_topology *topo = w->topo;
    char name[64];
    int bad = 0;
    for (int p = 0; p < topo->pole_count && !bad; p++) {
        w->pole_body[p] = find_id(m, mjOBJ_BODY, topo->poles[p].name, err, errlen);
        snprintf(name, sizeof name, "h_%s", topo->poles[p].name);
        const int j = find_id(m, mjOBJ_JOINT, name, err, errlen);
        bad = w->pole_body[p] < 0 || j < 0;
        w->pole_dof[p] = bad ? 0 : m->jnt_dofadr[j];
    }
    w->k0_body = find_id(m, mjOBJ_BODY, "K0", err, errlen);
    const int slide = find_id(m, mjOBJ_JOINT, "slide", err, errlen);
    bad = bad || w->k0_body < 0 || slide < 0;
    w->k0_dof = bad ? 0 : m->jnt_dofadr[slide];
    /* each point's site on its owner pole (docs/model.md: who meets where) */
    const int n = w->c->units;
    for (int p = 0; p < topo->point_count && !bad; p++) {
        const sx_point *pt = &topo->points[p];
        if (pt->kind == SX_POINT_PIVOT) {
            snprintf(name, sizeof name, "a_%d_mid", pt->column);
        } else if (pt->kind == SX_POINT_TOP) {
            if (pt->column == 0) {
                snprintf(name, sizeof name, "b_1_start");
            } else {
                snprintf(name, sizeof name, "a_%d_end", pt->column);
            }
        } else if (pt->column == 0) {
            snprintf(name, sizeof name, "a_1_start");
        } else {
            snprintf(name, sizeof name, "b_%d_end", pt->column);
        }
        w->point_site[p] = find_id(m, mjOBJ_SITE, name, err, errlen);
        bad = w->point_site[p] < 0;
    }
    for (int e = 0; e < m->neq && !bad; e++) {
        const char *eq = mj_id2name(m, mjOBJ_EQUALITY, e);
        int t = 0;
        if (eq != NULL && strcmp(eq, "i_11") == 0) {
            w->eq_joint[e] = sx_joint_slider(n);
            w->eq_body1[e] = sx_pole_index(1, SX_POLE_B);
            w->eq_body2[e] = -1;
        } else if (eq != NULL && sscanf(eq, "top_%d", &t) == 1 && t >= 1 && t < n) {
            w->eq_joint[e] = sx_joint_top(n, t);
            w->eq_body1[e] = sx_pole_index(t, SX_POLE_A);
            w->eq_body2[e] = sx_pole_index(t + 1, SX_POLE_B);
        } else {
            snprintf(err, errlen, "mujoco: internal error: unknown equality %d", e);
            bad = 1;
        }
    }
    return !bad;
}

/* The tuned settings' constraint weights (mujoco/README.md): the regulariser
 * R ~ (1 - d)/d * invweight 1e-4 below solimp's ceiling, K0 no softer than b_1. */
static void tune_invweights(sx_mujoco_world *w)
{
    mjModel *m = w->m;
    for (int b = 0; b < 2 * m->nbody; b++) {
        m->body_invweight0[b] *= SX_MUJOCO_INVWEIGHT_SCALE;
    }
    /* K0's stand-in mass makes its invweight0 ~1/1e-9: no softer than b_1's */
    const int pb = w->pole_body[sx_pole_index(1, SX_POLE_B)];
    for (int k = 0; k < 2; k++) {
        m->body_invweight0[2 * w->k0_body + k] =
            fmin(m->body_invweight0[2 * w->k0_body + k], m->body_invweight0[2 * pb + k]);
    }
}

/* The initial velocities from omega0 (qpos = 0 is the built configuration theta0):
 * a_1 turns at omega/2, b_t against a_t at -omega, a_(t+1) against b_t at +omega, K0 at
 * d/dt (l sin(theta/2)). */
static void initial_velocities(sx_mujoco_world *w)
{
    const sx_case *c = w->c;
    const sx_topology *topo = w->topo;
    const double om = c->omega0;
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        w->d->qvel[w->pole_dof[p]] = p == 0 ? 0.5 * om : pole->family == SX_POLE_B ? -om : om;
    }
    w->d->qvel[w->k0_dof] = 0.5 * c->pole_length * cos(0.5 * c->theta0) * om;
}

sx_status sx_mujoco_world_create(const sx_case *c, const sx_topology *topo,
                                 const sx_mujoco_options *opt, sx_mujoco_world **out, char *err,
                                 size_t errlen)
{
    *out = NULL;
    sx_status st = sx_mujoco_options_validate(opt, err, errlen);
    if (st == SX_OK) {
        st = sx_mujoco_check_case(c, err, errlen);
    }
    if (st != SX_OK) {
        return st;
    }
    sx_mujoco_world *w = calloc(1, sizeof *w);
    char *text = sx_mujoco_mjcf(c, opt);
    if (w == NULL || text == NULL) {
        free(w);
        free(text);
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    sx_mujoco_hooks_acquire(); /* restored by sx_mujoco_world_destroy */
    w->handlers = 1;
    w->c = c;
    w->topo = topo;
    w->theta_ref = c->theta0;
    w->m = sx_mujoco_load_text(text, err, errlen);
    free(text);
    if (w->m == NULL) {
        sx_mujoco_world_destroy(w);
        return SX_ERR_SOLVER;
    }
    mjModel *m = w->m;
    w->d = sx_mujoco_make_data(m, err, errlen);
    w->pole_body = calloc((size_t)topo->pole_count, sizeof *w->pole_body);
    w->pole_dof = calloc((size_t)topo->pole_count, sizeof *w->pole_dof);
    w->point_site = calloc((size_t)topo->point_count, sizeof *w->point_site);
    w->eq_joint = calloc((size_t)m->neq, sizeof *w->eq_joint);
    w->eq_body1 = calloc((size_t)m->neq, sizeof *w->eq_body1);
    w->eq_body2 = calloc((size_t)m->neq, sizeof *w->eq_body2);
    if (w->d == NULL || w->pole_body == NULL || w->pole_dof == NULL || w->point_site == NULL ||
        w->eq_joint == NULL || w->eq_body1 == NULL || w->eq_body2 == NULL) {
        sx_mujoco_world_destroy(w);
        snprintf(err, errlen, "mujoco: out of memory");
        return SX_ERR_NOMEM;
    }
    if (!map_ids(w, err, errlen)) {
        sx_mujoco_world_destroy(w);
        return SX_ERR_SOLVER;
    }
    w->tip_i_site = w->point_site[sx_point_top(c->units, c->units)];
    w->tip_j_site = w->point_site[sx_point_bottom(c->units, c->units)];
    w->k0_mass = m->body_mass[w->k0_body];
    w->k0_cancel = c->slider_mass > 0.0 ? 0.0 : w->k0_mass;
    if (opt->settings == SX_MUJOCO_TUNED) {
        tune_invweights(w);
    }
    initial_velocities(w);
    w->d->time = 0.0;
    *out = w;
    return SX_OK;
}

void sx_mujoco_world_destroy(sx_mujoco_world *w)
{
    if (w == NULL) {
        return;
    }
    if (active == w) {
        active = NULL;
    }
    if (w->d != NULL) {
        mj_deleteData(w->d);
    }
    if (w->m != NULL) {
        mj_deleteModel(w->m);
    }
    free(w->pole_body);
    free(w->pole_dof);
    free(w->point_site);
    free(w->eq_joint);
    free(w->eq_body1);
    free(w->eq_body2);
    if (w->handlers) {
        sx_mujoco_hooks_release();
    }
    free(w);
}
