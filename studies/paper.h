/* walkbench — the paper's studies in one command (`walkbench paper`).
 *
 * Runs every study of Qi, Wang & Li (2010) on the reference core — the
 * stiffness, damping and friction studies (Figs. 8-12), the slope diagrams
 * for several k, c and friction pairs (Figs. 13-15), Table IV's directions
 * of change — measures each claim of docs/model.md §9 with fixed points and
 * sweeps, checks the headline claims on every forced engine, and writes
 * paper.md and paper.html with the plots, claim by claim: holds or does not
 * hold, with the numbers, and paper.json.  Nothing in the model is adjusted
 * to agree.  The parts: studies/paper_internal.h.
 */
#ifndef WALKBENCH_PAPER_H
#define WALKBENCH_PAPER_H

#include "walkbench/desc.h"
#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wb_paper_plan {
    const char *scenario_dir; /**< where table1.ini, table2.ini and the
                                   paper's friction scenarios are */
    const char *out;          /**< output directory */
    int jobs;                 /**< worker processes for the sweeps */
    int progress;             /**< progress lines on stderr */
    const wb_setting *settings; /**< engine settings added to every scenario
                                     (e.g. the reference's tolerances) */
    int nsettings;
    int resume;               /**< skip the studies out/progress journals as
                                   done (journal.h) */
    int quick;                /**< a smoke test, in seconds: of the pooled
                                   studies only the first stiffness's slope
                                   diagram and the reference's headline runs;
                                   the claims that need the others are not
                                   measured, and the report says so */
    double unit_timeout;      /**< wall-clock seconds a study may take
                                   before it is stopped as having no result
                                   (0: no limit; pool.h) */
    const struct wb_stability *stability; /**< `--stability FILE`'s records, for the
                                   report's section "Gait stability" (NULL: none) */
    int nstability;
} wb_paper_plan;

/** Runs the studies and writes out/paper.md, out/paper.html, out/paper.json
 *  and the plots; journals each expensive study (a slope diagram, a
 *  doubling slope, an engine's headline runs) in out/progress as it is
 *  done.  Returns WB_OK when it ran (whatever the claims), WB_ERR_STOPPED
 *  on a stop request (saying what is kept), WB_ERR_INPUT when --resume
 *  meets another plan, WB_ERR_LOST when studies the tool lost (a worker
 *  killed, failed or timed out) leave the paper unwritten (the others are
 *  journaled: --resume computes the lost ones), or an error. */
int wb_paper_run(const wb_paper_plan *plan, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
