/*
 * kernel.h -- the Wendland C2 kernel in 2D (model.md §3.2).
 *
 *   W(r, h) = aD (1 - q/2)^4 (2q + 1),   q = r/h in [0, 2],   aD = 7 / (4 pi h^2)   [1/m^2]
 *
 * Its radial derivative has a factor q, so the gradient needs no division by r:
 *
 *   dW/dr   = -(5 aD / h) q (1 - q/2)^3
 *   F(r)    = (dW/dr) / r = -(5 aD / h^2) (1 - q/2)^3          [1/m^4]
 *   grad_i W_ij = (r_i - r_j) F(r_ij)
 *
 * Wendland, H. (1995) Adv. Comput. Math. 4, 389-396; 2D normalisation as in
 * Dehnen & Aly (2012) MNRAS 425, 1068, table 1.
 */
#ifndef DFSPH_KERNEL_H
#define DFSPH_KERNEL_H

#include <math.h>

struct kernel {
    double h;      /* smoothing length, m */
    double inv_h;  /* 1/h */
    double a_d;    /* 7/(4 pi h^2) */
    double f_c;    /* 5 a_d / h^2 */
    double rc2;    /* support radius squared, (2h)^2 */
};

static inline struct kernel kernel_make(double h)
{
    struct kernel k;
    k.h = h;
    k.inv_h = 1.0 / h;
    k.a_d = 7.0 / (4.0 * M_PI * h * h);
    k.f_c = 5.0 * k.a_d / (h * h);
    k.rc2 = 4.0 * h * h;
    return k;
}

/* W(r) for r < 2h (callers test r^2 < rc2). */
static inline double kernel_w(const struct kernel *k, double r)
{
    double q = r * k->inv_h;
    double t = 1.0 - 0.5 * q;
    double t2 = t * t;
    return k->a_d * t2 * t2 * (2.0 * q + 1.0);
}

/* F(r) = W'(r)/r for r < 2h; negative. */
static inline double kernel_f(const struct kernel *k, double r)
{
    double t = 1.0 - 0.5 * r * k->inv_h;
    return -k->f_c * t * t * t;
}

/* W(r) and F(r) for a smoothing length given per pair (the levels of sim.h), by its
 * inverse ih = 1/h: one division per pair, shared by both. */
static inline double kernel_w_ih(double ih, double r)
{
    const double q = r * ih, t = 1.0 - 0.5 * q, t2 = t * t;
    return 7.0 / (4.0 * M_PI) * ih * ih * t2 * t2 * (2.0 * q + 1.0);
}

static inline double kernel_f_ih(double ih, double r)
{
    const double t = 1.0 - 0.5 * r * ih, ih2 = ih * ih;
    return -35.0 / (4.0 * M_PI) * ih2 * ih2 * t * t * t;
}

#endif
