#version 460
#extension GL_GOOGLE_include_directive : require
/* Compute path, second half: the N-layer composite per G-buffer texel. GPUs whose graphics
 * stages reach only part of the texture units (NVIDIA data-centre parts) run it here. */
#include "layers.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_GBUF0) uniform sampler2D gbuf0;
layout(set = 0, binding = NACRE_B_GBUF1) uniform sampler2D gbuf1;
layout(set = 0, binding = NACRE_B_GBUF2) uniform sampler2D gbuf2;
layout(set = 0, binding = NACRE_B_GBUF3) uniform sampler2D gbuf3;
layout(set = 0, binding = NACRE_B_GBUF4) uniform sampler2D gbuf4;
layout(set = 0, binding = NACRE_B_GBUF5) uniform sampler2D gbuf5;
layout(set = 0, binding = NACRE_B_OUTPUT, rgba16f) uniform writeonly image2D out_image;
void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(out_image);
    if (p.x >= size.x || p.y >= size.y) return;
    vec4 a = texelFetch(gbuf0, p, 0);
    if (a.w <= 0.0) return; /* not this object's pixel: another object's, or the cleared background */
    vec4 b = texelFetch(gbuf1, p, 0);
    vec4 c = texelFetch(gbuf2, p, 0);
    Surface s;
    s.uv = a.xy;
    s.density = vec2(abs(a.z), a.w);
    s.P = b.xyz;
    s.footprint = b.w;
    s.N = oct_decode(c.xy);
    s.T = oct_decode(c.zw);
    s.B = cross(s.N, s.T) * (a.z < 0.0 ? -1.0 : 1.0);
    s.lm_uv = s.uv;
    s.lm_from_uv = mat2(1.0);
    s.color = vec3(1.0);
    if ((SURFACE & uint(NACRE_SURFACE_VERTEX_COLOR)) != 0u) s.color = texelFetch(gbuf5, p, 0).rgb;
    if (LM_UV != 0u) {
        vec4 f = texelFetch(gbuf4, p, 0);
        s.lm_uv = texelFetch(gbuf3, p, 0).xy;
        s.lm_from_uv = mat2(f.xy, f.zw);
    }
    imageStore(out_image, p, shade(s));
}
