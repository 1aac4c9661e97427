/* The N-layer composite, written once for the fragment and the compute entry points.
 * docs/technique.md gives the same model as equations; keep the two in step. */
#ifndef NACRE_LAYERS_GLSL
#define NACRE_LAYERS_GLSL
#include "common.glsl"
#include "map_pyramid.glsl"
#include "seams.glsl"

struct Surface {
    vec2 uv;
    vec3 P;          /* world position, metres */
    vec3 N, T, B;    /* world tangent frame, orthonormal */
    vec2 density;    /* metres per UV unit along u and v */
    float footprint; /* pixel footprint in UV units (for mip selection) */
    vec2 lm_uv;      /* light-map UV at uv (LM_UV) */
    mat2 lm_from_uv; /* light-map offset per UV0 offset (LM_UV) */
    vec3 color;      /* vertex colour, x layer 0's base (NACRE_SURFACE_VERTEX_COLOR); else 1 */
};

/* Light-map point of the layer point uv, whose parallax offset from s.uv is carried through the
 * surface's UV0-to-light-map map; the light maps share UV0 unless LM_UV. */
vec2 lightmap_uv(Surface s, vec2 uv) { return LM_UV != 0u ? s.lm_uv + s.lm_from_uv * (uv - s.uv) : uv; }

/* Mip level for a footprint of `uv_extent` UV units on a texture `size` texels wide: the finest
 * whole level whose texels span at least half of it. Whole levels make each sample one bilinear
 * fetch, where a fractional level reads and blends two (docs/technique.md, section 2). */
float lod_for(float uv_extent, float size) { return floor(log2(max(uv_extent * size, 1e-8))); }

#include "pbr.glsl"
#include "env.glsl"
#include "interface.glsl"

/* Layer k's sampler modes (material wrap_u, wrap_v, filter, minify: glTF's samplers). One
 * repeat/linear sampler serves each map array, whose layers may each want other modes, so the
 * modes are applied to the UV before the read: clamp keeps it within half a texel of the edges
 * (of the level read), mirror folds it into [0, 1] first, nearest moves it to its texel's centre
 * (so the bilinear read is that texel). Compiled only where some layer sets one (SAMPLERS). */
bool samplers_on(int k) { return (SURFACE & uint(NACRE_SURFACE_SAMPLERS)) != 0u && layers[k].sampling != 0u; }

float wrap_axis(float x, uint mode, float half_texel)
{
    if (mode == 0u) return x;
    if (mode == 2u) x = 1.0 - abs(x - 2.0 * floor(0.5 * x) - 1.0); /* mirror: a triangle wave of period 2 */
    return clamp(x, half_texel, 1.0 - half_texel);
}

vec2 sampler_uv(int k, vec2 uv, vec2 size)
{
    if (!samplers_on(k)) return uv;
    uint m = layers[k].sampling;
    vec2 h = 0.5 / size;
    uv = vec2(wrap_axis(uv.x, (m >> NACRE_SAMPLER_WRAP_U_SHIFT) & 3u, h.x), wrap_axis(uv.y, (m >> NACRE_SAMPLER_WRAP_V_SHIFT) & 3u, h.y));
    if ((m & uint(NACRE_SAMPLER_NEAREST)) != 0u) uv = (floor(uv * size) + 0.5) / size;
    return uv;
}

/* The footprint a lookup of layer k's maps filters: none when it reads the full-size level alone. */
float layer_footprint(int k, float footprint)
{
    return samplers_on(k) && (layers[k].sampling & uint(NACRE_SAMPLER_BASE_LEVEL)) != 0u ? 0.0 : footprint;
}

/* The size in texels of `lod` of an array (lod_for's whole levels; below 0 the full size). */
vec2 level_size(ivec3 size0, float lod) { return max(vec2(size0.xy) / exp2(max(lod, 0.0)), vec2(1.0)); }

/* Tangent-space normal of layer k's map at uv (flat when the layer has none). */
vec3 layer_normal(int k, vec2 uv, float lod)
{
    if (!has_normal_map(k)) return vec3(0.0, 0.0, 1.0);
    uv = sampler_uv(k, uv, level_size(textureSize(normal_maps, 0), lod));
    vec3 t = textureLod(normal_maps, vec3(uv, float(layers[k].normal_map)), lod).xyz * 2.0 - 1.0;
    t.xy *= layers[k].normal_strength;
    return safe_normalize(t, vec3(0.0, 0.0, 1.0));
}

vec3 to_world(Surface s, vec3 n) { return safe_normalize(s.T * n.x + s.B * n.y + s.N * n.z, s.N); }

/* Base colour of layer k: the centre and TAPS Poisson taps over a disc of radius r_uv, the
 * growable disc of the talk, or with BASE_PYRAMID the Gaussian of the disc's variance from the
 * map's pyramid. A radius of zero takes the centre only. */
vec4 layer_base_disc(int k, vec2 uv, vec2 r_uv, float footprint)
{
    if (!has_base_map(k)) return vec4(layers[k].base_color, 1.0);
    float size = float(textureSize(base_maps, 0).x);
    float idx = float(layers[k].base_map);
    /* k > 0 as well: layer 0 has travelled 0, but 0 * blur does not fold to 0 for the compiler,
     * so without it the unrolled tap loop of layer 0 runs (lavapipe runs both sides of a branch)
     * for a radius that is always 0. */
    bool blur = BLUR_BASE != 0u && k > 0 && max(r_uv.x, r_uv.y) > 0.0;
    /* From the pyramid: its four reads, blurred or not (lavapipe runs both sides of a branch, so
     * a plain read beside them would only add one; at radius 0 they coincide). Layer 0 is never
     * blurred (k is a constant of the unrolled loop): one plain read. */
    if (BASE_PYRAMID != 0u && k > 0) return pyramid_read(base_maps, idx, uv, blur ? r_uv : vec2(0.0), footprint);
    /* Taps are spread over the disc; sample a mip whose texels match their spacing. */
    float spacing = blur ? 2.0 * max(r_uv.x, r_uv.y) * inversesqrt(float(DISC + 1)) : 0.0;
    float lod = lod_for(max(layer_footprint(k, footprint), spacing), size);
    vec2 lsize = level_size(textureSize(base_maps, 0), lod);
    vec4 acc = textureLod(base_maps, vec3(sampler_uv(k, uv, lsize), idx), lod);
    if (blur) {
        [[unroll]] for (int i = 0; i < DISC; ++i)
            acc += textureLod(base_maps, vec3(sampler_uv(k, uv + poisson_tap(i) * r_uv, lsize), idx), lod);
        acc *= 1.0 / float(DISC + 1);
    }
    return acc;
}

/* The channel with the widest radius (the first of equal ones): opacity is one value per layer,
 * read at that radius. */
int widest(vec3 r) { return r.x >= r.y && r.x >= r.z ? 0 : r.y >= r.z ? 1 : 2; }

/* Base colour of layer k blurred over a radius per channel (metres; UV is r / density): one
 * disc, or with BASE_CHANNELS one per channel, each giving its channel and the widest the
 * alpha. */
vec4 layer_base(int k, vec2 uv, vec3 r_m, vec2 density, float footprint)
{
    /* The outer layer is never blurred (it has travelled 0): one disc. */
    vec4 b = vec4(0.0);
    if (BASE_DISCS == 1 || k == 0) {
        b = layer_base_disc(k, uv, vec2(r_m.x) / density, footprint);
    } else {
        int w = widest(r_m);
        [[unroll]] for (int c = 0; c < 3; ++c) {
            vec4 d = layer_base_disc(k, uv, vec2(r_m[c]) / density, footprint);
            b[c] = d[c];
            if (c == w) b.a = d.a;
        }
    }
    /* "base_factor": glTF's baseColorFactor times its texture; compiled where some layer sets it. */
    if ((SURFACE & uint(NACRE_SURFACE_BASE_FACTOR)) != 0u) b.rgb *= layers[k].base_factor;
    return b;
}

/* Opacity of layer k. Base alpha comes with the blurred base sample; a separate opacity map is
 * read once at the mip that matches the same blur radius (a prefiltered stand-in for the taps),
 * or with BASE_PYRAMID from its pyramid as the base map is. */
float layer_opacity(int k, vec2 uv, vec2 r_uv, float footprint, vec4 base)
{
    if (!has_opacity_map(k)) return sat(layers[k].opacity);
    float a = base.a;
    if (layers[k].opacity_from_base == 0u && BASE_PYRAMID != 0u && k > 0)
        a = pyramid_read(opacity_maps, float(layers[k].opacity_map), uv, r_uv, footprint).r;
    else if (layers[k].opacity_from_base == 0u) {
        float lod = lod_for(max(layer_footprint(k, footprint), 2.0 * max(r_uv.x, r_uv.y)), float(textureSize(opacity_maps, 0).x));
        a = textureLod(opacity_maps, vec3(sampler_uv(k, uv, level_size(textureSize(opacity_maps, 0), lod)), float(layers[k].opacity_map)), lod).r;
    }
    return sat(a * layers[k].opacity);
}

/* Light map k at uv. Parallax can carry uv past the gutter into uncovered texels (coverage 0),
 * or into another chart; the value is normalized by coverage, and where there is none, or the
 * chart is another, the light at the entry point is used instead, so inner layers never turn
 * black at UV-island edges nor take another part's light. */
vec3 layer_lightmap(int k, vec2 uv, vec2 entry_uv)
{
    vec4 L = textureLod(light_maps, vec3(uv, float(k)), 0.0);
    /* parallax carried into another chart reads another part of the surface (seams.glsl) */
    if (L.a > 1e-3 && !chart_crossed(uv, entry_uv)) return L.rgb / L.a;
    return textureLod(light_maps, vec3(entry_uv, float(k)), 0.0).rgb;
}

/* Irradiance reaching layer k >= 1 in the two optimized modes, before shadowing, over a light
 * radius of r_m metres. */
vec3 inner_light_disc(Surface s, vec2 uv, float r_m)
{
    vec2 r_uv = vec2(r_m) / s.density;
    if (LIGHTING == LIGHTING_BLURRED_NORMAL || !has_normal_map(0)) {
        /* Low-frequency normal: the outer normal map at the mip whose texels span the blur. */
        float lod = has_normal_map(0) ? lod_for(max(max(r_uv.x, r_uv.y), layer_footprint(0, s.footprint)), float(textureSize(normal_maps, 0).x)) : 0.0;
        vec3 N = to_world(s, layer_normal(0, uv, lod));
        return ambient_at(N) + direct_light(N, s.P);
    }
    /* normal-taps: N.L averaged over Poisson taps of the outer normal map (the talk's first
     * optimization), centred where the light reaching this layer entered. */
    float lod = lod_for(layer_footprint(0, s.footprint), float(textureSize(normal_maps, 0).x));
    vec3 Nc = to_world(s, layer_normal(0, uv, lod));
    vec3 acc = direct_light(Nc, s.P);
    if (max(r_uv.x, r_uv.y) > 0.0) {
        [[unroll]] for (int i = 0; i < DISC; ++i)
            acc += direct_light(to_world(s, layer_normal(0, uv + poisson_tap(i) * r_uv, lod)), s.P);
        acc *= 1.0 / float(DISC + 1);
    }
    return ambient_at(Nc) + acc; /* the environment at the centre tap: it is smooth already */
}

/* The same per channel: one evaluation, or with LIGHT_CHANNELS one per channel, each giving
 * its channel. */
vec3 inner_light(Surface s, int k, vec2 uv)
{
    vec3 R = layers[k].light_radius;
    if (LIGHT_DISCS == 1) return inner_light_disc(s, uv, R.x);
    vec3 E;
    [[unroll]] for (int c = 0; c < 3; ++c) E[c] = inner_light_disc(s, uv, R[c])[c];
    return E;
}

/* Reflect the view about the normal, then about the surface plane: the talk's transmission
 * vector. With an ior (OPTICS != 0), the view refracted through n into the medium (Snell,
 * eta = 1 / IOR) instead. Returned as (T.xy, cz) with cz = max(|T.z|, NACRE_TRANSMIT_Z_MIN): the
 * continuous clamp that keeps the vector below the surface at grazing views and for normals
 * that would turn it upward, so depth / cz never divides by ~0. */
vec3 transmission(vec3 V, vec3 n)
{
    if (OPTICS != 0u) {
        float eta = 1.0 / IOR, c = dot(n, V);
        /* >= 1 - eta^2 >= 0 for IOR >= 1: never total internal reflection going in. */
        float s = sqrt(max(1.0 - eta * eta * (1.0 - c * c), 0.0));
        vec3 T = (eta * c - s) * n - eta * V;
        return vec3(T.xy, max(-T.z, float(NACRE_TRANSMIT_Z_MIN)));
    }
    vec3 R = reflect(-V, n);
    return vec3(R.xy, max(R.z, float(NACRE_TRANSMIT_Z_MIN)));
}

/* Interreflection (docs/technique.md, section 5.1): the adding equations taken top down. The
 * state is that of the stack above layer k: its reflectance from below P, the diffuse light
 * it sends down D, and the view weight W (view transmittance times the geometric-series factors
 * of the interfaces so far). */
struct Bounce { vec3 W, P, D, Du; };

/* Layer k's term with light bouncing between it and the stack above: reflectance alpha B on
 * both sides, transmittance (1 - alpha), tinted on the way down as nacre's light is. t_view is
 * the composite's t_k (with mu^e_k). Updates the state to that of the stack through layer k.
 * Eu and Du are the same for light of 1 at layer 0 (Eu: what reaches layer k), whose term goes
 * to `unit`: the stack's reflectance, which the interface closes (interface.glsl). */
vec3 bounce_layer(inout Bounce b, float alpha, vec3 B, vec3 E, vec3 Eu, float t_view, vec3 tint, inout vec3 unit)
{
    vec3 r = alpha * B;
    vec3 g = 1.0 / max(1.0 - r * b.P, vec3(float(NACRE_INTERREFL_DEN_MIN))); /* the bounces' series */
    vec3 Ein = E + b.D, Eu_in = Eu + b.Du;
    b.W *= g;
    vec3 c = b.W * (1.0 - t_view) * B * Ein;
    unit += b.W * (1.0 - t_view) * B * Eu_in;
    vec3 u = r * Ein * g; /* light going up between this layer and the stack above */
    float t = 1.0 - alpha;
    vec3 t_down = t * tint;
    b.D = t_down * (b.D + b.P * u);
    b.Du = t_down * (b.Du + b.P * (r * Eu_in * g));
    b.P = r + t * t_down * b.P * g;
    b.W *= t_view;
    return c;
}

/* Unpolarized Fresnel reflectance of a smooth dielectric of index n, light arriving from air at
 * cosine c (the exact formula: docs/technique.md, section 5, says why not Schlick's). 1 at
 * grazing (n > 1), 0 for n = 1; the guard keeps n = 1, c = 0 finite. */
float fresnel_dielectric(float c, float n)
{
    c = clamp(c, 0.0, 1.0);
    float g = sqrt(max(n * n - 1.0 + c * c, 0.0));
    float a = (g - c) / max(g + c, 1e-7);
    float b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
}

/* The share of the pixel's light that crosses the interface going in: each light's direct
 * term times 1 - F(N.l), over the light as the pixel receives it (the ambient and environment pass whole), per
 * channel. One factor for every layer: exact for layer 0 and for light that entered where the
 * outer normal is the pixel's (docs/technique.md, section 5). */
vec3 fresnel_in(Surface s, vec3 N0w)
{
    vec3 all = ambient_at(N0w), kept = all;
    [[unroll]] for (int i = 0; i < LIGHTS; ++i) {
        GpuLight l = lit_light(i);
        vec3 L = l.is_point != 0u ? safe_normalize(l.pos_dir - s.P, N0w) : l.pos_dir;
        float nl = max(dot(N0w, L), 0.0);
        vec3 e = l.color * ((l.is_point != 0u ? point_falloff(l.pos_dir - s.P) : 1.0) * nl);
        all += e;
        kept += e * (1.0 - fresnel_dielectric(nl, IOR));
    }
    return kept / max(all, vec3(1e-30));
}

vec4 shade(Surface s)
{
    s.density = safe_density(s.density);
    shadow_begin(s.P, s.N);
    vec3 Vw = safe_normalize(frame.eye - s.P, s.N);
    vec3 V = vec3(dot(Vw, s.T), dot(Vw, s.B), dot(Vw, s.N));
    vec3 n0 = layer_normal(0, s.uv, lod_for(layer_footprint(0, s.footprint), float(textureSize(normal_maps, 0).x)));
    vec3 N0w = to_world(s, n0);
    /* View-dependent attenuation, the talk's N.V generalized by per-interface exponents. */
    float mu = clamp(dot(n0, V), float(NACRE_MU_MIN), 1.0);
    if (!(mu >= float(NACRE_MU_MIN))) mu = float(NACRE_MU_MIN);
    /* mu^e_k as exp2(e_k log2 mu): one log per pixel, one exp2 per layer (pow is both). */
    float log2_mu = log2(mu);
    vec3 Tv = transmission(V, n0);

    vec2 uv = s.uv;
    float travelled = 0.0;       /* metres along the transmission vector */
    float view_t = 1.0;          /* remaining view transmittance */
    vec3 light_t = vec3(1.0);    /* light shadowing along the view path (optimized modes) */
    vec3 view_a = vec3(1.0);     /* the gaps' absorption (sigma_a) along the view, per channel */
    vec3 light_a = vec3(1.0);    /* ... and along the light, straight down through them */
    vec3 colour = vec3(0.0);
    Bounce bounce = Bounce(vec3(1.0), vec3(0.0), vec3(0.0), vec3(0.0));
    vec3 unit = vec3(0.0);       /* the same composite for light of 1 at layer 0: the stack's reflectance */
    vec3 base0 = vec3(0.0);      /* layer 0's base: the GGX metal's F0 */
    [[unroll]] for (int k = 0; k < LAYERS; ++k) {
        /* The gap above layer k as its top is seen and lit: its glow (below) takes these. */
        vec3 glow_w = INTERREFLECTION != 0u ? bounce.W : view_t * view_a, glow_a = light_a;
        if (k > 0) {
            float step_m = layers[k].depth_m / Tv.z;
            travelled += step_m;
            /* Tangent-space +y is the bitangent, which points along -v (nacre/mesh.h). */
            uv += step_m * vec2(Tv.x, -Tv.y) / s.density;
            /* Beer-Lambert in the gap's medium: the view crosses it along Tv, the light maps'
             * diffuse light straight down (docs/materials.md, sigma_a). With interreflection the
             * stack above is seen through the gap: its down light once, its reflectance twice.
             * Compiled only for materials with an absorbing gap (ABSORPTION): the exps cost
             * about a third of a constant 8-layer composite on lavapipe. */
            if (ABSORPTION != 0u) {
                vec3 gap_v = exp(-layers[k].sigma_a * step_m), gap_l = exp(-layers[k].sigma_a * layers[k].depth_m);
                view_a *= gap_v;
                light_a *= gap_l;
                bounce.W *= gap_v;
                bounce.D *= gap_l;
                bounce.Du *= gap_l;
                bounce.P *= gap_l * gap_l;
            }
        }
        vec3 r_m = layers[k].blur * travelled;
        vec4 base = layer_base(k, uv, r_m, s.density, s.footprint);
        /* glTF's COLOR_0 times the base colour (material "vertex_color"), the outer layer's. */
        if (k == 0 && (SURFACE & uint(NACRE_SURFACE_VERTEX_COLOR)) != 0u) base.rgb *= s.color;
        if (k == 0) base0 = base.rgb;
        float alpha = layer_opacity(k, uv, vec2(max(r_m.x, max(r_m.y, r_m.z))) / s.density, s.footprint, base);
        vec3 E;
        if (k == 0) {
            /* The outer layer is lit per pixel in every mode, as in the talk: its light is not
             * blurred, so the light map (the source the inner layers' light is propagated from)
             * would only hold the same light at the texel rate, and on a real asset's tight
             * bevels and thin parts that resolution, not the light, is what shows. */
            E = ambient_at(N0w) + direct_light(N0w, s.P);
            /* Ambient occlusion (material "occlusion"): of the ambient part alone. */
            if ((SURFACE & uint(NACRE_SURFACE_OCCLUSION_MAP)) != 0u) E -= (1.0 - surface_occlusion(s.uv, s.footprint)) * ambient_at(N0w);
        } else if (LIGHTING == LIGHTING_LIGHTMAP) {
            E = layer_lightmap(k, lightmap_uv(s, uv), lightmap_uv(s, s.uv));
        } else {
            E = light_t * inner_light(s, k, uv);
        }
        vec3 E_top = E * glow_a; /* the layer's light before its gap's absorption */
        E *= light_a;
        float t_k = 1.0 - alpha;
        if (k < LAYERS - 1) t_k *= exp2(log2_mu * layers[k].exponent);
        /* The glow of the medium in the gap above layer k (material key "glow", or derived from
         * sigma_s): of the light entering the gap, seen through what is above the gap, not
         * covered by the layer; adds exactly 0 when the key is 0. */
        colour += glow_w * layers[k].glow * E_top;
        unit += glow_w * layers[k].glow * light_t * glow_a;
        if (INTERREFLECTION != 0u) colour += bounce_layer(bounce, alpha, base.rgb, E, light_t * light_a, t_k, layers[k].tint, unit);
        else {
            colour += view_t * view_a * (1.0 - t_k) * base.rgb * E;
            unit += view_t * view_a * (1.0 - t_k) * base.rgb * light_t * light_a;
        }
        view_t *= t_k;
        light_t *= (SHADOWING != 0u ? 1.0 - alpha : 1.0) * layers[k].tint;
        /* An inner normal map bends the transmission vector for the layers below it. */
        if (k > 0 && has_normal_map(k)) Tv = transmission(V, layer_normal(k, uv, lod_for(layer_footprint(k, s.footprint), float(textureSize(normal_maps, 0).x))));
        /* Checked every fourth layer: on SIMD CPUs each exit test costs mask upkeep in every
         * later layer; what the skipped tests leave is still under the same bound. With
         * interreflection, light bounced back up from below keeps deep layers in view longer
         * than view_t says: the bounce weight decides. */
        float remaining = INTERREFLECTION != 0u ? max(bounce.W.x, max(bounce.W.y, bounce.W.z)) : view_t;
        if ((k & 3) == 3 && remaining < float(NACRE_TRANSMITTANCE_EPS)) break;
    }
    /* Layer 0 lies below the interface: all of the layers' light crossed it twice, left the
     * medium (1 / n^2) and bounced between it and the stack (interface.glsl). */
    if (OPTICS == 2u) colour *= fresnel_in(s, N0w) * (1.0 - fresnel_dielectric(dot(N0w, Vw), IOR)) * interface_closure(unit);
    if (SPECULAR == NACRE_HL_GGX) {
        float roughness = frame.spec_roughness, metallic = frame.spec_metallic;
        if ((SURFACE & uint(NACRE_SURFACE_MR_MAP)) != 0u) {
            vec4 mr = surface_map(normal_maps, frame.mr_map, s.uv, s.footprint);
            roughness *= mr.g;
            metallic *= mr.b;
        }
        /* A metal's light is its highlight alone: metallic takes the layers' light away. */
        colour = colour * (1.0 - metallic) + ggx_highlight(s.P, s.N, N0w, Vw, base0, roughness, metallic);
        if ((SURFACE & uint(NACRE_SURFACE_ENV_SPECULAR)) != 0u)
            colour += env_ggx(N0w, Vw, mix(vec3(0.04), base0, metallic), roughness, surface_occlusion(s.uv, s.footprint));
    } else if (SPECULAR != 0u) {
        /* The wet look: Blinn-Phong on the normal-mapped outer surface. */
        [[unroll]] for (int i = 0; i < LIGHTS; ++i) {
            GpuLight l = lit_light(i);
            vec3 L = l.is_point != 0u ? safe_normalize(l.pos_dir - s.P, s.N) : l.pos_dir;
            float falloff = l.is_point != 0u ? point_falloff(l.pos_dir - s.P) : 1.0;
            vec3 H = safe_normalize(L + Vw, s.N);
            /* Weighted by N.L so the highlight fades out continuously at the terminator. */
            float nl = max(dot(N0w, L), 0.0);
            float f = OPTICS == 2u ? fresnel_dielectric(dot(Vw, H), IOR) : 1.0; /* the interface's reflectance */
            colour += l.color * (f * falloff * frame.spec_strength * nl * pow(max(dot(N0w, H), 0.0), frame.spec_power));
        }
        /* The interface's reflectance at the view for the whole lobe (docs/lookdev.md). */
        if ((SURFACE & uint(NACRE_SURFACE_ENV_SPECULAR)) != 0u)
            colour += (OPTICS == 2u ? fresnel_dielectric(dot(N0w, Vw), IOR) : 1.0) *
                      env_blinn_phong(N0w, Vw, frame.spec_strength, frame.spec_power, surface_occlusion(s.uv, s.footprint));
    }
    /* Emission, unlit: seen as it is, whatever lights the surface. */
    if ((SURFACE & uint(NACRE_SURFACE_EMISSION)) != 0u)
        colour += frame.emission * ((SURFACE & uint(NACRE_SURFACE_EMISSION_MAP)) != 0u
                                        ? surface_map(base_maps, frame.emission_map, s.uv, s.footprint).rgb
                                        : vec3(1.0));
    return vec4(colour, 1.0);
}

#endif
