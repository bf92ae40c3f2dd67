/*
 * post_report.c -- reports/<study>/report.md: the study's settings, resolution, code
 * versions and wall times, Table 2, the fits, the closed dams against the analytical
 * jump heights, the figures, the definitions used, and every NULL metric with its
 * reason. The text depends only on the database and the run files (no clock), so a
 * rerun writes the same report.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "metrics.h"
#include "post.h"

static void num(struct strbuf *b, double v, int digits)
{
    if (isfinite(v))
        sb_printf(b, " %.*g |", digits, v);
    else
        sb_printf(b, " - |");
}

/* a stored value (already rounded to its digits, post_round) into t, in the form the
 * database and table2.md show it; "-" for NULL */
static const char *fmt_val(double v, char *t, size_t n)
{
    if (isfinite(v))
        fmt_double(v, t, n);
    else
        snprintf(t, n, "-");
    return t;
}

/* the same as a table cell */
static void val(struct strbuf *b, double v)
{
    char t[32];
    sb_printf(b, " %s |", fmt_val(v, t, sizeof t));
}

/* one line of text: newlines of a multi-line field become "; " */
static void one_line(struct strbuf *b, const char *s)
{
    if (!s || !*s) {
        sb_printf(b, " |");
        return;
    }
    sb_printf(b, " `");
    int first = 1;
    for (const char *p = s; *p;) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len) {
            sb_printf(b, "%s%.*s", first ? "" : "; ", (int)len, p);
            first = 0;
        }
        p += len + (e ? 1 : 0);
    }
    sb_printf(b, "` |");
}

int post_report_write(const struct post_study *st, const struct table *t2, const struct figure_list *figs,
                      const struct report_options *o, char *msg, size_t n)
{
    struct strbuf b = {0};
    int n_done = 0;
    for (int i = 0; i < st->n; i++)
        n_done += st->c[i].has_results;

    sb_printf(&b, "# Study `%s`: results\n\n", st->name);
    sb_printf(&b, "Study file `%s`, base scene `%s`, preset `%s`, created %s. Database `%s`.\n\n",
              st->study_file ? st->study_file : "?", st->base_scene ? st->base_scene : "?",
              st->preset ? st->preset : "?", st->created_at ? st->created_at : "?", o->db_path);
    sb_printf(&b, "%d cases, %d with results.", st->n, n_done);
    /* the statuses */
    const char *statuses[] = {"done", "pending", "running", "failed", "interrupted"};
    for (size_t k = 0; k < sizeof statuses / sizeof statuses[0]; k++) {
        int cnt = 0;
        for (int i = 0; i < st->n; i++)
            cnt += strcmp(st->c[i].status, statuses[k]) == 0;
        if (cnt)
            sb_printf(&b, " %s: %d.", statuses[k], cnt);
    }
    sb_printf(&b, " Post-processed by dfsph-post `%s`.\n\n", dfsph_version);

    /* ---- runs */
    sb_printf(&b, "## Runs: settings, resolution, code version, wall time\n\n");
    /* the distinct settings lines and code versions (a study normally has one of each) */
    for (int i = 0; i < st->n; i++) {
        int first = 1;
        for (int j = 0; j < i; j++)
            first &= strcmp(st->c[j].settings, st->c[i].settings) != 0;
        if (first) {
            int same = 0;
            for (int j = i + 1; j < st->n; j++)
                same += strcmp(st->c[j].settings, st->c[i].settings) == 0;
            sb_printf(&b, "Settings (%s %s", same ? "runs" : "run", st->c[i].id);
            for (int j = i + 1; j < st->n; j++)
                if (strcmp(st->c[j].settings, st->c[i].settings) == 0)
                    sb_printf(&b, ", %s", st->c[j].id);
            sb_printf(&b, "): %s.\n\n", st->c[i].settings);
        }
    }
    sb_printf(&b, "Code versions (dfsph-solve, from final.h5):");
    int nv = 0;
    for (int i = 0; i < st->n; i++) {
        const char *v = st->c[i].code_version;
        if (!v)
            continue;
        int first = 1;
        for (int j = 0; j < i; j++)
            first &= !st->c[j].code_version || strcmp(st->c[j].code_version, v) != 0;
        if (first)
            sb_printf(&b, "%s `%s`", nv++ ? "," : "", v);
    }
    sb_printf(&b, "%s.\n\n", nv ? "" : " none (no finished run)");
    sb_printf(&b, "| run | status | θ (deg) | Hc (m) | dx (m) | end (s) | samples | wall (s) | attempts | code version "
                  "| overrides (`dfsph-solve --set`) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        sb_printf(&b, "| %s | %s |", c->id, c->status);
        num(&b, c->theta_deg, 4);
        if (c->kind == KIND_FREE)
            sb_printf(&b, " free |");
        else
            num(&b, c->hc_m, 3);
        num(&b, c->dx, 3);
        val(&b, c->has_results ? post_round(c->m.t_end, POST_SIG4) : NAN); /* as in post_cases */
        if (c->has_results)
            sb_printf(&b, " %d |", c->s.n);
        else
            sb_printf(&b, " - |");
        val(&b, post_round(c->wall_s, POST_SIG4));
        sb_printf(&b, " %d | %s |", c->attempts, c->code_version ? c->code_version : "-");
        one_line(&b, c->overrides);
        sb_printf(&b, "\n");
    }
    double wall = 0;
    for (int i = 0; i < st->n; i++)
        if (isfinite(st->c[i].wall_s))
            wall += st->c[i].wall_s;
    sb_printf(&b, "\nTotal wall time of the runs: %.4g s. The fully resolved configuration of every case is in the "
                  "column `config` of the table `cases` and in `<run_dir>/config.resolved.cfg`.\n\n",
              wall);

    /* ---- table 2 */
    sb_printf(&b, "## Table 2: results per run\n\n");
    post_table_markdown(t2, &b);
    sb_printf(&b, "\n\"-\": NULL; every NULL has its reason in [Metrics left NULL](#metrics-left-null-and-why). "
                  "The same rows: `%s/table2.csv`, `table2.md`, and `SELECT * FROM table2` in the database. "
                  "h_max, u_max and Fr of a dam run are those of its approach flow, the free-flow run of the same "
                  "slope; Hj energy and Hj momentum are the analytical predictions for the closed dam. Numbers to "
                  "the digits they can mean, here as in the database: 4 significant digits (Cj and EB 4 decimals, "
                  "RE 2; standard errors and bands 2 significant digits), since runs that differ only in round-off "
                  "scatter by 0.04 %% (RE) to 2.4 %% (Qp) (docs/performance.md, acc_ensemble): a 5th digit is "
                  "noise.\n\n",
              o->tables_dir);

    /* ---- what the table cannot vouch for: no bands; outlets too few particles high */
    const struct post_unc *u = &st->unc;
    if (!u->path)
        /* the reason (no conv_flume.db, --uncertainty none, an unusable one) is on the
         * summary line, not here: --uncertainty none must write what a run without a
         * convergence study writes (README) */
        sb_printf(&b, "**No uncertainty bands.** This run had no convergence study to take them from (no "
                      "`--uncertainty` database, or none usable: dfsph-post's summary line says which), so nothing in "
                      "Table 2 says how far a value is from the one a finer resolution would give. What is known: runs "
                      "that differ only in round-off scatter by up to 2.4 %% (Qp; docs/performance.md, acc_ensemble), "
                      "and the flume convergence study found the outlet metrics not converged at its finest dx, "
                      "4.44 mm (docs/validation.md, Flume convergence). `--uncertainty results/conv_flume.db` (written "
                      "by `make validate-flume`) prints the bands of that study.\n\n");
    int n_open = 0, n_unres = 0;
    for (int i = 0; i < st->n; i++) {
        n_open += st->c[i].kind == KIND_OPEN && st->c[i].has_results;
        n_unres += st->c[i].outlet_unresolved && st->c[i].has_results;
    }
    if (n_unres) {
        sb_printf(&b, "**Outlets not resolved.** %d of the %d open dams with results have an outlet at most %g "
                      "particle spacings high (Hc/dx ≤ %g):",
                  n_unres, n_open, POST_OUTLET_HC_DX_SHOWN, POST_OUTLET_HC_DX_SHOWN);
        int k = 0;
        for (int i = 0; i < st->n; i++) {
            const struct post_case *c = &st->c[i];
            if (c->outlet_unresolved && c->has_results)
                sb_printf(&b, "%s %s (Hc/dx = %.3g)", k++ ? "," : "", c->id, c->hc_m / c->dx);
        }
        sb_printf(&b, ". The finest outlet the project has measured, 2 cm at dx = 4.44 mm (Hc/dx = 4.5, the flume "
                      "convergence study configs/studies/conv_flume.cfg; docs/validation.md), did not converge: Qp "
                      "diverged with a GCI of 245 %%, RE 64 %%, EB 26 %%. So this report does not vouch for their Qp, "
                      "Qr, Qp/Qpf, RE, EB and Cj (each flagged in metric_notes), nor for the Cj fits built on them. "
                      "Closed dams and free flows are not flagged (no outlet); an outlet above Hc/dx = %g is not "
                      "flagged either, though none that high has been measured.\n\n",
                  POST_OUTLET_HC_DX_SHOWN);
    } else if (n_open) {
        sb_printf(&b, "**Outlets.** Every open dam with results has an outlet above %g particle spacings (Hc/dx > %g), "
                      "the finest outlet the project has measured and found not converged (2 cm at dx = 4.44 mm; "
                      "docs/validation.md, Flume convergence): none is flagged, none has been shown resolved either.\n\n",
                  POST_OUTLET_HC_DX_SHOWN, POST_OUTLET_HC_DX_SHOWN);
    }

    /* ---- uncertainty bands (only with a table gci) */
    if (u->path) {
        sb_printf(&b, "**Numerical uncertainty (±).** %d values of Table 2 carry a band, from the table `gci` of "
                      "`%s` (scripts/validate_flume.sh: the convergence study configs/studies/conv_flume.cfg at three "
                      "resolutions). Each row is Roache's grid convergence index (GCI) of the finest level of that study "
                      "for one metric and one kind of run, as a fraction of the finest value: GCI = Fs |f2 − f1| / "
                      "(|f1| (r^p − 1)), with the safety factor Fs = 1.25 where the three levels converge monotonically "
                      "(p the observed order, at most 2) and Fs = 3 where they oscillate or diverge (then p = 1: an "
                      "estimate) (Roache 1994, J. Fluids Eng. 116, 405–413; Celik et al. 2008, J. Fluids Eng. 130, "
                      "078001). A run of spacing dx gets band_rel = GCI (dx/dx_fine)^p for a monotone metric, since the "
                      "GCI scales as dx^p in the asymptotic range (p at most %g, as in the GCI), and the GCI of the finest "
                      "level unchanged otherwise (no extrapolation); ± = band_rel |value|. ",
                  u->n_band, u->path, POST_UNC_ORDER_MAX);
        /* the fine cases of each kind */
        sb_printf(&b, "**Assumption, not verified:** the relative band of the case of the convergence study of the same "
                      "kind (");
        int nk = 0;
        for (int kind = KIND_FREE; kind <= KIND_OPEN; kind++) {
            for (int k = 0; k < u->n_gci; k++) {
                int first = u->gci[k].kind == (enum case_kind)kind;
                for (int j = 0; j < k && first; j++)
                    first = !(u->gci[j].kind == u->gci[k].kind && strcmp(u->gci[j].case_fine, u->gci[k].case_fine) == 0);
                if (first)
                    sb_printf(&b, "%s%s: %s", nk++ ? ", " : "", post_kind_name(u->gci[k].kind), u->gci[k].case_fine);
            }
        }
        sb_printf(&b, "%s), measured at one slope and one outlet height, holds for every run of that kind, whatever its "
                      "slope and outlet height. The band is the discretisation error only (not the model's, nor the "
                      "experiment's); a metric without a row, or with a NULL GCI (e.g. f1 = 0), has no band. The bands: "
                      "table `uncertainty` of the database, and the columns `<metric>_band` of table2.csv.\n\n",
                  nk ? "" : "none");
        sb_printf(&b, "The rows of `gci` (GCI fine: of the finest level, as a percentage of |f1|; Fs: the safety "
                      "factor):\n\n");
        sb_printf(&b, "| metric | kind | fine case | dx fine (m) | convergence | p | GCI fine | Fs |\n"
                      "|---|---|---|---:|---|---:|---:|---:|\n");
        for (int k = 0; k < u->n_gci; k++) {
            const struct post_gci *g = &u->gci[k];
            sb_printf(&b, "| %s | %s | %s |", g->metric, post_kind_name(g->kind), g->case_fine);
            num(&b, g->dx_fine, 4);
            sb_printf(&b, " %s |", g->convergence);
            val(&b, post_round(g->order_p, POST_SIG2)); /* as in table uncertainty */
            char t[32];
            if (isfinite(g->gci_rel))
                sb_printf(&b, " %s %% |", fmt_val(post_round(100 * g->gci_rel, POST_SIG2), t, sizeof t));
            else
                sb_printf(&b, " - |");
            num(&b, g->safety, 3);
            sb_printf(&b, "\n");
        }
        sb_printf(&b, "\n");
    }

    /* ---- fits */
    sb_printf(&b, "## Cj = a (Hc/h_max)^b\n\n");
    sb_printf(&b, "Nonlinear least squares on Cj (Levenberg-Marquardt, unweighted, started from the log-linear fit), over "
                  "the open dams (Hc > 0); the closed dam (Cj = 0 at Hc/h_max = 0 by definition) is not a fit point. "
                  "Standard errors from s² (JᵀJ)⁻¹ at the optimum, s² = SSR/(n − 2); R² = 1 − SSR/SST on Cj. "
                  "`all`: every slope together; `theta=…`: one slope. An open dam with Cj < 0 (its jump above the "
                  "closed dam's) is left out of every fit: a (Hc/h_max)^b has one sign at every Hc/h_max > 0, "
                  "positive where the other runs reduce the jump, and cannot take a raised one.");
    int n_neg = 0;
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        if (c->kind == KIND_OPEN && isfinite(c->m.cj) && isfinite(c->m.hc_over_hmax) && !post_cj_fit_point(c, NAN)) {
            char t[32];
            sb_printf(&b, "%s%s (Cj = %s)", n_neg++ ? ", " : " Left out here: ", c->id, fmt_val(c->m.cj, t, sizeof t));
        }
    }
    if (n_neg)
        sb_printf(&b, " (%d point%s; the reason is also in metric_notes).\n\n", n_neg, n_neg == 1 ? "" : "s");
    else
        sb_printf(&b, " None is left out here.\n\n");
    sb_printf(&b, "| scope | a | se(a) | b | se(b) | R² | n | note |\n|---|---:|---:|---:|---:|---:|---:|---|\n");
    for (int k = 0; k < st->n_fits; k++) {
        const struct post_fit *f = &st->fits[k];
        sb_printf(&b, "| %s |", f->scope);
        val(&b, f->a);
        val(&b, f->se_a);
        val(&b, f->b);
        val(&b, f->se_b);
        val(&b, f->r2);
        sb_printf(&b, " %d | %s |\n", f->n, f->note[0] ? f->note : "");
    }

    /* ---- closed dams against the analytical jump heights */
    sb_printf(&b, "\n## Closed dams: simulated Hj0 and the analytical jump heights\n\n");
    sb_printf(&b, "| run | θ (deg) | h_max (m) | u_max (m/s) | Fr | Hj0 SPH (m) | energy, finite mass (m) | energy, point "
                  "mass (m) | momentum jump (m) | reflected bore (m) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    int n_closed = 0;
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        if (c->kind != KIND_CLOSED)
            continue;
        n_closed++;
        sb_printf(&b, "| %s |", c->id);
        num(&b, c->theta_deg, 4);
        val(&b, c->m.hmax);
        val(&b, c->m.umax);
        val(&b, c->m.fr);
        val(&b, c->m.hj);
        val(&b, c->m.hj_ffm);
        val(&b, c->m.hj_pm);
        val(&b, c->m.hj_mj);
        val(&b, c->m.hj_rb);
        sb_printf(&b, "\n");
    }
    if (!n_closed)
        sb_printf(&b, "| (no closed dam in the study) |||||||||\n");
    sb_printf(&b,
              "\nThe approaching flow is the free flow of the same slope: h = h_max, u = u_max, Fr = u_max / √(g h_max "
              "cos θ) (depth section %s, x = %g–%g m). The barrier face is normal to the bed, so a rise "
              "along it works against the bed-normal gravity g cos θ. All four models are inviscid (no yield stress, no "
              "viscosity) and take the maxima of h and u as if they arrived together: they are references, not "
              "predictions of this material's jump.\n\n"
              "- **energy, finite mass** (frictionless): Hj = h + u²/(2 g cos θ) = h (1 + Fr²/2): the kinetic energy of "
              "the approaching flow, of depth h, all turned into height, without friction or impact losses. "
              "**point mass**: Hj = u²/(2 g cos θ), the same without the flow depth. The vertical run-up v²/2g of a "
              "debris surge against a barrier: Hungr, Morgan & Kellerhals (1984), *Quantitative analysis of debris "
              "torrent hazards for design of remedial measures*, Can. Geotech. J. 21(4), 663–677; Kwan (2012), GEO "
              "Report 270, *Supplementary technical guidance on design of rigid debris-resisting barriers*, GEO, Hong "
              "Kong; compared with flume run-ups in Choi et al. (2015), Géotechnique Letters 5, 28–32, and Iverson, "
              "George & Logan (2016), J. Geophys. Res. Earth Surf. 121, 2333–2357.\n"
              "- **momentum jump**: Hj = h (√(1 + 8 Fr²) − 1)/2, the Bélanger relation of a stationary hydraulic jump "
              "(mass and momentum conserved, hydrostatic pressure on both sides, friction and the weight component "
              "along the bed neglected over the jump): Chow (1959), *Open-Channel Hydraulics*, ch. 15; used for the "
              "pile-up of debris behind barriers by Hungr et al. (1984) and Kwan (2012).\n"
              "- **reflected bore**: the variant for a closed dam, where the debris behind the shock is at rest and the "
              "shock runs upstream: with r = Hj/h, Fr² = (r − 1)² (r + 1)/(2 r) (mass and momentum balances of the "
              "reflected bore): Armanini (1997), *On the dynamic impact of debris flows*, in Recent Developments on "
              "Debris Flows, Lecture Notes in Earth Sciences 64, Springer; Armanini, Larcher & Odorizzi (2011), "
              "*Dynamic impact of a debris flow front against a vertical wall*; Hákonardóttir (2004), PhD thesis, "
              "Univ. of Bristol (normal shocks travelling upstream from catching dams). Solved by bisection.\n\n"
              "The equations are derived in `pipeline/post/metrics.h` from the balances named, and tested where they are "
              "known in closed form; that these are the balances the cited works use was checked against their "
              "abstracts (their full texts were not available). The database table `jump_models` has all four per "
              "closed dam (formula, source, Hj/h).\n\n",
              st->c[0].depth_section, st->c[0].section_depth_x0, st->c[0].section_depth_x1);

    /* ---- figures */
    sb_printf(&b, "## Figures\n\nEach figure is `reports/%s/<name>.png` and `.svg`; its data and gnuplot script are in "
                  "`data/<name>.dat` and `gp/<name>.gp` (redraw: `cd reports/%s && gnuplot gp/<name>.gp`).\n\n",
              st->name, st->name);
    if (!o->figures)
        sb_printf(&b, "(Not drawn in this run: `--no-figures`.)\n\n");
    for (int k = 0; figs && k < figs->n; k++) {
        const struct figure *f = &figs->f[k];
        sb_printf(&b, "### %s\n\n%s.\n\n", f->name, f->caption);
        if (f->made)
            sb_printf(&b, "![%s](%s.png)\n\n[SVG](%s.svg) · [data](data/%s.dat) · [script](gp/%s.gp)\n\n", f->name,
                      f->name, f->name, f->name, f->name);
        else
            sb_printf(&b, "Not drawn: %s.\n\n", f->why);
    }

    /* ---- raw against smoothed maxima */
    sb_printf(&b, "## Raw and smoothed maxima\n\n"
                  "The effect of the smoothing (W = %g s) on each run's own series; time of the maximum in brackets. "
                  "A maximum within W/2 of the end of a run uses a truncated window.\n\n"
                  "| run | h raw (m) | h smoothed (m) | u raw (m/s) | u smoothed (m/s) | Q raw (m²/s) | Q smoothed (m²/s) "
                  "|\n|---|---:|---:|---:|---:|---:|---:|\n",
              st->smooth);
    for (int i = 0; i < st->n; i++) {
        const struct post_case *c = &st->c[i];
        if (!c->has_results)
            continue;
        const struct case_metrics *m = &c->m;
        const double v[12] = {m->h_raw_max, m->h_raw_tmax, m->h_max_s, m->h_tmax_s, m->u_raw_max, m->u_raw_tmax,
                              m->u_max_s,   m->u_tmax_s,   m->q_raw_max, m->q_raw_tmax, m->q_max_s, m->q_tmax_s};
        char t[12][32];
        for (int k = 0; k < 12; k++)
            fmt_val(v[k], t[k], sizeof t[k]); /* as in table case_series */
        sb_printf(&b, "| %s | %s (%s s) | %s (%s s) | %s (%s s) | %s (%s s) | %s (%s s) | %s (%s s) |\n", c->id, t[0], t[1],
                  t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9], t[10], t[11]);
    }
    sb_printf(&b, "\n");

    /* ---- definitions */
    sb_printf(&b,
              "## How the metrics are computed\n\n"
              "From the monitor series of each run (`monitors.h5`, one sample per `monitors.interval`; docs/files.md).\n\n"
              "- **Smoothing.** The sections are 2–3 cm wide, so h, u, Q and Ek jump whenever a particle enters or "
              "leaves them. Every maximum is taken on a centred moving average of width W = %g s (the mean of the "
              "samples within ±W/2, truncated at the ends of the series); Qr on the trailing mean over the last W "
              "(the series ends there). The raw and smoothed maxima of every series are in the table `case_series`.\n"
              "- **h_max, u_max** (free flow): maxima of the smoothed h(t) and u(t) at the depth section; they need not "
              "be simultaneous. **Fr** = u_max / √(g h_max cos θ), g from the scene (9.81 m/s²).\n"
              "- **Hj**: maximum of the smoothed h(t) in a run with a barrier; **Hj0** that of the closed dam of the "
              "same slope.\n"
              "- **Cj** = 1 − Hj/Hj0 (0 for the closed dam by construction); **Hc/h_max** with h_max of the free flow "
              "of the same slope.\n"
              "- **Qp**: maximum of the smoothed Q(t); **Qp/Qpf** against the free flow of the same slope (1 for the "
              "free flow). **Qr**: trailing mean of Q over the last W of the run (model.md: t = 5.0 s).\n"
              "- **RE** = 100 m(x < upstream_x)/m_total at the last sample (upstream_x = %g m here).\n"
              "- **EB** = (∫Ek_free dt − ∫Ek_dam dt)/∫Ek_free dt with the raw series (trapezoidal rule) over their "
              "common span; 0 for the free flow itself, 1 for a dam that passes nothing.\n\n",
              st->smooth, st->c[0].upstream_x);

    /* ---- NULLs */
    sb_printf(&b, "## Metrics left NULL, and why\n\n");
    int nn = 0;
    for (int k = 0; k < st->n_notes; k++) {
        const struct post_note *no = &st->notes[k];
        const struct post_case *c = NULL;
        for (int i = 0; i < st->n; i++)
            if (strcmp(st->c[i].id, no->case_id) == 0)
                c = &st->c[i];
        if (!c || isfinite(post_metric_by_name(&c->m, no->metric)))
            continue;
        if (!nn++)
            sb_printf(&b, "| run | metric | reason |\n|---|---|---|\n");
        sb_printf(&b, "| %s | %s | %s |\n", no->case_id, no->metric, no->note);
    }
    if (!nn)
        sb_printf(&b, "None.\n");
    sb_printf(&b, "\n## Notes on values that are not NULL\n\n");
    nn = 0;
    for (int k = 0; k < st->n_notes; k++) {
        const struct post_note *no = &st->notes[k];
        const struct post_case *c = NULL;
        for (int i = 0; i < st->n; i++)
            if (strcmp(st->c[i].id, no->case_id) == 0)
                c = &st->c[i];
        if (!c || !isfinite(post_metric_by_name(&c->m, no->metric)))
            continue;
        if (!nn++)
            sb_printf(&b, "| run | metric | note |\n|---|---|---|\n");
        sb_printf(&b, "| %s | %s | %s |\n", no->case_id, no->metric, no->note);
    }
    if (!nn)
        sb_printf(&b, "None.\n");
    sb_printf(&b, "\nAll notes: `SELECT * FROM metric_notes` in the database.\n");

    char path[4200];
    snprintf(path, sizeof path, "%s/report.md", o->dir);
    int rc = post_mkdir_p(o->dir) == 0 && sb_write_file(&b, path) == 0 ? 0 : -1;
    if (rc)
        snprintf(msg, n, "%s: cannot be written: %s", path, strerror(errno));
    sb_free(&b);
    return rc;
}
