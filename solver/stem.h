/*
 * stem.h -- the approach flow shared by runs that differ only inside a box.
 *
 * The cases of a slope (free flow, closed dam, five outlets) differ only in the
 * barrier, and until the debris front comes near it their runs are the same run:
 * a fluid particle interacts only with particles in its neighbour list, all within
 * r_list = 2h + skin of it (neighbour.h), and a ghost acts on the fluid only through
 * fluid-ghost pairs (sph.c, boundary.c). The ghosts a solid changes (its own, and
 * those of other solids whose nearest exposed face it adds or covers, scene.c) lie
 * within the ghost depth 2h of its rectangle; so while no fluid particle has come
 * within r_share = r_list + 2h of a box holding the solids that differ, no bit of
 * the fluid differs. The stem is that common part, computed once:
 * `dfsph-solve --stem-dir DIR --stem-box X0,X1,Y0,Y1`.
 *
 *   key       the run's physics fingerprint (config.h) without the solids whose
 *             rectangle lies inside the box and without the settle keys of
 *             monitors, plus the box, the output and checkpoint intervals and the
 *             code version: two runs of one key have the same bits up to the stem
 *             (the settle keys act from monitors.settle_after on, and a stem ends
 *             before it)
 *   publish   a run that started at t = 0 checks, after each step, the clearance
 *             c = min over fluid of the distance to the box; at the first step that
 *             ends with c < r_pub = r_share + h (a particle moves cfl h u/(cs + u)
 *             < h in a step, so every list it built had c > r_share), before
 *             monitors.settle_after, it writes its state as a checkpoint into
 *             DIR/<hash of the key>/ (key.txt beside it), staged in a private
 *             folder and renamed into place: of two runs publishing at once one
 *             wins, with the same bits
 *   branch    a run with no checkpoint of its own, whose key has a stem, starts
 *             from it (its own ghosts, the stem's fluid, monitors, integrator state,
 *             time and step) instead of t = 0, after checking key.txt against its
 *             key and the loaded state's clearance (>= r_share); its run directory
 *             holds no snapshot before the stem (their ghosts would be the stem's)
 *             and a file `stem` that names it. Its final.h5 and monitors.h5 are
 *             those of the run from t = 0, bit for bit (test `stem`)
 */
#ifndef DFSPH_STEM_H
#define DFSPH_STEM_H

#include <stddef.h>

struct sim;
struct params;
struct monitor;
struct run_outputs;

/* The stem key of a run (malloc'd text) and its folder name (16 hex digits). */
char *stem_key(const char *physics, const double box[4], const struct params *par);
void stem_key_name(const char *key, char name[17]);

/* Distance from the nearest fluid particle to the box (0 inside it), m. */
double stem_clearance(const struct sim *s, const double box[4]);

/* r_share = 2h + skin + 2h: the least clearance of a state that may be shared. */
double stem_r_share(const struct params *par);
/* r_pub = r_share + h: a run publishes at the first step that ends nearer. */
double stem_r_publish(const struct params *par);

/* Publish the state as the stem of key into dir (created). 0: published; 1: another
 * run had published it (the same bits); -1 with msg: not published (the run goes on). */
int stem_publish(const char *dir, const char *key, const struct sim *s, const struct monitor *m,
                 const struct run_outputs *o, const char *config, const char *physics, char *msg, size_t n);

/* Start from the stem of key in dir: 1 loaded (where from in msg), 0 none, -1 one
 * there but not usable (why in msg). After -1 the state may be half loaded: build
 * it again. */
int stem_branch(const char *dir, const char *key, const double box[4], const struct params *par, struct sim *s,
                struct monitor *m, struct run_outputs *o, char *msg, size_t n);

#endif
