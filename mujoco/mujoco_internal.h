/* mujoco_internal.h -- private: the loaded model of one run and its bookkeeping. */
#ifndef SX_MUJOCO_INTERNAL_H
#define SX_MUJOCO_INTERNAL_H

#include "mujocosim.h"

#include <mujoco/mujoco.h>

/* A loaded chain: MuJoCo's model and data plus the ids the run reads. */
typedef struct sx_mujoco_world {
    const sx_case *c;
    const sx_topology *topo;
    mjModel *m;
    mjData *d;
    double theta_ref;   /* theta of the built configuration (qpos = 0): theta0 */
    int handlers;       /* 1 once MuJoCo's error hooks are ours (restored on destroy) */
    double k0_mass;     /* the K0 body's mass in the model, kg */
    double k0_cancel;   /* mass whose weight the callback cancels (the 1e-9 kg stand-in) */
    int *pole_body;     /* [2N] body id of each pole */
    int *pole_dof;      /* [2N] dof (= qpos address) of each pole's own hinge */
    int k0_body, k0_dof;
    int *point_site;    /* [3N + 2] site id of each point, on its owner pole */
    int *eq_joint;      /* [neq] forces.csv joint index of each connect */
    int *eq_body1;      /* [neq] the pole the connect's force acts on (body1) */
    int *eq_body2;      /* [neq] the pole it reacts on (body2), -1 for K0 */
    int tip_i_site, tip_j_site; /* i_N2 on a_N, j_N2 on b_N */
} sx_mujoco_world;

/* Build the MJCF of the case, load it from a virtual file and tune it (opt->settings);
 * the data at the state (theta0, omega0), t = 0. */
sx_status sx_mujoco_world_create(const sx_case *c, const sx_topology *topo,
                                 const sx_mujoco_options *opt, sx_mujoco_world **out, char *err,
                                 size_t errlen);
void sx_mujoco_world_destroy(sx_mujoco_world *w); /* NULL is a no-op */

/* Make w the world the passive callback (drive and tip loads) acts for, in this thread
 * (NULL: none). */
void sx_mujoco_world_activate(const sx_mujoco_world *w);

/* Run fn(w) with MuJoCo's errors turned into SX_ERR_SOLVER (message in err) instead of
 * MuJoCo's exit(). what: 0 forward, 1 advance with the integrator. */
sx_status sx_mujoco_guarded(sx_mujoco_world *w, int what, sx_mujoco_integrator integ, char *err,
                            size_t errlen);

/* MuJoCo warnings (mju_user_warning) received in this thread, and the last one. */
long sx_mujoco_warning_count(void);

/* ---------------------------------------------------------------- shared by both builds
 * (the scissor chain's model.c, any linkage's linkage_model.c) */

/* MuJoCo's process-global hooks (error, warning, passive callback) ours while any world
 * lives: acquire at a world's creation, release at its destruction. */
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

/* sx_mujoco_guarded for any model and data. */
sx_status sx_mujoco_guarded_call(const mjModel *m, mjData *d, int what, sx_mujoco_integrator integ,
                                 char *err, size_t errlen);

#endif
