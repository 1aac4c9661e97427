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
 * The pixel footprint is the analytic one: uv differences across one pixel on the hit
 * triangle's plane (what dFdx/dFdy measure on the GPU, without the 2x2-quad offsets). */
#include <math.h>
#include <string.h>

#include "ref_internal.h"

static const double Z[3] = {0, 0, 1};

double ref_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross(const double a[3], const double b[3], double o[3])
{
    double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(o, r, sizeof r);
}

void ref_safe_normalize(const double v[3], const double fallback[3], double out[3])
{
    double l2 = ref_dot(v, v);
    if (l2 > 1e-20 && l2 < 1e30) {
        double s = 1.0 / sqrt(l2);
        out[0] = v[0] * s, out[1] = v[1] * s, out[2] = v[2] * s;
    } else {
        memmove(out, fallback, 3 * sizeof *out);
    }
}

double ref_sat(double x) { return x > 0 ? fmin(x, 1.0) : 0.0; }

static double safe_density(double d) { return d > 1e-9 ? d : 1e-9; }

void ref_direct_light(const ref_scene *sc, const double Nw[3], const double P[3], double out[3])
{
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < sc->light_count; ++i) {
        const ref_light *l = &sc->lights[i];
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

void ref_layer_normal(const ref_scene *sc, int k, double u, double v, double side, double n[3])
{
    const ref_layer *l = &sc->layers[k];
    if (l->normal_map < 0) {
        memcpy(n, Z, sizeof Z);
        return;
    }
    double t[3];
    ref_tex_box(&sc->normal, l->normal_map, u, v, side, t);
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

/* ---- the camera ray -------------------------------------------------------------------- */

static void unproject(const double inv[16], double x, double y, double z, double out[3])
{
    double in[4] = {x, y, z, 1}, r[4];
    for (int row = 0; row < 4; ++row) {
        r[row] = 0;
        for (int k = 0; k < 4; ++k) r[row] += inv[k * 4 + row] * in[k];
    }
    for (int i = 0; i < 3; ++i) out[i] = r[i] / r[3];
}

/* Ray through framebuffer position (fx, fy) (pixel units, y down), from the near plane to the
 * far plane, so t in [0, 1] is exactly the GPU's clip volume in depth. */
static void pixel_ray(const ref_scene *sc, double fx, double fy, double o[3], double d[3])
{
    double nx = 2.0 * fx / sc->width - 1.0, ny = 2.0 * fy / sc->height - 1.0, f[3];
    unproject(sc->inv_view_proj, nx, ny, 0.0, o);
    unproject(sc->inv_view_proj, nx, ny, 1.0, f);
    for (int i = 0; i < 3; ++i) d[i] = f[i] - o[i];
}

static const nacre_vertex *tri_vertex(const nacre_mesh *m, int64_t tri, int c)
{
    return &m->vertices[m->indices[3 * tri + c]];
}

/* Barycentrics (of vertices 1, 2) where the ray meets the triangle's plane, inside or not. */
static bool plane_bary(const nacre_mesh *m, int64_t tri, const double o[3], const double d[3], double *b1, double *b2)
{
    double v[3][3], e1[3], e2[3], pv[3], tv[3], qv[3];
    for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) v[c][a] = tri_vertex(m, tri, c)->position[a];
    for (int a = 0; a < 3; ++a) e1[a] = v[1][a] - v[0][a], e2[a] = v[2][a] - v[0][a], tv[a] = o[a] - v[0][a];
    cross(d, e2, pv);
    double det = ref_dot(e1, pv);
    if (det == 0) return false;
    cross(tv, e1, qv);
    *b1 = ref_dot(tv, pv) / det;
    *b2 = ref_dot(d, qv) / det;
    return isfinite(*b1) && isfinite(*b2);
}

static void interp_uv(const nacre_mesh *m, int64_t tri, double b1, double b2, double uv[2])
{
    const double b0 = 1 - b1 - b2;
    for (int a = 0; a < 2; ++a)
        uv[a] = b0 * tri_vertex(m, tri, 0)->uv[a] + b1 * tri_vertex(m, tri, 1)->uv[a] + b2 * tri_vertex(m, tri, 2)->uv[a];
}

/* Largest uv change across one pixel, on the hit triangle's plane. */
static double footprint(const ref_scene *sc, int64_t tri, double fx, double fy)
{
    const double off[4][2] = {{0.5, 0}, {-0.5, 0}, {0, 0.5}, {0, -0.5}};
    double uv[4][2];
    for (int i = 0; i < 4; ++i) {
        double o[3], d[3], b1, b2;
        pixel_ray(sc, fx + off[i][0], fy + off[i][1], o, d);
        if (!plane_bary(sc->mesh, tri, o, d, &b1, &b2)) return 1e6;
        interp_uv(sc->mesh, tri, b1, b2, uv[i]);
    }
    double dx = hypot(uv[0][0] - uv[1][0], uv[0][1] - uv[1][1]);
    double dy = hypot(uv[2][0] - uv[3][0], uv[2][1] - uv[3][1]);
    double f = fmax(dx, dy);
    return isfinite(f) ? fmin(f, 1e6) : 1e6;
}

/* The rasterizer's varyings at the hit, and surface_from_varyings(). */
static void surface_at(const ref_scene *sc, int64_t tri, double b1, double b2, ref_surface *s)
{
    const double w[3] = {1 - b1 - b2, b1, b2};
    double n[3] = {0, 0, 0}, t[4] = {0, 0, 0, 0};
    memset(s, 0, sizeof *s);
    for (int c = 0; c < 3; ++c) {
        const nacre_vertex *v = tri_vertex(sc->mesh, tri, c);
        for (int a = 0; a < 3; ++a) s->P[a] += w[c] * v->position[a], n[a] += w[c] * v->normal[a];
        for (int a = 0; a < 4; ++a) t[a] += w[c] * v->tangent[a];
        for (int a = 0; a < 2; ++a) s->uv[a] += w[c] * v->uv[a], s->density[a] += w[c] * v->uv_density[a];
    }
    ref_safe_normalize(n, Z, s->N);
    double fb[3], fbn[3];
    const double X[3] = {1, 0, 0}, Y[3] = {0, 1, 0};
    cross(s->N, fabs(s->N[0]) < 0.9 ? X : Y, fb);
    ref_safe_normalize(fb, X, fbn);
    double nt = ref_dot(s->N, t), tt[3] = {t[0] - s->N[0] * nt, t[1] - s->N[1] * nt, t[2] - s->N[2] * nt};
    ref_safe_normalize(tt, fbn, s->T);
    cross(s->N, s->T, s->B);
    if (t[3] < 0)
        for (int a = 0; a < 3; ++a) s->B[a] = -s->B[a];
}

static void transmission(const double V[3], const double n[3], double out[3])
{
    double nv = ref_dot(n, V), R[3];
    for (int c = 0; c < 3; ++c) R[c] = -V[c] + 2.0 * nv * n[c];
    out[0] = R[0], out[1] = R[1], out[2] = fmax(R[2], NACRE_TRANSMIT_Z_MIN);
}

void ref_pixel_init(const ref_scene *sc, int x, int y, ref_pixel *px)
{
    memset(px, 0, sizeof *px);
    const double fx = x + 0.5, fy = y + 0.5;
    double o[3], d[3], t, b1, b2;
    pixel_ray(sc, fx, fy, o, d);
    int64_t tri = ref_bvh_hit(&sc->bvh, o, d, &t, &b1, &b2);
    if (tri < 0) return;
    px->hit = true;
    ref_surface *s = &px->s;
    surface_at(sc, tri, b1, b2, s);
    s->footprint = footprint(sc, tri, fx, fy);
    s->density[0] = safe_density(s->density[0]);
    s->density[1] = safe_density(s->density[1]);

    double e[3] = {sc->eye[0] - s->P[0], sc->eye[1] - s->P[1], sc->eye[2] - s->P[2]}, n0[3];
    ref_safe_normalize(e, s->N, px->Vw);
    px->V[0] = ref_dot(px->Vw, s->T), px->V[1] = ref_dot(px->Vw, s->B), px->V[2] = ref_dot(px->Vw, s->N);
    ref_layer_normal(sc, 0, s->uv[0], s->uv[1], s->footprint * sc->normal.w, n0);
    ref_to_world(s, n0, px->N0w);
    double mu = fmin(fmax(ref_dot(n0, px->V), NACRE_MU_MIN), 1.0);
    px->mu = mu >= NACRE_MU_MIN ? mu : NACRE_MU_MIN; /* NaN -> the floor */
    transmission(px->V, n0, px->Tv);
    px->uv[0] = s->uv[0], px->uv[1] = s->uv[1];
    px->view_t = 1.0;
    px->light_t[0] = px->light_t[1] = px->light_t[2] = 1.0;
}

void ref_pixel_enter(const ref_scene *sc, ref_pixel *px, int k)
{
    double step = sc->layers[k].depth / px->Tv[2];
    px->travelled += step;
    /* Tangent-space +y is the bitangent, which points along -v (nacre/mesh.h). */
    px->uv[0] += step * px->Tv[0] / px->s.density[0];
    px->uv[1] += step * -px->Tv[1] / px->s.density[1];
}

void ref_pixel_bend(const ref_scene *sc, ref_pixel *px, int k)
{
    if (k == 0 || sc->layers[k].normal_map < 0) return;
    double n[3];
    ref_layer_normal(sc, k, px->uv[0], px->uv[1], px->s.footprint * sc->normal.w, n);
    transmission(px->V, n, px->Tv);
}

/* ---- disc integrands -------------------------------------------------------------------- */

typedef struct box_disc {
    const ref_tex *tex;
    int layer;
    double u, v, ru, rv, side;
} box_disc;

/* The footprint-filtered map at a point of the disc. */
static void box_disc_fn(const void *ctx, double px, double py, double *out)
{
    const box_disc *b = ctx;
    ref_tex_box(b->tex, b->layer, b->u + px * b->ru, b->v + py * b->rv, b->side, out);
}

/* Mean of `tex` over the ellipse (ru, rv) around (u, v), each point filtered over the pixel's
 * footprint square; the footprint alone when the radius is 0. */
static void blurred_read(const ref_scene *sc, const ref_tex *tex, int layer, double u, double v, double ru, double rv,
                         double footprint, ref_counters *cnt, double *out)
{
    const double side = footprint * tex->w;
    if (!(fmax(ru, rv) > 0)) {
        ref_tex_box(tex, layer, u, v, side, out);
        return;
    }
    box_disc b = {tex, layer, u, v, ru, rv, side};
    /* Detail: a texel, or the footprint when that is wider. */
    double extent = fmax(ru * tex->w, rv * tex->h) / fmax(side, 1.0);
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
    ref_layer_normal(l->sc, 0, l->u + px * l->ru, l->v + py * l->rv, l->side, n);
    ref_to_world(l->s, n, Nw);
    ref_direct_light(l->sc, Nw, l->s->P, out);
}

/* Irradiance reaching layer k >= 1 in the optimized modes, before shadowing (inner_light). */
static void inner_light(const ref_scene *sc, const ref_pixel *px, int k, ref_counters *cnt, double E[3])
{
    const ref_surface *s = &px->s;
    const double ru = sc->layers[k].light_R / s->density[0], rv = sc->layers[k].light_R / s->density[1];
    const int nm = sc->layers[0].normal_map;
    double direct[3];
    if (sc->lighting == NACRE_LIGHTING_BLURRED_NORMAL || nm < 0) {
        double n[3] = {0, 0, 1}, Nw[3];
        if (nm >= 0) {
            /* The disc mean of the normal map (texel values, as a mip holds them), renormalized. */
            double t[3];
            blurred_read(sc, &sc->normal, nm, px->uv[0], px->uv[1], ru, rv, s->footprint, cnt, t);
            for (int c = 0; c < 3; ++c) t[c] = t[c] * 2.0 - 1.0;
            t[0] *= sc->layers[0].normal_strength, t[1] *= sc->layers[0].normal_strength;
            ref_safe_normalize(t, Z, n);
        }
        ref_to_world(s, n, Nw);
        ref_direct_light(sc, Nw, s->P, direct);
    } else {
        light_disc l = {sc, s, px->uv[0], px->uv[1], ru, rv, s->footprint * sc->normal.w};
        if (fmax(ru, rv) > 0) {
            double extent = fmax(ru * sc->normal.w, rv * sc->normal.h) / fmax(l.side, 1.0);
            ref_disc_mean(&sc->disc, light_disc_fn, &l, 3, -1, extent, sc->tol, direct, cnt);
        } else {
            light_disc_fn(&l, 0, 0, direct);
        }
    }
    for (int c = 0; c < 3; ++c) E[c] = sc->ambient[c] + direct[c];
}

void ref_pixel_layer(const ref_scene *sc, ref_pixel *px, int k, const ref_lightmaps *lm, ref_counters *cnt)
{
    const ref_layer *l = &sc->layers[k];
    const ref_surface *s = &px->s;
    const double ru = l->blur * px->travelled / s->density[0], rv = l->blur * px->travelled / s->density[1];

    double base[4] = {l->base[0], l->base[1], l->base[2], 1.0};
    if (l->base_map >= 0) blurred_read(sc, &sc->base, l->base_map, px->uv[0], px->uv[1], ru, rv, s->footprint, cnt, base);

    double alpha = ref_sat(l->opacity);
    if (l->op_map) {
        double a = base[3];
        if (!l->op_base_alpha)
            blurred_read(sc, &sc->opacity, l->opacity_map, px->uv[0], px->uv[1], ru, rv, s->footprint, cnt, &a);
        alpha = ref_sat(a * l->opacity);
    }

    double E[3];
    if (k == 0) {
        double Nw[3];
        if (sc->lighting == NACRE_LIGHTING_LIGHTMAP) {
            double n[3];
            ref_layer_normal(sc, 0, s->uv[0], s->uv[1], 0.0, n);
            ref_to_world(s, n, Nw);
        } else {
            memcpy(Nw, px->N0w, sizeof Nw);
        }
        ref_direct_light(sc, Nw, s->P, E);
        for (int c = 0; c < 3; ++c) E[c] += sc->ambient[c];
    } else if (sc->lighting == NACRE_LIGHTING_LIGHTMAP) {
        /* layer_lightmap(): coverage-normalized, else the light where the view entered. */
        double rgb[3], cov;
        ref_lightmap_sample(lm, px->uv[0], px->uv[1], rgb, &cov);
        if (cov > 1e-3) {
            for (int c = 0; c < 3; ++c) E[c] = rgb[c] / cov;
        } else {
            ref_lightmap_sample(lm, s->uv[0], s->uv[1], E, &cov);
        }
    } else {
        inner_light(sc, px, k, cnt, E);
        for (int c = 0; c < 3; ++c) E[c] *= px->light_t[c];
    }

    double t_k = 1.0 - alpha;
    if (k < sc->L - 1) t_k *= pow(px->mu, l->exponent);
    for (int c = 0; c < 3; ++c) px->colour[c] += px->view_t * (1.0 - t_k) * base[c] * E[c];
    px->view_t *= t_k;
    for (int c = 0; c < 3; ++c) px->light_t[c] *= (sc->shadowing ? 1.0 - alpha : 1.0) * l->tint[c];
}

void ref_pixel_finish(const ref_scene *sc, const ref_pixel *px, float rgba[4])
{
    if (!px->hit) {
        rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
        return;
    }
    double col[3] = {px->colour[0], px->colour[1], px->colour[2]};
    if (sc->specular) {
        const ref_surface *s = &px->s;
        for (int i = 0; i < sc->light_count; ++i) {
            const ref_light *l = &sc->lights[i];
            double L[3], falloff = 1.0, H[3], h[3];
            if (l->point) {
                double d[3] = {l->v[0] - s->P[0], l->v[1] - s->P[1], l->v[2] - s->P[2]};
                ref_safe_normalize(d, s->N, L);
                falloff = 1.0 / fmax(ref_dot(d, d), NACRE_POINT_MIN_D2);
            } else {
                memcpy(L, l->v, sizeof L);
            }
            for (int c = 0; c < 3; ++c) h[c] = L[c] + px->Vw[c];
            ref_safe_normalize(h, s->N, H);
            double nl = fmax(ref_dot(px->N0w, L), 0.0);
            double term = falloff * sc->spec_strength * nl * pow(fmax(ref_dot(px->N0w, H), 0.0), sc->spec_power);
            for (int c = 0; c < 3; ++c) col[c] += l->color[c] * term;
        }
    }
    for (int c = 0; c < 3; ++c) rgba[c] = (float)col[c];
    rgba[3] = 1.0f;
}
