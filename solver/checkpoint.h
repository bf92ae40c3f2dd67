/*
 * checkpoint.h -- restart files: a run continues from one bit for bit.
 *
 * DIR/checkpoint_SSSSSSSSSSSS.h5 (S = step), written at the end of a step:
 *   /  attributes  format_version, code_version, scene, time, step, n_fluid, n_ghost,
 *                  mass_out, n_out, config (resolved scene), config_physics (the
 *                  physics keys only: the fingerprint a resume is checked against),
 *                  next_snapshot, next_checkpoint, monitor_next_k,
 *                  state_checksum (FNV-1a 64 of everything below, as int64), and
 *                  `complete` = 1, written last
 *   /particles     the fluid state: position, velocity, density, mass, id
 *                  (chunked, Fletcher32-checksummed); ghosts are rebuilt from the
 *                  config, which fixes them
 *   /monitors      the monitor series so far (monitor.h)
 *   /snapshots     index, time, n of the snapshots written so far (for the XDMF)
 * Nothing else carries over between steps (both integrators start each step from
 * the state alone; neighbour lists are rebuilt and give the same sums, see
 * neighbour.h), so this is everything the continuation needs.
 *
 * Writing is atomic: a temporary name, close, fsync, rename, fsync the directory;
 * the new file is read back and verified before older ones beyond the newest
 * `keep` are deleted. The file ends in a trailer with a checksum of all its bytes
 * (io.h, sealed files). Reading checks, newest first: the trailer's checksum (before
 * HDF5 parses anything), the file opens, `complete` is
 * there, the format version is known, every dataset passes its checksum, the state
 * checksum matches; a damaged file is reported and the previous one tried.
 */
#ifndef DFSPH_CHECKPOINT_H
#define DFSPH_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

struct sim;
struct monitor;

/* 2: the file is sealed (io.h: a trailer with the FNV-1a 64 of the whole HDF5
 * image, checked before HDF5 reads it); 1 had no trailer and is refused. */
#define CHECKPOINT_FORMAT_VERSION 2

/* Run-control state a checkpoint carries besides the simulation. */
struct run_outputs {
    int next_snap;           /* index k of the next snapshot, at t = k * output.interval */
    int n_snaps, cap_snaps;
    int *snap_idx, *snap_np;
    double *snap_t;
    int64_t next_ckpt;       /* index of the next simulated-time checkpoint */
};

void run_outputs_add_snapshot(struct run_outputs *o, int idx, double t, int np);
void run_outputs_free(struct run_outputs *o);

/* Write a checkpoint of the current state into dir. 0, or -1 with msg (older
 * checkpoints are then untouched). */
int checkpoint_write(const char *dir, const struct sim *s, const struct monitor *m, const struct run_outputs *o,
                     const char *config, const char *physics, int keep, char *msg, size_t n);

enum checkpoint_result { CKPT_LOADED, CKPT_NONE, CKPT_MISMATCH };

/*
 * Load the newest valid checkpoint of dir into s (already built from the same
 * config: ghosts in place), m and o. Damaged files are reported on stderr and
 * skipped. A checkpoint whose config_physics differs from `physics` gives
 * CKPT_MISMATCH with the differing keys in msg, unless force.
 */
enum checkpoint_result checkpoint_resume(const char *dir, struct sim *s, struct monitor *m, struct run_outputs *o,
                                         const char *physics, int force, char *msg, size_t n);

/* The newest valid checkpoint of dir, of whatever configuration and ghosts: its fluid
 * goes after the ghosts of s (a stem, stem.h). */
enum checkpoint_result checkpoint_load_any(const char *dir, struct sim *s, struct monitor *m, struct run_outputs *o,
                                           char *msg, size_t n);

/* Validate one checkpoint file without loading it (tests, tools). 0 if valid. */
int checkpoint_check_file(const char *path, char *msg, size_t n);

#endif
