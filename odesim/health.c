/* health.c -- the step rule shared by `ode` and compare, and the verdict on a finished
 * run's health figures (odesim.h: the limits and why). */
#include "odesim.h"

#include <math.h>
#include <stdio.h>


sx_status sx_odesim_dt_check(const sx_case *c, double dt, char *err, size_t errlen)
{
    return sx_fixed_step_check(c, dt, SX_ODESIM_MAX_STEPS, err, errlen);
}

/* The largest step <= dt that satisfies the step rule. */
static double snap_dt(const sx_case *c, double dt)
{
    const double h = c->sample_interval;
    return dt >= h ? floor(dt / h) * h : h / ceil(h / dt * (1.0 - 1e-12));
}

sx_odesim_health sx_odesim_health_check(const sx_case *c, const sx_odesim_options *opt,
                                        const sx_odesim_stats *s, double *dt_ok, char *msg,
                                        size_t msglen)
{
    const double sep = s->max_separation / c->pole_length;
    const double energy = s->energy_residual;
    /* figure / warning level; far from the asymptotic range the figures fall slower than
     * dt^2 (paper case: 0.5 s -> 0.016 s by order 2 was still past the limits), so the
     * suggested step assumes order 1.5 (0.5 s -> 0.005 s, 0.05 s -> 0.003 s: clean) */
    const double ratio = fmax(sep / SX_ODESIM_SEPARATION_WARN, energy / SX_ODESIM_ENERGY_WARN);
    *dt_ok = opt->dt;
    if (msglen > 0) {
        msg[0] = '\0';
    }
    if (!(ratio > 1.0)) {
        return SX_ODESIM_HEALTH_OK;
    }
    *dt_ok = snap_dt(c, 0.8 * opt->dt / pow(ratio, 1.0 / 1.5));
    const int hopeless = !(sep <= SX_ODESIM_SEPARATION_LIMIT) ||
                         !(energy <= SX_ODESIM_ENERGY_LIMIT);
    const double sep_level = hopeless ? SX_ODESIM_SEPARATION_LIMIT : SX_ODESIM_SEPARATION_WARN;
    const double energy_level = hopeless ? SX_ODESIM_ENERGY_LIMIT : SX_ODESIM_ENERGY_WARN;
    snprintf(msg, msglen,
             "dt %g s is too coarse for this case: joint separation %.3g m (%.2g of the pole "
             "length; %s %g), energy residual %.3g (%s %g); --dt %g should do",
             opt->dt, s->max_separation, sep, hopeless ? "limit" : "warn above", sep_level,
             energy, hopeless ? "limit" : "warn above", energy_level, *dt_ok);
    return hopeless ? SX_ODESIM_HEALTH_HOPELESS : SX_ODESIM_HEALTH_WARN;
}
