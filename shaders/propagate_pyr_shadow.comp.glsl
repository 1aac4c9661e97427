#version 460
#extension GL_GOOGLE_include_directive : require
/* Propagation "pyramid", pass 1 of 3 (docs/technique.md 4): level 0 of the pyramid is light map
 * k-1 after the shadowing (1 - opacity k-1), premultiplied light and coverage in rgba32f, as the
 * Gaussian's temporary holds them. One level for every channel: the levels blur all channels
 * alike, so one coverage serves them all. */
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_LM_PREV) uniform sampler2D lm_prev;
layout(set = 0, binding = NACRE_B_PROP_TMP_OUT, rgba32f) uniform writeonly image2DArray level0;
layout(push_constant) uniform Push { PassPush pc; };
#include "propagate.glsl"

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.size || p.y >= pc.size) return;
    int j = pc.layer - 1;
    vec2 uv = (vec2(p) + 0.5) / float(pc.size);
    vec4 L = texelFetch(lm_prev, p, 0);
    float k = 1.0;
    if (SHADOWING != 0u) {
        float lod_base, lod_op;
        opacity_lods(j, pc.size, lod_base, lod_op);
        k = 1.0 - opacity_at(j, uv, lod_base, lod_op);
    }
    imageStore(level0, ivec3(p, 0), vec4(L.rgb * k, L.a));
}
