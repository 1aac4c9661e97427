#version 460
#extension GL_GOOGLE_include_directive : require
/* Gutter dilation: texels the rasterizer did not cover take the mean of the nearest covered ring
 * (Chebyshev distance 1 .. GUTTER), so blurs never pull empty texels across UV seams. Texels
 * farther than that keep coverage 0 and are left out of every blur's weights.
 * Bounded in cost: a workgroup whose 8x8 block is all covered writes it as it is; any other
 * gathers the coverage of its block and an 8-texel apron into per-row bits (2x2 texels a
 * fetch), finds each texel's ring with 17 rows of bit arithmetic and fetches the covered texels
 * of that ring alone. Searching every ring fetched up to 289 texels for each empty texel, and an
 * atlas is mostly empty texels (docs/performance.md). The ring is summed in the order the full
 * search used (rows, then columns), so the result is the same to the bit. The ring's texels of
 * other charts than the texel's own (seams.glsl: the chart map gives each gutter texel its
 * nearest chart) are left out, so a gutter between two charts holds each side's own light;
 * where the map's chart has none in the ring (the CPU's raster and the device's disagree at an
 * edge) the ring is taken whole, as before. */
#include "common.glsl"
#include "seams.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_RAW_LIGHT) uniform sampler2D raw_light;
layout(set = 0, binding = NACRE_B_RAW_STRETCH) uniform sampler2D raw_stretch;
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(set = 0, binding = NACRE_B_STRETCH_OUT, LM_FORMAT) uniform writeonly image2D stretch_out;
layout(push_constant) uniform Push { PassPush pc; };
const int GUTTER = NACRE_DILATE_GUTTER;
const int BLOCK = 8;
const int TILE = BLOCK + 2 * GUTTER; /* 24: the block and its apron; a row's bits fit a uint */

shared uint s_rows[TILE];  /* bit x of row y: tile texel (x, y) covered */
shared uint s_uncovered;   /* texels of the block the rasterizer left empty */

void store(ivec2 p, vec4 c, vec4 s, vec2 uv0)
{
    imageStore(lm_out, ivec3(p, 0), vec4(c.rgb, c.a > 0.0 ? 1.0 : 0.0));
    if (STRETCH != 0u) imageStore(stretch_out, p, vec4(s.xy, LM_UV != 0u ? uv0 : vec2(0.0)));
}

bool in_map(ivec2 q) { return q.x >= 0 && q.y >= 0 && q.x < pc.size && q.y < pc.size; }

/* Distance from bit x to the nearest set bit of `m` within GUTTER; GUTTER + 1 if none. */
int row_distance(uint m, int x)
{
    uint below = m & ((2u << uint(x)) - 1u) & ~((1u << uint(x - GUTTER)) - 1u);
    uint above = m & ~((1u << uint(x)) - 1u) & ((1u << uint(x + GUTTER + 1)) - 1u);
    int d = GUTTER + 1;
    if (below != 0u) d = x - findMSB(below);
    if (above != 0u) d = min(d, findLSB(above) - x);
    return d;
}

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    uint lid = gl_LocalInvocationIndex;
    bool inside = in_map(p);
    vec4 c = inside ? texelFetch(raw_light, p, 0) : vec4(1.0);
    vec4 s = vec4(0.0);
    if (STRETCH != 0u && inside) s = texelFetch(raw_stretch, p, 0);
    if (lid == 0u) s_uncovered = 0u;
    if (lid < uint(TILE)) s_rows[lid] = 0u;
    barrier();
    if (c.a <= 0.0) atomicAdd(s_uncovered, 1u);
    barrier();
    if (s_uncovered == 0u) { /* the whole block covered: the common case inside a UV0 island */
        if (inside) store(p, c, s, s.zw);
        return;
    }

    /* The tile's coverage, 2x2 texels a gather: 144 gathers over 64 invocations. */
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * BLOCK - GUTTER;
    const int HALF = TILE / 2;
    for (uint i = lid; i < uint(HALF * HALF); i += uint(BLOCK * BLOCK)) {
        ivec2 t = 2 * ivec2(int(i) % HALF, int(i) / HALF), q = origin + t;
        /* texels q .. q + 1; the gather's order: (0,1), (1,1), (1,0), (0,0) */
        vec4 a = textureGather(raw_light, vec2(q + 1) / float(pc.size), 3);
        uint lo = (a.w > 0.0 && in_map(q) ? 1u : 0u) | (a.z > 0.0 && in_map(q + ivec2(1, 0)) ? 2u : 0u);
        uint hi = (a.x > 0.0 && in_map(q + ivec2(0, 1)) ? 1u : 0u) | (a.y > 0.0 && in_map(q + 1) ? 2u : 0u);
        if (lo != 0u) atomicOr(s_rows[t.y], lo << uint(t.x));
        if (hi != 0u) atomicOr(s_rows[t.y + 1], hi << uint(t.x));
    }
    barrier();
    if (!inside) return;
    if (c.a > 0.0) {
        store(p, c, s, s.zw);
        return;
    }

    ivec2 lp = ivec2(gl_LocalInvocationID.xy) + GUTTER; /* this texel in the tile */
    int r = GUTTER + 1;
    for (int dy = -GUTTER; dy <= GUTTER; ++dy) r = min(r, max(abs(dy), row_distance(s_rows[lp.y + dy], lp.x)));
    vec4 acc = vec4(0.0), sacc = vec4(0.0);
    vec2 uacc = vec2(0.0); /* LM_UV: the texel's UV0, extrapolated into the gutter */
    uint chart = chart_id(chart_texel(p, pc.size));
    for (int pass = SEAMS != 0u && chart != 0u ? 0 : 1; pass < 2 && r <= GUTTER && acc.a == 0.0; ++pass) {
        for (int dy = -r; dy <= r; ++dy) {
            uint row = s_rows[lp.y + dy];
            int step = abs(dy) == r ? 1 : 2 * r; /* the ring: whole rows at its ends */
            for (int dx = -r; dx <= r; dx += step) {
                if ((row & (1u << uint(lp.x + dx))) == 0u) continue;
                ivec2 q = p + ivec2(dx, dy);
                if (pass == 0 && chart_id(chart_texel(q, pc.size)) != chart) continue;
                acc += vec4(texelFetch(raw_light, q, 0).rgb, 1.0);
                if (STRETCH != 0u) {
                    vec4 t4 = texelFetch(raw_stretch, q, 0);
                    sacc += vec4(t4.xy, 0.0, 1.0);
                    uacc += t4.zw;
                }
            }
        }
    }
    c = acc.a > 0.0 ? vec4(acc.rgb / acc.a, 1.0) : vec4(0.0);
    if (STRETCH != 0u) s = sacc.a > 0.0 ? vec4(sacc.xy / sacc.a, 0.0, 1.0) : vec4(0.0);
    store(p, c, s, sacc.a > 0.0 ? uacc / sacc.a : vec2(0.0));
}
