/* scene_footprint.h - internal: light-map texels per screen pixel in a view (scene_footprint.c),
 * for nacre_scene_texel_footprint and the light-map sizes that follow the view (scene_texels.c). */
#ifndef NACRE_SCENE_FOOTPRINT_H
#define NACRE_SCENE_FOOTPRINT_H

#include <stddef.h>
#include <stdint.h>

#include "nacre/scene.h"

typedef struct scene_footprint_part {
    const nacre_mesh *mesh;
    int side;       /* its light-map side (scene_footprint_measure) */
    bool lightmaps; /* false: it only hides what lies behind it */
} scene_footprint_part;

/* One pixel whose nearest surface has light maps: light-map UV units per pixel step, as
 * sqrt(|det J|) and as J's smaller singular value (the pixel's coarsest direction). */
typedef struct scene_footprint_pixel {
    uint32_t part;
    float length, min_axis;
} scene_footprint_pixel;

/* The pixels of a width x height view by cam (framing bmin..bmax, as nacre_camera_eval does);
 * *out is malloc'ed (free it), in row order. */
nacre_result scene_footprint_pixels(const scene_footprint_part *parts, uint32_t count, const float bmin[3],
                                    const float bmax[3], const nacre_camera *cam, int width, int height,
                                    scene_footprint_pixel **out, size_t *out_count);
/* The statistics of those pixels at each part's side. */
nacre_result scene_footprint_measure(const scene_footprint_part *parts, uint32_t count, const float bmin[3],
                                     const float bmax[3], const nacre_camera *cam, int width, int height,
                                     nacre_texel_footprint *out);
/* The q-quantile (0..1, the lower sample) of v[0..n-1], which it sorts; 0 when n is 0. */
float scene_footprint_quantile(float *v, size_t n, double q);

#endif
