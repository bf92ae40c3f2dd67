/*
 * sweep_init.c -- `dfsph-sweep plan` and `dfsph-sweep init`: a study file's case
 * matrix, resolved case by case with `dfsph-solve SCENE --print-config --set ...`,
 * into the cases table.
 *
 * init is idempotent: a case whose overrides and resolved configuration are those
 * in the database is left alone. A case whose overrides changed but resolve to the
 * same configuration (a default written out in the study file, a key moved from one
 * level to another) keeps its status and runs: `run` starts the solver on the stored
 * configuration, never on the overrides, so only the overrides column is updated.
 * New cases are added; cases the study no longer
 * produces are reported and kept (in_study = 0, never run). A case whose
 * configuration would change (another preset, an edited study or scene) is
 * refused, with nothing written, unless --force: then it is reset to pending and
 * its run directory is moved aside to <run_dir>.superseded.N (kept, not deleted).
 * A case the solver refuses (exit 2) is recorded as failed with the solver's
 * message and exit_code 2, and the others go on: that is a property of the case,
 * not of the study file (but if the solver refuses every case, the study is wrong:
 * exit 2, nothing written). All checks are done before the one transaction that
 * writes, so a refused init leaves the database as it was.
 */
#include <errno.h>
#include <libconfig.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "db.h"
#include "study.h"
#include "sweep.h"
#include "sweep_util.h"

/* A case of the study with what the solver said about it. */
struct resolved {
    struct study_case *c;
    char *overrides;
    char *config; /* "" if refused */
    char *error;  /* the solver's message if refused, else NULL */
    int has_end;
    double end_time;
};

/* A row of the database before init. */
struct existing {
    char *id, *overrides, *config, *status, *run_dir, *host, *boot_id, *axes, *kind;
    int attempts, in_study, seq, has_theta, has_hc;
    double theta_deg, hc_m;
    long driver_pid;
    long long driver_start;
    int matched;
};

static int load_study(const struct sweep_opts *o, const char *arg, struct sweep_paths *p, struct study *s)
{
    if (sweep_paths(o, arg, 1, p))
        return -1;
    char err[1500];
    if (study_load(p->study_file, s, err, sizeof err)) {
        fprintf(stderr, "dfsph-sweep: %s\n", err);
        study_free(s);
        return -1;
    }
    return 0;
}

static void print_case_line(const struct study_case *c)
{
    char th[32] = "-", hc[32] = "-";
    if (c->has_theta)
        fmt_double(c->theta_deg, th, sizeof th);
    if (c->has_hc)
        fmt_double(c->hc_m, hc, sizeof hc);
    printf("%-12s %-9s %-7s %-7s", c->id, th, hc, c->kind ? c->kind : "-");
    for (int i = 0; i < c->n_set; i++)
        printf(" %s", c->set[i]);
    printf("\n");
}

int sweep_plan(const struct sweep_opts *o, const char *arg, const char *preset)
{
    struct sweep_paths p;
    struct study s;
    if (load_study(o, arg, &p, &s))
        return SWEEP_EXIT_INPUT;
    const char *use = preset ? preset : s.default_preset;
    struct study_case *cases;
    int n;
    char err[1500];
    if (study_expand(&s, use, &cases, &n, err, sizeof err)) {
        fprintf(stderr, "dfsph-sweep: %s\n", err);
        study_free(&s);
        return SWEEP_EXIT_INPUT;
    }
    printf("study %s (%s): scene %s, preset %s, %d cases; database %s\n", s.name, s.path, s.scene,
           use && use[0] ? use : "(none)", n, p.db);
    printf("%-12s %-9s %-7s %-7s %s\n", "id", "theta_deg", "hc_m", "kind", "overrides (in order)");
    for (int i = 0; i < n; i++)
        print_case_line(&cases[i]);
    study_cases_free(cases, n);
    study_free(&s);
    return SWEEP_EXIT_OK;
}

/* time.end of a resolved configuration. */
static int config_end_time(const char *text, double *v)
{
    config_t c;
    config_init(&c);
    int ok = config_read_string(&c, text) == CONFIG_TRUE && config_lookup_float(&c, "time.end", v) == CONFIG_TRUE;
    config_destroy(&c);
    return ok ? 0 : -1;
}

/* The first lines of a solver's message, without trailing newlines. */
static char *first_lines(const char *text, int max_lines)
{
    struct strbuf b = {0};
    int lines = 0;
    for (const char *p = text; *p && lines < max_lines;) {
        size_t len = strcspn(p, "\n");
        if (len > 0) {
            if (b.len)
                sb_add(&b, " | ");
            char *line = xrealloc(NULL, len + 1);
            memcpy(line, p, len);
            line[len] = '\0';
            sb_add(&b, line);
            free(line);
            lines++;
        }
        p += len + (p[len] == '\n');
    }
    return sb_take(&b);
}

/* Resolve one case; -1 if the solver could not be run at all (not the case's fault). */
static int resolve_case(const struct sweep_opts *o, const struct study *s, struct resolved *r)
{
    int argc = 0;
    char **argv = xrealloc(NULL, sizeof *argv * (size_t)(2 * r->c->n_set + 5));
    argv[argc++] = (char *)o->solver;
    argv[argc++] = s->scene;
    argv[argc++] = "--print-config";
    for (int i = 0; i < r->c->n_set; i++) {
        argv[argc++] = "--set";
        argv[argc++] = r->c->set[i];
    }
    argv[argc] = NULL;
    char *out = NULL, *err = NULL;
    int status = 0;
    int rc = run_capture(argv, &out, &err, &status);
    free(argv);
    if (rc != 0) {
        fprintf(stderr, "dfsph-sweep: cannot run %s: %s\n", o->solver, strerror(errno));
        return -1;
    }
    r->overrides = study_case_overrides(r->c);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && out[0]) {
        r->config = out;
        r->has_end = config_end_time(out, &r->end_time) == 0;
        free(err);
        return 0;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) {
        r->config = xstrdup("");
        r->error = first_lines(err, 2);
        if (!r->error[0]) {
            free(r->error);
            r->error = xstrdup("dfsph-solve --print-config: exit 2");
        }
        free(out);
        free(err);
        return 0;
    }
    char how[100];
    describe_wait_status(status, how, sizeof how);
    fprintf(stderr, "dfsph-sweep: %s %s --print-config (case %s): %s\n%s", o->solver, s->scene, r->c->id, how,
            err);
    free(out);
    free(err);
    return -1;
}

static void existing_free(struct existing *e, int n)
{
    for (int i = 0; i < n; i++) {
        free(e[i].id);
        free(e[i].overrides);
        free(e[i].config);
        free(e[i].status);
        free(e[i].run_dir);
        free(e[i].host);
        free(e[i].boot_id);
        free(e[i].axes);
        free(e[i].kind);
    }
    free(e);
}

static int load_existing(struct db *d, struct existing **out, int *n_out)
{
    *out = NULL;
    *n_out = 0;
    sqlite3_stmt *st = db_query(d,
                                "SELECT id, overrides, config, status, run_dir, host, boot_id, attempts, in_study, "
                                "driver_pid, driver_start, axes, kind, theta_deg, hc_m, seq FROM cases ORDER BY seq",
                                "");
    if (!st)
        return -1;
    struct existing *e = NULL;
    int n = 0, rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        e = xrealloc(e, sizeof *e * (size_t)(n + 1));
        struct existing *x = &e[n++];
        memset(x, 0, sizeof *x);
        x->id = db_col_text(st, 0);
        x->overrides = db_col_text(st, 1);
        x->config = db_col_text(st, 2);
        x->status = db_col_text(st, 3);
        x->run_dir = db_col_text(st, 4);
        x->host = db_col_text(st, 5);
        x->boot_id = db_col_text(st, 6);
        x->attempts = sqlite3_column_int(st, 7);
        x->in_study = sqlite3_column_int(st, 8);
        x->driver_pid = (long)sqlite3_column_int64(st, 9);
        x->driver_start = db_col_is_null(st, 10) ? -1 : sqlite3_column_int64(st, 10);
        x->axes = db_col_text(st, 11);
        x->kind = db_col_text_or_null(st, 12);
        x->has_theta = !db_col_is_null(st, 13);
        x->theta_deg = sqlite3_column_double(st, 13);
        x->has_hc = !db_col_is_null(st, 14);
        x->hc_m = sqlite3_column_double(st, 14);
        x->seq = sqlite3_column_int(st, 15);
    }
    sqlite3_finalize(st);
    *out = e;
    *n_out = n;
    if (rc != SQLITE_DONE) {
        snprintf(d->err, sizeof d->err, "%s: reading cases: %s", d->path, sqlite3_errmsg(d->h));
        return -1;
    }
    return 0;
}

/* "old line -> new line" of the first line where a and b differ. */
static void first_difference(const char *a, const char *b, char *buf, size_t n)
{
    while (*a || *b) {
        size_t la = strcspn(a, "\n"), lb = strcspn(b, "\n");
        if (la != lb || strncmp(a, b, la) != 0) {
            snprintf(buf, n, "'%.*s' -> '%.*s'", (int)(la > 120 ? 120 : la), a, (int)(lb > 120 ? 120 : lb), b);
            return;
        }
        a += la + (a[la] == '\n');
        b += lb + (b[lb] == '\n');
    }
    snprintf(buf, n, "(no difference)");
}

/* A case refused by the solver at init (failed, never started) may be re-resolved freely. */
static int refused_at_init(const struct existing *x)
{
    return strcmp(x->status, "failed") == 0 && x->attempts == 0 && x->config[0] == '\0';
}

static int same_columns(const struct existing *x, const struct study_case *c, int seq)
{
    return x->seq == seq && x->in_study == 1 && strcmp(x->axes, c->axes) == 0 && x->has_theta == c->has_theta &&
           (!c->has_theta || x->theta_deg == c->theta_deg) && x->has_hc == c->has_hc &&
           (!c->has_hc || x->hc_m == c->hc_m) && !x->kind == !c->kind && (!c->kind || strcmp(x->kind, c->kind) == 0);
}

/* Move a run directory aside: <dir>.superseded.N. 0 (also when there is none) or -1. */
static int move_aside(const char *dir, char *moved, size_t n)
{
    moved[0] = '\0';
    if (!path_exists(dir))
        return 0;
    for (int k = 1; k < 1000; k++) {
        snprintf(moved, n, "%s.superseded.%d", dir, k);
        if (!path_exists(moved))
            return rename(dir, moved);
    }
    errno = EEXIST;
    return -1;
}

static int write_case(struct db *d, const struct resolved *r, int seq, const char *preset, const char *run_dir,
                      int insert)
{
    const struct study_case *c = r->c;
    char now[32];
    iso_now(now, sizeof now);
    const char *status = r->error ? "failed" : "pending";
    if (insert)
        return db_exec(d,
                       "INSERT INTO cases (id, theta_deg, hc_m, kind, axes, overrides, config, status, attempts, "
                       "run_dir, exit_code, error, end_time, seq, in_study, preset, updated_at) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, 0, ?, ?, ?, ?, ?, 1, ?, ?)",
                       "tDDttttttItDitt", c->id, c->has_theta, c->theta_deg, c->has_hc, c->hc_m, c->kind, c->axes,
                       r->overrides, r->config, status, run_dir, r->error != NULL, (long long)2, r->error, r->has_end,
                       r->end_time, (long long)seq, preset, now);
    /* a reset: everything an earlier configuration left is cleared */
    if (db_exec(d, "DELETE FROM attempts WHERE case_id = ?", "t", c->id))
        return -1;
    return db_exec(d,
                   "UPDATE cases SET theta_deg = ?, hc_m = ?, kind = ?, axes = ?, overrides = ?, config = ?, "
                   "status = ?, attempts = 0, failures = 0, pid = NULL, host = NULL, started_at = NULL, "
                   "finished_at = NULL, wall_s = NULL, exit_code = ?, error = ?, sim_time = NULL, end_time = ?, "
                   "seq = ?, in_study = 1, preset = ?, driver_pid = NULL, driver_start = NULL, boot_id = NULL, "
                   "updated_at = ? WHERE id = ?",
                   "DDtttttItDittt", c->has_theta, c->theta_deg, c->has_hc, c->hc_m, c->kind, c->axes, r->overrides,
                   r->config, status, r->error != NULL, (long long)2, r->error, r->has_end, r->end_time,
                   (long long)seq, preset, now, c->id);
}

static int read_study_row(struct db *d, char **preset, char **file)
{
    *preset = *file = NULL;
    sqlite3_stmt *st = db_query(d, "SELECT preset, study_file FROM study", "");
    if (!st)
        return -1;
    if (sqlite3_step(st) == SQLITE_ROW) {
        *preset = db_col_text(st, 0);
        *file = db_col_text(st, 1);
    }
    sqlite3_finalize(st);
    return 0;
}

/* Another preset than the database's: refused unless --force (1 if refused, message printed). */
static int preset_refused(const struct sweep_opts *o, const struct sweep_paths *p, const struct study *s,
                          const char *stored, const char *preset)
{
    if (!stored || strcmp(stored, preset) == 0 || o->force)
        return 0;
    fprintf(stderr,
            "dfsph-sweep: %s was initialised with preset '%s'; preset '%s' would change the configuration of its "
            "cases.\nNothing was changed. Use `init %s %s` to go on with it, or add --force to reset the changed "
            "cases (their run directories are moved aside, not deleted).\n",
            p->db, stored, preset, s->name, stored[0] ? stored : "''");
    return 1;
}

/* What init reports it did. */
struct init_counts {
    int new_cases, same, updated, reset, refused, relabelled, restated, removed;
};

/* The state of one `init`: the study and its resolved cases, the database and what it
 * held; sweep_init frees it all in one place (init_free). */
struct init {
    const struct sweep_opts *o;
    struct sweep_paths p;
    struct study s;
    struct db *d;                        /* NULL until opened (a new database: once the cases resolved) */
    char *stored_preset, *stored_file;   /* the study row, NULL if none */
    char *preset;                        /* the preset in use ("" if the study has none) */
    struct study_case *cases;            /* the study's cases, in study order */
    struct resolved *res;                /* what the solver said about each */
    int n;
    struct existing *ex;                 /* the cases table, read in the transaction */
    int n_ex;
    char now[32];                        /* the transaction's time stamp */
    struct init_counts count;
    struct strbuf moved_report, removed; /* the lines of the report on reset and removed cases */
};

/* a step's answer when it went well and init goes on (an exit status otherwise) */
#define INIT_GO_ON (-1)

static void init_free(struct init *in)
{
    if (in->res)
        for (int i = 0; i < in->n; i++) {
            free(in->res[i].overrides);
            free(in->res[i].config);
            free(in->res[i].error);
        }
    free(in->res);
    study_cases_free(in->cases, in->n);
    existing_free(in->ex, in->n_ex);
    free(in->stored_preset);
    free(in->stored_file);
    free(in->preset);
    free(sb_take(&in->moved_report));
    free(sb_take(&in->removed));
    db_close(in->d);
    study_free(&in->s);
}

/* The preset: the argument, else the database's, else the study's default; then the
 * study's cases for it. A preset other than the database's is refused here already
 * (unless --force), before the slow resolution of every case. */
static int choose_preset(struct init *in, const char *preset_arg)
{
    if (path_exists(in->p.db)) {
        if (db_open(in->p.db, 1, &in->d)) { /* 1: an empty file left by a failed init is new */
            fprintf(stderr, "dfsph-sweep: %s\n", in->d->err);
            return SWEEP_EXIT_RUNTIME;
        }
        if (read_study_row(in->d, &in->stored_preset, &in->stored_file)) {
            fprintf(stderr, "dfsph-sweep: %s\n", in->d->err);
            return SWEEP_EXIT_RUNTIME;
        }
    }
    const struct study *s = &in->s;
    const char *chosen = preset_arg ? preset_arg : in->stored_preset ? in->stored_preset : s->default_preset;
    if (!chosen && s->n_presets > 0) {
        char names[300];
        study_preset_names(s, names, sizeof names);
        fprintf(stderr, "dfsph-sweep: %s:%d: key 'presets': give a preset: dfsph-sweep init %s PRESET (%s)\n",
                s->path, s->presets_line, s->name, names);
        return SWEEP_EXIT_INPUT;
    }
    in->preset = xstrdup(chosen ? chosen : "");
    char err[1500];
    if (study_expand(&in->s, in->preset, &in->cases, &in->n, err, sizeof err)) {
        fprintf(stderr, "dfsph-sweep: %s\n", err);
        return SWEEP_EXIT_INPUT;
    }
    if (preset_refused(in->o, &in->p, s, in->stored_preset, in->preset))
        return SWEEP_EXIT_INPUT;
    return INIT_GO_ON;
}

/* Every case resolved by the solver (slow: before the transaction). If the solver
 * refuses every case, that is a mistake of the study (or preset), not of its cases. */
static int resolve_cases(struct init *in)
{
    in->res = xrealloc(NULL, sizeof *in->res * (size_t)in->n);
    memset(in->res, 0, sizeof *in->res * (size_t)in->n);
    for (int i = 0; i < in->n; i++) {
        in->res[i].c = &in->cases[i];
        if (resolve_case(in->o, &in->s, &in->res[i]))
            return SWEEP_EXIT_RUNTIME;
    }
    int n_bad = 0;
    for (int i = 0; i < in->n; i++)
        n_bad += in->res[i].error != NULL;
    if (n_bad == in->n) {
        fprintf(stderr, "dfsph-sweep: %s: the solver refuses every case (nothing was written); %s:\n  %s\n",
                in->s.path, in->n > 1 ? "the first" : "it says", in->res[0].error);
        return SWEEP_EXIT_INPUT;
    }
    return INIT_GO_ON;
}

/* The database, created with its folder if it did not exist. */
static int open_database(struct init *in)
{
    if (in->d)
        return INIT_GO_ON;
    if (file_mkdir_p(in->o->results) != 0) {
        fprintf(stderr, "dfsph-sweep: cannot create %s: %s\n", in->o->results, strerror(errno));
        return SWEEP_EXIT_RUNTIME;
    }
    if (db_open(in->p.db, 1, &in->d)) {
        fprintf(stderr, "dfsph-sweep: %s\n", in->d->err);
        return SWEEP_EXIT_RUNTIME;
    }
    return INIT_GO_ON;
}

/* The database's row of a case, NULL if it has none. */
static struct existing *find_existing(struct init *in, const char *id)
{
    for (int k = 0; k < in->n_ex; k++)
        if (strcmp(in->ex[k].id, id) == 0)
            return &in->ex[k];
    return NULL;
}

/* Case i, whose row is x, would change: counted in *n_busy if a live driver runs it
 * (never changed under it), in *n_refuse (with the first difference told) if not
 * --force. */
static void check_changed_case(struct init *in, int i, const struct existing *x, const struct proc_ident *me,
                               int *n_busy, int *n_refuse)
{
    const struct resolved *r = &in->res[i];
    enum run_owner w = OWNER_GONE;
    if (strcmp(x->status, "running") == 0)
        w = run_owner(me, x->host, x->boot_id, x->driver_pid, x->driver_start, x->run_dir);
    if (w != OWNER_GONE) {
        fprintf(stderr, "dfsph-sweep: case %s is running (host %s, %s); stop the sweep before "
                        "changing it\n", x->id, x->host, run_owner_name(w));
        (*n_busy)++;
        return;
    }
    if (in->o->force)
        return;
    char diff[400];
    int ov = strcmp(x->overrides, r->overrides) != 0;
    if (ov)
        first_difference(x->overrides, r->overrides, diff, sizeof diff);
    else
        first_difference(x->config, r->config, diff, sizeof diff);
    if (*n_refuse == 0)
        fprintf(stderr, "dfsph-sweep: %s: the configuration of these cases would change:\n", in->p.db);
    fprintf(stderr, "  %-12s %s (%s, %d attempts): %s\n", x->id, ov ? "overrides" : "resolved configuration",
            x->status, x->attempts, diff);
    (*n_refuse)++;
}

/* Every case against the database's rows (each row found is marked matched): 0 if
 * init may write, -1 if a case would change under a live driver, or without --force
 * (each such case told). */
static int check_changes(struct init *in)
{
    struct proc_ident me;
    proc_self(&me);
    int n_refuse = 0, n_busy = 0;
    for (int i = 0; i < in->n; i++) {
        struct existing *x = find_existing(in, in->cases[i].id);
        if (!x)
            continue;
        x->matched = 1;
        /* the same resolved configuration: the same run, whatever the overrides say */
        if (strcmp(x->config, in->res[i].config) == 0 || refused_at_init(x))
            continue;
        check_changed_case(in, i, x, &me, &n_busy, &n_refuse);
    }
    if (n_refuse)
        fprintf(stderr, "Nothing was changed. Add --force to reset these cases (their run directories are "
                        "moved aside, not deleted).\n");
    return n_busy || n_refuse ? -1 : 0;
}

/* The study's stem box (study.h), one row of table study_stem or none: created here,
 * not with the schema, so that a database of an earlier init gains it (dfsph-post
 * reads neither). */
static int write_stem_row(struct init *in)
{
    const struct study *s = &in->s;
    if (db_exec(in->d,
                "CREATE TABLE IF NOT EXISTS study_stem (\n"
                "  x0 REAL NOT NULL, x1 REAL NOT NULL, -- the box of stem.box, m: the cases differ only inside it\n"
                "  y0 REAL NOT NULL, y1 REAL NOT NULL) -- (solver/stem.h)",
                "") ||
        db_exec(in->d, "DELETE FROM study_stem", ""))
        return -1;
    return s->has_stem ? db_exec(in->d, "INSERT INTO study_stem (x0, x1, y0, y1) VALUES (?, ?, ?, ?)", "dddd",
                                 s->stem_box[0], s->stem_box[1], s->stem_box[2], s->stem_box[3])
                       : 0;
}

/* The study row: inserted by the first init, restated when the study file, scene or
 * preset changed. */
static int write_study_row(struct init *in)
{
    const struct study *s = &in->s;
    if (write_stem_row(in))
        return -1;
    if (!in->stored_preset)
        return db_exec(in->d,
                       "INSERT INTO study (name, study_file, base_scene, preset, created_at) VALUES (?, ?, ?, ?, ?)",
                       "ttttt", s->name, s->path, s->scene, in->preset, in->now);
    return db_exec(in->d,
                   "UPDATE study SET study_file = ?, base_scene = ?, preset = ? WHERE study_file IS NOT ? OR "
                   "base_scene IS NOT ? OR preset IS NOT ?",
                   "tttttt", s->path, s->scene, in->preset, s->path, s->scene, in->preset);
}

/* Case i whose resolved configuration is that of its row x: the run is kept; only the
 * overrides and the columns are restated where they changed. */
static int restate_same_case(struct init *in, int i, const struct existing *x)
{
    const struct study_case *c = &in->cases[i];
    const struct resolved *r = &in->res[i];
    if (strcmp(x->overrides, r->overrides) != 0) {
        if (db_exec(in->d, "UPDATE cases SET overrides = ?, updated_at = ? WHERE id = ?", "ttt", r->overrides,
                    in->now, c->id))
            return -1;
        in->count.restated++;
    }
    if (!same_columns(x, c, i)) {
        if (db_exec(in->d,
                    "UPDATE cases SET theta_deg = ?, hc_m = ?, kind = ?, axes = ?, seq = ?, in_study = 1, "
                    "updated_at = ? WHERE id = ?",
                    "DDttitt", c->has_theta, c->theta_deg, c->has_hc, c->hc_m, c->kind, c->axes, (long long)i,
                    in->now, c->id))
            return -1;
        in->count.relabelled++;
    }
    in->count.same++;
    return 0;
}

/* Case i into the cases table: new, kept, or reset (a case refused at init before is
 * re-resolved freely; any other changed case only gets here with --force, and its run
 * directory is moved aside first). 0, or -1 on a database or file system error. */
static int write_one_case(struct init *in, int i)
{
    const struct existing *x = find_existing(in, in->cases[i].id);
    if (in->res[i].error)
        in->count.refused++;
    if (!x) {
        char run_dir[4400];
        snprintf(run_dir, sizeof run_dir, "%s/%s", in->p.runs, in->cases[i].id);
        if (write_case(in->d, &in->res[i], i, in->preset, run_dir, 1))
            return -1;
        in->count.new_cases++;
        return 0;
    }
    if (strcmp(x->config, in->res[i].config) == 0)
        return restate_same_case(in, i, x);
    if (!refused_at_init(x)) {
        char moved[4500];
        if (move_aside(x->run_dir, moved, sizeof moved) != 0) {
            fprintf(stderr, "dfsph-sweep: cannot move %s aside: %s\n", x->run_dir, strerror(errno));
            return -1;
        }
        if (moved[0])
            sb_printf(&in->moved_report, "  %s: reset; its run directory is now %s\n", x->id, moved);
        else
            sb_printf(&in->moved_report, "  %s: reset\n", x->id);
        in->count.reset++;
    } else {
        in->count.updated++;
    }
    return write_case(in->d, &in->res[i], i, in->preset, x->run_dir, 0);
}

/* The rows the study no longer produces are kept, marked out of the study (never run). */
static int mark_removed_cases(struct init *in)
{
    for (int k = 0; k < in->n_ex; k++) {
        const struct existing *x = &in->ex[k];
        if (x->matched)
            continue;
        if (x->in_study && db_exec(in->d, "UPDATE cases SET in_study = 0, updated_at = ? WHERE id = ?", "tt",
                                   in->now, x->id))
            return -1;
        sb_printf(&in->removed, " %s (%s)", x->id, x->status);
        in->count.removed++;
    }
    return 0;
}

/* One transaction: read what the database holds now (another init may have written
 * since the cases were resolved), check, write. Refused: rolled back, nothing written. */
static int write_cases_in_transaction(struct init *in)
{
    struct db *d = in->d;
    if (db_begin(d))
        goto db_fail;
    free(in->stored_preset);
    free(in->stored_file);
    in->stored_preset = in->stored_file = NULL;
    if (read_study_row(d, &in->stored_preset, &in->stored_file) || load_existing(d, &in->ex, &in->n_ex))
        goto db_fail;
    if (preset_refused(in->o, &in->p, &in->s, in->stored_preset, in->preset) || check_changes(in) != 0) {
        db_rollback(d);
        return SWEEP_EXIT_INPUT;
    }
    iso_now(in->now, sizeof in->now);
    if (write_study_row(in))
        goto db_fail;
    for (int i = 0; i < in->n; i++)
        if (write_one_case(in, i))
            goto db_fail;
    if (mark_removed_cases(in) || db_commit(d) || db_checkpoint(d))
        goto db_fail;
    return SWEEP_EXIT_OK;
db_fail:
    fprintf(stderr, "dfsph-sweep: %s\n", d->err);
    db_rollback(d);
    return SWEEP_EXIT_RUNTIME;
}

static void print_init_report(const struct init *in)
{
    const struct init_counts *count = &in->count;
    printf("dfsph-sweep: init %s (preset %s): %d cases: %d new, %d unchanged, %d updated, %d reset; "
           "database %s\n",
           in->s.name, in->preset[0] ? in->preset : "(none)", in->n, count->new_cases, count->same, count->updated,
           count->reset, in->p.db);
    if (count->relabelled)
        printf("  %d cases with new columns (theta_deg, hc_m, kind, axes or order): their runs are not affected\n",
               count->relabelled);
    if (count->restated)
        printf("  %d cases with new overrides that resolve to the configuration they ran with: their runs are "
               "kept\n",
               count->restated);
    if (in->moved_report.len)
        fputs(in->moved_report.s, stdout);
    for (int i = 0; i < in->n; i++)
        if (in->res[i].error)
            printf("  %s: refused by the solver, marked failed: %s\n", in->cases[i].id, in->res[i].error);
    if (count->refused)
        printf("  %d of %d cases refused by the solver (marked failed; `run` runs the others)\n", count->refused,
               in->n);
    if (count->removed)
        printf("  %d cases in the database are no longer in the study (kept, not run):%s\n", count->removed,
               in->removed.s);
}

int sweep_init(const struct sweep_opts *o, const char *arg, const char *preset_arg)
{
    struct init in;
    memset(&in, 0, sizeof in);
    in.o = o;
    if (load_study(o, arg, &in.p, &in.s))
        return SWEEP_EXIT_INPUT;
    /* everything that can refuse the init comes before the transaction that writes */
    int rc = choose_preset(&in, preset_arg);
    if (rc == INIT_GO_ON)
        rc = resolve_cases(&in);
    if (rc == INIT_GO_ON)
        rc = open_database(&in);
    if (rc == INIT_GO_ON)
        rc = write_cases_in_transaction(&in);
    if (rc == SWEEP_EXIT_OK)
        print_init_report(&in);
    init_free(&in);
    return rc;
}
