/* linkage.c -- building and checking a planar linkage description (mechanism_linkage.h). */
#include "mechanism_linkage.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CAP_BODIES, CAP_POINTS, CAP_JOINTS, CAP_LOADS };

static void copy_name(char *dst, const char *src)
{
    snprintf(dst, SX_LINK_NAMELEN, "%s", src ? src : "");
}

/* Room for one more element of an array of `size`-byte items; 0 when out of memory or
 * over `max`. */
static int grow(void **items, int count, int *capacity, size_t size, int max)
{
    if (count >= max)
        return 0;
    if (count < *capacity)
        return 1;
    int cap = *capacity ? 2 * *capacity : 8;
    if (cap > max)
        cap = max;
    void *p = realloc(*items, (size_t)cap * size);
    if (!p)
        return 0;
    *items = p;
    *capacity = cap;
    return 1;
}

sx_linkage *sx_linkage_create(const char *name)
{
    sx_linkage *L = calloc(1, sizeof *L);
    if (!L)
        return NULL;
    snprintf(L->name, sizeof L->name, "%s", name ? name : "");
    L->sample_interval = 0.001;
    L->tolerance = 1e-12;
    L->t_end = NAN;
    L->input.stop = NAN;
    L->drive.site = SX_DRIVE_SITE_NONE;
    L->drive.motion_time = NAN;
    if (sx_linkage_add_body(L, "ground", 0.0, 0.0, 0.0, 0.0) != SX_LINK_GROUND) {
        sx_linkage_destroy(L);
        return NULL;
    }
    L->bodies[SX_LINK_GROUND].pose_given = 1;
    return L;
}

void sx_linkage_destroy(sx_linkage *L)
{
    if (!L)
        return;
    free(L->bodies);
    free(L->points);
    free(L->joints);
    free(L->loads);
    free(L->drive.table_t);
    free(L->drive.table_f);
    free(L);
}

int sx_linkage_add_body(sx_linkage *L, const char *name, double mass, double inertia,
                        double com_x, double com_y)
{
    if (!grow((void **)&L->bodies, L->body_count, &L->capacity[CAP_BODIES], sizeof *L->bodies,
              SX_LINK_BODIES_MAX))
        return -1;
    sx_link_body *b = &L->bodies[L->body_count];
    memset(b, 0, sizeof *b);
    copy_name(b->name, name);
    b->mass = mass;
    b->inertia = inertia;
    b->com[0] = com_x;
    b->com[1] = com_y;
    return L->body_count++;
}

int sx_linkage_add_point(sx_linkage *L, int body, const char *name, double x, double y)
{
    if (!grow((void **)&L->points, L->point_count, &L->capacity[CAP_POINTS], sizeof *L->points,
              SX_LINK_ITEMS_MAX))
        return -1;
    sx_link_point *p = &L->points[L->point_count];
    memset(p, 0, sizeof *p);
    copy_name(p->name, name);
    p->body = body;
    p->local[0] = x;
    p->local[1] = y;
    return L->point_count++;
}

static int add_joint(sx_linkage *L, const char *name, sx_link_joint_type type, int first,
                     int second)
{
    if (!grow((void **)&L->joints, L->joint_count, &L->capacity[CAP_JOINTS], sizeof *L->joints,
              SX_LINK_ITEMS_MAX))
        return -1;
    sx_link_joint *j = &L->joints[L->joint_count];
    memset(j, 0, sizeof *j);
    copy_name(j->name, name);
    j->type = type;
    j->point[0] = first;
    j->point[1] = second;
    j->body[0] = (first >= 0 && first < L->point_count) ? L->points[first].body : -1;
    j->body[1] = (second >= 0 && second < L->point_count) ? L->points[second].body : -1;
    j->angle = NAN;
    return L->joint_count++;
}

int sx_linkage_add_revolute(sx_linkage *L, const char *name, int point_first, int point_second)
{
    return add_joint(L, name, SX_LINK_REVOLUTE, point_first, point_second);
}

int sx_linkage_add_prismatic(sx_linkage *L, const char *name, int point_first,
                             int point_second, double axis_x, double axis_y, int keep_angle)
{
    int k = add_joint(L, name, SX_LINK_PRISMATIC, point_first, point_second);
    if (k >= 0) {
        L->joints[k].axis[0] = axis_x;
        L->joints[k].axis[1] = axis_y;
        L->joints[k].keep_angle = keep_angle != 0;
    }
    return k;
}

int sx_linkage_add_load(sx_linkage *L, const sx_link_load *load)
{
    if (!grow((void **)&L->loads, L->load_count, &L->capacity[CAP_LOADS], sizeof *L->loads,
              SX_LINK_ITEMS_MAX))
        return -1;
    L->loads[L->load_count] = *load;
    return L->load_count++;
}

int sx_linkage_find_body(const sx_linkage *L, const char *name)
{
    for (int k = 0; k < L->body_count; k++)
        if (strcmp(L->bodies[k].name, name) == 0)
            return k;
    return -1;
}

int sx_linkage_find_point(const sx_linkage *L, int body, const char *name)
{
    for (int k = 0; k < L->point_count; k++)
        if (L->points[k].body == body && strcmp(L->points[k].name, name) == 0)
            return k;
    return -1;
}

int sx_linkage_find_joint(const sx_linkage *L, const char *name)
{
    for (int k = 0; k < L->joint_count; k++)
        if (strcmp(L->joints[k].name, name) == 0)
            return k;
    return -1;
}

int sx_link_joint_equations(const sx_link_joint *j)
{
    switch (j->type) {
    case SX_LINK_REVOLUTE:
        return 2;
    case SX_LINK_PRISMATIC:
        return j->keep_angle ? 2 : 1;
    case SX_LINK_FIXED:
        return 3;
    }
    return 0;
}

/* ---------------------------------------------------------------- checks */

static sx_status fail(char *err, size_t errlen, const sx_linkage *L, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static sx_status fail(char *err, size_t errlen, const sx_linkage *L, const char *fmt, ...)
{
    char msg[SX_ERRLEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(err, errlen, "%s: %s", L->path[0] ? L->path : (L->name[0] ? L->name : "linkage"),
             msg);
    return SX_ERR_INPUT;
}

static int finite2(const double v[2]) { return isfinite(v[0]) && isfinite(v[1]); }

static int valid_point(const sx_linkage *L, int p) { return p >= 0 && p < L->point_count; }
static int valid_body(const sx_linkage *L, int b) { return b >= 0 && b < L->body_count; }

static sx_status check_bodies(const sx_linkage *L, char *err, size_t errlen)
{
    for (int k = 0; k < L->body_count; k++) {
        const sx_link_body *b = &L->bodies[k];
        if (!b->name[0])
            return fail(err, errlen, L, "body %d: has no name", k);
        for (int m = 0; m < k; m++)
            if (strcmp(L->bodies[m].name, b->name) == 0)
                return fail(err, errlen, L, "body '%s': the name is used twice", b->name);
        if (!(isfinite(b->mass) && b->mass >= 0))
            return fail(err, errlen, L, "body '%s': mass: expected a number >= 0 kg", b->name);
        if (!(isfinite(b->inertia) && b->inertia >= 0))
            return fail(err, errlen, L, "body '%s': inertia: expected a number >= 0 kg m^2",
                        b->name);
        if (!finite2(b->com) || !isfinite(b->pose[0]) || !isfinite(b->pose[1]) ||
            !isfinite(b->pose[2]))
            return fail(err, errlen, L, "body '%s': com and pose must be finite", b->name);
    }
    for (int k = 0; k < L->point_count; k++) {
        const sx_link_point *p = &L->points[k];
        if (!valid_body(L, p->body))
            return fail(err, errlen, L, "point '%s': no such body (%d)", p->name, p->body);
        if (!finite2(p->local))
            return fail(err, errlen, L, "point '%s' of body '%s': expected finite x y", p->name,
                        L->bodies[p->body].name);
        for (int m = 0; m < k; m++)
            if (L->points[m].body == p->body && strcmp(L->points[m].name, p->name) == 0)
                return fail(err, errlen, L, "point '%s' of body '%s': the name is used twice",
                            p->name, L->bodies[p->body].name);
    }
    return SX_OK;
}

static sx_status check_joints(const sx_linkage *L, char *err, size_t errlen)
{
    for (int k = 0; k < L->joint_count; k++) {
        const sx_link_joint *j = &L->joints[k];
        for (int m = 0; m < k; m++)
            if (strcmp(L->joints[m].name, j->name) == 0)
                return fail(err, errlen, L, "joint '%s': the name is used twice", j->name);
        for (int s = 0; s < 2; s++) {
            if (!valid_point(L, j->point[s]) || L->points[j->point[s]].body != j->body[s])
                return fail(err, errlen, L, "joint '%s': point %d is not a point of its body",
                            j->name, s + 1);
        }
        if (j->body[0] == j->body[1])
            return fail(err, errlen, L, "joint '%s': joins body '%s' to itself", j->name,
                        L->bodies[j->body[0]].name);
        if (j->type == SX_LINK_PRISMATIC) {
            double n = hypot(j->axis[0], j->axis[1]);
            if (!(isfinite(n) && fabs(n - 1.0) < 1e-12))
                return fail(err, errlen, L, "joint '%s': axis: expected a unit vector, got "
                            "length %.17g", j->name, n);
        }
    }
    return SX_OK;
}

static sx_status check_input(const sx_linkage *L, char *err, size_t errlen)
{
    const sx_link_input *in = &L->input;
    if (in->kind == SX_INPUT_BODY_ANGLE) {
        if (!valid_body(L, in->index) || in->index == SX_LINK_GROUND)
            return fail(err, errlen, L, "input: body: expected a moving body");
    } else {
        if (in->index < 0 || in->index >= L->joint_count)
            return fail(err, errlen, L, "input: joint: no such joint");
        sx_link_joint_type want =
            in->kind == SX_INPUT_JOINT_ANGLE ? SX_LINK_REVOLUTE : SX_LINK_PRISMATIC;
        if (L->joints[in->index].type != want)
            return fail(err, errlen, L, "input: joint '%s': expected a %s joint",
                        L->joints[in->index].name,
                        want == SX_LINK_REVOLUTE ? "revolute" : "prismatic");
    }
    if (!isfinite(in->value) || !isfinite(in->rate))
        return fail(err, errlen, L, "input: value and rate must be finite");
    if (!(isfinite(L->t_end) && L->t_end > 0))
        return fail(err, errlen, L, "run: t_end: expected a number > 0 s");
    if (!(isfinite(L->sample_interval) && L->sample_interval > 0))
        return fail(err, errlen, L, "run: sample_interval: expected a number > 0 s");
    if (!(isfinite(L->tolerance) && L->tolerance > 0))
        return fail(err, errlen, L, "run: tolerance: expected a number > 0");
    return SX_OK;
}

static sx_status check_drive(const sx_linkage *L, char *err, size_t errlen)
{
    const sx_link_drive *d = &L->drive;
    switch (d->site) {
    case SX_DRIVE_SITE_NONE:
        return SX_OK;
    case SX_DRIVE_SITE_POINT:
        if (!valid_point(L, d->point))
            return fail(err, errlen, L, "drive: point: no such point");
        if (!(fabs(hypot(d->direction[0], d->direction[1]) - 1.0) < 1e-12))
            return fail(err, errlen, L, "drive: direction: expected a unit vector");
        break;
    case SX_DRIVE_SITE_JOINT:
        if (d->joint < 0 || d->joint >= L->joint_count ||
            L->joints[d->joint].type == SX_LINK_FIXED)
            return fail(err, errlen, L, "drive: joint: expected a revolute or prismatic joint");
        break;
    case SX_DRIVE_SITE_BODY:
        if (!valid_body(L, d->body) || d->body == SX_LINK_GROUND)
            return fail(err, errlen, L, "drive: body: expected a moving body");
        break;
    }
    if (d->mode == SX_DRIVE_TABLE && (d->table_rows < 2 || !d->table_t || !d->table_f))
        return fail(err, errlen, L, "drive: table: expected at least two rows");
    if (d->mode == SX_DRIVE_MOTION &&
        !(isfinite(d->motion_time) && d->motion_time > 0 && isfinite(L->input.stop)))
        return fail(err, errlen, L, "drive: motion needs motion_time > 0 and an input stop");
    if (d->mode == SX_DRIVE_FORCE && !isfinite(d->magnitude))
        return fail(err, errlen, L, "drive: magnitude: expected a finite number");
    return SX_OK;
}

static sx_status check_loads(const sx_linkage *L, char *err, size_t errlen)
{
    for (int k = 0; k < L->load_count; k++) {
        const sx_link_load *ld = &L->loads[k];
        int ok = 1;
        switch (ld->type) {
        case SX_LOAD_POINT_FORCE:
            ok = valid_point(L, ld->point[0]) && finite2(ld->value);
            break;
        case SX_LOAD_BODY_TORQUE:
            ok = valid_body(L, ld->body) && isfinite(ld->value[0]);
            break;
        case SX_LOAD_TORSION:
            ok = ld->joint >= 0 && ld->joint < L->joint_count &&
                 L->joints[ld->joint].type == SX_LINK_REVOLUTE;
            break;
        case SX_LOAD_SPRING:
            ok = valid_point(L, ld->point[0]) && valid_point(L, ld->point[1]);
            break;
        }
        if (ok && (ld->type == SX_LOAD_TORSION || ld->type == SX_LOAD_SPRING))
            ok = isfinite(ld->stiffness) && ld->stiffness >= 0 && isfinite(ld->damping) &&
                 ld->damping >= 0 && isfinite(ld->free_value);
        if (!ok)
            return fail(err, errlen, L, "load '%s': refers to a missing item or has a value "
                        "out of range", ld->name);
    }
    if (!finite2(L->gravity))
        return fail(err, errlen, L, "gravity: expected finite gravity_x gravity_y");
    return SX_OK;
}

sx_status sx_linkage_check(const sx_linkage *L, char *err, size_t errlen)
{
    sx_status s = check_bodies(L, err, errlen);
    if (s == SX_OK)
        s = check_joints(L, err, errlen);
    if (s == SX_OK)
        s = check_input(L, err, errlen);
    if (s == SX_OK)
        s = check_drive(L, err, errlen);
    if (s == SX_OK)
        s = check_loads(L, err, errlen);
    return s;
}

sx_status sx_linkage_drive_case(const sx_linkage *L, sx_case *c, char *err, size_t errlen)
{
    sx_case_default(c);
    c->drive_mode = L->drive.mode;
    c->slider_force = L->drive.magnitude;
    c->motion_profile = L->drive.profile;
    c->motion_time = L->drive.motion_time;
    c->theta0 = L->input.value;
    c->omega0 = L->input.rate;
    c->theta_stop = L->input.stop;
    c->t_end = L->t_end;
    c->sample_interval = L->sample_interval;
    if (L->drive.mode == SX_DRIVE_TABLE) {
        if (L->drive.table_rows > SX_FORCE_TABLE_MAX) {
            snprintf(err, errlen, "drive: table: more than %d rows", SX_FORCE_TABLE_MAX);
            return SX_ERR_INPUT;
        }
        c->force_table_rows = L->drive.table_rows;
        memcpy(c->force_table_t, L->drive.table_t, (size_t)L->drive.table_rows * sizeof(double));
        memcpy(c->force_table_f, L->drive.table_f, (size_t)L->drive.table_rows * sizeof(double));
    }
    return SX_OK;
}
