/*
 * launch_slurm.c -- the Slurm launcher (launch.h) and `dfsph-sweep sync`.
 *
 * submit: the claimed cases become one job array, one task per case:
 *
 *   sbatch --parsable --job-name dfsph-STUDY --array 0-(n-1)[%ARRAY_MAX] --requeue
 *          --cpus-per-task T [--partition P] [--time LIMIT]
 *          --output RUNS/slurm/slurm-%A_%a.out  RUNS/slurm/submit-K.sh
 *
 * RUNS/slurm/submit-K.cases lists the tasks' cases (id, attempt, run directory;
 * line i+1 for task i), RUNS/slurm/submit-K.sh is the task: it takes the run
 * directory's sweep.lock (flock), runs
 *
 *   dfsph-solve RUN_DIR/case.cfg --out RUN_DIR --resume --threads T --log [--max-wall W]
 *
 * appending to RUN_DIR/solver.log between the same "=== dfsph-sweep: case ID
 * attempt N (...)" lines as the local launcher, and writes its own status file,
 * RUN_DIR/task.status ("key value" lines: case, attempt, job, host, state running
 * or ended, exit, signal, solver_pid, started, ended, restarts). W, with
 * --time-limit, is the limit less 10 % (at least 20 s, at most 10 min): the solver
 * checkpoints and exits 75 before Slurm would kill it. The tasks never open the
 * database, which stays on the submitting host.
 *
 * sync (slurm_sync; poll, `sync` and `status` call it): for every case running on
 * Slurm (cases.host 'slurm:JOB_TASK', table slurm_tasks), squeue's view and the
 * task's files, all recorded in one transaction:
 *   task.status of this attempt ended   exit 0 + final.h5 -> done; 75 -> interrupted
 *                                       (the wall budget: resubmitted by the waiting
 *                                       driver; a signal -- scancel, preemption -- :
 *                                       left for the next run); 128+TERM/KILL/INT/HUP
 *                                       -> interrupted; anything else -> failed
 *   in squeue                           still going: progress from RUN_DIR/status
 *   neither                             lost (cancelled while pending, a dead node):
 *                                       interrupted; sacct's state in the message when
 *                                       accounting is on
 * cancel: the first stop request scancels this driver's tasks (the solvers get
 * SIGTERM and checkpoint) and waits for them; a second one stops waiting.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "launch.h"

struct slurm {
    char sbatch[4096], squeue[4096], scancel[4096], sacct[4096];
    int n_submit;
    double last_poll;
};

static struct slurm *S_(struct driver *dr)
{
    if (!dr->impl)
        dr->impl = calloc(1, sizeof(struct slurm));
    return dr->impl;
}

double slurm_time_seconds(const char *s)
{
    /* [D-]HH[:MM[:SS]] with a day, else MM[:SS] or HH:MM:SS */
    long v[4];
    int n = 0, days = -1;
    const char *p = s;
    if (!*p)
        return -1;
    const char *dash = strchr(p, '-');
    if (dash) {
        char *end;
        long d = strtol(p, &end, 10);
        if (end != dash || d < 0 || end == p)
            return -1;
        days = (int)d;
        p = dash + 1;
    }
    while (*p && n < 4) {
        char *end;
        if (*p < '0' || *p > '9')
            return -1;
        v[n++] = strtol(p, &end, 10);
        p = end;
        if (*p == ':')
            p++;
        else if (*p)
            return -1;
    }
    if (*p || n == 0 || n > 3)
        return -1;
    if (days >= 0) { /* D-HH, D-HH:MM, D-HH:MM:SS */
        double h = (double)v[0], m = n > 1 ? (double)v[1] : 0, sec = n > 2 ? (double)v[2] : 0;
        return days * 86400.0 + h * 3600 + m * 60 + sec;
    }
    if (n == 1)
        return v[0] * 60.0;
    if (n == 2)
        return v[0] * 60.0 + (double)v[1];
    return v[0] * 3600.0 + v[1] * 60.0 + (double)v[2];
}

/* the solver's wall budget in a task: a little under the time limit */
static double max_wall(double limit)
{
    double margin = 0.1 * limit;
    if (margin < 20)
        margin = 20;
    if (margin > 600)
        margin = 600;
    return limit - margin;
}

/* name in PATH -> buf; 0, or -1 */
static int find_program(const char *name, char *buf, size_t n)
{
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/local/bin:/usr/bin:/bin";
    while (*path) {
        size_t len = strcspn(path, ":");
        snprintf(buf, n, "%.*s/%s", (int)len, len ? path : ".", name);
        if (access(buf, X_OK) == 0)
            return 0;
        path += len + (path[len] == ':');
    }
    buf[0] = '\0';
    return -1;
}

static void sh_quote(struct strbuf *b, const char *s)
{
    sb_add(b, "'");
    for (; *s; s++) {
        if (*s == '\'')
            sb_add(b, "'\\''");
        else
            sb_printf(b, "%c", *s);
    }
    sb_add(b, "'");
}

static int ensure_table(struct db *db)
{
    return db_exec(db,
                   "CREATE TABLE IF NOT EXISTS slurm_tasks (  -- dfsph-sweep --launcher slurm: one row per task\n"
                   "  case_id TEXT NOT NULL, attempt INTEGER NOT NULL,  -- the attempt (cases.attempts) it runs\n"
                   "  job_id TEXT NOT NULL, array_task INTEGER NOT NULL,  -- the task JOB_TASK\n"
                   "  submitted_at TEXT, state TEXT,  -- squeue's state at the last sync\n"
                   "  PRIMARY KEY (case_id, attempt))",
                   "");
}

static int has_table(struct db *db)
{
    sqlite3_stmt *st = db_query(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'slurm_tasks'", "");
    if (!st)
        return 0;
    int yes = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_finalize(st);
    return yes;
}

int slurm_has_running(struct db *db)
{
    sqlite3_stmt *st =
        db_query(db, "SELECT 1 FROM cases WHERE status = 'running' AND host LIKE 'slurm:%' LIMIT 1", "");
    if (!st)
        return 0;
    int yes = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_finalize(st);
    return yes;
}

/* ------------------------------------------------------------ checks */

static int slurm_check(struct driver *dr)
{
    struct slurm *S = S_(dr);
    const char *need[] = {"sbatch", "squeue", "scancel"};
    char *dst[] = {S->sbatch, S->squeue, S->scancel};
    for (int i = 0; i < 3; i++)
        if (find_program(need[i], dst[i], sizeof S->sbatch)) {
            fprintf(stderr,
                    "dfsph-sweep: --launcher slurm: %s is not in PATH (Slurm's client commands are needed: "
                    "sbatch, squeue, scancel; on Debian: apt-get install slurm-client)\n",
                    need[i]);
            return -1;
        }
    find_program("sacct", S->sacct, sizeof S->sacct); /* optional */
    if (dr->o->solver[0] != '/') {
        fprintf(stderr, "dfsph-sweep: --launcher slurm: the solver %s must be an absolute path (the tasks run "
                        "elsewhere)\n", dr->o->solver);
        return -1;
    }
    if (dr->o->time_limit_s > 0 && max_wall(dr->o->time_limit_s) <= 0) {
        fprintf(stderr, "dfsph-sweep: --time-limit %s: too short\n", dr->o->time_limit);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------ submit */

static void submit_failed(struct driver *dr, struct claim *c, int n, const char *msg)
{
    fprintf(stderr, "dfsph-sweep: %s\n", msg);
    for (int i = 0; i < n; i++) {
        if (record_end(dr->db, c[i].id, c[i].attempt, "interrupted", 0, 0, msg, 0.0, 0, 0.0, 0, 0.0) < 0)
            db_error(dr);
        list_add(&dr->leave, &dr->n_leave, c[i].id);
    }
    dr->launch_failed = 1;
}

static void slurm_submit(struct driver *dr, struct claim *c, int n)
{
    struct slurm *S = S_(dr);
    char dir[4400], base[4600], script[4700], manifest[4700], out_pat[4700], msg[6000];
    snprintf(dir, sizeof dir, "%s/slurm", dr->paths.runs);
    for (int i = 0; i < n; i++) {
        close(c[i].lock_fd); /* the task takes the lock where it runs (here too, on a one-node cluster) */
        c[i].lock_fd = -1;
    }
    if (file_mkdir_p(dir)) {
        snprintf(msg, sizeof msg, "cannot create %s: %s", dir, strerror(errno));
        submit_failed(dr, c, n, msg);
        return;
    }
    snprintf(base, sizeof base, "%s/submit-%ld-%ld-%d", dir, (long)unix_now(), dr->me.pid, ++S->n_submit);
    snprintf(script, sizeof script, "%s.sh", base);
    snprintf(manifest, sizeof manifest, "%s.cases", base);
    snprintf(out_pat, sizeof out_pat, "%s/slurm-%%A_%%a.out", dir);

    struct strbuf m = {0};
    for (int i = 0; i < n; i++) {
        char cfg[4400];
        snprintf(cfg, sizeof cfg, "%s/case.cfg", c[i].run_dir);
        if (file_write_atomic(cfg, c[i].config, strlen(c[i].config))) {
            snprintf(msg, sizeof msg, "cannot write %s: %s", cfg, strerror(errno));
            free(sb_take(&m));
            submit_failed(dr, c, n, msg);
            return;
        }
        sb_printf(&m, "%s\t%d\t%s\n", c[i].id, c[i].attempt, c[i].run_dir);
    }
    char *mtext = sb_take(&m);
    int wrote = file_write_atomic(manifest, mtext, strlen(mtext));
    free(mtext);
    if (wrote) {
        snprintf(msg, sizeof msg, "cannot write %s: %s", manifest, strerror(errno));
        submit_failed(dr, c, n, msg);
        return;
    }

    struct strbuf b = {0};
    char now[32];
    iso_now(now, sizeof now);
    sb_printf(&b, "#!/bin/bash\n# dfsph-sweep: study %s, %d task%s submitted %s by driver pid %ld on %s.\n"
                "# Task i runs the case on line i+1 of the manifest (id, attempt, run directory).\n",
            dr->paths.name, n, n == 1 ? "" : "s", now, dr->me.pid, dr->me.host);
    sb_add(&b, "set -u\nmanifest=");
    sh_quote(&b, manifest);
    sb_add(&b, "\nsolver=");
    sh_quote(&b, dr->o->solver);
    sb_printf(&b, "\nthreads=%d\n", dr->threads);
    if (dr->o->time_limit_s > 0)
        sb_printf(&b, "max_wall=%.0f\n", max_wall(dr->o->time_limit_s));
    else
        sb_add(&b, "max_wall=\n");
    sb_add(&b, "stem_dir=");
    sh_quote(&b, dr->stem_dir);
    sb_add(&b, "\nstem_box=");
    sh_quote(&b, dr->stem_box);
    sb_add(&b, "\n");
    sb_add(&b,
           "IFS=$'\\t' read -r id attempt dir < <(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$manifest\")\n"
           "task=${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\n"
           "host=$(hostname)\n"
           "started=$(date +%s.%N)\n"
           "pid=\n"
           "put() { # state exit signal: RUN_DIR/task.status, atomically\n"
           "    printf 'case %s\\nattempt %s\\njob %s\\nhost %s\\nstate %s\\nexit %s\\nsignal %s\\nsolver_pid %s\\n"
           "started %s\\nended %s\\nrestarts %s\\n' \\\n"
           "        \"$id\" \"$attempt\" \"$task\" \"$host\" \"$1\" \"$2\" \"$3\" \"$pid\" \"$started\" "
           "\"$(date +%s.%N)\" \"${SLURM_RESTART_COUNT:-0}\" >\"$dir/task.status.tmp\" &&\n"
           "        mv -f \"$dir/task.status.tmp\" \"$dir/task.status\"\n"
           "}\n"
           "log=$dir/solver.log\n"
           "exec 9>>\"$dir/sweep.lock\"\n"
           "if ! flock -n 9; then\n"
           "    echo \"=== dfsph-sweep: case $id attempt $attempt: slurm task $task on $host: another solver holds "
           "the run directory\" >>\"$log\"\n"
           "    put ended 75 busy\n"
           "    exit 0\n"
           "fi\n"
           "sig=\n"
           "trap 'sig=TERM' TERM; trap 'sig=INT' INT; trap 'sig=HUP' HUP; trap 'sig=USR1' USR1\n"
           "args=(\"$dir/case.cfg\" --out \"$dir\" --resume --threads \"$threads\" --log)\n"
           "[ -n \"$max_wall\" ] && args+=(--max-wall \"$max_wall\")\n"
           "[ -n \"$stem_dir\" ] && args+=(--stem-dir \"$stem_dir\" --stem-box \"$stem_box\")\n"
           "echo \"=== dfsph-sweep: case $id attempt $attempt (slurm task $task on $host, $(date -u +%FT%TZ)): "
           "$solver ${args[*]}\" >>\"$log\"\n"
           "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE} \"$solver\" \"${args[@]}\" >>\"$log\" 2>&1 </dev/null &\n"
           "pid=$!\n"
           "put running '' ''\n"
           "wait $pid\n"
           "while kill -0 $pid 2>/dev/null; do wait $pid; done  # a trapped signal interrupts wait\n"
           "wait $pid; rc=$?\n"
           "echo \"=== dfsph-sweep: case $id attempt $attempt: slurm task $task on $host: exit $rc${sig:+ "
           "(signal $sig)}\" >>\"$log\"\n"
           "put ended \"$rc\" \"$sig\"\n"
           "exit 0\n");
    char *stext = sb_take(&b);
    wrote = file_write_atomic(script, stext, strlen(stext));
    free(stext);
    if (wrote || chmod(script, 0755)) {
        snprintf(msg, sizeof msg, "cannot write %s: %s", script, strerror(errno));
        submit_failed(dr, c, n, msg);
        return;
    }

    char name[300], array[64], cpus[32];
    snprintf(name, sizeof name, "dfsph-%s", dr->paths.name);
    if (dr->o->array_max > 0)
        snprintf(array, sizeof array, "0-%d%%%d", n - 1, dr->o->array_max);
    else
        snprintf(array, sizeof array, "0-%d", n - 1);
    snprintf(cpus, sizeof cpus, "%d", dr->threads);
    char *argv[24];
    int k = 0;
    argv[k++] = S->sbatch;
    argv[k++] = "--parsable";
    argv[k++] = "--job-name";
    argv[k++] = name;
    argv[k++] = "--array";
    argv[k++] = array;
    argv[k++] = "--requeue";
    argv[k++] = "--cpus-per-task";
    argv[k++] = cpus;
    argv[k++] = "--output";
    argv[k++] = out_pat;
    if (dr->o->partition) {
        argv[k++] = "--partition";
        argv[k++] = (char *)dr->o->partition;
    }
    if (dr->o->time_limit) {
        argv[k++] = "--time";
        argv[k++] = (char *)dr->o->time_limit;
    }
    argv[k++] = script;
    argv[k] = NULL;
    char *out = NULL, *err = NULL;
    int status = 0;
    int rc = run_capture(argv, &out, &err, &status);
    long job = 0;
    if (rc == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 && out)
        job = strtol(out, NULL, 10);
    if (job <= 0) {
        char how[160] = "could not be started";
        if (rc == 0)
            describe_wait_status(status, how, sizeof how);
        snprintf(msg, sizeof msg, "sbatch (%s): %s: %.2000s%.2000s", script, how, err ? err : "", out ? out : "");
        for (char *p = msg; *p; p++)
            if (*p == '\n')
                *p = ' ';
        free(out);
        free(err);
        submit_failed(dr, c, n, msg);
        return;
    }
    free(out);
    free(err);

    if (db_begin(dr->db)) {
        db_error(dr);
        return;
    }
    for (int i = 0; i < n; i++) {
        char host[64];
        snprintf(host, sizeof host, "slurm:%ld_%d", job, i);
        char jid[32];
        snprintf(jid, sizeof jid, "%ld", job);
        if (db_exec(dr->db, "UPDATE cases SET host = ?, boot_id = '', pid = NULL WHERE id = ? AND attempts = ?",
                    "tti", host, c[i].id, (long long)c[i].attempt) ||
            db_exec(dr->db, "UPDATE attempts SET host = ? WHERE case_id = ? AND n = ?", "tti", host, c[i].id,
                    (long long)c[i].attempt) ||
            db_exec(dr->db,
                    "INSERT OR REPLACE INTO slurm_tasks (case_id, attempt, job_id, array_task, submitted_at, state) "
                    "VALUES (?, ?, ?, ?, ?, 'SUBMITTED')",
                    "titit", c[i].id, (long long)c[i].attempt, jid, (long long)i, now)) {
            db_error(dr);
            return;
        }
    }
    if (db_commit(dr->db)) {
        db_error(dr);
        return;
    }
    char ts[16];
    stamp(ts, sizeof ts);
    for (int i = 0; i < n; i++)
        printf("[%s] %-11s %-12s attempt %d  slurm task %ld_%d  %s\n", ts, "submitted", c[i].id, c[i].attempt, job,
               i, c[i].run_dir);
    fflush(stdout);
    dr->n_started += n;
}

/* ------------------------------------------------------------ sync */

struct task_status {
    char case_id[256], job[64], host[256], state[32], signal[32];
    int attempt, has_exit, exit_code;
    long solver_pid;
    double started, ended;
};

static int task_status_read(const char *run_dir, struct task_status *t)
{
    memset(t, 0, sizeof *t);
    char path[4400];
    snprintf(path, sizeof path, "%s/task.status", run_dir);
    char *text = read_file_from(path, 0, 16384);
    if (!text)
        return -1;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char *v = strchr(line, ' ');
        const char *val = v ? v + 1 : "";
        if (v)
            *v = '\0';
        if (strcmp(line, "case") == 0)
            snprintf(t->case_id, sizeof t->case_id, "%s", val);
        else if (strcmp(line, "attempt") == 0)
            t->attempt = atoi(val);
        else if (strcmp(line, "job") == 0)
            snprintf(t->job, sizeof t->job, "%s", val);
        else if (strcmp(line, "host") == 0)
            snprintf(t->host, sizeof t->host, "%s", val);
        else if (strcmp(line, "state") == 0)
            snprintf(t->state, sizeof t->state, "%s", val);
        else if (strcmp(line, "signal") == 0)
            snprintf(t->signal, sizeof t->signal, "%s", val);
        else if (strcmp(line, "exit") == 0 && *val) {
            t->has_exit = 1;
            t->exit_code = atoi(val);
        } else if (strcmp(line, "solver_pid") == 0)
            t->solver_pid = atol(val);
        else if (strcmp(line, "started") == 0)
            t->started = atof(val);
        else if (strcmp(line, "ended") == 0)
            t->ended = atof(val);
    }
    free(text);
    return 0;
}

/* squeue's view of the study's tasks: "JOB_TASK STATE" lines, or NULL if squeue failed */
static char *squeue_view(const char *squeue, const char *study)
{
    char name[300];
    snprintf(name, sizeof name, "dfsph-%s", study);
    char *argv[] = {(char *)squeue, "-h", "-r", "--name", name, "-o", "%i %T", NULL};
    char *out = NULL, *err = NULL;
    int status;
    if (run_capture(argv, &out, &err, &status) != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "dfsph-sweep: squeue failed (%s): cases on Slurm are judged by their files only\n",
                err ? err : "could not be started");
        free(out);
        free(err);
        return NULL;
    }
    free(err);
    return out;
}

/* the state of task in the view, or NULL */
static const char *queue_state(const char *view, const char *task, char *buf, size_t n)
{
    size_t len = strlen(task);
    for (const char *p = view; p && *p;) {
        size_t l = strcspn(p, "\n");
        if (l > len && strncmp(p, task, len) == 0 && p[len] == ' ') {
            snprintf(buf, n, "%.*s", (int)(l - len - 1), p + len + 1);
            return buf;
        }
        p += l + (p[l] == '\n');
    }
    return NULL;
}

/* sacct's state of a task when accounting works, else "" */
static void sacct_state(const char *task, char *buf, size_t n)
{
    buf[0] = '\0';
    char sacct[4096];
    if (find_program("sacct", sacct, sizeof sacct))
        return;
    char *argv[] = {sacct, "-n", "-P", "-X", "-j", (char *)task, "-o", "State", NULL};
    char *out = NULL, *err = NULL;
    int status;
    if (run_capture(argv, &out, &err, &status) == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 && out)
        snprintf(buf, n, "%.*s", (int)strcspn(out, "\n"), out);
    free(out);
    free(err);
}

/* the last attempt's part of solver.log (after its header line) */
static char *attempt_log(const char *run_dir, const char *id, int attempt)
{
    char log[4400], head[600];
    snprintf(log, sizeof log, "%s/solver.log", run_dir);
    snprintf(head, sizeof head, "=== dfsph-sweep: case %s attempt %d (", id, attempt);
    char *text = read_file_from(log, 0, 64 * 1024);
    if (!text)
        return NULL;
    char *from = text, *p = text;
    while ((p = strstr(p, head))) {
        from = p;
        p++;
    }
    char *part = xstrdup(from);
    free(text);
    return part;
}

struct ended {
    char *id, *outcome, *how, *error;
    int attempt, external;
    double wall;
};

int slurm_sync(struct db *db, struct driver *dr, int quiet)
{
    if (!has_table(db) || !slurm_has_running(db))
        return 0;
    sqlite3_stmt *st = db_query(db,
                                "SELECT c.id, c.attempts, c.run_dir, t.job_id, t.array_task FROM cases c JOIN "
                                "slurm_tasks t ON t.case_id = c.id AND t.attempt = c.attempts WHERE c.status = "
                                "'running' AND c.host LIKE 'slurm:%' ORDER BY c.seq",
                                "");
    if (!st)
        return -1;
    struct row {
        char *id, *run_dir, *job;
        int attempt, task;
    } *rows = NULL;
    int n = 0;
    while (sqlite3_step(st) == SQLITE_ROW) {
        rows = xrealloc(rows, sizeof *rows * (size_t)(n + 1));
        rows[n].id = db_col_text(st, 0);
        rows[n].attempt = sqlite3_column_int(st, 1);
        rows[n].run_dir = db_col_text(st, 2);
        rows[n].job = db_col_text(st, 3);
        rows[n].task = sqlite3_column_int(st, 4);
        n++;
    }
    sqlite3_finalize(st);
    char squeue[4096];
    const char *study_name = dr ? dr->paths.name : NULL;
    char name_buf[256] = "";
    if (!study_name) {
        st = db_query(db, "SELECT name FROM study", "");
        if (st && sqlite3_step(st) == SQLITE_ROW)
            snprintf(name_buf, sizeof name_buf, "%s", (const char *)sqlite3_column_text(st, 0));
        sqlite3_finalize(st);
        study_name = name_buf;
    }
    /* squeue first, the files next: a task that is gone from the queue wrote its files before */
    char *view = find_program("squeue", squeue, sizeof squeue) == 0 ? squeue_view(squeue, study_name) : NULL;
    struct ended *ends = NULL;
    int n_end = 0, rc = 0;
    if (db_begin(db)) {
        rc = -1;
        goto out;
    }
    for (int i = 0; i < n && rc >= 0; i++) {
        struct row *r = &rows[i];
        char task[96], qbuf[64];
        snprintf(task, sizeof task, "%s_%d", r->job, r->task);
        struct task_status ts;
        int has_ts = task_status_read(r->run_dir, &ts) == 0 && strcmp(ts.job, task) == 0 &&
                     ts.attempt == r->attempt && strcmp(ts.case_id, r->id) == 0;
        const char *q = view ? queue_state(view, task, qbuf, sizeof qbuf) : NULL;
        struct run_status rs;
        int has_rs = run_status_read(r->run_dir, &rs) == 0 && has_ts && ts.solver_pid && rs.pid == ts.solver_pid;
        const char *outcome = NULL;
        char how[600] = "", *error = NULL;
        int external = 0, has_code = 0, code = 0;
        double wall = 0;
        if (has_ts && strcmp(ts.state, "ended") == 0) {
            has_code = ts.has_exit;
            code = ts.exit_code;
            wall = ts.ended > ts.started ? ts.ended - ts.started : 0;
            snprintf(how, sizeof how, "slurm task %s on %s: exit %d%s%s", task, ts.host, code,
                     ts.signal[0] ? ", signal " : "", ts.signal);
            char final[4400];
            snprintf(final, sizeof final, "%s/final.h5", r->run_dir);
            int stopping = dr && sweep_stop_requests() > 0;
            if (code == 0 && path_exists(final)) {
                outcome = "done";
            } else if (code == 0) {
                outcome = "failed";
                error = xstrdup("dfsph-sweep: the solver exited 0 but wrote no final.h5");
            } else if (code == 75 || code == 128 + 15 || code == 128 + 9 || code == 128 + 2 || code == 128 + 1) {
                outcome = "interrupted";
                /* the wall budget (no signal): resubmitted now; a signal from outside: the next run */
                external = ts.signal[0] && !stopping;
                if (code != 75)
                    error = xstrdup(how);
            } else {
                outcome = "failed";
                char *part = attempt_log(r->run_dir, r->id, r->attempt);
                error = part ? solver_error_text(part) : xstrdup("(no solver output)");
                free(part);
            }
        } else if (q || !view) {
            /* still queued or running (or squeue could not tell): progress */
            if (db_exec(db, "UPDATE slurm_tasks SET state = ? WHERE case_id = ? AND attempt = ?", "tti",
                        q ? q : "UNKNOWN", r->id, (long long)r->attempt))
                rc = -1;
            if (rc >= 0 && has_rs &&
                (db_exec(db, "UPDATE cases SET pid = ?, sim_time = ?, end_time = ? WHERE id = ? AND attempts = ?",
                         "iddti", (long long)rs.pid, rs.time, rs.end_time, r->id, (long long)r->attempt) ||
                 db_exec(db, "UPDATE attempts SET pid = ? WHERE case_id = ? AND n = ?", "iti", (long long)rs.pid,
                         r->id, (long long)r->attempt)))
                rc = -1;
            continue;
        } else {
            char acct[64];
            sacct_state(task, acct, sizeof acct);
            outcome = "lost";
            snprintf(how, sizeof how, "slurm task %s left the queue without an end record%s%s%s", task,
                     acct[0] ? " (sacct: " : "", acct, acct[0] ? ")" : "");
            error = xstrdup(how);
            external = !(dr && sweep_stop_requests() > 0);
            wall = has_ts && ts.ended > ts.started ? ts.ended - ts.started : 0;
        }
        int changed = record_end_tx(db, r->id, r->attempt, outcome, has_code, code, error, wall, has_rs,
                                    has_rs ? rs.time : 0.0, has_rs && rs.end_time > 0, has_rs ? rs.end_time : 0.0);
        if (changed > 0 && has_ts && ts.host[0])
            db_exec(db, "UPDATE attempts SET host = ? WHERE case_id = ? AND n = ?", "tti", ts.host, r->id,
                    (long long)r->attempt);
        if (changed < 0 ||
            db_exec(db, "UPDATE slurm_tasks SET state = ? WHERE case_id = ? AND attempt = ?", "tti",
                    strcmp(outcome, "lost") == 0 ? "GONE" : "ENDED", r->id, (long long)r->attempt)) {
            rc = -1;
            free(error);
            break;
        }
        if (changed > 0) {
            ends = xrealloc(ends, sizeof *ends * (size_t)(n_end + 1));
            ends[n_end++] = (struct ended){xstrdup(r->id), xstrdup(strcmp(outcome, "lost") ? outcome : "interrupted"),
                                           xstrdup(how), error, r->attempt, external, wall};
        } else {
            free(error);
        }
    }
    if (rc >= 0 && db_commit(db))
        rc = -1;
    if (rc < 0)
        db_rollback(db);
    else
        rc = n_end;
    for (int i = 0; i < n_end; i++) {
        if (rc >= 0 && dr)
            report_outcome(dr, ends[i].id, ends[i].attempt, ends[i].outcome, ends[i].how, ends[i].wall,
                           ends[i].error, ends[i].external);
        else if (rc >= 0 && !quiet)
            printf("%-11s %-12s attempt %d  %s%s%s\n", ends[i].outcome, ends[i].id, ends[i].attempt, ends[i].how,
                   ends[i].error && strcmp(ends[i].error, ends[i].how) ? "  " : "",
                   ends[i].error && strcmp(ends[i].error, ends[i].how) ? ends[i].error : "");
        free(ends[i].id);
        free(ends[i].outcome);
        free(ends[i].how);
        free(ends[i].error);
    }
    free(ends);
out:
    free(view);
    for (int i = 0; i < n; i++) {
        free(rows[i].id);
        free(rows[i].run_dir);
        free(rows[i].job);
    }
    free(rows);
    return rc;
}

/* ------------------------------------------------------------ the launcher */

static int slurm_capacity(struct driver *dr)
{
    (void)dr;
    return 1 << 20; /* every claimable case: the array throttles (--array-max) */
}

static int slurm_active(struct driver *dr)
{
    sqlite3_stmt *st = db_query(dr->db,
                                "SELECT count(*) FROM cases WHERE status = 'running' AND host LIKE 'slurm:%' AND "
                                "driver_pid = ? AND driver_start = ?",
                                "ii", (long long)dr->me.pid, (long long)dr->me.start);
    if (!st)
        return 0;
    int k = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int(st, 0) : 0;
    sqlite3_finalize(st);
    return k;
}

static int slurm_poll(struct driver *dr)
{
    struct slurm *S = S_(dr);
    if (!S->last_poll && ensure_table(dr->db)) {
        db_error(dr);
        return 0;
    }
    double now = mono_now();
    if (S->last_poll && now - S->last_poll < 1.0)
        return 0;
    S->last_poll = now;
    int k = slurm_sync(dr->db, dr, 0);
    if (k < 0) {
        db_error(dr);
        return 0;
    }
    return k;
}

static void slurm_submit_first(struct driver *dr, struct claim *c, int n)
{
    if (ensure_table(dr->db)) {
        db_error(dr);
        for (int i = 0; i < n; i++)
            close(c[i].lock_fd);
        return;
    }
    slurm_submit(dr, c, n);
}

static int slurm_cancel(struct driver *dr, int n)
{
    char ts[16];
    stamp(ts, sizeof ts);
    if (n >= 2) {
        printf("[%s] %-11s second stop request: not waiting for the tasks; `dfsph-sweep sync` records them\n", ts,
               "signal");
        fflush(stdout);
        return 1;
    }
    struct slurm *S = S_(dr);
    sqlite3_stmt *st = db_query(dr->db,
                                "SELECT substr(host, 7) FROM cases WHERE status = 'running' AND host LIKE 'slurm:%' "
                                "AND driver_pid = ? AND driver_start = ?",
                                "ii", (long long)dr->me.pid, (long long)dr->me.start);
    if (!st)
        return 1;
    char **argv = xrealloc(NULL, sizeof *argv * 2);
    int k = 0;
    argv[k++] = S->scancel;
    while (sqlite3_step(st) == SQLITE_ROW) {
        argv = xrealloc(argv, sizeof *argv * (size_t)(k + 2));
        argv[k++] = db_col_text(st, 0);
    }
    sqlite3_finalize(st);
    argv[k] = NULL;
    if (k > 1) {
        char *out = NULL, *err = NULL;
        int status;
        run_capture(argv, &out, &err, &status);
        printf("[%s] %-11s scancel of %d task%s (their solvers get SIGTERM and checkpoint; a second signal stops "
               "waiting)%s%s\n",
               ts, "signal", k - 1, k == 2 ? "" : "s", err && *err ? ": " : "", err ? err : "");
        fflush(stdout);
        free(out);
        free(err);
    }
    for (int i = 1; i < k; i++)
        free(argv[i]);
    free(argv);
    return 0;
}

const struct launcher launcher_slurm = {
    .name = "slurm",
    .check = slurm_check,
    .capacity = slurm_capacity,
    .submit = slurm_submit_first,
    .poll = slurm_poll,
    .active = slurm_active,
    .cancel = slurm_cancel,
    .poll_interval = 0.5,
};

/* ------------------------------------------------------------ dfsph-sweep sync */

int sweep_sync(const struct sweep_opts *o, const char *arg)
{
    struct sweep_paths p;
    struct db *d;
    int open_rc = sweep_open_db(o, arg, &p, &d);
    if (open_rc)
        return open_rc;
    int k = slurm_sync(d, NULL, 0);
    if (k < 0) {
        fprintf(stderr, "dfsph-sweep: %s\n", d->err);
        db_close(d);
        return SWEEP_EXIT_RUNTIME;
    }
    int left = has_table(d) ? slurm_has_running(d) : 0;
    int n_left = 0;
    if (left) {
        sqlite3_stmt *st =
            db_query(d, "SELECT count(*) FROM cases WHERE status = 'running' AND host LIKE 'slurm:%'", "");
        if (st && sqlite3_step(st) == SQLITE_ROW)
            n_left = sqlite3_column_int(st, 0);
        sqlite3_finalize(st);
    }
    printf("dfsph-sweep: sync %s: %d case%s recorded as ended; %d still on Slurm\n", p.name, k, k == 1 ? "" : "s",
           n_left);
    db_close(d);
    return SWEEP_EXIT_OK;
}
