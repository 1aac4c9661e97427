/* Light at a surface point for the reference: the direct light of the frame's lights and the
 * layers' normal maps, as shaders/layers.glsl evaluates them, in double precision. Both the
 * light maps (ref_lightmap.c) and the per-pixel shading (ref_shade.c) build on these. */
#include <math.h>
#include <string.h>

#include "ref_light.h"
#include "ref_math.h"

static const double Z[3] = {0, 0, 1};

/* Whether light i reaches P: a hard shadow ray through the BVH (the renderer filters its maps, so
 * its shadow edges are a few shadow-map texels softer). Rays start a hair toward the light so
 * the surface at P does not hit itself. */
static bool light_reaches(const ref_scene *sc, int i, const double P[3])
{
    const ref_light *l = &sc->lights[i];
    double L[3], o[3], d[3];
    if (l->point) {
        double to[3] = {l->v[0] - P[0], l->v[1] - P[1], l->v[2] - P[2]};
        ref_safe_normalize(to, Z, L);
    } else {
        memcpy(L, l->v, sizeof L);
    }
    for (int c = 0; c < 3; ++c) o[c] = P[c] + L[c] * sc->shadow_eps;
    for (int c = 0; c < 3; ++c) d[c] = l->point ? l->v[c] - o[c] : L[c] * sc->shadow_far;
    double t, b1, b2;
    return ref_bvh_hit(&sc->bvh, o, d, &t, &b1, &b2) < 0;
}

/* The shading calls this for many normals at one point (normal-taps): the rays are traced once
 * per point and thread. */
static _Thread_local struct {
    unsigned long id;
    double P[3];
    bool lit[NACRE_MAX_LIGHTS];
} last_point;

static bool light_lit(const ref_scene *sc, int i, const double P[3])
{
    if (!(sc->shadow_mask >> i & 1u)) return true;
    if (last_point.id != sc->shadow_id || memcmp(last_point.P, P, sizeof last_point.P) != 0) {
        last_point.id = sc->shadow_id;
        memcpy(last_point.P, P, sizeof last_point.P);
        for (int k = 0; k < sc->light_count; ++k) last_point.lit[k] = !(sc->shadow_mask >> k & 1u) || light_reaches(sc, k, P);
    }
    return last_point.lit[i];
}

void ref_direct_light(const ref_scene *sc, const double Nw[3], const double P[3], double out[3])
{
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < sc->light_count; ++i) {
        const ref_light *l = &sc->lights[i];
        if (!light_lit(sc, i, P)) continue;
        double L[3], falloff = 1.0;
        if (l->point) {
            double d[3] = {l->v[0] - P[0], l->v[1] - P[1], l->v[2] - P[2]};
            ref_safe_normalize(d, Nw, L);
            falloff = 1.0 / fmax(ref_dot(d, d), NACRE_POINT_MIN_D2);
        } else {
            memcpy(L, l->v, sizeof L);
        }
        double nl = fmax(ref_dot(Nw, L), 0.0);
        for (int c = 0; c < 3; ++c) sum[c] += l->color[c] * (falloff * nl);
    }
    for (int c = 0; c < 3; ++c) out[c] = fmin(sum[c], NACRE_LIGHT_MAX);
}

void ref_ambient_at(const ref_scene *sc, const double Nw[3], double out[3])
{
    double e[3];
    nacre_env_irradiance(sc->env_sh, Nw, e);
    for (int c = 0; c < 3; ++c) out[c] = sc->ambient[c] + fmin(e[c], NACRE_LIGHT_MAX);
}

void ref_layer_normal(const ref_scene *sc, int k, uint32_t mode, double u, double v, double side, double n[3])
{
    const ref_layer *l = &sc->layers[k];
    if (l->normal_map < 0) {
        memcpy(n, Z, sizeof Z);
        return;
    }
    double t[3];
    if (mode & NACRE_SAMPLER_BASE_LEVEL) side = 0; /* layer_footprint(): the full-size level */
    ref_tex_box_mode(&sc->normal, l->normal_map, mode, u, v, side, t);
    for (int c = 0; c < 3; ++c) t[c] = t[c] * 2.0 - 1.0;
    t[0] *= l->normal_strength, t[1] *= l->normal_strength;
    ref_safe_normalize(t, Z, n);
}

void ref_to_world(const ref_surface *s, const double n[3], double out[3])
{
    double w[3];
    for (int c = 0; c < 3; ++c) w[c] = s->T[c] * n[0] + s->B[c] * n[1] + s->N[c] * n[2];
    ref_safe_normalize(w, s->N, out);
}
