/* The bilinear fetch-rate probe (engine/gpu/peak.c, `nacre bench --peak`): nothing but fetches,
 * unrolled, summed so that none is dead code. Two variants differ only in the fetch count, so
 * the difference of their times is the cost of the extra fetches alone. NACRE_PEAK_PLAIN reads
 * a plain 2D texture on a coherent grid, the device's limit; without it the probe reads the
 * engine's pattern, a spiral through the layers of a 2D array. */
#ifndef NACRE_PEAK_GLSL
#define NACRE_PEAK_GLSL
#extension GL_EXT_control_flow_attributes : require

#ifdef NACRE_PEAK_PLAIN_HI
#define NACRE_PEAK_PLAIN
#define NACRE_PEAK_HI
#endif

#ifdef NACRE_PEAK_PLAIN
layout(set = 0, binding = 0) uniform sampler2D peak_tex;
#else
layout(set = 0, binding = 0) uniform sampler2DArray peak_tex;
#endif
/* xy: 1 / texture size (one texel per pixel), z: array layers in use. */
layout(push_constant) uniform PeakPush { vec4 scale; } peak_pc;

#ifdef NACRE_PEAK_HI
const int PEAK_FETCHES = 64;
#else
const int PEAK_FETCHES = 16;
#endif

vec4 peak_fetch(vec2 pixel)
{
    vec2 uv = pixel * peak_pc.scale.xy;
    vec4 acc = vec4(0.0);
#ifdef NACRE_PEAK_PLAIN
    /* Rows of 8 offsets half a texel apart, each a quarter texel off the texel grid so every
     * fetch still filters four texels; all within 4 texels, read in the same order by every
     * pixel, so neighbouring pixels read neighbouring texels. */
    [[unroll]] for (int i = 0; i < PEAK_FETCHES; ++i) {
        vec2 o = (vec2(float(i & 7), float(i >> 3)) * 0.5 + 0.25) * peak_pc.scale.xy;
        acc += textureLod(peak_tex, uv + o, 0.0);
    }
#else
    /* A golden-angle spiral within 4 texels, at fractional positions so that every fetch
     * filters four texels: the footprint of a small Poisson disc. Layers cycle, as the
     * composite reads a different array layer per material layer. */
    [[unroll]] for (int i = 0; i < PEAK_FETCHES; ++i) {
        float a = float(i) * 2.39996323;
        float r = 0.37 + 3.6 * sqrt((float(i) + 0.5) / float(PEAK_FETCHES));
        vec2 o = r * vec2(cos(a), sin(a)) * peak_pc.scale.xy;
        acc += textureLod(peak_tex, vec3(uv + o, float(i & 3)), 0.0);
    }
#endif
    return acc * (1.0 / float(PEAK_FETCHES));
}
#endif
