#version 460
#extension GL_GOOGLE_include_directive : require
/* Propagation "pyramid", pass 1 of 3 (docs/technique.md 4): level 0 of the pyramid is light map
 * k-1 after the shadowing (1 - opacity k-1), premultiplied light and coverage in rgba32f, as the
 * Gaussian's temporary holds them. One level for every channel: the levels blur all channels
 * alike, so one coverage serves them all. */
#include "common.glsl"
layout(set = 0, binding = NACRE_B_PROP_TMP_OUT, rgba32f) uniform writeonly image2DArray level0;
#include "propagate.glsl"

void main()
{
    ivec2 p;
    int j;
    vec2 uv;
    if (!propagate_texel(p, j, uv)) return;
    vec4 L = texelFetch(lm_prev, p, 0);
    float k = 1.0;
    if (SHADOWING != 0u) {
        float lod_base, lod_op;
        opacity_lods(j, pc.size, lod_base, lod_op);
        k = 1.0 - opacity_at(j, uv, lod_base, lod_op);
    }
    imageStore(level0, ivec3(p, 0), vec4(L.rgb * k, L.a));
}
