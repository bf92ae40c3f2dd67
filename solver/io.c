/* io.c -- HDF5 particle files and XDMF; see io.h. */
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "boundary.h"
#include "io.h"
#include "integrator.h"
#include "sim.h"
#include "sph.h"


#define OFF(f) offsetof(struct particles, f)
const struct field_desc particle_fields[] = {
    {"position", "m", 2, 0, {OFF(x), OFF(y)}, 1, "x along the bed, y normal to it"},
    {"velocity", "m/s", 2, 0, {OFF(u), OFF(v)}, 1, "velocity"},
    {"density", "kg/m^3", 1, 0, {OFF(rho), 0}, 1, "density"},
    {"mass", "kg/m", 1, 0, {OFF(m), 0}, 1, "mass per metre of width"},
    {"id", "-", 1, 2, {OFF(id), 0}, 1, "stable particle id"},
    {"pressure", "Pa", 1, 0, {OFF(p), 0}, 0, "pressure"},
    {"viscosity", "Pa s", 1, 0, {OFF(eta), 0}, 0, "apparent viscosity"},
    {"shear_rate", "1/s", 1, 0, {OFF(gdot), 0}, 0, "shear rate sqrt(2 S:S)"},
    {"kind", "-", 1, 1, {0, 0}, 0, "0 fluid, 1 ghost"},
};
const int n_particle_fields = (int)(sizeof particle_fields / sizeof particle_fields[0]);

static double *dfield(const struct particles *pt, size_t off) { return *(double *const *)((const char *)pt + off); }
static int64_t *ifield(const struct particles *pt, size_t off) { return *(int64_t *const *)((const char *)pt + off); }

void io_refresh_derived(struct sim *s)
{
    s->t_eval = s->t;
    sim_update_lists(s, 0.0);
    double umax = sph_fluid_eos(s);
    boundary_update(s);
    sph_gradients(s, s->par.shift_umax > 0.0 ? s->par.shift_umax : umax, 1);
}

/* ---------------------------------------------------------------- attributes */

int io_attr_double(hid_t obj, const char *name, double v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = a < 0 ? -1 : H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    return e < 0 ? -1 : 0;
}

int io_attr_int64(hid_t obj, const char *name, long long v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, H5T_NATIVE_LLONG, sp, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = a < 0 ? -1 : H5Awrite(a, H5T_NATIVE_LLONG, &v);
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    return e < 0 ? -1 : 0;
}

int io_attr_string(hid_t obj, const char *name, const char *v)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(v) + 1);
    H5Tset_strpad(t, H5T_STR_NULLTERM);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = a < 0 ? -1 : H5Awrite(a, t, v);
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return e < 0 ? -1 : 0;
}

int io_get_attr_double(hid_t obj, const char *name, double *v)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    herr_t e = H5Aread(a, H5T_NATIVE_DOUBLE, v);
    H5Aclose(a);
    return e < 0 ? -1 : 0;
}

int io_get_attr_int64(hid_t obj, const char *name, long long *v)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    herr_t e = H5Aread(a, H5T_NATIVE_LLONG, v);
    H5Aclose(a);
    return e < 0 ? -1 : 0;
}

char *io_get_attr_string(hid_t obj, const char *name)
{
    if (H5Aexists(obj, name) <= 0)
        return NULL;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return NULL;
    hid_t t = H5Aget_type(a);
    char *buf = NULL;
    if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
        size_t n = H5Tget_size(t);
        buf = calloc(n + 1, 1);
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, n);
        if (buf && H5Aread(a, mt, buf) < 0) {
            free(buf);
            buf = NULL;
        }
        H5Tclose(mt);
    }
    H5Tclose(t);
    H5Aclose(a);
    return buf;
}

int io_dataset_shape(hid_t d, int max_rank, size_t elem_size, hsize_t *dims)
{
    if (max_rank < 1 || max_rank > 4)
        return -1;
    for (int k = 0; k < max_rank; k++)
        dims[k] = 1;
    hid_t sp = H5Dget_space(d);
    if (sp < 0)
        return -1;
    int nd = H5Sget_simple_extent_type(sp) == H5S_SIMPLE ? H5Sget_simple_extent_ndims(sp) : -1;
    hsize_t ext[4] = {0, 0, 0, 0};
    /* the rank first: H5Sget_simple_extent_dims writes one entry per dimension */
    if (nd < 1 || nd > max_rank || H5Sget_simple_extent_dims(sp, ext, NULL) != nd)
        nd = -1;
    H5Sclose(sp);
    if (nd < 0)
        return -1;
    hsize_t total = 1;
    for (int k = 0; k < nd; k++) {
        if (ext[k] > (hsize_t)INT_MAX || (ext[k] > 0 && total > (hsize_t)INT_MAX / ext[k]))
            return -1;
        total *= ext[k];
        dims[k] = ext[k];
    }
    if (total > 0) {
        hsize_t stored = H5Dget_storage_size(d);
        hid_t f = H5Iget_file_id(d);
        hsize_t fsize = 0;
        if (f >= 0) {
            if (H5Fget_filesize(f, &fsize) < 0)
                fsize = 0;
            H5Fclose(f);
        }
        if (total > (hsize_t)SIZE_MAX / elem_size || stored < total * elem_size || stored > fsize)
            return -1;
    }
    return nd;
}

/* ---------------------------------------------------------------- datasets */

static int write_dataset(hid_t grp, const char *name, hid_t mtype, int rows, int ncomp, const void *data,
                         const char *units, int checksum)
{
    hsize_t dims[2] = {(hsize_t)rows, (hsize_t)ncomp};
    hid_t sp = H5Screate_simple(ncomp == 1 ? 1 : 2, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (checksum && rows > 0) {
        hsize_t chunk[2] = {(hsize_t)(rows < 65536 ? rows : 65536), (hsize_t)ncomp};
        H5Pset_chunk(dcpl, ncomp == 1 ? 1 : 2, chunk);
        H5Pset_fletcher32(dcpl);
    }
    hid_t d = H5Dcreate2(grp, name, mtype, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    herr_t e = d < 0 ? -1 : (rows > 0 ? H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0);
    if (d >= 0 && e >= 0)
        e = io_attr_string(d, "units", units);
    if (d >= 0)
        H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(sp);
    return (d < 0 || e < 0) ? -1 : 0;
}

int io_write_fields(hid_t file, const char *grpname, const struct sim *s, int checksum, int state_only)
{
    const struct particles *pt = &s->pt;
    const int begin = state_only ? pt->n_ghost : 0, rows = pt->n - begin;
    hid_t grp = H5Gcreate2(file, grpname, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (grp < 0)
        return -1;
    int rc = 0;
    void *buf = malloc((size_t)(rows > 0 ? rows : 1) * 2 * sizeof(double));
    if (!buf) {
        H5Gclose(grp);
        return -1;
    }
    for (int f = 0; f < n_particle_fields && rc == 0; f++) {
        const struct field_desc *fd = &particle_fields[f];
        if (state_only && !fd->state)
            continue;
        if (fd->type == 0) {
            double *b = buf;
            for (int c = 0; c < fd->ncomp; c++) {
                const double *src = dfield(pt, fd->off[c]) + begin;
                for (int i = 0; i < rows; i++)
                    b[(size_t)i * (size_t)fd->ncomp + (size_t)c] = src[i];
            }
            rc = write_dataset(grp, fd->name, H5T_NATIVE_DOUBLE, rows, fd->ncomp, b, fd->units, checksum);
        } else if (fd->type == 1) {
            int *b = buf;
            for (int i = 0; i < rows; i++)
                b[i] = (begin + i) < pt->n_ghost ? KIND_GHOST : KIND_FLUID;
            rc = write_dataset(grp, fd->name, H5T_NATIVE_INT, rows, 1, b, fd->units, checksum);
        } else {
            rc = write_dataset(grp, fd->name, H5T_NATIVE_INT64, rows, 1, ifield(pt, fd->off[0]) + begin, fd->units,
                               checksum);
        }
    }
    free(buf);
    H5Gclose(grp);
    return rc;
}

static int read_dataset(hid_t grp, const char *name, hid_t mtype, int rows, int ncomp, void *data, char *msg,
                        size_t n)
{
    if (H5Lexists(grp, name, H5P_DEFAULT) <= 0) {
        snprintf(msg, n, "dataset '%s' is missing", name);
        return -1;
    }
    hid_t d = H5Dopen2(grp, name, H5P_DEFAULT);
    if (d < 0) {
        snprintf(msg, n, "cannot open dataset '%s'", name);
        return -1;
    }
    hsize_t dims[2];
    int nd = io_dataset_shape(d, 2, H5Tget_size(mtype), dims);
    if (nd < 1 || dims[0] != (hsize_t)rows || dims[1] != (hsize_t)ncomp) {
        snprintf(msg, n, "dataset '%s' has the wrong shape", name);
        H5Dclose(d);
        return -1;
    }
    herr_t e = rows > 0 ? H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    H5Dclose(d);
    if (e < 0) {
        snprintf(msg, n, "dataset '%s' cannot be read (checksum mismatch or damaged file)", name);
        return -1;
    }
    return 0;
}

int io_read_fields(hid_t file, const char *grpname, struct sim *s, char *msg, size_t n)
{
    struct particles *pt = &s->pt;
    const int begin = pt->n_ghost, rows = pt->n - begin;
    hid_t grp = H5Gopen2(file, grpname, H5P_DEFAULT);
    if (grp < 0) {
        snprintf(msg, n, "group '%s' is missing", grpname);
        return -1;
    }
    void *buf = malloc((size_t)(rows > 0 ? rows : 1) * 2 * sizeof(double));
    int rc = buf ? 0 : -1;
    for (int f = 0; f < n_particle_fields && rc == 0; f++) {
        const struct field_desc *fd = &particle_fields[f];
        if (!fd->state)
            continue;
        if (fd->type == 0) {
            rc = read_dataset(grp, fd->name, H5T_NATIVE_DOUBLE, rows, fd->ncomp, buf, msg, n);
            const double *b = buf;
            for (int c = 0; c < fd->ncomp && rc == 0; c++) {
                double *dst = dfield(pt, fd->off[c]) + begin;
                for (int i = 0; i < rows; i++)
                    dst[i] = b[(size_t)i * (size_t)fd->ncomp + (size_t)c];
            }
        } else if (fd->type == 2) {
            rc = read_dataset(grp, fd->name, H5T_NATIVE_INT64, rows, 1, ifield(pt, fd->off[0]) + begin, msg, n);
        }
    }
    free(buf);
    H5Gclose(grp);
    return rc;
}

/* ---------------------------------------------------------------- files */

int io_fault(const char *site)
{
    /* The one piece of mutable file-level state in the solver: a test hook's
     * per-site counters (not simulation state; nothing to checkpoint). */
    static char seen[8][32];
    static int count[8];
    const char *spec = getenv("DFSPH_FAULT");
    if (!spec || !*spec)
        return 0;
    int k;
    for (k = 0; k < 8 && seen[k][0] && strcmp(seen[k], site) != 0; k++)
        ;
    if (k == 8)
        return 0;
    if (!seen[k][0])
        snprintf(seen[k], sizeof seen[k], "%s", site);
    count[k]++;
    size_t len = strlen(site);
    for (const char *p = spec; p && *p; p = strchr(p, ',') ? strchr(p, ',') + 1 : NULL)
        if (strncmp(p, site, len) == 0 && p[len] == ':' && atoi(p + len + 1) == count[k]) {
            errno = ENOSPC;
            return 1;
        }
    return 0;
}

hid_t io_mem_file(void)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 1 << 20, 0); /* 1 MiB increments, no backing store */
    hid_t f = H5Fcreate("dfsph-memory-image", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    return f;
}


static int commit_image(hid_t f, const char *path, const char *site, int sealed);

uint64_t io_fnv1a64(const void *p, size_t n)
{
    const unsigned char *b = p;
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static void put_le64(unsigned char *p, uint64_t v)
{
    for (int k = 0; k < 8; k++)
        p[k] = (unsigned char)(v >> (8 * k));
}

static uint64_t get_le64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int k = 7; k >= 0; k--)
        v = (v << 8) | p[k];
    return v;
}

void io_seal_append(unsigned char *buf, size_t len)
{
    memcpy(buf + len, IO_SEAL_MAGIC, 8);
    put_le64(buf + len + 8, (uint64_t)len);
    put_le64(buf + len + 16, io_fnv1a64(buf, len));
}

long long io_seal_check(const unsigned char *buf, size_t len, char *msg, size_t n)
{
    if (len < IO_SEAL_SIZE || memcmp(buf + len - IO_SEAL_SIZE, IO_SEAL_MAGIC, 8) != 0) {
        snprintf(msg, n, "no integrity trailer (truncated, damaged, or written by an older dfsph)");
        return -1;
    }
    const size_t img = len - IO_SEAL_SIZE;
    if (get_le64(buf + img + 8) != (uint64_t)img) {
        snprintf(msg, n, "its length differs from the one recorded in its trailer (truncated or damaged)");
        return -1;
    }
    if (get_le64(buf + img + 16) != io_fnv1a64(buf, img)) {
        snprintf(msg, n, "file checksum mismatch (damaged)");
        return -1;
    }
    return (long long)img;
}

hid_t io_open_sealed(const char *path, char *msg, size_t n)
{
    int fd = open(path, O_RDONLY);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(msg, n, "cannot open: %s", fd < 0 ? strerror(errno) : "not a regular file");
        if (fd >= 0)
            close(fd);
        return -1;
    }
    size_t len = (size_t)st.st_size, got = 0;
    unsigned char *buf = malloc(len ? len : 1);
    while (buf && got < len) {
        ssize_t r = read(fd, buf + got, len - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        got += (size_t)r;
    }
    close(fd);
    if (!buf || got != len) {
        snprintf(msg, n, "%s", buf ? "cannot be read whole" : "out of memory");
        free(buf);
        return -1;
    }
    long long img = io_seal_check(buf, len, msg, n);
    hid_t f = -1;
    if (img > 0) {
        /* HDF5 copies the image; the core driver never touches the file */
        hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
        H5Pset_fapl_core(fapl, 1 << 20, 0);
        H5Pset_file_image(fapl, buf, (size_t)img);
        /* under a name that is no file: the core driver refuses an image for a name
         * that exists on disk */
        char name[4200];
        snprintf(name, sizeof name, "dfsph-sealed-image:%s", path);
        f = H5Fopen(name, H5F_ACC_RDONLY, fapl);
        H5Pclose(fapl);
        if (f < 0)
            snprintf(msg, n, "not a readable HDF5 file, although its checksum matches");
    } else if (img == 0) {
        snprintf(msg, n, "empty");
    }
    free(buf);
    return f;
}

int io_sealed_name(const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t len = strlen(base);
    return strcmp(base, "final.h5") == 0 || strcmp(base, "monitors.h5") == 0 ||
           (strncmp(base, "checkpoint_", 11) == 0 && len > 14 && strcmp(base + len - 3, ".h5") == 0);
}

hid_t io_open_output(const char *path, char *msg, size_t n)
{
    if (io_sealed_name(path))
        return io_open_sealed(path, msg, n);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0 && access(path, F_OK) != 0)
        snprintf(msg, n, "cannot open: %s", strerror(errno));
    else if (f < 0)
        snprintf(msg, n, "not a readable HDF5 file (damaged)");
    return f;
}

int io_commit_file_sealed(hid_t f, const char *path, const char *site)
{
    return commit_image(f, path, site, 1);
}

int io_commit_file(hid_t f, const char *path, const char *site)
{
    return commit_image(f, path, site, 0);
}

static int commit_image(hid_t f, const char *path, const char *site, int sealed)
{
    if (f < 0)
        return -1;
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) {
        H5Fclose(f);
        errno = EIO;
        return -1;
    }
    ssize_t size = H5Fget_file_image(f, NULL, 0);
    unsigned char *img = size > 0 ? malloc((size_t)size + (sealed ? IO_SEAL_SIZE : 0)) : NULL;
    if (!img || H5Fget_file_image(f, img, (size_t)size) != size) {
        free(img);
        H5Fclose(f);
        errno = ENOMEM;
        return -1;
    }
    H5Fclose(f);
    if (sealed) {
        io_seal_append(img, (size_t)size);
        size += IO_SEAL_SIZE;
    }
    int rc = io_fault(site) ? -1 : file_write_atomic(path, img, (size_t)size);
    int e = errno;
    free(img);
    errno = e;
    return rc;
}

int io_write_particle_content(hid_t f, struct sim *s, const char *config_text)
{
    /* the derived fields are recomputed for the file, but some are integrator state
     * (the split integrators carry the viscosities, the leapfrog also the shifting
     * velocities and its rates): keep what the integrator carries as it was, so that
     * writing a file never changes the run (test outputs_inert; before the shifting
     * velocities were kept, leapfrog_rkl2 with snapshots every 0.05 s and without ended
     * in different bits). The rest (shear rates, RK4's viscosities) every evaluation
     * recomputes before it reads them. */
    struct integrator_state ist;
    integrator_state(s, &ist);
    double *keep[INTEGRATOR_MAX_ARRAYS] = {NULL};
    for (int a = 0; a < ist.n_arrays; a++)
        if (!(keep[a] = malloc((size_t)(ist.array_len[a] ? ist.array_len[a] : 1) * sizeof(double)))) {
            while (a-- > 0)
                free(keep[a]);
            return -1;
        }
    for (int a = 0; a < ist.n_arrays; a++)
        memcpy(keep[a], ist.array[a], (size_t)ist.array_len[a] * sizeof(double));
    io_refresh_derived(s);
    int rc = 0;
    rc |= io_attr_double(f, "time", s->t);
    rc |= io_attr_int64(f, "step", (long long)s->step);
    rc |= io_attr_string(f, "scene", s->par.scene);
    rc |= io_attr_string(f, "code_version", dfsph_version);
    rc |= io_attr_int64(f, "format_version", IO_FORMAT_VERSION);
    rc |= io_attr_int64(f, "n_fluid", s->pt.n_fluid);
    rc |= io_attr_int64(f, "n_ghost", s->pt.n_ghost);
    rc |= io_attr_double(f, "mass_out", s->mass_out);
    rc |= io_attr_int64(f, "n_out", (long long)s->n_out);
    if (config_text)
        rc |= io_attr_string(f, "config", config_text);
    if (rc == 0)
        rc = io_write_fields(f, "particles", s, 0, 0);
    for (int a = 0; a < ist.n_arrays; a++) {
        memcpy(ist.array[a], keep[a], (size_t)ist.array_len[a] * sizeof(double));
        free(keep[a]);
    }
    return rc;
}

/* /fluid/<field> of a snapshot: HDF5 virtual datasets, each the fluid rows
 * [n_ghost, n) of /particles/<field> in the same file ("."), with its units. They
 * hold no data of their own (a mapping of a few hundred bytes each), and let a
 * reader that knows no row selection see the fluid alone: snapshots.xmf's grid
 * "fluid" points at them. (XDMF's HyperSlab would do it without them, but ParaView
 * 5.11's Xdmf3 readers crash on a HyperSlab item; its XDMF reader reads it.) */
static int write_fluid_views(hid_t file, const struct particles *pt)
{
    hid_t grp = H5Gcreate2(file, "fluid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (grp < 0)
        return -1;
    int rc = 0;
    for (int fi = 0; fi < n_particle_fields && rc == 0; fi++) {
        const struct field_desc *fd = &particle_fields[fi];
        const int rank = fd->ncomp == 1 ? 1 : 2;
        hsize_t all[2] = {(hsize_t)pt->n, (hsize_t)fd->ncomp}, fluid[2] = {(hsize_t)pt->n_fluid, (hsize_t)fd->ncomp};
        hsize_t start[2] = {(hsize_t)pt->n_ghost, 0};
        hid_t mtype = fd->type == 0 ? H5T_NATIVE_DOUBLE : fd->type == 1 ? H5T_NATIVE_INT : H5T_NATIVE_INT64;
        hid_t vspace = H5Screate_simple(rank, fluid, NULL), sspace = H5Screate_simple(rank, all, NULL);
        hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        char src[64];
        snprintf(src, sizeof src, "/particles/%s", fd->name);
        /* no fluid left (all of it out through the outflow): an empty plain dataset */
        if (pt->n_fluid > 0 &&
            (H5Sselect_hyperslab(sspace, H5S_SELECT_SET, start, NULL, fluid, NULL) < 0 ||
             H5Pset_virtual(dcpl, vspace, ".", src, sspace) < 0))
            rc = -1;
        hid_t d = rc ? -1 : H5Dcreate2(grp, fd->name, mtype, vspace, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        if (d < 0 || io_attr_string(d, "units", fd->units) != 0)
            rc = -1;
        if (d >= 0)
            H5Dclose(d);
        H5Pclose(dcpl);
        H5Sclose(sspace);
        H5Sclose(vspace);
    }
    H5Gclose(grp);
    return rc;
}

int io_write_particle_file(struct sim *s, const char *path, const char *config_text, const char *site)
{
    hid_t f = io_mem_file();
    if (f < 0)
        return -1;
    if (io_write_particle_content(f, s, config_text) != 0 || write_fluid_views(f, &s->pt) != 0) {
        H5Fclose(f);
        errno = EIO;
        return -1;
    }
    return io_commit_file(f, path, site);
}

int io_write_xdmf(const char *dir, int n, const double *times, const int *index, const int *npart, int n_ghost)
{
    char path[4200], tmp[4300];
    snprintf(path, sizeof path, "%s/snapshots.xmf", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return -1;
    fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n");
    /* ParaView shows each temporal grid as a block: the fluid alone first (the
     * snapshot's /fluid views), since the ghosts (mirror particles behind the walls)
     * hide the flow near every wall; then every particle (/particles) */
    for (int fluid_only = 1; fluid_only >= 0; fluid_only--) {
        fprintf(f, "  <Grid Name=\"%s\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                fluid_only ? "fluid" : "all_particles");
        for (int k = 0; k < n; k++) {
            char file[64];
            snprintf(file, sizeof file, "snap_%06d.h5", index[k]);
            int np = fluid_only ? npart[k] - n_ghost : npart[k];
            fprintf(f, "   <Grid Name=\"snap_%06d\" GridType=\"Uniform\">\n", index[k]);
            fprintf(f, "    <Time Value=\"%.9g\"/>\n", times[k]);
            fprintf(f, "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%d\" NodesPerElement=\"1\"/>\n",
                    np);
            for (int fi = 0; fi < n_particle_fields; fi++) {
                const struct field_desc *fd = &particle_fields[fi];
                int geometry = strcmp(fd->name, "position") == 0;
                if (geometry)
                    fprintf(f, "    <Geometry GeometryType=\"XY\">\n");
                else
                    fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", fd->name,
                            fd->ncomp == 2 ? "Vector" : "Scalar");
                char dims[48];
                snprintf(dims, sizeof dims, fd->ncomp == 2 ? "%d 2" : "%d", np);
                fprintf(f,
                        "     <DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" "
                        "Format=\"HDF\">%s:/%s/%s</DataItem>\n",
                        dims, fd->type == 0 ? "Float" : "Int", fd->type == 1 ? 4 : 8, file,
                        fluid_only ? "fluid" : "particles", fd->name);
                fprintf(f, geometry ? "    </Geometry>\n" : "    </Attribute>\n");
            }
            fprintf(f, "   </Grid>\n");
        }
        fprintf(f, "  </Grid>\n");
    }
    fprintf(f, " </Domain>\n</Xdmf>\n");
    /* as every other file of a run: whole on disk before it replaces the old one */
    int rc = ferror(f) || fflush(f) != 0 || fsync(fileno(f)) != 0 ? -1 : 0;
    int e = errno;
    if (fclose(f) != 0 && rc == 0) {
        rc = -1;
        e = errno;
    }
    if (rc == 0 && rename(tmp, path) != 0) {
        rc = -1;
        e = errno;
    }
    if (rc) {
        unlink(tmp);
        errno = e ? e : EIO;
    }
    return rc;
}
