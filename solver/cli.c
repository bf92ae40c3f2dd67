/* cli.c -- the command-line convention of the three programs; see cli.h. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

void cli_init(struct cli *c, int argc, char **argv, const char *shortopts, const struct option *longopts)
{
    memset(c, 0, sizeof *c);
    c->argc = argc;
    c->argv = argv;
    c->longopts = longopts;
    /* '-': operands come back in place (code 1), so that an option and an operand
     * keep their order whatever POSIXLY_CORRECT says; ':' after it: a missing value
     * is told apart from an unknown option */
    snprintf(c->shortopts, sizeof c->shortopts, "-:%s", shortopts);
    opterr = 0; /* the programs word their own messages */
    optind = 0; /* glibc: a fresh scan */
}

/* The long option named exactly by "--NAME" or "--NAME=...", or NULL. */
static const struct option *exact_long(const struct cli *c, const char *arg)
{
    const char *name = arg + 2;
    size_t n = strcspn(name, "=");
    for (const struct option *o = c->longopts; o->name; o++)
        if (strlen(o->name) == n && strncmp(o->name, name, n) == 0)
            return o;
    return NULL;
}

int cli_next(struct cli *c)
{
    c->arg = NULL;
    c->opt[0] = '\0';
    if (c->ended) {
        if (optind >= c->argc)
            return CLI_END;
        c->arg = c->argv[optind++];
        return CLI_OPERAND;
    }
    /* the argument getopt_long is about to read: with operands returned in place
     * nothing is permuted, and within a group of short options ("-hj4") optind
     * stays on the group until its end */
    int at = optind > 0 ? optind : 1;
    const char *elem = at < c->argc ? c->argv[at] : "";
    int r = getopt_long(c->argc, c->argv, c->shortopts, c->longopts, NULL);
    if (r == -1) {
        /* the end, or "--": what follows it is operands */
        c->ended = 1;
        return cli_next(c);
    }
    if (r == 1) {
        c->arg = optarg;
        return CLI_OPERAND;
    }
    int is_long = strncmp(elem, "--", 2) == 0;
    if (is_long)
        snprintf(c->opt, sizeof c->opt, "%.*s", (int)strcspn(elem, "="), elem);
    else
        snprintf(c->opt, sizeof c->opt, "-%c", r == '?' || r == ':' ? optopt : r);
    if (is_long) {
        const struct option *o = exact_long(c, elem);
        if (!o)
            return CLI_UNKNOWN; /* not an option, or an abbreviation of one (cli.h: why) */
        if (r == '?' && o->has_arg == no_argument && strchr(elem, '=')) {
            snprintf(c->opt, sizeof c->opt, "%s", elem);
            return CLI_EXTRA;
        }
    }
    if (r == '?')
        return CLI_UNKNOWN;
    if (r == ':')
        return CLI_MISSING;
    c->arg = optarg;
    return r;
}

const char *cli_problem(int result)
{
    switch (result) {
    case CLI_MISSING:
        return "missing value";
    case CLI_EXTRA:
        return "option takes no value";
    default:
        return "unknown option";
    }
}

void cli_usage_short(const char *prog, const char *usage)
{
    fprintf(stderr, "%.*s\n(see %s --help)\n", (int)strcspn(usage, "\n"), usage, prog);
}
