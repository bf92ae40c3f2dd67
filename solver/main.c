/* main.c -- command line of dfsph-solve. */
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "config.h"
#include "io.h"
#include "run.h"

static const char usage[] =
    "usage: dfsph-solve SCENE --out DIR [options]\n"
    "\n"
    "Run the 2D delta-plus-SPH solver on SCENE (a libconfig file, or the name of one in\n"
    "configs/) and write the run into DIR.\n"
    "\n"
    "options (a value follows its option, --dx 0.02, or is joined to it, --dx=0.02):\n"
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
    "  --stem-dir DIR --stem-box X0,X1,Y0,Y1\n"
    "                        share the approach flow with runs that differ only in the\n"
    "                        solids inside the box (m): start from their stem in DIR if\n"
    "                        there is one, else publish this run's (solver/stem.h)\n"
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

/* codes of the long options without a short form (above any character) */
enum {
    OPT_HELP_KEYS = 256,
    OPT_VERSION,
    OPT_OUT,
    OPT_SET,
    OPT_DX,
    OPT_UNTIL,
    OPT_THREADS,
    OPT_CHECKPOINT_EVERY,
    OPT_MAX_WALL,
    OPT_STEPS,
    OPT_STEM_DIR,
    OPT_STEM_BOX,
    OPT_RESUME,
    OPT_FORCE,
    OPT_PRINT_CONFIG,
    OPT_QUIET,
    OPT_PROGRESS,
    OPT_LOG,
};

/* "x0,x1,y0,y1": four finite numbers, x0 < x1, y0 < y1 */
static int parse_box(const char *s, double b[4])
{
    const char *p = s;
    for (int k = 0; k < 4; k++) {
        char *end;
        b[k] = strtod(p, &end);
        if (end == p || !isfinite(b[k]) || *end != (k < 3 ? ',' : '\0'))
            return 0;
        p = end + 1;
    }
    return b[0] < b[1] && b[2] < b[3];
}

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {"help-keys", no_argument, NULL, OPT_HELP_KEYS},
    {"version", no_argument, NULL, OPT_VERSION},
    {"out", required_argument, NULL, OPT_OUT},
    {"set", required_argument, NULL, OPT_SET},
    {"dx", required_argument, NULL, OPT_DX},
    {"until", required_argument, NULL, OPT_UNTIL},
    {"threads", required_argument, NULL, OPT_THREADS},
    {"checkpoint-every", required_argument, NULL, OPT_CHECKPOINT_EVERY},
    {"max-wall", required_argument, NULL, OPT_MAX_WALL},
    {"steps", required_argument, NULL, OPT_STEPS},
    {"stem-dir", required_argument, NULL, OPT_STEM_DIR},
    {"stem-box", required_argument, NULL, OPT_STEM_BOX},
    {"resume", no_argument, NULL, OPT_RESUME},
    {"force", no_argument, NULL, OPT_FORCE},
    {"print-config", no_argument, NULL, OPT_PRINT_CONFIG},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {"progress", no_argument, NULL, OPT_PROGRESS},
    {"log", no_argument, NULL, OPT_LOG},
    {NULL, 0, NULL, 0},
};

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_usage_short("dfsph-solve", usage);
        return EXIT_INPUT;
    }
    wait_passively(argv);
    struct run_opts o = {0};
    o.progress = -1;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    char **owned = calloc((size_t)argc + 1, sizeof *owned);
    int n_owned = 0;
    if (!sets || !owned)
        return EXIT_RUNTIME;
    o.sets = sets;
    int rc = -1, have_box = 0;
    struct cli c;
    cli_init(&c, argc, argv, "h", longopts);
    for (int r; rc < 0 && (r = cli_next(&c)) != CLI_END;) {
        double v;
        switch (r) {
        case 'h':
            fputs(usage, stdout);
            rc = EXIT_OK;
            break;
        case OPT_HELP_KEYS:
            config_keys_markdown(stdout);
            rc = EXIT_OK;
            break;
        case OPT_VERSION:
            printf("dfsph-solve %s\n", dfsph_version);
            rc = EXIT_OK;
            break;
        case OPT_OUT:
            o.out_dir = c.arg;
            break;
        case OPT_SET:
            sets[o.n_sets++] = c.arg;
            break;
        case OPT_DX:
        case OPT_UNTIL: {
            if (!parse_double(c.arg, &v)) {
                rc = bad_usage("not a number", c.arg);
                break;
            }
            size_t n = strlen(c.arg) + 32;
            char *set = malloc(n);
            if (!set) {
                rc = EXIT_RUNTIME;
                break;
            }
            snprintf(set, n, "%s=%s", r == OPT_DX ? "resolution.dx" : "time.end", c.arg);
            owned[n_owned++] = set;
            sets[o.n_sets++] = set;
            break;
        }
        case OPT_THREADS:
            if (!parse_double(c.arg, &v) || v < 1 || v > 1024 || v != (int)v)
                rc = bad_usage("--threads needs a whole number >= 1", c.arg);
            else
                o.threads = (int)v;
            break;
        case OPT_CHECKPOINT_EVERY:
            if (!parse_double(c.arg, &o.checkpoint_every) || o.checkpoint_every <= 0)
                rc = bad_usage("--checkpoint-every needs seconds > 0", c.arg);
            break;
        case OPT_MAX_WALL:
            if (!parse_double(c.arg, &o.max_wall) || o.max_wall <= 0)
                rc = bad_usage("--max-wall needs seconds > 0", c.arg);
            break;
        case OPT_STEPS:
            if (!parse_double(c.arg, &v) || v < 1 || v != (long)v)
                rc = bad_usage("--steps needs a whole number >= 1", c.arg);
            else
                o.max_steps = (long)v;
            break;
        case OPT_STEM_DIR:
            o.stem_dir = c.arg;
            break;
        case OPT_STEM_BOX:
            if (!parse_box(c.arg, o.stem_box))
                rc = bad_usage("--stem-box needs X0,X1,Y0,Y1 in m with X0 < X1 and Y0 < Y1", c.arg);
            else
                have_box = 1;
            break;
        case OPT_RESUME:
            o.resume = 1;
            break;
        case OPT_FORCE:
            o.force = 1;
            break;
        case OPT_PRINT_CONFIG:
            o.print_config = 1;
            break;
        case OPT_QUIET:
            o.quiet = 1;
            break;
        case OPT_PROGRESS:
            o.progress = 1;
            break;
        case OPT_LOG:
            o.progress = 0;
            break;
        case CLI_OPERAND:
            if (!o.scene)
                o.scene = c.arg;
            else
                rc = bad_usage("more than one scene given", c.arg);
            break;
        default: /* CLI_UNKNOWN, CLI_MISSING, CLI_EXTRA */
            rc = bad_usage(cli_problem(r), c.opt);
            break;
        }
    }
    o.force_config = o.resume && o.force;
    if (rc < 0 && !o.stem_dir != !have_box)
        rc = bad_usage("--stem-dir and --stem-box go together", NULL);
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
