/* Chart-aware light-map reads (docs/technique.md, "Chart seams"): the dilation and every
 * propagation take the light of the centre texel's chart only. The chart map
 * (engine/mesh/uv_seams.c) gives each texel its chart in the low 24 bits (0: none, past the
 * gutter) and in the high 8 the Chebyshev distance in texels to the nearest texel of another
 * chart. A texel whose reads all lie closer than that reads as before (seam_near false); near a
 * seam each bilinear read becomes its four texels, those of other charts dropped with their
 * weight, and the callers divide by the coverage kept, so nothing leaks and nothing darkens.
 * Needs common.glsl first. */
#ifndef NACRE_SEAMS_GLSL
#define NACRE_SEAMS_GLSL
layout(set = 0, binding = NACRE_B_CHART) uniform usampler2D chart_map;

uint chart_texel(ivec2 p, int size) { return texelFetch(chart_map, clamp(p, ivec2(0), ivec2(size - 1)), 0).r; }
uint chart_id(uint t) { return t & 0xffffffu; }

/* Whether reads up to `reach` texels from the texel (chart map value t) may meet another chart;
 * never for an uncovered texel (chart 0), which every caller leaves out. */
bool seam_near(uint t, float reach) { return SEAMS != 0u && chart_id(t) != 0u && float(t >> 24u) <= reach + 1.0; }

/* The four texels of a bilinear read at uv (clamp to edge), their weights zero where the chart
 * is not c. */
void chart_corners(vec2 uv, uint c, int size, out ivec2 q[4], out vec4 w)
{
    vec2 f = uv * float(size) - 0.5, b = floor(f), t = f - b;
    ivec2 i0 = ivec2(b);
    q[0] = i0, q[1] = i0 + ivec2(1, 0), q[2] = i0 + ivec2(0, 1), q[3] = i0 + ivec2(1, 1);
    w = vec4((1.0 - t.x) * (1.0 - t.y), t.x * (1.0 - t.y), (1.0 - t.x) * t.y, t.x * t.y);
    for (int i = 0; i < 4; ++i) {
        q[i] = clamp(q[i], ivec2(0), ivec2(size - 1));
        if (w[i] > 0.0 && chart_id(chart_texel(q[i], size)) != c) w[i] = 0.0;
    }
}

/* texture(map, uv) over chart c's texels alone. */
vec4 chart_read(sampler2D map, vec2 uv, uint c, int size)
{
    ivec2 q[4];
    vec4 w;
    chart_corners(uv, c, size, q, w);
    vec4 acc = vec4(0.0);
    for (int i = 0; i < 4; ++i)
        if (w[i] > 0.0) acc += w[i] * texelFetch(map, q[i], 0);
    return acc;
}

/* texture(map, vec3(uv, layer)) over chart c's texels alone. */
vec4 chart_read_layer(sampler2DArray map, vec2 uv, int layer, uint c, int size)
{
    ivec2 q[4];
    vec4 w;
    chart_corners(uv, c, size, q, w);
    vec4 acc = vec4(0.0);
    for (int i = 0; i < 4; ++i)
        if (w[i] > 0.0) acc += w[i] * texelFetch(map, ivec3(q[i], layer), 0);
    return acc;
}

/* texture(map, uv), or where `seam` is set (never with SEAMS 0) chart_read. */
vec4 seam_read(sampler2D map, vec2 uv, bool seam, uint c, int size)
{
    return seam ? chart_read(map, uv, c, size) : texture(map, uv);
}

vec4 seam_read_layer(sampler2DArray map, vec2 uv, int layer, bool seam, uint c, int size)
{
    return seam ? chart_read_layer(map, uv, layer, c, size) : texture(map, vec3(uv, float(layer)));
}

/* Whether light-map points a and b (UV) lie in different charts: a parallax read that crossed a
 * seam (layers.glsl), nearest texels compared. */
bool chart_crossed(vec2 a, vec2 b)
{
    if (SEAMS == 0u) return false;
    int size = textureSize(chart_map, 0).x;
    return chart_id(chart_texel(ivec2(floor(a * float(size))), size)) != chart_id(chart_texel(ivec2(floor(b * float(size))), size));
}
#endif
