/* Declarations every nacre shader shares: specialization constants, bindings, small helpers. */
#ifndef NACRE_COMMON_GLSL
#define NACRE_COMMON_GLSL
#extension GL_EXT_control_flow_attributes : require
#include "shared.h"

layout(constant_id = NACRE_SC_LAYERS) const int LAYERS = 1;
layout(constant_id = NACRE_SC_TAPS) const int TAPS = 12;
layout(constant_id = NACRE_SC_LIGHTING) const int LIGHTING = 0;
layout(constant_id = NACRE_SC_BASE_LO) const uint BASE_LO = 0u;
layout(constant_id = NACRE_SC_BASE_HI) const uint BASE_HI = 0u;
layout(constant_id = NACRE_SC_OPMAP_LO) const uint OPMAP_LO = 0u;
layout(constant_id = NACRE_SC_OPMAP_HI) const uint OPMAP_HI = 0u;
layout(constant_id = NACRE_SC_NORMAL_LO) const uint NORMAL_LO = 0u;
layout(constant_id = NACRE_SC_NORMAL_HI) const uint NORMAL_HI = 0u;
layout(constant_id = NACRE_SC_SPECULAR) const uint SPECULAR = 0u;
layout(constant_id = NACRE_SC_STRETCH) const uint STRETCH = 0u;
layout(constant_id = NACRE_SC_SHADOWING) const uint SHADOWING = 1u;
layout(constant_id = NACRE_SC_BLUR_BASE) const uint BLUR_BASE = 1u;
/* A constant, not the frame's count: a loop to a runtime count with a break costs lavapipe
 * mask upkeep in every tap (docs/performance.md); a change of count switches pipelines. */
layout(constant_id = NACRE_SC_LIGHTS) const int LIGHTS = 1;
layout(constant_id = NACRE_SC_LM_UV) const uint LM_UV = 0u;
/* A light map of one chart compiles no seam code: lavapipe runs both sides of a branch. */
layout(constant_id = NACRE_SC_SEAMS) const uint SEAMS = 0u;
/* Blurs with a radius per channel take one disc per channel, unrolled; a material whose radii
 * are one for all three compiles the single disc it always had. */
layout(constant_id = NACRE_SC_LIGHT_CHANNELS) const uint LIGHT_CHANNELS = 0u;
layout(constant_id = NACRE_SC_BASE_CHANNELS) const uint BASE_CHANNELS = 0u;
layout(constant_id = NACRE_SC_INTERREFLECTION) const uint INTERREFLECTION = 0u;
/* A refractive outer interface (material "ior", "fresnel"); OPTICS 0 compiles the talk's model. */
layout(constant_id = NACRE_SC_OPTICS) const uint OPTICS = 0u;
layout(constant_id = NACRE_SC_IOR) const float IOR = 1.0;
/* Blurred base and opacity maps from their Gaussian pyramids (material "base_blur"). */
layout(constant_id = NACRE_SC_BASE_PYRAMID) const uint BASE_PYRAMID = 0u;
/* Absorbing gaps (material "sigma_a"): 0 compiles the composite without their exps. */
layout(constant_id = NACRE_SC_ABSORPTION) const uint ABSORPTION = 0u;
/* What the outer surface adds (NACRE_SURFACE_* bits, material "emission"): 0 compiles none. */
layout(constant_id = NACRE_SC_SURFACE) const uint SURFACE = 0u;
const int LIGHT_DISCS = LIGHT_CHANNELS != 0u ? 3 : 1;
const int BASE_DISCS = BASE_CHANNELS != 0u ? 3 : 1;

/* Light-map storage format: half floats unless built as the f32 variant. */
#ifdef NACRE_LM_F32
#define LM_FORMAT rgba32f
#else
#define LM_FORMAT rgba16f
#endif

/* Disc samples besides the centre; taps = 1 means the centre alone (no blur). */
const int DISC = TAPS == 1 ? 0 : TAPS;

const int LIGHTING_LIGHTMAP = 0;
const int LIGHTING_NORMAL_TAPS = 1;
const int LIGHTING_BLURRED_NORMAL = 2;

layout(set = 0, binding = NACRE_B_FRAME, std140) uniform FrameUBO { FrameBlock frame; };
layout(set = 0, binding = NACRE_B_LAYERS, std430) readonly buffer LayerSSBO { GpuLayer layers[]; };
layout(set = 0, binding = NACRE_B_BASE) uniform sampler2DArray base_maps;
layout(set = 0, binding = NACRE_B_OPACITY) uniform sampler2DArray opacity_maps;
layout(set = 0, binding = NACRE_B_NORMAL) uniform sampler2DArray normal_maps;
layout(set = 0, binding = NACRE_B_LIGHTMAPS) uniform sampler2DArray light_maps;
layout(set = 0, binding = NACRE_B_STRETCH) uniform sampler2D stretch_map;

#include "poisson.glsl"

bool bit_of(uint lo, uint hi, int k)
{
    return k < 32 ? ((lo >> uint(k)) & 1u) != 0u : ((hi >> uint(k - 32)) & 1u) != 0u;
}
bool has_base_map(int k) { return bit_of(BASE_LO, BASE_HI, k); }
bool has_opacity_map(int k) { return bit_of(OPMAP_LO, OPMAP_HI, k); }
bool has_normal_map(int k) { return bit_of(NORMAL_LO, NORMAL_HI, k); }

/* Saturate that maps NaN to 0 (comparisons with NaN are false). */
float sat(float x) { return x > 0.0 ? min(x, 1.0) : 0.0; }

vec3 safe_normalize(vec3 v, vec3 fallback)
{
    float l2 = dot(v, v);
    return (l2 > 1e-20 && l2 < 1e30) ? v * inversesqrt(l2) : fallback;
}

/* Metres per UV -> never zero or NaN, so depth / density stays finite. */
vec2 safe_density(vec2 d) { return vec2(d.x > 1e-9 ? d.x : 1e-9, d.y > 1e-9 ? d.y : 1e-9); }

/* 1/d^2 with d floored at 1 cm, so a point light on the surface stays finite in half floats. */
float point_falloff(vec3 d) { return 1.0 / max(dot(d, d), float(NACRE_POINT_MIN_D2)); }

#include "shadow.glsl"

/* Sum over lights of radiance x max(N.L, 0), world space, clamped below the half-float range. */
vec3 direct_light(vec3 Nw, vec3 P)
{
    vec3 sum = vec3(0.0);
    [[unroll]] for (int i = 0; i < LIGHTS; ++i) {
        GpuLight l = lit_light(i);
        vec3 L = l.pos_dir;
        float falloff = 1.0;
        if (l.is_point != 0u) {
            vec3 d = l.pos_dir - P;
            L = safe_normalize(d, Nw);
            falloff = point_falloff(d);
        }
        sum += l.color * (falloff * max(dot(Nw, L), 0.0));
    }
    return min(sum, vec3(float(NACRE_LIGHT_MAX)));
}

/* The light that does not come from the lights: the material's ambient plus the environment's
 * irradiance at Nw (9 SH terms, nacre_env_irradiance's polynomial; zero without one). */
vec3 ambient_at(vec3 Nw)
{
    float x = Nw.x, y = Nw.y, z = Nw.z;
    vec3 e = frame.env_sh[0].c + frame.env_sh[1].c * y + frame.env_sh[2].c * z + frame.env_sh[3].c * x +
             frame.env_sh[4].c * (x * y) + frame.env_sh[5].c * (y * z) + frame.env_sh[6].c * (3.0 * z * z - 1.0) +
             frame.env_sh[7].c * (x * z) + frame.env_sh[8].c * (x * x - y * y);
    return frame.ambient + min(max(e, vec3(0.0)), vec3(float(NACRE_LIGHT_MAX)));
}

/* Octahedral encoding of unit vectors for the G-buffer. */
vec2 oct_encode(vec3 n)
{
    n /= (abs(n.x) + abs(n.y) + abs(n.z));
    vec2 p = n.xy;
    if (n.z < 0.0) p = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return p;
}
vec3 oct_decode(vec2 p)
{
    vec3 n = vec3(p, 1.0 - abs(p.x) - abs(p.y));
    if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return safe_normalize(n, vec3(0.0, 0.0, 1.0));
}

#endif
