// walkbench — what the Bullet tests read of Bullet itself (bullet_probe.h):
// compiled into the Bullet tests only, never into the engine library.
#include "bullet_probe.h"

#include "bullet_internal.h"

using bta::Engine;

extern "C" {

void wb_bullet_momentum(const void *content, double P[2], double W[2], double F[2])
{
    const Engine *E = static_cast<const Engine *>(content);
    const btVector3 g = E->world->getGravity();
    P[0] = P[1] = W[0] = W[1] = 0;
    for (int i = 0; i < 2; ++i) {
        const bta::Pose L = E->pose(i);
        const double m = E->d.leg[i].m;
        P[0] += m * L.v[0];
        P[1] += m * L.v[1];
        W[0] += m * g.x();
        W[1] += m * g.y();
    }
    F[0] = E->applied[0].f + E->applied[1].f;
    F[1] = E->applied[0].N + E->applied[1].N;
}

void wb_bullet_rows(const void *content, wb_bullet_row out[2])
{
    const bta::Engine *E = static_cast<const bta::Engine *>(content);
    for (int i = 0; i < 2; ++i) {
        const bta::Row &r = E->row[i];
        out[i] = wb_bullet_row{r.on ? 1 : 0, r.delta, r.rate, r.vt, r.rate1, r.vt1};
    }
}

} // extern "C"
