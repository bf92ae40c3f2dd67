/*
 * config.h -- scene files: parse, override, check, complete, dump.
 *
 * A scene is a libconfig file (https://hyperrealm.github.io/libconfig/). We use
 * libconfig because it is packaged by Debian (libconfig-dev), has typed values,
 * nested groups and lists of groups (the boxes of a scene), and records the source
 * line of every setting, which is what our error messages need.
 *
 * Life of a config:
 *   cfg_load()     read the file (libconfig syntax errors -> file:line);
 *   cfg_set()      apply a command-line override "key=value" (any number of times);
 *   cfg_resolve()  check every key against the key table (keys.c): unknown keys,
 *                  wrong types, values out of range or not among the choices; then
 *                  add the defaults of the missing keys;
 *   params_from_cfg() (params.c) fills struct params and checks consistency
 *                  (geometry, resolution against the outlet, ...).
 *   cfg_dump()     the fully resolved configuration as canonical libconfig text:
 *                  a valid scene file that reproduces the run.
 *
 * All functions return 0 on success and -1 on error, with a message that names the
 * file and line (or the --set argument) and the key, in err->msg. Callers exit 2.
 *
 * Paths: "gravity.theta_deg"; an element of a list of groups is named by its
 * `name` member: "solids.barrier.y0".
 */
#ifndef DFSPH_CONFIG_H
#define DFSPH_CONFIG_H

#include <stdio.h>

struct cfg;

struct cfg_error {
    char msg[1024];
};

enum key_type { KEY_REAL, KEY_INT, KEY_BOOL, KEY_STRING, KEY_GROUP, KEY_LIST };

/* key flags */
#define KEY_OPTIONAL 1u /* may be absent, no default */
#define KEY_RUNCTL 2u   /* run control, not physics: left out of the configuration fingerprint */
#define KEY_OPEN_MIN 4u /* the minimum is excluded (value > min) */

/* One documented key of a scene file. List element keys are written "list[].key". */
struct key_spec {
    const char *path;
    enum key_type type;
    const char *def; /* default as libconfig text; NULL: required (unless KEY_OPTIONAL) */
    double min, max; /* numbers: allowed range (NAN: unbounded) */
    const char *choices; /* strings: "a|b|c", NULL: any */
    const char *unit;
    unsigned flags;
    const char *doc;
};

extern const struct key_spec config_keys[];
extern const int config_n_keys;

/* A study file (pipeline/sweep/study.h: a `presets`, `axes` or `cases` setting) is refused
 * with a message that says so. */
int cfg_load(struct cfg **out, const char *path, struct cfg_error *err);
/* 1 if path is a readable libconfig file with the settings of a study. */
int cfg_file_is_study(const char *path);
/* Parse a config from a string (used for checkpoints); `origin` names it in messages. */
int cfg_load_string(struct cfg **out, const char *text, const char *origin, struct cfg_error *err);
int cfg_set(struct cfg *c, const char *assignment, struct cfg_error *err);
int cfg_resolve(struct cfg *c, struct cfg_error *err);
void cfg_free(struct cfg *c);

/* Canonical text of the resolved config (malloc'd): libconfig syntax, keys in the
 * table's order. With physics_only, flat "path = value;" lines of all keys but the
 * run-control ones (end time, output and checkpoint intervals): two runs with the
 * same physics-only dump compute the same trajectory (the checkpoint fingerprint). */
char *cfg_dump(const struct cfg *c, int physics_only);

/* Lookups on a resolved config (after cfg_resolve every documented key with a
 * default is present). They return 0 if found. */
int cfg_real(const struct cfg *c, const char *path, double *v);
int cfg_int(const struct cfg *c, const char *path, int *v);
int cfg_bool(const struct cfg *c, const char *path, int *v);
int cfg_string(const struct cfg *c, const char *path, const char **v);
/* Number of elements of a list; and the path prefix of element i ("solids.barrier"). */
int cfg_list_length(const struct cfg *c, const char *path);
int cfg_list_elem_path(const struct cfg *c, const char *list, int i, char *buf, size_t n);

/* "file:line" or "--set key=value" of a setting, for messages about it. */
void cfg_where(const struct cfg *c, const char *path, char *buf, size_t n);
/* Fill err with "<where>: key 'path': <message>"; returns -1. */
int cfg_fail(const struct cfg *c, const char *path, struct cfg_error *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
const char *cfg_filename(const struct cfg *c);

/* Print the key table as a markdown table (docs/config.md is generated from it). */
void config_keys_markdown(FILE *f);

#endif
