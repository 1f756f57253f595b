/* library.c -- MuJoCo as a library inside ours: its process-global hooks (error, warning,
 * passive and control callbacks) ours only while a world lives and the caller's again
 * after, its errors routed into the project's error path (a status, never its exit), the
 * calls that can raise one guarded, and a model loaded from MJCF text through a virtual
 * file (no file on disk). */
#include "mujoco_internal.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MJCF_NAME "scissor-xval-model.xml"

/* ------------------------------------------------------------ the hooks */

static _Thread_local long warning_count;

/* Inside one of our guarded calls in this thread: the model MuJoCo evaluates is ours
 * (one being compiled, or a world's). Outside them a callback is someone else's call. */
static _Thread_local int in_our_call;

/* MuJoCo's process-global hooks as they were before the first live world: restored when
 * the last one is destroyed. */
static int live_worlds;
static void (*saved_user_error)(const char *);
static void (*saved_user_warning)(const char *);
static mjfGeneric saved_passive;
static mjfGeneric saved_control;

/* Every call of ours into MuJoCo that can raise an error is guarded (load, make data,
 * forward, step): the error comes back as a status. An error outside our guards is
 * someone else's MuJoCo call while a world of ours is alive: it goes to the handler that
 * was there before ours (or, if none, to MuJoCo's own behaviour: message and exit). */
static void error_handler(const char *msg)
{
    char message[512];
    snprintf(message, sizeof message, "MuJoCo error: %s", msg);
    sx_guard_escape(message); /* returns only outside our guards */
    if (saved_user_error != NULL) {
        saved_user_error(msg);
        return;
    }
    fprintf(stderr, "scissor-xval: %s\n", message);
    exit(EXIT_FAILURE); /* what mju_error does without a user handler */
}

/* Counted when raised by our calls (a run's warnings), passed on to the caller's
 * handler either way. */
static void warning_handler(const char *msg)
{
    if (in_our_call) {
        warning_count++;
    }
    if (saved_user_warning != NULL) {
        saved_user_warning(msg);
    }
}

long sx_mujoco_warning_count(void)
{
    return warning_count;
}

/* A linkage world's loads (linkage_loads.c) and its constraint correction: function and
 * context, for its model, in this thread. */
static _Thread_local sx_mujoco_passive_fn passive_fn;
static _Thread_local void *passive_ctx;
static _Thread_local const mjModel *passive_model;
static _Thread_local sx_mujoco_passive_fn control_fn;
static _Thread_local void *control_ctx;
static _Thread_local const mjModel *control_model;

void sx_mujoco_passive_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m)
{
    passive_fn = fn;
    passive_ctx = ctx;
    passive_model = m;
}

void sx_mujoco_control_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m)
{
    control_fn = fn;
    control_ctx = ctx;
    control_model = m;
}

/* mjcb_passive, at every evaluation (every RK4 stage sees its own time and positions):
 * the world's loads for its model; nothing for a model of ours being compiled; the
 * caller's callback for a model that is not ours. */
static void passive_hook(const mjModel *m, mjData *d)
{
    if (in_our_call) {
        if (passive_fn != NULL && passive_model == m) {
            passive_fn(passive_ctx, m, d);
        }
    } else if (saved_passive != NULL) {
        saved_passive(m, d);
    }
}

/* mjcb_control, after the velocity stage (efc_aref computed) and before the constraint
 * solver, at every evaluation; as the passive hook otherwise. */
static void control_hook(const mjModel *m, mjData *d)
{
    if (in_our_call) {
        if (control_fn != NULL && control_model == m) {
            control_fn(control_ctx, m, d);
        }
    } else if (saved_control != NULL) {
        saved_control(m, d);
    }
}

/* Ours while a world lives; the previous ones back after the last (not thread-safe:
 * worlds are created and destroyed on one thread, as MuJoCo's globals require). */
void sx_mujoco_hooks_acquire(void)
{
    if (live_worlds++ == 0) {
        saved_user_error = mju_user_error;
        saved_user_warning = mju_user_warning;
        saved_passive = mjcb_passive;
        saved_control = mjcb_control;
        mju_user_error = error_handler;
        mju_user_warning = warning_handler;
        mjcb_passive = passive_hook;
        mjcb_control = control_hook;
    }
}

void sx_mujoco_hooks_release(void)
{
    if (live_worlds > 0 && --live_worlds == 0) {
        mju_user_error = saved_user_error;
        mju_user_warning = saved_user_warning;
        mjcb_passive = saved_passive;
        mjcb_control = saved_control;
        saved_user_error = saved_user_warning = NULL;
        saved_passive = saved_control = NULL;
    }
}

/* ------------------------------------------------------------ guarded calls */

sx_status sx_mujoco_guarded_call(const mjModel *m, mjData *d, int what, sx_mujoco_integrator integ,
                                 char *err, size_t errlen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        in_our_call++;
        if (what == 0) {
            mj_forward(m, d);
        } else if (integ == SX_MUJOCO_RK4) {
            mj_RungeKutta(m, d, 4);
        } else if (integ == SX_MUJOCO_EULER) {
            mj_Euler(m, d);
        } else {
            /* the public path to MuJoCo's implicit integrator: mj_step2 with the model's
             * integrator implicit (the MJCF sets it); after our mj_forward it redoes the
             * acceleration and constraint stages from the same state (same numbers) */
            if (m->opt.integrator != mjINT_IMPLICIT) {
                in_our_call--;
                sx_guard_leave();
                snprintf(err, errlen, "mujoco: internal error: the model's integrator is not "
                         "implicit");
                return SX_ERR_SOLVER;
            }
            mj_step2(m, d);
        }
        in_our_call--;
        sx_guard_leave();
        return SX_OK;
    }
    in_our_call = 0; /* the longjmp left the call */
    snprintf(err, errlen, "%s", sx_guard_message());
    return SX_ERR_SOLVER;
}

/* mj_loadXML with MuJoCo's errors caught (msg gets either kind of message). */
static mjModel *guarded_load(const mjVFS *vfs, char *msg, int msglen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        in_our_call++;
        mjModel *m = mj_loadXML(MJCF_NAME, vfs, msg, msglen);
        in_our_call--;
        sx_guard_leave();
        return m;
    }
    in_our_call = 0;
    snprintf(msg, (size_t)msglen, "%s", sx_guard_message());
    return NULL;
}

/* mj_makeData with MuJoCo's errors caught (out of memory raises one). */
mjData *sx_mujoco_make_data(const mjModel *m, char *err, size_t errlen)
{
    sx_guard guard;
    if (setjmp(guard.target) == 0) {
        sx_guard_arm(&guard);
        in_our_call++;
        mjData *d = mj_makeData(m);
        in_our_call--;
        sx_guard_leave();
        return d;
    }
    in_our_call = 0;
    snprintf(err, errlen, "mujoco: %s", sx_guard_message());
    return NULL;
}

/* ------------------------------------------------------------ loading */

mjModel *sx_mujoco_load_text(const char *text, char *err, size_t errlen)
{
    mjVFS *vfs = malloc(sizeof *vfs); /* ~2 MB of name table: never on the stack */
    if (vfs == NULL) {
        snprintf(err, errlen, "mujoco: out of memory");
        return NULL;
    }
    mj_defaultVFS(vfs);
    const int len = (int)strlen(text);
    mjModel *m = NULL;
    if (mj_makeEmptyFileVFS(vfs, MJCF_NAME, len) != 0) {
        snprintf(err, errlen, "mujoco: cannot make the model's virtual file");
    } else {
        memcpy(vfs->filedata[mj_findFileVFS(vfs, MJCF_NAME)], text, (size_t)len);
        char msg[1000] = "";
        m = guarded_load(vfs, msg, (int)sizeof msg);
        if (m == NULL) {
            snprintf(err, errlen, "mujoco: the model did not load: %s", msg);
        }
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return m;
}
