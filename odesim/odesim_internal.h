/* odesim_internal.h -- private to odesim/: the world's layout and the per-step
 * snapshots the run resamples from. Not installed, not for other modules. */
#ifndef SX_ODESIM_INTERNAL_H
#define SX_ODESIM_INTERNAL_H

#include "odesim.h"

#include <ode/ode.h>

/* State of one body at one instant: what the resampling needs. */
typedef struct sx_odesim_body_state {
    double pos[3];  /* centre of mass */
    double axis[3]; /* body X axis (pole direction) in the world */
    double zaxis[3];/* body Z axis in the world (tilt) */
    double lvel[3]; /* linear velocity of the centre of mass */
    double avel[3]; /* angular velocity */
    double quat[4]; /* orientation (to restore a state exactly) */
} sx_odesim_body_state;

struct sx_odesim_world {
    const sx_case *c;
    const sx_topology *topo;
    sx_odesim_options opt;
    dWorldID world;
    dJointGroupID axis_group; /* holds the per-step i_11 axis constraint (massless K0) */
    dBodyID *pole;            /* [pole_count] */
    dBodyID slider;           /* K0, NULL when slider_mass == 0 */
    dJointID *joint;          /* [joint_count] hinges; NULL at i_11 when massless */
    dJointFeedback *feedback; /* [joint_count] */
    dJointID slider_joint;    /* K0 - ground, NULL when massless */
    dJointFeedback slider_feedback;
    dJointID axis_joint;      /* massless: the i_11 axis row of the last step */
    dJointFeedback axis_feedback;
    long steps;
    double t;                 /* time of the bodies' current positions, s */
    /* pivot dampers: each pivot's relative spin before the previous step (omega_(n-3/2)),
     * for the extrapolation to t_n (world.c, pivot_torques); pivot_history 0: none yet */
    double *pivot_omega_prev; /* [units] */
    int pivot_history;
    double drive_applied;     /* force or table mode: F of the last step, N */
    long messages_at_create;
    int ode_initialised;
    int broken; /* an ODE error escaped a step: ODE's state is unusable, leak it */
};

/* Index of joint i_11 in the topology (forces.csv order). */
static inline int sx_odesim_joint_i11(const sx_topology *topo) { return topo->joint_count - 2; }

/* Body-frame X coordinate of a point of `pole`: -l/2 at its start, +l/2 at its end,
 * 0 at the pivot (its centre). */
double sx_odesim_pole_local_x(const sx_case *c, const sx_pole *pole, int point);

/* Body-frame X coordinate of a point on its pole: -l/2 at the start, 0 at the pivot,
 * +l/2 at the end. *pole gets the pole that carries the point in the output. */
void sx_odesim_point_owner(const sx_case *c, const sx_topology *topo, int point, int *pole,
                           double *local_x);

/* Snapshot of every body (poles, then K0 when present) into states[]. */
void sx_odesim_world_capture(const sx_odesim_world *w, sx_odesim_body_state *states);
int sx_odesim_world_body_count(const sx_odesim_world *w);

/* Put the world in a state: every body's position, orientation (its quaternion) and
 * velocities from states[] (snapshot order), the pivot dampers' history pivot_prev[units]
 * (each pivot's spin "before the previous step", world.c's pivot_torques) and the time t of
 * the positions. The step count is kept. For the stop step (run.c). */
void sx_odesim_world_restore(sx_odesim_world *w, const sx_odesim_body_state *states,
                             const double *pivot_prev, double t);

/* One step of dt (sx_odesim_world_step) with the joints' error reduction erp instead of
 * the options' (the stop step's, run.c). */
sx_status sx_odesim_world_step_erp(sx_odesim_world *w, double dt, double erp, char *err,
                                   size_t errlen);

/* Replace every body's velocities by 2 v - v_half, where v_half is the state after a
 * half step dt/2, and restore the positions: the leapfrog start v(-dt/2). */
sx_status sx_odesim_world_stagger(sx_odesim_world *w, double dt, char *err, size_t errlen);

/* Global ODE message counter (all worlds of this thread) and last message. */
long sx_odesim_message_count(void);
const char *sx_odesim_last_message(void);

/* The stop step (odesim/README.md "The stop row"): the stopping quantity (theta, or a
 * linkage's input) crosses its target between two steps a and b of dt. The stop step's
 * length h in (0, dt] by the secant method on value(t_a + h) - target, from the linear
 * interpolation's h (the second trial by Newton's step with the steps' mean rate), at most
 * SX_ODESIM_STOP_TRIALS trials, to |value - target| <= SX_ODESIM_STOP_TOLERANCE. trial(ctx, h,
 * &value) takes the shortened step and its settling steps; on SX_OK the world is left at
 * the converged trial's state, its h in *h and the count in *trials. The error names the
 * quantity with the words in q (reach: "theta_stop =", residual: "theta - theta_stop",
 * unit: " rad"). */
#define SX_ODESIM_STOP_TRIALS 12
#define SX_ODESIM_STOP_TOLERANCE 1e-12
typedef struct sx_odesim_stop_search {
    double dt, target;
    double value_a, value_b, t_a, t_b; /* the quantity and the time at steps a and b */
    const char *reach, *residual, *unit;
} sx_odesim_stop_search;
typedef sx_status (*sx_odesim_stop_trial)(void *ctx, double h, double *value, char *err,
                                          size_t errlen);
sx_status sx_odesim_stop_secant(const sx_odesim_stop_search *q, sx_odesim_stop_trial trial,
                                void *ctx, double *h, int *trials, char *err, size_t errlen);

/* Motion mode: the profile's input at t (sx_motion_eval of the law), continued before t = 0
 * by the same s(u) (the servo's start) and past its end T by the point reflection
 * s(T + u) = 2 stop - s(T - u), C^3 at T where holding the end has a jerk jump
 * (odesim/README.md "the servo"). */
double sx_odesim_motion_input(const sx_case *law, double t);

/* Library start-up (refcounted dInitODE2 + handlers + precision check). */
sx_status sx_odesim_library_open(char *err, size_t errlen);
void sx_odesim_library_close(void);

/* Run fn(arg) under the ODE error/debug handlers' escape: an ODE error inside becomes
 * SX_ERR_SOLVER with its message in err instead of exit()/abort(). */
sx_status sx_odesim_guarded_step(dWorldID world, double dt, int quick, char *err, size_t errlen);

#endif
