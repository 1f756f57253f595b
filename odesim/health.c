/* health.c -- the step rule shared by `ode` and compare, the verdict on a finished run's
 * health figures, the peak-force error estimate and the step it suggests (odesim.h: the
 * limits and why; odesim/README.md "Peak-force error"). */
#include "odesim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

sx_odesim_health sx_odesim_health_check(const sx_case *c, const sx_odesim_options *opt,
                                        const sx_odesim_stats *s, char *msg, size_t msglen)
{
    const double sep = s->run.max_separation / c->pole_length;
    const double energy = s->run.energy_residual;
    if (msglen > 0) {
        msg[0] = '\0';
    }
    if (sep <= SX_ODESIM_SEPARATION_WARN && energy <= SX_ODESIM_ENERGY_WARN) {
        return SX_ODESIM_HEALTH_OK;
    }
    const int hopeless = !(sep <= SX_ODESIM_SEPARATION_LIMIT) ||
                         !(energy <= SX_ODESIM_ENERGY_LIMIT);
    const double sep_level = hopeless ? SX_ODESIM_SEPARATION_LIMIT : SX_ODESIM_SEPARATION_WARN;
    const double energy_level = hopeless ? SX_ODESIM_ENERGY_LIMIT : SX_ODESIM_ENERGY_WARN;
    snprintf(msg, msglen,
             "dt %g s is too coarse for this case: joint separation %.3g m (%.2g of the pole "
             "length; %s %g), energy residual %.3g (%s %g)",
             opt->dt, s->run.max_separation, sep, hopeless ? "limit" : "warn above", sep_level,
             energy, hopeless ? "limit" : "warn above", energy_level);
    return hopeless ? SX_ODESIM_HEALTH_HOPELESS : SX_ODESIM_HEALTH_WARN;
}

/* The peak force read on the quadratic through the three steps around it instead of the
 * line through two (the stop row's linear reading dominates the error: odesim/README.md). */
static double quadratic_peak(const sx_odesim_stats *s)
{
    return s->run.peak_force - s->peak_force_interp;
}

/* The smallest step >= 2 dt that the step rule takes. */
static double coarser_step(const sx_case *c, double dt)
{
    const double h = c->sample_interval, want = 2.0 * dt * (1.0 - 1e-12);
    return want <= h ? h / floor(h / want) : ceil(want / h) * h;
}

/* Run the case at step dt (progress off): its stats and health verdict. */
static sx_status run_at(const sx_case *c, const sx_topology *topo, const sx_odesim_options *opt,
                        double dt, sx_odesim_stats *s, sx_odesim_health *health, char *err,
                        size_t errlen)
{
    sx_odesim_options o = *opt;
    o.dt = dt;
    o.progress = NULL;
    sx_status st = sx_odesim_dt_check(c, dt, err, errlen);
    sx_result *r = st == SX_OK ? sx_result_create(topo) : NULL;
    if (st == SX_OK && r == NULL) {
        snprintf(err, errlen, "ode: out of memory");
        st = SX_ERR_NOMEM;
    }
    if (st == SX_OK) {
        st = sx_odesim_run(c, topo, &o, r, s, err, errlen);
    }
    sx_result_destroy(r);
    if (st == SX_OK) {
        char msg[8];
        *health = sx_odesim_health_check(c, &o, s, msg, 0);
    }
    return st;
}

/* The estimate from the runs at dt (fine) and dt2 = r dt (coarse), both read
 * quadratically: Richardson for order 2, P_ex = Q + (Q - Q2) / (r^2 - 1). */
static void estimate_from(double dt, const sx_odesim_stats *fine, double dt2,
                          const sx_odesim_stats *coarse, sx_odesim_force_error *fe)
{
    const double r = dt2 / dt, q = quadratic_peak(fine), q2 = quadratic_peak(coarse);
    fe->estimated = 1;
    fe->dt = dt;
    fe->coarse_dt = dt2;
    fe->peak_force = fine->run.peak_force;
    fe->coarse_peak_force = coarse->run.peak_force;
    fe->peak_extrapolated = q + (q - q2) / (r * r - 1.0);
    fe->error = fine->run.peak_force - fe->peak_extrapolated;
    const double scale = fmax(fabs(fe->peak_extrapolated), fine->run.peak_force);
    fe->rel_error = scale > 0.0 ? fabs(fe->error) / scale : 0.0;
}

sx_status sx_odesim_force_error_estimate(const sx_case *c, const sx_topology *topo,
                                         const sx_odesim_options *opt, const sx_odesim_stats *s,
                                         sx_odesim_force_error *fe, char *err, size_t errlen)
{
    memset(fe, 0, sizeof *fe);
    fe->dt = opt->dt;
    fe->coarse_dt = coarser_step(c, opt->dt);
    sx_odesim_stats coarse;
    sx_odesim_health health;
    char why[SX_ERRLEN];
    sx_status st = run_at(c, topo, opt, fe->coarse_dt, &coarse, &health, why, sizeof why);
    if (st == SX_ERR_INTERRUPTED || st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "%s", why);
        return st;
    }
    if (st != SX_OK) { /* a step too coarse to run says enough about this one */
        snprintf(fe->note, sizeof fe->note, "not estimated: the run at dt %g s failed: %.180s",
                 fe->coarse_dt, why);
        return SX_OK;
    }
    estimate_from(opt->dt, s, fe->coarse_dt, &coarse, fe);
    char msg[8];
    fe->reliable = health == SX_ODESIM_HEALTH_OK &&
                   sx_odesim_health_check(c, opt, s, msg, 0) == SX_ODESIM_HEALTH_OK;
    return SX_OK;
}

sx_status sx_odesim_suggest_dt(const sx_case *c, const sx_topology *topo,
                               const sx_odesim_options *opt, const sx_odesim_stats *s,
                               double *dt_ok, sx_odesim_force_error *at_ok, char *err,
                               size_t errlen)
{
    /* The ladder h 2^k (h the sample interval; every rung obeys the step rule), from its
     * largest rung below dt down: the first rung whose run is healthy and whose estimate
     * (against the rung above) is under 1 % is the answer. Each rung's verdict depends on
     * that rung alone, so the answer is a non-decreasing function of dt. */
    const double h = c->sample_interval;
    double rung = h * exp2(ceil(log2(opt->dt / h)) - 1.0);
    while (rung >= opt->dt * (1.0 - 1e-12)) {
        rung *= 0.5;
    }
    *dt_ok = NAN;
    memset(at_ok, 0, sizeof *at_ok);
    sx_odesim_stats above, here;
    sx_odesim_health health_above = SX_ODESIM_HEALTH_OK, health;
    int have_above = 0;
    char why[SX_ERRLEN];
    sx_status st;
    if (fabs(2.0 * rung - opt->dt) <= 1e-12 * opt->dt) {
        above = *s; /* the run itself is the rung above */
        have_above = 1;
    } else if ((st = run_at(c, topo, opt, 2.0 * rung, &above, &health_above, why, sizeof why)) ==
               SX_OK) {
        have_above = 1;
    } else if (st == SX_ERR_INTERRUPTED || st == SX_ERR_NOMEM) {
        snprintf(err, errlen, "%s", why);
        return st;
    }
    (void)health_above;
    const double smallest = opt->dt / 65536.0;
    for (; rung >= smallest; rung *= 0.5) {
        if (sx_odesim_dt_check(c, rung, why, sizeof why) != SX_OK) {
            break; /* too many steps */
        }
        st = run_at(c, topo, opt, rung, &here, &health, why, sizeof why);
        if (st == SX_ERR_INTERRUPTED || st == SX_ERR_NOMEM) {
            snprintf(err, errlen, "%s", why);
            return st;
        }
        if (st == SX_OK && have_above) {
            sx_odesim_force_error fe;
            estimate_from(rung, &here, 2.0 * rung, &above, &fe);
            if (health == SX_ODESIM_HEALTH_OK && fe.rel_error < SX_ODESIM_FORCE_ERROR_WARN) {
                *dt_ok = rung;
                *at_ok = fe;
                return SX_OK;
            }
        }
        have_above = st == SX_OK;
        above = here;
    }
    return SX_OK; /* none down to the smallest rung tried: *dt_ok stays NaN */
}
