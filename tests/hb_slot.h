/*
 * hb_slot.h -- steady plane Poiseuille flow of a Herschel-Bulkley fluid (Bingham for
 * N = 1) between no-slip plates d apart under a pressure gradient G (Pa/m), the closed
 * form that tests/check_poiseuille.c checks the solver against and tests/outlet_head.c
 * applies to the bottom outlet (docs/validation.md, "The outlet as a slot").
 *
 *   shear stress tau = G (d/2 - s), s the distance to the nearer plate; unyielded
 *   (a plug) where tau < tau_y, i.e. s > L = d/2 - tau_y / G; with a = G / K,
 *     u(s) = a^(1/N) N/(N+1) [L^((N+1)/N) - (L - min(s, L))^((N+1)/N)]
 *   and no flow at all when L <= 0 (G <= 2 tau_y / d). The plug's share of the gap is
 *   2 tau_y / (G d). Bird, Dai & Yarusso (1983), Rev. Chem. Eng. 1, eq. for slit flow.
 * Units: SI (m, Pa, Pa s^N, m/s; the discharge per unit width in m^2/s).
 */
#ifndef DFSPH_HB_SLOT_H
#define DFSPH_HB_SLOT_H

#include <math.h>

static inline double hb_slot_velocity(double G, double tau_y, double K, double N, double s, double d)
{
    const double a = G / K, L = d / 2.0 - tau_y / G;
    if (G <= 0.0 || L <= 0.0)
        return 0.0;
    if (s > d - s)
        s = d - s;
    const double sc = s < L ? s : L;
    return pow(a, 1.0 / N) * N / (N + 1.0) * (pow(L, (N + 1.0) / N) - pow(L - sc, (N + 1.0) / N));
}

/* q = the integral of u over the gap (Simpson, 2000 intervals: the profile is smooth
 * but for the kink at the plug's edge, where Simpson's error is ~1e-6 relative). */
static inline double hb_slot_discharge(double G, double tau_y, double K, double N, double d)
{
    const int m = 2000;
    double q = 0.0;
    for (int k = 0; k <= m; k++) {
        const double w = (k == 0 || k == m) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        q += w * hb_slot_velocity(G, tau_y, K, N, d * k / m, d);
    }
    return q * d / m / 3.0;
}

#endif
