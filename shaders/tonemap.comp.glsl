#version 450
#extension GL_GOOGLE_include_directive : require
// The viewer's display transform (tools/view/tone_pass.c): exposure, then the tone map of
// nacre/tonemap.h, in place on a copy of the engine's linear image before the blit encodes it
// as sRGB. Per pixel as nacre_image_tonemap (engine/image/image_display.c) does for a PNG:
// the same operators, and an edge's colour (premultiplied by coverage) mapped as the surface's.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform image2D img;
layout(push_constant) uniform Tone {
    float scale;  // 2^EV
    int op;       // NACRE_TM_*
} tone;

#define NACRE_TM_REAL float
#include "nacre/tonemap.h"

void main()
{
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(img)))) return;
    vec4 v = imageLoad(img, p);
    float a = v.a;
    float unmul = a > 0.0 && a < 1.0 ? 1.0 / a : 1.0;
    float c[3];
    for (int i = 0; i < 3; ++i) {
        float x = v[i] * tone.scale * unmul;
        c[i] = isnan(x) ? 0.0 : isinf(x) ? (x > 0.0 ? 1e30 : 0.0) : max(x, 0.0);
    }
    nacre_tm_apply(tone.op, c);
    float k = unmul != 1.0 ? a : 1.0;
    imageStore(img, p, vec4(c[0] * k, c[1] * k, c[2] * k, a));
}
