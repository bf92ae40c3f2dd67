/*
 * sweep_status.c -- `dfsph-sweep status`: one line per case (status, attempts,
 * progress = simulated / end time, elapsed wall time, ETA, and for a failure its
 * exit status and the solver's message), then the overall progress.
 *
 * Progress of a running case comes from its run's DIR/status file (rewritten by
 * the solver every ~2 s) when that file is the running attempt's (same pid);
 * otherwise from the database (sim_time, updated by the driver every ~10 s and at
 * the end of each attempt; for a case on Slurm, from `sync`, run first). The ETA assumes the rate so far: elapsed * (end -
 * time) / time. Reads only; safe while drivers run.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "launch.h"

int sweep_open_db(const struct sweep_opts *o, const char *arg, struct sweep_paths *p, struct db **d)
{
    if (sweep_paths(o, arg, 0, p))
        return SWEEP_EXIT_INPUT;
    if (!path_exists(p->db)) {
        fprintf(stderr, "dfsph-sweep: %s: no such database; create it with `dfsph-sweep init %s [PRESET]`\n", p->db,
                arg);
        return SWEEP_EXIT_INPUT;
    }
    if (db_open(p->db, 0, d)) {
        fprintf(stderr, "dfsph-sweep: %s\n", (*d)->err);
        db_close(*d);
        return SWEEP_EXIT_RUNTIME;
    }
    return 0;
}

int sweep_status(const struct sweep_opts *o, const char *arg)
{
    struct sweep_paths p;
    struct db *d;
    int open_rc = sweep_open_db(o, arg, &p, &d);
    if (open_rc)
        return open_rc;
    /* cases on Slurm: their tasks' files and squeue's view first (launch_slurm.c) */
    if (slurm_has_running(d) && slurm_sync(d, NULL, 1) < 0)
        fprintf(stderr, "dfsph-sweep: %s (the Slurm tasks were not synchronised)\n", d->err);
    sqlite3_stmt *st = db_query(d, "SELECT name, preset, study_file, base_scene FROM study", "");
    if (st && sqlite3_step(st) == SQLITE_ROW)
        printf("study %s (preset %s; %s; scene %s): %s\n", sqlite3_column_text(st, 0),
               sqlite3_column_text(st, 1)[0] ? (const char *)sqlite3_column_text(st, 1) : "(none)",
               sqlite3_column_text(st, 2), sqlite3_column_text(st, 3), p.db);
    sqlite3_finalize(st);

    st = db_query(d,
                  "SELECT id, status, attempts, wall_s, sim_time, end_time, exit_code, error, pid, host, "
                  "driver_pid, driver_start, boot_id, run_dir, started_at, in_study FROM cases "
                  "ORDER BY in_study DESC, seq",
                  "");
    if (!st) {
        fprintf(stderr, "dfsph-sweep: %s\n", d->err);
        db_close(d);
        return SWEEP_EXIT_RUNTIME;
    }
    struct proc_ident me;
    proc_self(&me);
    printf("%-12s %-11s %4s  %-24s %-9s %-9s %s\n", "id", "status", "att", "progress (simulated s)", "elapsed",
           "ETA", "note");
    int n = 0, n_done = 0, n_running = 0, n_failed = 0, n_interrupted = 0, n_pending = 0;
    double sum_sim = 0, sum_end = 0, sum_wall = 0, sum_wall_progress = 0, sum_sim_progress = 0;
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        const char *id = (const char *)sqlite3_column_text(st, 0);
        const char *status = (const char *)sqlite3_column_text(st, 1);
        int attempts = sqlite3_column_int(st, 2);
        double wall = sqlite3_column_double(st, 3);
        int has_sim = !db_col_is_null(st, 4);
        double sim = sqlite3_column_double(st, 4);
        int has_end = !db_col_is_null(st, 5);
        double end = sqlite3_column_double(st, 5);
        int has_code = !db_col_is_null(st, 6);
        int code = sqlite3_column_int(st, 6);
        const char *error = (const char *)sqlite3_column_text(st, 7);
        long pid = (long)sqlite3_column_int64(st, 8);
        const char *host = (const char *)sqlite3_column_text(st, 9);
        long dpid = (long)sqlite3_column_int64(st, 10);
        long long dstart = db_col_is_null(st, 11) ? -1 : sqlite3_column_int64(st, 11);
        const char *boot = (const char *)sqlite3_column_text(st, 12);
        const char *run_dir = (const char *)sqlite3_column_text(st, 13);
        const char *started = (const char *)sqlite3_column_text(st, 14);
        int in_study = sqlite3_column_int(st, 15);
        int running = strcmp(status, "running") == 0;

        char note[1400] = "";
        double elapsed = wall;
        if (running) {
            /* the running attempt: its wall time so far, and its progress from its status file */
            struct run_status rs;
            int has_rs = run_status_read(run_dir, &rs) == 0 && pid && rs.pid == pid;
            if (has_rs) {
                sim = rs.time;
                has_sim = 1;
                if (rs.end_time > 0) {
                    end = rs.end_time;
                    has_end = 1;
                }
            }
            enum run_owner w = run_owner(&me, host, boot, dpid, dstart, run_dir);
            double this_attempt = w == OWNER_DRIVER_ALIVE ? seconds_since_iso(started) : has_rs ? rs.wall : 0.0;
            if (this_attempt > 0)
                elapsed += this_attempt;
            if (host && strncmp(host, "slurm:", 6) == 0)
                snprintf(note, sizeof note, "slurm task %s%s%s%s", host + 6, has_rs ? " (solver on " : "",
                         has_rs ? rs.host : "", has_rs ? ")" : "");
            else if (w == OWNER_DRIVER_ALIVE)
                snprintf(note, sizeof note, "pid %ld (driver %ld on %s)", pid, dpid, host ? host : "?");
            else
                snprintf(note, sizeof note, "%s: resumed by the next run", run_owner_name(w));
        } else if (strcmp(status, "failed") == 0) {
            if (has_code)
                snprintf(note, sizeof note, "exit %d: %s", code, error ? error : "");
            else
                snprintf(note, sizeof note, "%s", error ? error : "");
        } else if (strcmp(status, "interrupted") == 0) {
            snprintf(note, sizeof note, "resumable%s%s", error ? ": " : "", error ? error : "");
        }
        if (!in_study)
            snprintf(note + strlen(note), sizeof note - strlen(note), "%s(no longer in the study: not run)",
                     note[0] ? " " : "");

        char prog[64], el[32], eta[32] = "-";
        char s1[32] = "-", s2[32] = "-";
        if (has_sim)
            snprintf(s1, sizeof s1, "%.4g", sim);
        if (has_end)
            snprintf(s2, sizeof s2, "%.4g", end);
        if (has_sim && has_end && end > 0)
            snprintf(prog, sizeof prog, "%s / %s  %5.1f%%", s1, s2, 100.0 * sim / end);
        else
            snprintf(prog, sizeof prog, "%s / %s", s1, s2);
        fmt_duration(elapsed > 0 || attempts > 0 ? elapsed : -1, el, sizeof el);
        if (running && has_sim && sim > 0 && has_end)
            fmt_duration(elapsed * (end - sim) / sim, eta, sizeof eta);
        printf("%-12s %-11s %4d  %-24s %-9s %-9s %s\n", id, status, attempts, prog, el, eta, note);

        if (!in_study)
            continue;
        n++;
        n_done += strcmp(status, "done") == 0;
        n_running += running;
        n_failed += strcmp(status, "failed") == 0;
        n_interrupted += strcmp(status, "interrupted") == 0;
        n_pending += strcmp(status, "pending") == 0;
        if (has_end && strcmp(status, "failed") != 0) {
            sum_end += end;
            double s = strcmp(status, "done") == 0 ? end : has_sim ? sim : 0.0;
            sum_sim += s;
            if (s > 0) {
                sum_sim_progress += s;
                sum_wall_progress += elapsed;
            }
        }
        sum_wall += elapsed;
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) {
        fprintf(stderr, "dfsph-sweep: %s: %s\n", p.db, sqlite3_errmsg(d->h));
        db_close(d);
        return SWEEP_EXIT_RUNTIME;
    }
    char total[32], eta[32] = "-";
    fmt_duration(sum_wall, total, sizeof total);
    if (sum_sim_progress > 0 && n_running > 0)
        fmt_duration((sum_end - sum_sim) * sum_wall_progress / sum_sim_progress / n_running, eta, sizeof eta);
    printf("overall: %d cases: %d done, %d running, %d failed, %d interrupted, %d pending; simulated %.4g of %.4g s "
           "(%.1f%%, failed cases left out); wall time so far %s; ETA %s%s\n",
           n, n_done, n_running, n_failed, n_interrupted, n_pending, sum_sim, sum_end,
           sum_end > 0 ? 100.0 * sum_sim / sum_end : 0.0, total, eta,
           n_running > 0 ? " (at the rate so far, as many runs at a time as now)" : "");
    db_close(d);
    return SWEEP_EXIT_OK;
}
