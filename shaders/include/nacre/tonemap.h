/* The display transforms of docs/lookdev.md, written once in the subset of C and GLSL they
 * share, so that the CLI's PNG (engine/image/image_display.c, in double) and the viewer's
 * present pass (shaders/tonemap.comp.glsl, in float) run the same formulas: no second copy to
 * drift. The includer defines NACRE_TM_REAL (double or float) first. Each operator maps one
 * colour, three components, non-negative and finite, in place; nacre_tm_apply then clamps to
 * [0, 1] (NaN to 0). The operator numbers are nacre_tonemap's (image_display.c asserts it). */
#ifndef NACRE_TONEMAP_H
#define NACRE_TONEMAP_H

#ifndef NACRE_TM_REAL
#error "define NACRE_TM_REAL (double in C, float in GLSL) before including nacre/tonemap.h"
#endif

#define NACRE_TM_NEUTRAL 0
#define NACRE_TM_NONE 1
#define NACRE_TM_ACES 2
#define NACRE_TM_AGX 3

#ifdef VULKAN
#define NACRE_TM_FN
#define NACRE_TM_INOUT inout
#define fmin min
#define fmax max
#else
#define NACRE_TM_FN static inline
#define NACRE_TM_INOUT
#endif

/* c = M c for a 3 x 3 matrix given row by row. */
NACRE_TM_FN void nacre_tm_mul(NACRE_TM_INOUT NACRE_TM_REAL c[3], NACRE_TM_REAL m00, NACRE_TM_REAL m01,
                              NACRE_TM_REAL m02, NACRE_TM_REAL m10, NACRE_TM_REAL m11, NACRE_TM_REAL m12,
                              NACRE_TM_REAL m20, NACRE_TM_REAL m21, NACRE_TM_REAL m22)
{
    NACRE_TM_REAL r0 = m00 * c[0] + m01 * c[1] + m02 * c[2];
    NACRE_TM_REAL r1 = m10 * c[0] + m11 * c[1] + m12 * c[2];
    NACRE_TM_REAL r2 = m20 * c[0] + m21 * c[1] + m22 * c[2];
    c[0] = r0, c[1] = r1, c[2] = r2;
}

/* Khronos PBR Neutral (the Khronos 3D Commerce specification, 2024): below the compression
 * start the image is the input less the offset that cancels a 4% Fresnel at normal incidence,
 * so a base colour under white light of intensity 1 comes out as authored. */
NACRE_TM_FN void nacre_tm_neutral(NACRE_TM_INOUT NACRE_TM_REAL c[3])
{
    const NACRE_TM_REAL start = 0.8 - 0.04, desaturation = 0.15;
    NACRE_TM_REAL x = fmin(c[0], fmin(c[1], c[2]));
    NACRE_TM_REAL offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    for (int i = 0; i < 3; ++i) c[i] -= offset;
    NACRE_TM_REAL peak = fmax(c[0], fmax(c[1], c[2]));
    if (peak < start) return;
    const NACRE_TM_REAL d = 1.0 - start;
    NACRE_TM_REAL new_peak = 1.0 - d * d / (peak + d - start);
    NACRE_TM_REAL g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    for (int i = 0; i < 3; ++i) c[i] = c[i] * (new_peak / peak) * (1.0 - g) + new_peak * g;
}

/* ACES: Stephen Hill's fit of the RRT + sRGB ODT (BakingLab's ACES.hlsl), sRGB linear in and out. */
NACRE_TM_FN void nacre_tm_aces(NACRE_TM_INOUT NACRE_TM_REAL c[3])
{
    nacre_tm_mul(c, 0.59719, 0.35458, 0.04823, 0.07600, 0.90834, 0.01566, 0.02840, 0.13383, 0.83777);
    for (int i = 0; i < 3; ++i) {
        NACRE_TM_REAL v = c[i];
        c[i] = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081);
    }
    nacre_tm_mul(c, 1.60475, -0.53108, -0.07367, -0.10208, 1.10813, -0.00605, -0.00327, -0.07276, 1.07602);
}

/* AgX: Benjamin Wrensch's minimal AgX (2023), the sixth-order polynomial fit of Blender's default
 * AgX base contrast, its inset and outset matrices, and the 2.2 display EOTF it is fitted for. */
NACRE_TM_FN void nacre_tm_agx(NACRE_TM_INOUT NACRE_TM_REAL c[3])
{
    nacre_tm_mul(c, 0.842479062253094, 0.0784335999999992, 0.0792237451477643, 0.0423282422610123,
                 0.878468636469772, 0.0791661274605434, 0.0423756549057051, 0.0784336, 0.879142973793104);
    const NACRE_TM_REAL min_ev = -12.47393, max_ev = 4.026069;
    for (int i = 0; i < 3; ++i) {
        NACRE_TM_REAL e = c[i] > 0.0 ? log2(c[i]) : min_ev; /* log2 of 0 or less: the floor */
        NACRE_TM_REAL x = (fmin(fmax(e, min_ev), max_ev) - min_ev) / (max_ev - min_ev);
        NACRE_TM_REAL x2 = x * x, x4 = x2 * x2;
        c[i] = 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x - 0.00232;
    }
    nacre_tm_mul(c, 1.19687900512017, -0.0980208811401368, -0.0990297440797205, -0.0528968517574562,
                 1.15190312990417, -0.0989611768448433, -0.0529716355144438, -0.0980434501171241, 1.15107367264116);
    for (int i = 0; i < 3; ++i) c[i] = pow(fmax(c[i], 0.0), 2.2);
}

/* The operator `op` (NACRE_TM_*), then the clamp to [0, 1]; an unknown op is none's clamp. */
NACRE_TM_FN void nacre_tm_apply(int op, NACRE_TM_INOUT NACRE_TM_REAL c[3])
{
    if (op == NACRE_TM_NEUTRAL) nacre_tm_neutral(c);
    else if (op == NACRE_TM_ACES) nacre_tm_aces(c);
    else if (op == NACRE_TM_AGX) nacre_tm_agx(c);
    for (int i = 0; i < 3; ++i) c[i] = c[i] > 0.0 ? (c[i] < 1.0 ? c[i] : 1.0) : 0.0;
}

#ifdef VULKAN
#undef fmin
#undef fmax
#endif

#endif
