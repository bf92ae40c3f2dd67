/* monitor.c -- the time series of model.md §4; see monitor.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "monitor.h"
#include "sim.h"

static void add_col(struct monitor *m, const char *name, const char *units)
{
    if (m->ncols >= MONITOR_MAX_COLS)
        return;
    snprintf(m->name[m->ncols], sizeof m->name[0], "%s", name);
    snprintf(m->units[m->ncols], sizeof m->units[0], "%s", units);
    m->ncols++;
}

void monitor_init(struct monitor *m, const struct sim *s)
{
    memset(m, 0, sizeof *m);
    const struct params *p = &s->par;
    char nm[64];
    add_col(m, "time", "s");
    for (int k = 0; k < p->n_sections; k++) {
        const struct section *sec = &p->sections[k];
        if (sec->kind == SECTION_DEPTH) {
            snprintf(nm, sizeof nm, "%s/h", sec->name);
            add_col(m, nm, "m");
            snprintf(nm, sizeof nm, "%s/u", sec->name);
            add_col(m, nm, "m/s");
        } else {
            snprintf(nm, sizeof nm, "%s/Q", sec->name);
            add_col(m, nm, "m^2/s");
            snprintf(nm, sizeof nm, "%s/Ek", sec->name);
            add_col(m, nm, "J/m");
        }
        snprintf(nm, sizeof nm, "%s/n", sec->name);
        add_col(m, nm, "-");
    }
    if (p->upstream_x < INFINITY)
        add_col(m, "mass/upstream", "kg/m");
    add_col(m, "mass/outflow", "kg/m");
    add_col(m, "mass/total", "kg/m");
    add_col(m, "energy/total", "J/m");
}

void monitor_free(struct monitor *m)
{
    free(m->data);
    m->data = NULL;
    m->n = m->cap = 0;
}

int monitor_settled(const struct monitor *m, double ek_per_mass, double window)
{
    const int ce = monitor_column(m, "energy/total"), cm = monitor_column(m, "mass/total");
    if (ce < 0 || cm < 0 || m->n < 2)
        return 0;
    const double t_last = m->data[(size_t)(m->n - 1) * (size_t)m->ncols];
    for (int i = m->n - 1; i >= 0; i--) {
        const double *row = m->data + (size_t)i * (size_t)m->ncols;
        if (!(row[ce] < ek_per_mass * row[cm]))
            return 0;
        if (t_last - row[0] >= window)
            return 1;
    }
    return 0;
}

int monitor_column(const struct monitor *m, const char *name)
{
    for (int c = 0; c < m->ncols; c++)
        if (strcmp(m->name[c], name) == 0)
            return c;
    return -1;
}

void monitor_sample(struct monitor *m, const struct sim *s)
{
    const struct params *p = &s->par;
    const struct particles *pt = &s->pt;
    if (m->n == m->cap) {
        m->cap = m->cap ? 2 * m->cap : 1024;
        m->data = realloc(m->data, (size_t)m->cap * (size_t)m->ncols * sizeof(double));
        if (!m->data) {
            fprintf(stderr, "dfsph: out of memory\n");
            exit(1);
        }
    }
    double *row = m->data + (size_t)m->n * (size_t)m->ncols;
    int c = 0;
    row[c++] = s->t;
    /* serial sums in index order: the same bits whatever the thread count */
    for (int k = 0; k < p->n_sections; k++) {
        const struct section *sec = &p->sections[k];
        double a = 0, b = 0, wsum = 0;
        long np = 0;
        for (int i = pt->n_ghost; i < pt->n; i++) {
            if (pt->x[i] < sec->x0 || pt->x[i] >= sec->x1)
                continue;
            np++;
            if (sec->kind == SECTION_DEPTH && p->refine) { /* levels: volume-weighted means */
                const double vol = pt->m[i] / pt->rho[i];
                a += pt->y[i] * vol;
                b += pt->u[i] * vol;
                wsum += vol;
            } else if (sec->kind == SECTION_DEPTH) {
                a += pt->y[i];
                b += pt->u[i];
            } else {
                a += pt->u[i] * pt->m[i] / pt->rho[i];
                b += 0.5 * pt->m[i] * (pt->u[i] * pt->u[i] + pt->v[i] * pt->v[i]);
            }
        }
        if (sec->kind == SECTION_DEPTH && p->refine) {
            row[c++] = np ? 2.0 * a / wsum : 0.0;
            row[c++] = np ? b / wsum : 0.0;
        } else if (sec->kind == SECTION_DEPTH) {
            row[c++] = np ? 2.0 * a / (double)np : 0.0;
            row[c++] = np ? b / (double)np : 0.0;
        } else {
            row[c++] = a / (sec->x1 - sec->x0);
            row[c++] = b;
        }
        row[c++] = (double)np;
    }
    double mup = 0, mtot = 0, ek = 0;
    for (int i = pt->n_ghost; i < pt->n; i++) {
        mtot += pt->m[i];
        if (pt->x[i] < p->upstream_x)
            mup += pt->m[i];
        ek += 0.5 * pt->m[i] * (pt->u[i] * pt->u[i] + pt->v[i] * pt->v[i]);
    }
    if (p->upstream_x < INFINITY)
        row[c++] = mup;
    row[c++] = s->mass_out;
    row[c++] = mtot + s->mass_out;
    row[c++] = ek;
    m->n++;
}

int monitor_is_due(const struct monitor *m, const struct sim *s)
{
    const double dt = s->par.monitor_interval;
    return !(s->t < (double)m->next_k * dt - 1e-9 * dt);
}

void monitor_sample_if_due(struct monitor *m, const struct sim *s)
{
    const double dt = s->par.monitor_interval;
    if (!monitor_is_due(m, s))
        return;
    monitor_sample(m, s);
    while ((double)m->next_k * dt - 1e-9 * dt <= s->t)
        m->next_k++;
}

/* ---------------------------------------------------------------- HDF5 */

/* Create the groups of a path "a/b/c" below grp (all but the last part). */
static hid_t open_parent(hid_t file, const char *grp, const char *name, char *leaf, size_t n)
{
    char path[256];
    snprintf(path, sizeof path, "%s", name);
    char *slash = strrchr(path, '/');
    const char *lf = slash ? slash + 1 : path;
    snprintf(leaf, n, "%.63s", lf);
    hid_t g = H5Gopen2(file, grp, H5P_DEFAULT);
    if (g < 0 || !slash)
        return g;
    *slash = '\0';
    char *save = NULL;
    for (char *tok = strtok_r(path, "/", &save); tok && g >= 0; tok = strtok_r(NULL, "/", &save)) {
        hid_t next = H5Lexists(g, tok, H5P_DEFAULT) > 0 ? H5Gopen2(g, tok, H5P_DEFAULT)
                                                        : H5Gcreate2(g, tok, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Gclose(g);
        g = next;
    }
    return g;
}

int monitor_write(const struct monitor *m, hid_t file, const char *grp)
{
    double *col = malloc((size_t)(m->n > 0 ? m->n : 1) * sizeof(double));
    if (!col)
        return -1;
    int rc = 0;
    for (int c = 0; c < m->ncols && rc == 0; c++) {
        char leaf[64];
        hid_t g = open_parent(file, grp, m->name[c], leaf, sizeof leaf);
        if (g < 0) {
            rc = -1;
            break;
        }
        for (int i = 0; i < m->n; i++)
            col[i] = m->data[(size_t)i * (size_t)m->ncols + (size_t)c];
        hsize_t dims[1] = {(hsize_t)m->n}, maxd[1] = {H5S_UNLIMITED}, chunk[1] = {1024};
        hid_t sp = H5Screate_simple(1, dims, maxd);
        hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_chunk(dcpl, 1, chunk);
        H5Pset_fletcher32(dcpl);
        hid_t d = H5Dcreate2(g, leaf, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        if (d < 0 || (m->n > 0 && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, col) < 0) ||
            io_attr_string(d, "units", m->units[c]) != 0)
            rc = -1;
        if (d >= 0)
            H5Dclose(d);
        H5Pclose(dcpl);
        H5Sclose(sp);
        H5Gclose(g);
    }
    free(col);
    return rc;
}

int monitor_read(struct monitor *m, hid_t file, const char *grp, char *msg, size_t n)
{
    int rows = -1;
    double *col = NULL;
    for (int c = 0; c < m->ncols; c++) {
        char path[256];
        snprintf(path, sizeof path, "%s/%s", grp, m->name[c]);
        hid_t d = H5Lexists(file, grp, H5P_DEFAULT) > 0 ? H5Dopen2(file, path, H5P_DEFAULT) : -1;
        if (d < 0) {
            snprintf(msg, n, "monitor series '%s' is missing", m->name[c]);
            free(col);
            return -1;
        }
        hsize_t dims[1];
        if (io_dataset_shape(d, 1, sizeof(double), dims) != 1 || (rows >= 0 && dims[0] != (hsize_t)rows)) {
            /* another length than the first column, or a damaged dataspace: never
             * read it into a buffer of another size */
            H5Dclose(d);
            snprintf(msg, n, "monitor series '%s' is damaged (its shape)", m->name[c]);
            free(col);
            return -1;
        }
        if (rows < 0) {
            rows = (int)dims[0];
            m->n = 0;
            double *grown = m->data;
            if (rows > m->cap) {
                grown = realloc(m->data, ((size_t)rows + 1024) * (size_t)m->ncols * sizeof(double));
                if (grown) {
                    m->data = grown;
                    m->cap = rows + 1024;
                }
            }
            col = malloc((size_t)(rows > 0 ? rows : 1) * sizeof(double));
            if ((rows > 0 && !grown) || !col) {
                H5Dclose(d);
                snprintf(msg, n, "out of memory");
                free(col);
                return -1;
            }
        }
        herr_t e = rows > 0 ? H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, col) : 0;
        H5Dclose(d);
        if (e < 0) {
            snprintf(msg, n, "monitor series '%s' cannot be read (damaged)", m->name[c]);
            free(col);
            return -1;
        }
        for (int i = 0; i < rows; i++)
            m->data[(size_t)i * (size_t)m->ncols + (size_t)c] = col[i];
    }
    free(col);
    m->n = rows < 0 ? 0 : rows;
    return 0;
}

/* An attribute of the summary and its unit. An attribute cannot carry attributes of
 * its own (the datasets carry "units"), so its unit is the string attribute
 * <name>_units beside it; '/' in a series name becomes '_' (I/h -> I_h_max). */
static int summary_attr(hid_t g, const char *series, const char *suffix, double v, const char *units)
{
    char name[96];
    snprintf(name, sizeof name, "%s%s", series, suffix);
    for (char *p = name; *p; p++)
        if (*p == '/')
            *p = '_';
    int rc = io_attr_double(g, name, v);
    size_t len = strlen(name);
    snprintf(name + len, sizeof name - len, "_units");
    return rc | io_attr_string(g, name, units);
}

int monitor_write_summary(const struct monitor *m, hid_t file, const char *grp)
{
    hid_t g = H5Gcreate2(file, grp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
        return -1;
    int rc = io_attr_int64(g, "samples", m->n);
    rc |= io_attr_string(g, "samples_units", "-");
    for (int c = 1; c < m->ncols; c++) {
        double best = -INFINITY, tbest = 0;
        for (int i = 0; i < m->n; i++) {
            double v = m->data[(size_t)i * (size_t)m->ncols + (size_t)c];
            if (v > best) {
                best = v;
                tbest = m->data[(size_t)i * (size_t)m->ncols];
            }
        }
        rc |= summary_attr(g, m->name[c], "_max", m->n ? best : 0.0, m->units[c]);
        rc |= summary_attr(g, m->name[c], "_t_max", tbest, "s");
    }
    H5Gclose(g);
    return rc;
}

int monitor_write_file(const struct monitor *m, const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/monitors.h5", dir);
    hid_t f = io_mem_file();
    if (f < 0)
        return -1;
    int rc = monitor_write(m, f, "/");
    rc |= monitor_write_summary(m, f, "summary");
    rc |= io_attr_string(f, "code_version", dfsph_version);
    if (rc) {
        H5Fclose(f);
        errno = EIO;
        return -1;
    }
    return io_commit_file_sealed(f, path, "monitors");
}
