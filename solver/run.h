/*
 * run.h -- one run of dfsph-solve: scene -> run directory.
 *
 * Exit statuses (also documented in `dfsph-solve --help` and the README):
 *   0   finished (or --resume of a finished run: nothing to do)
 *   1   runtime failure (I/O error, out of memory)
 *   2   bad input: scene file, --set override, command line, refused output
 *       directory or checkpoint; nothing was written
 *   3   the run blew up (NaN, density out of the sane band, particle escaped the
 *       domain, time-step collapse); the diagnosis is printed and written to
 *       DIR/blowup.txt
 *   75  interrupted (SIGTERM, SIGINT or --max-wall) after writing a checkpoint:
 *       resumable with --resume (75 is EX_TEMPFAIL of sysexits.h)
 */
#ifndef DFSPH_RUN_H
#define DFSPH_RUN_H

#define EXIT_OK 0
#define EXIT_RUNTIME 1
#define EXIT_INPUT 2
#define EXIT_BLOWUP 3
#define EXIT_INTERRUPTED 75

struct run_opts {
    const char *scene;   /* path or name in configs/ */
    const char *out_dir;
    const char **sets;   /* "key=value" overrides, in order */
    int n_sets;
    int threads;         /* 0: OpenMP default */
    int resume, force;
    int force_config;        /* --resume --force: accept a checkpoint of another configuration */
    double checkpoint_every; /* wall s; 0: from the config */
    double max_wall;         /* wall s; 0: none */
    long max_steps;          /* stop after this many steps (benchmarks); 0: none */
    int quiet;
    int print_config;        /* print the resolved configuration and exit */
    int progress;        /* -1 auto (terminal), 0 plain log, 1 progress line */
    const char *stem_dir;    /* --stem-dir: where stems are shared (stem.h); NULL: none */
    double stem_box[4];      /* --stem-box x0, x1, y0, y1, m */
};

int run_main(const struct run_opts *o);

#endif
