/* odesim_internal.h -- private to odesim/: the per-step body snapshots, the ODE library's
 * set-up and guards, the stop step's search, the motion profile. Not installed, not for
 * other modules. */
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

/* The world's ODE world (the benchmark's bare loop, bench_ode.c). */
dWorldID sx_odesim_world_ode(const sx_odesim_world *w);

/* Index of joint i_11 in the topology (forces.csv order). */
static inline int sx_odesim_joint_i11(const sx_topology *topo) { return topo->joint_count - 2; }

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
