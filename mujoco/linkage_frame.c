/* linkage_frame.c -- what every part of a linkage model reads: the label of its messages,
 * a body's unwrapped angle from MuJoCo's frames and a body point's velocity and
 * acceleration. */
#include "mujoco_linkage.h"

#include <math.h>

const char *lm_label(const sx_linkage *L)
{
    return L->path[0] ? L->path : (L->name[0] ? L->name : "linkage");
}

static double wrap_angle(double a)
{
    return remainder(a, 2.0 * M_PI);
}

double lm_body_phi(const lm_world *w, const mjData *d, int b, double ref)
{
    if (b == SX_LINK_GROUND) {
        return 0.0;
    }
    const double *x = d->xmat + 9 * w->body_id[b];
    return ref + wrap_angle(atan2(x[3], x[0]) - ref);
}

void lm_point_motion(const mjModel *m, const mjData *d, const double *acc, int mb,
                     const double *r, double v[3], double a[3])
{
    const double *o = d->subtree_com + 3 * m->body_rootid[mb];
    const double *cv = d->cvel + 6 * mb;
    double p[3], t[3];
    mju_sub3(p, r, o);
    mju_cross(t, cv, p);
    mju_add3(v, cv + 3, t);
    mju_cross(t, acc, p);
    mju_add3(a, acc + 3, t);
    mju_cross(t, cv, v);
    mju_addTo3(a, t);
}
