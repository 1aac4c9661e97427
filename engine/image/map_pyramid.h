/* Gaussian pyramids of 8-bit maps (material "base_blur": "pyramid", docs/technique.md 5.2),
 * built on the CPU when a material loads. Level L >= 1 is the map filtered by a Gaussian of
 * variance NACRE_PYR_PREFILTER 4^L level-0 texels^2 per axis (shaders/shared.h), the sizes
 * those of a Vulkan mip chain, the edges wrapped as the samplers repeat. Colour is filtered in
 * linear light (sRGB maps are decoded and encoded again), alpha and single-channel maps as
 * they are. */
#ifndef NACRE_MAP_PYRAMID_H
#define NACRE_MAP_PYRAMID_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bytes of levels 1 .. levels-1 of a w x h map with `channels` bytes per texel, packed. */
size_t nacre_map_pyramid_bytes(int w, int h, int channels, int levels);
/* Writes levels 1 .. levels-1 of `level0` into `out` (nacre_map_pyramid_bytes of them), level
 * after level, rows tightly packed. channels is 1 or 4; srgb: the first three of four are
 * sRGB-encoded. Returns false when out of memory. */
bool nacre_map_pyramid_build(const uint8_t *level0, int w, int h, int channels, bool srgb, int levels, uint8_t *out);

#endif
