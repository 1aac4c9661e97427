/* The camera: an orbit about the bounds centre from yaw/pitch/distance, or placed at an eye
 * looking at a point (nacre_camera.placed). */
#include <math.h>
#include <string.h>

#include "nacre/nacre.h"

static const float DEG = 3.14159265358979f / 180.0f;

void nacre_light_direction(float yaw_deg, float pitch_deg, float out[3])
{
    float y = yaw_deg * DEG, p = pitch_deg * DEG;
    out[0] = cosf(p) * sinf(y);
    out[1] = sinf(p);
    out[2] = cosf(p) * cosf(y);
}

static void mat_mul(const float a[16], const float b[16], float out[16])
{
    float r[16];
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) {
            float s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    memcpy(out, r, sizeof r);
}

void nacre_camera_eval(const nacre_camera *cam, const float bmin[3], const float bmax[3], int width,
                       int height, float view_proj[16], float eye[3])
{
    float centre[3], radius = 0;
    for (int i = 0; i < 3; ++i) {
        centre[i] = 0.5f * (bmin[i] + bmax[i]) + cam->target[i];
        float h = 0.5f * (bmax[i] - bmin[i]);
        radius += h * h;
    }
    radius = sqrtf(radius);
    if (!(radius > 1e-6f)) radius = 1e-6f;
    float fov = (cam->fov_deg > 0 ? cam->fov_deg : 35.0f) * DEG;
    float f[3], dist;
    if (cam->placed) {
        /* From eye towards at; near and far keep the bounds in view from wherever the eye is. */
        float d[3], dl = 0, cl = 0;
        for (int i = 0; i < 3; ++i) {
            eye[i] = cam->eye[i];
            d[i] = cam->at[i] - cam->eye[i];
            dl += d[i] * d[i];
            cl += (centre[i] - cam->target[i] - eye[i]) * (centre[i] - cam->target[i] - eye[i]);
        }
        dl = sqrtf(dl);
        if (!(dl > 0)) d[0] = 0, d[1] = 0, d[2] = -1, dl = 1; /* eye == at: look down -Z */
        for (int i = 0; i < 3; ++i) f[i] = d[i] / dl;
        dist = sqrtf(cl);
    } else {
        dist = cam->distance > 0 ? cam->distance : 2.6f * radius;
        float dir[3];
        nacre_light_direction(cam->yaw_deg, cam->pitch_deg, dir);
        for (int i = 0; i < 3; ++i) eye[i] = centre[i] + dist * dir[i];
        for (int i = 0; i < 3; ++i) f[i] = -dir[i];
    }

    /* Right-handed look-at with +Y up; near the poles fall back to +Z up. */
    float up[3] = {0, 1, 0};
    if (fabsf(f[1]) > 0.999f) { up[1] = 0; up[2] = f[1] > 0 ? 1.0f : -1.0f; }
    float s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    float sl = sqrtf(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int i = 0; i < 3; ++i) s[i] /= sl;
    float u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    float view[16] = {s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
                      -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]),
                      -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]),
                      f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2], 1};
    float aspect = height > 0 ? (float)width / (float)height : 1.0f;
    float zn = fmaxf(dist - 2.0f * radius, dist * 0.01f), zf = dist + 2.0f * radius;
    /* A placed eye may sit inside the bounds, where dist is small: keep near a sliver of far. */
    if (cam->placed) zn = fmaxf(dist - 2.0f * radius, zf * 1e-3f);
    float t = 1.0f / tanf(fov * 0.5f);
    /* Vulkan clip space: y points down, depth 0..1. */
    float proj[16] = {t / aspect, 0, 0, 0, 0, -t, 0, 0, 0, 0, zf / (zn - zf), -1, 0, 0, zn * zf / (zn - zf), 0};
    /* Lens shift: x_ndc += shift (w = -z_view), a window part covered by a panel left out. */
    float sx = isfinite(cam->shift[0]) ? cam->shift[0] : 0.0f, sy = isfinite(cam->shift[1]) ? cam->shift[1] : 0.0f;
    proj[8] = -sx, proj[9] = -sy;
    mat_mul(proj, view, view_proj);
}
