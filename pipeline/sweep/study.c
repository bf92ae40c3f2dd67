/* study.c -- study files and their case matrix; see study.h. */
#include "study.h"

#include <errno.h>
#include <libconfig.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "sweep_util.h"

/* What a parse needs to name things in messages. */
struct parse {
    const char *file;
    char *err;
    size_t n;
};

static int line_of(const config_setting_t *s) { return s ? (int)config_setting_source_line(s) : 0; }

static int fail(struct parse *p, const config_setting_t *s, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail(struct parse *p, const config_setting_t *s, const char *key, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    const char *file = s && config_setting_source_file(s) ? config_setting_source_file(s) : p->file;
    int line = line_of(s);
    if (line > 0)
        snprintf(p->err, p->n, "%s:%d: key '%s': %s", file, line, key, msg);
    else
        snprintf(p->err, p->n, "%s: key '%s': %s", file, key, msg);
    return -1;
}

static void join_key(char *buf, size_t n, const char *parent, const char *member)
{
    snprintf(buf, n, "%s%s%s", parent, parent[0] ? "." : "", member);
}

/* Every member of group g must be one of `allowed` (NULL-terminated). */
static int check_members(struct parse *p, const config_setting_t *g, const char *path, const char *const *allowed)
{
    for (int i = 0; i < config_setting_length(g); i++) {
        const config_setting_t *m = config_setting_get_elem(g, (unsigned)i);
        const char *name = config_setting_name(m);
        int ok = 0;
        for (int k = 0; allowed[k] && !ok; k++)
            ok = strcmp(name, allowed[k]) == 0;
        if (!ok) {
            char known[400] = "", key[300];
            for (int k = 0; allowed[k]; k++)
                snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", k ? ", " : "", allowed[k]);
            join_key(key, sizeof key, path, name);
            return fail(p, m, key, "unknown key (known here: %s)", known);
        }
    }
    return 0;
}

/* A string member; absent: *out = NULL, an error if required. */
static int get_string(struct parse *p, const config_setting_t *g, const char *path, const char *member,
                      int required, char **out)
{
    char key[300];
    join_key(key, sizeof key, path, member);
    *out = NULL;
    const config_setting_t *m = config_setting_get_member(g, member);
    if (!m)
        return required ? fail(p, g, key, "missing (a string is needed)") : 0;
    if (config_setting_type(m) != CONFIG_TYPE_STRING)
        return fail(p, m, key, "must be a string (in double quotes)");
    *out = xstrdup(config_setting_get_string(m));
    return 0;
}

static int get_real(struct parse *p, const config_setting_t *g, const char *path, const char *member, int *has,
                    double *v)
{
    char key[300];
    join_key(key, sizeof key, path, member);
    *has = 0;
    const config_setting_t *m = config_setting_get_member(g, member);
    if (!m)
        return 0;
    int t = config_setting_type(m);
    if (t != CONFIG_TYPE_FLOAT && t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64)
        return fail(p, m, key, "must be a number");
    *v = t == CONFIG_TYPE_FLOAT ? config_setting_get_float(m) : (double)config_setting_get_int64(m);
    *has = 1;
    return 0;
}

static int get_kind(struct parse *p, const config_setting_t *g, const char *path, char **kind)
{
    if (get_string(p, g, path, "kind", 0, kind) != 0)
        return -1;
    if (*kind && strcmp(*kind, "free") && strcmp(*kind, "closed") && strcmp(*kind, "open")) {
        char key[300];
        join_key(key, sizeof key, path, "kind");
        return fail(p, config_setting_get_member(g, "kind"), key, "'%s' is not one of free, closed, open", *kind);
    }
    return 0;
}

/* An override "key=value": a key before the '='. */
static int check_override(struct parse *p, const config_setting_t *s, const char *key, const char *text)
{
    const char *eq = strchr(text, '=');
    if (!eq || eq == text)
        return fail(p, s, key, "'%s' is not an override key=value (e.g. \"resolution.dx=0.005\")", text);
    for (const char *c = text; c < eq; c++)
        if (*c == ' ' || *c == '\t')
            return fail(p, s, key, "'%s': no spaces in the key of an override", text);
    /* cases.overrides and `plan` hold one override a line, and the solver's
     * messages quote them: a control character would split or garble them */
    for (const unsigned char *c = (const unsigned char *)text; *c; c++)
        if (*c < 0x20 || *c == 0x7f)
            return fail(p, s, key, "an override holds a control character (byte 0x%02x at offset %d)", *c,
                        (int)((const char *)c - text));
    return 0;
}

/* A list or array of override strings: member `member` of g (absent: none), or g itself if member is NULL. */
static int get_set_list(struct parse *p, const config_setting_t *g, const char *path, const char *member,
                        char ***out, int *n_out)
{
    char key[300];
    if (member)
        join_key(key, sizeof key, path, member);
    else
        snprintf(key, sizeof key, "%s", path);
    *out = NULL;
    *n_out = 0;
    const config_setting_t *m = member ? config_setting_get_member(g, member) : g;
    if (!m)
        return 0;
    int t = config_setting_type(m);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
        return fail(p, m, key, "must be a list of overrides [\"key=value\", ...]");
    int n = config_setting_length(m);
    char **list = xrealloc(NULL, sizeof *list * (size_t)(n + 1));
    for (int i = 0; i < n; i++) {
        const config_setting_t *e = config_setting_get_elem(m, (unsigned)i);
        char ekey[320];
        snprintf(ekey, sizeof ekey, "%s[%d]", key, i);
        if (config_setting_type(e) != CONFIG_TYPE_STRING || check_override(p, e, ekey, config_setting_get_string(e))) {
            if (config_setting_type(e) != CONFIG_TYPE_STRING)
                fail(p, e, ekey, "must be a string \"key=value\"");
            for (int k = 0; k < i; k++)
                free(list[k]);
            free(list);
            return -1;
        }
        list[i] = xstrdup(config_setting_get_string(e));
    }
    *out = list;
    *n_out = n;
    return 0;
}

static void free_list(char **l, int n)
{
    for (int i = 0; i < n; i++)
        free(l[i]);
    free(l);
}

/* A scalar value: its --set text, its plain text, and its number if it is one. */
static int scalar_value(struct parse *p, const config_setting_t *v, const char *key, struct study_level *lv)
{
    char buf[64];
    switch (config_setting_type(v)) {
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        snprintf(buf, sizeof buf, "%lld", config_setting_get_int64(v));
        lv->has_num = 1;
        lv->num = (double)config_setting_get_int64(v);
        lv->value_text = xstrdup(buf);
        lv->value_plain = xstrdup(buf);
        return 0;
    case CONFIG_TYPE_FLOAT:
        fmt_double(config_setting_get_float(v), buf, sizeof buf);
        lv->has_num = 1;
        lv->num = config_setting_get_float(v);
        lv->value_text = xstrdup(buf);
        lv->value_plain = xstrdup(buf);
        return 0;
    case CONFIG_TYPE_BOOL:
        lv->value_text = xstrdup(config_setting_get_bool(v) ? "true" : "false");
        lv->value_plain = xstrdup(lv->value_text);
        return 0;
    case CONFIG_TYPE_STRING: {
        const char *s = config_setting_get_string(v);
        struct strbuf b = {0};
        sb_add(&b, "\"");
        for (const char *c = s; *c; c++) {
            char one[3] = {*c, 0, 0};
            if (*c == '"' || *c == '\\') {
                one[0] = '\\';
                one[1] = *c;
            }
            sb_add(&b, one);
        }
        sb_add(&b, "\"");
        lv->value_text = sb_take(&b);
        lv->value_plain = xstrdup(s);
        return 0;
    }
    default:
        return fail(p, v, key, "must be a number, a string or true/false");
    }
}

/* The label template: "{}" stands for the value. */
static char *expand_label(const char *tmpl, const char *value)
{
    struct strbuf b = {0};
    for (const char *c = tmpl; *c;) {
        if (c[0] == '{' && c[1] == '}') {
            sb_add(&b, value);
            c += 2;
        } else {
            char one[2] = {*c, 0};
            sb_add(&b, one);
            c++;
        }
    }
    return sb_take(&b);
}

static int valid_name(const char *s)
{
    if (!*s)
        return 0;
    for (const char *c = s; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_'))
            return 0;
    return !(s[0] >= '0' && s[0] <= '9');
}

/* A case id names a directory: letters, digits and . _ + - only, not starting with '.' or '-'. */
static int valid_id(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 100 || s[0] == '.' || s[0] == '-')
        return 0;
    for (const char *c = s; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_' ||
              *c == '.' || *c == '+' || *c == '-'))
            return 0;
    return 1;
}

/* A label is a piece of a case id, so only the id's characters: no '/', no
 * spaces or shell characters (valid_id checks the joined id's first character). */
static int valid_label(const char *s)
{
    for (const char *c = s; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_' ||
              *c == '.' || *c == '+' || *c == '-'))
            return 0;
    return strlen(s) <= 100;
}

static void level_free(struct study_level *l)
{
    free(l->label);
    free(l->value_text);
    free(l->value_plain);
    free_list(l->set, l->n_set);
    free(l->kind);
}

static int parse_axis(struct parse *p, const config_setting_t *a, int index, struct study_axis *ax)
{
    static const char *const allowed[] = {"name", "key", "column", "values", "label", "levels", NULL};
    char path[64];
    snprintf(path, sizeof path, "axes[%d]", index);
    memset(ax, 0, sizeof *ax);
    ax->line = line_of(a);
    if (config_setting_type(a) != CONFIG_TYPE_GROUP)
        return fail(p, a, path, "an axis is a group { name = ...; ... }");
    if (check_members(p, a, path, allowed) || get_string(p, a, path, "name", 1, &ax->name) ||
        get_string(p, a, path, "key", 0, &ax->key) || get_string(p, a, path, "column", 0, &ax->column))
        return -1;
    char key[120];
    if (!valid_name(ax->name)) {
        join_key(key, sizeof key, path, "name");
        return fail(p, config_setting_get_member(a, "name"), key, "'%s' is not a name (letters, digits, _)",
                    ax->name);
    }
    if (ax->column && strcmp(ax->column, "theta_deg") && strcmp(ax->column, "hc_m")) {
        join_key(key, sizeof key, path, "column");
        return fail(p, config_setting_get_member(a, "column"), key, "'%s' is not one of theta_deg, hc_m",
                    ax->column);
    }
    const config_setting_t *values = config_setting_get_member(a, "values");
    const config_setting_t *levels = config_setting_get_member(a, "levels");
    if (!values == !levels)
        return fail(p, a, path, "give either values = [...] (with key) or levels = ( {...}, ... )");
    if (values) {
        join_key(key, sizeof key, path, "values");
        int t = config_setting_type(values);
        if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
            return fail(p, values, key, "must be a list of values [v1, v2, ...]");
        if (!ax->key)
            return fail(p, a, path, "an axis with values needs the scene key they set: key = \"...\"");
        char *tmpl = NULL;
        if (get_string(p, a, path, "label", 0, &tmpl))
            return -1;
        ax->n_levels = config_setting_length(values);
        ax->levels = xrealloc(NULL, sizeof *ax->levels * (size_t)(ax->n_levels + 1));
        memset(ax->levels, 0, sizeof *ax->levels * (size_t)ax->n_levels);
        for (int i = 0; i < ax->n_levels; i++) {
            const config_setting_t *v = config_setting_get_elem(values, (unsigned)i);
            char ekey[140];
            snprintf(ekey, sizeof ekey, "%s[%d]", key, i);
            struct study_level *lv = &ax->levels[i];
            lv->line = line_of(v);
            if (scalar_value(p, v, ekey, lv)) {
                free(tmpl);
                return -1;
            }
            lv->label = expand_label(tmpl ? tmpl : "{}", lv->value_plain);
            if (lv->label[0] && !valid_label(lv->label)) {
                free(tmpl);
                return fail(p, v, ekey, "the label '%s' of this value cannot be part of a case id (letters, "
                            "digits, . _ + -; ids name directories under the results folder)", lv->label);
            }
        }
        free(tmpl);
    } else {
        static const char *const lallowed[] = {"label", "value", "set", "kind", NULL};
        join_key(key, sizeof key, path, "levels");
        if (config_setting_get_member(a, "label"))
            return fail(p, config_setting_get_member(a, "label"), path,
                        "label is for values = [...]; each level has its own label");
        if (config_setting_type(levels) != CONFIG_TYPE_LIST)
            return fail(p, levels, key, "must be a list of groups ( { label = ...; ... }, ... )");
        ax->n_levels = config_setting_length(levels);
        ax->levels = xrealloc(NULL, sizeof *ax->levels * (size_t)(ax->n_levels + 1));
        memset(ax->levels, 0, sizeof *ax->levels * (size_t)ax->n_levels);
        for (int i = 0; i < ax->n_levels; i++) {
            const config_setting_t *l = config_setting_get_elem(levels, (unsigned)i);
            char lpath[140];
            snprintf(lpath, sizeof lpath, "%s[%d]", key, i);
            struct study_level *lv = &ax->levels[i];
            lv->line = line_of(l);
            if (config_setting_type(l) != CONFIG_TYPE_GROUP)
                return fail(p, l, lpath, "a level is a group { label = ...; value = ...; set = [...]; }");
            if (check_members(p, l, lpath, lallowed) || get_string(p, l, lpath, "label", 0, &lv->label) ||
                get_set_list(p, l, lpath, "set", &lv->set, &lv->n_set) || get_kind(p, l, lpath, &lv->kind))
                return -1;
            if (!lv->label)
                lv->label = xstrdup("");
            if (lv->label[0] && !valid_label(lv->label)) {
                char lkey[160];
                join_key(lkey, sizeof lkey, lpath, "label");
                return fail(p, config_setting_get_member(l, "label"), lkey,
                            "'%s' cannot be part of a case id (letters, digits, . _ + -; ids name directories "
                            "under the results folder)", lv->label);
            }
            const config_setting_t *v = config_setting_get_member(l, "value");
            char vkey[160];
            join_key(vkey, sizeof vkey, lpath, "value");
            if (v && scalar_value(p, v, vkey, lv))
                return -1;
            if (v && !ax->key)
                return fail(p, v, vkey, "a level value needs the axis' scene key: key = \"...\" in the axis");
            if (!v && !lv->label[0] && lv->n_set == 0)
                return fail(p, l, lpath, "an empty level: give it a label, a value or overrides");
        }
    }
    if (ax->n_levels == 0)
        return fail(p, values ? values : levels, key, "an axis needs at least one value");
    for (int i = 0; i < ax->n_levels; i++) {
        struct study_level *lv = &ax->levels[i];
        snprintf(key, sizeof key, "%s.%s[%d]", path, values ? "values" : "levels", i);
        if (ax->column && lv->value_text && !lv->has_num)
            return fail(p, a, key, "the column %s needs numbers, not '%s'", ax->column, lv->value_plain);
        for (int j = 0; j < i; j++)
            if (strcmp(ax->levels[j].label, lv->label) == 0 && lv->label[0]) {
                snprintf(p->err, p->n, "%s:%d: key '%s': label '%s' is also the label of line %d", p->file,
                         lv->line, key, lv->label, ax->levels[j].line);
                return -1;
            }
    }
    return 0;
}

static int parse_entry(struct parse *p, const config_setting_t *e, int index, struct study_entry *en)
{
    static const char *const allowed[] = {"id", "set", "theta_deg", "hc_m", "kind", NULL};
    char path[64];
    snprintf(path, sizeof path, "cases[%d]", index);
    memset(en, 0, sizeof *en);
    en->line = line_of(e);
    if (config_setting_type(e) != CONFIG_TYPE_GROUP)
        return fail(p, e, path, "a case is a group { id = \"...\"; set = [...]; }");
    if (check_members(p, e, path, allowed) || get_string(p, e, path, "id", 1, &en->id) ||
        get_set_list(p, e, path, "set", &en->set, &en->n_set) ||
        get_real(p, e, path, "theta_deg", &en->has_theta, &en->theta_deg) ||
        get_real(p, e, path, "hc_m", &en->has_hc, &en->hc_m) || get_kind(p, e, path, &en->kind))
        return -1;
    if (!valid_id(en->id)) {
        char key[120];
        join_key(key, sizeof key, path, "id");
        return fail(p, config_setting_get_member(e, "id"), key,
                    "'%s' is not a case id (letters, digits, . _ + -; it names a directory)", en->id);
    }
    return 0;
}

/* report = { snapshot_cases = [ "ID", ... ]; }: what dfsph-post draws the flow fields
 * of (pipeline/post/post_runs.c reads it); checked here, so that a typo is caught
 * before the runs, not after */
static int parse_report(struct parse *p, const config_setting_t *root)
{
    static const char *const allowed[] = {"snapshot_cases", NULL};
    const config_setting_t *r = config_setting_get_member(root, "report");
    if (!r)
        return 0;
    if (!config_setting_is_group(r))
        return fail(p, r, "report", "must be a group { snapshot_cases = [...]; }");
    if (check_members(p, r, "report", allowed))
        return -1;
    const config_setting_t *l = config_setting_get_member(r, "snapshot_cases");
    if (!l)
        return 0;
    int t = config_setting_type(l);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
        return fail(p, l, "report.snapshot_cases", "must be a list of case ids [\"I25\", ...]");
    for (int i = 0; i < config_setting_length(l); i++)
        if (config_setting_type(config_setting_get_elem(l, (unsigned)i)) != CONFIG_TYPE_STRING)
            return fail(p, l, "report.snapshot_cases", "element %d is not a string (a case id)", i + 1);
    return 0;
}

/* stem = { box = [x0, x1, y0, y1]; }: the cases differ only in solids inside the box,
 * so that their runs share the approach flow (solver/stem.h; dfsph-sweep run passes
 * --stem-dir and --stem-box) */
static int parse_stem(struct parse *p, const config_setting_t *root, struct study *s)
{
    static const char *const allowed[] = {"box", NULL};
    const config_setting_t *g = config_setting_get_member(root, "stem");
    if (!g)
        return 0;
    if (!config_setting_is_group(g))
        return fail(p, g, "stem", "must be a group { box = [x0, x1, y0, y1]; }");
    if (check_members(p, g, "stem", allowed))
        return -1;
    const config_setting_t *b = config_setting_get_member(g, "box");
    if (!b)
        return fail(p, g, "stem.box", "missing: [x0, x1, y0, y1] in m");
    int t = config_setting_type(b);
    if ((t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST) || config_setting_length(b) != 4)
        return fail(p, b, "stem.box", "must be four numbers [x0, x1, y0, y1] in m");
    for (int i = 0; i < 4; i++) {
        const config_setting_t *e = config_setting_get_elem(b, (unsigned)i);
        int te = config_setting_type(e);
        if (te != CONFIG_TYPE_FLOAT && te != CONFIG_TYPE_INT && te != CONFIG_TYPE_INT64)
            return fail(p, b, "stem.box", "element %d is not a number", i + 1);
        s->stem_box[i] = te == CONFIG_TYPE_FLOAT ? config_setting_get_float(e) : (double)config_setting_get_int64(e);
        if (!isfinite(s->stem_box[i]))
            return fail(p, b, "stem.box", "element %d is not finite", i + 1);
    }
    if (!(s->stem_box[0] < s->stem_box[1] && s->stem_box[2] < s->stem_box[3]))
        return fail(p, b, "stem.box", "needs x0 < x1 and y0 < y1");
    s->has_stem = 1;
    return 0;
}

static int parse_root(struct parse *p, const config_setting_t *root, struct study *s)
{
    static const char *const allowed[] = {"scene", "description", "set", "presets", "default_preset",
                                          "id_separator", "axes", "exclude", "cases", "report", "stem", NULL};
    if (check_members(p, root, "", allowed) || get_string(p, root, "", "scene", 1, &s->scene) ||
        get_string(p, root, "", "description", 0, &s->description) ||
        get_string(p, root, "", "default_preset", 0, &s->default_preset) ||
        get_string(p, root, "", "id_separator", 0, &s->separator) ||
        get_set_list(p, root, "", "set", &s->set, &s->n_set))
        return -1;
    if (parse_report(p, root) || parse_stem(p, root, s))
        return -1;
    if (!s->separator)
        s->separator = xstrdup("-");
    if (!s->scene[0])
        return fail(p, config_setting_get_member(root, "scene"), "scene", "empty");
    /* looked up as dfsph-solve does: a path, or a name in configs/ of the current directory */
    char scene_file[1200];
    snprintf(scene_file, sizeof scene_file, "configs/%s.cfg", s->scene);
    if (!path_exists(s->scene) && (strchr(s->scene, '/') || !path_exists(scene_file)))
        return fail(p, config_setting_get_member(root, "scene"), "scene",
                    "no scene '%s' (neither a file nor %s; run from the project root)", s->scene, scene_file);

    const config_setting_t *pr = config_setting_get_member(root, "presets");
    if (pr) {
        s->presets_line = line_of(pr);
        if (config_setting_type(pr) != CONFIG_TYPE_GROUP)
            return fail(p, pr, "presets", "must be a group { name = [\"key=value\", ...]; ... }");
        int n = config_setting_length(pr);
        s->presets = xrealloc(NULL, sizeof *s->presets * (size_t)(n + 1));
        memset(s->presets, 0, sizeof *s->presets * (size_t)(n + 1));
        for (int i = 0; i < n; i++) {
            const config_setting_t *e = config_setting_get_elem(pr, (unsigned)i);
            struct study_preset *ps = &s->presets[s->n_presets++];
            ps->name = xstrdup(config_setting_name(e));
            ps->line = line_of(e);
            char key[200];
            join_key(key, sizeof key, "presets", ps->name);
            if (get_set_list(p, e, key, NULL, &ps->set, &ps->n_set))
                return -1;
        }
    }
    if (s->default_preset && !study_preset(s, s->default_preset)) {
        char names[300];
        study_preset_names(s, names, sizeof names);
        return fail(p, config_setting_get_member(root, "default_preset"), "default_preset",
                    "no preset '%s' in presets (the presets are: %s)", s->default_preset, names[0] ? names : "none");
    }

    const config_setting_t *axes = config_setting_get_member(root, "axes");
    if (axes) {
        if (config_setting_type(axes) != CONFIG_TYPE_LIST)
            return fail(p, axes, "axes", "must be a list of groups ( { name = ...; ... }, ... )");
        int n = config_setting_length(axes);
        s->axes = xrealloc(NULL, sizeof *s->axes * (size_t)(n + 1));
        memset(s->axes, 0, sizeof *s->axes * (size_t)(n + 1));
        for (int i = 0; i < n; i++) {
            s->n_axes++;
            if (parse_axis(p, config_setting_get_elem(axes, (unsigned)i), i, &s->axes[i]))
                return -1;
            for (int j = 0; j < i; j++) {
                char key[64];
                snprintf(key, sizeof key, "axes[%d]", i);
                if (strcmp(s->axes[j].name, s->axes[i].name) == 0)
                    return fail(p, config_setting_get_elem(axes, (unsigned)i), key,
                                "axis name '%s' is also the name of axes[%d]", s->axes[i].name, j);
                if (s->axes[i].column && s->axes[j].column && strcmp(s->axes[i].column, s->axes[j].column) == 0)
                    return fail(p, config_setting_get_elem(axes, (unsigned)i), key,
                                "column '%s' is also the column of axes[%d]", s->axes[i].column, j);
            }
        }
    }

    const config_setting_t *ex = config_setting_get_member(root, "exclude");
    if (ex) {
        int t = config_setting_type(ex);
        if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
            return fail(p, ex, "exclude", "must be a list of case ids [\"I15-H5\", ...]");
        int n = config_setting_length(ex);
        s->exclude = xrealloc(NULL, sizeof *s->exclude * (size_t)(n + 1));
        s->exclude_line = xrealloc(NULL, sizeof *s->exclude_line * (size_t)(n + 1));
        for (int i = 0; i < n; i++) {
            const config_setting_t *e = config_setting_get_elem(ex, (unsigned)i);
            if (config_setting_type(e) != CONFIG_TYPE_STRING) {
                char key[64];
                snprintf(key, sizeof key, "exclude[%d]", i);
                return fail(p, e, key, "must be a case id in double quotes");
            }
            s->exclude[s->n_exclude] = xstrdup(config_setting_get_string(e));
            s->exclude_line[s->n_exclude++] = line_of(e);
        }
    }

    const config_setting_t *cs = config_setting_get_member(root, "cases");
    if (cs) {
        if (config_setting_type(cs) != CONFIG_TYPE_LIST)
            return fail(p, cs, "cases", "must be a list of groups ( { id = \"...\"; set = [...]; }, ... )");
        int n = config_setting_length(cs);
        s->entries = xrealloc(NULL, sizeof *s->entries * (size_t)(n + 1));
        memset(s->entries, 0, sizeof *s->entries * (size_t)(n + 1));
        for (int i = 0; i < n; i++) {
            s->n_entries++;
            if (parse_entry(p, config_setting_get_elem(cs, (unsigned)i), i, &s->entries[i]))
                return -1;
        }
    }
    if (s->n_axes == 0 && s->n_entries == 0)
        return fail(p, root, "axes", "the study has no cases: give axes = (...) or cases = (...)");
    return 0;
}

static char *base_name(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    char *name = xstrdup(b);
    size_t n = strlen(name);
    if (n > 4 && strcmp(name + n - 4, ".cfg") == 0)
        name[n - 4] = '\0';
    return name;
}

int study_load(const char *path, struct study *s, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    s->path = xstrdup(path);
    s->name = base_name(path);
    struct parse p = {path, err, n};
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, n, "%s: cannot open the study file: %s", path, strerror(errno));
        return -1;
    }
    fclose(f);
    if (!valid_id(s->name) || strchr(s->name, '+')) {
        snprintf(err, n, "%s: '%s' cannot name a study (letters, digits, . _ -)", path, s->name);
        return -1;
    }
    config_t cfg;
    config_init(&cfg);
    if (config_read_file(&cfg, path) != CONFIG_TRUE) {
        snprintf(err, n, "%s:%d: syntax error: %s", config_error_file(&cfg) ? config_error_file(&cfg) : path,
                 config_error_line(&cfg), config_error_text(&cfg));
        config_destroy(&cfg);
        return -1;
    }
    int rc = parse_root(&p, config_root_setting(&cfg), s);
    config_destroy(&cfg);
    return rc;
}

void study_free(struct study *s)
{
    free(s->path);
    free(s->name);
    free(s->scene);
    free(s->description);
    free(s->default_preset);
    free(s->separator);
    free_list(s->set, s->n_set);
    for (int i = 0; i < s->n_presets; i++) {
        free(s->presets[i].name);
        free_list(s->presets[i].set, s->presets[i].n_set);
    }
    free(s->presets);
    for (int i = 0; i < s->n_axes; i++) {
        struct study_axis *a = &s->axes[i];
        free(a->name);
        free(a->key);
        free(a->column);
        for (int k = 0; k < a->n_levels; k++)
            level_free(&a->levels[k]);
        free(a->levels);
    }
    free(s->axes);
    free_list(s->exclude, s->n_exclude);
    free(s->exclude_line);
    for (int i = 0; i < s->n_entries; i++) {
        free(s->entries[i].id);
        free_list(s->entries[i].set, s->entries[i].n_set);
        free(s->entries[i].kind);
    }
    free(s->entries);
    memset(s, 0, sizeof *s);
}

const struct study_preset *study_preset(const struct study *s, const char *name)
{
    for (int i = 0; i < s->n_presets; i++)
        if (strcmp(s->presets[i].name, name) == 0)
            return &s->presets[i];
    return NULL;
}

void study_preset_names(const struct study *s, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int i = 0; i < s->n_presets; i++)
        snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", i ? ", " : "", s->presets[i].name);
}

static void add_set(struct study_case *c, char **set, int n)
{
    c->set = xrealloc(c->set, sizeof *c->set * (size_t)(c->n_set + n + 1));
    for (int i = 0; i < n; i++)
        c->set[c->n_set++] = xstrdup(set[i]);
}

static void case_free(struct study_case *c)
{
    free(c->id);
    free(c->kind);
    free(c->axes);
    free_list(c->set, c->n_set);
}

void study_cases_free(struct study_case *c, int n)
{
    for (int i = 0; i < n; i++)
        case_free(&c[i]);
    free(c);
}

char *study_case_overrides(const struct study_case *c)
{
    struct strbuf b = {0};
    for (int i = 0; i < c->n_set; i++)
        sb_printf(&b, "%s\n", c->set[i]);
    return sb_take(&b);
}

int study_expand(const struct study *s, const char *preset, struct study_case **cases, int *n_cases, char *err,
                 size_t n)
{
    *cases = NULL;
    *n_cases = 0;
    const struct study_preset *ps = NULL;
    if (preset && preset[0]) {
        ps = study_preset(s, preset);
        if (!ps) {
            char names[300];
            study_preset_names(s, names, sizeof names);
            if (s->n_presets)
                snprintf(err, n, "%s:%d: key 'presets': no preset '%s' (the presets are: %s)", s->path,
                         s->presets_line, preset, names);
            else
                snprintf(err, n, "%s: key 'presets': no preset '%s': the study has no presets", s->path, preset);
            return -1;
        }
    }
    /* the product of the axes, the first axis outermost */
    long total = 1;
    for (int a = 0; a < s->n_axes; a++) {
        total *= s->axes[a].n_levels;
        if (total > 100000) {
            snprintf(err, n, "%s:%d: key 'axes': more than 100000 cases", s->path, s->axes[a].line);
            return -1;
        }
    }
    if (s->n_axes == 0)
        total = 0;
    struct study_case *c = xrealloc(NULL, sizeof *c * (size_t)(total + s->n_entries + 1));
    int nc = 0;
    int *idx = xrealloc(NULL, sizeof *idx * (size_t)(s->n_axes + 1));
    for (long k = 0; k < total; k++) {
        long rest = k;
        for (int a = s->n_axes - 1; a >= 0; a--) {
            idx[a] = (int)(rest % s->axes[a].n_levels);
            rest /= s->axes[a].n_levels;
        }
        struct study_case *cs = &c[nc];
        memset(cs, 0, sizeof *cs);
        struct strbuf id = {0}, axes = {0};
        add_set(cs, s->set, s->n_set);
        if (ps)
            add_set(cs, ps->set, ps->n_set);
        for (int a = 0; a < s->n_axes; a++) {
            const struct study_axis *ax = &s->axes[a];
            const struct study_level *lv = &ax->levels[idx[a]];
            if (lv->label[0]) {
                if (id.len)
                    sb_add(&id, s->separator);
                sb_add(&id, lv->label);
            }
            sb_printf(&axes, "%s=%s\n", ax->name, lv->value_plain ? lv->value_plain : lv->label);
            if (lv->value_text) {
                char *ov = xrealloc(NULL, strlen(ax->key) + strlen(lv->value_text) + 2);
                sprintf(ov, "%s=%s", ax->key, lv->value_text);
                add_set(cs, &ov, 1);
                free(ov);
            }
            add_set(cs, lv->set, lv->n_set);
            if (ax->column && lv->has_num) {
                if (strcmp(ax->column, "theta_deg") == 0) {
                    cs->has_theta = 1;
                    cs->theta_deg = lv->num;
                } else {
                    cs->has_hc = 1;
                    cs->hc_m = lv->num;
                }
            }
            if (lv->kind) {
                free(cs->kind);
                cs->kind = xstrdup(lv->kind);
            }
        }
        cs->id = sb_take(&id);
        cs->axes = sb_take(&axes);
        nc++;
        if (!valid_id(cs->id)) {
            snprintf(err, n, "%s:%d: key 'axes': the labels of case %ld make '%s', which is not a case id "
                     "(letters, digits, . _ + -; it names a directory)",
                     s->path, s->axes[0].line, k + 1, cs->id);
            goto fail;
        }
        for (int j = 0; j < nc - 1; j++)
            if (strcmp(c[j].id, cs->id) == 0) {
                snprintf(err, n, "%s:%d: key 'axes': two cases get the id '%s': give the levels labels that "
                         "tell them apart", s->path, s->axes[0].line, cs->id);
                goto fail;
            } else if (strcasecmp(c[j].id, cs->id) == 0) {
                /* one directory on a case-insensitive file system (macOS, some NFS and SMB shares) */
                snprintf(err, n, "%s:%d: key 'axes': the ids '%s' and '%s' differ only in case, and would share "
                         "a run directory on a case-insensitive file system", s->path, s->axes[0].line, c[j].id,
                         cs->id);
                goto fail;
            }
    }
    free(idx);
    idx = NULL;
    /* exclusions */
    for (int e = 0; e < s->n_exclude; e++) {
        int found = -1;
        for (int j = 0; j < nc && found < 0; j++)
            if (strcmp(c[j].id, s->exclude[e]) == 0)
                found = j;
        if (found < 0) {
            snprintf(err, n, "%s:%d: key 'exclude[%d]': '%s' is not a case of the axes", s->path,
                     s->exclude_line[e], e, s->exclude[e]);
            goto fail;
        }
        case_free(&c[found]);
        memmove(&c[found], &c[found + 1], sizeof *c * (size_t)(nc - found - 1));
        nc--;
    }
    /* cases: amendments of the matrix, or the cases of a study without axes */
    for (int e = 0; e < s->n_entries; e++) {
        const struct study_entry *en = &s->entries[e];
        struct study_case *cs = NULL;
        for (int j = 0; j < nc && !cs; j++)
            if (strcmp(c[j].id, en->id) == 0)
                cs = &c[j];
            else if (strcasecmp(c[j].id, en->id) == 0) {
                snprintf(err, n, "%s:%d: key 'cases[%d].id': '%s' and '%s' differ only in case, and would share "
                         "a run directory on a case-insensitive file system", s->path, en->line, e, en->id, c[j].id);
                goto fail;
            }
        if (!cs && s->n_axes > 0) {
            snprintf(err, n, "%s:%d: key 'cases[%d].id': '%s' is not a case of the axes (a study with axes "
                     "amends its cases here; see `dfsph-sweep plan`)", s->path, en->line, e, en->id);
            goto fail;
        }
        if (cs && s->n_axes == 0) {
            snprintf(err, n, "%s:%d: key 'cases[%d].id': '%s' is listed twice", s->path, en->line, e, en->id);
            goto fail;
        }
        if (!cs) {
            cs = &c[nc++];
            memset(cs, 0, sizeof *cs);
            cs->id = xstrdup(en->id);
            cs->axes = xstrdup("");
            add_set(cs, s->set, s->n_set);
            if (ps)
                add_set(cs, ps->set, ps->n_set);
        }
        add_set(cs, en->set, en->n_set);
        if (en->has_theta) {
            cs->has_theta = 1;
            cs->theta_deg = en->theta_deg;
        }
        if (en->has_hc) {
            cs->has_hc = 1;
            cs->hc_m = en->hc_m;
        }
        if (en->kind) {
            free(cs->kind);
            cs->kind = xstrdup(en->kind);
        }
    }
    if (nc == 0) {
        snprintf(err, n, "%s: key 'exclude': every case is excluded", s->path);
        goto fail;
    }
    *cases = c;
    *n_cases = nc;
    return 0;
fail:
    free(idx);
    study_cases_free(c, nc);
    return -1;
}
