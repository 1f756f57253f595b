/* linkage_frame.c -- what every part of a linkage model reads: the label of its messages
 * and a body's unwrapped angle from MuJoCo's frames. */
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
