/* scene_texels.c - light-map sizes: from texel density (a file's texel_density), else from the
 * picture (issue 21 point 2): each object's side is the smallest (on a quarter-octave grid) at
 * which the median pixel of the default view covers at least one light-map texel
 * (scene_footprint.c), so that the lighting is as fine as the screen and texels are not spent
 * finer than it shows. The density
 * alone gave a 3 m asset 2048^2 in any picture and the built-in sphere 0.65 texels per pixel;
 * the view sees what the picture needs. Caps: NACRE_SCENE_LIGHTMAP_MAX a side, and
 * NACRE_SCENE_LIGHTMAP_LAYER_TEXELS texels x layers over the picture (memory), reported. */
#include <math.h>
#include <stdlib.h>

#include "mesh_build.h"
#include "nacre/material.h"
#include "nacre/scene.h"
#include "scene_footprint.h"

/* The view is measured at most this many pixels along its longer side: a median needs no more,
 * and the footprint scales with the pixel size, so a larger picture's follows exactly. */
#define MEASURE_MAX 512
/* An object with fewer measured pixels than this takes the density of the others. */
#define MIN_PIXELS 64

int nacre_lightmap_side(double area_m2, double density)
{
    double side = sqrt(area_m2 > 0 ? area_m2 : 0) * density;
    double p = side > 0 ? round(log2(side)) : 0;
    return (int)fmin(fmax(exp2(p), NACRE_SCENE_LIGHTMAP_MIN), NACRE_SCENE_LIGHTMAP_MAX);
}

/* The smallest side >= want on a quarter-octave grid (2^n x 1, 1.25, 1.5 or 1.75: a multiple of
 * 2^(n-2), so at least 16 texels a step) within [MIN, MAX]; *capped when want is past MAX. A
 * power of two would overshoot by up to 2x a side, 4x the texels and their time. */
static int side_for(double want, bool *capped)
{
    if (want > NACRE_SCENE_LIGHTMAP_MAX) *capped = true;
    if (!(want > NACRE_SCENE_LIGHTMAP_MIN)) return NACRE_SCENE_LIGHTMAP_MIN;
    double step = exp2(floor(log2(want)) - 2);
    return (int)fmin(ceil(want / step - 1e-9) * step, NACRE_SCENE_LIGHTMAP_MAX);
}

/* The next side below `side` on that grid (at least MIN). */
static int side_below(int side)
{
    double below = side - 1, step = exp2(floor(log2(below)) - 2);
    return (int)fmax(floor(below / step) * step, NACRE_SCENE_LIGHTMAP_MIN);
}

typedef struct fit_part {
    scene_footprint_part fp;
    double area;
    int layers;
    bool fitted; /* its side follows the view (else it is kept, and only hides) */
} fit_part;

/* Sides for the fitted parts from the view; returns what it measured and chose. */
static nacre_lightmap_fit fit(fit_part *p, uint32_t n, const float bmin[3], const float bmax[3], const nacre_camera *cam,
                              int width, int height)
{
    nacre_lightmap_fit out = {0};
    width = width > 0 ? width : 1, height = height > 0 ? height : 1;
    double k = fmax(1.0, (double)(width > height ? width : height) / MEASURE_MAX); /* measured pixel / picture pixel */
    int mw = (int)fmax(1, round(width / k)), mh = (int)fmax(1, round(height / k));
    scene_footprint_pixel *px = NULL;
    size_t count = 0;
    float *v = NULL;
    size_t *start = calloc((size_t)n + 1, sizeof *start);
    double *need = calloc(n ? n : 1, sizeof *need);
    /* One raster of all parts; only the fitted ones' pixels are kept. */
    scene_footprint_part *fps = need && start ? calloc(n ? n : 1, sizeof *fps) : NULL;
    if (!fps) goto done;
    for (uint32_t i = 0; i < n; i++) fps[i] = p[i].fp, fps[i].lightmaps = p[i].fitted && p[i].fp.lightmaps;
    nacre_result r = scene_footprint_pixels(fps, n, bmin, bmax, cam, mw, mh, &px, &count);
    free(fps);
    if (r != NACRE_OK || !(v = malloc((count ? count : 1) * sizeof *v))) goto done;
    /* Each part's pixels together (a counting sort), in light-map UV units per picture pixel. */
    for (size_t j = 0; j < count; j++) start[px[j].part + 1]++;
    for (uint32_t i = 0; i < n; i++) start[i + 1] += start[i];
    for (size_t j = 0; j < count; j++) v[start[px[j].part]++] = px[j].length / (float)k;
    for (uint32_t i = n; i > 0; i--) start[i] = start[i - 1];
    start[0] = 0;
    /* Per part: the side at which its median pixel covers one texel. */
    double dens = 0;
    int measured = 0;
    for (uint32_t i = 0; i < n; i++) {
        size_t m = start[i + 1] - start[i];
        if (!p[i].fitted || m < MIN_PIXELS) continue;
        float med = scene_footprint_quantile(v + start[i], m, 0.5);
        if (!(med > 0)) continue;
        need[i] = 1.0 / med;
        if (p[i].area > 0) dens += log(need[i] / sqrt(p[i].area)), measured++;
    }
    /* Parts the view hardly shows: the others' density (geometric mean), else the default. */
    dens = measured ? exp(dens / measured) : NACRE_SCENE_TEXEL_DENSITY;
    for (uint32_t i = 0; i < n; i++) {
        if (!p[i].fitted) continue;
        double want = need[i] > 0 ? need[i] : sqrt(p[i].area) * dens;
        p[i].fp.side = side_for(want, &out.capped);
        if (want > out.wanted) out.wanted = (float)want;
    }
    /* Memory: lower the costliest light maps a grid step at a time until texels x layers fit. */
    for (;;) {
        double total = 0, worst = 0;
        int at = -1;
        for (uint32_t i = 0; i < n; i++) {
            if (!p[i].fp.lightmaps) continue;
            double c = (double)p[i].fp.side * p[i].fp.side * p[i].layers;
            total += c;
            if (p[i].fitted && p[i].fp.side > NACRE_SCENE_LIGHTMAP_MIN && c > worst) worst = c, at = (int)i;
        }
        if (total <= NACRE_SCENE_LIGHTMAP_LAYER_TEXELS || at < 0) break;
        p[at].fp.side = side_below(p[at].fp.side), out.capped = true;
    }
    /* What the chosen sides give: the median over the fitted parts' pixels. */
    size_t m = 0;
    for (size_t j = 0; j < count; j++)
        if (p[px[j].part].fitted) v[m++] = px[j].length / (float)k * (float)p[px[j].part].fp.side;
    out.texels_per_pixel = scene_footprint_quantile(v, m, 0.5);
    out.pixels = (uint32_t)m;
done:
    for (uint32_t i = 0; i < n; i++)
        if (p[i].fitted && p[i].fp.side > out.side) out.side = p[i].fp.side;
    free(need);
    free(start);
    free(px);
    free(v);
    return out;
}

nacre_lightmap_fit nacre_mesh_fit_lightmap(const nacre_mesh *m, int layers, int width, int height)
{
    fit_part p = {.fp = {.mesh = m, .side = NACRE_SCENE_LIGHTMAP_MIN, .lightmaps = m->lightmap_uv != NACRE_LIGHTMAP_UV_NONE},
                  .area = nacre_mesh_area(m), .layers = layers > 0 ? layers : 1, .fitted = true};
    nacre_camera cam = nacre_default_view();
    nacre_lightmap_fit f = fit(&p, 1, m->bounds_min, m->bounds_max, &cam, width, height);
    f.side = p.fp.side;
    return f;
}

nacre_lightmap_fit nacre_scene_fit_lightmaps(nacre_scene *s, int width, int height)
{
    nacre_lightmap_fit f = {0};
    fit_part *p = malloc(sizeof *p * (s->object_count ? s->object_count : 1));
    if (!p) return f; /* out of memory: the sizes stay as loaded */
    for (uint32_t i = 0; i < s->object_count; ++i) {
        const nacre_scene_object *o = &s->objects[i];
        bool lm = nacre_material_uses_lightmaps(o->material) && o->mesh->lightmap_uv != NACRE_LIGHTMAP_UV_NONE;
        p[i] = (fit_part){.fp = {.mesh = o->mesh, .side = o->material->lightmap_size, .lightmaps = lm},
                          .area = nacre_mesh_area(o->mesh), .layers = o->material->layer_count,
                          .fitted = lm && o->texel_budget};
    }
    nacre_camera cam = s->has_camera ? s->frame.camera : nacre_default_view();
    f = fit(p, s->object_count, s->bounds_min, s->bounds_max, &cam, width, height);
    for (uint32_t i = 0; i < s->object_count; ++i) {
        nacre_scene_object *o = &s->objects[i];
        if (!p[i].fitted) continue;
        o->material->lightmap_size = p[i].fp.side;
        o->texel_density = p[i].area > 0 ? (float)(p[i].fp.side / sqrt(p[i].area)) : o->texel_density;
    }
    free(p);
    return f;
}
