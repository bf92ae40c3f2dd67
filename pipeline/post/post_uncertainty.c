/*
 * post_uncertainty.c -- the numerical uncertainty band of each metric (dfsph-post
 * --uncertainty DB).
 *
 * DB holds table gci (written by scripts/validate_flume.sh from the convergence
 * study configs/studies/conv_flume.cfg): per metric (a column of table metrics) and case
 * kind, the three levels f1 (fine), f2, f3 of spacing dx_fine_m, dx_fine_m ratio,
 * ..., the convergence ('monotone', 'oscillatory', 'divergent'), the observed order
 * order_p (NULL unless monotone) and Roache's grid convergence index of the finest
 * level as a fraction of |f1|, gci_fine_rel (NULL when it cannot be computed), with
 * its safety factor. A case of kind K at spacing dx gets, for each metric with a
 * value and a row (metric, K) with a GCI,
 *
 *   band_rel = gci_fine_rel (dx / dx_fine_m)^min(order_p, 2)   monotone, order_p set
 *            = gci_fine_rel                                     otherwise
 *   band     = band_rel |value|
 *
 * (in the asymptotic range the GCI scales as dx^p; p is capped at the kernel's
 * formal order 2, as the script caps it in the GCI itself). The rows of one kind
 * come from one slope and one outlet height (I25, I25-H0, I25-H2): that their
 * relative band holds for the other slopes and outlets is an assumption, stated in
 * the report. The database is only read, and read before anything is written, so
 * that a bad one stops dfsph-post with nothing written.
 */
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "post.h"

void post_unc_free(struct post_unc *u)
{
    for (int k = 0; k < u->n_gci; k++) {
        free(u->gci[k].metric);
        free(u->gci[k].case_fine);
        free(u->gci[k].convergence);
    }
    free(u->gci);
    free(u->band);
    free(u->path);
    memset(u, 0, sizeof *u);
}

/* column i as a number: 0 (v set; NAN for an allowed NULL), or -1 (NULL where not
 * allowed, text or a blob) */
static int num_col(sqlite3_stmt *st, int i, int nullable, double *v)
{
    int ty = sqlite3_column_type(st, i);
    if (ty == SQLITE_NULL) {
        *v = NAN;
        return nullable ? 0 : -1;
    }
    if (ty != SQLITE_INTEGER && ty != SQLITE_FLOAT)
        return -1;
    *v = sqlite3_column_double(st, i);
    return isfinite(*v) ? 0 : -1;
}

static char *text_col(sqlite3_stmt *st, int i)
{
    if (sqlite3_column_type(st, i) != SQLITE_TEXT)
        return NULL;
    const unsigned char *t = sqlite3_column_text(st, i);
    return t && t[0] ? strdup((const char *)t) : NULL;
}

/* check one row; "" or why it is not valid (into why) */
static void check_row(const struct post_gci *g, sqlite3_stmt *st, const char *kind_text, char *why, size_t n)
{
    static const char *const cols[] = {"dx_fine_m", "ratio", "f1", "f2", "f3", "order_p", "f_extrap",
                                       "gci_fine_rel", "safety"};
    static const int col_idx[] = {3, 4, 5, 6, 7, 9, 10, 11, 12};
    static const int nullable[] = {0, 0, 1, 1, 1, 1, 1, 1, 0};
    double tmp;
    why[0] = '\0';
    int known = 0;
    for (int k = 0; post_metric_names[k]; k++)
        known |= strcmp(post_metric_names[k], g->metric) == 0;
    if (!known) {
        snprintf(why, n, "metric '%s' is not a column of table metrics", g->metric);
        return;
    }
    if (!kind_text || (strcmp(kind_text, "free") != 0 && strcmp(kind_text, "closed") != 0 &&
                       strcmp(kind_text, "open") != 0)) {
        snprintf(why, n, "kind is %s%s%s, not free, closed or open", kind_text ? "'" : "",
                 kind_text ? kind_text : "NULL or not text", kind_text ? "'" : "");
        return;
    }
    if (!g->case_fine) {
        snprintf(why, n, "case_fine is NULL or empty");
        return;
    }
    for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
        if (num_col(st, col_idx[k], nullable[k], &tmp) != 0) {
            snprintf(why, n, "%s is %s (%s)", cols[k],
                     sqlite3_column_type(st, col_idx[k]) == SQLITE_NULL ? "NULL" : "not a finite number",
                     nullable[k] ? "a number or NULL expected" : "a number expected");
            return;
        }
    if (!g->convergence ||
        (strcmp(g->convergence, "monotone") != 0 && strcmp(g->convergence, "oscillatory") != 0 &&
         strcmp(g->convergence, "divergent") != 0)) {
        snprintf(why, n, "convergence is '%s', not monotone, oscillatory or divergent",
                 g->convergence ? g->convergence : "NULL");
        return;
    }
    int monotone = strcmp(g->convergence, "monotone") == 0;
    if (!(g->dx_fine > 0))
        snprintf(why, n, "dx_fine_m = %g: a spacing > 0 expected", g->dx_fine);
    else if (!(g->ratio > 1))
        snprintf(why, n, "ratio = %g: the refinement ratio of a convergence study is > 1", g->ratio);
    else if (isfinite(g->order_p) && !monotone)
        snprintf(why, n, "order_p = %g with convergence '%s' (order_p is NULL unless monotone)", g->order_p,
                 g->convergence);
    else if (isfinite(g->order_p) && !(g->order_p > 0))
        snprintf(why, n, "order_p = %g: an observed order of a monotone convergence is > 0", g->order_p);
    else if (isfinite(g->gci_rel) && g->gci_rel < 0)
        snprintf(why, n, "gci_fine_rel = %g: a relative band is >= 0 (or NULL)", g->gci_rel);
    else if (!(g->safety >= 1))
        snprintf(why, n, "safety = %g: a safety factor is >= 1", g->safety);
}

int post_unc_read(struct post_unc *u, const char *path, char *msg, size_t n, int *no_table)
{
    memset(u, 0, sizeof *u);
    *no_table = 0;
    if (access(path, F_OK) != 0) {
        snprintf(msg, n, "%s: no such file (the database with the table gci of a convergence study)", path);
        return -1;
    }
    sqlite3 *db = NULL;
    if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK) {
        snprintf(msg, n, "%s: cannot open it as an SQLite database: %s", path, db ? sqlite3_errmsg(db) : "out of memory");
        sqlite3_close(db);
        return -1;
    }
    sqlite3_busy_timeout(db, 60000);
    sqlite3_stmt *st = NULL;
    int rc = -1, has = 0;
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'gci'", -1, &st,
                           NULL) != SQLITE_OK ||
        sqlite3_step(st) != SQLITE_ROW) {
        snprintf(msg, n, "%s: not an SQLite database (%s)", path, sqlite3_errmsg(db));
        goto out;
    }
    has = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
    st = NULL;
    if (!has) {
        snprintf(msg, n, "%s: holds no table gci (scripts/validate_flume.sh writes it)", path);
        *no_table = 1;
        goto out;
    }
    if (sqlite3_prepare_v2(db,
                           "SELECT metric, kind, case_fine, dx_fine_m, ratio, f1, f2, f3, convergence, order_p, "
                           "f_extrap, gci_fine_rel, safety FROM gci ORDER BY rowid",
                           -1, &st, NULL) != SQLITE_OK) {
        snprintf(msg, n, "%s: table gci: %s", path, sqlite3_errmsg(db));
        goto out;
    }
    int cap = 0, step, row = 0;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        row++;
        if (u->n_gci == cap) {
            cap = cap ? 2 * cap : 32;
            struct post_gci *ng = realloc(u->gci, (size_t)cap * sizeof *ng);
            if (!ng) {
                snprintf(msg, n, "out of memory");
                goto out;
            }
            u->gci = ng;
        }
        struct post_gci *g = &u->gci[u->n_gci++];
        memset(g, 0, sizeof *g);
        g->metric = text_col(st, 0);
        g->case_fine = text_col(st, 2);
        g->convergence = text_col(st, 8);
        char *kind = text_col(st, 1);
        double *dst[] = {&g->dx_fine, &g->ratio, &g->f1, &g->f2, &g->f3, NULL, &g->order_p, &g->f_extrap,
                         &g->gci_rel, &g->safety};
        for (int k = 3; k <= 12; k++)
            if (dst[k - 3] && num_col(st, k, 1, dst[k - 3]) != 0)
                *dst[k - 3] = NAN;
        char why[300];
        if (!g->metric)
            snprintf(why, sizeof why, "metric is NULL, empty or not text");
        else
            check_row(g, st, kind, why, sizeof why);
        g->kind = kind && strcmp(kind, "closed") == 0 ? KIND_CLOSED : kind && strcmp(kind, "open") == 0 ? KIND_OPEN
                                                                                                      : KIND_FREE;
        for (int k = 0; !why[0] && k + 1 < u->n_gci; k++)
            if (strcmp(u->gci[k].metric, g->metric) == 0 && u->gci[k].kind == g->kind)
                snprintf(why, sizeof why, "a second row for this metric and kind");
        if (why[0]) {
            snprintf(msg, n, "%s: table gci, row %d (metric %s%s%s, kind %s%s%s): %s", path, row,
                     g->metric ? "'" : "", g->metric ? g->metric : "NULL", g->metric ? "'" : "", kind ? "'" : "",
                     kind ? kind : "NULL", kind ? "'" : "", why);
            free(kind);
            goto out;
        }
        free(kind);
    }
    if (step != SQLITE_DONE) {
        snprintf(msg, n, "%s: table gci: %s", path, sqlite3_errmsg(db));
        goto out;
    }
    u->path = strdup(path);
    rc = 0;
out:
    sqlite3_finalize(st);
    sqlite3_close(db);
    if (rc) {
        int nt = *no_table;
        post_unc_free(u);
        *no_table = nt;
    }
    return rc;
}

void post_unc_compute(struct post_study *st)
{
    struct post_unc *u = &st->unc;
    if (!u->path)
        return;
    int cap = 0;
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        if (!c->has_results || !(c->dx > 0))
            continue;
        for (int k = 0; post_metric_names[k]; k++) {
            double v = post_metric_by_name(&c->m, post_metric_names[k]);
            if (!isfinite(v))
                continue;
            int gi = -1;
            for (int j = 0; j < u->n_gci && gi < 0; j++)
                if (u->gci[j].kind == c->kind && strcmp(u->gci[j].metric, post_metric_names[k]) == 0)
                    gi = j;
            if (gi < 0 || !isfinite(u->gci[gi].gci_rel))
                continue;
            const struct post_gci *g = &u->gci[gi];
            double rel = g->gci_rel;
            if (strcmp(g->convergence, "monotone") == 0 && isfinite(g->order_p))
                rel *= pow(c->dx / g->dx_fine, fmin(g->order_p, POST_UNC_ORDER_MAX));
            if (u->n_band == cap) {
                cap = cap ? 2 * cap : 64;
                struct post_band *nb = realloc(u->band, (size_t)cap * sizeof *nb);
                if (!nb) {
                    fprintf(stderr, "dfsph-post: out of memory\n");
                    exit(1);
                }
                u->band = nb;
            }
            struct post_band *b = &u->band[u->n_band++];
            b->case_idx = i;
            b->gci_idx = gi;
            b->metric = post_metric_names[k];
            b->value = v;
            /* error estimates: 2 significant digits (post_round); the band from the
             * unrounded band_rel, so that it is rounded once */
            b->band_rel = post_round(rel, POST_SIG2);
            b->band = post_round(rel * fabs(v), POST_SIG2);
            b->dx = c->dx;
        }
    }
}
