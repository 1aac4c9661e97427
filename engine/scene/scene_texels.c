/* scene_texels.c - light-map sizes from texel density and a per-picture texel budget. The
 * density alone gives a 3 m asset 2048^2 light maps (15-40 s to a first picture); the budget
 * ties the texels to what the picture can show: the light maps of the objects at the default
 * density hold together at most NACRE_SCENE_TEXELS_PER_PIXEL texels per output pixel, about the
 * screen's detail in the default view (the camera frames them all, and a texel then lands on
 * a pixel or less). */
#include <math.h>
#include <stdlib.h>

#include "mesh_build.h"
#include "nacre/material.h"
#include "nacre/scene.h"

int nacre_lightmap_side(double area_m2, double density)
{
    double side = sqrt(area_m2 > 0 ? area_m2 : 0) * density;
    double p = side > 0 ? round(log2(side)) : 0;
    return (int)fmin(fmax(exp2(p), NACRE_SCENE_LIGHTMAP_MIN), NACRE_SCENE_LIGHTMAP_MAX);
}

/* Sides for `n` areas at one density, lowered by 2^(1/4) a step until their texels fit
 * `budget` or every side is at the minimum. Returns the density used. */
static double fit(const double *area, int n, double density, double budget, int *side)
{
    for (int step = 0; step < 64; ++step) {
        double texels = 0;
        bool lower = false;
        for (int i = 0; i < n; ++i) {
            side[i] = nacre_lightmap_side(area[i], density);
            texels += (double)side[i] * side[i];
            lower |= side[i] > NACRE_SCENE_LIGHTMAP_MIN;
        }
        if (texels <= budget || !lower) break;
        density *= 0.8408964152537145; /* 2^(-1/4) */
    }
    return density;
}

static double budget_of(int width, int height)
{
    return NACRE_SCENE_TEXELS_PER_PIXEL * (double)(width > 0 ? width : 1) * (double)(height > 0 ? height : 1);
}

int nacre_mesh_lightmap_size(const nacre_mesh *m, int width, int height)
{
    double area = nacre_mesh_area(m);
    int side = NACRE_SCENE_LIGHTMAP_MIN;
    fit(&area, 1, NACRE_SCENE_TEXEL_DENSITY, budget_of(width, height), &side);
    return side;
}

float nacre_scene_fit_lightmaps(nacre_scene *s, int width, int height)
{
    double *area = malloc(sizeof *area * (s->object_count ? s->object_count : 1));
    int *side = malloc(sizeof *side * (s->object_count ? s->object_count : 1));
    int *which = malloc(sizeof *which * (s->object_count ? s->object_count : 1));
    double density = NACRE_SCENE_TEXEL_DENSITY;
    if (!area || !side || !which) goto done; /* out of memory: the sizes stay as loaded */
    int n = 0;
    for (uint32_t i = 0; i < s->object_count; ++i) {
        const nacre_scene_object *o = &s->objects[i];
        if (!o->texel_budget || !nacre_material_uses_lightmaps(o->material)) continue;
        which[n] = (int)i;
        area[n++] = nacre_mesh_area(o->mesh);
    }
    density = fit(area, n, NACRE_SCENE_TEXEL_DENSITY, budget_of(width, height), side);
    for (int k = 0; k < n; ++k) {
        nacre_scene_object *o = &s->objects[which[k]];
        o->texel_density = (float)density;
        o->material->lightmap_size = side[k];
    }
done:
    free(area);
    free(side);
    free(which);
    return (float)density;
}
