/* Shared helpers of the stability tests (tests/test_stability_*.c): render a material once and
 * check everything a frame leaves behind (the image and every light map, read back) for
 * non-finite values, image differences for the continuity bounds, the energy bound, and
 * meshes whose shading normal is tilted away from the view without moving the geometry. */
#ifndef NACRE_TEST_STABILITY_UTIL_H
#define NACRE_TEST_STABILITY_UTIL_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/nacre.h"

/* What one rendered frame held. */
typedef struct st_frame {
    nacre_image img;        /* the final image (caller frees with st_frame_free) */
    size_t nonfinite;       /* NaN/Inf channels in the image */
    size_t lm_nonfinite;    /* NaN/Inf channels over every layer's light map */
    int lm_layers;          /* light maps read back (0 outside light-map mode) */
    size_t covered;         /* pixels with alpha > 0.5 */
    double max_rgb;         /* largest covered channel */
    double lm_max;          /* largest light-map channel */
} st_frame;

typedef struct st_opts {
    int width, height;                 /* 0: 64 x 64 */
    nacre_shading_path path;
    nacre_lightmap_precision precision;
    const nacre_frame_desc *frame;     /* NULL: a white light along +Z, intensity 1 */
    bool keep_lightmaps;               /* hand the light maps back in lm (caller frees) */
    nacre_image *lm;                   /* NACRE_MAX_LAYERS entries when keep_lightmaps */
} st_opts;

/* Renders one frame of m on mesh and reads back the image and every light map. Returns false
 * (after a failed CHECK naming `label`) when the engine refuses or fails. */
bool st_render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, const st_opts *o,
               const char *label, st_frame *out);
void st_frame_free(st_frame *f);

/* Differences of two same-sized images over the pixels both cover (alpha > 0.5), RGB. */
typedef struct st_diff {
    double max_abs, rmse;
    size_t pixels;
} st_diff;
st_diff st_image_diff(const nacre_image *a, const nacre_image *b);

/* Continuity by refinement: renders the ends of [a, b] and then bisects it `levels` times, each
 * time keeping the half whose ends differ more (max |difference|). A continuous change shrinks
 * with the interval; a jump survives every bisection. Returns the ends' difference at each level
 * in diffs[0..levels] (diffs[0] is [a, b] itself); false if a render failed. */
typedef bool (*st_render_fn)(double param, void *user, st_frame *out);
bool st_bisect(st_render_fn fn, void *user, double a, double b, int levels, double *diffs);

/* The largest amount by which a covered channel exceeds `limit[c]`; <= 0 when none does. */
double st_energy_excess(const nacre_image *img, const float limit[3]);

/* The built-in plane (0.2 m, in XY, facing +Z) with every vertex normal turned by `tilt_deg`
 * about +X (towards -Y) and the tangent kept along +X, so a camera on +Z sees the shading of a
 * view `tilt_deg` from the normal over the whole image. 90 and beyond: the normal points away
 * from the viewer (below the horizon). */
nacre_mesh *st_tilted_plane(double tilt_deg);

/* Texel generators for synthetic maps (the image_fn of the tests' texture writer): a smooth
 * colour with an alpha that reaches 0 and 1, and a bump normal map. */
void st_base_texel(double u, double v, const void *user, float p[4]);
void st_bump_texel(double u, double v, const void *user, float p[4]);
/* The direction such a plane's normal has, for a light along it (fully lit). */
void st_tilted_normal(double tilt_deg, float out[3]);

/* A directional light along d, white, intensity I. */
nacre_light st_light_along(const float d[3], float intensity);

/* Copies a material (paths duplicated) so tests can edit it freely. */
nacre_material *st_material_copy(const nacre_material *m);

#endif
