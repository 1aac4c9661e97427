/* scene_footprint.c - how many light-map texels a screen pixel covers in a view (issue 21
 * point 2: the lighting detail against the screen's). The view is rasterized on the CPU (a depth
 * buffer of triangle ids at pixel centres, as the GPU's G-buffer has them); for each pixel whose
 * nearest surface has light maps, the rays through its centre and one pixel right and one down
 * meet that triangle's plane, and their light-map UVs give J, the 2x2 change of light-map UV per
 * pixel step. sqrt(|det J|) x the light-map side is the footprint as a length: the side of the
 * square of texels that the pixel's footprint covers. Linear in the side, so one pass at side 1
 * gives the side any target needs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/material.h"
#include "nacre/util.h"
#include "scene_footprint.h"
#include "scene_internal.h"

/* The light-map UV where the ray through pixel point (x, y) meets the plane of triangle abc. */
static bool plane_uv(const double inv[16], int w, int h, double x, double y, const nacre_vertex *a,
                     const nacre_vertex *b, const nacre_vertex *c, double uv[2])
{
    double nx = 2.0 * x / w - 1.0, ny = 2.0 * y / h - 1.0, o[3], f[3], d[3], e1[3], e2[3], n[3], ao[3];
    if (!scene_unproject(inv, nx, ny, 0.0, o) || !scene_unproject(inv, nx, ny, 1.0, f)) return false;
    for (int k = 0; k < 3; k++)
        d[k] = f[k] - o[k], e1[k] = (double)b->position[k] - a->position[k],
        e2[k] = (double)c->position[k] - a->position[k], ao[k] = a->position[k] - o[k];
    n[0] = e1[1] * e2[2] - e1[2] * e2[1], n[1] = e1[2] * e2[0] - e1[0] * e2[2], n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (!(fabs(nd) > 1e-300)) return false;
    double t = (n[0] * ao[0] + n[1] * ao[1] + n[2] * ao[2]) / nd, p[3];
    for (int k = 0; k < 3; k++) p[k] = o[k] + t * d[k] - a->position[k];
    double d00 = 0, d01 = 0, d11 = 0, d20 = 0, d21 = 0;
    for (int k = 0; k < 3; k++)
        d00 += e1[k] * e1[k], d01 += e1[k] * e2[k], d11 += e2[k] * e2[k], d20 += p[k] * e1[k], d21 += p[k] * e2[k];
    double den = d00 * d11 - d01 * d01;
    if (!(fabs(den) > 1e-300)) return false;
    double v = (d11 * d20 - d01 * d21) / den, s = (d00 * d21 - d01 * d20) / den, u = 1.0 - v - s;
    for (int k = 0; k < 2; k++) uv[k] = u * a->lm_uv[k] + v * b->lm_uv[k] + s * c->lm_uv[k];
    return true;
}

typedef struct raster {
    float *depth;
    int32_t *part;
    uint32_t *tri;
} raster;

/* Depth-tests triangle f of part i into r at pixel centres; both faces count. */
static void raster_tri(raster *r, const float vp[16], int w, int h, const nacre_mesh *m, int32_t i, uint32_t f)
{
    double sx[3], sy[3], sz[3];
    for (int k = 0; k < 3; k++) {
        const float *p = m->vertices[m->indices[f + (uint32_t)k]].position;
        double c[4];
        for (int row = 0; row < 4; row++)
            c[row] = (double)vp[row] * p[0] + (double)vp[4 + row] * p[1] + (double)vp[8 + row] * p[2] + vp[12 + row];
        if (!(c[3] > 1e-12)) return; /* reaching behind the eye: left out (the default view has none) */
        sx[k] = (c[0] / c[3] + 1.0) * 0.5 * w, sy[k] = (c[1] / c[3] + 1.0) * 0.5 * h, sz[k] = c[2] / c[3];
        if (!isfinite(sx[k]) || !isfinite(sy[k]) || !isfinite(sz[k])) return;
    }
    double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
    if (!(fabs(area) > 1e-20)) return;
    /* The pixel box, clamped before the casts (an off-screen vertex may lie far outside). */
    double bx0 = floor(fmin(sx[0], fmin(sx[1], sx[2]))), bx1 = ceil(fmax(sx[0], fmax(sx[1], sx[2])));
    double by0 = floor(fmin(sy[0], fmin(sy[1], sy[2]))), by1 = ceil(fmax(sy[0], fmax(sy[1], sy[2])));
    if (bx1 < 0 || by1 < 0 || bx0 > w - 1 || by0 > h - 1) return;
    int x0 = (int)fmax(0, bx0), x1 = (int)fmin(w - 1, bx1), y0 = (int)fmax(0, by0), y1 = (int)fmin(h - 1, by1);
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            double px = x + 0.5, py = y + 0.5, b[3];
            for (int k = 0; k < 3; k++) {
                int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
                b[k] = ((sx[k2] - sx[k1]) * (py - sy[k1]) - (sy[k2] - sy[k1]) * (px - sx[k1])) / area;
            }
            if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
            float z = (float)(b[0] * sz[0] + b[1] * sz[1] + b[2] * sz[2]);
            size_t at = (size_t)y * (size_t)w + (size_t)x;
            if (z < 0 || z > 1 || z >= r->depth[at]) continue;
            r->depth[at] = z, r->part[at] = i, r->tri[at] = f;
        }
}

nacre_result scene_footprint_pixels(const scene_footprint_part *parts, uint32_t count, const float bmin[3],
                                    const float bmax[3], const nacre_camera *cam, int width, int height,
                                    scene_footprint_pixel **out, size_t *out_count)
{
    *out = NULL, *out_count = 0;
    if (width <= 0 || height <= 0) return NACRE_ERROR_INVALID_ARGUMENT;
    size_t n = (size_t)width * (size_t)height;
    raster r = {malloc(n * sizeof *r.depth), malloc(n * sizeof *r.part), malloc(n * sizeof *r.tri)};
    scene_footprint_pixel *px = NULL;
    nacre_result res = NACRE_ERROR_OUT_OF_MEMORY;
    if (!r.depth || !r.part || !r.tri) goto done;
    for (size_t k = 0; k < n; k++) r.depth[k] = INFINITY, r.part[k] = -1;
    float vp[16], eye[3];
    nacre_camera_eval(cam, bmin, bmax, width, height, vp, eye);
    double a[16], inv[16];
    for (int k = 0; k < 16; k++) a[k] = vp[k];
    res = NACRE_ERROR_INVALID_ARGUMENT;
    if (!nacre_mat4_invert(a, inv)) goto done;
    for (uint32_t i = 0; i < count; i++)
        for (uint32_t f = 0; f + 2 < parts[i].mesh->index_count; f += 3) raster_tri(&r, vp, width, height, parts[i].mesh, (int32_t)i, f);
    size_t m = 0;
    for (size_t k = 0; k < n; k++) m += r.part[k] >= 0 && parts[r.part[k]].lightmaps;
    res = NACRE_ERROR_OUT_OF_MEMORY;
    if (!(px = malloc((m ? m : 1) * sizeof *px))) goto done;
    m = 0;
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            size_t at = (size_t)y * (size_t)width + (size_t)x;
            if (r.part[at] < 0 || !parts[r.part[at]].lightmaps) continue;
            const nacre_mesh *mesh = parts[r.part[at]].mesh;
            const nacre_vertex *va = &mesh->vertices[mesh->indices[r.tri[at]]];
            const nacre_vertex *vb = &mesh->vertices[mesh->indices[r.tri[at] + 1]];
            const nacre_vertex *vc = &mesh->vertices[mesh->indices[r.tri[at] + 2]];
            double c[2], dx[2], dy[2];
            if (!plane_uv(inv, width, height, x + 0.5, y + 0.5, va, vb, vc, c) ||
                !plane_uv(inv, width, height, x + 1.5, y + 0.5, va, vb, vc, dx) ||
                !plane_uv(inv, width, height, x + 0.5, y + 1.5, va, vb, vc, dy))
                continue;
            /* J = [dx - c, dy - c]; its singular values from J^T J. */
            double j00 = dx[0] - c[0], j10 = dx[1] - c[1], j01 = dy[0] - c[0], j11 = dy[1] - c[1];
            double det = fabs(j00 * j11 - j01 * j10);
            if (!isfinite(det)) continue;
            double t = j00 * j00 + j10 * j10 + j01 * j01 + j11 * j11;
            double smin2 = 0.5 * (t - sqrt(fmax(t * t - 4.0 * det * det, 0.0)));
            px[m++] = (scene_footprint_pixel){.part = (uint32_t)r.part[at], .length = (float)sqrt(det),
                                              .min_axis = (float)sqrt(fmax(smin2, 0.0))};
        }
    *out = px, *out_count = m, px = NULL;
    res = NACRE_OK;
done:
    free(r.depth);
    free(r.part);
    free(r.tri);
    free(px);
    return res;
}

static int by_value(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

float scene_footprint_quantile(float *v, size_t n, double q)
{
    if (!n) return 0;
    qsort(v, n, sizeof *v, by_value);
    size_t k = (size_t)fmin((double)(n - 1), floor(q * (double)n));
    return v[k];
}

nacre_result scene_footprint_measure(const scene_footprint_part *parts, uint32_t count, const float bmin[3],
                                     const float bmax[3], const nacre_camera *cam, int width, int height,
                                     nacre_texel_footprint *out)
{
    memset(out, 0, sizeof *out);
    scene_footprint_pixel *px = NULL;
    size_t n = 0;
    nacre_result res = scene_footprint_pixels(parts, count, bmin, bmax, cam, width, height, &px, &n);
    float *v = res == NACRE_OK ? malloc((n ? n : 1) * sizeof *v) : NULL;
    if (res == NACRE_OK && !v) res = NACRE_ERROR_OUT_OF_MEMORY;
    if (res == NACRE_OK) {
        for (size_t k = 0; k < n; k++) v[k] = px[k].length * (float)parts[px[k].part].side;
        out->pixels = (uint32_t)n;
        out->p10 = scene_footprint_quantile(v, n, 0.1);
        out->median = scene_footprint_quantile(v, n, 0.5);
        out->p90 = scene_footprint_quantile(v, n, 0.9);
        for (size_t k = 0; k < n; k++) v[k] = px[k].min_axis * (float)parts[px[k].part].side;
        out->min_axis_median = scene_footprint_quantile(v, n, 0.5);
    }
    free(v);
    free(px);
    return res;
}

nacre_camera nacre_default_view(void)
{
    return (nacre_camera){.yaw_deg = 0, .pitch_deg = 15};
}

nacre_result nacre_scene_texel_footprint(const nacre_scene *s, const nacre_camera *cam, int width, int height,
                                         nacre_texel_footprint *out)
{
    scene_footprint_part *parts = malloc((s->object_count ? s->object_count : 1) * sizeof *parts);
    if (!parts) return NACRE_ERROR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < s->object_count; i++) {
        const nacre_scene_object *o = &s->objects[i];
        bool lm = nacre_material_uses_lightmaps(o->material) && o->mesh->lightmap_uv != NACRE_LIGHTMAP_UV_NONE;
        parts[i] = (scene_footprint_part){.mesh = o->mesh, .side = o->material->lightmap_size, .lightmaps = lm};
    }
    nacre_result res = scene_footprint_measure(parts, s->object_count, s->bounds_min, s->bounds_max, cam, width,
                                               height, out);
    free(parts);
    return res;
}

nacre_result nacre_mesh_texel_footprint(const nacre_mesh *m, int lightmap_size, const nacre_camera *cam, int width,
                                        int height, nacre_texel_footprint *out)
{
    scene_footprint_part part = {.mesh = m, .side = lightmap_size, .lightmaps = m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE};
    return scene_footprint_measure(&part, 1, m->bounds_min, m->bounds_max, cam, width, height, out);
}
