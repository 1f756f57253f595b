/* topology.c -- points, poles and joints of the N-unit chain, and their names. */
#include "mechanism.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int sx_point_top(int units, int column)
{
    (void)units;
    return column; /* i_11, i_12, ..., i_N2 */
}

int sx_point_bottom(int units, int column)
{
    return units + 1 + column; /* j_11, j_12, ..., j_N2 */
}

int sx_point_pivot(int units, int unit)
{
    return 2 * (units + 1) + unit - 1; /* k_1 .. k_N */
}

int sx_pole_index(int unit, sx_pole_family family)
{
    return 2 * (unit - 1) + (int)family;
}

int sx_joint_pivot(int units, int unit)
{
    (void)units;
    return unit - 1; /* k_1 .. k_N */
}

int sx_joint_top(int units, int unit)
{
    return units + unit - 1; /* i_12 .. i_(N-1)2 */
}

int sx_joint_bottom(int units, int unit)
{
    return 2 * units - 1 + unit - 1; /* j_12 .. j_(N-1)2 */
}

int sx_joint_slider(int units)
{
    return 3 * units - 2; /* i_11 */
}

int sx_joint_ground(int units)
{
    return 3 * units - 1; /* j_11 */
}

/* Hinge names: column 0 is i_11 / j_11, column c >= 1 is i_c2 / j_c2. */
static void hinge_name(char *buf, char letter, int column)
{
    if (column == 0) {
        snprintf(buf, SX_NAMELEN, "%c_11", letter);
    } else {
        snprintf(buf, SX_NAMELEN, "%c_%d2", letter, column);
    }
}

sx_topology *sx_topology_create(int units)
{
    if (units < 1) {
        return NULL;
    }
    sx_topology *topo = calloc(1, sizeof *topo);
    if (topo == NULL) {
        return NULL;
    }
    topo->units = units;
    topo->point_count = 3 * units + 2;
    topo->pole_count = 2 * units;
    topo->joint_count = 3 * units;
    topo->points = calloc((size_t)topo->point_count, sizeof *topo->points);
    topo->poles = calloc((size_t)topo->pole_count, sizeof *topo->poles);
    topo->joints = calloc((size_t)topo->joint_count, sizeof *topo->joints);
    if (topo->points == NULL || topo->poles == NULL || topo->joints == NULL) {
        sx_topology_destroy(topo);
        return NULL;
    }
    for (int c = 0; c <= units; c++) {
        sx_point *top = &topo->points[sx_point_top(units, c)];
        top->kind = SX_POINT_TOP;
        top->column = c;
        hinge_name(top->name, 'i', c);
        sx_point *bottom = &topo->points[sx_point_bottom(units, c)];
        bottom->kind = SX_POINT_BOTTOM;
        bottom->column = c;
        hinge_name(bottom->name, 'j', c);
    }
    for (int t = 1; t <= units; t++) {
        sx_point *pivot = &topo->points[sx_point_pivot(units, t)];
        pivot->kind = SX_POINT_PIVOT;
        pivot->column = t;
        snprintf(pivot->name, SX_NAMELEN, "k_%d", t);

        sx_pole *a = &topo->poles[sx_pole_index(t, SX_POLE_A)];
        a->family = SX_POLE_A;
        a->unit = t;
        a->start = sx_point_bottom(units, t - 1); /* j_t1 */
        a->end = sx_point_top(units, t);          /* i_t2 */
        a->middle = sx_point_pivot(units, t);
        snprintf(a->name, SX_NAMELEN, "a_%d", t);

        sx_pole *b = &topo->poles[sx_pole_index(t, SX_POLE_B)];
        b->family = SX_POLE_B;
        b->unit = t;
        b->start = sx_point_top(units, t - 1); /* i_t1 */
        b->end = sx_point_bottom(units, t);    /* j_t2 */
        b->middle = sx_point_pivot(units, t);
        snprintf(b->name, SX_NAMELEN, "b_%d", t);
    }
    /* Joints in forces.csv order (docs/model.md: the force on `first` by `second`). */
    for (int t = 1; t <= units; t++) {
        sx_joint *k = &topo->joints[sx_joint_pivot(units, t)]; /* on a_t by b_t */
        k->point = sx_point_pivot(units, t);
        k->first = sx_pole_index(t, SX_POLE_A);
        k->second = sx_pole_index(t, SX_POLE_B);
    }
    for (int t = 1; t < units; t++) {
        sx_joint *top = &topo->joints[sx_joint_top(units, t)]; /* i_t2: on a_t by b_(t+1) */
        top->point = sx_point_top(units, t);
        top->first = sx_pole_index(t, SX_POLE_A);
        top->second = sx_pole_index(t + 1, SX_POLE_B);
        sx_joint *bottom = &topo->joints[sx_joint_bottom(units, t)]; /* j_t2: on b_t by a_(t+1) */
        bottom->point = sx_point_bottom(units, t);
        bottom->first = sx_pole_index(t, SX_POLE_B);
        bottom->second = sx_pole_index(t + 1, SX_POLE_A);
    }
    sx_joint *slider = &topo->joints[sx_joint_slider(units)]; /* i_11: on b_1 by K0 */
    slider->point = sx_point_top(units, 0);
    slider->first = sx_pole_index(1, SX_POLE_B);
    slider->second = SX_MEMBER_SLIDER;
    sx_joint *ground = &topo->joints[sx_joint_ground(units)]; /* j_11: on a_1 by the ground */
    ground->point = sx_point_bottom(units, 0);
    ground->first = sx_pole_index(1, SX_POLE_A);
    ground->second = SX_MEMBER_GROUND;
    for (int j = 0; j < topo->joint_count; j++) {
        snprintf(topo->joints[j].name, SX_NAMELEN, "%s", topo->points[topo->joints[j].point].name);
    }
    return topo;
}

void sx_topology_destroy(sx_topology *topo)
{
    if (topo == NULL) {
        return;
    }
    free(topo->points);
    free(topo->poles);
    free(topo->joints);
    free(topo);
}

void sx_reference_point(const sx_case *c, const sx_topology *topo, double theta, int point,
                        double xy[2])
{
    const double p = c->pole_length * cos(0.5 * theta); /* pitch */
    const double h = c->pole_length * sin(0.5 * theta); /* height */
    const sx_point *pt = &topo->points[point];
    switch (pt->kind) {
    case SX_POINT_TOP:
        xy[0] = pt->column * p;
        xy[1] = h;
        break;
    case SX_POINT_BOTTOM:
        xy[0] = pt->column * p;
        xy[1] = 0.0;
        break;
    case SX_POINT_PIVOT:
        xy[0] = (pt->column - 0.5) * p;
        xy[1] = 0.5 * h;
        break;
    }
}

double sx_reference_pole_angle(const sx_pole *pole, double theta)
{
    return pole->family == SX_POLE_A ? 0.5 * theta : -0.5 * theta;
}
