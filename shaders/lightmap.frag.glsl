#version 460
#extension GL_GOOGLE_include_directive : require
/* Outer layer's irradiance: ambient (+ environment) + lights with the outer normal map, per light-map texel.
 * Alpha 1 marks coverage so dilation and blurs know which texels hold surface. The stretch map
 * holds metres per light-map UV, and (LM_UV) the texel's UV0, where propagation reads the layer
 * maps. */
#include "common.glsl"
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 3) in vec4 v_tangent;
layout(location = 4) in vec2 v_density;
layout(location = 6) in vec2 v_lm_density;
layout(location = 0) out vec4 out_light;
layout(location = 1) out vec4 out_stretch;
void main()
{
    vec3 N = safe_normalize(v_normal, vec3(0.0, 0.0, 1.0));
    vec3 T = safe_normalize(v_tangent.xyz - N * dot(N, v_tangent.xyz), abs(N.x) < 0.9 ? cross(N, vec3(1, 0, 0)) : cross(N, vec3(0, 1, 0)));
    vec3 B = cross(N, T) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 n = vec3(0.0, 0.0, 1.0);
    if (has_normal_map(0)) {
        vec3 t = texture(normal_maps, vec3(v_uv, float(layers[0].normal_map))).xyz * 2.0 - 1.0;
        t.xy *= layers[0].normal_strength;
        n = safe_normalize(t, vec3(0.0, 0.0, 1.0));
    }
    vec3 Nw = safe_normalize(T * n.x + B * n.y + N * n.z, N);
    shadow_begin(v_pos, N);
    out_light = vec4(ambient_at(Nw) + direct_light(Nw, v_pos), 1.0);
    if (STRETCH != 0u) out_stretch = vec4(v_lm_density, LM_UV != 0u ? v_uv : vec2(0.0, 1.0));
}
