/* options.c -- names, options, the case keys the engine refuses and the step rule. */
#include "mujocosim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mujoco/mujoco.h>

static const char *const integrator_names[] = {"rk4", "euler", "implicit"};
static const char *const settings_names[] = {"tuned", "defaults"};

/* The index of text in names[0..n-1], or -1. */
static int name_index(const char *const *names, int n, const char *text)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(text, names[i]) == 0) {
            return i;
        }
    }
    return -1;
}

const char *sx_mujoco_integrator_name(sx_mujoco_integrator i)
{
    return (unsigned)i < 3 ? integrator_names[i] : "?";
}

int sx_mujoco_integrator_parse(const char *text, sx_mujoco_integrator *out)
{
    const int i = name_index(integrator_names, 3, text);
    if (i >= 0) {
        *out = (sx_mujoco_integrator)i;
    }
    return i >= 0;
}

const char *sx_mujoco_settings_name(sx_mujoco_settings s)
{
    return (unsigned)s < 2 ? settings_names[s] : "?";
}

int sx_mujoco_settings_parse(const char *text, sx_mujoco_settings *out)
{
    const int i = name_index(settings_names, 2, text);
    if (i >= 0) {
        *out = (sx_mujoco_settings)i;
    }
    return i >= 0;
}

sx_mujoco_options sx_mujoco_default_options(void)
{
    sx_mujoco_options o;
    memset(&o, 0, sizeof o);
    o.dt = 2.5e-4;
    o.integrator = SX_MUJOCO_RK4;
    o.settings = SX_MUJOCO_TUNED;
    return o;
}

sx_status sx_mujoco_options_validate(const sx_mujoco_options *opt, char *err, size_t errlen)
{
    if (!isfinite(opt->dt) || !(opt->dt > 0.0)) {
        snprintf(err, errlen, "mujoco: dt: expected a positive number, got %g", opt->dt);
        return SX_ERR_INPUT;
    }
    if ((unsigned)opt->integrator > SX_MUJOCO_IMPLICIT) {
        snprintf(err, errlen, "mujoco: integrator: expected rk4, euler or implicit");
        return SX_ERR_INPUT;
    }
    if (!(opt->timeconst >= 0.0) || !isfinite(opt->timeconst)) {
        snprintf(err, errlen, "mujoco: timeconst: expected 0 (%g dt) or a time > 0 s, got %g",
                 SX_MUJOCO_LINKAGE_TIMECONST_PER_DT, opt->timeconst);
        return SX_ERR_INPUT;
    }
    if ((unsigned)opt->settings > SX_MUJOCO_DEFAULTS) {
        snprintf(err, errlen, "mujoco: settings: expected tuned or defaults");
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

sx_status sx_mujoco_check_case(const sx_case *c, char *err, size_t errlen)
{
    /* Every other key is modelled (mujoco/README.md); [tolerances] and [geometry] are
     * compare's and clearance's, the analytic integrator keys the analytic solver's. */
    if (c->drive_mode == SX_DRIVE_MOTION) {
        snprintf(err, errlen, "mujoco: [drive] mode = motion is not supported by this engine");
        return SX_ERR_INPUT;
    }
    return SX_OK; /* units of their own too: every case runs as its linkage */
}


sx_status sx_mujoco_dt_check(const sx_case *c, double dt, char *err, size_t errlen)
{
    return sx_fixed_step_check(c, dt, SX_MUJOCO_MAX_STEPS, err, errlen);
}

const char *sx_mujoco_engine_version(void)
{
    static _Thread_local char text[32];
    if (text[0] == '\0') {
        snprintf(text, sizeof text, "MuJoCo %s", mj_versionString());
    }
    return text;
}

void sx_mujoco_settings_line(const sx_mujoco_options *opt, char *buf, size_t len)
{
    sx_mujoco_linkage_settings_line(opt, buf, len); /* every case runs as its linkage */
}

void sx_mujoco_linkage_settings_line(const sx_mujoco_options *opt, char *buf, size_t len)
{
    if (opt->settings == SX_MUJOCO_TUNED) {
        char tc[48];
        if (opt->timeconst > 0.0) {
            snprintf(tc, sizeof tc, "%g s", opt->timeconst);
        } else {
            snprintf(tc, sizeof tc, "%g*dt", SX_MUJOCO_LINKAGE_TIMECONST_PER_DT);
        }
        snprintf(buf, len,
                 "tuned %s dt %g solimp %g solref %s/%g with the convective term refsafe off "
                 "invweight0 x%g newton tol %g",
                 sx_mujoco_integrator_name(opt->integrator), opt->dt, SX_MUJOCO_SOLIMP, tc,
                 SX_MUJOCO_DAMPRATIO, SX_MUJOCO_LINKAGE_INVWEIGHT_SCALE, SX_MUJOCO_TOLERANCE);
    } else {
        snprintf(buf, len, "defaults %s dt %g (MuJoCo's solref/solimp/solver)",
                 sx_mujoco_integrator_name(opt->integrator), opt->dt);
    }
}
