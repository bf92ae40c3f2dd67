/*
 * sweep_import.c -- `dfsph-sweep import STUDY FROM`: adopt the finished runs of
 * another study instead of running them again.
 *
 * A case of STUDY is taken over from FROM (another study's database) when it has
 * never been started (pending, no attempt) and FROM holds a done case whose resolved
 * configuration (the `config` column, dfsph-solve --print-config) is the same text:
 * the solver is deterministic (the same configuration and code give the same bits,
 * whatever the threads or the interruptions), so the run FROM made is the run STUDY
 * would make. Ids need not match. The code version is not compared: it is read by
 * dfsph-post from the copied final.h5 and reported beside each row.
 *
 * Per case, without losing anything at any point of a kill:
 *   1. the run directory of FROM is copied file by file (fsync'ed; sweep.lock left
 *      out) into RUN_DIR.import, with a file `imported` naming the source;
 *   2. in one BEGIN IMMEDIATE transaction (no driver can claim the case meanwhile):
 *      the case is checked to be still pending and unstarted, RUN_DIR.import is
 *      renamed to RUN_DIR, the case takes the source's outcome columns (done,
 *      attempts, wall_s, times, host) and its attempts rows, and is committed.
 * A kill before the rename leaves RUN_DIR.import, which the next import removes; a
 * kill between the rename and the commit leaves RUN_DIR holding `imported` of the
 * same source, which the next import recognises and records. A case whose RUN_DIR
 * exists otherwise is left alone (named on stderr).
 *
 * Exit: 0 (also when nothing matched), 1 runtime failure (a copy, the database),
 * 2 bad input (no such database, STUDY and FROM the same file).
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fileutil.h"
#include "launch.h"
#include "text.h"

/* A message or a path into buf; a text longer than the buffer is cut (messages) or
 * refused by the caller's length check (paths: path_fits). */
static int say(char *buf, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int say(char *buf, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(buf, n, fmt, ap);
    va_end(ap);
    return k >= 0 && (size_t)k < n;
}

struct source_case {
    char *id, *config, *run_dir, *host, *started_at, *finished_at;
    int attempts, failures, has_exit, exit_code, has_wall, has_sim, has_end;
    long long pid;
    double wall_s, sim_time, end_time;
};

static void source_free(struct source_case *s, int n)
{
    for (int i = 0; i < n; i++) {
        free(s[i].id);
        free(s[i].config);
        free(s[i].run_dir);
        free(s[i].host);
        free(s[i].started_at);
        free(s[i].finished_at);
    }
    free(s);
}

/* The done cases of FROM. n, or -1 (d->err). */
static int source_load(struct db *d, struct source_case **out)
{
    sqlite3_stmt *st = db_query(d,
                                "SELECT id, config, run_dir, host, started_at, finished_at, attempts, failures, "
                                "exit_code, wall_s, sim_time, end_time, pid FROM cases WHERE status = 'done' "
                                "ORDER BY seq",
                                "");
    if (!st)
        return -1;
    struct source_case *s = NULL;
    int n = 0, cap = 0, rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (n == cap) {
            cap = cap ? 2 * cap : 32;
            s = xrealloc(s, (size_t)cap * sizeof *s);
        }
        struct source_case *c = &s[n++];
        memset(c, 0, sizeof *c);
        c->id = db_col_text(st, 0);
        c->config = db_col_text(st, 1);
        c->run_dir = db_col_text(st, 2);
        c->host = db_col_text_or_null(st, 3);
        c->started_at = db_col_text_or_null(st, 4);
        c->finished_at = db_col_text_or_null(st, 5);
        c->attempts = sqlite3_column_int(st, 6);
        c->failures = sqlite3_column_int(st, 7);
        c->has_exit = !db_col_is_null(st, 8);
        c->exit_code = sqlite3_column_int(st, 8);
        c->has_wall = !db_col_is_null(st, 9);
        c->wall_s = sqlite3_column_double(st, 9);
        c->has_sim = !db_col_is_null(st, 10);
        c->sim_time = sqlite3_column_double(st, 10);
        c->has_end = !db_col_is_null(st, 11);
        c->end_time = sqlite3_column_double(st, 11);
        c->pid = sqlite3_column_int64(st, 12);
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) {
        snprintf(d->err, sizeof d->err, "%s: reading the cases: %s", d->path, sqlite3_errmsg(d->h));
        source_free(s, n);
        return -1;
    }
    *out = s;
    return n;
}

/* rm -r of a directory of plain files (what a run directory, or a copy of one, holds). */
static int remove_tree(const char *dir)
{
    DIR *dd = opendir(dir);
    if (!dd)
        return errno == ENOENT ? 0 : -1;
    struct dirent *e;
    char p[8192];
    int rc = 0;
    while ((e = readdir(dd))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (!say(p, sizeof p, "%s/%s", dir, e->d_name)) {
            rc = -1;
            continue;
        }
        struct stat sb;
        if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode))
            rc |= remove_tree(p);
        else if (unlink(p) != 0)
            rc = -1;
    }
    closedir(dd);
    return rmdir(dir) == 0 ? rc : -1;
}

/* All of buf to fd (a short write continues, EINTR retried). 0 or -1 with errno. */
static int write_all(int fd, const char *buf, size_t len)
{
    for (size_t off = 0; off < len;) {
        ssize_t w = write(fd, buf + off, len - off);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        off += (size_t)w;
    }
    return 0;
}

/* fsync and close a file written with rc so far; the first error's errno is kept. */
static int finish_file(int fd, int rc)
{
    int e = errno;
    if (rc == 0 && fsync(fd) != 0)
        rc = -1, e = errno;
    if (close(fd) != 0 && rc == 0)
        rc = -1, e = errno;
    errno = e;
    return rc;
}

/* Write text into the new file `to`, fsync'ed. Not file_write_atomic: the file is
 * written into the staged RUN_DIR.import, which nobody reads before its rename, and
 * the directory is fsync'ed once after it (a failure of that fsync is an error here;
 * file_write_atomic would pass over its own). 0 or -1 with errno. */
static int write_new_file(const char *to, const char *text)
{
    int out = open(to, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (out < 0)
        return -1;
    return finish_file(out, write_all(out, text, strlen(text)));
}

static int copy_file(const char *from, const char *to)
{
    int in = open(from, O_RDONLY | O_CLOEXEC);
    if (in < 0)
        return -1;
    int out = open(to, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (out < 0) {
        int e = errno;
        close(in);
        errno = e;
        return -1;
    }
    static char buf[1 << 16];
    ssize_t k;
    int rc = 0;
    while (rc == 0 && (k = read(in, buf, sizeof buf)) > 0)
        rc = write_all(out, buf, (size_t)k);
    if (rc == 0 && k < 0)
        rc = -1;
    int e = errno;
    close(in);
    errno = e;
    return finish_file(out, rc);
}

/* Copy the plain files of run directory `from` into the new directory `to` (no
 * subdirectories: a run directory has none that a case needs), then the file
 * `imported`. 0 or -1 with msg. */
static int copy_run_dir(const char *from, const char *to, const char *provenance, char *msg, size_t n)
{
    if (mkdir(to, 0777) != 0) {
        say(msg, n, "%s: %s", to, strerror(errno));
        return -1;
    }
    DIR *dd = opendir(from);
    if (!dd) {
        say(msg, n, "%s: %s", from, strerror(errno));
        return -1;
    }
    struct dirent *e;
    char a[8192], b[8192];
    int rc = 0;
    while (rc == 0 && (e = readdir(dd))) {
        if (!strcmp(e->d_name, "sweep.lock") || !strcmp(e->d_name, "imported"))
            continue;
        struct stat sb;
        if (!say(a, sizeof a, "%s/%s", from, e->d_name) || !say(b, sizeof b, "%s/%s", to, e->d_name)) {
            say(msg, n, "%s/%s: path too long", to, e->d_name);
            rc = -1;
        } else if (lstat(a, &sb) != 0 || !S_ISREG(sb.st_mode)) {
            continue;
        } else if (copy_file(a, b) != 0) {
            say(msg, n, "copying %s to %s: %s", a, b, strerror(errno));
            rc = -1;
        }
    }
    closedir(dd);
    if (rc)
        return -1;
    if (!say(b, sizeof b, "%s/imported", to) || write_new_file(b, provenance) != 0) {
        say(msg, n, "%s: %s", b, strerror(errno));
        return -1;
    }
    if (file_fsync_dir(to) != 0) {
        say(msg, n, "%s: %s", to, strerror(errno));
        return -1;
    }
    return 0;
}

/* The transaction of step 2 (above). 1 recorded, 0 the case is no longer pending, -1 error (msg). */
static int record_import(struct db *d, const char *id, const struct source_case *s, struct db *from,
                         const char *staged, const char *run_dir, char *msg, size_t n)
{
    if (db_begin(d) != 0) {
        say(msg, n, "%s", d->err);
        return -1;
    }
    sqlite3_stmt *st = db_query(d, "SELECT status = 'pending' AND attempts = 0 FROM cases WHERE id = ?", "t", id);
    int still = st && sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
    if (!st) {
        say(msg, n, "%s", d->err);
        db_rollback(d);
        return -1;
    }
    if (!still) {
        db_rollback(d);
        return 0;
    }
    if (staged && rename(staged, run_dir) != 0) {
        say(msg, n, "rename %s to %s: %s", staged, run_dir, strerror(errno));
        db_rollback(d);
        return -1;
    }
    char parent[4096];
    say(parent, sizeof parent, "%s", run_dir);
    char *slash = strrchr(parent, '/');
    if (slash)
        *slash = '\0';
    if (staged && file_fsync_dir(slash ? parent : ".") != 0) {
        say(msg, n, "%s: %s", parent, strerror(errno));
        db_rollback(d);
        return -1;
    }
    int rc = db_exec(d,
                     "UPDATE cases SET status = 'done', attempts = ?, failures = ?, pid = ?, host = ?, "
                     "started_at = ?, finished_at = ?, wall_s = ?, exit_code = ?, error = NULL, sim_time = ?, "
                     "end_time = ?, driver_pid = NULL, driver_start = NULL, boot_id = NULL, "
                     "updated_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?",
                     "iiitttDIDDt", (long long)s->attempts, (long long)s->failures, s->pid, s->host, s->started_at,
                     s->finished_at, s->has_wall, s->wall_s, s->has_exit, (long long)s->exit_code, s->has_sim,
                     s->sim_time, s->has_end, s->end_time, id);
    /* the attempts that made the run, as the source recorded them */
    sqlite3_stmt *a = rc ? NULL
                         : db_query(from,
                                    "SELECT n, driver_pid, pid, host, started_at, finished_at, wall_s, outcome, "
                                    "exit_code, error, sim_time FROM attempts WHERE case_id = ? ORDER BY n",
                                    "t", s->id);
    if (!rc && !a)
        snprintf(d->err, sizeof d->err, "%s", from->err);
    while (a && rc == 0 && sqlite3_step(a) == SQLITE_ROW) {
        char *host = db_col_text_or_null(a, 3), *t0 = db_col_text(a, 4), *t1 = db_col_text_or_null(a, 5),
             *outcome = db_col_text(a, 7), *err = db_col_text_or_null(a, 9);
        rc = db_exec(d,
                     "INSERT INTO attempts (case_id, n, driver_pid, pid, host, started_at, finished_at, wall_s, "
                     "outcome, exit_code, error, sim_time) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     "tiIItttDtItD", id, sqlite3_column_int64(a, 0), !db_col_is_null(a, 1),
                     sqlite3_column_int64(a, 1), !db_col_is_null(a, 2), sqlite3_column_int64(a, 2), host, t0, t1,
                     !db_col_is_null(a, 6), sqlite3_column_double(a, 6), outcome, !db_col_is_null(a, 8),
                     sqlite3_column_int64(a, 8), err, !db_col_is_null(a, 10), sqlite3_column_double(a, 10));
        free(host);
        free(t0);
        free(t1);
        free(outcome);
        free(err);
    }
    sqlite3_finalize(a);
    if (rc == 0 && db_commit(d) == 0)
        return 1;
    say(msg, n, "%s", d->err);
    db_rollback(d);
    /* the run directory is in place with its `imported` file: the next import records it */
    return -1;
}

int sweep_import(const struct sweep_opts *o, const char *study, const char *from_arg)
{
    struct sweep_paths p, q;
    struct db *d = NULL, *from = NULL;
    int rc = sweep_open_db(o, study, &p, &d);
    if (rc)
        return rc;
    rc = sweep_open_db(o, from_arg, &q, &from);
    if (rc) {
        db_close(d);
        return rc;
    }
    struct stat sa, sb;
    if (stat(p.db, &sa) == 0 && stat(q.db, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino) {
        fprintf(stderr, "dfsph-sweep: import: %s and %s are the same database\n", p.db, q.db);
        db_close(d);
        db_close(from);
        return SWEEP_EXIT_INPUT;
    }
    struct source_case *src = NULL;
    int n_src = source_load(from, &src);
    if (n_src < 0) {
        fprintf(stderr, "dfsph-sweep: %s\n", from->err);
        db_close(d);
        db_close(from);
        return SWEEP_EXIT_RUNTIME;
    }
    sqlite3_stmt *st = db_query(d,
                                "SELECT id, config, run_dir, status, attempts FROM cases WHERE in_study = 1 "
                                "ORDER BY seq",
                                "");
    if (!st) {
        fprintf(stderr, "dfsph-sweep: %s\n", d->err);
        source_free(src, n_src);
        db_close(d);
        db_close(from);
        return SWEEP_EXIT_RUNTIME;
    }
    /* read the rows first: the transactions below write to the same table */
    struct row {
        char *id, *config, *run_dir;
        int open;
    } *rows = NULL;
    int n_rows = 0, cap = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        if (n_rows == cap) {
            cap = cap ? 2 * cap : 32;
            rows = xrealloc(rows, (size_t)cap * sizeof *rows);
        }
        struct row *r = &rows[n_rows++];
        r->id = db_col_text(st, 0);
        r->config = db_col_text(st, 1);
        r->run_dir = db_col_text(st, 2);
        r->open = strcmp((const char *)sqlite3_column_text(st, 3), "pending") == 0 && sqlite3_column_int(st, 4) == 0;
    }
    sqlite3_finalize(st);

    int imported = 0, kept = 0, errors = 0, unmatched = 0;
    for (int i = 0; i < n_rows; i++) {
        struct row *r = &rows[i];
        if (!r->open)
            continue;
        const struct source_case *s = NULL;
        for (int k = 0; k < n_src && !s; k++)
            if (strcmp(src[k].config, r->config) == 0)
                s = &src[k];
        if (!s) {
            unmatched++;
            continue;
        }
        struct strbuf prov = {0};
        sb_printf(&prov, "database %s\ncase %s\nrun_dir %s\n", q.db, s->id, s->run_dir);
        char final[8192], mark[8192], staged[8192], msg[8192];
        const char *stage = staged;
        if (!say(final, sizeof final, "%s/final.h5", s->run_dir) || !say(mark, sizeof mark, "%s/imported", r->run_dir) ||
            !say(staged, sizeof staged, "%s.import", r->run_dir)) {
            fprintf(stderr, "dfsph-sweep: import: %s: run directory path too long\n", r->id);
            errors++;
            sb_free(&prov);
            continue;
        }
        if (!path_exists(final)) {
            fprintf(stderr, "dfsph-sweep: import: %s: %s has no final.h5; not imported\n", r->id, s->run_dir);
            errors++;
            sb_free(&prov);
            continue;
        }
        if (path_exists(r->run_dir)) {
            if (sb_same_as_file(&prov, mark)) {
                stage = NULL; /* a copy a killed import renamed into place: record it */
            } else if (rmdir(r->run_dir) != 0) { /* an empty directory goes; anything else stays */
                fprintf(stderr, "dfsph-sweep: import: %s: %s exists and is not empty; left alone\n", r->id,
                        r->run_dir);
                kept++;
                sb_free(&prov);
                continue;
            }
        }
        if (stage) {
            char parent[8192];
            say(parent, sizeof parent, "%s", r->run_dir);
            char *slash = strrchr(parent, '/');
            if (slash)
                *slash = '\0';
            int ok = 1;
            if (slash && file_mkdir_p(parent) != 0)
                ok = say(msg, sizeof msg, "%s: %s", parent, strerror(errno)) && 0;
            else if (remove_tree(staged) != 0)
                ok = say(msg, sizeof msg, "removing the left-over %s: %s", staged, strerror(errno)) && 0;
            else if (copy_run_dir(s->run_dir, staged, prov.s, msg, sizeof msg) != 0)
                ok = 0;
            if (!ok) {
                fprintf(stderr, "dfsph-sweep: import: %s: %s\n", r->id, msg);
                remove_tree(staged);
                errors++;
                sb_free(&prov);
                continue;
            }
        }
        int got = record_import(d, r->id, s, from, stage, r->run_dir, msg, sizeof msg);
        if (got < 0) {
            fprintf(stderr, "dfsph-sweep: import: %s: %s\n", r->id, msg);
            errors++;
        } else if (got == 0) {
            printf("%-12s claimed meanwhile by a driver; not imported\n", r->id);
            remove_tree(staged);
            kept++;
        } else {
            char wall[64] = "-";
            if (s->has_wall)
                snprintf(wall, sizeof wall, "%.0f s", s->wall_s);
            printf("%-12s imported from %s (case %s, %s)\n", r->id, q.db, s->id, wall);
            imported++;
        }
        sb_free(&prov);
    }
    printf("dfsph-sweep: import %s from %s: %d imported, %d without a done case of the same configuration, "
           "%d left alone%s\n",
           p.name, q.name, imported, unmatched, kept, errors ? ", errors above" : "");
    for (int i = 0; i < n_rows; i++) {
        free(rows[i].id);
        free(rows[i].config);
        free(rows[i].run_dir);
    }
    free(rows);
    source_free(src, n_src);
    if (db_checkpoint(d) != 0) { /* what was recorded is safe in the -wal file */
        fprintf(stderr, "dfsph-sweep: %s\n", d->err);
        errors++;
    }
    db_close(d);
    db_close(from);
    return errors ? SWEEP_EXIT_RUNTIME : SWEEP_EXIT_OK;
}
