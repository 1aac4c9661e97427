/* The light-map pyramid's levels (nacre/pyramid.h). */
#include "nacre/pyramid.h"

#include <math.h>

double nacre_pyramid_variance(int level) { return 5.0 / 12.0 * (ldexp(1.0, 2 * level) - 1.0); }

int nacre_pyramid_levels_max(int size)
{
    int l = 0;
    for (; size > 1 && size % 2 == 0; size /= 2) ++l;
    return l;
}

int nacre_pyramid_top(int size, double sigma_texels)
{
    int top = nacre_pyramid_levels_max(size);
    if (!(sigma_texels > 0)) return 0;
    double v = sigma_texels * sigma_texels;
    for (int l = 1; l < top; ++l)
        if (nacre_pyramid_variance(l) >= v) return l;
    return top;
}
