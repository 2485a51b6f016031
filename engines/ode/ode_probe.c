/* walkbench — what ODE itself says of one foot (ode_probe.h): compiled
 * into the ODE tests only, never into the engine library. */
#include "ode_probe.h"

#include <string.h>

#include "ode_internal.h"

void wb_ode_probe_foot(void *content, int leg, wb_ode_probe *p)
{
    ode_eng *E = content;
    memset(p, 0, sizeof *p);
    dContactGeom cg;
    if (dCollide(E->foot[leg], E->ground, 1, &cg, sizeof cg) > 0) {
        dVector3 v;
        dBodyGetPointVel(E->body[leg], cg.pos[0], cg.pos[1], cg.pos[2], v);
        p->in_contact = 1;
        p->depth = cg.depth;
        for (int k = 0; k < 3; ++k) {
            p->point[k] = cg.pos[k];
            p->normal[k] = cg.normal[k];
            p->point_vel[k] = v[k];
        }
    }
    const double c = E->d.leg[leg].c;
    dVector3 h, hv;
    dBodyGetRelPointPos(E->body[leg], 0.0, c, 0.0, h);
    dBodyGetRelPointVel(E->body[leg], 0.0, c, 0.0, hv);
    for (int k = 0; k < 3; ++k) {
        p->hip[k] = h[k];
        p->hip_vel[k] = hv[k];
    }
    const dReal *com = dBodyGetPosition(E->body[leg]), *cv = dBodyGetLinearVel(E->body[leg]);
    for (int k = 0; k < 3; ++k) {
        p->com[k] = com[k];
        p->com_vel[k] = cv[k];
    }
    p->theta = E->theta[leg];
    p->omega = dBodyGetAngularVel(E->body[leg])[2];
    p->rate_after = E->rate_after[leg];
}
