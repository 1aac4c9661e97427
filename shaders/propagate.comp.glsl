#version 460
#extension GL_GOOGLE_include_directive : require
/* Light map k = Poisson blur of (light map k-1 x (1 - opacity k-1)) x tint k-1, the opacity
 * applied at every tap (the talk's inter-layer shadowing). The radius is the depth between the
 * two layers (times blur scales, per channel) converted to UV by the local UV density. Uncovered texels
 * (coverage 0) carry no weight, so seams and gutters do not darken the blur. */
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_LM_PREV) uniform sampler2D lm_prev;
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(push_constant) uniform Push { PassPush pc; };

/* Where the layer maps are read for light-map point lm: UV0 there (the stretch map's ba) when
 * the light maps have a UV set of their own. */
vec2 layer_uv(vec2 lm) { return LM_UV != 0u ? texture(stretch_map, lm).zw : lm; }

float opacity_at(int j, vec2 lm, float lod_base, float lod_op)
{
    vec2 uv = layer_uv(lm);
    if (!has_opacity_map(j)) return sat(layers[j].opacity);
    float a;
    if (layers[j].opacity_from_base != 0u)
        a = textureLod(base_maps, vec3(uv, float(layers[j].base_map)), lod_base).a;
    else
        a = textureLod(opacity_maps, vec3(uv, float(layers[j].opacity_map)), lod_op).r;
    return sat(a * layers[j].opacity);
}

#ifndef NACRE_LM_F32
/* Rounds to a half-float in fp32 so the store into the rgba16f light map is exact whatever
 * rounding the device's conversion uses (Vulkan lets it round toward zero, as lavapipe does,
 * which biased every step by -ulp/2, a bias that grows with the layer count: docs/stability.md
 * 1.1 has the figures). The rounding is
 * stochastic: the 13 dropped mantissa bits are compared with a per-texel, per-layer hash, so a
 * value rounds up with probability equal to its fraction and the result is unbiased. Plain
 * round-to-nearest would lose every blur increment below half an ulp, stalling slowly changing
 * texels while the float reference moves on. Values outside the half normal range (below
 * 6.1e-5: error below 3e-8) keep the device's conversion. */
uint hash(uvec3 v)
{
    uint h = v.x * 0x8da6b343u ^ v.y * 0xd8163841u ^ v.z * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    return h;
}
vec3 round_to_half(vec3 v, ivec2 p, int layer)
{
    uvec3 u = floatBitsToUint(v);
    uint h = hash(uvec3(p, layer));
    uvec3 dither = uvec3(h, h >> 13, h >> 19 ^ h << 7) & 0x1fffu;
    uvec3 r = (u + dither) & ~0x1fffu;
    bvec3 normal = bvec3(uvec3(greaterThanEqual(abs(v), vec3(6.103515625e-5))) & uvec3(lessThan(abs(v), vec3(65504.0))));
    return mix(v, uintBitsToFloat(r), normal);
}
#else
vec3 round_to_half(vec3 v, ivec2 p, int layer) { return v; }
#endif

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= pc.size || p.y >= pc.size) return;
    int j = pc.layer - 1;
    vec2 uv = (vec2(p) + 0.5) / float(pc.size);
    /* Texture fetches at light-map resolution: pick the mip that matches a light-map texel. */
    float lod_base = has_base_map(j) ? max(0.0, log2(float(textureSize(base_maps, 0).x) / float(pc.size))) : 0.0;
    float lod_op = max(0.0, log2(float(textureSize(opacity_maps, 0).x) / float(pc.size)));
    vec2 density = safe_density(STRETCH != 0u ? texture(stretch_map, uv).xy : frame.density_mean);

    vec4 centre = texture(lm_prev, uv);
    float keep = SHADOWING != 0u ? 1.0 - opacity_at(j, uv, lod_base, lod_op) : 1.0;
    vec3 E = centre.a > 0.0 ? centre.rgb * keep / centre.a : vec3(0.0);
    if (pc.flags == 0) {
        /* One disc for all three channels, or one per channel (LIGHT_CHANNELS), each giving
         * its own channel. */
        [[unroll]] for (int c = 0; c < LIGHT_DISCS; ++c) {
            vec2 r_uv = vec2(pc.radius_m[c]) / density;
            vec4 acc = vec4(centre.rgb * keep, centre.a); /* rgb is premultiplied by coverage */
            [[unroll]] for (int i = 0; i < DISC; ++i) {
                vec2 t = uv + poisson_tap(i) * r_uv;
                vec4 L = texture(lm_prev, t);
                float k = SHADOWING != 0u ? 1.0 - opacity_at(j, t, lod_base, lod_op) : 1.0;
                acc += vec4(L.rgb * k, L.a);
            }
            vec3 e = acc.a > 0.0 ? acc.rgb / acc.a : vec3(0.0);
            if (LIGHT_DISCS == 1) E = e;
            else E[c] = e[c];
        }
    }
    bool covered = centre.a > 0.0;
    imageStore(lm_out, ivec3(p, pc.layer), covered ? vec4(round_to_half(E * layers[j].tint, p, pc.layer), 1.0) : vec4(0.0));
}
