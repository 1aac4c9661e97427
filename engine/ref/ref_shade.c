/* Per-pixel shading of the reference: shaders/layers.glsl's shade() line by line, in double
 * precision, with its approximations replaced by their converged forms:
 *   - a texture read at lod lambda = the mean over the 2^lambda-texel footprint square
 *     (ref_tex_box), never a mip;
 *   - the Poisson disc (centre + taps) = the exact mean over the disc (ref_disc_mean), of the
 *     footprint-filtered texture (the GPU's mip for the tap spacing only stands in for that);
 *   - an opacity map read at the blur's mip = the same disc mean as the base blur it stands in
 *     for; blurred-normal's coarse mip = the disc mean of the normal map, renormalized;
 *   - E_0 in light-map mode = the outer light map at infinite resolution, i.e. ambient + direct
 *     light with the point-sampled outer normal at the pixel (the light map's own lod -> 0);
 *   - no early exit: every layer is composited.
 * The pixel's ray, surface, footprint and parallax come from ref_pixel.c, the light at a point
 * from ref_light.c; in light-map mode the light maps are read as data (ref_lightmap_data.h). */
#include <math.h>
#include <string.h>

#include "nacre/optics.h"
#include "ref_math.h"
#include "ref_shade.h"

static const double Z[3] = {0, 0, 1};

/* ---- disc integrands -------------------------------------------------------------------- */

typedef struct box_disc {
    const ref_tex *tex;
    int layer;
    uint32_t mode; /* the layer's sampler modes */
    double u, v, ru, rv, side;
    bool gauss; /* (px, py) is warped onto the Gaussian of sigma (ru, rv) / 2 */
} box_disc;

/* The footprint-filtered map at a point of the disc. */
static void box_disc_fn(const void *ctx, double px, double py, double *out)
{
    const box_disc *b = ctx;
    double g = b->gauss ? 0.5 * ref_gauss_warp(px, py) : 1.0; /* sigma = r/2 */
    ref_tex_box_mode(b->tex, b->layer, b->mode, b->u + px * g * b->ru, b->v + py * g * b->rv, b->side, out);
}

/* Mean of `tex` over the ellipse (ru, rv) around (u, v), each point filtered over the pixel's
 * footprint square; the footprint alone when the radius is 0. With gauss (base_blur "pyramid")
 * the mean is the Gaussian of the disc's variance (sigma = r/2 per axis) the pyramid stands for. */
static void blurred_read(const ref_scene *sc, const ref_tex *tex, int layer, uint32_t mode, double u, double v,
                         double ru, double rv, double footprint, bool gauss, ref_counters *cnt, double *out)
{
    /* layer_footprint(): the full-size level reads no footprint. */
    const double side = mode & NACRE_SAMPLER_BASE_LEVEL ? 0.0 : footprint * tex->w;
    if (!(fmax(ru, rv) > 0)) {
        ref_tex_box_mode(tex, layer, mode, u, v, side, out);
        return;
    }
    box_disc b = {tex, layer, mode, u, v, ru, rv, side, gauss};
    /* Detail: a texel, or the footprint when that is wider; the Gaussian reaches further. */
    double extent = fmax(ru * tex->w, rv * tex->h) / fmax(side, 1.0) * (gauss ? 0.5 * REF_GAUSS_REACH_SIGMAS : 1.0);
    ref_disc_mean(&sc->disc, box_disc_fn, &b, tex->channels, -1, extent, sc->tol, out, cnt);
}

typedef struct light_disc {
    const ref_scene *sc;
    const ref_surface *s;
    double u, v, ru, rv, side;
} light_disc;

/* normal-taps: direct light with the outer normal map's normal at a point of the disc. */
static void light_disc_fn(const void *ctx, double px, double py, double *out)
{
    const light_disc *l = ctx;
    double n[3], Nw[3];
    ref_layer_normal(l->sc, 0, l->sc->layers[0].sampler, l->u + px * l->ru, l->v + py * l->rv, l->side, n);
    ref_to_world(l->s, n, Nw);
    ref_direct_light(l->sc, Nw, l->s->P, out);
}

/* Irradiance reaching layer k >= 1 in the optimized modes over a light radius R (m), before
 * shadowing (inner_light_disc). */
static void inner_light_disc(const ref_scene *sc, const ref_pixel *px, double R, ref_counters *cnt, double E[3])
{
    const ref_surface *s = &px->s;
    const double ru = R / s->density[0], rv = R / s->density[1];
    const int nm = sc->layers[0].normal_map;
    double direct[3], A[3];
    if (sc->lighting == NACRE_LIGHTING_BLURRED_NORMAL || nm < 0) {
        double n[3] = {0, 0, 1}, Nw[3];
        if (nm >= 0) {
            /* The disc mean of the normal map (texel values, as a mip holds them), renormalized. */
            double t[3];
            blurred_read(sc, &sc->normal, nm, sc->layers[0].sampler, px->uv[0], px->uv[1], ru, rv, s->footprint, false, cnt, t);
            for (int c = 0; c < 3; ++c) t[c] = t[c] * 2.0 - 1.0;
            t[0] *= sc->layers[0].normal_strength, t[1] *= sc->layers[0].normal_strength;
            ref_safe_normalize(t, Z, n);
        }
        ref_to_world(s, n, Nw);
        ref_direct_light(sc, Nw, s->P, direct);
        ref_ambient_at(sc, Nw, A);
    } else {
        /* The environment at the centre tap's normal, as layers.glsl takes it. */
        double n[3], Nw[3];
        ref_layer_normal(sc, 0, sc->layers[0].sampler, px->uv[0], px->uv[1], 0.0, n);
        ref_to_world(s, n, Nw);
        ref_ambient_at(sc, Nw, A);
        light_disc l = {sc, s, px->uv[0], px->uv[1], ru, rv, s->footprint * sc->normal.w};
        if (fmax(ru, rv) > 0) {
            double extent = fmax(ru * sc->normal.w, rv * sc->normal.h) / fmax(l.side, 1.0);
            ref_disc_mean(&sc->disc, light_disc_fn, &l, 3, -1, extent, sc->tol, direct, cnt);
        } else {
            light_disc_fn(&l, 0, 0, direct);
        }
    }
    for (int c = 0; c < 3; ++c) E[c] = A[c] + direct[c];
}

/* The same per channel (inner_light): channel c at its own radius R_k. */
static void inner_light(const ref_scene *sc, const ref_pixel *px, int k, ref_counters *cnt, double E[3])
{
    const double *R = sc->layers[k].light_R;
    double e[3];
    for (int c = 0; c < 3; ++c) {
        if (c == 0 || R[c] != R[c - 1]) inner_light_disc(sc, px, R[c], cnt, e);
        E[c] = e[c];
    }
}

/* Layer k's term with light bouncing between layers (layers.glsl's bounce_layer), added to the
 * colour, and for light of 1 (Eu) to the unit composite; the state moves to the stack through
 * layer k. */
static void bounce_layer(ref_pixel *px, double alpha, const double B[3], const double E[3], const double Eu[3],
                         double t_view, const double tint[3])
{
    const double t = 1.0 - alpha;
    for (int c = 0; c < 3; ++c) {
        const double r = alpha * B[c];
        const double g = 1.0 / fmax(1.0 - r * px->bounce_P[c], NACRE_INTERREFL_DEN_MIN);
        const double Ein = E[c] + px->bounce_D[c], Eu_in = Eu[c] + px->bounce_Du[c];
        px->bounce_W[c] *= g;
        px->colour[c] += px->bounce_W[c] * (1.0 - t_view) * B[c] * Ein;
        px->unit[c] += px->bounce_W[c] * (1.0 - t_view) * B[c] * Eu_in;
        const double u = r * Ein * g; /* light going up between layer k and the stack above */
        const double t_down = t * tint[c];
        px->bounce_D[c] = t_down * (px->bounce_D[c] + px->bounce_P[c] * u);
        px->bounce_Du[c] = t_down * (px->bounce_Du[c] + px->bounce_P[c] * (r * Eu_in * g));
        px->bounce_P[c] = r + t * t_down * px->bounce_P[c] * g;
        px->bounce_W[c] *= t_view;
    }
}

/* pbr.glsl's surface_occlusion: the ambient occlusion at the surface's uv, 1 + strength (R - 1),
 * 1 without a map. */
static double surface_occlusion(const ref_scene *sc, const ref_surface *s)
{
    if (sc->surface_map[REF_KIND_OPACITY] < 0) return 1.0;
    double r;
    ref_tex_box(&sc->opacity, sc->surface_map[REF_KIND_OPACITY], s->uv[0], s->uv[1], s->footprint * sc->opacity.w, &r);
    return 1.0 + sc->occlusion_strength * (r - 1.0);
}

void ref_shade_layer(const ref_scene *sc, ref_pixel *px, int k, const ref_lightmaps *lm, ref_counters *cnt)
{
    const ref_layer *l = &sc->layers[k];
    const ref_surface *s = &px->s;
    /* The base blur per channel; opacity is read at the widest channel's radius (layer_base). */
    double r[3];
    int w = 0;
    for (int c = 0; c < 3; ++c) {
        r[c] = l->blur[c] * px->travelled;
        if (r[c] > r[w]) w = c;
    }
    const double ru = r[w] / s->density[0], rv = r[w] / s->density[1];

    double base[4] = {l->base_color[0], l->base_color[1], l->base_color[2], 1.0};
    const bool pyr = sc->m->base_blur == NACRE_BASE_BLUR_PYRAMID;
    if (l->base_map >= 0) {
        double t[4] = {0, 0, 0, 0};
        blurred_read(sc, &sc->base, l->base_map, l->sampler, px->uv[0], px->uv[1], ru, rv, s->footprint, pyr, cnt, base);
        for (int c = 0; c < 3; ++c) {
            if (r[c] == r[w]) continue;
            if (c == 0 || r[c] != r[c - 1] || r[c - 1] == r[w])
                blurred_read(sc, &sc->base, l->base_map, l->sampler, px->uv[0], px->uv[1], r[c] / s->density[0],
                             r[c] / s->density[1], s->footprint, pyr, cnt, t);
            base[c] = t[c];
        }
    }

    for (int c = 0; c < 3; ++c) base[c] *= l->base_factor[c]; /* layer_base()'s "base_factor" */
    if (k == 0 && sc->m->vertex_color) /* shade()'s COLOR_0 (material "vertex_color") */
        for (int c = 0; c < 3; ++c) base[c] *= s->color[c];
    if (k == 0) memcpy(px->base0, base, sizeof px->base0);

    double alpha = ref_sat(l->opacity);
    if (l->op_map) {
        double a = base[3];
        if (!l->op_base_alpha)
            blurred_read(sc, &sc->opacity, l->opacity_map, l->sampler, px->uv[0], px->uv[1], ru, rv, s->footprint, pyr, cnt, &a);
        alpha = ref_sat(a * l->opacity);
    }

    double E[3];
    if (k == 0) {
        /* per pixel in every lighting mode, as layers.glsl */
        ref_direct_light(sc, px->N0w, s->P, E);
        /* layers.glsl's occlusion: the ambient alone. */
        const double ao = surface_occlusion(sc, s);
        double A[3];
        ref_ambient_at(sc, px->N0w, A);
        for (int c = 0; c < 3; ++c) E[c] += ao * A[c];
    } else if (sc->lighting == NACRE_LIGHTING_LIGHTMAP) {
        /* layer_lightmap(): coverage-normalized, else (nothing there, or another chart's light)
         * the light where the view entered. */
        double rgb[3], cov;
        ref_lightmap_sample(lm, px->uv[0], px->uv[1], rgb, &cov);
        if (cov > 1e-3 && ref_lightmap_chart_at(lm, px->uv[0], px->uv[1]) == ref_lightmap_chart_at(lm, s->uv[0], s->uv[1])) {
            for (int c = 0; c < 3; ++c) E[c] = rgb[c] / cov;
        } else {
            ref_lightmap_sample(lm, s->uv[0], s->uv[1], E, &cov);
        }
    } else {
        inner_light(sc, px, k, cnt, E);
        for (int c = 0; c < 3; ++c) E[c] *= px->light_t[c];
    }

    /* layers.glsl's Beer-Lambert in the gaps (sigma_a): the view through gap k along Tv (the
     * vector ref_pixel_enter stepped it with), the light straight down through every gap so far;
     * with interreflection the stack above seen through gap k. */
    if (k == 0)
        for (int c = 0; c < 3; ++c) px->view_a[c] = 1.0;
    double light_a[3] = {1, 1, 1}, E_top[3];
    for (int j = 1; j < k; ++j)
        for (int c = 0; c < 3; ++c) light_a[c] *= exp(-sc->layers[j].sigma_a[c] * sc->layers[j].depth_m);
    /* layers.glsl's E_top: the light entering gap k, which its glow returns; Eu_top and Eu the
     * same for light of 1 at layer 0 (the unit composite). */
    double Eu_top[3], Eu[3];
    for (int c = 0; c < 3; ++c) E_top[c] = E[c] * light_a[c], Eu_top[c] = px->light_t[c] * light_a[c];
    for (int c = 0; k > 0 && c < 3; ++c) light_a[c] *= exp(-l->sigma_a[c] * l->depth_m);
    for (int c = 0; c < 3; ++c) Eu[c] = px->light_t[c] * light_a[c];
    for (int c = 0; c < 3; ++c) E[c] *= light_a[c];

    double t_k = 1.0 - alpha;
    if (k < sc->L - 1) t_k *= pow(px->mu, l->exponent);
    /* layers.glsl's glow (added in each branch with the view's weight before gap k): the medium
     * above layer k, lit by E_top, seen through the stack above the gap, not covered by layer k. */
    if (sc->interreflection) {
        if (k == 0)
            for (int c = 0; c < 3; ++c)
                px->bounce_W[c] = 1.0, px->bounce_P[c] = 0.0, px->bounce_D[c] = 0.0, px->bounce_Du[c] = 0.0;
        for (int c = 0; c < 3; ++c) px->colour[c] += px->bounce_W[c] * l->glow[c] * E_top[c];
        for (int c = 0; c < 3; ++c) px->unit[c] += px->bounce_W[c] * l->glow[c] * Eu_top[c];
        for (int c = 0; k > 0 && c < 3; ++c) {
            const double gap_l = exp(-l->sigma_a[c] * l->depth_m);
            px->bounce_W[c] *= exp(-l->sigma_a[c] * l->depth_m / px->Tv[2]);
            px->bounce_D[c] *= gap_l;
            px->bounce_Du[c] *= gap_l;
            px->bounce_P[c] *= gap_l * gap_l;
        }
        bounce_layer(px, alpha, base, E, Eu, t_k, l->tint);
    } else {
        for (int c = 0; c < 3; ++c) px->colour[c] += px->view_t * px->view_a[c] * l->glow[c] * E_top[c];
        for (int c = 0; c < 3; ++c) px->unit[c] += px->view_t * px->view_a[c] * l->glow[c] * Eu_top[c];
        for (int c = 0; k > 0 && c < 3; ++c) px->view_a[c] *= exp(-l->sigma_a[c] * l->depth_m / px->Tv[2]);
        for (int c = 0; c < 3; ++c) {
            const double w = px->view_t * px->view_a[c] * (1.0 - t_k) * base[c];
            px->colour[c] += w * E[c], px->unit[c] += w * Eu[c];
        }
    }
    px->view_t *= t_k;
    for (int c = 0; c < 3; ++c) px->light_t[c] *= (sc->shadowing ? 1.0 - alpha : 1.0) * l->tint[c];
}

/* layers.glsl's fresnel_dielectric(): unpolarized reflectance of index n at cosine c. */
static double fresnel(double c, double n)
{
    c = fmin(fmax(c, 0.0), 1.0);
    const double g = sqrt(fmax(n * n - 1.0 + c * c, 0.0));
    const double a = (g - c) / fmax(g + c, 1e-7), b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
}

/* Direction to light l from P (n the fallback) and its falloff, as the specular takes them. */
static double light_dir(const ref_light *l, const double P[3], const double n[3], double L[3])
{
    if (!l->point) {
        memcpy(L, l->v, 3 * sizeof *L);
        return 1.0;
    }
    double d[3] = {l->v[0] - P[0], l->v[1] - P[1], l->v[2] - P[2]};
    ref_safe_normalize(d, n, L);
    return 1.0 / fmax(ref_dot(d, d), NACRE_POINT_MIN_D2);
}

/* layers.glsl's fresnel_in() times the way out, 1 - F(N.V): what crosses the interface. */
static void fresnel_diffuse(const ref_scene *sc, const ref_pixel *px, double f[3])
{
    const double n = sc->m->ior;
    double all[3], kept[3];
    ref_ambient_at(sc, px->N0w, all);
    for (int c = 0; c < 3; ++c) kept[c] = all[c];
    for (int i = 0; i < sc->light_count; ++i) {
        double L[3], falloff = light_dir(&sc->lights[i], px->s.P, px->N0w, L);
        double nl = fmax(ref_dot(px->N0w, L), 0.0), t = 1.0 - fresnel(nl, n);
        for (int c = 0; c < 3; ++c) {
            double e = sc->lights[i].color[c] * falloff * nl;
            all[c] += e, kept[c] += e * t;
        }
    }
    const double out = 1.0 - fresnel(ref_dot(px->N0w, px->Vw), n);
    for (int c = 0; c < 3; ++c) f[c] = kept[c] / fmax(all[c], 1e-30) * out;
}

static const double GGX_PI = 3.14159265358979323846;

void ref_ggx_term(double nl, double nv, double nh, double vh, double alpha, const double F0[3], double out[3])
{
    const double a2 = alpha * alpha, d = nh * nh * (a2 - 1.0) + 1.0;
    const double D = a2 / (GGX_PI * d * d);
    const double vis = 0.5 / fmax(nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2), 1e-7);
    const double w = 1.0 - fmin(fmax(vh, 0.0), 1.0), w5 = w * w * w * w * w;
    for (int c = 0; c < 3; ++c) out[c] = GGX_PI * D * vis * (F0[c] + (1.0 - F0[c]) * w5);
}

/* pbr.glsl's ggx_highlight(): every light's highlight on the outer normal, added to col. */
static void ggx_highlight(const ref_scene *sc, const ref_pixel *px, double roughness, double metallic, double col[3])
{
    const ref_surface *s = &px->s;
    const double alpha = fmax(roughness * roughness, NACRE_GGX_ALPHA_MIN);
    double F0[3];
    for (int c = 0; c < 3; ++c) F0[c] = 0.04 + (px->base0[c] - 0.04) * metallic;
    const double nv = fmax(ref_dot(px->N0w, px->Vw), 0.0);
    for (int i = 0; i < sc->light_count; ++i) {
        const ref_light *l = &sc->lights[i];
        double L[3], H[3], h[3], falloff = light_dir(l, s->P, s->N, L);
        for (int c = 0; c < 3; ++c) h[c] = L[c] + px->Vw[c];
        ref_safe_normalize(h, s->N, H);
        const double nl = fmax(ref_dot(px->N0w, L), 0.0);
        if (!(nl > 0 && nv > 0)) continue;
        double t[3];
        ref_ggx_term(nl, nv, fmax(ref_dot(px->N0w, H), 0.0), ref_dot(px->Vw, H), alpha, F0, t);
        for (int c = 0; c < 3; ++c) col[c] += l->color[c] * falloff * nl * t[c];
    }
}

/* env.glsl's terms: the prefiltered radiance at the reflection of the view about the outer
 * normal, at a roughness. */
static void env_at_reflection(const ref_scene *sc, const ref_pixel *px, double roughness, double out[3])
{
    const double nv = ref_dot(px->N0w, px->Vw);
    double R[3];
    for (int c = 0; c < 3; ++c) R[c] = 2 * nv * px->N0w[c] - px->Vw[c];
    nacre_env_specular_read(sc->env_spec, R, sc->env_rotation, roughness * (NACRE_ENV_LEVELS - 1), out);
    for (int c = 0; c < 3; ++c) out[c] *= sc->env_intensity;
}

/* env.glsl's env_specular_occlusion (Lagarde and de Rousiers 2014, section 4.10.2, at alpha =
 * roughness^2): the share of the environment's specular the surface's ambient occlusion leaves. */
static double env_specular_occlusion(const ref_scene *sc, const ref_pixel *px, double roughness)
{
    const double nv = fmax(ref_dot(px->N0w, px->Vw), 0.0), ao = surface_occlusion(sc, &px->s);
    return fmin(fmax(pow(nv + ao, exp2(-16.0 * roughness * roughness - 1.0)) - 1.0 + ao, 0.0), 1.0);
}

/* env_ggx(): pi (F0 A + B) times it, occluded. */
static void env_ggx(const ref_scene *sc, const ref_pixel *px, double roughness, double metallic, double col[3])
{
    double L[3], dfg[3];
    env_at_reflection(sc, px, roughness, L);
    nacre_env_dfg_read(sc->env_dfg, fmax(ref_dot(px->N0w, px->Vw), 0.0), roughness, dfg);
    const double so = env_specular_occlusion(sc, px, roughness);
    for (int c = 0; c < 3; ++c) {
        double F0 = 0.04 + (px->base0[c] - 0.04) * metallic;
        col[c] += GGX_PI * so * L[c] * (F0 * dfg[0] + dfg[1]);
    }
}

/* env_blinn_phong(), with the interface's reflectance at the view when it has one. */
static void env_blinn_phong(const ref_scene *sc, const ref_pixel *px, bool fres, double col[3])
{
    const double p = sc->spec_power, roughness = pow(2.0 / (p + 2.0), 0.25);
    double L[3], dfg[3];
    env_at_reflection(sc, px, roughness, L);
    nacre_env_dfg_read(sc->env_dfg, fmax(ref_dot(px->N0w, px->Vw), 0.0), roughness, dfg);
    double k = sc->spec_strength * env_specular_occlusion(sc, px, roughness) * dfg[2] * 8.0 * GGX_PI / (p + 1.0);
    if (fres) k *= fresnel(ref_dot(px->N0w, px->Vw), sc->m->ior);
    for (int c = 0; c < 3; ++c) col[c] += k * L[c];
}

void ref_shade_finish(const ref_scene *sc, const ref_pixel *px, float rgba[4])
{
    if (!px->hit) {
        rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
        return;
    }
    double col[3] = {px->colour[0], px->colour[1], px->colour[2]};
    const bool fres = sc->m->ior > 0 && sc->m->fresnel;
    if (fres) {
        /* interface.glsl's closure: 1 / (n^2 (1 - r_i R)), R the unit composite. */
        const double n = sc->m->ior, ri = nacre_optics_internal_reflectance(n);
        double f[3];
        fresnel_diffuse(sc, px, f);
        for (int c = 0; c < 3; ++c) col[c] *= f[c] / (n * n * (1.0 - ri * ref_sat(px->unit[c])));
    }
    if (sc->specular) {
        const ref_surface *s = &px->s;
        for (int i = 0; i < sc->light_count; ++i) {
            const ref_light *l = &sc->lights[i];
            double L[3], H[3], h[3], falloff = light_dir(l, s->P, s->N, L);
            for (int c = 0; c < 3; ++c) h[c] = L[c] + px->Vw[c];
            ref_safe_normalize(h, s->N, H);
            double nl = fmax(ref_dot(px->N0w, L), 0.0);
            double f = fres ? fresnel(ref_dot(px->Vw, H), sc->m->ior) : 1.0;
            double term = f * falloff * sc->spec_strength * nl * pow(fmax(ref_dot(px->N0w, H), 0.0), sc->spec_power);
            for (int c = 0; c < 3; ++c) col[c] += l->color[c] * term;
        }
        if (sc->env_spec) env_blinn_phong(sc, px, fres, col);
    }
    const ref_surface *s = &px->s;
    if (sc->ggx) {
        double roughness = sc->spec_roughness, metallic = sc->spec_metallic;
        if (sc->surface_map[REF_KIND_NORMAL] >= 0) { /* G x roughness, B x metallic */
            double mr[3];
            ref_tex_box(&sc->normal, sc->surface_map[REF_KIND_NORMAL], s->uv[0], s->uv[1], s->footprint * sc->normal.w, mr);
            roughness *= mr[1], metallic *= mr[2];
        }
        for (int c = 0; c < 3; ++c) col[c] *= 1.0 - metallic;
        ggx_highlight(sc, px, roughness, metallic, col);
        if (sc->env_spec) env_ggx(sc, px, roughness, metallic, col);
    }
    double e[4] = {1, 1, 1, 1};
    if (sc->surface_map[REF_KIND_BASE] >= 0)
        ref_tex_box(&sc->base, sc->surface_map[REF_KIND_BASE], s->uv[0], s->uv[1], s->footprint * sc->base.w, e);
    for (int c = 0; c < 3; ++c) col[c] += sc->emission[c] * e[c]; /* unlit */
    for (int c = 0; c < 3; ++c) rgba[c] = (float)col[c];
    rgba[3] = 1.0f;
}
