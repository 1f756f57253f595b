/* mechanism_linkage_scissor.h -- the scissor chain of a case file as a planar linkage
 * (mechanism_linkage.h), with units of their own ([unit.T], docs/model.md "Units of their own").
 *
 * Bodies: the ground (0), a_1, b_1, a_2, b_2, ..., a_N, b_N (sx_topology's pole order,
 * body = pole index + 1), then the slide block K0. A pole's frame has its origin at the
 * pivot k_t and its x axis along the pole (a_t: from j_t1 to i_t2; b_t: from i_t1 to
 * j_t2), so its angle is the pole angle of docs/model.md; its points are named as the
 * scissor points it carries (a_t: j_t1, k_t, i_t2; b_t: i_t1, k_t, j_t2, with the shared
 * hinges under the name of the unit on their left: j_11 or j_(t-1)2, ...). K0's frame is at
 * i_11; the ground has j_11 and O, both at the origin.
 * Joints: the topology's revolute joints in forces.csv order and with its first/second
 * members (k_t: a_t, b_t; i_t2: a_t, b_(t+1); j_t2: b_t, a_(t+1); i_11: b_1, K0; j_11: a_1,
 * ground), so that a reaction is the force on the same member as in forces.csv; then
 * K0_guide, the prismatic pair of K0 on the Y axis with K0's angle held (prism_x is its fx).
 * Input: joint k_1's angle phi(a_1) - phi(b_1) = theta_1. */
#ifndef SX_LINKAGE_SCISSOR_H
#define SX_LINKAGE_SCISSOR_H

#include <stddef.h>

#include "mechanism_linkage.h"
#include "mechanism.h"

/* Name of the K0 guide joint (the last joint). */
#define SX_SCISSOR_GUIDE_JOINT "K0_guide"

/* Body index of pole a_t / b_t (pole index + 1) and of K0 in a linkage built by
 * sx_linkage_from_case. */
static inline int sx_scissor_body_pole(int unit, sx_pole_family family)
{
    return 1 + sx_pole_index(unit, family);
}
static inline int sx_scissor_body_slider(int units) { return 1 + 2 * units; }

/* The chain's configuration at theta_1 = theta (position analysis in closed form, one
 * triangle per unit): pose[t-1][0..2] of a_t and of b_t (x, y of the pivot k_t, pole
 * angle) and theta_t (unit t's angle, phi(a_t) - phi(b_t)) for t = 1..N. Unit t + 1's
 * left triangle (a_left, b_left of unit t+1 and the hinge line i_t2 j_t2) gives
 * cos theta_(t+1) = (a_left^2 + b_left^2 - |i_t2 j_t2|^2) / (2 a_left b_left); equal
 * units give the closed form of docs/model.md exactly (sx_reference_point). A unit whose
 * triangle does not close (|i_t2 j_t2| outside (|a_left - b_left|, a_left + b_left)) is
 * SX_ERR_SINGULAR with "[unit.T]: the chain cannot close at theta_1 = ..." in err and
 * *bad_unit = T (bad_unit may be NULL). Arrays of N entries each; any may be NULL. */
sx_status sx_scissor_configuration(const sx_case *c, double theta, double (*pose_a)[3],
                                   double (*pose_b)[3], double *theta_unit, int *bad_unit,
                                   char *err, size_t errlen);

/* The unit nearest to closing flat at theta_1 = theta (its angle theta_t nearest 0 or
 * pi; the unit whose triangle does not close when the chain cannot be assembled there),
 * with its angle in *angle (NaN when it does not close): what a singular configuration
 * of the chain's run is about (docs/model.md, "A chain that cannot close"). */
int sx_scissor_flattest_unit(const sx_case *c, double theta, double *angle);

/* Every body's frame pose of the case's linkage (the layout above: a_1, b_1, ..., a_N, b_N,
 * K0) at theta_1 = theta: q[3 (b - 1) + k] = x, y, angle of body b (K0 at i_11, angle 0),
 * from sx_scissor_configuration (its SX_ERR_SINGULAR and message when the chain cannot
 * close). The position analysis of a run that prescribes theta_1 (ODE's K0 servo). */
sx_status sx_scissor_linkage_poses(const sx_case *c, double theta, double *q, char *err,
                                   size_t errlen);

/* The linkage of a scissor case (layout above): bodies with the units' masses and
 * inertias, the initial poses assembled at [initial] theta (sx_scissor_configuration),
 * the drive as a point force on K0 at i_11 along +Y (force, table or motion as the case
 * says), tip loads at i_N2 (on a_N) and j_N2 (on b_N), torsion springs-dampers at every
 * pivot, gravity, the input theta_1 with its rate and stop, the run control. *out is
 * owned by the caller (sx_linkage_destroy). SX_ERR_INPUT (a chain that cannot close at
 * theta0, naming the unit), SX_ERR_NOMEM; one line in err. */
sx_status sx_linkage_from_case(const sx_case *c, sx_linkage **out, char *err, size_t errlen);

#endif /* SX_LINKAGE_SCISSOR_H */
