/* mujocosim.h -- scissor chains and any planar linkage through MuJoCo's C API (libmujoco
 * 2.2.2).
 *
 * Problem: the 1-DOF planar mechanism as a MuJoCo model, a kinematic tree closed by soft
 * equality constraints, with none of the influence-coefficient derivation; the engine's
 * constraint solver finds the motion and the forces.
 *
 * Model (generated MJCF, loaded from a virtual file; mujoco/README.md): a scissor case is
 * its linkage (sx_linkage_from_case: poles a_t, b_t and the slider block K0 as bodies,
 * the hinges and K0's guide as joints), built as any linkage is (sx_mujoco_linkage_run
 * below): the spanning tree of the joint graph as nested bodies with hinge and slide
 * joints, the other revolute joints as `connect` equalities. For the chain:
 *   tree  world -hinge j_11- a_1 -hinge k_1- b_1, a_t -hinge i_t2- b_(t+1) -hinge k_(t+1)-
 *         a_(t+1), world -slide (Y)- K0 -hinge i_11 is a closure- (K0 a 1e-9 kg stand-in
 *         when slider_mass = 0: 2.2.2 refuses a massless moving body; its weight
 *         cancelled);
 *   loops `connect` equalities at j_t2 (t < N) and i_11: 2N + 1 tree DOFs, 2N planar
 *         closure rows, 1 DOF.
 * Each pole: its mass at its centre of mass, its inertia about Z (the out-of-plane
 * values only keep MuJoCo's checks). Loads: the drive, the tip loads, the pivot springs
 * and dampers, all through the passive callback at every evaluation (RK4's stages see
 * them); gravity (opt.gravity).
 *
 * Settings: `tuned` (default): the connects made nearly hard (solimp 0.9999, solref time
 * constant 16 dt with damping ratio 0.7 and refsafe off, body_invweight0 x 1e-7 after
 * loading, the connects' convective term added to efc_aref), Newton at tolerance 1e-14;
 * `defaults`: MuJoCo's own solref/solimp/solver settings, only the timestep and
 * integrator set. Measured effect of each: README.
 *
 * Reading a step: mj_forward at the state of t_n, then the integrator (mj_Euler,
 * mj_RungeKutta(4), or mj_step2 with the model's integrator implicit) advances it. Rows
 * on the sample grid are linear interpolations between step instants. The stop row is a
 * state of its own: one step from the state before the crossing, its size by a cubic
 * Hermite and refined until the input is at its stop to rounding (a step of t_end - t_n
 * likewise). Forces: each connect's efc_force; the tree joints by Newton-Euler from the
 * leaves back to the ground.
 *
 * Sign convention (docs/model.md): the force ON the first member named in the joint BY
 * the second; prism_x the ground's X reaction on K0.
 *
 * Checked against (tests/mujoco): the analytic IC solution and the general IC solver (in
 * the tests only; this module never includes or links analytic/, linkage/ or odesim/), a
 * hand-computed static case.
 */
#ifndef SX_MUJOCOSIM_H
#define SX_MUJOCOSIM_H

#include "mechanism_linkage.h"
#include "mechanism_linkage_result.h"
#include "mechanism.h"

typedef enum sx_mujoco_integrator {
    SX_MUJOCO_RK4 = 0,     /* mjINT_RK4 */
    SX_MUJOCO_EULER = 1,   /* mjINT_EULER: semi-implicit Euler (MuJoCo's default) */
    SX_MUJOCO_IMPLICIT = 2 /* mjINT_IMPLICIT: implicit in velocity */
} sx_mujoco_integrator;

typedef enum sx_mujoco_settings {
    SX_MUJOCO_TUNED = 0,   /* the constraint settings of mujoco/README.md */
    SX_MUJOCO_DEFAULTS = 1 /* what a plain model gets: MuJoCo's defaults */
} sx_mujoco_settings;

/* "rk4", "euler", "implicit"; "tuned", "defaults". Parsers return 0 if unknown. */
const char *sx_mujoco_integrator_name(sx_mujoco_integrator i);
int sx_mujoco_integrator_parse(const char *text, sx_mujoco_integrator *out);
const char *sx_mujoco_settings_name(sx_mujoco_settings s);
int sx_mujoco_settings_parse(const char *text, sx_mujoco_settings *out);

/* Options of a run. Invariants after validation: dt > 0 and finite, enums in range. */
typedef struct sx_mujoco_options {
    double dt;                       /* fixed step, s (default 2.5e-4) */
    sx_mujoco_integrator integrator; /* default rk4 */
    sx_mujoco_settings settings;     /* default tuned */
    double timeconst; /* tuned solref time constant, s; 0 (default):
                         SX_MUJOCO_LINKAGE_TIMECONST_PER_DT * dt. Held fixed over a ladder,
                         it shows what limits RK4 (mujoco/README.md) */
    /* Called about every 0.25 s of wall time with the time reached and the steps taken;
     * NULL (default): none. */
    void (*progress)(void *ctx, double t, long steps);
    void *progress_ctx;
} sx_mujoco_options;

/* The tuned settings (mujoco/README.md says why each; the time constant and the
 * invweight0 factor: SX_MUJOCO_LINKAGE_* below). */
#define SX_MUJOCO_SOLIMP 0.9999         /* dmin = dmax: MuJoCo's ceiling (mjMAXIMP) */
#define SX_MUJOCO_DAMPRATIO 0.7         /* solref damping ratio */
#define SX_MUJOCO_TOLERANCE 1e-14       /* Newton solver tolerance */
#define SX_MUJOCO_ITERATIONS 100        /* Newton iterations at most */
#define SX_MUJOCO_K0_MASS 1e-9          /* kg (and kg m^2): a massless body's stand-in (K0's
                                           when slider_mass = 0), its weight cancelled */

sx_mujoco_options sx_mujoco_default_options(void);

/* SX_ERR_INPUT with a one-line "mujoco: ..." message when out of range. */
sx_status sx_mujoco_options_validate(const sx_mujoco_options *opt, char *err, size_t errlen);

/* The case keys this engine cannot model: SX_ERR_INPUT and one line naming the key and
 * the engine ("mujoco: [drive] mode = motion is not supported by this engine"). Units of
 * their own are modelled (the case's linkage). */
sx_status sx_mujoco_check_case(const sx_case *c, char *err, size_t errlen);

/* The step rule of every fixed-step run on the sample grid (the rule of odesim.h's
 * sx_odesim_dt_check): dt divides the sample interval or is a whole multiple of it, and
 * at most SX_MUJOCO_MAX_STEPS steps up to t_end. SX_ERR_INPUT with "--dt: ...". */
#define SX_MUJOCO_MAX_STEPS 1e9
sx_status sx_mujoco_dt_check(const sx_case *c, double dt, char *err, size_t errlen);

/* "MuJoCo 2.2.2" (the library's own version string). */
const char *sx_mujoco_engine_version(void);

/* Figures of a run, for summary.json and the tests. */
typedef struct sx_mujoco_stats {
    sx_run_stats run;          /* the shared figures (mechanism_run.h): steps are the
                                  integrator steps on the grid, wall_seconds the whole run's
                                  (model build included), us_per_step (CPU) the stepping
                                  loop's, max_separation the largest connect violation
                                  |p1 - p2| over the steps */
    long stop_steps;           /* steps from the saved state that located the stop row */
    double max_solver_iterations; /* largest Newton iteration count of a step */
    long warnings;             /* MuJoCo warnings raised (mjData.warning counts) */
    char version[32];          /* engine version, "MuJoCo 2.2.2" */
} sx_mujoco_stats;

/* Simulate case c (as its linkage, sx_mujoco_linkage_run's model) from t = 0 to the first crossing of theta_stop (located by a step
 * from the state before it, refined to rounding) or t_end, and fill `out` (empty) with one row per sample time
 * t_k = sx_sample_time(c, k) < t_stop plus one at t_stop. Polls sx_interrupted() every
 * step: SX_ERR_INTERRUPTED, "interrupted by signal N at t = T s". A case key the engine
 * does not model is SX_ERR_INPUT (sx_mujoco_check_case); MuJoCo's own errors and a
 * non-finite state are SX_ERR_SOLVER with the step and time. Not thread-safe against
 * another run in the same thread (one at a time per thread). */
sx_status sx_mujoco_run(const sx_case *c, const sx_topology *topo, const sx_mujoco_options *opt,
                        sx_result *out, sx_mujoco_stats *stats, char *err, size_t errlen);

/* The MJCF text of the model sx_mujoco_run loads for case c: its linkage's
 * (sx_linkage_from_case), assembled at theta0 (qpos = 0 there), before the tuning through
 * the API (body_invweight0, the convective term); malloc'ed. NULL on allocation failure
 * or when the run would refuse the case or the options (its message is the run's). */
char *sx_mujoco_mjcf(const sx_case *c, const sx_mujoco_options *opt);

/* One line of the settings as a user would quote them ("tuned rk4 dt 0.00025 ..."). */
void sx_mujoco_settings_line(const sx_mujoco_options *opt, char *buf, size_t len);

/* A closure violated by more than this fraction of the pole length: the run is no
 * motion of the mechanism (MuJoCo's defaults on the paper case: 2.7e5 m). The run is
 * kept (it is what a user of those settings gets) and flagged. */
#define SX_MUJOCO_VIOLATION_WARN 1e-3

/* The warning of a finished run (one line, no "warning:" prefix), "" when its closure
 * violation is below SX_MUJOCO_VIOLATION_WARN of the pole length and MuJoCo raised no
 * warning. */
void sx_mujoco_run_warning(const sx_case *c, const sx_topology *topo, const sx_mujoco_stats *s,
                           char *buf, size_t len);

/* summary.json of a run, shaped like odesim's: tool, model, engine, case, settings,
 * stop, steps, checks, peak_force, joints, drive and base peaks, wall_time_s, warnings
 * (sx_mujoco_run_warning's, if any).
 * NULL on allocation failure. */
struct cJSON;
struct cJSON *sx_mujoco_summary_json(const char *tool, const sx_case *c,
                                     const sx_topology *topo, const sx_mujoco_options *opt,
                                     const sx_mujoco_stats *s, const sx_result *r);

/* ---------------------------------------------------------------- any planar linkage */

/* Simulate linkage L (mechanism/mechanism_linkage.h) with MuJoCo from t = 0 to its stop (the
 * input's stop, located as the scissor run's theta_stop, or t_end) and return the samples
 * in *out (sx_linkage_result_destroy it): one row per sample time of the linkage's grid
 * before the stop, plus the exact stop row. The model (mujoco/README.md, "Any linkage"): the
 * spanning tree of the joint graph from the ground (fixed, then prismatic, then revolute
 * joints, each kind in file order, a massless body's revolute joints last) as MuJoCo
 * bodies with hinge and slide joints, the other revolute joints as connect equalities
 * (tuned: solref 16 dt, invweight0 x 1e-7, the convective term); assembled at the
 * input's value by Newton in the tree's coordinates (the file's poses are guesses), the
 * velocities from the input's rate; every load through the passive callback. Reactions:
 * the connects' efc_force, the tree joints' by Newton-Euler from the leaves back to the
 * ground. input_force: Q for the motion dq/ds ([closures; input] u = [0; 1]). stats: steps, stop, the
 * largest connect violation (max_separation_joint: the linkage joint, -1 without loops),
 * the energy residual of the input.csv column, peaks; k0_residual_max: the largest
 * axial force of a prismatic tree joint (a free slide: a case's K0 equation residual),
 * NaN without one.
 * Refused with one line (SX_ERR_INPUT): [drive] mode = motion, a prismatic or fixed
 * joint that must close a loop, a body not joined to the ground, a tree whose coordinates
 * less the closures are not one degree of freedom, an initial configuration that cannot
 * be assembled; sx_linkage_check's messages; the step rule (sx_mujoco_dt_check). */
/* The connects' solref time constant / dt (the convective term in efc_aref lets the
 * constraint's spring be softer than the former chain builder's 2 dt; mujoco/README.md
 * measures 2, 4, 8, 16, 40, 120 dt). */
#define SX_MUJOCO_LINKAGE_TIMECONST_PER_DT 16.0
/* The body_invweight0 factor after loading (the former chain builder: 1e-4): the
 * connects' regulariser R and with it the compliance error R tc^2 that the longer time
 * constant would let grow (mujoco/README.md: the paper case through its linkage, forces
 * 1.1e-5 of the peak at 1e-4, 1.2e-8 at 1e-7; every linkage of the table as good or
 * better from dt 1e-3 to 1e-4). */
#define SX_MUJOCO_LINKAGE_INVWEIGHT_SCALE 1e-7

/* One line of a linkage run's settings, as sx_mujoco_settings_line. */
void sx_mujoco_linkage_settings_line(const sx_mujoco_options *opt, char *buf, size_t len);

sx_status sx_mujoco_linkage_run(const sx_linkage *L, const sx_mujoco_options *opt,
                                sx_linkage_result **out, sx_mujoco_stats *stats, char *err,
                                size_t errlen);

/* summary.json of a linkage run: tool, model, engine, the linkage's part
 * (sx_linkage_summary_add_result), settings, stop (with s, s_rate, s_accel), steps,
 * checks, wall_time_s, warnings. NULL on allocation failure. */
struct cJSON *sx_mujoco_linkage_summary_json(const char *tool, const sx_linkage *L,
                                             const sx_mujoco_options *opt,
                                             const sx_mujoco_stats *s,
                                             const sx_linkage_result *r);

#endif /* SX_MUJOCOSIM_H */
