/* GLSL tap tables from poisson.h. */
#ifndef NACRE_POISSON_GLSL
#define NACRE_POISSON_GLSL
#include "poisson.h"
#define NACRE_P(a, b) vec2(a, b)
const vec2 POISSON_1[1] = vec2[1](NACRE_POISSON_1_LIST);
const vec2 POISSON_4[4] = vec2[4](NACRE_POISSON_4_LIST);
const vec2 POISSON_8[8] = vec2[8](NACRE_POISSON_8_LIST);
const vec2 POISSON_12[12] = vec2[12](NACRE_POISSON_12_LIST);
const vec2 POISSON_16[16] = vec2[16](NACRE_POISSON_16_LIST);
const vec2 POISSON_32[32] = vec2[32](NACRE_POISSON_32_LIST);
const vec2 POISSON_64[64] = vec2[64](NACRE_POISSON_64_LIST);
vec2 poisson_tap(int i)
{
    if (TAPS == 1) return POISSON_1[min(i, 0)];
    if (TAPS == 4) return POISSON_4[min(i, 3)];
    if (TAPS == 8) return POISSON_8[min(i, 7)];
    if (TAPS == 12) return POISSON_12[min(i, 11)];
    if (TAPS == 16) return POISSON_16[min(i, 15)];
    if (TAPS == 32) return POISSON_32[min(i, 31)];
    return POISSON_64[min(i, 63)];
}

#endif
