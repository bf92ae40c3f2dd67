/* checkpoint.c -- restart files; see checkpoint.h. */
#include <dirent.h>
#include <errno.h>
#include <hdf5.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "checkpoint.h"
#include "integrator.h"
#include "io.h"
#include "monitor.h"
#include "sim.h"

void run_outputs_add_snapshot(struct run_outputs *o, int idx, double t, int np)
{
    if (o->n_snaps == o->cap_snaps) {
        o->cap_snaps = o->cap_snaps ? 2 * o->cap_snaps : 64;
        o->snap_idx = realloc(o->snap_idx, (size_t)o->cap_snaps * sizeof(int));
        o->snap_np = realloc(o->snap_np, (size_t)o->cap_snaps * sizeof(int));
        o->snap_t = realloc(o->snap_t, (size_t)o->cap_snaps * sizeof(double));
        if (!o->snap_idx || !o->snap_np || !o->snap_t) {
            fprintf(stderr, "dfsph: out of memory\n");
            exit(1);
        }
    }
    o->snap_idx[o->n_snaps] = idx;
    o->snap_np[o->n_snaps] = np;
    o->snap_t[o->n_snaps] = t;
    o->n_snaps++;
}

void run_outputs_free(struct run_outputs *o)
{
    free(o->snap_idx);
    free(o->snap_np);
    free(o->snap_t);
    memset(o, 0, sizeof *o);
}

/* ---------------------------------------------------------------- checksum */

struct fnv {
    uint64_t h;
};
static void fnv_add(struct fnv *f, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        f->h ^= b[i];
        f->h *= 1099511628211ULL;
    }
}

struct ckpt_scalars {
    double t, mass_out;
    long long step, n_out, n_fluid, n_ghost, next_snap, next_ckpt, monitor_next_k;
};

/* FNV-1a 64 of the fluid state, the scalars and the integrator's state (ist may be NULL). */
static uint64_t state_checksum(const struct particles *pt, const struct ckpt_scalars *sc,
                               const struct integrator_state *ist)
{
    struct fnv f = {14695981039346656037ULL};
    if (ist) {
        /* in name order, so that a reader that lists them from the file agrees */
        int order[INTEGRATOR_MAX_ARRAYS > INTEGRATOR_MAX_SCALARS ? INTEGRATOR_MAX_ARRAYS : INTEGRATOR_MAX_SCALARS];
        for (int pass = 0; pass < 2; pass++) {
            int cnt = pass == 0 ? ist->n_arrays : ist->n_scalars;
            const char *const *names = pass == 0 ? ist->array_name : ist->scalar_name;
            for (int a = 0; a < cnt; a++)
                order[a] = a;
            for (int a = 1; a < cnt; a++)
                for (int b = a; b > 0 && strcmp(names[order[b - 1]], names[order[b]]) > 0; b--) {
                    int tmp = order[b];
                    order[b] = order[b - 1];
                    order[b - 1] = tmp;
                }
            for (int a = 0; a < cnt; a++) {
                fnv_add(&f, names[order[a]], strlen(names[order[a]]));
                if (pass == 0)
                    fnv_add(&f, ist->array[order[a]], (size_t)ist->array_len[order[a]] * sizeof(double));
                else
                    fnv_add(&f, ist->scalar[order[a]], sizeof(double));
            }
        }
    }
    const int g = pt->n_ghost;
    const size_t nf = (size_t)pt->n_fluid;
    const double *fields[] = {pt->x, pt->y, pt->u, pt->v, pt->rho, pt->m};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
        fnv_add(&f, fields[k] + g, nf * sizeof(double));
    fnv_add(&f, pt->id + g, nf * sizeof(int64_t));
    fnv_add(&f, sc, sizeof *sc);
    return f.h;
}

/* ---------------------------------------------------------------- writing */

static int write_int_ds(hid_t grp, const char *name, const int *v, int n)
{
    hsize_t dims[1] = {(hsize_t)n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(grp, name, H5T_NATIVE_INT, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = d < 0 ? -1 : (n > 0 ? H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) : 0);
    if (d >= 0)
        H5Dclose(d);
    H5Sclose(sp);
    return e < 0 ? -1 : 0;
}

static int write_double_ds(hid_t grp, const char *name, const double *v, int n)
{
    hsize_t dims[1] = {(hsize_t)n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = H5Dcreate2(grp, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = d < 0 ? -1 : (n > 0 ? H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) : 0);
    if (d >= 0)
        H5Dclose(d);
    H5Sclose(sp);
    return e < 0 ? -1 : 0;
}

/* /integrator: one checksummed dataset per array, one attribute per scalar. */
static int write_integrator_state(hid_t f, const struct integrator_state *ist)
{
    hid_t g = H5Gcreate2(f, "integrator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
        return -1;
    int rc = 0;
    for (int a = 0; a < ist->n_arrays && rc == 0; a++) {
        hsize_t dims[1] = {(hsize_t)ist->array_len[a]}, chunk[1] = {(hsize_t)(ist->array_len[a] ? ist->array_len[a] : 1)};
        if (chunk[0] > 65536)
            chunk[0] = 65536;
        hid_t sp = H5Screate_simple(1, dims, NULL);
        hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        if (dims[0] > 0) {
            H5Pset_chunk(dcpl, 1, chunk);
            H5Pset_fletcher32(dcpl);
        }
        hid_t d = H5Dcreate2(g, ist->array_name[a], H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        if (d < 0 || (dims[0] > 0 && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ist->array[a]) < 0))
            rc = -1;
        if (d >= 0)
            H5Dclose(d);
        H5Pclose(dcpl);
        H5Sclose(sp);
    }
    for (int c = 0; c < ist->n_scalars && rc == 0; c++)
        rc = io_attr_double(g, ist->scalar_name[c], *ist->scalar[c]);
    H5Gclose(g);
    return rc;
}

static int read_integrator_state(hid_t f, const struct integrator_state *ist, char *msg, size_t n)
{
    if (ist->n_arrays == 0 && ist->n_scalars == 0)
        return 0;
    hid_t g = H5Lexists(f, "integrator", H5P_DEFAULT) > 0 ? H5Gopen2(f, "integrator", H5P_DEFAULT) : -1;
    if (g < 0) {
        snprintf(msg, n, "integrator state missing");
        return -1;
    }
    int rc = 0;
    for (int a = 0; a < ist->n_arrays && rc == 0; a++) {
        hid_t d = H5Lexists(g, ist->array_name[a], H5P_DEFAULT) > 0 ? H5Dopen2(g, ist->array_name[a], H5P_DEFAULT) : -1;
        hsize_t dims[1] = {0};
        if (d < 0 || io_dataset_shape(d, 1, sizeof(double), dims) != 1 || dims[0] != (hsize_t)ist->array_len[a] ||
            (dims[0] > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ist->array[a]) < 0)) {
            snprintf(msg, n, "integrator state '%s' missing or damaged", ist->array_name[a]);
            rc = -1;
        }
        if (d >= 0)
            H5Dclose(d);
    }
    for (int c = 0; c < ist->n_scalars && rc == 0; c++)
        if (io_get_attr_double(g, ist->scalar_name[c], ist->scalar[c]) != 0) {
            snprintf(msg, n, "integrator state '%s' missing", ist->scalar_name[c]);
            rc = -1;
        }
    H5Gclose(g);
    return rc;
}

static int is_checkpoint_name(const char *name, long long *step)
{
    if (strncmp(name, "checkpoint_", 11) != 0)
        return 0;
    const char *p = name + 11;
    int digits = 0;
    long long v = 0;
    while (p[digits] >= '0' && p[digits] <= '9') {
        v = 10 * v + (p[digits] - '0');
        digits++;
    }
    if (digits != 12 || strcmp(p + digits, ".h5") != 0)
        return 0;
    *step = v;
    return 1;
}

static int cmp_ll_desc(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return x < y ? 1 : x > y ? -1 : 0;
}

/* Steps of the checkpoints in dir, newest first. Returns the count (<= max). */
static int list_checkpoints(const char *dir, long long *steps, int max)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < max;) {
        long long st;
        if (is_checkpoint_name(e->d_name, &st))
            steps[n++] = st;
    }
    closedir(d);
    qsort(steps, (size_t)n, sizeof steps[0], cmp_ll_desc);
    return n;
}

static void ckpt_path(const char *dir, long long step, char *buf, size_t n)
{
    snprintf(buf, n, "%s/checkpoint_%012lld.h5", dir, step);
}

int checkpoint_write(const char *dir, const struct sim *s, const struct monitor *m, const struct run_outputs *o,
                     const char *config, const char *physics, int keep, char *msg, size_t n)
{
    char path[4200];
    ckpt_path(dir, (long long)s->step, path, sizeof path);
    struct ckpt_scalars sc = {s->t, s->mass_out, (long long)s->step, (long long)s->n_out, s->pt.n_fluid,
                              s->pt.n_ghost, o->next_snap, (long long)o->next_ckpt, (long long)m->next_k};
    hid_t f = io_mem_file();
    if (f < 0) {
        snprintf(msg, n, "cannot create checkpoint %s in memory", path);
        return -1;
    }
    int rc = 0;
    rc |= io_attr_int64(f, "format_version", CHECKPOINT_FORMAT_VERSION);
    rc |= io_attr_string(f, "code_version", dfsph_version);
    rc |= io_attr_string(f, "scene", s->par.scene);
    rc |= io_attr_double(f, "time", sc.t);
    rc |= io_attr_int64(f, "step", sc.step);
    rc |= io_attr_int64(f, "n_fluid", sc.n_fluid);
    rc |= io_attr_int64(f, "n_ghost", sc.n_ghost);
    rc |= io_attr_double(f, "mass_out", sc.mass_out);
    rc |= io_attr_int64(f, "n_out", sc.n_out);
    rc |= io_attr_int64(f, "next_snapshot", sc.next_snap);
    rc |= io_attr_int64(f, "next_checkpoint", sc.next_ckpt);
    rc |= io_attr_int64(f, "monitor_next_k", sc.monitor_next_k);
    rc |= io_attr_string(f, "config", config);
    rc |= io_attr_string(f, "config_physics", physics);
    if (s->par.refine) /* splitting creates particles: the next one's id (sim.c) */
        rc |= io_attr_int64(f, "next_id", (long long)s->next_id);
    struct integrator_state ist;
    integrator_state((struct sim *)s, &ist);
    rc |= io_attr_int64(f, "state_checksum", (long long)state_checksum(&s->pt, &sc, &ist));
    if (rc == 0)
        rc = io_write_fields(f, "particles", s, 1, 1);
    if (rc == 0)
        rc = write_integrator_state(f, &ist);
    if (rc == 0) {
        hid_t g = H5Gcreate2(f, "monitors", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        rc = g < 0 ? -1 : monitor_write(m, f, "monitors");
        if (g >= 0)
            H5Gclose(g);
    }
    if (rc == 0) {
        hid_t g = H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        rc = g < 0 ? -1 : 0;
        rc |= write_int_ds(g, "index", o->snap_idx, o->n_snaps);
        rc |= write_int_ds(g, "n", o->snap_np, o->n_snaps);
        rc |= write_double_ds(g, "time", o->snap_t, o->n_snaps);
        if (g >= 0)
            H5Gclose(g);
    }
    if (rc == 0)
        rc = io_attr_int64(f, "complete", 1); /* last: marks the file whole */
    if (rc != 0) {
        H5Fclose(f);
        snprintf(msg, n, "cannot build checkpoint %s (HDF5 error)", path);
        return -1;
    }
    errno = 0;
    if (io_commit_file_sealed(f, path, "checkpoint") != 0) {
        snprintf(msg, n, "cannot write checkpoint %s: %s (previous checkpoints kept)", path,
                 errno ? strerror(errno) : "write failed");
        return -1;
    }
    /* verify the new file before letting older ones go */
    char why[512];
    if (checkpoint_check_file(path, why, sizeof why) != 0) {
        snprintf(msg, n, "checkpoint %s failed its read-back check (%s); previous checkpoints kept", path, why);
        unlink(path);
        return -1;
    }
    long long steps[4096];
    int nc = list_checkpoints(dir, steps, 4096);
    for (int k = keep; k < nc; k++) {
        char old[4200];
        ckpt_path(dir, steps[k], old, sizeof old);
        unlink(old);
    }
    file_fsync_dir(dir);
    return 0;
}

/* ---------------------------------------------------------------- reading */

static herr_t read_all_cb(hid_t obj, const char *name, const H5O_info_t *info, void *op)
{
    int *bad = op;
    if (info->type != H5O_TYPE_DATASET)
        return 0;
    hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    if (d < 0) {
        *bad = 1;
        return 1;
    }
    hid_t t = H5Dget_type(d);
    size_t sz = t >= 0 ? H5Tget_size(t) : 0;
    /* the buffer is sized by the extent: refuse one the file cannot hold first */
    hsize_t dims[4];
    int nd = sz > 0 ? io_dataset_shape(d, 4, sz, dims) : -1;
    size_t np = 1;
    for (int k = 0; k < nd; k++)
        np *= (size_t)dims[k];
    void *buf = nd > 0 ? malloc((np > 0 ? np : 1) * sz) : NULL;
    herr_t e = buf ? (np > 0 ? H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) : 0) : -1;
    free(buf);
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(d);
    if (e < 0) {
        *bad = 1;
        return 1;
    }
    return 0;
}

static int read_scalars(hid_t f, struct ckpt_scalars *sc, char *msg, size_t n)
{
    long long v;
    if (io_get_attr_int64(f, "complete", &v) || v != 1) {
        snprintf(msg, n, "incomplete (no completeness marker)");
        return -1;
    }
    if (io_get_attr_int64(f, "format_version", &v) || v != CHECKPOINT_FORMAT_VERSION) {
        snprintf(msg, n, "format version %lld, this program reads %d", v, CHECKPOINT_FORMAT_VERSION);
        return -1;
    }
    int rc = 0;
    rc |= io_get_attr_double(f, "time", &sc->t);
    rc |= io_get_attr_double(f, "mass_out", &sc->mass_out);
    rc |= io_get_attr_int64(f, "step", &sc->step);
    rc |= io_get_attr_int64(f, "n_out", &sc->n_out);
    rc |= io_get_attr_int64(f, "n_fluid", &sc->n_fluid);
    rc |= io_get_attr_int64(f, "n_ghost", &sc->n_ghost);
    rc |= io_get_attr_int64(f, "next_snapshot", &sc->next_snap);
    rc |= io_get_attr_int64(f, "next_checkpoint", &sc->next_ckpt);
    rc |= io_get_attr_int64(f, "monitor_next_k", &sc->monitor_next_k);
    if (rc) {
        snprintf(msg, n, "attributes missing or damaged");
        return -1;
    }
    /* they size allocations: checked before the state checksum can vouch for them */
    if (sc->n_fluid < 0 || sc->n_ghost < 0 || sc->n_fluid > INT_MAX - sc->n_ghost) {
        snprintf(msg, n, "particle counts out of range (%lld fluid, %lld ghost)", sc->n_fluid, sc->n_ghost);
        return -1;
    }
    return 0;
}

/* The integrator state as stored, without knowing the integrator: the arrays
 * (up to INTEGRATOR_MAX_ARRAYS) and scalars (up to INTEGRATOR_MAX_SCALARS) of
 * /integrator, with their names; the checksum takes them in name order. */
struct stored_state {
    struct integrator_state *ist;
    double **arr;
    double *scal;
    char (*names)[64]; /* array names, then scalar names; the caller's, since ist points into them */
};

static herr_t stored_attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *op)
{
    (void)info;
    struct stored_state *ss = op;
    if (ss->ist->n_scalars >= INTEGRATOR_MAX_SCALARS)
        return 1;
    int k = ss->ist->n_scalars++;
    ss->ist->scalar[k] = &ss->scal[k];
    snprintf(ss->names[INTEGRATOR_MAX_ARRAYS + k], sizeof ss->names[0], "%s", name);
    ss->ist->scalar_name[k] = ss->names[INTEGRATOR_MAX_ARRAYS + k];
    return io_get_attr_double(loc, name, &ss->scal[k]) == 0 ? 0 : -1;
}

static herr_t stored_ds_cb(hid_t loc, const char *name, const H5L_info_t *info, void *op)
{
    (void)info;
    struct stored_state *ss = op;
    if (ss->ist->n_arrays >= INTEGRATOR_MAX_ARRAYS)
        return 1;
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hsize_t dims[1];
    if (io_dataset_shape(d, 1, sizeof(double), dims) != 1) {
        H5Dclose(d);
        return -1;
    }
    const int np = (int)dims[0];
    int k = ss->ist->n_arrays++;
    snprintf(ss->names[k], sizeof ss->names[0], "%s", name);
    ss->ist->array_name[k] = ss->names[k];
    ss->arr[k] = malloc((size_t)(np > 0 ? np : 1) * sizeof(double));
    ss->ist->array[k] = ss->arr[k];
    ss->ist->array_len[k] = np;
    herr_t e = !ss->arr[k] ? -1 : np > 0 ? H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ss->arr[k]) : 0;
    H5Dclose(d);
    return e < 0 ? -1 : 0;
}

static int read_stored_integrator_state(hid_t f, struct integrator_state *ist, double **arr, double *scal,
                                        char names[INTEGRATOR_MAX_ARRAYS + INTEGRATOR_MAX_SCALARS][64])
{
    if (H5Lexists(f, "integrator", H5P_DEFAULT) <= 0)
        return 0;
    hid_t g = H5Gopen2(f, "integrator", H5P_DEFAULT);
    if (g < 0)
        return -1;
    static const struct stored_state zero;
    struct stored_state ss = zero;
    ss.ist = ist;
    ss.arr = arr;
    ss.scal = scal;
    ss.names = names;
    hsize_t idx = 0;
    herr_t e1 = H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, stored_ds_cb, &ss);
    hsize_t aidx = 0;
    herr_t e2 = H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, &aidx, stored_attr_cb, &ss);
    H5Gclose(g);
    return (e1 < 0 || e2 < 0) ? -1 : 0;
}

int checkpoint_check_file(const char *path, char *msg, size_t n)
{
    hid_t f = io_open_sealed(path, msg, n); /* the whole-file checksum first */
    if (f < 0)
        return -1;
    struct ckpt_scalars sc;
    memset(&sc, 0, sizeof sc);
    int rc = read_scalars(f, &sc, msg, n);
    int bad = 0;
    if (rc == 0 && (H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, read_all_cb, &bad) < 0 || bad)) {
        snprintf(msg, n, "a dataset fails its checksum or cannot be read");
        rc = -1;
    }
    if (rc == 0) {
        /* recompute the state checksum from the particle datasets */
        /* the fluid only (ghosts are not stored: the checksum covers the fluid rows),
         * and only once /particles/id says n_fluid rows are really there */
        hid_t did = H5Lexists(f, "particles", H5P_DEFAULT) > 0 && H5Lexists(f, "particles/id", H5P_DEFAULT) > 0
                        ? H5Dopen2(f, "particles/id", H5P_DEFAULT)
                        : -1;
        hsize_t rows[1] = {0};
        int shape_ok = did >= 0 && io_dataset_shape(did, 1, sizeof(int64_t), rows) == 1 &&
                       rows[0] == (hsize_t)sc.n_fluid;
        if (did >= 0)
            H5Dclose(did);
        if (!shape_ok) {
            snprintf(msg, n, "n_fluid = %lld does not match the particle datasets", sc.n_fluid);
            H5Fclose(f);
            return -1;
        }
        struct sim tmp;
        memset(&tmp, 0, sizeof tmp);
        particles_alloc(&tmp.pt, 0, (int)sc.n_fluid);
        tmp.pt.n_fluid = (int)sc.n_fluid;
        tmp.pt.n = (int)sc.n_fluid;
        long long stored;
        struct integrator_state ist;
        double *arr[INTEGRATOR_MAX_ARRAYS] = {NULL}, scal[INTEGRATOR_MAX_SCALARS];
        char names[INTEGRATOR_MAX_ARRAYS + INTEGRATOR_MAX_SCALARS][64];
        memset(&ist, 0, sizeof ist);
        if (io_read_fields(f, "particles", &tmp, msg, n) != 0)
            rc = -1;
        else if (read_stored_integrator_state(f, &ist, arr, scal, names) != 0) {
            snprintf(msg, n, "integrator state damaged");
            rc = -1;
        } else if (io_get_attr_int64(f, "state_checksum", &stored) ||
                   (uint64_t)stored != state_checksum(&tmp.pt, &sc, &ist)) {
            snprintf(msg, n, "state checksum mismatch");
            rc = -1;
        }
        for (int a = 0; a < INTEGRATOR_MAX_ARRAYS; a++)
            free(arr[a]);
        particles_free(&tmp.pt);
    }
    H5Fclose(f);
    return rc;
}

/* The keys whose lines differ between two physics dumps (for the message). */
static void diff_keys(const char *a, const char *b, char *out, size_t n)
{
    out[0] = '\0';
    int shown = 0;
    const char *pa = a;
    while (*pa && shown < 6) {
        const char *ea = strchr(pa, '\n');
        size_t la = ea ? (size_t)(ea - pa) : strlen(pa);
        /* is this line in b? */
        int found = 0;
        for (const char *pb = b; *pb && !found;) {
            const char *eb = strchr(pb, '\n');
            size_t lb = eb ? (size_t)(eb - pb) : strlen(pb);
            found = lb == la && strncmp(pa, pb, la) == 0;
            pb += lb + (eb ? 1 : 0);
        }
        if (!found) {
            char line[200];
            size_t l = la < sizeof line - 1 ? la : sizeof line - 1;
            memcpy(line, pa, l);
            line[l] = '\0';
            char *s = line;
            while (*s == ' ')
                s++;
            size_t len = strlen(out);
            snprintf(out + len, n - len, "%s'%s'", shown ? ", " : "", s);
            shown++;
        }
        pa += la + (ea ? 1 : 0);
    }
}

/* physics NULL: any configuration and any ghosts (a stem, stem.h: the fluid goes after
 * this scene's own ghosts) */
static int load_file(const char *path, struct sim *s, struct monitor *m, struct run_outputs *o, const char *physics,
                     int force, int *mismatch, char *msg, size_t n)
{
    const int any_ghosts = physics == NULL;
    *mismatch = 0;
    if (checkpoint_check_file(path, msg, n) != 0)
        return -1;
    hid_t f = io_open_sealed(path, msg, n);
    if (f < 0)
        return -1;
    struct ckpt_scalars sc;
    int rc = read_scalars(f, &sc, msg, n);
    char *phys = rc == 0 ? io_get_attr_string(f, "config_physics") : NULL;
    if (rc == 0 && !phys) {
        snprintf(msg, n, "no configuration stored");
        rc = -1;
    }
    if (rc == 0 && !any_ghosts && strcmp(phys, physics) != 0 && !force) {
        char keys[300], added[300];
        diff_keys(phys, physics, keys, sizeof keys);
        diff_keys(physics, phys, added, sizeof added);
        snprintf(msg, n, "written for another configuration (checkpoint: %s; this run: %s)", keys[0] ? keys : "-",
                 added[0] ? added : "-");
        *mismatch = 1;
        rc = -1;
    }
    /* with a refinement zone the fluid grows by splitting: room for what was saved */
    if (rc == 0 && s->par.refine && sc.n_ghost == s->pt.n_ghost && sc.n_fluid <= 50000000LL &&
        sc.n_ghost + sc.n_fluid > s->pt.cap)
        sim_reserve(s, (int)(sc.n_ghost + sc.n_fluid));
    if (rc == 0 && ((sc.n_ghost != s->pt.n_ghost && !any_ghosts) || s->pt.n_ghost + sc.n_fluid > s->pt.cap)) {
        snprintf(msg, n, "its particle counts (%lld fluid, %lld ghost) do not fit this scene (%d ghost)", sc.n_fluid,
                 sc.n_ghost, s->pt.n_ghost);
        *mismatch = 1;
        rc = -1;
    }
    if (rc == 0) {
        s->pt.n_fluid = (int)sc.n_fluid;
        s->pt.n = s->pt.n_ghost + s->pt.n_fluid;
        rc = io_read_fields(f, "particles", s, msg, n);
    }
    if (rc == 0) {
        struct integrator_state ist;
        integrator_state(s, &ist);
        rc = read_integrator_state(f, &ist, msg, n);
    }
    if (rc == 0)
        rc = monitor_read(m, f, "monitors", msg, n);
    if (rc == 0) {
        hid_t g = H5Gopen2(f, "snapshots", H5P_DEFAULT);
        /* three series of one length (H5S_ALL reads a whole extent: each is checked) */
        static const char *const snap_ds[3] = {"index", "n", "time"};
        static const size_t snap_sz[3] = {sizeof(int), sizeof(int), sizeof(double)};
        int cnt = -1;
        for (int k = 0; k < 3 && g >= 0; k++) {
            hid_t d = H5Lexists(g, snap_ds[k], H5P_DEFAULT) > 0 ? H5Dopen2(g, snap_ds[k], H5P_DEFAULT) : -1;
            hsize_t dims[1];
            int ok = d >= 0 && io_dataset_shape(d, 1, snap_sz[k], dims) == 1 && (k == 0 || dims[0] == (hsize_t)cnt);
            if (d >= 0)
                H5Dclose(d);
            if (!ok) {
                rc = -1;
                break;
            }
            cnt = (int)dims[0];
        }
        if (cnt < 0)
            cnt = 0;
        run_outputs_free(o);
        int *idx = calloc((size_t)cnt + 1, sizeof(int)), *np = calloc((size_t)cnt + 1, sizeof(int));
        double *tt = calloc((size_t)cnt + 1, sizeof(double));
        if (g < 0 || !idx || !np || !tt)
            rc = -1;
        if (rc == 0 && cnt > 0) {
            hid_t d1 = H5Dopen2(g, "index", H5P_DEFAULT), d2 = H5Dopen2(g, "n", H5P_DEFAULT),
                  d3 = H5Dopen2(g, "time", H5P_DEFAULT);
            if (H5Dread(d1, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, idx) < 0 ||
                H5Dread(d2, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, np) < 0 ||
                H5Dread(d3, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tt) < 0)
                rc = -1;
            H5Dclose(d1);
            H5Dclose(d2);
            H5Dclose(d3);
        }
        for (int k = 0; rc == 0 && k < cnt; k++)
            run_outputs_add_snapshot(o, idx[k], tt[k], np[k]);
        free(idx);
        free(np);
        free(tt);
        if (g >= 0)
            H5Gclose(g);
        if (rc)
            snprintf(msg, n, "snapshot index damaged");
    }
    if (rc == 0) {
        s->t = sc.t;
        s->step = sc.step;
        s->mass_out = sc.mass_out;
        s->n_out = sc.n_out;
        long long next_id;
        if (s->par.refine && io_get_attr_int64(f, "next_id", &next_id) == 0)
            s->next_id = next_id;
        o->next_snap = (int)sc.next_snap;
        o->next_ckpt = sc.next_ckpt;
        m->next_k = sc.monitor_next_k;
        s->lists_valid = 0;
    }
    free(phys);
    H5Fclose(f);
    return rc;
}

enum checkpoint_result checkpoint_load_any(const char *dir, struct sim *s, struct monitor *m, struct run_outputs *o,
                                           char *msg, size_t n)
{
    return checkpoint_resume(dir, s, m, o, NULL, 1, msg, n);
}

enum checkpoint_result checkpoint_resume(const char *dir, struct sim *s, struct monitor *m, struct run_outputs *o,
                                         const char *physics, int force, char *msg, size_t n)
{
    long long steps[4096];
    int nc = list_checkpoints(dir, steps, 4096);
    for (int k = 0; k < nc; k++) {
        char path[4200], why[1024];
        int mismatch;
        ckpt_path(dir, steps[k], path, sizeof path);
        if (load_file(path, s, m, o, physics, force, &mismatch, why, sizeof why) == 0) {
            snprintf(msg, n, "%s", path);
            return CKPT_LOADED;
        }
        if (mismatch) {
            snprintf(msg, n, "%s: %s", path, why);
            return CKPT_MISMATCH;
        }
        fprintf(stderr, "dfsph-solve: checkpoint %s is damaged (%s); trying the previous one\n", path, why);
    }
    snprintf(msg, n, "%s", nc ? "no valid checkpoint" : "no checkpoint");
    return CKPT_NONE;
}
