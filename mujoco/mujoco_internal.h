/* mujoco_internal.h -- private: MuJoCo as a library inside ours (library.c), shared by the
 * linkage model's build (linkage_model.c) and run (linkage_run.c). */
#ifndef SX_MUJOCO_INTERNAL_H
#define SX_MUJOCO_INTERNAL_H

#include "mujocosim.h"

#include <mujoco/mujoco.h>

/* MuJoCo warnings (mju_user_warning) raised by our guarded calls in this thread. */
long sx_mujoco_warning_count(void);

/* MuJoCo's process-global hooks (error, warning, passive and control callbacks) ours
 * while any world lives: acquire at a world's creation, release at its destruction.
 * While they are ours, a callback for a model that is not ours (outside our guarded
 * calls) goes to the caller's, and an error outside our guards to the caller's handler. */
void sx_mujoco_hooks_acquire(void);
void sx_mujoco_hooks_release(void);

/* The passive callback's loads of a linkage world: fn(ctx, m, d) for model m, in this
 * thread (fn NULL: none). */
typedef void (*sx_mujoco_passive_fn)(void *ctx, const mjModel *m, mjData *d);
void sx_mujoco_passive_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m);

/* The control callback's function for model m (after efc_aref, before the constraint
 * solver), in this thread (fn NULL: none). */
void sx_mujoco_control_hook(sx_mujoco_passive_fn fn, void *ctx, const mjModel *m);

/* MJCF text loaded from a virtual file, mj_makeData; MuJoCo's errors caught (NULL and
 * the message in err). */
mjModel *sx_mujoco_load_text(const char *text, char *err, size_t errlen);
mjData *sx_mujoco_make_data(const mjModel *m, char *err, size_t errlen);

/* Run one MuJoCo stage on m, d with its errors turned into SX_ERR_SOLVER (message in err)
 * instead of MuJoCo's exit(): what 0 mj_forward, 1 one step of the integrator integ. */
sx_status sx_mujoco_guarded_call(const mjModel *m, mjData *d, int what, sx_mujoco_integrator integ,
                                 char *err, size_t errlen);

#endif
