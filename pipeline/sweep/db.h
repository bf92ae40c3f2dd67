/*
 * db.h -- the study database (results/<study>.db, SQLite in WAL mode): schema
 * version 1 (the contract shared with dfsph-post), opening, transactions, and
 * statements with bound parameters.
 *
 * Tables: schema_version (one row: 1), study (one row), cases (one row per case,
 * the columns of the contract and dfsph-sweep's own), attempts (one row per start
 * of the solver for a case); study_stem (the study's stem box, zero or one row:
 * created by init, not by the schema, so that older databases gain it; dfsph-post
 * reads none of it). The full schema, with comments, is `db_schema_sql`
 * in db.c and is copied into docs/guide.md.
 *
 * Every change of a case's state is one transaction started with BEGIN IMMEDIATE
 * (db_begin): it takes the write lock before reading, so two drivers that look
 * for a case to claim are serialised and cannot both take the same one. A busy
 * database is waited for (busy timeout 60 s).
 *
 * Parameters are bound from a type string, one letter per parameter:
 *   t  const char *       (NULL binds NULL)
 *   i  long long
 *   d  double
 *   D  int has, double v  (NULL unless has)
 *   I  int has, long long v
 */
#ifndef DFSPH_DB_H
#define DFSPH_DB_H

#include <sqlite3.h>
#include <stddef.h>

#include "study_db.h" /* STUDY_DB_SCHEMA_VERSION */

struct db {
    sqlite3 *h;
    char path[4096];
    char err[8192]; /* the last error */
};

/* Open the database at path. create: make it (with the schema) if absent or
 * without any table (what a failed or killed first init leaves); an existing one
 * must have schema version 1. 0, or -1 with db->err set (*out is
 * then closed and NULL). */
int db_open(const char *path, int create, struct db **out);
void db_close(struct db *d);
/* Copy the write-ahead log into the database file (a passive checkpoint: readers and
 * writers of other drivers are not waited for; their being busy is no error). A
 * driver calls it before db_close, which would do the same but swallow its errors:
 * a failure here is a disk that is full or failing. 0, or -1 with db->err set (the
 * changes are safe in the -wal file either way). */
int db_checkpoint(struct db *d);

int db_begin(struct db *d); /* BEGIN IMMEDIATE */
int db_commit(struct db *d);
void db_rollback(struct db *d);

/* Run one statement (no rows) with bound parameters. 0 or -1 (db->err). */
int db_exec(struct db *d, const char *sql, const char *types, ...);
/* Prepare a statement with bound parameters; step it with sqlite3_step, finalize it. NULL on error. */
sqlite3_stmt *db_query(struct db *d, const char *sql, const char *types, ...);
/* Rows changed by the last statement. */
int db_changes(struct db *d);

/* Column helpers: a malloc'd copy of a text column ("" for NULL, or NULL with _or_null). */
char *db_col_text(sqlite3_stmt *st, int col);
char *db_col_text_or_null(sqlite3_stmt *st, int col);
int db_col_is_null(sqlite3_stmt *st, int col);

#endif
