/*
 * sweep.h -- dfsph-sweep, the batch driver: a study's case matrix as a
 * restartable batch in SQLite.
 *
 *   plan    (sweep_init.c)    the case matrix of a study file, printed; writes nothing
 *   init    (sweep_init.c)    study file -> RESULTS/<study>.db, every case resolved
 *                             with dfsph-solve --print-config
 *   run     (sweep_run.c)     claim cases, run dfsph-solve on each, record outcomes
 *   status  (sweep_status.c)  one line per case and the overall progress
 *   sync    (launch_slurm.c)  the Slurm tasks' status files and Slurm's view into the database
 *   import  (sweep_import.c)  the done runs of another study with the same resolved
 *                             configuration, adopted by cases never started (no run)
 *
 * The states of a case (docs/architecture.md, "States of a case"):
 *   pending --claim--> running --exit 0--> done
 *                              --exit 75, SIGTERM/SIGKILL/SIGINT/SIGHUP--> interrupted --claim--> running
 *                              --exit 1/2/3, a crash--> failed (--retries R: claimable again while
 *                                                       failures <= R, never for exit 2)
 *                              --its driver gone and the run directory unlocked--> interrupted
 *   import: pending (never started) --a done run of the same configuration copied--> done
 *   init: pending, or failed (exit_code 2) when the solver refuses the case's configuration.
 *   --launcher slurm (launch_slurm.c): a claimed case is submitted as a task (host 'slurm:JOB_TASK');
 *   sync records its end from RUN_DIR/task.status (the same outcomes), or interrupted when the task
 *   left squeue without writing one.
 */
#ifndef DFSPH_SWEEP_H
#define DFSPH_SWEEP_H

/* exit statuses of dfsph-sweep */
#define SWEEP_EXIT_OK 0          /* done (run: every case of the study is done, or running in another driver) */
#define SWEEP_EXIT_RUNTIME 1     /* runtime failure: database, fork, file system */
#define SWEEP_EXIT_INPUT 2       /* bad input: command line, study file, preset, refused init; nothing written */
#define SWEEP_EXIT_UNFINISHED 4  /* run: some cases failed or are left unfinished (see status) */
#define SWEEP_EXIT_INTERRUPTED 75 /* run: stopped by SIGTERM/SIGINT; the runs checkpointed; run again to resume */

struct sweep_opts {
    const char *results; /* where databases and run directories go; default "results" */
    const char *solver;  /* dfsph-solve to run; default: next to dfsph-sweep */
    int force;           /* init: accept changed cases */
    int jobs;            /* run: runs at once; 0: cores / threads */
    int threads;         /* run: OpenMP threads per run; 0: default */
    int retries;         /* run: rerun a run-time failure up to this many times */
    double claim_delay;  /* run: seconds to hold each claim transaction (tests; DFSPH_SWEEP_CLAIM_DELAY) */
    int no_widen;        /* run, local: never restart a run with more threads (launch_local.c, widening) */
    double widen_min_s;  /* run, local: widen only a run with at least this many seconds left (default 60;
                          * tests: DFSPH_SWEEP_WIDEN_MIN, 0: any run, without an estimate) */
    double widen_step_s; /* and whose steps take at least this long (default 0.02; DFSPH_SWEEP_WIDEN_STEP) */
    const char *launcher;   /* run: "local" (default) or "slurm" (launch.h) */
    const char *partition;  /* slurm: sbatch --partition; NULL: the cluster's default */
    const char *time_limit; /* slurm: sbatch --time (Slurm's formats); NULL: none */
    double time_limit_s;    /* time_limit in seconds (0: none) */
    int array_max;          /* slurm: at most this many tasks at once (--array=...%N); 0: no limit */
    int no_wait;            /* run: submit and return (slurm) */
};

/* Where a study's things are: its file (init, plan), database and run directories. */
struct sweep_paths {
    char study_file[4096]; /* "" when given a database */
    char name[256];
    char db[4096];
    char runs[4096]; /* RESULTS/<name>: run directories RESULTS/<name>/<id> */
};
/* STUDY: a name (configs/studies/NAME.cfg), a study file (*.cfg or a path), or (need_file = 0) a
 * database RESULTS/NAME.db. 0, or -1 with a message printed. */
int sweep_paths(const struct sweep_opts *o, const char *arg, int need_file, struct sweep_paths *p);

int sweep_plan(const struct sweep_opts *o, const char *study, const char *preset);
int sweep_init(const struct sweep_opts *o, const char *study, const char *preset);
int sweep_run(const struct sweep_opts *o, const char *study);
int sweep_status(const struct sweep_opts *o, const char *study);
int sweep_sync(const struct sweep_opts *o, const char *study); /* launch_slurm.c */
int sweep_import(const struct sweep_opts *o, const char *study, const char *from); /* sweep_import.c */
/* Slurm's time formats (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS) in seconds; -1 if not one */
double slurm_time_seconds(const char *s);

#endif
