/* sweep.c -- command line of dfsph-sweep; see sweep.h. */
#include "sweep.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sweep_util.h"
#include "version.h"

static const char usage[] =
    "usage: dfsph-sweep COMMAND STUDY [ARGS] [options]\n"
    "\n"
    "Run a study (a case matrix over a scene, configs/studies/STUDY.cfg) as a restartable batch of\n"
    "dfsph-solve runs recorded in a SQLite database, RESULTS/STUDY.db.\n"
    "\n"
    "commands:\n"
    "  plan STUDY [PRESET]     print the cases (id, columns, overrides); writes nothing\n"
    "  init STUDY [PRESET]     create or update the database: every case resolved with\n"
    "                          dfsph-solve --print-config (a case the solver refuses is\n"
    "                          recorded as failed with its message); idempotent. PRESET:\n"
    "                          one of the study's presets (default: the database's, else\n"
    "                          the study's default_preset)\n"
    "  run STUDY               run the pending and interrupted cases, N at a time, until\n"
    "                          none is left; run it again after any interruption to resume\n"
    "  status STUDY            one line per case: status, progress, elapsed, ETA, errors\n"
    "                          (with Slurm tasks: syncs first)\n"
    "  import STUDY FROM       adopt the done runs of another study (FROM: its name or\n"
    "                          database) for the cases of STUDY never started whose resolved\n"
    "                          configuration is the same text: their run directories copied,\n"
    "                          their outcomes recorded; nothing is run\n"
    "  sync STUDY              record the Slurm tasks' status files and squeue's view (sacct's\n"
    "                          where accounting works) in the database, in one transaction\n"
    "\n"
    "STUDY: a name (configs/studies/STUDY.cfg), a study file, or for run and status its database.\n"
    "\n"
    "options (a value follows its option, --results DIR, or is joined to it, --results=DIR):\n"
    "  --results DIR   where the database and the run directories go (default: results):\n"
    "                  DIR/STUDY.db, DIR/STUDY/<case id>/\n"
    "  --solver PATH   the dfsph-solve to run (default: the one next to dfsph-sweep)\n"
    "  --force         init: accept cases whose configuration changed (another preset,\n"
    "                  an edited study or scene): they are reset to pending and their run\n"
    "                  directories moved aside to <dir>.superseded.N\n"
    "  -j N            run: N runs at once (default: the cores / threads per run)\n"
    "  --threads T     run: OpenMP threads per run (default: 1 when N > 1, else the cores)\n"
    "  --no-widen      run: keep each run's threads; by default, once nothing is left to\n"
    "                  start and cores of the -j x --threads budget are idle, a run with\n"
    "                  a minute or more to go and steps of 20 ms or more checkpoints and\n"
    "                  resumes with them (the same bits: results do not depend on the\n"
    "                  threads)\n"
    "  --retries R     run: rerun a case that failed at run time (exit 1, 3, a crash) up\n"
    "                  to R more times (default 0); bad input (exit 2) is never rerun\n"
    "  --launcher L    run: local (default: fork/exec here) or slurm (one job array, one\n"
    "                  task per case; needs sbatch, squeue, scancel; docs/guide.md: Running on\n"
    "                  a cluster)\n"
    "  --partition P   run, slurm: sbatch --partition\n"
    "  --time-limit T  run, slurm: sbatch --time (MM, MM:SS, HH:MM:SS, D-HH[:MM[:SS]], at\n"
    "                  least 1 minute); each solver gets --max-wall 10 % under it and the\n"
    "                  waiting driver resubmits the cases that reach it\n"
    "  --array-max N   run, slurm: at most N tasks at once\n"
    "  --no-wait       run, slurm: submit and exit; sync or status records the outcomes\n"
    "  --version       print the code version and exit\n"
    "  --help          this text\n"
    "\n"
    "SIGTERM, SIGINT or SIGHUP: forwarded to the runs as SIGTERM; they checkpoint, are\n"
    "marked interrupted and resumed by the next `run` (a second signal kills them: they\n"
    "resume from their previous checkpoint).\n"
    "\n"
    "exit status: 0 done, 1 runtime failure, 2 bad input (nothing written), 4 some cases\n"
    "failed or are unfinished (see status), 75 interrupted by a signal (run again).\n";

static int bad_usage(const char *msg, const char *arg)
{
    fprintf(stderr, "dfsph-sweep: %s%s%s\n(see dfsph-sweep --help)\n", msg, arg ? ": " : "", arg ? arg : "");
    return SWEEP_EXIT_INPUT;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

int sweep_paths(const struct sweep_opts *o, const char *arg, int need_file, struct sweep_paths *p)
{
    memset(p, 0, sizeof *p);
    const char *base = strrchr(arg, '/');
    base = base ? base + 1 : arg;
    if (ends_with(arg, ".db")) {
        if (need_file) {
            fprintf(stderr, "dfsph-sweep: %s: give the study file or its name, not the database\n", arg);
            return -1;
        }
        snprintf(p->db, sizeof p->db, "%s", arg);
        snprintf(p->name, sizeof p->name, "%.*s", (int)(strlen(base) - 3), base);
        /* (run directories are recorded in the database; runs is only used by init) */
        snprintf(p->runs, sizeof p->runs, "%.*s", (int)(strlen(arg) - 3), arg);
        return 0;
    }
    if (strchr(arg, '/') || ends_with(arg, ".cfg"))
        snprintf(p->study_file, sizeof p->study_file, "%s", arg);
    else
        snprintf(p->study_file, sizeof p->study_file, "configs/studies/%s.cfg", arg); /* beside the scenes of configs/ */
    size_t n = strlen(base);
    if (ends_with(base, ".cfg"))
        n -= 4;
    if (n == 0 || n >= sizeof p->name) {
        fprintf(stderr, "dfsph-sweep: %s: not a study name\n", arg);
        return -1;
    }
    snprintf(p->name, sizeof p->name, "%.*s", (int)n, base);
    snprintf(p->db, sizeof p->db, "%s/%s.db", o->results, p->name);
    snprintf(p->runs, sizeof p->runs, "%s/%s", o->results, p->name);
    return 0;
}

/* dfsph-solve next to this program (bin/dfsph-sweep -> bin/dfsph-solve). */
static void default_solver(char *buf, size_t n)
{
    char self[PATH_MAX];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len <= 0) {
        snprintf(buf, n, "bin/dfsph-solve");
        return;
    }
    self[len] = '\0';
    char *slash = strrchr(self, '/');
    if (slash)
        *slash = '\0';
    snprintf(buf, n, "%s/dfsph-solve", self);
}

static int parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (end == s || *end || x < lo || x > hi)
        return -1;
    *v = (int)x;
    return 0;
}

/* codes of the long options without a short form (above any character) */
enum {
    OPT_VERSION = 256,
    OPT_RESULTS,
    OPT_SOLVER,
    OPT_FORCE,
    OPT_THREADS,
    OPT_RETRIES,
    OPT_LAUNCHER,
    OPT_PARTITION,
    OPT_TIME_LIMIT,
    OPT_ARRAY_MAX,
    OPT_NO_WAIT,
    OPT_NO_WIDEN,
};

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, OPT_VERSION},
    {"results", required_argument, NULL, OPT_RESULTS},
    {"solver", required_argument, NULL, OPT_SOLVER},
    {"force", no_argument, NULL, OPT_FORCE},
    {"jobs", required_argument, NULL, 'j'},
    {"threads", required_argument, NULL, OPT_THREADS},
    {"retries", required_argument, NULL, OPT_RETRIES},
    {"launcher", required_argument, NULL, OPT_LAUNCHER},
    {"partition", required_argument, NULL, OPT_PARTITION},
    {"time-limit", required_argument, NULL, OPT_TIME_LIMIT},
    {"array-max", required_argument, NULL, OPT_ARRAY_MAX},
    {"no-wait", no_argument, NULL, OPT_NO_WAIT},
    {"no-widen", no_argument, NULL, OPT_NO_WIDEN},
    {NULL, 0, NULL, 0},
};

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_usage_short("dfsph-sweep", usage);
        return SWEEP_EXIT_INPUT;
    }
    struct sweep_opts o = {0};
    o.results = "results";
    o.jobs = 0;
    o.threads = 0;
    char solver[PATH_MAX + 32];
    default_solver(solver, sizeof solver);
    o.solver = solver;
    const char *env_delay = getenv("DFSPH_SWEEP_CLAIM_DELAY");
    if (env_delay)
        o.claim_delay = atof(env_delay);
    o.widen_min_s = 60.0; /* a restart costs a checkpoint and a start-up: seconds at 2.5 mm */
    const char *env_widen = getenv("DFSPH_SWEEP_WIDEN_MIN");
    if (env_widen)
        o.widen_min_s = atof(env_widen);
    o.widen_step_s = 0.02; /* below it a thread more slows a step (launch_local.c, widening) */
    const char *env_widen_step = getenv("DFSPH_SWEEP_WIDEN_STEP");
    if (env_widen_step)
        o.widen_step_s = atof(env_widen_step);

    const char *pos[3] = {NULL, NULL, NULL};
    int n_pos = 0;
    struct cli c;
    cli_init(&c, argc, argv, "hj:", longopts);
    for (int r; (r = cli_next(&c)) != CLI_END;) {
        switch (r) {
        case 'h':
            fputs(usage, stdout);
            return SWEEP_EXIT_OK;
        case OPT_VERSION:
            printf("dfsph-sweep %s\n", dfsph_version);
            return SWEEP_EXIT_OK;
        case OPT_RESULTS:
            o.results = c.arg;
            break;
        case OPT_SOLVER:
            o.solver = c.arg;
            break;
        case OPT_FORCE:
            o.force = 1;
            break;
        case 'j':
            if (parse_int(c.arg, 1, 4096, &o.jobs))
                return bad_usage("-j needs a whole number >= 1", c.arg);
            break;
        case OPT_THREADS:
            if (parse_int(c.arg, 1, 1024, &o.threads))
                return bad_usage("--threads needs a whole number >= 1", c.arg);
            break;
        case OPT_RETRIES:
            if (parse_int(c.arg, 0, 1000, &o.retries))
                return bad_usage("--retries needs a whole number >= 0", c.arg);
            break;
        case OPT_LAUNCHER:
            o.launcher = c.arg;
            if (strcmp(o.launcher, "local") && strcmp(o.launcher, "slurm"))
                return bad_usage("--launcher: not one of local, slurm", o.launcher);
            break;
        case OPT_PARTITION:
            o.partition = c.arg;
            if (!o.partition[0] || strpbrk(o.partition, " \t\n"))
                return bad_usage("--partition needs a partition name", o.partition);
            break;
        case OPT_TIME_LIMIT:
            o.time_limit = c.arg;
            o.time_limit_s = slurm_time_seconds(o.time_limit);
            if (o.time_limit_s <= 0)
                return bad_usage("--time-limit needs a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS) "
                                 "above 0",
                                 o.time_limit);
            if (o.time_limit_s < 60)
                return bad_usage("--time-limit: at least 1 minute (the solver needs time to checkpoint before it)",
                                 o.time_limit);
            break;
        case OPT_ARRAY_MAX:
            if (parse_int(c.arg, 1, 1000000, &o.array_max))
                return bad_usage("--array-max needs a whole number >= 1", c.arg);
            break;
        case OPT_NO_WAIT:
            o.no_wait = 1;
            break;
        case OPT_NO_WIDEN:
            o.no_widen = 1;
            break;
        case CLI_OPERAND:
            if (n_pos == 3)
                return bad_usage("too many arguments", c.arg);
            pos[n_pos++] = c.arg;
            break;
        default: /* CLI_UNKNOWN, CLI_MISSING, CLI_EXTRA */
            return bad_usage(cli_problem(r), c.opt);
        }
    }
    if (n_pos == 0)
        return bad_usage("no COMMAND given (plan, init, run, status, import, sync)", NULL);
    const char *cmd = pos[0];
    int takes_preset = strcmp(cmd, "init") == 0 || strcmp(cmd, "plan") == 0;
    int is_import = strcmp(cmd, "import") == 0;
    if (strcmp(cmd, "init") && strcmp(cmd, "plan") && strcmp(cmd, "run") && strcmp(cmd, "status") &&
        strcmp(cmd, "sync") && !is_import)
        return bad_usage("unknown command (plan, init, run, status, import, sync)", cmd);
    if (n_pos < 2)
        return bad_usage("no STUDY given", NULL);
    if (is_import && n_pos < 3)
        return bad_usage("import needs the study to import from: dfsph-sweep import STUDY FROM", NULL);
    if (n_pos > (takes_preset || is_import ? 3 : 2))
        return bad_usage("too many arguments", pos[n_pos - 1]);
    if (!takes_preset && o.force)
        return bad_usage("--force is an option of init", NULL);
    if (strcmp(cmd, "run") && (o.jobs || o.threads || o.retries || o.no_widen))
        return bad_usage("-j, --threads, --retries and --no-widen are options of run", NULL);
    if (strcmp(cmd, "run") && o.launcher)
        return bad_usage("--launcher is an option of run", NULL);
    int slurm = o.launcher && strcmp(o.launcher, "slurm") == 0;
    if (!slurm && (o.partition || o.time_limit || o.array_max || o.no_wait))
        return bad_usage("--partition, --time-limit, --array-max and --no-wait are options of run --launcher slurm",
                         NULL);
    if (slurm && o.jobs)
        return bad_usage("-j is an option of the local launcher (with slurm: --array-max)", NULL);

    if (strcmp(cmd, "plan") == 0)
        return sweep_plan(&o, pos[1], pos[2]);
    if (strcmp(cmd, "init") == 0)
        return sweep_init(&o, pos[1], pos[2]);
    if (strcmp(cmd, "run") == 0)
        return sweep_run(&o, pos[1]);
    if (strcmp(cmd, "sync") == 0)
        return sweep_sync(&o, pos[1]);
    if (is_import)
        return sweep_import(&o, pos[1], pos[2]);
    return sweep_status(&o, pos[1]);
}
