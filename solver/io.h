/*
 * io.h -- HDF5 particle files (snapshots, final.h5), sealed files and the XDMF index.
 *
 * One field table (io.c, `particle_fields`) drives the writer, the reader and the
 * checker: a new field is one line there. Layout of a particle file:
 *
 *   /                       attributes: time (s), step, scene, code_version,
 *                           format_version, n_fluid, n_ghost, mass_out (kg/m),
 *                           n_out, config (the resolved scene, libconfig text)
 *   /particles/position     float64 [N][2]   m        (x along the bed, y normal to it)
 *   /particles/velocity     float64 [N][2]   m/s
 *   /particles/density      float64 [N]      kg/m^3
 *   /particles/pressure     float64 [N]      Pa
 *   /particles/viscosity    float64 [N]      Pa s     apparent viscosity
 *   /particles/shear_rate   float64 [N]      1/s
 *   /particles/mass         float64 [N]      kg/m
 *   /particles/kind         int32   [N]      0 fluid, 1 ghost (solid wall)
 *   /particles/id           int64   [N]      stable particle id
 * Every dataset has a string attribute "units". Rows are in the solver's order
 * (ghosts first); use `kind` and `id`, not the row number.
 */
#ifndef DFSPH_IO_H
#define DFSPH_IO_H

#include <hdf5.h>

#include "fileutil.h"
#include <stddef.h>
#include <stdint.h>

#include "version.h"

struct sim;

#define IO_FORMAT_VERSION 1

/* Field table entry. */
struct field_desc {
    const char *name;
    const char *units;
    int ncomp;     /* 1 or 2 */
    int type;      /* 0: float64, 1: int32 kind (derived), 2: int64 */
    size_t off[2]; /* offsets of the component arrays in struct particles */
    int state;     /* part of the integrated/checkpointed state */
    const char *doc;
};
extern const struct field_desc particle_fields[];
extern const int n_particle_fields;

/* Recompute the derived fields (pressure, ghost values, viscosity) at the current
 * state, so that written files describe one instant. Does not change the trajectory. */
void io_refresh_derived(struct sim *s);

/* Write the particle fields of s into group `grp` of an open file (checksummed
 * with Fletcher32 when `checksum`). 0 or -1. */
int io_write_fields(hid_t file, const char *grp, const struct sim *s, int checksum, int state_only);

/*
 * Files are built in memory (HDF5's core driver) and written by io_commit_file with
 * plain POSIX calls: temporary name, write, fsync, rename, fsync of the directory.
 * HDF5 never writes to disk itself, so a full disk is an ordinary error return
 * (HDF5 1.10 crashes at exit after an H5Fclose that failed with ENOSPC).
 */
hid_t io_mem_file(void);
/* Close f and write its image to path atomically; `site` names the write for fault
 * injection. f is closed in every case. 0, or -1 with errno set (path untouched). */
int io_commit_file(hid_t f, const char *path, const char *site);
/*
 * Sealed files (checkpoints, monitors.h5, final.h5): the HDF5 image followed by a
 * 24-byte trailer,
 *   "DFSPHSUM", uint64 LE length of the image, uint64 LE FNV-1a 64 of the image,
 * which HDF5 and its tools ignore (bytes past the end of the HDF5 data). A reader
 * checks the trailer before HDF5 parses one byte (io_open_sealed), so a damaged
 * or truncated file is refused by dfsph, not handed to HDF5 1.10's decoder, which
 * reads out of bounds on some malformed object headers (docs/hardening.md).
 */
#define IO_SEAL_MAGIC "DFSPHSUM"
#define IO_SEAL_SIZE 24
/* io_commit_file, with the trailer appended to the image. */
int io_commit_file_sealed(hid_t f, const char *path, const char *site);
/* FNV-1a 64 of n bytes (the trailer's checksum; the stem key's name, stem.h). */
uint64_t io_fnv1a64(const void *p, size_t n);
/* Verify the trailer of a sealed file in memory: the length of its HDF5 image, or
 * -1 with msg (no trailer, wrong length, checksum mismatch). */
long long io_seal_check(const unsigned char *buf, size_t len, char *msg, size_t n);
/* Append the trailer to an image of len bytes in buf (room for IO_SEAL_SIZE more). */
void io_seal_append(unsigned char *buf, size_t len);
/* Read path whole, verify its trailer, open the image read-only from memory. The
 * file id, or -1 with msg. */
hid_t io_open_sealed(const char *path, char *msg, size_t n);
/* Is path, by its name, one of the files dfsph writes sealed (final.h5, monitors.h5,
 * checkpoint_*.h5)? Snapshots (snap_*.h5) are not sealed. */
int io_sealed_name(const char *path);
/* Open a file of a run read-only: one io_sealed_name says is sealed through
 * io_open_sealed (refused without a matching trailer), any other with H5Fopen. The
 * file id, or -1 with msg. For readers of both kinds (particle files: snapshots and
 * final.h5). */
hid_t io_open_output(const char *path, char *msg, size_t n);

/* The attributes and /particles of a particle file, into an open file. */
int io_write_particle_content(hid_t f, struct sim *s, const char *config_text);
/* A whole particle file, atomically. `site`: "snapshot" or "final". 0 or -1. */
int io_write_particle_file(struct sim *s, const char *path, const char *config_text, const char *site);

/* Fault injection for the tests: with DFSPH_FAULT="site:n[,site:n...]" in the
 * environment, the n-th write at that site (1-based) fails as a full disk would
 * (errno = ENOSPC). Sites: checkpoint, monitors, snapshot, final, database. */
int io_fault(const char *site);

/* Read the state fields from group grp into s->pt (already allocated for n_ghost +
 * n_fluid). 0 or -1 with msg. */
int io_read_fields(hid_t file, const char *grp, struct sim *s, char *msg, size_t n);

/* Attribute helpers. */
int io_attr_double(hid_t obj, const char *name, double v);
int io_attr_int64(hid_t obj, const char *name, long long v);
int io_attr_string(hid_t obj, const char *name, const char *v);
int io_get_attr_double(hid_t obj, const char *name, double *v);
int io_get_attr_int64(hid_t obj, const char *name, long long *v);
/* malloc'd string, or NULL */
char *io_get_attr_string(hid_t obj, const char *name);

/* The shape of an open dataset, checked before a reader sizes a buffer by it: a
 * simple dataspace of rank 1..max_rank (at most 4) whose extent (dims[0..rank-1];
 * dims[rank..max_rank-1] are set to 1) holds at most INT_MAX elements, all of them
 * stored in the file (storage size >= elements x elem_size, and the storage no
 * larger than the file). A damaged dataspace (a huge extent, another rank) or an
 * index that claims more data than the file holds gives -1; else the rank. HDF5
 * reads the whole extent into the buffer with H5S_ALL, so a reader that sized it
 * by a truncated or partial shape would overflow it. */
int io_dataset_shape(hid_t d, int max_rank, size_t elem_size, hsize_t *dims);

/* XDMF index of the snapshots of a run (snap_<index[k]>.h5 at times[k], npart[k] rows
 * of which the first n_ghost are ghosts: their number never changes in a run), rewritten
 * atomically. Two temporal grids: "fluid", the fluid particles alone (each snapshot's
 * /fluid views), and "all_particles", fluid and ghosts (/particles; select with kind).
 * 0, or -1 with errno set (the old index untouched). */
int io_write_xdmf(const char *dir, int n, const double *times, const int *index, const int *npart, int n_ghost);

#endif
