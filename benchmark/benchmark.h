/* benchmark.h -- published multibody benchmark problems as linkages
 * (mechanism/mechanism_linkage.h),
 * their reference solutions from independent sources, and their authors' scoring
 * (docs/benchmarks-problems.md: every number below, with its source).
 *
 * The problems:
 * - Andrews' squeezing mechanism (Hairer & Wanner, Solving ODEs II, VII.7; the Bari Test
 *   Set for IVP Solvers, problem "andrews"; deTestSet src/Ex_andrews.f): seven bodies, one
 *   degree of freedom, a spring c0 = 4530 N/m, a motor torque 0.033 N m, no gravity,
 *   t in [0, 0.03] s. Reference: the test set's 27 values at t = 0.03 (PSIDE, 1e-14).
 * - A01, the simple pendulum of the A Coruna / IFToMM multibody benchmark library
 *   (Gonzalez et al., Multibody Syst. Dyn. 16:179, 2006): 1 kg at 1 m, released at rest
 *   from the horizontal (P1 at x = +1 m), gravity 9.81 in -y, 2000 s, 4000 output steps.
 *   Reference: Jacobi elliptic functions (exact).
 * - A02, the N four-bar chain: N parallelogram windows of 2N+1 uniform links of 1 m and
 *   1 kg, N = 40, gravity, 20 s, 400 output steps, B0's x-velocity 1 m/s at t = 0.
 *   Reference: the energy integral of the chain moving as one parallelogram (quadrature).
 * - The double four-bar of the IFToMM library (Exudyn's TestModels/fourBarMechanismIftomm.py):
 *   the N = 2 chain, 10 s. Same reference.
 *
 * Frames and units as mechanism_linkage.h (SI, XOY, angles counter-clockwise). Each builder returns a
 * linkage that passes sx_linkage_check, with every body's pose at t = 0 given
 * (pose_given = 1) from the published initial values, the run's t_end and its output
 * interval (sample_interval) the problem's own. */
#ifndef SX_BENCHMARK_H
#define SX_BENCHMARK_H

#include <stddef.h>

#include "mechanism_linkage.h"
#include "mechanism.h"

/* ------------------------------------------------------------------ problems */

/* Andrews' mechanism. Bodies (index = the test set's K number): 1 crank (beta, about O),
 * 2 coupler (beta + Theta, from F to E), 3 spring triangle (gamma, about B), 4 rod
 * (Phi + delta, G to E), 5 triangle (delta, about A), 6 rod (Omega + epsilon, H to E),
 * 7 triangle (epsilon, about A). Joints: O, F, B, A5, A7, G, H and the three at E:
 * E3 (first member body 3), E4 (body 4), E6 (body 6), each with body 2 second, so that
 * their reactions (force on the first member by body 2, mechanism_linkage.h) are the test set's
 * multipliers (lambda1, lambda2), (lambda3, lambda4), (lambda5, lambda6), in N.
 * Spring "spring" D (body 3) - C (ground), c0 = 4530 N/m, l0 = 0.07785 m; drive: the
 * torque mom = 0.033 N m on the crank at joint O. Input: joint O's angle (beta). */
sx_status sx_benchmark_andrews(sx_linkage **out);

/* The test set's seven angles y(1..7) = beta, Theta, gamma, Phi, delta, Omega, epsilon
 * (partly relative) -> the absolute pose (x, y, phi of the body frame) of bodies 1..7
 * (pose[0] is the ground's, zeros). The builder places the bodies with it at y0. */
void sx_benchmark_andrews_poses(const double angles[7], double pose[8][3]);

/* The inverse, for scoring a run: the test set's 27 quantities (names below) from the
 * bodies' absolute angles phi, angular velocities omega and accelerations alpha (index
 * 1..7, [0] unused) and the reactions (fx, fy) of joints E3, E4, E6: beta = phi1,
 * Theta = phi2 - phi1, gamma = phi3, Phi = phi4 - phi5, delta = phi5, Omega = phi6 - phi7,
 * epsilon = phi7 (rates and accelerations alike), lambda1..6 = the three reactions. */
void sx_benchmark_andrews_quantities(const double phi[8], const double omega[8],
                                     const double alpha[8], const double reaction[3][2],
                                     double y[27]);

/* The number of components of Andrews' state (7 angles, 7 rates, 7 accelerations, 6
 * multipliers) and their names as the test set orders them ("beta" ... "lambda6"). */
#define SX_ANDREWS_COMPONENTS 27
extern const char *const sx_andrews_component_names[SX_ANDREWS_COMPONENTS];
/* The test set's initial values y0 and its reference at t = 0.03 (PSIDE, rtol = atol =
 * 1e-14, Cray C90; Ex_andrews.f andinit, andsoln), as published. */
extern const double sx_andrews_y0[SX_ANDREWS_COMPONENTS];
extern const double sx_andrews_reference[SX_ANDREWS_COMPONENTS];
#define SX_ANDREWS_T_END 0.03

/* An independent reference for Andrews (andrews_ode.c; docs/benchmarks-problems.md): the
 * test set's own equations (Ex_andrews.f andfunc: M(q) q'' = f - G^T lambda, g(q) = 0, in
 * its relative angles, its parameters transcribed separately from the builder's),
 * differentiated twice into [M G^T; G 0] [q''; lambda] = [f; -(d^2 g)(q', q')] and
 * integrated from the test set's y0 by GSL rk8pd at rtol = atol = tolerance. y gets the
 * 27 quantities at t_end (accelerations and multipliers from the same solve), *steps
 * (may be NULL) the steps taken. SX_ERR_INPUT for a tolerance outside [1e-15, 1e-3] or
 * t_end outside [0, 1] s, SX_ERR_NUMERIC when rk8pd or the linear solve fails. */
#define SX_ANDREWS_ODE_TOLERANCE 1e-14 /* the reference's tolerance (docs: its digits) */
sx_status sx_andrews_integrate(double tolerance, double t_end, double y[SX_ANDREWS_COMPONENTS],
                               long *steps);
/* The accelerations q'' and multipliers lambda of that solve at a state (q, q') (14). */
sx_status sx_andrews_accelerations(const double qv[14], double acc[7], double lambda[6]);
/* How well a 27-component state satisfies the test set's equations: position the largest
 * |g_i| (m); velocity, acceleration and dynamics the largest residual of G q' = 0,
 * G q'' + (d^2 g)(q', q') = 0 and M q'' + G^T lambda - f = 0, each row divided by the sum
 * of its terms' magnitudes. */
typedef struct sx_andrews_residual {
    double position, velocity, acceleration, dynamics;
} sx_andrews_residual;
void sx_andrews_residuals(const double y[SX_ANDREWS_COMPONENTS], sx_andrews_residual *out);

/* A01: body "pendulum" (1 kg at its tip, inertia 0) pinned at O = (0, 0); its frame's
 * x axis points from O to P1; input: joint O's angle, 0 at t = 0 (horizontal), at rest. */
sx_status sx_benchmark_pendulum(sx_linkage **out);

/* A02 with `windows` parallelogram windows (1 <= windows <= SX_BENCH_WINDOWS_MAX; the
 * library's N = 40 is SX_BENCH_A02_WINDOWS): cranks "crank0".."crankN" pinned at
 * A_k = (k, 0) and vertical at t = 0, couplers "coupler0".."couplerN-1" from B_k to
 * B_k+1 at y = 1; each a uniform rod of 1 m, 1 kg (I = 1/12 kg m^2 about its centre).
 * Point B0 is crank0's "B" (its tip). Input: joint A0's angle, pi/2 at t = 0, rate -1
 * rad/s (B0 moves at +1 m/s in x). t_end 20 s, 400 output steps. */
#define SX_BENCH_A02_WINDOWS 40
#define SX_BENCH_WINDOWS_MAX 1000
sx_status sx_benchmark_four_bar_chain(int windows, sx_linkage **out);

/* The IFToMM double four-bar: the chain with 2 windows, t_end 10 s (the horizon at which
 * Exudyn prints B0), output every 0.01 s (Exudyn's sensor period). */
sx_status sx_benchmark_double_four_bar(sx_linkage **out);

/* ---------------------------------------------------------------- references */

/* A01's exact solution at time t (closed form, Jacobi elliptic functions, GSL):
 * P1 = (x, y) and its velocity (vx, vy). With theta the angle from the downward
 * vertical, sin(theta/2) = k sn(K - w t | k^2), k = sin(theta0 / 2), w = sqrt(g / L). */
typedef struct sx_bench_pendulum {
    double length, gravity, theta0; /* m, m/s^2, rad from the downward vertical (> 0: +x) */
} sx_bench_pendulum;
sx_bench_pendulum sx_bench_pendulum_a01(void); /* L = 1, g = 9.81, theta0 = pi/2 */
sx_status sx_bench_pendulum_exact(const sx_bench_pendulum *p, double t, double out[4]);

/* The parallelogram chain's motion as one degree of freedom phi (the cranks' common angle
 * from +x): I phi'' = -G cos(phi), I = m L^2 ((N+1)/3 + N), G = m g L ((N+1)/2 + N);
 * reference from the energy integral t(phi) = int_phi^phi0 dpsi / |phi'(psi)| by GSL
 * adaptive quadrature, inverted by Newton's method. */
typedef struct sx_bench_chain {
    int windows;
    double link_length, link_mass, gravity; /* 1 m, 1 kg, 9.81 */
    double phi0, rate0;                     /* pi/2, -1 rad/s */
} sx_bench_chain;
sx_bench_chain sx_bench_chain_a02(int windows);
/* phi and phi' at t; SX_ERR_NUMERIC when the quadrature or the inversion fails, SX_ERR_INPUT
 * for a motion that is not a full rotation (phi' would vanish: not the benchmark's). */
sx_status sx_bench_chain_state(const sx_bench_chain *c, double t, double *phi, double *rate);
/* The times in [0, t_end] at which the chain is horizontal (phi = 0 mod pi: the singular
 * configurations where the mobility jumps from 1 to N+1), in increasing order: at most
 * max of them into times, their number into *count (which may exceed max: then only the
 * first max are written). From the same quadrature. */
sx_status sx_bench_chain_singular_times(const sx_bench_chain *c, double t_end, double *times,
                                        size_t max, size_t *count);
/* B0 = (x, y) and its velocity (vx, vy) at t (B0 = L (cos phi, sin phi)). */
sx_status sx_bench_chain_b0(const sx_bench_chain *c, double t, double out[4]);

/* A reference history on the problem's grid: rows t_k = k * dt, k = 0..steps (steps + 1
 * rows), columns t then the reference variables (A01: x y; A02 and the double four-bar:
 * x y vx vy). *values is allocated (rows * columns doubles, row-major); free() it. */
typedef enum sx_bench_problem {
    SX_BENCH_ANDREWS = 0,
    SX_BENCH_A01 = 1,
    SX_BENCH_A02 = 2,
    SX_BENCH_DOUBLE_FOUR_BAR = 3
} sx_bench_problem;
const char *sx_bench_problem_name(
    sx_bench_problem p); /* "andrews", "A01", "A02", "double_four_bar" */
typedef struct sx_bench_history {
    size_t rows, columns; /* columns includes t */
    double *values;
    const char *const *names; /* columns' names: "t", "x", "y"[, "vx", "vy"] */
} sx_bench_history;
sx_status sx_bench_reference_history(sx_bench_problem p, sx_bench_history *out);
void sx_bench_history_free(sx_bench_history *h); /* NULL-safe; leaves it empty */

/* ------------------------------------------------------------------- scoring */

/* The Bari test set's significant correct digits of one component:
 * -log10(|y - ref| / |ref|) (relative), or -log10|y - ref| where ref = 0; +INFINITY for an
 * exact value, NaN for a NaN. */
double sx_bench_scd_component(double y, double ref);
/* Its score of a run, scd = -log10 max_i |y_i - ref_i| / |ref_i| (= the smallest
 * component's digits), and the mixed measure of deTestSet's printpr (R/functions.R):
 * mescd = min_i -log10(|y_i - ref_i| / (atol/rtol + |ref_i|)). NaN if any y_i is NaN. */
double sx_bench_scd(const double *y, const double *ref, size_t n);
double sx_bench_mescd(const double *y, const double *ref, size_t n, double atol, double rtol);

/* The A Coruna library's error of a run: the largest over the output steps and the
 * reference variables of |x - x_ref| / max(|x_ref|, threshold) (our reading of "measured
 * with N output steps and a threshold value": relative error, the threshold keeping it
 * finite where the reference crosses zero; docs/benchmarks-problems.md). Both histories
 * row-major with the same rows and columns, column 0 the time (not scored; the times must
 * agree to 1e-9 s, else SX_ERR_INPUT with a one-line message in err). out gets the error
 * and the row and column where it is largest (a NaN sample makes the error NaN). */
typedef struct sx_bench_error {
    double error;       /* the problem's error */
    size_t row, column; /* where it is largest */
} sx_bench_error;
sx_status sx_bench_acoruna_error(const sx_bench_history *run, const sx_bench_history *ref,
                                 double threshold, sx_bench_error *out, char *err, size_t errlen);
/* The problem's acceptance levels: low precision 1e-1, high precision 1e-3, threshold
 * 1e-3 (A01 and A02 specifications). */
#define SX_BENCH_ACORUNA_LOW 1e-1
#define SX_BENCH_ACORUNA_HIGH 1e-3
#define SX_BENCH_ACORUNA_THRESHOLD 1e-3
typedef enum sx_bench_acceptance {
    SX_BENCH_FAILED = 0, /* error > low-precision limit (or NaN) */
    SX_BENCH_LOW = 1,    /* <= 1e-1 */
    SX_BENCH_HIGH = 2    /* <= 1e-3 */
} sx_bench_acceptance;
sx_bench_acceptance sx_bench_acoruna_accept(double error);
const char *sx_bench_acceptance_name(sx_bench_acceptance a); /* "failed", "low", "high" */

/* The library's results file: plain text, one line per output step, whitespace-separated
 * columns t then the reference variables in the specification's order, no header (the
 * published A0x_solution_data.txt files are read with MATLAB's load: column 1 t,
 * 2 x, 3 y[, 4 vx, 5 vy]); numbers in "%.16e". Written atomically to dir/name. */
sx_status sx_bench_results_write(const sx_bench_history *h, const char *dir, const char *name,
                                 char *err, size_t errlen);

#endif /* SX_BENCHMARK_H */
