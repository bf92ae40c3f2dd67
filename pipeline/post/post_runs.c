/*
 * post_runs.c -- what dfsph-post reads from a run directory (layouts in
 * docs/files.md): the monitor series (monitors.h5), the run's resolved config and
 * code version (final.h5 attributes), its wall time (timing.txt, when the cases
 * table has none) and particle snapshots for the flow-field figures. monitors.h5
 * and final.h5 are sealed files (io.h): opened through io_open_sealed, so a damaged
 * or unsealed one is refused before HDF5 parses it.
 */
#include <errno.h>
#include <hdf5.h>
#include <libconfig.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "config.h"
#include "io.h"
#include "params.h"
#include "post.h"

/*
 * The numerics signature of a run: the lines of its physics-only config dump
 * (cfg_dump: every key of the table, defaults filled in, in the table's order) under
 * numerics., material. and eos., resolution.h_over_dx and the refinement zone's
 * resolution.refine_* (absent on a uniform run); not numerics.sort_every,
 * the round-off member (post_case.sort_every). Read off the key table, so a key added
 * to it joins the signature by itself: the hand-written list this replaces had
 * missed the free-surface thresholds, the MLS floor and the wall clamp (4300b9d) and
 * still missed eos.p0. 0 when it does not fit.
 */
static int numerics_signature(const char *dump, char *out, size_t cap)
{
    static const char *const prefix[] = {"numerics.", "material.", "eos.", "resolution.h_over_dx ",
                                         "resolution.refine_"};
    size_t len = 0;
    out[0] = '\0';
    for (const char *line = dump; *line;) {
        const char *end = strchr(line, '\n');
        size_t ll = end ? (size_t)(end - line) : strlen(line);
        int keep = 0;
        for (size_t k = 0; k < sizeof prefix / sizeof prefix[0]; k++)
            keep |= strncmp(line, prefix[k], strlen(prefix[k])) == 0;
        if (keep && strncmp(line, "numerics.sort_every ", 20) != 0) {
            if (len + ll + 2 > cap)
                return 0;
            memcpy(out + len, line, ll);
            len += ll;
            out[len++] = ' ';
            out[len] = '\0';
        }
        line += ll + (end ? 1 : 0);
    }
    return 1;
}

int post_case_resolve(struct post_case *c, const char *config_text, const char *origin, char *msg, size_t n)
{
    struct cfg *cf = NULL;
    struct cfg_error err;
    struct params *p = calloc(1, sizeof *p);
    if (!p) {
        snprintf(msg, n, "out of memory");
        return -1;
    }
    if (cfg_load_string(&cf, config_text, origin, &err) || cfg_resolve(cf, &err) || params_from_cfg(cf, p, &err)) {
        snprintf(msg, n, "%s: the configuration cannot be read: %s", origin, err.msg);
        cfg_free(cf);
        free(p);
        return -1;
    }
    char *dump = cfg_dump(cf, 1);
    cfg_free(cf);
    const int sig_ok = numerics_signature(dump, c->numerics, sizeof c->numerics);
    free(dump);
    if (!sig_ok) {
        snprintf(msg, n, "%s: the numerics settings are longer than %zu characters", origin, sizeof c->numerics);
        free(p);
        return -1;
    }
    c->theta_deg = p->theta_deg;
    c->g = p->g;
    c->dx = p->dx;
    c->t_end_cfg = p->t_end;
    c->upstream_x = p->upstream_x;
    c->rho0 = p->rho0;
    c->tau_y = p->rheo.model == RHEO_HERSCHEL_BULKLEY ? p->rheo.tau_y : 0.0;
    c->wet_x0 = INFINITY;
    for (int i = 0; i < p->n_fluid; i++)
        c->wet_x0 = fmin(c->wet_x0, p->fluid[i].x0);
    c->output_interval = p->output_interval;
    c->hc_m = NAN;
    c->barrier_x0 = c->barrier_x1 = NAN;
    c->kind = KIND_FREE;
    for (int i = 0; i < p->n_solids; i++)
        if (strcmp(p->solids[i].name, "barrier") == 0 && p->solids[i].enabled) {
            c->hc_m = p->solids[i].y0;
            c->barrier_x0 = p->solids[i].x0;
            c->barrier_x1 = p->solids[i].x1;
            c->kind = c->hc_m > 0 ? KIND_OPEN : KIND_CLOSED;
        }
    c->depth_section[0] = c->discharge_section[0] = '\0';
    for (int k = p->n_sections - 1; k >= 0; k--) { /* the first of each kind wins */
        const struct section *s = &p->sections[k];
        if (s->kind == SECTION_DEPTH) {
            snprintf(c->depth_section, sizeof c->depth_section, "%s", s->name);
            c->section_depth_x0 = s->x0;
            c->section_depth_x1 = s->x1;
        } else {
            snprintf(c->discharge_section, sizeof c->discharge_section, "%s", s->name);
            c->section_q_x0 = s->x0;
            c->section_q_x1 = s->x1;
        }
    }
    snprintf(c->settings, sizeof c->settings,
             "dx = %g m, h/dx = %g, integrator %s, cs = %g m/s, rho0 = %g kg/m^3, %s tau_y = %g Pa, K = %g Pa s^n, "
             "n = %g, gamma_dot_c = %g 1/s, delta = %g, shifting %s, time.end = %g s, monitors every %g s, "
             "snapshots every %g s, outflow at x = %g m",
             p->dx, p->h_over_dx, integrator_name[p->integrator], p->cs, p->rho0,
             p->rheo.model == RHEO_NEWTONIAN ? "Newtonian" : "Herschel-Bulkley", p->rheo.tau_y, p->rheo.k, p->rheo.n,
             p->rheo.gamma_dot_c, p->delta, p->shifting ? "on" : "off", p->t_end, p->monitor_interval,
             p->output_interval, p->outflow_x);
    c->sort_every = p->sort_every;
    free(p);
    if (!c->depth_section[0] || !c->discharge_section[0]) {
        snprintf(msg, n, "%s: the scene has no monitor section of kind %s (model.md §4 needs both)", origin,
                 !c->depth_section[0] ? "depth" : "discharge");
        return -1;
    }
    if (!isfinite(c->upstream_x)) {
        snprintf(msg, n, "%s: monitors.upstream_x is not set: the retained mass (RE) is not monitored", origin);
        return -1;
    }
    return 0;
}

/* Read a whole 1D float64 dataset; *rows gets its length. NULL with msg. */
static double *read_column(hid_t f, const char *file, const char *name, int *rows, char *msg, size_t n)
{
    htri_t ex = 1;
    {
        /* H5Lexists needs every intermediate group to exist */
        char path[128];
        snprintf(path, sizeof path, "%s", name);
        for (char *p = strchr(path + 1, '/'); p && ex > 0; p = strchr(p + 1, '/')) {
            *p = '\0';
            ex = H5Lexists(f, path, H5P_DEFAULT);
            *p = '/';
        }
        if (ex > 0)
            ex = H5Lexists(f, path, H5P_DEFAULT);
    }
    if (ex <= 0) {
        snprintf(msg, n, "%s: series '%s' is missing", file, name);
        return NULL;
    }
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0) {
        snprintf(msg, n, "%s: series '%s' cannot be opened (damaged file)", file, name);
        return NULL;
    }
    hsize_t dims[1];
    if (io_dataset_shape(d, 1, sizeof(double), dims) != 1) {
        H5Dclose(d);
        snprintf(msg, n, "%s: series '%s' is not a one-dimensional series stored in the file (damaged file)", file,
                 name);
        return NULL;
    }
    double *v = malloc((size_t)(dims[0] > 0 ? dims[0] : 1) * sizeof *v);
    if (!v) {
        H5Dclose(d);
        snprintf(msg, n, "out of memory");
        return NULL;
    }
    herr_t e = dims[0] > 0 ? H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) : 0;
    H5Dclose(d);
    if (e < 0) {
        free(v);
        snprintf(msg, n, "%s: series '%s' cannot be read (checksum error or truncated: the file is damaged)", file,
                 name);
        return NULL;
    }
    *rows = (int)dims[0];
    return v;
}

/* Open a sealed run file (monitors.h5, final.h5: io.h), its trailer checked before
 * HDF5 parses a byte; -1 with "PATH: why" (`missing` when there is no file). */
static hid_t open_run_file(const char *path, const char *missing, char *msg, size_t n)
{
    char why[600];
    hid_t f = io_open_sealed(path, why, sizeof why);
    if (f < 0)
        snprintf(msg, n, "%s: %s", path, access(path, F_OK) == 0 ? why : missing);
    return f;
}

static int load_monitors(struct post_case *c, const char *path, char *msg, size_t n)
{
    hid_t f = open_run_file(path, "missing: the run has no monitor series", msg, n);
    if (f < 0)
        return -1;
    char hname[128], uname[128], nname[128], qname[128], ename[128];
    snprintf(hname, sizeof hname, "%s/h", c->depth_section);
    snprintf(nname, sizeof nname, "%s/n", c->depth_section);
    snprintf(uname, sizeof uname, "%s/u", c->depth_section);
    snprintf(qname, sizeof qname, "%s/Q", c->discharge_section);
    snprintf(ename, sizeof ename, "%s/Ek", c->discharge_section);
    const char *names[] = {"time", hname, uname, nname, qname, ename, "mass/upstream", "mass/total"};
    double **dst[] = {&c->s.t, &c->s.h, &c->s.u, &c->s.np, &c->s.q, &c->s.ek, &c->s.m_up, &c->s.m_tot};
    int rows0 = -1, rc = 0;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        int rows = 0;
        *dst[k] = read_column(f, path, names[k], &rows, msg, n);
        if (!*dst[k]) {
            rc = -1;
            break;
        }
        if (rows0 >= 0 && rows != rows0) {
            snprintf(msg, n, "%s: series '%s' has %d samples, '/time' %d (damaged file)", path, names[k], rows, rows0);
            rc = -1;
            break;
        }
        rows0 = rows;
    }
    H5Fclose(f);
    if (rc)
        return -1;
    c->s.n = rows0;
    if (rows0 < 2) {
        snprintf(msg, n, "%s: %d samples: the series is empty", path, rows0);
        return -1;
    }
    for (int i = 0; i < rows0; i++) {
        double *v[] = {c->s.t, c->s.h, c->s.u, c->s.np, c->s.q, c->s.ek, c->s.m_up, c->s.m_tot};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            if (!isfinite(v[k][i])) {
                snprintf(msg, n, "%s: series '%s' sample %d is not a finite number", path, names[k], i);
                return -1;
            }
        if (i > 0 && !(c->s.t[i] > c->s.t[i - 1])) {
            snprintf(msg, n, "%s: '/time' does not increase at sample %d (%.9g after %.9g)", path, i, c->s.t[i],
                     c->s.t[i - 1]);
            return -1;
        }
    }
    return 0;
}

/* "wall <s>" from DIR/timing.txt; NAN if absent */
static double timing_wall(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NAN;
    char line[256];
    double w = NAN;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "wall %lf", &w) == 1)
            break;
    fclose(f);
    return w;
}

int post_case_load(struct post_case *c, const char *root, char *msg, size_t n)
{
    char dir[4096], path[4200];
    if (c->run_dir[0] == '/')
        snprintf(dir, sizeof dir, "%s", c->run_dir);
    else
        snprintf(dir, sizeof dir, "%s/%s", root, c->run_dir);

    /* the run's own configuration and code version (final.h5 marks a finished run) */
    snprintf(path, sizeof path, "%s/final.h5", dir);
    hid_t f = open_run_file(path, "missing, although the case has status 'done'", msg, n);
    if (f < 0)
        return -1;
    char *config = io_get_attr_string(f, "config");
    c->code_version = io_get_attr_string(f, "code_version");
    H5Fclose(f);
    if (!config) {
        snprintf(msg, n, "%s: no 'config' attribute (damaged file)", path);
        return -1;
    }
    double db_theta = c->theta_deg, db_hc = c->hc_m;
    enum case_kind db_kind = c->kind;
    int rc = post_case_resolve(c, config, path, msg, n);
    free(config);
    if (rc)
        return -1;
    /* the run must be the case the database says it is */
    if (fabs(c->theta_deg - db_theta) > 1e-9 || c->kind != db_kind ||
        (c->kind != KIND_FREE && fabs(c->hc_m - db_hc) > 1e-9)) {
        snprintf(msg, n,
                 "%s: the run is theta = %g deg, %s dam (Hc = %g m), but the study database says case '%s' is "
                 "theta = %g deg, %s (Hc = %g m)",
                 path, c->theta_deg, post_kind_name(c->kind), c->hc_m, c->id, db_theta, post_kind_name(db_kind), db_hc);
        return -1;
    }

    snprintf(path, sizeof path, "%s/monitors.h5", dir);
    if (load_monitors(c, path, msg, n))
        return -1;
    if (!isfinite(c->wall_s)) {
        snprintf(path, sizeof path, "%s/timing.txt", dir);
        c->wall_s = timing_wall(path);
    }
    c->has_results = 1;
    return 0;
}

/* ---------------------------------------------------------------- snapshots */

int post_run_load(struct post_case *c, const char *dir, char *msg, size_t n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/config.resolved.cfg", dir);
    char *config = read_file_from(path, 0, SIZE_MAX);
    if (!config) {
        snprintf(msg, n, "%s: %s (not a run directory of dfsph-solve?)", path, strerror(errno));
        return -1;
    }
    /* the case's name: the folder's own name ("runs/i25/" -> i25) */
    char name[4096];
    snprintf(name, sizeof name, "%s", dir);
    for (size_t k = strlen(name); k > 1 && name[k - 1] == '/'; k--)
        name[k - 1] = '\0';
    const char *base = strrchr(name, '/');
    c->id = strdup(base && base[1] ? base + 1 : name);
    c->run_dir = strdup(dir);
    c->status = strdup("run");
    int rc = c->id && c->run_dir && c->status ? post_case_resolve(c, config, path, msg, n) : -1;
    free(config);
    if (rc)
        return -1;
    snprintf(path, sizeof path, "%s/monitors.h5", dir);
    if (load_monitors(c, path, msg, n))
        return -1;
    c->has_results = 1;
    return 0;
}

int post_snapshot_read(const char *path, struct snapshot *sn, char *msg, size_t n)
{
    memset(sn, 0, sizeof *sn);
    char why[600];
    hid_t f = io_open_output(path, why, sizeof why); /* final.h5 is sealed, snapshots are not */
    if (f < 0) {
        snprintf(msg, n, "%s: %s", path, why);
        return -1;
    }
    io_get_attr_double(f, "time", &sn->t);
    int rc = -1;
    hid_t dpos = -1, dvel = -1, dp = -1, dk = -1;
    double *xy = NULL, *uv = NULL;
    dpos = H5Dopen2(f, "particles/position", H5P_DEFAULT);
    dvel = H5Dopen2(f, "particles/velocity", H5P_DEFAULT);
    dp = H5Dopen2(f, "particles/pressure", H5P_DEFAULT);
    dk = H5Dopen2(f, "particles/kind", H5P_DEFAULT);
    if (dpos >= 0 && dvel >= 0 && dp >= 0 && dk >= 0) {
        /* all four of the same length, or none is read (H5S_ALL reads a whole extent) */
        hsize_t dk1[1], dp1[1], dpos2[2], dvel2[2];
        int shapes_ok = io_dataset_shape(dk, 1, sizeof(int), dk1) == 1 &&
                        io_dataset_shape(dp, 1, sizeof(double), dp1) == 1 &&
                        io_dataset_shape(dpos, 2, sizeof(double), dpos2) == 2 &&
                        io_dataset_shape(dvel, 2, sizeof(double), dvel2) == 2 && dp1[0] == dk1[0] &&
                        dpos2[0] == dk1[0] && dvel2[0] == dk1[0] && dpos2[1] == 2 && dvel2[1] == 2;
        int np = shapes_ok ? (int)dk1[0] : -1;
        size_t m = (size_t)(np > 0 ? np : 1);
        xy = malloc(2 * m * sizeof(double));
        uv = malloc(2 * m * sizeof(double));
        sn->x = malloc(m * sizeof(double));
        sn->y = malloc(m * sizeof(double));
        sn->speed = malloc(m * sizeof(double));
        sn->p = malloc(m * sizeof(double));
        sn->kind = malloc(m * sizeof(int));
        if (np >= 0 && xy && uv && sn->x && sn->y && sn->speed && sn->p && sn->kind &&
            (np == 0 || (H5Dread(dpos, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xy) >= 0 &&
                         H5Dread(dvel, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, uv) >= 0 &&
                         H5Dread(dp, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, sn->p) >= 0 &&
                         H5Dread(dk, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, sn->kind) >= 0))) {
            for (int i = 0; i < np; i++) {
                sn->x[i] = xy[2 * i];
                sn->y[i] = xy[2 * i + 1];
                sn->speed[i] = hypot(uv[2 * i], uv[2 * i + 1]);
            }
            sn->n = np;
            rc = 0;
        }
    }
    if (dpos >= 0)
        H5Dclose(dpos);
    if (dvel >= 0)
        H5Dclose(dvel);
    if (dp >= 0)
        H5Dclose(dp);
    if (dk >= 0)
        H5Dclose(dk);
    free(xy);
    free(uv);
    if (rc == 0 && H5Lexists(f, "particles/viscosity", H5P_DEFAULT) > 0) {
        /* optional: only the run report colours by it */
        hid_t dv = H5Dopen2(f, "particles/viscosity", H5P_DEFAULT);
        hsize_t dv1[1];
        sn->visc = malloc((size_t)(sn->n > 0 ? sn->n : 1) * sizeof(double));
        if (dv < 0 || !sn->visc || io_dataset_shape(dv, 1, sizeof(double), dv1) != 1 || dv1[0] != (hsize_t)sn->n ||
            (sn->n > 0 && H5Dread(dv, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, sn->visc) < 0))
            rc = -1;
        if (dv >= 0)
            H5Dclose(dv);
    }
    H5Fclose(f);
    if (rc) {
        snprintf(msg, n, "%s: the particle datasets cannot be read (damaged file)", path);
        post_snapshot_free(sn);
    }
    return rc;
}

void post_snapshot_free(struct snapshot *sn)
{
    free(sn->x);
    free(sn->y);
    free(sn->speed);
    free(sn->p);
    free(sn->visc);
    free(sn->kind);
    memset(sn, 0, sizeof *sn);
}

void post_snapshots_extent(const struct snapshot *sn, int ns, double *xmin, double *xmax, double *ymin, double *ytop)
{
    *xmin = *ymin = INFINITY;
    *xmax = *ytop = -INFINITY;
    for (int k = 0; k < ns; k++)
        for (int i = 0; i < sn[k].n; i++) {
            *xmin = fmin(*xmin, sn[k].x[i]);
            *xmax = fmax(*xmax, sn[k].x[i]);
            *ymin = fmin(*ymin, sn[k].y[i]);
            if (sn[k].kind[i] == 0)
                *ytop = fmax(*ytop, sn[k].y[i]);
        }
}

void post_snapshot_cases(const struct post_study *st, const char *root, char *buf, size_t n)
{
    buf[0] = '\0';
    char path[4200];
    if (st->study_file && st->study_file[0]) {
        if (st->study_file[0] == '/')
            snprintf(path, sizeof path, "%s", st->study_file);
        else
            snprintf(path, sizeof path, "%s/%s", root, st->study_file);
        config_t cf;
        config_init(&cf);
        if (config_read_file(&cf, path) == CONFIG_TRUE) {
            const config_setting_t *l = config_lookup(&cf, "report.snapshot_cases");
            for (int i = 0; l && i < config_setting_length(l); i++) {
                const char *id = config_setting_get_string_elem(l, (unsigned)i);
                if (id && strlen(buf) + strlen(id) + 2 < n)
                    snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", buf[0] ? "," : "", id);
            }
        }
        config_destroy(&cf);
        if (buf[0])
            return;
    }
    if (st->n_theta == 0)
        return;
    const double th = st->theta[st->n_theta / 2];
    int free_i = -1, closed_i = -1, open_idx[64], n_open = 0;
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        if (fabs(c->theta_deg - th) > 1e-9)
            continue;
        if (c->kind == KIND_FREE && free_i < 0)
            free_i = i;
        else if (c->kind == KIND_CLOSED && closed_i < 0)
            closed_i = i;
        else if (c->kind == KIND_OPEN && n_open < 64)
            open_idx[n_open++] = i;
    }
    for (int a = 1; a < n_open; a++) /* by outlet height */
        for (int b = a; b > 0 && st->c[open_idx[b - 1]].hc_m > st->c[open_idx[b]].hc_m; b--) {
            int t = open_idx[b];
            open_idx[b] = open_idx[b - 1];
            open_idx[b - 1] = t;
        }
    int pick[3] = {free_i, closed_i, n_open ? open_idx[(n_open - 1) / 2] : -1};
    for (int k = 0; k < 3; k++)
        if (pick[k] >= 0 && strlen(buf) + strlen(st->c[pick[k]].id) + 2 < n)
            snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", buf[0] ? "," : "", st->c[pick[k]].id);
}
