#version 460
#extension GL_GOOGLE_include_directive : require
/* Light map k = Poisson blur of (light map k-1 x (1 - opacity k-1)) x tint k-1, the opacity
 * applied at every tap (the talk's inter-layer shadowing). The radius is the depth between the
 * two layers (times blur scales) converted to UV by the local UV density. Uncovered texels
 * (coverage 0) carry no weight, so seams and gutters do not darken the blur. */
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_LM_PREV) uniform sampler2D lm_prev;
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(push_constant) uniform Push { PassPush pc; };

float opacity_at(int j, vec2 uv, float lod_base, float lod_op)
{
    if (!has_opacity_map(j)) return sat(layers[j].opacity.x);
    float a;
    if (layers[j].opacity.z > 0.5)
        a = textureLod(base_maps, vec3(uv, layers[j].base.w), lod_base).a;
    else
        a = textureLod(opacity_maps, vec3(uv, layers[j].opacity.y), lod_op).r;
    return sat(a * layers[j].opacity.x);
}

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.size || p.y >= pc.size) return;
    int j = pc.layer - 1;
    vec2 uv = (vec2(p) + 0.5) / float(pc.size);
    /* Texture fetches at light-map resolution: pick the mip that matches a light-map texel. */
    float lod_base = has_base_map(j) ? max(0.0, log2(float(textureSize(base_maps, 0).x) / float(pc.size))) : 0.0;
    float lod_op = max(0.0, log2(float(textureSize(opacity_maps, 0).x) / float(pc.size)));
    vec2 density = safe_density(STRETCH != 0u ? texture(stretch_map, uv).xy : frame.density.xy);
    vec2 r_uv = vec2(pc.radius_m) / density;

    vec4 centre = texture(lm_prev, uv);
    float keep = SHADOWING != 0u ? 1.0 - opacity_at(j, uv, lod_base, lod_op) : 1.0;
    vec4 acc = vec4(centre.rgb * keep, centre.a); /* rgb is premultiplied by coverage */
    if (pc.flags == 0) {
        [[unroll]] for (int i = 0; i < DISC; ++i) {
            vec2 t = uv + poisson_tap(i) * r_uv;
            vec4 L = texture(lm_prev, t);
            float k = SHADOWING != 0u ? 1.0 - opacity_at(j, t, lod_base, lod_op) : 1.0;
            acc += vec4(L.rgb * k, L.a);
        }
    }
    vec3 E = acc.a > 0.0 ? acc.rgb / acc.a : vec3(0.0);
    bool covered = centre.a > 0.0;
    imageStore(lm_out, ivec3(p, pc.layer), covered ? vec4(E * layers[j].tint.rgb, 1.0) : vec4(0.0));
}
