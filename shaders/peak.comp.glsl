#version 460
#extension GL_GOOGLE_include_directive : require
/* Fetch-rate probe, compute stage: one invocation per output texel. */
#include "peak.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D peak_out;
void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(peak_out);
    if (p.x >= size.x || p.y >= size.y) return;
    imageStore(peak_out, p, peak_fetch(vec2(p) + 0.5));
}
