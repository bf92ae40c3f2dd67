/* timestep.c -- see timestep.h. */
#include <math.h>

#include "sim.h"
#include "timestep.h"

const char *const dt_limit_name[] = {"acoustic", "force", "viscous", "end"};

double timestep_compute(struct sim *s, double z_visc)
{
    const struct params *p = &s->par;
    const double h = sim_h_min(s); /* the fine level's with a refinement zone (sim.h) */
    double dt = p->cfl * h / (p->cs + s->stats.umax);
    int lim = DT_ACOUSTIC;
    if (s->stats.amax > 0.0) {
        double df = p->c_force * sqrt(h / s->stats.amax);
        if (df < dt) {
            dt = df;
            lim = DT_FORCE;
        }
    }
    if (z_visc > 0.0) {
        double dv = INFINITY;
        if (p->visc_dt == VISC_DT_FIXED) {
            if (s->stats.eta_max > 0.0)
                dv = p->c_visc_fixed * h * h * p->rho0 / s->stats.eta_max;
        } else if (s->stats.visc_rate > 0.0) {
            dv = p->c_visc * z_visc / s->stats.visc_rate;
        }
        if (dv < dt) {
            dt = dv;
            lim = DT_VISCOUS;
        }
    }
    s->dt_limit = lim;
    return dt;
}
