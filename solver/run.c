/* run.c -- the run driver of dfsph-solve; see run.h. */
#include <dirent.h>
#include <errno.h>
#include <hdf5.h>
#include <signal.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "checkpoint.h"
#include "integrator.h"
#include "config.h"
#include "io.h"
#include "monitor.h"
#include "params.h"
#include "run.h"
#include "sim.h"
#include "stem.h"
#include "timestep.h"

/* Files a run writes into its directory (what --force may remove). */
static int is_run_file(const char *name)
{
    static const char *const exact[] = {"final.h5", "snapshots.xmf", "config.resolved.cfg", "blowup.txt",
                                        "monitors.h5", "run.log", "status", "timing.txt", "stem"};
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
        if (strcmp(name, exact[i]) == 0)
            return 1;
    return strncmp(name, "snap_", 5) == 0 || strncmp(name, "checkpoint_", 11) == 0 || strstr(name, ".tmp") != NULL;
}

/* 1 if dir exists and holds anything, 0 if empty or absent, -1 if not a directory. */
static int dir_state(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0)
        return 0;
    if (!S_ISDIR(st.st_mode))
        return -1;
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int any = 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            any = 1;
    closedir(d);
    return any;
}

static int clear_run_files(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    char path[4400];
    for (struct dirent *e; (e = readdir(d));)
        if (is_run_file(e->d_name)) {
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
    closedir(d);
    return 0;
}

static int cmp_names(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* "a, b, c": the scenes of configs/ (their names, without .cfg; the studies of
 * configs/studies/ and any study put in configs/ left out), sorted; "" if none. */
static void list_scenes(char *buf, size_t n)
{
    buf[0] = '\0';
    DIR *d = opendir("configs");
    if (!d)
        return;
    char *names[256], path[4400];
    int k = 0;
    struct stat st;
    for (struct dirent *e; (e = readdir(d)) && k < 256;) {
        size_t len = strlen(e->d_name);
        if (len <= 4 || strcmp(e->d_name + len - 4, ".cfg") != 0)
            continue;
        snprintf(path, sizeof path, "configs/%s", e->d_name);
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode) || cfg_file_is_study(path))
            continue;
        names[k] = strndup(e->d_name, len - 4);
        if (names[k])
            k++;
    }
    closedir(d);
    qsort(names, (size_t)k, sizeof names[0], cmp_names);
    size_t len = 0;
    for (int i = 0; i < k; i++) {
        if (len < n)
            len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "", names[i]);
        free(names[i]);
    }
}

/* Resolve SCENE: a path (it exists, or it has a '/' or ends in .cfg), or a name
 * looked up as configs/NAME.cfg, or, to be refused with a message that says so
 * (config.c), as the study configs/studies/NAME.cfg. A name found nowhere: -1, with
 * a message in msg that lists the scenes there are. */
static int scene_path(const char *scene, char *buf, size_t n, char *msg, size_t mn)
{
    struct stat st;
    size_t len = strlen(scene);
    if (stat(scene, &st) == 0 || strchr(scene, '/') || (len > 4 && strcmp(scene + len - 4, ".cfg") == 0)) {
        snprintf(buf, n, "%s", scene);
        return 0;
    }
    snprintf(buf, n, "configs/%s.cfg", scene);
    if (stat(buf, &st) == 0)
        return 0;
    snprintf(buf, n, "configs/studies/%s.cfg", scene);
    if (stat(buf, &st) == 0)
        return 0;
    char names[2048];
    list_scenes(names, sizeof names);
    if (names[0])
        snprintf(msg, mn, "no scene '%s': neither a file nor configs/%s.cfg; the scenes in configs/: %s", scene, scene,
                 names);
    else
        snprintf(msg, mn, "no scene '%s': neither a file nor configs/%s.cfg, and no scenes in configs/ here (run from "
                 "the project root, or give the scene file's path)", scene, scene);
    return -1;
}

static void fmt_hms(double s, char *buf, size_t n)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, n, "--:--:--");
        return;
    }
    long t = (long)(s + 0.5);
    snprintf(buf, n, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
}

struct progress {
    int tty;
    double t_start_wall, last_print, t_sim0;
    int64_t step0;
};

static void progress_print(struct progress *pr, const struct sim *s, int force)
{
    double now = wall_time();
    if (!force && now - pr->last_print < (pr->tty ? 0.5 : 10.0))
        return;
    pr->last_print = now;
    double el = now - pr->t_start_wall;
    double sps = el > 0 ? (double)(s->step - pr->step0) / el : 0.0;
    double rate = el > 0 ? (s->t - pr->t_sim0) / el : 0.0;
    double eta = rate > 0 ? (s->par.t_end - s->t) / rate : INFINITY;
    char e1[32], e2[32];
    fmt_hms(el, e1, sizeof e1);
    fmt_hms(eta, e2, sizeof e2);
    fprintf(stderr, "%st = %.5f / %.5g s  step %lld  dt %.3g s (%s)  %.0f steps/s  %d fluid  elapsed %s  ETA %s%s",
            pr->tty ? "\r" : "", s->t, s->par.t_end, (long long)s->step, s->dt, dt_limit_name[s->dt_limit], sps,
            s->pt.n_fluid, e1, e2, pr->tty ? "   " : "\n");
    fflush(stderr);
}

/* DIR/timing.txt: what the run cost, one "key value" per line (bench/run.sh and
 * dfsph-post read it). Written atomically like every other file; a failure is a
 * warning, not an error: the costs are not results, and the run's files are
 * complete without them. */
static void write_timing(const char *dir, const struct sim *s, double wall)
{
    char path[4400], buf[2048];
    snprintf(path, sizeof path, "%s/timing.txt", dir);
    static const char *const names[TIMER_COUNT] = {"neighbour", "boundary", "gradients", "rates",
                                                   "viscous",   "integrate", "io"};
    int len = snprintf(buf, sizeof buf,
                       "fluid %d\nghosts %d\nsteps %lld\nevaluations %lld\nviscous_applications %lld\n"
                       "list_builds %lld\nthreads %d\nsim_time %.9g\nwall %.6f\nwall_clamps %lld\n"
                       "pair_fills %lld\npair_rows_refreshed %lld\nghost_partial_updates %lld\n"
                       "ghost_rows_refreshed %lld\n",
                       s->pt.n_fluid, s->pt.n_ghost, (long long)s->step, (long long)s->n_evals,
                       (long long)s->n_visc_evals, (long long)s->n_list_builds, omp_get_max_threads(), s->t, wall,
                       (long long)s->n_wall_clamps, (long long)s->n_pair_fills, (long long)s->n_pair_rows,
                       (long long)s->n_ghost_partial, (long long)s->n_ghost_rows);
    if (s->par.refine && len > 0 && len < (int)sizeof buf) { /* splits: since this invocation started */
        int n_fine = 0; /* level 1 by its mass, as sim.h's levels derive it */
        for (int i = s->pt.n_ghost; i < s->pt.n; i++)
            n_fine += s->pt.m[i] < s->lv.m_split;
        len += snprintf(buf + len, sizeof buf - (size_t)len,
                        "splits %lld\nmerged %lld\nmerged_into %lld\nfluid_fine %d\n", (long long)s->n_split,
                        (long long)s->n_merged, (long long)s->n_merge_groups, n_fine);
    }
    for (int i = 0; i < TIMER_COUNT && len > 0 && len < (int)sizeof buf; i++)
        len += snprintf(buf + len, sizeof buf - (size_t)len, "time_%s %.6f\n", names[i], s->timer[i]);
    if (len <= 0 || len >= (int)sizeof buf || file_write_atomic(path, buf, (size_t)len) != 0)
        fprintf(stderr, "dfsph-solve: warning: cannot write %s: %s (the run's results are complete)\n", path,
                strerror(errno));
}

/* SIGTERM / SIGINT: finish the step, checkpoint, exit 75. A signal handler can
 * only talk through a global; this flag is the solver's only such state. */
static volatile sig_atomic_t stop_signal = 0;
static void on_signal(int sig) { stop_signal = sig; }

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
}

/* Has the run in dir finished up to t_end (final.h5 there, for the same physics)?
 * A final.h5 that fails its seal (damaged, truncated, or unsealed: written by an
 * older dfsph) does not mark the run finished: the run resumes from its checkpoints
 * and writes it again. */
static int finished_run(const char *dir, double t_end, const char *physics)
{
    char path[4400], msg[600];
    snprintf(path, sizeof path, "%s/final.h5", dir);
    if (access(path, F_OK) != 0)
        return 0;
    hid_t f = io_open_sealed(path, msg, sizeof msg);
    if (f < 0) {
        fprintf(stderr, "dfsph-solve: warning: %s: %s: not taken as a finished run\n", path, msg);
        return 0;
    }
    double t = -1;
    char *phys = io_get_attr_string(f, "config_physics");
    io_get_attr_double(f, "time", &t);
    double settled = -1;
    io_get_attr_double(f, "settled_at", &settled);
    int done = phys && strcmp(phys, physics) == 0 && (t >= t_end || settled >= 0);
    H5Fclose(f);
    free(phys);
    return done;
}

struct run {
    const struct run_opts *o;
    const struct params *par; /* the scene's parameters, as loaded */
    const char *scene_file;   /* the scene's path, for messages */
    int settled; /* the run ended early: the flow had settled (monitors.stop_when_settled) */
    int resumed; /* the state came from a checkpoint */
    double last_status_wall;
    int status_warned; /* a write of DIR/status failed, and the warning was given */
    struct sim *s;     /* NULL until the set-up (write_status tells the state by it) */
    int sim_up, mon_up; /* s and mon hold allocations (run_main's `done` frees them) */
    struct monitor mon;
    struct run_outputs out;
    struct progress pr;
    char *config, *physics;
    double ckpt_wall_interval, last_ckpt_wall, t_start_wall;
    char *stem_key;       /* --stem-dir: this run's stem key (stem.h) */
    int stem_open;        /* 1: this run may still publish its stem */
    int branched;         /* the state came from a stem */
    char stem_from[1400]; /* which, for DIR/stem */
};

/* the answer of a step of run_main when the run goes on (an exit status otherwise) */
#define RUN_GO_ON (-1)

/* DIR/status: what the run is doing, for drivers (dfsph-sweep status, Slurm sync).
 * "key value" lines, rewritten atomically at the start, every few seconds, at exit. */
static void write_status(struct run *r, const char *state, const char *message)
{
    char path[4400], host[256] = "", text[2048];
    gethostname(host, sizeof host - 1);
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    snprintf(path, sizeof path, "%s/status", r->o->out_dir);
    snprintf(text, sizeof text,
             "state %s\npid %ld\nhost %s\ntime %.9g\nend_time %.9g\nstep %lld\nwall %.3f\nupdated %.3f\n"
             "code_version %s\nmessage %s\n",
             state, (long)getpid(), host, r->s ? r->s->t : 0.0, r->s ? r->s->par.t_end : 0.0,
             r->s ? (long long)r->s->step : 0LL, wall_time() - r->t_start_wall,
             (double)now.tv_sec + 1e-9 * (double)now.tv_nsec, dfsph_version, message ? message : "");
    /* best effort: the status is advisory (the results do not depend on it); said once */
    if (file_write_atomic(path, text, strlen(text)) != 0 && !r->status_warned) {
        fprintf(stderr, "dfsph-solve: warning: cannot write %s: %s (the run goes on; the status file is advisory)\n",
                path, strerror(errno));
        r->status_warned = 1;
    }
    r->last_status_wall = wall_time();
}

/* A monitor sample of the synchronised velocities (integrator.h); if_due: only at a
 * sample time. The blow-up sample takes the state as it is. */
static void sample_monitors(struct run *r, int if_due)
{
    if (if_due && !monitor_is_due(&r->mon, r->s))
        return;
    integrator_sync_begin(r->s);
    if (if_due)
        monitor_sample_if_due(&r->mon, r->s);
    else
        monitor_sample(&r->mon, r->s);
    integrator_sync_end(r->s);
}

static int write_checkpoint(struct run *r)
{
    char msg[1200];
    double t0 = wall_time();
    if (checkpoint_write(r->o->out_dir, r->s, &r->mon, &r->out, r->config, r->physics, r->s->par.ckpt_keep, msg,
                         sizeof msg) != 0) {
        fprintf(stderr, "\ndfsph-solve: %s\n", msg);
        return -1;
    }
    if (monitor_write_file(&r->mon, r->o->out_dir) != 0) {
        fprintf(stderr, "\ndfsph-solve: cannot write %s/monitors.h5: %s\n", r->o->out_dir, strerror(errno));
        return -1;
    }
    r->last_ckpt_wall = wall_time();
    r->s->timer[TIMER_IO] += r->last_ckpt_wall - t0;
    return 0;
}

static int write_snapshot(struct run *r)
{
    char file[4400];
    struct sim *s = r->s;
    double t0 = wall_time();
    snprintf(file, sizeof file, "%s/snap_%06d.h5", r->o->out_dir, r->out.next_snap);
    integrator_sync_begin(s); /* the velocities with the owed viscous sub-step */
    int wrc = io_write_particle_file(s, file, r->config, "snapshot");
    integrator_sync_end(s);
    if (wrc != 0) {
        fprintf(stderr, "\ndfsph-solve: cannot write %s: %s\n", file, strerror(errno));
        return -1;
    }
    run_outputs_add_snapshot(&r->out, r->out.next_snap, s->t, s->pt.n);
    /* the index is part of the run's output: a run whose index lacks a snapshot is not
     * finished (the resume from the previous checkpoint writes both again) */
    if (io_write_xdmf(r->o->out_dir, r->out.n_snaps, r->out.snap_t, r->out.snap_idx, r->out.snap_np,
                      s->pt.n_ghost) != 0) {
        fprintf(stderr, "\ndfsph-solve: cannot write %s/snapshots.xmf: %s\n", r->o->out_dir, strerror(errno));
        return -1;
    }
    while (s->t >= r->out.next_snap * s->par.output_interval - 1e-12)
        r->out.next_snap++;
    s->timer[TIMER_IO] += wall_time() - t0;
    return 0;
}

/* final.h5: the last state, the monitor summary, and the physics fingerprint (a
 * --resume of a finished run checks it and does nothing). */
static int write_final(struct run *r)
{
    char file[4400];
    snprintf(file, sizeof file, "%s/final.h5", r->o->out_dir);
    hid_t f = io_mem_file();
    integrator_sync_begin(r->s);
    int rc = f < 0 ? -1 : io_write_particle_content(f, r->s, r->config);
    integrator_sync_end(r->s);
    if (rc == 0)
        rc = monitor_write_summary(&r->mon, f, "monitors_summary");
    if (rc == 0)
        rc = io_attr_string(f, "config_physics", r->physics);
    if (rc == 0 && r->settled)
        rc = io_attr_double(f, "settled_at", r->s->t);
    if (rc == 0) {
        rc = io_commit_file_sealed(f, file, "final");
    } else if (f >= 0) {
        H5Fclose(f);
        errno = EIO;
    }
    if (rc != 0)
        fprintf(stderr, "\ndfsph-solve: cannot write %s: %s\n", file, strerror(errno));
    return rc;
}

/* --print-config: the resolved configuration, once the particle set-up has accepted
 * the scene too (it can still refuse one: no particle fits). */
static int print_config_checked(struct run *r)
{
    char msg[1200];
    static struct sim probe; /* large; one per process */
    int ok = sim_init(&probe, r->par, msg, sizeof msg) == 0;
    if (ok)
        sim_free(&probe);
    else
        fprintf(stderr, "dfsph-solve: %s: %s\n", r->scene_file, msg);
    if (ok)
        fputs(r->config, stdout);
    return ok ? EXIT_OK : EXIT_INPUT;
}

/* The output directory: never overwritten without --force; a --resume of a finished
 * run does nothing. *ds: dir_state of it before the run. */
static int prepare_out_dir(struct run *r, int *ds)
{
    const struct run_opts *o = r->o;
    *ds = dir_state(o->out_dir);
    if (*ds < 0) {
        fprintf(stderr, "dfsph-solve: --out %s: not a directory\n", o->out_dir);
        return EXIT_INPUT;
    }
    if (*ds > 0 && !o->force && !o->resume) {
        fprintf(stderr,
                "dfsph-solve: --out %s: directory exists and is not empty; use --resume to continue the run in it "
                "or --force to start over (its run files are replaced)\n",
                o->out_dir);
        return EXIT_INPUT;
    }
    if (o->resume && finished_run(o->out_dir, r->par->t_end, r->physics)) {
        fprintf(stderr, "dfsph-solve: %s has finished (t = %g s): nothing to do\n", o->out_dir, r->par->t_end);
        return EXIT_OK;
    }
    if (file_mkdir_p(o->out_dir) != 0) {
        fprintf(stderr, "dfsph-solve: --out %s: cannot create: %s\n", o->out_dir, strerror(errno));
        return EXIT_RUNTIME;
    }
    return RUN_GO_ON;
}

/* The state at t = 0 and its monitors. */
static int init_state(struct run *r)
{
    char msg[1200];
    if (sim_init(r->s, r->par, msg, sizeof msg)) {
        fprintf(stderr, "dfsph-solve: %s: %s\n", r->scene_file, msg);
        return EXIT_INPUT;
    }
    r->sim_up = 1;
    monitor_init(&r->mon, r->s);
    r->mon_up = 1;
    return RUN_GO_ON;
}

/* --resume in a directory that holds something: the newest valid checkpoint, or, with
 * nothing to continue from, t = 0 again. A checkpoint of another configuration is
 * refused unless --force. */
static int resume_from_checkpoint(struct run *r)
{
    char msg[1200];
    const struct run_opts *o = r->o;
    struct sim *s = r->s;
    enum checkpoint_result cr =
        checkpoint_resume(o->out_dir, s, &r->mon, &r->out, r->physics, o->force_config, msg, sizeof msg);
    if (cr == CKPT_MISMATCH) {
        fprintf(stderr, "dfsph-solve: --resume: checkpoint %s; use --force to resume from it anyway\n", msg);
        return EXIT_INPUT;
    }
    if (cr == CKPT_LOADED) {
        r->resumed = 1;
        fprintf(stderr, "dfsph-solve: resuming from %s (t = %.6g s, step %lld)\n", msg, s->t, (long long)s->step);
        return RUN_GO_ON;
    }
    /* nothing to continue from: start over (the state may hold a partial load) */
    fprintf(stderr, "dfsph-solve: --resume: %s in %s; starting from t = 0\n", msg, o->out_dir);
    monitor_free(&r->mon);
    run_outputs_free(&r->out);
    sim_free(s);
    r->sim_up = r->mon_up = 0;
    return init_state(r);
}

/*
 * --stem-dir (stem.h): a run with no checkpoint of its own starts from the stem of its
 * key if there is one; a run that still follows it (from t = 0, or resumed before the
 * stem) may publish it.
 */
static int stem_start(struct run *r)
{
    const struct run_opts *o = r->o;
    struct sim *s = r->s;
    char msg[1400];
    if (r->par->refine) {
        fprintf(stderr, "dfsph-solve: warning: --stem-dir is not used with a refinement zone\n");
        return RUN_GO_ON;
    }
    r->stem_key = stem_key(r->physics, o->stem_box, r->par);
    if (!r->stem_key)
        return EXIT_RUNTIME;
    if (!r->resumed) {
        int b = stem_branch(o->stem_dir, r->stem_key, o->stem_box, r->par, s, &r->mon, &r->out, msg, sizeof msg);
        if (b == 1) {
            r->branched = 1;
            snprintf(r->stem_from, sizeof r->stem_from, "%s", msg);
            fprintf(stderr, "dfsph-solve: starting from the stem %s\n", msg);
            return RUN_GO_ON;
        }
        if (b < 0) { /* the state may be half loaded: build it again */
            fprintf(stderr, "dfsph-solve: warning: %s; starting from t = 0\n", msg);
            monitor_free(&r->mon);
            run_outputs_free(&r->out);
            sim_free(s);
            r->sim_up = r->mon_up = 0;
            int rc = init_state(r);
            if (rc != RUN_GO_ON)
                return rc;
        }
    }
    r->stem_open = s->t < r->par->settle_after && stem_clearance(s, o->stem_box) >= stem_r_publish(r->par);
    return RUN_GO_ON;
}

/* After a step of a run that may publish its stem: publish at the first step that
 * ends nearer the box than r_pub (stem.h). A failure to publish is not the run's. */
static void stem_after_step(struct run *r)
{
    const struct sim *s = r->s;
    if (stem_clearance(s, r->o->stem_box) >= stem_r_publish(r->par))
        return;
    r->stem_open = 0;
    if (!(s->t < r->par->settle_after))
        return;
    char msg[1400];
    double t0 = wall_time();
    const int pub = stem_publish(r->o->stem_dir, r->stem_key, s, &r->mon, &r->out, r->config, r->physics, msg,
                                 sizeof msg);
    if (pub < 0)
        fprintf(stderr, "\ndfsph-solve: warning: the stem is not published: %s\n", msg);
    else if (!r->o->quiet)
        fprintf(stderr, "\ndfsph-solve: the stem of this run is in %s (t = %.6g s, step %lld%s)\n", r->o->stem_dir,
                s->t, (long long)s->step, pub ? "; another run had published it" : "");
    r->s->timer[TIMER_IO] += wall_time() - t0;
}

/* The run's first outputs: the files of an earlier run gone (unless resumed from
 * them), config.resolved.cfg, the line that says what runs, the first monitor sample
 * and the status file. */
static int start_outputs(struct run *r, int ds)
{
    const struct run_opts *o = r->o;
    const struct params *par = r->par;
    struct sim *s = r->s;
    if (!r->resumed && ds > 0)
        clear_run_files(o->out_dir);

    char file[4400];
    snprintf(file, sizeof file, "%s/config.resolved.cfg", o->out_dir);
    if (file_write_atomic(file, r->config, strlen(r->config)) != 0) {
        fprintf(stderr, "dfsph-solve: cannot write %s: %s\n", file, strerror(errno));
        return EXIT_RUNTIME;
    }
    /* what runs, in one line: enough to tell a log's run from another's */
    if (!o->quiet)
        fprintf(stderr,
                "dfsph-solve %s: scene '%s' (%s), %d fluid + %d ghost particles, dx = %g m, h = %g m, to t = %g s, "
                "integrator %s%s, %d threads, into %s\n",
                dfsph_version, par->scene, r->scene_file, s->pt.n_fluid, s->pt.n_ghost, par->dx, par->h, par->t_end,
                integrator_name[par->integrator], par->viscous_merge ? " (viscous_merge)" : "", omp_get_max_threads(),
                o->out_dir);

    if (r->branched) {
        char name[17], text[1700];
        stem_key_name(r->stem_key, name);
        snprintf(file, sizeof file, "%s/stem", o->out_dir);
        int len = snprintf(text, sizeof text,
                           "# this run started from a stem (solver/stem.h): its state up to there is that of\n"
                           "# the runs of the same key from t = 0, bit for bit; no snapshots before it\n"
                           "stem = %s\nfrom = %s\n",
                           name, r->stem_from);
        if (file_write_atomic(file, text, (size_t)len) != 0) {
            fprintf(stderr, "dfsph-solve: cannot write %s: %s\n", file, strerror(errno));
            return EXIT_RUNTIME;
        }
    } else if (!r->resumed) {
        sample_monitors(r, 0);
        r->mon.next_k = 1;
        r->out.next_ckpt = 1;
    }
    r->ckpt_wall_interval = o->checkpoint_every > 0 ? o->checkpoint_every : par->ckpt_wall_interval;
    r->t_start_wall = r->last_ckpt_wall = wall_time();

    r->pr = (struct progress){o->progress < 0 ? isatty(2) : o->progress, wall_time(), 0.0, s->t, s->step};
    write_status(r, "running", r->resumed ? "resumed" : r->branched ? "branched" : "started");
    return RUN_GO_ON;
}

/* A blow-up: the diagnosis into DIR/blowup.txt, and the monitors up to the state that
 * blew up, for the post-mortem. */
static void record_blowup(struct run *r)
{
    char file[4400], text[600];
    struct sim *s = r->s;
    fprintf(stderr, "\ndfsph-solve: the run blew up: %s\n", s->status_msg);
    snprintf(file, sizeof file, "%s/blowup.txt", r->o->out_dir);
    snprintf(text, sizeof text, "%s\n", s->status_msg);
    file_write_atomic(file, text, strlen(text));
    monitor_sample(&r->mon, s);
    monitor_write_file(&r->mon, r->o->out_dir);
}

/* A checkpoint when one is due, by simulated time or by wall time (none at the end
 * time: the end writes its own). 0, or -1 if it could not be written. */
static int checkpoint_if_due(struct run *r)
{
    const struct params *par = r->par;
    struct sim *s = r->s;
    int due_sim = s->t >= (double)r->out.next_ckpt * par->ckpt_interval - 1e-12 && s->t < par->t_end;
    int due_wall = wall_time() - r->last_ckpt_wall >= r->ckpt_wall_interval && s->t < par->t_end;
    if (!due_sim && !due_wall)
        return 0;
    while ((double)r->out.next_ckpt * par->ckpt_interval - 1e-12 <= s->t)
        r->out.next_ckpt++;
    return write_checkpoint(r);
}

/* The run loop: steps until the end time, the flow settles, --max-steps, a signal or
 * --max-wall, or a failure. EXIT_OK, or the exit status of what stopped it. */
static int step_until_end(struct run *r)
{
    const struct run_opts *o = r->o;
    const struct params *par = r->par;
    struct sim *s = r->s;
    for (;;) {
        if (par->output_interval > 0 && s->t >= r->out.next_snap * par->output_interval - 1e-12 &&
            write_snapshot(r) != 0)
            return EXIT_RUNTIME;
        if (s->t >= par->t_end)
            return EXIT_OK;
        if (par->stop_when_settled && s->t >= par->settle_after &&
            monitor_settled(&r->mon, par->settle_ek, par->settle_window)) {
            r->settled = 1;
            if (!o->quiet)
                fprintf(stderr, "\ndfsph-solve: the flow has settled at t = %.4g s: ending the run\n", s->t);
            return EXIT_OK;
        }
        if (o->max_steps > 0 && s->step - r->pr.step0 >= o->max_steps)
            return EXIT_OK;
        if (stop_signal || (o->max_wall > 0 && wall_time() - r->t_start_wall >= o->max_wall)) {
            if (!o->quiet)
                fprintf(stderr, "\ndfsph-solve: %s at t = %.6g s: writing a checkpoint\n",
                        stop_signal ? "interrupted" : "wall-clock budget spent", s->t);
            return write_checkpoint(r) == 0 ? EXIT_INTERRUPTED : EXIT_RUNTIME;
        }
        enum sim_status st = sim_step(s, par->t_end);
        if (st != SIM_OK) {
            record_blowup(r);
            return EXIT_BLOWUP;
        }
        sample_monitors(r, 1);
        if (checkpoint_if_due(r) != 0)
            return EXIT_RUNTIME;
        if (r->stem_open)
            stem_after_step(r);
        if (!o->quiet)
            progress_print(&r->pr, s, 0);
        if (wall_time() - r->last_status_wall >= 2.0)
            write_status(r, "running", "");
    }
}

/* The end of a run that reached its end time or settled (not one stopped by
 * --max-steps): the last sample, the series, a checkpoint (so that a longer --until
 * can continue), then final.h5, which marks the run finished. */
static int write_end(struct run *r)
{
    const double *last = r->mon.data + (size_t)(r->mon.n - 1) * (size_t)r->mon.ncols;
    if (r->mon.n == 0 || last[0] < r->s->t)
        sample_monitors(r, 0);
    if (write_checkpoint(r) != 0 || write_final(r) != 0)
        return EXIT_RUNTIME;
    return EXIT_OK;
}

/* What the run cost (stderr unless --quiet, and DIR/timing.txt), and the final state
 * of DIR/status for rc. */
static void report_end(struct run *r, int rc)
{
    const struct run_opts *o = r->o;
    struct sim *s = r->s;
    struct progress *pr = &r->pr;
    if (!o->quiet) {
        progress_print(pr, s, 1);
        if (pr->tty)
            fprintf(stderr, "\n");
        double tot = wall_time() - pr->t_start_wall;
        fprintf(stderr, "dfsph-solve: %lld steps, %lld evaluations, %lld list builds, wall %.2f s "
                        "(neighbour %.1f%%, boundary %.1f%%, gradients %.1f%%, rates %.1f%%, viscous %.1f%%, "
                        "integrate %.1f%%, io %.1f%%)\n",
                (long long)(s->step - pr->step0), (long long)s->n_evals, (long long)s->n_list_builds, tot,
                100 * s->timer[TIMER_NEIGHBOUR] / tot, 100 * s->timer[TIMER_BOUNDARY] / tot,
                100 * s->timer[TIMER_GRADIENTS] / tot, 100 * s->timer[TIMER_RATES] / tot,
                100 * s->timer[TIMER_VISCOUS] / tot, 100 * s->timer[TIMER_INTEGRATE] / tot,
                100 * s->timer[TIMER_IO] / tot);
    }
    if (s->n_wall_clamps > 0)
        fprintf(stderr, "dfsph-solve: numerics.wall_clamp put %lld fluid particles back out of a solid "
                        "(counted since this invocation started)\n", (long long)s->n_wall_clamps);
    write_timing(o->out_dir, s, wall_time() - pr->t_start_wall);
    write_status(r,
                 rc == EXIT_OK ? (s->t >= r->par->t_end || r->settled ? "finished" : "stopped")
                 : rc == EXIT_INTERRUPTED ? "interrupted"
                 : rc == EXIT_BLOWUP      ? "blowup"
                                          : "failed",
                 rc == EXIT_BLOWUP ? s->status_msg : r->settled ? "settled" : "");
}

int run_main(const struct run_opts *o)
{
    char path[4096], msg[1200];
    struct cfg_error err;
    struct cfg *cfg = NULL;
    struct params par;

    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* damaged files are reported by us, not by HDF5's stack dumps */
    install_signals(); /* a SIGTERM during set-up is honoured at the first step: checkpoint, exit 75 */
    if (scene_path(o->scene, path, sizeof path, msg, sizeof msg)) {
        fprintf(stderr, "dfsph-solve: %s\n", msg);
        return EXIT_INPUT;
    }
    if (params_load(path, o->sets, o->n_sets, &cfg, &par, &err)) {
        fprintf(stderr, "dfsph-solve: %s\n", err.msg);
        return EXIT_INPUT;
    }
    for (int w = 0; w < par.n_warnings; w++)
        fprintf(stderr, "dfsph-solve: warning: %s\n", par.warnings[w]);
    /* from here on every exit goes through `done`, which frees what was set up */
    static struct sim sim; /* large; one per process */
    int rc, ds;
    struct run r;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.par = &par;
    r.scene_file = path;
    r.config = cfg_dump(cfg, 0);
    r.physics = cfg_dump(cfg, 1);
    cfg_free(cfg);
    if (o->print_config) {
        rc = print_config_checked(&r);
        goto done;
    }
    if ((rc = prepare_out_dir(&r, &ds)) != RUN_GO_ON)
        goto done;
    if (o->threads > 0)
        omp_set_num_threads(o->threads);
    r.s = &sim;
    if ((rc = init_state(&r)) != RUN_GO_ON)
        goto done;
    if (o->resume && ds > 0 && (rc = resume_from_checkpoint(&r)) != RUN_GO_ON)
        goto done;
    if (o->stem_dir && (rc = stem_start(&r)) != RUN_GO_ON)
        goto done;
    if ((rc = start_outputs(&r, ds)) != RUN_GO_ON)
        goto done;

    rc = step_until_end(&r);
    if (rc == EXIT_OK && (r.settled || !(o->max_steps > 0 && sim.t < par.t_end)))
        rc = write_end(&r);
    report_end(&r, rc);
done:
    if (r.mon_up)
        monitor_free(&r.mon);
    run_outputs_free(&r.out);
    if (r.sim_up)
        sim_free(r.s);
    free(r.config);
    free(r.physics);
    free(r.stem_key);
    return rc;
}
