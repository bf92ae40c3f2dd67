/*
 * fileutil.h -- the file helpers of all three programs (dfsph-solve, dfsph-sweep,
 * dfsph-post): one atomic writer, one mkdir -p. No HDF5, no OpenMP: dfsph-sweep
 * links this object alone, as it does cli.o.
 *
 * An atomic write goes to PATH.tmp, is fsync'ed, renamed over PATH and its
 * directory fsync'ed: a reader sees the old file or the new one, never a part
 * (docs/files.md, docs/hardening.md).
 */
#ifndef DFSPH_FILEUTIL_H
#define DFSPH_FILEUTIL_H

#include <stddef.h>

/* Write len bytes to path atomically (above). 0, or -1 with errno (PATH.tmp removed). */
int file_write_atomic(const char *path, const void *buf, size_t len);
/* fsync a file, a directory. 0 or -1. */
int file_fsync_path(const char *path);
int file_fsync_dir(const char *dir);
/* mkdir -p (mode 0777 less the umask). 0 or -1 with errno. */
int file_mkdir_p(const char *dir);

#endif
