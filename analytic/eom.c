/* eom.c -- the equation of motion by virtual work (paper eq. 33), assembled from the
 * influence coefficients, and the paper's printed eq. 35 for the audit. */
#include "analytic.h"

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

void sx_eom_terms_eval(const sx_ic *ic, sx_eom_terms *terms)
{
    const sx_case *c = ic->mech;
    const sx_topology *topo = ic->topo;
    const double m = c->pole_mass;
    const double inertia = sx_case_pole_inertia(c);
    double mass_term = 0.0, velocity_term = 0.0;
    /* Virtual work of the inertia forces -m a_c and torques -I alpha (eqs. 26-30) with
     * a_c = J_c delta + H_c omega^2 and alpha = G delta + H_phi omega^2 (eq. 23). */
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_ic_vec *com = &ic->com[p];
        const sx_ic_angle *ang = &ic->angle[p];
        mass_term += m * dot2(com->J, com->J) + inertia * ang->G * ang->G;
        velocity_term += m * dot2(com->J, com->H) + inertia * ang->G * ang->H;
    }
    /* The slide block K0 moves with i_11. */
    const sx_ic_vec *k0 = &ic->point[sx_point_top(topo->units, 0)];
    mass_term += c->slider_mass * dot2(k0->J, k0->J);
    velocity_term += c->slider_mass * dot2(k0->J, k0->H);
    /* Virtual work of the loads (eqs. 31-32, with the IC of i_11 in place of eq. 31). */
    const sx_ic_vec *tip_i = &ic->point[sx_point_top(topo->units, topo->units)];
    const sx_ic_vec *tip_j = &ic->point[sx_point_bottom(topo->units, topo->units)];
    terms->inertia = mass_term;
    terms->velocity = velocity_term;
    terms->force = c->slider_force * k0->J[1] + dot2(c->tip_force_i, tip_i->J) +
                   dot2(c->tip_force_j, tip_j->J);
}

/* The Gram sums without the poles' spin: M, C and Q of the point masses. */
static void gram_sums(const sx_ic *ic, sx_eom_terms *terms)
{
    const sx_case *c = ic->mech;
    const sx_ic_vec *basis[3] = {&ic->pitch, &ic->pole_a, &ic->pole_b};
    double mass = 0.0, velocity = 0.0, force = 0.0;
    for (int k = 0; k < 3; k++) {
        /* w = sum_l mass[k][l] J_l, v = sum_l mass[k][l] H_l: M += J_k.w, C += J_k.v */
        double w[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
        for (int l = 0; l < 3; l++) {
            const double m = ic->mass[k][l];
            w[0] += m * basis[l]->J[0];
            w[1] += m * basis[l]->J[1];
            v[0] += m * basis[l]->H[0];
            v[1] += m * basis[l]->H[1];
        }
        const double *jk = basis[k]->J;
        mass += dot2(jk, w);
        velocity += dot2(jk, v);
        /* the load each basis IC carries: F on i_11 (Y), P_i on i_N2, P_j on j_N2 */
        const double g[2] = {ic->tip_i[k] * c->tip_force_i[0] + ic->tip_j[k] * c->tip_force_j[0],
                             ic->k0[k] * c->slider_force + ic->tip_i[k] * c->tip_force_i[1] +
                                 ic->tip_j[k] * c->tip_force_j[1]};
        force += dot2(jk, g);
    }
    terms->inertia = mass;
    terms->velocity = velocity;
    terms->force = force;
}

/* The poles' spin: I phi'^2 and I phi' phi'' summed over both families. */
static void spin_terms(const sx_ic *ic, double *inertia_out, double *velocity_out)
{
    const double inertia = sx_case_pole_inertia(ic->mech);
    const sx_ic_angle *ga = &ic->angle_a, *gb = &ic->angle_b;
    *inertia_out = inertia * (ic->poles_a * ga->G * ga->G + ic->poles_b * gb->G * gb->G);
    *velocity_out = inertia * (ic->poles_a * ga->G * ga->H + ic->poles_b * gb->G * gb->H);
}

void sx_eom_terms_eval_gram(const sx_ic *ic, sx_eom_terms *terms)
{
    double spin_m, spin_c;
    gram_sums(ic, terms);
    spin_terms(ic, &spin_m, &spin_c);
    terms->inertia += spin_m;
    terms->velocity += spin_c;
}

void sx_eom_trig_form(sx_ic *ic)
{
    /* M and C are quadratic forms in q, Q is linear: read them off at e0, e1, e0 + e1 */
    sx_ic probe = *ic;
    sx_eom_terms t10, t01, t11;
    sx_ic_eval_basis_trig(&probe, 1.0, 0.0);
    gram_sums(&probe, &t10);
    sx_ic_eval_basis_trig(&probe, 0.0, 1.0);
    gram_sums(&probe, &t01);
    sx_ic_eval_basis_trig(&probe, 1.0, 1.0);
    gram_sums(&probe, &t11);
    ic->trig_inertia[0] = t10.inertia;
    ic->trig_inertia[1] = t11.inertia - t10.inertia - t01.inertia;
    ic->trig_inertia[2] = t01.inertia;
    ic->trig_velocity[0] = t10.velocity;
    ic->trig_velocity[1] = t11.velocity - t10.velocity - t01.velocity;
    ic->trig_velocity[2] = t01.velocity;
    ic->trig_force[0] = t10.force;
    ic->trig_force[1] = t01.force;
    /* the pole-angle ICs do not depend on theta (phi = +-theta/2) */
    spin_terms(&probe, &ic->spin_inertia, &ic->spin_velocity);
}

void sx_eom_terms_at(const sx_ic *ic, double theta, sx_eom_terms *terms)
{
    const double s = sin(0.5 * theta), c = cos(0.5 * theta);
    const double ss = s * s, sc = s * c, cc = c * c;
    terms->inertia = ic->spin_inertia + ic->trig_inertia[0] * ss + ic->trig_inertia[1] * sc +
                     ic->trig_inertia[2] * cc;
    terms->velocity = ic->spin_velocity + ic->trig_velocity[0] * ss +
                      ic->trig_velocity[1] * sc + ic->trig_velocity[2] * cc;
    terms->force = ic->trig_force[0] * s + ic->trig_force[1] * c;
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

double sx_eom_delta(const sx_ic *ic, sx_eom_method method, double theta, double omega)
{
    if (method == SX_EOM_PAPER_LONG || method == SX_EOM_PAPER_SHORT) {
        return paper_delta(ic->mech, method == SX_EOM_PAPER_SHORT, theta, omega);
    }
    sx_eom_terms terms;
    sx_eom_terms_at(ic, theta, &terms);
    /* Eq. 33: M delta + C omega^2 = Q. */
    return (terms.force - terms.velocity * omega * omega) / terms.inertia;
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
    /* Constant forces: work = F . displacement. */
    return c->slider_force * (b0[1] - a0[1]) + c->tip_force_i[0] * (bi[0] - ai[0]) +
           c->tip_force_i[1] * (bi[1] - ai[1]) + c->tip_force_j[0] * (bj[0] - aj[0]) +
           c->tip_force_j[1] * (bj[1] - aj[1]);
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
