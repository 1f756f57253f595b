/* models.c -- run the analytic reference and the ladder model through their public
 * APIs (analytic.h, odesim.h); compare never reaches into a model's internals. */
#include "models.h"

#include "analytic.h"
#if SX_HAVE_ODE
#include "odesim.h"
#endif

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#define TOOL "scissor-xval compare" /* summary.json's "tool" of the run directories */

static sx_status run_analytic(const sx_case *c, const sx_topology *topo,
                              const sx_analytic_options *opt, sx_result *out,
                              sx_compare_run_info *info, cJSON **summary, char *err,
                              size_t errlen)
{
    sx_analytic_stats stats;
    double t0 = sx_compare_seconds();
    sx_status st = sx_analytic_run(c, topo, opt, out, &stats, err, errlen);
    info->wall_time_s = sx_compare_seconds() - t0;
    if (st != SX_OK) {
        return st;
    }
    sx_compare_info_from_run(info, &stats.run); /* separation 0: closed-form kinematics */
    if (summary != NULL) {
        *summary = sx_analytic_summary_json(TOOL, c, topo, opt, &stats, out, info->wall_time_s);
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

const char *sx_compare_reference_name(const sx_case *c)
{
    return sx_case_units_equal(c, NULL, NULL) ? "analytic" : "linkage";
}

sx_status sx_compare_model_reference(const sx_case *c, const sx_topology *topo, sx_result *out,
                                     sx_compare_run_info *info, cJSON **summary, char *err,
                                     size_t errlen)
{
    if (strcmp(sx_compare_reference_name(c), "linkage") == 0) { /* units of their own */
        sx_status st = sx_compare_engine_linkage(c, topo, c->tolerance, "rk8pd", out, info,
                                                 summary, err, errlen);
        snprintf(info->label, sizeof info->label, "linkage");
        return st;
    }
    memset(info, 0, sizeof *info);
    snprintf(info->label, sizeof info->label, "analytic");
    sx_analytic_options opt = sx_analytic_default_options(c);
    return run_analytic(c, topo, &opt, out, info, summary, err, errlen);
}

/* The start of a fixed-step adapter: info cleared, its step; SX_ERR_INPUT unless variant
 * is one of `known` (NUL-separated, the first is the default). */
static sx_status fixed_step_start(double setting, const char *variant,
                                  const char *known, const char *expected,
                                  sx_compare_run_info *info, char *err, size_t errlen)
{
    memset(info, 0, sizeof *info);
    info->dt = setting;
    for (const char *k = known; *k; k += strlen(k) + 1) {
        if (strcmp(k, variant) == 0) {
            return SX_OK;
        }
    }
    snprintf(err, errlen, "unknown variant '%s' (expected %s)", variant, expected);
    return SX_ERR_INPUT;
}

#if SX_HAVE_ODE
/* The ODE model at step dt with its default (measured) ERP and CFM. */
sx_status sx_compare_engine_ode(const sx_case *c, const sx_topology *topo, double setting,
                                const char *variant, sx_result *out, sx_compare_run_info *info,
                                cJSON **summary, char *err, size_t errlen)
{
    sx_status st = fixed_step_start(setting, variant, "world\0quick\0", "world or quick",
                                    info, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_odesim_options opt = sx_odesim_default_options();
    opt.dt = setting;
    sx_odesim_stepper_parse(variant, &opt.stepper);
    st = sx_odesim_options_validate(&opt, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_odesim_stats stats;
    double t0 = sx_compare_seconds();
    st = sx_odesim_run(c, topo, &opt, out, &stats, err, errlen);
    info->wall_time_s = sx_compare_seconds() - t0;
    if (st != SX_OK) {
        return st;
    }
    sx_compare_info_from_run(info, &stats.run);
    if (summary != NULL) {
        char health[512];
        sx_odesim_health_check(c, &opt, &stats, health, sizeof health);
        *summary = sx_odesim_summary_json(TOOL, c, topo, &opt, &stats, out, health);
    }
    snprintf(info->settings, sizeof info->settings, "%s dt %g erp %g cfm %g",
             sx_odesim_stepper_name(opt.stepper), setting, opt.erp,
             sx_odesim_effective_cfm(&opt, setting));
    return SX_OK;
}
#endif

sx_status sx_compare_engine_rk4(const sx_case *c, const sx_topology *topo, double setting,
                                const char *variant, sx_result *out, sx_compare_run_info *info,
                                cJSON **summary, char *err, size_t errlen)
{
    sx_status st = fixed_step_start(setting, variant, "rk4\0", "rk4", info, err, errlen);
    if (st != SX_OK) {
        return st;
    }
    sx_analytic_options opt = sx_analytic_default_options(c);
    opt.integrator = SX_INTEGRATOR_RK4;
    opt.rk4_step = setting;
    return run_analytic(c, topo, &opt, out, info, summary, err, errlen);
}

/* The registry. Adding an engine: its adapter (models.h) and one row here with its
 * default ladder. An engine not compiled into this flavour of the registry (SX_HAVE_*,
 * compare/CMakeLists.txt) keeps its row with a NULL adapter: "not built into this binary". */
#if SX_HAVE_ODE
#define ODE_RUN sx_compare_engine_ode
#else
#define ODE_RUN NULL
#endif
#if SX_HAVE_SIMBODY
#define SIMBODY_RUN sx_compare_model_simbody
#else
#define SIMBODY_RUN NULL
#endif
#if SX_HAVE_MUJOCO
#define MUJOCO_RUN sx_compare_model_mujoco
#else
#define MUJOCO_RUN NULL
#endif
#define ODE_LADDER {{"world", 1e-3}, {"world", 5e-4}, {"world", 2.5e-4}, {"world", 1.25e-4}, \
                    {"world", 6.25e-5}, {"world", 3.125e-5}}
const sx_compare_engine sx_compare_engines[] = {
    {"ode", "ODE", ODE_RUN, 1, 1, "world", 6, ODE_LADDER},
    {"simbody", "Simbody", SIMBODY_RUN, 1, 0, "rkm", 7,
     {{"rkm", 1e-6}, {"rkm", 1e-7}, {"rkm", 1e-8}, {"rkm", 1e-9}, {"rkm", 1e-10},
      {"rkm", 1e-11}, {"rkm", 1e-12}}},
    {"mujoco", "MuJoCo", MUJOCO_RUN, 1, 1, "rk4", 5,
     {{"rk4", 1e-3}, {"rk4", 5e-4}, {"rk4", 2.5e-4}, {"rk4", 1.25e-4}, {"defaults", 2e-3}}},
    /* the general IC solver (linkage/): an accuracy ladder of rk8pd tolerances down to
     * analytic's default, 1e-12 (its steps are bounded by the sample interval: on the
     * shipped cases its results do not change from 1e-6 to 1e-12, measured) */
    {"linkage", "Linkage (general IC)", sx_compare_engine_linkage, 1, 0, "rk8pd", 3,
     {{"rk8pd", 1e-8}, {"rk8pd", 1e-10}, {"rk8pd", 1e-12}}},
    /* the analytic EOM by RK4: the machinery's self-check, only when named */
    {"rk4", "RK4 (analytic EOM)", sx_compare_engine_rk4, 0, 1, "rk4", 6,
     {{"rk4", 1e-3}, {"rk4", 5e-4}, {"rk4", 2.5e-4}, {"rk4", 1.25e-4}, {"rk4", 6.25e-5},
      {"rk4", 3.125e-5}}},
};
const size_t sx_compare_engine_count = sizeof sx_compare_engines / sizeof sx_compare_engines[0];

const sx_compare_engine *sx_compare_engine_find(const char *name)
{
    for (size_t k = 0; k < sx_compare_engine_count; k++) {
        if (strcmp(sx_compare_engines[k].name, name) == 0) {
            return &sx_compare_engines[k];
        }
    }
    return NULL;
}

void sx_compare_engine_label(const sx_compare_engine *e, const char *variant, double setting,
                             char *buf, size_t len)
{
    const char *what = e->fixed_step ? "dt" : "acc";
    const int main = strcmp(variant, e->main_variant) == 0;
    int n = main ? snprintf(buf, len, "%s-%s%g", e->name, what, setting)
                 : snprintf(buf, len, "%s-%s-%s%g", e->name, variant, what, setting);
    if (n < 0 || (size_t)n >= len) { /* names and settings are short; never seen */
        buf[len - 1] = '\0';
    }
}

sx_status sx_compare_engine_run_one(const sx_compare_engine *e, const sx_case *c,
                                    const sx_topology *topo, const sx_compare_rung *rung,
                                    sx_result *out, sx_compare_run_info *info, cJSON **summary,
                                    char *err, size_t errlen)
{
    sx_status st = e->run(c, topo, rung->setting, rung->variant, out, info, summary, err, errlen);
    sx_compare_engine_label(e, rung->variant, rung->setting, info->label, sizeof info->label);
    info->dt = e->fixed_step ? rung->setting : 0.0;
    return st;
}

int sx_compare_engine_available(const char *name)
{
    const sx_compare_engine *e = sx_compare_engine_find(name);
    return e == NULL ? 0 : e->run != NULL ? 1 : -1;
}

sx_status sx_compare_engine_run_main(const char *name, double setting, const sx_case *c,
                                     const sx_topology *topo, sx_result *out,
                                     int *fixed_step, char *settings, size_t settings_len,
                                     char *err, size_t errlen)
{
    const sx_compare_engine *e = sx_compare_engine_find(name);
    if (e == NULL || e->run == NULL) {
        snprintf(err, errlen, "engine '%s' is %s", name,
                 e == NULL ? "unknown" : "not built into this program");
        return SX_ERR_INPUT;
    }
    if (fixed_step != NULL) {
        *fixed_step = e->fixed_step;
    }
    sx_compare_rung rung;
    memset(&rung, 0, sizeof rung);
    snprintf(rung.variant, sizeof rung.variant, "%s", e->main_variant);
    rung.setting = setting;
    sx_compare_run_info info;
    sx_status st = sx_compare_engine_run_one(e, c, topo, &rung, out, &info, NULL, err, errlen);
    if (st == SX_OK && settings != NULL) {
        snprintf(settings, settings_len, "%s", info.settings);
    }
    return st;
}
