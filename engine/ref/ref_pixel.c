/* A pixel of the reference from the camera down through the layers: the ray through its centre,
 * the interpolated surface where it hits (the rasterizer's varyings and shaders/layers.glsl's
 * surface_from_varyings()), the analytic uv footprint (uv differences across one pixel on the
 * hit triangle's plane: what dFdx/dFdy measure on the GPU, without the 2x2-quad offsets), and
 * the parallax walk into each layer, bent by inner normal maps. */
#include <math.h>
#include <string.h>

#include "ref_math.h"
#include "ref_pixel.h"

static const double Z[3] = {0, 0, 1};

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
    ref_cross(d, e2, pv);
    double det = ref_dot(e1, pv);
    if (det == 0) return false;
    ref_cross(tv, e1, qv);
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
        for (int a = 0; a < 3; ++a) s->color[a] += w[c] * v->color[a];
    }
    ref_safe_normalize(n, Z, s->N);
    double fb[3], fbn[3];
    const double X[3] = {1, 0, 0}, Y[3] = {0, 1, 0};
    ref_cross(s->N, fabs(s->N[0]) < 0.9 ? X : Y, fb);
    ref_safe_normalize(fb, X, fbn);
    double nt = ref_dot(s->N, t), tt[3] = {t[0] - s->N[0] * nt, t[1] - s->N[1] * nt, t[2] - s->N[2] * nt};
    ref_safe_normalize(tt, fbn, s->T);
    ref_cross(s->N, s->T, s->B);
    if (t[3] < 0)
        for (int a = 0; a < 3; ++a) s->B[a] = -s->B[a];
}

/* ---- down through the layers ------------------------------------------------------------- */

/* layers.glsl's transmission(): the talk's reflect-then-mirror, or with an ior Snell refraction
 * of the view through n. */
static void transmission(const ref_scene *sc, const double V[3], const double n[3], double out[3])
{
    if (sc->m->ior > 0) {
        const double eta = 1.0 / sc->m->ior, c = ref_dot(n, V);
        const double s = sqrt(fmax(1.0 - eta * eta * (1.0 - c * c), 0.0));
        double T[3];
        for (int i = 0; i < 3; ++i) T[i] = (eta * c - s) * n[i] - eta * V[i];
        out[0] = T[0], out[1] = T[1], out[2] = fmax(-T[2], NACRE_TRANSMIT_Z_MIN);
        return;
    }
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
    s->density[0] = ref_safe_density(s->density[0]);
    s->density[1] = ref_safe_density(s->density[1]);

    double e[3] = {sc->eye[0] - s->P[0], sc->eye[1] - s->P[1], sc->eye[2] - s->P[2]}, n0[3];
    ref_safe_normalize(e, s->N, px->Vw);
    px->V[0] = ref_dot(px->Vw, s->T), px->V[1] = ref_dot(px->Vw, s->B), px->V[2] = ref_dot(px->Vw, s->N);
    ref_layer_normal(sc, 0, sc->layers[0].sampler, s->uv[0], s->uv[1], s->footprint * sc->normal.w, n0);
    ref_to_world(s, n0, px->N0w);
    double mu = fmin(fmax(ref_dot(n0, px->V), NACRE_MU_MIN), 1.0);
    px->mu = mu >= NACRE_MU_MIN ? mu : NACRE_MU_MIN; /* NaN -> the floor */
    transmission(sc, px->V, n0, px->Tv);
    px->uv[0] = s->uv[0], px->uv[1] = s->uv[1];
    px->view_t = 1.0;
    px->light_t[0] = px->light_t[1] = px->light_t[2] = 1.0;
}

void ref_pixel_enter(const ref_scene *sc, ref_pixel *px, int k)
{
    double step = sc->layers[k].depth_m / px->Tv[2];
    px->travelled += step;
    /* Tangent-space +y is the bitangent, which points along -v (nacre/mesh.h). */
    px->uv[0] += step * px->Tv[0] / px->s.density[0];
    px->uv[1] += step * -px->Tv[1] / px->s.density[1];
}

void ref_pixel_bend(const ref_scene *sc, ref_pixel *px, int k)
{
    if (k == 0 || sc->layers[k].normal_map < 0) return;
    double n[3];
    ref_layer_normal(sc, k, sc->layers[k].sampler, px->uv[0], px->uv[1], px->s.footprint * sc->normal.w, n);
    transmission(sc, px->V, n, px->Tv);
}
