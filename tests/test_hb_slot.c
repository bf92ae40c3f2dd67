/*
 * test_hb_slot -- the closed form of steady slot flow (tests/hb_slot.h), which
 * check_poiseuille and outlet_head rely on, against independent formulas:
 *
 * 1. Newtonian (tau_y = 0, N = 1): q = G d^3 / (12 mu).
 * 2. Bingham (N = 1): the slit analogue of the Buckingham-Reiner equation,
 *    q = G d^3 / (12 mu_p) (1 - 3 phi / 2 + phi^3 / 2), phi = 2 tau_y / (G d) the plug's
 *    share (Bird, Dai & Yarusso 1983; Chhabra & Richardson 2008, slit flow of a Bingham
 *    plastic).
 * 3. Herschel-Bulkley: the profile integrated by hand, with m = (N + 1) / N,
 *    a = G / K, L = d/2 - tau_y / G:  q = 2 a^(1/N) [L^(m+1) / (m+1) + (d/2 - L) L^m / m].
 * 4. No flow at or below the yield threshold G d / 2 <= tau_y.
 * The numbers are the flume's debris (tau_y = 90 Pa, K = 4.526 Pa s^N, N = 0.795) in the
 * 1 cm outlet; tolerances 1e-6 relative (Simpson with 2000 intervals; the kink at the
 * plug's edge limits it).
 */
#include <math.h>
#include <stdio.h>

#include "hb_slot.h"

static int check(const char *what, double err, double tol)
{
    int ok = err <= tol;
    printf("  %-62s %10.3g  (tolerance %g)  %s\n", what, err, tol, ok ? "ok" : "FAIL");
    return !ok;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

int main(void)
{
    int fail = 0;
    const double d = 0.01, G = 45000.0;
    printf("test_hb_slot: slot flow, d = %g m, G = %g Pa/m\n", d, G);
    fail += check("Newtonian: q against G d^3 / (12 mu)", rel(hb_slot_discharge(G, 0.0, 2.0, 1.0, d), G * d * d * d / 24.0),
                  1e-9);
    for (int k = 1; k <= 3; k++) {
        const double phi = 0.2 * k, ty = phi * G * d / 2.0, mu = 2.0;
        const double q = hb_slot_discharge(G, ty, mu, 1.0, d);
        const double br = G * d * d * d / (12.0 * mu) * (1.0 - 1.5 * phi + 0.5 * phi * phi * phi);
        char what[96];
        snprintf(what, sizeof what, "Bingham, plug share %.1f: q against Buckingham-Reiner", phi);
        fail += check(what, rel(q, br), 1e-6);
    }
    const double ty = 90.0, K = 4.526, N = 0.795, m = (N + 1.0) / N;
    for (int k = 1; k <= 3; k++) {
        const double phi = 0.2 * k, g = 2.0 * ty / (phi * d), a = g / K, L = d / 2.0 - ty / g;
        const double q = hb_slot_discharge(g, ty, K, N, d);
        const double exact = 2.0 * pow(a, 1.0 / N) * (pow(L, m + 1.0) / (m + 1.0) + (d / 2.0 - L) * pow(L, m) / m);
        char what[96];
        snprintf(what, sizeof what, "Herschel-Bulkley, plug share %.1f: q against the integral", phi);
        fail += check(what, rel(q, exact), 1e-6);
    }
    fail += check("at the yield threshold G = 2 tau_y / d: q (m^2/s)", fabs(hb_slot_discharge(2.0 * ty / d, ty, K, N, d)),
                  0.0);
    fail += check("below it: q (m^2/s)", fabs(hb_slot_discharge(1.5 * ty / d, ty, K, N, d)), 0.0);
    printf("test_hb_slot: %s\n", fail ? "FAILED" : "passed");
    return fail ? 1 : 0;
}
