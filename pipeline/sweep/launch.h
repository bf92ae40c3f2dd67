/*
 * launch.h -- how `dfsph-sweep run` starts the runs of the cases it claims: the
 * launcher interface, and the driver state the launchers share with the loop of
 * sweep_run.c.
 *
 *   local  (launch_local.c)  fork/exec of dfsph-solve on this machine, N at a time;
 *                            outcomes from waitpid (the default)
 *   slurm  (launch_slurm.c)  the claimed cases submitted as one Slurm job array
 *                            (sbatch), one task per case; outcomes from the tasks'
 *                            files in their run directories (RUN_DIR/status of the
 *                            solver, RUN_DIR/task.status of the task) and Slurm's
 *                            view (squeue; sacct when accounting is on). The tasks
 *                            never open the database: only the submitting host does.
 *
 * The loop (sweep_run.c) claims cases while the launcher has capacity, hands them
 * to submit(), calls poll() to record the ended ones, and cancel() on a signal.
 * Every outcome goes through record_end() (one transaction, a compare-and-set on
 * the case still running in the same attempt).
 */
#ifndef DFSPH_LAUNCH_H
#define DFSPH_LAUNCH_H

#include "db.h"
#include "sweep.h"
#include "sweep_util.h"

struct claim {
    char *id, *run_dir, *config;
    int attempt;
    int lock_fd;
};

struct driver;

struct launcher {
    const char *name;
    /* before anything is written: 0, or -1 with a message printed (exit 2) */
    int (*check)(struct driver *dr);
    /* how many more cases to claim now */
    int (*capacity)(struct driver *dr);
    /* start the n claimed cases (their run directories locked; the launcher closes
     * the lock descriptors). Failures are recorded, never returned. */
    void (*submit)(struct driver *dr, struct claim *c, int n);
    /* record the runs that ended since the last call: how many */
    int (*poll)(struct driver *dr);
    /* runs this driver started that have not ended */
    int (*active)(struct driver *dr);
    /* the driver got a stop request: n = 1 the first, 2 and more the next ones.
     * 1: stop waiting for the runs now (they are left to the next run or sync). */
    int (*cancel)(struct driver *dr, int n);
    /* seconds between polls while nothing happens */
    double poll_interval;
};

extern const struct launcher launcher_local;
extern const struct launcher launcher_slurm;

struct driver {
    const struct sweep_opts *o;
    const struct launcher *L;
    void *impl; /* the launcher's own state */
    struct sweep_paths paths;
    struct db *db;
    struct proc_ident me;
    int jobs, threads;
    char **leave; /* cases this driver does not claim again (interrupted from outside) */
    int n_leave;
    char **waiting; /* cases whose solver (of a gone driver) we wait for; reported once */
    int n_waiting;
    char **warned;  /* cases whose run directory could not be locked; reported once */
    int n_warned;
    int forwarded;  /* stop requests forwarded to the runs */
    int claim_idle; /* the last claim found nothing: wait for a change (or 5 s) before the next */
    double last_claim;
    int db_failed, launch_failed;
    int n_started, n_done, n_failed, n_interrupted, n_recovered;
    double last_recover;
    char *widen_id; /* local: the case stopped to resume with the idle threads (NULL: none) */
    char stem_dir[4200]; /* "": the study has no stem box; else RESULTS/<study>.stems */
    char stem_box[128];  /* "x0,x1,y0,y1" (table study_stem): both passed to every run */
};

/* sweep_run.c: shared by the launchers */
int sweep_stop_requests(void); /* SIGTERM/SIGINT/SIGHUP received so far */
int in_list(char **l, int n, const char *s);
void list_add(char ***l, int *n, const char *s);
void stamp(char *buf, size_t n); /* hh:mm:ss, local time */
void db_error(struct driver *dr);
void sleep_s(double s);
/* The reason of a failure: the solver's message lines in text (an attempt's part of solver.log). */
char *solver_error_text(const char *text);
/* Record the end of an attempt. record_end: one transaction; record_end_tx: inside
 * the caller's. 1 recorded, 0 the case was no longer running in that attempt, -1 error. */
int record_end(struct db *db, const char *id, int attempt, const char *outcome, int has_code, int code,
               const char *error, double wall, int has_sim, double sim, int has_end, double end_time);
int record_end_tx(struct db *db, const char *id, int attempt, const char *outcome, int has_code, int code,
                  const char *error, double wall, int has_sim, double sim, int has_end, double end_time);
/* count an outcome in the driver's tally and print its line */
void report_outcome(struct driver *dr, const char *id, int attempt, const char *outcome, const char *how, double wall,
                    const char *error, int external);
/* launch_local.c: 1 if this driver's local launcher runs case id now; freeing its state */
int local_runs(struct driver *dr, const char *id);
void local_free(struct driver *dr);

/* launch_slurm.c: Slurm's view and the tasks' files into the database, one
 * transaction (dfsph-sweep sync; status and the slurm launcher's poll call it).
 * dr: the driver polling (its tally and leave list), or NULL. quiet: no lines for
 * the outcomes. The number of cases recorded as ended, or -1 (db->err). */
int slurm_sync(struct db *db, struct driver *dr, int quiet);
/* 1 if the database has cases submitted to Slurm and still running */
int slurm_has_running(struct db *db);

/* The paths of STUDY arg and its database, opened: 0, or the exit status after a
 * message (no database yet: SWEEP_EXIT_INPUT; cannot open it: SWEEP_EXIT_RUNTIME).
 * For status and sync, which need an existing one (sweep_status.c). */
int sweep_open_db(const struct sweep_opts *o, const char *arg, struct sweep_paths *p, struct db **d);

#endif
