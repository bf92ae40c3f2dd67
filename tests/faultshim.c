/* faultshim.so -- an LD_PRELOAD shim that makes the N-th write to chosen files fail
 * (tests/faults.sh).
 *
 *   FAULTSHIM_PATH    glob(s), '|'-separated (fnmatch without flags: '*' matches '/'),
 *                     matched against the path of the file a call writes to: the fd's
 *                     /proc/self/fd link, or rename's two paths as the program gave them
 *   FAULTSHIM_FAIL    N: the N-th matching call fails (1-based); N+: the N-th and every
 *                     later one (a disk that stays full); unset or 0: only count
 *   FAULTSHIM_ERRNO   ENOSPC (default) or EIO
 *   FAULTSHIM_SHORT   1: the N-th call, if it is a write, pwrite or pwrite64 of more than one
 *                     byte, writes the first half of its buffer and returns that count (a
 *                     short write, errno untouched) instead of failing; with N+ every later
 *                     call fails as usual (a disk that fills in the middle of a buffer). Any
 *                     other call at N fails as without it
 *   FAULTSHIM_EXE     glob: only a process whose executable (/proc/self/exe) matches counts
 *                     and fails calls (default: every process; FAULTSHIM_* is inherited by
 *                     the programs a driver starts, and each counts from 0)
 *   FAULTSHIM_REPORT  file: at exit, a line "pid P calls C failed F exe E" is appended
 *                     (only by a process that made a matching call)
 *   FAULTSHIM_TRACE   file: one line "n function path [FAILED]" per matching call
 *
 * The calls that count, each a place where a full or failing disk shows itself:
 *   write, pwrite, pwrite64, writev, pwritev   the data (SQLite writes with pwrite;
 *                                              the solver with write)
 *   fsync, fdatasync                           the commit of the data (EIO here is how
 *                                              a lost page surfaces on Linux)
 *   ftruncate, ftruncate64                     SQLite grows and shrinks its WAL and
 *                                              database files with it
 *   rename                                     the atomic commit of a temporary file
 *                                              (ENOSPC when the directory must grow)
 *   fflush, fclose of a stream open for writing  stdio's own writes happen inside libc,
 *                                              where they cannot be interposed: a
 *                                              stream's write error reaches the program
 *                                              at fflush/fclose anyway (sticky ferror),
 *                                              so that is where it is injected (fclose
 *                                              still closes the stream)
 * Not counted: open/creat (a full disk fails writes, not opens, unless inodes run
 * out), unlink, mkdir, writes to directories and to unmatched files.
 *
 * Counting is per process and deterministic for a program whose writes are: the
 * counter sits behind a mutex and a forked child starts again from 0.
 *
 * Under AddressSanitizer the runtime must come first in LD_PRELOAD
 * ("$(gcc -print-file-name=libasan.so):faultshim.so"): the program's calls then go
 * to ASan's interceptors, whose "real" functions (dlsym RTLD_NEXT) are this shim's,
 * whose own RTLD_NEXT are libc's. The shim itself is built without sanitizers.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

/* This file's own state: the configuration read at the first call and the counters.
 * (A shim has no struct to pass around: the functions it replaces fix the signatures.) */
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static int inited, active, fail_errno = ENOSPC, sticky, short_write;
static long fail_at, calls, failed;
static char patterns[4096];

static ssize_t (*real_write)(int, const void *, size_t);

static void *next_fn(const char *name)
{
    void *f = dlsym(RTLD_NEXT, name);
    if (!f) {
        fprintf(stderr, "faultshim: dlsym(%s): %s\n", name, dlerror());
        abort();
    }
    return f;
}
/* resolve real_NAME, the next definition of NAME (libc's), once */
#define RESOLVE(name)                                                                                                  \
    do {                                                                                                               \
        if (!real_##name)                                                                                              \
            *(void **)&real_##name = next_fn(#name);                                                                   \
    } while (0)

static void child_after_fork(void)
{
    calls = failed = 0;
}

static void init_locked(void)
{
    if (inited)
        return;
    inited = 1;
    const char *p = getenv("FAULTSHIM_PATH");
    if (!p || !*p)
        return;
    snprintf(patterns, sizeof patterns, "%s", p);
    const char *f = getenv("FAULTSHIM_FAIL");
    if (f && *f) {
        char *end;
        fail_at = strtol(f, &end, 10);
        sticky = *end == '+';
    }
    const char *e = getenv("FAULTSHIM_ERRNO");
    if (e && strcmp(e, "EIO") == 0)
        fail_errno = EIO;
    const char *sh = getenv("FAULTSHIM_SHORT");
    short_write = sh && strcmp(sh, "1") == 0;
    const char *x = getenv("FAULTSHIM_EXE");
    if (x && *x) {
        char exe[4096];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n <= 0)
            return;
        exe[n] = '\0';
        if (fnmatch(x, exe, 0) != 0)
            return; /* another program: it neither counts nor fails */
    }
    pthread_atfork(NULL, NULL, child_after_fork);
    active = 1;
}

static int path_matches(const char *path)
{
    char buf[sizeof patterns];
    memcpy(buf, patterns, sizeof buf);
    char *save = NULL;
    for (char *pat = strtok_r(buf, "|", &save); pat; pat = strtok_r(NULL, "|", &save))
        if (fnmatch(pat, path, 0) == 0)
            return 1;
    return 0;
}

static void append(const char *envname, const char *line)
{
    const char *file = getenv(envname);
    if (!file || !*file)
        return;
    int fd = open(file, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        return;
    RESOLVE(write);
    ssize_t w = real_write(fd, line, strlen(line));
    (void)w;
    close(fd);
}

/* Count a call on path (or on fd's file when path is NULL); 1: make it fail, 2: make it a
 * short write (FAULTSHIM_SHORT: the N-th call only; the caller falls back to 1 if it is
 * not a write of more than one byte). */
static int hit(const char *fn, int fd, const char *path, const char *path2)
{
    char link[4200];
    pthread_mutex_lock(&lock);
    init_locked();
    if (!active) {
        pthread_mutex_unlock(&lock);
        return 0;
    }
    int match = 0;
    if (path) {
        match = path_matches(path) || (path2 && path_matches(path2));
        snprintf(link, sizeof link, "%s%s%s", path, path2 ? " -> " : "", path2 ? path2 : "");
    } else {
        char proc[64];
        snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
        ssize_t n = readlink(proc, link, sizeof link - 1);
        if (n > 0) {
            link[n] = '\0';
            match = path_matches(link);
        }
    }
    int fail = 0;
    if (match) {
        calls++;
        fail = fail_at > 0 && (calls == fail_at || (sticky && calls > fail_at));
        failed += fail;
        if (fail && short_write && calls == fail_at)
            fail = 2;
        char line[4400];
        snprintf(line, sizeof line, "%ld %s %s%s\n", calls, fn, link, fail == 2 ? " SHORT FAILED" : fail ? " FAILED" : "");
        append("FAULTSHIM_TRACE", line);
    }
    pthread_mutex_unlock(&lock);
    return fail;
}

__attribute__((destructor)) static void report(void)
{
    pthread_mutex_lock(&lock);
    if (active && calls > 0) {
        char exe[4096] = "?", line[4300];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n > 0)
            exe[n] = '\0';
        snprintf(line, sizeof line, "pid %ld calls %ld failed %ld exe %s\n", (long)getpid(), calls, failed, exe);
        append("FAULTSHIM_REPORT", line);
    }
    pthread_mutex_unlock(&lock);
}

/* ------------------------------------------------------------ the interposed calls */

#define FAIL_IF(cond, ret)                                                                                             \
    do {                                                                                                               \
        if (cond) {                                                                                                    \
            errno = fail_errno;                                                                                        \
            return ret;                                                                                                \
        }                                                                                                              \
    } while (0)

/* the write calls: a short write (hit 2) passes the first half of the buffer on */
#define WRITE_HIT(name, n)                                                                                             \
    int h_ = hit(name, fd, NULL, NULL);                                                                                \
    FAIL_IF(h_ == 1 || (h_ == 2 && (n) < 2), -1);                                                                      \
    if (h_ == 2)                                                                                                       \
        n /= 2;

ssize_t write(int fd, const void *buf, size_t n)
{
    WRITE_HIT("write", n);
    RESOLVE(write);
    return real_write(fd, buf, n);
}

static ssize_t (*real_pwrite)(int, const void *, size_t, off_t);
ssize_t pwrite(int fd, const void *buf, size_t n, off_t off)
{
    WRITE_HIT("pwrite", n);
    RESOLVE(pwrite);
    return real_pwrite(fd, buf, n, off);
}

static ssize_t (*real_pwrite64)(int, const void *, size_t, off64_t);
ssize_t pwrite64(int fd, const void *buf, size_t n, off64_t off)
{
    WRITE_HIT("pwrite64", n);
    RESOLVE(pwrite64);
    return real_pwrite64(fd, buf, n, off);
}

static ssize_t (*real_writev)(int, const struct iovec *, int);
ssize_t writev(int fd, const struct iovec *iov, int cnt)
{
    FAIL_IF(hit("writev", fd, NULL, NULL), -1);
    RESOLVE(writev);
    return real_writev(fd, iov, cnt);
}

static ssize_t (*real_pwritev)(int, const struct iovec *, int, off_t);
ssize_t pwritev(int fd, const struct iovec *iov, int cnt, off_t off)
{
    FAIL_IF(hit("pwritev", fd, NULL, NULL), -1);
    RESOLVE(pwritev);
    return real_pwritev(fd, iov, cnt, off);
}

static int (*real_fsync)(int);
int fsync(int fd)
{
    FAIL_IF(hit("fsync", fd, NULL, NULL), -1);
    RESOLVE(fsync);
    return real_fsync(fd);
}

static int (*real_fdatasync)(int);
int fdatasync(int fd)
{
    FAIL_IF(hit("fdatasync", fd, NULL, NULL), -1);
    RESOLVE(fdatasync);
    return real_fdatasync(fd);
}

static int (*real_ftruncate)(int, off_t);
int ftruncate(int fd, off_t len)
{
    FAIL_IF(hit("ftruncate", fd, NULL, NULL), -1);
    RESOLVE(ftruncate);
    return real_ftruncate(fd, len);
}

static int (*real_ftruncate64)(int, off64_t);
int ftruncate64(int fd, off64_t len)
{
    FAIL_IF(hit("ftruncate64", fd, NULL, NULL), -1);
    RESOLVE(ftruncate64);
    return real_ftruncate64(fd, len);
}

static int (*real_rename)(const char *, const char *);
int rename(const char *from, const char *to)
{
    FAIL_IF(from && to && hit("rename", -1, from, to), -1);
    RESOLVE(rename);
    return real_rename(from, to);
}

/* a stream open for writing, whose file matches */
static int stream_hit(const char *fn, FILE *f)
{
    if (!f)
        return 0;
    int fd = fileno(f);
    if (fd < 0)
        return 0;
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || (fl & O_ACCMODE) == O_RDONLY)
        return 0;
    return hit(fn, fd, NULL, NULL);
}

static int (*real_fflush)(FILE *);
int fflush(FILE *f)
{
    FAIL_IF(stream_hit("fflush", f), EOF);
    RESOLVE(fflush);
    return real_fflush(f);
}

static int (*real_fclose)(FILE *);
int fclose(FILE *f)
{
    int fail = stream_hit("fclose", f);
    RESOLVE(fclose);
    int rc = real_fclose(f);
    FAIL_IF(fail, EOF);
    return rc;
}
