/*
 * launch_local.c -- the local launcher (the default): fork/exec of dfsph-solve on
 * this machine, N at a time (launch.h).
 *
 *   dfsph-solve RUN_DIR/case.cfg --out RUN_DIR --resume --threads T --log
 *
 * with its output appended to RUN_DIR/solver.log, between a line of the driver
 * before each start ("=== dfsph-sweep: case ID attempt N ...") and one after it.
 *
 * Outcomes (waitpid): exit 0 -> done; exit 75 (checkpointed after SIGTERM) or
 * death by SIGKILL, SIGTERM, SIGINT, SIGHUP -> interrupted (resumable); any other
 * exit status or a crash (SIGSEGV, SIGABRT, ...) -> failed, with the solver's
 * message in `error`. A case interrupted by something else than this driver is
 * left for the next `run`.
 *
 * The solvers get SIGTERM when the driver dies (PR_SET_PDEATHSIG): they
 * checkpoint and exit; the next driver recovers their cases (sweep_run.c).
 * cancel: SIGTERM to the runs (they checkpoint), then SIGKILL.
 *
 * Widening: runs start with the driver's threads (1 when -j > 1), so at the end of
 * a sweep the last run works alone on one core while the others idle. Once nothing
 * is left to claim and the runs use fewer threads than the budget (jobs x threads),
 * the run with the most time left (at least widen_min_s, 60 s, by its rate since its
 * first progress reading) gets SIGTERM: it checkpoints and exits 75, and is resumed
 * at once with the idle threads added. Only a run whose steps take widen_step_s
 * (20 ms) or more: a second thread costs each step 2-3 ms of (passive) barrier waits,
 * so it slows the short steps of a small run (docs/performance.md, "Widening": the
 * flume at 1 cm, 1.2 ms steps on one thread, 2.3 ms on two; at 2.5 mm 17.7 and 12.0).
 * The same bits: a run's results depend neither on its threads nor on a resume
 * (docs/architecture.md). Its attempts count the restart; the outcome line says
 * "widen". --no-widen keeps the threads fixed.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "launch.h"

struct slot {
    pid_t pid;
    char *id, *run_dir, *log;
    int attempt, threads;
    long long log_from; /* where this attempt's output starts in solver.log */
    double t0, last_progress;
    int has_first;           /* first progress reading of this attempt: */
    double first_t, first_w; /* its simulated time and the solver's wall then, s */
    long long first_step;    /* and its step */
    int widen;               /* stopped to resume with more threads (widening) */
};

struct local {
    struct slot *slot;
    int n_slot;
};

static struct local *L_(struct driver *dr)
{
    if (!dr->impl)
        dr->impl = calloc(1, sizeof(struct local));
    return dr->impl;
}

static char *solver_error(const char *log, long long from)
{
    char *text = read_file_from(log, from, 64 * 1024);
    if (!text)
        return xstrdup("(no solver output)");
    char *msg = solver_error_text(text);
    free(text);
    return msg;
}

/* The threads of -j x --threads that no run of this driver holds (widening). */
static int threads_idle(struct driver *dr)
{
    struct local *lo = L_(dr);
    int used = 0;
    for (int i = 0; i < lo->n_slot; i++)
        used += lo->slot[i].threads;
    return dr->jobs * dr->threads - used;
}

static void finish_slot(struct driver *dr, struct slot *s, int wstatus)
{
    struct local *lo = L_(dr);
    double wall = mono_now() - s->t0;
    struct run_status rs;
    int has_rs = run_status_read(s->run_dir, &rs) == 0 && rs.pid == (long)s->pid;
    const char *outcome;
    int code;
    char *error = NULL;
    char how[160];
    describe_wait_status(wstatus, how, sizeof how);
    if (WIFEXITED(wstatus)) {
        code = WEXITSTATUS(wstatus);
        char final[4400];
        snprintf(final, sizeof final, "%s/final.h5", s->run_dir);
        if (code == 0 && path_exists(final)) {
            outcome = "done";
        } else if (code == 0) { /* cannot happen with --resume and no --steps; never call it done */
            outcome = "failed";
            error = xstrdup("dfsph-sweep: the solver exited 0 but wrote no final.h5");
        } else if (code == 75) {
            outcome = "interrupted";
        } else {
            outcome = "failed";
            error = solver_error(s->log, s->log_from);
        }
    } else {
        int sig = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
        code = 128 + sig;
        if (sig == SIGKILL || sig == SIGTERM || sig == SIGINT || sig == SIGHUP) {
            outcome = "interrupted";
            error = xstrdup(how);
        } else {
            outcome = "failed";
            char *lines = solver_error(s->log, s->log_from);
            struct strbuf b = {0};
            sb_printf(&b, "crashed: %s: %s", how, lines);
            free(lines);
            error = sb_take(&b);
        }
    }
    int widened = s->widen && strcmp(outcome, "interrupted") == 0;
    int external = strcmp(outcome, "interrupted") == 0 && sweep_stop_requests() == 0 && !widened;
    if (s->widen && !widened) { /* it ended otherwise (done just then, failed): no restart */
        free(dr->widen_id);
        dr->widen_id = NULL;
    }
    char line[1600], t[64] = "";
    if (has_rs)
        snprintf(t, sizeof t, ", t = %.6g s", rs.time);
    snprintf(line, sizeof line, "=== dfsph-sweep: case %s attempt %d: %s -> %s (wall %.1f s%s)%s%s", s->id,
             s->attempt, how, outcome, wall, t, error ? ": " : "", error ? error : "");
    append_line(s->log, line);
    int rc = record_end(dr->db, s->id, s->attempt, outcome, 1, code, error, wall, has_rs, has_rs ? rs.time : 0.0,
                        has_rs && rs.end_time > 0, has_rs ? rs.end_time : 0.0);
    if (rc < 0)
        db_error(dr);
    if (widened) { /* resumed at once: not an interruption of the sweep */
        char ts[16];
        stamp(ts, sizeof ts);
        printf("[%s] %-11s %-12s attempt %d  checkpointed%s  wall %.1f s: resumes with %d threads\n", ts, "widen",
               s->id, s->attempt, t, wall, s->threads + threads_idle(dr));
        fflush(stdout);
    } else {
        report_outcome(dr, s->id, s->attempt, outcome, how, wall, error, external);
    }
    free(error);
    free(s->id);
    free(s->run_dir);
    free(s->log);
    *s = lo->slot[--lo->n_slot];
}

static int reap(struct driver *dr)
{
    struct local *lo = L_(dr);
    int any = 0;
    for (;;) {
        int wstatus;
        pid_t pid = waitpid(-1, &wstatus, WNOHANG);
        if (pid <= 0)
            break;
        for (int i = 0; i < lo->n_slot; i++)
            if (lo->slot[i].pid == pid) {
                finish_slot(dr, &lo->slot[i], wstatus);
                any = 1;
                break;
            }
    }
    return any;
}


/* ------------------------------------------------------------ starting a run */

static void start(struct driver *dr, struct claim *c)
{
    struct local *lo = L_(dr);
    char cfg[4400], log[4400], threads[16], line[16000], now[32];
    snprintf(cfg, sizeof cfg, "%s/case.cfg", c->run_dir);
    snprintf(log, sizeof log, "%s/solver.log", c->run_dir);
    int n_threads = dr->threads;
    if (dr->widen_id && strcmp(dr->widen_id, c->id) == 0) {
        if (threads_idle(dr) > n_threads)
            n_threads = threads_idle(dr);
        free(dr->widen_id);
        dr->widen_id = NULL;
    }
    snprintf(threads, sizeof threads, "%d", n_threads);
    /* without a stem box the NULL in place of --stem-dir ends the list */
    char *argv[] = {(char *)dr->o->solver, cfg, "--out", c->run_dir, "--resume", "--threads", threads, "--log",
                    dr->stem_dir[0] ? "--stem-dir" : NULL, dr->stem_dir, "--stem-box", dr->stem_box, NULL};
    iso_now(now, sizeof now);
    snprintf(line, sizeof line,
             "=== dfsph-sweep: case %s attempt %d (driver pid %ld on %s, %s): %s %s --out %s --resume --threads %s "
             "--log%s%s%s%s",
             c->id, c->attempt, dr->me.pid, dr->me.host, now, dr->o->solver, cfg, c->run_dir, threads,
             dr->stem_dir[0] ? " --stem-dir " : "", dr->stem_dir, dr->stem_dir[0] ? " --stem-box " : "",
             dr->stem_dir[0] ? dr->stem_box : "");
    /* the configuration stored at init is what runs, whatever the scene file says now.
     * A file that cannot be written (a full disk) is no fault of the case: it is left
     * interrupted, for the next run, and this driver starts no more (the Slurm
     * launcher's submit_failed does the same) and exits 1. */
    const char *unwritten = file_write_atomic(cfg, c->config, strlen(c->config)) != 0 ? cfg : append_line(log, line) != 0 ? log : NULL;
    if (unwritten) {
        char msg[4600];
        snprintf(msg, sizeof msg, "dfsph-sweep: cannot write %s: %s", unwritten, strerror(errno));
        fprintf(stderr, "%s\n", msg);
        close(c->lock_fd);
        if (record_end(dr->db, c->id, c->attempt, "interrupted", 0, 0, msg, 0.0, 0, 0.0, 0, 0.0) < 0)
            db_error(dr);
        list_add(&dr->leave, &dr->n_leave, c->id);
        dr->launch_failed = 1;
        return;
    }
    long long log_from = file_size(log);

    /* SIGTERM/SIGINT/SIGHUP wait until the child is known: then they are forwarded to it */
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGHUP);
    sigprocmask(SIG_BLOCK, &block, &old);
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid == 0) {
        /* the child: die with the driver (SIGTERM: the solver checkpoints) */
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent)
            _exit(75);
        signal(SIGTERM, SIG_DFL);
        signal(SIGINT, SIG_DFL);
        signal(SIGCHLD, SIG_DFL);
        struct sigaction hup;
        if (sigaction(SIGHUP, NULL, &hup) == 0 && hup.sa_handler != SIG_IGN)
            signal(SIGHUP, SIG_DFL); /* (an ignored SIGHUP, nohup, stays ignored) */
        sigprocmask(SIG_SETMASK, &old, NULL);
        int fd = open(log, O_WRONLY | O_APPEND | O_CREAT, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            if (fd > 2)
                close(fd);
        }
        int nul = open("/dev/null", O_RDONLY);
        if (nul >= 0) {
            dup2(nul, 0);
            if (nul > 2)
                close(nul);
        }
        fcntl(c->lock_fd, F_SETFD, 0); /* the solver holds the run directory's lock while it lives */
        /* runs share the cores with each other: OpenMP threads that spin at their
         * barriers would steal the time the other runs need (docs/performance.md,
         * "Waiting threads"). Passive waiting, unless the user chose. */
        setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
        execv(argv[0], argv);
        dprintf(2, "dfsph-sweep: cannot execute %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    int fork_errno = errno;
    close(c->lock_fd); /* the child's copy holds the lock now */
    if (pid < 0) {
        sigprocmask(SIG_SETMASK, &old, NULL);
        char msg[200];
        snprintf(msg, sizeof msg, "dfsph-sweep: cannot fork: %s", strerror(fork_errno));
        fprintf(stderr, "%s\n", msg);
        if (record_end(dr->db, c->id, c->attempt, "interrupted", 0, 0, msg, 0.0, 0, 0.0, 0, 0.0) < 0)
            db_error(dr);
        list_add(&dr->leave, &dr->n_leave, c->id);
        return;
    }
    lo->slot = xrealloc(lo->slot, sizeof *lo->slot * (size_t)(lo->n_slot + 1));
    struct slot *s = &lo->slot[lo->n_slot++];
    memset(s, 0, sizeof *s);
    s->pid = pid;
    s->id = xstrdup(c->id);
    s->run_dir = xstrdup(c->run_dir);
    s->log = xstrdup(log);
    s->attempt = c->attempt;
    s->threads = n_threads;
    s->log_from = log_from;
    s->t0 = s->last_progress = mono_now();
    sigprocmask(SIG_SETMASK, &old, NULL);
    dr->n_started++;

    if (db_begin(dr->db) ||
        db_exec(dr->db, "UPDATE cases SET pid = ? WHERE id = ? AND attempts = ?", "iti", (long long)pid, c->id,
                (long long)c->attempt) ||
        db_exec(dr->db, "UPDATE attempts SET pid = ? WHERE case_id = ? AND n = ?", "iti", (long long)pid, c->id,
                (long long)c->attempt) ||
        db_commit(dr->db))
        db_error(dr);
    char ts[16];
    stamp(ts, sizeof ts);
    printf("[%s] %-11s %-12s attempt %d  pid %ld  %s\n", ts, "start", c->id, c->attempt, (long)pid, c->run_dir);
    fflush(stdout);
}

/* ------------------------------------------------------------ progress, recovery */

static void update_progress(struct driver *dr)
{
    struct local *lo = L_(dr);
    double now = mono_now();
    for (int i = 0; i < lo->n_slot; i++) {
        struct slot *s = &lo->slot[i];
        struct run_status rs;
        /* the first reading as soon as the solver has written one (widening's rate is
         * taken from it); the database only every 10 s */
        if (!s->has_first && run_status_read(s->run_dir, &rs) == 0 && rs.pid == (long)s->pid) {
            s->has_first = 1;
            s->first_t = rs.time;
            s->first_w = rs.wall;
            s->first_step = rs.step;
        }
        if (now - s->last_progress < 10.0)
            continue;
        s->last_progress = now;
        if (run_status_read(s->run_dir, &rs) != 0 || rs.pid != (long)s->pid)
            continue;
        if (db_exec(dr->db, "UPDATE cases SET sim_time = ?, end_time = ? WHERE id = ? AND attempts = ?", "ddti",
                    rs.time, rs.end_time, s->id, (long long)s->attempt))
            db_error(dr);
    }
}


/* ------------------------------------------------------------ widening */

/* Seconds the run in s has left by its rate since its first progress reading, and
 * the wall of one of its steps (*step_s); -1 when there is no estimate yet (less than
 * 3 s of its wall between the readings: the solver writes its status every 2 s). */
static double time_left(const struct slot *s, double *step_s)
{
    struct run_status rs;
    if (!s->has_first || run_status_read(s->run_dir, &rs) != 0 || rs.pid != (long)s->pid)
        return -1.0;
    double dw = rs.wall - s->first_w, dt = rs.time - s->first_t;
    long long dn = rs.step - s->first_step;
    if (dw < 3.0 || dt <= 0.0 || dn <= 0 || rs.end_time <= rs.time)
        return -1.0;
    *step_s = dw / (double)dn;
    return (rs.end_time - rs.time) * dw / dt;
}

/* Nothing left to claim and threads of the budget idle: stop the run with the most
 * time left (it checkpoints); it is resumed with them (start). */
static void maybe_widen(struct driver *dr)
{
    struct local *lo = L_(dr);
    if (dr->widen_id) {
        for (int i = 0; i < lo->n_slot; i++)
            if (lo->slot[i].widen)
                return; /* still checkpointing */
        /* reaped, and not claimed again here: another driver took it first */
        free(dr->widen_id);
        dr->widen_id = NULL;
    }
    int idle = threads_idle(dr);
    if (dr->o->no_widen || !dr->claim_idle || sweep_stop_requests() || dr->db_failed || dr->launch_failed ||
        lo->n_slot == 0 || idle <= 0)
        return;
    int best = -1;
    double best_left = -1.0;
    for (int i = 0; i < lo->n_slot; i++) {
        double step_s = 1e30, left = dr->o->widen_min_s > 0 ? time_left(&lo->slot[i], &step_s) : 0.0;
        if (left >= dr->o->widen_min_s && left >= best_left && step_s >= dr->o->widen_step_s) {
            best = i;
            best_left = left;
        }
    }
    if (best < 0)
        return;
    struct slot *s = &lo->slot[best];
    if (kill(s->pid, SIGTERM) != 0)
        return;
    s->widen = 1;
    dr->widen_id = xstrdup(s->id);
    char ts[16];
    stamp(ts, sizeof ts);
    printf("[%s] %-11s %-12s attempt %d  nothing left to start, %d of %d threads idle: SIGTERM (it checkpoints)"
           ", ~%.0f s left\n",
           ts, "widen", s->id, s->attempt, idle, dr->jobs * dr->threads, best_left);
    fflush(stdout);
}

/* ------------------------------------------------------------ the launcher */

static int local_check(struct driver *dr)
{
    (void)dr;
    return 0;
}

static int local_capacity(struct driver *dr) { return dr->jobs - L_(dr)->n_slot; }

static void local_submit(struct driver *dr, struct claim *c, int n)
{
    for (int i = 0; i < n; i++)
        start(dr, &c[i]);
}

static int local_poll(struct driver *dr)
{
    int any = reap(dr);
    if (!dr->db_failed)
        update_progress(dr);
    if (!any) /* after a run ended, claim first: a failed case may be retried */
        maybe_widen(dr);
    return any;
}

static int local_active(struct driver *dr) { return L_(dr)->n_slot; }

static int local_cancel(struct driver *dr, int n)
{
    struct local *lo = L_(dr);
    int sig = n >= 2 ? SIGKILL : SIGTERM;
    for (int i = 0; i < lo->n_slot; i++)
        kill(lo->slot[i].pid, sig);
    char ts[16];
    stamp(ts, sizeof ts);
    printf("[%s] %-11s %s to %d run%s (%s)\n", ts, "signal", sig == SIGKILL ? "SIGKILL" : "SIGTERM", lo->n_slot,
           lo->n_slot == 1 ? "" : "s",
           sig == SIGKILL ? "they resume from their previous checkpoint"
                          : "they checkpoint and stop; a second signal kills them");
    fflush(stdout);
    return 0; /* wait for them and record them */
}

/* the cases this driver runs now (recover leaves them alone) */
int local_runs(struct driver *dr, const char *id)
{
    if (dr->L != &launcher_local || !dr->impl)
        return 0;
    struct local *lo = L_(dr);
    for (int i = 0; i < lo->n_slot; i++)
        if (strcmp(lo->slot[i].id, id) == 0)
            return 1;
    return 0;
}

void local_free(struct driver *dr)
{
    free(dr->widen_id);
    dr->widen_id = NULL;
    if (dr->L == &launcher_local && dr->impl) {
        free(L_(dr)->slot);
        free(dr->impl);
        dr->impl = NULL;
    }
}

const struct launcher launcher_local = {
    .name = "local",
    .check = local_check,
    .capacity = local_capacity,
    .submit = local_submit,
    .poll = local_poll,
    .active = local_active,
    .cancel = local_cancel,
    .poll_interval = 0.2,
};
