/* One animation channel sampled at a time (anim_sample.h). */
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "anim_sample.h"

/* The key k with times[k] <= t < times[k + 1] (t inside the keys). */
static uint32_t key_before(const nacre_io_gltf_channel *c, double t)
{
    uint32_t lo = 0, hi = c->key_count - 1;
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if ((double)c->times[mid] <= t) lo = mid;
        else hi = mid;
    }
    return lo;
}

static void normalize4(float *q)
{
    double n = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    if (n > 0)
        for (int k = 0; k < 4; k++) q[k] = (float)(q[k] / n);
    else
        q[0] = q[1] = q[2] = 0, q[3] = 1;
}

/* Value v of key k: the middle of the three CUBICSPLINE parts. */
static const float *value(const nacre_io_gltf_channel *c, uint32_t k)
{
    return c->values + (size_t)k * c->comps * (c->interpolation == NACRE_IO_INTERP_CUBICSPLINE ? 3 : 1) +
           (c->interpolation == NACRE_IO_INTERP_CUBICSPLINE ? c->comps : 0);
}

static void slerp(const float *a, const float *b, double s, float *out)
{
    double d = 0, bb[4];
    for (int k = 0; k < 4; k++) d += (double)a[k] * b[k];
    for (int k = 0; k < 4; k++) bb[k] = d < 0 ? -b[k] : b[k]; /* the shorter arc */
    d = fabs(d);
    double wa = 1 - s, wb = s;
    if (d < 0.9995) { /* nearly equal: a normalized lerp is exact to float */
        double th = acos(d), sn = sin(th);
        wa = sin((1 - s) * th) / sn, wb = sin(s * th) / sn;
    }
    for (int k = 0; k < 4; k++) out[k] = (float)(wa * a[k] + wb * bb[k]);
    normalize4(out);
}

void nacre_anim_sample(const nacre_io_gltf_channel *c, double t, float *out)
{
    const uint32_t n = c->comps, last = c->key_count - 1;
    const bool rot = c->path == NACRE_IO_PATH_ROTATION;
    if (!(t > (double)c->times[0]) || last == 0) {
        memcpy(out, value(c, 0), n * sizeof *out);
    } else if (t >= (double)c->times[last]) {
        memcpy(out, value(c, last), n * sizeof *out);
    } else {
        const uint32_t k = key_before(c, t);
        const double t0 = c->times[k], dt = (double)c->times[k + 1] - t0, s = (t - t0) / dt;
        const float *a = value(c, k), *b = value(c, k + 1);
        if (c->interpolation == NACRE_IO_INTERP_STEP) {
            memcpy(out, a, n * sizeof *out);
        } else if (c->interpolation == NACRE_IO_INTERP_LINEAR) {
            if (rot) slerp(a, b, s, out);
            else
                for (uint32_t i = 0; i < n; i++) out[i] = (float)((1 - s) * a[i] + s * b[i]);
        } else {
            /* Hermite: a's out-tangent follows a, b's in-tangent precedes b (appendix C). */
            const float *ta = a + n, *tb = b - n;
            const double s2 = s * s, s3 = s2 * s;
            const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
            for (uint32_t i = 0; i < n; i++)
                out[i] = (float)(h00 * a[i] + h10 * dt * ta[i] + h01 * b[i] + h11 * dt * tb[i]);
        }
    }
    if (rot) normalize4(out);
}
