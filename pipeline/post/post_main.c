/*
 * post_main.c -- dfsph-post: the command line (post.h has the data flow).
 *
 *   dfsph-post [options] STUDY        STUDY: results/<study>.db, or the study's name
 *
 * Exit status: 0 done; 1 runtime failure (an output could not be written, gnuplot
 * failed: what was written before stays valid); 2 bad input (no or damaged database,
 * unknown study, damaged run files, bad option, an unusable --uncertainty database):
 * the message names the file and what is wrong, and nothing is written.
 */
#include <hdf5.h>
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "io.h"
#include "metrics.h"
#include "post.h"

#define EXIT_RUNTIME 1
#define EXIT_BADINPUT 2
/* the run report's frames: enough for a smooth animation of a 5 s run (every
 * 0.125 s) at a size a report can hold */
#define POST_RUN_FRAMES_DEFAULT 40

static const char usage_line[] = "usage: dfsph-post [options] STUDY | RUN_DIR | --compare A B";

static void usage(FILE *f)
{
    fprintf(f,
            "%s\n"
            "\n"
            "Post-process a study run by dfsph-sweep: the metrics of model.md §4 per case, the power-law\n"
            "fit of Cj, Table 2, figures and a report. STUDY is the study database (results/<study>.db)\n"
            "or the study's name (then ROOT/results/<name>.db).\n"
            "\n"
            "  dfsph-post RUN_DIR      one run's report (finished or not) in RUN_DIR/report (or --reports):\n"
            "                          the monitor series, a frame per snapshot in the flume and the lab\n"
            "                          frame, two GIF animations, report.md\n"
            "  dfsph-post --compare A B   two post-processed studies (databases or names) metric by\n"
            "                          metric: compare.csv, compare.md, compare_rel.png in\n"
            "                          reports/compare_A_vs_B (or --reports); neither database is written\n"
            "\n"
            "It writes:\n"
            "  the database   tables metrics, metric_notes, fits, fit_values, jump_models, case_series,\n"
            "                 post_cases, post_info, uncertainty and the view table2 (replaced as a whole,\n"
            "                 in one transaction: a rerun gives the same rows)\n"
            "  TABLES/        table2.csv, table2.md            (default ROOT/results/<study>)\n"
            "  REPORTS/       report.md, <figure>.png and .svg, data/, gp/ (default ROOT/reports/<study>)\n"
            "\n"
            "options (a value follows its option, --smooth 0.1, or is joined to it, --smooth=0.1):\n"
            "  --root DIR             project root; the cases' run_dir are relative to it (default: the\n"
            "                         folder above the database's folder, or . for a study name)\n"
            "  --tables DIR           folder of table2.csv and table2.md\n"
            "  --reports DIR          folder of the figures and the report\n"
            "  --smooth S             smoothing window W in seconds (default %g): maxima on a centred\n"
            "                         moving average of width W, Qr on the trailing mean over the last W\n"
            "  --snapshot-cases LIST  cases of the flow-field figures (default: the study file's\n"
            "                         report.snapshot_cases, else the middle slope's free flow, closed\n"
            "                         dam and open dam of the middle outlet height)\n"
            "  --snapshot-times LIST  their instants in seconds, e.g. 0.6,1.0,5.0 (the nearest snapshots);\n"
            "                         auto (default): the arrival of the front at the dam section, the\n"
            "                         highest flow depth there, and the end of the run\n"
            "  --colour FIELD         RUN_DIR: colour the particles by speed (default), pressure or viscosity\n"
            "  --frames N             RUN_DIR: at most N snapshots drawn, evenly spread (default %d)\n"
            "  --no-figures           database, tables and report only\n"
            "  --keep-going           a 'done' case whose run files are damaged gets NULL metrics with the\n"
            "                         reason instead of stopping (exit status 0)\n"
            "  --uncertainty DB       print each metric with its numerical uncertainty band: DB holds the table\n"
            "                         gci of a convergence study (scripts/validate_flume.sh: Roache's grid\n"
            "                         convergence index per metric and case kind); the band of a case is that\n"
            "                         relative GCI scaled to the case's dx (as dx^p where the convergence is\n"
            "                         monotone), times |value|. Written to the table uncertainty, as\n"
            "                         \"value ± band\" in table2.md and report.md, as <metric>_band columns in\n"
            "                         table2.csv. A DB that is missing or has no valid table gci is bad input.\n"
            "                         Default: ROOT/results/conv_flume.db if it holds a table gci (unusable:\n"
            "                         a warning, no bands); none: no bands (./none for a file of that name)\n"
            "  --quiet                no progress messages\n"
            "  --version              print the code version and exit\n"
            "  --help                 this text\n"
            "\n"
            "exit status: 0 done, 1 runtime failure (an output could not be written, gnuplot failed),\n"
            "2 bad input (no or damaged database, unknown study, damaged run files, an unusable --uncertainty\n"
            "database; nothing is written).\n",
            usage_line, METRICS_SMOOTH_DEFAULT, POST_RUN_FRAMES_DEFAULT);
}

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && strcmp(s + a - b, suf) == 0;
}

static int is_dir(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

static int parse_colour(const char *s)
{
    for (int k = 0; post_colour_name[k]; k++)
        if (strcmp(s, post_colour_name[k]) == 0)
            return k;
    return -1;
}

/* dfsph-post RUN_DIR: the report of one run (post_run.c) */
static int run_report(const char *dir, const char *reports_opt, double smooth, int colour, int max_frames,
                      int figures, int quiet)
{
    char out[4200];
    if (reports_opt)
        snprintf(out, sizeof out, "%s", reports_opt);
    else
        snprintf(out, sizeof out, "%s/report", dir);
    struct post_run_options o = {out, smooth, (enum post_colour)colour, max_frames, 900, 12, figures, quiet};
    char msg[4600];
    int bad = 0;
    if (post_run_report(dir, &o, msg, sizeof msg, &bad) != 0) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        return bad ? EXIT_BADINPUT : EXIT_RUNTIME;
    }
    return 0;
}

/* a study argument as a database path: a path as it is, a name as results/NAME.db */
static void study_db_path(const char *arg, char *buf, size_t n)
{
    if (strchr(arg, '/') || ends_with(arg, ".db"))
        snprintf(buf, n, "%s", arg);
    else
        snprintf(buf, n, "results/%s.db", arg);
}

/* the stem of a database path: results/quick.db -> quick */
static void db_stem(const char *path, char *buf, size_t n)
{
    const char *b = strrchr(path, '/');
    snprintf(buf, n, "%s", b ? b + 1 : path);
    if (ends_with(buf, ".db"))
        buf[strlen(buf) - 3] = '\0';
}

/* dfsph-post --compare A B (post_compare.c) */
static int compare_report(const char *a, const char *b, const char *reports_opt, int figures, int quiet)
{
    if (!b) {
        fprintf(stderr, "dfsph-post: --compare needs two study databases (A B)\n");
        return EXIT_BADINPUT;
    }
    char pa[1100], pb[1100], sa[200], sb[200], out[1500];
    study_db_path(a, pa, sizeof pa);
    study_db_path(b, pb, sizeof pb);
    db_stem(pa, sa, sizeof sa);
    db_stem(pb, sb, sizeof sb);
    if (reports_opt)
        snprintf(out, sizeof out, "%s", reports_opt);
    else
        snprintf(out, sizeof out, "reports/compare_%s_vs_%s", sa, sb);
    char msg[4600];
    int bad = 0;
    if (post_compare(pa, pb, out, figures, quiet, msg, sizeof msg, &bad) != 0) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        return bad ? EXIT_BADINPUT : EXIT_RUNTIME;
    }
    return 0;
}

/* codes of the long options without a short form (above any character) */
enum {
    OPT_VERSION = 256,
    OPT_ROOT,
    OPT_TABLES,
    OPT_REPORTS,
    OPT_SMOOTH,
    OPT_SNAPSHOT_CASES,
    OPT_SNAPSHOT_TIMES,
    OPT_UNCERTAINTY,
    OPT_NO_FIGURES,
    OPT_KEEP_GOING,
    OPT_QUIET,
    OPT_COLOUR,
    OPT_FRAMES,
    OPT_COMPARE,
};

static const struct option longopts[] = {
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, OPT_VERSION},
    {"root", required_argument, NULL, OPT_ROOT},
    {"tables", required_argument, NULL, OPT_TABLES},
    {"reports", required_argument, NULL, OPT_REPORTS},
    {"smooth", required_argument, NULL, OPT_SMOOTH},
    {"snapshot-cases", required_argument, NULL, OPT_SNAPSHOT_CASES},
    {"snapshot-times", required_argument, NULL, OPT_SNAPSHOT_TIMES},
    {"uncertainty", required_argument, NULL, OPT_UNCERTAINTY},
    {"no-figures", no_argument, NULL, OPT_NO_FIGURES},
    {"keep-going", no_argument, NULL, OPT_KEEP_GOING},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {"colour", required_argument, NULL, OPT_COLOUR},
    {"color", required_argument, NULL, OPT_COLOUR},
    {"frames", required_argument, NULL, OPT_FRAMES},
    {"compare", no_argument, NULL, OPT_COMPARE},
    {NULL, 0, NULL, 0},
};

int main(int argc, char **argv)
{
    const char *study_arg = NULL, *root_opt = NULL, *tables_opt = NULL, *reports_opt = NULL;
    const char *snap_cases = NULL, *snap_times = "auto", *unc_opt = NULL, *study_b = NULL;
    double smooth = METRICS_SMOOTH_DEFAULT;
    int figures = 1, keep_going = 0, quiet = 0, colour = COLOUR_SPEED, max_frames = POST_RUN_FRAMES_DEFAULT;
    int compare = 0;
    struct cli cl;
    cli_init(&cl, argc, argv, "h", longopts);
    for (int r; (r = cli_next(&cl)) != CLI_END;) {
        const char *a = cl.opt, *val = cl.arg;
        switch (r) {
        case 'h':
            usage(stdout);
            return 0;
        case OPT_VERSION:
            printf("dfsph-post %s\n", dfsph_version);
            return 0;
        case OPT_ROOT:
            root_opt = val;
            break;
        case OPT_TABLES:
            tables_opt = val;
            break;
        case OPT_REPORTS:
            reports_opt = val;
            break;
        case OPT_SMOOTH: {
            char *end;
            smooth = strtod(val, &end);
            if (*end || !(smooth > 0) || !isfinite(smooth)) {
                fprintf(stderr, "dfsph-post: --smooth %s: a window in seconds > 0 is needed\n", val);
                return EXIT_BADINPUT;
            }
            break;
        }
        case OPT_SNAPSHOT_CASES:
            snap_cases = val;
            break;
        case OPT_SNAPSHOT_TIMES:
            snap_times = val;
            if (strcmp(snap_times, "auto") != 0) {
                int ok = 1, cnt = 0;
                for (const char *p = snap_times; *p && ok;) {
                    char *end;
                    double v = strtod(p, &end);
                    ok = end != p && v >= 0 && isfinite(v) && (*end == ',' || *end == '\0');
                    cnt++;
                    p = *end ? end + 1 : end;
                }
                if (!ok || cnt > 8) {
                    fprintf(stderr, "dfsph-post: --snapshot-times %s: up to 8 times in seconds, comma-separated, "
                                    "or auto\n",
                            snap_times);
                    return EXIT_BADINPUT;
                }
            }
            break;
        case OPT_UNCERTAINTY:
            unc_opt = val;
            if (!unc_opt[0]) {
                fprintf(stderr, "dfsph-post: --uncertainty needs a database (or none)\n");
                return EXIT_BADINPUT;
            }
            break;
        case OPT_NO_FIGURES:
            figures = 0;
            break;
        case OPT_KEEP_GOING:
            keep_going = 1;
            break;
        case OPT_QUIET:
            quiet = 1;
            break;
        case OPT_COLOUR:
            colour = parse_colour(val);
            if (colour < 0) {
                fprintf(stderr, "dfsph-post: --colour %s: one of speed, pressure, viscosity\n", val);
                return EXIT_BADINPUT;
            }
            break;
        case OPT_FRAMES: {
            char *end;
            long v = strtol(val, &end, 10);
            if (*end || end == val || v < 1 || v > 10000) {
                fprintf(stderr, "dfsph-post: --frames %s: a whole number from 1 to 10000\n", val);
                return EXIT_BADINPUT;
            }
            max_frames = (int)v;
            break;
        }
        case OPT_COMPARE:
            compare = 1;
            break;
        case CLI_OPERAND:
            if (!study_arg) {
                study_arg = val;
            } else if (compare && !study_b) {
                study_b = val;
            } else {
                fprintf(stderr, "dfsph-post: one study at a time (%s and %s)\n", study_arg, val);
                return EXIT_BADINPUT;
            }
            break;
        case CLI_MISSING:
            fprintf(stderr, "dfsph-post: option %s needs a value\n", a);
            return EXIT_BADINPUT;
        case CLI_EXTRA:
            fprintf(stderr, "dfsph-post: %s: %s (see --help)\n", cli_problem(r), a);
            return EXIT_BADINPUT;
        default: /* CLI_UNKNOWN */
            fprintf(stderr, "dfsph-post: unknown option %s (see --help)\n", a);
            return EXIT_BADINPUT;
        }
    }
    if (!study_arg) {
        if (argc < 2)
            cli_usage_short("dfsph-post", usage_line);
        else
            fprintf(stderr, "dfsph-post: no STUDY given\n(see dfsph-post --help)\n");
        return EXIT_BADINPUT;
    }
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* our messages name the file and what is wrong */
    if (compare)
        return compare_report(study_arg, study_b, reports_opt, figures, quiet);
    if (is_dir(study_arg))
        return run_report(study_arg, reports_opt, smooth, colour, max_frames, figures, quiet);

    /* the database and the project root (paths are bounded, so that derived paths fit) */
    const char *paths[] = {study_arg, root_opt, tables_opt, reports_opt, unc_opt};
    for (size_t k = 0; k < sizeof paths / sizeof paths[0]; k++)
        if (paths[k] && strlen(paths[k]) > 1000) {
            fprintf(stderr, "dfsph-post: path too long (over 1000 characters): %.60s...\n", paths[k]);
            return EXIT_BADINPUT;
        }
    char db_path[2300], root[1100];
    if (strchr(study_arg, '/') || ends_with(study_arg, ".db")) {
        snprintf(db_path, sizeof db_path, "%s", study_arg);
        char dir[1010];
        snprintf(dir, sizeof dir, "%s", study_arg);
        char *slash = strrchr(dir, '/');
        if (slash)
            *slash = '\0';
        else
            snprintf(dir, sizeof dir, ".");
        if (root_opt) {
            snprintf(root, sizeof root, "%s", root_opt);
        } else { /* the folder above the database's folder: results/<study>.db -> . */
            char *up = strrchr(dir, '/');
            if (up == dir)
                snprintf(root, sizeof root, "/");
            else if (up)
                snprintf(root, sizeof root, "%.*s", (int)(up - dir), dir);
            else if (strcmp(dir, ".") == 0)
                snprintf(root, sizeof root, "..");
            else
                snprintf(root, sizeof root, ".");
        }
    } else {
        snprintf(root, sizeof root, "%s", root_opt ? root_opt : ".");
        snprintf(db_path, sizeof db_path, "%s/results/%s.db", root, study_arg);
    }
    if (access(db_path, F_OK) != 0) {
        if (strchr(study_arg, '/') || ends_with(study_arg, ".db"))
            fprintf(stderr, "dfsph-post: %s: no such study database (dfsph-sweep creates it)\n", db_path);
        else
            fprintf(stderr, "dfsph-post: unknown study '%s': no %s (dfsph-sweep creates it)\n", study_arg, db_path);
        return EXIT_BADINPUT;
    }

    char msg[8192];
    int io_error = 0;
    struct sqlite3 *db = post_db_open(db_path, msg, sizeof msg, &io_error);
    if (!db) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        return io_error ? EXIT_RUNTIME : EXIT_BADINPUT;
    }
    struct post_study st = {0};
    st.smooth = smooth;
    if (post_db_read(db, &st, msg, sizeof msg)) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        post_study_free(&st);
        sqlite3_close(db);
        return EXIT_BADINPUT;
    }

    /* every case: its configuration, and the results of the finished ones */
    int bad = 0;
    for (int i = 0; i < st.n; i++) {
        struct post_case *c = &st.c[i];
        char origin[2400];
        snprintf(origin, sizeof origin, "%s: cases '%s' column config", db_path, c->id);
        if (post_case_resolve(c, c->config, origin, msg, sizeof msg)) {
            fprintf(stderr, "dfsph-post: %s\n", msg);
            bad++;
            continue;
        }
        /* the database's own columns, where set, must agree with the configuration */
        if ((isfinite(c->db_theta) && fabs(c->db_theta - c->theta_deg) > 1e-9) ||
            (c->db_kind && strcmp(c->db_kind, post_kind_name(c->kind)) != 0) ||
            (isfinite(c->db_hc) && c->kind != KIND_FREE && fabs(c->db_hc - c->hc_m) > 1e-9)) {
            char db_hc[32], cf_hc[64];
            if (isfinite(c->db_hc))
                snprintf(db_hc, sizeof db_hc, "%g", c->db_hc);
            else
                snprintf(db_hc, sizeof db_hc, "NULL");
            if (c->kind == KIND_FREE)
                snprintf(cf_hc, sizeof cf_hc, "no barrier");
            else
                snprintf(cf_hc, sizeof cf_hc, "Hc = %g m", c->hc_m);
            fprintf(stderr,
                    "dfsph-post: %s: case '%s': the columns theta_deg = %g, hc_m = %s, kind = %s disagree with its "
                    "config (theta = %g deg, %s, %s)\n",
                    db_path, c->id, c->db_theta, db_hc, c->db_kind ? c->db_kind : "NULL", c->theta_deg,
                    post_kind_name(c->kind), cf_hc);
            bad++;
            continue;
        }
        if (strcmp(c->status, "done") != 0)
            continue;
        if (post_case_load(c, root, msg, sizeof msg)) {
            if (keep_going) {
                fprintf(stderr, "dfsph-post: warning: case '%s': %s (its metrics are NULL)\n", c->id, msg);
                c->load_error = strdup(msg);
            } else {
                fprintf(stderr, "dfsph-post: case '%s': %s\n", c->id, msg);
                bad++;
            }
        }
    }
    if (bad) {
        fprintf(stderr, "dfsph-post: %d case(s) with bad input: nothing written%s\n", bad,
                keep_going ? "" : " (--keep-going treats damaged run files as missing results)");
        post_study_free(&st);
        sqlite3_close(db);
        return EXIT_BADINPUT;
    }

    /* the uncertainty bands' database: read (and refused) before anything is written */
    char unc_path[1200], unc_why[1400] = "";
    if (unc_opt && strcmp(unc_opt, "none") == 0) {
        snprintf(unc_why, sizeof unc_why, "--uncertainty none");
    } else if (unc_opt) {
        int no_table;
        if (post_unc_read(&st.unc, unc_opt, msg, sizeof msg, &no_table)) {
            fprintf(stderr, "dfsph-post: --uncertainty: %s: nothing written\n", msg);
            post_study_free(&st);
            sqlite3_close(db);
            return EXIT_BADINPUT;
        }
    } else {
        snprintf(unc_path, sizeof unc_path, "%s/results/conv_flume.db", root);
        int no_table = 0;
        if (access(unc_path, F_OK) != 0) {
            snprintf(unc_why, sizeof unc_why, "no %s", unc_path);
        } else if (post_unc_read(&st.unc, unc_path, msg, sizeof msg, &no_table)) {
            if (!no_table)
                fprintf(stderr,
                        "dfsph-post: warning: %s: the default uncertainty database is unusable, no bands "
                        "(--uncertainty none skips it)\n",
                        msg);
            snprintf(unc_why, sizeof unc_why, "%s %s", unc_path,
                     no_table ? "holds no table gci" : "is unusable");
        }
    }

    post_compute(&st);
    post_unc_compute(&st);

    char tables_dir[1300], reports_dir[1300];
    if (tables_opt)
        snprintf(tables_dir, sizeof tables_dir, "%s", tables_opt);
    else
        snprintf(tables_dir, sizeof tables_dir, "%s/results/%s", root, st.name);
    if (reports_opt)
        snprintf(reports_dir, sizeof reports_dir, "%s", reports_opt);
    else
        snprintf(reports_dir, sizeof reports_dir, "%s/reports/%s", root, st.name);

    int rc = 0;
    struct table t2 = {0};
    if (post_db_write(db, &st, msg, sizeof msg) || post_db_table2(db, &t2, msg, sizeof msg) ||
        post_db_table2_bands(db, &t2, msg, sizeof msg) || post_tables_write(&t2, tables_dir, msg, sizeof msg)) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        rc = EXIT_RUNTIME;
    }
    struct figure_list *figs = calloc(1, sizeof *figs);
    if (rc == 0 && figures) {
        if (post_mkdir_p(reports_dir) != 0) {
            fprintf(stderr, "dfsph-post: %s: cannot create the folder\n", reports_dir);
            rc = EXIT_RUNTIME;
        } else {
            char study_snaps[1024];
            if (!snap_cases)
                post_snapshot_cases(&st, root, study_snaps, sizeof study_snaps);
            struct plot_options po = {reports_dir, root, snap_cases ? snap_cases : study_snaps, snap_times, quiet};
            if (plot_all(&st, &po, figs, msg, sizeof msg)) {
                fprintf(stderr, "dfsph-post: figures: %s\n", msg);
                rc = EXIT_RUNTIME;
            }
        }
    }
    if (t2.ncol) {
        struct report_options ro = {reports_dir, db_path, tables_dir, figures};
        if (post_report_write(&st, &t2, figs, &ro, msg, sizeof msg)) {
            fprintf(stderr, "dfsph-post: %s\n", msg);
            rc = EXIT_RUNTIME;
        }
    }
    if (!quiet && rc == 0) {
        int done = 0, made = 0;
        for (int i = 0; i < st.n; i++)
            done += st.c[i].has_results;
        for (int k = 0; k < figs->n; k++)
            made += figs->f[k].made;
        char unc[1600];
        if (st.unc.path)
            snprintf(unc, sizeof unc, "%d uncertainty bands from %s (table gci)", st.unc.n_band, st.unc.path);
        else
            snprintf(unc, sizeof unc, "no uncertainty bands (%s)", unc_why);
        fprintf(stderr,
                "dfsph-post: study '%s': %d cases (%d with results); metrics in %s (tables metrics, fits, view "
                "table2); %s/table2.csv, table2.md; %d figures and report.md in %s; %s\n",
                st.name, st.n, done, db_path, tables_dir, made, reports_dir, unc);
    }
    free(figs);
    post_table_free(&t2);
    post_study_free(&st);
    if (rc == 0 && post_db_checkpoint(db, msg, sizeof msg) != 0) {
        fprintf(stderr, "dfsph-post: %s\n", msg);
        rc = EXIT_RUNTIME;
    }
    sqlite3_close(db);
    return rc;
}
