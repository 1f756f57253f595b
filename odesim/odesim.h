/* odesim.h -- the scissor chain as a multibody system in the Open Dynamics Engine.
 *
 * Problem: the 1-DOF planar chain of docs/model.md, modelled without any of the
 * influence-coefficient derivation: every pole is a free rigid body and every pair is an
 * ODE joint, and ODE's constraint solver finds the motion and the joint forces.
 *
 * The world is the case's linkage (sx_linkage_from_case) on the linkage's world
 * (odesim_linkage.h, odesim/README.md "The world"), the same for equal units and units of
 * their own. Bodies (SI units, fixed frame XOY with Z out of the plane): 2N poles, mass m,
 * centre of mass at the rod's middle (k_t for equal halves), body X axis along the pole
 * (a_t from j_t1 to i_t2 at +theta/2, b_t from i_t1 to j_t2 at -theta/2), inertia
 * m (l^2/12 + r^2/4) about Z (docs/model.md). With slider_mass > 0 a K0 body as well.
 * Joints (axis Z): hinges at the N pivots k_t (a_t, b_t), the 2(N-1) shared end hinges
 * (i_t2: a_t, b_(t+1); j_t2: b_t, a_(t+1)), j_11 (a_1 to the ground) and i_11 (b_1 to K0).
 * K0: slider_mass > 0 -> a slider joint K0-ground along Y; slider_mass = 0 -> no K0
 * body (a slide block merged into b_1): one bilateral constraint row holds b_1's point
 * i_11 on the line x = 0 (see odesim/README.md: a contact joint's first friction
 * direction, the guide's normal with infinite friction, its normal row disabled), and F
 * acts on b_1 at i_11.
 * Loads every step: F along +Y on K0 (or on b_1 at i_11), P_i at i_N2 on a_N, P_j at
 * j_N2 on b_N; gravity by the world; the pivot springs and dampers by hinge torques on
 * k_t; in motion mode a servo on K0's height instead of F (odesim/README.md).
 * No friction. Initial body velocities from omega0 and the
 * closed-form geometry (velocity of each centre of mass; angular velocity +-omega/2).
 *
 * Time integration: dWorldStep (default) or dWorldQuickStep at a fixed step dt. ODE's
 * step is semi-implicit Euler, which is the leapfrog (Stormer-Verlet) scheme read with
 * staggered velocities: positions x_n at t_n = n dt, body velocities after step n at
 * t_n + dt/2, and the joint feedback of step n (the impulse over the step / dt) at t_n.
 * The run starts the stagger with a half step (odesim/README.md) and reports every
 * quantity at t_n: velocities as the mean of the velocities before and after step n,
 * accelerations as their difference / dt, forces from step n's feedback; rows on the
 * sample grid are linear interpolations between step instants (2nd order overall).
 * The accelerations and forces of steps 0-2 (a solver warm-up transient) are
 * extrapolated from steps 3-4; motion mode instead starts 3 steps before t = 0 along
 * the profile and reads every step.
 *
 * Sign convention (docs/model.md): the force exerted ON the first member named in the joint
 * BY the second (sx_joint.first / .second); prism_x is the ground's X reaction on K0.
 *
 * Checked against (tests/odesim): joint separation and i_11's distance from the Y
 * axis, the K0 equation F - m_K0 a_y, statics of the static-equilibrium case, the energy
 * balance, determinism, self-convergence in dt; and, in the compare module and
 * odesim/README.md, the analytic IC solver (which this module never includes or links).
 */
#ifndef SX_ODESIM_H
#define SX_ODESIM_H

#include "mechanism.h"

/* Which ODE stepper advances the world. */
typedef enum sx_odesim_stepper {
    SX_ODESIM_STEPPER_WORLD = 0, /* dWorldStep: direct (Dantzig LCP / LDL^T) solve */
    SX_ODESIM_STEPPER_QUICK = 1  /* dWorldQuickStep: iterative SOR, inexact in loops */
} sx_odesim_stepper;

const char *sx_odesim_stepper_name(sx_odesim_stepper s);
/* Parse "world" or "quick"; returns 0 if unknown. */
int sx_odesim_stepper_parse(const char *text, sx_odesim_stepper *out);

/* Settings of the ODE model. Invariants after validation: dt > 0, 0 <= erp <= 1,
 * cfm finite (< 0 = automatic), quick_iterations >= 1, all finite. */
typedef struct sx_odesim_options {
    double dt;                 /* fixed step, s (default 1e-4) */
    sx_odesim_stepper stepper; /* default world */
    double erp;                /* error reduction parameter (see odesim/README.md) */
    double cfm;                /* constraint force mixing, world-wide; < 0: automatic,
                                  SX_ODESIM_CFM_PER_DT * dt (odesim/README.md) */
    int quick_iterations;      /* SOR iterations of dWorldQuickStep */
    /* Called about every 0.25 s of wall time during a run with the time reached and the
     * steps taken (a progress display); NULL (default): none. */
    void (*progress)(void *ctx, double t, long steps);
    void *progress_ctx;
} sx_odesim_options;

/* The automatic CFM per second of step: CFM/dt must stay above ~1e-9 or dWorldStep's
 * factorization of the (redundant) planar-hinge constraints breaks down, and the CFM
 * slip costs accuracy in proportion to CFM/dt (measured, odesim/README.md). */
#define SX_ODESIM_CFM_PER_DT 1e-8

/* Defaults: dt 1e-4 s, dWorldStep, ERP 1 and automatic CFM, chosen by measurement. */
sx_odesim_options sx_odesim_default_options(void);

/* The CFM actually used: opt->cfm, or SX_ODESIM_CFM_PER_DT * dt when opt->cfm < 0. */
double sx_odesim_effective_cfm(const sx_odesim_options *opt, double dt);

/* Check the options; SX_ERR_INPUT with a one-line message when out of range. */
sx_status sx_odesim_options_validate(const sx_odesim_options *opt, char *err, size_t errlen);

/* ----------------------------------------------------------- the world, step by step */

/* A built ODE world of the chain (opaque). Not thread-safe: one thread at a time. */
typedef struct sx_odesim_world sx_odesim_world;

/* Build the world for case c at configuration theta with dtheta/dt = omega (bodies on
 * the closed-form geometry, velocities from omega). Checks that ODE is the
 * double-precision build. */
sx_status sx_odesim_world_create(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 sx_odesim_world **out, char *err, size_t errlen);
void sx_odesim_world_destroy(sx_odesim_world *w); /* NULL is a no-op */

/* Apply the loads and take one step of dt. A non-finite body state or an ODE error is
 * SX_ERR_SOLVER with the step count and time in err. */
sx_status sx_odesim_world_step(sx_odesim_world *w, double dt, char *err, size_t errlen);

/* Joint forces of the last step's feedback in the docs/model.md convention
 * (force_row[joint_count][2]) and the ground's X reaction on K0. Belong to the instant
 * at the start of that step. The feedback of the very first step from a state built
 * by sx_odesim_world_create lacks the velocity-dependent (centripetal) part. */
void sx_odesim_world_forces(const sx_odesim_world *w, double *force_row, double *prism_x);

/* The drive force on K0 along +Y of the last step, N: F(t_n) in force and table mode,
 * the servo's reaction from its joint feedback in motion mode (the impulse of the step
 * over dt, belonging to t_n like every feedback). */
double sx_odesim_world_drive_force(const sx_odesim_world *w);

/* dtheta/dt from the bodies' current angular velocities (those of the last step). */
double sx_odesim_world_omega(const sx_odesim_world *w);

/* Number of steps taken and ODE messages (warnings) received since creation. */
long sx_odesim_world_steps(const sx_odesim_world *w);
long sx_odesim_world_messages(const sx_odesim_world *w);

/* Joint forces (force_row[joint_count][2], docs/model.md convention) and prism_x of the state
 * (theta, omega) at t = 0, as a run would write them: a world at that state, the
 * leapfrog start, WARMUP + 2 steps of opt->dt, the feedback extrapolated back to the
 * state (O(dt^2); odesim/README.md). *delta gets dtheta/dt^2 likewise (may be NULL). */
sx_status sx_odesim_probe_forces(const sx_case *c, const sx_topology *topo,
                                 const sx_odesim_options *opt, double theta, double omega,
                                 double *force_row, double *prism_x, double *delta, char *err,
                                 size_t errlen);

/* ----------------------------------------------------------- a whole run */

/* Figures of a run, for summary.json and the tests. */
typedef struct sx_odesim_stats {
    sx_run_stats run;       /* the shared figures (mechanism_run.h): steps are the ODE steps
                               taken (incl. the start half step), wall_seconds and
                               us_per_step (CPU, whole harness) the whole run's,
                               max_separation the largest hinge separation over all steps,
                               k0_residual_max 0 for a massless K0 */
    double max_axis_offset; /* max |x| of i_11 (point on b_1, or K0), m */
    double max_z;           /* max |z| of any body's centre of mass, m */
    double max_tilt;        /* max angle of any body's Z axis from world Z, rad */
    double peak_force_interp; /* the error of reading run.peak_force by linear interpolation
                                 between two steps: f (1 - f)/2 times the steps' second
                                 difference (0 on a step), N; odesim/README.md */
    long messages;          /* ODE messages (warnings) received */
    char last_message[256]; /* the last one, "" if none */
    /* The stop row (odesim/README.md "The stop row"): stop_exact 1 when it is the state of
     * the stop step at theta_stop's crossing, 0 when interpolated between two steps (the
     * stop at t_end or at the motion's end, a crossing within the warm-up steps); the stop
     * step's length (s), the shortened steps tried (counted in run.steps), and the
     * |theta - theta_stop| reached (rad). */
    int stop_exact;
    double stop_step;
    int stop_trials;
    double stop_theta_residual;
} sx_odesim_stats;

/* The run polls sx_interrupted() every step: a SIGINT/SIGTERM (once the CLI installed
 * the handler) ends it with SX_ERR_INTERRUPTED, "interrupted by signal N at t = T s". */
/* Simulate case c from t = 0 to the first crossing of theta_stop (either direction; the
 * stop row the model's state there, odesim/README.md "The stop row") or t_end, and fill
 * `out` (empty) with
 * one row per sample time t_k = sx_sample_time(c, k) < t_stop plus one at t_stop. */
sx_status sx_odesim_run(const sx_case *c, const sx_topology *topo,
                        const sx_odesim_options *opt, sx_result *out, sx_odesim_stats *stats,
                        char *err, size_t errlen);

/* ----------------------------------------------------------- step rule and run health */

/* The fixed-step rule of every run on the sample grid (`ode` and compare's ladders):
 * dt divides the sample interval into whole steps or is a whole multiple of it (the
 * sample instants k * interval fall on a fixed pattern of step instants), and the run
 * needs at most SX_ODESIM_MAX_STEPS steps up to t_end. SX_ERR_INPUT with a one-line
 * "--dt: ..." message otherwise (the step count in it). */
#define SX_ODESIM_MAX_STEPS 1e9
sx_status sx_odesim_dt_check(const sx_case *c, double dt, char *err, size_t errlen);

/* The health limits of a finished run, from its joint separation (relative to the pole
 * length) and its energy residual. Both fall as dt^2 (leapfrog; paper case: 1.4e-5 m
 * and 3.1e-4 at dt = 1e-3, 1.5e-3 m and 0.034 at dt = 1e-2, 0.28 m and 0.97 at dt =
 * 0.5). Above WARN the run is flagged; above LIMIT it is not a result (the peak force
 * of the paper case is 67 N at dt = 0.5 against 8885 N): `ode` refuses to write it. */
#define SX_ODESIM_SEPARATION_WARN 1e-3  /* joint separation / pole length */
#define SX_ODESIM_ENERGY_WARN 1e-2      /* relative energy residual */
#define SX_ODESIM_SEPARATION_LIMIT 1e-2 /* joint separation / pole length */
#define SX_ODESIM_ENERGY_LIMIT 5e-2     /* relative energy residual */

typedef enum sx_odesim_health {
    SX_ODESIM_HEALTH_OK = 0,      /* below both warning levels */
    SX_ODESIM_HEALTH_WARN = 1,    /* a figure above its warning level */
    SX_ODESIM_HEALTH_HOPELESS = 2 /* a figure above its hard limit */
} sx_odesim_health;

/* Judge a finished run. msg gets the figures against their levels (one line, no
 * "warning:" prefix, "" when OK). The step to use instead: sx_odesim_suggest_dt. */
sx_odesim_health sx_odesim_health_check(const sx_case *c, const sx_odesim_options *opt,
                                        const sx_odesim_stats *s, char *msg, size_t msglen);

/* The peak-force error of a run, estimated from a second run at the next step >= 2 dt
 * that the step rule takes (r = coarse_dt / dt, 2 unless the rule forbids it): each
 * run's peak read on the quadratic through the three steps around it (Q = peak_force -
 * peak_force_interp), then Richardson for order 2, P_ex = Q + (Q - Q_coarse)/(r^2 - 1),
 * and error = peak_force - P_ex (odesim/README.md "Peak-force error": within a factor
 * 1.5 of the true error on the paper case from dt 1e-4 to 5e-3). Above
 * SX_ODESIM_FORCE_ERROR_WARN of the peak `ode` warns. */
#define SX_ODESIM_FORCE_ERROR_WARN 1e-2
typedef struct sx_odesim_force_error {
    int estimated;            /* 1: the figures hold; 0: see note */
    double dt, coarse_dt;     /* the two runs' steps, s */
    double peak_force;        /* this run's, N */
    double coarse_peak_force; /* the coarse run's, N */
    double peak_extrapolated; /* P_ex, N */
    double error;             /* peak_force - P_ex, N */
    double rel_error;         /* |error| / max(|P_ex|, peak_force) */
    int reliable;             /* both runs below the health warning levels (else the two
                                 are too far from the asymptotic range to trust it) */
    char note[256];           /* why not estimated ("" when estimated) */
} sx_odesim_force_error;

/* Estimate run s's (made with opt) peak-force error: one more run at coarse_dt (its
 * progress callback off). SX_OK with fe->estimated = 0 and fe->note when the coarse run
 * fails; SX_ERR_INTERRUPTED / SX_ERR_NOMEM passed on. */
sx_status sx_odesim_force_error_estimate(const sx_case *c, const sx_topology *topo,
                                         const sx_odesim_options *opt, const sx_odesim_stats *s,
                                         sx_odesim_force_error *fe, char *err, size_t errlen);

/* A step to use instead of opt->dt: the largest rung h 2^k (h the sample interval) below
 * opt->dt whose run is healthy and whose peak-force estimate (against the rung above it)
 * is under 1 %, found by running the rungs downwards (their cost is at most twice the
 * run at the answer's step); *at_ok its estimate. *dt_ok = NaN when no rung down to
 * opt->dt / 65536 qualifies. Each rung's verdict depends on that rung alone, so the
 * suggestion is monotonic (non-decreasing) in opt->dt. s is the run at opt->dt (reused
 * when it is the rung above). */
sx_status sx_odesim_suggest_dt(const sx_case *c, const sx_topology *topo,
                               const sx_odesim_options *opt, const sx_odesim_stats *s,
                               double *dt_ok, sx_odesim_force_error *at_ok, char *err,
                               size_t errlen);

/* summary.json of a run (odesim/summary.c), the one builder of every command: tool,
 * model, case (without the analytic solver's integrator settings), settings, stop (with
 * the stop row's index), steps (taken, rows, us_per_step), checks (health figures),
 * peak_force, joints (per-joint peaks), wall_time_s (solve), warnings (the health
 * warning, if any). r is the run's result. NULL on allocation failure. */
struct cJSON;
struct cJSON *sx_odesim_summary_json(const char *tool, const sx_case *c,
                                     const sx_topology *topo, const sx_odesim_options *opt,
                                     const sx_odesim_stats *s, const sx_result *r,
                                     const char *warning);

/* summary.json's "force_error" object, replacing the builder's "not estimated" one: the
 * same keys in every ODE summary (estimated, method, dt, coarse_dt, peak_force,
 * coarse_peak_force, peak_extrapolated, error, rel_error, reliable, warn_above, note,
 * suggested_dt, suggested_dt_rel_error; null where not estimated or none suggested,
 * dt_ok NaN). */
void sx_odesim_summary_force_error(struct cJSON *summary, const sx_odesim_force_error *fe,
                                   double dt_ok, const sx_odesim_force_error *at_ok);

/* Any linkage (mechanism/mechanism_linkage.h) in ODE: odesim_linkage.h, sx_odesim_linkage_run. */

#endif /* SX_ODESIM_H */
