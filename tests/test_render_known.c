/* Known answers on lavapipe, in all three lighting modes:
 *  (a) one constant layer on the plane under directional lights equals base * (ambient + sum of
 *      I * max(N.L, 0)) at every covered pixel;
 *  (b) fully transparent layers at depth 0 above an opaque layer change nothing;
 *  (c) a textured two-layer material on the plane at an oblique view equals the talk's final
 *      formula ("Putting it all together") evaluated on the CPU with nacre's mapping
 *      (docs/technique.md): parallax uv + s * (R.x / rho_u, -R.y / rho_v), s = d / max(R.z, 0.05),
 *      the inner base Poisson-blurred (centre + the talk's 12 taps, centred as in
 *      shaders/poisson.h) over radius s / rho, and colour = (1 - t) outer E + t inner E with
 *      t = (1 - alpha_outer) N.V. The parallax is also checked against the view ray continued
 *      into the material, and the comparison is shown to be sensitive to every term (each left
 *      out in turn must miss). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "nacre/util.h"
#include "poisson.h"
#include "render_util.h"
#include "testlib.h"

static const nacre_lighting MODES[3] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_NORMAL_TAPS,
                                        NACRE_LIGHTING_BLURRED_NORMAL};

/* ---- (a) one constant layer ------------------------------------------------------------ */

/* rgba16f output: half has an 11-bit significand, so rel 2e-3 plus a small absolute floor. */
#define A_REL_TOL 2e-3
#define A_ABS_TOL 1e-3

static void test_constant_layer(nacre_context *ctx, const nacre_mesh *plane)
{
    nacre_material *m = nacre_material_create_default(1);
    const float base[3] = {0.6f, 0.3f, 0.15f};
    memcpy(m->layers[0].base_color, base, sizeof base);
    const float amb[3] = {0.05f, 0.04f, 0.03f};
    memcpy(m->ambient, amb, sizeof amb);
    m->specular_strength = 0;
    m->lightmap_size = 128;

    /* One light in front (N.L > 0) and one behind the plane, which max(N.L, 0) must drop. */
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 2};
    f.lights[0] = rt_dir_light(30, 40, 1.5f, 1.0f, 0.8f, 0.6f);
    f.lights[1] = rt_dir_light(180, 10, 2.0f, 1, 1, 1);
    const float N[3] = {0, 0, 1};
    double expect[3];
    for (int c = 0; c < 3; ++c) {
        double E = amb[c];
        for (int i = 0; i < f.light_count; ++i) {
            const nacre_light *l = &f.lights[i];
            double ndl = N[0] * l->direction[0] + N[1] * l->direction[1] + N[2] * l->direction[2];
            E += l->intensity * l->color[c] * fmax(ndl, 0.0);
        }
        expect[c] = base[c] * E;
    }
    for (int mi = 0; mi < 3; ++mi) {
        m->lighting = MODES[mi];
        nacre_image img;
        if (!rt_render(ctx, m, plane, 128, 128, NACRE_PATH_AUTO, &f, &img, NULL)) {
            CHECK(0);
            continue;
        }
        size_t covered = 0, bad = 0;
        double worst = 0;
        for (size_t i = 0; i < (size_t)img.width * img.height; ++i) {
            const float *p = img.rgba + 4 * i;
            if (!(p[3] > 0.5f)) continue;
            covered++;
            for (int c = 0; c < 3; ++c) {
                double d = fabs(p[c] - expect[c]), tol = A_REL_TOL * expect[c] + A_ABS_TOL;
                if (!(d <= tol)) {
                    if (bad++ < 3)
                        fprintf(stderr, "  pixel %zu channel %d: %.6f, expected %.6f\n", i, c, p[c], expect[c]);
                }
                if (!(d <= worst)) worst = d;
            }
        }
        printf("(a) %-14s covered %zu of %d px, expected (%.5f %.5f %.5f), max abs err %.2e, %zu channels out of tol\n",
               rt_mode_name(MODES[mi]), covered, img.width * img.height, expect[0], expect[1], expect[2], worst, bad);
        CHECK_MSG(covered > (size_t)(img.width * img.height) / 2, "head-on plane covers only %zu px", covered);
        CHECK_MSG(bad == 0, "%s: %zu channels differ from base*(ambient + I*max(N.L,0)) by more than rel %g + abs %g",
                  rt_mode_name(MODES[mi]), bad, A_REL_TOL, A_ABS_TOL);
        nacre_image_free(&img);
    }
    nacre_material_destroy(m);
}

/* ---- (b) transparent layers at depth 0 --------------------------------------------------- */

#define B_MAX_TOL 2e-3

static void test_transparent_layers(nacre_context *ctx, const nacre_mesh *mesh)
{
    const float inner[3] = {0.2f, 0.5f, 0.3f};
    nacre_material *alone = nacre_material_create_default(1);
    memcpy(alone->layers[0].base_color, inner, sizeof inner);
    nacre_material *stack = nacre_material_create_default(4);
    for (int k = 0; k < 3; ++k) {
        nacre_layer *l = &stack->layers[k];
        l->opacity = 0;
        l->base_color[0] = 1, l->base_color[1] = 0, l->base_color[2] = 1; /* must never show */
    }
    memcpy(stack->layers[3].base_color, inner, sizeof inner);
    nacre_material *ms[2] = {alone, stack};
    for (int i = 0; i < 2; ++i) {
        ms[i]->lightmap_size = 512; /* the opaque layer alone is lit per pixel, under the clear ones from the light map */
        ms[i]->specular_strength = 0.5f; /* the outer specular must be the same in both */
        ms[i]->ambient[0] = 0.05f, ms[i]->ambient[1] = 0.06f, ms[i]->ambient[2] = 0.07f;
    }
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 25}};
    for (int mi = 0; mi < 3; ++mi) {
        nacre_image img[2];
        bool ok = true;
        for (int i = 0; i < 2; ++i) {
            ms[i]->lighting = MODES[mi];
            ok = rt_render(ctx, ms[i], mesh, 128, 128, NACRE_PATH_AUTO, &f, &img[i], NULL) && ok;
        }
        CHECK(ok);
        if (!ok) continue;
        nacre_image_diff d;
        CHECK(nacre_image_compare(&img[1], &img[0], &d, NULL) == NACRE_OK);
        rt_image_info info = rt_inspect(&img[0]);
        printf("(b) %-6s %-14s 3 clear layers + opaque vs opaque alone: max abs %.2e, rmse %.2e (covered %zu)\n",
               mesh->name, rt_mode_name(MODES[mi]), d.max_abs, d.rmse, info.covered);
        CHECK_MSG(d.max_abs <= B_MAX_TOL, "%s %s: max abs %.3g > %g", mesh->name, rt_mode_name(MODES[mi]), d.max_abs,
                  B_MAX_TOL);
        CHECK(info.covered > 1000);
        nacre_image_free(&img[0]);
        nacre_image_free(&img[1]);
    }
    nacre_material_destroy(alone);
    nacre_material_destroy(stack);
}

/* ---- (c) two textured layers against the talk's formula on the CPU ----------------------- */

#define C_SIZE 192
#define C_TEX 64
#define C_DEPTH_M 0.003
#define C_RMSE_TOL 2e-3
#define C_MAX_TOL 1.5e-2

static const double TAU = 6.283185307179586;

/* Smooth patterns, periodic over the texture so REPEAT has no seam. */
static void outer_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    p[0] = (float)(0.45 + 0.30 * sin(TAU * (3 * u + v)));
    p[1] = (float)(0.50 + 0.30 * sin(TAU * (2 * v - u) + 1.0));
    p[2] = (float)(0.40 + 0.25 * cos(TAU * (u + 2 * v)));
    p[3] = (float)(0.50 + 0.35 * sin(TAU * 2 * u) * cos(TAU * 3 * v)); /* opacity: base.a */
}

static void inner_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    p[0] = (float)(0.50 + 0.35 * sin(TAU * 7 * u + 0.5));
    p[1] = (float)(0.50 + 0.35 * sin(TAU * 7 * v + 1.5));
    p[2] = (float)(0.40 + 0.30 * sin(TAU * (5 * u + 6 * v)));
    p[3] = 1.0f;
}

typedef struct tex {
    int w, h;
    float *rgba; /* decoded: sRGB colour -> linear, alpha / 255 */
} tex;

/* The stored bytes, decoded as the GPU's R8G8B8A8_SRGB view does. */
static bool load_tex(const char *path, tex *t)
{
    uint8_t *px = NULL;
    char msg[512];
    if (nacre_io_image_load_rgba8(path, 0, 0, &px, &t->w, &t->h, msg, sizeof msg) != 0) {
        fprintf(stderr, "%s\n", msg);
        return false;
    }
    size_t n = (size_t)t->w * t->h;
    t->rgba = malloc(n * 4 * sizeof(float));
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) t->rgba[4 * i + c] = (float)nacre_srgb_decode(px[4 * i + c] / 255.0);
        t->rgba[4 * i + 3] = px[4 * i + 3] / 255.0f;
    }
    free(px);
    return true;
}

static int wrap(int i, int n) { return ((i % n) + n) % n; }

/* Bilinear, REPEAT, mip 0. */
static void bilinear(const tex *t, double u, double v, double out[4])
{
    double x = u * t->w - 0.5, y = v * t->h - 0.5;
    double fx = floor(x), fy = floor(y);
    int x0 = (int)fx, y0 = (int)fy;
    double ax = x - fx, ay = y - fy;
    for (int c = 0; c < 4; ++c) out[c] = 0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            double w = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            const float *p = t->rgba + 4 * ((size_t)wrap(y0 + j, t->h) * t->w + wrap(x0 + i, t->w));
            for (int c = 0; c < 4; ++c) out[c] += w * p[c];
        }
}

#define NACRE_P(a, b) {a, b}
static const double TAPS12[12][2] = {NACRE_POISSON_12_LIST};
#undef NACRE_P

/* The talk's PoissonFilter with its taps centred (poisson.h): centre + 12 taps at radius r (UV
 * units), equal weights. */
static void poisson(const tex *t, double u, double v, double ru, double rv, bool blur, double out[4])
{
    bilinear(t, u, v, out);
    if (!blur) return;
    for (int i = 0; i < 12; ++i) {
        double s[4];
        bilinear(t, u + TAPS12[i][0] * ru, v + TAPS12[i][1] * rv, s);
        for (int c = 0; c < 4; ++c) out[c] += s[c];
    }
    for (int c = 0; c < 4; ++c) out[c] /= 13.0;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2], o[2] = a[0] * b[1] - a[1] * b[0];
}
static void normalize3(double *v)
{
    double l = sqrt(dot3(v, v));
    v[0] /= l, v[1] /= l, v[2] /= l;
}

/* Inverse of a column-major 4x4 (cofactor expansion), in double. */
static bool invert4(const float *mf, double *inv)
{
    double m[16];
    for (int i = 0; i < 16; ++i) m[i] = mf[i];
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    double det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    if (det == 0) return false;
    for (int i = 0; i < 16; ++i) inv[i] /= det;
    return true;
}

static void unproject(const double *inv, double nx, double ny, double nz, double out[3])
{
    double in[4] = {nx, ny, nz, 1}, r[4];
    for (int row = 0; row < 4; ++row) {
        r[row] = 0;
        for (int k = 0; k < 4; ++k) r[row] += inv[k * 4 + row] * in[k];
    }
    for (int i = 0; i < 3; ++i) out[i] = r[i] / r[3];
}

/* The plane as the mesh defines it: origin P0 with uv0, dP/du, dP/dv, and its tangent frame. */
typedef struct plane_map {
    double P0[3], uv0[2], dPdu[3], dPdv[3];
    double N[3], T[3], B[3];
    double density[2]; /* metres per UV along u and v */
} plane_map;

static bool fit_plane(const nacre_mesh *mesh, plane_map *pm)
{
    /* Three far-apart vertices (UV corners) give the affine map; the rest must agree with it. */
    uint32_t ia = 0, ib = 0, ic = 0;
    for (uint32_t i = 0; i < mesh->vertex_count; ++i) {
        const float *p = mesh->vertices[i].uv, *pa = mesh->vertices[ia].uv, *pb = mesh->vertices[ib].uv,
                    *pc = mesh->vertices[ic].uv;
        if (p[0] + p[1] < pa[0] + pa[1]) ia = i;
        if (p[0] - p[1] > pb[0] - pb[1]) ib = i;
        if (p[1] - p[0] > pc[1] - pc[0]) ic = i;
    }
    const nacre_vertex *a = &mesh->vertices[ia], *b = &mesh->vertices[ib], *c = &mesh->vertices[ic];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) e1[k] = b->position[k] - a->position[k], e2[k] = c->position[k] - a->position[k];
    double du1 = b->uv[0] - a->uv[0], dv1 = b->uv[1] - a->uv[1], du2 = c->uv[0] - a->uv[0], dv2 = c->uv[1] - a->uv[1];
    double det = du1 * dv2 - du2 * dv1;
    if (fabs(det) < 0.25) return false;
    for (int k = 0; k < 3; ++k) {
        pm->P0[k] = a->position[k];
        pm->dPdu[k] = (e1[k] * dv2 - e2[k] * dv1) / det;
        pm->dPdv[k] = (e2[k] * du1 - e1[k] * du2) / det;
        pm->N[k] = a->normal[k];
        pm->T[k] = a->tangent[k];
    }
    pm->uv0[0] = a->uv[0], pm->uv0[1] = a->uv[1];
    cross3(pm->N, pm->T, pm->B);
    for (int k = 0; k < 3; ++k) pm->B[k] *= a->tangent[3];
    pm->density[0] = sqrt(dot3(pm->dPdu, pm->dPdu));
    pm->density[1] = sqrt(dot3(pm->dPdv, pm->dPdv));
    /* Every vertex must lie on the map (the plane really is affine in UV). */
    double worst = 0;
    for (uint32_t i = 0; i < mesh->vertex_count; ++i) {
        const nacre_vertex *v = &mesh->vertices[i];
        for (int k = 0; k < 3; ++k) {
            double p = pm->P0[k] + (v->uv[0] - pm->uv0[0]) * pm->dPdu[k] + (v->uv[1] - pm->uv0[1]) * pm->dPdv[k];
            worst = fmax(worst, fabs(p - v->position[k]));
        }
    }
    CHECK_MSG(worst < 1e-5, "plane vertices are off the fitted UV map by %.3g m", worst);
    CHECK_NEAR(pm->density[0], a->uv_density[0], 1e-4);
    CHECK_NEAR(pm->density[1], a->uv_density[1], 1e-4);
    return true;
}

/* UV of a world point on the plane (least squares in the plane, exact for points on it). */
static void plane_uv(const plane_map *pm, const double X[3], double uv[2])
{
    double d[3] = {X[0] - pm->P0[0], X[1] - pm->P0[1], X[2] - pm->P0[2]};
    double a = dot3(pm->dPdu, pm->dPdu), b = dot3(pm->dPdu, pm->dPdv), c = dot3(pm->dPdv, pm->dPdv);
    double x = dot3(pm->dPdu, d), y = dot3(pm->dPdv, d), det = a * c - b * b;
    uv[0] = pm->uv0[0] + (c * x - b * y) / det;
    uv[1] = pm->uv0[1] + (a * y - b * x) / det;
}

/* Per-pixel geometry of the CPU ray cast. */
typedef struct ray_hit {
    bool inside;
    double P[3], uv[2], V[3]; /* V: unit vector to the eye, world */
} ray_hit;

enum parallax_kind {
    /* docs/technique.md: uv' = uv + s * (R.x / rho_u, -R.y / rho_v), R in nacre's tangent frame
     * (T along +u, B = w N x T along -v, hence the minus). */
    PARALLAX_FORMULA,
    PARALLAX_RAY,      /* the view ray continued to depth d, mapped back through the mesh's UVs */
    PARALLAX_MIRRORED, /* sensitivity check: uv + s * R.xy / rho, the v offset mirrored */
    PARALLAX_NONE      /* sensitivity check: no parallax */
};

typedef struct ref_opts {
    enum parallax_kind parallax;
    bool blur;    /* inner Poisson blur */
    bool ndotv;   /* t = (1 - alpha) * N.V, else (1 - alpha) */
} ref_opts;

static void reference_pixel(const plane_map *pm, const ray_hit *h, const tex *outer, const tex *inner, double E[3],
                            ref_opts o, double out[3], double *blur_texels)
{
    double Vt[3] = {dot3(h->V, pm->T), dot3(h->V, pm->B), dot3(h->V, pm->N)};
    /* R = reflect(-V, n) with n = (0,0,1): (-V.x, -V.y, V.z); the talk's T negates R.z. */
    double R[3] = {-Vt[0], -Vt[1], Vt[2]};
    double cz = fmax(R[2], 0.05);
    double s = C_DEPTH_M / cz;
    double uvi[2] = {h->uv[0], h->uv[1]};
    if (o.parallax == PARALLAX_FORMULA || o.parallax == PARALLAX_MIRRORED) {
        uvi[0] += s * R[0] / pm->density[0];
        uvi[1] += (o.parallax == PARALLAX_FORMULA ? -1 : 1) * s * R[1] / pm->density[1];
    } else if (o.parallax == PARALLAX_RAY) {
        double X[3];
        for (int k = 0; k < 3; ++k) X[k] = h->P[k] - h->V[k] * s + pm->N[k] * C_DEPTH_M; /* back onto the plane */
        plane_uv(pm, X, uvi);
    }
    double ru = s / pm->density[0], rv = s / pm->density[1];
    if (blur_texels) *blur_texels = fmax(ru * inner->w, rv * inner->h);
    double ob[4], ib[4];
    bilinear(outer, h->uv[0], h->uv[1], ob);
    poisson(inner, uvi[0], uvi[1], ru, rv, o.blur, ib);
    double alpha = fmin(fmax(ob[3], 0), 1);
    double mu = fmin(fmax(Vt[2], 1e-6), 1);
    double t = (1 - alpha) * (o.ndotv ? mu : 1);
    for (int c = 0; c < 3; ++c) out[c] = (1 - t) * ob[c] * E[c] + t * ib[c] * E[c];
}

typedef struct cmp_result {
    double rmse, max_abs;
    size_t n;
} cmp_result;

static cmp_result compare_ref(const nacre_image *img, const ray_hit *hits, const bool *interior, const plane_map *pm,
                              const tex *outer, const tex *inner, double E[3], ref_opts o, double *max_blur)
{
    cmp_result r = {0};
    double sum = 0;
    if (max_blur) *max_blur = 0;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            size_t i = (size_t)y * img->width + x;
            if (!interior[i]) continue;
            double ref[3], bt;
            reference_pixel(pm, &hits[i], outer, inner, E, o, ref, &bt);
            if (max_blur && bt > *max_blur) *max_blur = bt;
            for (int c = 0; c < 3; ++c) {
                double d = img->rgba[4 * i + c] - ref[c];
                if (!isfinite(d)) d = INFINITY;
                sum += d * d;
                r.max_abs = fmax(r.max_abs, fabs(d));
            }
            r.n++;
        }
    r.rmse = r.n ? sqrt(sum / (3.0 * r.n)) : INFINITY;
    return r;
}

static void test_two_layer_formula(nacre_context *ctx, const nacre_mesh *plane)
{
    char outer_path[2048], inner_path[2048];
    rt_scratch(outer_path, sizeof outer_path, "known_outer.png");
    rt_scratch(inner_path, sizeof inner_path, "known_inner.png");
    CHECK(rt_write_texture(outer_path, C_TEX, C_TEX, false, outer_texel, NULL));
    CHECK(rt_write_texture(inner_path, C_TEX, C_TEX, false, inner_texel, NULL));
    tex outer = {0}, inner = {0};
    if (!load_tex(outer_path, &outer) || !load_tex(inner_path, &inner)) {
        CHECK(0);
        return;
    }
    plane_map pm;
    if (!fit_plane(plane, &pm)) {
        CHECK_MSG(0, "cannot fit the plane's UV map");
        return;
    }

    nacre_material *m = nacre_material_create_default(2);
    m->specular_strength = 0;
    m->interlayer_shadowing = false;
    m->lightmap_size = 128;
    m->taps = 12;
    const float amb[3] = {0.10f, 0.08f, 0.06f};
    memcpy(m->ambient, amb, sizeof amb);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = rt_strdup(outer_path);
    m->layers[0].opacity_source = NACRE_SOURCE_BASE_ALPHA;
    m->layers[0].opacity = 1;
    m->layers[1].base_source = NACRE_SOURCE_MAP;
    m->layers[1].base_path = rt_strdup(inner_path);
    m->layers[1].depth_m = (float)C_DEPTH_M;

    nacre_frame_desc f = {.camera = {.yaw_deg = 25, .pitch_deg = 20}, .light_count = 1};
    f.lights[0] = rt_dir_light(-30, 50, 1.2f, 1.0f, 0.95f, 0.9f);
    double ndl = fmax(dot3(pm.N, (double[3]){f.lights[0].direction[0], f.lights[0].direction[1], f.lights[0].direction[2]}), 0);
    double E[3];
    for (int c = 0; c < 3; ++c) E[c] = amb[c] + f.lights[0].intensity * f.lights[0].color[c] * ndl;

    /* Cast a ray through every pixel centre of the renderer's own camera. */
    const int W = C_SIZE, H = C_SIZE;
    float vp[16], eyef[3];
    nacre_camera_eval(&f.camera, plane->bounds_min, plane->bounds_max, W, H, vp, eyef);
    double inv[16], eye[3] = {eyef[0], eyef[1], eyef[2]};
    CHECK(invert4(vp, inv));
    ray_hit *hits = calloc((size_t)W * H, sizeof *hits);
    bool *interior = calloc((size_t)W * H, sizeof *interior);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            ray_hit *h = &hits[(size_t)y * W + x];
            double nx = (x + 0.5) / W * 2 - 1, ny = (y + 0.5) / H * 2 - 1, a[3], b[3], d[3], q[3];
            unproject(inv, nx, ny, 0, a);
            unproject(inv, nx, ny, 1, b);
            for (int k = 0; k < 3; ++k) d[k] = b[k] - a[k], q[k] = pm.P0[k] - a[k];
            double den = dot3(d, pm.N);
            if (fabs(den) < 1e-12) continue;
            double t = dot3(q, pm.N) / den;
            for (int k = 0; k < 3; ++k) h->P[k] = a[k] + t * d[k], h->V[k] = eye[k] - h->P[k];
            normalize3(h->V);
            plane_uv(&pm, h->P, h->uv);
            h->inside = h->uv[0] >= 0 && h->uv[0] <= 1 && h->uv[1] >= 0 && h->uv[1] <= 1 && dot3(h->V, pm.N) > 0;
        }
    /* Interior: this pixel and everything within 2 px hit the plane; the largest UV step between
     * neighbouring pixels is the footprint the shader picks its mip from. */
    double max_fp = 0;
    size_t n_interior = 0;
    for (int y = 2; y < H - 2; ++y)
        for (int x = 2; x < W - 2; ++x) {
            bool in = true;
            for (int dy = -2; dy <= 2 && in; ++dy)
                for (int dx = -2; dx <= 2 && in; ++dx) in = hits[(size_t)(y + dy) * W + x + dx].inside;
            if (!in) continue;
            interior[(size_t)y * W + x] = true;
            n_interior++;
            const ray_hit *h = &hits[(size_t)y * W + x], *hx = h + 1, *hy = h + W;
            double fx = hypot(hx->uv[0] - h->uv[0], hx->uv[1] - h->uv[1]);
            double fy = hypot(hy->uv[0] - h->uv[0], hy->uv[1] - h->uv[1]);
            max_fp = fmax(max_fp, fmax(fx, fy));
        }
    printf("(c) plane at yaw 25 pitch 20, %dx%d: %zu interior px, pixel footprint up to %.2f texels\n", W, H,
           n_interior, max_fp * C_TEX);
    CHECK(n_interior > (size_t)(W * H) / 4);
    /* Preconditions of the reference: mip level 0 everywhere. */
    CHECK_MSG(max_fp * C_TEX < 1.0, "pixel footprint %.2f texels selects a coarser mip", max_fp * C_TEX);

    for (int mi = 0; mi < 3; ++mi) {
        m->lighting = MODES[mi];
        nacre_image img;
        if (!rt_render(ctx, m, plane, W, H, NACRE_PATH_AUTO, &f, &img, NULL)) {
            CHECK(0);
            continue;
        }
        /* The CPU silhouette must be the rasterizer's. */
        size_t mismatch = 0;
        for (size_t i = 0; i < (size_t)W * H; ++i)
            if (interior[i] && !(img.rgba[4 * i + 3] > 0.5f)) mismatch++;
        CHECK_MSG(mismatch == 0, "%zu interior pixels are not covered on the GPU", mismatch);

        double max_blur;
        cmp_result formula = compare_ref(&img, hits, interior, &pm, &outer, &inner, E,
                                         (ref_opts){PARALLAX_FORMULA, true, true}, &max_blur);
        cmp_result ray = compare_ref(&img, hits, interior, &pm, &outer, &inner, E, (ref_opts){PARALLAX_RAY, true, true}, NULL);
        cmp_result mirrored = compare_ref(&img, hits, interior, &pm, &outer, &inner, E,
                                          (ref_opts){PARALLAX_MIRRORED, true, true}, NULL);
        cmp_result nopar = compare_ref(&img, hits, interior, &pm, &outer, &inner, E, (ref_opts){PARALLAX_NONE, true, true}, NULL);
        cmp_result noblur = compare_ref(&img, hits, interior, &pm, &outer, &inner, E, (ref_opts){PARALLAX_RAY, false, true}, NULL);
        cmp_result nondv = compare_ref(&img, hits, interior, &pm, &outer, &inner, E, (ref_opts){PARALLAX_RAY, true, false}, NULL);
        double spacing = 2.0 * max_blur / sqrt(13.0);
        printf("(c) %-14s vs CPU formula uv + s*(R.x/rho_u, -R.y/rho_v): rmse %.2e, max %.2e over %zu px"
               " (tol rmse %.0e, max %.1e)\n",
               rt_mode_name(MODES[mi]), formula.rmse, formula.max_abs, formula.n, C_RMSE_TOL, C_MAX_TOL);
        printf("    vs CPU view ray continued to depth %.1f mm: rmse %.2e, max %.2e\n", C_DEPTH_M * 1e3, ray.rmse,
               ray.max_abs);
        printf("    sensitivity (each must miss): v parallax mirrored rmse %.2e, no parallax %.2e, no inner blur %.2e,"
               " no N.V in t %.2e; blur radius up to %.2f texels, tap spacing %.2f\n",
               mirrored.rmse, nopar.rmse, noblur.rmse, nondv.rmse, max_blur, spacing);
        CHECK_MSG(spacing < 1.0, "Poisson tap spacing %.2f texels selects a coarser mip", spacing);
        CHECK_MSG(formula.rmse < C_RMSE_TOL && formula.max_abs < C_MAX_TOL,
                  "%s: GPU differs from the two-layer formula: rmse %.3g (tol %g), max %.3g (tol %g)",
                  rt_mode_name(MODES[mi]), formula.rmse, C_RMSE_TOL, formula.max_abs, C_MAX_TOL);
        CHECK_MSG(ray.rmse < C_RMSE_TOL && ray.max_abs < C_MAX_TOL,
                  "%s: GPU differs from the view ray continued into the material: rmse %.3g, max %.3g",
                  rt_mode_name(MODES[mi]), ray.rmse, ray.max_abs);
        if (mirrored.rmse < C_RMSE_TOL)
            fprintf(stderr, "    DIAGNOSIS: the GPU offsets the inner UV by +s*R.y/rho_v along v, but the bitangent\n"
                            "    B = w*cross(N,T) points along -v (nacre/mesh.h), so the vertical parallax is mirrored\n");
        /* The comparison must be able to see each term of the model. */
        CHECK_MSG(mirrored.rmse > 2 * C_RMSE_TOL, "v parallax term too weak to test (%.3g)", mirrored.rmse);
        CHECK_MSG(nopar.rmse > 2 * C_RMSE_TOL, "parallax term too weak to test (%.3g)", nopar.rmse);
        CHECK_MSG(noblur.rmse > 2 * C_RMSE_TOL, "blur term too weak to test (%.3g)", noblur.rmse);
        CHECK_MSG(nondv.rmse > 2 * C_RMSE_TOL, "N.V term too weak to test (%.3g)", nondv.rmse);
        if (!(formula.rmse < C_RMSE_TOL)) {
            char path[2048];
            rt_scratch(path, sizeof path, "known_two_layer_gpu.exr");
            nacre_image_write(path, &img, NULL);
            fprintf(stderr, "    GPU image written to %s\n", path);
        }
        nacre_image_free(&img);
    }
    free(hits);
    free(interior);
    free(outer.rgba);
    free(inner.rgba);
    nacre_material_destroy(m);
}

/* (x) The light loops are unrolled to the frame's light count (NACRE_SC_LIGHTS), so one
 * renderer must follow a count that changes between frames: each frame equals a fresh
 * renderer's image of the same frame, and the extra lights show. */
static double max_diff(const nacre_image *a, const nacre_image *b)
{
    double worst = 0;
    for (size_t i = 0; i < (size_t)a->width * a->height * 4; ++i) {
        double d = fabs((double)a->rgba[i] - b->rgba[i]);
        if (!(d <= worst)) worst = d;
    }
    return worst;
}

static void test_light_count_changes(nacre_context *ctx, const nacre_mesh *sphere)
{
    nacre_material *m = nacre_material_create_default(2);
    m->layers[1].depth_m = 1e-3f;
    m->layers[0].opacity = 0.4f;
    m->specular_strength = 0.5f;
    m->lightmap_size = 64;
    const int counts[] = {1, 3, 1, 4, 2};
    for (int mi = 0; mi < 3; ++mi) {
        m->lighting = MODES[mi];
        nacre_renderer *r = NULL;
        nacre_error err = {0};
        CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = sphere, .width = 48, .height = 48},
                                    &r, &err) == NACRE_OK);
        if (!r) continue;
        nacre_image first = {0};
        for (size_t c = 0; c < sizeof counts / sizeof *counts; ++c) {
            nacre_frame_desc f = {.camera = {.yaw_deg = 10, .pitch_deg = 10}, .light_count = counts[c]};
            for (int i = 0; i < counts[c]; ++i) f.lights[i] = rt_dir_light(40.0f + 70.0f * i, 30, 1, 1, 0.9f - 0.2f * i, 0.7f);
            nacre_image got = {0}, want = {0};
            CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK);
            CHECK(nacre_renderer_read_image(r, &got, &err) == NACRE_OK);
            if (rt_render(ctx, m, sphere, 48, 48, NACRE_PATH_AUTO, &f, &want, NULL) && got.rgba) {
                double d = max_diff(&got, &want);
                CHECK_MSG(d == 0, "%s: frame %zu with %d lights differs from a fresh renderer by %.3g",
                          rt_mode_name(MODES[mi]), c, counts[c], d);
                if (c == 0) first = got, got.rgba = NULL;
                else if (counts[c] != 1 && first.rgba)
                    CHECK_MSG(max_diff(&got, &first) > 1e-3, "%s: %d lights look like 1", rt_mode_name(MODES[mi]), counts[c]);
            }
            nacre_image_free(&got);
            nacre_image_free(&want);
        }
        bool saw = false;
        const nacre_stats *s = nacre_renderer_stats(r);
        for (uint32_t i = 0; i < s->pipeline_count; ++i) saw |= strstr(s->pipelines[i], "lights=4") != NULL;
        CHECK_MSG(saw, "%s: no pipeline built for 4 lights", rt_mode_name(MODES[mi]));
        printf("(x) %-14s light counts 1,3,1,4,2 on one renderer: every frame equals a fresh renderer's\n",
               rt_mode_name(MODES[mi]));
        nacre_image_free(&first);
        nacre_renderer_destroy(r);
    }
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_known");
    nacre_context *ctx = rt_context_create();
    nacre_mesh *plane = NULL, *sphere = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("sphere", &sphere, &err) == NACRE_OK);
    if (plane && sphere) {
        NT_RUN_WITH(test_constant_layer, ctx, plane);
        NT_CASE("test_transparent_layers/plane", test_transparent_layers(ctx, plane));
        NT_CASE("test_transparent_layers/sphere", test_transparent_layers(ctx, sphere));
        NT_RUN_WITH(test_two_layer_formula, ctx, plane);
        NT_RUN_WITH(test_light_count_changes, ctx, sphere);
    }
    nacre_mesh_destroy(plane);
    nacre_mesh_destroy(sphere);
    rt_context_finish(ctx);
    return nt_finish("test_render_known");
}
