/* db.c -- the study database; see db.h. */
#include "db.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sweep_util.h"

/* Schema version 1. The columns up to end_time, and the tables schema_version and
 * study, are the contract with dfsph-post (never rename or drop them); the rest is
 * dfsph-sweep's own bookkeeping. `sqlite3 results/<study>.db .schema` shows it. */
static const char db_schema_sql[] =
    "CREATE TABLE schema_version (version INTEGER NOT NULL);\n"
    "CREATE TABLE study (\n"
    "  name TEXT NOT NULL, study_file TEXT NOT NULL, base_scene TEXT NOT NULL,\n"
    "  preset TEXT NOT NULL, created_at TEXT NOT NULL);\n"
    "CREATE TABLE cases (\n"
    "  id          TEXT PRIMARY KEY,       -- e.g. 'I25-H2'\n"
    "  theta_deg   REAL,                   -- slope angle (NULL if the study has no slope axis)\n"
    "  hc_m        REAL,                   -- outlet height in m; NULL for free flow (no barrier)\n"
    "  kind        TEXT,                   -- 'free', 'closed' (Hc = 0), 'open'; NULL for other studies\n"
    "  axes        TEXT NOT NULL DEFAULT '', -- all axis values of the case, \"name=value\" lines\n"
    "  overrides   TEXT NOT NULL,          -- the --set arguments, one per line (resolved at init)\n"
    "  config      TEXT NOT NULL,          -- the resolved configuration (dfsph-solve --print-config)\n"
    "  status      TEXT NOT NULL CHECK (status IN ('pending','running','done','failed','interrupted')),\n"
    "  attempts    INTEGER NOT NULL DEFAULT 0, -- starts of the solver\n"
    "  pid INTEGER, host TEXT,             -- the solver process of the latest attempt\n"
    "  started_at TEXT, finished_at TEXT,  -- latest attempt, ISO-8601 UTC\n"
    "  wall_s REAL,                        -- wall-clock seconds of all attempts\n"
    "  run_dir     TEXT NOT NULL,          -- results/<study>/<id>\n"
    "  exit_code INTEGER, error TEXT,      -- latest attempt: solver exit status, reason\n"
    "  sim_time REAL, end_time REAL,       -- progress: simulated / end time, s\n"
    "  seq INTEGER NOT NULL DEFAULT 0,     -- position in the study file's matrix\n"
    "  in_study INTEGER NOT NULL DEFAULT 1, -- 0: the study file no longer has it (kept, not run)\n"
    "  preset TEXT NOT NULL DEFAULT '',    -- the preset its configuration was resolved with\n"
    "  failures INTEGER NOT NULL DEFAULT 0, -- failed attempts (the retry policy counts them)\n"
    "  driver_pid INTEGER, driver_start INTEGER, boot_id TEXT, -- the driver running it: pid,\n"
    "                                      -- start time (clock ticks since boot), boot of host\n"
    "  updated_at TEXT);\n"
    "CREATE TABLE attempts (               -- one row per start of the solver for a case\n"
    "  case_id TEXT NOT NULL REFERENCES cases(id), n INTEGER NOT NULL,\n"
    "  driver_pid INTEGER, pid INTEGER, host TEXT,\n"
    "  started_at TEXT NOT NULL, finished_at TEXT, wall_s REAL,\n"
    "  outcome TEXT NOT NULL,              -- running, done, failed, interrupted, lost (driver gone)\n"
    "  exit_code INTEGER, error TEXT, sim_time REAL,\n"
    "  PRIMARY KEY (case_id, n));\n"
    "INSERT INTO schema_version (version) VALUES (1);\n";

static int set_err(struct db *d, const char *what)
{
    snprintf(d->err, sizeof d->err, "%s: %s: %s", d->path, what, d->h ? sqlite3_errmsg(d->h) : "cannot open");
    return -1;
}

int db_open(const char *path, int create, struct db **out)
{
    struct db *d = xrealloc(NULL, sizeof *d);
    memset(d, 0, sizeof *d);
    snprintf(d->path, sizeof d->path, "%s", path);
    *out = d;
    int exists = path_exists(path);
    if (!exists && !create) {
        snprintf(d->err, sizeof d->err, "%s: no such database", path);
        return -1;
    }
    int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    if (sqlite3_open_v2(path, &d->h, flags, NULL) != SQLITE_OK)
        goto fail;
    sqlite3_busy_timeout(d->h, 60000);
    sqlite3_extended_result_codes(d->h, 1);
    char *msg = NULL;
    if (sqlite3_exec(d->h, "PRAGMA journal_mode=WAL; PRAGMA foreign_keys=ON;", NULL, NULL, &msg) != SQLITE_OK) {
        snprintf(d->err, sizeof d->err, "%s: %s", path, msg ? msg : "cannot set WAL mode");
        sqlite3_free(msg);
        goto fail_quiet;
    }
    /* a new file: the schema, in one transaction */
    if (db_begin(d) != 0)
        goto fail_quiet;
    sqlite3_stmt *st = NULL;
    int has_schema = 0;
    if (sqlite3_prepare_v2(d->h, "SELECT count(*) FROM sqlite_master WHERE name = 'schema_version'", -1, &st,
                           NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
        has_schema = sqlite3_column_int(st, 0) > 0;
    sqlite3_finalize(st);
    /* a file without any table is new: an init that failed (a full disk) or was
     * killed before its first commit leaves one, and init again must not refuse it */
    int n_tables = -1;
    if (!has_schema && sqlite3_prepare_v2(d->h, "SELECT count(*) FROM sqlite_master", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
        n_tables = sqlite3_column_int(st, 0);
    if (!has_schema)
        sqlite3_finalize(st);
    if (!has_schema) {
        if (!create || n_tables != 0) {
            db_rollback(d);
            snprintf(d->err, sizeof d->err, "%s: not a dfsph-sweep database (no schema_version table)", path);
            goto fail_quiet;
        }
        if (sqlite3_exec(d->h, db_schema_sql, NULL, NULL, &msg) != SQLITE_OK) {
            snprintf(d->err, sizeof d->err, "%s: cannot create the schema: %s", path, msg ? msg : "?");
            sqlite3_free(msg);
            db_rollback(d);
            goto fail_quiet;
        }
    }
    int version = -1;
    if (sqlite3_prepare_v2(d->h, "SELECT version FROM schema_version", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
        version = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
    if (db_commit(d) != 0)
        goto fail_quiet;
    if (version != STUDY_DB_SCHEMA_VERSION) {
        snprintf(d->err, sizeof d->err, "%s: schema version %d; this dfsph-sweep knows version %d", path, version,
                 STUDY_DB_SCHEMA_VERSION);
        goto fail_quiet;
    }
    return 0;
fail:
    set_err(d, "cannot open");
fail_quiet:
    {
        char keep[sizeof d->err];
        memcpy(keep, d->err, sizeof keep);
        sqlite3_close(d->h);
        d->h = NULL;
        memcpy(d->err, keep, sizeof keep);
    }
    return -1;
}

void db_close(struct db *d)
{
    if (!d)
        return;
    if (d->h)
        sqlite3_close(d->h);
    free(d);
}

int db_checkpoint(struct db *d)
{
    int rc = sqlite3_wal_checkpoint_v2(d->h, NULL, SQLITE_CHECKPOINT_PASSIVE, NULL, NULL);
    if (rc == SQLITE_OK || (rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED)
        return 0;
    snprintf(d->err, sizeof d->err,
             "%s: cannot copy the write-ahead log into the database: %s (every change is kept in its -wal "
             "file; run again when the disk has room)",
             d->path, sqlite3_errmsg(d->h));
    return -1;
}

int db_begin(struct db *d)
{
    if (sqlite3_exec(d->h, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
        return set_err(d, "BEGIN IMMEDIATE");
    return 0;
}

int db_commit(struct db *d)
{
    if (sqlite3_exec(d->h, "COMMIT", NULL, NULL, NULL) != SQLITE_OK) {
        set_err(d, "COMMIT");
        db_rollback(d);
        return -1;
    }
    return 0;
}

void db_rollback(struct db *d)
{
    if (!sqlite3_get_autocommit(d->h))
        sqlite3_exec(d->h, "ROLLBACK", NULL, NULL, NULL);
}

static int bind_all(struct db *d, sqlite3_stmt *st, const char *types, va_list ap)
{
    int rc = SQLITE_OK;
    for (int i = 0; types && types[i] && rc == SQLITE_OK; i++) {
        int k = i + 1;
        switch (types[i]) {
        case 't': {
            const char *s = va_arg(ap, const char *);
            rc = s ? sqlite3_bind_text(st, k, s, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(st, k);
            break;
        }
        case 'i':
            rc = sqlite3_bind_int64(st, k, va_arg(ap, long long));
            break;
        case 'd':
            rc = sqlite3_bind_double(st, k, va_arg(ap, double));
            break;
        case 'D': {
            int has = va_arg(ap, int);
            double v = va_arg(ap, double);
            rc = has ? sqlite3_bind_double(st, k, v) : sqlite3_bind_null(st, k);
            break;
        }
        case 'I': {
            int has = va_arg(ap, int);
            long long v = va_arg(ap, long long);
            rc = has ? sqlite3_bind_int64(st, k, v) : sqlite3_bind_null(st, k);
            break;
        }
        default:
            snprintf(d->err, sizeof d->err, "db: bad parameter type '%c'", types[i]);
            return -1;
        }
    }
    return rc == SQLITE_OK ? 0 : set_err(d, "bind");
}

sqlite3_stmt *db_query(struct db *d, const char *sql, const char *types, ...)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(d->h, sql, -1, &st, NULL) != SQLITE_OK) {
        set_err(d, sql);
        return NULL;
    }
    va_list ap;
    va_start(ap, types);
    int rc = bind_all(d, st, types, ap);
    va_end(ap);
    if (rc != 0) {
        sqlite3_finalize(st);
        return NULL;
    }
    return st;
}

int db_exec(struct db *d, const char *sql, const char *types, ...)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(d->h, sql, -1, &st, NULL) != SQLITE_OK)
        return set_err(d, sql);
    va_list ap;
    va_start(ap, types);
    int rc = bind_all(d, st, types, ap);
    va_end(ap);
    if (rc == 0) {
        int s = sqlite3_step(st);
        if (s != SQLITE_DONE && s != SQLITE_ROW)
            rc = set_err(d, sql);
    }
    sqlite3_finalize(st);
    return rc;
}

int db_changes(struct db *d) { return sqlite3_changes(d->h); }

char *db_col_text(sqlite3_stmt *st, int col)
{
    const unsigned char *s = sqlite3_column_text(st, col);
    return xstrdup(s ? (const char *)s : "");
}

char *db_col_text_or_null(sqlite3_stmt *st, int col)
{
    const unsigned char *s = sqlite3_column_text(st, col);
    return s ? xstrdup((const char *)s) : NULL;
}

int db_col_is_null(sqlite3_stmt *st, int col) { return sqlite3_column_type(st, col) == SQLITE_NULL; }
