/* Internal to the reference (engine/ref): the small vector helpers every stage uses, in double
 * precision. Inline: they sit in the innermost loops of the disc integrals. */
#ifndef NACRE_REF_MATH_H
#define NACRE_REF_MATH_H

#include <math.h>
#include <string.h>

static inline double ref_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void ref_cross(const double a[3], const double b[3], double o[3])
{
    double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(o, r, sizeof r);
}

/* v / |v|, or `fallback` when v is too short or too long to normalize (out may alias either). */
static inline void ref_safe_normalize(const double v[3], const double fallback[3], double out[3])
{
    double l2 = ref_dot(v, v);
    if (l2 > 1e-20 && l2 < 1e30) {
        double s = 1.0 / sqrt(l2);
        out[0] = v[0] * s, out[1] = v[1] * s, out[2] = v[2] * s;
    } else {
        memmove(out, fallback, 3 * sizeof *out);
    }
}

static inline double ref_sat(double x) { return x > 0 ? fmin(x, 1.0) : 0.0; }

/* A UV density (metres per UV unit) kept away from 0, since it is divided by. */
static inline double ref_safe_density(double d) { return d > 1e-9 ? d : 1e-9; }

#endif
