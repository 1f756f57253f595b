/* test_eom.c -- the virtual-work equation of motion against independent sums:
 * the generalized inertia M against a brute-force kinetic-energy sum over the bodies
 * (velocities by finite differences of docs/model.md's closed-form positions), C against
 * dM/dtheta / 2, and Q against the derivative of the loads' work (slider force, tip
 * loads, gravity on the pole centres and K0, the pivot springs' energy over the closed
 * forms' pole angles) and the dampers' term against -c_p sum (d(phi_a - phi_b)/dtheta)^2. */
#include "analytic_ic.h"
#include "sx_test.h"

/* Central differences of the closed forms at h = 1e-5: relative error ~1e-10. */
#define FD_STEP 1e-5
#define INERTIA_TOL 1e-8  /* relative, M vs brute-force 2T/omega^2 */
#define VELOCITY_TOL 1e-6 /* relative to max(|C|, M): second-level FD of M */
#define FORCE_TOL 1e-10   /* relative to |F| l: Q vs dW/dtheta (measured 9.1e-12) */
#define GRAM_TOL 1e-13    /* the same sums in another order: round-off only */

static void reference_com_velocity(const sx_case *c, const sx_topology *topo, double theta,
                                   int point, double v[2])
{
    double rp[2], rm[2];
    sx_reference_point(c, topo, theta + FD_STEP, point, rp);
    sx_reference_point(c, topo, theta - FD_STEP, point, rm);
    v[0] = (rp[0] - rm[0]) / (2 * FD_STEP);
    v[1] = (rp[1] - rm[1]) / (2 * FD_STEP);
}

/* 2 T / omega^2 with omega = 1, from the bodies one by one. */
static double brute_force_inertia(const sx_case *c, const sx_topology *topo, double theta)
{
    double two_t = 0.0;
    const double inertia = sx_case_pole_inertia(c);
    for (int p = 0; p < topo->pole_count; p++) {
        const sx_pole *pole = &topo->poles[p];
        double v[2];
        reference_com_velocity(c, topo, theta, pole->middle, v);
        double spin = (sx_reference_pole_angle(pole, theta + FD_STEP) -
                       sx_reference_pole_angle(pole, theta - FD_STEP)) / (2 * FD_STEP);
        two_t += c->pole_mass * (v[0] * v[0] + v[1] * v[1]) + inertia * spin * spin;
    }
    double vk[2];
    reference_com_velocity(c, topo, theta, sx_point_top(topo->units, 0), vk);
    return two_t + c->slider_mass * (vk[0] * vk[0] + vk[1] * vk[1]);
}

static double load_potential_work(const sx_case *c, const sx_topology *topo, double theta)
{
    double k0[2], ti[2], tj[2];
    sx_reference_point(c, topo, theta, sx_point_top(topo->units, 0), k0);
    sx_reference_point(c, topo, theta, sx_point_top(topo->units, topo->units), ti);
    sx_reference_point(c, topo, theta, sx_point_bottom(topo->units, topo->units), tj);
    double w = c->slider_force * k0[1] + c->tip_force_i[0] * ti[0] + c->tip_force_i[1] * ti[1] +
               c->tip_force_j[0] * tj[0] + c->tip_force_j[1] * tj[1] +
               c->slider_mass * (c->gravity[0] * k0[0] + c->gravity[1] * k0[1]);
    for (int t = 1; t <= topo->units; t++) {
        const sx_pole *a = &topo->poles[sx_pole_index(t, SX_POLE_A)];
        const sx_pole *b = &topo->poles[sx_pole_index(t, SX_POLE_B)];
        double k[2];
        sx_reference_point(c, topo, theta, a->middle, k); /* both centres at k_t */
        w += 2.0 * c->pole_mass * (c->gravity[0] * k[0] + c->gravity[1] * k[1]);
        const double rel = sx_reference_pole_angle(a, theta) - sx_reference_pole_angle(b, theta);
        w -= 0.5 * c->pivot_stiffness * (rel - c->pivot_free_angle) * (rel - c->pivot_free_angle);
    }
    return w;
}

/* sum over the pivots of (d(phi_a - phi_b)/dtheta)^2 from the closed forms. */
static double relative_rotation_square(const sx_topology *topo, double theta)
{
    double sum = 0.0;
    for (int t = 1; t <= topo->units; t++) {
        const sx_pole *a = &topo->poles[sx_pole_index(t, SX_POLE_A)];
        const sx_pole *b = &topo->poles[sx_pole_index(t, SX_POLE_B)];
        const double g = (sx_reference_pole_angle(a, theta + FD_STEP) -
                          sx_reference_pole_angle(b, theta + FD_STEP) -
                          sx_reference_pole_angle(a, theta - FD_STEP) +
                          sx_reference_pole_angle(b, theta - FD_STEP)) /
                         (2 * FD_STEP);
        sum += g * g;
    }
    return sum;
}

static void check(int units, double slider_mass)
{
    sx_case c;
    sx_case_default(&c);
    c.units = units;
    c.pole_length = 0.5;
    c.pole_radius = 0.02;
    c.pole_mass = 1.3;
    c.slider_mass = slider_mass;
    c.slider_force = -40.0;
    c.tip_force_i[0] = 3.0;
    c.tip_force_i[1] = -1.0;
    c.tip_force_j[0] = 0.5;
    c.tip_force_j[1] = 2.0;
    c.gravity[0] = 0.7;
    c.gravity[1] = -9.81;
    c.pivot_stiffness = 3.2;
    c.pivot_free_angle = 1.1;
    c.pivot_damping = 0.9;
    const double load_scale = (40.0 + 9.84 * (2.6 * units + slider_mass)) * c.pole_length * units +
                              3.2 * units * 3.2;
    sx_topology *topo = sx_topology_create(units);
    sx_ic *ic = sx_ic_create(&c, topo);
    sx_eom eom;
    sx_eom_init(&eom, ic);
    sx_analytic_eval *ev = sx_analytic_eval_create(&c, topo);
    for (int k = 1; k < 40; k++) {
        const double theta = 3.14159265358979323846 * k / 40.0;
        sx_eom_terms terms, tp, tm;
        sx_ic_eval(ic, theta + FD_STEP);
        sx_eom_terms_eval(ic, 0.0, 0.0, &tp);
        sx_ic_eval(ic, theta - FD_STEP);
        sx_eom_terms_eval(ic, 0.0, 0.0, &tm);
        sx_ic_eval(ic, theta);
        sx_eom_terms_eval(ic, 0.0, 0.0, &terms);
        sx_test_rel(terms.inertia, brute_force_inertia(&c, topo, theta), INERTIA_TOL,
                    "N=%d mK0=%g theta=%g M vs kinetic-energy sum", units, slider_mass, theta);
        double dm = (tp.inertia - tm.inertia) / (2 * FD_STEP);
        sx_test_abs(terms.velocity, 0.5 * dm, VELOCITY_TOL * terms.inertia,
                    "N=%d theta=%g C vs dM/dtheta/2", units, theta);
        double dw = (load_potential_work(&c, topo, theta + FD_STEP) -
                     load_potential_work(&c, topo, theta - FD_STEP)) / (2 * FD_STEP);
        sx_test_abs(terms.force, dw, FORCE_TOL * load_scale,
                    "N=%d theta=%g Q vs dW/dtheta", units, theta);
        /* the Gram form (the solver's right-hand side) is the same sum regrouped */
        sx_eom_terms gram;
        sx_eom_terms_eval_gram(&eom, ic, 0.0, 0.0, &gram);
        sx_test_rel(gram.inertia, terms.inertia, GRAM_TOL, "N=%d theta=%g Gram M", units, theta);
        sx_test_abs(gram.velocity, terms.velocity, GRAM_TOL * terms.inertia,
                    "N=%d theta=%g Gram C", units, theta);
        sx_test_abs(gram.force, terms.force, GRAM_TOL * load_scale,
                    "N=%d theta=%g Gram Q", units, theta);
        /* the trig form read off the Gram form (the solver's right-hand side) */
        sx_eom_terms trig;
        sx_eom_terms_at(&eom, 0.0, theta, 0.0, &trig);
        sx_test_rel(trig.inertia, terms.inertia, GRAM_TOL, "N=%d theta=%g trig M", units, theta);
        sx_test_abs(trig.velocity, terms.velocity, GRAM_TOL * terms.inertia,
                    "N=%d theta=%g trig C", units, theta);
        sx_test_abs(trig.force, terms.force, GRAM_TOL * load_scale,
                    "N=%d theta=%g trig Q", units, theta);
        for (int w = 0; w < 3; w++) {
            const double omega = 2.9 * (w - 1);
            sx_eom_terms moving;
            sx_eom_terms_eval(ic, 0.0, omega, &moving);
            sx_test_abs(moving.force - terms.force,
                        -c.pivot_damping * omega * relative_rotation_square(topo, theta),
                        FORCE_TOL * load_scale, "N=%d theta=%g omega=%g damper Q", units,
                        theta, omega);
            const double body = (moving.force - terms.velocity * omega * omega) / terms.inertia;
            const double scale = (fabs(terms.force) + fabs(terms.velocity) * omega * omega +
                                  load_scale) / terms.inertia;
            sx_test_abs(sx_eom_delta(&eom, SX_EOM_IC, 0.0, theta, omega), body, GRAM_TOL * scale,
                        "N=%d theta=%g omega=%g delta vs body sum", units, theta, omega);
        }
        /* the public evaluator's terms: the IC method's against the kinetic-energy sum;
         * the printed forms' must give back their own delta at another omega (eq. 35
         * is linear in omega^2) */
        sx_eom_terms pub;
        sx_analytic_terms(ev, SX_EOM_IC, theta, &pub);
        sx_test_rel(pub.inertia, brute_force_inertia(&c, topo, theta), INERTIA_TOL,
                    "N=%d theta=%g public M", units, theta);
        sx_test_abs(pub.force, dw, FORCE_TOL * load_scale,
                    "N=%d theta=%g public Q vs dW/dtheta", units, theta);
        for (int m = SX_EOM_PAPER_LONG; m <= SX_EOM_PAPER_SHORT; m++) {
            sx_analytic_terms(ev, (sx_eom_method)m, theta, &pub);
            const double d2 = sx_analytic_delta(ev, (sx_eom_method)m, theta, 2.0);
            sx_test_rel((pub.force - 4.0 * pub.velocity) / pub.inertia, d2, 1e-12,
                        "N=%d theta=%g %s: terms reproduce delta(omega = 2)", units, theta,
                        sx_eom_method_name((sx_eom_method)m));
        }
        /* kinetic energy = M omega^2 / 2 */
        sx_test_rel(sx_kinetic_energy(ic, 1.7), 0.5 * terms.inertia * 1.7 * 1.7, 1e-13,
                    "N=%d theta=%g kinetic energy", units, theta);
    }
    sx_analytic_eval_destroy(ev);
    sx_ic_destroy(ic);
    sx_topology_destroy(topo);
}

int main(void)
{
    for (int units = 1; units <= 8; units++) {
        check(units, 0.0);
        check(units, 0.7);
    }
    check(37, 0.3); /* and a long chain */
    return sx_test_summary("test_eom");
}
