/*
 * cli.h -- the command-line convention of dfsph-solve, dfsph-sweep and dfsph-post.
 *
 * GNU long options read by glibc's getopt_long: an option's value given either as
 * the next argument ("--dx 0.02") or after '=' ("--dx=0.02"); short options as
 * "-j 4" or "-j4"; operands anywhere among the options, returned in their order;
 * "--" ends the options (what follows is operands). The program formats its own
 * messages from the problem (cli_problem) and the option as written (cli.opt), and
 * exits 2 on any of them.
 *
 * Unlike plain getopt_long, an abbreviation of a long option ("--th" for
 * "--threads") is an unknown option: a prefix accepted today would change meaning
 * or become ambiguous when an option is added, and the three programs are called
 * from scripts that must keep working.
 */
#ifndef DFSPH_CLI_H
#define DFSPH_CLI_H

#include <getopt.h>

enum cli_result {
    CLI_END = -1,     /* no more arguments */
    CLI_OPERAND = -2, /* an operand, in cli.arg */
    CLI_UNKNOWN = -3, /* not an option of the program (or an abbreviation of one) */
    CLI_MISSING = -4, /* an option that needs a value is the last argument */
    CLI_EXTRA = -5,   /* "--flag=value" for an option that takes no value */
};

struct cli {
    int argc;
    char **argv;
    const struct option *longopts;
    char shortopts[64]; /* getopt's: "-:" (operands in order, ':' for a missing value) + the program's */
    int ended;          /* "--" was seen: the rest are operands */
    const char *arg;    /* the value of the option, or the operand */
    char opt[128];      /* the option as written, for messages: "--dx", "-j"; for CLI_EXTRA
                         * the whole argument ("--quiet=1") */
};

/* shortopts as getopt's ("hj:"); longopts ends with a zero entry; every option's
 * `flag` is NULL and its `val` (what cli_next returns) is not 1, '?' or ':' (getopt's
 * own codes). One scan per process. */
void cli_init(struct cli *c, int argc, char **argv, const char *shortopts, const struct option *longopts);

/* The next argument: an option's val (its value, if it takes one, in c->arg), or one
 * of enum cli_result. */
int cli_next(struct cli *c);

/* The problem of a CLI_UNKNOWN, CLI_MISSING or CLI_EXTRA result, in words:
 * "unknown option", "missing value", "option takes no value". */
const char *cli_problem(int result);

/* The answer to a call without arguments, on stderr: the first line of `usage` and
 * "(see PROG --help)". */
void cli_usage_short(const char *prog, const char *usage);

#endif
