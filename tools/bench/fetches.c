/* The fetch model: how many bilinear fetches the shaders issue, counted from their loops
 * (shaders/layers.glsl shade(), shaders/propagate.comp.glsl). docs/performance.md writes the
 * same formula out; change both together. */
#include <math.h>

#include "bench.h"

static bool has_base(const nacre_layer *l) { return l->base_source == NACRE_SOURCE_MAP; }
static bool has_opacity_map(const nacre_layer *l) { return l->opacity_source != NACRE_SOURCE_CONSTANT; }
static bool has_normal(const nacre_layer *l) { return l->normal_path != NULL; }
static int disc(const nacre_material *m) { return m->taps == 1 ? 0 : m->taps; }

bench_fetches bench_composite_fetches(const nacre_material *m)
{
    bench_fetches f = {0, 0};
    int M = disc(m);
    /* BLUR_BASE: some layer has a base map, a blur scale > 0 and depth above it. */
    bool blur_base = false;
    double cum = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        cum += k > 0 ? m->layers[k].depth_m : 0;
        if (has_base(&m->layers[k]) && m->layers[k].blur > 0 && cum > 0) blur_base = true;
    }
    bool n0 = has_normal(&m->layers[0]);
    double cum_depth = 0, light2 = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        double d = k > 0 ? l->depth_m : 0;
        cum_depth += d;
        double rl = k > 0 ? m->blur_per_depth * l->blur * d : 0;
        light2 += rl * rl;
        if (has_base(l)) /* centre + M taps when this layer's disc has a radius */
            f.rgba8 += 1 + (blur_base && l->blur > 0 && cum_depth > 0 ? M : 0);
        if (l->opacity_source == NACRE_SOURCE_MAP) f.rgba8 += 1; /* one prefiltered sample */
        if (has_normal(l)) f.rgba8 += 1;                          /* n0, or the bend below layer k */
        if (m->lighting == NACRE_LIGHTING_LIGHTMAP) f.rgba16f += 1;
        else if (k > 0 && n0)
            f.rgba8 += m->lighting == NACRE_LIGHTING_NORMAL_TAPS && light2 > 0 ? 1 + M : 1;
    }
    return f;
}

bench_fetches bench_propagate_fetches(const nacre_material *m, bool stretch)
{
    bench_fetches f = {0, 0};
    if (m->lighting != NACRE_LIGHTING_LIGHTMAP) return f;
    double texels = (double)m->lightmap_size * m->lightmap_size;
    int M = disc(m);
    for (int k = 1; k < m->layer_count; ++k) {
        const nacre_layer *above = &m->layers[k - 1];
        double r = m->blur_per_depth * m->layers[k].blur * m->layers[k].depth_m;
        double taps = 1 + (r > 0 ? M : 0);
        f.rgba16f += texels * (taps + (stretch ? 1 : 0));
        if (m->interlayer_shadowing && has_opacity_map(above)) f.rgba8 += texels * taps;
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
