/* library.c -- taming ODE: start-up and shut-down, the precision check, ODE's error,
 * debug and message handlers routed into the project's error path, and the options. */
#include "odesim_internal.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ODE calls exit(1) after the error handler returns and abort() after the debug
 * handler returns, so both leave by longjmp to the step that is running. Outside a
 * guarded step there is nowhere to go: the message is kept and ODE ends the process
 * (never seen in practice: only the step can fail numerically). */
static _Thread_local long message_count;
static _Thread_local char last_message[256];
static int library_users; /* open worlds; ODE itself refcounts dInitODE2 */

/* msg is ODE's own printf format (the attributes say so to the compiler). */
__attribute__((format(printf, 3, 0))) static void escape_handler(const char *kind, int errnum,
                                                                 const char *msg, va_list ap)
{
    char text[400];
    vsnprintf(text, sizeof text, msg, ap);
    char message[512];
    snprintf(message, sizeof message, "ODE %s %d: %s", kind, errnum, text);
    sx_guard_escape(message); /* returns only outside a guarded step */
    fprintf(stderr, "scissor-xval: %s\n", message);
}

__attribute__((format(printf, 2, 0))) static void error_handler(int errnum, const char *msg,
                                                                va_list ap)
{
    escape_handler("error", errnum, msg, ap);
}

__attribute__((format(printf, 2, 0))) static void debug_handler(int errnum, const char *msg,
                                                                va_list ap)
{
    escape_handler("internal error", errnum, msg, ap);
}

/* Messages are warnings (e.g. "LCP internal error, s <= 0"): counted, last one kept. */
__attribute__((format(printf, 2, 0))) static void message_handler(int errnum, const char *msg,
                                                                  va_list ap)
{
    char text[200];
    vsnprintf(text, sizeof text, msg, ap);
    snprintf(last_message, sizeof last_message, "ODE message %d: %s", errnum, text);
    message_count++;
}

long sx_odesim_message_count(void)
{
    return message_count;
}

const char *sx_odesim_last_message(void)
{
    return last_message;
}

sx_status sx_odesim_library_open(char *err, size_t errlen)
{
    if (!dInitODE2(0)) {
        snprintf(err, errlen, "ODE: dInitODE2 failed");
        return SX_ERR_SOLVER;
    }
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) {
        dCloseODE();
        snprintf(err, errlen, "ODE: cannot allocate the thread's data");
        return SX_ERR_NOMEM;
    }
    if (!dCheckConfiguration("ODE_double_precision")) {
        dCloseODE();
        snprintf(err, errlen,
                 "ODE: the library is not the double-precision build (ODE_double_precision "
                 "missing from '%s')",
                 dGetConfiguration());
        return SX_ERR_SOLVER;
    }
    dSetErrorHandler(error_handler);
    dSetDebugHandler(debug_handler);
    dSetMessageHandler(message_handler);
    library_users++;
    return SX_OK;
}

void sx_odesim_library_close(void)
{
    if (library_users > 0) {
        library_users--;
        dCloseODE();
    }
}

sx_status sx_odesim_guarded_step(dWorldID world, double dt, int quick, char *err, size_t errlen)
{
    sx_guard guard;
    volatile int ok = 1;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        ok = quick ? dWorldQuickStep(world, dt) : dWorldStep(world, dt);
        sx_guard_leave();
    } else {
        snprintf(err, errlen, "%s", sx_guard_message());
        return SX_ERR_SOLVER;
    }
    if (!ok) {
        snprintf(err, errlen, "ODE: the step could not allocate its working memory");
        return SX_ERR_NOMEM;
    }
    return SX_OK;
}

/* ------------------------------------------------------------------ options */

const char *sx_odesim_stepper_name(sx_odesim_stepper s)
{
    return s == SX_ODESIM_STEPPER_QUICK ? "quick" : "world";
}

int sx_odesim_stepper_parse(const char *text, sx_odesim_stepper *out)
{
    if (strcmp(text, "world") == 0) {
        *out = SX_ODESIM_STEPPER_WORLD;
        return 1;
    }
    if (strcmp(text, "quick") == 0) {
        *out = SX_ODESIM_STEPPER_QUICK;
        return 1;
    }
    return 0;
}

/* ERP and CFM by measurement (odesim/README.md, "Choosing ERP and CFM"). */
#define SX_ODESIM_DEFAULT_ERP 1.0
#define SX_ODESIM_DEFAULT_CFM (-1.0) /* automatic: SX_ODESIM_CFM_PER_DT * dt */

double sx_odesim_effective_cfm(const sx_odesim_options *opt, double dt)
{
    return opt->cfm < 0.0 ? SX_ODESIM_CFM_PER_DT * dt : opt->cfm;
}

sx_odesim_options sx_odesim_default_options(void)
{
    sx_odesim_options o;
    memset(&o, 0, sizeof o);
    o.dt = 1e-4;
    o.stepper = SX_ODESIM_STEPPER_WORLD;
    o.erp = SX_ODESIM_DEFAULT_ERP;
    o.cfm = SX_ODESIM_DEFAULT_CFM;
    o.quick_iterations = 50;
    return o;
}

sx_status sx_odesim_options_validate(const sx_odesim_options *opt, char *err, size_t errlen)
{
    if (!isfinite(opt->dt) || !(opt->dt > 0.0)) {
        snprintf(err, errlen, "ode: dt: expected a positive number, got %g", opt->dt);
        return SX_ERR_INPUT;
    }
    if (!isfinite(opt->erp) || opt->erp < 0.0 || opt->erp > 1.0) {
        snprintf(err, errlen, "ode: erp: expected a number in [0, 1], got %g", opt->erp);
        return SX_ERR_INPUT;
    }
    if (!isfinite(opt->cfm)) {
        snprintf(err, errlen, "ode: cfm: expected a finite number, got %g", opt->cfm);
        return SX_ERR_INPUT;
    }
    if (opt->stepper != SX_ODESIM_STEPPER_WORLD && opt->stepper != SX_ODESIM_STEPPER_QUICK) {
        snprintf(err, errlen, "ode: stepper: expected world or quick");
        return SX_ERR_INPUT;
    }
    if (opt->quick_iterations < 1) {
        snprintf(err, errlen, "ode: quick_iterations: expected >= 1, got %d",
                 opt->quick_iterations);
        return SX_ERR_INPUT;
    }
    return SX_OK;
}

/* The fixed-step rule (odesim.h), here with the options: the linkage run checks it too. */
sx_status sx_odesim_dt_check(const sx_case *c, double dt, char *err, size_t errlen)
{
    return sx_fixed_step_check(c, dt, SX_ODESIM_MAX_STEPS, err, errlen);
}
