/* Internal to the reference (engine/ref): exact means over a disc, the converged form of every
 * Poisson-disc blur (ref_disc.c). */
#ifndef NACRE_REF_DISC_H
#define NACRE_REF_DISC_H

#include <stddef.h>
#include <stdint.h>

#include "nacre/nacre.h"

/* Level l samples the unit disc at the midpoints of 2^l x 6*2^l equal-area polar cells. */
#define REF_DISC_LEVELS 8
#define REF_DISC_MAX_CHANNELS 8

typedef struct ref_disc_table {
    double *pts; /* x, y pairs of every level, level after level */
    size_t first[REF_DISC_LEVELS + 1];
} ref_disc_table;

/* Work done by the disc means of one thread (summed into nacre_ref_stats). */
typedef struct ref_counters {
    uint64_t integrals, samples, unconverged;
} ref_counters;

/* Integrand at point (px, py) of the unit disc; writes `channels` values. */
typedef void (*ref_disc_fn)(const void *ctx, double px, double py, double *out);

nacre_result ref_disc_table_init(ref_disc_table *t, nacre_error *err);
void ref_disc_table_free(ref_disc_table *t);
/* Mean of fn over the unit disc, refined level by level until no channel changes by more than
 * tol. `extent` is the disc's radius in units of the integrand's finest detail (texels), which
 * picks the first level. With ratio >= 0, channel `ratio` is a weight and the other channels
 * are compared after dividing by it (coverage-normalized blurs). */
void ref_disc_mean(const ref_disc_table *t, ref_disc_fn fn, const void *ctx, int channels, int ratio, double extent,
                   double tol, double *out, ref_counters *cnt);

/* The unit disc onto the standard 2D Gaussian, area to mass: the point (px, py) goes to itself
 * times the scale returned, in sigmas. ref_disc_mean of an integrand read at the scaled points
 * is then the Gaussian-weighted mean, without truncation. */
double ref_gauss_warp(double px, double py);
/* How far out, in sigmas, the finest level's outermost ring reaches under that warp. */
#define REF_GAUSS_REACH_SIGMAS 3.330218444630791 /* sqrt(2 REF_DISC_LEVELS ln 2): 2 ln(2 x its ring count) squared sigmas */

#endif
