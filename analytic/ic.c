/* ic.c -- first- and second-order influence coefficients from the unit-frame
 * transformation (paper eqs. 11-25, with docs/model.md's pitch l cos(theta/2)). */
#include "analytic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Which point of a unit, in the unit's own frame (origin at j_t1, eq. 19). */
enum { UNIT_J1 = 0, UNIT_I1 = 1, UNIT_K = 2, UNIT_I2 = 3, UNIT_J2 = 4 };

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

/* Coefficients of a unit point on the basis (T_o, l u_a, l u_b): sx_ic_unit_point is
 * linear in the basis vectors, so evaluating it on unit basis vectors reads them off. */
static void unit_point_coefficients(const sx_ic *ic, int unit, int which, double coef[3])
{
    sx_ic probe = *ic;
    for (int k = 0; k < 3; k++) {
        memset(&probe.pitch, 0, sizeof probe.pitch);
        memset(&probe.pole_a, 0, sizeof probe.pole_a);
        memset(&probe.pole_b, 0, sizeof probe.pole_b);
        sx_ic_vec *basis = k == 0 ? &probe.pitch : k == 1 ? &probe.pole_a : &probe.pole_b;
        basis->r[0] = 1.0;
        sx_ic_vec out;
        sx_ic_unit_point(&probe, unit, which, &out);
        coef[k] = out.r[0];
    }
}

/* Assemble the Gram form of eq. 33 (see sx_ic in analytic.h). */
static void eom_form(sx_ic *ic)
{
    const sx_topology *topo = ic->topo;
    const int n = topo->units;
    const double m = ic->mech->pole_mass;
    memset(ic->mass, 0, sizeof ic->mass);
    ic->poles_a = ic->poles_b = 0;
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        double c[3];
        unit_point_coefficients(ic, pole->unit, UNIT_K, c); /* centre of mass = pivot */
        for (int k = 0; k < 3; k++) {
            for (int l = 0; l < 3; l++) {
                ic->mass[k][l] += m * c[k] * c[l];
            }
        }
        if (pole->family == SX_POLE_A) {
            ic->poles_a++;
        } else {
            ic->poles_b++;
        }
    }
    unit_point_coefficients(ic, 1, UNIT_I1, ic->k0);
    unit_point_coefficients(ic, n, UNIT_I2, ic->tip_i);
    unit_point_coefficients(ic, n, UNIT_J2, ic->tip_j);
    for (int k = 0; k < 3; k++) {
        for (int l = 0; l < 3; l++) {
            ic->mass[k][l] += ic->mech->slider_mass * ic->k0[k] * ic->k0[l];
        }
    }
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
    eom_form(ic);
    sx_eom_trig_form(ic);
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
        [UNIT_J1] = {0.0, 0.0}, [UNIT_I1] = {0.5, -0.5}, [UNIT_K] = {0.5, 0.0},
        [UNIT_I2] = {1.0, 0.0}, [UNIT_J2] = {0.5, 0.5}};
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
        sx_ic_unit_point(ic, t, UNIT_K, &ic->point[sx_point_pivot(n, t)]);
    }
    sx_ic_unit_point(ic, 1, UNIT_I1, &ic->point[sx_point_top(n, 0)]);
    sx_ic_unit_point(ic, n, UNIT_I2, &ic->point[sx_point_top(n, n)]);
    sx_ic_unit_point(ic, n, UNIT_J2, &ic->point[sx_point_bottom(n, n)]);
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
        sx_ic_unit_point(ic, unit, col == 0 ? UNIT_I1 : UNIT_I2, &ic->point[sx_point_top(n, col)]);
        sx_ic_unit_point(ic, unit, col == 0 ? UNIT_J1 : UNIT_J2,
                         &ic->point[sx_point_bottom(n, col)]);
    }
    ic->level = SX_IC_ALL;
}
