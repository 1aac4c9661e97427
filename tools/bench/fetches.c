/* The fetch model: how many bilinear fetches the shaders issue, counted from their loops
 * (shaders/layers.glsl shade(), shaders/propagate.comp.glsl, shaders/propagate_gauss.comp.glsl,
 * shaders/propagate_pyr_*.comp.glsl). docs/performance.md writes the
 * same formula out; change both together. */
#include <math.h>

#include "bench.h"
#include "nacre/pyramid.h"

static bool has_base(const nacre_layer *l) { return l->base_source == NACRE_SOURCE_MAP; }
static bool has_opacity_map(const nacre_layer *l) { return l->opacity_source != NACRE_SOURCE_CONSTANT; }
static bool has_normal(const nacre_layer *l) { return l->normal_path != NULL; }
static int disc(const nacre_material *m) { return m->taps == 1 ? 0 : m->taps; }
static bool any3(const double v[3]) { return v[0] > 0 || v[1] > 0 || v[2] > 0; }
static bool differ(const double v[3]) { return v[0] != v[1] || v[1] != v[2]; }
/* Layer k's light radius per channel, as the renderer's parameters have it. */
static void light_r(const nacre_material *m, int k, double r[3]) { nacre_material_light_radii(m, k, r, NULL); }
/* LIGHT_CHANNELS: some layer's light radius differs by channel, so every light blur takes a disc
 * per channel (params.c, nacre_params_spec). */
static bool light_channels(const nacre_material *m)
{
    for (int k = 1; k < m->layer_count; ++k) {
        double r[3], R[3];
        nacre_material_light_radii(m, k, r, R);
        if (differ(r) || differ(R)) return true;
    }
    return false;
}
/* BASE_CHANNELS: some blurred base map's blur scale differs by channel. */
static bool base_channels(const nacre_material *m)
{
    double cum = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        const float *b = m->layers[k].blur;
        cum += k > 0 ? m->layers[k].depth_m : 0;
        if (has_base(&m->layers[k]) && cum > 0 && (b[0] != b[1] || b[1] != b[2]) && (b[0] > 0 || b[1] > 0 || b[2] > 0))
            return true;
    }
    return false;
}

bench_fetches bench_composite_fetches(const nacre_material *m)
{
    bench_fetches f = {0, 0};
    int M = disc(m);
    /* BLUR_BASE: some layer has a base map, a blur scale > 0 and depth above it. */
    bool blur_base = false;
    double cum = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        cum += k > 0 ? m->layers[k].depth_m : 0;
        const float *b = m->layers[k].blur;
        if (has_base(&m->layers[k]) && (b[0] > 0 || b[1] > 0 || b[2] > 0) && cum > 0) blur_base = true;
    }
    /* BASE_PYRAMID: "pyramid" and some base or opacity map blurred (params.c). */
    bool pyramid_on = false;
    cum = 0;
    for (int k = 0; k < m->layer_count && m->base_blur == NACRE_BASE_BLUR_PYRAMID; ++k) {
        cum += k > 0 ? m->layers[k].depth_m : 0;
        const float *b = m->layers[k].blur;
        if ((has_base(&m->layers[k]) || has_opacity_map(&m->layers[k])) && (b[0] > 0 || b[1] > 0 || b[2] > 0) && cum > 0)
            pyramid_on = true;
    }
    bool n0 = has_normal(&m->layers[0]);
    const int light_discs = light_channels(m) ? 3 : 1, base_discs = base_channels(m) ? 3 : 1;
    double cum_depth = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        double d = k > 0 ? l->depth_m : 0, beta[3], R[3];
        cum_depth += d;
        nacre_material_light_radii(m, k, NULL, R);
        for (int c = 0; c < 3; ++c) beta[c] = l->blur[c];
        /* BASE_PYRAMID: every inner layer's base and opacity map is read from its pyramid, four
         * trilinear reads (8 fetches) per disc whatever the radius (shaders/map_pyramid.glsl). */
        const bool pyr = pyramid_on && k > 0;
        if (has_base(l)) /* per disc, centre + M taps when its radius is not 0 */
            for (int c = 0, n = k > 0 ? base_discs : 1; c < n; ++c) /* the outer layer: never blurred, one disc */
                f.rgba8 += pyr ? 8 : 1 + (blur_base && beta[n == 1 ? 0 : c] > 0 && cum_depth > 0 ? M : 0);
        if (l->opacity_source == NACRE_SOURCE_MAP) f.rgba8 += pyr ? 8 : 1; /* one prefiltered sample */
        if (has_normal(l)) f.rgba8 += 1;                          /* n0, or the bend below layer k */
        if (m->lighting == NACRE_LIGHTING_LIGHTMAP) f.rgba16f += 1;
        else if (k > 0 && n0)
            for (int c = 0; c < light_discs; ++c)
                f.rgba8 += m->lighting == NACRE_LIGHTING_NORMAL_TAPS && R[light_discs == 1 ? 0 : c] > 0 ? 1 + M : 1;
    }
    return f;
}

/* Reads of one pass of the Gaussian propagation along axis a at the density given (metres per
 * UV): the centre and 2 a side per two texels of the widest channel's 3-sigma window, sigma
 * 1.05 r/2, at most taps/2 a side (propagate_gauss.comp.glsl). */
static double gauss_reads(const nacre_material *m, const double r[3], double density)
{
    double rmax = fmax(r[0], fmax(r[1], r[2]));
    if (!(rmax > 0) || !(density > 1e-9)) return 1;
    double s = fmin(1.05 * 0.5 * rmax / density * m->lightmap_size, 4.0 * m->lightmap_size);
    double H = ceil(3.0 * s), pairs = floor((H + 1) / 2), side = disc(m) / 2;
    return 1 + 2 * fmin(pairs, side);
}

/* Reads per texel of one pyramid step (propagation "pyramid") of radii r at the density given
 * (metres per UV; NULL: every level, no comb), counted as bilinear fetches in `f`'s rgba16f
 * (the rgba32f levels with them, as the Gaussian's temporary): level 0 reads the light map,
 * level L >= 1 nine of level L-1 a texel (a quarter of the texels of the level below); the read
 * the coverage, then level 0 (every radius 0) or the stretch texel and per channel one trilinear read (two fetches) or, where
 * the axes' variances differ past 1.1x, a comb of n of them (propagate_pyr_read.comp.glsl). */
static double pyramid_reads(const nacre_material *m, const double r[3], int channels, bool stretch,
                            const float density[2])
{
    double rmax = fmax(r[0], fmax(r[1], r[2]));
    int size = m->lightmap_size, top = nacre_pyramid_levels_max(size), n = 1;
    if (!any3(r)) top = 0;
    else if (density && density[0] > 1e-9 && density[1] > 1e-9) {
        double dmin = fmin(density[0], density[1]), ratio = pow(fmax(density[0], density[1]) / dmin, 2);
        top = nacre_pyramid_top(size, 1.01 * 0.5 * rmax * size / dmin);
        if (ratio > 1.1) n = (int)fmin(8, fmax(2, ceil(sqrt(12 * (ratio - 1) + 1))));
    }
    double build = 0;
    for (int l = 1; l <= top; ++l) build += 9 * ldexp(1.0, -2 * l);
    return 1 + build + 1 + (top > 0 ? (stretch ? 1 : 0) + channels * 2 * n : 1);
}

bench_fetches bench_propagate_fetches(const nacre_material *m, bool stretch, const float density[2])
{
    bench_fetches f = {0, 0};
    if (m->lighting != NACRE_LIGHTING_LIGHTMAP) return f;
    double texels = (double)m->lightmap_size * m->lightmap_size;
    int M = disc(m), discs = light_channels(m) ? 3 : 1;
    for (int k = 1; k < m->layer_count; ++k) {
        const nacre_layer *above = &m->layers[k - 1];
        double r[3];
        light_r(m, k, r);
        bool shadow_map = m->interlayer_shadowing && has_opacity_map(above);
        if (m->propagation == NACRE_PROPAGATION_PYRAMID) { /* the opacity once, at level 0 */
            f.rgba16f += texels * pyramid_reads(m, r, discs, stretch, density);
            if (shadow_map) f.rgba8 += texels;
            continue;
        }
        if (m->propagation == NACRE_PROPAGATION_GAUSSIAN) {
            /* u: the light map (and the opacity map) per read; v: the rgba32f temporary per read
             * (two layers with LIGHT_CHANNELS; counted with the rgba16f fetches) and the centre's
             * coverage; each pass its stretch texel. */
            double u = gauss_reads(m, r, density ? density[0] : INFINITY);
            double v = gauss_reads(m, r, density ? density[1] : INFINITY);
            if (!density && any3(r)) u = v = 1 + 2 * (M / 2); /* no density: the cap */
            f.rgba16f += texels * (u + v * (discs == 3 ? 2 : 1) + 1 + (stretch ? 2 : 0));
            if (shadow_map) f.rgba8 += texels * u;
            continue;
        }
        /* The centre once, M taps per disc (a disc per channel with LIGHT_CHANNELS). */
        double taps = 1 + (any3(r) ? discs * M : 0);
        f.rgba16f += texels * (taps + (stretch ? 1 : 0));
        if (shadow_map) f.rgba8 += texels * taps;
    }
    return f;
}

double bench_peak_best(const nacre_peak_result *peak, nacre_peak_stage s, nacre_peak_format f)
{
    double best = NAN;
    for (int pt = 0; pt < NACRE_PEAK_PATTERN_COUNT; ++pt) {
        double r = peak->rate[pt][s][f].fetches_per_s;
        if (r > 0 && !(r <= best)) best = r; /* NaN (not measured) never wins */
    }
    return best;
}

double bench_peak_rate(const nacre_peak_result *peak, nacre_shading_path path, nacre_peak_format f)
{
    return bench_peak_best(peak, path == NACRE_PATH_COMPUTE ? NACRE_PEAK_COMPUTE : NACRE_PEAK_FRAGMENT, f);
}

double bench_fetch_ms(bench_fetches f, double pixels, double peak8, double peak16)
{
    if (!(peak8 > 0) || !(peak16 > 0)) return NAN;
    return pixels * (f.rgba8 / peak8 + f.rgba16f / peak16) * 1e3;
}
