/*
 * config.c -- scene files on top of libconfig: key checking against the key
 * table, defaults, command-line overrides, canonical dump. See config.h.
 */
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"

struct override {
    char *path; /* named path, "solids.barrier.y0" */
    char *arg;  /* the whole argument, for messages */
};

struct cfg {
    config_t lc;
    char *file;
    struct override *ovr;
    int n_ovr;
};

/* ------------------------------------------------------------------ helpers */

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (!d) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
    memcpy(d, s, n);
    return d;
}

static void append(char *buf, size_t n, const char *s)
{
    size_t len = strlen(buf);
    if (len + 1 < n)
        snprintf(buf + len, n - len, "%s", s);
}

static const struct key_spec *key_find(const char *schema_path)
{
    for (int i = 0; i < config_n_keys; i++)
        if (strcmp(config_keys[i].path, schema_path) == 0)
            return &config_keys[i];
    return NULL;
}

/* Path of a setting: schema form ("solids[].x0") or named form ("solids.barrier.x0"). */
static void setting_path(const config_setting_t *s, int schema, char *buf, size_t n)
{
    const config_setting_t *p = config_setting_parent(s);
    if (!p) {
        buf[0] = '\0';
        return;
    }
    setting_path(p, schema, buf, n);
    if (config_setting_type(p) == CONFIG_TYPE_LIST) {
        const char *nm = NULL;
        if (schema) {
            append(buf, n, "[]");
        } else if (config_setting_type(s) == CONFIG_TYPE_GROUP &&
                   config_setting_lookup_string(s, "name", &nm) == CONFIG_TRUE) {
            append(buf, n, ".");
            append(buf, n, nm);
        } else {
            char idx[32];
            snprintf(idx, sizeof idx, "[%d]", config_setting_index(s));
            append(buf, n, idx);
        }
    } else {
        if (buf[0])
            append(buf, n, ".");
        append(buf, n, config_setting_name(s));
    }
}

/* Find a setting by named path; NULL if absent. */
static config_setting_t *find_named(const struct cfg *c, const char *path)
{
    config_setting_t *s = config_root_setting(&c->lc);
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", path);
    char *save = NULL;
    for (char *tok = strtok_r(tmp, ".", &save); tok && s; tok = strtok_r(NULL, ".", &save)) {
        if (config_setting_type(s) == CONFIG_TYPE_LIST) {
            config_setting_t *found = NULL;
            int len = config_setting_length(s);
            for (int i = 0; i < len && !found; i++) {
                config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
                const char *nm;
                if (config_setting_type(e) == CONFIG_TYPE_GROUP &&
                    config_setting_lookup_string(e, "name", &nm) == CONFIG_TRUE && strcmp(nm, tok) == 0)
                    found = e;
            }
            s = found;
        } else if (config_setting_type(s) == CONFIG_TYPE_GROUP) {
            s = config_setting_get_member(s, tok);
        } else {
            s = NULL;
        }
    }
    return s;
}

const char *cfg_filename(const struct cfg *c) { return c->file; }

void cfg_where(const struct cfg *c, const char *path, char *buf, size_t n)
{
    /* an override that set this key, or a group above it */
    for (int i = c->n_ovr - 1; i >= 0; i--) {
        size_t len = strlen(c->ovr[i].path);
        if (strncmp(path, c->ovr[i].path, len) == 0 && (path[len] == '\0' || path[len] == '.')) {
            snprintf(buf, n, "--set %s", c->ovr[i].arg);
            return;
        }
    }
    const config_setting_t *s = find_named(c, path);
    /* a key filled in from its default has no line: name its enclosing setting */
    while (s && config_setting_source_line(s) == 0)
        s = config_setting_parent(s);
    if (s && config_setting_source_line(s) > 0)
        snprintf(buf, n, "%s:%u", c->file, config_setting_source_line(s));
    else
        snprintf(buf, n, "%s", c->file);
    /* overrides of members of this group take part in the problem: name them */
    size_t plen = strlen(path);
    for (int i = 0; i < c->n_ovr; i++)
        if (strncmp(c->ovr[i].path, path, plen) == 0 && c->ovr[i].path[plen] == '.') {
            size_t len = strlen(buf);
            snprintf(buf + len, n - len, "%s--set %s", strstr(buf, " (with ") ? ", " : " (with ", c->ovr[i].arg);
        }
    if (strstr(buf, " (with ")) {
        size_t len = strlen(buf);
        snprintf(buf + len, n - len, ")");
    }
}

int cfg_fail(const struct cfg *c, const char *path, struct cfg_error *err, const char *fmt, ...)
{
    char where[400], msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cfg_where(c, path, where, sizeof where);
    snprintf(err->msg, sizeof err->msg, "%s: key '%s': %s", where, path, msg);
    return -1;
}

static int fail_at(const struct cfg *c, const config_setting_t *s, struct cfg_error *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail_at(const struct cfg *c, const config_setting_t *s, struct cfg_error *err, const char *fmt, ...)
{
    char path[512], msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    setting_path(s, 0, path, sizeof path);
    return cfg_fail(c, path, err, "%s", msg);
}

/* ------------------------------------------------------------------ loading */

static struct cfg *cfg_new(const char *origin)
{
    struct cfg *c = calloc(1, sizeof *c);
    if (!c) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
    config_init(&c->lc);
    c->file = xstrdup(origin);
    return c;
}

/* The top-level setting that makes a file a study of dfsph-sweep (pipeline/sweep/study.h)
 * rather than a scene: `presets`, `axes` or `cases` (a study without axes lists its
 * cases), none of them a scene key; NULL if none. */
static const char *study_key(const config_t *lc)
{
    static const char *const keys[] = {"presets", "axes", "cases"};
    const config_setting_t *root = config_root_setting(lc);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (config_setting_get_member(root, keys[i]))
            return keys[i];
    return NULL;
}

int cfg_file_is_study(const char *path)
{
    config_t lc;
    config_init(&lc);
    int study = config_read_file(&lc, path) == CONFIG_TRUE && study_key(&lc) != NULL;
    config_destroy(&lc);
    return study;
}

int cfg_load(struct cfg **out, const char *path, struct cfg_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err->msg, sizeof err->msg, "%s: cannot open scene file", path);
        return -1;
    }
    fclose(f);
    struct cfg *c = cfg_new(path);
    if (config_read_file(&c->lc, path) != CONFIG_TRUE) {
        snprintf(err->msg, sizeof err->msg, "%s:%d: syntax error: %s",
                 config_error_file(&c->lc) ? config_error_file(&c->lc) : path, config_error_line(&c->lc),
                 config_error_text(&c->lc));
        cfg_free(c);
        return -1;
    }
    /* a study given as a scene: say what it is, not that its first key is unknown */
    const char *sk = study_key(&c->lc);
    if (sk) {
        cfg_fail(c, sk, err, "this is a study: use dfsph-sweep (dfsph-sweep plan %s)", path);
        cfg_free(c);
        return -1;
    }
    *out = c;
    return 0;
}

int cfg_load_string(struct cfg **out, const char *text, const char *origin, struct cfg_error *err)
{
    *out = NULL;
    struct cfg *c = cfg_new(origin);
    if (config_read_string(&c->lc, text) != CONFIG_TRUE) {
        snprintf(err->msg, sizeof err->msg, "%s:%d: syntax error: %s", origin, config_error_line(&c->lc),
                 config_error_text(&c->lc));
        cfg_free(c);
        return -1;
    }
    *out = c;
    return 0;
}

void cfg_free(struct cfg *c)
{
    if (!c)
        return;
    config_destroy(&c->lc);
    for (int i = 0; i < c->n_ovr; i++) {
        free(c->ovr[i].path);
        free(c->ovr[i].arg);
    }
    free(c->ovr);
    free(c->file);
    free(c);
}

/* Parse `text` as a libconfig value; on success *tmp holds "v = text;". */
static int parse_value(config_t *tmp, const char *text)
{
    size_t n = strlen(text) + 16;
    char *buf = malloc(n);
    if (!buf)
        return -1;
    snprintf(buf, n, "v = %s;", text);
    config_init(tmp);
    int ok = config_read_string(tmp, buf) == CONFIG_TRUE;
    free(buf);
    if (!ok) {
        config_destroy(tmp);
        return -1;
    }
    return 0;
}

/* Copy a scalar or empty-list value `v` into parent[name] (replacing it), with the
 * type the key asks for (ints become reals for real keys). */
static config_setting_t *put_value(config_setting_t *parent, const char *name, const config_setting_t *v,
                                   const struct key_spec *k)
{
    int type = config_setting_type(v);
    if (k && k->type == KEY_REAL && (type == CONFIG_TYPE_INT || type == CONFIG_TYPE_INT64))
        type = CONFIG_TYPE_FLOAT;
    if (type == CONFIG_TYPE_ARRAY && k && k->type == KEY_LIST)
        type = CONFIG_TYPE_LIST;
    if (config_setting_get_member(parent, name))
        config_setting_remove(parent, name);
    config_setting_t *s = config_setting_add(parent, name, type);
    if (!s)
        return NULL;
    switch (type) {
    case CONFIG_TYPE_FLOAT:
        config_setting_set_float(s, config_setting_type(v) == CONFIG_TYPE_FLOAT
                                        ? config_setting_get_float(v)
                                        : (double)config_setting_get_int64(v));
        break;
    case CONFIG_TYPE_INT:
        config_setting_set_int(s, config_setting_get_int(v));
        break;
    case CONFIG_TYPE_INT64:
        config_setting_set_int64(s, config_setting_get_int64(v));
        break;
    case CONFIG_TYPE_BOOL:
        config_setting_set_bool(s, config_setting_get_bool(v));
        break;
    case CONFIG_TYPE_STRING:
        config_setting_set_string(s, config_setting_get_string(v));
        break;
    default: /* groups and lists: only empty ones are copied */
        break;
    }
    return s;
}

/* "solids.barrier.y0" -> "solids[].y0", following the tree to know which parts are
 * lists. Returns -1 when a list element of that name does not exist. */
static int schema_of_named(const struct cfg *c, const char *path, char *schema, size_t n)
{
    config_setting_t *s = config_root_setting(&c->lc);
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", path);
    schema[0] = '\0';
    char *save = NULL;
    for (char *tok = strtok_r(tmp, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
        if (s && config_setting_type(s) == CONFIG_TYPE_LIST) {
            config_setting_t *found = NULL;
            int len = config_setting_length(s);
            for (int i = 0; i < len && !found; i++) {
                config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
                const char *nm;
                if (config_setting_type(e) == CONFIG_TYPE_GROUP &&
                    config_setting_lookup_string(e, "name", &nm) == CONFIG_TRUE && strcmp(nm, tok) == 0)
                    found = e;
            }
            if (!found)
                return -1;
            append(schema, n, "[]");
            s = found;
        } else {
            if (schema[0])
                append(schema, n, ".");
            append(schema, n, tok);
            s = (s && config_setting_type(s) == CONFIG_TYPE_GROUP) ? config_setting_get_member(s, tok) : NULL;
        }
    }
    return 0;
}

int cfg_set(struct cfg *c, const char *assignment, struct cfg_error *err)
{
    const char *eq = strchr(assignment, '=');
    if (!eq || eq == assignment) {
        snprintf(err->msg, sizeof err->msg, "--set %s: expected key=value", assignment);
        return -1;
    }
    char path[512];
    size_t plen = (size_t)(eq - assignment);
    if (plen >= sizeof path) {
        snprintf(err->msg, sizeof err->msg, "--set %s: key too long", assignment);
        return -1;
    }
    memcpy(path, assignment, plen);
    path[plen] = '\0';
    const char *value = eq + 1;

    char schema[512];
    const struct key_spec *k = NULL;
    if (schema_of_named(c, path, schema, sizeof schema) != 0) {
        /* a list element of that name does not exist: say which list */
        char list[512];
        snprintf(list, sizeof list, "%s", path);
        for (char *dot = strrchr(list, '.'); dot; dot = strrchr(list, '.')) {
            *dot = '\0';
            const config_setting_t *ls = find_named(c, list);
            if (ls && config_setting_type(ls) == CONFIG_TYPE_LIST) {
                char elem[256];
                snprintf(elem, sizeof elem, "%s", path + strlen(list) + 1);
                char *end2 = strchr(elem, '.');
                if (end2)
                    *end2 = '\0';
                snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': the list '%s' has no element named '%s'",
                         assignment, path, list, elem);
                return -1;
            }
        }
        snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': unknown key (see dfsph-solve --help-keys)",
                 assignment, path);
        return -1;
    }
    k = key_find(schema);
    if (!k) {
        snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': unknown key (see dfsph-solve --help-keys)",
                 assignment, path);
        return -1;
    }
    if (k->type == KEY_GROUP || k->type == KEY_LIST) {
        snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': is a %s, set its members instead", assignment,
                 path, k->type == KEY_GROUP ? "group" : "list");
        return -1;
    }

    /* walk to the parent, creating groups on the way */
    config_setting_t *parent = config_root_setting(&c->lc);
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", path);
    char *last = strrchr(tmp, '.');
    const char *name = tmp;
    if (last) {
        *last = '\0';
        name = last + 1;
        parent = find_named(c, tmp);
        if (!parent) {
            /* create missing groups from the root (lists must exist already) */
            parent = config_root_setting(&c->lc);
            char *save = NULL;
            for (char *tok = strtok_r(tmp, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
                config_setting_t *next = config_setting_get_member(parent, tok);
                if (!next)
                    next = config_setting_add(parent, tok, CONFIG_TYPE_GROUP);
                if (!next || config_setting_type(next) != CONFIG_TYPE_GROUP) {
                    snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': cannot create it here", assignment,
                             path);
                    return -1;
                }
                parent = next;
            }
        }
    }

    config_t tmpc;
    config_setting_t *v = NULL;
    int parsed = parse_value(&tmpc, value) == 0;
    if (parsed)
        v = config_lookup(&tmpc, "v");
    if (!parsed || !v || config_setting_type(v) == CONFIG_TYPE_GROUP) {
        if (parsed)
            config_destroy(&tmpc);
        if (k->type != KEY_STRING) {
            snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': cannot read '%s' as a value", assignment, path,
                     value);
            return -1;
        }
        /* a bare word for a string key: take it as the string */
        config_init(&tmpc);
        config_setting_t *root = config_root_setting(&tmpc);
        v = config_setting_add(root, "v", CONFIG_TYPE_STRING);
        config_setting_set_string(v, value);
    }
    config_setting_t *s = put_value(parent, name, v, k);
    config_destroy(&tmpc);
    if (!s) {
        snprintf(err->msg, sizeof err->msg, "--set %s: key '%s': cannot set it", assignment, path);
        return -1;
    }
    c->ovr = realloc(c->ovr, (size_t)(c->n_ovr + 1) * sizeof *c->ovr);
    if (!c->ovr) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
    c->ovr[c->n_ovr].path = xstrdup(path);
    c->ovr[c->n_ovr].arg = xstrdup(assignment);
    c->n_ovr++;
    return 0;
}

/* ------------------------------------------------------------------ checking */

static const char *type_name(enum key_type t)
{
    switch (t) {
    case KEY_REAL:
        return "a number";
    case KEY_INT:
        return "an integer";
    case KEY_BOOL:
        return "true or false";
    case KEY_STRING:
        return "a string";
    case KEY_GROUP:
        return "a group { ... }";
    case KEY_LIST:
        return "a list ( {...}, ... )";
    }
    return "?";
}

static int in_choices(const char *choices, const char *v)
{
    size_t n = strlen(v);
    const char *p = choices;
    while (*p) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (len == n && strncmp(p, v, n) == 0)
            return 1;
        p += len + (bar ? 1 : 0);
    }
    return 0;
}

/* 0 checked, -1 refused (err set), 1 checked and moved to the end of its group (an
 * int of a real key is stored again as a real: libconfig cannot change a setting's
 * type in place, so it is removed and added anew, after its siblings). */
static int check_setting(struct cfg *c, config_setting_t *s, struct cfg_error *err);

static int check_children(struct cfg *c, config_setting_t *s, struct cfg_error *err)
{
    /* a setting moved to the end shifts the next one into its index: check that
     * index again, or the next sibling would go unchecked (an unknown key, a value
     * out of range, accepted silently; found by the fuzzer) */
    for (int i = 0; i < config_setting_length(s);) {
        int r = check_setting(c, config_setting_get_elem(s, (unsigned)i), err);
        if (r < 0)
            return -1;
        if (r == 0)
            i++;
    }
    return 0;
}

static int check_setting(struct cfg *c, config_setting_t *s, struct cfg_error *err)
{
    char spath[512];
    setting_path(s, 1, spath, sizeof spath);
    const config_setting_t *parent = config_setting_parent(s);
    int is_elem = parent && config_setting_type(parent) == CONFIG_TYPE_LIST;
    if (is_elem) {
        /* an element of a list of groups */
        if (config_setting_type(s) != CONFIG_TYPE_GROUP)
            return fail_at(c, s, err, "list elements must be groups { ... }");
        return check_children(c, s, err);
    }
    const struct key_spec *k = key_find(spath);
    if (!k)
        return fail_at(c, s, err, "unknown key (see dfsph-solve --help-keys)");
    int t = config_setting_type(s);
    switch (k->type) {
    case KEY_GROUP:
        if (t != CONFIG_TYPE_GROUP)
            return fail_at(c, s, err, "must be %s", type_name(k->type));
        return check_children(c, s, err);
    case KEY_LIST:
        if (t == CONFIG_TYPE_ARRAY && config_setting_length(s) == 0)
            return 0;
        if (t != CONFIG_TYPE_LIST)
            return fail_at(c, s, err, "must be %s", type_name(k->type));
        if (check_children(c, s, err))
            return -1;
        /* element names are unique: they address the elements */
        for (int i = 0; i < config_setting_length(s); i++) {
            const char *a, *b;
            if (config_setting_lookup_string(config_setting_get_elem(s, (unsigned)i), "name", &a) != CONFIG_TRUE)
                continue;
            for (int j = 0; j < i; j++)
                if (config_setting_lookup_string(config_setting_get_elem(s, (unsigned)j), "name", &b) ==
                        CONFIG_TRUE &&
                    strcmp(a, b) == 0)
                    return fail_at(c, config_setting_get_elem(s, (unsigned)i), err,
                                   "two elements of this list are named '%s'", a);
        }
        return 0;
    case KEY_REAL:
    case KEY_INT: {
        double v;
        if (t == CONFIG_TYPE_FLOAT && k->type == KEY_REAL)
            v = config_setting_get_float(s);
        else if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
            v = (double)config_setting_get_int64(s);
        else
            return fail_at(c, s, err, "must be %s", type_name(k->type));
        if (!isfinite(v))
            return fail_at(c, s, err, "must be finite");
        int below = !isnan(k->min) && ((k->flags & KEY_OPEN_MIN) ? v <= k->min : v < k->min);
        int above = !isnan(k->max) && v > k->max;
        if (below || above) {
            char range[128];
            snprintf(range, sizeof range, "%s%g, %g]", (k->flags & KEY_OPEN_MIN) ? "(" : "[",
                     isnan(k->min) ? -INFINITY : k->min, isnan(k->max) ? INFINITY : k->max);
            return fail_at(c, s, err, "%g is out of range %s%s%s", v, range, k->unit[0] ? " " : "", k->unit);
        }
        if (k->type == KEY_REAL && t != CONFIG_TYPE_FLOAT) {
            /* store ints of real keys as reals: one canonical form */
            config_setting_t *p = config_setting_parent(s);
            char name[128];
            snprintf(name, sizeof name, "%s", config_setting_name(s));
            unsigned line = config_setting_source_line(s);
            (void)line;
            config_setting_remove(p, name);
            config_setting_t *f = config_setting_add(p, name, CONFIG_TYPE_FLOAT);
            config_setting_set_float(f, v);
            return 1;
        }
        return 0;
    }
    case KEY_BOOL:
        if (t != CONFIG_TYPE_BOOL)
            return fail_at(c, s, err, "must be %s", type_name(k->type));
        return 0;
    case KEY_STRING:
        if (t != CONFIG_TYPE_STRING)
            return fail_at(c, s, err, "must be %s", type_name(k->type));
        if (k->choices && !in_choices(k->choices, config_setting_get_string(s)))
            return fail_at(c, s, err, "'%s' is not one of %s", config_setting_get_string(s), k->choices);
        return 0;
    }
    return 0;
}

/* The schema path of the parent of a key ("solids[].x0" -> "solids[]", "a.b" -> "a", "a" -> ""). */
static void schema_parent(const char *path, char *buf, size_t n)
{
    snprintf(buf, n, "%s", path);
    char *dot = strrchr(buf, '.');
    if (dot)
        *dot = '\0';
    else
        buf[0] = '\0';
}

static const char *schema_leaf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* All settings whose schema path is `spath` (there can be several: list elements). */
static int collect(config_setting_t *s, const char *spath, config_setting_t **out, int max, int n)
{
    char p[512];
    setting_path(s, 1, p, sizeof p);
    if (strcmp(p, spath) == 0) {
        if (n < max)
            out[n++] = s;
        return n;
    }
    size_t len = strlen(p);
    /* descend only along the prefix */
    if (len && (strncmp(spath, p, len) != 0 || (spath[len] != '.' && spath[len] != '[')))
        return n;
    int t = config_setting_type(s);
    if (t == CONFIG_TYPE_GROUP || t == CONFIG_TYPE_LIST) {
        int m = config_setting_length(s);
        for (int i = 0; i < m; i++)
            n = collect(config_setting_get_elem(s, (unsigned)i), spath, out, max, n);
    }
    return n;
}

int cfg_resolve(struct cfg *c, struct cfg_error *err)
{
    config_setting_t *root = config_root_setting(&c->lc);
    if (check_children(c, root, err))
        return -1;
    /* defaults, in table order: a group precedes its members */
    for (int i = 0; i < config_n_keys; i++) {
        const struct key_spec *k = &config_keys[i];
        char ppath[512];
        schema_parent(k->path, ppath, sizeof ppath);
        config_setting_t *parents[256];
        int np;
        if (ppath[0] == '\0') {
            parents[0] = root;
            np = 1;
        } else {
            np = collect(root, ppath, parents, 256, 0);
        }
        for (int j = 0; j < np; j++) {
            const char *leaf = schema_leaf(k->path);
            if (config_setting_get_member(parents[j], leaf))
                continue;
            if (k->def == NULL) {
                if (k->flags & KEY_OPTIONAL)
                    continue;
                char pp[512];
                setting_path(parents[j], 0, pp, sizeof pp);
                char full[600];
                snprintf(full, sizeof full, "%s%s%s", pp, pp[0] ? "." : "", leaf);
                return cfg_fail(c, pp[0] ? pp : full, err, "missing key '%s' (%s%s%s)", full, k->doc,
                                k->unit[0] ? ", " : "", k->unit);
            }
            if (k->type == KEY_GROUP) {
                config_setting_add(parents[j], leaf, CONFIG_TYPE_GROUP);
                continue;
            }
            if (k->type == KEY_LIST) {
                config_setting_add(parents[j], leaf, CONFIG_TYPE_LIST);
                continue;
            }
            config_t tmp;
            if (parse_value(&tmp, k->def)) {
                snprintf(err->msg, sizeof err->msg, "internal: bad default for %s", k->path);
                return -1;
            }
            put_value(parents[j], leaf, config_lookup(&tmp, "v"), k);
            config_destroy(&tmp);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ lookups */

int cfg_real(const struct cfg *c, const char *path, double *v)
{
    const config_setting_t *s = find_named(c, path);
    if (!s)
        return -1;
    if (config_setting_type(s) == CONFIG_TYPE_FLOAT)
        *v = config_setting_get_float(s);
    else if (config_setting_type(s) == CONFIG_TYPE_INT || config_setting_type(s) == CONFIG_TYPE_INT64)
        *v = (double)config_setting_get_int64(s);
    else
        return -1;
    return 0;
}

int cfg_int(const struct cfg *c, const char *path, int *v)
{
    const config_setting_t *s = find_named(c, path);
    if (!s || (config_setting_type(s) != CONFIG_TYPE_INT && config_setting_type(s) != CONFIG_TYPE_INT64))
        return -1;
    *v = (int)config_setting_get_int64(s);
    return 0;
}

int cfg_bool(const struct cfg *c, const char *path, int *v)
{
    const config_setting_t *s = find_named(c, path);
    if (!s || config_setting_type(s) != CONFIG_TYPE_BOOL)
        return -1;
    *v = config_setting_get_bool(s);
    return 0;
}

int cfg_string(const struct cfg *c, const char *path, const char **v)
{
    const config_setting_t *s = find_named(c, path);
    if (!s || config_setting_type(s) != CONFIG_TYPE_STRING)
        return -1;
    *v = config_setting_get_string(s);
    return 0;
}

int cfg_list_length(const struct cfg *c, const char *path)
{
    const config_setting_t *s = find_named(c, path);
    if (!s || (config_setting_type(s) != CONFIG_TYPE_LIST && config_setting_type(s) != CONFIG_TYPE_ARRAY))
        return 0;
    return config_setting_length(s);
}

int cfg_list_elem_path(const struct cfg *c, const char *list, int i, char *buf, size_t n)
{
    const config_setting_t *s = find_named(c, list);
    if (!s || i < 0 || i >= config_setting_length(s))
        return -1;
    setting_path(config_setting_get_elem(s, (unsigned)i), 0, buf, n);
    return 0;
}

/* ------------------------------------------------------------------ dump */

struct sbuf {
    char *p;
    size_t len, cap;
};

static void sb_printf(struct sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(struct sbuf *b, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int n = vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
        va_end(ap);
        if (n < 0)
            return;
        if (b->len + (size_t)n < b->cap) {
            b->len += (size_t)n;
            return;
        }
        b->cap = 2 * b->cap + (size_t)n + 64;
        b->p = realloc(b->p, b->cap);
        if (!b->p) {
            fprintf(stderr, "dfsph: out of memory\n");
            exit(1);
        }
    }
}

static void dump_string(struct sbuf *b, const char *s)
{
    sb_printf(b, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            sb_printf(b, "\\%c", *s);
        else if (*s == '\n')
            sb_printf(b, "\\n");
        else
            sb_printf(b, "%c", *s);
    }
    sb_printf(b, "\"");
}

static void dump_real(struct sbuf *b, double v)
{
    char tmp[64];
    snprintf(tmp, sizeof tmp, "%.17g", v);
    /* shortest text that reads back as the same double; without an exponent for
     * magnitudes people write that way (30.0, not 3e+01) */
    double a = fabs(v);
    int plain = a >= 1e-4 && a < 1e15;
    for (int prec = 1; prec <= 17; prec++) {
        char t2[64];
        snprintf(t2, sizeof t2, "%.*g", prec, v);
        if (plain && strpbrk(t2, "eE"))
            continue;
        if (strtod(t2, NULL) == v) {
            snprintf(tmp, sizeof tmp, "%s", t2);
            break;
        }
    }
    if (!strpbrk(tmp, ".eEni"))
        strcat(tmp, ".0");
    sb_printf(b, "%s", tmp);
}

static void dump_group(struct sbuf *b, const config_setting_t *g, const char *sprefix, int depth, int physics_only);

static void dump_setting(struct sbuf *b, const config_setting_t *s, const struct key_spec *k, int depth,
                         int physics_only)
{
    switch (k->type) {
    case KEY_REAL:
        dump_real(b, config_setting_type(s) == CONFIG_TYPE_FLOAT ? config_setting_get_float(s)
                                                                   : (double)config_setting_get_int64(s));
        break;
    case KEY_INT:
        sb_printf(b, "%lld", (long long)config_setting_get_int64(s));
        break;
    case KEY_BOOL:
        sb_printf(b, "%s", config_setting_get_bool(s) ? "true" : "false");
        break;
    case KEY_STRING:
        dump_string(b, config_setting_get_string(s));
        break;
    case KEY_GROUP:
        sb_printf(b, "{\n");
        dump_group(b, s, k->path, depth + 1, physics_only);
        sb_printf(b, "%*s}", 2 * depth, "");
        break;
    case KEY_LIST: {
        char ep[512];
        snprintf(ep, sizeof ep, "%s[]", k->path);
        int n = config_setting_length(s);
        sb_printf(b, "(");
        for (int i = 0; i < n; i++) {
            sb_printf(b, "%s\n%*s{\n", i ? "," : "", 2 * (depth + 1), "");
            dump_group(b, config_setting_get_elem(s, (unsigned)i), ep, depth + 2, physics_only);
            sb_printf(b, "%*s}", 2 * (depth + 1), "");
        }
        sb_printf(b, "%s)", n ? "\n" : "");
        break;
    }
    }
}

static void dump_group(struct sbuf *b, const config_setting_t *g, const char *sprefix, int depth, int physics_only)
{
    size_t plen = strlen(sprefix);
    for (int i = 0; i < config_n_keys; i++) {
        const struct key_spec *k = &config_keys[i];
        const char *leaf;
        if (plen == 0) {
            if (strchr(k->path, '.'))
                continue;
            leaf = k->path;
        } else {
            if (strncmp(k->path, sprefix, plen) != 0 || k->path[plen] != '.')
                continue;
            leaf = k->path + plen + 1;
            if (strchr(leaf, '.') || strchr(leaf, '['))
                continue;
        }
        if (physics_only && (k->flags & KEY_RUNCTL))
            continue;
        const config_setting_t *s = config_setting_get_member(g, leaf);
        if (!s)
            continue;
        sb_printf(b, "%*s%s = ", 2 * depth, "", leaf);
        dump_setting(b, s, k, depth, physics_only);
        sb_printf(b, ";\n");
    }
}

/* Flat "path = value;" lines of the physics keys, in table order (the fingerprint). */
static void dump_flat(struct sbuf *b, const config_setting_t *g, const char *sprefix, const char *nprefix)
{
    size_t plen = strlen(sprefix);
    for (int i = 0; i < config_n_keys; i++) {
        const struct key_spec *k = &config_keys[i];
        const char *leaf;
        if (plen == 0) {
            if (strchr(k->path, '.'))
                continue;
            leaf = k->path;
        } else {
            if (strncmp(k->path, sprefix, plen) != 0 || k->path[plen] != '.')
                continue;
            leaf = k->path + plen + 1;
            if (strchr(leaf, '.') || strchr(leaf, '['))
                continue;
        }
        if (k->flags & KEY_RUNCTL)
            continue;
        const config_setting_t *s = config_setting_get_member(g, leaf);
        if (!s)
            continue;
        char npath[512];
        snprintf(npath, sizeof npath, "%s%s%s", nprefix, nprefix[0] ? "." : "", leaf);
        if (k->type == KEY_GROUP) {
            dump_flat(b, s, k->path, npath);
        } else if (k->type == KEY_LIST) {
            char ep[512];
            snprintf(ep, sizeof ep, "%s[]", k->path);
            for (int e = 0; e < config_setting_length(s); e++) {
                const config_setting_t *el = config_setting_get_elem(s, (unsigned)e);
                const char *nm;
                char epath[600];
                if (config_setting_lookup_string(el, "name", &nm) == CONFIG_TRUE)
                    snprintf(epath, sizeof epath, "%s.%s", npath, nm);
                else
                    snprintf(epath, sizeof epath, "%s[%d]", npath, e);
                dump_flat(b, el, ep, epath);
            }
        } else {
            sb_printf(b, "%s = ", npath);
            dump_setting(b, s, k, 0, 1);
            sb_printf(b, ";\n");
        }
    }
}

char *cfg_dump(const struct cfg *c, int physics_only)
{
    struct sbuf b = {malloc(4096), 0, 4096};
    if (!b.p) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
    b.p[0] = '\0';
    if (physics_only)
        dump_flat(&b, config_root_setting(&c->lc), "", "");
    else
        dump_group(&b, config_root_setting(&c->lc), "", 0, 0);
    return b.p;
}

/* ------------------------------------------------------------------ docs */

void config_keys_markdown(FILE *f)
{
    fprintf(f, "| key | type | default | range / choices | unit | meaning |\n");
    fprintf(f, "|---|---|---|---|---|---|\n");
    for (int i = 0; i < config_n_keys; i++) {
        const struct key_spec *k = &config_keys[i];
        const char *t = k->type == KEY_REAL     ? "real"
                        : k->type == KEY_INT    ? "int"
                        : k->type == KEY_BOOL   ? "bool"
                        : k->type == KEY_STRING ? "string"
                        : k->type == KEY_GROUP  ? "group"
                                                : "list";
        char range[128] = "";
        if (k->choices)
            snprintf(range, sizeof range, "%s", k->choices);
        else if (!isnan(k->min) || !isnan(k->max))
            snprintf(range, sizeof range, "%s%g, %g]", (k->flags & KEY_OPEN_MIN) ? "(" : "[",
                     isnan(k->min) ? -INFINITY : k->min, isnan(k->max) ? INFINITY : k->max);
        const char *def = k->def ? k->def : ((k->flags & KEY_OPTIONAL) ? "(none)" : "**required**");
        fprintf(f, "| `%s` | %s | %s | %s | %s | %s%s |\n", k->path, t,
                (k->type == KEY_GROUP) ? "" : def, range, k->unit, k->doc,
                (k->flags & KEY_RUNCTL) ? " (run control)" : "");
    }
}
