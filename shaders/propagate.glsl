/* What the light propagations share (propagate.comp.glsl, the Poisson disc,
 * propagate_gauss.comp.glsl, the separable Gaussian, and the pyramid's propagate_pyr_shadow and
 * propagate_pyr_read): the workgroup, light map k-1 and the push constants; the texel written;
 * where a light-map point reads the layer maps, the opacity of the layer above there; the tint
 * step and the unbiased rounding of the final store. Needs common.glsl first. */
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = NACRE_B_LM_PREV) uniform sampler2D lm_prev;
layout(push_constant) uniform Push { PassPush pc; };

/* The texel p this invocation writes in light map pc.layer = k, its UV, and j = k-1, the layer
 * above; false past the map's edge. */
bool propagate_texel(out ivec2 p, out int j, out vec2 uv)
{
    p = ivec2(gl_GlobalInvocationID.xy);
    j = pc.layer - 1;
    uv = (vec2(p) + 0.5) / float(pc.size);
    return p.x < pc.size && p.y < pc.size;
}
/* Where the layer maps are read for light-map point lm: UV0 there (the stretch map's ba) when
 * the light maps have a UV set of their own. */
vec2 layer_uv(vec2 lm) { return LM_UV != 0u ? texture(stretch_map, lm).zw : lm; }

/* The layer maps are read at light-map resolution: the mips that match a light-map texel. */
void opacity_lods(int j, int size, out float lod_base, out float lod_op)
{
    lod_base = has_base_map(j) ? max(0.0, log2(float(textureSize(base_maps, 0).x) / float(size))) : 0.0;
    lod_op = max(0.0, log2(float(textureSize(opacity_maps, 0).x) / float(size)));
}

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

/* The tint step: light map k at p is E (light per unit coverage after the blur) times layer
 * k-1's tint, rounded for the store; nothing where p is not covered. */
vec4 tinted(vec3 E, int j, ivec2 p, bool covered)
{
    return covered ? vec4(round_to_half(E * layers[j].tint, p, pc.layer), 1.0) : vec4(0.0);
}
