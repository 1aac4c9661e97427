/* The look-dev pictures' montage (tools/lookdev/pictures.sh): images side by side in a grid. */
#ifndef NACRE_LOOKDEV_TILE_H
#define NACRE_LOOKDEV_TILE_H

#include "nacre/nacre.h"

/* The n images in rows of `columns` (left to right, top down), each centred in a cell of the
 * largest width and height, cells `gap` pixels apart and from the border, over gap_rgb (linear,
 * alpha 1); an image's own alpha is kept over the cell (colour premultiplied, as nacre's EXRs).
 * Free `out` with nacre_image_free. NACRE_ERROR_INVALID_ARGUMENT on no image, columns < 1,
 * gap < 0 or a montage over 16384 pixels a side. */
nacre_result lookdev_tile(const nacre_image *in, int n, int columns, int gap, const float gap_rgb[3], nacre_image *out,
                          nacre_error *err);

/* The environment behind img's transparent pixels, as nacre render --background env puts it
 * (nacre_image_background), seen by the camera nacre render uses for `mesh` at view (yaw,
 * pitch, distance: 0 fits the mesh) and img's size. */
nacre_result lookdev_env_behind(nacre_image *img, const nacre_image *env, float intensity, float rotation_deg,
                                const nacre_mesh *mesh, const float view[3], nacre_error *err);

#endif
