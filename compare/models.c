/* models.c -- run the analytic reference and the ladder model through their public
 * APIs (analytic.h, odesim.h); compare never reaches into a model's internals. */
#include "models.h"

#include "analytic.h"
#include "odesim.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>
#include <time.h>

double sx_compare_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define TOOL "scissor-xval compare" /* summary.json's "tool" of the run directories */

static sx_status run_analytic(const sx_case *c, const sx_topology *topo,
                              const sx_analytic_options *opt, sx_result *out,
                              sx_compare_run_info *info, cJSON **summary, char *err,
                              size_t errlen)
{
    sx_analytic_stats stats;
    double t0 = sx_compare_seconds();
    sx_status st = sx_analytic_run(c, topo, opt, out, &stats, err, errlen);
    info->wall_time = sx_compare_seconds() - t0;
    if (st != SX_OK) {
        return st;
    }
    info->t_stop = stats.t_stop;
    info->stopped_at_theta = stats.stop_reason == SX_STOP_THETA;
    info->constraint_separation = 0.0; /* closed-form kinematics: exact */
    info->energy_residual = stats.energy_residual;
    info->steps = stats.steps;
    if (summary != NULL) {
        *summary = sx_analytic_summary_json(TOOL, c, topo, opt, &stats, out, info->wall_time);
    }
    if (opt->integrator == SX_INTEGRATOR_RK4) {
        snprintf(info->settings, sizeof info->settings, "%s rk4 step %g",
                 sx_eom_method_name(opt->method), opt->rk4_step);
    } else {
        snprintf(info->settings, sizeof info->settings, "%s rk8pd tolerance %g",
                 sx_eom_method_name(opt->method), opt->tolerance);
    }
    return SX_OK;
}

sx_status sx_compare_model_reference(const sx_case *c, const sx_topology *topo, sx_result *out,
                                     sx_compare_run_info *info, cJSON **summary, char *err,
                                     size_t errlen)
{
    memset(info, 0, sizeof *info);
    snprintf(info->label, sizeof info->label, "analytic");
    sx_analytic_options opt = sx_analytic_default_options(c);
    return run_analytic(c, topo, &opt, out, info, summary, err, errlen);
}

/* The ODE model at step dt with its default (measured) ERP, CFM and stepper. */
static sx_status sx_compare_model_ode(const sx_case *c, const sx_topology *topo, double dt,
                                      sx_result *out, sx_compare_run_info *info,
                                      cJSON **summary, char *err, size_t errlen)
{
    sx_odesim_options opt = sx_odesim_default_options();
    opt.dt = dt;
    sx_status st = sx_odesim_options_validate(&opt, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_odesim_stats stats;
    double t0 = sx_compare_seconds();
    st = sx_odesim_run(c, topo, &opt, out, &stats, err, errlen);
    info->wall_time = sx_compare_seconds() - t0;
    if (st != SX_OK) {
        return st;
    }
    info->t_stop = stats.t_stop;
    info->stopped_at_theta = stats.stop_reason == SX_ODESIM_STOP_THETA;
    info->constraint_separation = stats.max_separation;
    info->energy_residual = stats.energy_residual;
    info->steps = stats.steps;
    if (summary != NULL) {
        char health[512];
        double dt_ok;
        sx_odesim_health_check(c, &opt, &stats, &dt_ok, health, sizeof health);
        *summary = sx_odesim_summary_json(TOOL, c, topo, &opt, &stats, out, health);
    }
    snprintf(info->settings, sizeof info->settings, "%s dt %g erp %g cfm %g",
             sx_odesim_stepper_name(opt.stepper), dt, opt.erp,
             sx_odesim_effective_cfm(&opt, dt));
    return SX_OK;
}

sx_status sx_compare_model_ladder(sx_compare_ladder ladder, const sx_case *c,
                                  const sx_topology *topo, double dt, sx_result *out,
                                  sx_compare_run_info *info, cJSON **summary, char *err,
                                  size_t errlen)
{
    memset(info, 0, sizeof *info);
    info->dt = dt;
    if (ladder == SX_COMPARE_LADDER_RK4) {
        snprintf(info->label, sizeof info->label, "rk4-dt%g", dt);
        sx_analytic_options opt = sx_analytic_default_options(c);
        opt.integrator = SX_INTEGRATOR_RK4;
        opt.rk4_step = dt;
        return run_analytic(c, topo, &opt, out, info, summary, err, errlen);
    }
    snprintf(info->label, sizeof info->label, "ode-dt%g", dt);
    return sx_compare_model_ode(c, topo, dt, out, info, summary, err, errlen);
}
