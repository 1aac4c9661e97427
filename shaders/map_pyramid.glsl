/* Reads of a map's Gaussian pyramid (material "base_blur": "pyramid", docs/technique.md 5.2):
 * a Gaussian blur of any radius as one trilinear read, a few along a stretched axis. The
 * levels are built by engine/image/map_pyramid.c with the variances shared.h gives. Needs
 * common.glsl first. */
#ifndef NACRE_MAP_PYRAMID_GLSL
#define NACRE_MAP_PYRAMID_GLSL

/* The fractional level whose read has variance V (level-0 texels^2). Between levels L and L+1
 * the blend weight t is the one that makes the mixture's variance, (1 - t) E_L + t E_(L+1), V. */
float pyramid_lod(float V)
{
    const float Q = float(NACRE_PYR_Q), E0 = 1.0 / 6.0, E1 = 4.0 * Q;
    if (!(V > E0)) return 0.0; /* nothing is sharper than level 0 (and NaN reads it) */
    if (V <= E1) return (V - E0) / (E1 - E0);
    float L = max(floor(0.5 * log2(V / Q)), 1.0);
    return L + clamp((V / (Q * exp2(2.0 * L)) - 1.0) / 3.0, 0.0, 1.0);
}

/* Array layer idx of tex blurred by a Gaussian of sigma r_uv / 2 per axis (UV units), over a
 * pixel footprint of `footprint` UV units; V below is their variance per axis in level-0
 * texels^2. Four reads of a level of variance vb at (+-a_u, +-a_v), a^2 = V - vb making up each
 * axis; vb is chosen so that a stays within the level's sigma (the reads blend into one profile):
 *   - large and isotropic: vb = V, a = 0 (the four reads coincide);
 *   - stretched: vb = the narrower axis' V (at least half the wider's): the reads spread along
 *     the wider axis; past a variance ratio of 2 the narrower axis is over-blurred to half the
 *     wider's;
 *   - the first octave (V up to level 1's, whose blend with level 0 is far from Gaussian):
 *     vb = V / 2; over the next octave vb moves continuously to V;
 *   - vb is at least the footprint's variance.
 * Always four (NACRE_PYR_READS), whatever the radius, and no branches: lavapipe runs both sides
 * of every branch, so skipping coincident reads cost more than it saved (docs/technique.md 5.2). */
vec4 pyramid_read(sampler2DArray tex, float idx, vec2 uv, vec2 r_uv, float footprint)
{
    const float E1 = 4.0 * float(NACRE_PYR_Q);
    vec2 size = vec2(textureSize(tex, 0).xy);
    /* The footprint as sigma f / 2: the reference's box of side f has f^2 / 12, but the larger
     * share measured closer to it (docs/technique.md 5.2): it stands in for the bilinear
     * reconstruction's own spread, which the levels' variances count only on average. */
    vec2 s = 0.5 * r_uv * size, f = 0.5 * footprint * size;
    vec2 V = min(s * s + f * f, vec2(1e20)); /* past any level; keeps Inf out of the level maths */
    float vmax = max(V.x, V.y), vmin = min(V.x, V.y);
    float w = clamp(0.5 + 0.5 * (vmin - E1) / E1, 0.5, 1.0);
    /* The footprint's share is never spread (vb at least its variance): at radius 0 the four reads
     * coincide. (A level held at least at the unblurred read's measured worse on stretched UVs:
     * the footprint is one number for both axes.) */
    float vb = max(max(0.5 * vmax, min(vmin, w * vmin)), max(max(f.x * f.x, f.y * f.y), 1.0 / 6.0));
    float lod = pyramid_lod(vb);
    vec2 a = sqrt(max(V - vb, vec2(0.0))) / size;
    return 0.25 * (textureLod(tex, vec3(uv + vec2(-a.x, -a.y), idx), lod) +
                   textureLod(tex, vec3(uv + vec2(a.x, -a.y), idx), lod) +
                   textureLod(tex, vec3(uv + vec2(-a.x, a.y), idx), lod) +
                   textureLod(tex, vec3(uv + vec2(a.x, a.y), idx), lod));
}

#endif
