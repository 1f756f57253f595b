/* ic.c -- first- and second-order influence coefficients from the unit-frame
 * transformation (paper eqs. 11-25, with docs/model.md's pitch l cos(theta/2)), and what
 * follows from them alone: hinge kinematics (eqs. 22-23), kinetic energy, load work. */
#include "analytic_ic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double dot2(const double a[2], const double b[2])
{
    return a[0] * b[0] + a[1] * b[1];
}

/* A pole vector l u(phi) with phi = s theta, from (cos phi, sin phi):
 * u = [cos phi, sin phi], du/dtheta = s [-sin phi, cos phi], d2u/dtheta2 = -s^2 u. */
static void pole_vector(double length, double s, double phi, double c, double sn, sx_ic_vec *v,
                        sx_ic_angle *angle)
{
    v->r[0] = length * c;
    v->r[1] = length * sn;
    v->J[0] = -length * s * sn;
    v->J[1] = length * s * c;
    v->H[0] = -length * s * s * c;
    v->H[1] = -length * s * s * sn;
    angle->phi = phi;
    angle->G = s;   /* first-order IC of the pole angle (eq. 29: G_theta) */
    angle->H = 0.0; /* phi is linear in theta */
}

sx_ic *sx_ic_create(const sx_case *c, const sx_topology *topo)
{
    sx_ic *ic = calloc(1, sizeof *ic);
    if (ic == NULL) {
        return NULL;
    }
    ic->mech = c;
    ic->topo = topo;
    ic->point = calloc((size_t)topo->point_count, sizeof *ic->point);
    ic->com = calloc((size_t)topo->pole_count, sizeof *ic->com);
    ic->angle = calloc((size_t)topo->pole_count, sizeof *ic->angle);
    if (ic->point == NULL || ic->com == NULL || ic->angle == NULL) {
        sx_ic_destroy(ic);
        return NULL;
    }
    ic->theta = NAN;
    ic->level = SX_IC_NONE;
    return ic;
}

void sx_ic_destroy(sx_ic *ic)
{
    if (ic == NULL) {
        return;
    }
    free(ic->point);
    free(ic->com);
    free(ic->angle);
    free(ic);
}

void sx_ic_unit_point(const sx_ic *ic, int unit, int which, sx_ic_vec *out)
{
    /* Local vector t_r_M (eq. 19) from the two pole vectors: the pivot is the middle of
     * both poles, so j_t1 = 0, k = a/2, i_t1 = k - b/2, j_t2 = k + b/2, i_t2 = a. */
    static const double coef[5][2] = {
        [SX_UNIT_J1] = {0.0, 0.0}, [SX_UNIT_I1] = {0.5, -0.5}, [SX_UNIT_K] = {0.5, 0.0},
        [SX_UNIT_I2] = {1.0, 0.0}, [SX_UNIT_J2] = {0.5, 0.5}};
    const double ca = which >= 0 && which < 5 ? coef[which][0] : 0.0;
    const double cb = which >= 0 && which < 5 ? coef[which][1] : 0.0;
    /* T_ot = (t-1) T_o and its theta-derivatives (eqs. 14, 17, 18); R_ot = I (eq. 11). */
    const double ct = (double)(unit - 1);
    const sx_ic_vec *p = &ic->pitch, *a = &ic->pole_a, *b = &ic->pole_b;
    for (int d = 0; d < 2; d++) {
        out->r[d] = ct * p->r[d] + ca * a->r[d] + cb * b->r[d];
        out->J[d] = ct * p->J[d] + ca * a->J[d] + cb * b->J[d];
        out->H[d] = ct * p->H[d] + ca * a->H[d] + cb * b->H[d];
    }
}

/* The basis from q = (sin theta/2, cos theta/2): pole vectors, T_o and the pole-angle
 * ICs of both families. */
static void basis_from_trig(sx_ic *ic, double half, double sn, double c)
{
    const double l = ic->mech->pole_length;
    pole_vector(l, 0.5, half, c, sn, &ic->pole_a, &ic->angle_a);   /* a-poles at +theta/2 */
    pole_vector(l, -0.5, -half, c, -sn, &ic->pole_b, &ic->angle_b); /* b: cos even, sin odd */
    /* T_o: the pitch is the X projection of an a-pole (eqs. 12-16 corrected). */
    memset(&ic->pitch, 0, sizeof ic->pitch);
    ic->pitch.r[0] = ic->pole_a.r[0];
    ic->pitch.J[0] = ic->pole_a.J[0];
    ic->pitch.H[0] = ic->pole_a.H[0];
}

static void eval_basis(sx_ic *ic, double theta)
{
    ic->theta = theta;
    const double half = 0.5 * theta;
    basis_from_trig(ic, half, sin(half), cos(half));
}

void sx_ic_eval_basis_trig(sx_ic *ic, double sin_half, double cos_half)
{
    const double half = atan2(sin_half, cos_half);
    ic->theta = 2.0 * half;
    basis_from_trig(ic, half, sin_half, cos_half);
    ic->level = SX_IC_BASIS;
}

/* Pole vectors, T_o, centres of mass, pole angles and the loaded points (i_11, i_N2,
 * j_N2): all the equation of motion and the forces need. */
static void eval_bodies(sx_ic *ic, double theta)
{
    const sx_topology *topo = ic->topo;
    const int n = topo->units;
    eval_basis(ic, theta);
    for (int t = 1; t <= n; t++) {
        sx_ic_unit_point(ic, t, SX_UNIT_K, &ic->point[sx_point_pivot(n, t)]);
    }
    sx_ic_unit_point(ic, 1, SX_UNIT_I1, &ic->point[sx_point_top(n, 0)]);
    sx_ic_unit_point(ic, n, SX_UNIT_I2, &ic->point[sx_point_top(n, n)]);
    sx_ic_unit_point(ic, n, SX_UNIT_J2, &ic->point[sx_point_bottom(n, n)]);
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        ic->com[p] = ic->point[pole->middle]; /* centre of mass at the midpoint = pivot */
        ic->angle[p] = pole->family == SX_POLE_A ? ic->angle_a : ic->angle_b;
    }
}

void sx_ic_eval_bodies(sx_ic *ic, double theta)
{
    eval_bodies(ic, theta);
    ic->level = SX_IC_BODIES;
}

void sx_ic_eval(sx_ic *ic, double theta)
{
    const int n = ic->topo->units;
    eval_bodies(ic, theta);
    for (int col = 0; col <= n; col++) {
        /* column 0: left hinges of unit 1; column c: right hinges of unit c. */
        int unit = col == 0 ? 1 : col;
        sx_ic_unit_point(ic, unit, col == 0 ? SX_UNIT_I1 : SX_UNIT_I2, &ic->point[sx_point_top(n, col)]);
        sx_ic_unit_point(ic, unit, col == 0 ? SX_UNIT_J1 : SX_UNIT_J2,
                         &ic->point[sx_point_bottom(n, col)]);
    }
    ic->level = SX_IC_ALL;
}

double sx_kinetic_energy(const sx_ic *ic, double omega)
{
    const sx_case *c = ic->mech;
    const double m = c->pole_mass;
    const double inertia = sx_case_pole_inertia(c);
    double energy = 0.0;
    for (int p = 0; p < ic->topo->pole_count; p++) {
        const double v[2] = {ic->com[p].J[0] * omega, ic->com[p].J[1] * omega};
        const double spin = ic->angle[p].G * omega;
        energy += 0.5 * m * dot2(v, v) + 0.5 * inertia * spin * spin;
    }
    const sx_ic_vec *k0 = &ic->point[sx_point_top(ic->topo->units, 0)];
    const double vk[2] = {k0->J[0] * omega, k0->J[1] * omega};
    return energy + 0.5 * c->slider_mass * dot2(vk, vk);
}

double sx_load_work(const sx_ic *from, const sx_ic *to)
{
    const sx_case *c = to->mech;
    const int n = to->topo->units;
    const int k0 = sx_point_top(n, 0), tip_i = sx_point_top(n, n), tip_j = sx_point_bottom(n, n);
    const double *a0 = from->point[k0].r, *b0 = to->point[k0].r;
    const double *ai = from->point[tip_i].r, *bi = to->point[tip_i].r;
    const double *aj = from->point[tip_j].r, *bj = to->point[tip_j].r;
    const double drive = c->drive_mode == SX_DRIVE_FORCE ? c->slider_force : 0.0;
    /* Constant forces: work = F . displacement. */
    double work = drive * (b0[1] - a0[1]) + c->tip_force_i[0] * (bi[0] - ai[0]) +
                  c->tip_force_i[1] * (bi[1] - ai[1]) + c->tip_force_j[0] * (bj[0] - aj[0]) +
                  c->tip_force_j[1] * (bj[1] - aj[1]);
    if (c->gravity[0] != 0.0 || c->gravity[1] != 0.0) { /* weights on the centres and K0 */
        double lift[2] = {c->slider_mass * (b0[0] - a0[0]), c->slider_mass * (b0[1] - a0[1])};
        for (int p = 0; p < to->topo->pole_count; p++) {
            lift[0] += c->pole_mass * (to->com[p].r[0] - from->com[p].r[0]);
            lift[1] += c->pole_mass * (to->com[p].r[1] - from->com[p].r[1]);
        }
        work += dot2(c->gravity, lift);
    }
    if (c->pivot_stiffness != 0.0) { /* the springs: minus their energy's change */
        for (int p = 0; p < to->topo->pole_count; p++) {
            const sx_pole *pole = &to->topo->poles[p];
            if (pole->family != SX_POLE_A) {
                continue;
            }
            const int q = sx_pole_index(pole->unit, SX_POLE_B); /* rotation of a_t - b_t */
            const double s0 = from->angle[p].phi - from->angle[q].phi - c->pivot_free_angle;
            const double s1 = to->angle[p].phi - to->angle[q].phi - c->pivot_free_angle;
            work -= 0.5 * c->pivot_stiffness * (s1 * s1 - s0 * s0);
        }
    }
    return work;
}

void sx_kinematics_eval(sx_ic *ic, double theta, double omega, double delta, double *hinge_row)
{
    if (ic->theta != theta || ic->level < SX_IC_ALL) {
        sx_ic_eval(ic, theta);
    }
    for (int p = 0; p < ic->topo->point_count; p++) {
        const sx_ic_vec *v = &ic->point[p];
        double *h = hinge_row + (size_t)p * SX_HINGE_FIELDS;
        h[SX_HX] = v->r[0];
        h[SX_HY] = v->r[1];
        h[SX_HVX] = v->J[0] * omega; /* eq. 22 */
        h[SX_HVY] = v->J[1] * omega;
        h[SX_HAX] = v->J[0] * delta + v->H[0] * omega * omega; /* eq. 23 */
        h[SX_HAY] = v->J[1] * delta + v->H[1] * omega * omega;
    }
}
