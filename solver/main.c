/* main.c -- command line of dfsph-solve. */
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "config.h"
#include "io.h"
#include "run.h"

static const char usage[] =
    "usage: dfsph-solve SCENE --out DIR [options]\n"
    "\n"
    "Run the 2D delta-plus-SPH solver on SCENE (a libconfig file, or the name of one in\n"
    "configs/) and write the run into DIR.\n"
    "\n"
    "options:\n"
    "  --out DIR             run directory (created; an existing non-empty one is refused\n"
    "                        unless --resume or --force)\n"
    "  --set KEY=VALUE       override a key of the scene (repeatable; list elements by name:\n"
    "                        --set solids.barrier.y0=0.02); see --help-keys\n"
    "  --dx M                particle spacing in metres (= --set resolution.dx=M)\n"
    "  --until T             end time in seconds of simulated time (= --set time.end=T)\n"
    "  --threads N           OpenMP threads (results do not depend on N)\n"
    "  --resume              continue the run in DIR from its newest valid checkpoint\n"
    "  --force               start over in a non-empty DIR (its run files are replaced);\n"
    "                        with --resume: accept a checkpoint of another configuration\n"
    "  --checkpoint-every S  also checkpoint every S seconds of wall-clock time\n"
    "  --max-wall S          checkpoint and stop (exit 75) after S seconds of wall-clock time\n"
    "  --steps N             stop after N steps of this invocation, no final.h5 (benchmarks)\n"
    "  --progress | --log    progress line on the terminal, or plain log lines\n"
    "  --quiet               no progress output\n"
    "  --print-config        check the scene and overrides, print the resolved configuration\n"
    "                        (every key) to stdout and exit; no --out needed\n"
    "  --help-keys           print the documented scene keys (markdown) and exit\n"
    "  --version             print the code version and exit\n"
    "  --help                this text\n"
    "\n"
    "exit status: 0 done, 1 runtime failure, 2 bad input (nothing written), 3 the run\n"
    "blew up (diagnosis in DIR/blowup.txt), 75 interrupted after a checkpoint (resumable).\n"
    "\n"
    "Idle OpenMP threads wait passively (they sleep instead of spinning, so a run beside\n"
    "other work does not slow to a crawl): with neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT\n"
    "set, dfsph-solve re-executes itself once with OMP_WAIT_POLICY=PASSIVE.\n";

static int bad_usage(const char *msg, const char *arg)
{
    fprintf(stderr, "dfsph-solve: %s%s%s\n(see dfsph-solve --help)\n", msg, arg ? ": " : "", arg ? arg : "");
    return EXIT_INPUT;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && *end == '\0';
}

/* OpenMP threads that wait at a barrier spin there by default (libgomp: ~300,000 spins,
 * a few ms, before they sleep). Beside other work on the same cores the spinning
 * threads take the time slices the working ones need, and a 2-thread run on a loaded
 * machine crawls (docs/performance.md, "Waiting threads"). So the
 * solver waits passively unless the user chose (OMP_WAIT_POLICY, its _ALL form, or
 * GOMP_SPINCOUNT, which libgomp lets override the policy). libgomp reads them once,
 * in its constructor, before main; setenv here would be too late, and a preinit
 * function too early (libc resets environ after it). Hence one re-execution of this
 * same program with the variable set: execv keeps the process (pid, open files,
 * signal mask, ignored signals, parent), so exit statuses and signals mean what they
 * did; the variable it sets is the loop guard (the new image sees it and goes on).
 * The file is the one /proc/self/exe names (not argv[0]: no PATH search), read with
 * readlink rather than executed as the link itself: under valgrind the link is
 * valgrind's own tool binary, which refuses to run, while valgrind answers readlink
 * with the program's path (the new image runs under valgrind again with
 * --trace-children=yes, natively without). Returns only if the exec failed (say, the
 * file was replaced since it started: the link then ends in " (deleted)"). */
static void wait_passively(char **argv)
{
    if (getenv("OMP_WAIT_POLICY") || getenv("OMP_WAIT_POLICY_ALL") || getenv("GOMP_SPINCOUNT"))
        return;
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    int e = errno;
    if (n > 0 && (size_t)n < sizeof exe - 1) {
        exe[n] = '\0';
        if (setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0)
            return;
        execv(exe, argv);
        e = errno;
    } else if (n > 0) {
        e = ENAMETOOLONG;
    }
    unsetenv("OMP_WAIT_POLICY"); /* this image keeps libgomp's default: the environment says so */
    fprintf(stderr,
            "dfsph-solve: warning: cannot re-execute itself to wait passively (%s): idle OpenMP "
            "threads will spin; set OMP_WAIT_POLICY=PASSIVE to avoid it\n",
            strerror(e));
}

int main(int argc, char **argv)
{
    wait_passively(argv);
    struct run_opts o = {0};
    o.progress = -1;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    char **owned = calloc((size_t)argc + 1, sizeof *owned);
    int n_owned = 0;
    if (!sets || !owned)
        return EXIT_RUNTIME;
    o.sets = sets;
    int rc = -1;
    for (int i = 1; i < argc && rc < 0; i++) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            rc = EXIT_OK;
        } else if (strcmp(a, "--help-keys") == 0) {
            config_keys_markdown(stdout);
            rc = EXIT_OK;
        } else if (strcmp(a, "--version") == 0) {
            printf("dfsph-solve %s\n", dfsph_version);
            rc = EXIT_OK;
        } else if (strcmp(a, "--out") == 0 && has_next) {
            o.out_dir = argv[++i];
        } else if (strcmp(a, "--set") == 0 && has_next) {
            sets[o.n_sets++] = argv[++i];
        } else if ((strcmp(a, "--dx") == 0 || strcmp(a, "--until") == 0) && has_next) {
            double v;
            if (!parse_double(argv[i + 1], &v))
                rc = bad_usage("not a number", argv[i + 1]);
            size_t n = strlen(argv[i + 1]) + 32;
            char *set = malloc(n);
            snprintf(set, n, "%s=%s", strcmp(a, "--dx") == 0 ? "resolution.dx" : "time.end", argv[++i]);
            owned[n_owned++] = set;
            sets[o.n_sets++] = set;
        } else if (strcmp(a, "--threads") == 0 && has_next) {
            double v;
            if (!parse_double(argv[++i], &v) || v < 1 || v > 1024 || v != (int)v)
                rc = bad_usage("--threads needs a whole number >= 1", argv[i]);
            o.threads = (int)v;
        } else if (strcmp(a, "--checkpoint-every") == 0 && has_next) {
            if (!parse_double(argv[++i], &o.checkpoint_every) || o.checkpoint_every <= 0)
                rc = bad_usage("--checkpoint-every needs seconds > 0", argv[i]);
        } else if (strcmp(a, "--max-wall") == 0 && has_next) {
            if (!parse_double(argv[++i], &o.max_wall) || o.max_wall <= 0)
                rc = bad_usage("--max-wall needs seconds > 0", argv[i]);
        } else if (strcmp(a, "--steps") == 0 && has_next) {
            double v;
            if (!parse_double(argv[++i], &v) || v < 1 || v != (long)v)
                rc = bad_usage("--steps needs a whole number >= 1", argv[i]);
            o.max_steps = (long)v;
        } else if (strcmp(a, "--resume") == 0) {
            o.resume = 1;
        } else if (strcmp(a, "--force") == 0) {
            o.force = 1;
        } else if (strcmp(a, "--print-config") == 0) {
            o.print_config = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o.quiet = 1;
        } else if (strcmp(a, "--progress") == 0) {
            o.progress = 1;
        } else if (strcmp(a, "--log") == 0) {
            o.progress = 0;
        } else if (a[0] == '-' && a[1] != '\0') {
            rc = bad_usage(has_next || strcmp(a, "--out") != 0 ? "unknown option or missing value" : "missing value",
                           a);
        } else if (!o.scene) {
            o.scene = a;
        } else {
            rc = bad_usage("more than one scene given", a);
        }
    }
    o.force_config = o.resume && o.force;
    if (rc < 0) {
        if (!o.scene)
            rc = bad_usage("no SCENE given", NULL);
        else if (!o.out_dir && !o.print_config)
            rc = bad_usage("no --out DIR given", NULL);
        else
            rc = run_main(&o);
    }
    for (int i = 0; i < n_owned; i++)
        free(owned[i]);
    free(owned);
    free(sets);
    return rc;
}
