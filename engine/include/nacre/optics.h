/* nacre/optics.h - layers from optical coefficients (docs/physics.md, section 9).
 *
 * A gap whose layer gives `sigma_s` (scattering, per metre stored) is a slab of turbid medium
 * with the layer's `sigma_a` (absorption) and `g` (Henyey-Greenstein anisotropy). Its diffuse
 * reflectance and transmittance come from the two-flux (Kubelka-Munk) solution, its lateral
 * spread from Burley's normalized diffusion profile fitted as a sum of Gaussians; the renderer's
 * glow, gap absorption and light blur of that gap are derived from them (one module, read by
 * the GPU parameters and the CPU reference alike). Pure functions of doubles: no allocation,
 * no state, finite for every finite input (zero depth, no scattering, no absorption, depths of
 * kilometres). */
#ifndef NACRE_OPTICS_H
#define NACRE_OPTICS_H

#include <stdbool.h>

#include "nacre/material.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A slab's diffuse reflectance R and transmittance T for diffuse light, and ln T (finite where
 * T underflows to 0). */
typedef struct nacre_slab {
    double R, T, log_T;
} nacre_slab;

/* Kubelka-Munk for a slab of depth d (metres): K = 2 sigma_a, S = sigma_s (1 - g),
 * a = 1 + K / S, b = sqrt(a^2 - 1), x = b S d, R = sinh x / (a sinh x + b cosh x),
 * T = b / (a sinh x + b cosh x); S = 0 gives R = 0, T = exp(-K d); K = 0 gives
 * R = S d / (1 + S d), T = 1 / (1 + S d). Coefficients per metre. */
nacre_slab nacre_optics_km_slab(double sigma_a, double sigma_s, double g, double d);

/* The adding equation: a slab over a stack of reflectance R_below (light from above),
 * R = R_top + T_top^2 R_below / (1 - R_top R_below). */
double nacre_optics_add(nacre_slab top, double R_below);

/* Unpolarized Fresnel reflectance of a smooth dielectric of index n, light from outside at
 * cosine c (the shaders' fresnel_dielectric). */
double nacre_optics_fresnel(double c, double n);
/* r_e: the external diffuse reflectance, F averaged over the cosine-weighted hemisphere. */
double nacre_optics_diffuse_fresnel(double n);
/* r_i = 1 - (1 - r_e) / n^2: the share of diffuse light from inside that the interface sends
 * back down (0 for n <= 1). The shaders take it as a specialization constant from here. */
double nacre_optics_internal_reflectance(double n);
/* A stack of diffuse reflectance R (seen from inside) under a smooth interface of index n,
 * viewed at cosine cos_v and lit at cos_l: (1 - F(cos_v)) (1 - F(cos_l)) R / (n^2 (1 - r_i R)),
 * r_i = 1 - (1 - r_e) / n^2. n <= 1 returns R (no interface). */
double nacre_optics_interface(double R, double n, double cos_v, double cos_l);

/* Burley's normalized diffusion profile (Burley 2015; Christensen and Burley 2015) at radius r
 * for shape d, normalized to 1 over the plane: s (e^(-s r) + e^(-s r / 3)) / (8 pi r), s = 1/d. */
double nacre_optics_burley(double r, double d);
/* Christensen and Burley's shape for a searchlight and the mean free path: d = mfp / s(A),
 * s(A) = 1.85 - A + 7 |A - 0.8|^3, A the medium's multiple-scattering albedo. */
double nacre_optics_burley_shape(double mfp, double albedo);

/* The profile as a sum of 2D Gaussians of per-axis variance variance[i] d^2 and weight
 * weight[i] (summing to 1), fitted by least squares to its radial density in code. */
enum { NACRE_OPTICS_GAUSSIANS = 16 };
typedef struct nacre_gaussian_fit {
    int count;
    double weight[NACRE_OPTICS_GAUSSIANS], variance[NACRE_OPTICS_GAUSSIANS];
} nacre_gaussian_fit;
void nacre_optics_burley_fit(nacre_gaussian_fit *out);

/* What gap k (the medium between layers k - 1 and k) derives, per channel. `derived` is false
 * (and the rest zero) unless k >= 1, the gap has depth and some channel of its sigma_s is > 0:
 * such a gap keeps the hand-authored rules. */
typedef struct nacre_gap_optics {
    bool derived;
    nacre_slab slab[3];       /* Kubelka-Munk R, T of the gap */
    double absorption[3];     /* per metre: exp(-absorption d) = T, the gap's Beer-Lambert slot */
    double glow[3];           /* = R: what the gap sends back up of the light entering its top */
    double albedo[3];         /* the medium's multiple-scattering albedo (semi-infinite KM: a - b) */
    double mfp_m[3];          /* 1 / (sigma_a + sigma_s (1 - g)) */
    double profile_d_m[3];    /* Burley's shape d */
    double light_radius_m[3]; /* the light blur radius of the gap: 2 sqrt(the spread's variance) */
} nacre_gap_optics;
void nacre_material_gap_optics(const nacre_material *m, int k, nacre_gap_optics *out);

/* The whole stack's diffuse reflectance face on, per channel: every layer as a sheet
 * (R = opacity base, T = (1 - opacity) sqrt(tint) each way, as the physical scene has it) and
 * every gap as its slab (derived, or absorbing only: T = exp(-2 sigma_a d)), added bottom up,
 * closed by the interface when `ior` is set. False (out zero) where a layer's base or opacity
 * is a map: the stack is not uniform. */
bool nacre_material_stack_albedo(const nacre_material *m, double out[3]);

#ifdef __cplusplus
}
#endif

#endif
