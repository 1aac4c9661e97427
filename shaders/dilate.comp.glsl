#version 460
#extension GL_GOOGLE_include_directive : require
/* Gutter dilation: texels the rasterizer did not cover take the mean of the nearest covered ring
 * (up to NACRE_GUTTER texels away), so blurs never pull empty texels across UV seams. Texels
 * farther than that keep coverage 0 and are left out of every blur's weights. */
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_RAW_LIGHT) uniform sampler2D raw_light;
layout(set = 0, binding = NACRE_B_RAW_STRETCH) uniform sampler2D raw_stretch;
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(set = 0, binding = NACRE_B_STRETCH_OUT, LM_FORMAT) uniform writeonly image2D stretch_out;
layout(push_constant) uniform Push { PassPush pc; };
const int GUTTER = 8;
void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.size || p.y >= pc.size) return;
    vec4 c = texelFetch(raw_light, p, 0);
    vec4 s = vec4(0.0);
    if (STRETCH != 0u) s = texelFetch(raw_stretch, p, 0);
    vec2 uv0 = s.zw, uacc = vec2(0.0); /* LM_UV: the texel's UV0, extrapolated into the gutter */
    if (c.a <= 0.0) {
        vec4 acc = vec4(0.0), sacc = vec4(0.0);
        for (int r = 1; r <= GUTTER && acc.a <= 0.0; ++r) {
            for (int dy = -r; dy <= r; ++dy) {
                for (int dx = -r; dx <= r; ++dx) {
                    if (max(abs(dx), abs(dy)) != r) continue;
                    ivec2 q = p + ivec2(dx, dy);
                    if (q.x < 0 || q.y < 0 || q.x >= pc.size || q.y >= pc.size) continue;
                    vec4 t = texelFetch(raw_light, q, 0);
                    if (t.a > 0.0) {
                        acc += vec4(t.rgb, 1.0);
                        if (STRETCH != 0u) {
                            vec4 t4 = texelFetch(raw_stretch, q, 0);
                            sacc += vec4(t4.xy, 0.0, 1.0);
                            uacc += t4.zw;
                        }
                    }
                }
            }
        }
        c = acc.a > 0.0 ? vec4(acc.rgb / acc.a, 1.0) : vec4(0.0);
        if (STRETCH != 0u) s = sacc.a > 0.0 ? vec4(sacc.xy / sacc.a, 0.0, 1.0) : vec4(0.0);
        uv0 = sacc.a > 0.0 ? uacc / sacc.a : vec2(0.0);
    }
    imageStore(lm_out, ivec3(p, 0), vec4(c.rgb, c.a > 0.0 ? 1.0 : 0.0));
    if (STRETCH != 0u) imageStore(stretch_out, p, vec4(s.xy, LM_UV != 0u ? uv0 : vec2(0.0)));
}
