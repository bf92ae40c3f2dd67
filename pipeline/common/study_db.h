/*
 * study_db.h -- the contract between dfsph-sweep, which writes a study database
 * (results/<study>.db: tables schema_version, study, cases; pipeline/sweep/db.c holds
 * the schema), and dfsph-post, which reads it (pipeline/post/post_db.c). A database of
 * another version is refused by both.
 */
#ifndef DFSPH_STUDY_DB_H
#define DFSPH_STUDY_DB_H

#define STUDY_DB_SCHEMA_VERSION 1

#endif
