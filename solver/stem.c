/* stem.c -- the approach flow shared by runs that differ only inside a box; see stem.h. */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"
#include "fileutil.h"
#include "io.h"
#include "params.h"
#include "sim.h"
#include "stem.h"
#include "version.h"

static int box_inside(const struct box *b, const double box[4])
{
    return b->x0 >= box[0] && b->x1 <= box[1] && b->y0 >= box[2] && b->y1 <= box[3];
}

/* 1 if the fingerprint line belongs to a key the stem leaves out */
static int left_out(const char *line, size_t len, const struct params *par, const double box[4])
{
    static const char *const settle[] = {"monitors.stop_when_settled ", "monitors.settle_"};
    for (size_t k = 0; k < sizeof settle / sizeof settle[0]; k++)
        if (len >= strlen(settle[k]) && strncmp(line, settle[k], strlen(settle[k])) == 0)
            return 1;
    if (len < 7 || strncmp(line, "solids.", 7) != 0)
        return 0;
    for (int a = 0; a < par->n_solids; a++) {
        const size_t nl = strlen(par->solids[a].name);
        if (len > 8 + nl && strncmp(line + 7, par->solids[a].name, nl) == 0 && line[7 + nl] == '.')
            return box_inside(&par->solids[a], box);
    }
    return 0;
}

char *stem_key(const char *physics, const double box[4], const struct params *par)
{
    const size_t n = strlen(physics) + 512 + strlen(dfsph_version);
    char *key = malloc(n), *w = key;
    if (!key)
        return NULL;
    for (const char *p = physics; *p;) {
        const char *e = strchr(p, '\n');
        const size_t len = e ? (size_t)(e - p) : strlen(p);
        if (!left_out(p, len, par, box)) {
            memcpy(w, p, len);
            w += len;
            *w++ = '\n';
        }
        p += len + (e ? 1 : 0);
    }
    snprintf(w, n - (size_t)(w - key),
             "stem.box = %.17g, %.17g, %.17g, %.17g;\noutput.interval = %.17g;\ncheckpoint.interval = %.17g;\n"
             "code_version = \"%s\";\n",
             box[0], box[1], box[2], box[3], par->output_interval, par->ckpt_interval, dfsph_version);
    return key;
}

void stem_key_name(const char *key, char name[17])
{
    snprintf(name, 17, "%016llx", (unsigned long long)io_fnv1a64(key, strlen(key)));
}

double stem_clearance(const struct sim *s, const double box[4])
{
    const struct particles *pt = &s->pt;
    double best = INFINITY; /* squared; a minimum is exact in any order: the same on any thread count */
#pragma omp parallel for reduction(min : best) schedule(static)
    for (int i = pt->n_ghost; i < pt->n; i++) {
        const double dx = fmax(fmax(box[0] - pt->x[i], pt->x[i] - box[1]), 0.0);
        const double dy = fmax(fmax(box[2] - pt->y[i], pt->y[i] - box[3]), 0.0);
        best = fmin(best, dx * dx + dy * dy);
    }
    return sqrt(best);
}

double stem_r_share(const struct params *par)
{
    return 4.0 * par->h + par->skin_over_h * par->h;
}

double stem_r_publish(const struct params *par)
{
    return stem_r_share(par) + par->h;
}

/* a stem's key.txt (a few kB), NUL-terminated; NULL if absent or unreadable */
static char *read_key_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    enum { KEY_MAX = 1 << 16 };
    char *buf = malloc(KEY_MAX + 1);
    *len = buf ? fread(buf, 1, KEY_MAX, f) : 0;
    const int bad = !buf || ferror(f) || !feof(f);
    fclose(f);
    if (bad) {
        free(buf);
        return NULL;
    }
    buf[*len] = '\0';
    return buf;
}

/* rm -r of a staging folder (plain files only) */
static void remove_folder(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        char path[4400];
        for (struct dirent *e; (e = readdir(d));)
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
                snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
                unlink(path);
            }
        closedir(d);
    }
    rmdir(dir);
}

int stem_publish(const char *dir, const char *key, const struct sim *s, const struct monitor *m,
                 const struct run_outputs *o, const char *config, const char *physics, char *msg, size_t n)
{
    char name[17], final[4200], stage[4300], file[4400];
    struct stat st;
    stem_key_name(key, name);
    snprintf(final, sizeof final, "%s/%s", dir, name);
    if (stat(final, &st) == 0)
        return 1;
    if (file_mkdir_p(dir) != 0) {
        snprintf(msg, n, "cannot create %s: %s", dir, strerror(errno));
        return -1;
    }
    /* staged privately, renamed whole: a reader sees no stem or a complete one. The
     * host is in the name with the pid: the runs of a Slurm study share DIR across
     * nodes, whose pids (in containers, from 1) may be the same */
    char host[64] = "";
    if (gethostname(host, sizeof host - 1) != 0)
        host[0] = '\0';
    for (char *c = host; *c; c++)
        if (*c == '/' || *c == '.')
            *c = '_';
    snprintf(stage, sizeof stage, "%s.tmp.%s.%ld", final, host, (long)getpid());
    remove_folder(stage);
    if (mkdir(stage, 0777) != 0) {
        snprintf(msg, n, "cannot create %s: %s", stage, strerror(errno));
        return -1;
    }
    snprintf(file, sizeof file, "%s/key.txt", stage);
    int rc = file_write_atomic(file, key, strlen(key));
    if (rc != 0)
        snprintf(msg, n, "cannot write %s: %s", file, strerror(errno));
    if (rc == 0)
        rc = checkpoint_write(stage, s, m, o, config, physics, 1, msg, n);
    if (rc == 0 && rename(stage, final) != 0) {
        if (errno != EEXIST && errno != ENOTEMPTY) {
            snprintf(msg, n, "cannot rename %s to %s: %s", stage, final, strerror(errno));
            rc = -1;
        }
        remove_folder(stage); /* another run published the same stem first */
        return rc == 0 ? 1 : rc;
    }
    if (rc != 0) {
        remove_folder(stage);
        return -1;
    }
    file_fsync_dir(dir);
    return 0;
}

int stem_branch(const char *dir, const char *key, const double box[4], const struct params *par, struct sim *s,
                struct monitor *m, struct run_outputs *o, char *msg, size_t n)
{
    char name[17], path[4200], file[4400], why[1200];
    stem_key_name(key, name);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(file, sizeof file, "%s/key.txt", path);
    size_t len;
    char *have = read_key_file(file, &len);
    if (!have) {
        snprintf(msg, n, "no stem %s", path);
        return 0;
    }
    int same = len == strlen(key) && memcmp(have, key, len) == 0;
    free(have);
    if (!same) {
        snprintf(msg, n, "stem %s: key.txt is not this run's key (a hash collision or a damaged file)", path);
        return -1;
    }
    if (checkpoint_load_any(path, s, m, o, why, sizeof why) != CKPT_LOADED) {
        snprintf(msg, n, "stem %s: %s", path, why);
        return -1;
    }
    const double c = stem_clearance(s, box);
    if (!(c >= stem_r_share(par)) || !(s->t < par->settle_after) || !(s->t < par->t_end)) {
        snprintf(msg, n,
                 "stem %s: at t = %.6g s, its clearance %.4g m, needs >= %.4g m, before settle_after %g s and "
                 "time.end %g s",
                 path, s->t, c, stem_r_share(par), par->settle_after, par->t_end);
        return -1;
    }
    /* its snapshots were written with the ghosts of the run that published it */
    o->n_snaps = 0;
    snprintf(msg, n, "%s (t = %.6g s, step %lld, clearance %.4g m)", path, s->t, (long long)s->step, c);
    return 1;
}
