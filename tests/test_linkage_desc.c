/* test_linkage_desc.c -- the linkage description (mechanism/mechanism_linkage.h): a four-bar built
 * through the API passes the checks with the counts and indices it was built with, and
 * each kind of structural mistake is refused with a message naming the item. */
#include "mechanism_linkage.h"
#include "sx_test.h"

#include <math.h>
#include <string.h>

/* An int against the value it must have (the message says which check). */
#define expect_int(obs, exp, ...) sx_test_true((obs) == (exp), __VA_ARGS__)

/* The crank-rocker of data/linkages (ground 0-D 2 m, crank 1 m, coupler 2.5 m, rocker 2 m). */
static sx_linkage *four_bar(void)
{
    sx_linkage *L = sx_linkage_create("four-bar");
    int crank = sx_linkage_add_body(L, "crank", 1.0, 1.0 / 12, 0.5, 0.0);
    int coupler = sx_linkage_add_body(L, "coupler", 2.5, 2.5 * 2.5 * 2.5 / 12, 1.25, 0.0);
    int rocker = sx_linkage_add_body(L, "rocker", 2.0, 2.0 * 4.0 / 12, 1.0, 0.0);
    int o = sx_linkage_add_point(L, SX_LINK_GROUND, "O", 0, 0);
    int d = sx_linkage_add_point(L, SX_LINK_GROUND, "D", 2, 0);
    int a0 = sx_linkage_add_point(L, crank, "O", 0, 0);
    int a1 = sx_linkage_add_point(L, crank, "A", 1, 0);
    int b0 = sx_linkage_add_point(L, coupler, "A", 0, 0);
    int b1 = sx_linkage_add_point(L, coupler, "B", 2.5, 0);
    int c0 = sx_linkage_add_point(L, rocker, "D", 0, 0);
    int c1 = sx_linkage_add_point(L, rocker, "B", 2, 0);
    sx_linkage_add_revolute(L, "O", a0, o);
    sx_linkage_add_revolute(L, "A", b0, a1);
    sx_linkage_add_revolute(L, "B", c1, b1);
    sx_linkage_add_revolute(L, "D", c0, d);
    L->input.kind = SX_INPUT_JOINT_ANGLE;
    L->input.index = sx_linkage_find_joint(L, "O");
    L->input.value = 1.0;
    L->t_end = 1.0;
    return L;
}

int main(void)
{
    char err[SX_ERRLEN];
    sx_linkage *L = four_bar();
    expect_int(sx_linkage_check(L, err, sizeof err), SX_OK, "four-bar checks: %s", err);
    expect_int(L->body_count, 4, "ground + 3 bodies");
    expect_int(L->point_count, 8, "8 points");
    expect_int(L->joint_count, 4, "4 joints");
    int eq = 0;
    for (int k = 0; k < L->joint_count; k++)
        eq += sx_link_joint_equations(&L->joints[k]);
    expect_int(3 * (L->body_count - 1) - eq, 1, "Gruebler: 9 coordinates - 8 equations");
    expect_int(sx_linkage_find_body(L, "rocker"), 3, "rocker is body 3");
    expect_int(sx_linkage_find_point(L, 2, "B"), 5, "coupler's B is point 5");
    expect_int(sx_linkage_find_point(L, 1, "B"), -1, "the crank has no B");
    expect_int(L->joints[1].body[0], 2, "joint A: first member the coupler");
    expect_int(L->joints[1].body[1], 1, "joint A: second member the crank");

    /* mistakes, one at a time */
    snprintf(L->joints[2].name, SX_LINK_NAMELEN, "A");
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "duplicate joint name");
    sx_test_true(strstr(err, "joint 'A': the name is used twice") != NULL, "message: %s", err);
    snprintf(L->joints[2].name, SX_LINK_NAMELEN, "B");
    L->bodies[3].mass = -1;
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "negative mass");
    sx_test_true(strstr(err, "body 'rocker': mass") != NULL, "message: %s", err);
    L->bodies[3].mass = 2;
    L->joints[3].point[0] = 1; /* a ground point on the rocker's side */
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "point of another body");
    sx_test_true(strstr(err, "joint 'D': point 1") != NULL, "message: %s", err);
    L->joints[3].point[0] = sx_linkage_find_point(L, 2, "B"); /* the coupler's B: not the rocker's */
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "still another body");
    L->joints[3].point[0] = sx_linkage_find_point(L, 3, "D");
    L->input.kind = SX_INPUT_JOINT_SLIDE;
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "slide input on a revolute");
    sx_test_true(strstr(err, "expected a prismatic joint") != NULL, "message: %s", err);
    L->input.kind = SX_INPUT_JOINT_ANGLE;
    L->t_end = NAN;
    expect_int(sx_linkage_check(L, err, sizeof err), SX_ERR_INPUT, "no t_end");
    sx_test_true(strstr(err, "t_end") != NULL, "message: %s", err);
    L->t_end = 1.0;
    expect_int(sx_linkage_check(L, err, sizeof err), SX_OK, "repaired: %s", err);
    sx_linkage_destroy(L);
    sx_linkage_destroy(NULL);
    return sx_test_summary("test_linkage_desc");
}
