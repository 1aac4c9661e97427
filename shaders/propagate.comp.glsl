#version 460
#extension GL_GOOGLE_include_directive : require
/* Light map k = Poisson blur of (light map k-1 x (1 - opacity k-1)) x tint k-1, the opacity
 * applied at every tap (the talk's inter-layer shadowing). The radius is the depth between the
 * two layers (times blur scales, per channel) converted to UV by the local UV density. Uncovered texels
 * (coverage 0) carry no weight, so seams and gutters do not darken the blur; near a chart seam
 * the taps keep the centre's chart only (seams.glsl), so no light crosses to another chart. */
#include "common.glsl"
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
#include "propagate.glsl"
#include "seams.glsl"

void main()
{
    ivec2 p;
    int j;
    vec2 uv;
    if (!propagate_texel(p, j, uv)) return;
    float lod_base, lod_op;
    opacity_lods(j, pc.size, lod_base, lod_op);
    vec2 density = safe_density(STRETCH != 0u ? texture(stretch_map, uv).xy : frame.density_mean);

    vec4 centre = texture(lm_prev, uv);
    float keep = SHADOWING != 0u ? 1.0 - opacity_at(j, uv, lod_base, lod_op) : 1.0;
    vec3 E = centre.a > 0.0 ? centre.rgb * keep / centre.a : vec3(0.0);
    if (pc.flags == 0) {
        uint chart = chart_texel(p, pc.size);
        vec2 widest = vec2(max(pc.radius_m.x, max(pc.radius_m.y, pc.radius_m.z))) / density * float(pc.size);
        bool seam = seam_near(chart, max(widest.x, widest.y));
        /* One disc for all three channels, or one per channel (LIGHT_CHANNELS), each giving
         * its own channel. */
        [[unroll]] for (int c = 0; c < LIGHT_DISCS; ++c) {
            vec2 r_uv = vec2(pc.radius_m[c]) / density;
            vec4 acc = vec4(centre.rgb * keep, centre.a); /* rgb is premultiplied by coverage */
            [[unroll]] for (int i = 0; i < DISC; ++i) {
                vec2 t = uv + poisson_tap(i) * r_uv;
                vec4 L = seam_read(lm_prev, t, seam, chart_id(chart), pc.size);
                float k = SHADOWING != 0u ? 1.0 - opacity_at(j, t, lod_base, lod_op) : 1.0;
                acc += vec4(L.rgb * k, L.a);
            }
            vec3 e = acc.a > 0.0 ? acc.rgb / acc.a : vec3(0.0);
            if (LIGHT_DISCS == 1) E = e;
            else E[c] = e[c];
        }
    }
    bool covered = centre.a > 0.0;
    imageStore(lm_out, ivec3(p, pc.layer), tinted(E, j, p, covered));
}
