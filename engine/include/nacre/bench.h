/* nacre/bench.h - the device's bilinear fetch limit, for `nacre bench --peak`.
 *
 * The composite and the light-map passes are chains of bilinear texture fetches, so their
 * speed limit is the rate at which the device filters texels. nacre_peak_measure runs a probe
 * that does nothing but fetch (shaders/peak.*.glsl: 16 or 64 unrolled bilinear fetches per
 * pixel, summed) for each format the engine reads, in a compute and in a fragment shader, and
 * reports fetches per second. The rate is the slope between the two fetch counts, so the fixed
 * cost of launching, rasterizing and writing a pixel is left out: it is the cost of one more
 * fetch. Each variant runs once unmeasured first (shader compilation), then `repeats` rounds of
 * the 16- and the 64-fetch pass back to back; the rate is the median over rounds of each
 * round's slope, so a machine whose load changes between rounds still gives a usable figure.
 *
 * Two fetch patterns, each a row of the table: a plain one, a 2D texture read on a small
 * coherent grid (the device's limit as plainly as a shader can reach it), and the engine's own
 * shape, a 2D array read along a spiral while cycling its layers (one layer per material layer,
 * as the composite does). A share of the peak is quoted against the best of them.
 */
#ifndef NACRE_BENCH_H
#define NACRE_BENCH_H

#include "nacre/nacre.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum nacre_peak_stage {
    NACRE_PEAK_COMPUTE = 0,
    NACRE_PEAK_FRAGMENT = 1,
    NACRE_PEAK_STAGE_COUNT
} nacre_peak_stage;

typedef enum nacre_peak_format {
    NACRE_PEAK_RGBA8_SRGB = 0, /* base colour maps (normal and opacity maps are 8-bit too) */
    NACRE_PEAK_RGBA16F = 1,    /* light maps */
    NACRE_PEAK_FORMAT_COUNT
} nacre_peak_format;

typedef enum nacre_peak_pattern {
    NACRE_PEAK_PLAIN = 0,  /* a 2D texture, an 8-wide grid of offsets half a texel apart */
    NACRE_PEAK_SPIRAL = 1, /* a 2D array: a golden-angle spiral within 4 texels, 4 layers cycled */
    NACRE_PEAK_PATTERN_COUNT
} nacre_peak_pattern;

typedef struct nacre_peak_desc {
    int size;    /* pixels (and texels) per side of the probe; 0: 512 */
    int repeats; /* measured rounds; 0: 9 */
} nacre_peak_desc;

typedef struct nacre_peak_rate {
    double fetches_per_s; /* bilinear fetches per second: median slope between 16 and 64 fetches */
    double ms_lo, ms_hi;  /* median GPU ms of the 16- and 64-fetch passes */
    double fetches_lo, fetches_hi; /* fetches each pass issues (pixels x 16, pixels x 64) */
} nacre_peak_rate;

typedef struct nacre_peak_result {
    char device[256];
    int size, repeats;
    nacre_peak_rate rate[NACRE_PEAK_PATTERN_COUNT][NACRE_PEAK_STAGE_COUNT][NACRE_PEAK_FORMAT_COUNT];
} nacre_peak_result;

nacre_result nacre_peak_measure(nacre_context *ctx, const nacre_peak_desc *desc, nacre_peak_result *out,
                                nacre_error *err);
const char *nacre_peak_stage_name(nacre_peak_stage s);   /* "compute", "fragment" */
const char *nacre_peak_format_name(nacre_peak_format f); /* "rgba8-srgb", "rgba16f" */
const char *nacre_peak_pattern_name(nacre_peak_pattern p); /* "plain-2d", "array-spiral" */

#ifdef __cplusplus
}
#endif
#endif
