/* walkbench — kinematics and Lagrangian of the paper's walker (walker.h). */
#include "walkbench/walker.h"

#include <math.h>

void wb_walker_pose_move(wb_pose *p, const double q[4])
{
    p->q = q;
    for (int i = 0; i < 2; ++i) {
        p->s[i] = sin(q[WB_TH1 + i]);
        p->c[i] = cos(q[WB_TH1 + i]);
    }
}

wb_pose wb_walker_pose(const wb_desc *d, const double q[4])
{
    wb_pose p;
    p.sg = sin(d->gamma);
    p.cg = cos(d->gamma);
    wb_walker_pose_move(&p, q);
    return p;
}

wb_foot wb_walker_foot(const wb_desc *d, const wb_pose *p, int i, const double qd[4])
{
    const wb_leg *L = &d->leg[i];
    const double a = L->l - L->r, w = qd[WB_TH1 + i], s = p->s[i], c = p->c[i];
    wb_foot f;
    f.delta = -p->q[WB_Y0] + a * c + L->r;
    f.delta_dot = -qd[WB_Y0] - a * s * w;
    f.vt = qd[WB_X0] + a * w * c + L->r * w;
    f.x = p->q[WB_X0] + a * s;
    f.y = -f.delta;
    return f;
}

void wb_walker_mass_matrix(const wb_desc *d, const wb_pose *p, double M[4][4])
{
    const double mt = wb_desc_total_mass(d);
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) M[r][c] = 0.0;
    M[0][0] = M[1][1] = mt;
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        const double mc = L->m * L->c;
        M[0][2 + i] = M[2 + i][0] = mc * p->c[i];
        M[1][2 + i] = M[2 + i][1] = mc * p->s[i];
        M[2 + i][2 + i] = L->m * L->c * L->c + L->J;
    }
}

void wb_walker_bias(const wb_desc *d, const wb_pose *p, const double qd[4], double b[4])
{
    const double mt = wb_desc_total_mass(d);
    b[0] = mt * d->g * p->sg;
    b[1] = -mt * d->g * p->cg;
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        const double w = qd[WB_TH1 + i], mc = L->m * L->c;
        b[0] += mc * w * w * p->s[i];
        b[1] -= mc * w * w * p->c[i];
        /* -dV/dtheta = -m g c sin(theta - gamma) */
        b[2 + i] = -mc * d->g * (p->s[i] * p->cg - p->c[i] * p->sg);
    }
}

void wb_walker_add_contact(const wb_desc *d, const wb_pose *p, int i, double N,
                           double f, double Q[4])
{
    const wb_leg *L = &d->leg[i];
    const double a = L->l - L->r;
    Q[0] += f;
    Q[1] += N;
    /* Virtual work at the foot's material point: its displacement per dtheta
     * is ((l - r) cos th + r, (l - r) sin th) (docs/model.md §2). */
    Q[2 + i] += N * a * p->s[i] + f * (a * p->c[i] + L->r);
}

double wb_walker_kinetic(const wb_desc *d, const wb_pose *p, const double qd[4])
{
    double M[4][4], T = 0.0;
    wb_walker_mass_matrix(d, p, M);
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) T += 0.5 * qd[r] * M[r][c] * qd[c];
    return T;
}

double wb_walker_potential(const wb_desc *d, const wb_pose *p)
{
    const double mt = wb_desc_total_mass(d);
    double V = mt * d->g * (-p->sg * p->q[WB_X0] + p->cg * p->q[WB_Y0]);
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        V += L->m * d->g * L->c * (-p->sg * p->s[i] - p->cg * p->c[i]);
    }
    return V;
}

void wb_mass_to_paper(const double T[4][4], const double Mu[4][4], double M[4][4])
{
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            double sum = 0;
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) sum += T[a][r] * Mu[a][b] * T[b][c];
            M[r][c] = sum;
        }
}
