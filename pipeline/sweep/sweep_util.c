/* sweep_util.c -- operating-system helpers of dfsph-sweep; see sweep_util.h. */
#include "sweep_util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* ------------------------------------------------------------ memory, strings */

void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q) {
        fprintf(stderr, "dfsph-sweep: out of memory\n");
        exit(1);
    }
    return q;
}

char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = xrealloc(NULL, n);
    memcpy(d, s, n);
    return d;
}

/* ------------------------------------------------------------ time */

void iso_now(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

double mono_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double unix_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double seconds_since_iso(const char *iso)
{
    struct tm tm;
    memset(&tm, 0, sizeof tm);
    if (!iso || !strptime(iso, "%Y-%m-%dT%H:%M:%SZ", &tm))
        return -1;
    time_t t = timegm(&tm);
    return difftime(time(NULL), t);
}

void fmt_duration(double s, char *buf, size_t n)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, n, "-");
        return;
    }
    long t = (long)(s + 0.5);
    snprintf(buf, n, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
}

/* ------------------------------------------------------------ processes */

static void read_first_line(const char *path, char *buf, size_t n)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    if (fgets(buf, (int)n, f))
        buf[strcspn(buf, "\n")] = '\0';
    fclose(f);
}

long long proc_start_time(long pid)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    /* "pid (comm) state ppid ...": comm may hold spaces and parentheses, so count
     * fields after the last ')'; the start time is field 22 (field 3 is the state) */
    char *p = strrchr(buf, ')');
    if (!p)
        return -1;
    p++;
    for (int field = 3; field < 22; field++) {
        p += strspn(p, " ");
        p += strcspn(p, " ");
    }
    char *end;
    long long start = strtoll(p, &end, 10);
    return end == p ? -1 : start;
}

void proc_self(struct proc_ident *me)
{
    memset(me, 0, sizeof *me);
    gethostname(me->host, sizeof me->host - 1);
    read_first_line("/proc/sys/kernel/random/boot_id", me->boot_id, sizeof me->boot_id);
    me->pid = (long)getpid();
    me->start = proc_start_time(me->pid);
}

int proc_alive(long pid, long long start)
{
    if (pid <= 0)
        return 0;
    long long now = proc_start_time(pid);
    if (now < 0)
        return 0;
    /* a zombie is gone for our purpose: it writes nothing any more */
    char path[64], buf[512];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    read_first_line(path, buf, sizeof buf);
    const char *p = strrchr(buf, ')');
    if (p && p[1] == ' ' && (p[2] == 'Z' || p[2] == 'X'))
        return 0;
    return start < 0 || now == start;
}

enum run_owner run_owner(const struct proc_ident *me, const char *host, const char *boot_id, long driver_pid,
                         long long driver_start, const char *run_dir)
{
    if (host && host[0] && strcmp(host, me->host) != 0)
        return OWNER_FOREIGN;
    /* another boot: every process of that boot is gone */
    int same_boot = !boot_id || !boot_id[0] || strcmp(boot_id, me->boot_id) == 0;
    if (same_boot && proc_alive(driver_pid, driver_start))
        return OWNER_DRIVER_ALIVE;
    if (rundir_busy(run_dir))
        return OWNER_SOLVER_ALIVE;
    return OWNER_GONE;
}

const char *run_owner_name(enum run_owner w)
{
    switch (w) {
    case OWNER_GONE:
        return "driver gone";
    case OWNER_DRIVER_ALIVE:
        return "driver alive";
    case OWNER_SOLVER_ALIVE:
        return "driver gone, solver still exiting";
    case OWNER_FOREIGN:
        return "on another host";
    }
    return "?";
}

void describe_wait_status(int status, char *buf, size_t n)
{
    if (WIFEXITED(status))
        snprintf(buf, n, "exit %d", WEXITSTATUS(status));
    else if (WIFSIGNALED(status))
        snprintf(buf, n, "killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
    else
        snprintf(buf, n, "wait status %d", status);
}

int run_capture(char *const argv[], char **out, char **err, int *status)
{
    int po[2], pe[2];
    *out = *err = NULL;
    if (pipe2(po, O_CLOEXEC) != 0)
        return -1;
    if (pipe2(pe, O_CLOEXEC) != 0) {
        close(po[0]);
        close(po[1]);
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        close(po[0]);
        close(po[1]);
        close(pe[0]);
        close(pe[1]);
        return -1;
    }
    if (pid == 0) {
        dup2(po[1], 1);
        dup2(pe[1], 2);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0)
            dup2(devnull, 0);
        execv(argv[0], argv);
        dprintf(2, "dfsph-sweep: cannot execute %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(po[1]);
    close(pe[1]);
    struct strbuf b[2] = {{0}, {0}};
    struct pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
    int open_fds = 2;
    while (open_fds > 0) {
        if (poll(fds, 2, -1) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int i = 0; i < 2; i++) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            char chunk[4096];
            ssize_t r = read(fds[i].fd, chunk, sizeof chunk - 1);
            if (r > 0) {
                chunk[r] = '\0';
                sb_add(&b[i], chunk);
            } else if (r == 0 || errno != EINTR) {
                close(fds[i].fd);
                fds[i].fd = -1;
                open_fds--;
            }
        }
    }
    for (int i = 0; i < 2; i++)
        if (fds[i].fd >= 0)
            close(fds[i].fd);
    while (waitpid(pid, status, 0) < 0 && errno == EINTR)
        ;
    *out = sb_take(&b[0]);
    *err = sb_take(&b[1]);
    return 0;
}

/* ------------------------------------------------------------ run-directory lock */

static void lock_path(const char *run_dir, char *buf, size_t n) { snprintf(buf, n, "%s/sweep.lock", run_dir); }

int rundir_lock(const char *run_dir)
{
    char path[4200];
    lock_path(run_dir, path, sizeof path);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        return -1;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        close(fd);
        errno = e;
        return -1;
    }
    return fd;
}

int rundir_busy(const char *run_dir)
{
    char path[4200];
    lock_path(run_dir, path, sizeof path);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    int busy = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    close(fd); /* releases the lock if we got it */
    return busy;
}

/* ------------------------------------------------------------ the solver's status file */

int run_status_read(const char *run_dir, struct run_status *st)
{
    memset(st, 0, sizeof *st);
    char path[4200], line[1024];
    snprintf(path, sizeof path, "%s/status", run_dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        char *sp = strchr(line, ' ');
        const char *val = sp ? sp + 1 : "";
        if (sp)
            *sp = '\0';
        if (strcmp(line, "state") == 0)
            snprintf(st->state, sizeof st->state, "%s", val);
        else if (strcmp(line, "pid") == 0)
            st->pid = strtol(val, NULL, 10);
        else if (strcmp(line, "host") == 0)
            snprintf(st->host, sizeof st->host, "%s", val);
        else if (strcmp(line, "time") == 0)
            st->time = strtod(val, NULL);
        else if (strcmp(line, "end_time") == 0)
            st->end_time = strtod(val, NULL);
        else if (strcmp(line, "wall") == 0)
            st->wall = strtod(val, NULL);
        else if (strcmp(line, "step") == 0)
            st->step = strtoll(val, NULL, 10);
        else if (strcmp(line, "updated") == 0)
            st->updated = strtod(val, NULL);
        else if (strcmp(line, "message") == 0)
            snprintf(st->message, sizeof st->message, "%s", val);
    }
    fclose(f);
    st->valid = st->state[0] != '\0';
    return st->valid ? 0 : -1;
}

/* ------------------------------------------------------------ files */

int append_line(const char *path, const char *line)
{
    int fd = open(path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        return -1;
    size_t n = strlen(line);
    char *buf = xrealloc(NULL, n + 2);
    memcpy(buf, line, n);
    buf[n] = '\n';
    /* one write: O_APPEND makes it land whole at the end */
    int rc = write(fd, buf, n + 1) == (ssize_t)(n + 1) ? 0 : -1;
    free(buf);
    if (close(fd) != 0)
        rc = -1;
    return rc;
}

long long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}

int path_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

