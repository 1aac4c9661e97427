#version 460
#extension GL_GOOGLE_include_directive : require
/* Propagation "pyramid", pass 2 (once per level L >= 1): level L = level L-1 filtered by the
 * 6-tap binomial [1 5 10 10 5 1] / 32 per axis, a discrete Gaussian of variance 5/4 texels of
 * level L-1, and decimated by 2 (not a box: a box's mip has no Gaussian variance to match).
 * Level L's texel centre lies between two of level L-1's, so the six taps are three bilinear
 * reads per axis at 0 and +-5/3 texels (the pairs 1:5 and 10:10), nine per texel; the map's
 * edge repeats (clamp), as every propagation's reads do. pc.layer is L, pc.size its size. The
 * constants' C side: engine/params/pyramid.c. */
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_PROP_TMP) uniform sampler2DArray below; /* level L-1 alone */
layout(set = 0, binding = NACRE_B_PROP_TMP_OUT, rgba32f) uniform writeonly image2DArray level;
layout(push_constant) uniform Push { PassPush pc; };

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.size || p.y >= pc.size) return;
    vec2 uv = (vec2(p) + 0.5) / float(pc.size);
    float o = (5.0 / 3.0) * 0.5 / float(pc.size); /* 5/3 texels of level L-1, in UV */
    const vec3 w = vec3(0.1875, 0.625, 0.1875);  /* 6/32, 20/32, 6/32 */
    vec4 acc = vec4(0.0);
    [[unroll]] for (int y = 0; y < 3; ++y) {
        vec4 row = vec4(0.0);
        [[unroll]] for (int x = 0; x < 3; ++x) row += w[x] * texture(below, vec3(uv + vec2(float(x - 1), float(y - 1)) * o, 0.0));
        acc += w[y] * row;
    }
    imageStore(level, ivec3(p, 0), acc);
}
