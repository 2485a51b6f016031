/* walkbench — foot contact geometry (geometry.h), with libccd. */
#include "walkbench/geometry.h"


#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <math.h>
#include <string.h>

/* The ground as a convex body: a box whose top face is Y = 0, centred
 * directly under the foot's centre.
 *
 * libccd offers two penetration algorithms.  GJK+EPA (ccdGJKPenetration)
 * was measured first, on 20 000 random poses of each foot shape: against a
 * 10 m or 1000 m ground box it hung (a known libccd fault: EPA's loop has no
 * iteration bound) or returned the depth of a wrong face (errors of metres),
 * and against a 1 m box it erred by up to 1.6e-7 m.  MPR
 * (ccdMPRPenetration) measures the depth along the line between the two
 * centres, which with the ground centred under the foot is the ground's
 * normal, the true direction for a plane: on the same poses its worst error
 * was 2e-13 m, and it never hung.  So MPR is used. */
enum { GROUND_HALF = 1 }; /* [m]: larger than any foot, small against 1/eps */

typedef struct shape {
    wb_foot_shape kind;
    double c[3];    /* centre, world */
    double ax[3][3];/* body axes in the world (columns of R) */
    double r;       /* sphere / capsule radius */
    double half[3]; /* capsule: half length along ax[0]; box: half extents */
} shape;

static void support_foot(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const shape *s = obj;
    double d[3] = {ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir)}, p[3];
    const double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    memcpy(p, s->c, sizeof p);
    if (s->kind == WB_FOOT_BOX) {
        for (int k = 0; k < 3; ++k) {
            const double dot = d[0] * s->ax[k][0] + d[1] * s->ax[k][1] + d[2] * s->ax[k][2];
            const double sg = dot >= 0 ? 1.0 : -1.0;
            for (int j = 0; j < 3; ++j) p[j] += sg * s->half[k] * s->ax[k][j];
        }
    } else {
        if (s->kind == WB_FOOT_CAPSULE) {
            const double dot = d[0] * s->ax[0][0] + d[1] * s->ax[0][1] + d[2] * s->ax[0][2];
            const double sg = dot >= 0 ? 1.0 : -1.0;
            for (int j = 0; j < 3; ++j) p[j] += sg * s->half[0] * s->ax[0][j];
        }
        if (n > 0)
            for (int j = 0; j < 3; ++j) p[j] += s->r * d[j] / n;
    }
    ccdVec3Set(out, p[0], p[1], p[2]);
}

typedef struct ground {
    double x, z; /* under the foot */
} ground;

static void support_ground(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const ground *g = obj;
    ccdVec3Set(out, g->x + (ccdVec3X(dir) >= 0 ? GROUND_HALF : -GROUND_HALF),
               ccdVec3Y(dir) >= 0 ? 0.0 : -2.0 * GROUND_HALF,
               g->z + (ccdVec3Z(dir) >= 0 ? GROUND_HALF : -GROUND_HALF));
}

static void centre_foot(const void *obj, ccd_vec3_t *c)
{
    const shape *s = obj;
    ccdVec3Set(c, s->c[0], s->c[1], s->c[2]);
}

static void centre_ground(const void *obj, ccd_vec3_t *c)
{
    const ground *g = obj;
    ccdVec3Set(c, g->x, -GROUND_HALF, g->z);
}

void wb_foot_centre_local(const wb_desc *d, int leg, double p[3])
{
    const wb_leg *L = &d->leg[leg];
    double below = L->r; /* centre's height above the lowest point */
    if (d->foot.shape == WB_FOOT_CAPSULE) below = d->foot.radius;
    if (d->foot.shape == WB_FOOT_BOX) below = 0.5 * d->foot.height;
    p[0] = 0.0;
    p[1] = -(L->l - L->c - below);
    p[2] = 0.0;
}

double wb_foot_penetration(const wb_desc *d, int leg, const double q[4], double *x_low)
{
    const wb_leg *L = &d->leg[leg];
    const double th = q[2 + leg];
    if (d->foot.shape == WB_FOOT_SPHERE && !x_low) /* the hot case: the guards */
        return -q[1] + (L->l - L->r) * cos(th) + L->r;
    const double s = sin(th), c = cos(th);
    double loc[3];
    wb_foot_centre_local(d, leg, loc);
    const double a = -loc[1] + L->c; /* hip to the foot's centre */
    const double cx = q[0] + a * s, cy = q[1] - a * c;
    /* the support point along -Y: body X is (c, s), body Y is (-s, c) */
    const double sgx = s > 0 ? -1.0 : 1.0; /* sign of the X offset taken */
    double lowy = cy, lowx = cx;
    switch (d->foot.shape) {
    case WB_FOOT_SPHERE:
        lowy -= L->r;
        break;
    case WB_FOOT_CAPSULE: {
        const double h = 0.5 * d->foot.length;
        lowx += sgx * h * c;
        lowy -= h * fabs(s) + d->foot.radius;
        break;
    }
    case WB_FOOT_BOX: {
        const double hx = 0.5 * d->foot.length, hy = 0.5 * d->foot.height;
        const double sgy = c > 0 ? -1.0 : 1.0;
        lowx += sgx * hx * c - sgy * hy * s;
        lowy -= hx * fabs(s) + hy * fabs(c);
        break;
    }
    }
    if (x_low) *x_low = lowx;
    return -lowy;
}

int wb_foot_ground_contact(const wb_desc *d, int leg, const double com[3], const double R[9],
                           int use_ccd, wb_ground_contact *c)
{
    shape s;
    memset(&s, 0, sizeof s);
    s.kind = d->foot.shape;
    double loc[3];
    wb_foot_centre_local(d, leg, loc);
    for (int j = 0; j < 3; ++j) {
        s.c[j] = com[j] + R[3 * j] * loc[0] + R[3 * j + 1] * loc[1] + R[3 * j + 2] * loc[2];
        for (int k = 0; k < 3; ++k) s.ax[k][j] = R[3 * j + k];
    }
    if (s.kind == WB_FOOT_SPHERE) {
        s.r = d->leg[leg].r;
        if (!use_ccd) {
            /* docs/model.md §3: the lowest point of the sphere */
            c->depth = s.r - s.c[1];
            c->point[0] = s.c[0];
            c->point[1] = s.c[1] - s.r;
            c->point[2] = s.c[2];
            c->normal[0] = c->normal[2] = 0.0;
            c->normal[1] = 1.0;
            return c->depth > 0.0;
        }
    } else if (s.kind == WB_FOOT_CAPSULE) {
        s.r = d->foot.radius;
        s.half[0] = 0.5 * d->foot.length;
    } else {
        s.half[0] = 0.5 * d->foot.length;
        s.half[1] = 0.5 * d->foot.height;
        s.half[2] = 0.5 * d->foot.width;
    }
    ground g = {s.c[0], s.c[2]};
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = support_ground;
    ccd.support2 = support_foot;
    ccd.center1 = centre_ground;
    ccd.center2 = centre_foot;
    ccd.max_iterations = 200;
    ccd.mpr_tolerance = 1e-12;
    ccd_real_t depth;
    ccd_vec3_t dir, pos;
    /* penetration of obj2 (the foot) into obj1 (the ground): moving the
     * foot by depth along dir separates them, so dir is the normal */
    const int rc = ccdMPRPenetration(&g, &s, &ccd, &depth, &dir, &pos);
    if (rc == -1) return 0;
    if (rc != 0) return -1;
    c->depth = depth;
    c->normal[0] = ccdVec3X(&dir);
    c->normal[1] = ccdVec3Y(&dir);
    c->normal[2] = ccdVec3Z(&dir);
    /* libccd's pos is a point between the two bodies; the law wants the
     * foot's deepest point along the normal: its support point along
     * -normal. */
    ccd_vec3_t minus_n, deepest;
    ccdVec3Set(&minus_n, -c->normal[0], -c->normal[1], -c->normal[2]);
    support_foot(&s, &minus_n, &deepest);
    c->point[0] = ccdVec3X(&deepest);
    c->point[1] = ccdVec3Y(&deepest);
    c->point[2] = ccdVec3Z(&deepest);
    return depth > 0.0;
}

void wb_leg_point_velocity(const double q[4], const double qd[4], int leg, const double p[2], double v[2])
{
    const double w = qd[2 + leg];
    v[0] = qd[0] - w * (p[1] - q[1]);
    v[1] = qd[1] + w * (p[0] - q[0]);
}

void wb_leg_point_moved(const double q0[4], const double q1[4], int leg, const double p0[2], double p1[2])
{
    const double a = q1[2 + leg] - q0[2 + leg], s = sin(a), cm1 = -2.0 * sin(0.5 * a) * sin(0.5 * a);
    const double rx = p0[0] - q0[0], ry = p0[1] - q0[1]; /* from the hip */
    /* p0 + the hip's displacement + (R(a) - I) r, with cos a - 1 written
     * without the cancellation */
    p1[0] = p0[0] + (q1[0] - q0[0]) + cm1 * rx - s * ry;
    p1[1] = p0[1] + (q1[1] - q0[1]) + s * rx + cm1 * ry;
}
