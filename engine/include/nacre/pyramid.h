/* The light-map pyramid of propagation "pyramid" (docs/technique.md 4): level L >= 1 is level
 * L-1 filtered by the 6-tap binomial [1 5 10 10 5 1] / 32 per axis (variance 5/4 of level L-1's
 * texels, a discrete Gaussian) and decimated by 2. The renderer builds the levels a step needs
 * with these; the bench's fetch model counts them the same way. Pure functions. */
#ifndef NACRE_PYRAMID_H
#define NACRE_PYRAMID_H

#ifdef __cplusplus
extern "C" {
#endif

/* Variance per axis, in level-0 texels squared, that building level L adds up to: 5/12 (4^L - 1). */
double nacre_pyramid_variance(int level);
/* The highest level exact halving of a size x size map reaches (0 for an odd size): levels of
 * an odd size would not sit on the texel grid of the level below. */
int nacre_pyramid_levels_max(int size);
/* The highest level a step of Gaussian sigma (level-0 texels, the largest over the map and the
 * channels) reads: the first whose variance covers sigma^2, or the top. 0 for sigma 0. */
int nacre_pyramid_top(int size, double sigma_texels);

#ifdef __cplusplus
}
#endif

#endif
