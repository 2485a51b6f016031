/* walkbench — the MuJoCo tests' probe (mujoco_probe.h): reads MuJoCo's
 * data, calls nothing of MuJoCo's. */
#include "mujoco_probe.h"

#include "mujoco_internal.h"

void wb_mujoco_last_step(const void *content, double passive[4], double constraint[4], double q0[4],
                         double qd0[4])
{
    const mja_eng *E = content;
    for (int k = 0; k < MJA_NV; ++k) {
        passive[k] = E->data->qfrc_passive[k];
        constraint[k] = E->data->qfrc_constraint[k];
        q0[k] = E->q0[k];
        qd0[k] = E->qd0[k];
    }
}
