/* glTF's metallic-roughness outer surface (material "specular" "model": "ggx", "occlusion",
 * "emission"; docs/technique.md, section 5.3): engine/ref/ref_shade.c evaluates the same in
 * double. */
#ifndef NACRE_PBR_GLSL
#define NACRE_PBR_GLSL
#include "common.glsl"

/* pi D V F for one light, per channel: the GGX (Trowbridge-Reitz) distribution, the
 * height-correlated Smith visibility and Schlick's Fresnel from F0, as glTF's spec writes
 * them. Times pi because nacre's diffuse is base x irradiance (no 1 / pi): the highlight keeps
 * its glTF ratio to the diffuse. */
vec3 ggx_term(float nl, float nv, float nh, float vh, float alpha, vec3 F0)
{
    float a2 = alpha * alpha;
    float d = nh * nh * (a2 - 1.0) + 1.0;
    float D = a2 / (3.14159265358979 * d * d);
    float vis = 0.5 / max(nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2), 1e-7);
    float w = 1.0 - clamp(vh, 0.0, 1.0);
    float w5 = w * w * w * w * w;
    vec3 F = F0 + (1.0 - F0) * w5;
    return 3.14159265358979 * D * vis * F;
}

/* The highlight of every light on the outer normal N0w, seen along Vw, with layer 0's base
 * colour for the metal's F0. */
vec3 ggx_highlight(vec3 P, vec3 Nfallback, vec3 N0w, vec3 Vw, vec3 base0, float roughness, float metallic)
{
    float alpha = max(roughness * roughness, float(NACRE_GGX_ALPHA_MIN));
    vec3 F0 = mix(vec3(0.04), base0, metallic);
    float nv = max(dot(N0w, Vw), 0.0);
    vec3 sum = vec3(0.0);
    [[unroll]] for (int i = 0; i < LIGHTS; ++i) {
        GpuLight l = lit_light(i);
        vec3 L = l.is_point != 0u ? safe_normalize(l.pos_dir - P, Nfallback) : l.pos_dir;
        float falloff = l.is_point != 0u ? point_falloff(l.pos_dir - P) : 1.0;
        vec3 H = safe_normalize(L + Vw, Nfallback);
        float nl = max(dot(N0w, L), 0.0);
        /* N.L weighs it (irradiance), so it fades out at the terminator as Blinn-Phong does. */
        if (nl > 0.0 && nv > 0.0)
            sum += l.color * (falloff * nl) * ggx_term(nl, nv, max(dot(N0w, H), 0.0), dot(Vw, H), alpha, F0);
    }
    return sum;
}

/* A surface map at uv, read as layer maps are at the pixel's footprint. */
vec4 surface_map(sampler2DArray maps, int index, vec2 uv, float footprint)
{
    return textureLod(maps, vec3(uv, float(index)), lod_for(footprint, float(textureSize(maps, 0).x)));
}

/* The ambient occlusion at uv (1 without the map): 1 + strength (R - 1), as glTF's. */
float surface_occlusion(vec2 uv, float footprint)
{
    if ((SURFACE & uint(NACRE_SURFACE_OCCLUSION_MAP)) == 0u) return 1.0;
    return 1.0 + frame.occlusion_strength * (surface_map(opacity_maps, frame.occlusion_map, uv, footprint).r - 1.0);
}
#endif
