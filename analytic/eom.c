/* eom.c -- the equation of motion by virtual work (paper eq. 33), built from the
 * influence coefficients (Gram and trig forms, once per case), and the paper's printed
 * eq. 35 for the audit. Uses ic.c; ic.c does not use it. */
#include "analytic_ic.h"

#include <math.h>
#include <string.h>

static const char *const method_names[] = {"ic", "paper-long", "paper-short"};

const char *sx_eom_method_name(sx_eom_method m)
{
    return (unsigned)m < 3 ? method_names[m] : "unknown";
}

int sx_eom_method_parse(const char *text, sx_eom_method *out)
{
    for (int i = 0; i < 3; i++) {
        if (strcmp(text, method_names[i]) == 0) {
            *out = (sx_eom_method)i;
            return 1;
        }
    }
    return 0;
}

static double dot2(const double a[2], const double b[2])
{
    return a[0] * b[0] + a[1] * b[1];
}

double sx_eom_drive(const sx_case *c, double t)
{
    return c->drive_mode == SX_DRIVE_MOTION ? 0.0 : sx_drive_force(c, t);
}

double sx_eom_pivot_torque(const sx_case *c, double theta, double omega)
{
    return -c->pivot_stiffness * (theta - c->pivot_free_angle) - c->pivot_damping * omega;
}

void sx_eom_terms_eval(const sx_ic *ic, double t, double omega, sx_eom_terms *terms)
{
    const sx_case *c = ic->mech;
    const sx_topology *topo = ic->topo;
    const double m = c->pole_mass;
    const double inertia = sx_case_pole_inertia(c);
    const double tau = sx_eom_pivot_torque(c, ic->theta, omega);
    double mass_term = 0.0, velocity_term = 0.0, load = 0.0;
    /* Virtual work of the inertia forces -m a_c and torques -I alpha (eqs. 26-30) with
     * a_c = J_c delta + H_c omega^2 and alpha = G delta + H_phi omega^2 (eq. 23); of
     * gravity on each centre (m g . J_c) and of the pivot torques: +tau on a_t, -tau on
     * b_t, through the pole-angle ICs (tau (G_a - G_b) per pivot). */
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_ic_vec *com = &ic->com[p];
        const sx_ic_angle *ang = &ic->angle[p];
        mass_term += m * dot2(com->J, com->J) + inertia * ang->G * ang->G;
        velocity_term += m * dot2(com->J, com->H) + inertia * ang->G * ang->H;
        load += m * dot2(c->gravity, com->J) +
                (topo->poles[p].family == SX_POLE_A ? tau : -tau) * ang->G;
    }
    /* The slide block K0 moves with i_11. */
    const sx_ic_vec *k0 = &ic->point[sx_point_top(topo->units, 0)];
    mass_term += c->slider_mass * dot2(k0->J, k0->J);
    velocity_term += c->slider_mass * dot2(k0->J, k0->H);
    load += c->slider_mass * dot2(c->gravity, k0->J);
    /* Virtual work of the loads (eqs. 31-32, with the IC of i_11 in place of eq. 31). */
    const sx_ic_vec *tip_i = &ic->point[sx_point_top(topo->units, topo->units)];
    const sx_ic_vec *tip_j = &ic->point[sx_point_bottom(topo->units, topo->units)];
    terms->inertia = mass_term;
    terms->velocity = velocity_term;
    terms->drive_lever = k0->J[1];
    terms->force = sx_eom_drive(c, t) * k0->J[1] + dot2(c->tip_force_i, tip_i->J) +
                   dot2(c->tip_force_j, tip_j->J) + load;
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

/* Assemble the Gram form of eq. 33 (see sx_eom in analytic_ic.h). */
static void gram_form(sx_eom *e, const sx_ic *ic)
{
    const sx_topology *topo = ic->topo;
    const int n = topo->units;
    const double m = ic->mech->pole_mass;
    memset(e, 0, sizeof *e);
    e->mech = ic->mech;
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        double c[3];
        unit_point_coefficients(ic, pole->unit, SX_UNIT_K, c); /* centre of mass = pivot */
        for (int k = 0; k < 3; k++) {
            e->weight[k] += m * c[k];
            for (int l = 0; l < 3; l++) {
                e->mass[k][l] += m * c[k] * c[l];
            }
        }
        if (pole->family == SX_POLE_A) {
            e->poles_a++;
        } else {
            e->poles_b++;
        }
    }
    unit_point_coefficients(ic, 1, SX_UNIT_I1, e->k0);
    unit_point_coefficients(ic, n, SX_UNIT_I2, e->tip_i);
    unit_point_coefficients(ic, n, SX_UNIT_J2, e->tip_j);
    for (int k = 0; k < 3; k++) {
        e->weight[k] += ic->mech->slider_mass * e->k0[k];
        for (int l = 0; l < 3; l++) {
            e->mass[k][l] += ic->mech->slider_mass * e->k0[k] * e->k0[l];
        }
    }
    e->pivots = n;
}

/* The slider force that the Gram and trig forms hold (force mode), and the one added at
 * each t (table mode; motion mode: none). */
static double constant_drive(const sx_case *c)
{
    return c->drive_mode == SX_DRIVE_FORCE ? c->slider_force : 0.0;
}

static double varying_drive(const sx_case *c, double t)
{
    return c->drive_mode == SX_DRIVE_TABLE ? sx_drive_force(c, t) : 0.0;
}

/* The Gram sums without the poles' spin and the pivot torques: M, C, the drive's lever
 * J_i11,y and Q of the point loads, gravity and a constant drive. */
static void gram_sums(const sx_eom *e, const sx_ic *ic, sx_eom_terms *terms)
{
    const sx_case *c = e->mech;
    const sx_ic_vec *basis[3] = {&ic->pitch, &ic->pole_a, &ic->pole_b};
    double mass = 0.0, velocity = 0.0, force = 0.0, lever = 0.0;
    for (int k = 0; k < 3; k++) {
        /* w = sum_l mass[k][l] J_l, v = sum_l mass[k][l] H_l: M += J_k.w, C += J_k.v */
        double w[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
        for (int l = 0; l < 3; l++) {
            const double m = e->mass[k][l];
            w[0] += m * basis[l]->J[0];
            w[1] += m * basis[l]->J[1];
            v[0] += m * basis[l]->H[0];
            v[1] += m * basis[l]->H[1];
        }
        const double *jk = basis[k]->J;
        mass += dot2(jk, w);
        velocity += dot2(jk, v);
        /* the load each basis IC carries: F on i_11 (Y, a constant F only), P_i on i_N2,
         * P_j on j_N2, the weights */
        const double g[2] = {e->tip_i[k] * c->tip_force_i[0] + e->tip_j[k] * c->tip_force_j[0] +
                                 e->weight[k] * c->gravity[0],
                             e->k0[k] * constant_drive(c) + e->tip_i[k] * c->tip_force_i[1] +
                                 e->tip_j[k] * c->tip_force_j[1] + e->weight[k] * c->gravity[1]};
        force += dot2(jk, g);
        lever += e->k0[k] * jk[1]; /* F on i_11 along Y */
    }
    terms->inertia = mass;
    terms->velocity = velocity;
    terms->force = force;
    terms->drive_lever = lever;
}

/* The poles' spin: I phi'^2 and I phi' phi'' summed over both families. */
static void spin_terms(const sx_eom *e, const sx_ic *ic, double *inertia_out,
                       double *velocity_out)
{
    const double inertia = sx_case_pole_inertia(e->mech);
    const sx_ic_angle *ga = &ic->angle_a, *gb = &ic->angle_b;
    *inertia_out = inertia * (e->poles_a * ga->G * ga->G + e->poles_b * gb->G * gb->G);
    *velocity_out = inertia * (e->poles_a * ga->G * ga->H + e->poles_b * gb->G * gb->H);
}

/* The pivots' lever: the IC of the relative rotation phi_a - phi_b, per pivot. */
static double pivot_lever(const sx_eom *e, const sx_ic *ic)
{
    return e->pivots * (ic->angle_a.G - ic->angle_b.G);
}

void sx_eom_terms_eval_gram(const sx_eom *e, const sx_ic *ic, double t, double omega,
                            sx_eom_terms *terms)
{
    double spin_m, spin_c;
    gram_sums(e, ic, terms);
    spin_terms(e, ic, &spin_m, &spin_c);
    terms->inertia += spin_m;
    terms->velocity += spin_c;
    terms->force += varying_drive(e->mech, t) * terms->drive_lever +
                    pivot_lever(e, ic) * sx_eom_pivot_torque(e->mech, ic->theta, omega);
}

void sx_eom_init(sx_eom *e, const sx_ic *ic)
{
    gram_form(e, ic);
    /* M and C are quadratic forms in q, Q is linear: read them off at e0, e1, e0 + e1 */
    sx_ic probe = *ic;
    sx_eom_terms t10, t01, t11;
    sx_ic_eval_basis_trig(&probe, 1.0, 0.0);
    gram_sums(e, &probe, &t10);
    sx_ic_eval_basis_trig(&probe, 0.0, 1.0);
    gram_sums(e, &probe, &t01);
    sx_ic_eval_basis_trig(&probe, 1.0, 1.0);
    gram_sums(e, &probe, &t11);
    e->trig_inertia[0] = t10.inertia;
    e->trig_inertia[1] = t11.inertia - t10.inertia - t01.inertia;
    e->trig_inertia[2] = t01.inertia;
    e->trig_velocity[0] = t10.velocity;
    e->trig_velocity[1] = t11.velocity - t10.velocity - t01.velocity;
    e->trig_velocity[2] = t01.velocity;
    e->trig_force[0] = t10.force;
    e->trig_force[1] = t01.force;
    e->trig_lever[0] = t10.drive_lever;
    e->trig_lever[1] = t01.drive_lever;
    /* the pole-angle ICs do not depend on theta (phi = +-theta/2) */
    spin_terms(e, &probe, &e->spin_inertia, &e->spin_velocity);
    e->pivot_lever = pivot_lever(e, &probe);
}

void sx_eom_terms_at(const sx_eom *e, double t, double theta, double omega,
                     sx_eom_terms *terms)
{
    const double s = sin(0.5 * theta), c = cos(0.5 * theta);
    const double ss = s * s, sc = s * c, cc = c * c;
    terms->inertia = e->spin_inertia + e->trig_inertia[0] * ss + e->trig_inertia[1] * sc +
                     e->trig_inertia[2] * cc;
    terms->velocity = e->spin_velocity + e->trig_velocity[0] * ss +
                      e->trig_velocity[1] * sc + e->trig_velocity[2] * cc;
    terms->drive_lever = e->trig_lever[0] * s + e->trig_lever[1] * c;
    /* Q(theta, omega, t): gravity and tips (linear in q), the drive, the pivot torques */
    terms->force = e->trig_force[0] * s + e->trig_force[1] * c +
                   varying_drive(e->mech, t) * terms->drive_lever +
                   e->pivot_lever * sx_eom_pivot_torque(e->mech, theta, omega);
}

/* Eq. 35 as printed. Long form:
 *   delta = (24 F l cos(theta/2) - N(N+1)(N-1) m omega^2 l^2 sin(theta))
 *         / (3NJ + 3mNl^2 + 4N(N+1)(N-1) m l^2 sin^2(theta/2))
 * Short form, with A = N(N+1)(N-1) and B = 3NJ as printed:
 *   delta = (24 F l cos(theta/2) - A omega^2 sin(theta)) / (B + 4A sin^2(theta/2))
 * J is the pole's moment of inertia about its centre. Tip loads and m_K0 do not
 * appear in the paper and are ignored here, as printed. */
static double paper_delta(const sx_case *c, int short_form, double theta, double omega)
{
    const double n = c->units;
    const double m = c->pole_mass;
    const double l = c->pole_length;
    const double j = sx_case_pole_inertia(c);
    const double a = n * (n + 1.0) * (n - 1.0);
    const double s2 = sin(0.5 * theta);
    const double drive = 24.0 * c->slider_force * l * cos(0.5 * theta);
    if (short_form) {
        const double b = 3.0 * n * j;
        return (drive - a * omega * omega * sin(theta)) / (b + 4.0 * a * s2 * s2);
    }
    return (drive - a * m * omega * omega * l * l * sin(theta)) /
           (3.0 * n * j + 3.0 * m * n * l * l + 4.0 * a * m * l * l * s2 * s2);
}

double sx_eom_delta(const sx_eom *e, sx_eom_method method, double t, double theta,
                    double omega)
{
    if (method == SX_EOM_PAPER_LONG || method == SX_EOM_PAPER_SHORT) {
        return paper_delta(e->mech, method == SX_EOM_PAPER_SHORT, theta, omega);
    }
    sx_eom_terms terms;
    sx_eom_terms_at(e, t, theta, omega, &terms);
    /* Eq. 33: M delta + C omega^2 = Q. */
    return (terms.force - terms.velocity * omega * omega) / terms.inertia;
}

double sx_eom_inverse_drive(const sx_eom *e, double t, double theta, double omega,
                            double delta)
{
    sx_eom_terms terms;
    sx_eom_terms_at(e, t, theta, omega, &terms); /* motion mode: Q without the drive */
    const double rest = terms.force - sx_eom_drive(e->mech, t) * terms.drive_lever;
    return (terms.inertia * delta + terms.velocity * omega * omega - rest) / terms.drive_lever;
}
