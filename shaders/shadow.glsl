/* Shadow maps read (engine/gpu/pass_shadow.c renders them): each shadow-casting light's
 * visibility at a surface point, filtered over 3x3 bilinear comparisons (PCF, a tent about 4
 * texels wide), with a normal offset and a slope-scaled depth bias in the map's texels. The
 * visibilities are found once per pixel or texel (shadow_begin) and every light loop takes its
 * light through lit_light, so the many direct-light evaluations of a pixel (normal-taps, the
 * highlights) read no map. Included by common.glsl. */
#ifndef NACRE_SHADOW_GLSL
#define NACRE_SHADOW_GLSL

/* Bit i: light i casts shadows; 0 compiles no lookup at all. */
layout(constant_id = NACRE_SC_SHADOWS) const uint SHADOWS = 0u;
layout(set = 0, binding = NACRE_B_SHADOW) uniform sampler2DArray shadow_maps;

#if NACRE_MAX_LIGHTS != 4
#error "light_vis's initializer lists NACRE_MAX_LIGHTS ones"
#endif
float light_vis[NACRE_MAX_LIGHTS] = float[](1.0, 1.0, 1.0, 1.0);

/* The map depth (0..1) of a point `d` metres from the light: linear for an orthographic map, a
 * perspective's f (d - n) / ((f - n) d) for a cube face (Vulkan depth, 0 at near). Both grow
 * with d, so the comparison is made on map depths: one conversion per point, none per texel. */
float shadow_depth(GpuShadow sh, bool point, float d)
{
    return point ? sh.far_m * (d - sh.near_m) / ((sh.far_m - sh.near_m) * max(d, 1e-20))
                 : (d - sh.near_m) / (sh.far_m - sh.near_m);
}

/* Light i's visibility at P (geometric normal Ng), 0..1: 3 x 3 bilinear comparisons, read as
 * four gathers of 2 x 2 depths (the tent's texel weights are (1 - f, 1, 1, f) / 3 per axis). */
float shadow_visibility(int i, vec3 P, vec3 Ng)
{
    GpuShadow sh = frame.shadows[i];
    GpuLight l = frame.lights[i];
    bool point = l.is_point != 0u;
    int layer = sh.layer;
    vec3 L = l.pos_dir;
    float texel = sh.texel_m;
    if (point) {
        vec3 d = P - l.pos_dir, a = abs(d);
        int face = a.x >= a.y && a.x >= a.z ? (d.x >= 0.0 ? 0 : 1) : a.y >= a.z ? (d.y >= 0.0 ? 2 : 3) : (d.z >= 0.0 ? 4 : 5);
        layer += face;
        L = safe_normalize(-d, Ng);
        texel *= max(max(a.x, a.y), a.z);
    }
    float nl = clamp(dot(Ng, L), 0.0, 1.0);
    float sin_t = sqrt(1.0 - nl * nl);
    /* Off the surface along its normal (more the more it is tilted), so a texel's depth, which
     * holds the surface a texel away, does not shadow the surface itself. */
    vec3 Po = P + Ng * (texel * float(NACRE_SHADOW_NORMAL_OFFSET) * max(sin_t, 0.25));
    vec4 c = frame.shadow_vp[layer] * vec4(Po, 1.0);
    if (!(c.w > 0.0)) return 1.0;
    vec3 ndc = c.xyz / c.w;
    /* The filter's footprint on a tilted receiver spans depths of about 2 texels x tan. */
    float bias = texel * (float(NACRE_SHADOW_DEPTH_BIAS) + min(2.0 * sin_t / max(nl, 1e-3), 8.0));
    float z = clamp(ndc.z, 0.0, 1.0);
    float d = (point ? sh.near_m * sh.far_m / max(sh.far_m - z * (sh.far_m - sh.near_m), 1e-20)
                     : sh.near_m + z * (sh.far_m - sh.near_m)) - bias;
    vec4 zt = vec4(shadow_depth(sh, point, d));
    float size = float(textureSize(shadow_maps, 0).x), t = 1.0 / size;
    vec2 st = (ndc.xy * 0.5 + 0.5) * size - 0.5;
    vec2 f = fract(st);
    vec2 corner = (floor(st) + 1.0) * t; /* between texels i0 and i0 + 1 on each axis */
    float layer_f = float(layer);
    /* Gather order: (0,1), (1,1), (1,0), (0,0) of each 2 x 2 quad; step: 1 where the map's depth
     * is at or past the receiver's (lit). */
    vec4 g00 = step(zt, textureGather(shadow_maps, vec3(corner + vec2(-t, -t), layer_f), 0));
    vec4 g10 = step(zt, textureGather(shadow_maps, vec3(corner + vec2(t, -t), layer_f), 0));
    vec4 g01 = step(zt, textureGather(shadow_maps, vec3(corner + vec2(-t, t), layer_f), 0));
    vec4 g11 = step(zt, textureGather(shadow_maps, vec3(corner + vec2(t, t), layer_f), 0));
    vec4 wx = vec4(1.0 - f.x, 1.0, 1.0, f.x), wy = vec4(1.0 - f.y, 1.0, 1.0, f.y);
    vec4 rows = vec4(dot(wx, vec4(g00.w, g00.z, g10.w, g10.z)), dot(wx, vec4(g00.x, g00.y, g10.x, g10.y)),
                     dot(wx, vec4(g01.w, g01.z, g11.w, g11.z)), dot(wx, vec4(g01.x, g01.y, g11.x, g11.y)));
    return dot(wy, rows) * (1.0 / 9.0);
}

/* The visibilities of every shadow-casting light at P, for the light loops that follow. */
void shadow_begin(vec3 P, vec3 Ng)
{
    if (SHADOWS == 0u) return;
    [[unroll]] for (int i = 0; i < LIGHTS; ++i)
        if (((SHADOWS >> uint(i)) & 1u) != 0u) light_vis[i] = shadow_visibility(i, P, Ng);
}

/* Light i as it reaches the point shadow_begin was given. */
GpuLight lit_light(int i)
{
    GpuLight l = frame.lights[i];
    if (SHADOWS != 0u) l.color *= light_vis[i];
    return l;
}
#endif
