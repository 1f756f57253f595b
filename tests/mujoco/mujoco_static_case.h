/* mujoco_static_case.h -- the static case of test_mujoco's by-hand check (one unit at
 * theta = pi/2 held by F = -40 N on K0 and P_i = (-40, 0) N at i_12; its forces derived
 * by hand in test_mujoco.c), also run through the linkage API by test_mujoco_linkage. */
#ifndef SX_MUJOCO_STATIC_CASE_H
#define SX_MUJOCO_STATIC_CASE_H

#define SX_MUJOCO_STATIC_CASE                                                               \
    "[mechanism]\nunits = 1\npole_length = 0.5\npole_radius = 0.002\n"                     \
    "pole_mass = 1.0\n[load]\nslider_force = -40\ntip_force_i_x = -40\n"                   \
    "[initial]\ntheta = 1.5707963267948966\n[run]\ntheta_stop = 0.1\n"                     \
    "t_end = 0.05\n"

#endif
