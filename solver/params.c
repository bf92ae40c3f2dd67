/*
 * params.c -- resolved config -> struct params, and the consistency checks that
 * look at more than one key (geometry, resolution against the outlet).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config.h"
#include "params.h"

const char *const integrator_name[] = {"rk4", "rk4_rkl2", "leapfrog_rkl2"};

#define GET_REAL(path, dst)                                                                                   \
    do {                                                                                                      \
        if (cfg_real(c, path, &(dst)))                                                                        \
            return cfg_fail(c, path, err, "internal: missing after resolve");                                 \
    } while (0)
#define GET_INT(path, dst)                                                                                    \
    do {                                                                                                      \
        if (cfg_int(c, path, &(dst)))                                                                         \
            return cfg_fail(c, path, err, "internal: missing after resolve");                                 \
    } while (0)
#define GET_BOOL(path, dst)                                                                                   \
    do {                                                                                                      \
        if (cfg_bool(c, path, &(dst)))                                                                        \
            return cfg_fail(c, path, err, "internal: missing after resolve");                                 \
    } while (0)

static int get_string(const struct cfg *c, const char *path, const char **v, struct cfg_error *err)
{
    if (cfg_string(c, path, v))
        return cfg_fail(c, path, err, "internal: missing after resolve");
    return 0;
}

static int read_box(const struct cfg *c, const char *list, int i, struct box *b, int fluid, struct cfg_error *err)
{
    char base[256], p[320];
    const char *s;
    memset(b, 0, sizeof *b);
    cfg_list_elem_path(c, list, i, base, sizeof base);
    snprintf(p, sizeof p, "%s.name", base);
    if (get_string(c, p, &s, err))
        return -1;
    snprintf(b->name, sizeof b->name, "%s", s);
    snprintf(p, sizeof p, "%s.x0", base);
    GET_REAL(p, b->x0);
    snprintf(p, sizeof p, "%s.x1", base);
    GET_REAL(p, b->x1);
    snprintf(p, sizeof p, "%s.y0", base);
    GET_REAL(p, b->y0);
    snprintf(p, sizeof p, "%s.y1", base);
    GET_REAL(p, b->y1);
    if (fluid) {
        snprintf(p, sizeof p, "%s.u0", base);
        GET_REAL(p, b->u0);
        snprintf(p, sizeof p, "%s.v0", base);
        GET_REAL(p, b->v0);
        snprintf(p, sizeof p, "%s.init", base);
        if (get_string(c, p, &s, err))
            return -1;
        b->hydrostatic = strcmp(s, "hydrostatic") == 0;
        b->enabled = 1;
    } else {
        snprintf(p, sizeof p, "%s.enabled", base);
        GET_BOOL(p, b->enabled);
        snprintf(p, sizeof p, "%s.slip", base);
        b->free_slip = -1; /* unset: numerics.boundary's (params_from_cfg) */
        if (cfg_string(c, p, &s) == 0)
            b->free_slip = strcmp(s, "free_slip") == 0;
    }
    if (!(b->x0 < b->x1)) {
        snprintf(p, sizeof p, "%s.x1", base);
        return cfg_fail(c, p, err, "x1 = %g must be larger than x0 = %g", b->x1, b->x0);
    }
    if (!(b->y0 < b->y1)) {
        snprintf(p, sizeof p, "%s.y1", base);
        return cfg_fail(c, p, err, "y1 = %g must be larger than y0 = %g", b->y1, b->y0);
    }
    return 0;
}

/* Interior overlap of two boxes (area > 0). */
static int boxes_overlap(const struct box *a, const struct box *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

/* The refinement zone: inside the domain, at least three coarse kernel supports wide
 * and high (the edge band where h grades is one support, sim.h), and not wholly
 * inside a solid. */
static int check_refinement(const struct cfg *c, const struct params *p, struct cfg_error *err)
{
    if (!p->refine)
        return 0;
    const double tol = 1e-9;
    const char *key[4] = {"resolution.refine_x0", "resolution.refine_x1", "resolution.refine_y0",
                          "resolution.refine_y1"};
    const double v[4] = {p->rz_x0, p->rz_x1, p->rz_y0, p->rz_y1};
    const double lo[4] = {p->dom_x0, p->dom_x0, p->dom_y0, p->dom_y0}, hi[4] = {p->dom_x1, p->dom_x1, p->dom_y1,
                                                                                  p->dom_y1};
    for (int k = 0; k < 4; k++) {
        if (v[k] < lo[k] - tol || v[k] > hi[k] + tol)
            return cfg_fail(c, key[k], err, "%g lies outside the domain [%g, %g]", v[k], lo[k], hi[k]);
    }
    const double min_w = 3.0 * 2.0 * p->h;
    if (!(p->rz_x1 - p->rz_x0 >= min_w - tol))
        return cfg_fail(c, key[1], err, "the zone is %g m wide: at least three kernel supports (%g m) needed",
                        p->rz_x1 - p->rz_x0, min_w);
    if (!(p->rz_y1 - p->rz_y0 >= min_w - tol))
        return cfg_fail(c, key[3], err, "the zone is %g m high: at least three kernel supports (%g m) needed",
                        p->rz_y1 - p->rz_y0, min_w);
    for (int i = 0; i < p->n_solids; i++) {
        const struct box *b = &p->solids[i];
        if (b->enabled && b->x0 <= p->rz_x0 + tol && b->x1 >= p->rz_x1 - tol && b->y0 <= p->rz_y0 + tol &&
            b->y1 >= p->rz_y1 - tol)
            return cfg_fail(c, key[0], err, "the zone lies inside the solid '%s': nothing to refine", b->name);
    }
    return 0;
}

static int check_geometry(const struct cfg *c, struct params *p, struct cfg_error *err)
{
    char path[320];
    const double tol = 1e-9;
    if (!(p->dom_x0 < p->dom_x1))
        return cfg_fail(c, "domain.x1", err, "x1 = %g must be larger than x0 = %g", p->dom_x1, p->dom_x0);
    if (!(p->dom_y0 < p->dom_y1))
        return cfg_fail(c, "domain.y1", err, "y1 = %g must be larger than y0 = %g", p->dom_y1, p->dom_y0);
    if (p->periodic_x && p->dom_x1 - p->dom_x0 < 3.0 * 2.0 * p->h)
        return cfg_fail(c, "domain.x1", err, "a periodic domain must be at least 3 kernel supports (%g m) wide",
                        6.0 * p->h);
    if (p->outflow_x < INFINITY && (p->outflow_x <= p->dom_x0 || p->outflow_x >= p->dom_x1))
        return cfg_fail(c, "domain.outflow_x", err, "%g lies outside the domain [%g, %g]", p->outflow_x, p->dom_x0,
                        p->dom_x1);
    for (int i = 0; i < p->n_solids; i++) {
        const struct box *s = &p->solids[i];
        snprintf(path, sizeof path, "solids.%s", s->name);
        if (s->x0 < p->dom_x0 - tol || s->x1 > p->dom_x1 + tol || s->y0 < p->dom_y0 - tol || s->y1 > p->dom_y1 + tol)
            return cfg_fail(c, path, err,
                            "solid [%g, %g] x [%g, %g] does not lie inside the domain [%g, %g] x [%g, %g]", s->x0,
                            s->x1, s->y0, s->y1, p->dom_x0, p->dom_x1, p->dom_y0, p->dom_y1);
        if (s->enabled && s->x0 >= p->outflow_x)
            return cfg_fail(c, path, err, "solid starts at x = %g, past the outflow at x = %g: outside the flume",
                            s->x0, p->outflow_x);
    }
    for (int i = 0; i < p->n_fluid; i++) {
        const struct box *f = &p->fluid[i];
        snprintf(path, sizeof path, "fluid.%s", f->name);
        if (f->x0 < p->dom_x0 - tol || f->x1 > p->dom_x1 + tol || f->y0 < p->dom_y0 - tol || f->y1 > p->dom_y1 + tol)
            return cfg_fail(c, path, err, "fluid block does not lie inside the domain");
        if (f->x1 - f->x0 < p->dx || f->y1 - f->y0 < p->dx)
            return cfg_fail(c, path, err, "fluid block %g x %g m is smaller than one particle (dx = %g m)",
                            f->x1 - f->x0, f->y1 - f->y0, p->dx);
        if (f->x1 > p->outflow_x)
            return cfg_fail(c, path, err, "fluid block reaches past the outflow at x = %g", p->outflow_x);
        for (int j = 0; j < p->n_solids; j++)
            if (p->solids[j].enabled && boxes_overlap(f, &p->solids[j]))
                return cfg_fail(c, path, err, "fluid block overlaps the solid '%s'", p->solids[j].name);
        for (int j = 0; j < i; j++)
            if (boxes_overlap(f, &p->fluid[j]))
                return cfg_fail(c, path, err, "fluid block overlaps the fluid block '%s'", p->fluid[j].name);
    }
    /* Openings between solids (the bottom outlet is the gap between the barrier and
     * the bed): no particle fits through one narrower than dx (an input error), and
     * one of 1 to 2 dx is only a rough representation (a warning: the quick preset
     * runs the 1 cm outlet at dx = 1 cm). */
    for (int i = 0; i < p->n_solids; i++) {
        const struct box *a = &p->solids[i];
        if (!a->enabled)
            continue;
        for (int j = 0; j < p->n_solids; j++) {
            const struct box *b = &p->solids[j];
            if (j == i || !b->enabled)
                continue;
            int x_overlap = a->x0 < b->x1 && b->x0 < a->x1;
            int y_overlap = a->y0 < b->y1 && b->y0 < a->y1;
            double gap = -1.0;
            const char *key = "y0";
            if (x_overlap && a->y0 >= b->y1)
                gap = a->y0 - b->y1;
            else if (y_overlap && a->x0 >= b->x1) {
                gap = a->x0 - b->x1;
                key = "x0";
            }
            if (gap > tol && gap < p->dx - tol) {
                snprintf(path, sizeof path, "solids.%s.%s", a->name, key);
                return cfg_fail(c, path, err,
                                "the opening between '%s' and '%s' is %g m = %.2f dx: narrower than one particle "
                                "(resolution.dx = %g m is too coarse for it)",
                                a->name, b->name, gap, gap / p->dx, p->dx);
            }
            if (gap > tol && gap < 2.0 * p->dx - tol && p->n_warnings < PARAMS_MAX_WARNINGS) {
                snprintf(path, sizeof path, "solids.%s.%s", a->name, key);
                char where[300];
                cfg_where(c, path, where, sizeof where);
                snprintf(p->warnings[p->n_warnings++], sizeof p->warnings[0],
                         "%s: key '%s': the opening between '%s' and '%s' is only %.2f dx wide: the flow through "
                         "it is roughly resolved (2 dx or more recommended)",
                         where, path, a->name, b->name, gap / p->dx);
            }
        }
    }
    for (int i = 0; i < p->n_sections; i++) {
        const struct section *s = &p->sections[i];
        snprintf(path, sizeof path, "monitors.sections.%s", s->name);
        if (!(s->x0 < s->x1))
            return cfg_fail(c, path, err, "x1 = %g must be larger than x0 = %g", s->x1, s->x0);
        if (s->x0 < p->dom_x0 || s->x1 > p->dom_x1)
            return cfg_fail(c, path, err, "section lies outside the domain");
    }
    if (p->upstream_x < INFINITY && (p->upstream_x < p->dom_x0 || p->upstream_x > p->dom_x1))
        return cfg_fail(c, "monitors.upstream_x", err, "%g lies outside the domain", p->upstream_x);
    return check_refinement(c, p, err);
}

int params_from_cfg(const struct cfg *c, struct params *p, struct cfg_error *err)
{
    const char *s;
    memset(p, 0, sizeof *p);
    if (get_string(c, "scene", &s, err))
        return -1;
    snprintf(p->scene, sizeof p->scene, "%s", s);
    if (get_string(c, "description", &s, err))
        return -1;
    snprintf(p->description, sizeof p->description, "%s", s);

    GET_REAL("resolution.dx", p->dx);
    GET_REAL("resolution.h_over_dx", p->h_over_dx);
    p->h = p->h_over_dx * p->dx;
    {
        static const char *const rk[4] = {"resolution.refine_x0", "resolution.refine_x1", "resolution.refine_y0",
                                          "resolution.refine_y1"};
        double *rv[4] = {&p->rz_x0, &p->rz_x1, &p->rz_y0, &p->rz_y1};
        int have = 0;
        for (int k = 0; k < 4; k++)
            have += cfg_real(c, rk[k], rv[k]) == 0;
        if (have != 0 && have != 4)
            for (int k = 0; k < 4; k++)
                if (cfg_real(c, rk[k], rv[k]) != 0)
                    return cfg_fail(c, "resolution", err, "missing key '%s': a refinement zone needs all four "
                                    "of refine_x0, refine_x1, refine_y0, refine_y1", rk[k]);
        p->refine = have == 4;
        if (cfg_bool(c, "resolution.refine_merge", &p->refine_merge))
            p->refine_merge = 0;
        if (p->refine_merge && !p->refine)
            return cfg_fail(c, "resolution.refine_merge", err,
                            "true needs a refinement zone (resolution.refine_x0, _x1, _y0, _y1)");
    }
    GET_REAL("time.end", p->t_end);
    GET_REAL("gravity.g", p->g);
    GET_REAL("gravity.theta_deg", p->theta_deg);
    GET_REAL("gravity.ramp_time", p->g_ramp);
    double th = p->theta_deg * M_PI / 180.0;
    p->gx = p->g * sin(th);
    p->gy = -p->g * cos(th);
    if (fabs(p->gy) < 1e-12 * p->g)
        p->gy = 0.0; /* theta = 90: exactly along x */

    GET_REAL("material.rho0", p->rho0);
    if (get_string(c, "material.rheology", &s, err))
        return -1;
    p->rheo.model = strcmp(s, "newtonian") == 0 ? RHEO_NEWTONIAN : RHEO_HERSCHEL_BULKLEY;
    GET_REAL("material.mu", p->rheo.mu);
    GET_REAL("material.tau_y", p->rheo.tau_y);
    GET_REAL("material.k", p->rheo.k);
    GET_REAL("material.n", p->rheo.n);
    GET_REAL("material.gamma_dot_c", p->rheo.gamma_dot_c);
    if (get_string(c, "material.yield", &s, err))
        return -1;
    p->rheo.yield = strcmp(s, "mohr_coulomb") == 0 ? YIELD_MOHR_COULOMB : YIELD_CONSTANT;
    GET_REAL("material.phi_deg", p->rheo.phi_deg);
    GET_REAL("material.cohesion", p->rheo.cohesion);
    if (p->rheo.model == RHEO_HERSCHEL_BULKLEY && p->rheo.k <= 0.0)
        return cfg_fail(c, "material.k", err, "herschel_bulkley needs a consistency k > 0");

    GET_REAL("eos.cs", p->cs);
    GET_REAL("eos.p0", p->p0);

    if (get_string(c, "numerics.integrator", &s, err))
        return -1;
    p->integrator = strcmp(s, "rk4_rkl2") == 0        ? INTEGRATOR_RK4_RKL2
                    : strcmp(s, "leapfrog_rkl2") == 0 ? INTEGRATOR_LEAPFROG_RKL2
                                                      : INTEGRATOR_RK4;
    if (get_string(c, "numerics.boundary", &s, err))
        return -1;
    p->boundary = strcmp(s, "ghost_freeslip") == 0 ? BOUNDARY_GHOST_FREESLIP : BOUNDARY_GHOST_NOSLIP;
    if (get_string(c, "numerics.visc_dt", &s, err))
        return -1;
    p->visc_dt = strcmp(s, "fixed") == 0 ? VISC_DT_FIXED : VISC_DT_GERSHGORIN;
    GET_REAL("numerics.cfl", p->cfl);
    GET_REAL("numerics.c_visc", p->c_visc_fixed);
    GET_REAL("numerics.c_visc_gershgorin", p->c_visc);
    GET_REAL("numerics.c_force", p->c_force);
    GET_REAL("numerics.delta", p->delta);
    if (get_string(c, "numerics.viscous_form", &s, err))
        return -1;
    p->viscous_form = strcmp(s, "monaghan") == 0 ? VISCOUS_MONAGHAN : VISCOUS_MORRIS;
    GET_BOOL("numerics.shifting", p->shifting);
    GET_BOOL("numerics.shifting_surface", p->shifting_surface);
    if (get_string(c, "numerics.surface_shift", &s, err))
        return -1;
    p->surface_shift_tangential = strcmp(s, "tangential") == 0;
    GET_REAL("numerics.shift_r", p->shift_r);
    GET_REAL("numerics.shift_n", p->shift_n);
    GET_REAL("numerics.shift_umax", p->shift_umax);
    GET_REAL("numerics.fs_lambda_surface", p->fs_lambda_surface);
    GET_REAL("numerics.fs_lambda_inner", p->fs_lambda_inner);
    if (!(p->fs_lambda_surface <= p->fs_lambda_inner))
        return cfg_fail(c, "numerics.fs_lambda_inner", err, "must not be below fs_lambda_surface = %g",
                        p->fs_lambda_surface);
    GET_REAL("numerics.mls_min_det", p->mls_min_det);
    GET_BOOL("numerics.wall_clamp", p->wall_clamp);
    GET_BOOL("numerics.viscous_merge", p->viscous_merge);
    if (cfg_int(c, "numerics.viscous_every", &p->viscous_every))
        p->viscous_every = 1;
    if (p->viscous_every > 1 && !p->viscous_merge)
        return cfg_fail(c, "numerics.viscous_every", err, "%d needs numerics.viscous_merge = true",
                        p->viscous_every);
    if (get_string(c, "numerics.viscous_sts", &s, err))
        return -1;
    p->sts = strcmp(s, "rkl1") == 0 ? STS_RKL1 : STS_RKL2;
    GET_REAL("numerics.skin_over_h", p->skin_over_h);
    GET_INT("numerics.sort_every", p->sort_every);
    GET_INT("numerics.rkl2_max_stages", p->rkl2_max_stages);

    GET_REAL("domain.x0", p->dom_x0);
    GET_REAL("domain.x1", p->dom_x1);
    GET_REAL("domain.y0", p->dom_y0);
    GET_REAL("domain.y1", p->dom_y1);
    GET_BOOL("domain.periodic_x", p->periodic_x);
    if (cfg_real(c, "domain.outflow_x", &p->outflow_x))
        p->outflow_x = INFINITY;

    p->n_fluid = cfg_list_length(c, "fluid");
    if (p->n_fluid == 0)
        return cfg_fail(c, "fluid", err, "at least one fluid block is needed");
    if (p->n_fluid > PARAMS_MAX_BOXES)
        return cfg_fail(c, "fluid", err, "at most %d fluid blocks", PARAMS_MAX_BOXES);
    for (int i = 0; i < p->n_fluid; i++)
        if (read_box(c, "fluid", i, &p->fluid[i], 1, err))
            return -1;
    p->n_solids = cfg_list_length(c, "solids");
    if (p->n_solids > PARAMS_MAX_BOXES)
        return cfg_fail(c, "solids", err, "at most %d solids", PARAMS_MAX_BOXES);
    for (int i = 0; i < p->n_solids; i++) {
        if (read_box(c, "solids", i, &p->solids[i], 0, err))
            return -1;
        if (p->solids[i].free_slip < 0)
            p->solids[i].free_slip = p->boundary == BOUNDARY_GHOST_FREESLIP;
    }

    GET_REAL("monitors.interval", p->monitor_interval);
    if (cfg_real(c, "monitors.upstream_x", &p->upstream_x))
        p->upstream_x = INFINITY;
    p->n_sections = cfg_list_length(c, "monitors.sections");
    if (p->n_sections > PARAMS_MAX_SECTIONS)
        return cfg_fail(c, "monitors.sections", err, "at most %d sections", PARAMS_MAX_SECTIONS);
    for (int i = 0; i < p->n_sections; i++) {
        char base[256], q[320];
        struct section *sec = &p->sections[i];
        cfg_list_elem_path(c, "monitors.sections", i, base, sizeof base);
        snprintf(q, sizeof q, "%s.name", base);
        if (get_string(c, q, &s, err))
            return -1;
        snprintf(sec->name, sizeof sec->name, "%s", s);
        snprintf(q, sizeof q, "%s.kind", base);
        if (get_string(c, q, &s, err))
            return -1;
        sec->kind = strcmp(s, "depth") == 0 ? SECTION_DEPTH : SECTION_DISCHARGE;
        snprintf(q, sizeof q, "%s.x0", base);
        GET_REAL(q, sec->x0);
        snprintf(q, sizeof q, "%s.x1", base);
        GET_REAL(q, sec->x1);
    }
    GET_BOOL("monitors.stop_when_settled", p->stop_when_settled);
    GET_REAL("monitors.settle_ek", p->settle_ek);
    GET_REAL("monitors.settle_after", p->settle_after);
    GET_REAL("monitors.settle_window", p->settle_window);

    GET_REAL("output.interval", p->output_interval);
    GET_REAL("checkpoint.interval", p->ckpt_interval);
    GET_REAL("checkpoint.wall_interval", p->ckpt_wall_interval);
    GET_INT("checkpoint.keep", p->ckpt_keep);
    GET_REAL("diagnostics.rho_band", p->rho_band);

    return check_geometry(c, p, err);
}

int params_load(const char *path, const char *const *sets, int n_sets, struct cfg **out_cfg, struct params *p,
                struct cfg_error *err)
{
    struct cfg *c = NULL;
    *out_cfg = NULL;
    if (cfg_load(&c, path, err))
        return -1;
    for (int i = 0; i < n_sets; i++)
        if (cfg_set(c, sets[i], err)) {
            cfg_free(c);
            return -1;
        }
    if (cfg_resolve(c, err) || params_from_cfg(c, p, err)) {
        cfg_free(c);
        return -1;
    }
    *out_cfg = c;
    return 0;
}
