/*
 * sweep_run.c -- `dfsph-sweep run`: claim cases, hand them to a launcher
 * (launch.h: local fork/exec, or a Slurm job array), and record every outcome.
 *
 * A case is claimed in one BEGIN IMMEDIATE transaction (the write lock is taken
 * before the candidates are read, so two drivers never claim the same case),
 * together with the lock of its run directory (sweep_util.h). The solver runs on
 * the configuration stored at init, written to RUN_DIR/case.cfg:
 *
 *   dfsph-solve RUN_DIR/case.cfg --out RUN_DIR --resume --threads T --log
 *
 * with its output appended to RUN_DIR/solver.log, between a line of the driver
 * before each start ("=== dfsph-sweep: case ID attempt N ...") and one after it.
 * --resume is always safe: it continues from the newest valid checkpoint, starts
 * from t = 0 without one, and does nothing (exit 0) for a finished run.
 *
 * Outcomes: exit 0 -> done; exit 75 (checkpointed after SIGTERM) or death by
 * SIGKILL, SIGTERM, SIGINT, SIGHUP -> interrupted (resumable); any other exit
 * status or a crash (SIGSEGV, SIGABRT, ...) -> failed, with the solver's message
 * in `error`. A case interrupted by something else than this driver is left for
 * the next `run` (so that a run killed again and again by, say, the OOM killer
 * does not loop).
 *
 * The solvers get SIGTERM when the driver dies (PR_SET_PDEATHSIG): they
 * checkpoint and exit. The next driver finds their cases `running` with the
 * driver gone; once the run directory's lock is free (the solver has exited) it
 * marks them interrupted and resumes them. SIGTERM/SIGINT to the driver are
 * forwarded to the runs; a second one kills them.
 */
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "launch.h"

/* SIGTERM/SIGINT/SIGHUP received so far. A signal handler can only talk through a
 * global: this counter is dfsph-sweep's only file-level mutable state. */
static volatile sig_atomic_t stop_requests = 0;

static void on_stop(int sig)
{
    (void)sig;
    stop_requests = stop_requests + 1;
}

static void on_child(int sig) { (void)sig; } /* only to interrupt the sleep */

int sweep_stop_requests(void) { return (int)stop_requests; }

int in_list(char **l, int n, const char *s)
{
    for (int i = 0; i < n; i++)
        if (strcmp(l[i], s) == 0)
            return 1;
    return 0;
}

void list_add(char ***l, int *n, const char *s)
{
    if (in_list(*l, *n, s))
        return;
    *l = xrealloc(*l, sizeof **l * (size_t)(*n + 1));
    (*l)[(*n)++] = xstrdup(s);
}

void stamp(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    localtime_r(&t, &tm);
    strftime(buf, n, "%H:%M:%S", &tm);
}

void db_error(struct driver *dr)
{
    fprintf(stderr, "dfsph-sweep: %s\n", dr->db->err);
    db_rollback(dr->db);
    dr->db_failed = 1;
}

static int n_cores(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

void sleep_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL); /* a signal (SIGCHLD, SIGTERM) cuts it short */
}

/* ------------------------------------------------------------ claiming */

/* 1: claimed (c filled, the run directory locked), 0: nothing to claim, -1: database error. */
static int claim(struct driver *dr, struct claim *c)
{
    memset(c, 0, sizeof *c);
    c->lock_fd = -1;
    if (db_begin(dr->db))
        return -1;
    sqlite3_stmt *st = db_query(dr->db,
                                "SELECT id, run_dir, config, attempts FROM cases WHERE in_study = 1 AND "
                                "config <> '' AND (status IN ('pending', 'interrupted') OR (status = 'failed' AND "
                                "attempts > 0 AND failures <= ? AND coalesce(exit_code, -1) <> 2)) ORDER BY seq",
                                "i", (long long)dr->o->retries);
    if (!st)
        return -1;
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        const char *id = (const char *)sqlite3_column_text(st, 0);
        const char *run_dir = (const char *)sqlite3_column_text(st, 1);
        if (in_list(dr->leave, dr->n_leave, id))
            continue;
        int fd = -1;
        if (file_mkdir_p(run_dir) == 0)
            fd = rundir_lock(run_dir);
        if (fd < 0) {
            if (errno != EWOULDBLOCK && !in_list(dr->warned, dr->n_warned, id)) {
                fprintf(stderr, "dfsph-sweep: case %s: cannot lock %s/sweep.lock: %s\n", id, run_dir,
                        strerror(errno));
                list_add(&dr->warned, &dr->n_warned, id);
            }
            continue; /* a solver still holds it */
        }
        c->id = xstrdup(id);
        c->run_dir = xstrdup(run_dir);
        c->config = db_col_text(st, 2);
        c->attempt = sqlite3_column_int(st, 3) + 1;
        c->lock_fd = fd;
        break;
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
        snprintf(dr->db->err, sizeof dr->db->err, "%s: looking for a case: %s", dr->db->path,
                 sqlite3_errmsg(dr->db->h));
        return -1;
    }
    if (!c->id)
        return db_commit(dr->db) == 0 ? 0 : -1;
    if (dr->o->claim_delay > 0)
        sleep_s(dr->o->claim_delay); /* tests: hold the write lock, as a slow claim would */
    char now[32];
    iso_now(now, sizeof now);
    if (db_exec(dr->db,
                "UPDATE cases SET status = 'running', attempts = ?, pid = NULL, host = ?, boot_id = ?, "
                "driver_pid = ?, driver_start = ?, started_at = ?, finished_at = NULL, exit_code = NULL, "
                "error = NULL, updated_at = ? WHERE id = ?",
                "ittiittt", (long long)c->attempt, dr->me.host, dr->me.boot_id, (long long)dr->me.pid,
                (long long)dr->me.start, now, now, c->id) ||
        db_exec(dr->db,
                "INSERT INTO attempts (case_id, n, driver_pid, host, started_at, outcome) "
                "VALUES (?, ?, ?, ?, ?, 'running')",
                "tiitt", c->id, (long long)c->attempt, (long long)dr->me.pid, dr->me.host, now) ||
        db_commit(dr->db)) {
        close(c->lock_fd);
        free(c->id); /* not claimed: the caller frees only claims that were made */
        free(c->run_dir);
        free(c->config);
        c->id = c->run_dir = c->config = NULL;
        return -1;
    }
    return 1;
}

static void claim_free(struct claim *c)
{
    free(c->id);
    free(c->run_dir);
    free(c->config);
}

/* ------------------------------------------------------------ outcomes */

/* The reason of a failure: the solver's message lines of this attempt (launch.h). */
char *solver_error_text(const char *text)
{
    static const char *const info[] = {"resuming from", "starting from t = 0", " steps, ", "writing a checkpoint",
                                       "nothing to do", NULL};
    struct strbuf b = {0};
    int lines = 0;
    const char *last[3] = {NULL, NULL, NULL};
    size_t last_len[3] = {0, 0, 0};
    for (const char *p = text; *p;) {
        size_t len = strcspn(p, "\n");
        int is_info = 0;
        for (int k = 0; info[k] && !is_info; k++) {
            const char *hit = strstr(p, info[k]);
            is_info = hit && hit < p + len;
        }
        if (len > 0 && strncmp(p, "dfsph-solve: ", 13) == 0 && !is_info && lines < 2) {
            if (b.len)
                sb_add(&b, " | ");
            sb_printf(&b, "%.*s", (int)len, p);
            lines++;
        }
        if (len > 0 && strncmp(p, "=== dfsph-sweep", 15) != 0) {
            last[0] = last[1];
            last_len[0] = last_len[1];
            last[1] = last[2];
            last_len[1] = last_len[2];
            last[2] = p;
            last_len[2] = len;
        }
        p += len + (p[len] == '\n');
    }
    if (lines == 0) /* no message of the solver's: its last lines (e.g. a sanitizer's report) */
        for (int k = 0; k < 3; k++)
            if (last[k]) {
                if (b.len)
                    sb_add(&b, " | ");
                sb_printf(&b, "%.*s", (int)last_len[k], last[k]);
            }
    char *msg = sb_take(&b);
    if (strlen(msg) > 1000)
        strcpy(msg + 990, " ...");
    return msg;
}

/* Record the end of an attempt (launch.h). */
int record_end_tx(struct db *db, const char *id, int attempt, const char *outcome, int has_code, int code,
                  const char *error, double wall, int has_sim, double sim, int has_end, double end_time)
{
    char now[32];
    iso_now(now, sizeof now);
    int failed = strcmp(outcome, "failed") == 0;
    const char *status = strcmp(outcome, "lost") == 0 ? "interrupted" : outcome;
    if (db_exec(db,
                "UPDATE cases SET status = ?, finished_at = ?, wall_s = coalesce(wall_s, 0) + ?, exit_code = ?, "
                "error = ?, sim_time = coalesce(?, sim_time), end_time = coalesce(?, end_time), "
                "failures = failures + ?, updated_at = ? WHERE id = ? AND attempts = ? AND status = 'running'",
                "ttdItDDitti", status, now, wall, has_code, (long long)code, error, has_sim, sim, has_end, end_time,
                (long long)failed, now, id, (long long)attempt))
        return -1;
    int changed = db_changes(db);
    if (changed && db_exec(db,
                           "UPDATE attempts SET finished_at = ?, wall_s = ?, outcome = ?, exit_code = ?, error = ?, "
                           "sim_time = ? WHERE case_id = ? AND n = ?",
                           "tdtItDti", now, wall, outcome, has_code, (long long)code, error, has_sim, sim, id,
                           (long long)attempt))
        return -1;
    return changed;
}

int record_end(struct db *db, const char *id, int attempt, const char *outcome, int has_code, int code,
               const char *error, double wall, int has_sim, double sim, int has_end, double end_time)
{
    if (db_begin(db))
        return -1;
    int changed = record_end_tx(db, id, attempt, outcome, has_code, code, error, wall, has_sim, sim, has_end, end_time);
    if (changed < 0 || db_commit(db)) {
        db_rollback(db);
        return -1;
    }
    return changed;
}

void report_outcome(struct driver *dr, const char *id, int attempt, const char *outcome, const char *how, double wall,
                    const char *error, int external)
{
    char ts[16];
    stamp(ts, sizeof ts);
    printf("[%s] %-11s %-12s attempt %d  %s  wall %.1f s%s%s\n", ts, outcome, id, attempt, how, wall,
           error ? "  " : "", error ? error : "");
    if (external) {
        printf("[%s] %-11s %-12s was interrupted from outside this driver: left for the next run\n", ts, "note",
               id);
        list_add(&dr->leave, &dr->n_leave, id);
    }
    fflush(stdout);
    if (strcmp(outcome, "done") == 0)
        dr->n_done++;
    else if (strcmp(outcome, "failed") == 0)
        dr->n_failed++;
    else
        dr->n_interrupted++;
}


/* ------------------------------------------------------------ recovery */

struct running_row {
    char *id, *host, *boot_id, *run_dir, *started_at;
    int attempt;
    long driver_pid, pid;
    long long driver_start;
};

/* Cases marked running whose driver and solver are gone: interrupted (resumable).
 * Returns how many; *waiting: those whose solver is still exiting. */
static int recover(struct driver *dr, int *waiting)
{
    *waiting = 0;
    dr->last_recover = mono_now();
    sqlite3_stmt *st = db_query(dr->db,
                                "SELECT id, host, boot_id, run_dir, started_at, attempts, driver_pid, pid, "
                                "driver_start FROM cases WHERE status = 'running'",
                                "");
    if (!st)
        return -1;
    struct running_row *rows = NULL;
    int n = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        rows = xrealloc(rows, sizeof *rows * (size_t)(n + 1));
        struct running_row *r = &rows[n++];
        r->id = db_col_text(st, 0);
        r->host = db_col_text(st, 1);
        r->boot_id = db_col_text(st, 2);
        r->run_dir = db_col_text(st, 3);
        r->started_at = db_col_text(st, 4);
        r->attempt = sqlite3_column_int(st, 5);
        r->driver_pid = (long)sqlite3_column_int64(st, 6);
        r->pid = db_col_is_null(st, 7) ? 0 : (long)sqlite3_column_int64(st, 7);
        r->driver_start = db_col_is_null(st, 8) ? -1 : sqlite3_column_int64(st, 8);
    }
    sqlite3_finalize(st);
    int recovered = 0;
    for (int i = 0; i < n && recovered >= 0; i++) {
        struct running_row *r = &rows[i];
        if (local_runs(dr, r->id))
            continue;
        enum run_owner w = run_owner(&dr->me, r->host, r->boot_id, r->driver_pid, r->driver_start, r->run_dir);
        if (w == OWNER_SOLVER_ALIVE) {
            (*waiting)++;
            if (!in_list(dr->waiting, dr->n_waiting, r->id)) {
                char ts[16];
                stamp(ts, sizeof ts);
                printf("[%s] %-11s %-12s its driver (pid %ld) is gone; waiting for its solver to exit\n", ts,
                       "wait", r->id, r->driver_pid);
                fflush(stdout);
                list_add(&dr->waiting, &dr->n_waiting, r->id);
            }
            continue;
        }
        if (w != OWNER_GONE)
            continue;
        /* what the lost attempt did, from its status file (if it is that attempt's) */
        struct run_status rs;
        int has_rs = run_status_read(r->run_dir, &rs) == 0;
        if (has_rs && !(r->pid ? rs.pid == r->pid : rs.updated >= unix_now() - seconds_since_iso(r->started_at)))
            has_rs = 0;
        char msg[400];
        snprintf(msg, sizeof msg, "its driver (pid %ld on %s) is gone", r->driver_pid, r->host);
        int rc = record_end(dr->db, r->id, r->attempt, "lost", 0, 0, msg, has_rs ? rs.wall : 0.0, has_rs,
                            has_rs ? rs.time : 0.0, has_rs && rs.end_time > 0, has_rs ? rs.end_time : 0.0);
        if (rc < 0) {
            recovered = -1;
            break;
        }
        if (rc > 0) {
            char log[4400], line[800], ts[16];
            snprintf(log, sizeof log, "%s/solver.log", r->run_dir);
            snprintf(line, sizeof line, "=== dfsph-sweep: case %s attempt %d: %s -> interrupted (resumable)", r->id,
                     r->attempt, msg);
            append_line(log, line);
            stamp(ts, sizeof ts);
            printf("[%s] %-11s %-12s attempt %d: %s: resumable\n", ts, "recovered", r->id, r->attempt, msg);
            fflush(stdout);
            recovered++;
            dr->n_recovered++;
        }
    }
    for (int i = 0; i < n; i++) {
        free(rows[i].id);
        free(rows[i].host);
        free(rows[i].boot_id);
        free(rows[i].run_dir);
        free(rows[i].started_at);
    }
    free(rows);
    return recovered;
}

/* ------------------------------------------------------------ the loop */

/* Claim cases while the launcher takes more, and hand them to it; the number started. */
static int fill_slots(struct driver *dr)
{
    struct claim *c = NULL;
    int n = 0;
    while (!stop_requests && !dr->db_failed && !dr->launch_failed && dr->L->capacity(dr) > n) {
        c = xrealloc(c, sizeof *c * (size_t)(n + 1));
        int rc = claim(dr, &c[n]);
        dr->last_claim = mono_now();
        if (rc < 0) {
            db_error(dr);
            break;
        }
        if (rc == 0) {
            dr->claim_idle = 1;
            break;
        }
        n++;
    }
    if (n > 0)
        dr->L->submit(dr, c, n);
    for (int i = 0; i < n; i++)
        claim_free(&c[i]);
    free(c);
    return n;
}

struct tally {
    int total, done, failed, pending, interrupted, running;
};

static int count_cases(struct driver *dr, struct tally *t)
{
    memset(t, 0, sizeof *t);
    sqlite3_stmt *st =
        db_query(dr->db, "SELECT status, count(*) FROM cases WHERE in_study = 1 GROUP BY status", "");
    if (!st)
        return -1;
    while (sqlite3_step(st) == SQLITE_ROW) {
        const char *s = (const char *)sqlite3_column_text(st, 0);
        int k = sqlite3_column_int(st, 1);
        t->total += k;
        if (strcmp(s, "done") == 0)
            t->done += k;
        else if (strcmp(s, "failed") == 0)
            t->failed += k;
        else if (strcmp(s, "pending") == 0)
            t->pending += k;
        else if (strcmp(s, "interrupted") == 0)
            t->interrupted += k;
        else
            t->running += k;
    }
    sqlite3_finalize(st);
    return 0;
}

static void install_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop; /* no SA_RESTART: a signal cuts the sleep short */
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    /* a hangup (terminal closed) stops the sweep as SIGTERM does, unless it is ignored (nohup) */
    struct sigaction old;
    if (sigaction(SIGHUP, NULL, &old) == 0 && old.sa_handler != SIG_IGN)
        sigaction(SIGHUP, &sa, NULL);
    sa.sa_handler = on_child;
    sa.sa_flags = SA_NOCLDSTOP;
    sigaction(SIGCHLD, &sa, NULL);
}

/* The study's stem box (table study_stem, written by init; absent in a database of
 * before it): every run gets --stem-dir RESULTS/<study>.stems --stem-box (solver/stem.h). */
static int read_stem(struct driver *dr)
{
    sqlite3_stmt *st =
        db_query(dr->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'study_stem'", "");
    if (!st)
        return -1;
    int have = sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0) > 0;
    sqlite3_finalize(st);
    if (!have)
        return 0;
    st = db_query(dr->db, "SELECT x0, x1, y0, y1 FROM study_stem", "");
    if (!st)
        return -1;
    if (sqlite3_step(st) == SQLITE_ROW) {
        snprintf(dr->stem_box, sizeof dr->stem_box, "%.17g,%.17g,%.17g,%.17g", sqlite3_column_double(st, 0),
                 sqlite3_column_double(st, 1), sqlite3_column_double(st, 2), sqlite3_column_double(st, 3));
        snprintf(dr->stem_dir, sizeof dr->stem_dir, "%s.stems", dr->paths.runs);
    }
    sqlite3_finalize(st);
    return 0;
}

int sweep_run(const struct sweep_opts *o, const char *arg)
{
    struct driver dr;
    memset(&dr, 0, sizeof dr);
    dr.o = o;
    dr.L = o->launcher && strcmp(o->launcher, "slurm") == 0 ? &launcher_slurm : &launcher_local;
    if (sweep_paths(o, arg, 0, &dr.paths))
        return SWEEP_EXIT_INPUT;
    if (!path_exists(dr.paths.db)) {
        fprintf(stderr, "dfsph-sweep: %s: no such database; create it with `dfsph-sweep init %s [PRESET]`\n",
                dr.paths.db, arg);
        return SWEEP_EXIT_INPUT;
    }
    if (access(o->solver, X_OK) != 0) {
        fprintf(stderr, "dfsph-sweep: the solver %s: %s (build it with make, or give --solver)\n", o->solver,
                strerror(errno));
        return SWEEP_EXIT_INPUT;
    }
    if (dr.L->check(&dr)) {
        free(dr.impl);
        return SWEEP_EXIT_INPUT;
    }
    if (db_open(dr.paths.db, 0, &dr.db)) {
        fprintf(stderr, "dfsph-sweep: %s\n", dr.db->err);
        db_close(dr.db);
        free(dr.impl);
        return SWEEP_EXIT_RUNTIME;
    }
    if (read_stem(&dr)) {
        fprintf(stderr, "dfsph-sweep: %s\n", dr.db->err);
        db_close(dr.db);
        free(dr.impl);
        return SWEEP_EXIT_RUNTIME;
    }
    proc_self(&dr.me);
    int cores = n_cores();
    if (dr.L == &launcher_slurm) {
        dr.threads = o->threads ? o->threads : 1; /* --cpus-per-task */
        dr.jobs = 0;                              /* (the array's throttle: --array-max) */
    } else if (o->jobs) {
        dr.jobs = o->jobs;
        dr.threads = o->threads ? o->threads : (o->jobs > 1 ? 1 : cores);
    } else {
        dr.threads = o->threads ? o->threads : 1;
        dr.jobs = cores / dr.threads > 0 ? cores / dr.threads : 1;
    }
    install_handlers();

    struct tally t0;
    if (count_cases(&dr, &t0) != 0) {
        db_error(&dr);
        db_close(dr.db);
        free(dr.impl);
        return SWEEP_EXIT_RUNTIME;
    }
    if (dr.L == &launcher_slurm)
        printf("dfsph-sweep: run %s: %d cases (%d done, %d failed, %d to run or resume); launcher slurm, %d "
               "thread%s per task; driver pid %ld\n",
               dr.paths.name, t0.total, t0.done, t0.failed, t0.pending + t0.interrupted + t0.running, dr.threads,
               dr.threads > 1 ? "s" : "", dr.me.pid);
    else
        printf("dfsph-sweep: run %s: %d cases (%d done, %d failed, %d to run or resume); %d at a time, %d thread%s "
               "each (%d cores); driver pid %ld\n",
               dr.paths.name, t0.total, t0.done, t0.failed, t0.pending + t0.interrupted + t0.running, dr.jobs,
               dr.threads, dr.threads > 1 ? "s" : "", cores, dr.me.pid);
    fflush(stdout);

    int waiting = 0;
    if (recover(&dr, &waiting) < 0)
        db_error(&dr);
    for (;;) {
        if (stop_requests > dr.forwarded) {
            dr.forwarded = stop_requests;
            if (dr.L->cancel(&dr, stop_requests))
                break; /* (slurm, a second signal: the tasks are left to sync) */
        }
        int progress = 0;
        /* a claim is a write transaction: after one that found nothing, try again only
         * when something changed here (a run ended, a case was recovered) or every 5 s */
        if (dr.claim_idle && mono_now() - dr.last_claim > 5.0)
            dr.claim_idle = 0;
        if (!dr.claim_idle && fill_slots(&dr) > 0)
            progress = 1;
        if (o->no_wait && !dr.db_failed && dr.claim_idle) {
            printf("dfsph-sweep: --no-wait: %d task%s submitted; `dfsph-sweep sync %s` (or status) records them\n",
                   dr.n_started, dr.n_started == 1 ? "" : "s", arg);
            break;
        }
        if ((dr.db_failed || dr.launch_failed) && dr.forwarded == 0 && dr.L->active(&dr) > 0) {
            /* without the database nothing can be recorded: stop the runs (they checkpoint) */
            dr.L->cancel(&dr, 1);
            dr.forwarded = 1;
        }
        if (dr.L->poll(&dr) > 0) {
            progress = 1;
            dr.claim_idle = 0;
        }
        if (dr.L->active(&dr) == 0 && !progress) {
            if (stop_requests || dr.db_failed || dr.launch_failed)
                break;
            int rec = recover(&dr, &waiting);
            if (rec < 0) {
                db_error(&dr);
                break;
            }
            if (rec > 0) {
                dr.claim_idle = 0;
                continue;
            }
            if (fill_slots(&dr) > 0) /* the last look, with everything recorded so far */
                continue;
            if (waiting == 0 || dr.db_failed)
                break;
        }
        if (!progress)
            sleep_s(dr.L->poll_interval);
        if (!dr.db_failed && dr.L->capacity(&dr) > 0 && !stop_requests && mono_now() - dr.last_recover > 1.0) {
            int rec = recover(&dr, &waiting);
            if (rec < 0)
                db_error(&dr);
            else if (rec > 0)
                dr.claim_idle = 0;
        }
    }

    struct tally t;
    int counted = !dr.db_failed && count_cases(&dr, &t) == 0;
    printf("dfsph-sweep: this driver started %d run%s: %d done, %d failed, %d interrupted; recovered %d from gone "
           "drivers\n",
           dr.n_started, dr.n_started == 1 ? "" : "s", dr.n_done, dr.n_failed, dr.n_interrupted, dr.n_recovered);
    int rc;
    if (counted) {
        printf("dfsph-sweep: %s: %d cases: %d done, %d failed, %d running (other drivers), %d interrupted, %d "
               "pending\n",
               dr.paths.name, t.total, t.done, t.failed, t.running, t.interrupted, t.pending);
        if (t.failed)
            printf("dfsph-sweep: see `dfsph-sweep status %s` for the errors\n", arg);
    }
    if (dr.db_failed || dr.launch_failed)
        rc = SWEEP_EXIT_RUNTIME;
    else if (stop_requests) {
        printf("dfsph-sweep: interrupted; run `dfsph-sweep run %s` again to resume\n", arg);
        rc = SWEEP_EXIT_INTERRUPTED;
    } else if (!counted)
        rc = SWEEP_EXIT_RUNTIME;
    else if (t.failed || t.pending || t.interrupted)
        rc = SWEEP_EXIT_UNFINISHED;
    else
        rc = SWEEP_EXIT_OK;
    if (!dr.db_failed && db_checkpoint(dr.db) != 0) {
        fprintf(stderr, "dfsph-sweep: %s\n", dr.db->err);
        rc = SWEEP_EXIT_RUNTIME;
    }
    for (int i = 0; i < dr.n_leave; i++)
        free(dr.leave[i]);
    free(dr.leave);
    for (int i = 0; i < dr.n_waiting; i++)
        free(dr.waiting[i]);
    free(dr.waiting);
    for (int i = 0; i < dr.n_warned; i++)
        free(dr.warned[i]);
    free(dr.warned);
    local_free(&dr);
    free(dr.impl);
    db_close(dr.db);
    return rc;
}
