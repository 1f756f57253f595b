/* options.c -- the Simbody model's settings (simbodysim.h): the integrator's names, the
 * defaults, the validation; shared by the chain's run (run.cc) and any linkage's
 * (linkage_run.cc). */
#include "simbodysim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *sx_simbody_integrator_name(sx_simbody_integrator i)
{
    return i == SX_SIMBODY_CPODES ? "cpodes" : "rkm";
}

int sx_simbody_integrator_parse(const char *text, sx_simbody_integrator *out)
{
    if (strcmp(text, "rkm") == 0) {
        *out = SX_SIMBODY_RKM;
    } else if (strcmp(text, "cpodes") == 0) {
        *out = SX_SIMBODY_CPODES;
    } else {
        return 0;
    }
    return 1;
}

sx_simbody_options sx_simbody_default_options(void)
{
    sx_simbody_options o;
    o.accuracy = SX_SIMBODY_DEFAULT_ACCURACY;
    o.integrator = SX_SIMBODY_RKM;
    return o;
}

sx_status sx_simbody_options_validate(const sx_simbody_options *opt, char *err, size_t errlen)
{
    if (!isfinite(opt->accuracy) || !(opt->accuracy >= SX_SIMBODY_MIN_ACCURACY) ||
        !(opt->accuracy < 1.0)) {
        snprintf(err, errlen, "simbody: accuracy: expected a number in [%g, 1), got %g",
                 SX_SIMBODY_MIN_ACCURACY, opt->accuracy);
        return SX_ERR_INPUT;
    }
    if (opt->integrator != SX_SIMBODY_RKM && opt->integrator != SX_SIMBODY_CPODES) {
        snprintf(err, errlen, "simbody: integrator: expected rkm or cpodes");
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

