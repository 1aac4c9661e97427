#version 460
#extension GL_GOOGLE_include_directive : require
/* One 1D pass of the separable Gaussian light propagation (material "propagation": "gaussian",
 * docs/technique.md 4), built as two programs: NACRE_GAUSS_U and NACRE_GAUSS_V (NACRE_GAUSS_V_F32
 * for rgba32f light maps; pass u never touches them). Two modules rather than one branching on
 * a push flag, which cost 3x on lavapipe (both sides ran, fetches included). Pass u reads light map k-1, applies the
 * shadowing (1 - opacity k-1) at every read, and writes the row means of premultiplied light and
 * coverage into the rgba32f temporary; pass v reads the temporary along v, divides light by
 * coverage, applies the tint and writes light map k. Each axis' sigma is r/2 (the variance of a
 * uniform disc of radius r, r^2/4 per axis) in texels of that axis at the texel written. One
 * bilinear read stands for two texels (the weights' ratio places it), at most TAPS/2 reads per
 * side; past that the reads spread out evenly over the window. The centre weight is then set so
 * the kernel's variance, bilinear spread included, is exactly sigma^2 per channel: the steps'
 * variances add as the model says, whatever the cap or the window's truncation. Near a chart seam
 * (seams.glsl) pass u reads only the texels of its own texel's chart and pass v only the
 * temporary's texels of its own, so a texel's light comes from its chart alone: every path
 * from a source to it runs through a texel of that chart (the kernel loses the paths through
 * other charts and is renormalized by the coverage kept). */
#ifdef NACRE_GAUSS_V_F32
#define NACRE_GAUSS_V
#define NACRE_LM_F32
#endif
#if !defined(NACRE_GAUSS_U) && !defined(NACRE_GAUSS_V)
#error "build propagate_gauss.comp with NACRE_GAUSS_U, NACRE_GAUSS_V or NACRE_GAUSS_V_F32"
#endif
#include "common.glsl"
/* Layer 0: premultiplied rgb and red's coverage; layer 1 (LIGHT_CHANNELS): green's and blue's. */
#ifdef NACRE_GAUSS_V
layout(set = 0, binding = NACRE_B_LM_OUT, LM_FORMAT) uniform writeonly image2DArray lm_out;
layout(set = 0, binding = NACRE_B_PROP_TMP) uniform sampler2DArray tmp_in;
#else
layout(set = 0, binding = NACRE_B_PROP_TMP_OUT, rgba32f) uniform writeonly image2DArray tmp_out;
#endif
#include "propagate.glsl"
#include "seams.glsl"

/* Reads per side at most (a pass reads at most TAPS + 1 times, as a disc step does). */
const int SIDE = DISC / 2;
/* The weights' sigma over the target's: a window of 3 of these sigmas holds enough variance
 * for the centre weight to bring it down to the target (a 3-sigma Gaussian keeps 97.3%). */
const float WIDEN = 1.05;

float gauss(float x, float s) { return s > 1e-3 ? exp(-0.5 * x * x / (s * s)) : 0.0; }

/* Premultiplied light and coverage per channel at offset o texels along the pass' axis. */
/* chart: the texel's chart, whose texels alone are read where seam is set. */
void fetch(vec2 uv, vec2 axis, float o, int j, float lod_base, float lod_op, bool seam, uint chart, out vec3 rgb,
           out vec3 cov)
{
    vec2 t = uv + axis * o;
#ifdef NACRE_GAUSS_V
    vec4 a = seam_read_layer(tmp_in, t, 0, seam, chart, pc.size);
    rgb = a.rgb;
    cov = vec3(a.a);
    if (LIGHT_CHANNELS != 0u)
        cov.gb = seam_read_layer(tmp_in, t, 1, seam, chart, pc.size).rg;
#else
    vec4 L = seam_read(lm_prev, t, seam, chart, pc.size);
    float k = SHADOWING != 0u ? 1.0 - opacity_at(j, t, lod_base, lod_op) : 1.0;
    rgb = L.rgb * k;
    cov = vec3(L.a);
#endif
}

void main()
{
    ivec2 p;
    int j;
    vec2 uv;
    if (!propagate_texel(p, j, uv)) return;
    float lod_base = 0.0, lod_op = 0.0;
#ifdef NACRE_GAUSS_V
    const int ax = 1;
#else
    const int ax = 0;
    opacity_lods(j, pc.size, lod_base, lod_op);
#endif
    /* Uncovered texels past the gutter have no density; pass u still writes them (pass v reads
     * them), at the mesh's mean. */
    vec2 d = STRETCH != 0u ? texture(stretch_map, uv).xy : frame.density_mean;
    if (!(d.x > 1e-9 && d.y > 1e-9)) d = frame.density_mean;
    d = safe_density(d);
    /* Sigma per channel in texels; past 4 map widths every read clamps to the edge anyway. */
    vec3 sig = min(vec3(pc.radius_m) * (0.5 * float(pc.size) / d[ax]), vec3(4.0 * float(pc.size)));
    vec3 s = WIDEN * sig;
    float smax = max(s.r, max(s.g, s.b));
    int H = int(ceil(3.0 * smax)), pairs = (H + 1) / 2, n = min(pairs, SIDE);
    bool spread = pairs > SIDE;
    float step = spread ? float(H) / float(max(n, 1)) : 2.0;
    vec2 axis = (ax == 0 ? vec2(1.0, 0.0) : vec2(0.0, 1.0)) / float(pc.size);
    /* Both passes look as far as the wider axis' window: pass v reads row means that reached
     * that far along u. */
    uint chart = chart_texel(p, pc.size);
    float wide = ceil(3.0 * WIDEN * max(pc.radius_m.x, max(pc.radius_m.y, pc.radius_m.z)) * 0.5 * float(pc.size) /
                      min(d.x, d.y));
    bool seam = seam_near(chart, wide);
    uint c = chart_id(chart);

    vec3 acc = vec3(0.0), acc_cov = vec3(0.0), S = vec3(0.0), M2 = vec3(0.0);
    /* A loop, not unrolled: its bound is the texel's read count, not the cap (lavapipe runs
     * every unrolled iteration, masked, at the cap's cost). */
    for (int i = 1; i <= n; ++i) {
        float o;
        vec3 w;
        if (spread) {
            o = float(i) * step;
            w = LIGHT_CHANNELS != 0u ? vec3(gauss(o, s.r), gauss(o, s.g), gauss(o, s.b)) : vec3(gauss(o, smax));
            w *= step;
        } else {
            /* Texels a and a + 1 in one read, placed by the widest channel's weights. */
            float a = float(2 * i - 1), ga = gauss(a, smax), gb = gauss(a + 1.0, smax);
            o = a + (ga + gb > 0.0 ? gb / (ga + gb) : 0.0);
            w = LIGHT_CHANNELS != 0u ? vec3(gauss(a, s.r) + gauss(a + 1.0, s.r), gauss(a, s.g) + gauss(a + 1.0, s.g),
                                            gauss(a, s.b) + gauss(a + 1.0, s.b))
                                     : vec3(ga + gb);
        }
        float f = fract(o);
        vec3 rp, cp, rm, cm;
        fetch(uv, axis, o, j, lod_base, lod_op, seam, c, rp, cp);
        fetch(uv, axis, -o, j, lod_base, lod_op, seam, c, rm, cm);
        acc += w * (rp + rm);
        acc_cov += w * (cp + cm);
        S += 2.0 * w;
        M2 += 2.0 * w * (o * o + f * (1.0 - f)); /* a bilinear read at o spreads over two texels */
    }
    /* The centre weight that makes the variance sigma^2; the centre alone where no other weight
     * is left (sigma 0, or weights below the float range). Vector ops: lavapipe spills a vector
     * indexed by a loop variable to memory. */
    vec3 w0 = max(M2 / max(sig * sig, vec3(1e-30)) - S, vec3(0.0));
    w0 = mix(w0, vec3(1.0), bvec3(uvec3(lessThanEqual(s, vec3(1e-3))) | uvec3(lessThanEqual(w0 + S, vec3(0.0)))));
    vec3 r0, c0;
    fetch(uv, axis, 0.0, j, lod_base, lod_op, seam, c, r0, c0);
    acc += w0 * r0;
    acc_cov += w0 * c0;
#ifndef NACRE_GAUSS_V
    vec3 W = w0 + S;
    imageStore(tmp_out, ivec3(p, 0), vec4(acc / W, acc_cov.r / W.r));
    if (LIGHT_CHANNELS != 0u) imageStore(tmp_out, ivec3(p, 1), vec4(acc_cov.gb / W.gb, 0.0, 0.0));
#else
    vec3 E = vec3(acc_cov.r > 0.0 ? acc.r / acc_cov.r : 0.0, acc_cov.g > 0.0 ? acc.g / acc_cov.g : 0.0,
                  acc_cov.b > 0.0 ? acc.b / acc_cov.b : 0.0);
    bool covered = texelFetch(lm_prev, p, 0).a > 0.0;
    imageStore(lm_out, ivec3(p, pc.layer), tinted(E, j, p, covered));
#endif
}
