/* mechanism_linkage.h -- the shared description of any planar linkage of rigid bodies with one
 * degree of freedom: bodies (mass properties, named points), joints (revolute,
 * prismatic, fixed), one input coordinate, loads and a drive (docs/linkage.md).
 *
 * It is what every model reads for a general mechanism: the general IC solver
 * (linkage/), and the engines once they build from it. The scissor chain is one linkage
 * among others (sx_linkage_from_case, linkage_scissor.c). This header holds only the
 * description and its construction; reading a linkage file is linkage_read.c.
 *
 * Frames and conventions (docs/linkage.md):
 * - XOY plane, Z out of it; SI units, angles in rad, counter-clockwise positive.
 * - Body 0 is the ground (the fixed frame): its points are given in fixed coordinates.
 * - A body's pose is its frame's origin (x, y) and angle phi in the fixed frame; a point
 *   of the body at local p is at (x, y) + R(phi) p.
 * - A joint joins body[0] (its first member) and body[1] (its second). Its reaction is
 *   the force (fx, fy, fixed frame) and moment mz ON the first member BY the second, at
 *   the joint's point (point[0]), as for the scissor chain (docs/model.md).
 * - A revolute joint's angle is phi(body[0]) - phi(body[1]); a prismatic joint's slide is
 *   the position of point[0] along the line (point[1], axis) of body[1].
 */
#ifndef SX_LINKAGE_H
#define SX_LINKAGE_H

#include <stddef.h>

#include "mechanism.h"

#define SX_LINK_NAMELEN 32
#define SX_LINK_GROUND 0 /* body index of the ground */

/* The largest linkage a file or builder may describe (counts of each kind). */
#define SX_LINK_BODIES_MAX (2 * SX_UNITS_MAX + 2)
#define SX_LINK_ITEMS_MAX (8 * SX_UNITS_MAX + 16)

typedef struct sx_link_body {
    char name[SX_LINK_NAMELEN];
    double mass;      /* kg, >= 0 (0: massless, e.g. the paper's slide block K0) */
    double inertia;   /* kg m^2 about the centre of mass, >= 0 */
    double com[2];    /* centre of mass in the body frame */
    double pose[3];   /* x, y, phi of the body frame at t = 0 (a guess when the position
                         analysis assembles the mechanism from the input's value) */
    int pose_given;   /* 1 when the file gave the pose */
} sx_link_body;

typedef struct sx_link_point {
    char name[SX_LINK_NAMELEN];
    int body;         /* owning body (0: a ground point, local = fixed coordinates) */
    double local[2];  /* position in the body frame */
} sx_link_point;

typedef enum sx_link_joint_type {
    SX_LINK_REVOLUTE = 0,  /* point[0] of body[0] on point[1] of body[1]: 2 equations */
    SX_LINK_PRISMATIC = 1, /* point[0] on the line through point[1] along axis (body[1]'s
                              frame): 1 equation, 2 with keep_angle */
    SX_LINK_FIXED = 2      /* the two frames welded: 3 equations */
} sx_link_joint_type;

typedef struct sx_link_joint {
    char name[SX_LINK_NAMELEN];
    sx_link_joint_type type;
    int body[2];      /* first, second member (body indices) */
    int point[2];     /* point indices: point[k] belongs to body[k] */
    double axis[2];   /* prismatic: unit direction of the line in body[1]'s frame */
    int keep_angle;   /* prismatic: 1 = relative angle fixed (a slide block), 0 = pin in slot */
    double angle;     /* prismatic with keep_angle, fixed: phi(body[0]) - phi(body[1]) held;
                         NaN = the value of the initial poses */
} sx_link_joint;

/* Which coordinate is the input (the one degree of freedom). */
typedef enum sx_link_input_kind {
    SX_INPUT_JOINT_ANGLE = 0, /* a revolute joint's angle phi(body[0]) - phi(body[1]) */
    SX_INPUT_JOINT_SLIDE = 1, /* a prismatic joint's slide */
    SX_INPUT_BODY_ANGLE = 2   /* a body's angle phi in the fixed frame */
} sx_link_input_kind;

typedef struct sx_link_input {
    sx_link_input_kind kind;
    int index;        /* the joint (angle, slide) or the body (body angle) */
    double value;     /* q at t = 0 (rad or m) */
    double rate;      /* dq/dt at t = 0 */
    double stop;      /* the run stops where q crosses it (NaN: no such stop) */
} sx_link_input;

typedef enum sx_link_load_type {
    SX_LOAD_POINT_FORCE = 0, /* constant force (value[0], value[1]), fixed frame, at point[0] */
    SX_LOAD_BODY_TORQUE = 1, /* constant torque value[0] on body */
    SX_LOAD_TORSION = 2,     /* revolute joint: torque on body[0] by body[1]
                                tau = -stiffness (angle - free_value) - damping angle', -tau
                                on body[1] */
    SX_LOAD_SPRING = 3       /* point[0], point[1]: tension T = stiffness (d - free_value) +
                                damping d' pulls the two points together (d: distance) */
} sx_link_load_type;

typedef struct sx_link_load {
    char name[SX_LINK_NAMELEN];
    sx_link_load_type type;
    int point[2];     /* point force: point[0]; spring: both */
    int body;         /* body torque */
    int joint;        /* torsion */
    double value[2];  /* force (fx, fy) or torque (value[0]) */
    double stiffness, free_value, damping;
} sx_link_load;

/* Where the drive acts; its magnitude comes from the drive law (mode). */
typedef enum sx_link_drive_site {
    SX_DRIVE_SITE_NONE = 0,
    SX_DRIVE_SITE_POINT = 1, /* a force magnitude * direction (fixed frame) at point */
    SX_DRIVE_SITE_JOINT = 2,       /* a revolute joint's torque on body[0] by body[1] (-it on
                                 body[1]), or a prismatic joint's force along its axis on
                                 body[0] (-it on body[1]) */
    SX_DRIVE_SITE_BODY = 3  /* a torque on body */
} sx_link_drive_site;

typedef struct sx_link_drive {
    sx_link_drive_site site;
    int point, joint, body;
    double direction[2];      /* point force: unit direction, fixed frame */
    sx_drive_mode mode;       /* force: constant magnitude; table: F(t) piecewise linear
                                 (held outside); motion: the input follows the profile from
                                 input.value to input.stop in motion_time, and the
                                 magnitude is the inverse dynamics' */
    double magnitude;         /* force mode, N or N m */
    int table_rows;
    double *table_t, *table_f; /* owned (table mode) */
    char table_path[512];
    sx_motion_profile profile;
    double motion_time;
} sx_link_drive;

typedef struct sx_linkage {
    char path[512];           /* the file it came from ("" when built), for messages */
    char name[64];
    int body_count, point_count, joint_count, load_count;
    sx_link_body *bodies;     /* bodies[0] is the ground */
    sx_link_point *points;
    sx_link_joint *joints;
    sx_link_load *loads;
    sx_link_input input;
    sx_link_drive drive;
    double gravity[2];        /* on every body's centre of mass */
    /* run control, as a case file's [run] */
    double t_end;             /* > 0 */
    double sample_interval;   /* > 0, default 0.001 s */
    double tolerance;         /* the integrator's tolerance, default 1e-12 */
    int capacity[4];          /* private: allocated bodies, points, joints, loads */
} sx_linkage;

/* A linkage with only the ground, gravity 0, the run defaults; NULL when out of memory. */
sx_linkage *sx_linkage_create(const char *name);
void sx_linkage_destroy(sx_linkage *L); /* NULL is a no-op */

/* Add a body / a point / a joint / a load; each returns its index, or -1 when out of
 * memory or over SX_LINK_*_MAX. Names are copied (truncated to SX_LINK_NAMELEN - 1);
 * sx_linkage_check refuses duplicates. */
int sx_linkage_add_body(sx_linkage *L, const char *name, double mass, double inertia,
                        double com_x, double com_y);
int sx_linkage_add_point(sx_linkage *L, int body, const char *name, double x, double y);
int sx_linkage_add_revolute(sx_linkage *L, const char *name, int point_first,
                            int point_second);
int sx_linkage_add_prismatic(sx_linkage *L, const char *name, int point_first,
                             int point_second, double axis_x, double axis_y, int keep_angle);
int sx_linkage_add_load(sx_linkage *L, const sx_link_load *load);

/* Index of the body / joint of that name, of body's point of that name; -1 if none. */
int sx_linkage_find_body(const sx_linkage *L, const char *name);
int sx_linkage_find_point(const sx_linkage *L, int body, const char *name);
int sx_linkage_find_joint(const sx_linkage *L, const char *name);

/* The structural checks: unique names, valid indices, finite values, mass and inertia
 * >= 0, unit axes, an input of the right kind, a drive site that exists. One line in err
 * ("LINKAGE: joint 'A': ...") and SX_ERR_INPUT on the first problem. The degree-of-freedom
 * count and the assembly are the solver's (they need the constraint Jacobian). */
sx_status sx_linkage_check(const sx_linkage *L, char *err, size_t errlen);

/* The drive law, the input's start, rate and stop, and the run control of L as a case (c
 * overwritten from sx_case_default), so that every model reads a linkage's drive and grid
 * through the case's functions (sx_drive_force, sx_motion_eval, sx_sample_time,
 * sx_run_crossed, sx_fixed_step_check). SX_ERR_INPUT when the force table has more rows
 * than a case holds (SX_FORCE_TABLE_MAX), in err. */
sx_status sx_linkage_drive_case(const sx_linkage *L, sx_case *c, char *err, size_t errlen);

/* Equations a joint contributes: revolute 2, prismatic 1 (2 with keep_angle), fixed 3. */
int sx_link_joint_equations(const sx_link_joint *j);

/* ---------------------------------------------------------------- linkage_read.c */

/* Read a linkage file (docs/linkage.md) into a new linkage (*out; sx_linkage_destroy it).
 * On failure *out is NULL and err holds one line: SX_ERR_INPUT for bad content
 * ("FILE:LINE: key: what was expected", the value echoed, "did you mean" for a misspelled
 * key, section, body, point or joint; then sx_linkage_check's structural messages),
 * SX_ERR_IO for a file that cannot be read. The degree-of-freedom count and the assembly
 * are the solver's. */
sx_status sx_linkage_read(const char *path, sx_linkage **out, char *err, size_t errlen);
/* The same from text in memory (len bytes, need not be NUL-terminated); name is used in
 * messages and as the folder of a relative force table. For tests and fuzzing. */
sx_status sx_linkage_parse_text(const char *name, const char *text, size_t len,
                                sx_linkage **out, char *err, size_t errlen);

#endif /* SX_LINKAGE_H */
