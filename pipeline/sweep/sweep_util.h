/*
 * sweep_util.h -- what dfsph-sweep needs from the operating system: who a process
 * is (pid + start time + boot), the per-run-directory lock, running a program and
 * capturing its output, the solver's DIR/status file, small file and time helpers.
 *
 * Identity of a process: a pid alone can be reused after the process is gone, so
 * a process is named by (host, boot id, pid, start time in clock ticks since boot,
 * field 22 of /proc/PID/stat). Two processes never share all four.
 *
 * The run-directory lock: the driver takes an exclusive flock(2) on
 * RUN_DIR/sweep.lock before it starts a solver there and hands the descriptor to
 * the solver across exec, so the lock is held exactly as long as a process that
 * may write into the directory lives (locks vanish with their holders, also on
 * SIGKILL and reboot). Two solvers can never run in one directory.
 */
#ifndef DFSPH_SWEEP_UTIL_H
#define DFSPH_SWEEP_UTIL_H

#include <stddef.h>
#include <sys/types.h>

#include "fileutil.h" /* file_write_atomic, file_mkdir_p */
#include "text.h"     /* struct strbuf, fmt_double */

/* ---- process identity */
struct proc_ident {
    char host[256];
    char boot_id[64];
    long pid;
    long long start; /* clock ticks since boot; -1 if unknown */
};
/* The identity of this process. */
void proc_self(struct proc_ident *me);
/* Start time of pid (clock ticks since boot), or -1 if there is no such process. */
long long proc_start_time(long pid);
/* 1 if the process (pid, start) of this boot is alive, 0 if it is gone. */
int proc_alive(long pid, long long start);

/* Is the attempt that a 'running' case records still going? Its driver is named
 * by (host, boot, pid, start); its solver holds the run directory's lock. */
enum run_owner {
    OWNER_GONE,         /* driver and solver are gone: the case is resumable */
    OWNER_DRIVER_ALIVE, /* its driver lives (and looks after the case) */
    OWNER_SOLVER_ALIVE, /* its driver is gone, but a solver still holds the run directory */
    OWNER_FOREIGN       /* recorded on another host: cannot tell */
};
enum run_owner run_owner(const struct proc_ident *me, const char *host, const char *boot_id, long driver_pid,
                         long long driver_start, const char *run_dir);
const char *run_owner_name(enum run_owner w);

/* ---- run-directory lock (RUN_DIR/sweep.lock) */
/* Take the lock without waiting: a close-on-exec descriptor that holds it, or -1
 * with errno EWOULDBLOCK if another process holds it (or another errno). */
int rundir_lock(const char *run_dir);
/* 1 if a process holds the lock of run_dir, 0 if not (or there is no such directory). */
int rundir_busy(const char *run_dir);

/* ---- running a program */
/* Run argv[0] (a path) with argv, wait; its stdout and stderr are returned as
 * malloc'd strings. *status is the waitpid status. 0, or -1 if it could not be started. */
int run_capture(char *const argv[], char **out, char **err, int *status);
/* "exit 3", "killed by signal 9 (Killed)" */
void describe_wait_status(int status, char *buf, size_t n);

/* ---- the solver's DIR/status file ("key value" lines, see solver/run.c) */
struct run_status {
    int valid;
    char state[32];
    long pid;
    char host[256];
    double time, end_time, wall, updated;
    long long step;
    char message[512];
};
int run_status_read(const char *run_dir, struct run_status *st);

/* ---- files, strings, time */
/* Append a line (a newline is added) to path. 0 or -1. */
int append_line(const char *path, const char *line);
long long file_size(const char *path); /* -1 if absent */
int path_exists(const char *path);
/* ISO-8601 UTC: 2024-05-01T12:34:56Z */
void iso_now(char *buf, size_t n);
/* Seconds on a monotonic clock. */
double mono_now(void);
/* Unix time in seconds (wall clock). */
double unix_now(void);
/* Seconds since an ISO-8601 UTC time written by iso_now; -1 if unparsable. */
double seconds_since_iso(const char *iso);
/* hh:mm:ss, or "-" for a negative or non-finite value. */
void fmt_duration(double s, char *buf, size_t n);
/* malloc'd copy (exits on out of memory, like every allocation here). */
char *xstrdup(const char *s);
void *xrealloc(void *p, size_t n);

#endif
