/* mechanism_linkage_result.h -- the samples of a run of any planar linkage
 * (mechanism/mechanism_linkage.h),
 * whichever model produced them (the general IC solver, an engine): every body's pose,
 * velocity and acceleration, every named point, every joint's reaction, the input and
 * the drive; the general output files; and the scissor-format result (sx_result) of a
 * linkage that sx_linkage_from_case built. One layout, so that compare and benchmark read
 * every model's run the same way. */
#ifndef SX_LINKAGE_RESULT_H
#define SX_LINKAGE_RESULT_H

#include <stddef.h>

#include "mechanism_linkage.h"
#include "mechanism.h"

typedef struct cJSON cJSON;

/* Per body and sample: pose, velocity, acceleration of the centre of mass. */
enum {
    SX_LB_X, SX_LB_Y, SX_LB_PHI,       /* centre of mass (m), body angle (rad) */
    SX_LB_VX, SX_LB_VY, SX_LB_OMEGA,   /* m/s, rad/s */
    SX_LB_AX, SX_LB_AY, SX_LB_ALPHA,   /* m/s^2, rad/s^2 */
    SX_LB_FIELDS
};
/* Per joint and sample: the reaction on body[0] by body[1] at point[0], fixed frame. */
enum { SX_LJ_FX, SX_LJ_FY, SX_LJ_MZ, SX_LJ_FIELDS };

typedef struct sx_linkage_result {
    int body_count, point_count, joint_count; /* as the linkage's (the ground included) */
    size_t rows, capacity;
    double *t;
    double *input;      /* [rows][3]: s, s', s'' */
    double *body;       /* [rows][body_count][SX_LB_FIELDS] (the ground's are zero) */
    double *point;      /* [rows][point_count][SX_HINGE_FIELDS]: x, y, vx, vy, ax, ay */
    double *reaction;   /* [rows][joint_count][SX_LJ_FIELDS] */
    double *drive;      /* [rows]: the drive's magnitude (N or N m; the inverse dynamics'
                           in motion mode), 0 without a drive */
    double *input_force; /* [rows]: Q, the generalized force on the input, every load */
    double *energy;     /* [rows]: kinetic + spring energy - work of the other loads since
                           t = 0, J (constant for an exact solution) */
    size_t mapped[3];   /* body, point, reaction: the length of their anonymous mapping
                           (sx_linkage_result_create, huge pages); 0: malloc'd */
    int last_kinematics; /* 1: body and point hold the last recorded row's only, at row 0
                            (sx_linkage_result_create_last: a consumer took every row as it
                            came); 0: every row's */
} sx_linkage_result;

/* An empty result shaped for L with room for rows samples (zeroed bodies, points and
 * reactions); NULL when out of memory. */
sx_linkage_result *sx_linkage_result_create(const sx_linkage *L, size_t rows);
void sx_linkage_result_destroy(sx_linkage_result *r); /* NULL is a no-op */
/* The same with room for one row of bodies and points (last_kinematics): the other
 * arrays, the reactions included, for rows samples. */
sx_linkage_result *sx_linkage_result_create_last(const sx_linkage *L, size_t rows);
/* The row of body and point that holds sample row's (row, or 0 with last_kinematics). */
static inline size_t sx_linkage_result_kinematics_row(const sx_linkage_result *r, size_t row)
{
    return r->last_kinematics ? 0 : row;
}

static inline double *sx_linkage_result_body(const sx_linkage_result *r, size_t row, int b)
{
    return r->body + (row * (size_t)r->body_count + (size_t)b) * SX_LB_FIELDS;
}
static inline double *sx_linkage_result_point(const sx_linkage_result *r, size_t row, int p)
{
    return r->point + (row * (size_t)r->point_count + (size_t)p) * SX_HINGE_FIELDS;
}
static inline double *sx_linkage_result_reaction(const sx_linkage_result *r, size_t row, int j)
{
    return r->reaction + (row * (size_t)r->joint_count + (size_t)j) * SX_LJ_FIELDS;
}

/* The general output files into dir (which must exist), each written to a temporary file
 * and renamed: bodies.csv (t, then BODY_x, BODY_y, BODY_phi, ..._vx, _vy, _omega, _ax,
 * _ay, _alpha per moving body), points.csv (t, POINT@BODY_x ... per point), reactions.csv
 * (t, JOINT_fx, JOINT_fy, JOINT_mz per joint), input.csv (t, s, s_rate, s_accel, drive,
 * input_force, energy). SX_ERR_NUMERIC when r has no rows. */
sx_status sx_linkage_result_write_csv(const sx_linkage *L, const sx_linkage_result *r,
                                      const char *dir, char *err, size_t errlen);

/* Into a summary object o: "linkage" (path, name, counts, input, drive), "joints" (each
 * joint's peak |(fx, fy)| with its fx, fy, mz, t, row), "peak_force" and "drive" (peak). */
void sx_linkage_summary_add_result(cJSON *o, const sx_linkage *L, const sx_linkage_result *r);

/* Into o the shared "stop" object (sx_summary_stop: theta, omega, delta are the input's s,
 * s', s'' at r's last row) with the same under the input's own names s, s_rate, s_accel;
 * the object, for the caller's further keys. */
cJSON *sx_linkage_summary_stop(cJSON *o, sx_stop_reason reason, double t_stop,
                               const sx_linkage_result *r);

/* A consumer of a run's rows as they come (sx_linkage_options' row_sink): each appended to
 * out as sx_linkage_scissor_result appends it, so that the run needs no bodies and points
 * beyond the row's own (sx_linkage_result_create_last). */
typedef struct sx_linkage_scissor_sink {
    const sx_case *c;
    const sx_topology *topo;
    const sx_linkage *L;
    sx_result *out;
    int *point_of, *joint_of, guide;
    double *hinges, *forces; /* one row's, in the topology's order */
} sx_linkage_scissor_sink;
/* The mapping for out (an empty result of topo, topo of c's units): SX_ERR_INPUT (named in
 * err) when L is not c's linkage, SX_ERR_NOMEM. */
sx_status sx_linkage_scissor_sink_init(sx_linkage_scissor_sink *s, const sx_case *c,
                                       const sx_topology *topo, const sx_linkage *L, sx_result *out,
                                       char *err, size_t errlen);
/* Append lr's row `row` (its bodies and points at sx_linkage_result_kinematics_row) to
 * s->out; the shape of sx_linkage_options' row_sink. */
sx_status sx_linkage_scissor_sink_row(void *s, const sx_linkage_result *lr, size_t row, char *err,
                                      size_t errlen);
void sx_linkage_scissor_sink_free(sx_linkage_scissor_sink *s);

/* Append every row of lr to out (an empty result of topo, topo of c's units):
 * - theta, omega, delta: the input theta_1 and its rates (lr->input);
 * - hinges in the topology's order: each scissor point's x, y, vx, vy, ax, ay from the
 *   first moving body that carries a point of its name (the poles come before K0);
 * - forces by joint name (k_t, i_t2, j_t2, i_11, j_11: the reaction on the joint's first
 *   member, the topology's), prism_x = the K0 guide's fx, drive_force = lr->drive;
 * - the base wrench from them (sx_result_base_from_row);
 * - when the units differ (sx_case_units_equal is 0): theta_t = phi(a_t) - phi(b_t) and
 *   omega_t for t = 2..N (sx_result_unit_angles_enable: trajectory.csv gains the columns).
 * SX_ERR_INPUT when L is not such a linkage (a missing point or joint, named in err),
 * SX_ERR_NOMEM. */
sx_status sx_linkage_scissor_result(const sx_case *c, const sx_topology *topo,
                                    const sx_linkage *L, const sx_linkage_result *lr,
                                    sx_result *out, char *err, size_t errlen);

/* sx_linkage_scissor_result's mapping: point_of[p] the linkage point of topology point p,
 * joint_of[j] the linkage joint of topology joint j, *guide K0's guide joint (prism_x).
 * SX_ERR_INPUT (named in err) when L lacks one. */
sx_status sx_linkage_scissor_map(const sx_topology *topo, const sx_linkage *L, int *point_of,
                                 int *joint_of, int *guide, char *err, size_t errlen);

/* The topology joint (index into topo->joints) of joint lj of a case's linkage, by name;
 * K0's guide, which holds i_11 on K0's line, is i_11's; 0 when there is none (lj < 0). */
int sx_linkage_scissor_joint(const sx_topology *topo, const sx_linkage *L, int lj);

/* The same mapped result written into dir (which must exist) as analytic's
 * trajectory.csv, hinges.csv, forces.csv (sx_result_write), for c's topology. */
sx_status sx_linkage_scissor_write(const sx_case *c, const sx_linkage *L,
                                   const sx_linkage_result *lr, const char *dir, char *err,
                                   size_t errlen);

#endif /* SX_LINKAGE_RESULT_H */
