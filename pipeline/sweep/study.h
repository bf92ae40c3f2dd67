/*
 * study.h -- study files: a base scene, the axes of a case matrix, per-case
 * amendments and resolution presets, read from a libconfig file in configs/studies/, and
 * the expansion of the matrix into cases (id, columns, --set overrides).
 *
 * Format (docs: docs/guide.md, "Studies"; example: configs/studies/test_program.cfg):
 *
 *   scene = "flume";                       # base scene: a name in configs/ or a path
 *   description = "...";                   # optional
 *   set = ["time.end=5.0"];                # optional: overrides of every case
 *   presets = { quick = ["resolution.dx=0.005"]; paper = [...]; };   # optional
 *   default_preset = "paper";              # optional
 *   id_separator = "-";                    # optional: joins the labels into an id
 *   axes = (                               # optional: the matrix is their product
 *     { name = "theta_deg"; key = "gravity.theta_deg"; column = "theta_deg";
 *       values = [15.0, 25.0, 35.0]; label = "I{}"; },          # {} = the value
 *     { name = "hc_m"; key = "solids.barrier.y0"; column = "hc_m";
 *       levels = ( { label = ""; kind = "free"; set = ["solids.barrier.enabled=false"]; },
 *                  { label = "H0"; value = 0.0; kind = "closed"; }, ... ); }
 *   );
 *   exclude = ["I15-H5"];                  # optional: ids left out of the product
 *   cases = ( { id = "I35-H5"; set = ["time.end=6.0"]; } );   # optional amendments
 *
 * A case's overrides, in the order the solver applies them (the last one wins):
 * the study's `set`, the preset, then per axis "key=value" (when the level has a
 * value) and the level's `set`, then the `set` of its `cases` entry. Its id is the
 * non-empty labels of its levels joined by id_separator. In a study without axes,
 * `cases` lists the cases; with axes, a `cases` entry must name a case of the
 * matrix. Every error names the file, the line and the key (the caller exits 2).
 */
#ifndef DFSPH_STUDY_H
#define DFSPH_STUDY_H

#include <stddef.h>

struct study_level {
    char *label;
    char *value_text;  /* the value as a --set value (libconfig text), NULL if none */
    char *value_plain; /* the value for labels and the axes column (strings unquoted) */
    int has_num;
    double num;        /* a numeric value, for the axis column */
    char **set;
    int n_set;
    char *kind;        /* 'free' | 'closed' | 'open', or NULL */
    int line;
};

struct study_axis {
    char *name, *key, *column; /* key, column: NULL if not given */
    struct study_level *levels;
    int n_levels;
    int line;
};

struct study_preset {
    char *name;
    char **set;
    int n_set;
    int line;
};

struct study_entry { /* one element of `cases` */
    char *id;
    char **set;
    int n_set;
    int has_theta, has_hc;
    double theta_deg, hc_m;
    char *kind;
    int line;
};

struct study {
    char *path;  /* the study file */
    char *name;  /* its base name without .cfg: the database is RESULTS/<name>.db */
    char *scene; /* the base scene */
    char *description, *default_preset, *separator;
    char **set;
    int n_set;
    struct study_preset *presets;
    int n_presets, presets_line;
    struct study_axis *axes;
    int n_axes;
    char **exclude;
    int *exclude_line;
    int n_exclude;
    struct study_entry *entries;
    int n_entries;
    int has_stem;        /* stem = { box = [x0, x1, y0, y1]; }: the cases share their approach */
    double stem_box[4];  /* flow while the debris is clear of the box, m (solver/stem.h) */
};

/* One case of the expanded matrix. */
struct study_case {
    char *id;
    int has_theta, has_hc;
    double theta_deg, hc_m;
    char *kind;      /* NULL if no level says */
    char *axes;      /* "name=value" lines, one per axis */
    char **set;      /* the overrides, in order */
    int n_set;
};

/* Load and check a study file. 0, or -1 with a message in err. */
int study_load(const char *path, struct study *s, char *err, size_t n);
void study_free(struct study *s);
/* The preset named `name`, or NULL. */
const struct study_preset *study_preset(const struct study *s, const char *name);
/* "quick, paper" */
void study_preset_names(const struct study *s, char *buf, size_t n);
/* Expand the matrix with preset `preset` (NULL or "": none). 0, or -1 with err. */
int study_expand(const struct study *s, const char *preset, struct study_case **cases, int *n_cases, char *err,
                 size_t n);
void study_cases_free(struct study_case *c, int n);
/* The overrides of a case as text, one per line (the cases.overrides column). */
char *study_case_overrides(const struct study_case *c);

#endif
