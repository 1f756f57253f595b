/* mujoco_linkage.h -- private: the MuJoCo model of any planar linkage (linkage_model.c)
 * and what its run (linkage_run.c) reads. */
#ifndef SX_MUJOCO_LINKAGE_H
#define SX_MUJOCO_LINKAGE_H

#include "mujoco_internal.h"

/* The loaded model of a linkage: a kinematic tree of its bodies (the spanning tree of the
 * joint graph from the ground) and connect equalities closing its loops. */
typedef struct lm_world {
    const sx_linkage *L;
    sx_case *drive_case; /* the drive law, stop and sample grid through the case functions */
    mjModel *m;
    mjData *d;
    char *mjcf;          /* the MJCF text of m (before the tuning through the API) */
    int handlers;        /* 1 once MuJoCo's hooks are ours (released on destroy) */
    int nv;
    int *parent;         /* [bodies] the tree parent's linkage index (-1: the ground) */
    int *tree_joint;     /* [bodies] the joint to the parent (-1: the ground) */
    int *order;          /* [bodies - 1] moving bodies, parents before children */
    int *closure;        /* [joints] 1: closed by a connect equality */
    int *body_id;        /* [bodies] MuJoCo body id (0: the world) */
    int *point_site;     /* [points] site of each point */
    int *eq_joint;       /* [neq] the linkage joint of each connect */
    int *eq_flip;        /* [neq] 1: MJCF body1 is the joint's second member */
    double *mass, *inertia; /* [bodies] the model's (stand-ins for massless bodies) */
    double *cancel;      /* [bodies] mass whose weight the passive callback cancels */
    double *phi_ref;     /* [bodies] unwrapped angles the readings continue from */
    double *wrench;      /* [bodies][3] scratch: the loads' Fx, Fy, M about the origin */
    double length_scale;
    double *conv_acc;    /* [nbody][6] the bodies' spatial accelerations at qacc = 0 */
    double *conv_rel;    /* [neq][3] the connects' convective terms (dJ/dt) qvel */
    double *q_rows;      /* [nv nv + 14 nv] scratch of lm_input_force */
} lm_world;

/* Build (tree, refusals, assembly at the input's value, tuned model) and load; qvel from
 * the input's rate. SX_ERR_INPUT with one line for what MuJoCo cannot represent or an
 * initial configuration that cannot be assembled; SX_ERR_SOLVER for MuJoCo's errors. */
sx_status lm_world_create(const sx_linkage *L, const sx_mujoco_options *opt, lm_world **out,
                          char *err, size_t errlen);
void lm_world_destroy(lm_world *w);

/* The unwrapped angle of body b continuing from ref (the ground: 0). */
double lm_body_phi(const lm_world *w, const mjData *d, int b, double ref);
/* Point r of MuJoCo body mb: velocity v and classical acceleration a (world frame) from
 * the body's cvel and its spatial acceleration acc[6] (MuJoCo's com-based layout
 * [angular; linear], origin o the subtree centre of mb's root): v = v_lin + omega x p,
 * a = a_lin + alpha x p + omega x v, p = r - o (mj_objectVelocity's and
 * mj_objectAcceleration's transport). */
void lm_point_motion(const mjModel *m, const mjData *d, const double *acc, int mb,
                     const double *r, double v[3], double a[3]);

/* The loads' wrenches on every body at the data's state (w->wrench: Fx, Fy and moment
 * about the world origin), gravity excepted (MuJoCo's opt.gravity), the stand-ins' weight
 * cancelled; t the drive's time. *damp_power: the dampers' dissipation. */
void lm_loads(const lm_world *w, const mjData *d, double t, double *damp_power);

/* Q, the generalized force of every load (gravity, the loads, the drive) on the input at
 * the data's state (mj_forward done, w->wrench from lm_loads): sum over the bodies of the
 * loads' force . v_c + moment . omega for the motion dq/ds = u, [closures; input] u =
 * [0; 1]. NaN where that system is singular. */
double lm_input_force(lm_world *w);

/* sx_mujoco_linkage_run; for_case 1 (a case's linkage, for its scissor result, which
 * reads no Q): every row's input force NaN, not solved for, and the rows grown as the run
 * needs them (a case's t_end may lie far beyond its stop), not reserved up to t_end. */
sx_status lm_run(const sx_linkage *L, const sx_mujoco_options *opt, int for_case,
                 sx_linkage_result **out, sx_mujoco_stats *stats, char *err, size_t errlen);

/* linkage_assembly.c: Newton on [closures; input - value] = 0 in the tree's coordinates of
 * m (built at the tree's poses, without the equalities), the assembled poses into pose
 * (SX_ERR_INPUT when the loops do not close or the Jacobian is singular); qvel of w's
 * model at qpos = 0 from the input's rate. */
sx_status lm_assemble(lm_world *w, const mjModel *m, mjData *d, double (*pose)[3], char *err,
                      size_t errlen);
sx_status lm_initial_velocities(lm_world *w, char *err, size_t errlen);

/* linkage_loads.c: the passive callback (lm_loads as a force and torque at each body's
 * centre of mass, mj_applyFT) and the control callback (the connects' convective term
 * (dJ/dt) qvel subtracted from efc_aref, from cdof_dot); ctx the world. */
void lm_passive(void *ctx, const mjModel *m, mjData *d);
void lm_convective_correction(void *ctx, const mjModel *m, mjData *d);

/* The label of messages: the linkage's path, else its name. */
const char *lm_label(const sx_linkage *L);

#endif
