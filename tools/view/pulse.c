/* The heart beat of the talk's demo: a gentle two-part pulse ("lub-dub") applied as a uniform
 * scale about the mesh's centre. */
#include <math.h>

#include "pulse.h"

float view_pulse_scale(double t)
{
    const double period = 0.9, amplitude = 0.035;
    double p = fmod(t, period) / period;
    double lub = exp(-pow((p - 0.10) / 0.045, 2)), dub = 0.6 * exp(-pow((p - 0.30) / 0.055, 2));
    return (float)(1.0 + amplitude * (lub + dub));
}

void view_pulse_apply(const nacre_mesh *rest, float s, nacre_vertex *out)
{
    float c[3];
    for (int i = 0; i < 3; ++i) c[i] = 0.5f * (rest->bounds_min[i] + rest->bounds_max[i]);
    for (uint32_t v = 0; v < rest->vertex_count; ++v) {
        out[v] = rest->vertices[v];
        for (int i = 0; i < 3; ++i) out[v].position[i] = c[i] + s * (rest->vertices[v].position[i] - c[i]);
        /* A uniform scale keeps normals and tangents; metres per UV unit grow with the size. */
        out[v].uv_density[0] *= s, out[v].uv_density[1] *= s;
    }
}
