/*
 * monitor.h -- the time series of model.md §4, sampled during a run.
 *
 * Sampled at the end of the first step that reaches each t_k = k * monitors.interval
 * (the sample records the step's actual time). Per sample:
 *   time                        s
 *   for each section of kind "depth" (section I), with Np fluid particles in
 *   x0 <= x < x1:
 *     h  = (2/Np) sum y_i        m     flow depth (twice the mean height; 0 if Np = 0)
 *     u  = (1/Np) sum u_x,i      m/s   mean downslope velocity
 *     n  = Np
 *     with a refinement zone (resolution.refine_*; particles of two volumes) h and u
 *     are the means weighted by V_i = m_i/rho_i: h = 2 sum y_i V_i / sum V_i
 *   for each section of kind "discharge" (section II), width w = x1 - x0:
 *     Q  = (1/w) sum u_x,i V_i   m^2/s unit-width discharge, V_i = m_i/rho_i
 *     Ek = 1/2 sum m_i |u_i|^2   J/m   kinetic energy in the section
 *     n  = Np
 *   mass_upstream  m(x < monitors.upstream_x)   kg/m   (if upstream_x is set)
 *   mass_outflow   mass removed at the outflow  kg/m
 *   mass_total     fluid mass in the scene + mass_outflow, kg/m
 *   ek_total       1/2 sum m |u|^2 over all fluid, J/m (for the settling test)
 *
 * The whole series stays in memory (a 5 s run at 1 ms is 5,000 samples): it goes
 * into every checkpoint, and monitors.h5 is rewritten atomically from it, so that a
 * killed run never leaves a damaged or gapped series behind.
 *
 * monitors.h5 layout: one 1D float64 dataset per column, chunked and extendible,
 * each with a "units" attribute: /time, /I/h, /I/u, /I/n, /II/Q, /II/Ek, /II/n
 * (groups named after the sections), /mass/upstream, /mass/outflow, /mass/total,
 * /energy/total; and /summary with attributes <column>_max and <column>_t_max
 * (time of the maximum, s) for every column but time, and samples; each with its
 * unit in the string attribute <attribute>_units. The file is sealed (io.h: a
 * trailer with a checksum of the whole file, checked before HDF5 parses it).
 */
#ifndef DFSPH_MONITOR_H
#define DFSPH_MONITOR_H

#include <hdf5.h>
#include <stdint.h>

struct sim;

#define MONITOR_MAX_COLS 40

struct monitor {
    int ncols;
    char name[MONITOR_MAX_COLS][64];  /* dataset path, e.g. "I/h" */
    char units[MONITOR_MAX_COLS][16];
    int n, cap;                       /* samples */
    double *data;                     /* n x ncols, row-major */
    int64_t next_k;                   /* index of the next sample time */
};

void monitor_init(struct monitor *m, const struct sim *s);
void monitor_free(struct monitor *m);

/* Whether the run has reached the next sample time; take a sample if it has. */
int monitor_is_due(const struct monitor *m, const struct sim *s);
void monitor_sample_if_due(struct monitor *m, const struct sim *s);
/* Take a sample now (forced at the end time). */
void monitor_sample(struct monitor *m, const struct sim *s);

/* Has the flow settled: total kinetic energy per fluid mass below ek_per_mass (J/kg)
 * in every sample of the last `window` seconds? Derived from the series alone, so
 * a resumed run decides exactly as an uninterrupted one. */
int monitor_settled(const struct monitor *m, double ek_per_mass, double window);

/* Column index of a name, or -1. */
int monitor_column(const struct monitor *m, const char *name);

/* Write the series as datasets under group `grp` of an open file ("/" for the root). */
int monitor_write(const struct monitor *m, hid_t file, const char *grp);
/* Read a series written by monitor_write into m (columns must match m's). 0 or -1. */
int monitor_read(struct monitor *m, hid_t file, const char *grp, char *msg, size_t n);
/* Rewrite DIR/monitors.h5 atomically. 0 or -1. */
int monitor_write_file(const struct monitor *m, const char *dir);
/* The summary (maxima and their times) as attributes of group `grp`. */
int monitor_write_summary(const struct monitor *m, hid_t file, const char *grp);

#endif
