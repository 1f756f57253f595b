/* odesim_linkage_internal.h -- private to odesim/: the ODE world of a general linkage
 * (odesim_linkage.h) shared by linkage_world.c (assembly, build, step) and linkage_run.c
 * (rows, sampling). */
#ifndef SX_ODESIM_LINKAGE_INTERNAL_H
#define SX_ODESIM_LINKAGE_INTERNAL_H

#include "odesim_internal.h"
#include "odesim_linkage.h"

/* How a joint is represented in the world. */
typedef enum lo_joint_kind {
    LO_HINGE,        /* dJointHinge */
    LO_SLIDER,       /* dJointSlider (prismatic, keep_angle) */
    LO_FIXED,        /* dJointFixed */
    LO_SLOT,         /* pin in a slot: a per-step bilateral row */
    LO_MERGED_PIN,   /* the revolute joint of a massless slide block */
    LO_MERGED_GUIDE  /* its prismatic guide: the per-step row of the pin on the guide's line */
} lo_joint_kind;

/* Motion mode at a point drive (the scissor case's K0, run.c): the bodies' frame poses
 * q[3 (b - 1) + k] at input s, the position analysis the world itself lacks. The servo
 * takes the drive point's coordinate along the drive at s(t + dt) as its target (deadbeat,
 * as the hinge motor), and the run starts exactly on the profile before t = 0
 * (lo_world_motion_start). */
typedef struct lo_point_servo {
    sx_status (*poses)(const void *ctx, double s, double *q, char *err, size_t errlen);
    const void *ctx;
} lo_point_servo;

typedef struct lo_world {
    const sx_linkage *L;
    sx_odesim_options opt;
    sx_case *law;             /* the drive law, stop and sample grid as a case (drive.c) */
    dWorldID world;
    dJointGroupID rows;       /* the per-step rows (slots, merged guides) */
    dBodyID *body;            /* [body_count]: NULL for the ground and massless blocks */
    lo_joint_kind *kind;      /* [joint_count] */
    dJointID *joint;          /* [joint_count]: the ODE joint or the last step's row */
    dJointFeedback *fb;       /* [joint_count] */
    int *swapped;             /* [joint_count]: body[0] is the ground: attached (body[1], 0) */
    double *angle0;           /* [joint_count]: held relative angle (keep_angle, fixed) */
    /* a massless block b: its pin joint, its guide, the pin's partner body */
    int *pin_of, *guide_of, *partner_of; /* [body_count], -1 */
    double *block_force;      /* [body_count][2]: the loads on a block this step, N */
    double *rate_prev;        /* [load_count]: the dampers' rate before the previous step */
    int rate_history;
    double length_scale;
    double t;                 /* time of the bodies' positions, s */
    long steps;
    double drive_applied;     /* the drive's magnitude of the last step (force, table) */
    long messages_at_create;
    int library_open, broken;
    /* motion mode at a point: the servo (NULL: none), the joint that carries it (the drive
     * body's slider to the ground, or a massless block's guide row), the sign of the drive's
     * direction along that joint's coordinate, the poses at the target */
    const lo_point_servo *servo;
    int servo_joint;
    double servo_sign;
    double servo_rate;        /* the step's target rate of the drive point along the drive */
    double *servo_q;          /* [3 n] */
    /* the state at t = 0: frame poses and rates, q[3 (b - 1) + k] */
    double *q, *qdot;
    int n;                    /* 3 (body_count - 1) */
} lo_world;

/* Build the world (assembled at t = 0) or refuse it; *out NULL on failure. servo: a point
 * drive's servo in motion mode (NULL: motion mode only by a hinge motor). */
sx_status lo_world_create(const sx_linkage *L, const sx_odesim_options *opt,
                          const lo_point_servo *servo, lo_world **out,
                          sx_odesim_linkage_stats *stats, char *err, size_t errlen);
/* The servo's start (odesim/README.md, "the servo"): the
 * bodies at the profile's input s(-MOTION_WARMUP dt) continued before t = 0, the staggered
 * velocities the poses' secants over the step before (the dampers' history the secant
 * before that), MOTION_WARMUP servo steps to t = 0, the step count back to 0. */
#define LO_MOTION_WARMUP 3
sx_status lo_world_motion_start(lo_world *w, double dt, const double *angle_ref, char *err,
                                size_t errlen);
/* The closed-form position analysis of scissor case c as K0's servo (world.c). */
lo_point_servo sx_odesim_scissor_servo(const sx_case *c);
/* Joint k's force on its first member by its second from the last step's feedback (a
 * massless block's pin and guide: through the block), fixed frame, N. */
void lo_joint_force(const lo_world *w, int k, double out[2]);
/* The servo's force along the drive's direction of the last step (on the drive's body by
 * the guide's motor, or on the block's partner by the block's servo row), N. */
double lo_servo_force(const lo_world *w);
void lo_world_destroy(lo_world *w);
/* One step of dt: the rows, the loads, the ODE step; angle_ref[joint] the joints'
 * unwrapped angles at the last row (torsion springs, the motor unwrap near them). */
sx_status lo_world_step_ref(lo_world *w, double dt, const double *angle_ref, char *err,
                            size_t errlen);
/* lo_world_step_ref with the joints' error reduction erp instead of the options' (the stop
 * step's, linkage_run.c). */
sx_status lo_world_step_erp(lo_world *w, double dt, double erp, const double *angle_ref,
                            char *err, size_t errlen);
/* Every ODE body's position, orientation (quat) and velocities from s[body] and the
 * positions' time t; the dampers' history is the caller's (rate_prev). */
void lo_world_restore(lo_world *w, const sx_odesim_body_state *s, double t);
/* The leapfrog start v(-dt/2) = 2 v(0) - v(dt/2) (and the dampers' history). */
sx_status lo_world_stagger(lo_world *w, double dt, const double *angle_ref, char *err,
                           size_t errlen);
/* A joint's two copies of its point for lo_separation: each as its body and its offset
 * from the centre of mass (a block's: its partner's; the ground's: fixed coordinates);
 * a prismatic joint's line body (else -1) and axis. */
typedef struct lo_sep_pair {
    int joint, body[2], line_body;
    double u[2][2], axis[2];
} lo_sep_pair;
/* The pairs of w's joints into out[joint_count]; their count. */
int lo_separation_pairs(const lo_world *w, lo_sep_pair *out);
/* The largest separation of a joint's two copies of its point (a slot's, a guide's pin
 * from its line) in the captured state s[body], m, and its joint. */
double lo_separation(const lo_sep_pair *pairs, int count, const sx_odesim_body_state *s,
                     int *joint);

/* The rate of load k's damper (torsion: angle', spring: d') from the bodies' current
 * velocities; 0 without a damper. */
double lo_damper_rate(const lo_world *w, int k);

/* What a run writes into its result besides the input, drive, energy and reactions: the
 * points marked in point_used (NULL: every point) and, if bodies, every body's row. A
 * scissor case's run (run.c) reads only its scissor points and, with units of their own,
 * the poles' angles; the rest stays 0. */
typedef struct lo_outputs {
    const unsigned char *point_used; /* [point_count] */
    int bodies;
    /* a scissor case's run: each sample row straight into scissor (an empty result of
     * topo), mapped as sx_linkage_scissor_result maps it (point_of, joint_of, guide:
     * sx_linkage_scissor_map); the linkage result then keeps only t, input, drive, energy */
    sx_result *scissor;
    const sx_topology *topo;
    const int *point_of, *joint_of;
    int guide;
    const lo_point_servo *servo; /* motion mode at a point drive (NULL: none) */
    /* a scissor case's run, out: the largest distance of K0's guide point from its line (i_11
     * from the Y axis), m; the error of reading the peak joint force by linear interpolation
     * between two steps (sx_odesim_stats.peak_force_interp), N */
    double *axis_offset, *peak_interp;
    /* a massive K0 (a body of its own, linkage body k0_body, else -1): the largest residual
     * of its equation along the drive, F + m g_y - f_y(on b_1 by K0) - m a_y, per step, N */
    int k0_body;
    double *k0_residual;
} lo_outputs;
/* sx_odesim_linkage_run writing only what outs names (NULL: everything). */
sx_status lo_linkage_run(const sx_linkage *L, const sx_odesim_options *opt,
                         const lo_outputs *outs, sx_linkage_result **out,
                         sx_odesim_linkage_stats *stats, char *err, size_t errlen);

/* A body's frame kinematics at a row instant. */
typedef struct lo_kin {
    double c[2], phi, R[4]; /* centre of mass, angle (unwrapped), rotation (c, -s, s, c) */
    double v[2], omega;     /* of the centre of mass */
    double a[2], alpha;
} lo_kin;
/* A point of body b at local l: position, velocity, acceleration from its kinematics. */
void lo_point_kin(const sx_linkage *L, const lo_kin *k, int b, const double l[2], double out[6]);

#endif
