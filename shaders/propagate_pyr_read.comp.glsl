#version 460
#extension GL_GOOGLE_include_directive : require
/* Propagation "pyramid", pass 3 (docs/technique.md 4): light map k at each texel is the pyramid
 * read at the fractional level whose variance is the step's sigma^2 = (r/2)^2 per axis, in
 * texels of that axis at the texel (the stretch map's metres per UV), per channel with
 * LIGHT_CHANNELS. A read at level l + w is the hardware's trilinear mixture (1 - w) level l +
 * w level l+1, whose variance is the weighted sum of the two levels' (both centred), so w is
 * solved for exactly. Each level's variance at a texel is its build's, 5/12 (4^l - 1), plus the
 * bilinear read's own, 4^l f (1 - f), f the texel's fraction in level l's grid (0 at level 0:
 * a radius of 0 copies); both are counted, per axis. One lod serves both axes, whose fractions
 * differ: where the axes' targets are within ISO_RATIO the lod matches their mean (exact over
 * the texels on average; per texel an axis is off by up to 4^l/8, about 12%), else the lower
 * axis' lod is exact and the other, short by D, gets a comb of n reads spaced s apart along it
 * (a uniform comb adds s^2 (n^2 - 1) / 12), n keeping s within the level's own sigma there, at
 * most ANISO_MAX (past that the teeth separate; the variance stays right). The comb's reads
 * are taken to have the centre's bilinear variance: about 3% of variance too much near the
 * ratio. pc.flags: bit 0 every radius 0 (a copy of level 0), bits 8 and up the top level built
 * for this step; radii past it clamp to it.
 * Chart seams (seams.glsl): a level's texel mixes every chart within its support, so near a seam
 * the read stops at the finest level whose support stays inside the texel's chart (level l read
 * bilinearly reaches 3.5 2^l - 2 texels of level 0: the 6-tap builds add 2.5 2^(i-1) each, the
 * read a texel of level l) and takes no comb: the blur narrows there rather than mix charts,
 * down to the texel itself beside the seam. */
#ifdef NACRE_PYR_READ_F32
#define NACRE_LM_F32
#endif
#include "common.glsl"
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(set = 0, binding = NACRE_B_PROP_TMP) uniform sampler2DArray pyr; /* levels 0..top alone */
#include "propagate.glsl"
#include "seams.glsl"

/* The comb's most reads per channel, and the largest ratio of the axes' target variances read
 * as isotropic (no comb). */
const int ANISO_MAX = 8;
const float ISO_RATIO = 1.1;

/* Variance (level-0 texels squared) of level l read bilinearly at level-0 coordinate x. */
float level_var(int l, float x)
{
    float s = exp2(float(l)), f = fract(x / s - 0.5);
    return 5.0 / 12.0 * (s * s - 1.0) + s * s * f * (1.0 - f);
}

/* The fractional level whose variance, the mean of the two axes' at (x, y), is T; the top past
 * it. One axis: x = y. */
float frac_level(float T, float x, float y, int top)
{
    float lo = 0.0; /* level 0 at a texel centre */
    for (int l = 0; l < top; ++l) {
        float hi = 0.5 * (level_var(l + 1, x) + level_var(l + 1, y));
        if (T <= hi) return float(l) + clamp((T - lo) / max(hi - lo, 1e-30), 0.0, 1.0);
        lo = hi;
    }
    return float(top);
}

/* The variance a read at fractional level lod has at x. */
float lod_var(float lod, float x)
{
    int l = int(floor(lod));
    float w = lod - float(l);
    return w > 0.0 ? mix(level_var(l, x), level_var(l + 1, x), w) : level_var(l, x);
}

void main()
{
    ivec2 p;
    int j;
    vec2 uv;
    if (!propagate_texel(p, j, uv)) return;
    if (!(texelFetch(lm_prev, p, 0).a > 0.0)) {
        imageStore(lm_out, ivec3(p, pc.layer), vec4(0.0));
        return;
    }
    int top = pc.flags >> 8;
    vec3 E;
    if ((pc.flags & 1) != 0 || top == 0) {
        vec4 a = textureLod(pyr, vec3(uv, 0.0), 0.0);
        E = a.a > 0.0 ? a.rgb / a.a : vec3(0.0);
    } else {
        vec2 d = STRETCH != 0u ? texture(stretch_map, uv).xy : frame.density_mean;
        if (!(d.x > 1e-9 && d.y > 1e-9)) d = frame.density_mean;
        vec2 per_m = 0.5 * float(pc.size) / safe_density(d); /* sigma in texels per metre of radius */
        vec2 x = vec2(p) + 0.5;
        uint chart = chart_texel(p, pc.size);
        /* The finest level whose support stays inside the chart: 3.5 2^l - 2 < free distance. */
        float free_texels = float(chart >> 24u), top_in_chart = floor(log2(max((free_texels + 1.0) / 3.5, 1.0)));
        bool seam = seam_near(chart, 3.5 * exp2(float(top)) - 2.0);
        E = vec3(0.0);
        [[unroll]] for (int c = 0; c < LIGHT_DISCS; ++c) {
            /* Past 4 map widths every read is the edge anyway (and the square stays finite). */
            vec2 sig = min(vec2(pc.radius_m[c]) * per_m, vec2(4.0 * float(pc.size)));
            vec2 T = sig * sig;
            bool along_v = false;
            float lod;
            int n = 1;
            float s = 0.0;
            if (max(T.x, T.y) <= ISO_RATIO * min(T.x, T.y)) {
                lod = frac_level(0.5 * (T.x + T.y), x.x, x.y, top);
            } else {
                float lu = frac_level(T.x, x.x, x.x, top), lv = frac_level(T.y, x.y, x.y, top);
                lod = min(lu, lv);
                along_v = lu < lv; /* the axis the level leaves short */
                float Tb = along_v ? T.y : T.x, Ab = lod_var(lod, along_v ? x.y : x.x), D = Tb - Ab;
                if (D > 0.0) {
                    n = clamp(int(ceil(sqrt(12.0 * D / max(Ab, 1e-6) + 1.0))), 2, ANISO_MAX);
                    s = sqrt(12.0 * D / float(n * n - 1));
                }
            }
            if (seam && 3.5 * exp2(ceil(lod)) - 2.0 + 0.5 * float(n - 1) * s >= free_texels) {
                lod = min(lod, (free_texels + 1.0) / 3.5 >= 1.0 ? top_in_chart : 0.0);
                n = 1;
            }
            vec2 axis = (along_v ? vec2(0.0, 1.0) : vec2(1.0, 0.0)) * (s / float(pc.size));
            vec4 acc = vec4(0.0);
            for (int i = 0; i < n; ++i) acc += textureLod(pyr, vec3(uv + axis * (float(i) - 0.5 * float(n - 1)), 0.0), lod);
            vec3 e = acc.a > 0.0 ? acc.rgb / acc.a : vec3(0.0);
            if (LIGHT_DISCS == 1) E = e;
            else E[c] = e[c];
        }
    }
    imageStore(lm_out, ivec3(p, pc.layer), tinted(E, j, p, true));
}
