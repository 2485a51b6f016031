/* walkbench — contact geometry of a convex foot against the ground.
 *
 * The forced modes of every engine get a foot's penetration depth, contact
 * normal and contact point from here: for the paper's round foot exactly
 * (docs/model.md §3), for capsule and box feet — for later robot work — by
 * libccd (MPR; why not GJK/EPA: geometry.c) against a box whose top face is the ground
 * plane Y = 0.
 *
 * A foot is attached to its leg's body frame: origin at the leg's centre of
 * mass, X forwards, Y from the foot to the hip along the leg axis, Z out of
 * the walking plane.  Its centre lies on the leg axis at the distance from
 * the hip that puts its lowest point at the leg length l when the leg is
 * normal to the ground: l - r for a sphere or a capsule of radius r (axis
 * along the body X: a rolling bar), l - height/2 for a box.
 */
#ifndef WALKBENCH_GEOMETRY_H
#define WALKBENCH_GEOMETRY_H

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A contact of a foot with the ground. */
typedef struct wb_ground_contact {
    double depth;     /**< penetration [m]; > 0 when in contact */
    double point[3];  /**< the foot's deepest point, in the world [m] */
    double normal[3]; /**< unit normal out of the ground, into the foot */
} wb_ground_contact;

/** The foot's centre in its leg's body frame [m]. */
void wb_foot_centre_local(const wb_desc *d, int leg, double p[3]);

/** Contact of leg `leg`'s foot with the ground, the body frame being at
 *  `com` [m] with rotation R (row-major, body to world).  The round foot is
 *  computed exactly unless use_ccd is set (for tests); other shapes always
 *  by libccd.  Returns 1 and fills *c when the foot is in the ground, 0
 *  when it is out, -1 if libccd failed (out of memory). */
int wb_foot_ground_contact(const wb_desc *d, int leg, const double com[3], const double R[9],
                           int use_ccd, wb_ground_contact *c);

/** Penetration [m] of leg `leg`'s foot at the paper's coordinates q (> 0:
 *  in the ground; the negative clearance when out), and the X of its
 *  lowest point [m] in *x_low (nullable).  Every shape, exactly: for the
 *  plane ground it is the foot's support point along -Y; for the sphere it
 *  is docs/model.md §3's delta.  The role machine's guards use this.  Pure. */
double wb_foot_penetration(const wb_desc *d, int leg, const double q[4], double *x_low);

/** The velocity v [m/s] of leg `leg`'s material point at the world
 *  position p = (x, y) [m], at the paper's coordinates q [m, m, rad, rad]
 *  and rates qd [m/s, m/s, rad/s, rad/s]: the leg is a rigid body through
 *  the hip (x0, y0), turning at theta_leg's rate, so v = (xd0, yd0) +
 *  theta_leg' e_z x (p - hip).  At a foot's contact point it is the
 *  velocity the contact's force acts through (the slip along +X, minus
 *  the penetration rate along +Y).  Pure. */
void wb_leg_point_velocity(const double q[4], const double qd[4], int leg, const double p[2], double v[2]);

/** Where leg `leg`'s material point at p0 = (x, y) [m] at the coordinates
 *  q0 is at the coordinates q1: p1 [m], the leg moved rigidly with the hip
 *  (x0, y0) and turned by theta_leg's change.  A constant force held on
 *  that point from q0 to q1 does the work F . (p1 - p0), whatever the path
 *  between.  Pure. */
void wb_leg_point_moved(const double q0[4], const double q1[4], int leg, const double p0[2], double p1[2]);

#ifdef __cplusplus
}
#endif
#endif
